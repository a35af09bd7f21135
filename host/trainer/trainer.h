/* trainer.h: the trainer's subcommands; each returns the exit code. */
#ifndef TRAINER_H
#define TRAINER_H

#include "host/control/ctl.h"
#include "host/simulator/world.h"

enum {
    TRAINER_EXIT_OK = 0,
    TRAINER_EXIT_INPUT = 1, /* a bad rule file or world */
    TRAINER_EXIT_USAGE = 2, /* a bad command line */
    TRAINER_EXIT_IO = 3,    /* a file could not be written */
};

int trainer_export(int argc, char **argv);
int trainer_eval(int argc, char **argv);
int trainer_learn(int argc, char **argv);
int trainer_vote(int argc, char **argv);

/* Rules from a file, or the built-in expert rules when path is NULL; the
 * file (if any) is heap-allocated into *file for the caller to free. */
int trainer_load_rules(const char *path, ctl_rules_t *rules, rb_file_t **file, char *err,
                       size_t errlen);
/* The hand-written expert rules (rules/expert-hand.fcl, built in): the
 * paper's controller's rules, whatever the build's default rules are. The
 * same contract as trainer_load_rules. */
int trainer_load_hand_rules(ctl_rules_t *rules, rb_file_t **file, char *err, size_t errlen);

#endif
