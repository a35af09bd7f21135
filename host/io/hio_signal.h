/*
 * hio_signal.h: the one way a host program asks to be stopped. SIGINT and
 * SIGTERM call the program's handler (which sets a flag the program's loop
 * reads; the handler must be async-signal-safe), with no flag that restarts
 * a blocked call, so that a wait returns and the loop sees the flag at once.
 */
#ifndef HIO_SIGNAL_H
#define HIO_SIGNAL_H

#ifdef __cplusplus
extern "C" {
#endif

/* on for SIGINT and SIGTERM (SIG_DFL puts the default back). */
void hio_on_stop(void (*on)(int));

#ifdef __cplusplus
}
#endif

#endif /* HIO_SIGNAL_H */
