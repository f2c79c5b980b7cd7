/* survey.c — survey CSV reader/writer (seed §2.4.2; format in survey.h). */
#include "snowride/survey.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/fsutil.h"
#include "snowride/text.h"

#define DEG (M_PI / 180.0)

void sr_survey_init(sr_survey *s)
{
    memset(s, 0, sizeof *s);
    s->length = s->sigma = s->incl_start = s->incl_end = NAN;
}

void sr_survey_free(sr_survey *s)
{
    if (!s)
        return;
    free(s->x);
    free(s->z);
    s->x = s->z = NULL;
    s->n = 0;
}

double sr_survey_default_sigma(const sr_survey *s)
{
    if (isfinite(s->sigma) && s->sigma > 0)
        return s->sigma;
    return !strcmp(s->method, "string-line") ? 0.001 : 0.002;
}

double sr_survey_length(const sr_survey *s)
{
    if (isfinite(s->length))
        return s->length;
    return s->n ? s->x[s->n - 1] : NAN;
}

sr_status sr_survey_set(sr_survey *s, const double *x, const double *z, size_t n, sr_error *err)
{
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i]) || !isfinite(z[i]))
            return sr_error_set(err, SR_E_FORMAT, NULL, -1, -1, "survey point %zu not finite", i);
        if (i && !(x[i] > x[i - 1]))
            return sr_error_set(err, SR_E_FORMAT, NULL, -1, -1,
                                "survey x must increase strictly (point %zu: %g after %g)", i,
                                x[i], x[i - 1]);
    }
    double *nx = malloc((n ? n : 1) * sizeof *nx), *nz = malloc((n ? n : 1) * sizeof *nz);
    if (!nx || !nz) {
        free(nx), free(nz);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "out of memory");
    }
    memcpy(nx, x, n * sizeof *nx);
    memcpy(nz, z, n * sizeof *nz);
    sr_survey_free(s);
    s->x = nx;
    s->z = nz;
    s->n = n;
    return SR_OK;
}

static bool parse_num(const char *t, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(t, &end);
    return end != t && *sr_trim(end) == '\0' && errno == 0 && isfinite(*v);
}

/* Levenshtein distance of two short keys, case-insensitive (capped at 9). */
static int key_distance(const char *a, const char *b)
{
    size_t na = strlen(a), nb = strlen(b);
    if (na > 40 || nb > 40)
        return 9;
    int d[41][41];
    for (size_t i = 0; i <= na; i++)
        d[i][0] = (int)i;
    for (size_t j = 0; j <= nb; j++)
        d[0][j] = (int)j;
    for (size_t i = 1; i <= na; i++)
        for (size_t j = 1; j <= nb; j++) {
            int c = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int v = d[i - 1][j - 1] + c;
            if (d[i - 1][j] + 1 < v)
                v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v)
                v = d[i][j - 1] + 1;
            d[i][j] = v;
        }
    return d[na][nb] > 9 ? 9 : d[na][nb];
}

static const char *const known_keys[] = {"method", "segment", "segment_length_m", "sigma_m",
                                         "inclination_start_deg", "inclination_end_deg"};

/* A header key that is no known key but looks like a misspelt one (issue
 * 15): one word, and either within two edits of a known key or a known
 * key's stem (sigma for sigma_m, inclination_start for ..._deg). Free
 * comment lines ("# levelled by: A. Smith") are not keys. */
static const char *misspelt_key(const char *key)
{
    for (const char *c = key; *c; c++)
        if (!(isalnum((unsigned char)*c) || *c == '_' || *c == '-'))
            return NULL;
    for (size_t i = 0; i < sizeof known_keys / sizeof known_keys[0]; i++) {
        size_t n = strlen(key);
        if (key_distance(key, known_keys[i]) <= 2 ||
            (n >= 4 && !strncmp(known_keys[i], key, n) && known_keys[i][n] == '_'))
            return known_keys[i];
    }
    return NULL;
}

static sr_status header_line(sr_survey *s, char *p, const char *path, int64_t line, sr_error *err)
{
    char *colon = strchr(p, ':');
    if (!colon)
        return SR_OK;
    *colon = '\0';
    char *key = sr_trim(p), *val = sr_trim(colon + 1);
    double v;
    /* ranges: a segment is metres to a kilometre or so; a point error is
     * positive and below a metre; an inclination within +-90 deg */
    struct { const char *k; double *dst; double scale, lo, hi; } nums[] = {
        {"segment_length_m", &s->length, 1.0, 1e-3, 1e5},
        {"sigma_m", &s->sigma, 1.0, 1e-9, 1.0},
        {"inclination_start_deg", &s->incl_start, DEG, -90, 90},
        {"inclination_end_deg", &s->incl_end, DEG, -90, 90},
    };
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; i++)
        if (!strcmp(key, nums[i].k)) {
            if (!parse_num(val, &v))
                return sr_error_set(err, SR_E_FORMAT, path, -1, line,
                                    "header \"%s\": \"%s\" is not a number", key, val);
            if (!(v >= nums[i].lo && v <= nums[i].hi))
                return sr_error_set(err, SR_E_RANGE, path, -1, line,
                                    "header \"%s\": %g is outside [%g, %g]", key, v, nums[i].lo,
                                    nums[i].hi);
            *nums[i].dst = v * nums[i].scale;
            return SR_OK;
        }
    if (!strcmp(key, "method")) {
        if (strcmp(val, "water-level") && strcmp(val, "string-line"))
            return sr_error_set(err, SR_E_FORMAT, path, -1, line,
                                "header \"method\": \"%s\"; expected water-level or string-line",
                                val);
        snprintf(s->method, sizeof s->method, "%s", val);
    } else if (!strcmp(key, "segment")) {
        snprintf(s->segment, sizeof s->segment, "%s", val);
    } else {
        const char *near = misspelt_key(key);
        if (near)
            return sr_error_set(err, SR_E_FORMAT, path, -1, line,
                                "header key \"%s\" is not known; did you mean \"%s\"? (free "
                                "comments are lines without a one-word key before a colon)",
                                key, near);
    }
    return SR_OK;
}

sr_status sr_survey_read(const char *path, sr_survey *s, sr_error *err)
{
    sr_survey_init(s);
    char *text = NULL;
    size_t size = 0;
    sr_status st = sr_read_file(path, &text, &size, err);
    if (st)
        return st;
    size_t cap = 64, n = 0;
    double *x = malloc(cap * sizeof *x), *z = malloc(cap * sizeof *z);
    bool header_seen = false;
    int64_t line = 0;
    st = (x && z) ? SR_OK : sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory");
    for (char *p = text; !st && p && *p;) {
        char *nl = strchr(p, '\n');
        if (nl)
            *nl = '\0';
        line++;
        char *t = sr_trim(p);
        p = nl ? nl + 1 : NULL;
        if (*t == '\0')
            continue;
        if (*t == '#') {
            st = header_line(s, t + 1, path, line, err);
            continue;
        }
        if (!header_seen) {
            if (strcmp(t, "x_m,z_m") != 0)
                st = sr_error_set(err, SR_E_FORMAT, path, -1, line,
                                  "expected the column header \"x_m,z_m\", found \"%s\"", t);
            header_seen = true;
            continue;
        }
        char *comma = strchr(t, ',');
        double xv, zv;
        if (!comma) {
            st = sr_error_set(err, SR_E_FORMAT, path, -1, line, "expected \"x,z\", found \"%s\"",
                              t);
            break;
        }
        *comma = '\0';
        if (!parse_num(t, &xv) || !parse_num(comma + 1, &zv)) {
            st = sr_error_set(err, SR_E_FORMAT, path, -1, line, "x or z is not a finite number");
            break;
        }
        if (n && !(xv > x[n - 1])) {
            st = sr_error_set(err, SR_E_FORMAT, path, -1, line,
                              "x = %g does not increase (previous %g)", xv, x[n - 1]);
            break;
        }
        if (n == cap) {
            cap *= 2;
            double *nx = realloc(x, cap * sizeof *x);
            if (nx)
                x = nx;
            double *nz = realloc(z, cap * sizeof *z);
            if (nz)
                z = nz;
            if (!nx || !nz) {
                st = sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory");
                break;
            }
        }
        x[n] = xv;
        z[n] = zv;
        n++;
    }
    free(text);
    if (!st && !header_seen)
        st = sr_error_set(err, SR_E_FORMAT, path, -1, line, "no \"x_m,z_m\" header and no points");
    if (!st && isfinite(s->sigma) && !(s->sigma > 0))
        st = sr_error_set(err, SR_E_RANGE, path, -1, -1, "sigma_m must be > 0");
    if (st) {
        free(x), free(z);
        return st;
    }
    s->x = x;
    s->z = z;
    s->n = n;
    return SR_OK;
}

sr_status sr_survey_write(const char *path, const sr_survey *s, bool force, sr_error *err)
{
    sr_afile *f;
    sr_status st = sr_afile_open(path, force, &f, err);
    if (st)
        return st;
    FILE *o = sr_afile_stream(f);
    fprintf(o, "# snowride survey\n");
    if (s->method[0])
        fprintf(o, "# method: %s\n", s->method);
    if (s->segment[0])
        fprintf(o, "# segment: %s\n", s->segment);
    if (isfinite(s->length))
        fprintf(o, "# segment_length_m: %.17g\n", s->length);
    if (isfinite(s->sigma))
        fprintf(o, "# sigma_m: %.17g\n", s->sigma);
    if (isfinite(s->incl_start))
        fprintf(o, "# inclination_start_deg: %.17g\n", s->incl_start / DEG);
    if (isfinite(s->incl_end))
        fprintf(o, "# inclination_end_deg: %.17g\n", s->incl_end / DEG);
    fprintf(o, "x_m,z_m\n");
    for (size_t i = 0; i < s->n; i++)
        fprintf(o, "%.6f,%.6f\n", s->x[i], s->z[i]);
    if (ferror(o)) {
        sr_afile_abort(f);
        return sr_error_set(err, SR_E_IO, path, -1, -1, "write failed");
    }
    return sr_afile_commit(f, err);
}
