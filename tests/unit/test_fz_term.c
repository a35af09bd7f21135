/* test_fz_term.c: membership degrees at and around every break point. */
#include "test_util.h"

#include "firmware/fuzzy/fz.h"

static const double ONE_LSB = 1.0 / 32767.0;

static fz_term_t make(double a, double b, double c, double d, uint8_t flags)
{
    fz_term_t t;
    assert_int_equal(fz_term_init(&t, q16(a), q16(b), q16(c), q16(d), flags), FZ_OK);
    return t;
}

static double mu(const fz_term_t *t, double x) { return deg01(fz_term_degree(t, q16(x))); }

static void test_triangle(void **state)
{
    (void)state;
    fz_term_t t = make(1, 2, 2, 4, 0);
    assert_near(mu(&t, 0.5), 0, 0);
    assert_near(mu(&t, 1), 0, 0);
    assert_near(mu(&t, 1.000015), 0, ONE_LSB);
    assert_near(mu(&t, 1.5), 0.5, ONE_LSB);
    assert_near(mu(&t, 2), 1, 0);
    assert_near(mu(&t, 3), 0.5, ONE_LSB);
    assert_near(mu(&t, 3.5), 0.25, ONE_LSB);
    assert_near(mu(&t, 4), 0, 0);
    assert_near(mu(&t, 100), 0, 0);
}

static void test_trapezoid(void **state)
{
    (void)state;
    fz_term_t t = make(-1, 0, 1, 3, 0);
    assert_near(mu(&t, -1), 0, 0);
    assert_near(mu(&t, -0.25), 0.75, ONE_LSB);
    assert_near(mu(&t, 0), 1, 0);
    assert_near(mu(&t, 0.5), 1, 0);
    assert_near(mu(&t, 1), 1, 0);
    assert_near(mu(&t, 2), 0.5, ONE_LSB);
    assert_near(mu(&t, 3), 0, 0);
}

static void test_gamma_rising_ramp(void **state)
{
    (void)state;
    /* The paper's gamma: 0 below a, 1 above b. */
    fz_term_t t = make(1, 2, 2, 2, FZ_OPEN_RIGHT);
    assert_near(mu(&t, 0), 0, 0);
    assert_near(mu(&t, 1), 0, 0);
    assert_near(mu(&t, 1.5), 0.5, ONE_LSB);
    assert_near(mu(&t, 2), 1, 0);
    assert_near(mu(&t, 1000), 1, 0);
    assert_int_equal(fz_term_degree(&t, FX_Q16_MAX), FX_Q15_ONE);
    assert_int_equal(fz_term_degree(&t, FX_Q16_MIN), 0);
}

static void test_l_falling_ramp(void **state)
{
    (void)state;
    fz_term_t t = make(0, 0.3, 0.3, 0.7, FZ_OPEN_LEFT);
    assert_near(mu(&t, -5), 1, 0);
    assert_near(mu(&t, 0.3), 1, 0);
    assert_near(mu(&t, 0.5), 0.5, 2 * ONE_LSB);
    assert_near(mu(&t, 0.7), 0, 0);
    assert_int_equal(fz_term_degree(&t, FX_Q16_MIN), FX_Q15_ONE);
    assert_int_equal(fz_term_degree(&t, FX_Q16_MAX), 0);
}

static void test_vertical_edges(void **state)
{
    (void)state;
    /* a == b: the degree jumps to 1 at a, as fuzzylite's Triangle does. */
    fz_term_t t = make(0, 0, 0, 1, 0);
    assert_near(mu(&t, -0.0001), 0, 0);
    assert_near(mu(&t, 0), 1, 0);
    assert_near(mu(&t, 0.5), 0.5, ONE_LSB);
    /* c == d: 1 up to and including c, 0 beyond. */
    fz_term_t u = make(0, 1, 2, 2, 0);
    assert_near(mu(&u, 2), 1, 0);
    assert_near(mu(&u, 2.0001), 0, 0);
    /* A degenerate spike a == b == c == d. */
    fz_term_t s = make(1, 1, 1, 1, 0);
    assert_near(mu(&s, 1), 1, 0);
    assert_near(mu(&s, 0.99999), 0, 0);
}

static void test_extreme_spans(void **state)
{
    (void)state;
    fz_term_t t;
    assert_int_equal(fz_term_init(&t, FX_Q16_MIN, 0, 0, FX_Q16_MAX, 0), FZ_OK);
    assert_near(deg01(fz_term_degree(&t, FX_Q16_MIN / 2)), 0.5, ONE_LSB);
    assert_near(deg01(fz_term_degree(&t, FX_Q16_MAX / 2)), 0.5, ONE_LSB);
    assert_int_equal(fz_term_degree(&t, FX_Q16_MIN), 0);
    /* A one-LSB slope. */
    assert_int_equal(fz_term_init(&t, 0, 1, 1, 2, 0), FZ_OK);
    assert_int_equal(fz_term_degree(&t, 1), FX_Q15_ONE);
    assert_int_equal(fz_term_degree(&t, 0), 0);
}

static void test_bad_order(void **state)
{
    (void)state;
    fz_term_t t;
    assert_int_equal(fz_term_init(&t, q16(1), q16(0), q16(2), q16(3), 0), FZ_ERR_TERM);
    assert_int_equal(fz_term_init(&t, q16(0), q16(1), q16(3), q16(2), 0), FZ_ERR_TERM);
    assert_int_equal(fz_term_init(&t, 0, 0, 0, 0, 0x80), FZ_ERR_TERM);
    assert_int_equal(fz_term_init(NULL, 0, 0, 0, 0, 0), FZ_ERR_NULL);
}

static void test_monotone_edges(void **state)
{
    (void)state;
    fz_term_t t = make(-3, 1, 2, 7.5, 0);
    fx_q15_t prev = 0;
    for (fx_q16_t x = q16(-3); x <= q16(1); x += 97) {
        fx_q15_t d = fz_term_degree(&t, x);
        assert_true(d >= prev);
        prev = d;
    }
    prev = FX_Q15_ONE;
    for (fx_q16_t x = q16(2); x <= q16(7.5); x += 89) {
        fx_q15_t d = fz_term_degree(&t, x);
        assert_true(d <= prev);
        prev = d;
    }
}

/* The degree as it was computed before one multiply served both edges
 * (64 x 64-bit products on each edge): the same bits for random terms,
 * at every x near their corners and at random x. */
static fx_q15_t degree_ref(const fz_term_t *t, fx_q16_t x)
{
    if (x < t->b) {
        if ((t->flags & FZ_OPEN_LEFT) != 0u) {
            return FX_Q15_ONE;
        }
        if (x < t->a) {
            return 0;
        }
        uint64_t dx = (uint64_t)((int64_t)x - (int64_t)t->a);
        return (fx_q15_t)((dx * t->rise_r + 0x80000000u) >> 32);
    }
    if (x <= t->c || (t->flags & FZ_OPEN_RIGHT) != 0u) {
        return FX_Q15_ONE;
    }
    if (x >= t->d) {
        return 0;
    }
    uint64_t dx = (uint64_t)((int64_t)t->d - (int64_t)x);
    return (fx_q15_t)((dx * t->fall_r + 0x80000000u) >> 32);
}

static void test_degree_as_before(void **state)
{
    (void)state;
    test_rng_t r = {12345};
    for (int n = 0; n < 20000; n++) {
        int32_t p[4];
        for (int k = 0; k < 4; k++) {
            p[k] = (int32_t)(uint32_t)test_rng_next(&r) >> (test_rng_next(&r) % 24u);
        }
        for (int i = 1; i < 4; i++) { /* sort */
            for (int j = i; j > 0 && p[j - 1] > p[j]; j--) {
                int32_t tmp = p[j];
                p[j] = p[j - 1];
                p[j - 1] = tmp;
            }
        }
        fz_term_t t;
        uint8_t flags = (uint8_t)(test_rng_next(&r) % 4u);
        assert_int_equal(fz_term_init(&t, p[0], p[1], p[2], p[3], flags), FZ_OK);
        for (int k = 0; k < 4; k++) {
            for (int64_t dx = -3; dx <= 3; dx++) {
                int64_t x = (int64_t)p[k] + dx;
                if (x >= INT32_MIN && x <= INT32_MAX) {
                    assert_int_equal(fz_term_degree(&t, (fx_q16_t)x), degree_ref(&t, (fx_q16_t)x));
                }
            }
        }
        for (int k = 0; k < 50; k++) {
            fx_q16_t x = (fx_q16_t)(uint32_t)test_rng_next(&r);
            assert_int_equal(fz_term_degree(&t, x), degree_ref(&t, x));
            uint64_t span = (uint64_t)((int64_t)p[3] - p[0]) + 1u;
            x = (fx_q16_t)((int64_t)p[0] + (int64_t)(test_rng_next(&r) % span));
            assert_int_equal(fz_term_degree(&t, x), degree_ref(&t, x));
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_triangle),          cmocka_unit_test(test_trapezoid),
        cmocka_unit_test(test_gamma_rising_ramp), cmocka_unit_test(test_l_falling_ramp),
        cmocka_unit_test(test_vertical_edges),    cmocka_unit_test(test_extreme_spans),
        cmocka_unit_test(test_bad_order),         cmocka_unit_test(test_monotone_edges),
        cmocka_unit_test(test_degree_as_before),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
