/* lm_codec.c: Labmate CAN messages <-> frames (lm_codec.h, docs/labmate-can.md). */
#include "hal/labmate/lm_codec.h"

#include <math.h>
#include <string.h>

const char *lm_strerror(int rc)
{
    switch (rc) {
    case LM_OK: return "ok";
    case LM_E_UNKNOWN: return "an identifier not used on the Labmate bus";
    case LM_E_DLC: return "wrong data length for the identifier";
    case LM_E_FORMAT: return "an extended or remote frame, or a value out of range";
    case LM_E_ARG: return "a field out of range";
    }
    return "unknown error";
}

static void put16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static void put32(uint8_t *p, uint32_t v)
{
    for (int i = 0; i < 4; i++) {
        p[i] = (uint8_t)((v >> (8 * i)) & 0xFFu);
    }
}

static uint16_t get16(const uint8_t *p)
{
    return (uint16_t)(p[0] | (p[1] << 8));
}

static uint32_t get32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

/* Two's complement without implementation-defined conversions. */
static int16_t s16(uint16_t v)
{
    return v < 0x8000u ? (int16_t)v : (int16_t)((int32_t)v - 65536);
}

static int32_t s32(uint32_t v)
{
    return v < 0x80000000u ? (int32_t)v : (int32_t)((int64_t)v - 4294967296LL);
}

static int hb_state_ok(uint8_t s)
{
    return s == LM_NMT_BOOTUP || s == LM_NMT_STOPPED || s == LM_NMT_OPERATIONAL || s == LM_NMT_PREOP;
}

static int nmt_cmd_ok(uint8_t c)
{
    return c == LM_NMT_START || c == LM_NMT_STOP || c == LM_NMT_ENTER_PREOP ||
           c == LM_NMT_RESET_NODE || c == LM_NMT_RESET_COMM;
}

int lm_encode(const lm_msg *m, lm_frame *f)
{
    memset(f, 0, sizeof *f);
    if (!m) {
        return LM_E_ARG;
    }
    switch (m->kind) {
    case LM_MSG_NMT:
        if (!nmt_cmd_ok(m->nmt.cmd) || m->nmt.target > 127) {
            break;
        }
        f->id = LM_ID_NMT;
        f->dlc = 2;
        f->data[0] = m->nmt.cmd;
        f->data[1] = m->nmt.target;
        return LM_OK;
    case LM_MSG_SYNC:
        f->id = LM_ID_SYNC;
        f->dlc = m->sync.has_counter ? 1 : 0;
        f->data[0] = m->sync.has_counter ? m->sync.counter : 0;
        return LM_OK;
    case LM_MSG_EMCY:
        if (m->node < 1 || m->node > 127) {
            break;
        }
        f->id = LM_ID_EMCY(m->node);
        f->dlc = 8;
        put16(f->data, m->emcy.code);
        f->data[2] = m->emcy.reg;
        memcpy(f->data + 3, m->emcy.msef, 5);
        return LM_OK;
    case LM_MSG_HEARTBEAT:
        if (m->node < 1 || m->node > 127 || !hb_state_ok(m->hb.state)) {
            break;
        }
        f->id = LM_ID_HEARTBEAT(m->node);
        f->dlc = 1;
        f->data[0] = m->hb.state;
        return LM_OK;
    case LM_MSG_WHEEL_CMD:
        f->id = LM_ID_WHEEL_CMD;
        f->dlc = 4;
        put16(f->data, (uint16_t)m->wheel.left);
        put16(f->data + 2, (uint16_t)m->wheel.right);
        return LM_OK;
    case LM_MSG_ODOM:
        f->id = LM_ID_ODOM;
        f->dlc = 8;
        put32(f->data, (uint32_t)m->odom.left);
        put32(f->data + 4, (uint32_t)m->odom.right);
        return LM_OK;
    case LM_MSG_DRIVE_STATUS:
        f->id = LM_ID_DRIVE_STATUS;
        f->dlc = 6;
        put16(f->data, (uint16_t)m->drive.left);
        put16(f->data + 2, (uint16_t)m->drive.right);
        f->data[4] = m->drive.status;
        f->data[5] = m->drive.err_reg;
        return LM_OK;
    case LM_MSG_SONAR:
        if (m->sonar.bank >= LM_SONAR_BANKS) {
            break;
        }
        f->id = LM_ID_SONAR(m->sonar.bank);
        f->dlc = 7;
        f->data[0] = m->sonar.cycle;
        for (int i = 0; i < LM_PER_BANK; i++) {
            put16(f->data + 1 + 2 * i, m->sonar.mm[i]);
        }
        return LM_OK;
    case LM_MSG_IR:
        if (m->ir.bank >= LM_IR_BANKS) {
            break;
        }
        f->id = LM_ID_IR(m->ir.bank);
        f->dlc = 8;
        f->data[0] = m->ir.cycle;
        f->data[1] = m->ir.bumpers;
        for (int i = 0; i < LM_PER_BANK; i++) {
            put16(f->data + 2 + 2 * i, m->ir.mm[i]);
        }
        return LM_OK;
    }
    memset(f, 0, sizeof *f);
    return LM_E_ARG;
}

/* The sonar bank an identifier carries, or -1. */
static int sonar_bank(uint32_t id)
{
    for (int b = 0; b < LM_SONAR_BANKS; b++) {
        if (id == LM_ID_SONAR(b)) {
            return b;
        }
    }
    return -1;
}

static int ir_bank(uint32_t id)
{
    for (int b = 0; b < LM_IR_BANKS; b++) {
        if (id == LM_ID_IR(b)) {
            return b;
        }
    }
    return -1;
}

static int need(const lm_frame *f, uint8_t dlc, lm_msg *m)
{
    if (f->dlc != dlc) {
        memset(m, 0, sizeof *m);
        return LM_E_DLC;
    }
    return LM_OK;
}

/* The CANopen services: NMT, SYNC, EMCY, heartbeats; LM_E_UNKNOWN for
 * any other identifier (m untouched). */
static int decode_canopen(const lm_frame *f, lm_msg *m)
{
    const uint8_t *d = f->data;
    int rc;
    if (f->id == LM_ID_NMT) {
        if ((rc = need(f, 2, m)) != LM_OK) {
            return rc;
        }
        if (!nmt_cmd_ok(d[0]) || d[1] > 127) {
            return LM_E_FORMAT;
        }
        m->kind = LM_MSG_NMT;
        m->node = LM_NODE_PC;
        m->nmt.cmd = d[0];
        m->nmt.target = d[1];
        return LM_OK;
    }
    if (f->id == LM_ID_SYNC) {
        if (f->dlc > 1) {
            return LM_E_DLC;
        }
        m->kind = LM_MSG_SYNC;
        m->sync.has_counter = f->dlc;
        m->sync.counter = f->dlc ? d[0] : 0;
        return LM_OK;
    }
    if (f->id > 0x080u && f->id <= 0x0FFu) {
        if ((rc = need(f, 8, m)) != LM_OK) {
            return rc;
        }
        m->kind = LM_MSG_EMCY;
        m->node = (uint8_t)(f->id - 0x080u);
        m->emcy.code = get16(d);
        m->emcy.reg = d[2];
        memcpy(m->emcy.msef, d + 3, 5);
        return LM_OK;
    }
    if (f->id > 0x700u && f->id <= 0x77Fu) {
        if ((rc = need(f, 1, m)) != LM_OK) {
            return rc;
        }
        if (!hb_state_ok(d[0])) {
            return LM_E_FORMAT;
        }
        m->kind = LM_MSG_HEARTBEAT;
        m->node = (uint8_t)(f->id - 0x700u);
        m->hb.state = d[0];
        return LM_OK;
    }
    return LM_E_UNKNOWN;
}

/* The robot's process data: wheels, odometry, drive status, sonar and IR
 * banks; LM_E_UNKNOWN for any other identifier (m untouched). */
static int decode_pdo(const lm_frame *f, lm_msg *m)
{
    const uint8_t *d = f->data;
    int rc;
    int b;
    if (f->id == LM_ID_WHEEL_CMD) {
        if ((rc = need(f, 4, m)) != LM_OK) {
            return rc;
        }
        m->kind = LM_MSG_WHEEL_CMD;
        m->node = LM_NODE_PC;
        m->wheel.left = s16(get16(d));
        m->wheel.right = s16(get16(d + 2));
        return LM_OK;
    }
    if (f->id == LM_ID_ODOM) {
        if ((rc = need(f, 8, m)) != LM_OK) {
            return rc;
        }
        m->kind = LM_MSG_ODOM;
        m->node = LM_NODE_DRIVE;
        m->odom.left = s32(get32(d));
        m->odom.right = s32(get32(d + 4));
        return LM_OK;
    }
    if (f->id == LM_ID_DRIVE_STATUS) {
        if ((rc = need(f, 6, m)) != LM_OK) {
            return rc;
        }
        m->kind = LM_MSG_DRIVE_STATUS;
        m->node = LM_NODE_DRIVE;
        m->drive.left = s16(get16(d));
        m->drive.right = s16(get16(d + 2));
        m->drive.status = d[4];
        m->drive.err_reg = d[5];
        return LM_OK;
    }
    if ((b = sonar_bank(f->id)) >= 0) {
        if ((rc = need(f, 7, m)) != LM_OK) {
            return rc;
        }
        m->kind = LM_MSG_SONAR;
        m->node = LM_NODE_SONAR;
        m->sonar.bank = (uint8_t)b;
        m->sonar.cycle = d[0];
        for (int i = 0; i < LM_PER_BANK; i++) {
            m->sonar.mm[i] = get16(d + 1 + 2 * i);
        }
        return LM_OK;
    }
    if ((b = ir_bank(f->id)) >= 0) {
        if ((rc = need(f, 8, m)) != LM_OK) {
            return rc;
        }
        m->kind = LM_MSG_IR;
        m->node = LM_NODE_IO;
        m->ir.bank = (uint8_t)b;
        m->ir.cycle = d[0];
        m->ir.bumpers = d[1];
        for (int i = 0; i < LM_PER_BANK; i++) {
            m->ir.mm[i] = get16(d + 2 + 2 * i);
        }
        return LM_OK;
    }
    return LM_E_UNKNOWN;
}

int lm_decode(const lm_frame *f, lm_msg *m)
{
    memset(m, 0, sizeof *m);
    if (!f) {
        return LM_E_ARG;
    }
    if (f->flags & (LM_FRAME_EXT | LM_FRAME_RTR)) {
        /* Nothing on this bus is extended or remote (CANopen's RTR node
         * guarding is not used: heartbeats replace it). */
        return (f->flags & LM_FRAME_EXT) ? LM_E_UNKNOWN : LM_E_FORMAT;
    }
    if (f->id > 0x7FFu || f->dlc > 8) {
        return LM_E_FORMAT;
    }
    int rc = decode_canopen(f, m);
    return rc != LM_E_UNKNOWN ? rc : decode_pdo(f, m);
}

lm_frame lm_nmt(uint8_t cmd, uint8_t target)
{
    lm_msg m = {.kind = LM_MSG_NMT, .node = LM_NODE_PC};
    m.nmt.cmd = cmd;
    m.nmt.target = target;
    lm_frame f;
    (void)lm_encode(&m, &f);
    return f;
}

lm_frame lm_heartbeat(uint8_t node, uint8_t state)
{
    lm_msg m = {.kind = LM_MSG_HEARTBEAT, .node = node};
    m.hb.state = state;
    lm_frame f;
    (void)lm_encode(&m, &f);
    return f;
}

lm_frame lm_emcy(uint8_t node, uint16_t code, uint8_t reg, uint8_t info)
{
    lm_msg m = {.kind = LM_MSG_EMCY, .node = node};
    m.emcy.code = code;
    m.emcy.reg = reg;
    m.emcy.msef[0] = info;
    lm_frame f;
    (void)lm_encode(&m, &f);
    return f;
}

lm_frame lm_wheel_cmd(int16_t left, int16_t right)
{
    lm_msg m = {.kind = LM_MSG_WHEEL_CMD, .node = LM_NODE_PC};
    m.wheel.left = left;
    m.wheel.right = right;
    lm_frame f;
    (void)lm_encode(&m, &f);
    return f;
}

uint16_t lm_range_to_mm(double m)
{
    if (!(m < INFINITY) || isnan(m)) {
        return LM_RANGE_NO_ECHO;
    }
    if (m <= 0.0) {
        return 0;
    }
    double mm = floor(m * 1000.0 + 0.5);
    if (mm > (double)LM_RANGE_MAX_MM) {
        return LM_RANGE_NO_ECHO;
    }
    return (uint16_t)mm;
}

double lm_range_from_mm(uint16_t mm)
{
    if (mm > LM_RANGE_MAX_MM) {
        return INFINITY;
    }
    return (double)mm / 1000.0;
}

int16_t lm_speed_to_mm_s(double v)
{
    if (isnan(v)) {
        return 0;
    }
    double mm = floor(v * 1000.0 + 0.5);
    if (mm > 32767.0) {
        return 32767;
    }
    if (mm < -32768.0) {
        return -32768;
    }
    return (int16_t)mm;
}

int32_t lm_travel_delta(int32_t now, int32_t before)
{
    return s32((uint32_t)now - (uint32_t)before);
}

const char *lm_nmt_state_name(uint8_t s)
{
    switch (s) {
    case LM_NMT_BOOTUP: return "boot-up";
    case LM_NMT_STOPPED: return "stopped";
    case LM_NMT_OPERATIONAL: return "operational";
    case LM_NMT_PREOP: return "pre-operational";
    }
    return "?";
}

const char *lm_node_name(uint8_t node)
{
    switch (node) {
    case LM_NODE_PC: return "robot PC";
    case LM_NODE_DRIVE: return "drive controller";
    case LM_NODE_SONAR: return "sonar controller";
    case LM_NODE_IO: return "IR/bumper controller";
    }
    return "node";
}

const char *lm_emcy_name(uint16_t code)
{
    switch (code) {
    case LM_EMCY_RESET: return "error reset";
    case LM_EMCY_GENERIC: return "generic error";
    case LM_EMCY_OVERCURRENT: return "motor overcurrent";
    case LM_EMCY_HARDWARE: return "transducer fault";
    case LM_EMCY_CAN_OVERRUN: return "CAN overrun (frames lost)";
    case LM_EMCY_CAN_PASSIVE: return "CAN error passive";
    case LM_EMCY_HEARTBEAT: return "heartbeat lost";
    case LM_EMCY_BUS_OFF_RECOVERED: return "recovered from bus off";
    case LM_EMCY_RPDO_TIMEOUT: return "wheel command deadline missed";
    case LM_EMCY_ESTOP: return "emergency stop";
    }
    return "error";
}
