/* ctl_rules.c: the controller's configuration from a robot description
 * and a rule file. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "firmware/nav/nav_rules.h"
#include "host/control/ctl.h"
#include "hal/hal_nav.h"

static const char *const ctl_base_names[NAV_N_BASES] = {"BG", "BL", "BR"};

ctl_rules_t ctl_rules_default(void)
{
    ctl_rules_t r;
    r.base[NAV_BG] = &nav_default_BG;
    r.base[NAV_BL] = &nav_default_BL;
    r.base[NAV_BR] = &nav_default_BR;
    r.file = NULL;
    return r;
}

int ctl_rules_from_file(const rb_file_t *f, const char *name, ctl_rules_t *out, char *err,
                        size_t errlen)
{
    fx_q16_t range = 0;
    for (int k = 0; k < NAV_N_BASES; k++) {
        const rb_block_t *b = rb_find_block_const(f, ctl_base_names[k]);
        if (b == NULL) {
            snprintf(err, errlen, "%s: no function block %s, expected BG, BL and BR", name,
                     ctl_base_names[k]);
            return -1;
        }
        if (b->n_inputs < 2 || strcmp(b->in[0].name, "Heading") != 0) {
            snprintf(err, errlen,
                     "%s: block %s: first input is '%s', expected Heading then the distance groups",
                     name, b->name, b->n_inputs ? b->in[0].name : "");
            return -1;
        }
        if (b->n_outputs != 2 || strcmp(b->out[0].name, "LinVel") != 0 ||
            strcmp(b->out[1].name, "RotVel") != 0) {
            snprintf(err, errlen, "%s: block %s: outputs must be LinVel and RotVel, in that order",
                     name, b->name);
            return -1;
        }
        for (int i = 1; i < b->n_inputs; i++) {
            const fz_var_t *v = &b->in[i].var;
            if (v->min != 0) {
                snprintf(err, errlen, "%s: block %s: distance input %s must start at 0", name,
                         b->name, b->in[i].name);
                return -1;
            }
            if (range == 0) {
                range = v->max;
            } else if (v->max != range) {
                snprintf(err, errlen,
                         "%s: block %s: distance input %s has range 0..%g, expected 0..%g like "
                         "the others (one l_max for the controller)",
                         name, b->name, b->in[i].name, rb_q16_to_double(v->max),
                         rb_q16_to_double(range));
                return -1;
            }
        }
        out->base[k] = &b->engine;
    }
    out->file = f;
    return 0;
}

/* The controller's sensor groups: the side groups take the +-30 degree
 * sonars of a Pioneer, so that a door's jambs, seen at an angle, do not
 * read as a wall ahead; the front group is what lies in the robot's path. */
const hal_sector ctl_sectors[HAL_N_DEFAULT_GROUPS] = {
    {20.0, 120.0},   /* left */
    {-20.0, 20.0},   /* front */
    {-120.0, -20.0}, /* right */
};

int ctl_nav_def(const hal_robot_desc *robot, const ctl_rules_t *rules, nav_def_t *out, char *err,
                size_t errlen)
{
    nav_def_t d;
    nav_default_def(&d);
    for (int k = 0; k < NAV_N_BASES; k++) {
        d.base[k] = rules->base[k];
    }
    if (hal_groups_by_sector(robot, ctl_sectors, HAL_N_DEFAULT_GROUPS, 1, &d.groups) < 0) {
        snprintf(err, errlen, "robot %s: its sensors do not fit the controller's groups",
                 robot->name);
        return -1;
    }
    d.left_group = HAL_GROUP_LEFT;
    d.right_group = HAL_GROUP_RIGHT;
    d.range_max_m = rules->base[NAV_BG]->inputs[1].max;
    d.wheel_base_m = hal_to_q16(robot->wheel_base);
    d.v_max = hal_to_q16(robot->v_safe > 0 ? robot->v_safe : robot->v_max);
    d.w_max_deg = hal_to_q16((robot->w_safe > 0 ? robot->w_safe : robot->w_max) * 180.0 / M_PI);
    d.wheel_max = hal_to_q16(robot->wheel_max);
    d.accel_max = hal_to_q16(robot->accel_max);
    d.guard = ctl_guard_def(robot);
    nav_ctrl_t probe;
    nav_status_code_t s = nav_init(&probe, &d);
    if (s != NAV_OK) {
        snprintf(err, errlen, "robot %s: %s", robot->name, nav_status_code_str(s));
        return -1;
    }
    *out = d;
    return 0;
}

int ctl_parse_on_off(const char *prog, const char *opt, const char *arg, int *off)
{
    if (strcmp(arg, "on") != 0 && strcmp(arg, "off") != 0) {
        fprintf(stderr, "%s: --%s '%s': expected on or off\n", prog, opt, arg);
        return -1;
    }
    *off = strcmp(arg, "off") == 0;
    return 0;
}
