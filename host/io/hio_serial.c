/* hio_serial.c: termios set-up, the rate table, the rate search order
 * (hio_serial.h). */
#include "host/io/hio_serial.h"

#include <errno.h>
#include <fcntl.h>
#include <stddef.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <termios.h>
#include <unistd.h>

#include "host/io/hio_clock.h"

static const struct {
    long baud;
    speed_t speed;
} rate_tab[] = {
    {9600, B9600},       {19200, B19200},     {38400, B38400},     {57600, B57600},
    {115200, B115200},   {230400, B230400},   {460800, B460800},   {500000, B500000},
    {576000, B576000},   {921600, B921600},   {1000000, B1000000}, {1152000, B1152000},
    {1500000, B1500000}, {2000000, B2000000}, {3000000, B3000000}, {4000000, B4000000},
};
#define N_RATES (sizeof rate_tab / sizeof rate_tab[0])

const long hio_serial_rates[] = {9600,    19200,   38400,   57600,   115200,  230400,
                                 460800,  500000,  576000,  921600,  1000000, 1152000,
                                 1500000, 2000000, 3000000, 4000000, 0};

static int speed_of(long baud, speed_t *out)
{
    for (size_t i = 0; i < N_RATES; i++) {
        if (rate_tab[i].baud == baud) {
            *out = rate_tab[i].speed;
            return 0;
        }
    }
    return -1;
}

int hio_serial_rate_ok(long baud)
{
    speed_t s;
    return speed_of(baud, &s) == 0;
}

int hio_autobaud_order(long first, const long *rates, long *out, int max)
{
    int n = 0;
    if (max > 0) {
        out[n++] = first;
    }
    for (int k = 0; rates != NULL && rates[k] != 0 && n < max; k++) {
        if (rates[k] != first) {
            out[n++] = rates[k];
        }
    }
    return n;
}

int hio_serial_setup(int fd, long baud, hio_serial_err *why)
{
    struct termios t;
    if (tcgetattr(fd, &t) != 0) {
        *why = HIO_SER_NOTTY;
        return -1;
    }
    speed_t sp;
    if (speed_of(baud, &sp) != 0) {
        *why = HIO_SER_RATE;
        return -1;
    }
    cfmakeraw(&t);
    t.c_cflag &= ~(tcflag_t)(CSIZE | PARENB | CSTOPB | CRTSCTS);
    t.c_cflag |= CS8 | CLOCAL | CREAD;
    t.c_iflag &= ~(tcflag_t)(IXON | IXOFF | IXANY);
    t.c_cc[VMIN] = 0;
    t.c_cc[VTIME] = 0;
    if (cfsetispeed(&t, sp) != 0 || cfsetospeed(&t, sp) != 0) {
        *why = HIO_SER_RATE;
        return -1;
    }
    if (tcsetattr(fd, TCSANOW, &t) != 0) {
        *why = HIO_SER_SETUP;
        return -1;
    }
    (void)tcflush(fd, TCIOFLUSH);
    *why = HIO_SER_OK;
    return 0;
}

int hio_serial_open(const char *path, long baud, hio_serial_err *why)
{
    int fd = open(path, O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        *why = HIO_SER_OPEN;
        return -1;
    }
    if (hio_serial_setup(fd, baud, why) != 0) {
        int e = errno;
        close(fd);
        errno = e;
        return -1;
    }
    return fd;
}

/* Linux numbers the Unix 98 pty slaves (/dev/pts/N) with majors 136..143
 * and the master multiplexer /dev/ptmx is 5:2; a symlink to either is
 * still a pty. */
int hio_is_pty(int fd)
{
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISCHR(st.st_mode)) {
        return 0;
    }
    unsigned ma = major(st.st_rdev), mi = minor(st.st_rdev);
    return (ma >= 136 && ma <= 143) || (ma == 5 && mi == 2);
}

void hio_serial_drain(int fd)
{
    for (int i = 0; i < 50; i++) {
        int pending = 0;
        if (ioctl(fd, TIOCOUTQ, &pending) != 0 || pending <= 0) {
            break;
        }
        hio_sleep(0.01);
    }
}
