/*
 * test_suite.c: the benchmark suite (suite.h): every family's first worlds
 * of each split are valid, survive a write and a parse, and have a way
 * through for each robot; the same seed gives the same world and other
 * seeds others; every family's worlds come in all orientations; the splits
 * are disjoint; names, built-in suites and suite files, and their refusals.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "host/simulator/path.h"
#include "host/simulator/suite.h"
#include "host/simulator/world.h"

#define N_PER_SPLIT 60u

static char *suite_text(int family, uint32_t seed)
{
    world_t w;
    char err[WORLD_ERR_MAX];
    if (suite_world(&w, family, seed, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    char *t = world_to_string(&w);
    assert_non_null(t);
    world_free(&w);
    return t;
}

static void test_same_seed_same_world(void **state)
{
    (void)state;
    for (int f = 0; f < suite_n_families(); f++) {
        char *prev = NULL;
        for (uint32_t k = 0; k < 10; k++) {
            uint32_t seed = suite_seed(SUITE_VALIDATION, k);
            char *a = suite_text(f, seed), *b = suite_text(f, seed);
            assert_string_equal(a, b);
            if (prev != NULL) {
                assert_string_not_equal(a, prev);
            }
            free(prev);
            free(b);
            prev = a;
        }
        free(prev);
    }
}

/* A disc 1 cm narrower than the robot finds a way from its start to its
 * goal through the static obstacles. */
static void check_passable(const world_t *w)
{
    for (int i = 0; i < w->n_robots; i++) {
        const world_robot *r = &w->robot[i];
        double len = 0.0;
        int rc = path_shortest(w, r->desc.radius - 0.01, r->x, r->y, r->goal_x, r->goal_y, &len,
                               NULL, NULL, 0);
        if (rc != PATH_OK) {
            fail_msg("%s: robot %s has no way to its goal", w->name, r->name);
        }
        assert_true(len >= hypot(r->goal_x - r->x, r->goal_y - r->y) - 1e-6);
    }
}

static void check_round_trip(const world_t *w)
{
    char *t = world_to_string(w);
    assert_non_null(t);
    world_t back;
    char err[WORLD_ERR_MAX];
    if (world_parse(&back, t, w->name, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    char *t2 = world_to_string(&back);
    assert_string_equal(t, t2);
    free(t);
    free(t2);
    world_free(&back);
}

static void test_valid_and_passable(void **state)
{
    (void)state;
    for (int f = 0; f < suite_n_families(); f++) {
        for (int sp = 0; sp < SUITE_N_SPLITS; sp++) {
            for (uint32_t k = 0; k < N_PER_SPLIT; k++) {
                world_t w;
                char err[WORLD_ERR_MAX];
                uint32_t seed = suite_seed((suite_split)sp, k);
                if (suite_world(&w, f, seed, err, sizeof err) != 0) {
                    fail_msg("%s", err);
                }
                char want[WORLD_NAME_MAX];
                snprintf(want, sizeof want, "%s-%lu", suite_family_name(f), (unsigned long)seed);
                assert_string_equal(w.name, want);
                assert_true(w.n_robots >= 1);
                check_round_trip(&w);
                check_passable(&w);
                world_free(&w);
            }
        }
    }
}

/* Each family's first worlds face every one of the four directions. */
static void test_all_directions(void **state)
{
    (void)state;
    for (int f = 0; f < suite_n_families(); f++) {
        int seen[4] = {0};
        for (uint32_t k = 0; k < 80; k++) {
            world_t w;
            char err[WORLD_ERR_MAX];
            assert_int_equal(suite_world(&w, f, suite_seed(SUITE_TEST, k), err, sizeof err), 0);
            /* the last robot: in overtake r2 crosses the whole world */
            const world_robot *r = &w.robot[w.n_robots - 1];
            double dx = r->goal_x - r->x, dy = r->goal_y - r->y;
            seen[fabs(dx) >= fabs(dy) ? (dx > 0 ? 0 : 1) : (dy > 0 ? 2 : 3)] = 1;
            world_free(&w);
        }
        if (!(seen[0] && seen[1] && seen[2] && seen[3])) {
            fail_msg("%s: not every direction in 80 worlds", suite_family_name(f));
        }
    }
}

static void test_families_and_robots(void **state)
{
    (void)state;
    assert_true(suite_n_families() >= 8);
    /* the multi-robot families have 2..8 robots, the others one */
    static const struct {
        const char *name;
        int lo, hi;
        const char *model;
    } want[] = {{"doors", 1, 1, "pioneer2dx"},   {"clutter-lm", 1, 1, "labmate"},
                {"head-on", 2, 2, "pioneer2dx"}, {"junction", 2, 4, "pioneer2dx"},
                {"swap", 4, 8, "pioneer2dx"},    {"overtake", 2, 2, "pioneer2dx"}};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++) {
        int f = suite_family_find(want[i].name);
        assert_true(f >= 0);
        int lo = 99, hi = 0;
        for (uint32_t k = 0; k < 40; k++) {
            world_t w;
            char err[WORLD_ERR_MAX];
            assert_int_equal(suite_world(&w, f, suite_seed(SUITE_TRAIN, k), err, sizeof err), 0);
            lo = w.n_robots < lo ? w.n_robots : lo;
            hi = w.n_robots > hi ? w.n_robots : hi;
            assert_string_equal(w.robot[0].desc.model, want[i].model);
            world_free(&w);
        }
        assert_int_equal(lo, want[i].lo);
        assert_int_equal(hi, want[i].hi);
    }
    assert_int_equal(suite_family_find("gen"), -1);
    assert_int_equal(suite_family_find(NULL), -1);
}

static void test_splits_and_names(void **state)
{
    (void)state;
    assert_int_equal(suite_seed(SUITE_TRAIN, 0), 1u);
    assert_int_equal(suite_seed(SUITE_VALIDATION, 0), 1000001u);
    assert_int_equal(suite_seed(SUITE_TEST, 41), 2000042u);
    assert_int_equal(suite_split_of(1), SUITE_TRAIN);
    assert_int_equal(suite_split_of(999999), SUITE_TRAIN);
    assert_int_equal(suite_split_of(1000000), -1);
    assert_int_equal(suite_split_of(1000001), SUITE_VALIDATION);
    assert_int_equal(suite_split_of(2999999), SUITE_TEST);
    assert_int_equal(suite_split_of(3000001), -1);
    assert_int_equal(suite_split_of(0), -1);
    /* a split's last world is still its own: the ranges are disjoint */
    for (int sp = 0; sp < SUITE_N_SPLITS; sp++) {
        assert_int_equal(suite_split_of(suite_seed((suite_split)sp, 0)), sp);
        assert_int_equal(suite_split_of(suite_seed((suite_split)sp, SUITE_SPLIT_SPAN - 2)), sp);
    }
    assert_int_equal(suite_split_parse("train"), SUITE_TRAIN);
    assert_int_equal(suite_split_parse("val"), SUITE_VALIDATION);
    assert_int_equal(suite_split_parse("validation"), SUITE_VALIDATION);
    assert_int_equal(suite_split_parse("test"), SUITE_TEST);
    assert_int_equal(suite_split_parse("Test"), -1);
    assert_string_equal(suite_split_name(SUITE_TEST), "test");

    int f;
    uint32_t s;
    assert_int_equal(suite_parse_world_name("clutter-lm-2000001", &f, &s), 1);
    assert_string_equal(suite_family_name(f), "clutter-lm");
    assert_int_equal(s, 2000001u);
    assert_int_equal(suite_parse_world_name("head-on-7", &f, &s), 1);
    assert_string_equal(suite_family_name(f), "head-on");
    assert_int_equal(suite_parse_world_name("head-on", NULL, NULL), 0);
    assert_int_equal(suite_parse_world_name("doors-07", NULL, NULL), 0);
    assert_int_equal(suite_parse_world_name("doors-0", NULL, NULL), 0);
    assert_int_equal(suite_parse_world_name("doors-4294967296", NULL, NULL), 0);
    assert_int_equal(suite_parse_world_name("door-5", NULL, NULL), 0);
    assert_int_equal(suite_parse_world_name("doors-5x", NULL, NULL), 0);
    /* world_load_arg takes the names wherever it takes a built-in one */
    world_t w;
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_load_arg(&w, "swap-1000003", err, sizeof err), 0);
    assert_string_equal(w.name, "swap-1000003");
    assert_non_null(world_builtin_summary("swap-1000003"));
    world_free(&w);
}

static void test_builtin_suites(void **state)
{
    (void)state;
    suite_def s;
    char err[256];
    assert_int_equal(suite_builtin(&s, "nav", err, sizeof err), 0);
    assert_int_equal(s.n, suite_n_families());
    uint32_t test_worlds = 0;
    for (int i = 0; i < s.n; i++) {
        test_worlds += s.count[i][SUITE_TEST];
        assert_true(s.count[i][SUITE_VALIDATION] > 0);
    }
    assert_true(test_worlds >= 1000);
    suite_def single, multi;
    assert_int_equal(suite_builtin(&single, "single", err, sizeof err), 0);
    assert_int_equal(suite_builtin(&multi, "multi", err, sizeof err), 0);
    assert_int_equal(single.n + multi.n, s.n);
    assert_string_equal(suite_family_name(multi.family[0]), "head-on");
    assert_int_equal(suite_builtin(&s, "navv", err, sizeof err), -1);
    assert_non_null(strstr(err, "no built-in suite 'navv'"));
    assert_int_equal(suite_load_arg(&s, "no-such-suite", err, sizeof err), -2);
}

static void test_suite_files(void **state)
{
    (void)state;
    suite_def s;
    char err[256];
    const char *good = "# a small suite\r\n"
                       "suite small\r\n"
                       "family doors test 5 validation 3\n"
                       "family swap   # defaults\n"
                       "family posts train 0\n";
    assert_int_equal(suite_parse(&s, good, "s.suite", err, sizeof err), 0);
    assert_string_equal(s.name, "small");
    assert_int_equal(s.n, 3);
    assert_int_equal(s.count[0][SUITE_TEST], 5u);
    assert_int_equal(s.count[0][SUITE_VALIDATION], 3u);
    assert_int_equal(s.count[1][SUITE_TEST], 100u);
    assert_int_equal(s.count[2][SUITE_TRAIN], 0u);
    static const struct {
        const char *text, *msg;
    } bad[] = {
        {"suite a\nfamily dors\n", "s.suite:2: unknown family"},
        {"suite a\nfamily doors\nfamily doors\n", "s.suite:3: family listed twice"},
        {"suite a\nfamily doors tests 4\n", "s.suite:2: expected train, validation or test"},
        {"suite a\nfamily doors test\n", "s.suite:2: expected a count"},
        {"suite a\nfamily doors test -1\n", "s.suite:2: expected a count"},
        {"suite a\nfamily doors test 1000000\n", "s.suite:2: expected a count"},
        {"suite a\nsuite b\n", "s.suite:2: a second suite line"},
        {"suite a b\n", "s.suite:1: expected 'suite NAME'"},
        {"suite a/b\n", "s.suite:1: expected 'suite NAME'"},
        {"family doors\n", "no suite line"},
        {"suite a\n", "no family"},
        {"suite a\nworld x\n", "s.suite:2: expected 'suite NAME' or 'family"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(suite_parse(&s, bad[i].text, "s.suite", err, sizeof err), -1);
        if (strstr(err, bad[i].msg) == NULL) {
            fail_msg("'%s': got '%s', expected '%s'", bad[i].text, err, bad[i].msg);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_seed_same_world), cmocka_unit_test(test_valid_and_passable),
        cmocka_unit_test(test_all_directions),       cmocka_unit_test(test_families_and_robots),
        cmocka_unit_test(test_splits_and_names),     cmocka_unit_test(test_builtin_suites),
        cmocka_unit_test(test_suite_files),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
