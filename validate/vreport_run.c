/* vreport_run.c — one run's section of the report (vreport.h): the seed's
 * figures (Fig. 4.1 time histories, 4.2 PSDs, 4.3/4.5 velocities and CM
 * course, 4.7 suspension deflections, 4.10 velocity histograms) as overlays
 * of the measured and simulated series, a ratio chart and Tables 4.3/4.4. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/channels.h"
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
/* PSD overlays are drawn to 30 Hz: above, the logger's 40 Hz anti-alias
 * filters dominate (§2.4.1) and the ride content is below 20 Hz (Fig. 4.2). */
#define PSD_PLOT_FMAX 30.0

static const char *describe(const char *name)
{
    const sr_canonical *c = sr_canonical_find(name);
    return c && c->what ? c->what : name;
}

/* ---- one run ---- */

static sr_status overlay(sr_html *h, const sr_cmp *c, const sr_cmp_channel *ch, const char *run,
                         sr_error *err)
{
    char title[160], ylab[120], cap[400];
    snprintf(title, sizeof title, "%s: %s", run, ch->name);
    snprintf(ylab, sizeof ylab, "%s (%s)", ch->name, ch->unit[0] ? ch->unit : "-");
    sr_plot *p = sr_plot_new(title, c->align == SR_ALIGN_DISTANCE ? "distance travelled (m)"
                                                                  : "time (s)",
                             ylab, 0);
    sr_plot_size(p, OVERLAY_W, OVERLAY_H);
    for (size_t s = 0; s < c->nseries; s++)
        sr_plot_line(p, c->grid, ch->grid[s], c->ngrid, c->label[s], SR_PLOT_SOLID);
    snprintf(cap, sizeof cap, "%s, run %s: %s against %s over the window (%s).", describe(ch->name),
             run, c->label[0], c->nseries > 1 ? "the simulations" : "itself",
             c->align == SR_ALIGN_DISTANCE ? "aligned by distance travelled" : "aligned by time");
    sr_status st = sr_html_figure(h, p, cap, err);
    sr_plot_free(p);
    return st;
}

static sr_status psd_overlay(sr_html *h, const sr_cmp *c, const sr_cmp_channel *ch,
                             const char *run, sr_error *err)
{
    char title[160], ylab[120], cap[400];
    snprintf(title, sizeof title, "%s: PSD of %s", run, ch->name);
    snprintf(ylab, sizeof ylab, "PSD ((%s)^2/Hz)", ch->unit[0] ? ch->unit : "1");
    sr_plot *p = sr_plot_new(title, "frequency (Hz)", ylab, SR_PLOT_LOGY);
    sr_plot_size(p, FIG_W, FIG_H);
    for (size_t s = 0; s < c->nseries; s++)
        if (ch->psd[s])
            sr_plot_line(p, ch->psd_f[s], ch->psd[s], ch->psd_n[s], c->label[s], SR_PLOT_SOLID);
    sr_plot_xrange(p, 0.0, PSD_PLOT_FMAX);
    char f0[32];
    sr_vtable_format(ch->cell[SR_CM_PSD_PEAK][0].v, f0, sizeof f0);
    snprintf(cap, sizeof cap,
             "Welch PSD of %s over the window (Hann, 75 %% overlap), run %s; dominant peak of "
             "%s at %s Hz.",
             ch->name, run, c->label[0], f0);
    sr_status st = sr_html_figure(h, p, cap, err);
    sr_plot_free(p);
    return st;
}

/* One figure against each series' own time: y[s] of channel ch (NULL:
 * the distance travelled, Fig. 4.5's Xg), or its time derivative. */
static sr_status time_figure(sr_html *h, const sr_cmp *c, const sr_cmp_channel *ch, bool rate,
                             const char *fig, const char *run, sr_error *err)
{
    char title[160], ylab[120], cap[400];
    const char *name = ch ? ch->name : "Xg";
    const char *unit = ch ? (ch->unit[0] ? ch->unit : "-") : "m";
    snprintf(title, sizeof title, "%s: %s%s vs time", run, rate ? "d/dt " : "", name);
    snprintf(ylab, sizeof ylab, "%s%s (%s%s)", rate ? "d" : "", name, unit, rate ? "/s" : "");
    sr_plot *p = sr_plot_new(title, "time (s, each series' clock)", ylab, 0);
    sr_plot_size(p, OVERLAY_W, OVERLAY_H);
    double *buf = malloc(c->ngrid * sizeof *buf);
    for (size_t s = 0; s < c->nseries && buf; s++) {
        const double *t = c->tgrid[s], *y = ch ? ch->grid[s] : c->grid;
        if (!t || !y)
            continue;
        for (size_t k = 0; k < c->ngrid; k++) {
            if (!rate) {
                buf[k] = y[k];
                continue;
            }
            size_t a = k ? k - 1 : k, b = k + 1 < c->ngrid ? k + 1 : k;
            double dt = t[b] - t[a];
            buf[k] = dt > 0 ? (y[b] - y[a]) / dt : NAN;
        }
        sr_plot_line(p, t, buf, c->ngrid, c->label[s], SR_PLOT_SOLID);
    }
    free(buf);
    snprintf(cap, sizeof cap, "%s (the seed's %s), run %s, over the window: %s against %s, each "
             "against its own time.", rate ? "suspension velocity" : describe(name), fig, run,
             c->label[0], c->nseries > 1 ? "the simulations" : "itself");
    sr_status st = sr_html_figure(h, p, cap, err);
    sr_plot_free(p);
    return st;
}

/* Figs. 4.5 (Xg, Zg, pitch vs time), 4.6 (the CM path, Zg over the
 * distance travelled) and 4.9 (suspension velocities vs time). */
static sr_status seed_figures(sr_html *h, const sr_cmp *c, const char *run, sr_error *err)
{
    sr_status st = SR_OK;
    if (c->align != SR_ALIGN_DISTANCE)
        return SR_OK;
    sr_html_raw(h, "<h3>The seed's Figs. 4.5, 4.6, 4.9</h3>\n<div class=\"sr-grid\">\n");
    st = time_figure(h, c, NULL, false, "Fig. 4.5", run, err);
    const char *f45[] = {"Zg", "phi_c"};
    for (size_t i = 0; i < 2 && st == SR_OK; i++) {
        const sr_cmp_channel *ch = sr_cmp_find(c, f45[i]);
        if (ch)
            st = time_figure(h, c, ch, false, "Fig. 4.5", run, err);
    }
    const sr_cmp_channel *zg = sr_cmp_find(c, "Zg");
    if (st == SR_OK && zg) {
        sr_plot *p = sr_plot_new("CM path", "distance travelled (m)", "Zg (m)", 0);
        sr_plot_size(p, OVERLAY_W, OVERLAY_H);
        for (size_t s = 0; s < c->nseries; s++)
            sr_plot_line(p, c->grid, zg->grid[s], c->ngrid, c->label[s], SR_PLOT_SOLID);
        st = sr_html_figure(h, p, "The frame CM's path, Zg over the distance travelled (the seed's "
                                  "Fig. 4.6).", err);
        sr_plot_free(p);
    }
    const char *f49[] = {"Dcs", "Dll", "Dlr", "Dp"};
    for (size_t i = 0; i < 4 && st == SR_OK; i++) {
        const sr_cmp_channel *ch = sr_cmp_find(c, f49[i]);
        if (ch)
            st = time_figure(h, c, ch, true, "Fig. 4.9", run, err);
    }
    sr_html_raw(h, "</div>\n");
    return st;
}

static sr_status histogram(sr_html *h, const sr_cmp *c, const sr_cmp_channel *ch,
                           const char *run, sr_error *err)
{
    char title[160], xlab[120], cap[400];
    snprintf(title, sizeof title, "%s: velocity of %s", run, ch->name);
    snprintf(xlab, sizeof xlab, "d%s/dt (%s/s)", ch->name, ch->unit[0] ? ch->unit : "1");
    sr_plot *p = sr_plot_new(title, xlab, "share of samples (%)", 0);
    sr_plot_size(p, FIG_W, FIG_H);
    double *pct = malloc(ch->hist_bins * sizeof *pct);
    if (!pct) {
        sr_plot_free(p);
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "histogram");
    }
    for (size_t s = 0; s < c->nseries; s++) {
        if (!ch->hist[s])
            continue;
        for (size_t b = 0; b < ch->hist_bins; b++)
            pct[b] = 100.0 * ch->hist[s][b];
        sr_plot_histogram(p, ch->hist_edges, pct, ch->hist_bins, c->label[s]);
    }
    free(pct);
    snprintf(cap, sizeof cap,
             "Histogram of the %s velocity (central differences) over the window, run %s: span, "
             "centre shift and mode are in the table (§4.3.2, Fig. 4.10).",
             ch->name, run);
    sr_status st = sr_html_figure(h, p, cap, err);
    sr_plot_free(p);
    return st;
}

/* Ratio chart: sim/field for the Table 4.3 and 4.4 metrics, one point per
 * row, one series per simulation, the line of ratio 1 for reference. */
static sr_status ratio_chart(sr_html *h, const sr_cmp *c, const char *run, sr_error *err)
{
    double idx[64], r[SR_CMP_MAX_SERIES][64];
    char legend[2048] = "";
    size_t k = 0, len = 0;
    const char *const *lists[2] = {SR_VTABLE_43_CHANNELS, SR_VTABLE_44_CHANNELS};
    const size_t nlists[2] = {SR_VTABLE_43_NCHANNELS, SR_VTABLE_44_NCHANNELS};
    const sr_cmp_metric *mets[2] = {SR_VTABLE_43_METRICS, SR_VTABLE_44_METRICS};
    const size_t nmets[2] = {SR_VTABLE_43_NMETRICS, SR_VTABLE_44_NMETRICS};
    for (int t = 0; t < 2; t++)
        for (size_t i = 0; i < nlists[t]; i++) {
            const sr_cmp_channel *ch = sr_cmp_find(c, lists[t][i]);
            if (!ch)
                continue;
            for (size_t m = 0; m < nmets[t] && k < 64; m++) {
                idx[k] = (double)(k + 1);
                for (size_t s = 1; s < c->nseries; s++) {
                    char note[SR_CMP_NOTE];
                    r[s][k] = sr_cmp_ratio(ch, mets[t][m], s, note, sizeof note);
                }
                int w = snprintf(legend + len, sizeof legend - len, "%s%zu %s %s", k ? "; " : "",
                                 k + 1, ch->name, sr_cmp_metric_get(mets[t][m])->label);
                if (w > 0 && (size_t)w < sizeof legend - len)
                    len += (size_t)w;
                k++;
            }
        }
    if (k == 0 || c->nseries < 2)
        return SR_OK;
    char title[160];
    snprintf(title, sizeof title, "%s: ratio simulated / measured", run);
    sr_plot *p = sr_plot_new(title, "row (see caption)", "ratio sim/field", 0);
    sr_plot_size(p, OVERLAY_W, FIG_H);
    double one_x[2] = {0.5, (double)k + 0.5}, one_y[2] = {1.0, 1.0};
    sr_plot_line(p, one_x, one_y, 2, "ratio 1", SR_PLOT_DASHED);
    for (size_t s = 1; s < c->nseries; s++)
        sr_plot_line(p, idx, r[s], k, c->label[s], SR_PLOT_POINTS);
    sr_plot_xrange(p, 0.5, (double)k + 0.5);
    char cap[2300];
    snprintf(cap, sizeof cap, "Ratios of the Table 4.3/4.4 metrics, run %s. Rows: %s.", run,
             legend);
    sr_status st = sr_html_figure(h, p, cap, err);
    sr_plot_free(p);
    return st;
}

/* The full metrics table of a run in HTML, flagged cells with their notes. */
static void metrics_table(sr_html *h, const sr_cmp *c)
{
    sr_html_raw(h, "<div class=\"sr-table\"><table><tr><th class=\"l\">Channel</th>"
                   "<th class=\"l\">Metric</th><th class=\"l\">Unit</th>");
    for (size_t s = 0; s < c->nseries; s++) {
        sr_html_raw(h, "<th>");
        sr_html_text(h, c->label[s]);
        sr_html_raw(h, "</th>");
    }
    for (size_t s = 1; s < c->nseries; s++) {
        sr_html_raw(h, "<th>");
        sr_html_text(h, c->label[s]);
        sr_html_raw(h, " vs %s</th>", c->label[0]);
    }
    if (c->nseries > 2)
        sr_html_raw(h, "<th>Mean ratio</th>");
    sr_html_raw(h, "</tr>\n");
    char (*notes)[SR_CMP_NOTE] = malloc(256 * sizeof *notes);
    size_t nnotes = 0;
    for (size_t i = 0; i < c->nchannels; i++) {
        const sr_cmp_channel *ch = &c->ch[i];
        bool first = true;
        for (int m = 0; m < SR_CM_COUNT; m++) {
            if (!ch->applies[m])
                continue;
            const sr_cmp_metric_info *mi = sr_cmp_metric_get((sr_cmp_metric)m);
            char unit[64];
            sr_cmp_metric_unit((sr_cmp_metric)m, ch->unit, c->align, unit, sizeof unit);
            sr_html_raw(h, "<tr><td class=\"l\">%s</td><td class=\"l\">", first ? ch->name : "");
            first = false;
            sr_html_text(h, mi->label);
            sr_html_raw(h, "</td><td class=\"l\">");
            sr_html_text(h, unit);
            sr_html_raw(h, "</td>");
            for (size_t s = 0; s < 2 * c->nseries - 1 + (c->nseries > 2); s++) {
                double v;
                char note[SR_CMP_NOTE] = "";
                if (s < c->nseries) {
                    v = ch->cell[m][s].v;
                    snprintf(note, sizeof note, "%s", ch->cell[m][s].note);
                } else if (s < 2 * c->nseries - 1) {
                    v = sr_cmp_ratio(ch, (sr_cmp_metric)m, s - c->nseries + 1, note, sizeof note);
                } else {
                    v = sr_cmp_mean_ratio(c, ch, (sr_cmp_metric)m, note, sizeof note);
                }
                if (isfinite(v)) {
                    sr_html_raw(h, "<td>%.4g</td>", v);
                } else if (note[0] && notes && nnotes < 256) {
                    size_t id = nnotes;
                    for (size_t q = 0; q < nnotes; q++)
                        if (strcmp(notes[q], note) == 0)
                            id = q;
                    if (id == nnotes)
                        snprintf(notes[nnotes++], SR_CMP_NOTE, "%s", note);
                    sr_html_raw(h, "<td class=\"flag\" title=\"");
                    sr_html_text(h, note);
                    sr_html_raw(h, "\">&ndash; [%zu]</td>", id + 1);
                } else {
                    sr_html_raw(h, "<td class=\"flag\">&ndash;</td>");
                }
            }
            sr_html_raw(h, "</tr>\n");
        }
    }
    sr_html_raw(h, "</table></div>\n");
    if (nnotes) {
        sr_html_raw(h, "<ol class=\"note\">");
        for (size_t q = 0; q < nnotes; q++) {
            sr_html_raw(h, "<li>");
            sr_html_text(h, notes[q]);
            sr_html_raw(h, "</li>");
        }
        sr_html_raw(h, "</ol>\n");
    }
    free(notes);
}

sr_status sr_vreport_run(sr_html *h, const sr_cmp *c, const char *run, sr_error *err)
{
    sr_html_raw(h, "<section id=\"run-");
    sr_html_text(h, run);
    sr_html_raw(h, "\"><h2>Run ");
    sr_html_text(h, run);
    sr_html_raw(h, "</h2>\n<p>Series: ");
    for (size_t s = 0; s < c->nseries; s++) {
        sr_html_raw(h, "%s<b>", s ? ", " : "");
        sr_html_text(h, c->label[s]);
        sr_html_raw(h, "</b> (run ");
        sr_html_text(h, c->run_id[s]);
        sr_html_raw(h, ", abscissa from %s)", c->track_source[s]);
    }
    sr_html_raw(h, ". Window %.2f&ndash;%.2f %s: ", c->lo, c->hi,
                c->align == SR_ALIGN_DISTANCE ? "m" : "s");
    sr_html_text(h, c->window_how);
    sr_html_raw(h, ".</p>\n");
    if (c->nskipped) {
        sr_html_raw(h, "<p class=\"flag\">Not compared: ");
        for (size_t i = 0; i < c->nskipped; i++) {
            sr_html_raw(h, "%s", i ? "; " : "");
            sr_html_text(h, c->skipped[i]);
        }
        sr_html_raw(h, ".</p>\n");
    }
    sr_status st = SR_OK;
    sr_html_raw(h, "<h3>Tables 4.3 and 4.4</h3>\n");
    /* the seed's two tables first, as text in a pre for copy-paste */
    char *txt = NULL;
    size_t tlen = 0;
    FILE *mem = open_memstream(&txt, &tlen);
    if (mem) {
        sr_vtable_print_43(c, run, mem);
        fputc('\n', mem);
        sr_vtable_print_44(c, run, mem);
        fclose(mem);
        sr_html_raw(h, "<div class=\"sr-table\"><pre>");
        sr_html_text(h, txt);
        sr_html_raw(h, "</pre></div>\n");
        free(txt);
    }
    sr_html_raw(h, "<h3>Time histories</h3>\n<div class=\"sr-grid\">\n");
    for (size_t i = 0; i < c->nchannels && st == SR_OK; i++)
        st = overlay(h, c, &c->ch[i], run, err);
    sr_html_raw(h, "</div>\n");
    if (st == SR_OK)
        st = seed_figures(h, c, run, err);
    sr_html_raw(h, "<h3>Spectra and suspension velocities</h3>\n<div class=\"sr-grid\">\n");
    for (size_t i = 0; i < c->nchannels && st == SR_OK; i++)
        if (c->ch[i].applies[SR_CM_PSD_PEAK] && c->ch[i].psd[0])
            st = psd_overlay(h, c, &c->ch[i], run, err);
    for (size_t i = 0; i < c->nchannels && st == SR_OK; i++)
        if (c->ch[i].hist_edges)
            st = histogram(h, c, &c->ch[i], run, err);
    if (st == SR_OK)
        st = ratio_chart(h, c, run, err);
    sr_html_raw(h, "</div>\n<h3>All metrics</h3>\n");
    metrics_table(h, c);
    sr_html_raw(h, "</section>\n");
    return st;
}

