/* fz_term.c: trapezoid terms and their degrees. */
#include "fz.h"
#include "../fw_assert.h"

static uint64_t fz_reciprocal(fx_q16_t lo, fx_q16_t hi)
{
    uint64_t span = (uint64_t)((int64_t)hi - (int64_t)lo);
    if (span == 0) {
        return 0;
    }
    return ((uint64_t)FX_Q15_ONE << 32) / span;
}

fz_status_t fz_term_init(fz_term_t *t, fx_q16_t a, fx_q16_t b, fx_q16_t c, fx_q16_t d,
                         uint8_t flags)
{
    if (t == NULL) {
        return FZ_ERR_NULL;
    }
    if ((flags & ~(FZ_OPEN_LEFT | FZ_OPEN_RIGHT)) != 0u) {
        return FZ_ERR_TERM;
    }
    if ((flags & FZ_OPEN_LEFT) != 0u) {
        a = b;
    }
    if ((flags & FZ_OPEN_RIGHT) != 0u) {
        d = c;
    }
    if (!(a <= b && b <= c && c <= d)) {
        return FZ_ERR_TERM;
    }
    t->a = a;
    t->b = b;
    t->c = c;
    t->d = d;
    t->flags = flags;
    t->rise_r = fz_reciprocal(a, b);
    t->fall_r = fz_reciprocal(c, d);
    return FZ_OK;
}

fx_q15_t fz_term_degree(const fz_term_t *t, fx_q16_t x)
{
    uint32_t dx; /* from the edge's foot, below the edge's span < 2^32 */
    uint64_t r;
    if (x < t->b) {
        if ((t->flags & FZ_OPEN_LEFT) != 0u) {
            return FX_Q15_ONE;
        }
        if (x < t->a) {
            return 0;
        }
        dx = (uint32_t)((int64_t)x - (int64_t)t->a);
        r = t->rise_r;
    } else {
        if (x <= t->c || (t->flags & FZ_OPEN_RIGHT) != 0u) {
            return FX_Q15_ONE;
        }
        if (x >= t->d) {
            return 0;
        }
        dx = (uint32_t)((int64_t)t->d - (int64_t)x);
        r = t->fall_r;
    }
    /* dx < span, so the product stays below ONE * 2^32: one multiply for
     * both edges. */
    return (fx_q15_t)(((uint64_t)dx * r + 0x80000000u) >> 32);
}

/* Here rather than in fz_engine.c so that fz_term_degree inlines. */
void fz_fuzzify(const fz_engine_t *e, fz_work_t *w, const fx_q16_t *in)
{
    /* With a rule grid, an input that no rule tests (Heading in the wall
     * followers) is skipped: nz says none of its terms is above zero, and
     * its mu row is left as it was. */
    FW_REQUIRE(e != NULL && w != NULL && in != NULL);
    FW_REQUIRE(e->n_inputs <= FZ_MAX_INPUTS && (e->inputs != NULL || e->n_inputs == 0u));
    uint32_t skip = e->rule_grid != NULL ? ~(uint32_t)e->grid_inputs : 0u;
    for (uint8_t i = 0; i < e->n_inputs; i++) {
        const fz_var_t *v = &e->inputs[i];
        FW_REQUIRE(v->n_terms <= FZ_MAX_TERMS && (v->terms != NULL || v->n_terms == 0u));
        uint32_t nz = 0;
        if (((skip >> i) & 1u) != 0u) {
            w->nz[i] = 0;
            continue;
        }
        for (uint8_t t = 0; t < v->n_terms; t++) {
            fx_q15_t d = fz_term_degree(&v->terms[t], in[i]);
            w->mu[i][t] = d;
            nz |= (d > 0 ? 1u : 0u) << t;
        }
        w->nz[i] = (uint16_t)nz;
    }
}
