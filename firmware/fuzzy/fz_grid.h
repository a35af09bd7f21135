/* fz_grid.h (internal to firmware/fuzzy): rule grids, see fz_grid.c. */
#ifndef FZ_GRID_H
#define FZ_GRID_H

#include "fz.h"

/* FZ_OK when e has no grid or its grid matches its rules. */
fz_status_t fz_grid_check(const fz_engine_t *e);

#endif /* FZ_GRID_H */
