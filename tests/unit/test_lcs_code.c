/* test_lcs_code.c: the classifier encoding derived from an engine's shape
 * (with the paper's 11-bit example), the initial population (random and
 * from a rule base, FZ_ANY expanded), the rule tables and their engine on
 * the normal nav path, lcs_check and an exact resume. */
#include <string.h>

#include "test_util.h"
#include "test_lcs_util.h"

#include "firmware/lcs/lcs.h"
#include "firmware/nav/nav.h"
#include "firmware/nav/nav_rules.h"

static lcs_classifier_t pop[4096], pop2[4096];
static uint8_t rin[FZ_MAX_RULES * FZ_MAX_INPUTS], rout[FZ_MAX_RULES * FZ_MAX_OUTPUTS];

static void test_expert_shape(void **state)
{
    (void)state;
    uint16_t n = 0;
    assert_int_equal(lcs_code_shape(&nav_default_BG, &n), LCS_OK);
    assert_int_equal(n, 81);
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, pop, 4096), LCS_OK);
    assert_int_equal(s.size, 243);
    assert_int_equal(s.in.n_fields, 4);
    assert_int_equal(s.in.n_bits, 8);
    assert_int_equal(s.out.n_fields, 2);
    assert_int_equal(s.out.n_bits, 5); /* LinVel 3 terms: 2 bits, RotVel 5 terms: 3 bits */
    for (int f = 0; f < 4; f++) {
        assert_int_equal(s.in.width[f], 2);
        assert_int_equal(s.in.shift[f], 6 - 2 * f);
    }
    assert_int_equal(s.out.width[0], 2);
    assert_int_equal(s.out.shift[0], 3);
    assert_int_equal(s.out.width[1], 3);
    /* Heading Ahead(1), Left Far(2), Front Far(2), Right Medium(1) -> Fast(2), Zero(2). */
    const uint8_t ti[4] = {1, 2, 2, 1}, to[2] = {2, 2};
    assert_int_equal(lcs_cond_encode(&s, ti), 0x69u); /* 01 10 10 01 */
    assert_int_equal(lcs_msg_encode(&s, to), 0x12u);  /* 10 010 */
    assert_int_equal(lcs_cond_index(&s, 0x69u), 1 * 27 + 2 * 9 + 2 * 3 + 1);
}

/* The paper's example: Heading with 3 terms (2 bits), three Distance
 * groups with 2 terms (1 bit each), LinVel and RotVel with 5..8 terms
 * (3 bits each): 11 bits. Its rule Heading Left[0], Far[0], Near[1], Far[0]
 * -> Slow[0], Right[2] is 00 0 1 0 | 000 010 here. */
static void test_paper_example(void **state)
{
    (void)state;
    shape_t sh;
    const int tin[4] = {3, 2, 2, 2}, tout[2] = {5, 5};
    shape_make(&sh, 4, tin, 2, tout);
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    assert_int_equal(lcs_init(&s, &d, &sh.e, NULL, pop, 4096), LCS_OK);
    assert_int_equal(s.in.n_bits + s.out.n_bits, 11);
    const uint8_t ti[4] = {0, 0, 1, 0}, to[2] = {0, 2};
    uint32_t cond = lcs_cond_encode(&s, ti);
    uint16_t msg = lcs_msg_encode(&s, to);
    assert_int_equal((cond << s.out.n_bits) | msg, 0x82u); /* 00010000010 */
    /* The string printed in the paper, 00100011100, reads here as
     * Heading 0, Distances 1 0 0, LinVel 3, RotVel 4. */
    uint32_t paper = 0x11Cu;
    uint8_t pi[4], po[2];
    lcs_cond_decode(&s, paper >> 6, pi);
    lcs_msg_decode(&s, (uint16_t)(paper & 0x3Fu), po);
    assert_int_equal(pi[0], 0);
    assert_int_equal(pi[1], 1);
    assert_int_equal(pi[2], 0);
    assert_int_equal(pi[3], 0);
    assert_int_equal(po[0], 3);
    assert_int_equal(po[1], 4);
}

static void test_index_roundtrip_and_validity(void **state)
{
    (void)state;
    shape_t sh;
    const int tin[4] = {3, 1, 5, 2}, tout[2] = {3, 7};
    shape_make(&sh, 4, tin, 2, tout);
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    assert_int_equal(lcs_init(&s, &d, &sh.e, NULL, pop, 4096), LCS_OK);
    assert_int_equal(s.n_ante, 30);
    assert_int_equal(s.in.width[1], 0); /* one term: no bits */
    assert_int_equal(s.in.n_bits, 2 + 0 + 3 + 1);
    uint32_t prev = 0;
    for (uint16_t a = 0; a < s.n_ante; a++) {
        uint32_t c = lcs_cond_of_index(&s, a);
        assert_int_equal(lcs_cond_index(&s, c), a);
        assert_true(lcs_cond_valid(&s, c));
        if (a > 0) {
            assert_true(c > prev); /* bit order == antecedent order */
        }
        prev = c;
    }
    /* Every code of the fields: valid exactly when each index < n_terms. */
    int n_valid = 0;
    for (uint32_t c = 0; c < 64; c++) {
        uint8_t t[4];
        lcs_cond_decode(&s, c, t);
        int ok = t[0] < 3 && t[2] < 5 && t[3] < 2;
        assert_int_equal(lcs_cond_valid(&s, c), ok);
        n_valid += ok;
    }
    assert_int_equal(n_valid, 30);
    assert_false(lcs_cond_valid(&s, 64u)); /* a bit beyond the string */
    int n_msg = 0;
    for (uint32_t m = 0; m < 64; m++) {
        n_msg += lcs_msg_valid(&s, (uint16_t)m);
    }
    assert_int_equal(n_msg, 21);
}

static void test_init_random(void **state)
{
    (void)state;
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    d.per_antecedent = 4;
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, pop, 324), LCS_OK);
    assert_int_equal(s.size, 324);
    assert_int_equal(lcs_check(&s), LCS_OK);
    long msgs[32] = {0};
    for (uint16_t i = 0; i < s.size; i++) {
        assert_int_equal(lcs_cond_index(&s, s.pop[i].cond), i / 4);
        assert_int_equal(s.pop[i].strength, d.initial_strength);
        assert_true(lcs_msg_valid(&s, s.pop[i].msg));
        msgs[s.pop[i].msg]++;
    }
    int distinct = 0;
    for (int m = 0; m < 32; m++) {
        distinct += msgs[m] > 0;
    }
    assert_int_equal(distinct, 15); /* 3 x 5 messages, all drawn */
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, pop, 323), LCS_ERR_CAPACITY);
}

/* The expert's row for an antecedent (its rules are one per combination). */
static const uint8_t *expert_out(const uint8_t *terms)
{
    const fz_engine_t *e = &nav_default_BG;
    for (uint16_t r = 0; r < e->n_rules; r++) {
        if (memcmp(&e->rule_in[r * 4], terms, 4) == 0) {
            return &e->rule_out[r * 2];
        }
    }
    fail_msg("no expert rule");
    return NULL;
}

static void test_init_from_expert(void **state)
{
    (void)state;
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, &nav_default_BG, pop, 4096), LCS_OK);
    lcs_table_t t;
    assert_int_equal(lcs_table_init(&s, &t, rin, rout, FZ_MAX_RULES), LCS_OK);
    for (uint16_t a = 0; a < 81; a++) {
        const uint8_t *want = expert_out(&rin[a * 4]);
        assert_memory_equal(&rout[a * 2], want, 2);
        for (int j = 0; j < 3; j++) { /* seed_copies 3: every copy */
            uint8_t m[2];
            lcs_msg_decode(&s, s.pop[a * 3 + j].msg, m);
            assert_memory_equal(m, want, 2);
        }
    }
    /* One copy: the first of each group, the others random. */
    d.seed_copies = 1;
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, &nav_default_BG, pop, 4096), LCS_OK);
    int other_differs = 0;
    for (uint16_t a = 0; a < 81; a++) {
        uint8_t m[2];
        lcs_msg_decode(&s, s.pop[a * 3].msg, m);
        assert_memory_equal(m, expert_out(&rin[a * 4]), 2);
        other_differs += s.pop[a * 3 + 1].msg != s.pop[a * 3].msg;
    }
    assert_true(other_differs > 50);
}

/* FZ_ANY expanded; per output the most specific covering rule, the first
 * of equals; weight-0 rules and FZ_NONE outputs do not count. */
static void test_seed_specificity(void **state)
{
    (void)state;
    shape_t sh;
    const int tin[2] = {3, 2}, tout[2] = {3, 3};
    shape_make(&sh, 2, tin, 2, tout);
    static const uint8_t ri[] = {FZ_ANY, FZ_ANY, 1, FZ_ANY, 1, 1, 2, 0, 2, 0};
    static const uint8_t ro[] = {0, 0, 1, FZ_NONE, 2, 1, FZ_NONE, 2, 1, 1};
    static const fx_q15_t rw[] = {FX_Q15_ONE, FX_Q15_ONE, 0, FX_Q15_ONE, FX_Q15_ONE};
    fz_engine_t seed = sh.e;
    seed.n_rules = 5;
    seed.rule_in = ri;
    seed.rule_out = ro;
    seed.rule_weight = rw;
    assert_int_equal(fz_engine_check(&seed), FZ_OK);
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    assert_int_equal(lcs_init(&s, &d, &sh.e, &seed, pop, 4096), LCS_OK);
    lcs_table_t t;
    assert_int_equal(lcs_table_init(&s, &t, rin, rout, FZ_MAX_RULES), LCS_OK);
    static const uint8_t want[6][2] = {{0, 0}, {0, 0}, {1, 0}, {1, 0}, {1, 2}, {0, 0}};
    for (int a = 0; a < 6; a++) {
        assert_memory_equal(&rout[a * 2], want[a], 2);
    }
    /* Of another shape: refused. */
    assert_int_equal(lcs_init(&s, &d, &sh.e, &nav_default_BG, pop, 4096), LCS_ERR_SEED);
}

static void test_errors(void **state)
{
    (void)state;
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    assert_int_equal(lcs_init(NULL, &d, &nav_default_BG, NULL, pop, 4096), LCS_ERR_NULL);
    assert_int_equal(lcs_init(&s, NULL, &nav_default_BG, NULL, pop, 4096), LCS_ERR_NULL);
    assert_int_equal(lcs_init(&s, &d, NULL, NULL, pop, 4096), LCS_ERR_NULL);
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, NULL, 4096), LCS_ERR_NULL);
    shape_t sh;
    const int tin[7] = {3, 3, 3, 3, 3, 3, 3}, tout[2] = {3, 5};
    shape_make(&sh, 7, tin, 2, tout); /* 2187 antecedents */
    assert_int_equal(lcs_init(&s, &d, &sh.e, NULL, pop, 4096), LCS_ERR_SHAPE);
    const int tin2[6] = {4, 4, 4, 4, 2, 2}; /* 1024: the most */
    shape_make(&sh, 6, tin2, 2, tout);
    d.per_antecedent = 1;
    assert_int_equal(lcs_init(&s, &d, &sh.e, NULL, pop, 4096), LCS_OK);
    assert_int_equal(s.n_ante, 1024);
    d = lcs_default_def();
    lcs_def_t bad[12];
    for (int i = 0; i < 12; i++) {
        bad[i] = d;
    }
    bad[0].per_antecedent = 0;
    bad[1].f_bid = 0;
    bad[2].f_bid = LCS_RATE_ONE + 1u;
    bad[3].life_tax = LCS_RATE_ONE;
    bad[4].bid_noise = -1;
    bad[5].p_crossover = FX_Q16_ONE + 1;
    bad[6].p_mutation = -1;
    bad[7].ga_offspring = 0;
    bad[8].ga_offspring = LCS_MAX_OFFSPRING + 1;
    bad[9].initial_strength = 0;
    bad[10].payment = (lcs_payment_t)7;
    bad[11].replace = (lcs_replace_t)7;
    for (int i = 0; i < 12; i++) {
        assert_int_equal(lcs_init(&s, &bad[i], &nav_default_BG, NULL, pop, 4096), LCS_ERR_PARAM);
    }
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, pop, 4096), LCS_OK);
    lcs_table_t t;
    assert_int_equal(lcs_table_init(&s, &t, rin, rout, 80), LCS_ERR_CAPACITY);
    assert_int_equal(lcs_table_init(&s, &t, NULL, rout, 81), LCS_ERR_NULL);
    assert_int_equal(lcs_table_init(&s, &t, rin, rout, 81), LCS_OK);
    for (int st = LCS_OK; st <= LCS_ERR_STATE; st++) {
        assert_non_null(lcs_status_str((lcs_status_t)st));
    }
    lcs_feedback_t fb = {0};
    fz_work_t w;
    lcs_crisp_work(&s, 0, &w);
    assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_ERR_SEQUENCE);
    assert_int_equal(lcs_reinforce(&s, NULL, NULL), LCS_ERR_NULL);
}

/* The expert-seeded table's engine computes what the expert's does. */
static void test_table_engine_is_expert(void **state)
{
    (void)state;
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, &nav_default_BG, pop, 4096), LCS_OK);
    lcs_table_t t;
    assert_int_equal(lcs_table_init(&s, &t, rin, rout, FZ_MAX_RULES), LCS_OK);
    assert_int_equal(fz_engine_check(&t.engine), FZ_OK);
    assert_int_equal(t.engine.n_rules, 81);
    test_rng_t r = {99};
    static fz_work_t w1, w2;
    for (int k = 0; k < 3000; k++) {
        fx_q16_t in[4] = {q16(test_rng_uniform(&r, -180, 180)), q16(test_rng_uniform(&r, 0, 3)),
                          q16(test_rng_uniform(&r, 0, 3)), q16(test_rng_uniform(&r, 0, 3))};
        fx_q16_t o1[2], o2[2];
        assert_int_equal(fz_eval(&t.engine, &w1, in, o1), fz_eval(&nav_default_BG, &w2, in, o2));
        assert_int_equal(o1[0], o2[0]);
        assert_int_equal(o1[1], o2[1]);
        /* The degrees the credit uses are the engine's AND over mu. */
        for (uint16_t a = 0; a < 81; a++) {
            fx_q15_t m = FX_Q15_ONE;
            for (int i = 0; i < 4; i++) {
                m = fx_q15_min(m, w1.mu[i][rin[a * 4 + i]]);
            }
            assert_int_equal(lcs_cond_degree(&s, &w1, lcs_cond_of_index(&s, a)), m);
        }
    }
}

static void test_auction_winners(void **state)
{
    (void)state;
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    d.bid_noise = 0;
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, pop, 4096), LCS_OK);
    test_rng_t r = {5};
    for (uint16_t i = 0; i < s.size; i++) {
        s.pop[i].strength = (fx_q16_t)(test_rng_next(&r) % 1000u) * 64;
    }
    lcs_table_t t;
    assert_int_equal(lcs_table_init(&s, &t, rin, rout, FZ_MAX_RULES), LCS_OK);
    assert_int_equal(lcs_auction(&s, &t), LCS_OK);
    assert_int_equal(s.run.auction_valid, 1);
    for (uint16_t a = 0; a < 81; a++) {
        int winners = 0;
        uint16_t best = (uint16_t)(a * 3);
        for (uint16_t j = (uint16_t)(a * 3); j < a * 3 + 3; j++) {
            winners += (s.pop[j].flags & LCS_F_WINNER) != 0;
            if (s.pop[j].strength > s.pop[best].strength) {
                best = j;
            }
        }
        assert_int_equal(winners, 1);
        assert_true(s.pop[best].flags & LCS_F_WINNER); /* no noise: the strongest */
        uint8_t m[2];
        lcs_msg_decode(&s, s.pop[best].msg, m);
        assert_memory_equal(&rout[a * 2], m, 2);
    }
    /* With noise the strongest does not always win. */
    s.def.bid_noise = FX_Q16_INT(1000);
    assert_int_equal(lcs_auction(&s, &t), LCS_OK);
    int not_strongest = 0;
    for (uint16_t a = 0; a < 81; a++) {
        uint16_t best = (uint16_t)(a * 3);
        for (uint16_t j = (uint16_t)(a * 3); j < a * 3 + 3; j++) {
            if (s.pop[j].strength > s.pop[best].strength) {
                best = j;
            }
        }
        not_strongest += (s.pop[best].flags & LCS_F_WINNER) == 0;
    }
    assert_true(not_strongest > 10);
}

static nav_def_t pioneer_def(const fz_engine_t *bg)
{
    nav_def_t d;
    nav_default_def(&d);
    d.base[NAV_BG] = bg;
    d.base[NAV_BL] = &nav_default_BL;
    d.base[NAV_BR] = &nav_default_BR;
    d.selector = NAV_SEL_FIXED;
    d.fixed_base = NAV_BG;
    d.groups.n_groups = 3;
    d.groups.sonar_mask[0] = 0x03u;
    d.groups.sonar_mask[1] = 0x3Cu;
    d.groups.sonar_mask[2] = 0xC0u;
    return d;
}

/* The trainer's loop: auction, nav_step on the table's engine, credit from
 * ctrl.work. Seeded from the expert (and without the GA, which would change
 * the rules), the robot drives as the expert's. */
static void test_nav_path(void **state)
{
    (void)state;
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    d.n_gen = 0;
    d.no_progress_steps = 0;
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, &nav_default_BG, pop, 4096), LCS_OK);
    static lcs_table_t t;
    assert_int_equal(lcs_table_init(&s, &t, rin, rout, FZ_MAX_RULES), LCS_OK);
    static nav_ctrl_t learn, expert;
    nav_def_t dl = pioneer_def(&t.engine), de = pioneer_def(&nav_default_BG);
    assert_int_equal(nav_init(&learn, &dl), NAV_OK);
    assert_int_equal(nav_init(&expert, &de), NAV_OK);
    nav_set_goal(&learn, q16(5), q16(1));
    nav_set_goal(&expert, q16(5), q16(1));
    test_rng_t r = {3};
    nav_sensors_t sn = {0};
    sn.n_sonar = 8;
    for (int k = 0; k < 300; k++) {
        sn.t_ms = (uint32_t)k * 100u;
        for (int i = 0; i < 8; i++) {
            sn.sonar[i] = q16(test_rng_uniform(&r, 0.2, 3.5));
        }
        sn.theta_deg = q16(test_rng_uniform(&r, -180, 180));
        nav_command_t cl, ce;
        assert_int_equal(lcs_auction(&s, &t), LCS_OK);
        nav_step(&learn, &sn, &cl);
        nav_step(&expert, &sn, &ce);
        assert_int_equal(cl.status, NAV_RUNNING);
        assert_int_equal(cl.v, ce.v);
        assert_int_equal(cl.w_deg, ce.w_deg);
        lcs_feedback_t fb = {FX_Q16_ONE, 0, 1, cl.goal_dist};
        assert_int_equal(lcs_reinforce(&s, &learn.work, &fb), LCS_OK);
        assert_true(s.last.n_fired >= 1);
        assert_int_equal(s.last.rewards, FX_Q16_ONE);
    }
    assert_int_equal(lcs_check(&s), LCS_OK);
}

static void test_check_catches(void **state)
{
    (void)state;
    static lcs_t s, c;
    lcs_def_t d = lcs_default_def();
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, pop, 4096), LCS_OK);
    assert_int_equal(lcs_check(&s), LCS_OK);
    memcpy(pop2, pop, sizeof pop);
    for (int k = 0; k < 8; k++) {
        c = s;
        c.pop = pop2;
        memcpy(pop2, pop, s.size * sizeof pop[0]);
        switch (k) {
        case 0: { lcs_classifier_t x = pop2[0]; pop2[0] = pop2[3]; pop2[3] = x; } break; /* unsorted */
        case 1: pop2[10].msg = 0x07u; break;          /* RotVel 7 of 5 */
        case 2: pop2[10].cond = 0x03u; break;         /* Right group index 3 of 3 */
        case 3: for (int j = 3; j < 6; j++) { pop2[j].cond = pop2[0].cond; } break; /* antecedent 1 missing */
        case 4: pop2[7].strength = -1; break;
        case 5: pop2[7].strength = LCS_STRENGTH_MAX + 1; break;
        case 6: pop2[7].flags = LCS_F_WINNER; break;
        case 7: c.run.auction_valid = 1; break;
        }
        assert_int_equal(lcs_check(&c), LCS_ERR_STATE);
    }
}

/* A run restored from its population, generator and counters goes on
 * exactly as the original. */
static void test_resume_exact(void **state)
{
    (void)state;
    static lcs_t a, b;
    lcs_def_t d = lcs_default_def();
    d.no_progress_steps = 50;
    assert_int_equal(lcs_init(&a, &d, &nav_default_BG, NULL, pop, 4096), LCS_OK);
    static lcs_table_t ta, tb;
    static uint8_t rin2[81 * 4], rout2[81 * 2];
    assert_int_equal(lcs_table_init(&a, &ta, rin, rout, FZ_MAX_RULES), LCS_OK);
    test_rng_t r = {17};
    static fz_work_t w;
    for (int k = 0; k < 6000; k++) {
        if (k == 3000) { /* save, and restore into b */
            assert_int_equal(lcs_init(&b, &d, &nav_default_BG, NULL, pop2, 4096), LCS_OK);
            memcpy(b.pop, a.pop, a.size * sizeof a.pop[0]);
            b.rng = a.rng;
            b.run = a.run;
            assert_int_equal(lcs_check(&b), LCS_OK);
            assert_int_equal(lcs_table_init(&b, &tb, rin2, rout2, 81), LCS_OK);
        }
        uint16_t ante = (uint16_t)(test_rng_next(&r) % 81u);
        fx_q16_t rew = (fx_q16_t)(test_rng_next(&r) % 65537u);
        lcs_feedback_t fb = {rew, (uint8_t)(test_rng_next(&r) % 500u == 0), 1,
                             q16(test_rng_uniform(&r, 1, 2))};
        lcs_crisp_work(&a, lcs_cond_of_index(&a, ante), &w);
        assert_int_equal(lcs_auction(&a, &ta), LCS_OK);
        assert_int_equal(lcs_reinforce(&a, &w, &fb), LCS_OK);
        if (k >= 3000) {
            assert_int_equal(lcs_auction(&b, &tb), LCS_OK);
            assert_int_equal(lcs_reinforce(&b, &w, &fb), LCS_OK);
        }
    }
    assert_true(a.run.ga_runs > 600);
    assert_memory_equal(a.pop, b.pop, a.size * sizeof a.pop[0]);
    assert_true(a.rng.state == b.rng.state);
    assert_memory_equal(&a.run, &b.run, sizeof a.run);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_expert_shape),
        cmocka_unit_test(test_paper_example),
        cmocka_unit_test(test_index_roundtrip_and_validity),
        cmocka_unit_test(test_init_random),
        cmocka_unit_test(test_init_from_expert),
        cmocka_unit_test(test_seed_specificity),
        cmocka_unit_test(test_errors),
        cmocka_unit_test(test_table_engine_is_expert),
        cmocka_unit_test(test_auction_winners),
        cmocka_unit_test(test_nav_path),
        cmocka_unit_test(test_check_catches),
        cmocka_unit_test(test_resume_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
