/* nav_drive.c: (v, w) to differential-drive wheel speeds, under the speed
 * and acceleration limits. Both wheel limits scale the two wheels by one
 * factor, so the turning radius the controller asked for is kept. */
#include "../fw_assert.h"
#include "nav.h"

/* pi and 180 / pi in Q15.16 */
#define NAV_PI_Q16 205887
#define NAV_DEG_PER_RAD_Q16 3754936

/* |x| as an unsigned 64-bit magnitude. */
static int64_t nav_mag(int64_t x)
{
    return x < 0 ? -x : x;
}

/* Scale the pair (a, b) so that the larger magnitude becomes exactly lim
 * (>= 0) when it exceeds it, the other by the same factor: one division,
 * not two (a 64-bit division is the dearest operation of a step). */
static void nav_limit_pair(int64_t *a, int64_t *b, int64_t lim)
{
    int64_t ma = nav_mag(*a);
    int64_t mb = nav_mag(*b);
    int a_larger = ma >= mb; /* a on a tie */
    int64_t *larger = a_larger ? a : b, *other = a_larger ? b : a;
    int64_t m = a_larger ? ma : mb;
    if (m > lim) {
        *other = fx_sdiv64(*other * lim, m);
        *larger = *larger < 0 ? -lim : lim;
    }
}

void nav_drive_update(nav_drive_t *dr, const nav_def_t *d, fx_q16_t v, fx_q16_t w_deg,
                      uint32_t dt_ms, nav_command_t *cmd)
{
    FW_REQUIRE(dr != 0 && d != 0 && cmd != 0);
    /* nav_init's checks on the limits. */
    FW_REQUIRE(d->wheel_base_m > 0 && d->v_max >= 0 && d->w_max_deg >= 0);
    FW_REQUIRE(d->wheel_max >= 0 && d->accel_max >= 0);
    FW_REQUIRE(dt_ms <= NAV_MAX_DT_MS);
    v = fx_q16_clamp(v, -d->v_max, d->v_max);
    w_deg = fx_q16_clamp(w_deg, -d->w_max_deg, d->w_max_deg);

    /* Half the wheel-speed difference: w[rad/s] * base / 2
     * = w_deg * base * pi / 360. Q16 * Q16 >> 16 = Q16, then * pi / 360. */
    int64_t half = ((int64_t)w_deg * (int64_t)d->wheel_base_m) / 65536;
    half = fx_sdiv64(half * NAV_PI_Q16, 360 * 65536);
    int64_t left = (int64_t)v - half;
    int64_t right = (int64_t)v + half;

    nav_limit_pair(&left, &right, d->wheel_max);

    /* Acceleration: the larger wheel change is cut to accel_max * dt, the
     * other by the same factor. */
    int64_t step = fx_sdiv64((int64_t)d->accel_max * (int64_t)dt_ms + 500, 1000);
    int64_t dl = left - dr->left;
    int64_t dright = right - dr->right;
    nav_limit_pair(&dl, &dright, step);
    dr->left = fx_q16_sat((int64_t)dr->left + dl);
    dr->right = fx_q16_sat((int64_t)dr->right + dright);

    cmd->left = dr->left;
    cmd->right = dr->right;
    cmd->v = fx_q16_sat(((int64_t)dr->left + (int64_t)dr->right) / 2);
    /* w_deg = (right - left) / base * 180 / pi, in one division:
     * |right - left| < 2^32 times 180/pi in Q16 (< 2^22) stays below 2^54. */
    int64_t dw = (int64_t)dr->right - (int64_t)dr->left;
    cmd->w_deg = d->wheel_base_m > 0
                     ? fx_q16_sat(fx_sdiv64(dw * NAV_DEG_PER_RAD_Q16, d->wheel_base_m))
                     : 0;
}
