/*
 * test_labmate_poll.c: the SLCAN status poll (hal/labmate/lm_slcan_poll.h)
 * on a fake clock: one F outstanding at a time, one status answer per F
 * (a second one, or one nobody asked for, is ignored), refusals (three in a
 * row end the polling, an answer resets the count, one at open does not),
 * an unanswered F expiring, the F at open counting as the first poll, and
 * the state from the flags.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include <cmocka.h>

#include "hal/labmate/lm_slcan_poll.h"

static lm_bus_state state_at(const lm_sl_poll *p, double now)
{
    char why[128];
    return lm_slp_state(p, now, why, sizeof why);
}

/* Tick every 10 ms from t0 until an F is due; the time it was, or -1. */
static double next_poll(lm_sl_poll *p, double t0, double limit)
{
    for (double t = t0; t < limit; t += 0.01) {
        if (lm_slp_tick(p, t, NULL)) {
            return t;
        }
    }
    return -1;
}

static void open_answered(lm_sl_poll *p, uint8_t flags)
{
    lm_slp_init(p);
    lm_slp_open(p, 1, flags);
    assert_int_equal(lm_slp_tick(p, 0.0, NULL), 0); /* the first tick starts the clock */
}

/* "Two F polls go out back to back at open": the F at open is the first
 * poll, the next comes a period after the first tick. */
static void test_open_f_is_the_first_poll(void **state)
{
    (void)state;
    lm_sl_poll p;
    open_answered(&p, 0x00);
    assert_int_equal(lm_slp_tick(&p, 0.0, NULL), 0);
    assert_int_equal(lm_slp_tick(&p, 0.1, NULL), 0);
    assert_int_equal(state_at(&p, 0.1), LM_BUS_ACTIVE);
    double t = next_poll(&p, 0.1, 1.0);
    assert_true(t >= LM_SLP_PERIOD - 1e-9);
    /* Error passive read at open is held from the first tick. */
    open_answered(&p, 0x24);
    assert_int_equal(state_at(&p, 0.5), LM_BUS_PASSIVE);
}

/* "A status line nobody asked for is believed": an extra F20 right after a
 * real answer, and one arriving between polls, are ignored. */
static void test_one_answer_per_f(void **state)
{
    (void)state;
    lm_sl_poll p;
    open_answered(&p, 0x00);
    double t = next_poll(&p, 0.0, 1.0);
    assert_true(t > 0);
    assert_int_equal(lm_slp_status(&p, 0x00, t + 0.002), 1);
    assert_int_equal(lm_slp_status(&p, 0x20, t + 0.003), 0); /* a second answer */
    assert_int_equal(lm_slp_status(&p, 0x20, t + 0.100), 0); /* nobody asked */
    assert_int_equal(p.n_unsolicited, 2);
    assert_int_equal(state_at(&p, t + 0.1), LM_BUS_ACTIVE);
    assert_int_equal(p.flags, 0x00);
    /* Before any F was sent too. */
    lm_sl_poll q;
    lm_slp_init(&q);
    assert_int_equal(lm_slp_status(&q, 0x20, 0.0), 0);
    assert_int_equal(state_at(&q, 0.0), LM_BUS_UNKNOWN);
    /* The real answer counts. */
    t = next_poll(&p, t + 0.1, 2.0);
    assert_true(t > 0);
    assert_int_equal(lm_slp_status(&p, 0x20, t), 1);
    assert_int_equal(state_at(&p, t), LM_BUS_PASSIVE);
    assert_int_equal(state_at(&p, t + LM_SLP_PASSIVE_HOLD - 0.01), LM_BUS_PASSIVE);
}

/* One F outstanding at a time; unanswered, it expires and the poll goes on
 * (an expiry is not a refusal). */
static void test_outstanding_and_expiry(void **state)
{
    (void)state;
    lm_sl_poll p;
    open_answered(&p, 0x00);
    double t = next_poll(&p, 0.0, 1.0);
    int expired = 0;
    for (double u = t + 0.01; u < t + LM_SLP_TIMEOUT - 0.005; u += 0.01) {
        assert_int_equal(lm_slp_tick(&p, u, &expired), 0);
        assert_int_equal(expired, 0);
    }
    assert_int_equal(lm_slp_tick(&p, t + LM_SLP_TIMEOUT, &expired), 1);
    assert_int_equal(expired, 1);
    assert_int_equal(p.n_timeouts, 1);
    assert_int_equal(p.refused_run, 0);
    assert_int_equal(p.polling, 1);
}

/* "One refused F turns off bus-state polling for the whole session": one
 * refusal at open, or two while running, do not; three in a row do; an
 * answer in between resets the count. */
static void test_refusals(void **state)
{
    (void)state;
    lm_sl_poll p;
    lm_slp_init(&p);
    lm_slp_open(&p, 0, 0);
    assert_int_equal(lm_slp_tick(&p, 0.0, NULL), 0);
    double t = next_poll(&p, 0.0, 1.0);
    assert_true(t > 0); /* still polled after the refusal at open */
    assert_int_equal(lm_slp_status(&p, 0x20, t), 1);
    assert_int_equal(state_at(&p, t), LM_BUS_PASSIVE);
    /* refused, refused, answered, refused, refused: still polling */
    int script[] = {0, 0, 1, 0, 0};
    for (size_t i = 0; i < sizeof script / sizeof script[0]; i++) {
        t = next_poll(&p, t + 0.01, t + 1.0);
        assert_true(t > 0);
        if (script[i]) {
            assert_int_equal(lm_slp_status(&p, 0x00, t), 1);
        } else {
            lm_slp_refused(&p);
        }
    }
    assert_int_equal(p.polling, 1);
    t = next_poll(&p, t + 0.01, t + 1.0);
    assert_true(t > 0);
    lm_slp_refused(&p); /* the third in a row */
    assert_int_equal(p.polling, 0);
    assert_true(next_poll(&p, t + 0.01, t + 5.0) < 0);
    assert_int_equal(state_at(&p, t + 2.0), LM_BUS_UNKNOWN);
}

/* Flags older than LM_SLP_STALE (the adapter stopped answering) no longer
 * tell the state. */
static void test_stale_flags(void **state)
{
    (void)state;
    lm_sl_poll p;
    open_answered(&p, 0x04);
    assert_int_equal(state_at(&p, 0.5), LM_BUS_WARNING);
    for (double t = 0.01; t < 3.0; t += 0.01) {
        (void)lm_slp_tick(&p, t, NULL);
    }
    assert_int_equal(state_at(&p, 3.0), LM_BUS_UNKNOWN);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_open_f_is_the_first_poll),
        cmocka_unit_test(test_one_answer_per_f),
        cmocka_unit_test(test_outstanding_and_expiry),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_stale_flags),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
