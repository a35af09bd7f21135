/*
 * learn_par.h: several learning runs at once (threads, one run each, J at a
 * time), the progress line, and the evaluation of learned controllers on
 * the benchmark suite's validation split (the test split chooses nothing).
 */
#ifndef LEARN_PAR_H
#define LEARN_PAR_H

#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>

#include "host/trainer/eval.h"
#include "host/trainer/learn.h"
#include "host/trainer/learn_pop.h"

#define LEARN_EVAL_MAX_WORLDS 16 /* rows: the suite's families */

/* A controller's figures (selector on) per family of the validation
 * sample, and overall. */
typedef struct {
    int n;
    eval_result_t world[LEARN_EVAL_MAX_WORLDS];
    eval_result_t overall;
} learn_eval_t;

/* Score a controller on the first LEARN_EVAL_WORLDS validation worlds of
 * each family of the suite nav (docs/suite.md), seeds simulations each. 0,
 * or -1 with err. */
int learn_eval_rules(const ctl_rules_t *rules, int seeds, learn_eval_t *out, char *err,
                     size_t errlen);
/* Whether a is better than b: more successes, then fewer collisions, then
 * less time to the goal. */
int learn_eval_better(const learn_eval_t *a, const learn_eval_t *b);

typedef struct {
    uint32_t seed;
    learn_run_t *run;        /* kept for the caller (learn_free it) */
    learn_end_t end;
    int failed;              /* the run could not be made or failed: err */
    _Atomic int started, finished;
    int evaluated;           /* eval holds the figures */
    learn_eval_t eval;
    rb_file_t *rules;        /* the learned controller (heap), when the run finished */
    double wall_s;           /* learning time */
    char err[512];
} learn_job_t;

typedef struct {
    const learn_env_t *env;
    const learn_def_t *def;
    const learn_pop_t *resume;    /* one run resumed from a file (n_jobs 1), or NULL */
    learn_job_t *jobs;
    int n_jobs;
    int threads;
    int eval_seeds;               /* 0: no evaluation */
    uint64_t stop_after_steps;    /* per run; 0: none */
    uint32_t save_every;          /* episodes; 0: none */
    /* The learning log (learn_set_log): written to LOG.tmp as the run goes,
     * renamed to LOG when it ends (finished, stopped or failed); with more
     * than one job, job i's is LOG.SEED. NULL: none. */
    const char *log_path;
    /* The check log (learn_set_check_log), the same way: CHECK_LOG, or
     * CHECK_LOG.SEED. NULL: none. */
    const char *check_log_path;
    /* Where a checkpoint of run i goes (save_every), or NULL. */
    int (*checkpoint)(void *user, int i, learn_run_t *run);
    void *user;
    FILE *progress;               /* the progress line, or NULL */
    volatile sig_atomic_t *signalled; /* set by the signal handler */
    atomic_int stop;              /* set from *signalled; the runs stop after their step */
} learn_batch_t;

/* Run every job (seed jobs[i].seed, or the resumed run) on `threads`
 * threads with the signals blocked, printing the progress line on the
 * calling thread, which polls *signalled. Returns when every job is done
 * or stopped; jobs[i] tell how each went. */
void learn_batch_run(learn_batch_t *b);

#endif /* LEARN_PAR_H */
