/* trainer_suite.c: `trainer eval --suite`: the benchmark suite's options,
 * checked, and the scoring with its table or JSON. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/trainer/eval_suite.h"
#include "host/trainer/trainer.h"
#include "host/trainer/trainer_suite.h"

int trainer_suite_arg(trainer_suite_args_t *a, int opt, const char *arg)
{
    switch (opt) {
    case 1001: a->suite = arg; return 0;
    case 1002: a->split = arg; return 0;
    case 1003:
        if (a->n_family == SUITE_MAX_FAMILIES) {
            fprintf(stderr, "trainer eval: more than %d --family options\n", SUITE_MAX_FAMILIES);
            return TRAINER_EXIT_USAGE;
        }
        a->family[a->n_family++] = arg;
        return 0;
    case 1004: a->worlds = arg; return 0;
    case 1005: a->jobs = arg; return 0;
    case 1006: a->png_failures = arg; return 0;
    case 1007: a->first = arg; return 0;
    default: return TRAINER_EXIT_USAGE;
    }
}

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
    int split = suite_split_parse(a->split != NULL ? a->split : "validation");
    if (split < 0) {
        fprintf(stderr, "trainer eval: --split '%s': expected train, validation or test\n",
                a->split);
        return TRAINER_EXIT_USAGE;
    }
    so->split = (suite_split)split;
    uint32_t worlds = 0, jobs = 1;
    if (a->worlds != NULL && suite_parse_count(a->worlds, 1, SUITE_SPLIT_SPAN - 1, &worlds) != 0) {
        fprintf(stderr, "trainer eval: --worlds '%s': expected a count of worlds per family, "
                "1..999999\n", a->worlds);
        return TRAINER_EXIT_USAGE;
    }
    if (a->jobs != NULL && suite_parse_count(a->jobs, 1, 64, &jobs) != 0) {
        fprintf(stderr, "trainer eval: --jobs '%s': expected 1..64 threads\n", a->jobs);
        return TRAINER_EXIT_USAGE;
    }
    so->max_worlds = worlds;
    uint32_t first = 0;
    if (a->first != NULL && suite_parse_count(a->first, 0, SUITE_SPLIT_SPAN - 1, &first) != 0) {
        fprintf(stderr, "trainer eval: --first '%s': expected how many worlds of each family "
                "to skip, 0..999999\n", a->first);
        return TRAINER_EXIT_USAGE;
    }
    so->first_world = first;
    so->jobs = (int)jobs;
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
