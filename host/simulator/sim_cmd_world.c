/* sim_cmd_world.c: ./sim list-worlds, write-world, check-world. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "host/simulator/sim_cmds.h"
#include "host/simulator/suite.h"

int sim_cmd_list_worlds(int argc, char **argv)
{
    if (argc != 1) {
        fprintf(stderr, "sim: list-worlds takes no arguments (got '%s')\n", argv[1]);
        return SIM_EXIT_USAGE;
    }
    for (int i = 0; world_builtin_names[i]; i++) {
        printf("%-10s %s\n", world_builtin_names[i], world_builtin_summary(world_builtin_names[i]));
    }
    printf("%-10s %s\n", "gen-SEED", WORLD_GEN_SUMMARY);
    /* the benchmark suite's families (suite.h): world FAMILY-SEED */
    for (int f = 0; f < suite_n_families(); f++) {
        char name[WORLD_NAME_MAX];
        snprintf(name, sizeof name, "%s-SEED", suite_family_name(f));
        printf("%-10s %s\n", name, suite_family_summary(f));
    }
    return SIM_EXIT_OK;
}

int sim_cmd_write_world(int argc, char **argv)
{
    static const struct option opts[] = {
        {"output", required_argument, NULL, 'o'},
        {NULL, 0, NULL, 0},
    };
    static const char *usage = "usage: sim --write-world NAME [-o FILE]\n";
    const char *name = NULL, *out = "-";
    optind = 1;
    opterr = 0;
    for (int c; (c = getopt_long(argc, argv, ":o:", opts, NULL)) != -1;) {
        if (c != 'o') {
            return sim_opt_bad("sim: write-world", c, argv, usage);
        }
        out = optarg;
    }
    if (optind < argc) {
        name = argv[optind++];
    }
    if (optind < argc) {
        fprintf(stderr, "sim: write-world: one world at a time (got '%s' too)\n", argv[optind]);
        return SIM_EXIT_USAGE;
    }
    if (!name) {
        fprintf(stderr, "sim: write-world: no world; %s", usage);
        return SIM_EXIT_USAGE;
    }
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_builtin(&w, name, err, sizeof err) != 0) {
        fprintf(stderr, "sim: %s\n", err);
        return SIM_EXIT_INPUT;
    }
    int rc = world_save(&w, out, err, sizeof err); /* "-": standard output */
    world_free(&w);
    if (rc != 0) {
        fprintf(stderr, "sim: %s\n", err);
        return SIM_EXIT_IO;
    }
    return SIM_EXIT_OK;
}

int sim_cmd_check_world(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "sim: check-world takes one FILE; usage: sim --check-world FILE\n");
        return SIM_EXIT_USAGE;
    }
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_load(&w, argv[1], err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return SIM_EXIT_INPUT;
    }
    printf("%s: ok: world %s, %g x %g m, %d obstacles, %d robots\n", argv[1], w.name, w.width,
           w.height, w.n_obj, w.n_robots);
    world_free(&w);
    return SIM_EXIT_OK;
}
