/* fgctl_wire.c: the LCM messages' bytes walked before decoding
 * (fgctl_wire.h). LCM's encoding: big-endian integers, doubles as their
 * 64 bits, booleans as one byte, a string as an int32 length that counts
 * its NUL then its bytes, arrays as their elements; a message starts with
 * its type's 64-bit hash, nested structs have none. */
#include "lcm/fgctl_wire.h"

#include <stdint.h>
#include <string.h>

typedef struct {
    const uint8_t *p;
    size_t n, at;
    int ok;
} wire_t;

/* The next k bytes as a big-endian two's complement integer (k <= 8). */
static int64_t num(wire_t *w, size_t k)
{
    if (!w->ok || w->n - w->at < k) {
        w->ok = 0;
        return 0;
    }
    uint64_t v = 0;
    for (size_t i = 0; i < k; i++) {
        v = v << 8 | w->p[w->at++];
    }
    if (k < 8 && (v >> (8 * k - 1)) != 0) {
        v |= ~(uint64_t)0 << (8 * k); /* sign-extend */
    }
    return (int64_t)v;
}

static void skip(wire_t *w, size_t k)
{
    if (!w->ok || w->n - w->at < k) {
        w->ok = 0;
        return;
    }
    w->at += k;
}

#define I8(w) skip(w, 1)
#define I32(w) skip(w, 4)
#define I64(w) skip(w, 8)
#define F64(w, k) skip(w, 8 * (size_t)(k))

/* An array count: negative ones are refused. */
static int64_t count(wire_t *w, size_t k)
{
    int64_t c = num(w, k);
    if (c < 0) {
        w->ok = 0;
        return 0;
    }
    return c;
}

/* A string: length >= 1 (its NUL), its last byte NUL. */
static void str(wire_t *w)
{
    int64_t k = num(w, 4);
    if (!w->ok || k < 1 || (uint64_t)k > w->n - w->at || w->p[w->at + (size_t)k - 1] != 0) {
        w->ok = 0;
        return;
    }
    w->at += (size_t)k;
}

static wire_t start(const void *buf, size_t len, int64_t hash)
{
    wire_t w = {buf, len, 0, buf != NULL};
    if (num(&w, 8) != hash) {
        w.ok = 0;
    }
    return w;
}

static long end(const wire_t *w)
{
    return w->ok && w->at <= (size_t)INT32_MAX ? (long)w->at : -1;
}

long fgctl_wire_cmd_len(const void *buf, size_t len)
{
    wire_t w = start(buf, len, __fgctl_cmd_t_get_hash());
    str(&w);    /* session */
    I64(&w);    /* seq */
    I64(&w);    /* client_id */
    I64(&w);    /* frame_seq */
    F64(&w, 2); /* v, w */
    I8(&w);     /* flags */
    I8(&w);     /* has_goal */
    F64(&w, 2); /* goal_x, goal_y */
    return end(&w);
}

long fgctl_wire_hello_len(const void *buf, size_t len)
{
    wire_t w = start(buf, len, __fgctl_hello_t_get_hash());
    str(&w); /* session */
    I64(&w); /* seq */
    I64(&w); /* client_id */
    str(&w); /* robot */
    return end(&w);
}

static void sensor(wire_t *w)
{
    I8(w);     /* kind */
    F64(w, 6); /* x, y, heading, range_min, range_max, beam */
    skip(w, 2); /* n_beams */
}

long fgctl_wire_desc_len(const void *buf, size_t len)
{
    wire_t w = start(buf, len, __fgctl_desc_t_get_hash());
    str(&w);    /* session */
    I64(&w);    /* seq */
    str(&w);    /* world */
    I8(&w);     /* mode */
    F64(&w, 3); /* dt, timeout, t */
    I8(&w);     /* ended */
    str(&w);    /* robot */
    str(&w);    /* model */
    F64(&w, 6); /* start_x, start_y, start_theta, goal_x, goal_y, goal_radius */
    I64(&w);    /* client_id */
    F64(&w, 9); /* wheel_base ... radius */
    int64_t nf = count(&w, 1);
    F64(&w, 2 * nf); /* footprint_x, footprint_y */
    int64_t ns = count(&w, 2);
    for (int64_t i = 0; i < ns && w.ok; i++) {
        sensor(&w);
    }
    return end(&w);
}

long fgctl_wire_frame_len(const void *buf, size_t len)
{
    wire_t w = start(buf, len, __fgctl_frame_t_get_hash());
    str(&w);    /* session */
    I64(&w);    /* seq */
    str(&w);    /* robot */
    F64(&w, 1); /* t */
    F64(&w, count(&w, 2)); /* n_ranges, range */
    F64(&w, count(&w, 2)); /* n_scan, scan */
    I32(&w);    /* bumpers */
    I8(&w);     /* pose_source */
    F64(&w, 3); /* x, y, theta */
    F64(&w, 9); /* pose_cov */
    return end(&w);
}

long fgctl_wire_world_len(const void *buf, size_t len)
{
    wire_t w = start(buf, len, __fgctl_world_t_get_hash());
    str(&w);    /* session */
    I64(&w);    /* seq */
    str(&w);    /* world */
    F64(&w, 2); /* width, height */
    I8(&w);     /* mode */
    F64(&w, 2); /* dt, t */
    I64(&w);    /* step */
    int64_t nr = count(&w, 2);
    for (int64_t i = 0; i < nr && w.ok; i++) {
        str(&w); /* robots[i] */
    }
    str(&w); /* text */
    return end(&w);
}

static void robot_status(wire_t *w)
{
    str(w);    /* robot */
    F64(w, 7); /* x, y, theta, v, w, cmd_v, cmd_w */
    I32(w);    /* collisions */
    I8(w);     /* touching */
    F64(w, 3); /* distance, goal_x, goal_y */
    I8(w);     /* reached_goal */
    F64(w, 1); /* t_reached */
    I8(w);     /* client */
    I64(w);    /* client_id */
}

long fgctl_wire_status_len(const void *buf, size_t len)
{
    wire_t w = start(buf, len, __fgctl_status_t_get_hash());
    str(&w);    /* session */
    I64(&w);    /* seq */
    F64(&w, 1); /* t */
    I8(&w);     /* mode */
    I8(&w);     /* all_reached */
    int64_t nr = count(&w, 2);
    for (int64_t i = 0; i < nr && w.ok; i++) {
        robot_status(&w);
    }
    I8(&w); /* paused */
    return end(&w);
}

long fgctl_wire_state_len(const void *buf, size_t len)
{
    wire_t w = start(buf, len, __fgctl_state_t_get_hash());
    str(&w);    /* session */
    I64(&w);    /* seq */
    str(&w);    /* robot */
    F64(&w, 1); /* t */
    I8(&w);     /* base */
    str(&w);    /* base_name */
    I8(&w);     /* selector */
    I8(&w);     /* status */
    I8(&w);     /* primed */
    F64(&w, 3); /* mem_dist, goal_dist, goal_bearing */
    I32(&w);    /* wall_steps */
    I8(&w);     /* escaping */
    I8(&w);     /* searching */
    I8(&w);     /* range_halved */
    F64(&w, 4); /* v_asked, w_asked, v, w */
    I8(&w);     /* guard */
    F64(&w, 1); /* v_limit */
    I8(&w);     /* turn_held */
    int64_t ni = count(&w, 1);
    F64(&w, ni); /* inputs */
    for (int64_t i = 0; i < ni && w.ok; i++) {
        str(&w); /* input_names[i] */
    }
    int64_t nf = count(&w, 1);
    skip(&w, 2 * (size_t)nf); /* fired_rule */
    F64(&w, nf);              /* fired_degree */
    for (int64_t i = 0; i < nf && w.ok; i++) {
        str(&w); /* fired_text[i] */
    }
    return end(&w);
}

long fgctl_wire_control_len(const void *buf, size_t len)
{
    wire_t w = start(buf, len, __fgctl_control_t_get_hash());
    str(&w); /* session */
    I64(&w); /* seq */
    I64(&w); /* sender_id */
    I8(&w);  /* op */
    return end(&w);
}

/* The decoder reads exactly the bytes the walker passed, so it cannot
 * fail. Were it to (the walker and the .lcm disagreeing), a message it
 * decoded in full is freed; one it failed half-way through cannot be
 * freed safely (its arrays' later elements are not set) and is left. */
#define WIRE_DECODE(name, T)                                                                      \
    int fgctl_wire_decode_##name(const void *buf, size_t len, T *m)                               \
    {                                                                                             \
        memset(m, 0, sizeof *m);                                                                  \
        long n = fgctl_wire_##name##_len(buf, len);                                               \
        if (n < 0) {                                                                              \
            return -1;                                                                            \
        }                                                                                         \
        int got = T##_decode(buf, 0, (int)n, m);                                                  \
        if (got >= 0 && got != (int)n) {                                                          \
            T##_decode_cleanup(m);                                                                \
        }                                                                                         \
        if (got != (int)n) {                                                                      \
            memset(m, 0, sizeof *m);                                                              \
            return -1;                                                                            \
        }                                                                                         \
        return 0;                                                                                 \
    }

WIRE_DECODE(cmd, fgctl_cmd_t)
WIRE_DECODE(hello, fgctl_hello_t)
WIRE_DECODE(desc, fgctl_desc_t)
WIRE_DECODE(frame, fgctl_frame_t)
WIRE_DECODE(world, fgctl_world_t)
WIRE_DECODE(status, fgctl_status_t)
WIRE_DECODE(state, fgctl_state_t)
WIRE_DECODE(control, fgctl_control_t)
