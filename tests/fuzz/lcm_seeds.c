/* lcm_seeds.c: records the seed corpora of the LCM fuzz targets. A
 * lockstep server on fuzz_lcm_world.h's world and a client per robot run
 * over memq:// (in-process, no socket) for a few steps: the clients drive
 * with the demonstration goal seeker, set a goal of their own, stop and
 * leave. Every message on the bus is written as it went over the wire:
 * what the server decodes (CMD, HELLO) into SERVER_DIR, what the clients
 * decode (DESC, FRAME, WORLD) into CLIENT_DIR: the first few of each
 * channel, and its last two (-prev, -last: a command's stop and goodbye). Usage: lcm_seeds SERVER_DIR CLIENT_DIR (make lcm-fuzz-seeds). */
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "hal/sim/hal_sim.h"
#include "lcm/fgctl_msg.h"
#include "host/simulator/sim_demo.h"
#include "host/simulator/sim_serve.h"
#include "tests/fuzz/fuzz_lcm_world.h"

#define FIRST 3 /* per channel, then the last two */
#define MAX_CHANNELS 32
#define STEPS 6

typedef struct {
    const char *dir[2]; /* server's, client's */
    char channel[MAX_CHANNELS][64];
    int count[MAX_CHANNELS];
    int n;
    int failed;
} rec_t;

static int slot(rec_t *r, const char *ch)
{
    for (int i = 0; i < r->n; i++) {
        if (strcmp(r->channel[i], ch) == 0) {
            return i;
        }
    }
    if (r->n == MAX_CHANNELS) {
        return -1;
    }
    snprintf(r->channel[r->n], sizeof r->channel[0], "%s", ch);
    return r->n++;
}

static void on_any(const lcm_recv_buf_t *rb, const char *ch, void *user)
{
    rec_t *r = user;
    int server = strncmp(ch, "FGCTL_CMD_", 10) == 0 || strcmp(ch, FGCTL_MSG_HELLO) == 0;
    int client = strncmp(ch, "FGCTL_DESC_", 11) == 0 || strncmp(ch, "FGCTL_FRAME_", 12) == 0 ||
                 strcmp(ch, FGCTL_MSG_WORLD) == 0;
    int i = slot(r, ch);
    if ((!server && !client) || i < 0) {
        return;
    }
    const char *dir = r->dir[server ? 0 : 1];
    char path[512], prev[512];
    if (r->count[i] < FIRST) {
        snprintf(path, sizeof path, "%s/%s-%d", dir, ch, r->count[i]++);
    } else {
        snprintf(path, sizeof path, "%s/%s-last", dir, ch);
        snprintf(prev, sizeof prev, "%s/%s-prev", dir, ch);
        (void)rename(path, prev); /* none yet the first time */
    }
    FILE *f = fopen(path, "wb");
    if (f == NULL || fwrite(rb->data, 1, rb->data_size, f) != rb->data_size || fclose(f) != 0) {
        fprintf(stderr, "lcm_seeds: cannot write %s\n", path);
        r->failed = 1;
    }
}

static int drive(lcm_t *lcm, sim_serve_t *s, const world_t *w)
{
    hal_t h[2];
    hal_robot_desc d[2];
    double gx[2], gy[2];
    for (int i = 0; i < w->n_robots && i < 2; i++) {
        if (hal_simlcm_init_shared(&h[i], lcm, w->robot[i].name, NULL) != HAL_OK ||
            hal_open(&h[i]) != HAL_OK || hal_describe(&h[i], &d[i]) != HAL_OK ||
            hal_simlcm_goal(&h[i], &gx[i], &gy[i]) != HAL_OK) {
            fprintf(stderr, "lcm_seeds: client %s: %s\n", w->robot[i].name, hal_error(&h[i]));
            return -1;
        }
    }
    (void)hal_simlcm_set_goal(&h[1], 7.5, 1.5); /* a cmd_t with has_goal */
    for (int k = 0; k < STEPS; k++) {
        for (int i = 0; i < 2; i++) {
            hal_frame f;
            if (hal_read(&h[i], &f, 2.0) != HAL_OK) {
                fprintf(stderr, "lcm_seeds: read %s: %s\n", w->robot[i].name, hal_error(&h[i]));
                return -1;
            }
            hal_cmd c = sim_demo_control(&d[i], &f, gx[i], gy[i], NULL);
            (void)(k == STEPS - 1 ? hal_stop(&h[i]) : hal_write(&h[i], &c)); /* FLAG_STOP last */
        }
    }
    (void)sim_serve_poll(s, 0);
    for (int i = 0; i < 2; i++) {
        hal_close(&h[i]); /* FLAG_BYE */
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: lcm_seeds SERVER_DIR CLIENT_DIR\n");
        return 2;
    }
    static rec_t r;
    r.dir[0] = argv[1];
    r.dir[1] = argv[2];
    char err[WORLD_ERR_MAX];
    world_t w;
    world_init(&w);
    lcm_t *lcm = lcm_create("memq://");
    if (lcm == NULL || world_parse(&w, fuzz_lcm_world, "fuzz-lcm", err, sizeof err) != 0) {
        fprintf(stderr, "lcm_seeds: %s\n", lcm ? err : "no memq:// LCM");
        return 1;
    }
    lcm_subscription_t *sub = lcm_subscribe(lcm, ".*", on_any, &r);
    sim_serve_opts o = sim_serve_default_opts();
    o.lockstep = 1;
    o.session = FUZZ_LCM_SESSION;
    sim_serve_t *s = sim_serve_create(&w, &o, NULL, lcm, err, sizeof err);
    if (s == NULL) {
        fprintf(stderr, "lcm_seeds: %s\n", err);
        return 1;
    }
    int rc = drive(lcm, s, &w);
    sim_serve_destroy(s);
    while (lcm_handle_timeout(lcm, 0) > 0) {
    }
    lcm_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    world_free(&w);
    return rc != 0 || r.failed;
}
