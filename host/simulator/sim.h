/*
 * sim.h: the in-process simulation: a world, its robots, physics, sensors
 * and pose models, advanced in fixed steps by the caller.
 *
 *   sim_t *s = sim_create(&world, seed, NULL);      // defaults
 *   for (;;) {
 *       for each robot i: sim_frame(s, i, &f); ...; sim_set_cmd(s, i, &cmd);
 *       sim_step(s, 0.1);
 *   }
 *   sim_destroy(s);
 *
 * Time: sim_step(dt) advances simulated time by dt in ceil(dt / physics_dt)
 * equal physics sub-steps. Per sub-step, for every robot: the commanded
 * (v, w) is clamped to the robot's limits (|v| <= v_max, |w| <= w_max,
 * wheels scaled together to |wheel| <= wheel_max), each wheel's speed moves
 * towards its target by at most accel_max * h, the body gets the resulting
 * velocity (sim_physics.h: a kinematic drive on a dynamic body), Box2D
 * steps, contacts are collected (bumpers, collision counts) and the
 * odometry integrates the wheels' travel. The travel is the wheels' real
 * motion (sim_wheel_motion): while the robot touches something, the body's
 * velocity at each wheel, so a wheel against a wall stands still and the
 * odometry with it, as the encoders of a stalled motor do.
 *
 * Frames: sim_frame returns robot i's readings at the current time: the
 * sensors see the bodies where they are now; bumpers are those touched at
 * any sub-step of the last sim_step (or now); the pose is the robot's pose
 * model. A frame is computed once per step and cached: sim_frame twice in
 * one step gives the same frame. t = sim_time(), seq = the step count.
 *
 * Randomness: one seed per simulation; each robot has its own streams for
 * sensor noise and for odometry, so reading robot A's frame never changes
 * robot B's noise. Same world + seed + sequence of calls => bit-identical
 * results on the same build.
 *
 * Robots are numbered in world order (0 .. sim_n_robots - 1). Functions
 * taking a robot index ignore an out-of-range index (or return an error /
 * zero value as stated). A sim_t is used by one thread at a time; separate
 * sim_t's are independent (the trainer may run one per thread).
 *
 * For the parts built on top (the LCM server, rendering, shortest paths):
 *   geometry    sim_world(s): bounds, obstacles (world_obj_outline gives a
 *               drawable outline of each), robots' start poses and goals;
 *   robots      sim_truth_pose + sim_robot_desc(s, i)->footprint (robot
 *               frame, geom_transform to place it), sim_truth_speed,
 *               sim_collisions, sim_touching, sim_distance;
 *   sensing     sim_frame (what the robot is told; with desc->sensor[] the
 *               pose and cone of every reading, for drawing), and
 *               sim_raycast(sim_get_physics(s), ...) for extra rays;
 *   commanding  sim_set_cmd per robot, then sim_step: a server that takes
 *               commands from clients steps the sim itself, in lockstep or
 *               on a clock; it should never step from two threads.
 */
#ifndef SIM_H
#define SIM_H

#include <stdint.h>

#include "hal/hal.h"
#include "host/simulator/sim_physics.h"
#include "host/simulator/world.h"

typedef struct sim sim_t;

/* The simulation's configuration (Box2D style: sim_default_def, then
 * change what differs). */
typedef struct {
    double physics_dt;       /* s, the longest physics sub-step (0.05) */
    int velocity_iterations; /* Box2D solver (6) */
    int position_iterations; /* Box2D solver (2) */
    double control_dt;       /* s, the period the in-process HAL steps by (0.1) */
    int sonar_model;         /* SIM_SONAR_WORLD: each sonar as its world says
                                (the exact beam unless `exact 0`); SIM_SONAR_EXACT
                                or SIM_SONAR_RAYS: every sonar so (SIM_SONAR_WORLD) */
} sim_def;

enum { SIM_SONAR_WORLD = 0, SIM_SONAR_EXACT = 1, SIM_SONAR_RAYS = 2 };

typedef struct {
    double x, y;   /* m */
    double theta;  /* rad, (-pi, pi] */
} sim_pose;

sim_def sim_default_def(void);

/* A simulation of a copy of the world (the caller keeps its world_t); the
 * world must be valid (it is checked: NULL when not, or out of memory).
 * def NULL: sim_default_def(). */
sim_t *sim_create(const world_t *w, uint64_t seed, const sim_def *def);
void sim_destroy(sim_t *s);

const world_t *sim_world(const sim_t *s);
const sim_def *sim_get_def(const sim_t *s);
int sim_n_robots(const sim_t *s);
int sim_robot_index(const sim_t *s, const char *name); /* -1 when none */
/* The robot's world entry: name, start, goal, description, error models. */
const world_robot *sim_robot(const sim_t *s, int robot);
const hal_robot_desc *sim_robot_desc(const sim_t *s, int robot);

/* The command in force from the next sim_step on. HAL_OK or HAL_ERR_ARG. */
int sim_set_cmd(sim_t *s, int robot, const hal_cmd *cmd);
hal_cmd sim_get_cmd(const sim_t *s, int robot);
/* Advance every robot by dt > 0 seconds. */
void sim_step(sim_t *s, double dt);
double sim_time(const sim_t *s);      /* s since creation */
uint64_t sim_steps(const sim_t *s);   /* sim_step calls since creation */

/* Robot i's frame now (see above). HAL_OK or HAL_ERR_ARG. */
int sim_frame(sim_t *s, int robot, hal_frame *out);

/* The truth, for scoring, rendering and tests. */
sim_pose sim_truth_pose(const sim_t *s, int robot);
/* Body-frame speeds of the body now: v along the heading, w (rad/s). */
void sim_truth_speed(const sim_t *s, int robot, double *v, double *w);
/* Current wheel speeds (m/s) the motors drive at, after the acceleration
 * limit (what they would turn at if nothing held the robot). */
void sim_wheel_speeds(const sim_t *s, int robot, double *left, double *right);
/* How fast the wheels really turn (m/s at the rim) in the last physics
 * sub-step: the motors' speeds while nothing touches the robot, else the
 * body's motion at each wheel (a robot pushing a wall: 0; sliding along
 * it: the rolling part only). The encoders and the odometry see this. */
void sim_wheel_motion(const sim_t *s, int robot, double *left, double *right);
/* Contacts that began touching the robot since creation (walls, obstacles
 * and other robots; a robot-robot contact counts for both). */
uint32_t sim_collisions(const sim_t *s, int robot);
/* Of those, the contacts with another robot. */
uint32_t sim_robot_collisions(const sim_t *s, int robot);
/* The robot touches something now. */
int sim_touching(const sim_t *s, int robot);
/* Metres travelled by the body since creation (or the last reset). */
double sim_distance(const sim_t *s, int robot);

/* Put a robot at pose (NULL: its start pose), at rest, its odometry
 * restarted there, its command zero, its distance zero; its collision
 * count is kept. For the trainer's episodes. HAL_OK or HAL_ERR_ARG. */
int sim_reset_robot(sim_t *s, int robot, const sim_pose *pose);
/* Move a robot's goal (the world copy's goal_x, goal_y). */
int sim_set_goal(sim_t *s, int robot, double gx, double gy);

/* The physics, for raycasts by other parts (rendering a sonar cone, the
 * LCM server's laser view): sim_raycast(sim_get_physics(s), ...). */
const sim_physics *sim_get_physics(const sim_t *s);

#endif /* SIM_H */
