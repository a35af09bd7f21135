/* sim_opt.c: what every ./sim subcommand's getopt_long parser shares
 * (sim_cmds.h): the message of its errors (every subcommand parses with
 * optstring ":..." and opterr = 0, so that the message names the
 * subcommand, not argv[0]), and the search for --help of the two
 * emulators. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "host/simulator/sim_cmds.h"

int sim_opt_bad(const char *prog, int c, char **argv, const char *usage)
{
    /* The option getopt_long stopped at: a long one is argv[optind - 1]; a
     * letter is optopt (it may sit inside a group such as -xy). */
    const char *last = argv[optind - 1];
    char letter[3] = {'-', (char)optopt, '\0'};
    const char *opt = strncmp(last, "--", 2) == 0 || optopt <= 0 || optopt > 127 ? last : letter;
    if (c == ':') {
        fprintf(stderr, "%s: %s needs a value\n%s", prog, opt, usage);
    } else {
        fprintf(stderr, "%s: unknown option '%s'\n%s", prog, opt, usage);
    }
    return SIM_EXIT_USAGE;
}

int sim_opt_help(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            return 1;
        }
    }
    return 0;
}
