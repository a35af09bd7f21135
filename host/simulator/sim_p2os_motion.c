/* sim_p2os_motion.c: the emulated robot's motion controller (sim_p2os_motion.h). */
#include "host/simulator/sim_p2os_motion.h"

#include <math.h>
#include <string.h>

#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_sip.h"
#include "host/simulator/sim_p2os_cmdtab.h"

#define DEG (M_PI / 180.0)

/* Position modes count as there within these (the firmware's servo holds
 * there): 1 mm, a quarter degree. */
#define MOVE_DONE_M 0.001
#define HEAD_DONE_RAD (0.25 * DEG)
/* The period the output is assumed to hold for when a command comes
 * between steps (dt 0): the emulator's step. */
#define NOMINAL_DT 0.1

void sim_p2os_motion_init(sim_p2os_motion *m, const hal_robot_desc *d, sim_pose at)
{
    memset(m, 0, sizeof *m);
    m->lim_v = d->v_max;
    m->lim_w = d->w_max;
    m->lim_acc = d->accel_max;
    m->lim_racc = 2.0 * d->accel_max / d->wheel_base; /* the wheels' limit, turning in place */
    m->wheel_base = d->wheel_base;
    m->vmax = m->lim_v;
    m->wmax = m->lim_w;
    m->acc = m->dec = m->lim_acc;
    m->racc = m->rdec = m->lim_racc;
    m->last = at;
}

static void at_rest(sim_p2os_motion *m)
{
    m->trans = m->rot = P2M_VEL;
    m->v = m->w = 0.0;
    m->dist = m->gone = 0.0;
}

void sim_p2os_motion_enable(sim_p2os_motion *m, int on)
{
    m->enabled = on != 0;
    at_rest(m);
}

void sim_p2os_motion_halt(sim_p2os_motion *m)
{
    at_rest(m);
}

void sim_p2os_motion_reanchor(sim_p2os_motion *m, sim_pose at)
{
    m->last = at;
}

/* A limit command's value: positive, capped by the robot's own limit;
 * 0 keeps the old value (P2OS ignores a zero limit). */
static void set_limit(double *what, double value, double cap)
{
    if (value > 0.0) {
        *what = fmin(value, cap);
    }
}

/* SETV, SETRV, SETA, SETRA: 1 when cmd is one of them. */
static int take_limit(sim_p2os_motion *m, uint8_t cmd, int32_t arg)
{
    switch (cmd) {
    case P2OS_SETV:
        set_limit(&m->vmax, arg / 1000.0, m->lim_v);
        return 1;
    case P2OS_SETRV:
        set_limit(&m->wmax, arg * DEG, m->lim_w);
        return 1;
    case P2OS_SETA: /* positive: acceleration, negative: deceleration */
        set_limit(arg >= 0 ? &m->acc : &m->dec, fabs(arg / 1000.0), m->lim_acc);
        return 1;
    case P2OS_SETRA:
        set_limit(arg >= 0 ? &m->racc : &m->rdec, fabs(arg * DEG), m->lim_racc);
        return 1;
    default:
        return 0;
    }
}

static int is_motion(uint8_t cmd)
{
    return cmd == P2OS_VEL || cmd == P2OS_RVEL || cmd == P2OS_ROTATE || cmd == P2OS_VEL2 ||
           cmd == P2OS_MOVE || cmd == P2OS_HEAD || cmd == P2OS_DHEAD || cmd == P2OS_DCHEAD;
}

static void take_motion(sim_p2os_motion *m, uint8_t cmd, int32_t arg, sim_pose now, double vel2_div)
{
    switch (cmd) {
    case P2OS_VEL:
        m->trans = P2M_VEL;
        m->v = arg / 1000.0;
        break;
    case P2OS_RVEL:
    case P2OS_ROTATE: /* ARIA: "a duplicate of RVEL" */
        m->rot = P2M_VEL;
        m->w = arg * DEG;
        break;
    case P2OS_VEL2: {
        int l, r;
        p2os_vel2_unpack(arg, &l, &r);
        double vl = l * vel2_div / 1000.0, vr = r * vel2_div / 1000.0;
        m->trans = m->rot = P2M_VEL;
        m->v = 0.5 * (vl + vr);
        m->w = (vr - vl) / m->wheel_base;
        break;
    }
    case P2OS_MOVE:
        m->trans = P2M_POS;
        m->dist = arg / 1000.0;
        m->gone = 0.0;
        break;
    case P2OS_HEAD:
        m->rot = P2M_POS;
        m->head = hal_norm_angle(arg * DEG);
        break;
    case P2OS_DHEAD:
        m->rot = P2M_POS;
        m->head = hal_norm_angle(now.theta + arg * DEG);
        break;
    case P2OS_DCHEAD: /* from the heading setpoint, or the heading when there is none */
        m->head = hal_norm_angle((m->rot == P2M_POS ? m->head : now.theta) + arg * DEG);
        m->rot = P2M_POS;
        break;
    default:
        break;
    }
}

int sim_p2os_motion_command(sim_p2os_motion *m, uint8_t cmd, int has, int32_t arg, sim_pose now,
                            double vel2_div)
{
    if (cmd == P2OS_STOP || cmd == P2OS_E_STOP) {
        at_rest(m);
        if (cmd == P2OS_E_STOP) {
            m->v_out = m->w_out = 0.0; /* overrides the deceleration */
        }
        return P2M_TAKEN;
    }
    if (!has) {
        return P2M_NOT_MINE; /* every other motion and limit command needs its integer */
    }
    if (cmd == P2OS_ENABLE) {
        sim_p2os_motion_enable(m, arg != 0);
        return P2M_TAKEN;
    }
    if (take_limit(m, cmd, arg)) {
        return P2M_TAKEN;
    }
    if (!is_motion(cmd)) {
        return P2M_NOT_MINE;
    }
    if (!m->enabled) {
        return P2M_DISABLED;
    }
    take_motion(m, cmd, arg, now, vel2_div);
    return P2M_TAKEN;
}

void sim_p2os_motion_observe(sim_p2os_motion *m, sim_pose now)
{
    /* Along the heading half-way: exact for an arc. */
    double th = m->last.theta + 0.5 * hal_norm_angle(now.theta - m->last.theta);
    double along = (now.x - m->last.x) * cos(th) + (now.y - m->last.y) * sin(th);
    if (m->trans == P2M_POS) {
        m->gone += along;
    }
    m->last = now;
}

/* The speed to command for the next dt seconds towards a target `left`
 * away (signed), the wheels going at v_now and ramping at most acc_lim:
 * the highest, up to top, from which the robot can still stop there at
 * deceleration dec after this period. The period's travel is that of the
 * wheels ramping from v_now to the speed commanded (hence the quadratic):
 * planning with the ramp the simulated wheels have is what keeps a held
 * command from running past the target. 0 within `done` of it. */
static double approach(double left, double top, double dec, double acc_lim, double v_now,
                       double dt, double done)
{
    double a = fabs(left), sgn = left < 0 ? -1.0 : 1.0;
    if (a < done) {
        return 0.0;
    }
    double vn = v_now * sgn; /* towards the target; negative: away from it */
    double room = a - 0.5 * vn * dt;
    if (room <= 0.0) {
        return 0.0;
    }
    double h = 0.5 * dec * dt;
    double v = -h + sqrt(h * h + 2.0 * dec * room);
    v = fmin(v, fmin(top, fmax(vn, 0.0) + acc_lim * dt));
    return sgn * v;
}

/* The wheels' speed one period after commanding `cmd` from `cur`: the
 * simulated wheels' ramp at lim. */
static double wheels_after(double cur, double cmd, double lim, double dt)
{
    double step = lim * dt;
    return cur + fmax(-step, fmin(step, cmd - cur));
}

/* From cur towards want by at most acc (speeding up) or dec (slowing
 * down) per second over dt; no ramp at the robot's own limit lim (the
 * simulated wheels ramp at it already). */
static double ramp(double cur, double want, double acc, double dec, double lim, double dt)
{
    int faster = fabs(want) > fabs(cur) && want * cur >= 0.0;
    double a = faster ? acc : dec;
    if (a >= lim) {
        return want;
    }
    double step = a * dt;
    return want > cur ? fmin(want, cur + step) : fmax(want, cur - step);
}

static double clampd(double v, double lim)
{
    return v > lim ? lim : v < -lim ? -lim : v;
}

void sim_p2os_motion_output(sim_p2os_motion *m, sim_pose now, double dt, hal_cmd *out)
{
    double per = dt > 0.0 ? dt : NOMINAL_DT;
    double v = 0.0, w = 0.0;
    if (m->enabled) {
        v = m->trans == P2M_POS ? approach(m->dist - m->gone, m->vmax, fmin(m->dec, m->lim_acc),
                                           m->lim_acc, m->v_wheels, per, MOVE_DONE_M)
                                : clampd(m->v, m->vmax);
        w = m->rot == P2M_POS
                ? approach(hal_norm_angle(m->head - now.theta), m->wmax,
                           fmin(m->rdec, m->lim_racc), m->lim_racc, m->w_wheels, per, HEAD_DONE_RAD)
                : clampd(m->w, m->wmax);
    }
    m->v_out = ramp(m->v_out, v, m->acc, m->dec, m->lim_acc, dt);
    m->w_out = ramp(m->w_out, w, m->racc, m->rdec, m->lim_racc, dt);
    if (dt > 0.0) {
        m->v_wheels = wheels_after(m->v_wheels, m->v_out, m->lim_acc, dt);
        m->w_wheels = wheels_after(m->w_wheels, m->w_out, m->lim_racc, dt);
    }
    out->v = m->v_out;
    out->w = m->w_out;
}

int sim_p2os_motion_busy(const sim_p2os_motion *m, sim_pose now)
{
    int t = m->trans == P2M_POS && fabs(m->dist - m->gone) >= MOVE_DONE_M;
    int r = m->rot == P2M_POS && fabs(hal_norm_angle(m->head - now.theta)) >= HEAD_DONE_RAD;
    return m->enabled && (t || r);
}
