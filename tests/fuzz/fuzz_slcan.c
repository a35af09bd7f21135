/*
 * fuzz_slcan.c: libFuzzer target for the SLCAN line reader and the Labmate
 * frame decoder, with what they feed: the PC's protocol engine.
 *
 * The input is a byte stream from an "adapter". Every event the reader
 * makes is checked: a frame formats back to a line that parses to the same
 * frame; a frame that decodes re-encodes to the same bytes; every frame
 * then goes to an armed lm_engine on a clock that the input's first byte
 * paces, which is polled, drained and asked for HAL frames (whose ranges
 * must be metres or no echo). The whole input is also parsed as one line.
 * Any broken invariant aborts.
 *
 * Build: make fuzz (build/fuzz/fuzz_slcan); seeds: tests/fuzz/corpus/fuzz_slcan.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hal/labmate/lm_codec.h"
#include "hal/labmate/lm_engine.h"
#include "hal/labmate/lm_slcan.h"
#include "tests/fuzz/fuzz_check.h"

static void check_frame(const lm_sl_event *ev)
{
    const lm_frame *f = &ev->frame;
    CHECK(f->dlc <= 8);
    CHECK(f->id <= ((f->flags & LM_FRAME_EXT) ? 0x1FFFFFFFu : 0x7FFu));
    char line[LM_SL_LINE_MAX + 2];
    size_t n = ev->has_timestamp ? lm_sl_format_frame_ts(f, ev->timestamp, line, sizeof line)
                                 : lm_sl_format_frame(f, line, sizeof line);
    CHECK(n > 1 && n <= LM_SL_LINE_MAX + 1 && line[n - 1] == '\r');
    lm_sl_event back;
    CHECK(lm_sl_parse_line(line, n - 1, &back) == 0);
    CHECK(back.kind == LM_SL_FRAME);
    CHECK(memcmp(&back.frame, f, sizeof *f) == 0);
    CHECK(back.has_timestamp == ev->has_timestamp);

    lm_msg m;
    int rc = lm_decode(f, &m);
    CHECK(rc == LM_OK || rc == LM_E_UNKNOWN || rc == LM_E_DLC || rc == LM_E_FORMAT);
    if (rc == LM_OK) {
        lm_frame g;
        CHECK(lm_encode(&m, &g) == LM_OK);
        CHECK(g.id == f->id && g.dlc == f->dlc && g.flags == f->flags);
        CHECK(memcmp(g.data, f->data, f->dlc) == 0);
    }
}

static void check_hal_frame(const hal_frame *hf)
{
    CHECK(hf->n_ranges == 38);
    for (int i = 0; i < hf->n_ranges; i++) {
        double r = hf->range[i];
        CHECK(hal_no_echo(r) || (r >= 0.0 && r <= 65.0));
    }
    CHECK(isfinite(hf->x) && isfinite(hf->y) && isfinite(hf->theta));
    CHECK(hf->theta > -M_PI - 1e-9 && hf->theta <= M_PI + 1e-9);
    CHECK((hf->bumpers & ~3u) == 0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* The whole input as one line. */
    lm_sl_event ev;
    int rc = lm_sl_parse_line((const char *)data, size, &ev);
    CHECK((rc == 0) == (ev.kind != LM_SL_BAD));
    if (ev.kind == LM_SL_FRAME) {
        check_frame(&ev);
    }

    static lm_engine e;
    double t = 0.0;
    double dt = size > 0 ? 0.0001 * (double)(data[0] % 64) : 0.01; /* s per event */
    lm_eng_init(&e, NULL, t);
    lm_eng_start(&e, t);
    lm_eng_arm(&e, t);
    lm_sl_reader r;
    lm_sl_reader_init(&r);
    uint64_t events = 0;
    for (size_t i = 0; i < size; i++) {
        if (!lm_sl_feed(&r, data[i], &ev)) {
            continue;
        }
        events++;
        CHECK(r.len == 0);
        if (ev.kind == LM_SL_BAD) {
            CHECK(ev.why != NULL);
        }
        if (ev.kind == LM_SL_FRAME) {
            check_frame(&ev);
            lm_eng_rx(&e, &ev.frame, t);
        } else if (ev.kind == LM_SL_STATUS) {
            lm_eng_set_bus(&e, (ev.status & LM_SL_FLAG_PASSIVE) ? LM_BUS_PASSIVE : LM_BUS_ACTIVE,
                           "fuzz");
        }
        t += dt;
        lm_eng_poll(&e, t);
        lm_frame f;
        while (lm_eng_pop_tx(&e, &f)) {
            CHECK(f.dlc <= 8 && f.id <= 0x7FF);
        }
        hal_frame hf;
        if (lm_eng_take_frame(&e, &hf)) {
            check_hal_frame(&hf);
        }
        hal_cmd c = {(double)(data[i] % 7) - 3.0, (double)(data[i] % 5) - 2.0};
        CHECK(lm_eng_cmd(&e, &c) == HAL_OK);
    }
    CHECK(r.n_lines >= events);
    return 0;
}
