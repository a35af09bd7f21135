/* p2os_eng_open.c: the P2OS connection as a state machine (p2os_engine.h):
 * the open (rates, handshake, reopening), queues, the ops' shared helpers
 * and SIPs. The running link is p2os_eng_run.c, which calls down into
 * this file; p2os_eng_input.c passes input, time and failures to the
 * handler of the state the engine is in, in either file. */
#include "hal/p2os/p2os_engine.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_eng_i.h"
#include "host/io/hio_serial.h"
#include "hal/hal_robot.h"

p2os_eng_opts p2os_eng_defaults(void)
{
    p2os_eng_opts o;
    memset(&o, 0, sizeof o);
    o.baud = 9600;
    o.autobaud = 1;
    o.sync_timeout = 0.5;
    o.sync_tries = 3;
    o.open_timeout = 2.0;
    o.link_timeout = 0.5;
    o.keepalive = 0.5;
    return o;
}

const char *p2os_eng_opts_check(const p2os_eng_opts *o)
{
    if (o->baud != 0 && !p2os_baud_ok(o->baud)) {
        return "baud rate not supported; expected 9600, 19200, 38400, 57600 or 115200";
    }
    if (!(o->sync_timeout > 0 && o->sync_timeout <= 60) || o->sync_tries < 1 ||
        o->sync_tries > 100 || !(o->open_timeout > 0 && o->open_timeout <= 60) ||
        !(o->link_timeout > 0 && o->link_timeout <= 60) ||
        !(o->keepalive > 0 && o->keepalive <= 1.9)) {
        return "timeouts out of range (keep-alive must stay under the robot's 2 s watchdog)";
    }
    return NULL;
}

const long p2os_bauds[] = {9600, 19200, 38400, 57600, 115200, 0};

int p2os_baud_ok(long baud)
{
    for (int i = 0; p2os_bauds[i] != 0; i++) {
        if (p2os_bauds[i] == baud) {
            return 1;
        }
    }
    return 0;
}

const char *p2os_link_name(p2os_link_kind k)
{
    switch (k) {
    case P2OS_LINK_PTY: return "pseudo-terminal";
    case P2OS_LINK_TCP: return "TCP";
    case P2OS_LINK_SERIAL: break;
    }
    return "serial port";
}

void eng_fail(p2os_engine *e, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->err, sizeof e->err, fmt, ap);
    va_end(ap);
}

/* ---- queues ---- */

static p2os_op *op_push(p2os_engine *e, p2os_op_kind kind)
{
    if (e->opn >= P2OS_ENG_OPQ) {
        e->n_op_overflow++; /* the driver is not taking them: cannot happen in one thread */
        return NULL;
    }
    p2os_op *op = &e->opq[(e->oph + e->opn) % P2OS_ENG_OPQ];
    e->opn++;
    memset(op, 0, sizeof *op);
    op->kind = kind;
    return op;
}

int p2os_eng_next(p2os_engine *e, p2os_op *op)
{
    if (e->opn == 0) {
        return 0;
    }
    *op = e->opq[e->oph];
    e->oph = (e->oph + 1) % P2OS_ENG_OPQ;
    e->opn--;
    return 1;
}

void eng_event(p2os_engine *e, p2os_event ev)
{
    if (e->evn >= P2OS_ENG_EVQ) {
        e->evh = (e->evh + 1) % P2OS_ENG_EVQ; /* keep the newest */
        e->evn--;
    }
    e->evq[(e->evh + e->evn) % P2OS_ENG_EVQ] = ev;
    e->evn++;
}

int p2os_eng_event(p2os_engine *e, p2os_event *ev)
{
    if (e->evn == 0) {
        return 0;
    }
    *ev = e->evq[e->evh];
    e->evh = (e->evh + 1) % P2OS_ENG_EVQ;
    e->evn--;
    return 1;
}

/* A command packet for the wire; 0, or -1 when the link is not open. */
static int send_packet(p2os_engine *e, const uint8_t *b, int n, double now)
{
    if (n <= 0 || !e->link_open) {
        return -1;
    }
    p2os_op *op = op_push(e, P2OS_OP_SEND);
    if (op == NULL) {
        return -1;
    }
    memcpy(op->bytes, b, (size_t)n);
    op->n = (size_t)n;
    e->stats.commands++;
    e->stats.bytes_out += (uint64_t)n;
    e->last_tx_t = now;
    return 0;
}

int eng_cmd(p2os_engine *e, uint8_t cmd, double now)
{
    uint8_t b[P2OS_PACKET_MAX];
    return send_packet(e, b, p2os_cmd(cmd, b, sizeof b), now);
}

int eng_cmd_int(p2os_engine *e, uint8_t cmd, int32_t v, double now)
{
    uint8_t b[P2OS_PACKET_MAX];
    return send_packet(e, b, p2os_cmd_int(cmd, v, b, sizeof b), now);
}

void eng_ask(p2os_engine *e, p2os_op_kind kind, long baud)
{
    p2os_op *op = op_push(e, kind);
    if (op != NULL) {
        op->baud = baud;
    }
    e->pending = (int)kind;
}

/* Ask for the link to be opened (P2OS_OP_OPEN) or set up (P2OS_OP_RATE)
 * while opening. */
void eng_ask_link(p2os_engine *e, p2os_op_kind kind, long baud)
{
    eng_ask(e, kind, baud);
    e->st = P2OS_ST_LINKING;
}

void eng_close_link(p2os_engine *e)
{
    if (e->link_open) {
        (void)op_push(e, P2OS_OP_CLOSE);
    }
    e->link_open = 0;
    p2os_parser_clear(&e->ps);
}

/* ---- init ---- */

void p2os_eng_init(p2os_engine *e, const p2os_eng_opts *o, const p2os_params *forced,
                   const char *device)
{
    memset(e, 0, sizeof *e);
    e->o = o ? *o : p2os_eng_defaults();
    e->o.subclass = NULL; /* not kept: the caller's string may go away */
    if (e->o.baud == 0) {
        e->o.baud = 9600;
    }
    e->forced = forced;
    snprintf(e->device, sizeof e->device, "%s", device ? device : "");
    p2os_parser_init(&e->ps);
    e->st = P2OS_ST_INIT;
    e->pr = p2os_params_p2dx();
    e->desc = hal_robot_pioneer2dx();
    for (int i = 0; i < P2OS_N_SONAR; i++) {
        e->sonar_m[i] = HAL_NO_ECHO;
        e->sonar_t[i] = -1.0;
    }
    p2os_odom_reset(&e->odom);
    e->result = HAL_OK;
}

int p2os_eng_result(const p2os_engine *e)
{
    return e->result;
}

int p2os_eng_connected(const p2os_engine *e)
{
    return e->st == P2OS_ST_RUNNING || e->st == P2OS_ST_LOST;
}

/* ---- opening ---- */

void eng_open_failed(p2os_engine *e, int rc)
{
    eng_close_link(e);
    e->result = rc;
    e->st = P2OS_ST_INIT;
    e->pending = 0;
    eng_event(e, P2OS_EV_OPEN_FAILED);
}

void p2os_eng_open(p2os_engine *e, double now)
{
    (void)now;
    if (p2os_eng_connected(e)) {
        return;
    }
    e->open_failures = 0;
    e->n_order = 0;
    e->rate_k = 0;
    e->n_tried = 0;
    e->result = HAL_OK;
    e->err[0] = '\0';
    eng_ask_link(e, P2OS_OP_OPEN, e->o.baud);
}

/* SYNC<step> and its deadline. */
static void send_sync(p2os_engine *e, double now)
{
    e->rounds++;
    if (eng_cmd(e, (uint8_t)e->step, now) != 0) {
        return;
    }
    e->deadline = now + e->o.sync_timeout;
}

static void start_handshake(p2os_engine *e, double now)
{
    p2os_parser_clear(&e->ps);
    e->st = P2OS_ST_SYNC;
    e->step = 0;
    e->unanswered = 0;
    e->rounds = 0;
    send_sync(e, now);
}

/* The next rate of the search: set it up (the first too: it drops what
 * the line held), or give up with what was seen. */
static void next_rate(p2os_engine *e, double now);

/*
 * Links that fail while open connects (a TCP server that resets the
 * connection it has just accepted, as MobileSim may; a serial adapter that
 * hangs up) are retried the way an unanswered SYNC is: after sync_timeout,
 * sync_tries failures in all for the whole open.
 */
void eng_link_failed_opening(p2os_engine *e, double now, const char *why)
{
    eng_close_link(e);
    if (++e->open_failures >= e->o.sync_tries) {
        char w[P2OS_ENG_ERR];
        snprintf(w, sizeof w, "%s", why);
        eng_fail(e, "%.400s (the link failed %d times while connecting)", w, e->open_failures);
        eng_open_failed(e, HAL_ERR_IO);
        return;
    }
    e->stats.open_retries++;
    snprintf(e->err, sizeof e->err, "%s", why);
    e->st = P2OS_ST_LINKING;
    e->pending = 0;
    e->reopen = 1;
    e->deadline = now + e->o.sync_timeout;
}

void eng_open_linked(p2os_engine *e, double now, int was, int ok, p2os_link_kind kind,
                     int transient, const char *why)
{
    if (!ok) {
        if (was == P2OS_OP_OPEN && transient) {
            eng_link_failed_opening(e, now, why);
        } else {
            eng_fail(e, "%s", why);
            if (was == P2OS_OP_RATE) {
                eng_close_link(e);
            }
            e->link_open = 0;
            eng_open_failed(e, HAL_ERR_IO);
        }
        return;
    }
    if (was == P2OS_OP_OPEN) {
        e->link_open = 1;
        e->info.link = kind;
        e->stats.bytes_in = 0;
        e->stats.bytes_out = 0;
        if (e->n_order == 0) {
            /* The first link: the rates to try follow from what it is. */
            int search = kind != P2OS_LINK_TCP && e->o.autobaud;
            e->n_order = hio_autobaud_order(e->o.baud, search ? p2os_bauds : NULL, e->order, 8);
            next_rate(e, now);
            return;
        }
        /* Reopened during a rate's handshake: start it again. */
        eng_ask_link(e, P2OS_OP_RATE, 0);
        return;
    }
    /* P2OS_OP_RATE done: the handshake at this rate. */
    start_handshake(e, now);
}

static void give_up(p2os_engine *e);

static void next_rate(p2os_engine *e, double now)
{
    (void)now;
    if (e->rate_k >= e->n_order) {
        give_up(e);
        return;
    }
    long baud = e->order[e->rate_k++];
    e->n_tried++;
    eng_ask_link(e, P2OS_OP_RATE, e->info.link == P2OS_LINK_TCP ? 0 : baud);
}

/* Every rate tried: say what was seen. */
static void give_up(p2os_engine *e)
{
    const int is_tcp = e->info.link == P2OS_LINK_TCP;
    char rates[96] = "";
    size_t off = 0;
    for (int i = 0; i < e->n_tried && !is_tcp && off < sizeof rates; i++) {
        off += (size_t)snprintf(rates + off, sizeof rates - off, "%s%ld", i ? ", " : " at ",
                                e->order[i]);
    }
    uint64_t bytes = e->stats.bytes_in;
    uint64_t good = e->ps.packets;
    if (bytes == 0) {
        eng_fail(e,
                 "%s: no answer from the robot%s%s (SYNC0 sent %d times%s, %.1f s each): is "
                 "it the right port, is the robot switched on, is the cable connected%s?",
                 e->device, rates, is_tcp ? "" : " baud", e->o.sync_tries,
                 e->n_tried > 1 ? " per rate" : "", e->o.sync_timeout,
                 is_tcp ? "" : ", is the baud rate right (--baud)");
    } else if (good == 0) {
        eng_fail(e,
                 "%s: %llu bytes arrived%s%s but not one valid P2OS packet (bad checksums or "
                 "lengths): the wrong baud rate, or no Pioneer on this port",
                 e->device, (unsigned long long)bytes, rates, is_tcp ? "" : " baud");
    } else {
        eng_fail(e,
                 "%s: the robot answered (%llu packets) but did not complete the SYNC0, SYNC1, "
                 "SYNC2 handshake; switch it off and on, or check that no other program uses it",
                 e->device, (unsigned long long)good);
    }
    eng_open_failed(e, HAL_ERR_IO);
}

/* The SYNC2 answer: name, class, subclass, each NUL-terminated. */
void eng_take_names(p2os_engine *e, const p2os_packet *p)
{
    char *dst[3] = {e->info.name, e->info.cls, e->info.subclass};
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
    if (e->info.name[0] != '\0') {
        snprintf(e->desc.name, HAL_NAME_MAX, "%s", e->info.name);
    }
    e->synced_once = 1;
}

/* The description: a Pioneer 2DX's, with the model's front sonar ring. */
static void describe_model(p2os_engine *e)
{
    e->desc = hal_robot_pioneer2dx();
    if (e->info.name[0] != '\0') {
        snprintf(e->desc.name, HAL_NAME_MAX, "%s", e->info.name);
    }
    for (int i = 0; i < P2OS_N_SONAR; i++) {
        hal_sensor_desc *d = &e->desc.sensor[i];
        d->x = (*e->pr->sonar)[i][0] / 1000.0;
        d->y = (*e->pr->sonar)[i][1] / 1000.0;
        d->heading = (*e->pr->sonar)[i][2] * (M_PI / 180.0);
    }
}

/* The factors for the subclass the robot named (or the subclass option's).
 * 0, or -1 when the robot's subclass is unknown: guessed factors put the
 * robot into walls (a p3dx-sh read with p2dx factors sees walls 3.7 times
 * nearer than they are and under-reads its odometry by 16 %). */
static int choose_params(p2os_engine *e)
{
    const p2os_params *pr = p2os_params_for(e->info.subclass);
    e->info.known_subclass = pr != NULL;
    e->info.subclass_override = e->forced != NULL;
    if (e->forced != NULL) {
        pr = e->forced;
    }
    if (pr == NULL) {
        char known[400];
        eng_fail(e,
                 "%s: robot '%s' (%s) says it is of subclass '%s', whose conversion factors "
                 "are not known (known: %s); if it is one of those, name it with --subclass "
                 "NAME (docs/p2os.md)",
                 e->device, e->info.name, e->info.cls, e->info.subclass,
                 p2os_params_names(known, sizeof known));
        return -1;
    }
    e->pr = pr;
    e->info.params = pr;
    describe_model(e);
    return 0;
}

/* OPEN, ENABLE 1, SONAR 1. */
int eng_start_server(p2os_engine *e, double now)
{
    return (eng_cmd(e, P2OS_OPEN, now) == 0 && eng_cmd_int(e, P2OS_ENABLE, 1, now) == 0 &&
            eng_cmd_int(e, P2OS_SONAR, 1, now) == 0)
               ? 0
               : -1;
}

/* The handshake completed at this rate. */
static void synced(p2os_engine *e, const p2os_packet *p, double now)
{
    eng_take_names(e, p);
    e->info.baud = e->info.link == P2OS_LINK_TCP ? 0 : e->order[e->rate_k - 1];
    snprintf(e->info.device, sizeof e->info.device, "%s", e->device);
    if (choose_params(e) != 0) {
        eng_open_failed(e, HAL_ERR_UNSUPPORTED);
        return;
    }
    (void)eng_start_server(e, now);
    p2os_odom_reset(&e->odom);
    e->st = P2OS_ST_WAIT_SIP;
    e->t_open = now;
    e->reopened = 0;
}

/* A packet during the handshake. */
void eng_sync_packet(p2os_engine *e, const p2os_packet *p, double now)
{
    if (e->step >= 0 && p->type == e->step) {
        if (e->step == 2) {
            synced(e, p, now);
            return;
        }
        e->step++;
        if (e->unanswered < e->o.sync_tries && e->rounds < 6 * e->o.sync_tries + 6) {
            send_sync(e, now);
        } else {
            next_rate(e, now);
        }
        return;
    }
    if (p2os_is_sip(p->type)) {
        /* Still open from an earlier connection: close it first, then wait
         * out this SYNC's time before starting again. */
        (void)eng_cmd_int(e, P2OS_CLOSE, 1, now);
        e->step = -1;
    }
}

/* A SYNC's time ran out. */
void eng_sync_deadline(p2os_engine *e, double now)
{
    if (e->step < 0) {
        e->step = 0;
    } else {
        e->unanswered++;
        e->step = 0;
    }
    if (e->unanswered < e->o.sync_tries && e->rounds < 6 * e->o.sync_tries + 6) {
        send_sync(e, now);
    } else {
        next_rate(e, now);
    }
}

/* A packet while waiting for the first SIP. */
void eng_wait_sip_packet(p2os_engine *e, const p2os_packet *p, double now)
{
    if (!p2os_is_sip(p->type)) {
        return;
    }
    eng_take_sip(e, p, now);
    if (e->stats.sips > 0) {
        e->st = P2OS_ST_RUNNING;
        e->moving = 0;
        e->motion_sent = 1;
        e->err[0] = '\0';
        eng_event(e, P2OS_EV_CONNECTED);
    }
}

void eng_wait_sip_poll(p2os_engine *e, double now)
{
    if (!e->reopened && now >= e->t_open + e->o.open_timeout / 2) {
        e->reopened = 1;
        (void)eng_start_server(e, now);
        return;
    }
    if (e->reopened && now >= e->t_open + e->o.open_timeout) {
        eng_fail(e,
                 "%s: robot '%s' (%s %s) completed the handshake but sent no information "
                 "packet within %.1f s of OPEN",
                 e->device, e->info.name, e->info.cls, e->info.subclass, e->o.open_timeout);
        eng_open_failed(e, HAL_ERR_IO);
    }
}

/* ---- a SIP, in any state that takes one ---- */

void eng_take_sip(p2os_engine *e, const p2os_packet *p, double now)
{
    p2os_sip s;
    if (p2os_sip_parse(p, &s) != 0) {
        e->stats.bad_sips++;
        return;
    }
    p2os_odom_update(&e->odom, e->pr, &s);
    for (int i = 0; i < s.n_sonar; i++) {
        int k = s.sonar_num[i];
        if (k >= P2OS_N_SONAR) {
            continue; /* the rear ring: not in the description */
        }
        double mm = (double)s.sonar_range[i] * e->pr->range_conv;
        const hal_sensor_desc *d = &e->desc.sensor[k];
        double m = mm / 1000.0;
        if (mm >= P2OS_NO_ECHO_MM || m >= d->range_max) {
            m = HAL_NO_ECHO;
        } else if (m < d->range_min) {
            m = d->range_min;
        }
        e->sonar_m[k] = m;
        e->sonar_t[k] = now;
    }
    e->bumpers = (p2os_sip_front_bumpers(&s) ? 1u : 0u) | (p2os_sip_rear_bumpers(&s) ? 2u : 0u);
    e->stats.motors_on = p2os_sip_motors_on(&s);
    e->stats.sonars_on = p2os_sip_sonars_on(&s) != 0;
    e->stats.battery_v = s.battery * 0.1;
    e->stats.sips++;
    e->sip_seq++;
    e->last_sip_t = now;
}
