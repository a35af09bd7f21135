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
 *
 * The settings are learn_def.h's, an episode learn_episode.h's, a step's
 * reward learn_reward.h's; this header includes them.
 */
#ifndef LEARN_H
#define LEARN_H

#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>

#include "firmware/lcs/lcs.h"
#include "host/rules/rb.h"
#include "host/trainer/learn_def.h"
#include "host/trainer/learn_episode.h"


/* The runs of one check: check_episodes, times the validation worlds with
 * LEARN_CHECK_VAL, or the families with LEARN_CHECK_SUITE. */
uint32_t learn_check_runs(const learn_def_t *def);

/* Whether a check's figures beat the best so far (always, when there is
 * none). BG and every --check val: the successes first, then the reward;
 * BL/BR on the training world: the reward first (standing still or turning
 * on the spot runs its time without a collision too), then successes. */
int learn_check_beats(const learn_def_t *def, uint32_t succ, int64_t reward,
                      const learn_best_t *best);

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
/* The check log: from now on, one row per check is written to f (the
 * caller writes LEARN_CHECK_LOG_HEADER first and closes f): the episodes
 * learned, the control steps learned, the seconds since t0 on the caller's
 * clock now() (the one figure that is not reproducible), the check's runs,
 * successes and runs with a collision, and kept (1: these rules are the
 * best checked so far). A --check suite or --check val log is a learning
 * curve measured on validation worlds. NULL: no log. */
#define LEARN_CHECK_LOG_HEADER "episode\tsteps\tseconds\truns\tsuccesses\tcollisions\tkept\n"
void learn_set_check_log(learn_run_t *r, FILE *f, double (*now)(void), double t0);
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

#endif /* LEARN_H */
