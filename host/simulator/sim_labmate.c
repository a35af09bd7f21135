/* sim_labmate.c: the emulated Labmate bus behind an SLCAN adapter (sim_labmate.h). */
#include "host/simulator/sim_labmate.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hal/labmate/lm_codec.h"
#include "hal/labmate/lm_slcan.h"
#include "host/simulator/sim_rng.h"

enum { N_NODES = 3, ND_DRIVE = 0, ND_SONAR = 1, ND_IO = 2 };
static const uint8_t node_id[N_NODES] = {LM_NODE_DRIVE, LM_NODE_SONAR, LM_NODE_IO};

struct sim_labmate {
    sim_t *sim;
    int robot;
    sim_labmate_def def;
    hal_robot_desc desc;
    int sonar_idx[LM_N_SONAR], ir_idx[LM_N_IR];
    sim_pose_params pose;
    sim_rng rng;
    unsigned faults;

    /* the adapter */
    lm_sl_reader rd;
    int open, listen_only, bitrate_code, timestamps;
    uint8_t *out;
    size_t out_len;
    int overrun;
    unsigned refuse_f;      /* F commands still to refuse */
    double next_forge;      /* SIM_LM_FORGE_LF: the next forged line */
    double unprompted_at;   /* SIM_LM_EXTRA_STATUS: an unprompted F20 due (0: none) */

    /* the nodes */
    uint8_t state[N_NODES];
    double next_hb[N_NODES];
    double next_odom, next_status, next_sonar, next_ir;
    uint8_t sonar_cycle, ir_cycle;

    /* the drive */
    int pc_seen;
    double pc_last_hb;
    int pc_lost, estop, cmd_timeout, have_cmd, limited;
    double last_cmd;
    double cmd_l, cmd_r;       /* m/s as commanded (clamped) */
    double travel_l, travel_r; /* m, measured */
    double prev_l, prev_r;     /* m/s at the last step */
    int moving, stop_pending;

    uint64_t frames_to_pc, frames_from_pc, wheel_cmds, refused, bad_lines, dropped_bytes;

    void (*log)(void *, double, const char *);
    void *log_user;
};

sim_labmate_def sim_labmate_default_def(void)
{
    sim_labmate_def d;
    d.step = 0.01;
    d.hb_period = 0.1;
    d.pc_hb_timeout = 0.5;
    d.cmd_timeout = 0.5;
    d.odom_period = 0.02;
    d.status_period = 0.1;
    d.sonar_period = 0.1;
    d.ir_period = 0.05;
    d.out_max = 4096;
    return d;
}

static void logf_(sim_labmate *m, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void logf_(sim_labmate *m, const char *fmt, ...)
{
    if (!m->log) {
        return;
    }
    char buf[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    m->log(m->log_user, sim_time(m->sim), buf);
}

static void out_bytes(sim_labmate *m, const char *s, size_t n)
{
    if (m->out_len + n > m->def.out_max) {
        m->dropped_bytes += n;
        m->overrun = 1;
        return;
    }
    memcpy(m->out + m->out_len, s, n);
    m->out_len += n;
}

static void out_str(sim_labmate *m, const char *s)
{
    out_bytes(m, s, strlen(s));
}

/* A frame a node puts on the bus: the adapter passes it to the PC. */
static void bus_tx(sim_labmate *m, const lm_frame *f)
{
    if (!m->open || (m->faults & SIM_LM_BUS_OFF)) {
        return;
    }
    char line[LM_SL_LINE_MAX + 2];
    size_t n;
    if (m->timestamps) {
        double ms = fmod(floor(sim_time(m->sim) * 1000.0), 60000.0);
        n = lm_sl_format_frame_ts(f, (uint16_t)ms, line, sizeof line);
    } else {
        n = lm_sl_format_frame(f, line, sizeof line);
    }
    if (n > 0) {
        out_bytes(m, line, n);
        m->frames_to_pc++;
    }
}

static void tx_msg(sim_labmate *m, const lm_msg *msg)
{
    lm_frame f;
    if (lm_encode(msg, &f) == LM_OK) {
        bus_tx(m, &f);
    }
}

/* The drive's error register (object 0x1001) now: 0x01 whenever anything
 * is wrong, 0x10 for the PC's heartbeat lost or a missed command deadline,
 * 0x80 for the emergency-stop latch. */
static uint8_t drive_err_reg(const sim_labmate *m)
{
    uint8_t r = 0;
    if (m->pc_lost || m->cmd_timeout) {
        r |= LM_ERR_REG_COMM;
    }
    if (m->estop) {
        r |= LM_ERR_REG_MANUFACTURER;
    }
    return r ? (uint8_t)(r | LM_ERR_REG_GENERIC) : 0;
}

/* The drive's EMCY, after the change it reports (the register is the one
 * after it). CiA 301: none while stopped. */
static void drive_emcy(sim_labmate *m, uint16_t code, uint8_t info)
{
    if (m->state[ND_DRIVE] == LM_NMT_STOPPED) {
        return;
    }
    lm_frame f = lm_emcy(LM_NODE_DRIVE, code, drive_err_reg(m), info);
    bus_tx(m, &f);
}

/* Reset node (full) or reset communication: boot-up, then pre-operational.
 * Reset node also restarts the drive's application: encoder counts to 0,
 * latches and the command deadline cleared, the PC's heartbeat to be seen
 * again. Reset communication keeps all of those (CiA 301). */
static void boot(sim_labmate *m, int k, int full)
{
    lm_frame f = lm_heartbeat(node_id[k], LM_NMT_BOOTUP);
    bus_tx(m, &f);
    m->state[k] = LM_NMT_PREOP;
    m->next_hb[k] = sim_time(m->sim) + m->def.hb_period;
    if (k == ND_DRIVE && full) {
        m->travel_l = m->travel_r = 0.0;
        m->estop = m->pc_lost = m->cmd_timeout = m->have_cmd = 0;
        m->pc_seen = 0;
        m->cmd_l = m->cmd_r = 0.0;
    }
}

sim_labmate *sim_labmate_create(sim_t *s, int robot, const sim_labmate_def *def, uint64_t seed,
                                char *why, size_t why_len)
{
    if (!s || robot < 0 || robot >= sim_n_robots(s)) {
        if (why) {
            snprintf(why, why_len, "no robot %d", robot);
        }
        return NULL;
    }
    const hal_robot_desc *d = sim_robot_desc(s, robot);
    int ns = 0, ni = 0, nb = 0;
    int sidx[HAL_MAX_SENSORS], iidx[HAL_MAX_SENSORS];
    for (int i = 0; i < d->n_sensors; i++) {
        if (d->sensor[i].kind == HAL_SONAR) {
            sidx[ns++] = i;
        } else if (d->sensor[i].kind == HAL_IR) {
            iidx[ni++] = i;
        } else if (d->sensor[i].kind == HAL_BUMPER) {
            nb++;
        }
    }
    if (ns != LM_N_SONAR || ni != LM_N_IR || nb > 8) {
        if (why) {
            snprintf(why, why_len,
                     "robot %s (%s) is not a labmate: it has %d sonars and %d IR sensors, "
                     "expected 24 and 12",
                     d->name, d->model, ns, ni);
        }
        return NULL;
    }
    sim_labmate *m = calloc(1, sizeof *m);
    sim_labmate_def dd = def ? *def : sim_labmate_default_def();
    if (m) {
        m->out = malloc(dd.out_max ? dd.out_max : 1);
    }
    if (!m || !m->out) {
        free(m);
        if (why) {
            snprintf(why, why_len, "out of memory");
        }
        return NULL;
    }
    m->sim = s;
    m->robot = robot;
    m->def = dd;
    m->desc = *d;
    memcpy(m->sonar_idx, sidx, sizeof m->sonar_idx);
    memcpy(m->ir_idx, iidx, sizeof m->ir_idx);
    m->pose = sim_robot(s, robot)->pose;
    sim_rng_seed(&m->rng, seed, 0x4c4142u); /* "LAB" */
    lm_sl_reader_init(&m->rd);
    m->bitrate_code = 6;
    double now = sim_time(s);
    for (int k = 0; k < N_NODES; k++) {
        boot(m, k, 1); /* power-on: the adapter is closed, nobody sees the boot-up */
    }
    m->next_odom = m->next_status = m->next_sonar = m->next_ir = now;
    return m;
}

void sim_labmate_destroy(sim_labmate *m)
{
    if (m) {
        free(m->out);
        free(m);
    }
}

void sim_labmate_set_log(sim_labmate *m, void (*log)(void *, double, const char *), void *user)
{
    m->log = log;
    m->log_user = user;
}

void sim_labmate_set_faults(sim_labmate *m, unsigned f)
{
    m->faults = f;
}

void sim_labmate_refuse_f(sim_labmate *m, unsigned n)
{
    m->refuse_f = n;
}

unsigned sim_labmate_faults(const sim_labmate *m)
{
    return m->faults;
}

sim_t *sim_labmate_sim(sim_labmate *m)
{
    return m->sim;
}

int sim_labmate_robot(const sim_labmate *m)
{
    return m->robot;
}

static int pc_heartbeat_ok(const sim_labmate *m)
{
    return m->pc_seen && sim_time(m->sim) - m->pc_last_hb <= m->def.pc_hb_timeout;
}

static void nmt(sim_labmate *m, uint8_t cmd, uint8_t target)
{
    for (int k = 0; k < N_NODES; k++) {
        if (target != 0 && target != node_id[k]) {
            continue;
        }
        uint8_t before = m->state[k];
        switch (cmd) {
        case LM_NMT_START: m->state[k] = LM_NMT_OPERATIONAL; break;
        case LM_NMT_STOP: m->state[k] = LM_NMT_STOPPED; break;
        case LM_NMT_ENTER_PREOP: m->state[k] = LM_NMT_PREOP; break;
        case LM_NMT_RESET_NODE: boot(m, k, 1); break;
        case LM_NMT_RESET_COMM: boot(m, k, 0); break;
        default: break;
        }
        if (m->state[k] != before) {
            logf_(m, "%s: %s -> %s", lm_node_name(node_id[k]), lm_nmt_state_name(before),
                  lm_nmt_state_name(m->state[k]));
        }
    }
}

/* A frame from the PC, on the bus: the nodes act on it. */
static void bus_rx(sim_labmate *m, const lm_frame *f)
{
    lm_msg msg;
    if (lm_decode(f, &msg) != LM_OK) {
        return;
    }
    double now = sim_time(m->sim);
    switch (msg.kind) {
    case LM_MSG_NMT:
        nmt(m, msg.nmt.cmd, msg.nmt.target);
        return;
    case LM_MSG_HEARTBEAT:
        if (msg.node == LM_NODE_PC) {
            if (!m->pc_seen) {
                logf_(m, "drive: the PC's heartbeat is here");
            }
            m->pc_seen = 1;
            m->pc_last_hb = now;
        }
        return;
    case LM_MSG_EMCY:
        if (msg.node != LM_NODE_PC) {
            return;
        }
        if (msg.emcy.code == LM_EMCY_ESTOP) {
            /* Latched in any state; reported once, when it latches, with the
             * PC's reason echoed. A repeat while latched is not answered. */
            if (!m->estop) {
                logf_(m, "drive: emergency stop from the PC (EMCY 0xFF01, reason %u)",
                      (unsigned)msg.emcy.msef[0]);
                m->stop_pending = 1;
                m->estop = 1;
                drive_emcy(m, LM_EMCY_ESTOP, msg.emcy.msef[0]);
            }
        } else if (msg.emcy.code == LM_EMCY_RESET) {
            if (m->state[ND_DRIVE] == LM_NMT_OPERATIONAL && pc_heartbeat_ok(m) &&
                (m->estop || m->pc_lost)) {
                logf_(m, "drive: error reset from the PC");
                m->estop = 0;
                m->pc_lost = 0;
                drive_emcy(m, LM_EMCY_RESET, 0);
            }
        }
        return;
    case LM_MSG_WHEEL_CMD:
        if (m->state[ND_DRIVE] != LM_NMT_OPERATIONAL) {
            return; /* PDOs are not processed outside operational */
        }
        m->wheel_cmds++;
        m->have_cmd = 1;
        m->last_cmd = now;
        if (m->cmd_timeout) {
            m->cmd_timeout = 0;
            drive_emcy(m, LM_EMCY_RESET, 0); /* the deadline miss is gone */
        }
        {
            double l = msg.wheel.left / 1000.0, r = msg.wheel.right / 1000.0;
            double wm = m->desc.wheel_max;
            m->limited = fabs(l) > wm || fabs(r) > wm;
            m->cmd_l = fmax(-wm, fmin(wm, l));
            m->cmd_r = fmax(-wm, fmin(wm, r));
        }
        return;
    default:
        return;
    }
}

/* One line (or BEL) from the PC to the adapter. */
static void adapter_event(sim_labmate *m, const lm_sl_event *ev)
{
    char buf[16];
    switch (ev->kind) {
    case LM_SL_FRAME:
        if (!m->open || m->listen_only || (m->faults & SIM_LM_BUS_OFF)) {
            m->refused++;
            out_str(m, "\a");
            return;
        }
        m->frames_from_pc++;
        out_str(m, (ev->frame.flags & LM_FRAME_EXT) ? "Z\r" : "z\r");
        bus_rx(m, &ev->frame);
        return;
    case LM_SL_COMMAND:
        switch (ev->cmd) {
        case 'S':
            if (m->open) {
                out_str(m, "\a");
            } else {
                m->bitrate_code = ev->arg;
                out_str(m, "\r");
            }
            return;
        case 'O':
        case 'L':
            if (m->open) {
                out_str(m, "\a");
            } else {
                m->open = 1;
                m->listen_only = ev->cmd == 'L';
                m->overrun = 0;
                out_str(m, "\r");
                logf_(m, "adapter: channel open at %u bit/s%s",
                      (unsigned)lm_sl_bitrate(m->bitrate_code),
                      m->listen_only ? ", listen only" : "");
            }
            return;
        case 'C':
            if (!m->open) {
                out_str(m, "\a");
            } else {
                m->open = 0;
                out_str(m, "\r");
                logf_(m, "adapter: channel closed");
            }
            return;
        case 'F':
            if (!m->open || m->refuse_f > 0) {
                if (m->open) {
                    m->refuse_f--;
                }
                out_str(m, "\a");
                return;
            } else {
                unsigned fl = 0;
                if (m->faults & SIM_LM_BUS_PASSIVE) {
                    fl |= LM_SL_FLAG_PASSIVE | LM_SL_FLAG_WARNING;
                }
                if (m->faults & SIM_LM_BUS_OFF) {
                    fl |= LM_SL_FLAG_BUS_ERROR | LM_SL_FLAG_PASSIVE | LM_SL_FLAG_WARNING;
                }
                if (m->overrun) {
                    fl |= LM_SL_FLAG_OVERRUN;
                    m->overrun = 0;
                }
                snprintf(buf, sizeof buf, "F%02X\r", fl);
                out_str(m, buf);
                if (m->faults & SIM_LM_EXTRA_STATUS) {
                    out_str(m, "F20\r"); /* a second answer nobody asked for */
                    m->unprompted_at = sim_time(m->sim) + 0.1;
                }
            }
            return;
        case 'Z':
            m->timestamps = ev->arg == 1;
            out_str(m, "\r");
            return;
        case 'V':
            out_str(m, "V1013\r");
            return;
        case 'N':
            out_str(m, "NLM01\r");
            return;
        default:
            out_str(m, "\a");
            return;
        }
    case LM_SL_OK:
    case LM_SL_ERROR:
        return; /* an empty line, a stray BEL: nothing to answer */
    case LM_SL_BAD:
        m->bad_lines++;
        out_str(m, "\a");
        return;
    default:
        m->bad_lines++;
        out_str(m, "\a"); /* an adapter's answer sent to the adapter */
        return;
    }
}

void sim_labmate_input(sim_labmate *m, const uint8_t *buf, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        lm_sl_event ev;
        if (lm_sl_feed(&m->rd, buf[i], &ev)) {
            adapter_event(m, &ev);
        }
    }
}

size_t sim_labmate_output(sim_labmate *m, uint8_t *buf, size_t max)
{
    size_t n = m->out_len < max ? m->out_len : max;
    memcpy(buf, m->out, n);
    memmove(m->out, m->out + n, m->out_len - n);
    m->out_len -= n;
    return n;
}

size_t sim_labmate_pending(const sim_labmate *m)
{
    return m->out_len;
}

const uint8_t *sim_labmate_out_peek(const sim_labmate *m, size_t *n)
{
    *n = m->out_len;
    return m->out;
}

void sim_labmate_out_consume(sim_labmate *m, size_t n)
{
    if (n > m->out_len) {
        n = m->out_len;
    }
    memmove(m->out, m->out + n, m->out_len - n);
    m->out_len -= n;
}

static uint8_t drive_status(const sim_labmate *m, int enabled)
{
    uint8_t s = 0;
    if (enabled) {
        s |= LM_DRV_ENABLED;
    }
    if (m->estop) {
        s |= LM_DRV_ESTOP;
    }
    if (m->cmd_timeout) {
        s |= LM_DRV_CMD_TIMEOUT;
    }
    if (m->pc_lost) {
        s |= LM_DRV_PC_LOST;
    }
    if (m->limited) {
        s |= LM_DRV_LIMITED;
    }
    if (m->moving) {
        s |= LM_DRV_MOVING;
    }
    return s;
}

static int drive_enabled(const sim_labmate *m)
{
    return m->state[ND_DRIVE] == LM_NMT_OPERATIONAL && !m->estop && !m->pc_lost &&
           pc_heartbeat_ok(m) && m->have_cmd && !m->cmd_timeout;
}

/* Measured wheel travel for d metres turned (the world's odometry errors). */
static double measure(sim_labmate *m, double d)
{
    double meas = d;
    if (m->pose.odo_slip > 0) {
        meas *= 1.0 + m->pose.odo_slip * fabs(sim_rng_gauss(&m->rng));
    }
    if (m->pose.odo_noise > 0) {
        meas += m->pose.odo_noise * sqrt(fabs(d)) * sim_rng_gauss(&m->rng);
    }
    return meas;
}

static int32_t counts(double travel)
{
    double c = fmod(floor(travel / LM_TRAVEL_UNIT + 0.5), 4294967296.0);
    if (c < 0) {
        c += 4294967296.0;
    }
    uint32_t u = (uint32_t)c;
    return u < 0x80000000u ? (int32_t)u : (int32_t)((int64_t)u - 4294967296LL);
}

static void send_sensors(sim_labmate *m, int sonar, int ir)
{
    hal_frame f;
    if (sim_frame(m->sim, m->robot, &f) != HAL_OK) {
        return;
    }
    if (sonar) {
        m->sonar_cycle++;
        for (int b = 0; b < LM_SONAR_BANKS; b++) {
            lm_msg msg = {.kind = LM_MSG_SONAR, .node = LM_NODE_SONAR};
            msg.sonar.bank = (uint8_t)b;
            msg.sonar.cycle = m->sonar_cycle;
            for (int i = 0; i < LM_PER_BANK; i++) {
                msg.sonar.mm[i] = lm_range_to_mm(f.range[m->sonar_idx[LM_PER_BANK * b + i]]);
            }
            tx_msg(m, &msg);
        }
    }
    if (ir) {
        m->ir_cycle++;
        for (int b = 0; b < LM_IR_BANKS; b++) {
            lm_msg msg = {.kind = LM_MSG_IR, .node = LM_NODE_IO};
            msg.ir.bank = (uint8_t)b;
            msg.ir.cycle = m->ir_cycle;
            msg.ir.bumpers = (uint8_t)(f.bumpers & 0x03u);
            if (m->faults & SIM_LM_BUMPER_HELD) {
                msg.ir.bumpers |= 0x01u;
            }
            for (int i = 0; i < LM_PER_BANK; i++) {
                msg.ir.mm[i] = lm_range_to_mm(f.range[m->ir_idx[LM_PER_BANK * b + i]]);
            }
            tx_msg(m, &msg);
        }
    }
}

/* The injected line noise that falls due (SIM_LM_FORGE_LF, SIM_LM_EXTRA_STATUS). */
static void inject_noise(sim_labmate *m, double now)
{
    if (!m->open) {
        return;
    }
    if ((m->faults & SIM_LM_FORGE_LF) && now + 1e-9 >= m->next_forge) {
        m->next_forge = now + 0.25;
        out_str(m, "t12\nt70217F\r");
    }
    if (m->unprompted_at > 0 && now + 1e-9 >= m->unprompted_at) {
        m->unprompted_at = 0;
        if (m->faults & SIM_LM_EXTRA_STATUS) {
            out_str(m, "F20\r");
        }
    }
}

void sim_labmate_step(sim_labmate *m)
{
    double now = sim_time(m->sim);
    /* The drive's watchdogs. */
    if (m->pc_seen && !m->pc_lost && now - m->pc_last_hb > m->def.pc_hb_timeout) {
        m->pc_lost = 1;
        m->stop_pending = 1;
        logf_(m, "drive: the PC's heartbeat is lost: stopping");
        drive_emcy(m, LM_EMCY_HEARTBEAT, LM_NODE_PC);
    }
    if (m->have_cmd && !m->cmd_timeout && now - m->last_cmd > m->def.cmd_timeout) {
        m->cmd_timeout = 1;
        if (m->state[ND_DRIVE] == LM_NMT_OPERATIONAL) {
            drive_emcy(m, LM_EMCY_RPDO_TIMEOUT, 0);
        }
    }
    int enabled = drive_enabled(m);
    double tl = enabled ? m->cmd_l : 0.0, tr = enabled ? m->cmd_r : 0.0;
    if (tl == 0.0 && tr == 0.0 && m->moving) {
        m->stop_pending = 1; /* "at rest" is logged when the wheels stop */
    }
    hal_cmd c = {0.5 * (tl + tr), (tr - tl) / m->desc.wheel_base};
    sim_set_cmd(m->sim, m->robot, &c);
    sim_step(m->sim, m->def.step);
    now = sim_time(m->sim);

    /* The encoders count how far the wheels really rolled: against a wall
     * they stand, whatever the motors do. */
    double l, r, ml, mr;
    sim_wheel_motion(m->sim, m->robot, &l, &r);
    m->travel_l += measure(m, 0.5 * (l + m->prev_l) * m->def.step);
    m->travel_r += measure(m, 0.5 * (r + m->prev_r) * m->def.step);
    m->prev_l = l;
    m->prev_r = r;
    sim_wheel_speeds(m->sim, m->robot, &ml, &mr);
    int moving = ml != 0.0 || mr != 0.0; /* the simulator's ramp ends exactly at 0 */
    if (m->moving && !moving && m->stop_pending) {
        logf_(m, "drive: at rest");
        m->stop_pending = 0;
    }
    m->moving = moving;

    /* The nodes' frames that fall due. */
    for (int k = 0; k < N_NODES; k++) {
        if (now + 1e-9 >= m->next_hb[k]) {
            m->next_hb[k] += m->def.hb_period;
            if (m->next_hb[k] <= now) {
                m->next_hb[k] = now + m->def.hb_period;
            }
            if (k == ND_DRIVE && (m->faults & SIM_LM_DROP_DRIVE_HB)) {
                continue;
            }
            lm_frame f = lm_heartbeat(node_id[k], m->state[k]);
            bus_tx(m, &f);
        }
    }
    int drive_op = m->state[ND_DRIVE] == LM_NMT_OPERATIONAL;
    if (now + 1e-9 >= m->next_odom) {
        m->next_odom = fmax(m->next_odom + m->def.odom_period, now - 1e-9);
        if (drive_op) {
            lm_msg msg = {.kind = LM_MSG_ODOM, .node = LM_NODE_DRIVE};
            msg.odom.left = counts(m->travel_l);
            msg.odom.right = counts(m->travel_r);
            tx_msg(m, &msg);
        }
    }
    if (now + 1e-9 >= m->next_status) {
        m->next_status = fmax(m->next_status + m->def.status_period, now - 1e-9);
        if (drive_op) {
            lm_msg msg = {.kind = LM_MSG_DRIVE_STATUS, .node = LM_NODE_DRIVE};
            msg.drive.left = lm_speed_to_mm_s(l);
            msg.drive.right = lm_speed_to_mm_s(r);
            msg.drive.status = drive_status(m, drive_enabled(m));
            msg.drive.err_reg = drive_err_reg(m);
            tx_msg(m, &msg);
        }
    }
    int sonar = 0, ir = 0;
    if (now + 1e-9 >= m->next_sonar) {
        m->next_sonar = fmax(m->next_sonar + m->def.sonar_period, now - 1e-9);
        sonar = m->state[ND_SONAR] == LM_NMT_OPERATIONAL;
    }
    if (now + 1e-9 >= m->next_ir) {
        m->next_ir = fmax(m->next_ir + m->def.ir_period, now - 1e-9);
        ir = m->state[ND_IO] == LM_NMT_OPERATIONAL;
    }
    if ((sonar || ir) && !(m->faults & SIM_LM_SENSORS_MUTE)) {
        send_sensors(m, sonar, ir);
    }
    inject_noise(m, now);
}

void sim_labmate_get_status(const sim_labmate *m, sim_labmate_status *st)
{
    memset(st, 0, sizeof *st);
    st->channel_open = m->open;
    st->bitrate_code = m->bitrate_code;
    st->drive_state = m->state[ND_DRIVE];
    int en = drive_enabled(m);
    st->drive_status = drive_status(m, en);
    st->pc_heartbeat = pc_heartbeat_ok(m);
    st->target_l = en ? m->cmd_l : 0.0;
    st->target_r = en ? m->cmd_r : 0.0;
    st->wheel_l = m->prev_l;
    st->wheel_r = m->prev_r;
    st->frames_to_pc = m->frames_to_pc;
    st->frames_from_pc = m->frames_from_pc;
    st->wheel_cmds = m->wheel_cmds;
    st->refused = m->refused;
    st->bad_lines = m->bad_lines;
    st->dropped_bytes = m->dropped_bytes;
}
