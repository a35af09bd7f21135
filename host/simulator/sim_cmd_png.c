/* sim_cmd_png.c: ./sim png: a picture of a world with its robots' starts,
 * goals and shortest paths. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

static int parse_double(const char *s, double lo, double hi, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end || !(v >= lo && v <= hi)) {
        return -1;
    }
    *out = v;
    return 0;
}

int sim_cmd_png(int argc, char **argv)
{
    const char *world_arg = NULL, *out = NULL;
    double scale = 40.0, radius = 0.0;
    int paths = 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            help();
            return SIM_EXIT_OK;
        } else if (strcmp(a, "--no-paths") == 0) {
            paths = 0;
            continue;
        } else if (!v) {
            fprintf(stderr, "sim: png: %s '%s'\n%s",
                    a[0] == '-' ? "missing value after" : "unexpected", a, usage);
            return SIM_EXIT_USAGE;
        } else if (strcmp(a, "--world") == 0) {
            world_arg = v;
        } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
            out = v;
        } else if (strcmp(a, "--px-per-m") == 0) {
            if (parse_double(v, RENDER_MIN_SCALE, RENDER_MAX_SCALE, &scale) != 0) {
                fprintf(stderr, "sim: png: --px-per-m '%s' is not in %g..%g\n%s", v,
                        RENDER_MIN_SCALE, RENDER_MAX_SCALE, usage);
                return SIM_EXIT_USAGE;
            }
        } else if (strcmp(a, "--radius") == 0) {
            if (parse_double(v, 0.001, 100.0, &radius) != 0) {
                fprintf(stderr, "sim: png: --radius '%s' is not in 0.001..100 m\n%s", v, usage);
                return SIM_EXIT_USAGE;
            }
        } else {
            fprintf(stderr, "sim: png: unexpected '%s'\n%s", a, usage);
            return SIM_EXIT_USAGE;
        }
        i++;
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
