/* nav_guard_mem.c: the clearance guard's short memory (nav.h,
 * nav_guard_mem_t): points in the robot's frame, carried by its motion,
 * cleared by beams that see past them. */
#include "../fw_assert.h"
#include "nav_guard_mem.h"

#define NAV_MEM_KEEP_BESIDE_M FX_Q16_RATIO(3, 10) /* beyond the corridor's side */
#define NAV_MEM_SEE_PAST_M FX_Q16_RATIO(5, 100)   /* a reading this much farther clears */
#define NAV_MEM_MAX_TURN FX_Q16_RATIO(1, 2)       /* rad per step the series hold for */

/* Out of line: inlined, its division came seven times (16 bytes of flash). */
__attribute__((noinline)) static fx_q16_t nav_mm_q16(int16_t mm)
{
    return (fx_q16_t)(((int32_t)mm * 65536) / 1000);
}

static int16_t nav_q16_mm(fx_q16_t m)
{
    int64_t mm = ((int64_t)m * 1000) / 65536;
    return (int16_t)(mm > INT16_MAX ? INT16_MAX : mm < INT16_MIN ? INT16_MIN : mm);
}

void nav_small_rot(fx_q16_t a, int32_t *c, int32_t *s)
{
    /* |a| <= 2^15: a^2 <= 2^30, a2 <= 2^14, a2 a <= 2^29, a2^2 <= 2^28, so
     * every product and quotient is the 64-bit one's, in 32 bits (and the
     * M4 divides 32 bits itself). */
    FW_REQUIRE(a >= -NAV_MEM_MAX_TURN && a <= NAV_MEM_MAX_TURN);
    int32_t a2 = (a * a) / 65536; /* Q15.16 */
    int32_t a3 = (a2 * a) / 65536;
    int32_t a4 = (a2 * a2) / 65536;
    *c = (65536 - a2 / 2 + a4 / 24) / 4;
    *s = (a - a3 / 6) / 4;
}

/* v / 2^14, truncated as `/` does, out of line: four uses in one step. */
__attribute__((noinline)) static int64_t nav_q14(int64_t v)
{
    return v / 16384;
}

/* Out of line: the two loops that drop points share it. */
__attribute__((noinline)) static void nav_mem_drop(nav_guard_mem_t *m, uint8_t i)
{
    m->n--;
    m->x_mm[i] = m->x_mm[m->n];
    m->y_mm[i] = m->y_mm[m->n];
}

void nav_mem_carry(nav_guard_mem_t *m, const nav_def_t *d, const nav_drive_t *moved, uint32_t dt_ms)
{
    /* the wheels' travel: ds along the mean heading, turned by dth */
    int64_t ds = fx_sdiv64(((int64_t)moved->left + moved->right) / 2 * (int64_t)dt_ms, 1000);
    int64_t dl = fx_sdiv64(((int64_t)moved->right - moved->left) * (int64_t)dt_ms, 1000);
    int64_t dth = d->wheel_base_m > 0 ? fx_sdiv64(dl * 65536, d->wheel_base_m) : 0;
    if (dth > NAV_MEM_MAX_TURN || dth < -NAV_MEM_MAX_TURN) {
        m->n = 0; /* turned too far in one step to follow */
        return;
    }
    int32_t hc, hs;
    nav_small_rot((fx_q16_t)(dth / 2), &hc, &hs);
    /* |hc|, |hs| <= 2^14 (nav_small_rot): the products fit 32 bits, and c
     * and s 16, so the loop's products are 64 x 32 bits (12 bytes). */
    int32_t c = (hc * hc - hs * hs) / 16384, s = (2 * hc * hs) / 16384;
    int64_t tx = nav_q14(ds * hc), ty = nav_q14(ds * hs);
    for (uint8_t i = 0; i < m->n && i < NAV_GUARD_MEMORY; i++) {
        int64_t x = (int64_t)nav_mm_q16(m->x_mm[i]) - tx, y = (int64_t)nav_mm_q16(m->y_mm[i]) - ty;
        m->x_mm[i] = nav_q16_mm(fx_q16_sat(nav_q14(x * c + y * s)));
        m->y_mm[i] = nav_q16_mm(fx_q16_sat(nav_q14(y * c - x * s)));
    }
    /* Behind the front, or well beside. A point the front has reached would
     * be a contact (the bumpers' business): it was a spurious echo, or came
     * from a corner the body has turned past, and no beam can see past it
     * any more; kept, it would hold the robot for ever. */
    fx_q16_t side = fx_q16_add(d->guard.half_width_m, NAV_MEM_KEEP_BESIDE_M);
    for (uint8_t i = m->n; i > 0u; i--) {
        fx_q16_t x = nav_mm_q16(m->x_mm[i - 1u]), y = nav_mm_q16(m->y_mm[i - 1u]);
        if (x < d->guard.front_m || y > side || y < -side) {
            nav_mem_drop(m, (uint8_t)(i - 1u));
        }
    }
}

/* Whether beam b, reading r, sees past the remembered point (x, y);
 * cos_half (Q1.14) is the cosine of half the beam. A remembered point is
 * within 2^21.1 of the axle (int16 millimetres), a beam's origin within
 * 2^16.4 (int8 centimetres), so |vx|, |vy| < 2^22: the differences
 * cannot saturate (plain ones, not fx_q16_sub: 16 bytes), and with the
 * Q0.7 cosine and sine `along` is a 32-bit sum, as the 64-bit one it was. */
static int nav_mem_seen_past(const nav_guard_beam_t *b, int32_t cos_half, fx_q16_t r, fx_q16_t x,
                             fx_q16_t y)
{
    fx_q16_t vx = x - nav_cm(b->x_cm), vy = y - nav_cm(b->y_cm);
    FW_ASSERT(vx > -(1 << 22) && vx < (1 << 22) && vy > -(1 << 22) && vy < (1 << 22));
    int32_t along = (vx * b->cos_q7 + vy * b->sin_q7) / 128; /* Q15.16 */
    fx_q16_t dist = fx_q16_hypot(vx, vy);
    if (along <= 0 || (int64_t)along * 16384 < (int64_t)dist * cos_half) {
        return 0;
    }
    if (r == NAV_NO_ECHO) { /* nothing within its range */
        return dist < (fx_q16_t)(((int32_t)b->range_dm * 65536) / 10);
    }
    return r > fx_q16_add(dist, NAV_MEM_SEE_PAST_M);
}

void nav_mem_clear_seen(nav_guard_mem_t *m, const nav_guard_def_t *g, const fx_q16_t *reading,
                        uint32_t present)
{
    /* cos of the half beam: the quarter beam's angle, doubled */
    /* int16 squares: their difference fits 32 bits */
    int32_t cos_half =
        (g->cos_step_q14 * g->cos_step_q14 - g->sin_step_q14 * g->sin_step_q14) / 16384;
    for (uint8_t i = m->n; i > 0u; i--) {
        fx_q16_t x = nav_mm_q16(m->x_mm[i - 1u]), y = nav_mm_q16(m->y_mm[i - 1u]);
        for (uint8_t k = 0; k < g->n_beams && k < NAV_GUARD_MAX_BEAMS; k++) {
            if ((present & (1u << k)) != 0u &&
                nav_mem_seen_past(&g->beam[k], cos_half, reading[k], x, y)) {
                nav_mem_drop(m, (uint8_t)(i - 1u));
                break;
            }
        }
    }
}

void nav_mem_add(nav_guard_mem_t *m, fx_q16_t x, fx_q16_t y)
{
    uint8_t at = m->n;
    if (m->n == NAV_GUARD_MEMORY) { /* full: replace the farthest, if farther */
        at = 0;
        for (uint8_t i = 1; i < NAV_GUARD_MEMORY; i++) {
            at = m->x_mm[i] > m->x_mm[at] ? i : at;
        }
        if (nav_mm_q16(m->x_mm[at]) <= x) {
            return;
        }
    } else {
        m->n++;
    }
    m->x_mm[at] = nav_q16_mm(x);
    m->y_mm[at] = nav_q16_mm(y);
}

fx_q16_t nav_mem_ahead(const nav_guard_mem_t *m, const nav_guard_def_t *g)
{
    fx_q16_t ahead = NAV_NO_ECHO;
    for (uint8_t i = 0; i < m->n && i < NAV_GUARD_MEMORY; i++) {
        fx_q16_t y = nav_mm_q16(m->y_mm[i]);
        if (y <= g->half_width_m && y >= -g->half_width_m) {
            ahead = fx_q16_min(ahead, fx_q16_sub(nav_mm_q16(m->x_mm[i]), g->front_m));
        }
    }
    return ahead;
}
