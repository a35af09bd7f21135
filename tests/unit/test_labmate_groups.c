/*
 * test_labmate_groups.c: the controller's sensor groups for the Labmate
 * (host/control's ctl_sectors through hal_groups_by_sector): which of the
 * 24 sonars and 12 IR sensors feed the left, front and right inputs, and
 * that ctl_nav_def accepts the robot with the built-in rules.
 *
 * Sonar i looks at 15i degrees (wrapped to (-180, 180]), IR j at 30j.
 * ctl_sectors: left 20..120, front -20..20, right -120..-20 (exclusive).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include <cmocka.h>

#include "hal/hal.h"
#include "host/control/ctl.h"
#include "hal/hal_robot.h"
#include "hal/hal_nav.h"

static void test_labmate_groups(void **state)
{
    (void)state;
    hal_robot_desc d = hal_robot_labmate();
    nav_groups_t g;
    int placed = hal_groups_by_sector(&d, ctl_sectors, HAL_N_DEFAULT_GROUPS, 1, &g);
    /* front: sonars 0, +-15 and IR 0; each side: sonars 30..120 (7) and IR 30..120 (4). */
    assert_int_equal(placed, 3 + 1 + 2 * (7 + 4));
    assert_int_equal(g.n_groups, 3);
    uint32_t front_s = (1u << 0) | (1u << 1) | (1u << 23);
    uint32_t left_s = 0, right_s = 0;
    for (int i = 2; i <= 8; i++) {
        left_s |= 1u << i;      /* 30, 45, ..., 120 */
    }
    for (int i = 16; i <= 22; i++) {
        right_s |= 1u << i;     /* -120, ..., -30 */
    }
    assert_int_equal(g.sonar_mask[HAL_GROUP_FRONT], front_s);
    assert_int_equal(g.sonar_mask[HAL_GROUP_LEFT], left_s);
    assert_int_equal(g.sonar_mask[HAL_GROUP_RIGHT], right_s);
    assert_int_equal(g.ir_mask[HAL_GROUP_FRONT], 1u << 0);
    assert_int_equal(g.ir_mask[HAL_GROUP_LEFT], (1u << 1) | (1u << 2) | (1u << 3) | (1u << 4));
    assert_int_equal(g.ir_mask[HAL_GROUP_RIGHT], (1u << 8) | (1u << 9) | (1u << 10) | (1u << 11));
    /* No sensor is in two groups; the rear (135..-135 sonars, 150..-150 IR) in none. */
    assert_int_equal(front_s & left_s, 0);
    assert_int_equal(left_s & right_s, 0);
    uint32_t rear = 0;
    for (int i = 9; i <= 15; i++) {
        rear |= 1u << i;
    }
    assert_int_equal((front_s | left_s | right_s) & rear, 0);

    ctl_rules_t rules = ctl_rules_default();
    nav_def_t def;
    char err[256];
    assert_int_equal(ctl_nav_def(&d, &rules, &def, err, sizeof err), 0);
    assert_memory_equal(&def.groups, &g, sizeof g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_labmate_groups),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
