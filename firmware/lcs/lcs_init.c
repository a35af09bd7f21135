/* lcs_init.c: parameters, the initial population (random or from a rule
 * base) and the consistency check of a restored run. */
#include "lcs_int.h"

lcs_def_t lcs_default_def(void)
{
    lcs_def_t d;
    d.per_antecedent = 3;
    d.seed_copies = 3;
    d.initial_strength = FX_Q16_INT(10);
    d.f_bid = LCS_RATE_RATIO(1, 10000);
    d.bid_noise = FX_Q16_RATIO(1, 2);
    d.life_tax = LCS_RATE_RATIO(3, 10000);
    d.payment = LCS_PAY_MATCH_SET;
    d.discount = FX_Q16_RATIO(9, 10);
    d.n_gen = 10;
    d.ga_offspring = 2;
    d.p_crossover = FX_Q16_RATIO(1, 2);
    d.p_mutation = FX_Q16_RATIO(1, 10);
    d.p_mutation_raised = FX_Q16_RATIO(3, 10);
    d.replace = LCS_REPLACE_NICHE;
    d.ga_scope = LCS_GA_ALL;
    d.ga_after_collision = 1;
    d.no_progress_steps = 300;
    d.progress_margin_m = FX_Q16_RATIO(5, 100);
    d.seed = 1;
    return d;
}

static int lcs_is_prob(fx_q16_t p)
{
    return p >= 0 && p <= FX_Q16_ONE;
}

static lcs_status_t lcs_def_check(const lcs_def_t *d)
{
    if (d->per_antecedent == 0u) {
        return LCS_ERR_PARAM;
    }
    if (d->initial_strength <= 0 || d->initial_strength > LCS_STRENGTH_MAX) {
        return LCS_ERR_PARAM;
    }
    if (d->f_bid == 0u || d->f_bid > LCS_RATE_ONE || d->bid_noise < 0 ||
        d->bid_noise > LCS_SIGMA_MAX || d->life_tax >= LCS_RATE_ONE) {
        return LCS_ERR_PARAM;
    }
    if ((d->payment != LCS_PAY_MATCH_SET && d->payment != LCS_PAY_NONE &&
         d->payment != LCS_PAY_BUCKET) ||
        !lcs_is_prob(d->discount) ||
        (d->replace != LCS_REPLACE_NICHE && d->replace != LCS_REPLACE_GLOBAL) ||
        (d->ga_scope != LCS_GA_ALL && d->ga_scope != LCS_GA_FIRED)) {
        return LCS_ERR_PARAM;
    }
    if (d->ga_offspring == 0u || d->ga_offspring > LCS_MAX_OFFSPRING ||
        !lcs_is_prob(d->p_crossover) || !lcs_is_prob(d->p_mutation) ||
        !lcs_is_prob(d->p_mutation_raised) || d->progress_margin_m < 0) {
        return LCS_ERR_PARAM;
    }
    return LCS_OK;
}

/* Whether seed has the shape's variables' counts. */
static int lcs_same_shape(const fz_engine_t *a, const fz_engine_t *b)
{
    if (a->n_inputs != b->n_inputs || a->n_outputs != b->n_outputs) {
        return 0;
    }
    for (uint8_t i = 0; i < a->n_inputs; i++) {
        if (a->inputs[i].n_terms != b->inputs[i].n_terms) {
            return 0;
        }
    }
    for (uint8_t o = 0; o < a->n_outputs; o++) {
        if (a->outputs[o].n_terms != b->outputs[o].n_terms) {
            return 0;
        }
    }
    return 1;
}

/* The consequent term of output o for the antecedent terms[] in the seed
 * rule base: the most specific rule (fewest FZ_ANY) that covers it and
 * concludes o, the first of equals; rules of weight 0 never fire and do
 * not count. FZ_NONE when no rule does. */
static uint8_t lcs_seed_term(const fz_engine_t *e, const uint8_t *terms, uint8_t o)
{
    uint8_t best = FZ_NONE;
    int best_spec = -1;
    for (uint16_t r = 0; r < e->n_rules; r++) {
        if (e->rule_weight != NULL && e->rule_weight[r] <= 0) {
            continue;
        }
        const uint8_t *ri = &e->rule_in[(uint32_t)r * e->n_inputs];
        uint8_t t = e->rule_out[(uint32_t)r * e->n_outputs + o];
        if (t == FZ_NONE) {
            continue;
        }
        int spec = 0;
        int covers = 1;
        for (uint8_t i = 0; i < e->n_inputs && covers != 0; i++) {
            if (ri[i] == FZ_ANY) {
                continue;
            }
            spec++;
            if (ri[i] != terms[i]) {
                covers = 0;
            }
        }
        if (covers != 0 && spec > best_spec) {
            best_spec = spec;
            best = t;
        }
    }
    return best;
}

/* A random message. */
static uint16_t lcs_random_msg(lcs_t *s)
{
    uint8_t t[FZ_MAX_OUTPUTS];
    for (uint8_t o = 0; o < s->out.n_fields; o++) {
        t[o] = (uint8_t)lcs_rng_below(&s->rng, s->out.n_terms[o]);
    }
    return lcs_msg_encode(s, t);
}

lcs_status_t lcs_init(lcs_t *s, const lcs_def_t *def, const fz_engine_t *shape,
                      const fz_engine_t *seed, lcs_classifier_t *pop, uint16_t cap)
{
    if (s == NULL || def == NULL || shape == NULL || pop == NULL) {
        return LCS_ERR_NULL;
    }
    lcs_status_t st = lcs_def_check(def);
    if (st != LCS_OK) {
        return st;
    }
    st = lcs_code_init(s, shape);
    if (st != LCS_OK) {
        return st;
    }
    if (seed != NULL && (fz_engine_check(seed) != FZ_OK || lcs_same_shape(shape, seed) == 0)) {
        return LCS_ERR_SEED;
    }
    uint32_t size = (uint32_t)s->n_ante * def->per_antecedent;
    if (size > cap) {
        return LCS_ERR_CAPACITY;
    }
    s->def = *def;
    s->shape = shape;
    s->size = (uint16_t)size;
    s->pop = pop;
    lcs_rng_seed(&s->rng, def->seed);
    s->run.steps = 0;
    s->run.since_ga = 0;
    s->run.since_progress = 0;
    s->run.best_goal_dist_m = 0;
    s->run.have_best = 0;
    s->run.auction_valid = 0;
    s->run.ga_runs = 0;
    s->last = (lcs_report_t){0};
    s->chain.n = 0;

    uint16_t k = def->per_antecedent;
    for (uint16_t a = 0; a < s->n_ante; a++) {
        uint32_t cond = lcs_cond_of_index(s, a);
        uint8_t seeded[FZ_MAX_OUTPUTS];
        uint8_t n_seeded = 0;
        if (seed != NULL) {
            uint8_t terms[FZ_MAX_INPUTS];
            lcs_cond_decode(s, cond, terms);
            for (uint8_t o = 0; o < s->out.n_fields; o++) {
                seeded[o] = lcs_seed_term(seed, terms, o);
                n_seeded = (uint8_t)(n_seeded + (seeded[o] != FZ_NONE ? 1u : 0u));
            }
        }
        for (uint16_t j = 0; j < k; j++) {
            lcs_classifier_t *c = &pop[(uint32_t)a * k + j];
            c->cond = cond;
            c->msg = lcs_random_msg(s);
            c->flags = 0;
            c->reserved = 0;
            c->strength = def->initial_strength;
            if (n_seeded > 0u && j < def->seed_copies) { /* at most k of them */
                for (uint8_t o = 0; o < s->out.n_fields; o++) {
                    if (seeded[o] != FZ_NONE) {
                        c->msg = (uint16_t)lcs_set_field(&s->out, c->msg, o, seeded[o]);
                    }
                }
            }
        }
    }
    return LCS_OK;
}

lcs_status_t lcs_check(const lcs_t *s)
{
    if (s == NULL || s->pop == NULL || s->shape == NULL) {
        return LCS_ERR_NULL;
    }
    if (lcs_def_check(&s->def) != LCS_OK || s->size == 0u ||
        s->size != (uint32_t)s->n_ante * s->def.per_antecedent) {
        return LCS_ERR_STATE;
    }
    if (s->run.auction_valid != 0u || s->run.have_best > 1u || s->chain.n > LCS_MAX_CHAIN) {
        return LCS_ERR_STATE;
    }
    uint16_t group = 0;
    for (uint16_t i = 0; i < s->size; i++) {
        const lcs_classifier_t *c = &s->pop[i];
        if (lcs_cond_valid(s, c->cond) == 0 || lcs_msg_valid(s, c->msg) == 0 || c->flags != 0u ||
            c->reserved != 0u || c->strength < 0 || c->strength > LCS_STRENGTH_MAX) {
            return LCS_ERR_STATE;
        }
        if (i > 0u && c->cond == s->pop[i - 1u].cond) {
            continue;
        }
        /* The first of a group: it must be the next antecedent in order, so
         * that every antecedent has a group. */
        if (group >= s->n_ante || c->cond != lcs_cond_of_index(s, group)) {
            return LCS_ERR_STATE;
        }
        group++;
    }
    return group == s->n_ante ? LCS_OK : LCS_ERR_STATE;
}
