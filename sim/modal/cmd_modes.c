/* cmd_modes.c — `snowride-sim modes`: natural modes of the 2-DOF pitch-bounce
 * model of eq. 4.1 (--linear; Tables 4.5, 4.6, 4.8) or of the full vehicle
 * model linearised about its static equilibrium (Table 4.7). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/cli.h"
#include "snowride/log.h"
#include "snowride/modal.h"
#include "snowride/modal_full.h"
#include "snowride/modal_io.h"

static const sr_program prog = {
    "snowride-sim modes",
    "natural modes: the 2-DOF pitch-bounce model (eq. 4.1) or the linearised full model",
    "usage: snowride-sim modes --linear [--config NAME | --all] [--set KEY=VALUE]... [-o DIR]\n"
    "       snowride-sim modes [VEHICLE] [--driver locked|free] [--damped] [--set KEY=VALUE]...\n"
    "                          [-o DIR]\n"
    "\n"
    "--linear: the linear 2-DOF pitch-bounce model of seed eq. 4.1 (Fig. 4.11) from its six\n"
    "parameters, Table 4.5 by default. Prints the natural frequencies (rad/s, Hz), the mode\n"
    "shapes Z/phi (m/rad, eq. 4.1 sign: the ski contact moves by Z + a phi), the pitch centres\n"
    "(the frame point with no vertical modal motion, m ahead of the sprung CM) and k^2/(ab),\n"
    "beside the seed's values (Table 4.6; Table 4.8 linear-theory columns) when no --set is\n"
    "given. An uncoupled mode's shape is printed as 'infinite' (pure bounce) or 'zero' (pure\n"
    "pitch); a double eigenvalue as 'any'.\n"
    "\n"
    "Without --linear: the full model of VEHICLE (default: the built-in mxz800-2004.json in <prefix>/share/snowride/vehicles)\n"
    "linearised about its static equilibrium on level ground (numerical Jacobian of the state\n"
    "equations, GSL nonsymmetric eigensolver): every mode's frequency, damping ratio and\n"
    "dominant coordinates, and the bounce and pitch modes in Table 4.7's form.\n"
    "\n"
    "Options:\n"
    "  --linear           the 2-DOF model of eq. 4.1\n"
    "  --config NAME      2-DOF configuration of Table 4.8: original (default), uncoupled,\n"
    "                     k2ab1, uncoupled-k2ab1, a125\n"
    "  --all              every configuration of Table 4.8\n"
    "  --set KEY=VALUE    2-DOF: kf kr (N/m), d a (m), m (kg), i (kg m^2), cf cr (N s/m),\n"
    "                     k2ab (sets i = k2ab m a (d-a)); applied in order after --config.\n"
    "                     Full model: any vehicle parameter (dotted path, SI units)\n"
    "  --driver MODE      full model: locked (driver rigidly fixed to the frame, as §4.3.3)\n"
    "                     or free (default locked)\n"
    "  --damped           full model: keep dampers, friction and traction (their slopes at\n"
    "                     rest give the damping ratios); default off, the condition of\n"
    "                     Table 4.7 (§4.3.3: \"with all damping removed\")\n"
    "  -o DIR             write DIR/modes.csv and DIR/modes.svg (a new folder; --force to\n"
    "                     replace)\n"};

/* The seed's printed values for comparison (Table 4.6 and the linear-theory
 * columns of Table 4.8), in Table 4.8's order of configurations. */
typedef struct {
    double freq[2];
    const char *shape[2];   /* as printed: numbers, "inf" */
} seed_row;
static const seed_row seed_tab48[] = {
    {{1.398, 1.985}, {"-2.74", "0.129"}},
    {{1.429, 1.9413}, {"inf", "0"}},
    {{1.3452, 1.570}, {"-1.0506", "0.5813"}},
    {{1.429, 1.429}, {"0.70", "-0.95454"}},
    {{1.2914, 2.5877}, {"-1.7391", "0.14026"}},
};
/* Table 4.6: rad/s and pitch centres "from CM" of the original configuration. */
static const double seed_tab46_omega[2] = {8.782, 12.47};
static const double seed_tab46_centre[2] = {-1.759, 0.0828};

static void print_linear(const char *config, int index, const sr_pb2_params *p,
                         const sr_pb2_modes *m, bool compare, FILE *csv)
{
    printf("2-DOF pitch-bounce model (eq. 4.1), configuration '%s'\n", config);
    printf("  Kf %.6g N/m  Kr %.6g N/m  d %.6g m  a %.6g m  m %.6g kg  I %.6g kg m^2\n", p->kf,
           p->kr, p->d, p->a, p->m, p->i);
    printf("  k^2/(ab) = %.4f   static coupling (aKf-bKr)/sqrt(K11 K22) = %.4g%s\n", m->k2ab,
           m->coupling, fabs(m->coupling) < SR_PB2_UNCOUPLED_TOL ? " (uncoupled)" : "");
    printf("  %-4s %-8s %10s %9s %12s %22s\n", "mode", "dominant", "omega rad/s", "freq Hz",
           "shape m/rad", "pitch centre");
    for (int j = 0; j < 2; j++) {
        const sr_pb2_mode *md = &m->mode[j];
        char sb[32], pc[48];
        sr_modal_shape_str(md->kind, md->shape, 5, sb, sizeof sb);
        if (md->kind == SR_SHAPE_INFINITE)
            snprintf(pc, sizeof pc, "none (pure bounce)");
        else if (md->kind == SR_SHAPE_ANY)
            snprintf(pc, sizeof pc, "any (double eigenvalue)");
        else if (md->kind == SR_SHAPE_ZERO)
            snprintf(pc, sizeof pc, "at the CM");
        else
            snprintf(pc, sizeof pc, "%.5g m %s", fabs(md->pitch_centre),
                     md->pitch_centre >= 0 ? "ahead" : "behind");
        printf("  %-4d %-8s %10.4f %9.4f %12s %22s\n", j + 1,
               md->bounce_dominant ? "bounce" : "pitch", md->omega, md->freq, sb, pc);
        if (csv)
            fprintf(csv, "%s,%d,%s,%.10g,%.10g,%s,%.10g,%.10g\n", config, j + 1,
                    md->bounce_dominant ? "bounce" : "pitch", md->omega, md->freq, sb,
                    md->pitch_centre, m->k2ab);
    }
    if (!compare || index < 0)
        return;
    const seed_row *r = &seed_tab48[index];
    printf("  seed (Table 4.8 linear theory%s):\n", index == 0 ? ", Table 4.6" : "");
    for (int j = 0; j < 2; j++) {
        const sr_pb2_mode *md = &m->mode[j];
        printf("    mode %d: %.5g Hz (ours %.5g, %+.3f %%), shape %s m/rad", j + 1, r->freq[j],
               md->freq, 100.0 * (md->freq - r->freq[j]) / r->freq[j], r->shape[j]);
        if (index == 0)
            printf(", %.4g rad/s (ours %.5g), pitch centre printed %.4g", seed_tab46_omega[j],
                   md->omega, seed_tab46_centre[j]);
        printf("\n");
    }
    if (index == 0)
        printf("    note: the seed's printed pitch centres are 0.642 x its mode shapes; the "
               "geometric\n    centre of a mode Z/phi is -Z/phi (eq. 4.1), which is what we print "
               "(docs/sim/modal.md)\n");
    if (index == 3)
        printf("    note: a double eigenvalue makes every combination a mode; the seed's "
               "shapes for\n    this row are one arbitrary eigenvector pair\n");
}

static int run_linear(const sr_cli *cli, const char *config, bool all, char **sets, int nsets)
{
    const char *const *names = sr_pb2_config_names();
    int first = 0, last = 0;
    if (!all) {
        int k = -1;
        for (int j = 0; names[j]; j++)
            if (!strcmp(names[j], config))
                k = j;
        if (k < 0) {
            sr_error e;
            sr_pb2_params tmp;
            sr_pb2_config(config, &tmp, &e);
            sr_error_print(&e);
            return SR_EXIT_INPUT;
        }
        first = last = k;
    } else {
        for (last = 0; names[last + 1]; last++)
            ;
    }
    sr_error err;
    sr_error_clear(&err);
    sr_adir *dir = NULL;
    sr_modal_text csv = {0};
    if (cli->output) {
        if (sr_adir_begin(cli->output, cli->force, &dir, &err) != SR_OK ||
            sr_modal_text_open(&csv, &err) != SR_OK) {
            sr_adir_abort(dir);
            sr_error_print(&err);
            return sr_status_exit_code(err.status);
        }
        fprintf(csv.f, "# 2-DOF pitch-bounce model, seed eq. 4.1; shape Z/phi in eq. 4.1 sign; "
                       "pitch centre m ahead of the sprung CM\n"
                       "config,mode,dominant,omega_rad_s,freq_hz,shape_m_per_rad,"
                       "pitch_centre_m,k2ab\n");
    }
    sr_plot *fig = NULL;
    int rc = SR_EXIT_OK;
    for (int k = first; k <= last; k++) {
        sr_pb2_params p;
        sr_pb2_config(names[k], &p, NULL);
        sr_status s = SR_OK;
        for (int j = 0; j < nsets && s == SR_OK; j++)
            s = sr_pb2_set(&p, sets[j], &err);
        sr_pb2_modes m;
        if (s == SR_OK)
            s = sr_pb2_modes_solve(&p, &m, &err);
        if (s != SR_OK) {
            sr_error_print(&err);
            rc = sr_status_exit_code(s);
            break;
        }
        if (k > first)
            printf("\n");
        print_linear(names[k], k, &p, &m, nsets == 0, csv.f);
        if (dir && k == first) {
            char title[128];
            snprintf(title, sizeof title, "2-DOF pitch-bounce modes (eq. 4.1), %s", names[k]);
            fig = sr_modal_shape_plot(title, p.a, p.d - p.a, &m);
        }
    }
    if (!dir) {
        return rc;
    }
    if (rc != SR_EXIT_OK) {
        sr_plot_free(fig);
        sr_modal_text_abort(&csv);
        sr_adir_abort(dir);
        return rc;
    }
    sr_status s = sr_modal_text_commit(&csv, sr_adir_path(dir), "modes.csv", &err);
    if (s == SR_OK && fig)
        s = sr_modal_plot_commit(fig, sr_adir_path(dir), "modes.svg", &err);
    else
        sr_plot_free(fig);
    if (s == SR_OK)
        s = sr_adir_commit(dir, &err);
    else
        sr_adir_abort(dir);
    if (s != SR_OK) {
        sr_error_print(&err);
        return sr_status_exit_code(s);
    }
    return SR_EXIT_OK;
}

/* Table 4.7: the simulator's two first modes. */
static const double seed_t47_omega[2] = {8.991, 11.54};
static const double seed_t47_freq[2] = {1.431, 1.837};
static const double seed_t47_shape[2] = {-1.902, 0.1869};
static const double seed_t47_centre[2] = {-1.221, 0.120};

static const char *dof_label(int i)
{
    static const char *const names[SR_FULL_MAX_DOF] = {"X", "Z", "phi_c", "D_l", "phi_s",
                                                       "D_r", "phi_r", "phi_b", "D_s"};
    return i >= 0 && i < SR_FULL_MAX_DOF ? names[i] : "-";
}

static int full_modes(const sr_cli *cli, const char *vehicle, bool locked, bool damped,
                      const char *const *sets, int nsets)
{
    sr_full_opts fo;
    sr_full_opts_default(&fo);
    fo.vehicle = vehicle;
    fo.sets = sets;
    fo.nsets = (size_t)nsets;
    fo.driver_locked = locked;
    fo.damped = damped;
    sr_error err;
    sr_error_clear(&err);
    sr_full_model *fm = NULL;
    sr_full_modes m;
    sr_adir *dir = NULL;
    sr_status s = sr_full_model_new(&fo, &fm, &err);
    if (s == SR_OK)
        s = sr_full_modes_solve(fm, &m, &err);
    if (s == SR_OK && cli->output)
        s = sr_adir_begin(cli->output, cli->force, &dir, &err);
    if (s != SR_OK) {
        sr_full_model_free(fm);
        sr_error_print(&err);
        return sr_status_exit_code(s);
    }
    char engaged[512];
    if (sr_full_model_stops_engaged(fm, engaged, sizeof engaged))
        sr_log_warn("stop engaged at the static equilibrium (%s): its stiffness is part of these modes",
                    engaged);
    printf("full model linearised about static equilibrium: %s\n", sr_full_model_name(fm));
    printf("  free coordinates:");
    for (size_t i = 0; i < m.nfree; i++)
        printf(" %s", dof_label(m.free_dof[i]));
    printf("  (angles weighted by the sprung radius of gyration %.3f m in the shares)\n",
           m.k_gyration);
    printf("  %-4s %10s %9s %8s  %s\n", "mode", "omega rad/s", "freq Hz", "zeta",
           "dominant coordinates (share)");
    for (size_t j = 0; j < m.n; j++) {
        const sr_full_mode *md = &m.mode[j];
        printf("  %-4zu %10.4f %9.4f %8.4f ", j + 1, md->omega_n, md->freq,
               fabs(md->zeta) < 5e-5 ? 0.0 : md->zeta);
        for (int r = 0; r < 3 && md->dominant[r] >= 0; r++)
            printf(" %s %.0f%%", dof_label(md->dominant[r]), 100 * md->share[md->dominant[r]]);
        if ((int)j == m.bounce)
            printf("   <- bounce");
        if ((int)j == m.pitch)
            printf("   <- pitch");
        if (!md->oscillatory)
            printf("   (not oscillatory)");
        printf("\n");
    }
    printf("  Table 4.7 form:\n");
    printf("  %-6s %12s %10s %12s %16s   seed: %s\n", "mode", "omega rad/s", "freq Hz",
           "shape m/rad", "pitch centre m", "rad/s [Hz], shape, centre; deviation of Hz");
    for (int r = 0; r < 2; r++) {
        int j = r == 0 ? m.bounce : m.pitch;
        if (j < 0) {
            printf("  %-6s not found\n", r == 0 ? "bounce" : "pitch");
            continue;
        }
        const sr_full_mode *md = &m.mode[j];
        double shape = r == 0 ? m.shape_bounce : m.shape_pitch;
        printf("  %-6s %12.4f %10.4f %12.4g %16.4g   %.4g [%.4g], %.4g, %.4g; %+.1f %%\n",
               r == 0 ? "bounce" : "pitch", md->omega_n, md->freq, shape, -shape,
               seed_t47_omega[r], seed_t47_freq[r], seed_t47_shape[r], seed_t47_centre[r],
               100.0 * (md->freq / seed_t47_freq[r] - 1.0));
    }
    if (dir) {
        const char *d = sr_adir_path(dir);
        sr_modal_text t;
        s = sr_modal_text_open(&t, &err);
        if (s == SR_OK) {
            fprintf(t.f, "# full model linearised about static equilibrium: %s\n"
                         "mode,omega_rad_s,freq_hz,zeta,oscillatory,role,dominant1,share1,"
                         "dominant2,share2,dominant3,share3,shape_m_per_rad\n",
                    sr_full_model_name(fm));
            for (size_t j = 0; j < m.n; j++) {
                const sr_full_mode *md = &m.mode[j];
                const char *role = (int)j == m.bounce ? "bounce" : (int)j == m.pitch ? "pitch" : "";
                fprintf(t.f, "%zu,%.8g,%.8g,%.6g,%d,%s", j + 1, md->omega_n, md->freq, md->zeta,
                        md->oscillatory, role);
                for (int r = 0; r < 3; r++)
                    fprintf(t.f, ",%s,%.4f", dof_label(md->dominant[r]),
                            md->dominant[r] >= 0 ? md->share[md->dominant[r]] : 0.0);
                if ((int)j == m.bounce)
                    fprintf(t.f, ",%.8g\n", m.shape_bounce);
                else if ((int)j == m.pitch)
                    fprintf(t.f, ",%.8g\n", m.shape_pitch);
                else
                    fprintf(t.f, ",\n");
            }
            s = sr_modal_text_commit(&t, d, "modes.csv", &err);
        }
        if (s == SR_OK && m.bounce >= 0 && m.pitch >= 0) {
            /* Frame line of the two modes, as for the 2-DOF figure; the
             * frame length from the 2-DOF defaults (Table 4.5 a, d). */
            sr_pb2_modes pm;
            memset(&pm, 0, sizeof pm);
            for (int r = 0; r < 2; r++) {
                const sr_full_mode *md = &m.mode[r == 0 ? m.bounce : m.pitch];
                pm.mode[r].omega = md->omega_n;
                pm.mode[r].freq = md->freq;
                pm.mode[r].kind = SR_SHAPE_FINITE;
                pm.mode[r].shape = r == 0 ? m.shape_bounce : m.shape_pitch;
                pm.mode[r].bounce_dominant = r == 0;
            }
            sr_pb2_params dp;
            sr_pb2_default(&dp);
            char title[400];
            snprintf(title, sizeof title, "Bounce and pitch modes: %s", sr_full_model_name(fm));
            sr_plot *p = sr_modal_shape_plot(title, dp.a, dp.d - dp.a, &pm);
            s = p ? sr_modal_plot_commit(p, d, "modes.svg", &err)
                  : sr_error_set(&err, SR_E_NOMEM, NULL, -1, -1, "plot");
        }
        if (s == SR_OK)
            s = sr_adir_commit(dir, &err);
        else
            sr_adir_abort(dir);
    }
    sr_full_model_free(fm);
    if (s != SR_OK) {
        sr_error_print(&err);
        return sr_status_exit_code(s);
    }
    return SR_EXIT_OK;
}

enum { OPT_LINEAR = SR_OPT_FIRST_FREE, OPT_CONFIG, OPT_ALL, OPT_SET, OPT_DRIVER, OPT_DAMPED };

int sr_sim_cmd_modes(int argc, char **argv)
{
    sr_cli cli;
    sr_cli_init(&cli, &prog, argc, argv);
    struct option opts[] = {SR_CLI_COMMON_LONGOPTS,
                            {"linear", no_argument, 0, OPT_LINEAR},
                            {"config", required_argument, 0, OPT_CONFIG},
                            {"all", no_argument, 0, OPT_ALL},
                            {"set", required_argument, 0, OPT_SET},
                            {"driver", required_argument, 0, OPT_DRIVER},
                            {"damped", no_argument, 0, OPT_DAMPED},
                            {0, 0, 0, 0}};
    bool linear = false, all = false, config_given = false;
    const char *config = "original";
    bool driver_locked = true, damped = false;
    char **sets = calloc((size_t)argc + 1, sizeof *sets);
    int nsets = 0;
    if (!sets)
        return SR_EXIT_INTERNAL;
    int c, rc = -1;
    while (rc < 0 && (c = sr_cli_next_option(&cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, opts,
                                             &rc)) != SR_CLI_END) {
        if (c == SR_CLI_STOP)
            break;
        switch (c) {
        case OPT_LINEAR: linear = true; break;
        case OPT_CONFIG: config = optarg; config_given = true; break;
        case OPT_ALL: all = true; break;
        case OPT_DAMPED: damped = true; break;
        case OPT_SET: sets[nsets++] = optarg; break;
        case OPT_DRIVER:
            if (!strcmp(optarg, "locked"))
                driver_locked = true;
            else if (!strcmp(optarg, "free"))
                driver_locked = false;
            else
                rc = sr_cli_usage_error(&cli, "--driver expects 'locked' or 'free', got '%s'",
                                        optarg);
            break;
        default: rc = sr_cli_usage_error(&cli, NULL); break;
        }
    }
    if (rc < 0) {
        sr_cli_finish(&cli);
        if (linear) {
            if (optind < argc)
                rc = sr_cli_usage_error(&cli, "--linear takes no vehicle file ('%s')",
                                        argv[optind]);
            else if (all && config_given)
                rc = sr_cli_usage_error(&cli, "--all and --config exclude each other");
            else
                rc = run_linear(&cli, config, all, sets, nsets);
        } else if (config_given || all) {
            rc = sr_cli_usage_error(&cli, "--config and --all need --linear");
        } else if (optind + 1 < argc) {
            rc = sr_cli_usage_error(&cli, "one vehicle file at most");
        } else {
            rc = full_modes(&cli, optind < argc ? argv[optind] : NULL, driver_locked, damped,
                            (const char *const *)sets, nsets);
        }
    }
    free(sets);
    return rc;
}
