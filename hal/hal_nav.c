/*
 * hal_nav.c: the bridge from HAL frames (doubles, SI units) to the firmware
 * controller's view (Q15.16, metres, degrees): hal_frame_to_nav, and the
 * sensor groups by sector, hal_groups_by_sector.
 */
#include <string.h>

#include "hal/hal_nav.h"

const hal_sector hal_default_sectors[HAL_N_DEFAULT_GROUPS] = {
    [HAL_GROUP_LEFT] = {30.0, 120.0},
    [HAL_GROUP_FRONT] = {-30.0, 30.0},
    [HAL_GROUP_RIGHT] = {-120.0, -30.0},
};

fx_q16_t hal_to_q16(double v)
{
    if (isnan(v)) {
        return 0;
    }
    double s = v * 65536.0;
    if (s >= 2147483647.0) {
        return FX_Q16_MAX;
    }
    if (s <= -2147483648.0) {
        return FX_Q16_MIN;
    }
    return (fx_q16_t)llround(s);
}

/* A range in metres: NO_ECHO for no echo and for what Q15.16 cannot hold. */
static fx_q16_t range_q16(double r)
{
    if (hal_no_echo(r) || r >= 32767.0) {
        return NAV_NO_ECHO;
    }
    fx_q16_t q = hal_to_q16(r < 0.0 ? 0.0 : r);
    return q == NAV_NO_ECHO ? NAV_NO_ECHO - 1 : q;
}

/* Wrap degrees into (-180, 180]. */
static double wrap_deg(double a)
{
    a = fmod(a, 360.0);
    if (a > 180.0) {
        a -= 360.0;
    } else if (a <= -180.0) {
        a += 360.0;
    }
    return a;
}

int hal_frame_to_nav(const hal_frame *f, const hal_robot_desc *d, nav_sensors_t *out)
{
    if (!f || !d || !out || d->n_sensors > HAL_MAX_SENSORS || f->n_ranges != d->n_sensors) {
        return HAL_ERR_ARG;
    }
    if (hal_count_kind(d, HAL_SONAR) > NAV_MAX_SONARS || hal_count_kind(d, HAL_IR) > NAV_MAX_IR) {
        return HAL_ERR_ARG;
    }
    memset(out, 0, sizeof *out);
    for (int i = 0; i < NAV_MAX_SONARS; i++) {
        out->sonar[i] = NAV_NO_ECHO;
    }
    for (int i = 0; i < NAV_MAX_IR; i++) {
        out->ir[i] = NAV_NO_ECHO;
    }
    for (int i = 0; i < d->n_sensors; i++) {
        if (d->sensor[i].kind == HAL_SONAR) {
            out->sonar[out->n_sonar++] = range_q16(f->range[i]);
        } else if (d->sensor[i].kind == HAL_IR) {
            out->ir[out->n_ir++] = range_q16(f->range[i]);
        }
    }
    double ms = fmod(floor(f->t * 1000.0 + 0.5), 4294967296.0);
    if (!(ms >= 0.0)) {
        ms = ms < 0.0 ? ms + 4294967296.0 : 0.0;
    }
    out->t_ms = (uint32_t)ms;
    out->bumpers = f->bumpers;
    out->x = hal_to_q16(f->x);
    out->y = hal_to_q16(f->y);
    out->theta_deg = hal_to_q16(wrap_deg(f->theta * 180.0 / M_PI));
    return HAL_OK;
}

/* Closed, with 1e-9 degree of slack: a heading given as 30 degrees and
 * stored in radians is on the boundary, not 4e-15 short of it. */
static int in_sector(const hal_sector *s, double h)
{
    const double eps = 1e-9;
    if (s->lo_deg <= s->hi_deg) {
        return h >= s->lo_deg - eps && h <= s->hi_deg + eps;
    }
    return h >= s->lo_deg - eps || h <= s->hi_deg + eps; /* wraps through 180 */
}

static double sector_centre(const hal_sector *s)
{
    if (s->lo_deg <= s->hi_deg) {
        return 0.5 * (s->lo_deg + s->hi_deg);
    }
    return wrap_deg(0.5 * (s->lo_deg + s->hi_deg + 360.0));
}

int hal_groups_by_sector(const hal_robot_desc *d, const hal_sector *sectors, int n_sectors,
                         int exclusive, nav_groups_t *out)
{
    if (!d || !sectors || !out || n_sectors < 1 || n_sectors > NAV_MAX_GROUPS ||
        d->n_sensors > HAL_MAX_SENSORS) {
        return -1;
    }
    if (hal_count_kind(d, HAL_SONAR) > 32 || hal_count_kind(d, HAL_IR) > 16) {
        return -1;
    }
    memset(out, 0, sizeof *out);
    out->n_groups = (uint8_t)n_sectors;
    int n_sonar = 0, n_ir = 0, placed = 0;
    for (int i = 0; i < d->n_sensors; i++) {
        const hal_sensor_desc *s = &d->sensor[i];
        if (s->kind != HAL_SONAR && s->kind != HAL_IR) {
            continue;
        }
        int idx = s->kind == HAL_SONAR ? n_sonar++ : n_ir++;
        double h = wrap_deg(s->heading * 180.0 / M_PI);
        int best = -1;
        double best_off = 1e9;
        int any = 0;
        for (int g = 0; g < n_sectors; g++) {
            if (!in_sector(&sectors[g], h)) {
                continue;
            }
            double off = fabs(wrap_deg(h - sector_centre(&sectors[g])));
            if (!exclusive) {
                if (s->kind == HAL_SONAR) {
                    out->sonar_mask[g] |= (uint32_t)1u << idx;
                } else {
                    out->ir_mask[g] |= (uint16_t)(1u << idx);
                }
                any = 1;
            } else if (off < best_off) {
                best_off = off;
                best = g;
            }
        }
        if (exclusive && best >= 0) {
            if (s->kind == HAL_SONAR) {
                out->sonar_mask[best] |= (uint32_t)1u << idx;
            } else {
                out->ir_mask[best] |= (uint16_t)(1u << idx);
            }
            any = 1;
        }
        placed += any;
    }
    return placed;
}
