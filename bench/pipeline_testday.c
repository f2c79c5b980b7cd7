/* pipeline_testday.c — benchmark of the main job: `snowride-pipeline OUT` on
 * the embedded test day from nothing (the day is generated first), with
 * -j 2 (the machine's cores) and -j 1, each into a fresh folder. Prints the
 * pipeline's own per-stage table, the wall times, the ratio to the 10 s
 * target (issue 13; 30 s in issue 8) and the -j 1 / -j 2 speed-up; then
 * the report's main page: its size against 2 MB and its load time in
 * headless Chromium (the page's own navigation-start-to-load time, median
 * of 3) against 1.5 s.
 *   bench_pipeline_testday [BINDIR]      (default: the build's bin/) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

#include "snowride/fsutil.h"
#include "snowride/proc.h"

#define TARGET_S 10.0       /* issue 13: the main job <= 10 s after build on 2 cores */
#define PAGE_MAX_MB 2.0     /* issue 13: the report's main page */
#define PAGE_LOAD_MS 1500.0 /* ... loaded in headless Chromium */
#define CHROMIUM "/usr/bin/chromium"

/* The report's main page: size and median load time of 3 headless loads. */
static void page_figures(const char *dir)
{
    char page[4200], cmd[9000], dom[4200];
    snprintf(page, sizeof page, "%s/out/report/index.html", dir);
    struct stat sb;
    if (stat(page, &sb) != 0)
        return;
    double mb = (double)sb.st_size / 1e6;
    printf("  main page %.2f MB (target <= %.1f MB: %s, ratio %.2f)\n", mb, PAGE_MAX_MB,
           mb <= PAGE_MAX_MB ? "met" : "NOT met", mb / PAGE_MAX_MB);
    if (access(CHROMIUM, X_OK) != 0) {
        printf("  load time: %s not installed\n", CHROMIUM);
        return;
    }
    double ms[3];
    int k = 0;
    for (int i = 0; i < 3; i++) {
        snprintf(dom, sizeof dom, "%s/dom.html", dir);
        snprintf(cmd, sizeof cmd,
                 "timeout 120 " CHROMIUM " --headless --no-sandbox --disable-gpu --no-first-run "
                 "--user-data-dir='%s/chromium-%d' --dump-dom 'file://%s' > '%s' 2>/dev/null",
                 dir, i, page, dom);
        char *text = NULL;
        size_t n = 0;
        if (system(cmd) == 0 && sr_read_file(dom, &text, &n, NULL) == SR_OK) {
            const char *p = strstr(text, "data-load-ms=\"");
            if (p)
                ms[k++] = strtod(p + strlen("data-load-ms=\""), NULL);
        }
        free(text);
    }
    if (k == 0) {
        printf("  load time: not measured (chromium failed)\n");
        return;
    }
    for (int i = 1; i < k; i++)
        for (int j = i; j > 0 && ms[j] < ms[j - 1]; j--) {
            double t = ms[j];
            ms[j] = ms[j - 1];
            ms[j - 1] = t;
        }
    double med = ms[k / 2];
    printf("  main page load in headless Chromium: median %.0f ms of %d (target <= %.0f ms: %s, "
           "ratio %.2f)\n", med, k, PAGE_LOAD_MS, med <= PAGE_LOAD_MS ? "met" : "NOT met",
           med / PAGE_LOAD_MS);
}

/* Run the pipeline with `jobs` into a fresh folder; print its stage table. */
static double run(const char *bin, int jobs, int *rc)
{
    char dir[] = "/tmp/snowride-bench-pipeline-XXXXXX";
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        *rc = -1;
        return 0;
    }
    char cmd[4096];
    snprintf(cmd, sizeof cmd,
             "%s/snowride-pipeline %s/out -j %d --progress > %s/stdout.txt 2> %s/stderr.txt",
             bin, dir, jobs, dir, dir);
    double t0 = sr_monotonic_s();
    *rc = system(cmd);
    double wall = sr_monotonic_s() - t0;
    /* the stage table: the lines from "stage" on in the pipeline's stderr */
    char path[4200];
    snprintf(path, sizeof path, "%s/stderr.txt", dir);
    char *text = NULL;
    size_t n = 0;
    if (sr_read_file(path, &text, &n, NULL) == SR_OK) {
        const char *day = strstr(text, "[day]");
        if (day) {
            const char *eol = strchr(day, '\n');
            printf("  %.*s\n", (int)(eol ? eol - day : (long)strlen(day)), day);
        }
        const char *tab = strstr(text, "stage ");
        if (tab)
            printf("%s", tab);
        free(text);
    }
    if (jobs == 2)
        page_figures(dir);
    sr_remove_tree(dir);
    return wall;
}

int main(int argc, char **argv)
{
    const char *bin = argc > 1 ? argv[1] : SR_BENCH_BIN_DIR;
    printf("snowride pipeline on the embedded test day (4 segments, 16 recordings, 28 "
           "simulations: 12 Sim_track + 12 Sim_torque + 4 Sim_LP), fixture generation "
           "included\n\n-j 2:\n");
    int rc2, rc1;
    double w2 = run(bin, 2, &rc2);
    printf("-j 1:\n");
    double w1 = run(bin, 1, &rc1);
    printf("\nwall -j 2: %.2f s (exit %d)   target <= %.0f s: %s (ratio %.2f)\n", w2, rc2,
           TARGET_S, w2 <= TARGET_S ? "met" : "NOT met", w2 / TARGET_S);
    printf("wall -j 1: %.2f s (exit %d)   speed-up of 2 jobs: %.2fx\n", w1, rc1, w1 / w2);
    return rc2 == 0 && rc1 == 0 ? 0 : 1;
}
