/*
 * fz_defuzz.c: the exact centre of gravity of a max-aggregated set of
 * clipped trapezoids.
 *
 * The aggregated set is piecewise linear. Its kinks lie at the clipped
 * terms' corners (a, where the rise reaches the clip level h, where the
 * fall leaves it, d) and where two terms cross. The corners of each active
 * term are computed once, clipped to the output's range, and sorted; a
 * sweep visits them in order, keeping for each term which of its pieces
 * (rising, flat at h, falling) it is in and which terms are above zero.
 * Between two neighbouring corners every term is one straight line, so the
 * set there is the upper envelope of those lines, walked crossing by
 * crossing. Each straight piece of the envelope is integrated exactly.
 *
 * fz_defuzzify (fz_defuzzify.c) takes the closed forms of
 * fz_defuzz_chain.c when the output's terms allow it and this sweep
 * otherwise; both integrate as fz_cog.h says.
 */
#include "fz_cog.h"

/* One edge of a term as a straight line: the degree at distance dx from
 * the edge's foot, with reciprocal slope r, not clipped except below 0. */
static int32_t fz_edge_line(int64_t dx, uint64_t r)
{
    if (dx <= 0) {
        return 0;
    }
    uint64_t v = ((uint64_t)dx * r + 0x80000000u) >> 32;
    return v > (uint64_t)FX_Q15_ONE ? FX_Q15_ONE : (int32_t)v;
}

static fx_q16_t fz_clamp_range(fx_q16_t x, const fz_var_t *v)
{
    return x < v->min ? v->min : (x > v->max ? v->max : x);
}

/* The corners of term t clipped at h, each clamped to the range:
 * c[0] foot of the rise, c[1] top of the rise, c[2] top of the fall,
 * c[3] foot of the fall. An open side has its corners at the range end. */
static void fz_corners(const fz_term_t *t, fx_q15_t h, const fz_var_t *v, fx_q16_t *c)
{
    fz_quad_t q = fz_quad(t, v);
    c[0] = fz_clamp_range(q.a, v);
    c[1] = fz_clamp_range(fz_edge_at(q.a, q.b, h), v);
    c[2] = fz_clamp_range(fz_edge_at(q.d, q.c, h), v);
    c[3] = fz_clamp_range(q.d, v);
    if (c[1] > c[2]) { /* rounding at a spike: keep the corners ordered */
        c[1] = c[2];
    }
}

/* Term t clipped at h on [xa, xb], inside its piece number `piece`
 * (1 rising, 2 flat, 3 falling): the piece's line at both ends. Taking the
 * line rather than the degree at the ends keeps a corner rounded to the
 * nearest LSB from bending the piece. */
static void fz_piece(const fz_term_t *t, fx_q15_t h, uint8_t piece, fx_q16_t xa, fx_q16_t xb,
                     fx_q15_t *ya, fx_q15_t *yb)
{
    int32_t a = h;
    int32_t b = h;
    if (piece == 1u) {
        a = fz_edge_line((int64_t)xa - (int64_t)t->a, t->rise_r);
        b = fz_edge_line((int64_t)xb - (int64_t)t->a, t->rise_r);
    } else if (piece == 3u) {
        a = fz_edge_line((int64_t)t->d - (int64_t)xa, t->fall_r);
        b = fz_edge_line((int64_t)t->d - (int64_t)xb, t->fall_r);
    }
    *ya = (fx_q15_t)(a < h ? a : h);
    *yb = (fx_q15_t)(b < h ? b : h);
}

static void fz_integrate(fz_cog_t *g, fx_q16_t xa, fx_q15_t ya, fx_q16_t xb, fx_q15_t yb)
{
    /* u < 2^16 and 0 <= y < 2^15: 32 x 32 -> 64-bit products only. */
    uint32_t u0 = (uint32_t)fz_cog_u(g, xa);
    uint32_t u1 = (uint32_t)fz_cog_u(g, xb);
    if (u1 <= u0) {
        return;
    }
    uint32_t du = u1 - u0;
    uint32_t y0 = (uint32_t)ya;
    uint32_t y1 = (uint32_t)yb;
    uint64_t m = (uint64_t)u0 * (2u * y0 + y1) + (uint64_t)u1 * (y0 + 2u * y1);
    g->area2 += (int64_t)((uint64_t)du * (y0 + y1));
    g->moment6 += (int64_t)(m * du);
}

/* The sweep's state: per active term (index k into the active list) how
 * many of its corners lie behind, and the terms between their first and
 * last corner. */
typedef struct {
    uint8_t term[FZ_MAX_TERMS];   /* active k -> term index */
    uint8_t passed[FZ_MAX_TERMS]; /* active k -> corners passed, 0..4 */
    uint8_t live[FZ_MAX_TERMS];   /* active indices with 1..3 corners passed */
    uint32_t n_active, n_live;
} fz_sweep_t;

/* Walk the upper envelope of the live terms' pieces over [x0, x1] and
 * integrate it. Crossings are found from x0 as fractions num/den of the
 * interval, so no error accumulates along the walk. */
static void fz_envelope(fz_cog_t *g, const fz_var_t *v, const fx_q15_t *act,
                        const fz_sweep_t *sw, fx_q16_t x0, fx_q16_t x1)
{
    fx_q15_t ya[FZ_MAX_TERMS];
    fx_q15_t yb[FZ_MAX_TERMS];
    int32_t cur = -1;
    for (uint32_t i = 0; i < sw->n_live; i++) {
        uint8_t k = sw->live[i];
        uint8_t t = sw->term[k];
        fz_piece(&v->terms[t], act[t], sw->passed[k], x0, x1, &ya[i], &yb[i]);
        if (cur < 0 || ya[i] > ya[cur] || (ya[i] == ya[cur] && yb[i] > yb[cur])) {
            cur = (int32_t)i;
        }
    }
    if (cur < 0) {
        return; /* nothing here */
    }
    if (sw->n_live == 1u) {
        fz_integrate(g, x0, ya[0], x1, yb[0]); /* the common case: one term, no crossing */
        return;
    }
    int64_t span = (int64_t)x1 - (int64_t)x0;
    fx_q16_t xa = x0;
    fx_q15_t y_at_xa = ya[cur];
    /* Each crossing hands the envelope to a line that ends higher, so
     * there are fewer crossings than live terms. */
    for (uint32_t step = 0; step < sw->n_live; step++) {
        int32_t best = -1;
        int64_t best_num = 1;
        int64_t best_den = 1; /* the crossing's fraction of the interval; 1 = none */
        for (uint32_t j = 0; j < sw->n_live; j++) {
            if ((int32_t)j == cur || yb[j] <= yb[cur]) {
                continue;
            }
            int64_t num = (int64_t)ya[cur] - (int64_t)ya[j];
            int64_t den = ((int64_t)yb[j] - (int64_t)ya[j]) - ((int64_t)yb[cur] - (int64_t)ya[cur]);
            if (num < 0) {
                num = 0;
            }
            if (den > 0 && num * best_den < best_num * den) {
                best = (int32_t)j;
                best_num = num;
                best_den = den;
            }
        }
        if (best < 0) {
            break;
        }
        fx_q16_t xc = (fx_q16_t)((int64_t)x0 + fx_sdiv64(span * best_num, best_den));
        int64_t rise = (int64_t)yb[cur] - (int64_t)ya[cur];
        fx_q15_t yc = (fx_q15_t)((int64_t)ya[cur] + fx_sdiv64(rise * best_num, best_den));
        fz_integrate(g, xa, y_at_xa, xc, yc);
        cur = best;
        xa = xc;
        y_at_xa = yc;
    }
    fz_integrate(g, xa, y_at_xa, x1, yb[cur]);
}

/* Pass corner number c (active term k, corner j = c & 3): the term enters
 * the live set at its first corner and leaves it at its last. */
static void fz_pass(fz_sweep_t *sw, uint8_t k)
{
    sw->passed[k]++;
    if (sw->passed[k] == 1u) {
        sw->live[sw->n_live++] = k;
    } else if (sw->passed[k] == 4u) {
        for (uint32_t i = 0; i < sw->n_live; i++) {
            if (sw->live[i] == k) {
                sw->live[i] = sw->live[sw->n_live - 1u];
                sw->n_live--;
                break;
            }
        }
    }
}

int fz_cog_sweep(const fz_var_t *v, const fx_q15_t *act, fz_work_t *w, fx_q16_t *out)
{
    fz_sweep_t sw;
    sw.n_active = 0;
    sw.n_live = 0;
    for (uint8_t t = 0; t < v->n_terms; t++) {
        if (act[t] > 0) {
            fz_corners(&v->terms[t], act[t], v, w->corner[sw.n_active]);
            sw.passed[sw.n_active] = 0;
            sw.term[sw.n_active++] = t;
        }
    }
    if (sw.n_active == 0u) {
        *out = v->default_value;
        return 0;
    }
    /* The corners in x order (insertion sort of at most 4 * FZ_MAX_TERMS;
     * stable, so a term's own corners keep their order on ties). */
    const fx_q16_t *cx = &w->corner[0][0];
    uint32_t n_ev = 4u * sw.n_active;
    for (uint32_t i = 0; i < n_ev; i++) {
        uint8_t c = (uint8_t)i;
        uint32_t j = i;
        while (j > 0u && cx[w->order[j - 1u]] > cx[c]) {
            w->order[j] = w->order[j - 1u];
            j--;
        }
        w->order[j] = c;
    }
    fz_cog_t g;
    fz_cog_begin(&g, v);
    fx_q16_t x = v->min;
    for (uint32_t i = 0; i < n_ev;) {
        fx_q16_t xe = cx[w->order[i]];
        if (xe > x) {
            fz_envelope(&g, v, act, &sw, x, xe);
            x = xe;
        }
        while (i < n_ev && cx[w->order[i]] == xe) {
            fz_pass(&sw, (uint8_t)(w->order[i] >> 2));
            i++;
        }
    }
    return fz_cog_end(&g, v, out);
}
