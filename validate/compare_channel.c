/* compare_channel.c — one channel over every series (compare.h): the
 * statistics of Tables 4.3/4.4 on each series' window samples, central
 * tendency and ISO/TS 18571 on the common grid, the velocity histograms of
 * the suspension (§4.3.2) and the PSD comparison of the frame channels. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare_internal.h"
#include "snowride/iso18571.h"
#include "snowride/numerics.h"
#include "snowride/vstats.h"

/* Frame responses compared in the frequency domain (§4.3.1, Fig. 4.2). */
static const char *const PSD_CHANNELS[] = {"Azl", "Axl", "phi_pc", "Azs", "Azb"};
/* Suspension deflections whose velocities are histogrammed (§4.3.2, Fig. 4.10). */
static const char *const SUSPENSION_CHANNELS[] = {"Dcs", "Dll", "Dlr", "Dp"};
/* Velocity histogram range: the 0.5 and 99.5 percentiles over every series,
 * so a few spikes from differentiating a stepped signal do not flatten it. */
#define HIST_LO_PERCENTILE 0.5
#define HIST_HI_PERCENTILE 99.5
/* Dispersion span of a velocity distribution: P1 to P99. */
#define SPAN_LO_PERCENTILE 1.0
#define SPAN_HI_PERCENTILE 99.0

static bool in_list(const char *name, const char *const *list, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(name, list[i]) == 0)
            return true;
    return false;
}
#define IN(name, arr) in_list((name), (arr), sizeof(arr) / sizeof *(arr))

/* Name, unit, which metrics apply to this channel, every cell NaN. */
static void channel_init(sr_cmp_channel *c, const char *name, const sr_channel *field, bool susp,
                         bool psd)
{
    snprintf(c->name, sizeof c->name, "%s", name);
    snprintf(c->unit, sizeof c->unit, "%s", field->unit);
    for (int m = SR_CM_MEAN; m <= SR_CM_OSC_AMP; m++)
        c->applies[m] = true;
    c->applies[SR_CM_INIT_SLOPE] = strcmp(name, "Vxl") == 0;
    c->applies[SR_CM_CONTACT] = strcmp(name, "Dp") == 0;
    c->applies[SR_CM_VEL_SPAN] = c->applies[SR_CM_VEL_SHIFT] = c->applies[SR_CM_VEL_MODE] = susp;
    c->applies[SR_CM_PSD_PEAK] = c->applies[SR_CM_PSD_SHIFT] = c->applies[SR_CM_PSD_BAND] = psd;
    for (int m = SR_CM_ISO_CORRIDOR; m <= SR_CM_ISO_OVERALL; m++)
        c->applies[m] = true;
    for (int m = 0; m < SR_CM_COUNT; m++)
        for (size_t s = 0; s < SR_CMP_MAX_SERIES; s++) {
            c->cell[m][s].v = NAN;
            c->cell[m][s].note[0] = '\0';
        }
}

/* Whether series s has this channel, in the Field's unit, with at least two
 * finite samples in its window [*i0, *i0 + *n); if not, the series is flagged
 * with the reason and left out of every metric. */
static bool series_usable(const sr_cmp *cmp, sr_cmp_channel *c, const char *name,
                          const sr_run *run, size_t s, const sr_channel *ch,
                          const sr_channel *field, size_t *i0, size_t *n)
{
    char note[512];
    if (!ch || !ch->data) {
        snprintf(note, sizeof note, "%s missing in %s (run '%s')", name, cmp->label[s], run->id);
        sr_cmp_flag_series(c, s, note);
        return false;
    }
    if (strcmp(ch->unit, field->unit) != 0) {
        snprintf(note, sizeof note, "unit mismatch: '%s' in %s vs '%s' in %s", ch->unit,
                 cmp->label[s], field->unit, cmp->label[0]);
        sr_cmp_flag_series(c, s, note);
        return false;
    }
    size_t i1, bad;
    sr_channel_index_range(ch, cmp->t_lo[s], cmp->t_hi[s], i0, &i1);
    *n = i1 - *i0;
    if (*n < 2) {
        snprintf(note, sizeof note, "%zu samples of %s in the window in %s", *n, name,
                 cmp->label[s]);
        sr_cmp_flag_series(c, s, note);
        return false;
    }
    if (!sr_all_finite(ch->data + *i0, *n, &bad)) {
        snprintf(note, sizeof note, "NaN/Inf in %s at t = %.3f s", cmp->label[s],
                 sr_channel_time(ch, (int64_t)(*i0 + bad)));
        sr_cmp_flag_series(c, s, note);
        return false;
    }
    return true;
}

/* Tables 4.3/4.4 statistics of the window samples of series s. */
static void series_stats(sr_cmp_channel *c, size_t s, const double *x, size_t n, const char *name,
                         sr_error *e)
{
    sr_vstats vs;
    if (sr_vstats_compute(x, n, name, &vs, e) != SR_OK)
        return;
    sr_cmp_set(&c->cell[SR_CM_MEAN][s], vs.mean);
    sr_cmp_set(&c->cell[SR_CM_STD][s], vs.std);
    sr_cmp_set(&c->cell[SR_CM_RMS][s], vs.rms);
    sr_cmp_set(&c->cell[SR_CM_PEAK99][s], vs.peak99);
    if (isfinite(vs.crest))
        sr_cmp_set(&c->cell[SR_CM_CREST][s], vs.crest);
    else
        sr_cmp_flag(&c->cell[SR_CM_CREST][s], "rms is 0: no crest factor");
    sr_cmp_set(&c->cell[SR_CM_PEAK99_MEAN][s], vs.peak99_mean);
}

/* the common grid and the central tendency on it */
static void series_trend(const sr_cmp *cmp, sr_cmp_channel *c, size_t s, const sr_channel *ch,
                         const sr_cmp_series_ctx *sc, const sr_cmp_opts *o, const char *name,
                         sr_error *e)
{
    size_t bad;
    sr_align_resample(ch, sc->have_track ? &sc->tr : NULL, cmp->grid, cmp->ngrid, c->grid[s]);
    if (!sr_all_finite(c->grid[s], cmp->ngrid, &bad)) {
        char note[512];
        snprintf(note, sizeof note, "%s ends before the window in %s (at %.2f %s)", name,
                 cmp->label[s], cmp->grid[bad], cmp->align == SR_ALIGN_DISTANCE ? "m" : "s");
        for (int m = SR_CM_CT_MEAN; m <= SR_CM_OSC_AMP; m++)
            sr_cmp_flag(&c->cell[m][s], "%s", note);
        return;
    }
    double step = cmp->ngrid > 1 ? cmp->grid[1] - cmp->grid[0] : 1;
    double tw =
        o->trend_window > 0 ? o->trend_window : (cmp->align == SR_ALIGN_DISTANCE ? 2.0 : 0.25);
    sr_vtrend vt;
    if (sr_vtrend_compute(cmp->grid, c->grid[s], cmp->ngrid, (size_t)lround(tw / step), name, &vt,
                          NULL, e) == SR_OK) {
        sr_cmp_set(&c->cell[SR_CM_CT_MEAN][s], vt.ct_mean);
        sr_cmp_set(&c->cell[SR_CM_CT_SLOPE][s], vt.ct_slope);
        sr_cmp_set(&c->cell[SR_CM_OSC_AMP][s], vt.osc_amp);
    } else {
        for (int m = SR_CM_CT_MEAN; m <= SR_CM_OSC_AMP; m++)
            sr_cmp_flag(&c->cell[m][s], "%s", e->what);
    }
}

/* suspension velocity by central differences over the whole record (§4.3.2:
 * "numerical differentiation of the displacement signals"), then cut to the
 * window [i0, i0 + n); NULL when out of memory */
static double *window_velocity(const sr_channel *ch, size_t i0, size_t n)
{
    double *v = malloc((size_t)ch->n * sizeof *v);
    if (!v)
        return NULL;
    sr_gradient(ch->data, (size_t)ch->n, 1.0 / ch->rate, v);
    memmove(v, v + i0, n * sizeof *v);
    return v;
}

/* velocity histograms on shared edges, normalised to fractions, and the
 * span, shift against the Field and mode of each distribution */
static sr_status velocity_histograms(size_t ns, sr_cmp_channel *c, double *const *vel,
                                     const size_t *nvel, const sr_cmp_opts *o)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t s = 0; s < ns; s++) {
        if (!vel[s])
            continue;
        double a = sr_percentile(vel[s], nvel[s], HIST_LO_PERCENTILE, NULL);
        double b = sr_percentile(vel[s], nvel[s], HIST_HI_PERCENTILE, NULL);
        lo = fmin(lo, a);
        hi = fmax(hi, b);
    }
    if (!(isfinite(lo) && isfinite(hi) && hi > lo)) {
        for (size_t s = 0; s < ns; s++)
            if (vel[s])
                for (int m = SR_CM_VEL_SPAN; m <= SR_CM_VEL_MODE; m++)
                    sr_cmp_flag(&c->cell[m][s], "velocity is constant: no histogram");
        return SR_OK;
    }
    c->hist_bins = o->hist_bins;
    c->hist_edges = malloc((c->hist_bins + 1) * sizeof(double));
    if (!c->hist_edges)
        return SR_E_NOMEM;
    double field_mean = vel[0] ? sr_mean(vel[0], nvel[0]) : NAN;
    for (size_t s = 0; s < ns; s++) {
        if (!vel[s])
            continue;
        c->hist[s] = malloc(c->hist_bins * sizeof(double));
        if (!c->hist[s])
            return SR_E_NOMEM;
        sr_vstats_histogram(vel[s], nvel[s], lo, hi, c->hist_bins, c->hist_edges, c->hist[s]);
        for (size_t b = 0; b < c->hist_bins; b++)
            c->hist[s][b] /= (double)nvel[s];
        sr_cmp_set(&c->cell[SR_CM_VEL_SPAN][s],
                   sr_percentile(vel[s], nvel[s], SPAN_HI_PERCENTILE, NULL) -
                       sr_percentile(vel[s], nvel[s], SPAN_LO_PERCENTILE, NULL));
        if (isfinite(field_mean))
            sr_cmp_set(&c->cell[SR_CM_VEL_SHIFT][s], sr_mean(vel[s], nvel[s]) - field_mean);
        else
            sr_cmp_flag(&c->cell[SR_CM_VEL_SHIFT][s], "no Field velocities");
        sr_cmp_set(&c->cell[SR_CM_VEL_MODE][s],
                   sr_vstats_histogram_mode(c->hist_edges, c->hist[s], c->hist_bins));
    }
    return SR_OK;
}

/* PSD peak shift and band-energy ratio against the Field's dominant peak */
static void psd_against_field(size_t ns, sr_cmp_channel *c, const bool *usable)
{
    double f0 = c->cell[SR_CM_PSD_PEAK][0].v;
    double e0 = NAN;
    /* band: one octave centred on the Field's dominant peak */
    double blo = f0 / sqrt(2.0), bhi = f0 * sqrt(2.0);
    if (isfinite(f0) && c->psd[0])
        e0 = sr_cmp_band_energy(c->psd_f[0], c->psd[0], c->psd_n[0], blo, bhi);
    for (size_t s = 0; s < ns; s++) {
        if (!usable[s])
            continue;
        sr_cmp_cell *pk = &c->cell[SR_CM_PSD_PEAK][s];
        if (!isfinite(f0)) {
            sr_cmp_flag(&c->cell[SR_CM_PSD_SHIFT][s], "Field has no dominant peak");
            sr_cmp_flag(&c->cell[SR_CM_PSD_BAND][s], "Field has no dominant peak");
            continue;
        }
        if (isfinite(pk->v))
            sr_cmp_set(&c->cell[SR_CM_PSD_SHIFT][s], pk->v - f0);
        else
            sr_cmp_flag(&c->cell[SR_CM_PSD_SHIFT][s], "%s", pk->note);
        if (c->psd[s] && e0 > 0)
            sr_cmp_set(&c->cell[SR_CM_PSD_BAND][s],
                       sr_cmp_band_energy(c->psd_f[s], c->psd[s], c->psd_n[s], blo, bhi) / e0);
        else
            sr_cmp_flag(&c->cell[SR_CM_PSD_BAND][s], "%s",
                        c->psd[s] ? "Field band energy is 0" : pk->note);
    }
}

/* ISO/TS 18571 of series s against the Field on the common grid, thinned
 * by stride to niso points (T, C: scratch of niso each) */
static void iso_rate_series(const sr_cmp *cmp, sr_cmp_channel *c, size_t s, size_t stride,
                            size_t niso, double *T, double *C)
{
    for (size_t k = 0; k < niso; k++) {
        T[k] = c->grid[0][k * stride];
        C[k] = c->grid[s][k * stride];
    }
    sr_iso18571 r;
    sr_error e;
    sr_error_clear(&e);
    double step = cmp->ngrid > 1 ? (cmp->grid[1] - cmp->grid[0]) * (double)stride : 1;
    if (sr_iso18571_rate(T, C, niso, step, &r, &e) == SR_OK) {
        sr_cmp_set(&c->cell[SR_CM_ISO_CORRIDOR][s], r.corridor);
        sr_cmp_set(&c->cell[SR_CM_ISO_PHASE][s], r.phase);
        sr_cmp_set(&c->cell[SR_CM_ISO_MAGNITUDE][s], r.magnitude);
        sr_cmp_set(&c->cell[SR_CM_ISO_SLOPE][s], r.slope);
        sr_cmp_set(&c->cell[SR_CM_ISO_OVERALL][s], r.overall);
    } else {
        for (int m = SR_CM_ISO_CORRIDOR; m <= SR_CM_ISO_OVERALL; m++)
            sr_cmp_flag(&c->cell[m][s], "%s", e.what);
    }
}

/* ISO/TS 18571 of each simulation against the Field on the common grid */
static sr_status iso_against_field(const sr_cmp *cmp, sr_cmp_channel *c, const bool *usable,
                                   const sr_cmp_opts *o)
{
    size_t ns = cmp->nseries, bad;
    bool field_ok = usable[0] && sr_all_finite(c->grid[0], cmp->ngrid, &bad);
    for (int m = SR_CM_ISO_CORRIDOR; m <= SR_CM_ISO_OVERALL; m++)
        if (field_ok)
            sr_cmp_set(&c->cell[m][0], 1.0); /* a curve against itself scores 1 (tested) */
        else if (!c->cell[m][0].note[0])
            sr_cmp_flag(&c->cell[m][0], "Field does not cover the window");
    size_t stride = 1;
    while (cmp->ngrid / stride > o->iso_max_points)
        stride++;
    size_t niso = (cmp->ngrid + stride - 1) / stride;
    double *T = malloc(niso * sizeof *T), *C = malloc(niso * sizeof *C);
    if (!T || !C) {
        free(T);
        free(C);
        return SR_E_NOMEM;
    }
    for (size_t s = 1; s < ns; s++) {
        if (!usable[s])
            continue;
        if (!field_ok) {
            for (int m = SR_CM_ISO_CORRIDOR; m <= SR_CM_ISO_OVERALL; m++)
                sr_cmp_flag(&c->cell[m][s], "Field does not cover the window");
            continue;
        }
        if (!sr_all_finite(c->grid[s], cmp->ngrid, &bad)) {
            for (int m = SR_CM_ISO_CORRIDOR; m <= SR_CM_ISO_OVERALL; m++)
                sr_cmp_flag(&c->cell[m][s], "%s does not cover the window", cmp->label[s]);
            continue;
        }
        iso_rate_series(cmp, c, s, stride, niso, T, C);
    }
    free(T);
    free(C);
    return SR_OK;
}

sr_status sr_cmp_channel_compare(sr_cmp *cmp, const char *name, const sr_run *const *runs,
                                 sr_cmp_series_ctx *sc, const sr_cmp_opts *o, sr_cmp_channel *c)
{
    size_t ns = cmp->nseries;
    const sr_channel *field = sr_run_find(runs[0], name);
    bool susp = IN(name, SUSPENSION_CHANNELS);
    bool psd = IN(name, PSD_CHANNELS);
    channel_init(c, name, field, susp, psd);

    double *vel[SR_CMP_MAX_SERIES] = {0};
    size_t nvel[SR_CMP_MAX_SERIES] = {0};
    bool usable[SR_CMP_MAX_SERIES] = {0};
    sr_status st = SR_OK;

    for (size_t s = 0; s < ns; s++) {
        const sr_channel *ch = sr_run_find(runs[s], name);
        c->grid[s] = malloc(cmp->ngrid * sizeof(double));
        if (!c->grid[s]) {
            st = SR_E_NOMEM;
            goto done;
        }
        for (size_t k = 0; k < cmp->ngrid; k++)
            c->grid[s][k] = NAN;
        size_t i0 = 0, n = 0;
        if (!series_usable(cmp, c, name, runs[s], s, ch, field, &i0, &n))
            continue;
        usable[s] = true;
        const double *x = ch->data + i0;
        /* one error record for both: a failed trend reports what it set */
        sr_error e;
        sr_error_clear(&e);
        series_stats(c, s, x, n, name, &e);
        series_trend(cmp, c, s, ch, &sc[s], o, name, &e);

        if (c->applies[SR_CM_INIT_SLOPE])
            sr_cmp_initial_slope(ch, c->cell[SR_CM_MEAN][s].v, &c->cell[SR_CM_INIT_SLOPE][s]);
        if (c->applies[SR_CM_CONTACT]) {
            size_t on = 0;
            for (size_t k = 0; k < n; k++)
                on += x[k] <= o->dp_stop_tol;
            sr_cmp_set(&c->cell[SR_CM_CONTACT][s], (double)on / (double)n);
        }
        if (susp) {
            vel[s] = window_velocity(ch, i0, n);
            if (!vel[s]) {
                st = SR_E_NOMEM;
                goto done;
            }
            nvel[s] = n;
        }
        if (psd)
            sr_cmp_series_psd(c, s, x, n, ch->rate, o, cmp->label[s]);
    }

    if (susp && (st = velocity_histograms(ns, c, vel, nvel, o)) != SR_OK)
        goto done;
    if (psd)
        psd_against_field(ns, c, usable);
    st = iso_against_field(cmp, c, usable, o);

done:
    for (size_t s = 0; s < ns; s++)
        free(vel[s]);
    return st;
}
