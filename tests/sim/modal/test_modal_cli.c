/* test_modal_cli.c — the modal commands of snowride-sim as a user runs them:
 * Table 4.6/4.8 in the printed summary, uncoupled shapes in words, every bad
 * input (issue 7) a message and exit 1, no partial output folder. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/fsutil.h"
#include "testlib.h"

static char bin[4096];

static int run(const char *args, char **out)
{
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "%s/snowride-sim %s", bin, args);
    return sr_test_run(cmd, out);
}

static void expect(const char *args, int code, const char *needle)
{
    char *out = NULL;
    int rc = run(args, &out);
    SR_CHECK(rc == code, "'%s' exits %d (got %d)", args, code, rc);
    if (needle)
        SR_CHECK(out && strstr(out, needle), "'%s' says '%s'%s%s", args, needle,
                 out ? "; output:\n" : "", out && !strstr(out, needle) ? out : "");
    free(out);
}

/* expect() for the command line `base extra`. */
static void expect_with(const char *base, const char *extra, int code, const char *needle)
{
    char args[1024];
    snprintf(args, sizeof args, "%s %s", base, extra);
    expect(args, code, needle);
}

int main(void)
{
    sr_test_begin("modal_cli");
    const char *b = sr_test_bin_dir();
    if (!b)
        sr_test_skip("SNOWRIDE_BIN_DIR not set (run under ctest)");
    snprintf(bin, sizeof bin, "%s", b);
    const char *tmp = sr_test_tmpdir();
    char args[4096];

    /* Table 4.6 in the summary (rad/s, Hz, m/rad as printed by the seed, to
     * four decimals here) and Table 4.8's words for uncoupled shapes. */
    expect("modes --linear", 0, "8.7819");
    expect("modes --linear", 0, "12.4742");
    expect("modes --linear", 0, "-2.7385");
    expect("modes --linear", 0, "0.12919");
    char *out = NULL;
    SR_CHECK(run("modes --linear --all", &out) == 0, "modes --linear --all");
    SR_CHECK(out && strstr(out, "infinite") && strstr(out, "zero") && strstr(out, "any"),
             "uncoupled and degenerate shapes in words");
    SR_CHECK(out && !strstr(out, "e+"), "no huge numbers printed for uncoupled shapes");
    free(out);
    snprintf(args, sizeof args, "modes --linear --all -o %s/modes", tmp);
    expect(args, 0, NULL);
    char path[4200];
    snprintf(path, sizeof path, "%s/modes/modes.csv", tmp);
    SR_CHECK(sr_path_exists(path), "modes.csv written");
    snprintf(path, sizeof path, "%s/modes/modes.svg", tmp);
    SR_CHECK(sr_path_exists(path), "modes.svg written");
    /* Never overwrite without --force. */
    expect(args, 1, "exists");

    /* Bad inputs: message and exit 1. */
    expect("modes --linear --set kf=0 --set kr=0", 1, "no static equilibrium");
    expect("modes --linear --config nosuch", 1, "unknown 2-DOF configuration");
    expect("modes --linear --set q=1", 1, "unknown key");
    const char *sine = "sine --linear --set cf=700 --set cr=900";
    expect_with(sine, "--freqs ''", 1, "empty");
    expect_with(sine, "--freqs 1,300", 1, "above half the output rate");
    expect_with(sine, "--freqs 1,2 --rate 3", 1, "above half the output rate");
    expect_with(sine, "--amplitudes 0", 1, "must be > 0");
    expect_with(sine, "--amplitudes -0.5", 1, "must be > 0");
    expect_with(sine, "--amplitudes ''", 1, "empty");
    expect_with(sine, "--freqs 1,x", 2, "not a number"); /* malformed option value: usage error */
    expect("sine --linear --freqs 1", 1, "no steady state");
    expect("sine --linear --set kf=0 --set kr=0 --set cf=1 --freqs 1", 1, "no static equilibrium");
    expect("impulse --linear --amplitudes 0", 1, "must be > 0");
    expect("impulse --linear --amplitudes ''", 1, "empty");
    expect("impulse --linear --band 1,900", 1, "rate/2");
    expect("impulse --linear --set kf=-5", 1, "no static equilibrium");
    /* The full model: no static equilibrium on snow that cannot carry it. */
    expect("modes --set contact.rail.sinkage=0.2 --set contact.rail.ref_load=1 "
           "--set contact.ski.sinkage=0.2 --set contact.ski.ref_load=1", 1,
           "no static equilibrium");
    expect("sine --freqs 1 --set contact.rail.sinkage=0.2 --set contact.rail.ref_load=1 "
           "--set contact.ski.sinkage=0.2 --set contact.ski.ref_load=1", 1,
           "no static equilibrium");
    expect("impulse --set nosuch.param=1", 1, "unknown parameter");
    /* A failing run leaves no output folder behind. */
    snprintf(args, sizeof args, "%s --freqs 1,300 -o %s/nope", sine, tmp);
    expect(args, 1, NULL);
    snprintf(path, sizeof path, "%s/nope", tmp);
    SR_CHECK(!sr_path_exists(path), "no partial output after a bad input");
    /* Usage errors: exit 2. */
    expect("modes --linear --driver sideways", 2, NULL);
    expect("sine --linear --nosuch", 2, NULL);

    /* The sine sweep writes its table and figure. */
    snprintf(args, sizeof args, "%s --count 8 -o %s/sine", sine, tmp);
    expect(args, 0, "H_Zc    peaks");
    snprintf(path, sizeof path, "%s/sine/sine.csv", tmp);
    SR_CHECK(sr_path_exists(path), "sine.csv written");
    snprintf(path, sizeof path, "%s/sine/sine.svg", tmp);
    SR_CHECK(sr_path_exists(path), "sine.svg written");
    snprintf(args, sizeof args, "impulse --linear --amplitudes 1,10 -o %s/imp", tmp);
    expect(args, 0, "deviation");
    snprintf(path, sizeof path, "%s/imp/frf_10mm.csv", tmp);
    SR_CHECK(sr_path_exists(path), "frf_10mm.csv written");
    snprintf(path, sizeof path, "%s/imp/amplitudes.svg", tmp);
    SR_CHECK(sr_path_exists(path), "amplitudes.svg written");
    return sr_test_end();
}
