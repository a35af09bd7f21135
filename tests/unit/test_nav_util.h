/* test_nav_util.h: what the controller's unit tests share (test_nav_step.c,
 * test_contract.h): a Pioneer 2DX's definition on the default rules and a
 * frame of open space. */
#ifndef TEST_NAV_UTIL_H
#define TEST_NAV_UTIL_H

#include "firmware/nav/nav.h"
#include "firmware/nav/nav_rules.h"

/* The defaults on the default rules, with the left, front and right
 * groups' sonar masks. */
static inline nav_def_t default_rules_def(uint32_t left, uint32_t front, uint32_t right)
{
    nav_def_t d;
    nav_default_def(&d);
    d.base[NAV_BG] = &nav_default_BG;
    d.base[NAV_BL] = &nav_default_BL;
    d.base[NAV_BR] = &nav_default_BR;
    d.groups.n_groups = 3;
    d.groups.sonar_mask[0] = left;
    d.groups.sonar_mask[1] = front;
    d.groups.sonar_mask[2] = right;
    return d;
}

/* A Pioneer 2DX: sonars 0,1 left, 2..5 front, 6,7 right. */
static inline nav_def_t pioneer_def(void)
{
    return default_rules_def(0x03u, 0x3Cu, 0xC0u);
}

/* Eight sonars that see nothing, at t_ms. */
static inline nav_sensors_t open_space(uint32_t t_ms)
{
    nav_sensors_t s = {0};
    s.t_ms = t_ms;
    s.n_sonar = 8;
    for (int i = 0; i < 8; i++) {
        s.sonar[i] = NAV_NO_ECHO;
    }
    return s;
}

#endif /* TEST_NAV_UTIL_H */
