/*
 * suite.h: the benchmark suite, families of generated worlds that no rule
 * base is tuned on, each world drawn from a seed (docs/suite.md).
 *
 * A family is a kind of place: rooms joined by doors, fields of thin
 * posts, walls with free ends, turning corridors, traps facing the goal,
 * clutter, and encounters of several robots (head-on, a junction, a swap,
 * overtaking). The world of family F and seed S is named "F-S"; the
 * programs accept that name wherever they accept a built-in world.
 *
 * Every family's seeds fall in three disjoint splits:
 *   train       seeds 1 .. 999999            for learning;
 *   validation  seeds 1000001 .. 1999999     for choosing rules, parameters,
 *                                            snapshots and votes;
 *   test        seeds 2000001 .. 2999999     for reporting only: nothing is
 *                                            chosen on it.
 * World k (0-based) of a split is seed split * SUITE_SPLIT_SPAN + k + 1.
 *
 * A suite lists families with how many worlds each split holds: the
 * built-in "nav" (every family), "single" and "multi", or a suite file
 * (docs/suite.md). Everything is a function of the family and the seed.
 */
#ifndef SUITE_H
#define SUITE_H

#include <stddef.h>
#include <stdint.h>

#include "host/simulator/world.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { SUITE_TRAIN = 0, SUITE_VALIDATION = 1, SUITE_TEST = 2, SUITE_N_SPLITS = 3 } suite_split;

#define SUITE_SPLIT_SPAN 1000000u
#define SUITE_MAX_FAMILIES 32
#define SUITE_NAME_MAX 32

/* The families, in a fixed order. */
int suite_n_families(void);
const char *suite_family_name(int family);
const char *suite_family_summary(int family);
/* The family called name, or -1. */
int suite_family_find(const char *name);

/* The world of a family and seed: *w (initialised or freed) becomes it,
 * named "FAMILY-SEED". 0, or -1 with "FAMILY-SEED:0: ..." in err. */
int suite_world(world_t *w, int family, uint32_t seed, char *err, size_t err_len);

/* Whether name is "FAMILY-SEED" (no leading zeros); family and seed out. */
int suite_parse_world_name(const char *name, int *family, uint32_t *seed);

/* The seed of world k (0-based) of a split; k < SUITE_SPLIT_SPAN - 1. */
uint32_t suite_seed(suite_split split, uint32_t k);
/* The split a seed belongs to, or -1 (0, or above the test split). */
int suite_split_of(uint32_t seed);
const char *suite_split_name(suite_split split);
/* "train", "validation" (or "val") and "test"; -1 otherwise. */
int suite_split_parse(const char *name);

/* A suite: families and their worlds per split. */
typedef struct {
    char name[SUITE_NAME_MAX];
    int n;
    int family[SUITE_MAX_FAMILIES];
    uint32_t count[SUITE_MAX_FAMILIES][SUITE_N_SPLITS];
} suite_def;

/* A whole number lo..hi in decimal (a count of worlds, of threads): 0 with
 * *v set, or -1. */
int suite_parse_count(const char *tok, uint32_t lo, uint32_t hi, uint32_t *v);

/* The built-in suites' names, NULL-terminated. */
extern const char *const suite_builtin_names[];
/* A built-in suite: 0, or -1 with a message for an unknown name. */
int suite_builtin(suite_def *s, const char *name, char *err, size_t err_len);
/* Parse suite text (fname names it in messages: "fname:line: ..."). */
int suite_parse(suite_def *s, const char *text, const char *fname, char *err, size_t err_len);
/* A built-in name, or else a file (at most 1 MiB): 0; -2 when there is
 * neither such a suite nor such a file (a bad command line); -1 for a file
 * that cannot be read or parsed. */
int suite_load_arg(suite_def *s, const char *arg, char *err, size_t err_len);

#define SUITE_EXPECTED_NAMES "a built-in suite (nav, single, multi) or a suite file"

#ifdef __cplusplus
}
#endif

#endif /* SUITE_H */
