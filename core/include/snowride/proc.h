/* proc.h — small helpers for running and timing processes: the clocks
 * every stage and benchmark times its work with, the load average, and POSIX shell quoting for the
 * command lines the pipeline, the DOE and the job arrays write. */
#ifndef SNOWRIDE_PROC_H
#define SNOWRIDE_PROC_H

#include <stdio.h>

/* Seconds on CLOCK_MONOTONIC (wall time that never jumps). */
double sr_monotonic_s(void);

/* CPU seconds used by this process (all its threads). */
double sr_cpu_s(void);

/* The 1-minute load average, NAN where the system does not tell: wall
 * times measured on a shared machine depend on it, so benchmarks print it. */
double sr_load_average(void);

/* s as one shell word: as it is when it holds nothing the shell would
 * interpret, else in single quotes (a ' written as '\''). */
void sr_shell_quote(FILE *f, const char *s);

#endif
