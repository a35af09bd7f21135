/* hal_p2os_i.h: the P2OS backend's inside, for its tests: not part of
 * the HAL (a caller of hal.h never sees a backend's state). It needs hal_t
 * and the engine's counters only, not hal_p2os.h, which hal_p2os.c
 * includes with it: the backend's two headers do not include each other. */
#ifndef HAL_P2OS_I_H
#define HAL_P2OS_I_H

#include "hal/hal.h"
#include "hal/p2os/p2os_engine.h"

/* The engine's counters since init. */
typedef p2os_eng_stats hal_p2os_stats;

/* Counters since init: HAL_OK, or HAL_ERR_ARG when h is not a p2os backend. */
int hal_p2os_get_stats(hal_t *h, hal_p2os_stats *out);
/* Sonar i's last reading (m, HAL_NO_ECHO) and when it came (hal_now clock,
 * -1 when none has). HAL_OK or HAL_ERR_ARG. */
int hal_p2os_sonar(hal_t *h, int i, double *range, double *t);

#endif /* HAL_P2OS_I_H */
