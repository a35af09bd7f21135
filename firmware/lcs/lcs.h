/*
 * lcs.h: the genetic classifier system of the paper (section 3) that learns
 * the rules of one rule base (BG, BL or BR) of the navigation controller.
 * docs/lcs.md explains every choice made here; this header is the contract.
 *
 * A classifier is one fuzzy rule as a fixed-length binary string:
 *
 *   antecedent  the term index of every input of the rule base (Heading,
 *               then the distance groups), each in ceil(log2(n_terms))
 *               bits, input 0 in the most significant field of `cond`;
 *   message     the term index of every output (LinVel, then RotVel), the
 *               same way, output 0 most significant in `msg`;
 *   strength    Q15.16 (fx_q16_t), in [0, LCS_STRENGTH_MAX].
 *
 * The encoding is derived from the shape of an fz_engine_t (n_inputs,
 * n_outputs and n_terms of every variable), so any shape of the controller
 * (Heading + N groups -> LinVel, RotVel) works, up to LCS_MAX_ANTECEDENTS
 * antecedents.
 *
 * The population holds every antecedent (the complete precondition set),
 * per_antecedent classifiers each at the start; it is kept sorted by `cond`,
 * so the classifiers of one antecedent (its match set) are contiguous and
 * the g-th group is antecedent number g. The GA keeps every antecedent
 * covered: it never replaces the last classifier of an antecedent.
 *
 * One control step, driven by the caller (the trainer):
 *
 *   lcs_auction(s, &t)        every antecedent holds its auction; the winners'
 *                             messages become the rules of the table t, whose
 *                             t.engine the controller evaluates (its base
 *                             pointer for the base being learned is &t.engine)
 *   nav_step(&ctrl, ...)      the normal control step runs t.engine
 *   ... the world moves, the evaluator computes a reward (lcs_reward) ...
 *   lcs_reinforce(s, &ctrl.work, &fb)
 *                             the antecedents that fired in that step (their
 *                             degrees are in ctrl.work.mu) are credited in
 *                             proportion to their firing degrees: winners pay
 *                             their bids to the rest of their match sets and
 *                             share the reward; every classifier pays the life
 *                             tax; the GA runs when it is due
 *
 * Formats: strengths, bids, rewards and the bid noise are fx_q16_t (Q15.16);
 * probabilities are fx_q16_t too (p * 65536 in [0, 65536]); the investment
 * factor and the life tax are lcs_rate_t (unsigned Q2.30, below), because
 * the small rates they need (1e-4) would be a few LSB in Q15.16; firing
 * degrees are fx_q15_t (Q0.15). Totals of strengths are int64_t in the
 * Q15.16 unit.
 *
 * All state is in caller-owned structures: lcs_t and the population array
 * (and the rule tables) that the caller passes in. Nothing is global.
 */
#ifndef LCS_H
#define LCS_H

#include <stdint.h>

#include "../fixed/fx.h"
#include "../fuzzy/fz.h"
#include "../nav/nav.h"

/* The learned rule base has one rule per antecedent, so at most as many
 * antecedents as an engine has rules. */
#define LCS_MAX_ANTECEDENTS FZ_MAX_RULES
/* The most offspring one GA run creates. */
#define LCS_MAX_OFFSPRING 32u
/* The strength range: [0, 16384.0]. */
#define LCS_STRENGTH_MAX FX_Q16_INT(16384)
/* The largest bid noise (in strength units): 1024.0. */
#define LCS_SIGMA_MAX FX_Q16_INT(1024)

/* Classifier flags (transient: both are clear between steps). */
#define LCS_F_WINNER 0x01u /* won its antecedent's last auction */
#define LCS_F_NEW 0x02u    /* created by the GA run in progress */
#define LCS_F_FIRED 0x04u  /* its antecedent fired in the step whose GA runs */

/* A rate (f_bid, life_tax): unsigned Q2.30, r / 2^30, so 1.0 is
 * LCS_RATE_ONE and the step is 9.3e-10. */
typedef uint32_t lcs_rate_t;
#define LCS_RATE_ONE ((lcs_rate_t)0x40000000u)
/* num/den as a rate, rounded toward zero (compile time; num/den <= 3). */
#define LCS_RATE_RATIO(num, den) ((lcs_rate_t)(((uint64_t)(num) << 30) / (uint64_t)(den)))

/* S * r for a strength S >= 0, rounded to nearest: at most S when r <= ONE. */
static inline fx_q16_t lcs_rate_mul(fx_q16_t s, lcs_rate_t r)
{
    if (s <= 0) {
        return 0;
    }
    return (fx_q16_t)(((uint64_t)(uint32_t)s * (uint64_t)r + (1ull << 29)) >> 30);
}

/* ---- the random number generator ----------------------------------------
 * PCG32 (XSH-RR, O'Neill 2014): 64-bit LCG state, 32-bit output, period
 * 2^64, the fixed stream increment LCS_PCG_INC. The whole generator is its
 * state, so a run resumes exactly from a saved `state`. */
typedef struct {
    uint64_t state;
} lcs_rng_t;

#define LCS_PCG_MULT 6364136223846793005ull
#define LCS_PCG_INC 1442695040888963407ull

/* pcg32_srandom(seed, inc): state = 0, step, state += seed, step. */
void lcs_rng_seed(lcs_rng_t *r, uint32_t seed);
uint32_t lcs_rng_next(lcs_rng_t *r);
/* Uniform in [0, n) as (next * n) >> 32: one draw, no loop, bias below
 * n / 2^32. n == 0 gives 0. */
uint32_t lcs_rng_below(lcs_rng_t *r, uint32_t n);
/* 1 with probability p / 65536 (p in Q15.16, clamped to [0, ONE]): one draw,
 * (next >> 16) < p. */
int lcs_rng_chance(lcs_rng_t *r, fx_q16_t p);
/* An approximately standard normal deviate in Q15.16: Irwin-Hall with four
 * 16-bit uniforms (two draws), centred and scaled by sqrt(3):
 *   z = round((u1 + u2 + u3 + u4 - 131070) * 113512 / 65536),
 * u_i uniform on 0..65535, 113512 = sqrt(3) in Q15.16. Mean exactly 0 (the
 * distribution is symmetric), sigma 1.0000028, range +-3.4641 (no tails
 * beyond), excess kurtosis -0.3. */
fx_q16_t lcs_rng_gauss(lcs_rng_t *r);

/* ---- the classifiers -----------------------------------------------------*/
typedef struct {
    uint32_t cond;     /* antecedent bits */
    uint16_t msg;      /* message bits */
    uint8_t flags;     /* LCS_F_*; 0 between steps */
    uint8_t reserved;  /* 0 */
    fx_q16_t strength; /* Q15.16, [0, LCS_STRENGTH_MAX] */
} lcs_classifier_t;

/* One side of the string (antecedent or message): its fields, field 0 most
 * significant. width[f] = ceil(log2(n_terms[f])) (0 for a single term),
 * shift[f] = the widths of the fields after f. */
typedef struct {
    uint8_t n_fields;
    uint8_t n_bits;
    uint8_t n_terms[FZ_MAX_INPUTS];
    uint8_t width[FZ_MAX_INPUTS];
    uint8_t shift[FZ_MAX_INPUTS];
} lcs_code_t;

typedef enum {
    LCS_PAY_MATCH_SET = 0, /* the paper: the winner pays its bid to the rest of its match set */
    LCS_PAY_NONE = 1,      /* the bid is paid to nobody (a cost of acting) */
    LCS_PAY_BUCKET = 2,    /* bucket brigade (Goldberg's SCS, ZCS's discount): the winners
                              pay their bids to the previous step's winners, discounted */
} lcs_payment_t;

/* The most winners of one step the bucket brigade remembers (the
 * antecedents that fire at once; more than this are not paid). 16 is every
 * one for the controller's four inputs with two terms above zero each, and
 * keeps lcs_reinforce's stack (a chain is built on it) within the core's
 * 512-byte budget. */
#define LCS_MAX_CHAIN 16u

/* The bucket brigade's memory: the previous step's winners, each with its
 * firing degree (its share of what the next winners pay). A winner is
 * identified by its index and its strings; when the GA has put another
 * classifier in its place, its share is not paid. Empty at the start, after
 * lcs_end_episode and after a step that ended in a collision or halted. */
typedef struct {
    uint16_t n;
    uint16_t idx[LCS_MAX_CHAIN];
    uint32_t cond[LCS_MAX_CHAIN];
    uint16_t msg[LCS_MAX_CHAIN];
    fx_q15_t mu[LCS_MAX_CHAIN];
} lcs_chain_t;

typedef enum {
    LCS_REPLACE_NICHE = 0,  /* an offspring replaces the weakest classifier of its own antecedent */
    LCS_REPLACE_GLOBAL = 1, /* the weakest of the population whose antecedent keeps another */
} lcs_replace_t;

typedef enum {
    LCS_GA_ALL = 0,   /* the paper: parents from the whole population, the cut anywhere */
    LCS_GA_FIRED = 1, /* parents from the antecedents that fired in the step, the cut in
                         the message: every offspring lands in a niche being tried */
} lcs_ga_scope_t;

/* The parameters (Box2D style: fill with lcs_default_def, then change what
 * differs). Defaults in docs/lcs.md and lcs_init.c. */
typedef struct {
    uint16_t per_antecedent;    /* k: classifiers per antecedent at the start */
    uint16_t seed_copies;       /* with a seed rule base: how many of the k take its rule (at most k) */
    fx_q16_t initial_strength;  /* S0 of every initial classifier */
    lcs_rate_t f_bid;           /* investment factor, (0, 1] */
    fx_q16_t bid_noise;         /* sigma / f_bid: the bid noise in strength units, [0, LCS_SIGMA_MAX] */
    lcs_rate_t life_tax;        /* tau: every classifier pays tau * S per step, [0, 1) */
    lcs_payment_t payment;      /* where the winner's bid goes */
    fx_q16_t discount;          /* LCS_PAY_BUCKET: gamma, the part of a bid the previous
                                   winners get, [0, 1] (0.9); the rest is lost */
    uint32_t n_gen;             /* the GA runs every n_gen steps; 0: not periodically */
    uint16_t ga_offspring;      /* offspring per GA run, 1..LCS_MAX_OFFSPRING */
    fx_q16_t p_crossover;       /* per pair of parents */
    fx_q16_t p_mutation;        /* per term index of an offspring */
    fx_q16_t p_mutation_raised; /* the same after a collision or no progress */
    lcs_replace_t replace;      /* which classifier an offspring replaces */
    lcs_ga_scope_t ga_scope;    /* where the GA takes its parents from */
    uint8_t ga_after_collision; /* run the GA (raised) after a collision */
    uint32_t no_progress_steps; /* window: this many steps without progress run the GA (raised); 0 off */
    fx_q16_t progress_margin_m; /* progress: the goal distance fell this much below its best */
    uint32_t seed;              /* of the generator */
} lcs_def_t;

/* The run's counters: with the population and the generator, the whole
 * state of a run (what a saved run must hold to resume exactly). */
typedef struct {
    uint32_t steps;            /* lcs_reinforce calls */
    uint32_t since_ga;         /* steps since the last GA run */
    uint32_t since_progress;   /* steps since the goal distance last improved */
    fx_q16_t best_goal_dist_m; /* its best value, valid when have_best */
    uint8_t have_best;
    uint8_t auction_valid;     /* lcs_auction ran and lcs_reinforce has not yet */
    uint32_t ga_runs;
} lcs_counters_t;

/* What the last lcs_reinforce (or lcs_ga) did, in Q15.16 strength units.
 * Over one lcs_reinforce the population's total strength changes by exactly
 *   received - paid + rewards - taxes + ga_delta
 * (received == paid - lost with LCS_PAY_MATCH_SET, 0 with LCS_PAY_NONE). */
typedef struct {
    int64_t paid;           /* bids paid by winners */
    int64_t received;       /* bids received by the rest of their match sets */
    int64_t lost;           /* bid payments a receiver at LCS_STRENGTH_MAX could not take */
    int64_t rewards;        /* reward credited to winners */
    int64_t reward_clipped; /* reward not credited: a strength hit 0 or LCS_STRENGTH_MAX */
    int64_t reward_dropped; /* reward with no one to take it (nothing fired) */
    int64_t taxes;          /* life tax paid */
    int64_t ga_delta;       /* offspring strengths minus those they replaced */
    uint16_t n_fired;       /* antecedents that fired */
    uint8_t ga;             /* 0: no GA, 1: a GA run, 2: a GA run with the raised mutation */
    uint16_t ga_pairs;      /* pairs of parents of the last GA run */
    uint16_t ga_crossed;    /* of them, crossed */
    uint16_t ga_genes;      /* term indices of its offspring that could mutate */
    uint16_t ga_mutated;    /* of them, mutated */
} lcs_report_t;

/* A classifier system. Everything is readable; a host that restores a saved
 * run writes def (as lcs_init was given it), pop[0..size), rng and run, and
 * then calls lcs_check. */
typedef struct {
    lcs_def_t def;
    const fz_engine_t *shape; /* the variables: must outlive the system */
    lcs_code_t in;            /* antecedent code */
    lcs_code_t out;           /* message code */
    uint16_t n_ante;          /* antecedents: the product of the inputs' n_terms */
    uint16_t size;            /* classifiers: n_ante * per_antecedent, fixed */
    lcs_classifier_t *pop;    /* [size], caller-owned, sorted by cond */
    lcs_rng_t rng;
    lcs_counters_t run;
    lcs_report_t last;
    lcs_chain_t chain;        /* LCS_PAY_BUCKET: the previous step's winners */
} lcs_t;

/* A caller-owned rule table in the layout of fz_engine_t (rule_in
 * n_rules x n_inputs, rule_out n_rules x n_outputs), one rule per
 * antecedent in antecedent order, and an engine over it that borrows the
 * shape's variables (rule_weight NULL). */
typedef struct {
    uint8_t *rule_in;
    uint8_t *rule_out;
    uint16_t cap_rules;
    fz_engine_t engine;
} lcs_table_t;

/* The evaluator's view of one step's outcome. */
typedef struct {
    fx_q16_t reward;      /* Q15.16; ignored (0) after a collision */
    uint8_t collision;    /* the step ended in a contact */
    uint8_t have_goal;    /* goal_dist_m is valid (the no-progress detector) */
    fx_q16_t goal_dist_m; /* distance to the goal after the step */
} lcs_feedback_t;

typedef enum {
    LCS_OK = 0,
    LCS_ERR_NULL,     /* a required pointer is NULL */
    LCS_ERR_SHAPE,    /* the engine's shape is not supported (see lcs_code_shape) */
    LCS_ERR_SEED,     /* the seed rule base is invalid or of another shape */
    LCS_ERR_PARAM,    /* a parameter outside its range */
    LCS_ERR_CAPACITY, /* the population or a rule table is too small */
    LCS_ERR_SEQUENCE, /* lcs_reinforce with a firing set but no lcs_auction before it */
    LCS_ERR_STATE,    /* lcs_check: the population or counters are inconsistent */
} lcs_status_t;

lcs_def_t lcs_default_def(void);

/* The shape's antecedent count (the product of the inputs' n_terms): the
 * engine must pass fz_engine_check, have at most LCS_MAX_ANTECEDENTS
 * antecedents and at most 65536 messages. */
lcs_status_t lcs_code_shape(const fz_engine_t *shape, uint16_t *n_antecedents);

/* Set up a system over shape's variables in pop[cap] (cap >= n_ante *
 * def->per_antecedent): every antecedent gets per_antecedent classifiers
 * with strength initial_strength; seed_copies of them take the rule of
 * seed (when seed != NULL: an engine of the same shape, FZ_ANY expanded,
 * per output the most specific covering rule, the first of equals; rules
 * of weight 0 do not count), the others (and outputs no rule concludes)
 * random messages. */
lcs_status_t lcs_init(lcs_t *s, const lcs_def_t *def, const fz_engine_t *shape,
                      const fz_engine_t *seed, lcs_classifier_t *pop, uint16_t cap);

/* Check a system after its host wrote pop, rng and run (a resumed run):
 * sorted, every term index in range, every antecedent covered, strengths in
 * range, flags clear, no auction pending. LCS_OK or LCS_ERR_STATE. */
lcs_status_t lcs_check(const lcs_t *s);

/* ---- encoding ------------------------------------------------------------*/
/* Term indices <-> bits; terms[] has n_fields entries, each < n_terms. */
uint32_t lcs_cond_encode(const lcs_t *s, const uint8_t *terms);
void lcs_cond_decode(const lcs_t *s, uint32_t cond, uint8_t *terms);
uint16_t lcs_msg_encode(const lcs_t *s, const uint8_t *terms);
void lcs_msg_decode(const lcs_t *s, uint16_t msg, uint8_t *terms);
/* Antecedent bits <-> antecedent number (mixed radix, input 0 most
 * significant: the row of the rule table, the group of the population). */
uint16_t lcs_cond_index(const lcs_t *s, uint32_t cond);
uint32_t lcs_cond_of_index(const lcs_t *s, uint16_t index);
/* Whether every field of the bits names an existing term. */
int lcs_cond_valid(const lcs_t *s, uint32_t cond);
int lcs_msg_valid(const lcs_t *s, uint16_t msg);
/* The firing degree of an antecedent in a fuzzified work area: the min of
 * w->mu[i][term_i] (the engine's AND). */
fx_q15_t lcs_cond_degree(const lcs_t *s, const fz_work_t *w, uint32_t cond);
/* A crisp perception: w->mu all 0 except mu[i][term_i(cond)] = ONE, so that
 * exactly that antecedent fires, with degree ONE. */
void lcs_crisp_work(const lcs_t *s, uint32_t cond, fz_work_t *w);

/* ---- rule tables -----------------------------------------------------------*/
/* Bind a table to caller-owned arrays (rule_in cap_rules * n_inputs bytes,
 * rule_out cap_rules * n_outputs bytes), write every antecedent into
 * rule_in and the learned rules (lcs_extract) into rule_out, and set up
 * t->engine, which then passes fz_engine_check. */
lcs_status_t lcs_table_init(const lcs_t *s, lcs_table_t *t, uint8_t *rule_in, uint8_t *rule_out,
                            uint16_t cap_rules);
/* The learned rule base: for every antecedent the message of its strongest
 * classifier (the first of equals). Always complete. */
lcs_status_t lcs_extract(const lcs_t *s, lcs_table_t *t);
/* Every antecedent's auction: each classifier bids B = f_bid * S + N(0,
 * sigma) with sigma = f_bid * bid_noise; f_bid being common to all bidders,
 * the highest bid is the highest S + bid_noise * z (z = lcs_rng_gauss, one
 * per classifier in population order when bid_noise > 0), which is what is
 * compared, exactly; the first of equals wins. The winners' messages become
 * t's rules. */
lcs_status_t lcs_auction(lcs_t *s, lcs_table_t *t);

/* ---- credit --------------------------------------------------------------*/
/* Credit the step that ran the last auction's winners. w: the work area the
 * engine was evaluated in (ctrl.work after nav_step), or NULL when no rule
 * ran (the controller halted). Antecedent a fired with degree mu_a =
 * lcs_cond_degree; with M the sum of the mu_a, each firing antecedent's
 * winner pays trunc(B * mu_a / M) of its bid B = lcs_rate_mul(S, f_bid)
 * (the noiseless part of the bid, as in Goldberg's SCS) and takes
 * trunc(R * mu_a / M) of the reward R (the rounding remainder of R goes to
 * the antecedent with the largest mu_a). Then every classifier pays
 * lcs_rate_mul(S, tau), the counters advance and the GA runs when due. The
 * figures are in s->last. */
lcs_status_t lcs_reinforce(lcs_t *s, const fz_work_t *w, const lcs_feedback_t *fb);
/* With LCS_PAY_BUCKET, lcs_reinforce then differs in where the bids go:
 * the winners' payments (their sum P, computed as above) go to the winners
 * of the step before (s->chain), trunc(gamma * P) of it in proportion to
 * their firing degrees then (the rounding remainder to the first still in
 * place), the rest is lost (reported in `lost`); with no previous winners
 * (the first step of an episode) all of P is lost. The step's winners then
 * become s->chain, unless the step ended in a collision or no rule ran (the
 * end of a chain: nobody pays them). So a strength tends to
 * (r + gamma * f_bid * S_next) / f_bid: the reward of the step plus the
 * discounted worth of what followed, and a rule that leads to a collision
 * loses its worth a few steps back as well. */

/* The episode ended (the time limit, or the host's own reason): the next
 * step starts a new chain. */
void lcs_end_episode(lcs_t *s);

/* ---- the GA --------------------------------------------------------------*/
/* One GA run (raised != 0: with p_mutation_raised): ga_offspring offspring
 * from pairs of parents chosen by lcs_roulette, each pair crossed with
 * p_crossover, every term index mutated with p_mutation. Each offspring
 * replaces the weakest classifier (ties broken at random) of its own
 * antecedent (LCS_REPLACE_NICHE), or of the population among those whose
 * antecedent keeps another classifier or is the offspring's
 * (LCS_REPLACE_GLOBAL); the offspring of the run are spared while there
 * is another choice. It starts with the mean strength of its antecedent's
 * classifiers. Every antecedent keeps a classifier. Invalidates a pending
 * auction. */
lcs_status_t lcs_ga(lcs_t *s, int raised);
/* A classifier chosen with probability S_i / sum S (uniformly when every
 * strength is 0): its index. With LCS_GA_FIRED, among the classifiers
 * flagged LCS_F_FIRED when there are any (lcs_reinforce flags the match
 * sets of the step's antecedents before its GA); else among all. */
uint16_t lcs_roulette(lcs_t *s);
/* The GA's operators on whole classifiers. Crossover (with probability
 * p_crossover): one cut point, uniform among the n_inputs + n_outputs - 1
 * field boundaries of the string (LCS_GA_FIRED: among the n_outputs - 1
 * boundaries inside the message, so that the children keep their parents'
 * antecedents; no cut with one output); c1 and c2 are copies of a and b with the
 * fields after the cut swapped, strength 0 and flags 0; returns 1 when the
 * pair was crossed. Mutation: each term index of a variable with two terms
 * or more changes with probability p to one of its other n_terms - 1 terms,
 * chosen uniformly; returns the number changed. Both keep every index in
 * range. */
int lcs_crossover(lcs_t *s, const lcs_classifier_t *a, const lcs_classifier_t *b,
                  lcs_classifier_t *c1, lcs_classifier_t *c2);
uint16_t lcs_mutate(lcs_t *s, lcs_classifier_t *c, fx_q16_t p);

/* The sum of all strengths. */
int64_t lcs_total_strength(const lcs_t *s);

/* ---- the evaluator -------------------------------------------------------
 * Pure functions from one step's outcome to a reward (Q15.16, >= 0). */
typedef struct {
    fx_q16_t goal_reward;       /* BG: a step that got closer to the goal (1.0) */
    fx_q16_t min_progress_m;    /* by at least this much (0.001 m) */
    fx_q16_t wall_reward;       /* BL/BR: a step with the wall in the band, moving forward (1.0) */
    fx_q16_t wall_near_m;       /* the band: the followed side's range in [near, far] (0.7) */
    fx_q16_t wall_far_m;        /* (1.0) */
    fx_q16_t forward_min;       /* m/s: "moving forward" (0.1) */
    fx_q16_t speed_weight;      /* every base: + this * max(v, 0) per m/s (0) */
} lcs_reward_def_t;

typedef struct {
    fx_q16_t goal_dist_before_m; /* distance to the goal before the step */
    fx_q16_t goal_dist_after_m;  /* and after it */
    fx_q16_t v;                  /* the step's linear speed, m/s */
    fx_q16_t left_m;             /* the left group's range after the step (NAV_NO_ECHO: none) */
    fx_q16_t right_m;            /* the right group's */
    uint8_t collision;           /* the step ended in a contact */
} lcs_outcome_t;

lcs_reward_def_t lcs_reward_default_def(void);
/* BG: goal_reward when the goal distance fell by at least min_progress_m;
 * BL (BR): wall_reward when left_m (right_m) is in [wall_near_m, wall_far_m]
 * and v >= forward_min; plus speed_weight * max(v, 0); 0 after a collision.
 * Saturated to [0, FX_Q16_MAX]. */
fx_q16_t lcs_reward(const lcs_reward_def_t *d, nav_base_t base, const lcs_outcome_t *o);

const char *lcs_status_str(lcs_status_t s);

#endif /* LCS_H */
