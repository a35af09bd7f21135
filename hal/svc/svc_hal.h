/*
 * svc_hal.h: the robot-agnostic services of a run, as a backend that wraps
 * any other (p2os, labmate, sim): --log FILE records every frame read and
 * every command written (and every stop) as an LCM log (svc_log.h), closed
 * into place at close; --pose-lcm CHANNEL gives frames the pose of an
 * external localiser (HAL_POSE_GLOBAL, svc_pose.h), carried on by the
 * odometry between fixes, the fix's covariance plus what the odometry
 * added since; until the first fix read returns HAL_TIMEOUT ("waiting for
 * the first pose"). Everything else passes through to the wrapped backend.
 *
 *   hal_t h;  hal_p2os_init(&h, ...);
 *   svc_opts o = svc_default_opts();  o.log_path = "run.lcmlog";  o.session = "p2os";
 *   if (svc_wrap(&h, &o, err, sizeof err) != 0) ...   // h now the wrapper
 *   hal_open(&h); ... hal_close(&h);                  // closes the log and the inner one
 */
#ifndef SVC_HAL_H
#define SVC_HAL_H

#include <stddef.h>

#include "hal/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    const char *session;   /* the backend's name: the log's session, messages */
    const char *log_path;  /* --log FILE, or NULL */
    const char *pose_lcm;  /* --pose-lcm CHANNEL, or NULL */
    const char *lcm_url;   /* the LCM provider for the pose (NULL: LCM's default) */
    int have_goal;         /* goal_x, goal_y are known (else svc_set_goal later) */
    double goal_x, goal_y; /* the goal, for the log's description and commands */
    int quiet;             /* no "N events logged" line */
    int *output_failed;    /* set to 1 when the log could not be written at close */
} svc_opts;

svc_opts svc_default_opts(void);

/* Wrap *h (made, not yet open) in the services o asks for; with neither a
 * log nor a pose, *h is left as it is. 0; or -1 with err for a pose
 * channel that cannot be listened to, or SVC_ERR_OUTPUT when the log
 * cannot be created (*h is then closed either way). */
#define SVC_ERR_OUTPUT (-3)
int svc_wrap(hal_t *h, const svc_opts *o, char *err, size_t errlen);

/* The goal, when it is known only once open (the simulator's world gives
 * it): the log's description, written at the first frame, and its
 * commands carry it. HAL_OK, or HAL_ERR_ARG when h is not svc_wrap's. */
int svc_set_goal(hal_t *h, double goal_x, double goal_y);

/* Put an encoded message of the run (the controller's state, kind
 * "STATE") into the --log: 1 when there is one and it was written, 0
 * otherwise. */
int svc_record(hal_t *h, const char *kind, const void *buf, int len);

#ifdef __cplusplus
}
#endif

#endif /* SVC_HAL_H */
