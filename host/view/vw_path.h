/* vw_path.h: the shortest path from a robot to its goal through the
 * world's obstacles (host/simulator/path.h), for the page, on request. */
#ifndef VW_PATH_H
#define VW_PATH_H

#include <pthread.h>
#include <stddef.h>

#include "host/view/vw_buf.h"
#include "host/view/vw_model.h"

/* {"robot":NAME,"length":M,"points":[x0,y0,...]} into out, from where the
 * robot is now (its start before any frame); 0, or -1 with msg (no such
 * robot, no world, no path). Takes lock to read the model. */
int vw_path_json(const vw_model *m, pthread_mutex_t *lock, const char *robot, vw_buf *out,
                 char *msg, size_t len);

#endif /* VW_PATH_H */
