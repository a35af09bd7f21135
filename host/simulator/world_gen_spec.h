/*
 * world_gen_spec.h: how generated worlds are named (world_gen.h): the world
 * of seed S is "gen-S", a range of them "gen:N" or "gen:A-B". Apart from the
 * generator, so that what only reads such names (the population file's
 * reader, host/trainer/learn_pop.c) does not depend on it.
 */
#ifndef WORLD_GEN_SPEC_H
#define WORLD_GEN_SPEC_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define WORLD_GEN_PREFIX "gen-"

/* Whether name is "gen-S" with S a decimal seed as above; the seed to *seed. */
int world_gen_parse_name(const char *name, uint32_t *seed);

/* A range of generated worlds, "gen:N" (gen-1 .. gen-N, N >= 1) or "gen:A-B"
 * (gen-A .. gen-B, A <= B): 1 with *first and *last set, 0 when spec does
 * not start with "gen:", -1 when it does but is malformed (the message
 * WORLD_GEN_RANGE_EXPECTED says what is expected). */
int world_gen_parse_range(const char *spec, uint32_t *first, uint32_t *last);
#define WORLD_GEN_RANGE_EXPECTED                                                                   \
    "expected gen:N (gen-1 .. gen-N, N >= 1) or gen:A-B (gen-A .. gen-B, A <= B), seeds "      \
    "0..4294967295"

#ifdef __cplusplus
}
#endif

#endif /* WORLD_GEN_SPEC_H */
