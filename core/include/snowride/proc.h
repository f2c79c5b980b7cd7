/* proc.h — small helpers for running and timing processes: the monotonic
 * clock every stage times its work with, and POSIX shell quoting for the
 * command lines the pipeline, the DOE and the job arrays write. */
#ifndef SNOWRIDE_PROC_H
#define SNOWRIDE_PROC_H

#include <stdio.h>

/* Seconds on CLOCK_MONOTONIC (wall time that never jumps). */
double sr_monotonic_s(void);

/* s as one shell word: as it is when it holds nothing the shell would
 * interpret, else in single quotes (a ' written as '\''). */
void sr_shell_quote(FILE *f, const char *s);

#endif
