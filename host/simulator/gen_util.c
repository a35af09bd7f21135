/* gen_util.c: obstacles for generators, and turning a generated world. */
#include "host/simulator/gen_util.h"

#include <string.h>

int gen_parse_seed(const char *s, const char *stop, uint32_t *v)
{
    size_t n = (size_t)(stop - s);
    if (n == 0 || n > 10 || strspn(s, "0123456789") < n) {
        return -1;
    }
    unsigned long long x = 0;
    for (const char *c = s; c < stop; c++) {
        x = x * 10u + (unsigned)(*c - '0');
    }
    if (x > UINT32_MAX) {
        return -1;
    }
    *v = (uint32_t)x;
    return 0;
}

static int add(world_t *w, world_obj *o)
{
    o->line = 0;
    return world_add_obj(w, o);
}

int gen_box(world_t *w, double cx, double cy, double bw, double bh, double deg)
{
    world_obj o;
    memset(&o, 0, sizeof o);
    o.kind = WORLD_BOX;
    o.c.x = gen_mm(cx);
    o.c.y = gen_mm(cy);
    o.w = gen_mm(bw);
    o.h = gen_mm(bh);
    o.deg = gen_mm(deg);
    return add(w, &o);
}

int gen_circle(world_t *w, double cx, double cy, double r)
{
    world_obj o;
    memset(&o, 0, sizeof o);
    o.kind = WORLD_CIRCLE;
    o.c.x = gen_mm(cx);
    o.c.y = gen_mm(cy);
    o.r = gen_mm(r);
    return add(w, &o);
}

int gen_wall(world_t *w, double x1, double y1, double x2, double y2)
{
    world_obj o;
    memset(&o, 0, sizeof o);
    o.kind = WORLD_WALL;
    o.a.x = gen_mm(x1);
    o.a.y = gen_mm(y1);
    o.b.x = gen_mm(x2);
    o.b.y = gen_mm(y2);
    return add(w, &o);
}

int gen_polygon(world_t *w, const double *xy, int n)
{
    geom_vec v[WORLD_MAX_POLY];
    if (n < 3 || n > WORLD_MAX_POLY) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        v[i].x = gen_mm(xy[2 * i]);
        v[i].y = gen_mm(xy[2 * i + 1]);
    }
    world_obj o;
    memset(&o, 0, sizeof o);
    o.kind = WORLD_POLYGON;
    o.n = n;
    o.v = v;
    return add(w, &o);
}

/* The map of one point: mirror (y -> H - y), then quarter turns CCW, each
 * (x, y) -> (H - y, x) with the bounds (W, H) becoming (H, W). */
typedef struct {
    double width, height;
    int quarter, mirror;
} turn_t;

static geom_vec turn_point(const turn_t *t, geom_vec p)
{
    double w = t->width, h = t->height;
    if (t->mirror) {
        p.y = h - p.y;
    }
    for (int q = 0; q < t->quarter; q++) {
        geom_vec n = {h - p.y, p.x};
        p = n;
        double s = w;
        w = h;
        h = s;
    }
    p.x = gen_mm(p.x);
    p.y = gen_mm(p.y);
    return p;
}

static double turn_deg(const turn_t *t, double deg)
{
    deg = (t->mirror ? -deg : deg) + 90.0 * t->quarter;
    while (deg > 180.0) {
        deg -= 360.0;
    }
    while (deg <= -180.0) {
        deg += 360.0;
    }
    return gen_mm(deg);
}

static void turn_obj(const turn_t *t, world_obj *o)
{
    switch (o->kind) {
    case WORLD_WALL:
        o->a = turn_point(t, o->a);
        o->b = turn_point(t, o->b);
        break;
    case WORLD_POLYGON:
        for (int i = 0; i < o->n; i++) {
            o->v[i] = turn_point(t, o->v[i]);
        }
        break;
    case WORLD_BOX:
        o->c = turn_point(t, o->c);
        if (o->deg == 0.0 && t->quarter % 2 == 1) {
            double s = o->w; /* an upright box stays upright: swap its sides */
            o->w = o->h;
            o->h = s;
        } else {
            o->deg = turn_deg(t, o->deg);
        }
        break;
    case WORLD_CIRCLE:
        o->c = turn_point(t, o->c);
        break;
    }
}

int gen_robot(world_t *w, const char *name, const char *model, double x, double y, double deg,
              double gx, double gy)
{
    return world_add_robot(w, name, model, gen_mm(x), gen_mm(y), gen_mm(deg), gen_mm(gx),
                           gen_mm(gy)) < 0
               ? -1
               : 0;
}

void gen_turn(world_t *w, int quarter, int mirror)
{
    turn_t t = {w->width, w->height, quarter & 3, mirror != 0};
    for (int i = 0; i < w->n_obj; i++) {
        turn_obj(&t, &w->obj[i]);
    }
    for (int i = 0; i < w->n_robots; i++) {
        world_robot *r = &w->robot[i];
        geom_vec s = turn_point(&t, (geom_vec){r->x, r->y});
        geom_vec g = turn_point(&t, (geom_vec){r->goal_x, r->goal_y});
        r->x = s.x;
        r->y = s.y;
        r->goal_x = g.x;
        r->goal_y = g.y;
        r->deg = turn_deg(&t, r->deg);
    }
    if (t.quarter % 2 == 1) {
        double s = w->width;
        w->width = w->height;
        w->height = s;
    }
}
