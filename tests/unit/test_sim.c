/*
 * test_sim.c: the simulation core: determinism (same seed: bit-identical
 * trajectories and frames; another seed: other noise), the pose models
 * (GLOBAL noise statistics against the configured sigmas, ODOMETRY exact
 * without noise, drifting with slip, standing with the wheels when a wall
 * holds the robot), the drive
 * (acceleration and speed limits, turning in place), resets, bad input.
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

#include "host/simulator/sim.h"
#include "host/simulator/sim_demo.h"
#include "host/simulator/sim_rng.h"

static sim_t *make(const char *text, uint64_t seed)
{
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_parse(&w, text, "test", err, sizeof err) != 0) {
        print_error("%s\n", err);
        return NULL;
    }
    sim_t *s = sim_create(&w, seed, NULL);
    world_free(&w);
    return s;
}

static sim_t *make_builtin(const char *name, uint64_t seed)
{
    return make(world_builtin_text(name), seed);
}

static void near(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("got %.6f, want %.6f (+-%g)\n", got, want, tol);
        fail();
    }
}

/* Run the demo controller for n steps; record poses and a frame digest. */
typedef struct {
    sim_pose pose[4];
    double range_sum;
    uint32_t bumpers;
} snap;

static void run(sim_t *s, int n, snap *out)
{
    int nr = sim_n_robots(s);
    for (int k = 0; k < n; k++) {
        out[k].range_sum = 0;
        out[k].bumpers = 0;
        for (int i = 0; i < nr; i++) {
            hal_frame f;
            const world_robot *r = sim_robot(s, i);
            sim_frame(s, i, &f);
            for (int j = 0; j < f.n_ranges; j++) {
                out[k].range_sum += hal_no_echo(f.range[j]) ? -1.0 : f.range[j];
            }
            out[k].range_sum += f.x + f.y + f.theta;
            out[k].bumpers |= f.bumpers;
            hal_cmd c = sim_demo_control(&r->desc, &f, r->goal_x, r->goal_y, NULL);
            sim_set_cmd(s, i, &c);
        }
        sim_step(s, 0.1);
        for (int i = 0; i < nr && i < 4; i++) {
            out[k].pose[i] = sim_truth_pose(s, i);
        }
    }
}

static void test_determinism(void **state)
{
    (void)state;
    const int n = 400;
    snap *a = calloc(n, sizeof *a), *b = calloc(n, sizeof *b), *c = calloc(n, sizeof *c);
    assert_true(a && b && c);
    sim_t *s1 = make_builtin("crossing", 1234), *s2 = make_builtin("crossing", 1234);
    sim_t *s3 = make_builtin("crossing", 1235);
    assert_true(s1 && s2 && s3);
    run(s1, n, a);
    run(s2, n, b);
    run(s3, n, c);
    assert_memory_equal(a, b, n * sizeof *a); /* bit for bit */
    for (int i = 0; i < 4; i++) {
        assert_true(sim_collisions(s1, i) == sim_collisions(s2, i));
        assert_true(sim_distance(s1, i) == sim_distance(s2, i));
    }
    int differ = 0;
    for (int k = 0; k < n; k++) {
        differ += a[k].range_sum != c[k].range_sum;
    }
    assert_true(differ > n / 2); /* another seed: other noise nearly every step */
    sim_destroy(s1);
    sim_destroy(s2);
    sim_destroy(s3);
    free(a);
    free(b);
    free(c);
}

/* Reading one robot's frames does not change another's noise. */
static void test_streams_per_robot(void **state)
{
    (void)state;
    sim_t *s1 = make_builtin("head-on", 9), *s2 = make_builtin("head-on", 9);
    assert_true(s1 && s2);
    hal_frame f1, f2;
    for (int k = 0; k < 20; k++) {
        sim_frame(s1, 0, &f1); /* s1 reads robot 0 too, s2 does not */
        sim_step(s1, 0.1);
        sim_step(s2, 0.1);
    }
    sim_frame(s1, 1, &f1);
    sim_frame(s2, 1, &f2);
    assert_memory_equal(f1.range, f2.range, sizeof f1.range);
    assert_true(f1.x == f2.x && f1.theta == f2.theta);
    /* a frame is computed once per step */
    sim_frame(s1, 1, &f2);
    assert_memory_equal(&f1, &f2, sizeof f1);
    sim_destroy(s1);
    sim_destroy(s2);
}

static void test_rng(void **state)
{
    (void)state;
    sim_rng a, b;
    sim_rng_seed(&a, 5, 1);
    sim_rng_seed(&b, 5, 2);
    assert_true(sim_rng_u64(&a) != sim_rng_u64(&b));
    double sum = 0, sum2 = 0;
    const int n = 200000;
    for (int i = 0; i < n; i++) {
        double g = sim_rng_gauss(&a);
        sum += g;
        sum2 += g * g;
        double u = sim_rng_uniform(&b);
        assert_true(u >= 0.0 && u < 1.0);
    }
    near(sum / n, 0.0, 0.01);
    near(sum2 / n, 1.0, 0.01);
}

/* GLOBAL pose: the frames' errors have the configured sigmas. */
static void test_pose_noise_statistics(void **state)
{
    (void)state;
    sim_t *s = make("world p\nbounds 10 10\nrobot r pioneer2dx 5 5 30 goal 1 1\n"
                    "pose r noise 0.05 0.1 2\n",
                    77);
    assert_non_null(s);
    const int n = 4000;
    double sx = 0, sy = 0, st = 0, mx = 0, my = 0, mt = 0;
    sim_pose t = sim_truth_pose(s, 0);
    hal_frame f;
    for (int k = 0; k < n; k++) {
        sim_step(s, 0.1);
        sim_frame(s, 0, &f);
        double ex = f.x - t.x, ey = f.y - t.y, et = remainder(f.theta - t.theta, 2 * M_PI);
        mx += ex;
        my += ey;
        mt += et;
        sx += ex * ex;
        sy += ey * ey;
        st += et * et;
    }
    assert_int_equal(f.pose_source, HAL_POSE_GLOBAL);
    near(sqrt(sx / n), 0.05, 0.005);
    near(sqrt(sy / n), 0.10, 0.01);
    near(sqrt(st / n) * 180 / M_PI, 2.0, 0.2);
    near(mx / n, 0.0, 0.005);
    near(my / n, 0.0, 0.01);
    near(mt / n * 180 / M_PI, 0.0, 0.2);
    near(f.pose_cov[0][0], 0.05 * 0.05, 1e-15);
    near(f.pose_cov[1][1], 0.01, 1e-15);
    near(f.pose_cov[2][2], pow(2 * M_PI / 180, 2), 1e-15);
    sim_destroy(s);
}

/* Drive a square-ish loop with fixed commands; return the odometry error. */
static double odometry_error(const char *pose_line, uint64_t seed)
{
    char text[512];
    snprintf(text, sizeof text,
             "world o\nbounds 20 20\nrobot r pioneer2dx 5 5 0 goal 1 1\n%s\n", pose_line);
    sim_t *s = make(text, seed);
    assert_non_null(s);
    hal_frame f;
    for (int k = 0; k < 400; k++) {
        hal_cmd c = {0.4, (k / 50) % 2 ? 0.5 : 0.0};
        sim_set_cmd(s, 0, &c);
        sim_step(s, 0.1);
    }
    sim_frame(s, 0, &f);
    assert_int_equal(f.pose_source, HAL_POSE_ODOMETRY);
    sim_pose t = sim_truth_pose(s, 0);
    double e = hypot(f.x - t.x, f.y - t.y);
    assert_true(sim_distance(s, 0) > 10.0);
    sim_destroy(s);
    return e;
}

static void test_odometry(void **state)
{
    (void)state;
    double exact = odometry_error("pose r odometry noise 0 slip 0", 3);
    print_message("odometry error after %s: exact %.4f m\n", "> 10 m", exact);
    assert_true(exact < 0.01); /* float physics vs double integration only */
    double noisy = odometry_error("pose r odometry noise 0.01 slip 0", 3);
    double slip = odometry_error("pose r odometry noise 0 slip 0.05", 3);
    print_message("odometry error: noise %.4f m, slip %.4f m\n", noisy, slip);
    assert_true(noisy > 10 * exact);
    assert_true(slip > 0.2); /* ~4% over-count over > 10 m, plus heading drift */
    assert_true(slip > 100 * exact);
    /* drift grows with the slip */
    assert_true(odometry_error("pose r odometry noise 0 slip 0.2", 3) > 2 * slip);
}

/* Pushing against a wall: the wheels turn, the body does not, odometry runs on. */
static void test_odometry_in_collision(void **state)
{
    (void)state;
    sim_t *s = make("world w\nbounds 10 10\nbox 2.5 5 1 4\nrobot r pioneer2dx 1 5 0 goal 1 1\n"
                    "pose r odometry noise 0 slip 0\n",
                    1);
    assert_non_null(s);
    hal_cmd c = {0.3, 0.0};
    sim_set_cmd(s, 0, &c);
    for (int k = 0; k < 60; k++) {
        sim_step(s, 0.1);
    }
    hal_frame f;
    sim_frame(s, 0, &f);
    sim_pose t = sim_truth_pose(s, 0);
    near(t.x, 2.0 - 0.185, 0.02);
    /* 6 s at 0.3 m/s, but the wheels stood once the box held the robot:
     * the encoders saw the 0.81 m it really went, not 1.8 m */
    near(f.x, t.x, 0.005);
    assert_true(sim_touching(s, 0));
    double l, r, ml, mr;
    sim_wheel_motion(s, 0, &l, &r);
    sim_wheel_speeds(s, 0, &ml, &mr);
    near(l, 0.0, 0.01);
    near(r, 0.0, 0.01);
    near(ml, 0.3, 1e-9); /* the motors still drive */
    sim_destroy(s);
}

static void test_drive_limits(void **state)
{
    (void)state;
    sim_t *s = make("world d\nbounds 20 20\nrobot r pioneer2dx 10 10 0 goal 1 1\n", 1);
    assert_non_null(s);
    const hal_robot_desc *d = sim_robot_desc(s, 0);
    double l, r, v, w;
    hal_cmd c = {5.0, 0.0}; /* above every limit */
    sim_set_cmd(s, 0, &c);
    sim_step(s, 0.1);
    sim_wheel_speeds(s, 0, &l, &r);
    near(l, d->accel_max * 0.1, 1e-12); /* one step of the acceleration limit */
    near(r, l, 0.0);
    for (int k = 0; k < 20; k++) {
        sim_step(s, 0.1);
    }
    sim_wheel_speeds(s, 0, &l, &r);
    near(l, d->wheel_max, 1e-12);
    sim_truth_speed(s, 0, &v, &w);
    near(v, d->v_max, 1e-3);
    near(w, 0.0, 1e-3);
    sim_destroy(s);
    /* turning in place at 1 rad/s: wheels at +-0.165 after a 0.165 s ramp */
    s = make("world d\nbounds 20 20\nrobot r pioneer2dx 10 10 0 goal 1 1\n", 1);
    assert_non_null(s);
    d = sim_robot_desc(s, 0);
    c.v = 0.0;
    c.w = 1.0;
    sim_set_cmd(s, 0, &c);
    for (int k = 0; k < 20; k++) {
        sim_step(s, 0.1);
    }
    sim_pose p = sim_truth_pose(s, 0);
    double ramp = 0.165 / d->accel_max; /* s to reach the wheel speed */
    near(p.theta, 2.0 - 0.5 * ramp, 0.005);
    near(p.x, 10.0, 1e-3);
    near(p.y, 10.0, 1e-3);
    near(sim_time(s), 2.0, 1e-9);
    assert_int_equal(sim_steps(s), 20);
    sim_destroy(s);
}

static void test_reset_and_goal(void **state)
{
    (void)state;
    sim_t *s = make_builtin("open", 1);
    assert_non_null(s);
    hal_cmd c = {0.5, 0.2};
    sim_set_cmd(s, 0, &c);
    for (int k = 0; k < 30; k++) {
        sim_step(s, 0.1);
    }
    assert_true(sim_distance(s, 0) > 0.5);
    sim_pose q = {3.0, 4.0, 1.0};
    assert_int_equal(sim_reset_robot(s, 0, &q), HAL_OK);
    sim_pose p = sim_truth_pose(s, 0);
    near(p.x, 3.0, 1e-6);
    near(p.theta, 1.0, 1e-6);
    assert_true(sim_distance(s, 0) == 0.0);
    hal_cmd z = sim_get_cmd(s, 0);
    assert_true(z.v == 0.0 && z.w == 0.0);
    assert_int_equal(sim_reset_robot(s, 0, NULL), HAL_OK);
    p = sim_truth_pose(s, 0);
    near(p.x, 1.0, 1e-6);
    near(p.theta, M_PI / 4, 1e-6);
    assert_int_equal(sim_set_goal(s, 0, 5, 5), HAL_OK);
    assert_true(sim_robot(s, 0)->goal_x == 5.0);
    assert_int_equal(sim_robot_index(s, "r1"), 0);
    assert_int_equal(sim_robot_index(s, "zz"), -1);
    /* bad arguments are refused, not crashed on */
    assert_int_equal(sim_reset_robot(s, 3, NULL), HAL_ERR_ARG);
    assert_int_equal(sim_set_cmd(s, -1, &c), HAL_ERR_ARG);
    hal_cmd nan_cmd = {NAN, 0};
    assert_int_equal(sim_set_cmd(s, 0, &nan_cmd), HAL_ERR_ARG);
    hal_frame f;
    assert_int_equal(sim_frame(s, 1, &f), HAL_ERR_ARG);
    assert_null(sim_robot(s, 1));
    sim_destroy(s);
    sim_destroy(NULL);
}

static void test_create_refuses_bad_worlds(void **state)
{
    (void)state;
    world_t w;
    world_init(&w);
    assert_null(sim_create(&w, 1, NULL)); /* no bounds */
    w.width = w.height = 5;
    assert_int_equal(world_add_robot(&w, "r", "pioneer2dx", 0.1, 1, 0, 4, 4), 0);
    assert_null(sim_create(&w, 1, NULL)); /* robot outside */
    w.robot[0].x = 1;
    sim_def d = sim_default_def();
    d.physics_dt = 0;
    assert_null(sim_create(&w, 1, &d));
    d = sim_default_def();
    d.physics_dt = 0.01;
    sim_t *s = sim_create(&w, 1, &d);
    assert_non_null(s);
    world_free(&w); /* the sim has its own copy */
    sim_step(s, 0.1);
    assert_string_equal(sim_robot(s, 0)->name, "r");
    sim_destroy(s);
}

/* The demo controller gets the lone robot of "open" to its goal. */
static void test_demo_reaches_goal(void **state)
{
    (void)state;
    sim_t *s = make_builtin("open", 5);
    assert_non_null(s);
    int at = 0;
    for (int k = 0; k < 600 && !at; k++) {
        hal_frame f;
        const world_robot *r = sim_robot(s, 0);
        sim_frame(s, 0, &f);
        hal_cmd c = sim_demo_control(&r->desc, &f, r->goal_x, r->goal_y, &at);
        sim_set_cmd(s, 0, &c);
        sim_step(s, 0.1);
    }
    assert_true(at);
    assert_int_equal(sim_collisions(s, 0), 0);
    sim_destroy(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_streams_per_robot),
        cmocka_unit_test(test_rng),
        cmocka_unit_test(test_pose_noise_statistics),
        cmocka_unit_test(test_odometry),
        cmocka_unit_test(test_odometry_in_collision),
        cmocka_unit_test(test_drive_limits),
        cmocka_unit_test(test_reset_and_goal),
        cmocka_unit_test(test_create_refuses_bad_worlds),
        cmocka_unit_test(test_demo_reaches_goal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
