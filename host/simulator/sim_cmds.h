/*
 * sim_cmds.h: the ./sim subcommands. Each is a function taking the
 * arguments after its name (argv[0] is the subcommand's name) and returning
 * the exit code: 0 ok, 1 bad input (a world that does not parse), 2 usage,
 * 3 an output file that cannot be written (host/io/aw.h reports every
 * write, flush and close error). sim_main.c dispatches through a table;
 * a new subcommand (serve, ...) is a new file plus one table entry.
 */
#ifndef SIM_CMDS_H
#define SIM_CMDS_H

#include <stddef.h>

#include "host/simulator/world.h"

enum { SIM_EXIT_OK = 0, SIM_EXIT_INPUT = 1, SIM_EXIT_USAGE = 2, SIM_EXIT_IO = 3 };

int sim_cmd_list_worlds(int argc, char **argv); /* sim_cmd_world.c */
int sim_cmd_write_world(int argc, char **argv); /* sim_cmd_world.c */
int sim_cmd_check_world(int argc, char **argv); /* sim_cmd_world.c */
int sim_cmd_run(int argc, char **argv);         /* sim_cmd_run.c */

/* Options: getopt_long, optstring ":..." and opterr = 0, numbers through
 * host/io/num.h. For getopt_long's ':' (a missing value) or '?' (an
 * unknown option): "PROG: OPT needs a value" or "PROG: unknown option
 * 'OPT'", then usage, on stderr; returns SIM_EXIT_USAGE (sim_opt.c). */
int sim_opt_bad(const char *prog, int c, char **argv, const char *usage);

/* 1 when -h or --help is anywhere in argv[1..]: for `sim --p2os` and `sim
 * --labmate`, whose robot option would otherwise take `sim --p2os --help`'s
 * --help as its value, and which print their help whatever else is there. */
int sim_opt_help(int argc, char **argv);

#endif /* SIM_CMDS_H */
