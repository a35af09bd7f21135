/*
 * test_sim_hal.c: the HAL side: the robot descriptions, the sensor groups
 * by sector, the frame -> controller conversion, and the in-process HAL
 * backend's lockstep and external-step semantics.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "hal/hal.h"
#include "host/simulator/sim_demo.h"
#include "host/simulator/sim_hal.h"
#include "hal/hal_robot.h"
#include "hal/hal_nav.h"

#define DEG (M_PI / 180.0)

static void test_pioneer_description(void **state)
{
    (void)state;
    static const double want[8][3] = {
        {69, 136, 90},   {114, 119, 50},  {148, 78, 30},    {166, 27, 10},
        {166, -27, -10}, {148, -78, -30}, {114, -119, -50}, {69, -136, -90},
    };
    hal_robot_desc d = hal_robot_pioneer2dx();
    char why[128];
    assert_int_equal(hal_robot_check(&d, why, sizeof why), HAL_OK);
    assert_string_equal(d.model, "pioneer2dx");
    assert_int_equal(hal_count_kind(&d, HAL_SONAR), 8);
    assert_int_equal(hal_count_kind(&d, HAL_BUMPER), 2);
    assert_int_equal(hal_count_kind(&d, HAL_IR), 0);
    for (int i = 0; i < 8; i++) {
        assert_true(fabs(d.sensor[i].x - want[i][0] / 1000) < 1e-12);
        assert_true(fabs(d.sensor[i].y - want[i][1] / 1000) < 1e-12);
        assert_true(fabs(d.sensor[i].heading - want[i][2] * DEG) < 1e-12);
        assert_true(d.sensor[i].range_min == 0.1 && d.sensor[i].range_max == 5.0);
        assert_true(d.sensor[i].beam >= 15 * DEG && d.sensor[i].beam <= 30 * DEG);
    }
    assert_true(d.v_max == 1.2 && d.v_safe == 0.6);
    assert_true(fabs(d.wheel_base - 0.33) < 1e-12);
    /* a 0.44 x 0.38 m body */
    double xmin = 1, xmax = -1, ymin = 1, ymax = -1;
    for (int i = 0; i < d.n_footprint; i++) {
        xmin = fmin(xmin, d.footprint[i][0]);
        xmax = fmax(xmax, d.footprint[i][0]);
        ymin = fmin(ymin, d.footprint[i][1]);
        ymax = fmax(ymax, d.footprint[i][1]);
    }
    assert_true(fabs(xmax - xmin - 0.44) < 1e-9 && fabs(ymax - ymin - 0.38) < 1e-9);
    hal_robot_desc e;
    assert_int_equal(hal_robot_by_model("pioneer2dx", &e), HAL_OK);
    assert_memory_equal(&d, &e, sizeof d);
    assert_int_equal(hal_robot_by_model("roomba", &e), HAL_ERR_ARG);
    assert_string_equal(hal_sensor_kind_name(HAL_LASER), "laser");
    /* the check catches what it should */
    e.footprint[2][0] = -1.0; /* no longer convex */
    assert_int_equal(hal_robot_check(&e, why, sizeof why), HAL_ERR_ARG);
    e = d;
    e.sensor[0].range_max = 0.05;
    assert_int_equal(hal_robot_check(&e, why, sizeof why), HAL_ERR_ARG);
    assert_non_null(strstr(why, "min < max"));
}

static void test_labmate_description(void **state)
{
    (void)state;
    hal_robot_desc d = hal_robot_labmate();
    assert_int_equal(hal_robot_check(&d, NULL, 0), HAL_OK);
    assert_int_equal(hal_count_kind(&d, HAL_SONAR), 24);
    assert_int_equal(hal_count_kind(&d, HAL_IR), 12);
    for (int i = 0; i < 24; i++) {
        double h = remainder(i * 15 * DEG, 2 * M_PI);
        assert_true(fabs(remainder(d.sensor[i].heading - h, 2 * M_PI)) < 1e-12);
        assert_true(fabs(hypot(d.sensor[i].x, d.sensor[i].y) - 0.38) < 1e-12);
    }
    for (int i = 24; i < 36; i++) {
        assert_int_equal(d.sensor[i].kind, HAL_IR);
        assert_true(d.sensor[i].range_min == 0.1 && d.sensor[i].range_max == 0.8);
    }
}

static void test_groups_by_sector(void **state)
{
    (void)state;
    hal_robot_desc p = hal_robot_pioneer2dx();
    nav_groups_t g;
    assert_int_equal(hal_groups_by_sector(&p, hal_default_sectors, 3, 1, &g), 8);
    assert_int_equal(g.n_groups, 3);
    assert_int_equal(g.sonar_mask[HAL_GROUP_LEFT], 0x03);  /* 90, 50 */
    assert_int_equal(g.sonar_mask[HAL_GROUP_FRONT], 0x3C); /* 30, 10, -10, -30 */
    assert_int_equal(g.sonar_mask[HAL_GROUP_RIGHT], 0xC0); /* -50, -90 */
    /* overlapping: the +-30 sonars in both */
    assert_int_equal(hal_groups_by_sector(&p, hal_default_sectors, 3, 0, &g), 8);
    assert_int_equal(g.sonar_mask[HAL_GROUP_LEFT], 0x07);
    assert_int_equal(g.sonar_mask[HAL_GROUP_RIGHT], 0xE0);
    hal_robot_desc l = hal_robot_labmate();
    assert_int_equal(hal_groups_by_sector(&l, hal_default_sectors, 3, 1, &g), 17 + 9);
    assert_int_equal(g.sonar_mask[HAL_GROUP_FRONT], (1u << 0) | (1u << 1) | (1u << 2) |
                                                        (1u << 22) | (1u << 23));
    assert_int_equal(g.sonar_mask[HAL_GROUP_LEFT], 0x1F8u);             /* 45..120 */
    assert_int_equal(g.sonar_mask[HAL_GROUP_RIGHT], 0x3Fu << 16);       /* -120..-45 */
    assert_int_equal(g.ir_mask[HAL_GROUP_FRONT], (1 << 0) | (1 << 1) | (1 << 11));
    assert_int_equal(g.ir_mask[HAL_GROUP_LEFT], (1 << 2) | (1 << 3) | (1 << 4));
    assert_int_equal(g.ir_mask[HAL_GROUP_RIGHT], (1 << 8) | (1 << 9) | (1 << 10));
    /* a sector across the back wraps through 180 */
    hal_sector rear = {150, -150};
    assert_int_equal(hal_groups_by_sector(&l, &rear, 1, 1, &g), 5 + 3);
    assert_int_equal(g.sonar_mask[0], (1u << 10) | (1u << 11) | (1u << 12) | (1u << 13) |
                                          (1u << 14));
    /* errors */
    assert_int_equal(hal_groups_by_sector(&p, hal_default_sectors, 0, 1, &g), -1);
    hal_sector many[NAV_MAX_GROUPS + 1] = {{0, 0}};
    assert_int_equal(hal_groups_by_sector(&p, many, NAV_MAX_GROUPS + 1, 1, &g), -1);
    assert_int_equal(hal_groups_by_sector(NULL, hal_default_sectors, 3, 1, &g), -1);
}

static void test_frame_to_nav(void **state)
{
    (void)state;
    hal_robot_desc d = hal_robot_labmate();
    hal_frame f;
    hal_frame_clear(&f, &d);
    assert_int_equal(f.n_ranges, 38);
    f.range[0] = 1.5;
    f.range[1] = 0.0001;
    f.range[2] = 40000.0; /* beyond Q15.16 */
    f.range[3] = -0.2;
    f.range[24] = 0.25;   /* IR 0 */
    f.range[35] = 0.75;   /* IR 11 */
    f.bumpers = 2;
    f.t = 1.2346;
    f.x = -3.25;
    f.y = 7.5;
    f.theta = 1.5 * M_PI; /* -90 degrees */
    nav_sensors_t s;
    assert_int_equal(hal_frame_to_nav(&f, &d, &s), HAL_OK);
    assert_int_equal(s.n_sonar, 24);
    assert_int_equal(s.n_ir, 12);
    assert_int_equal(s.sonar[0], FX_Q16_RATIO(3, 2));
    assert_int_equal(s.sonar[1], 7); /* 0.0001 * 65536 = 6.55 -> 7 */
    assert_int_equal(s.sonar[2], NAV_NO_ECHO);
    assert_int_equal(s.sonar[3], 0);
    assert_int_equal(s.sonar[4], NAV_NO_ECHO);
    assert_int_equal(s.ir[0], FX_Q16_RATIO(1, 4));
    assert_int_equal(s.ir[11], FX_Q16_RATIO(3, 4));
    assert_int_equal(s.ir[5], NAV_NO_ECHO);
    assert_int_equal(s.bumpers, 2);
    assert_int_equal(s.t_ms, 1235);
    assert_int_equal(s.x, -FX_Q16_RATIO(13, 4));
    assert_int_equal(s.y, FX_Q16_RATIO(15, 2));
    assert_int_equal(s.theta_deg, FX_Q16_INT(-90));
    f.t = 4294967.2961; /* wraps past 2^32 ms */
    f.theta = M_PI;
    assert_int_equal(hal_frame_to_nav(&f, &d, &s), HAL_OK);
    assert_int_equal(s.t_ms, 0);
    assert_int_equal(s.theta_deg, FX_Q16_INT(180));
    f.n_ranges = 3; /* does not match the description */
    assert_int_equal(hal_frame_to_nav(&f, &d, &s), HAL_ERR_ARG);
    assert_int_equal(hal_to_q16(1e12), FX_Q16_MAX);
    assert_int_equal(hal_to_q16(-1e12), FX_Q16_MIN);
    assert_int_equal(hal_to_q16(NAN), 0);
    assert_int_equal(hal_to_q16(-1.0), -FX_Q16_ONE);
}

static sim_t *make(const char *name)
{
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_builtin(&w, name, err, sizeof err) != 0) {
        return NULL;
    }
    sim_t *s = sim_create(&w, 3, NULL);
    world_free(&w);
    return s;
}

static void test_lockstep(void **state)
{
    (void)state;
    sim_t *s = make("open");
    assert_non_null(s);
    hal_t h;
    assert_int_equal(sim_hal_init(&h, s, 0, SIM_HAL_LOCKSTEP), HAL_OK);
    hal_frame f;
    hal_robot_desc d;
    assert_int_equal(hal_read(&h, &f, 0.1), HAL_ERR_STATE); /* not open */
    assert_string_equal(hal_error(&h), "read: not open");
    assert_int_equal(hal_stop(&h), HAL_OK);                 /* stop works in any state */
    assert_int_equal(hal_open(&h), HAL_OK);
    assert_int_equal(hal_describe(&h, &d), HAL_OK);
    assert_memory_equal(&d, sim_robot_desc(s, 0), sizeof d);
    assert_int_equal(hal_read(&h, &f, 0.1), HAL_OK); /* the initial frame */
    assert_true(f.t == 0.0 && f.seq == 0);
    hal_cmd c = {0.5, 0.0};
    assert_int_equal(hal_write(&h, &c), HAL_OK);
    assert_int_equal(hal_read(&h, &f, 0.1), HAL_OK); /* one control period later */
    assert_true(fabs(f.t - 0.1) < 1e-12 && f.seq == 1);
    assert_true(fabs(hal_now(&h) - 0.1) < 1e-12);
    assert_int_equal(hal_sleep_until(&h, 5.0), HAL_OK); /* time moves only in read */
    assert_true(fabs(hal_now(&h) - 0.1) < 1e-12);
    for (int k = 0; k < 9; k++) {
        assert_int_equal(hal_read(&h, &f, 0.1), HAL_OK);
    }
    assert_int_equal(f.seq, 10);
    sim_pose p = sim_truth_pose(s, 0);
    assert_true(hypot(p.x - 1, p.y - 1) > 0.3); /* it moved */
    hal_cmd bad = {NAN, 0};
    assert_int_equal(hal_write(&h, &bad), HAL_ERR_ARG); /* refused, robot stopped */
    hal_cmd now = sim_get_cmd(s, 0);
    assert_true(now.v == 0.0 && now.w == 0.0);
    assert_int_equal(hal_write(&h, &c), HAL_OK);
    hal_close(&h); /* stops the robot */
    assert_null(h.ops);
    now = sim_get_cmd(s, 0);
    assert_true(now.v == 0.0 && now.w == 0.0);
    hal_close(&h); /* harmless twice */
    assert_int_equal(hal_read(&h, &f, 0), HAL_ERR_ARG);
    assert_int_equal(sim_hal_init(&h, s, 5, SIM_HAL_LOCKSTEP), HAL_ERR_ARG);
    sim_destroy(s);
}

static void test_external_step(void **state)
{
    (void)state;
    sim_t *s = make("head-on");
    assert_non_null(s);
    hal_t a, b;
    assert_int_equal(sim_hal_init(&a, s, 0, SIM_HAL_EXTERNAL), HAL_OK);
    assert_int_equal(sim_hal_init(&b, s, 1, SIM_HAL_EXTERNAL), HAL_OK);
    assert_int_equal(hal_open(&a), HAL_OK);
    assert_int_equal(hal_open(&b), HAL_OK);
    hal_frame f;
    for (int k = 0; k < 5; k++) {
        assert_int_equal(hal_read(&a, &f, 1.0), HAL_OK);
        assert_int_equal(f.seq, (uint32_t)k);
        assert_int_equal(hal_read(&a, &f, 1.0), HAL_TIMEOUT); /* same step: nothing new */
        assert_int_equal(hal_read(&b, &f, 1.0), HAL_OK);
        sim_step(s, 0.1);
    }
    assert_int_equal(sim_steps(s), 5); /* the HALs never stepped */
    hal_close(&a);
    hal_close(&b);
    sim_destroy(s);
}

/* The control loop as fgctl will run it, over the in-process HAL. */
static void test_loop_reaches_goal(void **state)
{
    (void)state;
    sim_t *s = make("open");
    assert_non_null(s);
    hal_t h;
    assert_int_equal(sim_hal_init(&h, s, 0, SIM_HAL_LOCKSTEP), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_OK);
    hal_robot_desc d;
    assert_int_equal(hal_describe(&h, &d), HAL_OK);
    const world_robot *r = sim_robot(s, 0);
    nav_groups_t g;
    assert_int_equal(hal_groups_by_sector(&d, hal_default_sectors, 3, 1, &g), 8);
    int at = 0;
    for (int k = 0; k < 600 && !at; k++) {
        hal_frame f;
        nav_sensors_t ns;
        assert_int_equal(hal_read(&h, &f, 1.0), HAL_OK);
        assert_int_equal(hal_frame_to_nav(&f, &d, &ns), HAL_OK);
        hal_cmd c = sim_demo_control(&d, &f, r->goal_x, r->goal_y, &at);
        assert_int_equal(hal_write(&h, &c), HAL_OK);
    }
    assert_true(at);
    hal_close(&h);
    sim_destroy(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pioneer_description), cmocka_unit_test(test_labmate_description),
        cmocka_unit_test(test_groups_by_sector),    cmocka_unit_test(test_frame_to_nav),
        cmocka_unit_test(test_lockstep),            cmocka_unit_test(test_external_step),
        cmocka_unit_test(test_loop_reaches_goal),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
