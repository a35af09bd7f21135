/*
 * test_p2os_engine: the P2OS protocol engine on a fake clock, without a
 * pty or a thread. The test is the driver: it carries out the engine's
 * ops (a fake link that opens, fails or resets as each case wants) and
 * plays the robot (answers to SYNCs, SIPs every 0.1 s once OPEN came).
 * Each case checks what a robot would see on its wire and what the HAL
 * would see (events, frames, results, messages).
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_engine.h"

#define MAX_SENT 4096

typedef struct {
    p2os_engine e;
    double now;
    /* the link */
    p2os_link_kind kind;
    int open_fail;       /* OPEN fails this many more times */
    int open_transient;  /* ... as a reset (transient) rather than refused */
    int opens, closes;
    long rates[16];      /* the rates RATE set, in order */
    int n_rates;
    long baud;           /* the line's rate now */
    /* the robot */
    int alive;           /* answers at all */
    long robot_baud;     /* answers only at this rate (0: any) */
    int garbage;         /* answers every packet with bytes that are no packet */
    int still_open;      /* sends SIPs before any handshake */
    int sync_step;       /* 0..3 */
    int server_open;
    double next_sip;
    const char *subclass;
    uint16_t sonar3;     /* sonar 3's range, robot units */
    uint16_t x;          /* the X counter */
    /* what was sent */
    uint8_t cmds[MAX_SENT];
    int32_t args[MAX_SENT];
    int has_arg[MAX_SENT];
    double at[MAX_SENT];
    int n_cmds;
    /* what the engine said */
    int events[16];
    int n_events;
} rig_t;

static void rig_init(rig_t *r, const p2os_eng_opts *o)
{
    memset(r, 0, sizeof *r);
    p2os_eng_init(&r->e, o, NULL, "/dev/fake");
    r->now = 100.0;
    r->kind = P2OS_LINK_SERIAL;
    r->alive = 1;
    r->subclass = "p2dx";
    r->sonar3 = 3731; /* 1.0 m at p2dx's 0.268 mm per unit */
    r->x = 1000;
}

static void robot_send(rig_t *r, uint8_t type, const uint8_t *data, size_t len)
{
    uint8_t b[P2OS_PACKET_MAX];
    int n = p2os_frame(type, data, len, b, sizeof b);
    assert_true(n > 0);
    p2os_eng_rx(&r->e, b, (size_t)n, r->now);
}

static void robot_sip(rig_t *r)
{
    p2os_sip s;
    memset(&s, 0, sizeof s);
    s.type = P2OS_PKT_SIP_MOVING;
    s.x = r->x;
    s.y = 2000;
    s.battery = 130;
    s.flags = 0x1F;
    s.n_sonar = 8;
    for (int i = 0; i < 8; i++) {
        s.sonar_num[i] = (uint8_t)i;
        s.sonar_range[i] = i == 3 ? (uint16_t)r->sonar3 : 20000; /* 5.4 m: no echo */
    }
    p2os_packet p;
    assert_int_equal(p2os_sip_encode(&s, &p), 0);
    robot_send(r, p.type, p.data, p.len);
}

/* The robot's answer to one command packet. */
static void robot_take(rig_t *r, const uint8_t *b, size_t n)
{
    p2os_packet p;
    assert_int_equal(p2os_packet_decode(b, n, &p), P2OS_DEC_OK);
    p2os_command c;
    assert_int_equal(p2os_command_parse(&p, &c), 0);
    assert_true(r->n_cmds < MAX_SENT);
    r->cmds[r->n_cmds] = c.cmd;
    r->args[r->n_cmds] = c.kind == P2OS_ARGS_INT ? c.ival : 0;
    r->has_arg[r->n_cmds] = c.kind == P2OS_ARGS_INT;
    r->at[r->n_cmds] = r->now;
    r->n_cmds++;
    if (!r->alive || (r->robot_baud && r->kind != P2OS_LINK_TCP && r->baud != r->robot_baud)) {
        return;
    }
    if (r->garbage) {
        static const uint8_t junk[] = {0xFA, 0x13, 0x37, 0x00, 0xFB, 0xFA};
        p2os_eng_rx(&r->e, junk, sizeof junk, r->now);
        return;
    }
    if (r->server_open) {
        if (c.cmd == P2OS_CLOSE) {
            r->server_open = 0;
            r->sync_step = 0;
        }
        return;
    }
    if (c.cmd <= P2OS_SYNC2 && r->sync_step < 3) {
        if (c.cmd != r->sync_step) {
            r->sync_step = 0; /* out of order: start again */
            if (c.cmd != 0) {
                return;
            }
        }
        if (c.cmd == P2OS_SYNC2) {
            char names[96];
            int k = snprintf(names, sizeof names, "r1%cPioneer%c%s", 0, 0, r->subclass);
            robot_send(r, P2OS_SYNC2, (const uint8_t *)names, (size_t)k + 1);
        } else {
            robot_send(r, c.cmd, NULL, 0);
        }
        r->sync_step = c.cmd + 1;
        return;
    }
    if (r->sync_step == 3 && c.cmd == P2OS_OPEN) {
        r->server_open = 1;
        r->next_sip = r->now;
    }
}

/* Carry out the engine's ops: the fake link and the robot behind it. */
static void drive_ops(rig_t *r)
{
    p2os_op op;
    while (p2os_eng_next(&r->e, &op)) {
        switch (op.kind) {
        case P2OS_OP_SEND: robot_take(r, op.bytes, op.n); break;
        case P2OS_OP_OPEN:
            r->opens++;
            if (r->open_fail > 0) {
                r->open_fail--;
                p2os_eng_linked(&r->e, r->now, 0, r->kind, r->open_transient,
                                r->open_transient ? "tcp:x:1: cannot connect: Connection reset by peer"
                                                  : "/dev/fake: cannot open: No such file");
                break;
            }
            r->baud = op.baud;
            r->sync_step = r->still_open ? 3 : 0;
            r->server_open = r->still_open;
            r->next_sip = r->now;
            p2os_eng_linked(&r->e, r->now, 1, r->kind, 0, "");
            break;
        case P2OS_OP_RATE:
            if (op.baud > 0) {
                r->baud = op.baud;
                r->rates[r->n_rates++ % 16] = op.baud;
            }
            p2os_eng_linked(&r->e, r->now, 1, r->kind, 0, "");
            break;
        case P2OS_OP_CLOSE: r->closes++; break;
        }
    }
    p2os_event ev;
    while (p2os_eng_event(&r->e, &ev)) {
        r->events[r->n_events++ % 16] = (int)ev;
    }
}

/* Run the fake world for `secs` in steps of 10 ms. */
static void run_for(rig_t *r, double secs)
{
    double end = r->now + secs;
    while (r->now < end) {
        drive_ops(r);
        if (r->server_open && r->alive && r->now >= r->next_sip) {
            robot_sip(r);
            r->next_sip = r->now + 0.1;
        }
        p2os_eng_poll(&r->e, r->now);
        drive_ops(r);
        r->now += 0.01;
    }
}

static int count_cmd(const rig_t *r, uint8_t cmd, int from)
{
    int n = 0;
    for (int i = from; i < r->n_cmds; i++) {
        n += r->cmds[i] == cmd;
    }
    return n;
}

static int has_event(const rig_t *r, p2os_event ev)
{
    for (int i = 0; i < r->n_events && i < 16; i++) {
        if (r->events[i] == (int)ev) {
            return 1;
        }
    }
    return 0;
}

static void connect(rig_t *r)
{
    p2os_eng_open(&r->e, r->now);
    run_for(r, 1.0);
    assert_true(p2os_eng_connected(&r->e));
    assert_int_equal(p2os_eng_result(&r->e), HAL_OK);
}

/* SYNC0, SYNC1, SYNC2 in order, then OPEN, ENABLE 1, SONAR 1; the first
 * SIP ends the open; a frame per SIP with the sonars in metres. */
static void test_handshake_and_frames(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    connect(&r);
    assert_true(r.n_cmds >= 6);
    const uint8_t want[6] = {P2OS_SYNC0, P2OS_SYNC1, P2OS_SYNC2, P2OS_OPEN, P2OS_ENABLE, P2OS_SONAR};
    for (int i = 0; i < 6; i++) {
        assert_int_equal(r.cmds[i], want[i]);
    }
    assert_int_equal(r.args[4], 1);
    assert_int_equal(r.args[5], 1);
    assert_true(has_event(&r, P2OS_EV_CONNECTED));
    assert_string_equal(r.e.info.name, "r1");
    assert_string_equal(r.e.info.cls, "Pioneer");
    assert_string_equal(r.e.info.subclass, "p2dx");
    assert_int_equal(r.e.info.baud, 9600);
    assert_int_equal(r.n_rates, 1); /* the first rate set, no search */
    hal_frame f;
    assert_int_equal(p2os_eng_take_frame(&r.e, &f), 1);
    assert_int_equal(p2os_eng_take_frame(&r.e, &f), 0); /* nothing newer yet */
    run_for(&r, 0.15);
    assert_int_equal(p2os_eng_take_frame(&r.e, &f), 1);
    assert_true(fabs(f.range[3] - 1.0) < 0.01);
    assert_true(f.range[0] == HAL_NO_ECHO);
    assert_int_equal(f.pose_source, HAL_POSE_ODOMETRY);
    assert_true(r.e.stats.sips >= 2);
}

/* Idle: a PULSE every keepalive; moving: the velocity again every
 * keepalive, and at once when it changes; VEL2 when asked. */
static void test_keepalive_and_motion(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    connect(&r);
    int from = r.n_cmds;
    run_for(&r, 2.0);
    int pulses = count_cmd(&r, P2OS_PULSE, from);
    assert_true(pulses >= 3 && pulses <= 5);
    assert_int_equal(count_cmd(&r, P2OS_VEL, from), 0);
    from = r.n_cmds;
    hal_cmd c = {0.2, 0.1};
    assert_int_equal(p2os_eng_cmd(&r.e, &c, r.now), HAL_OK);
    drive_ops(&r);
    assert_int_equal(count_cmd(&r, P2OS_VEL, from), 1);
    assert_int_equal(r.args[r.n_cmds - 2], 200);
    assert_int_equal(r.args[r.n_cmds - 1], 6); /* 0.1 rad/s in deg/s */
    assert_int_equal(p2os_eng_cmd(&r.e, &c, r.now), HAL_OK); /* unchanged: not sent again */
    drive_ops(&r);
    assert_int_equal(count_cmd(&r, P2OS_VEL, from), 1);
    run_for(&r, 2.0);
    int vels = count_cmd(&r, P2OS_VEL, from);
    assert_true(vels >= 4 && vels <= 6);
    assert_int_equal(count_cmd(&r, P2OS_PULSE, from), 0);
    p2os_eng_stop(&r.e, r.now);
    drive_ops(&r);
    assert_int_equal(r.cmds[r.n_cmds - 1], P2OS_STOP);

    p2os_eng_opts o = p2os_eng_defaults();
    o.use_vel2 = 1;
    rig_init(&r, &o);
    connect(&r);
    from = r.n_cmds;
    hal_cmd c2 = {0.2, 0.0};
    assert_int_equal(p2os_eng_cmd(&r.e, &c2, r.now), HAL_OK);
    drive_ops(&r);
    assert_int_equal(count_cmd(&r, P2OS_VEL2, from), 1);
    assert_int_equal(count_cmd(&r, P2OS_VEL, from), 0);
    int32_t packed = r.args[r.n_cmds - 1];
    assert_int_equal((int8_t)(packed >> 8), (int8_t)(packed & 0xFF)); /* straight: wheels equal */
}

/* A non-finite command stops the robot; before connecting: refused. */
static void test_bad_commands(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    hal_cmd c = {0.1, 0.0};
    assert_int_equal(p2os_eng_cmd(&r.e, &c, r.now), HAL_ERR_STATE);
    connect(&r);
    int from = r.n_cmds;
    hal_cmd bad = {NAN, 0.0};
    assert_int_equal(p2os_eng_cmd(&r.e, &bad, r.now), HAL_ERR_ARG);
    drive_ops(&r);
    assert_int_equal(count_cmd(&r, P2OS_STOP, from), 1);
    assert_non_null(strstr(r.e.err, "non-finite"));
}

/* Nothing answers: each rate of the search gets sync_tries SYNC0s, then
 * the open fails saying nothing came. */
static void test_silence_autobaud(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    r.alive = 0;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 10.0);
    assert_false(p2os_eng_connected(&r.e));
    assert_int_equal(p2os_eng_result(&r.e), HAL_ERR_IO);
    assert_true(has_event(&r, P2OS_EV_OPEN_FAILED));
    assert_int_equal(r.n_rates, 5);
    const long want[5] = {9600, 19200, 38400, 57600, 115200};
    for (int i = 0; i < 5; i++) {
        assert_int_equal(r.rates[i], want[i]);
    }
    assert_int_equal(count_cmd(&r, P2OS_SYNC0, 0), 15);
    assert_int_equal(r.n_cmds, 15);
    assert_non_null(strstr(r.e.err, "no answer from the robot at 9600, 19200, 38400, 57600, 115200 baud"));
    assert_int_equal(r.closes, 1);
    /* 3 tries of 0.5 s at each of 5 rates */
    assert_true(fabs(r.at[14] - 100.0 - 7.0) < 0.05);
}

/* The robot at 38400: found by the search, the rate kept. */
static void test_autobaud_finds_rate(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    r.robot_baud = 38400;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 6.0);
    assert_true(p2os_eng_connected(&r.e));
    assert_int_equal(r.e.info.baud, 38400);

    /* Without autobaud the search stops at the first rate. */
    p2os_eng_opts o = p2os_eng_defaults();
    o.autobaud = 0;
    rig_init(&r, &o);
    r.robot_baud = 38400;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 6.0);
    assert_int_equal(p2os_eng_result(&r.e), HAL_ERR_IO);
    assert_int_equal(r.n_rates, 1);
    assert_non_null(strstr(r.e.err, "no answer from the robot at 9600 baud (SYNC0 sent 3 times, 0.5 s each)"));

    /* TCP: no rates at all. */
    rig_init(&r, NULL);
    r.kind = P2OS_LINK_TCP;
    r.alive = 0;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 6.0);
    assert_int_equal(p2os_eng_result(&r.e), HAL_ERR_IO);
    assert_int_equal(r.n_rates, 0);
    assert_non_null(strstr(r.e.err, "no answer from the robot (SYNC0 sent 3 times, 0.5 s each)"));
}

/* Bytes but no packet: the wrong baud rate, says the message. */
static void test_garbage_only(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    r.garbage = 1;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 10.0);
    assert_int_equal(p2os_eng_result(&r.e), HAL_ERR_IO);
    assert_non_null(strstr(r.e.err, "but not one valid P2OS packet"));
}

/* A robot still open from an earlier client sends SIPs: CLOSE, then the
 * handshake again. */
static void test_robot_still_open(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    r.still_open = 1;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 3.0);
    assert_true(p2os_eng_connected(&r.e));
    int first_close = -1, open_at = -1;
    for (int i = 0; i < r.n_cmds; i++) {
        if (r.cmds[i] == P2OS_CLOSE && r.has_arg[i] && r.args[i] == 1 && first_close < 0) {
            first_close = i;
        }
        if (r.cmds[i] == P2OS_OPEN && i > 0 && r.cmds[i - 1] == P2OS_SYNC2) {
            open_at = i;
        }
    }
    assert_true(first_close >= 0 && open_at > first_close);
}

/* The robot names a subclass the table does not know: refused, unless the
 * option names the model. */
static void test_subclass(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    r.subclass = "p9zz";
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 2.0);
    assert_int_equal(p2os_eng_result(&r.e), HAL_ERR_UNSUPPORTED);
    assert_non_null(strstr(r.e.err, "subclass 'p9zz', whose conversion factors are not known"));
    assert_int_equal(r.cmds[r.n_cmds - 1], P2OS_SYNC2); /* no OPEN after it */
    assert_int_equal(r.closes, 1);

    p2os_eng_init(&r.e, NULL, p2os_params_for("p3dx-sh"), "/dev/fake");
    r.n_cmds = 0;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 2.0);
    assert_true(p2os_eng_connected(&r.e));
    assert_true(r.e.info.subclass_override);
    assert_false(r.e.info.known_subclass);
    assert_ptr_equal(r.e.info.params, p2os_params_for("p3dx-sh"));

    rig_init(&r, NULL);
    r.subclass = "p3dx-sh";
    connect(&r);
    assert_true(r.e.info.known_subclass);
    assert_ptr_equal(r.e.pr, p2os_params_for("p3dx-sh"));
    hal_frame f;
    assert_int_equal(p2os_eng_take_frame(&r.e, &f), 1);
    assert_true(fabs(f.range[3] - 3.731) < 0.001); /* MobileSim's factor: 1 mm per unit */
}

/* A server that resets what it accepted: the link is opened again after
 * sync_timeout, sync_tries failed links in all. */
static void test_reset_after_accept(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    r.kind = P2OS_LINK_TCP;
    r.open_fail = 2;
    r.open_transient = 1;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 3.0);
    assert_true(p2os_eng_connected(&r.e));
    assert_int_equal(r.opens, 3);
    assert_int_equal(r.e.stats.open_retries, 2);

    rig_init(&r, NULL);
    r.kind = P2OS_LINK_TCP;
    r.open_fail = 5;
    r.open_transient = 1;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 3.0);
    assert_int_equal(p2os_eng_result(&r.e), HAL_ERR_IO);
    assert_int_equal(r.opens, 3);
    assert_non_null(strstr(r.e.err, "Connection reset by peer (the link failed 3 times while connecting)"));

    /* Refused (not transient): at once. */
    rig_init(&r, NULL);
    r.open_fail = 1;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 1.0);
    assert_int_equal(p2os_eng_result(&r.e), HAL_ERR_IO);
    assert_int_equal(r.opens, 1);
    assert_string_equal(r.e.err, "/dev/fake: cannot open: No such file");

    /* A link that fails during the handshake is reopened the same way. */
    rig_init(&r, NULL);
    r.alive = 0;
    p2os_eng_open(&r.e, r.now);
    run_for(&r, 0.2);
    p2os_eng_link_failed(&r.e, r.now, "/dev/fake: the other end closed the link (hang-up)");
    r.alive = 1;
    run_for(&r, 2.0);
    assert_true(p2os_eng_connected(&r.e));
    assert_int_equal(r.opens, 2);
}

/* No SIP for link_timeout: lost, STOP, no motion while lost, SYNC0 every
 * sync_timeout; SIPs again: back, frames flow. */
static void test_lost_and_back(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    connect(&r);
    hal_cmd c = {0.3, 0.0};
    assert_int_equal(p2os_eng_cmd(&r.e, &c, r.now), HAL_OK);
    run_for(&r, 0.3);
    r.alive = 0;
    int from = r.n_cmds;
    run_for(&r, 0.65);
    assert_true(has_event(&r, P2OS_EV_LOST));
    assert_int_equal(r.e.st, P2OS_ST_LOST);
    assert_int_equal(r.cmds[from + count_cmd(&r, P2OS_VEL, from) * 2], P2OS_STOP);
    assert_non_null(strstr(r.e.err, "no information packet for"));
    hal_frame f;
    while (p2os_eng_take_frame(&r.e, &f)) {
    }
    from = r.n_cmds;
    assert_int_equal(p2os_eng_cmd(&r.e, &c, r.now), HAL_OK);
    run_for(&r, 2.0);
    assert_int_equal(count_cmd(&r, P2OS_VEL, from), 0);
    int syncs = count_cmd(&r, P2OS_SYNC0, from);
    assert_true(syncs >= 3 && syncs <= 5);
    assert_int_equal(p2os_eng_take_frame(&r.e, &f), 0);
    /* The robot answers again (a fresh handshake: it restarted). */
    r.alive = 1;
    r.server_open = 0;
    r.sync_step = 0;
    run_for(&r, 1.5);
    assert_int_equal(r.e.st, P2OS_ST_RUNNING);
    assert_true(has_event(&r, P2OS_EV_BACK));
    assert_int_equal(r.e.stats.link_losses, 1);
    assert_int_equal(r.e.stats.reconnects, 1);
    assert_int_equal(p2os_eng_take_frame(&r.e, &f), 1);
}

/* An I/O error while running: lost at once, the link reopened after
 * sync_timeout, the handshake repeated. */
static void test_link_failure_running(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    connect(&r);
    p2os_eng_link_failed(&r.e, r.now, "/dev/fake: read: Input/output error");
    drive_ops(&r);
    assert_int_equal(r.e.st, P2OS_ST_LOST);
    assert_true(has_event(&r, P2OS_EV_LOST));
    assert_string_equal(r.e.err, "/dev/fake: read: Input/output error");
    int opens = r.opens;
    r.open_fail = 1;
    run_for(&r, 0.55);
    assert_int_equal(r.opens, opens + 1);
    assert_non_null(strstr(r.e.err, "(reconnecting)"));
    run_for(&r, 2.0);
    assert_int_equal(r.opens, opens + 2);
    assert_int_equal(r.e.st, P2OS_ST_RUNNING);
}

/* Close: STOP, CLOSE, then the link is closed; nothing when never synced. */
static void test_close(void **st)
{
    (void)st;
    static rig_t r;
    rig_init(&r, NULL);
    connect(&r);
    int from = r.n_cmds;
    p2os_eng_close(&r.e, r.now);
    drive_ops(&r);
    assert_int_equal(r.n_cmds - from, 2);
    assert_int_equal(r.cmds[from], P2OS_STOP);
    assert_int_equal(r.cmds[from + 1], P2OS_CLOSE);
    assert_int_equal(r.closes, 1);

    rig_init(&r, NULL);
    p2os_eng_close(&r.e, r.now);
    drive_ops(&r);
    assert_int_equal(r.n_cmds, 0);
    assert_int_equal(r.closes, 0);
}

/* The options' limits (keep-alive under the robot's 2 s watchdog). */
static void test_opts(void **st)
{
    (void)st;
    p2os_eng_opts o = p2os_eng_defaults();
    assert_null(p2os_eng_opts_check(&o));
    o.keepalive = 2.0;
    assert_non_null(p2os_eng_opts_check(&o));
    o = p2os_eng_defaults();
    o.baud = 12345;
    assert_non_null(p2os_eng_opts_check(&o));
    o = p2os_eng_defaults();
    o.sync_tries = 0;
    assert_non_null(p2os_eng_opts_check(&o));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_handshake_and_frames),
        cmocka_unit_test(test_keepalive_and_motion),
        cmocka_unit_test(test_bad_commands),
        cmocka_unit_test(test_silence_autobaud),
        cmocka_unit_test(test_autobaud_finds_rate),
        cmocka_unit_test(test_garbage_only),
        cmocka_unit_test(test_robot_still_open),
        cmocka_unit_test(test_subclass),
        cmocka_unit_test(test_reset_after_accept),
        cmocka_unit_test(test_lost_and_back),
        cmocka_unit_test(test_link_failure_running),
        cmocka_unit_test(test_close),
        cmocka_unit_test(test_opts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
