/*
 * sim_params.h: how the simulator corrupts what a robot senses. One
 * parameter set per sensor of each robot (sim_sensor_params, a struct per
 * sensor kind), one pose model per robot (sim_pose_params). The defaults
 * come from sim_sensor_defaults / sim_pose_defaults; a world file changes
 * them with its `sensor` and `pose` lines (docs/world-format.md).
 *
 * The sensor's geometry (pose on the robot, range, beam width) is in its
 * hal_sensor_desc; these are the error models on top of it. Units: metres,
 * degrees for the angles a person types (specular_deg, sigma_theta_deg).
 */
#ifndef SIM_PARAMS_H
#define SIM_PARAMS_H

#include "hal/hal.h"

#define SIM_MAX_RAYS 16 /* rays per sonar or IR cone */

/* Sonar: by default the exact beam: the echo comes from the nearest point
 * of anything inside the beam's wedge, lost when the incidence there (the
 * angle between the line from the transducer and the surface normal)
 * exceeds specular_deg (a corner or an edge's end always echoes;
 * cone_geom.h). Or, with exact 0, a cone of `rays` rays spread evenly over
 * the beam (one ray: the axis); each ray hitting a surface at an incidence
 * above specular_deg is reflected away and gives no echo; the reading is
 * the nearest echoing ray. Then plus N(0, noise^2), clamped
 * to [range_min, range_max] (beyond range_max: no echo). With probability
 * `spurious` per reading it is replaced by a uniform value between
 * range_min and the true reading (or range_max): a crosstalk/ghost echo. */
typedef struct {
    double noise;        /* m, 1 sigma (0.03) */
    double spurious;     /* probability per reading (0.01) */
    double specular_deg; /* incidence above which a ray gives no echo (55) */
    int rays;            /* 1..SIM_MAX_RAYS (3), when not exact */
    int exact;           /* 1: the exact beam, the nearest surface inside it
                            (cone_geom.h); 0: `rays` rays (the paper's) (1) */
} sim_sonar_params;

/* IR proximity: a narrow cone (rays over the beam), diffuse (no specular
 * loss), short range; noise and spurious as for the sonar. */
typedef struct {
    double noise;    /* m, 1 sigma (0.01) */
    double spurious; /* probability per reading (0) */
    int rays;        /* 1..SIM_MAX_RAYS (1) */
} sim_ir_params;

/* Laser scanner: n_beams single rays, no specular loss; noise per beam;
 * `spurious` per beam. */
typedef struct {
    double noise;    /* m, 1 sigma (0.01) */
    double spurious; /* probability per beam (0) */
} sim_laser_params;

typedef struct {
    hal_sensor_kind kind;
    int enabled; /* 0: the sensor reads HAL_NO_ECHO (a bumper: never pressed) */
    union {
        sim_sonar_params sonar;
        sim_ir_params ir;
        sim_laser_params laser;
    };
} sim_sensor_params;

typedef enum {
    SIM_POSE_GLOBAL = 0,   /* truth + N(0, C): a GPS / overhead camera */
    SIM_POSE_ODOMETRY = 1, /* integrated from the wheels: drifts */
} sim_pose_mode;

/* GLOBAL: each frame's pose is the true pose plus independent Gaussian
 * noise of sigma_x, sigma_y (m) and sigma_theta_deg; all zero is the truth.
 * ODOMETRY: the pose starts at the true start pose and is integrated from
 * the wheels' encoder distances; a wheel moving d metres is measured as
 * d * (1 + slip * |N(0,1)|) + N(0, odo_noise^2 * |d|) per physics step
 * (odo_noise in sqrt(m): 0.01 gives 1 cm 1-sigma after 1 m of wheel
 * travel; slip: the wheels over-count by slip * |N(0,1)|, on average
 * 0.8 * slip, as when they spin on a slippery floor). d is how far the
 * wheel really rolled (sim_wheel_motion): a robot held by a wall stands
 * in its odometry too. */
typedef struct {
    sim_pose_mode mode;
    double sigma_x, sigma_y; /* m (0.02) */
    double sigma_theta_deg;  /* degrees (1) */
    double odo_noise;        /* sqrt(m) (0.005) */
    double odo_slip;         /* fraction (0) */
} sim_pose_params;

sim_sensor_params sim_sensor_defaults(hal_sensor_kind kind);
sim_pose_params sim_pose_defaults(void);
/* The parameters are within their ranges (noise >= 0, probabilities in
 * [0, 1], specular in [0, 90], rays in 1..SIM_MAX_RAYS). 1 if so. */
int sim_sensor_params_ok(const sim_sensor_params *p);
int sim_pose_params_ok(const sim_pose_params *p);

#endif /* SIM_PARAMS_H */
