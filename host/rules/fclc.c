/* fclc.c: the FCL compiler's command line (see fclc.h). */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/num.h"
#include "host/rules/fclc.h"
#include "rb_util.h"

typedef enum { FCLC_MODE_C, FCLC_MODE_H, FCLC_MODE_FLL, FCLC_MODE_FCL } fclc_mode_t;

typedef struct {
    const char *prog;
    const char *input;
    const char *output; /* NULL or "-": stdout */
    const char *prefix;
    const char *block;  /* --fll */
    int resolution;
    int header;
    int fcl;
} fclc_args_t;

typedef struct {
    const fclc_args_t *a;
    const rb_file_t *f;
    const rb_block_t *b;
    fclc_mode_t mode;
    char prefix[65];
} fclc_job_t;

static void fclc_usage(FILE *out, const char *prog)
{
    fprintf(out,
            "usage: %s FILE.fcl [-o OUT] [--prefix NAME] [--header]\n"
            "       %s FILE.fcl --fll BLOCK [-o OUT] [--resolution N]\n"
            "       %s FILE.fcl --fcl [-o OUT]\n"
            "\n"
            "Compile a rule-base file in FCL (IEC 61131-7; the dialect is docs/fcl.md).\n"
            "  (default)         C source with const fz_engine_t tables, one per\n"
            "                    FUNCTION_BLOCK, named PREFIX_BLOCK\n"
            "  --header          the matching header (extern declarations) instead;\n"
            "                    also chosen when OUT ends in .h\n"
            "  --prefix NAME     symbol prefix (default: the input file's name)\n"
            "  --fll BLOCK       the block in fuzzylite 6.0's FLL language\n"
            "  --resolution N    centroid samples in the FLL (default 1000)\n"
            "  --fcl             the whole file as normalised FCL\n"
            "  -o OUT            write OUT atomically (default, or '-': stdout)\n"
            "  --help            this text\n"
            "\n"
            "Exit codes: 0 ok, 1 bad input file (FILE:LINE: message on stderr),\n"
            "2 usage error, 3 I/O error.\n",
            prog, prog, prog);
}

static int fclc_bad_usage(const char *prog, const char *what, const char *arg)
{
    fprintf(stderr, "%s: %s%s%s%s; see %s --help\n", prog, what, arg != NULL ? " '" : "",
            arg != NULL ? arg : "", arg != NULL ? "'" : "", prog);
    return FCLC_USAGE;
}

static int fclc_is_ident(const char *s)
{
    if (s == NULL || *s == '\0' || strlen(s) > 64 || (*s >= '0' && *s <= '9')) {
        return 0;
    }
    for (; *s != '\0'; s++) {
        if (!((*s >= 'A' && *s <= 'Z') || (*s >= 'a' && *s <= 'z') || (*s >= '0' && *s <= '9') ||
              *s == '_')) {
            return 0;
        }
    }
    return 1;
}

/* The default prefix: the input's base name up to its first '.', as an identifier. */
static void fclc_default_prefix(const char *path, char out[65])
{
    const char *base = strrchr(path, '/');
    base = base != NULL ? base + 1 : path;
    size_t k = 0;
    if (*base >= '0' && *base <= '9') {
        out[k++] = '_';
    }
    for (; *base != '\0' && *base != '.' && k < 64; base++) {
        char c = *base;
        int ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
        out[k++] = ok ? c : '_';
    }
    out[k] = '\0';
    if (k == 0) {
        snprintf(out, 65, "fcl");
    }
}

static int fclc_parse(int argc, char **argv, fclc_args_t *a, int *help)
{
    enum { O_PREFIX = 256, O_FLL, O_RES, O_FCL, O_HEADER };
    static const struct option opts[] = {
        {"output", required_argument, NULL, 'o'}, {"prefix", required_argument, NULL, O_PREFIX},
        {"fll", required_argument, NULL, O_FLL},  {"resolution", required_argument, NULL, O_RES},
        {"fcl", no_argument, NULL, O_FCL},        {"header", no_argument, NULL, O_HEADER},
        {"help", no_argument, NULL, 'h'},         {NULL, 0, NULL, 0},
    };
    const char *prog = a->prog;
    optind = 1;
    opterr = 0;
    for (int c; (c = getopt_long(argc, argv, ":o:h", opts, NULL)) != -1;) {
        switch (c) {
        case 'h': *help = 1; return 0;
        case 'o': a->output = optarg; break;
        case O_PREFIX:
            a->prefix = optarg;
            if (!fclc_is_ident(a->prefix)) {
                return fclc_bad_usage(prog, "the prefix must be a C identifier of at most 64 characters, not", a->prefix);
            }
            break;
        case O_FLL: a->block = optarg; break;
        case O_RES: {
            long r;
            if (num_long(optarg, 1, 1000000, &r) != 0) {
                return fclc_bad_usage(prog, "the resolution must be a whole number from 1 to 1000000, not", optarg);
            }
            a->resolution = (int)r;
            break;
        }
        case O_FCL: a->fcl = 1; break;
        case O_HEADER: a->header = 1; break;
        case ':': /* optopt: the option whose value is missing */
            return fclc_bad_usage(prog, optopt == 'o'        ? "missing the file after"
                                        : optopt == O_PREFIX ? "missing the name after"
                                        : optopt == O_FLL    ? "missing the block name after"
                                                             : "missing the number after",
                                  argv[optind - 1]);
        default: return fclc_bad_usage(prog, "unknown option", argv[optind - 1]);
        }
    }
    for (; optind < argc; optind++) {
        if (a->input != NULL) {
            return fclc_bad_usage(prog, "more than one input file:", argv[optind]);
        }
        a->input = argv[optind];
    }
    if (a->input == NULL) {
        return fclc_bad_usage(prog, "missing the input FILE.fcl", NULL);
    }
    if ((a->block != NULL) + a->fcl + a->header > 1) {
        return fclc_bad_usage(prog, "choose one of --fll, --fcl and --header", NULL);
    }
    return 0;
}

static int fclc_emit(const void *ctx, FILE *out)
{
    const fclc_job_t *j = ctx;
    switch (j->mode) {
    case FCLC_MODE_C: return rb_write_c(j->f, j->prefix, j->a->input, out);
    case FCLC_MODE_H: return rb_write_c_header(j->f, j->prefix, j->a->input, out);
    case FCLC_MODE_FLL: return rb_write_fll(j->b, j->a->resolution, out);
    case FCLC_MODE_FCL: return rb_write_fcl(j->f, out);
    }
    return -1;
}

static int fclc_ends_with(const char *s, const char *suffix)
{
    size_t n = strlen(s), k = strlen(suffix);
    return n >= k && strcmp(s + n - k, suffix) == 0;
}

static int fclc_run(const fclc_args_t *a, rb_file_t *f)
{
    char err[RB_ERR_MAX];
    char *text;
    size_t len;
    if (rb_slurp(a->input, &text, &len, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return FCLC_IO;
    }
    int rc = rb_read_fcl_text(a->input, text, len, f, err, sizeof err);
    free(text);
    if (rc != 0) {
        fprintf(stderr, "%s\n", err);
        return FCLC_BAD_INPUT;
    }
    int to_stdout = a->output == NULL || strcmp(a->output, "-") == 0;
    fclc_job_t job = {a, f, NULL, FCLC_MODE_C, {0}};
    if (a->block != NULL) {
        job.mode = FCLC_MODE_FLL;
        job.b = rb_find_block_const(f, a->block);
        if (job.b == NULL) {
            char list[RB_ERR_MAX];
            size_t k = 0;
            list[0] = '\0';
            for (int i = 0; i < f->n_blocks && k < sizeof list; i++) {
                int w = snprintf(list + k, sizeof list - k, "%s%s", i > 0 ? ", " : "", f->block[i].name);
                k += w > 0 ? (size_t)w : 0;
            }
            fprintf(stderr, "%s: no FUNCTION_BLOCK '%s' in %s, expected one of %s\n", a->prog,
                    a->block, a->input, list);
            return FCLC_USAGE;
        }
        if (rb_fll_check(job.b, err, sizeof err) != 0) {
            fprintf(stderr, "%s: cannot export to FLL: %s\n", a->input, err);
            return FCLC_BAD_INPUT;
        }
    } else if (a->fcl) {
        job.mode = FCLC_MODE_FCL;
    } else if (a->header || (!to_stdout && fclc_ends_with(a->output, ".h"))) {
        job.mode = FCLC_MODE_H;
    }
    if (a->prefix != NULL) {
        snprintf(job.prefix, sizeof job.prefix, "%s", a->prefix);
    } else {
        fclc_default_prefix(a->input, job.prefix);
    }
    /* "-" too: the atomic writer writes standard output in place. */
    if (rb_write_atomic(to_stdout ? "-" : a->output, fclc_emit, &job, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return FCLC_IO;
    }
    return FCLC_OK;
}

int fclc_main(int argc, char **argv)
{
    fclc_args_t a;
    memset(&a, 0, sizeof a);
    a.prog = (argc > 0 && argv != NULL && argv[0] != NULL) ? argv[0] : "fclc";
    a.resolution = 1000;
    int help = 0;
    int rc = fclc_parse(argc, argv, &a, &help);
    if (rc != 0) {
        return rc;
    }
    if (help) {
        fclc_usage(stdout, a.prog);
        return fflush(stdout) == 0 ? FCLC_OK : FCLC_IO;
    }
    rb_file_t *f = malloc(sizeof *f);
    if (f == NULL) {
        fprintf(stderr, "%s: out of memory\n", a.prog);
        return FCLC_IO;
    }
    rc = fclc_run(&a, f);
    free(f);
    return rc;
}
