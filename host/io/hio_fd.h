/* hio_fd.h: waiting for input on a file descriptor, the one wait every
 * backend's driver and emulator loop makes between protocol steps. */
#ifndef HIO_FD_H
#define HIO_FD_H

#ifdef __cplusplus
extern "C" {
#endif

/* Wait up to timeout s (0: just look; < 0: for ever) until fd has input
 * (or a hang-up or error, which the next read reports). 1 then, 0 when the
 * time ran out or a signal came (the caller looks at its stop flag), -1
 * when poll itself failed (errno). */
int hio_wait_in(int fd, double timeout);

#ifdef __cplusplus
}
#endif

#endif /* HIO_FD_H */
