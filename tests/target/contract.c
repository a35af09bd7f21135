/*
 * contract.c: the firmware contracts on the target (firmware/fw_assert.h).
 * Bare-metal on qemu-system-arm -M mps2-an386, against the checked core
 * build/arm/checked/libfgfw-arm.a (FW_ASSERT_CHECKED) and the harness's
 * handler (tests/target/fw_assert_harness.c). The case is the last word of
 * the semihosting command line (qemu -semihosting-config arg=...):
 *
 *   none    50 control steps of the default controller: no contract broken,
 *           exit 0
 *   step    nav_step without a command to write (cmd NULL)
 *   select  nav_step after the selector kind was overwritten (7): the
 *           selector's precondition
 *   drive   nav_drive_update with dt_ms = NAV_MAX_DT_MS + 1
 *   engine  fz_defuzzify of an output the engine does not have
 *
 * Each broken case runs 10 good steps first (the harness's motors turn),
 * then breaks its contract: the handler must stop the motors and exit 3
 * (FW_HARNESS_ASSERT_EXIT). A call that returns prints "not caught" and
 * exits 1. tests/target/run-contract.sh runs every case and checks the
 * status and, with arm-none-eabi-addr2line, that the call site the handler
 * names is in the function whose contract was broken.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "firmware/fuzzy/fz.h"
#include "firmware/nav/nav.h"
#include "firmware/nav/nav_rules.h"
#include "firmware/target/mps2_startup.h"
#include "tests/target/fw_assert_harness.h"

static nav_ctrl_t g_ctrl;
static nav_sensors_t g_s;
static nav_command_t g_cmd;

static int setup(void)
{
    nav_def_t d;
    nav_default_def(&d);
    d.base[NAV_BG] = &nav_default_BG;
    d.base[NAV_BL] = &nav_default_BL;
    d.base[NAV_BR] = &nav_default_BR;
    d.groups.sonar_mask[0] = 0x000Fu;
    d.groups.sonar_mask[1] = 0x0FF0u;
    d.groups.sonar_mask[2] = 0xF000u;
    nav_status_code_t st = nav_init(&g_ctrl, &d);
    if (st != NAV_OK) {
        printf("contract: nav_init: %s\n", nav_status_code_str(st));
        return 1;
    }
    nav_set_goal(&g_ctrl, FX_Q16_INT(3), FX_Q16_INT(1));
    memset(&g_s, 0, sizeof g_s);
    g_s.n_sonar = 16;
    return 0;
}

/* n control steps towards the goal, a wall 1.5 m to the left. */
static void steps(uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) {
        g_s.t_ms += 100u;
        for (uint32_t k = 0; k < 16u; k++) {
            g_s.sonar[k] = k < 4u ? FX_Q16_RATIO(3, 2) : NAV_NO_ECHO;
        }
        nav_step(&g_ctrl, &g_s, &g_cmd);
        g_s.x = fx_q16_add(g_s.x, g_cmd.v / 10);
        fw_harness_motor.left = g_cmd.left;
        fw_harness_motor.right = g_cmd.right;
    }
}

static int run(const char *c)
{
    if (setup() != 0) {
        return 1;
    }
    if (strcmp(c, "none") == 0) {
        steps(50);
        printf("contract: none: 50 steps, no contract broken, motors %ld %ld\n",
               (long)fw_harness_motor.left, (long)fw_harness_motor.right);
        return 0;
    }
    steps(10);
    printf("contract: %s: 10 steps, motors %ld %ld; breaking the contract\n", c,
           (long)fw_harness_motor.left, (long)fw_harness_motor.right);
    fflush(stdout);
    if (strcmp(c, "step") == 0) {
        nav_step(&g_ctrl, &g_s, NULL);
    } else if (strcmp(c, "select") == 0) {
        g_ctrl.def.selector = (nav_selector_t)7;
        steps(1);
    } else if (strcmp(c, "drive") == 0) {
        nav_drive_update(&g_ctrl.drive, &g_ctrl.def, FX_Q16_RATIO(1, 10), 0, NAV_MAX_DT_MS + 1u,
                         &g_cmd);
    } else if (strcmp(c, "engine") == 0) {
        fx_q16_t out = 0;
        (void)fz_defuzzify(&nav_default_BG, &g_ctrl.work, nav_default_BG.n_outputs, &out);
    } else {
        printf("contract: %s: no such case (none step select drive engine)\n", c);
        return 2;
    }
    printf("contract: %s: the broken contract was not caught\n", c);
    return 1;
}

/* ---- semihosting ---------------------------------------------------------- */

extern void initialise_monitor_handles(void);

static uint32_t contract_semihost(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

#define SYS_GET_CMDLINE 0x15u
#define SYS_EXIT 0x18u
#define SYS_EXIT_EXTENDED 0x20u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUNTIME_ERROR 0x20023u

void fw_main(void)
{
    static char line[128];
    initialise_monitor_handles();
    uint32_t block[2] = {(uint32_t)(uintptr_t)line, sizeof line};
    const char *c = "none";
    if (contract_semihost(SYS_GET_CMDLINE, block) == 0u) {
        line[sizeof line - 1u] = '\0';
        char *last = strrchr(line, ' ');
        c = last != NULL ? last + 1 : line;
    }
    int status = run(c);
    fflush(stdout);
    uint32_t ex[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    (void)contract_semihost(SYS_EXIT_EXTENDED, ex);
    (void)contract_semihost(SYS_EXIT, (const void *)(uintptr_t)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT
                                                                            : ADP_STOPPED_RUNTIME_ERROR));
    for (;;) {
    }
}

void fw_fault(uint32_t vector)
{
    printf("\ncontract: fault: exception %lu\n", (unsigned long)vector);
    fflush(stdout);
    (void)contract_semihost(SYS_EXIT, (const void *)(uintptr_t)ADP_STOPPED_RUNTIME_ERROR);
    for (;;) {
    }
}
