/*
 * lm_transport.h: how the PC reaches the Labmate's CAN bus. Two transports
 * move the same lm_frames:
 *
 *   socketcan:IFACE[,bitrate=B]   a raw CAN socket (PF_CAN, SOCK_RAW,
 *                                 CAN_RAW) on a Linux CAN interface (can0,
 *                                 vcan0), receive filters for the Labmate's
 *                                 frames, bus state from error frames and
 *                                 libsocketcan (lm_socketcan.c)
 *   slcan:DEVICE[,bitrate=B]      an SLCAN (Lawicel) USB-CAN adapter on a
 *                                 serial device (lm_slcan_port.c)
 *
 * A bare interface name ("can0") means socketcan, a path ("/dev/ttyACM0")
 * slcan. B is the CAN bitrate in bit/s (default 500000; "500k" and "1M"
 * are accepted); the serial speed of an SLCAN adapter is fgctl's --baud
 * (default 115200; USB CDC adapters ignore it).
 *
 * A transport is a hal_link (hal/hal_link.h) that moves lm_frames; it is
 * non-blocking: the caller polls fd for input and calls recv until it
 * returns 0. One thread.
 */
#ifndef LM_TRANSPORT_H
#define LM_TRANSPORT_H

#include <stddef.h>
#include <stdint.h>

#include "hal/hal_link.h"
#include "hal/labmate/lm_codec.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LM_DEFAULT_BITRATE 500000u
#define LM_DEFAULT_BAUD 115200L
#define LM_PATH_MAX 256

/* The CAN controller's error state: hal_link_state in CAN's words. */
typedef hal_link_state lm_bus_state;
#define LM_BUS_UNKNOWN HAL_LINK_UNKNOWN /* the transport cannot tell (vcan, an SLCAN adapter without F) */
#define LM_BUS_ACTIVE HAL_LINK_ACTIVE   /* error active: all well */
#define LM_BUS_WARNING HAL_LINK_WARNING /* error counters above 96: still working */
#define LM_BUS_PASSIVE HAL_LINK_PASSIVE /* error passive: counters above 127 */
#define LM_BUS_OFF HAL_LINK_OFF         /* bus off: the controller no longer takes part */

const char *lm_bus_state_name(lm_bus_state s); /* "error active", ... */

typedef enum { LM_LINK_SOCKETCAN = 1, LM_LINK_SLCAN = 2 } lm_link_kind;

typedef struct {
    lm_link_kind kind;
    char path[LM_PATH_MAX]; /* the interface or the serial device */
    uint32_t bitrate;       /* CAN bit/s */
    long baud;              /* SLCAN: serial speed */
} lm_link_spec;

/* Parse a device argument (see above). 0, or -1 with err
 * ("'x': what was wrong, expected what"). baud <= 0: the default. */
int lm_link_parse(const char *s, long baud, lm_link_spec *out, char *err, size_t errlen);

/* A transport is a frame link of hal_link.h: unit sizeof(lm_frame), one
 * frame per send and recv. */
typedef hal_link lm_transport;

/* Open the transport the spec names. NULL with err on failure. */
lm_transport *lm_transport_open(const lm_link_spec *spec, char *err, size_t errlen);

lm_transport *lm_socketcan_open(const lm_link_spec *spec, char *err, size_t errlen);
lm_transport *lm_slcan_open(const lm_link_spec *spec, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* LM_TRANSPORT_H */
