/* vw_model.c: the viewer's model of a run, fed message by message
 * (vw_model.h). */
#include "host/view/vw_model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lcm/fgctl_msg.h"
#include "host/simulator/world.h"
#include "lcm/fgctl_wire.h"

void vw_model_init(vw_model *m, const char *want_session)
{
    memset(m, 0, sizeof *m);
    m->want_session = want_session;
    vw_buf_init(&m->obstacles);
}

void vw_model_free(vw_model *m)
{
    for (int i = 0; i < m->n_robots; i++) {
        free(m->robot[i].trail);
    }
    free(m->world_text);
    vw_buf_free(&m->obstacles);
    const char *want = m->want_session;
    vw_model_init(m, want);
}

void vw_model_reset(vw_model *m)
{
    uint64_t sv = m->scene_version, v = m->version;
    int n_only = m->n_only;
    const char *only[VW_MAX_ONLY];
    uint64_t heard[VW_MAX_ONLY];
    memcpy(only, m->only, sizeof only);
    memcpy(heard, m->only_heard, sizeof heard);
    vw_model_free(m);
    m->scene_version = sv + 1;
    m->version = v + 1;
    m->n_only = n_only;
    memcpy(m->only, only, sizeof only);
    memcpy(m->only_heard, heard, sizeof heard);
}

int vw_channel_known(const char *ch)
{
    static const char *const fixed[] = {"FGCTL_WORLD", "FGCTL_STATUS", "FGCTL_HELLO"};
    static const char *const per_robot[] = {"FGCTL_DESC_", "FGCTL_FRAME_", "FGCTL_CMD_",
                                            "FGCTL_STATE_"};
    for (size_t i = 0; i < 3; i++) {
        if (strcmp(ch, fixed[i]) == 0) {
            return 1;
        }
    }
    for (size_t i = 0; i < 4; i++) {
        size_t k = strlen(per_robot[i]);
        if (strncmp(ch, per_robot[i], k) == 0 && ch[k] != '\0' && strlen(ch + k) < HAL_NAME_MAX) {
            return 1;
        }
    }
    return 0;
}

const vw_robot *vw_model_robot(const vw_model *m, const char *name)
{
    for (int i = 0; i < m->n_robots; i++) {
        if (strcmp(m->robot[i].name, name) == 0) {
            return &m->robot[i];
        }
    }
    return NULL;
}

static vw_robot *robot_of(vw_model *m, const char *name)
{
    vw_robot *r = (vw_robot *)vw_model_robot(m, name);
    if (r != NULL || m->n_robots >= VW_MAX_ROBOTS || name[0] == '\0' ||
        strlen(name) >= HAL_NAME_MAX) {
        return r;
    }
    r = &m->robot[m->n_robots++];
    memset(r, 0, sizeof *r);
    snprintf(r->name, sizeof r->name, "%s", name);
    r->x = r->y = r->th = NAN;
    m->scene_version++;
    return r;
}

/* 1 when the message's session is the one watched (the first one taken
 * sets it). */
static int session_ok(vw_model *m, const char *s)
{
    if (m->session[0] == '\0' && (m->want_session == NULL || strcmp(m->want_session, s) == 0)) {
        snprintf(m->session, sizeof m->session, "%.63s", s);
    }
    if (strcmp(m->session, s) != 0) {
        m->other_session++;
        return 0;
    }
    return 1;
}

static void trail_add(vw_robot *r, double x, double y)
{
    if (!isfinite(x) || !isfinite(y)) {
        return;
    }
    if (r->n_trail > 0) {
        double *last = &r->trail[2 * (r->n_trail - 1)];
        if (hypot(x - last[0], y - last[1]) < VW_TRAIL_STEP) {
            return;
        }
    }
    if (r->n_trail == VW_TRAIL_MAX) { /* keep the whole run at half the detail */
        for (int i = 0; i < VW_TRAIL_MAX / 2; i++) {
            r->trail[2 * i] = r->trail[4 * i];
            r->trail[2 * i + 1] = r->trail[4 * i + 1];
        }
        r->n_trail = VW_TRAIL_MAX / 2;
    }
    if (r->n_trail == r->cap_trail) {
        int cap = r->cap_trail ? 2 * r->cap_trail : 256;
        double *t = realloc(r->trail, 2 * (size_t)cap * sizeof *t);
        if (t == NULL) {
            return;
        }
        r->trail = t;
        r->cap_trail = cap;
    }
    r->trail[2 * r->n_trail] = x;
    r->trail[2 * r->n_trail + 1] = y;
    r->n_trail++;
}

/* The world file's obstacles as JSON: walls as segments, circles as
 * centre and radius, boxes and polygons as their outlines. */
static void obstacles_of(vw_model *m, const char *text)
{
    vw_buf_reset(&m->obstacles);
    vw_put(&m->obstacles, "[");
    world_t w;
    world_init(&w);
    char err[WORLD_ERR_MAX];
    if (text != NULL && text[0] != '\0' && world_parse(&w, text, "world", err, sizeof err) == 0) {
        geom_vec pt[WORLD_MAX_POLY];
        for (int i = 0; i < w.n_obj; i++) {
            const world_obj *o = &w.obj[i];
            vw_put(&m->obstacles, "%s", i ? "," : "");
            if (o->kind == WORLD_CIRCLE) {
                vw_put(&m->obstacles, "{\"circle\":[%.4f,%.4f,%.4f]}", o->c.x, o->c.y, o->r);
                continue;
            }
            int n = world_obj_outline(o, pt, WORLD_MAX_POLY);
            vw_put(&m->obstacles, "{\"%s\":[", o->kind == WORLD_WALL ? "wall" : "poly");
            for (int k = 0; k < n; k++) {
                vw_put(&m->obstacles, "%s%.4f,%.4f", k ? "," : "", pt[k].x, pt[k].y);
            }
            vw_put(&m->obstacles, "]}");
        }
    }
    world_free(&w);
    vw_put(&m->obstacles, "]");
}

static int feed_world(vw_model *m, const fgctl_world_t *w)
{
    if (m->want_session == NULL && m->session[0] != '\0' && strcmp(m->session, w->session) != 0) {
        vw_model_reset(m); /* a new run: follow it */
    }
    if (!session_ok(m, w->session)) {
        return VW_IGNORED;
    }
    int changed = !m->have_world || strcmp(m->world, w->world) != 0 ||
                  (m->world_text == NULL) != (w->text[0] == '\0') ||
                  (m->world_text != NULL && strcmp(m->world_text, w->text) != 0);
    m->have_world = 1;
    snprintf(m->world, sizeof m->world, "%.63s", w->world);
    m->width = w->width;
    m->height = w->height;
    m->mode = w->mode;
    m->dt = w->dt;
    m->t = w->t;
    m->step = w->step;
    if (changed) {
        free(m->world_text);
        m->world_text = w->text[0] != '\0' ? strdup(w->text) : NULL;
        obstacles_of(m, m->world_text);
        m->scene_version++;
    }
    for (int i = 0; i < w->n_robots; i++) {
        (void)robot_of(m, w->robots[i]);
    }
    return VW_TAKEN;
}

static int feed_desc(vw_model *m, const fgctl_desc_t *d)
{
    if (!session_ok(m, d->session)) {
        return VW_IGNORED;
    }
    vw_robot *r = robot_of(m, d->robot);
    hal_robot_desc desc;
    char why[256];
    if (r == NULL || fgctl_msg_desc_from(d, &desc, why, sizeof why) != HAL_OK) {
        return VW_BAD;
    }
    if (!r->have_desc || memcmp(&desc, &r->desc, sizeof desc) != 0 || r->goal_x != d->goal_x ||
        r->goal_y != d->goal_y) {
        m->scene_version++;
    }
    r->desc = desc;
    r->have_desc = 1;
    r->goal_x = d->goal_x;
    r->goal_y = d->goal_y;
    r->goal_radius = d->goal_radius;
    return VW_TAKEN;
}

static int feed_frame(vw_model *m, const fgctl_frame_t *f)
{
    if (!session_ok(m, f->session)) {
        return VW_IGNORED;
    }
    vw_robot *r = robot_of(m, f->robot);
    if (r == NULL || f->n_ranges > HAL_MAX_SENSORS) {
        return VW_BAD;
    }
    r->have_frame = 1;
    r->t = f->t;
    r->seq = f->seq;
    r->n_ranges = f->n_ranges;
    memcpy(r->range, f->range, (size_t)f->n_ranges * sizeof *r->range);
    r->bumpers = f->bumpers;
    r->pose_source = f->pose_source;
    r->ex = f->x;
    r->ey = f->y;
    r->eth = f->theta;
    if (!r->have_status) {
        trail_add(r, f->x, f->y);
    }
    return VW_TAKEN;
}

static int feed_status(vw_model *m, const fgctl_status_t *s)
{
    if (!session_ok(m, s->session)) {
        return VW_IGNORED;
    }
    m->t = s->t;
    m->step = s->seq;
    m->mode = s->mode;
    m->paused = s->paused;
    for (int i = 0; i < s->n_robots; i++) {
        const fgctl_robot_status_t *rs = &s->robots[i];
        vw_robot *r = robot_of(m, rs->robot);
        if (r == NULL) {
            continue;
        }
        r->have_status = 1;
        r->x = rs->x;
        r->y = rs->y;
        r->th = rs->theta;
        r->v = rs->v;
        r->w = rs->w;
        r->cmd_v = rs->cmd_v;
        r->cmd_w = rs->cmd_w;
        r->collisions = rs->collisions;
        r->touching = rs->touching;
        r->distance = rs->distance;
        r->reached = rs->reached_goal;
        r->t_reached = rs->t_reached;
        r->client = rs->client;
        trail_add(r, rs->x, rs->y);
    }
    return VW_TAKEN;
}

static int feed_state(vw_model *m, const fgctl_state_t *s)
{
    if (!session_ok(m, s->session)) {
        return VW_IGNORED;
    }
    vw_robot *r = robot_of(m, s->robot);
    if (r == NULL) {
        return VW_BAD;
    }
    r->have_state = 1;
    r->st.seq = s->seq;
    snprintf(r->st.base, sizeof r->st.base, "%.3s", s->base_name);
    r->st.selector = s->selector;
    r->st.status = s->status;
    r->st.primed = s->primed;
    r->st.escaping = s->escaping;
    r->st.searching = s->searching;
    r->st.range_halved = s->range_halved;
    r->st.guard = s->guard;
    r->st.turn_held = s->turn_held;
    r->st.mem_dist = s->mem_dist;
    r->st.goal_dist = s->goal_dist;
    r->st.goal_bearing = s->goal_bearing;
    r->st.v_asked = s->v_asked;
    r->st.w_asked = s->w_asked;
    r->st.v = s->v;
    r->st.w = s->w;
    r->st.v_limit = s->v_limit;
    r->st.wall_steps = s->wall_steps;
    r->st.n_fired = s->n_fired < VW_FIRED ? s->n_fired : VW_FIRED;
    for (int k = 0; k < r->st.n_fired; k++) {
        r->st.degree[k] = s->fired_degree[k];
        snprintf(r->st.text[k], VW_TEXT_MAX, "%s", s->fired_text[k]);
    }
    return VW_TAKEN;
}

/* Decode as T through the wire walk, hand it to fn, free it. */
#define VW_FEED(T, name, fn)                                                                      \
    do {                                                                                          \
        T msg;                                                                                    \
        if (fgctl_wire_decode_##name(data, len, &msg) != 0) {                                     \
            rc = VW_BAD;                                                                          \
        } else {                                                                                  \
            rc = fn(m, &msg);                                                                     \
            T##_decode_cleanup(&msg);                                                             \
        }                                                                                         \
    } while (0)

int vw_model_only(vw_model *m, const char *ch)
{
    if (m->n_only == VW_MAX_ONLY) {
        return -1;
    }
    m->only[m->n_only++] = ch;
    return 0;
}

/* 1 when --channel lets ch in (and counts it). */
static int only_ok(vw_model *m, const char *ch)
{
    for (int i = 0; i < m->n_only; i++) {
        if (strcmp(m->only[i], ch) == 0) {
            m->only_heard[i]++;
            return 1;
        }
    }
    return m->n_only == 0;
}

int vw_model_feed(vw_model *m, const char *ch, const void *data, size_t len)
{
    int rc = VW_IGNORED;
    if (!only_ok(m, ch)) {
        return VW_IGNORED;
    }
    if (strcmp(ch, FGCTL_MSG_WORLD) == 0) {
        VW_FEED(fgctl_world_t, world, feed_world);
    } else if (strcmp(ch, FGCTL_MSG_STATUS) == 0) {
        VW_FEED(fgctl_status_t, status, feed_status);
    } else if (strncmp(ch, "FGCTL_DESC_", 11) == 0) {
        VW_FEED(fgctl_desc_t, desc, feed_desc);
    } else if (strncmp(ch, "FGCTL_FRAME_", 12) == 0) {
        VW_FEED(fgctl_frame_t, frame, feed_frame);
    } else if (strncmp(ch, "FGCTL_STATE_", 12) == 0) {
        VW_FEED(fgctl_state_t, state, feed_state);
    } else if (!vw_channel_known(ch)) {
        m->unknown++;
    }
    if (rc == VW_TAKEN) {
        m->taken++;
        m->version++;
    } else if (rc == VW_BAD) {
        m->bad++;
    }
    return rc;
}
