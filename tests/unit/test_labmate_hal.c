/*
 * test_labmate_hal.c: the Labmate backend (hal_labmate.h) over its SLCAN
 * transport, against the simulator's emulated Labmate on a pseudo-terminal
 * run by a thread in real time, as `./sim --labmate` runs it: open, read,
 * write, close; the faults (error passive, bus off, the drive's heartbeat
 * lost) giving HAL_TIMEOUT with the reason and clearing again; the ways
 * open fails; the adapter going away. Waits are bounded by counts of
 * reads, not by times.
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <poll.h>
#include <pthread.h>
#include <pty.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdatomic.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include <cmocka.h>

#include "hal/labmate/hal_labmate.h"
#include "hal/labmate/hal_labmate_i.h"
#include "hal/labmate/lm_transport.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_labmate.h"
#include "host/io/hio_clock.h"

static const char *world_text = "world lm-hal\n"
                                "bounds 12 6\n"
                                "robot r1 labmate 1.5 3 0 goal 10 3\n";

typedef struct {
    pthread_t th;
    int master, slave;
    char pts[128];
    world_t w;
    sim_t *sim;
    sim_labmate *m;
    atomic_int stop;
    atomic_uint faults;
    atomic_int mute; /* read the PC's bytes but answer nothing */
    pthread_mutex_t mu;
    sim_labmate_status st; /* a copy, under mu */
} emu;

static void *emu_main(void *p)
{
    emu *e = p;
    const double step = sim_labmate_default_def().step;
    double base = hio_now();
    long k = 0;
    uint8_t buf[4096];
    while (!atomic_load(&e->stop)) {
        sim_labmate_set_faults(e->m, atomic_load(&e->faults));
        double now = hio_now();
        if (now >= base + (double)(k + 1) * step) {
            if (now - (base + (double)(k + 1) * step) > 0.5) {
                base = now - (double)k * step;
            }
            sim_labmate_step(e->m);
            k++;
            pthread_mutex_lock(&e->mu);
            sim_labmate_get_status(e->m, &e->st);
            pthread_mutex_unlock(&e->mu);
        }
        struct pollfd pfd = {e->master, POLLIN, 0};
        (void)poll(&pfd, 1, 2);
        ssize_t n = read(e->master, buf, sizeof buf);
        if (n > 0 && !atomic_load(&e->mute)) {
            sim_labmate_input(e->m, buf, (size_t)n);
        }
        size_t len;
        const uint8_t *out = sim_labmate_out_peek(e->m, &len);
        if (len > 0) {
            ssize_t wn = write(e->master, out, len);
            if (wn > 0) {
                sim_labmate_out_consume(e->m, (size_t)wn);
            }
        }
    }
    return NULL;
}

static void emu_start(emu *e, unsigned faults)
{
    memset(e, 0, sizeof *e);
    char err[WORLD_ERR_MAX];
    assert_int_equal(world_parse(&e->w, world_text, "test", err, sizeof err), 0);
    e->sim = sim_create(&e->w, 3, NULL);
    e->m = sim_labmate_create(e->sim, 0, NULL, 3, err, sizeof err);
    assert_non_null(e->m);
    struct termios raw;
    memset(&raw, 0, sizeof raw);
    cfmakeraw(&raw);
    assert_int_equal(openpty(&e->master, &e->slave, e->pts, &raw, NULL), 0);
    fcntl(e->master, F_SETFL, fcntl(e->master, F_GETFL) | O_NONBLOCK);
    atomic_store(&e->faults, faults);
    pthread_mutex_init(&e->mu, NULL);
    assert_int_equal(pthread_create(&e->th, NULL, emu_main, e), 0);
}

static void emu_stop(emu *e)
{
    atomic_store(&e->stop, 1);
    pthread_join(e->th, NULL);
    if (e->master >= 0) {
        close(e->master);
    }
    if (e->slave >= 0) {
        close(e->slave);
    }
    pthread_mutex_destroy(&e->mu);
    sim_labmate_destroy(e->m);
    sim_destroy(e->sim);
    world_free(&e->w);
}

static sim_labmate_status emu_status(emu *e)
{
    pthread_mutex_lock(&e->mu);
    sim_labmate_status st = e->st;
    pthread_mutex_unlock(&e->mu);
    return st;
}

static void open_hal(emu *e, hal_t *h)
{
    char dev[160], err[256];
    snprintf(dev, sizeof dev, "slcan:%s", e->pts);
    assert_int_equal(hal_labmate_init(h, dev, 0, err, sizeof err), HAL_OK);
    int rc = hal_open(h);
    if (rc != HAL_OK) {
        fail_msg("open: %s", hal_error(h));
    }
}

/* Read until rc comes back (at most n reads of 0.2 s); the last rc. */
static int read_until(hal_t *h, int want, int n, hal_frame *f)
{
    int rc = -99;
    for (int i = 0; i < n; i++) {
        rc = hal_read(h, f, 0.2);
        if (rc == want) {
            return rc;
        }
        if (rc == HAL_OK) {
            hal_cmd go = {0.2, 0.0};
            hal_write(h, &go);
        }
    }
    return rc;
}

static void test_open_read_write_close(void **state)
{
    (void)state;
    emu e;
    emu_start(&e, 0);
    hal_t h;
    open_hal(&e, &h);
    hal_robot_desc d;
    assert_int_equal(hal_describe(&h, &d), HAL_OK);
    assert_string_equal(d.model, "labmate");
    assert_int_equal(hal_count_kind(&d, HAL_SONAR), 24);
    assert_int_equal(hal_count_kind(&d, HAL_IR), 12);
    hal_frame f;
    uint32_t seq = 0;
    double t = -1;
    for (int i = 0; i < 15; i++) {
        assert_int_equal(hal_read(&h, &f, 1.0), HAL_OK);
        assert_int_equal(f.n_ranges, d.n_sensors);
        assert_true(f.seq > seq);
        assert_true(f.t > t);
        seq = f.seq;
        t = f.t;
        hal_cmd go = {0.3, 0.0};
        assert_int_equal(hal_write(&h, &go), HAL_OK);
        assert_int_equal(hal_sleep_until(&h, hal_now(&h) + 0.05), HAL_OK);
    }
    assert_true(f.x > 0.05);
    assert_int_equal(f.pose_source, HAL_POSE_ODOMETRY);
    sim_labmate_status st = emu_status(&e);
    assert_true(st.wheel_cmds >= 15);
    assert_true(st.drive_status & LM_DRV_ENABLED);
    hal_cmd bad = {INFINITY, 0.0};
    assert_int_equal(hal_write(&h, &bad), HAL_ERR_ARG);
    assert_int_equal(hal_stop(&h), HAL_OK);
    const lm_engine *eng = hal_labmate_engine(&h);
    assert_non_null(eng);
    assert_int_equal(eng->fault, LM_FAULT_NONE);
    hal_close(&h);
    /* The emulator sees the channel closed and its nodes pre-operational. */
    for (int i = 0; i < 200; i++) {
        st = emu_status(&e);
        if (!st.channel_open) {
            break;
        }
        usleep(10000);
    }
    assert_int_equal(st.channel_open, 0);
    assert_int_equal(st.drive_state, LM_NMT_PREOP);
    emu_stop(&e);
}

static void test_faults(void **state)
{
    (void)state;
    emu e;
    emu_start(&e, 0);
    hal_t h;
    open_hal(&e, &h);
    hal_frame f;
    assert_int_equal(read_until(&h, HAL_OK, 10, &f), HAL_OK);
    static const struct {
        unsigned fault;
        const char *why;
    } cases[] = {
        {SIM_LM_BUS_PASSIVE, "CAN error passive"},
        {SIM_LM_DROP_DRIVE_HB, "drive controller (node 2) heartbeat lost"},
        {SIM_LM_BUS_OFF, "CAN bus off"},
        {SIM_LM_SENSORS_MUTE, "no complete sonar scan"},
    };
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        atomic_store(&e.faults, cases[c].fault);
        /* Reads time out (at first perhaps just a late frame), then say why. */
        int rc = -99;
        for (int i = 0; i < 40; i++) {
            rc = read_until(&h, HAL_TIMEOUT, 40, &f);
            if (rc == HAL_TIMEOUT && strstr(hal_error(&h), cases[c].why)) {
                break;
            }
        }
        assert_int_equal(rc, HAL_TIMEOUT);
        if (!strstr(hal_error(&h), cases[c].why)) {
            fail_msg("fault %u: '%s' does not say '%s'", cases[c].fault, hal_error(&h),
                     cases[c].why);
        }
        assert_non_null(strstr(hal_error(&h), "(robot stopped)"));
        /* The drive was stopped (by the e-stop, or by losing the PC's heartbeat). */
        sim_labmate_status st;
        for (int i = 0; i < 40; i++) {
            hal_read(&h, &f, 0.05);
            st = emu_status(&e);
            if (st.wheel_l == 0.0 && st.wheel_r == 0.0) {
                break;
            }
        }
        assert_true(st.wheel_l == 0.0 && st.wheel_r == 0.0);
        atomic_store(&e.faults, 0);
        assert_int_equal(read_until(&h, HAL_OK, 40, &f), HAL_OK);
    }
    const lm_engine *eng = hal_labmate_engine(&h);
    assert_true(eng->n_faults >= 4);
    assert_true(eng->n_recoveries >= 4);
    hal_close(&h);
    emu_stop(&e);
}

static void test_open_failures(void **state)
{
    (void)state;
    char err[256];
    hal_t h;
    /* An adapter that never answers. */
    emu e;
    emu_start(&e, 0);
    atomic_store(&e.mute, 1);
    char dev[160];
    snprintf(dev, sizeof dev, "slcan:%s", e.pts);
    assert_int_equal(hal_labmate_init(&h, dev, 0, err, sizeof err), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "no answer from an SLCAN adapter"));
    hal_close(&h);
    emu_stop(&e);
    /* A robot whose drive never sends a heartbeat. */
    emu_start(&e, SIM_LM_DROP_DRIVE_HB);
    snprintf(dev, sizeof dev, "slcan:%s", e.pts);
    assert_int_equal(hal_labmate_init(&h, dev, 0, err, sizeof err), HAL_OK);
    assert_int_equal(hal_labmate_set_open_timeout(&h, 1.0), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "did not come up"));
    assert_non_null(strstr(hal_error(&h), "no heartbeat from the drive controller (node 2)"));
    hal_close(&h);
    emu_stop(&e);
    /* Bad arguments and devices. */
    assert_int_equal(hal_labmate_init(&h, "slcan:/dev/x,bitrate=7", 0, err, sizeof err),
                     HAL_ERR_ARG);
    assert_int_equal(hal_labmate_init(&h, "slcan:/dev/null", 0, err, sizeof err), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "is not a serial device"));
    assert_int_equal(hal_stop(&h), HAL_OK); /* before open: a no-op */
    hal_frame f;
    assert_int_equal(hal_read(&h, &f, 0), HAL_ERR_STATE);
    hal_close(&h);
    assert_int_equal(hal_labmate_init(&h, "slcan:/nonexistent/tty", 9600, err, sizeof err),
                     HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "cannot open /nonexistent/tty"));
    hal_close(&h);
    assert_int_equal(hal_labmate_init(&h, "slcan:/dev/null", 12345, err, sizeof err), HAL_OK);
    assert_int_equal(hal_open(&h), HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), "--baud 12345 is not a serial speed"));
    hal_close(&h);
}

static void test_adapter_goes_away(void **state)
{
    (void)state;
    emu e;
    emu_start(&e, 0);
    hal_t h;
    open_hal(&e, &h);
    hal_frame f;
    assert_int_equal(read_until(&h, HAL_OK, 10, &f), HAL_OK);
    /* Unplugged: the emulator closes both ends of its pty. */
    atomic_store(&e.stop, 1);
    pthread_join(e.th, NULL);
    close(e.master);
    close(e.slave);
    e.master = e.slave = -1;
    int rc = read_until(&h, HAL_ERR_IO, 20, &f);
    assert_int_equal(rc, HAL_ERR_IO);
    assert_non_null(strstr(hal_error(&h), e.pts));
    assert_int_equal(hal_stop(&h), HAL_ERR_IO);
    hal_close(&h);
    atomic_store(&e.stop, 1);
    pthread_mutex_destroy(&e.mu);
    sim_labmate_destroy(e.m);
    sim_destroy(e.sim);
    world_free(&e.w);
}

/* A scripted adapter for lm_slcan_open: every command line is answered
 * with CR, the F at open with refuse_f ? BEL : F00; it returns after that
 * F. */
typedef struct {
    int master;
    int refuse_f;
} fake_adapter;

static void *fake_adapter_open(void *arg)
{
    fake_adapter *a = arg;
    char line[64];
    size_t n = 0;
    for (int spins = 0; spins < 3000; spins++) {
        struct pollfd pfd = {a->master, POLLIN, 0};
        (void)poll(&pfd, 1, 2);
        char c;
        while (read(a->master, &c, 1) == 1) {
            if (c != '\r') {
                if (n < sizeof line - 1) {
                    line[n++] = c;
                }
                continue;
            }
            int is_f = n == 1 && line[0] == 'F';
            n = 0;
            if (!is_f) {
                (void)!write(a->master, "\r", 1);
                continue;
            }
            (void)!write(a->master, a->refuse_f ? "\a" : "F00\r", a->refuse_f ? 1 : 4);
            return NULL;
        }
    }
    return NULL;
}

/* What the port wrote to the adapter since the last call (NUL-terminated). */
static size_t port_output(int master, char *buf, size_t len)
{
    size_t n = 0;
    for (int i = 0; i < 20 && n + 1 < len; i++) {
        ssize_t r = read(master, buf + n, len - 1 - n);
        if (r > 0) {
            n += (size_t)r;
            continue;
        }
        struct pollfd pfd = {master, POLLIN, 0};
        if (poll(&pfd, 1, 5) <= 0) {
            break;
        }
    }
    buf[n] = '\0';
    return n;
}

/* The adapter's answer, then a tick at now: the port's bus state after it. */
static lm_bus_state answer(lm_transport *t, int master, const char *text, double now)
{
    (void)!write(master, text, strlen(text));
    usleep(20000);
    lm_frame f;
    while (t->recv(t, &f, sizeof f) > 0) {
    }
    assert_int_equal(t->tick(t, now), 0);
    return t->state(t);
}

static lm_transport *open_port(fake_adapter *a, int *slave, int refuse_f)
{
    struct termios raw;
    memset(&raw, 0, sizeof raw);
    cfmakeraw(&raw);
    char pts[128];
    assert_int_equal(openpty(&a->master, slave, pts, &raw, NULL), 0);
    fcntl(a->master, F_SETFL, fcntl(a->master, F_GETFL) | O_NONBLOCK);
    a->refuse_f = refuse_f;
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, fake_adapter_open, a), 0);
    lm_link_spec spec;
    char err[256];
    char dev[160];
    snprintf(dev, sizeof dev, "slcan:%s", pts);
    assert_int_equal(lm_link_parse(dev, 0, &spec, err, sizeof err), 0);
    lm_transport *t = lm_transport_open(&spec, err, sizeof err);
    pthread_join(th, NULL);
    if (!t) {
        fail_msg("open: %s", err);
    }
    return t;
}

/* The SLCAN port's status poll on the caller's (fake) clock: the F at
 * open is the first poll (no second F at the first tick); a second status
 * line after an answer, or one nobody asked for, is not believed; the
 * answer to an F is. */
static void test_port_one_answer_per_f(void **state)
{
    (void)state;
    fake_adapter a;
    int slave;
    lm_transport *t = open_port(&a, &slave, 0);
    char out[256];
    assert_int_equal(t->tick(t, 100.0), 0);
    port_output(a.master, out, sizeof out);
    assert_string_equal(out, ""); /* the F at open was the first poll */
    assert_int_equal(t->tick(t, 100.25), 0);
    port_output(a.master, out, sizeof out);
    assert_string_equal(out, "F\r");
    assert_int_equal(answer(t, a.master, "F00\rF20\r", 100.26), LM_BUS_ACTIVE);
    assert_int_equal(answer(t, a.master, "F20\r", 100.30), LM_BUS_ACTIVE); /* unprompted */
    assert_int_equal(t->tick(t, 100.5), 0);
    port_output(a.master, out, sizeof out);
    assert_string_equal(out, "F\r");
    assert_int_equal(answer(t, a.master, "F20\r", 100.51), LM_BUS_PASSIVE);
    assert_true(t->n_bad >= 2);
    t->close(t);
    close(a.master);
    close(slave);
}

/* One refusal of F (at open) does not end the polling: a later error
 * passive is seen. */
static void test_port_refused_f_at_open(void **state)
{
    (void)state;
    fake_adapter a;
    int slave;
    lm_transport *t = open_port(&a, &slave, 1);
    char out[256];
    assert_int_equal(t->tick(t, 100.0), 0);
    assert_int_equal(t->tick(t, 100.25), 0);
    port_output(a.master, out, sizeof out);
    assert_string_equal(out, "F\r");
    assert_int_equal(answer(t, a.master, "F20\r", 100.26), LM_BUS_PASSIVE);
    t->close(t);
    close(a.master);
    close(slave);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_open_read_write_close),
        cmocka_unit_test(test_faults),
        cmocka_unit_test(test_open_failures),
        cmocka_unit_test(test_adapter_goes_away),
        cmocka_unit_test(test_port_one_answer_per_f),
        cmocka_unit_test(test_port_refused_f_at_open),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
