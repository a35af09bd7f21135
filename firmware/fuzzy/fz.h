/*
 * fz.h: a general Mamdani fuzzy inference engine in fixed point.
 *
 *   fuzzify    each input's terms are trapezoids (the paper's gamma, L and
 *              t functions are its special cases), giving degrees in Q0.15;
 *   infer      AND = min over the rule's antecedents, times the rule's weight;
 *   implicate  clipping (min) of the consequent term at that degree;
 *   aggregate  max over rules, per output term;
 *   defuzzify  centre of gravity of the aggregated set over the output's
 *              range, computed exactly for the piecewise-linear set (no
 *              sampling), or the output's default when no rule fires.
 *
 * Formats: crisp values and term break points are fx_q16_t (Q15.16, in the
 * variable's own unit); degrees and weights are fx_q15_t (Q0.15, ONE=32767).
 *
 * An engine is a set of const tables (fz_engine_t) that the caller owns:
 * the FCL compiler emits them as C, the FCL reader fills them at run time.
 * Evaluation writes only into a caller-owned fz_work_t; nothing is global.
 */
#ifndef FZ_H
#define FZ_H

#include <stddef.h>
#include <stdint.h>

#include "../fixed/fx.h"

/* Build-time capacities. */
#define FZ_MAX_INPUTS 8
#define FZ_MAX_OUTPUTS 4
#define FZ_MAX_TERMS 16
#define FZ_MAX_RULES 1024

/* In a rule's antecedent: this input is not tested ("any"). */
#define FZ_ANY ((uint8_t)0xFF)
/* In a rule's consequent: this output is not concluded. */
#define FZ_NONE ((uint8_t)0xFF)
/* In a rule grid: no rule has this antecedent. */
#define FZ_NO_RULE ((uint16_t)0xFFFF)

/* Term flags. */
#define FZ_OPEN_LEFT 0x01u  /* degree 1 for every x < b: an L (falling) shoulder */
#define FZ_OPEN_RIGHT 0x02u /* degree 1 for every x > c: a gamma (rising) shoulder */

/* A trapezoid a <= b <= c <= d: 0 below a, rising to 1 at b, 1 up to c,
 * falling to 0 at d. A triangle has b == c. The reciprocals are derived
 * data (fz_term_init fills them) so that fuzzification does not divide. */
typedef struct {
    fx_q16_t a, b, c, d;
    uint64_t rise_r; /* FX_Q15_ONE * 2^32 / (b - a), 0 when b == a */
    uint64_t fall_r; /* FX_Q15_ONE * 2^32 / (d - c), 0 when d == c */
    uint8_t flags;   /* FZ_OPEN_LEFT, FZ_OPEN_RIGHT */
} fz_term_t;

/* A linguistic variable: its range and terms. default_value is what an
 * output takes when no rule fires (unused for inputs). */
typedef struct {
    fx_q16_t min, max;
    fx_q16_t default_value;
    uint8_t n_terms;
    const fz_term_t *terms;
} fz_var_t;

/* An engine. Rules are rows of flat byte tables, so that a rule costs
 * n_inputs + n_outputs bytes (and 2 more with weights). */
typedef struct {
    uint8_t n_inputs;
    uint8_t n_outputs;
    uint16_t n_rules;
    const fz_var_t *inputs;        /* [n_inputs] */
    const fz_var_t *outputs;       /* [n_outputs] */
    const uint8_t *rule_in;        /* [n_rules][n_inputs]: term index or FZ_ANY */
    const uint8_t *rule_out;       /* [n_rules][n_outputs]: term index or FZ_NONE */
    const fx_q15_t *rule_weight;   /* [n_rules], or NULL: every weight is ONE */
    /* Optional derived data (fz_grid_build fills it; NULL: every rule is
     * scanned). When each input is tested by every rule or by none
     * (grid_inputs: bit i set for the tested ones) and no two rules share
     * an antecedent, rule_grid maps each combination of the tested inputs'
     * terms (mixed radix, the first tested input most significant) to its
     * rule or FZ_NO_RULE, and inference visits only the combinations whose
     * terms are all above zero: a few of a complete rule base's rules. */
    const uint16_t *rule_grid;
    uint8_t grid_inputs;
    /* Optional derived data (fz_chain_outputs fills it; 0: none): bit o
     * set when output o's terms form a chain (fz_defuzz_chain.c), so that
     * its centre of gravity takes closed forms instead of the sweep. */
    uint8_t chain_outputs;
} fz_engine_t;


/* Scratch and results of one evaluation, owned by the caller. After
 * fz_eval, mu holds each input's term degrees and act each output's term
 * activations, for callers that look inside (the classifier system does),
 * except that with a rule grid the inputs no rule tests are not fuzzified
 * (nz 0, mu left as it was). A caller that fills mu itself and then calls
 * fz_infer fills nz too. */
typedef struct {
    fx_q15_t mu[FZ_MAX_INPUTS][FZ_MAX_TERMS];
    uint16_t nz[FZ_MAX_INPUTS];        /* bit t: mu[i][t] > 0 (fz_fuzzify) */
    fx_q15_t act[FZ_MAX_OUTPUTS][FZ_MAX_TERMS];
    fx_q16_t corner[FZ_MAX_TERMS][4];  /* the defuzzifier's clipped-term corners */
    uint8_t order[FZ_MAX_TERMS * 4];   /* and their order along x */
} fz_work_t;

typedef enum {
    FZ_OK = 0,
    FZ_ERR_NULL,        /* a required pointer is NULL */
    FZ_ERR_CAPACITY,    /* more inputs, outputs, terms or rules than built for */
    FZ_ERR_RANGE,       /* a variable's min is not below its max */
    FZ_ERR_TERM,        /* a term's points are out of order */
    FZ_ERR_RULE,        /* a rule names a term that does not exist */
    FZ_ERR_WEIGHT,      /* a negative rule weight */
    FZ_ERR_GRID,        /* rule_grid does not match the rules (rebuild it) */
    FZ_ERR_CHAIN,       /* chain_outputs names an output whose terms are no chain */
} fz_status_t;

/* Fill a term and its reciprocals. Points must be ordered a <= b <= c <= d;
 * with FZ_OPEN_LEFT a is ignored (set to b), with FZ_OPEN_RIGHT d is (set to c). */
fz_status_t fz_term_init(fz_term_t *t, fx_q16_t a, fx_q16_t b, fx_q16_t c, fx_q16_t d,
                         uint8_t flags);

/* The degree of x in a term, Q0.15. */
fx_q15_t fz_term_degree(const fz_term_t *t, fx_q16_t x);

/* Check an engine's tables against the capacities and each other,
 * rule_grid included. */
fz_status_t fz_engine_check(const fz_engine_t *e);

/* The rule grid of e's rules into grid[cap] (see fz_engine_t): returns its
 * size and sets *inputs, or returns 0 when the rules do not form a grid
 * (then leave rule_grid NULL). e's rules must have passed fz_engine_check. */
uint32_t fz_grid_build(const fz_engine_t *e, uint16_t *grid, uint32_t cap, uint8_t *inputs);

/* The outputs of e whose terms form a chain: the value for chain_outputs. */
uint8_t fz_chain_outputs(const fz_engine_t *e);

/* Evaluate: in[n_inputs] -> out[n_outputs]. The engine must have passed
 * fz_engine_check. Returns a bit mask of the outputs that some rule
 * concluded (the others took their default). */
uint32_t fz_eval(const fz_engine_t *e, fz_work_t *w, const fx_q16_t *in, fx_q16_t *out);

/* The steps of fz_eval, for callers that drive their own rules. */
void fz_fuzzify(const fz_engine_t *e, fz_work_t *w, const fx_q16_t *in);
void fz_infer(const fz_engine_t *e, fz_work_t *w);
/* Centre of gravity of output o's aggregated set in w->act[o]; returns 0
 * and writes the default when the set is empty. */
int fz_defuzzify(const fz_engine_t *e, fz_work_t *w, uint8_t o, fx_q16_t *out);
/* 1 when this build can defuzzify every output of e: always, except in a
 * build with FZ_CHAIN_ONLY (the 8 KiB controller image), which takes only
 * outputs marked in chain_outputs (fz_defuzzify.c). */
int fz_defuzz_supported(const fz_engine_t *e);
/* 1 when this build can infer with e: always, except in a build with
 * FZ_GRID_ONLY (the 8 KiB controller image), which takes only engines with
 * a rule grid (fz_infer.c). */
int fz_infer_supported(const fz_engine_t *e);

const char *fz_status_str(fz_status_t s);

#endif /* FZ_H */
