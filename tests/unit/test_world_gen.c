/*
 * test_world_gen.c: generated worlds (world_gen.h): the same seed gives the
 * same world and other seeds other worlds; every world of the first
 * thousand seeds is valid, survives a write and a parse, and has a way
 * through for a disc just narrower than the narrowest gap; all four
 * directions and all three barrier kinds occur; names and ranges; refusals.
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
#include "host/simulator/world.h"
#include "host/simulator/world_gen.h"

#define N_SEEDS 1000u

static char *gen_text(uint32_t seed)
{
    world_t w;
    world_gen_def d = world_gen_default_def();
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_gen(&w, &d, seed, err, sizeof err), 0);
    char *t = world_to_string(&w);
    assert_non_null(t);
    world_free(&w);
    return t;
}

static void test_same_seed_same_world(void **state)
{
    (void)state;
    char *prev = NULL;
    for (uint32_t s = 1; s <= 50; s++) {
        char *a = gen_text(s), *b = gen_text(s);
        assert_string_equal(a, b);
        if (prev != NULL) {
            assert_string_not_equal(a, prev);
        }
        free(prev);
        free(b);
        prev = a;
    }
    free(prev);
    char *big = gen_text(UINT32_MAX);
    assert_non_null(strstr(big, "world gen-4294967295\n"));
    free(big);
}

/* The travel direction of a world: 0 east, 1 west, 2 north, 3 south. */
static int direction(const world_robot *r)
{
    double dx = r->goal_x - r->x, dy = r->goal_y - r->y;
    if (fabs(dx) > fabs(dy)) {
        return dx > 0 ? 0 : 1;
    }
    return dy > 0 ? 2 : 3;
}

static void test_every_world_valid_and_passable(void **state)
{
    (void)state;
    world_gen_def d = world_gen_default_def();
    int dirs[4] = {0}, doors = 0, rows = 0, pillars = 0;
    char err[WORLD_ERR_MAX];
    for (uint32_t s = 0; s < N_SEEDS; s++) {
        world_t w, back;
        if (world_gen(&w, &d, s, err, sizeof err) != 0) {
            fail_msg("seed %u: %s", s, err);
        }
        char name[WORLD_NAME_MAX];
        snprintf(name, sizeof name, "gen-%u", s);
        assert_string_equal(w.name, name);
        assert_int_equal(w.n_robots, 1);
        assert_true(w.width == 10.0 && w.height == 10.0);
        /* the written world is the world */
        char *t = world_to_string(&w);
        assert_non_null(t);
        if (world_parse(&back, t, name, err, sizeof err) != 0) {
            fail_msg("seed %u: %s", s, err);
        }
        char *t2 = world_to_string(&back);
        assert_string_equal(t, t2);
        free(t);
        free(t2);
        world_free(&back);
        /* a disc 1 cm narrower than the narrowest gap gets through */
        const world_robot *r = &w.robot[0];
        double len = 0;
        int rc = path_shortest(&w, d.gap_min_m / 2 - 0.005, r->x, r->y, r->goal_x, r->goal_y,
                               &len, NULL, NULL, 0);
        if (rc != PATH_OK) {
            fail_msg("seed %u: no path for a %.3f m disc (%d)", s, d.gap_min_m - 0.01, rc);
        }
        assert_true(len >= hypot(r->goal_x - r->x, r->goal_y - r->y) - 1e-9);
        /* and the goal lies across the room, within 90 degrees of the heading */
        assert_true(hypot(r->goal_x - r->x, r->goal_y - r->y) >= 7.4);
        double bearing = atan2(r->goal_y - r->y, r->goal_x - r->x) * 180.0 / M_PI - r->deg;
        bearing = fmod(bearing + 540.0, 360.0) - 180.0;
        assert_true(fabs(bearing) <= 90.0 + 1e-3);
        dirs[direction(r)]++;
        int thin = 0, circles = 0, thick = 0;
        for (int i = 0; i < w.n_obj; i++) {
            const world_obj *o = &w.obj[i];
            if (o->kind == WORLD_BOX && (fabs(o->w - 0.12) < 1e-9 || fabs(o->h - 0.12) < 1e-9)) {
                thin++;
            } else if (o->kind == WORLD_BOX) {
                thick++;
            } else {
                assert_int_equal(o->kind, WORLD_CIRCLE);
                circles++;
            }
        }
        doors += thin > 0;
        pillars += thick > 0;
        rows += circles > d.max_posts;
        world_free(&w);
    }
    for (int k = 0; k < 4; k++) {
        assert_true(dirs[k] > (int)N_SEEDS / 8);
    }
    assert_true(doors > (int)N_SEEDS / 5);
    assert_true(pillars > (int)N_SEEDS / 5);
    assert_true(rows > (int)N_SEEDS / 5);
}

static void test_names(void **state)
{
    (void)state;
    uint32_t s = 7;
    assert_true(world_gen_parse_name("gen-0", &s) && s == 0);
    assert_true(world_gen_parse_name("gen-17", &s) && s == 17);
    assert_true(world_gen_parse_name("gen-4294967295", &s) && s == UINT32_MAX);
    static const char *const bad[] = {
        "gen-", "gen-01", "gen-4294967296", "gen-99999999999", "gen-1x", "gen--1",
        "gen-+1", "Gen-1", "gen1", "gen-1.world", "open",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        s = 7;
        assert_false(world_gen_parse_name(bad[i], &s));
        assert_int_equal(s, 7);
    }
    assert_false(world_gen_parse_name(NULL, &s));

    /* ranges */
    uint32_t lo = 9, hi = 9;
    assert_int_equal(world_gen_parse_range("gen:1", &lo, &hi), 1);
    assert_true(lo == 1 && hi == 1);
    assert_int_equal(world_gen_parse_range("gen:100", &lo, &hi), 1);
    assert_true(lo == 1 && hi == 100);
    assert_int_equal(world_gen_parse_range("gen:7-8", &lo, &hi), 1);
    assert_true(lo == 7 && hi == 8);
    assert_int_equal(world_gen_parse_range("gen:0-4294967295", &lo, &hi), 1);
    assert_true(lo == 0 && hi == UINT32_MAX);
    static const char *const bad_ranges[] = {
        "gen:0", "gen:5-2", "gen:", "gen:1-", "gen:-3", "gen:4294967296", "gen:1-4294967296",
        "gen:x", "gen:1-2-3", "gen:1 ", "gen:+1",
    };
    for (size_t i = 0; i < sizeof bad_ranges / sizeof bad_ranges[0]; i++) {
        lo = hi = 9;
        if (world_gen_parse_range(bad_ranges[i], &lo, &hi) != -1) {
            fail_msg("range '%s' accepted", bad_ranges[i]);
        }
        assert_true(lo == 9 && hi == 9);
    }
    assert_int_equal(world_gen_parse_range("gen-1", &lo, &hi), 0);
    assert_int_equal(world_gen_parse_range("open", &lo, &hi), 0);
    assert_int_equal(world_gen_parse_range(NULL, &lo, &hi), 0);

    /* the names work wherever a built-in world's name does */
    world_t a, b;
    char err[WORLD_ERR_MAX];
    world_gen_def d = world_gen_default_def();
    assert_int_equal(world_gen(&a, &d, 12, err, sizeof err), 0);
    assert_int_equal(world_load_arg(&b, "gen-12", err, sizeof err), 0);
    char *ta = world_to_string(&a), *tb = world_to_string(&b);
    assert_string_equal(ta, tb);
    free(tb);
    world_free(&b);
    assert_int_equal(world_builtin(&b, "gen-12", err, sizeof err), 0);
    tb = world_to_string(&b);
    assert_string_equal(ta, tb);
    free(ta);
    free(tb);
    world_free(&a);
    world_free(&b);
    assert_non_null(world_builtin_summary("gen-3"));
    assert_null(world_builtin_summary("gen-03"));
    /* not a generated name: read as a file, which is not there */
    assert_int_equal(world_load_arg(&b, "gen-03", err, sizeof err), -1);
    assert_non_null(strstr(err, "gen-03"));
    assert_int_equal(world_builtin(&b, "gen-x", err, sizeof err), -1);
    assert_non_null(strstr(err, "builtin:gen-x:0: no such built-in world"));
}

static void test_other_definitions(void **state)
{
    (void)state;
    char err[WORLD_ERR_MAX];
    world_t w;
    /* a larger room for a larger robot */
    world_gen_def d = world_gen_default_def();
    d.size_m = 16;
    d.gap_min_m = 1.4;
    d.gap_max_m = 2.0;
    d.max_posts = 10;
    d.model = "labmate";
    for (uint32_t s = 0; s < 100; s++) {
        if (world_gen(&w, &d, s, err, sizeof err) != 0) {
            fail_msg("seed %u: %s", s, err);
        }
        const world_robot *r = &w.robot[0];
        assert_int_equal(path_shortest(&w, d.gap_min_m / 2 - 0.005, r->x, r->y, r->goal_x,
                                       r->goal_y, NULL, NULL, NULL, 0),
                         PATH_OK);
        world_free(&w);
    }
    /* no posts, no spread: the gaps sit on the line */
    d = world_gen_default_def();
    d.max_posts = 0;
    d.gap_spread_m = 0;
    assert_int_equal(world_gen(&w, &d, 3, err, sizeof err), 0);
    world_free(&w);
}

static void test_refusals(void **state)
{
    (void)state;
    static const struct {
        const char *field;
        double value;
        const char *msg;
    } bad[] = {
        {"size", 7.9, "gen-5:0: size_m out of range; expected 8..50 m"},
        {"size", 51, "size_m out of range"},
        {"size", NAN, "size_m out of range"},
        {"gap_max", 0.8, "gap_max_m out of range; expected gap_min_m..size_m / 4"},
        {"gap_max", 2.6, "gap_max_m out of range"},
        {"spread", -0.1, "gap_spread_m out of range; expected 0..size_m / 4"},
        {"posts", -1, "max_posts out of range; expected 0..64"},
        {"posts", 65, "max_posts out of range"},
        {"gap_min", 0.6, "gap_min_m below the robot's diameter + 0.1 m"},
    };
    char err[WORLD_ERR_MAX];
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        world_gen_def d = world_gen_default_def();
        if (strcmp(bad[i].field, "size") == 0) {
            d.size_m = bad[i].value;
        } else if (strcmp(bad[i].field, "gap_max") == 0) {
            d.gap_max_m = bad[i].value;
        } else if (strcmp(bad[i].field, "spread") == 0) {
            d.gap_spread_m = bad[i].value;
        } else if (strcmp(bad[i].field, "posts") == 0) {
            d.max_posts = (int)bad[i].value;
        } else {
            d.gap_min_m = bad[i].value;
        }
        world_t w;
        err[0] = '\0';
        assert_int_equal(world_gen(&w, &d, 5, err, sizeof err), -1);
        if (strstr(err, bad[i].msg) == NULL) {
            fail_msg("case %zu: '%s' lacks '%s'", i, err, bad[i].msg);
        }
        assert_int_equal(w.n_obj, 0);
        assert_int_equal(w.n_robots, 0);
        assert_null(w.obj);
    }
    world_gen_def d = world_gen_default_def();
    d.model = "tank";
    world_t w;
    assert_int_equal(world_gen(&w, &d, 5, err, sizeof err), -1);
    assert_non_null(strstr(err, "expected pioneer2dx or labmate"));
    assert_int_equal(w.n_obj, 0);
    d.model = NULL;
    assert_int_equal(world_gen(&w, &d, 5, err, sizeof err), -1);
    /* the default labmate does not fit the default 0.9 m gaps */
    d = world_gen_default_def();
    d.model = "labmate";
    assert_int_equal(world_gen(&w, &d, 5, err, sizeof err), -1);
    assert_non_null(strstr(err, "below the robot's diameter"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_seed_same_world),
        cmocka_unit_test(test_every_world_valid_and_passable),
        cmocka_unit_test(test_names),
        cmocka_unit_test(test_other_definitions),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
