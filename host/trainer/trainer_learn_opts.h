/*
 * trainer_learn_opts.h: `./trainer [learn]`'s command line (trainer_learn_opts.c)
 * as the run (trainer_learn.c) takes it: the options' values, parsed from
 * the option table and checked against each other.
 */
#ifndef TRAINER_LEARN_OPTS_H
#define TRAINER_LEARN_OPTS_H

#include "host/trainer/learn.h"
#include "host/trainer/trainer_optab.h"

/* The values of the options. d holds the run's settings: the base's
 * defaults (and --learner td's), then the options. */
typedef struct {
    learn_def_t d;
    int base;                /* --base (NAV_BG) */
    int td;                  /* --learner td */
    const char *world;       /* --world, or --suite's families (NULL: the base's) */
    const char *suite;       /* --suite (BG: nav when neither it nor --world is given) */
    const char *robot, *init, *out, *log, *check_log, *pop_in, *pop_out;
    unsigned long long seed, jobs, runs, eval_seeds, save_every, stop_after;
    double sigma;            /* --sigma (-1: not given) */
    int keep, scratch, vote, quiet;
    int episodes_given;      /* --episodes: with --population, the new total */
    int seed_copies_given;   /* --seed-copies: checked against k once the rules are read */
    unsigned char given[OPTAB_MAX_IDS]; /* by option id (trainer_learn_opts.c) */
    char suite_spec[LEARN_SPEC_MAX]; /* --suite's world spec: world points here */
} learn_cli_t;

/* Parse and check argv. -1: go on with c; else the exit code (0 after
 * --help, 2 after a message). */
int learn_cli_parse(learn_cli_t *c, int argc, char **argv);

#endif /* TRAINER_LEARN_OPTS_H */
