/* infer_csv.c: the CSV rows of `fgctl infer` (infer_csv.h). */
#include "app/fgctl/infer_csv.h"

#include <float.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "host/io/num.h"

/* Split a CSV line in place; returns the field count or -1 if too many. */
static int split_csv(char *line, char **field, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        while (*p == ' ' || *p == '\t') {
            p++;
        }
        if (n == max) {
            return -1;
        }
        field[n++] = p;
        char *comma = strchr(p, ',');
        char *end = comma ? comma : p + strlen(p);
        while (end > p && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r' || end[-1] == '\n')) {
            end--;
        }
        if (comma == NULL) {
            *end = '\0';
            return n;
        }
        *end = '\0';
        p = comma + 1;
    }
}

/* Append to err (the unknown-column message lists the inputs piece by piece). */
static void add(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void add(char *err, size_t errlen, const char *fmt, ...)
{
    size_t used = strnlen(err, errlen);
    if (used + 1 >= errlen) {
        return;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err + used, errlen - used, fmt, ap);
    va_end(ap);
}

/* Map each header column to an input index; every input exactly once. */
static int map_header(const rb_block_t *b, char **field, int n, int *col_of_input, char *err,
                      size_t errlen)
{
    for (int i = 0; i < b->n_inputs; i++) {
        col_of_input[i] = -1;
    }
    for (int c = 0; c < n; c++) {
        int i = rb_input_index(b, field[c]);
        if (i < 0) {
            snprintf(err, errlen, "stdin:1: unknown column '%s', expected an input of block %s:",
                     field[c], b->name);
            for (int k = 0; k < b->n_inputs; k++) {
                add(err, errlen, " %s", b->in[k].name);
            }
            return -1;
        }
        if (col_of_input[i] >= 0) {
            snprintf(err, errlen, "stdin:1: column '%s' given twice, expected each input once",
                     field[c]);
            return -1;
        }
        col_of_input[i] = c;
    }
    for (int i = 0; i < b->n_inputs; i++) {
        if (col_of_input[i] < 0) {
            snprintf(err, errlen, "stdin:1: no column for input '%s', expected every input of "
                     "block %s", b->in[i].name, b->name);
            return -1;
        }
    }
    return 0;
}

int infer_csv_header(const rb_block_t *b, char *line, int *col_of_input, int *ncols, char *err,
                     size_t errlen)
{
    char *field[FZ_MAX_INPUTS + 1];
    int n = split_csv(line, field, FZ_MAX_INPUTS + 1);
    if (n < 0 || n != b->n_inputs) {
        snprintf(err, errlen, "stdin:1: %d columns, expected %d (the inputs of block %s)",
                 n < 0 ? FZ_MAX_INPUTS + 1 : n, b->n_inputs, b->name);
        return -1;
    }
    *ncols = n;
    return map_header(b, field, n, col_of_input, err, errlen);
}

int infer_csv_row(const rb_block_t *b, const int *col_of_input, int ncols, char *line, long lineno,
                  fx_q16_t *in, char *err, size_t errlen)
{
    if (strspn(line, " \t\r\n") == strlen(line)) {
        return INFER_ROW_BLANK;
    }
    char *field[FZ_MAX_INPUTS + 1];
    int n = split_csv(line, field, FZ_MAX_INPUTS + 1);
    if (n != ncols) {
        snprintf(err, errlen, "stdin:%ld: %d values, expected %d (one per header column)", lineno,
                 n < 0 ? FZ_MAX_INPUTS + 1 : n, ncols);
        return INFER_ROW_BAD;
    }
    for (int i = 0; i < b->n_inputs; i++) {
        const char *s = field[col_of_input[i]];
        double v = 0;
        if (num_double(s, -DBL_MAX, DBL_MAX, &v) != 0 || rb_q16_from_double(v, &in[i]) != 0) {
            snprintf(err, errlen, "stdin:%ld: '%s' for input '%s' is not a number, expected a "
                     "decimal with |x| < 32768", lineno, s, b->in[i].name);
            return INFER_ROW_BAD;
        }
    }
    return INFER_ROW_OK;
}
