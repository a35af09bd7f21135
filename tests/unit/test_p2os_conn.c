/* test_p2os_conn.c: the P2OS backend (hal/p2os/hal_p2os.h) end to end:
 * the driver, the engine and the serial transport against the emulated
 * Pioneer (host/simulator/sim_p2os.h) on a pseudo-terminal, a thread
 * running the emulator in real time: the connection sequence, frames,
 * driving through the counters' wrap (the odometry against the truth),
 * keep-alive, close; and the transport's errors (no device, not a serial
 * port, nobody listening, a malformed address). The protocol's cases
 * (silence, garbage, autobaud, a robot still open, loss and return,
 * subclasses, resets) are test_p2os_engine's, on a fake clock; MobileSim's
 * TCP and the control loop are the e2e scripts' (p2os_drive.sh,
 * p2os_fail.sh, p2os_models.sh). Nothing here asserts a duration. */
#define _XOPEN_SOURCE 700
#include <fcntl.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <setjmp.h>
#include <signal.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>
#include <cmocka.h>

#include "hal/p2os/hal_p2os.h"
#include "hal/p2os/hal_p2os_i.h"
#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_io.h"
#include "hal/p2os/p2os_packet.h"
#include "hal/p2os/p2os_sip.h"
#include "host/control/ctl.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_p2os.h"
#include "host/simulator/world.h"
#include "host/io/hio_clock.h"
#include "hal/hal_robot.h"
#include "tests/unit/test_util.h" /* assert_near */

#define DEG (M_PI / 180.0)

/* ---- an emulated robot in a thread ---- */

typedef struct {
    world_t w;
    sim_t *sim;
    sim_p2os *emu;
    pthread_t th;
    volatile sig_atomic_t stop;
    int running;
} rig_t;

static void *serve_thread(void *p)
{
    rig_t *r = p;
    sim_p2os_serve(r->sim, &r->emu, 1, 0.1, &r->stop, 0);
    return NULL;
}

static void rig_start(rig_t *r, const char *world, const sim_p2os_opts *o)
{
    memset(r, 0, sizeof *r);
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_builtin(&r->w, world, err, sizeof err), 0);
    r->sim = sim_create(&r->w, 1, NULL);
    assert_non_null(r->sim);
    sim_p2os_opts opt = o ? *o : sim_p2os_default_opts();
    r->emu = sim_p2os_create(r->sim, 0, &opt, err, sizeof err);
    if (r->emu == NULL) {
        fail_msg("%s", err);
    }
    assert_int_equal(pthread_create(&r->th, NULL, serve_thread, r), 0);
    r->running = 1;
}

static void rig_stop(rig_t *r)
{
    if (r->running) {
        r->stop = 1;
        pthread_join(r->th, NULL);
        r->running = 0;
    }
}

static void rig_free(rig_t *r)
{
    rig_stop(r);
    sim_p2os_destroy(r->emu);
    sim_destroy(r->sim);
    world_free(&r->w);
}

static hal_p2os_opts fast_opts(void)
{
    hal_p2os_opts o = hal_p2os_default_opts();
    o.sync_timeout = 0.3;
    o.sync_tries = 3;
    return o;
}

static void open_hal(hal_t *h, const char *dev, const hal_p2os_opts *o)
{
    char err[512];
    assert_int_equal(hal_p2os_init(h, dev, o, err, sizeof err), HAL_OK);
    int rc = hal_open(h);
    if (rc != HAL_OK) {
        fail_msg("open %s: %s", dev, hal_error(h));
    }
}

/* Read frames for about `seconds` of the backend's clock; the last one in *f. */
static int read_for(hal_t *h, double seconds, hal_frame *f)
{
    int n = 0;
    double end = hal_now(h) + seconds;
    while (hal_now(h) < end) {
        if (hal_read(h, f, 0.5) == HAL_OK) {
            n++;
        }
    }
    return n;
}

/* ---- the tests ---- */

static void test_pty_end_to_end(void **st)
{
    (void)st;
    /* Counters that start just short of the 15-bit wrap and a heading
     * counter of 4000: the pose must come out continuous in the start frame. */
    sim_p2os_opts eo = sim_p2os_default_opts();
    eo.raw_x0 = 0x7FA0;
    eo.raw_y0 = 0x7FF0;
    eo.raw_th0 = 4000;
    rig_t r;
    rig_start(&r, "open", &eo);
    hal_t h;
    hal_p2os_opts o = fast_opts();
    open_hal(&h, sim_p2os_where(r.emu), &o);

    hal_p2os_info info;
    assert_int_equal(hal_p2os_get_info(&h, &info), HAL_OK);
    assert_string_equal(info.name, "r1");
    assert_string_equal(info.cls, "Pioneer");
    assert_string_equal(info.subclass, "p2dx");
    assert_true(info.known_subclass);
    assert_ptr_equal(info.params, p2os_params_for("p2dx"));
    assert_int_equal(info.baud, 9600);
    assert_int_equal(info.link, P2OS_LINK_PTY); /* the banner gives no baud rate */

    hal_robot_desc d;
    assert_int_equal(hal_describe(&h, &d), HAL_OK);
    assert_string_equal(d.name, "r1");
    assert_string_equal(d.model, "pioneer2dx");
    assert_int_equal(d.n_sensors, hal_robot_pioneer2dx().n_sensors);

    hal_frame f;
    uint32_t last = 0;
    for (int k = 0; k < 10; k++) {
        assert_int_equal(hal_read(&h, &f, 1.0), HAL_OK);
        assert_true(f.seq > last);
        last = f.seq;
        assert_int_equal(f.n_ranges, d.n_sensors);
        assert_int_equal(f.pose_source, HAL_POSE_ODOMETRY);
        assert_int_equal(f.bumpers, 0);
        for (int i = 0; i < 8; i++) {
            assert_true(hal_no_echo(f.range[i]) || (f.range[i] >= 0.1 && f.range[i] < 5.0));
        }
        for (int i = 8; i < f.n_ranges; i++) {
            assert_true(hal_no_echo(f.range[i])); /* the bumpers' entries */
        }
        assert_near(f.x, 0.0, 1e-9);
        assert_near(f.theta, 0.0, 1e-9);
    }
    /* Sonars have timestamps on the backend's clock. */
    double range, t;
    assert_int_equal(hal_p2os_sonar(&h, 3, &range, &t), HAL_OK);
    assert_true(t > 0 && t <= hal_now(&h));
    assert_int_equal(hal_p2os_sonar(&h, 8, &range, &t), HAL_ERR_ARG);

    /* The robot went through the whole sequence. */
    sim_p2os_stats es;
    sim_p2os_get_stats(r.emu, &es);
    assert_int_equal(es.state, 4);
    assert_true(es.syncs[0] >= 1 && es.syncs[1] >= 1 && es.syncs[2] >= 1);
    assert_int_equal(es.opens, 1);
    assert_true(es.cmds[P2OS_ENABLE] >= 1);
    assert_true(es.cmds[P2OS_SONAR] >= 1);
    assert_int_equal(es.motors, 1);
    assert_int_equal(es.sonars, 1);
    hal_p2os_stats hs;
    assert_int_equal(hal_p2os_get_stats(&h, &hs), HAL_OK);
    assert_true(hs.sips >= 10);
    assert_int_equal(hs.bad_sips, 0);
    assert_true(hs.motors_on);
    assert_near(hs.battery_v, 13.0, 1e-9);

    /* Drive: the odometry through the wrap, against the truth. */
    hal_frame prev = f;
    hal_cmd c = {0.4, 0.15};
    int jumps = 0;
    double end = hal_now(&h) + 3.0;
    while (hal_now(&h) < end) {
        assert_int_equal(hal_write(&h, &c), HAL_OK);
        if (hal_read(&h, &f, 0.5) == HAL_OK) {
            if (hypot(f.x - prev.x, f.y - prev.y) > 0.2) {
                jumps++;
            }
            prev = f;
        }
    }
    assert_int_equal(jumps, 0);
    assert_true(f.x > 0.5);
    assert_true(f.theta > 10 * DEG);
    /* Stop and let it come to rest. */
    assert_int_equal(hal_stop(&h), HAL_OK);
    read_for(&h, 1.5, &f);
    /* The velocity was refreshed and nothing tripped the robot's watchdog. */
    sim_p2os_get_stats(r.emu, &es);
    assert_int_equal(es.watchdog, 0);
    assert_true(es.cmds[P2OS_VEL] >= 2 && es.cmds[P2OS_RVEL] >= 2);

    hal_close(&h);
    for (int k = 0; k < 50; k++) { /* let the emulator take the last bytes */
        sim_p2os_get_stats(r.emu, &es);
        if (es.state == 0) {
            break;
        }
        hio_sleep(0.05);
    }
    assert_int_equal(es.state, 0);
    assert_true(es.cmds[P2OS_STOP] >= 1);
    assert_true(es.cmds[P2OS_CLOSE] >= 1);
    assert_int_equal(es.closes, 1);
    /* The odometry at rest against the truth, in the start frame (the
     * emulator's thread stopped first: the sim is no longer stepped). */
    rig_stop(&r);
    const world_robot *wr = sim_robot(r.sim, 0);
    sim_pose p = sim_truth_pose(r.sim, 0);
    double th0 = wr->deg * DEG, dx = p.x - wr->x, dy = p.y - wr->y;
    double tx = cos(th0) * dx + sin(th0) * dy, ty = -sin(th0) * dx + cos(th0) * dy;
    assert_near(f.x, tx, 0.01);
    assert_near(f.y, ty, 0.01);
    assert_near(f.theta, hal_norm_angle(p.theta - th0), 0.5 * DEG);
    assert_true(f.pose_cov[0][0] > 0 && f.pose_cov[2][2] > 0);
    rig_free(&r);
}

static void test_bad_devices(void **st)
{
    (void)st;
    hal_t h;
    char err[512];
    assert_int_equal(hal_p2os_init(&h, "", NULL, err, sizeof err), HAL_ERR_ARG);
    assert_non_null(strstr(err, "no device"));
    hal_p2os_opts o = hal_p2os_default_opts();
    o.baud = 12345;
    assert_int_equal(hal_p2os_init(&h, "/dev/null", &o, err, sizeof err), HAL_ERR_ARG);
    assert_non_null(strstr(err, "baud"));
    o = hal_p2os_default_opts();
    o.keepalive = 2.5; /* past the robot's watchdog */
    assert_int_equal(hal_p2os_init(&h, "/dev/null", &o, err, sizeof err), HAL_ERR_ARG);
    /* A device that does not exist; one that is not a serial port. */
    assert_int_equal(hal_p2os_init(&h, "/nonexistent/ttyUSB9", NULL, err, sizeof err), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "cannot open"));
    hal_close(&h);
    assert_int_equal(hal_p2os_init(&h, "/dev/null", NULL, err, sizeof err), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "not a serial port"));
    hal_close(&h);
    /* Nobody listening on a TCP port; a malformed address. */
    int s = socket(AF_INET, SOCK_STREAM, 0);
    struct sockaddr_in a;
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(s, (struct sockaddr *)&a, sizeof a);
    socklen_t al = sizeof a;
    getsockname(s, (struct sockaddr *)&a, &al);
    char dev[64];
    snprintf(dev, sizeof dev, "tcp:127.0.0.1:%d", ntohs(a.sin_port));
    close(s);
    assert_int_equal(hal_p2os_init(&h, dev, NULL, err, sizeof err), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "cannot connect"));
    hal_close(&h);
    assert_int_equal(hal_p2os_init(&h, "tcp:nohostport", NULL, err, sizeof err), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "tcp:HOST:PORT"));
    hal_close(&h);
    /* Not a p2os handle. */
    hal_p2os_info info;
    hal_t other = {NULL, NULL};
    assert_int_equal(hal_p2os_get_info(&other, &info), HAL_ERR_ARG);
}

int main(void)
{
    signal(SIGPIPE, SIG_IGN);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_pty_end_to_end),
        cmocka_unit_test(test_bad_devices),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
