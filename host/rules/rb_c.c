/*
 * rb_c.c: C source with const tables for every block, for the firmware:
 * fz_term_t arrays (with the reciprocals exactly as fz_term_init computed
 * them), fz_var_t arrays, the rule tables and `const fz_engine_t
 * <prefix>_<BLOCK>`. Values are written as Q15.16 integers with the real
 * number in a comment; rules carry their FCL text in a comment. The output
 * compiles with -std=c11 -Wall -Wextra -Werror -Wconversion, on the host
 * and for arm-none-eabi. rb_write_c_header writes the matching externs.
 */
#include <stdio.h>
#include <string.h>

#include "rb_util.h"

/* Whether s is a C identifier of reasonable length. */
static int rb_c_ident(const char *s)
{
    if (s == NULL || !((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || *s == '_')) {
        return 0;
    }
    size_t n = 0;
    for (; *s != '\0'; s++, n++) {
        char c = *s;
        if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
              c == '_') ||
            n >= 64) {
            return 0;
        }
    }
    return 1;
}

/* The source name, safe inside a comment (printable ASCII, no star-slash). */
static void rb_c_source(const char *s, char *buf, size_t n)
{
    size_t k = 0;
    for (; s != NULL && *s != '\0' && k + 2 < n; s++) {
        char c = *s;
        if (c < 0x20 || c > 0x7E) {
            c = '?';
        }
        if (c == '/' && k > 0 && buf[k - 1] == '*') {
            buf[k++] = ' ';
        }
        buf[k++] = c;
    }
    buf[k] = '\0';
}

static void rb_c_q16(fx_q16_t v, char *buf, size_t n)
{
    if (v == INT32_MIN) {
        snprintf(buf, n, "INT32_MIN");
    } else {
        snprintf(buf, n, "%ld", (long)v);
    }
}

static void rb_c_summary(const rb_block_t *b, FILE *out)
{
    for (int i = 0; i < b->n_inputs + b->n_outputs; i++) {
        const rb_var_t *v = i < b->n_inputs ? &b->in[i] : &b->out[i - b->n_inputs];
        fprintf(out, " *   %s %d %s:", i < b->n_inputs ? "input " : "output",
                i < b->n_inputs ? i : i - b->n_inputs, v->name);
        for (int t = 0; t < v->var.n_terms; t++) {
            fprintf(out, " %d=%s", t, v->term_name[t]);
        }
        fprintf(out, "\n");
    }
}

static void rb_c_var_terms(const char *sym, const rb_var_t *v, FILE *out)
{
    fprintf(out, "static const fz_term_t %s[%u] = {\n", sym, (unsigned)v->var.n_terms);
    for (int t = 0; t < v->var.n_terms; t++) {
        /* The reciprocals exactly as fz_term_init computes them, even if a
         * caller edited the points and did not call it again. */
        fz_term_t fresh;
        const fz_term_t *term = &v->term[t];
        if (fz_term_init(&fresh, term->a, term->b, term->c, term->d, term->flags) == FZ_OK) {
            term = &fresh;
        }
        char a[16], b[16], c[16], d[16];
        rb_c_q16(term->a, a, sizeof a);
        rb_c_q16(term->b, b, sizeof b);
        rb_c_q16(term->c, c, sizeof c);
        rb_c_q16(term->d, d, sizeof d);
        fx_q16_t x[4];
        int y[4];
        int n = rb_term_points(term, x, y);
        fprintf(out, "    /* %d %s:", t, v->term_name[t]);
        for (int k = 0; k < n; k++) {
            char xs[RB_NUM_MAX];
            rb_fmt_q16(xs, x[k]);
            fprintf(out, " (%s, %d)", xs, y[k]);
        }
        fprintf(out, " */\n");
        fprintf(out,
                "    {.a = %s, .b = %s, .c = %s, .d = %s,\n"
                "     .rise_r = 0x%016llXULL, .fall_r = 0x%016llXULL, .flags = 0x%02Xu},\n",
                a, b, c, d, (unsigned long long)term->rise_r, (unsigned long long)term->fall_r,
                (unsigned)term->flags);
    }
    fprintf(out, "};\n\n");
}

static void rb_c_vars(const char *sym, const char *tsym, const rb_var_t *v, int n, FILE *out)
{
    fprintf(out, "static const fz_var_t %s[%d] = {\n", sym, n);
    for (int i = 0; i < n; i++) {
        char lo[16], hi[16], dv[16], los[RB_NUM_MAX], his[RB_NUM_MAX], dvs[RB_NUM_MAX];
        rb_c_q16(v[i].var.min, lo, sizeof lo);
        rb_c_q16(v[i].var.max, hi, sizeof hi);
        rb_c_q16(v[i].var.default_value, dv, sizeof dv);
        rb_fmt_q16(los, v[i].var.min);
        rb_fmt_q16(his, v[i].var.max);
        rb_fmt_q16(dvs, v[i].var.default_value);
        fprintf(out, "    /* %d %s: range %s .. %s, default %s */\n", i, v[i].name, los, his, dvs);
        fprintf(out, "    {.min = %s, .max = %s, .default_value = %s, .n_terms = %uu, .terms = %s%d_terms},\n",
                lo, hi, dv, (unsigned)v[i].var.n_terms, tsym, i);
    }
    fprintf(out, "};\n\n");
}

static void rb_c_rules(const char *sym, const rb_block_t *b, FILE *out)
{
    fprintf(out, "/* Rules, one row each: input term index or FZ_ANY, output term index or FZ_NONE. */\n");
    fprintf(out, "static const uint8_t %s_rule_in[%u * %u] = {\n", sym, (unsigned)b->n_rules,
            (unsigned)b->n_inputs);
    for (uint16_t r = 0; r < b->n_rules; r++) {
        char text[RB_RULE_TEXT_MAX];
        rb_rule_text(b, r, text, sizeof text);
        fprintf(out, "    /* %u: %s */\n   ", (unsigned)r + 1u, text);
        for (int i = 0; i < b->n_inputs; i++) {
            uint8_t v = b->rule_in[(size_t)r * b->n_inputs + (size_t)i];
            if (v == FZ_ANY) {
                fprintf(out, " FZ_ANY,");
            } else {
                fprintf(out, " %uu,", (unsigned)v);
            }
        }
        fprintf(out, "\n");
    }
    fprintf(out, "};\n\nstatic const uint8_t %s_rule_out[%u * %u] = {\n", sym,
            (unsigned)b->n_rules, (unsigned)b->n_outputs);
    for (uint16_t r = 0; r < b->n_rules; r++) {
        fprintf(out, "    /* %u */", (unsigned)r + 1u);
        for (int o = 0; o < b->n_outputs; o++) {
            uint8_t v = b->rule_out[(size_t)r * b->n_outputs + (size_t)o];
            if (v == FZ_NONE) {
                fprintf(out, " FZ_NONE,");
            } else {
                fprintf(out, " %uu,", (unsigned)v);
            }
        }
        fprintf(out, "\n");
    }
    fprintf(out, "};\n\n");
    if (b->has_weights) {
        fprintf(out, "/* Rule weights, Q0.15 (32767 is 1). */\nstatic const fx_q15_t %s_rule_weight[%u] = {",
                sym, (unsigned)b->n_rules);
        for (uint16_t r = 0; r < b->n_rules; r++) {
            fprintf(out, "%s %d,", r % 8u == 0u ? "\n   " : "", (int)b->rule_weight[r]);
        }
        fprintf(out, "\n};\n\n");
    }
}

/* The derived tables of b: the rule grid (fz_engine_t.rule_grid), written
 * out, and the chain mask, into *chains; built here from b's own tables
 * (not from b's engine, which may be stale in a copy). Returns 0 and
 * writes nothing when the rules do not form a grid. */
static int rb_c_grid(const char *sym, const rb_block_t *b, FILE *out, uint8_t *inputs,
                     uint8_t *chains)
{
    fz_var_t fin[FZ_MAX_INPUTS], fout[FZ_MAX_OUTPUTS];
    for (int i = 0; i < b->n_inputs; i++) {
        fin[i] = b->in[i].var;
        fin[i].terms = b->in[i].term;
    }
    for (int o = 0; o < b->n_outputs; o++) {
        fout[o] = b->out[o].var;
        fout[o].terms = b->out[o].term;
    }
    fz_engine_t e = {
        .n_inputs = b->n_inputs, .n_outputs = b->n_outputs, .n_rules = b->n_rules,
        .inputs = fin, .outputs = fout, .rule_in = b->rule_in, .rule_out = b->rule_out,
    };
    uint16_t grid[FZ_MAX_RULES];
    if (fz_engine_check(&e) != FZ_OK) {
        return 0;
    }
    *chains = fz_chain_outputs(&e);
    uint32_t size = b->n_rules > 0 ? fz_grid_build(&e, grid, FZ_MAX_RULES, inputs) : 0u;
    if (size == 0u) {
        return 0;
    }
    fprintf(out, "/* Rule grid: the rule (0-based) of each combination of the terms of the\n"
                 " * inputs every rule tests, the first of them most significant. */\n"
                 "static const uint16_t %s_rule_grid[%u] = {", sym, (unsigned)size);
    for (uint32_t k = 0; k < size; k++) {
        fprintf(out, "%s", k % 12u == 0u ? "\n   " : "");
        if (grid[k] == FZ_NO_RULE) {
            fprintf(out, " FZ_NO_RULE,");
        } else {
            fprintf(out, " %uu,", (unsigned)grid[k]);
        }
    }
    fprintf(out, "\n};\n\n");
    return 1;
}

static void rb_c_block(const rb_block_t *b, const char *prefix, FILE *out)
{
    char sym[160], tsym[192], vsym[192];
    snprintf(sym, sizeof sym, "%s_%s", prefix, b->name);
    fprintf(out, "/* Block %s: %u inputs, %u outputs, %u rules.\n", b->name,
            (unsigned)b->n_inputs, (unsigned)b->n_outputs, (unsigned)b->n_rules);
    rb_c_summary(b, out);
    fprintf(out, " */\n\n");
    for (int i = 0; i < b->n_inputs; i++) {
        snprintf(tsym, sizeof tsym, "%s_in%d_terms", sym, i);
        fprintf(out, "/* %s input %d '%s' */\n", b->name, i, b->in[i].name);
        rb_c_var_terms(tsym, &b->in[i], out);
    }
    for (int o = 0; o < b->n_outputs; o++) {
        snprintf(tsym, sizeof tsym, "%s_out%d_terms", sym, o);
        fprintf(out, "/* %s output %d '%s' */\n", b->name, o, b->out[o].name);
        rb_c_var_terms(tsym, &b->out[o], out);
    }
    snprintf(vsym, sizeof vsym, "%s_inputs", sym);
    snprintf(tsym, sizeof tsym, "%s_in", sym);
    rb_c_vars(vsym, tsym, b->in, b->n_inputs, out);
    snprintf(vsym, sizeof vsym, "%s_outputs", sym);
    snprintf(tsym, sizeof tsym, "%s_out", sym);
    rb_c_vars(vsym, tsym, b->out, b->n_outputs, out);
    if (b->n_rules > 0) {
        rb_c_rules(sym, b, out);
    }
    uint8_t grid_inputs = 0, chains = 0;
    int grid = rb_c_grid(sym, b, out, &grid_inputs, &chains);
    fprintf(out, "extern const fz_engine_t %s;\nconst fz_engine_t %s = {\n", sym, sym);
    fprintf(out, "    .n_inputs = %uu,\n    .n_outputs = %uu,\n    .n_rules = %uu,\n",
            (unsigned)b->n_inputs, (unsigned)b->n_outputs, (unsigned)b->n_rules);
    fprintf(out, "    .inputs = %s_inputs,\n    .outputs = %s_outputs,\n", sym, sym);
    if (b->n_rules > 0) {
        fprintf(out, "    .rule_in = %s_rule_in,\n    .rule_out = %s_rule_out,\n", sym, sym);
    } else {
        fprintf(out, "    .rule_in = NULL,\n    .rule_out = NULL,\n");
    }
    if (b->has_weights && b->n_rules > 0) {
        fprintf(out, "    .rule_weight = %s_rule_weight,\n", sym);
    } else {
        fprintf(out, "    .rule_weight = NULL,\n");
    }
    if (grid) {
        fprintf(out, "    .rule_grid = %s_rule_grid,\n    .grid_inputs = 0x%02xu,\n", sym,
                (unsigned)grid_inputs);
    } else {
        fprintf(out, "    .rule_grid = NULL,\n    .grid_inputs = 0u,\n");
    }
    fprintf(out, "    .chain_outputs = 0x%02xu,\n", (unsigned)chains);
    fprintf(out, "};\n");
}

int rb_write_c(const rb_file_t *f, const char *prefix, const char *source_name, FILE *out)
{
    if (out == NULL || !rb_c_ident(prefix) || rb_check_file(f, NULL, 0) != 0) {
        return -1;
    }
    char src[256];
    rb_c_source(source_name != NULL ? source_name : "(unnamed)", src, sizeof src);
    fprintf(out, "/*\n * Generated by fclc from %s: do not edit; edit the FCL file and\n"
                 " * regenerate. Values are Q15.16 (the real number is in the comments);\n"
                 " * rise_r / fall_r are fz_term_init's reciprocals.\n *\n * Engines:",
            src);
    for (int i = 0; i < f->n_blocks; i++) {
        fprintf(out, " %s_%s", prefix, f->block[i].name);
    }
    fprintf(out, "\n */\n#include <stddef.h>\n#include <stdint.h>\n\n#include \"firmware/fuzzy/fz.h\"\n");
    for (int i = 0; i < f->n_blocks; i++) {
        fprintf(out, "\n");
        rb_c_block(&f->block[i], prefix, out);
    }
    return ferror(out) ? -1 : 0;
}

int rb_write_c_header(const rb_file_t *f, const char *prefix, const char *source_name, FILE *out)
{
    if (out == NULL || !rb_c_ident(prefix) || rb_check_file(f, NULL, 0) != 0) {
        return -1;
    }
    char src[256], guard[96];
    rb_c_source(source_name != NULL ? source_name : "(unnamed)", src, sizeof src);
    size_t k = 0;
    for (const char *p = prefix; *p != '\0' && k + 1 < sizeof guard; p++) {
        guard[k++] = (*p >= 'a' && *p <= 'z') ? (char)(*p - 'a' + 'A') : *p;
    }
    guard[k] = '\0';
    fprintf(out, "/* Generated by fclc from %s: do not edit. */\n#ifndef FCLC_%s_H\n#define FCLC_%s_H\n\n"
                 "#include \"firmware/fuzzy/fz.h\"\n\n",
            src, guard, guard);
    for (int i = 0; i < f->n_blocks; i++) {
        const rb_block_t *b = &f->block[i];
        fprintf(out, "/* inputs:");
        for (int j = 0; j < b->n_inputs; j++) {
            fprintf(out, " %s", b->in[j].name);
        }
        fprintf(out, "; outputs:");
        for (int j = 0; j < b->n_outputs; j++) {
            fprintf(out, " %s", b->out[j].name);
        }
        fprintf(out, " */\nextern const fz_engine_t %s_%s;\n", prefix, b->name);
    }
    fprintf(out, "\n#endif /* FCLC_%s_H */\n", guard);
    return ferror(out) ? -1 : 0;
}
