/*
 * test_p2os_emu.c: the emulated Pioneer (host/simulator/sim_p2os.c) on a
 * fake clock: the test is the client on the pty and steps the emulator
 * itself (input, sim_step, tick), so nothing depends on real time. What
 * ARIA found: MOVE 500 moves 0.5 m and the SIPs turn "stopped"; a VEL
 * sent while the motors are off does not move the robot at ENABLE 1;
 * pushed against a wall the SIP's wheel speeds are 0 and both stall bits
 * set; the world's rear ring gives 16 sonars; HEAD's setpoint is the SIP's
 * control field.
 */
#define _XOPEN_SOURCE 700
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

#include <cmocka.h>

#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_packet.h"
#include "hal/p2os/p2os_sip.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_p2os.h"

#define DT 0.1

typedef struct {
    sim_t *sim;
    sim_p2os *e;
    int fd;
    double now;        /* the fake clock */
    p2os_parser ps;
    p2os_sip first, last;
    int sips, moving;  /* SIPs since the last clear; "moving" ones among them */
} rig;

static const char *WALL = "world w\nbounds 10 6\nbox 6 3 0.4 4\n"
                          "robot r1 pioneer2dx 2 3 0 goal 4 3\npose r1 truth\n";

static void send_cmd(rig *r, uint8_t c, int has, int v)
{
    uint8_t b[P2OS_PACKET_MAX];
    int n = has ? p2os_cmd_int(c, v, b, sizeof b) : p2os_cmd(c, b, sizeof b);
    assert_int_equal(write(r->fd, b, (size_t)n), n);
}

/* Read what the emulator sent; SIPs are kept. */
static void drain(rig *r)
{
    uint8_t b[512];
    ssize_t n;
    while ((n = read(r->fd, b, sizeof b)) > 0) {
        size_t off = 0;
        while (off < (size_t)n) {
            off += p2os_parser_feed(&r->ps, b + off, (size_t)n - off);
            p2os_packet p;
            while (p2os_parser_next(&r->ps, &p)) {
                p2os_sip s;
                if (p2os_is_sip(p.type) && p2os_sip_parse(&p, &s) == 0) {
                    if (r->sips++ == 0 && r->first.type == 0) {
                        r->first = s;
                    }
                    r->last = s;
                    r->moving += s.type == P2OS_PKT_SIP_MOVING;
                }
            }
        }
    }
}

/* One emulator period on the fake clock: input, step, tick, and the SIP read. */
static void step(rig *r, int n)
{
    for (int k = 0; k < n; k++) {
        sim_p2os_input(r->e, r->now);
        sim_step(r->sim, DT);
        r->now += DT;
        sim_p2os_tick(r->e, r->now);
        drain(r);
        if (k % 5 == 4) {
            send_cmd(r, P2OS_PULSE, 0, 0); /* the watchdog */
        }
    }
}

static void rig_open(rig *r, const char *world)
{
    memset(r, 0, sizeof *r);
    world_t w;
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_parse(&w, world, "test", err, sizeof err), 0);
    r->sim = sim_create(&w, 1, NULL);
    world_free(&w);
    assert_non_null(r->sim);
    sim_p2os_opts o = sim_p2os_default_opts();
    r->e = sim_p2os_create(r->sim, 0, &o, err, sizeof err);
    assert_non_null(r->e);
    r->fd = open(sim_p2os_where(r->e), O_RDWR | O_NOCTTY | O_NONBLOCK);
    assert_true(r->fd >= 0);
    struct termios t;
    tcgetattr(r->fd, &t);
    cfmakeraw(&t);
    tcsetattr(r->fd, TCSANOW, &t);
    p2os_parser_init(&r->ps);
    r->now = 1000.0;
    for (int s = 0; s < 3; s++) {
        send_cmd(r, (uint8_t)s, 0, 0);
        step(r, 1);
    }
    send_cmd(r, P2OS_OPEN, 0, 0);
    step(r, 2);
    assert_true(r->sips > 0);
}

static void rig_close(rig *r)
{
    close(r->fd);
    sim_p2os_destroy(r->e);
    sim_destroy(r->sim);
}

/* mm from the first SIP (15-bit counters, p2dx DistConv). */
static double x_mm(const rig *r)
{
    int d = (r->last.x - r->first.x) & 0x7FFF;
    return (d >= 0x4000 ? d - 0x8000 : d) * p2os_params_p2dx()->dist_conv;
}

static void test_move_500(void **st)
{
    (void)st;
    rig r;
    rig_open(&r, WALL);
    send_cmd(&r, P2OS_ENABLE, 1, 1);
    send_cmd(&r, P2OS_MOVE, 1, 500);
    step(&r, 10);
    assert_true(r.last.type == P2OS_PKT_SIP_MOVING);
    step(&r, 60);
    assert_true(fabs(x_mm(&r) - 500.0) < 5.0);
    assert_int_equal(r.last.type, P2OS_PKT_SIP_STOPPED); /* isMoveDone's end */
    assert_int_equal(r.last.lvel, 0);
    assert_int_equal(r.last.rvel, 0);
    sim_p2os_stats s;
    sim_p2os_get_stats(r.e, &s);
    assert_int_equal(s.cmds[P2OS_MOVE], 1);
    rig_close(&r);
}

static void test_vel_while_disabled(void **st)
{
    (void)st;
    rig r;
    rig_open(&r, WALL);
    send_cmd(&r, P2OS_VEL, 1, 300);
    step(&r, 5);
    send_cmd(&r, P2OS_ENABLE, 1, 1);
    step(&r, 20);
    assert_true(r.last.flags & 1u);         /* the motors are on */
    assert_true(fabs(x_mm(&r)) < 0.5);      /* and nothing crept */
    assert_int_equal(r.last.type, P2OS_PKT_SIP_STOPPED);
    sim_p2os_stats s;
    sim_p2os_get_stats(r.e, &s);
    assert_int_equal(s.discarded, 1);
    send_cmd(&r, P2OS_VEL, 1, 300); /* now it moves */
    step(&r, 10);
    assert_true(x_mm(&r) > 100.0);
    rig_close(&r);
}

static void test_wall_stall(void **st)
{
    (void)st;
    rig r;
    rig_open(&r, WALL);
    send_cmd(&r, P2OS_ENABLE, 1, 1);
    send_cmd(&r, P2OS_VEL, 1, 300);
    step(&r, 20);
    assert_true(r.last.lvel > 290 && r.last.rvel > 290);
    assert_int_equal(r.last.stall_bumpers & 0x0101u, 0);
    step(&r, 120); /* 3.6 m to the wall at 0.3 m/s */
    double x = x_mm(&r);
    assert_true(fabs(x - 3615.0) < 40.0);
    assert_int_equal(r.last.lvel, 0);
    assert_int_equal(r.last.rvel, 0);
    assert_int_equal(r.last.stall_bumpers & 0x0101u, 0x0101u); /* both wheels */
    assert_true(p2os_sip_front_bumpers(&r.last) != 0);
    step(&r, 10);
    assert_true(fabs(x_mm(&r) - x) < 1.0);
    rig_close(&r);
}

static void test_rear_ring_and_head(void **st)
{
    (void)st;
    char world[512];
    snprintf(world, sizeof world, "%ssonar-ring r1 rear\n", WALL);
    rig r;
    rig_open(&r, world);
    assert_int_equal(r.last.n_sonar, 16);
    for (int i = 0; i < 16; i++) {
        assert_int_equal(r.last.sonar_num[i], i);
    }
    /* the wall is 3.6 m ahead: sonars 3, 4 see it; 11, 12 look back at the
     * bounds' wall 1.7 m behind */
    double rc = p2os_params_p2dx()->range_conv;
    assert_true(fabs(r.last.sonar_range[3] * rc - 3634.0) < 150.0);
    assert_true(fabs(r.last.sonar_range[11] * rc - 1745.0) < 150.0);
    send_cmd(&r, P2OS_ENABLE, 1, 1);
    send_cmd(&r, P2OS_HEAD, 1, 90);
    step(&r, 1);
    assert_int_equal(r.last.control, 1024); /* 90 degrees in 4096ths */
    step(&r, 40);
    assert_true(abs(r.last.th - 1024) <= 6);
    rig_close(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_move_500),
        cmocka_unit_test(test_vel_while_disabled),
        cmocka_unit_test(test_wall_stall),
        cmocka_unit_test(test_rear_ring_and_head),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
