/* test_lcm_client.c: a robot client for the end-to-end tests and the
 * benchmark (build/host/tests/lcm_client; not a cmocka test).
 *
 *   lcm_client answer --robot NAME [--lcm URL] [--session ID] [--v V] [--w W]
 *                     [--frames N] [--silent-after N]
 *       answers every frame with (V, W) as fast as frames come; after N
 *       frames (--frames) it closes, after --silent-after N frames it goes on
 *       reading but stops answering (a client that hangs). Prints
 *       "frames F in S s: R frames/s" on stdout.
 * Exit codes: 0 ok, 2 usage, 4 link failed.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "hal/sim/hal_sim.h"
#include "host/io/hio_clock.h"

static int answer(int argc, char **argv)
{
    const char *robot = NULL, *url = NULL, *session = NULL;
    double v = 0.0, w = 0.0;
    long frames = -1, silent_after = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
        if (val == NULL) {
            fprintf(stderr, "lcm_client: answer: '%s' needs a value\n", a);
            return 2;
        }
        if (strcmp(a, "--robot") == 0) {
            robot = val;
        } else if (strcmp(a, "--lcm") == 0) {
            url = val;
        } else if (strcmp(a, "--session") == 0) {
            session = val;
        } else if (strcmp(a, "--v") == 0) {
            v = atof(val);
        } else if (strcmp(a, "--w") == 0) {
            w = atof(val);
        } else if (strcmp(a, "--frames") == 0) {
            frames = atol(val);
        } else if (strcmp(a, "--silent-after") == 0) {
            silent_after = atol(val);
        } else {
            fprintf(stderr, "lcm_client: answer: unknown option '%s'\n", a);
            return 2;
        }
        i++;
    }
    hal_t h;
    if (robot == NULL || hal_simlcm_init(&h, url, robot, session) != HAL_OK) {
        fprintf(stderr, "lcm_client: answer: needs a valid --robot NAME\n");
        return 2;
    }
    if (hal_open(&h) != HAL_OK) {
        fprintf(stderr, "lcm_client: %s\n", hal_error(&h));
        hal_close(&h);
        return 4;
    }
    long n = 0;
    double t0 = 0.0;
    hal_cmd c = {v, w};
    int rc = 0;
    for (;;) {
        hal_frame f;
        int r = hal_read(&h, &f, 1.0);
        if (r == HAL_TIMEOUT) {
            continue;
        }
        if (r != HAL_OK) {
            /* the end of the run (or a silent server) ends the client */
            fprintf(stderr, "lcm_client: %s\n", hal_error(&h));
            rc = n > 0 ? 0 : 4;
            break;
        }
        if (n == 0) {
            t0 = hio_now();
        }
        n++;
        if (silent_after < 0 || n <= silent_after) {
            if (hal_write(&h, &c) != HAL_OK) {
                fprintf(stderr, "lcm_client: %s\n", hal_error(&h));
                rc = 4;
                break;
            }
        }
        if (frames > 0 && n >= frames) {
            break;
        }
    }
    double dt = hio_now() - t0;
    printf("frames %ld in %.3f s: %.0f frames/s\n", n, dt, n > 1 && dt > 0 ? (double)(n - 1) / dt : 0.0);
    hal_close(&h);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "answer") == 0) {
        return answer(argc - 1, argv + 1);
    }
    fprintf(stderr, "usage: lcm_client answer --robot NAME [--lcm URL] [--session ID] [--v V] [--w W] [--frames N] [--silent-after N]\n");
    return 2;
}
