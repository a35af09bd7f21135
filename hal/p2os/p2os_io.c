/* p2os_io.c: serial (termios) and TCP links to a Pioneer (p2os_io.h). */
#include "hal/p2os/p2os_io.h"

#include <errno.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>
#include "host/io/hio_clock.h"
#include "host/io/hio_serial.h"

void p2os_io_init(p2os_io *io)
{
    memset(io, 0, sizeof *io);
    io->fd = -1;
}

int p2os_io_is_open(const p2os_io *io)
{
    return io->fd >= 0;
}

static int set_err(char *err, size_t len, const char *fmt, const char *a, const char *b)
{
    if (err && len) {
        snprintf(err, len, fmt, a, b);
    }
    return -1;
}

/* What went wrong setting up the line, in this backend's words. */
static int serial_fail(const char *name, hio_serial_err why, long baud, char *err, size_t errlen)
{
    if (why == HIO_SER_OPEN) {
        const char *hint = errno == ENOENT ? "; is the adapter plugged in and the name right?"
                           : errno == EACCES ? "; add yourself to the dialout group"
                           : errno == EBUSY ? "; another program has it open" : "";
        char what[160];
        snprintf(what, sizeof what, "%s%s", strerror(errno), hint);
        return set_err(err, errlen, "%s: cannot open: %s", name, what);
    }
    if (why == HIO_SER_NOTTY) {
        return set_err(err, errlen, "%s: not a serial port (%s); expected a tty such as /dev/ttyS0 or "
                       "tcp:HOST:PORT", name, strerror(errno));
    }
    if (why == HIO_SER_RATE || !p2os_baud_ok(baud)) {
        char b[32];
        snprintf(b, sizeof b, "%ld", baud);
        return set_err(err, errlen, "%s: baud rate %s not supported; expected 9600, 19200, 38400, "
                       "57600 or 115200", name, b);
    }
    return set_err(err, errlen, "%s: cannot configure the serial port: %s", name, strerror(errno));
}

static int tcp_open(p2os_io *io, const char *spec, char *err, size_t errlen)
{
    char host[256];
    const char *colon = strrchr(spec, ':');
    if (colon == NULL || colon == spec || colon[1] == '\0' || (size_t)(colon - spec) >= sizeof host) {
        return set_err(err, errlen, "%s: expected tcp:HOST:PORT, e.g. tcp:localhost:8101%s",
                       io->name, "");
    }
    memcpy(host, spec, (size_t)(colon - spec));
    host[colon - spec] = '\0';
    if (host[0] == '[' && host[strlen(host) - 1] == ']') {
        memmove(host, host + 1, strlen(host));
        host[strlen(host) - 1] = '\0';
    }
    const char *port = colon + 1;
    struct addrinfo hints, *res = NULL;
    memset(&hints, 0, sizeof hints);
    hints.ai_family = AF_UNSPEC;
    hints.ai_socktype = SOCK_STREAM;
    int g = getaddrinfo(host, port, &hints, &res);
    if (g != 0) {
        return set_err(err, errlen, "%s: cannot resolve the address: %s", io->name, gai_strerror(g));
    }
    int last_errno = 0;
    for (struct addrinfo *ai = res; ai != NULL; ai = ai->ai_next) {
        int fd = socket(ai->ai_family, ai->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, ai->ai_protocol);
        if (fd < 0) {
            last_errno = errno;
            continue;
        }
        int rc = connect(fd, ai->ai_addr, ai->ai_addrlen);
        if (rc != 0 && errno == EINPROGRESS) {
            struct pollfd pfd = {fd, POLLOUT, 0};
            int pr;
            do {
                pr = poll(&pfd, 1, 3000);
            } while (pr < 0 && errno == EINTR);
            int soerr = 0;
            socklen_t sl = sizeof soerr;
            if (pr == 1 && getsockopt(fd, SOL_SOCKET, SO_ERROR, &soerr, &sl) == 0 && soerr == 0) {
                rc = 0;
            } else {
                errno = pr == 0 ? ETIMEDOUT : (soerr ? soerr : errno);
            }
        }
        if (rc == 0) {
            int one = 1;
            setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
            io->fd = fd;
            io->is_tcp = 1;
            io->kind = P2OS_LINK_TCP;
            io->baud = 0;
            freeaddrinfo(res);
            return 0;
        }
        last_errno = errno;
        close(fd);
    }
    freeaddrinfo(res);
    /* A server that accepted and at once dropped the connection (MobileSim
     * may): it is there, so trying again may work; refused is not. */
    io->transient = last_errno == ECONNRESET || last_errno == ECONNABORTED || last_errno == EPIPE;
    return set_err(err, errlen, "%s: cannot connect: %s; is the robot server (MobileSim, or "
                   "./sim --p2os-tcp) listening there?", io->name, strerror(last_errno));
}

int p2os_io_open(p2os_io *io, const char *device, long baud, char *err, size_t errlen)
{
    p2os_io_init(io);
    if (device == NULL || device[0] == '\0') {
        return set_err(err, errlen, "%sno device: expected a serial port (/dev/ttyS0) or "
                       "tcp:HOST:PORT%s", "", "");
    }
    snprintf(io->name, sizeof io->name, "%s", device);
    if (strncmp(device, "tcp:", 4) == 0) {
        return tcp_open(io, device + 4, err, errlen);
    }
    hio_serial_err why = HIO_SER_RATE;
    int fd = p2os_baud_ok(baud) ? hio_serial_open(device, baud, &why) : -1;
    if (fd < 0) {
        return serial_fail(device, why, baud, err, errlen);
    }
    io->fd = fd;
    io->is_tcp = 0;
    io->kind = hio_is_pty(fd) ? P2OS_LINK_PTY : P2OS_LINK_SERIAL;
    io->baud = baud;
    /* Keep other programs off the port while we drive. */
    (void)ioctl(fd, TIOCEXCL);
    return 0;
}

int p2os_io_set_baud(p2os_io *io, long baud, char *err, size_t errlen)
{
    if (io->fd < 0) {
        return set_err(err, errlen, "%s: not open%s", io->name, "");
    }
    if (io->is_tcp) {
        return 0;
    }
    hio_serial_err why = HIO_SER_RATE;
    if (!p2os_baud_ok(baud) || hio_serial_setup(io->fd, baud, &why) != 0) {
        return serial_fail(io->name, why, baud, err, errlen);
    }
    io->baud = baud;
    return 0;
}

void p2os_io_flush_input(p2os_io *io)
{
    if (io->fd < 0) {
        return;
    }
    if (!io->is_tcp) {
        tcflush(io->fd, TCIFLUSH);
    }
    uint8_t junk[256];
    while (read(io->fd, junk, sizeof junk) > 0) {
    }
}

int p2os_io_write(p2os_io *io, const uint8_t *b, size_t n, char *err, size_t errlen)
{
    if (io->fd < 0) {
        return set_err(err, errlen, "%s: not open%s", io->name, "");
    }
    size_t done = 0;
    double give_up = hio_now() + 1.0;
    while (done < n) {
        ssize_t w = io->is_tcp ? send(io->fd, b + done, n - done, MSG_NOSIGNAL)
                               : write(io->fd, b + done, n - done);
        if (w > 0) {
            done += (size_t)w;
            io->bytes_out += (uint64_t)w;
            continue;
        }
        if (w < 0 && errno == EINTR) {
            continue;
        }
        if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            double left = give_up - hio_now();
            if (left <= 0) {
                return set_err(err, errlen, "%s: write: the link does not take data (output "
                               "blocked for 1 s)%s", io->name, "");
            }
            struct pollfd pfd = {io->fd, POLLOUT, 0};
            (void)poll(&pfd, 1, (int)(left * 1000.0) + 1);
            continue;
        }
        return set_err(err, errlen, "%s: write: %s", io->name, w < 0 ? strerror(errno) : "nothing written");
    }
    return 0;
}

ssize_t p2os_io_read(p2os_io *io, uint8_t *b, size_t n, double timeout, char *err, size_t errlen)
{
    if (io->fd < 0) {
        set_err(err, errlen, "%s: not open%s", io->name, "");
        return -1;
    }
    struct pollfd pfd = {io->fd, POLLIN, 0};
    int ms = timeout < 0 ? -1 : (int)(timeout * 1000.0 + 0.999);
    int pr = poll(&pfd, 1, ms);
    if (pr < 0) {
        if (errno == EINTR) {
            return 0;
        }
        set_err(err, errlen, "%s: poll: %s", io->name, strerror(errno));
        return -1;
    }
    if (pr == 0) {
        return 0;
    }
    ssize_t r = read(io->fd, b, n);
    if (r > 0) {
        io->bytes_in += (uint64_t)r;
        return r;
    }
    if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
        return 0;
    }
    if (r == 0) {
        set_err(err, errlen, "%s: the other end closed the link%s", io->name,
                io->is_tcp ? " (connection closed)" : " (hang-up)");
    } else {
        set_err(err, errlen, "%s: read: %s", io->name, strerror(errno));
    }
    return -1;
}

void p2os_io_close(p2os_io *io)
{
    if (io->fd >= 0) {
        if (!io->is_tcp) {
            hio_serial_drain(io->fd); /* let STOP and CLOSE leave */
        }
        close(io->fd);
    }
    io->fd = -1;
}

/* ---- the link as a hal_link ---- */

typedef struct {
    hal_link t; /* first: the public part */
    p2os_io io;
} bytelink;

static int bl_send(hal_link *t, const void *data, size_t n)
{
    bytelink *b = (bytelink *)t;
    if (p2os_io_write(&b->io, data, n, t->err, sizeof t->err) != 0) {
        return -1;
    }
    t->n_sent += n;
    return 0;
}

static long bl_recv(hal_link *t, void *buf, size_t cap)
{
    bytelink *b = (bytelink *)t;
    ssize_t r = p2os_io_read(&b->io, buf, cap, 0.0, t->err, sizeof t->err);
    if (r > 0) {
        t->n_received += (uint64_t)r;
    }
    return (long)r;
}

static int bl_tick(hal_link *t, double now)
{
    (void)t;
    (void)now;
    return 0;
}

static hal_link_state bl_state(hal_link *t)
{
    (void)t;
    return HAL_LINK_UNKNOWN;
}

static int bl_set_rate(hal_link *t, long baud)
{
    bytelink *b = (bytelink *)t;
    return p2os_io_set_baud(&b->io, baud, t->err, sizeof t->err);
}

static void bl_drop_input(hal_link *t)
{
    p2os_io_flush_input(&((bytelink *)t)->io);
}

static void bl_close(hal_link *t)
{
    if (t != NULL) {
        p2os_io_close(&((bytelink *)t)->io);
        free(t);
    }
}

hal_link *p2os_link_open(const char *device, long baud, p2os_link_kind *kind, int *transient,
                         char *err, size_t errlen)
{
    *transient = 0;
    bytelink *b = calloc(1, sizeof *b);
    if (b == NULL) {
        set_err(err, errlen, "%s: out of memory%s", device, "");
        return NULL;
    }
    if (p2os_io_open(&b->io, device, baud, err, errlen) != 0) {
        *transient = b->io.transient;
        free(b);
        return NULL;
    }
    *kind = b->io.kind;
    b->t.name = b->io.is_tcp ? "tcp" : "serial";
    b->t.fd = b->io.fd;
    b->t.unit = 0;
    b->t.send = bl_send;
    b->t.recv = bl_recv;
    b->t.tick = bl_tick;
    b->t.state = bl_state;
    b->t.set_rate = b->io.is_tcp ? NULL : bl_set_rate;
    b->t.drop_input = bl_drop_input;
    b->t.close = bl_close;
    return &b->t;
}
