/* learn_def.c: the bases' names and a learning run's default settings
 * (learn.h). Apart from learn.c, which runs episodes in the simulator, so
 * that what reads settings (learn_pop.c, its fuzz target) needs no
 * simulator. */
#include <string.h>

#include "host/trainer/learn.h"

static const char *const base_names[NAV_N_BASES] = {"BG", "BL", "BR"};

const char *learn_base_name(nav_base_t b)
{
    return (unsigned)b < NAV_N_BASES ? base_names[b] : "?";
}

int learn_base_of(const char *name)
{
    for (int k = 0; k < NAV_N_BASES; k++) {
        if (strcmp(name, base_names[k]) == 0) {
            return k;
        }
    }
    return -1;
}

learn_def_t learn_default_def(nav_base_t base)
{
    learn_def_t d;
    memset(&d, 0, sizeof d);
    d.base = base;
    d.lcs = lcs_default_def();
    d.episodes = base == NAV_BG ? 3000u : 1000u;
    d.time_limit = base == NAV_BG ? 120.0 : 90.0;
    d.control_dt = 0.1;
    d.jitter_m = 0.5;
    d.jitter_deg = base == NAV_BG ? 90.0 : 20.0;
    d.shaping = 1;
    d.danger_m = FX_Q16_RATIO(8, 10);
    d.reward = lcs_reward_default_def();
    d.check_every = base == NAV_BG ? 100u : 50u;
    d.check_episodes = 10;
    d.keep_best = 1;
    d.scratch = 1;
    return d;
}

const char *learn_check_name(learn_check_t c)
{
    return c == LEARN_CHECK_SUITE ? "suite" : c == LEARN_CHECK_VAL ? "val" : "train";
}
