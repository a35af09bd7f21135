/*
 * rb.h: rule-base files on the host. A controller file holds function
 * blocks (BG, BL, BR for the navigation controller) in the Fuzzy Control
 * Language of IEC 61131-7; each block becomes one fz_engine_t whose tables
 * live inside the block, so the firmware core can run it as it is.
 *
 * Numbers in a file are decimal real numbers; they become Q15.16 values
 * (rb_q16_from_double), so |x| < 32768 and a step of 1/65536.
 */
#ifndef RB_H
#define RB_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "firmware/fuzzy/fz.h"

#define RB_NAME_MAX 48
#define RB_MAX_BLOCKS 8
#define RB_ERR_MAX 512

typedef struct {
    char name[RB_NAME_MAX];
    char term_name[FZ_MAX_TERMS][RB_NAME_MAX];
    fz_term_t term[FZ_MAX_TERMS];
    fz_var_t var; /* var.terms points at term[] */
} rb_var_t;

typedef struct {
    char name[RB_NAME_MAX];
    uint8_t n_inputs, n_outputs;
    uint16_t n_rules;
    rb_var_t in[FZ_MAX_INPUTS];
    rb_var_t out[FZ_MAX_OUTPUTS];
    fz_var_t fin[FZ_MAX_INPUTS];  /* copies of in[i].var, contiguous for the engine */
    fz_var_t fout[FZ_MAX_OUTPUTS];
    uint8_t rule_in[FZ_MAX_RULES * FZ_MAX_INPUTS];
    uint8_t rule_out[FZ_MAX_RULES * FZ_MAX_OUTPUTS];
    fx_q15_t rule_weight[FZ_MAX_RULES];
    int has_weights;   /* some rule has WITH w, w != 1 */
    uint16_t rule_grid[FZ_MAX_RULES]; /* the engine's rule grid, when the rules form one */
    fz_engine_t engine; /* points into this block; see rb_block_link */
} rb_block_t;

typedef struct {
    int n_blocks;
    rb_block_t block[RB_MAX_BLOCKS];
} rb_file_t;

/* Read FCL text (name is used in error messages as "name:line: ...").
 * Returns 0, or -1 with err set to "name:line: what was wrong, what was
 * expected". The blocks are linked and pass fz_engine_check. */
int rb_read_fcl_text(const char *name, const char *text, size_t len, rb_file_t *out, char *err,
                     size_t errlen);
int rb_read_fcl_file(const char *path, rb_file_t *out, char *err, size_t errlen);

/* Write FCL that rb_read_fcl_text reads back into the same tables. */
int rb_write_fcl(const rb_file_t *f, FILE *out);
/* Write to path atomically (temporary file, fsync, rename). 0 or -1 with err. */
int rb_save_fcl(const rb_file_t *f, const char *path, char *err, size_t errlen);

/* Write one block in fuzzylite's FLL language; resolution is the centroid
 * defuzzifier's sample count (fuzzylite's default is 100). */
int rb_write_fll(const rb_block_t *b, int resolution, FILE *out);

/* Write C source with const tables for every block: for block NAME the
 * symbol is `const fz_engine_t <prefix>_<NAME>`. */
int rb_write_c(const rb_file_t *f, const char *prefix, const char *source_name, FILE *out);

/* Re-point b->engine and the fz_var_t copies at b's own arrays (after a
 * copy or an edit of the block). */
void rb_block_link(rb_block_t *b);
/* dst = src, every block linked to dst's own tables. */
void rb_file_copy(rb_file_t *dst, const rb_file_t *src);

/* The block named name, or NULL. */
rb_block_t *rb_find_block(rb_file_t *f, const char *name);
const rb_block_t *rb_find_block_const(const rb_file_t *f, const char *name);

/* Index of a variable or term by name (case-sensitive), or -1. */
int rb_input_index(const rb_block_t *b, const char *name);
int rb_output_index(const rb_block_t *b, const char *name);

/* Conversions between file numbers and Q15.16: round to nearest. */
int rb_q16_from_double(double x, fx_q16_t *out); /* -1 when |x| >= 32768 or not finite */
double rb_q16_to_double(fx_q16_t x);

/* Added by the host/rules implementation. */

/* Index of a term of v by name (case-sensitive), or -1. */
int rb_term_index(const rb_var_t *v, const char *name);

/* The companion header of rb_write_c: an include guard and one
 * `extern const fz_engine_t <prefix>_<NAME>;` per block. */
int rb_write_c_header(const rb_file_t *f, const char *prefix, const char *source_name,
                      FILE *out);

/* Whether rb_write_fll can export b: 0, or -1 with err saying why (a name
 * that fuzzylite reads as a keyword, a term it cannot represent). */
int rb_fll_check(const rb_block_t *b, char *err, size_t errlen);

#endif /* RB_H */
