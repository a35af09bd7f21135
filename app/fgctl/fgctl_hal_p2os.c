/* fgctl_hal_p2os.c: fgctl --hal p2os DEVICE: a Pioneer over P2OS on a
 * serial port or TCP (hal/p2os, docs/p2os.md).
 *
 *   fgctl --hal p2os /dev/ttyUSB0 --goal 3,0 [--baud B] [--subclass NAME] [--log FILE]
 *         [--pose-lcm CHANNEL [--lcm URL]] [--quiet]
 *   fgctl --hal p2os tcp:localhost:8101 --goal 3,0      (MobileSim, ./sim --p2os-tcp)
 *
 * Once open, fgctl prints what answered and over what ("robot r1 (Pioneer
 * p2dx) on /dev/ttyS0 at 9600 baud", "... on /dev/pts/5, a
 * pseudo-terminal", "... on tcp:localhost:8101, TCP": only a serial line
 * has a baud rate) unless --quiet. --log and --pose-lcm are every
 * backend's (hal/svc/svc_hal.h, wrapped around this one by fgctl_drive.c).
 * The goal is in the frame the robot had at start (odometry), or with
 * --pose-lcm in the localiser's frame.
 */
#include <stdio.h>

#include "app/fgctl/fgctl.h"
#include "hal/p2os/hal_p2os.h"

/* What answered, over what link, with whose factors. */
static void print_banner(const hal_p2os_info *info)
{
    char link[64];
    if (info->link == P2OS_LINK_SERIAL) {
        snprintf(link, sizeof link, " at %ld baud", info->baud);
    } else {
        snprintf(link, sizeof link, ", %s%s", info->link == P2OS_LINK_PTY ? "a " : "",
                 p2os_link_name(info->link));
    }
    char factors[96] = "";
    if (info->subclass_override) {
        snprintf(factors, sizeof factors, ", the factors of %s (--subclass)",
                 info->params->subclass);
    }
    fprintf(stderr, "fgctl: p2os: robot %s (%s %s) on %s%s%s\n", info->name, info->cls,
            info->subclass, info->device, link, factors);
}

/* After open (fgctl_backend_t.opened): the banner, unless --quiet. */
static void p2os_opened(hal_t *h, const fgctl_args_t *a)
{
    hal_p2os_info info;
    if (!a->quiet && hal_p2os_get_info(h, &info) == HAL_OK) {
        print_banner(&info);
    }
}

static int p2os_create(const fgctl_args_t *a, hal_t *h, char *err, size_t errlen)
{
    h->ops = NULL;
    h->ctx = NULL;
    if (a->device == NULL) {
        snprintf(err, errlen, "no device: fgctl --hal p2os DEVICE, DEVICE a serial port "
                              "(/dev/ttyUSB0) or tcp:HOST:PORT (MobileSim: tcp:localhost:8101)");
        return -1;
    }
    hal_p2os_opts o = hal_p2os_default_opts();
    if (a->baud != 0) {
        if (!p2os_baud_ok(a->baud)) {
            snprintf(err, errlen, "--baud %ld: expected 9600, 19200, 38400, 57600 or 115200", a->baud);
            return -1;
        }
        o.baud = a->baud;
    }
    if (a->subclass != NULL && p2os_params_for(a->subclass) == NULL) {
        char known[400];
        snprintf(err, errlen, "--subclass %s: not a model fgctl knows; expected one of %s",
                 a->subclass, p2os_params_names(known, sizeof known));
        return -1;
    }
    o.subclass = a->subclass;
    return hal_p2os_init(h, a->device, &o, err, errlen) == HAL_OK ? 0 : -1;
}

const fgctl_backend_t fgctl_backend_p2os = {
    .name = "p2os",
    .usage = "p2os DEVICE       a Pioneer (P2OS) on a serial port, DEVICE /dev/ttyUSB0 (--baud,\n"
             "                    9600 by default, other rates tried when it does not answer),\n"
             "                    or tcp:HOST:PORT (MobileSim, ./sim --p2os-tcp); --goal in the\n"
             "                    robot's start frame; the subclass the robot names picks the\n"
             "                    conversion factors (p2dx, p3dx-sh, ... as in ARIA's params),\n"
             "                    an unknown one is refused (exit 1) unless --subclass NAME\n"
             "                    (docs/p2os.md)",
    .create = p2os_create,
    .goal_from_robot = NULL,
    .opened = p2os_opened,
};
