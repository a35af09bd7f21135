/*
 * test_fz_grid.c: rule grids (firmware/fuzzy/fz_grid.c, fz_infer.c).
 *
 *   - the reader gives complete rule bases a grid (the expert's BG over
 *     all four inputs, BL and BR over the three Distance inputs);
 *   - inference over the grid gives bit for bit the scan's activations and
 *     outputs, for every block of the shipped and test FCL files and for
 *     incomplete bases, over random inputs;
 *   - rules that are not a grid get none; fz_engine_check rejects a grid
 *     that does not match its rules.
 */
#define _GNU_SOURCE /* glob */
#include <glob.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "firmware/fuzzy/fz.h"
#include "host/rules/rb.h"

static uint64_t g_rng = 20261213;

static uint64_t rng_next(void) /* splitmix64 */
{
    uint64_t z = (g_rng += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static fx_q16_t rng_in(const fz_var_t *v)
{
    int64_t span = (int64_t)v->max - (int64_t)v->min;
    return (fx_q16_t)((int64_t)v->min + (int64_t)(rng_next() % (uint64_t)(span + 1)));
}

/* e with and without its grid agree exactly on n random inputs. */
static void assert_grid_same_as_scan(const fz_engine_t *e, int n)
{
    assert_non_null(e->rule_grid);
    fz_engine_t scan = *e;
    scan.rule_grid = NULL;
    scan.grid_inputs = 0;
    assert_int_equal(fz_engine_check(e), FZ_OK);
    assert_int_equal(fz_engine_check(&scan), FZ_OK);
    static fz_work_t wg, ws;
    for (int k = 0; k < n; k++) {
        fx_q16_t in[FZ_MAX_INPUTS], og[FZ_MAX_OUTPUTS], os[FZ_MAX_OUTPUTS];
        for (int i = 0; i < e->n_inputs; i++) {
            /* a quarter of the inputs on a term's break point */
            const fz_var_t *v = &e->inputs[i];
            in[i] = rng_in(v);
            if (rng_next() % 4 == 0) {
                const fz_term_t *t = &v->terms[rng_next() % v->n_terms];
                const fx_q16_t pts[4] = {t->a, t->b, t->c, t->d};
                in[i] = pts[rng_next() % 4];
            }
        }
        assert_int_equal(fz_eval(e, &wg, in, og), fz_eval(&scan, &ws, in, os));
        for (int o = 0; o < e->n_outputs; o++) {
            assert_int_equal(og[o], os[o]);
            assert_memory_equal(wg.act[o], ws.act[o], sizeof wg.act[o][0] * e->outputs[o].n_terms);
        }
    }
}

static void test_expert_has_grids(void **state)
{
    (void)state;
    static rb_file_t f;
    char err[RB_ERR_MAX];
    assert_int_equal(rb_read_fcl_file("rules/expert.fcl", &f, err, sizeof err), 0);
    const char *names[3] = {"BG", "BL", "BR"};
    const uint8_t inputs[3] = {0x0F, 0x0E, 0x0E}; /* BL, BR leave Heading out */
    for (int k = 0; k < 3; k++) {
        const rb_block_t *b = rb_find_block_const(&f, names[k]);
        assert_non_null(b);
        assert_non_null(b->engine.rule_grid);
        assert_int_equal(b->engine.grid_inputs, inputs[k]);
        assert_grid_same_as_scan(&b->engine, 20000);
    }
}

/* The test files' blocks: those whose rules form a grid agree with the
 * scan; tipper and wall (inputs left out by some rules only) have none. */
static void test_data_files(void **state)
{
    (void)state;
    glob_t gl;
    assert_int_equal(glob("tests/data/fcl/*.fcl", 0, NULL, &gl), 0);
    int with_grid = 0;
    for (size_t i = 0; i < gl.gl_pathc; i++) {
        static rb_file_t f;
        char err[RB_ERR_MAX];
        if (rb_read_fcl_file(gl.gl_pathv[i], &f, err, sizeof err) != 0) {
            continue;
        }
        for (int b = 0; b < f.n_blocks; b++) {
            if (f.block[b].engine.rule_grid != NULL) {
                assert_grid_same_as_scan(&f.block[b].engine, 5000);
                with_grid++;
            } else {
                assert_true(strstr(gl.gl_pathv[i], "tipper") || strstr(gl.gl_pathv[i], "wall") ||
                            strstr(gl.gl_pathv[i], "nav"));
            }
        }
    }
    globfree(&gl);
    print_message("%d test-file blocks with a grid\n", with_grid);
}

static const char incomplete_fcl[] =
    "FUNCTION_BLOCK inc\n"
    "VAR_INPUT x : REAL; y : REAL; z : REAL; END_VAR\n"
    "VAR_OUTPUT u : REAL; v : REAL; END_VAR\n"
    "FUZZIFY x TERM lo := (0, 1) (5, 0); TERM hi := (3, 0) (10, 1); RANGE := (0 .. 10); END_FUZZIFY\n"
    "FUZZIFY y TERM a := TRIAN 0 0 4; TERM b := TRIAN 2 5 8; TERM c := TRIAN 6 10 10; RANGE := (0 .. 10); END_FUZZIFY\n"
    "FUZZIFY z TERM p := (0, 1) (1, 0); TERM q := (0, 0) (1, 1); RANGE := (0 .. 1); END_FUZZIFY\n"
    "DEFUZZIFY u TERM n := TRIAN -1 -1 0; TERM z := TRIAN -1 0 1; TERM p := TRIAN 0 1 1;"
    " METHOD : COG; DEFAULT := 0.5; RANGE := (-1 .. 1); END_DEFUZZIFY\n"
    "DEFUZZIFY v TERM s := TRAPE 0 0 1 3; TERM f := TRAPE 2 4 5 5;"
    " METHOD : COG; DEFAULT := 0; RANGE := (0 .. 5); END_DEFUZZIFY\n"
    "RULEBLOCK r AND : MIN; ACCU : MAX;\n"
    " RULE 1 : IF x IS lo AND y IS a THEN u IS n, v IS s;\n"
    " RULE 2 : IF x IS hi AND y IS b THEN u IS p WITH 0.5;\n"
    " RULE 3 : IF x IS hi AND y IS c THEN v IS f;\n"
    " RULE 4 : IF x IS lo AND y IS c THEN u IS z, v IS f WITH 0.25;\n"
    "END_RULEBLOCK\nEND_FUNCTION_BLOCK\n";

/* Missing combinations, weights, an output left out, an unused input. */
static void test_incomplete_grid(void **state)
{
    (void)state;
    static rb_file_t f;
    char err[RB_ERR_MAX];
    assert_int_equal(rb_read_fcl_text("inc", incomplete_fcl, strlen(incomplete_fcl), &f, err,
                                      sizeof err), 0);
    const fz_engine_t *e = &f.block[0].engine;
    assert_int_equal(e->grid_inputs, 0x03);
    int empty = 0;
    for (int k = 0; k < 6; k++) {
        empty += e->rule_grid[k] == FZ_NO_RULE;
    }
    assert_int_equal(empty, 2);
    assert_grid_same_as_scan(e, 50000);
}

/* Rules that are no grid: an input tested by some rules only, two rules
 * on one antecedent, more cells than room. */
static void test_not_grids(void **state)
{
    (void)state;
    static rb_file_t f;
    char err[RB_ERR_MAX];
    assert_int_equal(rb_read_fcl_text("inc", incomplete_fcl, strlen(incomplete_fcl), &f, err,
                                      sizeof err), 0);
    fz_engine_t e = f.block[0].engine;
    uint16_t grid[FZ_MAX_RULES];
    uint8_t inputs = 0;
    assert_int_equal(fz_grid_build(&e, grid, FZ_MAX_RULES, &inputs), 6);
    assert_int_equal(fz_grid_build(&e, grid, 5, &inputs), 0); /* no room */
    uint8_t rin[4 * 3];
    memcpy(rin, e.rule_in, sizeof rin);
    e.rule_in = rin;
    rin[1 * 3 + 2] = 0; /* rule 2 also tests z */
    assert_int_equal(fz_grid_build(&e, grid, FZ_MAX_RULES, &inputs), 0);
    memcpy(rin, f.block[0].engine.rule_in, sizeof rin);
    rin[3 * 3 + 1] = 0; /* rule 4 on rule 1's antecedent */
    assert_int_equal(fz_grid_build(&e, grid, FZ_MAX_RULES, &inputs), 0);
}

/* A grid that does not match its rules is refused. */
static void test_check_refuses_stale_grids(void **state)
{
    (void)state;
    static rb_file_t f;
    char err[RB_ERR_MAX];
    assert_int_equal(rb_read_fcl_text("inc", incomplete_fcl, strlen(incomplete_fcl), &f, err,
                                      sizeof err), 0);
    fz_engine_t e = f.block[0].engine;
    assert_int_equal(fz_engine_check(&e), FZ_OK);
    uint16_t grid[6];
    memcpy(grid, e.rule_grid, sizeof grid);
    e.rule_grid = grid;
    uint16_t r0 = grid[0];
    grid[0] = grid[1] == FZ_NO_RULE ? grid[4] : grid[1]; /* a rule in the wrong cell */
    assert_int_equal(fz_engine_check(&e), FZ_ERR_GRID);
    grid[0] = r0;
    for (int k = 0; k < 6; k++) {
        if (grid[k] == FZ_NO_RULE) {
            grid[k] = r0; /* a rule in a second cell */
            break;
        }
    }
    assert_int_equal(fz_engine_check(&e), FZ_ERR_GRID);
    memcpy(grid, f.block[0].engine.rule_grid, sizeof grid);
    assert_int_equal(fz_engine_check(&e), FZ_OK);
    e.grid_inputs = 0x13; /* an input that does not exist */
    assert_int_equal(fz_engine_check(&e), FZ_ERR_GRID);
    e.grid_inputs = 0x01; /* fewer inputs than the rules test */
    assert_int_equal(fz_engine_check(&e), FZ_ERR_GRID);
    e.grid_inputs = 0x03;
    e.n_rules = 3; /* the grid names rule 4 */
    assert_int_equal(fz_engine_check(&e), FZ_ERR_GRID);
    assert_string_equal(fz_status_str(FZ_ERR_GRID), "the rule grid does not match the rules");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_expert_has_grids),
        cmocka_unit_test(test_data_files),
        cmocka_unit_test(test_incomplete_grid),
        cmocka_unit_test(test_not_grids),
        cmocka_unit_test(test_check_refuses_stale_grids),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
