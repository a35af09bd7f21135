/* test_fgctl_publish.c: what fgctl publishes for the live view
 * (app/fgctl/fgctl_publish.h), over memq://, decoded as the viewer does
 * (lcm/fgctl_wire.c): the controller's state of the step, with the rules'
 * text; for a real robot its description and frames too; ttl=0 added. */
#include "tests/unit/test_util.h"

#include <lcm/lcm.h>
#include <stdlib.h>
#include <string.h>

#include "app/fgctl/fgctl_publish.h"
#include "host/control/ctl.h"
#include "host/control/ctl_state.h"
#include "lcm/fgctl_wire.h"
#include "hal/hal_robot.h"

extern const char fgctl_default_fcl[];
extern const unsigned long fgctl_default_fcl_len;

typedef struct {
    int states, descs, frames;
    fgctl_state_t last;
    int have_last;
} got_t;

static void on_msg(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    got_t *g = user;
    if (strcmp(ch, "FGCTL_STATE_r1") == 0) {
        if (g->have_last) {
            fgctl_state_t_decode_cleanup(&g->last);
        }
        assert_int_equal(fgctl_wire_decode_state(rb->data, rb->data_size, &g->last), 0);
        g->have_last = 1;
        g->states++;
    } else if (strcmp(ch, "FGCTL_DESC_r1") == 0) {
        fgctl_desc_t d;
        assert_int_equal(fgctl_wire_decode_desc(rb->data, rb->data_size, &d), 0);
        assert_string_equal(d.session, "p2os");
        assert_true(d.goal_x == 4.0);
        fgctl_desc_t_decode_cleanup(&d);
        g->descs++;
    } else if (strcmp(ch, "FGCTL_FRAME_r1") == 0) {
        g->frames++;
    }
}

static void run(int with_frames, got_t *g, nav_ctrl_t *c, nav_command_t *cmd, rb_file_t *names)
{
    memset(g, 0, sizeof *g);
    char err[RB_ERR_MAX];
    assert_int_equal(rb_read_fcl_text("expert", fgctl_default_fcl, fgctl_default_fcl_len, names,
                                      err, sizeof err), 0);
    hal_robot_desc robot;
    assert_int_equal(hal_robot_by_model("pioneer2dx", &robot), HAL_OK);
    snprintf(robot.name, sizeof robot.name, "r1");
    ctl_rules_t rules = ctl_rules_default();
    nav_def_t def;
    assert_int_equal(ctl_nav_def(&robot, &rules, &def, err, sizeof err), 0);
    assert_int_equal(nav_init(c, &def), NAV_OK);
    nav_set_goal(c, q16(4), q16(1));
    fgctl_pub *p = fgctl_pub_open("memq://", "p2os", with_frames, names, err, sizeof err);
    assert_non_null(p);
    lcm_subscribe(fgctl_pub_lcm(p), "FGCTL_.*", on_msg, g);
    fgctl_pub_robot(p, &robot, 4.0, 0.0);
    hal_frame f;
    hal_frame_clear(&f, &robot);
    for (int k = 0; k < 3; k++) {
        f.seq = 10 + (uint32_t)k;
        f.t = 0.1 * k;
        nav_sensors_t s;
        assert_int_equal(hal_frame_to_nav(&f, &robot, &s), HAL_OK);
        nav_step(c, &s, cmd);
        fgctl_pub_step(p, &f, c, cmd);
        while (lcm_handle_timeout(fgctl_pub_lcm(p), 0) > 0) {
        }
    }
    assert_int_equal(fgctl_pub_failed(p), 0);
    fgctl_pub_close(p);
}

static void test_state_of_each_step(void **state)
{
    (void)state;
    got_t g;
    nav_ctrl_t c;
    nav_command_t cmd;
    static rb_file_t names;
    run(0, &g, &c, &cmd, &names);
    assert_int_equal(g.states, 3);
    assert_int_equal(g.descs + g.frames, 0); /* the simulator's robots: the server's */
    ctl_state_t st;
    ctl_state_of(&c, &cmd, &st);
    const fgctl_state_t *m = &g.last;
    assert_string_equal(m->session, "p2os");
    assert_int_equal(m->seq, 12);
    assert_string_equal(m->robot, "r1");
    assert_string_equal(m->base_name, ctl_base_name(st.base));
    assert_true(m->v == st.v && m->v_asked == st.v_asked && m->w_asked == st.w_asked);
    assert_int_equal(m->n_inputs, 4);
    assert_string_equal(m->input_names[2], "Front");
    assert_int_equal(m->n_fired, st.n_fired);
    assert_true(m->n_fired > 0);
    char text[256];
    const rb_block_t *b = rb_find_block_const(&names, ctl_base_name(st.base));
    for (int k = 0; k < m->n_fired; k++) {
        assert_int_equal(m->fired_rule[k], st.fired_rule[k]);
        assert_true(m->fired_degree[k] == st.fired_degree[k]);
        assert_string_equal(m->fired_text[k], ctl_state_rule_text(b, st.fired_rule[k], text, sizeof text));
    }
    fgctl_state_t_decode_cleanup(&g.last);
}

static void test_real_robot_frames(void **state)
{
    (void)state;
    got_t g;
    nav_ctrl_t c;
    nav_command_t cmd;
    static rb_file_t names;
    run(1, &g, &c, &cmd, &names);
    assert_int_equal(g.states, 3);
    assert_int_equal(g.frames, 3);
    assert_int_equal(g.descs, 1); /* then every second */
    fgctl_state_t_decode_cleanup(&g.last);
}

static void count_sink(void *user, const char *kind, const void *buf, int len)
{
    int *n = user;
    assert_string_equal(kind, "STATE");
    fgctl_state_t m;
    assert_int_equal(fgctl_wire_decode_state(buf, (size_t)len, &m), 0);
    fgctl_state_t_decode_cleanup(&m);
    (*n)++;
}

/* A robot's --log without --publish: the states go to the log only. */
static void test_sink_without_lcm(void **state)
{
    (void)state;
    char err[256];
    hal_robot_desc robot;
    assert_int_equal(hal_robot_by_model("pioneer2dx", &robot), HAL_OK);
    ctl_rules_t rules = ctl_rules_default();
    nav_def_t def;
    nav_ctrl_t c;
    nav_command_t cmd;
    assert_int_equal(ctl_nav_def(&robot, &rules, &def, err, sizeof err), 0);
    assert_int_equal(nav_init(&c, &def), NAV_OK);
    fgctl_pub *p = fgctl_pub_open("", "p2os", 1, NULL, err, sizeof err);
    assert_non_null(p);
    assert_null(fgctl_pub_lcm(p));
    int n = 0;
    fgctl_pub_sink(p, count_sink, &n);
    fgctl_pub_robot(p, &robot, 1.0, 0.0);
    hal_frame f;
    hal_frame_clear(&f, &robot);
    nav_sensors_t s;
    assert_int_equal(hal_frame_to_nav(&f, &robot, &s), HAL_OK);
    nav_step(&c, &s, &cmd);
    fgctl_pub_step(p, &f, &c, &cmd);
    fgctl_pub_step(p, &f, &c, &cmd);
    assert_int_equal(n, 2); /* the states, not the frames or the description */
    assert_int_equal(fgctl_pub_failed(p), 0);
    fgctl_pub_close(p);
}

static void test_ttl_zero_by_default(void **state)
{
    (void)state;
    char b[256];
    assert_string_equal(fgctl_pub_url("udpm://239.255.76.67:7667", b, sizeof b),
                        "udpm://239.255.76.67:7667?ttl=0");
    assert_string_equal(fgctl_pub_url("udpm://239.255.76.67:7667?recv_buf_size=9", b, sizeof b),
                        "udpm://239.255.76.67:7667?recv_buf_size=9&ttl=0");
    assert_string_equal(fgctl_pub_url("udpm://239.255.76.67:7667?ttl=1", b, sizeof b),
                        "udpm://239.255.76.67:7667?ttl=1");
    assert_string_equal(fgctl_pub_url("memq://", b, sizeof b), "memq://");
    assert_null(fgctl_pub_url(NULL, b, sizeof b));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_state_of_each_step),
        cmocka_unit_test(test_real_robot_frames),
        cmocka_unit_test(test_sink_without_lcm),
        cmocka_unit_test(test_ttl_zero_by_default),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
