/* drift.c — endpoint scaling (seed §2.5.1 step 7) and survey-point drift
 * correction (§6.3 recommendation 1); see drift.h. */
#include "snowride/drift.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/json.h"
#include "snowride/numerics.h"
#include "snowride/smooth_spline.h"

sr_status sr_drift_mode_parse(const char *s, sr_drift_mode *m, sr_error *err)
{
    if (!strcmp(s, "endpoints"))
        *m = SR_DRIFT_ENDPOINTS;
    else if (!strcmp(s, "survey"))
        *m = SR_DRIFT_SURVEY;
    else
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "drift mode \"%s\": expected endpoints or survey", s);
    return SR_OK;
}

sr_status sr_survey_fit_parse(const char *s, sr_survey_fit *f, sr_error *err)
{
    if (!strcmp(s, "auto"))
        *f = SR_SURVEY_FIT_AUTO;
    else if (!strcmp(s, "linear"))
        *f = SR_SURVEY_FIT_LINEAR;
    else if (!strcmp(s, "spline"))
        *f = SR_SURVEY_FIT_SPLINE;
    else
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "survey fit \"%s\": expected auto, linear or spline", s);
    return SR_OK;
}

const char *sr_drift_mode_name(sr_drift_mode m)
{
    return m == SR_DRIFT_SURVEY ? "survey" : "endpoints";
}

const char *sr_survey_fit_name(sr_survey_fit f)
{
    return f == SR_SURVEY_FIT_SPLINE ? "spline" : f == SR_SURVEY_FIT_LINEAR ? "linear" : "auto";
}

void sr_drift_report_free(sr_drift_report *r)
{
    if (!r)
        return;
    free(r->x);
    free(r->z_survey);
    free(r->z_before);
    free(r->z_after);
    free(r->bridge);
    memset(r, 0, sizeof *r);
}

cJSON *sr_drift_report_json(const sr_drift_report *r)
{
    cJSON *o = cJSON_CreateObject();
    if (!o)
        return NULL;
    cJSON_AddStringToObject(o, "mode", sr_drift_mode_name(r->mode));
    if (r->mode == SR_DRIFT_SURVEY)
        cJSON_AddStringToObject(o, "fit", sr_survey_fit_name(r->fit));
    sr_json_add_number(o, "segment_length_m", r->length);
    sr_json_add_number(o, "x_scale", r->x_scale);
    cJSON_AddNumberToObject(o, "x_stations", (double)r->x_stations);
    sr_json_add_number(o, "z_offset_m", r->z_offset);
    if (r->mode == SR_DRIFT_ENDPOINTS)
        sr_json_add_number(o, "z_slope", r->z_slope);
    if (isfinite(r->lambda))
        sr_json_add_number(o, "spline_lambda", r->lambda);
    sr_json_add_number(o, "rms_residual_before_m", r->rms_before);
    sr_json_add_number(o, "rms_residual_m", r->rms_after);
    sr_json_add_number(o, "max_abs_residual_m", r->max_after);
    cJSON *wa = cJSON_AddArrayToObject(o, "warnings");
    for (size_t i = 0; wa && i < r->nwarn; i++)
        cJSON_AddItemToArray(wa, cJSON_CreateString(r->warn[i]));
    cJSON *pts = cJSON_AddArrayToObject(o, "survey_points");
    for (size_t i = 0; pts && i < r->n; i++) {
        cJSON *p = cJSON_CreateObject();
        if (!p)
            break;
        sr_json_add_number(p, "x_m", r->x[i]);
        double b = r->bridge ? r->bridge[i] : 0.0;
        sr_json_add_number(p, "z_survey_m", r->z_survey[i] - b);
        sr_json_add_number(p, "z_uncorrected_m", r->z_before[i]);
        sr_json_add_number(p, "z_profile_m", r->z_after[i]);
        sr_json_add_number(p, "residual_m", r->z_survey[i] - r->z_after[i]);
        if (r->bridge)
            sr_json_add_number(p, "bridging_m", r->bridge[i]);
        cJSON_AddItemToArray(pts, p);
    }
    return o;
}

static double rms_diff(const double *a, const double *b, size_t n, double *maxabs)
{
    double s = 0, m = 0;
    for (size_t i = 0; i < n; i++) {
        double d = a[i] - b[i];
        s += d * d;
        if (fabs(d) > m)
            m = fabs(d);
    }
    if (maxabs)
        *maxabs = m;
    return n ? sqrt(s / (double)n) : NAN;
}

/* Curvature of the least-squares parabola through the samples with
 * a <= x <= b (0 when fewer than 5). */
static double curvature(const double *x, const double *z, size_t n, double a, double b)
{
    double S[5] = {0}, T[3] = {0};
    size_t cnt = 0;
    double xm = 0.5 * (a + b);
    for (size_t i = 0; i < n; i++) {
        if (x[i] < a || x[i] > b)
            continue;
        double u = x[i] - xm, p = 1.0;
        for (int k = 0; k < 5; k++, p *= u)
            S[k] += p;
        T[0] += z[i], T[1] += z[i] * u, T[2] += z[i] * u * u;
        cnt++;
    }
    if (cnt < 5)
        return 0.0;
    /* normal equations [S0 S1 S2; S1 S2 S3; S2 S3 S4] c = T, Cramer for c2 */
    double M[3][3] = {{S[0], S[1], S[2]}, {S[1], S[2], S[3]}, {S[2], S[3], S[4]}};
    double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                 M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                 M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    if (!(fabs(det) > 0))
        return 0.0;
    double d2 = M[0][0] * (M[1][1] * T[2] - T[1] * M[2][1]) -
                M[0][1] * (M[1][0] * T[2] - T[1] * M[2][0]) +
                T[0] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    return 2.0 * d2 / det;
}

/* Interior survey stations (strictly inside the segment). */
static size_t interior(const sr_survey *sv, double L, size_t *first)
{
    size_t k = 0, m = 0;
    *first = sv->n;
    for (k = 0; k < sv->n; k++)
        if (sv->x[k] > SR_DRIFT_COVER_TOL && sv->x[k] < L - SR_DRIFT_COVER_TOL) {
            if (m == 0)
                *first = k;
            m++;
        }
    return m;
}

double sr_drift_bridge_raise(const double *x, const double *z, const double *slope, size_t n,
                             double xk, double zk, double rear, double front)
{
    double u = zk;
    size_t lo = 0, hi = n; /* first sample with x >= xk - front */
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (x[mid] < xk - front)
            lo = mid + 1;
        else
            hi = mid;
    }
    for (size_t j = lo; j < n && x[j] <= xk + rear; j++) {
        double l = z[j] + slope[j] * (xk - x[j]);
        if (l < u)
            u = l;
    }
    return zk - u;
}

/* X about the first limit: scaled so the last point lands on L, or (survey
 * mode, one flag per interior station) piecewise linear through the
 * stations. */
static sr_status map_x(double *x, size_t n, const double *flag_x, size_t nflag,
                       const sr_survey *sv, double L, bool survey, sr_drift_report *rep,
                       sr_error *err)
{
    double sx = L / (x[n - 1] - x[0]), xr0 = x[0], xr1 = x[n - 1];
    size_t k_first, m_int = interior(sv, L, &k_first);
    bool knots = survey && flag_x && nflag > 0 && nflag == m_int;
    for (size_t k = 0; knots && k < nflag; k++)
        if (!(flag_x[k] - xr0 > (k ? flag_x[k - 1] - xr0 : 0.0)) || !(flag_x[k] < xr1))
            knots = false;
    if (knots) {
        size_t nk = nflag + 2;
        double *kr = malloc(nk * sizeof *kr), *kt = malloc(nk * sizeof *kt);
        if (!kr || !kt) {
            free(kr), free(kt);
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
        }
        kr[0] = 0.0, kt[0] = 0.0;
        for (size_t k = 0; k < nflag; k++) {
            kr[k + 1] = flag_x[k] - xr0;
            kt[k + 1] = sv->x[k_first + k];
        }
        kr[nk - 1] = xr1 - xr0, kt[nk - 1] = L;
        for (size_t i = 0; i < n; i++) {
            double xi = x[i] - xr0;
            /* piecewise linear through the knots; the end segments extend */
            size_t j = 0;
            while (j + 2 < nk && kr[j + 1] <= xi)
                j++;
            x[i] = kt[j] + (xi - kr[j]) * (kt[j + 1] - kt[j]) / (kr[j + 1] - kr[j]);
        }
        free(kr), free(kt);
        rep->x_stations = nflag;
    } else {
        for (size_t i = 0; i < n; i++)
            x[i] = (x[i] - xr0) * sx;
    }
    return SR_OK;
}

/* Survey mode's Z: the correction c_i = z_survey - z through every survey
 * point, piecewise linear or a smoothing spline with the survey's sigma. */
static sr_status survey_correct(const double *x, double *z, size_t n, const sr_survey *sv,
                                sr_survey_fit fit, sr_drift_report *rep, sr_error *err)
{
    size_t m = rep->n;
    if (fit == SR_SURVEY_FIT_AUTO)
        fit = !strcmp(sv->method, "string-line") ? SR_SURVEY_FIT_SPLINE : SR_SURVEY_FIT_LINEAR;
    if (fit == SR_SURVEY_FIT_SPLINE && m < 3)
        fit = SR_SURVEY_FIT_LINEAR;
    rep->fit = fit;
    double *c = malloc((m ? m : 1) * sizeof *c);
    if (!c) {
        sr_drift_report_free(rep);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    }
    for (size_t i = 0; i < m; i++)
        c[i] = rep->z_survey[i] - rep->z_before[i];
    if (fit == SR_SURVEY_FIT_LINEAR) {
        for (size_t i = 0; i < n; i++)
            z[i] += sr_interp1(rep->x, c, m, x[i]);
    } else {
        sr_smooth_spline sp;
        sr_status st = sr_smooth_spline_fit(rep->x, c, m, sr_survey_default_sigma(sv), -1.0, &sp,
                                            err);
        if (st) {
            free(c);
            sr_drift_report_free(rep);
            return st;
        }
        rep->lambda = sp.lambda;
        for (size_t i = 0; i < n; i++)
            z[i] += sr_smooth_spline_eval(&sp, x[i]);
        sr_smooth_spline_free(&sp);
    }
    free(c);
    return SR_OK;
}

sr_status sr_drift_correct(double *x, double *z, size_t n, const double *flag_x, size_t nflag,
                           const sr_survey *sv, const char *survey_path, const sr_drift_opts *o,
                           sr_drift_report *rep, sr_error *err)
{
    sr_drift_mode mode = o->mode;
    sr_survey_fit fit = o->fit;
    memset(rep, 0, sizeof *rep);
    rep->lambda = NAN;
    rep->mode = mode;
    if (n < 2 || !(x[n - 1] > x[0]))
        return sr_error_set(err, SR_E_RANGE, NULL, -1, -1,
                            "rebuilt segment has no length (%zu samples)", n);
    if (sv->n < 2)
        return sr_error_set(err, SR_E_RANGE, survey_path, -1, -1,
                            "survey has %zu point%s; drift correction needs at least two",
                            sv->n, sv->n == 1 ? "" : "s");
    double L = sr_survey_length(sv);
    if (!(L > 0))
        return sr_error_set(err, SR_E_RANGE, survey_path, -1, -1,
                            "segment length %g m is not positive", L);
    if (sv->x[0] > SR_DRIFT_COVER_TOL || sv->x[sv->n - 1] < L - SR_DRIFT_COVER_TOL)
        return sr_error_set(err, SR_E_RANGE, survey_path, -1, -1,
                            "survey covers x = %g .. %g m but the segment is 0 .. %g m",
                            sv->x[0], sv->x[sv->n - 1], L);
    rep->length = L;

    /* X scaling about the first limit (step 7), or through the stations */
    double sx = L / (x[n - 1] - x[0]);
    sr_status st = map_x(x, n, flag_x, nflag, sv, L, mode == SR_DRIFT_SURVEY, rep, err);
    if (st)
        return st;
    x[0] = 0.0;
    x[n - 1] = L;
    rep->x_scale = sx;
    double zs0 = sr_interp1(sv->x, sv->z, sv->n, 0.0), zsL = sr_interp1(sv->x, sv->z, sv->n, L);
    double z0 = z[0];
    for (size_t i = 0; i < n; i++)
        z[i] += zs0 - z0;
    rep->z_offset = zs0 - z0;

    /* survey points on the segment */
    size_t k0 = 0, k1 = sv->n;
    while (k0 < sv->n && sv->x[k0] < -SR_DRIFT_COVER_TOL)
        k0++;
    while (k1 > k0 && sv->x[k1 - 1] > L + SR_DRIFT_COVER_TOL)
        k1--;
    size_t m = k1 - k0;
    rep->n = m;
    rep->x = malloc(m * sizeof *rep->x);
    rep->z_survey = malloc(m * sizeof *rep->z_survey);
    rep->z_before = malloc(m * sizeof *rep->z_before);
    rep->z_after = malloc(m * sizeof *rep->z_after);
    if (!rep->x || !rep->z_survey || !rep->z_before || !rep->z_after) {
        sr_drift_report_free(rep);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    }
    for (size_t i = 0; i < m; i++) {
        rep->x[i] = sv->x[k0 + i];
        rep->z_survey[i] = sv->z[k0 + i];
        rep->z_before[i] = sr_interp1(x, z, n, rep->x[i]);
    }
    if (o->bridge_rear > 0 && o->bridge_front > 0) {
        rep->bridge = calloc(m ? m : 1, sizeof *rep->bridge);
        if (!rep->bridge) {
            sr_drift_report_free(rep);
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
        }
        for (size_t i = 0; i < m; i++) {
            double xk = rep->x[i];
            if (o->ski_slope) { /* lowest ski line over x_k */
                rep->bridge[i] = sr_drift_bridge_raise(x, z, o->ski_slope, n, xk,
                                                       rep->z_before[i], o->bridge_rear,
                                                       o->bridge_front);
            } else {
                double k = curvature(x, z, n, xk - o->bridge_rear, xk + o->bridge_front);
                rep->bridge[i] = k > 0 ? 0.5 * k * o->bridge_rear * o->bridge_front : 0.0;
            }
            rep->z_survey[i] += rep->bridge[i];
        }
    }
    rep->rms_before = rms_diff(rep->z_survey, rep->z_before, m, NULL);

    if (mode == SR_DRIFT_ENDPOINTS) {
        /* the two ends raised for the ski's bridging as in survey mode */
        double b0 = 0.0, bL = 0.0;
        if (rep->bridge && m > 0) {
            b0 = sr_interp1(rep->x, rep->bridge, m, 0.0);
            bL = sr_interp1(rep->x, rep->bridge, m, L);
        }
        double slope = ((zsL + bL - zs0 - b0) - (z[n - 1] - z[0])) / L;
        for (size_t i = 0; i < n; i++)
            z[i] += b0 + slope * x[i];
        rep->z_offset += b0;
        rep->z_slope = slope;
        rep->fit = SR_SURVEY_FIT_LINEAR;
    } else if ((st = survey_correct(x, z, n, sv, fit, rep, err))) {
        return st;
    }
    for (size_t i = 0; i < m; i++)
        rep->z_after[i] = sr_interp1(x, z, n, rep->x[i]);
    rep->rms_after = rms_diff(rep->z_survey, rep->z_after, m, &rep->max_after);
    return SR_OK;
}
