/* eval.c: scoring rules in the simulator, every robot of a world at once. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "host/simulator/clearance.h"
#include "host/simulator/path.h"
#include "host/simulator/render.h"
#include "host/simulator/sim.h"
#include "host/trainer/eval.h"
#include "hal/hal_nav.h"

eval_opts_t eval_default_opts(void)
{
    eval_opts_t o;
    memset(&o, 0, sizeof o);
    o.seeds = 5;
    o.time_limit = 300.0;
    o.selector = NAV_SEL_DISTANCE;
    o.control_dt = 0.1;
    o.frame_every = 10;
    o.px_per_m = 40.0;
    return o;
}

typedef struct {
    nav_ctrl_t ctrl;
    hal_frame frame;
    nav_sensors_t sensors;
    int done;          /* reached the goal */
    double t_goal;     /* when */
    double clearance;  /* the smallest range reading seen */
    double clear;      /* the smallest true clearance while driving */
    double shortest;   /* m, or NAN when no path */
    double *trail;     /* the truth path as x, y pairs, for a picture */
    int n_trail, cap_trail;
    double hit_x, hit_y; /* where the first collision happened */
    int hit;
} eval_robot_t;

static void eval_trail_add(eval_robot_t *r, double x, double y)
{
    if (r->n_trail == r->cap_trail) {
        int cap = r->cap_trail ? 2 * r->cap_trail : 512;
        double *t = realloc(r->trail, sizeof(double) * 2 * (size_t)cap);
        if (t == NULL) {
            return; /* the picture gets a shorter path; the scores are unaffected */
        }
        r->trail = t;
        r->cap_trail = cap;
    }
    r->trail[2 * r->n_trail] = x;
    r->trail[2 * r->n_trail + 1] = y;
    r->n_trail++;
}

/* Every robot's start, goal and path so far, labelled with how it is
 * doing (at the end, a robot still under way has timed out), then every
 * robot where it is now and its first collision. */
static void eval_draw(render_t *pic, sim_t *s, const eval_robot_t *r, int n, int at_end)
{
    for (int i = 0; i < n; i++) {
        const world_robot *wr = sim_robot(s, i);
        char label[RENDER_LABEL_MAX];
        snprintf(label, sizeof label, "%s%s", wr->name,
                 r[i].hit    ? ": collision"
                 : r[i].done ? ": at the goal"
                 : at_end    ? ": timed out"
                             : "");
        render_start_goal(pic, i);
        render_path(pic, r[i].trail, r[i].n_trail, i, label);
    }
    for (int i = 0; i < n; i++) {
        if (r[i].hit) {
            render_mark_collision(pic, r[i].hit_x, r[i].hit_y);
        }
        sim_pose p = sim_truth_pose(s, i);
        render_robot(pic, i, p.x, p.y, p.theta);
    }
}

/* The picture of one simulation at its end. */
static int eval_png(const world_t *w, sim_t *s, eval_robot_t *r, int n, uint64_t seed,
                    const char *dir, char *err, size_t errlen)
{
    render_t *pic = render_begin(w, 40.0, err, errlen);
    if (pic == NULL) {
        return -1;
    }
    eval_draw(pic, s, r, n, 1);
    char caption[128], path[4096];
    snprintf(caption, sizeof caption, "%s, seed %llu, %.0f s", w->name, (unsigned long long)seed,
             sim_time(s));
    render_caption(pic, caption);
    snprintf(path, sizeof path, "%s/%s.png", dir, w->name);
    int rc = render_save_png(pic, path, err, errlen) == 0 ? 0 : EVAL_ERR_IO;
    render_end(pic);
    return rc;
}

/* A directory for pictures: made when missing; 0, or with err EVAL_ERR_IO
 * (it cannot be made) or -1 (the name is a file: a wrong argument). */
static int eval_mkdir(const char *dir, char *err, size_t errlen)
{
    struct stat sb;
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        snprintf(err, errlen, "%s:0: cannot create the directory (%s); expected a writable place "
                 "for the pictures", dir, strerror(errno));
        return EVAL_ERR_IO;
    }
    if (stat(dir, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
        snprintf(err, errlen, "%s:0: not a directory; expected a directory for the pictures", dir);
        return -1;
    }
    return 0;
}

/* One frame of a simulation: the paths so far, every robot now, the
 * collisions so far, the time. */
static int eval_frame(render_t *pic, const world_t *w, sim_t *s, const eval_robot_t *r, int n,
                      uint64_t seed, const char *dir, int index, char *err, size_t errlen)
{
    render_frame_reset(pic);
    eval_draw(pic, s, r, n, 0);
    char caption[160];
    snprintf(caption, sizeof caption, "%s, seed %llu, t = %.1f s", w->name,
             (unsigned long long)seed, sim_time(s));
    render_caption(pic, caption);
    return render_save_frame(pic, dir, index, err, errlen) == 0 ? 0 : EVAL_ERR_IO;
}

/* How one robot's run ended. */
typedef struct {
    int collided, wall, robot; /* any contact; with an obstacle; with a robot */
    int success;
    double clearance, clear;   /* smallest range reading; smallest true clearance */
    double path, t, shortest;  /* of a successful run */
} eval_run_t;

static void eval_add(eval_result_t *a, const eval_run_t *x)
{
    a->runs++;
    a->collisions += x->collided;
    a->wall_collisions += x->wall;
    a->robot_collisions += x->robot;
    if (isfinite(x->clearance)) {
        a->clearance_m += x->clearance;
    }
    double clear = isfinite(x->clear) ? x->clear : 0.0;
    a->clear_mean_m += clear;
    a->clear_min_m = (a->runs == 1 || clear < a->clear_min_m) ? clear : a->clear_min_m;
    if (x->success) {
        a->successes++;
        a->path_m += x->path;
        a->time_s += x->t;
        if (isfinite(x->shortest) && x->shortest > 0) {
            a->shortest_m += x->shortest;
            a->path_ratio += x->path / x->shortest;
        }
    }
}

int eval_timeouts(const eval_result_t *r)
{
    return r->runs - r->successes - r->collisions;
}

static void eval_finish(eval_result_t *out)
{
    if (out->runs > 0) {
        out->clearance_m /= out->runs;
        out->clear_mean_m /= out->runs;
    }
    if (out->successes > 0) {
        out->path_m /= out->successes;
        out->shortest_m /= out->successes;
        out->path_ratio /= out->successes;
        out->time_s /= out->successes;
    }
}

/* Robot i's true clearance now: from the circle holding its footprint to
 * the nearest obstacle (ci) or other robot. */
static double eval_clearance(sim_t *s, const clear_index *ci, int i)
{
    sim_pose p = sim_truth_pose(s, i);
    double ri = sim_robot_desc(s, i)->radius;
    double d = clear_dist(ci, p.x, p.y) - ri;
    for (int j = 0; j < sim_n_robots(s); j++) {
        if (j != i) {
            sim_pose q = sim_truth_pose(s, j);
            d = fmin(d, hypot(p.x - q.x, p.y - q.y) - ri - sim_robot_desc(s, j)->radius);
        }
    }
    return fmax(d, 0.0);
}

/* How robot i's run ended. */
static eval_run_t eval_run_of(sim_t *s, const eval_robot_t *r, int i)
{
    eval_run_t x;
    memset(&x, 0, sizeof x);
    uint32_t all = sim_collisions(s, i), robots = sim_robot_collisions(s, i);
    x.collided = all > 0;
    x.robot = robots > 0;
    x.wall = all > robots;
    x.success = r->done && !x.collided;
    x.clearance = r->clearance;
    x.clear = r->clear;
    x.t = r->t_goal;
    x.shortest = r->shortest;
    if (x.success) {
        /* The run stops within the goal tolerance; the last straight bit
         * to the goal counts, so that paths compare with the shortest. */
        const world_robot *wr = sim_robot(s, i);
        sim_pose end = sim_truth_pose(s, i);
        x.path = sim_distance(s, i) + hypot(wr->goal_x - end.x, wr->goal_y - end.y);
    }
    return x;
}

static int eval_any_failed(sim_t *s, const eval_robot_t *r, int n)
{
    for (int i = 0; i < n; i++) {
        if (!r[i].done || sim_collisions(s, i) > 0) {
            return 1;
        }
    }
    return 0;
}

/* One simulation: all robots until each is at its goal or time runs out. */
/* The controllers of a simulation's robots, each with its goal and its
 * shortest path. 0, or -1 with err. */
static int eval_setup(sim_t *s, const world_t *w, const ctl_rules_t *rules, const eval_opts_t *o,
                      eval_robot_t *r, int n, char *err, size_t errlen)
{
    for (int i = 0; i < n; i++) {
        nav_def_t def;
        const world_robot *wr = sim_robot(s, i);
        if (ctl_nav_def(&wr->desc, rules, &def, err, errlen) != 0) {
            return -1;
        }
        def.selector = (nav_selector_t)o->selector;
        def.guard.enabled = o->no_guard ? 0 : 1;
        def.leave_step_m = o->no_leave ? 0 : def.leave_step_m;
        (void)nav_init(&r[i].ctrl, &def);
        nav_set_goal(&r[i].ctrl, hal_to_q16(wr->goal_x), hal_to_q16(wr->goal_y));
        r[i].clearance = INFINITY;
        r[i].clear = INFINITY;
        double len = NAN;
        if (path_shortest(w, wr->desc.radius, wr->x, wr->y, wr->goal_x, wr->goal_y, &len, NULL,
                          NULL, 0) != PATH_OK) {
            len = NAN;
        }
        r[i].shortest = len;
    }
    return 0;
}

/* Robot i's pose onto its trail, and where it first touched something. */
static void eval_mark(sim_t *s, eval_robot_t *r, int i)
{
    sim_pose p = sim_truth_pose(s, i);
    eval_trail_add(&r[i], p.x, p.y);
    if (!r[i].hit && sim_collisions(s, i) > 0) {
        r[i].hit = 1;
        r[i].hit_x = p.x;
        r[i].hit_y = p.y;
    }
}

/* Robot i's control step (none once at its goal: *remaining counts those
 * still driving). 0, or -1 with err. */
static int eval_robot_step(sim_t *s, const clear_index *ci, const world_t *w, eval_robot_t *r,
                           int i, int *remaining, char *err, size_t errlen)
{
    const hal_robot_desc *d = sim_robot_desc(s, i);
    hal_cmd cmd = {0.0, 0.0};
    if (!r[i].done) {
        nav_command_t nc;
        (void)sim_frame(s, i, &r[i].frame);
        if (hal_frame_to_nav(&r[i].frame, d, &r[i].sensors) != HAL_OK) {
            snprintf(err, errlen, "%s: robot %s's frame does not fit the controller", w->name,
                     d->name);
            return -1;
        }
        for (int k = 0; k < r[i].frame.n_ranges; k++) {
            if (d->sensor[k].kind != HAL_BUMPER && r[i].frame.range[k] < r[i].clearance) {
                r[i].clearance = r[i].frame.range[k];
            }
        }
        r[i].clear = fmin(r[i].clear, eval_clearance(s, ci, i));
        nav_step(&r[i].ctrl, &r[i].sensors, &nc);
        if (nc.status == NAV_AT_GOAL) {
            r[i].done = 1;
            r[i].t_goal = sim_time(s);
            (*remaining)--;
        } else {
            cmd.v = (double)nc.v / 65536.0;
            cmd.w = (double)nc.w_deg / 65536.0 * M_PI / 180.0;
        }
    }
    (void)sim_set_cmd(s, i, &cmd);
    return 0;
}

/* Frame number frame of --frames, if there may be one more. */
static int eval_next_frame(render_t *pic, const world_t *w, sim_t *s, const eval_robot_t *r,
                           int n, uint64_t seed, const char *fdir, int frame, char *err,
                           size_t errlen)
{
    if (frame > 99999) {
        snprintf(err, errlen, "%s:0: more than 100000 frames; expected a larger --frame-every",
                 fdir);
        return -1;
    }
    return eval_frame(pic, w, s, r, n, seed, fdir, frame, err, errlen);
}

/* The simulation until every robot is at its goal or the time limit, with
 * --frames' pictures (pic) and the trails (for them and --png). 0, or
 * eval_frame's code with err; *failed (with err) when a robot's frame did
 * not fit its controller. */
static int eval_drive(sim_t *s, const world_t *w, const clear_index *ci, const eval_opts_t *o,
                      uint64_t seed, eval_robot_t *r, int n, int trails, render_t *pic,
                      const char *fdir, int *failed, char *err, size_t errlen)
{
    *failed = 0;
    int frame = 0, steps = 0, every = o->frame_every > 0 ? o->frame_every : 10;
    int remaining = n, rc = 0;
    while (remaining > 0 && sim_time(s) < o->time_limit) {
        for (int i = 0; i < n; i++) {
            if (trails) {
                eval_mark(s, r, i);
            }
            if (eval_robot_step(s, ci, w, r, i, &remaining, err, errlen) != 0) {
                *failed = 1;
                return -1;
            }
        }
        /* Frames at steps 0, N, 2N, ... (the poses before the step). */
        if (pic != NULL && rc == 0 && steps % every == 0) {
            rc = eval_next_frame(pic, w, s, r, n, seed, fdir, frame++, err, errlen);
        }
        sim_step(s, o->control_dt);
        steps++;
    }
    if (pic != NULL && rc == 0) {
        /* The last frame: the end of the run, collisions marked. */
        for (int i = 0; i < n; i++) {
            eval_mark(s, r, i);
        }
        rc = eval_next_frame(pic, w, s, r, n, seed, fdir, frame, err, errlen);
    }
    return rc;
}

static int eval_one(const world_t *w, const clear_index *ci, const ctl_rules_t *rules,
                    const eval_opts_t *o, uint64_t seed, const char *png_dir,
                    const char *frames_dir, eval_result_t *acc, eval_result_t *racc,
                    int max_robots, char *err, size_t errlen)
{
    sim_def sd = sim_default_def();
    sd.control_dt = o->control_dt;
    sd.sonar_model = o->sonar_model;
    sim_t *s = sim_create(w, seed, &sd);
    if (s == NULL) {
        snprintf(err, errlen, "%s: the simulation could not be made", w->name);
        return -1;
    }
    int n = sim_n_robots(s);
    eval_robot_t *r = calloc((size_t)n, sizeof *r);
    if (r == NULL) {
        sim_destroy(s);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    if (eval_setup(s, w, rules, o, r, n, err, errlen) != 0) {
        free(r);
        sim_destroy(s);
        return -1;
    }
    render_t *pic = NULL;
    char fdir[4096];
    if (frames_dir != NULL) {
        snprintf(fdir, sizeof fdir, "%s/%s", frames_dir, w->name);
        int dirs = eval_mkdir(frames_dir, err, errlen);
        dirs = dirs == 0 ? eval_mkdir(fdir, err, errlen) : dirs;
        pic = dirs == 0 ? render_begin(w, o->px_per_m > 0 ? o->px_per_m : 40.0, err, errlen) : NULL;
        if (pic == NULL) {
            free(r);
            sim_destroy(s);
            return dirs == 0 ? -1 : dirs;
        }
    }
    int failed;
    int rc = eval_drive(s, w, ci, o, seed, r, n, png_dir != NULL || frames_dir != NULL, pic, fdir,
                        &failed, err, errlen);
    if (failed) { /* a frame that does not fit: nothing counted */
        for (int j = 0; j < n; j++) {
            free(r[j].trail);
        }
        free(r);
        render_end(pic);
        sim_destroy(s);
        return -1;
    }
    render_end(pic);
    if (png_dir != NULL && o->png_failures_only && !eval_any_failed(s, r, n)) {
        png_dir = NULL;
    }
    if (png_dir != NULL && rc == 0) {
        rc = eval_mkdir(png_dir, err, errlen);
    }
    if (png_dir != NULL && rc == 0) {
        rc = eval_png(w, s, r, n, seed, png_dir, err, errlen);
    }
    for (int i = 0; i < n; i++) {
        free(r[i].trail);
        eval_run_t x = eval_run_of(s, &r[i], i);
        eval_add(acc, &x);
        if (racc != NULL && i < max_robots) {
            eval_add(&racc[i], &x);
        }
    }
    free(r);
    sim_destroy(s);
    return rc;
}

int eval_world_robots(const world_t *w, const char *name, const ctl_rules_t *rules,
                      const eval_opts_t *o, eval_result_t *out, eval_result_t *robots,
                      int max_robots, int *n_robots, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    snprintf(out->world, sizeof out->world, "%s", name);
    int nr = w->n_robots;
    int m = robots != NULL ? (nr < max_robots ? nr : max_robots) : 0;
    for (int i = 0; i < m; i++) {
        memset(&robots[i], 0, sizeof robots[i]);
        snprintf(robots[i].world, sizeof robots[i].world, "%s", w->robot[i].name);
    }
    if (n_robots != NULL) {
        *n_robots = nr;
    }
    clear_index *ci = clear_build(w);
    if (ci == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (int k = 1; k <= o->seeds; k++) {
        const char *png = (k == 1) ? o->png_dir : NULL;
        const char *frames = (k == 1) ? o->frames_dir : NULL;
        int rc = eval_one(w, ci, rules, o, o->seed_base + (uint64_t)k, png, frames, out,
                          m > 0 ? robots : NULL, m, err, errlen);
        if (rc != 0) {
            clear_free(ci);
            return rc; /* -1, or EVAL_ERR_IO */
        }
    }
    clear_free(ci);
    eval_finish(out);
    for (int i = 0; i < m; i++) {
        eval_finish(&robots[i]);
    }
    return 0;
}

int eval_world(const world_t *w, const char *name, const ctl_rules_t *rules,
               const eval_opts_t *o, eval_result_t *out, char *err, size_t errlen)
{
    return eval_world_robots(w, name, rules, o, out, NULL, 0, NULL, err, errlen);
}

eval_result_t eval_overall(const eval_result_t *r, int n)
{
    eval_result_t o;
    memset(&o, 0, sizeof o);
    snprintf(o.world, sizeof o.world, "overall");
    for (int i = 0; i < n; i++) {
        o.runs += r[i].runs;
        o.successes += r[i].successes;
        o.collisions += r[i].collisions;
        o.wall_collisions += r[i].wall_collisions;
        o.robot_collisions += r[i].robot_collisions;
        o.clearance_m += r[i].clearance_m * r[i].runs;
        o.clear_mean_m += r[i].clear_mean_m * r[i].runs;
        if (r[i].runs > 0 && (o.runs == r[i].runs || r[i].clear_min_m < o.clear_min_m)) {
            o.clear_min_m = r[i].clear_min_m;
        }
        o.path_m += r[i].path_m * r[i].successes;
        o.shortest_m += r[i].shortest_m * r[i].successes;
        o.path_ratio += r[i].path_ratio * r[i].successes;
        o.time_s += r[i].time_s * r[i].successes;
    }
    if (o.runs > 0) {
        o.clearance_m /= o.runs;
        o.clear_mean_m /= o.runs;
    }
    if (o.successes > 0) {
        o.path_m /= o.successes;
        o.shortest_m /= o.successes;
        o.path_ratio /= o.successes;
        o.time_s /= o.successes;
    }
    return o;
}

/* The figures of a result as JSON members, without braces. */
static void eval_json_fields(FILE *f, const eval_result_t *r)
{
    fprintf(f,
            "\"runs\": %d, \"successes\": %d, \"collisions\": %d, \"path_m\": %.3f, "
            "\"shortest_m\": %.3f, \"path_ratio\": %.4f, \"time_s\": %.2f, \"clearance_m\": %.3f, "
            "\"wall_collisions\": %d, \"robot_collisions\": %d, \"timeouts\": %d, "
            "\"clear_mean_m\": %.3f, \"clear_min_m\": %.3f",
            r->runs, r->successes, r->collisions, r->path_m, r->shortest_m, r->path_ratio, r->time_s,
            r->clearance_m, r->wall_collisions, r->robot_collisions, eval_timeouts(r),
            r->clear_mean_m, r->clear_min_m);
}

void eval_print_json(FILE *f, const eval_result_t *r, int overall)
{
    fprintf(f, "{");
    if (!overall) {
        fprintf(f, "\"world\": \"%s\", ", r->world);
    }
    eval_json_fields(f, r);
    fprintf(f, "}");
}

void eval_print_json_robots(FILE *f, const eval_result_t *r, const eval_result_t *robots,
                            int n_robots)
{
    fprintf(f, "{\"world\": \"%s\", ", r->world);
    eval_json_fields(f, r);
    fprintf(f, ", \"robots\": [");
    for (int i = 0; robots != NULL && i < n_robots; i++) {
        fprintf(f, "%s{\"robot\": \"%s\", \"index\": %d, ", i ? ", " : "", robots[i].world, i);
        eval_json_fields(f, &robots[i]);
        fprintf(f, "}");
    }
    fprintf(f, "]}");
}

void eval_print_row(FILE *f, const eval_result_t *x, int indent)
{
    char name[WORLD_NAME_MAX + 4];
    snprintf(name, sizeof name, "%s%s", indent ? "  " : "", x->world);
    fprintf(f, "%-12s %5d %9d %10d %8.2f %10.2f %6.2f %7.1f %9.2f\n", name, x->runs,
            x->successes, x->collisions, x->path_m, x->shortest_m, x->path_ratio, x->time_s,
            x->clearance_m);
}

void eval_print_table(FILE *f, const eval_result_t *r, int n, const eval_result_t *overall)
{
    fprintf(f, "%-12s %5s %9s %10s %8s %10s %6s %7s %9s\n", "world", "runs", "successes",
            "collisions", "path_m", "shortest_m", "ratio", "time_s", "clearance");
    for (int i = 0; i <= n; i++) {
        const eval_result_t *x = i < n ? &r[i] : overall;
        if (x == NULL) {
            break;
        }
        eval_print_row(f, x, 0);
    }
}
