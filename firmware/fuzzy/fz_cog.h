/*
 * fz_cog.h (internal to firmware/fuzzy): the centre-of-gravity integrator
 * shared by the two defuzzifiers, fz_defuzz.c (any set of terms: a sweep
 * over the sorted corners) and fz_defuzz_chain.c (terms in a chain: closed
 * forms).
 *
 * Integration runs in u = (x - min) >> shift, with shift chosen so that the
 * range spans at most 2^16 steps of u: then du * u * y stays below 2^50 per
 * piece and the sums stay well inside int64 for every bounded number of
 * pieces. The result's resolution is (max - min) / 2^16 or better.
 */
#ifndef FZ_COG_H
#define FZ_COG_H

#include "fz.h"

typedef struct {
    fx_q16_t min;
    uint32_t shift;
    int64_t area2;   /* twice the area, in du * degree */
    int64_t moment6; /* six times the first moment, in du * u * degree */
} fz_cog_t;

/* A term's corners with an open side at the range's end (both
 * defuzzifiers start from these). */
typedef struct {
    fx_q16_t a, b, c, d;
} fz_quad_t;

static inline fz_quad_t fz_quad(const fz_term_t *t, const fz_var_t *v)
{
    fz_quad_t q;
    int open_left = (t->flags & FZ_OPEN_LEFT) != 0u;
    int open_right = (t->flags & FZ_OPEN_RIGHT) != 0u;
    q.a = open_left ? v->min : t->a;
    q.b = open_left ? v->min : t->b;
    q.c = open_right ? v->max : t->c;
    q.d = open_right ? v->max : t->d;
    return q;
}

/* Four small functions each defuzzification calls: inline on the host,
 * where speed is measured, and one out-of-line copy when built for size
 * (-Os, the M4 image), where flash is counted. fz_cog.c defines
 * FZ_COG_DEFINE and includes this file to make that copy. */
#if defined(__OPTIMIZE_SIZE__)
int64_t fz_cog_u(const fz_cog_t *g, fx_q16_t x);
void fz_cog_begin(fz_cog_t *g, const fz_var_t *v);
fx_q16_t fz_edge_at(fx_q16_t lo, fx_q16_t hi, fx_q15_t h);
int fz_cog_end(const fz_cog_t *g, const fz_var_t *v, fx_q16_t *out);
#if defined(FZ_COG_DEFINE)
#define FZ_COG_FN
#endif
#else
#define FZ_COG_FN static inline
#endif

#if defined(FZ_COG_FN)
/* x in the integration variable u. */
FZ_COG_FN int64_t fz_cog_u(const fz_cog_t *g, fx_q16_t x)
{
    return (int64_t)(((uint64_t)((int64_t)x - (int64_t)g->min)) >> g->shift);
}

/* Start integrating over v's range. */
FZ_COG_FN void fz_cog_begin(fz_cog_t *g, const fz_var_t *v)
{
    g->min = v->min;
    g->area2 = 0;
    g->moment6 = 0;
    /* The smallest shift that brings the span (< 2^32) under 2^16. */
    uint32_t wide = (uint32_t)((uint64_t)((int64_t)v->max - (int64_t)v->min) >> 16);
    g->shift = wide == 0u ? 0u : 32u - (uint32_t)__builtin_clz(wide);
}

/* The x at which a straight edge from lo (degree 0) to hi (degree 1)
 * reaches degree h: lo + (hi - lo) * h / ONE, rounded half away from zero.
 * h / ONE is first made a Q16 fraction f = round(h * 65538 / 2^15), which
 * is h * 2^16 / 32767 rounded (0 at 0, exactly 2^16 at ONE); then
 * |hi - lo| * f < 2^49 and no division is left (on the M4 a 64-bit
 * division is a library call). */
FZ_COG_FN fx_q16_t fz_edge_at(fx_q16_t lo, fx_q16_t hi, fx_q15_t h)
{
    uint64_t f = ((uint64_t)(uint32_t)h * 65538u + 16384u) >> 15;
    int64_t span = (int64_t)hi - (int64_t)lo;
    uint64_t mag = (uint64_t)(span < 0 ? -span : span);
    /* mag < 2^32 and f <= 2^16 + 1: a 32 x 32-bit product. */
    int64_t step = (int64_t)(((uint64_t)(uint32_t)mag * (uint32_t)f + 32768u) >> 16);
    return (fx_q16_t)((int64_t)lo + (span < 0 ? -step : step));
}

/* The centre of gravity, or the default when the set is empty: the
 * defuzzifiers' common end. Returns 1 when a set was there. */
FZ_COG_FN int fz_cog_end(const fz_cog_t *g, const fz_var_t *v, fx_q16_t *out)
{
    if (g->area2 <= 0) {
        *out = v->default_value;
        return 0;
    }
    int64_t den = 3 * g->area2;
    int64_t uc = fx_sdiv64(g->moment6 + den / 2, den);
    int64_t xr = (int64_t)v->min + (uc << g->shift) + (int64_t)((1u << g->shift) >> 1);
    *out = fx_q16_clamp(fx_q16_sat(xr), v->min, v->max);
    return 1;
}
#endif

/* The two defuzzifiers: fz_cog_chain for a variable whose terms
 * fz_var_is_chain accepts, fz_cog_sweep for any. */
int fz_var_is_chain(const fz_var_t *v);
int fz_cog_chain(const fz_var_t *v, const fx_q15_t *act, fx_q16_t *out);
int fz_cog_sweep(const fz_var_t *v, const fx_q15_t *act, fz_work_t *w, fx_q16_t *out);

#endif /* FZ_COG_H */
