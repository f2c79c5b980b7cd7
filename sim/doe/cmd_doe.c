/* cmd_doe.c — `snowride-sim doe`: the response-surface study of ride comfort
 * (seed chapter 5). Options only; the work is in doe_*.c. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "snowride/cli.h"
#include "snowride/doe_study.h"
#include "snowride/log.h"
#include "snowride/status.h"

int sr_sim_cmd_doe(int argc, char **argv);

static const sr_program prog = {
    "snowride-sim doe",
    "design of experiments and response surfaces of ride comfort (seed chapter 5)",
    "usage: snowride-sim doe [run] [options] -o DIR       design, runs, analysis into DIR\n"
    "       snowride-sim doe run --emit-jobs [options] -o DIR   job list instead of runs\n"
    "       snowride-sim doe collect DIR [-o OUT]          analyse the runs of a job list\n"
    "       snowride-sim doe descent [options] -o DIR      Phase 1 steepest descent (5.3.2)\n"
    "       snowride-sim doe design [options] -o FILE      only the design matrix (design.csv)\n"
    "\n"
    "DIR gets design.csv, results.csv, model.json, report.html (docs/sim/doe.md). The\n"
    "default study is the seed's screening: Table 5.1's nine factors (a +-10 %, the\n"
    "eight curve scales +-20 %) in the 2^(9-3) of resolution IV (G=ABCD, H=ACEF,\n"
    "J=CDEF), response rms Azb over the protocol of section 5.2.\n"
    "\n"
    "factors and design:\n"
    "  --factor [NAME=]PATH:LOW:HIGH  a factor (repeat; natural units of the parameter);\n"
    "                             default: Table 5.1 (descent: Ds Dr Kr Kf Ks, +-20 %)\n"
    "  --design KIND              full | frac | ccd | fcc | lhs | dopt (default frac)\n"
    "  --fraction P               p of the 2^(k-p) (frac, ccd core); default: seed's 3 for\n"
    "                             Table 5.1, else the smallest 2^(k-p) >= 2k runs\n"
    "  --generators LIST          G=ABCD,H=ACEF,J=CDEF (default: minimum aberration search)\n"
    "  --alpha A                  CCD axial distance, coded (default rotatable nF^(1/4))\n"
    "  --centre N                 CCD centre points (default 2)\n"
    "  --runs N                   LHS / D-optimal runs (default 2 x quadratic terms)\n"
    "  --levels L                 D-optimal candidate levels per factor (default 4)\n"
    "  --seed S                   LHS / D-optimal seed (default 1)\n"
    "  --model M                  linear | 2fi | quadratic | cubic (default: linear for\n"
    "                             factorials, quadratic for ccd/fcc, cubic for lhs/dopt)\n"
    "  --max-runs N               refuse designs of more runs (default 4096)\n"
    "  --contour F1,F2            factor names of the contour plot (default: the two\n"
    "                             largest linear effects)\n"
    "response:\n"
    "  --response CH[:METRIC]     channel and metric rms|peak99|mean|std (default Azb:rms)\n"
    "  --smooth-spikes            remove single-point spikes first (section 5.2)\n"
    "  --spike-threshold T        robust sigmas of a spike (default 8)\n"
    "protocol (section 5.2):\n"
    "  --vehicle FILE             vehicle JSON (default: the compiled-in default vehicle)\n"
    "  --set PATH=VALUE           override a vehicle parameter (repeat)\n"
    "  --profile FILE             trail profile CSV (default: synthesised, below)\n"
    "  --trail lower|mean|upper   Table 2.5 curve of the synthesised trail (default mean)\n"
    "  --trail-seed S             its seed (default 2)\n"
    "  --trail-length M           its length, m (default: --distance + 27, i.e. 60)\n"
    "  --speed V                  initial and target speed, m/s (default 15)\n"
    "  --distance D               distance run, m (default 33)\n"
    "  --rate R                   output rate of a run, Hz (default 500)\n"
    "  --kp K                     P controller gain, N m/(m/s) (default 500, as run's; limits\n"
    "                             -400..800 N m, as snowride-sim run)\n"
    "running:\n"
    "  -j, --jobs N               parallel runs (default: online CPUs)\n"
    "  --emit-jobs                write DIR/jobs.txt (one snowride-sim run per point) and\n"
    "                             DIR/runs/ instead of running; then `doe collect DIR`\n"
    "  --program PATH             the snowride-sim of the job lines (default: this one,\n"
    "                             by absolute path)\n"
    "  --cluster slurm|parallel   as --emit-jobs, plus job arrays in DIR (docs/cluster.md):\n"
    "                             level 0 the points, level 1 `doe collect DIR`;\n"
    "                             slurm: DIR/submit.sh; parallel: DIR/level-K.txt.\n"
    "                             Programs named bare (PATH or SNOWRIDE_PREFIX)\n"
    "  --units-per-task K         --cluster slurm: K points per array task (default: about\n"
    "                             a minute of work per task, at least 32 tasks)\n"
    "  --sequences N              descent: steepest-descent sequences (default 1)\n"
    "  --max-steps N              descent: steps per sequence at most (default 25)\n"
    "common: -h/--help, --version, -v, -q, -o DIR, --force (replace DIR), --progress\n"
    "exit: 0 ok, 1 bad input or every run failed, 2 usage, 3 internal\n"};

enum {
    O_FACTOR = SR_OPT_FIRST_FREE, O_DESIGN, O_FRACTION, O_GENERATORS, O_ALPHA, O_CENTRE, O_RUNS,
    O_LEVELS, O_SEED, O_MODEL, O_MAXRUNS, O_CONTOUR, O_RESPONSE, O_SMOOTH, O_SPIKE, O_VEHICLE,
    O_SET, O_PROFILE, O_TRAIL, O_TRAILSEED, O_TRAILLEN, O_SPEED, O_DISTANCE, O_RATE, O_KP,
    O_EMIT, O_SEQ, O_STEPS, O_PROGRAM, O_CLUSTER, O_UPT
};

static int fail(const sr_error *e)
{
    sr_error_print(e);
    /* A bad factor, bound, design size or input file is bad input (exit 1);
     * only a bug or no memory is internal (exit 3). */
    return (e->status == SR_E_INTERNAL || e->status == SR_E_NOMEM) ? SR_EXIT_INTERNAL
                                                                   : SR_EXIT_INPUT;
}

static bool parse_count(const sr_cli *cli, const char *opt, const char *arg, long min, long *v)
{
    if (!sr_cli_parse_long(cli, opt, arg, v))
        return false;
    if (*v < min) {
        sr_cli_usage_error(cli, "%s must be at least %ld (got %s)", opt, min, arg);
        return false;
    }
    return true;
}

/* Options of one `doe` call (GMT module shape: parse, check, run). */
typedef struct doe_cmd {
    sr_cli cli;
    const char *action;      /* run, collect, descent, design */
    sr_doe_study_opts o;
    const char **sets;
    bool emit, smooth;
    double spike;
    const char *collect_dir;
} doe_cmd;

/* One option of the study (not the common ones). Returns false on a usage
 * error already reported, or sets *rc to an exit code (input error). */
static bool doe_option(doe_cmd *d, int c, int *rc)
{
    sr_cli *cli = &d->cli;
    sr_doe_study_opts *o = &d->o;
    sr_error e;
    sr_error_clear(&e);
    long lv;
    bool ok = true;
    switch (c) {
    case O_FACTOR:
        if (sr_doe_factor_parse(&o->fs, optarg, &e))
            *rc = fail(&e);
        break;
    case O_DESIGN: snprintf(o->design, sizeof o->design, "%s", optarg); break;
    case O_FRACTION: ok = parse_count(cli, "--fraction", optarg, 0, &lv); o->fraction = (int)lv; break;
    case O_GENERATORS: o->generators = optarg; break;
    case O_ALPHA: ok = sr_cli_parse_double(cli, "--alpha", optarg, &o->alpha); break;
    case O_CENTRE: ok = parse_count(cli, "--centre", optarg, 0, &o->centre); break;
    case O_RUNS: ok = parse_count(cli, "--runs", optarg, 2, &lv); o->runs = (size_t)lv; break;
    case O_LEVELS: ok = parse_count(cli, "--levels", optarg, 2, &lv); o->levels = (size_t)lv; break;
    case O_SEED: ok = parse_count(cli, "--seed", optarg, 0, &lv); o->seed = (unsigned long)lv; break;
    case O_MODEL:
        if (sr_doe_model_parse(optarg, &o->model, &e))
            *rc = sr_cli_usage_error(cli, "%s", e.what);
        break;
    case O_MAXRUNS: ok = parse_count(cli, "--max-runs", optarg, 1, &lv); o->max_runs = (size_t)lv; break;
    case O_CONTOUR: o->contour_spec = optarg; break;
    case O_RESPONSE:
        if (sr_doe_response_parse(optarg, &o->response, &e))
            *rc = fail(&e);
        o->response_given = true;
        break;
    case O_SMOOTH: d->smooth = true; break;
    case O_SPIKE: ok = sr_cli_parse_double(cli, "--spike-threshold", optarg, &d->spike); break;
    case O_VEHICLE: o->vehicle_path = optarg; break;
    case O_SET: d->sets[o->nsets++] = optarg; break;
    case O_PROFILE: o->protocol.profile_path = optarg; break;
    case O_TRAIL:
        if (!strcmp(optarg, "lower")) o->protocol.trail_bound = 0;
        else if (!strcmp(optarg, "mean")) o->protocol.trail_bound = 1;
        else if (!strcmp(optarg, "upper")) o->protocol.trail_bound = 2;
        else {
            sr_cli_usage_error(cli, "--trail: lower, mean or upper (got '%s')", optarg);
            ok = false;
        }
        break;
    case O_TRAILSEED: ok = parse_count(cli, "--trail-seed", optarg, 0, &lv); o->protocol.trail_seed = (unsigned long)lv; break;
    case O_TRAILLEN: ok = sr_cli_parse_double(cli, "--trail-length", optarg, &o->protocol.trail_length); break;
    case O_SPEED: ok = sr_cli_parse_double(cli, "--speed", optarg, &o->protocol.speed); break;
    case O_DISTANCE: ok = sr_cli_parse_double(cli, "--distance", optarg, &o->protocol.distance); break;
    case O_RATE: ok = sr_cli_parse_double(cli, "--rate", optarg, &o->protocol.rate); break;
    case O_KP: ok = sr_cli_parse_double(cli, "--kp", optarg, &o->protocol.kp); break;
    case 'j': ok = parse_count(cli, "--jobs", optarg, 1, &lv); o->threads = (int)lv; break;
    case O_EMIT: d->emit = true; break;
    case O_PROGRAM: o->program = optarg; break;
    case O_CLUSTER:
        if (strcmp(optarg, "slurm") && strcmp(optarg, "parallel")) {
            sr_cli_usage_error(cli, "--cluster: slurm or parallel (got '%s')", optarg);
            ok = false;
            break;
        }
        /* The job arrays name snowride-sim bare: the nodes find it on PATH
         * (or SNOWRIDE_PREFIX at submit time), not at this machine's path. */
        o->cluster = optarg;
        o->program = "snowride-sim";
        d->emit = true;
        break;
    case O_UPT: ok = parse_count(cli, "--units-per-task", optarg, 1, &lv); o->units_per_task = (int)lv; break;
    case O_SEQ: ok = parse_count(cli, "--sequences", optarg, 1, &lv); o->sequences = (int)lv; break;
    case O_STEPS: ok = parse_count(cli, "--max-steps", optarg, 1, &lv); o->max_steps = (int)lv; break;
    default: *rc = sr_cli_usage_error(cli, NULL); break;
    }
    return ok;
}

/* argv -> options; usage errors exit 2. -1 to go on. */
static int doe_parse(doe_cmd *d, int argc, char **argv)
{
    memset(d, 0, sizeof *d);
    sr_cli_init(&d->cli, &prog, argc, argv);
    d->action = "run";
    if (argc > 1 && argv[1][0] != '-') {
        d->action = argv[1];
        if (strcmp(d->action, "run") && strcmp(d->action, "collect") && strcmp(d->action, "descent") &&
            strcmp(d->action, "design"))
            return sr_cli_usage_error(&d->cli, "unknown action '%s' (run, collect, descent, design)", d->action);
        argv++;
        argc--;
    }
    sr_doe_study_opts_default(&d->o);
    /* Job lines name this executable, so they run without PATH set up. */
    static char self[4096];
    ssize_t nself = readlink("/proc/self/exe", self, sizeof self - 1);
    if (nself > 0) {
        self[nself] = '\0';
        d->o.program = self;
    }
    if (!(d->sets = calloc((size_t)argc + 1, sizeof *d->sets)))
        return SR_EXIT_INTERNAL;
    d->spike = SR_DOE_SPIKE_THRESHOLD_DEFAULT;
    static struct option opts[] = {
        SR_CLI_COMMON_LONGOPTS,
        {"factor", 1, 0, O_FACTOR}, {"design", 1, 0, O_DESIGN}, {"fraction", 1, 0, O_FRACTION},
        {"generators", 1, 0, O_GENERATORS}, {"alpha", 1, 0, O_ALPHA}, {"centre", 1, 0, O_CENTRE},
        {"runs", 1, 0, O_RUNS}, {"levels", 1, 0, O_LEVELS}, {"seed", 1, 0, O_SEED},
        {"model", 1, 0, O_MODEL}, {"max-runs", 1, 0, O_MAXRUNS}, {"contour", 1, 0, O_CONTOUR},
        {"response", 1, 0, O_RESPONSE}, {"smooth-spikes", 0, 0, O_SMOOTH},
        {"spike-threshold", 1, 0, O_SPIKE}, {"vehicle", 1, 0, O_VEHICLE}, {"set", 1, 0, O_SET},
        {"profile", 1, 0, O_PROFILE}, {"trail", 1, 0, O_TRAIL},
        {"trail-seed", 1, 0, O_TRAILSEED}, {"trail-length", 1, 0, O_TRAILLEN},
        {"speed", 1, 0, O_SPEED}, {"distance", 1, 0, O_DISTANCE}, {"rate", 1, 0, O_RATE},
        {"kp", 1, 0, O_KP}, {"jobs", 1, 0, 'j'}, {"emit-jobs", 0, 0, O_EMIT},
        {"sequences", 1, 0, O_SEQ}, {"max-steps", 1, 0, O_STEPS},
        {"program", 1, 0, O_PROGRAM}, {"cluster", 1, 0, O_CLUSTER},
        {"units-per-task", 1, 0, O_UPT}, {0, 0, 0, 0}};
    int c, rc = -1;
    optind = 1;
    while (rc < 0 && (c = sr_cli_next_option(&d->cli, argc, argv, SR_CLI_COMMON_SHORTOPTS "j:", opts, &rc)) !=
                         SR_CLI_END) {
        if (c == SR_CLI_STOP)
            break;
        if (!doe_option(d, c, &rc) && rc < 0)
            rc = SR_EXIT_USAGE;
    }
    if (rc >= 0)
        return rc;
    sr_cli_finish(&d->cli);
    if (!strcmp(d->action, "collect")) {
        if (optind != argc - 1)
            return sr_cli_usage_error(&d->cli, "collect needs the study folder DIR");
        d->collect_dir = argv[optind];
    } else if (optind != argc) {
        return sr_cli_usage_error(&d->cli, "unexpected argument '%s'", argv[optind]);
    }
    return -1;
}

/* Values consistent; -o where the action writes a folder. */
static int doe_check(doe_cmd *d)
{
    sr_doe_study_opts *o = &d->o;
    o->sets = d->sets;
    o->force = d->cli.force;
    o->outdir = d->cli.output;
    o->quiet = d->cli.quiet;
    o->response.smooth_spikes = d->smooth;
    o->response.spike_threshold = d->spike;
    if (o->protocol.speed <= 0 || o->protocol.distance <= 0 || o->protocol.rate <= 0 ||
        o->protocol.trail_length < 0)
        return sr_cli_usage_error(&d->cli, "--speed, --distance, --rate and --trail-length must be positive");
    if (strcmp(d->action, "collect") && !o->outdir)
        return sr_cli_usage_error(&d->cli, "-o DIR is required");
    return -1;
}

static int doe_run(doe_cmd *d)
{
    sr_error e;
    sr_error_clear(&e);
    sr_status s;
    if (!strcmp(d->action, "collect"))
        s = sr_doe_study_collect(d->collect_dir, &d->o, &e);
    else if (!strcmp(d->action, "descent"))
        s = sr_doe_study_descent(&d->o, &e);
    else if (!strcmp(d->action, "design"))
        s = sr_doe_design_only(&d->o, &e);
    else if (d->emit)
        s = sr_doe_emit_jobs(&d->o, &e);
    else
        s = sr_doe_study_run(&d->o, &e);
    return s ? fail(&e) : SR_EXIT_OK;
}

int sr_sim_cmd_doe(int argc, char **argv)
{
    doe_cmd d;
    int rc = doe_parse(&d, argc, argv);
    if (rc < 0)
        rc = doe_check(&d);
    if (rc < 0)
        rc = doe_run(&d);
    free(d.sets);
    return rc;
}
