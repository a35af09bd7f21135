/* fz_cog.c: the ends of the centre-of-gravity integration (fz_cog.h). */
#include "fz_cog.h"

void fz_cog_begin(fz_cog_t *g, const fz_var_t *v)
{
    g->min = v->min;
    g->shift = 0;
    g->area2 = 0;
    g->moment6 = 0;
    /* The smallest shift that brings the span (< 2^32) under 2^16. */
    uint32_t wide = (uint32_t)((uint64_t)((int64_t)v->max - (int64_t)v->min) >> 16);
    g->shift = wide == 0u ? 0u : 32u - (uint32_t)__builtin_clz(wide);
}

int fz_cog_end(const fz_cog_t *g, const fz_var_t *v, fx_q16_t *out)
{
    if (g->area2 <= 0) {
        *out = v->default_value;
        return 0;
    }
    int64_t den = 3 * g->area2;
    int64_t uc = (g->moment6 + den / 2) / den;
    int64_t xr = (int64_t)v->min + (uc << g->shift) + (int64_t)((1u << g->shift) >> 1);
    *out = fx_q16_clamp(fx_q16_sat(xr), v->min, v->max);
    return 1;
}

#if defined(__OPTIMIZE_SIZE__)
fx_q16_t fz_edge_at(fx_q16_t lo, fx_q16_t hi, fx_q15_t h)
{
    return fz_edge_at_inline(lo, hi, h);
}
#endif
