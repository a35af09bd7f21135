/* fuzz_lcm_world.h: what the LCM fuzz targets share: the re-encoding check,
 * and the run their receivers belong to and
 * the seed generator (lcm_seeds.c) records: its session and its world, a
 * Pioneer with a laser, a rear sonar ring and odometry, and a Labmate. */
#ifndef FUZZ_LCM_WORLD_H
#define FUZZ_LCM_WORLD_H

#include <stdint.h>
#include <stdlib.h>

#include "host/simulator/world.h"
#include "tests/fuzz/fuzz_check.h"

#define FUZZ_LCM_SESSION "fuzz"

/* What the encoder writes from a decoded message, the walker takes whole
 * (T an lcm-gen type, len_of its fgctl_wire walker). */
#define CHECK_REENCODE(T, m, len_of)                                                              \
    do {                                                                                          \
        int n_ = T##_encoded_size(m);                                                             \
        uint8_t *b_ = malloc((size_t)n_);                                                         \
        CHECK(b_ != NULL && T##_encode(b_, 0, n_, m) == n_);                                      \
        CHECK(len_of(b_, (size_t)n_) == n_);                                                      \
        free(b_);                                                                                 \
    } while (0)

static const char fuzz_lcm_world[] = "world fuzz-lcm\n"
                                     "bounds 10 6\n"
                                     "box 6 3 0.4 4\n"
                                     "robot r1 pioneer2dx 2 3 0 goal 4 3\n"
                                     "laser r1 0.1 0 0 180 19 8\n"
                                     "sonar-ring r1 rear\n"
                                     "pose r1 odometry slip 0.05\n"
                                     "robot r2 labmate 2 1 0 goal 8 1\n";

/* fuzz_lcm_world parsed, once per process: the world the receivers check
 * decoded messages against. */
static inline const world_t *fuzz_lcm_the_world(void)
{
    static world_t w;
    static int have;
    if (!have) {
        char err[WORLD_ERR_MAX];
        world_init(&w);
        CHECK(world_parse(&w, fuzz_lcm_world, "fuzz-lcm", err, sizeof err) == 0);
        have = 1;
    }
    return &w;
}

#endif /* FUZZ_LCM_WORLD_H */
