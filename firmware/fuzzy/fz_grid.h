/* fz_grid.h (internal to firmware/fuzzy): rule grids, see fz_grid.c. */
#ifndef FZ_GRID_H
#define FZ_GRID_H

#include "fz.h"

/* The grid's layout, in one place: the strides of the tested inputs
 * (mixed radix, the last input fastest; 0 for the others) and the grid's
 * size, or 0 when it would exceed cap. */
uint32_t fz_grid_strides(const fz_engine_t *e, uint8_t inputs, uint32_t cap, uint32_t *stride);

/* FZ_OK when e has no grid or its grid matches its rules. */
fz_status_t fz_grid_check(const fz_engine_t *e);

#endif /* FZ_GRID_H */
