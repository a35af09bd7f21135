/*
 * sensors.h: the simulated sensors. Geometry from raycasts (sim_raycast),
 * errors from the per-sensor models of sim_params.h:
 *
 *   sonar   the nearest surface inside the beam (sensor_beam), lost when
 *           its incidence exceeds specular_deg; or (exact 0) a cone of
 *           `rays` rays over the beam width, a ray whose incidence on the
 *           surface (angle between the ray and the surface normal) exceeds
 *           specular_deg reflected away, the nearest echoing ray; Gaussian noise; a
 *           rare spurious short reading; nearer than range_min reads
 *           range_min, beyond range_max (after noise) is HAL_NO_ECHO;
 *   IR      the same cone model without specular loss (diffuse), short range;
 *   laser   n_beams single rays spread evenly over the field of view
 *           (360 degrees: n_beams evenly round the circle), noise per beam;
 *           its range[] entry is its nearest beam;
 *   bumper  pressed when a contact normal (from the robot into what it
 *           touches) lies within the bumper's arc: heading +- beam/2.
 *
 * Robots see other robots' bodies, never their own.
 */
#ifndef SENSORS_H
#define SENSORS_H

#include "hal/hal.h"
#include "host/simulator/sim_params.h"
#include "host/simulator/sim_physics.h"
#include "host/simulator/sim_rng.h"

/* What one robot's sensors read the world with, at one instant. */
typedef struct {
    const sim_physics *phys;
    int robot;                     /* its body is invisible to its sensors */
    double x, y, theta;            /* its true pose */
    const hal_robot_desc *desc;
    const sim_sensor_params *params; /* per desc->sensor[i] */
    sim_rng *rng;                  /* the noise */
    const double *contacts;        /* contact normal angles (world, rad) */
    int n_contacts;
} sensors_in;

/* The noiseless reading of a cone (sonar/IR) from (sx, sy) along axis
 * (world, rad): the nearest ray hit within range_max whose incidence is at
 * most max_incidence_deg (>= 90: no specular loss), clamped up to
 * range_min; HAL_NO_ECHO when no ray echoes. *n_specular (may be NULL)
 * counts the rays lost to specular reflection (nearer than the echo found
 * by the rays before them: each ray is cast only as far as the best echo
 * so far). Rays go from axis - beam/2 to axis + beam/2 in order. */
double sensor_cone(const sim_physics *p, int exclude, double sx, double sy, double axis,
                   const hal_sensor_desc *d, int rays, double max_incidence_deg,
                   int *n_specular);

/* The noiseless reading of the exact beam (sim_cone): the nearest point of
 * anything inside the wedge of half width beam/2 (at most just under 90
 * degrees) within range_max whose incidence is at most max_incidence_deg,
 * clamped up to range_min; HAL_NO_ECHO when nothing echoes. *n_specular
 * (may be NULL) counts nearer points lost to specular reflection. */
double sensor_beam(const sim_physics *p, int exclude, double sx, double sy, double axis,
                   const hal_sensor_desc *d, double max_incidence_deg, int *n_specular);

/* A noiseless reading with the error model applied: + N(0, noise^2),
 * spurious replacement with probability spurious, clamped to
 * [range_min, range_max] (beyond: HAL_NO_ECHO). HAL_NO_ECHO stays so. */
double sensor_corrupt(double r, const hal_sensor_desc *d, double noise, double spurious,
                      sim_rng *rng);

/* Bumper bits for contact normals at angles[] (world) of a robot heading
 * theta: bit b is the b-th bumper of the description. */
uint32_t sensor_bumpers(const hal_robot_desc *d, const sim_sensor_params *params, double theta,
                        const double *angles, int n);

/* Fill out->range[], n_ranges, scan[], n_scan and bumpers (not the pose,
 * t or seq). */
void sensors_read(const sensors_in *in, hal_frame *out);

#endif /* SENSORS_H */
