/*
 * fw_assert.h: contracts of the firmware core (Power of 10, rule 5).
 *
 *   FW_REQUIRE(cond)  a precondition: what the caller must give (non-NULL
 *                     tables, an index in range, a positive limit);
 *   FW_ASSERT(cond)   an invariant the core keeps itself.
 *
 * Both are the same check. Whether it is compiled in:
 *
 *   FW_ASSERT_CHECKED defined   cond is evaluated; when it is false,
 *                               fw_assert_failed(file, line) is called and
 *                               does not return. The sanitizer build
 *                               (build/san) and the checked target build
 *                               (build/arm/checked) define it.
 *   not defined (release)       nothing: cond is not evaluated (it stays
 *                               inside sizeof, so it is still compiled and
 *                               what it names is still used), no code.
 *
 * fw_assert_failed is not defined in the core: whoever links the core
 * supplies it at link time (no function pointer, no global state). On the
 * robot the HAL does, and its handler stops the motors (wheel outputs to
 * zero, interrupts off) and halts or resets; firmware/target/fw_assert_stop.c
 * is the reference for the size images, tests/target/contract.c the
 * target test's, hal/fw_assert_host.c the host's (it names file:line
 * and ends the process, so that a cmocka or sanitizer run fails).
 *
 * In a hosted build file is __FILE__; in a freestanding one (the target)
 * it is a null pointer, so that no file names go into flash: the line and
 * the handler's return address (the call site) say where.
 */
#ifndef FW_ASSERT_H
#define FW_ASSERT_H

#include <stdint.h>

void fw_assert_failed(const char *file, uint32_t line) __attribute__((noreturn, cold));

#if defined(__STDC_HOSTED__) && __STDC_HOSTED__ == 1
#define FW_ASSERT_FILE __FILE__
#else
#define FW_ASSERT_FILE ((const char *)0)
#endif

#ifdef FW_ASSERT_CHECKED
#define FW_ASSERT(cond) ((cond) ? (void)0 : fw_assert_failed(FW_ASSERT_FILE, (uint32_t)__LINE__))
#else
#define FW_ASSERT(cond) ((void)sizeof((cond) ? 1 : 0))
#endif

#define FW_REQUIRE(cond) FW_ASSERT(cond)

#endif /* FW_ASSERT_H */
