/* trainer_pitt.c: `./trainer pitt`: a Pittsburgh-style GA over whole rule
 * bases (pitt.h, docs/pittsburgh.md). */
#include <getopt.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "host/rules/rb_util.h"
#include "host/trainer/pitt.h"
#include "host/trainer/trainer.h"
#include "host/trainer/trainer_optab.h"
#include "host/trainer/trainer_opts.h"
#include "host/io/hio_clock.h"

enum { PITT_EXIT_SIGNAL = 5 };

/* The default budget: generations of the default population (a run of well
 * under a minute on one core of this machine). */
#define PITT_DEFAULT_GENERATIONS 10u

static volatile sig_atomic_t pitt_signalled;
static atomic_int pitt_stop;

static void on_signal(int sig)
{
    (void)sig;
    pitt_signalled = 1;
    atomic_store(&pitt_stop, 1);
}

/* ---- the options ------------------------------------------------------------ */

#define PROG "trainer pitt"

typedef struct {
    pitt_def_t d;
    int base, quiet;
    const char *world, *init, *out, *log;
    unsigned long long seed, jobs, steps, gens;
    unsigned char given[OPTAB_MAX_IDS];
} pitt_cli_t;

enum {
    O_BASE, O_WORLD, O_INIT, O_SEED, O_STEPS, O_GENS, O_POP, O_EPISODES, O_FIXED, O_ELITE,
    O_TOURN, O_PX, O_PM, O_OUT, O_LOG, O_JOBS, O_QUIET, O_HELP
};


#define F(f) OPTAB_FIELD(pitt_cli_t, f)

static const optab_row_t rows[] = {
    {"base", 0, O_BASE, OPTAB_CHOICE, F(base), .choices = trainer_opt_bases,
     .help = "the rule base (BG); it picks the training world"},
    {"world", 0, O_WORLD, OPTAB_SET, "FILE|NAME", F(world), .set = trainer_opt_world,
     .help = "training world (train-bg, train-bl, train-br by base)\n"
             "gen:A-B: every episode its own generated world gen-K,\n"
             "K drawn from A..B (docs/world-format.md)"},
    {"init", 0, O_INIT, OPTAB_STR, "FILE.fcl", F(init),
     .help = "the variables and the other bases from this file\n"
             "(default: the built-in expert rules); the population\n"
             "starts random whatever the file's block of the base"},
    {"seed", 0, O_SEED, OPTAB_COUNT, "S", F(seed), .max = UINT32_MAX,
     .help = "the run's seed (1)"},
    {"steps", 0, O_STEPS, OPTAB_COUNT, "N", F(steps), .min = 1, .max = UINT64_MAX / 2,
     .help = "stop before a generation would pass N simulated\n"
             "control steps in all (every episode counted)"},
    {"generations", 0, O_GENS, OPTAB_COUNT, "G", F(gens), .min = 1, .max = 100000000,
     .help = "stop after G generations ({} when neither is given)"},
    {"population", 0, O_POP, OPTAB_COUNT, "P", F(d.population), .min = 2,
     .max = PITT_MAX_POPULATION, .help = "individuals ({})"},
    {"episodes-per-eval", 0, O_EPISODES, OPTAB_COUNT, "E", F(d.episodes), .min = 1,
     .max = PITT_MAX_EPISODES,
     .help = "episodes per individual and generation, the same E\n"
             "starts for every individual ({})"},
    {"fixed-starts", 0, O_FIXED, OPTAB_FLAG, F(d.fixed_starts), .value = 1,
     .help = "the same E starts in every generation (default: new\n"
             "starts every generation)"},
    {"elite", 0, O_ELITE, OPTAB_COUNT, "N", F(d.elite), .max = PITT_MAX_POPULATION,
     .help = "the best N go on unchanged ({})"},
    {"tournament", 0, O_TOURN, OPTAB_COUNT, "K", F(d.tournament), .min = 1,
     .max = PITT_MAX_POPULATION, .help = "tournament size ({})"},
    {"p-crossover", 0, O_PX, OPTAB_PROB, "P", F(d.p_crossover),
     .help = "a child is a uniform crossover, per antecedent ({})"},
    {"p-mutation", 0, O_PM, OPTAB_PROB, "P", F(d.p_mutation),
     .help = "per gene (term index) of a child ({})"},
    {"out", 'o', O_OUT, OPTAB_STR, "FILE.fcl", F(out), .help = "the controller (pitt-BASE.fcl)"},
    {"log", 0, O_LOG, OPTAB_SET, "FILE.tsv", F(log), .set = trainer_opt_file,
     .help = "one row per generation: generation, steps,\n"
             "best_fitness, mean_fitness, best_successes"},
    {"jobs", 0, O_JOBS, OPTAB_COUNT, "J", F(jobs), .min = 1, .max = 256,
     .help = "evaluation threads (1); the result does not depend on it"},
    {"quiet", 0, O_QUIET, OPTAB_FLAG, F(quiet), .value = 1, .help = "no progress line on stderr"},
    {"help", 'h', O_HELP, OPTAB_HELP, .help = NULL},
};

static const optab_t table = {
    PROG, rows, (int)(sizeof rows / sizeof rows[0]), 24,
    "usage: trainer pitt [options]\n"
    "\n"
    "Learns one rule base of the controller with a Pittsburgh-style genetic\n"
    "algorithm: every individual is a complete rule base (one consequent per\n"
    "antecedent), its fitness its mean reward over episodes in the simulator with\n"
    "the selector off (the learned base drives), on the episodes, reward and\n"
    "success definition of the classifier-system learner (trainer learn). Writes\n"
    "the controller: BG, BL and BR, the learned base replaced by the best\n"
    "individual of the last generation. See docs/pittsburgh.md.\n"
    "\n",
    "\n"
    "Fitness: the mean episode reward (learn_reward, reward units); the best is\n"
    "ranked by successes first for BG, by reward first for BL/BR.\n"
    "SIGINT or SIGTERM stops the current generation and writes the best of the\n"
    "last complete one.\n"
    "Exit codes: 0 done; 1 bad input (rule file or world: file:line: message);\n"
    "2 bad command line; 3 a file could not be written; 5 stopped by a signal,\n"
    "files saved.\n",
    0, /* no words after the options */
};

static void cli_defaults(pitt_cli_t *c)
{
    memset(c, 0, sizeof *c);
    c->d = pitt_default_def();
    c->base = NAV_BG;
    c->seed = 1;
    c->jobs = 1;
    c->gens = PITT_DEFAULT_GENERATIONS; /* when --steps is not given either */
}

/* Parse and check argv. -1: go on with c; else the exit code. */
static int cli_parse(pitt_cli_t *c, int argc, char **argv)
{
    cli_defaults(c);
    switch (optab_parse(&table, argc, argv, c, c->given, 0)) {
    case OPTAB_GO: break;
    case OPTAB_HELP_ASKED: {
        pitt_cli_t defaults;
        cli_defaults(&defaults);
        optab_usage(&table, &defaults, stdout);
        return TRAINER_EXIT_OK;
    }
    default: return TRAINER_EXIT_USAGE;
    }
    if (c->given[O_STEPS] && c->given[O_GENS]) {
        fprintf(stderr, "trainer pitt: --steps and --generations are two budgets; give one\n");
        return TRAINER_EXIT_USAGE;
    }
    if (c->given[O_STEPS]) {
        c->gens = 0;
    }
    if (c->d.elite >= c->d.population) {
        fprintf(stderr, "trainer pitt: --elite %u: expected fewer than the population (%u)\n",
                (unsigned)c->d.elite, (unsigned)c->d.population);
        return TRAINER_EXIT_USAGE;
    }
    return -1;
}

/* ---- the log -------------------------------------------------------------- */

typedef struct {
    char *text;
    size_t len, cap;
} buf_t;

static int buf_add(buf_t *b, const char *s)
{
    size_t n = strlen(s);
    if (b->len + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap * 2 : 4096;
        while (cap < b->len + n + 1) {
            cap *= 2;
        }
        char *t = realloc(b->text, cap);
        if (t == NULL) {
            return -1;
        }
        b->text = t;
        b->cap = cap;
    }
    memcpy(b->text + b->len, s, n + 1);
    b->len += n;
    return 0;
}

static int emit_buf(const void *ctx, FILE *f)
{
    const buf_t *b = ctx;
    return b->len == 0 || fwrite(b->text, 1, b->len, f) == b->len ? 0 : -1;
}

/* ---- the progress line ------------------------------------------------------ */

typedef struct {
    pitt_run_t *run;
    pthread_mutex_t lock;
    int done;
    uint32_t gen;
    uint64_t steps;
    double best, mean;
    int have;
    uint64_t max_steps;
    uint32_t max_gen;
    uint32_t per_gen;   /* episodes per generation */
    double t0;
} progress_t;

static void print_progress(progress_t *p, int final)
{
    pthread_mutex_lock(&p->lock);
    double el = hio_now() - p->t0;
    uint32_t ep = pitt_episodes_done(p->run);
    double frac = 0;
    if (p->max_steps > 0) {
        frac = (double)p->steps / (double)p->max_steps;
    } else if (p->max_gen > 0) {
        frac = ((double)p->gen + (double)ep / p->per_gen) / p->max_gen;
    }
    char eta[32] = "?";
    if (frac > 0 && frac <= 1) {
        snprintf(eta, sizeof eta, "%.0f s", el * (1 - frac) / frac);
    }
    char line[200];
    if (final) {
        snprintf(line, sizeof line, "pitt: %u generations  %llu steps  best %.3f  mean %.3f  %.0f s",
                 (unsigned)p->gen, (unsigned long long)p->steps, p->best, p->mean, el);
    } else if (p->have) {
        snprintf(line, sizeof line,
                 "pitt: generation %u (%u/%u episodes)  %llu steps  best %.3f  mean %.3f  %.0f s  ETA %s",
                 (unsigned)p->gen + 1u, (unsigned)ep, (unsigned)p->per_gen,
                 (unsigned long long)p->steps, p->best, p->mean, el, eta);
    } else {
        snprintf(line, sizeof line, "pitt: generation 1 (%u/%u episodes)  %.0f s",
                 (unsigned)ep, (unsigned)p->per_gen, el);
    }
    pthread_mutex_unlock(&p->lock);
    fprintf(stderr, "\r%-110s", line);
    fflush(stderr);
}

static void *progress_thread(void *arg)
{
    progress_t *p = arg;
    for (;;) {
        pthread_mutex_lock(&p->lock);
        int done = p->done;
        pthread_mutex_unlock(&p->lock);
        if (done) {
            break;
        }
        print_progress(p, 0);
        struct timespec ts = {0, 250000000};
        nanosleep(&ts, NULL);
    }
    return NULL;
}

/* ---- the command ------------------------------------------------------------ */

enum { GO = -1 };

typedef struct {
    pitt_cli_t cli;
    const char *out, *world;
    char def_out[64];
    trainer_inputs_t in;
    pitt_run_t *run;
    buf_t lg;            /* the log's text so far */
    rb_file_t *result;
} pitt_cmd_t;

/* The output's and the world's names by default, and the run set up. */
static int set_up(pitt_cmd_t *s)
{
    const pitt_cli_t *c = &s->cli;
    char err[RB_ERR_MAX];
    s->out = c->out;
    if (s->out == NULL) {
        snprintf(s->def_out, sizeof s->def_out, "pitt-%s.fcl", learn_base_name((nav_base_t)c->base));
        s->out = s->def_out;
    }
    if (c->log != NULL && strcmp(c->log, s->out) == 0) {
        fprintf(stderr, "trainer pitt: --out and --log name the same file '%s'\n", s->out);
        return TRAINER_EXIT_USAGE;
    }
    s->world = c->world != NULL ? c->world : trainer_train_world((nav_base_t)c->base);
    if (trainer_load_world(s->world, NULL, &s->in, err, sizeof err) != 0 ||
        trainer_build_rules(c->init, (nav_base_t)c->base, 0, &s->in, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return TRAINER_EXIT_INPUT;
    }
    learn_def_t ep = learn_default_def((nav_base_t)c->base);
    s->run = pitt_new(&s->in.env, &ep, &c->d, (uint32_t)c->seed, (int)c->jobs, err, sizeof err);
    if (s->run == NULL) {
        fprintf(stderr, "%s\n", err);
        return TRAINER_EXIT_INPUT;
    }
    if (buf_add(&s->lg, "generation\tsteps\tbest_fitness\tmean_fitness\tbest_successes\n") != 0) {
        fprintf(stderr, "trainer pitt: out of memory\n");
        return TRAINER_EXIT_IO;
    }
    return GO;
}

/* A generation's row into the log (and the file, with --log): 0, or -1
 * reported. */
static int log_generation(pitt_cmd_t *s, const pitt_stats_t *st)
{
    char err[RB_ERR_MAX], row[160];
    snprintf(row, sizeof row, "%u\t%llu\t%.4f\t%.4f\t%u\n", (unsigned)st->generation,
             (unsigned long long)st->steps, st->best_fitness, st->mean_fitness,
             (unsigned)st->best.successes);
    if (buf_add(&s->lg, row) != 0) {
        fprintf(stderr, "trainer pitt: out of memory\n");
        return -1;
    }
    if (s->cli.log != NULL && rb_write_atomic(s->cli.log, emit_buf, &s->lg, err, sizeof err) != 0) {
        fprintf(stderr, "trainer pitt: %s\n", err);
        return -1;
    }
    return 0;
}

/* Generations until the budget, a signal or an error, with the progress
 * line on its thread. *io: a log row could not be written. */
static pitt_gen_t run_generations(pitt_cmd_t *s, int *io)
{
    const pitt_cli_t *c = &s->cli;
    pitt_budget_t budget = {c->steps, (uint32_t)c->gens};
    progress_t pg;
    memset(&pg, 0, sizeof pg);
    pg.run = s->run;
    pthread_mutex_init(&pg.lock, NULL);
    pg.max_steps = c->steps;
    pg.max_gen = (uint32_t)c->gens;
    pg.per_gen = c->d.population * c->d.episodes;
    pg.t0 = hio_now();
    pthread_t pth;
    int have_pth = !c->quiet && pthread_create(&pth, NULL, progress_thread, &pg) == 0;

    atomic_store(&pitt_stop, 0);
    trainer_catch_signals(on_signal);
    pitt_gen_t g;
    *io = 0;
    while ((g = pitt_generation(s->run, &budget, &pitt_stop)) == PITT_GEN_DONE) {
        const pitt_stats_t *st = pitt_stats(s->run);
        if (log_generation(s, st) != 0) {
            *io = 1;
            break;
        }
        pthread_mutex_lock(&pg.lock);
        pg.gen = st->generation;
        pg.steps = st->steps;
        pg.best = st->best_fitness;
        pg.mean = st->mean_fitness;
        pg.have = 1;
        pthread_mutex_unlock(&pg.lock);
    }
    trainer_release_signals();
    if (have_pth) {
        pthread_mutex_lock(&pg.lock);
        pg.done = 1;
        pthread_mutex_unlock(&pg.lock);
        pthread_join(pth, NULL);
        print_progress(&pg, 1);
        fputc('\n', stderr);
    }
    pthread_mutex_destroy(&pg.lock);
    return g;
}

/* The log and the rules written, the summary; the exit code. */
static int finish(pitt_cmd_t *s, pitt_gen_t g, int io)
{
    const pitt_cli_t *c = &s->cli;
    char err[RB_ERR_MAX];
    if (g == PITT_GEN_ERROR) {
        fprintf(stderr, "trainer pitt: %s\n", pitt_error(s->run));
        return TRAINER_EXIT_IO;
    }
    const pitt_stats_t *st = pitt_stats(s->run);
    if (c->log != NULL && !io && rb_write_atomic(c->log, emit_buf, &s->lg, err, sizeof err) != 0) {
        fprintf(stderr, "trainer pitt: %s\n", err);
        io = 1;
    }
    s->result = malloc(sizeof *s->result);
    if (s->result == NULL) {
        fprintf(stderr, "trainer pitt: out of memory\n");
        return TRAINER_EXIT_IO;
    }
    if (pitt_rules(s->run, s->result, err, sizeof err) != 0 ||
        rb_save_fcl(s->result, s->out, err, sizeof err) != 0) {
        fprintf(stderr, "trainer pitt: %s\n", err);
        io = 1;
    }
    const char *bn = learn_base_name((nav_base_t)c->base);
    if (st->generation == 0) {
        fprintf(stderr, "trainer pitt: no generation was evaluated%s; the rules written are a "
                        "random individual\n",
                g == PITT_GEN_BUDGET ? " within --steps" : "");
    }
    if (g == PITT_GEN_STOPPED || pitt_signalled) {
        fprintf(stderr, "trainer pitt: stopped %s (seed %llu) in generation %u after %llu "
                        "steps; saved the best of the last complete generation in %s\n",
                bn, c->seed, (unsigned)st->generation + 1u, (unsigned long long)st->steps, s->out);
        return io ? TRAINER_EXIT_IO : PITT_EXIT_SIGNAL;
    }
    printf("pitt %s in %s (seed %llu): %u generations of %u x %u episodes, %llu steps; best of "
           "the last: fitness %.4f, %u/%u %s, %u collisions\n",
           bn, s->in.env.world_spec, c->seed, (unsigned)st->generation, (unsigned)c->d.population,
           (unsigned)c->d.episodes, (unsigned long long)st->steps, st->best_fitness,
           (unsigned)st->best.successes, (unsigned)c->d.episodes,
           c->base == NAV_BG ? "reached the goal" : "ran their time without a collision",
           (unsigned)st->best.collisions);
    if (!io) {
        printf("wrote %s (%s learned; the other bases from %s)%s%s\n", s->out, bn,
               s->in.env.rules_spec, c->log != NULL ? " and " : "", c->log != NULL ? c->log : "");
    }
    return io ? TRAINER_EXIT_IO : TRAINER_EXIT_OK;
}

int trainer_pitt(int argc, char **argv)
{
    pitt_cmd_t s;
    memset(&s, 0, sizeof s);
    int rc = cli_parse(&s.cli, argc, argv);
    if (rc != GO) {
        return rc;
    }
    trainer_inputs_init(&s.in);
    rc = set_up(&s);
    if (rc == GO) {
        int io;
        pitt_gen_t g = run_generations(&s, &io);
        rc = finish(&s, g, io);
    }
    free(s.lg.text);
    free(s.result);
    pitt_free(s.run);
    trainer_inputs_free(&s.in);
    return rc;
}
