/* cal_param.c — the parameters a calibration fits: the --param option, the
 * default set of issue 14 item 1, and the logistic bounds transformation. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/calibrate.h"

/* The default set, with bounds wide enough for any plausible sled and snow
 * (a factor of about 3 either way on the Table 5.1 scales, §5.2's DOE used
 * 0.5-1.5) yet inside the model's stable range. Preload bounds are set in
 * multiples of the vehicle's own value (below). */
typedef struct def_param {
    const char *path;
    double lo, hi;      /* absolute bounds; NaN: lo_f/hi_f x the vehicle's value */
    double lo_f, hi_f;
} def_param;

static const def_param DEFAULTS[] = {
    {"front.spring.scale", 0.3, 3.0, 0, 0},
    {"front.spring.preload", NAN, NAN, 0.0, 4.0},
    {"centre.spring.scale", 0.3, 4.0, 0, 0},
    {"centre.spring.preload", NAN, NAN, 0.0, 4.0},
    {"rear.spring.scale", 0.3, 3.0, 0, 0},
    {"front.damper.scale", 0.2, 5.0, 0, 0},
    {"centre.damper.scale", 0.2, 5.0, 0, 0},
    {"rear.damper.scale", 0.2, 5.0, 0, 0},
    {"seat.damper.scale", 0.2, 5.0, 0, 0},
    {"drag.rail.mu", 0.002, 0.3, 0, 0},
    {"traction.scale", 0.3, 2.0, 0, 0},
};
#define NDEFAULTS (sizeof DEFAULTS / sizeof *DEFAULTS)

static const sr_param_info *find_info(const char *path)
{
    for (size_t i = 0;; i++) {
        const sr_param_info *pi = sr_vehicle_param_at(i);
        if (!pi || !strcmp(pi->path, path))
            return pi;
    }
}

/* Keep the start strictly inside the bounds (the transformation is open at
 * both ends): at least 2 % of the width from either. */
static double inside(double x, double lo, double hi)
{
    double m = 0.02 * (hi - lo);
    if (!(x >= lo + m))
        x = lo + m;
    if (x > hi - m)
        x = hi - m;
    return x;
}

static void default_bounds(const char *path, double value, double *lo, double *hi)
{
    for (size_t i = 0; i < NDEFAULTS; i++) {
        if (strcmp(DEFAULTS[i].path, path))
            continue;
        if (isnan(DEFAULTS[i].lo)) {
            double base = fabs(value) > 0 ? fabs(value) : 1.0;
            *lo = DEFAULTS[i].lo_f * base;
            *hi = DEFAULTS[i].hi_f * base;
        } else {
            *lo = DEFAULTS[i].lo;
            *hi = DEFAULTS[i].hi;
        }
        return;
    }
    double a = fabs(value) > 0 ? fabs(value) : 1.0;
    *lo = value >= 0 ? a / 3.0 : -3.0 * a;
    *hi = value >= 0 ? 3.0 * a : -a / 3.0;
}

static sr_status fill(const char *path, double lo, double hi, const sr_vehicle *v,
                      sr_cal_param *out, const char *text, sr_error *err)
{
    const sr_param_info *pi = find_info(path);
    /* a curve point ("<curve>.y.<i>") is not in the registry but settable */
    static const sr_param_info point = {"", "", "curve point", -INFINITY, INFINITY, false};
    double probe;
    sr_error perr;
    if (!pi && sr_vehicle_get(v, path, &probe, &perr) == SR_OK)
        pi = &point;
    if (!pi)
        return sr_error_set(err, SR_E_NOTFOUND, NULL, -1, -1,
                            "--param %s: unknown vehicle parameter '%s'", text, path);
    if (pi->curve)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "--param %s: '%s' is a curve; fit its scale or one point "
                            "(<curve>.y.<i>) instead", text, path);
    double value = NAN;
    sr_status st = sr_vehicle_get(v, path, &value, err);
    if (st != SR_OK)
        return st;
    if (isnan(lo)) {
        /* defaults are clamped to the admissible range; given bounds are checked */
        default_bounds(path, value, &lo, &hi);
        lo = fmax(lo, pi->min);
        hi = fmin(hi, pi->max);
    }
    if (!(lo < hi))
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "--param %s: LOW must be below HIGH (got %g:%g)", text, lo, hi);
    if (lo < pi->min || hi > pi->max)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "--param %s: bounds %g:%g outside the admissible range %g..%g of %s",
                            text, lo, hi, pi->min, pi->max, path);
    memset(out, 0, sizeof *out);
    snprintf(out->path, sizeof out->path, "%s", path);
    out->lo = lo;
    out->hi = hi;
    out->start = inside(value, lo, hi);
    out->value = out->start;
    out->sd = NAN;
    out->ci_lo = out->ci_hi = NAN;
    return SR_OK;
}

sr_status sr_cal_param_parse(const char *text, const sr_vehicle *v, sr_cal_param *out,
                             sr_error *err)
{
    char path[128];
    const char *eq = strchr(text, '=');
    size_t len = eq ? (size_t)(eq - text) : strlen(text);
    if (len == 0 || len >= sizeof path)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                            "--param '%s': expected PATH or PATH=LOW:HIGH", text);
    memcpy(path, text, len);
    path[len] = 0;
    double lo = NAN, hi = NAN;
    if (eq) {
        char *e1, *e2;
        lo = strtod(eq + 1, &e1);
        if (e1 == eq + 1 || *e1 != ':')
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "--param '%s': expected PATH=LOW:HIGH", text);
        hi = strtod(e1 + 1, &e2);
        if (e2 == e1 + 1 || *e2 || !isfinite(lo) || !isfinite(hi))
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "--param '%s': expected PATH=LOW:HIGH with finite numbers", text);
        if (!(lo < hi))
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                                "--param '%s': LOW must be below HIGH", text);
    }
    return fill(path, lo, hi, v, out, text, err);
}

size_t sr_cal_default_params(const sr_vehicle *v, sr_cal_param *out, size_t max)
{
    size_t n = 0;
    sr_error err;
    for (size_t i = 0; i < NDEFAULTS && n < max; i++)
        if (fill(DEFAULTS[i].path, NAN, NAN, v, &out[n], DEFAULTS[i].path, &err) == SR_OK)
            n++;
    return n;
}

double sr_cal_to_x(const sr_cal_param *p, double u)
{
    return p->lo + (p->hi - p->lo) / (1.0 + exp(-u));
}

double sr_cal_to_u(const sr_cal_param *p, double x)
{
    double s = (x - p->lo) / (p->hi - p->lo);
    if (s < 1e-12)
        s = 1e-12;
    if (s > 1 - 1e-12)
        s = 1 - 1e-12;
    return log(s / (1 - s));
}

double sr_cal_dxdu(const sr_cal_param *p, double u)
{
    double s = 1.0 / (1.0 + exp(-u));
    return (p->hi - p->lo) * s * (1 - s);
}
