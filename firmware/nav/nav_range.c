/* nav_range.c: the adaptive range of the Distance variable. When the left
 * and right groups both read less than half of l_max for narrow_ms, l_max
 * is halved (finer steering in corridors); it is restored as soon as
 * either side opens up again. */
#include "nav.h"

fx_q16_t nav_range_update(nav_range_t *r, const nav_def_t *d, fx_q16_t left, fx_q16_t right,
                          uint32_t dt_ms)
{
    fx_q16_t full = d->range_max_m;
    fx_q16_t half = full / 2;
    if (d->adapt_range == 0u) {
        r->narrow_for_ms = 0;
        r->halved = 0;
        return full;
    }
    if (left < half && right < half) {
        /* Saturating at UINT16_MAX: narrow_ms is a uint16_t, so a time
         * that reached it stays there. */
        uint32_t room = UINT16_MAX - (uint32_t)r->narrow_for_ms;
        r->narrow_for_ms = dt_ms >= room ? UINT16_MAX : (uint16_t)(r->narrow_for_ms + dt_ms);
        if (r->narrow_for_ms >= d->narrow_ms) {
            r->halved = 1;
        }
    } else {
        r->narrow_for_ms = 0;
        r->halved = 0;
    }
    return r->halved != 0u ? half : full;
}
