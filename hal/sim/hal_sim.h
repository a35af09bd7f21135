/*
 * hal_sim.h: the LCM robot client: a hal_t for one robot of a simulation
 * that `./sim serve` runs, possibly in another process (the paper's robot
 * client, section 4). Protocol: docs/protocol-lcm.md.
 *
 *   hal_t h;
 *   hal_simlcm_init(&h, "udpm://239.255.76.67:7667?ttl=0", "r1", NULL);
 *   if (hal_open(&h) != HAL_OK) { puts(hal_error(&h)); ... }
 *   hal_simlcm_goal(&h, &gx, &gy);            // the goal the server announced
 *   ctl_run(&h, ...);  hal_close(&h);
 *
 * The calls (hal.h's contract, with what is particular to this backend):
 *   open        subscribes to FGCTL_DESC_<robot>, FGCTL_FRAME_<robot> and
 *               FGCTL_WORLD, sends hello_t every 0.25 s and waits for the
 *               robot's description (default 5 s; hal_simlcm_set_timeouts).
 *               With session NULL the client takes the session of the first
 *               server that describes its robot and keeps it. Errors:
 *               HAL_ERR_IO "no simulator answered on <url> within N s — is
 *               `./sim serve` running with the same --lcm?", HAL_ERR_ARG
 *               when the world has no such robot, HAL_ERR_IO when another
 *               client drives the robot for the whole wait.
 *   read        waits (lcm_handle_timeout) for a frame newer than the last
 *               one returned; frames that arrived meanwhile are skipped (a
 *               seq gap). Frames of another session, stale or repeated ones
 *               are ignored. HAL_ERR_IO when the server has said nothing
 *               for dead_after seconds (default 3) or ended the run.
 *   write       publishes cmd_t on FGCTL_CMD_<robot> carrying the seq of the
 *               last frame returned (the frame it answers). Non-finite
 *               speeds: HAL_ERR_ARG. The server clamps to the robot's limits.
 *   stop        publishes a zero command with FLAG_STOP (a no-op before
 *               open). In lockstep mode only a frame's first answer moves
 *               the robot (docs/protocol-lcm.md): a stop after the answer
 *               has no effect until the next frame, which the client answers.
 *   now         the simulated time of the last frame returned (before the
 *               first frame: the description's); it advances only in read.
 *   sleep_until returns HAL_OK at once: the simulation's clock moves with
 *               the frames, so the wait is read's.
 *   close       stop + FLAG_BYE (the server releases the robot), then frees.
 * One thread uses an instance. The client re-sends its answer, with a new
 * seq, when a lockstep server repeats a frame it has answered (a lost
 * packet), so the server never waits on a lost command.
 */
#ifndef HAL_SIM_H
#define HAL_SIM_H

#include "hal/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct _lcm_t lcm_t; /* as <lcm/lcm.h> has it */

/* Make *h a client for robot_name of the simulation reachable at lcm_url
 * (NULL: LCM's default, $LCM_DEFAULT_URL or udpm with TTL 0). session NULL
 * or "": take the server's. Not yet open: hal_open next.
 * HAL_OK, HAL_ERR_ARG (bad name or session), HAL_ERR_IO (out of memory). */
int hal_simlcm_init(hal_t *h, const char *lcm_url, const char *robot_name, const char *session);

/* The same over an lcm_t the caller owns (tests: memq:// shared with an
 * in-process server); close leaves it alone. */
int hal_simlcm_init_shared(hal_t *h, lcm_t *lcm, const char *robot_name, const char *session);

/* The robot's goal as the server announced it (the world file's, or the
 * one set with hal_simlcm_set_goal). Valid after open: HAL_OK, or
 * HAL_ERR_STATE before. */
int hal_simlcm_goal(hal_t *h, double *gx, double *gy);

/* Tell the server the client drives to (gx, gy) instead of the world's
 * goal (it is sent with every command; the server's status and
 * --quit-when-done then use it). Before or after open. */
int hal_simlcm_set_goal(hal_t *h, double gx, double gy);

/* Seconds open waits for a description (> 0, default 5) and read waits on
 * a silent server before HAL_ERR_IO (> 0, default 3). */
int hal_simlcm_set_timeouts(hal_t *h, double open_timeout, double dead_after);

/* After open: the session in use, and 1 when the server runs in lockstep. */
const char *hal_simlcm_session(hal_t *h);
int hal_simlcm_lockstep(hal_t *h);

extern const hal_ops hal_simlcm_ops;

#ifdef __cplusplus
}
#endif

#endif /* HAL_SIM_H */
