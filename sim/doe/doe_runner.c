/* doe_runner.c — run every point of a design on a pool of pthreads. The seed
 * ran its DOEs in ADAMS/Insight batch mode, "about 30 runs in less than 4
 * hours" (section 5.2); the runs are independent, so they are spread over
 * threads, and a failed run is reported with its point while the others go on
 * (the seed's protocol asked for runs that complete "without crashes"). */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "snowride/doe.h"
#include "snowride/log.h"
#include "snowride/proc.h"

typedef struct {
    const sr_doe_design *d;
    const sr_doe_factors *fs;
    sr_doe_eval_fn fn;
    void *ctx;
    sr_doe_outcome *out;
    pthread_mutex_t lock;
    size_t next, done, failed;
} pool;

static void report_failure(const pool *P, size_t i, const sr_error *e)
{
    char where[1024], msg[1400];
    size_t o = 0;
    for (size_t j = 0; j < P->fs->k && o < sizeof where; j++) {
        int w = snprintf(where + o, sizeof where - o, "%s%s=%g", j ? " " : "", P->fs->f[j].name,
                         sr_doe_natural(&P->fs->f[j], P->d->x[i * P->d->k + j]));
        if (w < 0)
            break;
        o += (size_t)w;
    }
    sr_error_format(e, msg, sizeof msg);
    sr_log_error("run %zu failed (%s): %s", i + 1, where, msg);
}

static void *worker(void *arg)
{
    pool *P = arg;
    size_t k = P->d->k;
    double nat[SR_DOE_MAX_FACTORS];
    for (;;) {
        pthread_mutex_lock(&P->lock);
        size_t i = P->next < P->d->n ? P->next++ : P->d->n;
        pthread_mutex_unlock(&P->lock);
        if (i == P->d->n)
            break;
        for (size_t j = 0; j < k; j++)
            nat[j] = sr_doe_natural(&P->fs->f[j], P->d->x[i * k + j]);
        sr_error e;
        sr_error_clear(&e);
        double y = NAN, t0 = sr_monotonic_s();
        sr_status s = P->fn(P->ctx, i, nat, &y, &e);
        if (!s && !isfinite(y))
            s = sr_error_set(&e, SR_E_NUMERIC, NULL, -1, -1, "response is not finite (%g)", y);
        sr_doe_outcome *o = &P->out[i];
        o->seconds = sr_monotonic_s() - t0;
        o->status = s;
        o->y = s ? NAN : y;
        if (s)
            sr_error_format(&e, o->message, sizeof o->message);
        else
            o->message[0] = '\0';
        pthread_mutex_lock(&P->lock);
        P->done++;
        if (s) {
            P->failed++;
            report_failure(P, i, &e);
        }
        sr_progress("doe runs", (double)P->done, (double)P->d->n);
        pthread_mutex_unlock(&P->lock);
    }
    return NULL;
}

sr_status sr_doe_run(const sr_doe_design *d, const sr_doe_factors *fs, sr_doe_eval_fn fn,
                     void *ctx, int threads, sr_doe_outcome *out, size_t *nfailed,
                     sr_error *err)
{
    if (threads < 1)
        threads = 1;
    if ((size_t)threads > d->n)
        threads = (int)d->n;
    pool P = {.d = d, .fs = fs, .fn = fn, .ctx = ctx, .out = out};
    pthread_mutex_init(&P.lock, NULL);
    pthread_t *tid = calloc((size_t)threads, sizeof *tid);
    if (!tid) {
        pthread_mutex_destroy(&P.lock);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "thread table");
    }
    int started = 0;
    for (; started < threads; started++)
        if (pthread_create(&tid[started], NULL, worker, &P))
            break;
    if (started == 0)
        worker(&P); /* no thread could start: run in this one */
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
    sr_progress_done();
    free(tid);
    pthread_mutex_destroy(&P.lock);
    *nfailed = P.failed;
    return SR_OK;
}
