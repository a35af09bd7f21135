/* trainer_eval.c: `trainer eval`: the full controller (selector on) in the
 * simulator, per world and overall. */
#include <getopt.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/simulator/sim.h"
#include "host/simulator/world_gen.h"
#include "host/trainer/eval.h"
#include "host/trainer/eval_suite.h"
#include "host/trainer/trainer.h"
#include "host/trainer/trainer_suite.h"

#define EVAL_MAX_WORLDS 10000

/* The worlds to score: names as given, or made from a gen: range. */
typedef struct {
    const char **name;
    char (*made)[WORLD_NAME_MAX]; /* gen-SEED names of gen: ranges */
    int n, n_made;
} world_list_t;

static int add_world(world_list_t *l, const char *name)
{
    if (l->n == EVAL_MAX_WORLDS) {
        fprintf(stderr, "trainer eval: more than %d worlds; expected at most %d\n",
                EVAL_MAX_WORLDS, EVAL_MAX_WORLDS);
        return -1;
    }
    l->name[l->n++] = name;
    return 0;
}

/* A world name or file, or "gen:N" (gen-1 .. gen-N) or "gen:A-B" (gen-A ..
 * gen-B). */
static int add_world_arg(world_list_t *l, const char *spec)
{
    uint32_t a, b;
    int range = world_gen_parse_range(spec, &a, &b);
    if (range == 0) {
        return add_world(l, spec);
    }
    if (range < 0) {
        fprintf(stderr, "trainer eval: --world '%s': " WORLD_GEN_RANGE_EXPECTED "\n", spec);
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

static void eval_usage(FILE *f)
{
    fprintf(f,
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
            "\n"
            "  --rules FILE.fcl   the controller (default: the built-in expert rules)\n"
            "  --world W          a world file, a built-in name or gen-SEED (a generated\n"
            "                     world), or gen:N for gen-1 .. gen-N, gen:A-B for gen-A ..\n"
            "                     gen-B (a held-out benchmark); repeatable, at most %d in\n"
            "                     all (default: every built-in test world)\n"
            "  --seeds N          simulations per world (5): seeds B+1 .. B+N\n"
            "  --seed-base B      the B above (0), so that runs can be split up\n"
            "  --selector KIND    distance (default) or bearing\n"
            "  --time-limit S     simulated seconds per simulation (300)\n"
            "  --json             one JSON object: {\"worlds\": [...], \"overall\": {...}}\n"
            "  --png DIR          a picture of each world's first simulation, DIR/WORLD.png\n"
            "  --frames DIR       frames of each world's first simulation (seed B+1):\n"
            "                     DIR/WORLD/frame-00000.png ... every N control steps and\n"
            "                     at the end (directories made when missing)\n"
            "  --frame-every N    control steps between frames (10, i.e. 1 s)\n"
            "  --px-per-m P       scale of --png and --frames pictures (40)\n"
            "  --sonar MODEL      every sonar the exact beam (exact: the nearest surface\n"
            "                     inside it) or the paper's 3 rays (rays); default: as\n"
            "                     each world says (exact unless `sensor R sonar exact 0`)\n"
            "  --guard on|off     the clearance guard (on): the forward speed bounded so\n"
            "                     that the robot can stop short of what its sonars see\n"
            "  --leave on|off     the selector's DistBug leave (on): a wall follower\n"
            "                     goes back to goal seeking where its sonars see the way\n"
            "                     to the goal free for long enough to beat its memory\n"
            "  --paper            the paper's controller in the paper's simulator:\n"
            "                     --guard off --leave off --sonar rays, and without --rules the\n"
            "                     hand-written expert rules (rules/expert-hand.fcl, built\n"
            "                     in), not the revised default\n"
            "\n"
            "The benchmark suite (docs/suite.md): families of generated worlds, each\n"
            "with disjoint train, validation and test seeds. Learn on train, choose on\n"
            "validation, and score test once, to report it. Figures per family and\n"
            "overall: worlds, runs, success %%, runs with a collision (with an obstacle,\n"
            "with a robot), timeouts, path ratio, time, the mean and the smallest true\n"
            "clearance of a run.\n"
            "  --suite S          nav (every family), single, multi, or a suite file\n"
            "  --split SPLIT      train, validation (default) or test\n"
            "  --family F         only this family (repeatable)\n"
            "  --worlds N         the first N worlds of each family in the split\n"
            "  --first K          skip the first K worlds of each family (0), e.g. for a\n"
            "                     second sample of the train split\n"
            "  --jobs J           worlds scored at once, one thread each (1)\n"
            "  --png-failures DIR pictures of each family's first %d failing worlds\n"
            "  --seeds N          simulations per world (1 with --suite)\n"
            "\n"
            "Exit codes: 0 done, 1 bad rule file, world or suite file, 2 bad command line\n"
            "(an unknown suite, family or split among them), 3 a picture or frame could\n"
            "not be written (each is written atomically: a temporary file renamed into\n"
            "place).\n",
            EVAL_MAX_WORLDS, EVAL_SUITE_PNG_PER_FAMILY);
}

/* The command line's values. */
typedef struct {
    eval_opts_t o;
    const char *rules_path;
    int paper; /* --paper: without --rules, the hand-written rules */
    int json;
    trainer_suite_args_t suite_args;
} eval_cli_t;

static const struct option eval_options[] = {
    {"rules", required_argument, NULL, 'r'},   {"world", required_argument, NULL, 'w'},
    {"seeds", required_argument, NULL, 's'},   {"selector", required_argument, NULL, 'S'},
    {"time-limit", required_argument, NULL, 't'}, {"json", no_argument, NULL, 'j'},
    {"png", required_argument, NULL, 'p'},     {"seed-base", required_argument, NULL, 'B'},
    {"frames", required_argument, NULL, 'f'}, {"frame-every", required_argument, NULL, 'F'},
    {"px-per-m", required_argument, NULL, 'P'}, {"help", no_argument, NULL, 'h'},
    {"sonar", required_argument, NULL, 'M'},   {"guard", required_argument, NULL, 'G'},
    {"leave", required_argument, NULL, 'L'},    {"paper", no_argument, NULL, 'A'},
    TRAINER_SUITE_OPTIONS,
    {NULL, 0, NULL, 0},
};

/* One option c with its value arg: 0 taken, 1 --help printed, -1 reported. */
static int eval_opt(eval_cli_t *e, world_list_t *wl, int c, const char *arg)
{
    char *end;
    switch (c) {
    case 'r': e->rules_path = arg; break;
    case 'w':
        if (add_world_arg(wl, arg) != 0) {
            return -1;
        }
        break;
    case 's':
        e->suite_args.seeds_given = 1;
        e->o.seeds = (int)strtol(arg, &end, 10);
        if (*end != '\0' || e->o.seeds < 1 || e->o.seeds > 100000) {
            fprintf(stderr, "trainer eval: --seeds '%s': expected a count from 1\n", arg);
            return -1;
        }
        break;
    case 'S':
        if (strcmp(arg, "distance") == 0) {
            e->o.selector = NAV_SEL_DISTANCE;
        } else if (strcmp(arg, "bearing") == 0) {
            e->o.selector = NAV_SEL_BEARING;
        } else {
            fprintf(stderr, "trainer eval: --selector '%s': expected distance or bearing\n",
                    arg);
            return -1;
        }
        break;
    case 't':
        e->o.time_limit = strtod(arg, &end);
        if (*end != '\0' || !(e->o.time_limit > 0)) {
            fprintf(stderr, "trainer eval: --time-limit '%s': expected seconds > 0\n", arg);
            return -1;
        }
        break;
    case 'B': {
        unsigned long long b = strtoull(arg, &end, 10);
        if (*end != '\0' || arg[0] == '-' || arg[0] == '\0') {
            fprintf(stderr, "trainer eval: --seed-base '%s': expected an unsigned integer\n",
                    arg);
            return -1;
        }
        e->o.seed_base = (uint64_t)b;
        break;
    }
    case 'j': e->json = 1; break;
    case 'G':
        if (ctl_parse_on_off("trainer eval", "guard", arg, &e->o.no_guard) != 0) {
            return -1;
        }
        break;
    case 'L':
        if (ctl_parse_on_off("trainer eval", "leave", arg, &e->o.no_leave) != 0) {
            return -1;
        }
        break;
    case 'A':
        e->paper = 1;
        e->o.no_guard = 1;
        e->o.no_leave = 1;
        e->o.sonar_model = SIM_SONAR_RAYS;
        break;
    case 'M':
        if (strcmp(arg, "exact") == 0 || strcmp(arg, "rays") == 0) {
            e->o.sonar_model = arg[0] == 'e' ? SIM_SONAR_EXACT : SIM_SONAR_RAYS;
        } else {
            fprintf(stderr, "trainer eval: --sonar '%s': expected exact or rays\n", arg);
            return -1;
        }
        break;
    case 'p': e->o.png_dir = arg; break;
    case 'f': e->o.frames_dir = arg; break;
    case 'F': {
        long v = strtol(arg, &end, 10);
        if (*end != '\0' || v < 1 || v > 1000000) {
            fprintf(stderr, "trainer eval: --frame-every '%s': expected 1..1000000 steps\n",
                    arg);
            return -1;
        }
        e->o.frame_every = (int)v;
        break;
    }
    case 'P':
        e->o.px_per_m = strtod(arg, &end);
        if (*end != '\0' || !(e->o.px_per_m >= 1.0 && e->o.px_per_m <= 1000.0)) {
            fprintf(stderr, "trainer eval: --px-per-m '%s': expected 1..1000\n", arg);
            return -1;
        }
        break;
    case 'h': eval_usage(stdout); return 1;
    case 1001: case 1002: case 1003: case 1004: case 1005: case 1006: case 1007:
        if (trainer_suite_arg(&e->suite_args, c, arg) != 0) {
            return -1;
        }
        break;
    default: eval_usage(stderr); return -1;
    }
    return 0;
}

/* The command line: -1 to go on, else the exit code. */
static int eval_parse(int argc, char **argv, world_list_t *wl, eval_cli_t *e)
{
    memset(e, 0, sizeof *e);
    e->o = eval_default_opts();
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, "h", eval_options, NULL)) != -1) {
        int r = eval_opt(e, wl, c, optarg);
        if (r != 0) {
            return r > 0 ? TRAINER_EXIT_OK : TRAINER_EXIT_USAGE;
        }
    }
    if (optind != argc) {
        fprintf(stderr, "trainer eval: unexpected argument '%s'\n", argv[optind]);
        return TRAINER_EXIT_USAGE;
    }
    const trainer_suite_args_t *sa = &e->suite_args;
    if (sa->suite == NULL && (sa->split || sa->n_family || sa->worlds || sa->jobs ||
                              sa->png_failures)) {
        fprintf(stderr, "trainer eval: --split, --family, --worlds, --jobs and --png-failures "
                "go with --suite; expected --suite NAME|FILE too\n");
        return TRAINER_EXIT_USAGE;
    }
    if (sa->suite != NULL && wl->n > 0) {
        fprintf(stderr, "trainer eval: --suite and --world: expected one of them\n");
        return TRAINER_EXIT_USAGE;
    }
    return -1;
}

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
static int score_world(const world_list_t *wl, int i, const ctl_rules_t *rules,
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
static int score_worlds(const world_list_t *wl, const ctl_rules_t *rules, const eval_opts_t *o,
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
static int trainer_eval_worlds(int argc, char **argv, world_list_t *wl)
{
    eval_cli_t e;
    int rc = eval_parse(argc, argv, wl, &e);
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
    if (wl->n == 0) {
        for (int i = 0; world_builtin_names[i] != NULL; i++) {
            if (world_builtin_is_test(world_builtin_names[i])) {
                (void)add_world(wl, world_builtin_names[i]);
            }
        }
    }
    rc = score_worlds(wl, &rules, &e.o, e.json);
    free(file);
    return rc;
}

int trainer_eval(int argc, char **argv)
{
    world_list_t wl = {calloc(EVAL_MAX_WORLDS, sizeof(const char *)),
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
