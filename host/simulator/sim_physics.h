/*
 * sim_physics.h: the C interface of the physics (Box2D 2.4, wrapped in
 * sim_physics.cpp, the simulator's only C++). Rigid bodies in the plane,
 * no gravity: the world's static obstacles and the bounds' four walls, one
 * dynamic body per robot shaped as its footprint.
 *
 * Drive model: the caller sets each robot's body-frame velocity (forward
 * speed v along its heading, angular speed w) before every step; the
 * dynamic body is then moved by Box2D's solver, so contacts stop it, slide
 * it along walls and let robots push one another, but between contacts it
 * moves exactly as commanded (a kinematic drive on a dynamic body; no
 * wheel-slip dynamics). The bodies never sleep.
 *
 * Box2D computes in float; the results are deterministic for the same
 * sequence of calls on the same build.
 *
 * Raycasts see static obstacles and robot bodies (except the excluded
 * robot). Non-convex polygons are chain loops (hollow): rays and bodies
 * are stopped by their edges from outside. They do not walk Box2D's
 * broadphase tree (its cost per ray grew with the size of the world) but
 * a uniform grid over the bounds: the static shapes binned once, the
 * robots after every step and teleport; a ray tests only the shapes in the
 * cells it crosses, nearest cells first, with Box2D's own shape tests, so
 * its cost depends on what is near it, not on the world's size or robot
 * count, and it finds the hits Box2D's world raycast finds.
 */
#ifndef SIM_PHYSICS_H
#define SIM_PHYSICS_H

#include <stdint.h>

#include "hal/hal.h"
#include "host/simulator/world.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sim_physics sim_physics;

/* The nearest thing along a ray. */
typedef struct {
    double dist;   /* m from the ray's origin */
    double nx, ny; /* the surface's unit normal at the hit, facing the ray */
    double dx, dy; /* the ray's unit direction (cos, sin of its angle) */
    int robot;     /* index of the robot hit, or -1 for a static obstacle */
} sim_ray_hit;

/* The static world: obstacles and the bounds' walls. NULL when out of
 * memory. The world must be valid (world_validate). */
sim_physics *sim_physics_create(const world_t *w);
void sim_physics_destroy(sim_physics *p);

/* A robot body at (x, y, theta); its index (0, 1, ...) or -1. */
int sim_physics_add_robot(sim_physics *p, const hal_robot_desc *d, double x, double y,
                          double theta);
int sim_physics_n_robots(const sim_physics *p);

/* Teleport: pose set, velocity zero. */
void sim_physics_set_pose(sim_physics *p, int robot, double x, double y, double theta);
/* Body-frame velocity for the next step of dt seconds: v (m/s) along the
 * heading, w (rad/s). The linear velocity points along the heading at the
 * middle of the step, so that a constant (v, w) follows the exact arc
 * (Box2D integrates positions with explicit Euler). */
void sim_physics_set_velocity(sim_physics *p, int robot, double v, double w, double dt);
/* Advance by dt seconds (one Box2D step). */
void sim_physics_step(sim_physics *p, double dt, int velocity_iterations, int position_iterations);

/* The body's pose: m, m, rad in (-pi, pi]. */
void sim_physics_pose(const sim_physics *p, int robot, double *x, double *y, double *theta);
/* The velocity of the body's origin (the axle's centre) in the world
 * frame, and its angular speed: m/s, m/s, rad/s. */
void sim_physics_velocity(const sim_physics *p, int robot, double *vx, double *vy, double *w);

/* The directions (world frame, rad) of the contact normals pointing from
 * the robot into what it touches, for every touching contact now; returns
 * how many (at most max are written). */
int sim_physics_contacts(const sim_physics *p, int robot, double *angles, int max);
/* How many contacts have begun touching this robot since it was created
 * (robot-robot contacts count for both). */
uint32_t sim_physics_contact_begins(const sim_physics *p, int robot);
/* Of those, the contacts with another robot. */
uint32_t sim_physics_robot_contact_begins(const sim_physics *p, int robot);

/* Cast a ray from (x, y) at angle (world, rad) up to max metres, ignoring
 * the body of robot exclude (-1: none). 1 and *hit filled when something
 * is within max, else 0. A ray that starts inside a solid shape does not
 * see that shape. */
int sim_raycast(const sim_physics *p, double x, double y, double angle, double max, int exclude,
                sim_ray_hit *hit);

/* A sonar's beam from (x, y) along axis, half beam width half (0..pi/2),
 * exact (cone_geom.h): the nearest point of anything within the wedge and
 * within max (robot exclude's own body aside) whose incidence has a cosine
 * of at least cos_min (-1: no specular loss) gives the echo. 1 with *dist,
 * or 0 when nothing echoes. *lost (may be NULL) counts the nearer points
 * lost to specular reflection. */
int sim_cone(const sim_physics *p, double x, double y, double axis, double half, double max,
             int exclude, double cos_min, double *dist, int *lost);

#ifdef __cplusplus
}
#endif

#endif /* SIM_PHYSICS_H */
