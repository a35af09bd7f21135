/*
 * vw_http.h: the viewer's web side, on libmicrohttpd (one thread per
 * connection, so that a server-sent event stream may wait for news):
 *
 *   GET  /, /view.js, /view.css   the page (host/view/page/, built in)
 *   GET  /scene.json              the world, the robots' bodies, sensors, trails
 *   GET  /snapshot.json           the latest snapshot
 *   GET  /events                  text/event-stream: every new snapshot as
 *                                 "data: {...}" (at most --hz a second)
 *   GET  /path?robot=NAME         the shortest path from the robot to its goal
 *   POST /control?op=OP[&t=S]     pause, step, resume; log: play, seek
 *
 * The model is shared with the thread that feeds it: every access holds
 * lock. The hooks do what only the caller can (send a control message,
 * compute a path).
 */
#ifndef VW_HTTP_H
#define VW_HTTP_H

#include <pthread.h>
#include <stddef.h>

#include "host/view/vw_buf.h"
#include "host/view/vw_model.h"

typedef struct {
    /* op and its argument (NULL when none): 0, or -1 with msg saying why
     * not (a 409 to the page). Called with the lock held. */
    int (*control)(void *user, const char *op, const char *arg, char *msg, size_t len);
    /* The path of robot as JSON into out: 0, or -1 with msg. Called
     * without the lock (it may take a while); it takes it itself. */
    int (*path)(void *user, const char *robot, vw_buf *out, char *msg, size_t len);
    void *user;
} vw_hooks;

typedef struct vw_http vw_http;

/* Serve on the listening socket fd (vw_http_listen). NULL with err. */
vw_http *vw_http_start(int fd, vw_model *m, pthread_mutex_t *lock, const vw_hooks *hooks,
                       char *err, size_t errlen);
/* A new snapshot for the page (the caller builds it holding the lock). */
void vw_http_publish(vw_http *h, const char *json, size_t n);
/* Clients of /events now. */
int vw_http_clients(vw_http *h);
void vw_http_stop(vw_http *h);

/* A listening TCP socket on addr:port (IPv4, "127.0.0.1" by default):
 * the fd, or -1 with err ("127.0.0.1:7668: the port is in use ..."). */
int vw_http_listen(const char *addr, int port, char *err, size_t errlen);

#endif /* VW_HTTP_H */
