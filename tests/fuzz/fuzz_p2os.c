/* fuzz_p2os.c: libFuzzer target for the P2OS packet parser and what reads
 * packets (hal/p2os/p2os_packet.h, p2os_sip.h): the stream parser fed in
 * chunks the input chooses, every packet re-encoded and decoded again,
 * read as a command and as a SIP (a SIP that parses is encoded and parsed
 * again to the same fields) and integrated by the odometry; the one-shot
 * decoder on the raw input. Any crash, sanitizer report or failed check
 * (abort) is a bug. Seeds: tests/fuzz/corpus/fuzz_p2os. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_packet.h"
#include "hal/p2os/p2os_sip.h"
#include "tests/fuzz/fuzz_check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void check_packet(const p2os_packet *p, p2os_odom *odo)
{
    uint8_t wire[P2OS_PACKET_MAX];
    int n = p2os_packet_encode(p, wire, sizeof wire);
    CHECK(n == (int)p->len + 6);
    p2os_packet q;
    CHECK(p2os_packet_decode(wire, (size_t)n, &q) == P2OS_DEC_OK);
    CHECK(q.type == p->type && q.len == p->len && memcmp(q.data, p->data, p->len) == 0);

    p2os_command c;
    if (p2os_command_parse(p, &c) == 0) {
        CHECK(c.cmd == p->type);
        if (c.kind == P2OS_ARGS_INT) {
            CHECK(c.ival >= -65535 && c.ival <= 65535);
            int l, r;
            p2os_vel2_unpack(c.ival, &l, &r);
            CHECK(l >= -128 && l <= 127 && r >= -128 && r <= 127);
            uint8_t w2[P2OS_PACKET_MAX];
            CHECK(p2os_cmd_int(c.cmd, c.ival, w2, sizeof w2) == 9);
        } else if (c.kind == P2OS_ARGS_STR) {
            CHECK(c.slen <= p->len - 2);
            CHECK(strlen(c.str) <= c.slen);
        }
        (void)p2os_cmd_name(c.cmd);
    }

    p2os_sip s;
    if (p2os_sip_parse(p, &s) == 0) {
        CHECK(s.x <= 0x7FFF && s.y <= 0x7FFF);
        CHECK(s.n_sonar <= P2OS_SIP_MAX_SONAR);
        p2os_packet e;
        s.has_io = s.has_io && s.n_sonar < P2OS_SIP_MAX_SONAR - 1; /* room for the block */
        if (p2os_sip_encode(&s, &e) == 0) {
            p2os_sip t;
            CHECK(p2os_sip_parse(&e, &t) == 0);
            CHECK(t.x == s.x && t.y == s.y && t.th == s.th && t.lvel == s.lvel && t.rvel == s.rvel);
            CHECK(t.stall_bumpers == s.stall_bumpers && t.flags == s.flags && t.n_sonar == s.n_sonar);
            CHECK(memcmp(t.sonar_range, s.sonar_range, sizeof s.sonar_range[0] * s.n_sonar) == 0);
        }
        const p2os_params *pr = p2os_params_table + (s.compass % 4);
        p2os_odom_update(odo, pr, &s);
        CHECK(odo->theta > -3.1416 && odo->theta <= 3.1416);
        (void)p2os_sip_front_bumpers(&s);
        (void)p2os_sip_rear_bumpers(&s);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    p2os_packet one;
    (void)p2os_packet_decode(data, size, &one);
    if (size == 0) {
        return 0;
    }
    /* The first byte picks the chunk sizes the stream arrives in. */
    size_t step = 1 + data[0] % 64;
    p2os_parser ps;
    p2os_parser_init(&ps);
    p2os_odom odo;
    p2os_odom_reset(&odo);
    size_t off = 1;
    uint64_t got = 0;
    while (off < size) {
        size_t k = size - off < step ? size - off : step;
        size_t t = p2os_parser_feed(&ps, data + off, k);
        CHECK(ps.n <= P2OS_PARSER_BUF);
        off += t;
        p2os_packet p;
        while (p2os_parser_next(&ps, &p)) {
            got++;
            check_packet(&p, &odo);
        }
        CHECK(t > 0 || ps.n < P2OS_PARSER_BUF);
        step = 1 + (step * 7 + 3) % 64;
    }
    CHECK(got == ps.packets);
    return 0;
}
