/* nav_select.c: behaviour arbitration among BG, BL and BR (paper, section 2).
 *
 * Distance-memory selector: while BG runs, the smallest distance to the
 * goal is memorised. When the distance grows past that memory by more than
 * memory_margin_m, the robot is going round an obstacle: BL or BR takes
 * over. It hands back to BG once the distance drops below the memorised
 * value.
 *
 * Wall-following timeout (distance selector, wall_timeout_steps > 0): a
 * wall follower that has run that many control steps without the distance
 * falling below the memory hands back to BG, and the memory restarts at
 * the distance there. Without it the distance memory can loop for ever: in
 * a room whose way out is a door the wall follower passes (the built-in
 * world "narrow"), the robot follows the walls round the room, BG drives it
 * back to the same wall, and the memorised distance is never beaten. BG
 * from another point of the loop heads for the goal along another line. 0
 * is the paper's selector.
 *
 * Bearing selector: from BG to obstacle avoidance when |bearing| exceeds
 * bearing_enter_deg (145), back when it falls below bearing_exit_deg (45).
 *
 * Held by the guard (nav_select_held): goal seeking that the clearance
 * guard keeps at a standstill for NAV_HELD_STEPS steps is stuck in front
 * of something its rules do not turn away from; the distance selector then
 * hands over to the wall follower as if the distance had grown, and the
 * usual rule hands back.
 *
 * Both pick the side by the sign of the bearing at the switch: a goal on
 * the left means the robot turned right to get round the obstacle, which
 * is then on its left, so it follows that wall (BL); likewise BR.
 *
 * Both sides in turn, for longer each time (distance selector, with the
 * timeout): a bout of wall following that times out chose the side that
 * does not lead out (a wall's end attached to the room, a room's door the
 * other way round), so the next bout takes the other side, and each
 * timeout doubles the next bout's length, up to NAV_MAX_TRIES doublings:
 * the search for a way out of unknown direction along a boundary from
 * where it was met (the doubling search of Baeza-Yates, Culberson and
 * Rawlins, "Searching in the plane", 1993). Getting NAV_PROGRESS_M nearer the goal than ever starts
 * both again: it is a new obstacle.
 *
 * Leaving where the way to the goal is free (nav_select_leave, distance
 * selector, leave_step_m > 0): the paper's rule leaves a wall only once
 * the robot is nearer the goal than where it met it, so a wall follower
 * passes a door or a wall's end that opens towards the goal and goes on
 * round the room. DistBug (Kamon and Rivlin, 1997) leaves as soon as the
 * free range F towards the goal would take the robot step nearer than the
 * memorised distance, d - F <= mem - step: driving F then beats the
 * memory, so the leave cannot cycle. F is what the guard's beams that look
 * towards the goal see (nav_guard_free.c), less the front and the guard's
 * stopping gap.
 */
#include "../fw_assert.h"
#include "nav.h"

/* Nearer the goal than ever by this much is progress. */
#define NAV_PROGRESS_M FX_Q16_RATIO(25, 100)

static nav_base_t nav_avoid_side(const nav_select_t *s, fx_q16_t bearing_deg)
{
    int left = bearing_deg >= 0;
    if (s->flip != 0u) {
        left = !left;
    }
    return left ? NAV_BL : NAV_BR;
}

static uint32_t nav_timeout(const nav_select_t *s, const nav_def_t *d)
{
    return (uint32_t)d->wall_timeout_steps << s->tries;
}

static void nav_progress(nav_select_t *s, fx_q16_t dist)
{
    if (dist < fx_q16_sub(s->best_dist, NAV_PROGRESS_M)) {
        s->best_dist = dist;
        s->tries = 0;
        s->flip = 0;
    }
}

void nav_select_leave(nav_select_t *s, const nav_def_t *d, fx_q16_t dist, fx_q16_t free_m)
{
    FW_REQUIRE(s != 0 && d != 0 && s->active < NAV_N_BASES);
    if (d->selector != NAV_SEL_DISTANCE || d->leave_step_m <= 0 || s->primed == 0u ||
        s->active == NAV_BG || free_m <= 0) {
        return;
    }
    if (fx_q16_sub(dist, free_m) <= fx_q16_sub(s->mem_dist, d->leave_step_m)) {
        s->active = NAV_BG;
        s->mem_dist = dist;
        s->wall_steps = 0;
    }
}

void nav_select_held(nav_select_t *s, const nav_def_t *d, int held, fx_q16_t bearing_deg)
{
    FW_REQUIRE(s != 0 && d != 0 && s->active < NAV_N_BASES);
    if (d->selector != NAV_SEL_DISTANCE || s->active != NAV_BG || held == 0) {
        s->held_steps = 0;
        return;
    }
    if (++s->held_steps >= NAV_HELD_STEPS) {
        s->active = nav_avoid_side(s, bearing_deg);
        s->wall_steps = 0;
        s->held_steps = 0;
        s->escaping = 1;
    }
}

nav_base_t nav_select_update(nav_select_t *s, const nav_def_t *d, fx_q16_t dist,
                             fx_q16_t bearing_deg)
{
    FW_REQUIRE(s != 0 && d != 0 && s->active < NAV_N_BASES);
    FW_REQUIRE(d->selector <= NAV_SEL_FIXED); /* nav_init checks the kind */
    switch (d->selector) {
    case NAV_SEL_FIXED:
        FW_REQUIRE(d->fixed_base < NAV_N_BASES);
        s->active = d->fixed_base < NAV_N_BASES ? d->fixed_base : NAV_BG;
        break;
    case NAV_SEL_BEARING: {
        fx_q16_t ab = fx_q16_abs(bearing_deg);
        if (s->active == NAV_BG) {
            if (ab > d->bearing_enter_deg) {
                s->active = nav_avoid_side(s, bearing_deg);
            }
        } else if (ab < d->bearing_exit_deg) {
            s->active = NAV_BG;
        }
        break;
    }
    case NAV_SEL_DISTANCE:
    default:
        if (s->primed == 0u) {
            s->primed = 1;
            s->mem_dist = dist;
            s->best_dist = dist;
            s->tries = 0;
            s->flip = 0;
            s->active = NAV_BG;
            s->wall_steps = 0;
        } else if (s->active == NAV_BG) {
            if (dist < s->mem_dist) {
                s->mem_dist = dist;
            } else if (dist > fx_q16_add(s->mem_dist, d->memory_margin_m)) {
                s->active = nav_avoid_side(s, bearing_deg);
                s->wall_steps = 0;
            }
        } else if (dist < s->mem_dist) {
            s->active = NAV_BG;
            s->mem_dist = dist;
        } else if (d->wall_timeout_steps > 0u && ++s->wall_steps >= nav_timeout(s, d)) {
            s->active = NAV_BG; /* the timeout: BG from here, a fresh memory */
            s->mem_dist = dist;
            s->flip ^= 1u;
            s->tries = s->tries < NAV_MAX_TRIES ? (uint8_t)(s->tries + 1u) : s->tries;
        }
        nav_progress(s, dist);
        break;
    }
    if (s->active == NAV_BG) {
        s->escaping = 0;
    }
    FW_ASSERT(s->active < NAV_N_BASES && s->tries <= NAV_MAX_TRIES);
    return s->active;
}
