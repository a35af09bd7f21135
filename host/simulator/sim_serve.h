/*
 * sim_serve.h: the environment server (the paper's section 4): a
 * simulation whose robots are driven by clients over LCM
 * (docs/protocol-lcm.md). `./sim serve` (sim_cmd_serve.c) is its command
 * line; hal/sim is the client.
 *
 *   sim_serve_opts o = sim_serve_default_opts();
 *   o.lockstep = 1;
 *   sim_serve_t *s = sim_serve_create(&world, &o, "udpm://...", NULL, err, sizeof err);
 *   int rc = sim_serve_run(s, &stop_flag);      // until done or *stop_flag
 *   sim_serve_summary(s, stdout); sim_serve_destroy(s);
 *
 * Per step of 1 / rate_hz simulated seconds the server publishes every
 * robot's frame (FGCTL_FRAME_<robot>, seq = the step count) and the status
 * (FGCTL_STATUS); it applies the commands received on FGCTL_CMD_<robot>.
 * Real time (the default): a step every 1 / rate_hz wall seconds; each
 * robot moves on its client's latest command, or stops when the client has
 * said nothing for `timeout`. Lockstep: the server steps as soon as every
 * robot (but those whose client left) has answered the current frame, the
 * first answer to a frame being the command for that step, so a run is
 * reproducible. Messages of another session, stale or repeated ones are
 * ignored. The world and each robot's description are announced every
 * `announce` seconds and in answer to a hello.
 *
 * Threads: a sim_serve_t is used by one thread. Over a shared lcm_t (tests
 * with memq://) the server's handlers run inside whichever lcm_handle
 * call dispatches them, the client's included; the lockstep step happens
 * in the command handler that completes the answers.
 */
#ifndef SIM_SERVE_H
#define SIM_SERVE_H

#include <signal.h>
#include <stdint.h>
#include <stdio.h>

#include "host/simulator/sim.h"
#include "host/simulator/world.h"

typedef struct _lcm_t lcm_t; /* as <lcm/lcm.h> has it */
typedef struct sim_serve sim_serve_t;

typedef struct {
    uint64_t seed;          /* the simulation's seed (1) */
    int lockstep;           /* 0: real time (default), 1: lockstep */
    double rate_hz;         /* steps per simulated second (10); real time: per wall second */
    const char *session;    /* the session id; NULL: a random one */
    double max_time;        /* s simulated; 0: no limit */
    int quit_when_done;     /* finish when every robot has reached its goal */
    double timeout;         /* s wall: real time, a silent client's robot is stopped (0.5) */
    double drop_after;      /* s wall: a silent client is released, its robot
                               no longer waited for in lockstep (5) */
    double goal_radius;     /* m: the true pose within it of the goal counts (0.3) */
    double resend;          /* s wall: lockstep, the unanswered frames again (0.2) */
    double announce;        /* s wall: world and descriptions again (1) */
    double linger;          /* s wall: quit_when_done, once every robot is at its goal,
                               how long clients still driving may take to stop and
                               say goodbye before the run ends (2) */
    int start_paused;       /* lockstep: hold the first step until a resume or step
                               (fgctl.control_t on FGCTL_CONTROL, docs/viewer.md) */
    double pace;            /* lockstep: at most this many simulated seconds per wall
                               second, so that people can watch (0: as fast as the
                               clients answer) */
    FILE *log;              /* events (clients, goals, the end); NULL: none */
    /* The wall clock in seconds (NULL: CLOCK_MONOTONIC); tests pass a fake. */
    double (*clock)(void *user);
    void *clock_user;
} sim_serve_opts;

sim_serve_opts sim_serve_default_opts(void);

/* A server for a copy of the world. lcm_url: where to publish (NULL: LCM's
 * default); shared: an lcm_t to use instead (the caller keeps it; the
 * server unsubscribes on destroy). NULL with a message in err on failure
 * (bad options, a world that does not validate, an LCM URL that does not
 * open). The first frames and the announcements go out at once. */
sim_serve_t *sim_serve_create(const world_t *w, const sim_serve_opts *o, const char *lcm_url,
                              lcm_t *shared, char *err, size_t err_len);
/* Stops the robots, tells the clients the run ended (desc_t.ended), frees. */
void sim_serve_destroy(sim_serve_t *s);

/* One round: handle messages for up to max_wait seconds of wall time (own
 * lcm; a shared one is only drained, never waited on), then the timed work
 * (real-time steps due, client timeouts, lockstep resends, announcements).
 * Returns 1 while the run goes on, 0 once finished (quit_when_done and
 * every robot at its goal, and its client gone or `linger` passed;
 * max_time passed; or in lockstep with quit_when_done every client gone),
 * -1 when LCM fails. */
int sim_serve_poll(sim_serve_t *s, double max_wait);

/* Poll until finished or *stop (may be NULL) is set. Returns the exit code
 * of `./sim serve`: 0, or 1 when quit_when_done and some robot has not
 * reached its goal (also when stopped early), 3 when LCM failed. */
int sim_serve_run(sim_serve_t *s, volatile sig_atomic_t *stop);

/* The end, for the clients: stop every robot and publish desc_t.ended
 * (destroy does it too). */
void sim_serve_end(sim_serve_t *s);

/* One line per robot: goal reached or not, path, collisions, final pose. */
void sim_serve_summary(const sim_serve_t *s, FILE *f);

sim_t *sim_serve_sim(sim_serve_t *s);
const char *sim_serve_session(const sim_serve_t *s);
int sim_serve_finished(const sim_serve_t *s);
int sim_serve_all_reached(const sim_serve_t *s);
int sim_serve_reached(const sim_serve_t *s, int robot);

/* Counters of what the server ignored (tests, the end-of-run log). */
typedef struct {
    uint64_t other_session;  /* messages of another session */
    uint64_t stale;          /* seq not above the client's last (stale or repeated) */
    uint64_t foreign_client; /* from a client other than the robot's */
    uint64_t late_answers;   /* lockstep: answers to a past frame, or a second one */
    uint64_t bad;            /* malformed (does not decode, no session, bad values) */
    uint64_t overruns;       /* real time: steps that started late */
    uint64_t controls;       /* lockstep: pause, step and resume messages obeyed */
} sim_serve_counts;
sim_serve_counts sim_serve_get_counts(const sim_serve_t *s);

/* ./sim serve (sim_cmd_serve.c). */
int sim_cmd_serve(int argc, char **argv);

#endif /* SIM_SERVE_H */
