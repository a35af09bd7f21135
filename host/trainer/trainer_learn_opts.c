/* trainer_learn_opts.c: `./trainer [learn]`'s options: the table (one row
 * per option: parser, --help and validation), the two passes, and the
 * checks between options (trainer_learn_opts.h). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/rules/rb.h"
#include "host/trainer/learn_suite.h"
#include "host/trainer/learn_vote.h"
#include "host/trainer/trainer.h"
#include "host/trainer/trainer_learn_opts.h"
#include "host/trainer/trainer_opts.h"

#define PROG "trainer"

/* The options' ids. --population refuses the run settings and names the
 * first of them given in this order. */
enum {
    O_BASE, O_WORLD, O_ROBOT, O_SCRATCH, O_SEED, O_TIME, O_JITTER, O_SPEED, O_NO_SHAPING,
    O_DANGER, O_BAND, O_MIN_PROGRESS, O_FORWARD, O_K, O_SEED_COPIES, O_S0, O_FBID, O_SIGMA,
    O_NOISE, O_TAX, O_PAYMENT, O_NGEN, O_OFFSPRING, O_PX, O_PM, O_PMR, O_REPLACE, O_GA_PARENTS, O_NO_GA_COLL,
    O_NO_PROGRESS, O_MARGIN, O_RUNS, O_KEEP, O_CHECK_EVERY, O_CHECK_EPISODES, O_CHECK,
    O_KEEP_LAST, O_SHAPING, O_DISCOUNT, O_LEARNER, O_COMBINE,
    /* the rest */
    O_INIT, O_OUT, O_LOG, O_CHECK_LOG, O_JOBS, O_QUIET, O_HELP, O_POP_IN, O_EPISODES, O_POP_OUT,
    O_EVAL_SEEDS, O_SUITE, O_SELF_PLAY, O_SAVE_EVERY, O_STOP_AFTER, O_N_IDS
};

/* A new run's setting: refused with --population (its file holds them). */
#define RUN OPTAB_OWN

static const optab_choice_t learners[] = {{"paper", 0}, {"td", 1}, {NULL, 0}};
static const optab_choice_t checks[] = {
    {"train", LEARN_CHECK_TRAIN}, {"val", LEARN_CHECK_VAL}, {"suite", LEARN_CHECK_SUITE}, {NULL, 0}};
static const optab_choice_t shapings[] = {{"none", LEARN_SHAPING_NONE},
                                          {"shaped", LEARN_SHAPING_SHAPED},
                                          {"centred", LEARN_SHAPING_CENTRED},
                                          {"vmg", LEARN_SHAPING_VMG},
                                          {NULL, 0}};
static const optab_choice_t payments[] = {
    {"match_set", LCS_PAY_MATCH_SET}, {"none", LCS_PAY_NONE}, {"bucket", LCS_PAY_BUCKET}, {NULL, 0}};
static const optab_choice_t replaces[] = {
    {"niche", LCS_REPLACE_NICHE}, {"global", LCS_REPLACE_GLOBAL}, {NULL, 0}};
static const optab_choice_t ga_scopes[] = {{"all", LCS_GA_ALL}, {"fired", LCS_GA_FIRED}, {NULL, 0}};
static const optab_choice_t combines[] = {{"best", 0}, {"vote", 1}, {NULL, 0}};

/* ---- values that need more than a kind --------------------------------- */

static int pair(const char *opt, const char *arg, double lo, double hi, double *a, double *b)
{
    char buf[128];
    snprintf(buf, sizeof buf, "%s", arg);
    char *comma = strchr(buf, ',');
    if (comma == NULL) {
        return optab_bad(PROG, opt, arg, "two numbers A,B");
    }
    *comma = '\0';
    if (optab_num(PROG, opt, buf, lo, hi, a) != 0 ||
        optab_num(PROG, opt, comma + 1, lo, hi, b) != 0) {
        return -1;
    }
    return 0;
}

static int set_jitter(const char *prog, const char *opt, const char *arg, void *vals,
                      const optab_row_t *r)
{
    (void)prog, (void)r;
    learn_def_t *d = &((learn_cli_t *)vals)->d;
    double x = 0, y = 0;
    int bad = pair(opt, arg, 0, 1e4, &x, &y);
    if (!bad && y > 180) {
        bad = optab_bad(PROG, opt, arg, "degrees up to 180");
    }
    d->jitter_m = x;
    d->jitter_deg = y;
    return bad;
}

static int set_band(const char *prog, const char *opt, const char *arg, void *vals,
                    const optab_row_t *r)
{
    (void)prog, (void)r;
    learn_def_t *d = &((learn_cli_t *)vals)->d;
    double x = 0, y = 0;
    int bad = pair(opt, arg, 0, 100, &x, &y);
    if (!bad && x > y) {
        bad = optab_bad(PROG, opt, arg, "NEAR <= FAR");
    }
    if (!bad) {
        (void)rb_q16_from_double(x, &d->reward.wall_near_m);
        (void)rb_q16_from_double(y, &d->reward.wall_far_m);
    }
    return bad;
}

static int set_f_bid(const char *prog, const char *opt, const char *arg, void *vals,
                     const optab_row_t *r)
{
    (void)r;
    learn_def_t *d = &((learn_cli_t *)vals)->d;
    double x = 0;
    int bad = optab_num(prog, opt, arg, 1e-9, 1, &x);
    d->lcs.f_bid = (lcs_rate_t)llround(x * (double)LCS_RATE_ONE);
    if (!bad && d->lcs.f_bid == 0) {
        bad = optab_bad(prog, opt, arg, "a rate of at least 1e-9");
    }
    return bad;
}

/* ---- the table ----------------------------------------------------------- */

#define F(f) OPTAB_FIELD(learn_cli_t, f)
#define HEADING(text) {.name = text, .kind = OPTAB_HEADING}

static const optab_row_t rows[] = {
    HEADING("What to learn:"),
    {"base", 0, O_BASE, OPTAB_CHOICE, F(base), .choices = trainer_opt_bases, .flags = RUN | OPTAB_FIRST,
     .help = "the rule base (BG); it picks the training world"},
    {"world", 0, O_WORLD, OPTAB_SET, "FILE|NAME", F(world), .set = trainer_opt_world, .flags = RUN,
     .help = "training world (BG: the suite nav's train split, as\n"
             "--suite nav; BL: train-bl; BR: train-br)\n"
             "gen:A-B: every episode its own generated world gen-K,\n"
             "K drawn from A..B (docs/world-format.md);\n"
             "suite:FAMILY,...: every episode a train world of one of\n"
             "those suite families (docs/suite.md; in a world of\n"
             "several robots the others drive with the same rules)"},
    {"suite", 0, O_SUITE, OPTAB_STR, "NAME|FILE", F(suite),
     .help = "learn on the suite's train split: --world suite: with its\n"
             "families that exercise the base (BG: doors, posts,\n"
             "clutter, clutter-lm, traps; BL, BR: walls, corridors,\n"
             "doors, traps)"},
    {"self-play", 0, O_SELF_PLAY, OPTAB_GIVEN,
     .help = "with --suite: its multi-robot families too (head-on,\n"
             "junction, swap, overtake), the other robots driving\n"
             "with the same rules"},
    {"robot", 0, O_ROBOT, OPTAB_STR, "NAME", F(robot), .flags = RUN,
     .help = "the world's robot that learns (the first)"},
    {"init", 0, O_INIT, OPTAB_STR, "FILE.fcl", F(init),
     .help = "start from this file's block of the base; its other\n"
             "blocks go into the output (default: random messages,\n"
             "the built-in expert rules for the other bases)"},
    {"scratch", 0, O_SCRATCH, OPTAB_FLAG, F(scratch), .value = 1, .flags = RUN,
     .help = "with --init: random messages all the same (the file\n"
             "gives the variables and the other bases only)"},
    {"population", 0, O_POP_IN, OPTAB_STR, "FILE.pop", F(pop_in),
     .help = "resume a saved run exactly where it stopped (the file\n"
             "holds every setting; --init names its rule file if moved)"},
    {"episodes", 0, O_EPISODES, OPTAB_COUNT, "N", F(d.episodes), .max = LEARN_MAX_EPISODES,
     .help = "episodes (3000); with --population the\n"
             "new total"},
    {"seed", 0, O_SEED, OPTAB_COUNT, "S", F(seed), .max = UINT32_MAX, .flags = RUN,
     .help = "the run's seed (1)"},
    {"time-limit", 0, O_TIME, OPTAB_NUM, "S", F(d.time_limit), .lo = 0.1, .hi = 1e6, .flags = RUN,
     .help = "simulated seconds per episode (BG 120, BL/BR 90)"},
    {"jitter", 0, O_JITTER, OPTAB_SET, "M,DEG", .set = set_jitter, .flags = RUN,
     .help = "start within M metres and +-DEG degrees of the world's\n"
             "start pose, drawn per episode from the seed (BG 0.5,90;\n"
             "BL/BR 0.5,20)"},
    {"check-every", 0, O_CHECK_EVERY, OPTAB_COUNT, "N", F(d.check_every),
     .max = LEARN_MAX_EPISODES, .flags = RUN,
     .help = "every N episodes, run the rules as they would be written\n"
             "on fixed starts, without learning (BG 100, BL/BR 50; 0 off)"},
    {"check-episodes", 0, O_CHECK_EPISODES, OPTAB_COUNT, "N", F(d.check_episodes), .max = 10000,
     .flags = RUN,
     .help = "that many starts (10); --check val: seeds a world;\n"
             "--check suite: worlds of each family"},
    {"check", 0, O_CHECK, OPTAB_CHOICE, F(d.check), .choices = checks, .flags = RUN,
     .help = "check the base alone on the training world (train),\n"
             "or the whole controller, selector on, on the built-in\n"
             "validation worlds val-doors, val-posts, val-trap,\n"
             "val-bend (val), or on the suite's validation split\n"
             "(suite: the families that exercise the base, the\n"
             "worlds after the 5 the closing comparison runs on);\n"
             "BG suite, BL and BR train"},
    {"keep-last", 0, O_KEEP_LAST, OPTAB_FLAG, F(d.keep_best), .value = 0, .flags = RUN,
     .help = "write the last rules, not the best checked"},

    HEADING("Reward (lcs_reward, docs/lcs.md; shaping: docs/trainer.md):"),
    {"speed-weight", 0, O_SPEED, OPTAB_Q16, "W", F(d.reward.speed_weight), .lo = -100, .hi = 100,
     .flags = RUN, .help = "+ W * v (m/s) per step (0)"},
    {"shaping", 0, O_SHAPING, OPTAB_CHOICE, F(d.shaping), .choices = shapings, .flags = RUN,
     .help = "the trainer's reward shaping (vmg: shaped, BG's progress against the top speed)"},
    {"no-shaping", 0, O_NO_SHAPING, OPTAB_FLAG, F(d.shaping), .value = 0, .flags = RUN,
     .help = "the same as --shaping none: lcs_reward alone"},
    {"danger", 0, O_DANGER, OPTAB_Q16, "M", F(d.danger_m), .lo = 0, .hi = 100, .flags = RUN,
     .help = "shaping: the danger zone, M metres ahead, M/2 beside (0.8)"},
    {"wall-band", 0, O_BAND, OPTAB_SET, "NEAR,FAR", .set = set_band, .flags = RUN,
     .help = "BL/BR: the followed wall's band, metres (0.7,1.0)"},
    {"min-progress", 0, O_MIN_PROGRESS, OPTAB_Q16, "M", F(d.reward.min_progress_m), .lo = 0,
     .hi = 100, .flags = RUN, .help = "progress that counts per step, metres (0.001)"},
    {"forward-min", 0, O_FORWARD, OPTAB_Q16, "V", F(d.reward.forward_min), .lo = -100, .hi = 100,
     .flags = RUN, .help = "BL/BR: moving forward, m/s (0.1)"},

    HEADING("Classifier system (docs/lcs.md):"),
    {"learner", 0, O_LEARNER, OPTAB_CHOICE, F(td), .choices = learners,
     .flags = RUN | OPTAB_FIRST,
     .help = "paper: the paper's system, the defaults below (paper);\n"
             "td: strength as an action value: the bucket brigade as\n"
             "TD(0) with f_bid 0.1, every message in every niche\n"
             "(k 15), the optimistic initial strength 1/(f_bid (1 -\n"
             "discount)), no life tax, the GA only after collisions,\n"
             "BG 4000 and BL/BR 5000 episodes; options change either"},
    {"per-antecedent", 'k', O_K, OPTAB_COUNT, "K", F(d.lcs.per_antecedent), .min = 1, .max = 64,
     .flags = RUN, .help = "classifiers per antecedent (3)"},
    {"seed-copies", 0, O_SEED_COPIES, OPTAB_COUNT, "N", F(d.lcs.seed_copies), .max = 64,
     .flags = RUN, .help = "of them, seeded from --init's rule (3)"},
    {"initial-strength", 0, O_S0, OPTAB_Q16, "S", F(d.lcs.initial_strength), .lo = 0.0001,
     .hi = 16384, .flags = RUN, .help = "(10)"},
    {"f-bid", 0, O_FBID, OPTAB_SET, "F", .set = set_f_bid, .flags = RUN,
     .help = "investment factor (0.0001)"},
    {"sigma", 0, O_SIGMA, OPTAB_NUM, "S", F(sigma), .lo = 0, .hi = 1024, .flags = RUN,
     .help = "bid noise as in the paper, B = f_bid S + N(0, sigma)\n"
             "(0.00005 = f_bid x 0.5)"},
    {"bid-noise", 0, O_NOISE, OPTAB_Q16, "N", F(d.lcs.bid_noise), .lo = 0, .hi = 1024,
     .flags = RUN, .help = "the same in strength units, sigma / f_bid (0.5)"},
    {"life-tax", 0, O_TAX, OPTAB_RATE, "T", F(d.lcs.life_tax), .lo = 0, .hi = 0.999999,
     .flags = RUN, .help = "per step (0.0003)"},
    {"payment", 0, O_PAYMENT, OPTAB_CHOICE, F(d.lcs.payment), .choices = payments, .flags = RUN,
     .help = "where the winner's bid goes (match_set):\n"
             "its match set, nobody, or the previous step's winners\n"
             "(the bucket brigade)"},
    {"discount", 0, O_DISCOUNT, OPTAB_Q16, "G", F(d.lcs.discount), .lo = 0, .hi = 1, .flags = RUN,
     .help = "bucket: the part of a bid the previous winners get (0.9)"},
    {"n-gen", 0, O_NGEN, OPTAB_COUNT, "N", F(d.lcs.n_gen), .max = UINT32_MAX, .flags = RUN,
     .help = "GA every N steps; 0: only on collisions/no progress (10)"},
    {"offspring", 0, O_OFFSPRING, OPTAB_COUNT, "N", F(d.lcs.ga_offspring), .min = 1,
     .max = LCS_MAX_OFFSPRING, .flags = RUN, .help = "per GA run (2)"},
    {"p-crossover", 0, O_PX, OPTAB_Q16, "P", F(d.lcs.p_crossover), .lo = 0, .hi = 1, .flags = RUN,
     .help = "(0.5)"},
    {"p-mutation", 0, O_PM, OPTAB_Q16, "P", F(d.lcs.p_mutation), .lo = 0, .hi = 1, .flags = RUN,
     .help = "(0.1)"},
    {"p-mutation-raised", 0, O_PMR, OPTAB_Q16, "P", F(d.lcs.p_mutation_raised), .lo = 0, .hi = 1,
     .flags = RUN, .help = "after a collision or no progress (0.3)"},
    {"replace", 0, O_REPLACE, OPTAB_CHOICE, F(d.lcs.replace), .choices = replaces, .flags = RUN,
     .help = "(niche)"},
    {"ga-parents", 0, O_GA_PARENTS, OPTAB_CHOICE, F(d.lcs.ga_scope), .choices = ga_scopes,
     .flags = RUN,
     .help = "all (the paper) or fired: from the step's match sets, crossed in the message (fired)"},
    {"no-ga-after-collision", 0, O_NO_GA_COLL, OPTAB_FLAG, F(d.lcs.ga_after_collision),
     .value = 0, .flags = RUN},
    {"no-progress", 0, O_NO_PROGRESS, OPTAB_COUNT, "N", F(d.lcs.no_progress_steps),
     .max = UINT32_MAX, .flags = RUN,
     .help = "BG: GA (raised) after N steps without progress; 0 off (300)"},
    {"progress-margin", 0, O_MARGIN, OPTAB_Q16, "M", F(d.lcs.progress_margin_m), .lo = 0,
     .hi = 100, .flags = RUN, .help = "metres that count as progress (0.05)"},

    HEADING("Runs and output:"),
    {"runs", 0, O_RUNS, OPTAB_COUNT, "N", F(runs), .min = 1, .max = 10000, .flags = RUN,
     .help = "N independent runs, seeds S, S+1, ...; the best by the\n"
             "evaluation (by the checks without one, or with --check\n"
             "val) is written (1)"},
    {"combine", 0, O_COMBINE, OPTAB_CHOICE, F(vote), .choices = combines, .flags = RUN,
     .help = "what --runs writes: the best run (best), or for every\n"
             "antecedent the medoid of the runs' messages (vote;\n"
             "trainer vote --help); the population is the best run's"},
    {"jobs", 0, O_JOBS, OPTAB_COUNT, "J", F(jobs), .min = 1, .max = 1024,
     .help = "runs at a time, one thread each (the cores)"},
    {"keep-runs", 0, O_KEEP, OPTAB_FLAG, F(keep), .value = 1, .flags = RUN,
     .help = "also write every run's files as OUT-sSEED.fcl/.pop"},
    {"out", 'o', O_OUT, OPTAB_STR, "FILE.fcl", F(out),
     .help = "the controller (learned-BASE.fcl)"},
    {"pop", 0, O_POP_OUT, OPTAB_STR, "FILE", F(pop_out),
     .help = "the population (OUT with .pop for .fcl)"},
    {"eval-seeds", 0, O_EVAL_SEEDS, OPTAB_COUNT, "N", F(eval_seeds), .max = 1000,
     .help = "simulations per world in the evaluation, on the first 5\n"
             "validation worlds of each suite family (3; 0: none)"},
    {"save-every", 0, O_SAVE_EVERY, OPTAB_COUNT, "N", F(save_every), .max = LEARN_MAX_EPISODES,
     .help = "also save both files every N episodes (0: at the end)"},
    {"log", 0, O_LOG, OPTAB_SET, "FILE", F(log), .set = trainer_opt_file,
     .help = "a learning log, one tab-separated row per episode:\n"
             "episode steps reward success collision mean_strength\n"
             "(FILE.tmp while learning, FILE at the end or on a\n"
             "signal; with --runs, FILE.SEED for each run)"},
    {"check-log", 0, O_CHECK_LOG, OPTAB_SET, "FILE", F(check_log), .set = trainer_opt_file,
     .help = "a learning curve, one tab-separated row per check:\n"
             "episode steps seconds runs successes collisions kept\n"
             "(--check suite: measured on validation worlds; written\n"
             "as --log is)"},
    {"stop-after", 0, O_STOP_AFTER, OPTAB_COUNT, "N", F(stop_after), .min = 1,
     .max = UINT64_MAX, .expect = "a number of steps from 1",
     .help = "stop after N steps in all, as on a signal"},
    {"quiet", 0, O_QUIET, OPTAB_FLAG, F(quiet), .value = 1, .help = "no progress line"},
    {"help", 'h', O_HELP, OPTAB_HELP, .help = NULL},
};

static const optab_t table = {
    PROG, rows, (int)(sizeof rows / sizeof rows[0]), 22,
    "usage: trainer [learn] [options]\n"
    "\n"
    "Learns one rule base of the controller with the genetic classifier system, in\n"
    "episodes in the simulator with the behaviour selector off (the learned base\n"
    "drives); writes the controller (BG, BL and BR: the learned base replaced, the\n"
    "others from --init's file or the expert rules) and the whole population, then\n"
    "compares the controller (selector on) with the expert rules on a sample of\n"
    "the benchmark suite's validation split. Progress is one line on stderr. See\n"
    "docs/trainer.md.\n",
    "\n"
    "SIGINT or SIGTERM stops after the current step and saves the rules and the\n"
    "population learned so far (with --runs, every started run as OUT-sSEED.*).\n"
    "Exit codes: 0 done; 1 bad input (rule, world or population file: file:line:\n"
    "message); 2 bad command line; 3 a file could not be written (an old file is\n"
    "left in place); 5 stopped by a signal or --stop-after, files saved.\n",
    0, /* no words after the options */
};

/* ---- checks between options ----------------------------------------------- */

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

/* --sigma into the bid noise, and the run settings --population refuses. */
static int check_noise_and_resume(learn_cli_t *c)
{
    learn_def_t *d = &c->d;
    if (c->sigma >= 0) {
        if (c->given[O_NOISE]) {
            fprintf(stderr, "trainer: --sigma and --bid-noise say the same thing; give one\n");
            return -1;
        }
        double bn = c->sigma / ((double)d->lcs.f_bid / LCS_RATE_ONE);
        if (bn > 1024 || rb_q16_from_double(bn, &d->lcs.bid_noise) != 0) {
            fprintf(stderr, "trainer: --sigma %g: sigma / f_bid is %g, expected at most 1024\n",
                    c->sigma, bn);
            return -1;
        }
    }
    for (int id = 0; c->pop_in != NULL && id < O_N_IDS; id++) {
        const optab_row_t *r = optab_row(&table, id);
        if (r != NULL && (r->flags & RUN) && c->given[id]) {
            fprintf(stderr, "trainer: --%s with --population: the population file holds the "
                            "run's settings; expected only --episodes, --init, --out, --pop, "
                            "--eval-seeds, --save-every, --stop-after, --jobs, --log, --check-log, "
                            "--quiet\n",
                    r->name);
            return -1;
        }
    }
    return 0;
}

/* The runs: seed copies within k, what goes with --init and --runs. */
static int check_runs(learn_cli_t *c)
{
    learn_def_t *d = &c->d;
    if (d->lcs.per_antecedent != LEARN_K_MESSAGES && d->lcs.seed_copies > d->lcs.per_antecedent) {
        if (c->given[O_SEED_COPIES]) {
            fprintf(stderr, "trainer: --seed-copies %u: expected at most k = %u\n",
                    (unsigned)d->lcs.seed_copies, (unsigned)d->lcs.per_antecedent);
            return -1;
        }
        d->lcs.seed_copies = d->lcs.per_antecedent;
    }
    if (c->scratch && c->init == NULL) {
        fprintf(stderr, "trainer: --scratch goes with --init (without it the start is random anyway)\n");
        return -1;
    }
    if (c->keep && c->runs == 1) {
        fprintf(stderr, "trainer: --keep-runs goes with --runs N (N > 1)\n");
        return -1;
    }
    if (c->vote && c->runs == 1) {
        fprintf(stderr, "trainer: --combine vote goes with --runs N (N > 1)\n");
        return -1;
    }
    if (c->runs > LEARN_VOTE_MAX_FILES && c->vote) {
        fprintf(stderr, "trainer: --combine vote with --runs %llu: expected at most %d runs\n",
                c->runs, LEARN_VOTE_MAX_FILES);
        return -1;
    }
    if (c->seed + c->runs - 1 > UINT32_MAX) {
        fprintf(stderr, "trainer: --seed %llu with --runs %llu: the seeds pass %u\n", c->seed,
                c->runs, UINT32_MAX);
        return -1;
    }
    return 0;
}

/* Where to learn: --suite's families (BG's default) or --world. */
static int check_world(learn_cli_t *c)
{
    if (c->base == NAV_BG && c->suite == NULL && c->world == NULL && c->pop_in == NULL) {
        c->suite = "nav"; /* BG's default: the suite's train split (docs/trainer.md) */
    }
    if (c->given[O_SELF_PLAY] && c->suite == NULL) {
        fprintf(stderr, "trainer: --self-play goes with --suite NAME (BG's default)\n");
        return -1;
    }
    if (c->suite != NULL) {
        if (suite_world_spec(c->suite, c->world, (nav_base_t)c->base, c->given[O_SELF_PLAY],
                             c->suite_spec, sizeof c->suite_spec) != 0) {
            return -1;
        }
        c->world = c->suite_spec;
    }
    if ((c->world != NULL && recordable("--world", c->world) != 0) ||
        (c->init != NULL && recordable("--init", c->init) != 0)) {
        return -1;
    }
    return 0;
}

int learn_cli_parse(learn_cli_t *c, int argc, char **argv)
{
    memset(c, 0, sizeof *c);
    c->base = NAV_BG;
    c->seed = 1;
    c->runs = 1;
    c->eval_seeds = 3;
    c->sigma = -1;
    /* First pass: the base and the learner, because the defaults depend on
     * them; the same table, so that an abbreviation (--bas) means the same. */
    if (optab_parse(&table, argc, argv, c, NULL, 1) != OPTAB_GO) {
        return TRAINER_EXIT_USAGE;
    }
    c->d = learn_default_def((nav_base_t)c->base);
    if (c->base == NAV_BG) {
        c->d.check = LEARN_CHECK_SUITE; /* docs/trainer.md: chosen on validation, seeds 1-6 */
    }
    if (c->td) {
        learn_def_td(&c->d); /* the options change it further */
    }
    switch (optab_parse(&table, argc, argv, c, c->given, 0)) {
    case OPTAB_GO: break;
    case OPTAB_HELP_ASKED: optab_usage(&table, NULL, stdout); return TRAINER_EXIT_OK;
    default: return TRAINER_EXIT_USAGE;
    }
    if (c->td && !c->given[O_S0]) {
        c->d.lcs.initial_strength = learn_td_strength(&c->d); /* for the f_bid and discount given */
    }
    c->episodes_given = c->given[O_EPISODES];
    c->seed_copies_given = c->given[O_SEED_COPIES];
    if (check_noise_and_resume(c) != 0 || check_runs(c) != 0 || check_world(c) != 0) {
        return TRAINER_EXIT_USAGE;
    }
    return -1;
}
