/* test_learn.c: the trainer's learning runs (host/trainer/learn.c) and its
 * episode runner (learn_episode.c): the reward, the start poses, one
 * episode, determinism, resuming in the middle of an episode, the learned
 * controller file. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "test_learn_util.h"

#include "host/simulator/sim.h"
#include "host/simulator/world_gen.h"
#include "host/trainer/eval.h"
#include "host/trainer/eval_suite.h"
#include "host/trainer/learn_suite.h"
#include "hal/hal_robot.h"
#include "hal/hal_nav.h"

#define Q(x) ((fx_q16_t)lround((x) * 65536.0))

static learn_outcome_t outcome(double d0, double d1, double travel, double near0, double near1)
{
    learn_outcome_t x;
    memset(&x, 0, sizeof x);
    x.o.goal_dist_before_m = Q(d0);
    x.o.goal_dist_after_m = Q(d1);
    x.o.v = Q(0.3);
    x.o.left_m = NAV_NO_ECHO;
    x.o.right_m = NAV_NO_ECHO;
    x.travel_m = Q(travel);
    x.near_before_m = near0 < 0 ? NAV_NO_ECHO : Q(near0);
    x.near_after_m = near1 < 0 ? NAV_NO_ECHO : Q(near1);
    x.wall_before_m = NAV_NO_ECHO;
    x.front_m = NAV_NO_ECHO;
    return x;
}

static void test_reward_plain_is_lcs_reward(void **state)
{
    (void)state;
    learn_def_t d = learn_default_def(NAV_BG);
    d.shaping = 0;
    learn_outcome_t x = outcome(5.0, 4.97, 0.03, 0.2, 0.15);
    assert_int_equal(learn_reward(&d, &x), lcs_reward(&d.reward, NAV_BG, &x.o));
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE);
    x.o.collision = 1;
    assert_int_equal(learn_reward(&d, &x), 0);
    d.reward.speed_weight = Q(2.0);
    x.o.collision = 0;
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE + Q(0.6));
}

static void test_reward_shaping_bg(void **state)
{
    (void)state;
    learn_def_t d = learn_default_def(NAV_BG);
    d.shaping = 1;
    /* Straight at the goal, nothing near: the whole reward. */
    learn_outcome_t x = outcome(5.0, 4.97, 0.03, -1, -1);
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE);
    /* At 60 degrees to it: half. */
    x = outcome(5.0, 5.0 - 0.015, 0.03, -1, -1);
    assert_near(dbl(learn_reward(&d, &x)), 0.5, 1e-3);
    /* Turning towards the goal on the spot earns the whole reward. */
    x = outcome(5.0, 5.0, 0.0, 2.0, 2.0);
    x.bearing_before_deg = Q(-90);
    x.bearing_after_deg = Q(-86);
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE);
    x.bearing_after_deg = Q(-94);
    assert_int_equal(learn_reward(&d, &x), 0);
    /* vmg: against the top speed's reach, not the step's own travel: half
     * the top speed straight at the goal earns half, at 60 degrees a
     * quarter; the turn on the spot still earns the whole reward. */
    d.shaping = LEARN_SHAPING_VMG;
    x = outcome(5.0, 4.97, 0.03, -1, -1);
    x.reach_m = Q(0.06);
    assert_near(dbl(learn_reward(&d, &x)), 0.5, 1e-3);
    x = outcome(5.0, 5.0 - 0.015, 0.03, -1, -1);
    x.reach_m = Q(0.06);
    assert_near(dbl(learn_reward(&d, &x)), 0.25, 1e-3);
    x = outcome(5.0, 4.94, 0.06, -1, -1);
    x.reach_m = Q(0.06);
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE);
    x = outcome(5.0, 5.0, 0.0, 2.0, 2.0);
    x.reach_m = Q(0.06);
    x.bearing_before_deg = Q(-90);
    x.bearing_after_deg = Q(-86);
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE);
    x.bearing_after_deg = Q(-94);
    assert_int_equal(learn_reward(&d, &x), 0); /* not centred */
    /* Centred: a step that misses costs as much. */
    d.shaping = 2;
    assert_int_equal(learn_reward(&d, &x), -FX_Q16_ONE);
    x = outcome(5.0, 4.97, 0.03, -1, -1);
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE);
    /* Near something: only getting away earns; closing in costs. */
    x = outcome(5.0, 4.97, 0.03, 0.30, 0.27);
    assert_int_equal(learn_reward(&d, &x), -FX_Q16_ONE);
    x = outcome(5.0, 5.01, 0.03, 0.27, 0.30);
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE);
    x = outcome(5.0, 4.97, 0.03, 0.30, 0.30);
    assert_int_equal(learn_reward(&d, &x), 0);
    x.o.collision = 1;
    assert_int_equal(learn_reward(&d, &x), 0);
}

static void test_reward_shaping_wall(void **state)
{
    (void)state;
    learn_def_t d = learn_default_def(NAV_BL);
    d.shaping = 1;
    learn_outcome_t x = outcome(5, 5, 0.03, 1.6, 1.6); /* clear of the danger zone */
    x.o.left_m = Q(0.8);
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE); /* in the band, moving */
    x.o.v = Q(0.05);
    assert_int_equal(learn_reward(&d, &x), 0);          /* too slow */
    x.o.v = Q(0.3);
    x.o.left_m = Q(1.4);
    x.wall_before_m = Q(1.45);
    x.near_before_m = x.near_after_m = Q(1.4);
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE); /* back towards the band */
    x.wall_before_m = Q(1.35);
    assert_int_equal(learn_reward(&d, &x), 0);          /* away from it */
    d.shaping = 2;
    assert_int_equal(learn_reward(&d, &x), -FX_Q16_ONE);
    /* BR follows the right side. */
    d.base = NAV_BR;
    x.o.right_m = Q(0.9);
    assert_int_equal(learn_reward(&d, &x), FX_Q16_ONE);
}

static void test_start_pose(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    learn_def_t d = learn_default_def(NAV_BG);
    world_t scratch;
    world_init(&scratch);
    assert_int_equal(world_copy(&scratch, &t->world), 0);
    const world_robot *wr = &t->world.robot[0];
    int moved = 0;
    for (uint32_t e = 0; e < 50; e++) {
        double x, y, th, x2, y2, th2;
        learn_start_pose(&t->env, &d, 7, e, &scratch, &x, &y, &th);
        learn_start_pose(&t->env, &d, 7, e, &scratch, &x2, &y2, &th2);
        assert_true(x == x2 && y == y2 && th == th2); /* a function of seed and episode */
        assert_true(hypot(x - wr->x, y - wr->y) <= d.jitter_m + 1e-9);
        double dd = fabs(remainder(th * 180 / M_PI - wr->deg, 360.0));
        assert_true(dd <= d.jitter_deg + 1e-6);
        moved += hypot(x - wr->x, y - wr->y) > 0.01;
    }
    assert_true(moved > 40);
    assert_true(scratch.robot[0].x == wr->x && scratch.robot[0].deg == wr->deg);
    d.jitter_m = 0;
    d.jitter_deg = 0;
    double x, y, th;
    learn_start_pose(&t->env, &d, 7, 3, &scratch, &x, &y, &th);
    assert_true(x == wr->x && y == wr->y);
    assert_near(th, wr->deg * M_PI / 180, 1e-12);
    world_free(&scratch);
    test_env_free(t);
}

/* With env.gen every episode gets its own generated world, gen-K with K
 * drawn from the range by (seed, index) alone; the episode's goal and world
 * are that world's. */
static void test_generated_worlds(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("gen-100");
    t->env.gen = LEARN_GEN_WORLDS;
    t->env.gen_first = 100;
    t->env.gen_last = 199;
    snprintf(t->env.world_spec, sizeof t->env.world_spec, "gen:100-199");
    int seen[100] = {0}, distinct = 0;
    for (uint32_t i = 0; i < 400; i++) {
        uint32_t k = learn_episode_world(&t->env, 5, i);
        assert_true(k >= 100 && k <= 199);
        assert_int_equal(k, learn_episode_world(&t->env, 5, i));
        distinct += !seen[k - 100];
        seen[k - 100] = 1;
    }
    assert_true(distinct >= 90); /* 400 draws of 100: all but ~2 expected */
    assert_int_not_equal(learn_episode_world(&t->env, 5, 0) * 1000u + learn_episode_world(&t->env, 5, 1),
                         learn_episode_world(&t->env, 6, 0) * 1000u + learn_episode_world(&t->env, 6, 1));
    learn_env_t one = t->env;
    one.gen_first = one.gen_last = 4294967295u;
    assert_int_equal(learn_episode_world(&one, 5, 3), 4294967295u);
    one.gen_first = 0; /* the whole range: its span 2^32 does not wrap */
    assert_int_not_equal(learn_episode_world(&one, 5, 3), learn_episode_world(&one, 5, 4));

    learn_def_t d = test_def(NAV_BG, 1);
    d.jitter_m = 0.5;
    d.jitter_deg = 90;
    char err[RB_ERR_MAX];
    const rb_block_t *bg = rb_find_block_const(&t->rules, "BG");
    nav_def_t nav;
    assert_int_equal(learn_nav_def(&t->env, NAV_BG, &bg->engine, &nav, err, sizeof err), 0);
    world_t scratch, want;
    world_init(&scratch);
    assert_int_equal(world_copy(&scratch, &t->world), 0);
    learn_episode_t e = {.env = &t->env, .def = &d, .nav = &nav, .scratch = &scratch};
    world_gen_def gd = world_gen_default_def();
    for (uint32_t i = 0; i < 5; i++) {
        uint32_t k = learn_episode_world(&t->env, 5, i);
        assert_int_equal(learn_episode_begin(&e, 5, i, learn_sim_seed(5, i), err, sizeof err), 0);
        assert_int_equal(world_gen(&want, &gd, k, err, sizeof err), 0);
        char name[WORLD_NAME_MAX];
        snprintf(name, sizeof name, "gen-%u", k);
        assert_string_equal(scratch.name, name);
        assert_true(e.goal_x == want.robot[0].goal_x && e.goal_y == want.robot[0].goal_y);
        /* the jittered start is within the jitter of the world's, which is
         * left as generated (the start poses tried move the same robot) */
        const world_robot *sr = &scratch.robot[0], *wr = &want.robot[0];
        assert_true(sr->x == wr->x && sr->y == wr->y && sr->deg == wr->deg);
        sim_pose at = sim_truth_pose(e.sim, 0);
        assert_true(hypot(at.x - wr->x, at.y - wr->y) <= d.jitter_m + 1e-9);
        world_free(&want);
        learn_episode_end(&e);
        /* the same episode twice: the same result */
        learn_episode_result_t a, b;
        assert_int_equal(learn_episode_run(&e, 5, i, learn_sim_seed(5, i), NULL, &a, err, sizeof err), 0);
        assert_int_equal(learn_episode_run(&e, 5, i, learn_sim_seed(5, i), NULL, &b, err, sizeof err), 0);
        assert_true(a.reward == b.reward && a.steps == b.steps && a.success == b.success);
    }
    world_free(&scratch);
    test_env_free(t);
}

/* The suite's train split as training worlds (learn_suite.h): the spec's
 * families, each drawn; train seeds only; a function of (seed, index); the
 * episode's world is that suite world; bad specs refused. */
static void test_suite_worlds(void **state)
{
    (void)state;
    int fam[LEARN_SUITE_MAX_FAMILIES], n = 0;
    assert_int_equal(learn_suite_parse("suite:doors,posts", fam, &n), 1);
    assert_int_equal(n, 2);
    assert_int_equal(fam[0], suite_family_find("doors"));
    assert_int_equal(learn_suite_parse("open", fam, &n), 0);
    assert_int_equal(learn_suite_parse("suite:", fam, &n), -1);
    assert_int_equal(learn_suite_parse("suite:doors,", fam, &n), -1);
    assert_int_equal(learn_suite_parse("suite:doors,doors", fam, &n), -1);
    assert_int_equal(learn_suite_parse("suite:swap", fam, &n), 1); /* several robots: self-play */
    assert_int_equal(learn_suite_parse("suite:lobby", fam, &n), -1);
    test_env_t *t = test_env_new("doors-1");
    t->env.gen = LEARN_GEN_SUITE;
    assert_int_equal(learn_suite_parse("suite:doors,posts", t->env.fam, &t->env.n_fam), 1);
    int drawn[2] = {0, 0};
    for (uint32_t i = 0; i < 200; i++) {
        int f, g;
        uint32_t ws, wt;
        learn_episode_suite_world(&t->env, 5, i, &f, &ws);
        learn_episode_suite_world(&t->env, 5, i, &g, &wt);
        assert_true(f == g && ws == wt);
        assert_int_equal(suite_split_of(ws), SUITE_TRAIN);
        drawn[f == t->env.fam[0] ? 0 : 1]++;
        assert_true(f == t->env.fam[0] || f == t->env.fam[1]);
    }
    assert_true(drawn[0] > 60 && drawn[1] > 60);
    learn_def_t d = test_def(NAV_BG, 1);
    char err[RB_ERR_MAX];
    const rb_block_t *bg = rb_find_block_const(&t->rules, "BG");
    nav_def_t nav;
    assert_int_equal(learn_nav_def(&t->env, NAV_BG, &bg->engine, &nav, err, sizeof err), 0);
    world_t scratch;
    world_init(&scratch);
    assert_int_equal(world_copy(&scratch, &t->world), 0);
    learn_episode_t e = {.env = &t->env, .def = &d, .nav = &nav, .scratch = &scratch};
    for (uint32_t i = 0; i < 4; i++) {
        int f;
        uint32_t ws;
        learn_episode_suite_world(&t->env, 5, i, &f, &ws);
        assert_int_equal(learn_episode_begin(&e, 5, i, learn_sim_seed(5, i), err, sizeof err), 0);
        char name[WORLD_NAME_MAX];
        snprintf(name, sizeof name, "%s-%u", suite_family_name(f), ws);
        assert_string_equal(scratch.name, name);
        learn_episode_end(&e);
    }
    /* a Labmate's episode (clutter-lm) runs the controller set up for a
     * Labmate, not for the Pioneer of the first world */
    assert_int_equal(learn_suite_parse("suite:doors,clutter-lm", t->env.fam, &t->env.n_fam), 1);
    int lm = 0, pioneer = 0;
    for (uint32_t i = 0; i < 40 && (lm == 0 || pioneer == 0); i++) {
        int f;
        uint32_t ws;
        learn_episode_suite_world(&t->env, 5, i, &f, &ws);
        assert_int_equal(learn_episode_begin(&e, 5, i, learn_sim_seed(5, i), err, sizeof err), 0);
        fx_q16_t want = hal_to_q16(scratch.robot[0].desc.wheel_base);
        assert_true(e.ctrl.def.wheel_base_m == want);
        lm += f == suite_family_find("clutter-lm");
        pioneer += f == suite_family_find("doors");
        learn_episode_end(&e);
    }
    assert_true(lm > 0 && pioneer > 0);
    assert_true(hal_robot_labmate().wheel_base != hal_robot_pioneer2dx().wheel_base);
    world_free(&scratch);
    test_env_free(t);
}

/* The episode runner (learn_episode_*): a function of (seed, index, sim
 * seed); learn_episode_run is begin, steps and end; a stop is honoured. */
static void test_episode_runner(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    learn_def_t d = test_def(NAV_BG, 1);
    char err[RB_ERR_MAX];
    const rb_block_t *bg = rb_find_block_const(&t->rules, "BG");
    assert_non_null(bg);
    nav_def_t nav;
    assert_int_equal(learn_nav_def(&t->env, NAV_BG, &bg->engine, &nav, err, sizeof err), 0);
    assert_int_equal(nav.selector, NAV_SEL_FIXED);
    assert_int_equal(nav.fixed_base, NAV_BG);
    world_t scratch;
    world_init(&scratch);
    assert_int_equal(world_copy(&scratch, &t->world), 0);
    learn_episode_t e = {.env = &t->env, .def = &d, .nav = &nav, .scratch = &scratch};
    learn_episode_end(&e); /* nothing running: no-op */
    assert_int_equal(learn_max_steps(&d), 150u);
    int some_reward = 0;
    for (uint32_t index = 0; index < 3; index++) {
        uint64_t ss = learn_sim_seed(5, index);
        learn_episode_result_t a, b;
        assert_int_equal(learn_episode_run(&e, 5, index, ss, NULL, &a, err, sizeof err), 0);
        assert_null(e.sim);
        assert_int_equal(learn_episode_run(&e, 5, index, ss, NULL, &b, err, sizeof err), 0);
        assert_true(a.reward == b.reward && a.steps == b.steps && a.success == b.success &&
                    a.collision == b.collision);
        assert_true(a.steps >= 1 && a.steps <= learn_max_steps(&d));
        assert_false(a.success && a.collision);
        some_reward |= a.reward != 0;
        /* The same by hand. */
        assert_int_equal(learn_episode_begin(&e, 5, index, ss, err, sizeof err), 0);
        learn_episode_result_t m = {0};
        for (;;) {
            learn_outcome_t x;
            nav_status_t halted = NAV_RUNNING;
            int k = learn_episode_step(&e, &x, &halted, err, sizeof err);
            assert_true(k == 0 || k == 1);
            if (k == 1) {
                m.success = halted == NAV_AT_GOAL;
                m.collision = halted == NAV_BUMPED;
                break;
            }
            if (x.o.collision) {
                m.collision = 1;
                break;
            }
            m.reward += learn_reward(&d, &x);
            if (e.step >= e.max_steps) {
                break;
            }
        }
        m.steps = e.step;
        learn_episode_end(&e);
        assert_true(m.reward == a.reward && m.steps == a.steps && m.success == a.success &&
                    m.collision == a.collision);
    }
    assert_true(some_reward);
    /* Another simulation seed or start: another episode (the start pose moves). */
    learn_episode_result_t x0, x1;
    assert_int_equal(learn_episode_run(&e, 5, 0, learn_sim_seed(5, 0), NULL, &x0, err, sizeof err), 0);
    assert_int_equal(learn_episode_run(&e, 5, 1, learn_sim_seed(5, 1), NULL, &x1, err, sizeof err), 0);
    assert_true(x0.reward != x1.reward || x0.steps != x1.steps);
    /* A stop already set: nothing runs. */
    atomic_int stop;
    atomic_init(&stop, 1);
    learn_episode_result_t s;
    assert_int_equal(learn_episode_run(&e, 5, 0, learn_sim_seed(5, 0), &stop, &s, err, sizeof err), 1);
    assert_int_equal(s.steps, 0);
    assert_null(e.sim);
    world_free(&scratch);
    test_env_free(t);
}

static learn_run_t *run_steps(const learn_env_t *env, const learn_def_t *d, uint32_t seed,
                              uint64_t steps)
{
    char err[RB_ERR_MAX];
    learn_run_t *r = learn_new(env, d, seed, err, sizeof err);
    if (r == NULL) {
        fail_msg("%s", err);
    }
    learn_end_t e = learn_run_until(r, NULL, steps);
    assert_int_not_equal(e, LEARN_FAILED);
    return r;
}

static void test_same_seed_same_run(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    learn_def_t d = test_def(NAV_BG, 6);
    learn_run_t *a = run_steps(&t->env, &d, 3, 0);
    learn_run_t *b = run_steps(&t->env, &d, 3, 0);
    learn_run_t *c = run_steps(&t->env, &d, 4, 0);
    assert_int_equal(learn_stats(a)->episode, 6);
    char *ta = test_pop_text(a), *tb = test_pop_text(b), *tc = test_pop_text(c);
    assert_string_equal(ta, tb);
    assert_true(strcmp(ta, tc) != 0);
    free(ta);
    free(tb);
    free(tc);
    learn_free(a);
    learn_free(b);
    learn_free(c);
    test_env_free(t);
}

/* Stop in the middle of an episode, save, read back, resume: the same as
 * never stopping. */
static void test_resume_mid_episode(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    learn_def_t d = test_def(NAV_BG, 5);
    learn_run_t *whole = run_steps(&t->env, &d, 9, 0);
    uint64_t total = learn_stats(whole)->steps;
    assert_true(total > 100);
    uint64_t cut = total / 2 + 7;
    learn_run_t *part = run_steps(&t->env, &d, 9, cut);
    assert_int_equal(learn_stats(part)->steps, cut);
    assert_true(learn_stats(part)->episode_step > 0);
    char *text = test_pop_text(part);
    assert_non_null(strstr(text, "\nepisode_start"));
    learn_pop_t p;
    char err[RB_ERR_MAX];
    if (learn_pop_parse("part.pop", text, &p, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    learn_run_t *back = learn_resume(&t->env, &p, err, sizeof err);
    if (back == NULL) {
        fail_msg("%s", err);
    }
    char *again = test_pop_text(back);
    assert_string_equal(text, again); /* the replay reached the saved state */
    assert_int_equal(learn_run_until(back, NULL, 0), LEARN_FINISHED);
    char *t1 = test_pop_text(whole), *t2 = test_pop_text(back);
    assert_string_equal(t1, t2);
    /* A state that the replay does not reach is refused. */
    p.now.pop[0].strength ^= 1;
    learn_run_t *bad = learn_resume(&t->env, &p, err, sizeof err);
    assert_null(bad);
    assert_non_null(strstr(err, "did not give the saved state"));
    learn_pop_free(&p);
    free(text);
    free(again);
    free(t1);
    free(t2);
    learn_free(whole);
    learn_free(part);
    learn_free(back);
    test_env_free(t);
}

static void test_rules_file(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bl");
    learn_def_t d = test_def(NAV_BL, 3);
    learn_run_t *r = run_steps(&t->env, &d, 1, 0);
    rb_file_t *f = malloc(sizeof *f);
    rb_file_t *back = malloc(sizeof *back);
    char err[RB_ERR_MAX];
    assert_int_equal(learn_rules(r, f, err, sizeof err), 0);
    assert_int_equal(f->n_blocks, 3);
    const rb_block_t *bl = rb_find_block_const(f, "BL");
    const rb_block_t *bg = rb_find_block_const(f, "BG");
    assert_non_null(bl);
    assert_non_null(bg);
    assert_int_equal(bl->n_rules, 81);
    /* BG is the expert's, BL the learned table. */
    assert_memory_equal(bg->rule_out, rb_find_block_const(&t->rules, "BG")->rule_out, 81 * 2);
    const lcs_t *s = learn_lcs(r);
    static uint8_t rin[81 * 4], rout[81 * 2];
    lcs_table_t tab;
    assert_int_equal(lcs_table_init(s, &tab, rin, rout, 81), LCS_OK);
    assert_memory_equal(bl->rule_out, rout, sizeof rout);
    /* Through the writer and the reader. */
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    assert_int_equal(rb_write_fcl(f, m), 0);
    fclose(m);
    assert_int_equal(rb_read_fcl_text("learned", text, len, back, err, sizeof err), 0);
    ctl_rules_t cr;
    assert_int_equal(ctl_rules_from_file(back, "learned", &cr, err, sizeof err), 0);
    assert_memory_equal(rb_find_block_const(back, "BL")->rule_out, rout, sizeof rout);
    free(text);
    free(f);
    free(back);
    learn_free(r);
    test_env_free(t);
}

static void test_every_base_runs(void **state)
{
    (void)state;
    static const char *const worlds[NAV_N_BASES] = {"train-bg", "train-bl", "train-br"};
    for (int b = 0; b < NAV_N_BASES; b++) {
        test_env_t *t = test_env_new(worlds[b]);
        learn_def_t d = test_def((nav_base_t)b, 3);
        learn_run_t *r = run_steps(&t->env, &d, 2, 0);
        const learn_stats_t *st = learn_stats(r);
        assert_int_equal(st->episode, 3);
        assert_int_equal(st->episode_step, 0);
        assert_true(st->successes + st->collisions <= 3);
        assert_true(st->steps > 0);
        assert_int_equal(lcs_check(learn_lcs(r)), LCS_OK);
        learn_free(r);
        test_env_free(t);
    }
}

static void test_bad_setup(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("open");
    char err[RB_ERR_MAX];
    learn_def_t d = test_def(NAV_BG, 1);
    t->env.robot = 3;
    assert_null(learn_new(&t->env, &d, 1, err, sizeof err));
    assert_non_null(strstr(err, "no robot"));
    t->env.robot = 0;
    d.lcs.per_antecedent = 1000;
    assert_null(learn_new(&t->env, &d, 1, err, sizeof err));
    d = test_def(NAV_BG, 1);
    d.lcs.f_bid = 0;
    assert_null(learn_new(&t->env, &d, 1, err, sizeof err));
    assert_non_null(strstr(err, "classifier system"));
    test_env_free(t);
}

/* --learner td: the settings, the optimistic strength, k resolved to every
 * message of the base. */
static void test_td_learner(void **state)
{
    (void)state;
    learn_def_t d = learn_default_def(NAV_BG);
    learn_def_td(&d);
    assert_int_equal(d.lcs.payment, LCS_PAY_BUCKET);
    assert_int_equal(d.lcs.f_bid, (lcs_rate_t)(0.1 * LCS_RATE_ONE + 0.5));
    assert_int_equal(d.lcs.life_tax, 0);
    assert_int_equal(d.lcs.n_gen, 0);
    assert_int_equal(d.lcs.no_progress_steps, 0);
    assert_int_equal(d.lcs.ga_after_collision, 1);
    assert_int_equal(d.lcs.per_antecedent, LEARN_K_MESSAGES);
    assert_int_equal(d.episodes, 4000);
    /* unit / (f_bid (1 - discount)) rounded up to a sixteenth: 1 / (0.1 *
     * 0.1) = 99.994 with the Q15.16 discount 0.9 (58982/65536), so 100. */
    assert_int_equal(d.lcs.initial_strength, FX_Q16_INT(100));
    d.lcs.discount = FX_Q16_RATIO(1, 2); /* 1 / (0.1 * 0.5) = 20 */
    assert_int_equal(learn_td_strength(&d), FX_Q16_INT(20));
    d.lcs.discount = 52428; /* 0.799988: 49.997, up to 50 */
    assert_int_equal(learn_td_strength(&d), FX_Q16_INT(50));
    d.lcs.discount = 52429; /* 0.800003 (--discount 0.8): 50.0008, up to 50 + 1/16 */
    assert_int_equal(learn_td_strength(&d), FX_Q16_INT(50) + FX_Q16_ONE / 16);
    d.lcs.discount = FX_Q16_ONE; /* taken as 0.99: 1000, rounded up */
    assert_true(learn_td_strength(&d) >= FX_Q16_INT(1000) &&
                learn_td_strength(&d) <= FX_Q16_INT(1000) + FX_Q16_ONE / 16);
    d.lcs.f_bid = 1; /* the largest value is the strength's limit */
    assert_int_equal(learn_td_strength(&d), LCS_STRENGTH_MAX);
    learn_def_t l = learn_default_def(NAV_BL);
    learn_def_td(&l);
    assert_int_equal(l.episodes, 5000);

    test_env_t *t = test_env_new("open");
    learn_def_t r_def = learn_default_def(NAV_BG);
    learn_def_td(&r_def);
    r_def.episodes = 1;
    learn_run_t *r = run_steps(&t->env, &r_def, 3, 0);
    assert_int_equal(learn_get_def(r)->lcs.per_antecedent, 15); /* 3 LinVel x 5 RotVel */
    char *text = test_pop_text(r);
    assert_non_null(strstr(text, "\nclassifiers 1215\n"));
    assert_non_null(strstr(text, "\nper_antecedent 15\n"));
    free(text);
    /* The strengths start optimistic: no classifier is worth more. */
    assert_true(learn_stats(r)->steps > 0);
    assert_true(learn_mean_strength(r) <= r_def.lcs.initial_strength + 16);
    assert_true(learn_mean_strength(r) < r_def.lcs.initial_strength); /* and some have fallen */
    learn_free(r);
    test_env_free(t);
}

/* --check val: a check scores the whole controller on the validation worlds
 * exactly as `trainer eval` does. With the GA off and every classifier
 * seeded from the expert's rules, the checked rules are the expert's, so the
 * check's successes are eval_world's on those worlds; random messages score
 * fewer. */
static void test_validation_check(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    learn_def_t d = test_def(NAV_BG, 1);
    d.check = LEARN_CHECK_VAL;
    d.check_every = 1;
    d.check_episodes = 1;
    d.scratch = 0;
    d.lcs.n_gen = 0;
    d.lcs.ga_after_collision = 0;
    d.lcs.no_progress_steps = 0;
    int n_val = 0;
    while (world_builtin_val_names[n_val] != NULL) {
        n_val++;
    }
    assert_true(n_val >= 3);
    assert_int_equal(learn_check_runs(&d), (uint32_t)n_val);
    learn_run_t *r = run_steps(&t->env, &d, 1, 0);
    const learn_best_t *b = learn_best(r);
    assert_true(b->have);
    assert_int_equal(b->episode, 1);

    ctl_rules_t expert;
    char err[RB_ERR_MAX];
    assert_int_equal(ctl_rules_from_file(&t->rules, "expert", &expert, err, sizeof err), 0);
    eval_opts_t o = eval_default_opts();
    o.seeds = 1;
    int succ = 0, coll = 0;
    for (int i = 0; i < n_val; i++) {
        world_t w;
        eval_result_t res;
        assert_int_equal(world_builtin(&w, world_builtin_val_names[i], err, sizeof err), 0);
        assert_int_equal(eval_world(&w, world_builtin_val_names[i], &expert, &o, &res, err,
                                    sizeof err), 0);
        world_free(&w);
        assert_false(world_builtin_is_test(world_builtin_val_names[i]));
        succ += res.successes;
        coll += res.collisions;
    }
    assert_true(succ > 0);
    assert_int_equal(b->successes, (uint32_t)succ);
    assert_true(b->reward <= -(int64_t)coll * LEARN_VAL_COLLISION);
    assert_true(b->reward > -(int64_t)(coll + 1) * LEARN_VAL_COLLISION);
    char *text = test_pop_text(r);
    assert_non_null(strstr(text, "\ncheck val\n"));
    free(text);
    learn_free(r);

    d.scratch = 1; /* random messages */
    learn_run_t *x = run_steps(&t->env, &d, 1, 0);
    assert_true(learn_best(x)->successes < (uint32_t)succ);
    learn_free(x);
    test_env_free(t);
}

/* Self-play: in a suite world of several robots one of them learns, drawn
 * per episode, and every other robot drives to its goal with the same
 * rules; a single-robot world has no peers. */
static void test_self_play(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    t->env.gen = LEARN_GEN_SUITE;
    assert_int_equal(learn_suite_parse("suite:swap", t->env.fam, &t->env.n_fam), 1);
    learn_def_t d = test_def(NAV_BG, 1);
    nav_def_t nd;
    char err[RB_ERR_MAX];
    world_t scratch;
    world_init(&scratch);
    ctl_rules_t expert;
    assert_int_equal(ctl_rules_from_file(&t->rules, "expert", &expert, err, sizeof err), 0);
    int seen[WORLD_MAX_ROBOTS] = {0}, moved = 0;
    for (uint32_t i = 0; i < 12; i++) {
        learn_env_t first = t->env;
        first.world = t->env.world; /* learn_nav_def's shape; the episode sets its own */
        assert_int_equal(learn_nav_def(&first, NAV_BG, expert.base[NAV_BG], &nd, err, sizeof err), 0);
        learn_episode_t e = {.env = &t->env, .def = &d, .nav = &nd, .scratch = &scratch};
        assert_int_equal(learn_episode_begin(&e, 3, i, learn_sim_seed(3, i), err, sizeof err), 0);
        assert_true(e.n_robots >= 4);
        assert_non_null(e.peer);
        seen[e.robot] = 1;
        int other = e.robot == 0 ? 1 : 0;
        sim_pose p0 = sim_truth_pose(e.sim, other);
        learn_outcome_t x;
        nav_status_t halted;
        for (int k = 0; k < 20; k++) {
            if (learn_episode_step(&e, &x, &halted, err, sizeof err) != 0) {
                break;
            }
        }
        sim_pose p1 = sim_truth_pose(e.sim, other);
        moved += hypot(p1.x - p0.x, p1.y - p0.y) > 0.05;
        learn_episode_end(&e);
    }
    int learners = 0;
    for (int i = 0; i < WORLD_MAX_ROBOTS; i++) {
        learners += seen[i];
    }
    assert_true(learners >= 3); /* the learner is drawn, not always the first */
    assert_true(moved >= 10);   /* the others drive */
    world_free(&scratch);
    test_env_free(t);
}

/* --check suite: the whole controller on the suite's validation split, the
 * base's families, the worlds after the closing comparison's: with the
 * expert's rules checked, the check's successes are eval_suite's there. */
static void test_suite_check(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    learn_def_t d = test_def(NAV_BG, 1);
    d.check = LEARN_CHECK_SUITE;
    d.check_every = 1;
    d.check_episodes = 2;
    d.scratch = 0;
    d.lcs.n_gen = 0;
    d.lcs.ga_after_collision = 0;
    d.lcs.no_progress_steps = 0;
    assert_int_equal(learn_check_runs(&d), 10u); /* doors, posts, clutter, clutter-lm, traps */
    learn_run_t *r = run_steps(&t->env, &d, 1, 0);
    const learn_best_t *b = learn_best(r);
    assert_true(b->have);

    ctl_rules_t expert;
    char err[RB_ERR_MAX];
    assert_int_equal(ctl_rules_from_file(&t->rules, "expert", &expert, err, sizeof err), 0);
    suite_def nav;
    assert_int_equal(suite_builtin(&nav, "nav", err, sizeof err), 0);
    eval_suite_opts_t so;
    memset(&so, 0, sizeof so);
    so.suite = &nav;
    so.split = SUITE_VALIDATION;
    so.first_world = LEARN_EVAL_WORLDS;
    so.max_worlds = 2;
    so.jobs = 1;
    static const char *const bg[] = {"doors", "posts", "clutter", "clutter-lm", "traps"};
    for (int i = 0; i < nav.n; i++) {
        for (int k = 0; k < 5; k++) {
            so.keep[i] |= nav.family[i] == suite_family_find(bg[k]);
        }
    }
    eval_opts_t o = eval_default_opts();
    o.seeds = 1;
    eval_suite_result_t *res = malloc(sizeof *res);
    assert_non_null(res);
    assert_int_equal(eval_suite(&so, &o, &expert, res, err, sizeof err), 0);
    assert_int_equal(res->overall.runs, 10);
    assert_true(res->overall.successes > 0);
    assert_int_equal(b->successes, (uint32_t)res->overall.successes);
    /* the tie-break pins the worlds: the time to the goal */
    assert_true(b->reward == -((int64_t)res->overall.collisions * LEARN_VAL_COLLISION +
                               llround(res->overall.time_s * res->overall.successes * 1000.0)));
    free(res);
    char *text = test_pop_text(r);
    assert_non_null(strstr(text, "\ncheck suite\n"));
    free(text);
    learn_free(r);

    learn_def_t w = d;
    w.base = NAV_BL; /* walls, corridors, doors, traps */
    assert_int_equal(learn_check_runs(&w), 8u);
    test_env_free(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reward_plain_is_lcs_reward),
        cmocka_unit_test(test_reward_shaping_bg),
        cmocka_unit_test(test_reward_shaping_wall),
        cmocka_unit_test(test_start_pose),
        cmocka_unit_test(test_episode_runner),
        cmocka_unit_test(test_generated_worlds),
        cmocka_unit_test(test_suite_worlds),
        cmocka_unit_test(test_same_seed_same_run),
        cmocka_unit_test(test_resume_mid_episode),
        cmocka_unit_test(test_rules_file),
        cmocka_unit_test(test_every_base_runs),
        cmocka_unit_test(test_bad_setup),
        cmocka_unit_test(test_validation_check),
        cmocka_unit_test(test_suite_check),
        cmocka_unit_test(test_self_play),
        cmocka_unit_test(test_td_learner),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
