/* vw_cmd.c: ./sim view: LCM (live, or a log played) in, a web page out
 * (vw.h, docs/viewer.md). */
#include <getopt.h>
#include <lcm/lcm.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "host/io/hio_signal.h"
#include "host/io/num.h"
#include "host/simulator/sim_cmds.h"
#include "host/view/vw.h"
#include "host/view/vw_http.h"
#include "host/view/vw_log.h"
#include "host/view/vw_model.h"
#include "host/view/vw_path.h"
#include "lcmtypes/fgctl_control_t.h"
#include "host/io/hio_clock.h"

enum { VW_EXIT_OK = 0, VW_EXIT_INPUT = 1, VW_EXIT_USAGE = 2, VW_EXIT_IO = 3 };
#define VW_MAX_CHANNELS VW_MAX_ONLY

typedef struct {
    const char *lcm_url, *log_path, *bind, *session;
    const char *channel[VW_MAX_CHANNELS];
    int n_channels, port, quiet;
    double hz, speed;
} vw_opts;

typedef struct {
    vw_opts o;
    vw_model m;
    pthread_mutex_t lock;
    lcm_t *lcm;           /* live */
    vw_log log;           /* a log played */
    vw_player player;
    int playing_log;
    int64_t control_seq, sender_id;
} vw_app;

static volatile sig_atomic_t vw_stop;

static void on_signal(int sig)
{
    (void)sig;
    vw_stop = 1;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: sim view [--lcm URL | --log FILE] [--port N] [--bind ADDR] [options]\n"
            "\n"
            "A live view in the browser: it listens to the LCM channels of `sim serve` and\n"
            "the robot clients (docs/protocol-lcm.md) and serves a page on\n"
            "http://127.0.0.1:%d/ that draws the world, each robot with its footprint,\n"
            "heading, sonar and IR cones shaded by range, its path and goal, and beside it\n"
            "the controller's state (fgctl publishes it): the rule base, the selector's\n"
            "memory, the guard's bound when it binds, v and w asked and commanded, the\n"
            "rules that fired most strongly. In lockstep the page pauses, steps and resumes\n"
            "the run; it shows the shortest path on request. From another machine:\n"
            "ssh -L %d:127.0.0.1:%d ROBOT-PC, then open http://127.0.0.1:%d/.\n"
            "\n"
            "  --lcm URL        LCM provider (default: LCM's, $LCM_DEFAULT_URL or udpm with ttl 0)\n"
            "  --log FILE       play an LCM log (lcm-logger, fgctl --log) with a time slider\n"
            "                   instead of listening\n"
            "  --speed X        log: seconds of the log per second (1)\n"
            "  --port N         the page's TCP port (%d)\n"
            "  --bind ADDR      the address to listen on (127.0.0.1: this machine only;\n"
            "                   0.0.0.0 opens the page, and its pause button, to the network)\n"
            "  --session ID     watch this run only (default: the first one heard, and the\n"
            "                   next world announced by another session)\n"
            "  --channel NAME   take this channel only (repeatable; live or from a log):\n"
            "                   FGCTL_WORLD, FGCTL_STATUS, FGCTL_DESC_<robot>,\n"
            "                   FGCTL_FRAME_<robot>, FGCTL_STATE_<robot>; one that nothing\n"
            "                   comes on within 5 s is named in a warning\n"
            "  --hz HZ          page updates per second at most (20)\n"
            "  --quiet          no progress lines\n"
            "  -h, --help       this text\n"
            "\n"
            "SIGINT or SIGTERM ends it. Exit codes: 0 done, 1 bad input (a file that is not an\n"
            "LCM log, or has no fgctl channel), 2 bad command line (an unknown channel), 3 the\n"
            "port could not be opened (busy: choose another with --port), LCM could not be\n"
            "opened, or the log could not be read.\n",
            VW_DEFAULT_PORT, VW_DEFAULT_PORT, VW_DEFAULT_PORT, VW_DEFAULT_PORT, VW_DEFAULT_PORT);
}

static int parse_args(int argc, char **argv, vw_opts *o)
{
    enum { O_LCM = 256, O_LOG, O_PORT, O_BIND, O_SESSION, O_CHANNEL, O_HZ, O_SPEED, O_QUIET };
    static const struct option opts[] = {
        {"lcm", required_argument, NULL, O_LCM},         {"log", required_argument, NULL, O_LOG},
        {"port", required_argument, NULL, O_PORT},       {"bind", required_argument, NULL, O_BIND},
        {"session", required_argument, NULL, O_SESSION}, {"channel", required_argument, NULL, O_CHANNEL},
        {"hz", required_argument, NULL, O_HZ},           {"speed", required_argument, NULL, O_SPEED},
        {"quiet", no_argument, NULL, O_QUIET},           {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    memset(o, 0, sizeof *o);
    o->bind = "127.0.0.1";
    o->port = VW_DEFAULT_PORT;
    o->hz = 20;
    o->speed = 1;
    static const char *prog = "sim view";
    optind = 1;
    opterr = 0;
    int c;
    while ((c = getopt_long(argc, argv, ":h", opts, NULL)) != -1) {
        switch (c) {
        case O_LCM: o->lcm_url = optarg; break;
        case O_LOG: o->log_path = optarg; break;
        case O_BIND: o->bind = optarg; break;
        case O_SESSION: o->session = optarg; break;
        case O_QUIET: o->quiet = 1; break;
        case O_PORT:
            if (num_opt_int(prog, "--port", optarg, 1, 65535, "a port, 1..65535", &o->port) != 0) {
                return -1;
            }
            break;
        case O_HZ:
            if (num_opt_double(prog, "--hz", optarg, 1, 100, "1..100 Hz", &o->hz) != 0) {
                return -1;
            }
            break;
        case O_SPEED:
            if (num_opt_double(prog, "--speed", optarg, 0.01, 1000, "0.01..1000 times real time",
                               &o->speed) != 0) {
                return -1;
            }
            break;
        case O_CHANNEL:
            if (!vw_channel_known(optarg) || strncmp(optarg, "FGCTL_CMD_", 10) == 0 ||
                strcmp(optarg, "FGCTL_HELLO") == 0) {
                fprintf(stderr, "sim view: --channel '%s': unknown channel; expected FGCTL_WORLD, "
                        "FGCTL_STATUS, or FGCTL_DESC_, FGCTL_FRAME_ or FGCTL_STATE_ and a robot's "
                        "name (docs/protocol-lcm.md)\n", optarg);
                return -1;
            }
            if (o->n_channels == VW_MAX_CHANNELS) {
                fprintf(stderr, "sim view: --channel: at most %d\n", VW_MAX_CHANNELS);
                return -1;
            }
            o->channel[o->n_channels++] = optarg;
            break;
        case 'h': usage(stdout); exit(VW_EXIT_OK);
        default: (void)sim_opt_bad(prog, c, argv, ""); return -1;
        }
    }
    if (optind != argc) {
        fprintf(stderr, "sim view: unexpected argument '%s'\n", argv[optind]);
        return -1;
    }
    if (o->log_path != NULL && o->lcm_url != NULL) {
        fprintf(stderr, "sim view: --log and --lcm: one source at a time\n");
        return -1;
    }
    return 0;
}

static void on_lcm(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    vw_app *a = user;
    pthread_mutex_lock(&a->lock);
    (void)vw_model_feed(&a->m, ch, rb->data, rb->data_size);
    pthread_mutex_unlock(&a->lock);
}

/* A lockstep run's pause, step, resume: a control message to sim serve. */
static int control_live(vw_app *a, const char *op, char *msg, size_t len)
{
    int8_t code = strcmp(op, "pause") == 0    ? FGCTL_CONTROL_T_OP_PAUSE
                  : strcmp(op, "resume") == 0 ? FGCTL_CONTROL_T_OP_RESUME
                  : strcmp(op, "step") == 0   ? FGCTL_CONTROL_T_OP_STEP
                                              : 0;
    if (code == 0) {
        snprintf(msg, len, "'%s': a live run takes pause, step and resume", op);
        return -1;
    }
    if (!a->m.have_world || a->m.mode != 1) {
        snprintf(msg, len, "only a lockstep run of sim serve (--lockstep) can be paused");
        return -1;
    }
    fgctl_control_t c = {a->m.session, ++a->control_seq, a->sender_id, code};
    uint8_t buf[256];
    int n = fgctl_control_t_encoded_size(&c);
    if (n <= 0 || n > (int)sizeof buf || fgctl_control_t_encode(buf, 0, n, &c) != n ||
        lcm_publish(a->lcm, "FGCTL_CONTROL", buf, (unsigned)n) != 0) {
        snprintf(msg, len, "the control message could not be sent");
        return -1;
    }
    return 0;
}

static int control_log(vw_app *a, const char *op, const char *arg, char *msg, size_t len)
{
    vw_player *p = &a->player;
    if (strcmp(op, "pause") == 0) {
        p->playing = 0;
    } else if (strcmp(op, "resume") == 0 || strcmp(op, "play") == 0) {
        if (p->t >= vw_player_length(p)) {
            vw_player_seek(p, &a->m, 0);
        }
        p->playing = 1;
    } else if (strcmp(op, "step") == 0) {
        vw_player_step(p, &a->m);
    } else if (strcmp(op, "seek") == 0) {
        double t = 0;
        if (arg == NULL || num_double(arg, -HUGE_VAL, HUGE_VAL, &t) != 0) {
            snprintf(msg, len, "seek: t=SECONDS from the log's start");
            return -1;
        }
        vw_player_seek(p, &a->m, t);
    } else {
        snprintf(msg, len, "'%s': a log takes play, pause, step, resume and seek", op);
        return -1;
    }
    a->m.version++;
    return 0;
}

static int hook_control(void *user, const char *op, const char *arg, char *msg, size_t len)
{
    vw_app *a = user;
    return a->playing_log ? control_log(a, op, arg, msg, len) : control_live(a, op, msg, len);
}

static int hook_path(void *user, const char *robot, vw_buf *out, char *msg, size_t len)
{
    vw_app *a = user;
    return vw_path_json(&a->m, &a->lock, robot, out, msg, len);
}

/* The snapshot with what the page needs to know of the source. */
static void snapshot(vw_app *a, vw_buf *b)
{
    vw_buf extra;
    vw_buf_init(&extra);
    if (a->playing_log) {
        vw_put(&extra, "\"source\":\"log\",\"log\":{\"t\":%.3f,\"length\":%.3f,\"playing\":%d,"
                       "\"speed\":%g}", a->player.t, vw_player_length(&a->player),
               a->player.playing, a->player.speed);
    } else {
        vw_put(&extra, "\"source\":\"live\"");
    }
    vw_model_snapshot(&a->m, extra.p, b);
    vw_buf_free(&extra);
}

static int open_source(vw_app *a)
{
    char err[1024];
    if (a->o.log_path != NULL) {
        int io = 0;
        if (vw_log_read(&a->log, a->o.log_path, &io, err, sizeof err) != 0) {
            fprintf(stderr, "sim view: %s\n", err);
            return io ? VW_EXIT_IO : VW_EXIT_INPUT;
        }
        if (a->log.cut_short) {
            fprintf(stderr, "sim view: warning: %s; playing the %zu events before it\n", err,
                    a->log.n);
        }
        vw_player_init(&a->player, &a->log);
        a->player.speed = a->o.speed;
        a->playing_log = 1;
        return VW_EXIT_OK;
    }
    a->lcm = lcm_create(a->o.lcm_url);
    if (a->lcm == NULL) {
        fprintf(stderr, "sim view: --lcm %s: LCM could not be opened\n",
                a->o.lcm_url ? a->o.lcm_url : "(default)");
        return VW_EXIT_IO;
    }
    lcm_subscribe(a->lcm, "FGCTL_.*", on_lcm, a); /* --channel: the model filters */
    return VW_EXIT_OK;
}

static void progress(vw_app *a, vw_http *h)
{
    pthread_mutex_lock(&a->lock);
    unsigned long long taken = a->m.taken, bad = a->m.bad;
    int robots = a->m.n_robots;
    double t = a->m.t;
    pthread_mutex_unlock(&a->lock);
    fprintf(stderr, "\rsim view: %llu messages (%llu bad), %d robots, t %.1f s, %d viewers   ",
            taken, bad, robots, t, vw_http_clients(h));
    fflush(stderr);
}

/* A --channel that nothing came on: a typo, or a robot not in the run. */
static void warn_unheard(vw_app *a)
{
    pthread_mutex_lock(&a->lock);
    for (int i = 0; i < a->m.n_only; i++) {
        if (a->m.only_heard[i] == 0) {
            fprintf(stderr, "sim view: warning: --channel %s: nothing heard on it yet%s\n",
                    a->m.only[i], a->m.n_robots ? "; robots heard of:" : "");
            for (int k = 0; k < a->m.n_robots; k++) {
                fprintf(stderr, " %s", a->m.robot[k].name);
            }
            if (a->m.n_robots) {
                fprintf(stderr, "\n");
            }
        }
    }
    pthread_mutex_unlock(&a->lock);
}

static void run(vw_app *a, vw_http *h)
{
    vw_buf b;
    vw_buf_init(&b);
    const double period = 1.0 / a->o.hz;
    double last = hio_now(), last_pub = 0, last_progress = last, t0 = last;
    int warned = 0;
    uint64_t published = (uint64_t)-1;
    while (!vw_stop) {
        if (a->lcm != NULL) {
            lcm_handle_timeout(a->lcm, 10);
        } else {
            usleep(10000);
        }
        double now = hio_now();
        pthread_mutex_lock(&a->lock);
        if (a->playing_log) {
            vw_player_tick(&a->player, &a->m, now - last);
            if (a->player.playing) {
                a->m.version++; /* the slider moves */
            }
        }
        last = now;
        int due = now - last_pub >= period && a->m.version != published;
        if (due) {
            vw_buf_reset(&b);
            snapshot(a, &b);
            published = a->m.version;
            last_pub = now;
        }
        pthread_mutex_unlock(&a->lock);
        if (due && !b.oom) {
            vw_http_publish(h, b.p, b.n);
        }
        if (!warned && (now - t0 >= 5 || (a->playing_log && !a->player.playing))) {
            warned = 1;
            warn_unheard(a);
        }
        if (!a->o.quiet && now - last_progress >= 5) {
            last_progress = now;
            progress(a, h);
        }
    }
    vw_buf_free(&b);
}

int sim_cmd_view(int argc, char **argv)
{
    vw_app *a = calloc(1, sizeof *a);
    if (a == NULL) {
        fprintf(stderr, "sim view: out of memory\n");
        return VW_EXIT_IO;
    }
    if (parse_args(argc, argv, &a->o) != 0) {
        fprintf(stderr, "sim view: see sim view --help\n");
        free(a);
        return VW_EXIT_USAGE;
    }
    vw_model_init(&a->m, a->o.session);
    for (int i = 0; i < a->o.n_channels; i++) {
        (void)vw_model_only(&a->m, a->o.channel[i]); /* parse_args keeps to VW_MAX_CHANNELS */
    }
    pthread_mutex_init(&a->lock, NULL);
    a->sender_id = (int64_t)getpid() << 16 ^ (int64_t)time(NULL);
    int rc = open_source(a);
    char err[512];
    int fd = rc == VW_EXIT_OK ? vw_http_listen(a->o.bind, a->o.port, err, sizeof err) : -1;
    if (rc == VW_EXIT_OK && fd < 0) {
        fprintf(stderr, "sim view: %s\n", err);
        rc = VW_EXIT_IO;
    }
    vw_hooks hooks = {hook_control, hook_path, a};
    vw_http *h = fd >= 0 ? vw_http_start(fd, &a->m, &a->lock, &hooks, err, sizeof err) : NULL;
    if (fd >= 0 && h == NULL) {
        fprintf(stderr, "sim view: %s\n", err);
        close(fd);
        rc = VW_EXIT_IO;
    }
    if (h != NULL) {
        hio_on_stop(on_signal);
        signal(SIGPIPE, SIG_IGN);
        fprintf(stderr, "sim view: http://%s:%d/ — %s%s (Ctrl-C ends)\n", a->o.bind, a->o.port,
                a->playing_log ? "playing " : "listening on ",
                a->playing_log ? a->o.log_path : a->o.lcm_url ? a->o.lcm_url : "LCM's default URL");
        if (a->playing_log) {
            fprintf(stderr, "sim view: %zu events, %.1f s\n", a->log.n,
                    vw_player_length(&a->player));
        }
        run(a, h);
        if (!a->o.quiet) {
            progress(a, h);
            fprintf(stderr, "\n");
        }
        vw_http_stop(h);
    }
    if (a->lcm != NULL) {
        lcm_destroy(a->lcm);
    }
    vw_log_free(&a->log);
    vw_model_free(&a->m);
    pthread_mutex_destroy(&a->lock);
    free(a);
    return rc;
}
