/* test_fx_div.c: fx_udiv64_soft and fx_sdiv64_soft (firmware/fixed/fx_div.c,
 * the M4 image's 64-bit division) give C's `/` exactly: every pair of edge
 * values, contiguous sweeps of numerators for each constant divisor the
 * core uses, numerators around 2^32 (where 32 bits end), and
 * random pairs of every bit length. A mismatch names the pair. */
#include "test_util.h"

#include <inttypes.h>

static unsigned long g_checked;

static void check_s(int64_t n, int64_t d)
{
    if (d == 0 || (n == INT64_MIN && d == -1)) {
        return; /* outside the contract, as for `/` */
    }
    int64_t want = n / d, got = fx_sdiv64_soft(n, d);
    if (got != want) {
        fail_msg("fx_sdiv64_soft(%" PRId64 ", %" PRId64 ") = %" PRId64 ", expected %" PRId64, n, d, got,
                 want);
    }
    g_checked++;
}

static void check_u(uint64_t n, uint64_t d)
{
    if (d == 0u) {
        return;
    }
    uint64_t want = n / d, got = fx_udiv64_soft(n, d);
    if (got != want) {
        fail_msg("fx_udiv64_soft(%" PRIu64 ", %" PRIu64 ") = %" PRIu64 ", expected %" PRIu64, n, d, got,
                 want);
    }
    g_checked++;
}

static void test_edge_pairs(void **state)
{
    (void)state;
    int64_t v[272];
    int k = 0;
    v[k++] = 0;
    v[k++] = INT64_MAX;
    v[k++] = INT64_MIN;
    for (int b = 0; b < 63; b++) {
        int64_t p = (int64_t)1 << b;
        v[k++] = p;
        v[k++] = -p;
        v[k++] = p - 1;
        v[k++] = 1 - p;
    }
    const int64_t cs[] = {6, 24, 1000, 360 * 65536, 32767, 65536, 65537, 3, 7, -1000};
    for (size_t i = 0; i < sizeof cs / sizeof cs[0] && k < 272; i++) {
        v[k++] = cs[i];
    }
    for (int i = 0; i < k; i++) {
        for (int j = 0; j < k; j++) {
            check_s(v[i], v[j]);
            check_u((uint64_t)v[i], (uint64_t)v[j]);
            if (v[i] != INT64_MAX && v[j] != INT64_MIN) {
                check_s(v[i] + 1, v[j] - 1);
            }
        }
    }
}

/* The constant divisors of the core's call sites (nav_drive, nav_guard,
 * nav_guard_mem): every numerator in a window around 0 and around large
 * magnitudes, both signs. */
static void test_constant_divisors_sweep(void **state)
{
    (void)state;
    const int64_t ds[] = {6, 24, 1000, 360 * 65536};
    const int64_t centres[] = {0, (int64_t)1 << 32, (int64_t)1 << 40, (int64_t)1 << 50, INT64_MAX / 2};
    for (size_t i = 0; i < sizeof ds / sizeof ds[0]; i++) {
        for (size_t c = 0; c < sizeof centres / sizeof centres[0]; c++) {
            for (int64_t n = -100000; n <= 100000; n++) {
                check_s(centres[c] + n, ds[i]);
                check_s(n - centres[c], ds[i]);
            }
        }
    }
}

/* Where 32 bits end: n and d on both sides of 2^32. */
static void test_around_2_32(void **state)
{
    (void)state;
    const uint64_t b = (uint64_t)1 << 32;
    for (uint64_t n = b - 2000; n <= b + 2000; n++) {
        for (uint64_t d = 1; d <= 64; d++) {
            check_u(n, d);
            check_u(n, b - d);
            check_u(n, b + d);
            check_u(n * 1000u + d, n - d);
        }
    }
}

static void test_random_pairs(void **state)
{
    (void)state;
    test_rng_t r = {0x9E3779B97F4A7C15ULL};
    for (int i = 0; i < 2000000; i++) {
        uint64_t a = test_rng_next(&r), b = test_rng_next(&r);
        unsigned sa = (unsigned)(test_rng_next(&r) % 64u), sb = (unsigned)(test_rng_next(&r) % 64u);
        uint64_t n = a >> sa, d = b >> sb;
        check_u(n, d);
        check_s((int64_t)n, (int64_t)d);
        check_s(-(int64_t)(n >> 1), (int64_t)d);
        check_s((int64_t)(n >> 1), -(int64_t)(d >> 1));
    }
    assert_true(g_checked > 8000000u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_edge_pairs),
        cmocka_unit_test(test_constant_divisors_sweep),
        cmocka_unit_test(test_around_2_32),
        cmocka_unit_test(test_random_pairs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
