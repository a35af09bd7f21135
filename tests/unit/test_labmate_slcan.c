/*
 * test_labmate_slcan.c: the SLCAN reader and formatter (hal/labmate/lm_slcan.h)
 * and the device argument (lm_link_parse): every line kind, round trips,
 * and malformed input rejected without losing the good frames after it.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "hal/labmate/lm_slcan.h"
#include "hal/labmate/lm_transport.h"

static lm_sl_event parse(const char *line)
{
    lm_sl_event ev;
    lm_sl_parse_line(line, strlen(line), &ev);
    return ev;
}

/* Feed a byte string; collect up to max events. */
static int feed_all(lm_sl_reader *r, const char *s, size_t n, lm_sl_event *ev, int max)
{
    int k = 0;
    for (size_t i = 0; i < n; i++) {
        lm_sl_event e;
        if (lm_sl_feed(r, (uint8_t)s[i], &e) && k < max) {
            ev[k++] = e;
        }
    }
    return k;
}

static void test_standard_frames(void **state)
{
    (void)state;
    lm_sl_event ev = parse("t2024F4010000");
    assert_int_equal(ev.kind, LM_SL_FRAME);
    assert_int_equal(ev.frame.id, 0x202);
    assert_int_equal(ev.frame.dlc, 4);
    assert_int_equal(ev.frame.flags, 0);
    uint8_t want[4] = {0xF4, 0x01, 0x00, 0x00};
    assert_memory_equal(ev.frame.data, want, 4);
    assert_int_equal(ev.has_timestamp, 0);
    ev = parse("t7020");
    assert_int_equal(ev.kind, LM_SL_FRAME);
    assert_int_equal(ev.frame.dlc, 0);
    ev = parse("t1828aabbccddeeff0011"); /* lower-case hex */
    assert_int_equal(ev.kind, LM_SL_FRAME);
    assert_int_equal(ev.frame.data[0], 0xAA);
    assert_int_equal(ev.frame.data[7], 0x11);
    ev = parse("t70210512AB"); /* with a timestamp */
    assert_int_equal(ev.kind, LM_SL_FRAME);
    assert_int_equal(ev.frame.data[0], 0x05);
    assert_int_equal(ev.has_timestamp, 1);
    assert_int_equal(ev.timestamp, 0x12AB);
    ev = parse("r7021");
    assert_int_equal(ev.kind, LM_SL_FRAME);
    assert_int_equal(ev.frame.flags, LM_FRAME_RTR);
    assert_int_equal(ev.frame.dlc, 1);
}

static void test_extended_frames(void **state)
{
    (void)state;
    lm_sl_event ev = parse("T1FFFFFFF811223344556677881234");
    assert_int_equal(ev.kind, LM_SL_FRAME);
    assert_int_equal(ev.frame.id, 0x1FFFFFFF);
    assert_int_equal(ev.frame.flags, LM_FRAME_EXT);
    assert_int_equal(ev.frame.dlc, 8);
    assert_int_equal(ev.frame.data[7], 0x88);
    assert_int_equal(ev.timestamp, 0x1234);
    ev = parse("R000001232");
    assert_int_equal(ev.kind, LM_SL_FRAME);
    assert_int_equal(ev.frame.flags, LM_FRAME_EXT | LM_FRAME_RTR);
    assert_int_equal(ev.frame.id, 0x123);
    assert_int_equal(ev.frame.dlc, 2);
}

static void test_answers_and_commands(void **state)
{
    (void)state;
    assert_int_equal(parse("").kind, LM_SL_OK);
    assert_int_equal(parse("z").kind, LM_SL_TX_OK);
    assert_int_equal(parse("Z").kind, LM_SL_TX_OK);
    lm_sl_event ev = parse("F24");
    assert_int_equal(ev.kind, LM_SL_STATUS);
    assert_int_equal(ev.status, 0x24);
    ev = parse("V1013");
    assert_int_equal(ev.kind, LM_SL_VERSION);
    assert_string_equal(ev.text, "1013");
    ev = parse("NLM01");
    assert_int_equal(ev.kind, LM_SL_SERIAL);
    assert_string_equal(ev.text, "LM01");
    for (int i = 0; i <= 8; i++) {
        char s[3] = {'S', (char)('0' + i), 0};
        ev = parse(s);
        assert_int_equal(ev.kind, LM_SL_COMMAND);
        assert_int_equal(ev.cmd, 'S');
        assert_int_equal(ev.arg, i);
    }
    const char *one[] = {"O", "L", "C", "F", "V", "N"};
    for (size_t i = 0; i < 6; i++) {
        ev = parse(one[i]);
        assert_int_equal(ev.kind, LM_SL_COMMAND);
        assert_int_equal(ev.cmd, one[i][0]);
    }
    ev = parse("Z1");
    assert_int_equal(ev.kind, LM_SL_COMMAND);
    assert_int_equal(ev.arg, 1);
    assert_int_equal(lm_sl_bitrate_code(500000), 6);
    assert_int_equal(lm_sl_bitrate_code(800000), 7);
    assert_int_equal(lm_sl_bitrate_code(1000000), 8);
    assert_int_equal(lm_sl_bitrate_code(10000), 0);
    assert_int_equal(lm_sl_bitrate_code(83333), -1);
    assert_int_equal(lm_sl_bitrate(4), 125000);
    assert_int_equal(lm_sl_bitrate(9), 0);
}

static void test_malformed_lines(void **state)
{
    (void)state;
    const char *bad[] = {
        "t20G4F4010000",  /* bad hex in the id */
        "t2024F40100ZZ",  /* bad hex in the data */
        "t8001",          /* id above 7FF */
        "t2029",          /* DLC 9 */
        "t202X",          /* DLC not a digit */
        "t2024F40100",    /* data too short */
        "t2024F4010000FF",/* two bytes too many (not a timestamp: 4 hex) */
        "t20",            /* too short for an id */
        "T2000000008",    /* extended id above 1FFFFFFF */
        "T1234",          /* extended too short */
        "t7021051",       /* a 1-digit tail */
        "r70212",         /* remote frame with a short tail */
        "zz", "Z2", "F2", "F2G", "S9", "SX", "Ox", "V12", "N123456",
        "q", "#", "t702105 ", " t7021",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        lm_sl_event ev;
        int rc = lm_sl_parse_line(bad[i], strlen(bad[i]), &ev);
        if (rc != -1 || ev.kind != LM_SL_BAD) {
            fail_msg("'%s' was accepted as %s", bad[i], lm_sl_kind_name(ev.kind));
        }
        assert_non_null(ev.why);
    }
    char nul[] = "t70210\0";
    lm_sl_event ev;
    assert_int_equal(lm_sl_parse_line(nul, 7, &ev), -1);
}

static void test_reader_keeps_good_frames(void **state)
{
    (void)state;
    lm_sl_reader r;
    lm_sl_reader_init(&r);
    /* A good frame split over two reads, a bad line, an overlong line,
     * binary bytes, a wrong length, then good frames: each bad line is one
     * BAD event and the good frames around them all come through. */
    char buf[512];
    size_t n = 0;
#define ADD(str) (memcpy(buf + n, str, sizeof str - 1), n += sizeof str - 1)
    ADD("t7021");
    ADD("05\r");
    ADD("t20G4F4010000\r");
    memset(buf + n, 'A', 100); /* 100 characters without a CR */
    n += 100;
    ADD("\r\x01\xfft\r");
    ADD("t7037F\r");          /* DLC 7 with one byte */
    ADD("t70517F\r\n");      /* CR LF */
    ADD("t182800000000FFFFFFFF\r");
#undef ADD
    lm_sl_event ev[16];
    int k = feed_all(&r, buf, n, ev, 16);
    assert_int_equal(k, 7);
    assert_int_equal(ev[0].kind, LM_SL_FRAME);
    assert_int_equal(ev[0].frame.id, 0x702);
    assert_int_equal(ev[1].kind, LM_SL_BAD); /* bad hex */
    assert_int_equal(ev[2].kind, LM_SL_BAD); /* overlong */
    assert_string_equal(ev[2].why, "line longer than 30 characters");
    assert_int_equal(ev[3].kind, LM_SL_BAD); /* binary bytes */
    assert_int_equal(ev[4].kind, LM_SL_BAD); /* wrong length */
    assert_int_equal(ev[5].kind, LM_SL_FRAME);
    assert_int_equal(ev[5].frame.id, 0x705);
    assert_int_equal(ev[5].frame.data[0], 0x7F);
    assert_int_equal(ev[6].kind, LM_SL_FRAME);
    assert_int_equal(ev[6].frame.id, 0x182);
    assert_int_equal(ev[6].frame.data[7], 0xFF);
    assert_int_equal(r.n_bad, 4);
    lm_sl_event last;
    assert_int_equal(lm_sl_feed(&r, '\r', &last), 1);
    assert_int_equal(last.kind, LM_SL_OK);
}

static void test_reader_bel_and_splits(void **state)
{
    (void)state;
    lm_sl_reader r;
    lm_sl_reader_init(&r);
    lm_sl_event ev[8];
    /* A BEL alone is an error answer; a BEL in the middle of a line is a
     * control byte like any other: the line is dropped up to its CR and the
     * BEL is no answer. */
    int k = feed_all(&r, "\a", 1, ev, 8);
    assert_int_equal(k, 1);
    assert_int_equal(ev[0].kind, LM_SL_ERROR);
    k = feed_all(&r, "t70\at7021", 9, ev, 8);
    assert_int_equal(k, 0);
    k = feed_all(&r, "05\r", 3, ev, 8);
    assert_int_equal(k, 1);
    assert_int_equal(ev[0].kind, LM_SL_BAD);
    assert_int_equal(r.n_bad, 1);
    k = feed_all(&r, "t702105\rz\rF00\r\r", 15, ev, 8);
    assert_int_equal(k, 4);
    assert_int_equal(ev[0].kind, LM_SL_FRAME);
    assert_int_equal(ev[1].kind, LM_SL_TX_OK);
    assert_int_equal(ev[2].kind, LM_SL_STATUS);
    assert_int_equal(ev[3].kind, LM_SL_OK);
    /* A line of exactly 30 characters is fine, 31 is not. */
    const char *full = "T1FFFFFFF811223344556677881234\r";
    k = feed_all(&r, full, strlen(full), ev, 8);
    assert_int_equal(k, 1);
    assert_int_equal(ev[0].kind, LM_SL_FRAME);
    const char *over = "T1FFFFFFF8112233445566778812345\rt7020\r";
    k = feed_all(&r, over, strlen(over), ev, 8);
    assert_int_equal(k, 2);
    assert_int_equal(ev[0].kind, LM_SL_BAD);
    assert_int_equal(ev[1].kind, LM_SL_FRAME);
}

/* The issue's forged heartbeat: a LF in the middle of a line must not end
 * it. The whole line, t12 LF t70217F, is dropped up to its CR, whichever
 * control or non-ASCII byte takes the LF's place. */
static void test_reader_control_byte_drops_whole_line(void **state)
{
    (void)state;
    static const char bytes[] = {'\n', 0x7F, 0x00, 0x1B, (char)0xBE, '\a', '\t'};
    for (size_t i = 0; i < sizeof bytes; i++) {
        lm_sl_reader r;
        lm_sl_reader_init(&r);
        char line[32];
        int n = snprintf(line, sizeof line, "t12%ct70217F\rt70517F\r", 'x');
        line[3] = bytes[i];
        lm_sl_event ev[4];
        int k = feed_all(&r, line, (size_t)n, ev, 4);
        if (k != 2 || ev[0].kind != LM_SL_BAD) {
            fail_msg("byte 0x%02X: %d events, the first %s", (unsigned)(uint8_t)bytes[i], k,
                     k ? lm_sl_kind_name(ev[0].kind) : "-");
        }
        assert_string_equal(ev[0].why, "control or non-ASCII byte in a line");
        assert_int_equal(ev[1].kind, LM_SL_FRAME); /* the next line is kept */
        assert_int_equal(ev[1].frame.id, 0x705);
        assert_int_equal(r.n_bad, 1);
    }
    /* LFs between lines (CR LF, CR LF LF) are no part of a line. */
    lm_sl_reader r;
    lm_sl_reader_init(&r);
    lm_sl_event ev[4];
    const char *crlf = "\nt70217F\r\n\nt70517F\r\n";
    assert_int_equal(feed_all(&r, crlf, strlen(crlf), ev, 4), 2);
    assert_int_equal(ev[0].kind, LM_SL_FRAME);
    assert_int_equal(ev[1].kind, LM_SL_FRAME);
    assert_int_equal(r.n_bad, 0);
}

/* Noise can make a CR too: it splits a line in two. The head is malformed;
 * the tail of a good line holds only hex digits, so the tails that would
 * parse (an empty line, C, F, Fxx) are dropped when they follow a dropped
 * line. A frame after a dropped line is kept, and one suspect does not make
 * the next line a suspect. */
static void test_reader_noise_cr_tail(void **state)
{
    (void)state;
    lm_sl_reader r;
    lm_sl_reader_init(&r);
    lm_sl_event ev[8];
    /* t282 6 000000000F20 (drive status) with its 9th data digit turned to CR. */
    const char *split = "t282600000000\rF20\r";
    int k = feed_all(&r, split, strlen(split), ev, 8);
    assert_int_equal(k, 2);
    assert_int_equal(ev[0].kind, LM_SL_BAD);
    assert_int_equal(ev[1].kind, LM_SL_BAD);
    assert_string_equal(ev[1].why, "a line right after a dropped one that may be its tail");
    const char *more = "t2826\r\r\rt2826\rC\rt28260000\rt70517F\rF20\r";
    k = feed_all(&r, more, strlen(more), ev, 8);
    assert_int_equal(k, 8);
    assert_int_equal(ev[0].kind, LM_SL_BAD); /* too short */
    assert_int_equal(ev[1].kind, LM_SL_BAD); /* empty: a tail */
    assert_int_equal(ev[2].kind, LM_SL_OK);  /* empty again: fine */
    assert_int_equal(ev[3].kind, LM_SL_BAD);
    assert_int_equal(ev[4].kind, LM_SL_BAD); /* C: a tail */
    assert_int_equal(ev[5].kind, LM_SL_BAD);
    assert_int_equal(ev[6].kind, LM_SL_FRAME); /* a frame is never a tail */
    assert_int_equal(ev[7].kind, LM_SL_STATUS); /* after a good line: an answer */
    assert_int_equal(ev[7].status, 0x20);
}

static uint32_t rs = 99;
static uint32_t rnd(void)
{
    rs ^= rs << 13;
    rs ^= rs >> 17;
    rs ^= rs << 5;
    return rs;
}

static void test_format_round_trip(void **state)
{
    (void)state;
    lm_sl_reader r;
    lm_sl_reader_init(&r);
    for (int n = 0; n < 5000; n++) {
        lm_frame f;
        memset(&f, 0, sizeof f);
        f.flags = (uint8_t)(rnd() % 4);
        f.id = (f.flags & LM_FRAME_EXT) ? (rnd() & 0x1FFFFFFF) : (rnd() & 0x7FF);
        f.dlc = (uint8_t)(rnd() % 9);
        if (!(f.flags & LM_FRAME_RTR)) {
            for (int i = 0; i < f.dlc; i++) {
                f.data[i] = (uint8_t)rnd();
            }
        }
        char line[LM_SL_LINE_MAX + 2];
        size_t len = (n & 1) ? lm_sl_format_frame(&f, line, sizeof line)
                             : lm_sl_format_frame_ts(&f, (uint16_t)rnd(), line, sizeof line);
        assert_true(len > 0 && len <= LM_SL_LINE_MAX + 1);
        assert_int_equal(line[len - 1], '\r');
        lm_sl_event ev[2];
        int k = feed_all(&r, line, len, ev, 2);
        assert_int_equal(k, 1);
        assert_int_equal(ev[0].kind, LM_SL_FRAME);
        assert_memory_equal(&ev[0].frame, &f, sizeof f);
        assert_int_equal(ev[0].has_timestamp, !(n & 1));
    }
    char line[LM_SL_LINE_MAX + 2];
    lm_frame f = {.id = 0x182, .dlc = 2, .data = {0x0a, 0xb0}};
    assert_int_equal(lm_sl_format_frame(&f, line, sizeof line), 10);
    assert_string_equal(line, "t18220AB0\r");
    f.id = 0x800;
    assert_int_equal(lm_sl_format_frame(&f, line, sizeof line), 0);
    f.id = 0x100;
    f.dlc = 9;
    assert_int_equal(lm_sl_format_frame(&f, line, sizeof line), 0);
    f.dlc = 1;
    assert_int_equal(lm_sl_format_frame(&f, line, 8), 0); /* buffer too short */
}

static void test_link_parse(void **state)
{
    (void)state;
    lm_link_spec s;
    char err[256];
    assert_int_equal(lm_link_parse("slcan:/dev/ttyACM0", 0, &s, err, sizeof err), 0);
    assert_int_equal(s.kind, LM_LINK_SLCAN);
    assert_string_equal(s.path, "/dev/ttyACM0");
    assert_int_equal(s.bitrate, 500000);
    assert_int_equal(s.baud, 115200);
    assert_int_equal(lm_link_parse("socketcan:can1,bitrate=250k", 9600, &s, err, sizeof err), 0);
    assert_int_equal(s.kind, LM_LINK_SOCKETCAN);
    assert_string_equal(s.path, "can1");
    assert_int_equal(s.bitrate, 250000);
    assert_int_equal(lm_link_parse("vcan0", 0, &s, err, sizeof err), 0);
    assert_int_equal(s.kind, LM_LINK_SOCKETCAN);
    assert_int_equal(lm_link_parse("/dev/pts/3,bitrate=1M,baud=921600", 0, &s, err, sizeof err), 0);
    assert_int_equal(s.kind, LM_LINK_SLCAN);
    assert_int_equal(s.bitrate, 1000000);
    assert_int_equal(s.baud, 921600);
    assert_int_equal(lm_link_parse("/dev/serial/by-id/usb-CANtact:1.0", 0, &s, err, sizeof err), 0);
    assert_string_equal(s.path, "/dev/serial/by-id/usb-CANtact:1.0");

    assert_int_equal(lm_link_parse("", 0, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "no device"));
    assert_int_equal(lm_link_parse("usb:/dev/x", 0, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "unknown transport"));
    assert_int_equal(lm_link_parse("slcan:", 0, &s, err, sizeof err), -1);
    assert_int_equal(lm_link_parse("slcan:/dev/x,bitrate=fast", 0, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "bitrate 'fast'"));
    assert_int_equal(lm_link_parse("slcan:/dev/x,bitrate=300k", 0, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "cannot run at 300000"));
    assert_int_equal(lm_link_parse("socketcan:can0,bitrate=300k", 0, &s, err, sizeof err), 0);
    assert_int_equal(lm_link_parse("socketcan:averyveryverylongname0", 0, &s, err, sizeof err), -1);
    assert_int_equal(lm_link_parse("slcan:/dev/x,speed=3", 0, &s, err, sizeof err), -1);
    assert_non_null(strstr(err, "unknown option 'speed=3'"));
    assert_int_equal(lm_link_parse("slcan:/dev/x,baud=-3", 0, &s, err, sizeof err), -1);

    /* the numbers (host/io/num.h): bit/s as a number, 'k' or 'M' after it,
     * 1k to 1M; baud a whole positive number */
    static const struct { const char *arg; uint32_t bitrate; } good[] = {
        {"can0,bitrate=1000", 1000},     {"can0,bitrate=1k", 1000},
        {"can0,bitrate=0.5M", 500000},   {"can0,bitrate=125K", 125000},
        {"can0,bitrate=1m", 1000000},    {"can0,bitrate=1e3", 1000},
        {"can0,bitrate=1000000.4", 1000000}, {"can0,bitrate=0x3e8", 1000},
    };
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        assert_int_equal(lm_link_parse(good[i].arg, 0, &s, err, sizeof err), 0);
        assert_int_equal(s.bitrate, good[i].bitrate);
    }
    static const char *const bad[] = {
        "can0,bitrate=",      "can0,bitrate=k",     "can0,bitrate=999",  "can0,bitrate=1.1M",
        "can0,bitrate=500kk", "can0,bitrate= 500k", "can0,bitrate=500 k", "can0,bitrate=inf",
        "can0,bitrate=nan",   "can0,bitrate=-500k", "can0,bitrate=0",    "can0,baud=",
        "can0,baud=0",        "can0,baud=+9600",    "can0,baud=96x",     "can0,baud=9.6k",
        "can0,baud=99999999999999999999",
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(lm_link_parse(bad[i], 0, &s, err, sizeof err), -1);
        assert_non_null(strstr(err, "is not valid; expected"));
    }
    assert_int_equal(lm_link_parse("can0,baud=9223372036854775807", 0, &s, err, sizeof err), 0);
    assert_true(s.baud == 9223372036854775807L);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_standard_frames),
        cmocka_unit_test(test_extended_frames),
        cmocka_unit_test(test_answers_and_commands),
        cmocka_unit_test(test_malformed_lines),
        cmocka_unit_test(test_reader_keeps_good_frames),
        cmocka_unit_test(test_reader_bel_and_splits),
        cmocka_unit_test(test_reader_control_byte_drops_whole_line),
        cmocka_unit_test(test_reader_noise_cr_tail),
        cmocka_unit_test(test_format_round_trip),
        cmocka_unit_test(test_link_parse),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
