/* trainer_suite.h: the --suite options of `trainer eval` (trainer_eval_opts.c
 * parses them with its own, trainer_suite.c checks and runs them). */
#ifndef TRAINER_SUITE_H
#define TRAINER_SUITE_H

#include <stdint.h>

#include "host/simulator/suite.h"
#include "host/trainer/eval.h"

/* The options' values (trainer_eval_opts.c parses them from its table). */
typedef struct {
    const char *suite;        /* --suite NAME|FILE, or NULL */
    int split;                /* --split: suite_split (SUITE_VALIDATION) */
    const char *family[SUITE_MAX_FAMILIES]; /* --family, repeatable */
    int n_family;
    uint32_t worlds;          /* --worlds N (0: every world of the split) */
    uint32_t first;           /* --first K (0) */
    uint32_t jobs;            /* --jobs J (1) */
    const char *png_failures; /* --png-failures DIR */
    int seeds_given;          /* --seeds was given (else 1 a world) */
} trainer_suite_args_t;

/* Score the rules on the suite: the exit code. */
int trainer_suite_run(const trainer_suite_args_t *a, eval_opts_t *o, const ctl_rules_t *rules,
                      int json);

#endif /* TRAINER_SUITE_H */
