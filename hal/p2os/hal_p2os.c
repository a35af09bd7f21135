/* hal_p2os.c: the P2OS HAL backend: the protocol engine (p2os_engine.h)
 * fed from a transport (hal_link.h: serial or TCP, p2os_io.h) on the
 * host's clock (hal_p2os.h). */
#include "hal/p2os/hal_p2os.h"
#include "hal/p2os/hal_p2os_i.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <errno.h>

#include "hal/p2os/p2os_io.h"
#include "host/io/hio_clock.h"
#include "host/io/hio_fd.h"

typedef struct {
    char device[256];
    hal_link *t; /* NULL while closed */
    p2os_engine e;
} ctx_t;

static int fail(ctx_t *c, int rc, const char *what)
{
    snprintf(c->e.err, sizeof c->e.err, "%s", what);
    return rc;
}

static void close_link(ctx_t *c)
{
    if (c->t != NULL) {
        c->t->close(c->t);
        c->t = NULL;
    }
}

static void link_failed(ctx_t *c, const char *why)
{
    char w[sizeof c->t->err];
    snprintf(w, sizeof w, "%s", why);
    close_link(c);
    p2os_eng_link_failed(&c->e, hio_now(), w);
}

/* The link request of an op: open the device, or set its rate. */
static void do_link(ctx_t *c, const p2os_op *op)
{
    if (op->kind == P2OS_OP_OPEN) {
        char e[300];
        p2os_link_kind kind = P2OS_LINK_SERIAL;
        int transient = 0;
        close_link(c);
        c->t = p2os_link_open(c->device, op->baud, &kind, &transient, e, sizeof e);
        p2os_eng_linked(&c->e, hio_now(), c->t != NULL, kind, transient, c->t ? "" : e);
        return;
    }
    if (c->t == NULL) {
        return;
    }
    if (op->baud > 0 && c->t->set_rate != NULL && c->t->set_rate(c->t, op->baud) != 0) {
        p2os_eng_linked(&c->e, hio_now(), 0, c->e.info.link, 0, c->t->err);
        return;
    }
    c->t->drop_input(c->t);
    p2os_eng_linked(&c->e, hio_now(), 1, c->e.info.link, 0, "");
}

/* Do what the engine asks, in order. */
static void do_ops(ctx_t *c)
{
    p2os_op op;
    while (p2os_eng_next(&c->e, &op)) {
        switch (op.kind) {
        case P2OS_OP_SEND:
            if (c->t != NULL && c->t->send(c->t, op.bytes, op.n) != 0) {
                link_failed(c, c->t->err);
            }
            break;
        case P2OS_OP_OPEN:
        case P2OS_OP_RATE: do_link(c, &op); break;
        case P2OS_OP_CLOSE: close_link(c); break;
        }
    }
}

/* Wait up to timeout s for input and hand what came to the engine: 1
 * bytes, 0 none, -1 the link failed. */
static int take_input(ctx_t *c, double timeout)
{
    int w = hio_wait_in(c->t->fd, timeout);
    if (w < 0) {
        char e[300];
        snprintf(e, sizeof e, "%s: poll: %s", c->device, strerror(errno));
        link_failed(c, e);
        return -1;
    }
    if (w == 0) {
        return 0;
    }
    uint8_t buf[P2OS_PARSER_BUF];
    long r = c->t->recv(c->t, buf, sizeof buf);
    if (r < 0) {
        link_failed(c, c->t->err);
        return -1;
    }
    if (r > 0) {
        p2os_eng_rx(&c->e, buf, (size_t)r, hio_now());
    }
    return r > 0;
}

typedef int (*done_fn)(const p2os_engine *e);

/* Run the link until `until`, or until done says so. */
static void run(ctx_t *c, double until, done_fn done)
{
    for (;;) {
        do_ops(c);
        /* What has arrived first, so a late caller does not take queued
         * SIPs for a silent robot. */
        for (int k = 0; k < 64 && c->t != NULL && take_input(c, 0.0) > 0; k++) {
            do_ops(c);
        }
        double now = hio_now();
        p2os_eng_poll(&c->e, now);
        do_ops(c);
        if ((done && done(&c->e)) || now >= until) {
            return;
        }
        double wake = p2os_eng_wake(&c->e);
        wake = wake < until ? wake : until;
        if (wake < now) {
            wake = now;
        }
        if (c->t == NULL) {
            hio_sleep(wake - now);
        } else {
            (void)take_input(c, wake - now);
        }
    }
}

static int open_done(const p2os_engine *e)
{
    return p2os_eng_connected(e) || p2os_eng_result(e) != HAL_OK;
}

static int frame_ready(const p2os_engine *e)
{
    return e->st == P2OS_ST_RUNNING && e->sip_seq != e->returned_seq;
}

/* ---- the ops ---- */

static int op_open(void *p)
{
    ctx_t *c = p;
    if (p2os_eng_connected(&c->e)) {
        return HAL_OK;
    }
    p2os_eng_open(&c->e, hio_now());
    run(c, 1e300, open_done);
    p2os_event ev;
    while (p2os_eng_event(&c->e, &ev)) {
    }
    return p2os_eng_connected(&c->e) ? HAL_OK : p2os_eng_result(&c->e);
}

static int op_read(void *p, hal_frame *out, double timeout)
{
    ctx_t *c = p;
    if (!p2os_eng_connected(&c->e)) {
        return fail(c, HAL_ERR_STATE, "read: not open");
    }
    double start = hio_now();
    run(c, timeout < 0 ? start + 1e9 : start + timeout, frame_ready);
    p2os_event ev;
    while (p2os_eng_event(&c->e, &ev)) {
    }
    if (!p2os_eng_take_frame(&c->e, out)) {
        if (c->e.st == P2OS_ST_RUNNING) {
            snprintf(c->e.err, sizeof c->e.err, "%s: no information packet for %.1f s", c->device,
                     hio_now() - c->e.last_sip_t);
        }
        return HAL_TIMEOUT;
    }
    return HAL_OK;
}

static int op_stop(void *p)
{
    ctx_t *c = p;
    p2os_eng_stop(&c->e, hio_now());
    do_ops(c);
    return HAL_OK;
}

static int op_write(void *p, const hal_cmd *cmd)
{
    ctx_t *c = p;
    int rc = p2os_eng_cmd(&c->e, cmd, hio_now());
    do_ops(c);
    return rc;
}

static void op_close(void *p)
{
    ctx_t *c = p;
    if (c == NULL) {
        return;
    }
    p2os_eng_close(&c->e, hio_now());
    do_ops(c);
    close_link(c);
    free(c);
}

static int op_describe(void *p, hal_robot_desc *out)
{
    ctx_t *c = p;
    if (!p2os_eng_connected(&c->e)) {
        return fail(c, HAL_ERR_STATE, "describe: not open");
    }
    *out = c->e.desc;
    return HAL_OK;
}

static double op_now(void *p)
{
    (void)p;
    return hio_now();
}

static int op_sleep_until(void *p, double t)
{
    ctx_t *c = p;
    if (p2os_eng_connected(&c->e)) {
        run(c, t, NULL);
    } else {
        hio_sleep(t - hio_now());
    }
    return HAL_OK;
}

static const char *op_error(void *p)
{
    return ((ctx_t *)p)->e.err;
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

hal_p2os_opts hal_p2os_default_opts(void)
{
    return p2os_eng_defaults();
}

static int init_err(char *err, size_t errlen, int rc, const char *what)
{
    if (err && errlen) {
        snprintf(err, errlen, "%s", what);
    }
    return rc;
}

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
    } else {
        why = p2os_eng_opts_check(&opt);
    }
    if (why) {
        return init_err(err, errlen, HAL_ERR_ARG, why);
    }
    const p2os_params *forced = NULL;
    if (opt.subclass != NULL) {
        forced = p2os_params_for(opt.subclass);
        if (forced == NULL) {
            char known[400], msg[512];
            snprintf(msg, sizeof msg, "subclass '%s' is not known; expected one of %s",
                     opt.subclass, p2os_params_names(known, sizeof known));
            return init_err(err, errlen, HAL_ERR_ARG, msg);
        }
    }
    ctx_t *c = calloc(1, sizeof *c);
    if (c == NULL) {
        return init_err(err, errlen, HAL_ERR_IO, "out of memory");
    }
    snprintf(c->device, sizeof c->device, "%s", device);
    p2os_eng_init(&c->e, &opt, forced, device);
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
    if (!p2os_eng_connected(&c->e)) {
        return HAL_ERR_STATE;
    }
    *out = c->e.info;
    return HAL_OK;
}

int hal_p2os_get_stats(hal_t *h, hal_p2os_stats *out)
{
    ctx_t *c = ctx_of(h);
    if (c == NULL || out == NULL) {
        return HAL_ERR_ARG;
    }
    *out = c->e.stats;
    out->bad_packets = c->e.ps.bad_checksum + c->e.ps.bad_count;
    out->skipped_bytes = c->e.ps.skipped;
    return HAL_OK;
}

int hal_p2os_sonar(hal_t *h, int i, double *range, double *t)
{
    ctx_t *c = ctx_of(h);
    if (c == NULL || i < 0 || i >= P2OS_N_SONAR) {
        return HAL_ERR_ARG;
    }
    if (range) {
        *range = c->e.sonar_m[i];
    }
    if (t) {
        *t = c->e.sonar_t[i];
    }
    return HAL_OK;
}
