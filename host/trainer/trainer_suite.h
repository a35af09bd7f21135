/* trainer_suite.h: the --suite options of `trainer eval` (trainer_eval.c
 * parses them with its own, trainer_suite.c checks and runs them). */
#ifndef TRAINER_SUITE_H
#define TRAINER_SUITE_H

#include "host/simulator/suite.h"
#include "host/trainer/eval.h"

/* The options as given on the command line. */
typedef struct {
    const char *suite;        /* --suite NAME|FILE, or NULL */
    const char *split;        /* --split (validation) */
    const char *family[SUITE_MAX_FAMILIES]; /* --family, repeatable */
    int n_family;
    const char *worlds;       /* --worlds N */
    const char *first;        /* --first K */
    const char *jobs;         /* --jobs J */
    const char *png_failures; /* --png-failures DIR */
    int seeds_given;          /* --seeds was given (else 1 a world) */
} trainer_suite_args_t;

/* The option letters trainer_eval.c hands on, and their long names. */
#define TRAINER_SUITE_OPTIONS                                                                      \
    {"suite", required_argument, NULL, 1001}, {"split", required_argument, NULL, 1002},            \
        {"family", required_argument, NULL, 1003}, {"worlds", required_argument, NULL, 1004},    \
        {"jobs", required_argument, NULL, 1005}, {"png-failures", required_argument, NULL, 1006}, \
        {"first", required_argument, NULL, 1007}

/* Take one of those options: 0, or TRAINER_EXIT_USAGE with a message. */
int trainer_suite_arg(trainer_suite_args_t *a, int opt, const char *arg);

/* Score the rules on the suite: the exit code. */
int trainer_suite_run(const trainer_suite_args_t *a, eval_opts_t *o, const ctl_rules_t *rules,
                      int json);

#endif /* TRAINER_SUITE_H */
