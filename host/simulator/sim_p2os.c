/* sim_p2os.c: the robot's side of P2OS for a simulated Pioneer over a
 * pseudo-terminal or TCP (sim_p2os.h). */
#include "host/simulator/sim_p2os.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "hal/p2os/p2os_cmd.h"
#include "hal/p2os/p2os_io.h"
#include "hal/p2os/p2os_packet.h"
#include "hal/p2os/p2os_sip.h"
#include "host/simulator/sim_p2os_cmdtab.h"
#include "host/simulator/sim_p2os_motion.h"
#include "host/simulator/sim_emu.h"
#include "host/io/hio_clock.h"

enum { E_UNSYNC = 0, E_SYNC0 = 1, E_SYNC1 = 2, E_READY = 3, E_OPEN = 4 };

struct sim_p2os {
    sim_t *sim;
    int robot;
    sim_p2os_opts o;
    const p2os_params *pr;
    char name[32];
    char where[160];
    int is_tcp;
    int fd;   /* pty master or the client's socket; -1: none */
    int lfd;  /* TCP: the listening socket */
    int hung; /* pty: nobody has the slave side open */
    p2os_parser ps;

    int st;
    int motors, sonars;
    sim_p2os_motion mo;  /* the motion controller: modes, setpoints, limits */
    double last_tick;    /* sim time of the last tick: the period the output holds for */
    double ox, oy, oth;  /* the pose the counters are measured from */
    uint16_t rx0, ry0;   /* the counters there */
    int16_t rth0;
    double last_rx;      /* the last packet while open */
    int dog;             /* the watchdog has stopped the robot */

    atomic_int power;    /* 1 on, 0 off */
    int powered;         /* the state power was last seen in */
    pthread_mutex_t mu;  /* stats */
    sim_p2os_stats stats;
};

sim_p2os_opts sim_p2os_default_opts(void)
{
    sim_p2os_opts o;
    memset(&o, 0, sizeof o);
    o.subclass = "p2dx";
    o.tcp_port = 0;
    o.watchdog = 2.0;
    o.verbose = 0;
    o.log = NULL;
    return o;
}

static FILE *logf_(const sim_p2os *e)
{
    return e->o.log ? e->o.log : stderr;
}

static void set_err(char *err, size_t len, const char *fmt, const char *a, const char *b)
{
    if (err && len) {
        snprintf(err, len, fmt, a, b);
    }
}

static int open_pty(sim_p2os *e, char *err, size_t errlen)
{
    sim_emu_pty pty;
    char why[300];
    if (sim_emu_pty_open(&pty, 0, why, sizeof why) != 0) {
        set_err(err, errlen, "p2os: %s%s", why, "");
        return -1;
    }
    e->fd = pty.master;
    e->is_tcp = 0;
    snprintf(e->where, sizeof e->where, "%.150s", pty.path);
    return 0;
}

static int open_tcp(sim_p2os *e, char *err, size_t errlen)
{
    int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) {
        set_err(err, errlen, "p2os: socket: %s%s", strerror(errno), "");
        return -1;
    }
    int one = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    struct sockaddr_in a;
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_port = htons((uint16_t)e->o.tcp_port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (bind(fd, (struct sockaddr *)&a, sizeof a) != 0 || listen(fd, 4) != 0) {
        char port[16];
        snprintf(port, sizeof port, "%d", e->o.tcp_port);
        set_err(err, errlen, "p2os: cannot listen on 127.0.0.1:%s: %s", port, strerror(errno));
        close(fd);
        return -1;
    }
    e->lfd = fd;
    e->fd = -1;
    e->is_tcp = 1;
    snprintf(e->where, sizeof e->where, "tcp:127.0.0.1:%d", e->o.tcp_port);
    return 0;
}

sim_p2os *sim_p2os_create(sim_t *sim, int robot, const sim_p2os_opts *o, char *err, size_t errlen)
{
    sim_p2os_opts opt = o ? *o : sim_p2os_default_opts();
    if (opt.subclass == NULL) {
        opt.subclass = "p2dx";
    }
    if (sim == NULL || robot < 0 || robot >= sim_n_robots(sim)) {
        set_err(err, errlen, "p2os: no such robot in the world%s%s", "", "");
        return NULL;
    }
    const p2os_params *pr = p2os_params_for(opt.subclass);
    if (pr == NULL) {
        char names[512];
        set_err(err, errlen, "p2os: unknown subclass '%s'; expected one of %s", opt.subclass,
                p2os_params_names(names, sizeof names));
        return NULL;
    }
    if (!(opt.watchdog > 0) || opt.tcp_port < 0 || opt.tcp_port > 65535) {
        set_err(err, errlen, "p2os: a bad option (watchdog > 0 s, port 0..65535)%s%s", "", "");
        return NULL;
    }
    sim_p2os *e = calloc(1, sizeof *e);
    if (e == NULL) {
        set_err(err, errlen, "p2os: out of memory%s%s", "", "");
        return NULL;
    }
    e->sim = sim;
    e->robot = robot;
    e->o = opt;
    e->pr = pr;
    e->fd = -1;
    e->lfd = -1;
    snprintf(e->name, sizeof e->name, "%s", sim_robot(sim, robot)->name);
    p2os_parser_init(&e->ps);
    pthread_mutex_init(&e->mu, NULL);
    atomic_init(&e->power, 1);
    e->powered = 1;
    if ((opt.tcp_port > 0 ? open_tcp(e, err, errlen) : open_pty(e, err, errlen)) != 0) {
        pthread_mutex_destroy(&e->mu);
        free(e);
        return NULL;
    }
    return e;
}

void sim_p2os_destroy(sim_p2os *e)
{
    if (e == NULL) {
        return;
    }
    if (e->fd >= 0) {
        close(e->fd);
    }
    if (e->lfd >= 0) {
        close(e->lfd);
    }
    pthread_mutex_destroy(&e->mu);
    free(e);
}

const char *sim_p2os_where(const sim_p2os *e)
{
    return e->where;
}

void sim_p2os_get_stats(sim_p2os *e, sim_p2os_stats *out)
{
    pthread_mutex_lock(&e->mu);
    *out = e->stats;
    pthread_mutex_unlock(&e->mu);
}

void sim_p2os_set_power(sim_p2os *e, int on)
{
    atomic_store(&e->power, on ? 1 : 0);
}

static void set_state(sim_p2os *e, int st)
{
    e->st = st;
    pthread_mutex_lock(&e->mu);
    e->stats.state = st;
    e->stats.motors = e->motors;
    e->stats.sonars = e->sonars;
    pthread_mutex_unlock(&e->mu);
}

/* ---- the robot ---- */

static void pose_now(sim_p2os *e, double *x, double *y, double *th)
{
    const world_robot *r = sim_robot(e->sim, e->robot);
    if (r->pose.mode == SIM_POSE_ODOMETRY) {
        hal_frame f;
        if (sim_frame(e->sim, e->robot, &f) == HAL_OK) {
            *x = f.x;
            *y = f.y;
            *th = f.theta;
            return;
        }
    }
    sim_pose p = sim_truth_pose(e->sim, e->robot);
    *x = p.x;
    *y = p.y;
    *th = p.theta;
}

/* The pose in the counters' frame: m, m, rad. */
static void pose_rel(sim_p2os *e, double *fx, double *fy, double *fth)
{
    double x, y, th;
    pose_now(e, &x, &y, &th);
    double c = cos(e->oth), s = sin(e->oth);
    *fx = c * (x - e->ox) + s * (y - e->oy);
    *fy = -s * (x - e->ox) + c * (y - e->oy);
    *fth = hal_norm_angle(th - e->oth);
}

static void set_origin(sim_p2os *e, uint16_t rx0, uint16_t ry0, int16_t rth0)
{
    pose_now(e, &e->ox, &e->oy, &e->oth);
    e->rx0 = rx0;
    e->ry0 = ry0;
    e->rth0 = rth0;
}

/* The pose in the robot's own counters' frame (the SIP's X, Y, Th
 * without their offsets): m, m, rad. Motion commands work in it. */
static sim_pose pose_ctr(sim_p2os *e)
{
    double fx, fy, fth;
    pose_rel(e, &fx, &fy, &fth);
    double a0 = e->rth0 * e->pr->angle_conv;
    sim_pose p = {fx * cos(a0) - fy * sin(a0), fx * sin(a0) + fy * cos(a0),
                  hal_norm_angle(a0 + fth)};
    return p;
}

/* The command to the simulated robot from the motion controller, for the
 * next dt seconds (0: between steps, a command has just come). */
static void apply(sim_p2os *e, double dt)
{
    hal_cmd c = {0.0, 0.0};
    if (e->st == E_OPEN && e->powered) {
        sim_p2os_motion_output(&e->mo, pose_ctr(e), dt, &c);
    }
    sim_set_cmd(e->sim, e->robot, &c);
}

static void halt(sim_p2os *e)
{
    sim_p2os_motion_halt(&e->mo);
    apply(e, 0.0);
}

/* The connection ends (CLOSE, hang-up, power off); with `line` the line
 * itself went (hang-up, power): what is buffered is dropped too. */
static void disconnect(sim_p2os *e, int line)
{
    if (e->st == E_OPEN) {
        pthread_mutex_lock(&e->mu);
        e->stats.closes++;
        pthread_mutex_unlock(&e->mu);
    }
    e->motors = 0;
    sim_p2os_motion_enable(&e->mo, 0);
    set_state(e, E_UNSYNC);
    halt(e);
    if (line) {
        p2os_parser_clear(&e->ps);
    }
}

static void send_packet(sim_p2os *e, const p2os_packet *p, int is_sip)
{
    uint8_t b[P2OS_PACKET_MAX];
    int n = p2os_packet_encode(p, b, sizeof b);
    if (n <= 0 || e->fd < 0 || e->hung) {
        return;
    }
    ssize_t w = e->is_tcp ? send(e->fd, b, (size_t)n, MSG_NOSIGNAL) : write(e->fd, b, (size_t)n);
    if (w == n) {
        if (is_sip) {
            pthread_mutex_lock(&e->mu);
            e->stats.sips++;
            pthread_mutex_unlock(&e->mu);
        }
        return;
    }
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        pthread_mutex_lock(&e->mu);
        e->stats.dropped++;
        pthread_mutex_unlock(&e->mu);
        return;
    }
    /* A partial write on a full pty, or the client has gone: the stream
     * is resynchronised by the client's parser either way. */
    if (w < 0 && e->is_tcp) {
        close(e->fd);
        e->fd = -1;
        disconnect(e, 1);
    }
}

static void reply_sync(sim_p2os *e, uint8_t type)
{
    p2os_packet p;
    p.type = type;
    p.len = 0;
    if (type == P2OS_SYNC2) {
        const char *parts[3] = {e->name, "Pioneer", e->o.subclass};
        for (int k = 0; k < 3; k++) {
            size_t l = strlen(parts[k]);
            if (p.len + l + 1 > P2OS_DATA_MAX) {
                break;
            }
            memcpy(p.data + p.len, parts[k], l + 1);
            p.len = (uint8_t)(p.len + l + 1);
        }
    }
    send_packet(e, &p, 0);
}

static void note_cmd(sim_p2os *e, const p2os_command *c, const char *what)
{
    if (!e->o.verbose) {
        return;
    }
    const char *nm = sim_p2os_cmd_info(c->cmd).name;
    if (c->kind == P2OS_ARGS_INT) {
        fprintf(logf_(e), "p2os: %s: %s %d%s\n", e->name, nm ? nm : "?", (int)c->ival, what);
    } else {
        fprintf(logf_(e), "p2os: %s: %s (command %u)%s\n", e->name, nm ? nm : "?", c->cmd, what);
    }
}

/* What the log adds to a command the robot did not carry out. */
static const char *not_done(const p2os_command *c, int took)
{
    if (took == P2M_DISABLED) {
        return ": discarded, the motors are off";
    }
    if (took == P2M_NOT_MINE && c->cmd != P2OS_SONAR && c->cmd != P2OS_SETO && c->cmd > 2) {
        return sim_p2os_cmd_info(c->cmd).how == P2C_UNKNOWN ? ": unknown, ignored" : ": ignored";
    }
    return "";
}

static void take_command(sim_p2os *e, const p2os_packet *p, double now)
{
    p2os_command c;
    if (p2os_command_parse(p, &c) != 0) {
        pthread_mutex_lock(&e->mu);
        e->stats.bad++;
        pthread_mutex_unlock(&e->mu);
        return;
    }
    pthread_mutex_lock(&e->mu);
    e->stats.cmds[c.cmd]++;
    pthread_mutex_unlock(&e->mu);
    e->last_rx = now;
    e->dog = 0;
    int has = c.kind == P2OS_ARGS_INT;
    if (c.cmd == P2OS_CLOSE) {
        note_cmd(e, &c, "");
        disconnect(e, 0);
        return;
    }
    if (c.cmd == P2OS_SONAR) {
        e->sonars = has && c.ival != 0;
    } else if (c.cmd == P2OS_SETO) {
        set_origin(e, 0, 0, 0);
        sim_p2os_motion_reanchor(&e->mo, pose_ctr(e));
    }
    int took = sim_p2os_motion_command(&e->mo, c.cmd, has, has ? c.ival : 0, pose_ctr(e),
                                       e->pr->vel2_div);
    note_cmd(e, &c, not_done(&c, took));
    if (took == P2M_DISABLED) {
        pthread_mutex_lock(&e->mu);
        e->stats.discarded++;
        pthread_mutex_unlock(&e->mu);
    }
    e->motors = e->mo.enabled;
    set_state(e, e->st);
    apply(e, 0.0);
}

static void take_packet(sim_p2os *e, const p2os_packet *p, double now)
{
    if (e->st == E_OPEN) {
        take_command(e, p, now);
        return;
    }
    if (p->type <= 2) {
        pthread_mutex_lock(&e->mu);
        e->stats.syncs[p->type]++;
        pthread_mutex_unlock(&e->mu);
    }
    if (p->type == P2OS_SYNC0) {
        reply_sync(e, P2OS_SYNC0);
        set_state(e, E_SYNC0);
    } else if (p->type == P2OS_SYNC1 && e->st == E_SYNC0) {
        reply_sync(e, P2OS_SYNC1);
        set_state(e, E_SYNC1);
    } else if (p->type == P2OS_SYNC2 && e->st == E_SYNC1) {
        reply_sync(e, P2OS_SYNC2);
        set_state(e, E_READY);
    } else if (p->type == P2OS_OPEN && e->st == E_READY) {
        /* The server starts: motors off, sonars on, counters from here. */
        e->motors = 0;
        e->sonars = 1;
        set_origin(e, e->o.raw_x0, e->o.raw_y0, e->o.raw_th0);
        sim_p2os_motion_init(&e->mo, sim_robot_desc(e->sim, e->robot), pose_ctr(e));
        e->last_tick = sim_time(e->sim);
        e->last_rx = now;
        e->dog = 0;
        pthread_mutex_lock(&e->mu);
        e->stats.opens++;
        pthread_mutex_unlock(&e->mu);
        set_state(e, E_OPEN);
        apply(e, 0.0);
    } else {
        set_state(e, E_UNSYNC); /* out of order: start again */
    }
}

static void check_power(sim_p2os *e)
{
    int on = atomic_load(&e->power);
    if (on == e->powered) {
        return;
    }
    e->powered = on;
    disconnect(e, 1);
}

int sim_p2os_fd(const sim_p2os *e)
{
    if (e->is_tcp) {
        return e->fd >= 0 ? e->fd : e->lfd;
    }
    return e->hung ? -1 : e->fd;
}

void sim_p2os_input(sim_p2os *e, double now)
{
    check_power(e);
    if (e->is_tcp && e->fd < 0) {
        int c = accept(e->lfd, NULL, NULL);
        if (c < 0) {
            return;
        }
        (void)fcntl(c, F_SETFL, fcntl(c, F_GETFL) | O_NONBLOCK);
        (void)fcntl(c, F_SETFD, FD_CLOEXEC);
        e->fd = c;
        p2os_parser_clear(&e->ps);
        set_state(e, E_UNSYNC);
    }
    uint8_t buf[512];
    for (;;) {
        ssize_t r = e->is_tcp ? recv(e->fd, buf, sizeof buf, 0) : read(e->fd, buf, sizeof buf);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
            e->hung = 0; /* pty: a client has the line open */
            return;
        }
        if (r <= 0) {
            /* TCP: the peer closed; pty: nobody has the slave open (EIO). */
            if (!e->is_tcp && e->hung) {
                return;
            }
            if (e->is_tcp) {
                close(e->fd);
                e->fd = -1;
            } else {
                e->hung = 1;
            }
            disconnect(e, 1);
            return;
        }
        e->hung = 0;
        if (!e->powered) {
            continue; /* switched off: the bytes go nowhere */
        }
        size_t off = 0;
        while (off < (size_t)r) {
            off += p2os_parser_feed(&e->ps, buf + off, (size_t)r - off);
            p2os_packet p;
            while (p2os_parser_next(&e->ps, &p)) {
                take_packet(e, &p, now);
            }
        }
        pthread_mutex_lock(&e->mu);
        e->stats.junk = e->ps.skipped;
        e->stats.bad = e->ps.bad_checksum + e->ps.bad_count;
        pthread_mutex_unlock(&e->mu);
    }
}

static uint16_t counter15(uint16_t base, double m, double conv_mm)
{
    int64_t u = (int64_t)base + (int64_t)llround(m * 1000.0 / conv_mm);
    return (uint16_t)((uint64_t)u & 0x7FFFu);
}

static int16_t clamp16(double v)
{
    double r = round(v);
    return (int16_t)(r > 32767 ? 32767 : r < -32768 ? -32768 : r);
}

static int16_t angle_units(const sim_p2os *e, double rad)
{
    long u = lround(rad / e->pr->angle_conv) % 4096;
    return (int16_t)(u < 0 ? u + 4096 : u);
}

/* Pose, wheel speeds, motion state: what the encoders and the motion
 * controller tell. The wheel speeds are the wheels' own motion in the
 * physics (a blocked wheel reads 0), not the commanded speeds. */
static void sip_motion(sim_p2os *e, p2os_sip *s)
{
    sim_pose c = pose_ctr(e);
    s->x = counter15(e->rx0, c.x, e->pr->dist_conv);
    s->y = counter15(e->ry0, c.y, e->pr->dist_conv);
    s->th = angle_units(e, c.theta);
    double wl, wr;
    sim_wheel_motion(e->sim, e->robot, &wl, &wr);
    s->lvel = clamp16(wl * 1000.0 / e->pr->vel_conv);
    s->rvel = clamp16(wr * 1000.0 / e->pr->vel_conv);
    hal_cmd cmd = sim_get_cmd(e->sim, e->robot);
    int moving = s->lvel != 0 || s->rvel != 0 || fabs(cmd.v) > 1e-6 || fabs(cmd.w) > 1e-6 ||
                 sim_p2os_motion_busy(&e->mo, c);
    s->type = moving ? P2OS_PKT_SIP_MOVING : P2OS_PKT_SIP_STOPPED;
    s->control = e->mo.rot == P2M_POS ? angle_units(e, e->mo.head) : s->th;
}

/* A wheel is stalled when its motor drives it and it hardly turns. */
static int wheel_stalled(double motor, double turns)
{
    return fabs(motor) > 0.02 && fabs(turns) < 0.2 * fabs(motor);
}

/* Bumpers (the description's first bumper is the front ring, the second
 * the rear; each ring's 5 segments are bits 1-5 of its byte) and the
 * stall bits (bit 0 of each byte: left, right wheel). */
static uint16_t sip_stall_bumpers(sim_p2os *e, const hal_frame *f)
{
    const hal_robot_desc *d = sim_robot_desc(e->sim, e->robot);
    uint16_t sb = 0;
    int nb = 0;
    for (int i = 0; i < d->n_sensors; i++) {
        if (d->sensor[i].kind != HAL_BUMPER) {
            continue;
        }
        if (f->bumpers & (1u << nb)) {
            sb |= nb == 0 ? 0x3E00u : 0x003Eu;
        }
        nb++;
    }
    double ml, mr, wl, wr;
    sim_wheel_speeds(e->sim, e->robot, &ml, &mr);
    sim_wheel_motion(e->sim, e->robot, &wl, &wr);
    if (wheel_stalled(ml, wl)) {
        sb |= 0x0001u;
    }
    if (wheel_stalled(mr, wr)) {
        sb |= 0x0100u;
    }
    return sb;
}

/* Every sonar of the description, numbered in its order (0-7 the front
 * ring, 8-15 the rear ring when the world gives it). */
static void sip_sonars(sim_p2os *e, const hal_frame *f, p2os_sip *s)
{
    const hal_robot_desc *d = sim_robot_desc(e->sim, e->robot);
    int k = 0;
    for (int i = 0; i < d->n_sensors && k < (int)P2OS_SIP_MAX_SONAR - 1; i++) {
        if (d->sensor[i].kind != HAL_SONAR) {
            continue;
        }
        double mm = hal_no_echo(f->range[i]) ? P2OS_NO_ECHO_MM
                                              : fmin(P2OS_NO_ECHO_MM, f->range[i] * 1000.0);
        double u = round(mm / e->pr->range_conv);
        s->sonar_num[k] = (uint8_t)k;
        s->sonar_range[k] = (uint16_t)(u > 65535 ? 65535 : u < 0 ? 0 : u);
        k++;
    }
    s->n_sonar = (uint8_t)k;
}

static void watchdog(sim_p2os *e, double now)
{
    if (now - e->last_rx <= e->o.watchdog || e->dog) {
        return;
    }
    e->dog = 1;
    halt(e);
    pthread_mutex_lock(&e->mu);
    e->stats.watchdog++;
    pthread_mutex_unlock(&e->mu);
    if (e->o.verbose) {
        fprintf(logf_(e), "p2os: %s: watchdog: no packet for %.1f s, robot stopped\n", e->name,
                now - e->last_rx);
    }
}

void sim_p2os_tick(sim_p2os *e, double now)
{
    check_power(e);
    if (e->st != E_OPEN || !e->powered) {
        return;
    }
    watchdog(e, now);
    /* The step just taken: MOVE counts it, the position modes steer. */
    double t = sim_time(e->sim);
    sim_p2os_motion_observe(&e->mo, pose_ctr(e));
    apply(e, t > e->last_tick ? t - e->last_tick : 0.0);
    e->last_tick = t;

    hal_frame f;
    if (sim_frame(e->sim, e->robot, &f) != HAL_OK) {
        return;
    }
    p2os_sip s;
    memset(&s, 0, sizeof s);
    sip_motion(e, &s);
    s.battery = 130;
    s.stall_bumpers = sip_stall_bumpers(e, &f);
    s.flags = (uint16_t)((e->motors ? 1u : 0u) | (e->sonars ? 0x1Eu : 0u));
    s.compass = 0;
    if (e->sonars) {
        sip_sonars(e, &f, &s);
    }
    s.has_io = 1;
    s.timer = (uint16_t)((uint64_t)llround(now * 1000.0) & 0xFFFFu);
    p2os_packet p;
    if (p2os_sip_encode(&s, &p) == 0) {
        send_packet(e, &p, 1);
    }
}

/* sim_p2os_serve's loop (sim_emu.h): every emulator of one sim. */
typedef struct {
    sim_t *sim;
    sim_p2os **e;
    int n;
    double dt;
    int who[SIM_EMU_MAX_FDS]; /* the emulator of each polled fd */
} serve_t;

static int serve_fds(void *user, struct pollfd *pfd, int max)
{
    serve_t *s = user;
    int np = 0;
    for (int i = 0; i < s->n && np < max; i++) {
        int fd = sim_p2os_fd(s->e[i]);
        if (fd >= 0) {
            pfd[np].fd = fd;
            pfd[np].events = POLLIN;
            pfd[np].revents = 0;
            s->who[np++] = i;
        }
    }
    return np;
}

static int serve_io(void *user, const struct pollfd *pfd, int n, double now)
{
    serve_t *s = user;
    for (int k = 0; k < n; k++) {
        if (pfd[k].revents) {
            sim_p2os_input(s->e[s->who[k]], now);
        }
    }
    return 0;
}

static int serve_tick(void *user, double now)
{
    serve_t *s = user;
    for (int i = 0; i < s->n; i++) {
        sim_p2os_input(s->e[i], now);
    }
    sim_step(s->sim, s->dt);
    for (int i = 0; i < s->n; i++) {
        sim_p2os_tick(s->e[i], hio_now());
    }
    return 0;
}

void sim_p2os_serve(sim_t *sim, sim_p2os **e, int n, double dt, volatile sig_atomic_t *stop,
                    double time_limit)
{
    serve_t s = {sim, e, n < SIM_EMU_MAX_FDS ? n : SIM_EMU_MAX_FDS, dt, {0}};
    sim_emu_loop l = {
        .step = dt,
        .behind = 1.0,
        .time_limit = time_limit,
        .stop = stop,
        .fds = serve_fds,
        .io = serve_io,
        .tick = serve_tick,
        .late = NULL,
    };
    (void)sim_emu_run(&l, &s);
}
