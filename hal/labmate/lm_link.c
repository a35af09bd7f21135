/* lm_link.c: the device argument (slcan:DEV, socketcan:IF) and transport choice. */
#include <float.h>
#include <limits.h>
#include <stdio.h>
#include <string.h>

#include "hal/labmate/lm_slcan.h"
#include "hal/labmate/lm_transport.h"
#include "host/io/num.h"

/* "500000", "500k", "1M" -> bit/s; 0 when not a number. */
static uint32_t parse_bitrate(const char *s)
{
    size_t n = strlen(s);
    double scale = 1;
    if (n > 0 && (s[n - 1] == 'k' || s[n - 1] == 'K')) {
        scale = 1e3;
        n--;
    } else if (n > 0 && (s[n - 1] == 'M' || s[n - 1] == 'm')) {
        scale = 1e6;
        n--;
    }
    char num[64];
    double v;
    if (n >= sizeof num) {
        return 0;
    }
    memcpy(num, s, n);
    num[n] = '\0';
    if (num_double(num, DBL_MIN, DBL_MAX, &v) != 0) {
        return 0;
    }
    v *= scale;
    if (v > 1e6 + 0.5 || v < 1000) {
        return 0;
    }
    return (uint32_t)(v + 0.5);
}

int lm_link_parse(const char *arg, long baud, lm_link_spec *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    out->bitrate = LM_DEFAULT_BITRATE;
    out->baud = baud > 0 ? baud : LM_DEFAULT_BAUD;
    if (!arg || !*arg) {
        snprintf(err, errlen, "no device: expected slcan:/dev/ttyACM0 or socketcan:can0");
        return -1;
    }
    const char *p = arg;
    if (strncmp(p, "slcan:", 6) == 0) {
        out->kind = LM_LINK_SLCAN;
        p += 6;
    } else if (strncmp(p, "socketcan:", 10) == 0) {
        out->kind = LM_LINK_SOCKETCAN;
        p += 10;
    } else if (strchr(p, ':') && (!strchr(p, '/') || strchr(p, ':') < strchr(p, '/'))) {
        /* "xyz:..." with a prefix we do not know (a ':' inside a path is fine) */
        snprintf(err, errlen, "'%s': unknown transport; expected slcan:DEVICE or socketcan:IFACE",
                 arg);
        return -1;
    } else {
        out->kind = p[0] == '/' || strchr(p, '/') ? LM_LINK_SLCAN : LM_LINK_SOCKETCAN;
    }
    const char *comma = strchr(p, ',');
    size_t n = comma ? (size_t)(comma - p) : strlen(p);
    if (n == 0) {
        snprintf(err, errlen, "'%s': no %s; expected e.g. %s", arg,
                 out->kind == LM_LINK_SLCAN ? "serial device" : "interface",
                 out->kind == LM_LINK_SLCAN ? "slcan:/dev/ttyACM0" : "socketcan:can0");
        return -1;
    }
    if (n >= sizeof out->path || (out->kind == LM_LINK_SOCKETCAN && n >= 16)) {
        snprintf(err, errlen, "'%s': the %s name is too long", arg,
                 out->kind == LM_LINK_SLCAN ? "device" : "interface");
        return -1;
    }
    memcpy(out->path, p, n);
    out->path[n] = '\0';
    while (comma) {
        const char *opt = comma + 1;
        comma = strchr(opt, ',');
        size_t len = comma ? (size_t)(comma - opt) : strlen(opt);
        char buf[64];
        if (len >= sizeof buf) {
            snprintf(err, errlen, "'%s': option too long", arg);
            return -1;
        }
        memcpy(buf, opt, len);
        buf[len] = '\0';
        if (strncmp(buf, "bitrate=", 8) == 0) {
            out->bitrate = parse_bitrate(buf + 8);
            if (out->bitrate == 0) {
                snprintf(err, errlen, "'%s': bitrate '%s' is not valid; expected bit/s such as "
                                      "500000, 500k or 1M",
                         arg, buf + 8);
                return -1;
            }
        } else if (strncmp(buf, "baud=", 5) == 0) {
            long b;
            if (num_long(buf + 5, 1, LONG_MAX, &b) != 0) {
                snprintf(err, errlen, "'%s': baud '%s' is not valid; expected e.g. 115200", arg,
                         buf + 5);
                return -1;
            }
            out->baud = b;
        } else {
            snprintf(err, errlen, "'%s': unknown option '%s'; expected bitrate=B or baud=B", arg,
                     buf);
            return -1;
        }
    }
    if (out->kind == LM_LINK_SLCAN && lm_sl_bitrate_code(out->bitrate) < 0) {
        snprintf(err, errlen,
                 "'%s': an SLCAN adapter cannot run at %u bit/s; expected one of 10k 20k 50k 100k "
                 "125k 250k 500k 800k 1M",
                 arg, (unsigned)out->bitrate);
        return -1;
    }
    return 0;
}

lm_transport *lm_transport_open(const lm_link_spec *spec, char *err, size_t errlen)
{
    if (spec->kind == LM_LINK_SOCKETCAN) {
        return lm_socketcan_open(spec, err, errlen);
    }
    if (spec->kind == LM_LINK_SLCAN) {
        return lm_slcan_open(spec, err, errlen);
    }
    snprintf(err, errlen, "no transport");
    return NULL;
}
