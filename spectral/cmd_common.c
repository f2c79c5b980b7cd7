/* cmd_common.c — input loading and option handling shared by the
 * subcommands of snowride-spectral. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "snowride/log.h"
#include "snowride/profile.h"
#include "snowride/runstore.h"

void sp_signal_free(sp_signal *s)
{
    if (s) {
        free(s->x);
        memset(s, 0, sizeof *s);
    }
}

int sp_fail(const sr_error *err)
{
    sr_error_print(err);
    return sr_status_exit_code(err->status);
}

int sp_fail_input(const sr_error *err)
{
    sr_error_print(err);
    return SR_EXIT_INPUT;
}

int sp_load_signal(const sr_cli *cli, const char *run, const char *channel, const char *profile,
                   const sr_profile_read_opts *ro, double from, double to, sp_signal *out)
{
    memset(out, 0, sizeof *out);
    sr_error err;
    sr_error_clear(&err);
    if (profile && (run || channel))
        return sr_cli_usage_error(cli, "give either --profile or --run with --channel, not both");
    if (profile) {
        sr_profile p;
        if (sr_profile_read_ex(profile, ro, &p, &err) != SR_OK)
            return sp_fail(&err);
        size_t i0 = 0, i1 = p.n;
        for (size_t i = 0; i < p.n; i++) {
            double x = p.x0 + p.dx * (double)i;
            if (x < from)
                i0 = i + 1;
            if (x <= to)
                i1 = i + 1;
        }
        if (i1 < i0)
            i1 = i0;
        out->n = i1 - i0;
        out->x = malloc((out->n ? out->n : 1) * sizeof *out->x);
        if (!out->x) {
            sr_profile_free(&p);
            sr_error_set(&err, SR_E_NOMEM, profile, -1, -1, "profile copy");
            return sp_fail(&err);
        }
        memcpy(out->x, p.z + i0, out->n * sizeof *out->x);
        out->fs = 1.0 / p.dx;
        out->t0 = p.x0 + p.dx * (double)i0;
        out->space = true;
        snprintf(out->unit, sizeof out->unit, "m");
        snprintf(out->quantity, sizeof out->quantity, "elevation");
        snprintf(out->source, sizeof out->source, "%s", profile);
        sr_profile_free(&p);
        return 0;
    }
    if (!run || !channel)
        return sr_cli_usage_error(cli, "an input is needed: --run DIR --channel NAME, or --profile FILE");
    sr_run *r = NULL;
    if (sr_run_read(run, false, &r, &err) != SR_OK)
        return sp_fail(&err);
    const sr_channel *ch = sr_run_find(r, channel);
    if (!ch) {
        sr_error_set(&err, SR_E_NOTFOUND, run, -1, -1, "no channel '%s' in the run", channel);
        sr_run_free(r);
        return sp_fail(&err);
    }
    out->fs = ch->rate;
    out->space = false;
    snprintf(out->unit, sizeof out->unit, "%s", ch->unit);
    snprintf(out->quantity, sizeof out->quantity, "%s", ch->quantity);
    snprintf(out->source, sizeof out->source, "%s:%s", run, channel);
    sr_run_free(r);
    int64_t n = 0;
    double t_first = 0.0;
    if (sr_run_read_range(run, channel, from, to, &out->x, &n, &t_first, &err) != SR_OK)
        return sp_fail(&err);
    out->n = (size_t)n;
    out->t0 = t_first;
    return 0;
}

void sp_psd_unit(const sp_signal *s, char *buf, size_t size)
{
    if (s->space)
        snprintf(buf, size, "m^2/(cycle/m)");
    else if (s->unit[0])
        snprintf(buf, size, "(%s)^2/Hz", s->unit);
    else
        snprintf(buf, size, "1/Hz");
}

int sp_profile_read_option(const sr_cli *cli, int c, const char *arg, sr_profile_read_opts *ro)
{
    double v;
    switch (c) {
    case OPT_DX: return sr_cli_take_double(cli, "--dx", arg, &ro->dx);
    case OPT_ERD_CHANNEL:
        if (!sr_cli_parse_double(cli, "--erd-channel", arg, &v))
            return SR_EXIT_USAGE;
        ro->erd_channel = (int)v;
        if (v != (double)ro->erd_channel || v < 1)
            return sr_cli_usage_error(cli, "--erd-channel %s: need a channel number >= 1", arg);
        return SR_CLI_TAKEN;
    default: return SR_CLI_UNKNOWN;
    }
}

/* A name parsed into an option (window, detrend, ...): taken, or exit 1
 * after the message (an unknown name is bad input). */
static int name_taken(sr_status st, const sr_error *err)
{
    return st == SR_OK ? SR_CLI_TAKEN : sp_fail_input(err);
}

int sp_welch_option(const sr_cli *cli, int c, const char *arg, sr_welch_opts *o)
{
    sr_error err;
    sr_error_clear(&err);
    double v;
    long l;
    switch (c) {
    case 'N':
        if (!sr_cli_parse_long(cli, "--nperseg", arg, &l))
            return SR_EXIT_USAGE;
        if (l < 2) {
            sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--nperseg %ld: need at least 2", l);
            return sp_fail(&err);
        }
        o->nperseg = (size_t)l;
        return SR_CLI_TAKEN;
    case OPT_OVERLAP:
        if (!sr_cli_parse_double(cli, "--overlap", arg, &v))
            return SR_EXIT_USAGE;
        if (!(v >= 0.0) || !(v < 100.0)) {
            sr_error_set(&err, SR_E_RANGE, NULL, -1, -1,
                         "--overlap %g %%: must be at least 0 and below 100 %%", v);
            return sp_fail(&err);
        }
        o->overlap = v / 100.0;
        return SR_CLI_TAKEN;
    case OPT_WINDOW: return name_taken(sr_window_parse(arg, &o->window, &err), &err);
    case OPT_DETREND: return name_taken(sr_detrend_parse(arg, &o->detrend, &err), &err);
    case OPT_AVERAGE: return name_taken(sr_average_parse(arg, &o->average, &err), &err);
    case OPT_HP_CONVENTION:
        return name_taken(sr_highpass_convention_parse(arg, &o->hp_convention, &err), &err);
    case OPT_HIGHPASS:
        if (!sr_cli_parse_double(cli, "--highpass", arg, &v))
            return SR_EXIT_USAGE;
        if (!(v > 0.0)) {
            sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--highpass %g: must be > 0", v);
            return sp_fail(&err);
        }
        o->highpass = v;
        return SR_CLI_TAKEN;
    case OPT_HP_ORDER:
        if (!sr_cli_parse_long(cli, "--highpass-order", arg, &l))
            return SR_EXIT_USAGE;
        if (l < 1 || l > 16) {
            sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--highpass-order %ld: need 1..16", l);
            return sp_fail(&err);
        }
        o->highpass_order = (int)l;
        return SR_CLI_TAKEN;
    default: return SR_CLI_UNKNOWN;
    }
}
