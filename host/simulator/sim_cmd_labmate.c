/*
 * sim_cmd_labmate.c: ./sim --world W --labmate ROBOT: a Labmate behind an
 * SLCAN USB-CAN adapter on a pseudo-terminal (sim_labmate.h), in real time.
 * fgctl drives it with `fgctl --hal labmate slcan:/dev/pts/N --goal X,Y`.
 */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <math.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>

#include "hal/labmate/lm_slcan.h"
#include "host/simulator/sim.h"
#include "host/simulator/sim_cmds.h"
#include "host/simulator/sim_labmate.h"
#include "host/io/hio_clock.h"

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

    int master = -1, slave = -1;
    char pts[256];
    struct termios raw;
    memset(&raw, 0, sizeof raw);
    cfmakeraw(&raw);
    raw.c_cflag |= CLOCAL | CREAD;
    cfsetispeed(&raw, B115200);
    cfsetospeed(&raw, B115200);
    if (openpty(&master, &slave, pts, &raw, NULL) != 0) {
        fprintf(stderr, "sim: labmate: cannot open a pseudo-terminal: %s\n", strerror(errno));
        sim_labmate_destroy(m);
        sim_destroy(s);
        world_free(&w);
        return SIM_EXIT_IO;
    }
    /* The emulator keeps the slave open, so the master never sees a hang-up
     * between clients. */
    fcntl(master, F_SETFL, fcntl(master, F_GETFL) | O_NONBLOCK);
    fcntl(master, F_SETFD, FD_CLOEXEC);
    fcntl(slave, F_SETFD, FD_CLOEXEC);
    char link_tmp[4096] = "";
    if (link) {
        snprintf(link_tmp, sizeof link_tmp, "%s.tmp%ld", link, (long)getpid());
        if (symlink(pts, link_tmp) != 0 || rename(link_tmp, link) != 0) {
            fprintf(stderr, "sim: labmate: --link %s: %s\n", link, strerror(errno));
            unlink(link_tmp);
            close(master);
            close(slave);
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

    const double step = sim_labmate_default_def().step;
    double base = hio_now();
    uint64_t k = 0;
    int rc = SIM_EXIT_OK;
    uint8_t buf[4096];
    while (!lm_quit) {
        if (lm_toggle_hb) {
            lm_toggle_hb = 0;
            unsigned f = sim_labmate_faults(m) ^ SIM_LM_DROP_DRIVE_HB;
            sim_labmate_set_faults(m, f);
            if (!quiet) {
                log_line(NULL, sim_time(s), (f & SIM_LM_DROP_DRIVE_HB)
                                                ? "fault: the drive's heartbeat is dropped"
                                                : "fault cleared: the drive's heartbeat is back");
            }
        }
        if (lm_toggle_passive) {
            lm_toggle_passive = 0;
            unsigned f = sim_labmate_faults(m) ^ SIM_LM_BUS_PASSIVE;
            sim_labmate_set_faults(m, f);
            if (!quiet) {
                log_line(NULL, sim_time(s), (f & SIM_LM_BUS_PASSIVE)
                                                ? "fault: the adapter is error passive"
                                                : "fault cleared: the adapter is error active");
            }
        }
        double now = hio_now();
        double due = base + (double)(k + 1) * step;
        if (now >= due) {
            if (now - due > 0.5) {
                /* Held up (SIGSTOP, an overloaded machine): no catching up. */
                if (!quiet) {
                    char msg[96];
                    snprintf(msg, sizeof msg, "fell behind real time by %.1f s: not catching up",
                             now - due);
                    log_line(NULL, sim_time(s), msg);
                }
                base = now - (double)k * step;
            }
            sim_labmate_step(m);
            k++;
            if (time_limit > 0 && sim_time(s) >= time_limit) {
                break;
            }
        }
        struct pollfd pfd = {master, POLLIN, 0};
        if (sim_labmate_pending(m) > 0) {
            pfd.events |= POLLOUT;
        }
        double wait = base + (double)(k + 1) * step - hio_now();
        int ms = wait > 0 ? (int)(wait * 1000.0) : 0;
        int pr = poll(&pfd, 1, ms);
        if (pr < 0 && errno != EINTR) {
            fprintf(stderr, "sim: labmate: poll: %s\n", strerror(errno));
            rc = SIM_EXIT_IO;
            break;
        }
        if (pr > 0 && (pfd.revents & POLLIN)) {
            ssize_t n = read(master, buf, sizeof buf);
            if (n > 0) {
                sim_labmate_input(m, buf, (size_t)n);
            } else if (n < 0 && errno != EAGAIN && errno != EINTR && errno != EIO) {
                fprintf(stderr, "sim: labmate: read from the pty: %s\n", strerror(errno));
                rc = SIM_EXIT_IO;
                break;
            }
        }
        size_t n;
        const uint8_t *out = sim_labmate_out_peek(m, &n);
        if (n > 0) {
            ssize_t wn = write(master, out, n);
            if (wn > 0) {
                sim_labmate_out_consume(m, (size_t)wn);
            }
        }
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
    close(master);
    close(slave);
    sim_labmate_destroy(m);
    sim_destroy(s);
    world_free(&w);
    return rc;
}
