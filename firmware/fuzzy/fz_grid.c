/*
 * fz_grid.c: rule grids (fz_engine_t.rule_grid), built, checked, and used
 * by inference.
 *
 * A complete rule base has one rule per combination of its inputs' terms,
 * and for any input only one or two neighbouring terms are above zero, so
 * only a few rules can fire: of the 81 of a 4-input base at most 16, and
 * typically 2 or 3. With a grid, inference walks the combinations of the
 * terms above zero (an odometer over one bit mask per input) instead of
 * testing every rule. The activations are the same maxima, so the result
 * is bit for bit that of the full scan.
 */
#include "fz.h"
#include "fz_grid.h"

uint32_t fz_grid_strides(const fz_engine_t *e, uint8_t inputs, uint32_t cap,
                                uint32_t *stride)
{
    uint32_t size = 1;
    for (uint32_t k = e->n_inputs; k > 0u; k--) {
        uint32_t i = k - 1u;
        stride[i] = 0;
        if ((inputs & (1u << i)) != 0u) {
            stride[i] = size;
            size *= e->inputs[i].n_terms; /* <= 16 * cap: no overflow */
            if (size > cap) {
                return 0;
            }
        }
    }
    return size;
}

/* Rule r's cell, or -1 when r does not test exactly the grid's inputs. */
static int32_t fz_grid_cell(const fz_engine_t *e, uint16_t r, uint8_t inputs,
                            const uint32_t *stride)
{
    const uint8_t *ri = &e->rule_in[(size_t)r * e->n_inputs];
    uint32_t cell = 0;
    for (uint32_t i = 0; i < e->n_inputs; i++) {
        int tested = (inputs & (1u << i)) != 0u;
        if ((ri[i] != FZ_ANY) != tested) {
            return -1;
        }
        if (tested) {
            cell += ri[i] * stride[i];
        }
    }
    return (int32_t)cell;
}

uint32_t fz_grid_build(const fz_engine_t *e, uint16_t *grid, uint32_t cap, uint8_t *inputs)
{
    if (e == NULL || grid == NULL || inputs == NULL || e->n_rules == 0u) {
        return 0;
    }
    uint8_t tested = 0;
    for (uint32_t i = 0; i < e->n_inputs; i++) {
        if (e->rule_in[i] != FZ_ANY) { /* the first rule decides */
            tested = (uint8_t)(tested | (1u << i));
        }
    }
    uint32_t stride[FZ_MAX_INPUTS];
    uint32_t size = fz_grid_strides(e, tested, cap, stride);
    if (size == 0u) {
        return 0;
    }
    for (uint32_t k = 0; k < size; k++) {
        grid[k] = FZ_NO_RULE;
    }
    for (uint16_t r = 0; r < e->n_rules; r++) {
        int32_t cell = fz_grid_cell(e, r, tested, stride);
        if (cell < 0 || grid[cell] != FZ_NO_RULE) {
            return 0; /* a rule leaves out another input, or shares a cell */
        }
        grid[cell] = r;
    }
    *inputs = tested;
    return size;
}

fz_status_t fz_grid_check(const fz_engine_t *e)
{
    if (e->rule_grid == NULL) {
        return FZ_OK;
    }
    if (e->n_rules == 0u || (e->grid_inputs >> e->n_inputs) != 0u) {
        return FZ_ERR_GRID;
    }
    uint32_t stride[FZ_MAX_INPUTS];
    uint32_t size = fz_grid_strides(e, e->grid_inputs, FZ_MAX_RULES, stride);
    uint32_t filled = 0;
    for (uint32_t k = 0; k < size; k++) {
        uint16_t r = e->rule_grid[k];
        if (r == FZ_NO_RULE) {
            continue;
        }
        if (r >= e->n_rules || fz_grid_cell(e, r, e->grid_inputs, stride) != (int32_t)k) {
            return FZ_ERR_GRID;
        }
        filled++;
    }
    /* Every rule in its own cell, so no rule is left out. */
    return (size == 0u || filled != e->n_rules) ? FZ_ERR_GRID : FZ_OK;
}
