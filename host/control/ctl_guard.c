/* ctl_guard.c: the clearance guard's configuration from a robot's
 * description (nav_guard_def_t, firmware/nav/nav.h): its body, its margins,
 * and the beams it watches, the sensors that look most nearly ahead. */
#include <math.h>
#include <stdlib.h>

#include "host/control/ctl.h"
#include "hal/hal_nav.h"

/* A sensor the guard may watch: a sonar or IR beam whose axis lies within
 * 90 degrees of ahead (then the edges of its arc bound the arc's nearest x
 * and y, all nav_guard_in_way needs; the beams at 90 degrees see beside the
 * body, for turning on the spot). */
typedef struct {
    int desc_index;
    uint8_t sensor; /* its nav_sensors_t index, | NAV_GUARD_IR for an IR */
    double off;     /* |heading| in radians: the nearer ahead, the sooner */
} candidate;

/* Sonars first, the nearest ahead first: their wide beams cover the body's
 * front corners (a Labmate's 45-degree sonars), where IR beams at the same
 * headings as sonars would add little. */
static int by_heading(const void *a, const void *b)
{
    const candidate *x = a, *y = b;
    int ir_x = (x->sensor & NAV_GUARD_IR) != 0, ir_y = (y->sensor & NAV_GUARD_IR) != 0;
    if (ir_x != ir_y) {
        return ir_x - ir_y;
    }
    return x->off < y->off ? -1 : x->off > y->off ? 1 : x->desc_index - y->desc_index;
}

static int8_t q7(double v)
{
    long q = lround(v * 128.0);
    return (int8_t)(q > 127 ? 127 : q < -128 ? -128 : q);
}

static int8_t cm(double m)
{
    long q = lround(m * 100.0);
    return (int8_t)(q > 127 ? 127 : q < -128 ? -128 : q);
}

/* The body's outline for turning on the spot: the farthest it reaches from
 * the axle in each 45-degree sector (nav_guard_def_t.body_cm), sampled along
 * the footprint's edges every millimetre or so. */
static void outline(const hal_robot_desc *r, uint8_t *body_cm)
{
    double far[NAV_GUARD_SECTORS] = {0};
    int n = r->n_footprint >= 3 ? r->n_footprint : 64;
    for (int i = 0; i < n; i++) {
        double a[2], b[2];
        for (int e = 0; e < 2; e++) {
            int j = (i + e) % n;
            double *p = e == 0 ? a : b;
            if (r->n_footprint >= 3) {
                p[0] = r->footprint[j][0];
                p[1] = r->footprint[j][1];
            } else {
                p[0] = r->radius * cos(2.0 * M_PI * j / n);
                p[1] = r->radius * sin(2.0 * M_PI * j / n);
            }
        }
        for (int t = 0; t <= 1000; t++) {
            double x = a[0] + (b[0] - a[0]) * t / 1000.0, y = a[1] + (b[1] - a[1]) * t / 1000.0;
            double deg = atan2(y, x) * 180.0 / M_PI;
            int k = (int)floor((deg + 22.5 + 360.0) / 45.0) % NAV_GUARD_SECTORS;
            far[k] = fmax(far[k], hypot(x, y));
        }
    }
    for (int k = 0; k < NAV_GUARD_SECTORS; k++) {
        long c = lround(ceil(far[k] * 100.0));
        body_cm[k] = (uint8_t)(c > 255 ? 255 : c);
    }
}

/* The body: half its width and how far its front lies ahead of the axle. */
static void body(const hal_robot_desc *r, double *half_width, double *front)
{
    *half_width = *front = r->radius;
    if (r->n_footprint >= 3) {
        *half_width = *front = 0.0;
        for (int k = 0; k < r->n_footprint; k++) {
            *half_width = fmax(*half_width, fabs(r->footprint[k][1]));
            *front = fmax(*front, r->footprint[k][0]);
        }
    }
}

static int candidates(const hal_robot_desc *r, candidate *c, double *min_range)
{
    int n = 0, sonar = 0, ir = 0;
    *min_range = 0.0;
    for (int i = 0; i < r->n_sensors; i++) {
        const hal_sensor_desc *s = &r->sensor[i];
        if (s->kind != HAL_SONAR && s->kind != HAL_IR) {
            continue;
        }
        uint8_t idx = s->kind == HAL_SONAR ? (uint8_t)sonar++ : (uint8_t)(ir++ | (int)NAV_GUARD_IR);
        double off = fabs(remainder(s->heading, 2.0 * M_PI));
        if (off < 0.5 * M_PI + 1e-3) {
            c[n].desc_index = i;
            c[n].sensor = idx;
            c[n].off = off;
            n++;
            *min_range = fmax(*min_range, s->range_min);
        }
    }
    qsort(c, (size_t)n, sizeof *c, by_heading);
    return n;
}

nav_guard_def_t ctl_guard_def(const hal_robot_desc *r)
{
    nav_def_t def;
    nav_default_def(&def);
    nav_guard_def_t g = def.guard;
    candidate c[HAL_MAX_SENSORS];
    double min_range, half_width, front, half_beam = 0.0;
    int n = candidates(r, c, &min_range);
    g.n_beams = (uint8_t)(n < NAV_GUARD_MAX_BEAMS ? n : NAV_GUARD_MAX_BEAMS);
    for (int k = 0; k < g.n_beams; k++) {
        const hal_sensor_desc *s = &r->sensor[c[k].desc_index];
        g.beam[k].sensor = c[k].sensor;
        g.beam[k].x_cm = cm(s->x);
        g.beam[k].y_cm = cm(s->y);
        g.beam[k].cos_q7 = q7(cos(s->heading));
        g.beam[k].sin_q7 = q7(sin(s->heading));
        long dm = lround(s->range_max * 10.0);
        g.beam[k].range_dm = (uint8_t)(dm > 255 ? 255 : dm < 0 ? 0 : dm);
        half_beam = fmax(half_beam, 0.5 * s->beam);
    }
    if (g.n_beams > 0) { /* five points across the widest beam: a quarter apart */
        g.cos_step_q14 = (int16_t)lround(cos(0.5 * half_beam) * 16384.0);
        g.sin_step_q14 = (int16_t)lround(sin(0.5 * half_beam) * 16384.0);
    }
    body(r, &half_width, &front);
    outline(r, g.body_cm);
    double side = r->guard_side > 0 ? r->guard_side : 0.05;
    g.half_width_m = hal_to_q16(half_width + side);
    g.front_m = hal_to_q16(front);
    g.stop_gap_m = hal_to_q16(r->guard_stop_gap > 0 ? r->guard_stop_gap : 0.2);
    g.backoff_m = hal_to_q16(r->guard_backoff > 0 ? r->guard_backoff : min_range + 0.02);
    return g;
}
