/*
 * sim_serve_msg.h: what the environment server (sim_serve.c) makes of a
 * decoded cmd_t or hello_t before it touches a robot: pure functions of
 * the message, the run's session and step count, so that the fuzz target
 * (tests/fuzz/fuzz_lcm_server.c) runs the server's own checks.
 */
#ifndef SIM_SERVE_MSG_H
#define SIM_SERVE_MSG_H

#include <stdint.h>

#include "hal/hal.h"
#include "lcmtypes/fgctl_cmd_t.h"
#include "lcmtypes/fgctl_hello_t.h"

typedef enum {
    SERVE_MSG_OK,
    SERVE_MSG_OTHER_SESSION, /* counted as other_session and ignored */
    SERVE_MSG_BAD,           /* counted as bad and ignored */
} serve_msg_verdict;

/* A cmd_t for the run of session `session` after `steps` steps: of
 * another session, bad (client_id 0, a non-finite speed, an answer to a
 * frame not yet published), or one to use. */
serve_msg_verdict sim_serve_cmd_verdict(const fgctl_cmd_t *m, const char *session, uint64_t steps);

/* The command a usable cmd_t gives: (v, w), zero with FLAG_STOP. */
hal_cmd sim_serve_cmd_of(const fgctl_cmd_t *m);

/* 1 if the cmd_t names a goal (finite) other than (gx, gy). */
int sim_serve_cmd_moves_goal(const fgctl_cmd_t *m, double gx, double gy);

/* A hello_t: bad without a session, of another session when it names one
 * that is not ours ("" asks for any). */
serve_msg_verdict sim_serve_hello_verdict(const fgctl_hello_t *m, const char *session);

#endif /* SIM_SERVE_MSG_H */
