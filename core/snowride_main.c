/* snowride — the dispatcher: `snowride <stage> ...` runs `snowride-<stage>`
 * (ARCHITECTURE.md: separate programs over stage libraries, as gmt.c does
 * for GMT's modules). The stage program is looked up next to this
 * executable first, then on PATH. */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "snowride/cli.h"
#include "snowride/status.h"
#include "snowride_tools.h"

static const struct {
    const char *name, *what;
} stages[] = {
    {"ingest", "logger recordings (SoMat SIE, delimited text) -> calibrated, checked run stores"},
    {"reconstruct", "ski IMU -> trail profiles with drift correction; frame sensors -> CM motion"},
    {"spectral", "Welch PSD, roughness envelope and power-law fit, synthesis, peaks, FRF, ISO 2631-1"},
    {"sim", "the 9-DOF snowmobile ride model: static, run, modes, impulse, sine, doe"},
    {"validate", "simulated vs measured metrics, ISO/TS 18571 ratings, the HTML report"},
    {"calibrate", "fit vehicle parameters to a day's field runs: estimates, intervals, vehicle file"},
    {"pipeline", "a whole test day, stage by stage: ingest -> ... -> validate report"},
};
#define NSTAGES (sizeof stages / sizeof stages[0])

static const struct {
    const char *name, *what;
    int (*fn)(int, char **);
} tools[] = {
    {"channels", "list a run store's channels (checks its sample files)", sr_tool_channels},
    {"export", "export a run store to CSV (--csv DIR) or MATLAB (--mat FILE)", sr_tool_export},
    {"profile", "check and describe a trail profile CSV", sr_tool_profile},
};
#define NTOOLS (sizeof tools / sizeof tools[0])

static void usage(FILE *out)
{
    fprintf(out, "snowride — snowmobile test day to answers (version %s)\n\n"
                 "usage: snowride STAGE [options...]    runs snowride-STAGE with the options\n"
                 "       snowride STAGE --help          what a stage does and its options\n\n"
                 "stages:\n",
            SR_VERSION);
    for (size_t i = 0; i < NSTAGES; i++)
        fprintf(out, "  %-12s %s\n", stages[i].name, stages[i].what);
    fprintf(out, "\ntools over the formats:\n");
    for (size_t i = 0; i < NTOOLS; i++)
        fprintf(out, "  %-12s %s\n", tools[i].name, tools[i].what);
    fprintf(out, "\nexample: snowride pipeline --default out/    (the embedded test day)\n");
    sr_cli_print_common_help(out);
    fprintf(out, "Through the dispatcher: the stage's own exit status; 2 for an unknown stage.\n");
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage(stderr);
        return SR_EXIT_USAGE;
    }
    if (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")) {
        usage(stdout);
        return SR_EXIT_OK;
    }
    if (!strcmp(argv[1], "--version") || !strcmp(argv[1], "-V")) {
        printf("snowride %s\n", SR_VERSION);
        return SR_EXIT_OK;
    }
    for (size_t i = 0; i < NTOOLS; i++)
        if (!strcmp(argv[1], tools[i].name))
            return tools[i].fn(argc - 1, argv + 1);
    size_t k = 0;
    while (k < NSTAGES && strcmp(argv[1], stages[k].name) != 0)
        k++;
    if (k == NSTAGES) {
        fprintf(stderr, "snowride: error: unknown stage '%s'\n\n", argv[1]);
        usage(stderr);
        return SR_EXIT_USAGE;
    }
    char prog[64];
    snprintf(prog, sizeof prog, "snowride-%s", stages[k].name);
    argv[1] = prog;

    char self[PATH_MAX];
    ssize_t len = readlink("/proc/self/exe", self, sizeof self - 1);
    if (len > 0) {
        self[len] = '\0';
        char *slash = strrchr(self, '/');
        if (slash) {
            char path[PATH_MAX + 80];
            *slash = '\0';
            snprintf(path, sizeof path, "%s/%s", self, prog);
            if (access(path, X_OK) == 0) {
                execv(path, argv + 1);
                fprintf(stderr, "snowride: error: cannot run %s: %s\n", path, strerror(errno));
                return SR_EXIT_INTERNAL;
            }
        }
    }
    execvp(prog, argv + 1);
    fprintf(stderr, "snowride: error: cannot run %s: %s (is the stage built and on PATH?)\n", prog,
            strerror(errno));
    return SR_EXIT_INTERNAL;
}
