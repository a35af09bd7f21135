/* trainer_learn.c: `./trainer [learn]`: learning a rule base with the
 * classifier system in the simulator (learn.h, learn_par.h,
 * docs/trainer.md); its command line is trainer_learn_opts.c's. */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host/rules/rb_util.h"
#include "host/trainer/learn.h"
#include "host/trainer/learn_par.h"
#include "host/trainer/learn_pop.h"
#include "host/trainer/learn_vote.h"
#include "host/trainer/trainer.h"
#include "host/trainer/trainer_learn_opts.h"
#include "host/trainer/trainer_opts.h"

enum { TRAINER_EXIT_SIGNAL = 5 };
/* A step's answer when the command goes on (else the exit code). */
enum { GO = -1 };

static volatile sig_atomic_t learn_signalled;

static void on_signal(int sig)
{
    (void)sig;
    learn_signalled = 1;
}

/* ---- output ------------------------------------------------------------- */

typedef struct {
    const char *out;   /* the controller file */
    const char *pop;   /* the population file */
    char stem[4096];   /* out without .fcl, for OUT-sSEED names */
} names_t;

static void run_names(const names_t *n, uint32_t seed, char *fcl, char *pop, size_t len)
{
    snprintf(fcl, len, "%s-s%u.fcl", n->stem, (unsigned)seed);
    snprintf(pop, len, "%s-s%u.pop", n->stem, (unsigned)seed);
}

/* Both files of a run; 0 or -1 (reported). */
static int save_run(learn_run_t *r, const char *fcl, const char *pop)
{
    char err[RB_ERR_MAX];
    rb_file_t *f = malloc(sizeof *f);
    if (f == NULL) {
        fprintf(stderr, "trainer: out of memory\n");
        return -1;
    }
    int rc = 0;
    if (learn_rules(r, f, err, sizeof err) != 0 || rb_save_fcl(f, fcl, err, sizeof err) != 0) {
        fprintf(stderr, "trainer: %s\n", err);
        rc = -1;
    }
    if (learn_save_pop(r, pop, err, sizeof err) != 0) {
        fprintf(stderr, "trainer: %s\n", err);
        rc = -1;
    }
    free(f);
    return rc;
}

typedef struct {
    const names_t *names;
    learn_batch_t *batch;
} ckpt_t;

static int checkpoint(void *user, int i, learn_run_t *run)
{
    ckpt_t *c = user;
    if (c->batch->n_jobs == 1) {
        return save_run(run, c->names->out, c->names->pop);
    }
    char fcl[4200], pop[4200];
    run_names(c->names, c->batch->jobs[i].seed, fcl, pop, sizeof fcl);
    return save_run(run, fcl, pop);
}

static void print_eval(const learn_eval_t *ex, const learn_eval_t *le, const learn_eval_t *ra)
{
    printf("%-12s %5s  %-14s %-14s%s\n", "family", "runs", "expert", "learned",
           ra != NULL ? " random" : "");
    for (int i = 0; i <= le->n; i++) {
        const eval_result_t *a = i < le->n ? &ex->world[i] : &ex->overall;
        const eval_result_t *b = i < le->n ? &le->world[i] : &le->overall;
        char ca[32], cb[32];
        snprintf(ca, sizeof ca, "%d (%d coll.)", a->successes, a->collisions);
        snprintf(cb, sizeof cb, "%d (%d coll.)", b->successes, b->collisions);
        printf("%-12s %5d  %-14s %-14s", i < le->n ? b->world : "overall", b->runs, ca, cb);
        if (ra != NULL) {
            const eval_result_t *c = i < le->n ? &ra->world[i] : &ra->overall;
            printf(" %d (%d coll.)", c->successes, c->collisions);
        }
        printf("\n");
    }
}

/* Whether run a is better than run b: by the evaluation (the suite's
 * validation worlds) when both have one, else (or on a tie) by their best
 * checks. With --check val, by those checks alone, as they chose. */
static int run_better(const learn_job_t *a, const learn_job_t *b, const learn_def_t *d)
{
    if (d->check == LEARN_CHECK_TRAIN && a->evaluated && b->evaluated) {
        if (learn_eval_better(&a->eval, &b->eval)) {
            return 1;
        }
        if (learn_eval_better(&b->eval, &a->eval)) {
            return 0;
        }
    }
    const learn_best_t *x = learn_best(a->run), *y = learn_best(b->run);
    if (!x->have || !y->have) {
        return x->have && !y->have;
    }
    return learn_check_beats(d, x->successes, x->reward, y);
}

/* --combine vote: the vote of every run's rules for the base (runs in seed
 * order), and its evaluation when eval_seeds > 0. *out on the heap. */
static int vote_runs(const learn_job_t *jobs, int n, nav_base_t base, int eval_seeds,
                     rb_file_t **out, learn_eval_t *ev, int *evaluated, char *err, size_t errlen)
{
    const rb_file_t *files[LEARN_VOTE_MAX_FILES];
    char label[LEARN_VOTE_MAX_FILES][32];
    const char *names[LEARN_VOTE_MAX_FILES];
    for (int i = 0; i < n; i++) {
        files[i] = jobs[i].rules;
        snprintf(label[i], sizeof label[i], "run %d (seed %u)", i + 1, (unsigned)jobs[i].seed);
        names[i] = label[i];
    }
    *out = malloc(sizeof **out);
    if (*out == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    rb_file_copy(*out, files[0]);
    if (learn_vote_block(files, names, n, learn_base_name(base), *out, err, errlen) != 0) {
        return -1;
    }
    *evaluated = 0;
    if (eval_seeds > 0) {
        ctl_rules_t cr;
        if (ctl_rules_from_file(*out, "vote", &cr, err, errlen) != 0 ||
            learn_eval_rules(&cr, eval_seeds, ev, err, errlen) != 0) {
            return -1;
        }
        *evaluated = 1;
    }
    return 0;
}

/* ---- the command ---------------------------------------------------------- */

/* A run of the command: its options, inputs, output names and runs. */
typedef struct {
    learn_cli_t cli;
    int base;                    /* --base, or the population's */
    unsigned long long seed, runs; /* the first run's seed and how many (1 resuming) */
    trainer_inputs_t in;
    learn_pop_t saved;           /* --population's */
    names_t names;
    char def_out[4096];
    char pop_buf[4200];
    learn_job_t *jobs;           /* [runs] */
    learn_batch_t batch;
    ckpt_t ck;
    rb_file_t *voted;            /* --combine vote's result */
} learn_cmd_t;

/* --population: the saved run, its world and rule file, checked. */
static int load_resumed(learn_cmd_t *s)
{
    char err[RB_ERR_MAX];
    const char *pop_in = s->cli.pop_in;
    learn_pop_t *saved = &s->saved;
    uint32_t want = s->cli.d.episodes; /* --episodes, when given */
    if (learn_pop_load(pop_in, saved, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return TRAINER_EXIT_INPUT;
    }
    s->cli.d = saved->def;
    s->base = (int)saved->base;
    const char *rules_path = s->cli.init;
    if (rules_path == NULL && strcmp(saved->rules, "builtin:expert") != 0) {
        rules_path = saved->rules;
    }
    if (trainer_load_world(saved->world, NULL, &s->in, err, sizeof err) != 0 ||
        trainer_build_rules(rules_path, (nav_base_t)s->base, 0, &s->in, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return TRAINER_EXIT_INPUT;
    }
    if (s->in.env.world_hash != saved->world_hash) {
        fprintf(stderr, "%s: the world %s is not the one the run learned in (its text "
                        "differs), expected the same world\n", pop_in, saved->world);
        return TRAINER_EXIT_INPUT;
    }
    if (s->in.env.rules_hash != saved->rules_hash) {
        fprintf(stderr, "%s: the rule file %s is not the one the run started from (its "
                        "text differs), expected the same file (--init names where it is)\n",
                pop_in, s->in.env.rules_spec);
        return TRAINER_EXIT_INPUT;
    }
    if (saved->robot >= s->in.world.n_robots) {
        fprintf(stderr, "%s: robot %d: the world has %d\n", pop_in, saved->robot + 1,
                s->in.world.n_robots);
        return TRAINER_EXIT_INPUT;
    }
    s->in.env.robot = saved->robot;
    if (s->cli.episodes_given) {
        saved->def.episodes = want;
    }
    s->seed = saved->def.lcs.seed;
    s->runs = 1;
    return GO;
}

/* A new run: its world and rule file. */
static int load_new(learn_cmd_t *s)
{
    char err[RB_ERR_MAX];
    learn_def_t *d = &s->cli.d;
    const char *world = s->cli.world;
    if (world == NULL) {
        world = trainer_train_world((nav_base_t)s->base);
    }
    d->scratch = s->cli.init == NULL || s->cli.scratch;
    if (trainer_load_world(world, s->cli.robot, &s->in, err, sizeof err) != 0 ||
        trainer_build_rules(s->cli.init, (nav_base_t)s->base, !d->scratch, &s->in, err,
                            sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return TRAINER_EXIT_INPUT;
    }
    /* k from the base's messages (--learner td) is known only now. */
    const rb_block_t *shape = rb_find_block_const(s->in.env.rules, learn_base_name(d->base));
    if (s->cli.seed_copies_given && d->lcs.per_antecedent == LEARN_K_MESSAGES && shape != NULL &&
        d->lcs.seed_copies > learn_shape_messages(&shape->engine)) {
        fprintf(stderr, "trainer: --seed-copies %u: expected at most k = %u (every message "
                        "of %s)\n",
                (unsigned)d->lcs.seed_copies, (unsigned)learn_shape_messages(&shape->engine),
                learn_base_name(d->base));
        return TRAINER_EXIT_USAGE;
    }
    return GO;
}

/* The output names: -o (learned-BASE.fcl, or the population's name with
 * .fcl), --pop (OUT with .pop), their stem. */
static int make_names(learn_cmd_t *s)
{
    const char *out = s->cli.out, *pop_in = s->cli.pop_in;
    if (out == NULL) {
        if (pop_in != NULL) {
            size_t n = strlen(pop_in);
            if (n > 4 && strcmp(pop_in + n - 4, ".pop") == 0) {
                snprintf(s->def_out, sizeof s->def_out, "%.*s.fcl", (int)(n - 4), pop_in);
            } else {
                snprintf(s->def_out, sizeof s->def_out, "%s.fcl", pop_in);
            }
        } else {
            snprintf(s->def_out, sizeof s->def_out, "learned-%s.fcl",
                     learn_base_name((nav_base_t)s->base));
        }
        out = s->def_out;
    }
    names_t *names = &s->names;
    names->out = out;
    size_t n = strlen(out);
    if (n > 4 && strcmp(out + n - 4, ".fcl") == 0) {
        snprintf(names->stem, sizeof names->stem, "%.*s", (int)(n - 4), out);
    } else {
        snprintf(names->stem, sizeof names->stem, "%s", out);
    }
    names->pop = s->cli.pop_out;
    if (names->pop == NULL) {
        snprintf(s->pop_buf, sizeof s->pop_buf, "%s.pop", names->stem);
        names->pop = s->pop_buf;
    }
    if (strcmp(names->out, names->pop) == 0) {
        fprintf(stderr, "trainer: --out and --pop name the same file '%s'\n", out);
        return TRAINER_EXIT_USAGE;
    }
    return GO;
}

/* Every run, on threads (learn_par.h), until done or stopped. */
static int run_batch(learn_cmd_t *s)
{
    s->jobs = calloc(s->runs, sizeof *s->jobs);
    if (s->jobs == NULL) {
        fprintf(stderr, "trainer: out of memory\n");
        return TRAINER_EXIT_IO;
    }
    for (unsigned long i = 0; i < s->runs; i++) {
        s->jobs[i].seed = (uint32_t)(s->seed + i);
    }
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    learn_batch_t *b = &s->batch;
    b->env = &s->in.env;
    b->def = &s->cli.d;
    b->resume = s->cli.pop_in != NULL ? &s->saved : NULL;
    b->jobs = s->jobs;
    b->n_jobs = (int)s->runs;
    b->threads = s->cli.jobs > 0 ? (int)s->cli.jobs : (int)(ncpu > 0 ? ncpu : 1);
    b->eval_seeds = (int)s->cli.eval_seeds;
    b->stop_after_steps = s->cli.stop_after;
    b->save_every = (uint32_t)s->cli.save_every;
    b->log_path = s->cli.log;
    b->check_log_path = s->cli.check_log;
    s->ck = (ckpt_t){&s->names, b};
    b->checkpoint = checkpoint;
    b->user = &s->ck;
    b->progress = s->cli.quiet ? NULL : stderr;
    b->signalled = &learn_signalled;
    if (s->cli.pop_in != NULL) {
        if (s->saved.def.episodes < s->saved.stats.episode) {
            fprintf(stderr, "trainer: --episodes %u: the run has done %u already\n",
                    (unsigned)s->saved.def.episodes, (unsigned)s->saved.stats.episode);
            return TRAINER_EXIT_USAGE;
        }
        s->cli.d = s->saved.def;
    }
    trainer_catch_signals(on_signal);
    learn_batch_run(b);
    trainer_release_signals();
    return GO;
}

/* A run that failed (exit 1 or 3), or runs stopped by a signal or
 * --stop-after: every started run saved (exit 5, or 3). */
static int failed_or_stopped(learn_cmd_t *s)
{
    int stopped = 0, failed = 0;
    for (unsigned long i = 0; i < s->runs; i++) {
        learn_job_t *j = &s->jobs[i];
        if (j->failed) {
            fprintf(stderr, "trainer: %s\n", j->err);
            failed = 1;
        }
        if (j->run != NULL && j->end == LEARN_STOPPED) {
            stopped = 1;
        }
    }
    if (failed && !stopped) {
        int input = s->jobs[0].run == NULL;
        return input ? TRAINER_EXIT_INPUT : TRAINER_EXIT_IO;
    }
    if (!stopped && !learn_signalled) {
        return GO;
    }
    int io = 0;
    for (unsigned long i = 0; i < s->runs; i++) {
        learn_job_t *j = &s->jobs[i];
        if (j->run == NULL) {
            continue;
        }
        const learn_stats_t *st = learn_stats(j->run);
        char fcl[4200], pop[4200];
        if (s->runs == 1) {
            snprintf(fcl, sizeof fcl, "%s", s->names.out);
            snprintf(pop, sizeof pop, "%s", s->names.pop);
        } else {
            run_names(&s->names, j->seed, fcl, pop, sizeof fcl);
        }
        io |= save_run(j->run, fcl, pop) != 0;
        fprintf(stderr,
                "trainer: stopped %s (seed %u) in episode %u after %u of its steps (%llu "
                "steps in all); saved %s and %s; resume with: trainer --population %s\n",
                learn_base_name((nav_base_t)s->base), (unsigned)j->seed,
                (unsigned)st->episode + 1u, (unsigned)st->episode_step,
                (unsigned long long)st->steps, fcl, pop, pop);
    }
    return io ? TRAINER_EXIT_IO : TRAINER_EXIT_SIGNAL;
}

/* --runs N: a row per run (and the vote's), the runs' files with
 * --keep-runs. 0, or -1 when a file could not be written (reported). */
static int print_runs(learn_cmd_t *s, int best, const learn_eval_t *veval, int vevaluated)
{
    const learn_def_t *d = &s->cli.d;
    int io = 0;
    printf("%-4s %-10s %9s %9s %10s %10s %9s %8s  %s\n", "run", "seed", "episodes", "steps",
           d->base == NAV_BG ? "goals" : "ok", "collisions", "strength", "time_s",
           "evaluation: successes/runs (collisions)");
    for (unsigned long i = 0; i < s->runs; i++) {
        learn_job_t *j = &s->jobs[i];
        const learn_stats_t *st = learn_stats(j->run);
        printf("%-4lu %-10u %9u %9llu %10u %10u %9.2f %8.1f  ", i + 1, (unsigned)j->seed,
               (unsigned)st->episode, (unsigned long long)st->steps, (unsigned)st->successes,
               (unsigned)st->collisions, learn_mean_strength(j->run) / 65536.0, j->wall_s);
        if (j->evaluated) {
            printf("%d/%d (%d)%s\n", j->eval.overall.successes, j->eval.overall.runs,
                   j->eval.overall.collisions, (int)i == best ? "  best" : "");
        } else {
            printf("-\n");
        }
        if (s->cli.keep) {
            char fcl[4200], pop[4200];
            run_names(&s->names, j->seed, fcl, pop, sizeof fcl);
            io |= save_run(j->run, fcl, pop) != 0;
        }
    }
    if (s->voted != NULL) {
        printf("%-4s %-10s %9s %9s %10s %10s %9s %8s  ", "vote", "-", "-", "-", "-", "-", "-",
               "-");
        if (vevaluated) {
            printf("%d/%d (%d)\n", veval->overall.successes, veval->overall.runs,
                   veval->overall.collisions);
        } else {
            printf("-\n");
        }
    }
    return io ? -1 : 0;
}

/* What the summary says of the rules written: the best checked, or the vote. */
static void print_chosen(const learn_cmd_t *s, int best, int vchanged)
{
    const learn_def_t *d = &s->cli.d;
    const learn_job_t *bj = &s->jobs[best];
    const learn_best_t *lb = learn_best(bj->run);
    if (d->keep_best && lb->have && s->voted == NULL) {
        if (d->check != LEARN_CHECK_TRAIN) {
            printf("the rules written are the best checked: after episode %u, %u of %u runs "
                   "of the whole controller on %s reached the goal\n",
                   (unsigned)lb->episode, (unsigned)lb->successes,
                   (unsigned)learn_check_runs(d),
                   d->check == LEARN_CHECK_SUITE
                       ? "the suite's validation split (its worlds after those compared below)"
                       : "the validation worlds");
        } else {
            printf("the rules written are the best checked: after episode %u, %u of %u check "
                   "episodes %s\n",
                   (unsigned)lb->episode, (unsigned)lb->successes, (unsigned)d->check_episodes,
                   d->base == NAV_BG ? "reached the goal" : "ran their time without a collision");
        }
    }
    if (s->voted != NULL) {
        printf("the rules written are the vote of the %llu runs (each its best checked rules): "
               "for every antecedent the medoid of their messages, %d of %u rules other than "
               "run %d's (seed %u, the best); the population written is that run's\n",
               s->runs, vchanged,
               (unsigned)rb_find_block_const(s->voted, learn_base_name(d->base))->n_rules,
               best + 1, (unsigned)bj->seed);
    }
}

/* The closing comparison with the expert rules on the suite's validation split. */
static void print_comparison(const learn_cmd_t *s, const learn_eval_t *learned)
{
    char err[RB_ERR_MAX];
    learn_eval_t ex;
    ctl_rules_t er = ctl_rules_default();
    unsigned long long eval_seeds = s->cli.eval_seeds;
    if (learn_eval_rules(&er, (int)eval_seeds, &ex, err, sizeof err) != 0) {
        fprintf(stderr, "trainer: %s\n", err);
        return;
    }
    printf("\nthe controller with the selector on, on the suite's validation split "
           "(the first %d worlds of each family, %llu seed%s each; the test split "
           "chooses nothing): successes (runs with a collision)\n",
           LEARN_EVAL_WORLDS, eval_seeds, eval_seeds == 1 ? "" : "s");
    print_eval(&ex, learned, NULL);
}

/* Every run finished: the best one (or the vote) written, the summary. */
static int finish(learn_cmd_t *s)
{
    char err[RB_ERR_MAX];
    const learn_def_t *d = &s->cli.d;
    int best = 0;
    for (unsigned long i = 1; i < s->runs; i++) {
        if (run_better(&s->jobs[i], &s->jobs[best], d)) {
            best = (int)i;
        }
    }
    int io = 0;
    /* --combine vote: the runs' medoid, scored like a run. */
    learn_eval_t veval;
    int vevaluated = 0, vchanged = 0;
    if (s->cli.vote && vote_runs(s->jobs, (int)s->runs, d->base, (int)s->cli.eval_seeds,
                                 &s->voted, &veval, &vevaluated, err, sizeof err) != 0) {
        fprintf(stderr, "trainer: %s\n", err);
        return TRAINER_EXIT_INPUT;
    }
    if (s->voted != NULL) {
        vchanged = learn_vote_changed(s->voted, s->jobs[best].rules, learn_base_name(d->base));
    }
    if (s->runs > 1) {
        io |= print_runs(s, best, &veval, vevaluated) != 0;
    }
    learn_job_t *bj = &s->jobs[best];
    const learn_stats_t *st = learn_stats(bj->run);
    if (rb_save_fcl(s->voted != NULL ? s->voted : bj->rules, s->names.out, err, sizeof err) != 0) {
        fprintf(stderr, "trainer: %s\n", err);
        io = 1;
    }
    if (learn_save_pop(bj->run, s->names.pop, err, sizeof err) != 0) {
        fprintf(stderr, "trainer: %s\n", err);
        io = 1;
    }
    printf("learned %s in %s (seed %u): %u episodes, %llu steps, %u %s, %u collisions, "
           "%.1f s (%.0f steps/s)\n",
           learn_base_name(d->base), s->in.env.world_spec, (unsigned)bj->seed,
           (unsigned)st->episode, (unsigned long long)st->steps, (unsigned)st->successes,
           d->base == NAV_BG ? "goals" : "episodes without a collision", (unsigned)st->collisions,
           bj->wall_s, bj->wall_s > 0 ? (double)st->steps / bj->wall_s : 0.0);
    print_chosen(s, best, vchanged);
    if (!io) {
        printf("wrote %s (%s learned; the other bases from %s) and %s\n", s->names.out,
               learn_base_name(d->base), s->in.env.rules_spec, s->names.pop);
    }
    if (s->voted != NULL ? vevaluated : bj->evaluated) {
        print_comparison(s, s->voted != NULL ? &veval : &bj->eval);
    }
    return io ? TRAINER_EXIT_IO : TRAINER_EXIT_OK;
}

static void cmd_free(learn_cmd_t *s)
{
    if (s->jobs != NULL) {
        for (int i = 0; i < s->batch.n_jobs; i++) {
            learn_free(s->jobs[i].run);
            free(s->jobs[i].rules);
        }
    }
    free(s->jobs);
    free(s->voted);
    learn_pop_free(&s->saved);
    trainer_inputs_free(&s->in);
}

int trainer_learn(int argc, char **argv)
{
    learn_cmd_t s;
    memset(&s, 0, sizeof s);
    int rc = learn_cli_parse(&s.cli, argc, argv);
    if (rc != GO) {
        return rc;
    }
    s.base = s.cli.base;
    s.seed = s.cli.seed;
    s.runs = s.cli.runs;
    trainer_inputs_init(&s.in);
    rc = s.cli.pop_in != NULL ? load_resumed(&s) : load_new(&s);
    if (rc == GO) {
        rc = make_names(&s);
    }
    if (rc == GO) {
        rc = run_batch(&s);
    }
    if (rc == GO) {
        rc = failed_or_stopped(&s);
    }
    if (rc == GO) {
        rc = finish(&s);
    }
    cmd_free(&s);
    return rc;
}
