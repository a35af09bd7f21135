/* pitt.c: a Pittsburgh-style GA over whole rule bases (pitt.h,
 * docs/pittsburgh.md): the GA, an episode runner, the generations. */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "host/trainer/pitt.h"

/* ---- the GA ----------------------------------------------------------------- */

pitt_def_t pitt_default_def(void)
{
    pitt_def_t d;
    memset(&d, 0, sizeof d);
    d.population = 40;
    d.episodes = 3;
    d.elite = 2;
    d.tournament = 3;
    d.p_crossover = FX_Q16_RATIO(9, 10);
    d.p_mutation = FX_Q16_RATIO(1, 100);
    d.fixed_starts = 0;
    return d;
}

int pitt_better(nav_base_t base, const pitt_score_t *a, const pitt_score_t *b)
{
    if (base == NAV_BG) {
        return a->successes > b->successes ||
               (a->successes == b->successes && a->reward > b->reward);
    }
    return a->reward > b->reward || (a->reward == b->reward && a->successes > b->successes);
}

void pitt_random(lcs_rng_t *rng, const pitt_shape_t *s, uint8_t *genes)
{
    for (uint32_t a = 0; a < s->n_ante; a++) {
        for (uint8_t o = 0; o < s->n_out; o++) {
            genes[a * s->n_out + o] = (uint8_t)lcs_rng_below(rng, s->out_terms[o]);
        }
    }
}

void pitt_crossover(lcs_rng_t *rng, const pitt_shape_t *s, const uint8_t *a, const uint8_t *b,
                    uint8_t *child)
{
    for (uint32_t k = 0; k < s->n_ante; k++) {
        const uint8_t *from = (lcs_rng_next(rng) & 1u) != 0u ? b : a;
        memcpy(child + k * s->n_out, from + k * s->n_out, s->n_out);
    }
}

uint32_t pitt_mutate(lcs_rng_t *rng, const pitt_shape_t *s, fx_q16_t p, uint8_t *genes)
{
    uint32_t changed = 0;
    for (uint32_t a = 0; a < s->n_ante; a++) {
        for (uint8_t o = 0; o < s->n_out; o++) {
            uint8_t n = s->out_terms[o];
            if (n < 2 || !lcs_rng_chance(rng, p)) {
                continue;
            }
            uint8_t *g = &genes[a * s->n_out + o];
            uint8_t t = (uint8_t)lcs_rng_below(rng, n - 1u);
            *g = t >= *g ? (uint8_t)(t + 1u) : t; /* uniform over the other terms */
            changed++;
        }
    }
    return changed;
}

int pitt_valid(const pitt_shape_t *s, const uint8_t *genes)
{
    for (uint32_t a = 0; a < s->n_ante; a++) {
        for (uint8_t o = 0; o < s->n_out; o++) {
            if (genes[a * s->n_out + o] >= s->out_terms[o]) {
                return 0;
            }
        }
    }
    return 1;
}

uint32_t pitt_tournament(lcs_rng_t *rng, nav_base_t base, const pitt_score_t *score, uint32_t n,
                         uint32_t size)
{
    uint32_t best = lcs_rng_below(rng, n);
    for (uint32_t k = 1; k < size; k++) {
        uint32_t c = lcs_rng_below(rng, n);
        if (pitt_better(base, &score[c], &score[best])) {
            best = c;
        }
    }
    return best;
}

void pitt_rank(nav_base_t base, const pitt_score_t *score, uint32_t n, uint32_t *order)
{
    /* Insertion sort: stable, so equals keep their index order. */
    for (uint32_t i = 0; i < n; i++) {
        uint32_t j = i;
        while (j > 0 && pitt_better(base, &score[i], &score[order[j - 1]])) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = i;
    }
}

void pitt_breed(lcs_rng_t *rng, const pitt_shape_t *s, const pitt_def_t *def, nav_base_t base,
                const uint8_t *pop, const pitt_score_t *score, uint8_t *next)
{
    uint32_t n = def->population;
    uint32_t g = pitt_n_genes(s);
    uint32_t *order = malloc(sizeof *order * n);
    uint32_t elite = def->elite < n ? def->elite : n;
    if (order != NULL) {
        pitt_rank(base, score, n, order);
        for (uint32_t i = 0; i < elite; i++) {
            memcpy(next + (size_t)i * g, pop + (size_t)order[i] * g, g);
        }
        free(order);
    } else {
        elite = 0; /* out of memory: no elitism rather than no run */
    }
    uint32_t size = def->tournament > 0 ? def->tournament : 1;
    for (uint32_t i = elite; i < n; i++) {
        uint8_t *c = next + (size_t)i * g;
        uint32_t a = pitt_tournament(rng, base, score, n, size);
        uint32_t b = pitt_tournament(rng, base, score, n, size);
        if (lcs_rng_chance(rng, def->p_crossover)) {
            pitt_crossover(rng, s, pop + (size_t)a * g, pop + (size_t)b * g, c);
        } else {
            memcpy(c, pop + (size_t)a * g, g);
        }
        (void)pitt_mutate(rng, s, def->p_mutation, c);
    }
}

double pitt_fitness(const pitt_score_t *s, uint32_t episodes)
{
    return episodes > 0 ? (double)s->reward / 65536.0 / episodes : 0.0;
}

/* ---- rule tables -------------------------------------------------------------- */

int pitt_shape_of(const learn_env_t *env, nav_base_t base, pitt_shape_t *s, char *err,
                  size_t errlen)
{
    const rb_block_t *b = rb_find_block_const(env->rules, learn_base_name(base));
    if (b == NULL) {
        snprintf(err, errlen, "%s: no function block %s, expected one", env->rules_spec,
                 learn_base_name(base));
        return -1;
    }
    uint16_t n_ante = 0;
    lcs_status_t ls = lcs_code_shape(&b->engine, &n_ante);
    if (ls != LCS_OK || n_ante == 0 || n_ante > FZ_MAX_RULES) {
        snprintf(err, errlen, "%s: block %s: not a shape a whole rule base can be learned for "
                              "(%s), expected Heading and distance groups -> LinVel, RotVel",
                 env->rules_spec, b->name, lcs_status_str(ls));
        return -1;
    }
    memset(s, 0, sizeof *s);
    s->n_ante = n_ante;
    s->n_out = b->n_outputs;
    for (uint8_t o = 0; o < b->n_outputs; o++) {
        s->out_terms[o] = b->out[o].var.n_terms;
    }
    return 0;
}

/* b's rules: every antecedent (mixed radix, input 0 most significant),
 * genes as the consequents. */
static void fill_block(rb_block_t *b, const pitt_shape_t *s, const uint8_t *genes)
{
    for (uint32_t a = 0; a < s->n_ante; a++) {
        uint32_t x = a;
        for (int i = b->n_inputs - 1; i >= 0; i--) {
            uint8_t n = b->in[i].var.n_terms;
            b->rule_in[a * b->n_inputs + (uint32_t)i] = (uint8_t)(x % n);
            x /= n;
        }
    }
    memcpy(b->rule_out, genes, pitt_n_genes(s));
    b->n_rules = s->n_ante;
    b->has_weights = 0;
    rb_block_link(b);
}

int pitt_rules_of(const learn_env_t *env, nav_base_t base, const pitt_shape_t *s,
                  const uint8_t *genes, rb_file_t *out, char *err, size_t errlen)
{
    rb_file_copy(out, env->rules);
    rb_block_t *b = rb_find_block(out, learn_base_name(base));
    if (b == NULL || !pitt_valid(s, genes)) {
        snprintf(err, errlen, "%s: no function block %s, or the rules do not fit it",
                 env->rules_spec, learn_base_name(base));
        return -1;
    }
    fill_block(b, s, genes);
    return 0;
}

/* ---- episodes (learn_episode.h's runner, the classifier learner's) -------------- */

struct pitt_ctx {
    learn_def_t ep;
    pitt_shape_t shape;
    rb_block_t block;   /* the individual's rules (rule_out rewritten per episode) */
    nav_def_t nav;      /* the selector fixed to the base, which runs block.engine */
    world_t scratch;    /* a copy of the world for learn_start_pose */
    learn_episode_t run;
};

/* The simulation seed of episode index of a run seeded seed (not the
 * classifier learner's learn_sim_seed: another salt). */
static uint64_t sim_seed(uint32_t seed, uint32_t index)
{
    uint64_t s = (((uint64_t)seed << 32) ^ (uint64_t)index) ^ (0x9177ull << 48);
    (void)learn_mix64(&s);
    return learn_mix64(&s);
}

pitt_ctx_t *pitt_ctx_new(const learn_env_t *env, const learn_def_t *ep, char *err, size_t errlen)
{
    if (env->robot < 0 || env->robot >= env->world->n_robots) {
        snprintf(err, errlen, "%s: no robot %d to learn with", env->world_spec, env->robot + 1);
        return NULL;
    }
    if ((unsigned)ep->base >= NAV_N_BASES || !(ep->control_dt > 0) || !(ep->time_limit > 0)) {
        snprintf(err, errlen, "pitt: an episode parameter is out of range");
        return NULL;
    }
    pitt_ctx_t *c = calloc(1, sizeof *c);
    if (c == NULL) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    c->ep = *ep;
    world_init(&c->scratch);
    if (pitt_shape_of(env, ep->base, &c->shape, err, errlen) != 0) {
        pitt_ctx_free(c);
        return NULL;
    }
    c->block = *rb_find_block_const(env->rules, learn_base_name(ep->base));
    uint8_t *zero = calloc(1, PITT_MAX_GENES);
    if (zero == NULL || world_copy(&c->scratch, env->world) != 0) {
        free(zero);
        snprintf(err, errlen, "out of memory");
        pitt_ctx_free(c);
        return NULL;
    }
    fill_block(&c->block, &c->shape, zero);
    free(zero);
    if (learn_nav_def(env, ep->base, &c->block.engine, &c->nav, err, errlen) != 0) {
        pitt_ctx_free(c);
        return NULL;
    }
    c->run.env = env;
    c->run.def = &c->ep;
    c->run.nav = &c->nav;
    c->run.scratch = &c->scratch;
    return c;
}

void pitt_ctx_free(pitt_ctx_t *c)
{
    if (c == NULL) {
        return;
    }
    learn_episode_end(&c->run);
    world_free(&c->scratch);
    free(c);
}

int pitt_episode(pitt_ctx_t *c, const uint8_t *genes, uint32_t seed, uint32_t index,
                 const atomic_int *stop, pitt_score_t *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    memcpy(c->block.rule_out, genes, pitt_n_genes(&c->shape));
    learn_episode_result_t res;
    int rc = learn_episode_run(&c->run, seed, index, sim_seed(seed, index), stop, &res, err,
                               errlen);
    out->reward = res.reward;
    out->successes = res.success ? 1u : 0u;
    out->collisions = res.collision ? 1u : 0u;
    out->steps = res.steps;
    return rc;
}

/* ---- the run ---------------------------------------------------------------- */

struct pitt_run {
    const learn_env_t *env;
    learn_def_t ep;
    pitt_def_t def;
    pitt_shape_t shape;
    uint32_t seed;
    lcs_rng_t rng;
    uint32_t n_genes;
    uint8_t *pop, *next;   /* population * n_genes */
    pitt_score_t *score;   /* population */
    pitt_score_t *episode; /* population * episodes: one generation's episodes */
    uint8_t *best;         /* n_genes */
    int threads;
    pitt_ctx_t **ctx;      /* [threads] */
    pitt_stats_t st;
    _Atomic uint32_t done;  /* episodes finished in this generation */
    char err[512];
};

pitt_run_t *pitt_new(const learn_env_t *env, const learn_def_t *ep, const pitt_def_t *def,
                     uint32_t seed, int threads, char *err, size_t errlen)
{
    if (def->population < 2 || def->population > PITT_MAX_POPULATION || def->episodes < 1 ||
        def->episodes > PITT_MAX_EPISODES || def->elite >= def->population ||
        def->tournament < 1 || def->p_crossover < 0 || def->p_crossover > FX_Q16_ONE ||
        def->p_mutation < 0 || def->p_mutation > FX_Q16_ONE) {
        snprintf(err, errlen, "pitt: a GA parameter is out of range");
        return NULL;
    }
    pitt_run_t *r = calloc(1, sizeof *r);
    if (r == NULL) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    r->env = env;
    r->ep = *ep;
    r->def = *def;
    r->seed = seed;
    r->threads = threads < 1 ? 1 : threads;
    if (pitt_shape_of(env, ep->base, &r->shape, err, errlen) != 0) {
        free(r);
        return NULL;
    }
    r->n_genes = pitt_n_genes(&r->shape);
    size_t n = def->population;
    r->pop = calloc(n, r->n_genes);
    r->next = calloc(n, r->n_genes);
    r->score = calloc(n, sizeof *r->score);
    r->episode = calloc(n * def->episodes, sizeof *r->episode);
    r->best = calloc(1, r->n_genes);
    r->ctx = calloc((size_t)r->threads, sizeof *r->ctx);
    if (r->pop == NULL || r->next == NULL || r->score == NULL || r->episode == NULL ||
        r->best == NULL || r->ctx == NULL) {
        snprintf(err, errlen, "out of memory");
        pitt_free(r);
        return NULL;
    }
    for (int t = 0; t < r->threads; t++) {
        r->ctx[t] = pitt_ctx_new(env, ep, err, errlen);
        if (r->ctx[t] == NULL) {
            pitt_free(r);
            return NULL;
        }
    }
    lcs_rng_seed(&r->rng, seed);
    for (size_t i = 0; i < n; i++) {
        pitt_random(&r->rng, &r->shape, r->pop + i * r->n_genes);
    }
    memcpy(r->best, r->pop, r->n_genes);
    return r;
}

void pitt_free(pitt_run_t *r)
{
    if (r == NULL) {
        return;
    }
    if (r->ctx != NULL) {
        for (int t = 0; t < r->threads; t++) {
            pitt_ctx_free(r->ctx[t]);
        }
    }
    free(r->ctx);
    free(r->pop);
    free(r->next);
    free(r->score);
    free(r->episode);
    free(r->best);
    free(r);
}

/* One generation's evaluation, shared by its threads. */
typedef struct {
    pitt_run_t *r;
    const atomic_int *stop;  /* the caller's */
    atomic_int abort;        /* an error, a stop, or the budget certainly passed */
    _Atomic uint32_t next;   /* the next work item */
    _Atomic uint64_t steps;  /* steps of the items finished */
    uint64_t room;           /* steps the budget has left (UINT64_MAX: no budget) */
    uint32_t gen_index;      /* the first start of this generation */
    int failed, stopped;
    pthread_mutex_t lock;
} gen_work_t;

typedef struct {
    gen_work_t *w;
    int t;
} worker_t;

static void *work(void *arg)
{
    worker_t *me = arg;
    gen_work_t *w = me->w;
    pitt_run_t *r = w->r;
    uint32_t E = r->def.episodes;
    uint32_t total = r->def.population * E;
    char err[512];
    for (;;) {
        if (atomic_load(&w->abort) != 0) {
            break;
        }
        if (w->stop != NULL && atomic_load_explicit(w->stop, memory_order_relaxed) != 0) {
            pthread_mutex_lock(&w->lock);
            w->stopped = 1;
            pthread_mutex_unlock(&w->lock);
            atomic_store(&w->abort, 1);
            break;
        }
        uint32_t k = atomic_fetch_add(&w->next, 1u);
        if (k >= total) {
            break;
        }
        uint32_t i = k / E, j = k % E;
        uint32_t index = w->gen_index + j;
        int rc = pitt_episode(r->ctx[me->t], r->pop + (size_t)i * r->n_genes, r->seed, index,
                              w->stop, &r->episode[k], err, sizeof err);
        if (rc != 0) {
            pthread_mutex_lock(&w->lock);
            if (rc < 0 && !w->failed) {
                w->failed = 1;
                snprintf(r->err, sizeof r->err, "%s", err);
            }
            w->stopped |= rc > 0;
            pthread_mutex_unlock(&w->lock);
            atomic_store(&w->abort, 1);
            break;
        }
        uint64_t s = atomic_fetch_add(&w->steps, r->episode[k].steps) + r->episode[k].steps;
        (void)atomic_fetch_add(&r->done, 1u);
        if (s > w->room) {
            atomic_store(&w->abort, 1); /* the generation will be dropped whatever else runs */
        }
    }
    return NULL;
}

pitt_gen_t pitt_generation(pitt_run_t *r, const pitt_budget_t *budget, const atomic_int *stop)
{
    if (budget->generations > 0 && r->st.generation >= budget->generations) {
        return PITT_GEN_BUDGET;
    }
    if (budget->max_steps > 0 && r->st.steps >= budget->max_steps) {
        return PITT_GEN_BUDGET;
    }
    uint32_t P = r->def.population, E = r->def.episodes;
    gen_work_t w;
    memset(&w, 0, sizeof w);
    w.r = r;
    w.stop = stop;
    atomic_init(&w.abort, 0);
    atomic_init(&w.next, 0u);
    atomic_init(&w.steps, 0u);
    w.room = budget->max_steps > 0 ? budget->max_steps - r->st.steps : UINT64_MAX;
    w.gen_index = r->def.fixed_starts ? 0u : r->st.generation * E;
    pthread_mutex_init(&w.lock, NULL);
    atomic_store(&r->done, 0u);
    int nt = r->threads;
    if ((uint32_t)nt > P * E) {
        nt = (int)(P * E);
    }
    worker_t wk[nt];
    pthread_t th[nt];
    int started = 0;
    for (int t = 0; t < nt; t++) {
        wk[t].w = &w;
        wk[t].t = t;
    }
    for (int t = 1; t < nt; t++) {
        if (pthread_create(&th[t], NULL, work, &wk[t]) != 0) {
            break;
        }
        started = t;
    }
    work(&wk[0]);
    for (int t = 1; t <= started; t++) {
        pthread_join(th[t], NULL);
    }
    pthread_mutex_destroy(&w.lock);
    if (w.failed) {
        return PITT_GEN_ERROR;
    }
    if (w.stopped) {
        return PITT_GEN_STOPPED;
    }
    uint64_t steps = atomic_load(&w.steps);
    if (atomic_load(&w.abort) != 0 || steps > w.room) {
        return PITT_GEN_BUDGET; /* dropped: this generation would pass the budget */
    }
    /* The scores, in a fixed order. */
    double sum = 0;
    for (uint32_t i = 0; i < P; i++) {
        pitt_score_t *s = &r->score[i];
        memset(s, 0, sizeof *s);
        for (uint32_t j = 0; j < E; j++) {
            const pitt_score_t *e = &r->episode[i * E + j];
            s->reward += e->reward;
            s->successes += e->successes;
            s->collisions += e->collisions;
            s->steps += e->steps;
        }
        sum += pitt_fitness(s, E);
    }
    uint32_t best = 0;
    for (uint32_t i = 1; i < P; i++) {
        if (pitt_better(r->ep.base, &r->score[i], &r->score[best])) {
            best = i;
        }
    }
    memcpy(r->best, r->pop + (size_t)best * r->n_genes, r->n_genes);
    r->st.generation++;
    r->st.steps += steps;
    r->st.have_best = 1;
    r->st.best = r->score[best];
    r->st.best_fitness = pitt_fitness(&r->score[best], E);
    r->st.mean_fitness = sum / P;
    pitt_breed(&r->rng, &r->shape, &r->def, r->ep.base, r->pop, r->score, r->next);
    uint8_t *t = r->pop;
    r->pop = r->next;
    r->next = t;
    return PITT_GEN_DONE;
}

const pitt_stats_t *pitt_stats(const pitt_run_t *r) { return &r->st; }
const uint8_t *pitt_best_genes(const pitt_run_t *r) { return r->best; }
const pitt_shape_t *pitt_shape(const pitt_run_t *r) { return &r->shape; }
const char *pitt_error(const pitt_run_t *r) { return r->err; }
uint8_t *pitt_population(pitt_run_t *r) { return r->pop; }
const pitt_score_t *pitt_scores(const pitt_run_t *r) { return r->score; }
uint32_t pitt_episodes_done(pitt_run_t *r) { return atomic_load(&r->done); }

int pitt_rules(const pitt_run_t *r, rb_file_t *out, char *err, size_t errlen)
{
    return pitt_rules_of(r->env, r->ep.base, &r->shape, r->best, out, err, errlen);
}
