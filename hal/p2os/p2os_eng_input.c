/* p2os_eng_input.c: what comes into the P2OS engine (p2os_engine.h), the
 * bytes, the driver's answers, link failures and time, passed to the
 * handler of the state it is in: opening (p2os_eng_open.c) or connected
 * (p2os_eng_run.c). The one file that calls both; neither calls it. */
#include "hal/p2os/p2os_engine.h"

#include "hal/p2os/p2os_eng_i.h"

void p2os_eng_linked(p2os_engine *e, double now, int ok, p2os_link_kind kind, int transient,
                     const char *why)
{
    int was = e->pending;
    e->pending = 0;
    if (was == 0) {
        return;
    }
    if (e->st == P2OS_ST_LOST) {
        eng_lost_linked(e, now, ok, why);
        return;
    }
    eng_open_linked(e, now, was, ok, kind, transient, why);
}

static void dispatch(p2os_engine *e, const p2os_packet *p, double now)
{
    switch (e->st) {
    case P2OS_ST_SYNC: eng_sync_packet(e, p, now); break;
    case P2OS_ST_WAIT_SIP: eng_wait_sip_packet(e, p, now); break;
    case P2OS_ST_RUNNING: eng_running_packet(e, p, now); break;
    case P2OS_ST_LOST: eng_lost_packet(e, p, now); break;
    default: break;
    }
}

void p2os_eng_rx(p2os_engine *e, const uint8_t *b, size_t n, double now)
{
    if (!e->link_open) {
        return;
    }
    e->stats.bytes_in += (uint64_t)n;
    size_t off = 0;
    p2os_packet p;
    for (;;) {
        while (p2os_parser_next(&e->ps, &p)) {
            dispatch(e, &p, now);
            if (!e->link_open) {
                return; /* the packet ended the link (a refused subclass) */
            }
        }
        if (off >= n) {
            break;
        }
        off += p2os_parser_feed(&e->ps, b + off, n - off);
    }
    e->stats.bad_packets = e->ps.bad_checksum + e->ps.bad_count;
    e->stats.skipped_bytes = e->ps.skipped;
}

void p2os_eng_link_failed(p2os_engine *e, double now, const char *why)
{
    /* The driver has closed it; what was queued for it is void (a STOP
     * after a failed OPEN is never sent). */
    e->link_open = 0;
    e->opn = 0;
    p2os_parser_clear(&e->ps);
    switch (e->st) {
    case P2OS_ST_SYNC:
    case P2OS_ST_LINKING:
        if (e->pending == 0 && !e->reopen) {
            eng_link_failed_opening(e, now, why);
        }
        break;
    case P2OS_ST_WAIT_SIP:
        eng_fail(e, "%s", why);
        eng_open_failed(e, HAL_ERR_IO);
        break;
    case P2OS_ST_RUNNING:
    case P2OS_ST_LOST: eng_link_down(e, now, why); break;
    default: break;
    }
}

void p2os_eng_poll(p2os_engine *e, double now)
{
    switch (e->st) {
    case P2OS_ST_LINKING:
        if (e->reopen && now >= e->deadline) {
            e->reopen = 0;
            eng_ask_link(e, P2OS_OP_OPEN, e->n_order > 0 ? e->order[e->rate_k > 0 ? e->rate_k - 1 : 0]
                                                      : e->o.baud);
        }
        break;
    case P2OS_ST_SYNC:
        if (now >= e->deadline) {
            eng_sync_deadline(e, now);
        }
        break;
    case P2OS_ST_WAIT_SIP: eng_wait_sip_poll(e, now); break;
    case P2OS_ST_RUNNING:
    case P2OS_ST_LOST: eng_service(e, now); break;
    default: break;
    }
}

double p2os_eng_wake(const p2os_engine *e)
{
    switch (e->st) {
    case P2OS_ST_LINKING: return e->reopen ? e->deadline : 1e300;
    case P2OS_ST_SYNC: return e->deadline;
    case P2OS_ST_WAIT_SIP:
        return e->reopened ? e->t_open + e->o.open_timeout : e->t_open + e->o.open_timeout / 2;
    case P2OS_ST_RUNNING:
    case P2OS_ST_LOST: return eng_service_wake(e);
    default: return 1e300;
    }
}
