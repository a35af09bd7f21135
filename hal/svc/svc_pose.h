/*
 * svc_pose.h: an external pose for any backend (fgctl --pose-lcm CHANNEL,
 * the paper's overhead camera): fgctl.frame_t messages on CHANNEL of which
 * only the pose is used (pose_source, x, y, theta, pose_cov); a localiser
 * publishes them with n_ranges = n_scan = 0 (decoded through
 * lcm/fgctl_wire.h). Between fixes the pose is carried on by the odometry
 * (svc_pose_carry).
 */
#ifndef SVC_POSE_H
#define SVC_POSE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct _lcm_t lcm_t; /* as <lcm/lcm.h> has it */

typedef struct svc_pose_in svc_pose_in;

typedef struct {
    double x, y, theta;   /* m, m, rad: world frame */
    double cov[3][3];
    double t_rx;          /* hio_now() when it arrived */
    uint64_t n;           /* fixes received so far */
} svc_pose_fix;

/* Listen on channel over a new lcm_t (url NULL: LCM's default), or over one
 * the caller owns (tests: memq://). NULL with err. */
svc_pose_in *svc_pose_open(const char *url, const char *channel, char *err, size_t errlen);
svc_pose_in *svc_pose_open_shared(lcm_t *lcm, const char *channel, char *err, size_t errlen);
/* Take the messages waiting (never blocks). Returns how many were fixes. */
int svc_pose_poll(svc_pose_in *p);
/* The newest fix: 1 with *out, 0 when none has come. */
int svc_pose_latest(const svc_pose_in *p, svc_pose_fix *out);
void svc_pose_close(svc_pose_in *p);

/* The pose now from a fix and the odometry: `fix` is where the robot was
 * (world frame) when the odometry read `odo_fix`; it has since moved to
 * `odo_now` (odometry frame). Each pose is {x, y, theta}. */
void svc_pose_carry(const double fix[3], const double odo_fix[3], const double odo_now[3],
                     double out[3]);

#ifdef __cplusplus
}
#endif

#endif /* SVC_POSE_H */
