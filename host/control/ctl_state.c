/* ctl_state.c: a control step's state for watching it (ctl_state.h). */
#include "host/control/ctl_state.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define Q16 65536.0
#define DEG (M_PI / 180.0)

const char *ctl_base_name(nav_base_t b)
{
    return b == NAV_BG ? "BG" : b == NAV_BL ? "BL" : b == NAV_BR ? "BR" : "?";
}

void ctl_state_firing(const fz_engine_t *e, const fx_q16_t *in, fx_q15_t *fire)
{
    fx_q15_t mu[FZ_MAX_INPUTS][FZ_MAX_TERMS];
    for (unsigned i = 0; i < e->n_inputs; i++) {
        for (unsigned t = 0; t < e->inputs[i].n_terms; t++) {
            mu[i][t] = fz_term_degree(&e->inputs[i].terms[t], in[i]);
        }
    }
    for (unsigned r = 0; r < e->n_rules; r++) {
        const uint8_t *ri = &e->rule_in[(size_t)r * e->n_inputs];
        fx_q15_t f = FX_Q15_ONE;
        for (unsigned i = 0; i < e->n_inputs; i++) {
            if (ri[i] != FZ_ANY && mu[i][ri[i]] < f) {
                f = mu[i][ri[i]];
            }
        }
        fire[r] = (e->rule_weight != NULL && f > 0) ? fx_q15_mul(f, e->rule_weight[r]) : f;
    }
}

/* The CTL_STATE_FIRED strongest of fire[n] (above 0), strongest first; ties
 * by rule order, so the list is the same on every machine. */
static void ctl_state_top(const fx_q15_t *fire, unsigned n, ctl_state_t *st)
{
    st->n_fired = 0;
    for (unsigned r = 0; r < n; r++) {
        if (fire[r] <= 0) {
            continue;
        }
        int k = st->n_fired < CTL_STATE_FIRED ? st->n_fired++ : CTL_STATE_FIRED;
        double d = (double)fire[r] / (double)FX_Q15_ONE;
        while (k > 0 && st->fired_degree[k - 1] < d) {
            if (k < CTL_STATE_FIRED) {
                st->fired_rule[k] = st->fired_rule[k - 1];
                st->fired_degree[k] = st->fired_degree[k - 1];
            }
            k--;
        }
        if (k < CTL_STATE_FIRED) {
            st->fired_rule[k] = (int)r;
            st->fired_degree[k] = d;
        }
    }
}

void ctl_state_of(const nav_ctrl_t *c, const nav_command_t *cmd, ctl_state_t *st)
{
    memset(st, 0, sizeof *st);
    st->base = cmd->base;
    st->selector = c->def.selector;
    st->status = cmd->status;
    st->primed = c->sel.primed;
    st->mem_dist = c->sel.mem_dist / Q16;
    st->goal_dist = cmd->goal_dist / Q16;
    st->goal_bearing = cmd->goal_bearing_deg / Q16 * DEG;
    st->wall_steps = c->sel.wall_steps;
    st->escaping = cmd->escaping;
    st->searching = cmd->searching;
    st->range_halved = c->range.halved;
    st->v = cmd->v / Q16;
    st->w = cmd->w_deg / Q16 * DEG;
    st->guard = cmd->guard;
    st->v_limit = cmd->guard == NAV_GUARD_FREE ? INFINITY : cmd->v_limit / Q16;
    st->turn_held = cmd->turn_held;
    const fz_engine_t *e = cmd->base < NAV_N_BASES ? c->def.base[cmd->base] : NULL;
    if (e == NULL) {
        return;
    }
    st->n_inputs = e->n_inputs;
    for (int i = 0; i < e->n_inputs; i++) {
        st->inputs[i] = c->in[i] / Q16;
    }
    /* A step that stopped first (goal, bumper) ran no rules. */
    if (cmd->status != NAV_RUNNING) {
        return;
    }
    fz_work_t work;
    fx_q16_t out[FZ_MAX_OUTPUTS] = {0};
    (void)fz_eval(e, &work, c->in, out);
    st->v_asked = out[0] / Q16;
    st->w_asked = out[1] / Q16 * DEG;
    fx_q15_t fire[FZ_MAX_RULES];
    ctl_state_firing(e, c->in, fire);
    ctl_state_top(fire, e->n_rules, st);
}

static void put(char *buf, size_t len, size_t *at, const char *fmt, const char *a, const char *b)
{
    if (*at < len) {
        int n = snprintf(buf + *at, len - *at, fmt, a, b);
        *at = n < 0 ? len : *at + (size_t)n;
    }
}

const char *ctl_state_rule_text(const rb_block_t *b, int r, char *buf, size_t len)
{
    size_t at = 0;
    if (len == 0) {
        return buf;
    }
    buf[0] = '\0';
    if (b == NULL || r < 0 || r >= b->n_rules) {
        return buf;
    }
    const uint8_t *ri = &b->rule_in[(size_t)r * b->n_inputs];
    const uint8_t *ro = &b->rule_out[(size_t)r * b->n_outputs];
    const char *sep = "";
    for (int i = 0; i < b->n_inputs; i++) {
        if (ri[i] != FZ_ANY) {
            put(buf, len, &at, "%s%s is ", sep, b->in[i].name);
            put(buf, len, &at, "%s%s", b->in[i].term_name[ri[i]], "");
            sep = " and ";
        }
    }
    put(buf, len, &at, "%s%s", " ->", "");
    sep = " ";
    for (int o = 0; o < b->n_outputs; o++) {
        if (ro[o] != FZ_NONE) {
            put(buf, len, &at, "%s%s is ", sep, b->out[o].name);
            put(buf, len, &at, "%s%s", b->out[o].term_name[ro[o]], "");
            sep = ", ";
        }
    }
    return buf;
}
