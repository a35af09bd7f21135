/* lcs_credit.c: one step's credit: bids, reward, life tax, and the GA's
 * triggers. */
#include "lcs_int.h"

/* The winner of the group [i, end): the classifier flagged by the auction. */
static uint16_t lcs_group_winner(const lcs_t *s, uint16_t i, uint16_t end)
{
    for (uint16_t j = i; j < end; j++) {
        if ((s->pop[j].flags & LCS_F_WINNER) != 0u) {
            return j;
        }
    }
    return i; /* not reached after an auction */
}

/* Pay p from the winner w to the rest of its group [i, end): each receives
 * p / (m - 1), and the first p % (m - 1) of them in population order one
 * LSB more, so that what they receive is what w pays. A group of one has no
 * one to pay: nothing is paid. */
static void lcs_pay(lcs_t *s, uint16_t i, uint16_t end, uint16_t w, int64_t p, lcs_report_t *rep)
{
    uint16_t m = (uint16_t)(end - i);
    if (p <= 0) {
        return;
    }
    if (s->def.payment == LCS_PAY_NONE) {
        int64_t clip = 0;
        s->pop[w].strength = lcs_strength_add(s->pop[w].strength, -p, &clip);
        rep->paid += p;
        return;
    }
    if (m < 2u) {
        return;
    }
    int64_t clip = 0;
    s->pop[w].strength = lcs_strength_add(s->pop[w].strength, -p, &clip);
    rep->paid += p;
    int64_t share = p / (int64_t)(m - 1u);
    int64_t rem = p % (int64_t)(m - 1u);
    for (uint16_t j = i; j < end; j++) {
        if (j == w) {
            continue;
        }
        int64_t d = share + (rem > 0 ? 1 : 0);
        rem -= (rem > 0 ? 1 : 0);
        s->pop[j].strength = lcs_strength_add(s->pop[j].strength, d, &clip);
        rep->received += d - clip;
        rep->lost += clip;
    }
}

/* The bucket brigade: P paid by this step's winners goes, discounted, to the
 * previous step's (s->chain) in proportion to their firing degrees. */
static void lcs_pay_chain(lcs_t *s, int64_t p, lcs_report_t *rep)
{
    int64_t q = (p * (int64_t)s->def.discount) >> 16; /* 0 <= q <= p */
    int64_t wsum = 0;
    uint16_t first = LCS_MAX_CHAIN;
    for (uint16_t k = 0; k < s->chain.n; k++) {
        uint16_t j = s->chain.idx[k];
        if (j < s->size && s->pop[j].cond == s->chain.cond[k] && s->pop[j].msg == s->chain.msg[k]) {
            wsum += s->chain.mu[k];
            first = first == LCS_MAX_CHAIN ? k : first;
        } else {
            s->chain.mu[k] = 0; /* replaced by the GA: not paid */
        }
    }
    if (wsum > 0 && q > 0) {
        int64_t given = 0;
        for (uint16_t k = 0; k < s->chain.n; k++) {
            if (s->chain.mu[k] > 0) {
                int64_t d = q * s->chain.mu[k] / wsum;
                given += d;
                int64_t clip = 0;
                uint16_t j = s->chain.idx[k];
                s->pop[j].strength = lcs_strength_add(s->pop[j].strength, d, &clip);
                rep->received += d - clip;
                rep->lost += clip;
            }
        }
        int64_t rem = q - given; /* 0 <= rem < chain.n */
        if (rem > 0) {
            int64_t clip = 0;
            uint16_t j = s->chain.idx[first];
            s->pop[j].strength = lcs_strength_add(s->pop[j].strength, rem, &clip);
            rep->received += rem - clip;
            rep->lost += clip;
        }
        rep->lost += p - q;
    } else {
        rep->lost += p;
    }
}

static void lcs_credit_reward(lcs_t *s, uint16_t w, int64_t r, lcs_report_t *rep)
{
    int64_t clip = 0;
    s->pop[w].strength = lcs_strength_add(s->pop[w].strength, r, &clip);
    rep->rewards += r - clip;
    rep->reward_clipped += clip;
}

/* Bids and reward over the antecedents that fired in w. Not inlined: its
 * chain (next) in lcs_reinforce's frame lay under lcs_ga_run, the
 * classifier system's deepest path (500 bytes with it, docs/firmware.md). */
__attribute__((noinline)) static void lcs_credit_fired(lcs_t *s, const fz_work_t *w, fx_q16_t reward, lcs_report_t *rep)
{
    int64_t sum = 0;
    fx_q15_t top = 0;
    uint16_t n_fired = 0;
    for (uint16_t i = 0; i < s->size;) {
        uint16_t end = lcs_group_end(s, i);
        fx_q15_t mu = lcs_cond_degree(s, w, s->pop[i].cond);
        if (mu > 0) {
            sum += mu;
            n_fired++;
            top = fx_q15_max(top, mu);
        }
        i = end;
    }
    rep->n_fired = n_fired;
    if (sum <= 0) {
        rep->reward_dropped += reward;
        return;
    }
    int64_t given = 0;
    uint16_t top_winner = 0;
    uint8_t have_top = 0;
    int bucket = s->def.payment == LCS_PAY_BUCKET;
    int64_t bucket_paid = 0;
    lcs_chain_t next;
    next.n = 0;
    for (uint16_t i = 0; i < s->size;) {
        uint16_t end = lcs_group_end(s, i);
        fx_q15_t mu = lcs_cond_degree(s, w, s->pop[i].cond);
        if (mu > 0) {
            uint16_t win = lcs_group_winner(s, i, end);
            int64_t bid = lcs_bid(s, s->pop[win].strength);
            if (bucket) {
                int64_t p = bid * mu / sum, clip = 0;
                s->pop[win].strength = lcs_strength_add(s->pop[win].strength, -p, &clip);
                rep->paid += p; /* p <= bid <= S: no clipping */
                bucket_paid += p;
                if (next.n < LCS_MAX_CHAIN) {
                    next.idx[next.n] = win;
                    next.cond[next.n] = s->pop[win].cond;
                    next.msg[next.n] = s->pop[win].msg;
                    next.mu[next.n] = mu;
                    next.n++;
                }
            } else {
                lcs_pay(s, i, end, win, bid * mu / sum, rep);
            }
            int64_t r = (int64_t)reward * mu / sum;
            given += r;
            lcs_credit_reward(s, win, r, rep);
            if (have_top == 0u && mu == top) {
                top_winner = win;
                have_top = 1;
            }
        }
        i = end;
    }
    if (given != (int64_t)reward) {
        lcs_credit_reward(s, top_winner, (int64_t)reward - given, rep);
    }
    if (bucket) {
        lcs_pay_chain(s, bucket_paid, rep);
        s->chain = next;
    }
}

/* Flag the classifiers of the antecedents that fired in w: the GA's
 * parents with LCS_GA_FIRED (lcs_ga_run clears every flag). */
static void lcs_flag_fired(lcs_t *s, const fz_work_t *w)
{
    for (uint16_t i = 0; i < s->size;) {
        uint16_t end = lcs_group_end(s, i);
        uint8_t f = lcs_cond_degree(s, w, s->pop[i].cond) > 0 ? LCS_F_FIRED : 0u;
        for (uint16_t j = i; j < end; j++) {
            s->pop[j].flags = f;
        }
        i = end;
    }
}

void lcs_end_episode(lcs_t *s)
{
    if (s != NULL) {
        s->chain.n = 0;
    }
}

static void lcs_tax(lcs_t *s, lcs_report_t *rep)
{
    for (uint16_t i = 0; i < s->size; i++) {
        fx_q16_t t = lcs_rate_mul(s->pop[i].strength, s->def.life_tax);
        s->pop[i].strength -= t; /* 0 <= t <= strength */
        rep->taxes += t;
    }
}

/* The no-progress detector: 1 when the window has passed without the goal
 * distance falling progress_margin_m below its best (and re-arm it). */
static int lcs_no_progress(lcs_t *s, const lcs_feedback_t *fb)
{
    lcs_counters_t *r = &s->run;
    if (fb->have_goal == 0u) {
        return 0;
    }
    if (r->have_best == 0u ||
        fb->goal_dist_m < fx_q16_sub(r->best_goal_dist_m, s->def.progress_margin_m)) {
        r->best_goal_dist_m = fb->goal_dist_m;
        r->have_best = 1;
        r->since_progress = 0;
        return 0;
    }
    if (r->since_progress < UINT32_MAX) {
        r->since_progress++;
    }
    if (s->def.no_progress_steps == 0u || r->since_progress < s->def.no_progress_steps) {
        return 0;
    }
    r->since_progress = 0;
    r->best_goal_dist_m = fb->goal_dist_m;
    return 1;
}

lcs_status_t lcs_reinforce(lcs_t *s, const fz_work_t *w, const lcs_feedback_t *fb)
{
    if (s == NULL || s->pop == NULL || fb == NULL) {
        return LCS_ERR_NULL;
    }
    if (w != NULL && s->run.auction_valid == 0u) {
        return LCS_ERR_SEQUENCE;
    }
    lcs_report_t *rep = &s->last;
    *rep = (lcs_report_t){0};
    fx_q16_t reward = fb->collision != 0u ? 0 : fb->reward;
    if (w != NULL) {
        lcs_credit_fired(s, w, reward, rep);
    } else {
        rep->reward_dropped = reward;
    }
    if (w == NULL || fb->collision != 0u) {
        s->chain.n = 0; /* the end of a chain */
    }
    lcs_tax(s, rep);
    for (uint16_t i = 0; i < s->size; i++) {
        s->pop[i].flags = 0;
    }
    s->run.auction_valid = 0;
    if (s->run.steps < UINT32_MAX) {
        s->run.steps++;
    }
    if (s->run.since_ga < UINT32_MAX) {
        s->run.since_ga++;
    }
    int raised = lcs_no_progress(s, fb);
    if (fb->collision != 0u && s->def.ga_after_collision != 0u) {
        raised = 1;
    }
    int periodic = s->def.n_gen > 0u && s->run.since_ga >= s->def.n_gen;
    if (raised != 0 || periodic != 0) {
        if (s->def.ga_scope == LCS_GA_FIRED && w != NULL) {
            lcs_flag_fired(s, w);
        }
        return lcs_ga_run(s, raised, rep);
    }
    return LCS_OK;
}
