/* cmd_static.c — `snowride-sim static`: equilibrium on the load-cell rig of
 * §4.2, the four load cells and four deflections beside Tables 4.1, 4.2. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "snowride/cli.h"
#include "snowride/json.h"
#include "snowride/log.h"
#include "snowride/sim.h"
#include "cmd_vehicle_opts.h"

static const sr_program prog = {
    "snowride-sim static",
    "static equilibrium on level ground (load-cell rig of section 4.2), beside Tables 4.1 and 4.2",
    "usage: snowride-sim static [options]\n\n"
    "Solves the static equations of the 9-DOF model (GSL multiroot Newton) with\n"
    "the vehicle on four rigid load cells: one under each ski, one under the\n"
    "rail between the first and second wheel sets, one under the rear pivot arm\n"
    "joint. Prints the loads and the suspension deflections beside the seed's\n"
    "Tables 4.1 and 4.2 with the differences, then the clearance to every stop\n"
    "(bump stops, top-outs, pivot arm stops, ski limiters, seat bottoming zone)\n"
    "on the rig and at rest on flat snow; a negative clearance is an engaged stop.\n\n"
    "options:\n"
    "  --vehicle FILE     vehicle JSON (default: the built-in mxz800-2004.json)\n"
    "  --set PATH=VALUE   override one parameter (SI units; repeatable), e.g.\n"
    "                     --set front.spring.scale=0.8\n"
    "  --check            exit 1 unless loads are within 6 % of the prototype\n"
    "                     (Table 4.2), deflections within 4 % of full travel\n"
    "                     of the measurements (Table 4.1) and no stop is engaged\n"
    "  -o, --output FILE  also write the result as JSON\n"
    "  --force            overwrite the output\n"
    "  -v, -q             more / fewer messages\n"
    "  -h, --help         this text;  --version\n"};

/* The seed's own errors (Tables 4.1, 4.2): the acceptance bands of --check. */
#define LOAD_TOL_PCT 6.0
#define DEFL_TOL_PCT 4.0

typedef struct static_opts {
    sr_cli cli;
    sr_vehicle_opts vo;
    bool check;
} static_opts;

enum { OPT_VEHICLE = SR_OPT_FIRST_FREE, OPT_SET, OPT_CHECK };

static int static_apply(sr_cli *cli, int c, const char *arg, void *opts)
{
    static_opts *o = opts;
    switch (c) {
    case OPT_VEHICLE: o->vo.file = arg; return SR_CLI_TAKEN;
    case OPT_SET:
        if (o->vo.nsets == SR_SIM_MAX_SETS)
            return sr_cli_usage_error(cli, "too many --set options");
        o->vo.sets[o->vo.nsets++] = arg;
        return SR_CLI_TAKEN;
    case OPT_CHECK: o->check = true; return SR_CLI_TAKEN;
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options; usage errors exit 2. Returns -1 (SR_CLI_GO_ON) to go on. */
static int static_parse(static_opts *o, int argc, char **argv)
{
    static const struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        SR_OPT("vehicle", OPT_VEHICLE), SR_OPT("set", OPT_SET), SR_FLAG("check", OPT_CHECK),
        SR_OPTS_END};
    memset(o, 0, sizeof *o);
    sr_cli_init(&o->cli, &prog, argc, argv);
    return sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts, static_apply, o, 0);
}

/* Options consistent; the vehicle file loads and takes the overrides. */
static int static_check(const static_opts *o, sr_vehicle **v)
{
    return sr_vehicle_opts_load(&o->vo, v);
}

/* Equilibrium at rest on flat snow (the state runs and modes start from). */
static sr_status rest_on_snow(const sr_vehicle *v, double q[SR_SIM_NQ], sr_error *err)
{
    sr_sim_config c;
    sr_sim_config_init(&c);
    sr_sim *s = NULL;
    double y[SR_SIM_NY];
    sr_status st = sr_sim_new(v, &c, &s, err);
    if (!st)
        st = sr_sim_equilibrium(s, 0.0, 0.0, y, err);
    sr_sim_free(s);
    if (!st)
        memcpy(q, y, SR_SIM_NQ * sizeof(double));
    return st;
}

/* The clearance table on the rig and on snow; false when a stop is
 * engaged in either. */
static bool print_clearances(const sr_vehicle *v, const double q_rig[SR_SIM_NQ], const double *q_snow,
                             bool quiet, cJSON *json)
{
    sr_clearance a[SR_CLEARANCE_MAX], b[SR_CLEARANCE_MAX];
    size_t n = sr_vehicle_clearances(v, q_rig, a, SR_CLEARANCE_MAX);
    if (q_snow)
        sr_vehicle_clearances(v, q_snow, b, SR_CLEARANCE_MAX);
    bool clear = true;
    if (!quiet)
        printf("\nClearance to the stops       on the rig   at rest on snow   (mm or mrad; < 0: engaged)\n");
    cJSON *arr = json ? cJSON_AddArrayToObject(json, "clearances") : NULL;
    for (size_t i = 0; i < n; i++) {
        double sc = 1e3;
        clear = clear && a[i].clearance >= 0 && (!q_snow || b[i].clearance >= 0);
        if (!quiet) {
            printf("%-28s %10.2f", a[i].stop, sc * a[i].clearance);
            if (q_snow)
                printf(" %15.2f", sc * b[i].clearance);
            printf(" %s%s\n", a[i].unit[0] == 'r' ? "mrad" : "mm",
                   a[i].clearance < 0 || (q_snow && b[i].clearance < 0) ? "   ENGAGED" : "");
        }
        if (arr) {
            cJSON *e = cJSON_CreateObject();
            cJSON_AddStringToObject(e, "stop", a[i].stop);
            cJSON_AddStringToObject(e, "unit", a[i].unit);
            cJSON_AddNumberToObject(e, "rig", a[i].clearance);
            if (q_snow)
                cJSON_AddNumberToObject(e, "snow", b[i].clearance);
            cJSON_AddItemToArray(arr, e);
        }
    }
    return clear;
}

/* The loads and deflections beside Tables 4.1, 4.2; false outside the
 * seed's own errors. */
static bool print_tables(const sr_static_result *r, bool quiet)
{
    const sr_seed_static *sd = sr_seed_static_tables();
    double load[4] = {r->load_front_right, r->load_front_left, r->load_centre, r->load_rear};
    double defl[4] = {r->d_front_right, r->d_front_left, r->d_centre, r->d_rear_pivot};
    static const char *lname[4] = {"Front right", "Front left", "Center front wheels", "Rear pivot arm"};
    static const char *dname[4] = {"Front right (Dlr)", "Front left (Dll)", "Center (Dcs)", "Rear pivot arm (Dp)"};
    bool ok = true;
    if (!quiet)
        printf("Supported weight (N)    snowride  Table 4.2 simulator  prototype   diff   %% vs prototype\n");
    for (int i = 0; i < 4; i++) {
        double d = load[i] - sd->load_measured[i], pct = 100.0 * d / sd->load_measured[i];
        ok = ok && fabs(pct) <= LOAD_TOL_PCT;
        if (!quiet)
            printf("%-22s %9.1f %12.1f %16.1f %8.1f %10.1f\n", lname[i], load[i], sd->load_model[i],
                   sd->load_measured[i], d, pct);
    }
    if (!quiet) {
        printf("%-22s %9.1f %12.1f %16.1f %8.1f %10.2f\n\n", "Total", r->load_total, sd->load_total_model,
               sd->load_total_measured, r->load_total - sd->load_total_measured,
               100.0 * (r->load_total - sd->load_total_measured) / sd->load_total_measured);
        printf("Suspension deflection (mm) snowride  Table 4.1 model  measured   diff  full travel  %% of full travel\n");
    }
    for (int i = 0; i < 4; i++) {
        double d = defl[i] - sd->defl_measured[i], pct = 100.0 * d / sd->full_travel[i];
        ok = ok && fabs(pct) <= DEFL_TOL_PCT;
        if (!quiet)
            printf("%-25s %9.2f %11.2f %13.2f %8.2f %9.1f %12.2f\n", dname[i], 1e3 * defl[i],
                   1e3 * sd->defl_model[i], 1e3 * sd->defl_measured[i], 1e3 * d, 1e3 * sd->full_travel[i], pct);
    }
    if (!quiet) {
        printf("\nwhole-system CM %.4f m behind the ski pivot (Table 5.1: 1.06226 m)\n", r->a_system);
        printf("equilibrium: ");
        for (int i = 0; i < SR_SIM_NQ; i++)
            printf("%s%s=%.5g %s", i ? ", " : "", sr_sim_dof_name(i), r->q[i], sr_sim_dof_unit(i));
        printf("\n");
    }
    return ok;
}

static cJSON *static_json(const sr_vehicle *v, const sr_static_result *r)
{
    const sr_seed_static *sd = sr_seed_static_tables();
    double load[4] = {r->load_front_right, r->load_front_left, r->load_centre, r->load_rear};
    double defl[4] = {r->d_front_right, r->d_front_left, r->d_centre, r->d_rear_pivot};
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "vehicle", sr_vehicle_file(v));
    sr_json_add_array(o, "loads_N", load, 4);
    sr_json_add_array(o, "loads_table_4_2_prototype_N", sd->load_measured, 4);
    sr_json_add_array(o, "deflections_m", defl, 4);
    sr_json_add_array(o, "deflections_table_4_1_measured_m", sd->defl_measured, 4);
    sr_json_add_array(o, "q", r->q, SR_SIM_NQ);
    sr_json_add_number(o, "a_system_m", r->a_system);
    return o;
}

static int static_run(const static_opts *o, const sr_vehicle *v)
{
    sr_error err;
    sr_error_clear(&err);
    sr_static_result r;
    sr_status st = sr_vehicle_static(v, &r, &err);
    if (st) {
        sr_error_print(&err);
        return sr_status_exit_code(st);
    }
    bool quiet = o->cli.quiet;
    if (!quiet)
        printf("vehicle: %s\n  %s\nNewton: %d iterations, residual %.2g N\n\n", sr_vehicle_name(v),
               sr_vehicle_file(v), r.iterations, r.residual);
    bool ok = print_tables(&r, quiet);
    double q_snow[SR_SIM_NQ];
    sr_error e2;
    sr_error_clear(&e2);
    bool snow = rest_on_snow(v, q_snow, &e2) == SR_OK;
    if (!snow)
        sr_log_warn("no equilibrium at rest on flat snow: %s", e2.what);
    cJSON *json = o->cli.output ? static_json(v, &r) : NULL;
    bool clear = print_clearances(v, r.q, snow ? q_snow : NULL, quiet, json);
    if (!clear)
        sr_log_warn("a stop is engaged at rest: the static state and any linearisation about it include "
                    "the stop's stiffness");
    if (json) {
        cJSON_AddBoolToObject(json, "within_seed_errors", ok);
        cJSON_AddBoolToObject(json, "clear_of_stops", clear);
        st = sr_json_write_file(o->cli.output, json, o->cli.force, &err);
        cJSON_Delete(json);
        if (st) {
            sr_error_print(&err);
            return sr_status_exit_code(st);
        }
    }
    if (o->check && !(ok && clear)) {
        sr_log_error(!ok ? "static loads or deflections outside the seed's own errors (6 %% / 4 %%)"
                         : "a stop is engaged in the static state");
        return 1;
    }
    return 0;
}

int sr_sim_cmd_static(int argc, char **argv)
{
    static_opts o;
    int rc = static_parse(&o, argc, argv);
    if (rc >= 0)
        return rc;
    sr_vehicle *v;
    if ((rc = static_check(&o, &v)))
        return rc;
    rc = static_run(&o, v);
    sr_vehicle_free(v);
    return rc;
}
