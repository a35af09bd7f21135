/*
 * test_world.c: the world format: every kind of bad input (table-driven:
 * the line number and the message), a file using every statement, comments
 * and CRLF, the built-in worlds, the writer's round trip, the atomic save.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>

#include "host/simulator/sim.h"
#include "host/simulator/world.h"

#define HDR "world t\nbounds 10 8\n"
#define R1 "robot r pioneer2dx 2 2 0 goal 8 6\n"
#define LM "robot m labmate 5 4 0 goal 8 6\n"

typedef struct {
    const char *text;
    int line;
    const char *msg; /* a substring of the message after "t.world:LINE: " */
} bad_case;

static const bad_case bad[] = {
    {HDR "frobnicate 1 2\n", 3, "unknown keyword 'frobnicate'; expected one of world, bounds"},
    {HDR "box 1 2 3\n", 3, "box takes 4 or 5 values, got 3; expected 'box CX CY W H [DEG]'"},
    {HDR "box 1 2 3 4 5 6\n", 3, "box takes 4 or 5 values, got 6"},
    {HDR "circle 1 x 2\n", 3, "'x' is not a number (or beyond +-1e6); expected 'circle CX CY R'"},
    {HDR "circle 1 2 3abc\n", 3, "'3abc' is not a number"},
    {HDR "wall 1 1 nan 2\n", 3, "'nan' is not a number"},
    {HDR "wall 1 1 1e400 2\n", 3, "'1e400' is not a number"},
    {HDR "wall 1 1 5e6 2\n", 3, "'5e6' is not a number (or beyond +-1e6)"},
    {HDR "box 1 1 0 1\n", 3, "box size 0 x 1 is not positive (or below 1 cm)"},
    {HDR "box 1 1 1 -2 30\n", 3, "box size 1 x -2 is not positive"},
    {HDR "circle 1 1 -1\n", 3, "circle radius -1 is not positive"},
    {HDR "circle 1 1 0\n", 3, "circle radius 0 is not positive"},
    {HDR "wall 1 1 1 1\n", 3, "wall is shorter than 1 cm"},
    {HDR "wall 1 1\n", 3, "wall takes 4 values, got 2"},
    {HDR "polygon 0 0 2 2 2 0 0 1\n", 3, "polygon intersects itself"},
    {HDR "polygon 1 1 3 1 3 3 2 0.5 1 3\n", 3, "polygon intersects itself"},
    {HDR "polygon 0 0 1 0 2 0\n", 3, "polygon has zero area"},
    {HDR "polygon 0 0 1 0 1 1 0\n", 3, "polygon has 7 values, an odd count"},
    {HDR "polygon 0 0 1 0\n", 3, "polygon has 2 vertices; expected 3..64"},
    {HDR "polygon 0 0 1 0 1 0.001 0 1\n", 3, "polygon vertices 2 and 3 are closer than 1 cm"},
    {HDR "\n# comment\nrobot r pioneer2dx 0.1 2 0 goal 8 6\n", 5,
     "robot r at (0.1, 2) is (partly) outside the bounds 0..10 x 0..8"},
    {HDR "robot r pioneer2dx 20 2 0 goal 8 6\n", 3, "outside the bounds"},
    {HDR "box 2 2 1 1\n" R1, 4, "robot r at (2, 2) overlaps the box on line 3"},
    {HDR "circle 2.4 2 0.3\n" R1, 4, "overlaps the circle on line 3"},
    {HDR "wall 2 0 2 8\n" R1, 4, "overlaps the wall on line 3"},
    {HDR "polygon 1 1 3 1 3 3 1 3\n" R1, 4, "overlaps the polygon on line 3"},
    {HDR R1 "robot r labmate 6 6 0 goal 1 1\n", 4,
     "duplicate robot name 'r' (first on line 3); expected unique names"},
    {HDR R1 "robot q pioneer2dx 2.2 2.1 0 goal 1 1\n", 4, "robot q overlaps robot r (line 3)"},
    {HDR "robot r roomba 2 2 0 goal 8 6\n", 3,
     "unknown robot model 'roomba'; expected pioneer2dx or labmate"},
    {HDR "robot r pioneer2dx 2 2 0 to 8 6\n", 3, "'to' where 'goal' belongs"},
    {HDR "robot r pioneer2dx 2 2 0 goal 8\n", 3, "robot takes 8 values, got 7"},
    {HDR "robot r! pioneer2dx 2 2 0 goal 8 6\n", 3, "robot name 'r!' is not valid"},
    {HDR "robot r pioneer2dx 2 2 0 goal 11 6\n", 3, "robot r's goal (11, 6) is outside the bounds"},
    {HDR "box 8 6 1 1\n" R1, 4, "robot r's goal (8, 6) is inside the box on line 3"},
    {"world t\n", 1, "the file has no bounds line; expected 'bounds W H'"},
    {"bounds 3 3\n\n", 2, "the file has no world line; expected 'world NAME'"},
    {"", 1, "the file has no world line"},
    {HDR "bounds 3 3\n", 3, "a second bounds line (the first is line 2)"},
    {HDR "world u\n", 3, "a second world line (the first is line 1)"},
    {"world t\nbounds 0 5\n", 2, "bounds 0 x 5 is not positive"},
    {"world t\nbounds inf 5\n", 2, "'inf' is not a number"},
    {"world a/b\n", 1, "world name 'a/b' is not valid"},
    {HDR "sensor q sonar noise 0\n", 3, "sensor: unknown robot 'q'; expected the name of a robot"},
    {HDR R1 "sensor r ir noise 0\n", 4, "robot r has no ir sensors"},
    {HDR LM "sensor m ir specular 40\n", 4,
     "sensor key 'specular' does not apply to ir; expected one of noise, spurious, rays"},
    {HDR R1 "sensor r sonar noise -1\n", 4,
     "sensor noise -1 is out of range; expected noise >= 0 (metres, 1 sigma)"},
    {HDR R1 "sensor r sonar rays 2.5\n", 4, "sensor rays 2.5 is out of range"},
    {HDR R1 "sensor r sonar rays 17\n", 4, "sensor rays 17 is out of range"},
    {HDR R1 "sensor r sonar spurious 1.5\n", 4, "sensor spurious 1.5 is out of range"},
    {HDR R1 "sensor r sonar min 6\n", 4, "robot r sensor 0: min 6 is not below max 5"},
    {HDR R1 "sensor r sonar noise\n", 4, "sensor takes a robot, a target and KEY VALUE pairs"},
    {HDR R1 "sensor r sonar noise x\n", 4, "'x' is not a number; expected noise >= 0"},
    {HDR R1 "sensor r sideways noise 0\n", 4, "sensor target 'sideways' is not valid"},
    {HDR R1 "sensor r 10 noise 0\n", 4, "sensor target '10' is not valid"},
    {HDR R1 "sensor r 9 noise 0\n", 4, "sensor key 'noise' does not apply to 9"},
    {HDR R1 "sensor r all beams 10\n", 4, "sensor key 'beams' applies to none of robot r's"},
    {HDR R1 "pose r gps\n", 4, "pose model 'gps' (with 0 values) is not valid"},
    {HDR R1 "pose r noise 1 2\n", 4, "pose noise takes 3 values, got 2"},
    {HDR R1 "pose r noise 1 -2 3\n", 4, "pose noise 1 -2 3 has a negative sigma"},
    {HDR R1 "pose r odometry slip 2\n", 4, "pose odometry slip '2' is not valid; expected slip"},
    {HDR R1 "pose r odometry drift 2\n", 4, "pose odometry key 'drift' is not known"},
    {HDR R1 "pose q truth\n", 4, "pose: unknown robot 'q'"},
    {HDR R1 "laser r 0 0 0 180 0 8\n", 4, "laser beams 0 is not valid"},
    {HDR R1 "laser r 0 0 0 400 10 8\n", 4, "laser field of view 400 is not in (0, 360]"},
    {HDR R1 "laser r 0 0 0 180 10 0\n", 4, "laser range 0 is not valid"},
    {HDR R1 "laser r 0 0 0 180 10\n", 4, "laser takes 7 values, got 6"},
    {HDR R1 "sonar-ring r\n", 4, "sonar-ring takes 2 values, got 1; expected 'sonar-ring ROBOT rear'"},
    {HDR R1 "sonar-ring r front\n", 4, "sonar ring 'front' is not known; expected 'rear'"},
    {HDR LM "sonar-ring m rear\n", 4, "robot m is a labmate; expected a pioneer2dx"},
    {HDR R1 "sonar-ring r rear\nsonar-ring r rear\n", 5,
     "robot r has its rear sonar ring already; expected one sonar-ring line"},
    {HDR R1 "sonar-ring q rear\n", 4, "sonar-ring: unknown robot 'q'"},
};

/* One bad input: the parse fails with "t.world:LINE: " + the message, and
 * the world is left empty. */
static void test_bad_input(void **state)
{
    const bad_case *c = *state;
    world_t w;
    char err[WORLD_ERR_MAX], want[64];
    int rc = world_parse(&w, c->text, "t.world", err, sizeof err);
    snprintf(want, sizeof want, "t.world:%d: ", c->line);
    if (rc != -1 || strncmp(err, want, strlen(want)) != 0 || !strstr(err, c->msg) ||
        !strstr(err, "expected")) {
        print_error("rc %d, got \"%s\"; want \"%s%s...\"\n", rc, err, want, c->msg);
        fail();
    }
    assert_int_equal(w.n_obj, 0);
    assert_null(w.obj);
    assert_null(w.robot);
}

static const char *full =
    "# a world that uses every statement\r\n"
    "world full   # trailing comment\n"
    "\n"
    "bounds 12 9\n"
    "wall 1 8 4 8\n"
    "polygon 6 1 9 1 9 4 8 4 8 2 6 2\n"
    "box 3 5 1 0.5 30\n"
    "circle 10 7 0.4\n"
    "robot a pioneer2dx 1.5 1.5 45 goal 11 8\n"
    "robot b labmate 5 7 -90 goal 1 1\n"
    "sensor a sonar noise 0.05 rays 5\n"
    "sensor a 3 specular 40\n"
    "sensor b ir max 0.6 beam 5\n"
    "sensor b all spurious 0\n"
    "laser a 0.1 0 0 180 181 8\n"
    "sensor a laser noise 0.005\n"
    "pose a odometry noise 0.02 slip 0.05\n"
    "pose b noise 0.1 0.1 3\n";

static void test_full_world(void **state)
{
    (void)state;
    world_t w;
    char err[WORLD_ERR_MAX];
    int rc = world_parse(&w, full, "full.world", err, sizeof err);
    if (rc != 0) {
        print_error("%s\n", err);
    }
    assert_int_equal(rc, 0);
    assert_string_equal(w.name, "full");
    assert_true(w.width == 12.0 && w.height == 9.0);
    assert_int_equal(w.n_obj, 4);
    assert_int_equal(w.obj[0].kind, WORLD_WALL);
    assert_int_equal(w.obj[0].line, 5);
    assert_int_equal(w.obj[1].kind, WORLD_POLYGON);
    assert_int_equal(w.obj[1].n, 6);
    assert_true(w.obj[1].v[3].x == 8.0 && w.obj[1].v[3].y == 4.0);
    assert_int_equal(w.obj[2].kind, WORLD_BOX);
    assert_true(w.obj[2].deg == 30.0 && w.obj[2].w == 1.0 && w.obj[2].h == 0.5);
    assert_int_equal(w.obj[3].kind, WORLD_CIRCLE);
    assert_true(w.obj[3].r == 0.4);
    assert_int_equal(w.n_robots, 2);
    const world_robot *a = &w.robot[0], *b = &w.robot[1];
    assert_string_equal(a->name, "a");
    assert_string_equal(a->desc.name, "a");
    assert_string_equal(a->desc.model, "pioneer2dx");
    assert_true(a->x == 1.5 && a->deg == 45.0 && a->goal_x == 11.0 && a->goal_y == 8.0);
    assert_int_equal(a->line, 9);
    assert_int_equal(a->desc.n_sensors, 11); /* 8 sonars, 2 bumpers, 1 laser */
    assert_true(a->sensor[0].sonar.noise == 0.05 && a->sensor[7].sonar.rays == 5);
    assert_true(a->sensor[3].sonar.specular_deg == 40.0);
    assert_true(a->sensor[2].sonar.specular_deg == 55.0);
    assert_int_equal(a->desc.sensor[10].kind, HAL_LASER);
    assert_int_equal(a->desc.sensor[10].n_beams, 181);
    assert_true(fabs(a->desc.sensor[10].beam - M_PI) < 1e-12);
    assert_true(a->desc.sensor[10].range_max == 8.0);
    assert_true(a->sensor[10].laser.noise == 0.005);
    assert_int_equal(a->pose.mode, SIM_POSE_ODOMETRY);
    assert_true(a->pose.odo_noise == 0.02 && a->pose.odo_slip == 0.05);
    assert_string_equal(b->desc.model, "labmate");
    assert_true(b->desc.sensor[24].kind == HAL_IR && b->desc.sensor[24].range_max == 0.6);
    assert_true(fabs(b->desc.sensor[30].beam - 5.0 * M_PI / 180.0) < 1e-12);
    assert_true(b->sensor[0].sonar.spurious == 0.0 && b->sensor[24].ir.spurious == 0.0);
    assert_int_equal(b->pose.mode, SIM_POSE_GLOBAL);
    assert_true(b->pose.sigma_x == 0.1 && b->pose.sigma_theta_deg == 3.0);
    world_free(&w);
}

static void test_builtin_worlds(void **state)
{
    (void)state;
    int n = 0;
    for (int i = 0; world_builtin_names[i]; i++, n++) {
        const char *name = world_builtin_names[i];
        world_t w;
        char err[WORLD_ERR_MAX];
        int rc = world_builtin(&w, name, err, sizeof err);
        if (rc != 0) {
            print_error("%s: %s\n", name, err);
        }
        assert_int_equal(rc, 0);
        assert_string_equal(w.name, name);
        assert_non_null(world_builtin_summary(name));
        assert_true(w.n_robots >= 1);
        for (int k = 0; k < w.n_robots; k++) {
            const world_robot *r = &w.robot[k];
            assert_int_equal(hal_robot_check(&r->desc, NULL, 0), HAL_OK);
            assert_true(hypot(r->goal_x - r->x, r->goal_y - r->y) > 1.0);
        }
        assert_int_equal(world_validate(&w, name, err, sizeof err), 0);
        sim_t *s = sim_create(&w, 1, NULL);
        assert_non_null(s);
        sim_step(s, 0.1);
        sim_destroy(s);
        world_free(&w);
    }
    assert_int_equal(n, 17); /* 6 training worlds, 4 validation worlds, 7 test worlds */
    int n_val = 0, n_test = 0;
    for (int i = 0; world_builtin_names[i]; i++) {
        n_test += world_builtin_is_test(world_builtin_names[i]);
    }
    for (int i = 0; world_builtin_val_names[i]; i++, n_val++) {
        assert_non_null(world_builtin_text(world_builtin_val_names[i]));
        assert_false(world_builtin_is_test(world_builtin_val_names[i]));
    }
    assert_int_equal(n_val, 4);
    assert_int_equal(n_test, 7);
    assert_false(world_builtin_is_test("train-bg"));
    assert_true(world_builtin_is_test("u-trap"));
    world_t w;
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_builtin(&w, "nowhere", err, sizeof err), -1);
    assert_non_null(strstr(err, "no such built-in world"));
    assert_null(world_builtin_text("nowhere"));
}

static int same_world(const world_t *a, const world_t *b)
{
    if (strcmp(a->name, b->name) || a->width != b->width || a->height != b->height ||
        a->n_obj != b->n_obj || a->n_robots != b->n_robots) {
        return 0;
    }
    for (int i = 0; i < a->n_obj; i++) {
        const world_obj *p = &a->obj[i], *q = &b->obj[i];
        if (p->kind != q->kind || p->a.x != q->a.x || p->b.y != q->b.y || p->c.x != q->c.x ||
            p->w != q->w || p->h != q->h || p->deg != q->deg || p->r != q->r || p->n != q->n) {
            return 0;
        }
        for (int k = 0; k < p->n; k++) {
            if (p->v[k].x != q->v[k].x || p->v[k].y != q->v[k].y) {
                return 0;
            }
        }
    }
    for (int i = 0; i < a->n_robots; i++) {
        const world_robot *p = &a->robot[i], *q = &b->robot[i];
        if (strcmp(p->name, q->name) || p->x != q->x || p->y != q->y || p->deg != q->deg ||
            p->goal_x != q->goal_x || p->goal_y != q->goal_y ||
            p->desc.n_sensors != q->desc.n_sensors || p->pose.mode != q->pose.mode ||
            p->pose.odo_slip != q->pose.odo_slip || p->pose.sigma_x != q->pose.sigma_x) {
            return 0;
        }
        for (int k = 0; k < p->desc.n_sensors; k++) {
            const hal_sensor_desc *s = &p->desc.sensor[k], *t = &q->desc.sensor[k];
            if (s->kind != t->kind || fabs(s->beam - t->beam) > 1e-12 ||
                s->range_max != t->range_max || s->n_beams != t->n_beams ||
                memcmp(&p->sensor[k], &q->sensor[k], sizeof p->sensor[k]) != 0) {
                return 0;
            }
        }
    }
    return 1;
}

static void round_trip(const char *text, const char *name)
{
    world_t a, b;
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_parse(&a, text, name, err, sizeof err), 0);
    char *t1 = world_to_string(&a);
    assert_non_null(t1);
    int rc = world_parse(&b, t1, "written", err, sizeof err);
    if (rc != 0) {
        print_error("%s: %s\n%s", name, err, t1);
    }
    assert_int_equal(rc, 0);
    assert_true(same_world(&a, &b));
    char *t2 = world_to_string(&b);
    assert_string_equal(t1, t2);
    free(t1);
    free(t2);
    world_free(&a);
    world_free(&b);
}

static void test_round_trip(void **state)
{
    (void)state;
    round_trip(full, "full");
    for (int i = 0; world_builtin_names[i]; i++) {
        round_trip(world_builtin_text(world_builtin_names[i]), world_builtin_names[i]);
    }
    round_trip(HDR "robot r pioneer2dx 2 2 0.1 goal 8 6\npose r truth\n"
                   "sensor r 0 noise 0.125\nsensor r bumper beam 120\n",
               "per-index");
    round_trip(HDR R1 "laser r 0.1 0 0 180 19 8\nsonar-ring r rear\nsensor r 13 noise 0.2\n"
                      "sensor r 11 noise 0.07\n",
               "rear ring");
}

/* sonar-ring r rear: the 16 sonars of ARIA's p2dx.p, the rear ones after
 * what the robot had, with the sonar defaults; sensor lines after it
 * reach them. */
static void test_rear_sonar_ring(void **state)
{
    (void)state;
    world_t w;
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_parse(&w, HDR R1 "sonar-ring r rear\nsensor r sonar noise 0.04\n",
                                 "t.world", err, sizeof err),
                     0);
    const world_robot *r = &w.robot[0];
    assert_int_equal(r->desc.n_sensors, 18);
    int sonars = 0;
    for (int i = 0; i < r->desc.n_sensors; i++) {
        sonars += r->desc.sensor[i].kind == HAL_SONAR;
    }
    assert_int_equal(sonars, 16);
    const hal_sensor_desc *s8 = &r->desc.sensor[10], *s15 = &r->desc.sensor[17];
    assert_int_equal(s8->kind, HAL_SONAR);
    assert_true(fabs(s8->x + 0.157) < 1e-12 && fabs(s8->y + 0.136) < 1e-12);
    assert_true(fabs(s8->heading + M_PI / 2) < 1e-12);
    assert_true(fabs(r->desc.sensor[13].heading * 180 / M_PI + 170) < 1e-9);
    assert_true(fabs(s15->y - 0.136) < 1e-12 && fabs(s15->heading - M_PI / 2) < 1e-12);
    assert_true(fabs(s15->range_max - 5.0) < 1e-12);
    assert_true(fabs(r->sensor[17].sonar.noise - 0.04) < 1e-12);
    world_free(&w);
}

static void test_save_and_load(void **state)
{
    (void)state;
    char dir[] = "/tmp/test_world_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[256];
    snprintf(path, sizeof path, "%s/out.world", dir);
    world_t a, b;
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_parse(&a, full, "full", err, sizeof err), 0);
    assert_int_equal(world_save(&a, path, err, sizeof err), 0);
    assert_int_equal(world_save(&a, path, err, sizeof err), 0); /* replaces */
    assert_int_equal(world_load(&b, path, err, sizeof err), 0);
    assert_true(same_world(&a, &b));
    /* nothing but the file is left in the directory */
    char cmd[300];
    snprintf(cmd, sizeof cmd, "test $(ls -A %s | wc -l) -eq 1", dir);
    assert_int_equal(system(cmd), 0);
    world_free(&b);
    assert_int_equal(world_load(&b, "/nonexistent/x.world", err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.world:0: cannot open"));
    snprintf(path, sizeof path, "%s/no/such/dir.world", dir);
    assert_int_equal(world_save(&a, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "dir.world: cannot create the file: no directory"));
    world_free(&a);
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    assert_int_equal(system(cmd), 0);
}

static void test_build_in_code(void **state)
{
    (void)state;
    world_t w;
    world_init(&w);
    snprintf(w.name, sizeof w.name, "code");
    w.width = 5;
    w.height = 5;
    geom_vec v[3] = {{3, 3}, {4, 3}, {3.5, 4}};
    world_obj tri = {.kind = WORLD_POLYGON, .n = 3, .v = v};
    assert_int_equal(world_add_obj(&w, &tri), 0);
    v[0].x = 99; /* the world keeps its own copy */
    assert_int_equal(world_add_robot(&w, "x", "pioneer2dx", 1, 1, 0, 4, 1), 0);
    assert_int_equal(world_add_robot(&w, "y", "hovercraft", 1, 1, 0, 4, 1), -1);
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_validate(&w, "code", err, sizeof err), 0);
    assert_true(w.obj[0].v[0].x == 3.0);
    world_t c;
    assert_int_equal(world_copy(&c, &w), 0);
    assert_true(same_world(&w, &c));
    assert_int_equal(world_find_robot(&c, "x"), 0);
    assert_int_equal(world_find_robot(&c, "z"), -1);
    w.robot[0].x = 4.9; /* now outside: validate says so with line 0 */
    assert_int_equal(world_validate(&w, "code", err, sizeof err), -1);
    assert_non_null(strstr(err, "code:0: robot x at (4.9, 1) is (partly) outside"));
    geom_vec out[8];
    assert_int_equal(world_obj_outline(&c.obj[0], out, 8), 3);
    world_obj circ = {.kind = WORLD_CIRCLE, .c = {1, 1}, .r = 0.5};
    assert_int_equal(world_obj_outline(&circ, out, 8), 8);
    assert_true(fabs(hypot(out[3].x - 1, out[3].y - 1) - 0.5) < 1e-12);
    world_free(&w);
    world_free(&c);
}

static void test_geometry(void **state)
{
    (void)state;
    geom_vec sq[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    geom_vec bow[4] = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
    geom_vec back[4] = {{0, 0}, {2, 0}, {1, 0}, {1, 1}}; /* folds back on itself */
    assert_true(geom_poly_area(sq, 4) == 1.0);
    assert_true(geom_poly_simple(sq, 4));
    assert_false(geom_poly_simple(bow, 4));
    assert_false(geom_poly_simple(back, 4));
    assert_true(geom_point_in_poly((geom_vec){0.5, 0.5}, sq, 4));
    assert_true(geom_point_in_poly((geom_vec){1.0, 0.5}, sq, 4)); /* boundary */
    assert_false(geom_point_in_poly((geom_vec){1.5, 0.5}, sq, 4));
    assert_true(geom_poly_circle_overlap(sq, 4, (geom_vec){1.4, 0.5}, 0.45));
    assert_false(geom_poly_circle_overlap(sq, 4, (geom_vec){1.5, 0.5}, 0.45));
    geom_vec in[3] = {{0.2, 0.2}, {0.4, 0.2}, {0.3, 0.4}};
    assert_true(geom_poly_poly_overlap(sq, 4, in, 3)); /* containment */
    assert_true(fabs(geom_seg_point_dist((geom_vec){0, 0}, (geom_vec){2, 0}, (geom_vec){1, 1}) -
                     1.0) < 1e-15);
    geom_vec c[4];
    geom_box_corners(0, 0, 2, 1, 90, c);
    assert_true(fabs(c[0].x - 0.5) < 1e-12 && fabs(c[0].y + 1.0) < 1e-12);
}

#define N_BAD (sizeof bad / sizeof bad[0])

int main(void)
{
    static char names[N_BAD][48];
    static const struct CMUnitTest fixed[] = {
        cmocka_unit_test(test_full_world),     cmocka_unit_test(test_builtin_worlds),
        cmocka_unit_test(test_round_trip),     cmocka_unit_test(test_save_and_load),
        cmocka_unit_test(test_rear_sonar_ring),
        cmocka_unit_test(test_build_in_code),  cmocka_unit_test(test_geometry),
    };
    struct CMUnitTest tests[N_BAD + sizeof fixed / sizeof fixed[0]];
    for (size_t i = 0; i < N_BAD; i++) {
        /* named after the offending statement's keyword */
        const char *t = bad[i].text;
        for (int l = 1; l < bad[i].line && strchr(t, '\n'); l++) {
            t = strchr(t, '\n') + 1;
        }
        snprintf(names[i], sizeof names[i], "bad_input_%02zu_%.*s", i, (int)strcspn(t, " \n"), t);
        tests[i] = (struct CMUnitTest){names[i], test_bad_input, NULL, NULL, (void *)&bad[i]};
    }
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
        tests[N_BAD + i] = fixed[i];
    }
    return cmocka_run_group_tests(tests, NULL, NULL);
}
