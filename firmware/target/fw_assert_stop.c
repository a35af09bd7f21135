/*
 * fw_assert_stop.c: the reference handler of a broken firmware contract on
 * the target (firmware/fw_assert.h), linked into the checked size images
 * (build/arm/checked) so that their figures include one. A robot's HAL
 * supplies its own: it first sets the wheel outputs to zero (the motors
 * stop), then does what this one does: interrupts off and idle, until a
 * watchdog or a person resets the board. The MPS2 board has no motors.
 * Not part of the core.
 */
#include "firmware/fw_assert.h"

void fw_assert_failed(const char *file, uint32_t line)
{
    (void)file;
    (void)line;
    __asm__ volatile("cpsid i" ::: "memory");
    for (;;) {
        __asm__ volatile("wfi");
    }
}
