/* test_nav_guard_out.c: turning out of where the guard holds a robot whose
 * rules do not turn (nav_guard_out.c): after NAV_HELD_STEPS still steps
 * the robot turns on the spot, to the side chosen when the count completed,
 * and says so; not while something is within the body's swing beside it,
 * not while the rules turn or the guard lets it go, not without a body
 * outline; and in nav_step, a robot held in front of a box turns until it
 * is let go. */
#include <string.h>

#include "test_util.h"

#include "firmware/nav/nav.h"
#include "firmware/nav/nav_guard_mem.h"
#include "test_nav_util.h"

enum { LEFT_GROUP = 0, RIGHT_GROUP = 2 };

/* A Pioneer (test_nav_util.h: sonars 0,1 left, 2..5 front, 6,7 right)
 * watching three beams: sonar 2 ahead at (0.17, 0), sonar 0 at 90 degrees
 * at (0.07, 0.14), sonar 7 at -90 degrees at (0.07, -0.14); its outline
 * reaches 0.28 m behind, so the swing is 0.28 + 0.05 + 0.05 = 0.38 m. */
static nav_def_t boxed(void)
{
    static const uint8_t pioneer[NAV_GUARD_SECTORS] = {20, 23, 21, 28, 28, 28, 21, 23};
    nav_def_t d = pioneer_def();
    nav_guard_def_t *g = &d.guard;
    g->n_beams = 3;
    g->beam[0] = (nav_guard_beam_t){2, 17, 0, 127, 0, 50};
    g->beam[1] = (nav_guard_beam_t){0, 7, 14, 0, 127, 50};
    g->beam[2] = (nav_guard_beam_t){7, 7, -14, 0, -127, 50};
    for (int k = 0; k < NAV_GUARD_SECTORS; k++) {
        g->body_cm[k] = pioneer[k];
    }
    return d;
}

/* A controller on d whose sides read left and right (the group inputs and
 * the side beams' readings in reading[]). */
static void setup(nav_ctrl_t *c, const nav_def_t *d, double left, double right,
                  fx_q16_t *reading)
{
    assert_int_equal(nav_init(c, d), NAV_OK);
    c->in[1 + LEFT_GROUP] = q16(left);
    c->in[1 + RIGHT_GROUP] = q16(right);
    reading[0] = q16(0.45);
    reading[1] = q16(left);
    reading[2] = q16(right);
}

/* The forward guard's verdict: held at a standstill. */
static nav_command_t held(void)
{
    nav_command_t cmd;
    memset(&cmd, 0, sizeof cmd);
    cmd.guard = NAV_GUARD_LIMITED;
    cmd.v_limit = 0;
    return cmd;
}

/* One call with the rules asking (v, w); returns the command's guard state. */
static nav_guard_state_t out_step(nav_ctrl_t *c, const fx_q16_t *reading, double v_asked,
                                  double w_asked, nav_command_t cmd, fx_q16_t *v, fx_q16_t *w)
{
    *v = q16(v_asked);
    *w = q16(w_asked);
    nav_guard_turn_out(c, reading, v, w, &cmd);
    return cmd.guard;
}

static void test_turns_after_the_count(void **state)
{
    (void)state;
    nav_def_t d = boxed();
    nav_ctrl_t c;
    fx_q16_t reading[NAV_GUARD_MAX_BEAMS], v, w;
    assert_true(nav_guard_swing(&d.guard) >= q16(0.379) &&
                nav_guard_swing(&d.guard) <= q16(0.381));
    setup(&c, &d, 1.5, 0.9, reading);
    for (uint32_t k = 0; k < NAV_HELD_STEPS; k++) {
        assert_int_equal(out_step(&c, reading, 0.3, 10, held(), &v, &w), NAV_GUARD_LIMITED);
        assert_true(v == q16(0.3) && w == q16(10)); /* the rules' own, while counting */
    }
    /* the count is complete: on the spot, to the left (it reads farther) */
    assert_int_equal(out_step(&c, reading, 0.3, 10, held(), &v, &w), NAV_GUARD_TURNING);
    assert_true(v == 0 && w == NAV_OUT_TURN_DEG_S);
    /* the side stays chosen though the right now reads farther */
    c.in[1 + RIGHT_GROUP] = q16(2.5);
    assert_int_equal(out_step(&c, reading, 0.2, -20, held(), &v, &w), NAV_GUARD_TURNING);
    assert_true(v == 0 && w == NAV_OUT_TURN_DEG_S);
    /* let go: the rules drive again, and the count starts afresh */
    nav_command_t free_cmd = held();
    free_cmd.v_limit = q16(0.3);
    assert_int_equal(out_step(&c, reading, 0.3, 10, free_cmd, &v, &w), NAV_GUARD_LIMITED);
    assert_true(v == q16(0.3) && w == q16(10));
    assert_int_equal(c.sel.still_steps, 0);
    for (uint32_t k = 0; k < NAV_HELD_STEPS; k++) {
        (void)out_step(&c, reading, 0.3, 0, held(), &v, &w);
    }
    assert_int_equal(out_step(&c, reading, 0.3, 0, held(), &v, &w), NAV_GUARD_TURNING);
    assert_true(w == -NAV_OUT_TURN_DEG_S); /* the right reads farther now */
}

/* What stops the count: the rules turning, the guard letting go or backing
 * off, something within the swing beside, no body outline. */
static void test_what_stops_it(void **state)
{
    (void)state;
    nav_def_t d = boxed();
    nav_ctrl_t c;
    fx_q16_t reading[NAV_GUARD_MAX_BEAMS], v, w;
    setup(&c, &d, 1.5, 0.9, reading);
    for (uint32_t k = 0; k < 3u * NAV_HELD_STEPS; k++) {
        double turn = k % 2 == 0 ? 30 : -30; /* turning, either way */
        assert_int_equal(out_step(&c, reading, 0.3, turn, held(), &v, &w), NAV_GUARD_LIMITED);
        assert_true(w == q16(turn));
    }
    nav_command_t slow = held();
    slow.v_limit = NAV_HELD_SPEED; /* slow, but not held */
    nav_command_t back = held();
    back.guard = NAV_GUARD_BACKOFF;
    back.v_limit = -q16(0.1);
    for (uint32_t k = 0; k < 3u * NAV_HELD_STEPS; k++) {
        (void)out_step(&c, reading, 0.3, 0, held(), &v, &w);
        nav_command_t other = k % 2 == 0 ? slow : back;
        assert_int_equal(out_step(&c, reading, 0.3, 0, other, &v, &w), other.guard);
        assert_true(v == q16(0.3) && w == 0);
    }
    /* the right side beam within the swing (0.37 < 0.38): it waits */
    setup(&c, &d, 1.5, 0.37, reading);
    for (uint32_t k = 0; k < 3u * NAV_HELD_STEPS; k++) {
        assert_int_equal(out_step(&c, reading, 0.3, 0, held(), &v, &w), NAV_GUARD_LIMITED);
    }
    reading[2] = q16(0.39); /* just beyond: it counts */
    for (uint32_t k = 0; k < NAV_HELD_STEPS; k++) {
        (void)out_step(&c, reading, 0.3, 0, held(), &v, &w);
    }
    assert_int_equal(out_step(&c, reading, 0.3, 0, held(), &v, &w), NAV_GUARD_TURNING);
    /* no body outline: turning is not watched, so nothing turns the robot */
    for (int k = 0; k < NAV_GUARD_SECTORS; k++) {
        d.guard.body_cm[k] = 0;
    }
    setup(&c, &d, 1.5, 0.9, reading);
    assert_true(nav_guard_swing(&d.guard) == 0);
    for (uint32_t k = 0; k < 3u * NAV_HELD_STEPS; k++) {
        assert_int_equal(out_step(&c, reading, 0.3, 0, held(), &v, &w), NAV_GUARD_LIMITED);
    }
}

/* In nav_step: square in front of a box 0.39 m ahead of the axle that
 * only the guard sees (sonar 8, in no group: the rules see open space and
 * drive straight at the goal beyond it; BL and BR are the default BG as
 * well), the robot is held, then turns on the spot and says so; with the
 * guard off nothing turns it. */
static void test_in_nav_step(void **state)
{
    (void)state;
    nav_def_t d = boxed();
    d.base[NAV_BL] = &nav_default_BG;
    d.base[NAV_BR] = &nav_default_BG;
    d.guard.beam[0].sensor = 8;
    nav_ctrl_t c;
    assert_int_equal(nav_init(&c, &d), NAV_OK);
    nav_set_goal(&c, q16(5), 0);
    nav_sensors_t s = open_space(0);
    s.n_sonar = 9;
    s.sonar[8] = q16(0.22);
    nav_command_t cmd;
    uint32_t turning = 0, first = 0;
    for (uint32_t k = 0; k < 4u * NAV_HELD_STEPS; k++) {
        s.t_ms = 100u * k;
        nav_step(&c, &s, &cmd);
        assert_true(cmd.v <= 0); /* never into the box */
        if (cmd.guard == NAV_GUARD_TURNING) {
            first = turning++ == 0 ? k : first;
            assert_true(cmd.w_deg != 0 && cmd.v == 0);
        }
    }
    assert_true(turning > 0);
    assert_int_equal(first, NAV_HELD_STEPS); /* held first, for the count */
    d.guard.enabled = 0;
    assert_int_equal(nav_init(&c, &d), NAV_OK);
    nav_set_goal(&c, q16(5), 0);
    for (uint32_t k = 0; k < 4u * NAV_HELD_STEPS; k++) {
        s.t_ms = 100u * k;
        nav_step(&c, &s, &cmd);
        assert_int_not_equal(cmd.guard, NAV_GUARD_TURNING);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_turns_after_the_count),
        cmocka_unit_test(test_what_stops_it),
        cmocka_unit_test(test_in_nav_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
