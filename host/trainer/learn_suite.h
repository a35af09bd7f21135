/*
 * learn_suite.h: learning on the benchmark suite's train split
 * (docs/suite.md). The world spec "suite:FAMILY,FAMILY,..." makes every
 * episode a world of the train split of one of those families, drawn from
 * the run's seed and the episode's index; `trainer --suite NAME` writes the
 * spec of the families of suite NAME that exercise the base (with
 * --self-play its multi-robot ones too). In a world of several robots one
 * of them learns and the others drive with the same rules (self-play,
 * learn_episode_begin).
 */
#ifndef LEARN_SUITE_H
#define LEARN_SUITE_H

#include <stddef.h>

#include "firmware/nav/nav.h"
#include "host/simulator/suite.h"

#define LEARN_SUITE_PREFIX "suite:"
#define LEARN_SUITE_MAX_FAMILIES 12
/* The train worlds of a family an episode draws from: the first ones. */
#define LEARN_SUITE_TRAIN_WORLDS 100000u

/* Whether spec is a suite spec: 1 with fam[0..*n-1] (suite.h indices) set,
 * 0 when it does not start with "suite:", -1 when it does but is not a list
 * of known families, each once, at most LEARN_SUITE_MAX_FAMILIES (fam and n
 * are then undefined). */
int learn_suite_parse(const char *spec, int *fam, int *n);

/* The spec of the families of suite s that exercise base (BG: doors,
 * posts, clutter, clutter-lm, traps; BL and BR: walls, corridors, doors,
 * traps), with self_play also its multi-robot head-on, junction, swap and
 * overtake, into out; 0, or -1 with err when s has none of them or out is
 * too short. */
int learn_suite_spec(nav_base_t base, const suite_def *s, int self_play, char *out, size_t len,
                     char *err, size_t errlen);

#endif /* LEARN_SUITE_H */
