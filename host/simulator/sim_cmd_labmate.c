/*
 * sim_cmd_labmate.c: ./sim --world W --labmate ROBOT: a Labmate behind an
 * SLCAN USB-CAN adapter on a pseudo-terminal (sim_labmate.h), in real time.
 * fgctl drives it with `fgctl --hal labmate slcan:/dev/pts/N --goal X,Y`.
 */
#include <errno.h>
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hal/labmate/lm_slcan.h"
#include "host/io/hio_signal.h"
#include "host/io/num.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_cmds.h"
#include "host/simulator/sim_emu.h"
#include "host/simulator/sim_labmate.h"

static volatile sig_atomic_t lm_quit, lm_toggle_hb, lm_toggle_passive;

static void on_quit(int sig)
{
    (void)sig;
    lm_quit = 1;
}

static void on_usr(int sig)
{
    if (sig == SIGUSR1) {
        lm_toggle_hb = 1;
    } else {
        lm_toggle_passive = 1;
    }
}

static const char *lm_usage =
    "usage: sim --world FILE|NAME --labmate ROBOT [--seed S] [--link PATH]\n"
    "           [--time-limit S] [--goal-tol M] [--inject NOISE[,NOISE]]\n"
    "           [--refuse-f N] [--quiet]\n"
    "\n"
    "Emulates the Labmate ROBOT of the world on its CAN bus (docs/labmate-can.md)\n"
    "behind an SLCAN (Lawicel) USB-CAN adapter on a pseudo-terminal, in real time:\n"
    "the drive (node 2), sonar (node 3) and IR/bumper (node 5) controllers with\n"
    "their heartbeats, odometry and sensor frames; wheel commands from the PC are\n"
    "applied; the drive stops when the PC's heartbeat is lost for 0.5 s. Prints\n"
    "\"labmate: ROBOT on /dev/pts/N ...\"; drive it with\n"
    "  fgctl --hal labmate slcan:/dev/pts/N --goal X,Y\n"
    "(goals relative to the robot's start pose: the PC's pose is odometry).\n"
    "\n"
    "  --world FILE|NAME  the world (a file, or a built-in world: sim --list-worlds)\n"
    "  --labmate ROBOT    the robot to emulate (its model must be labmate)\n"
    "  --seed S           the simulation's seed (1)\n"
    "  --link PATH        also make PATH a symbolic link to the pty\n"
    "  --time-limit S     exit after S simulated seconds (default: run until a signal)\n"
    "  --goal-tol M       \"at goal\" within M metres of the world's goal (0.3)\n"
    "  --inject NOISE     line noise the adapter adds, for tests: forged-lf (every\n"
    "                     0.25 s \"t12 LF t70217F CR\", a forged heartbeat behind a\n"
    "                     LF), extra-status (an extra F20 after every F answer and\n"
    "                     one 0.1 s later, unprompted), bumper (the front bumper\n"
    "                     reads pressed)\n"
    "  --refuse-f N       refuse (BEL) the first N F commands\n"
    "  --quiet            no event lines on stderr\n"
    "  -h, --help         this text\n"
    "\n"
    "Signals: SIGTERM or SIGINT ends the run and prints\n"
    "  labmate: ROBOT collisions N at goal yes|no\n"
    "SIGUSR1 toggles dropping the drive's heartbeat (it keeps driving); SIGUSR2\n"
    "toggles the adapter's error-passive flag (F answers 0x24).\n"
    "\n"
    "Exit codes: 0 ended by a signal or the time limit, 1 bad input (the world, a\n"
    "robot that is not a labmate), 2 usage, 3 the pseudo-terminal failed.\n";

static void log_line(void *user, double t, const char *msg)
{
    (void)user;
    fprintf(stderr, "labmate: [%7.2f s] %s\n", t, msg);
}

/* --inject's comma-separated names -> SIM_LM_* bits; -1 for an unknown name. */
static int parse_inject(const char *v, unsigned *bits)
{
    static const struct {
        const char *name;
        unsigned bit;
    } tab[] = {{"forged-lf", SIM_LM_FORGE_LF},
               {"extra-status", SIM_LM_EXTRA_STATUS},
               {"bumper", SIM_LM_BUMPER_HELD}};
    const char *p = v;
    while (*p) {
        size_t n = strcspn(p, ",");
        size_t i = 0;
        while (i < sizeof tab / sizeof tab[0] &&
               !(strlen(tab[i].name) == n && strncmp(tab[i].name, p, n) == 0)) {
            i++;
        }
        if (i == sizeof tab / sizeof tab[0]) {
            return -1;
        }
        *bits |= tab[i].bit;
        p += n;
        if (*p == ',') {
            p++;
        }
    }
    return 0;
}

/* The emulator in real time (sim_emu.h): the step, the pty's bytes, the
 * faults the signals toggle. */
typedef struct {
    sim_t *s;
    sim_labmate *m;
    int master;
    int quiet;
    double time_limit;
    int failed; /* io reported its error */
} lm_run;

static void toggle_faults(lm_run *r)
{
    if (lm_toggle_hb) {
        lm_toggle_hb = 0;
        unsigned f = sim_labmate_faults(r->m) ^ SIM_LM_DROP_DRIVE_HB;
        sim_labmate_set_faults(r->m, f);
        if (!r->quiet) {
            log_line(NULL, sim_time(r->s), (f & SIM_LM_DROP_DRIVE_HB)
                                               ? "fault: the drive's heartbeat is dropped"
                                               : "fault cleared: the drive's heartbeat is back");
        }
    }
    if (lm_toggle_passive) {
        lm_toggle_passive = 0;
        unsigned f = sim_labmate_faults(r->m) ^ SIM_LM_BUS_PASSIVE;
        sim_labmate_set_faults(r->m, f);
        if (!r->quiet) {
            log_line(NULL, sim_time(r->s), (f & SIM_LM_BUS_PASSIVE)
                                               ? "fault: the adapter is error passive"
                                               : "fault cleared: the adapter is error active");
        }
    }
}

static int lm_fds(void *user, struct pollfd *pfd, int max)
{
    lm_run *r = user;
    (void)max;
    toggle_faults(r);
    pfd[0].fd = r->master;
    pfd[0].events = (short)(POLLIN | (sim_labmate_pending(r->m) > 0 ? POLLOUT : 0));
    pfd[0].revents = 0;
    return 1;
}

static int lm_io(void *user, const struct pollfd *pfd, int n, double now)
{
    lm_run *r = user;
    (void)now;
    if (n > 0 && (pfd[0].revents & POLLIN)) {
        uint8_t buf[4096];
        ssize_t got = read(r->master, buf, sizeof buf);
        if (got > 0) {
            sim_labmate_input(r->m, buf, (size_t)got);
        } else if (got < 0 && errno != EAGAIN && errno != EINTR && errno != EIO) {
            fprintf(stderr, "sim: labmate: read from the pty: %s\n", strerror(errno));
            r->failed = 1;
            return -1;
        }
    }
    size_t k;
    const uint8_t *out = sim_labmate_out_peek(r->m, &k);
    if (k > 0) {
        ssize_t wn = write(r->master, out, k);
        if (wn > 0) {
            sim_labmate_out_consume(r->m, (size_t)wn);
        }
    }
    return 0;
}

static int lm_tick(void *user, double now)
{
    lm_run *r = user;
    (void)now;
    sim_labmate_step(r->m);
    return r->time_limit > 0 && sim_time(r->s) >= r->time_limit;
}

/* Held up (SIGSTOP, an overloaded machine): no catching up. */
static void lm_late(void *user, double by)
{
    lm_run *r = user;
    if (!r->quiet) {
        char msg[96];
        snprintf(msg, sizeof msg, "fell behind real time by %.1f s: not catching up", by);
        log_line(NULL, sim_time(r->s), msg);
    }
}

/* The command line, with its defaults. */
typedef struct {
    const char *world, *robot, *link;
    uint64_t seed;
    double time_limit, goal_tol;
    int quiet;
    unsigned inject;
    int refuse_f;
} lm_args;

static lm_args lm_default_args(void)
{
    lm_args a = {.seed = 1, .goal_tol = 0.3};
    return a;
}

/* The options into *a: 0, or the exit code (the message on stderr). */
static int lm_args_parse(int argc, char **argv, lm_args *a)
{
    enum { O_WORLD = 256, O_LABMATE, O_LINK, O_SEED, O_TLIMIT, O_INJECT, O_REFUSE_F, O_GOAL_TOL,
           O_QUIET };
    static const struct option opts[] = {
        {"world", required_argument, NULL, O_WORLD},
        {"labmate", required_argument, NULL, O_LABMATE},
        {"link", required_argument, NULL, O_LINK},
        {"seed", required_argument, NULL, O_SEED},
        {"time-limit", required_argument, NULL, O_TLIMIT},
        {"inject", required_argument, NULL, O_INJECT},
        {"refuse-f", required_argument, NULL, O_REFUSE_F},
        {"goal-tol", required_argument, NULL, O_GOAL_TOL},
        {"quiet", no_argument, NULL, O_QUIET},
        {NULL, 0, NULL, 0},
    };
    static const char *prog = "sim: labmate";
    optind = 1;
    opterr = 0;
    int bad = 0;
    for (int c; !bad && (c = getopt_long(argc, argv, ":", opts, NULL)) != -1;) {
        switch (c) {
        case O_WORLD: a->world = optarg; break;
        case O_LABMATE: a->robot = optarg; break;
        case O_LINK: a->link = optarg; break;
        case O_QUIET: a->quiet = 1; break;
        case O_SEED:
            bad = num_opt_u64(prog, "--seed", optarg, 0, UINT64_MAX, "an unsigned integer",
                              &a->seed);
            break;
        case O_TLIMIT:
            bad = num_opt_double(prog, "--time-limit", optarg, 0, 1e7, "seconds, 0..1e7",
                                 &a->time_limit);
            break;
        case O_INJECT:
            if (parse_inject(optarg, &a->inject) != 0) {
                fprintf(stderr, "sim: labmate: --inject '%s': expected forged-lf, extra-status "
                                "or bumper, comma-separated\n", optarg);
                return SIM_EXIT_USAGE;
            }
            break;
        case O_REFUSE_F:
            bad = num_opt_int(prog, "--refuse-f", optarg, 0, 1000000, "a count, 0..1000000",
                              &a->refuse_f);
            break;
        case O_GOAL_TOL:
            bad = num_opt_double(prog, "--goal-tol", optarg, 0.01, 100, "metres in 0.01..100",
                                 &a->goal_tol);
            break;
        default: return sim_opt_bad(prog, c, argv, lm_usage);
        }
    }
    if (bad) {
        return SIM_EXIT_USAGE;
    }
    if (optind < argc) {
        fprintf(stderr, "sim: labmate: unexpected '%s'\n%s", argv[optind], lm_usage);
        return SIM_EXIT_USAGE;
    }
    if (!a->world || !a->robot) {
        fprintf(stderr, "sim: labmate: needs --world and --labmate ROBOT\n%s", lm_usage);
        return SIM_EXIT_USAGE;
    }
    return 0;
}

/* --link: PATH made a symbolic link to the pty, atomically. 0, or -1 (said). */
static int lm_link_make(const char *link, const char *pts)
{
    char link_tmp[4096];
    snprintf(link_tmp, sizeof link_tmp, "%s.tmp%ld", link, (long)getpid());
    if (symlink(pts, link_tmp) != 0 || rename(link_tmp, link) != 0) {
        fprintf(stderr, "sim: labmate: --link %s: %s\n", link, strerror(errno));
        unlink(link_tmp);
        return -1;
    }
    return 0;
}

/* SIGINT, SIGTERM end the run; SIGUSR1, SIGUSR2 toggle faults (toggle_faults). */
static void lm_signals(void)
{
    hio_on_stop(on_quit);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_usr;
    sigaction(SIGUSR1, &sa, NULL);
    sigaction(SIGUSR2, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);
}

/* The emulator on the pty in real time until a signal or the time limit:
 * the exit code. */
static int lm_serve(sim_t *s, sim_labmate *m, int master, const lm_args *a)
{
    lm_run r = {s, m, master, a->quiet, a->time_limit, 0};
    sim_emu_loop loop = {
        .step = sim_labmate_default_def().step,
        .behind = 0.5,
        .stop = &lm_quit,
        .fds = lm_fds,
        .io = lm_io,
        .tick = lm_tick,
        .late = lm_late,
    };
    if (sim_emu_run(&loop, &r) != 0) {
        if (!r.failed) {
            fprintf(stderr, "sim: labmate: poll: %s\n", strerror(errno));
        }
        return SIM_EXIT_IO;
    }
    return SIM_EXIT_OK;
}

/* The two lines after the run: where the robot ended, and the verdict. */
static void lm_summary(sim_t *s, sim_labmate *m, int ri, double goal_tol)
{
    const world_robot *wr = sim_robot(s, ri);
    sim_pose p = sim_truth_pose(s, ri);
    double v, om;
    sim_truth_speed(s, ri, &v, &om);
    sim_labmate_status st;
    sim_labmate_get_status(m, &st);
    double gd = hypot(wr->goal_x - p.x, wr->goal_y - p.y);
    printf("labmate: %s final (%.2f, %.2f, %.0f deg) speed %.3f m/s, %.2f m from the goal, "
           "path %.2f m, %.1f s simulated, %" PRIu64 " wheel commands, drive %s%s%s\n",
           wr->name, p.x, p.y, p.theta * 180.0 / M_PI, fabs(v), gd, sim_distance(s, ri),
           sim_time(s), st.wheel_cmds, (st.drive_status & LM_DRV_ENABLED) ? "enabled" : "stopped",
           (st.drive_status & LM_DRV_ESTOP) ? ", e-stop latched" : "",
           (st.drive_status & LM_DRV_PC_LOST) ? ", PC heartbeat lost" : "");
    printf("labmate: %s collisions %" PRIu32 " at goal %s\n", wr->name, sim_collisions(s, ri),
           gd <= goal_tol ? "yes" : "no");
    fflush(stdout);
}

/* The robot's emulator on a pty (and --link), announced, run and summed
 * up: the exit code. */
static int lm_run_robot(sim_t *s, const world_t *w, int ri, const lm_args *a)
{
    char err[WORLD_ERR_MAX];
    sim_labmate *m = sim_labmate_create(s, ri, NULL, a->seed, err, sizeof err);
    if (!m) {
        fprintf(stderr, "sim: labmate: %s\n", err);
        return SIM_EXIT_INPUT;
    }
    if (!a->quiet) {
        sim_labmate_set_log(m, log_line, NULL);
    }
    sim_labmate_set_faults(m, a->inject);
    sim_labmate_refuse_f(m, (unsigned)a->refuse_f);
    sim_emu_pty pty;
    if (sim_emu_pty_open(&pty, 1, err, sizeof err) != 0) {
        fprintf(stderr, "sim: labmate: %s\n", err);
        sim_labmate_destroy(m);
        return SIM_EXIT_IO;
    }
    if (a->link && lm_link_make(a->link, pty.path) != 0) {
        sim_emu_pty_close(&pty);
        sim_labmate_destroy(m);
        return SIM_EXIT_IO;
    }
    lm_signals();
    const world_robot *wr = sim_robot(s, ri);
    printf("labmate: %s on %s (SLCAN adapter, CAN %u kbit/s; world %s, goal %.2f %.2f)\n",
           wr->name, pty.path, (unsigned)(lm_sl_bitrate(6) / 1000), w->name, wr->goal_x,
           wr->goal_y);
    fflush(stdout);
    int rc = lm_serve(s, m, pty.master, a);
    lm_summary(s, m, ri, a->goal_tol);
    if (a->link) {
        unlink(a->link);
    }
    sim_emu_pty_close(&pty);
    sim_labmate_destroy(m);
    return rc;
}

int sim_cmd_labmate(int argc, char **argv)
{
    if (sim_opt_help(argc, argv)) {
        fputs(lm_usage, stdout);
        return SIM_EXIT_OK;
    }
    lm_args a = lm_default_args();
    if (argc > 1 && argv[1][0] != '-') {
        a.robot = argv[1]; /* `sim labmate ROBOT ...` (--labmate overrides it) */
        argc--;
        argv++;
    }
    int rc = lm_args_parse(argc, argv, &a);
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
    if (!s) {
        fprintf(stderr, "sim: labmate: cannot create the simulation (out of memory)\n");
        world_free(&w);
        return SIM_EXIT_INPUT;
    }
    int ri = sim_robot_index(s, a.robot);
    if (ri < 0) {
        fprintf(stderr, "sim: labmate: world %s has no robot '%s'\n", w.name, a.robot);
        rc = SIM_EXIT_INPUT;
    } else {
        rc = lm_run_robot(s, &w, ri, &a);
    }
    sim_destroy(s);
    world_free(&w);
    return rc;
}
