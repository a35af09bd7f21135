/* trainer_suite.c: `trainer eval --suite`: the benchmark suite's options,
 * checked, and the scoring with its table or JSON. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/trainer/eval_suite.h"
#include "host/trainer/trainer.h"
#include "host/trainer/trainer_suite.h"

/* Which of the suite's families to score: all, or those --family names. */
static int pick_families(const trainer_suite_args_t *a, const suite_def *s, int *keep)
{
    for (int i = 0; i < s->n; i++) {
        keep[i] = a->n_family == 0;
    }
    for (int k = 0; k < a->n_family; k++) {
        int f = suite_family_find(a->family[k]), found = 0;
        for (int i = 0; i < s->n; i++) {
            if (s->family[i] == f) {
                keep[i] = found = 1;
            }
        }
        if (!found) {
            fprintf(stderr, "trainer eval: --family '%s': not a family of suite %s; expected one "
                    "of:", a->family[k], s->name);
            for (int i = 0; i < s->n; i++) {
                fprintf(stderr, " %s", suite_family_name(s->family[i]));
            }
            fprintf(stderr, "\n");
            return TRAINER_EXIT_USAGE;
        }
    }
    return 0;
}

/* The options into so (with the suite in *s): 0 or an exit code. */
static int check_args(const trainer_suite_args_t *a, suite_def *s, eval_suite_opts_t *so)
{
    char err[512];
    int rc = suite_load_arg(s, a->suite, err, sizeof err);
    if (rc != 0) {
        fprintf(stderr, "trainer eval: --suite: %s\n", err);
        return rc == -2 ? TRAINER_EXIT_USAGE : TRAINER_EXIT_INPUT;
    }
    memset(so, 0, sizeof *so);
    so->suite = s;
    so->split = (suite_split)a->split;
    so->max_worlds = a->worlds;
    so->first_world = a->first;
    so->jobs = (int)a->jobs;
    so->png_failures = a->png_failures;
    return pick_families(a, s, so->keep);
}

int trainer_suite_run(const trainer_suite_args_t *a, eval_opts_t *o, const ctl_rules_t *rules,
                      int json)
{
    suite_def s;
    eval_suite_opts_t so;
    int rc = check_args(a, &s, &so);
    if (rc != 0) {
        return rc;
    }
    if (!a->seeds_given) {
        o->seeds = 1; /* the worlds vary; one simulation each */
    }
    if (o->png_dir != NULL || o->frames_dir != NULL) {
        fprintf(stderr, "trainer eval: --png and --frames draw single worlds; with --suite, "
                "expected --png-failures DIR\n");
        return TRAINER_EXIT_USAGE;
    }
    so.progress = !json;
    if (so.split == SUITE_TEST) {
        fprintf(stderr, "trainer eval: the test split is for reporting: choose nothing on it\n");
    }
    eval_suite_result_t *res = malloc(sizeof *res);
    char err[512];
    int erc = res == NULL ? -1 : eval_suite(&so, o, rules, res, err, sizeof err);
    if (erc != 0) {
        fprintf(stderr, "trainer eval: %s\n", res == NULL ? "out of memory" : err);
        free(res);
        return erc == EVAL_ERR_IO ? TRAINER_EXIT_IO : TRAINER_EXIT_INPUT;
    }
    if (json) {
        eval_suite_print_json(stdout, &so, res);
    } else {
        eval_suite_print_table(stdout, &so, res);
    }
    free(res);
    return TRAINER_EXIT_OK;
}
