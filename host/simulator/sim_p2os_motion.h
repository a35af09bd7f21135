/*
 * sim_p2os_motion.h: the motion controller of an emulated P2OS robot
 * (docs/p2os.md, "Motion"): what the firmware does with the motion
 * commands, independent of the link and of the clock.
 *
 * Two axes, each in a velocity or a position mode, each mode overriding
 * the other on its axis, as in P2OS:
 *   translation  VEL (velocity) | MOVE (a distance along the heading)
 *   rotation     RVEL, ROTATE (velocity) | HEAD, DHEAD, DCHEAD (a heading)
 *   both         VEL2 (wheel velocities), STOP, E_STOP (velocity 0)
 * Limits: SETV / SETRV (the speed of the position modes and the ceiling of
 * every mode), SETA / SETRA (acceleration, + ; deceleration, -), each
 * capped by the robot's description (v_max, w_max, accel_max).
 * With the motors disabled the firmware discards motion commands, and
 * ENABLE starts at rest, whatever came before.
 *
 *   sim_p2os_motion m;
 *   sim_p2os_motion_init(&m, desc, pose);            // at OPEN
 *   sim_p2os_motion_command(&m, P2OS_MOVE, 1, 500, pose, 20.0);
 *   every step: sim_p2os_motion_observe(&m, pose);  // the pose after sim_step
 *               sim_p2os_motion_output(&m, pose, dt, &cmd); sim_set_cmd(...)
 *
 * Poses are in the robot's counters' frame (m, m, rad); dt is seconds.
 */
#ifndef SIM_P2OS_MOTION_H
#define SIM_P2OS_MOTION_H

#include <stdint.h>

#include "hal/hal.h"
#include "host/simulator/sim.h"

enum { P2M_VEL = 0, P2M_POS = 1 };

/* What sim_p2os_motion_command did with a command. */
enum {
    P2M_TAKEN = 0,    /* a motion command, in force */
    P2M_DISABLED = 1, /* a motion command discarded: the motors are off */
    P2M_NOT_MINE = 2, /* not a motion command (or no argument where one is needed) */
};

typedef struct {
    /* the robot's own limits (the description) */
    double lim_v, lim_w, lim_acc, lim_racc, wheel_base;
    int enabled;
    int trans, rot;         /* P2M_VEL or P2M_POS per axis */
    double v, w;            /* velocity modes' setpoints: m/s, rad/s */
    double dist, gone;      /* MOVE: m to go (signed), m gone so far along the heading */
    double head;            /* HEAD: rad in the counters' frame */
    double vmax, wmax;      /* SETV, SETRV */
    double acc, dec;        /* SETA: m/s^2 */
    double racc, rdec;      /* SETRA: rad/s^2 */
    double v_out, w_out;    /* what was commanded last */
    double v_wheels, w_wheels; /* where the wheels' ramp has brought them: m/s, rad/s */
    sim_pose last;          /* the pose observed last */
} sim_p2os_motion;

/* At OPEN: disabled, at rest, the limits those of the description. */
void sim_p2os_motion_init(sim_p2os_motion *m, const hal_robot_desc *d, sim_pose at);

/* A command (number cmd, has: it carries an integer arg) at pose now;
 * vel2_div: mm/s per VEL2 count. P2M_TAKEN, P2M_DISABLED or P2M_NOT_MINE. */
int sim_p2os_motion_command(sim_p2os_motion *m, uint8_t cmd, int has, int32_t arg, sim_pose now,
                            double vel2_div);

/* Motors on (1) or off (0): at rest either way. */
void sim_p2os_motion_enable(sim_p2os_motion *m, int on);
/* Both axes to velocity 0 (the watchdog, a lost link). */
void sim_p2os_motion_halt(sim_p2os_motion *m);
/* The pose the travel is measured from jumps (SETO): no travel counted. */
void sim_p2os_motion_reanchor(sim_p2os_motion *m, sim_pose at);

/* Take the pose after a step: MOVE counts the distance gone along the heading. */
void sim_p2os_motion_observe(sim_p2os_motion *m, sim_pose now);
/* The command for the next dt seconds (dt 0: a command has just come; the
 * setpoints change at once, the acceleration ramps wait for the step). */
void sim_p2os_motion_output(sim_p2os_motion *m, sim_pose now, double dt, hal_cmd *out);

/* A position mode is still short of its target on some axis. */
int sim_p2os_motion_busy(const sim_p2os_motion *m, sim_pose now);

#endif /* SIM_P2OS_MOTION_H */
