/* hal_labmate.c: hal_ops over the Labmate's CAN bus (hal_labmate.h). */
#include "hal/labmate/hal_labmate.h"
#include "hal/labmate/hal_labmate_i.h"

#include <errno.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hal/labmate/lm_transport.h"
#include "host/io/hio_clock.h"
#include "hal/hal_robot.h"

typedef struct {
    lm_link_spec spec;
    char device[LM_PATH_MAX + 16];
    lm_transport *t;
    lm_engine e;
    hal_robot_desc desc;
    double t0;
    double open_timeout;
    int open;
    int dead; /* the link failed */
    char err[512];
} lmctx;

static double op_now(void *p)
{
    lmctx *c = p;
    return hio_now() - c->t0;
}

static int link_failed(lmctx *c)
{
    c->dead = 1;
    snprintf(c->err, sizeof c->err, "%.100s: %.250s", c->device, c->t->err);
    return HAL_ERR_IO;
}

static int flush(lmctx *c)
{
    lm_frame f;
    while (lm_eng_pop_tx(&c->e, &f)) {
        if (c->t->send(c->t, &f, sizeof f) != 0) {
            return link_failed(c);
        }
    }
    return HAL_OK;
}

/*
 * Run the bus until `until` (< 0: forever): HAL_TIMEOUT when it is
 * reached; with want_frame, HAL_OK as soon as a HAL frame is ready (in
 * *out); with want_ready, HAL_OK when the robot is up; HAL_ERR_IO when
 * the link fails.
 */
static int service(lmctx *c, double until, int want_frame, int want_ready, hal_frame *out)
{
    if (c->dead) {
        return HAL_ERR_IO;
    }
    for (;;) {
        double now = op_now(c);
        lm_frame f;
        int r = 0;
        for (int budget = 0; budget < 4096 && (r = (int)c->t->recv(c->t, &f, sizeof f)) > 0; budget++) {
            lm_eng_rx(&c->e, &f, now);
        }
        if (r < 0 || c->t->tick(c->t, now) != 0) {
            return link_failed(c);
        }
        lm_eng_set_bus(&c->e, c->t->state(c->t), c->t->state_why);
        lm_eng_poll(&c->e, now);
        if (flush(c) != HAL_OK) {
            return HAL_ERR_IO;
        }
        if (want_frame && lm_eng_take_frame(&c->e, out)) {
            return HAL_OK;
        }
        if (want_ready && lm_eng_ready(&c->e)) {
            return HAL_OK;
        }
        if (until >= 0 && now >= until) {
            return HAL_TIMEOUT;
        }
        double wake = now + 0.05;
        if (c->e.next_hb < wake) {
            wake = c->e.next_hb;
        }
        if (until >= 0 && until < wake) {
            wake = until;
        }
        int ms = (int)((wake - now) * 1000.0 + 0.999);
        struct pollfd pfd = {c->t->fd, POLLIN, 0};
        if (poll(&pfd, 1, ms < 0 ? 0 : ms) < 0) {
            if (errno == EINTR) {
                return HAL_TIMEOUT; /* a signal: let the caller look at its stop flag */
            }
            snprintf(c->err, sizeof c->err, "%.100s: poll: %.100s", c->device, strerror(errno));
            c->dead = 1;
            return HAL_ERR_IO;
        }
    }
}

static int op_open(void *p)
{
    lmctx *c = p;
    if (c->open) {
        return HAL_OK;
    }
    char err[256];
    c->t = lm_transport_open(&c->spec, err, sizeof err);
    if (!c->t) {
        snprintf(c->err, sizeof c->err, "%.100s: %.250s", c->device, err);
        return HAL_ERR_IO;
    }
    double now = op_now(c);
    lm_eng_init(&c->e, NULL, now);
    lm_eng_start(&c->e, now);
    double deadline = now + c->open_timeout;
    int rc = service(c, deadline, 0, 1, NULL);
    if (rc == HAL_TIMEOUT && !lm_eng_ready(&c->e) && op_now(c) < deadline) {
        rc = service(c, deadline, 0, 1, NULL); /* a signal cut the wait short */
    }
    if (rc != HAL_OK) {
        if (rc == HAL_TIMEOUT) {
            char why[192];
            lm_eng_not_ready(&c->e, why, sizeof why);
            snprintf(c->err, sizeof c->err,
                     "the Labmate did not come up on %.100s within %.1f s: %.190s (is the robot "
                     "powered, "
                     "the bus at %u bit/s?)",
                     c->device, c->open_timeout, why, (unsigned)c->spec.bitrate);
        }
        return HAL_ERR_IO;
    }
    lm_eng_arm(&c->e, op_now(c));
    if (flush(c) != HAL_OK) {
        return HAL_ERR_IO;
    }
    c->open = 1;
    c->err[0] = '\0';
    return HAL_OK;
}

static int op_stop(void *p)
{
    lmctx *c = p;
    if (!c || !c->t || c->dead) {
        return c && c->dead ? HAL_ERR_IO : HAL_OK;
    }
    lm_eng_stop(&c->e);
    return flush(c);
}

static void op_close(void *p)
{
    lmctx *c = p;
    if (!c) {
        return;
    }
    if (c->t) {
        if (!c->dead) {
            lm_eng_shutdown(&c->e);
            (void)flush(c);
        }
        c->t->close(c->t);
    }
    free(c);
}

static int op_describe(void *p, hal_robot_desc *out)
{
    lmctx *c = p;
    if (!c->open) {
        snprintf(c->err, sizeof c->err, "describe: not open");
        return HAL_ERR_STATE;
    }
    *out = c->desc;
    return HAL_OK;
}

static int op_read(void *p, hal_frame *out, double timeout)
{
    lmctx *c = p;
    if (!c->open) {
        snprintf(c->err, sizeof c->err, "read: not open");
        return HAL_ERR_STATE;
    }
    double until = timeout < 0 ? -1.0 : op_now(c) + timeout;
    int rc = service(c, until, 1, 0, out);
    if (rc == HAL_TIMEOUT) {
        if (c->e.fault != LM_FAULT_NONE) {
            snprintf(c->err, sizeof c->err, "%s (robot stopped)", c->e.why);
        } else {
            snprintf(c->err, sizeof c->err, "no sonar scan within %.2f s", timeout);
        }
    }
    return rc;
}

static int op_write(void *p, const hal_cmd *cmd)
{
    lmctx *c = p;
    if (!c->open) {
        snprintf(c->err, sizeof c->err, "write: not open");
        return HAL_ERR_STATE;
    }
    if (c->dead) {
        return HAL_ERR_IO;
    }
    int rc = lm_eng_cmd(&c->e, cmd);
    if (rc != HAL_OK) {
        snprintf(c->err, sizeof c->err, "write: speeds must be finite");
    }
    int fr = flush(c);
    return rc != HAL_OK ? rc : fr;
}

static int op_sleep_until(void *p, double t)
{
    lmctx *c = p;
    if (!c->open) {
        return HAL_ERR_STATE;
    }
    int rc = service(c, t, 0, 0, NULL);
    return rc == HAL_ERR_IO ? HAL_ERR_IO : HAL_OK;
}

static const char *op_error(void *p)
{
    lmctx *c = p;
    return c ? c->err : "no backend";
}

const hal_ops hal_labmate_ops = {
    .name = "labmate",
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

int hal_labmate_init(hal_t *h, const char *device, long baud, char *err, size_t errlen)
{
    if (!h) {
        return HAL_ERR_ARG;
    }
    h->ops = NULL;
    h->ctx = NULL;
    lmctx *c = calloc(1, sizeof *c);
    if (!c) {
        snprintf(err, errlen, "out of memory");
        return HAL_ERR_IO;
    }
    if (lm_link_parse(device, baud, &c->spec, err, errlen) != 0) {
        free(c);
        return HAL_ERR_ARG;
    }
    snprintf(c->device, sizeof c->device, "%s:%s",
             c->spec.kind == LM_LINK_SLCAN ? "slcan" : "socketcan", c->spec.path);
    c->desc = hal_robot_labmate();
    c->open_timeout = 3.0;
    c->t0 = hio_now();
    h->ops = &hal_labmate_ops;
    h->ctx = c;
    return HAL_OK;
}

int hal_labmate_set_open_timeout(hal_t *h, double seconds)
{
    if (!h || h->ops != &hal_labmate_ops || !(seconds > 0)) {
        return HAL_ERR_ARG;
    }
    ((lmctx *)h->ctx)->open_timeout = seconds;
    return HAL_OK;
}

const lm_engine *hal_labmate_engine(hal_t *h)
{
    if (!h || h->ops != &hal_labmate_ops) {
        return NULL;
    }
    return &((lmctx *)h->ctx)->e;
}
