/* hio_clock.c: CLOCK_MONOTONIC in seconds (hio_clock.h). */
#include "host/io/hio_clock.h"

#include <errno.h>
#include <time.h>

double hio_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

void hio_sleep(double s)
{
    if (!(s > 0)) {
        return;
    }
    struct timespec ts;
    ts.tv_sec = (time_t)s;
    ts.tv_nsec = (long)((s - (double)ts.tv_sec) * 1e9);
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
}
