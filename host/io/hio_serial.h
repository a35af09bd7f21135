/*
 * hio_serial.h: a serial line as both robot links use it (the Pioneer's
 * port, an SLCAN adapter) and as their emulators' pseudo-terminals are
 * set up: raw, 8N1, no flow control, non-blocking reads that return what
 * is there (VMIN = VTIME = 0).
 *
 *   hio_serial_err why;
 *   int fd = hio_serial_open("/dev/ttyUSB0", 9600, &why);   // -1: why and errno
 *   hio_serial_setup(fd, 19200, &why);                       // another rate
 *
 * The messages stay with the callers (each backend names its device and
 * what to check in its own words); this module says which step failed and
 * leaves errno as that step set it.
 */
#ifndef HIO_SERIAL_H
#define HIO_SERIAL_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    HIO_SER_OK = 0,
    HIO_SER_OPEN,  /* open(2) failed (errno) */
    HIO_SER_NOTTY, /* not a terminal: tcgetattr failed (errno) */
    HIO_SER_RATE,  /* the rate is not in hio_serial_rates */
    HIO_SER_SETUP, /* tcsetattr failed (errno) */
} hio_serial_err;

/* Every rate a line can be set to, ascending, 0-terminated:
 * 9600 .. 4000000. */
extern const long hio_serial_rates[];
int hio_serial_rate_ok(long baud);

/* An automatic rate search: first, then each other rate of `rates`
 * (0-terminated) in its order; at most max. The count written to out. */
int hio_autobaud_order(long first, const long *rates, long *out, int max);

/* Open path (read-write, no controlling tty, non-blocking, close-on-exec)
 * and set it up at baud (hio_serial_setup). The fd, or -1 with *why. */
int hio_serial_open(const char *path, long baud, hio_serial_err *why);

/* Raw 8N1 without flow control at baud, then drop what is buffered both
 * ways. 0, or -1 with *why (the line is unchanged). */
int hio_serial_setup(int fd, long baud, hio_serial_err *why);

/* The fd is a pseudo-terminal (the master or a slave, which take any rate
 * and ignore it) rather than a real serial line. */
int hio_is_pty(int fd);

/* Wait (up to 0.5 s) for what was written to leave: the last commands a
 * backend sends before it closes (STOP, CLOSE; SLCAN's C) must not be cut
 * off, and a line whose other end is gone must not hang the close. */
void hio_serial_drain(int fd);

#ifdef __cplusplus
}
#endif

#endif /* HIO_SERIAL_H */
