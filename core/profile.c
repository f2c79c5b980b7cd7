/* profile.c — trail profiles: allocation, header entries, the CSV writer
 * (x_m,z_m, constant spacing, '#' header lines) and interpolation. The
 * readers are in profile_read.c (text) and profile_erd.c (ERD). */
#include "snowride/profile.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"

sr_status sr_profile_init(sr_profile *p, double x0, double dx, size_t n)
{
    memset(p, 0, sizeof *p);
    if (!(dx > 0) || !isfinite(dx) || !isfinite(x0))
        return SR_E_RANGE;
    p->z = calloc(n ? n : 1, sizeof *p->z);
    if (!p->z)
        return SR_E_NOMEM;
    p->x0 = x0;
    p->dx = dx;
    p->n = n;
    return SR_OK;
}

void sr_profile_free(sr_profile *p)
{
    if (!p)
        return;
    free(p->z);
    p->z = NULL;
    p->n = 0;
}

void sr_profile_set_meta(sr_profile *p, const char *key, const char *value)
{
    for (size_t i = 0; i < p->nmeta; i++)
        if (!strcmp(p->meta_key[i], key)) {
            snprintf(p->meta_value[i], sizeof p->meta_value[i], "%s", value);
            return;
        }
    if (p->nmeta == SR_PROFILE_MAX_META)
        return;
    snprintf(p->meta_key[p->nmeta], sizeof p->meta_key[0], "%s", key);
    snprintf(p->meta_value[p->nmeta], sizeof p->meta_value[0], "%s", value);
    p->nmeta++;
}

const char *sr_profile_get_meta(const sr_profile *p, const char *key)
{
    for (size_t i = 0; i < p->nmeta; i++)
        if (!strcmp(p->meta_key[i], key))
            return p->meta_value[i];
    return NULL;
}

sr_status sr_profile_write(const char *path, const sr_profile *p, bool force, sr_error *err)
{
    if (!p->z || p->n < 2 || !(p->dx > 0))
        return sr_error_set(err, SR_E_INVALID, path, -1, -1, "profile needs >= 2 points and dx > 0");
    sr_afile *a;
    sr_status s = sr_afile_open(path, force, &a, err);
    if (s != SR_OK)
        return s;
    FILE *f = sr_afile_stream(a);
    fprintf(f, "# format: snowride-profile 1\n");
    fprintf(f, "# spacing_m: %.10g\n", p->dx);
    fprintf(f, "# points: %zu\n", p->n);
    for (size_t i = 0; i < p->nmeta; i++)
        if (strcmp(p->meta_key[i], "format") && strcmp(p->meta_key[i], "spacing_m") &&
            strcmp(p->meta_key[i], "points"))
            fprintf(f, "# %s: %s\n", p->meta_key[i], p->meta_value[i]);
    fprintf(f, "x_m,z_m\n");
    for (size_t i = 0; i < p->n; i++) {
        if (!isfinite(p->z[i])) {
            sr_afile_abort(a);
            return sr_error_set(err, SR_E_NUMERIC, path, -1, -1, "elevation %zu is not finite", i);
        }
        fprintf(f, "%.10g,%.10g\n", p->x0 + p->dx * (double)i, p->z[i]);
    }
    return sr_afile_commit(a, err);
}

double sr_profile_z_at(const sr_profile *p, double x)
{
    double u = (x - p->x0) / p->dx;
    if (u <= 0)
        return p->z[0];
    if (u >= (double)(p->n - 1))
        return p->z[p->n - 1];
    size_t i = (size_t)u;
    double f = u - (double)i;
    return p->z[i] + f * (p->z[i + 1] - p->z[i]);
}

double sr_profile_slope_at(const sr_profile *p, double x)
{
    double u = (x - p->x0) / p->dx;
    if (u < 0 || u >= (double)(p->n - 1))
        return 0.0;
    size_t i = (size_t)u;
    return (p->z[i + 1] - p->z[i]) / p->dx;
}
