/* p2os_eng_run.c: the P2OS engine once connected (p2os_engine.h): SIPs to
 * frames, commands to motion packets, keep-alive, the link watchdog and
 * reconnecting. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_eng_i.h"
#include "hal/p2os/p2os_engine.h"

#define DEG (M_PI / 180.0)

void eng_running_packet(p2os_engine *e, const p2os_packet *p, double now)
{
    if (p2os_is_sip(p->type)) {
        eng_take_sip(e, p, now);
    } else {
        e->stats.other_packets++;
    }
}

static void zero_command(p2os_engine *e)
{
    e->moving = 0;
    e->vel_mm = e->rvel_deg = 0;
    e->vl_count = e->vr_count = 0;
    e->motion_sent = 1;
}

/* The link failed (an I/O error): the driver has closed it; it is
 * reopened at rs_next. */
void eng_link_down(p2os_engine *e, double now, const char *why)
{
    snprintf(e->err, sizeof e->err, "%s", why);
    if (e->st == P2OS_ST_RUNNING) {
        e->st = P2OS_ST_LOST;
        e->lost_t = now;
        e->stats.link_losses++;
        eng_event(e, P2OS_EV_LOST);
    }
    e->pending = 0;
    e->rs_step = 0;
    e->rs_next = now + e->o.sync_timeout;
    e->moving = 0;
    e->motion_sent = 1;
}

/* No SIP for link_timeout. */
static void lose_link(p2os_engine *e, double now)
{
    e->st = P2OS_ST_LOST;
    e->lost_t = now;
    e->stats.link_losses++;
    e->rs_step = 0;
    e->rs_next = now;
    e->rs_syncs = 0;
    zero_command(e);
    (void)eng_cmd(e, P2OS_STOP, now);
    snprintf(e->err, sizeof e->err, "%.400s: no information packet for %.1f s; reconnecting",
             e->device, now - e->last_sip_t);
    eng_event(e, P2OS_EV_LOST);
}

/* A packet while reconnecting. */
void eng_lost_packet(p2os_engine *e, const p2os_packet *p, double now)
{
    if (p2os_is_sip(p->type)) {
        eng_take_sip(e, p, now);
        e->st = P2OS_ST_RUNNING;
        e->stats.reconnects++;
        e->err[0] = '\0';
        eng_event(e, P2OS_EV_BACK);
        return;
    }
    if (e->rs_step <= 2 && p->type == e->rs_step) {
        if (e->rs_step == 2) {
            eng_take_names(e, p);
            /* The robot restarted: its counters start again; go on from the
             * last pose. */
            p2os_odom_reanchor(&e->odom);
            (void)eng_start_server(e, now);
            e->rs_step = 3;
        } else {
            e->rs_step++;
            (void)eng_cmd(e, (uint8_t)e->rs_step, now);
        }
        e->rs_next = now + e->o.sync_timeout;
        return;
    }
    e->stats.other_packets++;
}

/* An unanswered step: start again at SYNC0 (to an open robot SYNC0 is a
 * PULSE, so this is harmless). */
static void resync(p2os_engine *e, double now)
{
    e->rs_step = 0;
    e->rs_syncs++;
    (void)eng_cmd(e, P2OS_SYNC0, now);
    e->rs_next = now + e->o.sync_timeout;
}

/* The driver's answer to the reopening (OPEN, then RATE to drop what the
 * line held). */
void eng_lost_linked(p2os_engine *e, double now, int ok, const char *why)
{
    if (!ok) {
        snprintf(e->err, sizeof e->err, "%.480s (reconnecting)", why);
        return;
    }
    if (!e->link_open) {
        e->link_open = 1;
        e->stats.bytes_in = 0;
        e->stats.bytes_out = 0;
        eng_ask(e, P2OS_OP_RATE, 0);
        return;
    }
    p2os_parser_clear(&e->ps);
    resync(e, now);
}

static void send_motion(p2os_engine *e, double now)
{
    int ok;
    if (e->o.use_vel2) {
        ok = eng_cmd_int(e, P2OS_VEL2, p2os_vel2_pack(e->vl_count, e->vr_count), now) == 0;
    } else {
        ok = eng_cmd_int(e, P2OS_VEL, e->vel_mm, now) == 0 &&
             eng_cmd_int(e, P2OS_RVEL, e->rvel_deg, now) == 0;
    }
    if (ok) {
        e->motion_sent = 1;
        e->last_motion_t = now;
    }
}

static int motion_due(const p2os_engine *e, double now)
{
    return !e->motion_sent || (e->moving && now - e->last_motion_t >= e->o.keepalive);
}

/* Keep-alive and link supervision. */
void eng_service(p2os_engine *e, double now)
{
    if (e->st == P2OS_ST_RUNNING) {
        if (now - e->last_sip_t > e->o.link_timeout) {
            lose_link(e, now);
            return;
        }
        if (motion_due(e, now)) {
            send_motion(e, now);
        } else if (now - e->last_tx_t >= e->o.keepalive) {
            (void)eng_cmd(e, P2OS_PULSE, now);
        }
        return;
    }
    if (e->st != P2OS_ST_LOST || e->pending != 0 || now < e->rs_next) {
        return;
    }
    if (!e->link_open) {
        e->rs_next = now + e->o.sync_timeout;
        eng_ask(e, P2OS_OP_OPEN, e->info.baud ? e->info.baud : 9600);
        return;
    }
    resync(e, now);
}

double eng_service_wake(const p2os_engine *e)
{
    if (e->st == P2OS_ST_LOST) {
        return e->rs_next;
    }
    /* Just past the watchdog's limit, so that it has passed when woken. */
    double wake = e->last_sip_t + e->o.link_timeout + 1e-3;
    wake = fmin(wake, e->last_tx_t + e->o.keepalive);
    if (e->moving) {
        wake = fmin(wake, e->last_motion_t + e->o.keepalive);
    }
    return wake;
}

int p2os_eng_take_frame(p2os_engine *e, hal_frame *out)
{
    if (e->st != P2OS_ST_RUNNING || e->sip_seq == e->returned_seq) {
        return 0;
    }
    hal_frame_clear(out, &e->desc);
    out->t = e->last_sip_t;
    out->seq = e->sip_seq;
    for (int i = 0; i < P2OS_N_SONAR && i < out->n_ranges; i++) {
        out->range[i] = e->sonar_m[i];
    }
    out->bumpers = e->bumpers;
    out->pose_source = HAL_POSE_ODOMETRY;
    out->x = e->odom.x;
    out->y = e->odom.y;
    out->theta = e->odom.theta;
    /* A simple growth model: 1 cm and 0.5 degrees at the start, then 2 %
     * of the distance travelled in position and 1 degree per metre. */
    double sxy = 0.01 + 0.02 * e->odom.dist;
    double sth = (0.5 + 1.0 * e->odom.dist) * DEG;
    out->pose_cov[0][0] = sxy * sxy;
    out->pose_cov[1][1] = sxy * sxy;
    out->pose_cov[2][2] = sth * sth;
    e->returned_seq = e->sip_seq;
    return 1;
}

/* Pack the command for the wire and remember it. */
static void set_command(p2os_engine *e, const hal_cmd *cmd)
{
    const hal_robot_desc *d = &e->desc;
    double v = cmd->v, w = cmd->w;
    double half = d->wheel_base / 2.0;
    double vmax = fmin(d->v_max, e->pr->max_vel / 1000.0);
    double wmax = fmin(d->w_max, e->pr->max_rvel * DEG);
    v = fmax(-vmax, fmin(vmax, v));
    w = fmax(-wmax, fmin(wmax, w));
    double peak = fmax(fabs(v - w * half), fabs(v + w * half));
    if (peak > d->wheel_max && peak > 0) {
        v *= d->wheel_max / peak;
        w *= d->wheel_max / peak;
    }
    int32_t vel = p2os_round_sat(v * 1000.0, 32767);
    int32_t rvel = p2os_round_sat(w / DEG, 32767);
    int vl = (int)p2os_round_sat((v - w * half) * 1000.0 / e->pr->vel2_div, 127);
    int vr = (int)p2os_round_sat((v + w * half) * 1000.0 / e->pr->vel2_div, 127);
    if (vel != e->vel_mm || rvel != e->rvel_deg || vl != e->vl_count || vr != e->vr_count) {
        e->motion_sent = 0;
    }
    e->vel_mm = vel;
    e->rvel_deg = rvel;
    e->vl_count = vl;
    e->vr_count = vr;
    e->moving = e->o.use_vel2 ? (vl != 0 || vr != 0) : (vel != 0 || rvel != 0);
}

void p2os_eng_stop(p2os_engine *e, double now)
{
    zero_command(e);
    if (p2os_eng_connected(e) && e->link_open && eng_cmd(e, P2OS_STOP, now) == 0) {
        e->last_motion_t = now;
    }
}

int p2os_eng_cmd(p2os_engine *e, const hal_cmd *cmd, double now)
{
    if (!p2os_eng_connected(e)) {
        eng_fail(e, "write: not open");
        return HAL_ERR_STATE;
    }
    if (!isfinite(cmd->v) || !isfinite(cmd->w)) {
        p2os_eng_stop(e, now);
        eng_fail(e, "write: a non-finite command (robot stopped)");
        return HAL_ERR_ARG;
    }
    if (e->st != P2OS_ST_RUNNING) {
        return HAL_OK; /* link lost: no motion is sent */
    }
    set_command(e, cmd);
    if (motion_due(e, now)) {
        send_motion(e, now);
    }
    return HAL_OK;
}

void p2os_eng_close(p2os_engine *e, double now)
{
    if (e->link_open && e->synced_once) {
        (void)eng_cmd(e, P2OS_STOP, now);
        (void)eng_cmd_int(e, P2OS_CLOSE, 1, now);
    }
    eng_close_link(e);
    e->st = P2OS_ST_CLOSED;
}
