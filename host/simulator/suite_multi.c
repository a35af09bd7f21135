/* suite_multi.c: the suite's families of several robots (suite_fam.h):
 * encounters that only a convention, not the walls, can resolve. */
#include <stdio.h>

#include "host/simulator/suite_fam.h"

static const char *robot_name(int i, char buf[8])
{
    snprintf(buf, 8, "r%d", i + 1);
    return buf;
}

int suite_fam_head_on(world_t *w, gen_rng *g)
{
    /* the bounds are the corridor's walls */
    w->width = gen_uni(g, 8.0, 12.0);
    w->height = gen_uni(g, 1.6, 3.0);
    double c = w->height / 2, x0 = gen_uni(g, 0.7, 1.0), x1 = w->width - gen_uni(g, 0.7, 1.0);
    double lane = 0.1 * (w->height - 1.6); /* nearly symmetric: at most 0.14 m off centre */
    double a = c + gen_uni(g, -lane, lane), b = c + gen_uni(g, -lane, lane);
    int rc = gen_robot(w, "r1", SUITE_PIONEER, x0, a, gen_uni(g, -10, 10), x1, b);
    return rc | gen_robot(w, "r2", SUITE_PIONEER, x1, b, 180.0 + gen_uni(g, -10, 10), x0, a);
}

int suite_fam_junction(world_t *w, gen_rng *g)
{
    double cw = gen_uni(g, 2.0, 3.0), arm = gen_uni(g, 3.5, 5.0);
    double s = 2 * arm + cw;
    w->width = w->height = s;
    int rc = 0;
    for (int k = 0; k < 4; k++) { /* the four blocks between the arms */
        double cx = (k & 1) ? s - arm / 2 : arm / 2, cy = (k & 2) ? s - arm / 2 : arm / 2;
        rc |= gen_box(w, cx, cy, arm, arm, 0.0);
    }
    /* arms east, north, west, south: (direction into the junction) */
    static const double in_dir[4][2] = {{-1, 0}, {0, -1}, {1, 0}, {0, 1}};
    /* which arms start a robot: all four, all but one, or two (head-on
     * through the junction or at right angles) */
    int n = gen_int(g, 2, 4), first = gen_int(g, 0, 3), arms[4];
    for (int i = 0; i < 4; i++) {
        arms[i] = (first + i) % 4;
    }
    if (n == 2 && gen_int(g, 0, 1)) {
        arms[1] = (first + 2) % 4;
    }
    double c = s / 2, reach = c - 0.8;
    for (int i = 0; i < n; i++) {
        double dx = in_dir[arms[i]][0], dy = in_dir[arms[i]][1], lat = gen_uni(g, -0.15, 0.15);
        double sx = c - dx * reach - dy * lat, sy = c - dy * reach + dx * lat;
        double deg = atan2(dy, dx) * (180.0 / M_PI) + gen_uni(g, -10, 10);
        char nm[8];
        rc |= gen_robot(w, robot_name(i, nm), SUITE_PIONEER, sx, sy, deg, c + dx * reach,
                          c + dy * reach);
    }
    return rc;
}

int suite_fam_swap(world_t *w, gen_rng *g)
{
    double s = gen_uni(g, 8.0, 10.0), c = s / 2, rad = c - gen_uni(g, 0.9, 1.3);
    w->width = w->height = s;
    int n = gen_int(g, 4, 8), rc = 0;
    double phase = gen_uni(g, 0.0, 2 * M_PI);
    for (int i = 0; i < n; i++) {
        double a = phase + 2 * M_PI * i / n;
        double deg = a * (180.0 / M_PI) + 180.0 + gen_uni(g, -10, 10);
        char nm[8];
        rc |= gen_robot(w, robot_name(i, nm), SUITE_PIONEER, c + rad * cos(a), c + rad * sin(a),
                          deg, c - rad * cos(a), c - rad * sin(a));
    }
    return rc;
}

int suite_fam_overtake(world_t *w, gen_rng *g)
{
    /* r1 stops mid-corridor off the centre line; r2 comes from behind and
     * must pass it on the wide side */
    w->width = gen_uni(g, 10.0, 14.0);
    w->height = gen_uni(g, 1.8, 2.8);
    double h = w->height, side = gen_int(g, 0, 1) ? 1.0 : -1.0;
    double park_y = h / 2 + side * (h / 2 - 0.45 - gen_uni(g, 0.0, 0.1));
    double park_x = w->width * gen_uni(g, 0.45, 0.55);
    int rc = gen_robot(w, "r1", SUITE_PIONEER, gen_uni(g, 2.6, 3.2), h / 2, gen_uni(g, -5, 5),
                         park_x, park_y);
    return rc | gen_robot(w, "r2", SUITE_PIONEER, 0.8, h / 2 + gen_uni(g, -0.1, 0.1),
                            gen_uni(g, -5, 5), w->width - 0.8, h / 2);
}
