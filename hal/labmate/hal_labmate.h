/*
 * hal_labmate.h: the Labmate backend: a hal_t over the robot's CAN bus
 * (docs/labmate-can.md), through SocketCAN or an SLCAN adapter.
 *
 *   hal_t h;
 *   hal_labmate_init(&h, "slcan:/dev/ttyACM0", 0, err, sizeof err);
 *   if (hal_open(&h) != HAL_OK) { puts(hal_error(&h)); ... }
 *   ctl_run(&h, ...);  hal_close(&h);
 *
 * The calls (hal.h's contract, with what is particular to this backend):
 *   open        opens the transport (lm_transport.h), sends NMT start to all
 *               nodes and the PC's heartbeat, and waits (default 3 s) until
 *               the drive, sonar and IR/bumper controllers are operational
 *               and a sonar scan, an IR cycle and odometry have come in.
 *               HAL_ERR_IO naming what is missing ("no heartbeat from the
 *               drive controller (node 2)"), or the transport's error ("no
 *               CAN support in this kernel (socket(PF_CAN) failed: ...)").
 *   read        services the bus (heartbeat, watchdogs) until a new sonar
 *               scan is complete; frames that completed meanwhile are
 *               skipped. While a fault lasts (lm_engine.h: the drive's or a
 *               sensor controller's heartbeat lost, the bus error passive or
 *               off, no sensor or odometry frames for 0.5 s) the robot has
 *               been sent an emergency stop and zero speeds, no frame is
 *               returned and read gives HAL_TIMEOUT after its timeout, with
 *               the fault in hal_error; the control loop then stops and
 *               gives up after its giveup_after (a bounded retry: frames
 *               flow again if the fault clears). HAL_ERR_IO only when the
 *               link itself fails (the adapter unplugged, the interface
 *               down).
 *   write       wheel speeds for (v, w), clamped to the robot's limits;
 *               non-finite speeds: HAL_ERR_ARG (zero is sent). The drive
 *               stops by itself when wheel commands cease for 0.5 s or the
 *               PC's heartbeat is lost for 0.5 s.
 *   stop        zero wheel speeds (a no-op before open).
 *   now         CLOCK_MONOTONIC seconds since init.
 *   sleep_until services the bus (heartbeat, input) until the time.
 *   close       zero wheel speeds, NMT enter-pre-operational to all nodes,
 *               closes the transport (SLCAN: C), frees.
 * The pose is odometry (HAL_POSE_ODOMETRY) starting at (0, 0, 0) at open:
 * goals are in the frame the robot had when fgctl started.
 */
#ifndef HAL_LABMATE_H
#define HAL_LABMATE_H

#include "hal/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Make *h a Labmate backend for device ("slcan:/dev/ttyACM0[,bitrate=B]",
 * "socketcan:can0[,bitrate=B]", a bare "can0" or "/dev/ttyACM0"); baud is
 * the SLCAN serial speed (<= 0: 115200). Not yet open. HAL_OK, or
 * HAL_ERR_ARG with err for a bad device argument. */
int hal_labmate_init(hal_t *h, const char *device, long baud, char *err, size_t errlen);
/* Seconds open waits for the robot (> 0; default 3). */
int hal_labmate_set_open_timeout(hal_t *h, double seconds);

extern const hal_ops hal_labmate_ops;

#ifdef __cplusplus
}
#endif

#endif /* HAL_LABMATE_H */
