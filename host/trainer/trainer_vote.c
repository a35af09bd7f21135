/* trainer_vote.c: `trainer vote`: one controller from the rule files of
 * independent runs, by the per-antecedent medoid (learn_vote.h). */
#include <getopt.h> /* optind */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/trainer/learn_vote.h"
#include "host/trainer/trainer.h"
#include "host/trainer/trainer_optab.h"

#define VOTE_MAX_BLOCKS RB_MAX_BLOCKS

enum { GO = -1 };

/* A run of the command: its options and files. */
typedef struct {
    const char *blocks[VOTE_MAX_BLOCKS];
    int n_blocks, quiet;
    const char *out_path, *into_path;
    const char *const *names; /* the rule files, n of them */
    int n;
    rb_file_t **files;
    rb_file_t *out, *into;
} vote_cmd_t;

#define PROG "trainer vote"

/* --base NAME, once per block. 0, or -1 reported. */
static int set_base(const char *prog, const char *opt, const char *arg, void *vals,
                    const optab_row_t *row)
{
    (void)row;
    vote_cmd_t *v = vals;
    if (v->n_blocks == VOTE_MAX_BLOCKS) {
        fprintf(stderr, "%s: more than %d %s; expected at most one per block\n", prog,
                VOTE_MAX_BLOCKS, opt);
        return -1;
    }
    for (int k = 0; k < v->n_blocks; k++) {
        if (strcmp(v->blocks[k], arg) == 0) {
            fprintf(stderr, "%s: %s %s twice; expected each block once\n", prog, opt, arg);
            return -1;
        }
    }
    v->blocks[v->n_blocks++] = arg;
    return 0;
}

enum { O_BASE, O_INTO, O_OUT, O_QUIET, O_HELP };

#define F(f) OPTAB_FIELD(vote_cmd_t, f)

static const optab_row_t rows[] = {
    {"base", 0, O_BASE, OPTAB_SET, "NAME", .set = set_base,
     .help = "a block to vote (BG, BL, BR, ...); repeatable (default: every\n"
             "block of the first file)"},
    {"into", 0, O_INTO, OPTAB_STR, "F", F(into_path),
     .help = "the blocks not voted come from F instead (which does not\n"
             "vote), e.g. BL and BR voted into a file with a BG learned\n"
             "elsewhere; F must have every voted block (of any shape)"},
    {"out", 'o', O_OUT, OPTAB_STR, "F", F(out_path),
     .help = "the combined controller, written atomically (required)"},
    {"quiet", 0, O_QUIET, OPTAB_FLAG, F(quiet), .value = 1, .help = "no summary line"},
    {"help", 'h', O_HELP, OPTAB_HELP, .help = "this text"},
};

static const optab_t table = {
    PROG, rows, (int)(sizeof rows / sizeof rows[0]), 13,
    "usage: trainer vote [--base NAME ...] [--into BASE.fcl] -o OUT.fcl FILE.fcl ...\n"
    "\n"
    "Combines controllers learned by independent runs (trainer --runs N --keep-runs,\n"
    "or one run per machine of a cluster) into one: for every antecedent of each\n"
    "voted block, the message the runs chose that lies nearest all of theirs (the\n"
    "medoid: the smallest sum of term-rank distances; ties to the message more runs\n"
    "chose, then to the earliest file's). The blocks not voted, the variables and\n"
    "the rule weights come from the first file, or from --into's. `trainer --runs N\n"
    "--combine vote` does the same inside one command. See docs/trainer.md,\n"
    "\"Voting over runs\".\n"
    "\n",
    "\n"
    "Exit codes: 0 done, 1 bad input (a file that does not read, or blocks that\n"
    "differ between files), 2 bad command line, 3 the output could not be written.\n",
    1, /* the rule files */
};

/* The command line: GO, or the exit code. */
static int vote_parse(vote_cmd_t *v, int argc, char **argv)
{
    switch (optab_parse(&table, argc, argv, v, NULL, 0)) {
    case OPTAB_GO: break;
    case OPTAB_HELP_ASKED: optab_usage(&table, NULL, stdout); return TRAINER_EXIT_OK;
    default: return TRAINER_EXIT_USAGE;
    }
    v->n = argc - optind;
    v->names = (const char *const *)&argv[optind];
    if (v->out_path == NULL || v->n < 1) {
        fprintf(stderr, PROG ": %s\n",
                v->out_path == NULL ? "no -o OUT.fcl" : "no rule files to vote; expected one or more");
        optab_usage(&table, NULL, stderr);
        return TRAINER_EXIT_USAGE;
    }
    if (v->n > LEARN_VOTE_MAX_FILES) {
        fprintf(stderr, PROG ": %d files; expected at most %d\n", v->n, LEARN_VOTE_MAX_FILES);
        return TRAINER_EXIT_USAGE;
    }
    return GO;
}

/* The rule files and --into's. GO, or the exit code (reported). */
static int vote_read(vote_cmd_t *v)
{
    char err[RB_ERR_MAX + 4200];
    v->files = calloc((size_t)v->n, sizeof *v->files);
    v->out = calloc(1, sizeof *v->out);
    v->into = v->into_path != NULL ? calloc(1, sizeof *v->into) : NULL;
    if (v->files == NULL || v->out == NULL || (v->into_path != NULL && v->into == NULL)) {
        fprintf(stderr, "trainer vote: out of memory\n");
        return TRAINER_EXIT_INPUT;
    }
    for (int i = 0; i < v->n; i++) {
        v->files[i] = calloc(1, sizeof *v->files[i]);
        if (v->files[i] == NULL) {
            fprintf(stderr, "trainer vote: out of memory\n");
            return TRAINER_EXIT_INPUT;
        }
        if (rb_read_fcl_file(v->names[i], v->files[i], err, sizeof err) != 0) {
            fprintf(stderr, "trainer vote: %s\n", err);
            return TRAINER_EXIT_INPUT;
        }
    }
    if (v->into != NULL && rb_read_fcl_file(v->into_path, v->into, err, sizeof err) != 0) {
        fprintf(stderr, "trainer vote: --into: %s\n", err);
        return TRAINER_EXIT_INPUT;
    }
    return GO;
}

/* The voted blocks into v->out, then written. The exit code. */
static int vote_write(vote_cmd_t *v)
{
    char err[RB_ERR_MAX + 4200];
    rb_file_t *const *files = v->files;
    if (v->n_blocks == 0) {
        for (int k = 0; k < files[0]->n_blocks && k < VOTE_MAX_BLOCKS; k++) {
            v->blocks[v->n_blocks++] = files[0]->block[k].name;
        }
    }
    /* The first file (or --into's) with the voted blocks in place. Into
     * --into's file each voted block goes whole (the first file's, then
     * voted), so its old block may have another shape (the expert's BL has
     * no Heading in its rules, a learned one does). */
    rb_file_copy(v->out, v->into != NULL ? v->into : files[0]);
    for (int k = 0; v->into != NULL && k < v->n_blocks; k++) {
        rb_block_t *dst = rb_find_block(v->out, v->blocks[k]);
        const rb_block_t *src = rb_find_block_const(files[0], v->blocks[k]);
        if (dst == NULL && src != NULL) {
            fprintf(stderr, "trainer vote: --into %s: no function block %s; expected every "
                            "voted block\n", v->into_path, v->blocks[k]);
            return TRAINER_EXIT_INPUT;
        }
        if (src != NULL) {
            *dst = *src;
            rb_block_link(dst);
        }
    }
    for (int k = 0; k < v->n_blocks; k++) {
        if (learn_vote_block((const rb_file_t *const *)files, v->names, v->n, v->blocks[k], v->out,
                             err, sizeof err) != 0) {
            fprintf(stderr, "trainer vote: %s\n", err);
            return TRAINER_EXIT_INPUT;
        }
        if (!v->quiet) {
            printf("%s: %d of %d rules differ from %s's\n", v->blocks[k],
                   learn_vote_changed(v->out, files[0], v->blocks[k]),
                   rb_find_block_const(files[0], v->blocks[k])->n_rules, v->names[0]);
        }
    }
    if (rb_save_fcl(v->out, v->out_path, err, sizeof err) != 0) {
        fprintf(stderr, "trainer vote: %s\n", err);
        return TRAINER_EXIT_IO;
    }
    if (!v->quiet) {
        printf("wrote %s: the vote of %d files\n", v->out_path, v->n);
    }
    return TRAINER_EXIT_OK;
}

int trainer_vote(int argc, char **argv)
{
    vote_cmd_t v;
    memset(&v, 0, sizeof v);
    int rc = vote_parse(&v, argc, argv);
    if (rc != GO) {
        return rc;
    }
    rc = vote_read(&v);
    if (rc == GO) {
        rc = vote_write(&v);
    }
    if (v.files != NULL) {
        for (int i = 0; i < v.n; i++) {
            free(v.files[i]);
        }
    }
    free(v.files);
    free(v.out);
    free(v.into);
    return rc;
}
