/*
 * rb_read_rule.c: RULEBLOCKs. Operators must be the engine's: AND : MIN,
 * ACT : MIN, ACCU : MAX (OR : MAX may be declared, but OR in a rule is
 * rejected: rules are conjunctions). A rule is
 *   RULE n : IF in IS t AND in2 IS t2 ... THEN out IS u, out2 IS u2 [WITH w];
 * (conclusions separated by ',' or AND). Dialect extensions, for the rules
 * the trainer can produce: "IF ANY THEN" (no antecedent) and "THEN NONE"
 * (no conclusion).
 */
#include <string.h>
#include <strings.h>

#include "rb_parse.h"
#include "rb_util.h"

static int rb_operator(rb_parser_t *p, const char *op, const char *want, const char *note)
{
    if (rb_p_next(p) != 0 || rb_p_expect(p, RB_T_COLON, "':'", "after the operator name") != 0) {
        return -1;
    }
    if (p->tok.type == RB_T_IDENT && !rb_p_kw(p, want)) {
        char d[64];
        return rb_p_fail(p, p->tok.line, "%s : %s is not supported, expected %s : %s%s", op,
                         rb_p_desc(p, d, sizeof d), op, want, note);
    }
    if (rb_p_expect_kw(p, want, op) != 0) {
        return -1;
    }
    return rb_p_expect(p, RB_T_SEMI, "';'", "after the operator");
}

/* Reject NOT, parentheses and OR where a proposition or a connective goes. */
static int rb_unsupported(rb_parser_t *p)
{
    if (rb_p_kw(p, "NOT")) {
        return rb_p_fail(p, p->tok.line, "NOT is not supported, expected 'variable IS term' (write the complement as its own term)");
    }
    if (p->tok.type == RB_T_LPAREN) {
        return rb_p_fail(p, p->tok.line, "parentheses in rules are not supported (rules are conjunctions), expected 'variable IS term'");
    }
    if (rb_p_kw(p, "OR")) {
        return rb_p_fail(p, p->tok.line, "OR in rules is not supported (rules are conjunctions), expected AND or THEN; write one rule per alternative");
    }
    return 0;
}

/* "name IS term" with name among vars (an input when !is_output); *vi and
 * *ti get the indexes. The variable's (DE)FUZZIFY must come before. */
static int rb_proposition(rb_parser_t *p, rb_blockstate_t *st, int is_output, const char *first,
                          int first_line, int *vi, int *ti)
{
    rb_block_t *b = st->b;
    char vname[RB_NAME_MAX], tname[RB_NAME_MAX], list[RB_ERR_MAX];
    int vline = first_line;
    if (first != NULL) {
        memcpy(vname, first, RB_NAME_MAX);
    } else {
        vline = p->tok.line;
        if (rb_unsupported(p) != 0 ||
            rb_p_name(p, vname, is_output ? "an output name" : "an input name") != 0) {
            return -1;
        }
    }
    const char *kind = is_output ? "output" : "input";
    int k = is_output ? rb_output_index(b, vname) : rb_input_index(b, vname);
    if (k < 0) {
        int other = is_output ? rb_input_index(b, vname) : rb_output_index(b, vname);
        return rb_p_fail(p, vline, "%s '%s' %s, expected one of %s",
                         other >= 0 ? (is_output ? "input" : "output") : (is_output ? "unknown output" : "unknown input"),
                         vname,
                         other >= 0 ? (is_output ? "cannot be concluded" : "cannot be tested")
                                    : (is_output ? "in THEN" : "in IF"),
                         is_output ? rb_p_var_list(b->out, b->n_outputs, list, sizeof list)
                                   : rb_p_var_list(b->in, b->n_inputs, list, sizeof list));
    }
    rb_varstate_t *vs = is_output ? &st->vout[k] : &st->vin[k];
    const rb_var_t *v = is_output ? &b->out[k] : &b->in[k];
    if (!vs->done) {
        return rb_p_fail(p, vline, "%s '%s' has no %s before this rule, expected %s %s ... %s before the RULEBLOCK",
                         kind, vname, is_output ? "DEFUZZIFY" : "FUZZIFY",
                         is_output ? "DEFUZZIFY" : "FUZZIFY", vname,
                         is_output ? "END_DEFUZZIFY" : "END_FUZZIFY");
    }
    if (rb_p_expect_kw(p, "IS", "after the variable name") != 0) {
        return -1;
    }
    int tline = p->tok.line;
    if (rb_p_kw(p, "NOT")) {
        return rb_p_fail(p, tline, "IS NOT is not supported, expected a term of %s '%s': %s (write the complement as its own term)",
                         kind, vname, rb_p_term_list(v, list, sizeof list));
    }
    if (rb_unsupported(p) != 0 || rb_p_name(p, tname, "a term name") != 0) {
        return -1;
    }
    int t = rb_term_index(v, tname);
    if (t < 0) {
        return rb_p_fail(p, tline, "unknown term '%s' of %s '%s', expected one of %s", tname, kind,
                         vname, rb_p_term_list(v, list, sizeof list));
    }
    *vi = k;
    *ti = t;
    return 0;
}

/* The antecedent after IF: propositions joined by AND into ri, up to THEN
 * (IF ANY THEN: none). */
static int rb_rule_if(rb_parser_t *p, rb_blockstate_t *st, uint8_t *ri, const char *label)
{
    const rb_block_t *b = st->b;
    char d[64];
    int first_line = p->tok.line;
    char first[RB_NAME_MAX];
    if (rb_unsupported(p) != 0 || rb_p_name(p, first, "an input name") != 0) {
        return -1;
    }
    if (strcasecmp(first, "ANY") == 0 && rb_p_kw(p, "THEN")) {
        return 0;
    }
    for (int have_first = 1;; have_first = 0) {
        int vi, ti;
        if (rb_proposition(p, st, 0, have_first ? first : NULL, first_line, &vi, &ti) != 0) {
            return -1;
        }
        if (ri[vi] != FZ_ANY) {
            return rb_p_fail(p, first_line, "input '%s' is tested twice in rule %s, expected each input at most once",
                             b->in[vi].name, label);
        }
        ri[vi] = (uint8_t)ti;
        if (rb_p_kw(p, "AND")) {
            if (rb_p_next(p) != 0) {
                return -1;
            }
            first_line = p->tok.line;
            continue;
        }
        if (rb_p_kw(p, "THEN")) {
            return 0;
        }
        if (rb_unsupported(p) != 0) {
            return -1;
        }
        return rb_p_fail(p, p->tok.line, "expected AND or THEN in rule %s, found %s", label,
                         rb_p_desc(p, d, sizeof d));
    }
}

/* The consequent after THEN: propositions joined by ',' or AND into ro, up
 * to WITH or ';' (THEN NONE: none). */
static int rb_rule_then(rb_parser_t *p, rb_blockstate_t *st, uint8_t *ro, const char *label)
{
    const rb_block_t *b = st->b;
    char d[64];
    int first_line = p->tok.line;
    char first[RB_NAME_MAX];
    if (rb_unsupported(p) != 0 || rb_p_name(p, first, "an output name") != 0) {
        return -1;
    }
    if (strcasecmp(first, "NONE") == 0 && (p->tok.type == RB_T_SEMI || rb_p_kw(p, "WITH"))) {
        return 0;
    }
    for (int have_first = 1;; have_first = 0) {
        int vo, to;
        if (rb_proposition(p, st, 1, have_first ? first : NULL, first_line, &vo, &to) != 0) {
            return -1;
        }
        if (ro[vo] != FZ_NONE) {
            return rb_p_fail(p, first_line, "output '%s' is concluded twice in rule %s, expected each output at most once",
                             b->out[vo].name, label);
        }
        ro[vo] = (uint8_t)to;
        if (p->tok.type == RB_T_COMMA || rb_p_kw(p, "AND")) {
            if (rb_p_next(p) != 0) {
                return -1;
            }
            first_line = p->tok.line;
            continue;
        }
        if (p->tok.type == RB_T_SEMI || rb_p_kw(p, "WITH")) {
            return 0;
        }
        if (rb_unsupported(p) != 0) {
            return -1;
        }
        return rb_p_fail(p, p->prev_line, "expected ',', WITH or ';' in rule %s, found %s", label,
                         rb_p_desc(p, d, sizeof d));
    }
}

/* WITH w (0 <= w <= 1), or the weight 1. */
static int rb_rule_weight(rb_parser_t *p, const char *label, fx_q15_t *w)
{
    *w = FX_Q15_ONE;
    if (rb_p_kw(p, "WITH")) {
        int wl = p->tok.line;
        double x;
        if (rb_p_next(p) != 0 || rb_p_number(p, &x, "the rule weight") != 0) {
            return -1;
        }
        if (rb_q15_from_double(x, w) != 0) {
            return rb_p_fail(p, wl, "rule weight %g in rule %s is out of range, expected 0 <= w <= 1",
                             x, label);
        }
    }
    return 0;
}

static int rb_parse_rule(rb_parser_t *p, rb_blockstate_t *st)
{
    rb_block_t *b = st->b;
    int line = p->tok.line;
    char d[64];
    if (rb_p_next(p) != 0) {
        return -1;
    }
    char label[64];
    snprintf(label, sizeof label, "%.*s", (int)(p->tok.len > 40 ? 40 : p->tok.len), p->tok.text);
    if (p->tok.type != RB_T_NUMBER && p->tok.type != RB_T_IDENT) {
        return rb_p_fail(p, p->tok.line, "expected a rule number after RULE, found %s",
                         rb_p_desc(p, d, sizeof d));
    }
    if (rb_p_next(p) != 0 || rb_p_expect(p, RB_T_COLON, "':'", "after the rule number") != 0) {
        return -1;
    }
    if (b->n_rules >= FZ_MAX_RULES) {
        return rb_p_fail(p, line, "too many rules in FUNCTION_BLOCK %s, expected at most %d (FZ_MAX_RULES)",
                         b->name, FZ_MAX_RULES);
    }
    /* Rows are stored packed, as the engine reads them: n_inputs (n_outputs)
     * bytes per rule; the variables are all declared by now. */
    uint8_t *ri = &b->rule_in[(size_t)b->n_rules * b->n_inputs];
    uint8_t *ro = &b->rule_out[(size_t)b->n_rules * b->n_outputs];
    memset(ri, FZ_ANY, b->n_inputs);
    memset(ro, FZ_NONE, b->n_outputs);
    if (rb_p_expect_kw(p, "IF", "after 'RULE n :'") != 0 || rb_rule_if(p, st, ri, label) != 0) {
        return -1;
    }
    fx_q15_t w;
    if (rb_p_next(p) != 0 /* THEN */ || rb_rule_then(p, st, ro, label) != 0 ||
        rb_rule_weight(p, label, &w) != 0 ||
        rb_p_expect(p, RB_T_SEMI, "';'", "at the end of the rule") != 0) {
        return -1;
    }
    b->rule_weight[b->n_rules] = w;
    if (w != FX_Q15_ONE) {
        b->has_weights = 1;
    }
    b->n_rules++;
    return 0;
}

int rb_parse_ruleblock(rb_parser_t *p, rb_blockstate_t *st)
{
    char name[RB_NAME_MAX], d[64];
    if (rb_p_next(p) != 0 || rb_p_name(p, name, "the RULEBLOCK's name") != 0) {
        return -1;
    }
    for (;;) {
        int rc;
        if (rb_p_kw(p, "AND")) {
            rc = rb_operator(p, "AND", "MIN", "");
        } else if (rb_p_kw(p, "OR")) {
            rc = rb_operator(p, "OR", "MAX", " (and OR is not allowed in rules)");
        } else if (rb_p_kw(p, "ACT")) {
            rc = rb_operator(p, "ACT", "MIN", " (clipping)");
        } else if (rb_p_kw(p, "ACCU")) {
            rc = rb_operator(p, "ACCU", "MAX", "");
        } else if (rb_p_kw(p, "RULE")) {
            rc = rb_parse_rule(p, st);
        } else if (rb_p_kw(p, "END_RULEBLOCK")) {
            return rb_p_next(p);
        } else {
            rc = rb_p_fail(p, p->tok.line, "unexpected %s in RULEBLOCK %s, expected AND, OR, ACT, ACCU, RULE or END_RULEBLOCK",
                           rb_p_desc(p, d, sizeof d), name);
        }
        if (rc != 0) {
            return -1;
        }
    }
}
