/*
 * test_labmate_engine.c: the PC's side of the Labmate bus (lm_engine.h) on
 * a synthetic clock: start-up (NMT, heartbeats, readiness), frame assembly,
 * odometry, and the faults that stop the robot (an emergency-stop frame,
 * then zero speed) and their recovery. No real time passes.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "hal/labmate/lm_engine.h"
#include "hal/hal_robot.h"

enum { DROP_DRIVE_HB = 1, DROP_SONAR = 2, DROP_IR = 4, DROP_ODOM = 8, DROP_ALL_HB = 16 };

/* A stand-in for the robot's nodes, every 10 ms of synthetic time. */
typedef struct {
    double t;
    long k;
    unsigned drop;
    uint8_t state[3]; /* drive, sonar, IO heartbeat states */
    uint8_t sc, ic;
    int32_t l, r;     /* odometry counts */
    int32_t dl, dr;   /* counts per odometry report */
    uint16_t sonar_mm[LM_N_SONAR], ir_mm[LM_N_IR];
    uint8_t bumpers, drv_status;
} feeder;

static lm_frame encode(const lm_msg *m)
{
    lm_frame f;
    assert_int_equal(lm_encode(m, &f), LM_OK);
    return f;
}

static void feed_sonar(lm_engine *e, feeder *fd, uint8_t cycle, int banks)
{
    for (int b = 0; b < banks; b++) {
        lm_msg m = {.kind = LM_MSG_SONAR, .node = LM_NODE_SONAR};
        m.sonar.bank = (uint8_t)b;
        m.sonar.cycle = cycle;
        for (int i = 0; i < 3; i++) {
            m.sonar.mm[i] = fd->sonar_mm[3 * b + i];
        }
        lm_frame f = encode(&m);
        lm_eng_rx(e, &f, fd->t);
    }
}

static void feed_ir(lm_engine *e, feeder *fd, uint8_t cycle)
{
    for (int b = 0; b < 4; b++) {
        lm_msg m = {.kind = LM_MSG_IR, .node = LM_NODE_IO};
        m.ir.bank = (uint8_t)b;
        m.ir.cycle = cycle;
        m.ir.bumpers = fd->bumpers;
        for (int i = 0; i < 3; i++) {
            m.ir.mm[i] = fd->ir_mm[3 * b + i];
        }
        lm_frame f = encode(&m);
        lm_eng_rx(e, &f, fd->t);
    }
}

/* 10 ms: the nodes' frames that fall due, then a poll. */
static void step(lm_engine *e, feeder *fd)
{
    fd->t += 0.01;
    fd->k++;
    static const uint8_t ids[3] = {LM_NODE_DRIVE, LM_NODE_SONAR, LM_NODE_IO};
    if (fd->k % 10 == 0 && !(fd->drop & DROP_ALL_HB)) {
        for (int i = 0; i < 3; i++) {
            if (i == 0 && (fd->drop & DROP_DRIVE_HB)) {
                continue;
            }
            lm_frame f = lm_heartbeat(ids[i], fd->state[i]);
            lm_eng_rx(e, &f, fd->t);
        }
        lm_msg m = {.kind = LM_MSG_DRIVE_STATUS, .node = LM_NODE_DRIVE};
        m.drive.status = fd->drv_status;
        lm_frame f = encode(&m);
        lm_eng_rx(e, &f, fd->t);
    }
    if (fd->k % 2 == 0 && !(fd->drop & DROP_ODOM)) {
        fd->l = (int32_t)((uint32_t)fd->l + (uint32_t)fd->dl); /* wraps like the drive's */
        fd->r = (int32_t)((uint32_t)fd->r + (uint32_t)fd->dr);
        lm_msg m = {.kind = LM_MSG_ODOM, .node = LM_NODE_DRIVE};
        m.odom.left = fd->l;
        m.odom.right = fd->r;
        lm_frame f = encode(&m);
        lm_eng_rx(e, &f, fd->t);
    }
    if (fd->k % 5 == 0 && !(fd->drop & DROP_IR)) {
        feed_ir(e, fd, ++fd->ic);
    }
    if (fd->k % 10 == 0 && !(fd->drop & DROP_SONAR)) {
        feed_sonar(e, fd, ++fd->sc, 8);
    }
    lm_eng_poll(e, fd->t);
}

static void feeder_init(feeder *fd)
{
    memset(fd, 0, sizeof *fd);
    for (int i = 0; i < 3; i++) {
        fd->state[i] = LM_NMT_OPERATIONAL;
    }
    for (int i = 0; i < LM_N_SONAR; i++) {
        fd->sonar_mm[i] = (uint16_t)(1000 + i);
    }
    for (int i = 0; i < LM_N_IR; i++) {
        fd->ir_mm[i] = (uint16_t)(500 + i);
    }
}

static int drain(lm_engine *e, lm_frame *out, int max)
{
    int n = 0;
    lm_frame f;
    while (lm_eng_pop_tx(e, &f)) {
        if (n < max) {
            out[n++] = f;
        }
    }
    return n;
}

static int count_id(const lm_frame *f, int n, uint32_t id)
{
    int c = 0;
    for (int i = 0; i < n; i++) {
        c += f[i].id == id;
    }
    return c;
}

/* Ready and armed at t = 0.3. */
static void up(lm_engine *e, feeder *fd)
{
    feeder_init(fd);
    lm_eng_init(e, NULL, 0.0);
    lm_eng_start(e, 0.0);
    while (!lm_eng_ready(e)) {
        step(e, fd);
        assert_true(fd->t < 1.0);
    }
    lm_eng_arm(e, fd->t);
    lm_frame f[64];
    drain(e, f, 64);
}

static void test_start_up(void **state)
{
    (void)state;
    lm_engine e;
    lm_eng_init(&e, NULL, 0.0);
    lm_eng_start(&e, 0.0);
    lm_frame f[64];
    int n = drain(&e, f, 64);
    assert_int_equal(n, 2);
    assert_int_equal(f[0].id, 0x000);
    assert_int_equal(f[0].data[0], LM_NMT_START);
    assert_int_equal(f[0].data[1], 0); /* all nodes */
    assert_int_equal(f[1].id, 0x701);
    assert_int_equal(f[1].data[0], LM_NMT_OPERATIONAL);
    char why[192];
    lm_eng_not_ready(&e, why, sizeof why);
    assert_string_equal(why, "no heartbeat from the drive controller (node 2)");
    /* The nodes come up pre-operational: NMT start again, to each of them. */
    feeder fd;
    feeder_init(&fd);
    for (int i = 0; i < 3; i++) {
        fd.state[i] = LM_NMT_PREOP;
    }
    for (int i = 0; i < 100; i++) {
        step(&e, &fd);
    }
    n = drain(&e, f, 64);
    assert_true(count_id(f, n, 0x000) >= 3);
    int to_drive = 0;
    for (int i = 0; i < n; i++) {
        to_drive += f[i].id == 0 && f[i].data[0] == LM_NMT_START && f[i].data[1] == 2;
    }
    assert_true(to_drive >= 1);
    assert_false(lm_eng_ready(&e));
    lm_eng_not_ready(&e, why, sizeof why);
    assert_string_equal(why, "the drive controller (node 2) stays pre-operational after NMT start");
    /* Not armed yet: no emergency stop for a robot that has not moved. */
    assert_int_equal(count_id(f, n, 0x081), 0);
    for (int i = 0; i < 3; i++) {
        fd.state[i] = LM_NMT_OPERATIONAL;
    }
    for (int i = 0; i < 20; i++) {
        step(&e, &fd);
    }
    assert_true(lm_eng_ready(&e));
    lm_eng_not_ready(&e, why, sizeof why);
    assert_string_equal(why, "ready");
    /* Arming clears latches a previous session left in the drive. */
    drain(&e, f, 64);
    lm_eng_arm(&e, fd.t);
    n = drain(&e, f, 64);
    assert_int_equal(f[0].id, 0x081);
    assert_int_equal(f[0].data[0], 0x00);
    assert_int_equal(f[0].data[1], 0x00);
    assert_int_equal(f[1].id, LM_ID_WHEEL_CMD);
}

static void test_heartbeat_rate(void **state)
{
    (void)state;
    lm_engine e;
    feeder fd;
    up(&e, &fd);
    lm_frame f[512];
    int hb = 0;
    for (int i = 0; i < 1000; i++) { /* 10 s */
        step(&e, &fd);
        int n = drain(&e, f, 512);
        hb += count_id(f, n, 0x701);
    }
    assert_true(hb >= 99 && hb <= 101); /* every 0.1 s of the caller's clock */
}

static void test_frames(void **state)
{
    (void)state;
    lm_engine e;
    feeder fd;
    up(&e, &fd);
    hal_frame hf;
    fd.sonar_mm[5] = LM_RANGE_NO_ECHO;
    fd.ir_mm[11] = LM_RANGE_FAULT;
    fd.bumpers = 0x02 | 0x80; /* rear bumper, and a bit that is not a bumper */
    /* Run until a scan taken after the changes. */
    int got = 0;
    for (int i = 0; i < 30 && !got; i++) {
        step(&e, &fd);
        if (lm_eng_take_frame(&e, &hf) && fd.k % 10 == 0) {
            got = hf.range[5] == HAL_NO_ECHO;
        }
    }
    assert_true(got);
    assert_int_equal(hf.n_ranges, 38);
    assert_true(fabs(hf.range[0] - 1.000) < 1e-12);
    assert_true(fabs(hf.range[23] - 1.023) < 1e-12);
    assert_true(fabs(hf.range[24] - 0.500) < 1e-12);
    assert_true(hal_no_echo(hf.range[35]));
    assert_true(hal_no_echo(hf.range[36]) && hal_no_echo(hf.range[37]));
    assert_int_equal(hf.bumpers, 0x02);
    assert_int_equal(hf.pose_source, HAL_POSE_ODOMETRY);
    /* One frame per scan. */
    assert_int_equal(lm_eng_take_frame(&e, &hf), 0);

    /* 7 banks of a cycle: no frame; a late bank of an older cycle: ignored. */
    uint32_t seq = hf.seq;
    fd.drop = DROP_SONAR;
    step(&e, &fd);
    feed_sonar(&e, &fd, (uint8_t)(fd.sc + 1), 7);
    assert_int_equal(lm_eng_take_frame(&e, &hf), 0);
    fd.sonar_mm[0] = 4321;
    feed_sonar(&e, &fd, fd.sc, 8); /* the old cycle again, complete */
    assert_int_equal(lm_eng_take_frame(&e, &hf), 0);
    feed_sonar(&e, &fd, (uint8_t)(fd.sc + 2), 8); /* a newer cycle, complete */
    assert_int_equal(lm_eng_take_frame(&e, &hf), 1);
    assert_int_equal(hf.seq, seq + 1);
    assert_true(fabs(hf.range[0] - 4.321) < 1e-12);
}

static void test_odometry(void **state)
{
    (void)state;
    lm_engine e;
    feeder fd;
    up(&e, &fd);
    /* 1 mm per 20 ms on both wheels for 10 s: 0.5 m straight ahead. */
    fd.dl = fd.dr = 10;
    hal_frame hf;
    for (int i = 0; i < 1000; i++) {
        step(&e, &fd);
    }
    for (int i = 0; i < 10 && !lm_eng_take_frame(&e, &hf); i++) {
        step(&e, &fd);
    }
    assert_true(fabs(hf.x - 0.5) < 0.01);
    assert_true(fabs(hf.y) < 1e-9 && fabs(hf.theta) < 1e-9);
    assert_true(hf.pose_cov[0][0] > 0 && hf.pose_cov[2][2] > 0);
    /* A quarter turn in place: the wheels travel pi/4 * axle each way. */
    double arc = M_PI / 4 * e.robot.wheel_base;
    int reports = 100;
    fd.dl = -(int32_t)lround(arc / LM_TRAVEL_UNIT / reports);
    fd.dr = -fd.dl;
    double x0 = e.x;
    for (int i = 0; i < 2 * reports; i++) {
        step(&e, &fd);
    }
    assert_true(fabs(e.th - M_PI / 2) < 0.01);
    assert_true(fabs(e.x - x0) < 1e-3);
    /* The counters wrap: still forward travel. */
    fd.dl = fd.dr = 0;
    fd.l = INT32_MAX - 5;
    fd.r = INT32_MAX - 5;
    uint64_t jumps = e.n_odom_jumps;
    step(&e, &fd);
    step(&e, &fd); /* a jump from the old counts: not travel */
    assert_true(e.n_odom_jumps > jumps);
    double y0 = e.y;
    fd.dl = fd.dr = 20;
    for (int i = 0; i < 20; i++) {
        step(&e, &fd); /* crosses INT32_MAX */
    }
    assert_true(fd.l < 0);
    assert_true(fabs(e.y - y0 - 0.02) < 1e-3); /* 10 reports of 2 mm, heading +90 degrees */
}

/* Frames since the fault began: the emergency stop first, then zero speed. */
static void check_estop_then_zero(const lm_frame *f, int n, uint8_t reason)
{
    int es = -1, zero = -1;
    for (int i = 0; i < n; i++) {
        if (f[i].id == 0x081 && f[i].data[0] == 0x01 && f[i].data[1] == 0xFF && es < 0) {
            es = i;
            assert_int_equal(f[i].data[3], reason);
        }
        if (f[i].id == LM_ID_WHEEL_CMD && zero < 0 && es >= 0) {
            zero = i;
            assert_int_equal(f[i].data[0] | f[i].data[1] | f[i].data[2] | f[i].data[3], 0);
        }
    }
    assert_true(es >= 0);
    assert_true(zero > es);
}

static void test_drive_heartbeat_lost(void **state)
{
    (void)state;
    lm_engine e;
    feeder fd;
    up(&e, &fd);
    hal_cmd go = {0.4, 0.0};
    assert_int_equal(lm_eng_cmd(&e, &go), HAL_OK);
    lm_frame f[2048];
    int n = drain(&e, f, 2048);
    assert_int_equal(f[n - 1].id, LM_ID_WHEEL_CMD);
    assert_int_equal(f[n - 1].data[0] | (f[n - 1].data[1] << 8), 400);
    fd.drop = DROP_DRIVE_HB;
    hal_frame hf;
    int frames_after = 0;
    for (int i = 0; i < 100; i++) {
        step(&e, &fd);
        if (e.fault != LM_FAULT_NONE && lm_eng_take_frame(&e, &hf)) {
            frames_after++;
        }
    }
    assert_int_equal(e.fault, LM_FAULT_HEARTBEAT);
    assert_non_null(strstr(e.why, "drive controller (node 2) heartbeat lost"));
    assert_int_equal(frames_after, 0);
    n = drain(&e, f, 2048);
    check_estop_then_zero(f, n, LM_FAULT_HEARTBEAT);
    assert_int_equal(count_id(f, n, 0x081), 1);        /* one EMCY per fault */
    assert_true(count_id(f, n, LM_ID_WHEEL_CMD) >= 3); /* zero speed repeated */
    /* Commands while it lasts are zero. */
    assert_int_equal(lm_eng_cmd(&e, &go), HAL_OK);
    n = drain(&e, f, 2048);
    assert_int_equal(f[n - 1].data[0], 0);
    /* The heartbeat returns: error reset, frames again. */
    fd.drop = 0;
    int got = 0;
    for (int i = 0; i < 30; i++) {
        step(&e, &fd);
        got |= lm_eng_take_frame(&e, &hf);
    }
    assert_int_equal(e.fault, LM_FAULT_NONE);
    assert_true(got);
    n = drain(&e, f, 2048);
    int reset = 0;
    for (int i = 0; i < n; i++) {
        reset += f[i].id == 0x081 && f[i].data[0] == 0 && f[i].data[1] == 0;
    }
    assert_int_equal(reset, 1);
    assert_int_equal(e.n_faults, 1);
    assert_int_equal(e.n_recoveries, 1);
    assert_non_null(strstr(e.last_fault, "heartbeat lost"));
}

static void test_bus_states(void **state)
{
    (void)state;
    lm_engine e;
    feeder fd;
    up(&e, &fd);
    lm_frame f[1024];
    lm_eng_set_bus(&e, LM_BUS_WARNING, "flags 0x04");
    step(&e, &fd);
    assert_int_equal(e.fault, LM_FAULT_NONE); /* a warning is not a fault */
    lm_eng_set_bus(&e, LM_BUS_PASSIVE, "SLCAN status flags 0x24: error passive");
    step(&e, &fd);
    assert_int_equal(e.fault, LM_FAULT_BUS_PASSIVE);
    assert_non_null(strstr(e.why, "CAN error passive (SLCAN status flags 0x24"));
    int n = drain(&e, f, 1024);
    check_estop_then_zero(f, n, LM_FAULT_BUS_PASSIVE);
    lm_eng_set_bus(&e, LM_BUS_OFF, "error frame: bus off");
    step(&e, &fd);
    assert_int_equal(e.fault, LM_FAULT_BUS_OFF);
    n = drain(&e, f, 1024);
    assert_int_equal(count_id(f, n, 0x081), 0); /* still the same stop */
    lm_eng_set_bus(&e, LM_BUS_ACTIVE, "");
    step(&e, &fd);
    assert_int_equal(e.fault, LM_FAULT_NONE);
}

static void test_sensors_silent(void **state)
{
    (void)state;
    const unsigned drops[3] = {DROP_SONAR, DROP_IR, DROP_ODOM};
    const char *what[3] = {"no complete sonar scan for", "no IR/bumper reading for",
                           "no odometry for"};
    for (int k = 0; k < 3; k++) {
        lm_engine e;
        feeder fd;
        up(&e, &fd);
        fd.drop = drops[k];
        for (int i = 0; i < 45; i++) {
            step(&e, &fd);
        }
        assert_int_equal(e.fault, LM_FAULT_NONE); /* 0.45 s: not yet */
        for (int i = 0; i < 20; i++) {
            step(&e, &fd);
        }
        assert_int_equal(e.fault, LM_FAULT_SILENT);
        assert_non_null(strstr(e.why, what[k]));
        lm_frame f[1024];
        check_estop_then_zero(f, drain(&e, f, 1024), LM_FAULT_SILENT);
    }
    /* A node that goes pre-operational is a fault too, and gets NMT start. */
    lm_engine e;
    feeder fd;
    up(&e, &fd);
    fd.state[1] = LM_NMT_PREOP;
    for (int i = 0; i < 60; i++) {
        step(&e, &fd);
    }
    assert_int_equal(e.fault, LM_FAULT_NODE_STATE);
    assert_string_equal(e.why, "sonar controller (node 3) is pre-operational");
    lm_frame f[1024];
    int n = drain(&e, f, 1024);
    int start = 0;
    for (int i = 0; i < n; i++) {
        start += f[i].id == 0 && f[i].data[0] == LM_NMT_START && f[i].data[1] == 3;
    }
    assert_true(start >= 1);
    /* The drive's amplifier fault. */
    fd.state[1] = LM_NMT_OPERATIONAL;
    fd.drv_status = LM_DRV_FAULT;
    for (int i = 0; i < 20; i++) {
        step(&e, &fd);
    }
    assert_int_equal(e.fault, LM_FAULT_DRIVE);
}

static void test_commands(void **state)
{
    (void)state;
    hal_robot_desc d = hal_robot_labmate();
    int16_t l, r;
    assert_int_equal(lm_eng_wheels(&d, 0.3, 0.0, &l, &r), 0);
    assert_int_equal(l, 300);
    assert_int_equal(r, 300);
    assert_int_equal(lm_eng_wheels(&d, 0.0, 1.0, &l, &r), 0); /* 1 rad/s on a 0.56 m axle */
    assert_int_equal(l, -280);
    assert_int_equal(r, 280);
    assert_int_equal(lm_eng_wheels(&d, 5.0, 0.0, &l, &r), 1); /* v_max 1.0 */
    assert_int_equal(l, 1000);
    assert_int_equal(lm_eng_wheels(&d, 1.0, 2.0, &l, &r), 1); /* wheels scaled to 1.0 */
    assert_int_equal(r, 1000);
    assert_true(l > 0 && l < r);

    lm_engine e;
    lm_eng_init(&e, NULL, 0.0);
    lm_frame f[16];
    hal_cmd go = {0.3, 0.1};
    assert_int_equal(lm_eng_cmd(&e, &go), HAL_OK); /* not armed: zero */
    int n = drain(&e, f, 16);
    assert_int_equal(n, 1);
    assert_int_equal(f[0].data[0] | f[0].data[2], 0);
    feeder fd;
    up(&e, &fd);
    hal_cmd nan_cmd = {NAN, 0.0};
    assert_int_equal(lm_eng_cmd(&e, &nan_cmd), HAL_ERR_ARG);
    n = drain(&e, f, 16);
    assert_int_equal(f[n - 1].data[0], 0);
    lm_eng_shutdown(&e);
    n = drain(&e, f, 16);
    assert_int_equal(n, 2);
    assert_int_equal(f[0].id, LM_ID_WHEEL_CMD);
    assert_int_equal(f[1].id, 0);
    assert_int_equal(f[1].data[0], LM_NMT_ENTER_PREOP);
    assert_int_equal(f[1].data[1], 0);
}

static void test_latched_stop_reset(void **state)
{
    (void)state;
    lm_engine e;
    feeder fd;
    up(&e, &fd);
    fd.drv_status = LM_DRV_PC_LOST; /* the drive lost us for a moment */
    lm_frame f[4096];
    int resets = 0;
    for (int i = 0; i < 100; i++) { /* 1 s */
        step(&e, &fd);
        int n = drain(&e, f, 4096);
        for (int j = 0; j < n; j++) {
            resets += f[j].id == 0x081 && f[j].data[0] == 0 && f[j].data[1] == 0;
        }
    }
    assert_int_equal(e.fault, LM_FAULT_NONE);
    assert_true(resets >= 1 && resets <= 3); /* asked again at most every 0.5 s */
}

static void test_stall(void **state)
{
    (void)state;
    lm_engine e;
    feeder fd;
    up(&e, &fd);
    hal_frame hf;
    for (int i = 0; i < 20; i++) {
        step(&e, &fd);
    }
    (void)lm_eng_take_frame(&e, &hf);
    /* The PC is held up for 2 s while the frames pile up; then it polls. */
    for (int i = 0; i < 200; i++) {
        fd.t += 0.01;
        fd.k++;
        if (fd.k % 10 == 0) {
            feed_sonar(&e, &fd, ++fd.sc, 8);
            feed_ir(&e, &fd, ++fd.ic);
        }
    }
    lm_eng_poll(&e, fd.t);
    assert_int_equal(e.n_stalls, 1);
    assert_int_equal(lm_eng_take_frame(&e, &hf), 0); /* the old scan is not used */
    int got = 0;
    for (int i = 0; i < 20 && !got; i++) {
        step(&e, &fd);
        got = lm_eng_take_frame(&e, &hf);
    }
    assert_true(got);
}

/* Bumper bits that differ between the banks of one IR cycle: their OR. */
static void test_bumper_bits_or_across_banks(void **state)
{
    (void)state;
    lm_engine e;
    feeder fd;
    up(&e, &fd);
    fd.drop = DROP_IR;
    for (int b = 0; b < 4; b++) {
        lm_msg m = {.kind = LM_MSG_IR, .node = LM_NODE_IO};
        m.ir.bank = (uint8_t)b;
        m.ir.cycle = (uint8_t)(fd.ic + 1);
        m.ir.bumpers = b == 2 ? 0x01 : (b == 3 ? 0x02 : 0x00);
        lm_frame f = encode(&m);
        lm_eng_rx(&e, &f, fd.t);
    }
    hal_frame hf;
    int got = 0;
    for (int i = 0; i < 12 && !got; i++) {
        step(&e, &fd);
        got = lm_eng_take_frame(&e, &hf);
    }
    assert_true(got);
    assert_int_equal(hf.bumpers, 0x03);
}

/* "Emergency stop, then zero speed, repeated": one EMCY per fault, even
 * when it turns into another; only the zero commands repeat. Which drive
 * status bits are faults: 0x10 only. */
static void test_estop_once_zeros_repeat(void **state)
{
    (void)state;
    lm_engine e;
    feeder fd;
    up(&e, &fd);
    fd.drv_status = LM_DRV_ENABLED | LM_DRV_CMD_TIMEOUT | LM_DRV_LIMITED | LM_DRV_MOVING;
    for (int i = 0; i < 30; i++) {
        step(&e, &fd);
    }
    assert_int_equal(e.fault, LM_FAULT_NONE);
    lm_frame f[256];
    drain(&e, f, 256);
    fd.drop = DROP_SONAR;
    int n = 0;
    for (int i = 0; i < 150; i++) { /* 1.5 s without sonar ... */
        step(&e, &fd);
        n += drain(&e, f + n, 256 - n);
        if (i == 99) {
            assert_int_equal(e.fault, LM_FAULT_SILENT);
            fd.drv_status = LM_DRV_FAULT; /* ... and then an amplifier fault too */
        }
    }
    assert_int_equal(e.fault, LM_FAULT_DRIVE);
    int estops = 0, zeros = 0;
    for (int i = 0; i < n; i++) {
        estops += f[i].id == 0x081 && f[i].data[1] == 0xFF;
        zeros += f[i].id == LM_ID_WHEEL_CMD;
    }
    assert_int_equal(estops, 1);
    assert_true(zeros >= 9);
    check_estop_then_zero(f, n, LM_FAULT_SILENT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_start_up),
        cmocka_unit_test(test_heartbeat_rate),
        cmocka_unit_test(test_frames),
        cmocka_unit_test(test_odometry),
        cmocka_unit_test(test_drive_heartbeat_lost),
        cmocka_unit_test(test_bus_states),
        cmocka_unit_test(test_sensors_silent),
        cmocka_unit_test(test_commands),
        cmocka_unit_test(test_latched_stop_reset),
        cmocka_unit_test(test_stall),
        cmocka_unit_test(test_bumper_bits_or_across_banks),
        cmocka_unit_test(test_estop_once_zeros_repeat),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
