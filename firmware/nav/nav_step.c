/* nav_step.c: the controller's set-up and its control step. */
#include "../fw_assert.h"
#include "nav_guard_mem.h"

/* Copy n bytes. The core's only copies are of definitions, once, at set-up;
 * a byte loop (which -Os -ffreestanding leaves a loop) keeps libc's
 * 308-byte memcpy out of the image (docs/firmware.md, text). */
static void nav_copy(void *dst, const void *src, uint32_t n)
{
    unsigned char *d = dst;
    const unsigned char *s = src;
    for (uint32_t i = 0; i < n; i++) {
        d[i] = s[i];
    }
}

/* Zero n bytes, a loop for the same reason. */
static void nav_zero(void *dst, uint32_t n)
{
    unsigned char *d = dst;
    for (uint32_t i = 0; i < n; i++) {
        d[i] = 0;
    }
}

/* The defaults: everything zero (no masks, no beams, no body outline, the
 * distance selector, base BG fixed, left group 0) but what is set here;
 * zeroing the whole definition first is a loop, where setting each zero
 * field was a store each (text, docs/firmware.md). */
void nav_default_def(nav_def_t *d)
{
    FW_REQUIRE(d != 0);
    nav_zero(d, sizeof *d);
    d->base[NAV_BG] = 0; /* null pointers, whatever their bits */
    d->base[NAV_BL] = 0;
    d->base[NAV_BR] = 0;
    d->groups.n_groups = 3; /* left, front, right; the masks are the robot's */
    d->selector = NAV_SEL_DISTANCE;
    d->fixed_base = NAV_BG;
    d->bearing_enter_deg = FX_Q16_INT(145);
    d->bearing_exit_deg = FX_Q16_INT(45);
    d->memory_margin_m = FX_Q16_RATIO(5, 100);
    d->wall_timeout_steps = NAV_WALL_TIMEOUT_STEPS;
    d->leave_step_m = NAV_LEAVE_STEP_M;
    d->range_max_m = FX_Q16_INT(3);
    d->adapt_range = 1;
    d->right_group = 2;
    d->narrow_ms = 2000;
    d->goal_tolerance_m = FX_Q16_RATIO(2, 10);
    d->wheel_base_m = FX_Q16_RATIO(33, 100);
    d->v_max = FX_Q16_RATIO(5, 10);
    d->w_max_deg = FX_Q16_INT(90);
    d->wheel_max = FX_Q16_RATIO(6, 10);
    d->accel_max = FX_Q16_RATIO(5, 10);
    /* The guard on, without beams: a robot description gives them. */
    nav_guard_def_t *g = &d->guard;
    g->enabled = 1;
    g->cos_step_q14 = 16287; /* 6.25 degrees: a quarter of a 25-degree sonar */
    g->sin_step_q14 = 1784;
    g->half_width_m = FX_Q16_RATIO(24, 100);
    g->front_m = FX_Q16_RATIO(2, 10);
    g->stop_gap_m = FX_Q16_RATIO(2, 10);
    g->backoff_m = FX_Q16_RATIO(12, 100);
    g->backoff_speed = FX_Q16_RATIO(1, 10);
}

static nav_status_code_t nav_check(const nav_def_t *d)
{
    if (d->selector > NAV_SEL_FIXED) {
        return NAV_ERR_PARAM;
    }
    if (d->groups.n_groups == 0u || d->groups.n_groups > NAV_MAX_GROUPS ||
        d->left_group >= d->groups.n_groups || d->right_group >= d->groups.n_groups) {
        return NAV_ERR_GROUPS;
    }
    /* The limits that must not be negative: one is when their bitwise OR
     * is (two's complement; one test instead of ten). */
    const nav_guard_def_t *g = &d->guard;
    int32_t any_negative = d->v_max | d->w_max_deg | d->wheel_max | d->accel_max |
                           d->goal_tolerance_m | d->leave_step_m | g->sin_step_q14 |
                           g->half_width_m | g->stop_gap_m | g->backoff_m | g->backoff_speed;
    if (any_negative < 0 || d->wheel_base_m <= 0 || d->range_max_m <= 0 ||
        d->fixed_base >= NAV_N_BASES || g->n_beams > NAV_GUARD_MAX_BEAMS ||
        g->cos_step_q14 <= 0) {
        return NAV_ERR_PARAM;
    }
    for (uint8_t b = 0; b < NAV_N_BASES; b++) {
        const fz_engine_t *e = d->base[b];
        if (e == 0) {
            return NAV_ERR_NULL;
        }
        if (fz_engine_check(e) != FZ_OK) {
            return NAV_ERR_ENGINE;
        }
        if (e->n_inputs != (uint8_t)(1u + d->groups.n_groups) || e->n_outputs != 2u) {
            return NAV_ERR_SHAPE;
        }
        if (!fz_defuzz_supported(e)) {
            return NAV_ERR_DEFUZZ;
        }
        if (!fz_infer_supported(e)) {
            return NAV_ERR_GRID;
        }
    }
    return NAV_OK;
}

nav_status_code_t nav_init(nav_ctrl_t *c, const nav_def_t *def)
{
    if (c == 0 || def == 0) {
        return NAV_ERR_NULL;
    }
    nav_status_code_t s = nav_check(def);
    if (s != NAV_OK) {
        return s;
    }
    nav_copy(&c->def, def, sizeof c->def);
    c->goal_x = 0;
    c->goal_y = 0;
    nav_reset(c);
    return NAV_OK;
}

void nav_set_goal(nav_ctrl_t *c, fx_q16_t x, fx_q16_t y)
{
    FW_REQUIRE(c != 0);
    c->goal_x = x;
    c->goal_y = y;
    /* A new goal invalidates the distance memory. */
    c->sel.primed = 0;
    c->sel.active = NAV_BG;
}

/* nav_reset clears sel .. in[] as one run of bytes. */
_Static_assert(offsetof(nav_ctrl_t, sel) < offsetof(nav_ctrl_t, range) &&
                   offsetof(nav_ctrl_t, range) < offsetof(nav_ctrl_t, drive) &&
                   offsetof(nav_ctrl_t, drive) < offsetof(nav_ctrl_t, last_t_ms) &&
                   offsetof(nav_ctrl_t, last_t_ms) < offsetof(nav_ctrl_t, goal_dist) &&
                   offsetof(nav_ctrl_t, goal_dist) < offsetof(nav_ctrl_t, in) &&
                   offsetof(nav_ctrl_t, in) < offsetof(nav_ctrl_t, guard_mem),
               "nav_ctrl_t: sel, range, drive, last_t_ms, goal_dist, in in a row");

void nav_reset(nav_ctrl_t *c)
{
    FW_REQUIRE(c != 0);
    /* sel (active NAV_BG), range, drive, last_t_ms, goal_dist and in[]: all
     * zero, and they lie in a row (nav.h), so one loop clears them. */
    nav_zero(&c->sel, (uint32_t)(offsetof(nav_ctrl_t, guard_mem) - offsetof(nav_ctrl_t, sel)));
    c->guard_mem.n = 0; /* the points need not be cleared */
    c->have_t = 0;
}

/* A group reading as a Distance input: no echo is "as far as the range",
 * and a halved l_max doubles every reading (the same as halving every
 * Distance term), clamped to the nominal range. */
static fx_q16_t nav_distance_input(fx_q16_t r, fx_q16_t lmax, fx_q16_t full)
{
    /* A select, not a branch: readings beyond the range (NAV_NO_ECHO
     * among them) come at random, a halved l_max rarely. */
    r = r > full ? full : r;
    if (lmax == full) {
        return r;
    }
    if (lmax <= 0) {
        return full;
    }
    /* lmax < full (nav_range_update halves it): r = full scales past full
     * and is clamped back to it. */
    int64_t scaled = fx_sdiv64((int64_t)r * (int64_t)full, (int64_t)lmax);
    return fx_q16_clamp(fx_q16_sat(scaled), 0, full);
}

void nav_perceive(nav_ctrl_t *c, const nav_sensors_t *s, uint32_t dt_ms, fx_q16_t *in)
{
    FW_REQUIRE(c != 0 && s != 0 && in != 0);
    const nav_def_t *d = &c->def;
    /* nav_init's checks: the groups fit, left and right are among them. */
    FW_REQUIRE(d->groups.n_groups > 0u && d->groups.n_groups <= NAV_MAX_GROUPS);
    FW_REQUIRE(d->left_group < d->groups.n_groups && d->right_group < d->groups.n_groups);
    fx_q16_t dx = fx_q16_sub(c->goal_x, s->x);
    fx_q16_t dy = fx_q16_sub(c->goal_y, s->y);
    fx_q16_t towards_goal_deg = 0;
    fx_polar(dx, dy, &c->goal_dist, &towards_goal_deg);
    in[0] = fx_wrap_deg(fx_q16_sub(towards_goal_deg, fx_wrap_deg(s->theta_deg)));

    fx_q16_t r[NAV_MAX_GROUPS];
    for (uint8_t g = 0; g < d->groups.n_groups && g < NAV_MAX_GROUPS; g++) {
        r[g] = nav_group_range(&d->groups, g, s);
    }
    fx_q16_t lmax = nav_range_update(&c->range, d, r[d->left_group], r[d->right_group], dt_ms);
    for (uint8_t g = 0; g < d->groups.n_groups && g < NAV_MAX_GROUPS; g++) {
        in[1u + g] = nav_distance_input(r[g], lmax, d->range_max_m);
    }
}

/* What every step reports of the goal and the selector. Out of line: a
 * step and both stops share it. */
__attribute__((noinline)) static void nav_report(const nav_ctrl_t *c, nav_command_t *cmd)
{
    cmd->goal_dist = c->goal_dist;
    cmd->goal_bearing_deg = c->in[0];
    cmd->escaping = c->sel.escaping;
    cmd->searching = c->sel.tries;
}

/* Out of line: both stops share it. */
__attribute__((noinline)) static void nav_halt(nav_ctrl_t *c, nav_command_t *cmd, nav_status_t why)
{
    nav_report(c, cmd);
    cmd->turn_held = 0;
    cmd->guard = NAV_GUARD_FREE;
    cmd->v_limit = NAV_NO_ECHO;
    c->drive.left = 0;
    c->drive.right = 0;
    cmd->v = 0;
    cmd->w_deg = 0;
    cmd->left = 0;
    cmd->right = 0;
    cmd->status = why;
}

/* The selector's DistBug leave on this step's readings. Its own readings,
 * in a frame of its own (not inlined): an array live across the inference
 * took the worst-case stack from 512 to 520 bytes. */
__attribute__((noinline)) static void nav_step_leave(nav_ctrl_t *c, const nav_sensors_t *s)
{
    fx_q16_t reading[NAV_GUARD_MAX_BEAMS];
    uint32_t present = nav_guard_read(&c->def.guard, s, reading);
    nav_select_leave(&c->sel, &c->def, c->goal_dist,
                     nav_guard_free_towards(&c->def.guard, reading, present, c->in[0]));
}

/* The guard on the rules' (v, w) in out[0..1]. Its readings in a frame of
 * its own (not inlined), for the same reason: in nav_step's frame they
 * lay under the inference, the deepest path (512 bytes with them). */
__attribute__((noinline)) static void nav_step_guard(nav_ctrl_t *c, const nav_sensors_t *s,
                                                     uint32_t dt, fx_q16_t *out,
                                                     nav_command_t *cmd)
{
    fx_q16_t reading[NAV_GUARD_MAX_BEAMS];
    uint32_t present = nav_guard_read(&c->def.guard, s, reading);
    nav_guard_forward(&c->guard_mem, &c->def, &c->drive, reading, present, dt, &out[0], cmd);
    nav_guard_turn_out(c, reading, &out[0], &out[1], cmd);
    nav_guard_turn_seen(&c->def.guard, reading, out[0], &out[1], cmd);
}

void nav_step(nav_ctrl_t *c, const nav_sensors_t *s, nav_command_t *cmd)
{
    FW_REQUIRE(c != 0 && s != 0 && cmd != 0);
    uint32_t dt = 0;
    if (c->have_t != 0u) {
        dt = s->t_ms - c->last_t_ms; /* unsigned: wraps correctly */
        if (dt > NAV_MAX_DT_MS) {
            dt = NAV_MAX_DT_MS;
        }
    }
    c->last_t_ms = s->t_ms;
    c->have_t = 1;
    cmd->base = c->sel.active;

    /* A contact stops the robot before anything else runs. */
    if (s->bumpers != 0u) {
        nav_halt(c, cmd, NAV_BUMPED);
        return;
    }

    nav_perceive(c, s, dt, c->in);
    if (c->goal_dist <= c->def.goal_tolerance_m) {
        nav_halt(c, cmd, NAV_AT_GOAL);
        return;
    }

    if (c->sel.active != NAV_BG) { /* only a wall follower leaves */
        nav_step_leave(c, s);
    }
    nav_base_t b = nav_select_update(&c->sel, &c->def, c->goal_dist, c->in[0]);
    FW_ASSERT(b < NAV_N_BASES && c->def.base[b] != 0); /* nav_init checked every base */
    fx_q16_t out[FZ_MAX_OUTPUTS];
    out[0] = 0; /* LinVel and RotVel: fz_eval writes every output */
    out[1] = 0;
    (void)fz_eval(c->def.base[b], &c->work, c->in, out);
    nav_step_guard(c, s, dt, out, cmd);
    nav_select_held(&c->sel, &c->def,
                    (cmd->guard == NAV_GUARD_LIMITED || cmd->guard == NAV_GUARD_TURNING) &&
                        cmd->v_limit < NAV_HELD_SPEED,
                    c->in[0]);
    nav_report(c, cmd);
    nav_drive_update(&c->drive, &c->def, out[0], out[1], dt, cmd);
    cmd->base = b;
    cmd->status = NAV_RUNNING;
}

const char *nav_status_code_str(nav_status_code_t s)
{
    switch (s) {
    case NAV_OK: return "ok";
    case NAV_ERR_NULL: return "a rule base or the controller is missing";
    case NAV_ERR_ENGINE: return "a rule base's tables are inconsistent";
    case NAV_ERR_SHAPE: return "a rule base does not have Heading plus one input per sensor group, and LinVel and RotVel";
    case NAV_ERR_GROUPS: return "bad sensor groups (count, or the left/right group index)";
    case NAV_ERR_PARAM: return "a limit that must be positive is not";
    case NAV_ERR_DEFUZZ:
        return "a rule base has an output whose terms are no chain (this build defuzzifies chains only)";
    case NAV_ERR_GRID:
        return "a rule base has no rule grid (an incomplete rule base; this build infers by grid only)";
    }
    return "unknown error";
}
