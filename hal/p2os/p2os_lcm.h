/*
 * p2os_lcm.h: LCM for runs on a real (or emulated) robot: the run log
 * (fgctl --log FILE) and an external pose (fgctl --pose-lcm CHANNEL, the
 * paper's overhead camera). Messages: the .lcm files of lcm/
 * (docs/protocol-lcm.md).
 *
 * The run log is an LCM event log (lcm_eventlog_*) that lcm-logplayer
 * replays: one fgctl.desc_t on FGCTL_DESC_<robot> when the robot is known,
 * then every frame the controller gets as fgctl.frame_t on
 * FGCTL_FRAME_<robot> and every command it sends as fgctl.cmd_t on
 * FGCTL_CMD_<robot> (hal_stop as a zero command with FLAG_STOP), in the
 * session "p2os". Event timestamps are the wall clock (us since 1970).
 * The file goes through the atomic writer (host/io/aw.h): a temporary file
 * beside PATH, renamed to PATH after fsync by p2os_runlog_close (a device,
 * FIFO or - is written in place, a link followed). A log without a single
 * event, as when the robot never answered, is not written; nor is one that
 * failed to write (the error says why). A process killed before the close
 * leaves the temporary file, .PATH.tmp.XXXXXX.
 *
 * The external pose: fgctl.frame_t messages on CHANNEL of which only the
 * pose is used (pose_source, x, y, theta, pose_cov); a localiser publishes
 * them with n_ranges = n_scan = 0. Between fixes the pose is carried on by
 * the odometry (p2os_pose_carry).
 */
#ifndef P2OS_LCM_H
#define P2OS_LCM_H

#include <stdint.h>

#include "hal/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct _lcm_t lcm_t; /* as <lcm/lcm.h> has it */

typedef struct p2os_runlog p2os_runlog;

/* Start a log at path (its directory must exist). NULL with err. */
p2os_runlog *p2os_runlog_open(const char *path, char *err, size_t errlen);
/* The robot (its name makes the channel names) and the goal driven to;
 * before any frame. 0 or -1. */
int p2os_runlog_desc(p2os_runlog *l, const hal_robot_desc *d, double goal_x, double goal_y);
int p2os_runlog_frame(p2os_runlog *l, const hal_frame *f);
int p2os_runlog_cmd(p2os_runlog *l, const hal_cmd *c, uint32_t frame_seq, int is_stop);
/* Events written so far. */
uint64_t p2os_runlog_events(const p2os_runlog *l);
/* Flush, fsync, rename into place, free. 0, or -1 with err (any earlier
 * write failure too). */
int p2os_runlog_close(p2os_runlog *l, char *err, size_t errlen);

/* The external pose. */
typedef struct p2os_posein p2os_posein;

typedef struct {
    double x, y, theta;   /* m, m, rad: world frame */
    double cov[3][3];
    double t_rx;          /* hio_now() when it arrived */
    uint64_t n;           /* fixes received so far */
} p2os_posefix;

/* Listen on channel over a new lcm_t (url NULL: LCM's default), or over one
 * the caller owns (tests: memq://). NULL with err. */
p2os_posein *p2os_posein_open(const char *url, const char *channel, char *err, size_t errlen);
p2os_posein *p2os_posein_open_shared(lcm_t *lcm, const char *channel, char *err, size_t errlen);
/* Take the messages waiting (never blocks). Returns how many were fixes. */
int p2os_posein_poll(p2os_posein *p);
/* The newest fix: 1 with *out, 0 when none has come. */
int p2os_posein_latest(const p2os_posein *p, p2os_posefix *out);
void p2os_posein_close(p2os_posein *p);

/* The pose now from a fix and the odometry: `fix` is where the robot was
 * (world frame) when the odometry read `odo_fix`; it has since moved to
 * `odo_now` (odometry frame). Each pose is {x, y, theta}. */
void p2os_pose_carry(const double fix[3], const double odo_fix[3], const double odo_now[3],
                     double out[3]);

#ifdef __cplusplus
}
#endif

#endif /* P2OS_LCM_H */
