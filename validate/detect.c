/* detect.c — known vehicle differences and the metrics that show them
 * (detect.h, issue 13). */
#include "snowride/detect.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct rule {
    const char *path;      /* vehicle parameter changed in the truth */
    double base;           /* its value in the default vehicle (MODEL.md, the vehicle file) */
    const char *channel;
    sr_cmp_metric metric;
    int sign;              /* expected sign of (ratio - 1) per sign of (value - base) */
    const char *why;
} rule;

static const rule RULES[] = {
    {"centre.spring.scale", 1.0, "Dcs", SR_CM_MEAN, +1,
     "a stiffer truth centre spring compresses less: the default's Dcs is larger"},
    {"front.spring.scale", 1.0, "Dll", SR_CM_MEAN, +1,
     "softer truth front coils compress more: the default's Dll is smaller"},
    {"front.spring.scale", 1.0, "Dlr", SR_CM_MEAN, +1,
     "softer truth front coils compress more: the default's Dlr is smaller"},
    {"traction.scale", 1.0, "phi_pb", SR_CM_MEAN, +1,
     "less truth grip: more slip at the same speed, the truth's axle turns faster"},
    {"drag.rail.mu", 0.02, "tau_b", SR_CM_MEAN, -1,
     "more truth rail drag: the default needs less drive torque at the same speed"},
};

static int series_of(const sr_cmp *c, const char *label)
{
    for (size_t s = 1; s < c->nseries; s++)
        if (strcmp(c->label[s], label) == 0)
            return (int)s;
    return c->nseries > 1 ? 1 : -1;
}

static cJSON *one_rule(const rule *ru, double value, const char *why, const sr_cmp *const *cmps,
                       const char *const *runs, size_t n)
{
    int dir = (value > ru->base ? 1 : value < ru->base ? -1 : 0) * ru->sign;
    cJSON *e = cJSON_CreateObject();
    cJSON_AddStringToObject(e, "change", ru->path);
    sr_json_add_number(e, "value", value);
    sr_json_add_number(e, "default", ru->base);
    cJSON_AddStringToObject(e, "change_why", why ? why : "");
    cJSON_AddStringToObject(e, "channel", ru->channel);
    cJSON_AddStringToObject(e, "metric", sr_cmp_metric_get(ru->metric)->key);
    cJSON_AddStringToObject(e, "series", "Sim_track");
    cJSON_AddStringToObject(e, "expected", dir > 0 ? "> 1" : dir < 0 ? "< 1" : "= 1");
    cJSON_AddStringToObject(e, "physics", ru->why);
    cJSON *per = cJSON_AddArrayToObject(e, "runs");
    size_t nd = 0, nr = 0;
    for (size_t r = 0; r < n; r++) {
        const sr_cmp_channel *ch = sr_cmp_find(cmps[r], ru->channel);
        int s = series_of(cmps[r], "Sim_track");
        char note[SR_CMP_NOTE];
        double v = ch && s > 0 ? sr_cmp_ratio(ch, ru->metric, (size_t)s, note, sizeof note) : NAN;
        cJSON *pr = cJSON_CreateObject();
        cJSON_AddStringToObject(pr, "run", runs[r]);
        sr_json_add_number(pr, "ratio", v);
        bool ok = isfinite(v) && dir != 0 && (v - 1.0) * dir > 0;
        cJSON_AddBoolToObject(pr, "detected", ok);
        sr_json_add_number(pr, "margin", isfinite(v) ? (v - 1.0) * dir : NAN);
        cJSON_AddItemToArray(per, pr);
        nd += ok;
        nr += isfinite(v);
    }
    sr_json_add_number(e, "detected_runs", (double)nd);
    sr_json_add_number(e, "compared_runs", (double)nr);
    return e;
}

cJSON *sr_detect_json(const cJSON *truth_vehicle, const sr_cmp *const *cmps,
                      const char *const *runs, size_t n)
{
    const cJSON *changes = cJSON_GetObjectItemCaseSensitive(truth_vehicle, "changes"), *ch;
    if (!cJSON_IsArray(changes) || n == 0)
        return NULL;
    cJSON *out = cJSON_CreateArray();
    cJSON_ArrayForEach(ch, changes)
    {
        const char *path = sr_json_string_or(ch, "path", "");
        double value = sr_json_number_or(ch, "value", NAN);
        bool known = false;
        for (size_t i = 0; i < sizeof RULES / sizeof *RULES; i++)
            if (strcmp(RULES[i].path, path) == 0 && isfinite(value)) {
                cJSON_AddItemToArray(out, one_rule(&RULES[i], value, sr_json_string_or(ch, "why", ""),
                                                   cmps, runs, n));
                known = true;
            }
        if (!known) {
            cJSON *e = cJSON_CreateObject();
            cJSON_AddStringToObject(e, "change", path);
            cJSON_AddStringToObject(e, "expected", "no metric known for this parameter");
            cJSON_AddItemToArray(out, e);
        }
    }
    return out;
}

void sr_detect_html(sr_html *h, const cJSON *detect)
{
    sr_html_raw(h, "<div class=\"sr-table\"><table><tr><th class=\"l\">truth vs default</th>"
                   "<th class=\"l\">shown by (Sim_track / field)</th><th>expected</th>"
                   "<th class=\"l\">per run: ratio</th><th>detected</th></tr>\n");
    const cJSON *e;
    cJSON_ArrayForEach(e, detect)
    {
        sr_html_raw(h, "<tr><td class=\"l\" title=\"");
        sr_html_text(h, sr_json_string_or(e, "change_why", ""));
        sr_html_raw(h, "\">");
        sr_html_text(h, sr_json_string_or(e, "change", ""));
        sr_html_raw(h, " = %g (default %g)</td><td class=\"l\" title=\"",
                    sr_json_number_or(e, "value", NAN), sr_json_number_or(e, "default", NAN));
        sr_html_text(h, sr_json_string_or(e, "physics", ""));
        sr_html_raw(h, "\">");
        sr_html_text(h, sr_json_string_or(e, "channel", "-"));
        sr_html_raw(h, " ");
        sr_html_text(h, sr_json_string_or(e, "metric", ""));
        sr_html_raw(h, "</td><td>");
        sr_html_text(h, sr_json_string_or(e, "expected", ""));
        sr_html_raw(h, "</td><td class=\"l\">");
        const cJSON *pr;
        cJSON_ArrayForEach(pr, cJSON_GetObjectItemCaseSensitive(e, "runs"))
        {
            bool ok = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(pr, "detected"));
            sr_html_raw(h, "<span class=\"%s\">", ok ? "ok" : "flag");
            sr_html_text(h, sr_json_string_or(pr, "run", ""));
            sr_html_raw(h, " %.3f</span> ", sr_json_number_or(pr, "ratio", NAN));
        }
        sr_html_raw(h, "</td><td>%.0f / %.0f</td></tr>\n", sr_json_number_or(e, "detected_runs", 0),
                    sr_json_number_or(e, "compared_runs", 0));
    }
    sr_html_raw(h, "</table></div>\n<p class=\"note\">The field vehicle of this day differs from "
                   "the simulated default on purpose (manifest truth_vehicle); each difference "
                   "must show in its metric in the expected direction (green). Sim_track rides "
                   "the field run's speed, so a ratio off 1 is the vehicle, not the speed. S3 "
                   "(22 m, jumped) is dominated by the flight and the landing.</p>\n");
}
