/* vcsv.c — numeric CSV tables (vcsv.h). */
#include "snowride/vcsv.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/text.h"

void sr_vcsv_free(sr_vcsv *t)
{
    for (size_t c = 0; c < SR_VCSV_MAX_COLS; c++)
        free(t->col[c]);
    memset(t, 0, sizeof *t);
}

sr_status sr_vcsv_read(const char *path, sr_vcsv *out, sr_error *err)
{
    memset(out, 0, sizeof *out);
    char *text = NULL;
    size_t size = 0;
    sr_status st = sr_read_file(path, &text, &size, err);
    if (st != SR_OK)
        return st;
    size_t cap = 0;
    long lineno = 0;
    bool header_done = false;
    char *save = NULL;
    for (char *line = strtok_r(text, "\n", &save); line; line = strtok_r(NULL, "\n", &save)) {
        lineno++;
        char *l = sr_trim(line);
        if (!*l || *l == '#')
            continue;
        /* split on commas (tabs and semicolons too) */
        char *fields[SR_VCSV_MAX_COLS + 1];
        size_t nf = 0;
        char *p = l;
        while (nf <= SR_VCSV_MAX_COLS) {
            char *sep = strpbrk(p, ",;\t");
            fields[nf++] = p;
            if (!sep)
                break;
            *sep = '\0';
            p = sep + 1;
        }
        if (nf > SR_VCSV_MAX_COLS) {
            free(text);
            sr_vcsv_free(out);
            return sr_error_set(err, SR_E_FORMAT, path, -1, lineno, "more than %d columns",
                                SR_VCSV_MAX_COLS);
        }
        double v[SR_VCSV_MAX_COLS];
        bool numeric = true;
        for (size_t i = 0; i < nf; i++) {
            char *f = sr_trim(fields[i]), *end = NULL;
            errno = 0;
            v[i] = strtod(f, &end);
            if (end == f || *sr_trim(end) != '\0')
                numeric = false;
            else if (!isfinite(v[i])) {
                free(text);
                sr_vcsv_free(out);
                return sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                    "field %zu is not a finite number", i + 1);
            }
        }
        if (!numeric) {
            if (!header_done && out->nrows == 0) {
                out->ncols = nf;
                for (size_t i = 0; i < nf; i++)
                    snprintf(out->names[i], sizeof out->names[i], "%s", sr_trim(fields[i]));
                header_done = true;
                continue;
            }
            free(text);
            sr_vcsv_free(out);
            return sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                "a field is not a number (expected %zu numbers)",
                                out->ncols ? out->ncols : nf);
        }
        header_done = true;
        if (out->ncols == 0)
            out->ncols = nf;
        if (nf != out->ncols) {
            free(text);
            sr_vcsv_free(out);
            return sr_error_set(err, SR_E_FORMAT, path, -1, lineno,
                                "%zu fields where the table has %zu columns", nf, out->ncols);
        }
        if (out->nrows == cap) {
            cap = cap ? 2 * cap : 256;
            for (size_t c = 0; c < out->ncols; c++) {
                double *n = realloc(out->col[c], cap * sizeof *n);
                if (!n) {
                    free(text);
                    sr_vcsv_free(out);
                    return sr_error_set(err, SR_E_NOMEM, path, -1, lineno, "table");
                }
                out->col[c] = n;
            }
        }
        for (size_t c = 0; c < out->ncols; c++)
            out->col[c][out->nrows] = v[c];
        out->nrows++;
    }
    free(text);
    if (out->nrows == 0) {
        sr_vcsv_free(out);
        return sr_error_set(err, SR_E_FORMAT, path, -1, -1, "no data rows");
    }
    return SR_OK;
}

int sr_vcsv_find(const sr_vcsv *t, const char *name)
{
    size_t n = strlen(name);
    for (size_t c = 0; c < t->ncols; c++)
        if (strncmp(t->names[c], name, n) == 0 &&
            (t->names[c][n] == '\0' || t->names[c][n] == '[' || t->names[c][n] == '(' ||
             t->names[c][n] == '_' || t->names[c][n] == ' '))
            return (int)c;
    return -1;
}
