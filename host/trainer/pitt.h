/*
 * pitt.h: a Pittsburgh-style genetic algorithm over whole rule bases, the
 * trainer's second learner (`./trainer pitt`, docs/pittsburgh.md).
 *
 * An individual is a complete rule base for one base (BG, BL or BR): one
 * consequent (a term index per output: LinVel, RotVel) for every antecedent
 * of the complete precondition set, antecedent order as the classifier
 * system's (mixed radix, input 0 most significant), so the same shape the
 * classifier system learns. Its genes are n_ante * n_out bytes.
 *
 * Its fitness comes from E episodes with it driving (the selector fixed to
 * the learned base), learn_episode.h's episodes (the same world, start jitter,
 * time limit, reward learn_reward and success definition as the classifier
 * system's learner): every individual of a generation runs the same E
 * starts (common random numbers), new starts every generation (or the same
 * for the whole run with fixed_starts).
 *
 *   pitt_env/def ...;  pitt_run_t *r = pitt_new(&env, &def, seed, err, n);
 *   while (pitt_generation(r, &stop) == PITT_GEN_DONE) { ... }
 *   pitt_rules(r, file, ...);  pitt_free(r);
 *
 * Everything is a function of the seed: the same seed gives the same
 * individuals, scores and output whatever the number of threads.
 */
#ifndef PITT_H
#define PITT_H

#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>

#include "firmware/lcs/lcs.h"
#include "host/rules/rb.h"
#include "host/trainer/learn.h"

#define PITT_MAX_POPULATION 10000u
#define PITT_MAX_EPISODES 1000u
#define PITT_MAX_GENES (FZ_MAX_RULES * FZ_MAX_OUTPUTS)

/* ---- the GA, apart from the simulation (the unit tests drive it) ---- */

/* What an individual is made of. */
typedef struct {
    uint16_t n_ante;                    /* antecedents (81 for the expert variables) */
    uint8_t n_out;                      /* outputs per consequent (2) */
    uint8_t out_terms[FZ_MAX_OUTPUTS];  /* each output's term count */
} pitt_shape_t;

static inline uint32_t pitt_n_genes(const pitt_shape_t *s)
{
    return (uint32_t)s->n_ante * s->n_out;
}

/* The GA's parameters. Probabilities are Q15.16 (p * 65536), as lcs's. */
typedef struct {
    uint32_t population;    /* P (40) */
    uint32_t episodes;      /* E: episodes per evaluation (3) */
    uint32_t elite;         /* the best this many go on unchanged (2) */
    uint32_t tournament;    /* tournament size (3) */
    fx_q16_t p_crossover;   /* a child is crossed (uniform, per antecedent) with this (0.9) */
    fx_q16_t p_mutation;    /* every gene (term index) of a child with this (0.01) */
    int fixed_starts;       /* 1: the same E starts every generation (0) */
} pitt_def_t;

pitt_def_t pitt_default_def(void);

/* An individual's score over its E episodes (sums). */
typedef struct {
    int64_t reward;      /* Q15.16, summed over the episodes (learn_reward, collisions 0) */
    uint32_t successes;  /* BG: goal reached; BL/BR: time limit reached without a collision */
    uint32_t collisions;
    uint64_t steps;      /* control steps */
} pitt_score_t;

/* Whether a ranks strictly above b: BG by successes then reward, BL/BR by
 * reward then successes (the classifier learner's check does the same). */
int pitt_better(nav_base_t base, const pitt_score_t *a, const pitt_score_t *b);

/* Random genes (every gene uniform over its output's terms). */
void pitt_random(lcs_rng_t *rng, const pitt_shape_t *s, uint8_t *genes);
/* child = a with, per antecedent, its whole consequent taken from b with
 * probability 1/2. */
void pitt_crossover(lcs_rng_t *rng, const pitt_shape_t *s, const uint8_t *a, const uint8_t *b,
                    uint8_t *child);
/* Every gene with probability p: another term of its output, uniform over
 * the others. Returns the genes changed. */
uint32_t pitt_mutate(lcs_rng_t *rng, const pitt_shape_t *s, fx_q16_t p, uint8_t *genes);
/* Whether every gene names a term of its output. */
int pitt_valid(const pitt_shape_t *s, const uint8_t *genes);
/* Tournament: `size` draws with replacement from [0, n), the best by
 * pitt_better (the first drawn of equals). */
uint32_t pitt_tournament(lcs_rng_t *rng, nav_base_t base, const pitt_score_t *score, uint32_t n,
                         uint32_t size);
/* The ranking of a generation: order[0] the best (ties: lower index first). */
void pitt_rank(nav_base_t base, const pitt_score_t *score, uint32_t n, uint32_t *order);
/* The next generation from the scored one (pop: n * n_genes bytes): the
 * def->elite best copied, the rest children of tournament winners, crossed
 * and mutated. next must not overlap pop. */
void pitt_breed(lcs_rng_t *rng, const pitt_shape_t *s, const pitt_def_t *def, nav_base_t base,
                const uint8_t *pop, const pitt_score_t *score, uint8_t *next);

/* ---- the learner ---- */

/* How a run ends. */
typedef struct {
    uint64_t max_steps;     /* stop before a generation would pass this many steps in all (0: none) */
    uint32_t generations;   /* stop after this many generations (0: none) */
} pitt_budget_t;

typedef struct pitt_run pitt_run_t;

/* A run over env (learn.h; shared, read-only) learning base with the
 * episode definition ep (learn_default_def(base): time limit, jitter,
 * reward) and the GA def. The initial population is random. NULL with err. */
pitt_run_t *pitt_new(const learn_env_t *env, const learn_def_t *ep, const pitt_def_t *def,
                     uint32_t seed, int threads, char *err, size_t errlen);
void pitt_free(pitt_run_t *r);

typedef enum {
    PITT_GEN_DONE = 0,     /* a generation was evaluated and bred */
    PITT_GEN_BUDGET = 1,   /* the budget is spent: nothing changed */
    PITT_GEN_STOPPED = 2,  /* *stop was set: the generation was abandoned, nothing changed */
    PITT_GEN_ERROR = 3,    /* pitt_error says why */
} pitt_gen_t;

/* Evaluate the current generation on its starts and breed the next. When
 * its steps would take the run past budget->max_steps, the generation is
 * dropped (its steps not counted) and PITT_GEN_BUDGET returned: the steps
 * of the run only ever count the generations that it used. */
pitt_gen_t pitt_generation(pitt_run_t *r, const pitt_budget_t *budget, const atomic_int *stop);

/* The figures of the last generation evaluated. */
typedef struct {
    uint32_t generation;    /* generations evaluated */
    uint64_t steps;         /* control steps of those generations, in all */
    int have_best;
    pitt_score_t best;      /* the best individual of the last generation evaluated */
    double best_fitness;    /* its mean episode reward (reward units) */
    double mean_fitness;    /* the generation's mean of it */
} pitt_stats_t;

const pitt_stats_t *pitt_stats(const pitt_run_t *r);
/* The best individual of the last generation evaluated (the first random
 * one before any). */
const uint8_t *pitt_best_genes(const pitt_run_t *r);
const pitt_shape_t *pitt_shape(const pitt_run_t *r);
/* The current population (population * n_genes bytes; the caller may write
 * it between generations) and the scores of the last generation evaluated
 * (of the individuals it had, in their order). */
uint8_t *pitt_population(pitt_run_t *r);
const pitt_score_t *pitt_scores(const pitt_run_t *r);
const char *pitt_error(const pitt_run_t *r);
/* Live figures for a progress line: episodes finished in the current
 * generation. */
uint32_t pitt_episodes_done(pitt_run_t *r);

/* The mean episode reward of a score over E episodes, in reward units. */
double pitt_fitness(const pitt_score_t *s, uint32_t episodes);

/* out = env's rules with the base's block holding genes as a complete rule
 * table. 0, or -1 with err. */
int pitt_rules_of(const learn_env_t *env, nav_base_t base, const pitt_shape_t *s,
                  const uint8_t *genes, rb_file_t *out, char *err, size_t errlen);
int pitt_rules(const pitt_run_t *r, rb_file_t *out, char *err, size_t errlen);

/* One episode of env with genes driving base: index numbers its start and
 * its simulation's seed (with seed). learn_episode.h's episode runner
 * (learn_episode_run), the one the classifier learner's checks use, with
 * pitt's own simulation seeds. 0, 1 stopped, or -1 with err. */
typedef struct pitt_ctx pitt_ctx_t;
pitt_ctx_t *pitt_ctx_new(const learn_env_t *env, const learn_def_t *ep, char *err, size_t errlen);
void pitt_ctx_free(pitt_ctx_t *c);
int pitt_episode(pitt_ctx_t *c, const uint8_t *genes, uint32_t seed, uint32_t index,
                 const atomic_int *stop, pitt_score_t *out, char *err, size_t errlen);

/* The shape of env's block of base: 0, or -1 with err. */
int pitt_shape_of(const learn_env_t *env, nav_base_t base, pitt_shape_t *s, char *err,
                  size_t errlen);

/* The entry point of `./trainer pitt` (trainer_pitt.c). */
int trainer_pitt(int argc, char **argv);

#endif /* PITT_H */
