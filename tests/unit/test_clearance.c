/*
 * test_clearance.c: distances to a world's obstacles (clearance.h): each
 * kind of obstacle from outside, inside and on its surface, the bounds, and
 * the nearest of many (the bounding-box skip must not hide a nearer one).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include "host/simulator/clearance.h"

static world_t world_of(const char *text)
{
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_parse(&w, text, "t.world", err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    return w;
}

static double dist(const world_t *w, double x, double y)
{
    clear_index *ci = clear_build(w);
    assert_non_null(ci);
    double d = clear_dist(ci, x, y);
    clear_free(ci);
    return d;
}

static void test_each_kind(void **state)
{
    (void)state;
    world_t w = world_of("world t\nbounds 20 20\nwall 2 2 2 6\nbox 10 10 2 1 90\n"
                         "circle 15 5 0.5\npolygon 5 14 8 14 8 17 7 15\n");
    assert_true(fabs(dist(&w, 3, 4) - 1.0) < 1e-9);       /* beside the wall */
    assert_true(fabs(dist(&w, 2, 8) - 2.0) < 1e-9);       /* beyond its end */
    assert_true(fabs(dist(&w, 10, 12.5) - 1.5) < 1e-9);   /* the box turned: 1 x 2 */
    assert_true(dist(&w, 10, 10.5) == 0.0);               /* inside it */
    assert_true(fabs(dist(&w, 15, 7) - 1.5) < 1e-9);      /* the circle */
    assert_true(dist(&w, 15, 5.2) == 0.0);
    assert_true(fabs(dist(&w, 6, 13) - 1.0) < 1e-9);      /* the polygon's lower edge */
    assert_true(dist(&w, 7.5, 14.5) == 0.0);
    assert_true(fabs(dist(&w, 19.5, 19.7) - 0.3) < 1e-9); /* the bounds */
    assert_true(dist(&w, -1, 5) == 0.0);
    world_free(&w);
}

static void test_nearest_of_many(void **state)
{
    (void)state;
    /* a big box whose bounding box is near, and a small post that is nearer */
    world_t w = world_of("world t\nbounds 30 30\nbox 15 20 20 2 30\ncircle 15 12 0.1\n"
                         "circle 15 9 0.1\n");
    assert_true(fabs(dist(&w, 15, 10) - 0.9) < 1e-9);
    world_free(&w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_each_kind),
        cmocka_unit_test(test_nearest_of_many),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
