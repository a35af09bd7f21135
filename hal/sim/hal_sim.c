/* hal_sim.c: the LCM robot client (hal_sim.h, docs/protocol-lcm.md). */
#include "hal/sim/hal_sim.h"
#include "lcm/fgctl_msg.h"

#include <errno.h>
#include <lcm/lcm.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>
#include <unistd.h>

#include "lcm/fgctl_wire.h"
#include "host/io/hio_clock.h"


/* lcm_handle_timeout, a signal's interruption (EINTR) counted as a timeout. */
static int handle_lcm(lcm_t *lcm, int ms)
{
    errno = 0;
    int rc = lcm_handle_timeout(lcm, ms);
    return (rc < 0 && errno == EINTR) ? 0 : rc;
}

#define HELLO_EVERY 0.25 /* s between hellos while open waits */
#define SESSION_MAX 64

typedef struct {
    lcm_t *lcm;
    int own_lcm;
    char url[256];  /* as given, for messages */
    char robot[HAL_NAME_MAX];
    char session[SESSION_MAX];
    int session_fixed;  /* the caller named the session */
    int have_session;   /* session[] is the one in use */
    int64_t client_id;
    int64_t seq;        /* our message counter */
    double open_timeout, dead_after;
    int open;

    /* the description */
    int have_desc;
    hal_robot_desc desc;
    int64_t desc_seq;
    double goal_x, goal_y;
    int lockstep;
    double desc_t;
    int64_t desc_client_id;
    int ended;
    int has_goal_override;
    double ogx, ogy;

    /* what FGCTL_WORLD told us */
    int world_missing;       /* a world of our session has no robot of our name */
    char world_name[64];
    char world_robots[256];
    char other_session[SESSION_MAX]; /* a session heard that is not ours */

    /* frames */
    hal_frame pending;
    int have_pending;
    int64_t pending_seq;
    int64_t last_seq;        /* the last frame returned, -1: none */
    double now;
    int answered;            /* the last frame returned has been answered */
    double ans_v, ans_w;
    int8_t ans_flags;
    double last_heard;       /* wall clock of the server's last message */

    /* decoded through fgctl_wire.h, not lcm-gen's stubs (on_*_bytes) */
    lcm_subscription_t *sub_desc;
    lcm_subscription_t *sub_frame;
    lcm_subscription_t *sub_world;
    char err[512];
} ctx_t;

static int set_err(ctx_t *c, int rc, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int set_err(ctx_t *c, int rc, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err, sizeof c->err, fmt, ap);
    va_end(ap);
    return rc;
}

/* ---- the client ---- */

static int name_ok(const char *s)
{
    /* world.h's robot names: [A-Za-z0-9_.-], 1..31 characters */
    return s != NULL && strlen(s) < HAL_NAME_MAX && fgctl_msg_session_ok(s);
}

/* A message of session s is ours: the session in use, or (before we have
 * one) the one asked for, or any when none was asked for. */
static int session_accepts(ctx_t *c, const char *s)
{
    if (s == NULL) {
        return 0;
    }
    if (c->have_session || c->session_fixed) {
        if (strcmp(s, c->session) == 0) {
            return 1;
        }
        snprintf(c->other_session, sizeof c->other_session, "%.63s", s);
        return 0;
    }
    return 1;
}

static void on_desc(const lcm_recv_buf_t *rb, const char *ch, const fgctl_desc_t *m, void *user)
{
    (void)rb;
    (void)ch;
    ctx_t *c = user;
    if (!session_accepts(c, m->session) || !m->robot || strcmp(m->robot, c->robot) != 0) {
        return;
    }
    if (c->have_session && m->seq <= c->desc_seq) {
        return; /* stale or repeated */
    }
    hal_robot_desc d;
    char why[256];
    if (fgctl_msg_desc_from(m, &d, why, sizeof why) != HAL_OK) {
        set_err(c, HAL_ERR_IO, "the simulator's description of %s is unusable: %s", c->robot, why);
        return;
    }
    if (!c->have_session) {
        snprintf(c->session, sizeof c->session, "%s", m->session);
        c->have_session = 1;
    }
    c->desc_seq = m->seq;
    c->desc = d;
    c->have_desc = 1;
    c->goal_x = c->has_goal_override ? c->ogx : m->goal_x;
    c->goal_y = c->has_goal_override ? c->ogy : m->goal_y;
    c->lockstep = m->mode == FGCTL_DESC_T_MODE_LOCKSTEP;
    c->desc_t = m->t;
    c->desc_client_id = m->client_id;
    c->ended = m->ended;
    c->last_heard = hio_now();
}

static void on_world(const lcm_recv_buf_t *rb, const char *ch, const fgctl_world_t *m, void *user)
{
    (void)rb;
    (void)ch;
    ctx_t *c = user;
    if (!session_accepts(c, m->session)) {
        return;
    }
    if (c->have_session) {
        c->last_heard = hio_now();
    }
    int found = fgctl_msg_world_robots(m, c->robot, c->world_robots, sizeof c->world_robots);
    snprintf(c->world_name, sizeof c->world_name, "%.63s", m->world);
    if (!found && !c->have_desc) {
        c->world_missing = 1;
        if (!c->have_session) {
            snprintf(c->session, sizeof c->session, "%s", m->session);
        }
    }
}

static int publish_cmd(ctx_t *c, double v, double w, int8_t flags)
{
    fgctl_cmd_t m;
    memset(&m, 0, sizeof m);
    m.session = c->session;
    m.seq = ++c->seq;
    m.client_id = c->client_id;
    m.frame_seq = c->last_seq;
    m.v = v;
    m.w = w;
    m.flags = flags;
    m.has_goal = (int8_t)c->has_goal_override;
    m.goal_x = c->ogx;
    m.goal_y = c->ogy;
    char ch[64];
    fgctl_msg_channel(ch, sizeof ch, "CMD", c->robot);
    if (fgctl_cmd_t_publish(c->lcm, ch, &m) != 0) {
        return set_err(c, HAL_ERR_IO, "cannot publish on %s (LCM %s)", ch, c->url);
    }
    return HAL_OK;
}

static void on_frame(const lcm_recv_buf_t *rb, const char *ch, const fgctl_frame_t *m, void *user)
{
    (void)rb;
    (void)ch;
    ctx_t *c = user;
    if (!c->have_session || !c->have_desc || !m->session || strcmp(m->session, c->session) != 0) {
        if (c->have_session && m->session && strcmp(m->session, c->session) != 0) {
            snprintf(c->other_session, sizeof c->other_session, "%.63s", m->session);
        }
        return;
    }
    if (m->seq < c->last_seq || (c->have_pending && m->seq <= c->pending_seq)) {
        return; /* stale or repeated */
    }
    c->last_heard = hio_now();
    if (m->seq == c->last_seq) {
        /* A repeat of the frame we returned: a lockstep server still waits.
         * If we answered, the answer may have been lost: say it again. */
        if (c->lockstep && c->answered) {
            (void)publish_cmd(c, c->ans_v, c->ans_w, c->ans_flags);
        }
        return;
    }
    hal_frame f;
    if (fgctl_msg_frame_from(m, &c->desc, &f) != HAL_OK) {
        set_err(c, HAL_ERR_IO, "frame %lld for %s does not match its description (%d ranges, %d "
                "beams)", (long long)m->seq, c->robot, m->n_ranges, m->n_scan);
        return;
    }
    c->pending = f;
    c->pending_seq = m->seq;
    c->have_pending = 1;
}

/* The messages' bytes through fgctl_wire.h: lcm-gen's subscription stubs
 * decode with a decoder that trusts them. One that does not decode is
 * dropped, as the stub dropped what its decoder refused. */
static void on_desc_bytes(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    fgctl_desc_t m;
    if (fgctl_wire_decode_desc(rb->data, rb->data_size, &m) == 0) {
        on_desc(rb, ch, &m, user);
        fgctl_desc_t_decode_cleanup(&m);
    }
}

static void on_frame_bytes(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    fgctl_frame_t m;
    if (fgctl_wire_decode_frame(rb->data, rb->data_size, &m) == 0) {
        on_frame(rb, ch, &m, user);
        fgctl_frame_t_decode_cleanup(&m);
    }
}

static void on_world_bytes(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    fgctl_world_t m;
    if (fgctl_wire_decode_world(rb->data, rb->data_size, &m) == 0) {
        on_world(rb, ch, &m, user);
        fgctl_world_t_decode_cleanup(&m);
    }
}

static const char *url_text(const ctx_t *c)
{
    return c->url;
}

static int op_open(void *p)
{
    ctx_t *c = p;
    if (c->open) {
        return HAL_OK;
    }
    c->err[0] = '\0';
    if (c->lcm == NULL) {
        c->lcm = lcm_create(c->url[0] && strcmp(c->url, "(default)") != 0 ? c->url : NULL);
        if (c->lcm == NULL) {
            return set_err(c, HAL_ERR_IO, "cannot open LCM at %s (a bad --lcm URL?)", url_text(c));
        }
        c->own_lcm = 1;
    }
    char ch[64];
    if (c->sub_desc == NULL) { /* (a second open after a failed one keeps them) */
        fgctl_msg_channel(ch, sizeof ch, "DESC", c->robot);
        c->sub_desc = lcm_subscribe(c->lcm, ch, on_desc_bytes, c);
    }
    if (c->sub_frame == NULL) {
        fgctl_msg_channel(ch, sizeof ch, "FRAME", c->robot);
        c->sub_frame = lcm_subscribe(c->lcm, ch, on_frame_bytes, c);
    }
    if (c->sub_world == NULL) {
        c->sub_world = lcm_subscribe(c->lcm, FGCTL_MSG_WORLD, on_world_bytes, c);
    }
    if (!c->sub_desc || !c->sub_frame || !c->sub_world) {
        return set_err(c, HAL_ERR_IO, "cannot subscribe on LCM %s", url_text(c));
    }
    const double t0 = hio_now();
    const double deadline = t0 + c->open_timeout;
    double next_hello = t0;
    for (;;) {
        double t = hio_now();
        if (c->have_desc && (c->desc_client_id == 0 || c->desc_client_id == c->client_id)) {
            break;
        }
        if (c->world_missing && !c->have_desc) {
            return set_err(c, HAL_ERR_ARG,
                           "the simulator on %s (world %s, session %s) has no robot '%s'; its "
                           "robots: %s",
                           url_text(c), c->world_name, c->session, c->robot, c->world_robots);
        }
        if (t >= deadline) {
            if (c->have_desc) {
                return set_err(c, HAL_ERR_IO,
                               "robot '%s' of session %s on %s is driven by another client (id "
                               "%lld) for the whole %g s",
                               c->robot, c->session, url_text(c), (long long)c->desc_client_id,
                               c->open_timeout);
            }
            if (c->other_session[0]) {
                return set_err(c, HAL_ERR_IO,
                               "no simulator answered on %s within %g s — one of session '%s' "
                               "is running, not '%s'",
                               url_text(c), c->open_timeout, c->other_session, c->session);
            }
            return set_err(c, HAL_ERR_IO,
                           "no simulator answered on %s within %g s — is `./sim serve` running "
                           "with the same --lcm?",
                           url_text(c), c->open_timeout);
        }
        if (t >= next_hello) {
            fgctl_hello_t h;
            h.session = (c->have_session || c->session_fixed) ? c->session : "";
            h.seq = ++c->seq;
            h.client_id = c->client_id;
            h.robot = c->robot;
            if (fgctl_hello_t_publish(c->lcm, FGCTL_MSG_HELLO, &h) != 0) {
                return set_err(c, HAL_ERR_IO, "cannot publish on LCM %s", url_text(c));
            }
            next_hello = t + HELLO_EVERY;
        }
        double until = next_hello < deadline ? next_hello : deadline;
        int ms = (int)ceil((until - hio_now()) * 1000.0);
        if (handle_lcm(c->lcm, ms > 0 ? ms : 0) < 0) {
            return set_err(c, HAL_ERR_IO, "LCM %s failed while waiting for the simulator",
                           url_text(c));
        }
    }
    c->open = 1;
    c->now = c->desc_t;
    c->last_heard = hio_now();
    c->err[0] = '\0';
    return HAL_OK;
}

static int op_stop(void *p)
{
    ctx_t *c = p;
    if (!c->open) {
        return HAL_ERR_STATE; /* nothing to stop; keep the error of the failed open */
    }
    if (!c->answered && c->last_seq >= 0) {
        c->answered = 1;
        c->ans_v = c->ans_w = 0.0;
        c->ans_flags = FGCTL_CMD_T_FLAG_STOP;
    }
    return publish_cmd(c, 0.0, 0.0, FGCTL_CMD_T_FLAG_STOP);
}

static void op_close(void *p)
{
    ctx_t *c = p;
    if (c == NULL) {
        return;
    }
    if (c->open) {
        (void)publish_cmd(c, 0.0, 0.0, FGCTL_CMD_T_FLAG_STOP | FGCTL_CMD_T_FLAG_BYE);
    }
    if (c->lcm) {
        if (c->sub_desc) {
            lcm_unsubscribe(c->lcm, c->sub_desc);
        }
        if (c->sub_frame) {
            lcm_unsubscribe(c->lcm, c->sub_frame);
        }
        if (c->sub_world) {
            lcm_unsubscribe(c->lcm, c->sub_world);
        }
        if (c->own_lcm) {
            lcm_destroy(c->lcm);
        }
    }
    free(c);
}

static int op_describe(void *p, hal_robot_desc *out)
{
    ctx_t *c = p;
    if (!c->open) {
        return set_err(c, HAL_ERR_STATE, "describe: not open");
    }
    *out = c->desc;
    return HAL_OK;
}

static int op_read(void *p, hal_frame *out, double timeout)
{
    ctx_t *c = p;
    if (!c->open) {
        return set_err(c, HAL_ERR_STATE, "read: not open");
    }
    const double t0 = hio_now();
    const double deadline = timeout < 0 ? INFINITY : t0 + timeout;
    for (;;) {
        /* Take everything queued, so the frame returned is the newest. */
        for (int k = 0; k < 10000; k++) {
            int rc = handle_lcm(c->lcm, 0);
            if (rc < 0) {
                return set_err(c, HAL_ERR_IO, "LCM %s failed", url_text(c));
            }
            if (rc == 0) {
                break;
            }
        }
        if (c->have_pending) {
            *out = c->pending;
            c->have_pending = 0;
            c->last_seq = c->pending_seq;
            c->now = out->t;
            c->answered = 0;
            return HAL_OK;
        }
        if (c->ended) {
            return set_err(c, HAL_ERR_IO, "the simulator on %s ended the run (session %s)",
                           url_text(c), c->session);
        }
        double t = hio_now();
        if (t - c->last_heard > c->dead_after) {
            if (c->other_session[0]) {
                return set_err(c, HAL_ERR_IO,
                               "the simulator on %s (session %s) has been silent for %.1f s; one "
                               "of session %s is running: restart the client",
                               url_text(c), c->session, t - c->last_heard, c->other_session);
            }
            return set_err(c, HAL_ERR_IO,
                           "the simulator on %s (session %s) has been silent for %.1f s",
                           url_text(c), c->session, t - c->last_heard);
        }
        if (t >= deadline) {
            return HAL_TIMEOUT;
        }
        double until = c->last_heard + c->dead_after + 0.01;
        if (deadline < until) {
            until = deadline;
        }
        int ms = (int)ceil((until - t) * 1000.0);
        errno = 0;
        if (lcm_handle_timeout(c->lcm, ms > 0 ? ms : 0) < 0) {
            if (errno == EINTR) {
                return HAL_TIMEOUT; /* a signal: let the caller look at its flags */
            }
            return set_err(c, HAL_ERR_IO, "LCM %s failed", url_text(c));
        }
    }
}

static int op_write(void *p, const hal_cmd *cmd)
{
    ctx_t *c = p;
    if (!c->open) {
        return set_err(c, HAL_ERR_STATE, "write: not open");
    }
    if (!isfinite(cmd->v) || !isfinite(cmd->w)) {
        return set_err(c, HAL_ERR_ARG, "write: speeds (%g, %g) are not finite", cmd->v, cmd->w);
    }
    if (!c->answered && c->last_seq >= 0) {
        c->answered = 1;
        c->ans_v = cmd->v;
        c->ans_w = cmd->w;
        c->ans_flags = 0;
    }
    return publish_cmd(c, cmd->v, cmd->w, 0);
}

static double op_now(void *p)
{
    ctx_t *c = p;
    return c->now;
}

static int op_sleep_until(void *p, double t)
{
    (void)p;
    (void)t;
    return HAL_OK; /* the simulation's time moves with the frames: read waits */
}

static const char *op_error(void *p)
{
    ctx_t *c = p;
    return c->err;
}

const hal_ops hal_simlcm_ops = {
    .name = "sim",
    .open = op_open,
    .close = op_close,
    .describe = op_describe,
    .read = op_read,
    .write = op_write,
    .stop = op_stop,
    .now = op_now,
    .sleep_until = op_sleep_until,
    .error = op_error,
};

static int64_t new_client_id(void)
{
    uint64_t v = 0;
    if (getrandom(&v, sizeof v, 0) != (ssize_t)sizeof v) {
        v = (uint64_t)getpid() * 0x9E3779B97F4A7C15ull ^ (uint64_t)(hio_now() * 1e9);
    }
    v &= 0x7FFFFFFFFFFFFFFFull;
    return v ? (int64_t)v : 1;
}

static int init_common(hal_t *h, lcm_t *lcm, const char *url, const char *robot,
                       const char *session)
{
    if (h == NULL) {
        return HAL_ERR_ARG;
    }
    h->ops = NULL;
    h->ctx = NULL;
    if (!name_ok(robot)) {
        return HAL_ERR_ARG;
    }
    if (session != NULL && session[0] != '\0' && !fgctl_msg_session_ok(session)) {
        return HAL_ERR_ARG;
    }
    ctx_t *c = calloc(1, sizeof *c);
    if (c == NULL) {
        return HAL_ERR_IO;
    }
    c->lcm = lcm;
    c->own_lcm = 0;
    if (lcm) {
        snprintf(c->url, sizeof c->url, "memq (shared)");
    } else if (url && url[0]) {
        snprintf(c->url, sizeof c->url, "%s", url);
    } else {
        const char *env = getenv("LCM_DEFAULT_URL");
        snprintf(c->url, sizeof c->url, "%s", env && env[0] ? env : "(default)");
    }
    snprintf(c->robot, sizeof c->robot, "%s", robot);
    if (session != NULL && session[0] != '\0') {
        snprintf(c->session, sizeof c->session, "%s", session);
        c->session_fixed = 1;
    }
    c->client_id = new_client_id();
    c->open_timeout = 5.0;
    c->dead_after = 3.0;
    c->last_seq = -1;
    c->desc_seq = -1;
    h->ops = &hal_simlcm_ops;
    h->ctx = c;
    return HAL_OK;
}

int hal_simlcm_init(hal_t *h, const char *lcm_url, const char *robot_name, const char *session)
{
    return init_common(h, NULL, lcm_url, robot_name, session);
}

int hal_simlcm_init_shared(hal_t *h, lcm_t *lcm, const char *robot_name, const char *session)
{
    if (lcm == NULL) {
        return HAL_ERR_ARG;
    }
    return init_common(h, lcm, NULL, robot_name, session);
}

static ctx_t *ctx_of(hal_t *h)
{
    return (h && h->ops == &hal_simlcm_ops) ? h->ctx : NULL;
}

int hal_simlcm_goal(hal_t *h, double *gx, double *gy)
{
    ctx_t *c = ctx_of(h);
    if (c == NULL || gx == NULL || gy == NULL) {
        return HAL_ERR_ARG;
    }
    if (!c->open) {
        return HAL_ERR_STATE;
    }
    *gx = c->goal_x;
    *gy = c->goal_y;
    return HAL_OK;
}

int hal_simlcm_set_goal(hal_t *h, double gx, double gy)
{
    ctx_t *c = ctx_of(h);
    if (c == NULL || !isfinite(gx) || !isfinite(gy)) {
        return HAL_ERR_ARG;
    }
    c->has_goal_override = 1;
    c->ogx = c->goal_x = gx;
    c->ogy = c->goal_y = gy;
    return HAL_OK;
}

int hal_simlcm_set_timeouts(hal_t *h, double open_timeout, double dead_after)
{
    ctx_t *c = ctx_of(h);
    if (c == NULL || !(open_timeout > 0 && open_timeout < 1e6) ||
        !(dead_after > 0 && dead_after < 1e6)) {
        return HAL_ERR_ARG;
    }
    c->open_timeout = open_timeout;
    c->dead_after = dead_after;
    return HAL_OK;
}

const char *hal_simlcm_session(hal_t *h)
{
    ctx_t *c = ctx_of(h);
    return (c && c->have_session) ? c->session : "";
}

int hal_simlcm_lockstep(hal_t *h)
{
    ctx_t *c = ctx_of(h);
    return c ? c->lockstep : 0;
}
