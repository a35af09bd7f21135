/* lcs_table.c: the rule tables: the learned rule base (strongest classifier
 * per antecedent) and the auction winners that drive the robot. */
#include "lcs_int.h"

/* Write the message of pop[i] as rule number row. */
static void lcs_table_put(const lcs_t *s, lcs_table_t *t, uint16_t row, uint16_t i)
{
    uint8_t *ro = &t->rule_out[(uint32_t)row * s->out.n_fields];
    for (uint8_t o = 0; o < s->out.n_fields; o++) {
        ro[o] = lcs_field(&s->out, s->pop[i].msg, o);
    }
}

static lcs_status_t lcs_table_ready(const lcs_t *s, const lcs_table_t *t)
{
    if (s == NULL || t == NULL || s->pop == NULL || t->rule_in == NULL || t->rule_out == NULL) {
        return LCS_ERR_NULL;
    }
    if (t->cap_rules < s->n_ante) {
        return LCS_ERR_CAPACITY;
    }
    return LCS_OK;
}

lcs_status_t lcs_extract(const lcs_t *s, lcs_table_t *t)
{
    lcs_status_t st = lcs_table_ready(s, t);
    if (st != LCS_OK) {
        return st;
    }
    uint16_t row = 0;
    for (uint16_t i = 0; i < s->size && row < s->n_ante;) {
        uint16_t end = lcs_group_end(s, i);
        uint16_t best = i;
        for (uint16_t j = (uint16_t)(i + 1u); j < end; j++) {
            if (s->pop[j].strength > s->pop[best].strength) {
                best = j;
            }
        }
        lcs_table_put(s, t, row, best);
        row++;
        i = end;
    }
    return row == s->n_ante ? LCS_OK : LCS_ERR_STATE;
}

lcs_status_t lcs_table_init(const lcs_t *s, lcs_table_t *t, uint8_t *rule_in, uint8_t *rule_out,
                            uint16_t cap_rules)
{
    if (t == NULL) {
        return LCS_ERR_NULL;
    }
    t->rule_in = rule_in;
    t->rule_out = rule_out;
    t->cap_rules = cap_rules;
    lcs_status_t st = lcs_table_ready(s, t);
    if (st != LCS_OK) {
        return st;
    }
    for (uint16_t a = 0; a < s->n_ante; a++) {
        lcs_cond_decode(s, lcs_cond_of_index(s, a), &rule_in[(uint32_t)a * s->in.n_fields]);
    }
    st = lcs_extract(s, t);
    if (st != LCS_OK) {
        return st;
    }
    t->engine.n_inputs = s->shape->n_inputs;
    t->engine.n_outputs = s->shape->n_outputs;
    t->engine.n_rules = s->n_ante;
    t->engine.inputs = s->shape->inputs;
    t->engine.outputs = s->shape->outputs;
    t->engine.rule_in = rule_in;
    t->engine.rule_out = rule_out;
    t->engine.rule_weight = NULL;
    t->engine.rule_grid = NULL; /* the rules are scanned */
    t->engine.grid_inputs = 0;
    t->engine.chain_outputs = s->shape->chain_outputs; /* the shape's outputs */
    return LCS_OK;
}

lcs_status_t lcs_auction(lcs_t *s, lcs_table_t *t)
{
    lcs_status_t st = lcs_table_ready(s, t);
    if (st != LCS_OK) {
        return st;
    }
    uint16_t row = 0;
    for (uint16_t i = 0; i < s->size && row < s->n_ante;) {
        uint16_t end = lcs_group_end(s, i);
        uint16_t best = i;
        int64_t best_bid = 0;
        for (uint16_t j = i; j < end; j++) {
            /* The bid over f_bid: S + bid_noise * z. */
            int64_t b = s->pop[j].strength;
            if (s->def.bid_noise > 0) {
                b += fx_q16_mul(s->def.bid_noise, lcs_rng_gauss(&s->rng));
            }
            s->pop[j].flags = (uint8_t)(s->pop[j].flags & ~LCS_F_WINNER);
            if (j == i || b > best_bid) {
                best = j;
                best_bid = b;
            }
        }
        s->pop[best].flags = (uint8_t)(s->pop[best].flags | LCS_F_WINNER);
        lcs_table_put(s, t, row, best);
        row++;
        i = end;
    }
    if (row != s->n_ante) {
        return LCS_ERR_STATE;
    }
    s->run.auction_valid = 1;
    return LCS_OK;
}
