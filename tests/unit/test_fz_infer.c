/* test_fz_infer.c: fuzzification and rule inference on hand-computed
 * cases, the engine checks, and fz_eval end to end. */
#include "test_util.h"

#include "firmware/fuzzy/fz.h"

/* Input "e" over [-1, 1]: Neg L(-1..0), Zero t(-1, 0, 1), Pos gamma(0..1).
 * Input "d" over [0, 2]: Low L(0..2), High gamma(0..2).
 * Output "u" over [-1, 1]: Down t(-1,-1,0) open left, Flat t(-0.5, 0, 0.5),
 * Up t(0, 1, 1) open right. */
typedef struct {
    fz_term_t te[3], td[2], tu[3];
    fz_var_t in[2], out[1];
    fz_engine_t e;
    fz_work_t w;
} rig_t;

static const uint8_t rule_in[] = {
    0, FZ_ANY, /* e Neg -> u Up */
    1, 0,      /* e Zero and d Low -> Flat */
    1, 1,      /* e Zero and d High -> Up (weighted 0.5) */
    2, FZ_ANY, /* e Pos -> Down */
};
static const uint8_t rule_out[] = {2, 1, 2, 0};
static const fx_q15_t rule_w[] = {FX_Q15_ONE, FX_Q15_ONE, 16384, FX_Q15_ONE};

static void rig_init(rig_t *r)
{
    fz_term_init(&r->te[0], q16(-1), q16(-1), q16(-1), q16(0), FZ_OPEN_LEFT);
    fz_term_init(&r->te[1], q16(-1), q16(0), q16(0), q16(1), 0);
    fz_term_init(&r->te[2], q16(0), q16(1), q16(1), q16(1), FZ_OPEN_RIGHT);
    fz_term_init(&r->td[0], 0, 0, 0, q16(2), FZ_OPEN_LEFT);
    fz_term_init(&r->td[1], 0, q16(2), q16(2), q16(2), FZ_OPEN_RIGHT);
    fz_term_init(&r->tu[0], q16(-1), q16(-1), q16(-1), q16(0), FZ_OPEN_LEFT);
    fz_term_init(&r->tu[1], q16(-0.5), 0, 0, q16(0.5), 0);
    fz_term_init(&r->tu[2], 0, q16(1), q16(1), q16(1), FZ_OPEN_RIGHT);
    r->in[0] = (fz_var_t){q16(-1), q16(1), 0, 3, r->te};
    r->in[1] = (fz_var_t){0, q16(2), 0, 2, r->td};
    r->out[0] = (fz_var_t){q16(-1), q16(1), q16(0.25), 3, r->tu};
    r->e = (fz_engine_t){2, 1, 4, r->in, r->out, rule_in, rule_out, rule_w, NULL, 0, 0};
}

static void test_fuzzify(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    fx_q16_t in[2] = {q16(-0.25), q16(1.5)};
    fz_fuzzify(&r.e, &r.w, in);
    assert_near(deg01(r.w.mu[0][0]), 0.25, 1e-4);
    assert_near(deg01(r.w.mu[0][1]), 0.75, 1e-4);
    assert_near(deg01(r.w.mu[0][2]), 0, 0);
    assert_near(deg01(r.w.mu[1][0]), 0.25, 1e-4);
    assert_near(deg01(r.w.mu[1][1]), 0.75, 1e-4);
}

static void test_infer_min_weight_max(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    fx_q16_t in[2] = {q16(-0.25), q16(1.5)};
    fz_fuzzify(&r.e, &r.w, in);
    fz_infer(&r.e, &r.w);
    /* Rule 1: Neg 0.25 -> Up 0.25. Rule 2: min(0.75, 0.25) -> Flat 0.25.
     * Rule 3: min(0.75, 0.75) * 0.5 = 0.375 -> Up; max with 0.25 = 0.375.
     * Rule 4: Pos 0 -> nothing. */
    assert_near(deg01(r.w.act[0][0]), 0, 0);
    assert_near(deg01(r.w.act[0][1]), 0.25, 1e-4);
    assert_near(deg01(r.w.act[0][2]), 0.375, 1e-4);
}

static void test_eval_and_default(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    fx_q16_t in[2] = {q16(1), q16(0)}; /* only Pos fires, fully: u is Down */
    fx_q16_t out[1];
    assert_int_equal(fz_eval(&r.e, &r.w, in, out), 1u);
    /* Down over [-1, 0] falling from 1 to 0: centroid -1 + 1/3. */
    assert_near(dbl(out[0]), -2.0 / 3.0, 1e-4);
    /* No rule without inputs firing: take away all rules. */
    r.e.n_rules = 0;
    assert_int_equal(fz_eval(&r.e, &r.w, in, out), 0u);
    assert_int_equal(out[0], q16(0.25));
}

static void test_rule_without_antecedent_fires_fully(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    static const uint8_t any_in[] = {FZ_ANY, FZ_ANY};
    static const uint8_t any_out[] = {1};
    r.e.n_rules = 1;
    r.e.rule_in = any_in;
    r.e.rule_out = any_out;
    r.e.rule_weight = NULL;
    fx_q16_t in[2] = {q16(0.3), q16(0.3)}, out[1];
    assert_int_equal(fz_eval(&r.e, &r.w, in, out), 1u);
    assert_near(dbl(out[0]), 0.0, 1e-4);
}

static void test_check(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    assert_int_equal(fz_engine_check(&r.e), FZ_OK);
    assert_int_equal(fz_engine_check(NULL), FZ_ERR_NULL);
    static const uint8_t bad_in[] = {3, 0, 0, 0, 0, 0, 0, 0};
    rig_t b = r;
    b.e.rule_in = bad_in;
    assert_int_equal(fz_engine_check(&b.e), FZ_ERR_RULE);
    static const uint8_t bad_out[] = {3, 0, 0, 0};
    b = r;
    b.e.rule_out = bad_out;
    assert_int_equal(fz_engine_check(&b.e), FZ_ERR_RULE);
    b = r;
    b.in[0].min = q16(1);
    b.e.inputs = b.in;
    assert_int_equal(fz_engine_check(&b.e), FZ_ERR_RANGE);
    b = r;
    b.e.n_inputs = FZ_MAX_INPUTS + 1;
    assert_int_equal(fz_engine_check(&b.e), FZ_ERR_CAPACITY);
    b = r;
    b.tu[1].b = q16(-0.9); /* out of order */
    b.out[0].terms = b.tu;
    b.e.outputs = b.out;
    assert_int_equal(fz_engine_check(&b.e), FZ_ERR_TERM);
    static const fx_q15_t neg_w[] = {1, 1, -1, 1};
    b = r;
    b.e.rule_weight = neg_w;
    assert_int_equal(fz_engine_check(&b.e), FZ_ERR_WEIGHT);
    assert_string_not_equal(fz_status_str(FZ_ERR_TERM), "unknown error");
}

static void test_outputs_in_range_random(void **state)
{
    (void)state;
    rig_t r;
    rig_init(&r);
    test_rng_t g = {7};
    for (int i = 0; i < 100000; i++) {
        fx_q16_t in[2] = {(fx_q16_t)test_rng_next(&g), (fx_q16_t)test_rng_next(&g)};
        fx_q16_t out[1];
        uint32_t fired = fz_eval(&r.e, &r.w, in, out);
        if (fired) {
            assert_true(out[0] >= r.out[0].min && out[0] <= r.out[0].max);
        } else {
            assert_int_equal(out[0], r.out[0].default_value);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fuzzify),
        cmocka_unit_test(test_infer_min_weight_max),
        cmocka_unit_test(test_eval_and_default),
        cmocka_unit_test(test_rule_without_antecedent_fires_fully),
        cmocka_unit_test(test_check),
        cmocka_unit_test(test_outputs_in_range_random),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
