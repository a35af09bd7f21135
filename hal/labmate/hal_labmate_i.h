/* hal_labmate_i.h: the Labmate backend's inside, for its tests: not part
 * of the HAL (a caller of hal.h never sees a backend's state). It needs
 * hal_t and the engine only, not hal_labmate.h, which hal_labmate.c
 * includes with it: the backend's two headers do not include each other. */
#ifndef HAL_LABMATE_I_H
#define HAL_LABMATE_I_H

#include "hal/hal.h"
#include "hal/labmate/lm_engine.h"

/* The protocol state (NULL when h is not a Labmate). */
const lm_engine *hal_labmate_engine(hal_t *h);

#endif /* HAL_LABMATE_I_H */
