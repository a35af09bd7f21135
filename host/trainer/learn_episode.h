/*
 * learn_episode.h: one episode of a learning run in the simulator
 * (learn_episode.c): the start pose, the controller with the learned base
 * driving, the step's outcome; the classifier learner's episodes and
 * checks, and `./trainer pitt`'s evaluations.
 */
#ifndef LEARN_EPISODE_H
#define LEARN_EPISODE_H

#include <stdatomic.h>
#include <stdint.h>

#include "host/control/ctl.h"
#include "host/trainer/learn_def.h"
#include "host/trainer/learn_reward.h"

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

#endif /* LEARN_EPISODE_H */
