/* sim_cmd_p2os.c: ./sim --world W --p2os ROBOT [--p2os-tcp PORT]: the
 * world's robot as a Pioneer on a pseudo-terminal or a TCP port, in real
 * time (sim_p2os.h, docs/p2os.md). */
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/hio_signal.h"
#include "host/io/num.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_cmds.h"
#include "host/simulator/sim_p2os.h"

enum { P2OS_EXIT_IO = 3 };
#define MAX_EMU 16

static volatile sig_atomic_t stop_flag;

static void on_signal(int sig)
{
    (void)sig;
    stop_flag = 1;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: sim --world FILE|NAME --p2os ROBOT [--p2os ROBOT ...] [options]\n"
            "\n"
            "Emulates the world's robot ROBOT as a Pioneer running P2OS (docs/p2os.md): a\n"
            "pseudo-terminal, or with --p2os-tcp a TCP port on 127.0.0.1 (as MobileSim on\n"
            "8101), that fgctl --hal p2os (or an ARIA program) connects to. The simulation\n"
            "runs in real time, one step per --dt of wall clock, and the robot sends an\n"
            "information packet every step. Prints, on stdout:\n"
            "  p2os: robot r1 on /dev/pts/5\n"
            "  p2os: r1 goal in the start frame 11.314,0.000 (world goal 9.00,9.00)\n"
            "and, at the end (SIGINT, SIGTERM, --time-limit):\n"
            "  p2os: r1 collisions 0 at goal yes ...\n"
            "\n"
            "Options:\n"
            "  --world FILE|NAME  the world (a file, or a built-in: sim --list-worlds)\n"
            "  --p2os ROBOT       a robot to emulate (repeat for more; each gets its own line)\n"
            "  --p2os-tcp PORT    listen on 127.0.0.1:PORT instead of a pty (the n-th robot\n"
            "                     on PORT + n - 1)\n"
            "  --subclass NAME    what the robot says it is: p2dx (default), or any Pioneer 2\n"
            "                     or 3 subclass of ARIA's params (p3dx-sh, p3at, ...)\n"
            "  --seed S           the simulation's seed (1)\n"
            "  --dt SECONDS       the step and information-packet period (0.1)\n"
            "  --watchdog S       stop a robot after S s without a packet (2)\n"
            "  --goal-radius M    the true pose within M of the goal counts as there (0.3)\n"
            "  --time-limit S     stop after S s of wall clock (default: run until a signal)\n"
            "  --verbose          log every command received, and those ignored or discarded\n"
            "                     (motors off) as such (stderr)\n"
            "  -h, --help         this text\n"
            "\n"
            "Exit codes: 0 ok (stopped by a signal or the time limit), 1 bad input (a world\n"
            "that does not load, an unknown robot), 2 bad command line, 3 no pty or port.\n");
}

/* The command line, with its defaults. */
typedef struct {
    const char *world;
    const char *robots[MAX_EMU];
    int n_robots;
    int port; /* 0: ptys */
    const char *subclass;
    uint64_t seed;
    double dt, watchdog, goal_r, tlimit;
    int verbose;
} p2os_args;

static p2os_args p2os_default_args(void)
{
    p2os_args a = {.subclass = "p2dx", .seed = 1, .dt = 0.1, .watchdog = 2.0, .goal_r = 0.3};
    return a;
}

static const char *p2os_see = "see sim --p2os --help\n";

/* The options into *a: 0, or the exit code (the message on stderr). */
static int p2os_args_parse(int argc, char **argv, p2os_args *a)
{
    enum { O_WORLD = 256, O_P2OS, O_TCP, O_SUBCLASS, O_SEED, O_DT, O_WATCHDOG, O_GOAL_R,
           O_TLIMIT, O_VERBOSE };
    static const struct option opts[] = {
        {"world", required_argument, NULL, O_WORLD},
        {"p2os", required_argument, NULL, O_P2OS},
        {"p2os-tcp", required_argument, NULL, O_TCP},
        {"subclass", required_argument, NULL, O_SUBCLASS},
        {"seed", required_argument, NULL, O_SEED},
        {"dt", required_argument, NULL, O_DT},
        {"watchdog", required_argument, NULL, O_WATCHDOG},
        {"goal-radius", required_argument, NULL, O_GOAL_R},
        {"time-limit", required_argument, NULL, O_TLIMIT},
        {"verbose", no_argument, NULL, O_VERBOSE},
        {NULL, 0, NULL, 0},
    };
    static const char *prog = "sim: p2os";
    optind = 1;
    opterr = 0;
    int bad = 0;
    for (int c; !bad && (c = getopt_long(argc, argv, ":", opts, NULL)) != -1;) {
        switch (c) {
        case O_WORLD: a->world = optarg; break;
        case O_P2OS:
            if (a->n_robots >= MAX_EMU) {
                fprintf(stderr, "sim: p2os: at most %d robots\n", MAX_EMU);
                return SIM_EXIT_USAGE;
            }
            a->robots[a->n_robots++] = optarg;
            break;
        case O_TCP:
            bad = num_opt_int(prog, "--p2os-tcp", optarg, 1, 65535, "a port, 1..65535", &a->port);
            break;
        case O_SUBCLASS: a->subclass = optarg; break;
        case O_SEED:
            bad = num_opt_u64(prog, "--seed", optarg, 0, UINT64_MAX, "an unsigned integer",
                              &a->seed);
            break;
        case O_DT:
            bad = num_opt_double(prog, "--dt", optarg, 0.01, 1.0, "0.01..1 s", &a->dt);
            break;
        case O_WATCHDOG:
            bad = num_opt_double(prog, "--watchdog", optarg, 0.1, 3600, "0.1..3600 s",
                                 &a->watchdog);
            break;
        case O_GOAL_R:
            bad = num_opt_double(prog, "--goal-radius", optarg, 0.001, 100, "0.001..100 m",
                                 &a->goal_r);
            break;
        case O_TLIMIT:
            bad = num_opt_double(prog, "--time-limit", optarg, 0.001, 1e9, "0.001..1e9 s",
                                 &a->tlimit);
            break;
        case O_VERBOSE: a->verbose = 1; break;
        default: return sim_opt_bad(prog, c, argv, p2os_see);
        }
    }
    if (bad) {
        return SIM_EXIT_USAGE;
    }
    if (optind < argc) {
        fprintf(stderr, "sim: p2os: unexpected '%s'; %s", argv[optind], p2os_see);
        return SIM_EXIT_USAGE;
    }
    if (a->world == NULL || a->n_robots == 0) {
        fprintf(stderr, "sim: p2os: %s; usage: sim --world FILE|NAME --p2os ROBOT [--p2os-tcp PORT]\n",
                a->world ? "no --p2os ROBOT" : "no --world");
        return SIM_EXIT_USAGE;
    }
    if (a->port > 0 && a->port + a->n_robots - 1 > 65535) {
        fprintf(stderr, "sim: p2os: --p2os-tcp %d + %d robots runs past port 65535\n", a->port,
                a->n_robots);
        return SIM_EXIT_USAGE;
    }
    return 0;
}

/* Each --p2os ROBOT's index in s: 0, or the exit code (the message on stderr). */
static int p2os_find_robots(sim_t *s, const world_t *w, const p2os_args *a, int *idx)
{
    for (int i = 0; i < a->n_robots; i++) {
        idx[i] = sim_robot_index(s, a->robots[i]);
        if (idx[i] < 0) {
            fprintf(stderr, "sim: p2os: world %s has no robot '%s'; it has:", w->name, a->robots[i]);
            for (int k = 0; k < sim_n_robots(s); k++) {
                fprintf(stderr, " %s", sim_robot(s, k)->name);
            }
            fprintf(stderr, "\n");
            return SIM_EXIT_INPUT;
        }
        for (int k = 0; k < i; k++) {
            if (idx[k] == idx[i]) {
                fprintf(stderr, "sim: p2os: robot '%s' given twice\n", a->robots[i]);
                return SIM_EXIT_USAGE;
            }
        }
    }
    return 0;
}

/* Where each robot is and its goal in its own start frame, before the run. */
static void p2os_announce(sim_t *s, sim_p2os **emu, const int *idx, int n)
{
    for (int i = 0; i < n; i++) {
        const world_robot *r = sim_robot(s, idx[i]);
        double th = r->deg * M_PI / 180.0;
        double dx = r->goal_x - r->x, dy = r->goal_y - r->y;
        printf("p2os: robot %s on %s\n", r->name, sim_p2os_where(emu[i]));
        printf("p2os: %s goal in the start frame %.3f,%.3f (world goal %.2f,%.2f)\n", r->name,
               cos(th) * dx + sin(th) * dy, -sin(th) * dx + cos(th) * dy, r->goal_x, r->goal_y);
    }
    fflush(stdout);
}

/* One line per robot after the run. */
static void p2os_summary(sim_t *s, sim_p2os **emu, const int *idx, int n, double goal_r)
{
    for (int i = 0; i < n; i++) {
        const world_robot *r = sim_robot(s, idx[i]);
        sim_pose p = sim_truth_pose(s, idx[i]);
        double gd = hypot(r->goal_x - p.x, r->goal_y - p.y);
        sim_p2os_stats st;
        sim_p2os_get_stats(emu[i], &st);
        printf("p2os: %s collisions %" PRIu32 " at goal %s (final %.2f,%.2f,%.0f deg, %.2f m "
               "from the goal, path %.2f m, %.1f s, %" PRIu64 " information packets, %" PRIu64
               " connections)\n",
               r->name, sim_collisions(s, idx[i]), gd <= goal_r ? "yes" : "no", p.x, p.y,
               p.theta * 180.0 / M_PI, gd, sim_distance(s, idx[i]), sim_time(s), st.sips, st.opens);
    }
    fflush(stdout);
}

/* The emulators made, announced, run to the end and summed up: the exit code. */
static int p2os_run(sim_t *s, const p2os_args *a, const int *idx)
{
    sim_p2os *emu[MAX_EMU];
    char err[WORLD_ERR_MAX];
    int rc = SIM_EXIT_OK;
    int made = 0;
    for (int i = 0; i < a->n_robots; i++) {
        sim_p2os_opts o = sim_p2os_default_opts();
        o.subclass = a->subclass;
        o.tcp_port = a->port > 0 ? a->port + i : 0;
        o.watchdog = a->watchdog;
        o.verbose = a->verbose;
        emu[i] = sim_p2os_create(s, idx[i], &o, err, sizeof err);
        if (emu[i] == NULL) {
            fprintf(stderr, "%s\n", err);
            rc = strstr(err, "subclass") ? SIM_EXIT_USAGE : P2OS_EXIT_IO;
            break;
        }
        made++;
    }
    if (rc == SIM_EXIT_OK) {
        p2os_announce(s, emu, idx, a->n_robots);
        hio_on_stop(on_signal);
        signal(SIGPIPE, SIG_IGN);
        sim_p2os_serve(s, emu, a->n_robots, a->dt, &stop_flag, a->tlimit);
        p2os_summary(s, emu, idx, a->n_robots, a->goal_r);
    }
    for (int i = 0; i < made; i++) {
        sim_p2os_destroy(emu[i]);
    }
    return rc;
}

int sim_cmd_p2os(int argc, char **argv)
{
    if (sim_opt_help(argc, argv)) {
        usage(stdout);
        return SIM_EXIT_OK;
    }
    if (argc > 1 && strcmp(argv[1], "p2os") == 0) {
        argc--; /* `sim p2os --p2os R ...` came with its whole command line */
        argv++;
    }
    p2os_args a = p2os_default_args();
    int rc = p2os_args_parse(argc, argv, &a);
    if (rc != 0) {
        return rc;
    }
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_load_arg(&w, a.world, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return SIM_EXIT_INPUT;
    }
    sim_t *s = sim_create(&w, a.seed, NULL);
    if (s == NULL) {
        fprintf(stderr, "sim: p2os: cannot create the simulation (out of memory)\n");
        world_free(&w);
        return SIM_EXIT_INPUT;
    }
    int idx[MAX_EMU];
    rc = p2os_find_robots(s, &w, &a, idx);
    if (rc == 0) {
        rc = p2os_run(s, &a, idx);
    }
    sim_destroy(s);
    world_free(&w);
    return rc;
}
