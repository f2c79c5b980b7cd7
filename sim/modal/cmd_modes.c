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

/* The human summary on stdout, silenced by -q. */
#define SAY(...)               \
    do {                       \
        if (!quiet)            \
            printf(__VA_ARGS__); \
    } while (0)

static void print_linear(const char *config, int index, const sr_pb2_params *p,
                         const sr_pb2_modes *m, bool compare, FILE *csv, bool quiet)
{
    SAY("2-DOF pitch-bounce model (eq. 4.1), configuration '%s'\n", config);
    SAY("  Kf %.6g N/m  Kr %.6g N/m  d %.6g m  a %.6g m  m %.6g kg  I %.6g kg m^2\n", p->kf,
           p->kr, p->d, p->a, p->m, p->i);
    SAY("  k^2/(ab) = %.4f   static coupling (aKf-bKr)/sqrt(K11 K22) = %.4g%s\n", m->k2ab,
           m->coupling, fabs(m->coupling) < SR_PB2_UNCOUPLED_TOL ? " (uncoupled)" : "");
    SAY("  %-4s %-8s %10s %9s %12s %22s\n", "mode", "dominant", "omega rad/s", "freq Hz",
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
        SAY("  %-4d %-8s %10.4f %9.4f %12s %22s\n", j + 1,
               md->bounce_dominant ? "bounce" : "pitch", md->omega, md->freq, sb, pc);
        if (csv)
            fprintf(csv, "%s,%d,%s,%.10g,%.10g,%s,%.10g,%.10g\n", config, j + 1,
                    md->bounce_dominant ? "bounce" : "pitch", md->omega, md->freq, sb,
                    md->pitch_centre, m->k2ab);
    }
    if (!compare || index < 0)
        return;
    const seed_row *r = &seed_tab48[index];
    SAY("  seed (Table 4.8 linear theory%s):\n", index == 0 ? ", Table 4.6" : "");
    for (int j = 0; j < 2; j++) {
        const sr_pb2_mode *md = &m->mode[j];
        SAY("    mode %d: %.5g Hz (ours %.5g, %+.3f %%), shape %s m/rad", j + 1, r->freq[j],
               md->freq, 100.0 * (md->freq - r->freq[j]) / r->freq[j], r->shape[j]);
        if (index == 0)
            SAY(", %.4g rad/s (ours %.5g), pitch centre printed %.4g", seed_tab46_omega[j],
                   md->omega, seed_tab46_centre[j]);
        SAY("\n");
    }
    if (index == 0)
        SAY("    note: the seed's printed pitch centres are 0.642 x its mode shapes; the "
               "geometric\n    centre of a mode Z/phi is -Z/phi (eq. 4.1), which is what we print "
               "(docs/sim/modal.md)\n");
    if (index == 3)
        SAY("    note: a double eigenvalue makes every combination a mode; the seed's "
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
        if (k > first && !cli->quiet)
            printf("\n");
        print_linear(names[k], k, &p, &m, nsets == 0, csv.f, cli->quiet);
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

/* The output folder of the full model's modes: modes.csv, modes.svg. */
static sr_status write_full_modes(const sr_full_model *fm, const sr_full_modes *mm, sr_adir *dir,
                                  sr_error *errp)
{
    const char *d = sr_adir_path(dir);
    sr_modal_text t;
    sr_status s = sr_modal_text_open(&t, errp);
    if (s == SR_OK) {
        fprintf(t.f, "# full model linearised about static equilibrium: %s\n"
                     "mode,omega_rad_s,freq_hz,zeta,oscillatory,role,dominant1,share1,"
                     "dominant2,share2,dominant3,share3,shape_m_per_rad\n",
                sr_full_model_name(fm));
        for (size_t j = 0; j < mm->n; j++) {
            const sr_full_mode *md = &mm->mode[j];
            const char *role = (int)j == mm->bounce ? "bounce" : (int)j == mm->pitch ? "pitch" : "";
            fprintf(t.f, "%zu,%.8g,%.8g,%.6g,%d,%s", j + 1, md->omega_n, md->freq, md->zeta,
                    md->oscillatory, role);
            for (int r = 0; r < 3; r++)
                fprintf(t.f, ",%s,%.4f", dof_label(md->dominant[r]),
                        md->dominant[r] >= 0 ? md->share[md->dominant[r]] : 0.0);
            if ((int)j == mm->bounce)
                fprintf(t.f, ",%.8g\n", mm->shape_bounce);
            else if ((int)j == mm->pitch)
                fprintf(t.f, ",%.8g\n", mm->shape_pitch);
            else
                fprintf(t.f, ",\n");
        }
        s = sr_modal_text_commit(&t, d, "modes.csv", errp);
    }
    if (s == SR_OK && mm->bounce >= 0 && mm->pitch >= 0) {
        /* Frame line of the two modes, as for the 2-DOF figure; the
         * frame length from the 2-DOF defaults (Table 4.5 a, d). */
        sr_pb2_modes pm;
        memset(&pm, 0, sizeof pm);
        for (int r = 0; r < 2; r++) {
            const sr_full_mode *md = &mm->mode[r == 0 ? mm->bounce : mm->pitch];
            pm.mode[r].omega = md->omega_n;
            pm.mode[r].freq = md->freq;
            pm.mode[r].kind = SR_SHAPE_FINITE;
            pm.mode[r].shape = r == 0 ? mm->shape_bounce : mm->shape_pitch;
            pm.mode[r].bounce_dominant = r == 0;
        }
        sr_pb2_params dp;
        sr_pb2_default(&dp);
        char title[400];
        snprintf(title, sizeof title, "Bounce and pitch modes: %s", sr_full_model_name(fm));
        sr_plot *p = sr_modal_shape_plot(title, dp.a, dp.d - dp.a, &pm);
        s = p ? sr_modal_plot_commit(p, d, "modes.svg", errp)
              : sr_error_set(errp, SR_E_NOMEM, NULL, -1, -1, "plot");
    }
    if (s == SR_OK)
        s = sr_adir_commit(dir, errp);
    else
        sr_adir_abort(dir);
    return s;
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
    bool quiet = cli->quiet;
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
    SAY("full model linearised about static equilibrium: %s\n", sr_full_model_name(fm));
    SAY("  free coordinates:");
    for (size_t i = 0; i < m.nfree; i++)
        SAY(" %s", dof_label(m.free_dof[i]));
    SAY("  (angles weighted by the sprung radius of gyration %.3f m in the shares)\n",
           m.k_gyration);
    SAY("  %-4s %10s %9s %8s  %s\n", "mode", "omega rad/s", "freq Hz", "zeta",
           "dominant coordinates (share)");
    for (size_t j = 0; j < m.n; j++) {
        const sr_full_mode *md = &m.mode[j];
        SAY("  %-4zu %10.4f %9.4f %8.4f ", j + 1, md->omega_n, md->freq,
               fabs(md->zeta) < 5e-5 ? 0.0 : md->zeta);
        for (int r = 0; r < 3 && md->dominant[r] >= 0; r++)
            SAY(" %s %.0f%%", dof_label(md->dominant[r]), 100 * md->share[md->dominant[r]]);
        if ((int)j == m.bounce)
            SAY("   <- bounce");
        if ((int)j == m.pitch)
            SAY("   <- pitch");
        if (!md->oscillatory)
            SAY("   (not oscillatory)");
        SAY("\n");
    }
    SAY("  Table 4.7 form:\n");
    SAY("  %-6s %12s %10s %12s %16s   seed: %s\n", "mode", "omega rad/s", "freq Hz",
           "shape m/rad", "pitch centre m", "rad/s [Hz], shape, centre; deviation of Hz");
    for (int r = 0; r < 2; r++) {
        int j = r == 0 ? m.bounce : m.pitch;
        if (j < 0) {
            SAY("  %-6s not found\n", r == 0 ? "bounce" : "pitch");
            continue;
        }
        const sr_full_mode *md = &m.mode[j];
        double shape = r == 0 ? m.shape_bounce : m.shape_pitch;
        SAY("  %-6s %12.4f %10.4f %12.4g %16.4g   %.4g [%.4g], %.4g, %.4g; %+.1f %%\n",
               r == 0 ? "bounce" : "pitch", md->omega_n, md->freq, shape, -shape,
               seed_t47_omega[r], seed_t47_freq[r], seed_t47_shape[r], seed_t47_centre[r],
               100.0 * (md->freq / seed_t47_freq[r] - 1.0));
    }
    if (dir)
        s = write_full_modes(fm, &m, dir, &err);
    sr_full_model_free(fm);
    if (s != SR_OK) {
        sr_error_print(&err);
        return sr_status_exit_code(s);
    }
    return SR_EXIT_OK;
}

enum { OPT_LINEAR = SR_OPT_FIRST_FREE, OPT_CONFIG, OPT_ALL, OPT_SET, OPT_DRIVER, OPT_DAMPED };

typedef struct {
    sr_cli cli;
    bool linear, all, config_given, driver_locked, damped;
    const char *config;
    char **sets;          /* --set KEY=VALUE in the order given; room for argc */
    int nsets;
    const char *vehicle;  /* the full model's vehicle file, NULL: the default */
} modes_options;

static const struct option modes_longopts[] = {
    SR_CLI_COMMON_LONGOPTS,
    SR_FLAG("linear", OPT_LINEAR), SR_OPT("config", OPT_CONFIG), SR_FLAG("all", OPT_ALL),
    SR_OPT("set", OPT_SET), SR_OPT("driver", OPT_DRIVER), SR_FLAG("damped", OPT_DAMPED), SR_OPTS_END};

static int modes_apply(sr_cli *cli, int c, const char *arg, void *opts)
{
    modes_options *o = opts;
    switch (c) {
    case OPT_LINEAR: o->linear = true; return SR_CLI_TAKEN;
    case OPT_CONFIG: o->config = arg; o->config_given = true; return SR_CLI_TAKEN;
    case OPT_ALL: o->all = true; return SR_CLI_TAKEN;
    case OPT_DAMPED: o->damped = true; return SR_CLI_TAKEN;
    case OPT_SET: o->sets[o->nsets++] = (char *)arg; return SR_CLI_TAKEN;
    case OPT_DRIVER:
        if (strcmp(arg, "locked") && strcmp(arg, "free"))
            return sr_cli_usage_error(cli, "--driver expects 'locked' or 'free', got '%s'", arg);
        o->driver_locked = !strcmp(arg, "locked");
        return SR_CLI_TAKEN;
    default: return SR_CLI_UNKNOWN;
    }
}

/* argv -> options, their combinations checked. SR_CLI_GO_ON or the exit code. */
static int modes_parse(int argc, char **argv, modes_options *o)
{
    sr_cli_init(&o->cli, &prog, argc, argv);
    int rc = sr_cli_parse_options(&o->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS, modes_longopts, modes_apply, o,
                                  -1);
    if (rc != SR_CLI_GO_ON)
        return rc;
    if (o->linear) {
        if (optind < argc)
            return sr_cli_usage_error(&o->cli, "--linear takes no vehicle file ('%s')", argv[optind]);
        if (o->all && o->config_given)
            return sr_cli_usage_error(&o->cli, "--all and --config exclude each other");
    } else if (o->config_given || o->all) {
        return sr_cli_usage_error(&o->cli, "--config and --all need --linear");
    } else if (optind + 1 < argc) {
        return sr_cli_usage_error(&o->cli, "one vehicle file at most");
    }
    o->vehicle = optind < argc ? argv[optind] : NULL;
    return SR_CLI_GO_ON;
}

int sr_sim_cmd_modes(int argc, char **argv)
{
    modes_options o = {.config = "original", .driver_locked = true};
    o.sets = calloc((size_t)argc + 1, sizeof *o.sets);
    if (!o.sets)
        return SR_EXIT_INTERNAL;
    int rc = modes_parse(argc, argv, &o);
    if (rc == SR_CLI_GO_ON)
        rc = o.linear ? run_linear(&o.cli, o.config, o.all, o.sets, o.nsets)
                      : full_modes(&o.cli, o.vehicle, o.driver_locked, o.damped,
                                   (const char *const *)o.sets, o.nsets);
    free(o.sets);
    return rc;
}
