/* profile_erd.c — ERD profile files (UMTRI ERDFILEV2.00, read by ProVAL and
 * RoadRuf; REFERENCE.md): write one channel in mm, read what that writes
 * and what road profilers write. Header: line 1 "ERDFILEV2.00"; line 2
 * comma-separated, field 1 channels, field 2 samples, field 6 sample
 * interval (fields 3, 4, 5, 7 are not documented where we looked: written
 * as a real LTPP file has them, -1, 1, 5, -1, and ignored on reading);
 * keyword lines (8-character key, value) until "END": TITLE, UNITSNAM
 * (8-character columns, one unit per channel), XUNITS, SCALEFAC (one factor
 * per channel, when present), DATE, others kept as header entries. Data:
 * text after END, one sample of every channel per row (commas or blanks);
 * binary data in a separate .bin is not read (said so). Elevation =
 * value * SCALEFAC * unit, in metres; spacing = interval * XUNITS. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "profile_internal.h"
#include "snowride/fsutil.h"
#include "snowride/profile.h"
#include "snowride/text.h"

#define ERD_MAX_CH 16
#define ERD_KEY 8

sr_status sr_profile_write_erd(const char *path, const sr_profile *p, const char *title, bool force,
                               sr_error *err)
{
    if (!p->z || p->n < 2)
        return sr_error_set(err, SR_E_INVALID, path, -1, -1, "profile needs >= 2 points");
    sr_afile *a;
    sr_status s = sr_afile_open(path, force, &a, err);
    if (s != SR_OK)
        return s;
    FILE *f = sr_afile_stream(a);
    fprintf(f, "ERDFILEV2.00\n");
    fprintf(f, "%7d,%7zu,%7d,%7d,%7d,%13.4f,%7d,\n", 1, p->n, -1, 1, 5, p->dx, -1);
    fprintf(f, "TITLE   %s\n", title ? title : "snowride profile");
    fprintf(f, "UNITSNAMmm      \n");
    fprintf(f, "XUNITS  m\n");
    fprintf(f, "DATE    \n\nEND\n");
    for (size_t i = 0; i < p->n; i++)
        fprintf(f, "%.4f\n", p->z[i] * 1e3);
    return sr_afile_commit(a, err);
}

typedef struct {
    long nch, nsamp;
    double interval, xunit;
    double unit[ERD_MAX_CH], scale[ERD_MAX_CH];
} erd_header;

/* Line 2: comma-separated numbers. */
static sr_status erd_line2(const char *path, char *l, erd_header *h, sr_error *err)
{
    double v[8] = {0};
    int n = 0;
    for (char *tok = strtok(l, ","); tok && n < 8; tok = strtok(NULL, ",")) {
        char *t = sr_trim(tok);
        if (!*t)
            continue;
        if (sr_profile_parse_num_(t, &v[n], NULL))
            return sr_error_set(err, SR_E_FORMAT, path, -1, 2, "ERD line 2: '%s' is not a number", t);
        n++;
    }
    if (n < 6)
        return sr_error_set(err, SR_E_FORMAT, path, -1, 2,
                            "ERD line 2 has %d fields (need channels, samples, ..., interval)", n);
    h->nch = (long)v[0];
    h->nsamp = (long)v[1];
    h->interval = v[5];
    if (h->nch < 1 || h->nch > ERD_MAX_CH || v[0] != (double)h->nch)
        return sr_error_set(err, SR_E_FORMAT, path, -1, 2, "ERD: %g channels (need 1..%d)", v[0],
                            ERD_MAX_CH);
    if (!(h->interval > 0) || !isfinite(h->interval))
        return sr_error_set(err, SR_E_FORMAT, path, -1, 2, "ERD: sample interval %g must be > 0",
                            h->interval);
    return SR_OK;
}

/* One keyword line of the header. */
static sr_status erd_keyword(const char *path, int64_t lineno, char *l, erd_header *h,
                             sr_profile *p, sr_error *err)
{
    char key[ERD_KEY + 1];
    size_t kl = strlen(l) < ERD_KEY ? strlen(l) : ERD_KEY;
    memcpy(key, l, kl);
    key[kl] = '\0';
    char *k = sr_trim(key), *val = l + kl;
    if (!strcmp(k, "UNITSNAM")) {
        for (long c = 0; c < h->nch; c++) {
            char u[ERD_KEY + 1] = "";
            if (strlen(val) > (size_t)(c * ERD_KEY))
                snprintf(u, sizeof u, "%.8s", val + c * ERD_KEY);
            char *ut = sr_trim(u);
            h->unit[c] = *ut ? sr_profile_unit_factor_(ut) : 1.0;
            if (!(h->unit[c] > 0))
                return sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                    "ERD: unknown unit '%s' of channel %ld", ut, c + 1);
        }
    } else if (!strcmp(k, "XUNITS")) {
        char *ut = sr_trim(val);
        h->xunit = *ut ? sr_profile_unit_factor_(ut) : 1.0;
        if (!(h->xunit > 0))
            return sr_error_set(err, SR_E_FORMAT, path, -1, lineno, "ERD: unknown XUNITS '%s'", ut);
    } else if (!strcmp(k, "SCALEFAC")) {
        char *s = val;
        for (long c = 0; c < h->nch; c++) {
            char *end;
            double f = strtod(s, &end);
            if (end == s || !isfinite(f) || f == 0.0)
                return sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                    "ERD: SCALEFAC needs %ld non-zero numbers", h->nch);
            h->scale[c] = f;
            s = end;
            while (*s == ',' || isspace((unsigned char)*s))
                s++;
        }
    } else if (*k) {
        char lower[ERD_KEY + 1];
        size_t i = 0;
        for (; k[i]; i++)
            lower[i] = (char)tolower((unsigned char)k[i]);
        lower[i] = '\0';
        sr_profile_set_meta(p, lower, sr_trim(val));
    }
    return SR_OK;
}

/* The data after END: nch values per sample. */
static sr_status erd_data(const char *path, char *s, int64_t lineno, const erd_header *h,
                          int channel, sr_profile *p, sr_error *err)
{
    size_t cap = h->nsamp > 0 ? (size_t)h->nsamp : 1024, n = 0, k = 0;
    double *z = malloc(cap * sizeof *z);
    if (!z)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory");
    while (*s) {
        while (*s == ',' || isspace((unsigned char)*s)) {
            if (*s == '\n')
                lineno++;
            s++;
        }
        if (!*s)
            break;
        char *end;
        double v = strtod(s, &end);
        if (end == s || !isfinite(v) || (*end && *end != ',' && !isspace((unsigned char)*end))) {
            free(z);
            return sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                "ERD data: '%.20s' is not a finite number", s);
        }
        if ((long)(k % (size_t)h->nch) == channel - 1) {
            if (n == cap) {
                double *nz = realloc(z, 2 * cap * sizeof *z);
                if (!nz) {
                    free(z);
                    return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "out of memory");
                }
                z = nz;
                cap *= 2;
            }
            z[n++] = v * h->scale[channel - 1] * h->unit[channel - 1];
        }
        k++;
        s = end;
    }
    sr_status st = SR_OK;
    if (k == 0)
        st = sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                          "ERD: no data after END (binary data in a .bin file is not read)");
    else if (k % (size_t)h->nch || (h->nsamp > 0 && k != (size_t)h->nsamp * (size_t)h->nch))
        st = sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                          "ERD: %zu values after END; the header says %ld samples of %ld channels",
                          k, h->nsamp, h->nch);
    else if (n < 2)
        st = sr_error_set(err, SR_E_FORMAT, path, -1, lineno, "ERD: a profile needs two samples");
    if (st != SR_OK) {
        free(z);
        return st;
    }
    p->x0 = 0.0;
    p->dx = h->interval * h->xunit;
    p->n = n;
    p->z = z;
    return SR_OK;
}

sr_status sr_profile_read_erd_text_(const char *path, char *text, const sr_profile_read_opts *o,
                                    sr_profile *p, sr_error *err)
{
    erd_header h;
    memset(&h, 0, sizeof h);
    h.xunit = 1.0;
    for (int c = 0; c < ERD_MAX_CH; c++)
        h.unit[c] = h.scale[c] = 1.0;
    char *line = text;
    int64_t lineno = 0;
    sr_status s = SR_OK;
    bool ended = false;
    while (s == SR_OK && line && *line && !ended) {
        char *next = strchr(line, '\n');
        if (next)
            *next++ = '\0';
        lineno++;
        size_t len = strlen(line);
        if (len && line[len - 1] == '\r')
            line[len - 1] = '\0';
        if (lineno == 2)
            s = erd_line2(path, line, &h, err);
        else if (lineno > 2 && !strcmp(sr_trim(line), "END"))
            ended = true;
        else if (lineno > 2)
            s = erd_keyword(path, lineno, line, &h, p, err);
        line = next;
    }
    if (s == SR_OK && !ended)
        s = sr_error_set(err, SR_E_FORMAT, path, -1, lineno, "ERD: no END line closes the header");
    int ch = o->erd_channel > 0 ? o->erd_channel : 1;
    if (s == SR_OK && ch > h.nch)
        s = sr_error_set(err, SR_E_INVALID, path, -1, -1, "ERD: channel %d asked, the file has %ld",
                         ch, h.nch);
    if (s == SR_OK)
        s = erd_data(path, line ? line : (char *)"", lineno + 1, &h, ch, p, err);
    if (s == SR_OK)
        sr_profile_set_meta(p, "format", "ERD");
    return s;
}
