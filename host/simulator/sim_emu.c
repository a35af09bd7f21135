/* sim_emu.c: the emulators' pty and real-time loop (sim_emu.h). */
#define _XOPEN_SOURCE 700 /* posix_openpt, grantpt, unlockpt, ptsname */
#include "host/simulator/sim_emu.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "host/io/hio_clock.h"
#include "host/io/hio_serial.h"

int sim_emu_pty_open(sim_emu_pty *p, int hold_slave, char *err, size_t errlen)
{
    p->master = p->slave = -1;
    p->path[0] = '\0';
    int m = posix_openpt(O_RDWR | O_NOCTTY);
    if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0) {
        snprintf(err, errlen, "cannot create a pseudo-terminal: %s", strerror(errno));
        if (m >= 0) {
            close(m);
        }
        return -1;
    }
    const char *pts = ptsname(m);
    if (pts == NULL) {
        snprintf(err, errlen, "no name for the pseudo-terminal: %s", strerror(errno));
        close(m);
        return -1;
    }
    snprintf(p->path, sizeof p->path, "%s", pts);
    /* Raw on the robot's line: on Linux the master's termios calls act on
     * the slave side the client opens (which takes any rate). */
    hio_serial_err why;
    (void)hio_serial_setup(m, 115200, &why);
    (void)fcntl(m, F_SETFL, fcntl(m, F_GETFL) | O_NONBLOCK);
    (void)fcntl(m, F_SETFD, FD_CLOEXEC);
    if (hold_slave) {
        p->slave = open(p->path, O_RDWR | O_NOCTTY | O_CLOEXEC);
        if (p->slave < 0) {
            snprintf(err, errlen, "cannot open the pseudo-terminal %s: %s", p->path,
                     strerror(errno));
            close(m);
            return -1;
        }
    }
    p->master = m;
    return 0;
}

void sim_emu_pty_close(sim_emu_pty *p)
{
    if (p->master >= 0) {
        close(p->master);
    }
    if (p->slave >= 0) {
        close(p->slave);
    }
    p->master = p->slave = -1;
}

int sim_emu_run(const sim_emu_loop *l, void *user)
{
    const double t0 = hio_now();
    double next = t0 + l->step;
    struct pollfd pfd[SIM_EMU_MAX_FDS];
    while (!(l->stop && *l->stop)) {
        double now = hio_now();
        if (l->time_limit > 0 && now - t0 >= l->time_limit) {
            return 0;
        }
        if (now >= next) {
            if (now - next > l->behind) {
                if (l->late) {
                    l->late(user, now - next);
                }
                next = now;
            }
            if (l->tick(user, now) != 0) {
                return 0;
            }
            next += l->step;
            continue;
        }
        int n = l->fds(user, pfd, SIM_EMU_MAX_FDS);
        int ms = (int)((next - now) * 1000.0 + 0.999);
        int pr = poll(pfd, (nfds_t)n, ms);
        if (pr < 0 && errno != EINTR) {
            return -1;
        }
        if (l->io(user, pfd, pr > 0 ? n : 0, hio_now()) != 0) {
            return -1;
        }
    }
    return 0;
}
