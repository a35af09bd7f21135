/* sim_cmd_png.c: ./sim png: a picture of a world with its robots' starts,
 * goals and shortest paths. */
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/num.h"
#include "host/simulator/path.h"
#include "host/simulator/render.h"
#include "host/simulator/sim_cmds.h"

#define MAX_PATH_POINTS 4096

static const char *usage =
    "usage: sim png --world FILE|NAME -o FILE.png [--px-per-m P] [--radius R] [--no-paths]\n";

static void help(void)
{
    printf("%s\n"
           "Draws the world (bounds, a 1 m grid, obstacles), every robot at its start pose,\n"
           "its goal (an X) and its shortest collision-free path (dashed) for a disc of the\n"
           "robot's circumscribed radius (--radius R: that radius for every robot instead),\n"
           "and prints each path's length. NAME is a built-in world (sim --list-worlds);\n"
           "anything else is a file. --px-per-m defaults to 40 (%g..%g). The PNG is written\n"
           "atomically (a device, FIFO or - in place; a symbolic link to its target).\n\n"
           "exit codes: 0 the picture was written (also when a robot has no path), 1 bad\n"
           "input (a world that does not parse or validate), 2 usage, 3 the picture could\n"
           "not be written.\n",
           usage, RENDER_MIN_SCALE, RENDER_MAX_SCALE);
}

int sim_cmd_png(int argc, char **argv)
{
    const char *world_arg = NULL, *out = NULL;
    double scale = 40.0, radius = 0.0;
    int paths = 1;
    enum { O_WORLD = 256, O_PX, O_RADIUS, O_NO_PATHS };
    static const struct option opts[] = {
        {"world", required_argument, NULL, O_WORLD}, {"output", required_argument, NULL, 'o'},
        {"px-per-m", required_argument, NULL, O_PX}, {"radius", required_argument, NULL, O_RADIUS},
        {"no-paths", no_argument, NULL, O_NO_PATHS}, {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    char range[64];
    snprintf(range, sizeof range, "%g..%g pixels per metre", RENDER_MIN_SCALE, RENDER_MAX_SCALE);
    optind = 1;
    opterr = 0;
    for (int c; (c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1;) {
        switch (c) {
        case 'h': help(); return SIM_EXIT_OK;
        case O_WORLD: world_arg = optarg; break;
        case 'o': out = optarg; break;
        case O_NO_PATHS: paths = 0; break;
        case O_PX:
            if (num_opt_double("sim: png", "--px-per-m", optarg, RENDER_MIN_SCALE,
                               RENDER_MAX_SCALE, range, &scale) != 0) {
                return SIM_EXIT_USAGE;
            }
            break;
        case O_RADIUS:
            if (num_opt_double("sim: png", "--radius", optarg, 0.001, 100.0, "0.001..100 m",
                               &radius) != 0) {
                return SIM_EXIT_USAGE;
            }
            break;
        default: return sim_opt_bad("sim: png", c, argv, usage);
        }
    }
    if (optind < argc) {
        fprintf(stderr, "sim: png: unexpected '%s'\n%s", argv[optind], usage);
        return SIM_EXIT_USAGE;
    }
    if (!world_arg || !out) {
        fprintf(stderr, "sim: png: %s\n%s", !world_arg ? "no --world" : "no -o FILE.png", usage);
        return SIM_EXIT_USAGE;
    }
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_load_arg(&w, world_arg, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return SIM_EXIT_INPUT;
    }
    render_t *r = render_begin(&w, scale, err, sizeof err);
    if (!r) {
        fprintf(stderr, "sim: png: %s\n", err);
        world_free(&w);
        return SIM_EXIT_INPUT;
    }
    double *xy = malloc(2 * MAX_PATH_POINTS * sizeof *xy);
    if (!xy) {
        fprintf(stderr, "sim: png: out of memory\n");
        render_end(r);
        world_free(&w);
        return SIM_EXIT_INPUT;
    }
    for (int i = 0; i < w.n_robots; i++) {
        const world_robot *wr = &w.robot[i];
        double rad = radius > 0.0 ? radius : wr->desc.radius;
        double straight = hypot(wr->goal_x - wr->x, wr->goal_y - wr->y);
        char label[RENDER_LABEL_MAX];
        if (paths) {
            double len = 0.0;
            int n = 0;
            int pr = path_shortest(&w, rad, wr->x, wr->y, wr->goal_x, wr->goal_y, &len, xy, &n,
                                   MAX_PATH_POINTS);
            if (pr == PATH_OK) {
                render_path_dashed(r, xy, n < MAX_PATH_POINTS ? n : MAX_PATH_POINTS, i, NULL);
                snprintf(label, sizeof label, "%s: shortest %.2f m", wr->name, len);
                printf("robot %s: shortest path %.3f m (straight line %.3f m, %d corners), disc "
                       "radius %.3f m\n",
                       wr->name, len, straight, n - 2, rad);
            } else {
                const char *why = "out of memory or too many obstacles";
                if (pr == PATH_NONE) {
                    double l0;
                    if (path_shortest(&w, rad, wr->x, wr->y, wr->x, wr->y, &l0, NULL, NULL, 0) !=
                        PATH_OK) {
                        why = "the start is not free";
                    } else if (path_shortest(&w, rad, wr->goal_x, wr->goal_y, wr->goal_x,
                                             wr->goal_y, &l0, NULL, NULL, 0) != PATH_OK) {
                        why = "the goal is not free";
                    } else {
                        why = "no way between start and goal";
                    }
                }
                snprintf(label, sizeof label, "%s: no path", wr->name);
                printf("robot %s: no path for a disc of radius %.3f m: %s\n", wr->name, rad, why);
            }
        } else {
            snprintf(label, sizeof label, "%s", wr->name);
        }
        render_start_goal(r, i);
        render_robot(r, i, wr->x, wr->y, wr->deg * M_PI / 180.0);
        render_label(r, i, label);
    }
    char cap[160];
    snprintf(cap, sizeof cap, "world %s   %g x %g m   %d obstacles", w.name, w.width, w.height,
             w.n_obj);
    render_caption(r, cap);
    int rc = render_save_png(r, out, err, sizeof err);
    if (rc != 0) {
        fprintf(stderr, "sim: png: %s\n", err);
    }
    free(xy);
    render_end(r);
    world_free(&w);
    return rc == 0 ? SIM_EXIT_OK : SIM_EXIT_IO;
}
