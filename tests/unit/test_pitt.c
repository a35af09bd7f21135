/* test_pitt.c: the Pittsburgh-style GA over whole rule bases
 * (host/trainer/pitt.c): crossover and mutation keep individuals valid and
 * complete, elitism keeps the best from falling, selection prefers the
 * fitter, determinism, the step budget, the rule file written. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_util.h"

#include "host/trainer/pitt.h"
#include "test_learn_util.h"

static pitt_shape_t expert_shape(void)
{
    pitt_shape_t s;
    memset(&s, 0, sizeof s);
    s.n_ante = 81;
    s.n_out = 2;
    s.out_terms[0] = 3; /* LinVel */
    s.out_terms[1] = 5; /* RotVel */
    return s;
}

static void test_crossover_mutation_valid(void **state)
{
    (void)state;
    pitt_shape_t s = expert_shape();
    uint32_t g = pitt_n_genes(&s);
    uint8_t a[PITT_MAX_GENES], b[PITT_MAX_GENES], c[PITT_MAX_GENES], before[PITT_MAX_GENES];
    lcs_rng_t rng;
    lcs_rng_seed(&rng, 42);
    int from_a = 0, from_b = 0;
    for (int trial = 0; trial < 200; trial++) {
        pitt_random(&rng, &s, a);
        pitt_random(&rng, &s, b);
        assert_true(pitt_valid(&s, a));
        assert_true(pitt_valid(&s, b));
        pitt_crossover(&rng, &s, a, b, c);
        assert_true(pitt_valid(&s, c));
        /* Per antecedent, the whole consequent comes from one parent. */
        for (uint32_t k = 0; k < s.n_ante; k++) {
            int ia = memcmp(c + 2 * k, a + 2 * k, 2) == 0;
            int ib = memcmp(c + 2 * k, b + 2 * k, 2) == 0;
            assert_true(ia || ib);
            from_a += ia && !ib;
            from_b += ib && !ia;
        }
        memcpy(before, c, g);
        uint32_t n = pitt_mutate(&rng, &s, FX_Q16_RATIO(1, 10), c);
        assert_true(pitt_valid(&s, c));
        uint32_t diff = 0;
        for (uint32_t i = 0; i < g; i++) {
            diff += c[i] != before[i];
        }
        assert_int_equal(diff, n); /* a mutation always changes its gene */
    }
    assert_true(from_a > 1000 && from_b > 1000);
    /* p = 1 changes every gene, p = 0 none; still valid. */
    pitt_random(&rng, &s, a);
    memcpy(before, a, g);
    assert_int_equal(pitt_mutate(&rng, &s, FX_Q16_ONE, a), g);
    for (uint32_t i = 0; i < g; i++) {
        assert_int_not_equal(a[i], before[i]);
    }
    assert_true(pitt_valid(&s, a));
    memcpy(before, a, g);
    assert_int_equal(pitt_mutate(&rng, &s, 0, a), 0);
    assert_memory_equal(a, before, g);
    /* An out-of-range gene is not valid. */
    a[4] = 3; /* gene 4 is antecedent 2's LinVel, which has 3 terms */
    assert_false(pitt_valid(&s, a));
}

/* A synthetic fitness: the genes equal to a target. */
static void synthetic_scores(const pitt_shape_t *s, const uint8_t *pop, uint32_t n,
                             const uint8_t *target, pitt_score_t *score)
{
    uint32_t g = pitt_n_genes(s);
    for (uint32_t i = 0; i < n; i++) {
        memset(&score[i], 0, sizeof score[i]);
        for (uint32_t k = 0; k < g; k++) {
            score[i].reward += pop[i * g + k] == target[k] ? FX_Q16_ONE : 0;
        }
    }
}

static void test_elitism_best_non_decreasing(void **state)
{
    (void)state;
    pitt_shape_t s = expert_shape();
    uint32_t g = pitt_n_genes(&s);
    pitt_def_t d = pitt_default_def();
    d.population = 20;
    d.p_mutation = FX_Q16_RATIO(5, 100); /* disruptive, so that only elitism keeps the best */
    uint8_t *pop = malloc((size_t)d.population * g), *next = malloc((size_t)d.population * g);
    pitt_score_t score[20];
    uint8_t target[PITT_MAX_GENES];
    lcs_rng_t rng;
    lcs_rng_seed(&rng, 7);
    pitt_random(&rng, &s, target);
    for (uint32_t i = 0; i < d.population; i++) {
        pitt_random(&rng, &s, pop + i * g);
    }
    int64_t prev = -1, first = -1;
    for (int gen = 0; gen < 60; gen++) {
        synthetic_scores(&s, pop, d.population, target, score);
        int64_t best = 0;
        for (uint32_t i = 0; i < d.population; i++) {
            best = score[i].reward > best ? score[i].reward : best;
        }
        assert_true(best >= prev);
        first = first < 0 ? best : first;
        prev = best;
        pitt_breed(&rng, &s, &d, NAV_BL, pop, score, next);
        for (uint32_t i = 0; i < d.population; i++) {
            assert_true(pitt_valid(&s, next + i * g));
        }
        uint8_t *t = pop;
        pop = next;
        next = t;
    }
    assert_true(prev > first + 20 * FX_Q16_ONE); /* and it learns */
    /* Without elitism the best can fall (it does for this seed). */
    d.elite = 0;
    lcs_rng_seed(&rng, 7);
    for (uint32_t i = 0; i < d.population; i++) {
        pitt_random(&rng, &s, pop + i * g);
    }
    int fell = 0;
    prev = -1;
    for (int gen = 0; gen < 60; gen++) {
        synthetic_scores(&s, pop, d.population, target, score);
        int64_t best = 0;
        for (uint32_t i = 0; i < d.population; i++) {
            best = score[i].reward > best ? score[i].reward : best;
        }
        fell |= best < prev;
        prev = best;
        pitt_breed(&rng, &s, &d, NAV_BL, pop, score, next);
        uint8_t *t = pop;
        pop = next;
        next = t;
    }
    assert_true(fell);
    free(pop);
    free(next);
}

static void test_selection_prefers_fitter(void **state)
{
    (void)state;
    enum { N = 10 };
    pitt_score_t score[N];
    memset(score, 0, sizeof score);
    for (int i = 0; i < N; i++) {
        score[i].reward = (int64_t)((i * 7) % N) * FX_Q16_ONE; /* a permutation of 0..9 */
    }
    lcs_rng_t rng;
    lcs_rng_seed(&rng, 3);
    uint32_t hits[N] = {0};
    for (int k = 0; k < 10000; k++) {
        hits[pitt_tournament(&rng, NAV_BL, score, N, 3)]++;
    }
    /* By fitness rank r (0 worst), a 3-tournament picks r with probability
     * ((r+1)^3 - r^3) / 1000: the best 27.1%, the worst 0.1%. */
    uint32_t by_rank[N];
    for (int i = 0; i < N; i++) {
        by_rank[(i * 7) % N] = hits[i];
    }
    for (int r = 1; r < N; r++) {
        assert_true(by_rank[r] > by_rank[r - 1]);
    }
    assert_true(by_rank[N - 1] > 2300 && by_rank[N - 1] < 3100);
    assert_true(by_rank[0] < 60);
    /* Size 1 is a uniform draw. */
    memset(hits, 0, sizeof hits);
    for (int k = 0; k < 10000; k++) {
        hits[pitt_tournament(&rng, NAV_BL, score, N, 1)]++;
    }
    for (int i = 0; i < N; i++) {
        assert_true(hits[i] > 800 && hits[i] < 1200);
    }
    /* Ranking: BG by successes first, BL/BR by reward first. */
    pitt_score_t a = {.reward = 100 * FX_Q16_ONE, .successes = 0};
    pitt_score_t b = {.reward = 10 * FX_Q16_ONE, .successes = 1};
    assert_true(pitt_better(NAV_BG, &b, &a));
    assert_true(pitt_better(NAV_BR, &a, &b));
    assert_false(pitt_better(NAV_BG, &a, &a));
    uint32_t order[N];
    pitt_rank(NAV_BL, score, N, order);
    for (int r = 0; r < N; r++) {
        assert_int_equal(score[order[r]].reward, (int64_t)(N - 1 - r) * FX_Q16_ONE);
    }
}

/* A short real run: small population, short episodes. */
static pitt_run_t *small_run(test_env_t *t, uint32_t seed, int threads)
{
    learn_def_t ep = learn_default_def(NAV_BG);
    ep.time_limit = 8.0;
    pitt_def_t d = pitt_default_def();
    d.population = 5;
    d.episodes = 2;
    char err[256];
    pitt_run_t *r = pitt_new(&t->env, &ep, &d, seed, threads, err, sizeof err);
    if (r == NULL) {
        fail_msg("%s", err);
    }
    return r;
}

static char *rules_text(const pitt_run_t *r)
{
    rb_file_t *f = malloc(sizeof *f);
    char err[256];
    assert_non_null(f);
    if (pitt_rules(r, f, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    assert_non_null(m);
    assert_int_equal(rb_write_fcl(f, m), 0);
    assert_int_equal(fclose(m), 0);
    free(f);
    return text;
}

static char *run_text(test_env_t *t, uint32_t seed, int threads, uint32_t gens, uint64_t *steps)
{
    pitt_run_t *r = small_run(t, seed, threads);
    pitt_budget_t b = {0, gens};
    pitt_gen_t k;
    while ((k = pitt_generation(r, &b, NULL)) == PITT_GEN_DONE) {
    }
    assert_int_equal(k, PITT_GEN_BUDGET);
    assert_int_equal(pitt_stats(r)->generation, gens);
    *steps = pitt_stats(r)->steps;
    char *text = rules_text(r);
    pitt_free(r);
    return text;
}

static void test_determinism(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    uint64_t s1, s2, s3, s4;
    char *a = run_text(t, 11, 1, 2, &s1);
    char *b = run_text(t, 11, 1, 2, &s2);
    char *c = run_text(t, 11, 2, 2, &s3);
    char *d = run_text(t, 12, 1, 2, &s4);
    assert_string_equal(a, b);
    assert_int_equal(s1, s2);
    assert_string_equal(a, c); /* threads do not change the result */
    assert_int_equal(s1, s3);
    assert_string_not_equal(a, d);
    free(a);
    free(b);
    free(c);
    free(d);
    test_env_free(t);
}

static void test_budget_stops_at_steps(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    /* The steps after each of 4 generations, without a step budget. */
    pitt_run_t *r = small_run(t, 5, 1);
    pitt_budget_t free_b = {0, 0};
    uint64_t after[4];
    for (int g = 0; g < 4; g++) {
        assert_int_equal(pitt_generation(r, &free_b, NULL), PITT_GEN_DONE);
        after[g] = pitt_stats(r)->steps;
        assert_true(g == 0 || after[g] > after[g - 1]);
    }
    pitt_free(r);
    /* A budget between generations 2 and 3: two generations are used, the
     * third would pass it and is dropped, its steps not counted. */
    uint64_t budget = after[1] + (after[2] - after[1]) / 2;
    r = small_run(t, 5, 2);
    pitt_budget_t b = {budget, 0};
    int done = 0;
    pitt_gen_t k;
    while ((k = pitt_generation(r, &b, NULL)) == PITT_GEN_DONE) {
        done++;
        assert_true(pitt_stats(r)->steps <= budget);
    }
    assert_int_equal(k, PITT_GEN_BUDGET);
    assert_int_equal(done, 2);
    assert_int_equal(pitt_stats(r)->steps, after[1]);
    assert_int_equal(pitt_generation(r, &b, NULL), PITT_GEN_BUDGET); /* and stays stopped */
    assert_int_equal(pitt_stats(r)->generation, 2);
    pitt_free(r);
    /* Exactly the steps of two generations: two. */
    r = small_run(t, 5, 1);
    b.max_steps = after[1];
    done = 0;
    while (pitt_generation(r, &b, NULL) == PITT_GEN_DONE) {
        done++;
    }
    assert_int_equal(done, 2);
    pitt_free(r);
    test_env_free(t);
}

/* Common random numbers: in a generation every individual runs the same
 * starts, so equal individuals score equally; the next generation runs
 * other starts. */
static void test_same_starts_in_a_generation(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    pitt_run_t *r = small_run(t, 9, 2);
    uint32_t g = pitt_n_genes(pitt_shape(r));
    uint8_t *pop = pitt_population(r);
    for (uint32_t i = 1; i < 5; i++) {
        memcpy(pop + i * g, pop, g);
    }
    pitt_budget_t b = {0, 0};
    assert_int_equal(pitt_generation(r, &b, NULL), PITT_GEN_DONE);
    const pitt_score_t *s = pitt_scores(r);
    for (uint32_t i = 1; i < 5; i++) {
        assert_int_equal(s[i].steps, s[0].steps);
        assert_int_equal(s[i].reward, s[0].reward);
        assert_int_equal(s[i].successes, s[0].successes);
    }
    pitt_score_t first = s[0];
    /* The same individual again, in the next generation: other starts. */
    pop = pitt_population(r);
    for (uint32_t i = 0; i < 5; i++) {
        memcpy(pop + i * g, pitt_best_genes(r), g);
    }
    assert_int_equal(pitt_generation(r, &b, NULL), PITT_GEN_DONE);
    s = pitt_scores(r);
    assert_true(s[0].steps != first.steps || s[0].reward != first.reward);
    for (uint32_t i = 1; i < 5; i++) {
        assert_int_equal(s[i].reward, s[0].reward);
    }
    pitt_free(r);
    test_env_free(t);
}

static void test_stop_flag(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    pitt_run_t *r = small_run(t, 5, 1);
    atomic_int stop;
    atomic_init(&stop, 1);
    pitt_budget_t b = {0, 0};
    assert_int_equal(pitt_generation(r, &b, &stop), PITT_GEN_STOPPED);
    assert_int_equal(pitt_stats(r)->generation, 0);
    assert_int_equal(pitt_stats(r)->steps, 0);
    pitt_free(r);
    test_env_free(t);
}

static void test_rules_complete(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    pitt_shape_t s;
    char err[256];
    assert_int_equal(pitt_shape_of(&t->env, NAV_BG, &s, err, sizeof err), 0);
    assert_int_equal(s.n_ante, 81);
    assert_int_equal(s.n_out, 2);
    uint8_t genes[PITT_MAX_GENES];
    lcs_rng_t rng;
    lcs_rng_seed(&rng, 1);
    pitt_random(&rng, &s, genes);
    rb_file_t *f = malloc(sizeof *f);
    assert_non_null(f);
    assert_int_equal(pitt_rules_of(&t->env, NAV_BG, &s, genes, f, err, sizeof err), 0);
    const rb_block_t *bg = rb_find_block_const(f, "BG");
    assert_non_null(bg);
    assert_int_equal(bg->n_rules, 81);
    assert_int_equal(fz_engine_check(&bg->engine), FZ_OK);
    /* Every antecedent exactly once, input 0 most significant. */
    int seen[81] = {0};
    for (int r = 0; r < 81; r++) {
        int a = 0;
        for (int i = 0; i < bg->n_inputs; i++) {
            a = a * bg->in[i].var.n_terms + bg->rule_in[r * bg->n_inputs + i];
        }
        assert_int_equal(a, r);
        seen[a]++;
    }
    for (int a = 0; a < 81; a++) {
        assert_int_equal(seen[a], 1);
    }
    assert_memory_equal(bg->rule_out, genes, 162);
    /* The other bases are the env's. */
    const rb_block_t *bl = rb_find_block_const(f, "BL");
    const rb_block_t *bl0 = rb_find_block_const(t->env.rules, "BL");
    assert_int_equal(bl->n_rules, bl0->n_rules);
    assert_memory_equal(bl->rule_out, bl0->rule_out, (size_t)bl0->n_rules * bl0->n_outputs);
    /* A written file reads back. */
    char *text = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&text, &len);
    assert_int_equal(rb_write_fcl(f, m), 0);
    assert_int_equal(fclose(m), 0);
    rb_file_t *g = malloc(sizeof *g);
    assert_int_equal(rb_read_fcl_text("mem", text, len, g, err, sizeof err), 0);
    assert_memory_equal(rb_find_block_const(g, "BG")->rule_out, genes, 162);
    free(g);
    free(text);
    free(f);
    test_env_free(t);
}

static void test_bad_setup(void **state)
{
    (void)state;
    test_env_t *t = test_env_new("train-bg");
    learn_def_t ep = learn_default_def(NAV_BG);
    pitt_def_t d = pitt_default_def();
    char err[256];
    d.elite = d.population;
    assert_null(pitt_new(&t->env, &ep, &d, 1, 1, err, sizeof err));
    d = pitt_default_def();
    d.population = 1;
    assert_null(pitt_new(&t->env, &ep, &d, 1, 1, err, sizeof err));
    d = pitt_default_def();
    d.episodes = 0;
    assert_null(pitt_new(&t->env, &ep, &d, 1, 1, err, sizeof err));
    test_env_free(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_crossover_mutation_valid),
        cmocka_unit_test(test_elitism_best_non_decreasing),
        cmocka_unit_test(test_selection_prefers_fitter),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_budget_stops_at_steps),
        cmocka_unit_test(test_same_starts_in_a_generation),
        cmocka_unit_test(test_stop_flag),
        cmocka_unit_test(test_rules_complete),
        cmocka_unit_test(test_bad_setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
