/*
 * test_p2os_motion.c: the emulated Pioneer's motion controller
 * (host/simulator/sim_p2os_motion.c) driving a simulated robot step by
 * step, on the simulation's clock: MOVE goes its distance within its
 * speed limit and stops (forwards, backwards, overridden by VEL), HEAD,
 * DHEAD and DCHEAD reach their headings, ROTATE is RVEL, SETA and SETRA
 * ramp (STOP with them, E_STOP without),
 * motion commands are discarded while the motors are off and ENABLE
 * starts at rest; the command table. The wheels' real motion
 * (sim_wheel_motion) against a wall, and the odometry with it.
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

#include "hal/p2os/p2os_cmd.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_p2os_cmdtab.h"
#include "host/simulator/sim_p2os_motion.h"

#define DEG (M_PI / 180.0)
#define DT 0.1

typedef struct {
    sim_t *sim;
    sim_p2os_motion m;
    double vpeak;         /* the largest |v| commanded */
    double xpeak, thpeak; /* the farthest x and the largest heading reached */
} rig;

static const char *OPEN =
    "world m\nbounds 20 20\nrobot r pioneer2dx 10 10 0 goal 1 1\npose r truth\n";

static void rig_init(rig *r, const char *text)
{
    world_t w;
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_parse(&w, text, "test", err, sizeof err), 0);
    r->sim = sim_create(&w, 1, NULL);
    world_free(&w);
    assert_non_null(r->sim);
    sim_p2os_motion_init(&r->m, sim_robot_desc(r->sim, 0), sim_truth_pose(r->sim, 0));
    r->vpeak = 0.0;
    r->xpeak = r->thpeak = -1e9;
}

static sim_pose pose(rig *r)
{
    return sim_truth_pose(r->sim, 0);
}

static int cmd(rig *r, uint8_t c, int32_t arg)
{
    int took = sim_p2os_motion_command(&r->m, c, 1, arg, pose(r), 20.0);
    hal_cmd out;
    sim_p2os_motion_output(&r->m, pose(r), 0.0, &out);
    sim_set_cmd(r->sim, 0, &out);
    return took;
}

/* n steps of the emulator: the output for the step, the step, the pose. */
static void run(rig *r, int n)
{
    for (int k = 0; k < n; k++) {
        hal_cmd out;
        sim_p2os_motion_output(&r->m, pose(r), DT, &out);
        r->vpeak = fmax(r->vpeak, fabs(out.v));
        sim_set_cmd(r->sim, 0, &out);
        sim_step(r->sim, DT);
        sim_p2os_motion_observe(&r->m, pose(r));
        r->xpeak = fmax(r->xpeak, pose(r).x);
        r->thpeak = fmax(r->thpeak, pose(r).theta);
    }
}

static double speed(rig *r)
{
    double v, w;
    sim_truth_speed(r->sim, 0, &v, &w);
    return v;
}

static void test_move(void **st)
{
    (void)st;
    rig r;
    rig_init(&r, OPEN);
    assert_int_equal(cmd(&r, P2OS_ENABLE, 1), P2M_TAKEN);
    assert_int_equal(cmd(&r, P2OS_SETV, 300), P2M_TAKEN);
    assert_int_equal(cmd(&r, P2OS_MOVE, 500), P2M_TAKEN);
    run(&r, 10);
    assert_true(sim_p2os_motion_busy(&r.m, pose(&r))); /* on its way */
    assert_true(pose(&r).x > 10.1);
    run(&r, 60);
    assert_false(sim_p2os_motion_busy(&r.m, pose(&r)));
    assert_true(fabs(pose(&r).x - 10.5) < 0.005);
    assert_true(fabs(pose(&r).y - 10.0) < 1e-3);
    assert_true(fabs(speed(&r)) < 1e-6);
    assert_true(r.vpeak <= 0.3 + 1e-9 && r.vpeak > 0.29); /* at SETV's speed */
    /* and back 300 mm */
    assert_int_equal(cmd(&r, P2OS_MOVE, -300), P2M_TAKEN);
    run(&r, 60);
    assert_true(fabs(pose(&r).x - 10.2) < 0.005);
    assert_false(sim_p2os_motion_busy(&r.m, pose(&r)));
    sim_destroy(r.sim);
}

/* At the robot's top speeds (ARIA sends SETV 2200 and SETRV 500 from
 * p2dx.p's MaxVelocity and MaxRVelocity) MOVE and HEAD stop at their
 * targets, not past them and back. */
static void test_no_overshoot(void **st)
{
    (void)st;
    static const int dist[] = {50, 500, 2000};
    for (size_t i = 0; i < sizeof dist / sizeof dist[0]; i++) {
        rig r;
        rig_init(&r, OPEN);
        cmd(&r, P2OS_ENABLE, 1);
        cmd(&r, P2OS_SETV, 2200);
        cmd(&r, P2OS_MOVE, dist[i]);
        run(&r, 60);
        assert_true(fabs(pose(&r).x - (10.0 + dist[i] / 1000.0)) < 0.002);
        assert_true(r.xpeak < 10.0 + dist[i] / 1000.0 + 0.002);
        assert_true(r.vpeak > fmin(1.0, 0.5 * dist[i] / 1000.0)); /* it did hurry */
        sim_destroy(r.sim);
    }
    rig r;
    rig_init(&r, OPEN);
    cmd(&r, P2OS_ENABLE, 1);
    cmd(&r, P2OS_SETRV, 500);
    cmd(&r, P2OS_HEAD, 90);
    run(&r, 30);
    assert_true(fabs(pose(&r).theta - 90 * DEG) < 0.5 * DEG);
    assert_true(r.thpeak < 90.5 * DEG);
    sim_destroy(r.sim);
}

static void test_vel_overrides_move(void **st)
{
    (void)st;
    rig r;
    rig_init(&r, OPEN);
    cmd(&r, P2OS_ENABLE, 1);
    cmd(&r, P2OS_MOVE, 3000);
    run(&r, 10);
    cmd(&r, P2OS_VEL, 0); /* the translation axis back in velocity mode */
    run(&r, 20);
    double x = pose(&r).x;
    assert_true(x > 10.05 && x < 11.5);
    assert_false(sim_p2os_motion_busy(&r.m, pose(&r)));
    run(&r, 20);
    assert_true(fabs(pose(&r).x - x) < 1e-6);
    /* RVEL leaves a MOVE on the other axis alone */
    cmd(&r, P2OS_MOVE, 400);
    cmd(&r, P2OS_RVEL, 0);
    run(&r, 60);
    assert_true(fabs(pose(&r).x - (x + 0.4)) < 0.005);
    sim_destroy(r.sim);
}

static void test_heading(void **st)
{
    (void)st;
    rig r;
    rig_init(&r, OPEN);
    cmd(&r, P2OS_ENABLE, 1);
    cmd(&r, P2OS_SETRV, 60);
    cmd(&r, P2OS_HEAD, 90);
    run(&r, 40);
    assert_true(fabs(pose(&r).theta - 90 * DEG) < 0.5 * DEG);
    assert_false(sim_p2os_motion_busy(&r.m, pose(&r)));
    cmd(&r, P2OS_DHEAD, -45);
    run(&r, 40);
    assert_true(fabs(pose(&r).theta - 45 * DEG) < 0.5 * DEG);
    /* DCHEAD twice at once: from the setpoint, not from where it is */
    cmd(&r, P2OS_DCHEAD, 30);
    cmd(&r, P2OS_DCHEAD, 30);
    run(&r, 40);
    assert_true(fabs(pose(&r).theta - 105 * DEG) < 0.5 * DEG);
    /* ROTATE is RVEL: a speed, the heading setpoint gone */
    cmd(&r, P2OS_ROTATE, 20);
    run(&r, 20);
    double v, w;
    sim_truth_speed(r.sim, 0, &v, &w);
    assert_true(fabs(w - 20 * DEG) < 1e-3);
    assert_false(sim_p2os_motion_busy(&r.m, pose(&r)));
    sim_destroy(r.sim);
}

static void test_seta(void **st)
{
    (void)st;
    rig r;
    rig_init(&r, OPEN);
    cmd(&r, P2OS_ENABLE, 1);
    cmd(&r, P2OS_SETA, 200);  /* 0.2 m/s^2 up */
    cmd(&r, P2OS_SETA, -400); /* 0.4 m/s^2 down */
    cmd(&r, P2OS_VEL, 500);
    run(&r, 10);
    assert_true(fabs(speed(&r) - 0.2) < 0.03);
    run(&r, 20);
    assert_true(fabs(speed(&r) - 0.5) < 1e-3);
    cmd(&r, P2OS_VEL, 0);
    run(&r, 5);
    assert_true(fabs(speed(&r) - 0.3) < 0.03);
    /* STOP decelerates at SETA's rate too; E_STOP does not wait for it */
    cmd(&r, P2OS_VEL, 500);
    run(&r, 30);
    cmd(&r, P2OS_STOP, 0);
    run(&r, 5);
    assert_true(fabs(speed(&r) - 0.3) < 0.03);
    cmd(&r, P2OS_E_STOP, 0);
    run(&r, 5); /* the wheels' own ramp: 0.3 s at 1 m/s^2 */
    assert_true(fabs(speed(&r)) < 1e-9);
    /* SETRA: 60 deg/s^2 up to RVEL 90 */
    cmd(&r, P2OS_SETRA, 60);
    cmd(&r, P2OS_RVEL, 90);
    run(&r, 5);
    double v, w;
    sim_truth_speed(r.sim, 0, &v, &w);
    assert_true(fabs(w - 30 * DEG) < 4 * DEG);
    run(&r, 20);
    sim_truth_speed(r.sim, 0, &v, &w);
    assert_true(fabs(w - 90 * DEG) < 1e-3);
    sim_destroy(r.sim);
}

static void test_motors_off(void **st)
{
    (void)st;
    rig r;
    rig_init(&r, OPEN);
    /* off at OPEN: motion commands are discarded, limits are kept */
    assert_int_equal(cmd(&r, P2OS_VEL, 300), P2M_DISABLED);
    assert_int_equal(cmd(&r, P2OS_MOVE, 500), P2M_DISABLED);
    assert_int_equal(cmd(&r, P2OS_HEAD, 90), P2M_DISABLED);
    assert_int_equal(cmd(&r, P2OS_SETV, 200), P2M_TAKEN);
    run(&r, 5);
    assert_int_equal(cmd(&r, P2OS_ENABLE, 1), P2M_TAKEN);
    run(&r, 20);
    sim_pose p = pose(&r);
    assert_true(fabs(p.x - 10.0) < 1e-9 && fabs(p.theta) < 1e-9); /* no creep */
    /* moving, then off: stops, and on again it stays at rest */
    cmd(&r, P2OS_VEL, 300);
    run(&r, 10);
    assert_true(fabs(speed(&r) - 0.2) < 1e-3); /* SETV 200 held */
    cmd(&r, P2OS_ENABLE, 0);
    run(&r, 10);
    assert_true(fabs(speed(&r)) < 1e-9);
    double x = pose(&r).x;
    cmd(&r, P2OS_ENABLE, 1);
    run(&r, 10);
    assert_true(fabs(pose(&r).x - x) < 1e-9);
    /* not motion: not the controller's */
    assert_int_equal(cmd(&r, P2OS_SONAR, 1), P2M_NOT_MINE);
    assert_int_equal(cmd(&r, P2OS_CONFIG, 0), P2M_NOT_MINE);
    sim_destroy(r.sim);
}

static void test_command_table(void **st)
{
    (void)st;
    static const uint8_t done[] = {P2OS_PULSE, P2OS_OPEN,  P2OS_CLOSE, P2OS_ENABLE, P2OS_SETA,
                                   P2OS_SETV,  P2OS_SETO,  P2OS_MOVE,  P2OS_ROTATE, P2OS_SETRV,
                                   P2OS_VEL,   P2OS_HEAD,  P2OS_DHEAD, P2OS_RVEL,   P2OS_DCHEAD,
                                   P2OS_SETRA, P2OS_SONAR, P2OS_STOP,  P2OS_VEL2,   P2OS_E_STOP};
    for (size_t i = 0; i < sizeof done; i++) {
        assert_int_equal(sim_p2os_cmd_info(done[i]).how, P2C_DONE);
    }
    assert_int_equal(sim_p2os_cmd_info(P2OS_CONFIG).how, P2C_IGNORED);
    assert_string_equal(sim_p2os_cmd_info(P2OS_HOSTBAUD).name, "HOSTBAUD");
    assert_int_equal(sim_p2os_cmd_info(224).how, P2C_UNKNOWN); /* MobileSim's SIM_SET_POSE */
    assert_null(sim_p2os_cmd_info(14).name);
}

/* Pushed against a wall the wheels stand: no speed at the rim, no
 * odometry; the motors still drive. */
static void test_wheels_against_wall(void **st)
{
    (void)st;
    rig r;
    rig_init(&r, "world w\nbounds 10 10\nbox 2.5 5 1 4\nrobot r pioneer2dx 1 5 0 goal 1 1\n"
                 "pose r odometry noise 0 slip 0\n");
    hal_cmd c = {0.3, 0.0};
    sim_set_cmd(r.sim, 0, &c);
    double l, rr, ml, mr;
    sim_step(r.sim, 0.5);
    sim_wheel_motion(r.sim, 0, &l, &rr);
    assert_true(fabs(l - 0.3) < 1e-6 && fabs(rr - 0.3) < 1e-6); /* free: as driven */
    for (int k = 0; k < 60; k++) {
        sim_step(r.sim, 0.1);
    }
    assert_true(sim_touching(r.sim, 0));
    sim_wheel_speeds(r.sim, 0, &ml, &mr);
    sim_wheel_motion(r.sim, 0, &l, &rr);
    assert_true(fabs(ml - 0.3) < 1e-9 && fabs(mr - 0.3) < 1e-9);
    assert_true(fabs(l) < 0.01 && fabs(rr) < 0.01);
    hal_frame f;
    sim_frame(r.sim, 0, &f);
    sim_pose t = sim_truth_pose(r.sim, 0);
    assert_true(fabs(f.x - t.x) < 0.01); /* the odometry stopped with the wheels */
    sim_destroy(r.sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_move),
        cmocka_unit_test(test_no_overshoot),
        cmocka_unit_test(test_vel_overrides_move),
        cmocka_unit_test(test_heading),
        cmocka_unit_test(test_seta),
        cmocka_unit_test(test_motors_off),
        cmocka_unit_test(test_command_table),
        cmocka_unit_test(test_wheels_against_wall),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
