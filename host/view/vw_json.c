/* vw_json.c: the model as the page reads it (vw_model_scene,
 * vw_model_snapshot; the fields are listed in docs/viewer.md). */
#include <math.h>

#include "host/view/vw_model.h"

static const char *mode_name(int mode)
{
    return mode == 1 ? "lockstep" : "realtime";
}

static void put_robot_scene(vw_buf *b, const vw_robot *r)
{
    const hal_robot_desc *d = &r->desc;
    vw_put(b, "{\"name\":");
    vw_put_str(b, r->name);
    vw_put(b, ",\"have_desc\":%d,\"model\":", r->have_desc);
    vw_put_str(b, r->have_desc ? d->model : "");
    vw_put_field(b, "radius", r->have_desc ? d->radius : 0.25);
    vw_put(b, ",\"footprint\":[");
    for (int k = 0; r->have_desc && k < d->n_footprint; k++) {
        vw_put(b, "%s%.4f,%.4f", k ? "," : "", d->footprint[k][0], d->footprint[k][1]);
    }
    vw_put(b, "],\"sensors\":[");
    for (int k = 0; r->have_desc && k < d->n_sensors; k++) {
        const hal_sensor_desc *s = &d->sensor[k];
        vw_put(b, "%s{\"kind\":\"%s\",\"x\":%.4f,\"y\":%.4f,\"heading\":%.5f,\"beam\":%.5f",
               k ? "," : "", hal_sensor_kind_name(s->kind), s->x, s->y, s->heading, s->beam);
        vw_put_field(b, "range_max", s->range_max);
        vw_put(b, "}");
    }
    vw_put(b, "],\"goal\":");
    if (r->have_desc) {
        vw_put(b, "[%.4f,%.4f,%.3f]", r->goal_x, r->goal_y, r->goal_radius);
    } else {
        vw_put(b, "null");
    }
    vw_put(b, ",\"trail\":[");
    for (int k = 0; k < r->n_trail; k++) {
        vw_put(b, "%s%.3f,%.3f", k ? "," : "", r->trail[2 * k], r->trail[2 * k + 1]);
    }
    vw_put(b, "]}");
}

void vw_model_scene(const vw_model *m, vw_buf *b)
{
    vw_put(b, "{\"scene\":%llu,\"session\":", (unsigned long long)m->scene_version);
    vw_put_str(b, m->session);
    vw_put(b, ",\"have_world\":%d,\"world\":", m->have_world);
    vw_put_str(b, m->world);
    vw_put_field(b, "width", m->width);
    vw_put_field(b, "height", m->height);
    vw_put(b, ",\"obstacles\":%s,\"robots\":[", m->obstacles.p ? m->obstacles.p : "[]");
    for (int i = 0; i < m->n_robots; i++) {
        vw_put(b, "%s", i ? "," : "");
        put_robot_scene(b, &m->robot[i]);
    }
    vw_put(b, "]}");
}

static void put_nums(vw_buf *b, const double *v, int n)
{
    vw_put(b, "[");
    for (int k = 0; k < n; k++) {
        vw_put(b, "%s", k ? "," : "");
        vw_put_num(b, v[k]);
    }
    vw_put(b, "]");
}

static void put_state(vw_buf *b, const vw_robot *r)
{
    static const char *const sel[] = {"distance", "bearing", "fixed"};
    static const char *const guard[] = {"free", "limited", "backoff", "turning"};
    static const char *const status[] = {"running", "at goal", "bumped"};
    vw_put(b, "{\"seq\":%lld,\"base\":", (long long)r->st.seq);
    vw_put_str(b, r->st.base);
    vw_put(b, ",\"selector\":\"%s\",\"status\":\"%s\",\"primed\":%d",
           sel[(unsigned)r->st.selector % 3], status[(unsigned)r->st.status % 3], r->st.primed);
    vw_put_field(b, "mem_dist", r->st.mem_dist);
    vw_put_field(b, "goal_dist", r->st.goal_dist);
    vw_put_field(b, "goal_bearing", r->st.goal_bearing);
    vw_put_field(b, "v_asked", r->st.v_asked);
    vw_put_field(b, "w_asked", r->st.w_asked);
    vw_put_field(b, "v", r->st.v);
    vw_put_field(b, "w", r->st.w);
    vw_put_field(b, "v_limit", r->st.v_limit);
    vw_put(b, ",\"guard\":\"%s\",\"turn_held\":%d,\"escaping\":%d,\"searching\":%d,"
              "\"range_halved\":%d,\"wall_steps\":%d,\"fired\":[",
           guard[(unsigned)r->st.guard % 4], r->st.turn_held, r->st.escaping, r->st.searching,
           r->st.range_halved, r->st.wall_steps);
    for (int k = 0; k < r->st.n_fired; k++) {
        vw_put(b, "%s[%.4f,", k ? "," : "", r->st.degree[k]);
        vw_put_str(b, r->st.text[k]);
        vw_put(b, "]");
    }
    vw_put(b, "]}");
}

static void put_robot(vw_buf *b, const vw_robot *r)
{
    vw_put(b, "{\"name\":");
    vw_put_str(b, r->name);
    /* Where to draw it: the truth when the server sent one, else the
     * robot's own estimate (a real robot). */
    int truth = r->have_status && isfinite(r->x);
    double pose[3] = {truth ? r->x : r->ex, truth ? r->y : r->ey, truth ? r->th : r->eth};
    vw_put(b, ",\"pose\":");
    if (truth || r->have_frame) {
        put_nums(b, pose, 3);
    } else {
        vw_put(b, "null");
    }
    double est[3] = {r->ex, r->ey, r->eth};
    vw_put(b, ",\"pose_from\":\"%s\",\"est\":", truth ? "truth" : "estimate");
    put_nums(b, est, r->have_frame ? 3 : 0);
    vw_put_field(b, "t", r->t);
    vw_put(b, ",\"ranges\":");
    put_nums(b, r->range, r->have_frame ? r->n_ranges : 0);
    vw_put(b, ",\"bumpers\":%d", r->bumpers);
    vw_put_field(b, "v", r->v);
    vw_put_field(b, "w", r->w);
    vw_put_field(b, "distance", r->distance);
    vw_put(b, ",\"collisions\":%d,\"touching\":%d,\"reached\":%d,\"client\":%d,\"state\":",
           r->collisions, r->touching, r->reached, r->client);
    if (r->have_state) {
        put_state(b, r);
    } else {
        vw_put(b, "null");
    }
    vw_put(b, "}");
}

void vw_model_snapshot(const vw_model *m, const char *extra, vw_buf *b)
{
    vw_put(b, "{\"v\":%llu,\"scene\":%llu", (unsigned long long)m->version,
           (unsigned long long)m->scene_version);
    vw_put_field(b, "t", m->t);
    vw_put(b, ",\"step\":%lld,\"mode\":\"%s\",\"paused\":%d,\"bad\":%llu,\"robots\":[",
           (long long)m->step, mode_name(m->mode), m->paused, (unsigned long long)m->bad);
    for (int i = 0; i < m->n_robots; i++) {
        vw_put(b, "%s", i ? "," : "");
        put_robot(b, &m->robot[i]);
    }
    vw_put(b, "]%s%s}", extra && extra[0] ? "," : "", extra ? extra : "");
}
