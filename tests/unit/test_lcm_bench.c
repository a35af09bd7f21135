/* test_lcm_bench.c: LCM throughput in one process over memq:// (not a
 * cmocka test; build/host/tests/lcm_bench, run by tests/e2e/sim_lcm_bench.sh
 * with the udpm figures). A lockstep server and N clients in one thread,
 * each client answering every frame at once with a fixed command: frames
 * per second (client frames delivered) and steps per second, for the
 * `open` world (1 Pioneer) and `crossing` (4). Prints figures only.
 *
 * usage: lcm_bench [SECONDS_PER_CASE]   (default 1.0)
 */
#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "hal/sim/hal_sim.h"
#include "host/simulator/sim_serve.h"
#include "host/io/hio_clock.h"

static int run_case(const char *world_name, double seconds)
{
    world_t w;
    char err[WORLD_ERR_MAX];
    if (world_builtin(&w, world_name, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    lcm_t *lcm = lcm_create("memq://");
    sim_serve_opts o = sim_serve_default_opts();
    o.lockstep = 1;
    sim_serve_t *s = sim_serve_create(&w, &o, NULL, lcm, err, sizeof err);
    if (s == NULL) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    int n = w.n_robots;
    hal_t *h = calloc((size_t)n, sizeof *h);
    for (int i = 0; i < n; i++) {
        if (hal_simlcm_init_shared(&h[i], lcm, w.robot[i].name, NULL) != HAL_OK ||
            hal_open(&h[i]) != HAL_OK) {
            fprintf(stderr, "client %s: %s\n", w.robot[i].name, hal_error(&h[i]));
            return 1;
        }
    }
    /* the robots turn on the spot: nothing ends the run */
    hal_cmd c = {0.0, 0.5};
    long frames = 0;
    double t0 = hio_now(), t = t0;
    uint64_t steps0 = sim_steps(sim_serve_sim(s));
    while (t - t0 < seconds) {
        for (int i = 0; i < n; i++) {
            hal_frame f;
            if (hal_read(&h[i], &f, 1.0) != HAL_OK) {
                fprintf(stderr, "client %s: no frame: %s\n", w.robot[i].name, hal_error(&h[i]));
                return 1;
            }
            frames++;
            hal_write(&h[i], &c);
        }
        t = hio_now();
    }
    uint64_t steps = sim_steps(sim_serve_sim(s)) - steps0;
    printf("memq lockstep %-9s %d robot%s: %8.0f frames/s, %7.0f steps/s (%.0fx real time at "
           "10 Hz)\n",
           world_name, n, n == 1 ? " " : "s", frames / (t - t0), steps / (t - t0),
           steps / (t - t0) / 10.0);
    for (int i = 0; i < n; i++) {
        hal_close(&h[i]);
    }
    free(h);
    sim_serve_destroy(s);
    lcm_destroy(lcm);
    world_free(&w);
    return 0;
}

int main(int argc, char **argv)
{
    double seconds = argc > 1 ? atof(argv[1]) : 1.0;
    if (!(seconds > 0 && seconds < 3600)) {
        fprintf(stderr, "usage: lcm_bench [SECONDS_PER_CASE]\n");
        return 2;
    }
    return run_case("open", seconds) || run_case("crossing", seconds);
}
