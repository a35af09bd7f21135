/*
 * nav.h: the navigation controller of the paper (section 2): sensor
 * grouping, the adaptive Distance range, behaviour arbitration among the
 * rule bases BG, BL and BR, Mamdani inference, and differential-drive
 * wheel speeds. One call, nav_step, runs a control step.
 *
 * Units and formats (all fx_q16_t, Q15.16):
 *   distances and positions in metres, speeds in m/s, accelerations in
 *   m/s^2, angles in degrees (counter-clockwise positive, 0 = ahead),
 *   angular speeds in deg/s, times in milliseconds as uint32_t.
 *
 * The engines' variables follow one convention: input 0 is Heading (the
 * bearing of the goal relative to the robot's heading, degrees, positive
 * to the left), inputs 1..n are the distance groups in configuration
 * order; output 0 is LinVel (m/s), output 1 is RotVel (deg/s, positive
 * turns left).
 */
#ifndef NAV_H
#define NAV_H

#include <stdint.h>

#include "../fixed/fx.h"
#include "../fuzzy/fz.h"

#define NAV_MAX_SONARS 32
#define NAV_MAX_IR 16
#define NAV_MAX_GROUPS (FZ_MAX_INPUTS - 1)

/* A range reading with no echo (sonar) or nothing in sight (IR). */
#define NAV_NO_ECHO FX_Q16_MAX

typedef enum { NAV_BG = 0, NAV_BL = 1, NAV_BR = 2, NAV_N_BASES = 3 } nav_base_t;

typedef enum {
    NAV_SEL_DISTANCE = 0, /* the distance-memory selector */
    NAV_SEL_BEARING = 1,  /* the bearing selector */
    NAV_SEL_FIXED = 2,    /* no arbitration: fixed_base runs (learning mode) */
} nav_selector_t;

typedef enum {
    NAV_RUNNING = 0,
    NAV_AT_GOAL = 1, /* within goal_tolerance: the robot is stopped */
    NAV_BUMPED = 2,  /* a bumper is pressed: the robot is stopped */
} nav_status_t;

/* Which sensors make up each group: bit i of sonar_mask[g] puts sonar i in
 * group g, bit j of ir_mask[g] puts IR sensor j in it. */
typedef struct {
    uint32_t sonar_mask[NAV_MAX_GROUPS];
    uint16_t ir_mask[NAV_MAX_GROUPS];
    uint8_t n_groups; /* last: no padding after the masks (docs/firmware.md, RAM) */
} nav_groups_t;

/* The clearance guard (nav_guard.c): whatever the rule bases ask for, the
 * forward speed stays low enough to stop, at accel_max and after one control
 * period's reaction, stop_gap_m short of the nearest reading in the way (a
 * beam whose arc at its range reaches into the corridor the body, grown by
 * the side margin, sweeps straight ahead); a reading nearer than backoff_m
 * makes the robot back off; turning on the spot is always allowed. It needs
 * the beams it watches (at most NAV_GUARD_MAX_BEAMS sensors facing forward,
 * each with its beam within 90 degrees of ahead); with none it does nothing.
 *
 * Formats: a beam's position on the robot in centimetres (int8_t, Q7.0,
 * x forward from the axle, y left), the cosine and sine of its axis in
 * Q0.7 (int8_t, 127 = 0.992); a quarter of the widest beam's width (two of
 * them from the axis to an edge) as its cosine and sine in Q1.14 (int16_t).
 * The rest Q15.16 as everywhere. */
#define NAV_GUARD_MAX_BEAMS 9
#define NAV_GUARD_IR 0x80u /* in a beam's sensor: an IR index, else a sonar's */
#define NAV_GUARD_SECTORS 8 /* of the body's outline, 45 degrees each */

typedef struct {
    uint8_t sensor;   /* index into nav_sensors_t.sonar, or (| NAV_GUARD_IR) .ir */
    int8_t x_cm, y_cm; /* the transducer on the robot, Q7.0 centimetres */
    int8_t cos_q7, sin_q7; /* its axis, Q0.7 */
    uint8_t range_dm; /* its range, Q8.0 decimetres: no echo means nothing this near */
} nav_guard_beam_t;

typedef struct {
    uint8_t enabled;  /* 1 (nav_default_def); 0: the paper's controller */
    uint8_t n_beams;  /* 0..NAV_GUARD_MAX_BEAMS */
    nav_guard_beam_t beam[NAV_GUARD_MAX_BEAMS];
    int16_t cos_step_q14, sin_step_q14; /* a quarter of the widest beam, Q1.14 */
    fx_q16_t half_width_m;  /* half the body's width plus the side margin */
    fx_q16_t front_m;       /* from the axle to the front of the body */
    fx_q16_t stop_gap_m;    /* left ahead when stopped by the guard (0.2) */
    fx_q16_t backoff_m;     /* a reading in front nearer than this: back off (0.12) */
    fx_q16_t backoff_speed; /* m/s, backwards (0.1) */
    /* The body's reach when it turns on the spot: body_cm[k] is the farthest
     * the body extends from the axle between 45k - 22.5 and 45k + 22.5
     * degrees (Q8.0 cm; k = 0 ahead, 2 left, 4 behind); all 0: turning is
     * not watched. */
    uint8_t body_cm[NAV_GUARD_SECTORS];
} nav_guard_def_t;

/* The guard's short memory: the nearest readings it saw in the way, in
 * the robot's frame (Q15.0 millimetres, x forward from the axle, y left),
 * carried along by the robot's own motion, so that what comes too close to
 * be seen (the wedge between two beams, below a sonar's range) still
 * stops it; a point is forgotten when a beam that covers it reads farther,
 * when the front reaches it or it falls out beside the corridor. */
#define NAV_GUARD_MEMORY 4

typedef struct {
    uint8_t n;
    int16_t x_mm[NAV_GUARD_MEMORY], y_mm[NAV_GUARD_MEMORY];
} nav_guard_mem_t;

typedef enum {
    NAV_GUARD_FREE = 0,    /* the rules' speed stands */
    NAV_GUARD_LIMITED = 1, /* the forward speed was cut to v_limit */
    NAV_GUARD_BACKOFF = 2, /* something too near in front: backing off */
    NAV_GUARD_TURNING = 3, /* held and not turning: turning on the spot to get out
                              (nav_guard_turn_out) */
} nav_guard_state_t;

/* The configuration of a controller (Box2D style: fill with
 * nav_default_def, then change what differs). */
typedef struct {
    const fz_engine_t *base[NAV_N_BASES]; /* BG, BL, BR */
    nav_groups_t groups;
    /* The small fields side by side, so that the target packs them into
     * two words (docs/firmware.md, RAM). */
    nav_selector_t selector;
    nav_base_t fixed_base;           /* with NAV_SEL_FIXED */
    uint8_t adapt_range;             /* halve l_max in narrow places (1) */
    uint8_t left_group, right_group; /* the groups that detect "narrow" */
    uint16_t wall_timeout_steps;     /* BL/BR back to BG after this many control steps of
                                        wall following, the distance memory restarted
                                        there, the next bout on the other side and twice
                                        as long (NAV_WALL_TIMEOUT_STEPS; at most 65535,
                                        109 min at 10 Hz); 0: never (the paper) */
    uint16_t narrow_ms;              /* how long both sides must be near (2000; at most
                                        65535 ms) */
    fx_q16_t bearing_enter_deg;      /* bearing selector: to avoidance above (145) */
    fx_q16_t bearing_exit_deg;       /* bearing selector: back to BG below (45) */
    fx_q16_t memory_margin_m;        /* distance selector: growth that counts (0.05) */
    fx_q16_t leave_step_m;           /* distance selector: BL/BR back to BG when the clear
                                        way towards the goal would bring the robot this
                                        much nearer than the memorised distance (DistBug;
                                        NAV_LEAVE_STEP_M, Q15.16 m); 0: never (the paper) */
    fx_q16_t range_max_m;            /* l_max, the Distance variable's range (sensor range) */
    fx_q16_t goal_tolerance_m;       /* at the goal within this (0.2) */
    fx_q16_t wheel_base_m;           /* distance between the wheels */
    fx_q16_t v_max;                  /* |linear speed| limit, m/s */
    fx_q16_t w_max_deg;              /* |angular speed| limit, deg/s */
    fx_q16_t wheel_max;              /* |wheel speed| limit, m/s */
    fx_q16_t accel_max;              /* |wheel acceleration| limit, m/s^2 */
    nav_guard_def_t guard;           /* the clearance guard (on, no beams) */
} nav_def_t;

/* One control step's view of the robot. */
typedef struct {
    uint32_t t_ms;                 /* timestamp, monotonic, wraps */
    uint8_t n_sonar;
    uint8_t n_ir;
    fx_q16_t sonar[NAV_MAX_SONARS]; /* metres or NAV_NO_ECHO */
    fx_q16_t ir[NAV_MAX_IR];        /* metres or NAV_NO_ECHO */
    uint32_t bumpers;               /* bit mask; any bit set is a contact */
    fx_q16_t x, y;                  /* pose estimate, metres */
    fx_q16_t theta_deg;             /* heading, degrees */
} nav_sensors_t;

typedef struct {
    fx_q16_t v;          /* m/s, after all limits */
    fx_q16_t w_deg;      /* deg/s, after all limits */
    fx_q16_t left;       /* left wheel, m/s */
    fx_q16_t right;      /* right wheel, m/s */
    nav_base_t base;     /* the rule base that ran */
    nav_status_t status;
    fx_q16_t goal_dist;  /* metres */
    fx_q16_t goal_bearing_deg;
    nav_guard_state_t guard; /* what the guard did this step */
    uint8_t turn_held;       /* bit 0: a turn to the left, bit 1: to the right
                                was stopped (something beside the body) */
    uint8_t escaping;        /* 1: following a wall to get out of where the guard
                                held the robot (nav_select_held) */
    fx_q16_t v_limit;        /* its bound on the forward speed, m/s (NAV_NO_ECHO: none) */
    uint8_t searching;       /* stuck: wall-following bouts that timed out since the
                                last progress (nav_select.c); each next one takes the
                                other side, for twice as long; 0: not stuck */
} nav_command_t;

/* The longest gap between two steps that counts in full; a longer one (a
 * stalled link, a paused simulation) is taken as this long (nav_step).
 * nav_drive_update requires dt_ms within it. */
#define NAV_MAX_DT_MS 1000u

/* The wall-following timeout of nav_default_def, in control steps. */
#define NAV_WALL_TIMEOUT_STEPS 300u

/* The behaviour selector's memory. */
typedef struct {
    nav_base_t active;
    uint8_t primed;      /* mem_dist holds a value */
    uint8_t escaping;    /* BL/BR runs because the guard held BG (nav_select_held) */
    uint8_t flip;        /* 1: follow the wall on the side away from the goal's bearing */
    uint8_t still_steps; /* steps in a row held at a standstill by the guard without
                            turning, any base (nav_guard_turn_out; saturates) */
    uint16_t held_steps; /* steps in a row the guard has held BG at a standstill */
    uint8_t tries;       /* timeouts since the last progress: the timeout is
                            wall_timeout_steps << tries */
    uint8_t out_left;    /* nav_guard_turn_out turns to the left (1) or the right */
    fx_q16_t mem_dist;   /* distance-memory selector: the memorised distance */
    uint32_t wall_steps; /* steps of BL/BR since BG last ran (set to 0 when priming) */
    fx_q16_t best_dist;  /* the nearest the robot has been to the goal, m */
} nav_select_t;

/* The leave step of nav_default_def: 1.1 m, chosen on the suite's
 * validation split (docs/guard.md). */
#define NAV_LEAVE_STEP_M FX_Q16_RATIO(11, 10)

/* The wall-following timeout doubles at most this many times. */
#define NAV_MAX_TRIES 3u

/* Steps in a row (2 s at 10 Hz) that the guard may hold goal seeking at a
 * standstill before the distance selector hands over to wall following. */
#define NAV_HELD_STEPS 20u

/* Below this bound the guard holds the robot at a standstill. */
#define NAV_HELD_SPEED FX_Q16_RATIO(5, 100)

/* The adaptive Distance range. */
typedef struct {
    uint16_t narrow_for_ms; /* how long both sides have been near (saturates at
                               UINT16_MAX, which is no less than any narrow_ms) */
    uint8_t halved;         /* l_max is halved now */
} nav_range_t;

/* The wheel-speed stage's memory (for the acceleration limit). */
typedef struct {
    fx_q16_t left, right;
} nav_drive_t;

/* A controller: its configuration and all of its state. */
typedef struct {
    nav_def_t def;
    fx_q16_t goal_x, goal_y;
    nav_select_t sel; /* sel .. in: in a row, nav_reset zeroes them at once */
    nav_range_t range;
    nav_drive_t drive;
    uint32_t last_t_ms;
    fx_q16_t goal_dist;         /* the last step's distance to the goal, m */
    fx_q16_t in[FZ_MAX_INPUTS]; /* the last engine inputs, for inspection; in[0]
                                   is the last step's bearing to the goal, degrees */
    nav_guard_mem_t guard_mem;  /* 18 bytes, 2-aligned: have_t fills its tail */
    uint8_t have_t;
    fz_work_t work;
} nav_ctrl_t;

typedef enum {
    NAV_OK = 0,
    NAV_ERR_NULL,
    NAV_ERR_ENGINE,   /* a rule base failed fz_engine_check */
    NAV_ERR_SHAPE,    /* a rule base's inputs/outputs do not match the groups */
    NAV_ERR_GROUPS,   /* no groups, too many, or left/right group out of range */
    NAV_ERR_PARAM,    /* a limit that must be positive is not */
    NAV_ERR_DEFUZZ,   /* a rule base has an output this build cannot defuzzify
                       * (FZ_CHAIN_ONLY: terms that are no chain) */
    NAV_ERR_GRID,     /* a rule base has no rule grid, which this build needs
                       * (FZ_GRID_ONLY) */
} nav_status_code_t;

/* Fill *d with the defaults (in place: a 200-byte struct returned by value
 * would need memcpy, 308 bytes of flash on the M4). */
void nav_default_def(nav_def_t *d);
nav_status_code_t nav_init(nav_ctrl_t *c, const nav_def_t *def);
void nav_set_goal(nav_ctrl_t *c, fx_q16_t x, fx_q16_t y);
/* Back to the state of a fresh start (selector, range, drive), same goal. */
void nav_reset(nav_ctrl_t *c);

/* One control step: sensors -> command. c must have passed nav_init. */
void nav_step(nav_ctrl_t *c, const nav_sensors_t *s, nav_command_t *cmd);

/* The stages of nav_step, each usable alone. */

/* Group reading g: the shortest sonar echo of the group, replaced by the
 * group's shortest IR reading when that is closer or the sonars gave none.
 * NAV_NO_ECHO when nothing in the group saw anything. */
fx_q16_t nav_group_range(const nav_groups_t *g, uint8_t group, const nav_sensors_t *s);

/* Update the adaptive range with the left and right group readings and
 * the time since the last step; returns the l_max in force. */
fx_q16_t nav_range_update(nav_range_t *r, const nav_def_t *d, fx_q16_t left, fx_q16_t right,
                          uint32_t dt_ms);

/* The selector: which base runs, given the distance and bearing to the goal. */
nav_base_t nav_select_update(nav_select_t *s, const nav_def_t *d, fx_q16_t dist,
                             fx_q16_t bearing_deg);

/* The distance selector after the guard: goal seeking that the guard has
 * held at a standstill (its bound below 5 cm/s) for NAV_HELD_STEPS steps in
 * a row hands over to wall following, as if the distance had grown, and the
 * robot follows the obstacle until it is nearer the goal than it has been
 * (the paper's leave rule); held says whether it was held this step. The
 * other selectors are left alone. */
void nav_select_held(nav_select_t *s, const nav_def_t *d, int held, fx_q16_t bearing_deg);

/* The distance selector's second leave rule, before nav_select_update:
 * a wall follower whose way towards the goal is clear for free_m (what it
 * could drive that way before the guard stops it; 0 or less: unknown)
 * hands back to goal seeking when driving it would end leave_step_m nearer
 * the goal than the memorised distance (Kamon and Rivlin's DistBug). */
void nav_select_leave(nav_select_t *s, const nav_def_t *d, fx_q16_t dist, fx_q16_t free_m);

/* The engine inputs from the sensors: in[0] = bearing, in[1..] = group
 * ranges scaled to the nominal Distance range and clamped to it. Also sets
 * c->goal_dist; nav_step passes c->in, whose in[0] is the bearing it keeps. */
void nav_perceive(nav_ctrl_t *c, const nav_sensors_t *s, uint32_t dt_ms, fx_q16_t *in);

/* The clearance guard on the rules' linear speed *v (m/s; their turn is
 * left as it is), with the readings s and the time since the last step (0:
 * one control period of 100 ms is assumed), its memory mem carried by the
 * wheels' speeds since the last step (moved); writes cmd->guard and
 * cmd->v_limit. */
void nav_guard_apply(nav_guard_mem_t *mem, const nav_def_t *d, const nav_drive_t *moved,
                     const nav_sensors_t *s, uint32_t dt_ms, fx_q16_t *v, nav_command_t *cmd);

/* The clearance guard on the rules' turn *w_deg (deg/s) when the robot
 * turns on the spot or nearly (a turning circle, |v| / |w|, within the
 * body's reach, v the forward speed after nav_guard_apply): a turn that would swing
 * part of the body (body_cm) into a reading within NAV_GUARD_TURN_MARGIN_M
 * of it is stopped; the other way stays free. Writes cmd->turn_held. */
void nav_guard_turn(const nav_def_t *d, const nav_sensors_t *s, fx_q16_t v, fx_q16_t *w_deg,
                    nav_command_t *cmd);

/* Held at a standstill and not turning (nav_guard_out.c): the rule base
 * asked to go on (the guard's bound below 5 cm/s) with a turn below
 * NAV_OUT_STILL_DEG_S, NAV_HELD_STEPS steps in a row, with neither side beam
 * (within about 10 degrees of abeam) reading within the body's swing: the robot
 * turns on the spot at NAV_OUT_TURN_DEG_S towards the side whose group
 * reads farther, chosen when the count completes, until the guard lets it
 * go on or the rules turn (cmd->guard NAV_GUARD_TURNING). Without it a
 * rule base with no turn for where it stands holds the robot there for
 * ever. Nothing with the guard off or without a body outline. reading as
 * nav_guard_read gives it; *v and *w_deg (m/s, deg/s) the rules' after
 * nav_guard_forward, before nav_guard_turn_seen. */
#define NAV_OUT_STILL_DEG_S FX_Q16_INT(30)
#define NAV_OUT_TURN_DEG_S FX_Q16_INT(30)
void nav_guard_turn_out(nav_ctrl_t *c, const fx_q16_t *reading, fx_q16_t *v, fx_q16_t *w_deg,
                        nav_command_t *cmd);

/* (v, w) -> wheel speeds under the speed and acceleration limits; writes
 * v, w_deg, left and right of cmd. Requires the limits nav_init checks
 * (wheel_base_m > 0, the others >= 0) and dt_ms <= NAV_MAX_DT_MS. */
void nav_drive_update(nav_drive_t *dr, const nav_def_t *d, fx_q16_t v, fx_q16_t w_deg,
                      uint32_t dt_ms, nav_command_t *cmd);

const char *nav_status_code_str(nav_status_code_t s);

#endif /* NAV_H */
