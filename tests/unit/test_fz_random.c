/*
 * test_fz_random.c: properties of fz_eval over many random inputs.
 *
 * For every engine (the blocks of rules/expert.fcl and of the FCL files
 * directly under tests/data/fcl/, FCL engines written here, and random
 * engines with wide ranges and odd terms):
 *   - N_IN random inputs uniform over each input's range: an output that
 *     some rule concluded (fz_eval's mask) lies in [min, max]; one that no
 *     rule concluded equals its DEFAULT; an output with no active term is
 *     never in the mask; the same input evaluated again in a dirty work
 *     area gives the same result;
 *   - N_OUT random inputs mixing values beyond the ranges, FX_Q16_MIN/MAX
 *     (NAV_NO_ECHO is FX_Q16_MAX) and their neighbours: the same holds, and
 *     nothing trips the sanitizers.
 * Deterministic: fixed seeds.
 */
#define _GNU_SOURCE /* glob */
#include <glob.h>
#include <math.h>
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

#define N_IN 100000
#define N_OUT 100000
#define N_RANDOM_ENGINES 24
#define N_RANDOM_ENGINE_IN 10000 /* per engine, in range and beyond */
#define EXPERT_FCL "rules/expert.fcl"
#define DATA_FCL_GLOB "tests/data/fcl/*.fcl"

typedef struct {
    uint64_t s;
} rng_t;

static uint64_t rng_next(rng_t *r) /* splitmix64 */
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static uint32_t rng_below(rng_t *r, uint32_t n)
{
    return (uint32_t)(rng_next(r) % n);
}

/* Uniform in [lo, hi] (inclusive), 64-bit arithmetic. */
static fx_q16_t rng_q16(rng_t *r, int64_t lo, int64_t hi)
{
    if (lo < (int64_t)FX_Q16_MIN) {
        lo = FX_Q16_MIN;
    }
    if (hi > (int64_t)FX_Q16_MAX) {
        hi = FX_Q16_MAX;
    }
    uint64_t span = (uint64_t)(hi - lo) + 1u;
    return (fx_q16_t)(lo + (int64_t)(rng_next(r) % span));
}

static uint64_t seed_of(const char *name)
{
    uint64_t h = 1469598103934665603ULL;
    for (const char *p = name; *p != '\0'; p++) {
        h = (h ^ (uint8_t)*p) * 1099511628211ULL;
    }
    return h;
}

/* An input beyond the range, at the extremes, or inside. */
static fx_q16_t wild_input(rng_t *r, const fz_var_t *v)
{
    int64_t span = (int64_t)v->max - (int64_t)v->min;
    switch (rng_below(r, 8)) {
    case 0: {
        static const fx_q16_t ext[] = {FX_Q16_MIN, FX_Q16_MIN + 1, FX_Q16_MAX, FX_Q16_MAX - 1,
                                       0, 1, -1};
        return ext[rng_below(r, sizeof ext / sizeof ext[0])];
    }
    case 1:
        return rng_q16(r, (int64_t)FX_Q16_MIN, (int64_t)FX_Q16_MAX);
    case 2:
        return rng_q16(r, (int64_t)v->min - 4 * span, (int64_t)v->min);
    case 3:
        return rng_q16(r, (int64_t)v->max, (int64_t)v->max + 4 * span);
    case 4: /* just below the range */
        return rng_q16(r, (int64_t)v->min - 2, (int64_t)v->min);
    case 5: /* just above it */
        return rng_q16(r, (int64_t)v->max, (int64_t)v->max + 2);
    default:
        return rng_q16(r, v->min, v->max);
    }
}

typedef struct {
    long fired[FZ_MAX_OUTPUTS];
    long dflt[FZ_MAX_OUTPUTS];
} counts_t;

/* The properties for one evaluation (fails the test when one is broken). */
static void check_one(const char *label, const fz_engine_t *e, fz_work_t *w, fz_work_t *w2,
                      const fx_q16_t *in, counts_t *c)
{
    fx_q16_t out[FZ_MAX_OUTPUTS], again[FZ_MAX_OUTPUTS];
    uint32_t m = fz_eval(e, w, in, out);
    assert_true((m >> e->n_outputs) == 0u);
    for (uint8_t o = 0; o < e->n_outputs; o++) {
        const fz_var_t *v = &e->outputs[o];
        int any = 0;
        for (uint8_t t = 0; t < v->n_terms; t++) {
            assert_true(w->act[o][t] >= 0 && w->act[o][t] <= FX_Q15_ONE);
            any |= w->act[o][t] > 0;
        }
        if ((m >> o) & 1u) {
            c->fired[o]++;
            if (!any || out[o] < v->min || out[o] > v->max) {
                char buf[256];
                int n = 0;
                for (uint8_t i = 0; i < e->n_inputs; i++) {
                    n += snprintf(buf + n, sizeof buf - (size_t)n, " %.6f", in[i] / 65536.0);
                    if (n >= (int)sizeof buf - 16) {
                        break;
                    }
                }
                fail_msg("%s: output %u = %.6f outside [%.6f, %.6f] (or concluded without an "
                         "active term) at input%s",
                         label, o, out[o] / 65536.0, v->min / 65536.0, v->max / 65536.0, buf);
            }
        } else {
            c->dflt[o]++;
            assert_int_equal(out[o], v->default_value);
        }
    }
    /* Same input, work area dirtied by another evaluation: same result. */
    uint32_t m2 = fz_eval(e, w2, in, again);
    assert_int_equal(m, m2);
    for (uint8_t o = 0; o < e->n_outputs; o++) {
        assert_int_equal(out[o], again[o]);
    }
}

static void check_engine_n(const char *label, const fz_engine_t *e, long n_in, long n_out)
{
    assert_int_equal(fz_engine_check(e), FZ_OK);
    rng_t r = {seed_of(label)};
    fz_work_t *w = malloc(sizeof *w), *w2 = malloc(sizeof *w2);
    assert_non_null(w);
    assert_non_null(w2);
    memset(w2, 0x5A, sizeof *w2);
    counts_t in_range, wild;
    memset(&in_range, 0, sizeof in_range);
    memset(&wild, 0, sizeof wild);
    fx_q16_t in[FZ_MAX_INPUTS];
    for (long k = 0; k < n_in; k++) {
        for (uint8_t i = 0; i < e->n_inputs; i++) {
            in[i] = rng_q16(&r, e->inputs[i].min, e->inputs[i].max);
        }
        check_one(label, e, w, w2, in, &in_range);
    }
    for (long k = 0; k < n_out; k++) {
        for (uint8_t i = 0; i < e->n_inputs; i++) {
            in[i] = wild_input(&r, &e->inputs[i]);
        }
        check_one(label, e, w, w2, in, &wild);
    }
    /* Every input at the same extreme. */
    static const fx_q16_t ext[] = {FX_Q16_MIN, FX_Q16_MAX, 0};
    for (size_t k = 0; k < sizeof ext / sizeof ext[0]; k++) {
        for (uint8_t i = 0; i < e->n_inputs; i++) {
            in[i] = ext[k];
        }
        check_one(label, e, w, w2, in, &wild);
    }
    printf("fz-random %-26s %u in, %u out, %3u rules: in range", label, e->n_inputs, e->n_outputs,
           e->n_rules);
    for (uint8_t o = 0; o < e->n_outputs; o++) {
        printf(" out%u %ld fired/%ld default", o, in_range.fired[o], in_range.dflt[o]);
    }
    printf("; beyond:");
    for (uint8_t o = 0; o < e->n_outputs; o++) {
        printf(" out%u %ld/%ld", o, wild.fired[o], wild.dflt[o]);
    }
    printf("\n");
    fflush(stdout);
    free(w);
    free(w2);
}

static void check_engine(const char *label, const fz_engine_t *e)
{
    check_engine_n(label, e, N_IN, N_OUT);
}

static void check_file(const char *path)
{
    rb_file_t *f = malloc(sizeof *f);
    assert_non_null(f);
    char err[RB_ERR_MAX];
    if (rb_read_fcl_file(path, f, err, sizeof err) != 0) {
        free(f);
        fail_msg("%s", err);
    }
    for (int k = 0; k < f->n_blocks; k++) {
        char label[160];
        const char *base = strrchr(path, '/');
        snprintf(label, sizeof label, "%s:%s", base ? base + 1 : path, f->block[k].name);
        check_engine(label, &f->block[k].engine);
    }
    free(f);
}

static void check_text(const char *name, const char *fcl)
{
    rb_file_t *f = malloc(sizeof *f);
    assert_non_null(f);
    char err[RB_ERR_MAX];
    if (rb_read_fcl_text(name, fcl, strlen(fcl), f, err, sizeof err) != 0) {
        free(f);
        fail_msg("%s", err);
    }
    for (int k = 0; k < f->n_blocks; k++) {
        char label[160];
        snprintf(label, sizeof label, "%s:%s", name, f->block[k].name);
        check_engine(label, &f->block[k].engine);
    }
    free(f);
}

static void test_expert(void **state)
{
    (void)state;
    check_file(EXPERT_FCL);
}

static void test_data_files(void **state)
{
    (void)state;
    glob_t g;
    int rc = glob(DATA_FCL_GLOB, 0, NULL, &g);
    if (rc == GLOB_NOMATCH) {
        printf("fz-random: no files match %s\n", DATA_FCL_GLOB);
        return;
    }
    assert_int_equal(rc, 0);
    for (size_t i = 0; i < g.gl_pathc; i++) {
        check_file(g.gl_pathv[i]);
    }
    globfree(&g);
}

/* Shoulders, vertical edges, gaps (no rule fires), weights, rules that
 * leave inputs out, terms past the range, a DEFAULT outside the range. */
static const char gaps_fcl[] =
    "FUNCTION_BLOCK Gaps\n"
    "VAR_INPUT a : REAL; b : REAL; c : REAL; END_VAR\n"
    "VAR_OUTPUT v : REAL; w : REAL; END_VAR\n"
    "FUZZIFY a\n"
    "  TERM lo := (-90, 1) (-20, 0);\n"
    "  TERM mid := (-60, 0) (-20, 1) (20, 1) (60, 0);\n"
    "  TERM hi := (20, 0) (90, 1);\n"
    "  TERM odd := (150, 0) (150, 1) (170, 1) (170, 0);\n"
    "  RANGE := (-180 .. 180);\n"
    "END_FUZZIFY\n"
    "FUZZIFY b\n"
    "  TERM near := (0.2, 1) (1.0, 0);\n"
    "  TERM far := TRAPE 1.5 2.0 2.5 4.0;\n"
    "  RANGE := (0 .. 3);\n"
    "END_FUZZIFY\n"
    "FUZZIFY c\n"
    "  TERM x := TRIAN -0.5 0 0.4;\n"
    "  TERM y := (0.6, 0) (0.9, 1);\n"
    "  RANGE := (0 .. 1);\n"
    "END_FUZZIFY\n"
    "DEFUZZIFY v\n"
    "  TERM s := (0, 1) (0.15, 0);\n"
    "  TERM m := TRAPE 0.05 0.2 0.25 0.3;\n"
    "  TERM f := (0.25, 0) (0.4, 1);\n"
    "  METHOD : COG; DEFAULT := -1; RANGE := (0 .. 0.5);\n"
    "END_DEFUZZIFY\n"
    "DEFUZZIFY w\n"
    "  TERM r := (-60, 1) (-30, 0);\n"
    "  TERM z := TRIAN -20 0 20;\n"
    "  TERM l := (30, 0) (30, 1);\n"
    "  METHOD : COG; DEFAULT := 0; RANGE := (-90 .. 90);\n"
    "END_DEFUZZIFY\n"
    "RULEBLOCK rules\n"
    "  AND : MIN; ACT : MIN; ACCU : MAX;\n"
    "  RULE 1 : IF a IS lo AND b IS near THEN v IS s, w IS l;\n"
    "  RULE 2 : IF a IS mid AND c IS x THEN v IS m WITH 0.5;\n"
    "  RULE 3 : IF a IS hi AND b IS far AND c IS y THEN v IS f, w IS r WITH 0.8;\n"
    "  RULE 4 : IF a IS odd THEN w IS z;\n"
    "  RULE 5 : IF b IS far THEN v IS f WITH 0.25;\n"
    "END_RULEBLOCK\n"
    "END_FUNCTION_BLOCK\n";

static void test_gaps(void **state)
{
    (void)state;
    check_text("gaps", gaps_fcl);
}

/* An 8-input engine with random rules, in FCL. */
static void test_inputs8(void **state)
{
    (void)state;
    size_t cap = 64 * 1024, n = 0;
    char *s = malloc(cap);
    assert_non_null(s);
    n += (size_t)snprintf(s + n, cap - n, "FUNCTION_BLOCK Eight\nVAR_INPUT h : REAL;");
    for (int i = 1; i < 8; i++) {
        n += (size_t)snprintf(s + n, cap - n, " d%d : REAL;", i);
    }
    n += (size_t)snprintf(s + n, cap - n,
                          " END_VAR\nVAR_OUTPUT v : REAL; w : REAL; END_VAR\n"
                          "FUZZIFY h TERM r := (-60, 1) (0, 0); TERM a := TRIAN -60 0 60;"
                          " TERM l := (0, 0) (60, 1); RANGE := (-180 .. 180); END_FUZZIFY\n");
    for (int i = 1; i < 8; i++) {
        n += (size_t)snprintf(s + n, cap - n,
                              "FUZZIFY d%d TERM n := (0.3, 1) (0.7, 0); TERM m := TRAPE 0.3 0.7 1 1.5;"
                              " TERM f := (1, 0) (1.5, 1); RANGE := (0 .. 3); END_FUZZIFY\n",
                              i);
    }
    n += (size_t)snprintf(s + n, cap - n,
                          "DEFUZZIFY v TERM s := TRIAN 0 0 0.15; TERM o := TRIAN 0 0.15 0.3;"
                          " TERM f := TRAPE 0.2 0.4 0.5 0.5; METHOD : COG; DEFAULT := 0;"
                          " RANGE := (0 .. 0.5); END_DEFUZZIFY\n"
                          "DEFUZZIFY w TERM hr := TRIAN -90 -60 -30; TERM r := TRIAN -60 -30 0;"
                          " TERM z := TRIAN -30 0 30; TERM l := TRIAN 0 30 60;"
                          " TERM hl := TRIAN 30 60 90; METHOD : COG; DEFAULT := 0;"
                          " RANGE := (-90 .. 90); END_DEFUZZIFY\n"
                          "RULEBLOCK rules AND : MIN; ACT : MIN; ACCU : MAX;\n");
    static const char *hn[] = {"r", "a", "l"}, *dn[] = {"n", "m", "f"};
    static const char *vn[] = {"s", "o", "f"}, *wn[] = {"hr", "r", "z", "l", "hl"};
    rng_t r = {seed_of("eight")};
    for (int k = 1; k <= 200; k++) {
        n += (size_t)snprintf(s + n, cap - n, "RULE %d : IF", k);
        int used = 0;
        for (int i = 0; i < 8; i++) {
            if (rng_below(&r, 5) < 3 && !(i == 7 && used == 0)) {
                continue;
            }
            unsigned t = rng_below(&r, 3);
            if (i == 0) {
                n += (size_t)snprintf(s + n, cap - n, "%s h IS %s", used ? " AND" : "", hn[t]);
            } else {
                n += (size_t)snprintf(s + n, cap - n, "%s d%d IS %s", used ? " AND" : "", i, dn[t]);
            }
            used++;
        }
        n += (size_t)snprintf(s + n, cap - n, " THEN v IS %s, w IS %s", vn[rng_below(&r, 3)],
                              wn[rng_below(&r, 5)]);
        if (rng_below(&r, 3) == 0) {
            n += (size_t)snprintf(s + n, cap - n, " WITH %.3f", (double)rng_below(&r, 1001) / 1000.0);
        }
        n += (size_t)snprintf(s + n, cap - n, ";\n");
    }
    n += (size_t)snprintf(s + n, cap - n, "END_RULEBLOCK\nEND_FUNCTION_BLOCK\n");
    assert_true(n < cap);
    check_text("inputs8", s);
    free(s);
}

/* Random engines: wide and narrow ranges anywhere in Q15.16, terms with
 * random points (inside, straddling or outside the range), random flags,
 * rules with random ANY / NONE, weights (zero included). */
typedef struct {
    fz_term_t terms[FZ_MAX_INPUTS + FZ_MAX_OUTPUTS][FZ_MAX_TERMS];
    fz_var_t in[FZ_MAX_INPUTS], out[FZ_MAX_OUTPUTS];
    uint8_t rule_in[256 * FZ_MAX_INPUTS];
    uint8_t rule_out[256 * FZ_MAX_OUTPUTS];
    fx_q15_t weight[256];
    fz_engine_t e;
} rand_engine_t;

static int cmp_q16(const void *a, const void *b)
{
    fx_q16_t x = *(const fx_q16_t *)a, y = *(const fx_q16_t *)b;
    return (x > y) - (x < y);
}

static void random_var(rng_t *r, fz_var_t *v, fz_term_t *terms)
{
    int64_t span;
    switch (rng_below(r, 4)) {
    case 0: span = 1 + (int64_t)rng_below(r, 64); break;           /* a few LSBs */
    case 1: span = 1 + (int64_t)rng_below(r, 65536 * 4); break;    /* up to 4 units */
    case 2: span = 1 + (int64_t)(rng_next(r) % 0xFFFFFFFEull); break; /* up to the full range */
    default: span = 65536 + (int64_t)rng_below(r, 65536 * 1000); break;
    }
    int64_t lo = rng_q16(r, (int64_t)FX_Q16_MIN, (int64_t)FX_Q16_MAX - span);
    v->min = (fx_q16_t)lo;
    v->max = (fx_q16_t)(lo + span);
    v->default_value = rng_q16(r, (int64_t)v->min - span, (int64_t)v->max + span);
    v->n_terms = (uint8_t)(1 + rng_below(r, FZ_MAX_TERMS));
    v->terms = terms;
    for (uint8_t t = 0; t < v->n_terms; t++) {
        fx_q16_t p[4];
        for (int k = 0; k < 4; k++) {
            p[k] = rng_q16(r, lo - span / 4, lo + span + span / 4);
        }
        qsort(p, 4, sizeof p[0], cmp_q16);
        if (rng_below(r, 4) == 0) {
            p[1] = p[0]; /* vertical edges */
        }
        if (rng_below(r, 4) == 0) {
            p[3] = p[2];
        }
        if (rng_below(r, 6) == 0) {
            p[2] = p[1];
        }
        uint8_t flags = rng_below(r, 2) ? 0u : (uint8_t)rng_below(r, 4);
        assert_int_equal(fz_term_init(&terms[t], p[0], p[1], p[2], p[3], flags), FZ_OK);
    }
}

static void test_random_engines(void **state)
{
    (void)state;
    rand_engine_t *re = malloc(sizeof *re);
    assert_non_null(re);
    rng_t r = {0xF6C7A11ULL};
    for (int k = 0; k < N_RANDOM_ENGINES; k++) {
        memset(re, 0, sizeof *re);
        uint8_t ni = (uint8_t)(1 + rng_below(&r, FZ_MAX_INPUTS));
        uint8_t no = (uint8_t)(1 + rng_below(&r, FZ_MAX_OUTPUTS));
        uint16_t nr = (uint16_t)rng_below(&r, (k % 2) ? 17u : 257u);
        for (uint8_t i = 0; i < ni; i++) {
            random_var(&r, &re->in[i], re->terms[i]);
        }
        for (uint8_t o = 0; o < no; o++) {
            random_var(&r, &re->out[o], re->terms[FZ_MAX_INPUTS + o]);
        }
        for (uint16_t q = 0; q < nr; q++) {
            for (uint8_t i = 0; i < ni; i++) {
                re->rule_in[q * ni + i] =
                    rng_below(&r, 3) == 0 ? FZ_ANY : (uint8_t)rng_below(&r, re->in[i].n_terms);
            }
            for (uint8_t o = 0; o < no; o++) {
                re->rule_out[q * no + o] =
                    rng_below(&r, 5) == 0 ? FZ_NONE : (uint8_t)rng_below(&r, re->out[o].n_terms);
            }
            re->weight[q] = (fx_q15_t)rng_below(&r, FX_Q15_ONE + 1u);
        }
        re->e = (fz_engine_t){ni, no, nr, re->in, re->out, re->rule_in, re->rule_out,
                              rng_below(&r, 2) ? re->weight : NULL, NULL, 0, 0};
        char label[32];
        snprintf(label, sizeof label, "random#%d", k);
        check_engine_n(label, &re->e, N_RANDOM_ENGINE_IN, N_RANDOM_ENGINE_IN);
    }
    free(re);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_expert),
        cmocka_unit_test(test_data_files),
        cmocka_unit_test(test_gaps),
        cmocka_unit_test(test_inputs8),
        cmocka_unit_test(test_random_engines),
    };
    return cmocka_run_group_tests_name("fz_random", tests, NULL, NULL);
}
