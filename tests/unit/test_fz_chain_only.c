/* test_fz_chain_only.c: the engine of the 8 KiB controller image
 * (firmware/fuzzy/fz_defuzzify.c and fz_infer.c built with -DFZ_CHAIN_ONLY
 * -DFZ_GRID_ONLY, linked ahead of the sanitized core): nav_init takes the
 * default rules, whose outputs are chains and which have rule grids, and
 * refuses a rule base with any other output (NAV_ERR_DEFUZZ) or without a
 * grid (NAV_ERR_GRID); defuzzifying such an output, or inferring without
 * a grid, breaks a contract. */
#include "test_util.h"
#include "test_contract.h"

static void test_default_rules_accepted(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = pioneer_def();
    assert_int_equal(fz_defuzz_supported(&nav_default_BG), 1);
    assert_int_equal(fz_defuzz_supported(&nav_default_BL), 1);
    assert_int_equal(fz_defuzz_supported(&nav_default_BR), 1);
    assert_int_equal(nav_init(&c, &d), NAV_OK);
}

static void test_unchained_output_refused(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = pioneer_def();
    for (uint8_t o = 0; o < nav_default_BR.n_outputs; o++) {
        fz_engine_t e = nav_default_BR;
        e.chain_outputs = (uint8_t)(e.chain_outputs & ~(1u << o));
        assert_int_equal(fz_engine_check(&e), FZ_OK); /* a valid engine */
        assert_int_equal(fz_defuzz_supported(&e), 0);
        d.base[NAV_BR] = &e;
        assert_int_equal(nav_init(&c, &d), NAV_ERR_DEFUZZ);
    }
    assert_non_null(strstr(nav_status_code_str(NAV_ERR_DEFUZZ), "chain"));
}

static void test_gridless_refused(void **state)
{
    (void)state;
    nav_ctrl_t c;
    nav_def_t d = pioneer_def();
    fz_engine_t e = nav_default_BG;
    e.rule_grid = NULL; /* valid: the scan's engine */
    e.grid_inputs = 0;
    assert_int_equal(fz_engine_check(&e), FZ_OK);
    assert_int_equal(fz_infer_supported(&e), 0);
    assert_int_equal(fz_infer_supported(&nav_default_BG), 1);
    d.base[NAV_BG] = &e;
    assert_int_equal(nav_init(&c, &d), NAV_ERR_GRID);
    assert_non_null(strstr(nav_status_code_str(NAV_ERR_GRID), "grid"));
}

static void infer_without_grid(void)
{
    static fz_work_t w;
    fz_engine_t e = nav_default_BG;
    e.rule_grid = NULL;
    fz_infer(&e, &w);
}

static void defuzzify_unchained(void)
{
    static fz_work_t w;
    fz_engine_t e = nav_default_BG;
    e.chain_outputs = 0;
    fx_q16_t out;
    (void)fz_defuzzify(&e, &w, 0, &out);
}

/* Inferring without a grid, or defuzzifying an output that is no chain:
 * the checked core stops. */
static void test_gridless_infer_breaks_contract(void **state)
{
    (void)state;
    expect_contract(infer_without_grid, "fz_infer.c");
}

static void test_unchained_defuzzify_breaks_contract(void **state)
{
    (void)state;
    expect_contract(defuzzify_unchained, "fz_defuzzify.c");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_default_rules_accepted),
        cmocka_unit_test(test_unchained_output_refused),
        cmocka_unit_test(test_unchained_defuzzify_breaks_contract),
        cmocka_unit_test(test_gridless_refused),
        cmocka_unit_test(test_gridless_infer_breaks_contract),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
