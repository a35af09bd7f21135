/*
 * learn.h: learning one rule base (BG, BL or BR) with the classifier system
 * (firmware/lcs) in the simulator, in episodes. docs/trainer.md explains the
 * choices; this header is the contract.
 *
 *   learn_env_t env = {...};                      // world, rule file (read-only, shared)
 *   learn_def_t d = learn_default_def(NAV_BG);    // then change what differs
 *   learn_run_t *r = learn_new(&env, &d, seed, err, sizeof err);
 *   while (learn_step(r) != LEARN_DONE) { ... }   // or learn_run_until
 *   learn_rules(r, file);                         // env's rules, the learned base replaced
 *   learn_save_pop(r, "learned-BG.pop", ...);     // the whole state (docs/lcs.md format)
 *   learn_free(r);
 *
 * One episode: a fresh simulation of the world (its seed derived from the
 * run's seed and the episode number), the learning robot put at its start
 * pose moved by a seeded jitter (sim_reset_robot), the controller with the
 * selector off (NAV_SEL_FIXED, the learned base) driving it with the rule
 * table of the classifier system's auction winners, until the goal (BG), a
 * collision or the episode's time limit. Every random choice of a run is a
 * function of its seed and the episode number, so a run is reproducible bit
 * for bit, and a run saved in the middle of an episode resumes exactly by
 * replaying that episode's first steps from the state saved at its start.
 *
 * A run is used by one thread at a time; separate runs share nothing but
 * the read-only learn_env_t (one per thread is how --runs works).
 */
#ifndef LEARN_H
#define LEARN_H

#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>

#include "firmware/lcs/lcs.h"
#include "host/control/ctl.h"
#include "host/trainer/learn_suite.h"
#include "host/rules/rb.h"
#include "host/simulator/world.h"

#define LEARN_SPEC_MAX 1024
/* The largest population: k classifiers for each of up to 1024 antecedents,
 * and lcs_t counts them in a uint16_t. */
#define LEARN_MAX_POP 65535u
/* The most episodes of a run. */
#define LEARN_MAX_EPISODES 100000000u

/* Where a run's episodes take their worlds (learn_env_t.gen). */
enum { LEARN_GEN_NONE = 0, LEARN_GEN_WORLDS = 1, LEARN_GEN_SUITE = 2 };

/* What a run learns from: shared, read-only while runs use it. */
typedef struct {
    const world_t *world;             /* the training world; with gen, its first */
    char world_spec[LEARN_SPEC_MAX];  /* a built-in name, a file path, or gen:A-B */
    int gen;                          /* LEARN_GEN_NONE: the world itself;
                                         LEARN_GEN_WORLDS: every episode its own
                                         generated world gen-K, K drawn from
                                         gen_first..gen_last (learn_episode_world);
                                         LEARN_GEN_SUITE: a train world of one of the
                                         suite families fam[0..n_fam-1] (learn_suite.h,
                                         learn_episode_suite_world) */
    uint32_t gen_first, gen_last;
    int n_fam, fam[LEARN_SUITE_MAX_FAMILIES];
    uint64_t world_hash;              /* learn_hash of world_to_string(world) */
    int robot;                        /* the robot that learns (0: the first) */
    const rb_file_t *rules;           /* BG, BL, BR: the variables, the bases not learned, the seed */
    char rules_spec[LEARN_SPEC_MAX];  /* a file path, or "builtin:expert" */
    uint64_t rules_hash;              /* learn_hash of the file's text */
} learn_env_t;

/* The closing comparison's validation worlds of each suite family, the
 * first ones (learn_par.h); a suite check takes the next ones. */
#define LEARN_EVAL_WORLDS 5

/* What a check runs: the base alone on the training world (train), or the
 * whole controller, selector on, on the built-in validation worlds (val) or
 * on the suite's validation split (suite: worlds LEARN_EVAL_WORLDS + 1 ..
 * LEARN_EVAL_WORLDS + check_episodes of each family that exercises the base,
 * after those the closing comparison runs on). */
typedef enum {
    LEARN_CHECK_TRAIN = 0,
    LEARN_CHECK_VAL = 1,
    LEARN_CHECK_SUITE = 2,
} learn_check_t;

/* "train", "val" or "suite" (the --check option's words). */
const char *learn_check_name(learn_check_t c);

/* Everything that decides a run besides the seed: the classifier system's
 * parameters and how episodes are run and rewarded. All of it is saved in
 * the population file. */
typedef struct {
    nav_base_t base;        /* the base learned */
    lcs_def_t lcs;          /* lcs.seed is set from the run's seed */
    uint32_t episodes;      /* the run's length */
    double time_limit;      /* s of simulated time per episode (BG 120, BL/BR 90) */
    double control_dt;      /* s (0.1) */
    double jitter_m;        /* start position: uniform in a disc of this radius (0.5) */
    double jitter_deg;      /* start heading: uniform within +- this (BG 90, BL/BR 20) */
    int shaping;            /* 0: lcs_reward alone; 1: shaped; 2: shaped and centred (1) */
    fx_q16_t danger_m;      /* shaping: the danger zone, ahead (0.8 m; beside: half) */
    lcs_reward_def_t reward;
    uint32_t check_every;   /* check the rules every this many episodes (BG 100, BL/BR 50; 0 off) */
    uint32_t check_episodes;/* on this many fixed starts (10); --check val: seeds per world;
                               --check suite: worlds per family */
    learn_check_t check;    /* what a check runs (LEARN_CHECK_TRAIN) */
    int keep_best;          /* write the best rules checked, not the last (1) */
    int scratch;            /* random messages, not the rule file's block (used by learn_new) */
} learn_def_t;

/* The runs of one check: check_episodes, times the validation worlds with
 * LEARN_CHECK_VAL, or the families with LEARN_CHECK_SUITE. */
uint32_t learn_check_runs(const learn_def_t *def);
/* A validation check's reward: minus this per run with a collision, minus
 * the milliseconds to the goal of the successful runs (less than this in
 * any check). */
#define LEARN_VAL_COLLISION 1000000000000ll

/* The check episodes are numbered from here (their seeds never meet a
 * learning episode's, which are below LEARN_MAX_EPISODES). */
#define LEARN_CHECK_INDEX 0x80000000u

/* The best rules the checks have seen. */
typedef struct {
    int have;
    uint32_t episode;    /* checked after this many episodes */
    uint32_t successes;  /* of check_episodes */
    int64_t reward;      /* Q15.16, over the check episodes; checking the whole controller, minus
                            LEARN_VAL_COLLISION per run with a collision, minus the ms
                            to the goal */
    uint8_t rule_out[FZ_MAX_RULES * FZ_MAX_OUTPUTS]; /* one message per antecedent */
} learn_best_t;

/* Whether a check's figures beat the best so far (always, when there is
 * none). BG and every --check val: the successes first, then the reward;
 * BL/BR on the training world: the reward first (standing still or turning
 * on the spot runs its time without a collision too), then successes. */
int learn_check_beats(const learn_def_t *def, uint32_t succ, int64_t reward,
                      const learn_best_t *best);

learn_def_t learn_default_def(nav_base_t base);

/* per_antecedent LEARN_K_MESSAGES: one classifier for every message of the
 * base (the product of its outputs' term counts: 15 for the shipped
 * controller), resolved by learn_new, and saved so, in the population. */
#define LEARN_K_MESSAGES 0u
/* The number of messages of a shape: the product of its outputs' term counts. */
uint32_t learn_shape_messages(const fz_engine_t *shape);
/* The TD learner (`trainer --learner td`, docs/trainer.md "The TD
 * learner"): change d, a learn_default_def, to the setting in which the
 * classifier system learns its training world. Strength becomes an action
 * value: the bucket brigade (LCS_PAY_BUCKET) with f_bid = LEARN_TD_F_BID is
 * TD(0) with learning rate f_bid on the scale 1/f_bid (docs/lcs.md); every
 * message in every niche (LEARN_K_MESSAGES); an optimistic initial strength,
 * unit reward / (f_bid (1 - discount)), the most a classifier can be worth,
 * so that every message is tried before one is kept; no life tax (it would
 * pull the values of rarely seen niches down); the GA only after a
 * collision, with the raised mutation (periodic GA runs and the no-progress
 * trigger replace classifiers faster than their values are learned); and
 * more episodes (BG 4000, BL/BR 5000), because values are learned by visits. */
#define LEARN_TD_F_BID 0.1
void learn_def_td(learn_def_t *d);
/* The TD learner's initial strength for d's f_bid, discount and unit reward:
 * unit / (f_bid (1 - discount)), discount taken as at most 0.99, rounded up
 * to a sixteenth (100 for the defaults, whose Q15.16 discount is 0.89999),
 * within [1/16, LCS_STRENGTH_MAX]. */
fx_q16_t learn_td_strength(const learn_def_t *d);

/* A run's figures. */
typedef struct {
    uint32_t episode;       /* episodes completed */
    uint32_t episode_step;  /* steps of the current episode done (0: between episodes) */
    uint64_t steps;         /* control steps in all */
    uint32_t successes;     /* BG: goal reached; BL/BR: the time limit reached without a collision */
    uint32_t collisions;    /* episodes ended by a collision */
    int64_t reward;         /* rewards credited, Q15.16 */
} learn_stats_t;

/* The figures another thread may read while the run goes on (updated at
 * least every 64 steps and at every episode's end). */
typedef struct {
    _Atomic uint32_t episode;
    _Atomic uint64_t steps;
    _Atomic uint32_t successes;
    _Atomic uint32_t collisions;
    _Atomic int64_t mean_strength; /* Q15.16 */
    _Atomic int32_t best_successes; /* the best check's successes, -1 before the first */
} learn_progress_t;

typedef struct learn_run learn_run_t;

/* A new run: the population from the rule file's block of the base (every
 * antecedent, per_antecedent classifiers each, seed_copies of them taking the
 * block's rule), or random messages when def->scratch. NULL with err. */
learn_run_t *learn_new(const learn_env_t *env, const learn_def_t *def, uint32_t seed, char *err,
                       size_t errlen);

typedef enum {
    LEARN_STEP = 0,        /* a step ran; the episode goes on */
    LEARN_EPISODE_END = 1, /* a step ran and ended the episode */
    LEARN_DONE = 2,        /* every episode is done: nothing ran */
    LEARN_ERROR = 3,       /* the simulation or the classifier system failed (learn_error) */
} learn_step_t;

/* One control step (starting an episode first when between episodes). */
learn_step_t learn_step(learn_run_t *r);

typedef enum {
    LEARN_FINISHED = 0,    /* every episode done */
    LEARN_STOPPED = 1,     /* *stop became non-zero, or stop_after_steps was reached */
    LEARN_FAILED = 2,      /* learn_error says why */
} learn_end_t;

/* Steps until the run is done, *stop is set (checked after every step), or
 * the run's step count reaches stop_after_steps (0: never). */
learn_end_t learn_run_until(learn_run_t *r, const atomic_int *stop, uint64_t stop_after_steps);

const learn_stats_t *learn_stats(const learn_run_t *r);
const learn_best_t *learn_best(const learn_run_t *r);
const learn_def_t *learn_get_def(const learn_run_t *r);
const learn_env_t *learn_get_env(const learn_run_t *r);
learn_progress_t *learn_progress(learn_run_t *r);
/* Update learn_progress now. */
void learn_publish(learn_run_t *r);
uint32_t learn_seed(const learn_run_t *r);
const lcs_t *learn_lcs(const learn_run_t *r);
const char *learn_error(const learn_run_t *r);
/* The mean strength of the population, Q15.16. */
fx_q16_t learn_mean_strength(const learn_run_t *r);
/* The learning log: from now on, one row per completed episode is written
 * to f (the caller writes LEARN_LOG_HEADER first and closes f):
 * episode (1-based), its control steps, the rewards credited in it (reward
 * units, Q15.16 as a decimal), success and collision (0/1), the mean
 * classifier strength at its end. Tab-separated. NULL: no log. */
#define LEARN_LOG_HEADER "episode\tsteps\treward\tsuccess\tcollision\tmean_strength\n"
void learn_set_log(learn_run_t *r, FILE *f);
/* Set the run's length (a resumed run may be extended). */
void learn_set_episodes(learn_run_t *r, uint32_t episodes);

/* out = env's rules with the learned base's block holding the learned rules:
 * the best the checks have seen (with keep_best), else lcs_extract's (the
 * strongest classifier's message for every antecedent). 0, or -1 with err. */
int learn_rules(const learn_run_t *r, rb_file_t *out, char *err, size_t errlen);

/* The population file (docs/trainer.md; the classifier system's part is
 * docs/lcs.md's format), written atomically. 0, or -1 with err. */
int learn_save_pop(const learn_run_t *r, const char *path, char *err, size_t errlen);
int learn_write_pop(const learn_run_t *r, FILE *f);

/* A run from a population file's contents (learn_pop.h) and the env it names
 * (the caller loads the world and rules the file names and checks their
 * hashes). When the file was saved in the middle of an episode, the episode
 * is replayed from the state saved at its start to the saved step, and the
 * result must match the saved state. NULL with err. */
struct learn_pop;
learn_run_t *learn_resume(const learn_env_t *env, const struct learn_pop *p, char *err,
                          size_t errlen);

void learn_free(learn_run_t *r);

/* ---- pieces, exposed for the tests ---- */

/* One step's outcome as the trainer sees it. */
typedef struct {
    lcs_outcome_t o;          /* for lcs_reward: goal distances, v, left and right ranges */
    fx_q16_t near_before_m;   /* the nearest group reading before the step, the side
                                 groups' doubled (NAV_NO_ECHO: none) */
    fx_q16_t near_after_m;    /* and after it */
    fx_q16_t wall_before_m;   /* BL/BR: the followed side's reading before the step */
    fx_q16_t bearing_before_deg; /* BG: the goal's bearing from the heading, before the step */
    fx_q16_t bearing_after_deg;  /* and after it (degrees, (-180, 180]) */
    fx_q16_t travel_m;           /* how far the robot moved over the step */
    fx_q16_t front_m;            /* the front group's reading after the step */
} learn_outcome_t;

/* The reward of a step: lcs_reward, and with def->shaping:
 * (1) when the nearest reading after the step is below danger_m, in place of
 *     lcs_reward's base part: the unit reward (goal_reward for BG,
 *     wall_reward for BL/BR) if it grew by at least min_progress_m (getting
 *     away from the obstacle), minus the unit if it fell by that much, else 0;
 * (2) BG, otherwise: lcs_reward's goal_reward for progress is scaled by
 *     how directly the step went to the goal, (d_before - d_after) / travel
 *     (the cosine between the motion and the goal's direction), and the
 *     goal's bearing turning towards ahead by at least
 *     LEARN_TURN_PROGRESS_DEG earns goal_reward (turning towards the goal is
 *     getting towards it, when the goal is beside or behind): the larger;
 * (3) BL/BR, otherwise: lcs_reward's wall_reward only with the front clear
 *     (front reading at least wall_near_m: heading into a wall puts it in
 *     the side group's band too), and out of the band, moving forward at
 *     forward_min or more with the front clear and getting closer to the
 *     band by at least min_progress_m earns wall_reward;
 * (4) with shaping 2 (centred), outside the danger zone the reward r in
 *     [0, unit] becomes 2r - unit: a step that misses costs what a good one
 *     earns, so that a rule that rarely earns loses its niche.
 * Plus the speed term; 0 after a collision. */
#define LEARN_TURN_PROGRESS_DEG 0.5
fx_q16_t learn_reward(const learn_def_t *def, const learn_outcome_t *out);

/* The start pose of episode e of a run seeded s: the nominal pose moved
 * within the jitter (drawn again, up to 32 times, while it would not fit
 * the world; the nominal pose after that). x, y in m, theta in rad. */
void learn_start_pose(const learn_env_t *env, const learn_def_t *def, uint32_t seed, uint32_t e,
                      world_t *scratch, double *x, double *y, double *theta);

/* ---- one episode: the classifier learner's episodes and checks, and
 * `./trainer pitt`'s evaluations (learn_episode.c) ---- */

/* The controller of base's episodes: env's rules with base's block replaced
 * by engine (the caller's: a rule table it rewrites between episodes), the
 * selector fixed to base, and for BL/BR no goal to stop at. 0, or -1 with err. */
int learn_nav_def(const learn_env_t *env, nav_base_t base, const fz_engine_t *engine,
                  nav_def_t *out, char *err, size_t errlen);

/* An episode's control steps: def->time_limit / def->control_dt, rounded up. */
uint32_t learn_max_steps(const learn_def_t *def);

/* The simulation seed of episode index of a classifier learner's run seeded
 * seed (pitt.c keys its own from the same (seed, index) with learn_mix64). */
uint64_t learn_sim_seed(uint32_t seed, uint32_t index);
/* splitmix64: advances *x and returns the next draw. */
uint64_t learn_mix64(uint64_t *x);

/* One episode of env's world with def's base driving: the caller sets env,
 * def, nav (learn_nav_def) and scratch (a copy of env->world, for
 * learn_start_pose) and zeroes the rest; learn_episode_begin fills the rest.
 * The caller keeps what the pointers point at alive and unchanged while an
 * episode runs (the rule table nav's base points at may change between
 * steps: the classifier learner's auction writes it). */
typedef struct {
    const learn_env_t *env;
    const learn_def_t *def;   /* base, control_dt, time_limit, jitter, reward */
    const nav_def_t *nav;
    world_t *scratch;
    /* the episode (read-only for the caller) */
    struct sim *sim;          /* NULL between episodes */
    int robot;                /* the learning robot's index in the episode's world */
    int n_robots;             /* the world's robots: the others are peers */
    nav_ctrl_t *peer;         /* [n_robots] (the learner's slot unused), or NULL */
    uint8_t *peer_done;       /* [n_robots]: a peer at its goal or halted stands */
    nav_ctrl_t ctrl;
    uint32_t step;            /* control steps run, a halting one too */
    uint32_t max_steps;       /* learn_max_steps(def) */
    uint32_t coll_before;     /* the simulation's collision count before the step */
    double goal_x, goal_y;    /* the robot's goal in the world, m */
} learn_episode_t;

/* Start an episode (ending one still running): a fresh simulation seeded
 * sim_seed, the robot at learn_start_pose(env, def, seed, index), the
 * controller set up from nav with the world's goal. With env->gen the world
 * is gen-learn_episode_world(env, seed, index), made in e->scratch (which
 * it replaces), its start and goal those of the generated world. In a
 * suite world of several robots (self-play) the learner is one of them,
 * drawn from (seed, index), and every other robot drives to its own goal
 * with the same rules, as they are at each step (the table nav's base
 * points at), from its world start. 0, or -1 with err (the episode ended). */
int learn_episode_begin(learn_episode_t *e, uint32_t seed, uint32_t index, uint64_t sim_seed,
                        char *err, size_t errlen);
/* One control step with the rules nav points at now: 0 when it ran (*x is
 * its outcome for learn_reward), 1 when the controller halted instead (at the
 * goal or touching something: *halted), -1 with err. */
int learn_episode_step(learn_episode_t *e, learn_outcome_t *x, nav_status_t *halted, char *err,
                       size_t errlen);
/* Free the episode's simulation (safe when none runs). */
void learn_episode_end(learn_episode_t *e);

/* With env->gen: the seed of the episode's generated world, drawn from
 * gen_first..gen_last by (seed, index) alone, so that a run, its checks and
 * a resumed run see the same worlds. */
uint32_t learn_episode_world(const learn_env_t *env, uint32_t seed, uint32_t index);
/* With LEARN_GEN_SUITE: the family (suite.h index) and the train-split seed of the
 * world of episode index of the run seeded seed. */
void learn_episode_suite_world(const learn_env_t *env, uint32_t seed, uint32_t index, int *family,
                               uint32_t *world_seed);

/* A whole episode with fixed rules, no learning. */
typedef struct {
    int64_t reward;    /* Q15.16: learn_reward summed over the steps (a collision's not) */
    uint32_t steps;    /* control steps, the halting one too */
    int success;       /* BG: halted at the goal; BL/BR: the time limit reached without a collision */
    int collision;     /* ended by a collision, or halted touching something */
} learn_episode_result_t;

/* begin, steps until the controller halts, a collision or the time limit,
 * end. *stop (NULL: none) is read before every 64th step. 0 done, 1 stopped
 * (*res so far), -1 with err. */
int learn_episode_run(learn_episode_t *e, uint32_t seed, uint32_t index, uint64_t sim_seed,
                      const atomic_int *stop, learn_episode_result_t *res, char *err,
                      size_t errlen);

/* 64-bit FNV-1a of n bytes. */
uint64_t learn_hash(const void *data, size_t n);

const char *learn_base_name(nav_base_t b);
/* "BG", "BL", "BR" -> base; -1 when none. */
int learn_base_of(const char *name);

#endif /* LEARN_H */
