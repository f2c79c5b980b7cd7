/* cmd_synth.c — snowride-spectral synth: a random profile (or time signal)
 * whose one-sided PSD is eq. 2.1 (e.g. Table 2.5's curves) or a PSD table;
 * random phases from a seeded GSL generator (synth.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "cmd.h"
#include "snowride/profile.h"
#include "snowride/runstore.h"
#include "snowride/synth.h"
#include "snowride/log.h"

static const sr_program prog = {
    "snowride-spectral synth",
    "synthesise a random profile or time signal with a given PSD (random phases, seeded)",
    "Usage:\n"
    "  snowride-spectral synth (--law lower|mean|upper | --c0 C --s1 S1 --s2 S2 [--omega1 W]\n"
    "        | --table PSD.csv) [--spacing D] (--length L | -n N) [--seed S] [--fmin F]\n"
    "        [--fmax F] [--time [--channel NAME] [--unit U] [--quantity Q]] -o OUT\n"
    "\n"
    "PSD:\n"
    "      --law CURVE       Table 2.5 of the seed: lower, mean or upper (eq. 2.1)\n"
    "      --c0, --s1, --s2  eq. 2.1 parameters (c0 in m^2/(cycle/m) at 1 cycle/m)\n"
    "      --omega1 W        transition of eq. 2.1, cycle/m (default 0.25)\n"
    "      --table FILE      Spectra CSV (freq,psd); log-log interpolation, 0 outside\n"
    "      --fmin F, --fmax F  zero PSD below / above (default: none / Nyquist)\n"
    "Sampling:\n"
    "      --spacing D       sample spacing, m (profile) or s (--time) (default 0.05)\n"
    "      --length L        length, m or s (n = round(L/D) + 1)\n"
    "  -n, --samples N       number of samples\n"
    "      --seed S          GSL mt19937 seed (default 1); same seed, same output\n"
    "Output:\n"
    "  -o, --output PATH     profile CSV x_m,z_m (default) or, with --time, a run-store folder\n"
    "      --time            time signal: run store with one channel at rate 1/D\n"
    "      --channel NAME    its channel name (default x)\n"
    "      --unit U          its SI unit (default m)\n"
    "      --quantity Q      its quantity (default displacement)\n"
    "Harmonic k = 1..n/2 at k/(n*D) gets amplitude sqrt(2*S*df) and a uniform random phase;\n"
    "the variance equals sum S*df (discrete Parseval).\n"};

typedef struct synth_options {
    sr_cli cli;
    const char *lawname, *table, *chname, *unit, *quantity;
    double c0, s1, s2, omega1, d, length;
    long nsamp, seed;
    bool time_domain;
    sr_synth_opts so;
} synth_options;

static int synth_apply(sr_cli *cli, int c, const char *arg, void *opts)
{
    synth_options *o = opts;
    switch (c) {
    case OPT_LAW: o->lawname = arg; return SR_CLI_TAKEN;
    case OPT_TABLE: o->table = arg; return SR_CLI_TAKEN;
    case OPT_TIME: o->time_domain = true; return SR_CLI_TAKEN;
    case OPT_CHANNEL: o->chname = arg; return SR_CLI_TAKEN;
    case OPT_UNIT: o->unit = arg; return SR_CLI_TAKEN;
    case OPT_QUANTITY: o->quantity = arg; return SR_CLI_TAKEN;
    case OPT_C0: return sr_cli_take_double(cli, "--c0", arg, &o->c0);
    case OPT_S1: return sr_cli_take_double(cli, "--s1", arg, &o->s1);
    case OPT_S2: return sr_cli_take_double(cli, "--s2", arg, &o->s2);
    case OPT_OMEGA1: return sr_cli_take_double(cli, "--omega1", arg, &o->omega1);
    case OPT_FMIN: return sr_cli_take_double(cli, "--fmin", arg, &o->so.fmin);
    case OPT_FMAX: return sr_cli_take_double(cli, "--fmax", arg, &o->so.fmax);
    case OPT_SPACING: return sr_cli_take_double(cli, "--spacing", arg, &o->d);
    case OPT_LENGTH: return sr_cli_take_double(cli, "--length", arg, &o->length);
    case 'n': return sr_cli_take_long(cli, "--samples", arg, &o->nsamp);
    case OPT_SEED: return sr_cli_take_long(cli, "--seed", arg, &o->seed);
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options. Returns -1 (SR_CLI_GO_ON) to go on, else the exit code. */
static int synth_parse(int argc, char **argv, synth_options *o)
{
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SR_OPT("law", OPT_LAW), SR_OPT("c0", OPT_C0), SR_OPT("s1", OPT_S1), SR_OPT("s2", OPT_S2),
        SR_OPT("omega1", OPT_OMEGA1), SR_OPT("table", OPT_TABLE), SR_OPT("fmin", OPT_FMIN),
        SR_OPT("fmax", OPT_FMAX), SR_OPT("spacing", OPT_SPACING), SR_OPT("length", OPT_LENGTH),
        SR_OPT("samples", 'n'), SR_OPT("seed", OPT_SEED), SR_FLAG("time", OPT_TIME),
        SR_OPT("channel", OPT_CHANNEL), SR_OPT("unit", OPT_UNIT), SR_OPT("quantity", OPT_QUANTITY),
        SR_OPTS_END};
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &prog, argc, argv);
    o->chname = "x";
    o->unit = "m";
    o->quantity = "displacement";
    o->c0 = o->s1 = o->s2 = o->length = NAN;
    o->omega1 = SR_POWERLAW_OMEGA1;
    o->d = 0.05;
    o->nsamp = -1;
    o->seed = 1;
    sr_synth_opts_default(&o->so);
    return sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS "n:", opts, synth_apply,
                                o, 0);
}

/* Values consistent; sets nsamp from --length. Returns -1 to go on, else the exit code. */
static int synth_check(synth_options *o)
{
    sr_error err;
    sr_error_clear(&err);
    int nsrc = (o->lawname != NULL) + (o->table != NULL) +
               (!isnan(o->c0) || !isnan(o->s1) || !isnan(o->s2));
    if (nsrc != 1)
        return sr_cli_usage_error(&o->cli, "give exactly one PSD: --law, --c0/--s1/--s2, or --table");
    if (!o->cli.output)
        return sr_cli_usage_error(&o->cli, "-o OUT is required");
    if (!(o->d > 0.0)) {
        sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--spacing %g must be > 0", o->d);
        return sp_fail(&err);
    }
    if ((o->nsamp >= 0) == !isnan(o->length))
        return sr_cli_usage_error(&o->cli, "give one of --length or --samples");
    if (!isnan(o->length)) {
        if (!(o->length > 0.0)) {
            sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--length %g must be > 0", o->length);
            return sp_fail(&err);
        }
        o->nsamp = lround(o->length / o->d) + 1;
    }
    if (o->nsamp < 2) {
        sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "%ld samples: need at least 2", o->nsamp);
        return sp_fail(&err);
    }
    if (o->seed < 0) {
        sr_error_set(&err, SR_E_RANGE, NULL, -1, -1, "--seed %ld must be >= 0", o->seed);
        return sp_fail(&err);
    }
    o->so.seed = (uint64_t)o->seed;
    return -1;
}

/* z from the PSD asked for; what = its description. */
static sr_status synth_signal(const synth_options *o, size_t n, double *z, char *what,
                              size_t wsize, int *input_error, sr_error *err)
{
    sr_status st = SR_OK;
    double d = o->d;
    if (o->table) {
        sr_spectrum tab;
        st = sr_spectrum_read(o->table, &tab, err);
        const double *p = st == SR_OK ? sr_spectrum_column(&tab, "psd") : NULL;
        if (st == SR_OK && !p)
            st = sr_error_set(err, SR_E_NOTFOUND, o->table, -1, -1, "no column 'psd'");
        if (st == SR_OK) {
            /* A Welch table starts at DC: the synthesis needs f > 0. */
            size_t s0 = tab.col[0][0] > 0.0 ? 0 : 1;
            sr_psd_table t = {tab.col[0] + s0, p + s0, tab.n - s0};
            st = sr_synth_table(&t, d, n, &o->so, z, err);
            if (st != SR_OK && !err->file[0])
                snprintf(err->file, sizeof err->file, "%.500s", o->table);
        }
        sr_spectrum_free(&tab);
        snprintf(what, wsize, "PSD table %s", o->table);
        return st;
    }
    sr_powerlaw law = {o->c0, o->s1, o->s2, o->omega1};
    if (o->lawname) {
        sr_trail_bound b;
        if (sr_trail_bound_parse(o->lawname, &b, err) != SR_OK) {
            *input_error = 1;
            return err->status;
        }
        law = sr_powerlaw_trail(b);
        snprintf(what, wsize, "Table 2.5 %s curve: c0 %.8g, s1 %.8g, s2 %.8g, omega1 %.8g",
                 o->lawname, law.c0, law.s1, law.s2, law.omega1);
    } else {
        if (isnan(o->c0) || isnan(o->s1) || isnan(o->s2))
            return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "--c0, --s1 and --s2 are all needed");
        snprintf(what, wsize, "eq. 2.1: c0 %.8g, s1 %.8g, s2 %.8g, omega1 %.8g", o->c0, o->s1,
                 o->s2, o->omega1);
    }
    return sr_synth_powerlaw(&law, d, n, &o->so, z, err);
}

static sr_status synth_write(const synth_options *o, const double *z, size_t n, const char *what,
                             sr_error *err)
{
    sr_status st;
    double d = o->d;
    if (!o->time_domain) {
        sr_profile p;
        st = sr_profile_init(&p, 0.0, d, n);
        if (st != SR_OK)
            return sr_error_set(err, st, NULL, -1, -1, "profile of %zu points", n);
        memcpy(p.z, z, n * sizeof *z);
        char buf[208];
        sr_profile_set_meta(&p, "source", "snowride-spectral synth");
        sr_profile_set_meta(&p, "psd", what);
        snprintf(buf, sizeof buf, "%llu (GSL mt19937), random phases", (unsigned long long)o->so.seed);
        sr_profile_set_meta(&p, "seed", buf);
        snprintf(buf, sizeof buf, "%.12g..%.12g cycle/m", o->so.fmin, o->so.fmax > 0 ? o->so.fmax : 0.5 / d);
        sr_profile_set_meta(&p, "band", buf);
        st = sr_profile_write(o->cli.output, &p, o->cli.force, err);
        sr_profile_free(&p);
        return st;
    }
    sr_run *run = sr_run_new("synth");
    st = run ? sr_run_add_channel(run, o->chname, o->quantity, o->unit, 1.0 / d, 0.0, z, (int64_t)n,
                                  NULL, err)
             : sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "run");
    if (st == SR_OK) {
        cJSON *ex = cJSON_CreateObject();
        cJSON *s = cJSON_AddObjectToObject(ex, "synth");
        cJSON_AddStringToObject(s, "psd", what);
        cJSON_AddNumberToObject(s, "seed", (double)o->so.seed);
        run->extra = ex;
        st = sr_run_write(run, o->cli.output, o->cli.force, err);
    }
    sr_run_free(run);
    return st;
}

static int synth_run(const synth_options *o)
{
    sr_error err;
    sr_error_clear(&err);
    size_t n = (size_t)o->nsamp;
    double *z = malloc(n * sizeof *z);
    if (!z) {
        sr_error_set(&err, SR_E_NOMEM, NULL, -1, -1, "%zu samples", n);
        return sp_fail(&err);
    }
    char what[400];
    int input_error = 0;
    sr_status st = synth_signal(o, n, z, what, sizeof what, &input_error, &err);
    if (st == SR_OK)
        st = synth_write(o, z, n, what, &err);
    free(z);
    if (st != SR_OK)
        return input_error ? sp_fail_input(&err) : sp_fail(&err);
    sr_log_info("wrote %zu samples (spacing %g) to %s", n, o->d, o->cli.output);
    return 0;
}

int sr_spectral_cmd_synth(int argc, char **argv)
{
    synth_options o;
    int code = synth_parse(argc, argv, &o);
    if (code < 0)
        code = synth_check(&o);
    return code < 0 ? synth_run(&o) : code;
}
