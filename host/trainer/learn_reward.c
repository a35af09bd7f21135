/* learn_reward.c: a learning step's reward (learn_reward.h, docs/trainer.md
 * "The reward"). */
#include <stdint.h>

#include "host/trainer/learn_reward.h"

/* How far a reading is from the band [near, far]; -1 for no echo. */
static int64_t band_error(fx_q16_t r, const lcs_reward_def_t *d)
{
    if (r == NAV_NO_ECHO) {
        return -1;
    }
    if (r < d->wall_near_m) {
        return (int64_t)d->wall_near_m - r;
    }
    if (r > d->wall_far_m) {
        return (int64_t)r - d->wall_far_m;
    }
    return 0;
}

fx_q16_t learn_reward(const learn_def_t *def, const learn_outcome_t *x)
{
    if (x->o.collision != 0u) {
        return 0;
    }
    lcs_reward_def_t plain = def->reward;
    plain.speed_weight = 0;
    lcs_reward_def_t speed = def->reward;
    speed.goal_reward = 0;
    speed.wall_reward = 0;
    fx_q16_t unit = learn_unit_reward(def);
    fx_q16_t r = lcs_reward(&plain, def->base, &x->o);
    if (def->shaping != 0) {
        if (x->near_after_m != NAV_NO_ECHO && x->near_after_m < def->danger_m) {
            /* Too close to something: only getting away from it earns. */
            int64_t grew = x->near_before_m == NAV_NO_ECHO
                               ? INT64_MIN / 2
                               : (int64_t)x->near_after_m - x->near_before_m;
            r = grew >= def->reward.min_progress_m ? unit
                : grew <= -(int64_t)def->reward.min_progress_m ? -unit : 0;
        } else if (def->base == NAV_BG) {
            int64_t per = def->shaping == LEARN_SHAPING_VMG ? x->reach_m : x->travel_m;
            if (r > 0 && per > 0) {
                int64_t gain = (int64_t)x->o.goal_dist_before_m - x->o.goal_dist_after_m;
                gain = gain > per ? per : gain;
                r = (fx_q16_t)((int64_t)r * gain / per);
            }
            int64_t b0 = x->bearing_before_deg < 0 ? -(int64_t)x->bearing_before_deg
                                                   : x->bearing_before_deg;
            int64_t b1 = x->bearing_after_deg < 0 ? -(int64_t)x->bearing_after_deg
                                                  : x->bearing_after_deg;
            if (b1 <= b0 - (int64_t)(LEARN_TURN_PROGRESS_DEG * 65536.0) && r < unit) {
                r = unit;
            }
        } else if (def->base != NAV_BG && x->front_m < def->reward.wall_near_m) {
            r = 0; /* heading into something: no wall following */
        } else if (def->base != NAV_BG && r == 0 && x->o.v >= def->reward.forward_min) {
            /* Out of the band: getting back towards it earns. */
            fx_q16_t wall = def->base == NAV_BL ? x->o.left_m : x->o.right_m;
            int64_t e1 = band_error(wall, &def->reward);
            int64_t e0 = band_error(x->wall_before_m, &def->reward);
            if (e1 > 0 && e0 > 0 && e1 <= e0 - def->reward.min_progress_m) {
                r = unit;
            }
        }
        if (def->shaping == LEARN_SHAPING_CENTRED && !(x->near_after_m != NAV_NO_ECHO && x->near_after_m < def->danger_m)) {
            r = (fx_q16_t)(2 * (int64_t)r - unit); /* centred: a step that misses costs */
        }
    }
    return fx_q16_add(r, lcs_reward(&speed, def->base, &x->o));
}
