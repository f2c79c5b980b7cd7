/* resample.c — linear interpolation and resampling to constant spacing
 * (profiles at 0.05 m, seed §2.5.1; series on distance for validation). */
#include <math.h>
#include <stddef.h>

#include "snowride/numerics.h"

size_t sr_bracket(const double *x, size_t n, double xq)
{
    size_t lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (x[mid] <= xq)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

static double interp_one(const double *x, const double *y, size_t n, double xq, sr_extrap ex)
{
    if (n == 1)
        return y[0];
    if (xq < x[0] || xq > x[n - 1]) {
        if (ex == SR_EXTRAP_NAN)
            return NAN;
        if (ex == SR_EXTRAP_CLAMP)
            return xq < x[0] ? y[0] : y[n - 1];
    }
    size_t i = sr_bracket(x, n, xq);
    double t = (xq - x[i]) / (x[i + 1] - x[i]);
    return y[i] + t * (y[i + 1] - y[i]);
}

double sr_interp1(const double *x, const double *y, size_t n, double xq)
{
    return n ? interp_one(x, y, n, xq, SR_EXTRAP_CLAMP) : NAN;
}

static sr_status check_increasing(const double *x, size_t n, sr_error *err)
{
    if (n == 0)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "interpolation needs at least one point");
    for (size_t i = 1; i < n; i++)
        if (!(x[i] > x[i - 1]))
            return sr_error_set(err, SR_E_FORMAT, NULL, (int64_t)i, -1,
                                "abscissa must increase strictly: x[%zu] = %.9g after %.9g", i, x[i], x[i - 1]);
    return SR_OK;
}

sr_status sr_interp_linear(const double *x, const double *y, size_t n, const double *xq, size_t nq,
                           sr_extrap ex, double *out, sr_error *err)
{
    sr_status s = check_increasing(x, n, err);
    if (s != SR_OK)
        return s;
    for (size_t k = 0; k < nq; k++)
        out[k] = interp_one(x, y, n, xq[k], ex);
    return SR_OK;
}

sr_status sr_resample_uniform(const double *x, const double *y, size_t n, double x0, double dx, size_t nq,
                              sr_extrap ex, double *out, sr_error *err)
{
    sr_status s = check_increasing(x, n, err);
    if (s != SR_OK)
        return s;
    for (size_t k = 0; k < nq; k++)
        out[k] = interp_one(x, y, n, x0 + dx * (double)k, ex);
    return SR_OK;
}
