/*
 * hal.h: the hardware abstraction layer the control loop runs against.
 *
 * The loop knows a robot only through this header: what the robot is
 * (hal_robot_desc), what it senses in one control period (hal_frame), and
 * what it is told to do (hal_cmd). A backend (the in-process simulator
 * host/simulator/sim_hal.c, the LCM client hal/sim, the serial Pioneer
 * hal/p2os, the CAN Labmate hal/labmate) implements hal_ops; the loop holds
 * a hal_t = {ops, ctx} and calls the hal_* wrappers below. This is the
 * ArduPilot AP_HAL / Zephyr driver-API pattern: one table of function
 * pointers per backend, one opaque context per instance.
 *
 * Host-side C11; doubles throughout. Units are SI everywhere in this header:
 *   lengths and positions in metres, angles in radians (counter-clockwise
 *   positive; on the robot 0 = straight ahead, +pi/2 = to the left), times
 *   in seconds, speeds in m/s and rad/s, accelerations in m/s^2.
 * The robot frame: x forward, y to the left, origin at the centre of
 * rotation (the middle of the drive axle). The world frame: x east, y
 * north; a pose's theta is the heading of the robot's x axis.
 *
 * Beside it: hal/hal_robot.h, the robots' descriptions (the Pioneer 2DX,
 * the Labmate); hal/hal_nav.h, the bridge to the firmware controller
 * (firmware/nav/nav.h: Q15.16 fixed point with degrees), the only place
 * the two meet. This header includes neither; firmware never includes hal.
 */
#ifndef HAL_H
#define HAL_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Capacities. HAL_MAX_SENSORS bounds the entries of a description (sonars,
 * IR, bumpers and lasers together); HAL_MAX_SCAN bounds the laser beams of
 * one frame (all lasers of the robot together). */
#define HAL_MAX_SENSORS 64
#define HAL_MAX_SCAN 722 /* two 361-beam (half-degree) scanners */
#define HAL_MAX_FOOTPRINT 8 /* vertices of the footprint polygon */
#define HAL_NAME_MAX 32

/* A range reading with nothing in sight: no echo (specular loss, nothing
 * within range), or a disabled sensor. It is +infinity, so "r < limit" is
 * false for it and min() over readings ignores it. Test with hal_no_echo(),
 * which also treats NaN as no echo. */
#define HAL_NO_ECHO ((double)INFINITY)

static inline int hal_no_echo(double r)
{
    return !(r < HAL_NO_ECHO);
}

typedef enum {
    HAL_SONAR = 0,  /* ultrasonic range finder: a cone, specular surfaces */
    HAL_IR = 1,     /* infra-red proximity: short range, narrow beam */
    HAL_LASER = 2,  /* laser scanner: n_beams rays over a field of view */
    HAL_BUMPER = 3, /* tactile: a bit in hal_frame.bumpers */
    HAL_N_KINDS = 4,
} hal_sensor_kind;

/* One sensor on the robot. */
typedef struct {
    hal_sensor_kind kind;
    double x, y;        /* m, position on the robot */
    double heading;     /* rad, the beam's axis relative to the robot's x axis */
    double range_min;   /* m, nearer echoes read as range_min (0 for bumpers) */
    double range_max;   /* m, nothing beyond it is seen */
    double beam;        /* rad, full width: the sonar/IR cone, the laser's field
                           of view, the arc of contact directions a bumper covers */
    uint16_t n_beams;   /* laser: beams spread evenly over beam; others: 1 */
} hal_sensor_desc;

/* What a robot is. Indices into sensor[] are the indices of
 * hal_frame.range[]; bumper b (the b-th HAL_BUMPER entry in sensor[]) is bit
 * b of hal_frame.bumpers; the laser beams of all HAL_LASER entries, in
 * description order, are hal_frame.scan[]. */
typedef struct {
    char name[HAL_NAME_MAX];   /* the instance ("r1"), or the model's name */
    char model[HAL_NAME_MAX];  /* "pioneer2dx", "labmate", ... */
    uint8_t n_sensors;
    hal_sensor_desc sensor[HAL_MAX_SENSORS];
    double wheel_base;    /* m, between the drive wheels' contact points */
    double wheel_radius;  /* m, 0 when unknown (not needed by the controller) */
    double v_max;         /* m/s, the hardware's |linear speed| limit */
    double w_max;         /* rad/s, the hardware's |angular speed| limit */
    double wheel_max;     /* m/s, |wheel speed| limit */
    double accel_max;     /* m/s^2, |wheel acceleration| limit */
    double v_safe;        /* m/s, the default limit for the controller (<= v_max) */
    double w_safe;        /* rad/s, the default limit for the controller (<= w_max) */
    double radius;        /* m, circumscribed: no part of the body is farther
                             from the centre of rotation */
    uint8_t n_footprint;  /* 0: the body is the circle of radius above */
    double footprint[HAL_MAX_FOOTPRINT][2]; /* convex, counter-clockwise, robot frame */
    /* The clearance guard's margins (firmware/nav/nav.h, nav_guard_def_t);
     * 0 takes the default in brackets: */
    double guard_side;     /* m kept free beside the body (0.05) */
    double guard_stop_gap; /* m left ahead when the guard stops the robot (0.2) */
    double guard_backoff;  /* m: a reading in front nearer than this backs the
                              robot off (the sonars' range_min + 0.02) */
} hal_robot_desc;

/* Where a frame's pose comes from. */
typedef enum {
    HAL_POSE_NONE = 0,     /* no pose: x, y, theta are 0, covariance 0 */
    HAL_POSE_GLOBAL = 1,   /* an external absolute fix (GPS-like, overhead
                              camera, the simulator's truth plus noise) */
    HAL_POSE_ODOMETRY = 2, /* dead reckoning from the wheels: it drifts */
} hal_pose_source;

/* One control period's readings. */
typedef struct {
    double t;            /* s, the backend's clock (hal_now) at the readings */
    uint32_t seq;        /* frame counter: +1 per frame, wraps; a gap is a lost frame */
    uint8_t n_ranges;    /* == the description's n_sensors */
    double range[HAL_MAX_SENSORS]; /* m per sensor, or HAL_NO_ECHO; a laser's
                                      entry is its nearest beam, a bumper's
                                      is HAL_NO_ECHO */
    uint16_t n_scan;     /* laser beams in scan[] */
    double scan[HAL_MAX_SCAN];     /* m or HAL_NO_ECHO, beam 0 at heading - beam/2 */
    uint32_t bumpers;    /* bit b: bumper b touches something */
    hal_pose_source pose_source;
    double x, y;         /* m, pose estimate in the world frame */
    double theta;        /* rad, in (-pi, pi] */
    double pose_cov[3][3]; /* covariance of (x, y, theta): m^2, m*rad, rad^2 */
} hal_frame;

/* A motion command: the robot's linear and angular speed. The backend
 * clamps it to the hardware limits; the controller applies its own first. */
typedef struct {
    double v; /* m/s, forward positive */
    double w; /* rad/s, counter-clockwise (turning left) positive */
} hal_cmd;

/* Return codes of the backend calls. */
typedef enum {
    HAL_OK = 0,
    HAL_TIMEOUT = 1,      /* read: no frame within the timeout */
    HAL_ERR_IO = -1,      /* the link failed: see hal_error */
    HAL_ERR_ARG = -2,     /* a bad argument (NULL, out of range) */
    HAL_ERR_STATE = -3,   /* not open, or already closed */
    HAL_ERR_UNSUPPORTED = -4,
} hal_status;

/*
 * A backend. Every call gets the instance's ctx. Threading: one thread uses
 * an instance; backends need no locks. The contract of each call:
 *
 *   open        connect / start (the backend's constructor already parsed its
 *               arguments and allocated ctx). HAL_OK or an error.
 *   close       stop the robot, disconnect, free ctx. Safe after a failed
 *               open and on a NULL-ops handle; the handle is dead afterwards.
 *   describe    fill *out with what the robot is. Valid after open.
 *   read        wait up to timeout seconds (0: poll; < 0: forever) for the
 *               next frame, newer than the last one returned; HAL_OK with
 *               *out filled, HAL_TIMEOUT, or an error.
 *   write       send a command; it stays in force until the next write or
 *               stop. Backends with a watchdog stop the robot when commands
 *               cease for longer than the watchdog period.
 *   stop        command zero speed now (the drive's acceleration limit still
 *               applies). Must work in error paths: after failed reads or
 *               writes, before describe, repeatedly.
 *   now         the backend's clock in seconds (monotonic; the simulator's
 *               is simulated time). hal_frame.t is on this clock.
 *   sleep_until wait until now() >= t (returns at once when already past).
 *   error       a description of the last failure (never NULL, "" if none).
 */
typedef struct hal_ops {
    const char *name; /* "sim-inproc", "sim", "p2os", "labmate" */
    int (*open)(void *ctx);
    void (*close)(void *ctx);
    int (*describe)(void *ctx, hal_robot_desc *out);
    int (*read)(void *ctx, hal_frame *out, double timeout);
    int (*write)(void *ctx, const hal_cmd *cmd);
    int (*stop)(void *ctx);
    double (*now)(void *ctx);
    int (*sleep_until)(void *ctx, double t);
    const char *(*error)(void *ctx);
} hal_ops;

/* A backend instance. A backend's constructor (hal_sim_inproc_init, ...)
 * fills it; after hal_close both fields are NULL. */
typedef struct {
    const hal_ops *ops;
    void *ctx;
} hal_t;

static inline int hal_open(hal_t *h)
{
    return (h && h->ops) ? h->ops->open(h->ctx) : HAL_ERR_ARG;
}
static inline void hal_close(hal_t *h)
{
    if (h && h->ops) {
        h->ops->close(h->ctx);
    }
    if (h) {
        h->ops = NULL;
        h->ctx = NULL;
    }
}
static inline int hal_describe(hal_t *h, hal_robot_desc *out)
{
    return (h && h->ops && out) ? h->ops->describe(h->ctx, out) : HAL_ERR_ARG;
}
static inline int hal_read(hal_t *h, hal_frame *out, double timeout)
{
    return (h && h->ops && out) ? h->ops->read(h->ctx, out, timeout) : HAL_ERR_ARG;
}
static inline int hal_write(hal_t *h, const hal_cmd *cmd)
{
    return (h && h->ops && cmd) ? h->ops->write(h->ctx, cmd) : HAL_ERR_ARG;
}
static inline int hal_stop(hal_t *h)
{
    return (h && h->ops) ? h->ops->stop(h->ctx) : HAL_ERR_ARG;
}
static inline double hal_now(hal_t *h)
{
    return (h && h->ops) ? h->ops->now(h->ctx) : 0.0;
}
static inline int hal_sleep_until(hal_t *h, double t)
{
    return (h && h->ops) ? h->ops->sleep_until(h->ctx, t) : HAL_ERR_ARG;
}
static inline const char *hal_error(hal_t *h)
{
    return (h && h->ops) ? h->ops->error(h->ctx) : "no backend";
}

/* ---- descriptions and frames (hal/hal_robot.c) ---- */

const char *hal_sensor_kind_name(hal_sensor_kind k); /* "sonar", "ir", ... */
/* How many of the description's sensors are of kind k. */
int hal_count_kind(const hal_robot_desc *d, hal_sensor_kind k);
/* The description is usable: counts within capacity, ranges and speeds
 * positive, footprint convex and counter-clockwise. HAL_OK or HAL_ERR_ARG
 * with a reason in why (may be NULL). */
int hal_robot_check(const hal_robot_desc *d, char *why, size_t why_len);
/* An angle in (-pi, pi] (0 for one that is not finite). */
double hal_norm_angle(double a);
/* Set every reading of f to "nothing": ranges and scan HAL_NO_ECHO, no
 * bumpers, no pose; n_ranges and n_scan from the description. */
void hal_frame_clear(hal_frame *f, const hal_robot_desc *d);

#ifdef __cplusplus
}
#endif

#endif /* HAL_H */
