/* svc_pose.c: the external pose over LCM and its carrying by the odometry
 * (svc_pose.h). */
#include "hal/svc/svc_pose.h"

#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hal/hal.h"
#include "host/io/hio_clock.h"
#include "lcm/fgctl_wire.h"

static void put_err(char *err, size_t len, const char *fmt, const char *a, const char *b)
{
    if (err && len) {
        snprintf(err, len, fmt, a, b);
    }
}

struct svc_pose_in {
    lcm_t *lcm;
    int own;
    lcm_subscription_t *sub; /* on_pose_bytes */
    svc_pose_fix fix;
    int have;
    int got_now;
};

static void on_pose(const lcm_recv_buf_t *rb, const char *ch, const fgctl_frame_t *m, void *user)
{
    (void)rb;
    (void)ch;
    svc_pose_in *p = user;
    if (m->pose_source == FGCTL_FRAME_T_POSE_NONE || !isfinite(m->x) || !isfinite(m->y) ||
        !isfinite(m->theta)) {
        return;
    }
    p->fix.x = m->x;
    p->fix.y = m->y;
    p->fix.theta = hal_norm_angle(m->theta);
    for (int i = 0; i < 9; i++) {
        p->fix.cov[i / 3][i % 3] = isfinite(m->pose_cov[i]) ? m->pose_cov[i] : 0.0;
    }
    p->fix.t_rx = hio_now();
    p->fix.n++;
    p->have = 1;
    p->got_now++;
}

/* The frame's bytes through fgctl_wire.h (lcm-gen's stub decodes with a
 * decoder that trusts them); one that does not decode is dropped. */
static void on_pose_bytes(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    fgctl_frame_t m;
    if (fgctl_wire_decode_frame(rb->data, rb->data_size, &m) == 0) {
        on_pose(rb, ch, &m, user);
        fgctl_frame_t_decode_cleanup(&m);
    }
}

static svc_pose_in *posein_make(lcm_t *lcm, int own, const char *channel, char *err, size_t errlen)
{
    if (channel == NULL || channel[0] == '\0') {
        put_err(err, errlen, "--pose-lcm: expected a channel name%s%s", "", "");
        if (own) {
            lcm_destroy(lcm);
        }
        return NULL;
    }
    svc_pose_in *p = calloc(1, sizeof *p);
    if (p == NULL) {
        if (own) {
            lcm_destroy(lcm);
        }
        put_err(err, errlen, "--pose-lcm: out of memory%s%s", "", "");
        return NULL;
    }
    p->lcm = lcm;
    p->own = own;
    p->sub = lcm_subscribe(lcm, channel, on_pose_bytes, p);
    if (p->sub == NULL) {
        put_err(err, errlen, "--pose-lcm %s: cannot subscribe%s", channel, "");
        svc_pose_close(p);
        return NULL;
    }
    return p;
}

svc_pose_in *svc_pose_open(const char *url, const char *channel, char *err, size_t errlen)
{
    lcm_t *lcm = lcm_create(url);
    if (lcm == NULL) {
        put_err(err, errlen, "--pose-lcm: cannot start LCM on %s%s", url ? url : "the default provider",
                " (for udpm, is there a network with multicast?)");
        return NULL;
    }
    return posein_make(lcm, 1, channel, err, errlen);
}

svc_pose_in *svc_pose_open_shared(lcm_t *lcm, const char *channel, char *err, size_t errlen)
{
    if (lcm == NULL) {
        put_err(err, errlen, "--pose-lcm: no LCM%s%s", "", "");
        return NULL;
    }
    return posein_make(lcm, 0, channel, err, errlen);
}

int svc_pose_poll(svc_pose_in *p)
{
    if (p == NULL) {
        return 0;
    }
    p->got_now = 0;
    for (int i = 0; i < 1000 && lcm_handle_timeout(p->lcm, 0) > 0; i++) {
    }
    return p->got_now;
}

int svc_pose_latest(const svc_pose_in *p, svc_pose_fix *out)
{
    if (p == NULL || !p->have) {
        return 0;
    }
    *out = p->fix;
    return 1;
}

void svc_pose_close(svc_pose_in *p)
{
    if (p == NULL) {
        return;
    }
    if (p->sub) {
        lcm_unsubscribe(p->lcm, p->sub);
    }
    if (p->own) {
        lcm_destroy(p->lcm);
    }
    free(p);
}

void svc_pose_carry(const double fix[3], const double odo_fix[3], const double odo_now[3],
                     double out[3])
{
    /* The motion since the fix in the robot's frame at the fix... */
    double dx = odo_now[0] - odo_fix[0], dy = odo_now[1] - odo_fix[1];
    double c0 = cos(odo_fix[2]), s0 = sin(odo_fix[2]);
    double lx = c0 * dx + s0 * dy, ly = -s0 * dx + c0 * dy;
    /* ...applied to the fix. */
    double c1 = cos(fix[2]), s1 = sin(fix[2]);
    out[0] = fix[0] + c1 * lx - s1 * ly;
    out[1] = fix[1] + s1 * lx + c1 * ly;
    out[2] = hal_norm_angle(fix[2] + (odo_now[2] - odo_fix[2]));
}
