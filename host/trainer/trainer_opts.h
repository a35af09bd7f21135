/*
 * trainer_opts.h: what the two learners' command lines share
 * (`./trainer [learn]`, trainer_learn.c; `./trainer pitt`, trainer_pitt.c):
 * option values and their messages, and the inputs of a run (the training
 * world, the rule file with BG, BL and BR).
 *
 * prog is the command as its messages name it ("trainer", "trainer pitt").
 * Every message goes to stderr; a function that reports returns -1.
 */
#ifndef TRAINER_OPTS_H
#define TRAINER_OPTS_H

#include <stddef.h>

#include "host/rules/rb.h"
#include "host/simulator/world.h"
#include "host/trainer/learn.h"

/* "PROG: OPT 'ARG': expected EXPECTED"; -1. */
int trainer_opt_bad(const char *prog, const char *opt, const char *arg, const char *expected);
/* A whole number from lo to hi, decimal digits only. 0, or -1 reported. */
int trainer_opt_count(const char *prog, const char *opt, const char *arg, unsigned long long lo,
                      unsigned long long hi, unsigned long long *out);
/* A finite number from lo to hi. 0, or -1 reported. */
int trainer_opt_num(const char *prog, const char *opt, const char *arg, double lo, double hi,
                    double *out);
/* getopt_long's answer for a bad option (':' a missing value, anything
 * else an unknown option; on is the word it was in): reported. */
void trainer_opt_unknown(const char *prog, int c, const char *on);
/* A word after the options: reported. */
void trainer_opt_extra(const char *prog, const char *arg);

/* The options both learners take, as getopt_long codes; a command's own
 * options are numbered from TRAINER_OPT_OWN. TRAINER_OPTS_COMMON is their
 * rows of a struct option table (<getopt.h>); -o and -h are the caller's
 * short options for TRAINER_OPT_OUT and TRAINER_OPT_HELP. */
enum {
    TRAINER_OPT_BASE = 256, TRAINER_OPT_WORLD, TRAINER_OPT_SEED, TRAINER_OPT_INIT,
    TRAINER_OPT_OUT, TRAINER_OPT_LOG, TRAINER_OPT_JOBS, TRAINER_OPT_QUIET, TRAINER_OPT_HELP,
    TRAINER_OPT_OWN
};
#define TRAINER_OPTS_COMMON                                  \
    {"base", required_argument, NULL, TRAINER_OPT_BASE},     \
    {"world", required_argument, NULL, TRAINER_OPT_WORLD},   \
    {"seed", required_argument, NULL, TRAINER_OPT_SEED},     \
    {"init", required_argument, NULL, TRAINER_OPT_INIT},     \
    {"out", required_argument, NULL, TRAINER_OPT_OUT},       \
    {"log", required_argument, NULL, TRAINER_OPT_LOG},       \
    {"jobs", required_argument, NULL, TRAINER_OPT_JOBS},     \
    {"quiet", no_argument, NULL, TRAINER_OPT_QUIET},         \
    {"help", no_argument, NULL, TRAINER_OPT_HELP}

/* Their values. The caller sets the defaults (and jobs_max) first. */
typedef struct {
    int base;                     /* --base BG|BL|BR (NAV_BG) */
    const char *world;            /* --world (NULL: trainer_train_world(base)) */
    unsigned long long seed;      /* --seed, 0 to 2^32 - 1 (1) */
    const char *init;             /* --init (NULL) */
    const char *out;              /* -o, --out (NULL: the command's default) */
    const char *log;              /* --log, not empty (NULL) */
    unsigned long long jobs;      /* --jobs, 1 to jobs_max (the command's default) */
    unsigned long long jobs_max;
    int quiet;                    /* --quiet (0) */
} trainer_common_t;

/* A common option c with its argument arg (TRAINER_OPT_HELP is the
 * caller's): 1 taken into o, 0 when c is not one of them, -1 a bad value
 * (reported). */
int trainer_opt_common(const char *prog, int c, const char *arg, trainer_common_t *o);

/* SIGINT and SIGTERM to on (a handler that only sets flags) while a run
 * goes on; trainer_release_signals puts the defaults back. */
void trainer_catch_signals(void (*on)(int));
void trainer_release_signals(void);

/* The training world of a base: "train-bg", "train-bl", "train-br". */
const char *trainer_train_world(nav_base_t base);

/* A run's inputs: env points into world and rules. */
typedef struct {
    world_t world;
    rb_file_t *rules; /* heap */
    learn_env_t env;
} trainer_inputs_t;

void trainer_inputs_init(trainer_inputs_t *in);
void trainer_inputs_free(trainer_inputs_t *in);
/* The world spec (a built-in name or a file), its robot named robot (NULL:
 * the first) the one that learns. 0, or -1 with err. */
int trainer_load_world(const char *spec, const char *robot, trainer_inputs_t *in, char *err,
                       size_t errlen);
/* The rule file a run starts from: BG, BL and BR from init (when it has
 * them; NULL: none) or the built-in expert rules, then init's other blocks.
 * need_block: init must have base's block. 0, or -1 with err. */
int trainer_build_rules(const char *init, nav_base_t base, int need_block, trainer_inputs_t *in,
                        char *err, size_t errlen);

#endif /* TRAINER_OPTS_H */
