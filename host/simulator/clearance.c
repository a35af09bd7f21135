/* clearance.c: distances to a world's static obstacles (clearance.h). */
#include "host/simulator/clearance.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    world_obj_kind kind;
    double lo_x, lo_y, hi_x, hi_y; /* bounding box */
    int first, n;                  /* outline points pts[first .. first + n) */
    geom_vec c;                    /* circle */
    double r;
} clear_item;

struct clear_index {
    double width, height;
    int n;
    clear_item *item;
    geom_vec *pts;
};

clear_index *clear_build(const world_t *w)
{
    clear_index *ci = calloc(1, sizeof *ci);
    size_t n_pts = 0;
    for (int i = 0; i < w->n_obj; i++) {
        n_pts += w->obj[i].kind == WORLD_POLYGON ? (size_t)w->obj[i].n : 4;
    }
    if (ci != NULL) {
        ci->item = calloc((size_t)w->n_obj + 1, sizeof *ci->item);
        ci->pts = calloc(n_pts + 1, sizeof *ci->pts);
    }
    if (ci == NULL || ci->item == NULL || ci->pts == NULL) {
        clear_free(ci);
        return NULL;
    }
    ci->width = w->width;
    ci->height = w->height;
    int at = 0;
    for (int i = 0; i < w->n_obj; i++) {
        const world_obj *o = &w->obj[i];
        clear_item *it = &ci->item[ci->n++];
        it->kind = o->kind;
        it->c = o->c;
        it->r = o->r;
        it->first = at;
        int max = o->kind == WORLD_POLYGON ? o->n : 4;
        it->n = o->kind == WORLD_CIRCLE ? 0 : world_obj_outline(o, ci->pts + at, max);
        at += it->n;
        it->lo_x = it->lo_y = INFINITY;
        it->hi_x = it->hi_y = -INFINITY;
        for (int k = 0; k < it->n; k++) {
            geom_vec p = ci->pts[it->first + k];
            it->lo_x = fmin(it->lo_x, p.x);
            it->lo_y = fmin(it->lo_y, p.y);
            it->hi_x = fmax(it->hi_x, p.x);
            it->hi_y = fmax(it->hi_y, p.y);
        }
        if (o->kind == WORLD_CIRCLE) {
            it->lo_x = o->c.x - o->r;
            it->lo_y = o->c.y - o->r;
            it->hi_x = o->c.x + o->r;
            it->hi_y = o->c.y + o->r;
        }
    }
    return ci;
}

void clear_free(clear_index *ci)
{
    if (ci != NULL) {
        free(ci->item);
        free(ci->pts);
        free(ci);
    }
}

/* The distance from p to the item's surface; 0 inside it. */
static double item_dist(const clear_index *ci, const clear_item *it, geom_vec p)
{
    if (it->kind == WORLD_CIRCLE) {
        return fmax(0.0, hypot(p.x - it->c.x, p.y - it->c.y) - it->r);
    }
    const geom_vec *v = ci->pts + it->first;
    if (it->kind != WORLD_WALL && geom_point_in_poly(p, v, it->n)) {
        return 0.0;
    }
    int edges = it->kind == WORLD_WALL ? 1 : it->n;
    double d = INFINITY;
    for (int k = 0; k < edges; k++) {
        d = fmin(d, geom_seg_point_dist(v[k], v[(k + 1) % it->n], p));
    }
    return d;
}

double clear_dist(const clear_index *ci, double x, double y)
{
    double best = fmin(fmin(x, ci->width - x), fmin(y, ci->height - y));
    if (best <= 0.0) {
        return 0.0;
    }
    geom_vec p = {x, y};
    for (int i = 0; i < ci->n; i++) {
        const clear_item *it = &ci->item[i];
        /* the box's distance is a lower bound of the item's */
        double dx = fmax(fmax(it->lo_x - x, x - it->hi_x), 0.0);
        double dy = fmax(fmax(it->lo_y - y, y - it->hi_y), 0.0);
        if (dx >= best || dy >= best || hypot(dx, dy) >= best) {
            continue;
        }
        best = fmin(best, item_dist(ci, it, p));
    }
    return best;
}
