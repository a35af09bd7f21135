/*
 * vw_log.h: an LCM log (what lcm-logger and fgctl --log write) read whole
 * for the viewer to play: every event, in file order, with its time.
 * The container is checked as it is read (the sync word, the lengths, a
 * cut short last event), so a file that is not an LCM log is refused with
 * the byte where it stopped being one; the messages inside are decoded
 * later, through lcm/fgctl_wire.c, by vw_model_feed.
 *
 * And the player over it: a position in the log's time, playing or not.
 */
#ifndef VW_LOG_H
#define VW_LOG_H

#include <stddef.h>
#include <stdint.h>

#include "host/view/vw_model.h"

typedef struct {
    int64_t t_us;  /* the event's timestamp, us */
    char *channel;
    uint8_t *data;
    uint32_t len;
} vw_event;

typedef struct {
    vw_event *ev;
    size_t n;
    int64_t t0_us, t1_us; /* the first and last timestamps */
    size_t n_fgctl;       /* events on channels of docs/protocol-lcm.md */
    int cut_short;        /* the last event was cut short (its writer killed): dropped,
                             err says where */
} vw_log;

/* Read path. 0, or -1 with err ("PATH: byte N: not an LCM log: ...",
 * "PATH: cannot open: why"); *io_error set when the file could not be read
 * (exit 3) rather than was not a log (exit 1). */
int vw_log_read(vw_log *log, const char *path, int *io_error, char *err, size_t errlen);
void vw_log_free(vw_log *log);

typedef struct {
    const vw_log *log;
    size_t next;     /* the next event to feed */
    double t;        /* s since the log's first event */
    int playing;
    double speed;    /* log seconds per second */
} vw_player;

void vw_player_init(vw_player *p, const vw_log *log);
double vw_player_length(const vw_player *p); /* s */
/* Advance by dt wall seconds when playing, feeding m what is due. */
void vw_player_tick(vw_player *p, vw_model *m, double dt);
/* Go to t (clamped to the log): back means the model starts over. */
void vw_player_seek(vw_player *p, vw_model *m, double t);
/* Feed up to and including the next FGCTL_STATUS (one simulation step),
 * or the next frame when the log has no status (a real robot's). */
void vw_player_step(vw_player *p, vw_model *m);

#endif /* VW_LOG_H */
