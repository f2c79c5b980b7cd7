/* compare.h — one measured run against one or more simulated runs: the
 * metrics of §4.3.1-4.3.2 per channel and series, their ratios, and the
 * aligned data the report draws (docs/validate.md).
 *
 * Series 0 is the measured run ("Field"); series 1.. are simulations
 * ("Sim_orig", "Sim_LP", ...). A metric of a series that cannot be computed
 * (channel missing in that series, unit mismatch, NaN in the window, too few
 * samples) is a flagged empty cell: value NaN and a note saying why —
 * never a silent number. A channel missing from the measured run is listed
 * in the result's skipped list and not compared. */
#ifndef SNOWRIDE_COMPARE_H
#define SNOWRIDE_COMPARE_H

#include <stdbool.h>
#include <stddef.h>
#include "snowride/align.h"
#include "snowride/coast.h"
#include "snowride/runstore.h"
#include "snowride/status.h"

#define SR_CMP_MAX_SERIES 8
#define SR_CMP_NOTE 160

typedef enum sr_cmp_metric {
    SR_CM_MEAN = 0,      /* Table 4.4 Mean */
    SR_CM_STD,           /* Table 4.4 Standard deviation */
    SR_CM_RMS,           /* Table 4.3 RMS */
    SR_CM_PEAK99,        /* Table 4.3 Peak@99% */
    SR_CM_CREST,         /* Table 4.3 Crest factor */
    SR_CM_PEAK99_MEAN,   /* Table 4.4 Peak@99%@Mean */
    SR_CM_CT_MEAN,       /* §4.3.2: central tendency's apparent mean */
    SR_CM_CT_SLOPE,      /* §4.3.2: its slope */
    SR_CM_OSC_AMP,       /* §4.3.1-4.3.2: oscillation amplitude about it (rms) */
    SR_CM_INIT_SLOPE,    /* §4.3.1: initial slope of Vxl */
    SR_CM_CONTACT,       /* §4.3.2: Dp contact ratio at its rear stop */
    SR_CM_VEL_SPAN,      /* §4.3.2 Fig. 4.10: dispersion span of the velocity histogram */
    SR_CM_VEL_SHIFT,     /* shift of its centre of mass from the Field's */
    SR_CM_VEL_MODE,      /* point of maximum occurrence */
    SR_CM_PSD_PEAK,      /* §4.3.1 Fig. 4.2: dominant PSD peak frequency */
    SR_CM_PSD_SHIFT,     /* its shift from the Field's */
    SR_CM_PSD_BAND,      /* band-energy amplitude ratio around the Field's peak */
    SR_CM_ISO_CORRIDOR,  /* ISO/TS 18571 sub-scores and overall rating */
    SR_CM_ISO_PHASE,
    SR_CM_ISO_MAGNITUDE,
    SR_CM_ISO_SLOPE,
    SR_CM_ISO_OVERALL,
    SR_CM_COUNT
} sr_cmp_metric;

/* How a metric's unit follows from the channel's. */
typedef enum { SR_CU_SAME, SR_CU_NONE, SR_CU_PER_X, SR_CU_PER_S, SR_CU_RATE, SR_CU_HZ } sr_cmp_unit;
/* How a simulated value is compared with the Field's. */
typedef enum {
    SR_CC_RATIO,      /* sim / field */
    SR_CC_DIFFERENCE, /* the value is already a difference from the Field (0 for it) */
    SR_CC_OFFSET,     /* compared as sim - field (a location, e.g. a histogram mode) */
    SR_CC_SCORE       /* the value already compares with the Field (1 for it) */
} sr_cmp_kind;

typedef struct sr_cmp_metric_info {
    const char *key;    /* "rms", "peak99", ... (metrics.json / .csv) */
    const char *label;  /* "RMS", "Peak@99%" (the seed's tables) */
    sr_cmp_unit unit;
    sr_cmp_kind kind;
} sr_cmp_metric_info;
const sr_cmp_metric_info *sr_cmp_metric_get(sr_cmp_metric m);
/* Unit text of metric m for a channel of unit u, e.g. "m/s^2", "m/s^2/m". */
void sr_cmp_metric_unit(sr_cmp_metric m, const char *u, sr_align_mode align, char *buf,
                        size_t size);

typedef struct sr_cmp_cell {
    double v;                 /* NaN when flagged */
    char note[SR_CMP_NOTE];   /* why it is empty ("" when v is a number) */
} sr_cmp_cell;

typedef struct sr_cmp_channel {
    char name[64], unit[32];
    bool applies[SR_CM_COUNT];                         /* metric computed for this channel */
    sr_cmp_cell cell[SR_CM_COUNT][SR_CMP_MAX_SERIES];
    double *grid[SR_CMP_MAX_SERIES];                   /* values on the common grid (NaN gaps) */
    /* PSD (frame channels) */
    size_t psd_n[SR_CMP_MAX_SERIES];
    double *psd_f[SR_CMP_MAX_SERIES], *psd[SR_CMP_MAX_SERIES];
    /* velocity histogram (suspension channels), shared edges */
    size_t hist_bins;
    double *hist_edges;
    double *hist[SR_CMP_MAX_SERIES];                   /* fraction of samples per bin */
} sr_cmp_channel;

typedef struct sr_cmp_opts {
    sr_align_mode align;       /* distance (default) or time */
    double dx;                 /* grid step: m (distance, default 0.05 = the profile spacing) */
    double dt;                 /* or s (time, default 0.002 = 500 Hz) */
    bool have_range;           /* window given instead of found */
    double range_lo, range_hi; /* m (distance) or s (time) from the run start */
    sr_coast_opts coast;
    double trend_window;       /* central tendency window: m or s (default 2 m / 0.25 s) */
    double psd_fmin, psd_fmax; /* dominant-peak search band, Hz (default 0.3-20) */
    size_t hist_bins;          /* velocity histogram bins (default 41) */
    double dp_stop_tol;        /* Dp within this of 0 is on its rear stop, m (default 1 mm) */
    size_t iso_max_points;     /* ISO/TS 18571 on at most this many grid points (2000) */
    const char *const *channels; /* NULL: sr_cmp_default_channels */
    size_t nchannels;
    /* report and checks (issue 13; not used by sr_cmp_run itself) */
    double band_lo, band_hi;   /* acceptance band of a ratio (default the seed's 0.6-1.6, §4.3) */
    double comparable_tol;     /* speed / distance-range tolerance (default 0.10, comparable.h) */
    bool strict;               /* a comparability warning is an error */
} sr_cmp_opts;

void sr_cmp_opts_default(sr_cmp_opts *o);
/* The canonical channels compared by default (Azl Axl phi_pc Azs Azb Vxl Vzl
 * Zg phi_c phi_pb tau_b Dcs Dll Dlr Dp; Xg too when aligning by time). */
size_t sr_cmp_default_channels(sr_align_mode align, const char *const **names);

typedef struct sr_cmp {
    size_t nseries;
    char label[SR_CMP_MAX_SERIES][64];
    char run_id[SR_CMP_MAX_SERIES][128];
    char track_source[SR_CMP_MAX_SERIES][8];
    sr_align_mode align;
    double lo, hi;             /* the window on the abscissa (m or s) */
    double t_lo[SR_CMP_MAX_SERIES], t_hi[SR_CMP_MAX_SERIES]; /* its times in each series */
    char window_how[320];
    size_t ngrid;
    double *grid;              /* abscissa, ngrid values */
    double *tgrid[SR_CMP_MAX_SERIES]; /* s, each series' time at each grid point (its own
                                         clock; = grid when aligned by time) */
    size_t nchannels;
    sr_cmp_channel *ch;
    size_t nskipped;
    char (*skipped)[SR_CMP_NOTE]; /* channels not compared, with the reason */
} sr_cmp;

/* Compare runs[0] (measured) with runs[1..nruns) (simulated). labels may be
 * NULL ("Field", "Sim1", ...). what names the measured input in messages.
 * Fails only when nothing can be compared (no distance track, no overlap,
 * no window); per-channel problems become flagged cells. */
sr_status sr_cmp_run(const sr_run *const *runs, const char *const *labels, size_t nruns,
                     const sr_cmp_opts *o, const char *what, sr_cmp **out, sr_error *err);
void sr_cmp_free(sr_cmp *c);

/* Comparison of series s (>= 1) with the Field for metric m of channel c:
 * the ratio sim/field (SR_CC_RATIO), sim - field (SR_CC_OFFSET) or the value
 * itself (difference, score).
 * NaN, with note filled, when it cannot be formed. */
double sr_cmp_ratio(const sr_cmp_channel *c, sr_cmp_metric m, size_t s, char *note, size_t size);
/* The seed's ratio (§4.3.1: "The mean values of the two simulation results
 * are considered for evaluating the ratios"): mean of every simulated value
 * over the Field's; NaN with note when any is empty or the Field is 0. */
double sr_cmp_mean_ratio(const sr_cmp *cmp, const sr_cmp_channel *c, sr_cmp_metric m, char *note,
                         size_t size);
const sr_cmp_channel *sr_cmp_find(const sr_cmp *c, const char *name);

#endif
