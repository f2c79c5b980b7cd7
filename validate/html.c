/* html.c — the report page: a growing buffer of markup, inline SVG figures
 * from PLplot, and the atomic write with the page's head and CSS (vreport.h). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "snowride/vreport.h"

struct sr_html {
    char *buf;
    size_t len, cap;
    char title[256];
    size_t nfig;
    bool failed;
};

sr_html *sr_html_new(const char *title)
{
    sr_html *h = calloc(1, sizeof *h);
    if (h)
        snprintf(h->title, sizeof h->title, "%s", title ? title : "snowride report");
    return h;
}

void sr_html_free(sr_html *h)
{
    if (h) {
        free(h->buf);
        free(h);
    }
}

static void append(sr_html *h, const char *s, size_t n)
{
    if (h->failed)
        return;
    if (h->len + n + 1 > h->cap) {
        size_t cap = h->cap ? h->cap : 65536;
        while (cap < h->len + n + 1)
            cap *= 2;
        char *b = realloc(h->buf, cap);
        if (!b) {
            h->failed = true;
            return;
        }
        h->buf = b;
        h->cap = cap;
    }
    memcpy(h->buf + h->len, s, n);
    h->len += n;
    h->buf[h->len] = '\0';
}

void sr_html_raw(sr_html *h, const char *fmt, ...)
{
    char small[1024];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(small, sizeof small, fmt, ap);
    va_end(ap);
    if (n < 0)
        return;
    if ((size_t)n < sizeof small) {
        append(h, small, (size_t)n);
        return;
    }
    char *big = malloc((size_t)n + 1);
    if (!big) {
        h->failed = true;
        return;
    }
    va_start(ap, fmt);
    vsnprintf(big, (size_t)n + 1, fmt, ap);
    va_end(ap);
    append(h, big, (size_t)n);
    free(big);
}

void sr_html_text(sr_html *h, const char *text)
{
    for (const char *c = text ? text : ""; *c; c++) {
        switch (*c) {
        case '<': append(h, "&lt;", 4); break;
        case '>': append(h, "&gt;", 4); break;
        case '&': append(h, "&amp;", 5); break;
        case '"': append(h, "&quot;", 6); break;
        default: append(h, c, 1);
        }
    }
}

/* Inline SVGs share the page's id namespace, and PLplot names its text
 * clip path "text-clipping0" in every file: the first figure's definition
 * would clip every later figure's text. Prefix every id and every reference
 * to one (url(#..), href="#..") with the figure's number. */
static void append_scoped(sr_html *h, const char *s, size_t n)
{
    static const char *const refs[] = {"id=\"", "url(#", "href=\"#"};
    enum { NREFS = sizeof refs / sizeof *refs };
    char prefix[32];
    snprintf(prefix, sizeof prefix, "f%zu-", h->nfig);
    const char *end = s + n, *next[NREFS];
    /* next occurrence of each pattern, found once and advanced when used */
    for (int r = 0; r < NREFS; r++)
        next[r] = strstr(s, refs[r]);
    for (;;) {
        int best = -1;
        for (int r = 0; r < NREFS; r++)
            if (next[r] && next[r] < end && (best < 0 || next[r] < next[best]))
                best = r;
        if (best < 0) {
            append(h, s, (size_t)(end - s));
            return;
        }
        size_t blen = strlen(refs[best]);
        append(h, s, (size_t)(next[best] - s) + blen);
        append(h, prefix, strlen(prefix));
        s = next[best] + blen;
        next[best] = strstr(s, refs[best]);
    }
}

sr_status sr_html_figure(sr_html *h, sr_plot *p, const char *caption, sr_error *err)
{
    char *svg = NULL;
    size_t len = 0;
    sr_status st = sr_plot_svg_string(p, &svg, &len, err);
    if (st != SR_OK)
        return st;
    /* inline: drop the XML declaration and DOCTYPE, keep from <svg on */
    const char *start = strstr(svg, "<svg");
    if (!start) {
        free(svg);
        return sr_error_set(err, SR_E_INTERNAL, NULL, -1, -1, "figure '%s': no <svg> element",
                            caption ? caption : "");
    }
    h->nfig++;
    sr_html_raw(h, "<figure class=\"sr-fig\" id=\"fig-%zu\">", h->nfig);
    append_scoped(h, start, len - (size_t)(start - svg));
    sr_html_raw(h, "<figcaption>Figure %zu. ", h->nfig);
    sr_html_text(h, caption);
    sr_html_raw(h, "</figcaption></figure>\n");
    free(svg);
    return h->failed ? sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "report page") : SR_OK;
}

void sr_html_raw_buffer(sr_html *h, const sr_html *part)
{
    if (part->failed)
        h->failed = true;
    else if (part->len)
        append(h, part->buf, part->len);
}

size_t sr_html_figure_count(const sr_html *h)
{
    return h->nfig;
}

bool sr_html_failed(const sr_html *h)
{
    return h->failed;
}

/* Responsive: figures scale to the column (viewBox kept, width 100 %); a grid
 * of one column on a phone, two or three on a desktop; wide tables scroll
 * inside their box instead of widening the page. */
static const char CSS[] =
    "body{font-family:system-ui,-apple-system,'Segoe UI',sans-serif;margin:0 auto;"
    "max-width:1400px;padding:0 12px 40px;color:#1a1a1a;line-height:1.4}"
    "h1{font-size:1.6em}h2{font-size:1.3em;border-bottom:2px solid #0072b2;margin-top:1.6em}"
    "h3{font-size:1.1em}"
    ".sr-grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(min(100%,460px),1fr));"
    "gap:12px}"
    "figure.sr-fig{margin:0;background:#fff;border:1px solid #ddd;border-radius:4px;padding:4px}"
    "figure.sr-fig svg{width:100%;height:auto;display:block}"
    "figcaption{font-size:0.85em;color:#444;padding:2px 4px}"
    ".sr-table{overflow-x:auto;margin:8px 0}"
    "table{border-collapse:collapse;font-size:0.85em;font-variant-numeric:tabular-nums}"
    "th,td{padding:2px 8px;border-bottom:1px solid #e3e3e3;text-align:right;white-space:nowrap}"
    "th{background:#f3f6f9}td.l,th.l{text-align:left}"
    ".flag{color:#b00020}.ok{color:#1b7f3b}.note{font-size:0.8em;color:#555}"
    "nav{position:sticky;top:0;background:#fff;z-index:2;padding:6px 0;border-bottom:1px solid #ddd}"
    "nav a{margin-right:10px}td.in{background:#e6f4ea}td.out{background:#fde7e9;color:#b00020}"
    "td.na{color:#888}td.rest{color:#666}"
    "@media (max-width:600px){body{padding:0 6px}table{font-size:0.75em}}";

sr_status sr_html_write(const sr_html *h, const char *path, bool force, sr_error *err)
{
    if (h->failed)
        return sr_error_set(err, SR_E_NOMEM, path, -1, -1, "report page: out of memory");
    sr_afile *f = NULL;
    sr_status st = sr_afile_open(path, force, &f, err);
    if (st != SR_OK)
        return st;
    FILE *out = sr_afile_stream(f);
    fprintf(out,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            "<meta name=\"generator\" content=\"snowride-validate\">\n"
            "<meta name=\"snowride-figures\" content=\"%zu\">\n"
            "<link rel=\"icon\" href=\"data:,\">\n"
            /* the page's own load time (navigation start to the load event) in
             * its DOM, read by the headless-Chromium checks and bench */
            "<script>addEventListener('load',function(){document.documentElement."
            "setAttribute('data-load-ms',Math.round(performance.now()))})</script>\n<title>",
            h->nfig);
    for (const char *c = h->title; *c; c++)
        if (*c == '<')
            fputs("&lt;", out);
        else if (*c == '&')
            fputs("&amp;", out);
        else
            fputc(*c, out);
    fprintf(out, "</title>\n<style>%s</style>\n</head>\n<body>\n", CSS);
    if (h->len)
        fwrite(h->buf, 1, h->len, out);
    fputs("</body>\n</html>\n", out);
    if (ferror(out)) {
        sr_afile_abort(f);
        return sr_error_set(err, SR_E_IO, path, -1, -1, "write failed");
    }
    return sr_afile_commit(f, err);
}
