/* vreport.h — the validation report: one self-contained HTML page with
 * inline SVG figures drawn by PLplot (core plot.h), responsive CSS for a
 * phone or a desktop, and no script (nothing to fail in a browser console).
 * Every figure is a <figure class="sr-fig"> holding one <svg>; the page
 * states their number in <meta name="snowride-figures"> so a test can check
 * that each one rendered. */
#ifndef SNOWRIDE_VREPORT_H
#define SNOWRIDE_VREPORT_H

#include <stdbool.h>
#include <stddef.h>
#include "snowride/compare.h"
#include "snowride/plot.h"
#include "snowride/powerlaw.h"
#include "snowride/profile.h"
#include "snowride/runstore.h"
#include "snowride/status.h"

typedef struct sr_html sr_html;

sr_html *sr_html_new(const char *title);
void sr_html_free(sr_html *h);
/* Raw markup (the caller escapes) and escaped text. */
void sr_html_raw(sr_html *h, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void sr_html_text(sr_html *h, const char *text);
/* Render p to SVG and inline it with a caption (escaped). Frees nothing. */
sr_status sr_html_figure(sr_html *h, sr_plot *p, const char *caption, sr_error *err);
size_t sr_html_figure_count(const sr_html *h);
bool sr_html_failed(const sr_html *h);
/* Append the markup of another buffer (built aside, e.g. a table cell). */
void sr_html_raw_buffer(sr_html *h, const sr_html *part);
/* The whole page, written atomically. */
sr_status sr_html_write(const sr_html *h, const char *path, bool force, sr_error *err);

/* ---- report sections ---- */

/* Ingest QA: for every run, the channels whose run.json carries QA flags,
 * and the flags. */
void sr_vreport_qa(sr_html *h, const sr_run *const *runs, size_t nruns);
/* A rebuilt profile with its survey points (sx, sz may be NULL). */
sr_status sr_vreport_profile(sr_html *h, const char *name, const sr_profile *p,
                             const double *sx, const double *sz, size_t ns, sr_error *err);
/* A roughness figure: spatial PSDs (one line per series, names[i]) over
 * wavenumber n (cycle/m), the fitted law of eq. 2.1 when fit is not NULL,
 * the seed's Table 2.5 curves and reference terrains (Fig. 2.8's surfaces,
 * the ISO 8608 class boundaries Gd(n) = Gd(n0) (n/n0)^-2, n0 = 0.1 cycle/m). */
sr_status sr_vreport_roughness(sr_html *h, const char *title, const double *n, size_t nn,
                               const double *const *psd, const char *const *names,
                               const sr_plot_style *styles, size_t nseries,
                               const sr_powerlaw *fit, sr_error *err);
/* One run: overlays on the common abscissa, PSD overlays, velocity
 * histograms, the ratio chart and the metrics tables. */
sr_status sr_vreport_run(sr_html *h, const sr_cmp *c, const char *run, sr_error *err);
/* Summary over runs: per run the headline simulation's speed ratio and
 * distance coverage (comparable.h), its Table 4.3 RMS and Table 4.4 mean
 * ratios coloured against the acceptance band lo..hi, the torque run's Vxl
 * initial slope, the ISO/TS 18571 grade and the warnings; each run links to
 * <href><run>.html. segs (NULL: none) names each run's segment: a table of
 * the medians per segment follows. */
struct sr_comparable;
void sr_vreport_summary(sr_html *h, const sr_cmp *const *cmps, const struct sr_comparable *comps,
                        const char *const *runs, const char *const *segs, size_t n, double lo,
                        double hi, const char *href);

#endif
