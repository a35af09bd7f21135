/* world.c: world_t's memory, building worlds in code, outlines. */
#include "host/simulator/world.h"
#include "hal/hal_robot.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void world_init(world_t *w)
{
    memset(w, 0, sizeof *w);
}

void world_free(world_t *w)
{
    if (!w) {
        return;
    }
    for (int i = 0; i < w->n_obj; i++) {
        free(w->obj[i].v);
    }
    free(w->obj);
    free(w->robot);
    world_init(w);
}

int world_add_obj(world_t *w, const world_obj *o)
{
    if (w->n_obj >= WORLD_MAX_OBJ) {
        return -1;
    }
    if (o->kind == WORLD_POLYGON && (o->n < 3 || o->n > WORLD_MAX_POLY || !o->v)) {
        return -1;
    }
    if (w->n_obj == w->cap_obj) {
        int cap = w->cap_obj ? 2 * w->cap_obj : 16;
        world_obj *p = realloc(w->obj, (size_t)cap * sizeof *p);
        if (!p) {
            return -1;
        }
        w->obj = p;
        w->cap_obj = cap;
    }
    world_obj *d = &w->obj[w->n_obj];
    *d = *o;
    d->v = NULL;
    if (o->kind == WORLD_POLYGON) {
        d->v = malloc((size_t)o->n * sizeof *d->v);
        if (!d->v) {
            return -1;
        }
        memcpy(d->v, o->v, (size_t)o->n * sizeof *d->v);
    } else {
        d->n = 0;
    }
    w->n_obj++;
    return 0;
}

static world_robot *new_robot(world_t *w)
{
    if (w->n_robots >= WORLD_MAX_ROBOTS) {
        return NULL;
    }
    if (w->n_robots == w->cap_robots) {
        int cap = w->cap_robots ? 2 * w->cap_robots : 4;
        world_robot *p = realloc(w->robot, (size_t)cap * sizeof *p);
        if (!p) {
            return NULL;
        }
        w->robot = p;
        w->cap_robots = cap;
    }
    world_robot *r = &w->robot[w->n_robots++];
    memset(r, 0, sizeof *r);
    return r;
}

int world_add_robot(world_t *w, const char *name, const char *model, double x, double y,
                    double deg, double goal_x, double goal_y)
{
    hal_robot_desc d;
    if (!name || strlen(name) >= WORLD_NAME_MAX || hal_robot_by_model(model, &d) != HAL_OK) {
        return -1;
    }
    world_robot *r = new_robot(w);
    if (!r) {
        return -1;
    }
    snprintf(r->name, sizeof r->name, "%s", name);
    r->x = x;
    r->y = y;
    r->deg = deg;
    r->goal_x = goal_x;
    r->goal_y = goal_y;
    r->desc = d;
    snprintf(r->desc.name, sizeof r->desc.name, "%s", name);
    for (int i = 0; i < d.n_sensors; i++) {
        r->sensor[i] = sim_sensor_defaults(d.sensor[i].kind);
    }
    r->pose = sim_pose_defaults();
    return w->n_robots - 1;
}

int world_copy(world_t *dst, const world_t *src)
{
    world_init(dst);
    snprintf(dst->name, sizeof dst->name, "%s", src->name);
    dst->width = src->width;
    dst->height = src->height;
    for (int i = 0; i < src->n_obj; i++) {
        if (world_add_obj(dst, &src->obj[i]) != 0) {
            world_free(dst);
            return -1;
        }
    }
    for (int i = 0; i < src->n_robots; i++) {
        world_robot *r = new_robot(dst);
        if (!r) {
            world_free(dst);
            return -1;
        }
        *r = src->robot[i];
    }
    return 0;
}

int world_find_robot(const world_t *w, const char *name)
{
    for (int i = 0; i < w->n_robots; i++) {
        if (strcmp(w->robot[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

const char *world_obj_kind_name(world_obj_kind k)
{
    switch (k) {
    case WORLD_WALL:
        return "wall";
    case WORLD_POLYGON:
        return "polygon";
    case WORLD_BOX:
        return "box";
    case WORLD_CIRCLE:
        return "circle";
    default:
        return "?";
    }
}

int world_obj_outline(const world_obj *o, geom_vec *out, int max)
{
    switch (o->kind) {
    case WORLD_WALL:
        if (max < 2) {
            return 0;
        }
        out[0] = o->a;
        out[1] = o->b;
        return 2;
    case WORLD_BOX: {
        geom_vec c[4];
        geom_box_corners(o->c.x, o->c.y, o->w, o->h, o->deg, c);
        int n = max < 4 ? max : 4;
        memcpy(out, c, (size_t)n * sizeof *out);
        return n;
    }
    case WORLD_POLYGON: {
        int n = max < o->n ? max : o->n;
        memcpy(out, o->v, (size_t)n * sizeof *out);
        return n;
    }
    case WORLD_CIRCLE:
        if (max < 3) {
            return 0;
        }
        for (int i = 0; i < max; i++) {
            double a = 2.0 * M_PI * i / max;
            out[i].x = o->c.x + o->r * cos(a);
            out[i].y = o->c.y + o->r * sin(a);
        }
        return max;
    default:
        return 0;
    }
}

int world_robot_outline(const world_robot *r, geom_vec out[16])
{
    double th = r->deg * M_PI / 180.0;
    if (r->desc.n_footprint >= 3) {
        geom_transform((const double(*)[2])r->desc.footprint, r->desc.n_footprint, r->x, r->y, th,
                       out);
        return r->desc.n_footprint;
    }
    for (int i = 0; i < 16; i++) {
        double a = 2.0 * M_PI * i / 16;
        out[i].x = r->x + r->desc.radius * cos(a);
        out[i].y = r->y + r->desc.radius * sin(a);
    }
    return 16;
}
