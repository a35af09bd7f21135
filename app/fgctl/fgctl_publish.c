/* fgctl_publish.c: the controller's state (and a real robot's frames) on
 * LCM for the viewer (fgctl_publish.h). */
#include "app/fgctl/fgctl_publish.h"

#include <lcm/lcm.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "lcm/fgctl_msg.h"
#include "host/control/ctl_state.h"
#include "lcmtypes/fgctl_desc_t.h"
#include "lcmtypes/fgctl_frame_t.h"
#include "lcmtypes/fgctl_state_t.h"
#include "host/io/hio_clock.h"

#define PUB_TEXT_MAX 256

struct fgctl_pub {
    lcm_t *lcm;
    char session[64];
    int with_frames;
    const rb_file_t *names;
    hal_robot_desc robot;
    int have_robot;
    double goal_x, goal_y;
    int64_t seq;
    double last_desc; /* wall s */
    unsigned long failed;
    void (*sink)(void *user, const char *kind, const void *buf, int len);
    void *sink_user;
};

const char *fgctl_pub_url(const char *url, char *buf, size_t len)
{
    if (url == NULL) {
        return NULL;
    }
    int udpm = strncmp(url, "udpm://", 7) == 0;
    if (udpm && strstr(url, "ttl=") == NULL) {
        snprintf(buf, len, "%s%sttl=0", url, strchr(url, '?') ? "&" : "?");
    } else {
        snprintf(buf, len, "%s", url);
    }
    return buf;
}

fgctl_pub *fgctl_pub_open(const char *url, const char *session, int with_frames,
                          const rb_file_t *names, char *err, size_t errlen)
{
    char u[1024];
    fgctl_pub *p = calloc(1, sizeof *p);
    if (p == NULL) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    p->lcm = url != NULL && url[0] == '\0' ? NULL : lcm_create(fgctl_pub_url(url, u, sizeof u));
    if (p->lcm == NULL && !(url != NULL && url[0] == '\0')) {
        snprintf(err, errlen, "cannot open LCM '%s'", url ? url : "(default)");
        free(p);
        return NULL;
    }
    snprintf(p->session, sizeof p->session, "%s", session ? session : "");
    p->with_frames = with_frames;
    p->names = names;
    p->last_desc = -1e9;
    return p;
}

void fgctl_pub_robot(fgctl_pub *p, const hal_robot_desc *d, double goal_x, double goal_y)
{
    p->robot = *d;
    p->have_robot = 1;
    p->goal_x = goal_x;
    p->goal_y = goal_y;
}

static void publish(fgctl_pub *p, const char *kind, const void *buf, int size)
{
    if (p->sink != NULL && strcmp(kind, "STATE") == 0) {
        p->sink(p->sink_user, kind, buf, size);
    }
    if (p->lcm == NULL) {
        return;
    }
    char ch[96];
    fgctl_msg_channel(ch, sizeof ch, kind, p->robot.name);
    if (size <= 0 || lcm_publish(p->lcm, ch, buf, (unsigned)size) != 0) {
        p->failed++;
    }
}

/* Encode m (of the lcm-gen type T) and publish it on FGCTL_<kind>_<robot>. */
#define PUB_ENCODED(p, T, kind, m)                                                                \
    do {                                                                                          \
        int size_ = T##_encoded_size(m);                                                          \
        void *buf_ = size_ > 0 ? malloc((size_t)size_) : NULL;                                    \
        if (buf_ != NULL && T##_encode(buf_, 0, size_, m) == size_) {                             \
            publish(p, kind, buf_, size_);                                                        \
        } else {                                                                                  \
            (p)->failed++;                                                                        \
        }                                                                                         \
        free(buf_);                                                                               \
    } while (0)

static void pub_desc(fgctl_pub *p, double t)
{
    fgctl_desc_t m;
    if (fgctl_msg_desc_real(&p->robot, p->session, p->seq++, t, p->robot.name, p->goal_x,
                            p->goal_y, &m) != HAL_OK) {
        p->failed++;
        return;
    }
    PUB_ENCODED(p, fgctl_desc_t, "DESC", &m);
    fgctl_msg_desc_free(&m);
}

static void pub_frame(fgctl_pub *p, const hal_frame *f)
{
    fgctl_frame_t m;
    memset(&m, 0, sizeof m);
    fgctl_msg_frame_to(f, &m);
    m.session = p->session;
    m.seq = (int64_t)f->seq;
    m.robot = p->robot.name;
    PUB_ENCODED(p, fgctl_frame_t, "FRAME", &m);
}

static const rb_block_t *pub_block(const fgctl_pub *p, nav_base_t b)
{
    return p->names ? rb_find_block_const(p->names, ctl_base_name(b)) : NULL;
}

static void pub_state(fgctl_pub *p, const hal_frame *f, const ctl_state_t *st)
{
    static const char *const group[] = {"Left", "Front", "Right"};
    char text[CTL_STATE_FIRED][PUB_TEXT_MAX];
    char *text_p[CTL_STATE_FIRED];
    char *in_names[FZ_MAX_INPUTS];
    char in_buf[FZ_MAX_INPUTS][RB_NAME_MAX];
    const rb_block_t *b = pub_block(p, st->base);
    int16_t rule[CTL_STATE_FIRED];
    double degree[CTL_STATE_FIRED];
    double inputs[FZ_MAX_INPUTS];
    for (int i = 0; i < st->n_inputs; i++) {
        if (b != NULL && i < b->n_inputs) {
            snprintf(in_buf[i], RB_NAME_MAX, "%s", b->in[i].name);
        } else {
            snprintf(in_buf[i], RB_NAME_MAX, "%s",
                     i == 0 ? "Heading" : i <= 3 ? group[i - 1] : "Group");
        }
        in_names[i] = in_buf[i];
        inputs[i] = st->inputs[i];
    }
    for (int k = 0; k < st->n_fired; k++) {
        rule[k] = (int16_t)st->fired_rule[k];
        degree[k] = st->fired_degree[k];
        ctl_state_rule_text(b, st->fired_rule[k], text[k], PUB_TEXT_MAX);
        if (text[k][0] == '\0') {
            snprintf(text[k], PUB_TEXT_MAX, "rule %d", st->fired_rule[k] + 1);
        }
        text_p[k] = text[k];
    }
    fgctl_state_t m = {
        .session = p->session, .seq = (int64_t)f->seq, .robot = p->robot.name, .t = f->t,
        .base = (int8_t)st->base, .base_name = (char *)ctl_base_name(st->base),
        .selector = (int8_t)st->selector, .status = (int8_t)st->status,
        .primed = (int8_t)st->primed, .mem_dist = st->mem_dist, .goal_dist = st->goal_dist,
        .goal_bearing = st->goal_bearing, .wall_steps = (int32_t)st->wall_steps,
        .escaping = (int8_t)st->escaping, .searching = (int8_t)st->searching,
        .range_halved = (int8_t)st->range_halved, .v_asked = st->v_asked,
        .w_asked = st->w_asked, .v = st->v, .w = st->w, .guard = (int8_t)st->guard,
        .v_limit = st->v_limit, .turn_held = (int8_t)st->turn_held,
        .n_inputs = (int8_t)st->n_inputs, .inputs = inputs, .input_names = in_names,
        .n_fired = (int8_t)st->n_fired, .fired_rule = rule, .fired_degree = degree,
        .fired_text = text_p,
    };
    PUB_ENCODED(p, fgctl_state_t, "STATE", &m);
}

void fgctl_pub_step(void *pub, const hal_frame *f, const nav_ctrl_t *c, const nav_command_t *cmd)
{
    fgctl_pub *p = pub;
    if (p == NULL || !p->have_robot) {
        return;
    }
    if (p->with_frames) {
        double now = hio_now();
        if (now - p->last_desc >= 1.0) {
            p->last_desc = now;
            pub_desc(p, f->t);
        }
        pub_frame(p, f);
    }
    ctl_state_t st;
    ctl_state_of(c, cmd, &st);
    pub_state(p, f, &st);
}

void fgctl_pub_sink(fgctl_pub *p, void (*sink)(void *user, const char *kind, const void *buf,
                                                int len), void *user)
{
    p->sink = sink;
    p->sink_user = user;
}

lcm_t *fgctl_pub_lcm(fgctl_pub *p)
{
    return p->lcm;
}

unsigned long fgctl_pub_failed(const fgctl_pub *p)
{
    return p ? p->failed : 0;
}

void fgctl_pub_close(fgctl_pub *p)
{
    if (p != NULL) {
        if (p->lcm != NULL) {
            lcm_destroy(p->lcm);
        }
        free(p);
    }
}
