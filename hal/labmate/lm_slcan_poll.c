/* lm_slcan_poll.c: the SLCAN status poll (lm_slcan_poll.h). */
#include "hal/labmate/lm_slcan_poll.h"

#include <stdio.h>
#include <string.h>

#include "hal/labmate/lm_slcan.h"

void lm_slp_init(lm_sl_poll *p)
{
    memset(p, 0, sizeof *p);
    p->polling = 1;
}

void lm_slp_open(lm_sl_poll *p, int rc, uint8_t flags)
{
    if (rc == 1) {
        p->open_answered = 1;
        p->have_flags = 1;
        p->flags = flags;
        p->open_passive = (flags & LM_SL_FLAG_PASSIVE) != 0;
        p->n_answers++;
    } else if (rc == 0) {
        p->refused_run = 1;
        p->n_refusals++;
    }
    p->n_polls++;
}

/* The first tick: the F at open counts as read now. */
static void start(lm_sl_poll *p, double now)
{
    p->started = 1;
    p->next = now + LM_SLP_PERIOD;
    if (p->open_answered) {
        p->last_answer = now;
    }
    p->passive_until = p->open_passive ? now + LM_SLP_PASSIVE_HOLD : now;
}

int lm_slp_tick(lm_sl_poll *p, double now, int *expired)
{
    if (expired) {
        *expired = 0;
    }
    if (!p->started) {
        start(p, now);
        return 0;
    }
    if (p->outstanding && now - p->sent_at >= LM_SLP_TIMEOUT) {
        p->outstanding = 0;
        p->n_timeouts++;
        if (expired) {
            *expired = 1;
        }
    }
    if (!p->polling || p->outstanding || now < p->next) {
        return 0;
    }
    p->outstanding = 1;
    p->sent_at = now;
    p->next = now + LM_SLP_PERIOD;
    p->n_polls++;
    return 1;
}

int lm_slp_status(lm_sl_poll *p, uint8_t flags, double now)
{
    if (!p->outstanding) {
        p->n_unsolicited++;
        return 0;
    }
    p->outstanding = 0;
    p->refused_run = 0;
    p->have_flags = 1;
    p->flags = flags;
    p->last_answer = now;
    p->n_answers++;
    if (flags & LM_SL_FLAG_PASSIVE) {
        p->passive_until = now + LM_SLP_PASSIVE_HOLD;
    }
    return 1;
}

void lm_slp_refused(lm_sl_poll *p)
{
    p->outstanding = 0;
    p->n_refusals++;
    if (++p->refused_run >= LM_SLP_MAX_REFUSALS) {
        p->polling = 0;
    }
}

lm_bus_state lm_slp_state(const lm_sl_poll *p, double now, char *why, size_t len)
{
    if (p->started && now < p->passive_until) {
        snprintf(why, len, "SLCAN status flags 0x%02X: error passive", (unsigned)p->flags);
        return LM_BUS_PASSIVE;
    }
    if (!p->polling) {
        snprintf(why, len, "the SLCAN adapter refused F %d times in a row: no status flags",
                 LM_SLP_MAX_REFUSALS);
        return LM_BUS_UNKNOWN;
    }
    if (!p->have_flags || (p->started && now - p->last_answer > LM_SLP_STALE)) {
        snprintf(why, len, "the SLCAN adapter reports no status flags");
        return LM_BUS_UNKNOWN;
    }
    snprintf(why, len, "SLCAN status flags 0x%02X", (unsigned)p->flags);
    if (p->flags & (LM_SL_FLAG_WARNING | LM_SL_FLAG_BUS_ERROR | LM_SL_FLAG_OVERRUN)) {
        return LM_BUS_WARNING;
    }
    return LM_BUS_ACTIVE;
}
