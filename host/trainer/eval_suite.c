/* eval_suite.c: a controller on a split of the benchmark suite (eval_suite.h). */
#include "host/trainer/eval_suite.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* One world to score: the suite's family slot and the seed. */
typedef struct {
    int slot;
    uint32_t seed;
    eval_result_t res;
} job_t;

typedef struct {
    const eval_opts_t *o;
    const ctl_rules_t *rules;
    const suite_def *suite;
    job_t *job;
    int n_jobs;
    _Atomic int next, done, failed;
    pthread_mutex_t err_lock;
    char err[512];
} pool_t;

static int score_world(const pool_t *p, job_t *j, const eval_opts_t *o, char *err, size_t n)
{
    world_t w;
    int rc = suite_world(&w, p->suite->family[j->slot], j->seed, err, n);
    if (rc == 0) {
        rc = eval_world(&w, w.name, p->rules, o, &j->res, err, n);
    }
    world_free(&w);
    return rc;
}

static void *worker(void *arg)
{
    pool_t *p = arg;
    char err[512];
    for (;;) {
        int i = atomic_fetch_add(&p->next, 1);
        if (i >= p->n_jobs || atomic_load(&p->failed)) {
            return NULL;
        }
        if (score_world(p, &p->job[i], p->o, err, sizeof err) != 0) {
            pthread_mutex_lock(&p->err_lock);
            if (!atomic_exchange(&p->failed, 1)) {
                snprintf(p->err, sizeof p->err, "%s", err);
            }
            pthread_mutex_unlock(&p->err_lock);
            return NULL;
        }
        atomic_fetch_add(&p->done, 1);
    }
}

/* How many worlds of family slot i are scored: the split's count less the
 * first_world skipped, at most max_worlds. */
static uint32_t family_count(const eval_suite_opts_t *so, int i)
{
    uint32_t c = so->suite->count[i][so->split];
    c = so->first_world < c ? c - so->first_world : 0;
    return so->max_worlds && so->max_worlds < c ? so->max_worlds : c;
}

/* The worlds to score, family by family in the suite's order. */
static job_t *make_jobs(const eval_suite_opts_t *so, int *n_jobs, char *err, size_t n)
{
    const suite_def *s = so->suite;
    size_t total = 0;
    for (int i = 0; i < s->n; i++) {
        total += so->keep[i] ? family_count(so, i) : 0;
    }
    if (total > EVAL_SUITE_MAX_WORLDS) {
        snprintf(err, n, "suite %s: %zu worlds in the %s split; expected at most %d (--worlds N "
                 "takes the first N of each family)", s->name, total,
                 suite_split_name(so->split), EVAL_SUITE_MAX_WORLDS);
        return NULL;
    }
    job_t *job = calloc(total + 1, sizeof *job);
    if (job == NULL) {
        snprintf(err, n, "out of memory");
        return NULL;
    }
    int k = 0;
    for (int i = 0; i < s->n; i++) {
        uint32_t c = family_count(so, i);
        for (uint32_t w = 0; so->keep[i] && w < c; w++) {
            job[k].slot = i;
            job[k].seed = suite_seed(so->split, so->first_world + w);
            k++;
        }
    }
    *n_jobs = k;
    return job;
}

static void wait_with_progress(pool_t *p, int progress)
{
    int shown = -1;
    while (atomic_load(&p->done) < p->n_jobs && !atomic_load(&p->failed)) {
        int d = atomic_load(&p->done);
        if (progress && d != shown) {
            fprintf(stderr, "\r%d/%d worlds scored ", d, p->n_jobs);
            shown = d;
        }
        struct timespec ts = {0, 200 * 1000 * 1000};
        nanosleep(&ts, NULL);
    }
}

static int run_pool(pool_t *p, int jobs, int progress)
{
    pthread_t th[64];
    int started = 0;
    for (; started < jobs && started < 64; started++) {
        if (pthread_create(&th[started], NULL, worker, p) != 0) {
            break;
        }
    }
    if (started == 0) {
        worker(p);
    }
    wait_with_progress(p, progress);
    for (int i = 0; i < started; i++) {
        pthread_join(th[i], NULL);
    }
    if (progress) {
        fprintf(stderr, "\r%d/%d worlds scored\n", atomic_load(&p->done), p->n_jobs);
    }
    return atomic_load(&p->failed) ? -1 : 0;
}

/* Pictures of each family's first failing worlds: scored again, one at a
 * time (the same seeds give the same runs), with the picture on. */
static int draw_failures(const eval_suite_opts_t *so, pool_t *p, eval_suite_result_t *out,
                         char *err, size_t n)
{
    eval_opts_t o = *p->o;
    o.png_dir = so->png_failures;
    o.png_failures_only = 1;
    o.frames_dir = NULL;
    int drawn[SUITE_MAX_FAMILIES] = {0};
    for (int i = 0; i < p->n_jobs; i++) {
        job_t *j = &p->job[i];
        if (j->res.successes == j->res.runs || drawn[j->slot] >= EVAL_SUITE_PNG_PER_FAMILY) {
            continue;
        }
        job_t again = *j;
        int rc = score_world(p, &again, &o, err, n);
        if (rc != 0) {
            return rc; /* EVAL_ERR_IO: a picture not written */
        }
        drawn[j->slot]++;
        out->pictures++;
    }
    return 0;
}

static int summarise(const eval_suite_opts_t *so, const pool_t *p, eval_suite_result_t *out)
{
    eval_result_t *fam = calloc((size_t)p->n_jobs + 1, sizeof *fam);
    if (fam == NULL) {
        return -1;
    }
    for (int i = 0; i < so->suite->n; i++) {
        if (!so->keep[i]) {
            continue;
        }
        int k = 0;
        for (int j = 0; j < p->n_jobs; j++) {
            if (p->job[j].slot == i) {
                fam[k++] = p->job[j].res;
            }
        }
        int f = out->n++;
        out->family[f] = so->suite->family[i];
        out->worlds[f] = k;
        out->result[f] = eval_overall(fam, k);
        snprintf(out->result[f].world, sizeof out->result[f].world, "%s",
                 suite_family_name(so->suite->family[i]));
    }
    free(fam);
    out->overall = eval_overall(out->result, out->n);
    return 0;
}

int eval_suite(const eval_suite_opts_t *so, const eval_opts_t *o, const ctl_rules_t *rules,
               eval_suite_result_t *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    pool_t p;
    memset(&p, 0, sizeof p);
    p.o = o;
    p.rules = rules;
    p.suite = so->suite;
    p.job = make_jobs(so, &p.n_jobs, err, errlen);
    if (p.job == NULL) {
        return -1;
    }
    pthread_mutex_init(&p.err_lock, NULL);
    int rc = run_pool(&p, so->jobs < 1 ? 1 : so->jobs, so->progress);
    if (rc != 0) {
        snprintf(err, errlen, "%s", p.err);
    }
    if (rc == 0 && summarise(so, &p, out) != 0) {
        snprintf(err, errlen, "out of memory");
        rc = -1;
    }
    if (rc == 0 && so->png_failures != NULL) {
        rc = draw_failures(so, &p, out, err, errlen);
    }
    pthread_mutex_destroy(&p.err_lock);
    free(p.job);
    return rc;
}

static double pct(int a, int b)
{
    return b > 0 ? 100.0 * a / b : 0.0;
}

/* The mean over families of their success and collision percentages:
 * every family weighs the same, whatever its count of robots. */
static void family_means(const eval_suite_result_t *r, double *ok, double *hit)
{
    *ok = *hit = 0.0;
    for (int i = 0; i < r->n; i++) {
        *ok += pct(r->result[i].successes, r->result[i].runs) / r->n;
        *hit += pct(r->result[i].collisions, r->result[i].runs) / r->n;
    }
}

static void print_row(FILE *f, const eval_result_t *x, int worlds)
{
    fprintf(f, "%-11s %6d %5d %8.1f %6d %5d %5d %7d %6.2f %7.1f %6.2f %6.2f\n", x->world, worlds,
            x->runs, pct(x->successes, x->runs), x->collisions, x->wall_collisions,
            x->robot_collisions, eval_timeouts(x), x->path_ratio, x->time_s, x->clear_mean_m,
            x->clear_min_m);
}

void eval_suite_print_table(FILE *f, const eval_suite_opts_t *so, const eval_suite_result_t *r)
{
    fprintf(f, "suite %s, %s split (seeds from %lu)\n", so->suite->name,
            suite_split_name(so->split), (unsigned long)suite_seed(so->split, 0));
    fprintf(f, "%-11s %6s %5s %8s %6s %5s %5s %7s %6s %7s %6s %6s\n", "family", "worlds", "runs",
            "success%", "coll", "wall", "robot", "timeout", "ratio", "time_s", "clear", "min");
    int worlds = 0;
    for (int i = 0; i < r->n; i++) {
        print_row(f, &r->result[i], r->worlds[i]);
        worlds += r->worlds[i];
    }
    print_row(f, &r->overall, worlds);
    double ok, hit;
    family_means(r, &ok, &hit);
    fprintf(f, "mean of the %d families: success %.1f%%, runs with a collision %.1f%%\n", r->n, ok,
            hit);
}

void eval_suite_print_json(FILE *f, const eval_suite_opts_t *so, const eval_suite_result_t *r)
{
    fprintf(f, "{\"suite\": \"%s\", \"split\": \"%s\", \"families\": [", so->suite->name,
            suite_split_name(so->split));
    int worlds = 0;
    for (int i = 0; i < r->n; i++) {
        fprintf(f, "%s{\"family\": \"%s\", \"worlds\": %d, \"figures\": ", i ? ", " : "",
                r->result[i].world, r->worlds[i]);
        eval_print_json(f, &r->result[i], 1);
        fprintf(f, "}");
        worlds += r->worlds[i];
    }
    double ok, hit;
    family_means(r, &ok, &hit);
    fprintf(f, "], \"worlds\": %d, \"pictures\": %d, \"family_mean\": {\"success_pct\": %.2f, "
            "\"collision_pct\": %.2f}, \"overall\": ", worlds, r->pictures, ok, hit);
    eval_print_json(f, &r->overall, 1);
    fprintf(f, "}\n");
}
