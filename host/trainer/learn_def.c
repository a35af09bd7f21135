/* learn_def.c: the bases' names, a learning run's default settings and the
 * TD learner's (learn_def.h). Apart from learn.c, which runs episodes in the
 * simulator, so that what reads settings (learn_pop.c, its fuzz target)
 * needs no simulator. */
#include <math.h>
#include <string.h>

#include "host/trainer/learn_def.h"

static const char *const base_names[NAV_N_BASES] = {"BG", "BL", "BR"};

const char *learn_base_name(nav_base_t b)
{
    return (unsigned)b < NAV_N_BASES ? base_names[b] : "?";
}

int learn_base_of(const char *name)
{
    for (int k = 0; k < NAV_N_BASES; k++) {
        if (strcmp(name, base_names[k]) == 0) {
            return k;
        }
    }
    return -1;
}

learn_def_t learn_default_def(nav_base_t base)
{
    learn_def_t d;
    memset(&d, 0, sizeof d);
    d.base = base;
    d.lcs = lcs_default_def();
    /* The paper's GA breeds from the whole population; from the step's
     * match sets it learns better and steadier (docs/trainer.md, "Why the
     * paper's learner stalls"). */
    d.lcs.ga_scope = LCS_GA_FIRED;
    d.episodes = 3000u;
    d.time_limit = base == NAV_BG ? 120.0 : 90.0;
    d.control_dt = 0.1;
    d.jitter_m = 0.5;
    d.jitter_deg = base == NAV_BG ? 90.0 : 20.0;
    d.shaping = LEARN_SHAPING_VMG;
    d.danger_m = FX_Q16_RATIO(8, 10);
    d.reward = lcs_reward_default_def();
    d.check_every = base == NAV_BG ? 100u : 50u;
    d.check_episodes = 10;
    d.keep_best = 1;
    d.scratch = 1;
    return d;
}

const char *learn_check_name(learn_check_t c)
{
    return c == LEARN_CHECK_SUITE ? "suite" : c == LEARN_CHECK_VAL ? "val" : "train";
}

uint64_t learn_hash(const void *data, size_t n)
{
    const unsigned char *p = data;
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

fx_q16_t learn_unit_reward(const learn_def_t *d)
{
    return d->base == NAV_BG ? d->reward.goal_reward : d->reward.wall_reward;
}

fx_q16_t learn_td_strength(const learn_def_t *d)
{
    fx_q16_t unit = learn_unit_reward(d);
    double f = (double)d->lcs.f_bid / LCS_RATE_ONE;
    double keep = 1.0 - (double)d->lcs.discount / 65536.0;
    keep = keep > 0.01 ? keep : 0.01;
    double s0 = (double)unit / 65536.0 / ((f > 1e-6 ? f : 1e-6) * keep);
    double max = (double)LCS_STRENGTH_MAX / 65536.0;
    s0 = ceil(s0 * 16.0 * (1.0 - 1e-6)) / 16.0; /* up to a sixteenth (f_bid and the discount are rounded) */
    s0 = s0 > max ? max : s0 < 1.0 / 16 ? 1.0 / 16 : s0;
    return (fx_q16_t)(s0 * 65536.0 + 0.5);
}

void learn_def_td(learn_def_t *d)
{
    d->lcs.payment = LCS_PAY_BUCKET;
    d->lcs.f_bid = (lcs_rate_t)(LEARN_TD_F_BID * LCS_RATE_ONE + 0.5);
    d->lcs.life_tax = 0;
    d->lcs.per_antecedent = LEARN_K_MESSAGES;
    d->lcs.initial_strength = learn_td_strength(d);
    d->lcs.n_gen = 0;
    d->lcs.no_progress_steps = 0;
    d->lcs.ga_after_collision = 1;
    d->episodes = d->base == NAV_BG ? 4000u : 5000u;
}

uint32_t learn_shape_messages(const fz_engine_t *e)
{
    uint32_t n = 1;
    for (uint8_t o = 0; o < e->n_outputs; o++) {
        n *= e->outputs[o].n_terms;
    }
    return n;
}
