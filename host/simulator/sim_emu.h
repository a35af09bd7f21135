/*
 * sim_emu.h: what the simulator's robot emulators share (the Pioneer's
 * P2OS, sim_p2os.c; the Labmate behind an SLCAN adapter, sim_labmate.c
 * and sim_cmd_labmate.c): the pseudo-terminal a backend opens as its
 * serial device, and the real-time loop that steps the simulation and
 * takes the client's bytes in between.
 *
 *   sim_emu_pty pty;
 *   sim_emu_pty_open(&pty, 0, err, sizeof err);   // pty.path: "/dev/pts/5"
 *   sim_emu_loop l = {.step = 0.1, .behind = 1.0, .stop = &flag,
 *                     .fds = my_fds, .io = my_io, .tick = my_tick};
 *   sim_emu_run(&l, me);
 */
#ifndef SIM_EMU_H
#define SIM_EMU_H

#include <poll.h>
#include <signal.h>
#include <stddef.h>

/* A pty: the master is the robot's end (raw, non-blocking, close-on-exec).
 * hold_slave keeps the slave side open too, so the master never sees a
 * hang-up between clients; without it a client's close is a hang-up (the
 * P2OS emulator forgets the connection then). */
typedef struct {
    int master, slave; /* slave -1 unless held */
    char path[256];    /* the slave's name, for the client */
} sim_emu_pty;

/* 0, or -1 with err ("cannot create a pseudo-terminal: why"). */
int sim_emu_pty_open(sim_emu_pty *p, int hold_slave, char *err, size_t errlen);
void sim_emu_pty_close(sim_emu_pty *p);

#define SIM_EMU_MAX_FDS 64

/*
 * Real time: every `step` s of wall clock tick(user, now) (which steps the
 * simulation and sends what the robot sends then); between ticks the
 * descriptors fds(user) fills are polled and io(user, pfd, n, now) takes
 * what arrived (it is called after every wait, also when nothing came).
 * Fallen more than `behind` s behind (SIGSTOP, an overloaded machine): the
 * loop does not race to catch up (late(user, by) is told, when set).
 * Ends when *stop, when time_limit s of wall clock have passed (> 0), when
 * tick returns non-zero (0 then), or when the wait or io fails (-1).
 */
typedef struct {
    double step;
    double behind;
    double time_limit;
    volatile sig_atomic_t *stop;
    int (*fds)(void *user, struct pollfd *pfd, int max);
    int (*io)(void *user, const struct pollfd *pfd, int n, double now);
    int (*tick)(void *user, double now);
    void (*late)(void *user, double by);
} sim_emu_loop;

int sim_emu_run(const sim_emu_loop *l, void *user);

#endif /* SIM_EMU_H */
