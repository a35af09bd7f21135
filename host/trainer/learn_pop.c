/* learn_pop.c: the population file's writer and reader (learn_pop.h,
 * docs/trainer.md; the classifier system's section is docs/lcs.md's format). */
#include <ctype.h>
#include <float.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/num.h"
#include "host/rules/rb_util.h"
#include "host/simulator/world_gen_spec.h"
#include "host/trainer/learn_pop.h"
#include "host/trainer/learn_suite.h"

uint8_t learn_pop_width(uint8_t n_terms)
{
    uint8_t w = 0;
    while (w < 8 && (1u << w) < n_terms) {
        w++;
    }
    return w;
}

/* ---- writing ---------------------------------------------------------- */

static void put_bits(FILE *f, uint32_t v, unsigned n)
{
    if (n == 0) {
        fputc('-', f);
        return;
    }
    for (unsigned i = n; i-- > 0;) {
        fputc((v >> i) & 1u ? '1' : '0', f);
    }
}

static double q16d(fx_q16_t v)
{
    return (double)v / 65536.0;
}

/* The term indices of a string of fields. */
static void fields_of(uint32_t bits, const uint8_t *terms, uint8_t n, uint8_t *out)
{
    unsigned shift = 0;
    for (uint8_t i = n; i-- > 0;) {
        uint8_t w = learn_pop_width(terms[i]);
        out[i] = w == 0 ? 0 : (uint8_t)((bits >> shift) & ((1u << w) - 1u));
        shift += w;
    }
}

static unsigned n_bits(const uint8_t *terms, uint8_t n)
{
    unsigned b = 0;
    for (uint8_t i = 0; i < n; i++) {
        b += learn_pop_width(terms[i]);
    }
    return b;
}

static void write_counters(FILE *f, const learn_lcs_state_t *s)
{
    fprintf(f, "rng %016" PRIx64 "\n", s->rng.state);
    fprintf(f, "steps %" PRIu32 "\n", s->run.steps);
    fprintf(f, "since_ga %" PRIu32 "\n", s->run.since_ga);
    fprintf(f, "since_progress %" PRIu32 "\n", s->run.since_progress);
    fprintf(f, "best_goal_dist_m %.6f\n", q16d(s->run.best_goal_dist_m));
    fprintf(f, "have_best %u\n", (unsigned)s->run.have_best);
    fprintf(f, "ga_runs %" PRIu32 "\n", s->run.ga_runs);
}

static void write_classifiers(FILE *f, const learn_pop_t *p, const learn_lcs_state_t *s,
                              const rb_block_t *names)
{
    unsigned ib = n_bits(p->in_terms, p->n_in), ob = n_bits(p->out_terms, p->n_out);
    fprintf(f, "classifiers %" PRIu32 "\n", s->n);
    for (uint32_t i = 0; i < s->n; i++) {
        const lcs_classifier_t *c = &s->pop[i];
        put_bits(f, c->cond, ib);
        fputc(' ', f);
        put_bits(f, c->msg, ob);
        fprintf(f, " %.6f", q16d(c->strength));
        if (names != NULL && names->n_inputs == p->n_in && names->n_outputs == p->n_out) {
            uint8_t ti[FZ_MAX_INPUTS], to[FZ_MAX_OUTPUTS];
            fields_of(c->cond, p->in_terms, p->n_in, ti);
            fields_of(c->msg, p->out_terms, p->n_out, to);
            fputs("  #", f);
            for (uint8_t k = 0; k < p->n_in; k++) {
                fprintf(f, " %s", ti[k] < names->in[k].var.n_terms ? names->in[k].term_name[ti[k]] : "?");
            }
            fputs(" ->", f);
            for (uint8_t k = 0; k < p->n_out; k++) {
                fprintf(f, " %s",
                        to[k] < names->out[k].var.n_terms ? names->out[k].term_name[to[k]] : "?");
            }
        }
        fputc('\n', f);
    }
    fputs("end\n", f);
}

/* The classifier system's section (docs/lcs.md's format). */
static void write_lcs(FILE *f, const learn_pop_t *p, const rb_block_t *names)
{
    const lcs_def_t *d = &p->def.lcs;
    fputs("# fgctl population file: the whole state of a learning run (docs/trainer.md)\n", f);
    fputs("fgctl-lcs 1\n", f);
    fprintf(f, "base %s\n", learn_base_name(p->base));
    fprintf(f, "shape %u", (unsigned)p->n_in);
    for (uint8_t i = 0; i < p->n_in; i++) {
        fprintf(f, " %u", (unsigned)p->in_terms[i]);
    }
    fprintf(f, " %u", (unsigned)p->n_out);
    for (uint8_t o = 0; o < p->n_out; o++) {
        fprintf(f, " %u", (unsigned)p->out_terms[o]);
    }
    fputs("  # inputs and their term counts, outputs and theirs\n", f);
    fprintf(f, "per_antecedent %u\n", (unsigned)d->per_antecedent);
    fprintf(f, "seed_copies %u\n", (unsigned)d->seed_copies);
    fprintf(f, "initial_strength %.6f\n", q16d(d->initial_strength));
    fprintf(f, "f_bid %" PRIu32 "  # %.9g\n", d->f_bid, (double)d->f_bid / LCS_RATE_ONE);
    fprintf(f, "bid_noise %.6f\n", q16d(d->bid_noise));
    fprintf(f, "life_tax %" PRIu32 "  # %.9g\n", d->life_tax, (double)d->life_tax / LCS_RATE_ONE);
    if (d->payment == LCS_PAY_BUCKET) {
        fprintf(f, "payment bucket %.6f  # the discount\n", q16d(d->discount));
    } else {
        fprintf(f, "payment %s\n", d->payment == LCS_PAY_NONE ? "none" : "match_set");
    }
    fprintf(f, "n_gen %" PRIu32 "\n", d->n_gen);
    fprintf(f, "ga_offspring %u\n", (unsigned)d->ga_offspring);
    fprintf(f, "p_crossover %.6f\n", q16d(d->p_crossover));
    fprintf(f, "p_mutation %.6f\n", q16d(d->p_mutation));
    fprintf(f, "p_mutation_raised %.6f\n", q16d(d->p_mutation_raised));
    fprintf(f, "replace %s%s\n", d->replace == LCS_REPLACE_GLOBAL ? "global" : "niche",
            d->ga_scope == LCS_GA_FIRED ? " fired" : "");
    fprintf(f, "ga_after_collision %u\n", (unsigned)d->ga_after_collision);
    fprintf(f, "no_progress_steps %" PRIu32 "\n", d->no_progress_steps);
    fprintf(f, "progress_margin_m %.6f\n", q16d(d->progress_margin_m));
    fprintf(f, "seed %" PRIu32 "\n", d->seed);
    write_counters(f, &p->now);
    write_classifiers(f, p, &p->now, names);
}

/* The trainer's section: the world, the rule file, the settings, the figures. */
static void write_trainer(FILE *f, const learn_pop_t *p)
{
    const learn_def_t *e = &p->def;
    fputs("trainer 1\n", f);
    fprintf(f, "world %s\n", p->world);
    fprintf(f, "world_hash %016" PRIx64 "\n", p->world_hash);
    fprintf(f, "robot %d\n", p->robot + 1);
    fprintf(f, "rules %s\n", p->rules);
    fprintf(f, "rules_hash %016" PRIx64 "\n", p->rules_hash);
    fprintf(f, "episodes %" PRIu32 "\n", e->episodes);
    fprintf(f, "time_limit %.17g\n", e->time_limit);
    fprintf(f, "control_dt %.17g\n", e->control_dt);
    fprintf(f, "jitter_m %.17g\n", e->jitter_m);
    fprintf(f, "jitter_deg %.17g\n", e->jitter_deg);
    fprintf(f, "shaping %d\n", e->shaping);
    fprintf(f, "danger_m %.6f\n", q16d(e->danger_m));
    fprintf(f, "goal_reward %.6f\n", q16d(e->reward.goal_reward));
    fprintf(f, "min_progress_m %.6f\n", q16d(e->reward.min_progress_m));
    fprintf(f, "wall_reward %.6f\n", q16d(e->reward.wall_reward));
    fprintf(f, "wall_near_m %.6f\n", q16d(e->reward.wall_near_m));
    fprintf(f, "wall_far_m %.6f\n", q16d(e->reward.wall_far_m));
    fprintf(f, "forward_min %.6f\n", q16d(e->reward.forward_min));
    fprintf(f, "speed_weight %.6f\n", q16d(e->reward.speed_weight));
    fprintf(f, "check_every %" PRIu32 "\n", e->check_every);
    fprintf(f, "check_episodes %" PRIu32 "\n", e->check_episodes);
    fprintf(f, "check %s\n", learn_check_name(e->check));
    fprintf(f, "keep_best %d\n", e->keep_best ? 1 : 0);
    fprintf(f, "episode %" PRIu32 "  # episodes completed\n", p->stats.episode);
    fprintf(f, "episode_step %" PRIu32 "  # steps of the next one done\n", p->stats.episode_step);
    fprintf(f, "total_steps %" PRIu64 "\n", p->stats.steps);
    fprintf(f, "successes %" PRIu32 "\n", p->stats.successes);
    fprintf(f, "collisions %" PRIu32 "\n", p->stats.collisions);
    fprintf(f, "reward_q16 %" PRId64 "  # %.3f\n", p->stats.reward, (double)p->stats.reward / 65536.0);
    fprintf(f, "best_checked %d\n", p->best.have ? 1 : 0);
    fprintf(f, "best_episode %" PRIu32 "\n", p->best.episode);
    fprintf(f, "best_successes %" PRIu32 "\n", p->best.successes);
    fprintf(f, "best_reward_q16 %" PRId64 "\n", p->best.reward);
    fputs("end\n", f);
}

/* The best rules checked, one message per antecedent. */
static void write_best(FILE *f, const learn_pop_t *p, const rb_block_t *names)
{
    uint32_t n_ante = 1;
    for (uint8_t i = 0; i < p->n_in; i++) {
        n_ante *= p->in_terms[i];
    }
    unsigned ib = n_bits(p->in_terms, p->n_in), ob = n_bits(p->out_terms, p->n_out);
    fprintf(f, "best_rules %" PRIu32 "  # the best rules checked, one per antecedent\n", n_ante);
    for (uint32_t a = 0; a < n_ante; a++) {
        uint8_t ti[FZ_MAX_INPUTS];
        uint32_t rest = a, cond = 0;
        for (uint8_t k = p->n_in; k-- > 0;) {
            ti[k] = (uint8_t)(rest % p->in_terms[k]);
            rest /= p->in_terms[k];
        }
        for (uint8_t k = 0; k < p->n_in; k++) {
            cond = (cond << learn_pop_width(p->in_terms[k])) | ti[k];
        }
        uint32_t msg = 0;
        const uint8_t *to = &p->best.rule_out[a * p->n_out];
        for (uint8_t k = 0; k < p->n_out; k++) {
            msg = (msg << learn_pop_width(p->out_terms[k])) | to[k];
        }
        put_bits(f, cond, ib);
        fputc(' ', f);
        put_bits(f, msg, ob);
        if (names != NULL && names->n_inputs == p->n_in && names->n_outputs == p->n_out) {
            fputs("  #", f);
            for (uint8_t k = 0; k < p->n_in; k++) {
                fprintf(f, " %s", names->in[k].term_name[ti[k]]);
            }
            fputs(" ->", f);
            for (uint8_t k = 0; k < p->n_out; k++) {
                fprintf(f, " %s", to[k] < names->out[k].var.n_terms ? names->out[k].term_name[to[k]] : "?");
            }
        }
        fputc('\n', f);
    }
    fputs("end\n", f);
}

int learn_pop_write(FILE *f, const learn_pop_t *p, const rb_block_t *names)
{
    write_lcs(f, p, names);
    write_trainer(f, p);
    if (p->best.have) {
        write_best(f, p, names);
    }
    if (p->have_start) {
        fprintf(f, "episode_start  # the classifier system as episode %" PRIu32
                   " began: resuming replays its first %" PRIu32 " steps from here\n",
                p->stats.episode + 1u, p->stats.episode_step);
        write_counters(f, &p->start);
        fprintf(f, "reward_q16 %" PRId64 "\n", p->start.reward);
        write_classifiers(f, p, &p->start, names);
    }
    return fflush(f) != 0 || ferror(f) ? -1 : 0;
}

/* ---- reading ---------------------------------------------------------- */

#define MAX_TOK 24

typedef struct {
    const char *name;
    const char *p;      /* the rest of the text */
    int line;
    char buf[512];      /* the current line, tokenised in place */
    char *tok[MAX_TOK];
    int n_tok;
    char *err;
    size_t errlen;
} rd_t;

static int rd_fail(rd_t *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int rd_fail(rd_t *r, const char *fmt, ...)
{
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    rb_errf(r->err, r->errlen, "%s:%d: %s", r->name, r->line, msg);
    return -1;
}

/* The next line with something on it (comments stripped), tokenised. 0, or
 * -1 at the end of the text. */
static int rd_next(rd_t *r)
{
    for (;;) {
        if (*r->p == '\0') {
            r->line++;
            r->n_tok = 0;
            return -1;
        }
        const char *e = strchr(r->p, '\n');
        size_t n = e ? (size_t)(e - r->p) : strlen(r->p);
        r->line++;
        if (n >= sizeof r->buf) {
            rd_fail(r, "line too long, expected at most %zu characters", sizeof r->buf - 1);
            r->p += n + (e ? 1 : 0);
            r->n_tok = -1;
            return 0;
        }
        memcpy(r->buf, r->p, n);
        r->buf[n] = '\0';
        r->p += n + (e ? 1 : 0);
        char *hash = strchr(r->buf, '#');
        if (hash != NULL) {
            *hash = '\0';
        }
        r->n_tok = 0;
        char *s = r->buf;
        for (;;) {
            while (*s != '\0' && isspace((unsigned char)*s)) {
                s++;
            }
            if (*s == '\0') {
                break;
            }
            if (r->n_tok == MAX_TOK) {
                r->n_tok = -2;
                break;
            }
            r->tok[r->n_tok++] = s;
            while (*s != '\0' && !isspace((unsigned char)*s)) {
                s++;
            }
            if (*s != '\0') {
                *s++ = '\0';
            }
        }
        if (r->n_tok != 0) {
            return 0;
        }
    }
}

/* The next line must be `kw` and n_args values. */
static int rd_kw(rd_t *r, const char *kw, int n_args, const char *what)
{
    int at_end = rd_next(r) != 0;
    if (r->n_tok == -1) {
        return -1;
    }
    if (at_end) {
        return rd_fail(r, "the file ends, expected '%s %s'", kw, what);
    }
    if (r->n_tok < 0) {
        return rd_fail(r, "too many words, expected '%s %s'", kw, what);
    }
    if (strcmp(r->tok[0], kw) != 0) {
        return rd_fail(r, "'%s', expected '%s %s'", r->tok[0], kw, what);
    }
    if (r->n_tok != n_args + 1) {
        return rd_fail(r, "%s: %d values, expected %d (%s)", kw, r->n_tok - 1, n_args, what);
    }
    return 0;
}

static int rd_u64(rd_t *r, const char *kw, uint64_t max, uint64_t *out)
{
    if (rd_kw(r, kw, 1, "N") != 0) {
        return -1;
    }
    const char *s = r->tok[1];
    uint64_t v;
    if (num_u64(s, 0, max, &v) != 0) {
        return rd_fail(r, "%s '%s': expected an integer from 0 to %llu", kw, s,
                       (unsigned long long)max);
    }
    *out = v;
    return 0;
}

static int rd_u32(rd_t *r, const char *kw, uint32_t min, uint32_t max, uint32_t *out)
{
    uint64_t v = 0;
    if (rd_u64(r, kw, max, &v) != 0) {
        return -1;
    }
    if (v < min) {
        return rd_fail(r, "%s %llu: expected %u to %u", kw, (unsigned long long)v, min, max);
    }
    *out = (uint32_t)v;
    return 0;
}

static int rd_i64(rd_t *r, const char *kw, int64_t *out)
{
    if (rd_kw(r, kw, 1, "N") != 0) {
        return -1;
    }
    const char *s = r->tok[1];
    int64_t v;
    if (num_i64(s, INT64_MIN, INT64_MAX, &v) != 0) {
        return rd_fail(r, "%s '%s': expected an integer", kw, s);
    }
    *out = v;
    return 0;
}

static int parse_q16(const char *s, fx_q16_t *out)
{
    double v;
    if (num_double(s, -DBL_MAX, DBL_MAX, &v) != 0) {
        return -1;
    }
    return rb_q16_from_double(v, out);
}

static int rd_q16(rd_t *r, const char *kw, double min, double max, fx_q16_t *out)
{
    if (rd_kw(r, kw, 1, "X") != 0) {
        return -1;
    }
    if (parse_q16(r->tok[1], out) != 0 || q16d(*out) < min || q16d(*out) > max) {
        return rd_fail(r, "%s '%s': expected a number from %g to %g", kw, r->tok[1], min, max);
    }
    return 0;
}

static int rd_double(rd_t *r, const char *kw, double min, double max, double *out)
{
    if (rd_kw(r, kw, 1, "X") != 0) {
        return -1;
    }
    double v;
    if (num_double(r->tok[1], min, max, &v) != 0) {
        return rd_fail(r, "%s '%s': expected a number from %g to %g", kw, r->tok[1], min, max);
    }
    *out = v;
    return 0;
}

static int rd_hex(rd_t *r, const char *kw, uint64_t *out)
{
    if (rd_kw(r, kw, 1, "HEX") != 0) {
        return -1;
    }
    const char *s = r->tok[1];
    uint64_t v;
    if (strlen(s) != 16 || num_hex64(s, &v) != 0) {
        return rd_fail(r, "%s '%s': expected 16 hexadecimal digits", kw, s);
    }
    *out = v;
    return 0;
}

/* check train | val | suite */
static int rd_check(rd_t *r, learn_check_t *out)
{
    if (rd_kw(r, "check", 1, "train") != 0) {
        return -1;
    }
    for (int k = LEARN_CHECK_TRAIN; k <= LEARN_CHECK_SUITE; k++) {
        if (strcmp(r->tok[1], learn_check_name((learn_check_t)k)) == 0) {
            *out = (learn_check_t)k;
            return 0;
        }
    }
    return rd_fail(r, "check '%s': expected train, val or suite", r->tok[1]);
}

/* replace niche | global, then "fired" when the GA's parents are the
 * step's match sets (the word absent: the whole population, as in files
 * written before it existed) */
static int rd_replace(rd_t *r, lcs_def_t *d)
{
    const char *what = "niche or global, then optionally fired";
    int at_end = rd_next(r) != 0;
    if (r->n_tok == -1) {
        return -1;
    }
    if (at_end) {
        return rd_fail(r, "the file ends, expected 'replace %s'", what);
    }
    if (r->n_tok < 0 || strcmp(r->tok[0], "replace") != 0) {
        return rd_fail(r, "'%s', expected 'replace %s'", r->n_tok > 0 ? r->tok[0] : "?", what);
    }
    int global = r->n_tok >= 2 && strcmp(r->tok[1], "global") == 0;
    int niche = r->n_tok >= 2 && strcmp(r->tok[1], "niche") == 0;
    int fired = r->n_tok == 3 && strcmp(r->tok[2], "fired") == 0;
    if ((!global && !niche) || (r->n_tok != 2 && !fired)) {
        return rd_fail(r, "replace '%s%s%s': expected %s", r->n_tok > 1 ? r->tok[1] : "",
                       r->n_tok > 2 ? " " : "", r->n_tok > 2 ? r->tok[2] : "", what);
    }
    d->replace = global ? LCS_REPLACE_GLOBAL : LCS_REPLACE_NICHE;
    d->ga_scope = fired ? LCS_GA_FIRED : LCS_GA_ALL;
    return 0;
}

/* payment match_set | none | bucket GAMMA */
static int rd_payment(rd_t *r, lcs_def_t *d)
{
    const char *what = "match_set, none or bucket GAMMA";
    int at_end = rd_next(r) != 0;
    if (r->n_tok == -1) {
        return -1;
    }
    if (at_end) {
        return rd_fail(r, "the file ends, expected 'payment %s'", what);
    }
    if (r->n_tok < 0 || strcmp(r->tok[0], "payment") != 0) {
        return rd_fail(r, "'%s', expected 'payment %s'", r->n_tok > 0 ? r->tok[0] : "?", what);
    }
    if (r->n_tok == 2 && strcmp(r->tok[1], "match_set") == 0) {
        d->payment = LCS_PAY_MATCH_SET;
    } else if (r->n_tok == 2 && strcmp(r->tok[1], "none") == 0) {
        d->payment = LCS_PAY_NONE;
    } else if (r->n_tok == 3 && strcmp(r->tok[1], "bucket") == 0) {
        d->payment = LCS_PAY_BUCKET;
        if (parse_q16(r->tok[2], &d->discount) != 0 || d->discount < 0 ||
            d->discount > FX_Q16_ONE) {
            return rd_fail(r, "payment bucket '%s': expected a discount from 0 to 1", r->tok[2]);
        }
    } else {
        return rd_fail(r, "payment '%s': expected %s", r->n_tok > 1 ? r->tok[1] : "", what);
    }
    return 0;
}

static int rd_rest(rd_t *r, const char *kw, char *out, size_t n)
{
    if (rd_next(r) != 0 || r->n_tok < 2 || strcmp(r->tok[0], kw) != 0) {
        if (r->n_tok == -1) {
            return -1;
        }
        return rd_fail(r, "expected '%s NAME'", kw);
    }
    if (r->n_tok != 2) {
        return rd_fail(r, "%s: a name with spaces, expected one word", kw);
    }
    if (strlen(r->tok[1]) >= n) {
        return rd_fail(r, "%s: too long, expected at most %zu characters", kw, n - 1);
    }
    snprintf(out, n, "%s", r->tok[1]);
    return 0;
}

/* A string of fields as bits: n characters 0/1 ("-" for none). */
static int parse_bits(const char *s, unsigned n, uint32_t *out)
{
    if (n == 0) {
        *out = 0;
        return strcmp(s, "-") == 0 ? 0 : -1;
    }
    if (strlen(s) != n) {
        return -1;
    }
    uint32_t v = 0;
    for (unsigned i = 0; i < n; i++) {
        if (s[i] != '0' && s[i] != '1') {
            return -1;
        }
        v = (v << 1) | (uint32_t)(s[i] - '0');
    }
    *out = v;
    return 0;
}

static int rd_counters(rd_t *r, learn_lcs_state_t *s)
{
    uint64_t h;
    uint32_t v;
    if (rd_hex(r, "rng", &h) != 0) {
        return -1;
    }
    s->rng.state = h;
    if (rd_u32(r, "steps", 0, UINT32_MAX, &s->run.steps) != 0 ||
        rd_u32(r, "since_ga", 0, UINT32_MAX, &s->run.since_ga) != 0 ||
        rd_u32(r, "since_progress", 0, UINT32_MAX, &s->run.since_progress) != 0 ||
        rd_q16(r, "best_goal_dist_m", 0, 32767, &s->run.best_goal_dist_m) != 0 ||
        rd_u32(r, "have_best", 0, 1, &v) != 0) {
        return -1;
    }
    s->run.have_best = (uint8_t)v;
    s->run.auction_valid = 0;
    return rd_u32(r, "ga_runs", 0, UINT32_MAX, &s->run.ga_runs);
}

static int rd_classifiers(rd_t *r, const learn_pop_t *p, learn_lcs_state_t *s)
{
    uint32_t n = 0;
    if (rd_u32(r, "classifiers", 1, LEARN_MAX_POP, &n) != 0) {
        return -1;
    }
    s->n = n;
    s->pop = calloc(n, sizeof *s->pop);
    if (s->pop == NULL) {
        return rd_fail(r, "out of memory");
    }
    unsigned ib = n_bits(p->in_terms, p->n_in), ob = n_bits(p->out_terms, p->n_out);
    uint32_t n_ante = 1;
    for (uint8_t i = 0; i < p->n_in; i++) {
        n_ante *= p->in_terms[i];
    }
    int64_t prev = -1;
    for (uint32_t i = 0; i < n; i++) {
        int at_end = rd_next(r) != 0;
        if (r->n_tok == -1) {
            return -1;
        }
        if (at_end) {
            return rd_fail(r, "the file ends after %u of %u classifiers", (unsigned)i,
                           (unsigned)n);
        }
        if (r->n_tok != 3) {
            return rd_fail(r, "classifier %u: expected 'ANTECEDENT-BITS MESSAGE-BITS STRENGTH'",
                           (unsigned)i + 1);
        }
        lcs_classifier_t *c = &s->pop[i];
        uint32_t cond, msg;
        if (parse_bits(r->tok[0], ib, &cond) != 0) {
            return rd_fail(r, "antecedent '%s': expected %u binary digits", r->tok[0], ib);
        }
        if (parse_bits(r->tok[1], ob, &msg) != 0) {
            return rd_fail(r, "message '%s': expected %u binary digits", r->tok[1], ob);
        }
        uint8_t ti[FZ_MAX_INPUTS], to[FZ_MAX_OUTPUTS];
        fields_of(cond, p->in_terms, p->n_in, ti);
        fields_of(msg, p->out_terms, p->n_out, to);
        int64_t index = 0;
        for (uint8_t k = 0; k < p->n_in; k++) {
            if (ti[k] >= p->in_terms[k]) {
                return rd_fail(r, "antecedent '%s': input %u has term %u, expected below %u",
                               r->tok[0], (unsigned)k + 1, (unsigned)ti[k],
                               (unsigned)p->in_terms[k]);
            }
            index = index * p->in_terms[k] + ti[k];
        }
        for (uint8_t k = 0; k < p->n_out; k++) {
            if (to[k] >= p->out_terms[k]) {
                return rd_fail(r, "message '%s': output %u has term %u, expected below %u",
                               r->tok[1], (unsigned)k + 1, (unsigned)to[k],
                               (unsigned)p->out_terms[k]);
            }
        }
        if (index != prev && index != prev + 1) {
            return rd_fail(r, "antecedent '%s' (number %lld) after number %lld: expected the "
                              "classifiers sorted by antecedent, every antecedent present",
                           r->tok[0], (long long)index, (long long)prev);
        }
        prev = index;
        if (parse_q16(r->tok[2], &c->strength) != 0 || c->strength < 0 ||
            c->strength > LCS_STRENGTH_MAX) {
            return rd_fail(r, "strength '%s': expected a number from 0 to %g", r->tok[2],
                           q16d(LCS_STRENGTH_MAX));
        }
        c->cond = cond;
        c->msg = (uint16_t)msg;
        c->flags = 0;
        c->reserved = 0;
    }
    if (rd_kw(r, "end", 0, "") != 0) {
        return -1;
    }
    if (prev + 1 != (int64_t)n_ante) {
        return rd_fail(r, "the classifiers cover antecedents 0..%lld, expected all %u",
                       (long long)prev, (unsigned)n_ante);
    }
    return 0;
}

/* best_rules N, then one 'ANTECEDENT-BITS MESSAGE-BITS' line per antecedent
 * in order, then end. */
static int rd_best(rd_t *r, learn_pop_t *p)
{
    uint32_t n_ante = 1;
    for (uint8_t i = 0; i < p->n_in; i++) {
        n_ante *= p->in_terms[i];
    }
    uint32_t n = 0;
    if (rd_u32(r, "best_rules", n_ante, n_ante, &n) != 0) {
        return -1;
    }
    unsigned ib = n_bits(p->in_terms, p->n_in), ob = n_bits(p->out_terms, p->n_out);
    for (uint32_t a = 0; a < n; a++) {
        int at_end = rd_next(r) != 0;
        if (r->n_tok == -1) {
            return -1;
        }
        if (at_end) {
            return rd_fail(r, "the file ends after %u of %u best rules", (unsigned)a, (unsigned)n);
        }
        uint32_t cond, msg;
        if (r->n_tok != 2 || parse_bits(r->tok[0], ib, &cond) != 0 ||
            parse_bits(r->tok[1], ob, &msg) != 0) {
            return rd_fail(r, "best rule %u: expected 'ANTECEDENT-BITS MESSAGE-BITS' (%u and %u "
                              "binary digits)", (unsigned)a + 1, ib, ob);
        }
        uint8_t ti[FZ_MAX_INPUTS], to[FZ_MAX_OUTPUTS];
        fields_of(cond, p->in_terms, p->n_in, ti);
        fields_of(msg, p->out_terms, p->n_out, to);
        uint32_t index = 0;
        for (uint8_t k = 0; k < p->n_in; k++) {
            index = index * p->in_terms[k] + ti[k];
        }
        if (index != a) {
            return rd_fail(r, "best rule %u: antecedent '%s', expected antecedent number %u",
                           (unsigned)a + 1, r->tok[0], (unsigned)a);
        }
        for (uint8_t k = 0; k < p->n_out; k++) {
            if (to[k] >= p->out_terms[k]) {
                return rd_fail(r, "message '%s': output %u has term %u, expected below %u",
                               r->tok[1], (unsigned)k + 1, (unsigned)to[k],
                               (unsigned)p->out_terms[k]);
            }
            p->best.rule_out[a * p->n_out + k] = to[k];
        }
    }
    return rd_kw(r, "end", 0, "");
}

/* shape's n term counts from token *k on (moving *k past them), each
 * 1..FZ_MAX_TERMS. */
static int rd_term_counts(rd_t *r, int *k, long n, uint8_t *out)
{
    for (long i = 0; i < n; i++, (*k)++) {
        long t;
        if (num_long(r->tok[*k], 1, FZ_MAX_TERMS, &t) != 0) {
            return rd_fail(r, "shape: term count '%s': expected 1..%d", r->tok[*k], FZ_MAX_TERMS);
        }
        out[i] = (uint8_t)t;
    }
    return 0;
}

/* The first lines: the format, the base and the shape of its rules. */
static int rd_header(rd_t *r, learn_pop_t *p)
{
    uint32_t v = 0;
    if (rd_u32(r, "fgctl-lcs", 1, 1, &v) != 0) {
        return -1;
    }
    if (rd_kw(r, "base", 1, "BG|BL|BR") != 0) {
        return -1;
    }
    int b = learn_base_of(r->tok[1]);
    if (b < 0) {
        return rd_fail(r, "base '%s': expected BG, BL or BR", r->tok[1]);
    }
    p->base = (nav_base_t)b;
    p->def.base = p->base;
    if (rd_next(r) != 0 || r->n_tok < 1 || strcmp(r->tok[0], "shape") != 0) {
        return r->n_tok == -1 ? -1 : rd_fail(r, "expected 'shape N_INPUTS TERMS... N_OUTPUTS TERMS...'");
    }
    int k = 1;
    long ni = -1;
    if (r->n_tok <= k || num_long(r->tok[k], 1, FZ_MAX_INPUTS, &ni) != 0 ||
        r->n_tok < k + (int)ni + 2) {
        return rd_fail(r, "shape: expected N_INPUTS (1..%d), their term counts, N_OUTPUTS "
                          "(1..%d) and theirs", FZ_MAX_INPUTS, FZ_MAX_OUTPUTS);
    }
    p->n_in = (uint8_t)ni;
    k++;
    if (rd_term_counts(r, &k, ni, p->in_terms) != 0) {
        return -1;
    }
    long no = -1;
    if (num_long(r->tok[k], 1, FZ_MAX_OUTPUTS, &no) != 0 || r->n_tok != k + 1 + (int)no) {
        return rd_fail(r, "shape: expected N_OUTPUTS (1..%d) and as many term counts",
                       FZ_MAX_OUTPUTS);
    }
    p->n_out = (uint8_t)no;
    k++;
    if (rd_term_counts(r, &k, no, p->out_terms) != 0) {
        return -1;
    }
    if (n_bits(p->in_terms, p->n_in) > 32 || n_bits(p->out_terms, p->n_out) > 16) {
        return rd_fail(r, "shape: more than 32 antecedent or 16 message bits");
    }
    return 0;
}

/* The classifier system's parameters and state (docs/lcs.md). */
static int rd_lcs_def(rd_t *r, learn_pop_t *p)
{
    uint32_t v = 0;
    lcs_def_t *d = &p->def.lcs;
    *d = lcs_default_def();
    if (rd_u32(r, "per_antecedent", 1, 65535, &v) != 0) {
        return -1;
    }
    d->per_antecedent = (uint16_t)v;
    if (rd_u32(r, "seed_copies", 0, 65535, &v) != 0) {
        return -1;
    }
    d->seed_copies = (uint16_t)v;
    if (rd_q16(r, "initial_strength", 1.0 / 65536, q16d(LCS_STRENGTH_MAX), &d->initial_strength) != 0 ||
        rd_u32(r, "f_bid", 1, LCS_RATE_ONE, &d->f_bid) != 0 ||
        rd_q16(r, "bid_noise", 0, q16d(LCS_SIGMA_MAX), &d->bid_noise) != 0 ||
        rd_u32(r, "life_tax", 0, LCS_RATE_ONE - 1, &d->life_tax) != 0 ||
        rd_payment(r, d) != 0) {
        return -1;
    }
    if (rd_u32(r, "n_gen", 0, UINT32_MAX, &d->n_gen) != 0 ||
        rd_u32(r, "ga_offspring", 1, LCS_MAX_OFFSPRING, &v) != 0) {
        return -1;
    }
    d->ga_offspring = (uint16_t)v;
    if (rd_q16(r, "p_crossover", 0, 1, &d->p_crossover) != 0 ||
        rd_q16(r, "p_mutation", 0, 1, &d->p_mutation) != 0 ||
        rd_q16(r, "p_mutation_raised", 0, 1, &d->p_mutation_raised) != 0 ||
        rd_replace(r, d) != 0) {
        return -1;
    }
    if (rd_u32(r, "ga_after_collision", 0, 1, &v) != 0) {
        return -1;
    }
    d->ga_after_collision = (uint8_t)v;
    if (rd_u32(r, "no_progress_steps", 0, UINT32_MAX, &d->no_progress_steps) != 0 ||
        rd_q16(r, "progress_margin_m", 0, 32767, &d->progress_margin_m) != 0 ||
        rd_u32(r, "seed", 0, UINT32_MAX, &d->seed) != 0 || rd_counters(r, &p->now) != 0 ||
        rd_classifiers(r, p, &p->now) != 0) {
        return -1;
    }
    return 0;
}

/* The trainer's section, and the best rules when a check has run. */
static int rd_trainer(rd_t *r, learn_pop_t *p)
{
    uint32_t v = 0;
    learn_def_t *e = &p->def;
    uint64_t h;
    if (rd_u32(r, "trainer", 1, 1, &v) != 0 || rd_rest(r, "world", p->world, sizeof p->world) != 0) {
        return -1;
    }
    uint32_t gen_first, gen_last;
    int fam[LEARN_SUITE_MAX_FAMILIES], n_fam;
    if (world_gen_parse_range(p->world, &gen_first, &gen_last) < 0) {
        return rd_fail(r, "world '%s': not a range of generated worlds; " WORLD_GEN_RANGE_EXPECTED,
                       p->world);
    }
    if (learn_suite_parse(p->world, fam, &n_fam) < 0) {
        return rd_fail(r, "world '%s': not suite:FAMILY,... of suite families",
                       p->world);
    }
    if (rd_hex(r, "world_hash", &p->world_hash) != 0 ||
        rd_u32(r, "robot", 1, WORLD_MAX_ROBOTS, &v) != 0) {
        return -1;
    }
    p->robot = (int)v - 1;
    if (rd_rest(r, "rules", p->rules, sizeof p->rules) != 0 ||
        rd_hex(r, "rules_hash", &p->rules_hash) != 0 ||
        rd_u32(r, "episodes", 0, LEARN_MAX_EPISODES, &e->episodes) != 0 ||
        rd_double(r, "time_limit", 1e-3, 1e9, &e->time_limit) != 0 ||
        rd_double(r, "control_dt", 1e-4, 10, &e->control_dt) != 0 ||
        rd_double(r, "jitter_m", 0, 1e6, &e->jitter_m) != 0 ||
        rd_double(r, "jitter_deg", 0, 360, &e->jitter_deg) != 0 ||
        rd_u32(r, "shaping", 0, 3, &v) != 0) {
        return -1;
    }
    e->shaping = (int)v;
    if (rd_q16(r, "danger_m", 0, 1000, &e->danger_m) != 0 ||
        rd_q16(r, "goal_reward", -1000, 1000, &e->reward.goal_reward) != 0 ||
        rd_q16(r, "min_progress_m", 0, 1000, &e->reward.min_progress_m) != 0 ||
        rd_q16(r, "wall_reward", -1000, 1000, &e->reward.wall_reward) != 0 ||
        rd_q16(r, "wall_near_m", 0, 1000, &e->reward.wall_near_m) != 0 ||
        rd_q16(r, "wall_far_m", 0, 1000, &e->reward.wall_far_m) != 0 ||
        rd_q16(r, "forward_min", -1000, 1000, &e->reward.forward_min) != 0 ||
        rd_q16(r, "speed_weight", -1000, 1000, &e->reward.speed_weight) != 0 ||
        rd_u32(r, "check_every", 0, LEARN_MAX_EPISODES, &e->check_every) != 0 ||
        rd_u32(r, "check_episodes", 0, 100000, &e->check_episodes) != 0 ||
        rd_check(r, &e->check) != 0 ||
        rd_u32(r, "keep_best", 0, 1, &v) != 0) {
        return -1;
    }
    e->keep_best = (int)v;
    if (
        rd_u32(r, "episode", 0, LEARN_MAX_EPISODES, &p->stats.episode) != 0 ||
        rd_u32(r, "episode_step", 0, UINT32_MAX, &p->stats.episode_step) != 0 ||
        rd_u64(r, "total_steps", UINT64_MAX, &h) != 0) {
        return -1;
    }
    p->stats.steps = h;
    if (rd_u32(r, "successes", 0, UINT32_MAX, &p->stats.successes) != 0 ||
        rd_u32(r, "collisions", 0, UINT32_MAX, &p->stats.collisions) != 0 ||
        rd_i64(r, "reward_q16", &p->stats.reward) != 0 ||
        rd_u32(r, "best_checked", 0, 1, &v) != 0) {
        return -1;
    }
    p->best.have = (int)v;
    if (rd_u32(r, "best_episode", 0, LEARN_MAX_EPISODES, &p->best.episode) != 0 ||
        rd_u32(r, "best_successes", 0, UINT32_MAX, &p->best.successes) != 0 ||
        rd_i64(r, "best_reward_q16", &p->best.reward) != 0 || rd_kw(r, "end", 0, "") != 0) {
        return -1;
    }
    if (p->best.have && rd_best(r, p) != 0) {
        return -1;
    }
    return 0;
}

/* episode_start: the classifier system as the current episode began. */
static int rd_start(rd_t *r, learn_pop_t *p)
{
    if (rd_kw(r, "episode_start", 0, "(episode_step is not 0)") != 0 ||
        rd_counters(r, &p->start) != 0 || rd_i64(r, "reward_q16", &p->start.reward) != 0 ||
        rd_classifiers(r, p, &p->start) != 0) {
        return -1;
    }
    if (p->start.n != p->now.n) {
        return rd_fail(r, "episode_start has %u classifiers, expected %u like the population",
                       (unsigned)p->start.n, (unsigned)p->now.n);
    }
    if (p->stats.steps < p->stats.episode_step) {
        return rd_fail(r, "episode_step is more than total_steps");
    }
    p->have_start = 1;
    return 0;
}

static int rd_all(rd_t *r, learn_pop_t *p)
{
    if (rd_header(r, p) != 0 || rd_lcs_def(r, p) != 0 || rd_trainer(r, p) != 0) {
        return -1;
    }
    p->def.scratch = 1;
    if (p->stats.episode_step > 0 && rd_start(r, p) != 0) {
        return -1;
    }
    if (rd_next(r) == 0) {
        return r->n_tok == -1 ? -1 : rd_fail(r, "'%s' after the end, expected nothing more", r->tok[0]);
    }
    return 0;
}

int learn_pop_parse(const char *name, const char *text, learn_pop_t *p, char *err, size_t errlen)
{
    memset(p, 0, sizeof *p);
    p->def = learn_default_def(NAV_BG);
    rd_t r;
    memset(&r, 0, sizeof r);
    r.name = name;
    r.p = text;
    r.err = err;
    r.errlen = errlen;
    if (rd_all(&r, p) != 0) {
        learn_pop_free(p);
        return -1;
    }
    return 0;
}

int learn_pop_load(const char *path, learn_pop_t *p, char *err, size_t errlen)
{
    char *text;
    size_t len;
    memset(p, 0, sizeof *p);
    if (rb_slurp(path, &text, &len, err, errlen) != 0) {
        return -1;
    }
    if (strlen(text) != len) {
        free(text);
        rb_errf(err, errlen, "%s: a NUL byte in the file, expected text", path);
        return -1;
    }
    int rc = learn_pop_parse(path, text, p, err, errlen);
    free(text);
    return rc;
}

void learn_pop_free(learn_pop_t *p)
{
    free(p->now.pop);
    free(p->start.pop);
    p->now.pop = NULL;
    p->start.pop = NULL;
}
