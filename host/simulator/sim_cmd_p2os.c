/* sim_cmd_p2os.c: ./sim --world W --p2os ROBOT [--p2os-tcp PORT]: the
 * world's robot as a Pioneer on a pseudo-terminal or a TCP port, in real
 * time (sim_p2os.h, docs/p2os.md). */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/hio_signal.h"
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

static int num(const char *s, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || errno != 0 || !(v >= lo && v <= hi)) {
        return -1;
    }
    *out = v;
    return 0;
}

int sim_cmd_p2os(int argc, char **argv)
{
    const char *world_arg = NULL;
    const char *robots[MAX_EMU];
    int n_robots = 0;
    double port = 0, seed = 1, dt = 0.1, watchdog = 2.0, goal_r = 0.3, tlimit = 0;
    const char *subclass = "p2dx";
    int verbose = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-h") == 0 || strcmp(argv[i], "--help") == 0) {
            usage(stdout);
            return SIM_EXIT_OK;
        }
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "p2os") == 0 && i == 1) {
            continue;
        }
        if (strcmp(a, "--verbose") == 0) {
            verbose = 1;
            continue;
        }
        int bad = 0;
        if (v == NULL) {
            fprintf(stderr, "sim: p2os: '%s' needs a value, or is unknown; see sim --p2os --help\n", a);
            return SIM_EXIT_USAGE;
        }
        if (strcmp(a, "--world") == 0) {
            world_arg = v;
        } else if (strcmp(a, "--p2os") == 0) {
            if (n_robots >= MAX_EMU) {
                fprintf(stderr, "sim: p2os: at most %d robots\n", MAX_EMU);
                return SIM_EXIT_USAGE;
            }
            robots[n_robots++] = v;
        } else if (strcmp(a, "--p2os-tcp") == 0) {
            bad = num(v, 1, 65535, &port) != 0 || port != floor(port);
        } else if (strcmp(a, "--subclass") == 0) {
            subclass = v;
        } else if (strcmp(a, "--seed") == 0) {
            bad = num(v, 0, 1e18, &seed) != 0 || seed != floor(seed);
        } else if (strcmp(a, "--dt") == 0) {
            bad = num(v, 0.01, 1.0, &dt) != 0;
        } else if (strcmp(a, "--watchdog") == 0) {
            bad = num(v, 0.1, 3600, &watchdog) != 0;
        } else if (strcmp(a, "--goal-radius") == 0) {
            bad = num(v, 0.001, 100, &goal_r) != 0;
        } else if (strcmp(a, "--time-limit") == 0) {
            bad = num(v, 0.001, 1e9, &tlimit) != 0;
        } else {
            fprintf(stderr, "sim: p2os: unknown option '%s'; see sim --p2os --help\n", a);
            return SIM_EXIT_USAGE;
        }
        if (bad) {
            fprintf(stderr, "sim: p2os: %s '%s': out of range or not a number; see sim --p2os --help\n", a, v);
            return SIM_EXIT_USAGE;
        }
        i++;
    }
    if (world_arg == NULL || n_robots == 0) {
        fprintf(stderr, "sim: p2os: %s; usage: sim --world FILE|NAME --p2os ROBOT [--p2os-tcp PORT]\n",
                world_arg ? "no --p2os ROBOT" : "no --world");
        return SIM_EXIT_USAGE;
    }
    if (port > 0 && port + n_robots - 1 > 65535) {
        fprintf(stderr, "sim: p2os: --p2os-tcp %g + %d robots runs past port 65535\n", port, n_robots);
        return SIM_EXIT_USAGE;
    }
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_load_arg(&w, world_arg, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return SIM_EXIT_INPUT;
    }
    sim_t *s = sim_create(&w, (uint64_t)seed, NULL);
    if (s == NULL) {
        fprintf(stderr, "sim: p2os: cannot create the simulation (out of memory)\n");
        world_free(&w);
        return SIM_EXIT_INPUT;
    }
    int idx[MAX_EMU];
    for (int i = 0; i < n_robots; i++) {
        idx[i] = sim_robot_index(s, robots[i]);
        if (idx[i] < 0) {
            fprintf(stderr, "sim: p2os: world %s has no robot '%s'; it has:", w.name, robots[i]);
            for (int k = 0; k < sim_n_robots(s); k++) {
                fprintf(stderr, " %s", sim_robot(s, k)->name);
            }
            fprintf(stderr, "\n");
            sim_destroy(s);
            world_free(&w);
            return SIM_EXIT_INPUT;
        }
        for (int k = 0; k < i; k++) {
            if (idx[k] == idx[i]) {
                fprintf(stderr, "sim: p2os: robot '%s' given twice\n", robots[i]);
                sim_destroy(s);
                world_free(&w);
                return SIM_EXIT_USAGE;
            }
        }
    }
    sim_p2os *emu[MAX_EMU];
    int rc = SIM_EXIT_OK;
    int made = 0;
    for (int i = 0; i < n_robots; i++) {
        sim_p2os_opts o = sim_p2os_default_opts();
        o.subclass = subclass;
        o.tcp_port = port > 0 ? (int)port + i : 0;
        o.watchdog = watchdog;
        o.verbose = verbose;
        emu[i] = sim_p2os_create(s, idx[i], &o, err, sizeof err);
        if (emu[i] == NULL) {
            fprintf(stderr, "%s\n", err);
            rc = strstr(err, "subclass") ? SIM_EXIT_USAGE : P2OS_EXIT_IO;
            break;
        }
        made++;
    }
    if (rc == SIM_EXIT_OK) {
        for (int i = 0; i < n_robots; i++) {
            const world_robot *r = sim_robot(s, idx[i]);
            double th = r->deg * M_PI / 180.0;
            double dx = r->goal_x - r->x, dy = r->goal_y - r->y;
            printf("p2os: robot %s on %s\n", r->name, sim_p2os_where(emu[i]));
            printf("p2os: %s goal in the start frame %.3f,%.3f (world goal %.2f,%.2f)\n", r->name,
                   cos(th) * dx + sin(th) * dy, -sin(th) * dx + cos(th) * dy, r->goal_x, r->goal_y);
        }
        fflush(stdout);
        hio_on_stop(on_signal);
        signal(SIGPIPE, SIG_IGN);
        sim_p2os_serve(s, emu, n_robots, dt, &stop_flag, tlimit);
        for (int i = 0; i < n_robots; i++) {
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
    for (int i = 0; i < made; i++) {
        sim_p2os_destroy(emu[i]);
    }
    sim_destroy(s);
    world_free(&w);
    return rc;
}
