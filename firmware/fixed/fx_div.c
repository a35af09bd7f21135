/* fx_div.c: 64-bit division without libgcc (fx.h, fx_sdiv64). Exact: the
 * quotient truncated toward zero, as C's `/` gives it
 * (tests/unit/test_fx_div.c compares the two). */
#include "../fw_assert.h"
#include "fx.h"

uint64_t fx_udiv64_soft(uint64_t n, uint64_t d)
{
    FW_REQUIRE(d != 0u);
    if (d > n) {
        return 0;
    }
    /* n >= d > 0: align d's top bit with n's, then one quotient bit per
     * step, at most 64 steps (no 32-bit shortcut: flash, not time, is
     * what the M4 image counts; 12 bytes). */
    uint32_t shift = (uint32_t)(__builtin_clzll(d) - __builtin_clzll(n));
    d <<= shift;
    uint64_t q = 0;
    for (uint32_t i = 0; i <= shift; i++) {
        q <<= 1;
        if (n >= d) {
            n -= d;
            q |= 1u;
        }
        d >>= 1;
    }
    return q;
}

int64_t fx_sdiv64_soft(int64_t n, int64_t d)
{
    uint64_t un = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    uint64_t ud = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    uint64_t q = fx_udiv64_soft(un, ud);
    return (n < 0) != (d < 0) ? (int64_t)(0u - q) : (int64_t)q;
}
