/*
 * hal_link.h: the one transport interface through which every robot
 * backend reaches its robot, whatever carries the bytes:
 *
 *   byte links (unit 0)        a serial port or a TCP connection: the
 *                              Pioneer's P2OS (hal/p2os/p2os_io.h)
 *   frame links (unit > 0)     SocketCAN or an SLCAN adapter: the
 *                              Labmate's CAN bus, lm_frames
 *                              (hal/labmate/lm_transport.h)
 *
 * A backend's protocol engine (p2os_engine.h, lm_engine.h) never sees a
 * link: its driver (hal_p2os.c, hal_labmate.c) moves what the engine asks
 * for through one of these, and what arrives into the engine. One thread;
 * every call is non-blocking except where it says so.
 */
#ifndef HAL_LINK_H
#define HAL_LINK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* How well the link is, most severe last. CAN's error states map onto it
 * (lm_bus_state); a byte link cannot tell (UNKNOWN) until it fails. */
typedef enum {
    HAL_LINK_UNKNOWN = 0, /* the transport cannot tell */
    HAL_LINK_ACTIVE,      /* all well (CAN: error active) */
    HAL_LINK_WARNING,     /* working, errors counted (CAN: counters above 96) */
    HAL_LINK_PASSIVE,     /* degraded (CAN: error passive, counters above 127) */
    HAL_LINK_OFF,         /* no longer takes part (CAN: bus off) */
} hal_link_state;

typedef struct hal_link hal_link;
struct hal_link {
    const char *name; /* "serial", "tcp", "socketcan", "slcan" */
    int fd;           /* poll it for POLLIN */
    size_t unit;      /* 0: a byte stream; else the size of the one frame
                         each send takes and each recv gives */
    /* Send n bytes (a byte link writes them all, waiting up to 1 s for
     * room) or one frame (a frame link queues it; one that cannot be
     * queued now is dropped and counted in n_dropped). 0, or -1 when the
     * link failed (err). */
    int (*send)(hal_link *t, const void *data, size_t n);
    /* What is waiting: the bytes read (up to cap) or one frame (unit); 0
     * when nothing is; -1 when the link failed or the other end closed it
     * (err). */
    long (*recv)(hal_link *t, void *buf, size_t cap);
    /* Periodic work at time now (s, the caller's monotonic clock): status
     * polling, pending output. 0, or -1 (the link failed). */
    int (*tick)(hal_link *t, double now);
    hal_link_state (*state)(hal_link *t);
    /* A serial line: another rate (what is buffered is dropped). 0, or -1
     * (err). NULL for links without a rate. */
    int (*set_rate)(hal_link *t, long baud);
    /* Forget what arrived and was not read. */
    void (*drop_input)(hal_link *t);
    /* Let what was sent leave (bounded), close, free t. */
    void (*close)(hal_link *t);
    char err[512];
    char state_why[128]; /* what the last state change was based on */
    uint64_t n_sent, n_received, n_dropped, n_bad;
};

#ifdef __cplusplus
}
#endif

#endif /* HAL_LINK_H */
