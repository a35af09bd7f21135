/* test_p2os_conn.c: the P2OS backend (hal/p2os/hal_p2os.h) against the
 * emulated Pioneer (host/simulator/sim_p2os.h) over a pseudo-terminal and
 * over TCP on 127.0.0.1: the connection sequence, frames and odometry,
 * keep-alive and the robot's watchdog, close, the control loop; and the
 * failures: silence, garbage, a robot that drops mid-run, a robot still
 * open from an earlier client. A thread runs the emulator in real time;
 * nothing here asserts a duration. */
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
#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_io.h"
#include "hal/p2os/p2os_packet.h"
#include "hal/p2os/p2os_sip.h"
#include "host/control/ctl.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_p2os.h"
#include "host/simulator/world.h"
#include "host/io/hio_clock.h"

#define DEG (M_PI / 180.0)

#define assert_near(a, b, tol)                                                                    \
    do {                                                                                          \
        double a_ = (a), b_ = (b), t_ = (tol);                                                    \
        if (!(fabs(a_ - b_) <= t_)) {                                                             \
            fail_msg("%s = %.9g, expected %s = %.9g within %.3g", #a, a_, #b, b_, t_);            \
        }                                                                                         \
    } while (0)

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

/* ---- a hand-made robot: MobileSim's answers, any subclass ---- */

/* What MobileSim does, without the physics: it answers SYNC0, SYNC1, SYNC2
 * (name "r1", type "Pioneer", the subclass it is told), and after OPEN
 * sends a SIP every 0.1 s: each 100 position units further along X, sonar 3
 * at 1000 range units, the others at 4000; the I/O block and newer
 * firmware's fields follow. Over TCP the first `resets` connections are
 * reset as soon as they are accepted. */
typedef struct {
    int fd;                  /* the robot's end: a pty master, or -1 until accepted */
    int listen_fd;           /* TCP: the listening socket, or -1 */
    const char *subclass;
    int resets;              /* TCP: connections to reset at once */
    volatile sig_atomic_t stop;
    int accepted, sips;      /* counts, read after the join */
    pthread_t th;
} fake_t;

static void fake_send(int fd, const p2os_packet *p)
{
    uint8_t b[P2OS_PACKET_MAX];
    int n = p2os_packet_encode(p, b, sizeof b);
    if (n > 0 && write(fd, b, (size_t)n) != n) {
        /* the client went away: it is gone, fine */
    }
}

static void fake_sync_answer(int fd, uint8_t type, const char *subclass)
{
    p2os_packet p;
    memset(&p, 0, sizeof p);
    p.type = type;
    if (type == P2OS_SYNC2) {
        char names[96];
        int n = snprintf(names, sizeof names, "r1%cPioneer%c%s", 0, 0, subclass);
        memcpy(p.data, names, (size_t)n + 1);
        p.len = (uint8_t)(n + 1);
    }
    fake_send(fd, &p);
}

static void fake_sip(fake_t *f, uint16_t x)
{
    p2os_sip s;
    memset(&s, 0, sizeof s);
    s.type = P2OS_PKT_SIP_MOVING;
    s.x = x;
    s.y = 2000;
    s.battery = 130;
    s.flags = 0x1F;
    s.n_sonar = 8;
    for (int i = 0; i < 8; i++) {
        s.sonar_num[i] = (uint8_t)i;
        s.sonar_range[i] = i == 3 ? 1000 : 4000;
    }
    s.has_io = 1;
    p2os_packet p;
    assert_int_equal(p2os_sip_encode(&s, &p), 0);
    for (int i = 0; i < 12 && p.len < P2OS_DATA_MAX; i++) {
        p.data[p.len++] = 0; /* battery x10, charge state, rotvel, fault flags, ... */
    }
    fake_send(f->fd, &p);
    f->sips++;
}

/* Serve one connection until it closes or stop. */
static void fake_serve(fake_t *f)
{
    p2os_parser ps;
    p2os_parser_init(&ps);
    int synced = 0, open = 0;
    uint16_t x = 1000;
    double next_sip = 0;
    while (!f->stop) {
        struct pollfd pfd = {f->fd, POLLIN, 0};
        if (poll(&pfd, 1, 10) == 1) {
            uint8_t b[256];
            ssize_t n = read(f->fd, b, sizeof b);
            if (n <= 0 && f->listen_fd >= 0) {
                return; /* the TCP client went away */
            }
            if (n <= 0) {
                /* Nobody has the pty open: a robot waits for the next. */
                open = synced = 0;
                hio_sleep(0.01);
                continue;
            }
            p2os_parser_feed(&ps, b, (size_t)n);
        }
        p2os_packet p;
        while (p2os_parser_next(&ps, &p)) {
            if (!open && p.type <= P2OS_SYNC2 && !(synced && p.type == P2OS_OPEN)) {
                fake_sync_answer(f->fd, p.type, f->subclass);
                synced = p.type == P2OS_SYNC2;
            } else if (synced && p.type == P2OS_OPEN) {
                open = 1;
            } else if (open && p.type == P2OS_CLOSE) {
                open = synced = 0;
            }
        }
        if (open && hio_now() >= next_sip) {
            next_sip = hio_now() + 0.1;
            fake_sip(f, x);
            x = (uint16_t)((x + 100) & 0x7FFF);
        }
    }
}

static void *fake_thread(void *p)
{
    fake_t *f = p;
    if (f->listen_fd < 0) {
        fake_serve(f);
        return NULL;
    }
    while (!f->stop) {
        struct pollfd pfd = {f->listen_fd, POLLIN, 0};
        if (poll(&pfd, 1, 10) != 1) {
            continue;
        }
        int c = accept(f->listen_fd, NULL, NULL);
        if (c < 0) {
            continue;
        }
        f->accepted++;
        if (f->resets > 0) {
            f->resets--;
            /* Linger 0: close sends a reset, as a server that drops the
             * connection it has just accepted does. */
            struct linger lg = {1, 0};
            setsockopt(c, SOL_SOCKET, SO_LINGER, &lg, sizeof lg);
            close(c);
            continue;
        }
        f->fd = c;
        fake_serve(f);
        close(c);
        f->fd = -1;
    }
    return NULL;
}

/* A fake robot on a new pty; *dev gets the client's end. */
static void fake_start_pty(fake_t *f, const char *subclass, char *dev, size_t devlen)
{
    memset(f, 0, sizeof *f);
    f->listen_fd = -1;
    f->subclass = subclass;
    f->fd = posix_openpt(O_RDWR | O_NOCTTY);
    assert_true(f->fd >= 0);
    assert_int_equal(grantpt(f->fd), 0);
    assert_int_equal(unlockpt(f->fd), 0);
    struct termios t;
    tcgetattr(f->fd, &t);
    cfmakeraw(&t);
    tcsetattr(f->fd, TCSANOW, &t);
    snprintf(dev, devlen, "%s", ptsname(f->fd));
    assert_int_equal(pthread_create(&f->th, NULL, fake_thread, f), 0);
}

/* A fake robot listening on 127.0.0.1; *dev gets tcp:127.0.0.1:PORT. */
static void fake_start_tcp(fake_t *f, const char *subclass, int resets, char *dev, size_t devlen)
{
    memset(f, 0, sizeof *f);
    f->fd = -1;
    f->subclass = subclass;
    f->resets = resets;
    f->listen_fd = socket(AF_INET, SOCK_STREAM, 0);
    assert_true(f->listen_fd >= 0);
    struct sockaddr_in a;
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    assert_int_equal(bind(f->listen_fd, (struct sockaddr *)&a, sizeof a), 0);
    assert_int_equal(listen(f->listen_fd, 4), 0);
    socklen_t al = sizeof a;
    getsockname(f->listen_fd, (struct sockaddr *)&a, &al);
    snprintf(dev, devlen, "tcp:127.0.0.1:%d", ntohs(a.sin_port));
    assert_int_equal(pthread_create(&f->th, NULL, fake_thread, f), 0);
}

static void fake_stop(fake_t *f)
{
    f->stop = 1;
    pthread_join(f->th, NULL);
    if (f->fd >= 0) {
        close(f->fd);
    }
    if (f->listen_fd >= 0) {
        close(f->listen_fd);
    }
}

/* ---- the tests ---- */

static void test_connect_and_frames(void **st)
{
    (void)st;
    rig_t r;
    rig_start(&r, "open", NULL);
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
    rig_free(&r);
}

static void test_drive_odometry_wrap(void **st)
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
    hal_frame f, prev;
    assert_int_equal(hal_read(&h, &prev, 1.0), HAL_OK);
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
    rig_stop(&r);
    /* The odometry against the truth, in the start frame. */
    const world_robot *wr = sim_robot(r.sim, 0);
    sim_pose p = sim_truth_pose(r.sim, 0);
    double th0 = wr->deg * DEG, dx = p.x - wr->x, dy = p.y - wr->y;
    double tx = cos(th0) * dx + sin(th0) * dy, ty = -sin(th0) * dx + cos(th0) * dy;
    assert_near(f.x, tx, 0.01);
    assert_near(f.y, ty, 0.01);
    assert_near(f.theta, p2os_norm_angle(p.theta - th0), 0.5 * DEG);
    assert_true(f.pose_cov[0][0] > 0 && f.pose_cov[2][2] > 0);
    /* The velocity was refreshed and nothing tripped the robot's watchdog. */
    sim_p2os_stats es;
    sim_p2os_get_stats(r.emu, &es);
    assert_int_equal(es.watchdog, 0);
    assert_true(es.cmds[P2OS_VEL] >= 2 && es.cmds[P2OS_RVEL] >= 2);
    hal_close(&h);
    rig_free(&r);
}

static void test_keepalive_and_watchdog(void **st)
{
    (void)st;
    rig_t r;
    rig_start(&r, "open", NULL);
    hal_t h;
    hal_p2os_opts o = fast_opts();
    open_hal(&h, sim_p2os_where(r.emu), &o);
    hal_frame f;
    /* One command, then only reads for 3 s: the backend re-sends it (the
     * robot keeps moving, its 2 s watchdog never fires). */
    hal_cmd c = {0.2, 0.0};
    assert_int_equal(hal_write(&h, &c), HAL_OK);
    read_for(&h, 3.0, &f);
    sim_p2os_stats es;
    sim_p2os_get_stats(r.emu, &es);
    assert_int_equal(es.watchdog, 0);
    assert_true(es.cmds[P2OS_VEL] >= 4);
    assert_true(f.x > 0.3);
    /* Stopped, still only reads: PULSEs keep the link. */
    hal_stop(&h);
    read_for(&h, 3.0, &f);
    sim_p2os_get_stats(r.emu, &es);
    assert_int_equal(es.watchdog, 0);
    assert_true(es.cmds[P2OS_PULSE] >= 3);
    /* Moving, then the client falls silent (no read, no write): the
     * robot's watchdog stops it. */
    assert_int_equal(hal_write(&h, &c), HAL_OK);
    read_for(&h, 1.0, &f);
    hio_sleep(3.0);
    sim_p2os_get_stats(r.emu, &es);
    assert_int_equal(es.watchdog, 1);
    double x_stopped = f.x;
    (void)x_stopped;
    hal_close(&h);
    rig_stop(&r);
    double v, w;
    sim_truth_speed(r.sim, 0, &v, &w);
    assert_near(v, 0.0, 1e-3);
    rig_free(&r);
}

static void test_vel2(void **st)
{
    (void)st;
    rig_t r;
    rig_start(&r, "open", NULL);
    hal_t h;
    hal_p2os_opts o = fast_opts();
    o.use_vel2 = 1;
    open_hal(&h, sim_p2os_where(r.emu), &o);
    hal_frame f;
    hal_cmd c = {0.2, 0.5};
    double end = hal_now(&h) + 2.0;
    while (hal_now(&h) < end) {
        hal_write(&h, &c);
        hal_read(&h, &f, 0.5);
    }
    assert_true(f.theta > 20 * DEG);
    assert_true(f.x > 0.1);
    sim_p2os_stats es;
    sim_p2os_get_stats(r.emu, &es);
    assert_true(es.cmds[P2OS_VEL2] >= 1);
    assert_int_equal(es.cmds[P2OS_VEL], 0);
    hal_close(&h);
    rig_free(&r);
}

static void test_tcp(void **st)
{
    (void)st;
    /* A free port on 127.0.0.1. */
    int s = socket(AF_INET, SOCK_STREAM, 0);
    struct sockaddr_in a;
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    assert_int_equal(bind(s, (struct sockaddr *)&a, sizeof a), 0);
    socklen_t al = sizeof a;
    getsockname(s, (struct sockaddr *)&a, &al);
    int port = ntohs(a.sin_port);
    close(s);
    sim_p2os_opts eo = sim_p2os_default_opts();
    eo.tcp_port = port;
    eo.subclass = "p3dx";
    rig_t r;
    rig_start(&r, "open", &eo);
    char dev[64];
    snprintf(dev, sizeof dev, "tcp:127.0.0.1:%d", port);
    assert_string_equal(sim_p2os_where(r.emu), dev);
    for (int round = 0; round < 2; round++) { /* and again after a disconnect */
        hal_t h;
        hal_p2os_opts o = fast_opts();
        open_hal(&h, dev, &o);
        hal_p2os_info info;
        hal_p2os_get_info(&h, &info);
        assert_string_equal(info.subclass, "p3dx");
        assert_near(info.params->dist_conv, 0.485, 0);
        assert_int_equal(info.baud, 0);
        assert_int_equal(info.link, P2OS_LINK_TCP);
        hal_frame f;
        hal_cmd c = {0.3, 0.0};
        double end = hal_now(&h) + 1.5;
        while (hal_now(&h) < end) {
            hal_write(&h, &c);
            hal_read(&h, &f, 0.5);
        }
        assert_true(f.x > 0.1);
        hal_close(&h);
        hio_sleep(0.3);
    }
    sim_p2os_stats es;
    sim_p2os_get_stats(r.emu, &es);
    assert_int_equal(es.opens, 2);
    rig_free(&r);
}

/* A pty with nobody on the robot's side: silence. */
static void test_silence(void **st)
{
    (void)st;
    int m = posix_openpt(O_RDWR | O_NOCTTY);
    assert_true(m >= 0);
    assert_int_equal(grantpt(m), 0);
    assert_int_equal(unlockpt(m), 0);
    char dev[128];
    snprintf(dev, sizeof dev, "%s", ptsname(m));
    hal_t h;
    char err[512];
    hal_p2os_opts o = hal_p2os_default_opts();
    o.sync_timeout = 0.1;
    o.sync_tries = 2;
    assert_int_equal(hal_p2os_init(&h, dev, &o, err, sizeof err), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    const char *e = hal_error(&h);
    assert_non_null(strstr(e, "no answer from the robot"));
    assert_non_null(strstr(e, "9600, 19200, 38400, 57600, 115200")); /* the baud search */
    assert_non_null(strstr(e, dev));
    hal_frame f;
    assert_int_equal(hal_read(&h, &f, 0.0), HAL_ERR_STATE);
    assert_int_equal(hal_stop(&h), HAL_OK); /* works in error paths */
    hal_close(&h);
    /* Nothing but SYNC0s went to the silent robot: no STOP or CLOSE. */
    uint8_t buf[4096];
    int fl = fcntl(m, F_GETFL);
    fcntl(m, F_SETFL, fl | O_NONBLOCK);
    ssize_t n = read(m, buf, sizeof buf);
    p2os_parser ps;
    p2os_parser_init(&ps);
    int syncs = 0, others = 0;
    if (n > 0) {
        p2os_parser_feed(&ps, buf, (size_t)n);
        p2os_packet p;
        while (p2os_parser_next(&ps, &p)) {
            if (p.type == P2OS_SYNC0 && p.len == 0) {
                syncs++;
            } else {
                others++;
            }
        }
    }
    assert_true(syncs >= 2);
    assert_int_equal(others, 0);
    close(m);
}

typedef struct {
    int fd;
    volatile sig_atomic_t stop;
} noise_t;

static void *noise_thread(void *p)
{
    noise_t *z = p;
    unsigned s = 4242;
    while (!z->stop) {
        uint8_t b[64];
        for (size_t i = 0; i < sizeof b; i++) {
            s = s * 1103515245u + 12345u;
            b[i] = (uint8_t)(s >> 16);
            if (b[i] == 0xFA) {
                b[i] = 0x00;
            }
        }
        if (write(z->fd, b, sizeof b) < 0) {
            /* the pty is full: the client is not reading; fine */
        }
        hio_sleep(0.01);
    }
    return NULL;
}

/* A pty that only ever sends garbage (a wrong baud rate looks like this). */
static void test_garbage_only(void **st)
{
    (void)st;
    int m = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
    assert_true(m >= 0);
    assert_int_equal(grantpt(m), 0);
    assert_int_equal(unlockpt(m), 0);
    struct termios t;
    tcgetattr(m, &t);
    cfmakeraw(&t);
    tcsetattr(m, TCSANOW, &t);
    char dev[128];
    snprintf(dev, sizeof dev, "%s", ptsname(m));
    noise_t z = {m, 0};
    pthread_t th;
    hal_t h;
    char err[512];
    hal_p2os_opts o = hal_p2os_default_opts();
    o.sync_timeout = 0.1;
    o.sync_tries = 2;
    o.autobaud = 0;
    assert_int_equal(hal_p2os_init(&h, dev, &o, err, sizeof err), HAL_OK);
    assert_int_equal(pthread_create(&th, NULL, noise_thread, &z), 0);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    z.stop = 1;
    pthread_join(th, NULL);
    const char *e = hal_error(&h);
    assert_non_null(strstr(e, "not one valid P2OS packet"));
    assert_non_null(strstr(e, "baud"));
    hal_close(&h);
    close(m);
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

/* A raw client on the pty: write packets, read what comes back. */
static int raw_open(const char *dev)
{
    int fd = open(dev, O_RDWR | O_NOCTTY | O_NONBLOCK);
    assert_true(fd >= 0);
    struct termios t;
    tcgetattr(fd, &t);
    cfmakeraw(&t);
    tcsetattr(fd, TCSANOW, &t);
    return fd;
}

static void raw_send(int fd, const uint8_t *b, int n)
{
    assert_true(n > 0);
    assert_int_equal(write(fd, b, (size_t)n), n);
}

static void raw_cmd(int fd, uint8_t cmd)
{
    uint8_t b[P2OS_PACKET_MAX];
    raw_send(fd, b, p2os_cmd(cmd, b, sizeof b));
}

static void raw_cmd_int(int fd, uint8_t cmd, int v)
{
    uint8_t b[P2OS_PACKET_MAX];
    raw_send(fd, b, p2os_cmd_int(cmd, v, b, sizeof b));
}

/* The next packet of `type` within `seconds` (1), or 0. */
static int raw_expect(int fd, p2os_parser *ps, int type, p2os_packet *out, double seconds)
{
    double end = hio_now() + seconds;
    p2os_io io;
    p2os_io_init(&io);
    io.fd = fd;
    for (;;) {
        p2os_packet p;
        while (p2os_parser_next(ps, &p)) {
            if (type < 0 || p.type == type) {
                if (out) {
                    *out = p;
                }
                return 1;
            }
        }
        double left = end - hio_now();
        if (left <= 0) {
            return 0;
        }
        uint8_t b[256];
        size_t room = P2OS_PARSER_BUF - ps->n;
        ssize_t n = p2os_io_read(&io, b, room < sizeof b ? room : sizeof b, left, NULL, 0);
        if (n > 0) {
            p2os_parser_feed(ps, b, (size_t)n);
        }
    }
}

/* What ARIA does: a radio-modem string, SYNC0..2, OPEN 1, CONFIG,
 * ENABLE, motion, CLOSE 1. */
static void test_aria_like_client(void **st)
{
    (void)st;
    rig_t r;
    rig_start(&r, "open", NULL);
    int fd = raw_open(sim_p2os_where(r.emu));
    p2os_parser ps;
    p2os_parser_init(&ps);
    p2os_packet p;
    raw_send(fd, (const uint8_t *)"WMS2\r", 5);
    raw_cmd(fd, P2OS_SYNC0);
    assert_int_equal(raw_expect(fd, &ps, 0, &p, 2.0), 1);
    assert_int_equal(p.len, 0);
    raw_cmd(fd, P2OS_SYNC1);
    assert_int_equal(raw_expect(fd, &ps, 1, &p, 2.0), 1);
    raw_cmd(fd, P2OS_SYNC2);
    assert_int_equal(raw_expect(fd, &ps, 2, &p, 2.0), 1);
    static const char names[] = "r1\0Pioneer\0p2dx";
    assert_int_equal(p.len, sizeof names);
    assert_memory_equal(p.data, names, sizeof names);
    raw_cmd_int(fd, P2OS_OPEN, 1);
    raw_cmd_int(fd, P2OS_CONFIG, 1);
    raw_cmd_int(fd, P2OS_ENABLE, 1);
    raw_cmd_int(fd, P2OS_VEL, 250);
    int sips = 0, moving = 0;
    p2os_sip s;
    double end = hio_now() + 1.5;
    while (hio_now() < end && raw_expect(fd, &ps, -1, &p, 0.5)) {
        if (!p2os_is_sip(p.type)) {
            continue;
        }
        assert_int_equal(p2os_sip_parse(&p, &s), 0);
        sips++;
        assert_int_equal(s.n_sonar, 8);
        assert_true(s.has_io);
        assert_int_equal(s.battery, 130);
        if (s.lvel > 100 && s.rvel > 100 && p.type == P2OS_PKT_SIP_MOVING) {
            moving++;
        }
        raw_cmd(fd, P2OS_PULSE);
    }
    assert_true(sips >= 5);
    assert_true(moving >= 1);
    assert_true(p2os_sip_motors_on(&s));
    assert_true(p2os_sip_sonars_on(&s) != 0);
    raw_cmd_int(fd, P2OS_CLOSE, 1);
    hio_sleep(0.5);
    sim_p2os_stats es;
    sim_p2os_get_stats(r.emu, &es);
    assert_int_equal(es.state, 0);
    assert_int_equal(es.cmds[P2OS_CONFIG], 1); /* taken and ignored */
    assert_true(es.junk >= 5);                 /* "WMS2\r" */
    /* After CLOSE the robot is quiet and stopped. */
    p2os_parser_clear(&ps);
    while (raw_expect(fd, &ps, -1, &p, 0.05)) {
    }
    assert_int_equal(raw_expect(fd, &ps, -1, &p, 0.5), 0);
    close(fd);
    rig_stop(&r);
    double v, w;
    sim_truth_speed(r.sim, 0, &v, &w);
    hal_cmd c = sim_get_cmd(r.sim, 0);
    assert_near(c.v, 0.0, 0);
    rig_free(&r);
}

/* A robot still open from an earlier client (it sends SIPs before any
 * SYNC): the backend closes it and syncs again. */
static void test_robot_still_open(void **st)
{
    (void)st;
    rig_t r;
    rig_start(&r, "open", NULL);
    const char *dev = sim_p2os_where(r.emu);
    int fd = raw_open(dev);
    p2os_parser ps;
    p2os_parser_init(&ps);
    raw_cmd(fd, P2OS_SYNC0);
    assert_int_equal(raw_expect(fd, &ps, 0, NULL, 2.0), 1);
    raw_cmd(fd, P2OS_SYNC1);
    assert_int_equal(raw_expect(fd, &ps, 1, NULL, 2.0), 1);
    raw_cmd(fd, P2OS_SYNC2);
    assert_int_equal(raw_expect(fd, &ps, 2, NULL, 2.0), 1);
    raw_cmd(fd, P2OS_OPEN);
    assert_int_equal(raw_expect(fd, &ps, P2OS_PKT_SIP_STOPPED, NULL, 2.0), 1);
    /* fd stays open (no hang-up) and unread: the next client gets the SIPs. */
    hal_t h;
    hal_p2os_opts o = fast_opts();
    open_hal(&h, dev, &o);
    hal_frame f;
    assert_int_equal(hal_read(&h, &f, 1.0), HAL_OK);
    sim_p2os_stats es;
    sim_p2os_get_stats(r.emu, &es);
    assert_int_equal(es.opens, 2);
    assert_true(es.closes >= 1);
    hal_close(&h);
    close(fd);
    rig_free(&r);
}

/* The robot is switched off mid-run, then on again: reads time out, the
 * backend re-syncs by itself, frames come again, the pose goes on. */
static void test_drop_and_reconnect(void **st)
{
    (void)st;
    rig_t r;
    rig_start(&r, "open", NULL);
    hal_t h;
    hal_p2os_opts o = fast_opts();
    open_hal(&h, sim_p2os_where(r.emu), &o);
    hal_frame f;
    hal_cmd c = {0.3, 0.0};
    double end = hal_now(&h) + 1.5;
    while (hal_now(&h) < end) {
        hal_write(&h, &c);
        hal_read(&h, &f, 0.5);
    }
    hal_stop(&h);
    read_for(&h, 1.0, &f);
    double x_before = f.x;
    assert_true(x_before > 0.2);
    sim_p2os_set_power(r.emu, 0);
    int timeouts = 0;
    for (int k = 0; k < 20 && timeouts < 4; k++) {
        int rc = hal_read(&h, &f, 0.5);
        assert_true(rc == HAL_OK || rc == HAL_TIMEOUT);
        timeouts += rc == HAL_TIMEOUT;
    }
    assert_true(timeouts >= 4);
    assert_non_null(strstr(hal_error(&h), "no information packet"));
    hal_p2os_stats hs;
    hal_p2os_get_stats(&h, &hs);
    assert_int_equal(hs.link_losses, 1);
    /* While the link is down, writes are refused quietly. */
    assert_int_equal(hal_write(&h, &c), HAL_OK);
    sim_p2os_set_power(r.emu, 1);
    int back = 0;
    for (int k = 0; k < 40 && !back; k++) {
        back = hal_read(&h, &f, 0.5) == HAL_OK;
    }
    assert_true(back);
    hal_p2os_get_stats(&h, &hs);
    assert_int_equal(hs.reconnects, 1);
    assert_near(f.x, x_before, 0.02); /* the odometry went on from the last pose */
    sim_p2os_stats es;
    sim_p2os_get_stats(r.emu, &es);
    assert_int_equal(es.opens, 2);
    assert_true(es.cmds[P2OS_ENABLE] >= 1);
    /* It drives again. */
    end = hal_now(&h) + 1.0;
    while (hal_now(&h) < end) {
        hal_write(&h, &c);
        hal_read(&h, &f, 0.5);
    }
    assert_true(f.x > x_before + 0.1);
    hal_close(&h);
    rig_free(&r);
}

/* ---- the control loop over the backend ---- */

typedef struct {
    sim_p2os *emu;
    int steps;
    int switch_off_at;
    volatile sig_atomic_t *stop_flag;
    int stop_at;
} step_ctx;

static void on_step(void *user, const hal_frame *f, const nav_command_t *cmd)
{
    (void)f;
    (void)cmd;
    step_ctx *s = user;
    s->steps++;
    if (s->switch_off_at > 0 && s->steps == s->switch_off_at) {
        sim_p2os_set_power(s->emu, 0);
    }
    if (s->stop_at > 0 && s->steps == s->stop_at) {
        *s->stop_flag = 1;
    }
}

static ctl_result_t drive(rig_t *r, hal_t *h, double gx, double gy, step_ctx *sc, ctl_report_t *rep)
{
    hal_robot_desc d;
    assert_int_equal(hal_describe(h, &d), HAL_OK);
    ctl_rules_t rules = ctl_rules_default();
    nav_def_t def;
    char err[256];
    assert_int_equal(ctl_nav_def(&d, &rules, &def, err, sizeof err), 0);
    ctl_opts_t o = ctl_default_opts();
    o.goal_x = gx;
    o.goal_y = gy;
    o.quiet = 1;
    o.giveup_after = 2.0;
    o.time_limit = 60.0;
    o.on_step = on_step;
    o.user = sc;
    o.stop_flag = sc->stop_flag;
    sc->emu = r->emu;
    return ctl_run(h, &def, &o, rep);
}

/* Frames from the hand-made robot with p3dx-sh's factors: sonar 3 at 1000
 * units is 1 m, the others 4 m, and the position moves in steps of 100 mm. */
static void check_p3dx_sh_frames(hal_t *h)
{
    hal_frame f;
    double x0 = NAN;
    int n = 0;
    for (int k = 0; k < 8; k++) {
        if (hal_read(h, &f, 1.0) != HAL_OK) {
            continue;
        }
        n++;
        assert_near(f.range[3], 1.0, 1e-12);
        assert_near(f.range[0], 4.0, 1e-12);
        if (isnan(x0)) {
            x0 = f.x;
        }
        double steps = f.x / 0.1;
        assert_near(steps, round(steps), 1e-6);
    }
    assert_true(n >= 5);
    assert_true(f.x > x0);
}

/* MobileSim's P3-DX: subclass p3dx-sh, distance and sonar factors 1.0. */
static void test_mobilesim_subclass(void **st)
{
    (void)st;
    static fake_t fk; /* static: a failed assertion leaves its thread running */
    char dev[128];
    fake_start_pty(&fk, "p3dx-sh", dev, sizeof dev);
    hal_t h;
    hal_p2os_opts o = fast_opts();
    open_hal(&h, dev, &o);
    hal_p2os_info info;
    assert_int_equal(hal_p2os_get_info(&h, &info), HAL_OK);
    assert_string_equal(info.cls, "Pioneer");
    assert_string_equal(info.subclass, "p3dx-sh");
    assert_true(info.known_subclass);
    assert_false(info.subclass_override);
    assert_ptr_equal(info.params, p2os_params_for("p3dx-sh"));
    assert_int_equal(info.link, P2OS_LINK_PTY);
    hal_robot_desc d;
    assert_int_equal(hal_describe(&h, &d), HAL_OK);
    assert_near(d.sensor[3].x, 0.166, 1e-12);
    check_p3dx_sh_frames(&h);
    hal_close(&h);
    fake_stop(&fk);

    /* MobileSim's P3-AT: the same factors, its sonar ring further forward. */
    fake_start_pty(&fk, "p3at-sh", dev, sizeof dev);
    open_hal(&h, dev, &o);
    assert_int_equal(hal_p2os_get_info(&h, &info), HAL_OK);
    assert_ptr_equal(info.params, p2os_params_for("p3at-sh"));
    assert_int_equal(hal_describe(&h, &d), HAL_OK);
    assert_near(d.sensor[3].x, 0.245, 1e-12);
    assert_near(d.sensor[0].y, 0.136, 1e-12);
    assert_near(d.sensor[0].heading, 90 * DEG, 1e-12);
    check_p3dx_sh_frames(&h);
    hal_close(&h);
    fake_stop(&fk);
}

/* A subclass nobody knows is refused, before OPEN; --subclass names it. */
static void test_unknown_subclass(void **st)
{
    (void)st;
    static fake_t fk; /* static: a failed assertion leaves its thread running */
    char dev[128], err[512];
    fake_start_pty(&fk, "p9zz", dev, sizeof dev);
    hal_t h;
    hal_p2os_opts o = fast_opts();
    assert_int_equal(hal_p2os_init(&h, dev, &o, err, sizeof err), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_UNSUPPORTED);
    const char *e = hal_error(&h);
    assert_non_null(strstr(e, dev));
    assert_non_null(strstr(e, "subclass 'p9zz'"));
    assert_non_null(strstr(e, "p3dx-sh"));      /* what is known */
    assert_non_null(strstr(e, "--subclass NAME")); /* what to do */
    hal_close(&h);
    hio_sleep(0.3);
    assert_int_equal(fk.sips, 0); /* never opened: the robot did not move */

    o.subclass = "p3dx-sh";
    open_hal(&h, dev, &o);
    hal_p2os_info info;
    assert_int_equal(hal_p2os_get_info(&h, &info), HAL_OK);
    assert_string_equal(info.subclass, "p9zz");
    assert_false(info.known_subclass);
    assert_true(info.subclass_override);
    assert_ptr_equal(info.params, p2os_params_for("p3dx-sh"));
    check_p3dx_sh_frames(&h);
    hal_close(&h);
    fake_stop(&fk);

    o.subclass = "p9zz";
    assert_int_equal(hal_p2os_init(&h, "/dev/ttyS0", &o, err, sizeof err), HAL_ERR_ARG);
    assert_non_null(strstr(err, "subclass 'p9zz' is not known"));
    assert_non_null(strstr(err, "p2dx, p2de"));
}

/* A server that resets the connection it has just accepted: open reopens
 * it and syncs again, as after an unanswered SYNC, sync_tries times. */
static void test_tcp_reset_after_accept(void **st)
{
    (void)st;
    static fake_t fk; /* static: a failed assertion leaves its thread running */
    char dev[128], err[512];
    fake_start_tcp(&fk, "p3dx-sh", 1, dev, sizeof dev);
    hal_t h;
    hal_p2os_opts o = fast_opts();
    open_hal(&h, dev, &o);
    hal_p2os_stats hs;
    assert_int_equal(hal_p2os_get_stats(&h, &hs), HAL_OK);
    assert_int_equal(hs.open_retries, 1);
    check_p3dx_sh_frames(&h);
    hal_close(&h);
    fake_stop(&fk);
    assert_int_equal(fk.accepted, 2);

    /* Reset every time: open gives up after sync_tries connections. */
    fake_start_tcp(&fk, "p3dx-sh", 100, dev, sizeof dev);
    assert_int_equal(hal_p2os_init(&h, dev, &o, err, sizeof err), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), dev));
    assert_non_null(strstr(hal_error(&h), "(the link failed 3 times while connecting)"));
    hal_close(&h);
    fake_stop(&fk);
    assert_int_equal(fk.accepted, 3);
}

static void test_ctl_reaches_goal(void **st)
{
    (void)st;
    rig_t r;
    rig_start(&r, "open", NULL);
    hal_t h;
    hal_p2os_opts o = fast_opts();
    open_hal(&h, sim_p2os_where(r.emu), &o);
    volatile sig_atomic_t flag = 0;
    step_ctx sc = {NULL, 0, 0, &flag, 0};
    ctl_report_t rep;
    assert_int_equal(drive(&r, &h, 1.5, 0.3, &sc, &rep), CTL_AT_GOAL);
    assert_int_equal(rep.link_gaps, 0);
    hal_close(&h);
    rig_stop(&r);
    const world_robot *wr = sim_robot(r.sim, 0);
    sim_pose p = sim_truth_pose(r.sim, 0);
    double th0 = wr->deg * DEG, dx = p.x - wr->x, dy = p.y - wr->y;
    assert_near(cos(th0) * dx + sin(th0) * dy, 1.5, 0.3);
    assert_near(-sin(th0) * dx + cos(th0) * dy, 0.3, 0.3);
    assert_int_equal(sim_collisions(r.sim, 0), 0);
    rig_free(&r);
}

static void test_ctl_robot_drops(void **st)
{
    (void)st;
    rig_t r;
    rig_start(&r, "open", NULL);
    hal_t h;
    hal_p2os_opts o = fast_opts();
    open_hal(&h, sim_p2os_where(r.emu), &o);
    volatile sig_atomic_t flag = 0;
    step_ctx sc = {NULL, 0, 15, &flag, 0};
    ctl_report_t rep;
    /* A far goal; the robot is switched off after 15 steps. */
    assert_int_equal(drive(&r, &h, 8.0, 0.0, &sc, &rep), CTL_LINK_LOST);
    assert_true(rep.link_gaps >= 1);
    assert_non_null(strstr(rep.error, "no frame"));
    hal_close(&h);
    rig_stop(&r);
    /* The robot is at rest. */
    hal_cmd c = sim_get_cmd(r.sim, 0);
    assert_near(c.v, 0.0, 0);
    assert_near(c.w, 0.0, 0);
    rig_free(&r);
}

static void test_ctl_interrupted(void **st)
{
    (void)st;
    rig_t r;
    rig_start(&r, "open", NULL);
    hal_t h;
    hal_p2os_opts o = fast_opts();
    open_hal(&h, sim_p2os_where(r.emu), &o);
    volatile sig_atomic_t flag = 0;
    step_ctx sc = {NULL, 0, 0, &flag, 10};
    ctl_report_t rep;
    assert_int_equal(drive(&r, &h, 8.0, 0.0, &sc, &rep), CTL_INTERRUPTED);
    /* What fgctl does then: stop, close. */
    hal_stop(&h);
    hal_close(&h);
    sim_p2os_stats es;
    for (int k = 0; k < 50; k++) {
        sim_p2os_get_stats(r.emu, &es);
        if (es.state == 0) {
            break;
        }
        hio_sleep(0.05);
    }
    assert_int_equal(es.state, 0);
    assert_true(es.cmds[P2OS_STOP] >= 1);
    assert_int_equal(es.closes, 1);
    rig_stop(&r);
    hal_cmd c = sim_get_cmd(r.sim, 0);
    assert_near(c.v, 0.0, 0);
    rig_free(&r);
}

int main(void)
{
    signal(SIGPIPE, SIG_IGN);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_connect_and_frames),
        cmocka_unit_test(test_drive_odometry_wrap),
        cmocka_unit_test(test_keepalive_and_watchdog),
        cmocka_unit_test(test_vel2),
        cmocka_unit_test(test_tcp),
        cmocka_unit_test(test_silence),
        cmocka_unit_test(test_garbage_only),
        cmocka_unit_test(test_bad_devices),
        cmocka_unit_test(test_aria_like_client),
        cmocka_unit_test(test_robot_still_open),
        cmocka_unit_test(test_drop_and_reconnect),
        cmocka_unit_test(test_mobilesim_subclass),
        cmocka_unit_test(test_unknown_subclass),
        cmocka_unit_test(test_tcp_reset_after_accept),
        cmocka_unit_test(test_ctl_reaches_goal),
        cmocka_unit_test(test_ctl_robot_drops),
        cmocka_unit_test(test_ctl_interrupted),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
