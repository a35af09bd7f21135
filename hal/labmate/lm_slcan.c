/* lm_slcan.c: the SLCAN line reader and formatter (lm_slcan.h). */
#include "hal/labmate/lm_slcan.h"

#include <string.h>

static const uint32_t bitrates[9] = {10000,  20000,  50000,  100000, 125000,
                                     250000, 500000, 800000, 1000000};

int lm_sl_bitrate_code(uint32_t bitrate)
{
    for (int i = 0; i < 9; i++) {
        if (bitrates[i] == bitrate) {
            return i;
        }
    }
    return -1;
}

uint32_t lm_sl_bitrate(int code)
{
    return (code >= 0 && code < 9) ? bitrates[code] : 0;
}

const char *lm_sl_kind_name(lm_sl_kind k)
{
    switch (k) {
    case LM_SL_FRAME: return "frame";
    case LM_SL_OK: return "ok";
    case LM_SL_TX_OK: return "transmitted";
    case LM_SL_STATUS: return "status";
    case LM_SL_VERSION: return "version";
    case LM_SL_SERIAL: return "serial";
    case LM_SL_ERROR: return "error (BEL)";
    case LM_SL_COMMAND: return "command";
    case LM_SL_BAD: return "malformed";
    }
    return "?";
}

void lm_sl_reader_init(lm_sl_reader *r)
{
    memset(r, 0, sizeof *r);
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

/* n hex digits at s -> *out; 0 or -1. */
static int hexn(const char *s, size_t n, uint32_t *out)
{
    uint32_t v = 0;
    for (size_t i = 0; i < n; i++) {
        int h = hexval(s[i]);
        if (h < 0) {
            return -1;
        }
        v = (v << 4) | (uint32_t)h;
    }
    *out = v;
    return 0;
}

static int bad(lm_sl_event *ev, const char *why)
{
    ev->kind = LM_SL_BAD;
    ev->why = why;
    return -1;
}

static int parse_frame(const char *s, size_t len, lm_sl_event *ev)
{
    char k = s[0];
    int ext = (k == 'T' || k == 'R');
    int rtr = (k == 'r' || k == 'R');
    size_t idn = ext ? 8 : 3;
    if (len < 1 + idn + 1) {
        return bad(ev, "frame line too short for its identifier and length");
    }
    uint32_t id;
    if (hexn(s + 1, idn, &id) != 0) {
        return bad(ev, "frame identifier is not hex");
    }
    if (id > (ext ? 0x1FFFFFFFu : 0x7FFu)) {
        return bad(ev, ext ? "extended identifier above 1FFFFFFF" : "standard identifier above 7FF");
    }
    char dc = s[1 + idn];
    if (dc < '0' || dc > '8') {
        return bad(ev, "data length is not a digit 0..8");
    }
    uint8_t dlc = (uint8_t)(dc - '0');
    size_t pos = 2 + idn;
    size_t ndata = rtr ? 0 : 2u * dlc;
    size_t rest = len - pos;
    if (rest != ndata && rest != ndata + 4) {
        return bad(ev, "frame line length does not match its data length");
    }
    lm_frame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.dlc = dlc;
    f.flags = (uint8_t)((ext ? LM_FRAME_EXT : 0) | (rtr ? LM_FRAME_RTR : 0));
    for (size_t i = 0; i < ndata / 2; i++) {
        uint32_t b;
        if (hexn(s + pos + 2 * i, 2, &b) != 0) {
            return bad(ev, "frame data is not hex");
        }
        f.data[i] = (uint8_t)b;
    }
    if (rest == ndata + 4) {
        uint32_t ts;
        if (hexn(s + pos + ndata, 4, &ts) != 0) {
            return bad(ev, "frame timestamp is not hex");
        }
        ev->has_timestamp = 1;
        ev->timestamp = (uint16_t)ts;
    }
    ev->kind = LM_SL_FRAME;
    ev->frame = f;
    return 0;
}

int lm_sl_parse_line(const char *s, size_t len, lm_sl_event *ev)
{
    memset(ev, 0, sizeof *ev);
    ev->arg = -1;
    if (len > LM_SL_LINE_MAX) {
        return bad(ev, "line longer than 30 characters");
    }
    if (len == 0) {
        ev->kind = LM_SL_OK;
        return 0;
    }
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c < 0x20 || c > 0x7E) {
            return bad(ev, "control or non-ASCII byte in a line");
        }
    }
    char k = s[0];
    uint32_t v;
    switch (k) {
    case 't':
    case 'T':
    case 'r':
    case 'R':
        return parse_frame(s, len, ev);
    case 'z':
        if (len == 1) {
            ev->kind = LM_SL_TX_OK;
            return 0;
        }
        return bad(ev, "characters after z");
    case 'Z':
        if (len == 1) {
            ev->kind = LM_SL_TX_OK;
            return 0;
        }
        if (len == 2 && (s[1] == '0' || s[1] == '1')) {
            ev->kind = LM_SL_COMMAND;
            ev->cmd = 'Z';
            ev->arg = s[1] - '0';
            return 0;
        }
        return bad(ev, "Z takes 0 or 1");
    case 'F':
        if (len == 1) {
            ev->kind = LM_SL_COMMAND;
            ev->cmd = 'F';
            return 0;
        }
        if (len == 3 && hexn(s + 1, 2, &v) == 0) {
            ev->kind = LM_SL_STATUS;
            ev->status = (uint8_t)v;
            return 0;
        }
        return bad(ev, "status flags are not two hex digits");
    case 'S':
        if (len == 2 && s[1] >= '0' && s[1] <= '8') {
            ev->kind = LM_SL_COMMAND;
            ev->cmd = 'S';
            ev->arg = s[1] - '0';
            return 0;
        }
        return bad(ev, "S takes a bitrate digit 0..8");
    case 'O':
    case 'L':
    case 'C':
        if (len == 1) {
            ev->kind = LM_SL_COMMAND;
            ev->cmd = k;
            return 0;
        }
        return bad(ev, "characters after an open/close command");
    case 'V':
    case 'N':
        if (len == 1) {
            ev->kind = LM_SL_COMMAND;
            ev->cmd = k;
            return 0;
        }
        if (len == 5) {
            ev->kind = k == 'V' ? LM_SL_VERSION : LM_SL_SERIAL;
            memcpy(ev->text, s + 1, 4);
            ev->text[4] = '\0';
            return 0;
        }
        return bad(ev, "version / serial number is not 4 characters");
    default:
        return bad(ev, "unknown SLCAN command letter");
    }
}

/* Could this line be the tail of a line split by a CR that line noise made?
 * A good line's tail holds only hex digits, so the tails that parse are an
 * empty line and those starting with a hex digit: C, F, Fxx. */
static int could_be_tail(const lm_sl_reader *r)
{
    return r->len == 0 || hexval(r->buf[0]) >= 0;
}

static void end_line(lm_sl_reader *r)
{
    r->len = 0;
    r->overlong = 0;
    r->bad_byte = 0;
}

static int line_done(lm_sl_reader *r, lm_sl_event *ev)
{
    r->n_lines++;
    int rc;
    int tail = 0;
    if (r->overlong || r->bad_byte || (r->after_bad && could_be_tail(r))) {
        memset(ev, 0, sizeof *ev);
        ev->arg = -1;
        tail = !r->overlong && !r->bad_byte;
        rc = bad(ev, r->overlong ? "line longer than 30 characters"
                     : r->bad_byte ? "control or non-ASCII byte in a line"
                                   : "a line right after a dropped one that may be its tail");
    } else {
        rc = lm_sl_parse_line(r->buf, r->len, ev);
    }
    if (rc != 0) {
        r->n_bad++;
    }
    /* Only a line dropped on its own merits casts doubt on the next one:
     * a chain of suspects would lose good lines for one noise burst. */
    r->after_bad = rc != 0 && !tail;
    end_line(r);
    return 1;
}

int lm_sl_feed(lm_sl_reader *r, uint8_t c, lm_sl_event *ev)
{
    int in_line = r->len > 0 || r->overlong || r->bad_byte;
    if (c == LM_SL_BEL && !in_line) {
        /* An answer of its own: adapters answer between lines. */
        r->n_lines++;
        r->after_bad = 0;
        memset(ev, 0, sizeof *ev);
        ev->kind = LM_SL_ERROR;
        ev->arg = -1;
        return 1;
    }
    if (c == '\n' && !in_line) {
        return 0; /* the LF of a CR LF (or a stray one between lines) */
    }
    if (c == '\r') {
        return line_done(r, ev);
    }
    /* Anything else is part of the line; a control byte (a LF, a BEL, a
     * NUL inside it) or a non-ASCII one condemns the whole line, up to
     * and including its CR. */
    if (c < 0x20 || c > 0x7E) {
        r->bad_byte = 1;
        return 0;
    }
    if (r->overlong) {
        return 0;
    }
    if (r->len >= LM_SL_LINE_MAX) {
        r->overlong = 1;
        return 0;
    }
    r->buf[r->len++] = (char)c;
    return 0;
}

static const char hexd[] = "0123456789ABCDEF";

static size_t format(const lm_frame *f, int ts_on, uint16_t ts, char *buf, size_t len)
{
    if (!f || !buf || len < LM_SL_LINE_MAX + 2 || f->dlc > 8) {
        return 0;
    }
    int ext = (f->flags & LM_FRAME_EXT) != 0;
    int rtr = (f->flags & LM_FRAME_RTR) != 0;
    if (f->id > (ext ? 0x1FFFFFFFu : 0x7FFu)) {
        return 0;
    }
    size_t n = 0;
    buf[n++] = ext ? (rtr ? 'R' : 'T') : (rtr ? 'r' : 't');
    int idn = ext ? 8 : 3;
    for (int i = idn - 1; i >= 0; i--) {
        buf[n++] = hexd[(f->id >> (4 * i)) & 0xFu];
    }
    buf[n++] = (char)('0' + f->dlc);
    if (!rtr) {
        for (int i = 0; i < f->dlc; i++) {
            buf[n++] = hexd[f->data[i] >> 4];
            buf[n++] = hexd[f->data[i] & 0xFu];
        }
    }
    if (ts_on) {
        for (int i = 3; i >= 0; i--) {
            buf[n++] = hexd[(ts >> (4 * i)) & 0xFu];
        }
    }
    buf[n++] = '\r';
    buf[n] = '\0';
    return n;
}

size_t lm_sl_format_frame(const lm_frame *f, char *buf, size_t len)
{
    return format(f, 0, 0, buf, len);
}

size_t lm_sl_format_frame_ts(const lm_frame *f, uint16_t ts, char *buf, size_t len)
{
    return format(f, 1, ts, buf, len);
}
