/*
 * clearance.h: how far a point is from the static obstacles of a world
 * (the surfaces of walls, boxes, polygons, circles and the bounds), exact,
 * for scoring runs: a robot's clearance is this distance from its centre
 * less its radius (the circle that holds its footprint), so it is a lower
 * bound of the true gap, and 0 or less in contact.
 *
 * The index keeps each obstacle's outline and bounding box, so that a query
 * skips whatever is farther than the nearest found so far.
 */
#ifndef CLEARANCE_H
#define CLEARANCE_H

#include "host/simulator/world.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct clear_index clear_index;

/* The index of w's obstacles, or NULL when out of memory. */
clear_index *clear_build(const world_t *w);
void clear_free(clear_index *ci);
/* The distance from (x, y) to the nearest obstacle surface or bound; 0
 * inside an obstacle or outside the bounds. */
double clear_dist(const clear_index *ci, double x, double y);

#ifdef __cplusplus
}
#endif

#endif /* CLEARANCE_H */
