/*
 * world_gen.h: generated worlds, a family of goal-seeking worlds drawn from
 * a seed, for held-out benchmarks (`trainer eval --world gen:100`) and for
 * training in a world no one hand-tuned (`trainer --world gen-17`).
 *
 * A generated world is a square room crossed by one or two barriers that
 * stand across the straight line from the start to the goal, each with one
 * gap near that line: a wall with a door, a row of posts, or two pillars.
 * A few posts are scattered elsewhere. The start lies near one side and the
 * goal near the opposite side (east, west, north or south, drawn from the
 * seed); the robot starts within 90 degrees of the goal's bearing.
 *
 * The construction keeps a way through: every gap is at least gap_min_m
 * wide, and no scattered post comes within 1 m of a barrier, of another
 * post, of the start or of the goal. tests/unit/test_world_gen.c checks it
 * with the shortest-path search for the first thousand seeds.
 *
 * The name of the world of seed S is "gen-S" (S in 0..4294967295, written
 * without leading zeros): world_load_arg and world_builtin accept such names
 * wherever a built-in world is accepted, and the world's `world` line says
 * it, so tables and pictures tell generated worlds apart. Everything is a
 * function of the seed and the definition (no global state): the same seed
 * gives the same world, byte for byte when written.
 */
#ifndef WORLD_GEN_H
#define WORLD_GEN_H

#include <stddef.h>
#include <stdint.h>

#include "host/simulator/world.h"
#include "host/simulator/world_gen_spec.h" /* the names gen-S and gen:A-B */

#ifdef __cplusplus
extern "C" {
#endif

/* The family. world_gen_default_def gives the one gen-S names. */
typedef struct {
    double size_m;        /* the square's side (10); 8..50 */
    double gap_min_m;     /* the narrowest gap: door, between posts, between
                             pillars (0.9); at least the robot's diameter + 0.1 */
    double gap_max_m;     /* the widest (1.3); gap_min_m..size_m / 4 */
    double gap_spread_m;  /* a gap's centre lies within this of the
                             start-goal line (0.7); 0..size_m / 4 */
    int max_posts;        /* scattered posts, 0..max_posts (4); 0..64 */
    const char *model;    /* the robot ("pioneer2dx"; or "labmate") */
} world_gen_def;

world_gen_def world_gen_default_def(void);

/*
 * The world of this seed: *w (initialised or freed before) becomes it, named
 * "gen-SEED", one robot "r1". Returns 0, or -1 with a message in err for a
 * definition out of range or out of memory (*w is then empty).
 */
int world_gen(world_t *w, const world_gen_def *def, uint32_t seed, char *err, size_t err_len);

#ifdef __cplusplus
}
#endif

#endif /* WORLD_GEN_H */
