/* trainer_eval_opts.c: `trainer eval`'s options, declared once
 * (trainer_eval_opts.h). */
#include <float.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "host/simulator/sim.h"
#include "host/simulator/world_gen.h"
#include "host/trainer/eval_suite.h"
#include "host/trainer/trainer.h"
#include "host/trainer/trainer_eval_opts.h"

#define PROG "trainer eval"
#define STR_(x) #x
#define STR(x) STR_(x)

static int add_world(eval_worlds_t *l, const char *name)
{
    if (l->n == EVAL_MAX_WORLDS) {
        fprintf(stderr, PROG ": more than %d worlds; expected at most %d\n", EVAL_MAX_WORLDS,
                EVAL_MAX_WORLDS);
        return -1;
    }
    l->name[l->n++] = name;
    return 0;
}

/* --world: a world name or file, or "gen:N" (gen-1 .. gen-N) or "gen:A-B"
 * (gen-A .. gen-B). */
static int set_world(const char *prog, const char *opt, const char *arg, void *vals,
                     const optab_row_t *row)
{
    (void)row;
    eval_worlds_t *l = ((eval_cli_t *)vals)->wl;
    uint32_t a, b;
    int range = world_gen_parse_range(arg, &a, &b);
    if (range == 0) {
        return add_world(l, arg);
    }
    if (range < 0) {
        fprintf(stderr, "%s: %s '%s': " WORLD_GEN_RANGE_EXPECTED "\n", prog, opt, arg);
        return -1;
    }
    for (uint64_t k = a; k <= b; k++) {
        if (l->n == EVAL_MAX_WORLDS) {
            return add_world(l, NULL);
        }
        char *m = l->made[l->n_made++];
        snprintf(m, WORLD_NAME_MAX, WORLD_GEN_PREFIX "%llu", (unsigned long long)k);
        (void)add_world(l, m);
    }
    return 0;
}

static int set_family(const char *prog, const char *opt, const char *arg, void *vals,
                      const optab_row_t *row)
{
    (void)opt;
    (void)row;
    trainer_suite_args_t *a = &((eval_cli_t *)vals)->suite_args;
    if (a->n_family == SUITE_MAX_FAMILIES) {
        fprintf(stderr, "%s: more than %d --family options\n", prog, SUITE_MAX_FAMILIES);
        return -1;
    }
    a->family[a->n_family++] = arg;
    return 0;
}

/* --split: the suite's words (suite_split_parse: "val" too). */
static int set_split(const char *prog, const char *opt, const char *arg, void *vals,
                     const optab_row_t *row)
{
    (void)row;
    int split = suite_split_parse(arg);
    if (split < 0) {
        return optab_bad(prog, opt, arg, "train, validation or test");
    }
    ((eval_cli_t *)vals)->suite_args.split = split;
    return 0;
}

/* --paper: three settings, in its place among the options (a later --guard
 * on still turns the guard on). */
static int set_paper(const char *prog, const char *opt, const char *arg, void *vals,
                     const optab_row_t *row)
{
    (void)prog;
    (void)opt;
    (void)arg;
    (void)row;
    eval_cli_t *e = vals;
    e->paper = 1;
    e->o.no_guard = 1;
    e->o.no_leave = 1;
    e->o.sonar_model = SIM_SONAR_RAYS;
    return 0;
}

static const optab_choice_t selectors[] = {
    {"distance", NAV_SEL_DISTANCE}, {"bearing", NAV_SEL_BEARING}, {NULL, 0}};
static const optab_choice_t sonars[] = {
    {"exact", SIM_SONAR_EXACT}, {"rays", SIM_SONAR_RAYS}, {NULL, 0}};
static const optab_choice_t on_off[] = {{"on", 0}, {"off", 1}, {NULL, 0}}; /* into no_* */

enum {
    O_RULES, O_WORLD, O_SEEDS, O_SEED_BASE, O_SELECTOR, O_TIME_LIMIT, O_JSON, O_PNG, O_FRAMES,
    O_FRAME_EVERY, O_PX_PER_M, O_SONAR, O_GUARD, O_LEAVE, O_PAPER, O_HELP, O_SUITE, O_SPLIT,
    O_FAMILY, O_WORLDS, O_FIRST, O_JOBS, O_PNG_FAILURES
};

#define F(f) OPTAB_FIELD(eval_cli_t, f)

static const optab_row_t rows[] = {
    {"rules", 0, O_RULES, OPTAB_STR, "FILE.fcl", F(rules_path),
     .help = "the controller (default: the built-in expert rules)"},
    {"world", 0, O_WORLD, OPTAB_SET, "W", .set = set_world,
     .help = "a world file, a built-in name or gen-SEED (a generated\n"
             "world), or gen:N for gen-1 .. gen-N, gen:A-B for gen-A ..\n"
             "gen-B (a held-out benchmark); repeatable, at most " STR(EVAL_MAX_WORLDS) " in\n"
             "all (default: every built-in test world)"},
    {"seeds", 0, O_SEEDS, OPTAB_COUNT, "N", F(o.seeds), .min = 1, .max = 100000,
     .expect = "a count from 1",
     .help = "simulations per world ({}; 1 with --suite): seeds\n"
             "B+1 .. B+N"},
    {"seed-base", 0, O_SEED_BASE, OPTAB_COUNT, "B", F(o.seed_base), .max = UINT64_MAX,
     .expect = "an unsigned integer", .help = "the B above ({}), so that runs can be split up"},
    {"selector", 0, O_SELECTOR, OPTAB_CHOICE, "KIND", F(o.selector), .choices = selectors,
     .help = "distance (default) or bearing"},
    {"time-limit", 0, O_TIME_LIMIT, OPTAB_NUM, "S", F(o.time_limit), .lo = DBL_MIN,
     .hi = DBL_MAX, .expect = "seconds > 0",
     .help = "simulated seconds per simulation (300)"},
    {"json", 0, O_JSON, OPTAB_FLAG, F(json), .value = 1,
     .help = "one JSON object: {\"worlds\": [...], \"overall\": {...}}"},
    {"png", 0, O_PNG, OPTAB_STR, "DIR", F(o.png_dir),
     .help = "a picture of each world's first simulation, DIR/WORLD.png"},
    {"frames", 0, O_FRAMES, OPTAB_STR, "DIR", F(o.frames_dir),
     .help = "frames of each world's first simulation (seed B+1):\n"
             "DIR/WORLD/frame-00000.png ... every N control steps and\n"
             "at the end (directories made when missing)"},
    {"frame-every", 0, O_FRAME_EVERY, OPTAB_COUNT, "N", F(o.frame_every), .min = 1,
     .max = 1000000, .expect = "1..1000000 steps",
     .help = "control steps between frames ({}, i.e. 1 s)"},
    {"px-per-m", 0, O_PX_PER_M, OPTAB_NUM, "P", F(o.px_per_m), .lo = 1, .hi = 1000,
     .expect = "1..1000", .help = "scale of --png and --frames pictures (40)"},
    {"sonar", 0, O_SONAR, OPTAB_CHOICE, "MODEL", F(o.sonar_model), .choices = sonars,
     .help = "every sonar the exact beam (exact: the nearest surface\n"
             "inside it) or the paper's 3 rays (rays); default: as\n"
             "each world says (exact unless `sensor R sonar exact 0`)"},
    {"guard", 0, O_GUARD, OPTAB_CHOICE, F(o.no_guard), .choices = on_off,
     .help = "the clearance guard (on): the forward speed bounded so\n"
             "that the robot can stop short of what its sonars see"},
    {"leave", 0, O_LEAVE, OPTAB_CHOICE, F(o.no_leave), .choices = on_off,
     .help = "the selector's DistBug leave (on): a wall follower\n"
             "goes back to goal seeking where its sonars see the way\n"
             "to the goal free for long enough to beat its memory"},
    {"paper", 0, O_PAPER, OPTAB_DO, .set = set_paper,
     .help = "the paper's controller in the paper's simulator:\n"
             "--guard off --leave off --sonar rays, and without --rules the\n"
             "hand-written expert rules (rules/expert-hand.fcl, built\n"
             "in), not the revised default"},
    {"help", 'h', O_HELP, OPTAB_HELP, .help = "this text"},
    {.name = "The benchmark suite (docs/suite.md): families of generated worlds, each\n"
             "with disjoint train, validation and test seeds. Learn on train, choose on\n"
             "validation, and score test once, to report it. Figures per family and\n"
             "overall: worlds, runs, success %, runs with a collision (with an obstacle,\n"
             "with a robot), timeouts, path ratio, time, the mean and the smallest true\n"
             "clearance of a run.",
     .kind = OPTAB_HEADING},
    {"suite", 0, O_SUITE, OPTAB_STR, "S", F(suite_args.suite),
     .help = "nav (every family), single, multi, or a suite file"},
    {"split", 0, O_SPLIT, OPTAB_SET, "SPLIT", .set = set_split,
     .help = "train, validation (default) or test"},
    {"family", 0, O_FAMILY, OPTAB_SET, "F", .set = set_family,
     .help = "only this family (repeatable)"},
    {"worlds", 0, O_WORLDS, OPTAB_COUNT, "N", F(suite_args.worlds), .min = 1,
     .max = SUITE_SPLIT_SPAN - 1, .expect = "a count of worlds per family, 1..999999",
     .help = "the first N worlds of each family in the split"},
    {"first", 0, O_FIRST, OPTAB_COUNT, "K", F(suite_args.first), .max = SUITE_SPLIT_SPAN - 1,
     .expect = "how many worlds of each family to skip, 0..999999",
     .help = "skip the first K worlds of each family ({}), e.g. for a\n"
             "second sample of the train split"},
    {"jobs", 0, O_JOBS, OPTAB_COUNT, "J", F(suite_args.jobs), .min = 1, .max = 64,
     .expect = "1..64 threads", .help = "worlds scored at once, one thread each ({})"},
    {"png-failures", 0, O_PNG_FAILURES, OPTAB_STR, "DIR", F(suite_args.png_failures),
     .help = "pictures of each family's first " STR(EVAL_SUITE_PNG_PER_FAMILY)
             " failing worlds"},
};

static const optab_t table = {
    PROG, rows, (int)(sizeof rows / sizeof rows[0]), 18,
    "usage: trainer eval [--rules FILE.fcl] [--world FILE|NAME ...] [--seeds N]\n"
    "                    [--seed-base B] [--selector distance|bearing]\n"
    "                    [--time-limit S] [--json] [--png DIR] [--frames DIR]\n"
    "                    [--frame-every N] [--px-per-m P] [--sonar exact|rays]\n"
    "                    [--guard on|off] [--leave on|off] [--paper]\n"
    "       trainer eval --suite NAME|FILE [--split train|validation|test]\n"
    "                    [--family F ...] [--worlds N] [--first K] [--jobs J]\n"
    "                    [--png-failures DIR] [--rules ...] [--seeds N] [--json] ...\n"
    "\n"
    "Runs the controller with its behaviour selector on every robot of each world\n"
    "(all robots of a world at once, each to its own goal), over N seeds, and\n"
    "reports per world and overall: runs, successes (goal reached without a\n"
    "collision within the time limit), collisions (runs with one), mean path\n"
    "length and mean shortest path of the successful runs, their mean ratio,\n"
    "mean time, and mean clearance (the smallest range reading of a run).\n"
    "Worlds with several robots also get the same figures per robot (rows\n"
    "indented under the world; in JSON a \"robots\" array per world, each\n"
    "{\"robot\": NAME, \"index\": I, \"runs\": ..., the world's other keys}).\n"
    "\n",
    "\n"
    "Exit codes: 0 done, 1 bad rule file, world or suite file, 2 bad command line\n"
    "(an unknown suite, family or split among them), 3 a picture or frame could\n"
    "not be written (each is written atomically: a temporary file renamed into\n"
    "place).\n",
    0, /* no words after the options */
};

static void cli_defaults(eval_cli_t *e, eval_worlds_t *wl)
{
    memset(e, 0, sizeof *e);
    e->o = eval_default_opts();
    e->suite_args.split = SUITE_VALIDATION;
    e->suite_args.jobs = 1;
    e->wl = wl;
}

int eval_cli_parse(eval_cli_t *e, eval_worlds_t *wl, int argc, char **argv)
{
    cli_defaults(e, wl);
    switch (optab_parse(&table, argc, argv, e, e->given, 0)) {
    case OPTAB_GO: break;
    case OPTAB_HELP_ASKED: {
        eval_cli_t defaults;
        cli_defaults(&defaults, wl);
        optab_usage(&table, &defaults, stdout);
        return TRAINER_EXIT_OK;
    }
    default: return TRAINER_EXIT_USAGE;
    }
    trainer_suite_args_t *sa = &e->suite_args;
    sa->seeds_given = e->given[O_SEEDS];
    if (sa->suite == NULL && (e->given[O_SPLIT] || e->given[O_FAMILY] || e->given[O_WORLDS] ||
                              e->given[O_JOBS] || e->given[O_PNG_FAILURES])) {
        fprintf(stderr, PROG ": --split, --family, --worlds, --jobs and --png-failures "
                "go with --suite; expected --suite NAME|FILE too\n");
        return TRAINER_EXIT_USAGE;
    }
    if (sa->suite != NULL && wl->n > 0) {
        fprintf(stderr, PROG ": --suite and --world: expected one of them\n");
        return TRAINER_EXIT_USAGE;
    }
    int builtin = sa->suite == NULL && wl->n == 0;
    for (int i = 0; builtin && world_builtin_names[i] != NULL; i++) {
        if (world_builtin_is_test(world_builtin_names[i])) {
            (void)add_world(wl, world_builtin_names[i]);
        }
    }
    return -1;
}
