/* nav_guard_mem.h: the clearance guard's insides, shared by nav_guard.c,
 * nav_guard_mem.c and nav_guard_turn.c: the beams' readings and edges, and
 * the short memory (nav_guard_mem_t in nav.h). Points are kept in Q15.0
 * millimetres in the robot's frame; the functions take and give Q15.16
 * metres. */
#ifndef NAV_GUARD_MEM_H
#define NAV_GUARD_MEM_H

#include "nav.h"

/* Centimetres (Q7.0, a beam's position) to metres (Q15.16). */
static inline fx_q16_t nav_cm(int8_t cm)
{
    return (fx_q16_t)(((int32_t)cm * 65536) / 100);
}

/* The readings of g's beams (NAV_NO_ECHO for a missing sensor or no echo,
 * others clamped up to 0) into reading[k]; bit k of the result is set when
 * the robot has beam k's sensor. */
uint32_t nav_guard_read(const nav_guard_def_t *g, const nav_sensors_t *s, fx_q16_t *reading);
/* The three points of beam b's arc at reading r that stand for it, as x, y
 * pairs (m, Q15.16, robot frame) in pt[0..5]: its axis's, then its right
 * and left edges' (half the widest beam off its axis). */
void nav_guard_arc(const nav_guard_def_t *g, const nav_guard_beam_t *b, fx_q16_t r,
                   fx_q16_t pt[6]);
/* nav_guard_apply and nav_guard_turn on readings already taken by
 * nav_guard_read (nav_step reads the beams once for both). */
void nav_guard_forward(nav_guard_mem_t *mem, const nav_def_t *d, const nav_drive_t *moved,
                       const fx_q16_t *reading, uint32_t present, uint32_t dt_ms, fx_q16_t *v,
                       nav_command_t *cmd);
void nav_guard_turn_seen(const nav_guard_def_t *g, const fx_q16_t *reading, fx_q16_t v,
                         fx_q16_t *w_deg, nav_command_t *cmd);
/* How far the robot could drive towards bearing_deg (degrees, Q15.16,
 * from ahead, anticlockwise) before the guard stops it, m (Q15.16): the
 * nearest of the readings (a beam's range when it has no echo) of the
 * watched beams that look that way (nav_guard_free.c), less the front and
 * the stopping gap; 0 or less when no beam looks that way, or the way is
 * short. */
fx_q16_t nav_guard_free_towards(const nav_guard_def_t *g, const fx_q16_t *reading,
                                uint32_t present, fx_q16_t bearing_deg);
/* The farthest a reading can be and still stop a turn on the spot (the
 * body's reach with the rear's margin, nav_guard_turn.c); 0 without a body
 * outline (turning is not watched). */
fx_q16_t nav_guard_swing(const nav_guard_def_t *g);

/* base + r * dir (dir a cosine or sine in Q1.14), saturated, Q15.16. */
fx_q16_t nav_along(fx_q16_t base, fx_q16_t r, int32_t dir);

/* cos and sin (Q1.14) of a small angle a (radians, Q15.16, |a| <= 0.5): the
 * series to the a^4 and a^3 terms (errors below 3e-4). */
void nav_small_rot(fx_q16_t a, int32_t *c, int32_t *s);

/* Move the points by the robot's motion over dt_ms at the wheel speeds
 * moved (the last step's command), and forget those behind the front or
 * more than 0.3 m beside the corridor, or all after a turn of more than
 * half a radian in one step. */
void nav_mem_carry(nav_guard_mem_t *m, const nav_def_t *d, const nav_drive_t *moved,
                   uint32_t dt_ms);
/* Forget the points a beam covers and reads past (reading[k] is beam k's,
 * NAV_NO_ECHO when it saw nothing; bit k of present is set when the robot
 * has beam k's sensor this step: a missing one is no evidence). */
void nav_mem_clear_seen(nav_guard_mem_t *m, const nav_guard_def_t *g, const fx_q16_t *reading,
                        uint32_t present);
/* Remember (x, y); when full, in place of the farthest ahead if that is
 * farther. */
void nav_mem_add(nav_guard_mem_t *m, fx_q16_t x, fx_q16_t y);
/* The nearest remembered point in the corridor, as its distance ahead of
 * the front (metres), or NAV_NO_ECHO. */
fx_q16_t nav_mem_ahead(const nav_guard_mem_t *m, const nav_guard_def_t *g);

#endif /* NAV_GUARD_MEM_H */
