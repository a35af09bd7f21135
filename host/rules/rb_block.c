/* rb_block.c: linking a block's engine to its own tables, and look-ups. */
#include <string.h>

#include "rb.h"
#include "rb_util.h"

void rb_block_link(rb_block_t *b)
{
    for (int i = 0; i < FZ_MAX_INPUTS; i++) {
        b->in[i].var.terms = b->in[i].term;
        b->fin[i] = b->in[i].var;
    }
    for (int o = 0; o < FZ_MAX_OUTPUTS; o++) {
        b->out[o].var.terms = b->out[o].term;
        b->fout[o] = b->out[o].var;
    }
    b->engine.n_inputs = b->n_inputs;
    b->engine.n_outputs = b->n_outputs;
    b->engine.n_rules = b->n_rules;
    b->engine.inputs = b->fin;
    b->engine.outputs = b->fout;
    b->engine.rule_in = b->rule_in;
    b->engine.rule_out = b->rule_out;
    b->engine.rule_weight = b->has_weights ? b->rule_weight : NULL;
    /* The grid and the chain mask are derived from the tables: rebuilt on
     * every link, after a check, since the grid builder trusts the rules. */
    b->engine.rule_grid = NULL;
    b->engine.grid_inputs = 0;
    b->engine.chain_outputs = 0;
    if (fz_engine_check(&b->engine) != FZ_OK) {
        return;
    }
    b->engine.chain_outputs = fz_chain_outputs(&b->engine);
    if (fz_grid_build(&b->engine, b->rule_grid, FZ_MAX_RULES, &b->engine.grid_inputs) > 0u) {
        b->engine.rule_grid = b->rule_grid;
    }
}

void rb_file_copy(rb_file_t *dst, const rb_file_t *src)
{
    memcpy(dst, src, sizeof *dst);
    for (int i = 0; i < dst->n_blocks && i < RB_MAX_BLOCKS; i++) {
        rb_block_link(&dst->block[i]);
    }
}

rb_block_t *rb_find_block(rb_file_t *f, const char *name)
{
    if (f == NULL || name == NULL) {
        return NULL;
    }
    for (int i = 0; i < f->n_blocks && i < RB_MAX_BLOCKS; i++) {
        if (strcmp(f->block[i].name, name) == 0) {
            return &f->block[i];
        }
    }
    return NULL;
}

const rb_block_t *rb_find_block_const(const rb_file_t *f, const char *name)
{
    return rb_find_block((rb_file_t *)(uintptr_t)f, name);
}

static int rb_var_index(const rb_var_t *v, int n, const char *name)
{
    if (name == NULL) {
        return -1;
    }
    for (int i = 0; i < n; i++) {
        if (strcmp(v[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

int rb_input_index(const rb_block_t *b, const char *name)
{
    int n = b->n_inputs <= FZ_MAX_INPUTS ? b->n_inputs : FZ_MAX_INPUTS;
    return rb_var_index(b->in, n, name);
}

int rb_output_index(const rb_block_t *b, const char *name)
{
    int n = b->n_outputs <= FZ_MAX_OUTPUTS ? b->n_outputs : FZ_MAX_OUTPUTS;
    return rb_var_index(b->out, n, name);
}

int rb_term_index(const rb_var_t *v, const char *name)
{
    if (name == NULL) {
        return -1;
    }
    int n = v->var.n_terms <= FZ_MAX_TERMS ? v->var.n_terms : FZ_MAX_TERMS;
    for (int t = 0; t < n; t++) {
        if (strcmp(v->term_name[t], name) == 0) {
            return t;
        }
    }
    return -1;
}

static int rb_ieq(const char *a, const char *b)
{
    for (; *a != '\0' && *b != '\0'; a++, b++) {
        char x = (*a >= 'a' && *a <= 'z') ? (char)(*a - 'a' + 'A') : *a;
        if (x != *b) {
            return 0;
        }
    }
    return *a == *b;
}

int rb_is_name(const char *s)
{
    static const char *const reserved[] = {"IF", "THEN", "IS", "AND", "OR", "NOT", "WITH"};
    if (s == NULL || !((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || *s == '_')) {
        return 0;
    }
    size_t n = 0;
    for (const char *p = s; *p != '\0'; p++, n++) {
        char c = *p;
        if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
              c == '_') ||
            n + 1 >= RB_NAME_MAX) {
            return 0;
        }
    }
    for (size_t k = 0; k < sizeof reserved / sizeof reserved[0]; k++) {
        if (rb_ieq(s, reserved[k])) {
            return 0;
        }
    }
    return 1;
}
