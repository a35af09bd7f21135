/* learn.c: a learning run: episodes in the simulator with the classifier
 * system in the control loop (learn.h, docs/trainer.md). */
#include <assert.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "host/rules/rb_util.h" /* rb_write_atomic: temporary file, fsync, rename */
#include "host/trainer/eval.h"
#include "host/trainer/learn.h"
#include "host/trainer/eval_suite.h"
#include "host/trainer/learn_pop.h"
#include "host/trainer/learn_suite.h"

struct learn_run {
    const learn_env_t *env;
    learn_def_t def;
    uint32_t seed;
    const rb_block_t *shape; /* env's block of the base: the variables */
    lcs_t lcs;
    lcs_classifier_t *pop;
    lcs_table_t table;
    uint8_t rule_in[FZ_MAX_RULES * FZ_MAX_INPUTS];
    uint8_t rule_out[FZ_MAX_RULES * FZ_MAX_OUTPUTS];
    /* The classifier system as the current episode began (for a resume). */
    lcs_classifier_t *start_pop;
    lcs_rng_t start_rng;
    lcs_counters_t start_run;
    int64_t start_reward;
    nav_def_t nav;
    learn_episode_t ep; /* the learning episode */
    world_t scratch; /* a copy of the world to try start poses in */
    int in_episode;
    /* The check: the extracted rules on fixed starts; the best kept. */
    lcs_table_t check;
    uint8_t check_in[FZ_MAX_RULES * FZ_MAX_INPUTS];
    uint8_t check_out[FZ_MAX_RULES * FZ_MAX_OUTPUTS];
    learn_best_t best;
    uint32_t max_steps; /* per episode */
    learn_stats_t st;
    learn_progress_t prog;
    FILE *log;          /* the learning log (learn_set_log), or NULL */
    FILE *check_log;    /* the check log (learn_set_check_log), or NULL */
    double (*now)(void);/* its clock, and the time its seconds count from */
    double check_t0;
    uint64_t ep_steps0; /* st.steps as the current episode began */
    char err[512];
};

/* ---- the run ------------------------------------------------------------ */

/* The run without its population: the controller, the table, the scratch
 * world. The caller fills the population (lcs_init or a saved state). */
static learn_run_t *learn_alloc(const learn_env_t *env, const learn_def_t *def, char *err,
                                size_t errlen)
{
    if (env->robot < 0 || env->robot >= env->world->n_robots) {
        snprintf(err, errlen, "%s: no robot %d to learn with", env->world_spec, env->robot + 1);
        return NULL;
    }
    if ((unsigned)def->base >= NAV_N_BASES || !(def->control_dt > 0) || !(def->time_limit > 0) ||
        def->jitter_m < 0 || def->jitter_deg < 0 || def->episodes > LEARN_MAX_EPISODES) {
        snprintf(err, errlen, "learning: a parameter is out of range");
        return NULL;
    }
    const rb_block_t *shape = rb_find_block_const(env->rules, learn_base_name(def->base));
    if (shape == NULL) {
        snprintf(err, errlen, "%s: no function block %s", env->rules_spec,
                 learn_base_name(def->base));
        return NULL;
    }
    uint16_t n_ante = 0;
    lcs_status_t ls = lcs_code_shape(&shape->engine, &n_ante);
    if (ls != LCS_OK) {
        snprintf(err, errlen, "%s: block %s: the classifier system cannot learn it (%s)",
                 env->rules_spec, shape->name, lcs_status_str(ls));
        return NULL;
    }
    uint32_t k = def->lcs.per_antecedent;
    if (k == LEARN_K_MESSAGES) {
        k = learn_shape_messages(&shape->engine);
    }
    uint32_t size = (uint32_t)n_ante * k;
    if (k == 0 || k > 65535u || size > LEARN_MAX_POP) {
        snprintf(err, errlen, "learning: %u antecedents x %u classifiers is more than %u",
                 (unsigned)n_ante, (unsigned)k, LEARN_MAX_POP);
        return NULL;
    }
    learn_run_t *r = calloc(1, sizeof *r);
    if (r == NULL) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    r->env = env;
    r->def = *def;
    r->def.lcs.per_antecedent = (uint16_t)k;
    r->shape = shape;
    r->pop = calloc(size, sizeof *r->pop);
    r->start_pop = calloc(size, sizeof *r->start_pop);
    world_init(&r->scratch);
    if (r->pop == NULL || r->start_pop == NULL || world_copy(&r->scratch, env->world) != 0) {
        snprintf(err, errlen, "out of memory");
        learn_free(r);
        return NULL;
    }
    r->max_steps = learn_max_steps(def);
    return r;
}

/* After the population is in place: the table and the controller. */
static learn_run_t *learn_finish_setup(learn_run_t *r, char *err, size_t errlen)
{
    const learn_env_t *env = r->env;
    lcs_status_t ls = lcs_table_init(&r->lcs, &r->table, r->rule_in, r->rule_out, FZ_MAX_RULES);
    if (ls != LCS_OK) {
        snprintf(err, errlen, "learning: the rule table: %s", lcs_status_str(ls));
        learn_free(r);
        return NULL;
    }
    if (learn_nav_def(env, r->def.base, &r->table.engine, &r->nav, err, errlen) != 0) {
        learn_free(r);
        return NULL;
    }
    r->ep.env = env;
    r->ep.def = &r->def;
    r->ep.nav = &r->nav;
    r->ep.scratch = &r->scratch;
    return r;
}

learn_run_t *learn_new(const learn_env_t *env, const learn_def_t *def, uint32_t seed, char *err,
                       size_t errlen)
{
    learn_run_t *r = learn_alloc(env, def, err, errlen);
    if (r == NULL) {
        return NULL;
    }
    r->seed = seed;
    r->def.lcs.seed = seed;
    if (r->def.lcs.seed_copies > r->def.lcs.per_antecedent) {
        r->def.lcs.seed_copies = r->def.lcs.per_antecedent;
    }
    uint16_t n_ante = 0;
    (void)lcs_code_shape(&r->shape->engine, &n_ante);
    uint16_t size = (uint16_t)((uint32_t)n_ante * r->def.lcs.per_antecedent);
    lcs_status_t ls = lcs_init(&r->lcs, &r->def.lcs, &r->shape->engine,
                               r->def.scratch ? NULL : &r->shape->engine, r->pop, size);
    if (ls != LCS_OK) {
        snprintf(err, errlen, "learning: the classifier system: %s", lcs_status_str(ls));
        learn_free(r);
        return NULL;
    }
    return learn_finish_setup(r, err, errlen);
}

void learn_free(learn_run_t *r)
{
    if (r == NULL) {
        return;
    }
    learn_episode_end(&r->ep);
    world_free(&r->scratch);
    free(r->pop);
    free(r->start_pop);
    free(r);
}

void learn_publish(learn_run_t *r)
{
    atomic_store_explicit(&r->prog.episode, r->st.episode, memory_order_relaxed);
    atomic_store_explicit(&r->prog.steps, r->st.steps, memory_order_relaxed);
    atomic_store_explicit(&r->prog.successes, r->st.successes, memory_order_relaxed);
    atomic_store_explicit(&r->prog.collisions, r->st.collisions, memory_order_relaxed);
    atomic_store_explicit(&r->prog.mean_strength, learn_mean_strength(r), memory_order_relaxed);
    atomic_store_explicit(&r->prog.best_successes, r->best.have ? (int32_t)r->best.successes : -1,
                          memory_order_relaxed);
}

/* The nav suite's families that exercise the base, as eval_suite keeps
 * them; their count, or -1 with err. */
static int check_families(nav_base_t base, suite_def *nav, eval_suite_opts_t *so, char *err,
                          size_t errlen)
{
    char spec[LEARN_SPEC_MAX];
    int fam[LEARN_SUITE_MAX_FAMILIES], n = 0;
    if (suite_builtin(nav, "nav", err, errlen) != 0 ||
        learn_suite_spec(base, nav, 0, spec, sizeof spec, err, errlen) != 0 ||
        learn_suite_parse(spec, fam, &n) != 1) {
        return -1;
    }
    memset(so, 0, sizeof *so);
    so->suite = nav;
    so->split = SUITE_VALIDATION;
    so->jobs = 1; /* runs are checked on their own threads already */
    for (int i = 0; i < nav->n; i++) {
        for (int k = 0; k < n; k++) {
            so->keep[i] |= nav->family[i] == fam[k];
        }
    }
    return n;
}

uint32_t learn_check_runs(const learn_def_t *def)
{
    uint32_t n = 0;
    if (def->check == LEARN_CHECK_SUITE) {
        suite_def nav;
        eval_suite_opts_t so;
        char err[128];
        int k = check_families(def->base, &nav, &so, err, sizeof err);
        n = k > 0 ? (uint32_t)k : 0u;
    }
    while (def->check == LEARN_CHECK_VAL && world_builtin_val_names[n] != NULL) {
        n++;
    }
    return def->check_episodes * (def->check == LEARN_CHECK_TRAIN ? 1u : n);
}

/* One check's figures: what chooses the rules kept, and the check log's row. */
typedef struct {
    uint32_t runs, successes, collisions;
    int64_t reward;
} check_fig_t;

/* Add the whole controller's figures res to a check's, with its reward. */
static void check_add(check_fig_t *fig, const eval_result_t *res)
{
    fig->runs += (uint32_t)res->runs;
    fig->successes += (uint32_t)res->successes;
    fig->collisions += (uint32_t)res->collisions;
    fig->reward -= (int64_t)res->collisions * LEARN_VAL_COLLISION +
                   llround(res->time_s * res->successes * 1000.0);
}

/* The suite check (LEARN_CHECK_SUITE): cr on validation worlds
 * LEARN_EVAL_WORLDS + 1 .. + check_episodes of the base's families. */
static int suite_check(learn_run_t *r, const ctl_rules_t *cr, check_fig_t *fig)
{
    suite_def nav;
    eval_suite_opts_t so;
    if (check_families(r->def.base, &nav, &so, r->err, sizeof r->err) < 0) {
        return -1;
    }
    so.first_world = LEARN_EVAL_WORLDS;
    so.max_worlds = r->def.check_episodes;
    eval_opts_t o = eval_default_opts();
    o.seeds = 1;
    o.control_dt = r->def.control_dt;
    eval_suite_result_t *res = malloc(sizeof *res);
    if (res == NULL) {
        snprintf(r->err, sizeof r->err, "out of memory");
        return -1;
    }
    int rc = eval_suite(&so, &o, cr, res, r->err, sizeof r->err);
    if (rc == 0) {
        check_add(fig, &res->overall);
    }
    free(res);
    return rc == 0 ? 0 : -1;
}

/* A validation check: the whole controller (the rule file's bases, this
 * one replaced by the rules as they would be written now), selector on, as
 * `trainer eval` runs it, check_episodes seeds on every built-in validation
 * world, or the suite check (suite_check). Successes count; the reward that breaks ties is minus the runs with a
 * collision, then minus the total time to the goal (ms), so that of rules
 * that succeed as often the safer, then the faster, are kept. */
static int val_check(learn_run_t *r, check_fig_t *fig)
{
    ctl_rules_t cr;
    if (ctl_rules_from_file(r->env->rules, r->env->rules_spec, &cr, r->err, sizeof r->err) != 0) {
        return -1;
    }
    cr.base[r->def.base] = &r->check.engine;
    if (r->def.check == LEARN_CHECK_SUITE) {
        return suite_check(r, &cr, fig);
    }
    eval_opts_t o = eval_default_opts();
    o.seeds = (int)r->def.check_episodes;
    o.control_dt = r->def.control_dt;
    for (int i = 0; world_builtin_val_names[i] != NULL; i++) {
        world_t w;
        world_init(&w);
        eval_result_t res;
        int rc = world_builtin(&w, world_builtin_val_names[i], r->err, sizeof r->err);
        if (rc == 0) {
            rc = eval_world(&w, world_builtin_val_names[i], &cr, &o, &res, r->err, sizeof r->err);
        }
        world_free(&w);
        if (rc != 0) {
            return -1;
        }
        check_add(fig, &res);
    }
    return 0;
}

int learn_check_beats(const learn_def_t *def, uint32_t succ, int64_t reward,
                      const learn_best_t *best)
{
    if (!best->have) {
        return 1;
    }
    if (def->base == NAV_BG || def->check != LEARN_CHECK_TRAIN) {
        return succ > best->successes || (succ == best->successes && reward > best->reward);
    }
    return reward > best->reward || (reward == best->reward && succ > best->successes);
}

/* Keep the rules just checked when they beat the best so far; the check
 * log's row. */
static void keep_if_better(learn_run_t *r, const check_fig_t *fig)
{
    int kept = learn_check_beats(&r->def, fig->successes, fig->reward, &r->best);
    if (kept) {
        r->best.have = 1;
        r->best.episode = r->st.episode;
        r->best.successes = fig->successes;
        r->best.reward = fig->reward;
        memcpy(r->best.rule_out, r->check_out, (size_t)r->lcs.n_ante * r->lcs.out.n_fields);
    }
    if (r->check_log != NULL) {
        fprintf(r->check_log, "%u\t%llu\t%.3f\t%u\t%u\t%u\t%d\n", (unsigned)r->st.episode,
                (unsigned long long)r->st.steps, r->now() - r->check_t0, (unsigned)fig->runs,
                (unsigned)fig->successes, (unsigned)fig->collisions, kept);
    }
}

/* The check: the rules as they would be written now (lcs_extract), with no
 * learning, on check_episodes fixed starts of the training world (or, with
 * a whole-controller check, val_check); the best by (successes, reward) is kept. */
static int run_check(learn_run_t *r)
{
    lcs_status_t ls = lcs_table_init(&r->lcs, &r->check, r->check_in, r->check_out, FZ_MAX_RULES);
    if (ls != LCS_OK) {
        snprintf(r->err, sizeof r->err, "the classifier system: %s", lcs_status_str(ls));
        return -1;
    }
    check_fig_t fig = {0};
    if (r->def.check != LEARN_CHECK_TRAIN) {
        if (val_check(r, &fig) != 0) {
            return -1;
        }
        keep_if_better(r, &fig);
        return 0;
    }
    nav_def_t nd = r->nav;
    nd.base[r->def.base] = &r->check.engine;
    learn_episode_t e = {.env = r->env, .def = &r->def, .nav = &nd, .scratch = &r->scratch};
    for (uint32_t j = 0; j < r->def.check_episodes; j++) {
        uint32_t index = LEARN_CHECK_INDEX + j;
        learn_episode_result_t res;
        if (learn_episode_run(&e, r->seed, index, learn_sim_seed(r->seed, index), NULL, &res,
                              r->err, sizeof r->err) != 0) {
            return -1;
        }
        fig.runs++;
        fig.successes += res.success ? 1u : 0u;
        fig.collisions += res.collision ? 1u : 0u;
        fig.reward += res.reward;
    }
    keep_if_better(r, &fig);
    return 0;
}

static void episode_begin_snapshot(learn_run_t *r)
{
    memcpy(r->start_pop, r->pop, sizeof *r->pop * r->lcs.size);
    r->start_rng = r->lcs.rng;
    r->start_run = r->lcs.run;
    r->start_reward = r->st.reward;
    r->ep_steps0 = r->st.steps;
}

void learn_set_log(learn_run_t *r, FILE *f)
{
    r->log = f;
}

void learn_set_check_log(learn_run_t *r, FILE *f, double (*now)(void), double t0)
{
    assert(f == NULL || now != NULL);
    r->check_log = f;
    r->now = now;
    r->check_t0 = t0;
}

/* The learning episode ended: the figures, and the check when it is due. */
static int episode_end(learn_run_t *r, int success, int collision)
{
    learn_episode_end(&r->ep);
    lcs_end_episode(&r->lcs); /* the bucket brigade's chain ends with the episode */
    r->in_episode = 0;
    r->st.episode++;
    r->st.episode_step = 0;
    r->st.successes += success ? 1u : 0u;
    r->st.collisions += collision ? 1u : 0u;
    if (r->log != NULL) {
        fprintf(r->log, "%u\t%llu\t%.6f\t%d\t%d\t%.6f\n", (unsigned)r->st.episode,
                (unsigned long long)(r->st.steps - r->ep_steps0),
                (double)(r->st.reward - r->start_reward) / 65536.0, success ? 1 : 0,
                collision ? 1 : 0, (double)learn_mean_strength(r) / 65536.0);
    }
    int rc = 0;
    if (r->def.check_every > 0 && r->def.check_episodes > 0 &&
        (r->st.episode % r->def.check_every == 0 || r->st.episode == r->def.episodes)) {
        rc = run_check(r);
    }
    learn_publish(r);
    return rc;
}

static learn_step_t lcs_failed(learn_run_t *r, lcs_status_t ls)
{
    snprintf(r->err, sizeof r->err, "the classifier system: %s", lcs_status_str(ls));
    return LEARN_ERROR;
}

learn_step_t learn_step(learn_run_t *r)
{
    if (!r->in_episode) {
        if (r->st.episode >= r->def.episodes) {
            return LEARN_DONE;
        }
        episode_begin_snapshot(r);
        if (learn_episode_begin(&r->ep, r->seed, r->st.episode,
                                learn_sim_seed(r->seed, r->st.episode), r->err,
                                sizeof r->err) != 0) {
            return LEARN_ERROR;
        }
        r->in_episode = 1;
        r->st.episode_step = 0;
    }
    int have_goal = r->def.base == NAV_BG;
    lcs_status_t ls = lcs_auction(&r->lcs, &r->table);
    if (ls != LCS_OK) {
        return lcs_failed(r, ls);
    }
    learn_outcome_t x;
    nav_status_t halted = NAV_RUNNING;
    int k = learn_episode_step(&r->ep, &x, &halted, r->err, sizeof r->err);
    if (k < 0) {
        return LEARN_ERROR;
    }
    if (k == 1) {
        /* No rule ran: the robot is at the goal, or touches something. */
        int bumped = halted == NAV_BUMPED;
        lcs_feedback_t fb = {0, (uint8_t)bumped, (uint8_t)have_goal, x.o.goal_dist_before_m};
        ls = lcs_reinforce(&r->lcs, NULL, &fb);
        if (ls != LCS_OK) {
            return lcs_failed(r, ls);
        }
        r->st.steps++;
        return episode_end(r, !bumped && r->def.base == NAV_BG, bumped) == 0 ? LEARN_EPISODE_END
                                                                            : LEARN_ERROR;
    }
    fx_q16_t reward = learn_reward(&r->def, &x);
    int collided = x.o.collision;
    lcs_feedback_t fb = {reward, (uint8_t)collided, (uint8_t)have_goal, x.o.goal_dist_after_m};
    ls = lcs_reinforce(&r->lcs, &r->ep.ctrl.work, &fb);
    if (ls != LCS_OK) {
        return lcs_failed(r, ls);
    }
    r->st.steps++;
    r->st.episode_step++;
    r->st.reward += collided ? 0 : reward;
    if ((r->st.steps & 63u) == 0u) {
        learn_publish(r);
    }
    if (collided) {
        return episode_end(r, 0, 1) == 0 ? LEARN_EPISODE_END : LEARN_ERROR;
    }
    if (r->st.episode_step >= r->max_steps) {
        return episode_end(r, r->def.base != NAV_BG, 0) == 0 ? LEARN_EPISODE_END : LEARN_ERROR;
    }
    return LEARN_STEP;
}

learn_end_t learn_run_until(learn_run_t *r, const atomic_int *stop, uint64_t stop_after_steps)
{
    for (;;) {
        if (stop != NULL && atomic_load_explicit(stop, memory_order_relaxed) != 0) {
            learn_publish(r);
            return LEARN_STOPPED;
        }
        if (stop_after_steps > 0 && r->st.steps >= stop_after_steps) {
            learn_publish(r);
            return LEARN_STOPPED;
        }
        learn_step_t k = learn_step(r);
        if (k == LEARN_DONE) {
            learn_publish(r);
            return LEARN_FINISHED;
        }
        if (k == LEARN_ERROR) {
            return LEARN_FAILED;
        }
    }
}

const learn_stats_t *learn_stats(const learn_run_t *r) { return &r->st; }
const learn_def_t *learn_get_def(const learn_run_t *r) { return &r->def; }
const learn_env_t *learn_get_env(const learn_run_t *r) { return r->env; }
learn_progress_t *learn_progress(learn_run_t *r) { return &r->prog; }
uint32_t learn_seed(const learn_run_t *r) { return r->seed; }
const lcs_t *learn_lcs(const learn_run_t *r) { return &r->lcs; }
const char *learn_error(const learn_run_t *r) { return r->err; }

void learn_set_episodes(learn_run_t *r, uint32_t episodes)
{
    r->def.episodes = episodes;
}

fx_q16_t learn_mean_strength(const learn_run_t *r)
{
    if (r->lcs.size == 0) {
        return 0;
    }
    return (fx_q16_t)(lcs_total_strength(&r->lcs) / r->lcs.size);
}

int learn_rules(const learn_run_t *r, rb_file_t *out, char *err, size_t errlen)
{
    rb_file_copy(out, r->env->rules);
    rb_block_t *b = rb_find_block(out, learn_base_name(r->def.base));
    if (b == NULL) {
        snprintf(err, errlen, "%s: no function block %s", r->env->rules_spec,
                 learn_base_name(r->def.base));
        return -1;
    }
    lcs_table_t t;
    lcs_status_t ls = lcs_table_init(&r->lcs, &t, b->rule_in, b->rule_out, FZ_MAX_RULES);
    if (ls != LCS_OK) {
        snprintf(err, errlen, "learning: the learned table: %s", lcs_status_str(ls));
        return -1;
    }
    if (r->def.keep_best && r->best.have) {
        memcpy(b->rule_out, r->best.rule_out, (size_t)r->lcs.n_ante * r->lcs.out.n_fields);
    }
    b->n_rules = t.engine.n_rules;
    b->has_weights = 0;
    rb_block_link(b);
    return 0;
}

const learn_best_t *learn_best(const learn_run_t *r)
{
    return &r->best;
}

/* ---- the population file ------------------------------------------------ */

static void pop_of_run(const learn_run_t *r, learn_pop_t *p)
{
    memset(p, 0, sizeof *p);
    p->base = r->def.base;
    const fz_engine_t *e = &r->shape->engine;
    p->n_in = e->n_inputs;
    p->n_out = e->n_outputs;
    for (uint8_t i = 0; i < e->n_inputs; i++) {
        p->in_terms[i] = e->inputs[i].n_terms;
    }
    for (uint8_t o = 0; o < e->n_outputs; o++) {
        p->out_terms[o] = e->outputs[o].n_terms;
    }
    p->def = r->def;
    p->def.lcs = r->lcs.def;
    p->now.rng = r->lcs.rng;
    p->now.run = r->lcs.run;
    p->now.n = r->lcs.size;
    p->now.pop = r->pop;
    snprintf(p->world, sizeof p->world, "%s", r->env->world_spec);
    p->world_hash = r->env->world_hash;
    p->robot = r->env->robot;
    snprintf(p->rules, sizeof p->rules, "%s", r->env->rules_spec);
    p->rules_hash = r->env->rules_hash;
    p->stats = r->st;
    p->best = r->best;
    p->have_start = r->in_episode && r->st.episode_step > 0;
    if (p->have_start) {
        p->start.rng = r->start_rng;
        p->start.run = r->start_run;
        p->start.n = r->lcs.size;
        p->start.pop = r->start_pop;
        p->start.reward = r->start_reward;
    }
}

int learn_write_pop(const learn_run_t *r, FILE *f)
{
    learn_pop_t p;
    pop_of_run(r, &p);
    return learn_pop_write(f, &p, r->shape);
}

static int emit_pop(const void *ctx, FILE *f)
{
    return learn_write_pop(ctx, f);
}

int learn_save_pop(const learn_run_t *r, const char *path, char *err, size_t errlen)
{
    return rb_write_atomic(path, emit_pop, r, err, errlen);
}

static int same_state(const learn_run_t *r, const learn_lcs_state_t *s)
{
    return r->lcs.rng.state == s->rng.state && r->lcs.run.steps == s->run.steps &&
           r->lcs.run.since_ga == s->run.since_ga &&
           r->lcs.run.since_progress == s->run.since_progress &&
           r->lcs.run.best_goal_dist_m == s->run.best_goal_dist_m &&
           r->lcs.run.have_best == s->run.have_best && r->lcs.run.ga_runs == s->run.ga_runs &&
           s->n == r->lcs.size && memcmp(r->pop, s->pop, sizeof *r->pop * s->n) == 0;
}

static int load_state(learn_run_t *r, const learn_lcs_state_t *s, char *err, size_t errlen)
{
    if (s->n != r->lcs.size) {
        snprintf(err, errlen, "population: %u classifiers, expected %u for this shape and k",
                 (unsigned)s->n, (unsigned)r->lcs.size);
        return -1;
    }
    memcpy(r->pop, s->pop, sizeof *r->pop * s->n);
    r->lcs.rng = s->rng;
    r->lcs.run = s->run;
    r->lcs.last = (lcs_report_t){0};
    if (lcs_check(&r->lcs) != LCS_OK) {
        snprintf(err, errlen, "population: the classifiers are not a consistent state "
                              "(sorted by antecedent, every antecedent covered, no auction pending)");
        return -1;
    }
    return 0;
}

learn_run_t *learn_resume(const learn_env_t *env, const learn_pop_t *p, char *err, size_t errlen)
{
    learn_def_t d = p->def;
    d.scratch = 1;
    learn_run_t *r = learn_alloc(env, &d, err, errlen);
    if (r == NULL) {
        return NULL;
    }
    const fz_engine_t *e = &r->shape->engine;
    int same = p->base == d.base && p->n_in == e->n_inputs && p->n_out == e->n_outputs;
    for (uint8_t i = 0; same && i < e->n_inputs; i++) {
        same = p->in_terms[i] == e->inputs[i].n_terms;
    }
    for (uint8_t o = 0; same && o < e->n_outputs; o++) {
        same = p->out_terms[o] == e->outputs[o].n_terms;
    }
    if (!same) {
        snprintf(err, errlen, "population: its shape does not match block %s of %s",
                 r->shape->name, env->rules_spec);
        learn_free(r);
        return NULL;
    }
    r->seed = d.lcs.seed;
    uint16_t n_ante = 0;
    (void)lcs_code_shape(e, &n_ante);
    uint16_t size = (uint16_t)((uint32_t)n_ante * d.lcs.per_antecedent);
    lcs_status_t ls = lcs_init(&r->lcs, &d.lcs, e, NULL, r->pop, size);
    if (ls != LCS_OK) {
        snprintf(err, errlen, "population: the parameters: %s", lcs_status_str(ls));
        learn_free(r);
        return NULL;
    }
    r->st = p->stats;
    r->best = p->best;
    if (!p->have_start) {
        r->st.episode_step = 0;
        if (load_state(r, &p->now, err, errlen) != 0) {
            learn_free(r);
            return NULL;
        }
        return learn_finish_setup(r, err, errlen);
    }
    if (load_state(r, &p->start, err, errlen) != 0) {
        learn_free(r);
        return NULL;
    }
    if (learn_finish_setup(r, err, errlen) == NULL) {
        return NULL;
    }
    /* Replay the interrupted episode's first steps from its start. */
    uint32_t todo = p->stats.episode_step;
    r->st.episode_step = 0;
    r->st.steps = p->stats.steps - todo;
    r->st.reward = p->start.reward;
    uint32_t total = r->def.episodes;
    r->def.episodes = r->st.episode + 1u;
    for (uint32_t k = 0; k < todo; k++) {
        learn_step_t s = learn_step(r);
        if (s != LEARN_STEP) {
            snprintf(err, errlen, "population: replaying episode %u: %s at step %u of %u",
                     (unsigned)p->stats.episode + 1u,
                     s == LEARN_ERROR ? r->err : "the episode ended early", (unsigned)k + 1u,
                     (unsigned)todo);
            learn_free(r);
            return NULL;
        }
    }
    r->def.episodes = total;
    if (!same_state(r, &p->now) || r->st.steps != p->stats.steps ||
        r->st.reward != p->stats.reward) {
        snprintf(err, errlen,
                 "population: replaying episode %u to step %u did not give the saved state "
                 "(another build of the trainer, or another world or rule file?)",
                 (unsigned)p->stats.episode + 1u, (unsigned)todo);
        learn_free(r);
        return NULL;
    }
    learn_publish(r);
    return r;
}
