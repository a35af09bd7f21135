/* lcs_ga.c: the genetic algorithm: roulette selection, crossover and
 * mutation on the term indices, and replacement of the weakest classifiers
 * that keeps every antecedent covered. */
#include "lcs_int.h"

/* Whether pop[i] is a candidate parent: with mask, only the flagged. */
static int lcs_parent_ok(const lcs_t *s, uint16_t i, uint8_t mask)
{
    return mask == 0u || (s->pop[i].flags & mask) != 0u;
}

/* The k-th candidate parent (k < their count). */
static uint16_t lcs_nth_parent(const lcs_t *s, uint8_t mask, uint32_t k)
{
    for (uint16_t i = 0; i < s->size; i++) {
        if (lcs_parent_ok(s, i, mask) != 0) {
            if (k == 0u) {
                return i;
            }
            k--;
        }
    }
    return (uint16_t)(s->size - 1u); /* not reached: k < the count */
}

uint16_t lcs_roulette(lcs_t *s)
{
    uint8_t mask = 0;
    if (s->def.ga_scope == LCS_GA_FIRED) {
        for (uint16_t i = 0; i < s->size && mask == 0u; i++) {
            mask = (uint8_t)(s->pop[i].flags & LCS_F_FIRED);
        }
    }
    int64_t total = 0;
    uint32_t n = 0;
    for (uint16_t i = 0; i < s->size; i++) {
        if (lcs_parent_ok(s, i, mask) != 0) {
            total += s->pop[i].strength;
            n++;
        }
    }
    if (total <= 0) {
        return lcs_nth_parent(s, mask, lcs_rng_below(&s->rng, n));
    }
    uint64_t hi = lcs_rng_next(&s->rng);
    uint64_t lo = lcs_rng_next(&s->rng);
    int64_t r = (int64_t)(((hi << 32) | lo) % (uint64_t)total);
    int64_t acc = 0;
    uint16_t last = 0;
    for (uint16_t i = 0; i < s->size; i++) {
        if (lcs_parent_ok(s, i, mask) != 0) {
            acc += s->pop[i].strength;
            last = i;
            if (r < acc) {
                return i;
            }
        }
    }
    return last; /* not reached: r < total */
}

/* Gene g of a classifier: the antecedent's fields, then the message's. */
static uint8_t lcs_gene(const lcs_t *s, const lcs_classifier_t *c, uint8_t g)
{
    if (g < s->in.n_fields) {
        return lcs_field(&s->in, c->cond, g);
    }
    return lcs_field(&s->out, c->msg, (uint8_t)(g - s->in.n_fields));
}

static void lcs_set_gene(const lcs_t *s, lcs_classifier_t *c, uint8_t g, uint8_t v)
{
    if (g < s->in.n_fields) {
        c->cond = lcs_set_field(&s->in, c->cond, g, v);
    } else {
        c->msg = (uint16_t)lcs_set_field(&s->out, c->msg, (uint8_t)(g - s->in.n_fields), v);
    }
}

static uint8_t lcs_gene_terms(const lcs_t *s, uint8_t g)
{
    if (g < s->in.n_fields) {
        return s->in.n_terms[g];
    }
    return s->out.n_terms[g - s->in.n_fields];
}

int lcs_crossover(lcs_t *s, const lcs_classifier_t *a, const lcs_classifier_t *b,
                  lcs_classifier_t *c1, lcs_classifier_t *c2)
{
    uint8_t n = (uint8_t)(s->in.n_fields + s->out.n_fields);
    *c1 = *a;
    *c2 = *b;
    c1->flags = 0;
    c2->flags = 0;
    c1->strength = 0;
    c2->strength = 0;
    uint8_t first = s->def.ga_scope == LCS_GA_FIRED ? s->in.n_fields : 0u;
    if (lcs_rng_chance(&s->rng, s->def.p_crossover) == 0 || (uint8_t)(n - first) < 2u) {
        return 0;
    }
    uint8_t cut = (uint8_t)(first + 1u + lcs_rng_below(&s->rng, (uint32_t)(n - first) - 1u));
    for (uint8_t g = cut; g < n; g++) {
        uint8_t va = lcs_gene(s, a, g);
        uint8_t vb = lcs_gene(s, b, g);
        lcs_set_gene(s, c1, g, vb);
        lcs_set_gene(s, c2, g, va);
    }
    return 1;
}

uint16_t lcs_mutate(lcs_t *s, lcs_classifier_t *c, fx_q16_t p)
{
    uint8_t n = (uint8_t)(s->in.n_fields + s->out.n_fields);
    uint16_t changed = 0;
    for (uint8_t g = 0; g < n; g++) {
        uint8_t k = lcs_gene_terms(s, g);
        if (k < 2u || lcs_rng_chance(&s->rng, p) == 0) {
            continue;
        }
        uint32_t v = lcs_gene(s, c, g);
        v = (v + 1u + lcs_rng_below(&s->rng, (uint32_t)k - 1u)) % k;
        lcs_set_gene(s, c, g, (uint8_t)v);
        changed++;
    }
    return changed;
}

/* Whether pop[i] may be replaced by an offspring with antecedent cond.
 * LCS_REPLACE_NICHE: it has the offspring's antecedent. LCS_REPLACE_GLOBAL:
 * it has, or its antecedent keeps another classifier (the group's
 * neighbours tell, the population being sorted). */
static int lcs_replaceable(const lcs_t *s, uint16_t i, uint32_t cond, int with_new)
{
    const lcs_classifier_t *c = &s->pop[i];
    if (with_new == 0 && (c->flags & LCS_F_NEW) != 0u) {
        return 0;
    }
    if (c->cond == cond) {
        return 1;
    }
    if (s->def.replace == LCS_REPLACE_NICHE) {
        return 0;
    }
    if (i > 0u && s->pop[i - 1u].cond == c->cond) {
        return 1;
    }
    return (i + 1u < s->size && s->pop[i + 1u].cond == c->cond) ? 1 : 0;
}

/* The weakest replaceable classifier, ties broken uniformly at random
 * (reservoir sampling); the offspring of this run are spared unless there is
 * nothing else. Returns size when none (impossible while every antecedent
 * is covered: the offspring's own antecedent always has a classifier). */
static uint16_t lcs_victim(lcs_t *s, uint32_t cond)
{
    for (int with_new = 0; with_new < 2; with_new++) {
        uint16_t v = s->size;
        uint16_t ties = 0;
        for (uint16_t i = 0; i < s->size; i++) {
            if (lcs_replaceable(s, i, cond, with_new) == 0) {
                continue;
            }
            if (v == s->size || s->pop[i].strength < s->pop[v].strength) {
                v = i;
                ties = 1;
            } else if (s->pop[i].strength == s->pop[v].strength) {
                ties++;
                if (lcs_rng_below(&s->rng, ties) == 0u) {
                    v = i;
                }
            }
        }
        if (v < s->size) {
            return v;
        }
    }
    return s->size;
}

/* The mean strength of the classifiers with antecedent cond (rounded
 * down): an offspring's strength. */
static fx_q16_t lcs_niche_mean(const lcs_t *s, uint32_t cond)
{
    int64_t sum = 0;
    int64_t n = 0;
    for (uint16_t i = 0; i < s->size; i++) {
        if (s->pop[i].cond == cond) {
            sum += s->pop[i].strength;
            n++;
        }
    }
    return n > 0 ? (fx_q16_t)(sum / n) : s->def.initial_strength;
}

/* Replace the victim by child, keeping the population sorted: the child
 * goes after the last classifier of its antecedent. */
static lcs_status_t lcs_insert(lcs_t *s, const lcs_classifier_t *child, lcs_report_t *rep)
{
    uint16_t v = lcs_victim(s, child->cond);
    if (v >= s->size) {
        return LCS_ERR_STATE;
    }
    fx_q16_t strength = lcs_niche_mean(s, child->cond);
    rep->ga_delta += (int64_t)strength - (int64_t)s->pop[v].strength;
    /* A child that takes a fired classifier's place in its own niche is of
     * that niche's match set: the run's later parents may still come from
     * it when its first classifiers have all been replaced. */
    uint8_t fired = (uint8_t)(s->pop[v].cond == child->cond ? s->pop[v].flags & LCS_F_FIRED : 0u);
    uint16_t last = (uint16_t)(s->size - 1u);
    for (uint16_t j = v; j < last; j++) {
        s->pop[j] = s->pop[j + 1u];
    }
    uint16_t p = 0;
    while (p < last && s->pop[p].cond <= child->cond) {
        p++;
    }
    for (uint16_t j = last; j > p; j--) {
        s->pop[j] = s->pop[j - 1u];
    }
    s->pop[p] = *child;
    s->pop[p].strength = strength;
    s->pop[p].flags = (uint8_t)(LCS_F_NEW | fired);
    return LCS_OK;
}

lcs_status_t lcs_ga_run(lcs_t *s, int raised, lcs_report_t *rep)
{
    fx_q16_t p_mut = raised != 0 ? s->def.p_mutation_raised : s->def.p_mutation;
    uint16_t n = s->def.ga_offspring;
    uint16_t made = 0;
    uint8_t n_genes = (uint8_t)(s->in.n_fields + s->out.n_fields);
    uint8_t mutable_genes = 0;
    for (uint8_t g = 0; g < n_genes; g++) {
        mutable_genes = (uint8_t)(mutable_genes + (lcs_gene_terms(s, g) >= 2u ? 1u : 0u));
    }
    lcs_status_t st = LCS_OK;
    for (uint16_t pair = 0; pair < LCS_MAX_OFFSPRING && made < n && st == LCS_OK; pair++) {
        lcs_classifier_t pa = s->pop[lcs_roulette(s)];
        lcs_classifier_t pb = s->pop[lcs_roulette(s)];
        lcs_classifier_t child[2];
        int crossed = lcs_crossover(s, &pa, &pb, &child[0], &child[1]);
        rep->ga_pairs++;
        rep->ga_crossed = (uint16_t)(rep->ga_crossed + (crossed != 0 ? 1u : 0u));
        for (uint8_t c = 0; c < 2u && made < n && st == LCS_OK; c++) {
            rep->ga_genes = (uint16_t)(rep->ga_genes + mutable_genes);
            rep->ga_mutated = (uint16_t)(rep->ga_mutated + lcs_mutate(s, &child[c], p_mut));
            st = lcs_insert(s, &child[c], rep);
            made++;
        }
    }
    for (uint16_t i = 0; i < s->size; i++) {
        s->pop[i].flags = 0;
    }
    s->run.auction_valid = 0;
    s->run.since_ga = 0;
    if (s->run.ga_runs < UINT32_MAX) {
        s->run.ga_runs++;
    }
    rep->ga = raised != 0 ? 2u : 1u;
    return st;
}

lcs_status_t lcs_ga(lcs_t *s, int raised)
{
    if (s == NULL || s->pop == NULL) {
        return LCS_ERR_NULL;
    }
    s->last = (lcs_report_t){0};
    return lcs_ga_run(s, raised, &s->last);
}
