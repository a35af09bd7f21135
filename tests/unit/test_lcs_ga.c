/* test_lcs_ga.c: the GA: roulette frequencies against strengths (chi-square
 * at a fixed seed), measured crossover and mutation rates against their
 * parameters, offspring always valid (term counts that are not powers of
 * two, a single-term variable), strengths never out of range, every
 * antecedent always covered, under extreme strengths and both replacement
 * policies. */
#include <string.h>

#include "test_util.h"
#include "test_lcs_util.h"

#include "firmware/lcs/lcs.h"
#include "firmware/nav/nav_rules.h"

static lcs_classifier_t pop[2048];

/* The chi-square critical value for df degrees of freedom at p = 0.001
 * (Wilson-Hilferty). */
static double chi2_crit(int df)
{
    double z = 3.0902, a = 2.0 / (9.0 * df);
    return df * pow(1 - a + z * sqrt(a), 3);
}

static void test_roulette_chi2(void **state)
{
    (void)state;
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    d.per_antecedent = 1;
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, pop, 2048), LCS_OK);
    double total = 0;
    for (int i = 0; i < s.size; i++) {
        s.pop[i].strength = i % 10 == 0 ? 0 : (fx_q16_t)((i % 9) + 1) * FX_Q16_ONE + i;
        total += s.pop[i].strength;
    }
    const int n = 300000;
    static long count[81];
    memset(count, 0, sizeof count);
    for (int k = 0; k < n; k++) {
        uint16_t i = lcs_roulette(&s);
        assert_true(i < s.size);
        count[i]++;
    }
    double chi2 = 0;
    int cells = 0;
    for (int i = 0; i < s.size; i++) {
        if (s.pop[i].strength == 0) {
            assert_int_equal(count[i], 0); /* never a parent */
            continue;
        }
        double e = (double)n * s.pop[i].strength / total;
        chi2 += (count[i] - e) * (count[i] - e) / e;
        cells++;
    }
    print_message("roulette: chi-square %.1f, %d degrees of freedom (p = 0.001: %.1f)\n", chi2,
                  cells - 1, chi2_crit(cells - 1));
    assert_true(chi2 < chi2_crit(cells - 1));

    /* Every strength 0: uniform. */
    for (int i = 0; i < s.size; i++) {
        s.pop[i].strength = 0;
    }
    memset(count, 0, sizeof count);
    for (int k = 0; k < n; k++) {
        count[lcs_roulette(&s)]++;
    }
    chi2 = 0;
    for (int i = 0; i < s.size; i++) {
        double e = (double)n / s.size;
        chi2 += (count[i] - e) * (count[i] - e) / e;
    }
    assert_true(chi2 < chi2_crit(s.size - 1));

    /* The extremes: one at the maximum, the others 1 LSB. */
    for (int i = 0; i < s.size; i++) {
        s.pop[i].strength = i == 40 ? LCS_STRENGTH_MAX : 1;
    }
    int hits = 0;
    for (int k = 0; k < 10000; k++) {
        hits += lcs_roulette(&s) == 40;
    }
    assert_true(hits >= 9999);
}

/* Parents that differ in every field: a crossed pair shows its cut. */
static void test_crossover_rate(void **state)
{
    (void)state;
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, pop, 2048), LCS_OK);
    const uint8_t ta[4] = {0, 0, 0, 0}, tb[4] = {2, 2, 2, 2}, ma[2] = {0, 0}, mb[2] = {2, 4};
    lcs_classifier_t a = {lcs_cond_encode(&s, ta), lcs_msg_encode(&s, ma), 0, 0, FX_Q16_INT(3)};
    lcs_classifier_t b = {lcs_cond_encode(&s, tb), lcs_msg_encode(&s, mb), 0, 0, FX_Q16_INT(5)};
    const fx_q16_t ps[3] = {FX_Q16_RATIO(7, 10), 0, FX_Q16_ONE};
    for (int k = 0; k < 3; k++) {
        s.def.p_crossover = ps[k];
        const int n = 20000;
        int crossed = 0;
        long cuts[6] = {0};
        for (int j = 0; j < n; j++) {
            lcs_classifier_t c1, c2;
            int x = lcs_crossover(&s, &a, &b, &c1, &c2);
            assert_true(lcs_cond_valid(&s, c1.cond) && lcs_cond_valid(&s, c2.cond));
            assert_true(lcs_msg_valid(&s, c1.msg) && lcs_msg_valid(&s, c2.msg));
            uint8_t g1[6], g2[6];
            lcs_cond_decode(&s, c1.cond, g1);
            lcs_msg_decode(&s, c1.msg, g1 + 4);
            lcs_cond_decode(&s, c2.cond, g2);
            lcs_msg_decode(&s, c2.msg, g2 + 4);
            int cut = 6;
            while (cut > 0 && g1[cut - 1] != 0) {
                cut--;
            }
            for (int g = 0; g < 6; g++) { /* c1: a's fields up to the cut, then b's */
                uint8_t av = g < 4 ? ta[g] : ma[g - 4], bv = g < 4 ? tb[g] : mb[g - 4];
                assert_int_equal(g1[g], g < cut ? av : bv);
                assert_int_equal(g2[g], g < cut ? bv : av);
            }
            assert_int_equal(x, cut < 6);
            crossed += x;
            cuts[cut % 6]++;
        }
        double p = ps[k] / 65536.0;
        assert_near((double)crossed / n, p, 4 * sqrt(p * (1 - p) / n) + 1e-12);
        if (k == 0) {
            double chi2 = 0, e = crossed / 5.0;
            for (int c = 1; c < 6; c++) {
                chi2 += (cuts[c] - e) * (cuts[c] - e) / e;
            }
            assert_true(chi2 < 18.47); /* uniform cut: chi-square, 4 df, p = 0.001 */
            print_message("crossover: measured %.4f for p = 0.7\n", (double)crossed / n);
        }
    }
}

/* Term counts 3, 5, 2 and 1 on the inputs, 3 and 7 on the outputs: no
 * power of two but one, and a variable that cannot mutate. */
static void test_mutation_rate(void **state)
{
    (void)state;
    shape_t sh;
    const int tin[4] = {3, 5, 2, 1}, tout[2] = {3, 7};
    shape_make(&sh, 4, tin, 2, tout);
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    assert_int_equal(lcs_init(&s, &d, &sh.e, NULL, pop, 2048), LCS_OK);
    const int nt[6] = {3, 5, 2, 1, 3, 7};
    const int n = 30000;
    const fx_q16_t p = FX_Q16_RATIO(2, 10);
    static long changed[6], to[6][7];
    test_rng_t r = {4};
    long total = 0;
    for (int j = 0; j < n; j++) {
        uint8_t g0[6];
        for (int g = 0; g < 6; g++) {
            g0[g] = (uint8_t)(test_rng_next(&r) % (uint64_t)nt[g]);
        }
        lcs_classifier_t c = {lcs_cond_encode(&s, g0), lcs_msg_encode(&s, g0 + 4), 0, 0, 0};
        total += lcs_mutate(&s, &c, p);
        assert_true(lcs_cond_valid(&s, c.cond));
        assert_true(lcs_msg_valid(&s, c.msg));
        uint8_t g1[6];
        lcs_cond_decode(&s, c.cond, g1);
        lcs_msg_decode(&s, c.msg, g1 + 4);
        for (int g = 0; g < 6; g++) {
            assert_true(g1[g] < nt[g]);
            if (g1[g] != g0[g]) {
                changed[g]++;
                to[g][(g1[g] - g0[g] + nt[g]) % nt[g]]++;
            }
        }
    }
    long sum = 0;
    for (int g = 0; g < 6; g++) {
        sum += changed[g];
        if (nt[g] == 1) {
            assert_int_equal(changed[g], 0);
            continue;
        }
        assert_near((double)changed[g] / n, 0.2, 4 * sqrt(0.2 * 0.8 / n));
        /* The new term: uniform over the other n - 1. */
        double chi2 = 0, e = (double)changed[g] / (nt[g] - 1);
        for (int k = 1; k < nt[g]; k++) {
            chi2 += (to[g][k] - e) * (to[g][k] - e) / e;
        }
        if (nt[g] > 2) {
            assert_true(chi2 < chi2_crit(nt[g] - 2) + 5);
        }
    }
    assert_int_equal(sum, total);
    print_message("mutation: measured %.4f per term index for p = 0.2\n", (double)sum / (5.0 * n));
}

static void set_extreme(lcs_t *s, test_rng_t *r)
{
    for (int i = 0; i < s->size; i++) {
        switch (test_rng_next(r) % 5u) {
        case 0: s->pop[i].strength = 0; break;
        case 1: s->pop[i].strength = 1; break;
        case 2: s->pop[i].strength = LCS_STRENGTH_MAX; break;
        case 3: s->pop[i].strength = LCS_STRENGTH_MAX - 1; break;
        default: s->pop[i].strength = (fx_q16_t)(test_rng_next(r) % (uint64_t)LCS_STRENGTH_MAX); break;
        }
    }
}

/* Many GA runs with extreme strengths: always a valid, sorted, covered
 * population; the niche policy keeps every antecedent at k. */
static void run_validity(const fz_engine_t *shape, uint16_t k, lcs_replace_t rep, uint32_t seed)
{
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    d.per_antecedent = k;
    d.replace = rep;
    d.seed = seed;
    d.ga_offspring = LCS_MAX_OFFSPRING;
    d.p_mutation = FX_Q16_RATIO(1, 2);
    d.p_mutation_raised = FX_Q16_ONE;
    assert_int_equal(lcs_init(&s, &d, shape, NULL, pop, 2048), LCS_OK);
    test_rng_t r = {seed};
    for (int cycle = 0; cycle < 400; cycle++) {
        if (cycle % 4 == 0) {
            set_extreme(&s, &r);
        }
        int64_t total = lcs_total_strength(&s);
        assert_int_equal(lcs_ga(&s, cycle % 2), LCS_OK);
        assert_int_equal(lcs_check(&s), LCS_OK);
        assert_int_equal(lcs_total_strength(&s) - total, s.last.ga_delta);
        assert_int_equal(s.last.ga, cycle % 2 ? 2 : 1);
        assert_int_equal(s.last.ga_pairs, LCS_MAX_OFFSPRING / 2);
        if (rep == LCS_REPLACE_NICHE) {
            for (int i = 0; i < s.size; i++) {
                assert_int_equal(lcs_cond_index(&s, s.pop[i].cond), i / k);
            }
        }
    }
}

static void test_ga_validity(void **state)
{
    (void)state;
    shape_t sh;
    const int tin[4] = {3, 5, 2, 1}, tout[2] = {3, 7};
    shape_make(&sh, 4, tin, 2, tout);
    for (uint32_t seed = 1; seed <= 2; seed++) {
        run_validity(&nav_default_BG, 3, LCS_REPLACE_NICHE, seed);
        run_validity(&nav_default_BG, 3, LCS_REPLACE_GLOBAL, seed);
        run_validity(&nav_default_BG, 1, LCS_REPLACE_GLOBAL, seed);
        run_validity(&sh.e, 2, LCS_REPLACE_GLOBAL, seed);
        run_validity(&sh.e, 1, LCS_REPLACE_NICHE, seed);
    }
}

/* The global policy takes the weakest of the population, but never the last
 * classifier of an antecedent: antecedent 1's, at strength 0, survives. */
static void test_global_keeps_last(void **state)
{
    (void)state;
    shape_t sh;
    const int tin[1] = {2}, tout[1] = {5};
    shape_make(&sh, 1, tin, 1, tout);
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    d.per_antecedent = 3;
    d.replace = LCS_REPLACE_GLOBAL;
    d.p_mutation = 0;
    d.p_crossover = 0;
    assert_int_equal(lcs_init(&s, &d, &sh.e, NULL, pop, 2048), LCS_OK);
    for (int i = 0; i < 6; i++) {
        s.pop[i].strength = i < 3 ? FX_Q16_INT(100) : 0;
    }
    /* Parents (all from antecedent 0) make copies of antecedent 0: they
     * replace antecedent 1's zeros until one is left. */
    for (int run = 0; run < 10; run++) {
        assert_int_equal(lcs_ga(&s, 0), LCS_OK);
        assert_int_equal(lcs_check(&s), LCS_OK);
    }
    int n1 = 0;
    for (int i = 0; i < s.size; i++) {
        n1 += s.pop[i].cond == 1u;
    }
    assert_int_equal(n1, 1);
}

/* An offspring replaces the weakest of its antecedent and starts with the
 * mean strength of the antecedent's classifiers. */
static void test_niche_offspring_strength(void **state)
{
    (void)state;
    shape_t sh;
    const int tin[1] = {1}, tout[1] = {5};
    shape_make(&sh, 1, tin, 1, tout); /* one antecedent */
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    d.per_antecedent = 4;
    d.ga_offspring = 1;
    assert_int_equal(lcs_init(&s, &d, &sh.e, NULL, pop, 2048), LCS_OK);
    const fx_q16_t st[4] = {FX_Q16_INT(2), FX_Q16_INT(1), FX_Q16_INT(10), FX_Q16_INT(3)};
    for (int i = 0; i < 4; i++) {
        s.pop[i].strength = st[i];
    }
    assert_int_equal(lcs_ga(&s, 0), LCS_OK);
    assert_int_equal(s.last.ga_delta, FX_Q16_INT(4) - FX_Q16_INT(1));
    long seen[11] = {0};
    for (int i = 0; i < 4; i++) {
        assert_int_equal(s.pop[i].strength % FX_Q16_ONE, 0);
        seen[s.pop[i].strength / FX_Q16_ONE]++;
    }
    assert_int_equal(seen[1], 0); /* the weakest went */
    assert_int_equal(seen[2] + seen[3] + seen[10] + seen[4], 4);
    assert_true(seen[4] >= 1);
}

/* Rates measured over whole GA runs match the parameters, raised or not. */
static void test_ga_run_rates(void **state)
{
    (void)state;
    lcs_t s;
    lcs_def_t d = lcs_default_def();
    d.ga_offspring = 16;
    assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, pop, 2048), LCS_OK);
    for (int raised = 0; raised < 2; raised++) {
        long pairs = 0, crossed = 0, genes = 0, mutated = 0;
        for (int run = 0; run < 2000; run++) {
            assert_int_equal(lcs_ga(&s, raised), LCS_OK);
            pairs += s.last.ga_pairs;
            crossed += s.last.ga_crossed;
            genes += s.last.ga_genes;
            mutated += s.last.ga_mutated;
        }
        double pc = d.p_crossover / 65536.0;
        double pm = (raised ? d.p_mutation_raised : d.p_mutation) / 65536.0;
        assert_int_equal(pairs, 2000 * 8);
        assert_int_equal(genes, 2000 * 16 * 6);
        assert_near((double)crossed / pairs, pc, 4 * sqrt(pc * (1 - pc) / pairs));
        assert_near((double)mutated / genes, pm, 4 * sqrt(pm * (1 - pm) / genes));
        print_message("ga runs (raised %d): crossover %.4f (p %.2f), mutation %.4f (p %.2f)\n",
                      raised, (double)crossed / pairs, pc, (double)mutated / genes, pm);
    }
}

/* LCS_GA_FIRED: the GA's parents come from the antecedent that fired and,
 * without mutation (which can move an antecedent's term), its offspring
 * stay in it (the cut in the message), so every other antecedent's
 * classifiers are untouched; LCS_GA_ALL (the paper) breeds from the whole
 * population and changes others. */
static void test_ga_fired_stays_in_niche(void **state)
{
    (void)state;
    static lcs_classifier_t before[243];
    static uint8_t rin[81 * 4], rout[81 * 2];
    static fz_work_t w;
    for (int scope = LCS_GA_ALL; scope <= LCS_GA_FIRED; scope++) {
        lcs_t s;
        lcs_table_t t;
        lcs_def_t d = lcs_default_def();
        d.ga_scope = (lcs_ga_scope_t)scope;
        d.n_gen = 1;
        d.ga_offspring = 8;
        d.p_mutation = 0;
        d.p_mutation_raised = 0;
        assert_int_equal(lcs_init(&s, &d, &nav_default_BG, NULL, pop, 2048), LCS_OK);
        assert_int_equal(lcs_table_init(&s, &t, rin, rout, FZ_MAX_RULES), LCS_OK);
        uint32_t cond = lcs_cond_of_index(&s, 40);
        int changed_outside = 0, offspring_inside = 0;
        for (int k = 0; k < 50; k++) {
            memcpy(before, s.pop, sizeof before);
            lcs_crisp_work(&s, cond, &w);
            lcs_feedback_t fb = {FX_Q16_ONE, 0, 1, FX_Q16_INT(2)};
            assert_int_equal(lcs_auction(&s, &t), LCS_OK);
            assert_int_equal(lcs_reinforce(&s, &w, &fb), LCS_OK);
            assert_int_equal(s.last.ga, 1);
            assert_int_equal(lcs_check(&s), LCS_OK); /* flags clear, sorted, covered */
            for (int i = 0; i < s.size; i++) {
                if (s.pop[i].cond == cond) {
                    offspring_inside += s.pop[i].msg != before[i].msg;
                } else {
                    /* the tax changes every strength: compare the strings */
                    changed_outside += s.pop[i].cond != before[i].cond ||
                                       s.pop[i].msg != before[i].msg;
                }
            }
        }
        /* Parents of two antecedents: crossed, the children keep theirs only
         * with the cut in the message. */
        lcs_classifier_t a = s.pop[0], b = s.pop[s.size - 1u], c1, c2;
        int moved = 0;
        s.def.p_crossover = FX_Q16_ONE;
        for (int k = 0; k < 200; k++) {
            assert_int_equal(lcs_crossover(&s, &a, &b, &c1, &c2), 1);
            moved += c1.cond != a.cond || c2.cond != b.cond;
        }
        if (scope == LCS_GA_FIRED) {
            assert_int_equal(moved, 0);
            assert_int_equal(changed_outside, 0);
            assert_true(offspring_inside > 0);
        } else {
            assert_true(moved > 0);
            assert_true(changed_outside > 0);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roulette_chi2),     cmocka_unit_test(test_crossover_rate),
        cmocka_unit_test(test_mutation_rate),     cmocka_unit_test(test_ga_validity),
        cmocka_unit_test(test_global_keeps_last), cmocka_unit_test(test_niche_offspring_strength),
        cmocka_unit_test(test_ga_run_rates),      cmocka_unit_test(test_ga_fired_stays_in_niche),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
