/* fgctl_infer.c: `fgctl infer`, CSV rows of inputs through one function
 * block of a rule file, computed by the fixed-point core. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/fgctl/fgctl.h"
#include "app/fgctl/infer_csv.h"
#include "host/rules/rb.h"

static void infer_usage(FILE *f)
{
    fprintf(f,
            "usage: fgctl infer [--rules FILE.fcl] [--base NAME]\n"
            "\n"
            "Reads CSV rows of input values on standard input and writes CSV rows of\n"
            "the outputs, computed by the fixed-point core. The first row names the\n"
            "inputs (every input of the block, in any order); the output's first row\n"
            "names the outputs in the block's order.\n"
            "\n"
            "  --rules FILE.fcl  the rule file (default: the built-in expert controller)\n"
            "  --base NAME       the function block to run (default: the first; BG, BL, BR)\n"
            "  -h, --help        this text\n"
            "\n"
            "Exit codes: 0 done, 1 bad rule file or CSV row (file:line: message),\n"
            "2 bad command line, 3 I/O error.\n");
}

static int load_rules(const char *path, rb_file_t *f, char *err, size_t errlen)
{
    if (path == NULL) {
        return rb_read_fcl_text("built-in expert rules", fgctl_default_fcl, fgctl_default_fcl_len,
                                f, err, errlen);
    }
    return rb_read_fcl_file(path, f, err, errlen);
}

static int run_rows(const rb_block_t *b, const int *col_of_input, int ncols)
{
    char line[INFER_LINE_MAX];
    char err[INFER_ERR_MAX];
    fz_work_t *w = calloc(1, sizeof *w);
    if (w == NULL) {
        fprintf(stderr, "fgctl infer: out of memory\n");
        return FGCTL_EXIT_IO;
    }
    for (int o = 0; o < b->n_outputs; o++) {
        printf("%s%s", o ? "," : "", b->out[o].name);
    }
    printf("\n");
    long lineno = 1;
    int rc = FGCTL_EXIT_OK;
    while (fgets(line, sizeof line, stdin) != NULL) {
        lineno++;
        size_t len = strlen(line);
        if (len == sizeof line - 1 && line[len - 1] != '\n') {
            fprintf(stderr, "stdin:%ld: line too long, expected at most %d characters\n", lineno,
                    INFER_LINE_MAX - 2);
            rc = FGCTL_EXIT_INPUT;
            break;
        }
        fx_q16_t in[FZ_MAX_INPUTS], out[FZ_MAX_OUTPUTS];
        int k = infer_csv_row(b, col_of_input, ncols, line, lineno, in, err, sizeof err);
        if (k == INFER_ROW_BLANK) {
            continue;
        }
        if (k != INFER_ROW_OK) {
            fprintf(stderr, "%s\n", err);
            rc = FGCTL_EXIT_INPUT;
            break;
        }
        (void)fz_eval(&b->engine, w, in, out);
        for (int o = 0; o < b->n_outputs; o++) {
            printf("%s%.9g", o ? "," : "", rb_q16_to_double(out[o]));
        }
        printf("\n");
    }
    free(w);
    if (ferror(stdin)) {
        fprintf(stderr, "fgctl infer: reading stdin: %s\n", strerror(errno));
        rc = FGCTL_EXIT_IO;
    }
    if (fflush(stdout) != 0) {
        rc = FGCTL_EXIT_IO;
    }
    return rc;
}

int fgctl_infer(int argc, char **argv)
{
    const char *rules = NULL;
    const char *base = NULL;
    static const struct option opts[] = {
        {"rules", required_argument, NULL, 'r'},
        {"base", required_argument, NULL, 'b'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, "r:b:h", opts, NULL)) != -1) {
        switch (c) {
        case 'r': rules = optarg; break;
        case 'b': base = optarg; break;
        case 'h': infer_usage(stdout); return FGCTL_EXIT_OK;
        default: infer_usage(stderr); return FGCTL_EXIT_USAGE;
        }
    }
    if (optind != argc) {
        fprintf(stderr, "fgctl infer: unexpected argument '%s'\n", argv[optind]);
        infer_usage(stderr);
        return FGCTL_EXIT_USAGE;
    }
    rb_file_t *f = calloc(1, sizeof *f);
    if (f == NULL) {
        fprintf(stderr, "fgctl infer: out of memory\n");
        return FGCTL_EXIT_IO;
    }
    char err[RB_ERR_MAX];
    int rc = FGCTL_EXIT_OK;
    if (load_rules(rules, f, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        rc = FGCTL_EXIT_INPUT;
    } else {
        const rb_block_t *b = base ? rb_find_block_const(f, base) : &f->block[0];
        if (b == NULL) {
            fprintf(stderr, "%s: no function block '%s', expected one of:", rules ? rules : "built-in",
                    base);
            for (int i = 0; i < f->n_blocks; i++) {
                fprintf(stderr, " %s", f->block[i].name);
            }
            fprintf(stderr, "\n");
            rc = FGCTL_EXIT_INPUT;
        } else {
            char line[INFER_LINE_MAX];
            char why[INFER_ERR_MAX];
            int col[FZ_MAX_INPUTS];
            int n;
            if (fgets(line, sizeof line, stdin) == NULL) {
                fprintf(stderr, "stdin:1: no header row, expected the input names\n");
                rc = FGCTL_EXIT_INPUT;
            } else if (infer_csv_header(b, line, col, &n, why, sizeof why) != 0) {
                fprintf(stderr, "%s\n", why);
                rc = FGCTL_EXIT_INPUT;
            } else {
                rc = run_rows(b, col, n);
            }
        }
    }
    free(f);
    return rc;
}
