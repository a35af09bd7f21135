/* trainer_pitt.c: `./trainer pitt`: a Pittsburgh-style GA over whole rule
 * bases (pitt.h, docs/pittsburgh.md). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "host/rules/rb_util.h"
#include "host/trainer/pitt.h"
#include "host/trainer/trainer.h"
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

static void pitt_usage(FILE *f)
{
    pitt_def_t d = pitt_default_def();
    fprintf(f,
        "usage: trainer pitt [options]\n"
        "\n"
        "Learns one rule base of the controller with a Pittsburgh-style genetic\n"
        "algorithm: every individual is a complete rule base (one consequent per\n"
        "antecedent), its fitness its mean reward over episodes in the simulator with\n"
        "the selector off (the learned base drives), on the episodes, reward and\n"
        "success definition of the classifier-system learner (trainer learn). Writes\n"
        "the controller: BG, BL and BR, the learned base replaced by the best\n"
        "individual of the last generation. See docs/pittsburgh.md.\n"
        "\n"
        "  --base BG|BL|BR          the rule base (BG); it picks the training world\n"
        "  --world FILE|NAME        training world (train-bg, train-bl, train-br by base)\n"
        "                           gen:A-B: every episode its own generated world gen-K,\n"
        "                           K drawn from A..B (docs/world-format.md)\n"
        "  --init FILE.fcl          the variables and the other bases from this file\n"
        "                           (default: the built-in expert rules); the population\n"
        "                           starts random whatever the file's block of the base\n"
        "  --seed S                 the run's seed (1)\n"
        "  --steps N                stop before a generation would pass N simulated\n"
        "                           control steps in all (every episode counted)\n"
        "  --generations G          stop after G generations (%u when neither is given)\n"
        "  --population P           individuals (%u)\n"
        "  --episodes-per-eval E    episodes per individual and generation, the same E\n"
        "                           starts for every individual (%u)\n"
        "  --fixed-starts           the same E starts in every generation (default: new\n"
        "                           starts every generation)\n"
        "  --elite N                the best N go on unchanged (%u)\n"
        "  --tournament K           tournament size (%u)\n"
        "  --p-crossover P          a child is a uniform crossover, per antecedent (%.2g)\n"
        "  --p-mutation P           per gene (term index) of a child (%.2g)\n"
        "  -o, --out FILE.fcl       the controller (pitt-BASE.fcl)\n"
        "  --log FILE.tsv           one row per generation: generation, steps,\n"
        "                           best_fitness, mean_fitness, best_successes\n"
        "  --jobs J                 evaluation threads (1); the result does not depend on it\n"
        "  --quiet                  no progress line on stderr\n"
        "  -h, --help\n"
        "\n"
        "Fitness: the mean episode reward (learn_reward, reward units); the best is\n"
        "ranked by successes first for BG, by reward first for BL/BR.\n"
        "SIGINT or SIGTERM stops the current generation and writes the best of the\n"
        "last complete one.\n"
        "Exit codes: 0 done; 1 bad input (rule file or world: file:line: message);\n"
        "2 bad command line; 3 a file could not be written; 5 stopped by a signal,\n"
        "files saved.\n",
        PITT_DEFAULT_GENERATIONS, (unsigned)d.population, (unsigned)d.episodes,
        (unsigned)d.elite, (unsigned)d.tournament, d.p_crossover / 65536.0,
        d.p_mutation / 65536.0);
}

#define PROG "trainer pitt"

static int bad_opt(const char *opt, const char *arg, const char *expected)
{
    return trainer_opt_bad(PROG, opt, arg, expected);
}

static int count(const char *opt, const char *arg, unsigned long long lo, unsigned long long hi,
                 unsigned long long *out)
{
    return trainer_opt_count(PROG, opt, arg, lo, hi, out);
}

static int prob(const char *opt, const char *arg, fx_q16_t *out)
{
    char *end;
    errno = 0;
    double v = strtod(arg, &end);
    if (arg[0] == '\0' || *end != '\0' || errno != 0 || !isfinite(v) || v < 0 || v > 1) {
        return bad_opt(opt, arg, "a probability from 0 to 1");
    }
    *out = (fx_q16_t)llround(v * 65536.0);
    return 0;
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

enum {
    O_STEPS = TRAINER_OPT_OWN, O_GENS, O_POP, O_EPISODES, O_FIXED, O_ELITE, O_TOURN, O_PX, O_PM
};

int trainer_pitt(int argc, char **argv)
{
    static const struct option opts[] = {
        TRAINER_OPTS_COMMON,
        {"steps", required_argument, NULL, O_STEPS},
        {"generations", required_argument, NULL, O_GENS},
        {"population", required_argument, NULL, O_POP},
        {"episodes-per-eval", required_argument, NULL, O_EPISODES},
        {"fixed-starts", no_argument, NULL, O_FIXED},
        {"elite", required_argument, NULL, O_ELITE},
        {"tournament", required_argument, NULL, O_TOURN},
        {"p-crossover", required_argument, NULL, O_PX},
        {"p-mutation", required_argument, NULL, O_PM},
        {NULL, 0, NULL, 0},
    };
    pitt_def_t d = pitt_default_def();
    trainer_common_t co = {.base = NAV_BG, .seed = 1, .jobs = 1, .jobs_max = 256};
    unsigned long long steps = 0, gens = 0, u = 0;
    int given_steps = 0, given_gens = 0;
    optind = 1;
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1) {
        const char *on = argv[optind - 1];
        c = c == 'o' ? TRAINER_OPT_OUT : c == 'h' ? TRAINER_OPT_HELP : c;
        int bad = trainer_opt_common(PROG, c, optarg, &co);
        if (bad != 0) {
            if (bad < 0) {
                return TRAINER_EXIT_USAGE;
            }
            continue;
        }
        switch (c) {
        case O_STEPS:
            bad = count("--steps", optarg, 1, UINT64_MAX / 2, &steps);
            given_steps = 1;
            break;
        case O_GENS:
            bad = count("--generations", optarg, 1, 100000000, &gens);
            given_gens = 1;
            break;
        case O_POP:
            bad = count("--population", optarg, 2, PITT_MAX_POPULATION, &u);
            d.population = (uint32_t)u;
            break;
        case O_EPISODES:
            bad = count("--episodes-per-eval", optarg, 1, PITT_MAX_EPISODES, &u);
            d.episodes = (uint32_t)u;
            break;
        case O_ELITE:
            bad = count("--elite", optarg, 0, PITT_MAX_POPULATION, &u);
            d.elite = (uint32_t)u;
            break;
        case O_TOURN:
            bad = count("--tournament", optarg, 1, PITT_MAX_POPULATION, &u);
            d.tournament = (uint32_t)u;
            break;
        case O_PX: bad = prob("--p-crossover", optarg, &d.p_crossover); break;
        case O_PM: bad = prob("--p-mutation", optarg, &d.p_mutation); break;
        case O_FIXED: d.fixed_starts = 1; break;
        case TRAINER_OPT_HELP: pitt_usage(stdout); return TRAINER_EXIT_OK;
        default:
            trainer_opt_unknown(PROG, c, on);
            return TRAINER_EXIT_USAGE;
        }
        if (bad) {
            return TRAINER_EXIT_USAGE;
        }
    }
    const int base = co.base, quiet = co.quiet;
    const unsigned long long seed = co.seed, jobs = co.jobs;
    const char *world_spec = co.world, *init = co.init, *out = co.out, *log = co.log;
    if (optind != argc) {
        trainer_opt_extra(PROG, argv[optind]);
        return TRAINER_EXIT_USAGE;
    }
    if (given_steps && given_gens) {
        fprintf(stderr, "trainer pitt: --steps and --generations are two budgets; give one\n");
        return TRAINER_EXIT_USAGE;
    }
    if (!given_steps && !given_gens) {
        gens = PITT_DEFAULT_GENERATIONS;
    }
    if (d.elite >= d.population) {
        fprintf(stderr, "trainer pitt: --elite %u: expected fewer than the population (%u)\n",
                (unsigned)d.elite, (unsigned)d.population);
        return TRAINER_EXIT_USAGE;
    }
    char def_out[64];
    if (out == NULL) {
        snprintf(def_out, sizeof def_out, "pitt-%s.fcl", learn_base_name((nav_base_t)base));
        out = def_out;
    }
    if (log != NULL && strcmp(log, out) == 0) {
        fprintf(stderr, "trainer pitt: --out and --log name the same file '%s'\n", out);
        return TRAINER_EXIT_USAGE;
    }
    if (world_spec == NULL) {
        world_spec = trainer_train_world((nav_base_t)base);
    }

    char err[RB_ERR_MAX];
    trainer_inputs_t in;
    trainer_inputs_init(&in);
    int rc = TRAINER_EXIT_OK;
    pitt_run_t *run = NULL;
    rb_file_t *result = NULL;
    buf_t lg = {0};
    if (trainer_load_world(world_spec, NULL, &in, err, sizeof err) != 0 ||
        trainer_build_rules(init, (nav_base_t)base, 0, &in, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        rc = TRAINER_EXIT_INPUT;
        goto done;
    }
    learn_def_t ep = learn_default_def((nav_base_t)base);
    run = pitt_new(&in.env, &ep, &d, (uint32_t)seed, (int)jobs, err, sizeof err);
    if (run == NULL) {
        fprintf(stderr, "%s\n", err);
        rc = TRAINER_EXIT_INPUT;
        goto done;
    }
    if (buf_add(&lg, "generation\tsteps\tbest_fitness\tmean_fitness\tbest_successes\n") != 0) {
        fprintf(stderr, "trainer pitt: out of memory\n");
        rc = TRAINER_EXIT_IO;
        goto done;
    }

    pitt_budget_t budget = {steps, (uint32_t)gens};
    progress_t pg;
    memset(&pg, 0, sizeof pg);
    pg.run = run;
    pthread_mutex_init(&pg.lock, NULL);
    pg.max_steps = steps;
    pg.max_gen = (uint32_t)gens;
    pg.per_gen = d.population * d.episodes;
    pg.t0 = hio_now();
    pthread_t pth;
    int have_pth = !quiet && pthread_create(&pth, NULL, progress_thread, &pg) == 0;

    atomic_store(&pitt_stop, 0);
    trainer_catch_signals(on_signal);
    pitt_gen_t g;
    int io = 0;
    while ((g = pitt_generation(run, &budget, &pitt_stop)) == PITT_GEN_DONE) {
        const pitt_stats_t *st = pitt_stats(run);
        char row[160];
        snprintf(row, sizeof row, "%u\t%llu\t%.4f\t%.4f\t%u\n", (unsigned)st->generation,
                 (unsigned long long)st->steps, st->best_fitness, st->mean_fitness,
                 (unsigned)st->best.successes);
        if (buf_add(&lg, row) != 0) {
            fprintf(stderr, "trainer pitt: out of memory\n");
            io = 1;
            break;
        }
        if (log != NULL && rb_write_atomic(log, emit_buf, &lg, err, sizeof err) != 0) {
            fprintf(stderr, "trainer pitt: %s\n", err);
            io = 1;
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
    if (g == PITT_GEN_ERROR) {
        fprintf(stderr, "trainer pitt: %s\n", pitt_error(run));
        rc = TRAINER_EXIT_IO;
        goto done;
    }
    const pitt_stats_t *st = pitt_stats(run);
    if (log != NULL && !io && rb_write_atomic(log, emit_buf, &lg, err, sizeof err) != 0) {
        fprintf(stderr, "trainer pitt: %s\n", err);
        io = 1;
    }
    result = malloc(sizeof *result);
    if (result == NULL) {
        fprintf(stderr, "trainer pitt: out of memory\n");
        rc = TRAINER_EXIT_IO;
        goto done;
    }
    if (pitt_rules(run, result, err, sizeof err) != 0 ||
        rb_save_fcl(result, out, err, sizeof err) != 0) {
        fprintf(stderr, "trainer pitt: %s\n", err);
        io = 1;
    }
    const char *bn = learn_base_name((nav_base_t)base);
    if (st->generation == 0) {
        fprintf(stderr, "trainer pitt: no generation was evaluated%s; the rules written are a "
                        "random individual\n",
                g == PITT_GEN_BUDGET ? " within --steps" : "");
    }
    if (g == PITT_GEN_STOPPED || pitt_signalled) {
        fprintf(stderr, "trainer pitt: stopped %s (seed %llu) in generation %u after %llu "
                        "steps; saved the best of the last complete generation in %s\n",
                bn, seed, (unsigned)st->generation + 1u, (unsigned long long)st->steps, out);
        rc = io ? TRAINER_EXIT_IO : PITT_EXIT_SIGNAL;
        goto done;
    }
    printf("pitt %s in %s (seed %llu): %u generations of %u x %u episodes, %llu steps; best of "
           "the last: fitness %.4f, %u/%u %s, %u collisions\n",
           bn, in.env.world_spec, seed, (unsigned)st->generation, (unsigned)d.population,
           (unsigned)d.episodes, (unsigned long long)st->steps, st->best_fitness,
           (unsigned)st->best.successes, (unsigned)d.episodes,
           base == NAV_BG ? "reached the goal" : "ran their time without a collision",
           (unsigned)st->best.collisions);
    if (!io) {
        printf("wrote %s (%s learned; the other bases from %s)%s%s\n", out, bn, in.env.rules_spec,
               log != NULL ? " and " : "", log != NULL ? log : "");
    }
    rc = io ? TRAINER_EXIT_IO : TRAINER_EXIT_OK;

done:
    free(lg.text);
    free(result);
    pitt_free(run);
    trainer_inputs_free(&in);
    return rc;
}
