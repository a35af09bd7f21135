/*
 * infer_csv.h: the CSV rows `fgctl infer` reads (fgctl_infer.c), parsed
 * apart from its reading and writing so that a fuzz target can feed them
 * (tests/fuzz/fuzz_infer_csv.c). A line is split in place at commas, each
 * field trimmed of blanks. Messages are "stdin:LINE: what was wrong,
 * expected what" without a newline; err must hold INFER_ERR_MAX bytes for
 * them to be whole (they quote a field, which can be a whole line).
 */
#ifndef INFER_CSV_H
#define INFER_CSV_H

#include <stddef.h>

#include "host/rules/rb.h"

#define INFER_LINE_MAX 4096 /* a row's characters, its newline and NUL included */
#define INFER_ERR_MAX (INFER_LINE_MAX + FZ_MAX_INPUTS * RB_NAME_MAX + 256)

/* The header row (line 1): every input of b exactly once, in any order.
 * On success col_of_input[i] is input i's column and *ncols the number of
 * columns (b->n_inputs). 0, or -1 with err. */
int infer_csv_header(const rb_block_t *b, char *line, int *col_of_input, int *ncols, char *err,
                     size_t errlen);

enum {
    INFER_ROW_OK = 0,     /* in[] holds every input's value */
    INFER_ROW_BLANK = 1,  /* only blanks: skipped */
    INFER_ROW_BAD = -1,   /* err says why */
};

/* Data row number lineno: ncols decimal values, input i's in column
 * col_of_input[i], each with |x| < 32768, into in[b->n_inputs]. */
int infer_csv_row(const rb_block_t *b, const int *col_of_input, int ncols, char *line, long lineno,
                  fx_q16_t *in, char *err, size_t errlen);

#endif /* INFER_CSV_H */
