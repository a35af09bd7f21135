/* test_p2os_sip.c: SIP parsing and encoding, 15-bit odometry, the model
 * parameters and the motion arguments (hal/p2os/p2os_sip.h, p2os_cmd.h). */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "hal/hal.h"
#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_sip.h"

#define assert_near(a, b, tol)                                                                    \
    do {                                                                                          \
        double a_ = (a), b_ = (b), t_ = (tol);                                                    \
        if (!(fabs(a_ - b_) <= t_)) {                                                             \
            fail_msg("%s = %.9g, expected %s = %.9g within %.3g", #a, a_, #b, b_, t_);            \
        }                                                                                         \
    } while (0)

/* Little-endian writers for a SIP built byte by byte. */
static size_t u16(uint8_t *b, size_t at, unsigned v)
{
    b[at] = (uint8_t)(v & 0xFF);
    b[at + 1] = (uint8_t)(v >> 8);
    return at + 2;
}

/* A SIP as the robot sends it, from the field list of the protocol. */
static void build_sip(p2os_packet *p, unsigned x, unsigned y, int th, int lv, int rv, unsigned batt,
                      unsigned stall, int control, unsigned flags, unsigned compass, int n_sonar,
                      const unsigned *nums, const unsigned *ranges, int io, int extra)
{
    uint8_t *b = p->data;
    size_t k = 0;
    p->type = 0x33;
    k = u16(b, k, x);
    k = u16(b, k, y);
    k = u16(b, k, (unsigned)(th & 0xFFFF));
    k = u16(b, k, (unsigned)(lv & 0xFFFF));
    k = u16(b, k, (unsigned)(rv & 0xFFFF));
    b[k++] = (uint8_t)batt;
    k = u16(b, k, stall);
    k = u16(b, k, (unsigned)(control & 0xFFFF));
    k = u16(b, k, flags);
    b[k++] = (uint8_t)compass;
    b[k++] = (uint8_t)n_sonar;
    for (int i = 0; i < n_sonar; i++) {
        b[k++] = (uint8_t)nums[i];
        k = u16(b, k, ranges[i]);
    }
    if (io) {
        k = u16(b, k, 0xBEEF); /* timer */
        b[k++] = 0x11;         /* analog */
        b[k++] = 0x22;         /* digital in */
        b[k++] = 0x33;         /* digital out */
    }
    for (int i = 0; i < extra; i++) {
        b[k++] = 0xA5;         /* newer firmware's fields */
    }
    p->len = (uint8_t)k;
}

static void test_sip_fields(void **st)
{
    (void)st;
    static const unsigned nums[3] = {0, 4, 15};
    static const unsigned ranges[3] = {1000, 18657, 42};
    p2os_packet p;
    /* stall/bumpers: left stall, rear bumper 2 (bit 3); right stall, front
     * bumpers 1 and 5 (bits 2 and 6). flags: motors, sonars, e-stop. */
    unsigned stall = 0x01u | 0x08u | ((0x01u | 0x04u | 0x40u) << 8);
    build_sip(&p, 0x7FF0, 0x0010, -100, -250, 300, 123, stall, 2048, 0x01 | 0x02 | 0x20, 90, 3,
              nums, ranges, 1, 7);
    p2os_sip s;
    assert_int_equal(p2os_sip_parse(&p, &s), 0);
    assert_int_equal(s.type, 0x33);
    assert_int_equal(s.x, 0x7FF0);
    assert_int_equal(s.y, 0x0010);
    assert_int_equal(s.th, -100);
    assert_int_equal(s.lvel, -250);
    assert_int_equal(s.rvel, 300);
    assert_int_equal(s.battery, 123);
    assert_int_equal(s.control, 2048);
    assert_int_equal(s.compass, 90);
    assert_true(p2os_sip_left_stall(&s));
    assert_true(p2os_sip_right_stall(&s));
    assert_int_equal(p2os_sip_rear_bumpers(&s), 0x04);  /* bit 3 of the byte -> segment bit 2 */
    assert_int_equal(p2os_sip_front_bumpers(&s), 0x22); /* bits 2, 6 -> 1, 5 */
    assert_true(p2os_sip_motors_on(&s));
    assert_int_equal(p2os_sip_sonars_on(&s), 1);
    assert_true(p2os_sip_estop(&s));
    assert_int_equal(s.n_sonar, 3);
    for (int i = 0; i < 3; i++) {
        assert_int_equal(s.sonar_num[i], nums[i]);
        assert_int_equal(s.sonar_range[i], ranges[i]);
    }
    assert_true(s.has_io);
    assert_int_equal(s.timer, 0xBEEF);
    assert_int_equal(s.analog, 0x11);
    assert_int_equal(s.digin, 0x22);
    assert_int_equal(s.digout, 0x33);
    assert_int_equal(s.extra, 7); /* ignored */
    /* The top bit of X/Y is not position. */
    build_sip(&p, 0xFFFF, 0x8001, 0, 0, 0, 0, 0, 0, 0, 0, 0, NULL, NULL, 0, 0);
    assert_int_equal(p2os_sip_parse(&p, &s), 0);
    assert_int_equal(s.x, 0x7FFF);
    assert_int_equal(s.y, 0x0001);
    assert_false(s.has_io);
    assert_false(p2os_sip_motors_on(&s));
}

static void test_sip_malformed(void **st)
{
    (void)st;
    static const unsigned nums[2] = {1, 2};
    static const unsigned ranges[2] = {100, 200};
    p2os_packet p;
    p2os_sip s;
    build_sip(&p, 1, 2, 3, 4, 5, 6, 0, 0, 0, 0, 2, nums, ranges, 0, 0);
    size_t full = p.len;
    assert_int_equal(p2os_sip_parse(&p, &s), 0);
    /* Cut anywhere inside the fields or the readings: refused. */
    for (size_t k = 0; k < full; k++) {
        p.len = (uint8_t)k;
        assert_int_equal(p2os_sip_parse(&p, &s), -1);
    }
    p.len = (uint8_t)full;
    /* More readings announced than there are bytes for. */
    p.data[P2OS_SIP_MIN - 1] = 3;
    assert_int_equal(p2os_sip_parse(&p, &s), -1);
    p.data[P2OS_SIP_MIN - 1] = 255;
    assert_int_equal(p2os_sip_parse(&p, &s), -1);
    p.data[P2OS_SIP_MIN - 1] = 2;
    /* Not a SIP type. */
    p.type = 0x20;
    assert_int_equal(p2os_sip_parse(&p, &s), -1);
    p.type = 0x32;
    assert_int_equal(p2os_sip_parse(&p, &s), 0);
}

static void test_sip_encode_roundtrip(void **st)
{
    (void)st;
    p2os_sip a, b;
    memset(&a, 0, sizeof a);
    a.type = 0x32;
    a.x = 0x1234;
    a.y = 0x7FFF;
    a.th = 4095;
    a.lvel = -1;
    a.rvel = 32767;
    a.battery = 130;
    a.stall_bumpers = 0x3E3E;
    a.control = -5;
    a.flags = 0x1F;
    a.compass = 3;
    a.n_sonar = 8;
    for (int i = 0; i < 8; i++) {
        a.sonar_num[i] = (uint8_t)i;
        a.sonar_range[i] = (uint16_t)(1000 * i + 7);
    }
    a.has_io = 1;
    a.timer = 77;
    p2os_packet p;
    assert_int_equal(p2os_sip_encode(&a, &p), 0);
    assert_int_equal(p.len, P2OS_SIP_MIN + 8 * 3 + 5);
    assert_int_equal(p2os_sip_parse(&p, &b), 0);
    assert_int_equal(b.x, a.x);
    assert_int_equal(b.y, a.y);
    assert_int_equal(b.th, a.th);
    assert_int_equal(b.lvel, a.lvel);
    assert_int_equal(b.rvel, a.rvel);
    assert_int_equal(b.stall_bumpers, a.stall_bumpers);
    assert_int_equal(b.flags, a.flags);
    assert_int_equal(b.n_sonar, 8);
    assert_int_equal(b.sonar_range[7], 7007);
    assert_int_equal(b.timer, 77);
    /* The most readings that fit. */
    a.n_sonar = P2OS_SIP_MAX_SONAR;
    a.has_io = 0;
    assert_int_equal(p2os_sip_encode(&a, &p), 0);
    assert_int_equal(p2os_sip_parse(&p, &b), 0);
    assert_int_equal(b.n_sonar, P2OS_SIP_MAX_SONAR);
    a.has_io = 1;
    assert_int_equal(p2os_sip_encode(&a, &p), -1);
}

static void test_wrap15(void **st)
{
    (void)st;
    assert_int_equal(p2os_wrap15_delta(0x7FFF, 0x0000), 1);
    assert_int_equal(p2os_wrap15_delta(0x0000, 0x7FFF), -1);
    assert_int_equal(p2os_wrap15_delta(100, 50), -50);
    assert_int_equal(p2os_wrap15_delta(50, 100), 50);
    assert_int_equal(p2os_wrap15_delta(0x7F00, 0x0100), 0x200);
    assert_int_equal(p2os_wrap15_delta(0x0100, 0x7F00), -0x200);
    assert_int_equal(p2os_wrap15_delta(0, 0x3FFF), 0x3FFF);
    assert_int_equal(p2os_wrap15_delta(0, 0x4000), -0x4000);
}

static p2os_sip sip_at(long x, long y, long th)
{
    p2os_sip s;
    memset(&s, 0, sizeof s);
    s.type = 0x32;
    s.x = (uint16_t)((unsigned long)x & 0x7FFFu);
    s.y = (uint16_t)((unsigned long)y & 0x7FFFu);
    s.th = (int16_t)th;
    return s;
}

static void test_odometry_wraps(void **st)
{
    (void)st;
    const p2os_params *pr = p2os_params_for("p2dx");
    p2os_odom o;
    p2os_odom_reset(&o);
    /* Straight ahead from a counter just below the wrap, 40 units per SIP,
     * 3 laps of the 15-bit counter: about 83 m. */
    long x = 0x7F00;
    p2os_sip s = sip_at(x, 5, 0);
    p2os_odom_update(&o, pr, &s);
    assert_near(o.x, 0.0, 1e-12);
    long total = 0;
    for (int k = 0; k < 3 * 32768 / 40; k++) {
        x += 40;
        total += 40;
        s = sip_at(x, 5, 0);
        p2os_odom_update(&o, pr, &s);
    }
    assert_near(o.x, total * 0.84 / 1000.0, 1e-9);
    assert_near(o.y, 0.0, 1e-12);
    assert_near(o.theta, 0.0, 1e-12);
    assert_near(o.dist, total * 0.84 / 1000.0, 1e-6);
    /* And back through the wrap the other way. */
    for (int k = 0; k < 1000; k++) {
        x -= 33;
        total -= 33;
        s = sip_at(x, 5, 0);
        p2os_odom_update(&o, pr, &s);
    }
    assert_near(o.x, total * 0.84 / 1000.0, 1e-9);
}

static void test_odometry_start_frame(void **st)
{
    (void)st;
    const p2os_params *pr = p2os_params_for("p2dx");
    /* The robot's counters say heading 1024 (90 degrees) at the start and
     * it drives along its counters' +y: in its start frame that is +x. */
    p2os_odom o;
    p2os_odom_reset(&o);
    p2os_sip s = sip_at(100, 0x7FF0, 1024);
    p2os_odom_update(&o, pr, &s);
    long y = 0x7FF0;
    for (int k = 0; k < 50; k++) {
        y += 20;
        s = sip_at(100, y, 1024);
        p2os_odom_update(&o, pr, &s);
    }
    double d = 50 * 20 * 0.84 / 1000.0;
    assert_near(o.x, d, 1e-3);
    assert_near(o.y, 0.0, 1e-3);
    assert_near(o.theta, 0.0, 1e-12);
    /* It turns left a quarter turn (Th 1024 -> 2048) and drives along the
     * counters' -x: in the start frame +y. */
    s = sip_at(100, y, 2048);
    p2os_odom_update(&o, pr, &s);
    assert_near(o.theta, 1024 * pr->angle_conv, 1e-9);
    long x = 100;
    for (int k = 0; k < 30; k++) {
        x -= 10;
        s = sip_at(x, y, 2048);
        p2os_odom_update(&o, pr, &s);
    }
    assert_near(o.x, d, 1e-3);
    assert_near(o.y, 30 * 10 * 0.84 / 1000.0, 1e-3);
    /* A heading counter that wraps at 4096 (4095 -> 0) stays continuous. */
    p2os_odom_reset(&o);
    s = sip_at(0, 0, 4090);
    p2os_odom_update(&o, pr, &s);
    s = sip_at(0, 0, 3);
    p2os_odom_update(&o, pr, &s);
    assert_near(o.theta, 2 * M_PI - 4087 * pr->angle_conv, 1e-9);
    assert_true(fabs(o.theta) < 0.02);
}

static void test_odometry_reanchor(void **st)
{
    (void)st;
    const p2os_params *pr = p2os_params_for("p2de");
    p2os_odom o;
    p2os_odom_reset(&o);
    p2os_sip s = sip_at(500, 500, 0);
    p2os_odom_update(&o, pr, &s);
    s = sip_at(1500, 500, 0);
    p2os_odom_update(&o, pr, &s);
    double x1 = o.x;
    assert_near(x1, 1000 * 0.969 / 1000.0, 1e-9);
    /* The robot restarts: its counters are 0 again and heading 0; the pose
     * goes on from where it was. */
    p2os_odom_reanchor(&o);
    s = sip_at(0, 0, 0);
    p2os_odom_update(&o, pr, &s);
    assert_near(o.x, x1, 1e-12);
    s = sip_at(100, 0, 0);
    p2os_odom_update(&o, pr, &s);
    assert_near(o.x, x1 + 100 * 0.969 / 1000.0, 1e-9);
}

static void test_params(void **st)
{
    (void)st;
    const p2os_params *p = p2os_params_for("p2dx");
    assert_non_null(p);
    assert_near(p->dist_conv, 0.84, 0);
    assert_near(p->angle_conv, 0.001534, 0);
    assert_near(p->vel_conv, 1.0, 0);
    assert_near(p->range_conv, 0.268, 0);
    assert_near(p->diff_conv, 0.0056, 0);
    assert_near(p->vel2_div, 20.0, 0);
    assert_ptr_equal(p2os_params_for("P2DX"), p);
    assert_ptr_equal(p2os_params_p2dx(), p);
    p = p2os_params_for("p2de");
    assert_non_null(p);
    assert_near(p->dist_conv, 0.969, 0);
    assert_near(p->range_conv, 0.268, 0);
    p = p2os_params_for("p2d8");
    assert_non_null(p);
    assert_near(p->dist_conv, 0.485, 0);
    assert_near(p->range_conv, 1.0, 0);
    p = p2os_params_for("p3dx");
    assert_non_null(p);
    assert_near(p->dist_conv, 0.485, 0);
    assert_near(p->range_conv, 1.0, 0);
    assert_null(p2os_params_for("lynx"));
    assert_null(p2os_params_for(""));
    assert_null(p2os_params_for(NULL));
    /* 4096 heading units make a turn, to 1e-4. */
    assert_near(4096 * p2os_params_p2dx()->angle_conv, 2 * M_PI, 1e-3);
}

/*
 * Every subclass of the Pioneer 2 and 3 family in ARIA's params folder, with
 * the factors its params/<subclass>.p gives (typed here from the files, not
 * from the table under test), read through a SIP such as MobileSim sends:
 * robot type "Pioneer", subtype the subclass, the I/O block and newer
 * firmware's fields after the sonars.
 */
static const struct {
    const char *name;
    double dist, range, diff, max_vel, max_rvel;
    int sonar3_x; /* mm: the front ring of an AT sits further forward */
} aria_models[] = {
    {"p2dx", 0.84, 0.268, 0.0056, 2200, 500, 166},    {"p2de", 0.969, 0.268, 0.0056, 2200, 500, 166},
    {"p2df", 0.485, 0.268, 0.006, 2200, 500, 166},    {"p2d8", 0.485, 1.0, 0.0056, 2200, 500, 166},
    {"p2d8+", 0.485, 1.0, 0.0056, 2200, 500, 166},    {"p2at", 1.32, 0.268, 0.0034, 1200, 300, 245},
    {"p2at8", 1.32, 1.0, 0.0034, 1200, 300, 245},     {"p2at8+", 0.465, 1.0, 0.0034, 1200, 300, 245},
    {"p2ce", 0.826, 0.268, 0.0057, 2200, 500, 166},   {"p2pb", 0.424, 0.268, 0.0056, 2200, 500, 166},
    {"p2pp", 0.485, 0.268, 0.006, 2200, 500, 166},    {"p3dx", 0.485, 1.0, 0.0056, 2200, 500, 166},
    {"p3dx-sh", 1.0, 1.0, 0.0056, 2200, 500, 166},    {"p3at", 0.465, 1.0, 0.0034, 1200, 300, 245},
    {"p3at-sh", 1.0, 1.0, 0.0034, 1200, 300, 245},    {"peoplebot-sh", 1.0, 1.0, 0.006, 2200, 500, 166},
};
#define N_ARIA_MODELS (sizeof aria_models / sizeof aria_models[0])

static void test_aria_models(void **st)
{
    (void)st;
    size_t rows = 0;
    while (p2os_params_table[rows].subclass != NULL) {
        rows++;
    }
    assert_int_equal(rows, N_ARIA_MODELS); /* every row is checked below */
    for (size_t k = 0; k < N_ARIA_MODELS; k++) {
        const char *name = aria_models[k].name;
        const p2os_params *pr = p2os_params_for(name);
        if (pr == NULL) {
            fail_msg("subclass %s is not in the table", name);
        }
        assert_string_equal(pr->subclass, name);
        assert_near(pr->dist_conv, aria_models[k].dist, 0);
        assert_near(pr->range_conv, aria_models[k].range, 0);
        assert_near(pr->diff_conv, aria_models[k].diff, 0);
        assert_near(pr->vel_conv, 1.0, 0);
        assert_near(pr->vel2_div, 20.0, 0);
        assert_near(pr->angle_conv, 0.001534, 0);
        assert_near(pr->max_vel, aria_models[k].max_vel, 0);
        assert_near(pr->max_rvel, aria_models[k].max_rvel, 0);
        assert_int_equal((*pr->sonar)[3][0], aria_models[k].sonar3_x);
        assert_int_equal((*pr->sonar)[3][2], 10); /* the headings are the same on all */
        assert_int_equal((*pr->sonar)[0][2], 90);

        /* Two SIPs: 5000 position units ahead, sonar 3 at 1234 range units. */
        unsigned nums[2] = {3, 9}, ranges[2] = {1234, 700};
        p2os_packet p;
        p2os_sip s;
        p2os_odom o;
        p2os_odom_reset(&o);
        build_sip(&p, 1000, 2000, 0, 0, 0, 130, 0, 0, 0x1F, 0, 2, nums, ranges, 1, 12);
        assert_int_equal(p2os_sip_parse(&p, &s), 0);
        p2os_odom_update(&o, pr, &s);
        build_sip(&p, 6000, 2000, 0, 300, 300, 130, 0, 0, 0x1F, 0, 2, nums, ranges, 1, 12);
        assert_int_equal(p2os_sip_parse(&p, &s), 0);
        p2os_odom_update(&o, pr, &s);
        assert_near(o.x, 5000 * aria_models[k].dist / 1000.0, 1e-9);
        assert_near(o.y, 0.0, 1e-12);
        assert_int_equal(s.sonar_num[0], 3);
        assert_near(s.sonar_range[0] * pr->range_conv, 1234 * aria_models[k].range, 1e-9);
    }
    /* Names are matched as ARIA matches them: case aside, exactly. */
    assert_ptr_equal(p2os_params_for("P3DX-SH"), p2os_params_for("p3dx-sh"));
    assert_null(p2os_params_for("p3dx-s"));
    assert_null(p2os_params_for("p3dx-sh-lms1xx"));
    char names[400];
    p2os_params_names(names, sizeof names);
    assert_non_null(strstr(names, "p2dx, p2de, "));
    assert_non_null(strstr(names, ", peoplebot-sh"));
    p2os_params_names(names, 8); /* a short buffer is cut, not overrun */
    assert_true(strlen(names) < 8);
}

static void test_motion_args(void **st)
{
    (void)st;
    int l, r;
    /* VEL2: high byte left, low byte right, signed counts. */
    assert_int_equal(p2os_vel2_pack(10, 20), (10 << 8) | 20);
    assert_int_equal(p2os_vel2_pack(-1, 1), -255); /* 0xFF01 as a signed word */
    assert_int_equal(p2os_vel2_pack(1, -1), 0x01FF);
    assert_int_equal(p2os_vel2_pack(300, -300), (int16_t)0x7F80);
    for (int a = -128; a <= 127; a += 5) {
        for (int b = -128; b <= 127; b += 7) {
            p2os_vel2_unpack(p2os_vel2_pack(a, b), &l, &r);
            assert_int_equal(l, a);
            assert_int_equal(r, b);
        }
    }
    /* The argument as it arrives: a negative integer of absolute value
     * 255 is 0xFF01. */
    p2os_vel2_unpack(-255, &l, &r);
    assert_int_equal(l, -1);
    assert_int_equal(r, 1);
    assert_int_equal(p2os_round_sat(2.5, 10), 3);
    assert_int_equal(p2os_round_sat(-2.5, 10), -3);
    assert_int_equal(p2os_round_sat(1e9, 32767), 32767);
    assert_int_equal(p2os_round_sat(-1e9, 32767), -32767);
    assert_int_equal(p2os_round_sat(NAN, 5), 0);
    assert_string_equal(p2os_cmd_name(P2OS_VEL2), "VEL2");
    assert_string_equal(p2os_cmd_name(P2OS_E_STOP), "E_STOP");
    assert_null(p2os_cmd_name(200));
    assert_true(p2os_is_sip(0x32) && p2os_is_sip(0x33) && !p2os_is_sip(0x34));
}

static void test_norm_angle(void **st)
{
    (void)st;
    assert_near(hal_norm_angle(M_PI), M_PI, 1e-12);
    assert_near(hal_norm_angle(-M_PI), M_PI, 1e-12);
    assert_near(hal_norm_angle(3 * M_PI / 2), -M_PI / 2, 1e-12);
    assert_near(hal_norm_angle(-7 * M_PI), M_PI, 1e-9);
    assert_near(hal_norm_angle(INFINITY), 0.0, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sip_fields),
        cmocka_unit_test(test_sip_malformed),
        cmocka_unit_test(test_sip_encode_roundtrip),
        cmocka_unit_test(test_wrap15),
        cmocka_unit_test(test_odometry_wraps),
        cmocka_unit_test(test_odometry_start_frame),
        cmocka_unit_test(test_odometry_reanchor),
        cmocka_unit_test(test_params),
        cmocka_unit_test(test_aria_models),
        cmocka_unit_test(test_motion_args),
        cmocka_unit_test(test_norm_angle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
