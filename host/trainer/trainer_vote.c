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

int trainer_vote(int argc, char **argv)
{
    static const struct option opts[] = {
        {"base", required_argument, NULL, 'b'},
        {"out", required_argument, NULL, 'o'},
        {"into", required_argument, NULL, 'i'},
        {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *blocks[VOTE_MAX_BLOCKS];
    int n_blocks = 0, quiet = 0;
    const char *out_path = NULL, *into_path = NULL;
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, "ho:", opts, NULL)) != -1) {
        switch (c) {
        case 'b':
            if (n_blocks == VOTE_MAX_BLOCKS) {
                fprintf(stderr, "trainer vote: more than %d --base; expected at most one per block\n",
                        VOTE_MAX_BLOCKS);
                return TRAINER_EXIT_USAGE;
            }
            for (int k = 0; k < n_blocks; k++) {
                if (strcmp(blocks[k], optarg) == 0) {
                    fprintf(stderr, "trainer vote: --base %s twice; expected each block once\n",
                            optarg);
                    return TRAINER_EXIT_USAGE;
                }
            }
            blocks[n_blocks++] = optarg;
            break;
        case 'o': out_path = optarg; break;
        case 'i': into_path = optarg; break;
        case 'q': quiet = 1; break;
        case 'h': vote_usage(stdout); return TRAINER_EXIT_OK;
        default: vote_usage(stderr); return TRAINER_EXIT_USAGE;
        }
    }
    int n = argc - optind;
    if (out_path == NULL || n < 1) {
        fprintf(stderr, "trainer vote: %s\n",
                out_path == NULL ? "no -o OUT.fcl" : "no rule files to vote; expected one or more");
        vote_usage(stderr);
        return TRAINER_EXIT_USAGE;
    }
    if (n > LEARN_VOTE_MAX_FILES) {
        fprintf(stderr, "trainer vote: %d files; expected at most %d\n", n, LEARN_VOTE_MAX_FILES);
        return TRAINER_EXIT_USAGE;
    }
    int rc = TRAINER_EXIT_INPUT;
    char err[RB_ERR_MAX + 4200];
    const char *const *names = (const char *const *)&argv[optind];
    rb_file_t **files = calloc((size_t)n, sizeof *files);
    rb_file_t *out = calloc(1, sizeof *out);
    rb_file_t *into = into_path != NULL ? calloc(1, sizeof *into) : NULL;
    if (files == NULL || out == NULL || (into_path != NULL && into == NULL)) {
        fprintf(stderr, "trainer vote: out of memory\n");
        goto done;
    }
    for (int i = 0; i < n; i++) {
        files[i] = calloc(1, sizeof *files[i]);
        if (files[i] == NULL) {
            fprintf(stderr, "trainer vote: out of memory\n");
            goto done;
        }
        if (rb_read_fcl_file(names[i], files[i], err, sizeof err) != 0) {
            fprintf(stderr, "trainer vote: %s\n", err);
            goto done;
        }
    }
    if (into != NULL && rb_read_fcl_file(into_path, into, err, sizeof err) != 0) {
        fprintf(stderr, "trainer vote: --into: %s\n", err);
        goto done;
    }
    if (n_blocks == 0) {
        for (int k = 0; k < files[0]->n_blocks && k < VOTE_MAX_BLOCKS; k++) {
            blocks[n_blocks++] = files[0]->block[k].name;
        }
    }
    /* The first file (or --into's) with the voted blocks in place. Into
     * --into's file each voted block goes whole (the first file's, then
     * voted), so its old block may have another shape (the expert's BL has
     * no Heading in its rules, a learned one does). */
    rb_file_copy(out, into != NULL ? into : files[0]);
    for (int k = 0; into != NULL && k < n_blocks; k++) {
        rb_block_t *dst = rb_find_block(out, blocks[k]);
        const rb_block_t *src = rb_find_block_const(files[0], blocks[k]);
        if (dst == NULL && src != NULL) {
            fprintf(stderr, "trainer vote: --into %s: no function block %s; expected every "
                            "voted block\n", into_path, blocks[k]);
            goto done;
        }
        if (src != NULL) {
            *dst = *src;
            rb_block_link(dst);
        }
    }
    for (int k = 0; k < n_blocks; k++) {
        if (learn_vote_block((const rb_file_t *const *)files, names, n, blocks[k], out, err,
                             sizeof err) != 0) {
            fprintf(stderr, "trainer vote: %s\n", err);
            goto done;
        }
        if (!quiet) {
            printf("%s: %d of %d rules differ from %s's\n", blocks[k],
                   learn_vote_changed(out, files[0], blocks[k]),
                   rb_find_block_const(files[0], blocks[k])->n_rules, names[0]);
        }
    }
    if (rb_save_fcl(out, out_path, err, sizeof err) != 0) {
        fprintf(stderr, "trainer vote: %s\n", err);
        rc = TRAINER_EXIT_IO;
        goto done;
    }
    if (!quiet) {
        printf("wrote %s: the vote of %d files\n", out_path, n);
    }
    rc = TRAINER_EXIT_OK;
done:
    if (files != NULL) {
        for (int i = 0; i < n; i++) {
            free(files[i]);
        }
    }
    free(files);
    free(out);
    free(into);
    return rc;
}
