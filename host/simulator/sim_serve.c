/* sim_serve.c: the environment server over LCM (sim_serve.h,
 * docs/protocol-lcm.md). */
#include "host/simulator/sim_serve.h"

#include <errno.h>
#include <inttypes.h>
#include <lcm/lcm.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <time.h>
#include <unistd.h>

#include "lcm/fgctl_msg.h"
#include "host/simulator/sim_serve_msg.h"
#include "lcm/fgctl_wire.h"
#include "lcmtypes/fgctl_cmd_t.h"
#include "lcmtypes/fgctl_control_t.h"
#include "lcmtypes/fgctl_desc_t.h"
#include "lcmtypes/fgctl_frame_t.h"
#include "lcmtypes/fgctl_hello_t.h"
#include "lcmtypes/fgctl_status_t.h"
#include "lcmtypes/fgctl_world_t.h"
#include "host/io/hio_clock.h"


/* lcm_handle_timeout, a signal's interruption (EINTR) counted as a timeout. */
static int handle_lcm(lcm_t *lcm, int ms)
{
    errno = 0;
    int rc = lcm_handle_timeout(lcm, ms);
    return (rc < 0 && errno == EINTR) ? 0 : rc;
}

#define SESSION_MAX 64
#define WORLD_TEXT_MAX 60000 /* world_t.text: keep the message to one datagram or so */

enum {
    CL_NONE = FGCTL_ROBOT_STATUS_T_CLIENT_NONE,
    CL_ACTIVE = FGCTL_ROBOT_STATUS_T_CLIENT_ACTIVE,
    CL_SILENT = FGCTL_ROBOT_STATUS_T_CLIENT_SILENT,
    CL_LEFT = FGCTL_ROBOT_STATUS_T_CLIENT_LEFT,
};

typedef struct {
    struct sim_serve *owner;
    int index;
    char ch_frame[64], ch_desc[64], ch_cmd[64];
    fgctl_desc_t desc;           /* the static part, arrays owned */
    lcm_subscription_t *sub;     /* FGCTL_CMD_<robot>, on_cmd_bytes */

    int bound;                   /* a client drives it */
    int64_t client_id;           /* the bound (or last) client */
    int state;                   /* CL_* */
    int64_t last_seq;            /* the bound client's last accepted seq */
    double last_heard;           /* wall */
    int warned_foreign;
    int answered;                /* lockstep: the current frame has its answer */
    hal_cmd answer;

    double goal_x, goal_y;
    int reached;
    double t_reached;
} robot_t;

struct sim_serve {
    sim_serve_opts o;
    world_t world;
    sim_t *sim;
    lcm_t *lcm;
    int own_lcm;
    char session[SESSION_MAX];
    int64_t seq;                 /* desc_t / world_t counter */
    double dt;
    int n;
    robot_t *r;
    lcm_subscription_t *sub_hello; /* on_hello_bytes */
    lcm_subscription_t *sub_control; /* on_control_bytes */
    int paused;                  /* lockstep: held (FGCTL_CONTROL) */
    int step_budget;             /* steps allowed while paused */
    int64_t control_sender, control_seq; /* the last control message taken */
    double next_step_at;         /* wall: lockstep with a pace, the next step not before */
    double next_tick, next_resend, next_announce;
    int finished, ended, lcm_failed;
    int had_client;
    int stepping;
    double t_all_reached;        /* wall, when every robot had reached (-1: not yet) */
    char *world_text;
    sim_serve_counts counts;
};

static double wall_now(const sim_serve_t *s)
{
    return s->o.clock ? s->o.clock(s->o.clock_user) : hio_now();
}

static void logf_(const sim_serve_t *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void logf_(const sim_serve_t *s, const char *fmt, ...)
{
    if (s->o.log == NULL) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    fprintf(s->o.log, "sim serve: t %7.2f: ", s->sim ? sim_time(s->sim) : 0.0);
    vfprintf(s->o.log, fmt, ap);
    fputc('\n', s->o.log);
    fflush(s->o.log);
    va_end(ap);
}

sim_serve_opts sim_serve_default_opts(void)
{
    sim_serve_opts o;
    memset(&o, 0, sizeof o);
    o.seed = 1;
    o.rate_hz = 10.0;
    o.timeout = 0.5;
    o.drop_after = 5.0;
    o.goal_radius = 0.3;
    o.resend = 0.2;
    o.announce = 1.0;
    o.linger = 2.0;
    return o;
}

/* ---- publishing ---- */

static void publish_frame(sim_serve_t *s, robot_t *r)
{
    hal_frame f;
    if (sim_frame(s->sim, r->index, &f) != HAL_OK) {
        return;
    }
    fgctl_frame_t m;
    memset(&m, 0, sizeof m);
    fgctl_msg_frame_to(&f, &m);
    m.session = s->session;
    m.seq = (int64_t)sim_steps(s->sim);
    m.robot = r->desc.robot;
    if (fgctl_frame_t_publish(s->lcm, r->ch_frame, &m) != 0) {
        s->lcm_failed = 1;
    }
}

static void publish_desc(sim_serve_t *s, robot_t *r)
{
    const world_robot *wr = sim_robot(s->sim, r->index);
    fgctl_desc_t m = r->desc;
    m.session = s->session;
    m.seq = ++s->seq;
    m.world = s->world.name;
    m.mode = s->o.lockstep ? FGCTL_DESC_T_MODE_LOCKSTEP : FGCTL_DESC_T_MODE_REALTIME;
    m.dt = s->dt;
    m.timeout = s->o.timeout;
    m.t = sim_time(s->sim);
    m.ended = (int8_t)s->ended;
    m.start_x = wr->x;
    m.start_y = wr->y;
    m.start_theta = wr->deg * M_PI / 180.0;
    m.goal_x = r->goal_x;
    m.goal_y = r->goal_y;
    m.goal_radius = s->o.goal_radius;
    m.client_id = (r->bound && r->state == CL_ACTIVE) ? r->client_id : 0;
    if (fgctl_desc_t_publish(s->lcm, r->ch_desc, &m) != 0) {
        s->lcm_failed = 1;
    }
}

static void publish_world(sim_serve_t *s)
{
    char **names = malloc(sizeof(char *) * (size_t)(s->n + 1));
    if (names == NULL) {
        return;
    }
    for (int i = 0; i < s->n; i++) {
        names[i] = s->r[i].desc.robot;
    }
    fgctl_world_t m;
    memset(&m, 0, sizeof m);
    m.session = s->session;
    m.seq = ++s->seq;
    m.world = s->world.name;
    m.width = s->world.width;
    m.height = s->world.height;
    m.mode = s->o.lockstep ? FGCTL_DESC_T_MODE_LOCKSTEP : FGCTL_DESC_T_MODE_REALTIME;
    m.dt = s->dt;
    m.t = sim_time(s->sim);
    m.step = (int64_t)sim_steps(s->sim);
    m.n_robots = (int16_t)s->n;
    m.robots = names;
    m.text = s->world_text ? s->world_text : "";
    if (fgctl_world_t_publish(s->lcm, FGCTL_MSG_WORLD, &m) != 0) {
        s->lcm_failed = 1;
    }
    free(names);
}

static void announce(sim_serve_t *s)
{
    publish_world(s);
    for (int i = 0; i < s->n; i++) {
        publish_desc(s, &s->r[i]);
    }
}

static void publish_status(sim_serve_t *s);

static void publish_status(sim_serve_t *s)
{
    fgctl_robot_status_t *rs = calloc((size_t)(s->n + 1), sizeof *rs);
    if (rs == NULL) {
        return;
    }
    for (int i = 0; i < s->n; i++) {
        robot_t *r = &s->r[i];
        sim_pose p = sim_truth_pose(s->sim, i);
        hal_cmd c = sim_get_cmd(s->sim, i);
        rs[i].robot = r->desc.robot;
        rs[i].x = p.x;
        rs[i].y = p.y;
        rs[i].theta = p.theta;
        sim_truth_speed(s->sim, i, &rs[i].v, &rs[i].w);
        rs[i].cmd_v = c.v;
        rs[i].cmd_w = c.w;
        rs[i].collisions = (int32_t)sim_collisions(s->sim, i);
        rs[i].touching = (int8_t)sim_touching(s->sim, i);
        rs[i].distance = sim_distance(s->sim, i);
        rs[i].goal_x = r->goal_x;
        rs[i].goal_y = r->goal_y;
        rs[i].reached_goal = (int8_t)r->reached;
        rs[i].t_reached = r->reached ? r->t_reached : -1.0;
        rs[i].client = (int8_t)r->state;
        rs[i].client_id = r->client_id;
    }
    fgctl_status_t m;
    memset(&m, 0, sizeof m);
    m.session = s->session;
    m.seq = (int64_t)sim_steps(s->sim);
    m.t = sim_time(s->sim);
    m.mode = s->o.lockstep ? FGCTL_DESC_T_MODE_LOCKSTEP : FGCTL_DESC_T_MODE_REALTIME;
    m.all_reached = (int8_t)sim_serve_all_reached(s);
    m.n_robots = (int16_t)s->n;
    m.robots = rs;
    m.paused = (int8_t)s->paused;
    if (fgctl_status_t_publish(s->lcm, FGCTL_MSG_STATUS, &m) != 0) {
        s->lcm_failed = 1;
    }
    free(rs);
}

/* ---- stepping ---- */

static void check_finished(sim_serve_t *s)
{
    if (s->finished) {
        return;
    }
    if (s->o.quit_when_done && sim_serve_all_reached(s)) {
        /* Let the clients finish (stop at their goal, say goodbye) first. */
        int busy = 0;
        for (int i = 0; i < s->n; i++) {
            busy += s->r[i].bound && s->r[i].state == CL_ACTIVE;
        }
        double now = wall_now(s);
        if (s->t_all_reached < 0) {
            s->t_all_reached = now;
        }
        if (busy == 0 || now - s->t_all_reached >= s->o.linger) {
            s->finished = 1;
            logf_(s, "every robot has reached its goal%s",
                  busy ? "; ending with clients still running" : "");
        }
        return;
    }
    if (s->o.max_time > 0 && sim_time(s->sim) >= s->o.max_time - 1e-9) {
        s->finished = 1;
        logf_(s, "--max-time %g s reached", s->o.max_time);
        return;
    }
    if (s->o.lockstep && s->o.quit_when_done && s->had_client) {
        for (int i = 0; i < s->n; i++) {
            if (s->r[i].state != CL_LEFT) {
                return;
            }
        }
        s->finished = 1;
        logf_(s, "every client has left; nothing can move any more");
    }
}

static void do_step(sim_serve_t *s)
{
    s->stepping = 1;
    if (s->o.lockstep) {
        for (int i = 0; i < s->n; i++) {
            robot_t *r = &s->r[i];
            hal_cmd c = {0.0, 0.0};
            if (r->state != CL_LEFT && r->answered) {
                c = r->answer;
            }
            sim_set_cmd(s->sim, i, &c);
        }
    }
    sim_step(s->sim, s->dt);
    for (int i = 0; i < s->n; i++) {
        robot_t *r = &s->r[i];
        r->answered = 0;
        if (!r->reached) {
            sim_pose p = sim_truth_pose(s->sim, i);
            if (hypot(p.x - r->goal_x, p.y - r->goal_y) <= s->o.goal_radius) {
                r->reached = 1;
                r->t_reached = sim_time(s->sim);
                logf_(s, "%s reached its goal (%.2f, %.2f), %" PRIu32 " collisions",
                      r->desc.robot, r->goal_x, r->goal_y, sim_collisions(s->sim, i));
            }
        }
    }
    for (int i = 0; i < s->n; i++) {
        publish_frame(s, &s->r[i]);
    }
    publish_status(s);
    s->next_resend = wall_now(s) + s->o.resend;
    check_finished(s);
    s->stepping = 0;
}

/* Lockstep: step when every robot still in the run has answered. */
static void try_step(sim_serve_t *s)
{
    if (!s->o.lockstep || s->finished || s->ended || s->stepping ||
        (s->paused && s->step_budget == 0)) {
        return;
    }
    if (s->o.pace > 0 && wall_now(s) < s->next_step_at) {
        return; /* service() comes back for it */
    }
    int active = 0;
    for (int i = 0; i < s->n; i++) {
        robot_t *r = &s->r[i];
        if (r->state == CL_LEFT) {
            continue;
        }
        if (!r->answered) {
            return;
        }
        active += r->bound;
    }
    if (active > 0) {
        if (s->paused) {
            s->step_budget--;
        }
        if (s->o.pace > 0) {
            s->next_step_at = wall_now(s) + s->dt / s->o.pace;
        }
        do_step(s);
    }
}

/* ---- handlers ---- */

static void release(sim_serve_t *s, robot_t *r, const char *why)
{
    hal_cmd z = {0.0, 0.0};
    r->bound = 0;
    r->state = CL_LEFT;
    r->answered = 0;
    sim_set_cmd(s->sim, r->index, &z);
    logf_(s, "%s: client %016" PRIx64 " %s; robot stopped", r->desc.robot, (uint64_t)r->client_id,
          why);
}

static void on_cmd(const lcm_recv_buf_t *rb, const char *ch, const fgctl_cmd_t *m, void *user)
{
    (void)rb;
    (void)ch;
    robot_t *r = user;
    sim_serve_t *s = r->owner;
    if (s->ended) {
        return;
    }
    serve_msg_verdict v = sim_serve_cmd_verdict(m, s->session, sim_steps(s->sim));
    if (v != SERVE_MSG_OK) {
        if (v == SERVE_MSG_OTHER_SESSION) {
            s->counts.other_session++;
        } else {
            s->counts.bad++;
        }
        return;
    }
    const double now = wall_now(s);
    if (r->bound && r->client_id != m->client_id) {
        if (r->state == CL_ACTIVE) {
            s->counts.foreign_client++;
            if (!r->warned_foreign) {
                r->warned_foreign = 1;
                logf_(s, "%s: ignoring client %016" PRIx64 ": client %016" PRIx64 " drives it",
                      r->desc.robot, (uint64_t)m->client_id, (uint64_t)r->client_id);
            }
            return;
        }
        r->bound = 0; /* the silent one loses the robot */
    }
    if (!r->bound) {
        if (m->flags & FGCTL_CMD_T_FLAG_BYE) {
            return; /* a goodbye from a client we do not know */
        }
        r->bound = 1;
        r->client_id = m->client_id;
        r->last_seq = m->seq - 1;
        r->warned_foreign = 0;
        s->had_client = 1;
        logf_(s, "%s: client %016" PRIx64 " attached", r->desc.robot, (uint64_t)r->client_id);
    }
    if (m->seq <= r->last_seq) {
        s->counts.stale++;
        return;
    }
    r->last_seq = m->seq;
    r->last_heard = now;
    if (r->state == CL_SILENT) {
        logf_(s, "%s: client %016" PRIx64 " is back", r->desc.robot, (uint64_t)r->client_id);
    }
    r->state = CL_ACTIVE;
    if (sim_serve_cmd_moves_goal(m, r->goal_x, r->goal_y)) {
        r->goal_x = m->goal_x;
        r->goal_y = m->goal_y;
        r->reached = 0;
        sim_set_goal(s->sim, r->index, r->goal_x, r->goal_y);
        logf_(s, "%s: the client drives to (%.2f, %.2f)", r->desc.robot, r->goal_x, r->goal_y);
    }
    if (m->flags & FGCTL_CMD_T_FLAG_BYE) {
        release(s, r, "left");
        try_step(s);
        check_finished(s);
        return;
    }
    hal_cmd c = sim_serve_cmd_of(m);
    if (!s->o.lockstep) {
        sim_set_cmd(s->sim, r->index, &c);
        return;
    }
    if (m->frame_seq == (int64_t)sim_steps(s->sim) && !r->answered) {
        r->answered = 1;
        r->answer = c;
        try_step(s);
    } else {
        s->counts.late_answers++;
    }
}

/* Pause, step, resume (lockstep): of this session, newer than the last
 * taken from the same sender. The status tells every viewer. */
static void on_control(sim_serve_t *s, const fgctl_control_t *m)
{
    if (strcmp(m->session, s->session) != 0) {
        s->counts.other_session++;
        return;
    }
    if (m->sender_id == s->control_sender && m->seq <= s->control_seq) {
        s->counts.stale++;
        return;
    }
    if (!s->o.lockstep || m->op < FGCTL_CONTROL_T_OP_PAUSE || m->op > FGCTL_CONTROL_T_OP_STEP) {
        s->counts.bad++;
        return;
    }
    s->control_sender = m->sender_id;
    s->control_seq = m->seq;
    s->counts.controls++;
    if (m->op == FGCTL_CONTROL_T_OP_RESUME && s->paused) {
        /* The clients waited for frames the pause held back: that silence
         * was not theirs. */
        const double now = wall_now(s);
        for (int i = 0; i < s->n; i++) {
            s->r[i].last_heard = now;
        }
    }
    s->paused = m->op != FGCTL_CONTROL_T_OP_RESUME;
    s->step_budget = m->op == FGCTL_CONTROL_T_OP_STEP ? s->step_budget + 1 : 0;
    logf_(s, "%s by a viewer", m->op == FGCTL_CONTROL_T_OP_PAUSE    ? "paused"
                               : m->op == FGCTL_CONTROL_T_OP_RESUME ? "resumed"
                                                                    : "one step");
    publish_status(s);
    try_step(s);
}

static void on_control_bytes(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    (void)ch;
    sim_serve_t *s = user;
    fgctl_control_t m;
    if (s->ended) {
        return;
    }
    if (fgctl_wire_decode_control(rb->data, rb->data_size, &m) != 0) {
        s->counts.bad++;
        return;
    }
    on_control(s, &m);
    fgctl_control_t_decode_cleanup(&m);
}

static void on_hello(const lcm_recv_buf_t *rb, const char *ch, const fgctl_hello_t *m, void *user)
{
    (void)rb;
    (void)ch;
    sim_serve_t *s = user;
    if (s->ended) {
        return;
    }
    serve_msg_verdict v = sim_serve_hello_verdict(m, s->session);
    if (v == SERVE_MSG_BAD) {
        s->counts.bad++;
        return;
    }
    publish_world(s); /* to a client of another session too: it can say what runs */
    if (v == SERVE_MSG_OTHER_SESSION) {
        s->counts.other_session++;
        return;
    }
    int i = m->robot ? sim_robot_index(s->sim, m->robot) : -1;
    if (i < 0) {
        return;
    }
    publish_desc(s, &s->r[i]);
    if (s->o.lockstep && !s->r[i].answered) {
        publish_frame(s, &s->r[i]); /* the frame it must answer */
    }
}

/* The messages' bytes, decoded through fgctl_wire.h (not lcm-gen's
 * subscription stubs, whose decoder trusts the bytes); one that does not
 * decode is counted bad. */
static void on_cmd_bytes(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    robot_t *r = user;
    fgctl_cmd_t m;
    if (fgctl_wire_decode_cmd(rb->data, rb->data_size, &m) != 0) {
        if (!r->owner->ended) {
            r->owner->counts.bad++;
        }
        return;
    }
    on_cmd(rb, ch, &m, user);
    fgctl_cmd_t_decode_cleanup(&m);
}

static void on_hello_bytes(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    sim_serve_t *s = user;
    fgctl_hello_t m;
    if (fgctl_wire_decode_hello(rb->data, rb->data_size, &m) != 0) {
        if (!s->ended) {
            s->counts.bad++;
        }
        return;
    }
    on_hello(rb, ch, &m, user);
    fgctl_hello_t_decode_cleanup(&m);
}

/* ---- timed work ---- */

static void service(sim_serve_t *s)
{
    if (s->finished || s->ended) {
        return;
    }
    const double now = wall_now(s);
    for (int i = 0; i < s->n; i++) {
        robot_t *r = &s->r[i];
        if (!r->bound) {
            continue;
        }
        if (s->paused && r->answered) {
            r->last_heard = now; /* it owes nothing while the run is held */
        }
        double quiet = now - r->last_heard;
        if (!s->o.lockstep && r->state == CL_ACTIVE && quiet > s->o.timeout) {
            hal_cmd z = {0.0, 0.0};
            r->state = CL_SILENT;
            sim_set_cmd(s->sim, i, &z);
            logf_(s, "%s: client %016" PRIx64 " silent for %.2f s; robot stopped", r->desc.robot,
                  (uint64_t)r->client_id, quiet);
        }
        if (quiet > s->o.drop_after) {
            release(s, r, "silent too long, released");
            try_step(s);
            check_finished(s);
        }
    }
    if (!s->o.lockstep) {
        if (now >= s->next_tick) {
            do_step(s);
            s->next_tick += s->dt;
            if (now - s->next_tick > s->dt) {
                s->counts.overruns++;
                s->next_tick = now + s->dt;
            }
        }
    } else if (s->o.pace > 0 && now >= s->next_step_at) {
        try_step(s);
    }
    if (s->o.lockstep && now >= s->next_resend && !s->finished) {
        for (int i = 0; i < s->n; i++) {
            if (!s->r[i].answered && s->r[i].state != CL_LEFT) {
                publish_frame(s, &s->r[i]);
            }
        }
        s->next_resend = now + s->o.resend;
    }
    if (now >= s->next_announce) {
        announce(s);
        if (s->paused) {
            publish_status(s); /* a viewer that joins a held run sees where it stands */
        }
        s->next_announce = now + s->o.announce;
    }
    check_finished(s);
}

/* ---- life cycle ---- */

static int opts_ok(const sim_serve_opts *o, char *err, size_t err_len)
{
    if (!(o->rate_hz > 0 && o->rate_hz <= 1000)) {
        snprintf(err, err_len, "rate %g Hz, expected 0 < rate <= 1000", o->rate_hz);
        return 0;
    }
    if (!(o->timeout > 0 && o->timeout <= 3600) || !(o->drop_after >= o->timeout) ||
        !(o->drop_after <= 86400)) {
        snprintf(err, err_len, "timeout %g s / drop-after %g s, expected 0 < timeout <= "
                 "drop-after", o->timeout, o->drop_after);
        return 0;
    }
    if (!(o->goal_radius > 0 && o->goal_radius < 1e3) || !(o->resend > 0) ||
        !(o->announce > 0) || !(o->max_time >= 0 && o->max_time < 1e9) || !(o->linger >= 0)) {
        snprintf(err, err_len, "goal radius, resend, announce must be > 0, max-time and linger "
                 ">= 0");
        return 0;
    }
    if (!(o->pace >= 0 && o->pace <= 1e6)) {
        snprintf(err, err_len, "pace %g, expected 0 (none) or simulated seconds per second", o->pace);
        return 0;
    }
    if (o->session && !fgctl_msg_session_ok(o->session)) {
        snprintf(err, err_len, "session '%s', expected 1..63 characters of [A-Za-z0-9_.-]",
                 o->session);
        return 0;
    }
    return 1;
}

/* The run's session id: the one asked for, or a random one. */
static void set_session(sim_serve_t *s, const sim_serve_opts *o)
{
    if (o->session) {
        snprintf(s->session, sizeof s->session, "%s", o->session);
    } else {
        uint64_t v = 0;
        if (getrandom(&v, sizeof v, 0) != (ssize_t)sizeof v) {
            v = (uint64_t)getpid() * 0x9E3779B97F4A7C15ull ^ (uint64_t)(hio_now() * 1e9);
        }
        snprintf(s->session, sizeof s->session, "s%012" PRIx64, (uint64_t)(v & 0xFFFFFFFFFFFFull));
    }
    s->o.session = s->session;
}

/* Every robot's channels, description and command subscription: 0, or -1
 * with err (the caller destroys s). */
static int robots_create(sim_serve_t *s, char *err, size_t err_len)
{
    s->n = sim_n_robots(s->sim);
    s->r = calloc((size_t)s->n, sizeof *s->r);
    if (s->r == NULL) {
        snprintf(err, err_len, "out of memory");
        return -1;
    }
    for (int i = 0; i < s->n; i++) {
        robot_t *r = &s->r[i];
        const world_robot *wr = sim_robot(s->sim, i);
        r->owner = s;
        r->index = i;
        r->last_seq = -1;
        r->goal_x = wr->goal_x;
        r->goal_y = wr->goal_y;
        r->t_reached = -1.0;
        fgctl_msg_channel(r->ch_frame, sizeof r->ch_frame, "FRAME", wr->name);
        fgctl_msg_channel(r->ch_desc, sizeof r->ch_desc, "DESC", wr->name);
        fgctl_msg_channel(r->ch_cmd, sizeof r->ch_cmd, "CMD", wr->name);
        if (fgctl_msg_desc_to(sim_robot_desc(s->sim, i), &r->desc) != HAL_OK) {
            snprintf(err, err_len, "out of memory");
            return -1;
        }
        r->desc.robot = (char *)wr->name;
        r->sub = lcm_subscribe(s->lcm, r->ch_cmd, on_cmd_bytes, r);
        if (r->sub == NULL) {
            snprintf(err, err_len, "cannot subscribe to %s", r->ch_cmd);
            return -1;
        }
    }
    return 0;
}

sim_serve_t *sim_serve_create(const world_t *w, const sim_serve_opts *o, const char *lcm_url,
                              lcm_t *shared, char *err, size_t err_len)
{
    char dummy[8];
    if (err == NULL) {
        err = dummy;
        err_len = sizeof dummy;
    }
    if (w == NULL || o == NULL || !opts_ok(o, err, err_len)) {
        if (w == NULL || o == NULL) {
            snprintf(err, err_len, "sim serve: no world or options");
        }
        return NULL;
    }
    if (w->n_robots < 1) {
        snprintf(err, err_len, "world %s has no robot to serve", w->name);
        return NULL;
    }
    sim_serve_t *s = calloc(1, sizeof *s);
    if (s == NULL) {
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    s->o = *o;
    s->dt = 1.0 / o->rate_hz;
    s->t_all_reached = -1.0;
    world_init(&s->world);
    if (world_copy(&s->world, w) != 0) {
        snprintf(err, err_len, "out of memory");
        free(s);
        return NULL;
    }
    if (world_validate(&s->world, s->world.name, err, err_len) != 0) {
        world_free(&s->world);
        free(s);
        return NULL;
    }
    sim_def def = sim_default_def();
    def.control_dt = s->dt;
    s->sim = sim_create(&s->world, o->seed, &def);
    if (s->sim == NULL) {
        snprintf(err, err_len, "cannot create the simulation (out of memory)");
        sim_serve_destroy(s);
        return NULL;
    }
    set_session(s, o);
    if (shared) {
        s->lcm = shared;
    } else {
        s->lcm = lcm_create(lcm_url);
        if (s->lcm == NULL) {
            snprintf(err, err_len, "cannot open LCM URL '%s'", lcm_url ? lcm_url : "(default)");
            sim_serve_destroy(s);
            return NULL;
        }
        s->own_lcm = 1;
    }
    if (robots_create(s, err, err_len) != 0) {
        sim_serve_destroy(s);
        return NULL;
    }
    s->sub_hello = lcm_subscribe(s->lcm, FGCTL_MSG_HELLO, on_hello_bytes, s);
    s->sub_control = lcm_subscribe(s->lcm, "FGCTL_CONTROL", on_control_bytes, s);
    s->paused = s->o.lockstep && s->o.start_paused;
    if (s->sub_hello == NULL || s->sub_control == NULL) {
        snprintf(err, err_len, "cannot subscribe to %s", FGCTL_MSG_HELLO);
        sim_serve_destroy(s);
        return NULL;
    }
    s->world_text = world_to_string(&s->world);
    if (s->world_text && strlen(s->world_text) > WORLD_TEXT_MAX) {
        s->world_text[0] = '\0';
    }
    const double now = wall_now(s);
    announce(s);
    for (int i = 0; i < s->n; i++) {
        publish_frame(s, &s->r[i]);
    }
    publish_status(s);
    s->next_tick = now + s->dt;
    s->next_resend = now + s->o.resend;
    s->next_announce = now + s->o.announce;
    logf_(s, "world %s, %d robot%s, session %s, %s at %g Hz", s->world.name, s->n,
          s->n == 1 ? "" : "s", s->session, s->o.lockstep ? "lockstep" : "real time",
          s->o.rate_hz);
    if (s->lcm_failed) {
        snprintf(err, err_len, "cannot publish on LCM URL '%s'", lcm_url ? lcm_url : "(default)");
        sim_serve_destroy(s);
        return NULL;
    }
    return s;
}

void sim_serve_end(sim_serve_t *s)
{
    if (s == NULL || s->ended || s->sim == NULL || s->lcm == NULL || s->r == NULL) {
        return;
    }
    for (int i = 0; i < s->n; i++) {
        hal_cmd z = {0.0, 0.0};
        sim_set_cmd(s->sim, i, &z);
    }
    publish_status(s);
    s->ended = 1;
    for (int i = 0; i < s->n; i++) {
        publish_desc(s, &s->r[i]);
    }
}

void sim_serve_destroy(sim_serve_t *s)
{
    if (s == NULL) {
        return;
    }
    sim_serve_end(s);
    if (s->lcm) {
        if (s->sub_hello) {
            lcm_unsubscribe(s->lcm, s->sub_hello);
        }
        if (s->sub_control) {
            lcm_unsubscribe(s->lcm, s->sub_control);
        }
        for (int i = 0; s->r && i < s->n; i++) {
            if (s->r[i].sub) {
                lcm_unsubscribe(s->lcm, s->r[i].sub);
            }
        }
        if (s->own_lcm) {
            lcm_destroy(s->lcm);
        }
    }
    for (int i = 0; s->r && i < s->n; i++) {
        fgctl_msg_desc_free(&s->r[i].desc);
    }
    free(s->r);
    free(s->world_text);
    if (s->sim) {
        sim_destroy(s->sim);
    }
    world_free(&s->world);
    free(s);
}

int sim_serve_poll(sim_serve_t *s, double max_wait)
{
    if (s->finished || s->ended) {
        return 0;
    }
    if (!s->own_lcm) {
        for (int k = 0; k < 10000; k++) {
            int rc = handle_lcm(s->lcm, 0);
            if (rc < 0) {
                s->lcm_failed = 1;
                return -1;
            }
            if (rc == 0) {
                break;
            }
        }
        service(s);
        return s->lcm_failed ? -1 : (s->finished ? 0 : 1);
    }
    const double deadline = wall_now(s) + (max_wait > 0 ? max_wait : 0);
    for (;;) {
        service(s);
        if (s->lcm_failed) {
            return -1;
        }
        if (s->finished) {
            return 0;
        }
        double now = wall_now(s);
        double until = deadline;
        if (!s->o.lockstep && s->next_tick < until) {
            until = s->next_tick;
        }
        if (s->o.lockstep && s->next_resend < until) {
            until = s->next_resend;
        }
        if (s->o.lockstep && s->o.pace > 0 && s->next_step_at > now && s->next_step_at < until) {
            until = s->next_step_at;
        }
        if (s->next_announce < until) {
            until = s->next_announce;
        }
        if (now + 0.02 < until) {
            until = now + 0.02; /* client timeouts are checked at least this often */
        }
        int ms = (int)ceil((until - now) * 1000.0);
        int rc = handle_lcm(s->lcm, ms > 0 ? ms : 0);
        if (rc < 0) {
            s->lcm_failed = 1;
            return -1;
        }
        if (rc == 0 && wall_now(s) >= deadline) {
            service(s);
            return s->lcm_failed ? -1 : (s->finished ? 0 : 1);
        }
    }
}

int sim_serve_run(sim_serve_t *s, volatile sig_atomic_t *stop)
{
    int rc = 1;
    while (stop == NULL || !*stop) {
        rc = sim_serve_poll(s, 0.1);
        if (rc <= 0) {
            break;
        }
    }
    if (stop && *stop) {
        logf_(s, "stopped by a signal");
    }
    sim_serve_end(s);
    if (rc < 0 || s->lcm_failed) {
        return 3;
    }
    if (s->o.quit_when_done) {
        return sim_serve_all_reached(s) ? 0 : 1;
    }
    return 0;
}

void sim_serve_summary(const sim_serve_t *s, FILE *f)
{
    fprintf(f, "world %s, session %s, %s, seed %" PRIu64 ", %" PRIu64 " steps of %g s (%.1f s "
            "simulated)\n",
            s->world.name, s->session, s->o.lockstep ? "lockstep" : "real time", s->o.seed,
            sim_steps(s->sim), s->dt, sim_time(s->sim));
    for (int i = 0; i < s->n; i++) {
        const robot_t *r = &s->r[i];
        sim_pose p = sim_truth_pose(s->sim, i);
        double gd = hypot(r->goal_x - p.x, r->goal_y - p.y);
        if (r->reached) {
            fprintf(f, "robot %s (%s): goal reached at %.1f s", r->desc.robot, r->desc.model,
                    r->t_reached);
        } else {
            fprintf(f, "robot %s (%s): goal not reached", r->desc.robot, r->desc.model);
        }
        fprintf(f, ", path %.2f m, collisions %" PRIu32 ", final (%.3f, %.3f, %.1f deg), %.2f m "
                "from the goal\n",
                sim_distance(s->sim, i), sim_collisions(s->sim, i), p.x, p.y,
                p.theta * 180.0 / M_PI, gd);
    }
}

sim_t *sim_serve_sim(sim_serve_t *s)
{
    return s->sim;
}

const char *sim_serve_session(const sim_serve_t *s)
{
    return s->session;
}

int sim_serve_finished(const sim_serve_t *s)
{
    return s->finished;
}

int sim_serve_all_reached(const sim_serve_t *s)
{
    for (int i = 0; i < s->n; i++) {
        if (!s->r[i].reached) {
            return 0;
        }
    }
    return s->n > 0;
}

int sim_serve_reached(const sim_serve_t *s, int robot)
{
    return (robot >= 0 && robot < s->n) ? s->r[robot].reached : 0;
}

sim_serve_counts sim_serve_get_counts(const sim_serve_t *s)
{
    return s->counts;
}
