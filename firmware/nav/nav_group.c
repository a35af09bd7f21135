/* nav_group.c: sensor grouping with the IR override (paper, section 2). */
#include "nav.h"

/* Shortest valid reading among the sensors selected by mask. */
static fx_q16_t nav_shortest(const fx_q16_t *r, uint8_t n, uint8_t cap, uint32_t mask)
{
    fx_q16_t best = NAV_NO_ECHO;
    uint8_t lim = n < cap ? n : cap;
    uint32_t left = lim >= 32u ? mask : mask & ((1u << lim) - 1u);
    /* Visit only the group's sensors, one turn per bit. */
    for (uint32_t turn = 0; turn < 32u && left != 0u; turn++) {
        uint32_t i = (uint32_t)__builtin_ctz(left);
        left &= left - 1u;
        best = r[i] < best ? r[i] : best;
    }
    /* A negative reading counts as 0; max(., 0) commutes with the min. */
    return best < 0 ? 0 : best;
}

fx_q16_t nav_group_range(const nav_groups_t *g, uint8_t group, const nav_sensors_t *s)
{
    if (group >= g->n_groups || group >= NAV_MAX_GROUPS) {
        return NAV_NO_ECHO;
    }
    fx_q16_t sonar = nav_shortest(s->sonar, s->n_sonar, NAV_MAX_SONARS, g->sonar_mask[group]);
    if (s->n_ir == 0u || g->ir_mask[group] == 0u) {
        return sonar; /* a robot without IR (the Pioneer) */
    }
    fx_q16_t ir = nav_shortest(s->ir, s->n_ir, NAV_MAX_IR, g->ir_mask[group]);
    /* The IR wins when it sees closer, which includes the case where the
     * sonars heard no echo (specular reflection). */
    return ir < sonar ? ir : sonar;
}
