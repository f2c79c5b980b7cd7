/* comparable.c — speed and distance-range comparability of a comparison
 * (comparable.h, issue 13). */
#include "snowride/comparable.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/align.h"
#include "snowride/json.h"

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of Vxl between t_lo and t_hi; NaN without samples. */
static double median_speed(const sr_run *r, double t_lo, double t_hi)
{
    const sr_channel *v = sr_run_find(r, "Vxl");
    if (!v || !v->data || v->n < 1)
        return NAN;
    double *buf = malloc((size_t)v->n * sizeof *buf);
    if (!buf)
        return NAN;
    size_t k = 0;
    for (int64_t i = 0; i < v->n; i++) {
        double t = sr_channel_time(v, i);
        if (t >= t_lo && t <= t_hi && isfinite(v->data[i]))
            buf[k++] = v->data[i];
    }
    double med = NAN;
    if (k) {
        qsort(buf, k, sizeof *buf, cmp_double);
        med = k % 2 ? buf[k / 2] : 0.5 * (buf[k / 2 - 1] + buf[k / 2]);
    }
    free(buf);
    return med;
}

/* Distance between the first and last "flag" event (the segment's limits,
 * §2.4.2), lo and hi on the track; false without two flags. */
static bool flag_range(const sr_run *r, const sr_track *tr, double *lo, double *hi)
{
    double t0 = NAN, t1 = NAN;
    for (size_t e = 0; e < r->nevents; e++)
        if (strcmp(r->events[e].name, "flag") == 0) {
            if (isnan(t0))
                t0 = r->events[e].t;
            t1 = r->events[e].t;
        }
    if (!(t1 > t0))
        return false;
    *lo = sr_track_distance_at(tr, t0);
    *hi = sr_track_distance_at(tr, t1);
    return *hi > *lo;
}

static bool is_recording(const sr_run *r)
{
    return r->extra && !cJSON_GetObjectItemCaseSensitive(r->extra, "sim") &&
           cJSON_GetObjectItemCaseSensitive(r->extra, "ingest");
}

static void warn(sr_comparable *k, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void warn(sr_comparable *k, const char *fmt, ...)
{
    if (k->nwarn >= SR_COMPARABLE_MAX_WARN)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(k->warn[k->nwarn++], sizeof k->warn[0], fmt, ap);
    va_end(ap);
}

/* The checks of one simulated series s (its track tr_s, the field's tr0). */
static sr_status check_series(const sr_run *const *runs, size_t s, const sr_track *tr0,
                              const sr_track *trs, sr_comparable *k, const char *what,
                              sr_error *err)
{
    const sr_run *sim = runs[s];
    k->recording[s] = is_recording(sim);
    double a, b;
    if (k->recording[s] && k->field_flags && flag_range(sim, trs, &a, &b)) {
        double lf = k->field_hi - k->field_lo, ls = b - a;
        if (fabs(ls / lf - 1.0) > k->tol)
            return sr_error_set(err, SR_E_MISMATCH, what, -1, -1,
                                "'%s' (%s) is a field recording of another segment, not a "
                                "simulation: its flags are %.1f m apart, the field run's %.1f m",
                                sim->id, k->label[s], ls, lf);
    }
    (void)tr0;
    if (k->recording[s])
        warn(k, "%s is a field recording (ingested, no simulation metadata), not a simulation",
             k->label[s]);
    double v0 = k->v_median[0], vs = k->v_median[s];
    k->speed_ratio[s] = vs / v0;
    if (isfinite(k->speed_ratio[s]) && fabs(k->speed_ratio[s] - 1.0) > k->tol)
        warn(k, "%s: median speed %.2f m/s against the field's %.2f m/s (ratio %.3f, over %.0f %%): "
                "not the same speed",
             k->label[s], vs, v0, k->speed_ratio[s], 100 * k->tol);
    double lo = fmax(k->x_lo[s], k->use_lo), hi = fmin(k->x_hi[s], k->use_hi);
    k->coverage[s] = hi > lo ? (hi - lo) / (k->use_hi - k->use_lo) : 0.0;
    if (k->coverage[s] < 1.0 - k->tol)
        warn(k, "%s covers %.1f-%.1f m, %.0f %% of the field run's %.1f-%.1f m%s: not the same "
                "stretch",
             k->label[s], k->x_lo[s], k->x_hi[s], 100 * k->coverage[s], k->use_lo, k->use_hi,
             k->profile_share < 1 ? " (the part of its flag-to-flag range the profile carries)"
             : k->field_flags     ? " (flag to flag)"
                                  : "");
    return SR_OK;
}

/* Where a simulation says the profile stopped carrying the whole vehicle
 * (sim/model/cmd_run.c, extra.sim): under track it joins the field run
 * where the vehicle first stands whole on the profile (join_x > 0: the
 * field run started with its rail on ground behind the profile's start, the
 * ski pivot on the first limit, §2.4.2), and with --on-profile it stops
 * where the skis reach the profile's end (cut "profile end"). Elsewhere
 * the limits stay open (-inf, +inf). */
static void profile_limits(const sr_run *sim, double x_lo, double x_hi, double *lo, double *hi)
{
    *lo = -INFINITY;
    *hi = INFINITY;
    const cJSON *m = sim->extra ? cJSON_GetObjectItemCaseSensitive(sim->extra, "sim") : NULL;
    if (!m)
        return;
    if (sr_json_number_or(m, "join_x", 0.0) > 0.0)
        *lo = x_lo;
    if (strcmp(sr_json_string_or(m, "cut", ""), "profile end") == 0)
        *hi = x_hi;
}

/* The stretch compared: the field run's range cut to what the segment's
 * profile can carry the vehicle over (the comparison window is cut to the
 * same, compare.c clip_window), i.e. the tightest limits any simulation
 * records. A 3.8 m vehicle (rail 2.4 m behind the ski pivot, skis 1.4 m
 * ahead) on a profile measured from the first limit to just past the
 * second loses up to its own length of it: 2-4 % of S1, S2, S4, 17 % of the
 * 22 m S3 (docs/validate.md). */
static void usable_range(const sr_run *const *runs, size_t n, sr_comparable *k)
{
    k->use_lo = k->field_lo;
    k->use_hi = k->field_hi;
    for (size_t s = 1; s < n && s < SR_CMP_MAX_SERIES; s++) {
        double lo, hi;
        if (!isfinite(k->x_lo[s]) || !isfinite(k->x_hi[s]))
            continue;
        profile_limits(runs[s], k->x_lo[s], k->x_hi[s], &lo, &hi);
        k->use_lo = fmax(k->use_lo, lo);
        k->use_hi = fmin(k->use_hi, hi);
    }
    if (!(k->use_hi > k->use_lo)) { /* no stretch left: judge against the whole range */
        k->use_lo = k->field_lo;
        k->use_hi = k->field_hi;
    }
    k->profile_share = (k->use_hi - k->use_lo) / (k->field_hi - k->field_lo);
}

sr_status sr_comparable_check(const sr_run *const *runs, size_t n, const sr_cmp *c, double tol,
                              const char *what, sr_comparable *k, sr_error *err)
{
    memset(k, 0, sizeof *k);
    k->nseries = n;
    k->tol = tol > 0 ? tol : SR_COMPARABLE_TOL;
    sr_track tr[SR_CMP_MAX_SERIES];
    memset(tr, 0, sizeof tr);
    sr_status st = SR_OK;
    for (size_t s = 0; s < n && s < SR_CMP_MAX_SERIES && st == SR_OK; s++) {
        snprintf(k->label[s], sizeof k->label[s], "%s", c->label[s]);
        k->v_median[s] = median_speed(runs[s], c->t_lo[s], c->t_hi[s]);
        k->x_lo[s] = k->x_hi[s] = NAN;
        if (sr_track_from_run(runs[s], what, &tr[s], err) == SR_OK) {
            k->x_lo[s] = sr_track_x_start(&tr[s]);
            k->x_hi[s] = sr_track_x_end(&tr[s]);
        } else {
            st = SR_E_NOTFOUND;
        }
    }
    if (st == SR_OK) {
        k->field_flags = flag_range(runs[0], &tr[0], &k->field_lo, &k->field_hi);
        if (!k->field_flags) {
            k->field_lo = k->x_lo[0];
            k->field_hi = k->x_hi[0];
        }
        usable_range(runs, n, k);
        for (size_t s = 1; s < n && st == SR_OK; s++)
            st = check_series(runs, s, &tr[0], &tr[s], k, what, err);
    }
    for (size_t s = 0; s < n && s < SR_CMP_MAX_SERIES; s++)
        sr_track_free(&tr[s]);
    return st;
}

cJSON *sr_comparable_json(const sr_comparable *k)
{
    cJSON *o = cJSON_CreateObject();
    sr_json_add_number(o, "tolerance", k->tol);
    cJSON *fr = cJSON_AddArrayToObject(o, "field_range_m");
    cJSON_AddItemToArray(fr, cJSON_CreateNumber(k->field_lo));
    cJSON_AddItemToArray(fr, cJSON_CreateNumber(k->field_hi));
    cJSON_AddStringToObject(o, "field_range_from", k->field_flags ? "flags" : "whole run");
    /* the part of it the profile carries the vehicle over: coverage is of this */
    cJSON *ur = cJSON_AddArrayToObject(o, "compared_range_m");
    cJSON_AddItemToArray(ur, cJSON_CreateNumber(k->use_lo));
    cJSON_AddItemToArray(ur, cJSON_CreateNumber(k->use_hi));
    sr_json_add_number(o, "profile_share", k->profile_share);
    cJSON *ser = cJSON_AddArrayToObject(o, "series");
    for (size_t s = 0; s < k->nseries; s++) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "label", k->label[s]);
        sr_json_add_number(e, "median_speed", k->v_median[s]);
        cJSON *r = cJSON_AddArrayToObject(e, "range_m");
        cJSON_AddItemToArray(r, isfinite(k->x_lo[s]) ? cJSON_CreateNumber(k->x_lo[s]) : cJSON_CreateNull());
        cJSON_AddItemToArray(r, isfinite(k->x_hi[s]) ? cJSON_CreateNumber(k->x_hi[s]) : cJSON_CreateNull());
        if (s) {
            sr_json_add_number(e, "speed_ratio", k->speed_ratio[s]);
            sr_json_add_number(e, "coverage", k->coverage[s]);
            cJSON_AddBoolToObject(e, "recording", k->recording[s]);
        }
        cJSON_AddItemToArray(ser, e);
    }
    cJSON *w = cJSON_AddArrayToObject(o, "warnings");
    for (size_t i = 0; i < k->nwarn; i++)
        cJSON_AddItemToArray(w, cJSON_CreateString(k->warn[i]));
    return o;
}
