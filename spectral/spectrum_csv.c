/* spectrum_csv.c — read and write the Spectra CSV (spectrum_csv.h). */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/fsutil.h"
#include "snowride/spectrum_csv.h"
#include "snowride/text.h"

sr_status sr_spectrum_init(sr_spectrum *s, size_t n, const char *names, sr_error *err)
{
    memset(s, 0, sizeof *s);
    const char *p = names;
    while (p && *p) {
        if (s->ncols == SR_SPECTRUM_MAX_COLS) {
            sr_spectrum_free(s);
            return sr_error_set(err, SR_E_RANGE, NULL, -1, -1, "more than %d columns in '%s'",
                                SR_SPECTRUM_MAX_COLS, names);
        }
        size_t len = strcspn(p, ",");
        if (len == 0 || len >= sizeof s->name[0]) {
            sr_spectrum_free(s);
            return sr_error_set(err, SR_E_FORMAT, NULL, -1, -1, "bad column name list '%s'", names);
        }
        memcpy(s->name[s->ncols], p, len);
        s->name[s->ncols][len] = '\0';
        s->col[s->ncols] = calloc(n ? n : 1, sizeof(double));
        if (!s->col[s->ncols]) {
            sr_spectrum_free(s);
            return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "spectrum of %zu rows", n);
        }
        s->ncols++;
        p += len;
        if (*p == ',')
            p++;
    }
    s->n = n;
    return SR_OK;
}

void sr_spectrum_free(sr_spectrum *s)
{
    if (!s)
        return;
    for (size_t j = 0; j < SR_SPECTRUM_MAX_COLS; j++)
        free(s->col[j]);
    memset(s, 0, sizeof *s);
}

void sr_spectrum_set_meta(sr_spectrum *s, const char *key, const char *fmt, ...)
{
    size_t i = 0;
    while (i < s->nmeta && strcmp(s->meta_key[i], key) != 0)
        i++;
    if (i == s->nmeta) {
        if (s->nmeta == SR_SPECTRUM_MAX_META)
            return;
        s->nmeta++;
        snprintf(s->meta_key[i], sizeof s->meta_key[i], "%s", key);
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->meta_value[i], sizeof s->meta_value[i], fmt, ap);
    va_end(ap);
}

const char *sr_spectrum_get_meta(const sr_spectrum *s, const char *key)
{
    for (size_t i = 0; i < s->nmeta; i++)
        if (strcmp(s->meta_key[i], key) == 0)
            return s->meta_value[i];
    return NULL;
}

double *sr_spectrum_column(const sr_spectrum *s, const char *name)
{
    for (size_t j = 0; j < s->ncols; j++)
        if (strcmp(s->name[j], name) == 0)
            return s->col[j];
    return NULL;
}

sr_status sr_spectrum_read(const char *path, sr_spectrum *s, sr_error *err)
{
    memset(s, 0, sizeof *s);
    char *text = NULL;
    size_t size = 0;
    sr_status st = sr_read_file(path, &text, &size, err);
    if (st != SR_OK)
        return st;
    st = sr_spectrum_parse(path, text, size, s, err);
    free(text);
    return st;
}

sr_status sr_spectrum_parse(const char *path, const char *data, size_t size, sr_spectrum *s,
                            sr_error *err)
{
    memset(s, 0, sizeof *s);
    sr_status st = SR_OK;
    char *text = malloc(size + 1);
    if (!text)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "copy of %zu bytes", size);
    memcpy(text, data, size);
    text[size] = '\0';
    for (size_t i = 0; i < size; i++)
        if (text[i] == '\0')
            text[i] = ' ';   /* an embedded NUL is just a bad character, not the end */
    /* Count data lines for the allocation. */
    size_t rows_cap = 1;
    for (size_t i = 0; i < size; i++)
        rows_cap += text[i] == '\n';
    sr_spectrum meta;
    memset(&meta, 0, sizeof meta);
    char *line = text;
    int64_t lineno = 0;
    bool have_names = false;
    size_t row = 0;
    while (line && st == SR_OK) {
        char *nl = strchr(line, '\n');
        if (nl)
            *nl = '\0';
        lineno++;
        char *t = sr_trim(line);
        if (*t == '#') {
            char *colon = strchr(t, ':');
            if (colon && !have_names) {
                *colon = '\0';
                char *k = sr_trim(t + 1), *v = sr_trim(colon + 1);
                sr_spectrum_set_meta(&meta, k, "%s", v);
            }
        } else if (*t) {
            if (!have_names) {
                st = sr_spectrum_init(s, rows_cap, t, err);
                if (st != SR_OK) {
                    st = sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                      "bad column-name line '%s' (expected e.g. freq,psd)", t);
                    break;
                }
                if (strcmp(s->name[0], "freq") != 0 || s->ncols < 2) {
                    st = sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                      "first column must be 'freq' followed by at least one "
                                      "spectrum column (got '%s')", t);
                    break;
                }
                have_names = true;
            } else {
                char *p = t;
                for (size_t j = 0; j < s->ncols; j++) {
                    errno = 0;
                    char *end;
                    double v = strtod(p, &end);
                    if (end == p || errno == ERANGE || !isfinite(v)) {
                        st = sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                          "column %zu (%s): expected a finite number at '%.40s'",
                                          j + 1, s->name[j], p);
                        break;
                    }
                    s->col[j][row] = v;
                    p = end;
                    while (*p == ' ' || *p == '\t')
                        p++;
                    if (j + 1 < s->ncols) {
                        if (*p != ',') {
                            st = sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                              "expected %zu comma-separated values", s->ncols);
                            break;
                        }
                        p++;
                    } else if (*p) {
                        st = sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                          "extra text '%.40s' after %zu values", p, s->ncols);
                    }
                }
                if (st == SR_OK && row > 0 && !(s->col[0][row] > s->col[0][row - 1]))
                    st = sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                      "frequency %g not above the previous row's %g",
                                      s->col[0][row], s->col[0][row - 1]);
                row++;
            }
        }
        line = nl ? nl + 1 : NULL;
    }
    free(text);
    if (st == SR_OK && !have_names)
        st = sr_error_set(err, SR_E_FORMAT, path, -1, -1, "no column-name line (expected freq,psd)");
    if (st == SR_OK && row < 2)
        st = sr_error_set(err, SR_E_FORMAT, path, -1, -1, "fewer than 2 data rows (got %zu)", row);
    if (st != SR_OK) {
        sr_spectrum_free(s);
        return st;
    }
    s->n = row;
    s->nmeta = meta.nmeta;
    memcpy(s->meta_key, meta.meta_key, sizeof meta.meta_key);
    memcpy(s->meta_value, meta.meta_value, sizeof meta.meta_value);
    return SR_OK;
}

static void emit(FILE *fp, const sr_spectrum *s)
{
    for (size_t i = 0; i < s->nmeta; i++)
        fprintf(fp, "# %s: %s\n", s->meta_key[i], s->meta_value[i]);
    for (size_t j = 0; j < s->ncols; j++)
        fprintf(fp, "%s%s", j ? "," : "", s->name[j]);
    fputc('\n', fp);
    for (size_t i = 0; i < s->n; i++) {
        for (size_t j = 0; j < s->ncols; j++)
            fprintf(fp, "%s%.12g", j ? "," : "", s->col[j][i]);
        fputc('\n', fp);
    }
}

sr_status sr_spectrum_write(const char *path, const sr_spectrum *s, bool force, sr_error *err)
{
    if (strcmp(path, "-") == 0) {
        emit(stdout, s);
        return fflush(stdout) == 0 ? SR_OK
                                   : sr_error_set(err, SR_E_IO, "<stdout>", -1, -1, "write failed");
    }
    sr_afile *f = NULL;
    sr_status st = sr_afile_open(path, force, &f, err);
    if (st != SR_OK)
        return st;
    emit(sr_afile_stream(f), s);
    return sr_afile_commit(f, err);
}
