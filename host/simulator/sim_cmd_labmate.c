/*
 * sim_cmd_labmate.c: ./sim --world W --labmate ROBOT: a Labmate behind an
 * SLCAN USB-CAN adapter on a pseudo-terminal (sim_labmate.h), in real time.
 * fgctl drives it with `fgctl --hal labmate slcan:/dev/pts/N --goal X,Y`.
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "hal/labmate/lm_slcan.h"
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

static void usage(FILE *f)
{
    fprintf(f,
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
            "robot that is not a labmate), 2 usage, 3 the pseudo-terminal failed.\n");
}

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

static int parse_num(const char *s, double lo, double hi, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s || *end || !(v >= lo && v <= hi)) {
        return -1;
    }
    *out = v;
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

int sim_cmd_labmate(int argc, char **argv)
{
    const char *world_arg = NULL, *robot = NULL, *link = NULL;
    uint64_t seed = 1;
    double time_limit = 0, goal_tol = 0.3;
    int quiet = 0;
    unsigned inject = 0;
    double refuse_f = 0;
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            usage(stdout);
            return SIM_EXIT_OK;
        }
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--quiet") == 0) {
            quiet = 1;
            continue;
        } else if (a[0] != '-' && !robot && i == 1) {
            robot = a; /* `sim --labmate ROBOT ...`: the table passed its name as argv[0] */
            continue;
        }
        if (!v) {
            fprintf(stderr, "sim: labmate: '%s' needs a value or is unknown\n", a);
            usage(stderr);
            return SIM_EXIT_USAGE;
        }
        double d;
        if (strcmp(a, "--world") == 0) {
            world_arg = v;
        } else if (strcmp(a, "--labmate") == 0) {
            robot = v;
        } else if (strcmp(a, "--link") == 0) {
            link = v;
        } else if (strcmp(a, "--seed") == 0) {
            char *end;
            errno = 0;
            unsigned long long s = strtoull(v, &end, 0);
            if (end == v || *end || errno || v[0] == '-') {
                fprintf(stderr, "sim: labmate: --seed '%s' is not an unsigned integer\n", v);
                return SIM_EXIT_USAGE;
            }
            seed = s;
        } else if (strcmp(a, "--time-limit") == 0) {
            if (parse_num(v, 0, 1e7, &d) != 0) {
                fprintf(stderr, "sim: labmate: --time-limit '%s' is not seconds >= 0\n", v);
                return SIM_EXIT_USAGE;
            }
            time_limit = d;
        } else if (strcmp(a, "--inject") == 0) {
            if (parse_inject(v, &inject) != 0) {
                fprintf(stderr, "sim: labmate: --inject '%s': expected forged-lf, extra-status "
                                "or bumper, comma-separated\n", v);
                return SIM_EXIT_USAGE;
            }
        } else if (strcmp(a, "--refuse-f") == 0) {
            if (parse_num(v, 0, 1e6, &refuse_f) != 0 || refuse_f != floor(refuse_f)) {
                fprintf(stderr, "sim: labmate: --refuse-f '%s' is not a count >= 0\n", v);
                return SIM_EXIT_USAGE;
            }
        } else if (strcmp(a, "--goal-tol") == 0) {
            if (parse_num(v, 0.01, 100, &d) != 0) {
                fprintf(stderr, "sim: labmate: --goal-tol '%s' is not metres in 0.01..100\n", v);
                return SIM_EXIT_USAGE;
            }
            goal_tol = d;
        } else {
            fprintf(stderr, "sim: labmate: unknown option '%s'\n", a);
            usage(stderr);
            return SIM_EXIT_USAGE;
        }
        i++;
    }
    if (!world_arg || !robot) {
        fprintf(stderr, "sim: labmate: needs --world and --labmate ROBOT\n");
        usage(stderr);
        return SIM_EXIT_USAGE;
    }
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_load_arg(&w, world_arg, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return SIM_EXIT_INPUT;
    }
    sim_t *s = sim_create(&w, seed, NULL);
    if (!s) {
        fprintf(stderr, "sim: labmate: cannot create the simulation (out of memory)\n");
        world_free(&w);
        return SIM_EXIT_INPUT;
    }
    int ri = sim_robot_index(s, robot);
    if (ri < 0) {
        fprintf(stderr, "sim: labmate: world %s has no robot '%s'\n", w.name, robot);
        sim_destroy(s);
        world_free(&w);
        return SIM_EXIT_INPUT;
    }
    sim_labmate *m = sim_labmate_create(s, ri, NULL, seed, err, sizeof err);
    if (!m) {
        fprintf(stderr, "sim: labmate: %s\n", err);
        sim_destroy(s);
        world_free(&w);
        return SIM_EXIT_INPUT;
    }
    if (!quiet) {
        sim_labmate_set_log(m, log_line, NULL);
    }
    sim_labmate_set_faults(m, inject);
    sim_labmate_refuse_f(m, (unsigned)refuse_f);

    sim_emu_pty pty;
    if (sim_emu_pty_open(&pty, 1, err, sizeof err) != 0) {
        fprintf(stderr, "sim: labmate: %s\n", err);
        sim_labmate_destroy(m);
        sim_destroy(s);
        world_free(&w);
        return SIM_EXIT_IO;
    }
    const char *pts = pty.path;
    char link_tmp[4096] = "";
    if (link) {
        snprintf(link_tmp, sizeof link_tmp, "%s.tmp%ld", link, (long)getpid());
        if (symlink(pts, link_tmp) != 0 || rename(link_tmp, link) != 0) {
            fprintf(stderr, "sim: labmate: --link %s: %s\n", link, strerror(errno));
            unlink(link_tmp);
            sim_emu_pty_close(&pty);
            sim_labmate_destroy(m);
            sim_destroy(s);
            world_free(&w);
            return SIM_EXIT_IO;
        }
    }

    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sigemptyset(&sa.sa_mask);
    sa.sa_handler = on_quit;
    sigaction(SIGTERM, &sa, NULL);
    sigaction(SIGINT, &sa, NULL);
    sa.sa_handler = on_usr;
    sigaction(SIGUSR1, &sa, NULL);
    sigaction(SIGUSR2, &sa, NULL);
    signal(SIGPIPE, SIG_IGN);

    const world_robot *wr = sim_robot(s, ri);
    printf("labmate: %s on %s (SLCAN adapter, CAN %u kbit/s; world %s, goal %.2f %.2f)\n",
           wr->name, pts, (unsigned)(lm_sl_bitrate(6) / 1000), w.name, wr->goal_x, wr->goal_y);
    fflush(stdout);

    lm_run r = {s, m, pty.master, quiet, time_limit, 0};
    sim_emu_loop loop = {
        .step = sim_labmate_default_def().step,
        .behind = 0.5,
        .stop = &lm_quit,
        .fds = lm_fds,
        .io = lm_io,
        .tick = lm_tick,
        .late = lm_late,
    };
    int rc = SIM_EXIT_OK;
    if (sim_emu_run(&loop, &r) != 0) {
        if (!r.failed) {
            fprintf(stderr, "sim: labmate: poll: %s\n", strerror(errno));
        }
        rc = SIM_EXIT_IO;
    }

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
    if (link) {
        unlink(link);
    }
    sim_emu_pty_close(&pty);
    sim_labmate_destroy(m);
    sim_destroy(s);
    world_free(&w);
    return rc;
}
