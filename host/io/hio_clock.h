/*
 * hio_clock.h: the host's one clock. Every host program, backend, test and
 * benchmark that measures or waits uses it, so there is one monotonic time
 * base (a HAL's `now`, a pty emulator's SIP period and the progress lines
 * all agree), and a protocol engine can be handed the same numbers on a
 * fake clock.
 */
#ifndef HIO_CLOCK_H
#define HIO_CLOCK_H

#ifdef __cplusplus
extern "C" {
#endif

/* Seconds on CLOCK_MONOTONIC (an arbitrary origin; never steps back). */
double hio_now(void);
/* Sleep for s seconds (nothing when s <= 0 or not a number), resuming
 * after a signal so the caller gets the whole pause. */
void hio_sleep(double s);

#ifdef __cplusplus
}
#endif

#endif /* HIO_CLOCK_H */
