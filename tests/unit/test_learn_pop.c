/* test_learn_pop.c: the population file (host/trainer/learn_pop.c): what is
 * written reads back to the same state, every bad line is reported as
 * file:line, and a failed save leaves the old file in place. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "test_util.h"

#include "test_learn_util.h"

static test_env_t *env;
static char *good;     /* a population saved in the middle of an episode */
static char *between;  /* one saved between episodes */

static int setup(void **state)
{
    (void)state;
    char err[RB_ERR_MAX];
    env = test_env_new("train-bg");
    learn_def_t d = test_def(NAV_BG, 4);
    learn_run_t *r = learn_new(&env->env, &d, 5, err, sizeof err);
    assert_non_null(r);
    assert_int_equal(learn_run_until(r, NULL, 140), LEARN_STOPPED);
    good = test_pop_text(r);
    assert_int_equal(learn_run_until(r, NULL, 0), LEARN_FINISHED);
    between = test_pop_text(r);
    learn_free(r);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    free(good);
    free(between);
    test_env_free(env);
    return 0;
}

static char *write_back(const learn_pop_t *p)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    assert_int_equal(learn_pop_write(f, p, rb_find_block_const(&env->rules, "BG")), 0);
    fclose(f);
    return text;
}

static void test_round_trip(void **state)
{
    (void)state;
    const char *texts[2] = {good, between};
    for (int k = 0; k < 2; k++) {
        learn_pop_t p;
        char err[RB_ERR_MAX];
        if (learn_pop_parse("x.pop", texts[k], &p, err, sizeof err) != 0) {
            fail_msg("%s", err);
        }
        assert_int_equal(p.base, NAV_BG);
        assert_int_equal(p.n_in, 4);
        assert_int_equal(p.now.n, 243);
        assert_int_equal(p.have_start, k == 0);
        assert_int_equal(p.best.have, k == 1); /* the last episode's check */
        assert_string_equal(p.world, "train-bg");
        assert_string_equal(p.rules, "builtin:expert");
        char *again = write_back(&p);
        assert_string_equal(again, texts[k]);
        free(again);
        learn_pop_free(&p);
    }
}

/* `replace niche fired` reads as the niche GA and is written back so;
 * a file without the word (as written before it existed) is the paper's. */
static void test_ga_parents_line(void **state);

/* The text with line n (1-based) replaced by repl (NULL: removed). */
static char *edit_line(const char *text, int n, const char *repl)
{
    size_t cap = strlen(text) + (repl ? strlen(repl) : 0) + 2;
    char *out = malloc(cap);
    assert_non_null(out);
    out[0] = '\0';
    const char *p = text;
    for (int line = 1; *p != '\0'; line++) {
        const char *e = strchr(p, '\n');
        size_t len = e ? (size_t)(e - p) + 1 : strlen(p);
        if (line == n) {
            if (repl != NULL) {
                strcat(out, repl);
                strcat(out, "\n");
            }
        } else {
            strncat(out, p, len);
        }
        p += len;
    }
    return out;
}

/* The number of the first line starting with prefix. */
static int line_of(const char *text, const char *prefix)
{
    int line = 1;
    for (const char *p = text; *p != '\0'; line++) {
        if (strncmp(p, prefix, strlen(prefix)) == 0) {
            return line;
        }
        const char *e = strchr(p, '\n');
        if (e == NULL) {
            break;
        }
        p = e + 1;
    }
    fail_msg("no line starting with '%s'", prefix);
    return -1;
}

static void expect_error(const char *text, int line, const char *what)
{
    learn_pop_t p;
    char err[RB_ERR_MAX];
    assert_int_equal(learn_pop_parse("t.pop", text, &p, err, sizeof err), -1);
    char prefix[64];
    snprintf(prefix, sizeof prefix, "t.pop:%d: ", line);
    if (strncmp(err, prefix, strlen(prefix)) != 0 || strstr(err, what) == NULL) {
        fail_msg("got '%s', expected '%s...%s'", err, prefix, what);
    }
    assert_null(p.now.pop);
}

static void test_bad_lines(void **state)
{
    (void)state;
    struct {
        const char *line_prefix; /* the line to change */
        const char *repl;        /* its replacement (NULL: remove it) */
        int offset;              /* the error's line relative to it */
        const char *what;
    } cases[] = {
        {"fgctl-lcs", "fgctl-lcs 2", 0, "expected an integer from 0 to 1"},
        {"base", "base BX", 0, "expected BG, BL or BR"},
        {"shape", "shape 4 3 3 3 3 2 3", 0, "shape"},
        {"per_antecedent", "per_antecedent zero", 0, "expected an integer"},
        {"f_bid", "f_bid 0", 0, "f_bid 0: expected 1 to"},
        {"life_tax", NULL, 0, "expected 'life_tax N'"},
        {"payment", "payment some", 0, "expected match_set, none or bucket GAMMA"},
        {"replace", "replace nowhere", 0, "expected niche or global, then optionally fired"},
        {"replace", "replace niche all", 0, "replace 'niche all': expected niche or global"},
        {"replace", "replace global fired x", 0, "expected niche or global"},
        {"p_mutation ", "p_mutation 1.5", 0, "expected a number from 0 to 1"},
        {"rng", "rng 12345", 0, "expected 16 hexadecimal digits"},
        /* numbers are host/io/num.h's: the whole word, digits only */
        {"rng", "rng 0x3412432a442484", 0, "expected 16 hexadecimal digits"},
        {"rng", "rng -3412432a442484", 0, "expected 16 hexadecimal digits"},
        {"shape", "shape 4x 3 3 3 3 2 3 5", 0, "shape: expected N_INPUTS"},
        {"shape", "shape 4 3 3 3 3 2x 3 5", 0, "shape: expected N_OUTPUTS"},
        {"shape", "shape 4 3 +3 3 3 2 3 5", 0, "term count '+3'"},
        {"reward_q16", "reward_q16 +5", 0, "reward_q16 '+5': expected an integer"},
        {"reward_q16", "reward_q16 99999999999999999999", 0, "expected an integer"},
        {"time_limit", "time_limit 1e999", 0, "time_limit '1e999'"},
        {"p_mutation ", "p_mutation nan", 0, "expected a number from 0 to 1"},
        {"classifiers", "classifiers 244", 244, "classifier 244: expected"},
        {"00000000 ", "0000000 00010 1.0", 0, "expected 8 binary digits"},
        {"00000000 ", "00000011 00010 1.0", 0, "input 4 has term 3, expected below 3"},
        {"00000000 ", "00000000 10111 1.0", 0, "output 2 has term 7, expected below 5"},
        {"00000000 ", "00000001 00010 1.0", 0, "sorted by antecedent"},
        {"00000000 ", "00000000 00010 -1", 0, "strength '-1'"},
        {"00000000 ", "00000000 00010", 0, "expected 'ANTECEDENT-BITS"},
        {"world ", "world a b", 0, "one word"},
        {"time_limit", "time_limit -3", 0, "time_limit '-3'"},
        {"episode_step", "episode_step 0", -1, "after the end"}, /* at episode_start */
        {"end", "the end", 0, "expected 'end '"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        int n = line_of(good, cases[i].line_prefix);
        char *t = edit_line(good, n, cases[i].repl);
        int at = cases[i].offset >= 0 ? n + cases[i].offset : line_of(good, "episode_start");
        expect_error(t, at, cases[i].what);
        free(t);
    }
    /* Truncated anywhere: an error, never a crash. */
    size_t len = strlen(good);
    for (size_t cut = 0; cut < len; cut += 97) {
        char *t = strndup(good, cut);
        learn_pop_t p;
        char err[RB_ERR_MAX];
        assert_int_equal(learn_pop_parse("t.pop", t, &p, err, sizeof err), -1);
        assert_true(strncmp(err, "t.pop:", 6) == 0);
        free(t);
    }
}

static void test_ga_parents_line(void **state)
{
    (void)state;
    learn_pop_t p;
    char err[RB_ERR_MAX];
    assert_int_equal(learn_pop_parse("x.pop", good, &p, err, sizeof err), 0);
    assert_int_equal(p.def.lcs.ga_scope, LCS_GA_FIRED); /* the trainer's default */
    assert_int_equal(p.def.lcs.replace, LCS_REPLACE_NICHE);
    learn_pop_free(&p);
    char *old = edit_line(good, line_of(good, "replace"), "replace niche");
    assert_int_equal(learn_pop_parse("x.pop", old, &p, err, sizeof err), 0);
    assert_int_equal(p.def.lcs.ga_scope, LCS_GA_ALL); /* a file from before the word */
    learn_pop_free(&p);
    free(old);
    char *t = edit_line(good, line_of(good, "replace"), "replace global fired");
    if (learn_pop_parse("x.pop", t, &p, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    assert_int_equal(p.def.lcs.ga_scope, LCS_GA_FIRED);
    assert_int_equal(p.def.lcs.replace, LCS_REPLACE_GLOBAL);
    char *again = write_back(&p);
    assert_string_equal(again, t);
    free(again);
    learn_pop_free(&p);
    free(t);
}

/* A population that does not fit the run is refused by learn_resume. */
static void test_resume_checks(void **state)
{
    (void)state;
    learn_pop_t p;
    char err[RB_ERR_MAX];
    assert_int_equal(learn_pop_parse("x.pop", between, &p, err, sizeof err), 0);
    p.in_terms[0] = 2;
    assert_null(learn_resume(&env->env, &p, err, sizeof err));
    assert_non_null(strstr(err, "shape does not match"));
    p.in_terms[0] = 3;
    lcs_classifier_t c = p.now.pop[3];
    p.now.pop[3] = p.now.pop[4];
    p.now.pop[4] = c;
    p.now.pop[5].msg = 0x1f; /* RotVel 7 of 5 */
    assert_null(learn_resume(&env->env, &p, err, sizeof err));
    assert_non_null(strstr(err, "consistent"));
    learn_pop_free(&p);
}

static void test_save_atomic(void **state)
{
    (void)state;
    char dir[] = "/tmp/test_learn_pop.XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[128];
    snprintf(path, sizeof path, "%s/run.pop", dir);
    char err[RB_ERR_MAX];
    learn_def_t d = test_def(NAV_BG, 1);
    learn_run_t *r = learn_new(&env->env, &d, 5, err, sizeof err);
    assert_non_null(r);
    assert_int_equal(learn_save_pop(r, path, err, sizeof err), 0);
    learn_pop_t p;
    assert_int_equal(learn_pop_load(path, &p, err, sizeof err), 0);
    learn_pop_free(&p);
    /* A directory that does not exist: an error naming the file. */
    char bad[160];
    snprintf(bad, sizeof bad, "%s/no/such/dir/run.pop", dir);
    assert_int_equal(learn_save_pop(r, bad, err, sizeof err), -1);
    assert_non_null(strstr(err, bad));
    assert_int_equal(learn_pop_load(bad, &p, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot open"));
    /* Nothing but the file is left in the directory (no temporary files). */
    char cmd[256];
    snprintf(cmd, sizeof cmd, "test $(ls -A %s | wc -l) -eq 1", dir);
    assert_int_equal(system(cmd), 0);
    unlink(path);
    rmdir(dir);
    learn_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_bad_lines),
        cmocka_unit_test(test_ga_parents_line),
        cmocka_unit_test(test_resume_checks),
        cmocka_unit_test(test_save_atomic),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
