/*
 * hal_robot.c: the descriptions of the robots fgctl knows.
 *
 * Pioneer 2DX (ActivMedia): the front sonar array of the P2 (poses from the
 * P2 operations manual, as used by Player/Stage's p2dx_sonar), Polaroid
 * 6500 transducers that see from about 0.1 m to 5 m with a cone of roughly
 * 25 degrees; front and rear bumpers; a 0.44 m long, 0.38 m wide body whose
 * centre of rotation is 4 cm ahead of its geometric centre; a 0.33 m drive
 * axle; 1.2 m/s top speed (the controller's default limit is 0.6 m/s).
 *
 * Labmate (TRC): a 0.76 x 0.76 m square base (30 x 30 in) with chamfered
 * corners, a belt of 24 sonars every 15 degrees on a 0.38 m radius ring,
 * 12 short-range IR proximity sensors (0.1..0.8 m) every 30 degrees. The
 * axle and speed values are our choices for the simulator (see
 * docs/world-format.md): 0.56 m axle, 1.0 m/s top speed, 0.5 m/s default.
 */
#include <stdio.h>
#include <string.h>

#include "hal/hal_robot.h"

#define DEG (M_PI / 180.0)

static void set_name(char *dst, const char *src)
{
    snprintf(dst, HAL_NAME_MAX, "%s", src);
}

static void add_sensor(hal_robot_desc *d, hal_sensor_kind kind, double x, double y,
                       double heading, double rmin, double rmax, double beam)
{
    if (d->n_sensors >= HAL_MAX_SENSORS) {
        return;
    }
    hal_sensor_desc *s = &d->sensor[d->n_sensors++];
    s->kind = kind;
    s->x = x;
    s->y = y;
    s->heading = heading;
    s->range_min = rmin;
    s->range_max = rmax;
    s->beam = beam;
    s->n_beams = 1;
}

static void set_footprint(hal_robot_desc *d, const double (*v)[2], int n)
{
    d->n_footprint = (uint8_t)n;
    d->radius = 0.0;
    for (int i = 0; i < n; i++) {
        d->footprint[i][0] = v[i][0];
        d->footprint[i][1] = v[i][1];
        double r = hypot(v[i][0], v[i][1]);
        if (r > d->radius) {
            d->radius = r;
        }
    }
}

hal_robot_desc hal_robot_pioneer2dx(void)
{
    static const double sonar[8][3] = {
        {69, 136, 90},   {114, 119, 50},  {148, 78, 30},   {166, 27, 10},
        {166, -27, -10}, {148, -78, -30}, {114, -119, -50}, {69, -136, -90},
    };
    /* x from -0.255 (rear) to 0.185 (front), y +-0.19, corners chamfered. */
    static const double body[8][2] = {
        {0.185, -0.10}, {0.185, 0.10},  {0.12, 0.19},    {-0.20, 0.19},
        {-0.255, 0.12}, {-0.255, -0.12}, {-0.20, -0.19}, {0.12, -0.19},
    };
    hal_robot_desc d;
    memset(&d, 0, sizeof d);
    set_name(d.name, "pioneer2dx");
    set_name(d.model, "pioneer2dx");
    for (int i = 0; i < 8; i++) {
        add_sensor(&d, HAL_SONAR, sonar[i][0] / 1000.0, sonar[i][1] / 1000.0, sonar[i][2] * DEG,
                   0.1, 5.0, 25.0 * DEG);
    }
    add_sensor(&d, HAL_BUMPER, 0.185, 0.0, 0.0, 0.0, 0.0, 180.0 * DEG);
    add_sensor(&d, HAL_BUMPER, -0.255, 0.0, M_PI, 0.0, 0.0, 180.0 * DEG);
    d.wheel_base = 0.33;
    d.wheel_radius = 0.0825; /* 6.5 in wheels */
    d.v_max = 1.2;
    d.w_max = 300.0 * DEG;
    d.wheel_max = 1.2;
    d.accel_max = 1.0;
    d.v_safe = 0.6;
    d.w_safe = 100.0 * DEG;
    set_footprint(&d, body, 8);
    return d;
}

int hal_robot_add_pioneer_rear_sonars(hal_robot_desc *d)
{
    /* x, y mm, heading degrees: ARIA's params/p2dx.p SonarUnit 8-15 (the
     * rear ring mirrors the front one, sonar 8 on the right) */
    static const double sonar[HAL_PIONEER_REAR_SONARS][3] = {
        {-157, -136, -90}, {-203, -119, -130}, {-237, -78, -150}, {-255, -27, -170},
        {-255, 27, 170},   {-237, 78, 150},    {-203, 119, 130},  {-157, 136, 90},
    };
    if (d->n_sensors + HAL_PIONEER_REAR_SONARS > HAL_MAX_SENSORS) {
        return -1;
    }
    int first = d->n_sensors;
    for (int i = 0; i < HAL_PIONEER_REAR_SONARS; i++) {
        add_sensor(d, HAL_SONAR, sonar[i][0] / 1000.0, sonar[i][1] / 1000.0, sonar[i][2] * DEG,
                   0.1, 5.0, 25.0 * DEG);
    }
    return first;
}

hal_robot_desc hal_robot_labmate(void)
{
    static const double body[8][2] = {
        {0.38, -0.30}, {0.38, 0.30},  {0.30, 0.38},   {-0.30, 0.38},
        {-0.38, 0.30}, {-0.38, -0.30}, {-0.30, -0.38}, {0.30, -0.38},
    };
    hal_robot_desc d;
    memset(&d, 0, sizeof d);
    set_name(d.name, "labmate");
    set_name(d.model, "labmate");
    const double ring = 0.38;
    for (int i = 0; i < 24; i++) {
        /* 0, 15, ..., 180, -165, ..., -15: heading in (-180, 180] */
        double h = (i <= 12 ? i : i - 24) * 15.0 * DEG;
        add_sensor(&d, HAL_SONAR, ring * cos(h), ring * sin(h), h, 0.15, 5.0, 25.0 * DEG);
    }
    for (int i = 0; i < 12; i++) {
        double h = (i <= 6 ? i : i - 12) * 30.0 * DEG;
        add_sensor(&d, HAL_IR, ring * cos(h), ring * sin(h), h, 0.1, 0.8, 10.0 * DEG);
    }
    add_sensor(&d, HAL_BUMPER, 0.38, 0.0, 0.0, 0.0, 0.0, 180.0 * DEG);
    add_sensor(&d, HAL_BUMPER, -0.38, 0.0, M_PI, 0.0, 0.0, 180.0 * DEG);
    d.wheel_base = 0.56;
    d.wheel_radius = 0.0762;
    d.v_max = 1.0;
    d.w_max = 120.0 * DEG;
    d.wheel_max = 1.0;
    d.accel_max = 0.5;
    d.v_safe = 0.5;
    d.w_safe = 60.0 * DEG;
    set_footprint(&d, body, 8);
    return d;
}

const char *const hal_robot_models[] = {"pioneer2dx", "labmate", NULL};

int hal_robot_by_model(const char *model, hal_robot_desc *out)
{
    if (!model || !out) {
        return HAL_ERR_ARG;
    }
    if (strcmp(model, "pioneer2dx") == 0) {
        *out = hal_robot_pioneer2dx();
        return HAL_OK;
    }
    if (strcmp(model, "labmate") == 0) {
        *out = hal_robot_labmate();
        return HAL_OK;
    }
    return HAL_ERR_ARG;
}

const char *hal_sensor_kind_name(hal_sensor_kind k)
{
    switch (k) {
    case HAL_SONAR:
        return "sonar";
    case HAL_IR:
        return "ir";
    case HAL_LASER:
        return "laser";
    case HAL_BUMPER:
        return "bumper";
    default:
        return "?";
    }
}

int hal_count_kind(const hal_robot_desc *d, hal_sensor_kind k)
{
    int n = 0;
    for (int i = 0; d && i < d->n_sensors && i < HAL_MAX_SENSORS; i++) {
        n += d->sensor[i].kind == k;
    }
    return n;
}

static int fail(char *why, size_t len, const char *msg)
{
    if (why && len) {
        snprintf(why, len, "%s", msg);
    }
    return HAL_ERR_ARG;
}

int hal_robot_check(const hal_robot_desc *d, char *why, size_t len)
{
    if (!d) {
        return fail(why, len, "no description");
    }
    if (d->n_sensors > HAL_MAX_SENSORS) {
        return fail(why, len, "too many sensors");
    }
    int beams = 0;
    for (int i = 0; i < d->n_sensors; i++) {
        const hal_sensor_desc *s = &d->sensor[i];
        if ((unsigned)s->kind >= HAL_N_KINDS) {
            return fail(why, len, "a sensor of unknown kind");
        }
        if (!(s->beam >= 0.0 && s->beam <= 2.0 * M_PI + 1e-9)) {
            return fail(why, len, "a sensor's beam is outside 0..360 degrees");
        }
        if (s->kind == HAL_BUMPER) {
            continue;
        }
        if (!(s->range_min >= 0.0 && s->range_max > s->range_min && isfinite(s->range_max))) {
            return fail(why, len, "a sensor's range is not 0 <= min < max");
        }
        if (s->kind == HAL_LASER) {
            if (s->n_beams < 1) {
                return fail(why, len, "a laser without beams");
            }
            beams += s->n_beams;
        }
    }
    if (beams > HAL_MAX_SCAN) {
        return fail(why, len, "more laser beams than HAL_MAX_SCAN");
    }
    if (hal_count_kind(d, HAL_BUMPER) > 32) {
        return fail(why, len, "more than 32 bumpers");
    }
    if (!(d->wheel_base > 0.0 && d->v_max > 0.0 && d->w_max > 0.0 && d->wheel_max > 0.0 &&
          d->accel_max > 0.0 && d->v_safe > 0.0 && d->w_safe > 0.0 && d->radius > 0.0)) {
        return fail(why, len, "wheel base, speed limits, acceleration and radius must be positive");
    }
    if (d->n_footprint > HAL_MAX_FOOTPRINT || d->n_footprint == 1 || d->n_footprint == 2) {
        return fail(why, len, "a footprint needs 3..8 vertices (or 0 for a circle)");
    }
    for (int i = 0; i < d->n_footprint; i++) {
        const double *a = d->footprint[i];
        const double *b = d->footprint[(i + 1) % d->n_footprint];
        const double *c = d->footprint[(i + 2) % d->n_footprint];
        double cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
        if (!(cross > 1e-12)) {
            return fail(why, len, "the footprint is not convex and counter-clockwise");
        }
        if (hypot(a[0], a[1]) > d->radius + 1e-9) {
            return fail(why, len, "a footprint vertex lies beyond the radius");
        }
    }
    return HAL_OK;
}

void hal_frame_clear(hal_frame *f, const hal_robot_desc *d)
{
    memset(f, 0, sizeof *f);
    for (int i = 0; i < HAL_MAX_SENSORS; i++) {
        f->range[i] = HAL_NO_ECHO;
    }
    for (int i = 0; i < HAL_MAX_SCAN; i++) {
        f->scan[i] = HAL_NO_ECHO;
    }
    if (d) {
        f->n_ranges = d->n_sensors;
        int beams = 0;
        for (int i = 0; i < d->n_sensors; i++) {
            if (d->sensor[i].kind == HAL_LASER) {
                beams += d->sensor[i].n_beams;
            }
        }
        f->n_scan = (uint16_t)(beams > HAL_MAX_SCAN ? HAL_MAX_SCAN : beams);
    }
    f->pose_source = HAL_POSE_NONE;
}

double hal_norm_angle(double a)
{
    if (!isfinite(a)) {
        return 0.0;
    }
    a = fmod(a, 2.0 * M_PI);
    if (a <= -M_PI) {
        a += 2.0 * M_PI;
    } else if (a > M_PI) {
        a -= 2.0 * M_PI;
    }
    return a;
}
