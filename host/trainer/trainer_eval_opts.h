/*
 * trainer_eval_opts.h: `trainer eval`'s command line (trainer_eval_opts.c)
 * as the scoring (trainer_eval.c) takes it: the options' values, parsed
 * from its option table (trainer_optab.h) and checked against each other.
 */
#ifndef TRAINER_EVAL_OPTS_H
#define TRAINER_EVAL_OPTS_H

#include "host/trainer/eval.h"
#include "host/trainer/trainer_optab.h"
#include "host/trainer/trainer_suite.h"

#define EVAL_MAX_WORLDS 10000

/* The worlds to score: names as given, or made from a gen: range. The
 * caller gives the memory: name[EVAL_MAX_WORLDS], made[EVAL_MAX_WORLDS]. */
typedef struct {
    const char **name;
    char (*made)[WORLD_NAME_MAX]; /* gen-SEED names of gen: ranges */
    int n, n_made;
} eval_worlds_t;

/* The command line's values. */
typedef struct {
    eval_opts_t o;
    const char *rules_path;
    int paper; /* --paper: without --rules, the hand-written rules */
    int json;
    trainer_suite_args_t suite_args;
    eval_worlds_t *wl; /* --world's, or every built-in test world (without --suite) */
    unsigned char given[OPTAB_MAX_IDS];
} eval_cli_t;

/* Parse and check argv into e (the worlds into wl). -1: go on; else the
 * exit code (0 after --help, 2 after a message). */
int eval_cli_parse(eval_cli_t *e, eval_worlds_t *wl, int argc, char **argv);

#endif /* TRAINER_EVAL_OPTS_H */
