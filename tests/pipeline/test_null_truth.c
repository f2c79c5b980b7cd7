/* test_null_truth.c — the null test of the validation (issue 13): the
 * truth vehicle on the true ground, driven as the field run was, must
 * reproduce the field run once the simulation passes through the
 * recording's own sensor chain. If it does not, no ratio of the validation
 * can be read as a model difference.
 *
 * For every segment S1-S4 and its three passes (speed factors 1.0, 0.97,
 * 1.03, as snowride-testday rides them):
 *   field  the truth pass T (sr_testday_truth_run) logged by the test day's
 *          logger into an SIE file (sr_testday_log_vehicle, the file the
 *          pipeline ingests) and read back with the SIE reader;
 *   sim    the truth vehicle on the same true ground from the same start,
 *          replaying the RECORDED drive torque (the file's TORQUE channel,
 *          100 Hz, noisy, 12 bits: what the pipeline's Sim_torque replays),
 *          simulated at 2500 Hz (the analogue side), then passed through
 *          the sensor chain written HERE from the datasheet facts (seed
 *          §2.4.1, Table 2.3), independently of fixtures/testday_logger.c
 *          and fixtures/profiling_chain.c (no code shared with them):
 *            Azl, Axl, phi_pc  6-pole Butterworth low-pass, 40 Hz cut-off
 *                              (bilinear, pre-warped, at 2500 Hz, started
 *                              at rest), sampled at 500 Hz, 12 bits;
 *            Azs               seat pad, not filtered, 500 Hz, 12 bits;
 *            Dcs, Dll          strain gauges, not filtered, 100 Hz, 12 bits;
 *          the 12-bit converter spans each channel's range as the recording
 *          declares it (SIE core:range_min/max), in the file's units (mm,
 *          deg/s).
 * Compared over the validation window (from 1 s after the launch to the
 * brake, by distance travelled): end distance within 1 %; rms of Azl,
 * phi_pc, Azs and the mean of Dcs, Dll within 5 %. Every pass must hold;
 * median and worst printed.
 *
 * The residuals and what explains them (printed per pass):
 *   - end distance: the replay runs 0.01-0.31 % further (median 0.15 %).
 *     Replaying the truth's own torque (500 Hz, exact) instead gives
 *     0.01-0.06 % (measured 2026-12-17), so most of it is the logged
 *     torque's 100 Hz sampling (linear in between), 1.5 N m bridge noise and
 *     0.11 N m steps.
 *   - rms Azl, phi_pc: the sensors' own noise and vibration pick-up, which
 *     the chain written here does not add (it is not a datasheet figure of
 *     the chain but of the sensor). Measured on the recording's pre-launch
 *     rest (sigma, printed), it adds sigma^2 to the field's mean square: the
 *     "noise predicts" figure printed next to each ratio is
 *     1 / sqrt(1 + sigma^2 / rms_sim^2) - 1, what the ratio would be from
 *     the noise alone. The sensors' bias and 0.2 % scale error shift it by less.
 *   - rms Azs: the seat pad flaps against the seat when the driver leaves
 *     it and lands again (seed §4.3.1): short spikes in the field record
 *     that no model of the seat produces. Their share is printed: the
 *     field's rms with the samples that differ from the chained simulation
 *     by more than 20 m/s^2 left out.
 *   - mean Dcs, Dll: 0.2 mm gauge noise, zero mean, and the replay's speed
 *     error (a few hundredths of a per cent).
 * The chain's filter is checked first against the Butterworth magnitude
 * |H(f)|^2 = 1 / (1 + (f/fc)^12). Its share in the rms figures is small:
 * run without it, the rms of Azl and phi_pc move by 0.2-0.3 % at most (the
 * simulated frame carries little above 40 Hz); it is what makes the peaks
 * and the spectra of the two sides comparable. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/sie.h"
#include "snowride/sim.h"
#include "snowride/testday.h"
#include "snowride/testday_logger.h"
#include "testlib.h"

/* datasheet facts of the chain (seed §2.4.1, Table 2.3) */
#define AA_ORDER 6         /* Butterworth poles */
#define AA_FC 40.0         /* Hz, cut-off */
#define ADC_BITS 12        /* SoMat 2100 converter */
#define FAST_RATE 500.0    /* Hz: frame sensors and the seat pad */
#define SLOW_RATE 100.0    /* Hz: strain gauges, torque */
#define OVERSAMPLE 5       /* the simulation runs at 2500 Hz, the analogue side */
#define SIM_RATE (FAST_RATE * OVERSAMPLE)
#define SPIKE_MPS2 20.0    /* a seat-pad sample this far off the simulation is a flap */
#define DAY_SEED 2004      /* snowride-testday's default seed, per pass + 1000 k + 10 p */

/* One sampled series: value i at t0 + i / rate. */
typedef struct series {
    double *v;
    size_t n;
    double t0, rate;
} series;

/* The 6-pole Butterworth low-pass as three biquads from the bilinear
 * transform with the cut-off pre-warped, run from rest at the first value
 * (a logger that was on before the record starts). Section k has the
 * analogue poles at angle phi_k = pi (2k + 1) / (2 n) off the imaginary
 * axis: s^2 + 2 sin(phi_k) K s + K^2, K = tan(pi fc / fs). */
static void butterworth(double *x, size_t n, double fs)
{
    double K = tan(M_PI * AA_FC / fs), x0 = x[0];
    for (size_t i = 0; i < n; i++)
        x[i] -= x0;
    for (int k = 0; k < AA_ORDER / 2; k++) {
        double s = sin(M_PI * (2 * k + 1) / (2.0 * AA_ORDER));
        double a0 = 1 + 2 * s * K + K * K, a1 = 2 * (K * K - 1) / a0, a2 = (1 - 2 * s * K + K * K) / a0;
        double b0 = K * K / a0, w1 = 0, w2 = 0; /* direct form II */
        for (size_t i = 0; i < n; i++) {
            double w = x[i] - a1 * w1 - a2 * w2;
            x[i] = b0 * (w + 2 * w1 + w2);
            w2 = w1;
            w1 = w;
        }
    }
    for (size_t i = 0; i < n; i++)
        x[i] += x0;
}

/* 12 bits over [lo, hi]: the nearest of 4096 levels lo + q k, saturating. */
static double adc(double v, double lo, double hi)
{
    double q = (hi - lo) / ldexp(1.0, ADC_BITS), k = round((v - lo) / q);
    return lo + q * fmin(fmax(k, 0.0), ldexp(1.0, ADC_BITS) - 1);
}

/* The filter against |H|^2 = 1/(1 + (f/fc)^12): steady-state amplitude of a
 * unit sine after 2 s at fs = SIM_RATE. The bilinear map compresses the
 * frequency axis (f' = fs/pi atan(pi f/fs) in the analogue's terms), which
 * at 80 Hz lowers |H| by 1.5 %: 3 % allowed there, 0.5 % below fc. */
static void check_filter(void)
{
    const double f[3] = {20.0, AA_FC, 2 * AA_FC}, tol[3] = {0.005, 0.005, 0.03};
    size_t n = (size_t)(3 * SIM_RATE);
    double *x = malloc(n * sizeof *x);
    for (int k = 0; k < 3 && x; k++) {
        for (size_t i = 0; i < n; i++)
            x[i] = sin(2 * M_PI * f[k] * (double)i / SIM_RATE);
        butterworth(x, n, SIM_RATE);
        double amp = 0;
        for (size_t i = (size_t)(2 * SIM_RATE); i < n; i++)
            amp = fmax(amp, fabs(x[i]));
        double want = 1 / sqrt(1 + pow(f[k] / AA_FC, 2 * AA_ORDER));
        SR_CHECK(fabs(amp / want - 1) <= tol[k], "chain filter at %.0f Hz: |H| %.4f, Butterworth %.4f",
                 f[k], amp, want);
    }
    free(x);
}

static double event_time(const sr_run *r, const char *name)
{
    for (size_t e = 0; e < r->nevents; e++)
        if (strcmp(r->events[e].name, name) == 0)
            return r->events[e].t;
    return NAN;
}

/* Distance travelled (Xg - Xg(0)) of run r at time t, held at the ends. */
static double distance_at(const sr_run *r, double t)
{
    const sr_channel *x = sr_run_find(r, "Xg");
    int64_t j = (int64_t)llround((t - x->t0) * x->rate);
    j = j < 0 ? 0 : j >= x->n ? x->n - 1 : j;
    return x->data[j] - x->data[0];
}

/* rms (or mean) of s over the samples whose distance on run `pos` lies in
 * [d0, d1]; skip, when given, leaves out the samples it marks. */
static double window_stat(const series *s, const sr_run *pos, double d0, double d1, bool rms,
                          const bool *skip)
{
    double sum = 0;
    size_t n = 0;
    for (size_t i = 0; i < s->n; i++) {
        double d = distance_at(pos, s->t0 + (double)i / s->rate);
        if (d < d0 || d > d1 || (skip && skip[i]))
            continue;
        sum += rms ? s->v[i] * s->v[i] : s->v[i];
        n++;
    }
    return n ? (rms ? sqrt(sum / (double)n) : sum / (double)n) : NAN;
}

/* Standard deviation of s before time t1 (the pre-launch rest). */
static double rest_sigma(const series *s, double t1)
{
    double a = 0, b = 0;
    size_t n = 0;
    for (size_t i = 0; i < s->n && s->t0 + (double)i / s->rate < t1; i++, n++) {
        a += s->v[i];
        b += s->v[i] * s->v[i];
    }
    return n > 1 ? sqrt(fmax(b / (double)n - (a / (double)n) * (a / (double)n), 0.0)) : NAN;
}

/* The recorded channel `name` of the field file, and its declared range. */
static bool field_series(const sr_run *F, const char *name, series *s, double *lo, double *hi)
{
    const sr_channel *c = sr_run_find(F, name);
    const cJSON *r = c && c->qa ? cJSON_GetObjectItemCaseSensitive(c->qa, "range") : NULL;
    if (!c || cJSON_GetArraySize(r) != 2)
        return false;
    *s = (series){c->data, (size_t)c->n, c->t0, c->rate};
    *lo = cJSON_GetArrayItem(r, 0)->valuedouble;
    *hi = cJSON_GetArrayItem(r, 1)->valuedouble;
    return true;
}

/* The chain for one simulated channel: times scale (to the file's units),
 * the anti-alias filter when `filtered`, sampled at `rate` (every
 * SIM_RATE/rate-th sample), 12 bits over [lo, hi]. */
static series chain(const sr_run *S, const char *name, double scale, bool filtered, double rate,
                    double lo, double hi)
{
    const sr_channel *c = sr_run_find(S, name);
    series out = {0};
    double *a = c ? malloc((size_t)c->n * sizeof *a) : NULL;
    if (!a)
        return out;
    for (int64_t i = 0; i < c->n; i++)
        a[i] = scale * c->data[i];
    if (filtered)
        butterworth(a, (size_t)c->n, c->rate);
    size_t step = (size_t)llround(c->rate / rate);
    out.n = ((size_t)c->n + step - 1) / step;
    out.v = malloc(out.n * sizeof *out.v);
    out.t0 = c->t0;
    out.rate = rate;
    for (size_t k = 0; out.v && k < out.n; k++)
        out.v[k] = adc(a[k * step], lo, hi);
    free(a);
    return out;
}

/* The truth vehicle replaying the field file's TORQUE channel from rest at
 * the first limit, as the truth pass started, at SIM_RATE. */
static sr_status replay(const sr_profile *ground, const sr_run *F, sr_run *out, sr_error *err)
{
    const sr_channel *tb = sr_run_find(F, "TORQUE");
    if (!tb)
        return sr_error_set(err, SR_E_NOTFOUND, F->id, -1, -1, "no TORQUE channel");
    double *t = malloc((size_t)tb->n * sizeof *t);
    for (int64_t i = 0; t && i < tb->n; i++)
        t[i] = sr_channel_time(tb, i);
    sr_vehicle *v = NULL;
    sr_status st = t ? sr_vehicle_load_default(&v, err) : SR_E_NOMEM;
    for (size_t i = 0; i < SR_TESTDAY_TRUTH_N && st == SR_OK; i++)
        st = sr_vehicle_set(v, SR_TESTDAY_TRUTH[i].path, SR_TESTDAY_TRUTH[i].value, err);
    sr_sim *s = NULL;
    if (st == SR_OK) {
        sr_sim_config c;
        sr_sim_config_init(&c);
        c.ground.profile = ground;
        c.drive.mode = SR_DRIVE_TORQUE_TABLE;
        c.drive.table_t = t;
        c.drive.table_tau = tb->data;
        c.drive.table_n = (size_t)tb->n;
        c.v0 = 0;
        c.x_start = 0; /* as the truth pass: the ski pivot on the first limit */
        c.duration = t[tb->n - 1];
        c.rate = SIM_RATE;
        st = sr_sim_new(v, &c, &s, err);
        if (st == SR_OK)
            st = sr_sim_run(s, NULL, out, NULL, err);
    }
    sr_sim_free(s);
    sr_vehicle_free(v);
    free(t);
    return st;
}

/* The pass's field file, written by the test day's logger and read back. */
static sr_status record(const sr_run *T, const char *id, uint64_t seed, sr_run **F, sr_error *err)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s.sie", sr_test_tmpdir(), id);
    double i0, i1;
    sr_status st = sr_testday_log_vehicle(T, path, "2004-02-10T10:00:00-05:00",
                                          event_time(T, "launch"), event_time(T, "brake_on"), seed,
                                          false, &i0, &i1, err);
    if (st == SR_OK)
        st = sr_sie_read_to_run(path, -1, NULL, F, err);
    remove(path);
    return st;
}

enum { NM = 6, MAXC = 12 };
/* The compared quantities: field file channel, simulated channel and its
 * factor to the file's units, rate, filtered, rms (else mean). */
static const struct quantity {
    const char *file, *sim;
    double scale, rate;
    bool filtered, rms;
} Q[NM - 1] = {
    {"AZL", "Azl", 1.0, FAST_RATE, true, true},
    {"PITCH", "phi_pc", 180.0 / M_PI, FAST_RATE, true, true},
    {"SEAT", "Azs", 1.0, FAST_RATE, false, true},
    {"DCS1", "Dcs", 1000.0, SLOW_RATE, false, false},
    {"DLL", "Dll", 1000.0, SLOW_RATE, false, false},
};

/* One pass compared: dev[m] = sim/field - 1 of the six quantities, with
 * the residuals' explanation printed. */
static bool compare_pass(const char *id, const sr_run *T, const sr_run *F, const sr_run *S,
                         double dev[NM])
{
    double t_launch = event_time(T, "launch");
    double d0 = distance_at(T, t_launch + 1.0), d1 = distance_at(T, event_time(T, "brake_on"));
    const sr_channel *xt = sr_run_find(T, "Xg"), *xs = sr_run_find(S, "Xg");
    double endT = xt->data[xt->n - 1] - xt->data[0], endS = xs->data[xs->n - 1] - xs->data[0];
    dev[0] = endS / endT - 1;
    printf("  %s window %.1f-%.1f m: end %.2f / %.2f m (%+.2f %%)\n", id, d0, d1, endS, endT,
           100 * dev[0]);
    bool ok = true;
    for (size_t k = 0; k < NM - 1; k++) {
        const struct quantity *q = &Q[k];
        series f, c;
        double lo, hi;
        if (!field_series(F, q->file, &f, &lo, &hi)) {
            SR_CHECK(false, "%s: %s with its declared range in the field file", id, q->file);
            ok = false;
            continue;
        }
        c = chain(S, q->sim, q->scale, q->filtered, q->rate, lo, hi);
        double a = window_stat(&c, S, d0, d1, q->rms, NULL), b = window_stat(&f, T, d0, d1, q->rms, NULL);
        dev[k + 1] = a / b - 1;
        printf("      %s %-6s sim %.4g field %.4g %s: %+.2f %%", q->rms ? "rms " : "mean", q->sim, a,
               b, strcmp(q->file, q->sim) ? q->file : "", 100 * dev[k + 1]);
        if (q->filtered) { /* the sensors' noise, from the rest */
            double sg = rest_sigma(&f, t_launch - 0.1);
            printf("; rest sigma %.3g, noise predicts %+.2f %%", sg,
                   100 * (1 / sqrt(1 + sg * sg / (a * a)) - 1));
        } else if (q->rms) { /* the pad's flaps: samples far off the simulation */
            bool *skip = calloc(f.n, sizeof *skip);
            size_t flaps = 0;
            for (size_t i = 0; skip && i < f.n && i < c.n; i++)
                flaps += skip[i] = fabs(f.v[i] - c.v[i]) > SPIKE_MPS2;
            double bf = skip ? window_stat(&f, T, d0, d1, true, skip) : NAN;
            printf("; %zu flap samples (> %.0f m/s^2 off), without them %+.2f %%", flaps,
                   SPIKE_MPS2, 100 * (a / bf - 1));
            free(skip);
        }
        printf("\n");
        free(c.v);
    }
    return ok;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    sr_test_begin("null_truth");
    check_filter();
    static const double factor[3] = {1.0, 0.97, 1.03};
    double dev[NM][MAXC];
    size_t nc = 0;
    for (size_t g = 0; g < SR_TESTDAY_NSEGMENTS; g++) {
        const sr_testday_segment *seg = &SR_TESTDAY_SEGMENTS[g];
        sr_profile ground;
        sr_error e;
        sr_error_clear(&e);
        if (sr_testday_ground(seg, &ground, &e) != SR_OK) {
            SR_CHECK(false, "ground of %s (%s)", seg->id, e.what);
            continue;
        }
        for (int p = 0; p < 3 && nc < MAXC; p++) {
            char id[32];
            snprintf(id, sizeof id, "C%zuP%d", g + 1, p + 1);
            sr_run *T = NULL, *F = NULL, *S = sr_run_new("replay");
            sr_status st = sr_testday_truth_run(seg, &ground, factor[p], id, &T, &e);
            if (st == SR_OK)
                st = record(T, id, DAY_SEED + 1000 * g + 10 * (size_t)p, &F, &e);
            if (st == SR_OK)
                st = replay(&ground, F, S, &e);
            SR_CHECK(st == SR_OK, "%s: truth pass, its recording and the replay (%s)", id, e.what);
            double d[NM];
            if (st == SR_OK && compare_pass(id, T, F, S, d)) {
                for (size_t m = 0; m < NM; m++)
                    dev[m][nc] = d[m];
                nc++;
            }
            sr_run_free(T);
            sr_run_free(F);
            sr_run_free(S);
        }
        sr_profile_free(&ground);
    }
    SR_CHECK(nc == 12, "12 passes replayed (%zu)", nc);
    static const char *const what[NM] = {"end distance", "rms Azl", "rms phi_pc", "rms Azs",
                                         "mean Dcs", "mean Dll"};
    static const double tol[NM] = {0.01, 0.05, 0.05, 0.05, 0.05, 0.05};
    for (size_t m = 0; m < NM && nc; m++) {
        double a[MAXC];
        for (size_t i = 0; i < nc; i++)
            a[i] = fabs(dev[m][i]);
        qsort(a, nc, sizeof *a, cmp_d);
        SR_CHECK(a[nc - 1] <= tol[m], "%s: |sim/field - 1| median %.2f %%, worst %.2f %% <= %.0f %%",
                 what[m], 100 * a[nc / 2], 100 * a[nc - 1], 100 * tol[m]);
    }
    return sr_test_end();
}
