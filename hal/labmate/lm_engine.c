/* lm_engine.c: the robot PC's side of the Labmate bus (lm_engine.h). */
#include "hal/labmate/lm_engine.h"
#include "hal/hal_robot.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const uint8_t node_ids[LM_ENG_NODES] = {LM_NODE_DRIVE, LM_NODE_SONAR, LM_NODE_IO};

/* A jump of more than this in one odometry report is a counter reset
 * (the drive restarted), not travel: 0.5 m in 20 ms is 25 m/s. */
#define ODOM_JUMP_M 0.5

lm_engine_cfg lm_engine_defaults(void)
{
    lm_engine_cfg c;
    c.hb_period = 0.1;
    c.hb_timeout = 0.5;
    c.sensor_timeout = 0.5;
    c.nmt_retry = 0.5;
    c.stop_repeat = 0.1;
    return c;
}

/* (declared in lm_transport.h; here so the engine stands alone) */
const char *lm_bus_state_name(lm_bus_state s)
{
    switch (s) {
    case LM_BUS_UNKNOWN: return "unknown";
    case LM_BUS_ACTIVE: return "error active";
    case LM_BUS_WARNING: return "error warning";
    case LM_BUS_PASSIVE: return "error passive";
    case LM_BUS_OFF: return "bus off";
    }
    return "?";
}

const char *lm_fault_name(lm_fault f)
{
    switch (f) {
    case LM_FAULT_NONE: return "none";
    case LM_FAULT_BUS_OFF: return "bus off";
    case LM_FAULT_BUS_PASSIVE: return "bus error passive";
    case LM_FAULT_HEARTBEAT: return "heartbeat lost";
    case LM_FAULT_NODE_STATE: return "node not operational";
    case LM_FAULT_DRIVE: return "drive fault";
    case LM_FAULT_SILENT: return "sensors silent";
    }
    return "?";
}

static void push(lm_engine *e, const lm_frame *f)
{
    if (e->txn >= LM_ENG_TXQ) {
        e->n_tx_overflow++;
        return;
    }
    e->txq[(e->txh + e->txn) % LM_ENG_TXQ] = *f;
    e->txn++;
}

static void push_wheels(lm_engine *e, int16_t l, int16_t r)
{
    lm_frame f = lm_wheel_cmd(l, r);
    e->cmd_l = l;
    e->cmd_r = r;
    push(e, &f);
}

int lm_eng_pop_tx(lm_engine *e, lm_frame *out)
{
    if (e->txn == 0) {
        return 0;
    }
    *out = e->txq[e->txh];
    e->txh = (e->txh + 1) % LM_ENG_TXQ;
    e->txn--;
    return 1;
}

static void reset_pose(lm_engine *e)
{
    e->x = e->y = e->th = 0.0;
    e->var_xy = e->var_th = 0.0;
    e->travelled = 0.0;
}

void lm_eng_init(lm_engine *e, const lm_engine_cfg *cfg, double now)
{
    memset(e, 0, sizeof *e);
    e->cfg = cfg ? *cfg : lm_engine_defaults();
    e->robot = hal_robot_labmate();
    e->t_ref = now;
    e->last_poll = now;
    e->next_hb = now;
    for (int i = 0; i < LM_ENG_NODES; i++) {
        e->node[i].id = node_ids[i];
        e->node[i].state = LM_NMT_BOOTUP;
        e->node[i].next_nmt = now + e->cfg.nmt_retry;
    }
    for (int i = 0; i < LM_N_SONAR; i++) {
        e->sonar[i] = HAL_NO_ECHO;
    }
    for (int i = 0; i < LM_N_IR; i++) {
        e->ir[i] = HAL_NO_ECHO;
    }
    e->bus = LM_BUS_UNKNOWN;
    reset_pose(e);
}

void lm_eng_start(lm_engine *e, double now)
{
    lm_frame f = lm_nmt(LM_NMT_START, 0);
    push(e, &f);
    lm_frame hb = lm_heartbeat(LM_NODE_PC, LM_NMT_OPERATIONAL);
    push(e, &hb);
    e->next_hb = now + e->cfg.hb_period;
}

void lm_eng_arm(lm_engine *e, double now)
{
    e->armed = 1;
    e->t_ref = now;
    reset_pose(e);
    lm_frame f = lm_emcy(LM_NODE_PC, LM_EMCY_RESET, 0, 0);
    push(e, &f);
    push_wheels(e, 0, 0);
    e->next_reset = now + 0.5;
}

static int node_index(uint8_t id)
{
    for (int i = 0; i < LM_ENG_NODES; i++) {
        if (node_ids[i] == id) {
            return i;
        }
    }
    return -1;
}

static double wrap_pi(double a)
{
    a = fmod(a, 2.0 * M_PI);
    if (a > M_PI) {
        a -= 2.0 * M_PI;
    } else if (a <= -M_PI) {
        a += 2.0 * M_PI;
    }
    return a;
}

static void on_odom(lm_engine *e, const lm_msg *m, double now)
{
    if (!e->have_odom) {
        e->have_odom = 1;
        e->odom_l = m->odom.left;
        e->odom_r = m->odom.right;
        e->t_odom = now;
        return;
    }
    double dl = lm_travel_delta(m->odom.left, e->odom_l) * LM_TRAVEL_UNIT;
    double dr = lm_travel_delta(m->odom.right, e->odom_r) * LM_TRAVEL_UNIT;
    e->odom_l = m->odom.left;
    e->odom_r = m->odom.right;
    e->t_odom = now;
    if (fabs(dl) > ODOM_JUMP_M || fabs(dr) > ODOM_JUMP_M) {
        e->n_odom_jumps++;
        return;
    }
    double b = e->robot.wheel_base;
    double ds = 0.5 * (dl + dr);
    double dth = (dr - dl) / b;
    double mid = e->th + 0.5 * dth;
    e->x += ds * cos(mid);
    e->y += ds * sin(mid);
    e->th = wrap_pi(e->th + dth);
    e->travelled += fabs(ds);
    /* A rough error model: 1 cm^2 per metre of wheel travel in x and y,
     * (0.01 rad)^2 per metre over the axle in theta. */
    double wheel = 0.5 * (fabs(dl) + fabs(dr));
    e->var_xy += 1e-4 * wheel;
    e->var_th += 1e-4 * wheel / b;
}

/* Is cycle c older than cur (mod 256, within a window)? */
static int older(uint8_t c, uint8_t cur)
{
    int d = (int)c - (int)cur;
    if (d > 127) {
        d -= 256;
    } else if (d < -128) {
        d += 256;
    }
    return d < 0 && d > -16;
}

static void on_sonar(lm_engine *e, const lm_msg *m, double now)
{
    uint8_t c = m->sonar.cycle;
    if (!e->sonar_have_cycle || c != e->sonar_cycle) {
        if (e->sonar_have_cycle && older(c, e->sonar_cycle)) {
            return; /* a late bank of a cycle already given up */
        }
        e->sonar_have_cycle = 1;
        e->sonar_cycle = c;
        e->sonar_mask = 0;
    }
    int b = m->sonar.bank;
    for (int i = 0; i < LM_PER_BANK; i++) {
        e->sonar_pend[LM_PER_BANK * b + i] = m->sonar.mm[i];
    }
    e->sonar_mask = (uint8_t)(e->sonar_mask | (1u << b));
    if (e->sonar_mask == 0xFFu) {
        for (int i = 0; i < LM_N_SONAR; i++) {
            e->sonar[i] = lm_range_from_mm(e->sonar_pend[i]);
        }
        e->sonar_mask = 0;
        e->t_sonar = now;
        e->have_sonar = 1;
        e->scan_new = 1;
        e->n_scans++;
    }
}

static void on_ir(lm_engine *e, const lm_msg *m, double now)
{
    uint8_t c = m->ir.cycle;
    if (!e->ir_have_cycle || c != e->ir_cycle) {
        if (e->ir_have_cycle && older(c, e->ir_cycle)) {
            return;
        }
        e->ir_have_cycle = 1;
        e->ir_cycle = c;
        e->ir_mask = 0;
        e->ir_bump_pend = 0;
    }
    int b = m->ir.bank;
    for (int i = 0; i < LM_PER_BANK; i++) {
        e->ir_pend[LM_PER_BANK * b + i] = m->ir.mm[i];
    }
    e->ir_bump_pend = (uint8_t)(e->ir_bump_pend | m->ir.bumpers);
    e->ir_mask = (uint8_t)(e->ir_mask | (1u << b));
    if (e->ir_mask == 0x0Fu) {
        for (int i = 0; i < LM_N_IR; i++) {
            e->ir[i] = lm_range_from_mm(e->ir_pend[i]);
        }
        e->bumpers = e->ir_bump_pend & ((1u << LM_N_BUMPERS) - 1u);
        e->ir_mask = 0;
        e->ir_bump_pend = 0;
        e->t_ir = now;
        e->have_ir = 1;
    }
}

void lm_eng_rx(lm_engine *e, const lm_frame *f, double now)
{
    lm_msg m;
    int rc = lm_decode(f, &m);
    e->n_rx++;
    if (rc == LM_E_UNKNOWN) {
        e->n_unknown++;
        return;
    }
    if (rc != LM_OK) {
        e->n_bad++;
        return;
    }
    int k;
    switch (m.kind) {
    case LM_MSG_HEARTBEAT:
        k = node_index(m.node);
        if (k < 0) {
            return;
        }
        if (m.hb.state == LM_NMT_BOOTUP && k == 0) {
            e->have_odom = 0; /* the drive restarted: its counters too */
        }
        e->node[k].seen = 1;
        e->node[k].last_hb = now;
        e->node[k].state = m.hb.state;
        return;
    case LM_MSG_EMCY:
        if (m.node == LM_NODE_PC) {
            return;
        }
        snprintf(e->last_emcy, sizeof e->last_emcy,
                 "%s (node %u) EMCY 0x%04X %s, register 0x%02X, info 0x%02X",
                 lm_node_name(m.node), (unsigned)m.node, (unsigned)m.emcy.code,
                 lm_emcy_name(m.emcy.code), (unsigned)m.emcy.reg, (unsigned)m.emcy.msef[0]);
        return;
    case LM_MSG_ODOM:
        on_odom(e, &m, now);
        return;
    case LM_MSG_DRIVE_STATUS:
        e->have_status = 1;
        e->drv_status = m.drive.status;
        e->drv_l = m.drive.left;
        e->drv_r = m.drive.right;
        return;
    case LM_MSG_SONAR:
        on_sonar(e, &m, now);
        return;
    case LM_MSG_IR:
        on_ir(e, &m, now);
        return;
    default:
        return; /* NMT, SYNC, wheel commands: another master's; not ours to act on */
    }
}

void lm_eng_set_bus(lm_engine *e, lm_bus_state s, const char *why)
{
    e->bus = s;
    snprintf(e->bus_why, sizeof e->bus_why, "%s", why ? why : "");
}

/* The fault now, with its description. */
static lm_fault check(lm_engine *e, double now, char *why, size_t len)
{
    if (e->bus == LM_BUS_OFF || e->bus == LM_BUS_PASSIVE) {
        snprintf(why, len, "CAN %s (%s)", lm_bus_state_name(e->bus), e->bus_why);
        return e->bus == LM_BUS_OFF ? LM_FAULT_BUS_OFF : LM_FAULT_BUS_PASSIVE;
    }
    for (int i = 0; i < LM_ENG_NODES; i++) {
        const lm_eng_node *n = &e->node[i];
        double since = n->seen ? n->last_hb : e->t_ref;
        if (now - since > e->cfg.hb_timeout) {
            if (n->seen) {
                snprintf(why, len, "%s (node %u) heartbeat lost: none for %.1f s",
                         lm_node_name(n->id), (unsigned)n->id, now - since);
            } else {
                snprintf(why, len, "no heartbeat from the %s (node %u)", lm_node_name(n->id),
                         (unsigned)n->id);
            }
            return LM_FAULT_HEARTBEAT;
        }
    }
    for (int i = 0; i < LM_ENG_NODES; i++) {
        const lm_eng_node *n = &e->node[i];
        if (n->seen && n->state != LM_NMT_OPERATIONAL) {
            snprintf(why, len, "%s (node %u) is %s", lm_node_name(n->id), (unsigned)n->id,
                     lm_nmt_state_name(n->state));
            return LM_FAULT_NODE_STATE;
        }
    }
    if (e->have_status && (e->drv_status & LM_DRV_FAULT)) {
        snprintf(why, len, "the drive controller reports an amplifier fault%s%s",
                 e->last_emcy[0] ? "; last: " : "", e->last_emcy);
        return LM_FAULT_DRIVE;
    }
    struct {
        int have;
        double t;
        const char *what;
    } feeds[3] = {
        {e->have_sonar, e->t_sonar, "complete sonar scan"},
        {e->have_ir, e->t_ir, "IR/bumper reading"},
        {e->have_odom, e->t_odom, "odometry"},
    };
    for (int i = 0; i < 3; i++) {
        double since = (feeds[i].have && feeds[i].t >= e->t_ref) ? feeds[i].t : e->t_ref;
        if (now - since > e->cfg.sensor_timeout) {
            snprintf(why, len, "no %s for %.1f s", feeds[i].what, now - since);
            return LM_FAULT_SILENT;
        }
    }
    why[0] = '\0';
    return LM_FAULT_NONE;
}

void lm_eng_poll(lm_engine *e, double now)
{
    if (e->armed && now - e->last_poll > e->cfg.hb_timeout) {
        /* We were held up: whatever was queued meanwhile is old news. */
        e->n_stalls++;
        e->have_sonar = e->have_ir = 0;
        e->sonar_mask = e->ir_mask = 0;
        e->scan_new = 0;
        e->t_ref = now;
        snprintf(e->last_fault, sizeof e->last_fault,
                 "the PC was held up for %.1f s: sensor data discarded", now - e->last_poll);
    }
    e->last_poll = now;
    if (now >= e->next_hb) {
        lm_frame hb = lm_heartbeat(LM_NODE_PC, LM_NMT_OPERATIONAL);
        push(e, &hb);
        e->next_hb += e->cfg.hb_period;
        if (e->next_hb <= now) {
            e->next_hb = now + e->cfg.hb_period; /* we were held up: no burst */
        }
    }
    /* A node that says it is not operational gets NMT start again. */
    for (int i = 0; i < LM_ENG_NODES; i++) {
        lm_eng_node *n = &e->node[i];
        if (n->seen && n->state != LM_NMT_OPERATIONAL && now >= n->next_nmt) {
            lm_frame f = lm_nmt(LM_NMT_START, n->id);
            push(e, &f);
            n->next_nmt = now + e->cfg.nmt_retry;
        }
    }
    char why[sizeof e->why];
    lm_fault f = check(e, now, why, sizeof why);
    if (!e->armed) {
        return;
    }
    if (f != LM_FAULT_NONE) {
        if (e->fault == LM_FAULT_NONE) {
            /* A fault begins: emergency stop, then zero speed. */
            lm_frame es = lm_emcy(LM_NODE_PC, LM_EMCY_ESTOP,
                                  LM_ERR_REG_GENERIC | LM_ERR_REG_COMM | LM_ERR_REG_MANUFACTURER,
                                  (uint8_t)f);
            push(e, &es);
            push_wheels(e, 0, 0);
            e->next_stop = now + e->cfg.stop_repeat;
            e->n_faults++;
        } else if (now >= e->next_stop) {
            push_wheels(e, 0, 0);
            e->next_stop = now + e->cfg.stop_repeat;
        }
        e->fault = f;
        snprintf(e->why, sizeof e->why, "%s", why);
        snprintf(e->last_fault, sizeof e->last_fault, "%s", why);
        return;
    }
    if (e->fault != LM_FAULT_NONE) {
        e->fault = LM_FAULT_NONE;
        e->why[0] = '\0';
        e->n_recoveries++;
        lm_frame r = lm_emcy(LM_NODE_PC, LM_EMCY_RESET, 0, 0);
        push(e, &r);
        e->next_reset = now + 0.5;
        return;
    }
    if (e->have_status && (e->drv_status & (LM_DRV_ESTOP | LM_DRV_PC_LOST)) &&
        now >= e->next_reset) {
        /* A latched stop with nothing wrong now (our heartbeat was late,
         * or the latch is from before): clear it. */
        lm_frame r = lm_emcy(LM_NODE_PC, LM_EMCY_RESET, 0, 0);
        push(e, &r);
        e->next_reset = now + 0.5;
    }
}

int lm_eng_take_frame(lm_engine *e, hal_frame *out)
{
    if (!e->scan_new || e->fault != LM_FAULT_NONE || !e->armed || !e->have_ir || !e->have_odom) {
        return 0;
    }
    e->scan_new = 0;
    hal_frame_clear(out, &e->robot);
    out->t = e->t_sonar;
    out->seq = ++e->seq;
    int ks = 0, ki = 0;
    for (int i = 0; i < e->robot.n_sensors; i++) {
        hal_sensor_kind k = e->robot.sensor[i].kind;
        if (k == HAL_SONAR && ks < LM_N_SONAR) {
            out->range[i] = e->sonar[ks++];
        } else if (k == HAL_IR && ki < LM_N_IR) {
            out->range[i] = e->ir[ki++];
        }
    }
    out->bumpers = e->bumpers;
    out->pose_source = HAL_POSE_ODOMETRY;
    out->x = e->x;
    out->y = e->y;
    out->theta = e->th;
    out->pose_cov[0][0] = e->var_xy;
    out->pose_cov[1][1] = e->var_xy;
    out->pose_cov[2][2] = e->var_th;
    return 1;
}

int lm_eng_wheels(const hal_robot_desc *d, double v, double w, int16_t *left, int16_t *right)
{
    int limited = 0;
    if (fabs(v) > d->v_max) {
        v = copysign(d->v_max, v);
        limited = 1;
    }
    if (fabs(w) > d->w_max) {
        w = copysign(d->w_max, w);
        limited = 1;
    }
    double l = v - 0.5 * w * d->wheel_base;
    double r = v + 0.5 * w * d->wheel_base;
    double m = fmax(fabs(l), fabs(r));
    if (m > d->wheel_max) {
        l *= d->wheel_max / m;
        r *= d->wheel_max / m;
        limited = 1;
    }
    *left = lm_speed_to_mm_s(l);
    *right = lm_speed_to_mm_s(r);
    return limited;
}

int lm_eng_cmd(lm_engine *e, const hal_cmd *c)
{
    if (!c || !isfinite(c->v) || !isfinite(c->w)) {
        push_wheels(e, 0, 0);
        return HAL_ERR_ARG;
    }
    if (!e->armed || e->fault != LM_FAULT_NONE) {
        push_wheels(e, 0, 0);
        return HAL_OK;
    }
    int16_t l, r;
    (void)lm_eng_wheels(&e->robot, c->v, c->w, &l, &r);
    push_wheels(e, l, r);
    return HAL_OK;
}

void lm_eng_stop(lm_engine *e)
{
    push_wheels(e, 0, 0);
}

void lm_eng_shutdown(lm_engine *e)
{
    push_wheels(e, 0, 0);
    lm_frame f = lm_nmt(LM_NMT_ENTER_PREOP, 0);
    push(e, &f);
}

int lm_eng_ready(const lm_engine *e)
{
    for (int i = 0; i < LM_ENG_NODES; i++) {
        if (!e->node[i].seen || e->node[i].state != LM_NMT_OPERATIONAL) {
            return 0;
        }
    }
    return e->have_sonar && e->have_ir && e->have_odom;
}

void lm_eng_not_ready(const lm_engine *e, char *buf, size_t len)
{
    for (int i = 0; i < LM_ENG_NODES; i++) {
        const lm_eng_node *n = &e->node[i];
        if (!n->seen) {
            snprintf(buf, len, "no heartbeat from the %s (node %u)", lm_node_name(n->id),
                     (unsigned)n->id);
            return;
        }
        if (n->state != LM_NMT_OPERATIONAL) {
            snprintf(buf, len, "the %s (node %u) stays %s after NMT start", lm_node_name(n->id),
                     (unsigned)n->id, lm_nmt_state_name(n->state));
            return;
        }
    }
    if (!e->have_odom) {
        snprintf(buf, len, "no odometry from the drive controller");
    } else if (!e->have_sonar) {
        snprintf(buf, len, "no complete sonar scan (all 8 banks of one cycle)");
    } else if (!e->have_ir) {
        snprintf(buf, len, "no complete IR/bumper cycle (all 4 banks)");
    } else {
        snprintf(buf, len, "ready");
    }
}
