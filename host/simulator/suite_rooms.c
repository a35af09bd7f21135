/* suite_rooms.c: the suite's families of rooms, corridors and traps
 * (suite_fam.h). Lengths in metres; the travel runs along +x. */
#include "host/simulator/suite_fam.h"

#define WALL_T 0.1 /* interior wall thickness */

/* A start near x = 0 and a goal near the far end, each at height y. */
static int one_robot(world_t *w, gen_rng *g, double sy, double gy)
{
    double sx = gen_uni(g, 0.7, 1.2), gx = w->width - gen_uni(g, 0.7, 1.2);
    return gen_robot(w, "r1", SUITE_PIONEER, sx, sy, gen_uni(g, -60.0, 60.0), gx, gy);
}

/* An upright wall along y at x from y0 to y1, with a door [d0, d1]. */
static int wall_with_door(world_t *w, double x, double y0, double y1, double d0, double d1)
{
    int rc = gen_box(w, x, (y0 + d0) / 2, WALL_T, d0 - y0, 0.0);
    return rc | gen_box(w, x, (d1 + y1) / 2, WALL_T, y1 - d1, 0.0);
}

int suite_fam_doors(world_t *w, gen_rng *g)
{
    int rooms = gen_int(g, 2, 3);
    double len = gen_uni(g, 3.5, 5.0), h = gen_uni(g, 4.0, 7.0);
    w->width = rooms * len;
    w->height = h;
    int rc = 0;
    for (int i = 1; i < rooms; i++) {
        double door = gen_uni(g, 0.8, 1.3);
        double d0 = gen_uni(g, 0.4, h - 0.4 - door);
        rc |= wall_with_door(w, i * len, 0.0, h, gen_mm(d0) - 0.001, gen_mm(d0 + door) + 0.001);
    }
    /* a desk against a wall in some rooms, clear of the doors' approach */
    for (int i = 0; i < rooms && rc == 0; i++) {
        if (gen_uni(g, 0.0, 1.0) < 0.5) {
            double dw = gen_uni(g, 0.6, 1.2), dh = gen_uni(g, 0.4, 0.7);
            double cy = gen_int(g, 0, 1) ? h - dh / 2 - 0.02 : dh / 2 + 0.02;
            rc |= gen_box(w, i * len + len / 2, cy, dw, dh, 0.0);
        }
    }
    double sy = gen_uni(g, 1.2, h - 1.2), gy = gen_uni(g, 1.2, h - 1.2);
    return rc | one_robot(w, g, sy, gy);
}

/* A corridor of width cw along the centre line p[0..n-1] (axis-parallel
 * legs), closed at both ends, as walls on both sides. */
static int corridor_walls(world_t *w, const double (*p)[2], int n, double cw)
{
    double left[8][2], right[8][2];
    for (int i = 0; i < n; i++) {
        /* the sum of the unit normals of the legs meeting at p[i] */
        double nx = 0.0, ny = 0.0;
        for (int k = i - 1; k <= i; k++) {
            if (k < 0 || k + 1 >= n) {
                continue;
            }
            double dx = p[k + 1][0] - p[k][0], dy = p[k + 1][1] - p[k][1];
            double l = hypot(dx, dy);
            nx += -dy / l;
            ny += dx / l;
        }
        left[i][0] = p[i][0] + nx * cw / 2;
        left[i][1] = p[i][1] + ny * cw / 2;
        right[i][0] = p[i][0] - nx * cw / 2;
        right[i][1] = p[i][1] - ny * cw / 2;
    }
    int rc = 0;
    for (int i = 0; i + 1 < n; i++) {
        rc |= gen_wall(w, left[i][0], left[i][1], left[i + 1][0], left[i + 1][1]);
        rc |= gen_wall(w, right[i][0], right[i][1], right[i + 1][0], right[i + 1][1]);
    }
    rc |= gen_wall(w, left[0][0], left[0][1], right[0][0], right[0][1]);
    return rc | gen_wall(w, left[n - 1][0], left[n - 1][1], right[n - 1][0], right[n - 1][1]);
}

int suite_fam_corridors(world_t *w, gen_rng *g)
{
    double cw = gen_uni(g, 1.2, 2.5);
    int legs = gen_int(g, 2, 3);
    double p[4][2] = {{0.0, 0.0}};
    double dx = 1.0, dy = 0.0;
    for (int i = 1; i <= legs; i++) {
        double l = gen_uni(g, 3.0, 6.0);
        p[i][0] = p[i - 1][0] + dx * l;
        p[i][1] = p[i - 1][1] + dy * l;
        double turn = gen_int(g, 0, 1) ? 1.0 : -1.0; /* left or right */
        double ndx = -dy * turn, ndy = dx * turn;
        dx = ndx;
        dy = ndy;
    }
    /* shift into the bounds with a margin */
    double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
    for (int i = 0; i <= legs; i++) {
        for (int k = 0; k < 2; k++) {
            lo[k] = fmin(lo[k], p[i][k]);
            hi[k] = fmax(hi[k], p[i][k]);
        }
    }
    double m = cw / 2 + 0.5;
    for (int i = 0; i <= legs; i++) {
        p[i][0] += m - lo[0];
        p[i][1] += m - lo[1];
    }
    w->width = hi[0] - lo[0] + 2 * m;
    w->height = hi[1] - lo[1] + 2 * m;
    int rc = corridor_walls(w, (const double (*)[2])p, legs + 1, cw);
    /* start and goal 0.7 m inside the closed ends, on the centre line */
    double ex = p[legs][0] - p[legs - 1][0], ey = p[legs][1] - p[legs - 1][1];
    double el = hypot(ex, ey);
    double off = gen_uni(g, -0.2, 0.2) * (cw - 0.8);
    rc |= gen_robot(w, "r1", SUITE_PIONEER, p[0][0] + 0.7, p[0][1] + off, gen_uni(g, -30, 30),
                      p[legs][0] - 0.7 * ex / el, p[legs][1] - 0.7 * ey / el);
    return rc;
}

/* A U open towards -x: mouth at x, depth d, inner width iw, centred at cy. */
static int u_trap(world_t *w, double x, double d, double iw, double cy)
{
    double t = WALL_T;
    int rc = gen_box(w, x + d + t / 2, cy, t, iw + 2 * t, 0.0);
    rc |= gen_box(w, x + d / 2, cy - iw / 2 - t / 2, d, t, 0.0);
    return rc | gen_box(w, x + d / 2, cy + iw / 2 + t / 2, d, t, 0.0);
}

/* A wall across x from the bottom (or the top, flipped) that leaves a gap
 * at the other end, with an alcove of depth d and width aw opening
 * towards -x at ay. */
static int alcove_wall(world_t *w, double x, double d, double aw, double ay, double gap, int top)
{
    double h = w->height, a0 = ay - aw / 2, a1 = ay + aw / 2;
    double end = top ? gap : h - gap; /* the wall's free end */
    double y0 = top ? h : 0.0;
    double pts[6][2] = {{x, y0}, {x, a0}, {x + d, a0}, {x + d, a1}, {x, a1}, {x, end}};
    if (top) { /* walk from the top down: the alcove's corners in that order */
        pts[1][1] = a1;
        pts[2][1] = a1;
        pts[3][1] = a0;
        pts[4][1] = a0;
    }
    int rc = 0;
    for (int i = 0; i + 1 < 6; i++) {
        rc |= gen_wall(w, pts[i][0], pts[i][1], pts[i + 1][0], pts[i + 1][1]);
    }
    return rc;
}

int suite_fam_traps(world_t *w, gen_rng *g)
{
    w->width = gen_uni(g, 10.0, 12.0);
    w->height = gen_uni(g, 8.0, 10.0);
    double cy = w->height / 2 + gen_uni(g, -0.8, 0.8);
    double x = gen_uni(g, 2.8, 4.5);
    int rc;
    if (gen_uni(g, 0.0, 1.0) < 0.6) {
        rc = u_trap(w, x, gen_uni(g, 0.8, 3.0), gen_uni(g, 1.4, 3.2), cy + gen_uni(g, -0.3, 0.3));
    } else {
        double aw = gen_uni(g, 1.0, 2.0);
        int top = gen_int(g, 0, 1);
        /* the alcove near the line, its far side at least 1.5 m from the gap */
        double gap = gen_uni(g, 1.2, 2.0);
        double lo = top ? gap + 1.5 + aw / 2 : aw / 2 + 0.5;
        double hi = top ? w->height - aw / 2 - 0.5 : w->height - gap - 1.5 - aw / 2;
        double ay = fmin(fmax(cy, lo), hi);
        rc = alcove_wall(w, x + 1.0, gen_uni(g, 0.5, 1.5), aw, ay, gap, top);
    }
    return rc | one_robot(w, g, cy + gen_uni(g, -0.4, 0.4), cy + gen_uni(g, -1.0, 1.0));
}
