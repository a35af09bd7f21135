/* vw_path.c: the shortest path on request (vw_path.h). */
#include "host/view/vw_path.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "host/simulator/path.h"
#include "host/simulator/world.h"

#define VW_PATH_POINTS 512

int vw_path_json(const vw_model *m, pthread_mutex_t *lock, const char *robot, vw_buf *out,
                 char *msg, size_t len)
{
    pthread_mutex_lock(lock);
    const vw_robot *r = vw_model_robot(m, robot);
    char *text = m->world_text ? strdup(m->world_text) : NULL;
    int ok = r != NULL && r->have_desc && text != NULL;
    double x = 0, y = 0, gx = 0, gy = 0, rad = 0;
    if (ok) {
        int truth = r->have_status && isfinite(r->x);
        x = truth ? r->x : r->ex;
        y = truth ? r->y : r->ey;
        gx = r->goal_x;
        gy = r->goal_y;
        rad = r->desc.radius;
        ok = truth || r->have_frame;
    }
    if (!ok) {
        snprintf(msg, len, r == NULL            ? "no robot '%s' in this run"
                           : text == NULL       ? "no map for '%s': only a simulated world has one"
                                                : "'%s' has not been seen yet",
                 robot);
    }
    pthread_mutex_unlock(lock);
    if (!ok) {
        free(text);
        return -1;
    }
    world_t w;
    world_init(&w);
    char err[WORLD_ERR_MAX];
    double xy[2 * VW_PATH_POINTS], length = 0;
    int n = 0, rc = -1;
    if (world_parse(&w, text, "world", err, sizeof err) != 0) {
        snprintf(msg, len, "the world's text does not parse: %s", err);
    } else if (path_shortest(&w, rad, x, y, gx, gy, &length, xy, &n, VW_PATH_POINTS) != PATH_OK) {
        snprintf(msg, len, "no path for '%s' from (%.2f, %.2f) to its goal", robot, x, y);
    } else {
        vw_put(out, "{\"robot\":");
        vw_put_str(out, robot);
        vw_put(out, ",\"length\":%.3f,\"points\":[", length);
        for (int k = 0; k < n && k < VW_PATH_POINTS; k++) {
            vw_put(out, "%s%.3f,%.3f", k ? "," : "", xy[2 * k], xy[2 * k + 1]);
        }
        vw_put(out, "]}");
        rc = 0;
    }
    world_free(&w);
    free(text);
    return rc;
}
