/*
 * trainer_opts.h: what the two learners' command lines share
 * (`./trainer [learn]`, trainer_learn.c; `./trainer pitt`, trainer_pitt.c):
 * the setters of the options they share (their tables: trainer_optab.h),
 * signals, and the inputs of a run (the training world, the rule file with
 * BG, BL and BR).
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
#include "host/trainer/trainer_optab.h"

/* Option setters for trainer_optab.h's OPTAB_SET rows, storing the value
 * (const char *) in the row's field: --world (a world file, a built-in
 * name, gen-SEED, gen:A-B, suite:FAMILY,...) and a file name (not empty). */
int trainer_opt_world(const char *prog, const char *opt, const char *arg, void *vals,
                      const optab_row_t *row);
int trainer_opt_file(const char *prog, const char *opt, const char *arg, void *vals,
                     const optab_row_t *row);
/* --base's words: BG, BL, BR (an OPTAB_CHOICE row's choices). */
extern const optab_choice_t trainer_opt_bases[];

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
