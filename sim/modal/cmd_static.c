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
    "Tables 4.1 and 4.2 with the differences.\n\n"
    "options:\n"
    "  --vehicle FILE     vehicle JSON (default: the built-in mxz800-2004.json)\n"
    "  --set PATH=VALUE   override one parameter (SI units; repeatable), e.g.\n"
    "                     --set front.spring.scale=0.8\n"
    "  --check            exit 1 unless loads are within 6 % of the prototype\n"
    "                     (Table 4.2) and deflections within 4 % of full travel\n"
    "                     of the measurements (Table 4.1)\n"
    "  -o, --output FILE  also write the result as JSON\n"
    "  --force            overwrite the output\n"
    "  -v, -q             more / fewer messages\n"
    "  -h, --help         this text;  --version\n"};

/* The seed's own errors (Tables 4.1, 4.2): the acceptance bands of --check. */
#define LOAD_TOL_PCT 6.0
#define DEFL_TOL_PCT 4.0

int sr_sim_cmd_static(int argc, char **argv)
{
    sr_cli cli;
    sr_cli_init(&cli, &prog, argc, argv);
    sr_vehicle_opts vo = {0};
    bool check = false;
    enum { OPT_VEHICLE = SR_OPT_FIRST_FREE, OPT_SET, OPT_CHECK };
    struct option opts[] = {SR_CLI_COMMON_LONGOPTS,
                            {"vehicle", required_argument, 0, OPT_VEHICLE},
                            {"set", required_argument, 0, OPT_SET},
                            {"check", no_argument, 0, OPT_CHECK},
                            {0, 0, 0, 0}};
    int c, stop;
    while ((c = sr_cli_next_option(&cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts,
                                   &stop)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            return stop;
        switch (c) {
        case OPT_VEHICLE: vo.file = optarg; break;
        case OPT_SET:
            if (vo.nsets == SR_SIM_MAX_SETS)
                return sr_cli_usage_error(&cli, "too many --set options");
            vo.sets[vo.nsets++] = optarg;
            break;
        case OPT_CHECK: check = true; break;
        default: return sr_cli_usage_error(&cli, NULL);
        }
    }
    if (optind < argc)
        return sr_cli_usage_error(&cli, "unexpected argument '%s'", argv[optind]);
    sr_cli_finish(&cli);
    sr_vehicle *v;
    int rc = sr_vehicle_opts_load(&vo, &v);
    if (rc)
        return rc;
    sr_error err;
    sr_error_clear(&err);
    sr_static_result r;
    sr_status st = sr_vehicle_static(v, &r, &err);
    if (st) {
        sr_error_print(&err);
        sr_vehicle_free(v);
        return sr_status_exit_code(st);
    }
    const sr_seed_static *sd = sr_seed_static_tables();
    double load[4] = {r.load_front_right, r.load_front_left, r.load_centre, r.load_rear};
    double defl[4] = {r.d_front_right, r.d_front_left, r.d_centre, r.d_rear_pivot};
    static const char *lname[4] = {"Front right", "Front left", "Center front wheels", "Rear pivot arm"};
    static const char *dname[4] = {"Front right (Dlr)", "Front left (Dll)", "Center (Dcs)", "Rear pivot arm (Dp)"};
    bool ok = true;
    printf("vehicle: %s\n  %s\nNewton: %d iterations, residual %.2g N\n\n", sr_vehicle_name(v),
           sr_vehicle_file(v), r.iterations, r.residual);
    printf("Supported weight (N)    snowride  Table 4.2 simulator  prototype   diff   %% vs prototype\n");
    for (int i = 0; i < 4; i++) {
        double d = load[i] - sd->load_measured[i], pct = 100.0 * d / sd->load_measured[i];
        ok = ok && fabs(pct) <= LOAD_TOL_PCT;
        printf("%-22s %9.1f %12.1f %16.1f %8.1f %10.1f\n", lname[i], load[i], sd->load_model[i],
               sd->load_measured[i], d, pct);
    }
    printf("%-22s %9.1f %12.1f %16.1f %8.1f %10.2f\n\n", "Total", r.load_total, sd->load_total_model,
           sd->load_total_measured, r.load_total - sd->load_total_measured,
           100.0 * (r.load_total - sd->load_total_measured) / sd->load_total_measured);
    printf("Suspension deflection (mm) snowride  Table 4.1 model  measured   diff  full travel  %% of full travel\n");
    for (int i = 0; i < 4; i++) {
        double d = defl[i] - sd->defl_measured[i], pct = 100.0 * d / sd->full_travel[i];
        ok = ok && fabs(pct) <= DEFL_TOL_PCT;
        printf("%-25s %9.2f %11.2f %13.2f %8.2f %9.1f %12.2f\n", dname[i], 1e3 * defl[i],
               1e3 * sd->defl_model[i], 1e3 * sd->defl_measured[i], 1e3 * d, 1e3 * sd->full_travel[i], pct);
    }
    printf("\nwhole-system CM %.4f m behind the ski pivot (Table 5.1: 1.06226 m)\n", r.a_system);
    printf("equilibrium: ");
    for (int i = 0; i < SR_SIM_NQ; i++)
        printf("%s%s=%.5g %s", i ? ", " : "", sr_sim_dof_name(i), r.q[i], sr_sim_dof_unit(i));
    printf("\n");
    if (cli.output) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "vehicle", sr_vehicle_file(v));
        sr_json_add_array(o, "loads_N", load, 4);
        sr_json_add_array(o, "loads_table_4_2_prototype_N", sd->load_measured, 4);
        sr_json_add_array(o, "deflections_m", defl, 4);
        sr_json_add_array(o, "deflections_table_4_1_measured_m", sd->defl_measured, 4);
        sr_json_add_array(o, "q", r.q, SR_SIM_NQ);
        sr_json_add_number(o, "a_system_m", r.a_system);
        cJSON_AddBoolToObject(o, "within_seed_errors", ok);
        st = sr_json_write_file(cli.output, o, cli.force, &err);
        cJSON_Delete(o);
        if (st) {
            sr_error_print(&err);
            sr_vehicle_free(v);
            return sr_status_exit_code(st);
        }
    }
    sr_vehicle_free(v);
    if (check && !ok) {
        sr_log_error("static loads or deflections outside the seed's own errors (6 %% / 4 %%)");
        return 1;
    }
    return 0;
}
