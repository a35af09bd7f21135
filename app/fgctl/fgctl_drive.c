/* fgctl_drive.c: `fgctl --hal BACKEND [DEVICE] --goal X,Y`: drive a robot
 * to a goal with the controller, through any backend. */
#include <float.h>
#include <getopt.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/io/hio_signal.h"
#include "host/io/num.h"
#include "app/fgctl/fgctl.h"
#include "hal/svc/svc_hal.h"
#include "app/fgctl/fgctl_publish.h"
#include "host/control/ctl.h"

static volatile sig_atomic_t fgctl_stop_requested;

static void fgctl_on_signal(int sig)
{
    (void)sig;
    fgctl_stop_requested = 1;
}

static void drive_usage(FILE *f)
{
    fprintf(f,
            "usage: fgctl --hal BACKEND [DEVICE] [--goal X,Y] [options]\n"
            "\n"
            "Drives the robot to the goal (metres, in the frame the robot had at start,\n"
            "or the simulator's world frame), then stops it and exits 0.\n"
            "\n"
            "Backends in this build:\n");
    for (const fgctl_backend_t *const *b = fgctl_backends(); *b != NULL; b++) {
        fprintf(f, "  %s\n", (*b)->usage);
    }
    fprintf(f,
            "\n"
            "Options:\n"
            "  --goal X,Y         the goal, metres (the simulator can supply it)\n"
            "  --rules FILE.fcl   rule bases BG, BL, BR (default: built in)\n"
            "  --selector KIND    distance (default) or bearing\n"
            "  --guard on|off     the clearance guard (on): the forward speed is bounded\n"
            "                     so that the robot can stop short of what its sonars and\n"
            "                     IR see ahead, and it backs off from what comes too near;\n"
            "                     off: the paper's controller (with --leave off)\n"
            "  --leave on|off     the selector's DistBug leave (on): a wall follower goes\n"
            "                     back to goal seeking where its sonars see the way to\n"
            "                     the goal free for long enough to beat its memory\n"
            "  --rate HZ          control rate (10)\n"
            "  --time-limit S     give up after S seconds (default: none)\n"
            "  --robot NAME       which robot (simulator)\n"
            "  --lcm URL          LCM provider (simulator, --pose-lcm, --log)\n"
            "  --baud B           serial speed (p2os, labmate over slcan)\n"
            "  --subclass NAME    p2os: the robot's model (p3dx-sh, ...) when it names one\n"
            "                     fgctl does not know, or names it wrongly\n"
            "  --log FILE         record frames and commands as an LCM log\n"
            "  --pose-lcm CHANNEL take the pose from an external localiser\n"
            "  --publish URL      the live view (./sim view, docs/viewer.md): publish the\n"
            "                     controller's state after every step on LCM, and for a\n"
            "                     real robot its description and frames too; udpm without\n"
            "                     a ttl gets ttl=0. The simulator's robots publish their\n"
            "                     state on --lcm's URL without it\n"
            "  --quiet            no progress line\n"
            "  -h, --help         this text\n"
            "\n"
            "SIGINT or SIGTERM stops the robot and closes the link before exiting.\n"
            "At the end fgctl prints the steps, the distance, the overruns, the bumper\n"
            "steps and the link gaps. An overrun is a step that took longer than the\n"
            "control period, its computation plus its wait for readings that were\n"
            "due (a period after the last came): the robot went a period without a\n"
            "fresh command, because its readings came late or the host was too slow.\n"
            "Waiting for readings not yet due is not counted, nor the wait that ended\n"
            "a link gap (a time the robot fell silent and motion was stopped).\n"
            "Exit codes: 0 at the goal, 1 bad input (rules; a robot of a model fgctl\n"
            "does not know), 2 bad command line, 3 the --log file could not be created\n"
            "or written (instead of 0, 5 or 6), 4 robot link failed or lost,\n"
            "5 stopped by a signal, 6 time limit. The log is written atomically (a\n"
            "temporary file renamed into place at the end; a device, FIFO or - in\n"
            "place; a symbolic link to its target).\n");
}

static int parse_args(int argc, char **argv, fgctl_args_t *a)
{
    enum { O_GOAL = 256, O_RULES, O_SEL, O_RATE, O_TLIM, O_ROBOT, O_LCM, O_BAUD, O_LOG, O_POSE,
           O_QUIET, O_HAL, O_SUBCLASS, O_GUARD, O_LEAVE, O_PUBLISH };
    static const struct option opts[] = {
        {"hal", required_argument, NULL, O_HAL},      {"goal", required_argument, NULL, O_GOAL},
        {"rules", required_argument, NULL, O_RULES},  {"selector", required_argument, NULL, O_SEL},
        {"rate", required_argument, NULL, O_RATE},    {"time-limit", required_argument, NULL, O_TLIM},
        {"robot", required_argument, NULL, O_ROBOT},  {"lcm", required_argument, NULL, O_LCM},
        {"baud", required_argument, NULL, O_BAUD},    {"log", required_argument, NULL, O_LOG},
        {"pose-lcm", required_argument, NULL, O_POSE}, {"quiet", no_argument, NULL, O_QUIET},
        {"subclass", required_argument, NULL, O_SUBCLASS},
        {"guard", required_argument, NULL, O_GUARD},  {"leave", required_argument, NULL, O_LEAVE},
        {"publish", required_argument, NULL, O_PUBLISH},
        {"help", no_argument, NULL, 'h'},             {NULL, 0, NULL, 0},
    };
    memset(a, 0, sizeof *a);
    a->rate_hz = 10.0;
    a->selector = NAV_SEL_DISTANCE;
    optind = 1;
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case O_HAL:
            a->hal = optarg;
            /* The device is the next word when it is not an option. */
            if (optind < argc && argv[optind][0] != '-') {
                a->device = argv[optind++];
            }
            break;
        case O_GOAL:
            if (num_double_pair(optarg, ',', -DBL_MAX, DBL_MAX, &a->goal_x, &a->goal_y) != 0) {
                fprintf(stderr, "fgctl: --goal '%s': expected X,Y in metres, e.g. 4.5,-1\n", optarg);
                return -1;
            }
            a->have_goal = 1;
            break;
        case O_RULES: a->rules = optarg; break;
        case O_SEL:
            if (strcmp(optarg, "distance") == 0) {
                a->selector = NAV_SEL_DISTANCE;
            } else if (strcmp(optarg, "bearing") == 0) {
                a->selector = NAV_SEL_BEARING;
            } else {
                fprintf(stderr, "fgctl: --selector '%s': expected distance or bearing\n", optarg);
                return -1;
            }
            break;
        case O_RATE:
            if (num_double(optarg, 0.5, 1000, &a->rate_hz) != 0) {
                fprintf(stderr, "fgctl: --rate '%s': expected a rate in Hz from 0.5 to 1000\n", optarg);
                return -1;
            }
            break;
        case O_TLIM:
            if (num_double(optarg, 0, DBL_MAX, &a->time_limit) != 0) {
                fprintf(stderr, "fgctl: --time-limit '%s': expected seconds >= 0\n", optarg);
                return -1;
            }
            break;
        case O_ROBOT: a->robot = optarg; break;
        case O_LCM: a->lcm_url = optarg; break;
        case O_BAUD:
            if (num_long(optarg, 1, LONG_MAX, &a->baud) != 0) {
                fprintf(stderr, "fgctl: --baud '%s': expected a baud rate such as 9600\n", optarg);
                return -1;
            }
            break;
        case O_LOG: a->log_path = optarg; break;
        case O_SUBCLASS: a->subclass = optarg; break;
        case O_GUARD:
            if (ctl_parse_on_off("fgctl", "guard", optarg, &a->no_guard) != 0) {
                return -1;
            }
            break;
        case O_LEAVE:
            if (ctl_parse_on_off("fgctl", "leave", optarg, &a->no_leave) != 0) {
                return -1;
            }
            break;
        case O_POSE: a->pose_lcm = optarg; break;
        case O_PUBLISH: a->publish = optarg; break;
        case O_QUIET: a->quiet = 1; break;
        case 'h': drive_usage(stdout); exit(FGCTL_EXIT_OK);
        default: return -1;
        }
    }
    if (optind != argc) {
        fprintf(stderr, "fgctl: unexpected argument '%s'\n", argv[optind]);
        return -1;
    }
    if (a->hal == NULL) {
        fprintf(stderr, "fgctl: no --hal backend given\n");
        return -1;
    }
    return 0;
}

static const fgctl_backend_t *find_backend(const char *name)
{
    for (const fgctl_backend_t *const *b = fgctl_backends(); *b != NULL; b++) {
        if (strcmp((*b)->name, name) == 0) {
            return *b;
        }
    }
    return NULL;
}

static int exit_code(ctl_result_t r)
{
    switch (r) {
    case CTL_AT_GOAL: return FGCTL_EXIT_OK;
    case CTL_INTERRUPTED: return FGCTL_EXIT_SIGNAL;
    case CTL_TIMED_OUT: return FGCTL_EXIT_TIME;
    case CTL_BAD_ROBOT: return FGCTL_EXIT_INPUT;
    case CTL_LINK_LOST: return FGCTL_EXIT_LINK;
    }
    return FGCTL_EXIT_LINK;
}

/* --log and --pose-lcm around whatever backend --hal made (hal/svc):
 * 0, FGCTL_EXIT_IO when the log cannot be created, else non-zero. */
static int wrap_services(hal_t *hal, const fgctl_backend_t *be, const fgctl_args_t *a,
                         int *output_failed, char *err, size_t errlen)
{
    svc_opts so = svc_default_opts();
    so.session = be->name;
    so.log_path = a->log_path;
    so.pose_lcm = a->pose_lcm;
    so.lcm_url = a->lcm_url;
    so.have_goal = a->have_goal;
    so.goal_x = a->goal_x;
    so.goal_y = a->goal_y;
    so.quiet = a->quiet;
    so.output_failed = output_failed;
    int rc = svc_wrap(hal, &so, err, errlen);
    return rc == SVC_ERR_OUTPUT ? FGCTL_EXIT_IO : rc;
}

/* The built-in rules' text, parsed for their names (the live view's rule
 * text); NULL when out of memory (the rules are then shown by number). */
static rb_file_t *default_names(void)
{
    rb_file_t *f = calloc(1, sizeof *f);
    char err[RB_ERR_MAX];
    if (f != NULL && rb_read_fcl_text("built-in rules", fgctl_default_fcl,
                                      (size_t)fgctl_default_fcl_len, f, err, sizeof err) != 0) {
        free(f);
        f = NULL;
    }
    return f;
}

/* The live view's publisher for this run, or NULL when there is none (a
 * real robot without --publish) or it cannot open (a warning: the view is
 * not worth stopping a robot for). */
/* The controller's state of every step into the run's --log (hal/svc). */
static void record_state(void *user, const char *kind, const void *buf, int len)
{
    (void)svc_record((hal_t *)user, kind, buf, len);
}

/* backend: the backend itself (its session); h: what the loop drives (the
 * services around it, whose log takes the states). */
static fgctl_pub *open_publisher(const fgctl_args_t *a, const fgctl_backend_t *be, hal_t *backend,
                                 hal_t *h, const hal_robot_desc *robot, const rb_file_t *names)
{
    /* The simulator's robots always show (their frames are the server's);
     * a real robot when asked, and in its --log. */
    int is_sim = be->session != NULL;
    int logs = a->log_path != NULL;
    if (!is_sim && a->publish == NULL && !logs) {
        return NULL;
    }
    const char *session = is_sim ? be->session(backend) : a->hal;
    const char *url = a->publish ? a->publish : is_sim ? a->lcm_url : "";
    char err[256];
    fgctl_pub *p = fgctl_pub_open(url, session, !is_sim, names, err, sizeof err);
    if (p == NULL) {
        fprintf(stderr, "fgctl: --publish: %s; driving without the live view\n", err);
        return NULL;
    }
    fgctl_pub_robot(p, robot, a->goal_x, a->goal_y);
    if (logs) {
        fgctl_pub_sink(p, record_state, h);
    }
    return p;
}

int fgctl_drive(int argc, char **argv)
{
    fgctl_args_t a;
    if (parse_args(argc, argv, &a) != 0) {
        fprintf(stderr, "fgctl: see fgctl --hal %s --help\n", a.hal ? a.hal : "sim");
        return FGCTL_EXIT_USAGE;
    }
    const fgctl_backend_t *be = find_backend(a.hal);
    if (be == NULL) {
        fprintf(stderr, "fgctl: --hal %s: no such backend in this build; built:", a.hal);
        for (const fgctl_backend_t *const *b = fgctl_backends(); *b != NULL; b++) {
            fprintf(stderr, " %s", (*b)->name);
        }
        fprintf(stderr, "\n");
        return FGCTL_EXIT_USAGE;
    }

    /* The rules first: a typo in a file should not need a robot. */
    ctl_rules_t rules = ctl_rules_default();
    rb_file_t *file = NULL;
    char err[RB_ERR_MAX];
    if (a.rules != NULL) {
        file = calloc(1, sizeof *file);
        if (file == NULL || rb_read_fcl_file(a.rules, file, err, sizeof err) != 0 ||
            ctl_rules_from_file(file, a.rules, &rules, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", file ? err : "fgctl: out of memory");
            free(file);
            return FGCTL_EXIT_INPUT;
        }
    }

    hal_t hal = {NULL, NULL};
    int output_failed = 0;
    int crc = be->create(&a, &hal, err, sizeof err);
    hal_t backend = hal; /* the backend itself, for be->opened */
    if (crc == 0) {
        crc = wrap_services(&hal, be, &a, &output_failed, err, sizeof err);
    }
    if (crc != 0) {
        fprintf(stderr, "fgctl: --hal %s: %s\n", a.hal, err);
        free(file);
        return crc == FGCTL_EXIT_IO ? FGCTL_EXIT_IO : FGCTL_EXIT_USAGE;
    }
    hio_on_stop(fgctl_on_signal);

    int rc = FGCTL_EXIT_OK;
    int orc = hal_open(&hal);
    if (orc != HAL_OK) {
        fprintf(stderr, "fgctl: --hal %s: %s\n", a.hal, hal_error(&hal));
        hal_close(&hal);
        free(file);
        /* A robot that answers but is of a model we cannot read is bad
         * input, not a failed link: retrying will not help. */
        return orc == HAL_ERR_UNSUPPORTED ? FGCTL_EXIT_INPUT : FGCTL_EXIT_LINK;
    }
    if (be->opened != NULL) {
        be->opened(&backend, &a);
    }
    hal_robot_desc robot;
    nav_def_t def;
    if (hal_describe(&hal, &robot) != HAL_OK) {
        fprintf(stderr, "fgctl: --hal %s: %s\n", a.hal, hal_error(&hal));
        rc = FGCTL_EXIT_LINK;
    } else if (ctl_nav_def(&robot, &rules, &def, err, sizeof err) != 0) {
        fprintf(stderr, "fgctl: %s\n", err);
        rc = FGCTL_EXIT_INPUT;
    } else if (!a.have_goal &&
               (be->goal_from_robot == NULL ||
                be->goal_from_robot(&backend, &a.goal_x, &a.goal_y) != 0)) {
        fprintf(stderr, "fgctl: no goal: give --goal X,Y\n");
        rc = FGCTL_EXIT_USAGE;
    } else {
        (void)svc_set_goal(&hal, a.goal_x, a.goal_y); /* a goal the robot gave */
        def.selector = (nav_selector_t)a.selector;
        def.guard.enabled = a.no_guard ? 0 : 1;
        def.leave_step_m = a.no_leave ? 0 : def.leave_step_m;
        ctl_opts_t o = ctl_default_opts();
        o.goal_x = a.goal_x;
        o.goal_y = a.goal_y;
        o.rate_hz = a.rate_hz;
        o.time_limit = a.time_limit;
        o.quiet = a.quiet;
        o.stop_flag = &fgctl_stop_requested;
        rb_file_t *names = file != NULL ? file : default_names();
        fgctl_pub *pub = open_publisher(&a, be, &backend, &hal, &robot, names);
        o.on_control = pub != NULL ? fgctl_pub_step : NULL;
        o.user = pub;
        ctl_report_t rep;
        ctl_result_t r = ctl_run(&hal, &def, &o, &rep);
        fgctl_pub_close(pub);
        if (names != file) {
            free(names);
        }
        if (!a.quiet) {
            fprintf(stderr, "\n");
        }
        fprintf(stderr,
                "fgctl: %s after %.1f s, %llu steps, %.2f m travelled, %llu overruns, %llu "
                "bumper steps, %llu link gaps%s%s\n",
                ctl_result_str(r), rep.elapsed, (unsigned long long)rep.steps, rep.path_m,
                (unsigned long long)rep.overruns, (unsigned long long)rep.bumps,
                (unsigned long long)rep.link_gaps, rep.error[0] ? ": " : "", rep.error);
        rc = exit_code(r);
    }
    hal_stop(&hal);
    hal_close(&hal); /* closes --log: output_failed when it could not be written */
    free(file);
    /* A run that ended as asked (goal, signal, time limit) but lost its log
     * says so; a failed run keeps the code that says why it failed. */
    int ended = rc == FGCTL_EXIT_OK || rc == FGCTL_EXIT_SIGNAL || rc == FGCTL_EXIT_TIME;
    if (output_failed && ended) {
        rc = FGCTL_EXIT_IO;
    }
    return rc;
}
