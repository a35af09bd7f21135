/*
 * sim_main.c: ./sim, the simulator's command line. Subcommands live in
 * their own files (sim_cmds.h); this file holds the table and --help.
 */
#include <stdio.h>
#include <string.h>

#include "host/simulator/sim_cmds.h"
#include "host/simulator/render.h"
#include "host/simulator/sim_serve.h"
#include "host/simulator/sim_p2os.h"
#include "host/simulator/sim_labmate.h"
#include "host/view/vw.h"

typedef struct {
    const char *name;    /* the subcommand, also accepted as --name */
    int (*fn)(int argc, char **argv);
    const char *usage;
} cmd_t;

static const cmd_t cmds[] = {
    {"list-worlds", sim_cmd_list_worlds, "sim --list-worlds"},
    {"write-world", sim_cmd_write_world, "sim --write-world NAME [-o FILE]   (atomic; - is stdout)"},
    {"check-world", sim_cmd_check_world, "sim --check-world FILE"},
    {"run", sim_cmd_run, "sim run --world FILE|NAME [--seed S] [--steps N] [--dt SECONDS]"},
    {"png", sim_cmd_png, "sim png --world FILE|NAME -o FILE.png [--px-per-m P] [--radius R]   (sim png --help)"},
    {"serve", sim_cmd_serve, "sim serve --world FILE|NAME [--lcm URL] [--lockstep] [...]   (sim serve --help)"},
    {"view", sim_cmd_view, "sim view [--lcm URL | --log FILE] [--port N] [--bind ADDR]   (sim view --help)"},
    {"p2os", sim_cmd_p2os, "sim --world FILE|NAME --p2os ROBOT [--p2os-tcp PORT] [...]   (sim p2os --help)"},
    {"labmate", sim_cmd_labmate, "sim --world FILE|NAME --labmate ROBOT [--link PATH] [...]   (sim labmate --help)"},
};

static void help(FILE *f)
{
    fprintf(f, "sim: the fgctl simulator (host/simulator, docs/world-format.md)\n\nusage:\n");
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        fprintf(f, "  %s\n", cmds[i].usage);
    }
    fprintf(f, "  sim --help\n\n"
               "run drives every robot of the world with a simple goal seeker (a demonstration,\n"
               "not the fuzzy controller) and prints each robot's outcome. --seed defaults to\n"
               "1, --steps to 3000 control steps, --dt to 0.1 s. NAME is a built-in world\n"
               "(--list-worlds); anything else is a file.\n\n"
               "exit codes: 0 ok, 1 bad input (a world that does not parse or validate, a file\n"
               "that cannot be read), 2 usage, 3 an output file (-o, --png, --frames) that\n"
               "cannot be written. Outputs are written atomically (a temporary file renamed\n"
               "into place); a device, FIFO or - (standard output) in place; a symbolic link\n"
               "is followed to its target.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        help(stderr);
        return SIM_EXIT_USAGE;
    }
    const char *a = argv[1];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0 || strcmp(a, "help") == 0) {
        help(stdout);
        return SIM_EXIT_OK;
    }
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--p2os") == 0) {
            return sim_cmd_p2os(argc, argv); /* sim --world W --p2os ROBOT */
        }
        if (strcmp(argv[i], "--labmate") == 0) {
            return sim_cmd_labmate(argc, argv); /* sim --world W --labmate ROBOT */
        }
    }
    const char *name = strncmp(a, "--", 2) == 0 ? a + 2 : a;
    for (size_t i = 0; i < sizeof cmds / sizeof cmds[0]; i++) {
        if (strcmp(name, cmds[i].name) == 0) {
            return cmds[i].fn(argc - 1, argv + 1);
        }
    }
    fprintf(stderr, "sim: unknown command '%s'; try sim --help\n", a);
    return SIM_EXIT_USAGE;
}
