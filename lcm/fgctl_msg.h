/*
 * fgctl_msg.h: the one place the HAL's frames, commands and descriptions
 * become LCM messages (lcm/NAME.lcm, docs/protocol-lcm.md) and back: the
 * simulator's client (hal/sim), the environment server (./sim serve), the
 * run log and the external pose (hal/svc) all convert through these. The
 * lcm-gen types are only declared here, so this header needs no generated
 * file; the callers include "lcmtypes/fgctl_*.h" (or lcm/fgctl_wire.h).
 */
#ifndef FGCTL_MSG_H
#define FGCTL_MSG_H

#include <stddef.h>
#include <stdint.h>

#include "hal/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

struct _fgctl_desc_t;
struct _fgctl_frame_t;
struct _fgctl_world_t;

/* hal_robot_desc -> the robot part of desc_t (robot, model, limits,
 * footprint, sensors); m's arrays are malloc'd: free them with
 * fgctl_msg_desc_free (not the lcm-gen destroy, m is the caller's).
 * HAL_OK, or HAL_ERR_IO when out of memory. */
int fgctl_msg_desc_to(const hal_robot_desc *d, struct _fgctl_desc_t *m);
void fgctl_msg_desc_free(struct _fgctl_desc_t *m);
/* A real robot's description (fgctl --log, --publish): fgctl_msg_desc_to
 * and the run's part as a real robot has it: no world, real time, a 0.1 s
 * period, a 2 s timeout, the goal within 0.2 m. session and robot must
 * outlive m. HAL_OK, or HAL_ERR_IO when out of memory. */
int fgctl_msg_desc_real(const hal_robot_desc *d, const char *session, int64_t seq, double t,
                        const char *robot, double goal_x, double goal_y,
                        struct _fgctl_desc_t *m);
/* desc_t -> hal_robot_desc, checked (hal_robot_check and the counts).
 * HAL_OK, or HAL_ERR_ARG with a reason in why. */
int fgctl_msg_desc_from(const struct _fgctl_desc_t *m, hal_robot_desc *d, char *why,
                             size_t why_len);
/* hal_frame -> frame_t (m's arrays point into f: f must outlive m). */
void fgctl_msg_frame_to(const hal_frame *f, struct _fgctl_frame_t *m);
/* frame_t -> hal_frame, checked against the description (n_ranges ==
 * n_sensors, n_scan == the lasers' beams). HAL_OK or HAL_ERR_ARG. */
int fgctl_msg_frame_from(const struct _fgctl_frame_t *m, const hal_robot_desc *d,
                              hal_frame *f);

/* world_t's robot names joined with ", " into list[len] (cut short, at a
 * name, when it is full); 1 if robot is one of them. */
int fgctl_msg_world_robots(const struct _fgctl_world_t *m, const char *robot, char *list,
                            size_t len);

/* Channel names: "FGCTL_<kind>_<robot>" into buf (kind "FRAME", "CMD",
 * "DESC"); the fixed ones below. */
void fgctl_msg_channel(char *buf, size_t len, const char *kind, const char *robot);
#define FGCTL_MSG_HELLO "FGCTL_HELLO"
#define FGCTL_MSG_WORLD "FGCTL_WORLD"
#define FGCTL_MSG_STATUS "FGCTL_STATUS"

/* A session id is 1..63 characters of [A-Za-z0-9_.-]. 1 if s is one. */
int fgctl_msg_session_ok(const char *s);

#ifdef __cplusplus
}
#endif

#endif /* FGCTL_MSG_H */
