/*
 * p2os_io.h: the byte link to a Pioneer: a serial port (termios: raw, 8N1,
 * no flow control, the given baud rate) or a TCP connection (MobileSim,
 * `./sim --p2os-tcp`, a serial-to-network bridge).
 *
 *   device "tcp:HOST:PORT"   a TCP connection (HOST a name or address)
 *   anything else            a serial device path (/dev/ttyS0, /dev/ttyUSB0,
 *                            a pseudo-terminal /dev/pts/N)
 *
 * Non-blocking file descriptors; reads wait with poll(2) up to a timeout.
 * Errors carry "DEVICE: what went wrong, what to check".
 *
 * p2os_link_open gives the same link as a byte link of hal/hal_link.h
 * (serial: "serial", TCP: "tcp"), the shape the backend drives every
 * transport through; p2os_io itself is for test clients (p2os_probe).
 */
#ifndef P2OS_IO_H
#define P2OS_IO_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "hal/hal_link.h"
#include "hal/p2os/p2os_engine.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int fd;           /* -1 when closed */
    int is_tcp;
    p2os_link_kind kind;
    char name[256];   /* the device as given */
    long baud;        /* serial: the rate set; TCP: 0 */
    int transient;    /* the last open failed in a way worth retrying: the
                         server accepted the connection and reset it */
    uint64_t bytes_in, bytes_out;
} p2os_io;

void p2os_io_init(p2os_io *io);
/* Open the device (serial: at baud, which must be one of p2os_bauds; TCP:
 * baud ignored, connect waits up to 3 s). 0, or -1 with err (and
 * io->transient set when a TCP server reset the connection it accepted). */
int p2os_io_open(p2os_io *io, const char *device, long baud, char *err, size_t errlen);
int p2os_io_is_open(const p2os_io *io);
/* Serial: change the rate (and drop what is buffered). TCP: no-op. */
int p2os_io_set_baud(p2os_io *io, long baud, char *err, size_t errlen);
/* Drop bytes received and not yet read. */
void p2os_io_flush_input(p2os_io *io);
/* Write all n bytes (waiting up to 1 s for room). 0, or -1 with err. */
int p2os_io_write(p2os_io *io, const uint8_t *b, size_t n, char *err, size_t errlen);
/* Wait up to timeout seconds (0: poll; < 0: forever) for bytes and read up
 * to n. Returns the count (> 0), 0 on timeout or EINTR, -1 on an error or
 * end of file (err says which). */
ssize_t p2os_io_read(p2os_io *io, uint8_t *b, size_t n, double timeout, char *err, size_t errlen);
/* Wait until what was written has left (serial: tcdrain), then close. */
void p2os_io_close(p2os_io *io);

/* The link on device (at baud: serial) as a hal_link. NULL with err, and
 * *transient set when retrying may help (a TCP server reset the
 * connection it accepted). *kind: a serial port, a pty or TCP. */
hal_link *p2os_link_open(const char *device, long baud, p2os_link_kind *kind, int *transient,
                         char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif /* P2OS_IO_H */
