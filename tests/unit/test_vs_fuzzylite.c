/*
 * test_vs_fuzzylite.c: our fixed-point Mamdani engine (fz_eval) against an
 * independent implementation, fuzzylite 6.0 (through tests/ref/fl_ref).
 *
 * Engines compared:
 *   - every function block of rules/expert.fcl (BG, BL, BR) and of every
 *     FCL file directly under tests/data/fcl/: read with rb_read_fcl_file,
 *     exported with rb_write_fll at REF_RES;
 *   - hand-built engines (fz_engine_t tables made here): a 2-input 9-rule
 *     grid, one with shoulders, vertical edges and gaps, one with weights
 *     and rules that leave inputs out, and one with 8 inputs. These are
 *     written to FLL by this file's own small writer (independent of
 *     host/rules) and, as a cross-check of rb_write_fll, also through an
 *     rb_block_t and rb_write_fll;
 *   - random engines (ranges of 1 to 60000 units anywhere in Q15.16, terms
 *     straddling the ranges, vertical edges, open sides, ANY / NONE,
 *     weights), fewer inputs each.
 *
 * For each engine: N_RANDOM seeded uniform inputs over the input ranges
 * plus every term break point and range end of each input (and one Q15.16
 * step either side), the others random. Inputs are Q15.16 values
 * (rb_q16_from_double) and fuzzylite gets exactly the same values
 * (rb_q16_to_double), so only the engines differ. Asserted for every
 * output: |ours - fuzzylite| <= TOL_FRAC of the output's range, both agree
 * on whether some rule fired, and an output on which no rule fired is the
 * default in both.
 *
 * One discrepancy is inherent to Q0.15 degrees and is not a failure: a
 * rule degree below half a Q0.15 step (1.5e-5) is 0 for us but fires in
 * fuzzylite (which fires above 1e-6). When the whole of an output's
 * aggregated set in fuzzylite lies below QUANT_EXPLAINED the two outputs
 * may differ arbitrarily (default against the centroid of a sliver); such
 * cases are counted and printed, and every one is checked to be of that
 * kind. Another is a set of zero area (see test_zero_area_set): our
 * DEFAULT against fuzzylite's NaN; counted as "zero-area".
 *
 * Also: fuzzylite at REF_RES against REF_RES_CHECK (the reference must be
 * far more exact than the tolerance), every block with all weights 0 (no
 * rule fires: both give the defaults), the fuzzylite behaviours the
 * exporter relies on, and fl_ref's error handling.
 *
 * The per-engine max/mean errors are printed (as fractions of the output's
 * range; the worst case in detail when it comes within a fifth of the
 * tolerance). VS_FUZZYLITE_FILTER=<cmocka pattern> runs only some tests.
 */
#define _GNU_SOURCE /* open_memstream, glob */
#include <glob.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <cmocka.h>

#include "firmware/fuzzy/fz.h"
#include "host/rules/rb.h"
#include "tests/ref/fl_ref.h"
#include "host/io/hio_clock.h"

/* fuzzylite's centroid resolution for the comparison, and the finer one
 * that shows the reference is converged. */
#define REF_RES 20000
#define REF_RES_CHECK 40000
#define N_RANDOM 10000
#define N_RANDOM_ENGINES 8
#define N_RANDOM_ENGINE_IN 1500 /* per random engine */
#define N_RES_CHECK 200   /* inputs per engine for the 20000-vs-40000 check */
#define N_EXPORT_CHECK 2000 /* inputs per engine for rb_write_fll vs our writer */
#define TOL_FRAC 0.005    /* 0.5% of the output's range */
#define QUANT_EXPLAINED (2.0 / 32767.0)
#define EXPERT_FCL "rules/expert.fcl"
#define DATA_FCL_GLOB "tests/data/fcl/*.fcl"
#define MAX_REPORT 5

/* ------------------------------------------------------------------ */
/* Small helpers.                                                      */

typedef struct {
    uint64_t s;
} rng_t;

static uint64_t rng_next(rng_t *r) /* splitmix64 */
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static double rng_unit(rng_t *r)
{
    return (double)(rng_next(r) >> 11) / 9007199254740992.0;
}

static uint64_t seed_of(const char *name)
{
    uint64_t h = 1469598103934665603ULL; /* FNV-1a */
    for (const char *p = name; *p != '\0'; p++) {
        h = (h ^ (uint8_t)*p) * 1099511628211ULL;
    }
    return h;
}

static fx_q16_t q16_of(double x)
{
    fx_q16_t q = 0;
    assert_int_equal(rb_q16_from_double(x, &q), 0);
    return q;
}

static double dbl(fx_q16_t q)
{
    return rb_q16_to_double(q);
}

/* A uniform Q15.16 value in [min, max]. */
static fx_q16_t rand_in(rng_t *r, const fz_var_t *v)
{
    double lo = dbl(v->min), hi = dbl(v->max);
    fx_q16_t q = q16_of(lo + (hi - lo) * rng_unit(r));
    return fx_q16_clamp(q, v->min, v->max);
}

/* ------------------------------------------------------------------ */
/* Hand-built engines.                                                 */

typedef struct {
    double a, b, c, d;
    uint8_t flags;
} tdef_t;

typedef struct {
    double min, max, def;
    int n;
    tdef_t t[FZ_MAX_TERMS];
} vdef_t;

/* An engine built here, owning its tables. */
typedef struct {
    char name[48];
    fz_term_t in_terms[FZ_MAX_INPUTS][FZ_MAX_TERMS];
    fz_term_t out_terms[FZ_MAX_OUTPUTS][FZ_MAX_TERMS];
    fz_var_t in[FZ_MAX_INPUTS];
    fz_var_t out[FZ_MAX_OUTPUTS];
    uint8_t rule_in[FZ_MAX_RULES * FZ_MAX_INPUTS];
    uint8_t rule_out[FZ_MAX_RULES * FZ_MAX_OUTPUTS];
    fx_q15_t rule_weight[FZ_MAX_RULES];
    fz_engine_t e;
} own_t;

static void own_var(fz_var_t *v, fz_term_t *terms, const vdef_t *d)
{
    v->min = q16_of(d->min);
    v->max = q16_of(d->max);
    v->default_value = q16_of(d->def);
    v->n_terms = (uint8_t)d->n;
    v->terms = terms;
    for (int t = 0; t < d->n; t++) {
        const tdef_t *td = &d->t[t];
        assert_int_equal(fz_term_init(&terms[t], q16_of(td->a), q16_of(td->b), q16_of(td->c),
                                      q16_of(td->d), td->flags),
                         FZ_OK);
    }
}

/* rules: one line per rule, "i0 i1 ... > o0 o1 ... [@ weight]", a term
 * index or '-' (FZ_ANY / FZ_NONE). */
static own_t *own_build(const char *name, int ni, const vdef_t *in, int no, const vdef_t *out,
                        const char *rules)
{
    own_t *o = calloc(1, sizeof *o);
    assert_non_null(o);
    snprintf(o->name, sizeof o->name, "%s", name);
    for (int i = 0; i < ni; i++) {
        own_var(&o->in[i], o->in_terms[i], &in[i]);
    }
    for (int k = 0; k < no; k++) {
        own_var(&o->out[k], o->out_terms[k], &out[k]);
    }
    int nr = 0, weighted = 0;
    const char *p = rules;
    while (*p != '\0') {
        assert_true(nr < FZ_MAX_RULES);
        for (int i = 0; i < ni; i++) {
            while (*p == ' ') p++;
            if (*p == '-') {
                o->rule_in[nr * ni + i] = FZ_ANY;
                p++;
            } else {
                o->rule_in[nr * ni + i] = (uint8_t)strtol(p, (char **)&p, 10);
            }
        }
        while (*p == ' ') p++;
        assert_int_equal(*p, '>');
        p++;
        for (int k = 0; k < no; k++) {
            while (*p == ' ') p++;
            if (*p == '-') {
                o->rule_out[nr * no + k] = FZ_NONE;
                p++;
            } else {
                o->rule_out[nr * no + k] = (uint8_t)strtol(p, (char **)&p, 10);
            }
        }
        while (*p == ' ') p++;
        o->rule_weight[nr] = FX_Q15_ONE;
        if (*p == '@') {
            double w = strtod(p + 1, (char **)&p);
            o->rule_weight[nr] = (fx_q15_t)lround(w * FX_Q15_ONE);
            weighted = 1;
        }
        while (*p == ' ' || *p == ';' || *p == '\n') p++;
        nr++;
    }
    o->e.n_inputs = (uint8_t)ni;
    o->e.n_outputs = (uint8_t)no;
    o->e.n_rules = (uint16_t)nr;
    o->e.inputs = o->in;
    o->e.outputs = o->out;
    o->e.rule_in = o->rule_in;
    o->e.rule_out = o->rule_out;
    o->e.rule_weight = weighted ? o->rule_weight : NULL;
    assert_int_equal(fz_engine_check(&o->e), FZ_OK);
    return o;
}

#define L FZ_OPEN_LEFT
#define R FZ_OPEN_RIGHT

/* 2 inputs x 3 triangles, 9 rules, 1 output with 5 triangles. */
static own_t *own_grid9(void)
{
    static const vdef_t in[2] = {
        {-1, 1, 0, 3, {{-1, -1, -1, 0, 0}, {-1, 0, 0, 1, 0}, {0, 1, 1, 1, 0}}},
        {0, 10, 0, 3, {{0, 0, 0, 5, 0}, {0, 5, 5, 10, 0}, {5, 10, 10, 10, 0}}},
    };
    static const vdef_t out[1] = {
        {-2, 2, 0, 5,
         {{-2, -2, -2, -1, 0}, {-2, -1, -1, 0, 0}, {-1, 0, 0, 1, 0}, {0, 1, 1, 2, 0},
          {1, 2, 2, 2, 0}}},
    };
    return own_build("grid9", 2, in, 1, out,
                     "0 0 > 0; 0 1 > 1; 0 2 > 2; 1 0 > 1; 1 1 > 2; 1 2 > 3;"
                     "2 0 > 2; 2 1 > 3; 2 2 > 4");
}

/* Shoulders (open left/right) on inputs and outputs, plateaus, vertical
 * edges inside the range, terms reaching past the range, and gaps where no
 * rule fires (so that the default shows). */
static own_t *own_shoulders(void)
{
    static const vdef_t in[3] = {
        {-180, 180, 0, 4,
         {{-90, -90, -45, -20, L}, {-60, -20, 20, 60, 0}, {20, 45, 90, 90, R}, {150, 150, 170, 170, 0}}},
        {0, 3, 0, 3, {{0.2, 0.2, 0.5, 1.0, L}, {0.5, 1.0, 1.0, 2.0, 0}, {1.5, 1.5, 2.5, 4, 0}}},
        {0, 1, 0, 2, {{-0.5, 0, 0.1, 0.4, 0}, {0.6, 0.9, 1, 1, R}}},
    };
    static const vdef_t out[2] = {
        {0, 0.5, 0.123, 3,
         {{0, 0, 0.05, 0.15, L}, {0.05, 0.2, 0.25, 0.3, 0}, {0.25, 0.4, 0.4, 0.4, R}}},
        {-90, 90, -7.5, 5,
         {{-60, -60, -60, -30, L}, {-60, -30, -30, 0, 0}, {-20, 0, 0, 20, 0}, {0, 30, 30, 60, 0},
          {30, 30, 60, 60, R}}},
    };
    return own_build("shoulders", 3, in, 2, out,
                     "0 0 0 > 0 4; 0 1 0 > 1 3; 0 2 - > 2 2; 1 0 0 > 0 2; 1 1 - > 1 2; 1 2 1 > 2 2;"
                     "2 0 0 > 0 0; 2 1 1 > 1 1; 2 2 - > 2 2; 3 - - > 0 -; 1 2 0 > - 3");
}

/* Weights and rules that leave inputs out (and outputs unconcluded). */
static own_t *own_weights(void)
{
    static const vdef_t in[3] = {
        {-10, 10, 0, 3, {{-10, -10, -10, 0, 0}, {-10, 0, 0, 10, 0}, {0, 10, 10, 10, 0}}},
        {0, 100, 0, 2, {{0, 0, 0, 100, 0}, {0, 100, 100, 100, 0}}},
        {-1, 1, 0, 3, {{-1, -1, -0.5, 0, 0}, {-0.5, 0, 0, 0.5, 0}, {0, 0.5, 1, 1, 0}}},
    };
    static const vdef_t out[2] = {
        {-1, 1, 0.25, 3, {{-1, -1, -1, 0, 0}, {-1, 0, 0, 1, 0}, {0, 1, 1, 1, 0}}},
        {0, 20, 10, 4, {{0, 0, 2, 6, 0}, {2, 6, 8, 12, 0}, {8, 12, 14, 18, 0}, {14, 18, 20, 20, 0}}},
    };
    return own_build("weights", 3, in, 2, out,
                     "0 - - > 0 0 @0.5; 1 - - > 1 -; 2 - - > 2 3 @0.8;"
                     "- 0 - > - 1 @0.25; - 1 - > 2 2 @0.9; - - 0 > 0 - @0.3;"
                     "- - 2 > 2 3 @0.6; 0 1 1 > 1 2 @0.75; 2 0 1 > 0 1; 1 1 2 > - 0 @0.1;"
                     "0 0 0 > 2 3 @0");
}

/* 8 inputs (Heading and 7 distance groups, as the navigator's widest
 * engine), rules drawn at random with most inputs left out. */
static own_t *own_inputs8(void)
{
    vdef_t in[8];
    memset(in, 0, sizeof in);
    in[0] = (vdef_t){-180, 180, 0, 3,
                     {{-60, -60, -60, 0, L}, {-60, 0, 0, 60, 0}, {0, 60, 60, 60, R}}};
    for (int i = 1; i < 8; i++) {
        in[i] = (vdef_t){0, 3, 0, 3,
                         {{0.3, 0.3, 0.3, 0.7, L}, {0.3, 0.7, 1.0, 1.5, 0}, {1.0, 1.5, 1.5, 1.5, R}}};
    }
    static const vdef_t out[2] = {
        {0, 0.5, 0, 3, {{0, 0, 0, 0.15, 0}, {0, 0.15, 0.15, 0.3, 0}, {0.2, 0.4, 0.5, 0.5, 0}}},
        {-90, 90, 0, 5,
         {{-90, -60, -60, -30, 0}, {-60, -30, -30, 0, 0}, {-30, 0, 0, 30, 0}, {0, 30, 30, 60, 0},
          {30, 60, 60, 90, 0}}},
    };
    char rules[48 * 40];
    size_t len = 0;
    rng_t r = {seed_of("inputs8")};
    for (int k = 0; k < 48; k++) {
        int any_in = 0;
        for (int i = 0; i < 8; i++) {
            int t = (rng_next(&r) % 5u < 3u) ? -1 : (int)(rng_next(&r) % 3u);
            if (i == 7 && !any_in && t < 0) {
                t = (int)(rng_next(&r) % 3u);
            }
            any_in |= t >= 0;
            len += (size_t)snprintf(rules + len, sizeof rules - len, t < 0 ? "- " : "%d ", t);
        }
        len += (size_t)snprintf(rules + len, sizeof rules - len, "> %d %d; ",
                                (int)(rng_next(&r) % 3u), (int)(rng_next(&r) % 5u));
    }
    return own_build("inputs8", 8, in, 2, out, rules);
}

#undef L
#undef R

/* ------------------------------------------------------------------ */
/* Our own FLL writer for an fz_engine_t (independent of host/rules).   */

static void fll_num(FILE *f, fx_q16_t v)
{
    fprintf(f, " %.17g", dbl(v));
}

static void fll_term(FILE *f, const fz_term_t *t, int idx)
{
    fprintf(f, "  term: t%d Trapezoid", idx);
    if ((t->flags & FZ_OPEN_LEFT) != 0u) {
        fprintf(f, " -inf -inf");
    } else {
        fll_num(f, t->a);
        fll_num(f, t->b);
    }
    if ((t->flags & FZ_OPEN_RIGHT) != 0u) {
        fprintf(f, " inf inf");
    } else {
        fll_num(f, t->c);
        fll_num(f, t->d);
    }
    fprintf(f, "\n");
}

static char *own_fll(const fz_engine_t *e, int resolution)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    fprintf(f, "Engine: own\n");
    for (int i = 0; i < e->n_inputs; i++) {
        const fz_var_t *v = &e->inputs[i];
        fprintf(f, "InputVariable: in%d\n  enabled: true\n  range:", i);
        fll_num(f, v->min);
        fll_num(f, v->max);
        fprintf(f, "\n  lock-range: false\n");
        for (int t = 0; t < v->n_terms; t++) {
            fll_term(f, &v->terms[t], t);
        }
    }
    for (int o = 0; o < e->n_outputs; o++) {
        const fz_var_t *v = &e->outputs[o];
        fprintf(f, "OutputVariable: out%d\n  enabled: true\n  range:", o);
        fll_num(f, v->min);
        fll_num(f, v->max);
        fprintf(f, "\n  lock-range: false\n  aggregation: Maximum\n  defuzzifier: Centroid %d\n",
                resolution);
        fprintf(f, "  default:");
        fll_num(f, v->default_value);
        fprintf(f, "\n  lock-previous: false\n");
        for (int t = 0; t < v->n_terms; t++) {
            fll_term(f, &v->terms[t], t);
        }
    }
    fprintf(f, "RuleBlock: rules\n  enabled: true\n  conjunction: Minimum\n"
               "  disjunction: Maximum\n  implication: Minimum\n  activation: General\n");
    for (int r = 0; r < e->n_rules; r++) {
        const uint8_t *ri = &e->rule_in[r * e->n_inputs];
        const uint8_t *ro = &e->rule_out[r * e->n_outputs];
        fprintf(f, "  rule: if");
        int n = 0;
        for (int i = 0; i < e->n_inputs; i++) {
            if (ri[i] != FZ_ANY) {
                fprintf(f, "%s in%d is t%d", n++ ? " and" : "", i, ri[i]);
            }
        }
        fprintf(f, " then");
        n = 0;
        for (int o = 0; o < e->n_outputs; o++) {
            if (ro[o] != FZ_NONE) {
                fprintf(f, "%s out%d is t%d", n++ ? " and" : "", o, ro[o]);
            }
        }
        if (e->rule_weight != NULL) {
            fprintf(f, " with %.17g", (double)e->rule_weight[r] / FX_Q15_ONE);
        }
        fprintf(f, "\n");
    }
    fclose(f);
    return buf;
}

/* An rb_block_t holding a copy of an engine, for rb_write_fll. */
static rb_block_t *block_of(const own_t *o)
{
    rb_block_t *b = calloc(1, sizeof *b);
    assert_non_null(b);
    const fz_engine_t *e = &o->e;
    snprintf(b->name, sizeof b->name, "%s", o->name);
    b->n_inputs = e->n_inputs;
    b->n_outputs = e->n_outputs;
    b->n_rules = e->n_rules;
    for (int i = 0; i < e->n_inputs; i++) {
        snprintf(b->in[i].name, RB_NAME_MAX, "in%d", i);
        b->in[i].var = e->inputs[i];
        for (int t = 0; t < e->inputs[i].n_terms; t++) {
            snprintf(b->in[i].term_name[t], RB_NAME_MAX, "t%d", t);
            b->in[i].term[t] = e->inputs[i].terms[t];
        }
    }
    for (int k = 0; k < e->n_outputs; k++) {
        snprintf(b->out[k].name, RB_NAME_MAX, "out%d", k);
        b->out[k].var = e->outputs[k];
        for (int t = 0; t < e->outputs[k].n_terms; t++) {
            snprintf(b->out[k].term_name[t], RB_NAME_MAX, "t%d", t);
            b->out[k].term[t] = e->outputs[k].terms[t];
        }
    }
    memcpy(b->rule_in, e->rule_in, (size_t)e->n_rules * e->n_inputs);
    memcpy(b->rule_out, e->rule_out, (size_t)e->n_rules * e->n_outputs);
    b->has_weights = e->rule_weight != NULL;
    for (int r = 0; r < e->n_rules; r++) {
        b->rule_weight[r] = e->rule_weight != NULL ? e->rule_weight[r] : FX_Q15_ONE;
    }
    rb_block_link(b);
    assert_int_equal(fz_engine_check(&b->engine), FZ_OK);
    return b;
}

static char *block_fll(const rb_block_t *b, int resolution)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    int rc = rb_write_fll(b, resolution, f);
    fclose(f);
    if (rc != 0) {
        fail_msg("rb_write_fll failed for block %s", b->name);
    }
    return buf;
}

static fl_ref_t *load_ref(const char *label, const char *fll)
{
    char err[512];
    fl_ref_t *ref = fl_ref_load_fll(fll, err, sizeof err);
    if (ref == NULL) {
        fprintf(stderr, "--- FLL of %s:\n%s---\n", label, fll);
        fail_msg("%s: fuzzylite does not take the FLL: %s", label, err);
    }
    return ref;
}

/* ------------------------------------------------------------------ */
/* The comparison.                                                     */

typedef struct {
    long n;          /* evaluations */
    long n_default;  /* (output, evaluation) pairs where no rule fired in both */
    long n_quant;    /* explained by Q0.15 degrees (see the top) */
    long n_zero_area; /* set of zero area: our DEFAULT, fuzzylite's NaN */
    long n_fail;
    double max_err[FZ_MAX_OUTPUTS]; /* fraction of the range */
    double sum_err[FZ_MAX_OUTPUTS];
    long n_err[FZ_MAX_OUTPUTS];
} stats_t;

/* The input sets: random, and break points. Fills in[n][n_inputs]. */
static long make_inputs(const fz_engine_t *e, const char *label, long n_random, fx_q16_t **out)
{
    int ni = e->n_inputs;
    long cap = n_random + (long)ni * (FZ_MAX_TERMS * 4 + 2) * 3;
    fx_q16_t *in = malloc((size_t)cap * (size_t)ni * sizeof *in);
    assert_non_null(in);
    rng_t r = {seed_of(label)};
    long n = 0;
    for (long k = 0; k < n_random; k++, n++) {
        for (int i = 0; i < ni; i++) {
            in[n * ni + i] = rand_in(&r, &e->inputs[i]);
        }
    }
    for (int i = 0; i < ni; i++) {
        const fz_var_t *v = &e->inputs[i];
        fx_q16_t pts[FZ_MAX_TERMS * 4 + 2];
        int np = 0;
        pts[np++] = v->min;
        pts[np++] = v->max;
        for (int t = 0; t < v->n_terms; t++) {
            const fz_term_t *tm = &v->terms[t];
            pts[np++] = tm->a;
            pts[np++] = tm->b;
            pts[np++] = tm->c;
            pts[np++] = tm->d;
        }
        for (int p = 0; p < np; p++) {
            for (int dlt = -1; dlt <= 1; dlt++) {
                int64_t x = (int64_t)pts[p] + dlt;
                if (x < v->min || x > v->max) {
                    continue;
                }
                for (int j = 0; j < ni; j++) {
                    in[n * ni + j] = (j == i) ? (fx_q16_t)x : rand_in(&r, &e->inputs[j]);
                }
                n++;
            }
        }
    }
    *out = in;
    return n;
}

/* Set while a test provokes failures on purpose: no case reports. */
static int g_quiet;

static void report_case(const char *label, const fz_engine_t *e, const fl_ref_t *ref,
                        const fz_work_t *w, const fx_q16_t *in, const fx_q16_t *ours_q,
                        const double *theirs, uint32_t m_ours, int m_theirs, int o,
                        const char *why)
{
    double lo = dbl(e->outputs[o].min), hi = dbl(e->outputs[o].max);
    printf("  %s: %s on output %d (range %g..%g): ours %.9g (fired %u), fuzzylite %.9g (fired %d), "
           "diff %.4f%% of range\n",
           label, why, o, lo, hi, dbl(ours_q[o]), (m_ours >> o) & 1u, theirs[o],
           (m_theirs >> o) & 1, 100.0 * fabs(dbl(ours_q[o]) - theirs[o]) / (hi - lo));
    printf("    input:");
    for (int i = 0; i < e->n_inputs; i++) {
        printf(" %.9g", dbl(in[i]));
    }
    printf("\n");
    for (int i = 0; i < e->n_inputs; i++) {
        printf("    in%d active terms (ours / fuzzylite):", i);
        for (int t = 0; t < e->inputs[i].n_terms; t++) {
            double mt = fl_ref_input_membership(ref, i, t, dbl(in[i]));
            if (w->mu[i][t] > 0 || mt > 0) {
                printf(" t%d=%.6f/%.6f", t, w->mu[i][t] / 32767.0, mt);
            }
        }
        printf("\n");
    }
    printf("    out%d activations (ours / fuzzylite):", o);
    for (int t = 0; t < e->outputs[o].n_terms; t++) {
        double at = fl_ref_output_activation(ref, o, t);
        if (w->act[o][t] > 0 || at > 0) {
            printf(" t%d=%.6f/%.6g", t, w->act[o][t] / 32767.0, at);
        }
    }
    printf("\n");
}

/* Compare e against ref over the inputs; returns the failures. */
static long compare(const char *label, const fz_engine_t *e, fl_ref_t *ref, const fx_q16_t *ins,
                    long n, stats_t *st)
{
    int ni = e->n_inputs, no = e->n_outputs;
    assert_int_equal(fl_ref_n_inputs(ref), ni);
    assert_int_equal(fl_ref_n_outputs(ref), no);
    for (int o = 0; o < no; o++) {
        double lo, hi;
        assert_int_equal(fl_ref_output_range(ref, o, &lo, &hi), 0);
        assert_true(lo == dbl(e->outputs[o].min) && hi == dbl(e->outputs[o].max));
        assert_true(fl_ref_output_default(ref, o) == dbl(e->outputs[o].default_value));
    }
    memset(st, 0, sizeof *st);
    double t0 = hio_now();
    fz_work_t w;
    long reported = 0;
    long worst_k[FZ_MAX_OUTPUTS] = {0};
    for (long k = 0; k < n; k++) {
        const fx_q16_t *in = &ins[k * ni];
        fx_q16_t ours_q[FZ_MAX_OUTPUTS];
        double din[FZ_MAX_INPUTS], theirs[FZ_MAX_OUTPUTS];
        for (int i = 0; i < ni; i++) {
            din[i] = dbl(in[i]);
        }
        uint32_t m_ours = fz_eval(e, &w, in, ours_q);
        int m_theirs = fl_ref_eval(ref, din, theirs);
        if (m_theirs < 0) {
            fail_msg("%s: fuzzylite failed: %s", label, fl_ref_error(ref));
        }
        st->n++;
        for (int o = 0; o < no; o++) {
            const fz_var_t *v = &e->outputs[o];
            double range = dbl(v->max) - dbl(v->min);
            double ours = dbl(ours_q[o]);
            int f_ours = (int)((m_ours >> o) & 1u), f_theirs = (m_theirs >> o) & 1;
            double err = fabs(ours - theirs[o]) / range;
            const char *why = NULL;
            if (!f_ours && !f_theirs) {
                st->n_default++;
                if (ours_q[o] != v->default_value || !(theirs[o] == dbl(v->default_value))) {
                    why = "no rule fired but an output is not the default";
                }
            } else if (isnan(theirs[o]) && f_theirs && !f_ours && ours_q[o] == v->default_value) {
                st->n_zero_area++; /* see test_zero_area_set */
                continue;
            } else if (isnan(theirs[o])) {
                why = "fuzzylite gives no value (NaN)";
            } else if (f_ours != f_theirs || !(err <= TOL_FRAC)) {
                double top = 0.0, top_ours = 0.0;
                for (int t = 0; t < v->n_terms; t++) {
                    double at = fl_ref_output_activation(ref, o, t);
                    top = at > top ? at : top;
                    top_ours = w.act[o][t] / 32767.0 > top_ours ? w.act[o][t] / 32767.0 : top_ours;
                }
                /* Both sets within Q0.15 rounding of nothing; ours firing
                 * where fuzzylite does not is never explained so. */
                if (top <= QUANT_EXPLAINED && top_ours <= QUANT_EXPLAINED &&
                    !(f_ours && !f_theirs)) {
                    st->n_quant++;
                    if (!g_quiet && st->n_quant <= 2) {
                        report_case(label, e, ref, &w, in, ours_q, theirs, m_ours, m_theirs, o,
                                    "sub-Q0.15 degrees (expected, not a failure)");
                    }
                    continue;
                }
                why = f_ours != f_theirs ? "the engines disagree on whether a rule fired"
                                         : "difference beyond the tolerance";
            }
            if (why != NULL) {
                st->n_fail++;
                if (!g_quiet && reported++ < MAX_REPORT) {
                    report_case(label, e, ref, &w, in, ours_q, theirs, m_ours, m_theirs, o, why);
                }
                continue;
            }
            if (f_ours) {
                if (err > st->max_err[o]) {
                    worst_k[o] = k;
                }
                st->max_err[o] = err > st->max_err[o] ? err : st->max_err[o];
                st->sum_err[o] += err;
                st->n_err[o]++;
            }
        }
    }
    printf("vs-fuzzylite %-22s %6ld inputs, %5ld default, %3ld sub-Q15,", label, st->n,
           st->n_default, st->n_quant);
    if (st->n_zero_area > 0) {
        printf(" %ld zero-area,", st->n_zero_area);
    }
    printf(" %ld failed;", st->n_fail);
    for (int o = 0; o < no; o++) {
        printf(" out%d max %.5f%% mean %.6f%%", o, 100.0 * st->max_err[o],
               st->n_err[o] ? 100.0 * st->sum_err[o] / (double)st->n_err[o] : 0.0);
    }
    double secs = hio_now() - t0;
    printf(" (of range; tolerance %.2f%%; %.1f s)\n", 100.0 * TOL_FRAC, secs);
    /* Show the worst case when it comes within a fifth of the tolerance. */
    for (int o = 0; o < no; o++) {
        if (!g_quiet && st->max_err[o] > TOL_FRAC / 5) {
            const fx_q16_t *in = &ins[worst_k[o] * ni];
            fx_q16_t ours_q[FZ_MAX_OUTPUTS];
            double din[FZ_MAX_INPUTS], theirs[FZ_MAX_OUTPUTS];
            for (int i = 0; i < ni; i++) {
                din[i] = dbl(in[i]);
            }
            uint32_t m_ours = fz_eval(e, &w, in, ours_q);
            int m_theirs = fl_ref_eval(ref, din, theirs);
            report_case(label, e, ref, &w, in, ours_q, theirs, m_ours, m_theirs, o,
                        "largest difference (within the tolerance)");
        }
    }
    fflush(stdout);
    return st->n_fail;
}

/* fuzzylite at REF_RES against REF_RES_CHECK: how far the reference itself
 * is from converged, as a fraction of each output's range. */
static double resolution_gap(const char *label, const fz_engine_t *e, fl_ref_t *ref,
                             const fx_q16_t *ins, long n)
{
    int ni = e->n_inputs, no = e->n_outputs;
    double worst = 0.0;
    long step = n / N_RES_CHECK > 0 ? n / N_RES_CHECK : 1;
    for (long k = 0; k < n; k += step) {
        double din[FZ_MAX_INPUTS], a[FZ_MAX_OUTPUTS], b[FZ_MAX_OUTPUTS];
        for (int i = 0; i < ni; i++) {
            din[i] = dbl(ins[k * ni + i]);
        }
        assert_int_equal(fl_ref_set_resolution(ref, REF_RES), 0);
        int ma = fl_ref_eval(ref, din, a);
        assert_int_equal(fl_ref_set_resolution(ref, REF_RES_CHECK), 0);
        int mb = fl_ref_eval(ref, din, b);
        assert_true(ma >= 0 && ma == mb);
        for (int o = 0; o < no; o++) {
            if (((ma >> o) & 1) == 0) {
                continue;
            }
            double range = dbl(e->outputs[o].max) - dbl(e->outputs[o].min);
            double g = fabs(a[o] - b[o]) / range;
            worst = g > worst ? g : worst;
        }
    }
    assert_int_equal(fl_ref_set_resolution(ref, REF_RES), 0);
    printf("vs-fuzzylite %-22s reference: |res %d - res %d| <= %.3g of range (tolerance %.3g)\n",
           label, REF_RES, REF_RES_CHECK, worst, TOL_FRAC);
    return worst;
}

/* The whole check for one engine and its FLL; returns the number of
 * (output, input) pairs where no rule fired. */
static long check_engine(const char *label, const fz_engine_t *e, const char *fll)
{
    fl_ref_t *ref = load_ref(label, fll);
    fx_q16_t *ins = NULL;
    long n = make_inputs(e, label, N_RANDOM, &ins);
    stats_t st;
    long fails = compare(label, e, ref, ins, n, &st);
    double gap = resolution_gap(label, e, ref, ins, n);
    free(ins);
    fl_ref_free(ref);
    assert_true(gap <= TOL_FRAC / 100.0);
    if (fails != 0) {
        fail_msg("%s: %ld of %ld evaluations differ from fuzzylite (see above)", label, fails, st.n);
    }
    return st.n_default;
}

/* Zero every rule weight: nothing fires, so every output must be its
 * default, in both engines. Checks rb_write_fll's default values too. */
static void check_defaults(const char *label, const rb_block_t *src)
{
    rb_block_t *b = malloc(sizeof *b);
    assert_non_null(b);
    memcpy(b, src, sizeof *b);
    b->has_weights = 1;
    for (int r = 0; r < b->n_rules; r++) {
        b->rule_weight[r] = 0;
    }
    rb_block_link(b);
    char *fll = block_fll(b, 100);
    fl_ref_t *ref = load_ref(label, fll);
    rng_t r = {seed_of(label) ^ 0xD3FA17ULL};
    fz_work_t w;
    for (int k = 0; k < 200; k++) {
        fx_q16_t in[FZ_MAX_INPUTS], out[FZ_MAX_OUTPUTS];
        double din[FZ_MAX_INPUTS], theirs[FZ_MAX_OUTPUTS];
        for (int i = 0; i < b->n_inputs; i++) {
            in[i] = rand_in(&r, &b->engine.inputs[i]);
            din[i] = dbl(in[i]);
        }
        assert_int_equal(fz_eval(&b->engine, &w, in, out), 0);
        assert_int_equal(fl_ref_eval(ref, din, theirs), 0);
        for (int o = 0; o < b->n_outputs; o++) {
            assert_int_equal(out[o], b->engine.outputs[o].default_value);
            if (!(theirs[o] == dbl(b->engine.outputs[o].default_value))) {
                fail_msg("%s: no rule fires: fuzzylite gives %.9g for output %d, default %.9g",
                         label, theirs[o], o, dbl(b->engine.outputs[o].default_value));
            }
        }
    }
    printf("vs-fuzzylite %-22s no rule fires: both give the defaults (", label);
    for (int o = 0; o < b->n_outputs; o++) {
        printf("%s%s=%g", o ? ", " : "", b->out[o].name, dbl(b->engine.outputs[o].default_value));
    }
    printf(")\n");
    fl_ref_free(ref);
    free(fll);
    free(b);
}

/* Our FLL and rb_write_fll's FLL of the same engine must make fuzzylite
 * compute the same thing. */
static void check_exporter(const char *label, const own_t *o)
{
    rb_block_t *b = block_of(o);
    char *mine = own_fll(&o->e, 100);
    char *theirs = block_fll(b, 100);
    fl_ref_t *ra = load_ref(label, mine);
    fl_ref_t *rb = load_ref(label, theirs);
    fx_q16_t *ins = NULL;
    long n = make_inputs(&o->e, label, N_EXPORT_CHECK, &ins);
    double worst = 0.0;
    for (long k = 0; k < n; k++) {
        double din[FZ_MAX_INPUTS], a[FZ_MAX_OUTPUTS], c[FZ_MAX_OUTPUTS];
        for (int i = 0; i < o->e.n_inputs; i++) {
            din[i] = dbl(ins[k * o->e.n_inputs + i]);
        }
        int ma = fl_ref_eval(ra, din, a), mb = fl_ref_eval(rb, din, c);
        if (ma != mb) {
            fail_msg("%s: rb_write_fll's FLL fires differently (mask %d, ours %d) at input %ld", label,
                     mb, ma, k);
        }
        for (int j = 0; j < o->e.n_outputs; j++) {
            double range = dbl(o->e.outputs[j].max) - dbl(o->e.outputs[j].min);
            double g = fabs(a[j] - c[j]) / range;
            if (isnan(a[j]) != isnan(c[j]) || g > 1e-9) {
                fprintf(stderr, "--- rb_write_fll:\n%s--- ours:\n%s---\n", theirs, mine);
                fail_msg("%s: rb_write_fll's FLL gives %.12g, ours %.12g (output %d, input %ld)",
                         label, c[j], a[j], j, k);
            }
            worst = g > worst ? g : worst;
        }
    }
    printf("vs-fuzzylite %-22s rb_write_fll == independent FLL writer (max diff %.3g of range)\n",
           label, worst);
    free(ins);
    fl_ref_free(ra);
    fl_ref_free(rb);
    free(mine);
    free(theirs);
    free(b);
}

/* ------------------------------------------------------------------ */
/* Tests.                                                              */

static long run_own(own_t *o)
{
    char *fll = own_fll(&o->e, REF_RES);
    long n_default = check_engine(o->name, &o->e, fll);
    free(fll);
    check_exporter(o->name, o);
    free(o);
    return n_default;
}

/* The comparison is not vacuous: an engine whose output term is moved by
 * 2% of the range, or whose default differs, is caught. */
static void test_harness_detects(void **state)
{
    (void)state;
    own_t *o = own_grid9();
    char *fll = own_fll(&o->e, 1000);
    fl_ref_t *ref = load_ref("grid9", fll);
    fx_q16_t *ins = NULL;
    long n = make_inputs(&o->e, "detect", 500, &ins);
    stats_t st;
    g_quiet = 1;
    assert_int_equal(compare("grid9 (as is)", &o->e, ref, ins, n, &st), 0);
    fz_term_t *t = &o->out_terms[0][2]; /* ze: -1 0 0 1 -> -0.92 0.08 0.08 1.08 */
    fx_q16_t dlt = q16_of(0.08);
    assert_int_equal(fz_term_init(t, t->a + dlt, t->b + dlt, t->c + dlt, t->d + dlt, 0), FZ_OK);
    long fails = compare("grid9 (term moved)", &o->e, ref, ins, n, &st);
    g_quiet = 0;
    assert_true(fails > 0);
    free(ins);
    fl_ref_free(ref);
    free(fll);
    free(o);
}

static void test_grid9(void **state)
{
    (void)state;
    run_own(own_grid9());
}

static void test_shoulders_gaps(void **state)
{
    (void)state;
    /* The gaps must really leave outputs to their defaults somewhere. */
    assert_true(run_own(own_shoulders()) > 100);
}

static void test_weights_any(void **state)
{
    (void)state;
    run_own(own_weights());
}

static void test_inputs8(void **state)
{
    (void)state;
    run_own(own_inputs8());
}

/* Random engines: ranges from 1 to 60000 units anywhere in Q15.16, terms
 * with random points (inside, straddling or beyond the range), vertical
 * edges, random open sides, rules with ANY / NONE and weights. */
static int cmp_q16(const void *a, const void *b)
{
    fx_q16_t x = *(const fx_q16_t *)a, y = *(const fx_q16_t *)b;
    return (x > y) - (x < y);
}

static fx_q16_t q16_clamped(double x)
{
    return q16_of(x < -32767.0 ? -32767.0 : (x > 32767.0 ? 32767.0 : x));
}

static void random_var(rng_t *r, fz_var_t *v, fz_term_t *terms)
{
    double span = rng_unit(r) < 0.5 ? 1.0 + 9.0 * rng_unit(r) : 1.0 + 59999.0 * rng_unit(r);
    double lo = -32000.0 + (64000.0 - span) * rng_unit(r);
    v->min = q16_of(lo);
    v->max = q16_of(lo + span);
    v->default_value = q16_clamped(lo + span * (1.5 * rng_unit(r) - 0.25));
    v->n_terms = (uint8_t)(1 + rng_next(r) % 7u);
    v->terms = terms;
    for (uint8_t t = 0; t < v->n_terms; t++) {
        fx_q16_t p[4];
        for (int k = 0; k < 4; k++) {
            p[k] = q16_clamped(lo - span / 4 + 1.5 * span * rng_unit(r));
        }
        qsort(p, 4, sizeof p[0], cmp_q16);
        if (rng_next(r) % 5u == 0u) {
            p[1] = p[0];
        }
        if (rng_next(r) % 5u == 0u) {
            p[3] = p[2];
        }
        uint8_t flags = rng_next(r) % 2u ? 0u : (uint8_t)(rng_next(r) % 4u);
        assert_int_equal(fz_term_init(&terms[t], p[0], p[1], p[2], p[3], flags), FZ_OK);
    }
}

static void test_random_engines(void **state)
{
    (void)state;
    own_t *o = calloc(1, sizeof *o);
    assert_non_null(o);
    rng_t r = {0xA11E9ULL};
    for (int k = 0; k < N_RANDOM_ENGINES; k++) {
        memset(o, 0, sizeof *o);
        snprintf(o->name, sizeof o->name, "random#%d", k);
        uint8_t ni = (uint8_t)(1 + rng_next(&r) % 4u), no = (uint8_t)(1 + rng_next(&r) % 3u);
        uint16_t nr = (uint16_t)(1 + rng_next(&r) % 12u);
        for (uint8_t i = 0; i < ni; i++) {
            random_var(&r, &o->in[i], o->in_terms[i]);
        }
        for (uint8_t j = 0; j < no; j++) {
            random_var(&r, &o->out[j], o->out_terms[j]);
        }
        for (uint16_t q = 0; q < nr; q++) {
            int used = 0, concl = 0;
            for (uint8_t i = 0; i < ni; i++) {
                int any = rng_next(&r) % 3u == 0u && !(i + 1 == ni && used == 0);
                o->rule_in[q * ni + i] = any ? FZ_ANY : (uint8_t)(rng_next(&r) % o->in[i].n_terms);
                used += !any;
            }
            for (uint8_t j = 0; j < no; j++) {
                int none = rng_next(&r) % 4u == 0u && !(j + 1 == no && concl == 0);
                o->rule_out[q * no + j] = none ? FZ_NONE : (uint8_t)(rng_next(&r) % o->out[j].n_terms);
                concl += !none;
            }
            o->rule_weight[q] = (fx_q15_t)(rng_next(&r) % (FX_Q15_ONE + 1u));
        }
        o->e = (fz_engine_t){ni, no, nr, o->in, o->out, o->rule_in, o->rule_out,
                             rng_next(&r) % 2u ? o->rule_weight : NULL, NULL, 0, 0};
        o->e.chain_outputs = fz_chain_outputs(&o->e);
        assert_int_equal(fz_engine_check(&o->e), FZ_OK);
        char *fll = own_fll(&o->e, REF_RES);
        fl_ref_t *ref = load_ref(o->name, fll);
        fx_q16_t *ins = NULL;
        long n = make_inputs(&o->e, o->name, N_RANDOM_ENGINE_IN, &ins);
        stats_t st;
        long fails = compare(o->name, &o->e, ref, ins, n, &st);
        free(ins);
        fl_ref_free(ref);
        free(fll);
        if (fails != 0) {
            fail_msg("%s: %ld evaluations differ from fuzzylite (see above)", o->name, fails);
        }
    }
    free(o);
}

static void check_file(const char *path, int must_exist)
{
    struct stat sb;
    if (stat(path, &sb) != 0) {
        if (must_exist) {
            fail_msg("%s: missing (the shipped rule file)", path);
        }
        return;
    }
    rb_file_t *f = malloc(sizeof *f);
    assert_non_null(f);
    char err[RB_ERR_MAX];
    if (rb_read_fcl_file(path, f, err, sizeof err) != 0) {
        free(f);
        fail_msg("%s", err);
    }
    assert_true(f->n_blocks > 0);
    for (int k = 0; k < f->n_blocks; k++) {
        const rb_block_t *b = &f->block[k];
        char label[200];
        const char *base = strrchr(path, '/');
        snprintf(label, sizeof label, "%s:%s", base ? base + 1 : path, b->name);
        char *fll = block_fll(b, REF_RES);
        check_engine(label, &b->engine, fll);
        free(fll);
        check_defaults(label, b);
    }
    free(f);
}

static void test_expert_fcl(void **state)
{
    (void)state;
    check_file(EXPERT_FCL, 1);
    rb_file_t *f = malloc(sizeof *f);
    assert_non_null(f);
    char err[RB_ERR_MAX];
    assert_int_equal(rb_read_fcl_file(EXPERT_FCL, f, err, sizeof err), 0);
    assert_non_null(rb_find_block(f, "BG"));
    assert_non_null(rb_find_block(f, "BL"));
    assert_non_null(rb_find_block(f, "BR"));
    free(f);
}

static void test_data_fcl(void **state)
{
    (void)state;
    glob_t g;
    int rc = glob(DATA_FCL_GLOB, 0, NULL, &g);
    if (rc == GLOB_NOMATCH) {
        printf("vs-fuzzylite: no files match %s\n", DATA_FCL_GLOB);
        return;
    }
    assert_int_equal(rc, 0);
    for (size_t i = 0; i < g.gl_pathc; i++) {
        check_file(g.gl_pathv[i], 1);
    }
    printf("vs-fuzzylite: %zu files under %s\n", g.gl_pathc, DATA_FCL_GLOB);
    globfree(&g);
}

/* fl_ref's own error handling. */
static void test_fl_ref_errors(void **state)
{
    (void)state;
    char err[512];
    err[0] = '\0';
    assert_null(fl_ref_load_fll("garbage", err, sizeof err));
    assert_non_null(strstr(err, "fuzzylite"));
    /* A rule naming a term that does not exist: fuzzylite only logs it. */
    const char *bad_rule =
        "Engine: x\nInputVariable: a\n  range: 0 1\n  term: A Triangle 0 0.5 1\n"
        "OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n"
        "  default: 0.5\n  term: B Triangle 0 0.5 1\n"
        "RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n"
        "  rule: if a is Q then y is B\n";
    err[0] = '\0';
    assert_null(fl_ref_load_fll(bad_rule, err, sizeof err));
    assert_non_null(strstr(err, "does not load"));
    /* No defuzzifier: not ready. */
    const char *no_defuzz =
        "Engine: x\nInputVariable: a\n  range: 0 1\n  term: A Triangle 0 0.5 1\n"
        "OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  term: B Triangle 0 0.5 1\n"
        "RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n"
        "  rule: if a is A then y is B\n";
    err[0] = '\0';
    assert_null(fl_ref_load_fll(no_defuzz, err, sizeof err));
    assert_non_null(strstr(err, "not ready"));
    /* A good one evaluates; no rule fired gives the default. */
    const char *good =
        "Engine: x\nInputVariable: a\n  range: 0 1\n  term: A Triangle 0 0.25 0.5\n"
        "OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n"
        "  default: 0.75\n  term: B Triangle 0 0.5 1\n"
        "RuleBlock: r\n  conjunction: Minimum\n  implication: Minimum\n"
        "  rule: if a is A then y is B\n";
    fl_ref_t *r = fl_ref_load_fll(good, err, sizeof err);
    assert_non_null(r);
    assert_int_equal(fl_ref_set_resolution(r, 0), -1);
    assert_int_equal(fl_ref_set_resolution(r, 1000), 0);
    double in = 0.25, out = 0;
    assert_int_equal(fl_ref_eval(r, &in, &out), 1);
    assert_true(fabs(out - 0.5) < 1e-9);
    in = 0.9;
    assert_int_equal(fl_ref_eval(r, &in, &out), 0);
    assert_true(out == 0.75);
    assert_true(fl_ref_output_default(r, 0) == 0.75);
    char *text = fl_ref_to_fll(r);
    assert_non_null(text);
    assert_non_null(strstr(text, "Centroid 1000"));
    free(text);
    fl_ref_free(r);
}

/* An output set of zero area inside the output's range (a term beyond the
 * range, or a zero-width spike) is "no value" for both engines, but they
 * say it differently: fz_eval takes the DEFAULT and clears the output's
 * bit; fuzzylite's set is not empty, so it defuzzifies 0/0 and gives NaN
 * (its default applies only to an empty set). A known, documented
 * difference, pinned down here. */
static void test_zero_area_set(void **state)
{
    (void)state;
    static const vdef_t in[1] = {
        {0, 10, 0, 2, {{0, 0, 2, 4, 0}, {6, 8, 10, 10, 0}}},
    };
    static const vdef_t out[1] = {
        {0, 10, 3, 2, {{12, 13, 13, 14, 0}, {5, 5, 5, 5, 0}}},
    };
    own_t *o = own_build("zero_area", 1, in, 1, out, "0 > 0; 1 > 1");
    char *fll = own_fll(&o->e, 1000);
    fl_ref_t *ref = load_ref("zero_area", fll);
    static const double xs[] = {1.0, 9.0};
    for (size_t k = 0; k < sizeof xs / sizeof xs[0]; k++) {
        fx_q16_t qin = q16_of(xs[k]), qout = 0;
        fz_work_t w;
        double theirs = 0;
        assert_int_equal(fz_eval(&o->e, &w, &qin, &qout), 0);
        assert_int_equal(qout, o->e.outputs[0].default_value);
        assert_int_equal(fl_ref_eval(ref, &xs[k], &theirs), 1);
        assert_true(isnan(theirs));
    }
    printf("vs-fuzzylite zero-area output set: ours DEFAULT (not fired), fuzzylite NaN (fired)\n");
    fl_ref_free(ref);
    free(fll);
    free(o);
}

/* The fuzzylite 6.0 behaviours rb_write_fll and these comparisons rely on,
 * pinned down (see the report in fl_ref.h). */
static fl_ref_t *probe_engine(const char *aterm, const char *lock_in, const char *lock_out,
                              const char *dflt)
{
    char fll[2048], err[512];
    snprintf(fll, sizeof fll,
             "Engine: probe\n"
             "InputVariable: x\n  enabled: true\n  range: 0 10\n  lock-range: %s\n"
             "  term: A %s\n  term: B Triangle 4 5 6\n"
             "OutputVariable: y\n  enabled: true\n  range: 0 10\n  lock-range: %s\n"
             "  aggregation: Maximum\n  defuzzifier: Centroid 1000\n%s"
             "  lock-previous: false\n"
             "  term: L Trapezoid 0 0 2 4\n  term: H Trapezoid 6 8 10 10\n"
             "RuleBlock: r\n  enabled: true\n  conjunction: Minimum\n  disjunction: Maximum\n"
             "  implication: Minimum\n  activation: General\n"
             "  rule: if x is A then y is H\n  rule: if x is B then y is L with 0\n",
             lock_in, aterm, lock_out, dflt);
    fl_ref_t *r = fl_ref_load_fll(fll, err, sizeof err);
    if (r == NULL) {
        fail_msg("probe engine: %s", err);
    }
    return r;
}

static void test_fuzzylite_behaviour(void **state)
{
    (void)state;
    /* Shoulders: -inf / inf vertices give 1 beyond the last finite point,
     * also outside the variable's range and at +-inf. */
    fl_ref_t *r = probe_engine("Trapezoid -inf -inf 1 2", "false", "false", "");
    assert_true(fl_ref_input_membership(r, 0, 0, -5.0) == 1.0);
    assert_true(fl_ref_input_membership(r, 0, 0, -INFINITY) == 1.0);
    assert_true(fl_ref_input_membership(r, 0, 0, 1.5) == 0.5);
    assert_true(fl_ref_input_membership(r, 0, 0, 2.0) == 0.0);
    assert_true(fl_ref_input_membership(r, 0, 0, INFINITY) == 0.0);
    fl_ref_free(r);
    r = probe_engine("Trapezoid -inf 0 1 2", "false", "false", ""); /* rb_write_fll's form */
    assert_true(fl_ref_input_membership(r, 0, 0, -5.0) == 1.0);
    assert_true(fl_ref_input_membership(r, 0, 0, 1.5) == 0.5);
    fl_ref_free(r);
    r = probe_engine("Trapezoid 7 8 9 inf", "false", "false", "");
    assert_true(fl_ref_input_membership(r, 0, 0, 7.5) == 0.5);
    assert_true(fl_ref_input_membership(r, 0, 0, 15.0) == 1.0);
    assert_true(fl_ref_input_membership(r, 0, 0, INFINITY) == 1.0);
    fl_ref_free(r);
    /* A vertical edge (a == b) is 1 at a, 0 just below. */
    r = probe_engine("Trapezoid 1 1 2 3", "false", "false", "");
    assert_true(fl_ref_input_membership(r, 0, 0, 1.0) == 1.0);
    assert_true(fl_ref_input_membership(r, 0, 0, 1.0 - 1.0 / 65536) == 0.0);
    fl_ref_free(r);
    /* Ramp: a shoulder too, but a vertical Ramp (start == end) is 0
     * everywhere, so it cannot stand for a step. */
    r = probe_engine("Ramp 7 8", "false", "false", "");
    assert_true(fl_ref_input_membership(r, 0, 0, 7.5) == 0.5);
    assert_true(fl_ref_input_membership(r, 0, 0, 15.0) == 1.0);
    fl_ref_free(r);
    r = probe_engine("Ramp 8 8", "false", "false", "");
    assert_true(fl_ref_input_membership(r, 0, 0, 9.0) == 0.0);
    assert_true(fl_ref_input_membership(r, 0, 0, 7.0) == 0.0);
    fl_ref_free(r);
    /* No rule fires (and a weight of 0 never fires): the default; NaN when
     * the FLL gives none. */
    double in, out;
    r = probe_engine("Trapezoid 7 8 9 9", "false", "false", "");
    in = 5.0;
    assert_int_equal(fl_ref_eval(r, &in, &out), 0);
    assert_true(isnan(out));
    fl_ref_free(r);
    r = probe_engine("Trapezoid 7 8 9 9", "false", "false", "  default: 20\n");
    assert_int_equal(fl_ref_eval(r, &in, &out), 0);
    assert_true(out == 20.0); /* not clamped without lock-range */
    in = 8.5;
    assert_int_equal(fl_ref_eval(r, &in, &out), 1);
    assert_true(out > 8.0 && out < 9.0);
    fl_ref_free(r);
    /* lock-range on the output clamps the default too; on the input it
     * clamps the value before fuzzification (12 -> 10, outside A). */
    r = probe_engine("Trapezoid 7 8 inf inf", "true", "true", "  default: 20\n");
    in = 5.0;
    assert_int_equal(fl_ref_eval(r, &in, &out), 0);
    assert_true(out == 10.0);
    fl_ref_free(r);
    r = probe_engine("Trapezoid 9 9.5 10 10.5", "true", "false", "  default: 1\n");
    in = 12.0; /* clamped to 10: degree 1 */
    assert_int_equal(fl_ref_eval(r, &in, &out), 1);
    fl_ref_free(r);
    r = probe_engine("Trapezoid 9 9.5 10 10.5", "false", "false", "  default: 1\n");
    assert_int_equal(fl_ref_eval(r, &in, &out), 0); /* 12 as it is: degree 0 */
    assert_true(out == 1.0);
    fl_ref_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fl_ref_errors),
        cmocka_unit_test(test_fuzzylite_behaviour),
        cmocka_unit_test(test_zero_area_set),
        cmocka_unit_test(test_harness_detects),
        cmocka_unit_test(test_grid9),
        cmocka_unit_test(test_shoulders_gaps),
        cmocka_unit_test(test_weights_any),
        cmocka_unit_test(test_inputs8),
        cmocka_unit_test(test_random_engines),
        cmocka_unit_test(test_expert_fcl),
        cmocka_unit_test(test_data_fcl),
    };
    /* VS_FUZZYLITE_FILTER=test_data_fcl runs one test (while debugging). */
    const char *filter = getenv("VS_FUZZYLITE_FILTER");
    if (filter != NULL && *filter != '\0') {
        cmocka_set_test_filter(filter);
    }
    return cmocka_run_group_tests_name("vs_fuzzylite", tests, NULL, NULL);
}
