/* sim_cmd_serve.c: ./sim serve: the environment server over LCM
 * (host/simulator/sim_serve.h, docs/protocol-lcm.md). */
#include <float.h>
#include <getopt.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/hio_signal.h"
#include "lcm/fgctl_msg.h"
#include "host/io/num.h"
#include "host/simulator/sim_cmds.h"
#include "host/simulator/sim_serve.h"

#define SERVE_EXIT_LCM 3

static const char *serve_usage =
    "usage: sim serve --world FILE|NAME [--seed S] [--lcm URL] [--lockstep] [--rate HZ]\n"
    "                 [--session ID] [--max-time S] [--quit-when-done] [--timeout S]\n"
    "                 [--drop-after S] [--goal-radius M] [--paused] [--pace X] [--quiet]\n";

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
            "  --paused           lockstep: wait for a resume or a step (the viewer's buttons,\n"
            "                     sim view; FGCTL_CONTROL) before the first step\n"
            "  --pace X           lockstep: at most X simulated seconds per wall second (1:\n"
            "                     as fast as real time, to watch); default: as fast as the\n"
            "                     clients answer\n"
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

/* The options into o, *world and *url: 0, 1 after --help, or an exit code
 * (SIM_EXIT_USAGE, the message on stderr). */
static int serve_args(int argc, char **argv, sim_serve_opts *po, const char **world,
                      const char **lcm)
{
    enum { O_WORLD = 256, O_LCM, O_SESSION, O_SEED, O_RATE, O_MAX_TIME, O_TIMEOUT, O_DROP,
           O_GOAL_R, O_PACE, O_LOCKSTEP, O_PAUSED, O_QUIT_DONE, O_QUIET };
    static const struct option opts[] = {
        {"world", required_argument, NULL, O_WORLD},
        {"lcm", required_argument, NULL, O_LCM},
        {"session", required_argument, NULL, O_SESSION},
        {"seed", required_argument, NULL, O_SEED},
        {"rate", required_argument, NULL, O_RATE},
        {"max-time", required_argument, NULL, O_MAX_TIME},
        {"timeout", required_argument, NULL, O_TIMEOUT},
        {"drop-after", required_argument, NULL, O_DROP},
        {"goal-radius", required_argument, NULL, O_GOAL_R},
        {"pace", required_argument, NULL, O_PACE},
        {"lockstep", no_argument, NULL, O_LOCKSTEP},
        {"paused", no_argument, NULL, O_PAUSED},
        {"quit-when-done", no_argument, NULL, O_QUIT_DONE},
        {"quiet", no_argument, NULL, O_QUIET},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    static const char *prog = "sim: serve";
    optind = 1;
    opterr = 0;
    int bad = 0;
    for (int c; !bad && (c = getopt_long(argc, argv, ":h", opts, NULL)) != -1;) {
        switch (c) {
        case 'h': serve_help(stdout); return 1;
        case O_WORLD: *world = optarg; break;
        case O_LCM: *lcm = optarg; break;
        case O_LOCKSTEP: po->lockstep = 1; break;
        case O_PAUSED: po->start_paused = 1; break;
        case O_QUIT_DONE: po->quit_when_done = 1; break;
        case O_QUIET: po->log = NULL; break;
        case O_SESSION:
            if (!fgctl_msg_session_ok(optarg)) {
                fprintf(stderr, "sim: serve: --session '%s': expected 1..63 characters of "
                                "[A-Za-z0-9_.-]\n", optarg);
                return SIM_EXIT_USAGE;
            }
            po->session = optarg;
            break;
        case O_SEED:
            bad = num_opt_u64(prog, "--seed", optarg, 0, UINT64_MAX, "an unsigned integer",
                              &po->seed);
            break;
        case O_RATE:
            bad = num_opt_double(prog, "--rate", optarg, 0.1, 1000, "0.1..1000 Hz", &po->rate_hz);
            break;
        case O_MAX_TIME: /* > 0 */
            bad = num_opt_double(prog, "--max-time", optarg, DBL_TRUE_MIN, 1e8,
                                 "a positive number of seconds (up to 1e8)", &po->max_time);
            break;
        case O_TIMEOUT:
            bad = num_opt_double(prog, "--timeout", optarg, 0.01, 3600, "0.01..3600 s",
                                 &po->timeout);
            break;
        case O_DROP:
            bad = num_opt_double(prog, "--drop-after", optarg, 0.01, 86400, "0.01..86400 s",
                                 &po->drop_after);
            break;
        case O_GOAL_R:
            bad = num_opt_double(prog, "--goal-radius", optarg, 0.001, 100, "0.001..100 m",
                                 &po->goal_radius);
            break;
        case O_PACE:
            bad = num_opt_double(prog, "--pace", optarg, 0.001, 1e6,
                                 "0.001..1e6 simulated s per s", &po->pace);
            break;
        default: return sim_opt_bad(prog, c, argv, serve_usage);
        }
    }
    if (bad) {
        return SIM_EXIT_USAGE;
    }
    if (optind < argc) {
        fprintf(stderr, "sim: serve: unexpected '%s'\n%s", argv[optind], serve_usage);
        return SIM_EXIT_USAGE;
    }
    return 0;
}

int sim_cmd_serve(int argc, char **argv)
{
    sim_serve_opts o = sim_serve_default_opts();
    o.log = stderr;
    const char *world_arg = NULL, *url = NULL;
    int rc = serve_args(argc, argv, &o, &world_arg, &url);
    if (rc != 0) {
        return rc == 1 ? SIM_EXIT_OK : rc;
    }
    if ((o.start_paused || o.pace > 0) && !o.lockstep) {
        fprintf(stderr, "sim: serve: --paused and --pace are for --lockstep runs\n%s", serve_usage);
        return SIM_EXIT_USAGE;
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
    hio_on_stop(on_signal);
    rc = sim_serve_run(s, &serve_stop);
    if (rc == SERVE_EXIT_LCM) {
        fprintf(stderr, "sim: serve: LCM failed%s%s\n", url ? " on " : "", url ? url : "");
    }
    sim_serve_summary(s, stdout);
    fflush(stdout);
    sim_serve_destroy(s);
    return rc;
}
