/* learn_episode.c: one episode of one base in the training world
 * (learn_episode.h): the start pose, the controller, the step's outcome for
 * learn_reward, and a whole episode with fixed rules. Used by the
 * classifier learner (learn.c: its episodes and checks) and by
 * `./trainer pitt` (pitt.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "host/simulator/sim.h"
#include "host/simulator/world_gen.h"
#include "host/trainer/learn_episode.h"
#include "host/trainer/learn_suite.h"
#include "hal/hal_nav.h"

uint64_t learn_mix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static double unit01(uint64_t *x)
{
    return (double)(learn_mix64(x) >> 11) / 9007199254740992.0;
}

enum { SALT_POSE = 0x51, SALT_SIM = 0x5e, SALT_WORLD = 0x57, SALT_ROBOT = 0x52 };

static uint64_t episode_key(uint32_t seed, uint32_t e, uint32_t salt)
{
    uint64_t k = ((uint64_t)seed << 32) ^ (uint64_t)e;
    uint64_t s = k ^ ((uint64_t)salt << 56);
    (void)learn_mix64(&s);
    return s;
}

uint64_t learn_sim_seed(uint32_t seed, uint32_t index)
{
    return episode_key(seed, index, SALT_SIM);
}

void learn_start_pose(const learn_env_t *env, const learn_def_t *def, uint32_t seed, uint32_t e,
                      world_t *scratch, double *x, double *y, double *theta)
{
    /* The nominal pose by value: scratch may be env->world itself (a
     * generated world per episode), and the tries below move its robot. */
    const world_robot *wr = &env->world->robot[env->robot];
    const double x0 = wr->x, y0 = wr->y, deg0 = wr->deg;
    *x = x0;
    *y = y0;
    double deg = deg0;
    if (def->jitter_m > 0 || def->jitter_deg > 0) {
        uint64_t k = episode_key(seed, e, SALT_POSE);
        world_robot *sr = &scratch->robot[env->robot];
        for (int tries = 0; tries < 32; tries++) {
            double r = def->jitter_m * sqrt(unit01(&k));
            double a = 2.0 * M_PI * unit01(&k);
            double dd = def->jitter_deg * (2.0 * unit01(&k) - 1.0);
            sr->x = x0 + r * cos(a);
            sr->y = y0 + r * sin(a);
            sr->deg = deg0 + dd;
            if (world_validate(scratch, NULL, NULL, 0) == 0) {
                *x = sr->x;
                *y = sr->y;
                deg = sr->deg;
                break;
            }
        }
        sr->x = x0;
        sr->y = y0;
        sr->deg = deg0;
    }
    double th = fmod(deg, 360.0);
    if (th > 180.0) {
        th -= 360.0;
    } else if (th <= -180.0) {
        th += 360.0;
    }
    *theta = th * M_PI / 180.0;
}

uint32_t learn_max_steps(const learn_def_t *def)
{
    double steps = ceil(def->time_limit / def->control_dt - 1e-9);
    return steps < 1 ? 1u : steps > 4e9 ? 4000000000u : (uint32_t)steps;
}

int learn_nav_def(const learn_env_t *env, nav_base_t base, const fz_engine_t *engine,
                  nav_def_t *out, char *err, size_t errlen)
{
    ctl_rules_t rules;
    if (ctl_rules_from_file(env->rules, env->rules_spec, &rules, err, errlen) != 0) {
        return -1;
    }
    rules.base[base] = engine;
    const world_robot *wr = &env->world->robot[env->robot];
    if (ctl_nav_def(&wr->desc, &rules, out, err, errlen) != 0) {
        return -1;
    }
    out->selector = NAV_SEL_FIXED;
    out->fixed_base = base;
    /* The rules learn on their own, as in the paper: no clearance guard
     * cuts their speed or hides their collisions. */
    out->guard.enabled = 0;
    if (base != NAV_BG) {
        out->goal_tolerance_m = 0; /* wall following has no goal to stop at */
    }
    return 0;
}

static int fail(char *err, size_t errlen, const char *what)
{
    snprintf(err, errlen, "%s", what);
    return -1;
}

/* The sensors of the learning robot in the episode's simulation now. */
static int robot_sensors(const learn_episode_t *e, int robot, nav_sensors_t *s, char *err,
                         size_t errlen)
{
    hal_frame f;
    const hal_robot_desc *d = sim_robot_desc(e->sim, robot);
    if (sim_frame(e->sim, robot, &f) != HAL_OK || hal_frame_to_nav(&f, d, s) != HAL_OK) {
        return fail(err, errlen, "the robot's frame does not fit the controller");
    }
    return 0;
}

static int read_sensors(const learn_episode_t *e, nav_sensors_t *s, char *err, size_t errlen)
{
    return robot_sensors(e, e->robot, s, err, errlen);
}

/* The nearest reading for the danger zone: the side groups' readings count
 * twice (something beside the robot is half as pressing as something ahead
 * of it, and a followed wall is beside it). */
static fx_q16_t nearest(const nav_def_t *d, const nav_sensors_t *s)
{
    fx_q16_t m = NAV_NO_ECHO;
    for (uint8_t g = 0; g < d->groups.n_groups; g++) {
        fx_q16_t v = nav_group_range(&d->groups, g, s);
        if (v != NAV_NO_ECHO && (g == d->left_group || g == d->right_group) &&
            d->groups.n_groups > 2) {
            v = fx_q16_add(v, v);
        }
        m = v < m ? v : m;
    }
    return m;
}

/* The goal's distance (m) and bearing from the heading (degrees), truth. */
static double goal_dist(const learn_episode_t *e, fx_q16_t *bearing_deg)
{
    sim_pose p = sim_truth_pose(e->sim, e->robot);
    double b = (atan2(e->goal_y - p.y, e->goal_x - p.x) - p.theta) * 180.0 / M_PI;
    b = fmod(b, 360.0);
    if (b > 180.0) {
        b -= 360.0;
    } else if (b <= -180.0) {
        b += 360.0;
    }
    *bearing_deg = hal_to_q16(b);
    return hypot(e->goal_x - p.x, e->goal_y - p.y);
}

uint32_t learn_episode_world(const learn_env_t *env, uint32_t seed, uint32_t index)
{
    uint64_t span = (uint64_t)env->gen_last - env->gen_first + 1u;
    return (uint32_t)(env->gen_first + episode_key(seed, index, SALT_WORLD) % span);
}

void learn_episode_suite_world(const learn_env_t *env, uint32_t seed, uint32_t index, int *family,
                               uint32_t *world_seed)
{
    uint64_t k = episode_key(seed, index, SALT_WORLD);
    int n = env->n_fam > 0 ? env->n_fam : 1;
    *family = env->fam[k % (uint64_t)n];
    *world_seed = suite_seed(SUITE_TRAIN, (uint32_t)((k / (uint64_t)n) % LEARN_SUITE_TRAIN_WORLDS));
}

/* Episode index's world made in scratch (LEARN_GEN_WORLDS or _SUITE). */
static int episode_world(const learn_env_t *env, uint32_t seed, uint32_t index, world_t *scratch,
                         char *err, size_t errlen)
{
    world_free(scratch);
    if (env->gen == LEARN_GEN_SUITE) {
        int family;
        uint32_t ws;
        learn_episode_suite_world(env, seed, index, &family, &ws);
        return suite_world(scratch, family, ws, err, errlen);
    }
    world_gen_def gd = world_gen_default_def();
    return world_gen(scratch, &gd, learn_episode_world(env, seed, index), err, errlen);
}

/* The other robots of the episode's world (env->robot learns), each
 * driving to its goal from its world start with the learner's rules. */
static int peers_begin(learn_episode_t *e, const learn_env_t *env, char *err, size_t errlen)
{
    e->n_robots = env->world->n_robots;
    if (e->n_robots < 2) {
        return 0;
    }
    e->peer = calloc((size_t)e->n_robots, sizeof *e->peer);
    e->peer_done = calloc((size_t)e->n_robots, 1);
    if (e->peer == NULL || e->peer_done == NULL) {
        return fail(err, errlen, "out of memory");
    }
    nav_base_t b = e->def->base;
    for (int i = 0; i < e->n_robots; i++) {
        learn_env_t pe = *env;
        pe.robot = i;
        nav_def_t nd;
        if (i == env->robot) {
            continue;
        }
        if (learn_nav_def(&pe, b, e->nav->base[b], &nd, err, errlen) != 0 ||
            nav_init(&e->peer[i], &nd) != NAV_OK) {
            return fail(err, errlen, "a peer's controller could not be set up");
        }
        const world_robot *wr = &env->world->robot[i];
        nav_set_goal(&e->peer[i], hal_to_q16(wr->goal_x), hal_to_q16(wr->goal_y));
    }
    return 0;
}

/* One step of every peer still driving: its command for the step to come. */
static int peers_step(learn_episode_t *e, char *err, size_t errlen)
{
    for (int i = 0; e->peer != NULL && i < e->n_robots; i++) {
        if (i == e->robot || e->peer_done[i]) {
            continue;
        }
        nav_sensors_t s;
        nav_command_t cmd;
        if (robot_sensors(e, i, &s, err, errlen) != 0) {
            return -1;
        }
        nav_step(&e->peer[i], &s, &cmd);
        hal_cmd hc = {0.0, 0.0};
        if (cmd.status == NAV_RUNNING) {
            hc.v = (double)cmd.v / 65536.0;
            hc.w = (double)cmd.w_deg / 65536.0 * M_PI / 180.0;
        } else {
            e->peer_done[i] = 1;
        }
        (void)sim_set_cmd(e->sim, i, &hc);
    }
    return 0;
}

int learn_episode_begin(learn_episode_t *e, uint32_t seed, uint32_t index, uint64_t sim_seed,
                        char *err, size_t errlen)
{
    learn_episode_end(e);
    learn_env_t genv; /* with gen: env with this episode's world */
    const learn_env_t *env = e->env;
    if (env->gen != LEARN_GEN_NONE) {
        if (episode_world(env, seed, index, e->scratch, err, errlen) != 0) {
            return -1;
        }
        genv = *env;
        genv.world = e->scratch;
        genv.robot = 0;
        if (env->gen == LEARN_GEN_SUITE && e->scratch->n_robots > 1) {
            genv.robot = (int)(episode_key(seed, index, SALT_ROBOT) %
                               (uint64_t)e->scratch->n_robots);
        }
        env = &genv;
    }
    e->robot = env->robot;
    const world_robot *wr = &env->world->robot[env->robot];
    sim_def sd = sim_default_def();
    sd.control_dt = e->def->control_dt;
    e->step = 0;
    e->max_steps = learn_max_steps(e->def);
    e->goal_x = wr->goal_x;
    e->goal_y = wr->goal_y;
    sim_pose p;
    learn_start_pose(env, e->def, seed, index, e->scratch, &p.x, &p.y, &p.theta);
    e->sim = sim_create(env->world, sim_seed, &sd);
    if (e->sim == NULL) {
        return fail(err, errlen, "the simulation could not be made");
    }
    if (sim_reset_robot(e->sim, env->robot, &p) != HAL_OK) {
        learn_episode_end(e);
        return fail(err, errlen, "the robot could not be put at its start");
    }
    if (env->gen == LEARN_GEN_SUITE && peers_begin(e, env, err, errlen) != 0) {
        learn_episode_end(e);
        return -1;
    }
    /* The suite's families mix robot models (a Labmate in clutter-lm): the
     * controller is set up for this episode's robot, the learned table the
     * same. A generated world's robot is always the first's. */
    nav_def_t own;
    const nav_def_t *nd = e->nav;
    if (env->gen == LEARN_GEN_SUITE) {
        nav_base_t b = e->def->base;
        if (learn_nav_def(env, b, e->nav->base[b], &own, err, errlen) != 0) {
            learn_episode_end(e);
            return -1;
        }
        nd = &own;
    }
    if (nav_init(&e->ctrl, nd) != NAV_OK) {
        learn_episode_end(e);
        return fail(err, errlen, "the controller could not be set up");
    }
    nav_set_goal(&e->ctrl, hal_to_q16(e->goal_x), hal_to_q16(e->goal_y));
    e->coll_before = sim_collisions(e->sim, e->robot);
    return 0;
}

void learn_episode_end(learn_episode_t *e)
{
    if (e->sim != NULL) {
        sim_destroy(e->sim);
    }
    e->sim = NULL;
    free(e->peer);
    free(e->peer_done);
    e->peer = NULL;
    e->peer_done = NULL;
}

int learn_episode_step(learn_episode_t *e, learn_outcome_t *x, nav_status_t *halted, char *err,
                       size_t errlen)
{
    const int robot = e->robot;
    const nav_def_t *nd = &e->ctrl.def;
    nav_sensors_t s0, s1;
    if (read_sensors(e, &s0, err, errlen) != 0) {
        return -1;
    }
    memset(x, 0, sizeof *x);
    x->near_before_m = nearest(nd, &s0);
    x->wall_before_m = nav_group_range(&nd->groups, e->def->base == NAV_BR ? nd->right_group
                                                                           : nd->left_group, &s0);
    double d0 = goal_dist(e, &x->bearing_before_deg);
    x->o.goal_dist_before_m = hal_to_q16(d0);
    sim_pose p0 = sim_truth_pose(e->sim, robot);
    nav_command_t cmd;
    nav_step(&e->ctrl, &s0, &cmd);
    e->step++;
    if (cmd.status != NAV_RUNNING) {
        *halted = cmd.status;
        return 1;
    }
    hal_cmd hc = {(double)cmd.v / 65536.0, (double)cmd.w_deg / 65536.0 * M_PI / 180.0};
    (void)sim_set_cmd(e->sim, robot, &hc);
    if (peers_step(e, err, errlen) != 0) {
        return -1;
    }
    sim_step(e->sim, e->def->control_dt);
    if (read_sensors(e, &s1, err, errlen) != 0) {
        return -1;
    }
    uint32_t coll = sim_collisions(e->sim, robot);
    x->o.collision = (uint8_t)(coll != e->coll_before || s1.bumpers != 0u);
    e->coll_before = coll;
    double d1 = goal_dist(e, &x->bearing_after_deg);
    sim_pose p1 = sim_truth_pose(e->sim, robot);
    x->travel_m = hal_to_q16(hypot(p1.x - p0.x, p1.y - p0.y));
    /* truncated, as the Q15.16 product would be */
    x->reach_m = (fx_q16_t)((double)nd->base[e->def->base]->outputs[0].max * e->def->control_dt);
    double v = 0, w = 0;
    sim_truth_speed(e->sim, robot, &v, &w);
    x->o.goal_dist_after_m = hal_to_q16(d1);
    x->o.v = hal_to_q16(v);
    x->o.left_m = nav_group_range(&nd->groups, nd->left_group, &s1);
    x->o.right_m = nav_group_range(&nd->groups, nd->right_group, &s1);
    x->near_after_m = nearest(nd, &s1);
    x->front_m = nd->groups.n_groups > 2 ? nav_group_range(&nd->groups, HAL_GROUP_FRONT, &s1)
                                         : NAV_NO_ECHO;
    return 0;
}

int learn_episode_run(learn_episode_t *e, uint32_t seed, uint32_t index, uint64_t sim_seed,
                      const atomic_int *stop, learn_episode_result_t *res, char *err,
                      size_t errlen)
{
    memset(res, 0, sizeof *res);
    if (learn_episode_begin(e, seed, index, sim_seed, err, errlen) != 0) {
        return -1;
    }
    const nav_base_t base = e->def->base;
    int rc = 0;
    for (;;) {
        if (stop != NULL && (e->step & 63u) == 0u &&
            atomic_load_explicit(stop, memory_order_relaxed) != 0) {
            rc = 1;
            break;
        }
        learn_outcome_t x;
        nav_status_t halted = NAV_RUNNING;
        int k = learn_episode_step(e, &x, &halted, err, errlen);
        res->steps = e->step; /* the halting step counts, as in learn_step */
        if (k < 0) {
            rc = -1;
            break;
        }
        if (k == 1) {
            res->success = halted == NAV_AT_GOAL && base == NAV_BG;
            res->collision = halted == NAV_BUMPED;
            break;
        }
        if (x.o.collision) {
            res->collision = 1;
            break;
        }
        res->reward += learn_reward(e->def, &x);
        if (e->step >= e->max_steps) {
            res->success = base != NAV_BG;
            break;
        }
    }
    learn_episode_end(e);
    return rc;
}
