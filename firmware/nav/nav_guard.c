/* nav_guard.c: the clearance guard (nav.h): never drive into a reading.
 *
 * A reading is in the way when some part of its beam at its range (the
 * arc between the beam's edges: the echo came from somewhere on it)
 * reaches into the corridor the body sweeps straight ahead, |y| <=
 * half_width; its distance ahead is the arc's nearest x less the front.
 * The bound on the speed is the dynamic window's admissible velocity with a
 * reaction time (Fox, Burgard & Thrun 1997; ARIA's ArActionLimiterForwards):
 * driving v for one period T and braking at a covers v T + v^2 / (2 a),
 * which must not exceed d - stop_gap, so
 * v <= sqrt((a T)^2 + 2 a (d - stop_gap)) - a T.
 *
 * What was seen in the way is remembered (nav_guard_mem.c) until a beam
 * sees past it, so that the wedge between two beams close in front, or a
 * sonar's blind range, does not let the robot drive into what it saw
 * coming.
 *
 * (The body moved along the arc the rules steer, instead of the straight
 * corridor, was measured too, on the suite's validation split: it cut the
 * speed more often beside obstacles, and the robots met more of them while
 * turning on the spot; docs/guard.md.) */
#include "../fw_assert.h"
#include "nav_guard_mem.h"

#define NAV_GUARD_DEFAULT_T_MS 100u
/* Only what is this near is remembered: farther things are seen again
 * before the robot can reach them (a Pioneer's front wedge between its
 * 10-degree sonars is blind within 0.62 m). */
#define NAV_GUARD_REMEMBER_M FX_Q16_INT(1)

/* Whether the robot has beam b's sensor in s. */
static int nav_guard_has(const nav_guard_beam_t *b, const nav_sensors_t *s)
{
    uint8_t i = (uint8_t)(b->sensor & (uint8_t)~NAV_GUARD_IR);
    if ((b->sensor & NAV_GUARD_IR) != 0u) {
        return i < s->n_ir && i < NAV_MAX_IR;
    }
    return i < s->n_sonar && i < NAV_MAX_SONARS;
}

/* The reading of a beam the robot has (clamped up to 0), or NAV_NO_ECHO. */
static fx_q16_t nav_guard_reading(const nav_guard_beam_t *b, const nav_sensors_t *s)
{
    uint8_t i = (uint8_t)(b->sensor & (uint8_t)~NAV_GUARD_IR);
    fx_q16_t r = (b->sensor & NAV_GUARD_IR) != 0u ? s->ir[i] : s->sonar[i];
    return r == NAV_NO_ECHO ? r : fx_q16_max(r, 0);
}

uint32_t nav_guard_read(const nav_guard_def_t *g, const nav_sensors_t *s, fx_q16_t *reading)
{
    uint32_t present = 0;
    for (uint8_t k = 0; k < g->n_beams && k < NAV_GUARD_MAX_BEAMS; k++) {
        int has = nav_guard_has(&g->beam[k], s);
        reading[k] = has ? nav_guard_reading(&g->beam[k], s) : NAV_NO_ECHO;
        present |= has ? 1u << k : 0u;
    }
    return present;
}

/* (c, s), Q1.14, turned by the angle whose cosine and sine are (rc, rs). */
static void nav_turn14(int32_t *c, int32_t *s, int32_t rc, int32_t rs)
{
    int32_t nc = (*c * rc - *s * rs) / 16384;
    int32_t ns = (*s * rc + *c * rs) / 16384;
    *c = nc;
    *s = ns;
}

void nav_guard_arc(const nav_guard_def_t *g, const nav_guard_beam_t *b, fx_q16_t r, fx_q16_t pt[6])
{
    /* the axis, then the right and left edges: two steps of a quarter
     * beam each way from the axis */
    int32_t dir[6];
    dir[0] = dir[2] = dir[4] = (int32_t)b->cos_q7 * 128;
    dir[1] = dir[3] = dir[5] = (int32_t)b->sin_q7 * 128;
    for (int k = 0; k < 2; k++) {
        nav_turn14(&dir[2], &dir[3], g->cos_step_q14, -g->sin_step_q14);
        nav_turn14(&dir[4], &dir[5], g->cos_step_q14, g->sin_step_q14);
    }
    fx_q16_t bx = nav_cm(b->x_cm), by = nav_cm(b->y_cm);
    for (int p = 0; p < 6; p += 2) {
        pt[p] = nav_along(bx, r, dir[p]);
        pt[p + 1] = nav_along(by, r, dir[p + 1]);
    }
}

fx_q16_t nav_along(fx_q16_t base, fx_q16_t r, int32_t dir)
{
    return fx_q16_sat((int64_t)base + (((int64_t)r * dir) >> 14));
}

/* When the arc of beam b at its reading r reaches into the corridor, the
 * point that stands for it: the arc's nearest x, and of its y the nearest
 * to the centre line (where it would stop the robot soonest); 0 when it
 * does not reach in. The edges bound the arc's nearest x and, for a beam
 * within 90 degrees of ahead, the y nearest the centre line (a beam at 90
 * degrees bulges out beside, away from it). */
static int nav_guard_in_way(const nav_guard_def_t *g, const nav_guard_beam_t *b, fx_q16_t r,
                            fx_q16_t *px, fx_q16_t *py)
{
    fx_q16_t pt[6]; /* the axis's, the right and the left edge's points */
    nav_guard_arc(g, b, r, pt);
    fx_q16_t lo = fx_q16_min(pt[3], pt[5]), hi = fx_q16_max(pt[3], pt[5]);
    if (lo > g->half_width_m || hi < -g->half_width_m) {
        return 0;
    }
    *px = fx_q16_min(fx_q16_min(pt[2], pt[4]), pt[0]);
    *py = fx_q16_clamp(0, lo, hi);
    return 1;
}

/* sqrt((a T)^2 + 2 a d) - a T for d >= 0, in m/s. */
static fx_q16_t nav_guard_bound(fx_q16_t a, uint32_t t_ms, fx_q16_t d)
{
    FW_REQUIRE(a >= 0 && t_ms <= NAV_MAX_DT_MS);
    /* 0 <= a T <= a < 2^31: its square is a 32 x 32-bit product. */
    int32_t at = (int32_t)fx_sdiv64((int64_t)a * (int64_t)t_ms, 1000); /* Q15.16 m/s */
    int64_t sq = (int64_t)at * at + 2 * (int64_t)a * (int64_t)d; /* Q31.32 */
    return fx_q16_sat((int64_t)fx_isqrt64((uint64_t)sq) - at);
}

void nav_guard_apply(nav_guard_mem_t *mem, const nav_def_t *d, const nav_drive_t *moved,
                     const nav_sensors_t *s, uint32_t dt_ms, fx_q16_t *v, nav_command_t *cmd)
{
    fx_q16_t reading[NAV_GUARD_MAX_BEAMS];
    uint32_t present = nav_guard_read(&d->guard, s, reading);
    nav_guard_forward(mem, d, moved, reading, present, dt_ms, v, cmd);
}

void nav_guard_forward(nav_guard_mem_t *mem, const nav_def_t *d, const nav_drive_t *moved,
                       const fx_q16_t *reading, uint32_t present, uint32_t dt_ms, fx_q16_t *v,
                       nav_command_t *cmd)
{
    const nav_guard_def_t *g = &d->guard;
    cmd->guard = NAV_GUARD_FREE;
    cmd->v_limit = NAV_NO_ECHO;
    if (g->enabled == 0u) {
        mem->n = 0;
        return;
    }
    fx_q16_t nearest = NAV_NO_ECHO;
    for (uint8_t k = 0; k < g->n_beams && k < NAV_GUARD_MAX_BEAMS; k++) {
        nearest = fx_q16_min(nearest, reading[k]);
    }
    nav_mem_carry(mem, d, moved, dt_ms);
    nav_mem_clear_seen(mem, g, reading, present);
    fx_q16_t ahead = NAV_NO_ECHO;
    for (uint8_t k = 0; k < g->n_beams && k < NAV_GUARD_MAX_BEAMS; k++) {
        fx_q16_t x, y;
        if (reading[k] != NAV_NO_ECHO && nav_guard_in_way(g, &g->beam[k], reading[k], &x, &y)) {
            ahead = fx_q16_min(ahead, fx_q16_sub(x, g->front_m));
            if (reading[k] <= NAV_GUARD_REMEMBER_M) {
                nav_mem_add(mem, x, y);
            }
        }
    }
    if (nearest < g->backoff_m) {
        cmd->guard = NAV_GUARD_BACKOFF;
        cmd->v_limit = -g->backoff_speed;
        *v = -g->backoff_speed;
        return;
    }
    ahead = fx_q16_min(ahead, nav_mem_ahead(mem, g));
    if (ahead == NAV_NO_ECHO) {
        return;
    }
    fx_q16_t free_m = fx_q16_max(fx_q16_sub(ahead, g->stop_gap_m), 0);
    cmd->v_limit = nav_guard_bound(d->accel_max, dt_ms != 0u ? dt_ms : NAV_GUARD_DEFAULT_T_MS,
                                   free_m);
    if (*v > cmd->v_limit) {
        *v = cmd->v_limit;
        cmd->guard = NAV_GUARD_LIMITED;
    }
}
