/* test_null_truth.c — the null test of the validation (issue 13): the
 * truth vehicle on the true ground, driven as the field run was, must
 * reproduce the field run. If it does not, no ratio of the validation can
 * be read as a model difference.
 *
 * For every segment S1-S4 and the first three passes (speed factors 1.0,
 * 0.97, 1.03, as snowride-testday rides them): the truth pass T
 * (sr_testday_truth_run) is replayed by the truth vehicle on the same true
 * ground from the same start, its drive torque taken as the logger records
 * it (Table 2.3 / fixtures/testday_logger.c, written anew here): every 5th
 * sample (100 Hz, not filtered), 1.5 N m rms noise, 12 bits over -300..150
 * N m. Compared over the validation window (from 1 s after the launch to
 * the brake, by distance travelled):
 *   end distance within 1 %; rms of Azl, phi_pc, Azs and the mean of Dcs,
 *   Dll within 5 %.
 * Residuals and why they stay small: the replayed torque differs from the
 * truth's by its 100 Hz sampling (the P controller's torque varies over
 * the bumps at up to a few Hz: linear interpolation at 100 Hz follows it)
 * and by the noise (zero mean: its effect on speed integrates to ~0.1 %);
 * the braking torque of T is the friction torque the brake applied, which
 * the replay applies as friction again (docs/sim/model.md §3). Accelerations
 * are compared raw on both sides: the sensor chain (anti-alias filter,
 * quantisation) is the same for a recording and for a simulation passed
 * through it, so the physics is what this tests. Median and worst printed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/sim.h"
#include "snowride/testday.h"
#include "testlib.h"

#define LOG_RATE_DIV 5       /* 500 Hz -> 100 Hz */
#define TORQUE_NOISE 1.5     /* N m rms (testday_logger.c) */
#define TORQUE_LO (-300.0)   /* Table 2.3 range */
#define TORQUE_HI 150.0

static double gauss(uint64_t *s)
{
    double u[2];
    for (int k = 0; k < 2; k++) {
        *s ^= *s << 13;
        *s ^= *s >> 7;
        *s ^= *s << 17;
        u[k] = ((double)(*s >> 11) + 0.5) / 9007199254740992.0;
    }
    return sqrt(-2 * log(u[0])) * cos(2 * M_PI * u[1]);
}

static double adc12(double v)
{
    double q = (TORQUE_HI - TORQUE_LO) / 4095.0;
    v = fmin(fmax(v, TORQUE_LO), TORQUE_HI);
    return TORQUE_LO + q * round((v - TORQUE_LO) / q);
}

static double event_time(const sr_run *r, const char *name)
{
    for (size_t e = 0; e < r->nevents; e++)
        if (strcmp(r->events[e].name, name) == 0)
            return r->events[e].t;
    return NAN;
}

/* rms or mean of channel name over the samples whose distance travelled
 * (Xg - Xg(0)) lies in [d0, d1]. */
static double window_stat(const sr_run *r, const char *name, double d0, double d1, bool rms)
{
    const sr_channel *x = sr_run_find(r, "Xg"), *c = sr_run_find(r, name);
    if (!x || !c)
        return NAN;
    double s = 0;
    size_t n = 0;
    for (int64_t i = 0; i < c->n; i++) {
        double t = sr_channel_time(c, i);
        int64_t j = (int64_t)llround((t - x->t0) * x->rate);
        if (j < 0 || j >= x->n)
            continue;
        double d = x->data[j] - x->data[0];
        if (d < d0 || d > d1)
            continue;
        s += rms ? c->data[i] * c->data[i] : c->data[i];
        n++;
    }
    return n ? (rms ? sqrt(s / (double)n) : s / (double)n) : NAN;
}

static double distance_at(const sr_run *r, double t)
{
    const sr_channel *x = sr_run_find(r, "Xg");
    int64_t j = (int64_t)llround((t - x->t0) * x->rate);
    if (j < 0)
        j = 0;
    if (j >= x->n)
        j = x->n - 1;
    return x->data[j] - x->data[0];
}

static sr_status replay(const sr_profile *ground, const sr_run *T, uint64_t seed, sr_run *out,
                        sr_error *err)
{
    const sr_channel *tb = sr_run_find(T, "tau_b");
    size_t n = (size_t)(tb->n + LOG_RATE_DIV - 1) / LOG_RATE_DIV;
    double *t = malloc(n * sizeof *t), *q = malloc(n * sizeof *q);
    uint64_t rng = seed * 0x9E3779B97F4A7C15ULL + 7;
    for (size_t k = 0; k < n; k++) {
        size_t i = k * LOG_RATE_DIV;
        t[k] = sr_channel_time(tb, (int64_t)i);
        q[k] = adc12(tb->data[i] + TORQUE_NOISE * gauss(&rng));
    }
    sr_vehicle *v = NULL;
    sr_status st = sr_vehicle_load_default(&v, err);
    for (size_t i = 0; i < SR_TESTDAY_TRUTH_N && st == SR_OK; i++)
        st = sr_vehicle_set(v, SR_TESTDAY_TRUTH[i].path, SR_TESTDAY_TRUTH[i].value, err);
    sr_sim *s = NULL;
    if (st == SR_OK) {
        sr_sim_config c;
        sr_sim_config_init(&c);
        c.ground.profile = ground;
        c.drive.mode = SR_DRIVE_TORQUE_TABLE;
        c.drive.table_t = t;
        c.drive.table_tau = q;
        c.drive.table_n = n;
        c.v0 = 0;
        c.x_start = 0; /* as the truth pass: the ski pivot on the first limit */
        c.duration = sr_channel_time(tb, tb->n - 1);
        c.rate = 500;
        st = sr_sim_new(v, &c, &s, err);
        if (st == SR_OK)
            st = sr_sim_run(s, NULL, out, NULL, err);
    }
    sr_sim_free(s);
    sr_vehicle_free(v);
    free(t);
    free(q);
    return st;
}

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(void)
{
    sr_test_begin("null_truth");
    static const double factor[3] = {1.0, 0.97, 1.03};
    static const char *const names[] = {"Azl", "phi_pc", "Azs", "Dcs", "Dll"};
    enum { NM = 6, MAXC = 12 };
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
            sr_run *T = NULL, *S = sr_run_new("replay");
            sr_status st = sr_testday_truth_run(seg, &ground, factor[p], id, &T, &e);
            if (st == SR_OK)
                st = replay(&ground, T, (uint64_t)(g * 10 + (size_t)p + 1), S, &e);
            SR_CHECK(st == SR_OK, "%s: truth pass and its replay (%s)", id, e.what);
            if (st == SR_OK) {
                double d0 = distance_at(T, event_time(T, "launch") + 1.0);
                double d1 = distance_at(T, event_time(T, "brake_on"));
                const sr_channel *xt = sr_run_find(T, "Xg"), *xs = sr_run_find(S, "Xg");
                double endT = xt->data[xt->n - 1] - xt->data[0];
                double endS = xs->data[xs->n - 1] - xs->data[0];
                dev[0][nc] = endS / endT - 1;
                printf("  %s window %.1f-%.1f m: end %.2f / %.2f m (%+.2f %%)", id, d0, d1, endS,
                       endT, 100 * dev[0][nc]);
                for (size_t k = 0; k < 5; k++) {
                    bool rms = k < 3;
                    double a = window_stat(S, names[k], d0, d1, rms);
                    double b = window_stat(T, names[k], d0, d1, rms);
                    dev[k + 1][nc] = a / b - 1;
                    printf(", %s %s %+.2f %%", rms ? "rms" : "mean", names[k], 100 * dev[k + 1][nc]);
                }
                printf("\n");
                nc++;
            }
            sr_run_free(T);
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
