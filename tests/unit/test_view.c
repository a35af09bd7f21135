/* test_view.c: the viewer's model (host/view/vw_model.h): messages in,
 * the page's JSON out, one session, bad messages counted; the LCM log
 * reader and player (vw_log.h). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hal/sim/hal_sim.h"
#include "host/view/vw_log.h"
#include "host/view/vw_model.h"
#include "lcm/fgctl_wire.h"

/* Encode m of type T into a malloc'd buffer: its size. */
#define ENC(T, m, buf)                                                                            \
    ({                                                                                            \
        int n_ = T##_encoded_size(m);                                                             \
        buf = malloc((size_t)n_);                                                                 \
        assert_int_equal(T##_encode(buf, 0, n_, m), n_);                                          \
        n_;                                                                                       \
    })

static int feed_world(vw_model *m, const char *session, const char *text)
{
    char *names[2] = {"a", "b"};
    fgctl_world_t w = {(char *)session, 1, "box", 6, 4, 1, 0.1, 0, 0, 2, names, (char *)text};
    void *buf;
    int n = ENC(fgctl_world_t, &w, buf);
    int rc = vw_model_feed(m, "FGCTL_WORLD", buf, (size_t)n);
    free(buf);
    return rc;
}

static int feed_state(vw_model *m, const char *session, const char *robot, const char *base)
{
    double deg[1] = {0.75};
    int16_t rule[1] = {4};
    char *text[1] = {"Heading is Ahead -> LinVel is Fast"};
    fgctl_state_t s;
    memset(&s, 0, sizeof s);
    s.session = (char *)session;
    s.seq = 7;
    s.robot = (char *)robot;
    s.base_name = (char *)base;
    s.guard = FGCTL_STATE_T_GUARD_LIMITED;
    s.v_limit = 0.125;
    s.n_fired = 1;
    s.fired_rule = rule;
    s.fired_degree = deg;
    s.fired_text = text;
    s.input_names = NULL;
    void *buf;
    int n = ENC(fgctl_state_t, &s, buf);
    char ch[64];
    snprintf(ch, sizeof ch, "FGCTL_STATE_%s", robot);
    int rc = vw_model_feed(m, ch, buf, (size_t)n);
    free(buf);
    return rc;
}

static void test_model_world_and_state(void **state)
{
    (void)state;
    vw_model m;
    vw_model_init(&m, NULL);
    assert_int_equal(feed_world(&m, "s1", "world box\nbounds 6 4\nbox 3 2 1 1 0\n"), VW_TAKEN);
    assert_int_equal(m.n_robots, 2);
    assert_int_equal(feed_state(&m, "s1", "a", "BL"), VW_TAKEN);
    const vw_robot *a = vw_model_robot(&m, "a");
    assert_non_null(a);
    assert_string_equal(a->st.base, "BL");
    vw_buf b;
    vw_buf_init(&b);
    vw_model_snapshot(&m, "\"source\":\"live\"", &b);
    assert_non_null(strstr(b.p, "\"base\":\"BL\""));
    assert_non_null(strstr(b.p, "\"guard\":\"limited\""));
    assert_non_null(strstr(b.p, "\"v_limit\":0.125"));
    assert_non_null(strstr(b.p, "[0.7500,\"Heading is Ahead -> LinVel is Fast\"]"));
    assert_non_null(strstr(b.p, "\"source\":\"live\"}"));
    vw_buf_reset(&b);
    vw_model_scene(&m, &b);
    assert_non_null(strstr(b.p, "\"world\":\"box\""));
    assert_non_null(strstr(b.p, "{\"poly\":[")); /* the box, as its outline */
    vw_buf_free(&b);
    vw_model_free(&m);
}

static void test_model_sessions_and_bad_bytes(void **state)
{
    (void)state;
    vw_model m;
    vw_model_init(&m, NULL);
    assert_int_equal(feed_world(&m, "s1", ""), VW_TAKEN);
    assert_int_equal(feed_state(&m, "other", "a", "BR"), VW_IGNORED);
    assert_int_equal(m.other_session, 1u);
    assert_string_equal(vw_model_robot(&m, "a")->st.base, "");
    uint8_t junk[40] = {1, 2, 3};
    assert_int_equal(vw_model_feed(&m, "FGCTL_STATE_a", junk, sizeof junk), VW_BAD);
    assert_int_equal(vw_model_feed(&m, "FGCTL_FRAME_a", junk, 3), VW_BAD);
    assert_int_equal(m.bad, 2u);
    assert_int_equal(vw_model_feed(&m, "SOMETHING_ELSE", junk, 3), VW_IGNORED);
    assert_int_equal(m.unknown, 1u);
    /* A world of another session is a new run: the view follows it. */
    uint64_t scene = m.scene_version;
    assert_int_equal(feed_world(&m, "s2", ""), VW_TAKEN);
    assert_string_equal(m.session, "s2");
    assert_true(m.scene_version > scene);
    vw_model_free(&m);
    /* Unless one session was asked for. */
    vw_model_init(&m, "s1");
    assert_int_equal(feed_world(&m, "s2", ""), VW_IGNORED);
    assert_int_equal(feed_world(&m, "s1", ""), VW_TAKEN);
    vw_model_free(&m);
}

static void test_channels(void **state)
{
    (void)state;
    vw_model m;
    vw_model_init(&m, NULL);
    assert_int_equal(vw_model_only(&m, "FGCTL_STATE_a"), 0);
    assert_int_equal(feed_world(&m, "s1", ""), VW_IGNORED); /* not asked for */
    assert_int_equal(feed_state(&m, "s1", "a", "BG"), VW_TAKEN);
    assert_int_equal(m.only_heard[0], 1u);
    vw_model_reset(&m); /* a log played again keeps the choice */
    assert_int_equal(m.n_only, 1);
    assert_int_equal(feed_world(&m, "s1", ""), VW_IGNORED);
    vw_model_free(&m);
    assert_true(vw_channel_known("FGCTL_WORLD"));
    assert_true(vw_channel_known("FGCTL_STATE_r1"));
    assert_false(vw_channel_known("FGCTL_STATE_"));
    assert_false(vw_channel_known("FGCTL_NOPE"));
    assert_false(vw_channel_known("POSE"));
}

static void put_be(FILE *f, uint64_t v, int k)
{
    for (int i = k - 1; i >= 0; i--) {
        fputc((int)(v >> (8 * i)) & 0xff, f);
    }
}

static void put_event(FILE *f, int64_t t_us, const char *ch, const void *data, uint32_t n)
{
    put_be(f, 0xEDA1DA01u, 4);
    put_be(f, 0, 8);
    put_be(f, (uint64_t)t_us, 8);
    put_be(f, strlen(ch), 4);
    put_be(f, n, 4);
    fwrite(ch, 1, strlen(ch), f);
    fwrite(data, 1, n, f);
}

/* A log of a world and two statuses 1 s apart. */
static void write_log(const char *path, int cut)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    char *names[1] = {"a"};
    fgctl_world_t w = {"s", 1, "box", 6, 4, 1, 0.1, 0, 0, 1, names, ""};
    void *buf;
    int n = ENC(fgctl_world_t, &w, buf);
    put_event(f, 1000000, "FGCTL_WORLD", buf, (uint32_t)n);
    free(buf);
    fgctl_robot_status_t rs;
    memset(&rs, 0, sizeof rs);
    rs.robot = "a";
    for (int k = 1; k <= 2; k++) {
        rs.x = k;
        fgctl_status_t st = {"s", k, 0.1 * k, 1, 0, 1, &rs, 0};
        n = ENC(fgctl_status_t, &st, buf);
        put_event(f, 1000000 + 1000000 * k, "FGCTL_STATUS", buf, (uint32_t)n);
        free(buf);
    }
    if (cut) {
        put_be(f, 0xEDA1DA01u, 4); /* a writer killed in the next header */
    }
    fclose(f);
}

static void test_log_and_player(void **state)
{
    (void)state;
    char path[] = "/tmp/test_view_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    write_log(path, 0);
    vw_log log;
    int io;
    char err[512];
    assert_int_equal(vw_log_read(&log, path, &io, err, sizeof err), 0);
    assert_int_equal(log.n, 3u);
    vw_player p;
    vw_model m;
    vw_model_init(&m, NULL);
    vw_player_init(&p, &log);
    assert_true(fabs(vw_player_length(&p) - 2.0) < 1e-9);
    vw_player_tick(&p, &m, 1.5); /* the world and the first status */
    assert_int_equal(m.step, 1);
    assert_true(vw_model_robot(&m, "a")->x == 1.0);
    vw_player_step(&p, &m);
    assert_int_equal(m.step, 2);
    assert_false(p.playing);
    vw_player_seek(&p, &m, 0.5); /* back: the model starts over */
    assert_int_equal(m.step, 0);
    assert_int_equal(m.have_world, 1);
    vw_model_free(&m);
    vw_log_free(&log);

    write_log(path, 1);
    assert_int_equal(vw_log_read(&log, path, &io, err, sizeof err), 0);
    assert_int_equal(log.cut_short, 1);
    assert_int_equal(log.n, 3u);
    vw_log_free(&log);

    FILE *f = fopen(path, "w");
    fputs("this is not a log\n", f);
    fclose(f);
    assert_int_equal(vw_log_read(&log, path, &io, err, sizeof err), -1);
    assert_int_equal(io, 0);
    assert_non_null(strstr(err, ": byte 0: not an LCM log"));
    f = fopen(path, "w");
    fclose(f);
    assert_int_equal(vw_log_read(&log, path, &io, err, sizeof err), -1);
    assert_non_null(strstr(err, "empty"));
    unlink(path);
    assert_int_equal(vw_log_read(&log, path, &io, err, sizeof err), -1);
    assert_int_equal(io, 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_model_world_and_state),
        cmocka_unit_test(test_model_sessions_and_bad_bytes),
        cmocka_unit_test(test_channels),
        cmocka_unit_test(test_log_and_player),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
