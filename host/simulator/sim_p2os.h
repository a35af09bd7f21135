/*
 * sim_p2os.h: a Pioneer that the simulator emulates: the robot's side of
 * the P2OS protocol (docs/p2os.md) over a pseudo-terminal or a TCP port,
 * for one robot of a sim_t that runs in real time.
 *
 *   sim_p2os *e = sim_p2os_create(sim, robot, &opts, err, sizeof err);
 *   printf("p2os: robot %s on %s\n", name, sim_p2os_where(e));
 *   sim_p2os_serve(sim, &e, 1, 0.1, &stop_flag);   // sim_step every 0.1 s of wall clock
 *   sim_p2os_destroy(e);
 *
 * The robot, as a P2OS controller would behave:
 *   - bytes that are not packets (ARIA's radio-modem "WMS2\r") are skipped;
 *   - SYNC0, SYNC1 are echoed, SYNC2 is answered with the robot's name,
 *     class ("Pioneer") and subclass (opts.subclass, "p2dx"), NUL-terminated;
 *     out of order, the sequence starts again;
 *   - OPEN (with or without an argument) starts the server: a SIP every
 *     sim_p2os_serve period (0.1 s) with the pose in robot units (15-bit
 *     X/Y counters, 4096 heading units per turn) measured from the pose at
 *     OPEN, every sonar of the robot's description (8 front, 16 with the
 *     world's rear ring) in RangeConv units (no echo: 5000 mm), the
 *     bumpers, the stall bits, the wheels' real speeds, the flags;
 *   - once open, 0 is PULSE, 1 OPEN (ignored), 2 CLOSE (back to unsynced);
 *   - the motors come up disabled; motion commands (VEL, RVEL, ROTATE,
 *     VEL2, MOVE, HEAD, DHEAD, DCHEAD) sent while they are are discarded,
 *     and ENABLE starts at rest; the motion and limit commands work as in
 *     P2OS (sim_p2os_motion.h); SETO (counters to 0 here), SONAR 0/1;
 *     what the robot lacks (CONFIG, GRIPPER, ...) is ignored, as firmware
 *     without the feature does (sim_p2os_cmdtab.h, docs/p2os.md);
 *   - the watchdog: open, and no packet for opts.watchdog (2 s): the robot
 *     stops (a new motion command moves it again);
 *   - the client goes away (the pty's last user closes it, the TCP peer
 *     disconnects): the robot stops and forgets the connection.
 * The pose reported is the sim's odometry when the world gives the robot
 * an odometry pose model, otherwise the true pose (perfect encoders).
 *
 * One thread uses an emulator and its sim_t; sim_p2os_set_power may be
 * called from another thread (tests: a robot switched off mid-run).
 */
#ifndef SIM_P2OS_H
#define SIM_P2OS_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "host/simulator/sim.h"

typedef struct {
    const char *subclass; /* what SYNC2 reports, selects the factors ("p2dx") */
    int tcp_port;         /* 0: a pseudo-terminal; else listen on 127.0.0.1:port */
    double watchdog;      /* s without a packet before the robot stops (2) */
    int verbose;          /* log every command to log */
    FILE *log;            /* messages (NULL: stderr) */
    uint16_t raw_x0, raw_y0; /* the X/Y counters at OPEN (0): tests start near the wrap */
    int16_t raw_th0;      /* the heading counter at OPEN (0) */
} sim_p2os_opts;

sim_p2os_opts sim_p2os_default_opts(void);

typedef struct sim_p2os sim_p2os;

/* An emulator for robot `robot` of sim (the caller keeps sim). NULL with err
 * on failure (a bad robot, an unknown subclass, no pty, the port taken). */
sim_p2os *sim_p2os_create(sim_t *sim, int robot, const sim_p2os_opts *o, char *err, size_t errlen);
void sim_p2os_destroy(sim_p2os *e);

/* Where a client connects: the pty's path ("/dev/pts/5") or "tcp:127.0.0.1:PORT". */
const char *sim_p2os_where(const sim_p2os *e);

/* Run in real time until *stop (or, with time_limit > 0, that many seconds
 * of wall clock): every dt seconds sim_step(sim, dt), then a SIP from each
 * open emulator; commands are taken as they arrive in between. */
void sim_p2os_serve(sim_t *sim, sim_p2os **e, int n, double dt, volatile sig_atomic_t *stop,
                    double time_limit);

/* The pieces of sim_p2os_serve, for a caller with its own loop. */
int sim_p2os_fd(const sim_p2os *e);           /* the fd to poll for input, or -1 */
void sim_p2os_input(sim_p2os *e, double now); /* take what has arrived */
void sim_p2os_tick(sim_p2os *e, double now);  /* after sim_step: watchdog, SIP */

/* Switch the robot off (0: it stops, goes silent and forgets the
 * connection) or on again (1: it waits for a new handshake). Any thread. */
void sim_p2os_set_power(sim_p2os *e, int on);

typedef struct {
    int state;              /* 0 unsynced, 1 SYNC0 seen, 2 SYNC1 seen, 3 synced, 4 open */
    int motors, sonars;
    uint64_t cmds[256];     /* command packets received, by number, while open */
    uint64_t syncs[3];      /* SYNC0..2 received while not open */
    uint64_t sips;          /* SIPs sent */
    uint64_t opens, closes; /* connections opened and closed (CLOSE, hang-up) */
    uint64_t junk;          /* bytes skipped outside packets */
    uint64_t bad;           /* bad checksums and counts */
    uint64_t watchdog;      /* times the watchdog stopped the robot */
    uint64_t dropped;       /* SIPs the link had no room for */
    uint64_t discarded;     /* motion commands discarded: the motors were off */
} sim_p2os_stats;

/* A copy of the counters (thread-safe with respect to the serving thread). */
void sim_p2os_get_stats(sim_p2os *e, sim_p2os_stats *out);

/* ./sim --world W --p2os ROBOT [...] (sim_cmd_p2os.c); argv[0] is "p2os"
 * or the program name. */
int sim_cmd_p2os(int argc, char **argv);

#endif /* SIM_P2OS_H */
