/* nav_guard_turn.c: the clearance guard on turning on the spot (nav.h,
 * nav_guard_turn).
 *
 * Turning on the spot is what the forward guard always allows, and what
 * robots in a crowd do: each held by what is ahead, each turning, a
 * Pioneer's rear corners (0.28 m from the axle, against 0.19 m beside it)
 * swing into a neighbour beside it. A reading at distance rho from the
 * axle, at angle phi, is reached by a turn to the left by the parts of the
 * body now in phi's sector or the one clockwise of it (they turn towards
 * phi), when they reach to within the margin of rho; likewise to the right
 * with the sector anticlockwise of phi. Each watched beam gives three
 * points (its axis and its edges at its reading). The body's outline comes
 * in 8 sectors (body_cm) so that the long rear of a Pioneer blocks only the
 * turn that swings it forward, and its short front not at all.
 *
 * The rear's margin is the wider (NAV_GUARD_REAR_MARGIN_M): two robots
 * back to back in a crowd each see the other with a side sonar and turn on
 * the spot away from it, and each rear corner swings into the other's,
 * which lies in the blind quadrant behind the side (a Pioneer's sonars see
 * nothing beyond 102 degrees). Measured on validation, that was nearly
 * every contact left in swaps. */
#include "../fw_assert.h"
#include "nav_guard_mem.h"

#define NAV_GUARD_TURN_MARGIN_M FX_Q16_RATIO(5, 100)
#define NAV_GUARD_REAR_MARGIN_M FX_Q16_RATIO(10, 100)
#define NAV_TURN_LEFT 1u
#define NAV_TURN_RIGHT 2u

static fx_q16_t nav_body_m(const nav_guard_def_t *g, int k)
{
    return (fx_q16_t)(((int32_t)g->body_cm[(k + NAV_GUARD_SECTORS) % NAV_GUARD_SECTORS] * 65536) /
                      100);
}

/* The sector (0..7) of a direction in degrees (-180..180]. The sum is
 * positive, so its division and remainder are the unsigned ones, which
 * have no sign to fix up (10 bytes). */
static int nav_sector(fx_q16_t deg)
{
    FW_ASSERT(deg > -FX_Q16_INT(180) && deg <= FX_Q16_INT(180));
    uint32_t d = (uint32_t)(deg + FX_Q16_RATIO(45, 2) + FX_Q16_INT(360)) / (uint32_t)FX_Q16_INT(45);
    return (int)(d % NAV_GUARD_SECTORS);
}

/* Whether sector k is one of the rear three. */
static int nav_rear_sector(int k)
{
    int j = (k + NAV_GUARD_SECTORS) % NAV_GUARD_SECTORS;
    return j >= 3 && j <= 5;
}

/* Whether the body's sector k reaches to within the margin of a point at
 * distance r (m, Q15.16). */
static int nav_sector_reaches(const nav_guard_def_t *g, int k, fx_q16_t r)
{
    fx_q16_t margin = nav_rear_sector(k) ? NAV_GUARD_REAR_MARGIN_M : NAV_GUARD_TURN_MARGIN_M;
    FW_ASSERT(r >= 0); /* a length: the difference cannot overflow */
    return nav_body_m(g, k) >= r - margin;
}

/* The turns a point (x, y) blocks, as NAV_TURN_* bits. */
static uint8_t nav_turn_blocks(const nav_guard_def_t *g, fx_q16_t x, fx_q16_t y)
{
    fx_q16_t r, deg;
    fx_polar(x, y, &r, &deg); /* one reduction for both */
    int k = nav_sector(deg);
    uint8_t blocked = 0;
    if (nav_sector_reaches(g, k, r)) {
        return NAV_TURN_LEFT | NAV_TURN_RIGHT;
    }
    if (nav_sector_reaches(g, k - 1, r)) {
        blocked |= NAV_TURN_LEFT;
    }
    if (nav_sector_reaches(g, k + 1, r)) {
        blocked |= NAV_TURN_RIGHT;
    }
    return blocked;
}

fx_q16_t nav_guard_swing(const nav_guard_def_t *g)
{
    fx_q16_t m = 0; /* the farthest the body reaches from the axle */
    for (int k = 0; k < NAV_GUARD_SECTORS; k++) {
        m = fx_q16_max(m, nav_body_m(g, k));
    }
    /* beyond the rear's wider margin no reading blocks a turn */
    return m == 0 ? 0 : fx_q16_add(m, NAV_GUARD_REAR_MARGIN_M);
}

/* The forward speed below which a turn at w_deg sweeps the body round
 * like a turn on the spot: the turning circle's radius v / w is within half
 * the body's reach (w in rad/s: deg/s times pi/180, 1144/65536). Wider
 * arcs are left alone: stopping their turn, measured on validation, drove
 * Pioneers on into posts and walls they were turning away from.
 * fx_q16_mul(w_rad, reach) / 2 in unsigned arithmetic: both factors are
 * positive, so its rounding and the halving are shifts with no sign to fix
 * up, and w_rad < 2^26 with reach < 2^18 (2.6 m) never saturates (20
 * bytes; tests/unit/test_nav_guard.c, test_turn_sweep_speed, checks the
 * threshold against the signed form). */
static fx_q16_t nav_sweep_speed(fx_q16_t w_deg, fx_q16_t reach)
{
    FW_ASSERT(reach > 0 && reach < (1 << 18));
    uint32_t w_rad = (uint32_t)(((uint64_t)fx_q16_abs(w_deg) * 1144u) >> 16);
    return (fx_q16_t)((((uint64_t)w_rad * (uint32_t)reach + 0x8000u) >> 16) / 2u);
}

void nav_guard_turn(const nav_def_t *d, const nav_sensors_t *s, fx_q16_t v, fx_q16_t *w_deg,
                    nav_command_t *cmd)
{
    fx_q16_t reading[NAV_GUARD_MAX_BEAMS];
    (void)nav_guard_read(&d->guard, s, reading);
    nav_guard_turn_seen(&d->guard, reading, v, w_deg, cmd);
}

void nav_guard_turn_seen(const nav_guard_def_t *g, const fx_q16_t *reading, fx_q16_t v,
                         fx_q16_t *w_deg, nav_command_t *cmd)
{
    cmd->turn_held = 0;
    fx_q16_t blocks_within = nav_guard_swing(g);
    /* the body's reach with the turn's margin (exact: the swing is at most 2.65 m) */
    fx_q16_t reach = blocks_within - (NAV_GUARD_REAR_MARGIN_M - NAV_GUARD_TURN_MARGIN_M);
    if (g->enabled == 0u || *w_deg == 0 || blocks_within == 0 ||
        fx_q16_abs(v) >= nav_sweep_speed(*w_deg, reach)) {
        return;
    }
    uint8_t blocked = 0;
    for (uint8_t k = 0; k < g->n_beams && k < NAV_GUARD_MAX_BEAMS; k++) {
        const nav_guard_beam_t *b = &g->beam[k];
        if (reading[k] > blocks_within) { /* NAV_NO_ECHO among them: FX_Q16_MAX */
            continue;
        }
        fx_q16_t pt[6];
        nav_guard_arc(g, b, reading[k], pt);
        for (int p = 0; p < 6; p += 2) {
            blocked |= nav_turn_blocks(g, pt[p], pt[p + 1]);
        }
    }
    uint8_t want = *w_deg > 0 ? NAV_TURN_LEFT : NAV_TURN_RIGHT;
    if ((blocked & want) != 0u) {
        *w_deg = 0;
        cmd->turn_held = want;
    }
}
