/*
 * lm_slcan.h: the SLCAN (Lawicel CANUSB) ASCII protocol, as pure functions:
 * a byte-at-a-time line reader that classifies what it reads, and the
 * formatting of frames and commands. Used by the PC's SLCAN transport
 * (lm_slcan_port.c, the adapter's host side) and by the simulator's
 * emulated adapter (host/simulator/sim_labmate.c, the adapter's side).
 *
 * Lines end with CR (0x0D). An adapter answers a command it accepted with
 * CR (`z` CR / `Z` CR for a transmitted standard / extended frame, `Fxx`
 * CR for the status flags), and one it refused with BEL (0x07) alone.
 *
 *   tIIILDD..[SSSS]   standard data frame: 3 hex id (<= 7FF), DLC 0..8,
 *                     2 hex per byte, optional 4-hex timestamp (ms, Z1)
 *   TIIIIIIIILDD..    extended (29-bit id, <= 1FFFFFFF)
 *   rIIIL / RIIIIIIIIL  remote frames (no data)
 *   Sn                bitrate n: 0 10k, 1 20k, 2 50k, 3 100k, 4 125k,
 *                     5 250k, 6 500k, 7 800k, 8 1M
 *   O / L / C         open / open listen-only / close the channel
 *   F / Fxx           read the status flags / the answer (hex flags)
 *   V / Vhhss, N / Nxxxx  version, serial number
 *   Zn                timestamps off (0) or on (1)
 * Hex digits are accepted in either case and written in upper case.
 *
 * Status flags (Lawicel, as an SJA1000 reports them): 0x01 receive FIFO
 * full, 0x02 transmit FIFO full, 0x04 error warning, 0x08 data overrun,
 * 0x20 error passive, 0x40 arbitration lost, 0x80 bus error.
 */
#ifndef LM_SLCAN_H
#define LM_SLCAN_H

#include <stddef.h>
#include <stdint.h>

#include "hal/labmate/lm_codec.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The longest valid line without its CR: T + 8 id + DLC + 16 data + 4 timestamp. */
#define LM_SL_LINE_MAX 30

#define LM_SL_CR '\r'
#define LM_SL_BEL '\a'

#define LM_SL_FLAG_RX_FULL 0x01
#define LM_SL_FLAG_TX_FULL 0x02
#define LM_SL_FLAG_WARNING 0x04
#define LM_SL_FLAG_OVERRUN 0x08
#define LM_SL_FLAG_PASSIVE 0x20
#define LM_SL_FLAG_ARB_LOST 0x40
#define LM_SL_FLAG_BUS_ERROR 0x80

typedef enum {
    LM_SL_FRAME = 1, /* a CAN frame: t T r R */
    LM_SL_OK,        /* an empty line: a command accepted */
    LM_SL_TX_OK,     /* z or Z: a frame accepted for transmission */
    LM_SL_STATUS,    /* Fxx: the status flags */
    LM_SL_VERSION,   /* Vxxxx */
    LM_SL_SERIAL,    /* Nxxxx */
    LM_SL_ERROR,     /* BEL: a command refused */
    LM_SL_COMMAND,   /* a command to an adapter: S, O, L, C, F, V, N, Z (frames are LM_SL_FRAME) */
    LM_SL_BAD,       /* a malformed line, dropped; why says what was wrong */
} lm_sl_kind;

typedef struct {
    lm_sl_kind kind;
    lm_frame frame;      /* FRAME */
    int has_timestamp;   /* FRAME: a timestamp followed the data */
    uint16_t timestamp;  /* FRAME: ms, 0..0xFFFF */
    uint8_t status;      /* STATUS: the flags */
    char cmd;            /* COMMAND: the letter */
    int arg;             /* COMMAND: S's and Z's digit, otherwise -1 */
    char text[LM_SL_LINE_MAX + 1]; /* VERSION, SERIAL: what follows the letter */
    const char *why;     /* BAD: a static description */
} lm_sl_event;

/* A line reader: bytes in, events out (docs/labmate-can.md, "The line
 * rule"). A line ends with CR. A line holding any control byte (a LF, a
 * BEL, a NUL, ...) or non-ASCII byte, or longer than LM_SL_LINE_MAX, is
 * dropped whole up to and including its CR (one BAD event). LFs before
 * the first byte of a line are ignored (CR LF endings). A BEL at the start
 * of a line is an answer of its own (ERROR). The line right after a line
 * dropped for its own content is dropped too when it could be that line's
 * tail split off by a noise CR: an empty line or one starting with a hex
 * digit (C, F, Fxx). */
typedef struct {
    char buf[LM_SL_LINE_MAX];
    size_t len;
    int overlong;  /* the line in progress is being dropped */
    int bad_byte;  /* the line in progress holds a control or non-ASCII byte */
    int after_bad; /* the last line was dropped for its content */
    uint32_t n_bad;     /* BAD lines so far */
    uint32_t n_lines;   /* lines (and BELs) so far */
} lm_sl_reader;

void lm_sl_reader_init(lm_sl_reader *r);
/* One byte: 1 when it completed an event (*ev filled), else 0. */
int lm_sl_feed(lm_sl_reader *r, uint8_t byte, lm_sl_event *ev);
/* One line without its terminator: always fills *ev (BAD when malformed)
 * and returns 0 for a good line, -1 for a BAD one. */
int lm_sl_parse_line(const char *line, size_t len, lm_sl_event *ev);

/* A frame as a line with its CR, NUL-terminated: the length written
 * (without the NUL), or 0 when the frame is invalid (id beyond 11 / 29
 * bits, DLC > 8) or buf is shorter than LM_SL_LINE_MAX + 2. */
size_t lm_sl_format_frame(const lm_frame *f, char *buf, size_t len);
/* The same with a 4-hex timestamp after the data (an adapter with Z1). */
size_t lm_sl_format_frame_ts(const lm_frame *f, uint16_t ts, char *buf, size_t len);

/* The S command digit for a bitrate in bit/s (10000 ... 1000000), or -1. */
int lm_sl_bitrate_code(uint32_t bitrate);
/* And back: 0..8 -> bit/s, else 0. */
uint32_t lm_sl_bitrate(int code);

/* Event kind name, for messages ("frame", "ok", ...). */
const char *lm_sl_kind_name(lm_sl_kind k);

#ifdef __cplusplus
}
#endif

#endif /* LM_SLCAN_H */
