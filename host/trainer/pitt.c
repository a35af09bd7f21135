/* pitt.c: a Pittsburgh-style GA over whole rule bases (pitt.h,
 * docs/pittsburgh.md): the GA, an episode runner, the generations. */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "host/simulator/sim.h"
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
    memcpy(out, env->rules, sizeof *out);
    for (int i = 0; i < out->n_blocks; i++) {
        rb_block_link(&out->block[i]);
    }
    rb_block_t *b = rb_find_block(out, learn_base_name(base));
    if (b == NULL || !pitt_valid(s, genes)) {
        snprintf(err, errlen, "%s: no function block %s, or the rules do not fit it",
                 env->rules_spec, learn_base_name(base));
        return -1;
    }
    fill_block(b, s, genes);
    return 0;
}

/* ---- episodes (learn.c's ep_begin / ep_advance / run_check, on the public
 * headers) ---------------------------------------------------------------------- */

struct pitt_ctx {
    const learn_env_t *env;
    learn_def_t ep;
    pitt_shape_t shape;
    rb_block_t block;   /* the individual's rules (rule_out rewritten per episode) */
    nav_def_t nav;      /* the selector fixed to the base, which runs block.engine */
    world_t scratch;    /* a copy of the world for learn_start_pose */
    uint32_t max_steps; /* per episode */
    double goal_x, goal_y;
    sim_t *sim;
    nav_ctrl_t ctrl;
    uint32_t coll_before;
};

static uint64_t mix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

/* The simulation seed of episode index of a run seeded seed (not the
 * classifier learner's: another salt). */
static uint64_t sim_seed(uint32_t seed, uint32_t index)
{
    uint64_t s = (((uint64_t)seed << 32) ^ (uint64_t)index) ^ (0x9177ull << 48);
    (void)mix64(&s);
    return mix64(&s);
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
    c->env = env;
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
    ctl_rules_t rules;
    if (ctl_rules_from_file(env->rules, env->rules_spec, &rules, err, errlen) != 0) {
        pitt_ctx_free(c);
        return NULL;
    }
    rules.base[ep->base] = &c->block.engine;
    const world_robot *wr = &env->world->robot[env->robot];
    if (ctl_nav_def(&wr->desc, &rules, &c->nav, err, errlen) != 0) {
        pitt_ctx_free(c);
        return NULL;
    }
    c->nav.selector = NAV_SEL_FIXED;
    c->nav.fixed_base = ep->base;
    if (ep->base != NAV_BG) {
        c->nav.goal_tolerance_m = 0; /* wall following has no goal to stop at */
    }
    c->goal_x = wr->goal_x;
    c->goal_y = wr->goal_y;
    double steps = ceil(ep->time_limit / ep->control_dt - 1e-9);
    c->max_steps = steps < 1 ? 1u : steps > 4e9 ? 4000000000u : (uint32_t)steps;
    return c;
}

void pitt_ctx_free(pitt_ctx_t *c)
{
    if (c == NULL) {
        return;
    }
    if (c->sim != NULL) {
        sim_destroy(c->sim);
    }
    world_free(&c->scratch);
    free(c);
}

static int read_sensors(pitt_ctx_t *c, nav_sensors_t *s)
{
    hal_frame f;
    const hal_robot_desc *d = sim_robot_desc(c->sim, c->env->robot);
    return sim_frame(c->sim, c->env->robot, &f) == HAL_OK && hal_frame_to_nav(&f, d, s) == HAL_OK
               ? 0
               : -1;
}

/* learn.c's nearest(): the side groups' readings count twice. */
static fx_q16_t nearest(const nav_def_t *d, const nav_sensors_t *s)
{
    fx_q16_t m = NAV_NO_ECHO;
    for (uint8_t g = 0; g < d->groups.n_groups; g++) {
        fx_q16_t v = nav_group_range(&d->groups, g, s);
        if (v != NAV_NO_ECHO && (g == d->left_group || g == d->right_group) &&
            d->groups.n_groups > 2) {
            v = fx_q16_add(v, v);
        }
        m = v < m ? v : m;
    }
    return m;
}

static double goal_dist(const pitt_ctx_t *c, fx_q16_t *bearing_deg)
{
    sim_pose p = sim_truth_pose(c->sim, c->env->robot);
    double b = (atan2(c->goal_y - p.y, c->goal_x - p.x) - p.theta) * 180.0 / M_PI;
    b = fmod(b, 360.0);
    if (b > 180.0) {
        b -= 360.0;
    } else if (b <= -180.0) {
        b += 360.0;
    }
    *bearing_deg = hal_to_q16(b);
    return hypot(c->goal_x - p.x, c->goal_y - p.y);
}

/* One control step: 0 ran (*x), 1 the controller halted (*halted), -1 error. */
static int advance(pitt_ctx_t *c, learn_outcome_t *x, nav_status_t *halted)
{
    const int robot = c->env->robot;
    const nav_def_t *nd = &c->ctrl.def;
    nav_sensors_t s0, s1;
    if (read_sensors(c, &s0) != 0) {
        return -1;
    }
    memset(x, 0, sizeof *x);
    x->near_before_m = nearest(nd, &s0);
    x->wall_before_m =
        nav_group_range(&nd->groups, c->ep.base == NAV_BR ? nd->right_group : nd->left_group, &s0);
    x->o.goal_dist_before_m = hal_to_q16(goal_dist(c, &x->bearing_before_deg));
    sim_pose p0 = sim_truth_pose(c->sim, robot);
    nav_command_t cmd;
    nav_step(&c->ctrl, &s0, &cmd);
    if (cmd.status != NAV_RUNNING) {
        *halted = cmd.status;
        return 1;
    }
    hal_cmd hc = {(double)cmd.v / 65536.0, (double)cmd.w_deg / 65536.0 * M_PI / 180.0};
    (void)sim_set_cmd(c->sim, robot, &hc);
    sim_step(c->sim, c->ep.control_dt);
    if (read_sensors(c, &s1) != 0) {
        return -1;
    }
    uint32_t coll = sim_collisions(c->sim, robot);
    x->o.collision = (uint8_t)(coll != c->coll_before || s1.bumpers != 0u);
    c->coll_before = coll;
    double d1 = goal_dist(c, &x->bearing_after_deg);
    sim_pose p1 = sim_truth_pose(c->sim, robot);
    x->travel_m = hal_to_q16(hypot(p1.x - p0.x, p1.y - p0.y));
    double v = 0, w = 0;
    sim_truth_speed(c->sim, robot, &v, &w);
    x->o.goal_dist_after_m = hal_to_q16(d1);
    x->o.v = hal_to_q16(v);
    x->o.left_m = nav_group_range(&nd->groups, nd->left_group, &s1);
    x->o.right_m = nav_group_range(&nd->groups, nd->right_group, &s1);
    x->near_after_m = nearest(nd, &s1);
    x->front_m = nd->groups.n_groups > 2 ? nav_group_range(&nd->groups, HAL_GROUP_FRONT, &s1)
                                         : NAV_NO_ECHO;
    return 0;
}

int pitt_episode(pitt_ctx_t *c, const uint8_t *genes, uint32_t seed, uint32_t index,
                 const atomic_int *stop, pitt_score_t *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    memcpy(c->block.rule_out, genes, pitt_n_genes(&c->shape));
    sim_def sd = sim_default_def();
    sd.control_dt = c->ep.control_dt;
    c->sim = sim_create(c->env->world, sim_seed(seed, index), &sd);
    if (c->sim == NULL) {
        snprintf(err, errlen, "the simulation could not be made");
        return -1;
    }
    int rc = 0;
    sim_pose p;
    learn_start_pose(c->env, &c->ep, seed, index, &c->scratch, &p.x, &p.y, &p.theta);
    if (sim_reset_robot(c->sim, c->env->robot, &p) != HAL_OK) {
        snprintf(err, errlen, "the robot could not be put at its start");
        rc = -1;
    } else if (nav_init(&c->ctrl, &c->nav) != NAV_OK) {
        snprintf(err, errlen, "the controller could not be set up");
        rc = -1;
    }
    if (rc == 0) {
        nav_set_goal(&c->ctrl, hal_to_q16(c->goal_x), hal_to_q16(c->goal_y));
        c->coll_before = sim_collisions(c->sim, c->env->robot);
    }
    for (uint32_t step = 0; rc == 0; step++) {
        if (stop != NULL && (step & 63u) == 0u &&
            atomic_load_explicit(stop, memory_order_relaxed) != 0) {
            rc = 1;
            break;
        }
        learn_outcome_t x;
        nav_status_t halted = NAV_RUNNING;
        int k = advance(c, &x, &halted);
        if (k < 0) {
            snprintf(err, errlen, "the robot's frame does not fit the controller");
            rc = -1;
            break;
        }
        out->steps++; /* the halting step counts, as in learn_step */
        if (k == 1) {
            out->successes += halted == NAV_AT_GOAL && c->ep.base == NAV_BG ? 1u : 0u;
            out->collisions += halted == NAV_BUMPED ? 1u : 0u;
            break;
        }
        if (x.o.collision) {
            out->collisions++;
            break;
        }
        out->reward += learn_reward(&c->ep, &x);
        if (step + 1u >= c->max_steps) {
            out->successes += c->ep.base != NAV_BG ? 1u : 0u;
            break;
        }
    }
    sim_destroy(c->sim);
    c->sim = NULL;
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
