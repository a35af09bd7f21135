/*
 * p2os_sip.h: the robot's side of P2OS: per-model conversion factors, the
 * standard information packet (SIP) and dead reckoning from its 15-bit
 * position counters (docs/p2os.md).
 *
 * SIP (packet type 0x32 stopped, 0x33 moving), after the type byte, all
 * little-endian:
 *
 *   u16 X, u16 Y      position, DistConv mm per unit, 15 bits (wrap at 0x8000)
 *   s16 Th            heading, AngleConv rad per unit (4096 per turn)
 *   s16 L, s16 R      wheel velocities, VelConv mm/s per unit
 *   u8  battery       0.1 V
 *   u16 stall/bumpers low byte: bit 0 left wheel stalled, bits 1-7 rear
 *                     bumpers; high byte: bit 0 right wheel stalled, bits
 *                     1-7 front bumpers
 *   s16 control       the heading setpoint (angle units)
 *   u16 flags         bit 0 motors enabled, bits 1-4 sonar arrays on,
 *                     bit 5 e-stop pressed
 *   u8  compass       2 degrees per unit
 *   u8  n             sonar readings in this packet, then n times:
 *         u8 number, u16 range (RangeConv mm per unit)
 *   then, when present: u16 timer, u8 analog, u8 digital in, u8 digital out;
 *   newer firmware appends more (battery x10, charge state, rotvel, ...):
 *   bytes after these are ignored.
 */
#ifndef P2OS_SIP_H
#define P2OS_SIP_H

#include <stddef.h>
#include <stdint.h>

#include "hal/p2os/p2os_packet.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The front sonar ring of a model: sonars 0..7, each x mm, y mm, heading
 * degrees (ARIA's SonarUnit lines). */
typedef int16_t p2os_sonar_ring[8][3];

/* Conversion factors, limits and geometry of one robot model (ARIA's
 * params/<subclass>.p). */
typedef struct {
    const char *subclass;
    double dist_conv;  /* mm per position unit */
    double angle_conv; /* rad per heading unit */
    double vel_conv;   /* mm/s per wheel-velocity unit */
    double range_conv; /* mm per sonar range unit */
    double diff_conv;  /* rad/mm: angular speed = (vr - vl) / 2 * diff_conv */
    double vel2_div;   /* mm/s per VEL2 wheel count */
    double max_vel;    /* mm/s, the model's top translational speed */
    double max_rvel;   /* deg/s, the model's top rotational speed */
    double radius;     /* mm, RobotRadius */
    double width;      /* mm, RobotWidth */
    double length_front, length_rear; /* mm from the centre of rotation */
    const p2os_sonar_ring *sonar;     /* the front ring's poses */
} p2os_params;

/* The models known, one per subclass, ending with a NULL subclass: the
 * Pioneer 2 and 3 family of ARIA's params folder (docs/p2os.md). */
extern const p2os_params p2os_params_table[];
/* A model by subclass (case-insensitive), or NULL when unknown. */
const p2os_params *p2os_params_for(const char *subclass);
/* The Pioneer 2DX's (before a robot has named its subclass). */
const p2os_params *p2os_params_p2dx(void);
/* The known subclasses, ", "-separated, into buf (for messages). */
const char *p2os_params_names(char *buf, size_t len);

#define P2OS_SIP_MIN 19 /* data bytes before the sonar readings */
#define P2OS_SIP_MAX_SONAR ((P2OS_DATA_MAX - P2OS_SIP_MIN) / 3) /* 59 */
#define P2OS_NO_ECHO_MM 5000.0 /* a reading this far or farther: no echo */

typedef struct {
    uint8_t type;           /* 0x32 or 0x33 */
    uint16_t x, y;          /* raw, 0..0x7FFF */
    int16_t th;             /* raw */
    int16_t lvel, rvel;     /* raw */
    uint8_t battery;        /* 0.1 V */
    uint16_t stall_bumpers;
    int16_t control;
    uint16_t flags;
    uint8_t compass;
    uint8_t n_sonar;
    uint8_t sonar_num[P2OS_SIP_MAX_SONAR];
    uint16_t sonar_range[P2OS_SIP_MAX_SONAR];
    int has_io;             /* the timer / analog / digital block was there */
    uint16_t timer;
    uint8_t analog, digin, digout;
    uint8_t extra;          /* bytes after what is parsed (ignored) */
} p2os_sip;

/* Parse a SIP. 0, or -1 when p is not a SIP or is too short for the fields
 * and sonar readings it announces (the fields are then unspecified). */
int p2os_sip_parse(const p2os_packet *p, p2os_sip *s);
/* Build a SIP packet (the emulator's). 0, or -1 with more than
 * P2OS_SIP_MAX_SONAR readings (with has_io: 1 fewer fits). */
int p2os_sip_encode(const p2os_sip *s, p2os_packet *p);

static inline unsigned p2os_sip_front_bumpers(const p2os_sip *s) { return (s->stall_bumpers >> 9) & 0x7Fu; }
static inline unsigned p2os_sip_rear_bumpers(const p2os_sip *s) { return (s->stall_bumpers >> 1) & 0x7Fu; }
static inline int p2os_sip_left_stall(const p2os_sip *s) { return s->stall_bumpers & 1u; }
static inline int p2os_sip_right_stall(const p2os_sip *s) { return (s->stall_bumpers >> 8) & 1u; }
static inline int p2os_sip_motors_on(const p2os_sip *s) { return s->flags & 1u; }
static inline unsigned p2os_sip_sonars_on(const p2os_sip *s) { return (s->flags >> 1) & 0xFu; }
static inline int p2os_sip_estop(const p2os_sip *s) { return (s->flags >> 5) & 1u; }

/* The signed change of a 15-bit counter from `from` to `to`: the shorter
 * way round (-0x4000..0x3FFF). */
int32_t p2os_wrap15_delta(uint16_t from, uint16_t to);

/*
 * Dead reckoning in the frame the robot had at the first SIP after
 * p2os_odom_reset (x forward, y left, theta counter-clockwise): position
 * from the sum of the 15-bit counter changes (kept as integers, so no
 * rounding accumulates), heading from the difference of Th to the first
 * SIP's. After p2os_odom_reanchor (the robot's counters restarted, e.g. it
 * was switched off and on) the next SIP continues from the current pose.
 */
typedef struct {
    int have;                /* a SIP has been taken since the (re)anchor */
    uint16_t last_x, last_y; /* the counters last seen */
    int64_t sum_x, sum_y;    /* counter change since the anchor, units */
    int16_t th_anchor;       /* Th at the anchor */
    double ax, ay, ath;      /* the pose at the anchor: m, m, rad */
    double x, y, theta;      /* the pose now: m, m, rad in (-pi, pi] */
    double dist;             /* m travelled since the reset */
} p2os_odom;

void p2os_odom_reset(p2os_odom *o);
void p2os_odom_reanchor(p2os_odom *o);
void p2os_odom_update(p2os_odom *o, const p2os_params *pr, const p2os_sip *s);

#ifdef __cplusplus
}
#endif

#endif /* P2OS_SIP_H */
