/* cal_eval.c — the simulations of a calibration, in-process and in
 * parallel: K parameter vectors x nruns runs are independent tasks taken by
 * opts.jobs threads from a shared counter; each task copies the vehicle,
 * sets its parameters, owns its sr_sim (sim.h: distinct objects may be used
 * from distinct threads) and writes only its run's block of its row of R,
 * so the result does not depend on the number of threads. */
#include <math.h>
#include <pthread.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cal_cluster.h"
#include "cal_internal.h"
#include "snowride/proc.h"

sr_status cal_apply(const sr_cal_problem *c, sr_vehicle *v, const double *x, sr_error *err)
{
    for (size_t j = 0; j < c->np; j++) {
        sr_status st = sr_vehicle_set(v, c->p[j].path, x[j], err);
        if (st != SR_OK)
            return st;
    }
    return SR_OK;
}

sr_status sr_cal_simulate(const sr_cal_problem *c, size_t k, const sr_vehicle *v, sr_run *out,
                          sr_error *err)
{
    const sr_cal_run *r = &c->runs[k];
    sr_sim_config cfg;
    sr_sim_config_init(&cfg);
    cfg.ground.profile = &r->profile;
    if (c->opts.drive == SR_CAL_DRIVE_TRACK) {
        sr_drive_track_init(&cfg.drive, r->xt, r->xx, r->xv, r->xn);
    } else {
        cfg.drive.mode = SR_DRIVE_TORQUE_TABLE;
        cfg.drive.table_t = r->tt;
        cfg.drive.table_tau = r->tq;
        cfg.drive.table_n = r->tn;
    }
    cfg.v0 = r->v0;
    cfg.x_start = r->x_start;
    cfg.duration = r->duration;
    cfg.rate = 500.0; /* the field's frame-sensor rate (Table 2.3) */
    cfg.rtol = c->opts.rtol > 0 ? c->opts.rtol : cfg.rtol;
    sr_sim *s = NULL;
    sr_status st = sr_sim_new(v, &cfg, &s, err);
    if (st == SR_OK)
        st = sr_sim_run(s, NULL, out, NULL, err);
    sr_sim_free(s);
    return st;
}

typedef struct pool {
    sr_cal_problem *c;
    size_t K, ntasks, next;
    size_t order[SR_CAL_MAX_RUNS]; /* runs, longest simulation first */
    const double *X;
    double *R;
    pthread_mutex_t lock;
    sr_status st;          /* first hard error (memory), else SR_OK */
    sr_error err;
} pool;

/* One task: vector q, run k. A failed simulation is a penalty block: the
 * trust region then rejects the step (cost up) and shrinks. */
static void task(pool *P, size_t q, size_t k)
{
    sr_cal_problem *c = P->c;
    const sr_cal_run *run = &c->runs[k];
    double *row = P->R + q * c->nres;
    sr_error err;
    sr_error_clear(&err);
    bool ok;
    if (c->memo && cal_memo_find(c->memo, k, P->X + q * c->np, row + run->r0, run->nr, &ok)) {
        pthread_mutex_lock(&P->lock); /* remembered (cal_cluster.h): counted as made */
        c->nsims++;
        c->nsim_failed += ok ? 0 : 1;
        pthread_mutex_unlock(&P->lock);
        return;
    }
    double t0 = sr_monotonic_s();
    sr_vehicle *v = sr_vehicle_copy(c->base);
    sr_run *sim = sr_run_new(run->id);
    sr_status st = v && sim ? cal_apply(c, v, P->X + q * c->np, &err)
                            : sr_error_set(&err, SR_E_NOMEM, NULL, -1, -1, "simulation");
    ok = st == SR_OK && sr_cal_simulate(c, k, v, sim, &err) == SR_OK;
    for (size_t i = run->r0; i < run->r0 + run->nr; i++)
        row[i] = ok ? cal_weighted(&c->res[i], sr_cal_feature(&c->res[i], sim)) : SR_CAL_PENALTY;
    if (c->memo && st != SR_E_NOMEM)
        cal_memo_put(c->memo, k, P->X + q * c->np, row + run->r0, run->nr, ok);
    sr_run_free(sim);
    sr_vehicle_free(v);
    double dt = sr_monotonic_s() - t0;
    pthread_mutex_lock(&P->lock);
    c->nsims++;
    c->nsim_failed += ok ? 0 : 1;
    c->sim_seconds += dt;
    if (st == SR_E_NOMEM && P->st == SR_OK) {
        P->st = st;
        P->err = err;
    }
    pthread_mutex_unlock(&P->lock);
}

static void *worker(void *arg)
{
    pool *P = arg;
    for (;;) {
        pthread_mutex_lock(&P->lock);
        size_t t = P->next++;
        pthread_mutex_unlock(&P->lock);
        if (t >= P->ntasks)
            return NULL;
        task(P, t / P->c->nruns, P->order[t % P->c->nruns]);
    }
}

/* Each simulation allocates its sample channels (38 of them, about 2.7 MB
 * for an 18 s run at 500 Hz) and frees them once its residuals are taken.
 * glibc hands the top of a heap back to the kernel when more than 128 KB
 * lie free there (M_TRIM_THRESHOLD), so the next simulation faulted the
 * same pages in again: about 600 page faults per simulation, a tenth of its
 * CPU time on this machine (bench/sim_calrun; docs/calibrate.md, speed).
 * A calibration keeps up to 256 MB of freed heap instead, and serves the
 * channels from the heap rather than from fresh mappings (M_MMAP_THRESHOLD:
 * a 40 s run's channels are 160 KB each). Process-wide, set once, before
 * the first worker thread starts. */
static void keep_heap(void)
{
#ifdef __GLIBC__
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
}

sr_status sr_cal_eval(sr_cal_problem *c, size_t K, const double *X, double *R, sr_error *err)
{
    static pthread_once_t heap_once = PTHREAD_ONCE_INIT;
    pthread_once(&heap_once, keep_heap);
    pool P = {.c = c, .K = K, .ntasks = K * c->nruns, .X = X, .R = R, .st = SR_OK};
    sr_error_clear(&P.err);
    /* longest first, so that the threads finish a batch together */
    for (size_t k = 0; k < c->nruns; k++) {
        size_t m = k;
        while (m > 0 && c->runs[P.order[m - 1]].duration < c->runs[k].duration) {
            P.order[m] = P.order[m - 1];
            m--;
        }
        P.order[m] = k;
    }
    pthread_mutex_init(&P.lock, NULL);
    int jobs = c->opts.jobs > 0 ? c->opts.jobs : 1;
    if ((size_t)jobs > P.ntasks)
        jobs = (int)P.ntasks;
    pthread_t th[64];
    if (jobs > 64)
        jobs = 64;
    int started = 0;
    for (int i = 1; i < jobs; i++)
        if (pthread_create(&th[started], NULL, worker, &P) == 0)
            started++;
    worker(&P); /* the calling thread works too */
    for (int i = 0; i < started; i++)
        pthread_join(th[i], NULL);
    pthread_mutex_destroy(&P.lock);
    if (P.st != SR_OK) {
        *err = P.err;
        return P.st;
    }
    return SR_OK;
}
