/* test_lcm_msg.c: the LCM messages: encode/decode round trips of every
 * type, the hal <-> message conversions (descriptions with every sensor
 * kind, frames with laser beams and no-echo readings), their checks, the
 * walk of the bytes before decoding (lcm/fgctl_wire.h: what the encoder
 * writes passes, cut or malformed messages do not), and what a client gets
 * from an in-process server over memq://. */
#include <lcm/lcm.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "hal/sim/hal_sim.h"
#include "lcm/fgctl_msg.h"
#include "host/simulator/sim_serve.h"
#include "lcm/fgctl_wire.h"
#include "lcmtypes/fgctl_cmd_t.h"
#include "lcmtypes/fgctl_desc_t.h"
#include "lcmtypes/fgctl_frame_t.h"
#include "lcmtypes/fgctl_hello_t.h"
#include "lcmtypes/fgctl_status_t.h"
#include "lcmtypes/fgctl_world_t.h"
#include "hal/hal_robot.h"

/* Encode then decode through the generated functions. (A truncated buffer
 * is refused too, but lcm-gen's decoder leaks what it had allocated.) */
#define ROUND_TRIP(type, in, out)                                                                 \
    do {                                                                                          \
        int n_ = type##_encoded_size(in);                                                         \
        assert_true(n_ > 0);                                                                      \
        void *buf_ = malloc((size_t)n_);                                                          \
        assert_int_equal(type##_encode(buf_, 0, n_, in), n_);                                     \
        assert_int_equal(type##_decode(buf_, 0, n_, out), n_);                                    \
        free(buf_);                                                                               \
    } while (0)

static void assert_desc_equal(const hal_robot_desc *a, const hal_robot_desc *b)
{
    assert_string_equal(a->name, b->name);
    assert_string_equal(a->model, b->model);
    assert_int_equal(a->n_sensors, b->n_sensors);
    for (int i = 0; i < a->n_sensors; i++) {
        const hal_sensor_desc *x = &a->sensor[i], *y = &b->sensor[i];
        assert_int_equal(x->kind, y->kind);
        assert_true(x->x == y->x && x->y == y->y && x->heading == y->heading);
        assert_true(x->range_min == y->range_min && x->range_max == y->range_max);
        assert_true(x->beam == y->beam);
        assert_int_equal(x->n_beams, y->n_beams);
    }
    assert_true(a->wheel_base == b->wheel_base && a->wheel_radius == b->wheel_radius);
    assert_true(a->v_max == b->v_max && a->w_max == b->w_max && a->wheel_max == b->wheel_max);
    assert_true(a->accel_max == b->accel_max && a->v_safe == b->v_safe && a->w_safe == b->w_safe);
    assert_true(a->radius == b->radius);
    assert_int_equal(a->n_footprint, b->n_footprint);
    for (int i = 0; i < a->n_footprint; i++) {
        assert_true(a->footprint[i][0] == b->footprint[i][0]);
        assert_true(a->footprint[i][1] == b->footprint[i][1]);
    }
}

static void assert_frame_equal(const hal_frame *a, const hal_frame *b)
{
    assert_true(a->t == b->t);
    assert_int_equal(a->seq, b->seq);
    assert_int_equal(a->n_ranges, b->n_ranges);
    for (int i = 0; i < a->n_ranges; i++) {
        assert_true(a->range[i] == b->range[i]); /* inf == inf */
    }
    assert_int_equal(a->n_scan, b->n_scan);
    for (int i = 0; i < a->n_scan; i++) {
        assert_true(a->scan[i] == b->scan[i]);
    }
    assert_int_equal(a->bumpers, b->bumpers);
    assert_int_equal(a->pose_source, b->pose_source);
    assert_true(a->x == b->x && a->y == b->y && a->theta == b->theta);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            assert_true(a->pose_cov[i][j] == b->pose_cov[i][j]);
        }
    }
}

/* A Pioneer with an IR sensor and two lasers added: every kind. */
static hal_robot_desc every_kind(void)
{
    hal_robot_desc d = hal_robot_pioneer2dx();
    snprintf(d.name, sizeof d.name, "r1");
    hal_sensor_desc ir = {HAL_IR, 0.1, 0.05, 0.3, 0.02, 0.8, 0.1, 1};
    hal_sensor_desc la = {HAL_LASER, 0.15, 0.0, 0.0, 0.05, 8.0, M_PI, 181};
    hal_sensor_desc lb = {HAL_LASER, -0.2, 0.0, M_PI, 0.05, 8.0, M_PI / 2, 91};
    d.sensor[d.n_sensors++] = ir;
    d.sensor[d.n_sensors++] = la;
    d.sensor[d.n_sensors++] = lb;
    return d;
}

static void test_desc_round_trip(void **state)
{
    (void)state;
    hal_robot_desc in[3] = {hal_robot_pioneer2dx(), hal_robot_labmate(), every_kind()};
    for (int k = 0; k < 3; k++) {
        fgctl_desc_t m;
        memset(&m, 0, sizeof m);
        assert_int_equal(fgctl_msg_desc_to(&in[k], &m), HAL_OK);
        m.session = "sess-1";
        m.seq = 42;
        m.world = "w";
        m.mode = FGCTL_DESC_T_MODE_LOCKSTEP;
        m.goal_x = 9.5;
        m.goal_y = -1.25;
        m.client_id = 77;
        fgctl_desc_t out[2];
        memset(out, 0, sizeof out);
        ROUND_TRIP(fgctl_desc_t, &m, out);
        assert_string_equal(out[0].session, "sess-1");
        assert_int_equal(out[0].seq, 42);
        assert_int_equal(out[0].mode, FGCTL_DESC_T_MODE_LOCKSTEP);
        assert_true(out[0].goal_x == 9.5 && out[0].goal_y == -1.25);
        assert_int_equal(out[0].client_id, 77);
        hal_robot_desc back;
        char why[256] = "";
        assert_int_equal(fgctl_msg_desc_from(&out[0], &back, why, sizeof why), HAL_OK);
        assert_desc_equal(&in[k], &back);
        fgctl_desc_t_decode_cleanup(&out[0]);
        fgctl_msg_desc_free(&m);
    }
}

static void test_desc_checks(void **state)
{
    (void)state;
    hal_robot_desc d = every_kind(), back;
    fgctl_desc_t m;
    memset(&m, 0, sizeof m);
    assert_int_equal(fgctl_msg_desc_to(&d, &m), HAL_OK);
    char why[256];
    m.sensor[2].kind = 9;
    assert_int_equal(fgctl_msg_desc_from(&m, &back, why, sizeof why), HAL_ERR_ARG);
    assert_non_null(strstr(why, "kind 9"));
    m.sensor[2].kind = FGCTL_SENSOR_T_SONAR;
    m.sensor[1].n_beams = 0;
    assert_int_equal(fgctl_msg_desc_from(&m, &back, why, sizeof why), HAL_ERR_ARG);
    m.sensor[1].n_beams = 1;
    int16_t n = m.n_sensors;
    m.n_sensors = HAL_MAX_SENSORS + 1;
    assert_int_equal(fgctl_msg_desc_from(&m, &back, why, sizeof why), HAL_ERR_ARG);
    m.n_sensors = n;
    double vmax = m.v_max;
    m.v_max = -1.0; /* hal_robot_check refuses it */
    assert_int_equal(fgctl_msg_desc_from(&m, &back, why, sizeof why), HAL_ERR_ARG);
    m.v_max = vmax;
    assert_int_equal(fgctl_msg_desc_from(&m, &back, why, sizeof why), HAL_OK);
    fgctl_msg_desc_free(&m);
}

static void test_frame_round_trip(void **state)
{
    (void)state;
    hal_robot_desc d = every_kind();
    hal_frame f;
    hal_frame_clear(&f, &d);
    assert_int_equal(f.n_scan, 181 + 91);
    f.t = 12.5;
    f.seq = 125;
    for (int i = 0; i < f.n_ranges; i++) {
        f.range[i] = (i % 3 == 0) ? HAL_NO_ECHO : 0.1 * i;
    }
    for (int i = 0; i < f.n_scan; i++) {
        f.scan[i] = (i % 7 == 0) ? HAL_NO_ECHO : 0.01 * i;
    }
    f.bumpers = 2;
    f.pose_source = HAL_POSE_GLOBAL;
    f.x = 1.5;
    f.y = -2.25;
    f.theta = -3.0;
    for (int i = 0; i < 9; i++) {
        f.pose_cov[i / 3][i % 3] = i * 0.001;
    }
    fgctl_frame_t m;
    memset(&m, 0, sizeof m);
    fgctl_msg_frame_to(&f, &m);
    m.session = "s";
    m.seq = 125;
    m.robot = "r1";
    fgctl_frame_t out[2];
    memset(out, 0, sizeof out);
    ROUND_TRIP(fgctl_frame_t, &m, out);
    assert_true(isinf(out[0].range[0]) && out[0].range[0] > 0);
    hal_frame back;
    assert_int_equal(fgctl_msg_frame_from(&out[0], &d, &back), HAL_OK);
    assert_frame_equal(&f, &back);
    /* counts that do not match the description are refused */
    out[0].n_scan = 10;
    assert_int_equal(fgctl_msg_frame_from(&out[0], &d, &back), HAL_ERR_ARG);
    out[0].n_scan = (int16_t)f.n_scan;
    out[0].n_ranges = 3;
    assert_int_equal(fgctl_msg_frame_from(&out[0], &d, &back), HAL_ERR_ARG);
    out[0].n_ranges = (int16_t)f.n_ranges;
    out[0].pose_source = 7;
    assert_int_equal(fgctl_msg_frame_from(&out[0], &d, &back), HAL_ERR_ARG);
    out[0].pose_source = FGCTL_FRAME_T_POSE_GLOBAL;
    fgctl_frame_t_decode_cleanup(&out[0]);
}

static void test_small_messages(void **state)
{
    (void)state;
    fgctl_cmd_t c = {"abc", 7, 123456789012345LL, 6, 0.25, -0.5, FGCTL_CMD_T_FLAG_STOP, 1, 3.0, 4.0};
    fgctl_cmd_t co[2];
    memset(co, 0, sizeof co);
    ROUND_TRIP(fgctl_cmd_t, &c, co);
    assert_string_equal(co[0].session, "abc");
    assert_int_equal(co[0].seq, 7);
    assert_true(co[0].client_id == 123456789012345LL);
    assert_int_equal(co[0].frame_seq, 6);
    assert_true(co[0].v == 0.25 && co[0].w == -0.5);
    assert_int_equal(co[0].flags, FGCTL_CMD_T_FLAG_STOP);
    assert_true(co[0].has_goal == 1 && co[0].goal_x == 3.0 && co[0].goal_y == 4.0);
    fgctl_cmd_t_decode_cleanup(&co[0]);

    fgctl_hello_t h = {"", 1, 99, "r2"};
    fgctl_hello_t ho[2];
    memset(ho, 0, sizeof ho);
    ROUND_TRIP(fgctl_hello_t, &h, ho);
    assert_string_equal(ho[0].session, "");
    assert_string_equal(ho[0].robot, "r2");
    fgctl_hello_t_decode_cleanup(&ho[0]);

    char *names[2] = {"a", "b"};
    fgctl_world_t w = {"s", 3, "head-on", 12, 1.6, 1, 0.1, 2.5, 25, 2, names, "world head-on\n"};
    fgctl_world_t wo[2];
    memset(wo, 0, sizeof wo);
    ROUND_TRIP(fgctl_world_t, &w, wo);
    assert_int_equal(wo[0].n_robots, 2);
    assert_string_equal(wo[0].robots[1], "b");
    assert_string_equal(wo[0].text, "world head-on\n");
    fgctl_world_t_decode_cleanup(&wo[0]);

    fgctl_robot_status_t rs[2];
    memset(rs, 0, sizeof rs);
    rs[0].robot = "a";
    rs[0].x = 1.0;
    rs[0].reached_goal = 1;
    rs[0].t_reached = 4.5;
    rs[1].robot = "b";
    rs[1].collisions = 3;
    rs[1].client = FGCTL_ROBOT_STATUS_T_CLIENT_SILENT;
    fgctl_status_t st = {"s", 25, 2.5, 0, 0, 2, rs, 0};
    fgctl_status_t so[2];
    memset(so, 0, sizeof so);
    ROUND_TRIP(fgctl_status_t, &st, so);
    assert_int_equal(so[0].n_robots, 2);
    assert_true(so[0].robots[0].reached_goal && so[0].robots[0].t_reached == 4.5);
    assert_int_equal(so[0].robots[1].collisions, 3);
    assert_int_equal(so[0].robots[1].client, FGCTL_ROBOT_STATUS_T_CLIENT_SILENT);
    fgctl_status_t_decode_cleanup(&so[0]);
}

/* An encoded message (malloc'd, *n bytes) and its walker: the walker
 * takes exactly the encoder's bytes (and ignores what follows, as the
 * generated stub does) and refuses every shorter cut. */
typedef long (*wire_len_fn)(const void *, size_t);

static void check_walk(const uint8_t *buf, int n, wire_len_fn len_of)
{
    assert_int_equal(len_of(buf, (size_t)n), n);
    uint8_t *more = malloc((size_t)n + 3);
    assert_non_null(more);
    memcpy(more, buf, (size_t)n);
    memset(more + n, 0xAB, 3);
    assert_int_equal(len_of(more, (size_t)n + 3), n);
    free(more);
    for (int k = 0; k < n; k++) {
        assert_int_equal(len_of(buf, (size_t)k), -1);
    }
}

#define ENCODE(type, in, buf, n)                                                                  \
    do {                                                                                          \
        n = type##_encoded_size(in);                                                              \
        buf = malloc((size_t)n);                                                                  \
        assert_non_null(buf);                                                                     \
        assert_int_equal(type##_encode(buf, 0, n, in), n);                                        \
    } while (0)

static void test_wire_walks_every_type(void **state)
{
    (void)state;
    uint8_t *buf;
    int n;
    fgctl_cmd_t c = {"abc", 7, 99, 6, 0.25, -0.5, FGCTL_CMD_T_FLAG_STOP, 1, 3.0, 4.0};
    ENCODE(fgctl_cmd_t, &c, buf, n);
    check_walk(buf, n, fgctl_wire_cmd_len);
    assert_int_equal(fgctl_wire_hello_len(buf, (size_t)n), -1); /* another type's hash */
    free(buf);
    fgctl_hello_t h = {"", 1, 99, "r2"};
    ENCODE(fgctl_hello_t, &h, buf, n);
    check_walk(buf, n, fgctl_wire_hello_len);
    free(buf);
    fgctl_control_t ctl = {"s", 3, 42, FGCTL_CONTROL_T_OP_STEP};
    ENCODE(fgctl_control_t, &ctl, buf, n);
    check_walk(buf, n, fgctl_wire_control_len);
    free(buf);
    char *names[2] = {"a", "bb"};
    fgctl_world_t w = {"s", 3, "head-on", 12, 1.6, 1, 0.1, 2.5, 25, 2, names, "world head-on\n"};
    ENCODE(fgctl_world_t, &w, buf, n);
    check_walk(buf, n, fgctl_wire_world_len);
    free(buf);
    fgctl_robot_status_t rs[2];
    memset(rs, 0, sizeof rs);
    rs[0].robot = "a";
    rs[1].robot = "bb";
    fgctl_status_t st = {"s", 25, 2.5, 0, 0, 2, rs, 0};
    ENCODE(fgctl_status_t, &st, buf, n);
    check_walk(buf, n, fgctl_wire_status_len);
    free(buf);
    double range[2] = {1.0, INFINITY}, scan[3] = {0.5, 0.6, 0.7};
    fgctl_frame_t f;
    memset(&f, 0, sizeof f);
    f.session = "s";
    f.robot = "r1";
    f.n_ranges = 2;
    f.range = range;
    f.n_scan = 3;
    f.scan = scan;
    ENCODE(fgctl_frame_t, &f, buf, n);
    check_walk(buf, n, fgctl_wire_frame_len);
    free(buf);
    double fx[3] = {0.2, -0.2, -0.2}, fy[3] = {0.0, 0.2, -0.2};
    fgctl_sensor_t sen[2];
    memset(sen, 0, sizeof sen);
    sen[0].n_beams = 1;
    sen[1].kind = FGCTL_SENSOR_T_LASER;
    sen[1].n_beams = 19;
    fgctl_desc_t d;
    memset(&d, 0, sizeof d);
    d.session = "s";
    d.world = "w";
    d.robot = "r1";
    d.model = "pioneer2dx";
    d.n_footprint = 3;
    d.footprint_x = fx;
    d.footprint_y = fy;
    d.n_sensors = 2;
    d.sensor = sen;
    ENCODE(fgctl_desc_t, &d, buf, n);
    check_walk(buf, n, fgctl_wire_desc_len);
    free(buf);
    double in[4] = {12.5, 3, 0.4, INFINITY}, deg[2] = {0.75, 0.25};
    char *in_names[4] = {"Heading", "Left", "Front", "Right"};
    int16_t rule[2] = {3, 17};
    char *text[2] = {"Heading is Ahead -> LinVel is Fast", "Front is Near -> LinVel is Stop"};
    fgctl_state_t ss;
    memset(&ss, 0, sizeof ss);
    ss.session = "s";
    ss.robot = "r1";
    ss.base = 1;
    ss.base_name = "BL";
    ss.v_limit = INFINITY;
    ss.n_inputs = 4;
    ss.inputs = in;
    ss.input_names = in_names;
    ss.n_fired = 2;
    ss.fired_rule = rule;
    ss.fired_degree = deg;
    ss.fired_text = text;
    ENCODE(fgctl_state_t, &ss, buf, n);
    check_walk(buf, n, fgctl_wire_state_len);
    fgctl_state_t back;
    assert_int_equal(fgctl_wire_decode_state(buf, (size_t)n, &back), 0);
    assert_string_equal(back.base_name, "BL");
    assert_int_equal(back.n_fired, 2);
    assert_int_equal(back.fired_rule[1], 17);
    assert_string_equal(back.fired_text[1], text[1]);
    assert_string_equal(back.input_names[3], "Right");
    assert_true(isinf(back.v_limit) && isinf(back.inputs[3]));
    fgctl_state_t_decode_cleanup(&back);
    /* a negative count of fired rules */
    int at_n_fired = n - (int)(2 * 2 + 2 * 8 + 4 + strlen(text[0]) + 1 + 4 + strlen(text[1]) + 1) - 1;
    assert_int_equal(buf[at_n_fired], 2);
    buf[at_n_fired] = 0xFF;
    assert_int_equal(fgctl_wire_state_len(buf, (size_t)n), -1);
    free(buf);
}

/* What lcm-gen's decoder takes but reads past, or leaks on: refused. */
static void test_wire_refuses_malformed(void **state)
{
    (void)state;
    uint8_t *buf;
    int n;
    fgctl_cmd_t c = {"abc", 7, 99, 6, 0.25, -0.5, 0, 0, 0.0, 0.0};
    ENCODE(fgctl_cmd_t, &c, buf, n);
    fgctl_cmd_t m;
    assert_int_equal(fgctl_wire_decode_cmd(buf, (size_t)n, &m), 0);
    assert_string_equal(m.session, "abc");
    fgctl_cmd_t_decode_cleanup(&m);
    /* the session without its NUL: length 4 -> 3, the NUL cut out (strcmp
     * on the decoded session read past it) */
    uint8_t *bad = malloc((size_t)n);
    assert_non_null(bad);
    memcpy(bad, buf, 15);
    memcpy(bad + 15, buf + 16, (size_t)n - 16);
    bad[11] = 3;
    assert_int_equal(fgctl_wire_cmd_len(bad, (size_t)n - 1), -1);
    assert_int_equal(fgctl_wire_decode_cmd(bad, (size_t)n - 1, &m), -1);
    assert_null(m.session);
    /* a string of length 0: no room even for the NUL */
    memcpy(bad, buf, 8);
    memset(bad + 8, 0, 4);
    memcpy(bad + 12, buf + 16, (size_t)n - 16);
    assert_int_equal(fgctl_wire_cmd_len(bad, (size_t)n - 4), -1);
    /* a length past the end */
    memcpy(bad, buf, (size_t)n);
    bad[8] = 0x7f;
    assert_int_equal(fgctl_wire_cmd_len(bad, (size_t)n), -1);
    /* a negative length (lcm-gen asks malloc for a huge size; fuzz_lcm_server's
     * seed regress-negative-string-length) */
    bad[8] = 0xff;
    assert_int_equal(fgctl_wire_cmd_len(bad, (size_t)n), -1);
    free(bad);
    free(buf);
    /* a negative count (lcm-gen asks malloc for a huge size) */
    double range[1] = {1.0};
    fgctl_frame_t f;
    memset(&f, 0, sizeof f);
    f.session = "s";
    f.robot = "r";
    f.n_ranges = 1;
    f.range = range;
    ENCODE(fgctl_frame_t, &f, buf, n);
    size_t at = 8 + 6 + 8 + 6 + 8; /* hash, session, seq, robot, t */
    assert_true(buf[at] == 0 && buf[at + 1] == 1);
    buf[at] = 0xff; /* n_ranges = -255 */
    assert_int_equal(fgctl_wire_frame_len(buf, (size_t)n), -1);
    fgctl_frame_t fm;
    assert_int_equal(fgctl_wire_decode_frame(buf, (size_t)n, &fm), -1);
    free(buf);
}

/* Server and client in one process over memq: what the client is told is
 * what the simulation has. */
static void test_server_to_client(void **state)
{
    (void)state;
    lcm_t *lcm = lcm_create("memq://");
    assert_non_null(lcm);
    world_t w;
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_builtin(&w, "crossing", err, sizeof err), 0);
    sim_serve_opts o = sim_serve_default_opts();
    o.lockstep = 1;
    o.session = "msg-test";
    sim_serve_t *s = sim_serve_create(&w, &o, NULL, lcm, err, sizeof err);
    assert_non_null(s);
    hal_t h;
    assert_int_equal(hal_simlcm_init_shared(&h, lcm, "r3", NULL), HAL_OK);
    double gx, gy;
    assert_int_equal(hal_simlcm_goal(&h, &gx, &gy), HAL_ERR_STATE);
    assert_int_equal(hal_open(&h), HAL_OK);
    assert_string_equal(hal_simlcm_session(&h), "msg-test");
    assert_int_equal(hal_simlcm_lockstep(&h), 1);
    int ri = world_find_robot(&w, "r3");
    hal_robot_desc d;
    assert_int_equal(hal_describe(&h, &d), HAL_OK);
    assert_desc_equal(&d, sim_robot_desc(sim_serve_sim(s), ri));
    assert_int_equal(hal_simlcm_goal(&h, &gx, &gy), HAL_OK);
    assert_true(gx == w.robot[ri].goal_x && gy == w.robot[ri].goal_y);
    hal_frame f, truth;
    assert_int_equal(hal_read(&h, &f, 1.0), HAL_OK);
    assert_int_equal(sim_frame(sim_serve_sim(s), ri, &truth), HAL_OK);
    assert_frame_equal(&f, &truth);
    assert_int_equal(f.seq, 0);
    assert_true(hal_now(&h) == f.t);
    assert_int_equal(hal_sleep_until(&h, 1e9), HAL_OK); /* never waits */
    hal_close(&h);
    sim_serve_destroy(s);
    world_free(&w);
    lcm_destroy(lcm);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_desc_round_trip),
        cmocka_unit_test(test_desc_checks),
        cmocka_unit_test(test_frame_round_trip),
        cmocka_unit_test(test_small_messages),
        cmocka_unit_test(test_wire_walks_every_type),
        cmocka_unit_test(test_wire_refuses_malformed),
        cmocka_unit_test(test_server_to_client),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
