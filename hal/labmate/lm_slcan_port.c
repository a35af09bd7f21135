/*
 * lm_slcan_port.c: the SLCAN transport: an SLCAN (Lawicel) USB-CAN adapter
 * on a serial device, the host's side.
 *
 * Open: the serial line raw at the --baud speed, three CRs to end any
 * half-typed command (their answers are drained), C (close, in case the
 * channel was left open; its answer is ignored), Sn (the bitrate; refused
 * or unanswered is an error), O (open), F (the status flags: the first
 * poll; refused or unanswered, polling goes on, and the state is
 * LM_BUS_UNKNOWN until an answer comes).
 *
 * Running: frames go out as tIIILDD.. lines through a 4 KiB output buffer
 * (a frame that does not fit is dropped and counted: the adapter is not
 * reading). F is polled every 0.2 s, one at a time (lm_slcan_poll.h: which
 * status line counts, refusals, the state from the flags). The adapter's
 * answers come in command order; they are matched to what was sent:
 *   z / Z / CR    the frame (or command) was accepted
 *   Fxx           the flags, when an F is outstanding; otherwise ignored
 *                 and counted in n_bad
 *   BEL           refused: three frames refused in a row -> LM_BUS_OFF (the
 *                 adapter cannot send: its controller is bus-off or the
 *                 channel closed); F refused three times in a row -> no flags
 * An adapter that does not acknowledge frames at all (some firmwares) is
 * noticed when the answers do not line up, and frames are no longer
 * matched. Malformed lines are counted (n_bad) and dropped; the reader
 * picks up at the next CR, so the frames after them are kept.
 */
#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hal/labmate/lm_slcan.h"
#include "hal/labmate/lm_slcan_poll.h"
#include "hal/labmate/lm_transport.h"
#include "host/io/hio_clock.h"
#include "host/io/hio_serial.h"

#define RXQ 256
#define OUTBUF 4096
#define PEND 64

typedef struct {
    lm_transport t; /* first: the public part */
    char path[LM_PATH_MAX];
    lm_sl_reader rd;
    lm_frame q[RXQ];
    unsigned qh, qn;
    char out[OUTBUF];
    size_t on;
    char pend[PEND]; /* commands awaiting an answer, oldest first */
    unsigned ph, pn;
    int track_tx;    /* the adapter acknowledges frames (until shown otherwise) */
    lm_sl_poll poll; /* the status flags (F) */
    int tx_refused_run;
    double now;      /* the last tick's time (the caller's clock) */
    lm_bus_state state;
} slport;

static int fail(slport *p, const char *what, int e)
{
    snprintf(p->t.err, sizeof p->t.err, "%s %.120s: %.80s", what, p->path, strerror(e));
    return -1;
}

static void pend_push(slport *p, char c)
{
    if (p->pn >= PEND) {
        /* Nothing has been answered for PEND commands: the adapter does
         * not acknowledge frames. Stop matching them. */
        p->track_tx = 0;
        p->pn = 0;
        p->ph = 0;
        return;
    }
    p->pend[(p->ph + p->pn) % PEND] = c;
    p->pn++;
}

static char pend_pop(slport *p)
{
    if (p->pn == 0) {
        return 0;
    }
    char c = p->pend[p->ph];
    p->ph = (p->ph + 1) % PEND;
    p->pn--;
    return c;
}

/* Forget the outstanding F (unanswered): at most one is pending. */
static void pend_forget_f(slport *p)
{
    unsigned kept = 0;
    for (unsigned i = 0; i < p->pn; i++) {
        char c = p->pend[(p->ph + i) % PEND];
        if (c != 'F') {
            p->pend[(p->ph + kept) % PEND] = c;
            kept++;
        }
    }
    p->pn = kept;
}

static void update_state(slport *p)
{
    if (p->tx_refused_run >= 3) {
        p->state = LM_BUS_OFF;
        snprintf(p->t.state_why, sizeof p->t.state_why,
                 "the SLCAN adapter refused %d frames in a row (BEL): bus off or channel closed",
                 p->tx_refused_run);
        return;
    }
    p->state = lm_slp_state(&p->poll, p->now, p->t.state_why, sizeof p->t.state_why);
}

/* An answer from the adapter (not a frame). */
static void on_answer(slport *p, const lm_sl_event *ev)
{
    if (ev->kind == LM_SL_STATUS) {
        if (!lm_slp_status(&p->poll, ev->status, p->now)) {
            p->t.n_bad++; /* no F outstanding: nobody asked */
            return;
        }
        /* The answer to the outstanding F; frames before it went unanswered. */
        char c;
        int skipped = 0;
        while ((c = pend_pop(p)) != 0 && c != 'F') {
            skipped++;
        }
        if (skipped) {
            p->track_tx = 0;
        }
        if (ev->status & LM_SL_FLAG_OVERRUN) {
            p->t.n_dropped++;
        }
        update_state(p);
        return;
    }
    char c = pend_pop(p);
    if (ev->kind == LM_SL_ERROR) {
        if (c == 't' || c == 'T') {
            p->tx_refused_run++;
        } else if (c == 'F') {
            lm_slp_refused(&p->poll);
        } else {
            p->t.n_bad++; /* a BEL nobody asked for */
        }
    } else if (c == 't' || c == 'T') {
        p->tx_refused_run = 0;
    }
    update_state(p);
}

static int flush_out(slport *p)
{
    while (p->on > 0) {
        ssize_t n = write(p->t.fd, p->out, p->on);
        if (n < 0) {
            if (errno == EAGAIN || errno == EINTR) {
                return 0;
            }
            return fail(p, "write to", errno);
        }
        memmove(p->out, p->out + n, p->on - (size_t)n);
        p->on -= (size_t)n;
    }
    return 0;
}

static int put(slport *p, const char *s, size_t n)
{
    if (p->on + n > OUTBUF) {
        return 1;
    }
    memcpy(p->out + p->on, s, n);
    p->on += n;
    return 0;
}

/* Read what is waiting; events go to the queue or on_answer. 0, or -1. */
static int pump(slport *p)
{
    uint8_t buf[1024];
    for (int rounds = 0; rounds < 8; rounds++) {
        ssize_t n = read(p->t.fd, buf, sizeof buf);
        if (n < 0) {
            if (errno == EAGAIN || errno == EINTR) {
                return 0;
            }
            return fail(p, "read from", errno);
        }
        if (n == 0) {
            struct pollfd pfd = {p->t.fd, POLLIN, 0};
            if (poll(&pfd, 1, 0) == 1 && (pfd.revents & (POLLHUP | POLLERR))) {
                snprintf(p->t.err, sizeof p->t.err, "%.150s hung up (the adapter was unplugged?)",
                         p->path);
                return -1;
            }
            return 0;
        }
        for (ssize_t i = 0; i < n; i++) {
            lm_sl_event ev;
            if (!lm_sl_feed(&p->rd, buf[i], &ev)) {
                continue;
            }
            switch (ev.kind) {
            case LM_SL_FRAME:
                if (p->qn >= RXQ) {
                    p->t.n_dropped++;
                } else {
                    p->q[(p->qh + p->qn) % RXQ] = ev.frame;
                    p->qn++;
                    p->t.n_received++;
                }
                break;
            case LM_SL_OK:
            case LM_SL_TX_OK:
            case LM_SL_STATUS:
            case LM_SL_ERROR:
                on_answer(p, &ev);
                break;
            case LM_SL_BAD:
                p->t.n_bad++;
                break;
            default:
                break; /* version, serial, echoed commands: nothing to do */
            }
        }
        if ((size_t)n < sizeof buf) {
            return 0;
        }
    }
    return 0;
}

static int sl_send(lm_transport *t, const void *data, size_t n_bytes)
{
    slport *p = (slport *)t;
    const lm_frame *f = data;
    if (n_bytes != sizeof *f) {
        return 0;
    }
    char line[LM_SL_LINE_MAX + 2];
    size_t n = lm_sl_format_frame(f, line, sizeof line);
    if (n == 0) {
        snprintf(t->err, sizeof t->err, "cannot format frame 0x%X", (unsigned)f->id);
        return 0;
    }
    if (put(p, line, n) != 0) {
        t->n_dropped++;
        return 0;
    }
    if (p->track_tx) {
        pend_push(p, (f->flags & LM_FRAME_EXT) ? 'T' : 't');
    }
    t->n_sent++;
    return flush_out(p);
}

static long sl_recv(lm_transport *t, void *buf, size_t cap)
{
    slport *p = (slport *)t;
    lm_frame *f = buf;
    if (cap < sizeof *f) {
        return 0;
    }
    if (p->qn == 0 && pump(p) != 0) {
        return -1;
    }
    if (p->qn == 0) {
        return 0;
    }
    *f = p->q[p->qh];
    p->qh = (p->qh + 1) % RXQ;
    p->qn--;
    return (long)sizeof *f;
}

/* Frames received and not taken are dropped; the adapter's answers still
 * pending are kept (they match commands sent). */
static void sl_drop_input(lm_transport *t)
{
    slport *p = (slport *)t;
    p->qn = 0;
    p->qh = 0;
}

static int sl_tick(lm_transport *t, double now)
{
    slport *p = (slport *)t;
    p->now = now;
    int expired;
    int due = lm_slp_tick(&p->poll, now, &expired);
    if (expired) {
        pend_forget_f(p);
    }
    /* An F that does not fit the output (the adapter is not reading) stays
     * outstanding unsent and expires unanswered. */
    if (due && put(p, "F\r", 2) == 0) {
        pend_push(p, 'F');
    }
    update_state(p);
    return flush_out(p);
}

static lm_bus_state sl_state(lm_transport *t)
{
    return ((slport *)t)->state;
}

static void sl_close(lm_transport *t)
{
    slport *p = (slport *)t;
    if (!p) {
        return;
    }
    if (p->t.fd >= 0) {
        (void)put(p, "C\r", 2);
        double end = hio_now() + 0.2;
        while (p->on > 0 && hio_now() < end) {
            if (flush_out(p) != 0) {
                break;
            }
            struct pollfd pfd = {p->t.fd, POLLOUT, 0};
            (void)poll(&pfd, 1, 10);
        }
        close(p->t.fd);
    }
    free(p);
}

/* Send a command and wait for its answer: 1 accepted, 0 refused (BEL),
 * -1 no answer within timeout, -2 link failure. Frames meanwhile are
 * queued. *status gets F's flags. */
static int command(slport *p, const char *cmd, char kind, double timeout, uint8_t *status)
{
    char line[8];
    size_t n = (size_t)snprintf(line, sizeof line, "%s\r", cmd);
    /* Answers are matched here, not by on_answer. */
    p->pn = 0;
    p->ph = 0;
    if (put(p, line, n) != 0 || flush_out(p) != 0) {
        return -2;
    }
    double end = hio_now() + timeout;
    for (;;) {
        uint8_t buf[256];
        ssize_t r = read(p->t.fd, buf, sizeof buf);
        if (r < 0 && errno != EAGAIN && errno != EINTR) {
            fail(p, "read from", errno);
            return -2;
        }
        for (ssize_t i = 0; i < r; i++) {
            lm_sl_event ev;
            if (!lm_sl_feed(&p->rd, buf[i], &ev)) {
                continue;
            }
            if (ev.kind == LM_SL_FRAME) {
                if (p->qn < RXQ) {
                    p->q[(p->qh + p->qn) % RXQ] = ev.frame;
                    p->qn++;
                }
            } else if (ev.kind == LM_SL_ERROR) {
                return 0;
            } else if (ev.kind == LM_SL_STATUS && kind == 'F') {
                *status = ev.status;
                return 1;
            } else if ((ev.kind == LM_SL_OK || ev.kind == LM_SL_TX_OK) && kind != 'F') {
                return 1;
            }
        }
        double left = end - hio_now();
        if (left <= 0) {
            return -1;
        }
        struct pollfd pfd = {p->t.fd, POLLIN, 0};
        (void)poll(&pfd, 1, (int)(left * 1000.0) + 1);
    }
}

static void drain(slport *p, double seconds)
{
    double end = hio_now() + seconds;
    uint8_t buf[512];
    for (;;) {
        while (read(p->t.fd, buf, sizeof buf) > 0) {
        }
        double left = end - hio_now();
        if (left <= 0) {
            break;
        }
        struct pollfd pfd = {p->t.fd, POLLIN, 0};
        (void)poll(&pfd, 1, (int)(left * 1000.0) + 1);
    }
    lm_sl_reader_init(&p->rd);
}

lm_transport *lm_slcan_open(const lm_link_spec *spec, char *err, size_t errlen)
{
    slport *p = calloc(1, sizeof *p);
    if (!p) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    p->t.name = "slcan";
    p->t.unit = sizeof(lm_frame);
    p->t.drop_input = sl_drop_input;
    p->t.send = sl_send;
    p->t.recv = sl_recv;
    p->t.tick = sl_tick;
    p->t.state = sl_state;
    p->t.close = sl_close;
    p->track_tx = 1;
    lm_slp_init(&p->poll);
    p->state = LM_BUS_UNKNOWN;
    snprintf(p->path, sizeof p->path, "%s", spec->path);
    lm_sl_reader_init(&p->rd);
    if (!hio_serial_rate_ok(spec->baud)) {
        snprintf(err, errlen, "--baud %ld is not a serial speed; expected e.g. 115200 or 1000000",
                 spec->baud);
        free(p);
        return NULL;
    }
    hio_serial_err why;
    p->t.fd = hio_serial_open(spec->path, spec->baud, &why);
    if (p->t.fd < 0) {
        if (why == HIO_SER_OPEN) {
            snprintf(err, errlen, "cannot open %s: %s", spec->path, strerror(errno));
        } else if (why == HIO_SER_NOTTY) {
            snprintf(err, errlen, "%s is not a serial device (an SLCAN adapter is a tty, e.g. "
                                  "/dev/ttyACM0)",
                     spec->path);
        } else {
            snprintf(err, errlen, "cannot set up %s at %ld baud: %s", spec->path, spec->baud,
                     strerror(errno));
        }
        free(p);
        return NULL;
    }

    /* End any half-typed command; forget whatever the adapter says to it. */
    if (put(p, "\r\r\r", 3) != 0 || flush_out(p) != 0) {
        snprintf(err, errlen, "%s", p->t.err);
        sl_close(&p->t);
        return NULL;
    }
    drain(p, 0.1);
    uint8_t flags = 0;
    (void)command(p, "C", 'C', 0.5, &flags);
    char s[4];
    int code = lm_sl_bitrate_code(spec->bitrate);
    snprintf(s, sizeof s, "S%d", code);
    int rc = command(p, s, 'S', 1.0, &flags);
    if (rc != 1) {
        if (rc == -1) {
            snprintf(err, errlen, "no answer from an SLCAN adapter on %s within 1 s (is it one? "
                                  "at --baud %ld?)",
                     spec->path, spec->baud);
        } else if (rc == 0) {
            snprintf(err, errlen, "the SLCAN adapter on %s refused %s (%u bit/s)", spec->path, s,
                     (unsigned)spec->bitrate);
        } else {
            snprintf(err, errlen, "%s", p->t.err);
        }
        sl_close(&p->t);
        return NULL;
    }
    rc = command(p, "O", 'O', 1.0, &flags);
    if (rc != 1) {
        snprintf(err, errlen, "the SLCAN adapter on %s %s the channel", spec->path,
                 rc == 0 ? "refused to open" : "did not answer when asked to open");
        sl_close(&p->t);
        return NULL;
    }
    rc = command(p, "F", 'F', 0.5, &flags);
    lm_slp_open(&p->poll, rc < -1 ? -1 : rc, flags);
    p->pn = 0;
    p->ph = 0;
    /* The caller's clock starts with its first tick; the F just sent is
     * the first poll, the next is due a period after that tick. */
    p->now = -1e300;
    update_state(p);
    return &p->t;
}
