/* test_ctl_state.c: the state the live view publishes (host/control/ctl_state.h):
 * the base and speeds as the step had them, the firing degrees as the
 * firmware's inference saw them, the guard's bound only when it binds. */
#include "test_util.h"

#include <stdio.h>
#include <string.h>

#include "host/control/ctl.h"
#include "host/control/ctl_state.h"
#include "hal/hal_robot.h"

typedef struct {
    hal_robot_desc robot;
    nav_ctrl_t c;
    hal_frame f;
    nav_command_t cmd;
} rig_t;

static void rig_init(rig_t *r, double gx, double gy)
{
    memset(r, 0, sizeof *r);
    assert_int_equal(hal_robot_by_model("pioneer2dx", &r->robot), HAL_OK);
    ctl_rules_t rules = ctl_rules_default();
    nav_def_t def;
    char err[256];
    assert_int_equal(ctl_nav_def(&r->robot, &rules, &def, err, sizeof err), 0);
    assert_int_equal(nav_init(&r->c, &def), NAV_OK);
    nav_set_goal(&r->c, q16(gx), q16(gy));
    hal_frame_clear(&r->f, &r->robot);
    r->f.pose_source = HAL_POSE_GLOBAL;
}

/* Two steps (the second has a dt) with every sonar at range m. */
static void rig_step(rig_t *r, double m, ctl_state_t *st)
{
    for (int k = 0; k < 2; k++) {
        for (int i = 0; i < r->robot.n_sensors; i++) {
            if (r->robot.sensor[i].kind == HAL_SONAR) {
                r->f.range[i] = m;
            }
        }
        r->f.t += 0.1;
        r->f.seq++;
        nav_sensors_t s;
        assert_int_equal(hal_frame_to_nav(&r->f, &r->robot, &s), HAL_OK);
        nav_step(&r->c, &s, &r->cmd);
    }
    ctl_state_of(&r->c, &r->cmd, st);
}

/* Each output term's activation, as fz_eval's inference left it, is the
 * strongest firing among the rules that conclude it: the degrees are the
 * firmware's. */
static void check_degrees_are_the_engines(const nav_ctrl_t *c, nav_base_t b)
{
    const fz_engine_t *e = c->def.base[b];
    fz_work_t w;
    fx_q16_t out[FZ_MAX_OUTPUTS];
    fz_eval(e, &w, c->in, out);
    fx_q15_t fire[FZ_MAX_RULES];
    ctl_state_firing(e, c->in, fire);
    for (int o = 0; o < e->n_outputs; o++) {
        for (int t = 0; t < e->outputs[o].n_terms; t++) {
            fx_q15_t best = 0;
            for (int r = 0; r < e->n_rules; r++) {
                if (e->rule_out[r * e->n_outputs + o] == t && fire[r] > best) {
                    best = fire[r];
                }
            }
            assert_int_equal(best, w.act[o][t]);
        }
    }
}

static void check_fired_is_the_top(const nav_ctrl_t *c, const ctl_state_t *st)
{
    const fz_engine_t *e = c->def.base[st->base];
    fx_q15_t fire[FZ_MAX_RULES];
    ctl_state_firing(e, c->in, fire);
    int above = 0;
    for (int r = 0; r < e->n_rules; r++) {
        above += fire[r] > 0;
    }
    assert_true(st->n_fired >= 1);
    assert_int_equal(st->n_fired, above < CTL_STATE_FIRED ? above : CTL_STATE_FIRED);
    for (int k = 0; k < st->n_fired; k++) {
        assert_near(st->fired_degree[k], deg01(fire[st->fired_rule[k]]), 1e-12);
        assert_true(st->fired_degree[k] > 0 && st->fired_degree[k] <= 1);
        if (k > 0) {
            assert_true(st->fired_degree[k] <= st->fired_degree[k - 1]);
        }
    }
    /* No rule left out fires more strongly than the weakest kept. */
    for (int r = 0; r < e->n_rules; r++) {
        int kept = 0;
        for (int k = 0; k < st->n_fired; k++) {
            kept |= st->fired_rule[k] == r;
        }
        if (!kept) {
            assert_true(deg01(fire[r]) <= st->fired_degree[st->n_fired - 1]);
        }
    }
}

static void test_open_space(void **state)
{
    (void)state;
    rig_t r;
    ctl_state_t st;
    rig_init(&r, 5, 2);
    rig_step(&r, HAL_NO_ECHO, &st);
    assert_int_equal(st.base, r.cmd.base);
    assert_int_equal(st.base, NAV_BG);
    assert_int_equal(st.status, NAV_RUNNING);
    assert_int_equal(st.guard, NAV_GUARD_FREE);
    assert_true(isinf(st.v_limit));
    assert_near(st.v, dbl(r.cmd.v), 1e-12);
    assert_near(st.w, dbl(r.cmd.w_deg) * M_PI / 180, 1e-12);
    assert_near(st.goal_dist, hypot(5, 2), 0.01);
    assert_near(st.goal_bearing, atan2(2, 5), 0.01);
    assert_int_equal(st.n_inputs, 4);
    assert_near(st.inputs[0], atan2(2, 5) * 180 / M_PI, 0.5);
    /* The rules' own answer, before the drive's limits. */
    fz_work_t w;
    fx_q16_t out[FZ_MAX_OUTPUTS];
    fz_eval(r.c.def.base[NAV_BG], &w, r.c.in, out);
    assert_near(st.v_asked, dbl(out[0]), 1e-12);
    assert_near(st.w_asked, dbl(out[1]) * M_PI / 180, 1e-12);
    assert_true(st.v_asked > 0.1);
    check_degrees_are_the_engines(&r.c, NAV_BG);
    check_fired_is_the_top(&r.c, &st);
}

static void test_guard_binds(void **state)
{
    (void)state;
    rig_t r;
    ctl_state_t st;
    rig_init(&r, 5, 0);
    rig_step(&r, 0.3, &st); /* a wall all round, 0.3 m away: too near to go on */
    assert_int_equal(st.guard, NAV_GUARD_LIMITED);
    assert_near(st.v_limit, dbl(r.cmd.v_limit), 1e-12);
    assert_true(st.v_limit < st.v_asked);
    assert_true(st.v <= st.v_limit + 1e-9);
    check_degrees_are_the_engines(&r.c, st.base);
    check_fired_is_the_top(&r.c, &st);
}

static void test_at_goal_runs_no_rules(void **state)
{
    (void)state;
    rig_t r;
    ctl_state_t st;
    rig_init(&r, 0.05, 0);
    rig_step(&r, HAL_NO_ECHO, &st);
    assert_int_equal(st.status, NAV_AT_GOAL);
    assert_int_equal(st.n_fired, 0);
    assert_true(st.v_asked == 0 && st.v == 0);
}

static void test_rule_text(void **state)
{
    (void)state;
    extern const char fgctl_default_fcl[];
    extern const unsigned long fgctl_default_fcl_len;
    static rb_file_t f;
    char err[RB_ERR_MAX], buf[256];
    assert_int_equal(rb_read_fcl_text("expert", fgctl_default_fcl, fgctl_default_fcl_len, &f, err,
                                      sizeof err), 0);
    const rb_block_t *bg = rb_find_block_const(&f, "BG");
    assert_non_null(bg);
    assert_string_equal(ctl_state_rule_text(bg, 0, buf, sizeof buf),
                        "Heading is Right and Left is Near and Front is Near and Right is Near -> "
                        "LinVel is Stop, RotVel is HardLeft");
    assert_string_equal(ctl_state_rule_text(bg, bg->n_rules, buf, sizeof buf), "");
    char small[12];
    ctl_state_rule_text(bg, 0, small, sizeof small);
    assert_string_equal(small, "Heading is ");
    assert_string_equal(ctl_base_name(NAV_BR), "BR");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_open_space),
        cmocka_unit_test(test_guard_binds),
        cmocka_unit_test(test_at_goal_runs_no_rules),
        cmocka_unit_test(test_rule_text),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
