/* trainer_eval.c: `trainer eval`: the full controller (selector on) in the
 * simulator, per world and overall. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/trainer/eval.h"
#include "host/trainer/eval_suite.h"
#include "host/trainer/trainer.h"
#include "host/trainer/trainer_eval_opts.h"
#include "host/trainer/trainer_suite.h"

/* Per world its result; per robot of every world, one after the other
 * (world i's from rob[rob_at[i]], n_rob[i] of them), grown as scored. */
typedef struct {
    int n;
    eval_result_t *res;
    int *n_rob;
    size_t *rob_at;
    eval_result_t *scratch; /* [WORLD_MAX_ROBOTS]: one world's robots */
    eval_result_t *rob;
    size_t n_rob_all;
} scores_t;

static void scores_free(scores_t *s)
{
    free(s->res);
    free(s->n_rob);
    free(s->rob_at);
    free(s->scratch);
    free(s->rob);
}

/* World i scored into s: the exit code. */
static int score_world(const eval_worlds_t *wl, int i, const ctl_rules_t *rules,
                       const eval_opts_t *o, int json, scores_t *s)
{
    char err[RB_ERR_MAX];
    world_t w;
    world_init(&w);
    int rc = TRAINER_EXIT_OK;
    int erc = world_load_arg(&w, wl->name[i], err, sizeof err);
    if (erc == 0) {
        erc = eval_world_robots(&w, w.name, rules, o, &s->res[i], s->scratch, WORLD_MAX_ROBOTS,
                                &s->n_rob[i], err, sizeof err);
    }
    if (erc != 0) {
        fprintf(stderr, "%s\n", err);
        rc = erc == EVAL_ERR_IO ? TRAINER_EXIT_IO : TRAINER_EXIT_INPUT;
    } else {
        eval_result_t *more = realloc(s->rob, (s->n_rob_all + (size_t)s->n_rob[i] + 1) * sizeof *s->rob);
        if (more == NULL) {
            fprintf(stderr, "trainer eval: out of memory\n");
            rc = TRAINER_EXIT_INPUT;
        } else {
            s->rob = more;
            memcpy(s->rob + s->n_rob_all, s->scratch, (size_t)s->n_rob[i] * sizeof *s->rob);
            s->rob_at[i] = s->n_rob_all;
            s->n_rob_all += (size_t)s->n_rob[i];
            if (!json) {
                fprintf(stderr, "\r%d/%d worlds scored ", i + 1, s->n);
            }
        }
    }
    world_free(&w);
    return rc;
}

/* Every world of wl scored, then the table or the JSON: the exit code. */
static int score_worlds(const eval_worlds_t *wl, const ctl_rules_t *rules, const eval_opts_t *o,
                        int json)
{
    scores_t s;
    memset(&s, 0, sizeof s);
    s.n = wl->n;
    s.res = calloc((size_t)s.n, sizeof *s.res);
    s.n_rob = calloc((size_t)s.n, sizeof *s.n_rob);
    s.rob_at = calloc((size_t)s.n, sizeof *s.rob_at);
    s.scratch = calloc(WORLD_MAX_ROBOTS, sizeof *s.scratch);
    int rc = TRAINER_EXIT_OK;
    if (s.res == NULL || s.n_rob == NULL || s.rob_at == NULL || s.scratch == NULL) {
        fprintf(stderr, "trainer eval: out of memory\n");
        rc = TRAINER_EXIT_INPUT;
    }
    for (int i = 0; i < s.n && rc == TRAINER_EXIT_OK; i++) {
        rc = score_world(wl, i, rules, o, json, &s);
    }
    if (rc == TRAINER_EXIT_OK) {
        eval_result_t all = eval_overall(s.res, s.n);
        if (json) {
            printf("{\"worlds\": [");
            for (int i = 0; i < s.n; i++) {
                printf("%s", i ? ", " : "");
                eval_print_json_robots(stdout, &s.res[i], s.rob + s.rob_at[i], s.n_rob[i]);
            }
            printf("], \"overall\": ");
            eval_print_json(stdout, &all, 1);
            printf("}\n");
        } else {
            fprintf(stderr, "\n");
            eval_print_table(stdout, s.res, 0, NULL);
            for (int i = 0; i < s.n; i++) {
                eval_print_row(stdout, &s.res[i], 0);
                for (int k = 0; s.n_rob[i] > 1 && k < s.n_rob[i]; k++) {
                    eval_print_row(stdout, &s.rob[s.rob_at[i] + (size_t)k], 1);
                }
            }
            eval_print_row(stdout, &all, 0);
        }
    }
    scores_free(&s);
    return rc;
}

/* trainer eval with the world list's memory given (freed by the caller). */
static int trainer_eval_worlds(int argc, char **argv, eval_worlds_t *wl)
{
    eval_cli_t e;
    int rc = eval_cli_parse(&e, wl, argc, argv);
    if (rc >= 0) {
        return rc;
    }
    char err[RB_ERR_MAX];
    ctl_rules_t rules;
    rb_file_t *file = NULL;
    int loaded = e.paper && e.rules_path == NULL
                     ? trainer_load_hand_rules(&rules, &file, err, sizeof err)
                     : trainer_load_rules(e.rules_path, &rules, &file, err, sizeof err);
    if (loaded != 0) {
        fprintf(stderr, "%s\n", err);
        return TRAINER_EXIT_INPUT;
    }
    if (e.suite_args.suite != NULL) {
        rc = trainer_suite_run(&e.suite_args, &e.o, &rules, e.json);
        free(file);
        return rc;
    }
    rc = score_worlds(wl, &rules, &e.o, e.json);
    free(file);
    return rc;
}

int trainer_eval(int argc, char **argv)
{
    eval_worlds_t wl = {calloc(EVAL_MAX_WORLDS, sizeof(const char *)),
                       calloc(EVAL_MAX_WORLDS, WORLD_NAME_MAX), 0, 0};
    if (wl.name == NULL || wl.made == NULL) {
        fprintf(stderr, "trainer eval: out of memory\n");
        free(wl.name);
        free(wl.made);
        return TRAINER_EXIT_INPUT;
    }
    int rc = trainer_eval_worlds(argc, argv, &wl);
    free(wl.name);
    free(wl.made);
    return rc;
}
