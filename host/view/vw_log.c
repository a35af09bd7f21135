/* vw_log.c: an LCM log read whole, and the player over it (vw_log.h).
 * The format (LCM's eventlog): per event a 32-bit sync word 0xEDA1DA01, a
 * 64-bit event number, a 64-bit timestamp (us), 32-bit channel and data
 * lengths, the channel's bytes, the data; big-endian. */
#include "host/view/vw_log.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define VW_LOG_SYNC 0xEDA1DA01u
#define VW_LOG_CHANNEL_MAX 255u
#define VW_LOG_DATA_MAX (16u << 20)

static uint64_t be(const uint8_t *p, int k)
{
    uint64_t v = 0;
    for (int i = 0; i < k; i++) {
        v = v << 8 | p[i];
    }
    return v;
}

static int read_event(FILE *f, vw_event *e, long at, const char *path, char *err, size_t errlen)
{
    uint8_t h[28];
    size_t got = fread(h, 1, sizeof h, f);
    if (got == 0) {
        return 1; /* the end */
    }
    if (got >= 4 && be(h, 4) != VW_LOG_SYNC) {
        snprintf(err, errlen, "%s: byte %ld: not an LCM log: expected the sync word EDA1DA01 of "
                 "an event (lcm-logger, fgctl --log), found %08X", path, at, (unsigned)be(h, 4));
        return -1;
    }
    if (got < sizeof h) {
        snprintf(err, errlen, "%s: byte %ld: an LCM log cut short in an event's header", path, at);
        return 2;
    }
    uint64_t clen = be(h + 20, 4), dlen = be(h + 24, 4);
    if (clen == 0 || clen > VW_LOG_CHANNEL_MAX || dlen > VW_LOG_DATA_MAX) {
        snprintf(err, errlen, "%s: byte %ld: not an LCM log: a channel of %llu bytes and data of "
                 "%llu (expected 1..%u and at most %u)", path, at, (unsigned long long)clen,
                 (unsigned long long)dlen, VW_LOG_CHANNEL_MAX, VW_LOG_DATA_MAX);
        return -1;
    }
    e->t_us = (int64_t)be(h + 12, 8);
    e->len = (uint32_t)dlen;
    e->channel = malloc(clen + 1);
    e->data = malloc(dlen ? dlen : 1);
    if (e->channel == NULL || e->data == NULL || fread(e->channel, 1, clen, f) != clen ||
        fread(e->data, 1, dlen, f) != dlen) {
        int cut = e->channel && e->data;
        snprintf(err, errlen, "%s: byte %ld: %s", path, at,
                 cut ? "an LCM log cut short in an event" : "out of memory");
        free(e->channel);
        free(e->data);
        return cut ? 2 : -1;
    }
    e->channel[clen] = '\0';
    return 0;
}

int vw_log_read(vw_log *log, const char *path, int *io_error, char *err, size_t errlen)
{
    memset(log, 0, sizeof *log);
    *io_error = 0;
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        snprintf(err, errlen, "%s: cannot open: %s", path, strerror(errno));
        *io_error = 1;
        return -1;
    }
    size_t cap = 0;
    int rc = 0;
    for (;;) {
        if (log->n == cap) {
            cap = cap ? 2 * cap : 1024;
            vw_event *ev = realloc(log->ev, cap * sizeof *ev);
            if (ev == NULL) {
                snprintf(err, errlen, "%s: out of memory after %zu events", path, log->n);
                rc = -1;
                break;
            }
            log->ev = ev;
        }
        rc = read_event(f, &log->ev[log->n], ftell(f), path, err, errlen);
        if (rc != 0) {
            break;
        }
        vw_event *e = &log->ev[log->n++];
        log->n_fgctl += vw_channel_known(e->channel);
    }
    if (ferror(f)) {
        snprintf(err, errlen, "%s: read failed: %s", path, strerror(errno));
        *io_error = 1;
        rc = -1;
    }
    fclose(f);
    /* A log whose writer was killed mid-event: what came before is kept. */
    if (rc == 2) {
        log->cut_short = 1;
        rc = log->n > 0 ? 1 : -1;
    }
    if (rc == 1 && log->n == 0) {
        snprintf(err, errlen, "%s: empty: not an LCM log (no event)", path);
        rc = -1;
    } else if (rc == 1 && log->n_fgctl == 0) {
        snprintf(err, errlen, "%s: an LCM log of %zu events, none on a channel of fgctl "
                 "(FGCTL_*, docs/protocol-lcm.md)", path, log->n);
        rc = -1;
    }
    if (rc < 0) {
        vw_log_free(log);
        return -1;
    }
    log->t0_us = log->ev[0].t_us;
    log->t1_us = log->ev[log->n - 1].t_us;
    return 0;
}

void vw_log_free(vw_log *log)
{
    for (size_t i = 0; i < log->n; i++) {
        free(log->ev[i].channel);
        free(log->ev[i].data);
    }
    free(log->ev);
    memset(log, 0, sizeof *log);
}

void vw_player_init(vw_player *p, const vw_log *log)
{
    memset(p, 0, sizeof *p);
    p->log = log;
    p->speed = 1.0;
    p->playing = 1;
}

double vw_player_length(const vw_player *p)
{
    return (double)(p->log->t1_us - p->log->t0_us) * 1e-6;
}

static double event_t(const vw_player *p, size_t i)
{
    return (double)(p->log->ev[i].t_us - p->log->t0_us) * 1e-6;
}

static void feed(vw_player *p, vw_model *m)
{
    const vw_event *e = &p->log->ev[p->next++];
    (void)vw_model_feed(m, e->channel, e->data, e->len);
}

static void feed_until(vw_player *p, vw_model *m, double t)
{
    while (p->next < p->log->n && event_t(p, p->next) <= t) {
        feed(p, m);
    }
}

void vw_player_tick(vw_player *p, vw_model *m, double dt)
{
    if (!p->playing) {
        return;
    }
    p->t += dt * p->speed;
    if (p->t >= vw_player_length(p)) {
        p->t = vw_player_length(p);
        p->playing = 0;
    }
    feed_until(p, m, p->t);
}

void vw_player_seek(vw_player *p, vw_model *m, double t)
{
    double len = vw_player_length(p);
    t = t < 0 ? 0 : t > len ? len : t;
    if (t < p->t || p->next == 0) {
        vw_model_reset(m);
        p->next = 0;
    }
    p->t = t;
    feed_until(p, m, t);
}

void vw_player_step(vw_player *p, vw_model *m)
{
    int has_status = 0;
    for (size_t i = 0; i < p->log->n && !has_status; i++) {
        has_status = strcmp(p->log->ev[i].channel, "FGCTL_STATUS") == 0;
    }
    p->playing = 0;
    while (p->next < p->log->n) {
        const char *ch = p->log->ev[p->next].channel;
        int last = has_status ? strcmp(ch, "FGCTL_STATUS") == 0 : strncmp(ch, "FGCTL_FRAME_", 12) == 0;
        p->t = event_t(p, p->next);
        feed(p, m);
        if (last) {
            break;
        }
    }
}
