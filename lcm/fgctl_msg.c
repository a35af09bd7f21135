/* fgctl_msg.c: HAL structures <-> LCM messages, channel and session
 * names (fgctl_msg.h). */
#include "lcm/fgctl_msg.h"

#include <stdio.h>
#include <string.h>

#include "lcm/fgctl_wire.h"

#define SESSION_MAX 64 /* as the client and the server keep them */

void fgctl_msg_channel(char *buf, size_t len, const char *kind, const char *robot)
{
    snprintf(buf, len, "FGCTL_%s_%s", kind, robot);
}

int fgctl_msg_session_ok(const char *s)
{
    if (s == NULL) {
        return 0;
    }
    size_t n = strlen(s);
    if (n < 1 || n >= SESSION_MAX) {
        return 0;
    }
    for (size_t i = 0; i < n; i++) {
        char ch = s[i];
        if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
              ch == '_' || ch == '.' || ch == '-')) {
            return 0;
        }
    }
    return 1;
}

int fgctl_msg_desc_to(const hal_robot_desc *d, fgctl_desc_t *m)
{
    m->robot = (char *)d->name;
    m->model = (char *)d->model;
    m->wheel_base = d->wheel_base;
    m->wheel_radius = d->wheel_radius;
    m->v_max = d->v_max;
    m->w_max = d->w_max;
    m->wheel_max = d->wheel_max;
    m->accel_max = d->accel_max;
    m->v_safe = d->v_safe;
    m->w_safe = d->w_safe;
    m->radius = d->radius;
    m->n_footprint = (int8_t)d->n_footprint;
    m->footprint_x = malloc(sizeof(double) * (size_t)(d->n_footprint + 1));
    m->footprint_y = malloc(sizeof(double) * (size_t)(d->n_footprint + 1));
    m->n_sensors = (int16_t)d->n_sensors;
    m->sensor = malloc(sizeof(fgctl_sensor_t) * (size_t)(d->n_sensors + 1));
    if (!m->footprint_x || !m->footprint_y || !m->sensor) {
        fgctl_msg_desc_free(m);
        return HAL_ERR_IO;
    }
    for (int i = 0; i < d->n_footprint; i++) {
        m->footprint_x[i] = d->footprint[i][0];
        m->footprint_y[i] = d->footprint[i][1];
    }
    for (int i = 0; i < d->n_sensors; i++) {
        const hal_sensor_desc *s = &d->sensor[i];
        fgctl_sensor_t *o = &m->sensor[i];
        o->kind = (int8_t)s->kind;
        o->x = s->x;
        o->y = s->y;
        o->heading = s->heading;
        o->range_min = s->range_min;
        o->range_max = s->range_max;
        o->beam = s->beam;
        o->n_beams = (int16_t)s->n_beams;
    }
    return HAL_OK;
}

int fgctl_msg_desc_real(const hal_robot_desc *d, const char *session, int64_t seq, double t,
                        const char *robot, double goal_x, double goal_y, fgctl_desc_t *m)
{
    memset(m, 0, sizeof *m);
    if (fgctl_msg_desc_to(d, m) != HAL_OK) {
        return HAL_ERR_IO;
    }
    m->session = (char *)session;
    m->seq = seq;
    m->world = (char *)"";
    m->mode = FGCTL_DESC_T_MODE_REALTIME;
    m->dt = 0.1;
    m->timeout = 2.0;
    m->t = t;
    m->robot = (char *)robot;
    m->goal_x = goal_x;
    m->goal_y = goal_y;
    m->goal_radius = 0.2;
    return HAL_OK;
}

void fgctl_msg_desc_free(fgctl_desc_t *m)
{
    free(m->footprint_x);
    free(m->footprint_y);
    free(m->sensor);
    m->footprint_x = m->footprint_y = NULL;
    m->sensor = NULL;
    m->n_footprint = 0;
    m->n_sensors = 0;
}

int fgctl_msg_desc_from(const fgctl_desc_t *m, hal_robot_desc *d, char *why, size_t why_len)
{
    memset(d, 0, sizeof *d);
    if (!m->robot || !m->model || strlen(m->robot) >= HAL_NAME_MAX ||
        strlen(m->model) >= HAL_NAME_MAX) {
        snprintf(why, why_len, "robot or model name missing or over %d characters",
                 HAL_NAME_MAX - 1);
        return HAL_ERR_ARG;
    }
    if (m->n_sensors < 0 || m->n_sensors > HAL_MAX_SENSORS) {
        snprintf(why, why_len, "%d sensors, expected 0..%d", m->n_sensors, HAL_MAX_SENSORS);
        return HAL_ERR_ARG;
    }
    if (m->n_footprint < 0 || m->n_footprint > HAL_MAX_FOOTPRINT) {
        snprintf(why, why_len, "%d footprint vertices, expected 0..%d", m->n_footprint,
                 HAL_MAX_FOOTPRINT);
        return HAL_ERR_ARG;
    }
    strcpy(d->name, m->robot);
    strcpy(d->model, m->model);
    d->wheel_base = m->wheel_base;
    d->wheel_radius = m->wheel_radius;
    d->v_max = m->v_max;
    d->w_max = m->w_max;
    d->wheel_max = m->wheel_max;
    d->accel_max = m->accel_max;
    d->v_safe = m->v_safe;
    d->w_safe = m->w_safe;
    d->radius = m->radius;
    d->n_footprint = (uint8_t)m->n_footprint;
    for (int i = 0; i < m->n_footprint; i++) {
        d->footprint[i][0] = m->footprint_x[i];
        d->footprint[i][1] = m->footprint_y[i];
    }
    d->n_sensors = (uint8_t)m->n_sensors;
    for (int i = 0; i < m->n_sensors; i++) {
        const fgctl_sensor_t *s = &m->sensor[i];
        if (s->kind < 0 || s->kind >= HAL_N_KINDS) {
            snprintf(why, why_len, "sensor %d: kind %d, expected 0..%d", i, s->kind,
                     HAL_N_KINDS - 1);
            return HAL_ERR_ARG;
        }
        if (s->n_beams < 1 || s->n_beams > HAL_MAX_SCAN) {
            snprintf(why, why_len, "sensor %d: %d beams, expected 1..%d", i, s->n_beams,
                     HAL_MAX_SCAN);
            return HAL_ERR_ARG;
        }
        hal_sensor_desc *o = &d->sensor[i];
        o->kind = (hal_sensor_kind)s->kind;
        o->x = s->x;
        o->y = s->y;
        o->heading = s->heading;
        o->range_min = s->range_min;
        o->range_max = s->range_max;
        o->beam = s->beam;
        o->n_beams = (uint16_t)s->n_beams;
    }
    return hal_robot_check(d, why, why_len);
}

void fgctl_msg_frame_to(const hal_frame *f, fgctl_frame_t *m)
{
    m->t = f->t;
    m->n_ranges = (int16_t)f->n_ranges;
    m->range = (double *)f->range;
    m->n_scan = (int16_t)f->n_scan;
    m->scan = (double *)f->scan;
    m->bumpers = (int32_t)f->bumpers;
    m->pose_source = (int8_t)f->pose_source;
    m->x = f->x;
    m->y = f->y;
    m->theta = f->theta;
    for (int i = 0; i < 9; i++) {
        m->pose_cov[i] = f->pose_cov[i / 3][i % 3];
    }
}

static int laser_beams(const hal_robot_desc *d)
{
    int n = 0;
    for (int i = 0; i < d->n_sensors; i++) {
        if (d->sensor[i].kind == HAL_LASER) {
            n += d->sensor[i].n_beams;
        }
    }
    return n;
}

int fgctl_msg_frame_from(const fgctl_frame_t *m, const hal_robot_desc *d, hal_frame *f)
{
    if (m->n_ranges != d->n_sensors || m->n_scan != laser_beams(d) || m->n_scan > HAL_MAX_SCAN ||
        m->pose_source < HAL_POSE_NONE || m->pose_source > HAL_POSE_ODOMETRY) {
        return HAL_ERR_ARG;
    }
    memset(f, 0, sizeof *f);
    f->t = m->t;
    f->seq = (uint32_t)m->seq;
    f->n_ranges = (uint8_t)m->n_ranges;
    for (int i = 0; i < m->n_ranges; i++) {
        f->range[i] = isnan(m->range[i]) ? HAL_NO_ECHO : m->range[i];
    }
    f->n_scan = (uint16_t)m->n_scan;
    for (int i = 0; i < m->n_scan; i++) {
        f->scan[i] = isnan(m->scan[i]) ? HAL_NO_ECHO : m->scan[i];
    }
    f->bumpers = (uint32_t)m->bumpers;
    f->pose_source = (hal_pose_source)m->pose_source;
    f->x = m->x;
    f->y = m->y;
    f->theta = m->theta;
    for (int i = 0; i < 9; i++) {
        f->pose_cov[i / 3][i % 3] = m->pose_cov[i];
    }
    return HAL_OK;
}

int fgctl_msg_world_robots(const fgctl_world_t *m, const char *robot, char *list, size_t len)
{
    int found = 0;
    size_t used = 0;
    list[0] = '\0';
    for (int i = 0; i < m->n_robots; i++) {
        if (strcmp(m->robots[i], robot) == 0) {
            found = 1;
        }
        int k = snprintf(list + used, len - used, "%s%s", i ? ", " : "", m->robots[i]);
        if (k > 0 && used + (size_t)k < len) {
            used += (size_t)k;
        }
    }
    return found;
}

