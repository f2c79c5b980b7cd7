/* cmd_comfort.c — snowride-spectral comfort: ISO 2631-1:1997 evaluation of a
 * run-store acceleration channel (seed §1.2.4) with the standard's comfort
 * reactions and health guidance beside the numbers, plus the seed's plain
 * metrics (Table 4.3). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "cmd.h"
#include "snowride/comfort.h"
#include "snowride/json.h"
#include "snowride/log.h"

static const sr_program prog = {
    "snowride-spectral comfort",
    "ISO 2631-1 weighted rms, crest factor, MTVV, VDV and the seed's plain metrics",
    "Usage:\n"
    "  snowride-spectral comfort --run DIR --channel NAME [--from T] [--to T]\n"
    "        [--weighting Wk|Wd|Wc|We|none] [--k K] [--hours H] [-o METRICS.json]\n"
    "\n"
    "      --run DIR, --channel NAME  acceleration channel (m/s^2)\n"
    "      --from T, --to T  time range, s (default all)\n"
    "      --weighting W     ISO 2631-1 weighting (default Wk, vertical seat); built from the\n"
    "                        standard's analog definitions, applied per FFT bin (exact up to\n"
    "                        fs/2, no bilinear warping)\n"
    "      --k K             multiplying factor (default 1; health, seat x/y: 1.4)\n"
    "      --hours H         daily exposure for the health guidance zone (default 8)\n"
    "  -o, --output FILE     metrics JSON; the table always goes to stdout\n"
    "Metrics: a_w (m/s^2), crest factor max|a_w|/a_w, running rms over 1 s and MTVV (m/s^2),\n"
    "VDV (m/s^1.75); additional methods apply when crest > 9, MTVV/a_w > 1.5 or\n"
    "VDV/(a_w T^1/4) > 1.75. Plain (unweighted): rms, peak@99 % = 99th percentile of |x|,\n"
    "crest = peak@99 %/rms (seed Table 4.3).\n"};

/* The human summary on stdout (silenced by -q). */
static void comfort_print(const sp_signal *s, const sr_comfort_metrics *m, const sr_plain_metrics *pm,
                          sr_weighting w, double k, double hours, const char *reaction,
                          const char *zone_aw, const char *zone_vdv, double hlo, double hhi)
{
    printf("%s: %zu samples at %g Hz (%.3f s), weighting %s, k = %g\n", s->source, s->n, s->fs,
           m->duration, sr_weighting_name(w), k);
    printf("  a_w            %10.4f m/s^2      comfort: %s\n", m->aw, reaction);
    printf("                                     health (%g h): %s (caution zone %.2f-%.2f)\n",
           hours, zone_aw, hlo, hhi);
    printf("  crest factor   %10.3f            %s\n", m->crest,
           m->crest > 9.0 ? "> 9: basic method insufficient" : "<= 9");
    printf("  MTVV (1 s)     %10.4f m/s^2      MTVV/a_w %.3f (limit 1.5)\n", m->mtvv, m->mtvv_ratio);
    printf("  VDV            %10.4f m/s^1.75   health: %s (caution zone %.1f-%.1f); "
           "VDV/(a_w T^1/4) %.3f (limit 1.75)\n",
           m->vdv, zone_vdv, SR_HEALTH_VDV_LO, SR_HEALTH_VDV_HI, m->vdv_ratio);
    printf("  additional methods %s\n", m->additional ? "REQUIRED (ISO 2631-1 §6.3)" : "not required");
    printf("plain (unweighted, seed Table 4.3): rms %.4f, peak@99%% %.4f, crest %.3f (%s)\n",
           pm->rms, pm->peak99, pm->crest, s->unit);

}

typedef struct {
    sr_cli cli;
    const char *run, *channel;
    double from, to, k, hours;
    sr_weighting w;
} comfort_options;

static int comfort_apply(sr_cli *cli, int c, const char *arg, void *opts)
{
    comfort_options *o = opts;
    sr_error err;
    switch (c) {
    case OPT_RUN: o->run = arg; return SR_CLI_TAKEN;
    case OPT_CHANNEL: o->channel = arg; return SR_CLI_TAKEN;
    case OPT_FROM: return sr_cli_take_double(cli, "--from", arg, &o->from);
    case OPT_TO: return sr_cli_take_double(cli, "--to", arg, &o->to);
    case OPT_K: return sr_cli_take_double(cli, "--k", arg, &o->k);
    case OPT_HOURS: return sr_cli_take_double(cli, "--hours", arg, &o->hours);
    case OPT_WEIGHTING:
        return sr_weighting_parse(arg, &o->w, &err) == SR_OK ? SR_CLI_TAKEN : sp_fail_input(&err);
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options, checked. Returns SR_CLI_GO_ON, else the exit code. */
static int comfort_parse(int argc, char **argv, comfort_options *o)
{
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SR_OPT("run", OPT_RUN), SR_OPT("channel", OPT_CHANNEL), SR_OPT("from", OPT_FROM),
        SR_OPT("to", OPT_TO), SR_OPT("weighting", OPT_WEIGHTING), SR_OPT("k", OPT_K),
        SR_OPT("hours", OPT_HOURS), SR_OPTS_END};
    *o = (comfort_options){.from = -INFINITY, .to = INFINITY, .k = 1.0, .hours = 8.0,
                           .w = SR_WEIGHT_WK};
    sr_cli_init(&o->cli, &prog, argc, argv);
    int r = sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts, comfort_apply,
                                 o, 0);
    if (r != SR_CLI_GO_ON)
        return r;
    if (!o->run || !o->channel)
        return sr_cli_usage_error(&o->cli, "--run and --channel are required");
    if (!(o->hours > 0.0)) {
        sr_error err;
        sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--hours %g must be > 0", o->hours);
        return sp_fail(&err);
    }
    return SR_CLI_GO_ON;
}

int sr_spectral_cmd_comfort(int argc, char **argv)
{
    comfort_options o;
    int code = comfort_parse(argc, argv, &o);
    if (code != SR_CLI_GO_ON)
        return code;
    sr_cli cli = o.cli;
    const char *run = o.run, *channel = o.channel;
    double from = o.from, to = o.to, k = o.k, hours = o.hours;
    sr_weighting w = o.w;
    sr_error err;
    sr_error_clear(&err);
    sp_signal s;
    if ((code = sp_load_signal(&cli, run, channel, NULL, NULL, from, to, &s)) != 0)
        return code;
    if (s.unit[0] && strcmp(s.unit, "m/s^2") != 0)
        sr_log_warn("%s: unit '%s', ISO 2631-1 expects m/s^2", s.source, s.unit);
    sr_comfort_metrics m;
    sr_plain_metrics pm;
    sr_status st = sr_spectral_check_signal(s.x, s.n, 2, s.source, &err);
    if (st == SR_OK)
        st = sr_comfort_eval(s.x, s.n, s.fs, w, k, &m, NULL, &err);
    if (st == SR_OK)
        st = sr_plain_metrics_eval(s.x, s.n, &pm, &err);
    if (st != SR_OK) {
        if (!err.file[0])
            snprintf(err.file, sizeof err.file, "%.500s", s.source);
        sp_signal_free(&s);
        return sp_fail(&err);
    }
    char reaction[200];
    sr_comfort_reaction(m.aw, reaction, sizeof reaction);
    double hlo, hhi;
    const char *zone_aw = sr_health_zone_aw(m.aw, hours, &hlo, &hhi);
    const char *zone_vdv = sr_health_zone_vdv(m.vdv);
    if (!cli.quiet)
        comfort_print(&s, &m, &pm, w, k, hours, reaction, zone_aw, zone_vdv, hlo, hhi);
    if (cli.output) {
        cJSON *root = cJSON_CreateObject();
        cJSON_AddStringToObject(root, "program", "snowride-spectral comfort " SR_VERSION);
        cJSON_AddStringToObject(root, "source", s.source);
        cJSON_AddStringToObject(root, "weighting", sr_weighting_name(w));
        sr_json_add_number(root, "k", k);
        sr_json_add_number(root, "fs_hz", s.fs);
        sr_json_add_number(root, "duration_s", m.duration);
        cJSON *iso = cJSON_AddObjectToObject(root, "iso2631");
        sr_json_add_number(iso, "aw_m_s2", m.aw);
        sr_json_add_number(iso, "peak_m_s2", m.peak);
        sr_json_add_number(iso, "crest_factor", m.crest);
        sr_json_add_number(iso, "mtvv_m_s2", m.mtvv);
        sr_json_add_number(iso, "t_mtvv_s", m.t_mtvv);
        sr_json_add_number(iso, "vdv_m_s1_75", m.vdv);
        sr_json_add_number(iso, "mtvv_ratio", m.mtvv_ratio);
        sr_json_add_number(iso, "vdv_ratio", m.vdv_ratio);
        cJSON_AddBoolToObject(iso, "additional_methods", m.additional);
        cJSON_AddStringToObject(iso, "comfort_reaction", reaction);
        cJSON *h = cJSON_AddObjectToObject(iso, "health");
        sr_json_add_number(h, "hours", hours);
        cJSON_AddStringToObject(h, "aw_zone", zone_aw);
        sr_json_add_number(h, "aw_caution_lo", hlo);
        sr_json_add_number(h, "aw_caution_hi", hhi);
        cJSON_AddStringToObject(h, "vdv_zone", zone_vdv);
        sr_json_add_number(h, "vdv_caution_lo", SR_HEALTH_VDV_LO);
        sr_json_add_number(h, "vdv_caution_hi", SR_HEALTH_VDV_HI);
        cJSON *p = cJSON_AddObjectToObject(root, "plain");
        cJSON_AddStringToObject(p, "unit", s.unit);
        sr_json_add_number(p, "rms", pm.rms);
        sr_json_add_number(p, "peak99", pm.peak99);
        sr_json_add_number(p, "crest", pm.crest);
        sr_json_add_number(p, "mean", pm.mean);
        sr_json_add_number(p, "min", pm.min);
        sr_json_add_number(p, "max", pm.max);
        st = sr_json_write_file(cli.output, root, cli.force, &err);
        cJSON_Delete(root);
    }
    sp_signal_free(&s);
    return st == SR_OK ? 0 : sp_fail(&err);
}
