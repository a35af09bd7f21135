/* test_nav_range.c: halving and restoring l_max. */
#include "test_util.h"

#include "firmware/nav/nav.h"

static void test_halves_after_narrow_time(void **state)
{
    (void)state;
    nav_def_t d; /* l_max 3 m, 2000 ms */
    nav_default_def(&d);
    nav_range_t r = {0};
    fx_q16_t near = q16(1.2);
    for (int i = 0; i < 19; i++) {
        assert_int_equal(nav_range_update(&r, &d, near, near, 100), q16(3));
    }
    assert_int_equal(nav_range_update(&r, &d, near, near, 100), q16(1.5));
    assert_int_equal(nav_range_update(&r, &d, near, near, 100), q16(1.5));
    /* One side opens: restored at once, and the timer starts again. */
    assert_int_equal(nav_range_update(&r, &d, near, q16(1.6), 100), q16(3));
    assert_int_equal(r.narrow_for_ms, 0u);
    assert_int_equal(nav_range_update(&r, &d, near, near, 1900), q16(3));
    assert_int_equal(nav_range_update(&r, &d, near, near, 100), q16(1.5));
}

static void test_exactly_half_is_not_narrow(void **state)
{
    (void)state;
    nav_def_t d;
    nav_default_def(&d);
    nav_range_t r = {0};
    assert_int_equal(nav_range_update(&r, &d, q16(1.5), q16(0.1), 5000), q16(3));
    assert_int_equal(nav_range_update(&r, &d, NAV_NO_ECHO, q16(0.1), 5000), q16(3));
}

static void test_disabled_and_timer_saturates(void **state)
{
    (void)state;
    nav_def_t d;
    nav_default_def(&d);
    nav_range_t r = {0};
    d.adapt_range = 0;
    assert_int_equal(nav_range_update(&r, &d, 0, 0, 100000), q16(3));
    d.adapt_range = 1;
    r.narrow_for_ms = UINT16_MAX - 5;
    assert_int_equal(nav_range_update(&r, &d, 0, 0, 100), q16(1.5));
    assert_int_equal(r.narrow_for_ms, UINT16_MAX);
    /* A gap that would wrap a 32-bit sum saturates too. */
    r.narrow_for_ms = 100;
    assert_int_equal(nav_range_update(&r, &d, 0, 0, UINT32_MAX), q16(1.5));
    assert_int_equal(r.narrow_for_ms, UINT16_MAX);
    /* The largest narrow_ms is still reached. */
    r = (nav_range_t){0};
    d.narrow_ms = UINT16_MAX;
    assert_int_equal(nav_range_update(&r, &d, 0, 0, UINT16_MAX - 1u), q16(3));
    assert_int_equal(nav_range_update(&r, &d, 0, 0, 1), q16(1.5));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_halves_after_narrow_time),
        cmocka_unit_test(test_exactly_half_is_not_narrow),
        cmocka_unit_test(test_disabled_and_timer_saturates),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
