/* fgctl_hal_p2os.c: fgctl --hal p2os DEVICE: a Pioneer over P2OS on a
 * serial port or TCP (hal/p2os, docs/p2os.md).
 *
 *   fgctl --hal p2os /dev/ttyUSB0 --goal 3,0 [--baud B] [--subclass NAME] [--log FILE]
 *         [--pose-lcm CHANNEL [--lcm URL]] [--quiet]
 *   fgctl --hal p2os tcp:localhost:8101 --goal 3,0      (MobileSim, ./sim --p2os-tcp)
 *
 * The backend handed to the control loop is the P2OS backend wrapped in a
 * small layer (all of it here, so fgctl_drive.c needs nothing special):
 *   - open prints what answered and over what ("robot r1 (Pioneer p2dx) on
 *     /dev/ttyS0 at 9600 baud", "... on /dev/pts/5, a pseudo-terminal",
 *     "... on tcp:localhost:8101, TCP": only a serial line has a baud
 *     rate) unless --quiet, and starts the log with the description;
 *   - --pose-lcm: frames carry the pose of the external localiser
 *     (HAL_POSE_GLOBAL), carried on by the odometry between fixes; until
 *     the first fix read returns HAL_TIMEOUT ("waiting for the first pose");
 *   - --log: every frame read and every command written (and every stop)
 *     goes to an LCM log (hal/p2os/p2os_lcm.h), closed into place at close;
 *     and the controller's state of every step (p2os_record).
 * The goal is in the frame the robot had at start (odometry), or with
 * --pose-lcm in the localiser's frame.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/fgctl/fgctl.h"
#include "hal/p2os/hal_p2os.h"
#include "hal/p2os/p2os_io.h"
#include "hal/p2os/p2os_lcm.h"

typedef struct {
    hal_t inner;
    p2os_runlog *log;
    int *output_failed; /* fgctl's: set when the log could not be written */
    p2os_posein *pose;
    const char *pose_channel;
    int quiet;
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
    uint32_t last_seq;
    char err[512];
} glue_t;

/* What answered, over what link, with whose factors. */
static void print_banner(const hal_p2os_info *info)
{
    char link[64];
    if (info->link == P2OS_LINK_SERIAL) {
        snprintf(link, sizeof link, " at %ld baud", info->baud);
    } else {
        snprintf(link, sizeof link, ", %s%s", info->link == P2OS_LINK_PTY ? "a " : "",
                 p2os_link_name(info->link));
    }
    char factors[96] = "";
    if (info->subclass_override) {
        snprintf(factors, sizeof factors, ", the factors of %s (--subclass)",
                 info->params->subclass);
    }
    fprintf(stderr, "fgctl: p2os: robot %s (%s %s) on %s%s%s\n", info->name, info->cls,
            info->subclass, info->device, link, factors);
}

static int g_open(void *p)
{
    glue_t *g = p;
    int rc = hal_open(&g->inner);
    if (rc != HAL_OK) {
        return rc;
    }
    hal_p2os_info info;
    if (hal_p2os_get_info(&g->inner, &info) == HAL_OK) {
        if (!g->quiet) {
            print_banner(&info);
        }
    }
    if (g->log != NULL) {
        hal_robot_desc d;
        if (hal_describe(&g->inner, &d) == HAL_OK) {
            (void)p2os_runlog_desc(g->log, &d, g->goal_x, g->goal_y);
        }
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
        uint64_t n = p2os_runlog_events(g->log);
        if (p2os_runlog_close(g->log, e, sizeof e) != 0) {
            fprintf(stderr, "fgctl: %s\n", e);
            if (g->output_failed != NULL) {
                *g->output_failed = 1;
            }
        } else if (!g->quiet) {
            fprintf(stderr, "fgctl: p2os: %llu events logged\n", (unsigned long long)n);
        }
    }
    p2os_posein_close(g->pose);
    free(g);
}

static int g_describe(void *p, hal_robot_desc *out)
{
    return hal_describe(&((glue_t *)p)->inner, out);
}

static int g_read(void *p, hal_frame *out, double timeout)
{
    glue_t *g = p;
    g->err[0] = '\0';
    if (g->pose != NULL) {
        p2os_posein_poll(g->pose);
    }
    int rc = hal_read(&g->inner, out, timeout);
    if (rc != HAL_OK) {
        return rc;
    }
    if (g->pose != NULL) {
        double odo[3] = {out->x, out->y, out->theta};
        p2os_posein_poll(g->pose);
        p2os_posefix fx;
        if (!p2os_posein_latest(g->pose, &fx)) {
            snprintf(g->err, sizeof g->err, "--pose-lcm %s: waiting for the first pose",
                     g->pose_channel);
            return HAL_TIMEOUT;
        }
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
        p2os_pose_carry(g->fix, g->odo_fix, odo, now);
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
    if (g->log != NULL) {
        (void)p2os_runlog_frame(g->log, out);
    }
    return HAL_OK;
}

static int g_write(void *p, const hal_cmd *cmd)
{
    glue_t *g = p;
    int rc = hal_write(&g->inner, cmd);
    if (rc == HAL_OK && g->log != NULL) {
        (void)p2os_runlog_cmd(g->log, cmd, g->last_seq, 0);
    }
    return rc;
}

static int g_stop(void *p)
{
    glue_t *g = p;
    int rc = hal_stop(&g->inner);
    if (g->log != NULL) {
        hal_cmd z = {0.0, 0.0};
        (void)p2os_runlog_cmd(g->log, &z, g->last_seq, 1);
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
    .name = "p2os",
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

static int p2os_create(const fgctl_args_t *a, hal_t *h, char *err, size_t errlen)
{
    h->ops = NULL;
    h->ctx = NULL;
    if (a->device == NULL) {
        snprintf(err, errlen, "no device: fgctl --hal p2os DEVICE, DEVICE a serial port "
                              "(/dev/ttyUSB0) or tcp:HOST:PORT (MobileSim: tcp:localhost:8101)");
        return -1;
    }
    hal_p2os_opts o = hal_p2os_default_opts();
    if (a->baud != 0) {
        if (!p2os_baud_ok(a->baud)) {
            snprintf(err, errlen, "--baud %ld: expected 9600, 19200, 38400, 57600 or 115200", a->baud);
            return -1;
        }
        o.baud = a->baud;
    }
    if (a->subclass != NULL && p2os_params_for(a->subclass) == NULL) {
        char known[400];
        snprintf(err, errlen, "--subclass %s: not a model fgctl knows; expected one of %s",
                 a->subclass, p2os_params_names(known, sizeof known));
        return -1;
    }
    o.subclass = a->subclass;
    glue_t *g = calloc(1, sizeof *g);
    if (g == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    g->quiet = a->quiet;
    g->goal_x = a->goal_x;
    g->goal_y = a->goal_y;
    if (hal_p2os_init(&g->inner, a->device, &o, err, errlen) != HAL_OK) {
        free(g);
        return -1;
    }
    if (a->pose_lcm != NULL) {
        g->pose_channel = a->pose_lcm;
        g->pose = p2os_posein_open(a->lcm_url, a->pose_lcm, err, errlen);
        if (g->pose == NULL) {
            hal_close(&g->inner);
            free(g);
            return -1;
        }
    }
    g->output_failed = a->output_failed;
    if (a->log_path != NULL) {
        g->log = p2os_runlog_open(a->log_path, err, errlen);
        if (g->log == NULL) {
            p2os_posein_close(g->pose);
            hal_close(&g->inner);
            free(g);
            return FGCTL_EXIT_IO;
        }
    }
    h->ops = &glue_ops;
    h->ctx = g;
    return 0;
}

static int p2os_record(hal_t *h, const char *kind, const void *buf, int len)
{
    glue_t *g = h->ctx;
    if (g == NULL || g->log == NULL) {
        return 0;
    }
    (void)p2os_runlog_event(g->log, kind, buf, len); /* a failure shows at the close */
    return 1;
}

const fgctl_backend_t fgctl_backend_p2os = {
    .name = "p2os",
    .usage = "p2os DEVICE       a Pioneer (P2OS) on a serial port, DEVICE /dev/ttyUSB0 (--baud,\n"
             "                    9600 by default, other rates tried when it does not answer),\n"
             "                    or tcp:HOST:PORT (MobileSim, ./sim --p2os-tcp); --goal in the\n"
             "                    robot's start frame; the subclass the robot names picks the\n"
             "                    conversion factors (p2dx, p3dx-sh, ... as in ARIA's params),\n"
             "                    an unknown one is refused (exit 1) unless --subclass NAME\n"
             "                    (docs/p2os.md)",
    .create = p2os_create,
    .goal_from_robot = NULL,
    .record = p2os_record,
};
