/* test_ctl_loop.c: the control loop's timing counters (host/control) on a
 * scripted backend with a clock of its own: frames arrive when the script
 * says, a write takes as long as the script says, a sleep wakes as late as
 * the script says. Nothing real is timed: the clock is the script's. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "hal/hal.h"
#include "host/control/ctl.h"
#include "hal/hal_robot.h"

#define MAX_FRAMES 1000

typedef struct {
    double t;                    /* the backend's clock, s */
    double arrive[MAX_FRAMES];   /* when frame k reaches the host */
    int n_frames, taken;         /* frames before `taken` have been read */
    double work;                 /* s a write takes (the step's own work) */
    int slow_every;              /* every slow_every-th write takes slow_work */
    double slow_work;
    int slow_writes;             /* how many did */
    double wake_late;            /* s a sleep overshoots (a loaded CPU) */
    int writes;
    uint32_t seq;
    hal_robot_desc d;
} script_t;

static int s_open(void *p) { (void)p; return HAL_OK; }
static void s_close(void *p) { (void)p; }
static int s_describe(void *p, hal_robot_desc *out) { *out = ((script_t *)p)->d; return HAL_OK; }
static double s_now(void *p) { return ((script_t *)p)->t; }
static int s_stop(void *p) { (void)p; return HAL_OK; }
static const char *s_error(void *p) { (void)p; return "scripted silence"; }

static int s_sleep_until(void *p, double t)
{
    script_t *s = p;
    if (t > s->t) {
        s->t = t + s->wake_late;
    }
    return HAL_OK;
}

static void give(script_t *s, int k, hal_frame *out)
{
    s->taken = k + 1;
    hal_frame_clear(out, &s->d);
    out->t = s->t;
    out->seq = ++s->seq;
    out->pose_source = HAL_POSE_ODOMETRY;
}

/* The newest frame that has arrived, else wait for the next up to timeout. */
static int s_read(void *p, hal_frame *out, double timeout)
{
    script_t *s = p;
    int newest = -1;
    for (int k = s->taken; k < s->n_frames && s->arrive[k] <= s->t; k++) {
        newest = k;
    }
    if (newest >= 0) {
        give(s, newest, out);
        return HAL_OK;
    }
    if (s->taken < s->n_frames && s->arrive[s->taken] <= s->t + timeout) {
        s->t = s->arrive[s->taken];
        give(s, s->taken, out);
        return HAL_OK;
    }
    s->t += timeout;
    return HAL_TIMEOUT;
}

static int s_write(void *p, const hal_cmd *c)
{
    script_t *s = p;
    (void)c;
    s->writes++;
    if (s->slow_every > 0 && s->writes % s->slow_every == 0) {
        s->t += s->slow_work;
        s->slow_writes++;
    } else {
        s->t += s->work;
    }
    return HAL_OK;
}

static const hal_ops script_ops = {
    .name = "script", .open = s_open, .close = s_close, .describe = s_describe,
    .read = s_read, .write = s_write, .stop = s_stop, .now = s_now,
    .sleep_until = s_sleep_until, .error = s_error,
};

static void script_init(script_t *s)
{
    memset(s, 0, sizeof *s);
    s->d = hal_robot_pioneer2dx();
    s->work = 0.002;
}

/* Frames every `every` s from `first`, as a P2OS robot sends SIPs. */
static void frames_every(script_t *s, double first, double every)
{
    s->n_frames = MAX_FRAMES;
    for (int k = 0; k < MAX_FRAMES; k++) {
        s->arrive[k] = first + every * k;
    }
}

/* 20 s at 10 Hz towards a goal far away (the pose never changes). */
static ctl_report_t run(script_t *s)
{
    hal_t h = {&script_ops, s};
    nav_def_t def;
    char err[256];
    ctl_rules_t rules = ctl_rules_default();
    if (ctl_nav_def(&s->d, &rules, &def, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    ctl_opts_t o = ctl_default_opts();
    o.goal_x = 50.0;
    o.goal_y = 0.0;
    o.time_limit = 20.0;
    o.quiet = 1;
    ctl_report_t rep;
    assert_int_equal(ctl_run(&h, &def, &o, &rep), CTL_TIMED_OUT);
    print_message("steps %llu overruns %llu link gaps %llu\n", (unsigned long long)rep.steps,
                  (unsigned long long)rep.overruns, (unsigned long long)rep.link_gaps);
    return rep;
}

/* SIPs every 100 ms that come a little late now and then, a loop whose
 * sleeps overshoot (a loaded CPU): every step is done well within its
 * period, so nothing is an overrun, though the loop's phase slips. */
static void test_late_sips_are_not_overruns(void **st)
{
    (void)st;
    static script_t s;
    script_init(&s);
    frames_every(&s, 0.099, 0.1);
    for (int k = 1; k < MAX_FRAMES; k += 3) {
        s.arrive[k] += 0.004;
    }
    s.wake_late = 0.003;
    ctl_report_t rep = run(&s);
    assert_true(rep.steps >= 190);
    assert_int_equal(rep.overruns, 0);
    assert_int_equal(rep.link_gaps, 0);
}

/* Steps whose own work takes longer than the period are counted, each
 * once; the steps after them (their frames already there) are not. */
static void test_long_steps_are_overruns(void **st)
{
    (void)st;
    static script_t s;
    script_init(&s);
    frames_every(&s, 0.05, 0.1);
    s.slow_every = 25;
    s.slow_work = 0.15;
    ctl_report_t rep = run(&s);
    assert_true(s.slow_writes >= 5);
    assert_int_equal(rep.overruns, (uint64_t)s.slow_writes);
}

/* The robot pauses for 2 s, then its queued SIPs come at once (MobileSim
 * after a pause): one link gap, no overrun. */
static void test_pause_is_a_gap_not_overruns(void **st)
{
    (void)st;
    static script_t s;
    script_init(&s);
    frames_every(&s, 0.05, 0.1);
    for (int k = 0; k < MAX_FRAMES; k++) {
        if (s.arrive[k] >= 5.0 && s.arrive[k] < 7.0) {
            s.arrive[k] = 7.0;
        }
    }
    ctl_report_t rep = run(&s);
    assert_int_equal(rep.link_gaps, 1);
    assert_int_equal(rep.overruns, 0);
    assert_true(rep.steps >= 160);
}

/* Readings at 5 Hz for a 10 Hz loop: every step waits past its period for
 * a frame that was due: every step after the first is an overrun. */
static void test_slow_robot_overruns_every_step(void **st)
{
    (void)st;
    static script_t s;
    script_init(&s);
    frames_every(&s, 0.05, 0.2);
    ctl_report_t rep = run(&s);
    assert_true(rep.steps >= 90);
    assert_int_equal(rep.overruns, rep.steps - 1);
    assert_int_equal(rep.link_gaps, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_late_sips_are_not_overruns),
        cmocka_unit_test(test_long_steps_are_overruns),
        cmocka_unit_test(test_pause_is_a_gap_not_overruns),
        cmocka_unit_test(test_slow_robot_overruns_every_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
