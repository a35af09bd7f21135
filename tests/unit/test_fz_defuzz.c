/* test_fz_defuzz.c: the centre of gravity, against hand-computed cases and
 * against a fine numerical integration in double precision. */
#include "test_util.h"

#include "firmware/fuzzy/fz.h"
#include "firmware/fuzzy/fz_cog.h"

typedef struct {
    fz_term_t terms[FZ_MAX_TERMS];
    fz_var_t out;
    fz_var_t in; /* unused, but an engine needs one input */
    fz_engine_t e;
    fz_work_t w;
} rig_t;

static void rig_init(rig_t *r, double lo, double hi, uint8_t n)
{
    r->out.min = q16(lo);
    r->out.max = q16(hi);
    r->out.default_value = q16(-1234);
    r->out.n_terms = n;
    r->out.terms = r->terms;
    r->in = r->out;
    r->e.n_inputs = 1;
    r->e.n_outputs = 1;
    r->e.n_rules = 0;
    r->e.inputs = &r->in;
    r->e.outputs = &r->out;
    r->e.rule_in = NULL;
    r->e.rule_out = NULL;
    r->e.rule_weight = NULL;
    r->e.rule_grid = NULL;
    r->e.grid_inputs = 0;
    r->e.chain_outputs = 0;
    for (int t = 0; t < FZ_MAX_TERMS; t++) {
        r->w.act[0][t] = 0;
    }
}

static void term(rig_t *r, int i, double a, double b, double c, double d, uint8_t flags)
{
    assert_int_equal(fz_term_init(&r->terms[i], q16(a), q16(b), q16(c), q16(d), flags), FZ_OK);
}

static double cog(rig_t *r)
{
    fx_q16_t out = 0;
    int fired = fz_defuzzify(&r->e, &r->w, 0, &out);
    return fired ? dbl(out) : NAN;
}

/* Double-precision degree of a term, from the same break points. */
static double ref_mu(const fz_term_t *t, double x)
{
    double a = dbl(t->a), b = dbl(t->b), c = dbl(t->c), d = dbl(t->d);
    if (x < b) {
        if (t->flags & FZ_OPEN_LEFT) return 1;
        if (x < a) return 0;
        return (x - a) / (b - a);
    }
    if (x <= c) return 1;
    if (t->flags & FZ_OPEN_RIGHT) return 1;
    if (x >= d) return 0;
    return (d - x) / (d - c);
}

static double ref_cog(const rig_t *r, int samples)
{
    double lo = dbl(r->out.min), hi = dbl(r->out.max), dx = (hi - lo) / samples;
    double area = 0, mom = 0;
    for (int i = 0; i < samples; i++) {
        double x = lo + (i + 0.5) * dx, y = 0;
        for (int t = 0; t < r->out.n_terms; t++) {
            double h = deg01(r->w.act[0][t]);
            double m = ref_mu(&r->terms[t], x);
            double v = m < h ? m : h;
            y = v > y ? v : y;
        }
        area += y;
        mom += y * x;
    }
    return area > 0 ? mom / area : NAN;
}

static void test_single_symmetric(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r, 0, 2, 1);
    term(&r, 0, 0, 1, 1, 2, 0);
    r.w.act[0][0] = FX_Q15_ONE;
    assert_near(cog(&r), 1.0, 1e-4);
    r.w.act[0][0] = 16384; /* clipped at one half: still symmetric */
    assert_near(cog(&r), 1.0, 1e-4);
}

static void test_falling_shoulder(void **state)
{
    (void)state;
    /* A right triangle from (0,1) down to (4,0): centroid at 4/3. */
    rig_t r;
    rig_init(&r, 0, 10, 1);
    term(&r, 0, 0, 0, 0, 4, FZ_OPEN_LEFT);
    r.w.act[0][0] = FX_Q15_ONE;
    assert_near(cog(&r), 4.0 / 3.0, 1e-3);
}

static void test_two_disjoint(void **state)
{
    (void)state;
    /* A = tri(0,2,4) at 1 (area 2, centroid 2); B = tri(4,6,8) at 0.5
     * (area 1.5, centroid 6): (2*2 + 1.5*6) / 3.5. */
    rig_t r;
    rig_init(&r, 0, 8, 2);
    term(&r, 0, 0, 2, 2, 4, 0);
    term(&r, 1, 4, 6, 6, 8, 0);
    r.w.act[0][0] = FX_Q15_ONE;
    r.w.act[0][1] = 16384;
    assert_near(cog(&r), 13.0 / 3.5, 1e-3);
}

static void test_overlap_symmetric(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r, 0, 6, 2);
    term(&r, 0, 0, 2, 2, 4, 0);
    term(&r, 1, 2, 4, 4, 6, 0);
    r.w.act[0][0] = FX_Q15_ONE;
    r.w.act[0][1] = FX_Q15_ONE;
    assert_near(cog(&r), 3.0, 1e-4);
}

static void test_range_clips_shoulders(void **state)
{
    (void)state;
    /* A gamma shoulder that runs on past the range: only [0, 10] counts,
     * so the set is a trapezoid 0 at 6, 1 from 8 to 10. */
    rig_t r;
    rig_init(&r, 0, 10, 1);
    term(&r, 0, 6, 8, 8, 8, FZ_OPEN_RIGHT);
    r.w.act[0][0] = FX_Q15_ONE;
    /* triangle 6..8 (area 1, centroid 7.333) + rectangle 8..10 (area 2, centroid 9) */
    assert_near(cog(&r), (1 * (6 + 2.0 * 2 / 3) + 2 * 9) / 3.0, 1e-3);
}

static void test_empty_gives_default(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r, 0, 1, 2);
    term(&r, 0, 0, 0.5, 0.5, 1, 0);
    term(&r, 1, 0.2, 0.6, 0.6, 1, 0);
    fx_q16_t out = 0;
    assert_int_equal(fz_defuzzify(&r.e, &r.w, 0, &out), 0);
    assert_int_equal(out, q16(-1234));
    /* A term entirely outside the range has no area either. */
    rig_init(&r, 0, 1, 1);
    term(&r, 0, 2, 3, 3, 4, 0);
    r.w.act[0][0] = FX_Q15_ONE;
    assert_int_equal(fz_defuzzify(&r.e, &r.w, 0, &out), 0);
    assert_int_equal(out, q16(-1234));
}

/* Random sets of up to FZ_MAX_TERMS terms with random activations, in
 * ranges of very different scales: ours must match the fine integration
 * within 0.01% of the range. */
static void test_random_against_integration(void **state)
{
    (void)state;
    test_rng_t g = {20261213};
    const double scales[] = {0.5, 3, 180, 5000};
    double worst = 0;
    for (int trial = 0; trial < 600; trial++) {
        double span = scales[trial % 4];
        double lo = -span * test_rng_uniform(&g, 0, 1), hi = lo + span;
        uint8_t n = (uint8_t)(1 + test_rng_next(&g) % FZ_MAX_TERMS);
        rig_t r;
        rig_init(&r, lo, hi, n);
        for (int t = 0; t < n; t++) {
            double p[4];
            for (int k = 0; k < 4; k++) {
                p[k] = test_rng_uniform(&g, lo - 0.2 * span, hi + 0.2 * span);
            }
            for (int i = 1; i < 4; i++) { /* sort the four points */
                for (int j = i; j > 0 && p[j - 1] > p[j]; j--) {
                    double s = p[j]; p[j] = p[j - 1]; p[j - 1] = s;
                }
            }
            uint8_t kind = (uint8_t)(test_rng_next(&g) % 5);
            uint8_t flags = kind == 3 ? FZ_OPEN_LEFT : kind == 4 ? FZ_OPEN_RIGHT : 0;
            if (kind == 1) {
                p[2] = p[1]; /* triangle */
            }
            term(&r, t, p[0], p[1], p[2], p[3], flags);
            r.w.act[0][t] = (test_rng_next(&g) % 3 == 0) ? 0 : (fx_q15_t)(test_rng_next(&g) % 32768);
        }
        double ref = ref_cog(&r, 200000);
        double got = cog(&r);
        if (isnan(ref)) {
            continue;
        }
        assert_false(isnan(got));
        double e = fabs(got - ref) / span;
        worst = e > worst ? e : worst;
        if (e > 1e-4) {
            fail_msg("trial %d: cog %.9g, integration %.9g, range [%g, %g], %d terms", trial, got,
                     ref, lo, hi, n);
        }
    }
    print_message("worst relative COG error %.3g of the range\n", worst);
}

/* A random chain (fz_defuzz_chain.c): each term overlaps only its
 * neighbours, left falling and right rising where they do, with gaps,
 * plateaus, steep and shallow edges, crossings below the clip and open
 * shoulders at the ends. */
static void random_chain(rig_t *r, test_rng_t *g, double lo, double hi, uint8_t n)
{
    double step = (hi - lo) / n, pb = lo, pd = lo, ppd = lo;
    for (int k = 0; k < n; k++) {
        double a = (pb > ppd ? pb : ppd) + test_rng_uniform(g, -0.3, 0.6) * step;
        double floor_a = pb > ppd ? pb : ppd;
        a = a < floor_a ? floor_a : a;
        double b = a + test_rng_uniform(g, 0, 1) * step;
        double c = b + test_rng_uniform(g, 0, 0.5) * step;
        c = c < pd ? pd : c;
        double d = c + test_rng_uniform(g, 0, 1) * step;
        double *p[4] = {&a, &b, &c, &d};
        for (int i = 0; i < 4; i++) {
            *p[i] = *p[i] > hi ? hi : *p[i];
        }
        uint8_t flags = 0;
        if (k == 0 && test_rng_next(g) % 2 == 0) {
            flags = FZ_OPEN_LEFT;
        } else if (k == n - 1 && test_rng_next(g) % 2 == 0) {
            flags = FZ_OPEN_RIGHT;
        }
        term(r, k, a, b, c, d, flags);
        /* what the chain test sees, after rounding to Q15.16 */
        ppd = pd;
        pb = flags == FZ_OPEN_LEFT ? lo : dbl(r->terms[k].b);
        pd = dbl(r->terms[k].d);
        r->w.act[0][k] = (test_rng_next(g) % 4 == 0) ? 0 : (fx_q15_t)(test_rng_next(g) % 32768);
    }
}

/* Chains take the closed forms; they must agree with the fine integration
 * and, to the LSB of the integration grid, with the general sweep. */
static void test_random_chains(void **state)
{
    (void)state;
    test_rng_t g = {7};
    const double scales[] = {0.5, 3, 180, 5000};
    double worst_ref = 0, worst_sweep = 0;
    for (int trial = 0; trial < 2000; trial++) {
        double span = scales[trial % 4];
        double lo = -span * test_rng_uniform(&g, 0, 1), hi = lo + span;
        uint8_t n = (uint8_t)(1 + test_rng_next(&g) % FZ_MAX_TERMS);
        rig_t r;
        rig_init(&r, lo, hi, n);
        random_chain(&r, &g, lo, hi, n);
        fx_q16_t by_chain = 0, by_sweep = 0;
        assert_true(fz_var_is_chain(&r.out));
        int fired = fz_cog_chain(&r.out, r.w.act[0], &by_chain);
        assert_int_equal(fz_cog_sweep(&r.out, r.w.act[0], &r.w, &by_sweep), fired);
        double ref = ref_cog(&r, 200000);
        if (!fired) {
            assert_true(isnan(ref)); /* nothing active, or only zero-width terms */
            continue;
        }
        double e_ref = isnan(ref) ? 0 : fabs(dbl(by_chain) - ref) / span;
        double e_sweep = fabs(dbl(by_chain) - dbl(by_sweep)) / span;
        worst_ref = e_ref > worst_ref ? e_ref : worst_ref;
        worst_sweep = e_sweep > worst_sweep ? e_sweep : worst_sweep;
        if (e_ref > 1e-4 || e_sweep > 1e-4) {
            fail_msg("trial %d: chain %.9g, sweep %.9g, integration %.9g, range [%g, %g], %d terms",
                     trial, dbl(by_chain), dbl(by_sweep), ref, lo, hi, n);
        }
    }
    print_message("chains: worst error %.3g of the range against integration, %.3g against the "
                  "sweep\n", worst_ref, worst_sweep);
}

/* What is not a chain: three terms over one point, a neighbour rising
 * where the left one still rises, a term beyond the range. */
static void test_not_chains(void **state)
{
    (void)state;
    fx_q16_t out = 0;
    rig_t r;
    rig_init(&r, 0, 10, 3);
    term(&r, 0, 0, 2, 2, 6, 0);
    term(&r, 1, 1, 3, 3, 7, 0);
    term(&r, 2, 5, 8, 8, 10, 0); /* overlaps term 0 */
    assert_false(fz_var_is_chain(&r.out));
    rig_init(&r, 0, 10, 2);
    term(&r, 0, 0, 4, 4, 6, 0);
    term(&r, 1, 3, 5, 5, 8, 0); /* starts before term 0's top */
    assert_false(fz_var_is_chain(&r.out));
    rig_init(&r, 0, 10, 2);
    term(&r, 0, -1, 2, 2, 5, 0); /* begins below the range */
    term(&r, 1, 2, 5, 5, 8, 0);
    assert_false(fz_var_is_chain(&r.out));
    term(&r, 0, 0, 2, 2, 5, 0);
    assert_true(fz_var_is_chain(&r.out));
    assert_int_equal(fz_cog_chain(&r.out, r.w.act[0], &out), 0); /* nothing active */
    assert_int_equal(out, r.out.default_value);
    /* fz_defuzzify takes the chain only when the engine says so, and
     * fz_engine_check refuses a false claim. */
    r.e.chain_outputs = fz_chain_outputs(&r.e);
    assert_int_equal(r.e.chain_outputs, 1);
    assert_int_equal(fz_engine_check(&r.e), FZ_OK);
    term(&r, 1, 1, 5, 5, 8, 0); /* now overlapping term 0's rise */
    assert_int_equal(fz_engine_check(&r.e), FZ_ERR_CHAIN);
    r.e.chain_outputs = 2; /* an output that does not exist */
    assert_int_equal(fz_engine_check(&r.e), FZ_ERR_CHAIN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_symmetric),  cmocka_unit_test(test_falling_shoulder),
        cmocka_unit_test(test_two_disjoint),      cmocka_unit_test(test_overlap_symmetric),
        cmocka_unit_test(test_range_clips_shoulders), cmocka_unit_test(test_empty_gives_default),
        cmocka_unit_test(test_random_against_integration), cmocka_unit_test(test_random_chains),
        cmocka_unit_test(test_not_chains),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
