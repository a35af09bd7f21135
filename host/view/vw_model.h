/*
 * vw_model.h: what the viewer knows of a run, from the LCM messages of
 * docs/protocol-lcm.md: the world (its obstacles from the world file),
 * each robot's description, latest frame, truth (FGCTL_STATUS), the
 * controller's state (FGCTL_STATE_<robot>) and its trail; and, as JSON
 * for the page, the scene (what changes rarely: obstacles, bodies,
 * sensors, trails) and the snapshot (what changes every step).
 *
 * No LCM and no threads here: vw_model_feed takes a channel and its bytes,
 * so a live subscription and a log play the same way, and tests feed it
 * encoded messages. Every message is decoded through lcm/fgctl_wire.c.
 * One session at a time: the first seen (or the one asked for), and a
 * world of another session starts over with that run (a new `sim serve`).
 */
#ifndef VW_MODEL_H
#define VW_MODEL_H

#include <stdint.h>

#include "hal/hal.h"
#include "host/view/vw_buf.h"

#define VW_MAX_ROBOTS 64
#define VW_FIRED 5
#define VW_TEXT_MAX 192
#define VW_TRAIL_MAX 4000 /* points per robot; then every other one is dropped */
#define VW_TRAIL_STEP 0.05 /* m between kept points */
#define VW_MAX_ONLY 32     /* channels of --channel */

typedef struct {
    char name[HAL_NAME_MAX];
    int have_desc, have_frame, have_status, have_state;
    hal_robot_desc desc;
    double goal_x, goal_y, goal_radius;
    /* the latest frame: the robot's own view */
    double t;
    int64_t seq;
    int n_ranges;
    double range[HAL_MAX_SENSORS];
    int bumpers, pose_source;
    double ex, ey, eth; /* its pose estimate */
    /* the server's truth */
    double x, y, th, v, w, cmd_v, cmd_w, distance, t_reached;
    int collisions, touching, reached, client;
    /* the controller (fgctl.state_t) */
    struct {
        int64_t seq;
        char base[4];
        int selector, status, primed, escaping, searching, range_halved, guard, turn_held;
        double mem_dist, goal_dist, goal_bearing, v_asked, w_asked, v, w, v_limit;
        int wall_steps, n_fired;
        double degree[VW_FIRED];
        char text[VW_FIRED][VW_TEXT_MAX];
    } st;
    /* the trail: truth when there is one, else the estimate */
    double *trail;
    int n_trail, cap_trail;
} vw_robot;

typedef struct {
    char session[64];
    const char *want_session; /* NULL: the first one seen */
    int have_world;
    char world[64];
    double width, height, dt, t;
    int mode; /* desc_t MODE_* */
    int64_t step;
    int paused;
    char *world_text;
    vw_buf obstacles; /* JSON array of the world's obstacles */
    int n_robots;
    vw_robot robot[VW_MAX_ROBOTS];
    uint64_t version;       /* +1 per message taken */
    uint64_t scene_version; /* +1 when the scene changes (world, a description, a reset) */
    uint64_t taken, bad, other_session, unknown;
    /* --channel: only these (none: every channel); messages heard on each */
    int n_only;
    const char *only[VW_MAX_ONLY];
    uint64_t only_heard[VW_MAX_ONLY];
} vw_model;

void vw_model_init(vw_model *m, const char *want_session);
void vw_model_free(vw_model *m);
/* Forget everything (a log played from its start again). */
void vw_model_reset(vw_model *m);

enum { VW_TAKEN = 0, VW_IGNORED = 1, VW_BAD = -1 };
/* One message: VW_TAKEN, VW_IGNORED (another session, a channel the view
 * does not draw: FGCTL_HELLO, FGCTL_CMD_*, not FGCTL_*), VW_BAD (it does
 * not decode as its channel's type). */
int vw_model_feed(vw_model *m, const char *channel, const void *data, size_t len);
/* Take only the channel ch from now on (and the others already given):
 * 0, or -1 when there are VW_MAX_ONLY already. ch must outlive m. */
int vw_model_only(vw_model *m, const char *ch);

/* 1 when ch is a channel of docs/protocol-lcm.md (FGCTL_WORLD, _STATUS,
 * _HELLO, FGCTL_{DESC,FRAME,CMD,STATE}_<robot>). */
int vw_channel_known(const char *ch);

/* The robot called name, or NULL. */
const vw_robot *vw_model_robot(const vw_model *m, const char *name);

void vw_model_scene(const vw_model *m, vw_buf *out);
/* extra: JSON members put at the snapshot's end (NULL: none). */
void vw_model_snapshot(const vw_model *m, const char *extra, vw_buf *out);

#endif /* VW_MODEL_H */
