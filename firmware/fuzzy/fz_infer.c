/*
 * fz_infer.c: inference. Each rule fires at the min of its antecedents'
 * degrees (times its weight); each output term takes the max of the rules
 * concluding it (implication by clipping is the defuzzifier's part).
 *
 * With a rule grid (fz_grid.c), only the combinations of terms above zero
 * are visited: a complete rule base has one rule per combination and any
 * input has one or two neighbouring terms above zero, so of a 4-input
 * base's 81 rules at most 16, typically 2 or 3, are looked at. Without one,
 * every rule is tested. The activations are the same maxima either way,
 * so the results are bit for bit the same.
 *
 * Built with FZ_GRID_ONLY (the controller images of make firmware, with
 * FZ_CHAIN_ONLY: docs/firmware.md, "The images") the scan is left out:
 * fz_infer_supported refuses an engine without a grid, which nav_init
 * reports as NAV_ERR_GRID.
 */
#include "fz.h"
#include "../fw_assert.h"
#include "fz_grid.h"

/* Rule r fires at `fire` (> 0): weight it and raise its conclusions. */
static inline void fz_conclude(const fz_engine_t *e, fz_work_t *w, uint32_t r, fx_q15_t fire)
{
    if (e->rule_weight != NULL) {
        fire = fx_q15_mul(fire, e->rule_weight[r]);
    }
    const uint8_t *ro = &e->rule_out[(size_t)r * e->n_outputs];
    for (uint32_t o = 0; o < e->n_outputs; o++) {
        uint8_t t = ro[o];
        FW_REQUIRE(t == FZ_NONE || t < e->outputs[o].n_terms);
        if (t != FZ_NONE && fire > w->act[o][t]) {
            w->act[o][t] = fire;
        }
    }
}

#if !defined(FZ_GRID_ONLY)
static void fz_infer_scan(const fz_engine_t *e, fz_work_t *w)
{
    const uint32_t n_in = e->n_inputs;
    const uint8_t *ri = e->rule_in;
    for (uint32_t r = 0; r < e->n_rules; r++, ri += n_in) {
        /* AND = min; an input left out (FZ_ANY) does not take part; a
         * zero ends the rule early, as it does for most rules. */
        fx_q15_t fire = FX_Q15_ONE;
        for (uint32_t i = 0; i < n_in && fire > 0; i++) {
            uint8_t t = ri[i];
            FW_REQUIRE(t == FZ_ANY || t < e->inputs[i].n_terms);
            if (t != FZ_ANY) {
                fx_q15_t d = w->mu[i][t];
                fire = d < fire ? d : fire;
            }
        }
        if (fire > 0) {
            fz_conclude(e, w, r, fire);
        }
    }
}
#endif

static void fz_infer_grid(const fz_engine_t *e, fz_work_t *w)
{
    /* Per tested input j (the last input first): its degrees, its stride
     * in the grid, its terms above zero (fz_fuzzify's w->nz) and the
     * odometer's wheel, whose lowest bit is the current term. */
    const fx_q15_t *mu[FZ_MAX_INPUTS];
    uint32_t stride_of[FZ_MAX_INPUTS]; /* per input, fz_grid.c's layout */
    uint32_t stride[FZ_MAX_INPUTS];
    uint16_t mask[FZ_MAX_INPUTS];
    uint16_t wheel[FZ_MAX_INPUTS];
    uint32_t n = 0;
    /* fz_engine_check has checked the grid, so it fits FZ_MAX_RULES. */
    uint32_t size = fz_grid_strides(e, e->grid_inputs, FZ_MAX_RULES, stride_of);
    for (uint32_t k = e->n_inputs; k > 0u; k--) {
        uint32_t i = k - 1u;
        if ((e->grid_inputs & (1u << i)) == 0u) {
            continue;
        }
        if (w->nz[i] == 0u) {
            return; /* no rule fires */
        }
        mu[n] = w->mu[i];
        stride[n] = stride_of[i];
        mask[n] = w->nz[i];
        wheel[n] = w->nz[i];
        n++;
    }
    /* At most one visit per cell of the grid. */
    for (uint32_t visit = 0; visit < size; visit++) {
        uint32_t cell = 0;
        fx_q15_t fire = FX_Q15_ONE;
        for (uint32_t j = 0; j < n; j++) {
            uint32_t t = (uint32_t)__builtin_ctz(wheel[j]);
            fire = mu[j][t] < fire ? mu[j][t] : fire;
            cell += t * stride[j];
        }
        FW_ASSERT(cell < size);
        uint16_t r = e->rule_grid[cell];
        FW_REQUIRE(r == FZ_NO_RULE || r < e->n_rules);
        if (r != FZ_NO_RULE) {
            fz_conclude(e, w, r, fire);
        }
        /* Turn the odometer, wheel 0 fastest; done when the last wraps
         * round (at once when no input is tested: the one cell). */
        for (uint32_t j = 0;; j++) {
            if (j == n) {
                return;
            }
            wheel[j] = (uint16_t)(wheel[j] & (wheel[j] - 1u));
            if (wheel[j] != 0u) {
                break;
            }
            wheel[j] = mask[j];
        }
    }
}

void fz_infer(const fz_engine_t *e, fz_work_t *w)
{
    FW_REQUIRE(e != NULL && w != NULL);
    FW_REQUIRE(e->n_inputs <= FZ_MAX_INPUTS && e->n_outputs <= FZ_MAX_OUTPUTS);
    FW_REQUIRE(e->n_rules == 0u || (e->rule_in != NULL && e->rule_out != NULL));
    for (uint32_t o = 0; o < e->n_outputs; o++) {
        FW_REQUIRE(e->outputs[o].n_terms <= FZ_MAX_TERMS);
        for (uint32_t t = 0; t < e->outputs[o].n_terms; t++) {
            w->act[o][t] = 0;
        }
    }
    if (e->rule_grid != NULL) {
        fz_infer_grid(e, w);
    } else {
#if defined(FZ_GRID_ONLY)
        /* An engine fz_infer_supported refuses: its caller broke the
         * contract. The release build answers as if no rule fired. */
        FW_REQUIRE(0);
#else
        fz_infer_scan(e, w);
#endif
    }
}

int fz_infer_supported(const fz_engine_t *e)
{
#if defined(FZ_GRID_ONLY)
    return e->rule_grid != NULL;
#else
    (void)e;
    return 1;
#endif
}
