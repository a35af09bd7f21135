/* world_gen.c: a world from a seed (world_gen.h). The world is built with the
 * travel along +x, then turned to one of four directions. */
#include "host/simulator/world_gen.h"

#include "host/simulator/gen_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define WALL_THICK_M 0.12
#define KEEP_OFF_M 1.0 /* scattered posts from barriers, posts, start, goal */
#define MAX_BARRIERS 2

typedef struct {
    gen_rng rng;
    const world_gen_def *def;
    double s;        /* size */
    int transpose;   /* swap x and y when writing */
    int mirror;      /* x -> s - x when writing (before the swap) */
    double sx, sy, gx, gy;
    int n_bar;
    double bar_x[MAX_BARRIERS];
    double bar_half[MAX_BARRIERS]; /* the barrier's half thickness along x */
    world_t *w;
} gen_t;

static double uni(gen_t *g, double a, double b)
{
    return gen_uni(&g->rng, a, b);
}

static double clamp(double v, double lo, double hi)
{
    return v < lo ? lo : v > hi ? hi : v;
}

static geom_vec place(const gen_t *g, double x, double y)
{
    if (g->mirror) {
        x = g->s - x;
    }
    geom_vec v = {g->transpose ? y : x, g->transpose ? x : y};
    v.x = gen_mm(v.x);
    v.y = gen_mm(v.y);
    return v;
}

static int add_box(gen_t *g, double cx, double cy, double w, double h)
{
    world_obj o;
    memset(&o, 0, sizeof o);
    o.kind = WORLD_BOX;
    o.c = place(g, cx, cy);
    o.w = gen_mm(g->transpose ? h : w);
    o.h = gen_mm(g->transpose ? w : h);
    return world_add_obj(g->w, &o);
}

static int add_circle(gen_t *g, double cx, double cy, double r)
{
    world_obj o;
    memset(&o, 0, sizeof o);
    o.kind = WORLD_CIRCLE;
    o.c = place(g, cx, cy);
    o.r = gen_mm(r);
    return world_add_obj(g->w, &o);
}

/* Where the straight start-goal line crosses x. */
static double line_y(const gen_t *g, double x)
{
    return g->sy + (g->gy - g->sy) * (x - g->sx) / (g->gx - g->sx);
}

/* One barrier across x with its gap near the line. The gap's edges are
 * rounded outward, so a gap is never below gap_min_m once written. */
static int barrier(gen_t *g, double x)
{
    const world_gen_def *d = g->def;
    double s = g->s;
    double kind = uni(g, 0.0, 1.0);
    double gw = uni(g, d->gap_min_m, d->gap_max_m) + 0.002;
    double gc = clamp(line_y(g, x) + uni(g, -d->gap_spread_m, d->gap_spread_m), 1.0, s - 1.0);
    double half = WALL_THICK_M / 2;
    int rc = 0;
    if (kind < 0.4) { /* a wall with a door */
        double lo = gc - gw / 2, hi = gc + gw / 2;
        rc |= add_box(g, x, lo / 2, WALL_THICK_M, lo);
        rc |= add_box(g, x, (hi + s) / 2, WALL_THICK_M, s - hi);
    } else if (kind < 0.7) { /* a row of posts, every gap gw */
        double r = uni(g, 0.1, 0.2), pitch = gw + 2 * r;
        /* at most s / pitch posts each way: the loops are bounded */
        for (double y = gc - pitch / 2; y >= 0.0 && rc == 0; y -= pitch) {
            rc |= add_circle(g, x + uni(g, -0.1, 0.1), y, r);
        }
        for (double y = gc + pitch / 2; y <= s && rc == 0; y += pitch) {
            rc |= add_circle(g, x + uni(g, -0.1, 0.1), y, r);
        }
        half = r + 0.1;
    } else { /* two pillars, open round them */
        double ph = uni(g, 1.0, 2.0), pw = uni(g, 0.3, 0.8);
        rc |= add_box(g, x, gc - gw / 2 - ph / 2, pw, ph);
        rc |= add_box(g, x, gc + gw / 2 + ph / 2, pw, ph);
        half = pw / 2;
    }
    g->bar_x[g->n_bar] = x;
    g->bar_half[g->n_bar] = half;
    g->n_bar++;
    return rc;
}

static int clear_of_barriers(const gen_t *g, double x, double r)
{
    for (int i = 0; i < g->n_bar; i++) {
        if (fabs(x - g->bar_x[i]) < g->bar_half[i] + KEEP_OFF_M + r) {
            return 0;
        }
    }
    return 1;
}

static int scatter_posts(gen_t *g)
{
    double px[64], py[64], pr[64];
    int n = 0;
    int want = (int)uni(g, 0.0, g->def->max_posts + 1.0);
    for (int t = 0; t < 4 * want && n < want; t++) {
        double x = uni(g, 1.8, g->s - 1.8), y = uni(g, 0.5, g->s - 0.5), r = uni(g, 0.1, 0.25);
        int ok = clear_of_barriers(g, x, r) && hypot(x - g->sx, y - g->sy) >= KEEP_OFF_M + r &&
                 hypot(x - g->gx, y - g->gy) >= KEEP_OFF_M + r;
        for (int j = 0; ok && j < n; j++) {
            ok = hypot(x - px[j], y - py[j]) >= r + pr[j] + KEEP_OFF_M;
        }
        if (ok) {
            px[n] = x;
            py[n] = y;
            pr[n] = r;
            n++;
        }
    }
    for (int j = 0; j < n; j++) {
        if (add_circle(g, px[j], py[j], pr[j]) != 0) {
            return -1;
        }
    }
    return 0;
}

static int fail(world_t *w, char *err, size_t n, uint32_t seed, const char *what)
{
    world_free(w);
    if (err != NULL && n > 0) {
        snprintf(err, n, "gen-%lu:0: %s", (unsigned long)seed, what);
    }
    return -1;
}

world_gen_def world_gen_default_def(void)
{
    world_gen_def d;
    d.size_m = 10.0;
    d.gap_min_m = 0.9;
    d.gap_max_m = 1.3;
    d.gap_spread_m = 0.7;
    d.max_posts = 4;
    d.model = "pioneer2dx";
    return d;
}

static const char *def_problem(const world_gen_def *d)
{
    if (!(d->size_m >= 8.0 && d->size_m <= 50.0)) {
        return "size_m out of range; expected 8..50 m";
    }
    if (!(d->gap_max_m >= d->gap_min_m && d->gap_max_m <= d->size_m / 4)) {
        return "gap_max_m out of range; expected gap_min_m..size_m / 4";
    }
    if (!(d->gap_spread_m >= 0.0 && d->gap_spread_m <= d->size_m / 4)) {
        return "gap_spread_m out of range; expected 0..size_m / 4";
    }
    if (d->max_posts < 0 || d->max_posts > 64) {
        return "max_posts out of range; expected 0..64";
    }
    if (d->model == NULL) {
        return "no robot model; expected pioneer2dx or labmate";
    }
    return NULL;
}

int world_gen(world_t *w, const world_gen_def *def, uint32_t seed, char *err, size_t err_len)
{
    world_init(w);
    const char *bad = def_problem(def);
    if (bad != NULL) {
        return fail(w, err, err_len, seed, bad);
    }
    gen_t g;
    memset(&g, 0, sizeof g);
    g.rng.state = 0x67656e2d776f726cull ^ ((uint64_t)seed * 0xd1342543de82ef95ull);
    g.def = def;
    g.s = def->size_m;
    g.w = w;
    snprintf(w->name, sizeof w->name, WORLD_GEN_PREFIX "%lu", (unsigned long)seed);
    w->width = w->height = g.s;
    g.transpose = uni(&g, 0.0, 1.0) < 0.5;
    g.mirror = uni(&g, 0.0, 1.0) < 0.5;
    g.sx = uni(&g, 0.7, 1.3);
    g.sy = uni(&g, 1.5, g.s - 1.5);
    g.gx = g.s - uni(&g, 0.7, 1.3);
    g.gy = uni(&g, 1.5, g.s - 1.5);
    int rc = 0;
    if (uni(&g, 0.0, 1.0) < 0.5) {
        rc |= barrier(&g, uni(&g, 0.35, 0.65) * g.s);
    } else {
        rc |= barrier(&g, uni(&g, 0.30, 0.42) * g.s);
        rc |= barrier(&g, uni(&g, 0.58, 0.70) * g.s);
    }
    rc |= scatter_posts(&g);
    geom_vec st = place(&g, g.sx, g.sy), go = place(&g, g.gx, g.gy);
    double deg = atan2(go.y - st.y, go.x - st.x) * (180.0 / M_PI) + uni(&g, -90.0, 90.0);
    deg = gen_mm(deg < -180.0 ? deg + 360.0 : deg > 180.0 ? deg - 360.0 : deg);
    if (rc != 0 || world_add_robot(w, "r1", def->model, st.x, st.y, deg, go.x, go.y) < 0) {
        return fail(w, err, err_len, seed, "out of memory, or an unknown robot model; expected "
                                           "pioneer2dx or labmate");
    }
    if (def->gap_min_m < 2.0 * w->robot[0].desc.radius + 0.1) {
        return fail(w, err, err_len, seed,
                    "gap_min_m below the robot's diameter + 0.1 m; expected a gap it fits");
    }
    char why[WORLD_ERR_MAX];
    if (world_validate(w, w->name, why, sizeof why) != 0) {
        return fail(w, err, err_len, seed, why);
    }
    return 0;
}
