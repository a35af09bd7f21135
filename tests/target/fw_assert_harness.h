/* fw_assert_harness.h: the target tests' contract handler
 * (tests/target/fw_assert_harness.c). */
#ifndef FW_ASSERT_HARNESS_H
#define FW_ASSERT_HARNESS_H

#include <stdint.h>

/* The exit status of a run stopped by a broken contract. */
#define FW_HARNESS_ASSERT_EXIT 3u

/* The wheel outputs a HAL would write; the handler zeroes them. */
typedef struct {
    int32_t left, right; /* Q15.16 m/s */
    uint8_t stopped;     /* 1 once the handler has run */
} fw_harness_motor_t;

extern fw_harness_motor_t fw_harness_motor;

#endif /* FW_ASSERT_HARNESS_H */
