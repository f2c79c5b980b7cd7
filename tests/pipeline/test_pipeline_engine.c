/* test_pipeline_engine.c — the pipeline's scheduler (pipeline_run.c) on
 * small shell units: independent units run, a failing unit is reported and
 * holds back only what needs it, a "soft" unit (the report) runs anyway,
 * outputs newer than their inputs are skipped on the next run, and a touched
 * input makes its unit run again. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "snowride/fsutil.h"
#include "snowride/pipeline.h"
#include "testlib.h"

static void unit(sr_pipeline *p, const char *name, const char *script, const char *output,
                 const char *input, int dep1, int dep2, bool soft)
{
    sr_unit *u = &p->units[p->nunits++];
    memset(u, 0, sizeof *u);
    snprintf(u->name, sizeof u->name, "%s", name);
    snprintf(u->stage, sizeof u->stage, "test");
    u->argv[0] = strdup("/bin/sh");
    u->argv[1] = strdup("-c");
    u->argv[2] = strdup(script);
    u->argc = 3;
    snprintf(u->output, sizeof u->output, "%.900s/%.60s", p->out, output);
    snprintf(u->log, sizeof u->log, "%.900s/%.60s.log", p->out, name);
    if (input) {
        char buf[SR_PIPE_PATH];
        snprintf(buf, sizeof buf, "%.900s/%.60s", p->out, input);
        u->inputs[u->ninputs++] = strdup(buf);
    }
    if (dep1 >= 0)
        u->deps[u->ndeps++] = dep1;
    if (dep2 >= 0)
        u->deps[u->ndeps++] = dep2;
    u->soft = soft;
}

static sr_pipeline *plan(const char *dir)
{
    sr_pipeline *p = calloc(1, sizeof *p);
    p->units = calloc(8, sizeof *p->units);
    snprintf(p->out, sizeof p->out, "%s", dir);
    char s[4][512];
    snprintf(s[0], sizeof s[0], "sleep 0.1; echo a > %s/a", dir);
    snprintf(s[1], sizeof s[1], "echo broken >&2; exit 3");
    snprintf(s[2], sizeof s[2], "echo never > %s/c", dir);
    snprintf(s[3], sizeof s[3], "cat %s/a > %s/d", dir, dir);
    unit(p, "a", s[0], "a", NULL, -1, -1, false);
    unit(p, "b-fails", s[1], "b", NULL, -1, -1, false);
    unit(p, "c-needs-b", s[2], "c", "b", 1, -1, false);
    unit(p, "d-needs-a", s[3], "d", "a", 0, -1, false);
    char r[512];
    snprintf(r, sizeof r, "ls %s > %s/report", dir, dir);
    unit(p, "report", r, "report", "d", 2, 3, true);
    return p;
}

int main(void)
{
    sr_test_begin("pipeline_engine");
    const char *dir = sr_test_tmpdir();
    sr_pipeline *p = plan(dir);
    int failed = sr_pipeline_run(p, 2, true);
    SR_CHECK(failed == 1, "one failed unit (%d)", failed);
    SR_CHECK(p->units[0].state == SR_UNIT_DONE && p->units[3].state == SR_UNIT_DONE,
             "independent units ran");
    SR_CHECK(p->units[1].state == SR_UNIT_FAILED && p->units[1].status == 3,
             "the failing unit is reported with its exit status (%d)", p->units[1].status);
    SR_CHECK(p->units[2].state == SR_UNIT_BLOCKED, "its dependant is held back");
    SR_CHECK(p->units[4].state == SR_UNIT_DONE, "the soft report unit runs anyway");
    char path[1200];
    snprintf(path, sizeof path, "%s/c", dir);
    SR_CHECK(!sr_path_exists(path), "the held-back unit wrote nothing");
    char *log = NULL;
    size_t n = 0;
    snprintf(path, sizeof path, "%s/b-fails.log", dir);
    SR_CHECK(sr_read_file(path, &log, &n, NULL) == SR_OK && strstr(log, "broken"),
             "the failing unit's stderr is in its log");
    free(log);
    sr_pipeline_free(p);

    /* second run: a, d and the report are up to date; b fails again */
    p = plan(dir);
    failed = sr_pipeline_run(p, 2, false);
    SR_CHECK(p->units[0].state == SR_UNIT_UPTODATE && p->units[3].state == SR_UNIT_UPTODATE,
             "outputs newer than their inputs are skipped");
    SR_CHECK(failed == 1 && p->units[1].state == SR_UNIT_FAILED, "the failure is reported again");
    sr_pipeline_free(p);

    /* an input newer than the output: its unit runs again */
    sleep(1);
    snprintf(path, sizeof path, "%s/a", dir);
    FILE *f = fopen(path, "a");
    fputs("b\n", f);
    fclose(f);
    p = plan(dir);
    sr_pipeline_run(p, 1, false);
    SR_CHECK(p->units[3].state == SR_UNIT_DONE, "a touched input re-runs its unit (state %d)",
             p->units[3].state);
    sr_pipeline_free(p);

    /* --force (issue 13): every unit runs, up to date or not */
    p = plan(dir);
    p->force = true;
    sr_pipeline_run(p, 2, false);
    SR_CHECK(p->units[0].state == SR_UNIT_DONE && p->units[3].state == SR_UNIT_DONE &&
                 p->units[4].state == SR_UNIT_DONE,
             "with force the up-to-date units run again (states %d %d %d)", p->units[0].state,
             p->units[3].state, p->units[4].state);
    sr_pipeline_free(p);
    return sr_test_end();
}
