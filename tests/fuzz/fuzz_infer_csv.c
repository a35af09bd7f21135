/* fuzz_infer_csv.c: libFuzzer target for the CSV reader of `fgctl infer`
 * (app/fgctl/infer_csv.h). The first byte picks the block of the built-in
 * rules (what fgctl infer runs without --rules), the rest is its standard
 * input, cut into lines as fgets cuts them into its INFER_LINE_MAX buffer.
 * The header and every row until the first bad one are parsed as the
 * program does: a failure must say "stdin:LINE: ..." with its own line
 * number, a header that parses maps every input to its own column, a row
 * that parses is evaluated and its outputs are in range. Crashes,
 * sanitizer reports or a failed check abort.
 * Seeds: tests/fuzz/corpus/fuzz_infer_csv (tests/e2e/fgctl_infer.sh's rows). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/fgctl/fgctl.h"
#include "app/fgctl/infer_csv.h"
#include "tests/fuzz/fuzz_check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The next fgets: up to the newline, or INFER_LINE_MAX - 1 bytes. 0 at the end. */
static size_t next_line(const uint8_t *data, size_t size, size_t *off, char *line)
{
    size_t k = 0;
    while (*off < size && k < INFER_LINE_MAX - 1) {
        char c = (char)data[(*off)++];
        line[k++] = c;
        if (c == '\n') {
            break;
        }
    }
    line[k] = '\0';
    return k;
}

static void check_err(const char *err, long lineno)
{
    char want[32];
    int n = snprintf(want, sizeof want, "stdin:%ld: ", lineno);
    CHECK(strncmp(err, want, (size_t)n) == 0 && strchr(err, '\n') == NULL);
}

static void eval_row(const rb_block_t *b, const fx_q16_t *in)
{
    static fz_work_t w;
    fx_q16_t out[FZ_MAX_OUTPUTS];
    (void)fz_eval(&b->engine, &w, in, out);
    for (int o = 0; o < b->n_outputs; o++) {
        const fz_var_t *v = &b->engine.outputs[o];
        CHECK((out[o] >= v->min && out[o] <= v->max) || out[o] == v->default_value);
    }
}

static void check_header(const rb_block_t *b, const int *col, int ncols)
{
    CHECK(ncols == b->n_inputs);
    int seen = 0;
    for (int i = 0; i < b->n_inputs; i++) {
        CHECK(col[i] >= 0 && col[i] < ncols && !(seen & (1 << col[i])));
        seen |= 1 << col[i];
    }
}

static void rows(const rb_block_t *b, const uint8_t *data, size_t size)
{
    static char line[INFER_LINE_MAX], err[INFER_ERR_MAX];
    size_t off = 0;
    int col[FZ_MAX_INPUTS], ncols = -1;
    if (next_line(data, size, &off, line) == 0) {
        return; /* no header row */
    }
    if (infer_csv_header(b, line, col, &ncols, err, sizeof err) != 0) {
        check_err(err, 1);
        return;
    }
    check_header(b, col, ncols);
    for (long lineno = 2; next_line(data, size, &off, line) > 0; lineno++) {
        size_t len = strlen(line);
        if (len == INFER_LINE_MAX - 1 && line[len - 1] != '\n') {
            return; /* fgctl infer stops: line too long */
        }
        fx_q16_t in[FZ_MAX_INPUTS];
        int k = infer_csv_row(b, col, ncols, line, lineno, in, err, sizeof err);
        if (k == INFER_ROW_BAD) {
            check_err(err, lineno);
            return;
        }
        CHECK(k == INFER_ROW_OK || k == INFER_ROW_BLANK);
        if (k == INFER_ROW_OK) {
            eval_row(b, in);
        }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* The built-in rules, read once: reading them costs more than a row. */
    static rb_file_t *f;
    if (f == NULL) {
        char err[RB_ERR_MAX];
        f = calloc(1, sizeof *f);
        CHECK(f != NULL);
        CHECK(rb_read_fcl_text("built-in expert rules", fgctl_default_fcl, fgctl_default_fcl_len,
                               f, err, sizeof err) == 0);
    }
    if (size == 0 || size > 65536) {
        return 0;
    }
    rows(&f->block[data[0] % f->n_blocks], data + 1, size - 1);
    return 0;
}
