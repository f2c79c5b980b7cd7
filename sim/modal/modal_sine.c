/* modal_sine.c — forced-excitation transmissibility of seed §4.3.4 (eq. 4.3,
 * Fig. 4.15): the ground under both contacts moved by A sin(2 pi f t), the
 * response measured over whole steady-state cycles after the transient, and
 *   H_b = rms(A_Zb)/rms(A_Zg),  H_Zc = rms(Z_c)/rms(Z_g),  H_phic = rms(phi_c)/rms(Z_g).
 *
 * Sampling of the measured cycles: m = ceil(rate/f) points per cycle, so
 * the effective rate is at least --rate; the mean over whole cycles of
 * equally spaced samples (rectangle rule) is exact for every harmonic of f
 * below m/2, hence the rms of a periodic response is exact up to the rate's
 * Nyquist frequency. The rms is taken about the mean over those cycles, so a
 * static offset (nonlinear models) does not count as vibration. */
#include "snowride/modal.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "snowride/proc.h"

void sr_sine_opts_default(sr_sine_opts *o)
{
    o->amplitude = 0.010;   /* §4.3.4: 0.5 and 10 mm */
    o->rate = 500.0;        /* the logger's rate (§2.4) */
    /* Transient: 4 s is 5 time constants of the bounce mode at zeta = 0.15
     * (1/(zeta w) = 0.76 s); measured on the default vehicle at 4 m/s, 4 s
     * and 16 s of settling agree within 0.2 % (docs/sim/modal.md). One
     * cycle at least for the slow end. */
    o->settle = 4.0;
    o->settle_cycles = 1;
    o->cycles = 2;
    o->jobs = 2;
}

sr_status sr_sine_check(const double *freqs, size_t nf, const sr_sine_opts *o, sr_error *err)
{
    if (nf == 0)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "sine: the frequency list is empty");
    if (!(o->rate > 0) || !isfinite(o->rate))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "sine: rate %g Hz must be > 0",
                            o->rate);
    for (size_t k = 0; k < nf; k++) {
        if (!(freqs[k] > 0) || !isfinite(freqs[k]))
            return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                                "sine: frequency %zu of the list (%g Hz) must be finite and > 0",
                                k + 1, freqs[k]);
        if (freqs[k] > 0.5 * o->rate)
            return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                                "sine: frequency %zu of the list (%g Hz) is above half the "
                                "output rate (%g Hz)",
                                k + 1, freqs[k], 0.5 * o->rate);
    }
    if (!(o->amplitude > 0) || !isfinite(o->amplitude))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "sine: amplitude %g m must be > 0", o->amplitude);
    if (o->cycles < 1 || o->settle_cycles < 0 || !(o->settle >= 0))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "sine: need cycles >= 1, settle-cycles >= 0, settle >= 0 s");
    if (o->jobs < 1)
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "sine: jobs %d must be >= 1",
                            o->jobs);
    return SR_OK;
}

void sr_sine_logspace(double f0, double f1, size_t n, double *out)
{
    if (n == 1) {
        out[0] = f0;
        return;
    }
    double l0 = log(f0), l1 = log(f1);
    for (size_t k = 0; k < n; k++)
        out[k] = exp(l0 + (l1 - l0) * (double)k / (double)(n - 1));
    out[n - 1] = f1;
}

static double rms_about_mean(const double *x, size_t n)
{
    double mean = 0;
    for (size_t k = 0; k < n; k++)
        mean += x[k];
    mean /= (double)n;
    double s = 0;
    for (size_t k = 0; k < n; k++)
        s += (x[k] - mean) * (x[k] - mean);
    return sqrt(s / (double)n);
}

/* One frequency. */
static sr_status sine_point(const sr_modal_system *sys, double f, const sr_sine_opts *o,
                            sr_sine_point *pt, sr_error *err)
{
    double t_start = sr_monotonic_s();
    double period = 1.0 / f;
    /* Settle: at least `settle` seconds and `settle_cycles` cycles, rounded
     * up to whole cycles so the measured ones start at phase zero. */
    double settle = fmax(o->settle, o->settle_cycles * period);
    double t1 = ceil(settle / period - 1e-9) * period;
    size_t m = (size_t)ceil(o->rate * period - 1e-9);
    if (m < 4)
        m = 4;
    size_t n = m * (size_t)o->cycles;
    double *buf = malloc(5 * n * sizeof *buf);
    if (!buf)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "sine: %zu samples", n);
    double *t = buf, *zc = buf + n, *phi = buf + 2 * n, *azb = buf + 3 * n, *zg = buf + 4 * n;
    double dts = period / (double)m;
    for (size_t k = 0; k < n; k++)
        t[k] = t1 + (double)k * dts;
    /* Ramp the amplitude in over one cycle (at most half the settling
     * time): the ground starts from rest. */
    sr_modal_excitation e = {.kind = SR_EXC_SINE, .amplitude = o->amplitude, .rear_sign = 1.0,
                             .freq = f, .ramp = fmin(period, 0.5 * t1)};
    sr_modal_trace tr = {.n = n, .t = t, .zc = zc, .phic = phi,
                         .azb = sys->has_driver ? azb : NULL};
    sr_status s = sys->simulate(sys->ctx, &e, &tr, err);
    if (s == SR_OK) {
        for (size_t k = 0; k < n; k++)
            sr_modal_ground(&e, t[k], 0, &zg[k], NULL, NULL);
        double zg_rms = rms_about_mean(zg, n);
        /* A_Zg = -w^2 Z_g once the ramp is over: rms(A_Zg) = w^2 rms(Z_g). */
        double w = 2.0 * M_PI * f;
        pt->freq = f;
        pt->hzc = rms_about_mean(zc, n) / zg_rms;
        pt->hphic = rms_about_mean(phi, n) / zg_rms;
        pt->hb = sys->has_driver ? rms_about_mean(azb, n) / (w * w * zg_rms) : NAN;
        pt->t_measure = t1;
    }
    free(buf);
    pt->wall = sr_monotonic_s() - t_start;
    return s;
}

typedef struct {
    const sr_modal_system *sys;
    const double *freqs;
    size_t nf;
    const sr_sine_opts *o;
    sr_sine_point *out;
    pthread_mutex_t lock;
    size_t next;          /* next frequency to take */
    sr_status status;     /* first failure */
    size_t failed_at;
    sr_error err;
} sweep_ctx;

static void *sweep_worker(void *arg)
{
    sweep_ctx *c = arg;
    for (;;) {
        pthread_mutex_lock(&c->lock);
        size_t k = c->next++;
        bool stop = c->status != SR_OK;
        pthread_mutex_unlock(&c->lock);
        if (stop || k >= c->nf)
            return NULL;
        sr_error e;
        sr_error_clear(&e);
        sr_status s = sine_point(c->sys, c->freqs[k], c->o, &c->out[k], &e);
        if (s != SR_OK) {
            pthread_mutex_lock(&c->lock);
            if (c->status == SR_OK || k < c->failed_at) {
                c->status = s;
                c->failed_at = k;
                c->err = e;
            }
            pthread_mutex_unlock(&c->lock);
        }
    }
}

sr_status sr_sine_sweep(const sr_modal_system *sys, const double *freqs, size_t nf,
                        const sr_sine_opts *o, sr_sine_point *out, sr_error *err)
{
    sr_status s = sr_sine_check(freqs, nf, o, err);
    if (s != SR_OK)
        return s;
    sweep_ctx c = {.sys = sys, .freqs = freqs, .nf = nf, .o = o, .out = out, .next = 0,
                   .status = SR_OK, .failed_at = nf};
    sr_error_clear(&c.err);
    pthread_mutex_init(&c.lock, NULL);
    size_t nthreads = (size_t)o->jobs < nf ? (size_t)o->jobs : nf;
    pthread_t *th = calloc(nthreads, sizeof *th);
    size_t started = 0;
    if (th) {
        for (size_t j = 1; j < nthreads; j++) {
            if (pthread_create(&th[j], NULL, sweep_worker, &c) != 0)
                break;
            started++;
        }
    }
    sweep_worker(&c);   /* the calling thread works too */
    for (size_t j = 1; j <= started; j++)
        pthread_join(th[j], NULL);
    free(th);
    pthread_mutex_destroy(&c.lock);
    if (c.status != SR_OK) {
        char buf[1200];
        return sr_error_set(err, c.status, c.err.file[0] ? c.err.file : NULL, c.err.offset,
                            c.err.line, "sine at %g Hz: %s", freqs[c.failed_at],
                            sr_error_format(&c.err, buf, sizeof buf));
    }
    return SR_OK;
}

size_t sr_modal_local_peaks(const double *x, const double *y, size_t n, double *fx, double *fy,
                            size_t max)
{
    size_t count = 0;
    for (size_t k = 1; k + 1 < n; k++) {
        if (!isfinite(y[k - 1]) || !isfinite(y[k]) || !isfinite(y[k + 1]))
            continue;
        if (!(y[k] > y[k - 1] && y[k] >= y[k + 1]))
            continue;
        /* Parabola through the three points in (log x, y). */
        double u0 = log(x[k - 1]), u1 = log(x[k]), u2 = log(x[k + 1]);
        double d1 = (y[k] - y[k - 1]) / (u1 - u0), d2 = (y[k + 1] - y[k]) / (u2 - u1);
        double c2 = (d2 - d1) / (u2 - u0);
        double u = u1, v = y[k];
        if (c2 < 0) {
            /* y = y1 + d1 (u - u1) + c2 (u - u0)(u - u1) ... vertex: */
            double b1 = d1 + c2 * (u1 - u0);      /* slope at u1 */
            u = u1 - b1 / (2.0 * c2);
            if (u < u0 || u > u2)
                u = u1;
            v = y[k] + b1 * (u - u1) + c2 * (u - u1) * (u - u1);
        }
        if (count < max) {
            fx[count] = exp(u);
            fy[count] = v;
        }
        count++;
    }
    return count;
}
