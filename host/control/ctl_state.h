/*
 * ctl_state.h: what the controller did in one control step, for people
 * watching it (the viewer, docs/viewer.md): the rule base that ran and the
 * selector's memory, the speeds the rules asked for and those commanded,
 * the guard's bound when it binds, and the rules that fired most strongly.
 * The firing degrees are computed again from the step's engine inputs with
 * the firmware's own fuzzifier (fz_term_degree), AND as min times weight
 * as fz_infer does; the controller itself is not touched.
 *
 *   nav_step(c, &sensors, &cmd);
 *   ctl_state_t st;
 *   ctl_state_of(c, &cmd, &st);
 *   ctl_state_rule_text(block_of(st.base), st.fired_rule[0], buf, sizeof buf);
 */
#ifndef CTL_STATE_H
#define CTL_STATE_H

#include <stddef.h>

#include "firmware/nav/nav.h"
#include "host/rules/rb.h"

/* The strongest rules kept per step. */
#define CTL_STATE_FIRED 5

typedef struct {
    nav_base_t base;         /* the rule base that ran (or would have: at the goal, bumped) */
    nav_selector_t selector;
    nav_status_t status;
    int primed;              /* distance selector: mem_dist holds a value */
    double mem_dist;         /* m */
    double goal_dist;        /* m */
    double goal_bearing;     /* rad, left positive */
    unsigned wall_steps;
    int escaping, searching, range_halved;
    double v_asked, w_asked; /* m/s, rad/s: the rule base's LinVel and RotVel (0 when none ran) */
    double v, w;             /* m/s, rad/s: commanded */
    nav_guard_state_t guard;
    double v_limit;          /* m/s when the guard binds (LIMITED, BACKOFF), else +inf */
    int turn_held;           /* nav_command_t.turn_held */
    int n_inputs;
    double inputs[FZ_MAX_INPUTS]; /* Heading in degrees, the groups in metres */
    int n_fired;             /* rules with a degree above 0, strongest first, at most CTL_STATE_FIRED */
    int fired_rule[CTL_STATE_FIRED];
    double fired_degree[CTL_STATE_FIRED]; /* 0..1 */
} ctl_state_t;

/* The state of c after nav_step(c, ..., cmd). */
void ctl_state_of(const nav_ctrl_t *c, const nav_command_t *cmd, ctl_state_t *st);

/* The firing degree of every rule of e at inputs in (Q0.15, weight
 * included) into fire[e->n_rules]. */
void ctl_state_firing(const fz_engine_t *e, const fx_q16_t *in, fx_q15_t *fire);

/* Rule r of block b as "Heading is Left and Front is Near -> LinVel is
 * Slow, RotVel is Zero" into buf (cut short when it is full); buf. */
const char *ctl_state_rule_text(const rb_block_t *b, int r, char *buf, size_t len);

const char *ctl_base_name(nav_base_t b);

#endif /* CTL_STATE_H */
