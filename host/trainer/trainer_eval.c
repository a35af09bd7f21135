/* trainer_eval.c: `trainer eval`: the full controller (selector on) in the
 * simulator, per world and overall. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/trainer/eval.h"
#include "host/trainer/trainer.h"

#define EVAL_MAX_WORLDS 64

static void eval_usage(FILE *f)
{
    fprintf(f,
            "usage: trainer eval [--rules FILE.fcl] [--world FILE|NAME ...] [--seeds N]\n"
            "                    [--seed-base B] [--selector distance|bearing]\n"
            "                    [--time-limit S] [--json] [--png DIR] [--frames DIR]\n"
            "                    [--frame-every N] [--px-per-m P]\n"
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
            "  --world W          a world file or built-in name; repeatable (default:\n"
            "                     every built-in test world)\n"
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
            "\n"
            "Exit codes: 0 done, 1 bad rule file or world, 2 bad command line.\n");
}

int trainer_eval(int argc, char **argv)
{
    static const struct option opts[] = {
        {"rules", required_argument, NULL, 'r'},   {"world", required_argument, NULL, 'w'},
        {"seeds", required_argument, NULL, 's'},   {"selector", required_argument, NULL, 'S'},
        {"time-limit", required_argument, NULL, 't'}, {"json", no_argument, NULL, 'j'},
        {"png", required_argument, NULL, 'p'},     {"seed-base", required_argument, NULL, 'B'},
        {"frames", required_argument, NULL, 'f'}, {"frame-every", required_argument, NULL, 'F'},
        {"px-per-m", required_argument, NULL, 'P'}, {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    eval_opts_t o = eval_default_opts();
    const char *rules_path = NULL;
    const char *worlds[EVAL_MAX_WORLDS];
    int n_worlds = 0;
    int json = 0;
    char *end;
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'r': rules_path = optarg; break;
        case 'w':
            if (n_worlds == EVAL_MAX_WORLDS) {
                fprintf(stderr, "trainer eval: more than %d worlds\n", EVAL_MAX_WORLDS);
                return TRAINER_EXIT_USAGE;
            }
            worlds[n_worlds++] = optarg;
            break;
        case 's':
            o.seeds = (int)strtol(optarg, &end, 10);
            if (*end != '\0' || o.seeds < 1 || o.seeds > 100000) {
                fprintf(stderr, "trainer eval: --seeds '%s': expected a count from 1\n", optarg);
                return TRAINER_EXIT_USAGE;
            }
            break;
        case 'S':
            if (strcmp(optarg, "distance") == 0) {
                o.selector = NAV_SEL_DISTANCE;
            } else if (strcmp(optarg, "bearing") == 0) {
                o.selector = NAV_SEL_BEARING;
            } else {
                fprintf(stderr, "trainer eval: --selector '%s': expected distance or bearing\n",
                        optarg);
                return TRAINER_EXIT_USAGE;
            }
            break;
        case 't':
            o.time_limit = strtod(optarg, &end);
            if (*end != '\0' || !(o.time_limit > 0)) {
                fprintf(stderr, "trainer eval: --time-limit '%s': expected seconds > 0\n", optarg);
                return TRAINER_EXIT_USAGE;
            }
            break;
        case 'B': {
            unsigned long long b = strtoull(optarg, &end, 10);
            if (*end != '\0' || optarg[0] == '-' || optarg[0] == '\0') {
                fprintf(stderr, "trainer eval: --seed-base '%s': expected an unsigned integer\n",
                        optarg);
                return TRAINER_EXIT_USAGE;
            }
            o.seed_base = (uint64_t)b;
            break;
        }
        case 'j': json = 1; break;
        case 'p': o.png_dir = optarg; break;
        case 'f': o.frames_dir = optarg; break;
        case 'F': {
            long v = strtol(optarg, &end, 10);
            if (*end != '\0' || v < 1 || v > 1000000) {
                fprintf(stderr, "trainer eval: --frame-every '%s': expected 1..1000000 steps\n",
                        optarg);
                return TRAINER_EXIT_USAGE;
            }
            o.frame_every = (int)v;
            break;
        }
        case 'P':
            o.px_per_m = strtod(optarg, &end);
            if (*end != '\0' || !(o.px_per_m >= 1.0 && o.px_per_m <= 1000.0)) {
                fprintf(stderr, "trainer eval: --px-per-m '%s': expected 1..1000\n", optarg);
                return TRAINER_EXIT_USAGE;
            }
            break;
        case 'h': eval_usage(stdout); return TRAINER_EXIT_OK;
        default: eval_usage(stderr); return TRAINER_EXIT_USAGE;
        }
    }
    if (optind != argc) {
        fprintf(stderr, "trainer eval: unexpected argument '%s'\n", argv[optind]);
        return TRAINER_EXIT_USAGE;
    }
    if (n_worlds == 0) {
        for (int i = 0; world_builtin_names[i] != NULL && n_worlds < EVAL_MAX_WORLDS; i++) {
            if (world_builtin_is_test(world_builtin_names[i])) {
                worlds[n_worlds++] = world_builtin_names[i];
            }
        }
    }
    char err[RB_ERR_MAX];
    ctl_rules_t rules;
    rb_file_t *file = NULL;
    if (trainer_load_rules(rules_path, &rules, &file, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return TRAINER_EXIT_INPUT;
    }
    eval_result_t res[EVAL_MAX_WORLDS];
    /* Per robot: WORLD_MAX_ROBOTS results per world, on the heap. */
    eval_result_t *rob = calloc((size_t)n_worlds * WORLD_MAX_ROBOTS, sizeof *rob);
    int n_rob[EVAL_MAX_WORLDS] = {0};
    if (rob == NULL) {
        fprintf(stderr, "trainer eval: out of memory\n");
        free(file);
        return TRAINER_EXIT_INPUT;
    }
    int rc = TRAINER_EXIT_OK;
    for (int i = 0; i < n_worlds && rc == TRAINER_EXIT_OK; i++) {
        world_t w;
        world_init(&w);
        if (world_load_arg(&w, worlds[i], err, sizeof err) != 0 ||
            eval_world_robots(&w, w.name, &rules, &o, &res[i], rob + (size_t)i * WORLD_MAX_ROBOTS,
                              WORLD_MAX_ROBOTS, &n_rob[i], err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            rc = TRAINER_EXIT_INPUT;
        } else if (!json) {
            fprintf(stderr, "\r%d/%d worlds scored ", i + 1, n_worlds);
        }
        world_free(&w);
    }
    if (rc == TRAINER_EXIT_OK) {
        eval_result_t all = eval_overall(res, n_worlds);
        if (json) {
            printf("{\"worlds\": [");
            for (int i = 0; i < n_worlds; i++) {
                printf("%s", i ? ", " : "");
                eval_print_json_robots(stdout, &res[i], rob + (size_t)i * WORLD_MAX_ROBOTS,
                                       n_rob[i]);
            }
            printf("], \"overall\": ");
            eval_print_json(stdout, &all, 1);
            printf("}\n");
        } else {
            fprintf(stderr, "\n");
            eval_print_table(stdout, res, 0, NULL);
            for (int i = 0; i < n_worlds; i++) {
                eval_print_row(stdout, &res[i], 0);
                for (int k = 0; n_rob[i] > 1 && k < n_rob[i]; k++) {
                    eval_print_row(stdout, &rob[(size_t)i * WORLD_MAX_ROBOTS + k], 1);
                }
            }
            eval_print_row(stdout, &all, 0);
        }
    }
    free(rob);
    free(file);
    return rc;
}
