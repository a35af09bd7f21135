/* lcs_code.c: the binary encoding of rules, derived from an engine's shape. */
#include "lcs_int.h"

/* ceil(log2(n)) for n in 1..FZ_MAX_TERMS. */
static uint8_t lcs_width(uint8_t n)
{
    uint8_t w = 0;
    while (w < 8u && (1u << w) < (unsigned)n) {
        w++;
    }
    return w;
}

/* The code of n variables. Fails when a field set is too wide for its
 * container (bits_max). */
static lcs_status_t lcs_code_make(lcs_code_t *c, const fz_var_t *vars, uint8_t n,
                                  uint8_t bits_max)
{
    c->n_fields = n;
    c->n_bits = 0;
    for (uint8_t f = 0; f < FZ_MAX_INPUTS; f++) {
        c->n_terms[f] = 0;
        c->width[f] = 0;
        c->shift[f] = 0;
    }
    for (uint8_t f = 0; f < n; f++) {
        c->n_terms[f] = vars[f].n_terms;
        c->width[f] = lcs_width(vars[f].n_terms);
        c->n_bits = (uint8_t)(c->n_bits + c->width[f]);
    }
    if (c->n_bits > bits_max) {
        return LCS_ERR_SHAPE;
    }
    uint8_t shift = 0;
    for (uint8_t k = 0; k < n; k++) {
        uint8_t f = (uint8_t)(n - 1u - k);
        c->shift[f] = shift;
        shift = (uint8_t)(shift + c->width[f]);
    }
    return LCS_OK;
}

lcs_status_t lcs_code_shape(const fz_engine_t *shape, uint16_t *n_antecedents)
{
    if (shape == NULL || n_antecedents == NULL) {
        return LCS_ERR_NULL;
    }
    if (fz_engine_check(shape) != FZ_OK) {
        return LCS_ERR_SHAPE;
    }
    if (shape->n_inputs > FZ_MAX_INPUTS || shape->n_outputs > FZ_MAX_OUTPUTS) {
        return LCS_ERR_SHAPE;
    }
    uint32_t n = 1;
    for (uint8_t i = 0; i < shape->n_inputs; i++) {
        n *= shape->inputs[i].n_terms; /* <= 16 each: no overflow before the check */
        if (n > LCS_MAX_ANTECEDENTS) {
            return LCS_ERR_SHAPE;
        }
    }
    *n_antecedents = (uint16_t)n;
    return LCS_OK;
}

lcs_status_t lcs_code_init(lcs_t *s, const fz_engine_t *shape)
{
    uint16_t n = 0;
    lcs_status_t st = lcs_code_shape(shape, &n);
    if (st != LCS_OK) {
        return st;
    }
    st = lcs_code_make(&s->in, shape->inputs, shape->n_inputs, 32u);
    if (st != LCS_OK) {
        return st;
    }
    st = lcs_code_make(&s->out, shape->outputs, shape->n_outputs, 16u);
    if (st != LCS_OK) {
        return st;
    }
    s->n_ante = n;
    return LCS_OK;
}

uint32_t lcs_cond_encode(const lcs_t *s, const uint8_t *terms)
{
    uint32_t bits = 0;
    for (uint8_t f = 0; f < s->in.n_fields; f++) {
        bits = lcs_set_field(&s->in, bits, f, terms[f]);
    }
    return bits;
}

void lcs_cond_decode(const lcs_t *s, uint32_t cond, uint8_t *terms)
{
    for (uint8_t f = 0; f < s->in.n_fields; f++) {
        terms[f] = lcs_field(&s->in, cond, f);
    }
}

uint16_t lcs_msg_encode(const lcs_t *s, const uint8_t *terms)
{
    uint32_t bits = 0;
    for (uint8_t f = 0; f < s->out.n_fields; f++) {
        bits = lcs_set_field(&s->out, bits, f, terms[f]);
    }
    return (uint16_t)bits;
}

void lcs_msg_decode(const lcs_t *s, uint16_t msg, uint8_t *terms)
{
    for (uint8_t f = 0; f < s->out.n_fields; f++) {
        terms[f] = lcs_field(&s->out, msg, f);
    }
}

uint16_t lcs_cond_index(const lcs_t *s, uint32_t cond)
{
    uint32_t idx = 0;
    for (uint8_t f = 0; f < s->in.n_fields; f++) {
        idx = idx * s->in.n_terms[f] + lcs_field(&s->in, cond, f);
    }
    return (uint16_t)idx;
}

uint32_t lcs_cond_of_index(const lcs_t *s, uint16_t index)
{
    uint32_t bits = 0;
    uint32_t rest = index;
    for (uint8_t k = 0; k < s->in.n_fields; k++) {
        uint8_t f = (uint8_t)(s->in.n_fields - 1u - k);
        uint32_t n = s->in.n_terms[f];
        bits = lcs_set_field(&s->in, bits, f, (uint8_t)(rest % n));
        rest /= n;
    }
    return bits;
}

static int lcs_code_valid(const lcs_code_t *c, uint32_t bits)
{
    if (c->n_bits < 32u && (bits >> c->n_bits) != 0u) {
        return 0;
    }
    for (uint8_t f = 0; f < c->n_fields; f++) {
        if (lcs_field(c, bits, f) >= c->n_terms[f]) {
            return 0;
        }
    }
    return 1;
}

int lcs_cond_valid(const lcs_t *s, uint32_t cond)
{
    return lcs_code_valid(&s->in, cond);
}

int lcs_msg_valid(const lcs_t *s, uint16_t msg)
{
    return lcs_code_valid(&s->out, msg);
}

fx_q15_t lcs_cond_degree(const lcs_t *s, const fz_work_t *w, uint32_t cond)
{
    fx_q15_t d = FX_Q15_ONE;
    for (uint8_t f = 0; f < s->in.n_fields && d > 0; f++) {
        d = fx_q15_min(d, w->mu[f][lcs_field(&s->in, cond, f)]);
    }
    return d < 0 ? 0 : d;
}

void lcs_crisp_work(const lcs_t *s, uint32_t cond, fz_work_t *w)
{
    for (uint8_t i = 0; i < FZ_MAX_INPUTS; i++) {
        for (uint8_t t = 0; t < FZ_MAX_TERMS; t++) {
            w->mu[i][t] = 0;
        }
        w->nz[i] = 0;
    }
    for (uint8_t f = 0; f < s->in.n_fields; f++) {
        uint32_t t = lcs_field(&s->in, cond, f);
        w->mu[f][t] = FX_Q15_ONE;
        w->nz[f] = (uint16_t)(1u << t); /* as fz_fuzzify would leave it */
    }
}

int64_t lcs_total_strength(const lcs_t *s)
{
    int64_t t = 0;
    for (uint16_t i = 0; i < s->size; i++) {
        t += s->pop[i].strength;
    }
    return t;
}

const char *lcs_status_str(lcs_status_t s)
{
    switch (s) {
    case LCS_OK: return "ok";
    case LCS_ERR_NULL: return "a required pointer is missing";
    case LCS_ERR_SHAPE: return "the rule base's shape is not supported (at most 1024 antecedents)";
    case LCS_ERR_SEED: return "the seed rule base is invalid or has another shape";
    case LCS_ERR_PARAM: return "a parameter is outside its range";
    case LCS_ERR_CAPACITY: return "the population or a rule table is too small";
    case LCS_ERR_SEQUENCE: return "lcs_reinforce without an lcs_auction before it";
    case LCS_ERR_STATE: return "the population or the counters are inconsistent";
    }
    return "unknown error";
}
