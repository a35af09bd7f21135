/* svc_log.c: the run log, an LCM event log through the atomic writer
 * (svc_log.h). */
#include "hal/svc/svc_log.h"

#include <errno.h>
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "host/io/aw.h"
#include "lcm/fgctl_msg.h"
#include "lcm/fgctl_wire.h"
#include "lcmtypes/fgctl_cmd_t.h"
#include "lcmtypes/fgctl_desc_t.h"
#include "lcmtypes/fgctl_frame_t.h"
#include "host/io/hio_clock.h"

struct svc_log {
    char session[HAL_NAME_MAX]; /* the backend's name: the messages' session */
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

svc_log *svc_log_open(const char *path, const char *session, char *err, size_t errlen)
{
    if (path == NULL || path[0] == '\0' || strlen(path) >= 1024) {
        put_err(err, errlen, "--log: expected a file name (under 1024 characters)%s%s", "", "");
        return NULL;
    }
    svc_log *l = calloc(1, sizeof *l);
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
    snprintf(l->session, sizeof l->session, "%s", session ? session : "");
    snprintf(l->robot, sizeof l->robot, "%s", l->session);
    l->client_id = (int64_t)getpid();
    return l;
}

static int write_event(svc_log *l, const char *kind, void *buf, int len)
{
    char ch[96];
    fgctl_msg_channel(ch, sizeof ch, kind, l->robot);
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

int svc_log_desc(svc_log *l, const hal_robot_desc *d, double goal_x, double goal_y)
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
    if (fgctl_msg_desc_real(d, l->session, l->seq++, hio_now(), l->robot, goal_x, goal_y, &m) !=
        HAL_OK) {
        return -1;
    }
    m.client_id = l->client_id;
    int size = fgctl_desc_t_encoded_size(&m);
    void *buf = size > 0 ? malloc((size_t)size) : NULL;
    int rc = -1;
    if (buf != NULL && fgctl_desc_t_encode(buf, 0, size, &m) == size) {
        rc = write_event(l, "DESC", buf, size);
    }
    free(buf);
    fgctl_msg_desc_free(&m);
    return rc;
}

int svc_log_frame(svc_log *l, const hal_frame *f)
{
    if (l == NULL || f == NULL) {
        return -1;
    }
    fgctl_frame_t m;
    memset(&m, 0, sizeof m);
    fgctl_msg_frame_to(f, &m);
    m.session = l->session;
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

int svc_log_cmd(svc_log *l, const hal_cmd *c, uint32_t frame_seq, int is_stop)
{
    if (l == NULL || c == NULL) {
        return -1;
    }
    fgctl_cmd_t m;
    memset(&m, 0, sizeof m);
    m.session = l->session;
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

int svc_log_event(svc_log *l, const char *kind, const void *buf, int len)
{
    if (l == NULL || kind == NULL || buf == NULL || len <= 0) {
        return -1;
    }
    return write_event(l, kind, (void *)buf, len);
}

uint64_t svc_log_events(const svc_log *l)
{
    return l ? l->events : 0;
}

int svc_log_close(svc_log *l, char *err, size_t errlen)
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

