/*
 * test_sensors.c: the sensor models against geometry computed by hand
 * (noise off unless the test is about noise): a sonar cone facing a wall
 * at known distances and angles, specular loss past the threshold, range
 * limits, a robot seen by another robot's sonar, bumpers on contact, IR
 * short range, a laser scan, the noise and spurious-reading statistics.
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

#include "host/simulator/cone_geom.h"
#include "host/simulator/sensors.h"
#include "host/simulator/sim.h"
#include "hal/hal_robot.h"

#define DEG (M_PI / 180.0)
#define TOL 2e-4 /* Box2D computes in float */
#define QUIET "sensor r all noise 0 spurious 0\npose r truth\n"

static sim_t *make(const char *text)
{
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_parse(&w, text, "test", err, sizeof err) != 0) {
        print_error("%s\n", err);
        return NULL;
    }
    sim_t *s = sim_create(&w, 7, NULL);
    world_free(&w);
    return s;
}

static void near(double got, double want, double tol)
{
    if (!(fabs(got - want) <= tol)) {
        print_error("got %.6f, want %.6f (+-%g)\n", got, want, tol);
        fail();
    }
}

/* A cone: single rays and 3-ray cones at a wall x = 3, sensor at (1, 5). */
static void test_cone_geometry(void **state)
{
    (void)state;
    sim_t *s = make("world c\nbounds 10 10\nwall 3 0 3 10\n");
    assert_non_null(s);
    const sim_physics *p = sim_get_physics(s);
    hal_sensor_desc d = {.kind = HAL_SONAR, .range_min = 0.1, .range_max = 5.0, .beam = 0.0};
    int lost;
    near(sensor_cone(p, -1, 1, 5, 0.0, &d, 1, 55, &lost), 2.0, TOL);
    assert_int_equal(lost, 0);
    near(sensor_cone(p, -1, 1, 5, 20 * DEG, &d, 1, 55, &lost), 2.0 / cos(20 * DEG), TOL);
    near(sensor_cone(p, -1, 1, 5, -54 * DEG, &d, 1, 55, &lost), 2.0 / cos(54 * DEG), TOL);
    /* past the threshold: specular, no echo */
    assert_true(hal_no_echo(sensor_cone(p, -1, 1, 5, 56 * DEG, &d, 1, 55, &lost)));
    assert_int_equal(lost, 1);
    /* without specular loss the same ray echoes */
    near(sensor_cone(p, -1, 1, 5, 56 * DEG, &d, 1, 90, &lost), 2.0 / cos(56 * DEG), TOL);
    /* a 20-degree cone of 3 rays at 50: rays 40 (echo), 50 (echo), 60 (lost) */
    d.beam = 20 * DEG;
    near(sensor_cone(p, -1, 1, 5, 50 * DEG, &d, 3, 55, &lost), 2.0 / cos(40 * DEG), TOL);
    /* at -60: -70 (beyond 5 m), -60 (lost at 4 m), -50 (echo) */
    near(sensor_cone(p, -1, 1, 5, -60 * DEG, &d, 3, 55, &lost), 2.0 / cos(50 * DEG), TOL);
    assert_int_equal(lost, 1);
    /* a cone at 0: the axis is the nearest ray; more rays change nothing */
    near(sensor_cone(p, -1, 1, 5, 0.0, &d, 5, 55, &lost), 2.0, TOL);
    /* too close: reads range_min; too far: no echo */
    near(sensor_cone(p, -1, 2.95, 5, 0.0, &d, 1, 55, NULL), 0.1, 1e-12);
    assert_true(hal_no_echo(sensor_cone(p, -1, 4, 5, 0.0, &d, 3, 55, NULL)));
    near(sensor_cone(p, -1, 4, 5, M_PI, &d, 1, 55, NULL), 1.0, TOL);
    sim_destroy(s);
}

/* The exact beam's geometry (cone_geom.h), by hand: a 25-degree wedge at
 * the origin along +x. */
static void test_beam_geometry(void **state)
{
    (void)state;
    cone_wedge w = cone_wedge_make(0, 0, 0.0, 12.5 * DEG);
    double c = -1;
    /* a face across the axis: the foot of the perpendicular, normal incidence */
    near(cone_segment(&w, 2, -1, 2, 1, &c), 2.0, 1e-12);
    near(c, 1.0, 1e-12);
    /* a wall end inside the beam, off the axis: the end echoes */
    near(cone_segment(&w, 3, 0.3, 3, 5, &c), hypot(3, 0.3), 1e-12);
    near(c, 1.0, 1e-12);
    /* a face whose foot lies outside the beam: met at the beam's edge, at
     * the incidence of the edge on it (a wall along y = 1: 77.5 degrees) */
    near(cone_segment(&w, 0, 1, 20, 1, &c), 1.0 / sin(12.5 * DEG), 1e-9);
    near(c, sin(12.5 * DEG), 1e-9);
    /* beside the beam, or behind the apex: nothing */
    assert_true(isinf(cone_segment(&w, 1, 1, 2, 2, &c)));
    assert_true(isinf(cone_segment(&w, -2, -1, -2, 1, &c)));
    /* a post on the axis, and one whose centre is outside the beam but
     * whose rim reaches into it (met on the beam's edge) */
    near(cone_circle(&w, 2, 0, 0.005, &c), 1.995, 1e-12);
    near(c, 1.0, 1e-12);
    double y = 2 * tan(12.5 * DEG) + 0.05;
    double d = cone_circle(&w, 2, y, 0.1, &c);
    assert_true(isfinite(d) && d > 1.9 && d < 2.1 && c < 1.0);
    assert_true(isinf(cone_circle(&w, 2, 2 * tan(12.5 * DEG) + 0.11, 0.1, &c)));
    /* the bounds of the part within 5 m hold its corners */
    double x0, y0, x1, y1;
    cone_wedge_bounds(&w, 5, &x0, &y0, &x1, &y1);
    near(x0, 0, 1e-12);
    near(x1, 5, 1e-12);
    near(y1, 5 * sin(12.5 * DEG), 1e-12);
    near(y0, -5 * sin(12.5 * DEG), 1e-12);
}

/* A 5 mm post 2 m away, swept across a 25-degree sonar beam a degree at a
 * time: the exact beam sees it wherever it is inside the beam and nowhere
 * else; three rays 12.5 degrees apart see it only near a ray. */
static void test_beam_sweeps_a_thin_post(void **state)
{
    (void)state;
    hal_sensor_desc d = {.kind = HAL_SONAR, .range_min = 0.1, .range_max = 5.0,
                         .beam = 25 * DEG};
    int seen_exact = 0, seen_rays = 0, inside = 0;
    for (int deg = -20; deg <= 20; deg++) {
        char text[256];
        double a = deg * DEG;
        snprintf(text, sizeof text, "world p\nbounds 20 20\ncircle %.6f %.6f 0.005\n",
                 5 + 2 * cos(a), 10 + 2 * sin(a));
        sim_t *s = make(text);
        assert_non_null(s);
        const sim_physics *p = sim_get_physics(s);
        double exact = sensor_beam(p, -1, 5, 10, 0.0, &d, 55, NULL);
        double rays = sensor_cone(p, -1, 5, 10, 0.0, &d, 3, 55, NULL);
        int in = abs(deg) <= 12;
        inside += in;
        if (in) {
            near(exact, 1.995, TOL);
            seen_exact++;
        } else {
            assert_true(hal_no_echo(exact) || exact > 4.9); /* past the post: the far wall */
        }
        seen_rays += in && !hal_no_echo(rays) && rays < 2.1;
        sim_destroy(s);
    }
    assert_int_equal(seen_exact, inside);
    assert_true(seen_rays <= 3); /* only where a ray passes: 0 and +-12.5 degrees */
}

/* The free end of a wall inside the beam echoes; a long wall met at a
 * grazing angle on the beam's edge is lost to specular reflection, and
 * found again with the ray model only if a ray meets it steeply enough. */
static void test_beam_wall_ends_and_specular(void **state)
{
    (void)state;
    hal_sensor_desc d = {.kind = HAL_SONAR, .range_min = 0.1, .range_max = 5.0,
                         .beam = 25 * DEG};
    sim_t *s = make("world e\nbounds 20 20\nwall 8 10.35 15 10.35\n");
    assert_non_null(s);
    const sim_physics *p = sim_get_physics(s);
    /* a wall pointing its end at the robot, 6.7 degrees off the axis, 3.02 m
     * away: it runs between the rays of the ray model */
    near(sensor_beam(p, -1, 5, 10, 0.0, &d, 55, NULL), hypot(3, 0.35), TOL);
    assert_true(hal_no_echo(sensor_cone(p, -1, 5, 10, 0.0, &d, 3, 55, NULL)) ||
                sensor_cone(p, -1, 5, 10, 0.0, &d, 3, 55, NULL) > 4.9);
    sim_destroy(s);
    s = make("world g\nbounds 20 20\nwall 0 11 20 11\n");
    assert_non_null(s);
    p = sim_get_physics(s);
    int lost = 0;
    /* along the wall, 1 m off: it enters the beam at 77.5 degrees of incidence */
    assert_true(hal_no_echo(sensor_beam(p, -1, 5, 10, 0.0, &d, 55, &lost)) ||
                sensor_beam(p, -1, 5, 10, 0.0, &d, 55, NULL) > 4.9);
    assert_true(lost >= 1);
    /* without specular loss it echoes where the beam's edge meets it */
    near(sensor_beam(p, -1, 5, 10, 0.0, &d, 90, NULL), 1.0 / sin(12.5 * DEG), TOL);
    /* turned to face it, the foot of the perpendicular echoes */
    near(sensor_beam(p, -1, 5, 10, 80 * DEG, &d, 55, NULL), 1.0, TOL);
    sim_destroy(s);
}

static void test_corrupt(void **state)
{
    (void)state;
    sim_rng rng;
    sim_rng_seed(&rng, 1, 1);
    hal_sensor_desc d = {.kind = HAL_SONAR, .range_min = 0.1, .range_max = 5.0};
    near(sensor_corrupt(2.5, &d, 0.0, 0.0, &rng), 2.5, 0.0);
    assert_true(hal_no_echo(sensor_corrupt(HAL_NO_ECHO, &d, 0.1, 0.5, &rng)));
    assert_true(hal_no_echo(sensor_corrupt(5.5, &d, 0.0, 0.0, &rng)));
    near(sensor_corrupt(0.05, &d, 0.0, 0.0, &rng), 0.1, 0.0);
    for (int i = 0; i < 1000; i++) {
        double r = sensor_corrupt(3.0, &d, 0.0, 1.0, &rng); /* always spurious */
        assert_true(r >= 0.1 && r <= 3.0);
    }
}

/* A Pioneer at (2, 5) facing a wall at x = 4, the bounds 10 x 10. */
static void test_pioneer_sonars(void **state)
{
    (void)state;
    sim_t *s = make("world p\nbounds 10 10\nwall 4 0 4 10\n"
                    "robot r pioneer2dx 2 5 0 goal 1 1\n" QUIET);
    assert_non_null(s);
    hal_frame f;
    assert_int_equal(sim_frame(s, 0, &f), HAL_OK);
    assert_int_equal(f.n_ranges, 10);
    /* sonar 3 at (166, 27) mm, 10 deg, its beam -2.5 .. 22.5 holds the
     * perpendicular to the wall (the ray model's nearest ray, -2.5, would
     * read 1 / cos(2.5 deg) longer) */
    near(f.range[3], 4 - 2.166, TOL);
    near(f.range[4], 4 - 2.166, TOL);
    /* sonar 2 at (148, 78), 30 deg: the beam's edge at 17.5 meets it first */
    near(f.range[2], (4 - 2.148) / cos(17.5 * DEG), TOL);
    /* sonar 1 at (114, 119), 50 deg: its edge at 37.5 */
    near(f.range[1], (4 - 2.114) / cos(37.5 * DEG), TOL);
    /* sonar 0 at (69, 136), 90 deg: the bounds' north wall */
    near(f.range[0], 10 - 5.136, TOL);
    near(f.range[7], 5 - 0.136, TOL);
    assert_true(hal_no_echo(f.range[8]) && hal_no_echo(f.range[9])); /* bumpers */
    assert_int_equal(f.bumpers, 0);
    assert_int_equal(f.pose_source, HAL_POSE_GLOBAL);
    near(f.x, 2, 1e-6);
    near(f.y, 5, 1e-6);
    near(f.theta, 0, 1e-6);
    sim_destroy(s);
    /* a lower specular threshold loses sonar 1's 37.5 and 50 degree rays too */
    s = make("world p\nbounds 10 10\nwall 4 0 4 10\n"
             "robot r pioneer2dx 2 5 0 goal 1 1\n" QUIET "sensor r 1 specular 30\n");
    assert_non_null(s);
    sim_frame(s, 0, &f);
    assert_true(hal_no_echo(f.range[1]));
    near(f.range[2], (4 - 2.148) / cos(17.5 * DEG), TOL);
    sim_destroy(s);
}

/* Two Pioneers facing each other: each sees the other's flat front. */
static void test_robot_sees_robot(void **state)
{
    (void)state;
    const char *alone = "world v\nbounds 10 10\nrobot r pioneer2dx 2 5 0 goal 9 9\n" QUIET;
    sim_t *s = make(alone);
    assert_non_null(s);
    hal_frame f;
    sim_frame(s, 0, &f);
    assert_true(hal_no_echo(f.range[3])); /* the east wall is 7.8 m away */
    sim_destroy(s);
    s = make("world v\nbounds 10 10\nrobot r pioneer2dx 2 5 0 goal 9 9\n" QUIET
             "robot q pioneer2dx 4 5 180 goal 1 1\nsensor q all noise 0 spurious 0\n"
             "pose q truth\n");
    assert_non_null(s);
    double want = 4 - 0.185 - 2.166; /* q's front face is at x = 3.815, square to the beams */
    sim_frame(s, 0, &f);
    near(f.range[3], want, TOL);
    near(f.range[4], want, TOL);
    sim_frame(s, 1, &f);
    near(f.range[3], want, TOL);
    near(f.range[4], want, TOL);
    /* its own body never: sonar 3's origin lies inside r's footprint */
    sim_destroy(s);
}

static int drive_until_bump(sim_t *s, int robot, double v, int max_steps)
{
    hal_cmd c = {v, 0.0};
    hal_frame f;
    for (int k = 0; k < max_steps; k++) {
        sim_set_cmd(s, robot, &c);
        sim_step(s, 0.1);
        sim_frame(s, robot, &f);
        if (f.bumpers) {
            return (int)f.bumpers;
        }
    }
    return 0;
}

static void test_bumpers(void **state)
{
    (void)state;
    /* front: forwards into the box whose face is at x = 2 */
    sim_t *s = make("world b\nbounds 10 10\nbox 2.5 5 1 4\n"
                    "robot r pioneer2dx 1 5 0 goal 1 1\n" QUIET);
    assert_non_null(s);
    assert_int_equal(sim_collisions(s, 0), 0);
    assert_int_equal(drive_until_bump(s, 0, 0.3, 50), 1); /* bit 0: the front bumper */
    assert_true(sim_collisions(s, 0) >= 1);
    assert_true(sim_touching(s, 0));
    sim_pose p = sim_truth_pose(s, 0);
    near(p.x, 2.0 - 0.185, 0.02); /* stopped at the face */
    sim_destroy(s);
    /* rear: backwards into it */
    s = make("world b\nbounds 10 10\nbox 2.5 5 1 4\n"
             "robot r pioneer2dx 1.5 5 180 goal 1 1\n" QUIET);
    assert_non_null(s);
    assert_int_equal(drive_until_bump(s, 0, -0.3, 50), 2); /* bit 1: the rear bumper */
    sim_destroy(s);
    /* robots bump into each other: both front bumpers, both counted */
    s = make("world h\nbounds 10 3\nrobot r pioneer2dx 3 1.5 0 goal 9 1.5\n"
             "robot q pioneer2dx 5 1.5 180 goal 1 1.5\n");
    assert_non_null(s);
    hal_cmd c = {0.3, 0.0};
    sim_set_cmd(s, 0, &c);
    sim_set_cmd(s, 1, &c);
    for (int k = 0; k < 40; k++) {
        sim_step(s, 0.1);
    }
    hal_frame f;
    sim_frame(s, 0, &f);
    assert_int_equal(f.bumpers, 1);
    sim_frame(s, 1, &f);
    assert_int_equal(f.bumpers, 1);
    assert_true(sim_collisions(s, 0) >= 1 && sim_collisions(s, 1) >= 1);
    sim_destroy(s);
    /* a disabled bumper stays quiet */
    s = make("world b\nbounds 10 10\nbox 2.5 5 1 4\n"
             "robot r pioneer2dx 1 5 0 goal 1 1\n" QUIET "sensor r bumper enabled 0\n");
    assert_non_null(s);
    assert_int_equal(drive_until_bump(s, 0, 0.3, 50), 0);
    assert_true(sim_touching(s, 0));
    sim_destroy(s);
}

static void test_bumper_arcs(void **state)
{
    (void)state;
    hal_robot_desc d = hal_robot_pioneer2dx();
    sim_sensor_params p[HAL_MAX_SENSORS];
    for (int i = 0; i < d.n_sensors; i++) {
        p[i] = sim_sensor_defaults(d.sensor[i].kind);
    }
    double a[1];
    a[0] = 1.0 + 0.3; /* heading 1 rad, a contact 0.3 rad to the left of ahead */
    assert_int_equal(sensor_bumpers(&d, p, 1.0, a, 1), 1);
    a[0] = 1.0 + M_PI - 0.3;
    assert_int_equal(sensor_bumpers(&d, p, 1.0, a, 1), 2);
    a[0] = 1.0 - 2.0;
    assert_int_equal(sensor_bumpers(&d, p, 1.0, a, 1), 2);
    assert_int_equal(sensor_bumpers(&d, p, 1.0, a, 0), 0);
}

/* Labmate IR: 0.1..0.8 m; the sonar beside it sees farther. */
static void test_labmate_ir(void **state)
{
    (void)state;
    /* front IR and front sonar at (0.38, 0), wall at 0.5 m */
    sim_t *s = make("world i\nbounds 10 10\nwall 2.88 0 2.88 10\n"
                    "robot r labmate 2 5 0 goal 1 1\n" QUIET);
    assert_non_null(s);
    hal_frame f;
    sim_frame(s, 0, &f);
    assert_int_equal(f.n_ranges, 24 + 12 + 2);
    near(f.range[24], 0.5, TOL);
    near(f.range[0], 0.5, 0.5 * (1 - cos(12.5 * DEG)) + TOL); /* the sonar's cone */
    /* IR 1 at 30 degrees from (0.329, 0.19): one ray */
    near(f.range[25], (2.88 - 2 - 0.38 * cos(30 * DEG)) / cos(30 * DEG), TOL);
    sim_destroy(s);
    /* wall at 0.9 m: beyond the IR's 0.8 m, well within the sonar's */
    s = make("world i\nbounds 10 10\nwall 3.28 0 3.28 10\n"
             "robot r labmate 2 5 0 goal 1 1\n" QUIET);
    assert_non_null(s);
    sim_frame(s, 0, &f);
    assert_true(hal_no_echo(f.range[24]));
    near(f.range[0], 0.9, 0.9 * (1 - cos(12.5 * DEG)) + TOL);
    sim_destroy(s);
}

static void test_laser(void **state)
{
    (void)state;
    sim_t *s = make("world l\nbounds 10 10\nwall 4 0 4 10\n"
                    "robot r pioneer2dx 2 5 0 goal 1 1\nlaser r 0 0 0 180 5 8\n" QUIET);
    assert_non_null(s);
    hal_frame f;
    sim_frame(s, 0, &f);
    assert_int_equal(f.n_scan, 5);
    near(f.scan[0], 5.0, TOL); /* -90: the south wall */
    near(f.scan[1], 2.0 * sqrt(2.0), TOL);
    near(f.scan[2], 2.0, TOL);
    near(f.scan[3], 2.0 * sqrt(2.0), TOL);
    near(f.scan[4], 5.0, TOL);
    near(f.range[10], 2.0, TOL); /* the laser's entry: its nearest beam */
    assert_true(hal_no_echo(f.scan[5]));
    sim_destroy(s);
}

static void test_disabled_sensor(void **state)
{
    (void)state;
    sim_t *s = make("world p\nbounds 10 10\nwall 4 0 4 10\n"
                    "robot r pioneer2dx 2 5 0 goal 1 1\n" QUIET "sensor r 3 enabled 0\n");
    assert_non_null(s);
    hal_frame f;
    sim_frame(s, 0, &f);
    assert_true(hal_no_echo(f.range[3]));
    assert_false(hal_no_echo(f.range[4]));
    sim_destroy(s);
}

/* Range noise: mean and sigma of 3000 readings at a fixed seed. */
static void test_noise_statistics(void **state)
{
    (void)state;
    sim_t *s = make("world p\nbounds 10 10\nwall 4 0 4 10\n"
                    "robot r pioneer2dx 2 5 0 goal 1 1\n" QUIET "sensor r sonar noise 0.05\n");
    assert_non_null(s);
    double want = 4 - 2.166, sum = 0, sum2 = 0;
    const int n = 3000;
    hal_frame f;
    for (int k = 0; k < n; k++) {
        sim_step(s, 0.1);
        sim_frame(s, 0, &f);
        sum += f.range[3] - want;
        sum2 += (f.range[3] - want) * (f.range[3] - want);
    }
    double mean = sum / n, sd = sqrt(sum2 / n - mean * mean);
    near(mean, 0.0, 0.005);
    near(sd, 0.05, 0.005);
    sim_destroy(s);
    /* spurious 0.5: about half the readings are short, uniform below the truth */
    s = make("world p\nbounds 10 10\nwall 4 0 4 10\n"
             "robot r pioneer2dx 2 5 0 goal 1 1\n" QUIET "sensor r 3 spurious 0.5\n");
    assert_non_null(s);
    int shorter = 0;
    for (int k = 0; k < n; k++) {
        sim_step(s, 0.1);
        sim_frame(s, 0, &f);
        assert_true(f.range[3] >= 0.1 && f.range[3] <= want + TOL);
        shorter += f.range[3] < want - TOL;
    }
    near((double)shorter / n, 0.5, 0.05);
    sim_destroy(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_cone_geometry),   cmocka_unit_test(test_corrupt),
        cmocka_unit_test(test_beam_geometry),   cmocka_unit_test(test_beam_sweeps_a_thin_post),
        cmocka_unit_test(test_beam_wall_ends_and_specular),
        cmocka_unit_test(test_pioneer_sonars),  cmocka_unit_test(test_robot_sees_robot),
        cmocka_unit_test(test_bumpers),         cmocka_unit_test(test_bumper_arcs),
        cmocka_unit_test(test_labmate_ir),      cmocka_unit_test(test_laser),
        cmocka_unit_test(test_disabled_sensor), cmocka_unit_test(test_noise_statistics),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
