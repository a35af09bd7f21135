/* svc_hal.c: the services' wrapping backend (svc_hal.h). */
#include "hal/svc/svc_hal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hal/svc/svc_log.h"
#include "hal/svc/svc_pose.h"

typedef struct {
    hal_t inner;
    char session[32];   /* the backend's name */
    svc_log *log;
    int *output_failed; /* fgctl's: set when the log could not be written */
    svc_pose_in *pose;
    char pose_channel[128];
    int quiet;
    int have_goal;    /* the goal is known: the description goes out at open */
    int desc_done;
    double goal_x, goal_y;
    /* the external pose carried by the odometry */
    uint64_t fix_n;   /* the fix in use */
    double fix[3];    /* world */
    double odo_fix[3];
    double odo_last[3];
    double cov_fix[3][3];     /* the fix's covariance */
    double odo_var_fix[3];    /* the odometry's variances when it held */
    double odo_var_last[3];
    int have_odo;
    hal_frame held;   /* a frame kept while waiting for the first fix */
    int have_held;
    uint32_t last_seq;
    char err[512];
} glue_t;

/* The log's description, once the robot and the goal are known. */
static void log_desc(glue_t *g)
{
    hal_robot_desc d;
    if (g->log != NULL && !g->desc_done && hal_describe(&g->inner, &d) == HAL_OK) {
        (void)svc_log_desc(g->log, &d, g->goal_x, g->goal_y);
        g->desc_done = 1;
    }
}

static int g_open(void *p)
{
    glue_t *g = p;
    int rc = hal_open(&g->inner);
    if (rc != HAL_OK) {
        return rc;
    }
    if (g->have_goal) {
        log_desc(g);
    }
    return HAL_OK;
}

static void g_close(void *p)
{
    glue_t *g = p;
    if (g == NULL) {
        return;
    }
    hal_close(&g->inner);
    if (g->log != NULL) {
        char e[512];
        uint64_t n = svc_log_events(g->log);
        if (svc_log_close(g->log, e, sizeof e) != 0) {
            fprintf(stderr, "fgctl: %s\n", e);
            if (g->output_failed != NULL) {
                *g->output_failed = 1;
            }
        } else if (!g->quiet) {
            fprintf(stderr, "fgctl: %s: %llu events logged\n", g->session, (unsigned long long)n);
        }
    }
    svc_pose_close(g->pose);
    free(g);
}

static int g_describe(void *p, hal_robot_desc *out)
{
    return hal_describe(&((glue_t *)p)->inner, out);
}

/* A frame: a new one, or the one kept while waiting for the first fix
 * when none newer has come. */
static int read_frame(glue_t *g, hal_frame *out, double timeout)
{
    if (!g->have_held) {
        return hal_read(&g->inner, out, timeout);
    }
    int rc = hal_read(&g->inner, out, 0.0);
    if (rc == HAL_TIMEOUT) {
        *out = g->held;
        rc = HAL_OK;
    }
    g->have_held = 0;
    return rc;
}

/* The newest fix, waiting up to timeout s for the first (the backend kept
 * alive meanwhile): 1 with *fx, 0 when none came. */
static int wait_fix(glue_t *g, double timeout, svc_pose_fix *fx)
{
    svc_pose_poll(g->pose);
    double end = hal_now(&g->inner) + (timeout > 0 ? timeout : 0.0);
    while (!svc_pose_latest(g->pose, fx)) {
        double now = hal_now(&g->inner);
        if (now >= end) {
            return 0;
        }
        (void)hal_sleep_until(&g->inner, now + 0.05 < end ? now + 0.05 : end);
        svc_pose_poll(g->pose);
    }
    return 1;
}

static int g_read(void *p, hal_frame *out, double timeout)
{
    glue_t *g = p;
    g->err[0] = '\0';
    if (g->pose != NULL) {
        svc_pose_poll(g->pose);
    }
    int rc = read_frame(g, out, timeout);
    if (rc != HAL_OK) {
        return rc;
    }
    if (g->pose != NULL) {
        double odo[3] = {out->x, out->y, out->theta};
        svc_pose_fix fx;
        if (!wait_fix(g, timeout, &fx)) {
            /* Kept: a robot in lockstep sends no other until it is answered. */
            g->held = *out;
            g->have_held = 1;
            snprintf(g->err, sizeof g->err, "--pose-lcm %s: waiting for the first pose",
                     g->pose_channel);
            return HAL_TIMEOUT;
        }
        g->have_held = 0;
        double var[3] = {out->pose_cov[0][0], out->pose_cov[1][1], out->pose_cov[2][2]};
        if (fx.n != g->fix_n) {
            /* A new fix: it holds for the odometry reading of its time (the
             * last frame before it came). */
            g->fix_n = fx.n;
            g->fix[0] = fx.x;
            g->fix[1] = fx.y;
            g->fix[2] = fx.theta;
            memcpy(g->odo_fix, g->have_odo ? g->odo_last : odo, sizeof g->odo_fix);
            memcpy(g->odo_var_fix, g->have_odo ? g->odo_var_last : var, sizeof g->odo_var_fix);
            memcpy(g->cov_fix, fx.cov, sizeof g->cov_fix);
        }
        double now[3];
        svc_pose_carry(g->fix, g->odo_fix, odo, now);
        memcpy(g->odo_last, odo, sizeof odo);
        memcpy(g->odo_var_last, var, sizeof var);
        g->have_odo = 1;
        /* The fix's uncertainty plus what the odometry added since. */
        memcpy(out->pose_cov, g->cov_fix, sizeof out->pose_cov);
        for (int i = 0; i < 3; i++) {
            out->pose_cov[i][i] += fmax(0.0, var[i] - g->odo_var_fix[i]);
        }
        out->pose_source = HAL_POSE_GLOBAL;
        out->x = now[0];
        out->y = now[1];
        out->theta = now[2];
    }
    g->last_seq = out->seq;
    log_desc(g); /* a goal the robot's side gave: known by now */
    if (g->log != NULL) {
        (void)svc_log_frame(g->log, out);
    }
    return HAL_OK;
}

static int g_write(void *p, const hal_cmd *cmd)
{
    glue_t *g = p;
    int rc = hal_write(&g->inner, cmd);
    if (rc == HAL_OK && g->log != NULL) {
        (void)svc_log_cmd(g->log, cmd, g->last_seq, 0);
    }
    return rc;
}

static int g_stop(void *p)
{
    glue_t *g = p;
    int rc = hal_stop(&g->inner);
    if (g->log != NULL) {
        hal_cmd z = {0.0, 0.0};
        (void)svc_log_cmd(g->log, &z, g->last_seq, 1);
    }
    return rc;
}

static double g_now(void *p)
{
    return hal_now(&((glue_t *)p)->inner);
}

static int g_sleep_until(void *p, double t)
{
    return hal_sleep_until(&((glue_t *)p)->inner, t);
}

static const char *g_error(void *p)
{
    glue_t *g = p;
    return g->err[0] ? g->err : hal_error(&g->inner);
}

static const hal_ops glue_ops = {
    .name = "svc",
    .open = g_open,
    .close = g_close,
    .describe = g_describe,
    .read = g_read,
    .write = g_write,
    .stop = g_stop,
    .now = g_now,
    .sleep_until = g_sleep_until,
    .error = g_error,
};

svc_opts svc_default_opts(void)
{
    svc_opts o;
    memset(&o, 0, sizeof o);
    o.session = "";
    return o;
}

int svc_wrap(hal_t *h, const svc_opts *o, char *err, size_t errlen)
{
    if (o->log_path == NULL && o->pose_lcm == NULL) {
        return 0;
    }
    glue_t *g = calloc(1, sizeof *g);
    if (g == NULL) {
        snprintf(err, errlen, "out of memory");
        hal_close(h);
        return -1;
    }
    g->inner = *h;
    snprintf(g->session, sizeof g->session, "%s", o->session ? o->session : "");
    g->quiet = o->quiet;
    g->have_goal = o->have_goal;
    g->goal_x = o->goal_x;
    g->goal_y = o->goal_y;
    g->output_failed = o->output_failed;
    if (o->pose_lcm != NULL) {
        snprintf(g->pose_channel, sizeof g->pose_channel, "%s", o->pose_lcm);
        g->pose = svc_pose_open(o->lcm_url, o->pose_lcm, err, errlen);
        if (g->pose == NULL) {
            hal_close(&g->inner);
            free(g);
            return -1;
        }
    }
    if (o->log_path != NULL) {
        g->log = svc_log_open(o->log_path, g->session, err, errlen);
        if (g->log == NULL) {
            svc_pose_close(g->pose);
            hal_close(&g->inner);
            free(g);
            return SVC_ERR_OUTPUT;
        }
    }
    h->ops = &glue_ops;
    h->ctx = g;
    return 0;
}

int svc_set_goal(hal_t *h, double goal_x, double goal_y)
{
    if (h == NULL || h->ops != &glue_ops) {
        return HAL_ERR_ARG;
    }
    glue_t *g = h->ctx;
    g->have_goal = 1;
    g->goal_x = goal_x;
    g->goal_y = goal_y;
    return HAL_OK;
}

int svc_record(hal_t *h, const char *kind, const void *buf, int len)
{
    if (h == NULL || h->ops != &glue_ops) {
        return 0;
    }
    glue_t *g = h->ctx;
    if (g->log == NULL) {
        return 0;
    }
    log_desc(g); /* the description first, as a reader expects */
    return svc_log_event(g->log, kind, buf, len) == 0;
}
