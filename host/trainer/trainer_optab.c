/* trainer_optab.c: options from a table (trainer_optab.h). */
#include <getopt.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "firmware/lcs/lcs.h"
#include "host/io/num.h"
#include "host/rules/rb.h"
#include "host/trainer/trainer_optab.h"

/* getopt_long's code for rows[i]: above every character. */
#define OPTAB_VAL0 256
#define OPTAB_MAX_ROWS 128

int optab_bad(const char *prog, const char *opt, const char *arg, const char *expected)
{
    fprintf(stderr, "%s: %s '%s': expected %s\n", prog, opt, arg, expected);
    return -1;
}

/* A count, or the message with expect (NULL: the bounds). */
static int count_or(const char *prog, const char *opt, const char *arg, unsigned long long lo,
                    unsigned long long hi, const char *expect, unsigned long long *out)
{
    uint64_t v;
    if (num_u64(arg, lo, hi, &v) != 0) {
        char what[96];
        snprintf(what, sizeof what, "a whole number from %llu to %llu", lo, hi);
        return optab_bad(prog, opt, arg, expect != NULL ? expect : what);
    }
    *out = v;
    return 0;
}

static int num_or(const char *prog, const char *opt, const char *arg, double lo, double hi,
                  const char *expect, double *out)
{
    if (num_double(arg, lo, hi, out) != 0) {
        char what[96];
        snprintf(what, sizeof what, "a number from %g to %g", lo, hi);
        return optab_bad(prog, opt, arg, expect != NULL ? expect : what);
    }
    return 0;
}

int optab_count(const char *prog, const char *opt, const char *arg, unsigned long long lo,
                      unsigned long long hi, unsigned long long *out)
{
    return count_or(prog, opt, arg, lo, hi, NULL, out);
}

int optab_num(const char *prog, const char *opt, const char *arg, double lo, double hi,
                    double *out)
{
    return num_or(prog, opt, arg, lo, hi, NULL, out);
}

void optab_unknown(const char *prog, int c, const char *on)
{
    if (c == ':') {
        fprintf(stderr, "%s: %s needs a value\n", prog, on);
    } else {
        fprintf(stderr, "%s: unknown option '%s' (%s --help lists them)\n", prog, on, prog);
    }
}

void optab_extra(const char *prog, const char *arg)
{
    fprintf(stderr, "%s: unexpected argument '%s'\n", prog, arg);
}

static int takes_value(const optab_row_t *r)
{
    return r->kind != OPTAB_HEADING && r->kind != OPTAB_HELP && r->kind != OPTAB_GIVEN &&
           r->kind != OPTAB_FLAG && r->kind != OPTAB_DO;
}

static void *field(void *vals, const optab_row_t *r)
{
    return (char *)vals + r->off;
}

/* An integer into a field of 1, 2, 4 or 8 bytes (unsigned or signed). */
static void put_int(void *vals, const optab_row_t *r, long long v)
{
    void *p = field(vals, r);
    switch (r->size) {
    case 1: { uint8_t x = (uint8_t)v; memcpy(p, &x, 1); break; }
    case 2: { uint16_t x = (uint16_t)v; memcpy(p, &x, 2); break; }
    case 4: { uint32_t x = (uint32_t)v; memcpy(p, &x, 4); break; }
    default: { uint64_t x = (uint64_t)v; memcpy(p, &x, 8); break; }
    }
}

static unsigned long long get_uint(const void *vals, const optab_row_t *r)
{
    const char *p = (const char *)vals + r->off;
    switch (r->size) {
    case 1: { uint8_t x; memcpy(&x, p, 1); return x; }
    case 2: { uint16_t x; memcpy(&x, p, 2); return x; }
    case 4: { uint32_t x; memcpy(&x, p, 4); return x; }
    default: { uint64_t x; memcpy(&x, p, 8); return x; }
    }
}

/* "a, b or c" from the row's words. */
static void choice_words(const optab_row_t *r, const char *sep, const char *last, char *out,
                         size_t len)
{
    size_t n = 0;
    out[0] = '\0';
    for (const optab_choice_t *c = r->choices; c->word != NULL; c++) {
        const char *before = c == r->choices ? "" : c[1].word == NULL ? last : sep;
        int k = snprintf(out + n, len - n, "%s%s", before, c->word);
        n += k > 0 && (size_t)k < len - n ? (size_t)k : 0;
    }
}

static int take_choice(const char *prog, const char *opt, const char *arg, void *vals,
                       const optab_row_t *r)
{
    for (const optab_choice_t *c = r->choices; c->word != NULL; c++) {
        if (strcmp(arg, c->word) == 0) {
            put_int(vals, r, c->value);
            return 0;
        }
    }
    char expected[256];
    choice_words(r, ", ", " or ", expected, sizeof expected);
    return optab_bad(prog, opt, arg, expected);
}

/* A probability as fx_q16_t (the message names no bounds). */
static int take_prob(const char *prog, const char *opt, const char *arg, fx_q16_t *out)
{
    double v;
    if (num_double(arg, 0, 1, &v) != 0) {
        return optab_bad(prog, opt, arg, "a probability from 0 to 1");
    }
    *out = (fx_q16_t)llround(v * 65536.0);
    return 0;
}

static int take_real(const char *prog, const char *opt, const char *arg, void *vals,
                     const optab_row_t *r)
{
    fx_q16_t q;
    if (r->kind == OPTAB_PROB) {
        if (take_prob(prog, opt, arg, &q) != 0) {
            return -1;
        }
        memcpy(field(vals, r), &q, sizeof q);
        return 0;
    }
    double v;
    if (num_or(prog, opt, arg, r->lo, r->hi, r->expect, &v) != 0) {
        return -1;
    }
    if (r->kind == OPTAB_NUM) {
        memcpy(field(vals, r), &v, sizeof v);
    } else if (r->kind == OPTAB_RATE) {
        lcs_rate_t rate = (lcs_rate_t)llround(v * (double)LCS_RATE_ONE);
        memcpy(field(vals, r), &rate, sizeof rate);
    } else if (rb_q16_from_double(v, &q) != 0) {
        return optab_bad(prog, opt, arg, "a smaller number");
    } else {
        memcpy(field(vals, r), &q, sizeof q);
    }
    return 0;
}

/* The row's value arg into vals: 0, or -1 reported. */
static int take(const optab_t *t, const optab_row_t *r, const char *arg, void *vals)
{
    char opt[80];
    snprintf(opt, sizeof opt, "--%s", r->name);
    unsigned long long u;
    switch (r->kind) {
    case OPTAB_FLAG: put_int(vals, r, r->value); return 0;
    case OPTAB_STR: memcpy(field(vals, r), &arg, sizeof arg); return 0;
    case OPTAB_COUNT:
        if (count_or(t->prog, opt, arg, r->min, r->max, r->expect, &u) != 0) {
            return -1;
        }
        put_int(vals, r, (long long)u);
        return 0;
    case OPTAB_NUM:
    case OPTAB_Q16:
    case OPTAB_RATE:
    case OPTAB_PROB:
        return take_real(t->prog, opt, arg, vals, r);
    case OPTAB_CHOICE: return take_choice(t->prog, opt, arg, vals, r);
    case OPTAB_SET:
    case OPTAB_DO: return r->set(t->prog, opt, arg, vals, r);
    default: return 0; /* OPTAB_GIVEN; OPTAB_HELP and headings never come here */
    }
}

static const optab_row_t *row_of(const optab_t *t, int c)
{
    if (c >= OPTAB_VAL0 && c < OPTAB_VAL0 + t->n_rows) {
        return &t->rows[c - OPTAB_VAL0];
    }
    for (int i = 0; i < t->n_rows && c > 0; i++) {
        if (t->rows[i].kind != OPTAB_HEADING && t->rows[i].short_name == c) {
            return &t->rows[i];
        }
    }
    return NULL;
}

/* getopt_long's tables from the rows: longs (n_rows + 1 entries) and shorts. */
static void getopt_tables(const optab_t *t, struct option *longs, char *shorts, size_t len)
{
    int n = 0;
    size_t k = 0;
    shorts[k++] = ':'; /* a missing value is ':', told apart from an unknown option */
    for (int i = 0; i < t->n_rows; i++) {
        const optab_row_t *r = &t->rows[i];
        if (r->kind == OPTAB_HEADING) {
            continue;
        }
        longs[n++] = (struct option){r->name, takes_value(r) ? required_argument : no_argument,
                                     NULL, OPTAB_VAL0 + i};
        if (r->short_name != 0 && k + 3 < len) {
            shorts[k++] = r->short_name;
            if (takes_value(r)) {
                shorts[k++] = ':';
            }
        }
    }
    longs[n] = (struct option){NULL, 0, NULL, 0};
    shorts[k] = '\0';
}

optab_result_t optab_parse(const optab_t *t, int argc, char **argv, void *vals,
                           unsigned char *given, int first_pass)
{
    struct option longs[OPTAB_MAX_ROWS + 1];
    char shorts[2 * OPTAB_MAX_ROWS + 2];
    if (t->n_rows > OPTAB_MAX_ROWS) {
        fprintf(stderr, "%s: too many options in its table\n", t->prog);
        return OPTAB_BAD;
    }
    getopt_tables(t, longs, shorts, sizeof shorts);
    optind = 1;
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, shorts, longs, NULL)) != -1) {
        const char *on = argv[optind - 1];
        const optab_row_t *r = row_of(t, c);
        if (first_pass) {
            if (r != NULL && (r->flags & OPTAB_FIRST) && take(t, r, optarg, vals) != 0) {
                return OPTAB_BAD;
            }
            continue;
        }
        if (r == NULL) {
            optab_unknown(t->prog, c, on);
            return OPTAB_BAD;
        }
        if (given != NULL && r->id >= 0 && r->id < OPTAB_MAX_IDS) {
            given[r->id] = 1;
        }
        if (r->kind == OPTAB_HELP) {
            return OPTAB_HELP_ASKED;
        }
        if (take(t, r, optarg, vals) != 0) {
            return OPTAB_BAD;
        }
    }
    if (!first_pass && !t->words && optind != argc) {
        optab_extra(t->prog, argv[optind]);
        return OPTAB_BAD;
    }
    return OPTAB_GO;
}

const optab_row_t *optab_row(const optab_t *t, int id)
{
    for (int i = 0; i < t->n_rows; i++) {
        if (t->rows[i].kind != OPTAB_HEADING && t->rows[i].id == id) {
            return &t->rows[i];
        }
    }
    return NULL;
}

/* The row's help text with "{}" as the default's value. */
static void help_text(const optab_row_t *r, const void *defaults, char *out, size_t len)
{
    const char *mark = r->help != NULL ? strstr(r->help, "{}") : NULL;
    if (mark == NULL || defaults == NULL) {
        snprintf(out, len, "%s", r->help != NULL ? r->help : "");
        return;
    }
    char value[64];
    if (r->kind == OPTAB_PROB) {
        fx_q16_t q;
        memcpy(&q, (const char *)defaults + r->off, sizeof q);
        snprintf(value, sizeof value, "%.2g", q / 65536.0);
    } else {
        snprintf(value, sizeof value, "%llu", get_uint(defaults, r));
    }
    snprintf(out, len, "%.*s%s%s", (int)(mark - r->help), r->help, value, mark + 2);
}

static void usage_row(const optab_t *t, const optab_row_t *r, const void *defaults, FILE *f)
{
    char left[160], words[128], text[2048];
    const char *arg = r->arg;
    if (arg == NULL && r->kind == OPTAB_CHOICE) {
        choice_words(r, "|", "|", words, sizeof words);
        arg = words;
    }
    char sh[8] = "";
    if (r->short_name != 0) {
        snprintf(sh, sizeof sh, "-%c, ", r->short_name);
    }
    snprintf(left, sizeof left, "%s--%s%s%s", sh, r->name, arg != NULL ? " " : "",
             arg != NULL ? arg : "");
    help_text(r, defaults, text, sizeof text);
    if (text[0] == '\0') {
        fprintf(f, "  %s\n", left);
        return;
    }
    if ((int)strlen(left) <= t->width) {
        fprintf(f, "  %-*s ", t->width, left);
    } else {
        fprintf(f, "  %s  ", left);
    }
    for (const char *line = text;;) {
        const char *nl = strchr(line, '\n');
        fprintf(f, "%.*s\n", nl != NULL ? (int)(nl - line) : (int)strlen(line), line);
        if (nl == NULL) {
            break;
        }
        line = nl + 1;
        fprintf(f, "%*s", t->width + 3, "");
    }
}

void optab_usage(const optab_t *t, const void *defaults, FILE *f)
{
    fputs(t->intro, f);
    for (int i = 0; i < t->n_rows; i++) {
        if (t->rows[i].kind == OPTAB_HEADING) {
            fprintf(f, "\n%s\n", t->rows[i].name);
        } else {
            usage_row(t, &t->rows[i], defaults, f);
        }
    }
    fputs(t->outro, f);
}
