/* sim_opt.c: the message of a ./sim subcommand's getopt_long error
 * (sim_cmds.h): every subcommand parses with optstring ":..." and
 * opterr = 0, so that the message names the subcommand, not argv[0]. */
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
