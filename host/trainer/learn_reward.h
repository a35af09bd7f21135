/*
 * learn_reward.h: the reward of one control step of a learning episode
 * (learn_reward.c): the classifier system's lcs_reward and the trainer's
 * shaping (docs/trainer.md).
 */
#ifndef LEARN_REWARD_H
#define LEARN_REWARD_H

#include "host/trainer/learn_def.h"

/* One step's outcome as the trainer sees it. */
typedef struct {
    lcs_outcome_t o;          /* for lcs_reward: goal distances, v, left and right ranges */
    fx_q16_t near_before_m;   /* the nearest group reading before the step, the side
                                 groups' doubled (NAV_NO_ECHO: none) */
    fx_q16_t near_after_m;    /* and after it */
    fx_q16_t wall_before_m;   /* BL/BR: the followed side's reading before the step */
    fx_q16_t bearing_before_deg; /* BG: the goal's bearing from the heading, before the step */
    fx_q16_t bearing_after_deg;  /* and after it (degrees, (-180, 180]) */
    fx_q16_t travel_m;           /* how far the robot moved over the step */
    fx_q16_t reach_m;            /* how far it could: the base's top LinVel times the
                                    control period */
    fx_q16_t front_m;            /* the front group's reading after the step */
} learn_outcome_t;

/* The reward of a step: lcs_reward, and with def->shaping:
 * (1) when the nearest reading after the step is below danger_m, in place of
 *     lcs_reward's base part: the unit reward (goal_reward for BG,
 *     wall_reward for BL/BR) if it grew by at least min_progress_m (getting
 *     away from the obstacle), minus the unit if it fell by that much, else 0;
 * (2) BG, otherwise: lcs_reward's goal_reward for progress is scaled by
 *     how directly the step went to the goal, (d_before - d_after) / travel
 *     (the cosine between the motion and the goal's direction), and the
 *     goal's bearing turning towards ahead by at least
 *     LEARN_TURN_PROGRESS_DEG earns goal_reward (turning towards the goal is
 *     getting towards it, when the goal is beside or behind): the larger;
 *     with shaping 3 (vmg) the progress is scaled by (d_before - d_after) /
 *     reach instead: the velocity made good as a share of the top speed, so
 *     that of two rules that both head for the goal the faster earns more,
 *     and a robot that circles or weaves earns less than one that drives
 *     straight at it;
 * (3) BL/BR, otherwise: lcs_reward's wall_reward only with the front clear
 *     (front reading at least wall_near_m: heading into a wall puts it in
 *     the side group's band too), and out of the band, moving forward at
 *     forward_min or more with the front clear and getting closer to the
 *     band by at least min_progress_m earns wall_reward;
 * (4) with shaping 2 (centred) only, outside the danger zone the reward r in
 *     [0, unit] becomes 2r - unit: a step that misses costs what a good one
 *     earns, so that a rule that rarely earns loses its niche.
 * Plus the speed term; 0 after a collision. */
#define LEARN_TURN_PROGRESS_DEG 0.5
fx_q16_t learn_reward(const learn_def_t *def, const learn_outcome_t *out);

#endif /* LEARN_REWARD_H */
