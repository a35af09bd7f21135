/* fgctl_hal_labmate.c: `fgctl --hal labmate DEVICE`: a TRC Labmate over
 * its CAN bus (hal/labmate, docs/labmate-can.md). */
#include <stdio.h>

#include "app/fgctl/fgctl.h"
#include "hal/labmate/hal_labmate.h"

static int labmate_create(const fgctl_args_t *a, hal_t *h, char *err, size_t errlen)
{
    if (a->device == NULL) {
        snprintf(err, errlen, "no device: give slcan:/dev/ttyACM0 (an SLCAN USB-CAN adapter) or "
                              "socketcan:can0 (a Linux CAN interface)");
        return -1;
    }
    return hal_labmate_init(h, a->device, a->baud, err, errlen) == HAL_OK ? 0 : -1;
}

const fgctl_backend_t fgctl_backend_labmate = {
    "labmate",
    "labmate slcan:DEV[,bitrate=B] | socketcan:IFACE[,bitrate=B]  TRC Labmate on its CAN bus\n"
    "                     (CAN 500 kbit/s by default; --baud: the SLCAN adapter's serial speed,\n"
    "                     115200; goals are relative to the pose at start: odometry)",
    labmate_create,
    NULL,
    NULL,
    NULL,
};
