/*
 * p2os_probe.c: a small P2OS client for the end-to-end tests, in the manner
 * of an ARIA program: it connects (SYNC0/1/2, OPEN), sends the commands
 * given, keeps the link alive with PULSE every 0.5 s and reports what the
 * SIPs say. Not a test by itself: tests/e2e/p2os_aria.sh runs it against
 * ./sim --p2os.
 *
 *   p2os_probe DEVICE STEP...
 *     NAME=ARG     a command with an integer argument (ENABLE=1, MOVE=500,
 *                  VEL=-200, HEAD=90; cN=ARG for command number N)
 *     NAME         a command without one (STOP)
 *     wait=S       read SIPs for S seconds, then print the last:
 *                  "sip x X y Y th TH lvel L rvel R stall S moving M motors E sonars N"
 *                  (x, y mm and th degrees from the first SIP; L, R mm/s)
 *     stopped=S    as wait, but until a "stopped" SIP (0x32) comes after
 *                  a "moving" one (or S seconds)
 *   Exit codes: 0 done, 2 bad command line, 3 the device, 4 no handshake or SIP.
 */
#include <ctype.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_io.h"
#include "hal/p2os/p2os_packet.h"
#include "hal/p2os/p2os_sip.h"
#include "host/io/hio_clock.h"

typedef struct {
    int fd;
    p2os_io io;
    p2os_parser ps;
    const p2os_params *pr;
    double last_tx;
    int have0;            /* the first SIP has come */
    p2os_sip first, last;
    int moved;            /* a moving SIP has come since the last step */
} probe;

static void send_bytes(probe *p, const uint8_t *b, int n)
{
    if (n > 0 && write(p->fd, b, (size_t)n) == n) {
        p->last_tx = hio_now();
    }
}

static void send_cmd(probe *p, int cmd, int has, int arg)
{
    uint8_t b[P2OS_PACKET_MAX];
    int n = has ? p2os_cmd_int((uint8_t)cmd, arg, b, sizeof b) : p2os_cmd((uint8_t)cmd, b, sizeof b);
    send_bytes(p, b, n);
}

/* The next packet within seconds (PULSE going out every 0.5 s): 1, or 0. */
static int next_packet(probe *p, p2os_packet *out, double seconds)
{
    double end = hio_now() + seconds;
    for (;;) {
        if (p2os_parser_next(&p->ps, out)) {
            return 1;
        }
        double now = hio_now();
        if (now >= end) {
            return 0;
        }
        if (p->have0 && now - p->last_tx > 0.5) {
            send_cmd(p, P2OS_PULSE, 0, 0);
        }
        uint8_t b[256];
        size_t room = P2OS_PARSER_BUF - p->ps.n;
        ssize_t n = p2os_io_read(&p->io, b, room < sizeof b ? room : sizeof b, fmin(0.1, end - now),
                                 NULL, 0);
        if (n > 0) {
            p2os_parser_feed(&p->ps, b, (size_t)n);
        }
    }
}

static int handshake(probe *p)
{
    for (int step = 0; step < 3; step++) {
        send_cmd(p, step, 0, 0);
        p2os_packet k;
        do {
            if (!next_packet(p, &k, 2.0)) {
                return -1;
            }
        } while (k.type != step);
        if (step == 2) {
            /* name, class, subclass: NUL-terminated */
            const char *s = (const char *)k.data;
            size_t off = 0;
            for (int f = 0; f < 2 && off < k.len; f++) {
                off += strnlen(s + off, k.len - off) + 1;
            }
            char sub[32] = "p2dx";
            if (off < k.len) {
                snprintf(sub, sizeof sub, "%.*s", (int)(k.len - off), s + off);
            }
            p->pr = p2os_params_for(sub) ? p2os_params_for(sub) : p2os_params_p2dx();
        }
    }
    send_cmd(p, P2OS_OPEN, 0, 0);
    return 0;
}

static void take_sip(probe *p, const p2os_packet *k)
{
    p2os_sip s;
    if (!p2os_is_sip(k->type) || p2os_sip_parse(k, &s) != 0) {
        return;
    }
    if (!p->have0) {
        p->first = s;
        p->have0 = 1;
    }
    p->last = s;
    p->moved |= s.type == P2OS_PKT_SIP_MOVING;
}

/* Read SIPs for up to seconds; with until_stopped, stop at a stopped SIP
 * after a moving one. */
static void read_sips(probe *p, double seconds, int until_stopped)
{
    double end = hio_now() + seconds;
    p2os_packet k;
    while (hio_now() < end && next_packet(p, &k, end - hio_now())) {
        take_sip(p, &k);
        if (until_stopped && p->moved && p->last.type == P2OS_PKT_SIP_STOPPED) {
            break;
        }
    }
}

static double wrap15(int d)
{
    d &= 0x7FFF;
    return d >= 0x4000 ? d - 0x8000 : d;
}

static void report(const probe *p)
{
    const p2os_sip *s = &p->last;
    double dx = wrap15(s->x - p->first.x) * p->pr->dist_conv;
    double dy = wrap15(s->y - p->first.y) * p->pr->dist_conv;
    double th = hal_norm_angle((s->th - p->first.th) * p->pr->angle_conv) * 180.0 / M_PI;
    printf("sip x %.0f y %.0f th %.1f lvel %.0f rvel %.0f stall %d moving %d motors %d sonars %d\n",
           dx, dy, th, s->lvel * p->pr->vel_conv, s->rvel * p->pr->vel_conv,
           (p2os_sip_left_stall(s) ? 1 : 0) | (p2os_sip_right_stall(s) ? 2 : 0),
           s->type == P2OS_PKT_SIP_MOVING, s->flags & 1, s->n_sonar);
    fflush(stdout);
}

static int cmd_number(const char *name)
{
    if (name[0] == 'c' && isdigit((unsigned char)name[1])) {
        return atoi(name + 1);
    }
    for (int c = 0; c < 256; c++) {
        const char *n = p2os_cmd_name((uint8_t)c);
        if (n && strcmp(n, name) == 0 && c > 2) {
            return c;
        }
    }
    return -1;
}

static int run_step(probe *p, const char *step)
{
    char name[32];
    const char *eq = strchr(step, '=');
    size_t len = eq ? (size_t)(eq - step) : strlen(step);
    if (len == 0 || len >= sizeof name) {
        return -1;
    }
    memcpy(name, step, len);
    name[len] = '\0';
    if (strcmp(name, "wait") == 0 || strcmp(name, "stopped") == 0) {
        p->moved = 0;
        read_sips(p, eq ? atof(eq + 1) : 1.0, name[0] == 's');
        report(p);
        return 0;
    }
    int c = cmd_number(name);
    if (c < 0 || c > 255) {
        return -1;
    }
    send_cmd(p, c, eq != NULL, eq ? atoi(eq + 1) : 0);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        fprintf(argc < 2 ? stderr : stdout,
                "usage: p2os_probe DEVICE STEP... (NAME=ARG, NAME, wait=S, stopped=S)\n");
        return argc < 2 ? 2 : 0;
    }
    probe p;
    memset(&p, 0, sizeof p);
    p.fd = open(argv[1], O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (p.fd < 0) {
        perror(argv[1]);
        return 3;
    }
    struct termios t;
    if (tcgetattr(p.fd, &t) == 0) {
        cfmakeraw(&t);
        tcsetattr(p.fd, TCSANOW, &t);
    }
    p2os_io_init(&p.io);
    p.io.fd = p.fd;
    p2os_parser_init(&p.ps);
    p.pr = p2os_params_p2dx();
    if (handshake(&p) != 0) {
        fprintf(stderr, "%s: no handshake\n", argv[1]);
        return 4;
    }
    read_sips(&p, 0.5, 0);
    if (!p.have0) {
        fprintf(stderr, "%s: no SIP after OPEN\n", argv[1]);
        return 4;
    }
    for (int i = 2; i < argc; i++) {
        if (run_step(&p, argv[i]) != 0) {
            fprintf(stderr, "p2os_probe: step '%s' is not valid; expected NAME=ARG, NAME, wait=S "
                            "or stopped=S\n", argv[i]);
            return 2;
        }
    }
    send_cmd(&p, P2OS_CLOSE, 0, 0);
    close(p.fd);
    return 0;
}
