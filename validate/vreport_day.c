/* vreport_day.c — the day-level sections of the report (vreport.h): ingest
 * QA, trail profiles with their survey points, roughness spectra with the
 * seed's curves and reference terrains, and the summary over runs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/channels.h"
#include "snowride/comparable.h"
#include "snowride/iso18571.h"
#include "snowride/json.h"
#include "snowride/powerlaw.h"
#include "snowride/vreport.h"
#include "snowride/vtable.h"

/* Figure sizes in px: overlays are wide and short (time histories), the
 * rest the default 4:2.5 shape. */
#define OVERLAY_W 720
#define OVERLAY_H 300
#define FIG_W 640
#define FIG_H 400
/* ISO 8608 class limits of Gd(n0), 1e-6 m^3 (REFERENCE.md), n0 = 0.1 cycle/m. */
static const double ISO8608_LIMITS[] = {32, 128, 512, 2048, 8192, 32768, 131072};
#define ISO8608_N0 0.1

/* A flat stretch of a channel is a rest, not a sensor failure, when the
 * vehicle stands still over it: the run's Vxl (motion rebuild) stays below
 * REST_V (the logger runs before the launch and after the stop, §2.4.2). */
#define REST_V 0.2 /* m/s */
/* A range that runs into the end of the record with the vehicle still at
 * its end: it comes to rest in it (braking, the axle locked, the timing
 * light blind below 15 rpm) and stays there. */
#define END_SLACK 0.1 /* s */
static bool range_is_rest(const sr_run *r, double a, double b)
{
    const sr_channel *v = sr_run_find(r, "Vxl");
    if (!v || !v->data || v->n < 1)
        return false;
    double t_end = sr_channel_time(v, v->n - 1);
    if (b >= t_end - END_SLACK && fabs(v->data[v->n - 1]) < REST_V)
        return true;
    bool any = false;
    for (int64_t i = 0; i < v->n; i++) {
        double t = sr_channel_time(v, i);
        if (t < a || t > b)
            continue;
        if (!(fabs(v->data[i]) < REST_V))
            return false;
        any = true;
    }
    return any;
}

/* A flag whose every range is a rest. */
static bool flag_is_rest(const sr_run *r, const cJSON *f)
{
    if (strcmp(sr_json_string_or(f, "check", ""), "flatline") != 0)
        return false;
    const cJSON *rg, *ranges = cJSON_GetObjectItemCaseSensitive(f, "ranges");
    if (cJSON_GetArraySize(ranges) < 1)
        return false;
    cJSON_ArrayForEach(rg, ranges)
    {
        if (cJSON_GetArraySize(rg) != 2 ||
            !range_is_rest(r, cJSON_GetArrayItem(rg, 0)->valuedouble, cJSON_GetArrayItem(rg, 1)->valuedouble))
            return false;
    }
    return true;
}

/* One channel's QA in a few words: "saturation x19 (fail, 6.23-6.26 s ...)"
 * for each flag of the ingest's qa object ({"flags": [{"check", "severity",
 * "count", "ranges"}], "status"}, docs/ingest.md); any other shape is shown
 * as its JSON. *real_fail: a failing flag that is not a rest. */
static void qa_words(sr_html *h, const sr_run *r, const sr_channel *ch, bool *real_fail)
{
    const cJSON *flags = cJSON_GetObjectItemCaseSensitive(ch->qa, "flags"), *f;
    *real_fail = strcmp(sr_json_string_or(ch->qa, "status", ""), "fail") == 0;
    if (!cJSON_IsArray(flags)) {
        char *txt = cJSON_PrintUnformatted(ch->qa);
        if (txt && strlen(txt) > 200)
            strcpy(txt + 197, "...");
        sr_html_text(h, txt ? txt : "");
        free(txt);
        return;
    }
    bool first = true;
    *real_fail = false;
    cJSON_ArrayForEach(f, flags)
    {
        const char *check = sr_json_string_or(f, "check", "?");
        const char *sev = sr_json_string_or(f, "severity", "");
        bool rest = flag_is_rest(r, f);
        if (!rest && strcmp(sev, "fail") == 0)
            *real_fail = true;
        double count = sr_json_number_or(f, "count", NAN);
        const cJSON *r0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(f, "ranges"), 0);
        char buf[200];
        int n = snprintf(buf, sizeof buf, "%s%s", first ? "" : "; ", rest ? "rest" : check);
        if (isfinite(count) && n > 0 && (size_t)n < sizeof buf && !rest)
            n += snprintf(buf + n, sizeof buf - (size_t)n, " x%.0f", count);
        if (n > 0 && (size_t)n < sizeof buf)
            n += snprintf(buf + n, sizeof buf - (size_t)n, " (%s", rest ? "vehicle still" : sev);
        if (cJSON_GetArraySize(r0) == 2 && n > 0 && (size_t)n < sizeof buf)
            n += snprintf(buf + n, sizeof buf - (size_t)n, ", first %.2f-%.2f s",
                          cJSON_GetArrayItem(r0, 0)->valuedouble,
                          cJSON_GetArrayItem(r0, 1)->valuedouble);
        if (n > 0 && (size_t)n < sizeof buf)
            snprintf(buf + n, sizeof buf - (size_t)n, ")");
        sr_html_text(h, buf);
        first = false;
    }
}

void sr_vreport_qa(sr_html *h, const sr_run *const *runs, size_t nruns)
{
    sr_html_raw(h, "<div class=\"sr-table\"><table><tr><th class=\"l\">run</th>"
                   "<th class=\"l\">channel</th><th class=\"l\">QA flags (ingest)</th></tr>\n");
    size_t rows = 0, clean = 0, fails = 0;
    for (size_t r = 0; r < nruns; r++) {
        for (size_t i = 0; i < runs[r]->nchannels; i++) {
            const sr_channel *ch = &runs[r]->channels[i];
            const cJSON *flags = ch->qa ? cJSON_GetObjectItemCaseSensitive(ch->qa, "flags") : NULL;
            bool flagged = ch->qa && ch->qa->child &&
                           (!cJSON_IsArray(flags) || cJSON_GetArraySize(flags) > 0);
            if (!flagged) {
                clean++;
                continue;
            }
            sr_html *cell = sr_html_new(NULL);
            bool real_fail = false;
            if (cell)
                qa_words(cell, runs[r], ch, &real_fail);
            sr_html_raw(h, "<tr><td class=\"l\">");
            sr_html_text(h, runs[r]->id);
            sr_html_raw(h, "</td><td class=\"l\">");
            sr_html_text(h, ch->name);
            sr_html_raw(h, "</td><td class=\"l %s\">", real_fail ? "flag" : "rest");
            if (cell)
                sr_html_raw_buffer(h, cell);
            sr_html_free(cell);
            sr_html_raw(h, "</td></tr>\n");
            rows++;
            fails += real_fail;
        }
    }
    if (rows == 0)
        sr_html_raw(h, "<tr><td class=\"l ok\" colspan=\"3\">no QA flag on any channel of the "
                       "%zu runs</td></tr>\n",
                    nruns);
    sr_html_raw(h, "</table></div>\n<p class=\"note\">%zu flagged channel(s) listed, %zu of them "
                   "with a failing check (red) that is not a rest; a flat stretch while the "
                   "vehicle stands still (Vxl below %.1f m/s: the logger runs before the launch "
                   "and after the stop, §2.4.2), or one that runs into the end of the record "
                   "with the vehicle stopping into it, reads \"rest\". %zu channel(s) without a "
                   "flag. "
                   "Flags and thresholds: docs/ingest.md.</p>\n",
                rows, fails, REST_V, clean);
}

sr_status sr_vreport_profile(sr_html *h, const char *name, const sr_profile *p,
                             const double *sx, const double *sz, size_t ns, sr_error *err)
{
    double *x = malloc((p->n ? p->n : 1) * sizeof *x);
    if (!x)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "profile figure");
    for (size_t i = 0; i < p->n; i++)
        x[i] = p->x0 + p->dx * (double)i;
    char title[200];
    snprintf(title, sizeof title, "Profile %s", name);
    sr_plot *pl = sr_plot_new(title, "distance x (m)", "elevation z (m)", 0);
    sr_plot_size(pl, OVERLAY_W, OVERLAY_H);
    sr_plot_line(pl, x, p->z, p->n, "rebuilt profile", SR_PLOT_SOLID);
    if (sx && sz && ns)
        sr_plot_line(pl, sx, sz, ns, "survey points", SR_PLOT_POINTS);
    char cap[300];
    snprintf(cap, sizeof cap, "Trail profile %s (%zu points every %.3g m) with %zu survey points.",
             name, p->n, p->dx, ns);
    sr_status st = sr_html_figure(h, pl, cap, err);
    sr_plot_free(pl);
    free(x);
    return st;
}

sr_status sr_vreport_roughness(sr_html *h, const char *title, const double *n, size_t nn,
                               const double *const *psd, const char *const *names,
                               const sr_plot_style *styles, size_t nseries,
                               const sr_powerlaw *fit, sr_error *err)
{
    sr_plot *pl = sr_plot_new(title, "wavenumber n (cycle/m)", "PSD (m^2/(cycle/m))",
                              SR_PLOT_LOGX | SR_PLOT_LOGY);
    sr_plot_size(pl, FIG_W, FIG_H);
    double lo = INFINITY, hi = -INFINITY, ylo = INFINITY, yhi = -INFINITY;
    for (size_t k = 0; k < nn; k++)
        if (n[k] > 0) {
            lo = fmin(lo, n[k]);
            hi = fmax(hi, n[k]);
        }
    for (size_t s = 0; s < nseries; s++) {
        sr_plot_line(pl, n, psd[s], nn, names[s], styles ? styles[s] : SR_PLOT_SOLID);
        for (size_t k = 0; k < nn; k++)
            if (n[k] > 0 && psd[s][k] > 0) {
                ylo = fmin(ylo, psd[s][k]);
                yhi = fmax(yhi, psd[s][k]);
            }
    }
    if (isfinite(lo) && hi > lo) {
        double fx[64], fy[64];
        if (fit) {
            /* this segment's own fit of eq. 2.1 (snowride-spectral fit) */
            for (int k = 0; k < 64; k++) {
                fx[k] = lo * pow(hi / lo, k / 63.0);
                fy[k] = sr_powerlaw_eval(fit, fx[k]);
            }
            char lab[96];
            snprintf(lab, sizeof lab, "fit eq. 2.1: c0 %.3g, s1 %.3g, s2 %.3g", fit->c0, fit->s1,
                     fit->s2);
            sr_plot_line(pl, fx, fy, 64, lab, SR_PLOT_SOLID);
        }
        /* the seed's trail curves (Table 2.5, eq. 2.1), dashed */
        for (int b = 0; b < 3; b++) {
            sr_powerlaw law = sr_powerlaw_trail((sr_trail_bound)b);
            for (int k = 0; k < 64; k++) {
                fx[k] = lo * pow(hi / lo, k / 63.0);
                fy[k] = sr_powerlaw_eval(&law, fx[k]);
            }
            sr_plot_line(pl, fx, fy, 64, b == 1 ? "Table 2.5 (lower, mean, upper)" : "",
                         SR_PLOT_DASHED);
        }
        /* reference terrains: Fig. 2.8's (smooth road, pasture, ...) and the
         * ISO 8608 class boundaries A/B, C/D, E/F, G/H, dotted */
        double rx[2] = {lo, hi};
        for (size_t t = 0; t < sr_terrain_count(); t++) {
            const sr_terrain *tr = sr_terrain_at(t);
            double ry[2] = {sr_terrain_eval(tr, lo), sr_terrain_eval(tr, hi)};
            sr_plot_line(pl, rx, ry, 2, t == 0 ? "reference terrains (Fig. 2.8)" : "",
                         SR_PLOT_DOTTED);
        }
        for (size_t c = 0; c < sizeof ISO8608_LIMITS / sizeof *ISO8608_LIMITS; c += 2) {
            double g0 = ISO8608_LIMITS[c] * 1e-6;
            double ry[2] = {g0 * pow(lo / ISO8608_N0, -2.0), g0 * pow(hi / ISO8608_N0, -2.0)};
            sr_plot_line(pl, rx, ry, 2, c == 0 ? "ISO 8608 A/B, C/D, E/F, G/H" : "",
                         SR_PLOT_DOTTED);
        }
        sr_plot_xrange(pl, lo, hi);
        if (isfinite(ylo) && yhi > ylo)
            sr_plot_yrange(pl, ylo / 10, yhi * 10);
    }
    char terrains[400] = "";
    for (size_t t = 0, len = 0; t < sr_terrain_count(); t++) {
        int w = snprintf(terrains + len, sizeof terrains - len, "%s%s", t ? ", " : "",
                         sr_terrain_at(t)->name);
        if (w > 0 && (size_t)w < sizeof terrains - len)
            len += (size_t)w;
    }
    char cap[900];
    snprintf(cap, sizeof cap,
             "%s, with the seed's trail curves (Table 2.5 lower, mean and upper, eq. 2.1, dashed) "
             "and reference terrains (dotted: %s from Fig. 2.8's source, then the ISO 8608 class "
             "boundaries A/B, C/D, E/F, G/H, Gd(n) = Gd(n0)(n/n0)^-2, n0 = 0.1 cycle/m).",
             title, terrains);
    sr_status st = sr_html_figure(h, pl, cap, err);
    sr_plot_free(pl);
    return st;
}

/* One ratio cell, coloured against the acceptance band. */
static void ratio_cell(sr_html *h, double v, const char *note, double lo, double hi)
{
    if (!isfinite(v)) {
        sr_html_raw(h, "<td class=\"na\" title=\"");
        sr_html_text(h, note);
        sr_html_raw(h, "\">&ndash;</td>");
        return;
    }
    sr_html_raw(h, "<td class=\"%s\">%.3g</td>", v >= lo && v <= hi ? "in" : "out", v);
}

/* A comparability cell: a ratio within tol of 1 is fine. */
static void check_cell(sr_html *h, double v, double tol)
{
    if (!isfinite(v))
        sr_html_raw(h, "<td class=\"na\">&ndash;</td>");
    else
        sr_html_raw(h, "<td class=\"%s\">%.3f</td>", fabs(v - 1.0) <= tol ? "in" : "out", v);
}

static const char *const SUMMARY_CH[] = {"Azl", "Axl", "phi_pc", "Azs"};

/* Series of a comparison with this label, -1 when absent. */
static int series_of(const sr_cmp *c, const char *label)
{
    for (size_t s = 1; s < c->nseries; s++)
        if (strcmp(c->label[s], label) == 0)
            return (int)s;
    return -1;
}

/* ISO/TS 18571 Table 2: a rating above this is "fair" or better (green). */
#define ISO_FAIR 0.58

static void summary_row(sr_html *h, const sr_cmp *c, const sr_comparable *k, const char *run,
                        const char *href, double lo, double hi)
{
    sr_html_raw(h, "<tr><td class=\"l\"><a href=\"%s", href);
    sr_html_text(h, run);
    sr_html_raw(h, ".html\">");
    sr_html_text(h, run);
    sr_html_raw(h, "</a></td><td class=\"l\">");
    sr_html_text(h, c->nseries > 1 ? c->label[1] : "");
    sr_html_raw(h, "</td>");
    check_cell(h, k->speed_ratio[1], k->tol);
    if (isfinite(k->coverage[1]))
        sr_html_raw(h, "<td class=\"%s\" title=\"of %.1f-%.1f m: %.0f %% of the field run's "
                       "%.1f-%.1f m, the part the profile carries the vehicle over\">%.0f %%</td>",
                    k->coverage[1] >= 1 - k->tol ? "in" : "out", k->use_lo, k->use_hi,
                    100 * k->profile_share, k->field_lo, k->field_hi, 100 * k->coverage[1]);
    else
        sr_html_raw(h, "<td class=\"na\">&ndash;</td>");
    char note[SR_CMP_NOTE];
    for (size_t i = 0; i < sizeof SUMMARY_CH / sizeof *SUMMARY_CH; i++) {
        const sr_cmp_channel *ch = sr_cmp_find(c, SUMMARY_CH[i]);
        snprintf(note, sizeof note, "channel not compared");
        double v = ch ? sr_cmp_ratio(ch, SR_CM_RMS, 1, note, sizeof note) : NAN;
        ratio_cell(h, v, note, lo, hi);
    }
    const char *mean_ch[] = {"Dcs", "Dll"};
    for (size_t i = 0; i < 2; i++) {
        const sr_cmp_channel *ch = sr_cmp_find(c, mean_ch[i]);
        snprintf(note, sizeof note, "channel not compared");
        ratio_cell(h, ch ? sr_cmp_ratio(ch, SR_CM_MEAN, 1, note, sizeof note) : NAN, note, lo, hi);
    }
    /* the Vxl initial slope tests traction and drag under the replayed torque */
    int tq = series_of(c, "Sim_torque");
    const sr_cmp_channel *vx = sr_cmp_find(c, "Vxl");
    snprintf(note, sizeof note, "no torque-driven simulation");
    ratio_cell(h, vx && tq > 0 ? sr_cmp_ratio(vx, SR_CM_INIT_SLOPE, (size_t)tq, note, sizeof note) : NAN,
               note, lo, hi);
    const sr_cmp_channel *az = sr_cmp_find(c, "Azl");
    double iso = az && c->nseries > 1 ? az->cell[SR_CM_ISO_OVERALL][1].v : NAN;
    sr_html_raw(h, "<td class=\"%s\">%s", isfinite(iso) && iso > ISO_FAIR ? "in" : "out",
                isfinite(iso) ? sr_iso18571_grade(iso) : "&ndash;");
    if (isfinite(iso))
        sr_html_raw(h, " (%.2f)", iso);
    sr_html_raw(h, "</td><td class=\"l%s\">%zu</td></tr>\n", k->nwarn ? " flag" : "", k->nwarn);
}

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Median of the finite values, NaN when none. */
static double median_of(double *v, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i]))
            v[k++] = v[i];
    if (!k)
        return NAN;
    qsort(v, k, sizeof *v, cmp_dbl);
    return k % 2 ? v[k / 2] : 0.5 * (v[k / 2 - 1] + v[k / 2]);
}

/* Per segment: the median over its runs of the summary's ratios. */
static void segment_table(sr_html *h, const sr_cmp *const *cmps, const sr_comparable *comps,
                          const char *const *segs, size_t n, double lo, double hi)
{
    sr_html_raw(h, "<h3>Per segment (median over its runs)</h3><div class=\"sr-table\"><table><tr>"
                   "<th class=\"l\">segment</th><th>runs</th><th>speed ratio</th>");
    for (size_t i = 0; i < sizeof SUMMARY_CH / sizeof *SUMMARY_CH; i++)
        sr_html_raw(h, "<th>%s RMS</th>", SUMMARY_CH[i]);
    sr_html_raw(h, "<th>Dcs mean</th><th>Dll mean</th></tr>\n");
    for (size_t a = 0; a < n; a++) {
        bool seen = false;
        for (size_t b = 0; b < a && !seen; b++)
            seen = strcmp(segs[a], segs[b]) == 0;
        if (seen)
            continue;
        enum { NCOL = 7 };
        double *col[NCOL];
        size_t k = 0;
        for (int c = 0; c < NCOL; c++)
            col[c] = calloc(n, sizeof(double));
        bool ok = true;
        for (int c = 0; c < NCOL; c++)
            ok &= col[c] != NULL;
        for (size_t r = a; r < n && ok; r++) {
            if (strcmp(segs[r], segs[a]) != 0)
                continue;
            char note[SR_CMP_NOTE];
            col[0][k] = comps[r].speed_ratio[1];
            for (size_t i = 0; i < 4; i++) {
                const sr_cmp_channel *ch = sr_cmp_find(cmps[r], SUMMARY_CH[i]);
                col[1 + i][k] = ch ? sr_cmp_ratio(ch, SR_CM_RMS, 1, note, sizeof note) : NAN;
            }
            const sr_cmp_channel *dc = sr_cmp_find(cmps[r], "Dcs"), *dl = sr_cmp_find(cmps[r], "Dll");
            col[5][k] = dc ? sr_cmp_ratio(dc, SR_CM_MEAN, 1, note, sizeof note) : NAN;
            col[6][k] = dl ? sr_cmp_ratio(dl, SR_CM_MEAN, 1, note, sizeof note) : NAN;
            k++;
        }
        sr_html_raw(h, "<tr><td class=\"l\">");
        sr_html_text(h, segs[a]);
        sr_html_raw(h, "</td><td>%zu</td>", k);
        for (int c = 0; c < NCOL && ok; c++) {
            double m = median_of(col[c], k);
            if (c == 0)
                check_cell(h, m, comps[a].tol);
            else
                ratio_cell(h, m, "no value", lo, hi);
        }
        sr_html_raw(h, "</tr>\n");
        for (int c = 0; c < NCOL; c++)
            free(col[c]);
    }
    sr_html_raw(h, "</table></div>\n");
}

/* The five ISO/TS 18571 scores in the order of a cell: overall, corridor,
 * phase, magnitude, slope. */
static const sr_cmp_metric ISO_PARTS[5] = {SR_CM_ISO_OVERALL, SR_CM_ISO_CORRIDOR, SR_CM_ISO_PHASE,
                                           SR_CM_ISO_MAGNITUDE, SR_CM_ISO_SLOPE};

/* One ISO/TS 18571 cell: the rating's grade and overall score, and under it
 * the corridor (Z), phase (P), magnitude (M) and slope (S) scores. */
static void iso_cell(sr_html *h, const double v[5], const char *note)
{
    if (!isfinite(v[0])) {
        sr_html_raw(h, "<td class=\"na\" title=\"");
        sr_html_text(h, note && note[0] ? note : "not rated");
        sr_html_raw(h, "\">&ndash;</td>");
        return;
    }
    sr_html_raw(h, "<td class=\"%s\">%s %.2f<br><small>Z %.2f P %.2f M %.2f S %.2f</small></td>",
                v[0] > ISO_FAIR ? "in" : "out", sr_iso18571_grade(v[0]), v[0], v[1], v[2], v[3],
                v[4]);
}

enum { ISO_MAXCH = 24 };
/* The channels compared on any run, in the first run's order. */
static size_t iso_channels(const sr_cmp *const *cmps, size_t n, const char **names)
{
    size_t k = 0;
    for (size_t r = 0; r < n; r++)
        for (size_t i = 0; i < cmps[r]->nchannels && k < ISO_MAXCH; i++) {
            bool seen = false;
            for (size_t j = 0; j < k && !seen; j++)
                seen = strcmp(names[j], cmps[r]->ch[i].name) == 0;
            if (!seen)
                names[k++] = cmps[r]->ch[i].name;
        }
    return k;
}

static void iso_header(sr_html *h, const char *first, const char *second, const char **names,
                       size_t nch)
{
    sr_html_raw(h, "<div class=\"sr-table\"><table><tr><th class=\"l\">%s</th><th class=\"l\">%s</th>",
                first, second);
    for (size_t i = 0; i < nch; i++) {
        sr_html_raw(h, "<th>");
        sr_html_text(h, names[i]);
        sr_html_raw(h, "</th>");
    }
    sr_html_raw(h, "</tr>\n");
}

/* ISO/TS 18571 of the first simulation against the field, per run and
 * channel, then per segment (the median of each score over its runs; the
 * grade is the median rating's). */
static void iso_tables(sr_html *h, const sr_cmp *const *cmps, const char *const *runs,
                       const char *const *segs, size_t n, const char *href)
{
    const char *names[ISO_MAXCH];
    size_t nch = iso_channels(cmps, n, names);
    sr_html_raw(h, "<h3>ISO/TS 18571 per run and channel</h3>\n");
    iso_header(h, "Run", "series", names, nch);
    for (size_t r = 0; r < n; r++) {
        const sr_cmp *c = cmps[r];
        sr_html_raw(h, "<tr><td class=\"l\"><a href=\"%s", href);
        sr_html_text(h, runs[r]);
        sr_html_raw(h, ".html\">");
        sr_html_text(h, runs[r]);
        sr_html_raw(h, "</a></td><td class=\"l\">");
        sr_html_text(h, c->nseries > 1 ? c->label[1] : "");
        sr_html_raw(h, "</td>");
        for (size_t i = 0; i < nch; i++) {
            const sr_cmp_channel *ch = sr_cmp_find(c, names[i]);
            double v[5];
            for (int m = 0; m < 5; m++)
                v[m] = ch && c->nseries > 1 ? ch->cell[ISO_PARTS[m]][1].v : NAN;
            iso_cell(h, v, ch && c->nseries > 1 ? ch->cell[SR_CM_ISO_OVERALL][1].note
                                                : "channel not compared");
        }
        sr_html_raw(h, "</tr>\n");
    }
    sr_html_raw(h, "</table></div>\n");
    if (!segs)
        return;
    sr_html_raw(h, "<h3>ISO/TS 18571 per segment (median over its runs)</h3>\n");
    iso_header(h, "segment", "runs", names, nch);
    double *col = calloc(n ? n : 1, sizeof *col);
    for (size_t a = 0; a < n && col; a++) {
        bool seen = false;
        for (size_t b = 0; b < a && !seen; b++)
            seen = strcmp(segs[a], segs[b]) == 0;
        if (seen)
            continue;
        size_t nr = 0;
        for (size_t r = a; r < n; r++)
            nr += strcmp(segs[r], segs[a]) == 0;
        sr_html_raw(h, "<tr><td class=\"l\">");
        sr_html_text(h, segs[a]);
        sr_html_raw(h, "</td><td class=\"l\">%zu</td>", nr);
        for (size_t i = 0; i < nch; i++) {
            double v[5];
            for (int m = 0; m < 5; m++) {
                size_t k = 0;
                for (size_t r = a; r < n; r++) {
                    const sr_cmp_channel *ch = sr_cmp_find(cmps[r], names[i]);
                    if (strcmp(segs[r], segs[a]) == 0)
                        col[k++] = ch && cmps[r]->nseries > 1 ? ch->cell[ISO_PARTS[m]][1].v : NAN;
                }
                v[m] = median_of(col, k);
            }
            iso_cell(h, v, "no run of the segment rated");
        }
        sr_html_raw(h, "</tr>\n");
    }
    free(col);
    sr_html_raw(h, "</table></div>\n<p class=\"note\">ISO/TS 18571:2014 objective rating of the "
                   "first simulation against the field run on the common distance grid of the "
                   "window: grade and overall rating R = 0.4 Z + 0.2 P + 0.2 M + 0.2 S (excellent "
                   "&gt; 0.94, good &gt; 0.8, fair &gt; 0.58, else poor; green from fair), with "
                   "the corridor (Z), phase (P), magnitude (M) and slope (S) scores under it "
                   "(docs/validate.md). Hover a dash for the reason it is empty.</p>\n");
}

void sr_vreport_summary(sr_html *h, const sr_cmp *const *cmps, const sr_comparable *comps,
                        const char *const *runs, const char *const *segs, size_t n, double lo,
                        double hi, const char *href)
{
    sr_html_raw(h, "<div class=\"sr-table\"><table><tr><th class=\"l\">Run</th>"
                   "<th class=\"l\">series</th><th>speed ratio</th><th>distance covered</th>");
    for (size_t i = 0; i < sizeof SUMMARY_CH / sizeof *SUMMARY_CH; i++)
        sr_html_raw(h, "<th>%s RMS</th>", SUMMARY_CH[i]);
    sr_html_raw(h, "<th>Dcs mean</th><th>Dll mean</th><th>Vxl init. slope (torque)</th>"
                   "<th>ISO 18571 Azl</th><th class=\"l\">warnings</th></tr>\n");
    for (size_t r = 0; r < n; r++)
        summary_row(h, cmps[r], &comps[r], runs[r], href, lo, hi);
    sr_html_raw(h, "</table></div>\n<p class=\"note\">Ratios simulated / measured of the first "
                   "simulation (Sim_track when present: it rides the field run's stretch at its "
                   "speed); green inside the acceptance band %.2g&ndash;%.2g, red outside; the "
                   "speed ratio (median Vxl over the window) and the share the simulation covers of "
                   "the field run's flag-to-flag range, cut to the part the segment's profile "
                   "carries the whole vehicle over (hover for it: a 3.8 m vehicle loses up to its "
                   "length of a profile measured from limit to limit; the window is cut alike), "
                   "are green within %.0f %%. The Vxl "
                   "initial slope comes from Sim_torque (the replayed drive torque, §4.3.1). "
                   "ISO/TS 18571 grades of the overall rating: excellent &gt; 0.94, good &gt; "
                   "0.8, fair &gt; 0.58, poor. Sim_LP (marked runs) rides the profile low-pass "
                   "filtered in time at the run's speed (1 dB at 25 Hz, 45 dB at 40 Hz, §4.3.1): "
                   "at 7&ndash;22 m/s that removes wavelengths shorter than 0.2&ndash;0.9 m, which "
                   "the ski bridges anyway (§2.5.1), so Sim_LP staying within a few per cent of "
                   "the unfiltered simulation says the ride metrics do not come from the "
                   "profile's shortest wavelengths. Hover a dash for the reason it is empty.</p>\n",
                lo, hi, 100 * (n ? comps[0].tol : SR_COMPARABLE_TOL));
    bool cal = false; /* pipeline --calibrate: Sim_cal rides the calibrated vehicle */
    for (size_t r = 0; r < n && !cal; r++)
        cal = series_of(cmps[r], "Sim_cal") > 0;
    if (cal)
        sr_html_raw(h, "<p>Calibrated vehicle (Sim_cal on each run's page): <a href=\"../calibrate/"
                       "index.html\">calibration report</a> (Table 4.3 default and calibrated side "
                       "by side, parameter intervals).</p>\n");
    if (segs && n)
        segment_table(h, cmps, comps, segs, n, lo, hi);
    if (n)
        iso_tables(h, cmps, runs, segs, n, href);
    bool any = false;
    for (size_t r = 0; r < n; r++)
        for (size_t w = 0; w < comps[r].nwarn; w++) {
            if (!any)
                sr_html_raw(h, "<p class=\"flag\">Comparability warnings:</p><ul class=\"flag\">");
            any = true;
            sr_html_raw(h, "<li>");
            sr_html_text(h, runs[r]);
            sr_html_raw(h, ": ");
            sr_html_text(h, comps[r].warn[w]);
            sr_html_raw(h, "</li>");
        }
    if (any)
        sr_html_raw(h, "</ul>\n");
}
