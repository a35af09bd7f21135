/* test_nav_step.c: the whole control step on the default (expert) rules. */
#include "test_util.h"

#include <string.h>

#include "firmware/nav/nav.h"
#include "firmware/nav/nav_rules.h"
#include "test_nav_util.h"

/* The shared Pioneer with the acceleration limit raised, so that one step
 * shows the rules' command. */
static nav_def_t fast_pioneer_def(void)
{
    nav_def_t d = pioneer_def();
    d.accel_max = q16(100);
    return d;
}

static void step_at(nav_ctrl_t *c, nav_sensors_t *s, nav_command_t *cmd)
{
    nav_step(c, s, cmd);
    s->t_ms += 100;
    nav_step(c, s, cmd); /* the second step has a dt for the drive */
}

static void test_init_checks(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = fast_pioneer_def();
    assert_int_equal(nav_init(&c, &d), NAV_OK);
    nav_def_t bad = d;
    bad.base[NAV_BL] = NULL;
    assert_int_equal(nav_init(&c, &bad), NAV_ERR_NULL);
    bad = d;
    bad.groups.n_groups = 2; /* the rules take three groups */
    bad.right_group = 1;
    assert_int_equal(nav_init(&c, &bad), NAV_ERR_SHAPE);
    bad = d;
    bad.right_group = 3;
    assert_int_equal(nav_init(&c, &bad), NAV_ERR_GROUPS);
    bad = d;
    bad.wheel_base_m = 0;
    assert_int_equal(nav_init(&c, &bad), NAV_ERR_PARAM);
    assert_int_equal(nav_init(NULL, &d), NAV_ERR_NULL);
    /* The host defuzzifies any output (the sweep), a chain or not; only a
     * chain-only build refuses it (test_fz_chain_only). */
    fz_engine_t unchained = nav_default_BL;
    unchained.chain_outputs = 0;
    bad = d;
    bad.base[NAV_BL] = &unchained;
    assert_int_equal(fz_defuzz_supported(&unchained), 1);
    assert_int_equal(nav_init(&c, &bad), NAV_OK);
    fz_engine_t gridless = nav_default_BG; /* and infers without a grid */
    gridless.rule_grid = NULL;
    gridless.grid_inputs = 0;
    bad = d;
    bad.base[NAV_BG] = &gridless;
    assert_int_equal(fz_infer_supported(&gridless), 1);
    assert_int_equal(nav_init(&c, &bad), NAV_OK);
}

/* Every limit that must not be negative is refused when it is, alone
 * (nav_check tests them in one OR), at -1 and at the most negative value. */
static void test_init_refuses_each_negative(void **state)
{
    (void)state;
    nav_ctrl_t c;
    const int32_t bad_values[2] = {-1, INT32_MIN};
    for (int v = 0; v < 2; v++) {
        for (int f = 0; f < 13; f++) {
            nav_def_t d = fast_pioneer_def();
            int32_t x = bad_values[v];
            switch (f) {
            case 0: d.v_max = x; break;
            case 1: d.w_max_deg = x; break;
            case 2: d.wheel_max = x; break;
            case 3: d.accel_max = x; break;
            case 4: d.goal_tolerance_m = x; break;
            case 5: d.leave_step_m = x; break;
            case 6: d.guard.sin_step_q14 = (int16_t)(v == 0 ? -1 : INT16_MIN); break;
            case 7: d.guard.half_width_m = x; break;
            case 8: d.guard.stop_gap_m = x; break;
            case 9: d.guard.backoff_m = x; break;
            case 10: d.guard.backoff_speed = x; break;
            case 11: d.wheel_base_m = v == 0 ? 0 : x; break;
            default: d.range_max_m = v == 0 ? 0 : x; break;
            }
            if (nav_init(&c, &d) != NAV_ERR_PARAM) {
                fail_msg("field %d at %d accepted", f, (int)x);
            }
        }
    }
    nav_def_t d = fast_pioneer_def();
    d.guard.cos_step_q14 = 0;
    assert_int_equal(nav_init(&c, &d), NAV_ERR_PARAM);
    d = fast_pioneer_def();
    d.guard.n_beams = NAV_GUARD_MAX_BEAMS + 1;
    assert_int_equal(nav_init(&c, &d), NAV_ERR_PARAM);
    d = fast_pioneer_def();
    d.fixed_base = NAV_N_BASES;
    assert_int_equal(nav_init(&c, &d), NAV_ERR_PARAM);
    d = fast_pioneer_def();
    assert_int_equal(nav_init(&c, &d), NAV_OK);
}

/* nav_default_def writes every byte, whatever was there before. */
static void test_default_def_fills_all(void **state)
{
    (void)state;
    nav_def_t a, b;
    memset(&a, 0xA5, sizeof a);
    memset(&b, 0x00, sizeof b);
    nav_default_def(&a);
    nav_default_def(&b);
    assert_memory_equal(&a, &b, sizeof a);
    assert_int_equal(a.guard.enabled, 1);
    assert_int_equal(a.guard.n_beams, 0);
    assert_int_equal(a.groups.n_groups, 3);
    assert_int_equal(a.right_group, 2);
    assert_int_equal(a.wheel_base_m, FX_Q16_RATIO(33, 100));
    assert_null(a.base[NAV_BG]);
}

/* nav_reset after a run leaves the state of a fresh nav_init, goal kept. */
static void test_reset_as_fresh(void **state)
{
    (void)state;
    nav_def_t d = fast_pioneer_def();
    nav_ctrl_t run, fresh;
    memset(&run, 0x5A, sizeof run);
    memset(&fresh, 0xC3, sizeof fresh);
    assert_int_equal(nav_init(&run, &d), NAV_OK);
    assert_int_equal(nav_init(&fresh, &d), NAV_OK);
    nav_set_goal(&run, q16(3), q16(1));
    nav_set_goal(&fresh, q16(3), q16(1));
    nav_command_t cmd;
    for (uint32_t t = 1000; t < 3000; t += 100) {
        nav_sensors_t s = open_space(t);
        s.sonar[3] = q16(0.4); /* something ahead: the guard and the selector work */
        step_at(&run, &s, &cmd);
    }
    nav_reset(&run);
    assert_memory_equal(&run.sel, &fresh.sel, sizeof run.sel);
    assert_int_equal(run.range.narrow_for_ms, 0);
    assert_int_equal(run.range.halved, 0);
    assert_memory_equal(&run.drive, &fresh.drive, sizeof run.drive);
    assert_int_equal(run.last_t_ms, 0);
    assert_int_equal(run.goal_dist, 0);
    assert_memory_equal(run.in, fresh.in, sizeof run.in);
    assert_int_equal(run.guard_mem.n, 0);
    assert_int_equal(run.have_t, 0);
    assert_int_equal(run.goal_x, q16(3));
    assert_memory_equal(&run.def, &fresh.def, sizeof run.def);
}

static void test_goal_ahead_left_right(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = fast_pioneer_def();
    assert_int_equal(nav_init(&c, &d), NAV_OK);
    nav_command_t cmd;
    nav_sensors_t s = open_space(1000);

    nav_set_goal(&c, q16(5), 0);
    step_at(&c, &s, &cmd);
    assert_int_equal(cmd.status, NAV_RUNNING);
    assert_int_equal(cmd.base, NAV_BG);
    assert_true(dbl(cmd.v) > 0.3);
    assert_near(dbl(cmd.w_deg), 0, 1);
    assert_near(dbl(cmd.goal_dist), 5, 1e-3);

    nav_set_goal(&c, 0, q16(5)); /* 90 degrees left */
    step_at(&c, &s, &cmd);
    assert_near(dbl(cmd.goal_bearing_deg), 90, 0.01);
    assert_true(dbl(cmd.w_deg) > 30);
    assert_true(dbl(cmd.right) > dbl(cmd.left));

    s.theta_deg = q16(180); /* now the same goal is on the right */
    nav_set_goal(&c, 0, q16(-5));
    step_at(&c, &s, &cmd);
    assert_near(dbl(cmd.goal_bearing_deg), 90, 0.01);
    s.theta_deg = 0;
    step_at(&c, &s, &cmd);
    assert_near(dbl(cmd.goal_bearing_deg), -90, 0.01);
    assert_true(dbl(cmd.w_deg) < -30);
}

static void test_wall_ahead_slows_and_turns(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = fast_pioneer_def();
    nav_init(&c, &d);
    nav_set_goal(&c, q16(5), 0);
    nav_sensors_t s = open_space(0);
    for (int i = 2; i <= 5; i++) {
        s.sonar[i] = q16(0.25);
    }
    s.sonar[0] = q16(0.4); /* left is close too: turn right */
    nav_command_t cmd;
    step_at(&c, &s, &cmd);
    assert_true(dbl(cmd.v) < 0.1);
    assert_true(dbl(cmd.w_deg) < -30);
}

static void test_bumper_stops_first(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = fast_pioneer_def();
    nav_init(&c, &d);
    nav_set_goal(&c, q16(5), 0);
    nav_sensors_t s = open_space(0);
    nav_command_t cmd;
    step_at(&c, &s, &cmd);
    assert_true(dbl(cmd.v) > 0.3);
    s.bumpers = 0x4u;
    s.t_ms += 100;
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.status, NAV_BUMPED);
    assert_int_equal(cmd.v, 0);
    assert_int_equal(cmd.left, 0);
    assert_int_equal(cmd.right, 0);
    /* released: starts again from standstill under the acceleration limit */
    c.def.accel_max = q16(0.5);
    s.bumpers = 0;
    s.t_ms += 100;
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.status, NAV_RUNNING);
    assert_near(dbl(cmd.v), 0.05, 1e-3);
}

static void test_at_goal_stops(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = fast_pioneer_def();
    nav_init(&c, &d);
    nav_set_goal(&c, q16(1), q16(1));
    nav_sensors_t s = open_space(0);
    s.x = q16(0.9);
    s.y = q16(1.1);
    nav_command_t cmd;
    step_at(&c, &s, &cmd);
    assert_int_equal(cmd.status, NAV_AT_GOAL);
    assert_int_equal(cmd.v, 0);
    assert_int_equal(cmd.w_deg, 0);
}

static void test_selector_switches_in_step(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = fast_pioneer_def();
    nav_init(&c, &d);
    nav_set_goal(&c, q16(10), 0);
    nav_sensors_t s = open_space(0);
    nav_command_t cmd;
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.base, NAV_BG);
    /* The robot is pushed away from the goal, which is now to its left. */
    s.x = q16(-0.2);
    s.theta_deg = q16(-60);
    s.t_ms += 100;
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.base, NAV_BL);
    s.x = q16(0.1);
    s.t_ms += 100;
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.base, NAV_BG);
}

static void test_narrow_corridor_halves_range(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = fast_pioneer_def();
    nav_init(&c, &d);
    nav_set_goal(&c, q16(10), 0);
    nav_sensors_t s = open_space(0);
    s.sonar[0] = s.sonar[1] = q16(0.6);
    s.sonar[6] = s.sonar[7] = q16(0.6);
    nav_command_t cmd;
    for (int i = 0; i < 25; i++) {
        nav_step(&c, &s, &cmd);
        s.t_ms += 100;
    }
    assert_int_equal(c.range.halved, 1);
    assert_int_equal(c.in[1], 2 * q16(0.6)); /* the left reading, doubled */
    assert_int_equal(c.in[2], q16(3));   /* no echo: the full range */
}

static void test_random_inputs_stay_in_limits(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = fast_pioneer_def();
    d.accel_max = q16(0.5);
    nav_init(&c, &d);
    test_rng_t g = {42};
    nav_sensors_t s = open_space(0);
    nav_command_t cmd;
    for (int i = 0; i < 100000; i++) {
        if (i % 1000 == 0) {
            nav_set_goal(&c, (fx_q16_t)test_rng_next(&g) >> 8, (fx_q16_t)test_rng_next(&g) >> 8);
        }
        for (int k = 0; k < 8; k++) {
            uint64_t r = test_rng_next(&g);
            s.sonar[k] = (r % 10 == 0) ? NAV_NO_ECHO : (fx_q16_t)(r % (6u << 16));
        }
        s.x = (fx_q16_t)test_rng_next(&g) >> 8;
        s.y = (fx_q16_t)test_rng_next(&g) >> 8;
        s.theta_deg = (fx_q16_t)test_rng_next(&g);
        s.bumpers = (test_rng_next(&g) % 100 == 0) ? 1u : 0u;
        s.t_ms += (uint32_t)(test_rng_next(&g) % 300);
        nav_step(&c, &s, &cmd);
        assert_true(cmd.v >= -d.v_max && cmd.v <= d.v_max);
        assert_true(fx_q16_abs(cmd.left) <= d.wheel_max && fx_q16_abs(cmd.right) <= d.wheel_max);
        assert_true(fx_q16_abs(cmd.w_deg) <= d.w_max_deg + q16(0.01));
        assert_true(cmd.base < NAV_N_BASES);
    }
}

static void test_timestamp_wraps(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = fast_pioneer_def();
    d.accel_max = q16(0.5);
    nav_init(&c, &d);
    nav_set_goal(&c, q16(5), 0);
    nav_sensors_t s = open_space(UINT32_MAX - 49);
    nav_command_t cmd;
    nav_step(&c, &s, &cmd);
    s.t_ms += 100; /* wraps to 50 */
    nav_step(&c, &s, &cmd);
    assert_near(dbl(cmd.v), 0.05, 1e-3); /* dt was 100 ms, not ~4e9 */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_checks),
        cmocka_unit_test(test_init_refuses_each_negative),
        cmocka_unit_test(test_default_def_fills_all),
        cmocka_unit_test(test_reset_as_fresh),
        cmocka_unit_test(test_goal_ahead_left_right),
        cmocka_unit_test(test_wall_ahead_slows_and_turns),
        cmocka_unit_test(test_bumper_stops_first),
        cmocka_unit_test(test_at_goal_stops),
        cmocka_unit_test(test_selector_switches_in_step),
        cmocka_unit_test(test_narrow_corridor_halves_range),
        cmocka_unit_test(test_random_inputs_stay_in_limits),
        cmocka_unit_test(test_timestamp_wraps),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
