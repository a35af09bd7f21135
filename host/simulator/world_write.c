/*
 * world_write.c: world_t -> the world text format, and the save (through
 * the atomic writer, host/io/aw.h).
 * Numbers are written in the shortest form that reads back to the same
 * double; a robot's sensor and pose settings are written only where they
 * differ from its model's defaults.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/aw.h"
#include "host/simulator/world.h"
#include "hal/hal_robot.h"

static const char *num(char *buf, double v)
{
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(buf, 32, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) {
            break;
        }
    }
    if (strcmp(buf, "-0") == 0) {
        strcpy(buf, "0");
    }
    return buf;
}

/* An angle converted from radians: 12 significant digits, so 25 degrees
 * reads back as the same radians instead of 24.999999999999996. */
static const char *num_deg(char *buf, double deg)
{
    snprintf(buf, 32, "%.12g", deg);
    if (strcmp(buf, "-0") == 0) {
        strcpy(buf, "0");
    }
    return buf;
}

enum { K_NOISE, K_SPURIOUS, K_SPECULAR, K_RAYS, K_EXACT, K_BEAM, K_MIN, K_MAX, K_BEAMS, K_ENABLED,
       K_N };
static const char *const key_name[K_N] = {"noise", "spurious", "specular", "rays",   "exact",
                                          "beam",  "min",      "max",      "beams", "enabled"};

/* The value of key k for a sensor, or NAN when k does not apply to it. */
static double key_val(const hal_sensor_desc *d, const sim_sensor_params *p, int k)
{
    int ranged = d->kind != HAL_BUMPER;
    switch (k) {
    case K_NOISE:
        return d->kind == HAL_SONAR ? p->sonar.noise
               : d->kind == HAL_IR  ? p->ir.noise
               : d->kind == HAL_LASER ? p->laser.noise
                                      : NAN;
    case K_SPURIOUS:
        return d->kind == HAL_SONAR ? p->sonar.spurious
               : d->kind == HAL_IR  ? p->ir.spurious
               : d->kind == HAL_LASER ? p->laser.spurious
                                      : NAN;
    case K_SPECULAR:
        return d->kind == HAL_SONAR ? p->sonar.specular_deg : NAN;
    case K_RAYS:
        return d->kind == HAL_SONAR ? p->sonar.rays : d->kind == HAL_IR ? p->ir.rays : NAN;
    case K_EXACT:
        return d->kind == HAL_SONAR ? p->sonar.exact : NAN;
    case K_BEAM:
        return d->beam * 180.0 / M_PI;
    case K_MIN:
        return ranged ? d->range_min : NAN;
    case K_MAX:
        return ranged ? d->range_max : NAN;
    case K_BEAMS:
        return d->kind == HAL_LASER ? d->n_beams : NAN;
    case K_ENABLED:
        return p->enabled;
    default:
        return NAN;
    }
}

static int same(double a, double b)
{
    return (isnan(a) && isnan(b)) || fabs(a - b) <= 1e-12 * fmax(1.0, fabs(a));
}

/* sensor lines for the keys of sensor i that differ from what its line
 * (laser, sonar-ring) gives it: description d0 with the kind's defaults */
static void write_overrides(const world_robot *r, int i, const hal_sensor_desc *d0, FILE *f)
{
    char b1[32];
    sim_sensor_params p0 = sim_sensor_defaults(d0->kind);
    for (int k = 0; k < K_N; k++) {
        double v = key_val(&r->desc.sensor[i], &r->sensor[i], k);
        if (!isnan(v) && !same(v, key_val(d0, &p0, k))) {
            fprintf(f, "sensor %s %d %s %s\n", r->name, i, key_name[k],
                    k == K_BEAM ? num_deg(b1, v) : num(b1, v));
        }
    }
}

/* The rear ring starting at sensor first: its line and its overrides;
 * returns the index after it. */
static int write_rear_ring(const world_robot *r, int first, FILE *f)
{
    hal_robot_desc ring = r->desc;
    ring.n_sensors = first;
    if (hal_robot_add_pioneer_rear_sonars(&ring) != first) {
        return first + 1;
    }
    fprintf(f, "sonar-ring %s rear\n", r->name);
    for (int i = first; i < ring.n_sensors && i < r->desc.n_sensors; i++) {
        write_overrides(r, i, &ring.sensor[i], f);
    }
    return ring.n_sensors;
}

static void write_sensors(const world_robot *r, FILE *f)
{
    char b1[32];
    hal_robot_desc d0;
    if (hal_robot_by_model(r->desc.model, &d0) != HAL_OK) {
        d0.n_sensors = 0;
    }
    int n0 = d0.n_sensors < r->desc.n_sensors ? d0.n_sensors : r->desc.n_sensors;
    /* the model's own sensors: per kind when they all agree, else per index */
    for (int kind = 0; kind < HAL_N_KINDS; kind++) {
        for (int k = 0; k < K_N; k++) {
            int n = 0, all_same = 1, all_differ = 1;
            double first = NAN;
            for (int i = 0; i < n0; i++) {
                if ((int)r->desc.sensor[i].kind != kind) {
                    continue;
                }
                sim_sensor_params p0 = sim_sensor_defaults(d0.sensor[i].kind);
                double v = key_val(&r->desc.sensor[i], &r->sensor[i], k);
                double v0 = key_val(&d0.sensor[i], &p0, k);
                if (isnan(v)) {
                    continue;
                }
                if (n++ == 0) {
                    first = v;
                }
                all_same &= same(v, first);
                all_differ &= !same(v, v0);
            }
            if (n == 0) {
                continue;
            }
            if (all_same && all_differ) {
                fprintf(f, "sensor %s %s %s %s\n", r->name,
                        hal_sensor_kind_name((hal_sensor_kind)kind), key_name[k],
                        k == K_BEAM ? num_deg(b1, first) : num(b1, first));
                continue;
            }
            for (int i = 0; i < n0; i++) {
                if ((int)r->desc.sensor[i].kind != kind) {
                    continue;
                }
                sim_sensor_params p0 = sim_sensor_defaults(d0.sensor[i].kind);
                double v = key_val(&r->desc.sensor[i], &r->sensor[i], k);
                if (!isnan(v) && !same(v, key_val(&d0.sensor[i], &p0, k))) {
                    fprintf(f, "sensor %s %d %s %s\n", r->name, i, key_name[k],
                            k == K_BEAM ? num_deg(b1, v) : num(b1, v));
                }
            }
        }
    }
    /* sensors beyond the model's: lasers (laser lines) and a Pioneer's
     * rear sonar ring (sonar-ring), in the order they were added */
    for (int i = n0; i < r->desc.n_sensors; i++) {
        const hal_sensor_desc *d = &r->desc.sensor[i];
        if (d->kind == HAL_SONAR) {
            i = write_rear_ring(r, i, f) - 1;
            continue;
        }
        if (d->kind != HAL_LASER) {
            continue; /* the format adds no other kind */
        }
        char b2[32], b3[32], b4[32], b5[32];
        fprintf(f, "laser %s %s %s %s %s %d %s\n", r->name, num(b1, d->x), num(b2, d->y),
                num_deg(b3, d->heading * 180.0 / M_PI), num_deg(b4, d->beam * 180.0 / M_PI),
                d->n_beams, num(b5, d->range_max));
        hal_sensor_desc l0 = *d;
        l0.range_min = 0.02;
        write_overrides(r, i, &l0, f);
    }
}

static void write_pose(const world_robot *r, FILE *f)
{
    char b1[32], b2[32], b3[32];
    const sim_pose_params *p = &r->pose;
    sim_pose_params d = sim_pose_defaults();
    if (p->mode == SIM_POSE_ODOMETRY) {
        fprintf(f, "pose %s odometry noise %s slip %s\n", r->name, num(b1, p->odo_noise),
                num(b2, p->odo_slip));
    } else if (p->sigma_x == 0.0 && p->sigma_y == 0.0 && p->sigma_theta_deg == 0.0) {
        fprintf(f, "pose %s truth\n", r->name);
    } else if (p->sigma_x != d.sigma_x || p->sigma_y != d.sigma_y ||
               p->sigma_theta_deg != d.sigma_theta_deg) {
        fprintf(f, "pose %s noise %s %s %s\n", r->name, num(b1, p->sigma_x), num(b2, p->sigma_y),
                num(b3, p->sigma_theta_deg));
    }
}

int world_write(const world_t *w, FILE *f)
{
    char b[6][32];
    fprintf(f, "# fgctl world (docs/world-format.md)\n");
    fprintf(f, "world %s\n", w->name[0] ? w->name : "unnamed");
    fprintf(f, "bounds %s %s\n", num(b[0], w->width), num(b[1], w->height));
    for (int i = 0; i < w->n_obj; i++) {
        const world_obj *o = &w->obj[i];
        switch (o->kind) {
        case WORLD_WALL:
            fprintf(f, "wall %s %s %s %s\n", num(b[0], o->a.x), num(b[1], o->a.y),
                    num(b[2], o->b.x), num(b[3], o->b.y));
            break;
        case WORLD_BOX:
            fprintf(f, "box %s %s %s %s", num(b[0], o->c.x), num(b[1], o->c.y), num(b[2], o->w),
                    num(b[3], o->h));
            if (o->deg != 0.0) {
                fprintf(f, " %s", num(b[4], o->deg));
            }
            fputc('\n', f);
            break;
        case WORLD_CIRCLE:
            fprintf(f, "circle %s %s %s\n", num(b[0], o->c.x), num(b[1], o->c.y), num(b[2], o->r));
            break;
        case WORLD_POLYGON:
            fprintf(f, "polygon");
            for (int k = 0; k < o->n; k++) {
                fprintf(f, " %s %s", num(b[0], o->v[k].x), num(b[1], o->v[k].y));
            }
            fputc('\n', f);
            break;
        }
    }
    for (int i = 0; i < w->n_robots; i++) {
        const world_robot *r = &w->robot[i];
        fprintf(f, "robot %s %s %s %s %s goal %s %s\n", r->name, r->desc.model, num(b[0], r->x),
                num(b[1], r->y), num(b[2], r->deg), num(b[3], r->goal_x), num(b[4], r->goal_y));
        write_sensors(r, f);
        write_pose(r, f);
    }
    return ferror(f) ? -1 : 0;
}

char *world_to_string(const world_t *w)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) {
        return NULL;
    }
    int rc = world_write(w, f);
    if (fclose(f) != 0 || rc != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

static int emit_world(const void *ctx, FILE *f)
{
    return world_write(ctx, f);
}

int world_save(const world_t *w, const char *path, char *err, size_t err_len)
{
    return aw_write(path, emit_world, w, err, err_len);
}
