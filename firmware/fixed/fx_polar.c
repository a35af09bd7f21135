/*
 * fx_polar.c: the length and direction of a vector, as the controller needs
 * them every step (distance and bearing to the goal).
 *
 * Both come from one reduction to the first octant: t = min(|x|,|y|) /
 * max(|x|,|y|) in [0, 1] (Q2.30, one division), then a polynomial in
 * s = t^2 (Horner, a multiplication per coefficient):
 *   atan(t) = t * G(s)              (degrees; error below 2e-6 degree)
 *   hypot   = max * sqrt(1 + s)      (relative error below 1e-9 plus rounding)
 * and the octant's symmetries. The coefficients are Chebyshev fits, near
 * minimax, printed by tools/fx-coefficients. This replaced a 24-step CORDIC
 * and a 32-step bit-by-bit square root, at a tenth of the cost.
 *
 * Formats: inputs and results Q15.16; t, s and sqrt(1 + s) Q2.30; G and the
 * angle before rounding Q8.24 degrees. Intermediate products stay below
 * 2^62; the hypotenuse saturates at FX_Q16_MAX.
 */
#include "fx.h"

/* atan(t) / t in degrees, Q8.24, highest power of s first. */
static const int32_t fx_atan_poly[9] = {2659128,    -15121878, 40505367,   -71680036, 102070539,
                                        -136478272, 192174603, -320418372, 961263651};
/* sqrt(1 + s), Q2.30, highest power of s first. */
static const int32_t fx_hypot_poly[10] = {461383,    -2900604,  8669980,    -17217989, 27544539,
                                          -41501852, 67045139, -134212941, 536870770, 1073741825};

#define FX_Q30 ((int64_t)1 << 30)

/* p(s) by Horner; |p| < 2^31 and 0 <= s <= 2^30 on [0, 1], so every
 * product fits in 62 bits. The partial sums can be negative: >> on them
 * is the arithmetic shift that gcc and clang define, as
 * fixed-point code such as CMSIS-DSP assumes; it is the same on the host
 * and on the M4 (the golden vectors check it). */
static int64_t fx_poly(const int32_t *c, uint32_t n, int32_t s)
{
    int64_t acc = c[0];
    for (uint32_t k = 1; k < n; k++) {
        acc = ((acc * s + (FX_Q30 >> 1)) >> 30) + c[k]; /* rounded: no drift */
    }
    return acc;
}

typedef struct {
    uint32_t big;   /* max(|x|, |y|) */
    int32_t t, s;   /* min(|x|, |y|) / big and its square, Q2.30 */
    uint32_t steep; /* |y| > |x|: the angle is 90 - atan(t) */
} fx_octant_t;

static void fx_octant(fx_q16_t x, fx_q16_t y, fx_octant_t *o)
{
    /* |x|, |y| <= 2^31 fit uint32_t (INT32_MIN's too, as 2^31). */
    uint32_t ax = x < 0 ? 0u - (uint32_t)x : (uint32_t)x;
    uint32_t ay = y < 0 ? 0u - (uint32_t)y : (uint32_t)y;
    o->steep = ay > ax;
    o->big = o->steep ? ay : ax;
    uint64_t small = o->steep ? ax : ay;
    /* small <= big <= 2^31: small << 30 fits, and the ratio is <= 2^30. */
    /* The operands fit a signed division (small << 30 < 2^61). */
    o->t = o->big == 0u ? 0 : (int32_t)fx_sdiv64((int64_t)(small << 30), (int64_t)o->big);
    /* 0 <= t <= 2^30: a 32 x 32-bit product. */
    o->s = (int32_t)(((uint64_t)(uint32_t)o->t * (uint32_t)o->t) >> 30);
}

static fx_q16_t fx_octant_hypot(const fx_octant_t *o)
{
    uint64_t h = (uint64_t)fx_poly(fx_hypot_poly, 10, o->s); /* 1 .. 1.42, Q2.30 */
    /* big <= 2^31 and h < 2^31: a 32 x 32-bit product. */
    uint64_t r = ((uint64_t)o->big * (uint32_t)h + (1u << 29)) >> 30;
    return r > (uint64_t)FX_Q16_MAX ? FX_Q16_MAX : (fx_q16_t)r;
}

static fx_q16_t fx_octant_atan2(const fx_octant_t *o, fx_q16_t x, fx_q16_t y)
{
    /* t, G >= 0: the products are non-negative, so shifts are exact. */
    uint64_t g = (uint64_t)fx_poly(fx_atan_poly, 9, o->s);          /* Q8.24, 45..57.3 */
    /* t <= 2^30, g < 2^30: a 32 x 32-bit product. */
    uint64_t tg = (uint64_t)(uint32_t)o->t * (uint32_t)g;
    int32_t a = (int32_t)((tg >> 30) + 128u) >> 8; /* Q15.16, 0..45 */
    const int32_t d90 = 90 * 65536;
    a = o->steep ? d90 - a : a;
    a = x < 0 ? 2 * d90 - a : a;
    a = y < 0 ? -a : a;
    /* Just below the negative x axis, -180 + (less than an LSB) rounds to
     * -180, which is +180 in (-180, 180]. */
    a = a <= -2 * d90 ? 2 * d90 : a;
    return o->big == 0u ? 0 : a;
}

fx_q16_t fx_q16_hypot(fx_q16_t x, fx_q16_t y)
{
    fx_octant_t o;
    fx_octant(x, y, &o);
    return fx_octant_hypot(&o);
}

fx_q16_t fx_atan2_deg(fx_q16_t y, fx_q16_t x)
{
    fx_octant_t o;
    fx_octant(x, y, &o);
    return fx_octant_atan2(&o, x, y);
}

void fx_polar(fx_q16_t x, fx_q16_t y, fx_q16_t *length, fx_q16_t *deg)
{
    fx_octant_t o;
    fx_octant(x, y, &o);
    *length = fx_octant_hypot(&o);
    *deg = fx_octant_atan2(&o, x, y);
}
