/* test_num.c: the number parser (host/io/num.h): whole strings only, ranges
 * inclusive, no sign/space/hex/octal for integers, *out untouched on a
 * failure, hexadecimal words, pairs "X,Y", and the num_opt_ forms' one-line
 * messages. */
#include <float.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "test_stderr.h"

#include "host/io/num.h"

static void test_double(void **st)
{
    (void)st;
    double v = -7;
    assert_int_equal(num_double("0.25", 0, 1, &v), 0);
    assert_true(v == 0.25);
    assert_int_equal(num_double("1e-3", 0.001, 1, &v), 0); /* both ends inclusive */
    assert_true(v == 0.001);
    assert_int_equal(num_double("-2.5", -3, 0, &v), 0);
    assert_true(v == -2.5);
    assert_int_equal(num_double("0x10", 0, 100, &v), 0); /* what strtod takes */
    assert_true(v == 16);
    v = -7;
    const char *bad[] = {"", " 1", "1 ", "1x", "x", "-", ".", "nan", "inf", "-inf", "1e999",
                         "1e-400", "2", "-0.5"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(num_double(bad[i], -0.1, 1.5, &v), -1);
        assert_true(v == -7); /* untouched */
    }
    assert_int_equal(num_double(NULL, 0, 1, &v), -1);
    assert_int_equal(num_double("1e308", -DBL_MAX, DBL_MAX, &v), 0);
}

static void test_u64(void **st)
{
    (void)st;
    uint64_t v = 7;
    assert_int_equal(num_u64("0", 0, UINT64_MAX, &v), 0);
    assert_true(v == 0);
    assert_int_equal(num_u64("18446744073709551615", 0, UINT64_MAX, &v), 0);
    assert_true(v == UINT64_MAX);
    assert_int_equal(num_u64("010", 0, 100, &v), 0); /* decimal, not octal */
    assert_true(v == 10);
    v = 7;
    const char *bad[] = {"", "-1", "+1", " 1", "1 ", "0x10", "1.0", "1e3", "18446744073709551616",
                         "101"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(num_u64(bad[i], 0, 100, &v), -1);
        assert_true(v == 7);
    }
    assert_int_equal(num_u64("4", 5, 9, &v), -1);
}

static void test_long(void **st)
{
    (void)st;
    long v = 7;
    assert_int_equal(num_long("-12", -12, 12, &v), 0);
    assert_int_equal(v, -12);
    assert_int_equal(num_long("12", -12, 12, &v), 0);
    assert_int_equal(v, 12);
    v = 7;
    const char *bad[] = {"", "-", "--1", "+3", "13", "-13", "1.5", "99999999999999999999"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(num_long(bad[i], -12, 12, &v), -1);
        assert_int_equal(v, 7);
    }
}

static void test_i64(void **st)
{
    (void)st;
    int64_t v = 7;
    assert_int_equal(num_i64("-9223372036854775808", INT64_MIN, INT64_MAX, &v), 0);
    assert_true(v == INT64_MIN);
    assert_int_equal(num_i64("9223372036854775807", INT64_MIN, INT64_MAX, &v), 0);
    assert_true(v == INT64_MAX);
    assert_int_equal(num_i64("-0", -1, 1, &v), 0);
    assert_true(v == 0);
    v = 7;
    const char *bad[] = {"", "-", "+1", " 1", "1 ", "0x10", "9223372036854775808",
                         "-9223372036854775809", "1.0", "11"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(num_i64(bad[i], -10, 10, &v), -1);
        assert_true(v == 7);
    }
    /* beyond int64_t is refused, not clamped to its end */
    assert_int_equal(num_i64("9223372036854775808", INT64_MIN, INT64_MAX, &v), -1);
    assert_int_equal(num_i64("-9223372036854775809", INT64_MIN, INT64_MAX, &v), -1);
    assert_true(v == 7);
}

static void test_hex64(void **st)
{
    (void)st;
    uint64_t v = 7;
    assert_int_equal(num_hex64("00000000000000ff", &v), 0);
    assert_true(v == 255);
    assert_int_equal(num_hex64("FFFFFFFFFFFFFFFF", &v), 0);
    assert_true(v == UINT64_MAX);
    assert_int_equal(num_hex64("a", &v), 0);
    assert_true(v == 10);
    v = 7;
    const char *bad[] = {"", "0x12345678901234", "-123456789abcdef", "+123456789abcdef",
                         " 123456789abcdef", "123456789abcdefg", "10000000000000000", NULL};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(num_hex64(bad[i], &v), -1);
        assert_true(v == 7);
    }
}

static void test_double_pair(void **st)
{
    (void)st;
    double x = 7, y = 7;
    assert_int_equal(num_double_pair("4.5,-1", ',', -10, 10, &x, &y), 0);
    assert_true(x == 4.5 && y == -1);
    assert_int_equal(num_double_pair("1e1,-1e1", ',', -10, 10, &x, &y), 0); /* inclusive */
    assert_true(x == 10 && y == -10);
    x = y = 7;
    const char *bad[] = {"", "1", "1,", ",1", "1,2,3", " 1,2", "1, 2", "1 ,2", "x,1",
                         "inf,0", "0,nan", "11,0", "0,-11", "1;2", NULL};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(num_double_pair(bad[i], ',', -10, 10, &x, &y), -1);
        assert_true(x == 7 && y == 7); /* both untouched, the first too */
    }
    char longer[80];
    memset(longer, '0', sizeof longer);
    memcpy(longer + 70, "1,2", 4); /* a first number longer than any needs to be */
    assert_int_equal(num_double_pair(longer, ',', -10, 10, &x, &y), -1);
}

static void test_opt_messages(void **st)
{
    (void)st;
    test_stderr_t c;
    double d = 0;
    uint64_t u = 0;
    int i = 0;

    test_stderr_begin(&c);
    assert_int_equal(num_opt_double("sim: serve", "--rate", "fast", 0.1, 1000, "0.1..1000 Hz", &d),
                     -1);
    test_stderr_end(&c);
    assert_string_equal(c.text, "sim: serve: --rate 'fast' is not a number; expected 0.1..1000 Hz\n");

    test_stderr_begin(&c);
    assert_int_equal(num_opt_double("sim: serve", "--rate", "0", 0.1, 1000, "0.1..1000 Hz", &d), -1);
    test_stderr_end(&c);
    assert_string_equal(c.text, "sim: serve: --rate '0' is out of range; expected 0.1..1000 Hz\n");

    test_stderr_begin(&c);
    assert_int_equal(num_opt_u64("sim: run", "--seed", "-1", 0, UINT64_MAX,
                                 "an unsigned integer", &u), -1);
    assert_int_equal(num_opt_int("x", "--n", "5", 1, 4, "1..4", &i), -1);
    test_stderr_end(&c);
    assert_string_equal(c.text,
                        "sim: run: --seed '-1' is not a number; expected an unsigned integer\n"
                        "x: --n '5' is out of range; expected 1..4\n");
    assert_int_equal(i, 0);

    test_stderr_begin(&c);
    assert_int_equal(num_opt_int("x", "--n", "4", 1, 4, "1..4", &i), 0);
    assert_int_equal(num_opt_u64("x", "--s", "42", 0, 100, "0..100", &u), 0);
    assert_int_equal(num_opt_double("x", "--d", "2.5", 0, 3, "0..3", &d), 0);
    test_stderr_end(&c);
    assert_string_equal(c.text, ""); /* silent when it parses */
    assert_int_equal(i, 4);
    assert_true(u == 42 && d == 2.5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_double),
        cmocka_unit_test(test_u64),
        cmocka_unit_test(test_long),
        cmocka_unit_test(test_i64),
        cmocka_unit_test(test_hex64),
        cmocka_unit_test(test_double_pair),
        cmocka_unit_test(test_opt_messages),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
