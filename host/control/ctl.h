/*
 * ctl.h: the control loop that every program shares: fgctl on a robot,
 * the trainer's evaluations in the simulator. It configures the firmware
 * controller for a robot (from its HAL description and a rule file), then
 * runs read -> nav_step -> write at a fixed rate against any hal_t.
 */
#ifndef CTL_H
#define CTL_H

#include <signal.h>
#include <stdint.h>
#include <stdio.h>

#include "firmware/nav/nav.h"
#include "hal/hal.h"
#include "host/rules/rb.h"
#include "hal/hal_nav.h"

/* The controller's rule bases: engines either from a rule file (with
 * their names, so they can be checked) or the compiled-in defaults. */
typedef struct {
    const fz_engine_t *base[NAV_N_BASES];
    const rb_file_t *file; /* NULL for the compiled-in tables */
} ctl_rules_t;

/* The compiled-in default controller (nav_default_BG/BL/BR). */
ctl_rules_t ctl_rules_default(void);

/* Take BG, BL and BR from a file and check their shape: input 0 named
 * Heading, then one input per sensor group, all with one Distance range;
 * outputs LinVel and RotVel. 0, or -1 with err ("name: what, expected"). */
int ctl_rules_from_file(const rb_file_t *f, const char *name, ctl_rules_t *out, char *err,
                        size_t errlen);

/* A controller for this robot: groups by the default sectors, the robot's
 * wheel base and limits (its safe speeds), the rules' Distance range as
 * l_max. 0, or -1 with err. */
/* The sectors of the controller's groups: left, front, right. */
extern const hal_sector ctl_sectors[HAL_N_DEFAULT_GROUPS];

int ctl_nav_def(const hal_robot_desc *robot, const ctl_rules_t *rules, nav_def_t *out, char *err,
                size_t errlen);

/* An on|off option's value (ctl_rules.c): 0 with *off set, or -1 after
 * "PROG: --OPT 'ARG': expected on or off" on stderr. */
int ctl_parse_on_off(const char *prog, const char *opt, const char *arg, int *off);

/* The clearance guard for this robot (ctl_guard.c), on: its body and
 * margins, and the (at most NAV_GUARD_MAX_BEAMS) sonar and IR beams nearest
 * ahead. ctl_nav_def puts it in; set .enabled = 0 for the paper's controller. */
nav_guard_def_t ctl_guard_def(const hal_robot_desc *robot);

/* What a control step did, in words, for a progress line (ctl_loop.c): "turning
 * left/right on the spot to get out" when the guard turns the robot out of
 * where it held it (NAV_GUARD_TURNING), "searching the
 * other side (N)" when stuck (cmd->searching), "escaping" when following a
 * wall because the guard held it, else what the guard did ("backing off",
 * "turn held", "slowed to V m/s"), else "free"; written into buf. */
const char *ctl_status_str(const nav_command_t *cmd, char *buf, size_t len);

typedef struct {
    double goal_x, goal_y;   /* m, world frame */
    double rate_hz;          /* control rate (10) */
    double link_timeout;     /* s without a frame before motion stops (0.5) */
    double giveup_after;     /* s without a frame before the run fails (5) */
    double time_limit;       /* s of backend time before the run fails (0: none) */
    int quiet;               /* no progress lines */
    FILE *progress;          /* where progress lines go (stderr) */
    volatile sig_atomic_t *stop_flag; /* set by a signal handler: stop cleanly */
    /* Called after each step (may be NULL), e.g. to log or to record a path. */
    void (*on_step)(void *user, const hal_frame *f, const nav_command_t *cmd);
    /* Called after each step with the controller too (may be NULL): to
     * show its state (host/control/ctl_state.h). */
    void (*on_control)(void *user, const hal_frame *f, const nav_ctrl_t *ctrl,
                       const nav_command_t *cmd);
    void *user;
} ctl_opts_t;

ctl_opts_t ctl_default_opts(void);

typedef enum {
    CTL_AT_GOAL = 0,    /* reached the goal; the robot is stopped */
    CTL_INTERRUPTED,    /* stop_flag was set; the robot is stopped */
    CTL_TIMED_OUT,      /* time_limit passed */
    CTL_LINK_LOST,      /* no frames for giveup_after, or a read/write error */
    CTL_BAD_ROBOT,      /* the robot's frames do not fit the controller */
} ctl_result_t;

typedef struct {
    ctl_result_t result;
    uint64_t steps;
    uint64_t overruns;      /* steps that took longer than the period, from
                               when they asked for their frame (or when it
                               was due, a period after the last, if later;
                               the first frame and the one that ends a link
                               gap: when it came) to the command written */
    uint64_t bumps;         /* steps with a bumper pressed */
    uint64_t link_gaps;     /* times the link went quiet past link_timeout */
    double elapsed;         /* s of backend time */
    double path_m;          /* distance travelled by the pose estimate */
    char error[256];
} ctl_report_t;

/* Run the controller until the goal, a stop, a time limit or a failure.
 * The robot is stopped on every way out. */
ctl_result_t ctl_run(hal_t *hal, const nav_def_t *def, const ctl_opts_t *opts, ctl_report_t *rep);

const char *ctl_result_str(ctl_result_t r);

#endif /* CTL_H */
