/* bench_learn.c: simulated control steps per second while learning (the
 * simulator, the controller and the classifier system in the loop), one run
 * per thread: BG in train-bg, BL in train-bl; then J runs at once. */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "host/trainer/learn.h"
#include "host/io/hio_clock.h"

extern const char fgctl_default_fcl[];
extern const unsigned long fgctl_default_fcl_len;

#define BENCH_STEPS 200000u

typedef struct {
    const learn_env_t *env;
    nav_base_t base;
    uint32_t seed;
    uint64_t steps;
    double secs;
} job_t;

static void *run(void *arg)
{
    job_t *j = arg;
    char err[RB_ERR_MAX];
    learn_def_t d = learn_default_def(j->base);
    d.episodes = LEARN_MAX_EPISODES;
    learn_run_t *r = learn_new(j->env, &d, j->seed, err, sizeof err);
    if (r == NULL) {
        fprintf(stderr, "bench_learn: %s\n", err);
        exit(1);
    }
    double t0 = hio_now();
    (void)learn_run_until(r, NULL, BENCH_STEPS);
    j->secs = hio_now() - t0;
    j->steps = learn_stats(r)->steps;
    learn_free(r);
    return NULL;
}

int main(void)
{
    static world_t w[2];
    static rb_file_t rules;
    static learn_env_t env[2];
    char err[RB_ERR_MAX];
    const char *names[2] = {"train-bg", "train-bl"};
    if (rb_read_fcl_text("builtin:expert", fgctl_default_fcl, fgctl_default_fcl_len, &rules, err,
                         sizeof err) != 0) {
        fprintf(stderr, "bench_learn: %s\n", err);
        return 1;
    }
    for (int k = 0; k < 2; k++) {
        world_init(&w[k]);
        if (world_builtin(&w[k], names[k], err, sizeof err) != 0) {
            fprintf(stderr, "bench_learn: %s\n", err);
            return 1;
        }
        env[k].world = &w[k];
        env[k].rules = &rules;
        snprintf(env[k].world_spec, sizeof env[k].world_spec, "%s", names[k]);
        snprintf(env[k].rules_spec, sizeof env[k].rules_spec, "builtin:expert");
    }
    for (int k = 0; k < 2; k++) {
        job_t j = {&env[k], k == 0 ? NAV_BG : NAV_BL, 1, 0, 0};
        run(&j);
        printf("learn %s in %s, 1 run:  %8.0f steps/s  (%llu steps in %.2f s; %.1f us/step)\n",
               learn_base_name(j.base), names[k], (double)j.steps / j.secs,
               (unsigned long long)j.steps, j.secs, 1e6 * j.secs / (double)j.steps);
    }
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    int jobs = n > 1 ? (int)(n > 8 ? 8 : n) : 1;
    job_t js[8];
    pthread_t th[8];
    double t0 = hio_now();
    for (int i = 0; i < jobs; i++) {
        js[i] = (job_t){&env[0], NAV_BG, (uint32_t)(i + 1), 0, 0};
        pthread_create(&th[i], NULL, run, &js[i]);
    }
    uint64_t total = 0;
    for (int i = 0; i < jobs; i++) {
        pthread_join(th[i], NULL);
        total += js[i].steps;
    }
    double secs = hio_now() - t0;
    printf("learn BG in train-bg, %d runs on %d threads: %8.0f steps/s in all\n", jobs, jobs,
           (double)total / secs);
    for (int k = 0; k < 2; k++) {
        world_free(&w[k]);
    }
    return 0;
}
