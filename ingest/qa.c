/* qa.c — the per-channel quality checks of qa.h.
 *
 * Why these checks: the seed inspected every recording by eye for sensor
 * saturation and broken wires/disconnected sensors (section 2.4.2) and
 * discarded GPS data with jumps (2.4.1). Each check returns the time ranges
 * of the samples it flags, so a run can still be used outside them. Robust
 * statistics (median, MAD) keep one bad stretch from hiding another. */
#include "snowride/qa.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "snowride/json.h"
#include "snowride/numerics.h"

#define QA_MAX_RANGES 50     /* ranges kept per flag; "count" has them all */
#define MAD_TO_SIGMA 1.4826  /* MAD of a normal distribution times this = sigma */

sr_qa_thresholds sr_qa_defaults(void)
{
    sr_qa_thresholds t = {
        .sat_frac = 0.001,
        .clip_min_s = 0.05,
        .clip_min_samples = 10,
        .flat_min_s = 2.0,
        .flat_rel = 1e-4,
        .spike_z = 8.0,
        .gps_factor = 3.0,
        .gps_slack_m = 10.0,
        .duration_tol_s = 0.5,
    };
    return t;
}

void sr_qa_thresholds_from_json(sr_qa_thresholds *t, const cJSON *o)
{
    if (!o)
        return;
    t->sat_frac = sr_json_number_or(o, "sat_frac", t->sat_frac);
    t->clip_min_s = sr_json_number_or(o, "clip_min_s", t->clip_min_s);
    t->clip_min_samples = (int)sr_json_number_or(o, "clip_min_samples", t->clip_min_samples);
    t->flat_min_s = sr_json_number_or(o, "flat_min_s", t->flat_min_s);
    t->flat_rel = sr_json_number_or(o, "flat_rel", t->flat_rel);
    t->spike_z = sr_json_number_or(o, "spike_z", t->spike_z);
    t->gps_factor = sr_json_number_or(o, "gps_factor", t->gps_factor);
    t->gps_slack_m = sr_json_number_or(o, "gps_slack_m", t->gps_slack_m);
    t->duration_tol_s = sr_json_number_or(o, "duration_tol_s", t->duration_tol_s);
}

/* A flag under construction: ranges of flagged sample indices. */
typedef struct flag {
    cJSON *obj, *ranges;
    int64_t count, nranges;
    int64_t open_from, last;
    const sr_channel *ch;
} flag;

static void flag_begin(flag *f, const sr_channel *ch, const char *check, const char *severity)
{
    f->obj = cJSON_CreateObject();
    cJSON_AddStringToObject(f->obj, "check", check);
    cJSON_AddStringToObject(f->obj, "severity", severity);
    f->ranges = cJSON_AddArrayToObject(f->obj, "ranges");
    f->count = f->nranges = 0;
    f->open_from = f->last = -2;
    f->ch = ch;
}

static void flag_close_range(flag *f)
{
    if (f->open_from < 0)
        return;
    if (f->nranges < QA_MAX_RANGES) {
        double r[2] = {sr_channel_time(f->ch, f->open_from), sr_channel_time(f->ch, f->last)};
        cJSON_AddItemToArray(f->ranges, cJSON_CreateDoubleArray(r, 2));
    }
    f->nranges++;
    f->open_from = -2;
}

/* Mark samples [a, b] (inclusive). */
static void flag_mark(flag *f, int64_t a, int64_t b)
{
    if (f->open_from >= 0 && a <= f->last + 1) {
        if (b > f->last) {
            f->count += b - f->last;
            f->last = b;
        }
        return;
    }
    flag_close_range(f);
    f->open_from = a;
    f->last = b;
    f->count += b - a + 1;
}

/* Attach to flags when anything was marked; otherwise discard. */
static void flag_end(flag *f, cJSON *flags, cJSON *threshold)
{
    flag_close_range(f);
    if (f->count == 0) {
        cJSON_Delete(f->obj);
        cJSON_Delete(threshold);
        return;
    }
    cJSON_AddNumberToObject(f->obj, "count", (double)f->count);
    cJSON_AddNumberToObject(f->obj, "nranges", (double)f->nranges);
    cJSON_AddItemToObject(f->obj, "threshold", threshold);
    cJSON_AddItemToArray(flags, f->obj);
}

/* p1 and p99 of the finite values: one copy, then two selections in place
 * (O(n), core/stats.c; the second works on the first's reordering). */
static void finite_p1_p99(const double *x, size_t n, double *work, double *p1, double *p99)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i]))
            work[m++] = x[i];
    *p1 = m ? sr_percentile(work, m, 1, work) : NAN;
    *p99 = m ? sr_percentile(work, m, 99, work) : NAN;
}

static bool is_switch(const sr_channel *c)
{
    return !strcmp(c->quantity, "switch");
}

static bool in_gap(const cJSON *gaps, double t)
{
    const cJSON *g;
    cJSON_ArrayForEach(g, gaps) {
        double a = sr_json_number_or(g, "t_start", NAN), b = sr_json_number_or(g, "t_end", NAN);
        if (t >= a - 1e-12 && t < b - 1e-12)
            return true;
    }
    return false;
}

static double median5_sort(const double *x)
{
    double a[5];
    memcpy(a, x, sizeof a);
    for (int i = 1; i < 5; i++)
        for (int j = i; j > 0 && a[j - 1] > a[j]; j--) {
            double t = a[j];
            a[j] = a[j - 1];
            a[j - 1] = t;
        }
    return a[2];
}

static double min2(double a, double b) { return b < a ? b : a; }
static double max2(double a, double b) { return b > a ? b : a; }

/* Median of 5: of x0..x3, the smallest and the largest lie on opposite
 * sides of the median of all five, so dropping them leaves it: the median
 * of x4 and the middle two of x0..x3 (the larger of the pair minima and the
 * smaller of the pair maxima). Six comparisons, no stores: the insertion
 * sort it replaces was ~40 % of a convert's QA. Samples with a NaN keep the
 * sort (its NaN behaviour is the one the tests know). */
static double median5(const double *x)
{
    if (!isfinite(x[0] + x[1] + x[2] + x[3] + x[4]))
        return median5_sort(x);
    double f = max2(min2(x[0], x[1]), min2(x[2], x[3]));
    double g = min2(max2(x[0], x[1]), max2(x[2], x[3]));
    double lo = min2(f, g), hi = max2(f, g);
    return x[4] < lo ? lo : x[4] > hi ? hi : x[4];
}

/* nonfinite (samples that a listed gap filled are reported as the gap) and
 * the reader's gaps */
static void check_nonfinite_gaps(const sr_channel *c, const cJSON *gaps, cJSON *flags)
{
    size_t n = (size_t)c->n;
    const double *x = c->data;
    flag f;
    flag_begin(&f, c, "nonfinite", "fail");
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]) && !in_gap(gaps, sr_channel_time(c, (int64_t)i)))
            flag_mark(&f, (int64_t)i, (int64_t)i);
    flag_end(&f, flags, cJSON_CreateObject());

    flag_begin(&f, c, "gap", "fail");
    const cJSON *g;
    cJSON_ArrayForEach(g, gaps) {
        double a = sr_json_number_or(g, "t_start", NAN), b = sr_json_number_or(g, "t_end", NAN);
        if (f.nranges < QA_MAX_RANGES) {
            double r[2] = {a, b};
            cJSON_AddItemToArray(f.ranges, cJSON_CreateDoubleArray(r, 2));
        }
        f.nranges++;
        f.count += (int64_t)sr_json_number_or(g, "samples", 0);
    }
    f.open_from = -2;
    flag_end(&f, flags, cJSON_CreateObject());
}

/* saturation at the declared range. Not for switches (they live at their
 * range ends), and not at the lower end of a one-sided range (min >= 0:
 * speed, rpm, spring compression, Table 2.3) whose bottom is the rest
 * state, not a sensor limit: a parked sled is not saturated. */
static void check_saturation(const sr_channel *c, const sr_qa_thresholds *t, cJSON *flags)
{
    const cJSON *range = c->qa ? cJSON_GetObjectItem(c->qa, "range") : NULL;
    if (is_switch(c) || cJSON_GetArraySize(range) != 2)
        return;
    size_t n = (size_t)c->n;
    const double *x = c->data;
    double rmin = cJSON_GetArrayItem(range, 0)->valuedouble;
    double rmax = cJSON_GetArrayItem(range, 1)->valuedouble;
    double tol = t->sat_frac * (rmax - rmin);
    bool low_end = rmin < 0;
    flag f;
    flag_begin(&f, c, "saturation", "fail");
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i]) && (x[i] >= rmax - tol || (low_end && x[i] <= rmin + tol)))
            flag_mark(&f, (int64_t)i, (int64_t)i);
    cJSON *th = cJSON_CreateObject();
    sr_json_add_number(th, "range_min", rmin);
    sr_json_add_number(th, "range_max", rmax);
    sr_json_add_number(th, "tolerance", tol);
    flag_end(&f, flags, th);
}

/* clipping: a run of identical values at the channel's extreme */
static void check_clipping(const sr_channel *c, const sr_qa_thresholds *t, double lo, double hi,
                           double *work, cJSON *flags)
{
    size_t n = (size_t)c->n;
    const double *x = c->data;
    double mr = ceil(t->clip_min_s * c->rate); /* clamped in double: no overflow */
    int64_t min_run = mr < (double)n + 1 ? (int64_t)mr : (int64_t)n + 1;
    if (min_run < t->clip_min_samples)
        min_run = t->clip_min_samples;
    /* a sample-and-hold channel (GPS: one fix per second sampled at 10 Hz,
     * section 2.4.1) repeats every value: only runs well beyond its usual
     * hold count as clipping */
    size_t nr = 0;
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && x[j] == x[i])
            j++;
        work[nr++] = (double)(j - i);
        i = j;
    }
    double hold = nr ? sr_percentile(work, nr, 50, work) : 1;
    if (2 * (int64_t)hold + 1 > min_run && hold > 1)
        min_run = 2 * (int64_t)hold + 1;
    if (is_switch(c) || !(hi > lo))
        return;
    flag f;
    flag_begin(&f, c, "clipping", "fail");
    for (size_t i = 0; i < n;) {
        size_t j = i + 1;
        while (j < n && x[j] == x[i])
            j++;
        /* exact zeros at the bottom of a never-negative channel are its rest
         * state (speed, rpm at standstill), not a clipped sensor; a dead
         * sensor's zeros are still caught as a flatline */
        bool rest_zero = x[i] == 0.0 && lo == 0.0;
        if ((x[i] == hi || (x[i] == lo && !rest_zero)) && (int64_t)(j - i) >= min_run)
            flag_mark(&f, (int64_t)i, (int64_t)j - 1);
        i = j;
    }
    cJSON *th = cJSON_CreateObject();
    cJSON_AddNumberToObject(th, "min_samples", (double)min_run);
    flag_end(&f, flags, th);
}

/* Monotone queue of sample indices (ring of cap entries) for the sliding
 * maximum or minimum of a window (the window is never longer than cap). */
typedef struct mono {
    size_t *q, cap, head, len;
} mono;

static size_t mono_front(const mono *m) { return m->q[m->head]; }
static size_t mono_back(const mono *m) { return m->q[(m->head + m->len - 1) % m->cap]; }
static void mono_push(mono *m, const double *x, size_t i, int sign)
{
    /* sign +1 keeps the maximum at the front, -1 the minimum */
    while (m->len && sign * (x[mono_back(m)] - x[i]) <= 0)
        m->len--;
    m->q[(m->head + m->len++) % m->cap] = i;
}
static void mono_pop_to(mono *m, size_t i)
{
    while (m->len && mono_front(m) < i) {
        m->head = (m->head + 1) % m->cap;
        m->len--;
    }
}

/* flatline: a stretch of flat_min_s whose values vary by less than flat_rel
 * of the spread (a disconnected sensor, a broken wire). Each start i has a
 * longest window [i, j(i)) with max - min <= tol, and j(i) never decreases,
 * so one left-to-right pass with sliding max/min queues (capped at the
 * minimum length: only whether it is reached matters; past it the start is
 * fixed and plain running extremes suffice) finds them in O(n). It used to
 * restart at i + 1, O(n x run length). Flags the same samples. */
static sr_status check_flatline(const sr_channel *c, const sr_qa_thresholds *t, double spread,
                                double lo, double hi, cJSON *flags, sr_error *err)
{
    size_t n = (size_t)c->n;
    const double *x = c->data;
    double wd = ceil(t->flat_min_s * c->rate);
    int64_t win = wd < (double)n + 1 ? (int64_t)wd : (int64_t)n + 1;
    if (is_switch(c) || win < 2 || (int64_t)n < win)
        return SR_OK;
    double tol = t->flat_rel * (spread > 0 ? spread : fabs(hi - lo));
    mono mx = {malloc((size_t)win * sizeof(size_t)), (size_t)win, 0, 0};
    mono mn = {malloc((size_t)win * sizeof(size_t)), (size_t)win, 0, 0};
    if (!mx.q || !mn.q) {
        free(mx.q);
        free(mn.q);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "QA of %s", c->name);
    }
    flag f;
    flag_begin(&f, c, "flatline", "fail");
    size_t i = 0, j = 0;
    while (i < n) {
        if (!isfinite(x[i])) {
            j = ++i;
            mx.len = mn.len = 0;
            continue;
        }
        if (j < i) {
            j = i;
            mx.len = mn.len = 0;
        }
        mono_pop_to(&mx, i);
        mono_pop_to(&mn, i);
        while (j < n && isfinite(x[j]) && (int64_t)(j - i) < win) {
            double a = mx.len && x[mono_front(&mx)] > x[j] ? x[mono_front(&mx)] : x[j];
            double b = mn.len && x[mono_front(&mn)] < x[j] ? x[mono_front(&mn)] : x[j];
            if (a - b > tol)
                break;
            mono_push(&mx, x, j, 1);
            mono_push(&mn, x, j, -1);
            j++;
        }
        if ((int64_t)(j - i) >= win) {
            double hi_w = x[mono_front(&mx)], lo_w = x[mono_front(&mn)];
            while (j < n && isfinite(x[j])) {
                double a = x[j] > hi_w ? x[j] : hi_w, b = x[j] < lo_w ? x[j] : lo_w;
                if (a - b > tol)
                    break;
                hi_w = a;
                lo_w = b;
                j++;
            }
            flag_mark(&f, (int64_t)i, (int64_t)j - 1);
            i = j;
        } else if (j >= n || !isfinite(x[j])) {
            i = j; /* every later start in [i, j) ends there too, shorter */
        } else {
            i++;
        }
    }
    free(mx.q);
    free(mn.q);
    cJSON *th = cJSON_CreateObject();
    cJSON_AddNumberToObject(th, "min_s", t->flat_min_s);
    sr_json_add_number(th, "max_variation", tol);
    flag_end(&f, flags, th);
    return SR_OK;
}

/* spikes: an isolated sample far from the 5-point running median of its
 * neighbourhood, measured against the robust scale of the first
 * differences (1.4826 * MAD): corners of a triangle or a coarsely sampled
 * sine move the median by about one step and stay far below spike_z steps;
 * a single bad sample does not. */
static void check_spike(const sr_channel *c, const sr_qa_thresholds *t, double spread,
                        double *work, cJSON *flags)
{
    size_t n = (size_t)c->n;
    const double *x = c->data;
    if (is_switch(c) || n < 5)
        return;
    size_t m = 0;
    for (size_t i = 1; i < n; i++)
        if (isfinite(x[i]) && isfinite(x[i - 1]))
            work[m++] = fabs(x[i] - x[i - 1]);
    /* median |step|, not centred: a triangle's steps are +-a, half each */
    double sigma = m ? MAD_TO_SIGMA * sr_percentile(work, m, 50, work) : NAN;
    /* a noise-free, piecewise-constant signal has sigma 0: floor at its spread */
    double floor_sigma = 1e-3 * (spread > 0 ? spread : 1.0);
    if (!(sigma > floor_sigma))
        sigma = floor_sigma;
    flag f;
    flag_begin(&f, c, "spike", "warn");
    /* residuals against the running median, tested as they are computed
     * (no second channel-sized array) */
    for (size_t i = 0; i < n; i++) {
        size_t a0 = i < 2 ? 0 : i + 2 >= n ? n - 5 : i - 2;
        double r = x[i] - median5(x + a0);
        if (isfinite(r) && fabs(r) > t->spike_z * sigma)
            flag_mark(&f, (int64_t)i, (int64_t)i);
    }
    cJSON *th = cJSON_CreateObject();
    cJSON_AddNumberToObject(th, "z", t->spike_z);
    sr_json_add_number(th, "sigma", sigma);
    flag_end(&f, flags, th);
}

/* All checks of one channel; work: scratch of n doubles for the selections
 * (p1/p99, median hold, median |step|: O(n) each), shared by the channels
 * of a run so its pages are faulted in once. */
static sr_status check_channel(sr_channel *c, const sr_qa_thresholds *t, const cJSON *gaps,
                               double *work, cJSON *flags, sr_error *err)
{
    size_t n = (size_t)c->n;
    const double *x = c->data;
    if (n == 0 || !x)
        return SR_OK;
    check_nonfinite_gaps(c, gaps, flags);
    double p1, p99;
    finite_p1_p99(x, n, work, &p1, &p99);
    double spread = p99 - p1;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (isfinite(x[i])) {
            lo = x[i] < lo ? x[i] : lo;
            hi = x[i] > hi ? x[i] : hi;
        }
    check_saturation(c, t, flags);
    check_clipping(c, t, lo, hi, work, flags);
    sr_status s = check_flatline(c, t, spread, lo, hi, flags, err);
    if (s == SR_OK)
        check_spike(c, t, spread, work, flags);
    return s;
}

static bool name_is(const char *a, const char *const *names)
{
    for (; *names; names++)
        if (!strcasecmp(a, *names))
            return true;
    return false;
}

/* GPS position steps against the speed (section 2.4.1: GPS refreshed once
 * per second, sampled at 10 Hz, so positions step once per fix). */
static void check_gps(sr_run *run, const sr_qa_thresholds *t, cJSON *chans)
{
    static const char *const speed_names[] = {"V_gps", "gps_speed", "ground_speed", "speed", NULL};
    static const char *const x_names[] = {"X_gps", NULL};
    static const char *const lat_names[] = {"lat", "latitude", "gps_lat", NULL};
    static const char *const lon_names[] = {"lon", "longitude", "gps_lon", NULL};
    sr_channel *v = NULL, *px = NULL, *lat = NULL, *lon = NULL;
    for (size_t i = 0; i < run->nchannels; i++) {
        sr_channel *c = &run->channels[i];
        if (name_is(c->name, speed_names))
            v = c;
        else if (name_is(c->name, x_names))
            px = c;
        else if (name_is(c->name, lat_names))
            lat = c;
        else if (name_is(c->name, lon_names))
            lon = c;
    }
    sr_channel *pos = px ? px : (lat && lon && lat->n == lon->n && lat->rate == lon->rate) ? lat : NULL;
    if (!v || !pos || !v->data || !pos->data)
        return;
    /* lat/lon: degrees are kept for geographic coordinates (ingest.c), radians
     * otherwise; metres on a sphere (WGS-84 mean radius) */
    const double R = 6371008.8;
    double ks = lat && !strcmp(lat->unit, "deg") ? 3.14159265358979323846 / 180.0 : 1.0;
    flag f;
    flag_begin(&f, pos, "gps_jump", "fail");
    int64_t last = 0;
    double vmax_since = 0;
    for (int64_t i = 1; i < pos->n; i++) {
        double tt = sr_channel_time(pos, i);
        int64_t k = (int64_t)llround((tt - v->t0) * v->rate);
        if (k >= 0 && k < v->n && isfinite(v->data[k]) && fabs(v->data[k]) > vmax_since)
            vmax_since = fabs(v->data[k]);
        double d;
        if (px) {
            d = fabs(pos->data[i] - pos->data[last]);
        } else {
            double dlat = ks * (lat->data[i] - lat->data[last]);
            double dlon = ks * (lon->data[i] - lon->data[last]) *
                          cos(0.5 * ks * (lat->data[i] + lat->data[last]));
            d = R * sqrt(dlat * dlat + dlon * dlon);
        }
        if (!isfinite(d) || d == 0)
            continue; /* same fix repeated */
        double dt = (double)(i - last) / pos->rate;
        double allowed = t->gps_factor * vmax_since * dt + t->gps_slack_m;
        if (d > allowed)
            flag_mark(&f, last, i);
        last = i;
        vmax_since = 0;
    }
    cJSON *th = cJSON_CreateObject();
    cJSON_AddNumberToObject(th, "factor", t->gps_factor);
    cJSON_AddNumberToObject(th, "slack_m", t->gps_slack_m);
    cJSON_AddStringToObject(th, "speed_channel", v->name);
    cJSON *co = cJSON_GetObjectItem(chans, pos->name);
    flag_end(&f, cJSON_GetObjectItem(co, "flags"), th);
}

/* The reader's "possibly truncated" (a cut at a block boundary that the
 * format cannot prove): a warning on every channel, from its last sample. */
static void check_truncation(sr_run *run, cJSON *chans)
{
    const cJSON *pt = sr_json_path(run->extra, "ingest.possibly_truncated");
    if (!cJSON_IsString(pt))
        return;
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *c = &run->channels[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "check", "possibly_truncated");
        cJSON_AddStringToObject(o, "severity", "warn");
        double e = sr_channel_time(c, c->n > 0 ? c->n - 1 : 0), r[2] = {e, e};
        cJSON *rs = cJSON_AddArrayToObject(o, "ranges");
        cJSON_AddItemToArray(rs, cJSON_CreateDoubleArray(r, 2));
        cJSON_AddNumberToObject(o, "count", 1);
        cJSON *th = cJSON_AddObjectToObject(o, "threshold");
        cJSON_AddStringToObject(th, "why", pt->valuestring);
        cJSON_AddItemToArray(cJSON_GetObjectItem(cJSON_GetObjectItem(chans, c->name), "flags"), o);
    }
}

static void check_durations(sr_run *run, const sr_qa_thresholds *t, cJSON *chans)
{
    double tend = -INFINITY;
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *c = &run->channels[i];
        double e = c->t0 + (double)c->n / c->rate;
        tend = e > tend ? e : tend;
    }
    for (size_t i = 0; i < run->nchannels; i++) {
        const sr_channel *c = &run->channels[i];
        double e = c->t0 + (double)c->n / c->rate;
        if (tend - e <= t->duration_tol_s)
            continue;
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "check", "duration");
        cJSON_AddStringToObject(o, "severity", "warn");
        double r[2] = {e, tend};
        cJSON *rs = cJSON_AddArrayToObject(o, "ranges");
        cJSON_AddItemToArray(rs, cJSON_CreateDoubleArray(r, 2));
        cJSON_AddNumberToObject(o, "count", 1);
        cJSON *th = cJSON_AddObjectToObject(o, "threshold");
        cJSON_AddNumberToObject(th, "tolerance_s", t->duration_tol_s);
        cJSON_AddItemToArray(cJSON_GetObjectItem(cJSON_GetObjectItem(chans, c->name), "flags"), o);
    }
}

sr_status sr_qa_run(sr_run *run, const sr_qa_thresholds *th, cJSON **qa_json, int *nfail,
                    int *nwarn, sr_error *err)
{
    sr_qa_thresholds t = th ? *th : sr_qa_defaults();
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "run", run->id);
    cJSON *tj = cJSON_AddObjectToObject(root, "thresholds");
    cJSON_AddNumberToObject(tj, "sat_frac", t.sat_frac);
    cJSON_AddNumberToObject(tj, "clip_min_s", t.clip_min_s);
    cJSON_AddNumberToObject(tj, "clip_min_samples", t.clip_min_samples);
    cJSON_AddNumberToObject(tj, "flat_min_s", t.flat_min_s);
    cJSON_AddNumberToObject(tj, "flat_rel", t.flat_rel);
    cJSON_AddNumberToObject(tj, "spike_z", t.spike_z);
    cJSON_AddNumberToObject(tj, "gps_factor", t.gps_factor);
    cJSON_AddNumberToObject(tj, "gps_slack_m", t.gps_slack_m);
    cJSON_AddNumberToObject(tj, "duration_tol_s", t.duration_tol_s);
    cJSON *chans = cJSON_AddObjectToObject(root, "channels");
    const cJSON *gaps_all = cJSON_GetObjectItem(cJSON_GetObjectItem(run->extra, "ingest"), "gaps");
    size_t nmax = 1;
    for (size_t i = 0; i < run->nchannels; i++)
        nmax = (size_t)run->channels[i].n > nmax ? (size_t)run->channels[i].n : nmax;
    double *work = malloc(nmax * sizeof *work);
    if (!work) {
        cJSON_Delete(root);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "QA of run %s", run->id);
    }
    for (size_t i = 0; i < run->nchannels; i++) {
        sr_channel *c = &run->channels[i];
        cJSON *co = cJSON_AddObjectToObject(chans, c->name);
        cJSON *flags = cJSON_AddArrayToObject(co, "flags");
        const char *src = c->source[0] ? c->source : c->name;
        const cJSON *gaps = cJSON_GetObjectItem(gaps_all, src);
        sr_status s = check_channel(c, &t, gaps, work, flags, err);
        if (s != SR_OK) {
            free(work);
            cJSON_Delete(root);
            return s;
        }
    }
    free(work);
    check_gps(run, &t, chans);
    check_durations(run, &t, chans);
    check_truncation(run, chans);
    int fails = 0, warns = 0;
    for (size_t i = 0; i < run->nchannels; i++) {
        sr_channel *c = &run->channels[i];
        cJSON *co = cJSON_GetObjectItem(chans, c->name);
        const char *status = "ok";
        const cJSON *fl;
        cJSON_ArrayForEach(fl, cJSON_GetObjectItem(co, "flags")) {
            const char *sev = sr_json_string_or(fl, "severity", "warn");
            if (!strcmp(sev, "fail"))
                status = "fail";
            else if (strcmp(status, "fail"))
                status = "warn";
        }
        cJSON_AddStringToObject(co, "status", status);
        fails += !strcmp(status, "fail");
        warns += !strcmp(status, "warn");
        /* the channel keeps its flags in run.json too (range kept) */
        cJSON *range = c->qa ? cJSON_DetachItemFromObject(c->qa, "range") : NULL;
        cJSON_Delete(c->qa);
        c->qa = cJSON_Duplicate(co, 1);
        if (range)
            cJSON_AddItemToObject(c->qa, "range", range);
    }
    cJSON *sum = cJSON_AddObjectToObject(root, "summary");
    cJSON_AddNumberToObject(sum, "channels", (double)run->nchannels);
    cJSON_AddNumberToObject(sum, "fail", fails);
    cJSON_AddNumberToObject(sum, "warn", warns);
    if (nfail)
        *nfail = fails;
    if (nwarn)
        *nwarn = warns;
    *qa_json = root;
    return SR_OK;
}

void sr_qa_print(const cJSON *qa, FILE *out)
{
    const cJSON *co;
    cJSON_ArrayForEach(co, cJSON_GetObjectItem(qa, "channels")) {
        fprintf(out, "%-24s %-4s", co->string, sr_json_string_or(co, "status", "?"));
        const cJSON *fl;
        cJSON_ArrayForEach(fl, cJSON_GetObjectItem(co, "flags")) {
            const cJSON *r0 = cJSON_GetArrayItem(cJSON_GetObjectItem(fl, "ranges"), 0);
            fprintf(out, "  %s(%s, n=%.0f", sr_json_string_or(fl, "check", "?"),
                    sr_json_string_or(fl, "severity", "?"), sr_json_number_or(fl, "count", 0));
            if (cJSON_GetArraySize(r0) == 2)
                fprintf(out, ", first %.3f-%.3f s", cJSON_GetArrayItem(r0, 0)->valuedouble,
                        cJSON_GetArrayItem(r0, 1)->valuedouble);
            fprintf(out, ")");
        }
        fputc('\n', out);
    }
}
