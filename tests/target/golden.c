/*
 * golden.c: golden vectors for the firmware core. The same source runs
 * natively on the host (against build/host/libfgfw.a) and bare-metal on an
 * emulated Cortex-M4 (qemu-system-arm -M mps2-an386, against
 * build/arm/libfgfw-arm.a, output through semihosting); tests/target/
 * run-golden.sh diffs the two outputs, which must be bit-identical.
 *
 * A deterministic PRNG (xorshift32, here and not in the core) makes the
 * inputs. At most one PRNG call per full expression: the order in which C
 * evaluates function arguments and operands is unspecified, and gcc picks
 * different orders on x86-64 and Arm. Every vector prints one line: a tag, its index, the inputs and
 * the results in hex. Lines starting with '#' are headers; the last line
 * is "# end: N vectors, hash H" where H is FNV-1a (32 bit) of every byte
 * printed before it.
 *
 * Sections:
 *   fz1..fz5  fz_eval on engines built here: a 2-input 9-rule engine; one
 *             with shoulders, singletons, ANY/NONE and weights; one with no
 *             rules; one with gaps and a zero weight (the no-rule-fires
 *             case); one at the build capacities with random rules
 *   fxa       fx_q16_mul, _div, _add, _sub, _abs on extremes and at random
 *   q15       fx_q15_mul, _min, _max
 *   isq       fx_isqrt64
 *   hyp       fx_q16_hypot
 *   atn       fx_atan2_deg
 *   wrp       fx_wrap_deg
 *   nav       nav_step sequences on the default controller (built with
 *             -DGOLDEN_NAV=1 when firmware/nav and build/gen/default_rules.c
 *             exist; see mk/firmware.mk)
 *   lcs, lcp  the classifier system (firmware/lcs) learning on the
 *             controller's shape (81 antecedents, k = 3): per step lcs_auction,
 *             the auction's table evaluated, a reward, lcs_reinforce (with
 *             periodic and raised-mutation GA runs); one line per step (the
 *             winners, the report, hashes of the strengths and of the table)
 *             and every 250 steps an lcp line (a hash of the whole population,
 *             the generator, the counters, lcs_check, the learned base). Run 0
 *             (the defaults) and run 1 (every other option) on an engine built
 *             here, rewarded against a seeded teacher rule base through fz_eval
 *   lcn       run 2: nav_default_BG seeded with the expert, the table as
 *             the BG base of nav_step in a synthetic world, lcs_reward (with
 *             the nav section only)
 *
 * Exit codes: 0 every vector printed; 1 an engine, the controller or the
 * classifier system failed its checks or a call (printed as a "# error"
 * line); on the target a fault exits
 * through semihosting with a failure status.
 */
#include <inttypes.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/fixed/fx.h"
#include "firmware/fuzzy/fz.h"
#include "firmware/lcs/lcs.h"
#ifdef GOLDEN_NAV
#include "firmware/nav/nav.h"
#include "firmware/nav/nav_rules.h"
#endif

#define X32 "%08" PRIx32
/* 64-bit values print as two 32-bit halves: newlib's <inttypes.h> in
 * Debian 12 leaves PRIx64 undefined. */
#define X64 X32 X32
#define HI(v) ((uint32_t)((v) >> 32))
#define LO(v) ((uint32_t)(v))

/* ---- output: every byte printed goes through the hash ---------------- */

static uint32_t g_hash = 2166136261u;
static uint32_t g_vectors;
static int g_errors;

static void out(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void out(const char *fmt, ...)
{
    char buf[512];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (n < 0) {
        return;
    }
    size_t len = (size_t)n < sizeof buf ? (size_t)n : sizeof buf - 1u;
    for (size_t i = 0; i < len; i++) {
        g_hash ^= (uint8_t)buf[i];
        g_hash *= 16777619u;
    }
    fwrite(buf, 1, len, stdout);
}

static uint32_t hx(fx_q16_t v) { return (uint32_t)v; }

/* FNV-1a of a run of 16-bit values (degrees, activations). */
static uint32_t hash_q15(uint32_t h, const fx_q15_t *v, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) {
        uint16_t u = (uint16_t)v[i];
        h = (h ^ (uint32_t)(u & 0xFFu)) * 16777619u;
        h = (h ^ (uint32_t)(u >> 8)) * 16777619u;
    }
    return h;
}

/* ---- the PRNG ----------------------------------------------------------- */

static uint32_t g_rng = 1;

static void rng_seed(uint32_t s) { g_rng = s != 0u ? s : 0x9E3779B9u; }

static uint32_t rng(void)
{
    uint32_t x = g_rng;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    g_rng = x;
    return x;
}

/* Uniform in [0, n), n <= 2^32 (as a 64-bit count). */
static uint32_t rng_below(uint64_t n)
{
    return (uint32_t)(((uint64_t)rng() * n) >> 32);
}

/* Uniform in [lo, hi]. */
static int32_t rng_between(int32_t lo, int32_t hi)
{
    uint64_t span = (uint64_t)((int64_t)hi - (int64_t)lo) + 1u;
    return (int32_t)((int64_t)lo + (int64_t)rng_below(span));
}

static int32_t rng_i32(void) { return (int32_t)rng(); }

/* A value of random magnitude: small, medium and huge equally likely. */
static int32_t rng_mag(void)
{
    uint32_t shift = rng_below(32);
    int32_t v = (int32_t)(rng() >> shift);
    if (v < 0) {
        v = INT32_MAX;
    }
    return (rng() & 1u) != 0u ? -v : v;
}

static const int32_t g_special[] = {
    INT32_MIN, INT32_MIN + 1, -FX_Q16_INT(32767), -FX_Q16_INT(181), -FX_Q16_INT(1) - 1,
    -FX_Q16_INT(1), -0x8000, -1, 0, 1, 0x7FFF, 0x8000, FX_Q16_INT(1), FX_Q16_INT(1) + 1,
    FX_Q16_INT(180), FX_Q16_INT(181), 46341, 0x5A827999, FX_Q16_INT(32767), INT32_MAX - 1, INT32_MAX,
};
#define N_SPECIAL ((uint32_t)(sizeof g_special / sizeof g_special[0]))

/* ---- engines ------------------------------------------------------------ */

#define G_MAX_RULES 400

typedef struct {
    fz_term_t in_terms[FZ_MAX_INPUTS][FZ_MAX_TERMS];
    fz_term_t out_terms[FZ_MAX_OUTPUTS][FZ_MAX_TERMS];
    fz_var_t in[FZ_MAX_INPUTS];
    fz_var_t out[FZ_MAX_OUTPUTS];
    uint8_t rule_in[G_MAX_RULES * FZ_MAX_INPUTS];
    uint8_t rule_out[G_MAX_RULES * FZ_MAX_OUTPUTS];
    fx_q15_t weight[G_MAX_RULES];
    fz_engine_t e;
} g_engine_t;

static g_engine_t g_eng;
static fz_work_t g_work;

/* Milli-units in Q15.16. */
#define M(x) FX_Q16_RATIO((x), 1000)

static void g_reset(uint8_t n_in, uint8_t n_out)
{
    memset(&g_eng, 0, sizeof g_eng);
    memset(&g_work, 0, sizeof g_work);
    g_eng.e.n_inputs = n_in;
    g_eng.e.n_outputs = n_out;
    g_eng.e.inputs = g_eng.in;
    g_eng.e.outputs = g_eng.out;
    g_eng.e.rule_in = g_eng.rule_in;
    g_eng.e.rule_out = g_eng.rule_out;
    g_eng.e.rule_weight = NULL;
}

static void g_var(fz_var_t *v, fz_term_t *terms, fx_q16_t min, fx_q16_t max, fx_q16_t dflt)
{
    v->min = min;
    v->max = max;
    v->default_value = dflt;
    v->n_terms = 0;
    v->terms = terms;
}

static void g_term(fz_var_t *v, fx_q16_t a, fx_q16_t b, fx_q16_t c, fx_q16_t d, uint8_t flags)
{
    fz_term_t *t = (fz_term_t *)&v->terms[v->n_terms];
    fz_status_t s = fz_term_init(t, a, b, c, d, flags);
    if (s != FZ_OK) {
        out("# error: fz_term_init(" X32 ", " X32 ", " X32 ", " X32 ", %u): %s\n", hx(a), hx(b),
            hx(c), hx(d), (unsigned)flags, fz_status_str(s));
        g_errors++;
    }
    v->n_terms++;
}

static void g_in_var(uint8_t i, fx_q16_t min, fx_q16_t max)
{
    g_var(&g_eng.in[i], g_eng.in_terms[i], min, max, 0);
}

static void g_out_var(uint8_t o, fx_q16_t min, fx_q16_t max, fx_q16_t dflt)
{
    g_var(&g_eng.out[o], g_eng.out_terms[o], min, max, dflt);
}

static void g_rule(const uint8_t *in, const uint8_t *outs, fx_q15_t w)
{
    uint16_t r = g_eng.e.n_rules;
    memcpy(&g_eng.rule_in[(size_t)r * g_eng.e.n_inputs], in, g_eng.e.n_inputs);
    memcpy(&g_eng.rule_out[(size_t)r * g_eng.e.n_outputs], outs, g_eng.e.n_outputs);
    g_eng.weight[r] = w;
    g_eng.e.n_rules = (uint16_t)(r + 1u);
}

/* An input for variable v: inside the range, around it, on a break point
 * (and one step either side), at the extremes, or anything at all. */
static fx_q16_t g_pick(const fz_var_t *v)
{
    uint32_t k = rng_below(100);
    int64_t span = (int64_t)v->max - (int64_t)v->min;
    if (k < 55) {
        return rng_between(v->min, v->max);
    }
    if (k < 70) {
        int64_t lo = (int64_t)v->min - span / 4;
        int64_t hi = (int64_t)v->max + span / 4;
        return rng_between(fx_q16_sat(lo), fx_q16_sat(hi));
    }
    if (k < 88 && v->n_terms > 0u) {
        const fz_term_t *t = &v->terms[rng_below(v->n_terms)];
        fx_q16_t p[4] = {t->a, t->b, t->c, t->d};
        uint32_t which = rng_below(4);
        int64_t off = (int64_t)rng_below(3) - 1;
        return fx_q16_sat((int64_t)p[which] + off);
    }
    if (k < 95) {
        const fx_q16_t e[6] = {FX_Q16_MIN, FX_Q16_MAX, 0, v->min, v->max, (fx_q16_t)(v->min / 2 + v->max / 2)};
        return e[rng_below(6)];
    }
    return rng_i32();
}

static int g_check(const char *tag)
{
    fz_status_t s = fz_engine_check(&g_eng.e);
    out("# %s: %u inputs, %u outputs, %u rules%s; fz_engine_check: %s\n", tag,
        (unsigned)g_eng.e.n_inputs, (unsigned)g_eng.e.n_outputs, (unsigned)g_eng.e.n_rules,
        g_eng.e.rule_weight != NULL ? ", weighted" : "", fz_status_str(s));
    if (s != FZ_OK) {
        out("# error: %s does not pass fz_engine_check\n", tag);
        g_errors++;
        return -1;
    }
    return 0;
}

static void g_run(const char *tag, uint32_t n, uint32_t seed)
{
    if (g_check(tag) != 0) {
        return;
    }
    rng_seed(seed);
    const fz_engine_t *e = &g_eng.e;
    for (uint32_t k = 0; k < n; k++) {
        fx_q16_t in[FZ_MAX_INPUTS];
        fx_q16_t res[FZ_MAX_OUTPUTS];
        for (uint8_t i = 0; i < e->n_inputs; i++) {
            in[i] = g_pick(&e->inputs[i]);
        }
        for (uint8_t o = 0; o < FZ_MAX_OUTPUTS; o++) {
            res[o] = (fx_q16_t)0x5A5A5A5A;
        }
        uint32_t mask = fz_eval(e, &g_work, in, res);
        uint32_t hm = 2166136261u;
        uint32_t ha = 2166136261u;
        for (uint8_t i = 0; i < e->n_inputs; i++) {
            hm = hash_q15(hm, g_work.mu[i], e->inputs[i].n_terms);
        }
        for (uint8_t o = 0; o < e->n_outputs; o++) {
            ha = hash_q15(ha, g_work.act[o], e->outputs[o].n_terms);
        }
        out("%s %05" PRIu32 " in", tag, k);
        for (uint8_t i = 0; i < e->n_inputs; i++) {
            out(" " X32, hx(in[i]));
        }
        out(" -> %" PRIx32, mask);
        for (uint8_t o = 0; o < e->n_outputs; o++) {
            out(" " X32, hx(res[o]));
        }
        out(" mu " X32 " act " X32 "\n", hm, ha);
        g_vectors++;
    }
}

/* fz1: Distance x Angle -> LinVel, RotVel; 9 rules, every pair of terms. */
static void fz1(void)
{
    g_reset(2, 2);
    fz_var_t *d = &g_eng.in[0];
    fz_var_t *a = &g_eng.in[1];
    g_in_var(0, 0, FX_Q16_INT(4));
    g_term(d, 0, 0, M(500), M(1500), 0);
    g_term(d, M(500), M(1500), M(1500), M(2500), 0);
    g_term(d, M(1500), M(2500), FX_Q16_INT(4), FX_Q16_INT(4), 0);
    g_in_var(1, -FX_Q16_INT(180), FX_Q16_INT(180));
    g_term(a, -FX_Q16_INT(180), -FX_Q16_INT(180), -FX_Q16_INT(60), 0, 0);
    g_term(a, -FX_Q16_INT(60), 0, 0, FX_Q16_INT(60), 0);
    g_term(a, 0, FX_Q16_INT(60), FX_Q16_INT(180), FX_Q16_INT(180), 0);
    fz_var_t *lv = &g_eng.out[0];
    fz_var_t *rv = &g_eng.out[1];
    g_out_var(0, 0, M(500), 0);
    g_term(lv, 0, 0, 0, M(150), 0);
    g_term(lv, 0, M(150), M(150), M(300), 0);
    g_term(lv, M(200), M(400), M(500), M(500), 0);
    g_out_var(1, -FX_Q16_INT(90), FX_Q16_INT(90), 0);
    g_term(rv, -FX_Q16_INT(90), -FX_Q16_INT(60), -FX_Q16_INT(60), -FX_Q16_INT(30), 0);
    g_term(rv, -FX_Q16_INT(60), -FX_Q16_INT(30), -FX_Q16_INT(30), 0, 0);
    g_term(rv, -FX_Q16_INT(30), 0, 0, FX_Q16_INT(30), 0);
    g_term(rv, 0, FX_Q16_INT(30), FX_Q16_INT(30), FX_Q16_INT(60), 0);
    g_term(rv, FX_Q16_INT(30), FX_Q16_INT(60), FX_Q16_INT(60), FX_Q16_INT(90), 0);
    /* [distance][angle] -> (linvel, rotvel) */
    static const uint8_t table[3][3][2] = {
        {{0, 4}, {0, 0}, {0, 0}},
        {{1, 1}, {1, 2}, {1, 3}},
        {{2, 1}, {2, 2}, {2, 3}},
    };
    for (uint8_t i = 0; i < 3; i++) {
        for (uint8_t j = 0; j < 3; j++) {
            const uint8_t in[2] = {i, j};
            g_rule(in, table[i][j], FX_Q15_ONE);
        }
    }
    g_run("fz1", 1000, 0x1234567u);
}

/* fz2: shoulders, a singleton, overlapping terms, ANY and NONE, weights. */
static void fz2(void)
{
    g_reset(3, 2);
    fz_var_t *x = &g_eng.in[0];
    fz_var_t *y = &g_eng.in[1];
    fz_var_t *z = &g_eng.in[2];
    g_in_var(0, -FX_Q16_INT(10), FX_Q16_INT(10));
    g_term(x, 0, -FX_Q16_INT(6), -FX_Q16_INT(4), -FX_Q16_INT(1), FZ_OPEN_LEFT);
    g_term(x, -FX_Q16_INT(4), -M(500), M(500), FX_Q16_INT(4), 0);
    g_term(x, FX_Q16_INT(1), FX_Q16_INT(4), FX_Q16_INT(6), 0, FZ_OPEN_RIGHT);
    g_in_var(1, 0, FX_Q16_INT(100));
    g_term(y, 0, FX_Q16_INT(20), FX_Q16_INT(30), FX_Q16_INT(60), FZ_OPEN_LEFT);
    g_term(y, FX_Q16_INT(50), FX_Q16_INT(50), FX_Q16_INT(50), FX_Q16_INT(50), 0); /* singleton */
    g_term(y, FX_Q16_INT(25), FX_Q16_INT(45), FX_Q16_INT(55), FX_Q16_INT(75), 0);
    g_term(y, FX_Q16_INT(40), FX_Q16_INT(90), FX_Q16_INT(90), 0, FZ_OPEN_RIGHT);
    g_in_var(2, -FX_Q16_INT(1), FX_Q16_INT(1));
    g_term(z, 0, -M(250), -M(250), M(250), FZ_OPEN_LEFT);
    g_term(z, -M(250), M(250), M(250), 0, FZ_OPEN_RIGHT);
    fz_var_t *u = &g_eng.out[0];
    fz_var_t *v = &g_eng.out[1];
    g_out_var(0, -FX_Q16_INT(100), FX_Q16_INT(100), FX_Q16_INT(7));
    g_term(u, 0, -FX_Q16_INT(80), -FX_Q16_INT(60), -FX_Q16_INT(20), FZ_OPEN_LEFT);
    g_term(u, -FX_Q16_INT(40), 0, 0, FX_Q16_INT(40), 0);
    g_term(u, FX_Q16_INT(10), FX_Q16_INT(30), FX_Q16_INT(35), FX_Q16_INT(50), 0);
    g_term(u, FX_Q16_INT(20), FX_Q16_INT(70), FX_Q16_INT(80), 0, FZ_OPEN_RIGHT);
    g_out_var(1, 0, FX_Q16_INT(1), M(500));
    g_term(v, 0, 0, M(100), M(400), 0);
    g_term(v, M(300), M(500), M(500), M(700), 0);
    g_term(v, M(600), M(900), FX_Q16_INT(1), FX_Q16_INT(1), 0);
    g_eng.e.rule_weight = g_eng.weight;
    static const struct {
        uint8_t in[3];
        uint8_t out[2];
        fx_q15_t w;
    } rules[] = {
        {{0, FZ_ANY, FZ_ANY}, {0, FZ_NONE}, FX_Q15_ONE},
        {{2, FZ_ANY, FZ_ANY}, {3, FZ_NONE}, FX_Q15_ONE},
        {{1, 0, FZ_ANY}, {1, 0}, 16384},
        {{1, 1, FZ_ANY}, {2, 2}, FX_Q15_ONE},
        {{1, 2, 0}, {1, 1}, 24576},
        {{1, 2, 1}, {2, 1}, 8192},
        {{1, 3, FZ_ANY}, {3, 2}, 1},
        {{FZ_ANY, 0, 0}, {FZ_NONE, 0}, 32000},
        {{FZ_ANY, 3, 1}, {FZ_NONE, 2}, FX_Q15_ONE},
        {{0, 3, 1}, {2, 1}, 0},
        {{2, 0, 0}, {0, 2}, 12000},
        {{FZ_ANY, FZ_ANY, 1}, {FZ_NONE, FZ_NONE}, FX_Q15_ONE},
        {{0, 1, FZ_ANY}, {1, 1}, 20000},
        {{2, 2, 0}, {2, 0}, 5000},
        {{FZ_ANY, 2, FZ_ANY}, {1, FZ_NONE}, 30000},
        {{0, 2, 1}, {3, 0}, 100},
        {{2, 3, 0}, {0, 1}, FX_Q15_ONE},
        {{1, FZ_ANY, 1}, {2, 2}, 16000},
        {{2, 1, 1}, {1, 0}, 28000},
        {{0, 0, 0}, {3, 2}, 2},
    };
    for (size_t r = 0; r < sizeof rules / sizeof rules[0]; r++) {
        g_rule(rules[r].in, rules[r].out, rules[r].w);
    }
    g_run("fz2", 1000, 0xBADC0DEu);
}

/* fz3: no rules at all: every output takes its default. */
static void fz3(void)
{
    g_reset(2, 3);
    g_in_var(0, 0, FX_Q16_INT(10));
    g_term(&g_eng.in[0], 0, FX_Q16_INT(2), FX_Q16_INT(4), FX_Q16_INT(6), 0);
    g_in_var(1, -FX_Q16_INT(5), FX_Q16_INT(5));
    g_term(&g_eng.in[1], 0, -FX_Q16_INT(1), FX_Q16_INT(1), 0, FZ_OPEN_LEFT | FZ_OPEN_RIGHT);
    g_out_var(0, 0, FX_Q16_INT(1), M(1250));
    g_term(&g_eng.out[0], 0, M(500), M(500), FX_Q16_INT(1), 0);
    g_out_var(1, -FX_Q16_INT(1), FX_Q16_INT(1), -M(333));
    g_term(&g_eng.out[1], -FX_Q16_INT(1), 0, 0, FX_Q16_INT(1), 0);
    g_out_var(2, FX_Q16_INT(-30000), FX_Q16_INT(30000), FX_Q16_MAX);
    g_term(&g_eng.out[2], FX_Q16_INT(-30000), 0, 0, FX_Q16_INT(30000), 0);
    g_eng.e.rule_in = NULL;
    g_eng.e.rule_out = NULL;
    g_run("fz3", 1000, 0xC0FFEEu);
}

/* fz4: terms with gaps between them and a rule of weight 0: often no rule
 * fires, and the output takes its default. */
static void fz4(void)
{
    g_reset(1, 1);
    fz_var_t *x = &g_eng.in[0];
    g_in_var(0, 0, FX_Q16_INT(10));
    g_term(x, FX_Q16_INT(1), FX_Q16_INT(2), FX_Q16_INT(2), FX_Q16_INT(3), 0);
    g_term(x, FX_Q16_INT(6), FX_Q16_INT(7), FX_Q16_INT(7), FX_Q16_INT(8), 0);
    g_term(x, FX_Q16_INT(9), FX_Q16_INT(9), FX_Q16_INT(9), FX_Q16_INT(9), 0);
    fz_var_t *o = &g_eng.out[0];
    g_out_var(0, -FX_Q16_INT(5), FX_Q16_INT(5), -FX_Q16_INT(3));
    g_term(o, -FX_Q16_INT(5), -FX_Q16_INT(4), -FX_Q16_INT(2), -FX_Q16_INT(1), 0);
    g_term(o, FX_Q16_INT(1), FX_Q16_INT(2), FX_Q16_INT(4), FX_Q16_INT(5), 0);
    g_eng.e.rule_weight = g_eng.weight;
    const uint8_t r0[1] = {0}, r1[1] = {1}, r2[1] = {2}, o0[1] = {0}, o1[1] = {1};
    g_rule(r0, o0, FX_Q15_ONE);
    g_rule(r1, o1, 0);
    g_rule(r2, o1, 16384);
    g_run("fz4", 1000, 0xFACADEu);
}

/* Four sorted points in [lo, hi]. */
static void g_points(fx_q16_t lo, fx_q16_t hi, fx_q16_t p[4])
{
    for (int i = 0; i < 4; i++) {
        p[i] = rng_between(lo, hi);
    }
    for (int i = 1; i < 4; i++) {
        fx_q16_t v = p[i];
        int j = i;
        while (j > 0 && p[j - 1] > v) {
            p[j] = p[j - 1];
            j--;
        }
        p[j] = v;
    }
}

static void g_random_var(fz_var_t *v, uint8_t n_terms)
{
    fx_q16_t lo = v->min;
    fx_q16_t hi = v->max;
    for (uint8_t t = 0; t < n_terms; t++) {
        fx_q16_t p[4];
        g_points(lo, hi, p);
        uint8_t flags = 0;
        if (t == 0u && (rng() & 1u) != 0u) {
            flags = FZ_OPEN_LEFT;
        } else if (t + 1u == n_terms && (rng() & 1u) != 0u) {
            flags = FZ_OPEN_RIGHT;
        }
        g_term(v, p[0], p[1], p[2], p[3], flags);
    }
}

/* fz5: the build capacities (8 inputs, 4 outputs, 16 terms), random
 * terms and 400 random rules over outputs of very different spans. */
static void fz5(void)
{
    rng_seed(0x5EED5u);
    g_reset(FZ_MAX_INPUTS, FZ_MAX_OUTPUTS);
    for (uint8_t i = 0; i < FZ_MAX_INPUTS; i++) {
        fx_q16_t lo = rng_between(-FX_Q16_INT(100), FX_Q16_INT(50));
        fx_q16_t hi = lo + rng_between(FX_Q16_INT(1), FX_Q16_INT(200));
        g_in_var(i, lo, hi);
        g_random_var(&g_eng.in[i], (uint8_t)(2u + rng_below(FZ_MAX_TERMS - 1u)));
    }
    g_out_var(0, FX_Q16_INT(-32000), FX_Q16_INT(32000), 0);
    g_random_var(&g_eng.out[0], FZ_MAX_TERMS);
    g_out_var(1, 0, M(1), 1); /* 65 steps of 2^-16 */
    g_random_var(&g_eng.out[1], 5);
    g_out_var(2, -FX_Q16_INT(1), FX_Q16_INT(1), -1);
    g_random_var(&g_eng.out[2], 9);
    g_out_var(3, FX_Q16_INT(100), FX_Q16_INT(200), FX_Q16_INT(150));
    g_random_var(&g_eng.out[3], 12);
    g_eng.e.rule_weight = g_eng.weight;
    for (uint32_t r = 0; r < G_MAX_RULES; r++) {
        uint8_t in[FZ_MAX_INPUTS];
        uint8_t o[FZ_MAX_OUTPUTS];
        for (uint8_t i = 0; i < FZ_MAX_INPUTS; i++) {
            in[i] = rng_below(100) < 40 ? FZ_ANY : (uint8_t)rng_below(g_eng.in[i].n_terms);
        }
        for (uint8_t k = 0; k < FZ_MAX_OUTPUTS; k++) {
            o[k] = rng_below(100) < 15 ? FZ_NONE : (uint8_t)rng_below(g_eng.out[k].n_terms);
        }
        fx_q15_t w = rng_below(4) == 0u ? FX_Q15_ONE : (fx_q15_t)rng_below((uint32_t)FX_Q15_ONE + 1u);
        g_rule(in, o, w);
    }
    g_run("fz5", 1500, 0xA5A5A5u);
}

/* ---- fixed point -------------------------------------------------------- */

static int32_t g_operand(void)
{
    uint32_t k = rng_below(10);
    if (k < 3) {
        return g_special[rng_below(N_SPECIAL)];
    }
    if (k < 5) {
        return rng_i32();
    }
    return rng_mag();
}

static void fx_arith(void)
{
    out("# fxa: a b -> mul div add sub abs(a)\n");
    uint32_t k = 0;
    for (uint32_t i = 0; i < N_SPECIAL; i++) {
        for (uint32_t j = 0; j < N_SPECIAL; j++, k++) {
            fx_q16_t a = g_special[i];
            fx_q16_t b = g_special[j];
            out("fxa %05" PRIu32 " " X32 " " X32 " -> " X32 " " X32 " " X32 " " X32 " " X32 "\n", k,
                hx(a), hx(b), hx(fx_q16_mul(a, b)), hx(fx_q16_div(a, b)), hx(fx_q16_add(a, b)),
                hx(fx_q16_sub(a, b)), hx(fx_q16_abs(a)));
            g_vectors++;
        }
    }
    rng_seed(0xF1EDu);
    for (uint32_t n = 0; n < 1200; n++, k++) {
        fx_q16_t a = g_operand();
        fx_q16_t b = g_operand();
        out("fxa %05" PRIu32 " " X32 " " X32 " -> " X32 " " X32 " " X32 " " X32 " " X32 "\n", k,
            hx(a), hx(b), hx(fx_q16_mul(a, b)), hx(fx_q16_div(a, b)), hx(fx_q16_add(a, b)),
            hx(fx_q16_sub(a, b)), hx(fx_q16_abs(a)));
        g_vectors++;
    }
}

static void fx_q15(void)
{
    out("# q15: a b -> mul min max\n");
    rng_seed(0x15151515u);
    static const fx_q15_t sp[] = {0, 1, 2, 16383, 16384, 16385, 32766, FX_Q15_ONE};
    uint32_t k = 0;
    for (uint32_t i = 0; i < 8; i++) {
        for (uint32_t j = 0; j < 8; j++, k++) {
            out("q15 %05" PRIu32 " %04x %04x -> %04x %04x %04x\n", k, (unsigned)sp[i], (unsigned)sp[j],
                (unsigned)fx_q15_mul(sp[i], sp[j]), (unsigned)fx_q15_min(sp[i], sp[j]),
                (unsigned)fx_q15_max(sp[i], sp[j]));
            g_vectors++;
        }
    }
    for (uint32_t n = 0; n < 1000; n++, k++) {
        fx_q15_t a = (fx_q15_t)rng_below((uint32_t)FX_Q15_ONE + 1u);
        fx_q15_t b = (fx_q15_t)rng_below((uint32_t)FX_Q15_ONE + 1u);
        out("q15 %05" PRIu32 " %04x %04x -> %04x %04x %04x\n", k, (unsigned)a, (unsigned)b,
            (unsigned)fx_q15_mul(a, b), (unsigned)fx_q15_min(a, b), (unsigned)fx_q15_max(a, b));
        g_vectors++;
    }
}

static void fx_sqrt(void)
{
    out("# isq: v -> floor(sqrt(v))\n");
    rng_seed(0x5051u);
    uint32_t k = 0;
    static const uint64_t sp[] = {
        0, 1, 2, 3, 4, 5, 15, 16, 17, 0xFFFFFFFFull, 0x100000000ull, 0xFFFFFFFE00000001ull,
        0xFFFFFFFE00000000ull, 0xFFFFFFFFFFFFFFFFull, 0x8000000000000000ull, 0x7FFFFFFFFFFFFFFFull,
    };
    for (uint32_t i = 0; i < sizeof sp / sizeof sp[0]; i++, k++) {
        out("isq %05" PRIu32 " " X64 " -> " X32 "\n", k, HI(sp[i]), LO(sp[i]), fx_isqrt64(sp[i]));
        g_vectors++;
    }
    for (uint32_t n = 0; n < 1200; n++, k++) {
        uint64_t v;
        uint32_t kind = rng_below(3);
        if (kind == 0u) {
            uint64_t r = rng();
            v = r * r + (uint64_t)rng_below(3) - 1u; /* around a perfect square */
        } else {
            uint64_t hi = rng();
            uint64_t lo = rng();
            v = (hi << 32 | lo) >> rng_below(64);
        }
        out("isq %05" PRIu32 " " X64 " -> " X32 "\n", k, HI(v), LO(v), fx_isqrt64(v));
        g_vectors++;
    }
}

static void fx_hypot(void)
{
    out("# hyp: x y -> hypot\n");
    rng_seed(0x4879u);
    uint32_t k = 0;
    for (uint32_t i = 0; i < N_SPECIAL; i += 2) {
        for (uint32_t j = 0; j < N_SPECIAL; j += 2, k++) {
            out("hyp %05" PRIu32 " " X32 " " X32 " -> " X32 "\n", k, hx(g_special[i]),
                hx(g_special[j]), hx(fx_q16_hypot(g_special[i], g_special[j])));
            g_vectors++;
        }
    }
    for (uint32_t n = 0; n < 1000; n++, k++) {
        fx_q16_t x = g_operand();
        fx_q16_t y = rng_below(4) == 0u ? g_operand() : rng_between(-FX_Q16_INT(20), FX_Q16_INT(20));
        out("hyp %05" PRIu32 " " X32 " " X32 " -> " X32 "\n", k, hx(x), hx(y), hx(fx_q16_hypot(x, y)));
        g_vectors++;
    }
}

static void fx_atan(void)
{
    out("# atn: y x -> atan2 (degrees)\n");
    rng_seed(0xA7A2u);
    uint32_t k = 0;
    for (uint32_t i = 0; i < N_SPECIAL; i++) {
        for (uint32_t j = 0; j < N_SPECIAL; j += 3, k++) {
            out("atn %05" PRIu32 " " X32 " " X32 " -> " X32 "\n", k, hx(g_special[i]),
                hx(g_special[j]), hx(fx_atan2_deg(g_special[i], g_special[j])));
            g_vectors++;
        }
    }
    for (uint32_t n = 0; n < 1200; n++, k++) {
        fx_q16_t y;
        fx_q16_t x;
        uint32_t kind = rng_below(4);
        if (kind == 0u) {
            y = g_operand();
            x = g_operand();
        } else if (kind == 1u) { /* on the diagonals and axes */
            x = rng_mag();
            y = (rng() & 1u) != 0u ? x : -x;
            if ((rng() & 3u) == 0u) {
                y = 0;
            }
        } else { /* robot-sized vectors, metres */
            y = rng_between(-FX_Q16_INT(50), FX_Q16_INT(50));
            x = rng_between(-FX_Q16_INT(50), FX_Q16_INT(50));
        }
        out("atn %05" PRIu32 " " X32 " " X32 " -> " X32 "\n", k, hx(y), hx(x), hx(fx_atan2_deg(y, x)));
        g_vectors++;
    }
}

static void fx_wrap(void)
{
    out("# wrp: deg -> wrapped into (-180, 180]\n");
    rng_seed(0x3600u);
    uint32_t k = 0;
    for (uint32_t i = 0; i < N_SPECIAL; i++, k++) {
        out("wrp %05" PRIu32 " " X32 " -> " X32 "\n", k, hx(g_special[i]), hx(fx_wrap_deg(g_special[i])));
        g_vectors++;
    }
    for (uint32_t n = 0; n < 600; n++, k++) {
        fx_q16_t d;
        if ((n & 1u) != 0u) {
            d = rng_i32();
        } else {
            d = FX_Q16_INT(180) * rng_between(-12, 12);
            d += rng_between(-2, 2);
        }
        out("wrp %05" PRIu32 " " X32 " -> " X32 "\n", k, hx(d), hx(fx_wrap_deg(d)));
        g_vectors++;
    }
}

/* ---- the navigation controller ------------------------------------------ */

#ifdef GOLDEN_NAV

/* cos and sin of k * 22.5 degrees, Q15.16, k = 0..15. */
static const fx_q16_t g_cos16[16] = {
    65536, 60547, 46341, 25080, 0, -25080, -46341, -60547,
    -65536, -60547, -46341, -25080, 0, 25080, 46341, 60547,
};

static nav_ctrl_t g_ctrl;

#define G_SONARS 16
#define G_IRS 8

static void nav_seq(uint32_t seq, uint32_t steps)
{
    nav_def_t d;
    nav_default_def(&d);
    d.base[NAV_BG] = &nav_default_BG;
    d.base[NAV_BL] = &nav_default_BL;
    d.base[NAV_BR] = &nav_default_BR;
    d.groups.n_groups = 3;
    d.groups.sonar_mask[0] = 0x000Fu; /* left: sonars 0..3 */
    d.groups.sonar_mask[1] = 0x0FF0u; /* front: 4..11 */
    d.groups.sonar_mask[2] = 0xF000u; /* right: 12..15 */
    d.groups.ir_mask[0] = 0x03u;
    d.groups.ir_mask[1] = 0x3Cu;
    d.groups.ir_mask[2] = 0xC0u;
    d.left_group = 0;
    d.right_group = 2;
    d.selector = (nav_selector_t)(seq % 3u);
    d.fixed_base = (nav_base_t)((seq / 3u) % 3u);
    d.adapt_range = (uint8_t)(seq % 4u != 3u);
    if ((seq & 1u) != 0u) { /* the clearance guard on the front sonars 4..11 and IR 2..5 */
        static const int8_t gc[8] = {103, 115, 123, 127, 127, 123, 115, 103};
        static const int8_t gs[8] = {-73, -54, -32, -11, 11, 32, 54, 73};
        d.guard.n_beams = 8; /* of NAV_GUARD_MAX_BEAMS */
        for (uint32_t k = 0; k < 8u; k++) {
            d.guard.beam[k].sensor = (uint8_t)(k < 6u ? 4u + k : (NAV_GUARD_IR | (k - 4u)));
            d.guard.beam[k].x_cm = (int8_t)(gc[k] / 6);
            d.guard.beam[k].y_cm = (int8_t)(gs[k] / 6);
            d.guard.beam[k].cos_q7 = gc[k];
            d.guard.beam[k].sin_q7 = gs[k];
            d.guard.beam[k].range_dm = k < 6u ? 50u : 8u;
        }
        static const uint8_t body[NAV_GUARD_SECTORS] = {20, 23, 21, 28, 28, 28, 21, 23};
        for (uint32_t k = 0; k < NAV_GUARD_SECTORS; k++) {
            d.guard.body_cm[k] = body[k]; /* a Pioneer's outline: the turn guard on */
        }
        d.guard.enabled = (uint8_t)(seq != 7u); /* 7: configured, but off */
    }
    memset(&g_ctrl, 0, sizeof g_ctrl);
    nav_status_code_t st = nav_init(&g_ctrl, &d);
    out("# nav sequence %" PRIu32 ": selector %d, fixed base %d, adapt %u: nav_init: %s\n", seq,
        (int)d.selector, (int)d.fixed_base, (unsigned)d.adapt_range, nav_status_code_str(st));
    if (st != NAV_OK) {
        out("# error: nav_init failed on the default controller\n");
        g_errors++;
        return;
    }
    rng_seed(0x4E415600u + seq);
    fx_q16_t gx = rng_between(-FX_Q16_INT(8), FX_Q16_INT(8));
    fx_q16_t gy = rng_between(-FX_Q16_INT(8), FX_Q16_INT(8));
    nav_set_goal(&g_ctrl, gx, gy);

    static nav_sensors_t s;
    memset(&s, 0, sizeof s);
    s.n_sonar = G_SONARS;
    s.n_ir = G_IRS;
    s.x = rng_between(-FX_Q16_INT(2), FX_Q16_INT(2));
    s.y = rng_between(-FX_Q16_INT(2), FX_Q16_INT(2));
    s.theta_deg = rng_between(-FX_Q16_INT(180), FX_Q16_INT(180));
    s.t_ms = seq == 5u ? 0xFFFFF000u : rng();
    if (seq == 10u) { /* start next to the goal: NAV_AT_GOAL until it moves */
        nav_set_goal(&g_ctrl, fx_q16_add(s.x, M(100)), s.y);
    }
    int corridor = seq % 4u == 1u;
    for (uint32_t i = 0; i < G_SONARS; i++) {
        s.sonar[i] = rng_between(M(200), FX_Q16_INT(4));
    }
    for (uint32_t i = 0; i < G_IRS; i++) {
        s.ir[i] = NAV_NO_ECHO;
    }

    for (uint32_t k = 0; k < steps; k++) {
        /* The time step: mostly 100 ms, some jitter, rare gaps and repeats. */
        uint32_t r = rng_below(100);
        uint32_t dt = r < 2 ? 1500u : (r < 3 ? 0u : 100u + rng_below(50));
        s.t_ms += dt;
        /* Sonars wander; some lose their echo; IR sees only what is close. */
        for (uint32_t i = 0; i < G_SONARS; i++) {
            if (rng_below(100) < 3) {
                s.sonar[i] = NAV_NO_ECHO;
                continue;
            }
            fx_q16_t base = s.sonar[i] == NAV_NO_ECHO ? FX_Q16_INT(2) : s.sonar[i];
            fx_q16_t v = fx_q16_add(base, rng_between(-M(150), M(150)));
            fx_q16_t hi = (corridor && (i < 4u || i >= 12u)) ? M(1200) : FX_Q16_INT(5);
            s.sonar[i] = fx_q16_clamp(v, M(50), hi);
        }
        for (uint32_t i = 0; i < G_IRS; i++) {
            s.ir[i] = rng_below(100) < 20 ? rng_between(M(20), M(600)) : NAV_NO_ECHO;
        }
        s.bumpers = rng_below(100) == 0u ? (1u << rng_below(5)) : 0u;
        if (k == steps / 2u) {
            fx_q16_t nx = rng_between(-FX_Q16_INT(8), FX_Q16_INT(8));
            fx_q16_t ny = rng_between(-FX_Q16_INT(8), FX_Q16_INT(8));
            nav_set_goal(&g_ctrl, nx, ny);
        }
        if (k == (3u * steps) / 4u && (seq & 1u) != 0u) {
            nav_reset(&g_ctrl);
        }

        nav_command_t cmd;
        memset(&cmd, 0, sizeof cmd);
        nav_step(&g_ctrl, &s, &cmd);

        uint32_t hin = 2166136261u;
        for (uint32_t i = 0; i < 1u + d.groups.n_groups; i++) {
            uint32_t u = (uint32_t)g_ctrl.in[i];
            for (int b = 0; b < 4; b++) {
                hin = (hin ^ ((u >> (8 * b)) & 0xFFu)) * 16777619u;
            }
        }
        out("nav %05" PRIu32 " seq %" PRIu32 " t " X32 " pose " X32 " " X32 " " X32 " -> v " X32
            " w " X32 " l " X32 " r " X32 " base %d st %d dist " X32 " brg " X32 " in " X32
            " guard %d lim " X32 " mem %u esc %u turn %u search %u\n",
            seq * 1000u + k, seq, s.t_ms, hx(s.x), hx(s.y), hx(s.theta_deg), hx(cmd.v), hx(cmd.w_deg),
            hx(cmd.left), hx(cmd.right), (int)cmd.base, (int)cmd.status, hx(cmd.goal_dist),
            hx(cmd.goal_bearing_deg), hin, (int)cmd.guard, hx(cmd.v_limit),
            (unsigned)g_ctrl.guard_mem.n, (unsigned)cmd.escaping, (unsigned)cmd.turn_held,
            (unsigned)cmd.searching);
        g_vectors++;

        /* Move the robot by the command: theta += w dt, (x, y) += v dt along
         * the nearest of 16 headings. */
        fx_q16_t dts = FX_Q16_RATIO(dt, 1000);
        s.theta_deg = fx_wrap_deg(fx_q16_add(s.theta_deg, fx_q16_mul(cmd.w_deg, dts)));
        int32_t sector = (int32_t)((fx_q16_add(s.theta_deg, FX_Q16_RATIO(45, 4)) / FX_Q16_RATIO(45, 2)));
        uint32_t dir = (uint32_t)(sector + 16) & 15u;
        fx_q16_t step = fx_q16_mul(cmd.v, dts);
        s.x = fx_q16_add(s.x, fx_q16_mul(step, g_cos16[dir]));
        s.y = fx_q16_add(s.y, fx_q16_mul(step, g_cos16[(dir + 12u) & 15u]));
    }
}

static void nav_section(void)
{
    for (uint32_t seq = 0; seq < 12; seq++) {
        nav_seq(seq, 100);
    }
}
#endif /* GOLDEN_NAV */

/* ---- the classifier system ---------------------------------------------- */

/* The expert shape: Heading and three distance groups of 3 terms each (81
 * antecedents), LinVel 3 and RotVel 5 terms; k = 3 classifiers per
 * antecedent. The population and the rule tables are the runner's static
 * arrays, the same in both builds. */
#define G_LCS_K 3u
#define G_LCS_ANTE 81u
#define G_LCS_POP (G_LCS_ANTE * G_LCS_K)
#define G_LCS_EVERY 250u /* a full-population line every this many steps */

static lcs_t g_lcs;
static lcs_classifier_t g_pop[G_LCS_POP];
static uint8_t g_rin[G_LCS_ANTE * FZ_MAX_INPUTS];
static uint8_t g_rout[G_LCS_ANTE * FZ_MAX_OUTPUTS];
static lcs_table_t g_tab;
static uint8_t g_lin[G_LCS_ANTE * FZ_MAX_INPUTS];
static uint8_t g_lout[G_LCS_ANTE * FZ_MAX_OUTPUTS];
static lcs_table_t g_learned;
static fz_work_t g_twork; /* the teacher's work area */

static uint32_t fnv_u32(uint32_t h, uint32_t v)
{
    for (int b = 0; b < 4; b++) {
        h = (h ^ ((v >> (8 * b)) & 0xFFu)) * 16777619u;
    }
    return h;
}

static uint32_t fnv_bytes(uint32_t h, const uint8_t *p, uint32_t n)
{
    for (uint32_t i = 0; i < n; i++) {
        h = (h ^ p[i]) * 16777619u;
    }
    return h;
}

static uint32_t fnv_i64(uint32_t h, int64_t v)
{
    return fnv_u32(fnv_u32(h, LO((uint64_t)v)), HI((uint64_t)v));
}

static int gl_ok(const char *what, lcs_status_t st)
{
    if (st != LCS_OK) {
        out("# error: %s: %s\n", what, lcs_status_str(st));
        g_errors++;
        return 0;
    }
    return 1;
}

/* The strengths, field by field (not the struct's bytes: padding). */
static uint32_t gl_strength_hash(const lcs_t *s)
{
    uint32_t h = 2166136261u;
    for (uint16_t i = 0; i < s->size; i++) {
        h = fnv_u32(h, (uint32_t)s->pop[i].strength);
    }
    return h;
}

static uint32_t gl_table_hash(const lcs_t *s, const lcs_table_t *t)
{
    uint32_t h = 2166136261u;
    h = fnv_bytes(h, t->rule_in, (uint32_t)s->n_ante * s->shape->n_inputs);
    return fnv_bytes(h, t->rule_out, (uint32_t)s->n_ante * s->shape->n_outputs);
}

static uint32_t gl_report_hash(const lcs_report_t *r)
{
    uint32_t h = 2166136261u;
    h = fnv_i64(h, r->paid);
    h = fnv_i64(h, r->received);
    h = fnv_i64(h, r->lost);
    h = fnv_i64(h, r->rewards);
    h = fnv_i64(h, r->reward_clipped);
    h = fnv_i64(h, r->reward_dropped);
    h = fnv_i64(h, r->taxes);
    h = fnv_i64(h, r->ga_delta);
    h = fnv_u32(h, r->n_fired);
    h = fnv_u32(h, r->ga);
    h = fnv_u32(h, r->ga_pairs);
    h = fnv_u32(h, r->ga_crossed);
    h = fnv_u32(h, r->ga_genes);
    return fnv_u32(h, r->ga_mutated);
}

/* After lcs_auction: each antecedent's winner as its offset in the match
 * set (0-9, a-z, '*' beyond), and a hash of the winners' population
 * indices. The string has n_ante characters. */
static uint32_t gl_winners(const lcs_t *s, char *w)
{
    uint32_t h = 2166136261u;
    uint16_t g = 0;
    uint16_t start = 0;
    for (uint16_t i = 0; i < s->size; i++) {
        if (i == 0u || s->pop[i].cond != s->pop[i - 1u].cond) {
            start = i;
        }
        if ((s->pop[i].flags & LCS_F_WINNER) != 0u && g < s->n_ante) {
            uint16_t off = (uint16_t)(i - start);
            w[g++] = off < 10u ? (char)('0' + off) : (off < 36u ? (char)('a' + (off - 10u)) : '*');
            h = fnv_u32(h, i);
        }
    }
    if (g != s->n_ante) {
        out("# error: lcs: %u winners for %u antecedents\n", (unsigned)g, (unsigned)s->n_ante);
        g_errors++;
    }
    w[g] = '\0';
    return h;
}

/* Every 250 steps and at the end: the whole state of the run (every
 * classifier, the generator, the counters), lcs_check, and the learned rule
 * base (lcs_extract) and how many of its rules agree with ref_out (the
 * teacher's, or the expert's). */
static void gl_state_line(uint32_t run, uint32_t k, const uint8_t *ref_out)
{
    const lcs_t *s = &g_lcs;
    uint32_t h = 2166136261u;
    for (uint16_t i = 0; i < s->size; i++) {
        const lcs_classifier_t *c = &s->pop[i];
        h = fnv_u32(h, c->cond);
        h = fnv_u32(h, (uint32_t)c->msg | (uint32_t)c->flags << 16 | (uint32_t)c->reserved << 24);
        h = fnv_u32(h, (uint32_t)c->strength);
    }
    const lcs_counters_t *r = &s->run;
    uint32_t hc = 2166136261u;
    hc = fnv_u32(hc, r->steps);
    hc = fnv_u32(hc, r->since_ga);
    hc = fnv_u32(hc, r->since_progress);
    hc = fnv_u32(hc, (uint32_t)r->best_goal_dist_m);
    hc = fnv_u32(hc, (uint32_t)r->have_best | (uint32_t)r->auction_valid << 8);
    hc = fnv_u32(hc, r->ga_runs);
    lcs_status_t chk = lcs_check(s);
    uint32_t hl = 0;
    uint32_t right = 0;
    if (gl_ok("lcs_extract", lcs_extract(s, &g_learned))) {
        hl = gl_table_hash(s, &g_learned);
        if (ref_out != NULL) {
            uint8_t n_out = s->shape->n_outputs;
            for (uint32_t a = 0; a < s->n_ante; a++) {
                right += memcmp(&g_learned.rule_out[a * n_out], &ref_out[a * n_out], n_out) == 0;
            }
        }
    }
    int64_t total = lcs_total_strength(s);
    out("lcp %05" PRIu32 " run %" PRIu32 " steps %" PRIu32 " ga_runs %" PRIu32 " pop " X32 " rng " X64
        " run " X32 " total " X64 " check %d learned " X32 " right %" PRIu32 "\n",
        run * 10000u + k, run, r->steps, r->ga_runs, h, HI(s->rng.state), LO(s->rng.state), hc,
        HI((uint64_t)total), LO((uint64_t)total), (int)chk, hl, right);
    g_vectors++;
    if (chk != LCS_OK) {
        out("# error: lcs_check: %s\n", lcs_status_str(chk));
        g_errors++;
    }
}

/* One step's line: the winners, the step's inputs and outputs, the reward,
 * what lcs_reinforce did, and hashes of the strengths and of the table the
 * auction wrote. */
static void gl_step_line(const char *tag, uint32_t run, uint32_t k, const char *w, uint32_t hw,
                         uint32_t ht, const char *io, fx_q16_t reward, const lcs_feedback_t *fb)
{
    const lcs_t *s = &g_lcs;
    const lcs_report_t *r = &s->last;
    int64_t total = lcs_total_strength(s);
    out("%s %05" PRIu32 " w %s " X32 " %s r " X32 " c%u fired %u ga %u %u/%u %u/%u S " X32 " T " X32
        " tot " X64 " rep " X32 "\n",
        tag, run * 10000u + k, w, hw, io, hx(reward), (unsigned)fb->collision, (unsigned)r->n_fired,
        (unsigned)r->ga, (unsigned)r->ga_crossed, (unsigned)r->ga_pairs, (unsigned)r->ga_mutated,
        (unsigned)r->ga_genes, gl_strength_hash(s), ht, HI((uint64_t)total), LO((uint64_t)total),
        gl_report_hash(r));
    g_vectors++;
}

/* The hand-built engine of the controller's shape (the expert's
 * partitions) in g_eng, with a teacher rule base over it: one rule per
 * antecedent, in antecedent order, its message drawn from a seeded PRNG.
 * The teacher is the reward's "right answer". */
static int gl_make_shape(uint32_t seed)
{
    g_reset(4, 2);
    fz_var_t *h = &g_eng.in[0];
    g_in_var(0, -FX_Q16_INT(180), FX_Q16_INT(180));
    g_term(h, 0, -FX_Q16_INT(60), -FX_Q16_INT(60), 0, FZ_OPEN_LEFT);
    g_term(h, -FX_Q16_INT(60), 0, 0, FX_Q16_INT(60), 0);
    g_term(h, 0, FX_Q16_INT(60), FX_Q16_INT(60), 0, FZ_OPEN_RIGHT);
    for (uint8_t i = 1; i < 4; i++) {
        fz_var_t *d = &g_eng.in[i];
        g_in_var(i, 0, FX_Q16_INT(3));
        g_term(d, 0, 0, M(300), M(700), FZ_OPEN_LEFT);
        g_term(d, M(300), M(700), M(1000), M(1500), 0);
        g_term(d, M(1000), M(1500), M(1500), 0, FZ_OPEN_RIGHT);
    }
    fz_var_t *lv = &g_eng.out[0];
    g_out_var(0, 0, M(500), 0);
    g_term(lv, 0, 0, 0, M(150), 0);
    g_term(lv, 0, M(150), M(150), M(300), 0);
    g_term(lv, M(200), M(400), M(500), M(500), 0);
    fz_var_t *rv = &g_eng.out[1];
    g_out_var(1, -FX_Q16_INT(90), FX_Q16_INT(90), 0);
    for (int32_t c = -60; c <= 60; c += 30) {
        g_term(rv, FX_Q16_INT(c - 30), FX_Q16_INT(c), FX_Q16_INT(c), FX_Q16_INT(c + 30), 0);
    }
    rng_seed(seed);
    for (uint32_t a = 0; a < G_LCS_ANTE; a++) {
        const uint8_t in[4] = {(uint8_t)(a / 27u), (uint8_t)(a / 9u % 3u), (uint8_t)(a / 3u % 3u),
                               (uint8_t)(a % 3u)};
        uint8_t o[2];
        o[0] = (uint8_t)rng_below(3);
        o[1] = (uint8_t)rng_below(5);
        g_rule(in, o, FX_Q15_ONE);
    }
    return g_check("lcs shape");
}

/* A random walk of v within [lo, hi], by at most step either way. */
static fx_q16_t gl_walk(fx_q16_t v, fx_q16_t step, fx_q16_t lo, fx_q16_t hi)
{
    fx_q16_t d = rng_between(-step, step);
    return fx_q16_clamp(fx_q16_add(v, d), lo, hi);
}

/* |a - b| as a fraction of span, in Q15.16 ([0, 1] for a, b in the span). */
static fx_q16_t gl_err(fx_q16_t a, fx_q16_t b, fx_q16_t span)
{
    int64_t d = (int64_t)a - (int64_t)b;
    if (d < 0) {
        d = -d;
    }
    return fx_q16_sat(d * 65536 / (int64_t)span);
}

/* A learning run on the hand-built shape (gl_make_shape), the rules
 * evaluated with fz_eval on the auction's table: the perception walks
 * through the input space (sometimes jumping, sometimes out of range);
 * 5% of the steps are crisp (lcs_crisp_work, reward 1 when the antecedent's
 * winner says what the teacher says), 4% halted (no rule ran); the others
 * are fuzzy, rewarded 1 - (the normalised distances of the outputs from the
 * teacher's), which may be negative. A collision 1 step in 200 (the raised
 * GA); a synthetic goal distance that falls with the reward (the
 * no-progress trigger). */
static void gl_fz_run(uint32_t run, const lcs_def_t *d, const fz_engine_t *seed, uint32_t steps,
                      uint32_t xseed)
{
    const fz_engine_t *e = &g_eng.e;
    lcs_status_t st = lcs_init(&g_lcs, d, e, seed, g_pop, (uint16_t)G_LCS_POP);
    out("# lcs run %" PRIu32 ": %u antecedents x %u, %u classifiers, f_bid %08" PRIx32 " tax %08" PRIx32
        " noise " X32 " pay %d replace %d n_gen %" PRIu32 " offspring %u pc " X32 " pm " X32 " pm+ " X32
        " window %" PRIu32 " seed %" PRIu32 "%s: lcs_init: %s\n",
        run, (unsigned)g_lcs.n_ante, (unsigned)d->per_antecedent, (unsigned)g_lcs.size, d->f_bid,
        d->life_tax, hx(d->bid_noise), (int)d->payment, (int)d->replace, d->n_gen,
        (unsigned)d->ga_offspring, hx(d->p_crossover), hx(d->p_mutation), hx(d->p_mutation_raised),
        d->no_progress_steps, d->seed, seed != NULL ? ", seeded" : "", lcs_status_str(st));
    if (!gl_ok("lcs_init", st) ||
        !gl_ok("lcs_table_init", lcs_table_init(&g_lcs, &g_tab, g_rin, g_rout, (uint16_t)G_LCS_ANTE)) ||
        !gl_ok("lcs_table_init (learned)",
               lcs_table_init(&g_lcs, &g_learned, g_lin, g_lout, (uint16_t)G_LCS_ANTE))) {
        return;
    }
    fz_status_t fst = fz_engine_check(&g_tab.engine);
    if (fst != FZ_OK) {
        out("# error: the table's engine: %s\n", fz_status_str(fst));
        g_errors++;
        return;
    }
    rng_seed(xseed);
    fx_q16_t in[FZ_MAX_INPUTS] = {0};
    in[0] = rng_between(-FX_Q16_INT(180), FX_Q16_INT(180));
    for (uint8_t i = 1; i < 4; i++) {
        in[i] = rng_between(0, FX_Q16_INT(3));
    }
    fx_q16_t dist = FX_Q16_INT(20);
    for (uint32_t k = 0; k < steps; k++) {
        /* The perception: mostly a walk, sometimes a jump anywhere. */
        if (rng_below(100) < 4) {
            for (uint8_t i = 0; i < 4; i++) {
                in[i] = g_pick(&e->inputs[i]);
            }
        } else {
            in[0] = fx_wrap_deg(gl_walk(in[0], FX_Q16_INT(15), FX_Q16_MIN / 2, FX_Q16_MAX / 2));
            for (uint8_t i = 1; i < 4; i++) {
                in[i] = gl_walk(in[i], M(120), -M(100), FX_Q16_INT(4));
            }
        }
        if (!gl_ok("lcs_auction", lcs_auction(&g_lcs, &g_tab))) {
            return;
        }
        char w[G_LCS_ANTE + 1u];
        uint32_t hw = gl_winners(&g_lcs, w);
        uint32_t ht = gl_table_hash(&g_lcs, &g_tab);

        uint32_t kind = rng_below(100);
        const fz_work_t *wp = &g_work;
        fx_q16_t reward;
        char io[160];
        if (kind < 4) { /* halted: no rule ran */
            wp = NULL;
            reward = rng_between(0, FX_Q16_ONE);
            snprintf(io, sizeof io, "halt");
        } else if (kind < 9) { /* crisp: one antecedent */
            uint16_t a = (uint16_t)rng_below(G_LCS_ANTE);
            lcs_crisp_work(&g_lcs, lcs_cond_of_index(&g_lcs, a), &g_work);
            int same = memcmp(&g_tab.rule_out[a * 2u], &e->rule_out[a * 2u], 2) == 0;
            reward = same ? FX_Q16_ONE : 0;
            snprintf(io, sizeof io, "crisp %u %u%u", (unsigned)a, (unsigned)g_tab.rule_out[a * 2u],
                     (unsigned)g_tab.rule_out[a * 2u + 1u]);
        } else {
            fx_q16_t res[FZ_MAX_OUTPUTS];
            fx_q16_t want[FZ_MAX_OUTPUTS];
            uint32_t mask = fz_eval(&g_tab.engine, &g_work, in, res);
            (void)fz_eval(e, &g_twork, in, want);
            fx_q16_t err = fx_q16_add(gl_err(res[0], want[0], M(500)),
                                      gl_err(res[1], want[1], FX_Q16_INT(180)));
            reward = fx_q16_sub(FX_Q16_ONE, err);
            uint32_t hm = 2166136261u;
            for (uint8_t i = 0; i < 4; i++) {
                hm = hash_q15(hm, g_work.mu[i], e->inputs[i].n_terms);
            }
            snprintf(io, sizeof io, "in " X32 " " X32 " " X32 " " X32 " -> %" PRIx32 " " X32 " " X32
                     " want " X32 " " X32 " mu " X32, hx(in[0]), hx(in[1]), hx(in[2]), hx(in[3]), mask,
                     hx(res[0]), hx(res[1]), hx(want[0]), hx(want[1]), hm);
        }
        lcs_feedback_t fb;
        fb.reward = reward;
        fb.collision = (uint8_t)(rng_below(200) == 0u);
        fb.have_goal = (uint8_t)((k / 500u) % 4u != 3u); /* every fourth 500 steps: no goal */
        fx_q16_t moved = fx_q16_sub(M(20), fx_q16_mul(reward, M(30))); /* closer when rewarded */
        dist = fx_q16_clamp(fx_q16_add(dist, moved), 0, FX_Q16_INT(40));
        fb.goal_dist_m = dist;
        if (!gl_ok("lcs_reinforce", lcs_reinforce(&g_lcs, wp, &fb))) {
            return;
        }
        gl_step_line("lcs", run, k, w, hw, ht, io, reward, &fb);
        if ((k + 1u) % G_LCS_EVERY == 0u || k + 1u == steps) {
            gl_state_line(run, k, e->rule_out);
        }
    }
    /* A GA run on demand, both ways, and the state after it. */
    if (gl_ok("lcs_ga", lcs_ga(&g_lcs, 0)) && gl_ok("lcs_ga (raised)", lcs_ga(&g_lcs, 1))) {
        gl_state_line(run, steps, e->rule_out);
    }
}

#ifdef GOLDEN_NAV
/* A learning run through the normal control path: the expert's BG shape
 * (nav_default_BG, the compiled table), seeded with the expert's rules,
 * the auction's table as the controller's BG base (NAV_SEL_FIXED), the
 * robot moved by the command in a synthetic world (the sonars wander as in
 * the nav section), rewarded by lcs_reward (BG: progress to the goal, and
 * speed); a contact now and then (close to something ahead, or at random)
 * presses a bumper for the next step, which the controller then refuses
 * (NULL work). A goal reached is replaced by a new one. */
static void gl_nav_run(uint32_t run, const lcs_def_t *ld, uint32_t steps, uint32_t xseed)
{
    lcs_status_t st = lcs_init(&g_lcs, ld, &nav_default_BG, &nav_default_BG, g_pop, (uint16_t)G_LCS_POP);
    out("# lcs run %" PRIu32 ": nav_default_BG, seeded from it, %u classifiers, n_gen %" PRIu32
        " window %" PRIu32 " seed %" PRIu32 ", through nav_step: lcs_init: %s\n",
        run, (unsigned)g_lcs.size, ld->n_gen, ld->no_progress_steps, ld->seed, lcs_status_str(st));
    if (!gl_ok("lcs_init", st) ||
        !gl_ok("lcs_table_init", lcs_table_init(&g_lcs, &g_tab, g_rin, g_rout, (uint16_t)G_LCS_ANTE)) ||
        !gl_ok("lcs_table_init (learned)",
               lcs_table_init(&g_lcs, &g_learned, g_lin, g_lout, (uint16_t)G_LCS_ANTE))) {
        return;
    }
    nav_def_t d;
    nav_default_def(&d);
    d.base[NAV_BG] = &g_tab.engine;
    d.base[NAV_BL] = &nav_default_BL;
    d.base[NAV_BR] = &nav_default_BR;
    d.groups.n_groups = 3;
    d.groups.sonar_mask[0] = 0x000Fu;
    d.groups.sonar_mask[1] = 0x0FF0u;
    d.groups.sonar_mask[2] = 0xF000u;
    d.groups.ir_mask[0] = 0x03u;
    d.groups.ir_mask[1] = 0x3Cu;
    d.groups.ir_mask[2] = 0xC0u;
    d.left_group = 0;
    d.right_group = 2;
    d.selector = NAV_SEL_FIXED;
    d.fixed_base = NAV_BG;
    d.adapt_range = 1;
    memset(&g_ctrl, 0, sizeof g_ctrl);
    nav_status_code_t nst = nav_init(&g_ctrl, &d);
    if (nst != NAV_OK) {
        out("# error: nav_init with the auction's table: %s\n", nav_status_code_str(nst));
        g_errors++;
        return;
    }
    rng_seed(xseed);
    fx_q16_t gx = rng_between(-FX_Q16_INT(6), FX_Q16_INT(6));
    fx_q16_t gy = rng_between(-FX_Q16_INT(6), FX_Q16_INT(6));
    nav_set_goal(&g_ctrl, gx, gy);
    static nav_sensors_t s;
    memset(&s, 0, sizeof s);
    s.n_sonar = G_SONARS;
    s.n_ir = G_IRS;
    s.theta_deg = rng_between(-FX_Q16_INT(180), FX_Q16_INT(180));
    s.t_ms = rng();
    for (uint32_t i = 0; i < G_SONARS; i++) {
        s.sonar[i] = rng_between(M(400), FX_Q16_INT(3));
    }
    for (uint32_t i = 0; i < G_IRS; i++) {
        s.ir[i] = NAV_NO_ECHO;
    }
    /* The expert's rules as the system holds them: the reference the
     * state lines count the learned rules against. */
    static uint8_t expert_out[G_LCS_ANTE * FZ_MAX_OUTPUTS];
    if (!gl_ok("lcs_extract", lcs_extract(&g_lcs, &g_learned))) {
        return;
    }
    memcpy(expert_out, g_learned.rule_out, sizeof expert_out);
    lcs_reward_def_t rd = lcs_reward_default_def();
    rd.speed_weight = FX_Q16_RATIO(1, 2);
    for (uint32_t k = 0; k < steps; k++) {
        uint32_t dt = 100u + rng_below(20);
        s.t_ms += dt;
        for (uint32_t i = 0; i < G_SONARS; i++) {
            if (rng_below(100) < 2) {
                s.sonar[i] = NAV_NO_ECHO;
                continue;
            }
            fx_q16_t base = s.sonar[i] == NAV_NO_ECHO ? FX_Q16_INT(2) : s.sonar[i];
            fx_q16_t v = fx_q16_add(base, rng_between(-M(100), M(100)));
            s.sonar[i] = fx_q16_clamp(v, M(100), FX_Q16_INT(4));
        }
        for (uint32_t i = 0; i < G_IRS; i++) {
            s.ir[i] = rng_below(100) < 10 ? rng_between(M(50), M(600)) : NAV_NO_ECHO;
        }
        fx_q16_t before = fx_q16_hypot(fx_q16_sub(gx, s.x), fx_q16_sub(gy, s.y));

        if (!gl_ok("lcs_auction", lcs_auction(&g_lcs, &g_tab))) {
            return;
        }
        char w[G_LCS_ANTE + 1u];
        uint32_t hw = gl_winners(&g_lcs, w);
        uint32_t ht = gl_table_hash(&g_lcs, &g_tab);
        nav_command_t cmd;
        memset(&cmd, 0, sizeof cmd);
        nav_step(&g_ctrl, &s, &cmd);

        /* The world: move by the command along the nearest of 16 headings. */
        fx_q16_t dts = FX_Q16_RATIO(dt, 1000);
        s.theta_deg = fx_wrap_deg(fx_q16_add(s.theta_deg, fx_q16_mul(cmd.w_deg, dts)));
        int32_t sector = (int32_t)((fx_q16_add(s.theta_deg, FX_Q16_RATIO(45, 4)) / FX_Q16_RATIO(45, 2)));
        uint32_t dir = (uint32_t)(sector + 16) & 15u;
        fx_q16_t stp = fx_q16_mul(cmd.v, dts);
        s.x = fx_q16_add(s.x, fx_q16_mul(stp, g_cos16[dir]));
        s.y = fx_q16_add(s.y, fx_q16_mul(stp, g_cos16[(dir + 12u) & 15u]));
        fx_q16_t after = fx_q16_hypot(fx_q16_sub(gx, s.x), fx_q16_sub(gy, s.y));

        /* A contact: something close ahead while moving, or at random. */
        fx_q16_t ahead = FX_Q16_MAX;
        for (uint32_t i = 4; i < 12u; i++) {
            ahead = s.sonar[i] < ahead ? s.sonar[i] : ahead;
        }
        uint32_t r100 = rng_below(100);
        uint8_t contact = (uint8_t)(cmd.status == NAV_RUNNING &&
                                    ((ahead < M(200) && cmd.v > M(100)) || r100 == 0u));
        int was_bumped = s.bumpers != 0u;
        s.bumpers = contact ? 1u : 0u;
        if (was_bumped) { /* backed away from it */
            for (uint32_t i = 4; i < 12u; i++) {
                s.sonar[i] = FX_Q16_INT(1);
            }
        }

        lcs_outcome_t o;
        o.goal_dist_before_m = before;
        o.goal_dist_after_m = after;
        o.v = cmd.v;
        o.left_m = g_ctrl.in[1];
        o.right_m = g_ctrl.in[3];
        o.collision = contact;
        fx_q16_t reward = lcs_reward(&rd, NAV_BG, &o);
        lcs_feedback_t fb = {reward, contact, 1, after};
        const fz_work_t *wp = cmd.status == NAV_RUNNING ? &g_ctrl.work : NULL;
        if (!gl_ok("lcs_reinforce", lcs_reinforce(&g_lcs, wp, &fb))) {
            return;
        }
        char io[160];
        snprintf(io, sizeof io, "pose " X32 " " X32 " " X32 " -> v " X32 " w " X32 " st %d dist " X32
                 " brg " X32, hx(s.x), hx(s.y), hx(s.theta_deg), hx(cmd.v), hx(cmd.w_deg), (int)cmd.status,
                 hx(cmd.goal_dist), hx(cmd.goal_bearing_deg));
        gl_step_line("lcn", run, k, w, hw, ht, io, reward, &fb);
        if ((k + 1u) % G_LCS_EVERY == 0u || k + 1u == steps) {
            gl_state_line(run, k, expert_out);
        }
        if (cmd.status == NAV_AT_GOAL) {
            gx = rng_between(-FX_Q16_INT(6), FX_Q16_INT(6));
            gy = rng_between(-FX_Q16_INT(6), FX_Q16_INT(6));
            nav_set_goal(&g_ctrl, gx, gy);
        }
    }
}
#endif /* GOLDEN_NAV */

static void lcs_section(void)
{
    if (gl_make_shape(0x1C5u) != 0) {
        return;
    }
    /* Run 0: the defaults, with a shorter no-progress window. */
    lcs_def_t d0 = lcs_default_def();
    d0.no_progress_steps = 100;
    d0.seed = 7;
    gl_fz_run(0, &d0, NULL, 2500, 0x1C50u);
    /* Run 1: every other choice: fast dynamics, no bid noise, no payment,
     * global replacement, frequent and large GA runs, one of the k seeded
     * with the teacher. */
    lcs_def_t d1 = lcs_default_def();
    d1.seed_copies = 1;
    d1.initial_strength = FX_Q16_INT(3);
    d1.f_bid = LCS_RATE_RATIO(1, 20);
    d1.bid_noise = 0;
    d1.life_tax = LCS_RATE_RATIO(1, 500);
    d1.payment = LCS_PAY_NONE;
    d1.replace = LCS_REPLACE_GLOBAL;
    d1.n_gen = 3;
    d1.ga_offspring = 6;
    d1.p_crossover = FX_Q16_RATIO(9, 10);
    d1.p_mutation = FX_Q16_RATIO(1, 20);
    d1.p_mutation_raised = FX_Q16_RATIO(1, 2);
    d1.no_progress_steps = 40;
    d1.seed = 0xC0FFEEu;
    gl_fz_run(1, &d1, &g_eng.e, 1500, 0x1C51u);
#ifdef GOLDEN_NAV
    /* Run 2: the real controller. */
    lcs_def_t d2 = lcs_default_def();
    d2.no_progress_steps = 150;
    d2.seed = 2;
    gl_nav_run(2, &d2, 2000, 0x1C52u);
#else
    out("# lcs run 2: not built (needs the nav section)\n");
#endif
}

int main(void)
{
    static char buf[4096];
    setvbuf(stdout, buf, _IOFBF, sizeof buf);
    out("# golden vectors for the fgctl firmware core\n");
    fz1();
    fz2();
    fz3();
    fz4();
    fz5();
    fx_arith();
    fx_q15();
    fx_sqrt();
    fx_hypot();
    fx_atan();
    fx_wrap();
#ifdef GOLDEN_NAV
    nav_section();
#else
    out("# nav: not built (firmware/nav/nav_step.c or the default rule tables missing)\n");
#endif
    lcs_section();
    uint32_t h = g_hash;
    out("# end: %" PRIu32 " vectors, hash " X32 "%s\n", g_vectors, h, g_errors ? ", ERRORS" : "");
    fflush(stdout);
    return g_errors ? 1 : 0;
}

/* ---- the target's side: semihosting ------------------------------------- */

#if defined(__arm__) && !defined(__linux__)
#include "firmware/target/mps2_startup.h"
#include "tests/target/semihost.h"

extern void initialise_monitor_handles(void);


/* Exit with a status qemu passes on: SYS_EXIT_EXTENDED carries the code
 * (qemu exits with it); plain SYS_EXIT only tells success from failure. */
static void golden_exit(int status) __attribute__((noreturn));
static void golden_exit(int status)
{
    fflush(stdout);
    uint32_t block[2] = {ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
    (void)semihost_call(SYS_EXIT_EXTENDED, block);
    (void)semihost_call(SYS_EXIT, (const void *)(uintptr_t)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT
                                                                          : ADP_STOPPED_RUNTIME_ERROR));
    for (;;) {
    }
}

void fw_main(void)
{
    initialise_monitor_handles();
    golden_exit(main());
}

void fw_fault(uint32_t vector)
{
    static const char *const names[] = {"?", "reset", "NMI", "HardFault", "MemManage", "BusFault",
                                        "UsageFault"};
    (void)semihost_call(SYS_WRITE0, "\ngolden: fault: ");
    (void)semihost_call(SYS_WRITE0, vector < 7u ? names[vector] : "exception");
    (void)semihost_call(SYS_WRITE0, "\n");
    (void)semihost_call(SYS_EXIT, (const void *)(uintptr_t)ADP_STOPPED_RUNTIME_ERROR);
    for (;;) {
    }
}
#endif
