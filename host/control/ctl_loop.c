/* ctl_loop.c: read -> nav_step -> write at a fixed rate, against any HAL. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "host/control/ctl.h"
#include "hal/hal_nav.h"

ctl_opts_t ctl_default_opts(void)
{
    ctl_opts_t o;
    memset(&o, 0, sizeof o);
    o.rate_hz = 10.0;
    o.link_timeout = 0.5;
    o.giveup_after = 5.0;
    o.progress = stderr;
    return o;
}

const char *ctl_result_str(ctl_result_t r)
{
    switch (r) {
    case CTL_AT_GOAL: return "reached the goal";
    case CTL_INTERRUPTED: return "interrupted";
    case CTL_TIMED_OUT: return "time limit reached";
    case CTL_LINK_LOST: return "robot link lost";
    case CTL_BAD_ROBOT: return "robot does not fit the controller";
    }
    return "unknown";
}

static ctl_result_t ctl_finish(hal_t *hal, ctl_report_t *rep, ctl_result_t r, double t0)
{
    /* Whatever happened, the last word to the robot is "stop". */
    (void)hal_stop(hal);
    rep->result = r;
    rep->elapsed = hal_now(hal) - t0;
    return r;
}

/* One progress line, over the last one (\r). */
static void ctl_progress(const ctl_opts_t *opts, const hal_frame *frame, const nav_command_t *cmd,
                         double v, double elapsed)
{
    /* From the pose, not cmd->goal_dist: a step that a bumper cut
     * short never measured the goal (it would read 0 at start). */
    double goal_m = hypot(opts->goal_x - frame->x, opts->goal_y - frame->y);
    char status[64];
    fprintf(opts->progress,
            "\rt %6.1f s  pose (%6.2f, %6.2f, %4.0f deg)  goal %5.2f m  base %s  v %4.2f  w %5.1f  %-40s",
            elapsed, frame->x, frame->y, frame->theta * 180.0 / M_PI,
            goal_m, cmd->base == NAV_BG ? "BG" : cmd->base == NAV_BL ? "BL" : "BR",
            v, (double)cmd->w_deg / 65536.0, ctl_status_str(cmd, status, sizeof status));
    fflush(opts->progress);
}

/* The robot's description and a controller aimed at the goal; 0 (the
 * robot stopped, rep filled in) when either cannot be had. */
static int ctl_start(hal_t *hal, const nav_def_t *def, const ctl_opts_t *opts, nav_ctrl_t *ctrl,
                     hal_robot_desc *robot, ctl_report_t *rep)
{
    if (hal_describe(hal, robot) != HAL_OK) {
        snprintf(rep->error, sizeof rep->error, "describe: %s", hal_error(hal));
        (void)ctl_finish(hal, rep, CTL_LINK_LOST, hal_now(hal));
        return 0;
    }
    nav_status_code_t ns = nav_init(ctrl, def);
    if (ns != NAV_OK) {
        snprintf(rep->error, sizeof rep->error, "controller: %s", nav_status_code_str(ns));
        (void)ctl_finish(hal, rep, CTL_BAD_ROBOT, hal_now(hal));
        return 0;
    }
    nav_set_goal(ctrl, hal_to_q16(opts->goal_x), hal_to_q16(opts->goal_y));
    return 1;
}

ctl_result_t ctl_run(hal_t *hal, const nav_def_t *def, const ctl_opts_t *opts, ctl_report_t *rep)
{
    memset(rep, 0, sizeof *rep);
    nav_ctrl_t ctrl_storage;
    nav_ctrl_t *ctrl = &ctrl_storage;
    hal_robot_desc robot;
    if (!ctl_start(hal, def, opts, ctrl, &robot, rep)) {
        return rep->result;
    }

    const double period = 1.0 / (opts->rate_hz > 0 ? opts->rate_hz : 10.0);
    const double t0 = hal_now(hal);
    double next = t0;
    double last_frame = t0;
    double frame_due = NAN; /* a period after the last frame came */
    int quiet_link = 0;
    double px = NAN, py = NAN;
    double last_progress = t0;
    hal_frame frame;
    nav_sensors_t sensors;
    nav_command_t cmd;

    for (;;) {
        if (opts->stop_flag != NULL && *opts->stop_flag) {
            return ctl_finish(hal, rep, CTL_INTERRUPTED, t0);
        }
        const double asked = hal_now(hal);
        int rc = hal_read(hal, &frame, opts->link_timeout);
        double now = hal_now(hal);
        if (rc == HAL_TIMEOUT) {
            /* No news from the robot: stop moving it, keep listening. */
            if (!quiet_link) {
                quiet_link = 1;
                rep->link_gaps++;
                (void)hal_stop(hal);
            }
            if (now - last_frame >= opts->giveup_after) {
                snprintf(rep->error, sizeof rep->error, "no frame for %.1f s: %s",
                         now - last_frame, hal_error(hal));
                return ctl_finish(hal, rep, CTL_LINK_LOST, t0);
            }
            continue;
        }
        if (rc != HAL_OK) {
            snprintf(rep->error, sizeof rep->error, "read: %s", hal_error(hal));
            return ctl_finish(hal, rep, CTL_LINK_LOST, t0);
        }
        /* The step starts when it asks for its frame, or when that frame was
         * due if that is later: a loop that waits for the robot's readings
         * (P2OS sends a SIP every 100 ms) may ask early, and the wait for a
         * frame not yet due is the robot's pace, not lateness. The first
         * frame, and the one that ends a link gap (counted as the gap),
         * were not due at any time: the step starts when they come. */
        const double began = (isnan(frame_due) || quiet_link) ? now : fmax(asked, frame_due);
        frame_due = now + period;
        quiet_link = 0;
        last_frame = now;
        if (hal_frame_to_nav(&frame, &robot, &sensors) != HAL_OK) {
            snprintf(rep->error, sizeof rep->error, "frame %u does not match robot %s", frame.seq,
                     robot.name);
            return ctl_finish(hal, rep, CTL_BAD_ROBOT, t0);
        }
        if (!isnan(px)) {
            rep->path_m += hypot(frame.x - px, frame.y - py);
        }
        px = frame.x;
        py = frame.y;

        nav_step(ctrl, &sensors, &cmd);
        rep->steps++;
        if (cmd.status == NAV_BUMPED) {
            rep->bumps++;
        }
        hal_cmd out = {(double)cmd.v / 65536.0, (double)cmd.w_deg / 65536.0 * M_PI / 180.0};
        if (hal_write(hal, &out) != HAL_OK) {
            snprintf(rep->error, sizeof rep->error, "write: %s", hal_error(hal));
            return ctl_finish(hal, rep, CTL_LINK_LOST, t0);
        }
        if (opts->on_step != NULL) {
            opts->on_step(opts->user, &frame, &cmd);
        }
        if (opts->on_control != NULL) {
            opts->on_control(opts->user, &frame, ctrl, &cmd);
        }
        /* A deadline miss: the step's own wait and work took longer than
         * the period, so the robot went a period without a fresh command. */
        if (hal_now(hal) - began > period) {
            rep->overruns++;
        }
        if (cmd.status == NAV_AT_GOAL) {
            return ctl_finish(hal, rep, CTL_AT_GOAL, t0);
        }
        if (!opts->quiet && opts->progress != NULL && now - last_progress >= 1.0) {
            last_progress = now;
            ctl_progress(opts, &frame, &cmd, out.v, now - t0);
        }
        if (opts->time_limit > 0 && now - t0 >= opts->time_limit) {
            return ctl_finish(hal, rep, CTL_TIMED_OUT, t0);
        }
        next += period;
        if (hal_now(hal) > next) {
            /* Behind the schedule (a late frame, a long step, a gap): start
             * the next step now rather than bunching steps to catch up. Not
             * an overrun in itself: a loop that waits for each frame slips
             * phase against its own clock whenever a frame is a little
             * late. */
            next = hal_now(hal);
        } else {
            (void)hal_sleep_until(hal, next);
        }
    }
}

const char *ctl_status_str(const nav_command_t *cmd, char *buf, size_t len)
{
    if (cmd->guard == NAV_GUARD_TURNING) {
        snprintf(buf, len, "guard: turning %s on the spot to get out",
                 cmd->w_deg > 0 ? "left" : "right");
    } else if (cmd->searching > 0) {
        snprintf(buf, len, "stuck: searching the other side (%u)", (unsigned)cmd->searching);
    } else if (cmd->escaping) {
        snprintf(buf, len, "escaping: held by the guard");
    } else if (cmd->guard == NAV_GUARD_BACKOFF) {
        snprintf(buf, len, "guard: backing off");
    } else if (cmd->turn_held != 0) {
        snprintf(buf, len, "guard: turn %s held", cmd->turn_held == 1 ? "left" : "right");
    } else if (cmd->guard == NAV_GUARD_LIMITED) {
        snprintf(buf, len, "guard: slowed to %.2f m/s", (double)cmd->v_limit / 65536.0);
    } else {
        snprintf(buf, len, "free");
    }
    return buf;
}
