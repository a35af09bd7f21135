/* hio_signal.c: SIGINT and SIGTERM to the program's stop handler (hio_signal.h). */
#include "host/io/hio_signal.h"

#include <signal.h>
#include <string.h>

void hio_on_stop(void (*on)(int))
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}
