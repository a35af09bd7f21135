/* sim.c: the simulation loop: drive, physics sub-steps, contacts, frames. */
#include "host/simulator/sim.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "host/simulator/sensors.h"
#include "host/simulator/sim_pose.h"
#include "host/simulator/sim_rng.h"

#define MAX_CONTACTS 16

enum { STREAM_SENSE = 1, STREAM_ODO = 2 };

typedef struct {
    hal_cmd cmd;
    double left, right;      /* wheel speeds, m/s */
    double mean_left, mean_right; /* their means over the last sub-step */
    double turn_left, turn_right; /* how fast the wheels really turn: m/s at the rim */
    double turn_mean_left, turn_mean_right; /* ... their means over the last sub-step */
    double x0, y0, th0;      /* the body's pose before the sub-step */
    sim_odometry odo;
    sim_rng rng_sense, rng_odo;
    uint32_t bumpers_step;   /* bumpers touched during the last step */
    double distance;
    double last_x, last_y;
    int frame_valid;
    hal_frame frame;
} robot_state;

struct sim {
    world_t world;
    sim_def def;
    sim_physics *phys;
    robot_state *rs;
    double t;
    uint64_t steps;
};

sim_def sim_default_def(void)
{
    sim_def d = {.physics_dt = 0.05, .velocity_iterations = 6, .position_iterations = 2,
                 .control_dt = 0.1};
    return d;
}

static int bad(const sim_t *s, int robot)
{
    return !s || robot < 0 || robot >= s->world.n_robots;
}

static void place(sim_t *s, int i, double x, double y, double theta)
{
    robot_state *r = &s->rs[i];
    sim_physics_set_pose(s->phys, i, x, y, theta);
    r->cmd.v = r->cmd.w = 0.0;
    r->left = r->right = 0.0;
    r->turn_left = r->turn_right = 0.0;
    sim_odometry_reset(&r->odo, x, y, theta);
    r->bumpers_step = 0;
    r->distance = 0.0;
    r->last_x = x;
    r->last_y = y;
    r->frame_valid = 0;
    hal_frame_clear(&r->frame, &s->world.robot[i].desc);
}

static void set_sonar_model(world_t *w, int exact)
{
    for (int i = 0; i < w->n_robots; i++) {
        world_robot *r = &w->robot[i];
        for (int k = 0; k < r->desc.n_sensors; k++) {
            if (r->desc.sensor[k].kind == HAL_SONAR) {
                r->sensor[k].sonar.exact = exact;
            }
        }
    }
}

sim_t *sim_create(const world_t *w, uint64_t seed, const sim_def *def)
{
    if (!w || world_validate(w, NULL, NULL, 0) != 0) {
        return NULL;
    }
    sim_t *s = calloc(1, sizeof *s);
    if (!s) {
        return NULL;
    }
    s->def = def ? *def : sim_default_def();
    if (!(s->def.physics_dt > 0.0) || !(s->def.control_dt > 0.0) ||
        s->def.velocity_iterations < 1 || s->def.position_iterations < 1 ||
        s->def.sonar_model < SIM_SONAR_WORLD || s->def.sonar_model > SIM_SONAR_RAYS) {
        free(s);
        return NULL;
    }
    if (world_copy(&s->world, w) != 0) {
        free(s);
        return NULL;
    }
    if (s->def.sonar_model != SIM_SONAR_WORLD) {
        set_sonar_model(&s->world, s->def.sonar_model == SIM_SONAR_EXACT);
    }
    int n = s->world.n_robots;
    s->rs = calloc((size_t)(n > 0 ? n : 1), sizeof *s->rs);
    s->phys = sim_physics_create(&s->world);
    if (!s->rs || !s->phys) {
        sim_destroy(s);
        return NULL;
    }
    for (int i = 0; i < n; i++) {
        const world_robot *wr = &s->world.robot[i];
        double th = wr->deg * M_PI / 180.0;
        if (sim_physics_add_robot(s->phys, &wr->desc, wr->x, wr->y, th) != i) {
            sim_destroy(s);
            return NULL;
        }
        sim_rng_seed(&s->rs[i].rng_sense, seed, (uint64_t)i * 16 + STREAM_SENSE);
        sim_rng_seed(&s->rs[i].rng_odo, seed, (uint64_t)i * 16 + STREAM_ODO);
        place(s, i, wr->x, wr->y, th);
    }
    return s;
}

void sim_destroy(sim_t *s)
{
    if (!s) {
        return;
    }
    sim_physics_destroy(s->phys);
    free(s->rs);
    world_free(&s->world);
    free(s);
}

const world_t *sim_world(const sim_t *s) { return &s->world; }
const sim_def *sim_get_def(const sim_t *s) { return &s->def; }
int sim_n_robots(const sim_t *s) { return s ? s->world.n_robots : 0; }
double sim_time(const sim_t *s) { return s->t; }
uint64_t sim_steps(const sim_t *s) { return s->steps; }
const sim_physics *sim_get_physics(const sim_t *s) { return s->phys; }

int sim_robot_index(const sim_t *s, const char *name)
{
    return s && name ? world_find_robot(&s->world, name) : -1;
}

const world_robot *sim_robot(const sim_t *s, int robot)
{
    return bad(s, robot) ? NULL : &s->world.robot[robot];
}

const hal_robot_desc *sim_robot_desc(const sim_t *s, int robot)
{
    return bad(s, robot) ? NULL : &s->world.robot[robot].desc;
}

int sim_set_cmd(sim_t *s, int robot, const hal_cmd *cmd)
{
    if (bad(s, robot) || !cmd || !isfinite(cmd->v) || !isfinite(cmd->w)) {
        return HAL_ERR_ARG;
    }
    s->rs[robot].cmd = *cmd;
    return HAL_OK;
}

hal_cmd sim_get_cmd(const sim_t *s, int robot)
{
    hal_cmd z = {0.0, 0.0};
    return bad(s, robot) ? z : s->rs[robot].cmd;
}

static double clampd(double v, double lim)
{
    return v > lim ? lim : (v < -lim ? -lim : v);
}

/* The wheel speeds one sub-step of h seconds after commanding (v, w);
 * *al, *ar: their means over the sub-step (the speeds ramp linearly). */
static void drive(const hal_robot_desc *d, robot_state *r, double h, double *al, double *ar)
{
    double l0 = r->left, r0 = r->right;
    double v = clampd(r->cmd.v, d->v_max), w = clampd(r->cmd.w, d->w_max);
    double tl = v - 0.5 * w * d->wheel_base, tr = v + 0.5 * w * d->wheel_base;
    double big = fmax(fabs(tl), fabs(tr));
    if (big > d->wheel_max) {
        tl *= d->wheel_max / big;
        tr *= d->wheel_max / big;
    }
    double dv = d->accel_max * h;
    r->left += clampd(tl - r->left, dv);
    r->right += clampd(tr - r->right, dv);
    *al = 0.5 * (l0 + r->left);
    *ar = 0.5 * (r0 + r->right);
}

/* A body that went where it was driven within these per sub-step (Box2D
 * keeps positions in float: a few micrometres at 20 m) was not held. */
#define FREE_M 1e-4
#define FREE_RAD 1e-4

/* How the wheels turned in the sub-step of h seconds just taken, the body
 * having been at (x0, y0, th0) before it. When the body went where it was
 * driven, the wheels turned as the motors drove them (exactly, so that
 * nothing changes for a robot that touches nothing); when something held
 * or pushed it, the wheels rolled with the body: its travel along the
 * heading half-way through the step and its turn, so a blocked wheel
 * stands and a sideways slide turns no wheel. */
static void wheel_turns(sim_t *s, int i, double x0, double y0, double th0, double h)
{
    robot_state *r = &s->rs[i];
    double x, y, th;
    sim_physics_pose(s->phys, i, &x, &y, &th);
    double b = s->world.robot[i].desc.wheel_base;
    double turn = remainder(th - th0, 2.0 * M_PI), mid = th0 + 0.5 * turn;
    double along = (x - x0) * cos(mid) + (y - y0) * sin(mid);
    double v = 0.5 * (r->mean_left + r->mean_right), w = (r->mean_right - r->mean_left) / b;
    if (fabs(along - v * h) < FREE_M && fabs(turn - w * h) < FREE_RAD) {
        r->turn_left = r->left;
        r->turn_right = r->right;
        r->turn_mean_left = r->mean_left;
        r->turn_mean_right = r->mean_right;
        return;
    }
    r->turn_left = r->turn_mean_left = (along - 0.5 * turn * b) / h;
    r->turn_right = r->turn_mean_right = (along + 0.5 * turn * b) / h;
}

static void substep(sim_t *s, double h)
{
    int n = s->world.n_robots;
    for (int i = 0; i < n; i++) {
        const hal_robot_desc *d = &s->world.robot[i].desc;
        robot_state *r = &s->rs[i];
        sim_physics_pose(s->phys, i, &r->x0, &r->y0, &r->th0);
        drive(d, r, h, &r->mean_left, &r->mean_right);
        sim_physics_set_velocity(s->phys, i, 0.5 * (r->mean_left + r->mean_right),
                                 (r->mean_right - r->mean_left) / d->wheel_base, h);
    }
    sim_physics_step(s->phys, h, s->def.velocity_iterations, s->def.position_iterations);
    for (int i = 0; i < n; i++) {
        const world_robot *wr = &s->world.robot[i];
        robot_state *r = &s->rs[i];
        double ang[MAX_CONTACTS];
        int k = sim_physics_contacts(s->phys, i, ang, MAX_CONTACTS);
        if (k > 0) {
            double x, y, th;
            sim_physics_pose(s->phys, i, &x, &y, &th);
            r->bumpers_step |= sensor_bumpers(&wr->desc, wr->sensor, th, ang,
                                              k < MAX_CONTACTS ? k : MAX_CONTACTS);
        }
        wheel_turns(s, i, r->x0, r->y0, r->th0, h);
        if (wr->pose.mode == SIM_POSE_ODOMETRY) {
            sim_odometry_update(&r->odo, &wr->pose, r->turn_mean_left * h,
                                r->turn_mean_right * h, wr->desc.wheel_base, &r->rng_odo);
        }
    }
}

void sim_step(sim_t *s, double dt)
{
    if (!s || !(dt > 0.0)) {
        return;
    }
    int n_sub = (int)ceil(dt / s->def.physics_dt - 1e-9);
    n_sub = n_sub < 1 ? 1 : n_sub;
    double h = dt / n_sub;
    for (int i = 0; i < s->world.n_robots; i++) {
        s->rs[i].bumpers_step = 0;
        s->rs[i].frame_valid = 0;
    }
    for (int k = 0; k < n_sub; k++) {
        substep(s, h);
    }
    for (int i = 0; i < s->world.n_robots; i++) {
        robot_state *r = &s->rs[i];
        double x, y, th;
        sim_physics_pose(s->phys, i, &x, &y, &th);
        r->distance += hypot(x - r->last_x, y - r->last_y);
        r->last_x = x;
        r->last_y = y;
    }
    s->t += dt;
    s->steps++;
}

int sim_frame(sim_t *s, int robot, hal_frame *out)
{
    if (bad(s, robot) || !out) {
        return HAL_ERR_ARG;
    }
    robot_state *r = &s->rs[robot];
    if (!r->frame_valid) {
        const world_robot *wr = &s->world.robot[robot];
        hal_frame *f = &r->frame; /* cleared in place(): entries past n stay NO_ECHO */
        double x, y, th;
        sim_physics_pose(s->phys, robot, &x, &y, &th);
        double now[MAX_CONTACTS];
        int k = sim_physics_contacts(s->phys, robot, now, MAX_CONTACTS);
        sensors_in in = {.phys = s->phys, .robot = robot, .x = x, .y = y, .theta = th,
                         .desc = &wr->desc, .params = wr->sensor, .rng = &r->rng_sense,
                         .contacts = now, .n_contacts = k < MAX_CONTACTS ? k : MAX_CONTACTS};
        sensors_read(&in, f);
        f->bumpers |= r->bumpers_step;
        sim_pose_report(&wr->pose, &r->odo, x, y, th, &r->rng_sense, f);
        f->t = s->t;
        f->seq = (uint32_t)s->steps;
        r->frame_valid = 1;
    }
    memcpy(out, &r->frame, sizeof *out);
    return HAL_OK;
}

sim_pose sim_truth_pose(const sim_t *s, int robot)
{
    sim_pose p = {0.0, 0.0, 0.0};
    if (!bad(s, robot)) {
        sim_physics_pose(s->phys, robot, &p.x, &p.y, &p.theta);
    }
    return p;
}

void sim_truth_speed(const sim_t *s, int robot, double *v, double *w)
{
    double vx = 0.0, vy = 0.0, om = 0.0;
    if (!bad(s, robot)) {
        sim_pose p = sim_truth_pose(s, robot);
        sim_physics_velocity(s->phys, robot, &vx, &vy, &om);
        vx = vx * cos(p.theta) + vy * sin(p.theta);
    }
    *v = vx;
    *w = om;
}

void sim_wheel_speeds(const sim_t *s, int robot, double *left, double *right)
{
    *left = bad(s, robot) ? 0.0 : s->rs[robot].left;
    *right = bad(s, robot) ? 0.0 : s->rs[robot].right;
}

void sim_wheel_motion(const sim_t *s, int robot, double *left, double *right)
{
    *left = bad(s, robot) ? 0.0 : s->rs[robot].turn_left;
    *right = bad(s, robot) ? 0.0 : s->rs[robot].turn_right;
}

uint32_t sim_collisions(const sim_t *s, int robot)
{
    return bad(s, robot) ? 0 : sim_physics_contact_begins(s->phys, robot);
}

uint32_t sim_robot_collisions(const sim_t *s, int robot)
{
    return bad(s, robot) ? 0 : sim_physics_robot_contact_begins(s->phys, robot);
}

int sim_touching(const sim_t *s, int robot)
{
    double a[1];
    return bad(s, robot) ? 0 : sim_physics_contacts(s->phys, robot, a, 1) > 0;
}

double sim_distance(const sim_t *s, int robot)
{
    return bad(s, robot) ? 0.0 : s->rs[robot].distance;
}

int sim_reset_robot(sim_t *s, int robot, const sim_pose *pose)
{
    if (bad(s, robot)) {
        return HAL_ERR_ARG;
    }
    const world_robot *wr = &s->world.robot[robot];
    if (pose) {
        place(s, robot, pose->x, pose->y, pose->theta);
    } else {
        place(s, robot, wr->x, wr->y, wr->deg * M_PI / 180.0);
    }
    return HAL_OK;
}

int sim_set_goal(sim_t *s, int robot, double gx, double gy)
{
    if (bad(s, robot) || !isfinite(gx) || !isfinite(gy)) {
        return HAL_ERR_ARG;
    }
    s->world.robot[robot].goal_x = gx;
    s->world.robot[robot].goal_y = gy;
    return HAL_OK;
}
