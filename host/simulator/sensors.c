/* sensors.c: sonar, IR, laser and bumper models over sim_raycast. */
#include "host/simulator/sensors.h"

#include <math.h>

double sensor_cone(const sim_physics *p, int exclude, double sx, double sy, double axis,
                   const hal_sensor_desc *d, int rays, double max_incidence_deg, int *n_specular)
{
    double best = HAL_NO_ECHO;
    int lost = 0;
    double cos_min = max_incidence_deg >= 90.0 ? -1.0 : cos(max_incidence_deg * M_PI / 180.0);
    rays = rays < 1 ? 1 : (rays > SIM_MAX_RAYS ? SIM_MAX_RAYS : rays);
    for (int k = 0; k < rays; k++) {
        double a = rays == 1 ? axis : axis - 0.5 * d->beam + d->beam * k / (rays - 1);
        sim_ray_hit h;
        double limit = hal_no_echo(best) ? d->range_max : best;
        if (!sim_raycast(p, sx, sy, a, limit, exclude, &h)) {
            continue;
        }
        /* the normal faces the ray: cos(incidence) = -(direction . normal) */
        double cos_inc = -(h.dx * h.nx + h.dy * h.ny);
        if (cos_inc < cos_min) {
            lost++;
            continue;
        }
        if (h.dist < best) {
            best = h.dist;
        }
    }
    if (n_specular) {
        *n_specular = lost;
    }
    if (!hal_no_echo(best) && best < d->range_min) {
        best = d->range_min;
    }
    return best;
}

double sensor_beam(const sim_physics *p, int exclude, double sx, double sy, double axis,
                   const hal_sensor_desc *d, double max_incidence_deg, int *n_specular)
{
    double cos_min = max_incidence_deg >= 90.0 ? -1.0 : cos(max_incidence_deg * M_PI / 180.0);
    double half = fmin(0.5 * d->beam, 0.5 * M_PI - 1e-6), r = HAL_NO_ECHO;
    int lost = 0;
    if (!sim_cone(p, sx, sy, axis, half, d->range_max, exclude, cos_min, &r, &lost)) {
        r = HAL_NO_ECHO;
    }
    if (n_specular) {
        *n_specular = lost;
    }
    return !hal_no_echo(r) && r < d->range_min ? d->range_min : r;
}

double sensor_corrupt(double r, const hal_sensor_desc *d, double noise, double spurious,
                      sim_rng *rng)
{
    if (hal_no_echo(r)) {
        return HAL_NO_ECHO;
    }
    if (noise > 0.0) {
        r += noise * sim_rng_gauss(rng);
    }
    if (spurious > 0.0 && sim_rng_uniform(rng) < spurious) {
        double top = r < d->range_max ? r : d->range_max;
        r = d->range_min + (top - d->range_min) * sim_rng_uniform(rng);
    }
    if (r > d->range_max) {
        return HAL_NO_ECHO;
    }
    return r < d->range_min ? d->range_min : r;
}

static double wrap(double a)
{
    a = remainder(a, 2.0 * M_PI);
    return a;
}

uint32_t sensor_bumpers(const hal_robot_desc *d, const sim_sensor_params *params, double theta,
                        const double *angles, int n)
{
    uint32_t bits = 0;
    int b = 0;
    for (int i = 0; i < d->n_sensors && b < 32; i++) {
        const hal_sensor_desc *s = &d->sensor[i];
        if (s->kind != HAL_BUMPER) {
            continue;
        }
        if (params[i].enabled) {
            for (int k = 0; k < n; k++) {
                if (fabs(wrap(angles[k] - theta - s->heading)) <= 0.5 * s->beam + 1e-9) {
                    bits |= 1u << b;
                    break;
                }
            }
        }
        b++;
    }
    return bits;
}

static void laser_read(const sensors_in *in, const hal_sensor_desc *d, const sim_laser_params *lp,
                       int enabled, double sx, double sy, double axis, double *scan, int n,
                       double *nearest)
{
    int full = fabs(d->beam - 2.0 * M_PI) < 1e-9;
    double step = n > 1 ? (full ? d->beam / n : d->beam / (n - 1)) : 0.0;
    double best = HAL_NO_ECHO;
    for (int k = 0; k < n; k++) {
        double r = HAL_NO_ECHO;
        if (enabled) {
            double a = n > 1 ? axis - 0.5 * d->beam + step * k : axis;
            sim_ray_hit h;
            if (sim_raycast(in->phys, sx, sy, a, d->range_max, in->robot, &h)) {
                r = h.dist < d->range_min ? d->range_min : h.dist;
            }
            r = sensor_corrupt(r, d, lp->noise, lp->spurious, in->rng);
        }
        scan[k] = r;
        if (r < best) {
            best = r;
        }
    }
    *nearest = best;
}

void sensors_read(const sensors_in *in, hal_frame *out)
{
    const hal_robot_desc *d = in->desc;
    double c = cos(in->theta), s = sin(in->theta);
    int n_scan = 0;
    out->n_ranges = d->n_sensors;
    for (int i = 0; i < d->n_sensors; i++) {
        const hal_sensor_desc *sd = &d->sensor[i];
        const sim_sensor_params *p = &in->params[i];
        double sx = in->x + c * sd->x - s * sd->y;
        double sy = in->y + s * sd->x + c * sd->y;
        double axis = in->theta + sd->heading;
        double r = HAL_NO_ECHO;
        switch (sd->kind) {
        case HAL_SONAR:
            if (p->enabled) {
                r = p->sonar.exact ? sensor_beam(in->phys, in->robot, sx, sy, axis, sd,
                                                 p->sonar.specular_deg, NULL)
                                   : sensor_cone(in->phys, in->robot, sx, sy, axis, sd,
                                                 p->sonar.rays, p->sonar.specular_deg, NULL);
                r = sensor_corrupt(r, sd, p->sonar.noise, p->sonar.spurious, in->rng);
            }
            break;
        case HAL_IR:
            if (p->enabled) {
                r = sensor_cone(in->phys, in->robot, sx, sy, axis, sd, p->ir.rays, 90.0, NULL);
                r = sensor_corrupt(r, sd, p->ir.noise, p->ir.spurious, in->rng);
            }
            break;
        case HAL_LASER: {
            int n = sd->n_beams;
            if (n_scan + n > HAL_MAX_SCAN) {
                n = HAL_MAX_SCAN - n_scan;
            }
            laser_read(in, sd, &p->laser, p->enabled, sx, sy, axis, out->scan + n_scan, n, &r);
            n_scan += n;
            break;
        }
        default:
            break;
        }
        out->range[i] = r;
    }
    out->n_scan = (uint16_t)n_scan;
    out->bumpers = sensor_bumpers(d, in->params, in->theta, in->contacts, in->n_contacts);
}
