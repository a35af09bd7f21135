/* trainer_vote.c: `trainer vote`: one controller from the rule files of
 * independent runs, by the per-antecedent medoid (learn_vote.h). */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/trainer/learn_vote.h"
#include "host/trainer/trainer.h"

#define VOTE_MAX_BLOCKS RB_MAX_BLOCKS

static void vote_usage(FILE *f)
{
    fprintf(f,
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
            "\n"
            "  --base NAME   a block to vote (BG, BL, BR, ...); repeatable (default: every\n"
            "                block of the first file)\n"
            "  --into F      the blocks not voted come from F instead (which does not\n"
            "                vote), e.g. BL and BR voted into a file with a BG learned\n"
            "                elsewhere; F must have every voted block (of any shape)\n"
            "  -o, --out F   the combined controller, written atomically (required)\n"
            "  --quiet       no summary line\n"
            "\n"
            "Exit codes: 0 done, 1 bad input (a file that does not read, or blocks that\n"
            "differ between files), 2 bad command line, 3 the output could not be written.\n");
}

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

static const struct option vote_options[] = {
    {"base", required_argument, NULL, 'b'},
    {"out", required_argument, NULL, 'o'},
    {"into", required_argument, NULL, 'i'},
    {"quiet", no_argument, NULL, 'q'},
    {"help", no_argument, NULL, 'h'},
    {NULL, 0, NULL, 0},
};

/* --base NAME, once per block. 0, or -1 reported. */
static int vote_base(vote_cmd_t *v, const char *arg)
{
    if (v->n_blocks == VOTE_MAX_BLOCKS) {
        fprintf(stderr, "trainer vote: more than %d --base; expected at most one per block\n",
                VOTE_MAX_BLOCKS);
        return -1;
    }
    for (int k = 0; k < v->n_blocks; k++) {
        if (strcmp(v->blocks[k], arg) == 0) {
            fprintf(stderr, "trainer vote: --base %s twice; expected each block once\n", arg);
            return -1;
        }
    }
    v->blocks[v->n_blocks++] = arg;
    return 0;
}

/* The command line: GO, or the exit code. */
static int vote_parse(vote_cmd_t *v, int argc, char **argv)
{
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, "ho:", vote_options, NULL)) != -1) {
        switch (c) {
        case 'b':
            if (vote_base(v, optarg) != 0) {
                return TRAINER_EXIT_USAGE;
            }
            break;
        case 'o': v->out_path = optarg; break;
        case 'i': v->into_path = optarg; break;
        case 'q': v->quiet = 1; break;
        case 'h': vote_usage(stdout); return TRAINER_EXIT_OK;
        default: vote_usage(stderr); return TRAINER_EXIT_USAGE;
        }
    }
    v->n = argc - optind;
    v->names = (const char *const *)&argv[optind];
    if (v->out_path == NULL || v->n < 1) {
        fprintf(stderr, "trainer vote: %s\n",
                v->out_path == NULL ? "no -o OUT.fcl" : "no rule files to vote; expected one or more");
        vote_usage(stderr);
        return TRAINER_EXIT_USAGE;
    }
    if (v->n > LEARN_VOTE_MAX_FILES) {
        fprintf(stderr, "trainer vote: %d files; expected at most %d\n", v->n, LEARN_VOTE_MAX_FILES);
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
