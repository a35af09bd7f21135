/* trainer_main.c: ./trainer, the learning side of fgctl. */
#include <stdio.h>
#include <string.h>

#include "host/trainer/pitt.h"
#include "host/trainer/trainer.h"

static void usage(FILE *f)
{
    fprintf(f,
            "usage: trainer [learn options]          learn a rule base (default: BG)\n"
            "       trainer eval [options]           score a controller in the simulator\n"
            "       trainer pitt [options]           learn a whole rule base with a GA (Pittsburgh)\n"
            "       trainer export FILE.fcl -o FILE.c  compile rules into C tables\n"
            "       trainer vote -o OUT.fcl FILE.fcl ...  one controller from several runs'\n"
            "\n"
            "See trainer learn --help, trainer eval --help, trainer vote --help,\n"
            "trainer export --help.\n"
            "Exit codes: 0 done, 1 bad input (file:line: message), 2 bad command line,\n"
            "3 a file could not be written, 5 learning stopped by a signal (files saved).\n");
}

int main(int argc, char **argv)
{
    if (argc >= 2 && (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0)) {
        usage(stdout);
        return TRAINER_EXIT_OK;
    }
    if (argc >= 2 && strcmp(argv[1], "export") == 0) {
        return trainer_export(argc - 1, argv + 1);
    }
    if (argc >= 2 && strcmp(argv[1], "eval") == 0) {
        return trainer_eval(argc - 1, argv + 1);
    }
    if (argc >= 2 && strcmp(argv[1], "vote") == 0) {
        return trainer_vote(argc - 1, argv + 1);
    }
    if (argc >= 2 && strcmp(argv[1], "pitt") == 0) {
        return trainer_pitt(argc - 1, argv + 1);
    }
    if (argc >= 2 && strcmp(argv[1], "learn") == 0) {
        return trainer_learn(argc - 1, argv + 1);
    }
    if (argc >= 2 && argv[1][0] != '-') {
        fprintf(stderr, "trainer: unknown command '%s'\n", argv[1]);
        usage(stderr);
        return TRAINER_EXIT_USAGE;
    }
    return trainer_learn(argc, argv);
}
