/*
 * semihost.h: the one semihosting call the target images make (ARM's
 * "bkpt 0xab": qemu prints, and exits with the status given), and the
 * operations and reasons they use. Target only (Cortex-M, no OS).
 */
#ifndef TESTS_TARGET_SEMIHOST_H
#define TESTS_TARGET_SEMIHOST_H

#include <stdint.h>

#define SYS_WRITE0 0x04u
#define SYS_EXIT 0x18u
#define SYS_EXIT_EXTENDED 0x20u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u
#define ADP_STOPPED_RUNTIME_ERROR 0x20023u

static inline uint32_t semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

#endif /* TESTS_TARGET_SEMIHOST_H */
