/*
 * sim_p2os_cmdtab.h: every command ARIA's ArCommands.h lists that a
 * P2DX/P2DE/P3DX's P2OS could be sent, and what the emulated robot does
 * with it (docs/p2os.md, "What the emulator does with each command").
 *
 * The numbers hal/p2os/p2os_cmd.h does not have (DCHEAD, BUMPSTALL, ...)
 * are here so that the client's header stays as it is; the emulator is
 * their only user.
 */
#ifndef SIM_P2OS_CMDTAB_H
#define SIM_P2OS_CMDTAB_H

#include <stdint.h>

enum {
    P2OS_DCHEAD = 22, /* int: heading setpoint relative to the last one, degrees */
};

typedef enum {
    P2C_UNKNOWN = 0, /* not a command of these robots: ignored */
    P2C_DONE,        /* implemented */
    P2C_IGNORED,     /* accepted and ignored: an accessory or a feature the simulation lacks */
} sim_p2os_handling;

typedef struct {
    uint8_t num;
    const char *name;
    sim_p2os_handling how;
} sim_p2os_cmdinfo;

/* The entry for a command number: name NULL and P2C_UNKNOWN when it has none. */
sim_p2os_cmdinfo sim_p2os_cmd_info(uint8_t num);

#endif /* SIM_P2OS_CMDTAB_H */
