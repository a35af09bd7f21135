/* p2os_lcm.c: the run log and the external pose over LCM (p2os_lcm.h). */
#include "hal/p2os/p2os_lcm.h"

#include <errno.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "hal/p2os/p2os_io.h"
#include "host/io/aw.h"
#include "hal/p2os/p2os_sip.h"
#include "hal/sim/hal_sim.h"
#include "lcm/fgctl_wire.h"
#include "lcmtypes/fgctl_cmd_t.h"
#include "lcmtypes/fgctl_desc_t.h"
#include "lcmtypes/fgctl_frame_t.h"
#include "host/io/hio_clock.h"

#define SESSION "p2os"

struct p2os_runlog {
    aw_t *w;            /* the atomic writer (host/io/aw.h) under the log */
    lcm_eventlog_t elog; /* LCM's writer over aw_file(w): f and the event count */
    lcm_eventlog_t *log;
    char path[1024];
    char robot[HAL_NAME_MAX];
    int64_t seq;
    int64_t client_id;
    int failed;
    char why[1400];
    uint64_t events;
    int have_goal;
    double goal_x, goal_y;
};

static int64_t wall_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

static void put_err(char *err, size_t len, const char *fmt, const char *a, const char *b)
{
    if (err && len) {
        snprintf(err, len, fmt, a, b);
    }
}

p2os_runlog *p2os_runlog_open(const char *path, char *err, size_t errlen)
{
    if (path == NULL || path[0] == '\0' || strlen(path) >= 1024) {
        put_err(err, errlen, "--log: expected a file name (under 1024 characters)%s%s", "", "");
        return NULL;
    }
    p2os_runlog *l = calloc(1, sizeof *l);
    if (l == NULL) {
        put_err(err, errlen, "--log %s: out of memory%s", path, "");
        return NULL;
    }
    snprintf(l->path, sizeof l->path, "%s", path);
    /* Not lcm_eventlog_create: its fopen would write a file in place, seen
     * half made; the writer renames the finished log into place. */
    char why[1400];
    l->w = aw_open(path, why, sizeof why);
    if (l->w == NULL) {
        put_err(err, errlen, "cannot create the log: %s%s", why, "");
        free(l);
        return NULL;
    }
    l->elog.f = aw_file(l->w);
    l->elog.eventcount = 0;
    l->log = &l->elog;
    snprintf(l->robot, sizeof l->robot, "p2os");
    l->client_id = (int64_t)getpid();
    return l;
}

static int write_event(p2os_runlog *l, const char *kind, void *buf, int len)
{
    char ch[96];
    hal_simlcm_channel(ch, sizeof ch, kind, l->robot);
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.timestamp = wall_us();
    ev.channel = ch;
    ev.channellen = (int32_t)strlen(ch);
    ev.data = buf;
    ev.datalen = len;
    /* The flush keeps what has been recorded (in the temporary file) if
     * fgctl is killed, and shows a failing disk at once. */
    if (lcm_eventlog_write_event(l->log, &ev) != 0 || fflush(l->log->f) != 0) {
        if (!l->failed) {
            int e = aw_error(l->w) != 0 ? aw_error(l->w) : errno;
            snprintf(l->why, sizeof l->why, "%s: write failed: %s", l->path, strerror(e));
        }
        l->failed = 1;
        return -1;
    }
    l->events++;
    return 0;
}

int p2os_runlog_desc(p2os_runlog *l, const hal_robot_desc *d, double goal_x, double goal_y)
{
    if (l == NULL || d == NULL) {
        return -1;
    }
    if (d->name[0] != '\0') {
        snprintf(l->robot, sizeof l->robot, "%s", d->name);
    }
    l->have_goal = 1;
    l->goal_x = goal_x;
    l->goal_y = goal_y;
    fgctl_desc_t m;
    memset(&m, 0, sizeof m);
    if (hal_simlcm_desc_to_msg(d, &m) != HAL_OK) {
        return -1;
    }
    m.session = (char *)SESSION;
    m.seq = l->seq++;
    m.world = (char *)"";
    m.mode = FGCTL_DESC_T_MODE_REALTIME;
    m.dt = 0.1;
    m.timeout = 2.0;
    m.t = hio_now();
    m.robot = l->robot;
    m.goal_x = goal_x;
    m.goal_y = goal_y;
    m.goal_radius = 0.2;
    m.client_id = l->client_id;
    int size = fgctl_desc_t_encoded_size(&m);
    void *buf = size > 0 ? malloc((size_t)size) : NULL;
    int rc = -1;
    if (buf != NULL && fgctl_desc_t_encode(buf, 0, size, &m) == size) {
        rc = write_event(l, "DESC", buf, size);
    }
    free(buf);
    hal_simlcm_desc_msg_free(&m);
    return rc;
}

int p2os_runlog_frame(p2os_runlog *l, const hal_frame *f)
{
    if (l == NULL || f == NULL) {
        return -1;
    }
    fgctl_frame_t m;
    memset(&m, 0, sizeof m);
    hal_simlcm_frame_to_msg(f, &m);
    m.session = (char *)SESSION;
    m.seq = (int64_t)f->seq;
    m.robot = l->robot;
    int size = fgctl_frame_t_encoded_size(&m);
    void *buf = size > 0 ? malloc((size_t)size) : NULL;
    int rc = -1;
    if (buf != NULL && fgctl_frame_t_encode(buf, 0, size, &m) == size) {
        rc = write_event(l, "FRAME", buf, size);
    }
    free(buf);
    return rc;
}

int p2os_runlog_cmd(p2os_runlog *l, const hal_cmd *c, uint32_t frame_seq, int is_stop)
{
    if (l == NULL || c == NULL) {
        return -1;
    }
    fgctl_cmd_t m;
    memset(&m, 0, sizeof m);
    m.session = (char *)SESSION;
    m.seq = l->seq++;
    m.client_id = l->client_id;
    m.frame_seq = (int64_t)frame_seq;
    m.v = is_stop ? 0.0 : c->v;
    m.w = is_stop ? 0.0 : c->w;
    m.flags = is_stop ? FGCTL_CMD_T_FLAG_STOP : 0;
    m.has_goal = (int8_t)l->have_goal;
    m.goal_x = l->goal_x;
    m.goal_y = l->goal_y;
    uint8_t buf[512];
    int size = fgctl_cmd_t_encoded_size(&m);
    if (size <= 0 || size > (int)sizeof buf || fgctl_cmd_t_encode(buf, 0, size, &m) != size) {
        return -1;
    }
    return write_event(l, "CMD", buf, size);
}

uint64_t p2os_runlog_events(const p2os_runlog *l)
{
    return l ? l->events : 0;
}

int p2os_runlog_close(p2os_runlog *l, char *err, size_t errlen)
{
    if (l == NULL) {
        return 0;
    }
    int rc = 0;
    if (l->events == 0 && !l->failed) {
        aw_abort(l->w); /* nothing was recorded (the robot never answered) */
    } else if (l->failed) {
        aw_abort(l->w);
        put_err(err, errlen, "%s%s", l->why, " (no log written)");
        rc = -1;
    } else if (aw_commit(l->w, l->why, sizeof l->why) != 0) {
        put_err(err, errlen, "%s%s", l->why, " (no log written)");
        rc = -1;
    }
    free(l);
    return rc;
}

/* ---- the external pose ---- */

struct p2os_posein {
    lcm_t *lcm;
    int own;
    lcm_subscription_t *sub; /* on_pose_bytes */
    p2os_posefix fix;
    int have;
    int got_now;
};

static void on_pose(const lcm_recv_buf_t *rb, const char *ch, const fgctl_frame_t *m, void *user)
{
    (void)rb;
    (void)ch;
    p2os_posein *p = user;
    if (m->pose_source == FGCTL_FRAME_T_POSE_NONE || !isfinite(m->x) || !isfinite(m->y) ||
        !isfinite(m->theta)) {
        return;
    }
    p->fix.x = m->x;
    p->fix.y = m->y;
    p->fix.theta = p2os_norm_angle(m->theta);
    for (int i = 0; i < 9; i++) {
        p->fix.cov[i / 3][i % 3] = isfinite(m->pose_cov[i]) ? m->pose_cov[i] : 0.0;
    }
    p->fix.t_rx = hio_now();
    p->fix.n++;
    p->have = 1;
    p->got_now++;
}

/* The frame's bytes through fgctl_wire.h (lcm-gen's stub decodes with a
 * decoder that trusts them); one that does not decode is dropped. */
static void on_pose_bytes(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    fgctl_frame_t m;
    if (fgctl_wire_decode_frame(rb->data, rb->data_size, &m) == 0) {
        on_pose(rb, ch, &m, user);
        fgctl_frame_t_decode_cleanup(&m);
    }
}

static p2os_posein *posein_make(lcm_t *lcm, int own, const char *channel, char *err, size_t errlen)
{
    if (channel == NULL || channel[0] == '\0') {
        put_err(err, errlen, "--pose-lcm: expected a channel name%s%s", "", "");
        if (own) {
            lcm_destroy(lcm);
        }
        return NULL;
    }
    p2os_posein *p = calloc(1, sizeof *p);
    if (p == NULL) {
        if (own) {
            lcm_destroy(lcm);
        }
        put_err(err, errlen, "--pose-lcm: out of memory%s%s", "", "");
        return NULL;
    }
    p->lcm = lcm;
    p->own = own;
    p->sub = lcm_subscribe(lcm, channel, on_pose_bytes, p);
    if (p->sub == NULL) {
        put_err(err, errlen, "--pose-lcm %s: cannot subscribe%s", channel, "");
        p2os_posein_close(p);
        return NULL;
    }
    return p;
}

p2os_posein *p2os_posein_open(const char *url, const char *channel, char *err, size_t errlen)
{
    lcm_t *lcm = lcm_create(url);
    if (lcm == NULL) {
        put_err(err, errlen, "--pose-lcm: cannot start LCM on %s%s", url ? url : "the default provider",
                " (for udpm, is there a network with multicast?)");
        return NULL;
    }
    return posein_make(lcm, 1, channel, err, errlen);
}

p2os_posein *p2os_posein_open_shared(lcm_t *lcm, const char *channel, char *err, size_t errlen)
{
    if (lcm == NULL) {
        put_err(err, errlen, "--pose-lcm: no LCM%s%s", "", "");
        return NULL;
    }
    return posein_make(lcm, 0, channel, err, errlen);
}

int p2os_posein_poll(p2os_posein *p)
{
    if (p == NULL) {
        return 0;
    }
    p->got_now = 0;
    for (int i = 0; i < 1000 && lcm_handle_timeout(p->lcm, 0) > 0; i++) {
    }
    return p->got_now;
}

int p2os_posein_latest(const p2os_posein *p, p2os_posefix *out)
{
    if (p == NULL || !p->have) {
        return 0;
    }
    *out = p->fix;
    return 1;
}

void p2os_posein_close(p2os_posein *p)
{
    if (p == NULL) {
        return;
    }
    if (p->sub) {
        lcm_unsubscribe(p->lcm, p->sub);
    }
    if (p->own) {
        lcm_destroy(p->lcm);
    }
    free(p);
}

void p2os_pose_carry(const double fix[3], const double odo_fix[3], const double odo_now[3],
                     double out[3])
{
    /* The motion since the fix in the robot's frame at the fix... */
    double dx = odo_now[0] - odo_fix[0], dy = odo_now[1] - odo_fix[1];
    double c0 = cos(odo_fix[2]), s0 = sin(odo_fix[2]);
    double lx = c0 * dx + s0 * dy, ly = -s0 * dx + c0 * dy;
    /* ...applied to the fix. */
    double c1 = cos(fix[2]), s1 = sin(fix[2]);
    out[0] = fix[0] + c1 * lx - s1 * ly;
    out[1] = fix[1] + s1 * lx + c1 * ly;
    out[2] = p2os_norm_angle(fix[2] + (odo_now[2] - odo_fix[2]));
}
