/* vw_http.c: the viewer's web side on libmicrohttpd (vw_http.h). */
#include "host/view/vw_http.h"

#include <arpa/inet.h>
#include <errno.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

/* The page, built in from host/view/page/ (tools/embed-text). */
extern const char vw_page_html[], vw_page_js[], vw_page_css[];
extern const unsigned long vw_page_html_len, vw_page_js_len, vw_page_css_len;

struct vw_http {
    struct MHD_Daemon *d;
    vw_model *m;
    pthread_mutex_t *lock;
    vw_hooks hooks;
    pthread_cond_t news;
    vw_buf snap;       /* under lock */
    unsigned long snap_ver;
    int stopping, clients;
};

typedef struct {
    vw_http *h;
    unsigned long ver;
    vw_buf out;
    size_t off;
} sse_t;

int vw_http_listen(const char *addr, int port, char *err, size_t errlen)
{
    struct sockaddr_in sa;
    memset(&sa, 0, sizeof sa);
    sa.sin_family = AF_INET;
    sa.sin_port = htons((uint16_t)port);
    if (inet_pton(AF_INET, addr, &sa.sin_addr) != 1) {
        snprintf(err, errlen, "--bind '%s': expected an IPv4 address such as 127.0.0.1 or 0.0.0.0",
                 addr);
        return -1;
    }
    int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    int one = 1;
    if (fd < 0 || setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one) != 0 ||
        bind(fd, (struct sockaddr *)&sa, sizeof sa) != 0 || listen(fd, 32) != 0) {
        int e = errno;
        snprintf(err, errlen, "%s:%d: %s%s", addr, port, strerror(e),
                 e == EADDRINUSE ? " (the port is busy: another viewer? choose one with --port)"
                 : e == EACCES  ? " (ports below 1024 need root: choose one with --port)"
                                : "");
        if (fd >= 0) {
            close(fd);
        }
        return -1;
    }
    return fd;
}

static enum MHD_Result reply(struct MHD_Connection *c, unsigned code, const char *type,
                             const void *body, size_t n, enum MHD_ResponseMemoryMode mode)
{
    struct MHD_Response *r = MHD_create_response_from_buffer(n, (void *)body, mode);
    if (r == NULL) {
        return MHD_NO;
    }
    MHD_add_response_header(r, "Content-Type", type);
    MHD_add_response_header(r, "Cache-Control", "no-store");
    enum MHD_Result ok = MHD_queue_response(c, code, r);
    MHD_destroy_response(r);
    return ok;
}

static enum MHD_Result reply_json(struct MHD_Connection *c, unsigned code, vw_buf *b)
{
    enum MHD_Result ok = b->oom ? reply(c, 500, "text/plain", "out of memory", 13,
                                        MHD_RESPMEM_PERSISTENT)
                                : reply(c, code, "application/json", b->p, b->n,
                                        MHD_RESPMEM_MUST_COPY);
    vw_buf_free(b);
    return ok;
}

static enum MHD_Result reply_error(struct MHD_Connection *c, unsigned code, const char *msg)
{
    vw_buf b;
    vw_buf_init(&b);
    vw_put(&b, "{\"error\":");
    vw_put_str(&b, msg);
    vw_put(&b, "}");
    return reply_json(c, code, &b);
}

static ssize_t sse_read(void *cls, uint64_t pos, char *buf, size_t max)
{
    (void)pos;
    sse_t *s = cls;
    vw_http *h = s->h;
    if (s->off == s->out.n) {
        vw_buf_reset(&s->out);
        s->off = 0;
        pthread_mutex_lock(h->lock);
        struct timespec until;
        clock_gettime(CLOCK_REALTIME, &until);
        until.tv_sec += 2;
        while (!h->stopping && h->snap_ver == s->ver &&
               pthread_cond_timedwait(&h->news, h->lock, &until) == 0) {
        }
        if (h->stopping) {
            pthread_mutex_unlock(h->lock);
            return MHD_CONTENT_READER_END_OF_STREAM;
        }
        if (h->snap_ver != s->ver && h->snap.n > 0) {
            s->ver = h->snap_ver;
            vw_put(&s->out, "data: %s\n\n", h->snap.p);
        } else {
            vw_put(&s->out, ": idle\n\n"); /* keeps tunnels and proxies open */
        }
        pthread_mutex_unlock(h->lock);
        if (s->out.oom) {
            return MHD_CONTENT_READER_END_WITH_ERROR;
        }
    }
    size_t k = s->out.n - s->off < max ? s->out.n - s->off : max;
    memcpy(buf, s->out.p + s->off, k);
    s->off += k;
    return (ssize_t)k;
}

static void sse_free(void *cls)
{
    sse_t *s = cls;
    pthread_mutex_lock(s->h->lock);
    s->h->clients--;
    pthread_mutex_unlock(s->h->lock);
    vw_buf_free(&s->out);
    free(s);
}

static enum MHD_Result serve_events(vw_http *h, struct MHD_Connection *c)
{
    sse_t *s = calloc(1, sizeof *s);
    if (s == NULL) {
        return MHD_NO;
    }
    s->h = h;
    vw_buf_init(&s->out);
    struct MHD_Response *r = MHD_create_response_from_callback(MHD_SIZE_UNKNOWN, 64 * 1024,
                                                               sse_read, s, sse_free);
    if (r == NULL) {
        free(s);
        return MHD_NO;
    }
    pthread_mutex_lock(h->lock);
    h->clients++;
    pthread_mutex_unlock(h->lock);
    MHD_add_response_header(r, "Content-Type", "text/event-stream");
    MHD_add_response_header(r, "Cache-Control", "no-store");
    enum MHD_Result ok = MHD_queue_response(c, 200, r);
    MHD_destroy_response(r);
    return ok;
}

static enum MHD_Result serve_get(vw_http *h, struct MHD_Connection *c, const char *url)
{
    if (strcmp(url, "/") == 0 || strcmp(url, "/index.html") == 0) {
        return reply(c, 200, "text/html; charset=utf-8", vw_page_html, vw_page_html_len,
                     MHD_RESPMEM_PERSISTENT);
    }
    if (strcmp(url, "/view.js") == 0) {
        return reply(c, 200, "text/javascript; charset=utf-8", vw_page_js, vw_page_js_len,
                     MHD_RESPMEM_PERSISTENT);
    }
    if (strcmp(url, "/view.css") == 0) {
        return reply(c, 200, "text/css; charset=utf-8", vw_page_css, vw_page_css_len,
                     MHD_RESPMEM_PERSISTENT);
    }
    if (strcmp(url, "/events") == 0) {
        return serve_events(h, c);
    }
    vw_buf b;
    vw_buf_init(&b);
    if (strcmp(url, "/scene.json") == 0 || strcmp(url, "/snapshot.json") == 0) {
        pthread_mutex_lock(h->lock);
        if (url[1] == 's' && url[2] == 'c') {
            vw_model_scene(h->m, &b);
        } else {
            vw_put(&b, "%s", h->snap.n ? h->snap.p : "{}");
        }
        pthread_mutex_unlock(h->lock);
        return reply_json(c, 200, &b);
    }
    if (strcmp(url, "/path") == 0) {
        const char *robot = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "robot");
        char msg[256] = "no path hook";
        if (robot == NULL) {
            return reply_error(c, 400, "/path?robot=NAME: which robot?");
        }
        if (h->hooks.path == NULL || h->hooks.path(h->hooks.user, robot, &b, msg, sizeof msg) != 0) {
            vw_buf_free(&b);
            return reply_error(c, 404, msg);
        }
        return reply_json(c, 200, &b);
    }
    return reply_error(c, 404, "no such page: try /");
}

static enum MHD_Result serve_control(vw_http *h, struct MHD_Connection *c)
{
    const char *op = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "op");
    const char *arg = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, "t");
    char msg[256] = "this view cannot be controlled";
    if (op == NULL) {
        return reply_error(c, 400, "/control?op=pause|step|resume|play|seek: which op?");
    }
    pthread_mutex_lock(h->lock);
    int rc = h->hooks.control ? h->hooks.control(h->hooks.user, op, arg, msg, sizeof msg) : -1;
    pthread_mutex_unlock(h->lock);
    if (rc != 0) {
        return reply_error(c, 409, msg);
    }
    vw_buf b;
    vw_buf_init(&b);
    vw_put(&b, "{\"ok\":");
    vw_put_str(&b, op);
    vw_put(&b, "}");
    return reply_json(c, 200, &b);
}

static enum MHD_Result handler(void *cls, struct MHD_Connection *c, const char *url,
                               const char *method, const char *version, const char *upload,
                               size_t *upload_size, void **con_cls)
{
    (void)version;
    (void)upload;
    vw_http *h = cls;
    static int first_call;
    if (*con_cls == NULL) { /* the headers: answer on the next call */
        *con_cls = &first_call;
        return MHD_YES;
    }
    if (*upload_size != 0) { /* a body is not used */
        *upload_size = 0;
        return MHD_YES;
    }
    if (strcmp(method, "GET") == 0 || strcmp(method, "HEAD") == 0) {
        return serve_get(h, c, url);
    }
    if (strcmp(method, "POST") == 0 && strcmp(url, "/control") == 0) {
        return serve_control(h, c);
    }
    return reply_error(c, 405, "GET a page, or POST /control");
}

vw_http *vw_http_start(int fd, vw_model *m, pthread_mutex_t *lock, const vw_hooks *hooks,
                       char *err, size_t errlen)
{
    vw_http *h = calloc(1, sizeof *h);
    if (h == NULL) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    h->m = m;
    h->lock = lock;
    h->hooks = *hooks;
    vw_buf_init(&h->snap);
    pthread_cond_init(&h->news, NULL);
    /* No MHD_USE_ERROR_LOG: a page closed mid-stream is the normal end of
     * an event stream, not an error to print. */
    h->d = MHD_start_daemon(MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_THREAD_PER_CONNECTION,
                            0, NULL, NULL, handler, h, MHD_OPTION_LISTEN_SOCKET, fd,
                            MHD_OPTION_CONNECTION_LIMIT, 64u, MHD_OPTION_END);
    if (h->d == NULL) {
        snprintf(err, errlen, "libmicrohttpd could not start on the socket");
        pthread_cond_destroy(&h->news);
        free(h);
        return NULL;
    }
    return h;
}

void vw_http_publish(vw_http *h, const char *json, size_t n)
{
    pthread_mutex_lock(h->lock);
    vw_buf_reset(&h->snap);
    vw_put(&h->snap, "%.*s", (int)n, json);
    h->snap_ver++;
    pthread_cond_broadcast(&h->news);
    pthread_mutex_unlock(h->lock);
}

int vw_http_clients(vw_http *h)
{
    pthread_mutex_lock(h->lock);
    int n = h->clients;
    pthread_mutex_unlock(h->lock);
    return n;
}

void vw_http_stop(vw_http *h)
{
    if (h == NULL) {
        return;
    }
    pthread_mutex_lock(h->lock);
    h->stopping = 1;
    pthread_cond_broadcast(&h->news);
    pthread_mutex_unlock(h->lock);
    MHD_stop_daemon(h->d);
    pthread_cond_destroy(&h->news);
    vw_buf_free(&h->snap);
    free(h);
}
