/* test_svc.c: the LCM run log and the external pose every fgctl backend
 * has (hal/svc/svc_log.h, svc_pose.h): events written and read back with
 * lcm_eventlog_read_next_event, the file appearing only when finished, the
 * pose from memq://, the pose carried by the odometry.
 *
 * With arguments it is a log reader for the end-to-end tests:
 *   test_svc --count FILE   prints "desc D frames F cmds C stops S
 *                                 other O seq-gaps G robot R" and exits 0
 *                                 when every event decodes (1 otherwise);
 *   test_svc --publish-pose URL CHANNEL X Y DEG COUNT PERIOD
 *                                 an external localiser: COUNT fixes of
 *                                 (X, Y, DEG degrees) as fgctl.frame_t,
 *                                 PERIOD seconds apart. */
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>
#include <cmocka.h>

#include "hal/svc/svc_log.h"
#include "hal/svc/svc_pose.h"
#include "lcmtypes/fgctl_cmd_t.h"
#include "lcmtypes/fgctl_desc_t.h"
#include "lcmtypes/fgctl_frame_t.h"
#include "host/io/hio_clock.h"
#include "hal/hal_robot.h"
#include "tests/unit/test_util.h" /* assert_near */

static char dir[256];

static int setup(void **st)
{
    (void)st;
    snprintf(dir, sizeof dir, "/tmp/test_svc.XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **st)
{
    (void)st;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

typedef struct {
    int desc, frames, cmds, stops, other, bad, gaps;
    int64_t last_frame_seq;
    double last_x;
    char robot[64];
} counts_t;

static int count_log(const char *path, counts_t *c)
{
    memset(c, 0, sizeof *c);
    c->last_frame_seq = -1;
    lcm_eventlog_t *l = lcm_eventlog_create(path, "r");
    if (l == NULL) {
        return -1;
    }
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(l)) != NULL) {
        if (strncmp(ev->channel, "FGCTL_DESC_", 11) == 0) {
            fgctl_desc_t m;
            if (fgctl_desc_t_decode(ev->data, 0, ev->datalen, &m) < 0) {
                c->bad++;
            } else {
                c->desc++;
                snprintf(c->robot, sizeof c->robot, "%s", m.robot);
                fgctl_desc_t_decode_cleanup(&m);
            }
        } else if (strncmp(ev->channel, "FGCTL_FRAME_", 12) == 0) {
            fgctl_frame_t m;
            if (fgctl_frame_t_decode(ev->data, 0, ev->datalen, &m) < 0) {
                c->bad++;
            } else {
                c->frames++;
                if (c->last_frame_seq >= 0 && m.seq != c->last_frame_seq + 1) {
                    c->gaps++;
                }
                c->last_frame_seq = m.seq;
                c->last_x = m.x;
                fgctl_frame_t_decode_cleanup(&m);
            }
        } else if (strncmp(ev->channel, "FGCTL_CMD_", 10) == 0) {
            fgctl_cmd_t m;
            if (fgctl_cmd_t_decode(ev->data, 0, ev->datalen, &m) < 0) {
                c->bad++;
            } else {
                c->cmds++;
                c->stops += (m.flags & FGCTL_CMD_T_FLAG_STOP) != 0;
                fgctl_cmd_t_decode_cleanup(&m);
            }
        } else {
            c->other++;
        }
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(l);
    return 0;
}

static void test_log_roundtrip(void **st)
{
    (void)st;
    char path[400], tmp[420];
    snprintf(path, sizeof path, "%s/run.lcmlog", dir);
    snprintf(tmp, sizeof tmp, "ls %s/.run.lcmlog.tmp.* >/dev/null 2>&1", dir);
    char err[512];
    svc_log *l = svc_log_open(path, "p2os", err, sizeof err);
    assert_non_null(l);
    assert_int_equal(system(tmp), 0); /* written aside (host/io/aw.h)... */
    assert_int_not_equal(access(path, F_OK), 0);
    hal_robot_desc d = hal_robot_pioneer2dx();
    snprintf(d.name, sizeof d.name, "r7");
    assert_int_equal(svc_log_desc(l, &d, 3.0, -1.0), 0);
    for (uint32_t k = 1; k <= 20; k++) {
        hal_frame f;
        hal_frame_clear(&f, &d);
        f.seq = k;
        f.t = k * 0.1;
        f.x = k * 0.01;
        f.range[2] = 1.25;
        f.pose_source = HAL_POSE_ODOMETRY;
        assert_int_equal(svc_log_frame(l, &f), 0);
        hal_cmd c = {0.3, -0.1};
        assert_int_equal(svc_log_cmd(l, &c, k, 0), 0);
    }
    hal_cmd z = {0, 0};
    assert_int_equal(svc_log_cmd(l, &z, 20, 1), 0);
    assert_int_equal(svc_log_events(l), 1 + 20 + 21);
    assert_int_equal(svc_log_close(l, err, sizeof err), 0);
    assert_int_equal(access(path, F_OK), 0); /* ...and renamed into place */
    assert_int_not_equal(system(tmp), 0);

    counts_t c;
    assert_int_equal(count_log(path, &c), 0);
    assert_int_equal(c.desc, 1);
    assert_int_equal(c.frames, 20);
    assert_int_equal(c.cmds, 21);
    assert_int_equal(c.stops, 1);
    assert_int_equal(c.bad, 0);
    assert_int_equal(c.gaps, 0);
    assert_string_equal(c.robot, "r7");
    assert_near(c.last_x, 0.2, 1e-12);

    /* The frames as frame_t: ranges (no echo is +inf), channel names. */
    lcm_eventlog_t *rl = lcm_eventlog_create(path, "r");
    lcm_eventlog_event_t *ev;
    int checked = 0;
    while ((ev = lcm_eventlog_read_next_event(rl)) != NULL) {
        if (strcmp(ev->channel, "FGCTL_FRAME_r7") == 0 && !checked) {
            fgctl_frame_t m;
            assert_true(fgctl_frame_t_decode(ev->data, 0, ev->datalen, &m) >= 0);
            assert_int_equal(m.n_ranges, d.n_sensors);
            assert_near(m.range[2], 1.25, 0);
            assert_true(isinf(m.range[0]));
            assert_int_equal(m.pose_source, FGCTL_FRAME_T_POSE_ODOMETRY);
            assert_string_equal(m.session, "p2os");
            fgctl_frame_t_decode_cleanup(&m);
            checked = 1;
        } else if (strcmp(ev->channel, "FGCTL_CMD_r7") == 0 && checked == 1) {
            fgctl_cmd_t m;
            assert_true(fgctl_cmd_t_decode(ev->data, 0, ev->datalen, &m) >= 0);
            assert_near(m.v, 0.3, 0);
            assert_near(m.w, -0.1, 0);
            assert_int_equal(m.frame_seq, 1);
            assert_int_equal(m.has_goal, 1);
            assert_near(m.goal_x, 3.0, 0);
            fgctl_cmd_t_decode_cleanup(&m);
            checked = 2;
        }
        assert_true(ev->timestamp > 1000000000000000LL); /* microseconds since 1970 */
        lcm_eventlog_free_event(ev);
    }
    lcm_eventlog_destroy(rl);
    assert_int_equal(checked, 2);
}

static void test_log_empty_and_bad(void **st)
{
    (void)st;
    char path[400];
    snprintf(path, sizeof path, "%s/empty.lcmlog", dir);
    char err[512];
    svc_log *l = svc_log_open(path, "p2os", err, sizeof err);
    assert_non_null(l);
    assert_int_equal(svc_log_close(l, err, sizeof err), 0);
    assert_int_not_equal(access(path, F_OK), 0); /* nothing recorded, nothing left */
    snprintf(path, sizeof path, "%s/no/such/dir/run.lcmlog", dir);
    assert_null(svc_log_open(path, "p2os", err, sizeof err));
    assert_non_null(strstr(err, "cannot create the log"));
    assert_null(svc_log_open("", "p2os", err, sizeof err));
    /* A device is written in place: ENOSPC from a full one (a node of our
     * own like /dev/full, when we may make one) is reported, the node left
     * as it is. */
    snprintf(path, sizeof path, "%s/full", dir);
    if (mknod(path, S_IFCHR | 0666, makedev(1, 7)) == 0) {
        l = svc_log_open(path, "p2os", err, sizeof err);
        assert_non_null(l);
        hal_robot_desc d = hal_robot_pioneer2dx();
        assert_int_equal(svc_log_desc(l, &d, 1.0, 0.0), -1);
        assert_int_equal(svc_log_close(l, err, sizeof err), -1);
        assert_non_null(
            strstr(err, "full: write failed: No space left on device (no log written)"));
        struct stat sb;
        assert_int_equal(lstat(path, &sb), 0);
        assert_true(S_ISCHR(sb.st_mode));
        unlink(path);
    }
}

static void test_pose_carry(void **st)
{
    (void)st;
    /* The fix: (2, 3) heading 90 degrees, when the odometry read (10, 0, 0).
     * The odometry then moved 1 m straight ahead and turned 30 degrees left:
     * in the world that is 1 m north. */
    double fix[3] = {2.0, 3.0, M_PI / 2};
    double o0[3] = {10.0, 0.0, 0.0};
    double o1[3] = {11.0, 0.0, M_PI / 6};
    double out[3];
    svc_pose_carry(fix, o0, o1, out);
    assert_near(out[0], 2.0, 1e-12);
    assert_near(out[1], 4.0, 1e-12);
    assert_near(out[2], M_PI / 2 + M_PI / 6, 1e-12);
    /* No motion: the fix itself; an odometry frame turned by -90 degrees. */
    svc_pose_carry(fix, o0, o0, out);
    assert_near(out[0], 2.0, 1e-12);
    assert_near(out[1], 3.0, 1e-12);
    double o2[3] = {0.0, 0.0, -M_PI / 2}, o3[3] = {0.0, -1.0, -M_PI / 2};
    svc_pose_carry(fix, o2, o3, out);
    assert_near(out[0], 2.0, 1e-12);
    assert_near(out[1], 4.0, 1e-12);
    assert_near(out[2], M_PI / 2, 1e-12);
}

static void test_pose_over_memq(void **st)
{
    (void)st;
    lcm_t *lcm = lcm_create("memq://");
    assert_non_null(lcm);
    char err[256];
    svc_pose_in *p = svc_pose_open_shared(lcm, "CAMERA_POSE", err, sizeof err);
    assert_non_null(p);
    svc_pose_fix fx;
    assert_int_equal(svc_pose_latest(p, &fx), 0);
    assert_int_equal(svc_pose_poll(p), 0);
    fgctl_frame_t m;
    memset(&m, 0, sizeof m);
    double cov[9] = {0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.001};
    m.session = (char *)"camera";
    m.robot = (char *)"r1";
    m.range = NULL;
    m.scan = NULL;
    m.pose_source = FGCTL_FRAME_T_POSE_GLOBAL;
    m.x = 4.5;
    m.y = -1.25;
    m.theta = 3.0 * M_PI; /* normalised on the way in */
    memcpy(m.pose_cov, cov, sizeof cov);
    assert_int_equal(fgctl_frame_t_publish(lcm, "CAMERA_POSE", &m), 0);
    m.pose_source = FGCTL_FRAME_T_POSE_NONE; /* "no fix": ignored */
    m.x = 99;
    assert_int_equal(fgctl_frame_t_publish(lcm, "CAMERA_POSE", &m), 0);
    m.pose_source = FGCTL_FRAME_T_POSE_GLOBAL; /* another channel: ignored */
    assert_int_equal(fgctl_frame_t_publish(lcm, "OTHER", &m), 0);
    assert_int_equal(svc_pose_poll(p), 1);
    assert_int_equal(svc_pose_latest(p, &fx), 1);
    assert_near(fx.x, 4.5, 0);
    assert_near(fx.y, -1.25, 0);
    assert_near(fx.theta, M_PI, 1e-12);
    assert_near(fx.cov[2][2], 0.001, 0);
    assert_int_equal(fx.n, 1);
    svc_pose_close(p);
    lcm_destroy(lcm);
    assert_null(svc_pose_open_shared(NULL, "X", err, sizeof err));
}

static int count_main(const char *path)
{
    counts_t c;
    if (count_log(path, &c) != 0) {
        fprintf(stderr, "%s: cannot read the log\n", path);
        return 1;
    }
    printf("desc %d frames %d cmds %d stops %d other %d seq-gaps %d robot %s\n", c.desc, c.frames,
           c.cmds, c.stops, c.other, c.gaps, c.robot[0] ? c.robot : "-");
    return c.bad == 0 ? 0 : 1;
}

static int publish_main(char **argv)
{
    char *end;
    double x = strtod(argv[4], &end), y = strtod(argv[5], &end), deg = strtod(argv[6], &end);
    long count = strtol(argv[7], &end, 10);
    double period = strtod(argv[8], &end);
    lcm_t *lcm = lcm_create(argv[2]);
    if (lcm == NULL) {
        fprintf(stderr, "%s: cannot start LCM\n", argv[2]);
        return 1;
    }
    fgctl_frame_t m;
    memset(&m, 0, sizeof m);
    m.session = (char *)"localiser";
    m.robot = (char *)"";
    m.pose_source = FGCTL_FRAME_T_POSE_GLOBAL;
    m.x = x;
    m.y = y;
    m.theta = deg * M_PI / 180.0;
    m.pose_cov[0] = m.pose_cov[4] = 1e-4;
    m.pose_cov[8] = 1e-4;
    for (long k = 0; k < count; k++) {
        m.seq = k;
        m.t = hio_now();
        fgctl_frame_t_publish(lcm, argv[3], &m);
        hio_sleep(period);
    }
    lcm_destroy(lcm);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 3 && strcmp(argv[1], "--count") == 0) {
        return count_main(argv[2]);
    }
    if (argc == 9 && strcmp(argv[1], "--publish-pose") == 0) {
        return publish_main(argv);
    }
    if (argc > 1) {
        fprintf(strcmp(argv[1], "--help") == 0 ? stdout : stderr, "usage: test_svc [--count FILE]\n"
                        "       test_svc --publish-pose URL CHANNEL X Y DEG COUNT PERIOD\n"
                        "  without arguments: the unit tests; --count: read an LCM log and print\n"
                        "  its events by kind; --publish-pose: COUNT pose fixes as fgctl.frame_t.\n"
                        "  Exit codes: 0 ok, 1 a test failed, an event did not decode or LCM did\n"
                        "  not start, 2 usage.\n");
        return strcmp(argv[1], "--help") == 0 ? 0 : 2;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_log_roundtrip),
        cmocka_unit_test(test_log_empty_and_bad),
        cmocka_unit_test(test_pose_carry),
        cmocka_unit_test(test_pose_over_memq),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
