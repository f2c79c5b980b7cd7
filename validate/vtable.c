/* vtable.c — metrics.json, metrics.csv and the text tables (vtable.h). */
#include "snowride/vtable.h"

#include <math.h>
#include <string.h>

#include "snowride/iso18571.h"
#include "snowride/json.h"

/* Table 4.3: "Basic statistics of the frame and seat signals". The seed's
 * Azb row is the seat (its field sensor was the seat pad, Azs here). */
const char *const SR_VTABLE_43_CHANNELS[] = {"Azl", "Axl", "phi_pc", "Azs", "Azb"};
const size_t SR_VTABLE_43_NCHANNELS = 5;
const sr_cmp_metric SR_VTABLE_43_METRICS[] = {SR_CM_RMS, SR_CM_PEAK99, SR_CM_CREST};
const size_t SR_VTABLE_43_NMETRICS = 3;
/* Table 4.4: centre spring, left front spring, rear pivot arm potentiometer. */
const char *const SR_VTABLE_44_CHANNELS[] = {"Dcs", "Dll", "Dlr", "Dp"};
const size_t SR_VTABLE_44_NCHANNELS = 4;
const sr_cmp_metric SR_VTABLE_44_METRICS[] = {SR_CM_MEAN, SR_CM_STD, SR_CM_PEAK99_MEAN};
const size_t SR_VTABLE_44_NMETRICS = 3;

void sr_vtable_format(double v, char *buf, size_t size)
{
    if (!isfinite(v))
        snprintf(buf, size, "-");
    else
        snprintf(buf, size, "%.4g", v);
}

static cJSON *num_or_null(double v)
{
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

/* The ISO/TS 18571 scores of each simulation against the field, gathered
 * (they are also the iso_* metrics above) with the rating's grade: one
 * entry per simulation {label, corridor, phase, magnitude, slope, overall,
 * rating} and, when it could not be rated, the reason in "note". */
static cJSON *iso_json(const sr_cmp *c, const sr_cmp_channel *ch)
{
    static const struct {
        const char *key;
        sr_cmp_metric m;
    } parts[] = {{"corridor", SR_CM_ISO_CORRIDOR},   {"phase", SR_CM_ISO_PHASE},
                 {"magnitude", SR_CM_ISO_MAGNITUDE}, {"slope", SR_CM_ISO_SLOPE},
                 {"overall", SR_CM_ISO_OVERALL}};
    cJSON *a = cJSON_CreateArray();
    for (size_t s = 1; s < c->nseries; s++) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "label", c->label[s]);
        for (size_t k = 0; k < sizeof parts / sizeof *parts; k++)
            cJSON_AddItemToObject(e, parts[k].key, num_or_null(ch->cell[parts[k].m][s].v));
        double r = ch->cell[SR_CM_ISO_OVERALL][s].v;
        if (isfinite(r))
            cJSON_AddStringToObject(e, "rating", sr_iso18571_grade(r));
        else
            cJSON_AddItemToObject(e, "rating", cJSON_CreateNull());
        if (ch->cell[SR_CM_ISO_OVERALL][s].note[0])
            cJSON_AddStringToObject(e, "note", ch->cell[SR_CM_ISO_OVERALL][s].note);
        cJSON_AddItemToArray(a, e);
    }
    return a;
}

cJSON *sr_vtable_json(const sr_cmp *c, const char *run)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "run", run ? run : c->run_id[0]);
    cJSON_AddStringToObject(o, "align", c->align == SR_ALIGN_DISTANCE ? "distance" : "time");
    cJSON *w = cJSON_AddObjectToObject(o, "window");
    sr_json_add_number(w, "lo", c->lo);
    sr_json_add_number(w, "hi", c->hi);
    cJSON_AddStringToObject(w, "unit", c->align == SR_ALIGN_DISTANCE ? "m" : "s");
    cJSON_AddStringToObject(w, "how", c->window_how);
    cJSON *series = cJSON_AddArrayToObject(o, "series");
    for (size_t s = 0; s < c->nseries; s++) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "label", c->label[s]);
        cJSON_AddStringToObject(e, "run", c->run_id[s]);
        cJSON_AddStringToObject(e, "abscissa_from", c->track_source[s]);
        sr_json_add_number(e, "t_lo", c->t_lo[s]);
        sr_json_add_number(e, "t_hi", c->t_hi[s]);
        cJSON_AddItemToArray(series, e);
    }
    cJSON *sk = cJSON_AddArrayToObject(o, "skipped");
    for (size_t i = 0; i < c->nskipped; i++)
        cJSON_AddItemToArray(sk, cJSON_CreateString(c->skipped[i]));
    cJSON *chs = cJSON_AddObjectToObject(o, "channels");
    for (size_t i = 0; i < c->nchannels; i++) {
        const sr_cmp_channel *ch = &c->ch[i];
        cJSON *jc = cJSON_AddObjectToObject(chs, ch->name);
        cJSON_AddStringToObject(jc, "unit", ch->unit);
        for (int m = 0; m < SR_CM_COUNT; m++) {
            if (!ch->applies[m])
                continue;
            const sr_cmp_metric_info *mi = sr_cmp_metric_get((sr_cmp_metric)m);
            cJSON *jm = cJSON_AddObjectToObject(jc, mi->key);
            char unit[64];
            sr_cmp_metric_unit((sr_cmp_metric)m, ch->unit, c->align, unit, sizeof unit);
            cJSON_AddStringToObject(jm, "unit", unit);
            cJSON *vals = cJSON_AddArrayToObject(jm, "values");
            cJSON *notes = cJSON_AddArrayToObject(jm, "notes");
            cJSON *cmps = cJSON_AddArrayToObject(jm, "comparison");
            for (size_t s = 0; s < c->nseries; s++) {
                double v = ch->cell[m][s].v;
                cJSON_AddItemToArray(vals, num_or_null(v));
                cJSON_AddItemToArray(notes, ch->cell[m][s].note[0]
                                                ? cJSON_CreateString(ch->cell[m][s].note)
                                                : cJSON_CreateNull());
                if (s == 0)
                    continue;
                char note[SR_CMP_NOTE];
                double r = sr_cmp_ratio(ch, (sr_cmp_metric)m, s, note, sizeof note);
                cJSON_AddItemToArray(cmps, num_or_null(r));
            }
            char note[SR_CMP_NOTE];
            sr_json_add_number(jm, "mean_ratio",
                               sr_cmp_mean_ratio(c, ch, (sr_cmp_metric)m, note, sizeof note));
            const char *kind = mi->kind == SR_CC_RATIO        ? "ratio sim/field"
                               : mi->kind == SR_CC_OFFSET     ? "sim - field"
                               : mi->kind == SR_CC_DIFFERENCE ? "difference from field"
                                                              : "score against field";
            cJSON_AddStringToObject(jm, "comparison_kind", kind);
        }
        cJSON_AddItemToObject(jc, "iso18571", iso_json(c, ch));
    }
    return o;
}

static void csv_field(FILE *f, const char *s)
{
    if (!strpbrk(s, ",\"\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

void sr_vtable_csv(const sr_cmp *c, const char *run, FILE *f, int header)
{
    if (header)
        fputs("run,channel,metric,unit,series,value,comparison,note\n", f);
    for (size_t i = 0; i < c->nchannels; i++) {
        const sr_cmp_channel *ch = &c->ch[i];
        for (int m = 0; m < SR_CM_COUNT; m++) {
            if (!ch->applies[m])
                continue;
            const sr_cmp_metric_info *mi = sr_cmp_metric_get((sr_cmp_metric)m);
            char unit[64];
            sr_cmp_metric_unit((sr_cmp_metric)m, ch->unit, c->align, unit, sizeof unit);
            for (size_t s = 0; s < c->nseries; s++) {
                const sr_cmp_cell *cell = &ch->cell[m][s];
                csv_field(f, run ? run : c->run_id[0]);
                fprintf(f, ",%s,%s,", ch->name, mi->key);
                csv_field(f, unit);
                fputc(',', f);
                csv_field(f, c->label[s]);
                if (isfinite(cell->v))
                    fprintf(f, ",%.10g,", cell->v);
                else
                    fputs(",,", f);
                char note[SR_CMP_NOTE] = "";
                if (s > 0) {
                    double r = sr_cmp_ratio(ch, (sr_cmp_metric)m, s, note, sizeof note);
                    if (isfinite(r))
                        fprintf(f, "%.10g", r);
                }
                fputc(',', f);
                csv_field(f, cell->note[0] ? cell->note : note);
                fputc('\n', f);
            }
        }
    }
}

/* mm: lengths in mm, as the seed's Table 4.4 (the ratios do not change). The
 * Ratio column is the first simulation's (Sim_track in the pipeline: it
 * rides the field run's stretch at its speed, issue 13). */
static void print_table(const sr_cmp *c, const char *run, const char *const *channels, size_t nch,
                        const sr_cmp_metric *metrics, size_t nm, bool mm, FILE *f)
{
    char notes[32][SR_CMP_NOTE];
    size_t nnotes = 0;
    fprintf(f, "Run: %-10s %-22s %-9s", run ? run : c->run_id[0], "", "Series:");
    for (size_t s = 0; s < c->nseries; s++)
        fprintf(f, " %12.12s", c->label[s]);
    char rh[80] = "";
    if (c->nseries > 1)
        snprintf(rh, sizeof rh, "Ratio(%.40s)", c->label[1]);
    fprintf(f, " %12s\n", rh);
    size_t rows = channels ? nch : c->nchannels;
    for (size_t i = 0; i < rows; i++) {
        const sr_cmp_channel *ch = channels ? sr_cmp_find(c, channels[i]) : &c->ch[i];
        if (!ch)
            continue;
        bool first = true;
        for (size_t k = 0; k < nm; k++) {
            sr_cmp_metric m = metrics[k];
            if (!ch->applies[m])
                continue;
            const sr_cmp_metric_info *mi = sr_cmp_metric_get(m);
            char unit[64];
            sr_cmp_metric_unit(m, ch->unit, c->align, unit, sizeof unit);
            double scale = 1.0;
            if (mm && strcmp(unit, "m") == 0) {
                snprintf(unit, sizeof unit, "mm");
                scale = 1000.0;
            }
            char u2[70];
            snprintf(u2, sizeof u2, "(%s)", unit);
            fprintf(f, "%-8s %-24s %-11s", first ? ch->name : "", mi->label, u2);
            first = false;
            for (size_t s = 0; s < c->nseries; s++) {
                char buf[32];
                const sr_cmp_cell *cell = &ch->cell[m][s];
                sr_vtable_format(cell->v * scale, buf, sizeof buf);
                if (!isfinite(cell->v) && cell->note[0] && nnotes < 32) {
                    snprintf(notes[nnotes], SR_CMP_NOTE, "%s", cell->note);
                    nnotes++;
                    snprintf(buf, sizeof buf, "-[%zu]", nnotes);
                }
                fprintf(f, " %12s", buf);
            }
            if (c->nseries > 1) {
                char note[SR_CMP_NOTE], buf[32];
                sr_vtable_format(sr_cmp_ratio(ch, m, 1, note, sizeof note), buf, sizeof buf);
                fprintf(f, " %12s", buf);
            }
            fputc('\n', f);
        }
    }
    for (size_t i = 0; i < nnotes; i++)
        fprintf(f, "  [%zu] %s\n", i + 1, notes[i]);
}

void sr_vtable_print(const sr_cmp *c, const char *run, const char *const *channels, size_t nch,
                     const sr_cmp_metric *metrics, size_t nm, FILE *f)
{
    print_table(c, run, channels, nch, metrics, nm, false, f);
}

void sr_vtable_print_43(const sr_cmp *c, const char *run, FILE *f)
{
    sr_vtable_print(c, run, SR_VTABLE_43_CHANNELS, SR_VTABLE_43_NCHANNELS, SR_VTABLE_43_METRICS,
                    SR_VTABLE_43_NMETRICS, f);
}

void sr_vtable_print_44(const sr_cmp *c, const char *run, FILE *f)
{
    print_table(c, run, SR_VTABLE_44_CHANNELS, SR_VTABLE_44_NCHANNELS, SR_VTABLE_44_METRICS,
                SR_VTABLE_44_NMETRICS, true, f);
}
