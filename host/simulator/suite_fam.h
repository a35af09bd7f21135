/*
 * suite_fam.h: the benchmark suite's families (suite.h), for suite.c. Each
 * builds its world in a frame of its own, the travel mostly along +x, with
 * the bounds set; suite.c then turns it to one of eight orientations,
 * names it and checks it. Each returns 0, or -1 when out of memory.
 *
 * Every family keeps a way through by construction: gaps, doors and
 * corridors at least the robot's diameter plus a margin wide, starts and
 * goals clear of everything. tests/unit/test_suite.c checks it with the
 * shortest-path search on every family's first worlds of each split.
 */
#ifndef SUITE_FAM_H
#define SUITE_FAM_H

#include "host/simulator/gen_util.h"

#define SUITE_PIONEER "pioneer2dx"
#define SUITE_LABMATE "labmate"

/* suite_rooms.c */
int suite_fam_doors(world_t *w, gen_rng *g);
int suite_fam_corridors(world_t *w, gen_rng *g);
int suite_fam_traps(world_t *w, gen_rng *g);
/* suite_fields.c */
int suite_fam_posts(world_t *w, gen_rng *g);
int suite_fam_walls(world_t *w, gen_rng *g);
int suite_fam_clutter(world_t *w, gen_rng *g);
int suite_fam_clutter_lm(world_t *w, gen_rng *g);
/* suite_multi.c */
int suite_fam_head_on(world_t *w, gen_rng *g);
int suite_fam_junction(world_t *w, gen_rng *g);
int suite_fam_swap(world_t *w, gen_rng *g);
int suite_fam_overtake(world_t *w, gen_rng *g);

#endif /* SUITE_FAM_H */
