/* sim_cmd_run.c: ./sim run: a world driven by the demonstration goal seeker. */
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/num.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_cmds.h"
#include "host/simulator/sim_demo.h"
#include "host/simulator/render.h"

static const char *usage =
    "usage: sim run --world FILE|NAME [--seed S] [--steps N] [--dt SECONDS]\n"
    "       " RENDER_RUN_USAGE "\n";

int sim_cmd_run(int argc, char **argv)
{
    enum { O_WORLD = 256, O_SEED, O_STEPS, O_DT };
    static const struct option opts[] = {
        {"world", required_argument, NULL, O_WORLD}, {"seed", required_argument, NULL, O_SEED},
        {"steps", required_argument, NULL, O_STEPS}, {"dt", required_argument, NULL, O_DT},
        RENDER_RUN_OPTIONS,                          {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *world_arg = NULL;
    uint64_t seed = 1, steps = 3000;
    double dt = 0.1;
    render_run_t rr = RENDER_RUN_INIT; /* --png, --frames, ...: render.h */
    char name[32];
    optind = 1;
    opterr = 0;
    for (int c, li = -1; (c = getopt_long(argc, argv, ":h", opts, &li)) != -1; li = -1) {
        switch (c) {
        case 'h': printf("%s", usage); return SIM_EXIT_OK;
        case O_WORLD: world_arg = optarg; break;
        case O_SEED:
            if (num_opt_u64("sim: run", "--seed", optarg, 0, UINT64_MAX, "an unsigned integer",
                            &seed) != 0) {
                return SIM_EXIT_USAGE;
            }
            break;
        case O_STEPS:
            if (num_opt_u64("sim: run", "--steps", optarg, 1, 100000000, "1..100000000 steps",
                            &steps) != 0) {
                return SIM_EXIT_USAGE;
            }
            break;
        case O_DT:
            if (num_opt_double("sim: run", "--dt", optarg, 0.001, 1.0, "0.001..1 seconds", &dt) !=
                0) {
                return SIM_EXIT_USAGE;
            }
            break;
        case RENDER_RUN_OPT:
            snprintf(name, sizeof name, "--%s", opts[li].name);
            if (render_run_arg(&rr, name, optarg) < 0) {
                return SIM_EXIT_USAGE;
            }
            break;
        default: return sim_opt_bad("sim: run", c, argv, usage);
        }
    }
    if (optind < argc) {
        fprintf(stderr, "sim: run: unexpected '%s'\n%s", argv[optind], usage);
        return SIM_EXIT_USAGE;
    }
    if (!world_arg) {
        fprintf(stderr, "sim: run: no --world\n%s", usage);
        return SIM_EXIT_USAGE;
    }
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_load_arg(&w, world_arg, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return SIM_EXIT_INPUT;
    }
    sim_t *s = sim_create(&w, seed, NULL);
    if (!s) {
        fprintf(stderr, "sim: run: cannot create the simulation (out of memory)\n");
        world_free(&w);
        return SIM_EXIT_INPUT;
    }
    int n = sim_n_robots(s);
    double *t_goal = malloc(sizeof(double) * (size_t)(n ? n : 1));
    for (int i = 0; i < n; i++) {
        t_goal[i] = -1.0;
    }
    uint64_t k;
    for (k = 0; k < steps; k++) {
        render_run_step(&rr, s);
        int all = 1;
        for (int i = 0; i < n; i++) {
            const world_robot *r = sim_robot(s, i);
            hal_frame f;
            sim_frame(s, i, &f);
            int at = 0;
            hal_cmd c = sim_demo_control(&r->desc, &f, r->goal_x, r->goal_y, &at);
            if (at && t_goal[i] < 0.0) {
                t_goal[i] = sim_time(s);
            }
            all &= t_goal[i] >= 0.0;
            sim_set_cmd(s, i, &c);
        }
        if (all && n > 0) {
            break;
        }
        sim_step(s, dt);
    }
    printf("world %s, seed %" PRIu64 ", %" PRIu64 " steps of %g s (%.1f s simulated)\n", w.name,
           seed, sim_steps(s), dt, sim_time(s));
    for (int i = 0; i < n; i++) {
        const world_robot *r = sim_robot(s, i);
        sim_pose p = sim_truth_pose(s, i);
        double gd = hypot(r->goal_x - p.x, r->goal_y - p.y);
        if (t_goal[i] >= 0.0) {
            printf("robot %s (%s): goal reached at %.1f s", r->name, r->desc.model, t_goal[i]);
        } else {
            printf("robot %s (%s): goal not reached", r->name, r->desc.model);
        }
        printf(", path %.2f m, collisions %" PRIu32 ", final (%.2f, %.2f, %.0f deg), %.2f m from "
               "the goal\n",
               sim_distance(s, i), sim_collisions(s, i), p.x, p.y, p.theta * 180.0 / M_PI, gd);
    }
    /* --png and --frames: the pictures that could not be written */
    int rc = render_run_end(&rr, s) == 0 ? SIM_EXIT_OK : SIM_EXIT_IO;
    free(t_goal);
    sim_destroy(s);
    world_free(&w);
    return rc;
}
