/* test_ctl_guard.c: the clearance guard's configuration from a robot's
 * description (ctl_guard_def): the beams it watches, in order, and the
 * body's outline for turning on the spot, against the footprints of
 * hal_robot.c worked out by hand. */
#include <string.h>

#include "test_util.h"

#include "hal/hal.h"
#include "host/control/ctl.h"
#include "hal/hal_robot.h"
#include "hal/hal_nav.h"

/* A Pioneer 2DX: the six front sonars nearest ahead first, then the two
 * side sonars at +-90 degrees (beside the body: only for turning); its
 * outline reaches 0.2 m ahead, 0.225 m at the front corners, 0.206 m
 * beside and 0.282 m at the long rear corners. */
static void test_pioneer(void **state)
{
    (void)state;
    hal_robot_desc r = hal_robot_pioneer2dx();
    nav_guard_def_t g = ctl_guard_def(&r);
    static const uint8_t order[8] = {3, 4, 2, 5, 1, 6, 0, 7};
    assert_int_equal(g.n_beams, 8);
    for (int k = 0; k < 8; k++) {
        assert_int_equal(g.beam[k].sensor, order[k]);
        assert_int_equal(g.beam[k].range_dm, 50);
    }
    assert_int_equal(g.beam[6].cos_q7, 0);
    assert_int_equal(g.beam[6].sin_q7, 127);
    static const uint8_t body[NAV_GUARD_SECTORS] = {21, 23, 21, 29, 28, 29, 21, 23};
    for (int k = 0; k < NAV_GUARD_SECTORS; k++) {
        assert_int_equal(g.body_cm[k], body[k]);
    }
    assert_true(g.front_m == hal_to_q16(0.185));
}

/* A Labmate: nine of its 13 sonars within 90 degrees of ahead, the nearest
 * ahead first, as many on the left as on the right (0, +-15, +-30, +-45,
 * +-60 degrees: with eight, the ninth of equal heading was left out, and
 * the Labmate saw 60 degrees to its left and 45 to its right); an octagon
 * round its axle, 0.38 m to a side and 0.485 m to a corner: the sectors
 * with corners reach farther. */
static void test_labmate(void **state)
{
    (void)state;
    hal_robot_desc r = hal_robot_labmate();
    nav_guard_def_t g = ctl_guard_def(&r);
    assert_int_equal(g.n_beams, 9);
    assert_int_equal(g.beam[0].cos_q7, 127);
    int left = 0, right = 0;
    for (int k = 0; k < g.n_beams; k++) {
        left += g.beam[k].sin_q7 > 0;
        right += g.beam[k].sin_q7 < 0;
        assert_true(g.beam[k].cos_q7 >= 63); /* within 60 degrees of ahead */
    }
    assert_int_equal(left, 4);
    assert_int_equal(right, 4);
    for (int k = 0; k < NAV_GUARD_SECTORS; k++) {
        assert_int_equal(g.body_cm[k], k % 2 == 0 ? 42 : 49);
    }
}

/* A round robot (no footprint): its radius all round. */
static void test_round(void **state)
{
    (void)state;
    hal_robot_desc r = hal_robot_pioneer2dx();
    r.n_footprint = 0;
    r.radius = 0.25;
    nav_guard_def_t g = ctl_guard_def(&r);
    for (int k = 0; k < NAV_GUARD_SECTORS; k++) {
        assert_int_equal(g.body_cm[k], 25);
    }
}

/* The progress line's words for what a step did, the most telling first. */
static void test_status_words(void **state)
{
    (void)state;
    char buf[64];
    nav_command_t c;
    memset(&c, 0, sizeof c);
    assert_string_equal(ctl_status_str(&c, buf, sizeof buf), "free");
    c.guard = NAV_GUARD_LIMITED;
    c.v_limit = hal_to_q16(0.25);
    assert_string_equal(ctl_status_str(&c, buf, sizeof buf), "guard: slowed to 0.25 m/s");
    c.turn_held = 2;
    assert_string_equal(ctl_status_str(&c, buf, sizeof buf), "guard: turn right held");
    c.guard = NAV_GUARD_BACKOFF;
    assert_string_equal(ctl_status_str(&c, buf, sizeof buf), "guard: backing off");
    c.escaping = 1;
    assert_string_equal(ctl_status_str(&c, buf, sizeof buf), "escaping: held by the guard");
    c.searching = 2;
    assert_string_equal(ctl_status_str(&c, buf, sizeof buf),
                        "stuck: searching the other side (2)");
    c.guard = NAV_GUARD_TURNING;
    c.w_deg = -hal_to_q16(30.0);
    assert_string_equal(ctl_status_str(&c, buf, sizeof buf),
                        "guard: turning right on the spot to get out");
    c.w_deg = hal_to_q16(30.0);
    assert_string_equal(ctl_status_str(&c, buf, sizeof buf),
                        "guard: turning left on the spot to get out");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pioneer),
        cmocka_unit_test(test_labmate),
        cmocka_unit_test(test_round),
        cmocka_unit_test(test_status_words),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
