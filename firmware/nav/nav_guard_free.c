/* nav_guard_free.c: how far the robot can drive towards a bearing, from
 * the guard's beams (nav_guard_mem.h, nav_guard_free_towards), for the
 * selector's DistBug leave rule (nav_select.c).
 *
 * A beam looks towards the bearing when its axis lies within three
 * quarters of a beam of it (NAV_FREE_COVER_STEPS quarter steps: 18.75
 * degrees for 25-degree sonars, a little past the beam's edge, so that a
 * Pioneer's side sonar vouches for a door just behind its side). Where no
 * beam does (between a Pioneer's 50- and 90-degree sonars), the nearest
 * beam on each side within twice that, both together, bound the wedge
 * between them. Chosen on the suite's validation split (docs/guard.md). */
#include "nav_guard_mem.h"

#define NAV_FREE_COVER_STEPS 3

/* A beam's axis in degrees (Q15.16) from its Q0.7 cosine and sine. */
static fx_q16_t nav_beam_deg(const nav_guard_beam_t *b)
{
    return fx_atan2_deg((fx_q16_t)b->sin_q7 * 512, (fx_q16_t)b->cos_q7 * 512);
}

/* What beam k leaves free along its axis: its reading, or its range when
 * it has no echo (an IR beam's short range bounds what it vouches for). */
static fx_q16_t nav_beam_free(const nav_guard_def_t *g, const fx_q16_t *reading, uint8_t k)
{
    if (reading[k] != NAV_NO_ECHO) {
        return reading[k];
    }
    return (fx_q16_t)(((int32_t)g->beam[k].range_dm * 65536) / 10);
}

/* The nearest free range of the beams within cover of the bearing, or else
 * of the two nearest either side of it within twice that; NAV_NO_ECHO when
 * neither. */
static fx_q16_t nav_free_seen(const nav_guard_def_t *g, const fx_q16_t *reading,
                              uint32_t present, fx_q16_t bearing_deg, fx_q16_t cover)
{
    fx_q16_t free_m = NAV_NO_ECHO, side_free[2] = {NAV_NO_ECHO, NAV_NO_ECHO};
    fx_q16_t side_off[2] = {2 * cover + 1, 2 * cover + 1};
    for (uint8_t k = 0; k < g->n_beams && k < NAV_GUARD_MAX_BEAMS; k++) {
        fx_q16_t off = fx_wrap_deg(fx_q16_sub(bearing_deg, nav_beam_deg(&g->beam[k])));
        int side = off > 0; /* 1: the beam lies clockwise of the bearing */
        if ((present & (1u << k)) == 0u) {
            continue;
        }
        if (fx_q16_abs(off) <= cover) {
            free_m = fx_q16_min(free_m, nav_beam_free(g, reading, k));
        }
        if (fx_q16_abs(off) < side_off[side]) {
            side_off[side] = fx_q16_abs(off);
            side_free[side] = nav_beam_free(g, reading, k);
        }
    }
    if (free_m == NAV_NO_ECHO && side_free[0] != NAV_NO_ECHO && side_free[1] != NAV_NO_ECHO) {
        free_m = fx_q16_min(side_free[0], side_free[1]);
    }
    return free_m;
}

fx_q16_t nav_guard_free_towards(const nav_guard_def_t *g, const fx_q16_t *reading,
                                uint32_t present, fx_q16_t bearing_deg)
{
    fx_q16_t cover = NAV_FREE_COVER_STEPS * fx_atan2_deg(g->sin_step_q14, g->cos_step_q14);
    fx_q16_t free_m = nav_free_seen(g, reading, present, bearing_deg, cover);
    if (free_m == NAV_NO_ECHO) { /* no beam looks that way */
        return 0;
    }
    return fx_q16_sub(free_m, fx_q16_add(g->front_m, g->stop_gap_m));
}
