/* fuzz_lcm_server.c: libFuzzer target for what the environment server
 * (host/simulator/sim_serve.c) decodes: the input is one LCM message's
 * bytes, decoded as cmd_t and as hello_t through lcm/fgctl_wire.h as the
 * server's handlers decode them (a message is at most one of the two: the
 * type hash comes first), then checked by the server's own functions
 * (sim_serve_msg.h) for the run of session FUZZ_LCM_SESSION after 25 steps,
 * and a hello's robot looked up in the run's world. A decoded message must
 * encode back to bytes the walker takes. Never a socket: bytes only.
 * Seeds: tests/fuzz/corpus/fuzz_lcm_server (lcm_seeds.c records them). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "host/simulator/sim_serve_msg.h"
#include "host/simulator/world.h"
#include "lcm/fgctl_wire.h"
#include "tests/fuzz/fuzz_lcm_world.h"
#include "tests/fuzz/fuzz_check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define STEPS 25

static void cmd(const fgctl_cmd_t *m)
{
    CHECK_REENCODE(fgctl_cmd_t, m, fgctl_wire_cmd_len);
    serve_msg_verdict v = sim_serve_cmd_verdict(m, FUZZ_LCM_SESSION, STEPS);
    CHECK(v == SERVE_MSG_OK || v == SERVE_MSG_OTHER_SESSION || v == SERVE_MSG_BAD);
    if (v != SERVE_MSG_OK) {
        return;
    }
    CHECK(strcmp(m->session, FUZZ_LCM_SESSION) == 0 && m->client_id != 0);
    CHECK(m->frame_seq <= STEPS);
    hal_cmd c = sim_serve_cmd_of(m);
    CHECK(isfinite(c.v) && isfinite(c.w));
    CHECK(!(m->flags & FGCTL_CMD_T_FLAG_STOP) || (c.v == 0.0 && c.w == 0.0));
    if (sim_serve_cmd_moves_goal(m, 4.0, 3.0)) {
        CHECK(m->has_goal && isfinite(m->goal_x) && isfinite(m->goal_y));
    }
}

static void hello(const fgctl_hello_t *m, const world_t *w)
{
    CHECK_REENCODE(fgctl_hello_t, m, fgctl_wire_hello_len);
    serve_msg_verdict v = sim_serve_hello_verdict(m, FUZZ_LCM_SESSION);
    CHECK(v != SERVE_MSG_BAD); /* decoded strings are never NULL */
    if (v != SERVE_MSG_OK) {
        return;
    }
    int i = m->robot ? world_find_robot(w, m->robot) : -1;
    CHECK(i >= -1 && i < w->n_robots);
    CHECK(i < 0 || strcmp(w->robot[i].name, m->robot) == 0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const world_t *wp = fuzz_lcm_the_world();
    fgctl_cmd_t c;
    fgctl_hello_t h;
    int is_cmd = fgctl_wire_decode_cmd(data, size, &c) == 0;
    int is_hello = fgctl_wire_decode_hello(data, size, &h) == 0;
    CHECK(!(is_cmd && is_hello));
    if (is_cmd) {
        cmd(&c);
        fgctl_cmd_t_decode_cleanup(&c);
    }
    if (is_hello) {
        hello(&h, wp);
        fgctl_hello_t_decode_cleanup(&h);
    }
    return 0;
}
