/* test_nav_drive.c: wheel speeds under the speed and acceleration limits. */
#include "test_util.h"

#include "firmware/nav/nav.h"

static nav_def_t def(void)
{
    nav_def_t d;
    nav_default_def(&d);
    d.wheel_base_m = q16(0.4);
    d.v_max = q16(1);
    d.w_max_deg = q16(180);
    d.wheel_max = q16(1);
    d.accel_max = q16(100); /* effectively none */
    return d;
}

static void test_kinematics(void **state)
{
    (void)state;
    nav_def_t d = def();
    nav_drive_t dr = {0};
    nav_command_t c;
    /* 90 deg/s = pi/2 rad/s; half the base 0.2 m: +-0.314159 m/s. */
    nav_drive_update(&dr, &d, q16(0.5), q16(90), 100, &c);
    assert_near(dbl(c.left), 0.5 - M_PI / 10, 2e-4);
    assert_near(dbl(c.right), 0.5 + M_PI / 10, 2e-4);
    assert_near(dbl(c.v), 0.5, 1e-4);
    assert_near(dbl(c.w_deg), 90, 0.05);
}

static void test_wheel_limit_keeps_curvature(void **state)
{
    (void)state;
    nav_def_t d = def();
    d.wheel_max = q16(0.5);
    nav_drive_t dr = {0};
    nav_command_t c;
    nav_drive_update(&dr, &d, q16(0.8), q16(90), 100, &c);
    double l = 0.8 - M_PI / 10, r = 0.8 + M_PI / 10, k = 0.5 / r;
    assert_near(dbl(c.right), 0.5, 1e-4);
    assert_near(dbl(c.left), l * k, 2e-4);
    /* the turning radius v/w is unchanged */
    assert_near(dbl(c.v) / (dbl(c.w_deg) * M_PI / 180), 0.8 / (M_PI / 2), 1e-3);
}

static void test_speed_limits(void **state)
{
    (void)state;
    nav_def_t d = def();
    d.v_max = q16(0.3);
    d.w_max_deg = q16(30);
    nav_drive_t dr = {0};
    nav_command_t c;
    nav_drive_update(&dr, &d, q16(5), q16(-400), 100, &c);
    assert_near(dbl(c.v), 0.3, 1e-4);
    assert_near(dbl(c.w_deg), -30, 0.05);
    nav_drive_update(&dr, &d, FX_Q16_MIN, FX_Q16_MAX, 100, &c);
    assert_near(dbl(c.v), -0.3, 1e-4);
    assert_near(dbl(c.w_deg), 30, 0.05);
}

static void test_acceleration_limit(void **state)
{
    (void)state;
    nav_def_t d = def();
    d.accel_max = q16(0.5); /* 0.05 m/s per 100 ms */
    nav_drive_t dr = {0};
    nav_command_t c;
    for (int i = 1; i <= 10; i++) {
        nav_drive_update(&dr, &d, q16(1), 0, 100, &c);
        assert_near(dbl(c.left), 0.05 * i, 1e-4);
        assert_near(dbl(c.right), 0.05 * i, 1e-4);
    }
    /* No time passed: no change at all. */
    nav_drive_update(&dr, &d, 0, 0, 0, &c);
    assert_near(dbl(c.v), 0.5, 1e-4);
    /* A turn request from speed: the wheel limit first scales the target
     * (right 1.0, left (0.5 - 0.2 pi) / (0.5 + 0.2 pi)); then the larger
     * change (left's) is cut to the limit and right's by the same factor. */
    nav_drive_update(&dr, &d, q16(0.5), q16(180), 100, &c);
    double tl = (0.5 - 0.2 * M_PI) / (0.5 + 0.2 * M_PI), tr = 1.0;
    double k = 0.05 / fabs(tl - 0.5);
    assert_near(dbl(c.left) - 0.5, -0.05, 1e-4);
    assert_near(dbl(c.right) - 0.5, (tr - 0.5) * k, 1e-4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_kinematics),
        cmocka_unit_test(test_wheel_limit_keeps_curvature),
        cmocka_unit_test(test_speed_limits),
        cmocka_unit_test(test_acceleration_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
