/* sim_serve_msg.c: the server's checks of a decoded message (sim_serve_msg.h). */
#include "host/simulator/sim_serve_msg.h"

#include <math.h>
#include <string.h>

serve_msg_verdict sim_serve_cmd_verdict(const fgctl_cmd_t *m, const char *session, uint64_t steps)
{
    if (m->session == NULL || strcmp(m->session, session) != 0) {
        return SERVE_MSG_OTHER_SESSION;
    }
    if (m->client_id == 0 || !isfinite(m->v) || !isfinite(m->w) || m->frame_seq > (int64_t)steps) {
        return SERVE_MSG_BAD;
    }
    return SERVE_MSG_OK;
}

hal_cmd sim_serve_cmd_of(const fgctl_cmd_t *m)
{
    hal_cmd c = {m->v, m->w};
    if (m->flags & FGCTL_CMD_T_FLAG_STOP) {
        c.v = c.w = 0.0;
    }
    return c;
}

int sim_serve_cmd_moves_goal(const fgctl_cmd_t *m, double gx, double gy)
{
    return m->has_goal && isfinite(m->goal_x) && isfinite(m->goal_y) &&
           (m->goal_x != gx || m->goal_y != gy);
}

serve_msg_verdict sim_serve_hello_verdict(const fgctl_hello_t *m, const char *session)
{
    if (m->session == NULL) {
        return SERVE_MSG_BAD;
    }
    if (m->session[0] && strcmp(m->session, session) != 0) {
        return SERVE_MSG_OTHER_SESSION;
    }
    return SERVE_MSG_OK;
}
