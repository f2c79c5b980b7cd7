/* test_validate_metrics.c — the validation metrics against what is known:
 * identical series give every ratio exactly 1; sines of amplitude 2 and 1
 * give rms and peak@99 % ratios of 2 (both scale linearly with amplitude);
 * a copy that starts 0.7 s late is realigned by distance; statistics of a
 * sine against their closed forms (rms = A/sqrt 2, peak@99 % = A sin(0.99
 * pi/2) for the arcsine distribution of a sampled sine); metrics.json's
 * ISO/TS 18571 entries per channel. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "snowride/compare.h"
#include "snowride/iso18571.h"
#include "snowride/json.h"
#include "snowride/runstore.h"
#include "snowride/vstats.h"
#include "snowride/vtable.h"
#include "testlib.h"

#include "synth_run.h"

static const char *const CHANNELS[] = {"Azl", "Axl", "Vxl", "Dcs", "Dp", "Azb"};

static sr_cmp *compare2(const sr_run *a, const sr_run *b, sr_align_mode align)
{
    const sr_run *runs[2] = {a, b};
    sr_cmp_opts o;
    sr_cmp_opts_default(&o);
    o.align = align;
    o.channels = CHANNELS;
    o.nchannels = sizeof CHANNELS / sizeof *CHANNELS;
    sr_cmp *c = NULL;
    sr_error e;
    sr_error_clear(&e);
    sr_status st = sr_cmp_run(runs, NULL, 2, &o, "test", &c, &e);
    SR_CHECK(st == SR_OK, "comparison runs (%s)", e.what);
    return c;
}

static void test_sine_stats(void)
{
    /* 100 whole periods of A sin: rms A/sqrt2; |x| of a sampled sine has the
     * arcsine law, so P99 of |x| = A sin(0.99 pi/2). */
    static double x[100000];
    const double A = 3.0;
    for (size_t i = 0; i < 100000; i++)
        x[i] = A * sin(2 * M_PI * (double)i / 1000.0);
    sr_vstats v;
    SR_CHECK(sr_vstats_compute(x, 100000, "sine", &v, NULL) == SR_OK, "stats of a sine");
    sr_check_close("sine rms", v.rms, A / sqrt(2.0), 1e-9, "whole periods: exact up to rounding");
    sr_check_close("sine peak@99%", v.peak99, A * sin(0.99 * M_PI / 2), 3.5e-4,
                   "1000 samples a period: one phase step moves A sin near 0.99 pi/2 by "
                   "A cos(0.99 pi/2) 2pi/1000 = 3e-4");
    sr_check_close("sine mean", v.mean, 0.0, 1e-12, "whole periods");
    sr_check_close("crest", v.crest, sin(0.99 * M_PI / 2) * sqrt(2.0), 1.2e-4,
                   "the peak's tolerance over the rms");
}

static void test_identical(void)
{
    sr_run *a = synth_run("F", 0.0, 1.0, true), *b = synth_run("S", 0.0, 1.0, true);
    sr_cmp *c = compare2(a, b, SR_ALIGN_DISTANCE);
    if (!c)
        return;
    size_t checked = 0;
    for (size_t i = 0; i < c->nchannels; i++) {
        const sr_cmp_channel *ch = &c->ch[i];
        for (int m = 0; m < SR_CM_COUNT; m++) {
            if (!ch->applies[m])
                continue;
            const sr_cmp_metric_info *mi = sr_cmp_metric_get((sr_cmp_metric)m);
            char note[SR_CMP_NOTE];
            double r = sr_cmp_ratio(ch, (sr_cmp_metric)m, 1, note, sizeof note);
            if (mi->kind == SR_CC_DIFFERENCE || mi->kind == SR_CC_OFFSET) {
                SR_CHECK(r == 0.0, "%s %s: difference of identical series is 0 (got %.17g %s)",
                         ch->name, mi->key, r, note);
            } else if (mi->kind == SR_CC_SCORE || ch->cell[m][0].v != 0.0) {
                SR_CHECK(r == 1.0, "%s %s: ratio of identical series is exactly 1 (got %.17g %s)",
                         ch->name, mi->key, r, note);
            }
            checked++;
        }
    }
    SR_CHECK(checked > 40, "checked %zu metric cells", checked);
    SR_CHECK(c->nskipped == 1 && strstr(c->skipped[0], "Azb"),
             "Azb, absent from the measured run, is listed as skipped (%zu)", c->nskipped);
    /* window found automatically: launch ends near 2.5 s, braking at 9 s */
    const sr_cmp_channel *az = sr_cmp_find(c, "Azl");
    SR_CHECK(az && isfinite(az->cell[SR_CM_RMS][0].v), "Azl compared");
    SR_CHECK(c->lo > 5.0 && c->lo < 20.0 && c->hi > 60 && c->hi < 80,
             "coasting window %.2f-%.2f m lies between launch (12.5 m) and braking (77.5 m)",
             c->lo, c->hi);
    const sr_cmp_channel *dp = sr_cmp_find(c, "Dp");
    SR_CHECK(dp && dp->cell[SR_CM_CONTACT][0].v > 0.3 && dp->cell[SR_CM_CONTACT][0].v < 0.7,
             "Dp rests on its stop about half the time (%.3f)",
             dp ? dp->cell[SR_CM_CONTACT][0].v : NAN);
    const sr_cmp_channel *vx = sr_cmp_find(c, "Vxl");
    SR_CHECK(vx && isnan(vx->cell[SR_CM_INIT_SLOPE][0].v) == false,
             "initial slope of Vxl computed");
    if (vx)
        sr_check_close("Vxl initial slope", vx->cell[SR_CM_INIT_SLOPE][0].v, 4.0, 1e-6,
                       "constant 4 m/s^2 launch: a straight line");
    sr_cmp_free(c);
    sr_run_free(a);
    sr_run_free(b);
}

/* metrics.json carries the ISO/TS 18571 scores and rating of every compared
 * channel (issue 13): one entry per simulation, the cells' values, the
 * grade of ISO/TS 18571 Table 2 for the overall. A doubled copy is not
 * shifted (EP = 1) and its slopes are doubled: eps_S = sum|2T' - T'| /
 * sum|T'| = 1, ES = (2 - 1)/2 = 0.5 (REFERENCE.md, eps_S* = 2). */
static void test_iso_json(const sr_cmp *c)
{
    cJSON *j = sr_vtable_json(c, "F");
    const cJSON *chs = cJSON_GetObjectItemCaseSensitive(j, "channels");
    static const char *const parts[5] = {"overall", "corridor", "phase", "magnitude", "slope"};
    const sr_cmp_metric ms[5] = {SR_CM_ISO_OVERALL, SR_CM_ISO_CORRIDOR, SR_CM_ISO_PHASE,
                                 SR_CM_ISO_MAGNITUDE, SR_CM_ISO_SLOPE};
    size_t rated = 0;
    for (size_t i = 0; i < c->nchannels; i++) {
        const sr_cmp_channel *ch = &c->ch[i];
        const cJSON *iso = cJSON_GetObjectItemCaseSensitive(
            cJSON_GetObjectItemCaseSensitive(chs, ch->name), "iso18571");
        const cJSON *e = cJSON_GetArrayItem(iso, 0);
        SR_CHECK(cJSON_GetArraySize(iso) == 1 && e, "%s: one ISO/TS 18571 entry in metrics.json",
                 ch->name);
        if (!e)
            continue;
        bool same = true;
        for (int k = 0; k < 5; k++) {
            double v = sr_json_number_or(e, parts[k], NAN), want = ch->cell[ms[k]][1].v;
            same &= (isnan(v) && isnan(want)) || v == want;
        }
        double r = ch->cell[SR_CM_ISO_OVERALL][1].v;
        const char *rating = sr_json_string_or(e, "rating", "");
        SR_CHECK(same && (!isfinite(r) || strcmp(rating, sr_iso18571_grade(r)) == 0),
                 "%s: corridor, phase, magnitude, slope, overall as computed, rating '%s' (%.3f)",
                 ch->name, rating, r);
        rated += isfinite(r);
    }
    SR_CHECK(rated == c->nchannels, "every compared channel rated (%zu of %zu)", rated,
             c->nchannels);
    const cJSON *az = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(chs, "Azl"), "iso18571"), 0);
    sr_check_close("Azl x2: ISO phase", sr_json_number_or(az, "phase", NAN), 1.0, 1e-12,
                   "no shift");
    sr_check_close("Azl x2: ISO slope", sr_json_number_or(az, "slope", NAN), 0.5, 1e-9,
                   "eps_S = 1 against eps_S* = 2");
    cJSON_Delete(j);
}

static void test_double_amplitude(void)
{
    sr_run *a = synth_run("F", 0.0, 1.0, false), *b = synth_run("S", 0.0, 2.0, false);
    sr_cmp *c = compare2(a, b, SR_ALIGN_DISTANCE);
    if (!c)
        return;
    const sr_cmp_channel *az = sr_cmp_find(c, "Azl");
    SR_CHECK(az != NULL, "Azl compared");
    if (az) {
        char note[SR_CMP_NOTE];
        sr_check_close("rms ratio", sr_cmp_ratio(az, SR_CM_RMS, 1, note, sizeof note), 2.0, 1e-3,
                       "issue: sines of amplitude 2 and 1");
        sr_check_close("peak@99% ratio", sr_cmp_ratio(az, SR_CM_PEAK99, 1, note, sizeof note),
                       2.0, 1e-3, "issue: sines of amplitude 2 and 1");
        sr_check_close("crest ratio", sr_cmp_ratio(az, SR_CM_CREST, 1, note, sizeof note), 1.0,
                       1e-9, "crest factor is scale-free");
        SR_CHECK(az->cell[SR_CM_ISO_OVERALL][1].v < 0.9,
                 "ISO rating of a doubled signal is below 0.9 (%.3f)",
                 az->cell[SR_CM_ISO_OVERALL][1].v);
    }
    const sr_cmp_channel *dp = sr_cmp_find(c, "Dp");
    SR_CHECK(dp == NULL && c->nskipped == 2, "Dp absent from both: skipped, not invented");
    test_iso_json(c);
    sr_cmp_free(c);
    sr_run_free(a);
    sr_run_free(b);
}

static void test_shifted_copy(void)
{
    /* the simulation starts moving 0.7 s later: by time it is out of phase,
     * by distance it is the same trail */
    sr_run *a = synth_run("F", 0.0, 1.0, true), *b = synth_run("S", 0.7, 1.0, true);
    sr_cmp *cd = compare2(a, b, SR_ALIGN_DISTANCE);
    sr_cmp *ct = compare2(a, b, SR_ALIGN_TIME);
    if (!cd || !ct)
        return;
    const sr_cmp_channel *d = sr_cmp_find(cd, "Azl"), *t = sr_cmp_find(ct, "Azl");
    SR_CHECK(d && t, "Azl in both");
    if (d && t) {
        double maxdiff = 0;
        for (size_t k = 0; k < cd->ngrid; k++)
            maxdiff = fmax(maxdiff, fabs(d->grid[1][k] - d->grid[0][k]));
        /* both series are sampled at 500 Hz = 0.02 m at 10 m/s; linear
         * interpolation of a 0.9 m ripple of 0.4 m/s^2 errs by at most
         * 0.4*(2 pi 0.02/0.9)^2/8 = 1e-3 per series */
        SR_CHECK(maxdiff < 3e-3, "distance-aligned copy matches the original (max %.2e)", maxdiff);
        SR_CHECK(d->cell[SR_CM_ISO_OVERALL][1].v > 0.99, "ISO rating by distance %.4f > 0.99",
                 d->cell[SR_CM_ISO_OVERALL][1].v);
        SR_CHECK(t->cell[SR_CM_ISO_OVERALL][1].v < d->cell[SR_CM_ISO_OVERALL][1].v - 0.1,
                 "by time the delayed copy rates worse (%.3f vs %.3f)",
                 t->cell[SR_CM_ISO_OVERALL][1].v, d->cell[SR_CM_ISO_OVERALL][1].v);
        char note[SR_CMP_NOTE];
        sr_check_close("rms ratio of the realigned copy",
                       sr_cmp_ratio(d, SR_CM_RMS, 1, note, sizeof note), 1.0, 1e-3,
                       "same samples of the same trail, 0.02 m apart at most");
    }
    sr_cmp_free(cd);
    sr_cmp_free(ct);
    sr_run_free(a);
    sr_run_free(b);
}

int main(void)
{
    sr_test_begin("validate_metrics");
    test_sine_stats();
    test_identical();
    test_double_amplitude();
    test_shifted_copy();
    return sr_test_end();
}
