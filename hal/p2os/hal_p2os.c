/* hal_p2os.c: the P2OS HAL backend: connection state machine, keep-alive,
 * SIP -> hal_frame, hal_cmd -> motion commands (hal_p2os.h). */
#include "hal/p2os/hal_p2os.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_io.h"
#include "hal/p2os/p2os_packet.h"

#define N_SONAR 8
#define DEG (M_PI / 180.0)

typedef enum {
    ST_INIT = 0, /* not open yet (or open failed) */
    ST_RUNNING,  /* SIPs arrive */
    ST_LOST,     /* no SIP for link_timeout: reconnecting */
    ST_CLOSED,
} state_t;

typedef struct {
    hal_p2os_opts o;
    char device[256];
    p2os_io io;
    p2os_parser ps;
    state_t st;
    int synced_once;        /* a handshake has completed on this link */
    hal_robot_desc desc;
    hal_p2os_info info;
    const p2os_params *pr;
    const p2os_params *forced; /* the subclass option's model, or NULL */
    int open_failures;      /* links that failed during this open */
    hal_p2os_stats stats;

    p2os_odom odom;
    double sonar_m[N_SONAR];
    double sonar_t[N_SONAR];
    uint32_t bumpers;
    uint32_t sip_seq;       /* SIPs taken */
    uint32_t returned_seq;  /* the SIP of the last frame returned */
    double last_sip_t;

    /* output */
    int moving;             /* the command in force is not zero */
    int32_t vel_mm, rvel_deg;  /* VEL + RVEL in force */
    int vl_count, vr_count;    /* VEL2 in force */
    int motion_sent;        /* the command in force has been sent */
    double last_tx_t;       /* any packet */
    double last_motion_t;   /* the last motion command */

    /* reconnecting */
    int rs_step;            /* 0..2: waiting for SYNC<step>'s echo; 3: OPEN sent */
    double rs_next;         /* when to (re)send */
    double lost_t;
    uint32_t rs_syncs;      /* SYNC0s sent since the loss */

    char err[512];
} ctx_t;

hal_p2os_opts hal_p2os_default_opts(void)
{
    hal_p2os_opts o;
    memset(&o, 0, sizeof o);
    o.baud = 9600;
    o.autobaud = 1;
    o.sync_timeout = 0.5;
    o.sync_tries = 3;
    o.open_timeout = 2.0;
    o.link_timeout = 0.5;
    o.keepalive = 0.5;
    o.use_vel2 = 0;
    return o;
}

static int fail(ctx_t *c, int rc, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(ctx_t *c, int rc, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err, sizeof c->err, fmt, ap);
    va_end(ap);
    return rc;
}

/* ---- sending ---- */

static void link_down(ctx_t *c, double now, const char *why);

static int send_bytes(ctx_t *c, const uint8_t *b, int n)
{
    if (n <= 0 || !p2os_io_is_open(&c->io)) {
        return -1;
    }
    char e[300];
    if (p2os_io_write(&c->io, b, (size_t)n, e, sizeof e) != 0) {
        link_down(c, p2os_clock(), e);
        return -1;
    }
    c->stats.commands++;
    c->last_tx_t = p2os_clock();
    return 0;
}

static int send_cmd(ctx_t *c, uint8_t cmd)
{
    uint8_t b[P2OS_PACKET_MAX];
    return send_bytes(c, b, p2os_cmd(cmd, b, sizeof b));
}

static int send_cmd_int(ctx_t *c, uint8_t cmd, int32_t v)
{
    uint8_t b[P2OS_PACKET_MAX];
    return send_bytes(c, b, p2os_cmd_int(cmd, v, b, sizeof b));
}

/* The link failed (an I/O error): close the device; read reopens it. */
static void link_down(ctx_t *c, double now, const char *why)
{
    snprintf(c->err, sizeof c->err, "%s", why);
    p2os_io_close(&c->io);
    p2os_parser_clear(&c->ps);
    if (c->st == ST_RUNNING) {
        c->st = ST_LOST;
        c->lost_t = now;
        c->stats.link_losses++;
    }
    c->rs_step = 0;
    c->rs_next = now + c->o.sync_timeout;
    c->moving = 0;
    c->motion_sent = 1;
}

/* ---- receiving ---- */

static void take_sip(ctx_t *c, const p2os_packet *p, double now)
{
    p2os_sip s;
    if (p2os_sip_parse(p, &s) != 0) {
        c->stats.bad_sips++;
        return;
    }
    p2os_odom_update(&c->odom, c->pr, &s);
    for (int i = 0; i < s.n_sonar; i++) {
        int k = s.sonar_num[i];
        if (k >= N_SONAR) {
            continue; /* the rear ring: not in the description */
        }
        double mm = (double)s.sonar_range[i] * c->pr->range_conv;
        const hal_sensor_desc *d = &c->desc.sensor[k];
        double m = mm / 1000.0;
        if (mm >= P2OS_NO_ECHO_MM || m >= d->range_max) {
            m = HAL_NO_ECHO;
        } else if (m < d->range_min) {
            m = d->range_min;
        }
        c->sonar_m[k] = m;
        c->sonar_t[k] = now;
    }
    c->bumpers = (p2os_sip_front_bumpers(&s) ? 1u : 0u) | (p2os_sip_rear_bumpers(&s) ? 2u : 0u);
    c->stats.motors_on = p2os_sip_motors_on(&s);
    c->stats.sonars_on = p2os_sip_sonars_on(&s) != 0;
    c->stats.battery_v = s.battery * 0.1;
    c->stats.sips++;
    c->sip_seq++;
    c->last_sip_t = now;
}

/* Wait until deadline for the next packet. 1 with *p, 0 at the deadline,
 * -1 on an I/O error (the link is then closed). */
static int recv_packet(ctx_t *c, p2os_packet *p, double deadline)
{
    for (;;) {
        if (p2os_parser_next(&c->ps, p)) {
            c->stats.bad_packets = c->ps.bad_checksum + c->ps.bad_count;
            c->stats.skipped_bytes = c->ps.skipped;
            return 1;
        }
        if (!p2os_io_is_open(&c->io)) {
            return -1;
        }
        double left = deadline - p2os_clock();
        if (left < 0) {
            left = 0;
        }
        uint8_t buf[P2OS_PARSER_BUF];
        size_t room = P2OS_PARSER_BUF - c->ps.n;
        char e[300];
        ssize_t r = p2os_io_read(&c->io, buf, room < sizeof buf ? room : sizeof buf, left, e, sizeof e);
        if (r < 0) {
            link_down(c, p2os_clock(), e);
            return -1;
        }
        c->stats.bytes_in = c->io.bytes_in;
        if (r == 0) {
            if (p2os_clock() >= deadline) {
                return 0;
            }
            continue;
        }
        p2os_parser_feed(&c->ps, buf, (size_t)r);
    }
}

/* The SYNC2 answer: name, class, subclass, each NUL-terminated. */
static void take_names(ctx_t *c, const p2os_packet *p)
{
    char *dst[3] = {c->info.name, c->info.cls, c->info.subclass};
    size_t i = 0;
    for (int k = 0; k < 3; k++) {
        size_t n = 0;
        while (i < p->len && p->data[i] != '\0') {
            unsigned char ch = p->data[i++];
            if (n + 1 < HAL_NAME_MAX && isprint(ch) && ch != ' ') {
                dst[k][n++] = (char)ch;
            }
        }
        dst[k][n] = '\0';
        if (i < p->len) {
            i++; /* the NUL */
        }
    }
    if (c->info.name[0] != '\0') {
        snprintf(c->desc.name, HAL_NAME_MAX, "%s", c->info.name);
    }
}

/* The description: a Pioneer 2DX's, with the model's front sonar ring. */
static void describe_model(ctx_t *c)
{
    c->desc = hal_robot_pioneer2dx();
    if (c->info.name[0] != '\0') {
        snprintf(c->desc.name, HAL_NAME_MAX, "%s", c->info.name);
    }
    for (int i = 0; i < N_SONAR; i++) {
        hal_sensor_desc *d = &c->desc.sensor[i];
        d->x = (*c->pr->sonar)[i][0] / 1000.0;
        d->y = (*c->pr->sonar)[i][1] / 1000.0;
        d->heading = (*c->pr->sonar)[i][2] * DEG;
    }
}

/* The factors for the subclass the robot named (or the subclass option's).
 * 0, or -1 when the robot's subclass is unknown: guessed factors put the
 * robot into walls (a p3dx-sh read with p2dx factors sees walls 3.7 times
 * nearer than they are and under-reads its odometry by 16 %). */
static int choose_params(ctx_t *c)
{
    const p2os_params *pr = p2os_params_for(c->info.subclass);
    c->info.known_subclass = pr != NULL;
    c->info.subclass_override = c->forced != NULL;
    if (c->forced != NULL) {
        pr = c->forced;
    }
    if (pr == NULL) {
        char known[400];
        return fail(c, -1,
                    "%s: robot '%s' (%s) says it is of subclass '%s', whose conversion factors "
                    "are not known (known: %s); if it is one of those, name it with --subclass "
                    "NAME (docs/p2os.md)",
                    c->device, c->info.name, c->info.cls, c->info.subclass,
                    p2os_params_names(known, sizeof known));
    }
    c->pr = pr;
    c->info.params = pr;
    describe_model(c);
    return 0;
}

/*
 * One handshake attempt at the current baud rate: SYNC0, SYNC1, SYNC2,
 * each answered with the same type. 0 synced, 1 not (no or wrong
 * answers), -1 I/O error.
 */
static int handshake(ctx_t *c)
{
    int step = 0, unanswered = 0, rounds = 0;
    while (unanswered < c->o.sync_tries && rounds < 6 * c->o.sync_tries + 6) {
        rounds++;
        if (send_cmd(c, (uint8_t)step) != 0) {
            return -1;
        }
        double deadline = p2os_clock() + c->o.sync_timeout;
        p2os_packet p;
        int got = 0, r;
        while ((r = recv_packet(c, &p, deadline)) == 1) {
            if (p.type == step) {
                got = 1;
                break;
            }
            if (p2os_is_sip(p.type)) {
                /* Still open from an earlier connection: close it first. */
                if (send_cmd_int(c, P2OS_CLOSE, 1) != 0) {
                    return -1;
                }
                step = -1;
            }
        }
        if (r < 0) {
            return -1;
        }
        if (step < 0) {
            step = 0;
            continue;
        }
        if (!got) {
            unanswered++;
            step = 0;
            continue;
        }
        if (step == 2) {
            take_names(c, &p);
            c->synced_once = 1;
            return 0;
        }
        step++;
    }
    return 1;
}

/*
 * Links that fail while open connects (a TCP server that resets the
 * connection it has just accepted, as MobileSim may; a serial adapter that
 * hangs up) are retried the way an unanswered SYNC is: after sync_timeout,
 * sync_tries failures in all for the whole open. 1 when one more is
 * allowed (after the pause), 0 when that was the last.
 */
static int one_more_link(ctx_t *c)
{
    if (++c->open_failures >= c->o.sync_tries) {
        return 0;
    }
    c->stats.open_retries++;
    p2os_sleep(c->o.sync_timeout);
    return 1;
}

/* Open the device, again after a reset (one_more_link); a refused
 * connection or a missing device fails at once. 0, or -1 with c->err. */
static int open_link(ctx_t *c, long baud)
{
    for (;;) {
        char e[300];
        if (p2os_io_open(&c->io, c->device, baud, e, sizeof e) == 0) {
            return 0;
        }
        if (!c->io.transient) {
            return fail(c, -1, "%s", e);
        }
        if (!one_more_link(c)) {
            return fail(c, -1, "%s (the link failed %d times while connecting)", e,
                        c->open_failures);
        }
    }
}

/*
 * The handshake at one rate. A link that fails during it is reopened and
 * the handshake starts again at SYNC0 (one_more_link). 0 synced, 1 not,
 * -1 the link kept failing (c->err).
 */
static int handshake_at(ctx_t *c, long baud)
{
    for (;;) {
        int rc = handshake(c);
        if (rc >= 0) {
            return rc;
        }
        if (!one_more_link(c)) {
            char why[sizeof c->err];
            snprintf(why, sizeof why, "%s", c->err);
            return fail(c, -1, "%s (the link failed %d times while connecting)", why,
                        c->open_failures);
        }
        if (open_link(c, baud) != 0) {
            return -1;
        }
        p2os_io_flush_input(&c->io);
        p2os_parser_clear(&c->ps);
    }
}

/* OPEN, ENABLE 1, SONAR 1. */
static int start_server(ctx_t *c)
{
    return (send_cmd(c, P2OS_OPEN) == 0 && send_cmd_int(c, P2OS_ENABLE, 1) == 0 &&
            send_cmd_int(c, P2OS_SONAR, 1) == 0)
               ? 0
               : -1;
}

/* ---- the ops ---- */

static int op_open(void *p)
{
    ctx_t *c = p;
    if (c->st == ST_RUNNING || c->st == ST_LOST) {
        return HAL_OK;
    }
    char e[300];
    const long first = c->o.baud ? c->o.baud : 9600;
    c->open_failures = 0;
    if (open_link(c, first) != 0) {
        return HAL_ERR_IO;
    }
    /* The first rate, then (serial, autobaud) the others in order. */
    long order[8];
    int n_order = 0;
    order[n_order++] = first;
    for (int k = 0; p2os_bauds[k] != 0 && !c->io.is_tcp && c->o.autobaud; k++) {
        if (p2os_bauds[k] != first && n_order < 8) {
            order[n_order++] = p2os_bauds[k];
        }
    }
    const int is_tcp = c->io.is_tcp;
    int n_tried = 0;
    int rc = 1;
    for (int k = 0; k < n_order && rc > 0; k++) {
        if (!is_tcp && p2os_io_set_baud(&c->io, order[k], e, sizeof e) != 0) {
            p2os_io_close(&c->io);
            return fail(c, HAL_ERR_IO, "%s", e);
        }
        p2os_io_flush_input(&c->io);
        p2os_parser_clear(&c->ps);
        n_tried++;
        rc = handshake_at(c, order[k]);
        if (rc == 0) {
            c->info.baud = is_tcp ? 0 : order[k];
        }
    }
    if (rc < 0) {
        return HAL_ERR_IO; /* err set by handshake_at */
    }
    if (rc > 0) {
        char rates[96] = "";
        size_t off = 0;
        for (int i = 0; i < n_tried && !is_tcp && off < sizeof rates; i++) {
            off += (size_t)snprintf(rates + off, sizeof rates - off, "%s%ld", i ? ", " : " at ", order[i]);
        }
        uint64_t bytes = c->io.bytes_in;
        uint64_t good = c->ps.packets;
        p2os_io_close(&c->io);
        if (bytes == 0) {
            return fail(c, HAL_ERR_IO,
                        "%s: no answer from the robot%s%s (SYNC0 sent %d times%s, %.1f s each): is "
                        "it the right port, is the robot switched on, is the cable connected%s?",
                        c->device, rates, is_tcp ? "" : " baud", c->o.sync_tries,
                        n_tried > 1 ? " per rate" : "", c->o.sync_timeout,
                        is_tcp ? "" : ", is the baud rate right (--baud)");
        }
        if (good == 0) {
            return fail(c, HAL_ERR_IO,
                        "%s: %llu bytes arrived%s%s but not one valid P2OS packet (bad checksums or "
                        "lengths): the wrong baud rate, or no Pioneer on this port",
                        c->device, (unsigned long long)bytes, rates, is_tcp ? "" : " baud");
        }
        return fail(c, HAL_ERR_IO,
                    "%s: the robot answered (%llu packets) but did not complete the SYNC0, SYNC1, "
                    "SYNC2 handshake; switch it off and on, or check that no other program uses it",
                    c->device, (unsigned long long)good);
    }
    snprintf(c->info.device, sizeof c->info.device, "%s", c->device);
    c->info.link = c->io.kind;
    if (choose_params(c) != 0) {
        p2os_io_close(&c->io);
        return HAL_ERR_UNSUPPORTED;
    }
    if (start_server(c) != 0) {
        return HAL_ERR_IO;
    }
    /* Wait for the first SIP; OPEN once more half-way. */
    p2os_odom_reset(&c->odom);
    double t0 = p2os_clock();
    int reopened = 0;
    for (;;) {
        double now = p2os_clock();
        double deadline = t0 + c->o.open_timeout;
        if (!reopened && now >= t0 + c->o.open_timeout / 2) {
            reopened = 1;
            if (start_server(c) != 0) {
                return HAL_ERR_IO;
            }
        }
        double until = reopened ? deadline : t0 + c->o.open_timeout / 2;
        p2os_packet pk;
        int r = recv_packet(c, &pk, until);
        if (r < 0) {
            return HAL_ERR_IO;
        }
        if (r == 1 && p2os_is_sip(pk.type)) {
            take_sip(c, &pk, p2os_clock());
            if (c->stats.sips > 0) {
                break;
            }
        }
        if (r == 0 && reopened && p2os_clock() >= deadline) {
            p2os_io_close(&c->io);
            return fail(c, HAL_ERR_IO,
                        "%s: robot '%s' (%s %s) completed the handshake but sent no information "
                        "packet within %.1f s of OPEN",
                        c->device, c->info.name, c->info.cls, c->info.subclass, c->o.open_timeout);
        }
    }
    c->st = ST_RUNNING;
    c->moving = 0;
    c->motion_sent = 1;
    c->err[0] = '\0';
    return HAL_OK;
}

/* Pack the command for the wire and remember it. */
static void set_command(ctx_t *c, const hal_cmd *cmd)
{
    const hal_robot_desc *d = &c->desc;
    double v = cmd->v, w = cmd->w;
    double half = d->wheel_base / 2.0;
    double vmax = fmin(d->v_max, c->pr->max_vel / 1000.0);
    double wmax = fmin(d->w_max, c->pr->max_rvel * DEG);
    v = fmax(-vmax, fmin(vmax, v));
    w = fmax(-wmax, fmin(wmax, w));
    double peak = fmax(fabs(v - w * half), fabs(v + w * half));
    if (peak > d->wheel_max && peak > 0) {
        v *= d->wheel_max / peak;
        w *= d->wheel_max / peak;
    }
    int32_t vel = p2os_round_sat(v * 1000.0, 32767);
    int32_t rvel = p2os_round_sat(w / DEG, 32767);
    int vl = (int)p2os_round_sat((v - w * half) * 1000.0 / c->pr->vel2_div, 127);
    int vr = (int)p2os_round_sat((v + w * half) * 1000.0 / c->pr->vel2_div, 127);
    if (vel != c->vel_mm || rvel != c->rvel_deg || vl != c->vl_count || vr != c->vr_count) {
        c->motion_sent = 0;
    }
    c->vel_mm = vel;
    c->rvel_deg = rvel;
    c->vl_count = vl;
    c->vr_count = vr;
    c->moving = c->o.use_vel2 ? (vl != 0 || vr != 0) : (vel != 0 || rvel != 0);
}

static void send_motion(ctx_t *c, double now)
{
    int ok;
    if (c->o.use_vel2) {
        ok = send_cmd_int(c, P2OS_VEL2, p2os_vel2_pack(c->vl_count, c->vr_count)) == 0;
    } else {
        ok = send_cmd_int(c, P2OS_VEL, c->vel_mm) == 0 && send_cmd_int(c, P2OS_RVEL, c->rvel_deg) == 0;
    }
    if (ok) {
        c->motion_sent = 1;
        c->last_motion_t = now;
    }
}

static void lose_link(ctx_t *c, double now)
{
    c->st = ST_LOST;
    c->lost_t = now;
    c->stats.link_losses++;
    c->rs_step = 0;
    c->rs_next = now;
    c->rs_syncs = 0;
    c->moving = 0;
    c->vel_mm = c->rvel_deg = 0;
    c->vl_count = c->vr_count = 0;
    c->motion_sent = 1;
    (void)send_cmd(c, P2OS_STOP);
    snprintf(c->err, sizeof c->err, "%s: no information packet for %.1f s; reconnecting",
             c->device, now - c->last_sip_t);
}

/* A packet while reconnecting. */
static void lost_packet(ctx_t *c, const p2os_packet *p, double now)
{
    if (p2os_is_sip(p->type)) {
        take_sip(c, p, now);
        c->st = ST_RUNNING;
        c->stats.reconnects++;
        c->err[0] = '\0';
        return;
    }
    if (c->rs_step <= 2 && p->type == c->rs_step) {
        if (c->rs_step == 2) {
            take_names(c, p);
            c->synced_once = 1;
            /* The robot restarted: its counters start again; go on from the
             * last pose. */
            p2os_odom_reanchor(&c->odom);
            (void)start_server(c);
            c->rs_step = 3;
        } else {
            c->rs_step++;
            (void)send_cmd(c, (uint8_t)c->rs_step);
        }
        c->rs_next = now + c->o.sync_timeout;
        return;
    }
    c->stats.other_packets++;
}

/* Keep-alive and link supervision, called whenever we wait. */
static void service(ctx_t *c, double now)
{
    if (c->st == ST_RUNNING) {
        if (now - c->last_sip_t > c->o.link_timeout) {
            lose_link(c, now);
            return;
        }
        if (!c->motion_sent || (c->moving && now - c->last_motion_t >= c->o.keepalive)) {
            send_motion(c, now);
        } else if (now - c->last_tx_t >= c->o.keepalive) {
            (void)send_cmd(c, P2OS_PULSE);
        }
        return;
    }
    if (c->st != ST_LOST || now < c->rs_next) {
        return;
    }
    if (!p2os_io_is_open(&c->io)) {
        char e[300];
        c->rs_next = now + c->o.sync_timeout;
        if (p2os_io_open(&c->io, c->device, c->info.baud ? c->info.baud : 9600, e, sizeof e) != 0) {
            snprintf(c->err, sizeof c->err, "%s (reconnecting)", e);
            return;
        }
        p2os_io_flush_input(&c->io);
        p2os_parser_clear(&c->ps);
        c->rs_step = 0;
    }
    /* An unanswered step: start again at SYNC0 (to an open robot SYNC0 is
     * a PULSE, so this is harmless). */
    c->rs_step = 0;
    c->rs_syncs++;
    (void)send_cmd(c, P2OS_SYNC0);
    c->rs_next = now + c->o.sync_timeout;
}

/* Take packets and keep the link until `until`, or until a SIP newer than
 * the last returned frame is there when stop_on_sip. */
static void dispatch(ctx_t *c, const p2os_packet *p)
{
    double t = p2os_clock();
    if (c->st == ST_RUNNING) {
        if (p2os_is_sip(p->type)) {
            take_sip(c, p, t);
        } else {
            c->stats.other_packets++;
        }
    } else if (c->st == ST_LOST) {
        lost_packet(c, p, t);
    }
}

static void pump(ctx_t *c, double until, int stop_on_sip)
{
    p2os_packet p;
    for (;;) {
        /* What has arrived first, so a late caller does not take queued
         * SIPs for a silent robot. */
        while (p2os_io_is_open(&c->io) && recv_packet(c, &p, 0.0) == 1) {
            dispatch(c, &p);
        }
        double now = p2os_clock();
        service(c, now);
        if (stop_on_sip && c->st == ST_RUNNING && c->sip_seq != c->returned_seq) {
            return;
        }
        if (now >= until) {
            return;
        }
        /* Wake for the next keep-alive or supervision step. */
        double wake = until;
        if (c->st == ST_RUNNING) {
            wake = fmin(wake, c->last_sip_t + c->o.link_timeout + 1e-3);
            wake = fmin(wake, c->last_tx_t + c->o.keepalive);
            if (c->moving) {
                wake = fmin(wake, c->last_motion_t + c->o.keepalive);
            }
        } else if (c->st == ST_LOST) {
            wake = fmin(wake, c->rs_next);
        }
        if (wake < now) {
            wake = now;
        }
        if (!p2os_io_is_open(&c->io)) {
            p2os_sleep(wake - now);
            continue;
        }
        if (recv_packet(c, &p, wake) == 1) {
            dispatch(c, &p);
        }
    }
}

static int op_read(void *p, hal_frame *out, double timeout)
{
    ctx_t *c = p;
    if (c->st != ST_RUNNING && c->st != ST_LOST) {
        return fail(c, HAL_ERR_STATE, "read: not open");
    }
    double start = p2os_clock();
    double until = timeout < 0 ? start + 1e9 : start + timeout;
    pump(c, until, 1);
    if (c->st != ST_RUNNING || c->sip_seq == c->returned_seq) {
        if (c->st == ST_RUNNING) {
            snprintf(c->err, sizeof c->err, "%s: no information packet for %.1f s", c->device,
                     p2os_clock() - c->last_sip_t);
        }
        return HAL_TIMEOUT;
    }
    hal_frame_clear(out, &c->desc);
    out->t = c->last_sip_t;
    out->seq = c->sip_seq;
    for (int i = 0; i < N_SONAR && i < out->n_ranges; i++) {
        out->range[i] = c->sonar_m[i];
    }
    out->bumpers = c->bumpers;
    out->pose_source = HAL_POSE_ODOMETRY;
    out->x = c->odom.x;
    out->y = c->odom.y;
    out->theta = c->odom.theta;
    /* A simple growth model: 1 cm and 0.5 degrees at the start, then 2 %
     * of the distance travelled in position and 1 degree per metre. */
    double sxy = 0.01 + 0.02 * c->odom.dist;
    double sth = (0.5 + 1.0 * c->odom.dist) * DEG;
    out->pose_cov[0][0] = sxy * sxy;
    out->pose_cov[1][1] = sxy * sxy;
    out->pose_cov[2][2] = sth * sth;
    c->returned_seq = c->sip_seq;
    return HAL_OK;
}

static int op_stop(void *p)
{
    ctx_t *c = p;
    c->moving = 0;
    c->vel_mm = c->rvel_deg = 0;
    c->vl_count = c->vr_count = 0;
    c->motion_sent = 1;
    if ((c->st == ST_RUNNING || c->st == ST_LOST) && p2os_io_is_open(&c->io)) {
        double now = p2os_clock();
        if (send_cmd(c, P2OS_STOP) == 0) {
            c->last_motion_t = now;
        }
    }
    return HAL_OK;
}

static int op_write(void *p, const hal_cmd *cmd)
{
    ctx_t *c = p;
    if (c->st != ST_RUNNING && c->st != ST_LOST) {
        return fail(c, HAL_ERR_STATE, "write: not open");
    }
    if (!isfinite(cmd->v) || !isfinite(cmd->w)) {
        op_stop(c);
        return fail(c, HAL_ERR_ARG, "write: a non-finite command (robot stopped)");
    }
    if (c->st != ST_RUNNING) {
        return HAL_OK; /* link lost: no motion is sent */
    }
    set_command(c, cmd);
    double now = p2os_clock();
    if (!c->motion_sent || (c->moving && now - c->last_motion_t >= c->o.keepalive)) {
        send_motion(c, now);
    }
    return HAL_OK;
}

static void op_close(void *p)
{
    ctx_t *c = p;
    if (c == NULL) {
        return;
    }
    if (p2os_io_is_open(&c->io) && c->synced_once) {
        (void)send_cmd(c, P2OS_STOP);
        (void)send_cmd_int(c, P2OS_CLOSE, 1);
    }
    p2os_io_close(&c->io);
    c->st = ST_CLOSED;
    free(c);
}

static int op_describe(void *p, hal_robot_desc *out)
{
    ctx_t *c = p;
    if (c->st != ST_RUNNING && c->st != ST_LOST) {
        return fail(c, HAL_ERR_STATE, "describe: not open");
    }
    *out = c->desc;
    return HAL_OK;
}

static double op_now(void *p)
{
    (void)p;
    return p2os_clock();
}

static int op_sleep_until(void *p, double t)
{
    ctx_t *c = p;
    if (c->st == ST_RUNNING || c->st == ST_LOST) {
        pump(c, t, 0);
    } else {
        p2os_sleep(t - p2os_clock());
    }
    return HAL_OK;
}

static const char *op_error(void *p)
{
    return ((ctx_t *)p)->err;
}

const hal_ops hal_p2os_ops = {
    .name = "p2os",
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

int hal_p2os_init(hal_t *h, const char *device, const hal_p2os_opts *o, char *err, size_t errlen)
{
    if (h == NULL) {
        return HAL_ERR_ARG;
    }
    h->ops = NULL;
    h->ctx = NULL;
    hal_p2os_opts opt = o ? *o : hal_p2os_default_opts();
    const char *why = NULL;
    if (device == NULL || device[0] == '\0') {
        why = "no device: expected a serial port such as /dev/ttyUSB0, or tcp:HOST:PORT";
    } else if (strlen(device) >= 256) {
        why = "the device name is longer than 255 characters";
    } else if (opt.baud != 0 && !p2os_baud_ok(opt.baud)) {
        why = "baud rate not supported; expected 9600, 19200, 38400, 57600 or 115200";
    } else if (!(opt.sync_timeout > 0 && opt.sync_timeout <= 60) || opt.sync_tries < 1 ||
               opt.sync_tries > 100 || !(opt.open_timeout > 0 && opt.open_timeout <= 60) ||
               !(opt.link_timeout > 0 && opt.link_timeout <= 60) ||
               !(opt.keepalive > 0 && opt.keepalive <= 1.9)) {
        why = "timeouts out of range (keep-alive must stay under the robot's 2 s watchdog)";
    }
    if (why) {
        if (err && errlen) {
            snprintf(err, errlen, "%s", why);
        }
        return HAL_ERR_ARG;
    }
    const p2os_params *forced = NULL;
    if (opt.subclass != NULL) {
        forced = p2os_params_for(opt.subclass);
        if (forced == NULL) {
            char known[400];
            if (err && errlen) {
                snprintf(err, errlen, "subclass '%s' is not known; expected one of %s",
                         opt.subclass, p2os_params_names(known, sizeof known));
            }
            return HAL_ERR_ARG;
        }
    }
    ctx_t *c = calloc(1, sizeof *c);
    if (c == NULL) {
        if (err && errlen) {
            snprintf(err, errlen, "out of memory");
        }
        return HAL_ERR_IO;
    }
    c->o = opt;
    c->o.subclass = NULL; /* not kept: the caller's string may go away */
    c->forced = forced;
    if (c->o.baud == 0) {
        c->o.baud = 9600;
    }
    snprintf(c->device, sizeof c->device, "%s", device);
    p2os_io_init(&c->io);
    p2os_parser_init(&c->ps);
    c->st = ST_INIT;
    c->pr = p2os_params_p2dx();
    c->desc = hal_robot_pioneer2dx();
    for (int i = 0; i < N_SONAR; i++) {
        c->sonar_m[i] = HAL_NO_ECHO;
        c->sonar_t[i] = -1.0;
    }
    p2os_odom_reset(&c->odom);
    h->ops = &hal_p2os_ops;
    h->ctx = c;
    return HAL_OK;
}

static ctx_t *ctx_of(hal_t *h)
{
    return (h && h->ops == &hal_p2os_ops) ? (ctx_t *)h->ctx : NULL;
}

int hal_p2os_get_info(hal_t *h, hal_p2os_info *out)
{
    ctx_t *c = ctx_of(h);
    if (c == NULL || out == NULL) {
        return HAL_ERR_ARG;
    }
    if (c->st != ST_RUNNING && c->st != ST_LOST) {
        return HAL_ERR_STATE;
    }
    *out = c->info;
    return HAL_OK;
}

int hal_p2os_get_stats(hal_t *h, hal_p2os_stats *out)
{
    ctx_t *c = ctx_of(h);
    if (c == NULL || out == NULL) {
        return HAL_ERR_ARG;
    }
    *out = c->stats;
    out->bytes_in = c->io.bytes_in;
    out->bytes_out = c->io.bytes_out;
    out->bad_packets = c->ps.bad_checksum + c->ps.bad_count;
    out->skipped_bytes = c->ps.skipped;
    return HAL_OK;
}

int hal_p2os_sonar(hal_t *h, int i, double *range, double *t)
{
    ctx_t *c = ctx_of(h);
    if (c == NULL || i < 0 || i >= N_SONAR) {
        return HAL_ERR_ARG;
    }
    if (range) {
        *range = c->sonar_m[i];
    }
    if (t) {
        *t = c->sonar_t[i];
    }
    return HAL_OK;
}
