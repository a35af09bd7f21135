/*
 * fx.h: the fixed-point formats of the firmware core and their saturating
 * arithmetic. Freestanding: needs only <stdint.h>.
 *
 * Formats (the type name carries the format, as in CMSIS-DSP):
 *   fx_q16_t  signed Q15.16 in an int32_t: a crisp value (metres, m/s,
 *             degrees, deg/s, seconds). Range [-32768, 32768), step 1/65536.
 *   fx_q15_t  Q0.15 in an int16_t: a truth degree in [0, 1], where 1 is
 *             FX_Q15_ONE (32767). Negative values never occur in a degree.
 *
 * Every operation here saturates instead of wrapping; the saturation bounds
 * are FX_Q16_MIN and FX_Q16_MAX (and 0..FX_Q15_ONE for degrees).
 */
#ifndef FX_H
#define FX_H

#include <stdint.h>

typedef int32_t fx_q16_t;
typedef int16_t fx_q15_t;

#define FX_Q16_ONE ((fx_q16_t)0x10000)
#define FX_Q16_MAX ((fx_q16_t)INT32_MAX)
#define FX_Q16_MIN ((fx_q16_t)INT32_MIN)
#define FX_Q15_ONE ((fx_q15_t)0x7FFF)

/* An integer constant in Q15.16 (only for literal, in-range integers). */
#define FX_Q16_INT(n) ((fx_q16_t)((n) * 65536))
/* A rational constant num/den in Q15.16, rounded toward zero (compile time). */
#define FX_Q16_RATIO(num, den) ((fx_q16_t)(((int64_t)(num) * 65536) / (den)))

/* The saturating helpers below are inline on the host, where speed is
 * measured; built for size (-Os, the M4 image), where flash is counted,
 * they are called, and fx.c (FX_DEFINE) holds the one copy: inline, every
 * 64-bit add-and-saturate is some 20 bytes, and the core has a hundred.
 * There add and sub call sat rather than each holding a copy. */
#if defined(__OPTIMIZE_SIZE__)
fx_q16_t fx_q16_sat(int64_t v);
fx_q16_t fx_q16_add(fx_q16_t a, fx_q16_t b);
fx_q16_t fx_q16_sub(fx_q16_t a, fx_q16_t b);
#endif
#if !defined(__OPTIMIZE_SIZE__) || defined(FX_DEFINE)
#if defined(FX_DEFINE)
#define FX_FN __attribute__((noinline))
#else
#define FX_FN static inline
#endif
/* Clamp a 64-bit intermediate into the Q15.16 range. */
FX_FN fx_q16_t fx_q16_sat(int64_t v)
{
    if (v > (int64_t)FX_Q16_MAX) {
        return FX_Q16_MAX;
    }
    if (v < (int64_t)FX_Q16_MIN) {
        return FX_Q16_MIN;
    }
    return (fx_q16_t)v;
}

FX_FN fx_q16_t fx_q16_add(fx_q16_t a, fx_q16_t b)
{
    return fx_q16_sat((int64_t)a + (int64_t)b);
}

FX_FN fx_q16_t fx_q16_sub(fx_q16_t a, fx_q16_t b)
{
    return fx_q16_sat((int64_t)a - (int64_t)b);
}

#endif

/* a*b in Q15.16, rounded to nearest (ties away from zero), saturated. */
static inline fx_q16_t fx_q16_mul(fx_q16_t a, fx_q16_t b)
{
    int64_t p = (int64_t)a * (int64_t)b;
    p += (p >= 0) ? 0x8000 : -0x8000;
    return fx_q16_sat(p / 65536);
}

/* a/b in Q15.16, rounded toward zero, saturated; b == 0 gives +-MAX (0/0: 0). */
fx_q16_t fx_q16_div(fx_q16_t a, fx_q16_t b);

static inline fx_q16_t fx_q16_abs(fx_q16_t a)
{
    return (a == FX_Q16_MIN) ? FX_Q16_MAX : (a < 0 ? -a : a);
}

static inline fx_q16_t fx_q16_min(fx_q16_t a, fx_q16_t b) { return a < b ? a : b; }
static inline fx_q16_t fx_q16_max(fx_q16_t a, fx_q16_t b) { return a > b ? a : b; }

static inline fx_q16_t fx_q16_clamp(fx_q16_t v, fx_q16_t lo, fx_q16_t hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

static inline fx_q15_t fx_q15_min(fx_q15_t a, fx_q15_t b) { return a < b ? a : b; }
static inline fx_q15_t fx_q15_max(fx_q15_t a, fx_q15_t b) { return a > b ? a : b; }

/* a*b of two degrees in [0, ONE]; ONE*x == x exactly. */
static inline fx_q15_t fx_q15_mul(fx_q15_t a, fx_q15_t b)
{
    if (a >= FX_Q15_ONE) {
        return b;
    }
    if (b >= FX_Q15_ONE) {
        return a;
    }
    return (fx_q15_t)(((int32_t)a * (int32_t)b + 16384) >> 15);
}

/* Integer square root of a 64-bit unsigned value: floor(sqrt(v)). */
uint32_t fx_isqrt64(uint64_t v);

/* sqrt(x*x + y*y) in Q15.16, saturated; within 1 LSB plus a relative
 * 1e-9 (fx_polar.c). */
fx_q16_t fx_q16_hypot(fx_q16_t x, fx_q16_t y);

/* atan2(y, x) in degrees, Q15.16, in (-180, 180]; atan2(0, 0) == 0.
 * Error below 1e-5 degree (fx_polar.c). */
fx_q16_t fx_atan2_deg(fx_q16_t y, fx_q16_t x);

/* Both at once, with one division: the vector (x, y)'s length and its
 * direction in degrees, as fx_q16_hypot and fx_atan2_deg give them. */
void fx_polar(fx_q16_t x, fx_q16_t y, fx_q16_t *length, fx_q16_t *deg);

/* Wrap an angle in degrees (Q15.16) into (-180, 180]. */
fx_q16_t fx_wrap_deg(fx_q16_t deg);

/* n / d of 64-bit integers, truncated toward zero exactly as C's `/`
 * (d != 0; not INT64_MIN / -1). The M4 divides only 32 bits: gcc calls
 * libgcc's __aeabi_ldivmod and __udivmoddi4 (872 bytes of flash) for every
 * 64-bit `/`, so the core divides through fx_sdiv64. Built for size (-Os,
 * the M4 image) that is fx_sdiv64_soft (fx_div.c: a shift-and-subtract
 * loop of at most 64 steps); on the host, where speed is measured, it is
 * the `/` itself. */
uint64_t fx_udiv64_soft(uint64_t n, uint64_t d);
int64_t fx_sdiv64_soft(int64_t n, int64_t d);
#if defined(__OPTIMIZE_SIZE__)
#define fx_sdiv64 fx_sdiv64_soft
#else
static inline int64_t fx_sdiv64(int64_t n, int64_t d) { return n / d; }
#endif

#endif /* FX_H */
