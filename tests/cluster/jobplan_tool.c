/* jobplan_tool — drives core/jobarray.c from the cluster tests:
 *   jobplan_tool slurm DIR MAXARRAY [K] < SPEC write a Slurm folder (K units per task)
 *   jobplan_tool parallel DIR < SPEC           write GNU parallel level files
 *   jobplan_tool collect DIR                   report; exit 1 unless all ok
 * SPEC: one unit per line, "LEVEL<TAB>ID<TAB>KIND<TAB>COMMAND". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/jobarray.h"

static int read_spec(sr_jobplan *p)
{
    char line[8192];
    sr_error err;
    while (fgets(line, sizeof line, stdin)) {
        line[strcspn(line, "\n")] = '\0';
        char *lev = strtok(line, "\t"), *id = strtok(NULL, "\t"), *kind = strtok(NULL, "\t"),
             *cmd = strtok(NULL, "");
        if (!lev || !id || !kind || !cmd) {
            fprintf(stderr, "jobplan_tool: bad spec line\n");
            return 1;
        }
        if (sr_jobplan_add(p, atoi(lev), id, kind, cmd, &err)) {
            sr_error_print(&err);
            return 1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    sr_error err;
    if (argc == 3 && !strcmp(argv[1], "collect")) {
        sr_jobplan_tally t;
        if (sr_jobplan_collect(argv[2], stdout, &t, &err)) {
            sr_error_print(&err);
            return 1;
        }
        printf("ok %zu failed %zu missing %zu\n", t.ok, t.failed, t.missing);
        return t.failed || t.missing ? 1 : 0;
    }
    if (argc < 3)
        return 2;
    sr_jobplan *p = sr_jobplan_new();
    if (!p || read_spec(p))
        return 1;
    sr_status s;
    if (!strcmp(argv[1], "slurm") && (argc == 4 || argc == 5)) {
        sr_jobplan_opts o;
        sr_jobplan_opts_default(&o);
        o.name = "snowride-test";
        o.max_array = atoi(argv[3]);
        o.units_per_task = argc == 5 ? atoi(argv[4]) : 0;
        static const sr_job_kind kinds[] = {{"light", 1, 100, 2, 0}, {"heavy", 2, 500, 5, 0}};
        o.kinds = kinds;
        o.nkinds = 2;
        s = sr_jobplan_write_slurm(p, argv[2], &o, false, &err);
    } else if (!strcmp(argv[1], "parallel")) {
        s = sr_jobplan_write_parallel(p, argv[2], false, &err);
    } else {
        sr_jobplan_free(p);
        return 2;
    }
    sr_jobplan_free(p);
    if (s) {
        sr_error_print(&err);
        return 1;
    }
    return 0;
}
