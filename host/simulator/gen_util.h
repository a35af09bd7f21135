/*
 * gen_util.h: what every world generator shares (world_gen.c, the benchmark
 * suite's families in suite_*.c): a seeded random stream, millimetre
 * rounding so that a written world is the world built, adding robots and
 * obstacles, and turning a finished world to one of eight orientations.
 *
 * Everything is a function of the stream's seed: no global state.
 */
#ifndef GEN_UTIL_H
#define GEN_UTIL_H

#include <math.h>
#include <stdint.h>

#include "host/simulator/world.h"

#ifdef __cplusplus
extern "C" {
#endif

/* splitmix64: small, fast, and every seed gives a good stream. */
typedef struct {
    uint64_t state;
} gen_rng;

static inline uint64_t gen_next(gen_rng *g)
{
    uint64_t z = (g->state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* Uniform on [a, b), 53 bits. */
static inline double gen_uni(gen_rng *g, double a, double b)
{
    return a + (b - a) * ((double)(gen_next(g) >> 11) * (1.0 / 9007199254740992.0));
}

/* An integer in lo..hi, both included (hi - lo < 2^32). */
static inline int gen_int(gen_rng *g, int lo, int hi)
{
    return lo + (int)(gen_next(g) % (uint64_t)(hi - lo + 1));
}

/* Round to a millimetre. */
static inline double gen_mm(double v)
{
    return round(v * 1000.0) / 1000.0;
}

/* A decimal seed filling [s, stop): digits only, at most UINT32_MAX. 0 with
 * *v set, or -1. (Leading zeros are the caller's to refuse.) */
int gen_parse_seed(const char *s, const char *stop, uint32_t *v);

/* A robot with its start and goal rounded to the millimetre: 0, or -1 when
 * out of memory. */
int gen_robot(world_t *w, const char *name, const char *model, double x, double y, double deg,
              double gx, double gy);

/* Obstacles in world coordinates, rounded to the millimetre (0, or -1
 * when out of memory). A box turned deg degrees; a wall from (x1, y1) to
 * (x2, y2); a polygon of n (3..WORLD_MAX_POLY) vertices xy[2i], xy[2i+1]. */
int gen_box(world_t *w, double cx, double cy, double bw, double bh, double deg);
int gen_circle(world_t *w, double cx, double cy, double r);
int gen_wall(world_t *w, double x1, double y1, double x2, double y2);
int gen_polygon(world_t *w, const double *xy, int n);

/* Turn the whole world, bounds included, by quarter * 90 degrees
 * counter-clockwise, after mirroring it top to bottom when mirror is set:
 * obstacles, start poses and goals alike. quarter is 0..3. */
void gen_turn(world_t *w, int quarter, int mirror);

#ifdef __cplusplus
}
#endif

#endif /* GEN_UTIL_H */
