/* fz_engine.c: checking an engine's tables, and the whole evaluation. */
#include "fz.h"
#include "../fw_assert.h"
#include "fz_cog.h"
#include "fz_grid.h"

static fz_status_t fz_var_check(const fz_var_t *v)
{
    if (v->terms == NULL) {
        return FZ_ERR_NULL;
    }
    if (v->n_terms == 0u || v->n_terms > FZ_MAX_TERMS) {
        return FZ_ERR_CAPACITY;
    }
    if (v->min >= v->max) {
        return FZ_ERR_RANGE;
    }
    for (uint8_t i = 0; i < v->n_terms; i++) {
        const fz_term_t *t = &v->terms[i];
        if (!(t->a <= t->b && t->b <= t->c && t->c <= t->d)) {
            return FZ_ERR_TERM;
        }
    }
    return FZ_OK;
}

/* The first error among the n variables at v, in order. Inputs and outputs
 * share the loop (text, docs/firmware.md). */
static fz_status_t fz_vars_check(const fz_var_t *v, uint8_t n)
{
    for (uint8_t i = 0; i < n; i++) {
        fz_status_t s = fz_var_check(&v[i]);
        if (s != FZ_OK) {
            return s;
        }
    }
    return FZ_OK;
}

/* Whether each of a rule's n term indices at t names a term of its
 * variable (v[i]) or none: FZ_ANY in an antecedent and FZ_NONE in a
 * conclusion are the same byte, so inputs and outputs share the loop. */
_Static_assert(FZ_ANY == FZ_NONE, "one unused-term byte for rule_in and rule_out");
static int fz_terms_ok(const uint8_t *t, const fz_var_t *v, uint8_t n)
{
    for (uint8_t i = 0; i < n; i++) {
        if (t[i] != FZ_NONE && t[i] >= v[i].n_terms) {
            return 0;
        }
    }
    return 1;
}

fz_status_t fz_engine_check(const fz_engine_t *e)
{
    if (e == NULL || e->inputs == NULL || e->outputs == NULL) {
        return FZ_ERR_NULL;
    }
    if (e->n_inputs == 0u || e->n_inputs > FZ_MAX_INPUTS || e->n_outputs == 0u ||
        e->n_outputs > FZ_MAX_OUTPUTS || e->n_rules > FZ_MAX_RULES) {
        return FZ_ERR_CAPACITY;
    }
    if (e->n_rules > 0u && (e->rule_in == NULL || e->rule_out == NULL)) {
        return FZ_ERR_NULL;
    }
    fz_status_t s = fz_vars_check(e->inputs, e->n_inputs);
    if (s == FZ_OK) {
        s = fz_vars_check(e->outputs, e->n_outputs);
    }
    if (s != FZ_OK) {
        return s;
    }
    for (uint16_t r = 0; r < e->n_rules; r++) {
        const uint8_t *ri = &e->rule_in[(size_t)r * e->n_inputs];
        const uint8_t *ro = &e->rule_out[(size_t)r * e->n_outputs];
        if (!fz_terms_ok(ri, e->inputs, e->n_inputs) ||
            !fz_terms_ok(ro, e->outputs, e->n_outputs)) {
            return FZ_ERR_RULE;
        }
        if (e->rule_weight != NULL && e->rule_weight[r] < 0) {
            return FZ_ERR_WEIGHT;
        }
    }
    if ((e->chain_outputs >> e->n_outputs) != 0u) {
        return FZ_ERR_CHAIN;
    }
    for (uint8_t o = 0; o < e->n_outputs; o++) {
        if ((e->chain_outputs & (1u << o)) != 0u && !fz_var_is_chain(&e->outputs[o])) {
            return FZ_ERR_CHAIN;
        }
    }
    return fz_grid_check(e);
}

uint32_t fz_eval(const fz_engine_t *e, fz_work_t *w, const fx_q16_t *in, fx_q16_t *out)
{
    FW_REQUIRE(e != NULL && w != NULL && in != NULL && out != NULL);
    FW_REQUIRE(e->n_outputs <= FZ_MAX_OUTPUTS);
    uint32_t fired = 0;
    fz_fuzzify(e, w, in);
    fz_infer(e, w);
    for (uint8_t o = 0; o < e->n_outputs; o++) {
        if (fz_defuzzify(e, w, o, &out[o]) != 0) {
            fired |= 1u << o;
        }
    }
    return fired;
}

const char *fz_status_str(fz_status_t s)
{
    switch (s) {
    case FZ_OK: return "ok";
    case FZ_ERR_NULL: return "missing table";
    case FZ_ERR_CAPACITY: return "more inputs, outputs, terms or rules than the engine is built for";
    case FZ_ERR_RANGE: return "a variable's range is empty (min must be below max)";
    case FZ_ERR_TERM: return "a term's points are out of order (a <= b <= c <= d expected)";
    case FZ_ERR_RULE: return "a rule names a term that does not exist";
    case FZ_ERR_WEIGHT: return "a rule weight outside [0, 1]";
    case FZ_ERR_GRID: return "the rule grid does not match the rules";
    case FZ_ERR_CHAIN: return "an output marked as a chain of terms is not one";
    }
    return "unknown error";
}
