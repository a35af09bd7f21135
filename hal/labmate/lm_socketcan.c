/* lm_socketcan.c: the SocketCAN transport (lm_socketcan.h, lm_transport.h). */
#include "hal/labmate/lm_socketcan.h"

#include <errno.h>
#include <fcntl.h>
#include <libsocketcan.h>
#include <net/if.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#define STATE_PERIOD 0.25

int lm_sc_filters(struct can_filter *out, int max)
{
    const canid_t exact = CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG;
    const canid_t range = 0x780u | CAN_EFF_FLAG | CAN_RTR_FLAG;
    struct can_filter f[LM_SC_MAX_FILTERS];
    int n = 0;
    f[n].can_id = 0x700;
    f[n++].can_mask = range; /* heartbeats (and boot-ups) 0x700..0x77F */
    f[n].can_id = 0x080;
    f[n++].can_mask = range; /* EMCY 0x081..0x0FF (and SYNC 0x080) */
    f[n].can_id = LM_ID_ODOM;
    f[n++].can_mask = exact;
    f[n].can_id = LM_ID_DRIVE_STATUS;
    f[n++].can_mask = exact;
    for (int b = 0; b < LM_SONAR_BANKS; b++) {
        f[n].can_id = LM_ID_SONAR(b);
        f[n++].can_mask = exact;
    }
    for (int b = 0; b < LM_IR_BANKS; b++) {
        f[n].can_id = LM_ID_IR(b);
        f[n++].can_mask = exact;
    }
    if (!out || max < n) {
        return -1;
    }
    memcpy(out, f, sizeof f[0] * (size_t)n);
    return n;
}

int lm_sc_filter_match(const struct can_filter *f, int n, canid_t id)
{
    for (int i = 0; i < n; i++) {
        if ((id & f[i].can_mask) == (f[i].can_id & f[i].can_mask)) {
            return 1;
        }
    }
    return 0;
}

int lm_sc_to_can(const lm_frame *f, struct can_frame *out)
{
    memset(out, 0, sizeof *out);
    if (!f || f->dlc > 8) {
        return -1;
    }
    if (f->flags & LM_FRAME_EXT) {
        if (f->id > CAN_EFF_MASK) {
            return -1;
        }
        out->can_id = f->id | CAN_EFF_FLAG;
    } else {
        if (f->id > CAN_SFF_MASK) {
            return -1;
        }
        out->can_id = f->id;
    }
    if (f->flags & LM_FRAME_RTR) {
        out->can_id |= CAN_RTR_FLAG;
    }
    out->can_dlc = f->dlc;
    memcpy(out->data, f->data, f->dlc);
    return 0;
}

int lm_sc_from_can(const struct can_frame *cf, lm_frame *out)
{
    memset(out, 0, sizeof *out);
    if (cf->can_id & CAN_ERR_FLAG) {
        return 1;
    }
    if (cf->can_dlc > 8) {
        return -1;
    }
    if (cf->can_id & CAN_EFF_FLAG) {
        out->id = cf->can_id & CAN_EFF_MASK;
        out->flags |= LM_FRAME_EXT;
    } else {
        out->id = cf->can_id & CAN_SFF_MASK;
    }
    if (cf->can_id & CAN_RTR_FLAG) {
        out->flags |= LM_FRAME_RTR;
    } else {
        memcpy(out->data, cf->data, cf->can_dlc);
    }
    out->dlc = cf->can_dlc;
    return 0;
}

lm_bus_state lm_sc_error_state(const struct can_frame *cf, lm_bus_state before, char *why,
                               size_t whylen)
{
    canid_t e = cf->can_id;
    if (e & CAN_ERR_BUSOFF) {
        snprintf(why, whylen, "error frame: bus off");
        return LM_BUS_OFF;
    }
    if (e & CAN_ERR_CRTL) {
        uint8_t c = cf->data[1];
        if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) {
            snprintf(why, whylen, "error frame: controller error passive (0x%02X)", (unsigned)c);
            return LM_BUS_PASSIVE;
        }
        if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) {
            snprintf(why, whylen, "error frame: controller error warning (0x%02X)", (unsigned)c);
            return LM_BUS_WARNING;
        }
        if (c & CAN_ERR_CRTL_ACTIVE) {
            snprintf(why, whylen, "error frame: controller back to error active");
            return LM_BUS_ACTIVE;
        }
    }
    if (e & CAN_ERR_RESTARTED) {
        snprintf(why, whylen, "error frame: controller restarted");
        return LM_BUS_ACTIVE;
    }
    return before;
}

lm_bus_state lm_sc_netlink_state(int s)
{
    switch (s) {
    case CAN_STATE_ERROR_ACTIVE: return LM_BUS_ACTIVE;
    case CAN_STATE_ERROR_WARNING: return LM_BUS_WARNING;
    case CAN_STATE_ERROR_PASSIVE: return LM_BUS_PASSIVE;
    case CAN_STATE_BUS_OFF: return LM_BUS_OFF;
    case CAN_STATE_STOPPED: return LM_BUS_OFF;
    default: return LM_BUS_UNKNOWN;
    }
}

typedef struct {
    lm_transport t;
    char ifname[IFNAMSIZ];
    int poll_state; /* can_get_state works on this interface */
    double next_state;
    lm_bus_state err_state; /* from error frames */
    lm_bus_state nl_state;  /* from netlink */
} sockcan;

static int sc_send(lm_transport *t, const void *data, size_t n_bytes)
{
    sockcan *s = (sockcan *)t;
    const lm_frame *f = data;
    if (n_bytes != sizeof *f) {
        return 0;
    }
    struct can_frame cf;
    if (lm_sc_to_can(f, &cf) != 0) {
        return 0;
    }
    ssize_t n = write(t->fd, &cf, sizeof cf);
    if (n == (ssize_t)sizeof cf) {
        t->n_sent++;
        return 0;
    }
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EINTR)) {
        t->n_dropped++; /* the queue is full: nobody acknowledges, or the bus is busy */
        return 0;
    }
    snprintf(t->err, sizeof t->err, "write to CAN interface %s failed: %s%s", s->ifname,
             n < 0 ? strerror(errno) : "short write",
             n < 0 && errno == ENETDOWN ? " (the interface went down)" : "");
    return -1;
}

static long sc_recv(lm_transport *t, void *buf, size_t cap)
{
    sockcan *s = (sockcan *)t;
    lm_frame *f = buf;
    if (cap < sizeof *f) {
        return 0;
    }
    for (;;) {
        struct can_frame cf;
        ssize_t n = read(t->fd, &cf, sizeof cf);
        if (n < 0) {
            if (errno == EAGAIN || errno == EINTR) {
                return 0;
            }
            snprintf(t->err, sizeof t->err, "read from CAN interface %s failed: %s%s", s->ifname,
                     strerror(errno), errno == ENETDOWN ? " (the interface went down)" : "");
            return -1;
        }
        if (n != (ssize_t)sizeof cf) {
            t->n_bad++;
            continue;
        }
        int rc = lm_sc_from_can(&cf, f);
        if (rc == 1) {
            s->err_state = lm_sc_error_state(&cf, s->err_state, t->state_why, sizeof t->state_why);
            continue;
        }
        if (rc != 0) {
            t->n_bad++;
            continue;
        }
        t->n_received++;
        return (long)sizeof *f;
    }
}

static int sc_tick(lm_transport *t, double now)
{
    sockcan *s = (sockcan *)t;
    if (s->poll_state && now >= s->next_state) {
        s->next_state = now + STATE_PERIOD;
        int st;
        if (can_get_state(s->ifname, &st) == 0) {
            lm_bus_state ns = lm_sc_netlink_state(st);
            if (ns != s->nl_state) {
                snprintf(t->state_why, sizeof t->state_why, "%.15s reports %s", s->ifname,
                         lm_bus_state_name(ns));
            }
            s->nl_state = ns;
            s->err_state = ns; /* the driver's word replaces what error frames said */
        } else {
            s->poll_state = 0;
        }
    }
    return 0;
}

static lm_bus_state sc_state(lm_transport *t)
{
    sockcan *s = (sockcan *)t;
    /* The worse of what the error frames and the driver said. */
    lm_bus_state a = s->err_state, b = s->poll_state ? s->nl_state : LM_BUS_UNKNOWN;
    return a > b ? a : b;
}

static void sc_drop_input(lm_transport *t)
{
    struct can_frame cf;
    for (int i = 0; i < 4096 && read(t->fd, &cf, sizeof cf) > 0; i++) {
    }
}

static void sc_close(lm_transport *t)
{
    if (t) {
        if (t->fd >= 0) {
            close(t->fd);
        }
        free(t);
    }
}

lm_transport *lm_socketcan_open(const lm_link_spec *spec, char *err, size_t errlen)
{
    int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
    if (fd < 0) {
        int e = errno;
        if (e == EAFNOSUPPORT || e == EPROTONOSUPPORT || e == ESOCKTNOSUPPORT) {
            snprintf(err, errlen, "no CAN support in this kernel (socket(PF_CAN) failed: %s); "
                                  "load it with: modprobe can_raw, or use an SLCAN adapter "
                                  "(slcan:/dev/ttyACM0)",
                     strerror(e));
        } else {
            snprintf(err, errlen, "socket(PF_CAN) failed: %s", strerror(e));
        }
        return NULL;
    }
    const char *ifn = spec->path;
    unsigned idx = if_nametoindex(ifn);
    if (idx == 0) {
        snprintf(err, errlen, "no CAN interface %s (%s); list them with: ip -details link show "
                              "type can (or type vcan)",
                 ifn, strerror(errno));
        close(fd);
        return NULL;
    }
    int root = geteuid() == 0;
    struct can_bittiming bt;
    memset(&bt, 0, sizeof bt);
    if (can_get_bittiming(ifn, &bt) == 0 && bt.bitrate != 0 && bt.bitrate != spec->bitrate) {
        if (!root) {
            snprintf(err, errlen, "%s runs at %u bit/s, the Labmate's bus at %u; as root: ip "
                                  "link set %s down && ip link set %s type can bitrate %u && ip "
                                  "link set %s up (or run fgctl as root)",
                     ifn, (unsigned)bt.bitrate, (unsigned)spec->bitrate, ifn, ifn,
                     (unsigned)spec->bitrate, ifn);
            close(fd);
            return NULL;
        }
        if (can_do_stop(ifn) != 0 || can_set_bitrate(ifn, spec->bitrate) != 0 ||
            can_do_start(ifn) != 0) {
            snprintf(err, errlen, "cannot set %s to %u bit/s through libsocketcan", ifn,
                     (unsigned)spec->bitrate);
            close(fd);
            return NULL;
        }
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%.15s", ifn);
    if (ioctl(fd, SIOCGIFFLAGS, &ifr) == 0 && !(ifr.ifr_flags & IFF_UP)) {
        if (!root || can_do_start(ifn) != 0) {
            snprintf(err, errlen, "CAN interface %s is down; bring it up with: ip link set %s up "
                                  "(a real controller: ip link set %s up type can bitrate %u)",
                     ifn, ifn, ifn, (unsigned)spec->bitrate);
            close(fd);
            return NULL;
        }
    }
    struct can_filter flt[LM_SC_MAX_FILTERS];
    int nf = lm_sc_filters(flt, LM_SC_MAX_FILTERS);
    can_err_mask_t em = LM_SC_ERR_MASK;
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, flt, (socklen_t)(sizeof flt[0] * (size_t)nf)) != 0 ||
        setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &em, sizeof em) != 0) {
        snprintf(err, errlen, "cannot set the CAN receive filters on %s: %s", ifn, strerror(errno));
        close(fd);
        return NULL;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)idx;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        snprintf(err, errlen, "cannot bind to CAN interface %s: %s", ifn, strerror(errno));
        close(fd);
        return NULL;
    }
    sockcan *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        close(fd);
        return NULL;
    }
    s->t.name = "socketcan";
    s->t.fd = fd;
    s->t.unit = sizeof(lm_frame);
    s->t.drop_input = sc_drop_input;
    s->t.send = sc_send;
    s->t.recv = sc_recv;
    s->t.tick = sc_tick;
    s->t.state = sc_state;
    s->t.close = sc_close;
    snprintf(s->ifname, sizeof s->ifname, "%.15s", ifn);
    s->err_state = LM_BUS_UNKNOWN;
    int st;
    if (can_get_state(ifn, &st) == 0) {
        s->poll_state = 1;
        s->nl_state = lm_sc_netlink_state(st);
        snprintf(s->t.state_why, sizeof s->t.state_why, "%.15s reports %s", ifn,
                 lm_bus_state_name(s->nl_state));
    } else {
        snprintf(s->t.state_why, sizeof s->t.state_why, "%.15s reports no controller state (vcan?)",
                 ifn);
    }
    return &s->t;
}
