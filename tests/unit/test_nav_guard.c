/* test_nav_guard.c: the clearance guard (nav_guard.c) against the same
 * geometry computed by hand in double precision: the bound ahead, readings
 * beside the corridor, backing off, the guard off or without beams, IR
 * beams, the bound shrinking with the distance, and nav_step with it. */
#include "test_util.h"

#include "firmware/nav/nav.h"
#include "firmware/nav/nav_guard_mem.h"
#include "firmware/nav/nav_rules.h"
#include "test_nav_util.h"

/* Two sonars: 0 straight ahead at (0.17, 0), 1 at 50 degrees at (0.11, 0.12);
 * IR 0 straight ahead at (0.18, 0). */
static nav_def_t guarded(void)
{
    nav_def_t d = default_rules_def(0x2u, 0x1u, 0x4u);
    d.accel_max = q16(0.5);
    nav_guard_def_t *g = &d.guard;
    g->n_beams = 3;
    g->beam[0] = (nav_guard_beam_t){0, 17, 0, 127, 0, 50};
    g->beam[1] = (nav_guard_beam_t){1, 11, 12, 82, 98, 50};
    g->beam[2] = (nav_guard_beam_t){NAV_GUARD_IR, 18, 0, 127, 0, 8};
    return d;
}

/* One guard step with no memory and the robot standing before it. */
static void apply(const nav_def_t *d, const nav_sensors_t *s, uint32_t dt, fx_q16_t *v,
                  nav_command_t *cmd)
{
    nav_guard_mem_t mem = {0};
    nav_drive_t still = {0, 0};
    nav_guard_apply(&mem, d, &still, s, dt, v, cmd);
}

static nav_sensors_t nothing_seen(void)
{
    nav_sensors_t s = {0};
    s.n_sonar = 3;
    s.n_ir = 1;
    for (int i = 0; i < 3; i++) {
        s.sonar[i] = NAV_NO_ECHO;
    }
    s.ir[0] = NAV_NO_ECHO;
    return s;
}

/* c set up with d and a goal at (gx, gy). */
static void start(nav_ctrl_t *c, const nav_def_t *d, double gx, double gy)
{
    assert_int_equal(nav_init(c, d), NAV_OK);
    nav_set_goal(c, q16(gx), q16(gy));
}

/* The bound by hand: a reading r on the forward sonar (axis 127/128, the
 * edges 12.5 degrees off it) leaves d = the arc's nearest x - front - gap. */
static double bound_ahead(double r, double a, double t)
{
    double c = 127.0 / 128.0;
    double edge = c * cos(12.5 * M_PI / 180.0);
    double d = fmax(0.0, 0.17 + r * fmin(edge, c) - 0.2 - 0.2);
    return sqrt(a * t * a * t + 2.0 * a * d) - a * t;
}

static void test_bound_ahead(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    nav_sensors_t s = nothing_seen();
    nav_command_t cmd;
    s.sonar[0] = q16(2.0);
    fx_q16_t v = q16(2.0);
    apply(&d, &s, 100, &v, &cmd);
    assert_int_equal(cmd.guard, NAV_GUARD_LIMITED);
    assert_near(dbl(cmd.v_limit), bound_ahead(2.0, 0.5, 0.1), 2e-3);
    assert_int_equal(v, cmd.v_limit);
    /* slower than the bound: the rules' speed stands */
    v = q16(0.3);
    apply(&d, &s, 100, &v, &cmd);
    assert_int_equal(cmd.guard, NAV_GUARD_FREE);
    assert_int_equal(v, q16(0.3));
    /* dt 0 counts as 100 ms; a longer reaction gives a lower bound */
    fx_q16_t v0 = q16(2.0), v3 = q16(2.0);
    apply(&d, &s, 0, &v0, &cmd);
    assert_near(dbl(v0), bound_ahead(2.0, 0.5, 0.1), 2e-3);
    apply(&d, &s, 300, &v3, &cmd);
    assert_near(dbl(v3), bound_ahead(2.0, 0.5, 0.3), 2e-3);
    assert_true(v3 < v0);
    /* within the stop gap (0.2 m read 0.17 m ahead of the axle, the front at
     * 0.2: 0.16 m ahead of it): stop, but still turn (only v is touched) */
    s.sonar[0] = q16(0.2);
    v = q16(0.4);
    apply(&d, &s, 100, &v, &cmd);
    assert_int_equal(v, 0);
    assert_int_equal(cmd.guard, NAV_GUARD_LIMITED);
}

static void test_bound_shrinks_with_distance(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    nav_sensors_t s = nothing_seen();
    nav_command_t cmd;
    fx_q16_t last = FX_Q16_MAX;
    for (int mm = 5000; mm >= 150; mm -= 50) {
        s.sonar[0] = (fx_q16_t)((int64_t)mm * 65536 / 1000);
        fx_q16_t v = q16(5.0);
        apply(&d, &s, 100, &v, &cmd);
        assert_true(v <= last);
        assert_true(v >= 0);
        /* never more than it can shed before the reading, by hand */
        assert_true(dbl(v) <= bound_ahead(mm / 1000.0, 0.5, 0.1) + 2e-3);
        last = v;
    }
    assert_int_equal(last, 0);
}

static void test_beside_is_not_ahead(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    nav_sensors_t s = nothing_seen();
    nav_command_t cmd;
    /* sonar 1 at 50 degrees, 1 m: its beam at that range lies 0.73 m and
     * more to the left, far outside the 0.24 m corridor */
    s.sonar[1] = q16(1.0);
    fx_q16_t v = q16(1.0);
    apply(&d, &s, 100, &v, &cmd);
    assert_int_equal(cmd.guard, NAV_GUARD_FREE);
    assert_int_equal(v, q16(1.0));
    /* at 0.15 m its beam's right edge reaches y = 0.21: in the corridor */
    s.sonar[1] = q16(0.15);
    apply(&d, &s, 100, &v, &cmd);
    assert_int_equal(cmd.guard, NAV_GUARD_LIMITED);
    assert_int_equal(v, 0);
}

static void test_backoff(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    nav_sensors_t s = nothing_seen();
    nav_command_t cmd;
    s.sonar[1] = q16(0.10); /* nearer than backoff_m 0.12, beside or ahead alike */
    fx_q16_t v = q16(0.5);
    apply(&d, &s, 100, &v, &cmd);
    assert_int_equal(cmd.guard, NAV_GUARD_BACKOFF);
    assert_int_equal(v, -d.guard.backoff_speed);
    /* the IR beam counts too */
    s.sonar[1] = NAV_NO_ECHO;
    s.ir[0] = q16(0.05);
    v = q16(0.5);
    apply(&d, &s, 100, &v, &cmd);
    assert_int_equal(cmd.guard, NAV_GUARD_BACKOFF);
}

static void test_off_or_blind(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    nav_sensors_t s = nothing_seen();
    nav_command_t cmd;
    s.sonar[0] = q16(0.05);
    fx_q16_t v = q16(0.5);
    d.guard.enabled = 0; /* the paper's controller */
    apply(&d, &s, 100, &v, &cmd);
    assert_int_equal(cmd.guard, NAV_GUARD_FREE);
    assert_int_equal(cmd.v_limit, NAV_NO_ECHO);
    assert_int_equal(v, q16(0.5));
    d = guarded();
    d.guard.n_beams = 0; /* no beams: nothing to watch */
    apply(&d, &s, 100, &v, &cmd);
    assert_int_equal(v, q16(0.5));
    /* a beam naming a sensor the robot lacks reads nothing */
    d = guarded();
    s.n_sonar = 0;
    s.n_ir = 0;
    apply(&d, &s, 100, &v, &cmd);
    assert_int_equal(cmd.guard, NAV_GUARD_FREE);
    assert_int_equal(v, q16(0.5));
}

static void test_in_nav_step(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    d.accel_max = q16(100); /* so that one step shows the command */
    nav_ctrl_t c;
    start(&c, &d, 10, 0);
    nav_sensors_t s = nothing_seen();
    /* the goal straight ahead, and something just ahead that only the IR
     * sees (no group holds it: the rules drive on as in the open) */
    s.ir[0] = q16(0.25);
    nav_command_t cmd;
    nav_step(&c, &s, &cmd);
    s.t_ms += 100;
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.guard, NAV_GUARD_LIMITED);
    assert_true(cmd.v <= cmd.v_limit);
    assert_int_equal(cmd.escaping, 0);
    fx_q16_t guarded_v = cmd.v;
    d.guard.enabled = 0;
    start(&c, &d, 10, 0);
    s.t_ms = 0;
    nav_step(&c, &s, &cmd);
    s.t_ms += 100;
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.guard, NAV_GUARD_FREE);
    assert_true(cmd.v > guarded_v); /* the rules alone drive on faster */
    /* a bumper or the goal stop it with the guard free */
    s.bumpers = 1;
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.status, NAV_BUMPED);
    assert_int_equal(cmd.guard, NAV_GUARD_FREE);
}

/* A 5 mm post dead ahead of a Pioneer falls between its 10-degree beams
 * within 0.62 m: the guard remembers it, carried by the robot's motion,
 * and forgets it once a beam sees past it, or once it is behind the axle
 * or out beside the corridor. */
static void test_memory(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    nav_guard_mem_t mem = {0};
    nav_drive_t moving = {q16(0.3), q16(0.3)}, still = {0, 0};
    nav_sensors_t s = nothing_seen();
    nav_command_t cmd;
    s.sonar[0] = q16(0.5); /* seen at 0.5 m: in the way, and near enough to keep */
    fx_q16_t v = q16(0.3);
    nav_guard_apply(&mem, &d, &still, &s, 100, &v, &cmd);
    assert_int_equal(mem.n, 1);
    fx_q16_t first = cmd.v_limit;
    /* then the beam reads nothing nearer than the far wall: it sees past */
    s.sonar[0] = q16(4.0);
    v = q16(0.3);
    nav_guard_apply(&mem, &d, &still, &s, 100, &v, &cmd);
    assert_int_equal(mem.n, 0);
    /* seen again, then lost from sight (as between two beams: here the
     * sensors are missing this step, which is no evidence), the robot
     * moving on 0.03 m */
    s.sonar[0] = q16(0.5);
    nav_guard_apply(&mem, &d, &still, &s, 100, &v, &cmd);
    s.n_sonar = 0;
    s.n_ir = 0;
    v = q16(1.0);
    nav_guard_apply(&mem, &d, &moving, &s, 100, &v, &cmd);
    assert_int_equal(mem.n, 1);
    assert_int_equal(cmd.guard, NAV_GUARD_LIMITED);
    assert_true(cmd.v_limit < first); /* 3 cm nearer now */
    /* turning on the spot carries it out beside the corridor: after 50
     * degrees it is still near (0.49 m to the right), after 90 gone */
    nav_drive_t turning = {q16(-0.5), q16(0.5)}; /* 1 m/s apart on a 0.33 m base: 17 deg/0.1 s */
    for (int k = 0; k < 3; k++) {
        nav_guard_apply(&mem, &d, &turning, &s, 100, &v, &cmd);
    }
    assert_int_equal(mem.n, 1);
    for (int k = 0; k < 3; k++) {
        nav_guard_apply(&mem, &d, &turning, &s, 100, &v, &cmd);
    }
    assert_int_equal(mem.n, 0);
    /* an IR beam that reads no echo clears only what lies within its range
     * (0.8 m): the point 0.44 m before it goes */
    s.n_ir = 1;
    s.n_sonar = 3;
    s.sonar[0] = q16(0.5);
    nav_guard_apply(&mem, &d, &still, &s, 100, &v, &cmd);
    assert_int_equal(mem.n, 1);
    s.n_sonar = 0;
    nav_guard_apply(&mem, &d, &still, &s, 100, &v, &cmd);
    assert_int_equal(mem.n, 0);
    s.n_ir = 0;
    /* driven past: behind the axle */
    s.n_sonar = 3;
    s.sonar[0] = q16(0.5);
    nav_guard_apply(&mem, &d, &still, &s, 100, &v, &cmd);
    s.n_sonar = 0;
    nav_drive_t fast = {q16(3.0), q16(3.0)};
    nav_guard_apply(&mem, &d, &fast, &s, 300, &v, &cmd); /* 0.9 m on */
    assert_int_equal(mem.n, 0);
    /* a point the front has reached (0.085 m ahead of the axle, inside the
     * body) was a spurious echo or a corner turned past: no beam can see
     * past it now, and kept it would hold the robot for ever */
    s.n_sonar = 3;
    s.sonar[0] = q16(0.5);
    nav_guard_apply(&mem, &d, &still, &s, 100, &v, &cmd);
    s.n_sonar = 0;
    nav_guard_apply(&mem, &d, &fast, &s, 140, &v, &cmd); /* 0.42 m on: 0.03 m before the front */
    assert_int_equal(mem.n, 1);
    nav_guard_apply(&mem, &d, &fast, &s, 50, &v, &cmd); /* 0.15 m more */
    assert_int_equal(mem.n, 0);
    /* what is far is not kept: it will be seen again */
    s.n_sonar = 3;
    s.sonar[0] = q16(2.0);
    nav_guard_apply(&mem, &d, &still, &s, 100, &v, &cmd);
    assert_int_equal(mem.n, 0);
    /* nav_reset forgets */
    nav_ctrl_t c;
    assert_int_equal(nav_init(&c, &d), NAV_OK);
    c.guard_mem.n = 2;
    nav_reset(&c);
    assert_int_equal(c.guard_mem.n, 0);
}

/* The guard on turning on the spot: a Pioneer-like outline (the rear
 * reaching 0.28 m, the sides 0.21) and a sonar looking left from (0.07,
 * 0.14). Something 0.16 m beside it (0.3 m from the axle) is out of reach
 * of the side and the front corner but not of the rear corner, which a
 * turn to the right swings forward into it: that turn stops, the turn to
 * the left stays free; 0.1 m beside it, the side itself is within the
 * margin and both stop. Moving on, far readings, the guard off or no
 * outline leave the turn alone. */
static void test_turn_on_the_spot(void **state)
{
    (void)state;
    static const uint8_t pioneer[NAV_GUARD_SECTORS] = {20, 23, 21, 28, 28, 28, 21, 23};
    nav_def_t d = guarded();
    d.guard.beam[3] = (nav_guard_beam_t){3, 7, 14, 0, 127, 50}; /* in no group */
    d.guard.n_beams = 4;
    for (int k = 0; k < NAV_GUARD_SECTORS; k++) {
        d.guard.body_cm[k] = pioneer[k];
    }
    nav_sensors_t s = nothing_seen();
    s.n_sonar = 4;
    nav_command_t cmd;
    s.sonar[3] = q16(0.16);
    fx_q16_t w = q16(-30), still = 0, moving = q16(0.2);
    nav_guard_turn(&d, &s, still, &w, &cmd);
    assert_true(w == 0);
    assert_int_equal(cmd.turn_held, 2);
    w = q16(30);
    nav_guard_turn(&d, &s, still, &w, &cmd);
    assert_true(w == q16(30));
    assert_int_equal(cmd.turn_held, 0);
    s.sonar[3] = q16(0.10);
    nav_guard_turn(&d, &s, still, &w, &cmd);
    assert_true(w == 0);
    assert_int_equal(cmd.turn_held, 1);
    /* the rear's margin is the wider (0.10 m, not 0.05): 0.20 m on the
     * left side sonar is 0.347 m from the axle, beyond the rear corner's
     * 0.28 m with 0.05 m but within it with 0.10 m: a turn to the right,
     * which swings the rear towards it, stops; a turn to the left, which
     * swings the front (0.23 m), does not. 0.26 m (0.405 m) stops neither. */
    s.sonar[3] = q16(0.20);
    w = q16(-30);
    nav_guard_turn(&d, &s, still, &w, &cmd);
    assert_true(w == 0);
    assert_int_equal(cmd.turn_held, 2);
    w = q16(30);
    nav_guard_turn(&d, &s, still, &w, &cmd);
    assert_true(w == q16(30));
    s.sonar[3] = q16(0.26);
    w = q16(-30);
    nav_guard_turn(&d, &s, still, &w, &cmd);
    assert_true(w == q16(-30));
    assert_int_equal(cmd.turn_held, 0);
    s.sonar[3] = q16(0.10);
    /* driving on (an arc, not a turn on the spot), a far reading, no
     * outline, the guard off: free */
    w = q16(-30);
    nav_guard_turn(&d, &s, moving, &w, &cmd);
    assert_true(w == q16(-30) && moving == q16(0.2));
    /* a tight circle (0.05 m/s at 60 deg/s: a radius of 0.05 m, within
     * half the body's reach with the margin, 0.34 m) sweeps like a turn on
     * the spot */
    fx_q16_t creeping = q16(0.05);
    w = q16(-60);
    nav_guard_turn(&d, &s, creeping, &w, &cmd);
    assert_true(w == 0 && creeping == q16(0.05));
    w = q16(-30);
    s.sonar[3] = q16(0.6);
    nav_guard_turn(&d, &s, still, &w, &cmd);
    assert_true(w == q16(-30));
    s.sonar[3] = q16(0.10);
    nav_def_t off = d;
    off.guard.enabled = 0;
    nav_guard_turn(&off, &s, still, &w, &cmd);
    assert_true(w == q16(-30));
    nav_def_t blind = d;
    for (int k = 0; k < NAV_GUARD_SECTORS; k++) {
        blind.guard.body_cm[k] = 0;
    }
    nav_guard_turn(&blind, &s, still, &w, &cmd);
    assert_true(w == q16(-30));
    assert_int_equal(cmd.turn_held, 0);
    /* in nav_step: the rules turn right on the spot (a wall 0.2 m ahead on
     * the IR, so the forward guard holds the robot, and near on the left,
     * the goal to the right), and the rear is in the way: the command
     * neither drives nor turns that way */
    nav_ctrl_t c;
    start(&c, &d, 0, -5); /* the goal to the right */
    s.ir[0] = q16(0.2);
    s.sonar[0] = q16(0.3);
    s.sonar[1] = q16(0.25);
    s.sonar[3] = q16(0.16);
    s.t_ms = 100;
    nav_command_t nc;
    nav_step(&c, &s, &nc);
    assert_true(nc.v <= 0);
    assert_true(nc.w_deg >= 0);
    assert_int_equal(nc.turn_held, 2);
}

/* The speed below which a turn counts as on the spot, as nav_guard_turn.c
 * had it before it was written in unsigned arithmetic (text,
 * docs/firmware.md): fx_q16_mul of the turn in rad/s and the body's reach
 * with the 0.05 m margin, halved. */
static fx_q16_t sweep_speed_signed(fx_q16_t w_deg, fx_q16_t reach)
{
    fx_q16_t w_rad = (fx_q16_t)(((int64_t)fx_q16_abs(w_deg) * 1144) / 65536);
    return fx_q16_mul(w_rad, reach) / 2;
}

/* The guard holds a turn exactly when |v| is below that speed: for every
 * body reach a byte of centimetres gives (a round outline: the side sonar's
 * origin, 0.16 m from the axle, is within it from 11 cm on, so both turns
 * are blocked) and turns from edge values and a random sweep of int32,
 * at |v| = the speed and one below, either sign. */
static void test_turn_sweep_speed(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    d.guard.beam[3] = (nav_guard_beam_t){3, 7, 14, 0, 127, 50};
    d.guard.n_beams = 4;
    nav_sensors_t s = nothing_seen();
    s.n_sonar = 4;
    s.sonar[3] = 0;
    const fx_q16_t edges[] = {0, 1, -1, 57, -57, q16(30), q16(-30), q16(90), q16(-90),
                              FX_Q16_MAX, FX_Q16_MIN, FX_Q16_MIN + 1};
    uint32_t rng = 12345;
    long held = 0;
    for (int body = 11; body <= 255; body++) {
        for (int k = 0; k < NAV_GUARD_SECTORS; k++) {
            d.guard.body_cm[k] = (uint8_t)body;
        }
        fx_q16_t reach = (fx_q16_t)((body * 65536) / 100) + FX_Q16_RATIO(5, 100);
        for (int n = 0; n < 400; n++) {
            fx_q16_t w_deg = n < (int)(sizeof edges / sizeof edges[0]) ? edges[n] : 0;
            if (n >= (int)(sizeof edges / sizeof edges[0])) {
                rng = rng * 1664525u + 1013904223u;
                /* a quarter of the turns within 256 deg/s, the rest anywhere */
                w_deg = (n & 3) == 0 ? (fx_q16_t)rng : (fx_q16_t)((int32_t)rng >> 7);
            }
            fx_q16_t speed = sweep_speed_signed(w_deg, reach);
            const fx_q16_t vs[] = {speed, speed - 1, -speed, 1 - speed, 0, FX_Q16_MIN};
            for (size_t i = 0; i < sizeof vs / sizeof vs[0]; i++) {
                fx_q16_t w = w_deg;
                nav_command_t cmd;
                nav_guard_turn(&d, &s, vs[i], &w, &cmd);
                int want = w_deg != 0 && fx_q16_abs(vs[i]) < speed;
                if ((cmd.turn_held != 0) != want || (w == 0) != (want || w_deg == 0)) {
                    fail_msg("body %d cm, w %d, v %d: held %d, expected %d", body, (int)w_deg,
                             (int)vs[i], cmd.turn_held, want);
                }
                held += want;
            }
        }
    }
    assert_true(held > 100000); /* the threshold was met both ways */
}

/* A robot that makes no progress says so: a wall-following bout that
 * times out (3 steps here) leaves cmd.searching at 1 until the robot gets
 * 0.25 m nearer the goal than it has been. The pose is pushed away from
 * the goal (0, 0) step by step. */
static void test_stuck_says_so(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    d.wall_timeout_steps = 3;
    d.leave_step_m = 0; /* the way to the goal is free: it would leave */
    nav_ctrl_t c;
    start(&c, &d, 0, 0);
    nav_sensors_t s = nothing_seen();
    nav_command_t cmd;
    static const double x[] = {4.0, 4.1, 4.3, 4.3, 4.3, 4.3};
    for (int k = 0; k < 6; k++) {
        s.x = q16(x[k]);
        s.theta_deg = q16(180);
        s.t_ms = (uint32_t)(100 * k);
        nav_step(&c, &s, &cmd);
        assert_int_equal(cmd.searching, k < 4 ? 0 : 1);
    }
    s.x = q16(3.7);
    s.t_ms = 600;
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.searching, 0);
}

/* Held at a standstill in front of something the rules do not turn from
 * (only the IR sees it, 0.2 m ahead), the controller follows a wall after
 * NAV_HELD_STEPS steps and says so. */
static void test_held_escapes(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    nav_ctrl_t c;
    start(&c, &d, 10, 1);
    nav_sensors_t s = nothing_seen();
    s.ir[0] = q16(0.2);
    nav_command_t cmd;
    for (uint32_t k = 0; k + 1u < NAV_HELD_STEPS; k++) {
        nav_step(&c, &s, &cmd);
        assert_int_equal(cmd.base, NAV_BG);
        assert_int_equal(cmd.escaping, 0);
        s.t_ms += 100;
    }
    nav_step(&c, &s, &cmd); /* held the NAV_HELD_STEPS-th time: it says so */
    assert_int_equal(cmd.base, NAV_BG);
    assert_int_equal(cmd.escaping, 1);
    s.t_ms += 100;
    nav_step(&c, &s, &cmd); /* and follows the wall from the next step */
    assert_int_equal(cmd.base, NAV_BL); /* the goal a little to the left */
    assert_int_equal(cmd.escaping, 1);
}

/* The free way towards a bearing: the nearest of the beams within three
 * quarters of a beam (18.75 degrees) of it, or else of the nearest beam on
 * each side within 37.5 degrees, less the front (0.2) and the stopping gap
 * (0.2). */
static void test_free_towards(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    fx_q16_t reading[NAV_GUARD_MAX_BEAMS];
    nav_sensors_t s = nothing_seen();
    s.sonar[0] = q16(2.0);
    uint32_t present = nav_guard_read(&d.guard, &s, reading);
    /* straight ahead: sonar 0 at 2 m and the IR beam on the same axis,
     * which vouches for its 0.8 m range only: the nearer */
    assert_in_range(nav_guard_free_towards(&d.guard, reading, present, q16(5)), q16(0.399),
                    q16(0.401));
    s.n_ir = 0;
    present = nav_guard_read(&d.guard, &s, reading);
    assert_in_range(nav_guard_free_towards(&d.guard, reading, present, q16(5)), q16(1.599),
                    q16(1.601));
    s.sonar[0] = q16(0.3); /* nearer than the front and the gap */
    present = nav_guard_read(&d.guard, &s, reading);
    assert_true(nav_guard_free_towards(&d.guard, reading, present, q16(0)) <= 0);
    /* sonar 1 (axis 50.1 degrees) has no echo: its range, 5 m; it looks
     * 18.75 degrees either side of its axis */
    assert_in_range(nav_guard_free_towards(&d.guard, reading, present, q16(45)), q16(4.599),
                    q16(4.601));
    assert_in_range(nav_guard_free_towards(&d.guard, reading, present, q16(68)), q16(4.599),
                    q16(4.601));
    /* 30 degrees, between sonar 0 (30 off) and sonar 1 (20 off), both
     * within 37.5: the nearer of the two bounds the wedge */
    assert_true(nav_guard_free_towards(&d.guard, reading, present, q16(30)) <= 0);
    s.sonar[0] = q16(1.0);
    present = nav_guard_read(&d.guard, &s, reading);
    assert_in_range(nav_guard_free_towards(&d.guard, reading, present, q16(30)), q16(0.599),
                    q16(0.601));
    /* 80 degrees: sonar 1 on one side only; behind: nothing looks there */
    assert_true(nav_guard_free_towards(&d.guard, reading, present, q16(80)) <= 0);
    assert_true(nav_guard_free_towards(&d.guard, reading, present, q16(-120)) <= 0);
    /* a robot without sonar 1 */
    s.n_sonar = 1;
    present = nav_guard_read(&d.guard, &s, reading);
    assert_true(nav_guard_free_towards(&d.guard, reading, present, q16(50)) <= 0);
}

/* In nav_step: a wall follower that sees the way to the goal free goes
 * back to goal seeking. */
static void test_leaves_where_free(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    nav_ctrl_t c;
    start(&c, &d, 6, 0);
    nav_sensors_t s = nothing_seen();
    s.n_ir = 0; /* sonars only: the IR would vouch for 0.8 m */
    nav_command_t cmd;
    s.sonar[0] = q16(0.5); /* something ahead: goal seeking meets it */
    nav_step(&c, &s, &cmd);
    s.t_ms += 100;
    s.x = q16(-0.2); /* pushed away: the distance grows past the memory */
    s.theta_deg = q16(90); /* the goal on the right */
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.base, NAV_BR);
    s.t_ms += 100;
    nav_step(&c, &s, &cmd); /* the goal at -90 degrees: no beam looks there */
    assert_int_equal(cmd.base, NAV_BR);
    s.t_ms += 100;
    s.theta_deg = q16(0); /* facing the goal, the way free for 5 m */
    s.sonar[0] = NAV_NO_ECHO;
    nav_step(&c, &s, &cmd);
    assert_int_equal(cmd.base, NAV_BG);
}

static void test_init_refuses(void **state)
{
    (void)state;
    nav_def_t d = guarded();
    nav_ctrl_t c;
    d.guard.n_beams = NAV_GUARD_MAX_BEAMS + 1;
    assert_int_equal(nav_init(&c, &d), NAV_ERR_PARAM);
    d = guarded();
    d.guard.stop_gap_m = -1;
    assert_int_equal(nav_init(&c, &d), NAV_ERR_PARAM);
    d = guarded();
    d.guard.cos_step_q14 = 0;
    assert_int_equal(nav_init(&c, &d), NAV_ERR_PARAM);
    d = guarded();
    d.leave_step_m = -1;
    assert_int_equal(nav_init(&c, &d), NAV_ERR_PARAM);
    nav_default_def(&d);
    assert_int_equal(d.guard.enabled, 1);
    assert_int_equal(d.guard.n_beams, 0);
}

/* nav_small_rot in 32 bits against the 64-bit series it replaced, for
 * every angle it takes (|a| <= 0.5 rad, 65537 of them), and the rotation
 * nav_mem_carry builds from it. */
static void test_small_rot_exact(void **state)
{
    (void)state;
    for (int32_t a = -32768; a <= 32768; a++) {
        int64_t a2 = ((int64_t)a * a) / 65536;
        int64_t a3 = (a2 * a) / 65536;
        int64_t a4 = (a2 * a2) / 65536;
        int32_t want_c = (int32_t)((65536 - a2 / 2 + a4 / 24) / 4);
        int32_t want_s = (int32_t)(((int64_t)a - a3 / 6) / 4);
        int32_t c, s;
        nav_small_rot(a, &c, &s);
        if (c != want_c || s != want_s) {
            fail_msg("nav_small_rot(%d) = (%d, %d), expected (%d, %d)", (int)a, (int)c, (int)s,
                     (int)want_c, (int)want_s);
        }
        int64_t want_cc = ((int64_t)c * c - (int64_t)s * s) / 16384;
        int64_t want_ss = (2 * (int64_t)c * s) / 16384;
        assert_int_equal((c * c - s * s) / 16384, want_cc);
        assert_int_equal((2 * c * s) / 16384, want_ss);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bound_ahead),        cmocka_unit_test(test_bound_shrinks_with_distance),
        cmocka_unit_test(test_beside_is_not_ahead), cmocka_unit_test(test_backoff),
        cmocka_unit_test(test_off_or_blind),       cmocka_unit_test(test_in_nav_step),
        cmocka_unit_test(test_memory),             cmocka_unit_test(test_turn_on_the_spot),
        cmocka_unit_test(test_turn_sweep_speed),  cmocka_unit_test(test_stuck_says_so),
        cmocka_unit_test(test_held_escapes),
        cmocka_unit_test(test_free_towards),       cmocka_unit_test(test_leaves_where_free),
        cmocka_unit_test(test_init_refuses),       cmocka_unit_test(test_small_rot_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
