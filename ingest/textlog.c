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
#include "ingest_str.h"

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

/* The header row: every field a channel name (a number there means the
 * header is missing), its unit split off, at most 63 characters, no name
 * twice. */
static sr_status name_columns(const fields *fs, const line *hl, column *cols, int ncol,
                              const char *name, sr_error *err)
{
    for (int i = 0; i < ncol; i++) {
        double dummy;
        if (!*fs->f[i] || parse_number(fs->f[i], '.', &dummy))
            return tl_err(err, SR_E_FORMAT, name, fs->off[i], hl->no,
                          "header field %d is \"%s\": expected a channel name", i + 1, fs->f[i]);
        char nm[128];
        copy_str(nm, sizeof nm, fs->f[i]);
        split_unit(nm, cols[i].unit, sizeof cols[i].unit);
        if (strlen(nm) >= sizeof cols[i].name)
            return tl_err(err, SR_E_FORMAT, name, fs->off[i], hl->no,
                          "channel name \"%.40s...\" longer than 63 characters", nm);
        copy_str(cols[i].name, sizeof cols[i].name, nm);
        for (int j = 0; j < i; j++)
            if (!strcmp(cols[j].name, cols[i].name))
                return tl_err(err, SR_E_FORMAT, name, fs->off[i], hl->no,
                              "duplicate channel name \"%s\" (columns %d and %d)", cols[i].name,
                              j + 1, i + 1);
    }
    return SR_OK;
}

/* A row right after the header with as many fields, not all numbers (in
 * either decimal mark) and with a letter, % or / in it, is a units row. */
static bool is_units_row(const fields *fs, int ncol, char delim)
{
    bool numeric = fs->n == ncol;
    for (int i = 0; i < fs->n && numeric; i++) {
        double v;
        numeric = parse_number(fs->f[i], '.', &v) ||
                  (delim != ',' && parse_number(fs->f[i], ',', &v));
    }
    if (numeric || fs->n != ncol)
        return false;
    bool any_alpha = false;
    for (int i = 0; i < fs->n; i++)
        for (const char *c = fs->f[i]; *c; c++)
            any_alpha |= isalpha((unsigned char)*c) || *c == '%' || *c == '/';
    return any_alpha;
}

/* The units row's fields become the column units, "[m/s]" and "(m/s)"
 * unwrapped. */
static void take_units(fields *fs, column *cols, int ncol)
{
    for (int i = 0; i < ncol; i++) {
        char *u = fs->f[i];
        size_t n = strlen(u);
        if (n >= 2 && ((u[0] == '[' && u[n - 1] == ']') || (u[0] == '(' && u[n - 1] == ')'))) {
            u[n - 1] = 0;
            u++;
        }
        copy_str(cols[i].unit, sizeof cols[i].unit, u);
    }
}

/* Decimal comma: only with a delimiter other than ',', and only when a field
 * of the first data row reads as a number with it. */
static char detect_decimal(const fields *fs, char dec)
{
    for (int i = 0; i < fs->n; i++) {
        double v;
        if (strchr(fs->f[i], ',') && parse_number(fs->f[i], ',', &v))
            dec = ',';
    }
    return dec;
}

/* One data row's values onto the ends of the columns (doubling growth). */
static sr_status append_values(const fields *fs, const line *l, column *cols, int ncol, char dec,
                               const char *name, sr_error *err)
{
    if (fs->n != ncol)
        return tl_err(err, SR_E_FORMAT, name, l->off, l->no,
                      "ragged row: %d fields where the header has %d", fs->n, ncol);
    for (int i = 0; i < ncol; i++) {
        double v;
        if (!parse_number(fs->f[i], dec, &v))
            return tl_err(err, SR_E_FORMAT, name, fs->off[i], l->no,
                          "column \"%s\": \"%.40s\" is not a number", cols[i].name, fs->f[i]);
        column *c = &cols[i];
        if (c->n == c->cap) {
            int64_t cap = c->cap ? 2 * c->cap : 1024;
            double *nv = realloc(c->v, (size_t)cap * sizeof *nv);
            if (!nv)
                return tl_err(err, SR_E_NOMEM, name, -1, -1, "column data");
            c->v = nv;
            c->cap = cap;
        }
        c->v[c->n++] = v;
    }
    return SR_OK;
}

/* Line number and byte offset of each data row, so that a time error later
 * names the row it is on. */
typedef struct row_table {
    int64_t *no, *off, n, cap;
} row_table;

static sr_status note_row(row_table *rt, const line *l, const char *name, sr_error *err)
{
    if (rt->n == rt->cap) {
        int64_t cap = rt->cap ? 2 * rt->cap : 1024;
        int64_t *a1 = realloc(rt->no, (size_t)cap * sizeof *a1);
        int64_t *a2 = a1 ? realloc(rt->off, (size_t)cap * sizeof *a2) : NULL;
        if (!a1 || !a2) {
            if (a1)
                rt->no = a1;
            return tl_err(err, SR_E_NOMEM, name, -1, -1, "row table");
        }
        rt->no = a1;
        rt->off = a2;
        rt->cap = cap;
    }
    rt->no[rt->n] = l->no;
    rt->off[rt->n] = l->off;
    rt->n++;
    return SR_OK;
}

/* The optional units row, then the data rows to the end of the input. */
static sr_status read_rows(lexer *lx, fields *fs, char delim, const sr_textlog_options *o,
                           column *cols, int ncol, row_table *rt, const char *name, sr_error *err)
{
    line l;
    sr_status s;
    bool have = next_line(lx, &l);
    if (!have)
        return SR_OK;
    if ((s = split(&l, delim, fs, name, err)) != SR_OK)
        return s;
    char dec = o->decimal ? o->decimal : '.';
    if (is_units_row(fs, ncol, delim)) {
        take_units(fs, cols, ncol);
        have = next_line(lx, &l);
        if (have && (s = split(&l, delim, fs, name, err)) != SR_OK)
            return s;
    }
    if (have && !o->decimal && delim != ',')
        dec = detect_decimal(fs, dec);
    while (have) {
        if ((s = append_values(fs, &l, cols, ncol, dec, name, err)) != SR_OK ||
            (s = note_row(rt, &l, name, err)) != SR_OK)
            return s;
        have = next_line(lx, &l);
        if (have && (s = split(&l, delim, fs, name, err)) != SR_OK)
            return s;
    }
    return SR_OK;
}

/* The column the time_column option names, else the first with a usual time
 * name; -1 if none. */
static int find_time_column(const column *cols, int ncol, const char *time_column)
{
    for (int i = 0; i < ncol; i++)
        if (time_column ? !strcmp(cols[i].name, time_column) : is_time_name(cols[i].name))
            return i;
    return -1;
}

/* Rate and start time from the time column: in seconds (any spelling the
 * unit table knows, or a fraction of one such as ms), strictly increasing,
 * uniformly sampled to within TL_UNIFORM_TOL of the first step. A rate
 * within a relative 1e-6 of an integer is taken as that integer. */
static sr_status time_axis(const column *tc, int64_t nrows, const row_table *rt, const line *hl,
                           const char *name, double *rate, double *t0, sr_error *err)
{
    double scale = 1.0;
    const sr_unit *tu = NULL;
    /* any spelling of seconds the unit table knows ("Second", "sec", "ms") */
    bool known = sr_unit_lookup(tc->unit, &tu) == SR_OK && !strcmp(tu->si, "s") &&
                 tu->offset == 0 && tu->scale <= 1.0;
    if (known)
        scale = tu->scale;
    else if (tc->unit[0])
        return tl_err(err, SR_E_FORMAT, name, hl->off, hl->no,
                      "time column \"%s\" in \"%s\": expected s or ms", tc->name, tc->unit);
    const double *t = tc->v;
    for (int64_t k = 1; k < nrows; k++) {
        if (!(t[k] > t[k - 1]))
            return tl_err(err, SR_E_FORMAT, name, rt->off[k], rt->no[k],
                          "time goes from %.9g to %.9g: time must increase", t[k - 1] * scale,
                          t[k] * scale);
    }
    double span = (t[nrows - 1] - t[0]) * scale;
    if (nrows < 2) {
        if (!(*rate > 0))
            return tl_err(err, SR_E_FORMAT, name, hl->off, hl->no,
                          "one row and no sample rate: cannot tell the rate");
    } else {
        double dt = span / (double)(nrows - 1);
        double dt1 = (t[1] - t[0]) * scale; /* each step against the first */
        for (int64_t k = 1; k < nrows; k++) {
            double d = (t[k] - t[k - 1]) * scale;
            if (fabs(d - dt1) > TL_UNIFORM_TOL * dt1)
                return tl_err(err, SR_E_FORMAT, name, rt->off[k], rt->no[k],
                              "time step %.9g s differs from the first step %.9g s by more "
                              "than 1 %%: irregular sampling is not supported",
                              d, dt1);
        }
        double r = 1.0 / dt, rr = nearbyint(r);
        *rate = fabs(r - rr) <= 1e-6 * r ? rr : r;
    }
    *t0 = t[0] * scale;
    return SR_OK;
}

/* The run: named after the file without directory and extension, one
 * channel per column but time (the run takes the values without a copy). */
static sr_status build_run(const char *name, char delim, column *cols, int ncol, int tcol,
                           double rate, double t0, int64_t nrows, const line *hl, sr_run **out,
                           sr_error *err)
{
    const char *b = strrchr(name, '/');
    char id[128];
    copy_str(id, sizeof id, b ? b + 1 : name);
    char *dot = strrchr(id, '.');
    if (dot && dot != id)
        *dot = 0;
    sr_run *run = sr_run_new(id);
    if (!run)
        return tl_err(err, SR_E_NOMEM, name, -1, -1, "run");
    copy_str(run->source, sizeof run->source, name);
    run->extra = cJSON_CreateObject();
    cJSON *ing = cJSON_AddObjectToObject(run->extra, "ingest");
    cJSON_AddStringToObject(ing, "format", "text");
    char dl[4] = {delim == '\t' ? '\\' : delim, delim == '\t' ? 't' : 0, 0, 0};
    cJSON_AddStringToObject(ing, "delimiter", dl);
    sr_status s = SR_OK;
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
        s = tl_err(err, SR_E_FORMAT, name, hl->off, hl->no, "no data column besides time");
    if (s != SR_OK) {
        sr_run_free(run);
        return s;
    }
    *out = run;
    return SR_OK;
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
    row_table rt = {0}; /* line of each data row */
    sr_status s = split(&hl, delim, &fs, name, err);
    if (s != SR_OK)
        goto done;
    ncol = fs.n;
    cols = calloc((size_t)ncol, sizeof *cols);
    if (!cols) {
        s = tl_err(err, SR_E_NOMEM, name, -1, -1, "columns");
        goto done;
    }
    if ((s = name_columns(&fs, &hl, cols, ncol, name, err)) != SR_OK)
        goto done;
    if ((s = read_rows(&lx, &fs, delim, &o, cols, ncol, &rt, name, err)) != SR_OK)
        goto done;
    int64_t nrows = ncol > 0 ? cols[0].n : 0;
    if (nrows == 0) {
        s = tl_err(err, SR_E_FORMAT, name, (int64_t)size, -1, "no data rows after the header");
        goto done;
    }
    int tcol = find_time_column(cols, ncol, o.time_column);
    if (o.time_column && tcol < 0) {
        s = tl_err(err, SR_E_NOTFOUND, name, hl.off, hl.no, "no time column \"%s\"",
                         o.time_column);
        goto done;
    }
    double rate = o.sample_rate, t0 = 0.0;
    if (tcol >= 0) {
        if ((s = time_axis(&cols[tcol], nrows, &rt, &hl, name, &rate, &t0, err)) != SR_OK)
            goto done;
    } else if (!(rate > 0)) {
        s = tl_err(err, SR_E_FORMAT, name, hl.off, hl.no,
                         "no time column (time, t, time_s) and no declared sample rate");
        goto done;
    }
    if (!(rate <= TL_MAX_RATE)) {
        /* sample positions (t * rate) must stay exact integers: no overflow */
        s = tl_err(err, SR_E_RANGE, name, hl.off, hl.no,
                   "sample rate %.6g Hz is beyond %.0e Hz", rate, TL_MAX_RATE);
        goto done;
    }
    s = build_run(name, delim, cols, ncol, tcol, rate, t0, nrows, &hl, out, err);
done:
    free_columns(cols, ncol);
    free(fs.buf);
    free(fs.f);
    free(fs.off);
    free(rt.no);
    free(rt.off);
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
