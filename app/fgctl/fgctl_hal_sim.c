/* fgctl_hal_sim.c: fgctl --hal sim [SESSION] --robot NAME [--lcm URL]: the
 * controller as a robot client of `./sim serve` over LCM (hal/sim,
 * docs/protocol-lcm.md). fgctl_drive.c does the rest.
 *
 *   fgctl --hal sim --robot r1 --lcm 'udpm://239.255.76.67:7667?ttl=0'
 *   fgctl --hal sim e2e-7 --robot r2 --goal 3,4     (join session e2e-7 only)
 *
 * The robot's description and its goal come from the server; --goal
 * overrides the goal and is sent to the server with every command, so its
 * status and --quit-when-done check that goal. The DEVICE word, when given,
 * is the session to join (default: the first server that describes the
 * robot).
 */
#include <stdio.h>
#include <string.h>

#include "app/fgctl/fgctl.h"
#include "hal/sim/hal_sim.h"
#include "lcm/fgctl_msg.h"

static int sim_create(const fgctl_args_t *a, hal_t *h, char *err, size_t errlen)
{
    h->ops = NULL;
    h->ctx = NULL;
    if (a->robot == NULL) {
        snprintf(err, errlen, "no robot: fgctl --hal sim --robot NAME, NAME a robot of the "
                              "server's world");
        return -1;
    }
    if (a->baud != 0 || a->subclass != NULL) {
        snprintf(err, errlen, "%s is not for the simulator", a->baud ? "--baud" : "--subclass");
        return -1;
    }
    if (a->device != NULL && !fgctl_msg_session_ok(a->device)) {
        snprintf(err, errlen, "session '%s': expected 1..63 characters of [A-Za-z0-9_.-]",
                 a->device);
        return -1;
    }
    if (hal_simlcm_init(h, a->lcm_url, a->robot, a->device) != HAL_OK) {
        snprintf(err, errlen, "--robot '%s': expected 1..31 characters of [A-Za-z0-9_.-]",
                 a->robot);
        return -1;
    }
    if (a->have_goal && hal_simlcm_set_goal(h, a->goal_x, a->goal_y) != HAL_OK) {
        hal_close(h);
        snprintf(err, errlen, "--goal %g,%g: expected finite metres", a->goal_x, a->goal_y);
        return -1;
    }
    return 0;
}

static int sim_goal(hal_t *h, double *gx, double *gy)
{
    return hal_simlcm_goal(h, gx, gy) == HAL_OK ? 0 : -1;
}

const fgctl_backend_t fgctl_backend_sim = {
    .name = "sim",
    .usage = "sim [SESSION]     a robot of `./sim serve` over LCM: --robot NAME, --lcm URL as\n"
             "                    the server's; the goal is the world's unless --goal; SESSION\n"
             "                    joins only that run (docs/protocol-lcm.md)",
    .create = sim_create,
    .goal_from_robot = sim_goal,
    .session = hal_simlcm_session,
};
