/*
 * fz_defuzz_chain.c: the exact centre of gravity when the output's terms
 * form a chain, as nearly every hand-made or learned output variable does:
 * in the order they are listed, each term overlaps only its neighbours,
 * where they overlap the left one is flat or falling and the right one
 * flat or rising, and every term lies inside the range. Then at every x at
 * most two neighbours are above zero, so pointwise
 *
 *     max_k c_k = sum_k c_k - sum_k min(c_k, c_k+1)      (c_k: term k clipped)
 *
 * and each summand is a trapezoid clipped at some height: a clipped term,
 * or the overlap of two neighbours, whose rise is the right one's rise and
 * whose fall is the left one's fall (a triangle with its apex where the two
 * edges cross when that lies below the clip). A clipped trapezoid's area and
 * first moment are closed forms, so the whole set costs a few
 * multiplications per term: no sorting, no sweep. The corners are rounded
 * exactly as a term's own clip corners are, so where a summand and an
 * overlap share an edge they cancel exactly.
 *
 * Whether a variable is a chain is decided once (fz_var_is_chain, into
 * fz_engine_t.chain_outputs, checked by fz_engine_check); the others take
 * the sweep of fz_defuzz.c.
 */
#include "fz_cog.h"

/* Add the trapezoid a <= p <= q <= d clipped at h (subtract it when h is
 * negative): 0 at a,
 * rising to h at p, h up to q, 0 again at d. Summing the three pieces'
 * exact integrals gives, in u,
 *   2 * area   = h * ((d - a) + (q - p))
 *   6 * moment = h * ((q^2 + q d + d^2) - (p^2 + p a + a^2)).
 * u < 2^16, so each product fits 32 x 32 -> 64 bits (one UMULL on the M4)
 * and the sums stay below 2^50. */
static void fz_add_trapezoid(fz_cog_t *g, fx_q16_t a, fx_q16_t p, fx_q16_t q, fx_q16_t d,
                             int32_t h)
{
    uint32_t ua = (uint32_t)fz_cog_u(g, a);
    uint32_t up = (uint32_t)fz_cog_u(g, p);
    uint32_t uq = (uint32_t)fz_cog_u(g, q);
    uint32_t ud = (uint32_t)fz_cog_u(g, d);
    uint64_t hi = (uint64_t)uq * uq + (uint64_t)uq * ud + (uint64_t)ud * ud;
    uint64_t lo = (uint64_t)up * up + (uint64_t)up * ua + (uint64_t)ua * ua;
    g->area2 += (int64_t)h * (int64_t)((ud - ua) + (uq - up));
    g->moment6 += (int64_t)h * ((int64_t)hi - (int64_t)lo);
}

/* Term q clipped at h (h > 0). */
static void fz_add_clipped(fz_cog_t *g, const fz_quad_t *q, fx_q15_t h)
{
    fz_add_trapezoid(g, q->a, fz_edge_at(q->a, q->b, h), fz_edge_at(q->d, q->c, h), q->d, h);
}

/* Subtract min(l, r) clipped at h, for neighbours l, r that overlap on
 * (r.a, l.d). */
static void fz_sub_overlap(fz_cog_t *g, const fz_quad_t *l, const fz_quad_t *r, fx_q15_t h)
{
    fx_q16_t p = fz_edge_at(r->a, r->b, h); /* r's rise reaches h */
    fx_q16_t q = fz_edge_at(l->d, l->c, h); /* l's fall leaves h */
    if (p <= q) {
        fz_add_trapezoid(g, r->a, p, q, l->d, -(int32_t)h);
        return;
    }
    /* The edges cross below h, at degree (l.d - r.a) / (rise + fall); the
     * spans are positive since p > q rules out two vertical edges. */
    int64_t den = ((int64_t)r->b - (int64_t)r->a) + ((int64_t)l->d - (int64_t)l->c);
    int64_t num = ((int64_t)l->d - (int64_t)r->a) * FX_Q15_ONE;
    fx_q15_t y = (fx_q15_t)fx_sdiv64(num + den / 2, den);
    fx_q16_t x = fz_edge_at(r->a, r->b, y);
    x = x < r->a ? r->a : (x > l->d ? l->d : x);
    fz_add_trapezoid(g, r->a, x, x, l->d, -(int32_t)y);
}

int fz_var_is_chain(const fz_var_t *v)
{
    fz_quad_t prev = {0, 0, 0, 0};
    fx_q16_t prev2_d = v->min; /* the foot of the term before prev */
    for (uint8_t k = 0; k < v->n_terms; k++) {
        fz_quad_t q = fz_quad(&v->terms[k], v);
        if (q.a < v->min || q.d > v->max || q.b > q.c) {
            return 0; /* outside the range, or an open side beyond it */
        }
        if (k > 0u && (prev.b > q.a || prev.d > q.c || prev2_d > q.a)) {
            return 0;
        }
        prev2_d = k > 0u ? prev.d : v->min;
        prev = q;
    }
    return 1;
}

uint8_t fz_chain_outputs(const fz_engine_t *e)
{
    uint32_t m = 0;
    for (uint32_t o = 0; o < e->n_outputs && o < FZ_MAX_OUTPUTS; o++) {
        m |= (uint32_t)fz_var_is_chain(&e->outputs[o]) << o;
    }
    return (uint8_t)m;
}

int fz_cog_chain(const fz_var_t *v, const fx_q15_t *act, fx_q16_t *out)
{
    fz_cog_t g;
    fz_cog_begin(&g, v);
    /* Only terms above zero, and neighbours both above zero, add. */
    fz_quad_t prev = {0, 0, 0, 0};
    fx_q15_t prev_h = 0; /* term k - 1's activation, prev its corners */
    for (uint8_t k = 0; k < v->n_terms; k++) {
        fx_q15_t h = act[k];
        if (h <= 0) {
            prev_h = 0;
            continue;
        }
        fz_quad_t q = fz_quad(&v->terms[k], v);
        fz_add_clipped(&g, &q, h);
        if (prev_h > 0 && q.a < prev.d) {
            fz_sub_overlap(&g, &prev, &q, h < prev_h ? h : prev_h);
        }
        prev = q;
        prev_h = h;
    }
    return fz_cog_end(&g, v, out);
}
