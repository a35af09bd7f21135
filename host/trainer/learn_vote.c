/* learn_vote.c: the per-antecedent medoid of several runs' rule bases
 * (learn_vote.h). */
#include "host/trainer/learn_vote.h"

#include <stdio.h>
#include <string.h>

/* rank[t]: term t's place along v's axis by the centre of its core. */
static void term_ranks(const rb_var_t *v, int rank[FZ_MAX_TERMS])
{
    int n = v->var.n_terms;
    for (int t = 0; t < n; t++) {
        int64_t ct = (int64_t)v->term[t].b + v->term[t].c;
        int r = 0;
        for (int u = 0; u < n; u++) {
            int64_t cu = (int64_t)v->term[u].b + v->term[u].c;
            r += cu < ct || (cu == ct && u < t);
        }
        rank[t] = r;
    }
}

static int same_var(const rb_var_t *a, const rb_var_t *b)
{
    if (strcmp(a->name, b->name) != 0 || a->var.n_terms != b->var.n_terms) {
        return 0;
    }
    for (int t = 0; t < a->var.n_terms; t++) {
        if (strcmp(a->term_name[t], b->term_name[t]) != 0) {
            return 0;
        }
    }
    return 1;
}

/* Why b cannot be voted with a (NULL: it can). */
static const char *shape_differs(const rb_block_t *a, const rb_block_t *b)
{
    if (a->n_inputs != b->n_inputs || a->n_outputs != b->n_outputs) {
        return "other inputs or outputs";
    }
    for (int i = 0; i < a->n_inputs; i++) {
        if (!same_var(&a->in[i], &b->in[i])) {
            return "an input with another name or other terms";
        }
    }
    for (int o = 0; o < a->n_outputs; o++) {
        if (!same_var(&a->out[o], &b->out[o])) {
            return "an output with another name or other terms";
        }
    }
    if (a->n_rules != b->n_rules) {
        return "another number of rules";
    }
    if (memcmp(a->rule_in, b->rule_in, (size_t)a->n_rules * a->n_inputs) != 0) {
        return "other antecedents (or in another order)";
    }
    return NULL;
}

int learn_vote_block(const rb_file_t *const *files, const char *const *names, int n,
                     const char *block, rb_file_t *out, char *err, size_t errlen)
{
    if (n < 1 || n > LEARN_VOTE_MAX_FILES) {
        snprintf(err, errlen, "vote: %d files; expected 1 to %d", n, LEARN_VOTE_MAX_FILES);
        return -1;
    }
    const rb_block_t *b[LEARN_VOTE_MAX_FILES];
    for (int i = 0; i < n; i++) {
        b[i] = rb_find_block_const(files[i], block);
        if (b[i] == NULL) {
            snprintf(err, errlen, "%s: no function block %s; expected it in every file", names[i],
                     block);
            return -1;
        }
        const char *why = i > 0 ? shape_differs(b[0], b[i]) : NULL;
        if (why != NULL) {
            snprintf(err, errlen,
                     "%s: block %s has %s than %s's; expected the same variables and "
                     "antecedents in every file",
                     names[i], block, why, names[0]);
            return -1;
        }
        for (int k = 0; k < b[i]->n_rules * b[i]->n_outputs; k++) {
            if (b[i]->rule_out[k] == FZ_NONE) {
                snprintf(err, errlen,
                         "%s: block %s: rule %d gives no term for %s; expected every rule to "
                         "set every output",
                         names[i], block, k / b[i]->n_outputs + 1,
                         b[i]->out[k % b[i]->n_outputs].name);
                return -1;
            }
        }
    }
    rb_block_t *ob = rb_find_block(out, block);
    if (ob == NULL || shape_differs(b[0], ob) != NULL) {
        snprintf(err, errlen, "vote: the output's block %s is not shaped like %s's; expected a "
                 "copy of one of the files", block, names[0]);
        return -1;
    }
    const int n_out = b[0]->n_outputs;
    int rank[FZ_MAX_OUTPUTS][FZ_MAX_TERMS];
    for (int o = 0; o < n_out; o++) {
        term_ranks(&b[0]->out[o], rank[o]);
    }
    for (int r = 0; r < b[0]->n_rules; r++) {
        int best = 0;
        long best_sum = -1;
        int best_count = 0;
        for (int i = 0; i < n; i++) {
            const uint8_t *mi = &b[i]->rule_out[r * n_out];
            long sum = 0;
            int count = 0;
            for (int j = 0; j < n; j++) {
                const uint8_t *mj = &b[j]->rule_out[r * n_out];
                int d = 0;
                for (int o = 0; o < n_out; o++) {
                    int e = rank[o][mi[o]] - rank[o][mj[o]];
                    d += e < 0 ? -e : e;
                }
                sum += d;
                count += d == 0;
            }
            if (best_sum < 0 || sum < best_sum || (sum == best_sum && count > best_count)) {
                best = i;
                best_sum = sum;
                best_count = count;
            }
        }
        memcpy(&ob->rule_out[r * n_out], &b[best]->rule_out[r * n_out], (size_t)n_out);
    }
    return 0;
}

int learn_vote_changed(const rb_file_t *a, const rb_file_t *b, const char *block)
{
    const rb_block_t *x = rb_find_block_const(a, block), *y = rb_find_block_const(b, block);
    if (x == NULL || y == NULL || shape_differs(x, y) != NULL) {
        return -1;
    }
    int changed = 0;
    for (int r = 0; r < x->n_rules; r++) {
        changed += memcmp(&x->rule_out[r * x->n_outputs], &y->rule_out[r * y->n_outputs],
                          x->n_outputs) != 0;
    }
    return changed;
}
