/*
 * p2os_engine.h: the PC's side of the P2OS protocol as a state machine:
 * bytes and the time in; bytes to send, link requests, SIP frames and
 * events out. No I/O, no clock, no threads (the caller passes `now`,
 * seconds on any monotonic clock), so tests drive it on a fake clock;
 * hal_p2os.c wires it to a transport (hal_link.h) and hio_now(). The
 * Labmate's lm_engine.h has the same shape.
 *
 *   p2os_eng_init(&e, &opts, "/dev/ttyS0");
 *   p2os_eng_open(&e, now);
 *   loop: while (p2os_eng_next(&e, &op)) do op (send the bytes; open the
 *             link, set its rate: then p2os_eng_linked);
 *         p2os_eng_rx(&e, bytes, n, now) for what arrived;
 *         p2os_eng_link_failed(&e, now, why) when a read or write failed;
 *         p2os_eng_poll(&e, now) at p2os_eng_wake(&e) at the latest;
 *         p2os_eng_event(&e, &ev): connected, open failed, lost, back;
 *         p2os_eng_take_frame(&e, &frame): a new SIP as a HAL frame.
 *
 * Opening: the link at opts.baud; SYNC0, SYNC1, SYNC2, each answered with
 * its own type (sync_timeout each, sync_tries unanswered in a row at one
 * rate, then the next rate of the search when autobaud); a SIP during the
 * handshake (the robot is still open from an earlier client) is answered
 * with CLOSE and the handshake restarts; a link that fails while
 * connecting (a TCP server that resets what it accepted) is reopened after
 * sync_timeout, sync_tries failed links in all. The SYNC2 answer names the
 * robot and its subclass, which selects the factors (an unknown one:
 * HAL_ERR_UNSUPPORTED unless opts.subclass names the model); then OPEN,
 * ENABLE 1, SONAR 1 (again half-way through open_timeout) and the first
 * SIP ends the open (P2OS_EV_CONNECTED).
 *
 * Running: the velocity is re-sent every keepalive while it is not zero, a
 * PULSE when nothing else was sent for that long. No SIP for link_timeout:
 * STOP, motion is no longer sent, and the handshake is repeated every
 * sync_timeout (the link reopened first when it failed) until SIPs come
 * again (P2OS_EV_LOST, P2OS_EV_BACK); odometry then goes on from the last
 * pose. p2os_eng_close: STOP and CLOSE when a handshake was made, then the
 * link is closed.
 */
#ifndef P2OS_ENGINE_H
#define P2OS_ENGINE_H

#include <stddef.h>
#include <stdint.h>

#include "hal/hal.h"
#include "hal/p2os/p2os_packet.h"
#include "hal/p2os/p2os_sip.h"

#ifdef __cplusplus
extern "C" {
#endif

#define P2OS_N_SONAR 8 /* the front ring: the HAL frame's ranges */
#define P2OS_ENG_OPQ 32
#define P2OS_ENG_EVQ 8
#define P2OS_ENG_ERR 512

typedef struct {
    long baud;            /* serial: the first rate tried (9600) */
    int autobaud;         /* serial: try the others when nothing answers (1) */
    double sync_timeout;  /* s to wait for each SYNC answer (0.5) */
    int sync_tries;       /* unanswered SYNCs per baud rate before the next (3) */
    double open_timeout;  /* s to wait for the first SIP after OPEN (2) */
    double link_timeout;  /* s without a SIP: the link is lost (0.5) */
    double keepalive;     /* s: re-send the velocity, or PULSE (0.5) */
    int use_vel2;         /* drive with VEL2 instead of VEL + RVEL (0) */
    const char *subclass; /* use this model's factors whatever the robot says
                             (NULL: the robot's subclass, which must be known) */
} p2os_eng_opts;

p2os_eng_opts p2os_eng_defaults(void);
/* NULL when the options are usable, else what is wrong with them. */
const char *p2os_eng_opts_check(const p2os_eng_opts *o);

/* What the link is: only a real serial line has a baud rate. */
typedef enum {
    P2OS_LINK_SERIAL = 0, /* a serial port (or USB-serial adapter) */
    P2OS_LINK_PTY = 1,    /* a pseudo-terminal: takes any rate, ignores it */
    P2OS_LINK_TCP = 2,    /* tcp:HOST:PORT */
} p2os_link_kind;
const char *p2os_link_name(p2os_link_kind k); /* "serial port", "pseudo-terminal", "TCP" */

/* The baud rates a Pioneer's serial port may run at, in the order an
 * automatic search tries them, 0-terminated: 9600, 19200, 38400, 57600,
 * 115200. */
extern const long p2os_bauds[];
int p2os_baud_ok(long baud);

/* What the engine asks its driver to do, in order. */
typedef enum {
    P2OS_OP_SEND = 1, /* write bytes[0..n) */
    P2OS_OP_OPEN,     /* open the link (serial: at baud), then p2os_eng_linked */
    P2OS_OP_RATE,     /* serial: set baud; any link: drop unread input; then p2os_eng_linked */
    P2OS_OP_CLOSE,    /* close the link once what was sent has left */
} p2os_op_kind;

typedef struct {
    p2os_op_kind kind;
    long baud;
    size_t n;
    uint8_t bytes[P2OS_PACKET_MAX];
} p2os_op;

typedef enum {
    P2OS_EV_CONNECTED = 1, /* open succeeded: the first SIP came */
    P2OS_EV_OPEN_FAILED,   /* open gave up: p2os_eng_result, e->err */
    P2OS_EV_LOST,          /* no SIP for link_timeout, or the link failed: STOP sent */
    P2OS_EV_BACK,          /* SIPs again after a loss */
} p2os_event;

typedef enum {
    P2OS_ST_INIT = 0, /* before open, or after it failed */
    P2OS_ST_LINKING,  /* waiting for the driver (OPEN, RATE) or to reopen */
    P2OS_ST_SYNC,     /* handshake at one rate */
    P2OS_ST_WAIT_SIP, /* OPEN sent, waiting for the first SIP */
    P2OS_ST_RUNNING,  /* SIPs arrive */
    P2OS_ST_LOST,     /* no SIP for link_timeout: reconnecting */
    P2OS_ST_CLOSED,
} p2os_eng_state;

/* What the robot said about itself, valid once connected. */
typedef struct {
    char name[HAL_NAME_MAX];     /* SYNC2: the robot's name */
    char cls[HAL_NAME_MAX];      /* its class ("Pioneer") */
    char subclass[HAL_NAME_MAX]; /* its subclass ("p2dx") */
    int known_subclass;          /* the robot's subclass is in the table */
    int subclass_override;       /* the factors are the subclass option's */
    const p2os_params *params;   /* the conversion factors in use */
    p2os_link_kind link;         /* serial port, pseudo-terminal or TCP */
    long baud;                   /* serial: the rate it answered at; TCP: 0 */
    char device[256];
} p2os_eng_info;

typedef struct {
    uint64_t sips;          /* information packets taken */
    uint64_t bad_sips;      /* SIP-typed packets that did not parse */
    uint64_t other_packets; /* packets of other types (ignored) */
    uint64_t bad_packets;   /* bad checksums and byte counts seen by the parser */
    uint64_t skipped_bytes; /* bytes outside packets */
    uint64_t bytes_in, bytes_out; /* since the link was last opened */
    uint64_t commands;      /* command packets sent */
    uint64_t link_losses;   /* times the link was lost */
    uint64_t reconnects;    /* times it came back */
    uint64_t open_retries;  /* links reopened during open's handshake */
    int motors_on;          /* the last SIP's flags */
    int sonars_on;
    double battery_v;
} p2os_eng_stats;

typedef struct {
    p2os_eng_opts o;
    const p2os_params *forced; /* the subclass option's model, or NULL */
    char device[256];
    p2os_eng_state st;
    p2os_parser ps;
    int link_open;
    int synced_once;
    hal_robot_desc desc;
    p2os_eng_info info;
    const p2os_params *pr;
    p2os_eng_stats stats;

    /* opening */
    long order[8];          /* the rates to try */
    int n_order, rate_k;    /* the rate being tried */
    int n_tried;
    int open_failures;      /* links that failed during this open */
    int step;               /* SYNC step awaited; -1: CLOSE sent, wait out the deadline */
    int unanswered, rounds;
    double deadline;        /* the SYNC's answer; the link's reopening */
    int pending;            /* P2OS_OP_OPEN / P2OS_OP_RATE awaiting p2os_eng_linked, else 0 */
    int reopen;             /* LINKING: reopen the link at `deadline` */
    double t_open;          /* OPEN sent (WAIT_SIP) */
    int reopened;           /* OPEN sent the second time */
    int result;             /* HAL_OK, or why open failed */

    /* the robot's state */
    p2os_odom odom;
    double sonar_m[P2OS_N_SONAR];
    double sonar_t[P2OS_N_SONAR];
    uint32_t bumpers;
    uint32_t sip_seq, returned_seq;
    double last_sip_t;

    /* output */
    int moving;
    int32_t vel_mm, rvel_deg;
    int vl_count, vr_count;
    int motion_sent;
    double last_tx_t, last_motion_t;

    /* reconnecting */
    int rs_step;            /* 0..2: SYNC<step>'s echo awaited; 3: OPEN sent */
    double rs_next;
    double lost_t;
    uint32_t rs_syncs;

    p2os_op opq[P2OS_ENG_OPQ];
    unsigned oph, opn;
    uint64_t n_op_overflow;
    p2os_event evq[P2OS_ENG_EVQ];
    unsigned evh, evn;
    char err[P2OS_ENG_ERR];
} p2os_engine;

/* o NULL: the defaults (which must pass p2os_eng_opts_check; the subclass
 * option must be known: p2os_params_for). device names the link in
 * messages. */
void p2os_eng_init(p2os_engine *e, const p2os_eng_opts *o, const p2os_params *forced,
                   const char *device);
/* Start opening: asks for the link (P2OS_OP_OPEN at opts.baud). */
void p2os_eng_open(p2os_engine *e, double now);
/* The driver's answer to OPEN or RATE: ok, the link's kind; when not ok,
 * why, and transient when retrying may help (a TCP reset). */
void p2os_eng_linked(p2os_engine *e, double now, int ok, p2os_link_kind kind, int transient,
                     const char *why);
/* Bytes that arrived. */
void p2os_eng_rx(p2os_engine *e, const uint8_t *b, size_t n, double now);
/* A read or write failed (the link is to be taken as closed). */
void p2os_eng_link_failed(p2os_engine *e, double now, const char *why);
/* Deadlines: the handshake's, the keep-alive, the link watchdog. */
void p2os_eng_poll(p2os_engine *e, double now);
/* When p2os_eng_poll has work next (a large value when nothing is due). */
double p2os_eng_wake(const p2os_engine *e);

/* The next thing to do: 1 and *op, 0 when nothing is queued (or the
 * engine waits for p2os_eng_linked). */
int p2os_eng_next(p2os_engine *e, p2os_op *op);
/* The next event: 1 and *ev, 0 when none. */
int p2os_eng_event(p2os_engine *e, p2os_event *ev);

/* HAL_OK while open or connected; after P2OS_EV_OPEN_FAILED, HAL_ERR_IO or
 * HAL_ERR_UNSUPPORTED (e->err says why). */
int p2os_eng_result(const p2os_engine *e);
int p2os_eng_connected(const p2os_engine *e); /* RUNNING or LOST */

/* A frame of the newest SIP not yet taken, while RUNNING: 1, else 0. */
int p2os_eng_take_frame(p2os_engine *e, hal_frame *out);
/* Set the motion command (saturated to the model's limits) and send it
 * when it changed. Before connecting: HAL_ERR_STATE; non-finite: the
 * robot is stopped, HAL_ERR_ARG; while lost: nothing is sent, HAL_OK. */
int p2os_eng_cmd(p2os_engine *e, const hal_cmd *c, double now);
/* STOP now; the command in force becomes zero. */
void p2os_eng_stop(p2os_engine *e, double now);
/* STOP and CLOSE (when a handshake was made), then P2OS_OP_CLOSE. */
void p2os_eng_close(p2os_engine *e, double now);

#ifdef __cplusplus
}
#endif

#endif /* P2OS_ENGINE_H */
