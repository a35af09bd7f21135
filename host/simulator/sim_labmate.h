/*
 * sim_labmate.h: a TRC Labmate on its CAN bus, as the simulator emulates
 * it behind an SLCAN (Lawicel) USB-CAN adapter: the drive controller
 * (node 2), the sonar controller (node 3) and the IR/bumper controller
 * (node 5) of docs/labmate-can.md, over one robot of a sim_t, and the
 * adapter that puts their frames on a serial line as SLCAN text.
 * `./sim --world W --labmate ROBOT` (sim_cmd_labmate.c) runs it in real
 * time behind a pseudo-terminal; tests run it in simulated time.
 *
 *   sim_labmate *m = sim_labmate_create(sim, robot, NULL, seed);
 *   loop: sim_labmate_input(m, bytes from the PC, n);
 *         sim_labmate_step(m);                  // def.step seconds: sim_step
 *         n = sim_labmate_output(m, buf, max);   // bytes for the PC
 *
 * The emulated nodes (CANopen behaviour where it applies; every choice is
 * written down in docs/labmate-can.md):
 *   all       boot-up (0x70n: 00) at creation (the adapter is closed then:
 *             nobody sees it), then pre-operational; a heartbeat every
 *             hb_period with their state; NMT start / stop /
 *             enter-pre-operational / reset node / reset communication (to
 *             them or to all; NMT to node 4 is no one's) obeyed; PDOs only
 *             while operational; no EMCY while stopped.
 *   drive     wheel commands (0x202) set the wheels' targets (each clamped
 *             to the robot's wheel limit); the targets are zero while it is
 *             not operational, while an emergency stop is latched (EMCY
 *             0xFF01 from the PC, answered once with the PC's reason
 *             echoed; cleared by EMCY 0x0000 from the PC while operational
 *             and its heartbeat is present), when the PC's heartbeat has
 *             been missing for pc_hb_timeout (latched like the e-stop; EMCY
 *             0x8130), when no wheel command came for cmd_timeout (EMCY
 *             0x8250, then 0x0000 with the next command), and before the
 *             PC's first heartbeat. EMCY byte 2 is the error register after
 *             the change. Reset node zeroes the encoders and clears latches
 *             and the deadline; reset communication keeps them. The
 *             simulator's acceleration limit applies both ways.
 *             Odometry (0x182) every odom_period: the wheels' travel, with
 *             the world's odometry noise and slip; status (0x282) every
 *             status_period.
 *   sonar     all 8 banks (0x183..0x483, 0x184..0x484) of one cycle every
 *             sonar_period, from the simulator's sonar readings.
 *   IR/bump   all 4 banks (0x185..0x485) every ir_period, the same bumper
 *             bits in each.
 * The adapter: S0..S8, O, L, C, F, V, N, Z0/Z1; frames from the PC are put
 * on the bus while the channel is open (answered z CR), anything else is
 * refused with BEL (a bad line, a frame while closed, S while open); an
 * empty line is not answered. Its line reader is the PC's (lm_sl_feed: a
 * line with a control byte is dropped whole). F reports 0x20|0x04 while
 * SIM_LM_BUS_PASSIVE is set, and 0x08 once after output was lost. At most
 * out_max bytes wait for the PC; more are dropped (an adapter whose host
 * does not read).
 */
#ifndef SIM_LABMATE_H
#define SIM_LABMATE_H

#include <stddef.h>
#include <stdint.h>

#include "host/simulator/sim.h"

typedef struct sim_labmate sim_labmate;

typedef struct {
    double step;           /* s, one sim_labmate_step (0.01) */
    double hb_period;      /* s (0.1) */
    double pc_hb_timeout;  /* s (0.5) */
    double cmd_timeout;    /* s (0.5) */
    double odom_period;    /* s (0.02) */
    double status_period;  /* s (0.1) */
    double sonar_period;   /* s (0.1) */
    double ir_period;      /* s (0.05) */
    size_t out_max;        /* bytes waiting for the PC (4096) */
} sim_labmate_def;

sim_labmate_def sim_labmate_default_def(void);

/* Faults to inject (bits), for tests and the signals of ./sim --labmate. */
enum {
    SIM_LM_DROP_DRIVE_HB = 1, /* the drive stops sending its heartbeat (it keeps driving) */
    SIM_LM_BUS_PASSIVE = 2,   /* the adapter's controller is error passive */
    SIM_LM_BUS_OFF = 4,       /* the adapter is bus-off: frames refused (BEL), none received */
    SIM_LM_SENSORS_MUTE = 8,  /* the sonar and IR controllers send no PDOs (heartbeats go on) */
    /* Line noise an adapter's host must survive (docs/labmate-can.md, the
     * line rule and the status poll): */
    SIM_LM_FORGE_LF = 16,      /* every 0.25 s the line "t12 LF t70217F CR": a LF, then a
                                  forged pre-operational heartbeat of the drive */
    SIM_LM_EXTRA_STATUS = 32,  /* every F answer is followed by an extra "F20", and another
                                  "F20" comes 0.1 s later, unprompted */
    SIM_LM_BUMPER_HELD = 64,   /* the front bumper reads pressed (bit 0 in every IR bank) */
};

/* Refuse (BEL) the next n F commands, as an adapter busy or without F
 * would; answered again after them. */
void sim_labmate_refuse_f(sim_labmate *m, unsigned n);

/* An emulated Labmate for robot `robot` of s (a labmate: 24 sonars, 12 IR,
 * bumpers). def NULL: the defaults. NULL when the robot is not a labmate,
 * the index is bad, or out of memory; why (may be NULL) says which. The
 * sim_t stays the caller's; the emulator steps it. */
sim_labmate *sim_labmate_create(sim_t *s, int robot, const sim_labmate_def *def, uint64_t seed,
                                char *why, size_t why_len);
void sim_labmate_destroy(sim_labmate *m);

/* Bytes the PC wrote to the adapter. */
void sim_labmate_input(sim_labmate *m, const uint8_t *buf, size_t n);
/* Advance by def.step: the drive's logic, sim_step, the encoders, and the
 * nodes' frames that fall due. */
void sim_labmate_step(sim_labmate *m);
/* Up to max bytes for the PC (removed from the queue); the count. */
size_t sim_labmate_output(sim_labmate *m, uint8_t *buf, size_t max);
size_t sim_labmate_pending(const sim_labmate *m);
/* The same without copying: the bytes waiting (*n of them), then how many
 * were taken. */
const uint8_t *sim_labmate_out_peek(const sim_labmate *m, size_t *n);
void sim_labmate_out_consume(sim_labmate *m, size_t n);

void sim_labmate_set_faults(sim_labmate *m, unsigned faults);
unsigned sim_labmate_faults(const sim_labmate *m);

/* Events worth a line ("drive: emergency stop from the PC"), as they happen. */
void sim_labmate_set_log(sim_labmate *m, void (*log)(void *user, double t, const char *msg),
                         void *user);

typedef struct {
    int channel_open;
    int bitrate_code;       /* the S digit (6 = 500 kbit/s) */
    uint8_t drive_state;    /* NMT state */
    uint8_t drive_status;   /* LM_DRV_* as in its status PDO */
    int pc_heartbeat;       /* a PC heartbeat within pc_hb_timeout */
    double target_l, target_r; /* m/s, the wheels' targets now */
    double wheel_l, wheel_r;   /* m/s, the wheels now */
    uint64_t frames_to_pc, frames_from_pc, wheel_cmds, refused, bad_lines, dropped_bytes;
} sim_labmate_status;

void sim_labmate_get_status(const sim_labmate *m, sim_labmate_status *st);
sim_t *sim_labmate_sim(sim_labmate *m);
int sim_labmate_robot(const sim_labmate *m);

/* ./sim --world W --labmate ROBOT (sim_cmd_labmate.c): the subcommand, as
 * sim_cmds.h's are (argv[0] is its name or the program's). */
int sim_cmd_labmate(int argc, char **argv);

#endif /* SIM_LABMATE_H */
