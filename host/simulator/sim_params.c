/* sim_params.c: the default sensor and pose error models. */
#include "host/simulator/sim_params.h"

#include <string.h>

sim_sensor_params sim_sensor_defaults(hal_sensor_kind kind)
{
    sim_sensor_params p;
    memset(&p, 0, sizeof p);
    p.kind = kind;
    p.enabled = 1;
    switch (kind) {
    case HAL_SONAR:
        p.sonar.noise = 0.03;
        p.sonar.spurious = 0.01;
        p.sonar.specular_deg = 55.0;
        p.sonar.rays = 3;
        p.sonar.exact = 1;
        break;
    case HAL_IR:
        p.ir.noise = 0.01;
        p.ir.spurious = 0.0;
        p.ir.rays = 1;
        break;
    case HAL_LASER:
        p.laser.noise = 0.01;
        p.laser.spurious = 0.0;
        break;
    default:
        break;
    }
    return p;
}

sim_pose_params sim_pose_defaults(void)
{
    sim_pose_params p;
    memset(&p, 0, sizeof p);
    p.mode = SIM_POSE_GLOBAL;
    p.sigma_x = 0.02;
    p.sigma_y = 0.02;
    p.sigma_theta_deg = 1.0;
    p.odo_noise = 0.005;
    p.odo_slip = 0.0;
    return p;
}

static int prob_ok(double p)
{
    return p >= 0.0 && p <= 1.0;
}

int sim_sensor_params_ok(const sim_sensor_params *p)
{
    switch (p->kind) {
    case HAL_SONAR:
        return p->sonar.noise >= 0.0 && prob_ok(p->sonar.spurious) &&
               p->sonar.specular_deg >= 0.0 && p->sonar.specular_deg <= 90.0 &&
               p->sonar.rays >= 1 && p->sonar.rays <= SIM_MAX_RAYS &&
               (p->sonar.exact == 0 || p->sonar.exact == 1);
    case HAL_IR:
        return p->ir.noise >= 0.0 && prob_ok(p->ir.spurious) && p->ir.rays >= 1 &&
               p->ir.rays <= SIM_MAX_RAYS;
    case HAL_LASER:
        return p->laser.noise >= 0.0 && prob_ok(p->laser.spurious);
    case HAL_BUMPER:
        return 1;
    default:
        return 0;
    }
}

int sim_pose_params_ok(const sim_pose_params *p)
{
    return (p->mode == SIM_POSE_GLOBAL || p->mode == SIM_POSE_ODOMETRY) && p->sigma_x >= 0.0 &&
           p->sigma_y >= 0.0 && p->sigma_theta_deg >= 0.0 && p->odo_noise >= 0.0 &&
           p->odo_slip >= 0.0 && p->odo_slip <= 1.0;
}
