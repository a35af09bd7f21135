/*
 * hal_robot.h: the robots fgctl knows, as hal.h descriptions (SI units,
 * the robot frame of hal.h): what each backend reports and what the
 * simulator builds its robots from (hal/hal_robot.c).
 */
#ifndef HAL_ROBOT_H
#define HAL_ROBOT_H

#include "hal/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ActivMedia Pioneer 2DX: 8 front sonars (the P2 ring's front half),
 * front and rear bumpers, a 0.44 x 0.38 m body. */
hal_robot_desc hal_robot_pioneer2dx(void);
/* The Pioneer's rear sonar ring (ARIA's sonars 8-15: the P2DE/P3DX and a
 * 2DX with the rear array), appended to d's sensors in that order; the
 * index of the first, or -1 when there is no room (d unchanged). */
int hal_robot_add_pioneer_rear_sonars(hal_robot_desc *d);
#define HAL_PIONEER_REAR_SONARS 8
/* TRC Labmate: 24 sonars every 15 degrees, 12 IR proximity sensors every
 * 30 degrees, a 0.76 x 0.76 m body with chamfered corners. */
hal_robot_desc hal_robot_labmate(void);
/* The description of a model by name ("pioneer2dx", "labmate");
 * HAL_OK, or HAL_ERR_ARG for an unknown name (out untouched). */
int hal_robot_by_model(const char *model, hal_robot_desc *out);
/* The model names hal_robot_by_model knows, NULL-terminated. */
extern const char *const hal_robot_models[];

#ifdef __cplusplus
}
#endif

#endif /* HAL_ROBOT_H */
