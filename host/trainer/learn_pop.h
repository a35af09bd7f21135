/*
 * learn_pop.h: the population file: the whole state of a learning run as
 * text (docs/trainer.md). Three sections:
 *
 *   fgctl-lcs 1 ... end        the classifier system (docs/lcs.md's format):
 *                              parameters, generator, counters, classifiers
 *   trainer 1 ... end          the trainer's settings and figures: world,
 *                              rule file, episode settings, reward, counters
 *   best_rules ... end         only when a check has run: the best rules
 *                              checked, one message per antecedent
 *   episode_start ... end      only when saved in the middle of an episode:
 *                              the classifier system as that episode began
 *
 * The reader checks every line ("file:line: what was wrong, what was
 * expected"); the writer's output reads back to the same struct.
 */
#ifndef LEARN_POP_H
#define LEARN_POP_H

#include <stdint.h>
#include <stdio.h>

#include "host/trainer/learn_def.h"

/* A classifier system's state: what lcs_t holds beyond its parameters. */
typedef struct {
    lcs_rng_t rng;
    lcs_counters_t run;
    uint32_t n;              /* classifiers */
    lcs_classifier_t *pop;   /* [n], heap */
    int64_t reward;          /* episode_start only: the run's reward sum then */
} learn_lcs_state_t;

typedef struct learn_pop {
    nav_base_t base;
    uint8_t n_in, n_out;
    uint8_t in_terms[FZ_MAX_INPUTS];
    uint8_t out_terms[FZ_MAX_OUTPUTS];
    learn_def_t def;                 /* def.lcs: the classifier system's parameters */
    learn_lcs_state_t now;
    char world[LEARN_SPEC_MAX];
    uint64_t world_hash;
    int robot;
    char rules[LEARN_SPEC_MAX];
    uint64_t rules_hash;
    learn_stats_t stats;
    learn_best_t best;
    int have_start;
    learn_lcs_state_t start;         /* the state when episode stats.episode began */
} learn_pop_t;

/* Write p; names (may be NULL) gives the variables' term names for the
 * comments. 0, or -1 on a write error. */
int learn_pop_write(FILE *f, const learn_pop_t *p, const rb_block_t *names);

/* Parse a population file's text; name is used in messages. On failure p
 * is freed. 0, or -1 with err "name:line: what was wrong, what was expected". */
int learn_pop_parse(const char *name, const char *text, learn_pop_t *p, char *err, size_t errlen);
int learn_pop_load(const char *path, learn_pop_t *p, char *err, size_t errlen);
void learn_pop_free(learn_pop_t *p);

/* The width in bits of a field of n terms: ceil(log2(n)), 0 for one term. */
uint8_t learn_pop_width(uint8_t n_terms);

#endif /* LEARN_POP_H */
