/* fuzz_lcm_client.c: libFuzzer target for what the LCM robot client
 * (hal/sim/hal_sim.c, fgctl --hal sim) decodes: the input is one LCM
 * message's bytes, decoded as desc_t, frame_t and world_t through
 * lcm/fgctl_wire.h as the client's handlers decode them (at most one
 * succeeds: the type hash comes first), then converted by the client's own
 * functions: a description by fgctl_msg_desc_from (its counts and
 * hal_robot_check), a frame by fgctl_msg_frame_from against each
 * robot of the run's world (built once), a world's robot list by
 * fgctl_msg_world_robots. What converts must convert back and again to
 * the same thing; a decoded message must encode back to bytes the walker
 * takes. Never a socket: bytes only.
 * Seeds: tests/fuzz/corpus/fuzz_lcm_client (lcm_seeds.c records them). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "lcm/fgctl_msg.h"
#include "host/simulator/world.h"
#include "lcm/fgctl_wire.h"
#include "tests/fuzz/fuzz_lcm_world.h"
#include "tests/fuzz/fuzz_check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void desc(const fgctl_desc_t *m)
{
    CHECK_REENCODE(fgctl_desc_t, m, fgctl_wire_desc_len);
    static hal_robot_desc d, e;
    char why[256];
    why[0] = '\0';
    if (fgctl_msg_desc_from(m, &d, why, sizeof why) != HAL_OK) {
        CHECK(why[0] != '\0' && memchr(why, '\0', sizeof why) != NULL);
        return;
    }
    CHECK(d.n_sensors <= HAL_MAX_SENSORS && d.n_footprint <= HAL_MAX_FOOTPRINT);
    fgctl_desc_t back;
    memset(&back, 0, sizeof back);
    CHECK(fgctl_msg_desc_to(&d, &back) == HAL_OK);
    CHECK(fgctl_msg_desc_from(&back, &e, why, sizeof why) == HAL_OK);
    CHECK(memcmp(&d, &e, sizeof d) == 0);
    fgctl_msg_desc_free(&back);
}

static void frame(const fgctl_frame_t *m, const world_t *w)
{
    CHECK_REENCODE(fgctl_frame_t, m, fgctl_wire_frame_len);
    static hal_frame f, g;
    for (int i = 0; i < w->n_robots; i++) {
        const hal_robot_desc *d = &w->robot[i].desc;
        if (fgctl_msg_frame_from(m, d, &f) != HAL_OK) {
            continue;
        }
        CHECK(f.n_ranges == d->n_sensors && f.n_scan <= HAL_MAX_SCAN);
        for (int k = 0; k < f.n_ranges; k++) {
            CHECK(!isnan(f.range[k]));
        }
        fgctl_frame_t back;
        memset(&back, 0, sizeof back);
        fgctl_msg_frame_to(&f, &back);
        back.seq = m->seq;
        CHECK(fgctl_msg_frame_from(&back, d, &g) == HAL_OK);
        CHECK(memcmp(&f, &g, sizeof f) == 0);
    }
}

static void world(const fgctl_world_t *m)
{
    CHECK_REENCODE(fgctl_world_t, m, fgctl_wire_world_len);
    char list[256];
    int found = fgctl_msg_world_robots(m, "r1", list, sizeof list);
    CHECK(found == 0 || found == 1);
    CHECK(strlen(list) < sizeof list);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const world_t *wp = fuzz_lcm_the_world();
    fgctl_desc_t d;
    fgctl_frame_t f;
    fgctl_world_t wm;
    int n = 0;
    if (fgctl_wire_decode_desc(data, size, &d) == 0) {
        n++;
        desc(&d);
        fgctl_desc_t_decode_cleanup(&d);
    }
    if (fgctl_wire_decode_frame(data, size, &f) == 0) {
        n++;
        frame(&f, wp);
        fgctl_frame_t_decode_cleanup(&f);
    }
    if (fgctl_wire_decode_world(data, size, &wm) == 0) {
        n++;
        world(&wm);
        fgctl_world_t_decode_cleanup(&wm);
    }
    CHECK(n <= 1);
    return 0;
}
