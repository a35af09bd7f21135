/* fx.c: the out-of-line fixed-point helpers (see fx.h for the formats). */
#if defined(__OPTIMIZE_SIZE__)
#define FX_DEFINE
#endif
#include "fx.h"

fx_q16_t fx_q16_div(fx_q16_t a, fx_q16_t b)
{
    if (b == 0) {
        if (a == 0) {
            return 0;
        }
        return a > 0 ? FX_Q16_MAX : FX_Q16_MIN;
    }
    return fx_q16_sat(fx_sdiv64((int64_t)a * 65536, (int64_t)b));
}

uint32_t fx_isqrt64(uint64_t v)
{
    /* Bit-by-bit square root: exactly 32 iterations, no division. */
    uint64_t rem = 0;
    uint64_t root = 0;
    for (int i = 0; i < 32; i++) {
        root <<= 1;
        rem = (rem << 2) | (v >> 62);
        v <<= 2;
        uint64_t trial = (root << 1) | 1u;
        if (rem >= trial) {
            rem -= trial;
            root |= 1u;
        }
    }
    return (uint32_t)root;
}

fx_q16_t fx_wrap_deg(fx_q16_t deg)
{
    /* One subtraction of a multiple of 360 brings any int32 into range. */
    const int64_t full = 360 * 65536;
    const int64_t half = 180 * 65536;
    if (deg > -half && deg <= half) {
        return deg; /* nearly always: skip the 64-bit remainder */
    }
    /* deg and 360 * 65536 fit 32 bits: the M4's own divider, not libgcc. */
    int64_t d = deg % (int32_t)full;
    if (d > half) {
        d -= full;
    } else if (d <= -half) {
        d += full;
    }
    return (fx_q16_t)d;
}
