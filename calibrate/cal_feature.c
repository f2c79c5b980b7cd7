/* cal_feature.c — the number a residual compares, computed the same way on
 * the field run and on its simulation (like with like).
 *
 * Band energies use a 2nd-order Butterworth high-pass at f_lo followed by a
 * 2nd-order Butterworth low-pass at f_hi (bilinear transform with
 * pre-warping, Oppenheim & Schafer §7.1), run over the window plus up to 1 s
 * before it so the filters have settled; the feature is the mean square of
 * the output over the window. Time-domain filters rather than Welch: they
 * are reentrant (the FFTW planner is not thread-safe and the features are
 * computed in the evaluator's threads) and give the same band energy for
 * the 500 Hz simulation and the 100/500 Hz field channels alike. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/calibrate.h"

#define SETTLE_S 1.0
#define RMS_F_LO 0.3   /* Hz: below it, the trail's grade and the speed changes */
#define RMS_F_HI 20.0  /* Hz: the seed's PSD band of interest (§4.3.1 Fig. 4.2) */

typedef struct biquad {
    double b0, b1, b2, a1, a2, z1, z2;
} biquad;

/* Butterworth 2nd order, Q = 1/sqrt(2), bilinear with pre-warping. */
static void biquad_design(biquad *q, double fc, double fs, bool high)
{
    double k = tan(M_PI * fc / fs), k2 = k * k, r2 = sqrt(2.0);
    double norm = 1.0 / (1.0 + r2 * k + k2);
    if (high) {
        q->b0 = norm;
        q->b1 = -2 * norm;
        q->b2 = norm;
    } else {
        q->b0 = k2 * norm;
        q->b1 = 2 * k2 * norm;
        q->b2 = k2 * norm;
    }
    q->a1 = 2 * (k2 - 1) * norm;
    q->a2 = (1 - r2 * k + k2) * norm;
    q->z1 = q->z2 = 0;
}

static double biquad_step(biquad *q, double x)
{
    double y = q->b0 * x + q->z1; /* transposed direct form II */
    q->z1 = q->b1 * x - q->a1 * y + q->z2;
    q->z2 = q->b2 * x - q->a2 * y;
    return y;
}

/* Sample i of the channel, or of its central-difference derivative. */
static double value_at(const sr_channel *ch, int64_t i, bool deriv)
{
    if (!deriv)
        return ch->data[i];
    int64_t a = i > 0 ? i - 1 : i, b = i + 1 < ch->n ? i + 1 : i;
    if (a == b)
        return NAN;
    return (ch->data[b] - ch->data[a]) * ch->rate / (double)(b - a);
}

/* Sample index range of [t_lo, t_hi]; false when outside the record. */
static bool window(const sr_channel *ch, double t_lo, double t_hi, int64_t *i0, int64_t *i1)
{
    *i0 = (int64_t)ceil((t_lo - ch->t0) * ch->rate - 1e-9);
    *i1 = (int64_t)floor((t_hi - ch->t0) * ch->rate + 1e-9);
    if (*i0 < 0)
        *i0 = 0;
    if (*i1 > ch->n - 1)
        *i1 = ch->n - 1;
    return *i1 - *i0 >= 1;
}

static double mean_std(const sr_channel *ch, int64_t i0, int64_t i1, bool deriv, bool want_std)
{
    double s = 0, s2 = 0;
    int64_t n = 0;
    for (int64_t i = i0; i <= i1; i++) {
        double v = value_at(ch, i, deriv);
        if (!isfinite(v))
            return NAN;
        s += v;
        n++;
    }
    double m = s / (double)n;
    if (!want_std)
        return m;
    for (int64_t i = i0; i <= i1; i++) {
        double d = value_at(ch, i, deriv) - m;
        s2 += d * d;
    }
    return sqrt(s2 / (double)(n - 1));
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of the window: the level of the drive axle's speed or torque
 * without its spin-ups over single bumps (sparse spikes a mean keeps, whose
 * timing and size the rebuilt profile cannot reproduce). */
static double median(const sr_channel *ch, int64_t i0, int64_t i1)
{
    size_t n = (size_t)(i1 - i0 + 1);
    double *v = malloc(n * sizeof *v);
    if (!v)
        return NAN;
    for (size_t i = 0; i < n; i++) {
        v[i] = ch->data[i0 + (int64_t)i];
        if (!isfinite(v[i])) {
            free(v);
            return NAN;
        }
    }
    qsort(v, n, sizeof *v, cmp_double);
    double m = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    free(v);
    return m;
}

static double band_ms(const sr_channel *ch, int64_t i0, int64_t i1, bool deriv, double f_lo,
                      double f_hi)
{
    if (!(f_hi < 0.45 * ch->rate))
        return NAN;
    biquad hp, lp;
    biquad_design(&hp, f_lo, ch->rate, true);
    biquad_design(&lp, f_hi, ch->rate, false);
    int64_t s = i0 - (int64_t)llround(SETTLE_S * ch->rate);
    if (s < 0)
        s = 0;
    /* start the filters from the first value to avoid a step transient */
    double x0 = value_at(ch, s, deriv), acc = 0;
    if (!isfinite(x0))
        return NAN;
    /* exact steady state for a constant input x0 with output 0:
     *   z2 = b2 x0, z1 = b1 x0 + z2 */
    hp.z2 = hp.b2 * x0;
    hp.z1 = hp.b1 * x0 + hp.z2;
    for (int64_t i = s; i <= i1; i++) {
        double v = value_at(ch, i, deriv);
        if (!isfinite(v))
            return NAN;
        double y = biquad_step(&lp, biquad_step(&hp, v));
        if (i >= i0)
            acc += y * y;
    }
    return acc / (double)(i1 - i0 + 1);
}

/* The statistic of one channel (r's kind, window and band). */
static double statistic(const sr_cal_resid *r, const char *name, bool deriv, const sr_run *run)
{
    const sr_channel *ch = sr_run_find(run, name);
    if (!ch || !ch->data || ch->n < 2)
        return NAN;
    int64_t i0, i1;
    if (!window(ch, r->t_lo, r->t_hi, &i0, &i1))
        return NAN;
    switch (r->kind) {
    case SR_CAL_K_MEAN:
        return mean_std(ch, i0, i1, deriv, false);
    case SR_CAL_K_STD:
        return mean_std(ch, i0, i1, deriv, true);
    case SR_CAL_K_RMS:
        return sqrt(band_ms(ch, i0, i1, deriv, RMS_F_LO, RMS_F_HI));
    case SR_CAL_K_BAND:
        return band_ms(ch, i0, i1, deriv, r->f_lo, r->f_hi);
    case SR_CAL_K_MEDIAN:
        return median(ch, i0, i1);
    default:
        return NAN;
    }
}

/* A relative feature: ln of the channel's statistic less the mean ln of the
 * same statistic over its peers (itself among them), so that a factor
 * common to the run's levels cancels. */
double sr_cal_feature(const sr_cal_resid *r, const sr_run *run)
{
    double x = statistic(r, r->channel, r->deriv, run);
    if (!r->npeer)
        return x;
    if (!(x > 0))
        return NAN;
    double ref = 0;
    for (unsigned i = 0; i < r->npeer; i++) {
        /* a peer named "Dcs'" is the derivative of Dcs */
        char name[16];
        snprintf(name, sizeof name, "%s", r->peer[i]);
        size_t n = strlen(name);
        bool deriv = n > 0 && name[n - 1] == '\'';
        if (deriv)
            name[n - 1] = 0;
        double y = statistic(r, name, deriv, run);
        if (!(y > 0))
            return NAN;
        ref += log(y);
    }
    return log(x) - ref / (double)r->npeer;
}
