/* fuzz_view.c: libFuzzer target for what the viewer (./sim view,
 * host/view/vw_model.c) takes from LCM: the input is one message's bytes,
 * fed on every channel the viewer draws (FGCTL_WORLD, FGCTL_STATUS and
 * FGCTL_{DESC,FRAME,STATE}_a) to a model that already knows a run of two
 * robots, after a world whose text is the input too (a world file that
 * does not parse leaves no obstacles). Then the scene and the snapshot
 * must be whole NUL-terminated text. Never a socket: bytes only.
 * Seeds: tests/fuzz/corpus/fuzz_view (messages of a lockstep run). */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "host/view/vw_model.h"
#include "lcm/fgctl_wire.h"
#include "tests/fuzz/fuzz_check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void feed_world(vw_model *m, const char *text)
{
    char *names[2] = {"a", "b"};
    fgctl_world_t w = {"s", 1, "f", 6, 4, 1, 0.1, 0, 0, 2, names, (char *)text};
    uint8_t buf[70000];
    int n = fgctl_world_t_encoded_size(&w);
    if (n > 0 && n <= (int)sizeof buf && fgctl_world_t_encode(buf, 0, n, &w) == n) {
        CHECK(vw_model_feed(m, "FGCTL_WORLD", buf, (size_t)n) == VW_TAKEN);
    }
}

static void check_text(const vw_buf *b)
{
    CHECK(b->oom || (b->p != NULL && strlen(b->p) == b->n));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const char *const ch[] = {"FGCTL_WORLD", "FGCTL_STATUS", "FGCTL_DESC_a",
                                     "FGCTL_FRAME_a", "FGCTL_STATE_a", "FGCTL_CMD_a"};
    vw_model m;
    vw_model_init(&m, NULL);
    char *text = malloc(size + 1);
    CHECK(text != NULL);
    memcpy(text, data, size);
    text[size] = '\0';
    feed_world(&m, size < 60000 ? text : "");
    free(text);
    for (size_t k = 0; k < sizeof ch / sizeof ch[0]; k++) {
        int rc = vw_model_feed(&m, ch[k], data, size);
        CHECK(rc == VW_TAKEN || rc == VW_IGNORED || rc == VW_BAD);
    }
    CHECK(m.n_robots <= VW_MAX_ROBOTS);
    vw_buf b;
    vw_buf_init(&b);
    vw_model_scene(&m, &b);
    check_text(&b);
    vw_buf_reset(&b);
    vw_model_snapshot(&m, "\"source\":\"live\"", &b);
    check_text(&b);
    vw_buf_free(&b);
    vw_model_free(&m);
    return 0;
}
