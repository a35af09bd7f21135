/* test_fx.c: the fixed-point helpers, at their extremes too. */
#include "test_util.h"

static void test_saturating_add_sub_mul(void **state)
{
    (void)state;
    assert_int_equal(fx_q16_add(FX_Q16_MAX, 1), FX_Q16_MAX);
    assert_int_equal(fx_q16_add(FX_Q16_MIN, -1), FX_Q16_MIN);
    assert_int_equal(fx_q16_sub(FX_Q16_MIN, 1), FX_Q16_MIN);
    assert_int_equal(fx_q16_sub(FX_Q16_MAX, -1), FX_Q16_MAX);
    assert_int_equal(fx_q16_mul(q16(2.5), q16(-4)), q16(-10));
    assert_int_equal(fx_q16_mul(q16(30000), q16(30000)), FX_Q16_MAX);
    assert_int_equal(fx_q16_mul(q16(-30000), q16(30000)), FX_Q16_MIN);
    assert_int_equal(fx_q16_abs(FX_Q16_MIN), FX_Q16_MAX);
}

static void test_div(void **state)
{
    (void)state;
    assert_int_equal(fx_q16_div(q16(1), q16(4)), q16(0.25));
    assert_int_equal(fx_q16_div(q16(-3), q16(2)), q16(-1.5));
    assert_int_equal(fx_q16_div(q16(1), 0), FX_Q16_MAX);
    assert_int_equal(fx_q16_div(q16(-1), 0), FX_Q16_MIN);
    assert_int_equal(fx_q16_div(0, 0), 0);
    assert_int_equal(fx_q16_div(q16(20000), q16(0.5)), FX_Q16_MAX);
}

static void test_q15_mul(void **state)
{
    (void)state;
    assert_int_equal(fx_q15_mul(FX_Q15_ONE, 1234), 1234);
    assert_int_equal(fx_q15_mul(1234, FX_Q15_ONE), 1234);
    assert_int_equal(fx_q15_mul(0, FX_Q15_ONE), 0);
    assert_int_equal(fx_q15_mul(16384, 16384), 8192);
}

static void test_isqrt(void **state)
{
    (void)state;
    assert_int_equal(fx_isqrt64(0), 0);
    assert_int_equal(fx_isqrt64(1), 1);
    assert_int_equal(fx_isqrt64(15), 3);
    assert_int_equal(fx_isqrt64(16), 4);
    assert_int_equal(fx_isqrt64(UINT64_MAX), 0xFFFFFFFFu);
    assert_int_equal(fx_isqrt64((uint64_t)1 << 62), 1u << 31);
    test_rng_t r = {12345};
    for (int i = 0; i < 10000; i++) {
        uint64_t v = test_rng_next(&r) >> (test_rng_next(&r) % 64);
        uint64_t s = fx_isqrt64(v);
        assert_true(s * s <= v);
        assert_true((s + 1) * (s + 1) > v || s == 0xFFFFFFFFu);
    }
}

static void test_hypot(void **state)
{
    (void)state;
    assert_int_equal(fx_q16_hypot(q16(3), q16(-4)), q16(5));
    assert_int_equal(fx_q16_hypot(FX_Q16_MIN, FX_Q16_MIN), FX_Q16_MAX);
    assert_int_equal(fx_q16_hypot(0, 0), 0);
    /* Against double precision over many scales: within 1 LSB plus 2e-9
     * of the length (fx_polar.c's polynomial and rounding). */
    test_rng_t r = {4242};
    for (int i = 0; i < 20000; i++) {
        double scale = pow(10, test_rng_uniform(&r, -4, 4.3));
        double x = test_rng_uniform(&r, -scale, scale), y = test_rng_uniform(&r, -scale, scale);
        fx_q16_t qx = q16(x), qy = q16(y);
        double ref = hypot(dbl(qx), dbl(qy));
        double got = dbl(fx_q16_hypot(qx, qy));
        if (ref < 32767) {
            assert_true(fabs(got - ref) <= 1.0 / 65536 + 2e-9 * ref);
        }
    }
}

/* fx_polar gives exactly what the two functions give. */
static void test_polar(void **state)
{
    (void)state;
    test_rng_t r = {77};
    for (int i = 0; i < 20000; i++) {
        fx_q16_t x = (fx_q16_t)(int32_t)test_rng_next(&r), y = (fx_q16_t)(int32_t)test_rng_next(&r);
        if (i % 3 == 0) {
            x >>= test_rng_next(&r) % 31;
            y >>= test_rng_next(&r) % 31;
        }
        fx_q16_t len = 0, deg = 0;
        fx_polar(x, y, &len, &deg);
        assert_int_equal(len, fx_q16_hypot(x, y));
        assert_int_equal(deg, fx_atan2_deg(y, x));
        assert_true(deg > q16(-180) && deg <= q16(180));
    }
    fx_q16_t len = 1, deg = 1;
    fx_polar(0, 0, &len, &deg);
    assert_int_equal(len, 0);
    assert_int_equal(deg, 0);
    fx_polar(-FX_Q16_MAX, -1, &len, &deg); /* just below the negative x axis */
    assert_int_equal(deg, q16(180));
}

static void test_atan2(void **state)
{
    (void)state;
    assert_int_equal(fx_atan2_deg(0, 0), 0);
    assert_near(dbl(fx_atan2_deg(q16(1), q16(1))), 45.0, 1e-3);
    assert_near(dbl(fx_atan2_deg(q16(1), q16(-1))), 135.0, 1e-3);
    assert_near(dbl(fx_atan2_deg(q16(-1), q16(-1))), -135.0, 1e-3);
    assert_near(dbl(fx_atan2_deg(0, q16(-2))), 180.0, 1e-3);
    assert_near(dbl(fx_atan2_deg(q16(-2), 0)), -90.0, 1e-3);
    assert_near(dbl(fx_atan2_deg(FX_Q16_MAX, FX_Q16_MIN)), 135.0, 1e-3);
    assert_near(dbl(fx_atan2_deg(1, 1)), 45.0, 1e-3);
    test_rng_t r = {99};
    double worst = 0;
    for (int i = 0; i < 20000; i++) {
        double y = test_rng_uniform(&r, -100, 100), x = test_rng_uniform(&r, -100, 100);
        double ref = atan2(dbl(q16(y)), dbl(q16(x))) * 180.0 / M_PI;
        double got = dbl(fx_atan2_deg(q16(y), q16(x)));
        double e = fabs(got - ref);
        if (e > 180) {
            e = 360 - e;
        }
        worst = e > worst ? e : worst;
    }
    assert_true(worst < 1e-5);
    /* Small vectors keep their precision: one LSB each way. */
    assert_near(dbl(fx_atan2_deg(1, 2)), atan2(1, 2) * 180 / M_PI, 1e-4);
    assert_near(dbl(fx_atan2_deg(-3, -1)), atan2(-3, -1) * 180 / M_PI, 1e-4);
}

static void test_wrap(void **state)
{
    (void)state;
    assert_int_equal(fx_wrap_deg(q16(180)), q16(180));
    assert_int_equal(fx_wrap_deg(q16(-180)), q16(180));
    assert_int_equal(fx_wrap_deg(q16(190)), q16(-170));
    assert_int_equal(fx_wrap_deg(q16(-190)), q16(170));
    assert_int_equal(fx_wrap_deg(q16(720)), 0);
    fx_q16_t w = fx_wrap_deg(FX_Q16_MAX);
    assert_true(w > q16(-180) && w <= q16(180));
    w = fx_wrap_deg(FX_Q16_MIN);
    assert_true(w > q16(-180) && w <= q16(180));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_saturating_add_sub_mul),
        cmocka_unit_test(test_div),
        cmocka_unit_test(test_q15_mul),
        cmocka_unit_test(test_isqrt),
        cmocka_unit_test(test_hypot),
        cmocka_unit_test(test_atan2),
        cmocka_unit_test(test_polar),
        cmocka_unit_test(test_wrap),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
