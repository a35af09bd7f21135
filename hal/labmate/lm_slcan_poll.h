/*
 * lm_slcan_poll.h: the SLCAN adapter's status poll (F) as a pure state
 * machine on the caller's clock, so that tests drive it with a fake one;
 * lm_slcan_port.c sends the F lines and hands it the answers.
 *
 * One F is outstanding at a time. A status line (Fxx) counts only as the
 * answer to the outstanding F: exactly one per F sent; one that comes when
 * none is outstanding (a second answer, one nobody asked for, a tail of a
 * line split by noise) is ignored and counted. An F unanswered for
 * LM_SLP_TIMEOUT is no longer outstanding (counted; not a refusal), and the
 * poll goes on. LM_SLP_MAX_REFUSALS refusals (BEL) in a row end the
 * polling for the session; an answer resets the count. The F sent at open
 * is the first poll: the next one is due LM_SLP_PERIOD after the first
 * tick.
 *
 * The state: error passive while the flags said 0x20 within the last
 * LM_SLP_PASSIVE_HOLD (a Lawicel clears its flags when they are read);
 * warning for 0x04, 0x08, 0x80; active otherwise; unknown when polling has
 * ended, or before the first answer, or when the last answer is older than
 * LM_SLP_STALE.
 */
#ifndef LM_SLCAN_POLL_H
#define LM_SLCAN_POLL_H

#include <stdint.h>

#include "hal/labmate/lm_transport.h"

#ifdef __cplusplus
extern "C" {
#endif

#define LM_SLP_PERIOD 0.2        /* s between polls */
#define LM_SLP_TIMEOUT 0.5       /* s an F stays outstanding without an answer */
#define LM_SLP_PASSIVE_HOLD 1.0  /* s error passive is held after it was read */
#define LM_SLP_STALE 1.0         /* s after the last answer the flags no longer count */
#define LM_SLP_MAX_REFUSALS 3    /* refusals in a row that end the polling */

typedef struct {
    int polling;      /* F is polled (fewer than MAX_REFUSALS refusals in a row) */
    int started;      /* the first tick has come: the clock is the caller's */
    int outstanding;  /* an F was sent and neither answered nor refused */
    double sent_at;   /* the outstanding F */
    double next;      /* the next poll is due */
    int refused_run;  /* refusals in a row */
    int have_flags;
    uint8_t flags;    /* the last answer's */
    double last_answer;
    int open_answered, open_passive; /* the F at open, before the clock ran */
    double passive_until;
    uint32_t n_polls, n_answers, n_unsolicited, n_timeouts, n_refusals;
} lm_sl_poll;

void lm_slp_init(lm_sl_poll *p);
/* The F sent at open: rc 1 answered with flags, 0 refused (BEL), -1 no
 * answer. */
void lm_slp_open(lm_sl_poll *p, int rc, uint8_t flags);
/* Time now: 1 when an F is to be sent now (it is then outstanding), else
 * 0. *expired (may be NULL) is 1 when an outstanding F has just gone
 * unanswered for LM_SLP_TIMEOUT: the caller forgets it. */
int lm_slp_tick(lm_sl_poll *p, double now, int *expired);
/* A status line read at now: 1 taken as the answer to the outstanding F,
 * 0 ignored (no F outstanding). */
int lm_slp_status(lm_sl_poll *p, uint8_t flags, double now);
/* The outstanding F was refused (BEL). */
void lm_slp_refused(lm_sl_poll *p);
/* The bus state at now, with what it rests on in why. */
lm_bus_state lm_slp_state(const lm_sl_poll *p, double now, char *why, size_t len);

#ifdef __cplusplus
}
#endif

#endif /* LM_SLCAN_POLL_H */
