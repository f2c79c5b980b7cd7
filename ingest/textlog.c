/* textlog.c — delimited-text logs into a run object (textlog.h). One pass
 * over the text: header, then rows parsed in place into per-column arrays;
 * each error names line and byte offset. */
#include "snowride/textlog.h"

#define TL_MAX_RATE 1e9 /* as SIE_MAX_RATE: no logger samples faster */

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "snowride/fsutil.h"
#include "snowride/json.h"
#include "snowride/units.h"

#include <stdarg.h>

#define TL_MAX_COLUMNS 1024
#define TL_UNIFORM_TOL 0.01   /* time steps within 1 % of the mean step are "uniform" */

sr_textlog_options sr_textlog_options_default(void)
{
    sr_textlog_options o = {0, 0, NULL, 0.0};
    return o;
}

/* Errors carry the byte offset as the place (what sr_error_format prints)
 * and the line number in the text. */
static sr_status tl_err(sr_error *err, sr_status st, const char *file, int64_t off, int64_t no,
                        const char *fmt, ...) __attribute__((format(printf, 6, 7)));
static sr_status tl_err(sr_error *err, sr_status st, const char *file, int64_t off, int64_t no,
                        const char *fmt, ...)
{
    char msg[900];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (no >= 0)
        return sr_error_set(err, st, file, off, -1, "line %lld: %s", (long long)no, msg);
    return sr_error_set(err, st, file, off, -1, "%s", msg);
}

/* Copy with truncation (snprintf "%s" draws truncation warnings). */
static void copy_str(char *dst, size_t n, const char *src)
{
    size_t len = strlen(src);
    if (len >= n)
        len = n - 1;
    memcpy(dst, src, len);
    dst[len] = 0;
}

typedef struct line {
    const char *p;
    size_t len;
    int64_t no;      /* 1-based */
    int64_t off;     /* byte offset of its first character */
} line;

typedef struct lexer {
    const char *data, *end, *cur;
    int64_t no;
} lexer;

static bool next_line(lexer *lx, line *l)
{
    while (lx->cur < lx->end) {
        const char *s = lx->cur;
        const char *nl = memchr(s, '\n', (size_t)(lx->end - s));
        const char *e = nl ? nl : lx->end;
        lx->cur = nl ? nl + 1 : lx->end;
        lx->no++;
        size_t len = (size_t)(e - s);
        if (len && s[len - 1] == '\r')
            len--;
        bool blank = true;
        for (size_t i = 0; i < len && blank; i++)
            blank = isspace((unsigned char)s[i]) != 0;
        if (blank || s[0] == '#')
            continue;
        l->p = s;
        l->len = len;
        l->no = lx->no;
        l->off = (int64_t)(s - lx->data);
        return true;
    }
    return false;
}

/* Split one line into fields (trimmed, optional double quotes removed). */
typedef struct fields {
    char *buf;
    char **f;
    int64_t *off;    /* byte offset of each field */
    int n, cap;
} fields;

static sr_status split(const line *l, char delim, fields *fs, const char *file, sr_error *err)
{
    free(fs->buf);
    fs->buf = malloc(l->len + 1);
    if (!fs->buf)
        return tl_err(err, SR_E_NOMEM, file, l->off, l->no, "line buffer");
    memcpy(fs->buf, l->p, l->len);
    fs->buf[l->len] = 0;
    fs->n = 0;
    char *s = fs->buf;
    for (;;) {
        if (fs->n == fs->cap) {
            int cap = fs->cap ? 2 * fs->cap : 16;
            if (cap > TL_MAX_COLUMNS * 2)
                return tl_err(err, SR_E_RANGE, file, l->off, l->no,
                                    "more than %d columns", TL_MAX_COLUMNS);
            char **nf = realloc(fs->f, (size_t)cap * sizeof *nf);
            int64_t *no = realloc(fs->off, (size_t)cap * sizeof *no);
            if (!nf || !no) {
                free(nf ? nf : fs->f);
                free(no ? no : fs->off);
                fs->f = NULL;
                fs->off = NULL;
                fs->cap = 0;
                return tl_err(err, SR_E_NOMEM, file, l->off, l->no, "fields");
            }
            fs->f = nf;
            fs->off = no;
            fs->cap = cap;
        }
        char *a = s;
        while (isspace((unsigned char)*a) && *a != delim)
            a++;
        char *d, *z;
        if (*a == '"') {
            /* a quoted field may hold the delimiter; "" is a quote (RFC 4180) */
            char *w = a, *r = a + 1;
            for (; *r; r++) {
                if (*r == '"' && r[1] == '"')
                    *w++ = *r++;
                else if (*r == '"')
                    break;
                else
                    *w++ = *r;
            }
            if (!*r)
                return tl_err(err, SR_E_FORMAT, file, l->off + (int64_t)(a - fs->buf), l->no,
                              "unclosed quote");
            z = w;
            d = strchr(r + 1, delim);
            for (char *q = r + 1; q < (d ? d : r + 1 + strlen(r + 1)); q++)
                if (!isspace((unsigned char)*q))
                    return tl_err(err, SR_E_FORMAT, file, l->off + (int64_t)(q - fs->buf), l->no,
                                  "text after a closing quote");
            *z = 0;
        } else {
            d = strchr(a, delim);
            if (d)
                *d = 0;
            z = a + strlen(a);
            while (z > a && isspace((unsigned char)z[-1]))
                *--z = 0;
        }
        fs->f[fs->n] = a;
        fs->off[fs->n] = l->off + (int64_t)(a - fs->buf);
        fs->n++;
        /* a trailing delimiter (as some loggers end every line) ends the row */
        if (d && !d[1 + strspn(d + 1, " \t")] && fs->n > 0) {
            break;
        }
        if (!d)
            break;
        s = d + 1;
    }
    return SR_OK;
}

static bool parse_number(const char *s, char decimal, double *out)
{
    if (!*s)
        return false;
    if (!strcasecmp(s, "nan")) {
        *out = NAN;
        return true;
    }
    /* infinities as C, numpy and spreadsheets print them; QA flags them */
    const char *q = s + (*s == '+' || *s == '-');
    if (!strcasecmp(q, "inf") || !strcasecmp(q, "infinity")) {
        *out = *s == '-' ? -INFINITY : INFINITY;
        return true;
    }
    char buf[128];
    size_t n = strlen(s);
    if (n >= sizeof buf)
        return false;
    memcpy(buf, s, n + 1);
    if (decimal == ',') {
        for (char *c = buf; *c; c++) {
            if (*c == '.')
                return false;
            if (*c == ',')
                *c = '.';
        }
    }
    char *e;
    errno = 0;
    double v = strtod(buf, &e);
    if (e == buf || *e || errno == ERANGE || isinf(v))
        return false;
    *out = v;
    return true;
}

static bool is_time_name(const char *n)
{
    static const char *const names[] = {"time", "t", "time_s", "zeit", "timestamp", NULL};
    for (const char *const *k = names; *k; k++)
        if (!strcasecmp(n, *k))
            return true;
    return false;
}

/* "name [unit]" / "name (unit)" into name and unit. */
static void split_unit(char *name, char *unit, size_t usz)
{
    size_t n = strlen(name);
    if (n >= 3 && (name[n - 1] == ']' || name[n - 1] == ')')) {
        char open = name[n - 1] == ']' ? '[' : '(';
        char *o = strrchr(name, open);
        if (o && o > name) {
            name[n - 1] = 0;
            copy_str(unit, usz, o + 1);
            *o = 0;
            for (char *z = o; z > name && isspace((unsigned char)z[-1]);)
                *--z = 0;
        }
    }
}

typedef struct column {
    char name[64];
    char unit[32];
    double *v;
    int64_t n, cap;
} column;

static void free_columns(column *c, int n)
{
    if (!c)
        return;
    for (int i = 0; i < n; i++)
        free(c[i].v);
    free(c);
}

sr_status sr_textlog_read_memory(const char *data, size_t size, const char *name,
                                 const sr_textlog_options *opt, sr_run **out, sr_error *err)
{
    *out = NULL;
    sr_textlog_options o = opt ? *opt : sr_textlog_options_default();
    lexer lx = {data, data + size, data, 0};
    /* a UTF-8 byte-order mark (Windows exports) is not part of the first name */
    if (size >= 3 && !memcmp(data, "\xEF\xBB\xBF", 3))
        lx.cur += 3;
    line hl;
    if (size == 0 || !next_line(&lx, &hl))
        return tl_err(err, SR_E_FORMAT, name, 0, -1, "empty text log: no header row");
    if (memchr(data, 0, size))
        return tl_err(err, SR_E_FORMAT, name, (int64_t)((const char *)memchr(data, 0, size) - data),
                            -1, "NUL byte: not a text log");
    char delim = o.delimiter;
    if (!delim)
        delim = memchr(hl.p, '\t', hl.len) ? '\t' : memchr(hl.p, ';', hl.len) ? ';' : ',';
    fields fs = {0};
    column *cols = NULL;
    int ncol = 0;
    int64_t *row_no = NULL, *row_off = NULL, nrow_pos = 0, cap_pos = 0; /* line of each data row */
    sr_status s = split(&hl, delim, &fs, name, err);
    if (s != SR_OK)
        goto fail;
    ncol = fs.n;
    cols = calloc((size_t)ncol, sizeof *cols);
    if (!cols) {
        s = tl_err(err, SR_E_NOMEM, name, -1, -1, "columns");
        goto fail;
    }
    for (int i = 0; i < ncol; i++) {
        double dummy;
        if (!*fs.f[i] || parse_number(fs.f[i], '.', &dummy)) {
            s = tl_err(err, SR_E_FORMAT, name, fs.off[i], hl.no,
                             "header field %d is \"%s\": expected a channel name", i + 1, fs.f[i]);
            goto fail;
        }
        char nm[128];
        copy_str(nm, sizeof nm, fs.f[i]);
        split_unit(nm, cols[i].unit, sizeof cols[i].unit);
        if (strlen(nm) >= sizeof cols[i].name) {
            s = tl_err(err, SR_E_FORMAT, name, fs.off[i], hl.no,
                             "channel name \"%.40s...\" longer than 63 characters", nm);
            goto fail;
        }
        copy_str(cols[i].name, sizeof cols[i].name, nm);
        for (int j = 0; j < i; j++)
            if (!strcmp(cols[j].name, cols[i].name)) {
                s = tl_err(err, SR_E_FORMAT, name, fs.off[i], hl.no,
                                 "duplicate channel name \"%s\" (columns %d and %d)",
                                 cols[i].name, j + 1, i + 1);
                goto fail;
            }
    }
    /* optional units row, then data */
    line l;
    bool have = next_line(&lx, &l);
    if (have) {
        if ((s = split(&l, delim, &fs, name, err)) != SR_OK)
            goto fail;
        bool numeric = fs.n == ncol;
        char dec = o.decimal ? o.decimal : '.';
        for (int i = 0; i < fs.n && numeric; i++) {
            double v;
            numeric = parse_number(fs.f[i], '.', &v) ||
                      (delim != ',' && parse_number(fs.f[i], ',', &v));
        }
        if (!numeric && fs.n == ncol) {
            bool any_alpha = false;
            for (int i = 0; i < fs.n; i++)
                for (const char *c = fs.f[i]; *c; c++)
                    any_alpha |= isalpha((unsigned char)*c) || *c == '%' || *c == '/';
            if (any_alpha) {
                for (int i = 0; i < ncol; i++) {
                    char *u = fs.f[i];
                    size_t n = strlen(u);
                    if (n >= 2 && ((u[0] == '[' && u[n - 1] == ']') || (u[0] == '(' && u[n - 1] == ')'))) {
                        u[n - 1] = 0;
                        u++;
                    }
                    copy_str(cols[i].unit, sizeof cols[i].unit, u);
                }
                have = next_line(&lx, &l);
                if (have && (s = split(&l, delim, &fs, name, err)) != SR_OK)
                    goto fail;
            }
        }
        /* decimal comma: only with a delimiter other than ',' */
        if (have && !o.decimal && delim != ',') {
            for (int i = 0; i < fs.n; i++) {
                double v;
                if (strchr(fs.f[i], ',') && parse_number(fs.f[i], ',', &v))
                    dec = ',';
            }
        }
        while (have) {
            if (fs.n != ncol) {
                s = tl_err(err, SR_E_FORMAT, name, l.off, l.no,
                                 "ragged row: %d fields where the header has %d", fs.n, ncol);
                goto fail;
            }
            for (int i = 0; i < ncol; i++) {
                double v;
                if (!parse_number(fs.f[i], dec, &v)) {
                    s = tl_err(err, SR_E_FORMAT, name, fs.off[i], l.no,
                                     "column \"%s\": \"%.40s\" is not a number", cols[i].name,
                                     fs.f[i]);
                    goto fail;
                }
                column *c = &cols[i];
                if (c->n == c->cap) {
                    int64_t cap = c->cap ? 2 * c->cap : 1024;
                    double *nv = realloc(c->v, (size_t)cap * sizeof *nv);
                    if (!nv) {
                        s = tl_err(err, SR_E_NOMEM, name, -1, -1, "column data");
                        goto fail;
                    }
                    c->v = nv;
                    c->cap = cap;
                }
                c->v[c->n++] = v;
            }
            if (nrow_pos == cap_pos) {
                int64_t cap = cap_pos ? 2 * cap_pos : 1024;
                int64_t *a1 = realloc(row_no, (size_t)cap * sizeof *a1);
                int64_t *a2 = a1 ? realloc(row_off, (size_t)cap * sizeof *a2) : NULL;
                if (!a1 || !a2) {
                    if (a1)
                        row_no = a1;
                    s = tl_err(err, SR_E_NOMEM, name, -1, -1, "row table");
                    goto fail;
                }
                row_no = a1;
                row_off = a2;
                cap_pos = cap;
            }
            row_no[nrow_pos] = l.no;
            row_off[nrow_pos] = l.off;
            nrow_pos++;
            have = next_line(&lx, &l);
            if (have && (s = split(&l, delim, &fs, name, err)) != SR_OK)
                goto fail;
        }
    }
    int64_t nrows = ncol > 0 ? cols[0].n : 0;
    if (nrows == 0) {
        s = tl_err(err, SR_E_FORMAT, name, (int64_t)size, -1, "no data rows after the header");
        goto fail;
    }
    /* time column */
    int tcol = -1;
    for (int i = 0; i < ncol; i++)
        if (o.time_column ? !strcmp(cols[i].name, o.time_column) : is_time_name(cols[i].name)) {
            tcol = i;
            break;
        }
    if (o.time_column && tcol < 0) {
        s = tl_err(err, SR_E_NOTFOUND, name, hl.off, hl.no, "no time column \"%s\"",
                         o.time_column);
        goto fail;
    }
    double rate = o.sample_rate, t0 = 0.0;
    if (tcol >= 0) {
        double scale = 1.0;
        const sr_unit *tu = NULL;
        /* any spelling of seconds the unit table knows ("Second", "sec", "ms") */
        bool known = sr_unit_lookup(cols[tcol].unit, &tu) == SR_OK && !strcmp(tu->si, "s") &&
                     tu->offset == 0 && tu->scale <= 1.0;
        if (known)
            scale = tu->scale;
        else if (cols[tcol].unit[0]) {
            s = tl_err(err, SR_E_FORMAT, name, hl.off, hl.no,
                             "time column \"%s\" in \"%s\": expected s or ms", cols[tcol].name,
                             cols[tcol].unit);
            goto fail;
        }
        const double *t = cols[tcol].v;
        for (int64_t k = 1; k < nrows; k++) {
            if (!(t[k] > t[k - 1])) {
                s = tl_err(err, SR_E_FORMAT, name, row_off[k], row_no[k],
                                 "time goes from %.9g to %.9g: time must increase", t[k - 1] * scale,
                                 t[k] * scale);
                goto fail;
            }
        }
        double span = (t[nrows - 1] - t[0]) * scale;
        if (nrows < 2) {
            if (!(rate > 0)) {
                s = tl_err(err, SR_E_FORMAT, name, hl.off, hl.no,
                                 "one row and no sample rate: cannot tell the rate");
                goto fail;
            }
        } else {
            double dt = span / (double)(nrows - 1);
            double dt1 = (t[1] - t[0]) * scale; /* each step against the first */
            for (int64_t k = 1; k < nrows; k++) {
                double d = (t[k] - t[k - 1]) * scale;
                if (fabs(d - dt1) > TL_UNIFORM_TOL * dt1) {
                    s = tl_err(err, SR_E_FORMAT, name, row_off[k], row_no[k],
                                     "time step %.9g s differs from the first step %.9g s by more "
                                     "than 1 %%: irregular sampling is not supported",
                                     d, dt1);
                    goto fail;
                }
            }
            double r = 1.0 / dt, rr = nearbyint(r);
            rate = fabs(r - rr) <= 1e-6 * r ? rr : r;
        }
        t0 = t[0] * scale;
    } else if (!(rate > 0)) {
        s = tl_err(err, SR_E_FORMAT, name, hl.off, hl.no,
                         "no time column (time, t, time_s) and no declared sample rate");
        goto fail;
    }
    if (!(rate <= TL_MAX_RATE)) {
        /* sample positions (t * rate) must stay exact integers: no overflow */
        s = tl_err(err, SR_E_RANGE, name, hl.off, hl.no,
                   "sample rate %.6g Hz is beyond %.0e Hz", rate, TL_MAX_RATE);
        goto fail;
    }
    const char *b = strrchr(name, '/');
    char id[128];
    copy_str(id, sizeof id, b ? b + 1 : name);
    char *dot = strrchr(id, '.');
    if (dot && dot != id)
        *dot = 0;
    sr_run *run = sr_run_new(id);
    if (!run) {
        s = tl_err(err, SR_E_NOMEM, name, -1, -1, "run");
        goto fail;
    }
    copy_str(run->source, sizeof run->source, name);
    run->extra = cJSON_CreateObject();
    cJSON *ing = cJSON_AddObjectToObject(run->extra, "ingest");
    cJSON_AddStringToObject(ing, "format", "text");
    char dl[4] = {delim == '\t' ? '\\' : delim, delim == '\t' ? 't' : 0, 0, 0};
    cJSON_AddStringToObject(ing, "delimiter", dl);
    for (int i = 0; i < ncol && s == SR_OK; i++) {
        if (i == tcol)
            continue;
        sr_channel *ch;
        s = sr_run_adopt_channel(run, cols[i].name, "", cols[i].unit, rate, t0, cols[i].v, nrows,
                                 &ch, err);
        if (s == SR_OK)
            cols[i].v = NULL;
    }
    if (s == SR_OK && run->nchannels == 0)
        s = tl_err(err, SR_E_FORMAT, name, hl.off, hl.no, "no data column besides time");
    if (s != SR_OK) {
        sr_run_free(run);
        goto fail;
    }
    *out = run;
    free_columns(cols, ncol);
    free(fs.buf);
    free(fs.f);
    free(fs.off);
    free(row_no);
    free(row_off);
    return SR_OK;
fail:
    free_columns(cols, ncol);
    free(fs.buf);
    free(fs.f);
    free(fs.off);
    free(row_no);
    free(row_off);
    return s;
}

sr_status sr_textlog_read(const char *path, const sr_textlog_options *opt, sr_run **out,
                          sr_error *err)
{
    *out = NULL;
    char *data;
    size_t size;
    sr_status s = sr_read_file(path, &data, &size, err);
    if (s != SR_OK)
        return s;
    s = sr_textlog_read_memory(data, size, path, opt, out, err);
    free(data);
    return s;
}
