/*
 * learn_def.h: what decides a learning run besides the seed, apart from the
 * simulator (learn_def.c): the bases' names, the settings (learn_def_t) and
 * their defaults, the inputs as a run records them (learn_env_t), its
 * figures and the best rules its checks have seen. The population file
 * (learn_pop.h) reads and writes these without the simulator or the run.
 */
#ifndef LEARN_DEF_H
#define LEARN_DEF_H

#include <stddef.h>
#include <stdint.h>

#include "firmware/lcs/lcs.h"
#include "host/rules/rb.h"
#include "host/simulator/world.h"
#include "host/trainer/learn_suite.h"

#define LEARN_SPEC_MAX 1024
/* The largest population: k classifiers for each of up to 1024 antecedents,
 * and lcs_t counts them in a uint16_t. */
#define LEARN_MAX_POP 65535u
/* The most episodes of a run. */
#define LEARN_MAX_EPISODES 100000000u

/* Where a run's episodes take their worlds (learn_env_t.gen). */
enum { LEARN_GEN_NONE = 0, LEARN_GEN_WORLDS = 1, LEARN_GEN_SUITE = 2 };

/* learn_def_t.shaping (learn_reward.h) */
#define LEARN_SHAPING_NONE 0
#define LEARN_SHAPING_SHAPED 1
#define LEARN_SHAPING_CENTRED 2
#define LEARN_SHAPING_VMG 3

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
    int shaping;            /* LEARN_SHAPING_*: lcs_reward alone, shaped (the default),
                               shaped and centred, or shaped with BG's progress against
                               the top speed (learn_reward.h) */
    fx_q16_t danger_m;      /* shaping: the danger zone, ahead (0.8 m; beside: half) */
    lcs_reward_def_t reward;
    uint32_t check_every;   /* check the rules every this many episodes (BG 100, BL/BR 50; 0 off) */
    uint32_t check_episodes;/* on this many fixed starts (10); --check val: seeds per world;
                               --check suite: worlds per family */
    learn_check_t check;    /* what a check runs (LEARN_CHECK_TRAIN) */
    int keep_best;          /* write the best rules checked, not the last (1) */
    int scratch;            /* random messages, not the rule file's block (used by learn_new) */
} learn_def_t;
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

learn_def_t learn_default_def(nav_base_t base);
/* The base's unit reward: what one step that does the base's job earns
 * (goal_reward for BG, wall_reward for BL and BR). */
fx_q16_t learn_unit_reward(const learn_def_t *d);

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

/* 64-bit FNV-1a of n bytes. */
uint64_t learn_hash(const void *data, size_t n);

const char *learn_base_name(nav_base_t b);
/* "BG", "BL", "BR" -> base; -1 when none. */
int learn_base_of(const char *name);

#endif /* LEARN_DEF_H */
