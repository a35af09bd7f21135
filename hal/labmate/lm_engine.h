/*
 * lm_engine.h: the robot PC's side of the Labmate bus as a state machine:
 * frames and the time in, frames to send and HAL frames out. No I/O and no
 * clock of its own (the caller passes `now`, seconds on any monotonic
 * clock), so tests drive it with a synthetic clock; hal_labmate.c wires it
 * to a transport and the real clock.
 *
 *   lm_eng_init(&e, NULL, now);  lm_eng_start(&e, now);   // NMT start all
 *   loop: lm_eng_rx(&e, &frame, now) for each frame received;
 *         lm_eng_set_bus(&e, state, why);
 *         lm_eng_poll(&e, now);               // heartbeat, watchdogs
 *         while (lm_eng_pop_tx(&e, &f)) send f;
 *         if (lm_eng_take_frame(&e, &hf)) ... // a new sonar scan, healthy
 *   when ready (lm_eng_ready): lm_eng_arm(&e, now)  -> watchdogs stop the robot
 *
 * What the PC sends: its heartbeat (0x701, operational) every hb_period;
 * NMT start to every node at start and again (every nmt_retry) to a node
 * whose heartbeat says it is not operational; wheel commands; EMCY 0xFF01
 * (emergency stop) from node 1 when a fault begins, then zero wheel speeds
 * every stop_repeat while it lasts; EMCY 0x0000 (error reset) when it
 * ends, at arming, and when the drive reports a latched stop while all is
 * well; NMT enter-pre-operational to all at shutdown.
 *
 * Faults (checked in this order; each stops the robot once armed):
 *   the bus is off / error passive (lm_eng_set_bus)
 *   a node's heartbeat (drive, sonar, IR/bumper) older than hb_timeout
 *   a node not operational
 *   the drive reports an amplifier fault (status LM_DRV_FAULT)
 *   no complete sonar scan, no IR/bumper cycle, or no odometry for
 *   sensor_timeout
 * When polls come more than hb_timeout apart (the PC itself was held up:
 * SIGSTOP, swapping), what was read meanwhile is stale: the sonar and IR
 * data are discarded and a fresh scan is awaited (n_stalls counts it).
 * While a fault lasts lm_eng_take_frame returns nothing (the HAL's read
 * then times out: the control loop stops and gives up after its
 * giveup_after); when it ends, frames flow again.
 *
 * HAL frames: one per complete sonar scan (all 8 banks of one cycle), with
 * the IR and bumpers of the latest complete IR cycle and the odometry pose
 * (dead reckoning from the wheel travel, starting at 0, 0, 0 when armed;
 * HAL_POSE_ODOMETRY). Ranges in the description order of
 * hal_robot_labmate(): sonars 0..23, IR 24..35, bumpers 36, 37 (bits 0, 1).
 */
#ifndef LM_ENGINE_H
#define LM_ENGINE_H

#include "hal/hal.h"
#include "hal/labmate/lm_codec.h"
#include "hal/labmate/lm_transport.h"
#include "hal/hal_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double hb_period;      /* s, the PC's heartbeat period (0.1) */
    double hb_timeout;     /* s, a node's heartbeat older than this is lost (0.5) */
    double sensor_timeout; /* s, no sensor or odometry frames for this long (0.5) */
    double nmt_retry;      /* s, between NMT starts to a node not operational (0.5) */
    double stop_repeat;    /* s, zero wheel speeds repeated while a fault lasts (0.1) */
} lm_engine_cfg;

lm_engine_cfg lm_engine_defaults(void);

typedef enum {
    LM_FAULT_NONE = 0,
    LM_FAULT_BUS_OFF,
    LM_FAULT_BUS_PASSIVE,
    LM_FAULT_HEARTBEAT,
    LM_FAULT_NODE_STATE,
    LM_FAULT_DRIVE,
    LM_FAULT_SILENT,
} lm_fault;

const char *lm_fault_name(lm_fault f); /* "bus off", "heartbeat lost", ... */

#define LM_ENG_NODES 3 /* drive, sonar, IR/bumper */
#define LM_ENG_TXQ 64

typedef struct {
    uint8_t id;
    int seen;
    double last_hb;
    uint8_t state;
    double next_nmt;
} lm_eng_node;

typedef struct {
    lm_engine_cfg cfg;
    hal_robot_desc robot;
    double t_ref; /* open or arm time: the watchdogs count from here at first */
    int armed;
    lm_eng_node node[LM_ENG_NODES];

    uint16_t sonar_pend[LM_N_SONAR];
    uint8_t sonar_cycle, sonar_mask;
    int sonar_have_cycle;
    double sonar[LM_N_SONAR];
    double t_sonar;
    int have_sonar, scan_new;

    uint16_t ir_pend[LM_N_IR];
    uint8_t ir_cycle, ir_mask, ir_bump_pend;
    int ir_have_cycle;
    double ir[LM_N_IR];
    uint32_t bumpers;
    double t_ir;
    int have_ir;

    int have_odom;
    int32_t odom_l, odom_r;
    double t_odom;
    double x, y, th, var_xy, var_th, travelled;

    int have_status;
    uint8_t drv_status;
    int16_t drv_l, drv_r; /* mm/s measured */

    lm_frame txq[LM_ENG_TXQ];
    unsigned txh, txn;

    double next_hb;
    double next_stop;
    double next_reset;

    lm_fault fault;
    char why[224];       /* the current fault ("" when none) */
    char last_fault[224];/* the last one, kept after recovery */
    uint64_t n_faults, n_recoveries;

    lm_bus_state bus;
    char bus_why[128];
    char last_emcy[160];

    double last_poll;    /* the previous lm_eng_poll */
    uint64_t n_stalls;   /* polls more than hb_timeout apart: sensor data discarded */

    uint32_t seq;
    uint64_t n_rx, n_unknown, n_bad, n_odom_jumps, n_tx_overflow, n_scans;
    int16_t cmd_l, cmd_r; /* the last wheel command sent, mm/s */
} lm_engine;

/* cfg NULL: lm_engine_defaults(). The robot is hal_robot_labmate(). */
void lm_eng_init(lm_engine *e, const lm_engine_cfg *cfg, double now);
/* Queue NMT start to all nodes and the first heartbeat. */
void lm_eng_start(lm_engine *e, double now);
/* From now on faults stop the robot; the pose restarts at 0; an error
 * reset clears latches a previous session left in the drive. */
void lm_eng_arm(lm_engine *e, double now);
void lm_eng_rx(lm_engine *e, const lm_frame *f, double now);
void lm_eng_set_bus(lm_engine *e, lm_bus_state s, const char *why);
void lm_eng_poll(lm_engine *e, double now);
/* The next frame to send: 1, or 0 when none is queued. */
int lm_eng_pop_tx(lm_engine *e, lm_frame *out);
/* A new HAL frame (a scan completed since the last one taken) while no
 * fault lasts: 1 and *out filled, else 0. */
int lm_eng_take_frame(lm_engine *e, hal_frame *out);
/* Queue wheel speeds for (v, w), clamped to the robot's limits (zero while
 * a fault lasts or before arming). HAL_OK, or HAL_ERR_ARG for non-finite
 * speeds (then zero is queued). */
int lm_eng_cmd(lm_engine *e, const hal_cmd *c);
void lm_eng_stop(lm_engine *e);
/* Zero wheel speeds, then NMT enter-pre-operational to all nodes. */
void lm_eng_shutdown(lm_engine *e);

/* All three nodes operational and a scan, an IR cycle and odometry in. */
int lm_eng_ready(const lm_engine *e);
/* Why not ready, for open's error message. */
void lm_eng_not_ready(const lm_engine *e, char *buf, size_t len);

/* (v, w) -> wheel speeds in mm/s with the robot's limits (|v| <= v_max,
 * |w| <= w_max, both wheels scaled to |wheel| <= wheel_max). 1 when a limit
 * applied. */
int lm_eng_wheels(const hal_robot_desc *d, double v, double w, int16_t *left, int16_t *right);

#ifdef __cplusplus
}
#endif

#endif /* LM_ENGINE_H */
