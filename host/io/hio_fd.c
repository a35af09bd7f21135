/* hio_fd.c: poll(2) for one descriptor's input (hio_fd.h). */
#include "host/io/hio_fd.h"

#include <errno.h>
#include <poll.h>

int hio_wait_in(int fd, double timeout)
{
    struct pollfd pfd = {fd, POLLIN, 0};
    int ms = timeout < 0 ? -1 : (int)(timeout * 1000.0 + 0.999);
    int pr = poll(&pfd, 1, ms);
    if (pr < 0) {
        return errno == EINTR ? 0 : -1;
    }
    return pr > 0;
}
