/*
 * bench_sim.c: simulator throughput. Control steps per second (one step =
 * a frame per robot with every sensor on, a command per robot, and
 * sim_step(0.1 s) with its physics sub-steps) for 1, 4, 16 and 64 Pioneers
 * and for 1 Labmate; robot-steps per second (control steps/s x robots);
 * the multiple of real time (10 Hz control: one step is 0.1 s simulated);
 * and each robot's cost relative to the 1-Pioneer case (1.00 = linear
 * scaling: the cost of a step grows in proportion to the robot count).
 *
 * The world grows with the robot count so that the density of robots and
 * obstacles stays constant: tiles of 40 x 40 m, each with a 10 x 10 grid
 * of obstacles and up to 4 robots on the tile's bottom row (x = 4, 8, 12,
 * 16 m, y = 4 m) whose goals cross on the top row (x = 36, 32, 28, 24 m,
 * y = 36 m); the tiles are laid out in a square (1 and 4 robots: one tile,
 * 40 x 40 m; 16: 2 x 2 tiles, 80 x 80 m; 64: 4 x 4 tiles, 160 x 160 m).
 * Robots drive with the demonstration goal seeker and shuttle: on reaching
 * the goal they head back to the start, so every case measures moving
 * robots. --packed puts every robot into one 40 x 40 m tile instead (the
 * old layout, 8 robots per row 4 m apart, goals mirrored through the
 * centre: 64 robots jam in the middle and the physics of the pile-up
 * dominates).
 *
 * Times are the process's CPU time, so a loaded machine slows the figures
 * less than wall time would. Prints figures only; no pass/fail.
 *
 * usage: bench_sim [--packed] [--steps N] [SECONDS_PER_CASE [CASE]]
 *        (default 1.0 s per case, every case; CASE 1..5 runs only that
 *        one; --steps N runs exactly N control steps per case, for
 *        instruction counts under valgrind --tool=callgrind)
 */
#include <float.h>
#include <getopt.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "host/io/num.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_demo.h"

#define TILE 40.0 /* m */
#define PER_TILE 4

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The obstacles of the tile whose lower left corner is (ox, oy). */
static int add_tile(world_t *w, double ox, double oy)
{
    for (int i = 0; i < 10; i++) {
        for (int j = 0; j < 10; j++) {
            world_obj o = {.kind = (i + j) % 2 ? WORLD_BOX : WORLD_CIRCLE,
                           .c = {ox + 2.0 + 4.0 * i, oy + 2.0 + 4.0 * j}, .w = 0.8, .h = 0.5,
                           .deg = 10.0 * i, .r = 0.3};
            if (world_add_obj(w, &o) != 0) {
                return -1;
            }
        }
    }
    return 0;
}

/* n robots: in tiles of PER_TILE (constant density), or all in one tile. */
static int build(world_t *w, int n, const char *model, int packed)
{
    world_init(w);
    snprintf(w->name, sizeof w->name, "bench");
    int tiles = packed ? 1 : (n + PER_TILE - 1) / PER_TILE;
    int side = 1;
    while (side * side < tiles) {
        side++;
    }
    w->width = TILE * side;
    w->height = TILE * side;
    for (int ty = 0; ty < side; ty++) {
        for (int tx = 0; tx < side; tx++) {
            if (add_tile(w, TILE * tx, TILE * ty) != 0) {
                return -1;
            }
        }
    }
    for (int k = 0; k < n; k++) {
        char name[16];
        snprintf(name, sizeof name, "r%d", k);
        int slot = packed ? k : k % PER_TILE, tile = packed ? 0 : k / PER_TILE;
        double ox = TILE * (tile % side), oy = TILE * (tile / side);
        double x = 4.0 + 4.0 * (slot % 8), y = 4.0 + 4.0 * (slot / 8);
        if (world_add_robot(w, name, model, ox + x, oy + y, 45.0 * k, ox + TILE - x,
                            oy + TILE - y) < 0) {
            return -1;
        }
    }
    char err[WORLD_ERR_MAX];
    if (world_validate(w, "bench", err, sizeof err) != 0) {
        fprintf(stderr, "bench_sim: %s\n", err);
        return -1;
    }
    return 0;
}

/* Robot-steps per second, or -1. */
static double run_case(const char *label, int n, const char *model, int packed, double seconds,
                       long fixed_steps, double ref)
{
    world_t w;
    if (build(&w, n, model, packed) != 0) {
        fprintf(stderr, "bench_sim: cannot build the world for %s\n", label);
        world_free(&w);
        return -1.0;
    }
    sim_t *s = sim_create(&w, 42, NULL);
    double *ends = malloc(sizeof *ends * 4 * (size_t)n); /* start x, y, goal x, y */
    if (!s || !ends) {
        sim_destroy(s);
        free(ends);
        world_free(&w);
        return -1.0;
    }
    for (int i = 0; i < n; i++) {
        const world_robot *r = sim_robot(s, i);
        ends[4 * i + 0] = r->x;
        ends[4 * i + 1] = r->y;
        ends[4 * i + 2] = r->goal_x;
        ends[4 * i + 3] = r->goal_y;
    }
    hal_frame f;
    long steps = 0;
    double t0 = cpu_now(), t1 = t0;
    while (fixed_steps > 0 ? steps < fixed_steps : t1 - t0 < seconds) {
        for (int b = 0; b < 100 && (fixed_steps <= 0 || steps < fixed_steps); b++) {
            for (int i = 0; i < n; i++) {
                const world_robot *r = sim_robot(s, i);
                int at_goal = 0;
                sim_frame(s, i, &f);
                hal_cmd c = sim_demo_control(&r->desc, &f, r->goal_x, r->goal_y, &at_goal);
                if (at_goal) { /* shuttle: head for the other end */
                    int back = r->goal_x == ends[4 * i + 2] && r->goal_y == ends[4 * i + 3];
                    sim_set_goal(s, i, ends[4 * i + (back ? 0 : 2)], ends[4 * i + (back ? 1 : 3)]);
                }
                sim_set_cmd(s, i, &c);
            }
            sim_step(s, 0.1);
            steps++;
        }
        t1 = cpu_now();
    }
    double rate = steps / (t1 - t0), per_robot = rate * n;
    printf("%-14s %8.0f control steps/s %9.0f robot-steps/s %8.0fx real time", label, rate,
           per_robot, rate * 0.1);
    if (ref > 0.0) {
        printf("  %5.2fx per-robot cost of 1", ref / per_robot);
    }
    printf("\n");
    sim_destroy(s);
    free(ends);
    world_free(&w);
    return per_robot;
}

static int usage(void)
{
    fprintf(stderr, "usage: bench_sim [--packed] [--steps N] [SECONDS_PER_CASE [CASE]]\n");
    return 2;
}

int main(int argc, char **argv)
{
    static const struct option opts[] = {
        {"packed", no_argument, NULL, 'p'}, {"steps", required_argument, NULL, 's'},
        {"help", no_argument, NULL, 'h'},   {NULL, 0, NULL, 0},
    };
    int packed = 0;
    long fixed_steps = 0;
    double seconds = 1.0;
    int only = 0;
    uint64_t steps;
    for (int c; (c = getopt_long(argc, argv, "h", opts, NULL)) != -1;) {
        switch (c) {
        case 'h':
            printf("usage: bench_sim [--packed] [--steps N] [SECONDS_PER_CASE [CASE]]\n"
                   "  SECONDS_PER_CASE  CPU seconds per case (1.0)\n"
                   "  CASE              1..5: only that case (1, 4, 16, 64 Pioneers, 1 Labmate)\n"
                   "  --steps N         exactly N control steps per case instead\n"
                   "  --packed          every robot in one 40 x 40 m world (constant area)\n"
                   "exit status: 0, 1 when a case failed, 2 on bad arguments\n");
            return 0;
        case 'p': packed = 1; break;
        case 's':
            if (num_opt_u64("bench_sim", "--steps", optarg, 1, LONG_MAX, "a count of steps",
                            &steps) != 0) {
                return usage();
            }
            fixed_steps = (long)steps;
            break;
        default: return usage();
        }
    }
    if (optind < argc && num_opt_double("bench_sim", "SECONDS_PER_CASE", argv[optind++],
                                        DBL_TRUE_MIN, DBL_MAX, "seconds > 0", &seconds) != 0) {
        return usage();
    }
    if (optind < argc &&
        num_opt_int("bench_sim", "CASE", argv[optind++], 1, 5, "1..5", &only) != 0) {
        return usage();
    }
    if (optind < argc) {
        return usage();
    }
    sim_def d = sim_default_def();
    printf("bench_sim: 10 Hz control (0.1 s per step), physics sub-step %g s, every sensor on, "
           "exact sonar beams (the default), %s\n",
           d.physics_dt,
           packed ? "every robot in one 40 x 40 m world"
                  : "40 x 40 m of world per 4 robots (constant density)");
    static const struct {
        const char *label;
        int n;
        const char *model;
    } cases[] = {
        {"1 pioneer2dx", 1, "pioneer2dx"},   {"4 pioneer2dx", 4, "pioneer2dx"},
        {"16 pioneer2dx", 16, "pioneer2dx"}, {"64 pioneer2dx", 64, "pioneer2dx"},
        {"1 labmate", 1, "labmate"},
    };
    int rc = 0;
    double ref = 0.0;
    for (int i = 0; i < 5; i++) {
        if (only == 0 || only == i + 1) {
            int pioneer = strcmp(cases[i].model, "pioneer2dx") == 0;
            double r = run_case(cases[i].label, cases[i].n, cases[i].model, packed, seconds,
                                fixed_steps, pioneer && i > 0 ? ref : 0.0);
            if (r < 0.0) {
                rc = 1;
            } else if (i == 0) {
                ref = r;
            }
        }
    }
    return rc;
}
