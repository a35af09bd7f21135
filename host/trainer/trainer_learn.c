/* trainer_learn.c: `./trainer [learn]`: learning a rule base with the
 * classifier system in the simulator (learn.h, learn_par.h,
 * docs/trainer.md). */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host/rules/rb_util.h"
#include "host/trainer/learn.h"
#include "host/trainer/learn_par.h"
#include "host/trainer/learn_pop.h"
#include "host/trainer/learn_suite.h"
#include "host/trainer/learn_vote.h"
#include "host/trainer/trainer.h"
#include "host/trainer/trainer_opts.h"

enum { TRAINER_EXIT_SIGNAL = 5 };

static volatile sig_atomic_t learn_signalled;

static void on_signal(int sig)
{
    (void)sig;
    learn_signalled = 1;
}

static void learn_usage(FILE *f)
{
    fprintf(f,
        "usage: trainer [learn] [options]\n"
        "\n"
        "Learns one rule base of the controller with the genetic classifier system, in\n"
        "episodes in the simulator with the behaviour selector off (the learned base\n"
        "drives); writes the controller (BG, BL and BR: the learned base replaced, the\n"
        "others from --init's file or the expert rules) and the whole population, then\n"
        "compares the controller (selector on) with the expert rules on a sample of\n"
        "the benchmark suite's validation split. Progress is one line on stderr. See\n"
        "docs/trainer.md.\n"
        "\n"
        "What to learn:\n"
        "  --base BG|BL|BR        the rule base (BG); it picks the training world\n"
        "  --world FILE|NAME      training world (BG: the suite nav's train split, as\n"
        "                         --suite nav; BL: train-bl; BR: train-br)\n"
        "                         gen:A-B: every episode its own generated world gen-K,\n"
        "                         K drawn from A..B (docs/world-format.md);\n"
        "                         suite:FAMILY,...: every episode a train world of one of\n"
        "                         those suite families (docs/suite.md; in a world of\n"
        "                         several robots the others drive with the same rules)\n"
        "  --suite NAME|FILE      learn on the suite's train split: --world suite: with its\n"
        "                         families that exercise the base (BG: doors, posts,\n"
        "                         clutter, clutter-lm, traps; BL, BR: walls, corridors,\n"
        "                         doors, traps)\n"
        "  --self-play            with --suite: its multi-robot families too (head-on,\n"
        "                         junction, swap, overtake), the other robots driving\n"
        "                         with the same rules\n"
        "  --robot NAME           the world's robot that learns (the first)\n"
        "  --init FILE.fcl        start from this file's block of the base; its other\n"
        "                         blocks go into the output (default: random messages,\n"
        "                         the built-in expert rules for the other bases)\n"
        "  --scratch              with --init: random messages all the same (the file\n"
        "                         gives the variables and the other bases only)\n"
        "  --population FILE.pop  resume a saved run exactly where it stopped (the file\n"
        "                         holds every setting; --init names its rule file if moved)\n"
        "  --episodes N           episodes (BG 3000, BL/BR 1000); with --population the\n"
        "                         new total\n"
        "  --seed S               the run's seed (1)\n"
        "  --time-limit S         simulated seconds per episode (BG 120, BL/BR 90)\n"
        "  --jitter M,DEG         start within M metres and +-DEG degrees of the world's\n"
        "                         start pose, drawn per episode from the seed (BG 0.5,90;\n"
        "                         BL/BR 0.5,20)\n"
        "  --check-every N        every N episodes, run the rules as they would be written\n"
        "                         on fixed starts, without learning (BG 100, BL/BR 50; 0 off)\n"
        "  --check-episodes N     that many starts (10); --check val: seeds a world;\n"
        "                         --check suite: worlds of each family\n"
        "  --check train|val|suite  check the base alone on the training world (train),\n"
        "                         or the whole controller, selector on, on the built-in\n"
        "                         validation worlds val-doors, val-posts, val-trap,\n"
        "                         val-bend (val), or on the suite's validation split\n"
        "                         (suite: the families that exercise the base, the\n"
        "                         worlds after the 5 the closing comparison runs on);\n"
        "                         BG suite, BL and BR train\n"
        "  --keep-last            write the last rules, not the best checked\n"
        "\n"
        "Reward (lcs_reward, docs/lcs.md; shaping: docs/trainer.md):\n"
        "  --speed-weight W       + W * v (m/s) per step (0)\n"
        "  --shaping none|shaped|centred  the trainer's reward shaping (shaped)\n"
        "  --no-shaping           the same as --shaping none: lcs_reward alone\n"
        "  --danger M             shaping: the danger zone, M metres ahead, M/2 beside (0.8)\n"
        "  --wall-band NEAR,FAR   BL/BR: the followed wall's band, metres (0.7,1.0)\n"
        "  --min-progress M       progress that counts per step, metres (0.001)\n"
        "  --forward-min V        BL/BR: moving forward, m/s (0.1)\n"
        "\n"
        "Classifier system (docs/lcs.md):\n"
        "  --learner paper|td     paper: the paper's system, the defaults below (paper);\n"
        "                         td: strength as an action value: the bucket brigade as\n"
        "                         TD(0) with f_bid 0.1, every message in every niche\n"
        "                         (k 15), the optimistic initial strength 1/(f_bid (1 -\n"
        "                         discount)), no life tax, the GA only after collisions,\n"
        "                         BG 4000 and BL/BR 5000 episodes; options change either\n"
        "  -k, --per-antecedent K classifiers per antecedent (3)\n"
        "  --seed-copies N        of them, seeded from --init's rule (3)\n"
        "  --initial-strength S   (10)\n"
        "  --f-bid F              investment factor (0.0001)\n"
        "  --sigma S              bid noise as in the paper, B = f_bid S + N(0, sigma)\n"
        "                         (0.00005 = f_bid x 0.5)\n"
        "  --bid-noise N          the same in strength units, sigma / f_bid (0.5)\n"
        "  --life-tax T           per step (0.0003)\n"
        "  --payment match_set|none|bucket  where the winner's bid goes (match_set):\n"
        "                         its match set, nobody, or the previous step's winners\n"
        "                         (the bucket brigade)\n"
        "  --discount G           bucket: the part of a bid the previous winners get (0.9)\n"
        "  --n-gen N              GA every N steps; 0: only on collisions/no progress (10)\n"
        "  --offspring N          per GA run (2)\n"
        "  --p-crossover P        (0.5)\n"
        "  --p-mutation P         (0.1)\n"
        "  --p-mutation-raised P  after a collision or no progress (0.3)\n"
        "  --replace niche|global (niche)\n"
        "  --no-ga-after-collision\n"
        "  --no-progress N        BG: GA (raised) after N steps without progress; 0 off (300)\n"
        "  --progress-margin M    metres that count as progress (0.05)\n"
        "\n"
        "Runs and output:\n"
        "  --runs N               N independent runs, seeds S, S+1, ...; the best by the\n"
        "                         evaluation (by the checks without one, or with --check\n"
        "                         val) is written (1)\n"
        "  --combine best|vote    what --runs writes: the best run (best), or for every\n"
        "                         antecedent the medoid of the runs' messages (vote;\n"
        "                         trainer vote --help); the population is the best run's\n"
        "  --jobs J               runs at a time, one thread each (the cores)\n"
        "  --keep-runs            also write every run's files as OUT-sSEED.fcl/.pop\n"
        "  -o, --out FILE.fcl     the controller (learned-BASE.fcl)\n"
        "  --pop FILE             the population (OUT with .pop for .fcl)\n"
        "  --eval-seeds N         simulations per world in the evaluation, on the first 5\n"
        "                         validation worlds of each suite family (3; 0: none)\n"
        "  --save-every N         also save both files every N episodes (0: at the end)\n"
        "  --log FILE             a learning log, one tab-separated row per episode:\n"
        "                         episode steps reward success collision mean_strength\n"
        "                         (FILE.tmp while learning, FILE at the end or on a\n"
        "                         signal; with --runs, FILE.SEED for each run)\n"
        "  --stop-after N         stop after N steps in all, as on a signal\n"
        "  --quiet                no progress line\n"
        "  -h, --help\n"
        "\n"
        "SIGINT or SIGTERM stops after the current step and saves the rules and the\n"
        "population learned so far (with --runs, every started run as OUT-sSEED.*).\n"
        "Exit codes: 0 done; 1 bad input (rule, world or population file: file:line:\n"
        "message); 2 bad command line; 3 a file could not be written (an old file is\n"
        "left in place); 5 stopped by a signal or --stop-after, files saved.\n");
}

/* ---- option values ------------------------------------------------------ */

#define PROG "trainer"

static int bad_opt(const char *opt, const char *arg, const char *expected)
{
    return trainer_opt_bad(PROG, opt, arg, expected);
}

static int num(const char *opt, const char *arg, double lo, double hi, double *out)
{
    return trainer_opt_num(PROG, opt, arg, lo, hi, out);
}

static int count(const char *opt, const char *arg, unsigned long long lo, unsigned long long hi,
                 unsigned long long *out)
{
    return trainer_opt_count(PROG, opt, arg, lo, hi, out);
}

static int q16_opt(const char *opt, const char *arg, double lo, double hi, fx_q16_t *out)
{
    double v;
    if (num(opt, arg, lo, hi, &v) != 0) {
        return -1;
    }
    return rb_q16_from_double(v, out) == 0 ? 0 : bad_opt(opt, arg, "a smaller number");
}

static int pair(const char *opt, const char *arg, double lo, double hi, double *a, double *b)
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", arg);
    char *comma = strchr(buf, ',');
    if (comma == NULL) {
        return bad_opt(opt, arg, "two numbers A,B");
    }
    *comma = '\0';
    if (num(opt, buf, lo, hi, a) != 0 || num(opt, comma + 1, lo, hi, b) != 0) {
        return -1;
    }
    return 0;
}

static lcs_rate_t rate_of(double x)
{
    return (lcs_rate_t)llround(x * (double)LCS_RATE_ONE);
}

/* A path that the population file can hold on one line. */
static int recordable(const char *opt, const char *path)
{
    for (const char *p = path; *p != '\0'; p++) {
        if (*p == '#' || *p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') {
            fprintf(stderr, "trainer: %s '%s': a path with spaces or '#' cannot be recorded in the "
                            "population file; expected a plainer path\n", opt, path);
            return -1;
        }
    }
    if (strlen(path) >= LEARN_SPEC_MAX) {
        fprintf(stderr, "trainer: %s: path too long\n", opt);
        return -1;
    }
    return 0;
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

/* --suite NAME|FILE: the spec of its families that exercise base into out;
 * 0, or -1 after a message (a bad suite, --world given as well). */
static int suite_world_spec(const char *arg, const char *world, nav_base_t base, int self_play,
                            char *out, size_t len)
{
    char err[256];
    suite_def s;
    if (world != NULL) {
        fprintf(stderr, "trainer: --suite and --world both say where to learn; give one\n");
        return -1;
    }
    if (suite_load_arg(&s, arg, err, sizeof err) != 0 ||
        learn_suite_spec(base, &s, self_play, out, len, err, sizeof err) != 0) {
        fprintf(stderr, "trainer: --suite %s: %s\n", arg, err);
        return -1;
    }
    return 0;
}

/* ---- the command ---------------------------------------------------------- */

enum {
    O_BASE = TRAINER_OPT_BASE, O_WORLD = TRAINER_OPT_WORLD, O_SEED = TRAINER_OPT_SEED,
    O_INIT = TRAINER_OPT_INIT, O_OUT = TRAINER_OPT_OUT, O_LOG = TRAINER_OPT_LOG,
    O_JOBS = TRAINER_OPT_JOBS, O_QUIET = TRAINER_OPT_QUIET, O_HELP = TRAINER_OPT_HELP,
    O_ROBOT = TRAINER_OPT_OWN, O_SCRATCH, O_POP_IN, O_EPISODES, O_TIME, O_JITTER, O_SPEED,
    O_NO_SHAPING, O_DANGER, O_BAND, O_MIN_PROGRESS, O_FORWARD, O_K, O_SEED_COPIES, O_S0, O_FBID,
    O_SIGMA, O_NOISE, O_TAX, O_PAYMENT, O_NGEN, O_OFFSPRING, O_PX, O_PM, O_PMR, O_REPLACE,
    O_NO_GA_COLL, O_NO_PROGRESS, O_MARGIN, O_RUNS, O_KEEP, O_POP_OUT, O_EVAL_SEEDS,
    O_SAVE_EVERY, O_STOP_AFTER, O_CHECK_EVERY, O_CHECK_EPISODES, O_CHECK, O_KEEP_LAST, O_SHAPING,
    O_DISCOUNT, O_LEARNER, O_COMBINE, O_SUITE, O_SELF_PLAY, O_LAST
};

int trainer_learn(int argc, char **argv)
{
    static const struct option opts[] = {
        TRAINER_OPTS_COMMON,
        {"robot", required_argument, NULL, O_ROBOT},
        {"scratch", no_argument, NULL, O_SCRATCH},
        {"population", required_argument, NULL, O_POP_IN},
        {"episodes", required_argument, NULL, O_EPISODES},
        {"time-limit", required_argument, NULL, O_TIME},
        {"jitter", required_argument, NULL, O_JITTER},
        {"speed-weight", required_argument, NULL, O_SPEED},
        {"no-shaping", no_argument, NULL, O_NO_SHAPING},
        {"danger", required_argument, NULL, O_DANGER},
        {"wall-band", required_argument, NULL, O_BAND},
        {"min-progress", required_argument, NULL, O_MIN_PROGRESS},
        {"forward-min", required_argument, NULL, O_FORWARD},
        {"per-antecedent", required_argument, NULL, O_K},
        {"seed-copies", required_argument, NULL, O_SEED_COPIES},
        {"initial-strength", required_argument, NULL, O_S0},
        {"f-bid", required_argument, NULL, O_FBID},
        {"sigma", required_argument, NULL, O_SIGMA},
        {"bid-noise", required_argument, NULL, O_NOISE},
        {"life-tax", required_argument, NULL, O_TAX},
        {"payment", required_argument, NULL, O_PAYMENT},
        {"n-gen", required_argument, NULL, O_NGEN},
        {"offspring", required_argument, NULL, O_OFFSPRING},
        {"p-crossover", required_argument, NULL, O_PX},
        {"p-mutation", required_argument, NULL, O_PM},
        {"p-mutation-raised", required_argument, NULL, O_PMR},
        {"replace", required_argument, NULL, O_REPLACE},
        {"no-ga-after-collision", no_argument, NULL, O_NO_GA_COLL},
        {"no-progress", required_argument, NULL, O_NO_PROGRESS},
        {"progress-margin", required_argument, NULL, O_MARGIN},
        {"runs", required_argument, NULL, O_RUNS},
        {"keep-runs", no_argument, NULL, O_KEEP},
        {"pop", required_argument, NULL, O_POP_OUT},
        {"eval-seeds", required_argument, NULL, O_EVAL_SEEDS},
        {"suite", required_argument, NULL, O_SUITE},
        {"self-play", no_argument, NULL, O_SELF_PLAY},
        {"save-every", required_argument, NULL, O_SAVE_EVERY},
        {"stop-after", required_argument, NULL, O_STOP_AFTER},
        {"check-every", required_argument, NULL, O_CHECK_EVERY},
        {"check-episodes", required_argument, NULL, O_CHECK_EPISODES},
        {"check", required_argument, NULL, O_CHECK},
        {"keep-last", no_argument, NULL, O_KEEP_LAST},
        {"shaping", required_argument, NULL, O_SHAPING},
        {"discount", required_argument, NULL, O_DISCOUNT},
        {"learner", required_argument, NULL, O_LEARNER},
        {"combine", required_argument, NULL, O_COMBINE},
        {NULL, 0, NULL, 0},
    };
    /* Options that only a new run takes (a resumed one has them in its file). */
    static const int run_setting[] = {O_BASE, O_WORLD, O_ROBOT, O_SCRATCH, O_SEED, O_TIME, O_JITTER,
                                      O_SPEED, O_NO_SHAPING, O_DANGER, O_BAND, O_MIN_PROGRESS,
                                      O_FORWARD, O_K, O_SEED_COPIES, O_S0, O_FBID, O_SIGMA,
                                      O_NOISE, O_TAX, O_PAYMENT, O_NGEN, O_OFFSPRING, O_PX, O_PM,
                                      O_PMR, O_REPLACE, O_NO_GA_COLL, O_NO_PROGRESS, O_MARGIN,
                                      O_RUNS, O_KEEP, O_CHECK_EVERY, O_CHECK_EPISODES,
                                      O_CHECK, O_KEEP_LAST, O_SHAPING, O_DISCOUNT,
                                      O_LEARNER, O_COMBINE};
    int given[O_LAST] = {0};
    /* First pass: the base and the learner, because the defaults depend on
     * them. getopt_long with the same table, so that they are recognised
     * however the second pass will recognise them (an abbreviation such as
     * --bas included). */
    int base = NAV_BG, td = 0;
    optind = 1;
    opterr = 0;
    for (int c1; (c1 = getopt_long(argc, argv, ":k:o:h", opts, NULL)) != -1;) {
        if (c1 == O_BASE) {
            base = learn_base_of(optarg);
            if (base < 0) {
                fprintf(stderr, "trainer: --base '%s': expected BG, BL or BR\n", optarg);
                return TRAINER_EXIT_USAGE;
            }
        } else if (c1 == O_LEARNER) {
            if (strcmp(optarg, "paper") != 0 && strcmp(optarg, "td") != 0) {
                fprintf(stderr, "trainer: --learner '%s': expected paper or td\n", optarg);
                return TRAINER_EXIT_USAGE;
            }
            td = optarg[0] == 't';
        }
    }
    learn_def_t d = learn_default_def((nav_base_t)base);
    if (base == NAV_BG) {
        d.check = LEARN_CHECK_SUITE; /* docs/trainer.md: chosen on validation, seeds 1-6 */
    }
    if (td) {
        learn_def_td(&d); /* the options below change it further */
    }
    /* --jobs: 0, the cores, when not given. --base is the first pass's. */
    trainer_common_t co = {.base = base, .seed = 1, .jobs = 0, .jobs_max = 1024};
    const char *robot = NULL, *pop_in = NULL, *pop_out = NULL, *suite_arg = NULL;
    unsigned long long u = 0, runs = 1, eval_seeds = 3, save_every = 0;
    unsigned long long stop_after = 0;
    double x = 0, y = 0, sigma = -1;
    int keep = 0, scratch = 0, vote = 0;
    optind = 1;
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":k:o:h", opts, NULL)) != -1) {
        int bad = 0;
        const char *on = argv[optind - 1];
        if (c == 'k') {
            c = O_K;
        } else if (c == 'o') {
            c = O_OUT;
        } else if (c == 'h') {
            c = O_HELP;
        }
        if (c > 0 && c < O_LAST) {
            given[c] = 1;
        }
        bad = trainer_opt_common(PROG, c, optarg, &co);
        if (bad != 0) {
            if (bad < 0) {
                return TRAINER_EXIT_USAGE;
            }
            continue;
        }
        switch (c) {
        case O_ROBOT: robot = optarg; break;
        case O_SCRATCH: scratch = 1; break;
        case O_POP_IN: pop_in = optarg; break;
        case O_EPISODES:
            bad = count("--episodes", optarg, 0, LEARN_MAX_EPISODES, &u);
            d.episodes = (uint32_t)u;
            break;
        case O_TIME: bad = num("--time-limit", optarg, 0.1, 1e6, &d.time_limit); break;
        case O_JITTER:
            bad = pair("--jitter", optarg, 0, 1e4, &x, &y);
            if (!bad && y > 180) {
                bad = bad_opt("--jitter", optarg, "degrees up to 180");
            }
            d.jitter_m = x;
            d.jitter_deg = y;
            break;
        case O_SPEED: bad = q16_opt("--speed-weight", optarg, -100, 100, &d.reward.speed_weight); break;
        case O_NO_SHAPING: d.shaping = 0; break;
        case O_SHAPING:
            if (strcmp(optarg, "none") == 0) {
                d.shaping = 0;
            } else if (strcmp(optarg, "shaped") == 0) {
                d.shaping = 1;
            } else if (strcmp(optarg, "centred") == 0) {
                d.shaping = 2;
            } else {
                bad = bad_opt("--shaping", optarg, "none, shaped or centred");
            }
            break;
        case O_CHECK_EVERY:
            bad = count("--check-every", optarg, 0, LEARN_MAX_EPISODES, &u);
            d.check_every = (uint32_t)u;
            break;
        case O_CHECK_EPISODES:
            bad = count("--check-episodes", optarg, 0, 10000, &u);
            d.check_episodes = (uint32_t)u;
            break;
        case O_CHECK:
            bad = 1;
            for (int k = LEARN_CHECK_TRAIN; k <= LEARN_CHECK_SUITE && bad; k++) {
                if (strcmp(optarg, learn_check_name((learn_check_t)k)) == 0) {
                    d.check = (learn_check_t)k;
                    bad = 0;
                }
            }
            bad = bad ? bad_opt("--check", optarg, "train, val or suite") : 0;
            break;
        case O_KEEP_LAST: d.keep_best = 0; break;
        case O_DANGER: bad = q16_opt("--danger", optarg, 0, 100, &d.danger_m); break;
        case O_BAND:
            bad = pair("--wall-band", optarg, 0, 100, &x, &y);
            if (!bad && x > y) {
                bad = bad_opt("--wall-band", optarg, "NEAR <= FAR");
            }
            if (!bad) {
                (void)rb_q16_from_double(x, &d.reward.wall_near_m);
                (void)rb_q16_from_double(y, &d.reward.wall_far_m);
            }
            break;
        case O_MIN_PROGRESS: bad = q16_opt("--min-progress", optarg, 0, 100, &d.reward.min_progress_m); break;
        case O_FORWARD: bad = q16_opt("--forward-min", optarg, -100, 100, &d.reward.forward_min); break;
        case O_K:
            bad = count("--per-antecedent", optarg, 1, 64, &u);
            d.lcs.per_antecedent = (uint16_t)u;
            break;
        case O_SEED_COPIES:
            bad = count("--seed-copies", optarg, 0, 64, &u);
            d.lcs.seed_copies = (uint16_t)u;
            break;
        case O_S0: bad = q16_opt("--initial-strength", optarg, 0.0001, 16384, &d.lcs.initial_strength); break;
        case O_FBID:
            bad = num("--f-bid", optarg, 1e-9, 1, &x);
            d.lcs.f_bid = rate_of(x);
            if (!bad && d.lcs.f_bid == 0) {
                bad = bad_opt("--f-bid", optarg, "a rate of at least 1e-9");
            }
            break;
        case O_SIGMA: bad = num("--sigma", optarg, 0, 1024, &sigma); break;
        case O_NOISE: bad = q16_opt("--bid-noise", optarg, 0, 1024, &d.lcs.bid_noise); break;
        case O_TAX:
            bad = num("--life-tax", optarg, 0, 0.999999, &x);
            d.lcs.life_tax = rate_of(x);
            break;
        case O_PAYMENT:
            if (strcmp(optarg, "match_set") == 0) {
                d.lcs.payment = LCS_PAY_MATCH_SET;
            } else if (strcmp(optarg, "none") == 0) {
                d.lcs.payment = LCS_PAY_NONE;
            } else if (strcmp(optarg, "bucket") == 0) {
                d.lcs.payment = LCS_PAY_BUCKET;
            } else {
                bad = bad_opt("--payment", optarg, "match_set, none or bucket");
            }
            break;
        case O_DISCOUNT: bad = q16_opt("--discount", optarg, 0, 1, &d.lcs.discount); break;
        case O_NGEN:
            bad = count("--n-gen", optarg, 0, UINT32_MAX, &u);
            d.lcs.n_gen = (uint32_t)u;
            break;
        case O_OFFSPRING:
            bad = count("--offspring", optarg, 1, LCS_MAX_OFFSPRING, &u);
            d.lcs.ga_offspring = (uint16_t)u;
            break;
        case O_PX: bad = q16_opt("--p-crossover", optarg, 0, 1, &d.lcs.p_crossover); break;
        case O_PM: bad = q16_opt("--p-mutation", optarg, 0, 1, &d.lcs.p_mutation); break;
        case O_PMR: bad = q16_opt("--p-mutation-raised", optarg, 0, 1, &d.lcs.p_mutation_raised); break;
        case O_REPLACE:
            if (strcmp(optarg, "niche") == 0) {
                d.lcs.replace = LCS_REPLACE_NICHE;
            } else if (strcmp(optarg, "global") == 0) {
                d.lcs.replace = LCS_REPLACE_GLOBAL;
            } else {
                bad = bad_opt("--replace", optarg, "niche or global");
            }
            break;
        case O_NO_GA_COLL: d.lcs.ga_after_collision = 0; break;
        case O_NO_PROGRESS:
            bad = count("--no-progress", optarg, 0, UINT32_MAX, &u);
            d.lcs.no_progress_steps = (uint32_t)u;
            break;
        case O_MARGIN: bad = q16_opt("--progress-margin", optarg, 0, 100, &d.lcs.progress_margin_m); break;
        case O_RUNS: bad = count("--runs", optarg, 1, 10000, &runs); break;
        case O_KEEP: keep = 1; break;
        case O_POP_OUT: pop_out = optarg; break;
        case O_EVAL_SEEDS: bad = count("--eval-seeds", optarg, 0, 1000, &eval_seeds); break;
        case O_SUITE: suite_arg = optarg; break;
        case O_SELF_PLAY: break; /* given[] holds it */
        case O_SAVE_EVERY: bad = count("--save-every", optarg, 0, LEARN_MAX_EPISODES, &save_every); break;
        case O_STOP_AFTER: {
            char *end;
            errno = 0;
            stop_after = strtoull(optarg, &end, 10);
            if (optarg[0] < '0' || optarg[0] > '9' || *end != '\0' || errno != 0 || stop_after == 0) {
                bad = bad_opt("--stop-after", optarg, "a number of steps from 1");
            }
            break;
        }
        case O_LEARNER: break; /* the first pass's */
        case O_COMBINE:
            if (strcmp(optarg, "best") != 0 && strcmp(optarg, "vote") != 0) {
                fprintf(stderr, "trainer: --combine '%s': expected best or vote\n", optarg);
                return TRAINER_EXIT_USAGE;
            }
            vote = optarg[0] == 'v';
            break;
        case O_HELP: learn_usage(stdout); return TRAINER_EXIT_OK;
        default:
            trainer_opt_unknown(PROG, c, on);
            return TRAINER_EXIT_USAGE;
        }
        if (bad) {
            return TRAINER_EXIT_USAGE;
        }
    }
    if (optind != argc) {
        trainer_opt_extra(PROG, argv[optind]);
        return TRAINER_EXIT_USAGE;
    }
    if (td && !given[O_S0]) {
        d.lcs.initial_strength = learn_td_strength(&d); /* for the f_bid and discount given */
    }
    const char *world_spec = co.world, *init = co.init, *out = co.out, *log_path = co.log;
    unsigned long long seed = co.seed, jobs = co.jobs;
    const int quiet = co.quiet;
    if (sigma >= 0) {
        if (given[O_NOISE]) {
            fprintf(stderr, "trainer: --sigma and --bid-noise say the same thing; give one\n");
            return TRAINER_EXIT_USAGE;
        }
        double bn = sigma / ((double)d.lcs.f_bid / LCS_RATE_ONE);
        if (bn > 1024 || rb_q16_from_double(bn, &d.lcs.bid_noise) != 0) {
            fprintf(stderr, "trainer: --sigma %g: sigma / f_bid is %g, expected at most 1024\n",
                    sigma, bn);
            return TRAINER_EXIT_USAGE;
        }
    }
    if (pop_in != NULL) {
        for (size_t i = 0; i < sizeof run_setting / sizeof run_setting[0]; i++) {
            if (given[run_setting[i]]) {
                const char *name = "?";
                for (int k = 0; opts[k].name != NULL; k++) {
                    if (opts[k].val == run_setting[i]) {
                        name = opts[k].name;
                    }
                }
                fprintf(stderr, "trainer: --%s with --population: the population file holds the "
                                "run's settings; expected only --episodes, --init, --out, --pop, "
                                "--eval-seeds, --save-every, --stop-after, --jobs, --log, "
                                "--quiet\n",
                        name);
                return TRAINER_EXIT_USAGE;
            }
        }
    }
    if (d.lcs.per_antecedent != LEARN_K_MESSAGES && d.lcs.seed_copies > d.lcs.per_antecedent) {
        if (given[O_SEED_COPIES]) {
            fprintf(stderr, "trainer: --seed-copies %u: expected at most k = %u\n",
                    (unsigned)d.lcs.seed_copies, (unsigned)d.lcs.per_antecedent);
            return TRAINER_EXIT_USAGE;
        }
        d.lcs.seed_copies = d.lcs.per_antecedent;
    }
    if (scratch && init == NULL) {
        fprintf(stderr, "trainer: --scratch goes with --init (without it the start is random anyway)\n");
        return TRAINER_EXIT_USAGE;
    }
    if (keep && runs == 1) {
        fprintf(stderr, "trainer: --keep-runs goes with --runs N (N > 1)\n");
        return TRAINER_EXIT_USAGE;
    }
    if (vote && runs == 1) {
        fprintf(stderr, "trainer: --combine vote goes with --runs N (N > 1)\n");
        return TRAINER_EXIT_USAGE;
    }
    if (runs > LEARN_VOTE_MAX_FILES && vote) {
        fprintf(stderr, "trainer: --combine vote with --runs %llu: expected at most %d runs\n",
                runs, LEARN_VOTE_MAX_FILES);
        return TRAINER_EXIT_USAGE;
    }
    if (seed + runs - 1 > UINT32_MAX) {
        fprintf(stderr, "trainer: --seed %llu with --runs %llu: the seeds pass %u\n", seed, runs,
                UINT32_MAX);
        return TRAINER_EXIT_USAGE;
    }
    if (base == NAV_BG && suite_arg == NULL && world_spec == NULL && pop_in == NULL) {
        suite_arg = "nav"; /* BG's default: the suite's train split (docs/trainer.md) */
    }
    char suite_spec[LEARN_SPEC_MAX];
    if (given[O_SELF_PLAY] && suite_arg == NULL) {
        fprintf(stderr, "trainer: --self-play goes with --suite NAME (BG's default)\n");
        return TRAINER_EXIT_USAGE;
    }
    if (suite_arg != NULL && suite_world_spec(suite_arg, world_spec, (nav_base_t)base,
                                              given[O_SELF_PLAY], suite_spec,
                                              sizeof suite_spec) != 0) {
        return TRAINER_EXIT_USAGE;
    }
    world_spec = suite_arg != NULL ? suite_spec : world_spec;
    if ((world_spec != NULL && recordable("--world", world_spec) != 0) ||
        (init != NULL && recordable("--init", init) != 0)) {
        return TRAINER_EXIT_USAGE;
    }

    /* ---- the inputs ---- */
    char err[RB_ERR_MAX];
    trainer_inputs_t in;
    trainer_inputs_init(&in);
    learn_pop_t saved;
    memset(&saved, 0, sizeof saved);
    int rc = TRAINER_EXIT_OK;
    char def_out[4096];
    learn_job_t *jobs_v = NULL;
    rb_file_t *voted = NULL; /* --combine vote's result */
    learn_batch_t batch;
    memset(&batch, 0, sizeof batch);
    if (pop_in != NULL) {
        uint32_t want = d.episodes; /* --episodes, when given */
        if (learn_pop_load(pop_in, &saved, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            rc = TRAINER_EXIT_INPUT;
            goto done;
        }
        d = saved.def;
        base = (int)saved.base;
        const char *rules_path = init;
        if (rules_path == NULL && strcmp(saved.rules, "builtin:expert") != 0) {
            rules_path = saved.rules;
        }
        if (trainer_load_world(saved.world, NULL, &in, err, sizeof err) != 0 ||
            trainer_build_rules(rules_path, (nav_base_t)base, 0, &in, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            rc = TRAINER_EXIT_INPUT;
            goto done;
        }
        if (in.env.world_hash != saved.world_hash) {
            fprintf(stderr, "%s: the world %s is not the one the run learned in (its text "
                            "differs), expected the same world\n", pop_in, saved.world);
            rc = TRAINER_EXIT_INPUT;
            goto done;
        }
        if (in.env.rules_hash != saved.rules_hash) {
            fprintf(stderr, "%s: the rule file %s is not the one the run started from (its "
                            "text differs), expected the same file (--init names where it is)\n",
                    pop_in, in.env.rules_spec);
            rc = TRAINER_EXIT_INPUT;
            goto done;
        }
        if (saved.robot >= in.world.n_robots) {
            fprintf(stderr, "%s: robot %d: the world has %d\n", pop_in, saved.robot + 1,
                    in.world.n_robots);
            rc = TRAINER_EXIT_INPUT;
            goto done;
        }
        in.env.robot = saved.robot;
        if (given[O_EPISODES]) {
            saved.def.episodes = want;
        }
        seed = saved.def.lcs.seed;
        runs = 1;
    } else {
        if (world_spec == NULL) {
            world_spec = trainer_train_world((nav_base_t)base);
        }
        d.scratch = init == NULL || scratch;
        if (trainer_load_world(world_spec, robot, &in, err, sizeof err) != 0 ||
            trainer_build_rules(init, (nav_base_t)base, !d.scratch, &in, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            rc = TRAINER_EXIT_INPUT;
            goto done;
        }
        /* k from the base's messages (--learner td) is known only now. */
        const rb_block_t *shape = rb_find_block_const(in.env.rules, learn_base_name(d.base));
        if (given[O_SEED_COPIES] && d.lcs.per_antecedent == LEARN_K_MESSAGES && shape != NULL &&
            d.lcs.seed_copies > learn_shape_messages(&shape->engine)) {
            fprintf(stderr, "trainer: --seed-copies %u: expected at most k = %u (every message "
                            "of %s)\n",
                    (unsigned)d.lcs.seed_copies, (unsigned)learn_shape_messages(&shape->engine),
                    learn_base_name(d.base));
            rc = TRAINER_EXIT_USAGE;
            goto done;
        }
    }
    /* The output names. */
    if (out == NULL) {
        if (pop_in != NULL) {
            size_t n = strlen(pop_in);
            if (n > 4 && strcmp(pop_in + n - 4, ".pop") == 0) {
                snprintf(def_out, sizeof def_out, "%.*s.fcl", (int)(n - 4), pop_in);
            } else {
                snprintf(def_out, sizeof def_out, "%s.fcl", pop_in);
            }
        } else {
            snprintf(def_out, sizeof def_out, "learned-%s.fcl", learn_base_name((nav_base_t)base));
        }
        out = def_out;
    }
    names_t names;
    names.out = out;
    {
        size_t n = strlen(out);
        if (n > 4 && strcmp(out + n - 4, ".fcl") == 0) {
            snprintf(names.stem, sizeof names.stem, "%.*s", (int)(n - 4), out);
        } else {
            snprintf(names.stem, sizeof names.stem, "%s", out);
        }
    }
    char pop_buf[4200];
    if (pop_out == NULL) {
        snprintf(pop_buf, sizeof pop_buf, "%s.pop", names.stem);
        pop_out = pop_buf;
    }
    names.pop = pop_out;
    if (strcmp(names.out, names.pop) == 0) {
        fprintf(stderr, "trainer: --out and --pop name the same file '%s'\n", out);
        rc = TRAINER_EXIT_USAGE;
        goto done;
    }

    /* ---- learning ---- */
    jobs_v = calloc(runs, sizeof *jobs_v);
    if (jobs_v == NULL) {
        fprintf(stderr, "trainer: out of memory\n");
        rc = TRAINER_EXIT_IO;
        goto done;
    }
    for (unsigned long i = 0; i < runs; i++) {
        jobs_v[i].seed = (uint32_t)(seed + i);
    }
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    batch.env = &in.env;
    batch.def = &d;
    batch.resume = pop_in != NULL ? &saved : NULL;
    batch.jobs = jobs_v;
    batch.n_jobs = (int)runs;
    batch.threads = jobs > 0 ? (int)jobs : (int)(ncpu > 0 ? ncpu : 1);
    batch.eval_seeds = (int)eval_seeds;
    batch.stop_after_steps = stop_after;
    batch.save_every = (uint32_t)save_every;
    batch.log_path = log_path;
    ckpt_t ck = {&names, &batch};
    batch.checkpoint = checkpoint;
    batch.user = &ck;
    batch.progress = quiet ? NULL : stderr;
    batch.signalled = &learn_signalled;
    if (pop_in != NULL) {
        if (saved.def.episodes < saved.stats.episode) {
            fprintf(stderr, "trainer: --episodes %u: the run has done %u already\n",
                    (unsigned)saved.def.episodes, (unsigned)saved.stats.episode);
            rc = TRAINER_EXIT_USAGE;
            goto done;
        }
        d = saved.def;
    }
    trainer_catch_signals(on_signal);
    learn_batch_run(&batch);
    trainer_release_signals();

    /* ---- what became of the runs ---- */
    int stopped = 0, failed = 0;
    for (unsigned long i = 0; i < runs; i++) {
        learn_job_t *j = &jobs_v[i];
        if (j->failed) {
            fprintf(stderr, "trainer: %s\n", j->err);
            failed = 1;
        }
        if (j->run != NULL && j->end == LEARN_STOPPED) {
            stopped = 1;
        }
    }
    if (failed && !stopped) {
        int input = jobs_v[0].run == NULL;
        rc = input ? TRAINER_EXIT_INPUT : TRAINER_EXIT_IO;
        goto done;
    }
    if (stopped || learn_signalled) {
        int io = 0;
        for (unsigned long i = 0; i < runs; i++) {
            learn_job_t *j = &jobs_v[i];
            if (j->run == NULL) {
                continue;
            }
            const learn_stats_t *st = learn_stats(j->run);
            char fcl[4200], pop[4200];
            if (runs == 1) {
                snprintf(fcl, sizeof fcl, "%s", names.out);
                snprintf(pop, sizeof pop, "%s", names.pop);
            } else {
                run_names(&names, j->seed, fcl, pop, sizeof fcl);
            }
            io |= save_run(j->run, fcl, pop) != 0;
            fprintf(stderr,
                    "trainer: stopped %s (seed %u) in episode %u after %u of its steps (%llu "
                    "steps in all); saved %s and %s; resume with: trainer --population %s\n",
                    learn_base_name((nav_base_t)base), (unsigned)j->seed, (unsigned)st->episode + 1u,
                    (unsigned)st->episode_step, (unsigned long long)st->steps, fcl, pop, pop);
        }
        rc = io ? TRAINER_EXIT_IO : TRAINER_EXIT_SIGNAL;
        goto done;
    }

    /* Every run finished: the best one is the result. */
    int best = 0;
    for (unsigned long i = 1; i < runs; i++) {
        if (run_better(&jobs_v[i], &jobs_v[best], &d)) {
            best = (int)i;
        }
    }
    int io = 0;
    /* --combine vote: the runs' medoid, scored like a run. */
    learn_eval_t veval;
    int vevaluated = 0, vchanged = 0;
    if (vote && vote_runs(jobs_v, (int)runs, d.base, (int)eval_seeds, &voted, &veval, &vevaluated,
                          err, sizeof err) != 0) {
        fprintf(stderr, "trainer: %s\n", err);
        rc = TRAINER_EXIT_INPUT;
        goto done;
    }
    if (voted != NULL) {
        vchanged = learn_vote_changed(voted, jobs_v[best].rules, learn_base_name(d.base));
    }
    if (runs > 1) {
        printf("%-4s %-10s %9s %9s %10s %10s %9s %8s  %s\n", "run", "seed", "episodes", "steps",
               d.base == NAV_BG ? "goals" : "ok", "collisions", "strength", "time_s",
               "evaluation: successes/runs (collisions)");
        for (unsigned long i = 0; i < runs; i++) {
            learn_job_t *j = &jobs_v[i];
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
            if (keep) {
                char fcl[4200], pop[4200];
                run_names(&names, j->seed, fcl, pop, sizeof fcl);
                io |= save_run(j->run, fcl, pop) != 0;
            }
        }
        if (voted != NULL) {
            printf("%-4s %-10s %9s %9s %10s %10s %9s %8s  ", "vote", "-", "-", "-", "-", "-", "-",
                   "-");
            if (vevaluated) {
                printf("%d/%d (%d)\n", veval.overall.successes, veval.overall.runs,
                       veval.overall.collisions);
            } else {
                printf("-\n");
            }
        }
    }
    learn_job_t *bj = &jobs_v[best];
    const learn_stats_t *st = learn_stats(bj->run);
    if (rb_save_fcl(voted != NULL ? voted : bj->rules, names.out, err, sizeof err) != 0) {
        fprintf(stderr, "trainer: %s\n", err);
        io = 1;
    }
    if (learn_save_pop(bj->run, names.pop, err, sizeof err) != 0) {
        fprintf(stderr, "trainer: %s\n", err);
        io = 1;
    }
    const char *others = in.env.rules_spec;
    printf("learned %s in %s (seed %u): %u episodes, %llu steps, %u %s, %u collisions, "
           "%.1f s (%.0f steps/s)\n",
           learn_base_name(d.base), in.env.world_spec, (unsigned)bj->seed, (unsigned)st->episode,
           (unsigned long long)st->steps, (unsigned)st->successes,
           d.base == NAV_BG ? "goals" : "episodes without a collision", (unsigned)st->collisions,
           bj->wall_s, bj->wall_s > 0 ? (double)st->steps / bj->wall_s : 0.0);
    const learn_best_t *lb = learn_best(bj->run);
    if (d.keep_best && lb->have && voted == NULL) {
        if (d.check != LEARN_CHECK_TRAIN) {
            printf("the rules written are the best checked: after episode %u, %u of %u runs "
                   "of the whole controller on %s reached the goal\n",
                   (unsigned)lb->episode, (unsigned)lb->successes,
                   (unsigned)learn_check_runs(&d),
                   d.check == LEARN_CHECK_SUITE
                       ? "the suite's validation split (its worlds after those compared below)"
                       : "the validation worlds");
        } else {
            printf("the rules written are the best checked: after episode %u, %u of %u check "
                   "episodes %s\n",
                   (unsigned)lb->episode, (unsigned)lb->successes, (unsigned)d.check_episodes,
                   d.base == NAV_BG ? "reached the goal" : "ran their time without a collision");
        }
    }
    if (voted != NULL) {
        printf("the rules written are the vote of the %llu runs (each its best checked rules): "
               "for every antecedent the medoid of their messages, %d of %u rules other than "
               "run %d's (seed %u, the best); the population written is that run's\n",
               runs, vchanged, (unsigned)rb_find_block_const(voted, learn_base_name(d.base))->n_rules,
               best + 1, (unsigned)bj->seed);
    }
    if (!io) {
        printf("wrote %s (%s learned; the other bases from %s) and %s\n", names.out,
               learn_base_name(d.base), others, names.pop);
    }
    if (voted != NULL ? vevaluated : bj->evaluated) {
        learn_eval_t ex;
        ctl_rules_t er = ctl_rules_default();
        if (learn_eval_rules(&er, (int)eval_seeds, &ex, err, sizeof err) != 0) {
            fprintf(stderr, "trainer: %s\n", err);
        } else {
            printf("\nthe controller with the selector on, on the suite's validation split "
                   "(the first %d worlds of each family, %llu seed%s each; the test split "
                   "chooses nothing): successes (runs with a collision)\n",
                   LEARN_EVAL_WORLDS, eval_seeds, eval_seeds == 1 ? "" : "s");
            print_eval(&ex, voted != NULL ? &veval : &bj->eval, NULL);
        }
    }
    rc = io ? TRAINER_EXIT_IO : TRAINER_EXIT_OK;

done:
    if (jobs_v != NULL) {
        for (int i = 0; i < batch.n_jobs; i++) {
            learn_free(jobs_v[i].run);
            free(jobs_v[i].rules);
        }
    }
    free(jobs_v);
    free(voted);
    learn_pop_free(&saved);
    trainer_inputs_free(&in);
    return rc;
}
