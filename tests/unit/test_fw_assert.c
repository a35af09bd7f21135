/* test_fw_assert.c: the core's contracts (firmware/fw_assert.h) on the host.
 * This binary, like every sanitizer build, links the core compiled with
 * FW_ASSERT_CHECKED and the host handler (hal/fw_assert_host.c):
 * a broken contract prints "file:line: firmware contract violated" and
 * aborts. Each broken contract runs in a child process; the parent checks
 * that the child died of SIGABRT and names the file of the check. */
#include "test_util.h"
#include "test_contract.h"

#include "firmware/fuzzy/fz.h"

static nav_ctrl_t g_c;

static void init_and_step(void)
{
    nav_def_t d = pioneer_def();
    assert_int_equal(nav_init(&g_c, &d), NAV_OK);
    nav_set_goal(&g_c, q16(3), q16(1));
}

static void broken_step_cmd(void)
{
    init_and_step();
    nav_sensors_t s = open_space(0);
    nav_step(&g_c, &s, NULL);
}

static void broken_selector_kind(void)
{
    init_and_step();
    nav_sensors_t s = open_space(0);
    nav_command_t cmd;
    g_c.def.selector = (nav_selector_t)7;
    nav_step(&g_c, &s, &cmd);
}

static void broken_selector_state(void)
{
    nav_def_t d = pioneer_def();
    nav_select_t sel = {0};
    sel.active = (nav_base_t)5;
    (void)nav_select_update(&sel, &d, q16(2), 0);
}

static void broken_drive_dt(void)
{
    nav_def_t d = pioneer_def();
    nav_drive_t dr = {0};
    nav_command_t cmd;
    nav_drive_update(&dr, &d, q16(0.1), 0, NAV_MAX_DT_MS + 1u, &cmd);
}

static void broken_drive_limit(void)
{
    nav_def_t d = pioneer_def();
    d.wheel_base_m = 0;
    nav_drive_t dr = {0};
    nav_command_t cmd;
    nav_drive_update(&dr, &d, q16(0.1), 0, 100, &cmd);
}

static void broken_engine_output(void)
{
    static fz_work_t w;
    fx_q16_t out = 0;
    (void)fz_defuzzify(&nav_default_BG, &w, nav_default_BG.n_outputs, &out);
}

static void broken_engine_null(void)
{
    fx_q16_t in[FZ_MAX_INPUTS] = {0};
    fx_q16_t out[FZ_MAX_OUTPUTS];
    (void)fz_eval(&nav_default_BG, NULL, in, out);
}

static void broken_engine_rule(void)
{
    /* A rule naming a term the input does not have (fz_engine_check would
     * have said FZ_ERR_RULE): inference refuses it. */
    static fz_term_t terms[2];
    fz_term_init(&terms[0], 0, 0, q16(1), q16(2), FZ_OPEN_LEFT);
    fz_term_init(&terms[1], q16(1), q16(2), q16(3), q16(3), FZ_OPEN_RIGHT);
    static const uint8_t rule_in[1] = {5};
    static const uint8_t rule_out[1] = {0};
    fz_var_t v = {0, q16(3), 0, 2, terms};
    fz_engine_t e = {1, 1, 1, &v, &v, rule_in, rule_out, NULL, NULL, 0, 0};
    static fz_work_t w;
    fx_q16_t in = q16(1.5), out = 0;
    (void)fz_eval(&e, &w, &in, &out);
}

static void test_good_use_passes(void **state)
{
    (void)state;
    init_and_step();
    nav_sensors_t s = open_space(0);
    nav_command_t cmd;
    for (int i = 0; i < 50; i++) {
        nav_step(&g_c, &s, &cmd);
        s.t_ms += 100;
    }
    assert_int_equal(cmd.status, NAV_RUNNING);
    assert_true(cmd.v > 0);
}

static void test_step(void **state)
{
    (void)state;
    expect_contract(broken_step_cmd, "nav_step.c");
}

static void test_selector(void **state)
{
    (void)state;
    expect_contract(broken_selector_kind, "nav_select.c");
    expect_contract(broken_selector_state, "nav_select.c");
}

static void test_drive(void **state)
{
    (void)state;
    expect_contract(broken_drive_dt, "nav_drive.c");
    expect_contract(broken_drive_limit, "nav_drive.c");
}

static void test_engine(void **state)
{
    (void)state;
    expect_contract(broken_engine_output, "fz_defuzzify.c");
    expect_contract(broken_engine_null, "fz_engine.c");
    expect_contract(broken_engine_rule, "fz_infer.c");
}

/* What nav_select_update requires of the selector kind, nav_init checks. */
static void test_init_rejects_selector(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = pioneer_def();
    d.selector = (nav_selector_t)3;
    assert_int_equal(nav_init(&c, &d), NAV_ERR_PARAM);
    d.selector = NAV_SEL_FIXED;
    assert_int_equal(nav_init(&c, &d), NAV_OK);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_good_use_passes),
        cmocka_unit_test(test_step),
        cmocka_unit_test(test_selector),
        cmocka_unit_test(test_drive),
        cmocka_unit_test(test_engine),
        cmocka_unit_test(test_init_rejects_selector),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
