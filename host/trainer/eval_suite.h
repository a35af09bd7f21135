/*
 * eval_suite.h: scoring a controller on a split of the benchmark suite
 * (host/simulator/suite.h): every world of the chosen families in the
 * split, J at a time, figures per family and overall, and pictures of the
 * first failing worlds of each family. `trainer eval --suite` uses it.
 */
#ifndef EVAL_SUITE_H
#define EVAL_SUITE_H

#include <stdint.h>
#include <stdio.h>

#include "host/simulator/suite.h"
#include "host/trainer/eval.h"

#define EVAL_SUITE_MAX_WORLDS 100000 /* worlds in one scoring, all families */
#define EVAL_SUITE_PNG_PER_FAMILY 3  /* pictures of failing worlds per family */

typedef struct {
    const suite_def *suite;
    suite_split split;
    int keep[SUITE_MAX_FAMILIES]; /* keep[i]: score the suite's family i */
    uint32_t max_worlds;          /* per family; 0: the suite's count */
    uint32_t first_world;         /* per family, the worlds skipped (0) */
    const char *png_failures;     /* DIR for DIR/WORLD.png, or NULL */
    int jobs;                     /* threads (1..64) */
    int progress;                 /* a progress line on stderr */
} eval_suite_opts_t;

typedef struct {
    int n;                                   /* families scored */
    int family[SUITE_MAX_FAMILIES];          /* suite.h family indices */
    int worlds[SUITE_MAX_FAMILIES];          /* worlds scored per family */
    eval_result_t result[SUITE_MAX_FAMILIES]; /* world = the family's name */
    eval_result_t overall;
    int pictures;                            /* failing worlds drawn */
} eval_suite_result_t;

/* Score; 0, or -1 with err (a world that could not be made or scored, a
 * picture that could not be written, too many worlds, out of memory). */
int eval_suite(const eval_suite_opts_t *so, const eval_opts_t *o, const ctl_rules_t *rules,
               eval_suite_result_t *out, char *err, size_t errlen);

void eval_suite_print_table(FILE *f, const eval_suite_opts_t *so, const eval_suite_result_t *r);
void eval_suite_print_json(FILE *f, const eval_suite_opts_t *so, const eval_suite_result_t *r);

#endif /* EVAL_SUITE_H */
