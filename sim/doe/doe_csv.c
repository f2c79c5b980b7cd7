/* doe_csv.c — design.csv and results.csv of a study (docs/sim/doe.md): the
 * design matrix in natural and coded units (eq. 5.1) with the design's
 * description in '#' header lines, so `doe collect` can rebuild the study
 * from the file alone. Written atomically (core fsutil.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe_io.h"
#include "snowride/fsutil.h"

static const char *kind_name(sr_doe_point_kind k)
{
    switch (k) {
    case SR_DOE_PT_FACTORIAL: return "factorial";
    case SR_DOE_PT_AXIAL: return "axial";
    case SR_DOE_PT_CENTRE: return "centre";
    case SR_DOE_PT_OTHER: return "other";
    }
    return "other";
}

void sr_doe_generators_text(const sr_doe_design *d, char *buf, size_t size)
{
    size_t o = 0, b = d->k - (size_t)(d->p > 0 ? d->p : 0);
    buf[0] = '\0';
    for (int g = 0; g < d->p && o < size; g++) {
        char w[32];
        int n = snprintf(buf + o, size - o, "%s%c=%s", g ? " " : "", sr_doe_letter(b + (size_t)g),
                         sr_doe_effect_name(d->gen[g], w, sizeof w));
        if (n < 0)
            break;
        o += (size_t)n;
    }
}

/* Shortest of %.15g / %.17g that reads back exactly. */
static void exact(FILE *f, double v)
{
    char b[40];
    snprintf(b, sizeof b, "%.15g", v);
    if (strtod(b, NULL) != v)
        snprintf(b, sizeof b, "%.17g", v);
    fputs(b, f);
}

static void write_header(FILE *f, const sr_doe_factors *fs, const sr_doe_design *d)
{
    char gen[256];
    sr_doe_generators_text(d, gen, sizeof gen);
    fprintf(f, "# snowride doe design (docs/sim/doe.md)\n# design: %s\n# p: %d\n", d->name, d->p);
    if (d->p > 0)
        fprintf(f, "# generators: %s\n", gen);
    if (d->alpha > 0) {
        fprintf(f, "# alpha: ");
        exact(f, d->alpha);
        fputc('\n', f);
    }
    for (size_t j = 0; j < fs->k; j++) {
        fprintf(f, "# factor: %c %s %s ", sr_doe_letter(j), fs->f[j].name, fs->f[j].path);
        exact(f, fs->f[j].low);
        fputc(' ', f);
        exact(f, fs->f[j].high);
        fputc('\n', f);
    }
}

static void write_row(FILE *f, const sr_doe_factors *fs, const sr_doe_design *d, size_t i)
{
    fprintf(f, "%zu,%s", i + 1, kind_name(d->kind[i]));
    for (size_t j = 0; j < d->k; j++)
        fprintf(f, ",%.10g", sr_doe_natural(&fs->f[j], d->x[i * d->k + j]));
    for (size_t j = 0; j < d->k; j++) {
        fputc(',', f);
        exact(f, d->x[i * d->k + j]);
    }
}

static void write_columns(FILE *f, const sr_doe_factors *fs)
{
    fprintf(f, "run,kind");
    for (size_t j = 0; j < fs->k; j++)
        fprintf(f, ",%s", fs->f[j].name);
    for (size_t j = 0; j < fs->k; j++)
        fprintf(f, ",x_%c", sr_doe_letter(j));
}

sr_status sr_doe_design_write(const char *path, const sr_doe_factors *fs, const sr_doe_design *d,
                              bool force, sr_error *err)
{
    sr_afile *af;
    sr_status s = sr_afile_open(path, force, &af, err);
    if (s)
        return s;
    FILE *f = sr_afile_stream(af);
    write_header(f, fs, d);
    write_columns(f, fs);
    fputc('\n', f);
    for (size_t i = 0; i < d->n; i++) {
        write_row(f, fs, d, i);
        fputc('\n', f);
    }
    return sr_afile_commit(af, err);
}

/* Quote a message for CSV (double the quotes). */
static void write_quoted(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s == '\n' ? ' ' : *s, f);
    }
    fputc('"', f);
}

sr_status sr_doe_results_write(const char *path, const sr_doe_factors *fs,
                               const sr_doe_design *d, const sr_doe_outcome *out,
                               const char *response_name, bool force, sr_error *err)
{
    sr_afile *af;
    sr_status s = sr_afile_open(path, force, &af, err);
    if (s)
        return s;
    FILE *f = sr_afile_stream(af);
    write_header(f, fs, d);
    fprintf(f, "# response: %s\n", response_name);
    write_columns(f, fs);
    fprintf(f, ",response,status,seconds,message\n");
    for (size_t i = 0; i < d->n; i++) {
        write_row(f, fs, d, i);
        if (isfinite(out[i].y))
            fprintf(f, ",%.10g", out[i].y);
        else
            fprintf(f, ",nan");
        fprintf(f, ",%s,%.4f,", out[i].status ? "failed" : "ok", out[i].seconds);
        write_quoted(f, out[i].message);
        fputc('\n', f);
    }
    return sr_afile_commit(af, err);
}

static sr_status bad(sr_error *err, const char *path, long line, const char *what)
{
    return sr_error_set(err, SR_E_FORMAT, path, -1, line, "%s", what);
}

sr_status sr_doe_design_read(const char *path, sr_doe_factors *fs, sr_doe_design *d,
                             sr_error *err)
{
    char *text;
    size_t size;
    sr_status s = sr_read_file(path, &text, &size, err);
    if (s)
        return s;
    s = sr_doe_design_parse(path, text, size, fs, d, err);
    free(text);
    return s;
}

/* The design's '#' header lines; unknown comments are ignored. */
typedef struct design_header {
    char name[64], gens[256];
    int p;
    double alpha;
} design_header;

/* One '#' line: the design name, p, generators, alpha, or a factor (which
 * must come before the column line, since it fixes the row width). */
static sr_status parse_comment(const char *ln, const char *path, long line, bool columns, design_header *h,
                               sr_doe_factors *fs, sr_error *err)
{
    char a[64], b2[64], c[200];
    double lo, hi;
    if (!strncmp(ln, "# design: ", 10))
        snprintf(h->name, sizeof h->name, "%s", ln + 10);
    else if (!strncmp(ln, "# p: ", 5)) {
        char *end;
        long v = strtol(ln + 5, &end, 10);
        h->p = (*end || v < -1 || v > 12) ? -2 : (int)v; /* -2: checked below */
    }
    else if (!strncmp(ln, "# generators: ", 14))
        snprintf(h->gens, sizeof h->gens, "%s", ln + 14);
    else if (!strncmp(ln, "# alpha: ", 9))
        h->alpha = strtod(ln + 9, NULL);
    else if (!strncmp(ln, "# factor: ", 10)) {
        if (columns) /* the row width is fixed by then */
            return bad(err, path, line, "'# factor:' lines must precede the column line");
        if (sscanf(ln + 10, "%63s %63s %199s %lf %lf", a, b2, c, &lo, &hi) != 5)
            return bad(err, path, line, "factor line: expected LETTER NAME PATH LOW HIGH");
        sr_status s = sr_doe_factors_add(fs, b2, c, lo, hi, err);
        if (s) {
            if (err) {
                snprintf(err->file, sizeof err->file, "%s", path);
                err->line = line;
            }
            return s;
        }
    }
    return SR_OK;
}

/* Row storage doubles when full; on failure both buffers are freed. */
static sr_status grow_rows(double **x, sr_doe_point_kind **kinds, size_t *cap, size_t k, const char *path,
                           long line, sr_error *err)
{
    *cap = *cap ? 2 * *cap : 64;
    double *nx = realloc(*x, *cap * k * sizeof **x);
    sr_doe_point_kind *nk = realloc(*kinds, *cap * sizeof **kinds);
    if (!nx || !nk) {
        free(nx ? nx : *x);
        free(nk ? nk : *kinds);
        *x = NULL;
        *kinds = NULL;
        return sr_error_set(err, SR_E_NOMEM, path, -1, line, "design rows");
    }
    *x = nx;
    *kinds = nk;
    return SR_OK;
}

/* One design row. Fields: run, kind, k natural, k coded (then anything);
 * only the kind and the coded values are read, the natural ones follow
 * from the factors. */
static sr_status parse_row(char *ln, size_t k, const char *path, long line, double *x, sr_doe_point_kind *kind,
                           sr_error *err)
{
    char *f2 = NULL, *tok = strtok_r(ln, ",", &f2);
    size_t field = 0;
    for (; tok; tok = strtok_r(NULL, ",", &f2), field++) {
        if (field == 1)
            *kind = !strcmp(tok, "factorial") ? SR_DOE_PT_FACTORIAL
                    : !strcmp(tok, "axial")   ? SR_DOE_PT_AXIAL
                    : !strcmp(tok, "centre")  ? SR_DOE_PT_CENTRE
                                              : SR_DOE_PT_OTHER;
        if (field >= 2 + k && field < 2 + 2 * k) {
            char *end;
            errno = 0;
            double v = strtod(tok, &end);
            if (end == tok || *end || !isfinite(v))
                return bad(err, path, line, "coded value is not a number");
            x[field - 2 - k] = v;
        }
    }
    if (field < 2 + 2 * k)
        return bad(err, path, line, "row has fewer fields than run, kind and 2 per factor");
    return SR_OK;
}

/* The p generators "E=ABCD ..." of a 2^(k-p) fraction, over the k-p base
 * factors; frees d when they do not match p. */
static sr_status parse_generators(char *gens, int p, size_t k, sr_doe_design *d, const char *path, sr_error *err)
{
    size_t b = k - (size_t)p;
    char *g2 = NULL, *tok = strtok_r(gens, " ", &g2);
    for (int g = 0; g < p; g++, tok = strtok_r(NULL, " ", &g2)) {
        char *eq = tok ? strchr(tok, '=') : NULL;
        if (!eq || sr_doe_effect_parse(eq + 1, b, &d->gen[g], err)) {
            sr_doe_design_free(d);
            return bad(err, path, -1, "'# generators:' does not match '# p:'");
        }
    }
    return SR_OK;
}

sr_status sr_doe_design_parse(const char *path, const char *data, size_t size,
                              sr_doe_factors *fs, sr_doe_design *d, sr_error *err)
{
    char *text = malloc(size + 1); /* a NUL-terminated copy for strtok_r */
    if (!text)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "design text of %zu bytes", size);
    memcpy(text, data, size);
    text[size] = '\0';
    sr_status s = SR_OK;
    memset(fs, 0, sizeof *fs);
    memset(d, 0, sizeof *d);
    design_header h = {.name = "", .gens = "", .p = -1, .alpha = 0};
    size_t nrows = 0, cap = 0;
    double *x = NULL;
    sr_doe_point_kind *kinds = NULL;
    bool columns = false;
    long line = 0;
    char *save = NULL;
    for (char *ln = strtok_r(text, "\n", &save); ln; ln = strtok_r(NULL, "\n", &save)) {
        line++;
        size_t len = strlen(ln);
        if (len && ln[len - 1] == '\r')
            ln[--len] = '\0';
        if (ln[0] == '#') {
            if ((s = parse_comment(ln, path, line, columns, &h, fs, err)))
                goto fail;
            continue;
        }
        if (!columns) { /* the column line */
            columns = true;
            if (strncmp(ln, "run,kind", 8)) {
                s = bad(err, path, line, "expected the column line 'run,kind,...'");
                goto fail;
            }
            if (fs->k == 0) {
                s = bad(err, path, line, "no '# factor:' lines before the columns");
                goto fail;
            }
            continue;
        }
        if (nrows == cap && (s = grow_rows(&x, &kinds, &cap, fs->k, path, line, err)))
            goto fail;
        if ((s = parse_row(ln, fs->k, path, line, x + nrows * fs->k, &kinds[nrows], err)))
            goto fail;
        nrows++;
    }
    if (nrows == 0) {
        s = bad(err, path, line, "no design rows");
        goto fail;
    }
    if (h.p < -1 || h.p > 12 || (h.p > 0 && (size_t)h.p >= fs->k)) {
        s = bad(err, path, -1, "'# p:' must be -1 (not two-level) or 0 <= p < factors, p <= 12");
        goto fail;
    }
    for (size_t i = 0; h.p >= 0 && i < nrows * fs->k; i++)
        if (x[i] != 1.0 && x[i] != -1.0) {
            s = bad(err, path, -1, "a two-level design ('# p:' >= 0) has coded values other "
                                   "than -1 and +1");
            goto fail;
        }
    if ((s = sr_doe_design_alloc(d, nrows, fs->k, err)))
        goto fail;
    memcpy(d->x, x, nrows * fs->k * sizeof *x);
    memcpy(d->kind, kinds, nrows * sizeof *kinds);
    snprintf(d->name, sizeof d->name, "%s", h.name[0] ? h.name : "design");
    d->p = h.p;
    d->alpha = h.alpha;
    if (h.p > 0 && (s = parse_generators(h.gens, h.p, fs->k, d, path, err)))
        goto fail;
    free(x);
    free(kinds);
    free(text);
    return SR_OK;
fail:
    free(x);
    free(kinds);
    free(text);
    return s;
}
