/*
 * svc_log.h: the run log of any backend (fgctl --log FILE): an LCM event
 * log (lcm_eventlog_*) that lcm-logplayer replays: one fgctl.desc_t on
 * FGCTL_DESC_<robot> when the robot is known, then every frame the
 * controller gets as fgctl.frame_t on FGCTL_FRAME_<robot> and every
 * command it sends as fgctl.cmd_t on FGCTL_CMD_<robot> (hal_stop as a zero
 * command with FLAG_STOP), in the session the backend names ("p2os",
 * "labmate", "sim"). Messages: lcm/NAME.lcm, made by lcm/fgctl_msg.h
 * (docs/protocol-lcm.md). Event timestamps are the wall clock (us since
 * 1970). The file goes through the atomic writer (host/io/aw.h): a
 * temporary file beside PATH, renamed to PATH after fsync by
 * svc_log_close (a device, FIFO or - is written in place, a link
 * followed). A log without a single event, as when the robot never
 * answered, is not written; nor is one that failed to write (the error
 * says why). A process killed before the close leaves the temporary
 * file, .PATH.tmp.XXXXXX.
 */
#ifndef SVC_LOG_H
#define SVC_LOG_H

#include <stddef.h>
#include <stdint.h>

#include "hal/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct svc_log svc_log;

/* Start a log at path (its directory must exist) for the backend named
 * session. NULL with err. */
svc_log *svc_log_open(const char *path, const char *session, char *err, size_t errlen);
/* The robot (its name makes the channel names) and the goal driven to;
 * before any frame. 0 or -1. */
int svc_log_desc(svc_log *l, const hal_robot_desc *d, double goal_x, double goal_y);
int svc_log_frame(svc_log *l, const hal_frame *f);
int svc_log_cmd(svc_log *l, const hal_cmd *c, uint32_t frame_seq, int is_stop);
/* An encoded message of another kind, on FGCTL_<kind>_<robot> (the
 * controller's state, "STATE": docs/viewer.md). 0 or -1. */
int svc_log_event(svc_log *l, const char *kind, const void *buf, int len);
/* Events written so far. */
uint64_t svc_log_events(const svc_log *l);
/* Flush, fsync, rename into place, free. 0, or -1 with err (any earlier
 * write failure too). */
int svc_log_close(svc_log *l, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* SVC_LOG_H */
