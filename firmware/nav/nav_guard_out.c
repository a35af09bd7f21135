/* nav_guard_out.c: turning out of where the guard holds a robot whose
 * rules do not turn (nav.h, nav_guard_turn_out).
 *
 * The guard stops the robot short of what it sees; the rules are meant to
 * turn away. Rules that have no turn for where the robot stands (learned
 * ones, in a dead end or square in front of a box: they ask to go on and
 * turn a little either way) leave it there for ever, and a wall follower
 * taking over from goal seeking does the same. Turning on the spot, the
 * recovery of ROS's navigation stack, gets it out: the front comes round
 * until the guard lets it go, and the rules drive again.
 *
 * Its side is chosen once, when the count completes, so that it does not
 * turn back and forth, towards the side group that reads farther. It waits
 * while something is within the body's swing beside it: in a crowd the
 * neighbour beside is also beside the blind rear corner that the turn
 * swings round (on the suite's train worlds, turning there doubled the
 * swaps' runs with a contact; docs/guard.md, "Turning out"). */
#include "../fw_assert.h"
#include "nav_guard_mem.h"

/* A beam within about 10 degrees of abeam (|cos| at most 0.17, Q0.7 22)
 * is a side beam; one unsigned compare tests -22 <= cos <= 22. */
#define NAV_OUT_SIDE_COS_Q7 22

/* Whether a side beam reads within the swing: the neighbour beside the
 * blind rear corner the turn would swing round. */
static int nav_side_within(const nav_guard_def_t *g, const fx_q16_t *reading, fx_q16_t swing)
{
    for (uint8_t k = 0; k < g->n_beams && k < NAV_GUARD_MAX_BEAMS; k++) {
        if ((uint8_t)(g->beam[k].cos_q7 + NAV_OUT_SIDE_COS_Q7) <= 2 * NAV_OUT_SIDE_COS_Q7 &&
            reading[k] < swing) {
            return 1;
        }
    }
    return 0;
}

void nav_guard_turn_out(nav_ctrl_t *c, const fx_q16_t *reading, fx_q16_t *v, fx_q16_t *w_deg,
                        nav_command_t *cmd)
{
    FW_REQUIRE(c != 0 && reading != 0 && v != 0 && w_deg != 0 && cmd != 0);
    const nav_guard_def_t *g = &c->def.guard;
    nav_select_t *s = &c->sel;
    fx_q16_t swing = nav_guard_swing(g);
    if (cmd->guard != NAV_GUARD_LIMITED || cmd->v_limit >= NAV_HELD_SPEED ||
        fx_q16_abs(*w_deg) >= NAV_OUT_STILL_DEG_S || swing == 0 ||
        nav_side_within(g, reading, swing)) {
        s->still_steps = 0;
        return;
    }
    if (s->still_steps < NAV_HELD_STEPS) {
        if (++s->still_steps == NAV_HELD_STEPS) { /* the count completes: the side */
            s->out_left = c->in[1u + c->def.left_group] >= c->in[1u + c->def.right_group];
        }
        return;
    }
    *v = 0;
    *w_deg = s->out_left != 0u ? NAV_OUT_TURN_DEG_S : -NAV_OUT_TURN_DEG_S;
    cmd->guard = NAV_GUARD_TURNING;
}
