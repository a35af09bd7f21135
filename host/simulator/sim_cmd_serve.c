/* sim_cmd_serve.c: ./sim serve: the environment server over LCM
 * (host/simulator/sim_serve.h, docs/protocol-lcm.md). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lcm/fgctl_msg.h"
#include "host/simulator/sim_cmds.h"
#include "host/simulator/sim_serve.h"

#define SERVE_EXIT_LCM 3

static const char *serve_usage =
    "usage: sim serve --world FILE|NAME [--seed S] [--lcm URL] [--lockstep] [--rate HZ]\n"
    "                 [--session ID] [--max-time S] [--quit-when-done] [--timeout S]\n"
    "                 [--drop-after S] [--goal-radius M] [--quiet]\n";

static void serve_help(FILE *f)
{
    fprintf(f,
            "%s\n"
            "Runs the world and lets robot clients (fgctl --hal sim, or anything speaking\n"
            "docs/protocol-lcm.md) drive its robots over LCM. Each step the server publishes\n"
            "every robot's sensor frame on FGCTL_FRAME_<robot> and the truth on FGCTL_STATUS;\n"
            "it applies the commands on FGCTL_CMD_<robot>; FGCTL_WORLD and FGCTL_DESC_<robot>\n"
            "describe the world, each robot and its goal. Messages of another session, and\n"
            "stale or repeated ones, are ignored.\n"
            "\n"
            "  --world FILE|NAME  a world file, or a built-in world (sim --list-worlds)\n"
            "  --seed S           the simulation's seed (1)\n"
            "  --lcm URL          LCM provider (default: LCM's, $LCM_DEFAULT_URL or\n"
            "                     udpm://239.255.76.67:7667?ttl=0); memq:// is in-process only\n"
            "  --lockstep         step when every robot's client has answered the current\n"
            "                     frame (reproducible); default: real time at --rate\n"
            "  --rate HZ          steps per simulated second (10); real time: per second\n"
            "  --session ID       the run's session id, [A-Za-z0-9_.-]{1,63} (default random)\n"
            "  --max-time S       end after S simulated seconds (default: no limit)\n"
            "  --quit-when-done   end when every robot has reached its goal\n"
            "  --timeout S        real time: a client silent for S s has its robot stopped (0.5)\n"
            "  --drop-after S     a client silent for S s is released; in lockstep its robot\n"
            "                     is no longer waited for (5)\n"
            "  --goal-radius M    the true pose within M of the goal counts as reached (0.3)\n"
            "  --quiet            no event lines on stderr\n"
            "  -h, --help         this text\n"
            "\n"
            "In lockstep the server waits for every robot of the world until its client says\n"
            "goodbye (fgctl does on exit) or is silent for --drop-after. At the end it prints\n"
            "one line per robot (goal reached, path, collisions, final pose) on stdout.\n"
            "SIGINT or SIGTERM ends the run cleanly.\n"
            "\n"
            "Exit codes: 0 done (with --quit-when-done: every robot reached its goal);\n"
            "1 with --quit-when-done some robot did not (--max-time passed, every client left\n"
            "in lockstep, or a signal), or bad input (a world that does not parse or validate);\n"
            "2 bad command line; 3 LCM could not be opened or failed.\n",
            serve_usage);
}

static volatile sig_atomic_t serve_stop;

static void on_signal(int sig)
{
    (void)sig;
    serve_stop = 1;
}

static int parse_num(const char *s, double lo, double hi, double *out)
{
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || *end || errno || !(v >= lo && v <= hi)) {
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_seed(const char *s, uint64_t *out)
{
    char *end;
    errno = 0;
    unsigned long long v = strtoull(s, &end, 0);
    if (end == s || *end || errno || s[0] == '-') {
        return -1;
    }
    *out = v;
    return 0;
}

int sim_cmd_serve(int argc, char **argv)
{
    sim_serve_opts o = sim_serve_default_opts();
    o.log = stderr;
    const char *world_arg = NULL, *url = NULL;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            serve_help(stdout);
            return SIM_EXIT_OK;
        } else if (strcmp(a, "--lockstep") == 0) {
            o.lockstep = 1;
            continue;
        } else if (strcmp(a, "--quit-when-done") == 0) {
            o.quit_when_done = 1;
            continue;
        } else if (strcmp(a, "--quiet") == 0) {
            o.log = NULL;
            continue;
        } else if (v == NULL) {
            fprintf(stderr, "sim: serve: unknown option or missing value: '%s'\n%s", a,
                    serve_usage);
            return SIM_EXIT_USAGE;
        } else if (strcmp(a, "--world") == 0) {
            world_arg = v;
        } else if (strcmp(a, "--lcm") == 0) {
            url = v;
        } else if (strcmp(a, "--session") == 0) {
            if (!fgctl_msg_session_ok(v)) {
                fprintf(stderr, "sim: serve: --session '%s': expected 1..63 characters of "
                                "[A-Za-z0-9_.-]\n", v);
                return SIM_EXIT_USAGE;
            }
            o.session = v;
        } else if (strcmp(a, "--seed") == 0) {
            if (parse_seed(v, &o.seed) != 0) {
                fprintf(stderr, "sim: serve: --seed '%s' is not an unsigned integer\n%s", v,
                        serve_usage);
                return SIM_EXIT_USAGE;
            }
        } else if (strcmp(a, "--rate") == 0) {
            if (parse_num(v, 0.1, 1000, &o.rate_hz) != 0) {
                fprintf(stderr, "sim: serve: --rate '%s' is not in 0.1..1000 Hz\n", v);
                return SIM_EXIT_USAGE;
            }
        } else if (strcmp(a, "--max-time") == 0) {
            if (parse_num(v, 0, 1e8, &o.max_time) != 0 || o.max_time <= 0) {
                fprintf(stderr, "sim: serve: --max-time '%s' is not a positive number of "
                                "seconds (up to 1e8)\n", v);
                return SIM_EXIT_USAGE;
            }
        } else if (strcmp(a, "--timeout") == 0) {
            if (parse_num(v, 0.01, 3600, &o.timeout) != 0) {
                fprintf(stderr, "sim: serve: --timeout '%s' is not in 0.01..3600 s\n", v);
                return SIM_EXIT_USAGE;
            }
        } else if (strcmp(a, "--drop-after") == 0) {
            if (parse_num(v, 0.01, 86400, &o.drop_after) != 0) {
                fprintf(stderr, "sim: serve: --drop-after '%s' is not in 0.01..86400 s\n", v);
                return SIM_EXIT_USAGE;
            }
        } else if (strcmp(a, "--goal-radius") == 0) {
            if (parse_num(v, 0.001, 100, &o.goal_radius) != 0) {
                fprintf(stderr, "sim: serve: --goal-radius '%s' is not in 0.001..100 m\n", v);
                return SIM_EXIT_USAGE;
            }
        } else {
            fprintf(stderr, "sim: serve: unknown option '%s'\n%s", a, serve_usage);
            return SIM_EXIT_USAGE;
        }
        i++;
    }
    if (world_arg == NULL) {
        fprintf(stderr, "sim: serve: no --world\n%s", serve_usage);
        return SIM_EXIT_USAGE;
    }
    if (o.drop_after < o.timeout) {
        fprintf(stderr, "sim: serve: --drop-after %g s is shorter than --timeout %g s\n",
                o.drop_after, o.timeout);
        return SIM_EXIT_USAGE;
    }
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_load_arg(&w, world_arg, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return SIM_EXIT_INPUT;
    }
    if (w.n_robots < 1) {
        fprintf(stderr, "sim: serve: world %s has no robot; expected at least one\n", w.name);
        world_free(&w);
        return SIM_EXIT_INPUT;
    }
    sim_serve_t *s = sim_serve_create(&w, &o, url, NULL, err, sizeof err);
    world_free(&w);
    if (s == NULL) {
        fprintf(stderr, "sim: serve: %s\n", err);
        return strstr(err, "LCM") ? SERVE_EXIT_LCM : SIM_EXIT_INPUT;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    int rc = sim_serve_run(s, &serve_stop);
    if (rc == SERVE_EXIT_LCM) {
        fprintf(stderr, "sim: serve: LCM failed%s%s\n", url ? " on " : "", url ? url : "");
    }
    sim_serve_summary(s, stdout);
    fflush(stdout);
    sim_serve_destroy(s);
    return rc;
}
