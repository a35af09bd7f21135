/* test_lcm_session.c: sessions and sequence numbers. The server ignores
 * commands of another session, stale and repeated ones, and other clients'
 * commands for a robot that is driven; the client ignores frames of another
 * session, stale and repeated ones; a second simulation on the same LCM
 * cannot drive this one's robots; open fails with a clear message. All
 * over memq:// in one process, the server's wall clock a fake one. */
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
#include "lcmtypes/fgctl_cmd_t.h"
#include "lcmtypes/fgctl_frame_t.h"

static double fake_now;
static double fake_clock(void *user)
{
    (void)user;
    return fake_now;
}

typedef struct {
    lcm_t *lcm;
    world_t w;
    sim_serve_t *s;
} fx_t;

static sim_serve_t *make_server(lcm_t *lcm, world_t *w, const char *session, int lockstep)
{
    sim_serve_opts o = sim_serve_default_opts();
    o.session = session;
    o.lockstep = lockstep;
    o.clock = fake_clock;
    char err[WORLD_ERR_MAX];
    sim_serve_t *s = sim_serve_create(w, &o, NULL, lcm, err, sizeof err);
    if (s == NULL) {
        fail_msg("sim_serve_create: %s", err);
    }
    return s;
}

static int setup(void **state)
{
    fx_t *f = calloc(1, sizeof *f);
    f->lcm = lcm_create("memq://");
    char err[WORLD_ERR_MAX];
    if (!f->lcm || world_builtin(&f->w, "open", err, sizeof err) != 0) {
        return -1;
    }
    fake_now = 100.0;
    f->s = make_server(f->lcm, &f->w, "A", 0);
    *state = f;
    return 0;
}

static int teardown(void **state)
{
    fx_t *f = *state;
    sim_serve_destroy(f->s);
    world_free(&f->w);
    lcm_destroy(f->lcm);
    free(f);
    return 0;
}

static void send_cmd(lcm_t *lcm, const char *session, int64_t seq, int64_t client, int64_t frame,
                     double v)
{
    fgctl_cmd_t m;
    memset(&m, 0, sizeof m);
    m.session = (char *)session;
    m.seq = seq;
    m.client_id = client;
    m.frame_seq = frame;
    m.v = v;
    assert_int_equal(fgctl_cmd_t_publish(lcm, "FGCTL_CMD_r1", &m), 0);
}

static double cmd_v(fx_t *f)
{
    assert_int_equal(sim_serve_poll(f->s, 0), 1); /* dispatch; the fake clock does not step */
    return sim_get_cmd(sim_serve_sim(f->s), 0).v;
}

static void test_server_filters_commands(void **state)
{
    fx_t *f = *state;
    send_cmd(f->lcm, "A", 5, 11, 0, 0.3);
    assert_true(cmd_v(f) == 0.3);
    send_cmd(f->lcm, "B", 6, 11, 0, 0.1); /* another session */
    assert_true(cmd_v(f) == 0.3);
    assert_int_equal(sim_serve_get_counts(f->s).other_session, 1);
    send_cmd(f->lcm, "A", 5, 11, 0, 0.2); /* repeated seq */
    assert_true(cmd_v(f) == 0.3);
    send_cmd(f->lcm, "A", 3, 11, 0, 0.2); /* stale seq */
    assert_true(cmd_v(f) == 0.3);
    assert_int_equal(sim_serve_get_counts(f->s).stale, 2);
    send_cmd(f->lcm, "A", 9, 22, 0, 0.2); /* another client while 11 drives */
    assert_true(cmd_v(f) == 0.3);
    assert_int_equal(sim_serve_get_counts(f->s).foreign_client, 1);
    send_cmd(f->lcm, "A", 6, 11, 1000, 0.2); /* answers a frame from the future */
    assert_true(cmd_v(f) == 0.3);
    assert_int_equal(sim_serve_get_counts(f->s).bad, 1);
    send_cmd(f->lcm, "A", 7, 11, 0, 0.2); /* the next one counts */
    assert_true(cmd_v(f) == 0.2);
    assert_int_equal(sim_steps(sim_serve_sim(f->s)), 0);
}

/* A frame as the server would send it, with the session and seq we like. */
static void send_frame(fx_t *f, const char *session, int64_t seq)
{
    hal_frame fr;
    assert_int_equal(sim_frame(sim_serve_sim(f->s), 0, &fr), HAL_OK);
    fr.t = (double)seq * 0.1;
    fgctl_frame_t m;
    memset(&m, 0, sizeof m);
    fgctl_msg_frame_to(&fr, &m);
    m.session = (char *)session;
    m.seq = seq;
    m.robot = "r1";
    assert_int_equal(fgctl_frame_t_publish(f->lcm, "FGCTL_FRAME_r1", &m), 0);
}

static void test_client_filters_frames(void **state)
{
    fx_t *f = *state;
    hal_t h;
    assert_int_equal(hal_simlcm_init_shared(&h, f->lcm, "r1", NULL), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_OK);
    assert_string_equal(hal_simlcm_session(&h), "A");
    hal_frame fr;
    assert_int_equal(hal_read(&h, &fr, 0), HAL_TIMEOUT); /* real time, the clock stands */
    send_frame(f, "A", 3);
    assert_int_equal(hal_read(&h, &fr, 0), HAL_OK);
    assert_int_equal(fr.seq, 3);
    send_frame(f, "B", 10); /* another session */
    assert_int_equal(hal_read(&h, &fr, 0), HAL_TIMEOUT);
    send_frame(f, "A", 3); /* repeated */
    assert_int_equal(hal_read(&h, &fr, 0), HAL_TIMEOUT);
    send_frame(f, "A", 2); /* stale */
    assert_int_equal(hal_read(&h, &fr, 0), HAL_TIMEOUT);
    send_frame(f, "A", 5);
    send_frame(f, "A", 4); /* older than the one waiting: dropped */
    send_frame(f, "A", 6);
    assert_int_equal(hal_read(&h, &fr, 0), HAL_OK);
    assert_int_equal(fr.seq, 6); /* the newest; 4 and 5 are skipped */
    assert_true(hal_now(&h) == fr.t);
    assert_int_equal(hal_read(&h, &fr, 0), HAL_TIMEOUT);
    hal_close(&h);
}

/* Two simulations on one LCM: a client of session A moves A's robot only. */
static void test_second_simulation(void **state)
{
    fx_t *f = *state;
    sim_serve_t *b = make_server(f->lcm, &f->w, "B", 0);
    hal_t h;
    assert_int_equal(hal_simlcm_init_shared(&h, f->lcm, "r1", "A"), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_OK);
    assert_string_equal(hal_simlcm_session(&h), "A");
    hal_cmd c = {0.4, 0.1};
    assert_int_equal(hal_write(&h, &c), HAL_OK);
    assert_int_equal(sim_serve_poll(f->s, 0), 1);
    assert_int_equal(sim_serve_poll(b, 0), 1);
    assert_true(sim_get_cmd(sim_serve_sim(f->s), 0).v == 0.4);
    assert_true(sim_get_cmd(sim_serve_sim(b), 0).v == 0.0);
    assert_true(sim_serve_get_counts(b).other_session >= 1); /* the hellos and the command */
    /* and B's client drives B's robot only */
    hal_t hb;
    assert_int_equal(hal_simlcm_init_shared(&hb, f->lcm, "r1", "B"), HAL_OK);
    assert_int_equal(hal_open(&hb), HAL_OK);
    hal_cmd cb = {0.1, 0.0};
    assert_int_equal(hal_write(&hb, &cb), HAL_OK);
    assert_int_equal(sim_serve_poll(f->s, 0), 1);
    assert_true(sim_get_cmd(sim_serve_sim(f->s), 0).v == 0.4);
    assert_true(sim_get_cmd(sim_serve_sim(b), 0).v == 0.1);
    hal_close(&hb);
    hal_close(&h);
    sim_serve_destroy(b);
}

static void test_open_errors(void **state)
{
    fx_t *f = *state;
    hal_t h;
    /* nobody on this LCM */
    lcm_t *empty = lcm_create("memq://");
    assert_int_equal(hal_simlcm_init_shared(&h, empty, "r1", NULL), HAL_OK);
    assert_int_equal(hal_simlcm_set_timeouts(&h, 0.3, 3.0), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "no simulator answered on"));
    assert_non_null(strstr(hal_error(&h),
                           "within 0.3 s — is `./sim serve` running with the same --lcm?"));
    assert_int_equal(hal_stop(&h), HAL_ERR_STATE); /* and the message stays */
    assert_non_null(strstr(hal_error(&h), "no simulator answered"));
    hal_close(&h);
    lcm_destroy(empty);
    /* a server, but of another session */
    assert_int_equal(hal_simlcm_init_shared(&h, f->lcm, "r1", "Z"), HAL_OK);
    hal_simlcm_set_timeouts(&h, 0.3, 3.0);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "one of session 'A' is running, not 'Z'"));
    hal_close(&h);
    /* a robot the world does not have */
    assert_int_equal(hal_simlcm_init_shared(&h, f->lcm, "r9", NULL), HAL_OK);
    hal_simlcm_set_timeouts(&h, 2.0, 3.0);
    assert_int_equal(hal_open(&h), HAL_ERR_ARG);
    assert_non_null(strstr(hal_error(&h), "has no robot 'r9'; its robots: r1"));
    hal_close(&h);
    /* bad names */
    assert_int_equal(hal_simlcm_init(&h, "memq://", "a b", NULL), HAL_ERR_ARG);
    assert_null(h.ops);
    assert_int_equal(hal_simlcm_init(&h, "memq://", "r1", "bad session"), HAL_ERR_ARG);
    assert_int_equal(hal_simlcm_init(&h, "memq://", "", NULL), HAL_ERR_ARG);
}

/* A robot that another client drives is not taken over while that one
 * talks; once it says goodbye, the robot is free. */
static void test_robot_taken(void **state)
{
    fx_t *f = *state;
    hal_t h1, h2;
    assert_int_equal(hal_simlcm_init_shared(&h1, f->lcm, "r1", NULL), HAL_OK);
    assert_int_equal(hal_open(&h1), HAL_OK);
    hal_cmd c = {0.3, 0.0};
    assert_int_equal(hal_write(&h1, &c), HAL_OK);
    assert_int_equal(sim_serve_poll(f->s, 0), 1);
    assert_int_equal(hal_simlcm_init_shared(&h2, f->lcm, "r1", NULL), HAL_OK);
    hal_simlcm_set_timeouts(&h2, 0.3, 3.0);
    assert_int_equal(hal_open(&h2), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h2), "is driven by another client"));
    hal_close(&h2);
    hal_close(&h1); /* goodbye: the robot stops and is free */
    assert_int_equal(sim_serve_poll(f->s, 0), 1);
    assert_true(sim_get_cmd(sim_serve_sim(f->s), 0).v == 0.0);
    assert_int_equal(hal_simlcm_init_shared(&h2, f->lcm, "r1", NULL), HAL_OK);
    assert_int_equal(hal_open(&h2), HAL_OK);
    hal_cmd c2 = {0.2, 0.0};
    assert_int_equal(hal_write(&h2, &c2), HAL_OK);
    assert_int_equal(sim_serve_poll(f->s, 0), 1);
    assert_true(sim_get_cmd(sim_serve_sim(f->s), 0).v == 0.2);
    hal_close(&h2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_server_filters_commands, setup, teardown),
        cmocka_unit_test_setup_teardown(test_client_filters_frames, setup, teardown),
        cmocka_unit_test_setup_teardown(test_second_simulation, setup, teardown),
        cmocka_unit_test_setup_teardown(test_open_errors, setup, teardown),
        cmocka_unit_test_setup_teardown(test_robot_taken, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
