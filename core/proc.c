/* proc.c — clocks, the load average and shell quoting (proc.h). */
#include "snowride/proc.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

double sr_monotonic_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double sr_cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double sr_load_average(void)
{
    double l[1];
    return getloadavg(l, 1) == 1 ? l[0] : NAN;
}

void sr_shell_quote(FILE *f, const char *s)
{
    if (*s && !strpbrk(s, " \t\n'\"\\$`*?[]{}()<>|&;#~!=%^,")) {
        fputs(s, f);
        return;
    }
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'')
            fputs("'\\''", f);
        else
            fputc(*s, f);
    }
    fputc('\'', f);
}
