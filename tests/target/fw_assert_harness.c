/*
 * fw_assert_harness.c: the handler of a broken firmware contract in the
 * target test images (firmware/fw_assert.h), the test's stand-in for a
 * robot HAL's. It stops the "motors" (fw_harness_motor, the wheel outputs
 * a HAL would write, set to zero), prints where on the semihosting console
 * ("fw_assert: stopped: line L, called from 0xADDR, motors 0 0"; the file
 * is a null pointer on the target, arm-none-eabi-addr2line on ADDR names
 * it) and exits through semihosting with status FW_HARNESS_ASSERT_EXIT (3),
 * which qemu passes on as its own. Linked into build/arm/target-test/
 * contract.elf and golden-checked.elf (tests/target/run-contract.sh).
 */
#include <stdint.h>

#include "firmware/fw_assert.h"
#include "tests/target/fw_assert_harness.h"
#include "tests/target/semihost.h"

fw_harness_motor_t fw_harness_motor;


/* n in decimal or hex into buf (at least 12 bytes), no C library. */
static const char *harness_num(char *buf, uint32_t n, uint32_t base)
{
    char *p = buf + 11;
    *p = '\0';
    do {
        uint32_t d = n % base;
        *--p = (char)(d < 10u ? '0' + d : 'a' + (d - 10u));
        n /= base;
    } while (n != 0u && p > buf);
    return p;
}

void fw_assert_failed(const char *file, uint32_t line)
{
    /* The return address is the call site: read it before anything else. */
    uint32_t from = (uint32_t)(uintptr_t)__builtin_return_address(0);
    fw_harness_motor.left = 0; /* the motors first */
    fw_harness_motor.right = 0;
    fw_harness_motor.stopped = 1;
    char buf[12];
    (void)semihost_call(SYS_WRITE0, "\nfw_assert: stopped: ");
    if (file != 0) {
        (void)semihost_call(SYS_WRITE0, file);
        (void)semihost_call(SYS_WRITE0, " ");
    }
    (void)semihost_call(SYS_WRITE0, "line ");
    (void)semihost_call(SYS_WRITE0, harness_num(buf, line, 10u));
    (void)semihost_call(SYS_WRITE0, ", called from 0x");
    (void)semihost_call(SYS_WRITE0, harness_num(buf, from, 16u));
    (void)semihost_call(SYS_WRITE0, ", motors ");
    (void)semihost_call(SYS_WRITE0, harness_num(buf, (uint32_t)fw_harness_motor.left, 10u));
    (void)semihost_call(SYS_WRITE0, " ");
    (void)semihost_call(SYS_WRITE0, harness_num(buf, (uint32_t)fw_harness_motor.right, 10u));
    (void)semihost_call(SYS_WRITE0, "\n");
    uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, FW_HARNESS_ASSERT_EXIT};
    (void)semihost_call(SYS_EXIT_EXTENDED, block);
    (void)semihost_call(SYS_EXIT, (const void *)(uintptr_t)ADP_STOPPED_RUNTIME_ERROR);
    for (;;) {
    }
}
