/* test_ctl_sim.c: the expert controller in the in-process simulator,
 * through the same control loop fgctl runs (host/control), over the
 * in-process HAL. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "host/control/ctl.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_hal.h"

typedef struct {
    ctl_result_t result;
    uint32_t collisions;
    double elapsed, path;
} outcome_t;

/* A HAL over another that reports the front bumper pressed in every frame. */
static const hal_ops *inner_ops;
static int bumped_read(void *ctx, hal_frame *out, double timeout)
{
    int rc = inner_ops->read(ctx, out, timeout);
    out->bumpers |= 1u;
    return rc;
}

/* The progress line's goal distance comes from the pose: starting with a
 * bumper pressed (nav_step halts before it measures the goal) it said
 * "goal 0.00 m" with the goal metres away. */
static void test_progress_goal_with_bumper_pressed(void **state)
{
    (void)state;
    world_t w;
    char err[WORLD_ERR_MAX];
    world_init(&w);
    if (world_builtin(&w, "open", err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    sim_t *s = sim_create(&w, 1, NULL);
    assert_non_null(s);
    hal_t h;
    assert_int_equal(sim_hal_init(&h, s, 0, SIM_HAL_LOCKSTEP), HAL_OK);
    inner_ops = h.ops;
    hal_ops bumped = *h.ops;
    bumped.read = bumped_read;
    h.ops = &bumped;
    assert_int_equal(hal_open(&h), HAL_OK);
    hal_robot_desc robot;
    assert_int_equal(hal_describe(&h, &robot), HAL_OK);
    ctl_rules_t rules = ctl_rules_default();
    nav_def_t def;
    if (ctl_nav_def(&robot, &rules, &def, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    ctl_opts_t o = ctl_default_opts();
    o.goal_x = 7.0; /* the simulator's pose is the world's */
    o.goal_y = 0.0;
    o.time_limit = 2.5;
    char *text = NULL;
    size_t len = 0;
    o.progress = open_memstream(&text, &len);
    assert_non_null(o.progress);
    ctl_report_t rep;
    assert_int_equal(ctl_run(&h, &def, &o, &rep), CTL_TIMED_OUT);
    fclose(o.progress);
    sim_pose p = sim_truth_pose(s, 0);
    const char *g = strstr(text, "goal ");
    assert_non_null(g);
    double shown = atof(g + 5);
    double want = hypot(7.0 - p.x, 0.0 - p.y); /* it never moved */
    assert_true(want > 1.0);
    if (!(shown > want - 0.05 && shown < want + 0.05)) {
        fail_msg("progress says '%.40s', expected the goal %.2f m away", g, want);
    }
    free(text);
    hal_close(&h);
    sim_destroy(s);
    world_free(&w);
}

static outcome_t drive_rules(const char *world_name, uint64_t seed, int selector,
                             const ctl_rules_t *rules_in)
{
    world_t w;
    char err[WORLD_ERR_MAX];
    world_init(&w);
    if (world_builtin(&w, world_name, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    sim_t *s = sim_create(&w, seed, NULL);
    assert_non_null(s);
    hal_t h;
    assert_int_equal(sim_hal_init(&h, s, 0, SIM_HAL_LOCKSTEP), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_OK);
    hal_robot_desc robot;
    assert_int_equal(hal_describe(&h, &robot), HAL_OK);
    ctl_rules_t rules = rules_in ? *rules_in : ctl_rules_default();
    nav_def_t def;
    if (ctl_nav_def(&robot, &rules, &def, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    def.selector = (nav_selector_t)selector;
    ctl_opts_t o = ctl_default_opts();
    o.goal_x = w.robot[0].goal_x;
    o.goal_y = w.robot[0].goal_y;
    o.time_limit = 300;
    o.quiet = 1;
    ctl_report_t rep;
    outcome_t out;
    out.result = ctl_run(&h, &def, &o, &rep);
    out.collisions = sim_collisions(s, 0);
    out.elapsed = rep.elapsed;
    out.path = rep.path_m;
    print_message("%-10s seed %llu selector %s: %s in %.1f s, %.2f m, %u collisions %s\n",
                  world_name, (unsigned long long)seed, selector ? "bearing" : "distance",
                  ctl_result_str(out.result), out.elapsed, out.path, out.collisions, rep.error);
    hal_close(&h);
    sim_destroy(s);
    world_free(&w);
    return out;
}

static outcome_t drive(const char *world_name, uint64_t seed, int selector)
{
    return drive_rules(world_name, seed, selector, NULL);
}

static void test_open_world_reaches_goal_without_collision(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 3; seed++) {
        outcome_t o = drive("open", seed, NAV_SEL_DISTANCE);
        assert_int_equal(o.result, CTL_AT_GOAL);
        assert_int_equal(o.collisions, 0);
    }
}

/* Distance with two terms in BG and three in BL and BR: the controller
 * takes each rule base's own variables. */
static void test_two_term_distance_base(void **state)
{
    (void)state;
    rb_file_t *f = calloc(1, sizeof *f);
    char err[RB_ERR_MAX];
    assert_non_null(f);
    if (rb_read_fcl_file("rules/expert-2term.fcl", f, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    ctl_rules_t rules;
    if (ctl_rules_from_file(f, "rules/expert-2term.fcl", &rules, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    assert_int_equal(rules.base[NAV_BG]->inputs[1].n_terms, 2);
    assert_int_equal(rules.base[NAV_BL]->inputs[1].n_terms, 3);
    outcome_t o = drive_rules("open", 1, NAV_SEL_DISTANCE, &rules);
    assert_int_equal(o.result, CTL_AT_GOAL);
    assert_int_equal(o.collisions, 0);
    o = drive_rules("corridor", 1, NAV_SEL_BEARING, &rules);
    assert_int_equal(o.result, CTL_AT_GOAL);
    free(f);
}

static void test_report_other_worlds(void **state)
{
    (void)state;
    /* Figures for the notes; the success rate over all test worlds is
     * measured by the trainer's evaluation. */
    const char *worlds[] = {"cluttered", "narrow", "corridor", "u-trap"};
    for (size_t i = 0; i < sizeof worlds / sizeof worlds[0]; i++) {
        for (int sel = 0; sel <= 1; sel++) {
            (void)drive(worlds[i], 1, sel);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_progress_goal_with_bumper_pressed),
        cmocka_unit_test(test_open_world_reaches_goal_without_collision),
        cmocka_unit_test(test_two_term_distance_base),
        cmocka_unit_test(test_report_other_worlds),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
