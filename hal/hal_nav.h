/*
 * hal_nav.h: the bridge from hal.h's frames and descriptions (SI, doubles)
 * to the firmware controller's inputs (firmware/nav/nav.h: Q15.16 fixed
 * point, degrees): the sensor groups and a frame as nav_sensors_t
 * (hal/hal_nav.c). The only place host code meets the core's units.
 */
#ifndef HAL_NAV_H
#define HAL_NAV_H

#include "firmware/nav/nav.h"
#include "hal/hal.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A sector of directions on the robot, degrees, lo <= hi, each in
 * [-180, 180] (a sector across the back is two sectors, or lo > hi which
 * wraps through 180: {150, -150} is the 60-degree rear sector). */
typedef struct {
    double lo_deg, hi_deg;
} hal_sector;

/* The controller's default groups, in nav input order (inputs 1..3). */
enum { HAL_GROUP_LEFT = 0, HAL_GROUP_FRONT = 1, HAL_GROUP_RIGHT = 2, HAL_N_DEFAULT_GROUPS = 3 };
/* left 30..120, front -30..30, right -120..-30 (index HAL_GROUP_*). */
extern const hal_sector hal_default_sectors[HAL_N_DEFAULT_GROUPS];

/*
 * Build the controller's sensor groups: group g holds the sonars and IR
 * sensors whose heading lies in sectors[g] (closed interval). With
 * exclusive != 0, a sensor in several sectors joins only the one whose
 * centre is nearest its heading (ties: the first), so the default sectors
 * put the Pioneer's +-30 degree sonars in front. Sonar i is bit i of
 * sonar_mask (i counts sonars only, in description order), IR j bit j of
 * ir_mask, exactly as hal_frame_to_nav numbers them.
 * Returns the number of sensors placed, or -1 when n_sectors is 0 or above
 * NAV_MAX_GROUPS, or the robot has more sonars/IR than the masks hold.
 */
int hal_groups_by_sector(const hal_robot_desc *d, const hal_sector *sectors, int n_sectors,
                         int exclusive, nav_groups_t *out);

/*
 * A frame in the controller's units: ranges in metres (Q15.16), HAL_NO_ECHO
 * (and anything beyond Q15.16) -> NAV_NO_ECHO; sonars first, then IR, each
 * in description order; bumpers as they are; pose x, y in metres and theta
 * in degrees in (-180, 180]; t_ms = t in milliseconds modulo 2^32.
 * HAL_OK, or HAL_ERR_ARG when the robot has more than NAV_MAX_SONARS sonars
 * or NAV_MAX_IR IR sensors, or the frame does not match the description.
 */
int hal_frame_to_nav(const hal_frame *f, const hal_robot_desc *d, nav_sensors_t *out);

/* double -> Q15.16, rounded to nearest, saturated; NaN -> 0. */
fx_q16_t hal_to_q16(double v);

#ifdef __cplusplus
}
#endif

#endif /* HAL_NAV_H */
