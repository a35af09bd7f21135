/*
 * test_labmate_emu.c: the simulator's emulated Labmate (sim_labmate.h)
 * against the PC's protocol engine (lm_engine.h), joined by SLCAN text as
 * on the serial line, in simulated time (no real time passes): the
 * adapter's answers, start-up, driving with odometry, and the drive's own
 * safety: the PC's heartbeat lost, the wheel-command deadline, an
 * emergency stop from the PC, bus-off.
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
#include "hal/labmate/lm_slcan.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_labmate.h"

static const char *world_text =
    "world lm-test\n"
    "bounds 7.5 6\n"
    "robot r1 labmate 1.5 3 0 goal 6 3\n"
    "pose r1 odometry noise 0.002\n";

typedef struct {
    world_t w;
    sim_t *sim;
    sim_labmate *m;
    lm_engine e;
    lm_sl_reader rd;
    int pc_alive;    /* the PC polls and sends */
    int ts_frames;   /* frames with timestamps seen */
    char last[64];   /* the last answer line, for adapter tests */
    int n_answers;
    lm_frame emcy[64]; /* the drive's EMCYs (0x082), in order */
    int n_emcy;
    int32_t odom_l;    /* the last odometry report's left count */
    int n_bootups;     /* boot-up heartbeats of the drive */
} rig;

static void rig_init(rig *r)
{
    memset(r, 0, sizeof *r);
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_parse(&r->w, world_text, "test", err, sizeof err), 0);
    r->sim = sim_create(&r->w, 7, NULL);
    assert_non_null(r->sim);
    r->m = sim_labmate_create(r->sim, 0, NULL, 7, err, sizeof err);
    assert_non_null(r->m);
    lm_sl_reader_init(&r->rd);
    r->pc_alive = 1;
    lm_eng_init(&r->e, NULL, sim_time(r->sim));
}

static void rig_free(rig *r)
{
    sim_labmate_destroy(r->m);
    sim_destroy(r->sim);
    world_free(&r->w);
}

static void to_adapter(rig *r, const char *s)
{
    sim_labmate_input(r->m, (const uint8_t *)s, strlen(s));
}

/* The adapter's output to the PC: frames to the engine, answers noted. */
static void from_adapter(rig *r)
{
    uint8_t buf[8192];
    size_t n = sim_labmate_output(r->m, buf, sizeof buf);
    double now = sim_time(r->sim);
    for (size_t i = 0; i < n; i++) {
        lm_sl_event ev;
        if (!lm_sl_feed(&r->rd, buf[i], &ev)) {
            continue;
        }
        if (ev.kind == LM_SL_FRAME) {
            r->ts_frames += ev.has_timestamp;
            if (ev.frame.id == 0x082 && r->n_emcy < 64) {
                r->emcy[r->n_emcy++] = ev.frame;
            } else if (ev.frame.id == 0x182) {
                r->odom_l = (int32_t)((uint32_t)ev.frame.data[0] | (uint32_t)ev.frame.data[1] << 8 |
                                      (uint32_t)ev.frame.data[2] << 16 |
                                      (uint32_t)ev.frame.data[3] << 24);
            } else if (ev.frame.id == 0x702 && ev.frame.data[0] == LM_NMT_BOOTUP) {
                r->n_bootups++;
            }
            if (r->pc_alive) {
                lm_eng_rx(&r->e, &ev.frame, now);
            }
        } else {
            r->n_answers++;
            snprintf(r->last, sizeof r->last, "%s%s%02X", lm_sl_kind_name(ev.kind),
                     ev.kind == LM_SL_STATUS ? ":" : "", ev.kind == LM_SL_STATUS ? ev.status : 0);
        }
    }
}

static void pc_send(rig *r)
{
    lm_frame f;
    while (lm_eng_pop_tx(&r->e, &f)) {
        char line[LM_SL_LINE_MAX + 2];
        assert_true(lm_sl_format_frame(&f, line, sizeof line) > 0);
        to_adapter(r, line);
    }
}

/* One 10 ms step of everything. */
static void rig_step(rig *r)
{
    if (r->pc_alive) {
        lm_eng_poll(&r->e, sim_time(r->sim));
        pc_send(r);
    }
    sim_labmate_step(r->m);
    from_adapter(r);
}

static void rig_run(rig *r, double seconds, const hal_cmd *cmd)
{
    double end = sim_time(r->sim) + seconds;
    int k = 0;
    while (sim_time(r->sim) < end - 1e-9) {
        if (cmd && r->pc_alive && k % 10 == 0) {
            lm_eng_cmd(&r->e, cmd); /* a 10 Hz control loop */
        }
        rig_step(r);
        k++;
    }
}

/* The channel open and the robot up, the engine armed. */
static void rig_up(rig *r)
{
    rig_init(r);
    to_adapter(r, "C\rS6\rO\r");
    from_adapter(r);
    lm_eng_start(&r->e, sim_time(r->sim));
    for (int i = 0; i < 200 && !lm_eng_ready(&r->e); i++) {
        rig_step(r);
    }
    assert_true(lm_eng_ready(&r->e));
    lm_eng_arm(&r->e, sim_time(r->sim));
    pc_send(r);
}

static double speed(rig *r)
{
    double l, rr;
    sim_wheel_speeds(r->sim, 0, &l, &rr);
    return fmax(fabs(l), fabs(rr));
}

static void test_adapter(void **state)
{
    (void)state;
    rig r;
    rig_init(&r);
    to_adapter(&r, "C\r"); /* closed already: refused */
    from_adapter(&r);
    assert_string_equal(r.last, "error (BEL)00");
    to_adapter(&r, "t7011" "05\r"); /* a frame while closed */
    from_adapter(&r);
    assert_string_equal(r.last, "error (BEL)00");
    to_adapter(&r, "S6\r");
    from_adapter(&r);
    assert_string_equal(r.last, "ok00");
    to_adapter(&r, "V\r");
    from_adapter(&r);
    assert_string_equal(r.last, "version00");
    to_adapter(&r, "O\r");
    from_adapter(&r);
    assert_string_equal(r.last, "ok00");
    to_adapter(&r, "S4\r"); /* no bitrate change while open */
    from_adapter(&r);
    assert_string_equal(r.last, "error (BEL)00");
    to_adapter(&r, "F\r");
    from_adapter(&r);
    assert_string_equal(r.last, "status:00");
    to_adapter(&r, "t20G4F4010000\r"); /* malformed: refused, and the next is fine */
    from_adapter(&r);
    assert_string_equal(r.last, "error (BEL)00");
    to_adapter(&r, "t70110" "5\r");
    from_adapter(&r);
    assert_string_equal(r.last, "transmitted00");
    sim_labmate_set_faults(r.m, SIM_LM_BUS_PASSIVE);
    to_adapter(&r, "F\r");
    from_adapter(&r);
    assert_string_equal(r.last, "status:24");
    sim_labmate_set_faults(r.m, 0);
    /* Timestamps on: the nodes' frames carry them. */
    to_adapter(&r, "Z1\r");
    for (int i = 0; i < 30; i++) {
        rig_step(&r); /* pre-operational nodes still send heartbeats */
    }
    assert_true(r.ts_frames > 0);
    sim_labmate_status st;
    sim_labmate_get_status(r.m, &st);
    assert_int_equal(st.channel_open, 1);
    assert_int_equal(st.bitrate_code, 6);
    assert_int_equal(st.bad_lines, 1);
    assert_int_equal(st.drive_state, LM_NMT_PREOP);
    rig_free(&r);
}

static void test_not_a_labmate(void **state)
{
    (void)state;
    world_t w;
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_parse(&w, "world p\nbounds 5 5\nrobot p1 pioneer2dx 1 1 0 goal 4 4\n",
                                 "t", err, sizeof err),
                     0);
    sim_t *s = sim_create(&w, 1, NULL);
    assert_null(sim_labmate_create(s, 0, NULL, 1, err, sizeof err));
    assert_non_null(strstr(err, "is not a labmate"));
    assert_null(sim_labmate_create(s, 3, NULL, 1, err, sizeof err));
    sim_destroy(s);
    world_free(&w);
}

static void test_drive_with_odometry(void **state)
{
    (void)state;
    rig r;
    rig_up(&r);
    sim_labmate_status st;
    sim_labmate_get_status(r.m, &st);
    assert_int_equal(st.drive_state, LM_NMT_OPERATIONAL);
    sim_pose p0 = sim_truth_pose(r.sim, 0);
    hal_cmd go = {0.3, 0.0};
    rig_run(&r, 4.0, &go);
    sim_pose p1 = sim_truth_pose(r.sim, 0);
    double moved = p1.x - p0.x;
    assert_true(moved > 0.9 && moved < 1.2); /* 0.6 s to 0.3 m/s, then 0.3 m/s */
    assert_true(fabs(r.e.x - moved) < 0.03);   /* the PC's odometry agrees */
    assert_true(fabs(r.e.y) < 0.03);
    hal_frame hf;
    assert_int_equal(lm_eng_take_frame(&r.e, &hf), 1);
    assert_int_equal(hf.n_ranges, 38);
    /* The wall ahead (x = 7.5) is seen by the front sonar, its ring 0.38 m ahead. */
    double want = 7.5 - p1.x - 0.38;
    assert_true(hf.range[0] > want - 0.2 && hf.range[0] < want + 0.2);
    assert_true(hal_no_echo(hf.range[24]) || hf.range[24] > 0.7); /* IR: nothing near */
    sim_labmate_get_status(r.m, &st);
    assert_true(st.drive_status & LM_DRV_ENABLED);
    assert_true(st.drive_status & LM_DRV_MOVING);
    assert_int_equal(r.e.fault, LM_FAULT_NONE);
    rig_free(&r);
}

/* Driven on against the east wall, the robot stands: so do its encoders,
 * and the PC's odometry stays where the robot is. */
static void test_encoders_stand_at_a_wall(void **state)
{
    (void)state;
    rig r;
    rig_up(&r);
    hal_cmd go = {0.3, 0.0};
    rig_run(&r, 24.0, &go); /* 4.5 m to the wall at 0.3 m/s: there after ~16 s */
    sim_pose p = sim_truth_pose(r.sim, 0);
    assert_true(p.x > 6.9 && p.x < 7.2); /* its front (0.38 m + chamfer) at the wall */
    assert_true(sim_collisions(r.sim, 0) > 0);
    assert_true(fabs(r.e.x - (p.x - 1.5)) < 0.05); /* not 0.3 m/s x 24 s = 7 m */
    sim_labmate_status st;
    sim_labmate_get_status(r.m, &st);
    assert_true(fabs(st.wheel_l) < 0.01 && fabs(st.wheel_r) < 0.01);
    rig_free(&r);
}

static void test_pc_heartbeat_lost(void **state)
{
    (void)state;
    rig r;
    rig_up(&r);
    hal_cmd go = {0.4, 0.0};
    rig_run(&r, 2.0, &go);
    assert_true(speed(&r) > 0.35);
    r.pc_alive = 0; /* the PC goes silent: no heartbeat, no commands */
    rig_run(&r, 2.0, NULL);
    assert_true(speed(&r) < 1e-6);
    sim_labmate_status st;
    sim_labmate_get_status(r.m, &st);
    assert_true(st.drive_status & LM_DRV_PC_LOST);
    assert_false(st.drive_status & LM_DRV_ENABLED);
    /* The PC comes back: its stale view is dropped, the latch reset, it drives on. */
    r.pc_alive = 1;
    rig_run(&r, 2.0, &go);
    assert_true(r.e.n_stalls >= 1);
    sim_labmate_get_status(r.m, &st);
    assert_false(st.drive_status & LM_DRV_PC_LOST);
    assert_true(speed(&r) > 0.3);
    rig_free(&r);
}

static void test_command_deadline(void **state)
{
    (void)state;
    rig r;
    rig_up(&r);
    hal_cmd go = {0.3, 0.0};
    rig_run(&r, 2.0, &go);
    assert_true(speed(&r) > 0.25);
    rig_run(&r, 2.0, NULL); /* heartbeats go on, wheel commands stop */
    assert_true(speed(&r) < 1e-6);
    sim_labmate_status st;
    sim_labmate_get_status(r.m, &st);
    assert_true(st.drive_status & LM_DRV_CMD_TIMEOUT);
    assert_non_null(strstr(r.e.last_emcy, "wheel command deadline missed"));
    rig_run(&r, 1.5, &go); /* commands again: it drives */
    assert_true(speed(&r) > 0.25);
    rig_free(&r);
}

static void test_estop_on_drive_heartbeat_loss(void **state)
{
    (void)state;
    rig r;
    rig_up(&r);
    hal_cmd go = {0.4, 0.0};
    rig_run(&r, 2.0, &go);
    sim_labmate_set_faults(r.m, SIM_LM_DROP_DRIVE_HB);
    rig_run(&r, 2.5, &go); /* the PC keeps asking for 0.4 m/s */
    assert_int_equal(r.e.fault, LM_FAULT_HEARTBEAT);
    sim_labmate_status st;
    sim_labmate_get_status(r.m, &st);
    assert_true(st.drive_status & LM_DRV_ESTOP);
    assert_true(speed(&r) < 1e-6);
    sim_labmate_set_faults(r.m, 0);
    rig_run(&r, 2.0, &go);
    assert_int_equal(r.e.fault, LM_FAULT_NONE);
    sim_labmate_get_status(r.m, &st);
    assert_false(st.drive_status & LM_DRV_ESTOP);
    assert_true(speed(&r) > 0.3);
    rig_free(&r);
}

static void test_bus_off_and_mute(void **state)
{
    (void)state;
    rig r;
    rig_up(&r);
    hal_cmd go = {0.3, 0.0};
    rig_run(&r, 1.0, &go);
    sim_labmate_set_faults(r.m, SIM_LM_SENSORS_MUTE);
    rig_run(&r, 1.5, &go); /* 0.5 s to notice, 0.6 s to brake */
    assert_int_equal(r.e.fault, LM_FAULT_SILENT);
    assert_true(speed(&r) < 1e-6); /* the e-stop reached the drive */
    sim_labmate_set_faults(r.m, 0);
    rig_run(&r, 1.0, &go);
    assert_int_equal(r.e.fault, LM_FAULT_NONE);
    /* Bus off: the adapter refuses frames and delivers none. */
    sim_labmate_set_faults(r.m, SIM_LM_BUS_OFF);
    rig_run(&r, 2.0, &go);
    assert_int_equal(r.e.fault, LM_FAULT_HEARTBEAT); /* what the engine sees: silence */
    sim_labmate_status st;
    sim_labmate_get_status(r.m, &st);
    assert_true(st.refused > 0);
    assert_true(speed(&r) < 1e-6); /* the drive lost the PC's heartbeat and stopped */
    rig_free(&r);
}

static void test_shutdown(void **state)
{
    (void)state;
    rig r;
    rig_up(&r);
    lm_eng_shutdown(&r.e);
    pc_send(&r);
    r.pc_alive = 0; /* closed: the PC says no more */
    rig_run(&r, 0.5, NULL);
    sim_labmate_status st;
    sim_labmate_get_status(r.m, &st);
    assert_int_equal(st.drive_state, LM_NMT_PREOP);
    uint64_t before = st.frames_to_pc;
    rig_run(&r, 1.0, NULL);
    sim_labmate_get_status(r.m, &st);
    /* Only the three heartbeats go on, ten a second each. */
    uint64_t sent = st.frames_to_pc - before;
    assert_true(sent >= 27 && sent <= 33);
    rig_free(&r);
}

static uint16_t emcy_code(const lm_frame *f)
{
    return (uint16_t)(f->data[0] | f->data[1] << 8);
}

static void pc_frame(rig *r, lm_frame f)
{
    char line[LM_SL_LINE_MAX + 2];
    assert_true(lm_sl_format_frame(&f, line, sizeof line) > 0);
    to_adapter(r, line);
}

/* The drive's EMCY payloads (docs/labmate-can.md, "EMCY payloads"): the
 * e-stop answered once, when it latches, echoing the PC's reason, with
 * the register after the change; a repeated 0xFF01 not answered; 0x8250
 * on a missed deadline and 0x0000 when the next command clears it; none
 * while stopped, though the latch is set. */
static void test_drive_emcy_payloads(void **state)
{
    (void)state;
    rig r;
    rig_up(&r);
    hal_cmd go = {0.3, 0.0};
    rig_run(&r, 1.0, &go);
    r.n_emcy = 0;
    pc_frame(&r, lm_emcy(LM_NODE_PC, LM_EMCY_ESTOP, 0x91, 5));
    rig_step(&r);
    pc_frame(&r, lm_emcy(LM_NODE_PC, LM_EMCY_ESTOP, 0x91, 5)); /* repeated */
    rig_step(&r);
    assert_int_equal(r.n_emcy, 1);
    assert_int_equal(emcy_code(&r.emcy[0]), LM_EMCY_ESTOP);
    assert_int_equal(r.emcy[0].data[2], 0x81); /* generic | manufacturer */
    assert_int_equal(r.emcy[0].data[3], 5);    /* the PC's reason, echoed */
    rig_run(&r, 1.0, &go); /* the engine clears the latch while all is well */
    assert_int_equal(emcy_code(&r.emcy[r.n_emcy - 1]), LM_EMCY_RESET);
    assert_int_equal(r.emcy[r.n_emcy - 1].data[2], 0x00);
    /* A missed deadline, then a command. */
    r.n_emcy = 0;
    rig_run(&r, 0.8, NULL);
    assert_int_equal(r.n_emcy, 1);
    assert_int_equal(emcy_code(&r.emcy[0]), LM_EMCY_RPDO_TIMEOUT);
    assert_int_equal(r.emcy[0].data[2], 0x11); /* generic | communication */
    rig_run(&r, 0.2, &go);
    assert_int_equal(r.n_emcy, 2);
    assert_int_equal(emcy_code(&r.emcy[1]), LM_EMCY_RESET);
    assert_int_equal(r.emcy[1].data[2], 0x00);
    /* Stopped: the PC's heartbeat lost is latched but not reported. */
    pc_frame(&r, lm_nmt(LM_NMT_STOP, LM_NODE_DRIVE));
    rig_step(&r);
    r.n_emcy = 0;
    r.pc_alive = 0;
    rig_run(&r, 1.0, NULL);
    assert_int_equal(r.n_emcy, 0);
    sim_labmate_status st;
    sim_labmate_get_status(r.m, &st);
    assert_int_equal(st.drive_state, LM_NMT_STOPPED);
    assert_true(st.drive_status & LM_DRV_PC_LOST);
    rig_free(&r);
}

/* Reset communication keeps the encoder counts and the latches; reset node
 * restarts them. Both send a boot-up and leave the node pre-operational. */
static void test_reset_node_and_comm(void **state)
{
    (void)state;
    rig r;
    rig_up(&r);
    hal_cmd go = {0.3, 0.0};
    rig_run(&r, 2.0, &go);
    pc_frame(&r, lm_emcy(LM_NODE_PC, LM_EMCY_ESTOP, 0x91, 5));
    rig_step(&r);
    int32_t before = r.odom_l;
    assert_true(before > 3000); /* > 0.3 m */
    pc_frame(&r, lm_nmt(LM_NMT_RESET_COMM, LM_NODE_DRIVE));
    rig_step(&r);
    assert_int_equal(r.n_bootups, 1);
    sim_labmate_status st;
    sim_labmate_get_status(r.m, &st);
    assert_int_equal(st.drive_state, LM_NMT_PREOP);
    assert_true(st.drive_status & LM_DRV_ESTOP); /* kept */
    rig_run(&r, 1.0, NULL); /* the engine sends NMT start again */
    sim_labmate_get_status(r.m, &st);
    assert_int_equal(st.drive_state, LM_NMT_OPERATIONAL);
    assert_true(r.odom_l >= before); /* counts kept */
    pc_frame(&r, lm_nmt(LM_NMT_RESET_NODE, LM_NODE_DRIVE));
    rig_step(&r);
    assert_int_equal(r.n_bootups, 2);
    sim_labmate_get_status(r.m, &st);
    assert_false(st.drive_status & LM_DRV_ESTOP); /* cleared */
    rig_run(&r, 1.0, NULL);
    assert_true(r.odom_l < 500); /* restarted at 0 (the robot coasts to rest) */
    /* NMT to node 4 (the sonar banks' borrowed id) is no one's. */
    pc_frame(&r, lm_nmt(LM_NMT_STOP, 4));
    rig_step(&r);
    rig_run(&r, 0.3, NULL);
    assert_true(r.e.have_sonar);
    assert_int_equal(r.e.node[1].state, LM_NMT_OPERATIONAL);
    rig_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_adapter),
        cmocka_unit_test(test_not_a_labmate),
        cmocka_unit_test(test_drive_with_odometry),
        cmocka_unit_test(test_encoders_stand_at_a_wall),
        cmocka_unit_test(test_pc_heartbeat_lost),
        cmocka_unit_test(test_command_deadline),
        cmocka_unit_test(test_estop_on_drive_heartbeat_loss),
        cmocka_unit_test(test_bus_off_and_mute),
        cmocka_unit_test(test_shutdown),
        cmocka_unit_test(test_drive_emcy_payloads),
        cmocka_unit_test(test_reset_node_and_comm),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
