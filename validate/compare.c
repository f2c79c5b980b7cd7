/* compare.c — a measured run against simulated runs, channel by channel
 * (compare.h; the metrics of §4.3.1-4.3.2, docs/validate.md).
 *
 * Statistics, histograms and PSDs use each series' own samples inside the
 * window (the window being the same stretch of trail in every series);
 * central tendency, the ISO/TS 18571 rating and the overlays use the common
 * grid, where every series is resampled on the same abscissa. */
#include "compare_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/numerics.h"

static const char *const DEFAULT_DISTANCE[] = {"Azl", "Axl", "phi_pc", "Azs", "Azb",
                                               "Vxl", "Vzl", "Zg",  "phi_c", "phi_pb",
                                               "tau_b", "Dcs", "Dll", "Dlr", "Dp"};
static const char *const DEFAULT_TIME[] = {"Azl", "Axl", "phi_pc", "Azs", "Azb", "Vxl",
                                           "Vzl", "Xg",  "Zg",  "phi_c", "phi_pb", "tau_b",
                                           "Dcs", "Dll", "Dlr", "Dp"};

size_t sr_cmp_default_channels(sr_align_mode align, const char *const **names)
{
    if (align == SR_ALIGN_TIME) {
        *names = DEFAULT_TIME;
        return sizeof DEFAULT_TIME / sizeof *DEFAULT_TIME;
    }
    *names = DEFAULT_DISTANCE;
    return sizeof DEFAULT_DISTANCE / sizeof *DEFAULT_DISTANCE;
}

void sr_cmp_opts_default(sr_cmp_opts *o)
{
    memset(o, 0, sizeof *o);
    o->align = SR_ALIGN_DISTANCE;
    o->dx = 0.05;
    o->dt = 0.002;
    sr_coast_opts_default(&o->coast);
    o->trend_window = 0; /* 0: 2 m by distance, 0.25 s by time */
    o->psd_fmin = 0.3;
    o->psd_fmax = 20.0;
    o->hist_bins = 41;
    o->dp_stop_tol = 0.001;
    o->iso_max_points = 2000;
    o->band_lo = 0.6; /* §4.3: the seed's ratios spread 0.59-1.6 */
    o->band_hi = 1.6;
    o->comparable_tol = 0.10;
}

void sr_cmp_free(sr_cmp *c)
{
    if (!c)
        return;
    for (size_t i = 0; i < c->nchannels; i++) {
        sr_cmp_channel *ch = &c->ch[i];
        for (size_t s = 0; s < SR_CMP_MAX_SERIES; s++) {
            free(ch->grid[s]);
            free(ch->psd_f[s]);
            free(ch->psd[s]);
            free(ch->hist[s]);
        }
        free(ch->hist_edges);
    }
    free(c->ch);
    free(c->grid);
    for (size_t s = 0; s < SR_CMP_MAX_SERIES; s++)
        free(c->tgrid[s]);
    free(c->skipped);
    free(c);
}

/* ---- the whole comparison ---- */

static sr_status add_skipped(sr_cmp *c, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static sr_status add_skipped(sr_cmp *c, const char *fmt, ...)
{
    char (*s)[SR_CMP_NOTE] = realloc(c->skipped, (c->nskipped + 1) * sizeof *s);
    if (!s)
        return SR_E_NOMEM;
    c->skipped = s;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s[c->nskipped], SR_CMP_NOTE, fmt, ap);
    va_end(ap);
    c->nskipped++;
    return SR_OK;
}

/* Time span covered by a run's channels. */
static void run_time_span(const sr_run *run, double *t0, double *t1)
{
    *t0 = INFINITY;
    *t1 = -INFINITY;
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *ch = &run->channels[i];
        if (ch->n < 1)
            continue;
        *t0 = fmin(*t0, ch->t0);
        *t1 = fmax(*t1, sr_channel_time(ch, ch->n - 1));
    }
}

/* Labels (given, or Field / SimN) and run ids of every series. */
static void label_series(sr_cmp *c, const sr_run *const *runs, const char *const *labels,
                         size_t nruns, sr_cmp_series_ctx *sc)
{
    for (size_t s = 0; s < nruns; s++) {
        if (labels && labels[s])
            snprintf(c->label[s], sizeof c->label[s], "%s", labels[s]);
        else if (s == 0)
            snprintf(c->label[s], sizeof c->label[s], "Field");
        else
            snprintf(c->label[s], sizeof c->label[s], "Sim%zu", s);
        snprintf(c->run_id[s], sizeof c->run_id[s], "%s", runs[s]->id);
        sc[s].run = runs[s];
    }
}

/* the abscissa of every series (its track, or time) and the span all of
 * them cover, [*cover_lo, *cover_hi] */
static sr_status series_abscissae(sr_cmp *c, const sr_run *const *runs, sr_cmp_series_ctx *sc,
                                  const sr_cmp_opts *o, const char *what, double *cover_lo,
                                  double *cover_hi, sr_error *err)
{
    *cover_lo = -INFINITY;
    *cover_hi = INFINITY;
    for (size_t s = 0; s < c->nseries; s++) {
        double a, b;
        if (o->align == SR_ALIGN_DISTANCE) {
            sr_status st = sr_track_from_run(runs[s], what, &sc[s].tr, err);
            if (st != SR_OK)
                return st;
            sc[s].have_track = true;
            snprintf(c->track_source[s], sizeof c->track_source[s], "%s", sc[s].tr.source);
            a = sr_track_x_start(&sc[s].tr);
            b = sr_track_x_end(&sc[s].tr);
        } else {
            run_time_span(runs[s], &a, &b);
            snprintf(c->track_source[s], sizeof c->track_source[s], "time");
        }
        *cover_lo = fmax(*cover_lo, a);
        *cover_hi = fmin(*cover_hi, b);
    }
    return SR_OK;
}

/* the window: given, or the measured run's coasting part */
static sr_status choose_window(sr_cmp *c, const sr_run *field, const sr_cmp_series_ctx *sc0,
                               const sr_cmp_opts *o, const char *what, sr_error *err)
{
    const char *unit = o->align == SR_ALIGN_DISTANCE ? "m" : "s";
    if (o->have_range) {
        c->lo = o->range_lo;
        c->hi = o->range_hi;
        snprintf(c->window_how, sizeof c->window_how, "given: %g-%g %s", c->lo, c->hi, unit);
        return SR_OK;
    }
    sr_coast w;
    sr_status st = sr_coast_find(field, what, &o->coast, &w, err);
    if (st != SR_OK)
        return st;
    if (o->align == SR_ALIGN_DISTANCE) {
        c->lo = sr_track_distance_at(&sc0->tr, w.t_start);
        c->hi = sr_track_distance_at(&sc0->tr, w.t_end);
    } else {
        c->lo = w.t_start;
        c->hi = w.t_end;
    }
    snprintf(c->window_how, sizeof c->window_how,
             "coasting part of %.32s: %.2f-%.2f s (%.230s)", c->label[0], w.t_start, w.t_end, w.how);
    return SR_OK;
}

/* Cut the window to where every series has data; it must still hold two
 * grid steps. The cut is noted in window_how. */
static sr_status clip_window(sr_cmp *c, const sr_cmp_series_ctx *sc, const sr_cmp_opts *o,
                             double cover_lo, double cover_hi, double step, const char *what,
                             sr_error *err)
{
    const char *unit = o->align == SR_ALIGN_DISTANCE ? "m" : "s";
    double req_lo = c->lo, req_hi = c->hi;
    c->lo = fmax(c->lo, cover_lo);
    c->hi = fmin(c->hi, cover_hi);
    if (!(step > 0))
        return sr_error_set(err, SR_E_INVALID, what, -1, -1, "grid step %g %s is not positive",
                            step, unit);
    if (!(c->hi - c->lo >= 2 * step)) {
        char who[256] = "";
        for (size_t s = 0; s < c->nseries; s++) {
            double a = o->align == SR_ALIGN_DISTANCE ? sr_track_x_start(&sc[s].tr) : NAN;
            double b = o->align == SR_ALIGN_DISTANCE ? sr_track_x_end(&sc[s].tr) : NAN;
            size_t len = strlen(who);
            snprintf(who + len, sizeof who - len, "%s%s %.2f-%.2f %s", s ? ", " : "", c->label[s],
                     a, b, unit);
        }
        return sr_error_set(err, SR_E_MISMATCH, what, -1, -1,
                            "no overlap: window %.2f-%.2f %s, series cover %s", req_lo, req_hi,
                            unit, who);
    }
    if (c->lo > req_lo || c->hi < req_hi) {
        size_t len = strlen(c->window_how);
        snprintf(c->window_how + len, sizeof c->window_how - len,
                 "; cut to %.2f-%.2f %s where every series has data", c->lo, c->hi, unit);
    }
    return SR_OK;
}

/* The common grid over the window and, per series, its time window and the
 * time at each grid point. */
static sr_status build_grids(sr_cmp *c, const sr_cmp_series_ctx *sc, const sr_cmp_opts *o,
                             double step, const char *what, sr_error *err)
{
    c->ngrid = (size_t)floor((c->hi - c->lo) / step + 1e-9) + 1;
    c->grid = malloc(c->ngrid * sizeof *c->grid);
    if (!c->grid)
        return sr_error_set(err, SR_E_NOMEM, what, -1, -1, "grid of %zu points", c->ngrid);
    for (size_t k = 0; k < c->ngrid; k++)
        c->grid[k] = c->lo + step * (double)k;
    for (size_t s = 0; s < c->nseries; s++) {
        if (o->align == SR_ALIGN_DISTANCE) {
            c->t_lo[s] = sr_track_time_at(&sc[s].tr, c->lo);
            c->t_hi[s] = sr_track_time_at(&sc[s].tr, c->hi);
        } else {
            c->t_lo[s] = c->lo;
            c->t_hi[s] = c->hi;
        }
        if (!(c->tgrid[s] = malloc(c->ngrid * sizeof(double))))
            return sr_error_set(err, SR_E_NOMEM, what, -1, -1, "time grid");
        for (size_t k = 0; k < c->ngrid; k++)
            c->tgrid[s][k] = o->align == SR_ALIGN_DISTANCE ? sr_track_time_at(&sc[s].tr, c->grid[k])
                                                           : c->grid[k];
    }
    return SR_OK;
}

/* channel by channel; those the measured run lacks are listed as skipped */
static sr_status compare_channels(sr_cmp *c, const sr_run *const *runs, sr_cmp_series_ctx *sc,
                                  const sr_cmp_opts *o, const char *what, sr_error *err)
{
    const char *const *names = o->channels;
    size_t nnames = o->nchannels;
    if (!names)
        nnames = sr_cmp_default_channels(o->align, &names);
    c->ch = calloc(nnames ? nnames : 1, sizeof *c->ch);
    if (!c->ch)
        return sr_error_set(err, SR_E_NOMEM, what, -1, -1, "channels");
    for (size_t i = 0; i < nnames; i++) {
        if (!sr_run_find(runs[0], names[i])) {
            if (add_skipped(c, "%s: not in the measured run '%s' (listed and skipped)", names[i],
                            runs[0]->id) != SR_OK)
                return sr_error_set(err, SR_E_NOMEM, what, -1, -1, "skipped list");
            continue;
        }
        sr_status st = sr_cmp_channel_compare(c, names[i], runs, sc, o, &c->ch[c->nchannels]);
        c->nchannels++;
        if (st != SR_OK)
            return sr_error_set(err, st, what, -1, -1, "channel %s: out of memory", names[i]);
    }
    return SR_OK;
}

sr_status sr_cmp_run(const sr_run *const *runs, const char *const *labels, size_t nruns,
                     const sr_cmp_opts *o, const char *what, sr_cmp **out, sr_error *err)
{
    *out = NULL;
    if (nruns < 2 || nruns > SR_CMP_MAX_SERIES)
        return sr_error_set(err, SR_E_INVALID, what, -1, -1,
                            "%zu series given: need the measured run and 1 to %d simulations",
                            nruns, SR_CMP_MAX_SERIES - 1);
    sr_cmp *c = calloc(1, sizeof *c);
    sr_cmp_series_ctx sc[SR_CMP_MAX_SERIES];
    memset(sc, 0, sizeof sc);
    if (!c)
        return sr_error_set(err, SR_E_NOMEM, what, -1, -1, "comparison");
    c->nseries = nruns;
    c->align = o->align;
    label_series(c, runs, labels, nruns, sc);

    double cover_lo, cover_hi;
    double step = o->align == SR_ALIGN_DISTANCE ? o->dx : o->dt;
    sr_status st = series_abscissae(c, runs, sc, o, what, &cover_lo, &cover_hi, err);
    if (st == SR_OK)
        st = choose_window(c, runs[0], &sc[0], o, what, err);
    if (st == SR_OK)
        st = clip_window(c, sc, o, cover_lo, cover_hi, step, what, err);
    if (st == SR_OK)
        st = build_grids(c, sc, o, step, what, err);
    if (st == SR_OK)
        st = compare_channels(c, runs, sc, o, what, err);
    for (size_t s = 0; s < nruns; s++)
        sr_track_free(&sc[s].tr);
    if (st != SR_OK) {
        sr_cmp_free(c);
        return st;
    }
    *out = c;
    return SR_OK;
}
