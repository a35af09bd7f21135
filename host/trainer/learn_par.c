/* learn_par.c: runs in parallel (pthreads), the progress line, and the
 * evaluation of learned controllers on the suite's validation split. */
#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "host/io/aw.h"
#include "host/trainer/eval_suite.h"
#include "host/trainer/learn_par.h"
#include "host/io/hio_clock.h"

int learn_eval_rules(const ctl_rules_t *rules, int seeds, learn_eval_t *out, char *err,
                     size_t errlen)
{
    memset(out, 0, sizeof *out);
    suite_def suite;
    if (suite_builtin(&suite, "nav", err, errlen) != 0) {
        return -1;
    }
    eval_suite_opts_t so;
    memset(&so, 0, sizeof so);
    so.suite = &suite;
    so.split = SUITE_VALIDATION;
    so.max_worlds = LEARN_EVAL_WORLDS;
    so.jobs = 1; /* runs are evaluated on their own threads already */
    for (int i = 0; i < suite.n; i++) {
        so.keep[i] = 1;
    }
    eval_opts_t o = eval_default_opts();
    o.seeds = seeds;
    eval_suite_result_t *r = malloc(sizeof *r);
    if (r == NULL) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int rc = eval_suite(&so, &o, rules, r, err, errlen);
    for (int i = 0; rc == 0 && i < r->n && out->n < LEARN_EVAL_MAX_WORLDS; i++) {
        out->world[out->n++] = r->result[i];
    }
    out->overall = r->overall;
    free(r);
    return rc == 0 ? 0 : -1;
}

int learn_eval_better(const learn_eval_t *a, const learn_eval_t *b)
{
    if (a->overall.successes != b->overall.successes) {
        return a->overall.successes > b->overall.successes;
    }
    if (a->overall.collisions != b->overall.collisions) {
        return a->overall.collisions < b->overall.collisions;
    }
    return a->overall.time_s < b->overall.time_s;
}

typedef struct {
    learn_batch_t *b;
    pthread_mutex_t lock;
    int next;
} pool_t;

static int take(pool_t *p)
{
    pthread_mutex_lock(&p->lock);
    int i = p->next < p->b->n_jobs ? p->next++ : -1;
    pthread_mutex_unlock(&p->lock);
    return i;
}

/* The learning log of job i, through the atomic writer (host/io/aw.h): it
 * appears under its name, whole, when the run ends. */
typedef struct {
    aw_t *w;
    FILE *f;
} job_log_t;

static int log_open(const learn_batch_t *b, int i, const char *path, const char *header,
                    job_log_t *lg, char *err, size_t errlen)
{
    lg->w = NULL;
    lg->f = NULL;
    if (path == NULL) {
        return 0;
    }
    char name[4200];
    if (b->n_jobs > 1) {
        snprintf(name, sizeof name, "%s.%u", path, (unsigned)b->jobs[i].seed);
    } else {
        snprintf(name, sizeof name, "%s", path);
    }
    lg->w = aw_open(name, err, errlen);
    if (lg->w == NULL) {
        return -1;
    }
    lg->f = aw_file(lg->w);
    fputs(header, lg->f);
    return 0;
}

/* Flush, fsync, rename; on failure the temporary file is removed (an older
 * log of that name is left in place). err may be NULL (an earlier error
 * is the one reported). */
static int log_close(job_log_t *lg, char *err, size_t errlen)
{
    if (lg->w == NULL) {
        return 0;
    }
    int rc = aw_commit(lg->w, err, errlen);
    lg->w = NULL;
    lg->f = NULL;
    return rc;
}

static void one_job(learn_batch_t *b, int i)
{
    learn_job_t *j = &b->jobs[i];
    double t0 = hio_now();
    if (b->resume != NULL) {
        j->run = learn_resume(b->env, b->resume, j->err, sizeof j->err);
    } else {
        j->run = learn_new(b->env, b->def, j->seed, j->err, sizeof j->err);
    }
    if (j->run == NULL) {
        j->failed = 1;
        return;
    }
    job_log_t lg, cl;
    if (log_open(b, i, b->log_path, LEARN_LOG_HEADER, &lg, j->err, sizeof j->err) != 0) {
        j->failed = 1;
        return;
    }
    if (log_open(b, i, b->check_log_path, LEARN_CHECK_LOG_HEADER, &cl, j->err,
                 sizeof j->err) != 0) {
        if (lg.w != NULL) {
            aw_abort(lg.w);
        }
        j->failed = 1;
        return;
    }
    atomic_store(&j->started, 1);
    learn_run_t *r = j->run;
    learn_set_log(r, lg.f);
    learn_set_check_log(r, cl.f, hio_now, t0);
    const learn_stats_t *st = learn_stats(r);
    j->end = LEARN_FINISHED;
    for (;;) {
        if (atomic_load_explicit(&b->stop, memory_order_relaxed) != 0 ||
            (b->stop_after_steps > 0 && st->steps >= b->stop_after_steps)) {
            j->end = LEARN_STOPPED;
            break;
        }
        learn_step_t k = learn_step(r);
        if (k == LEARN_DONE) {
            break;
        }
        if (k == LEARN_ERROR) {
            j->end = LEARN_FAILED;
            j->failed = 1;
            snprintf(j->err, sizeof j->err, "run with seed %u: %s", (unsigned)j->seed,
                     learn_error(r));
            break;
        }
        if (k == LEARN_EPISODE_END && b->save_every > 0 && b->checkpoint != NULL &&
            st->episode % b->save_every == 0 && st->episode < learn_get_def(r)->episodes) {
            (void)b->checkpoint(b->user, i, r);
        }
    }
    learn_publish(r); /* the progress line reads the published figures */
    learn_set_log(r, NULL);
    learn_set_check_log(r, NULL, NULL, 0);
    if (log_close(&lg, j->failed ? NULL : j->err, j->failed ? 0 : sizeof j->err) != 0) {
        j->failed = 1;
    }
    if (log_close(&cl, j->failed ? NULL : j->err, j->failed ? 0 : sizeof j->err) != 0) {
        j->failed = 1;
    }
    j->wall_s = hio_now() - t0;
    if (j->end != LEARN_FINISHED) {
        return;
    }
    j->rules = malloc(sizeof *j->rules);
    if (j->rules == NULL) {
        j->failed = 1;
        snprintf(j->err, sizeof j->err, "out of memory");
        return;
    }
    if (learn_rules(r, j->rules, j->err, sizeof j->err) != 0) {
        j->failed = 1;
        return;
    }
    if (b->eval_seeds > 0) {
        ctl_rules_t cr;
        if (ctl_rules_from_file(j->rules, "learned", &cr, j->err, sizeof j->err) != 0 ||
            learn_eval_rules(&cr, b->eval_seeds, &j->eval, j->err, sizeof j->err) != 0) {
            j->failed = 1;
            return;
        }
        j->evaluated = 1;
    }
}

static void *worker(void *arg)
{
    pool_t *p = arg;
    for (int i; (i = take(p)) >= 0;) {
        if (atomic_load(&p->b->stop) == 0) {
            one_job(p->b, i);
        }
        atomic_store(&p->b->jobs[i].finished, 1);
    }
    return NULL;
}

static void fmt_time(char *buf, size_t n, double s)
{
    if (s < 0 || s > 1e7) {
        snprintf(buf, n, "?");
        return;
    }
    long t = (long)(s + 0.5);
    if (t >= 3600) {
        snprintf(buf, n, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    } else {
        snprintf(buf, n, "%ld:%02ld", t / 60, t % 60);
    }
}

static void print_progress(learn_batch_t *b, double t0, const uint32_t *ep0, int final)
{
    uint64_t steps = 0, eps = 0, eps_total = 0, eps_new = 0;
    uint32_t succ = 0, coll = 0;
    int64_t strength = 0;
    int n_started = 0, n_done = 0, best = -1;
    for (int i = 0; i < b->n_jobs; i++) {
        learn_job_t *j = &b->jobs[i];
        uint32_t total = b->resume != NULL ? b->resume->def.episodes : b->def->episodes;
        if (atomic_load(&j->started) && j->run != NULL) {
            learn_progress_t *p = learn_progress(j->run);
            total = learn_get_def(j->run)->episodes;
            uint32_t e = atomic_load_explicit(&p->episode, memory_order_relaxed);
            eps += e;
            eps_new += e - ep0[i];
            steps += atomic_load_explicit(&p->steps, memory_order_relaxed);
            succ += atomic_load_explicit(&p->successes, memory_order_relaxed);
            coll += atomic_load_explicit(&p->collisions, memory_order_relaxed);
            strength += atomic_load_explicit(&p->mean_strength, memory_order_relaxed);
            int32_t bs = atomic_load_explicit(&p->best_successes, memory_order_relaxed);
            best = bs > best ? bs : best;
            n_started++;
        } else if (b->resume != NULL) {
            eps += b->resume->stats.episode;
        }
        eps_total += total;
        n_done += atomic_load(&j->finished);
    }
    double el = hio_now() - t0;
    char elapsed[32], left[32];
    fmt_time(elapsed, sizeof elapsed, el);
    uint64_t todo = eps_total > eps ? eps_total - eps : 0;
    if (eps_new > 0) {
        fmt_time(left, sizeof left, el * (double)todo / (double)eps_new);
    } else {
        snprintf(left, sizeof left, "?");
    }
    const char *succ_name = b->def->base == NAV_BG ? "goals" : "ok";
    char runs[48] = "";
    if (b->n_jobs > 1) {
        snprintf(runs, sizeof runs, "runs %d/%d  ", n_done, b->n_jobs);
    }
    char checked[48] = "";
    uint32_t per_check = learn_check_runs(b->resume != NULL ? &b->resume->def : b->def);
    if (best >= 0) {
        snprintf(checked, sizeof checked, "  best check %d/%u", best, (unsigned)per_check);
    }
    char line[360];
    snprintf(line, sizeof line,
             "%s%s episode %llu/%llu  steps %llu  %s %u  collisions %u  strength %.2f%s  "
             "%s elapsed  %s left",
             runs, learn_base_name(b->def->base), (unsigned long long)eps,
             (unsigned long long)eps_total, (unsigned long long)steps, succ_name, succ, coll,
             n_started > 0 ? (double)strength / 65536.0 / n_started : 0.0, checked, elapsed,
             final ? "0:00" : left);
    /* one line, rewritten in place; spaces cover a longer previous one */
    fprintf(b->progress, "\r%-110s", line);
    fflush(b->progress);
}

void learn_batch_run(learn_batch_t *b)
{
    atomic_store(&b->stop, 0);
    pool_t pool = {b, PTHREAD_MUTEX_INITIALIZER, 0};
    int n = b->threads < 1 ? 1 : b->threads;
    if (n > b->n_jobs) {
        n = b->n_jobs;
    }
    uint32_t *ep0 = calloc((size_t)b->n_jobs, sizeof *ep0);
    if (b->resume != NULL && ep0 != NULL) {
        ep0[0] = b->resume->stats.episode;
    }
    pthread_t *th = calloc((size_t)n, sizeof *th);
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    int started = 0;
    for (int i = 0; th != NULL && i < n; i++) {
        if (pthread_create(&th[i], NULL, worker, &pool) == 0) {
            started++;
        }
    }
    pthread_sigmask(SIG_SETMASK, &old, NULL);
    if (started == 0) {
        worker(&pool); /* no threads: run here */
    }
    double t0 = hio_now(), last = 0;
    for (;;) {
        int done = 1;
        for (int i = 0; i < b->n_jobs; i++) {
            done &= atomic_load(&b->jobs[i].finished);
        }
        if (b->signalled != NULL && *b->signalled) {
            atomic_store(&b->stop, 1);
        }
        double now = hio_now();
        if (b->progress != NULL && ep0 != NULL && (done || now - last >= 0.25)) {
            print_progress(b, t0, ep0, done);
            last = now;
        }
        if (done) {
            break;
        }
        struct timespec ts = {0, 20 * 1000 * 1000};
        nanosleep(&ts, NULL);
    }
    for (int i = 0; i < started; i++) {
        pthread_join(th[i], NULL);
    }
    if (b->progress != NULL) {
        fputc('\n', b->progress);
        fflush(b->progress);
    }
    free(th);
    free(ep0);
}
