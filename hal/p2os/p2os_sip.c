/* p2os_sip.c: model parameters, SIP parsing and encoding, dead reckoning
 * (p2os_sip.h). */
#include "hal/p2os/p2os_sip.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hal/hal.h"
#include "hal/p2os/p2os_cmd.h"

/* The front sonar rings of ARIA's params files: the 2DX-sized bodies, and
 * the 4-wheel AT bodies whose ring sits 78 mm further forward. */
static const p2os_sonar_ring ring_dx = {
    {69, 136, 90},   {114, 119, 50},  {148, 78, 30},   {166, 27, 10},
    {166, -27, -10}, {148, -78, -30}, {114, -119, -50}, {69, -136, -90},
};
static const p2os_sonar_ring ring_at = {
    {147, 136, 90},  {193, 119, 50},  {227, 79, 30},   {245, 27, 10},
    {245, -27, -10}, {227, -79, -30}, {193, -119, -50}, {147, -136, -90},
};

/*
 * One row per subclass, copied by hand from ARIA's robot parameter files,
 * params/<subclass>.p of ARIA 2.9 (as in AriaCoda): DistConvFactor,
 * AngleConvFactor, VelConvFactor, RangeConvFactor, DiffConvFactor,
 * Vel2Divisor, MaxVelocity, MaxRVelocity, RobotRadius, RobotWidth,
 * RobotLengthFront, RobotLengthRear, SonarUnit 0..7. The files write the
 * angle factor rounded as 0.00153; it is 2 pi / 4096 = 0.0015340. Where a
 * file gives RobotLengthFront/Rear as 0 (p2pb, p2pp, peoplebot-sh) ARIA
 * takes half of RobotLength (513 mm): 256.5 each.
 */
const p2os_params p2os_params_table[] = {
    /* subclass      dist   angle     vel  range  diff    vel2  maxv    maxrv  radius width front  rear   sonar */
    {"p2dx",         0.84,  0.001534, 1.0, 0.268, 0.0056, 20.0, 2200.0, 500.0, 250.0, 425.0, 210.0, 301.0, &ring_dx},
    {"p2de",         0.969, 0.001534, 1.0, 0.268, 0.0056, 20.0, 2200.0, 500.0, 250.0, 425.0, 210.0, 301.0, &ring_dx},
    {"p2df",         0.485, 0.001534, 1.0, 0.268, 0.006,  20.0, 2200.0, 500.0, 250.0, 425.0, 210.0, 301.0, &ring_dx},
    {"p2d8",         0.485, 0.001534, 1.0, 1.0,   0.0056, 20.0, 2200.0, 500.0, 250.0, 425.0, 210.0, 301.0, &ring_dx},
    {"p2d8+",        0.485, 0.001534, 1.0, 1.0,   0.0056, 20.0, 2200.0, 500.0, 250.0, 425.0, 210.0, 301.0, &ring_dx},
    {"p2at",         1.32,  0.001534, 1.0, 0.268, 0.0034, 20.0, 1200.0, 300.0, 500.0, 505.0, 313.0, 313.0, &ring_at},
    {"p2at8",        1.32,  0.001534, 1.0, 1.0,   0.0034, 20.0, 1200.0, 300.0, 500.0, 505.0, 313.0, 313.0, &ring_at},
    {"p2at8+",       0.465, 0.001534, 1.0, 1.0,   0.0034, 20.0, 1200.0, 300.0, 500.0, 505.0, 313.0, 313.0, &ring_at},
    {"p2ce",         0.826, 0.001534, 1.0, 0.268, 0.0057, 20.0, 2200.0, 500.0, 250.0, 425.0, 210.0, 301.0, &ring_dx},
    {"p2pb",         0.424, 0.001534, 1.0, 0.268, 0.0056, 20.0, 2200.0, 500.0, 300.0, 425.0, 256.5, 256.5, &ring_dx},
    {"p2pp",         0.485, 0.001534, 1.0, 0.268, 0.006,  20.0, 2200.0, 500.0, 300.0, 425.0, 256.5, 256.5, &ring_dx},
    {"p3dx",         0.485, 0.001534, 1.0, 1.0,   0.0056, 20.0, 2200.0, 500.0, 250.0, 425.0, 210.0, 301.0, &ring_dx},
    {"p3dx-sh",      1.0,   0.001534, 1.0, 1.0,   0.0056, 20.0, 2200.0, 500.0, 250.0, 425.0, 210.0, 301.0, &ring_dx},
    {"p3at",         0.465, 0.001534, 1.0, 1.0,   0.0034, 20.0, 1200.0, 300.0, 500.0, 505.0, 313.0, 313.0, &ring_at},
    {"p3at-sh",      1.0,   0.001534, 1.0, 1.0,   0.0034, 20.0, 1200.0, 300.0, 500.0, 505.0, 313.0, 313.0, &ring_at},
    {"peoplebot-sh", 1.0,   0.001534, 1.0, 1.0,   0.006,  20.0, 2200.0, 500.0, 340.0, 425.0, 256.5, 256.5, &ring_dx},
    {NULL, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, NULL},
};

static int eq_nocase(const char *a, const char *b)
{
    for (;; a++, b++) {
        int ca = tolower((unsigned char)*a), cb = tolower((unsigned char)*b);
        if (ca != cb) {
            return 0;
        }
        if (ca == '\0') {
            return 1;
        }
    }
}

const p2os_params *p2os_params_for(const char *subclass)
{
    if (subclass == NULL) {
        return NULL;
    }
    for (const p2os_params *p = p2os_params_table; p->subclass != NULL; p++) {
        if (eq_nocase(p->subclass, subclass)) {
            return p;
        }
    }
    return NULL;
}

const p2os_params *p2os_params_p2dx(void)
{
    return &p2os_params_table[0];
}

const char *p2os_params_names(char *buf, size_t len)
{
    size_t off = 0;
    if (len == 0) {
        return buf;
    }
    buf[0] = '\0';
    for (const p2os_params *p = p2os_params_table; p->subclass != NULL && off < len; p++) {
        int n = snprintf(buf + off, len - off, "%s%s", off ? ", " : "", p->subclass);
        off += n > 0 ? (size_t)n : 0;
    }
    return buf;
}

int p2os_sip_parse(const p2os_packet *p, p2os_sip *s)
{
    memset(s, 0, sizeof *s);
    if (!p2os_is_sip(p->type) || p->len < P2OS_SIP_MIN) {
        return -1;
    }
    p2os_reader r;
    p2os_reader_init(&r, p);
    s->type = p->type;
    s->x = p2os_get_u16(&r) & 0x7FFFu;
    s->y = p2os_get_u16(&r) & 0x7FFFu;
    s->th = p2os_get_s16(&r);
    s->lvel = p2os_get_s16(&r);
    s->rvel = p2os_get_s16(&r);
    s->battery = p2os_get_u8(&r);
    s->stall_bumpers = p2os_get_u16(&r);
    s->control = p2os_get_s16(&r);
    s->flags = p2os_get_u16(&r);
    s->compass = p2os_get_u8(&r);
    uint8_t n = p2os_get_u8(&r);
    if (r.overrun || (size_t)n * 3 > p2os_reader_left(&r) || n > P2OS_SIP_MAX_SONAR) {
        return -1;
    }
    s->n_sonar = n;
    for (uint8_t i = 0; i < n; i++) {
        s->sonar_num[i] = p2os_get_u8(&r);
        s->sonar_range[i] = p2os_get_u16(&r);
    }
    if (p2os_reader_left(&r) >= 5) {
        s->has_io = 1;
        s->timer = p2os_get_u16(&r);
        s->analog = p2os_get_u8(&r);
        s->digin = p2os_get_u8(&r);
        s->digout = p2os_get_u8(&r);
    }
    s->extra = (uint8_t)p2os_reader_left(&r);
    return r.overrun ? -1 : 0;
}

int p2os_sip_encode(const p2os_sip *s, p2os_packet *p)
{
    p2os_writer w;
    p2os_writer_init(&w, p, p2os_is_sip(s->type) ? s->type : (uint8_t)P2OS_PKT_SIP_STOPPED);
    if (s->n_sonar > P2OS_SIP_MAX_SONAR) {
        return -1;
    }
    p2os_put_u16(&w, s->x & 0x7FFFu);
    p2os_put_u16(&w, s->y & 0x7FFFu);
    p2os_put_s16(&w, s->th);
    p2os_put_s16(&w, s->lvel);
    p2os_put_s16(&w, s->rvel);
    p2os_put_u8(&w, s->battery);
    p2os_put_u16(&w, s->stall_bumpers);
    p2os_put_s16(&w, s->control);
    p2os_put_u16(&w, s->flags);
    p2os_put_u8(&w, s->compass);
    p2os_put_u8(&w, s->n_sonar);
    for (uint8_t i = 0; i < s->n_sonar; i++) {
        p2os_put_u8(&w, s->sonar_num[i]);
        p2os_put_u16(&w, s->sonar_range[i]);
    }
    if (s->has_io) {
        p2os_put_u16(&w, s->timer);
        p2os_put_u8(&w, s->analog);
        p2os_put_u8(&w, s->digin);
        p2os_put_u8(&w, s->digout);
    }
    return w.overrun ? -1 : 0;
}

int32_t p2os_wrap15_delta(uint16_t from, uint16_t to)
{
    int32_t d = (int32_t)((uint32_t)(to - from) & 0x7FFFu);
    return d >= 0x4000 ? d - 0x8000 : d;
}

void p2os_odom_reset(p2os_odom *o)
{
    memset(o, 0, sizeof *o);
}

void p2os_odom_reanchor(p2os_odom *o)
{
    o->have = 0;
}

void p2os_odom_update(p2os_odom *o, const p2os_params *pr, const p2os_sip *s)
{
    if (!o->have) {
        o->have = 1;
        o->last_x = s->x & 0x7FFFu;
        o->last_y = s->y & 0x7FFFu;
        o->sum_x = 0;
        o->sum_y = 0;
        o->th_anchor = s->th;
        o->ax = o->x;
        o->ay = o->y;
        o->ath = o->theta;
        return;
    }
    int32_t dx = p2os_wrap15_delta(o->last_x, s->x & 0x7FFFu);
    int32_t dy = p2os_wrap15_delta(o->last_y, s->y & 0x7FFFu);
    o->last_x = s->x & 0x7FFFu;
    o->last_y = s->y & 0x7FFFu;
    o->sum_x += dx;
    o->sum_y += dy;
    /* The robot's counters are in its own frame, whose axes make the angle
     * th_anchor with the robot's heading at the anchor; rotate them into
     * the frame of the anchor pose. */
    double rot = o->ath - (double)o->th_anchor * pr->angle_conv;
    double c = cos(rot), sn = sin(rot);
    double fx = (double)o->sum_x * pr->dist_conv / 1000.0;
    double fy = (double)o->sum_y * pr->dist_conv / 1000.0;
    double nx = o->ax + c * fx - sn * fy;
    double ny = o->ay + sn * fx + c * fy;
    o->dist += hypot(nx - o->x, ny - o->y);
    o->x = nx;
    o->y = ny;
    o->theta = hal_norm_angle(o->ath + (double)((int32_t)s->th - (int32_t)o->th_anchor) * pr->angle_conv);
}
