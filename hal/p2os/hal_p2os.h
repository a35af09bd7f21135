/*
 * hal_p2os.h: the HAL backend for a Pioneer 2DX (or any P2OS robot) on a
 * serial line or a TCP connection (MobileSim, `./sim --p2os`).
 * Protocol: docs/p2os.md; packets p2os_packet.h, SIPs p2os_sip.h.
 *
 *   hal_t h;
 *   hal_p2os_opts o = hal_p2os_default_opts();
 *   hal_p2os_init(&h, "/dev/ttyUSB0", &o, err, sizeof err);   // or "tcp:localhost:8101"
 *   if (hal_open(&h) != HAL_OK) { puts(hal_error(&h)); ... }
 *   ctl_run(&h, ...);  hal_close(&h);
 *
 * The calls (hal.h's contract, with what is particular to this backend):
 *   open        opens the port (termios raw 8N1, no flow control) and runs
 *               the connection sequence: SYNC0, SYNC1, SYNC2 (each echoed;
 *               the SYNC2 answer names the robot, its class and subclass,
 *               which selects the conversion factors: a subclass the table
 *               does not know is refused with HAL_ERR_UNSUPPORTED unless the
 *               subclass option names the model), OPEN, ENABLE 1 (the
 *               motors come up disabled), SONAR 1; then waits for the first
 *               information packet (SIP). Each SYNC is retried (sync_tries
 *               times, sync_timeout each); a robot that is still open from
 *               an earlier client (it sends SIPs) is sent CLOSE and synced
 *               again; a link that fails while connecting (a TCP server
 *               that resets the connection it just accepted, at connect or
 *               at the first SYNC) is opened again and the handshake
 *               started again, sync_tries failed links in all for the
 *               open. With no answer at the first baud rate the others
 *               are tried (9600, 19200, 38400, 57600, 115200). HAL_ERR_IO
 *               with a message that says what was seen: nothing at all
 *               (wrong port, robot off, cable), bytes but no valid packet
 *               (wrong baud rate), or an incomplete handshake.
 *   describe    hal_robot_pioneer2dx() with the name the robot gave and
 *               the model's front sonar ring (an AT's sits further forward).
 *   read        a frame per SIP (the newest when several arrived): the 8
 *               front sonars in metres (a reading of 5 m or more, or none
 *               yet: HAL_NO_ECHO), bumper bit 0 front, bit 1 rear, the pose
 *               from odometry in the frame the robot had at open
 *               (HAL_POSE_ODOMETRY). While waiting it keeps the link alive:
 *               the velocity is re-sent every keepalive seconds while it is
 *               not zero, a PULSE is sent when nothing else was for that
 *               long (the robot's watchdog stops it after 2 s of silence).
 *               No SIP for link_timeout (0.5 s): the link counts as lost,
 *               STOP is sent, motion commands are no longer sent, and the
 *               connection is re-established in the background of read
 *               (SYNC0.. again, reopening the device after an I/O error);
 *               read returns HAL_TIMEOUT meanwhile (the control loop gives
 *               up after its own limit). When SIPs come again the run goes
 *               on; after a fresh handshake the odometry continues from the
 *               last pose.
 *   write       VEL (mm/s) + RVEL (deg/s), or VEL2 (wheel speeds in
 *               vel2_div mm/s counts) with use_vel2; saturated to the
 *               description's and the model's limits (wheels scaled
 *               together to wheel_max). Sent when it changes and every
 *               keepalive seconds. Not sent while the link is lost (HAL_OK).
 *               Non-finite: the robot is stopped, HAL_ERR_ARG.
 *   stop        STOP now (and the stored command becomes zero).
 *   now         hio_now() (host/io/hio_clock.h); sleep_until keeps reading packets.
 *   close       STOP, then CLOSE, waits for them to leave, closes the port.
 */
#ifndef HAL_P2OS_H
#define HAL_P2OS_H

#include <stdint.h>

#include "hal/hal.h"
#include "hal/p2os/p2os_engine.h"
#include "hal/hal_robot.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The options: p2os_engine.h's (baud, autobaud, timeouts, VEL2, subclass). */
typedef p2os_eng_opts hal_p2os_opts;

hal_p2os_opts hal_p2os_default_opts(void);

/* Make *h a backend for the robot on device ("tcp:HOST:PORT" or a serial
 * device path); not yet open. o NULL: the defaults. HAL_OK, or HAL_ERR_ARG
 * (no device, a bad option, a subclass option the table does not know) /
 * HAL_ERR_IO (out of memory) with err. */
int hal_p2os_init(hal_t *h, const char *device, const hal_p2os_opts *o, char *err, size_t errlen);

/* What the robot said about itself, valid after open. */
typedef p2os_eng_info hal_p2os_info;

/* What the robot said about itself: HAL_OK, HAL_ERR_ARG when h is not a
 * p2os backend, HAL_ERR_STATE before open. */
int hal_p2os_get_info(hal_t *h, hal_p2os_info *out);

extern const hal_ops hal_p2os_ops;

#ifdef __cplusplus
}
#endif

#endif /* HAL_P2OS_H */
