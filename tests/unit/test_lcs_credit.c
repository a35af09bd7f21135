/* test_lcs_credit.c: the bookkeeping of one step with the GA off: the
 * winners' payments equal what the rest of their match sets receive, the
 * reward is shared by firing degree with nothing lost, the life tax decays
 * a strength as S (1 - tau)^t within a stated rounding bound, and the total
 * strength changes by exactly rewards - taxes. A reference model, written
 * from docs/lcs.md, predicts every strength of every step exactly. Then the
 * GA's triggers: every n_gen steps, after a collision, after no progress. */
#include <math.h>
#include <string.h>

#include "test_util.h"

#include "firmware/lcs/lcs.h"
#include "firmware/nav/nav_rules.h"

static lcs_classifier_t pop[1024];
static lcs_classifier_t before[1024];
static uint8_t rin[FZ_MAX_RULES * FZ_MAX_INPUTS], rout[FZ_MAX_RULES * FZ_MAX_OUTPUTS];

static lcs_def_t def_no_ga(void)
{
    lcs_def_t d = lcs_default_def();
    d.n_gen = 0;
    d.no_progress_steps = 0;
    d.ga_after_collision = 0;
    return d;
}

static void setup(lcs_t *s, lcs_table_t *t, const lcs_def_t *d)
{
    assert_int_equal(lcs_init(s, d, &nav_default_BG, NULL, pop, 1024), LCS_OK);
    assert_int_equal(lcs_table_init(s, t, rin, rout, FZ_MAX_RULES), LCS_OK);
}

static int64_t clampS(int64_t v)
{
    return v < 0 ? 0 : (v > LCS_STRENGTH_MAX ? LCS_STRENGTH_MAX : v);
}

static int64_t rate(int64_t sv, uint32_t r)
{
    return sv <= 0 ? 0 : (int64_t)(((uint64_t)sv * r + (1ull << 29)) >> 30);
}

/* The reference model of lcs_reinforce without the GA: p (a copy of the
 * population after the auction, winners flagged) -> the strengths after the
 * step. */
static void reference(const lcs_t *s, lcs_classifier_t *p, const fz_work_t *w, fx_q16_t reward)
{
    int n = s->size;
    int64_t S[1024];
    for (int i = 0; i < n; i++) {
        S[i] = p[i].strength;
    }
    if (w != NULL) {
        int64_t M = 0, top = 0;
        for (int i = 0; i < n; i++) {
            if (i == 0 || p[i].cond != p[i - 1].cond) {
                int64_t mu = lcs_cond_degree(s, w, p[i].cond);
                M += mu;
                top = mu > top ? mu : top;
            }
        }
        if (M > 0) {
            int64_t given = 0;
            int top_w = -1;
            for (int i = 0; i < n;) {
                int e = i;
                while (e < n && p[e].cond == p[i].cond) {
                    e++;
                }
                int64_t mu = lcs_cond_degree(s, w, p[i].cond);
                if (mu > 0) {
                    int win = -1;
                    for (int j = i; j < e; j++) {
                        if (p[j].flags & LCS_F_WINNER) {
                            win = j;
                        }
                    }
                    assert_true(win >= 0);
                    int64_t P = rate(S[win], s->def.f_bid) * mu / M;
                    int m = e - i;
                    if (s->def.payment == LCS_PAY_NONE) {
                        S[win] -= P;
                    } else if (m > 1) {
                        S[win] -= P;
                        int64_t share = P / (m - 1), rem = P % (m - 1);
                        for (int j = i; j < e; j++) {
                            if (j != win) {
                                S[j] = clampS(S[j] + share + (rem-- > 0 ? 1 : 0));
                            }
                        }
                    }
                    int64_t r = (int64_t)reward * mu / M;
                    given += r;
                    S[win] = clampS(S[win] + r);
                    if (top_w < 0 && mu == top) {
                        top_w = win;
                    }
                }
                i = e;
            }
            S[top_w] = clampS(S[top_w] + reward - given);
        }
    }
    for (int i = 0; i < n; i++) {
        S[i] -= rate(S[i], s->def.life_tax);
        p[i].strength = (fx_q16_t)S[i];
        p[i].flags = 0;
    }
}

/* One step on a crisp perception of antecedent a. */
static void crisp_step(lcs_t *s, lcs_table_t *t, uint16_t a, fx_q16_t reward)
{
    static fz_work_t w;
    lcs_crisp_work(s, lcs_cond_of_index(s, a), &w);
    assert_int_equal(lcs_auction(s, t), LCS_OK);
    lcs_feedback_t fb = {reward, 0, 0, 0};
    assert_int_equal(lcs_reinforce(s, &w, &fb), LCS_OK);
}

/* One antecedent fires: the winner pays its bid B to the other two, each
 * gets B/2 (one of them the odd LSB), and takes the reward. */
static void test_one_auction(void **state)
{
    (void)state;
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_no_ga();
    d.life_tax = 0;
    d.f_bid = LCS_RATE_RATIO(1, 10);
    setup(&s, &t, &d);
    test_rng_t r = {1};
    for (int i = 0; i < s.size; i++) {
        s.pop[i].strength = (fx_q16_t)(test_rng_next(&r) % (uint64_t)FX_Q16_INT(100));
    }
    for (int trial = 0; trial < 200; trial++) {
        uint16_t a = (uint16_t)(test_rng_next(&r) % 81u);
        static fz_work_t w;
        lcs_crisp_work(&s, lcs_cond_of_index(&s, a), &w);
        assert_int_equal(lcs_auction(&s, &t), LCS_OK);
        memcpy(before, s.pop, sizeof pop);
        lcs_feedback_t fb = {FX_Q16_RATIO(3, 4), 0, 0, 0};
        assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_OK);
        int win = -1;
        for (int j = a * 3; j < a * 3 + 3; j++) {
            if (before[j].flags & LCS_F_WINNER) {
                win = j;
            }
        }
        assert_true(win >= 0);
        int64_t B = rate(before[win].strength, d.f_bid);
        assert_int_equal(s.pop[win].strength, before[win].strength - B + FX_Q16_RATIO(3, 4));
        int64_t got = 0;
        for (int j = a * 3; j < a * 3 + 3; j++) {
            if (j != win) {
                int64_t dj = s.pop[j].strength - before[j].strength;
                assert_true(dj == B / 2 || dj == B / 2 + 1);
                got += dj;
            }
        }
        assert_int_equal(got, B);
        assert_int_equal(s.last.paid, B);
        assert_int_equal(s.last.received, B);
        assert_int_equal(s.last.rewards, FX_Q16_RATIO(3, 4));
        assert_int_equal(s.last.n_fired, 1);
        for (int j = 0; j < s.size; j++) {
            if (j / 3 != a) {
                assert_int_equal(s.pop[j].strength, before[j].strength);
            }
        }
    }
}

/* Four antecedents fire with degrees 1/4, 1/4, 1/2, 1/2 (a fuzzy
 * perception): each winner pays and earns in proportion; nothing is lost. */
static void test_fuzzy_shares(void **state)
{
    (void)state;
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_no_ga();
    d.f_bid = LCS_RATE_RATIO(1, 10);
    setup(&s, &t, &d);
    static fz_work_t w;
    memset(&w, 0, sizeof w);
    w.mu[0][0] = 8192;
    w.mu[0][1] = 24575;
    w.mu[1][2] = FX_Q15_ONE;
    w.mu[2][0] = 16384;
    w.mu[2][1] = 16384;
    w.mu[3][1] = FX_Q15_ONE;
    assert_int_equal(lcs_auction(&s, &t), LCS_OK);
    memcpy(before, s.pop, sizeof pop);
    const fx_q16_t R = FX_Q16_INT(7) + 3;
    lcs_feedback_t fb = {R, 0, 0, 0};
    assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_OK);
    assert_int_equal(s.last.n_fired, 4);
    assert_int_equal(s.last.rewards, R);
    assert_int_equal(s.last.paid, s.last.received);
    assert_true(s.last.paid > 0);
    reference(&s, before, &w, R);
    for (int i = 0; i < s.size; i++) {
        assert_int_equal(s.pop[i].strength, before[i].strength);
    }
}

/* No rule fires: the tax alone. |S_t - S_0 (1 - tau)^t| <= min(t, 1/tau) / 2
 * LSB (each step rounds by at most half an LSB, and earlier errors shrink
 * by 1 - tau), as long as tau * S stays above half an LSB. */
static void test_tax_decay(void **state)
{
    (void)state;
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_no_ga();
    d.life_tax = LCS_RATE_RATIO(1, 100);
    setup(&s, &t, &d);
    const fx_q16_t s0[3] = {FX_Q16_INT(1000), FX_Q16_INT(10), FX_Q16_RATIO(1, 2)};
    for (int i = 0; i < s.size; i++) {
        s.pop[i].strength = s0[i % 3];
    }
    double tau = d.life_tax / 1073741824.0;
    double worst = 0;
    for (int step = 1; step <= 1500; step++) {
        lcs_feedback_t fb = {0, 0, 0, 0};
        assert_int_equal(lcs_reinforce(&s, NULL, &fb), LCS_OK);
        double bound = 0.5 * fmin(step, 1.0 / tau);
        for (int k = 0; k < 3; k++) {
            double want = s0[k] * pow(1.0 - tau, step);
            if (want * tau < 0.5) {
                continue; /* below the floor: the tax rounds to 0 */
            }
            double err = fabs(s.pop[k].strength - want);
            worst = fmax(worst, err);
            assert_true(err <= bound);
        }
    }
    print_message("tax: largest |S_t - S_0 (1 - tau)^t| %.2f LSB (bound 50)\n", worst);
    /* The floor: at 0.5 / tau = 50 LSB and below, the tax rounds to 0. */
    assert_true(s.pop[2].strength > 0);
    assert_true(s.pop[2].strength <= 50);
}

/* 5000 random steps (crisp and fuzzy perceptions, steps where nothing ran,
 * rewards of either sign): every strength as the reference model says, and
 * total' - total == received - paid + rewards - taxes exactly, with
 * received == paid and the requested reward all credited, clipped at 0 or
 * dropped. */
static void run_identity(lcs_payment_t pay)
{
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_no_ga();
    d.payment = pay;
    d.f_bid = LCS_RATE_RATIO(1, 20);
    d.life_tax = LCS_RATE_RATIO(1, 500);
    setup(&s, &t, &d);
    test_rng_t r = {pay == LCS_PAY_NONE ? 2u : 3u};
    static fz_work_t w;
    int64_t total = lcs_total_strength(&s);
    int64_t sum_paid = 0, sum_clipped = 0;
    for (int step = 0; step < 5000; step++) {
        int kind = (int)(test_rng_next(&r) % 4u);
        const fz_work_t *wp = &w;
        if (kind == 0) {
            lcs_crisp_work(&s, lcs_cond_of_index(&s, (uint16_t)(test_rng_next(&r) % 81u)), &w);
        } else if (kind < 3) {
            fx_q16_t in[4] = {q16(test_rng_uniform(&r, -90, 90)), q16(test_rng_uniform(&r, 0.2, 1.7)),
                              q16(test_rng_uniform(&r, 0.2, 1.7)), q16(test_rng_uniform(&r, 0.2, 1.7))};
            fz_fuzzify(&nav_default_BG, &w, in);
        } else {
            wp = NULL;
        }
        fx_q16_t R = (fx_q16_t)(test_rng_next(&r) % (uint64_t)FX_Q16_INT(3)) - FX_Q16_RATIO(1, 2);
        assert_int_equal(lcs_auction(&s, &t), LCS_OK);
        memcpy(before, s.pop, sizeof pop);
        lcs_feedback_t fb = {R, 0, 0, 0};
        assert_int_equal(lcs_reinforce(&s, wp, &fb), LCS_OK);
        reference(&s, before, wp, R);
        for (int i = 0; i < s.size; i++) {
            assert_int_equal(s.pop[i].strength, before[i].strength);
        }
        const lcs_report_t *p = &s.last;
        int64_t now = lcs_total_strength(&s);
        assert_int_equal(now - total, p->received - p->paid + p->rewards - p->taxes + p->ga_delta);
        assert_int_equal(p->ga_delta, 0);
        assert_int_equal(p->lost, 0);
        assert_int_equal(p->received, pay == LCS_PAY_NONE ? 0 : p->paid);
        assert_int_equal(p->rewards + p->reward_clipped + p->reward_dropped, R);
        if (wp == NULL) {
            assert_int_equal(p->reward_dropped, R);
        }
        sum_paid += p->paid;
        sum_clipped += p->reward_clipped;
        total = now;
    }
    assert_true(sum_paid > 0);
    assert_true(sum_clipped < 0); /* negative rewards met strength 0 */
}

static void test_identity_match_set(void **state)
{
    (void)state;
    run_identity(LCS_PAY_MATCH_SET);
}

static void test_identity_pay_none(void **state)
{
    (void)state;
    run_identity(LCS_PAY_NONE);
}

/* An antecedent with a single classifier has no one to pay. */
static void test_sole_classifier(void **state)
{
    (void)state;
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_no_ga();
    d.per_antecedent = 1;
    d.life_tax = 0;
    setup(&s, &t, &d);
    fx_q16_t s0 = s.pop[5].strength;
    crisp_step(&s, &t, 5, FX_Q16_ONE);
    assert_int_equal(s.last.paid, 0);
    assert_int_equal(s.pop[5].strength, s0 + FX_Q16_ONE);
}

/* At LCS_STRENGTH_MAX a reward is clipped and a payment lost, and counted. */
static void test_saturation(void **state)
{
    (void)state;
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_no_ga();
    d.life_tax = 0;
    d.f_bid = LCS_RATE_ONE;
    d.bid_noise = 0;
    setup(&s, &t, &d);
    s.pop[0].strength = LCS_STRENGTH_MAX;
    s.pop[1].strength = LCS_STRENGTH_MAX - 10;
    s.pop[2].strength = LCS_STRENGTH_MAX - 5;
    int64_t total = lcs_total_strength(&s);
    crisp_step(&s, &t, 0, FX_Q16_INT(100));
    /* pop[0] won (strongest, no noise), paid all of it: 8192.0 to each of
     * the others, who could take 10 and 5 LSB; then the reward. */
    assert_int_equal(s.last.paid, LCS_STRENGTH_MAX);
    assert_int_equal(s.last.received, 15);
    assert_int_equal(s.last.lost, LCS_STRENGTH_MAX - 15);
    assert_int_equal(s.pop[0].strength, FX_Q16_INT(100));
    assert_int_equal(s.pop[1].strength, LCS_STRENGTH_MAX);
    assert_int_equal(lcs_total_strength(&s) - total,
                     s.last.received - s.last.paid + s.last.rewards - s.last.taxes);
    s.pop[0].strength = LCS_STRENGTH_MAX;
    s.def.f_bid = 1;
    crisp_step(&s, &t, 0, FX_Q16_INT(100));
    assert_true(s.last.reward_clipped > 0);
    assert_true(s.pop[0].strength <= LCS_STRENGTH_MAX);
}

static void test_collision_and_null(void **state)
{
    (void)state;
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_no_ga();
    setup(&s, &t, &d);
    static fz_work_t w;
    lcs_crisp_work(&s, 0, &w);
    assert_int_equal(lcs_auction(&s, &t), LCS_OK);
    lcs_feedback_t fb = {FX_Q16_ONE, 1, 0, 0};
    assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_OK);
    assert_int_equal(s.last.rewards, 0); /* a collision earns nothing */
    assert_int_equal(s.last.ga, 0);      /* GA off */
    assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_ERR_SEQUENCE); /* no auction since */
    fb.collision = 0;
    assert_int_equal(lcs_reinforce(&s, NULL, &fb), LCS_OK);
    assert_int_equal(s.last.reward_dropped, FX_Q16_ONE);
    s.def.ga_after_collision = 1;
    fb.collision = 1;
    assert_int_equal(lcs_reinforce(&s, NULL, &fb), LCS_OK);
    assert_int_equal(s.last.ga, 2); /* raised mutation */
    assert_int_equal(s.run.ga_runs, 1);
    assert_int_equal(lcs_check(&s), LCS_OK);
}

static void test_periodic_ga(void **state)
{
    (void)state;
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_no_ga();
    d.n_gen = 7;
    setup(&s, &t, &d);
    int64_t total = lcs_total_strength(&s);
    test_rng_t r = {8};
    for (int step = 1; step <= 70; step++) {
        crisp_step(&s, &t, (uint16_t)(test_rng_next(&r) % 81u), FX_Q16_ONE);
        assert_int_equal(s.last.ga, step % 7 == 0 ? 1 : 0);
        const lcs_report_t *p = &s.last;
        int64_t now = lcs_total_strength(&s);
        assert_int_equal(now - total, p->received - p->paid + p->rewards - p->taxes + p->ga_delta);
        total = now;
    }
    assert_int_equal(s.run.ga_runs, 10);
    assert_int_equal(s.run.steps, 70);
}

/* The goal distance does not fall by the margin for the window: the GA runs
 * with the raised mutation, and the detector re-arms. Progress resets it. */
static void test_no_progress(void **state)
{
    (void)state;
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_no_ga();
    d.no_progress_steps = 20;
    setup(&s, &t, &d);
    lcs_feedback_t fb = {0, 0, 1, FX_Q16_INT(5)};
    int runs_at[3] = {0}, n = 0;
    for (int step = 1; step <= 70; step++) {
        fb.goal_dist_m = FX_Q16_INT(5) - (fx_q16_t)step * 100; /* creeping: below the margin */
        assert_int_equal(lcs_reinforce(&s, NULL, &fb), LCS_OK);
        if (s.last.ga != 0) {
            assert_int_equal(s.last.ga, 2);
            assert_true(n < 3);
            runs_at[n++] = step;
        }
    }
    assert_int_equal(n, 3);
    assert_int_equal(runs_at[0], 21);
    assert_int_equal(runs_at[1], 41);
    assert_int_equal(runs_at[2], 61);
    /* Real progress: 3 cm a step, the margin (5 cm) every other step. */
    for (int step = 1; step <= 100; step++) {
        fb.goal_dist_m = FX_Q16_INT(4) - (fx_q16_t)step * FX_Q16_RATIO(3, 100);
        assert_int_equal(lcs_reinforce(&s, NULL, &fb), LCS_OK);
        assert_int_equal(s.last.ga, 0);
    }
    /* Without a goal distance the detector is off. */
    fb.have_goal = 0;
    for (int step = 1; step <= 100; step++) {
        assert_int_equal(lcs_reinforce(&s, NULL, &fb), LCS_OK);
        assert_int_equal(s.last.ga, 0);
    }
}

/* ---- the bucket brigade (LCS_PAY_BUCKET) ---- */

static lcs_def_t def_bucket(void)
{
    lcs_def_t d = def_no_ga();
    d.payment = LCS_PAY_BUCKET;
    d.f_bid = LCS_RATE_RATIO(1, 10);
    d.discount = FX_Q16_RATIO(9, 10);
    d.life_tax = 0;
    d.bid_noise = 0;
    return d;
}

static uint16_t winner_of(const lcs_t *s, uint16_t a)
{
    uint16_t k = s->def.per_antecedent;
    for (uint16_t j = (uint16_t)(a * k); j < (uint16_t)((a + 1) * k); j++) {
        if (s->pop[j].flags & LCS_F_WINNER) {
            return j;
        }
    }
    fail_msg("no winner in antecedent %u", (unsigned)a);
    return 0;
}

/* Step 1 (antecedent 5): its winner pays its bid to nobody (no previous
 * step): all lost. Step 2 (antecedent 40): its winner pays its bid, and the
 * winner of step 1 receives trunc(gamma * bid), the rest is lost. The
 * rest of the match sets get nothing. */
static void test_bucket_pays_the_previous_winner(void **state)
{
    (void)state;
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_bucket();
    setup(&s, &t, &d);
    static fz_work_t w;
    fx_q16_t R = FX_Q16_RATIO(3, 4);
    lcs_crisp_work(&s, lcs_cond_of_index(&s, 5), &w);
    assert_int_equal(lcs_auction(&s, &t), LCS_OK);
    uint16_t w1 = winner_of(&s, 5);
    memcpy(before, s.pop, sizeof pop);
    lcs_feedback_t fb = {R, 0, 0, 0};
    assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_OK);
    int64_t b1 = rate(before[w1].strength, d.f_bid);
    assert_int_equal(s.pop[w1].strength, before[w1].strength - b1 + R);
    assert_int_equal(s.last.paid, b1);
    assert_int_equal(s.last.received, 0);
    assert_int_equal(s.last.lost, b1);
    assert_int_equal(s.chain.n, 1);
    assert_int_equal(s.chain.idx[0], w1);
    for (int i = 0; i < s.size; i++) {
        if (i != w1) {
            assert_int_equal(s.pop[i].strength, before[i].strength);
        }
    }
    lcs_crisp_work(&s, lcs_cond_of_index(&s, 40), &w);
    assert_int_equal(lcs_auction(&s, &t), LCS_OK);
    uint16_t w2 = winner_of(&s, 40);
    memcpy(before, s.pop, sizeof pop);
    fb.reward = 0;
    assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_OK);
    int64_t b2 = rate(before[w2].strength, d.f_bid);
    int64_t q = (b2 * d.discount) >> 16;
    assert_int_equal(s.pop[w2].strength, before[w2].strength - b2);
    assert_int_equal(s.pop[w1].strength, before[w1].strength + q);
    assert_int_equal(s.last.paid, b2);
    assert_int_equal(s.last.received, q);
    assert_int_equal(s.last.lost, b2 - q);
    for (int i = 0; i < s.size; i++) {
        if (i != w1 && i != w2) {
            assert_int_equal(s.pop[i].strength, before[i].strength);
        }
    }
    /* A collision ends the chain; so does lcs_end_episode. */
    fb.collision = 1;
    assert_int_equal(lcs_auction(&s, &t), LCS_OK);
    assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_OK);
    assert_int_equal(s.chain.n, 0);
    fb.collision = 0;
    assert_int_equal(lcs_auction(&s, &t), LCS_OK);
    assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_OK);
    assert_int_equal(s.chain.n, 1);
    lcs_end_episode(&s);
    assert_int_equal(s.chain.n, 0);
    assert_int_equal(lcs_auction(&s, &t), LCS_OK);
    assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_OK);
    assert_int_equal(s.last.received, 0); /* the first step of a chain pays nobody */
    assert_int_equal(s.last.lost, s.last.paid);
    /* A previous winner the GA replaced is not paid. */
    uint16_t j = s.chain.idx[0], msg = s.pop[j].msg;
    s.pop[j].msg = (uint16_t)(msg == 0u ? 1u : 0u); /* LinVel 0, RotVel 0 or 1: valid */
    assert_int_equal(lcs_auction(&s, &t), LCS_OK);
    assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_OK);
    assert_int_equal(s.last.received, 0);
    assert_int_equal(s.last.lost, s.last.paid);
    assert_int_equal(lcs_check(&s), LCS_OK);
}

/* Fuzzy perceptions, random rewards (some negative), steps where no rule
 * ran, collisions, the GA on: every step the total changes by exactly
 * received - paid + rewards - taxes + ga_delta, received = paid - lost,
 * every strength stays in range and the state stays consistent. */
static void test_bucket_identity(void **state)
{
    (void)state;
    lcs_t s;
    lcs_table_t t;
    lcs_def_t d = def_bucket();
    d.life_tax = LCS_RATE_RATIO(1, 500);
    d.bid_noise = FX_Q16_INT(2);
    d.n_gen = 7;
    d.ga_after_collision = 1;
    setup(&s, &t, &d);
    test_rng_t r = {11u};
    static fz_work_t w;
    int64_t total = lcs_total_strength(&s);
    int64_t sum_received = 0, sum_lost = 0;
    for (int step = 0; step < 5000; step++) {
        int kind = (int)(test_rng_next(&r) % 8u);
        const fz_work_t *wp = &w;
        if (kind == 0) {
            lcs_crisp_work(&s, lcs_cond_of_index(&s, (uint16_t)(test_rng_next(&r) % 81u)), &w);
        } else if (kind < 7) {
            fx_q16_t in[4] = {q16(test_rng_uniform(&r, -90, 90)), q16(test_rng_uniform(&r, 0.2, 1.7)),
                              q16(test_rng_uniform(&r, 0.2, 1.7)), q16(test_rng_uniform(&r, 0.2, 1.7))};
            fz_fuzzify(&nav_default_BG, &w, in);
        } else {
            wp = NULL;
        }
        fx_q16_t R = (fx_q16_t)(test_rng_next(&r) % (uint64_t)FX_Q16_INT(3)) - FX_Q16_RATIO(1, 2);
        uint8_t coll = (uint8_t)(test_rng_next(&r) % 50u == 0u);
        assert_int_equal(lcs_auction(&s, &t), LCS_OK);
        lcs_feedback_t fb = {R, coll, 0, 0};
        assert_int_equal(lcs_reinforce(&s, wp, &fb), LCS_OK);
        const lcs_report_t *p = &s.last;
        int64_t now = lcs_total_strength(&s);
        assert_int_equal(now - total, p->received - p->paid + p->rewards - p->taxes + p->ga_delta);
        assert_int_equal(p->received, p->paid - p->lost);
        assert_true(p->lost >= 0 && p->received >= 0);
        if (coll || wp == NULL) {
            assert_int_equal(s.chain.n, 0);
        }
        for (int i = 0; i < s.size; i++) {
            assert_true(s.pop[i].strength >= 0 && s.pop[i].strength <= LCS_STRENGTH_MAX);
        }
        assert_int_equal(lcs_check(&s), LCS_OK);
        sum_received += p->received;
        sum_lost += p->lost;
        total = now;
    }
    assert_true(sum_received > 0);
    assert_true(sum_lost > 0);
}

/* Delayed credit: antecedents 10 and 20 alternate and only the steps of 20
 * are rewarded (1.0). With the bucket brigade (f_bid 0.1, gamma 0.9) the
 * rule of 10, which leads to the reward, becomes worth nearly as much as
 * the rule of 20 (S10 -> gamma S20 in the limit); with the paper's
 * payment it never gains (a group of one has no one to pay or be paid by)
 * and the reward piles up in the rule of 20. */
static void test_bucket_delayed_credit(void **state)
{
    (void)state;
    for (int bucket = 0; bucket < 2; bucket++) {
        lcs_t s;
        lcs_table_t t;
        lcs_def_t d = def_bucket();
        d.per_antecedent = 1; /* one classifier each: they always win */
        d.seed_copies = 1;
        if (!bucket) {
            d.payment = LCS_PAY_MATCH_SET;
        }
        setup(&s, &t, &d);
        fx_q16_t s0 = s.pop[10].strength;
        for (int i = 0; i < 400; i++) {
            crisp_step(&s, &t, 10, 0);
            crisp_step(&s, &t, 20, FX_Q16_ONE);
        }
        double s10 = dbl(s.pop[10].strength), s20 = dbl(s.pop[20].strength);
        if (bucket) {
            /* The fixed point of the cycle (seen after a step of 20): S10 = 46.77,
             * S20 = 47.83 (the real-number model of the two steps; rounding
             * moves them by a few LSB). */
            assert_true(fabs(s10 - 46.77) < 0.05);
            assert_true(fabs(s20 - 47.83) < 0.05);
        } else {
            assert_true(s.pop[10].strength <= s0); /* a group of one pays nobody: unchanged */
            assert_true(s20 > 400.0);              /* the reward accumulates */
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_auction),        cmocka_unit_test(test_fuzzy_shares),
        cmocka_unit_test(test_tax_decay),          cmocka_unit_test(test_identity_match_set),
        cmocka_unit_test(test_identity_pay_none),  cmocka_unit_test(test_sole_classifier),
        cmocka_unit_test(test_saturation),         cmocka_unit_test(test_collision_and_null),
        cmocka_unit_test(test_periodic_ga),        cmocka_unit_test(test_no_progress),
        cmocka_unit_test(test_bucket_pays_the_previous_winner),
        cmocka_unit_test(test_bucket_identity),    cmocka_unit_test(test_bucket_delayed_credit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
