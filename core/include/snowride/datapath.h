/* datapath.h — where a program finds its data files and optional modules.
 *
 * The programs are relocatable (issue 12): an install is a prefix P with
 * P/bin/ (the programs), P/lib/snowride/ (modules loaded on demand: figure
 * drawing, MATLAB export) and P/share/snowride/ (data: vehicles). Each
 * program finds P as the parent of the folder holding its own executable
 * (/proc/self/exe), so the build tree (build/bin, build/tests, build/bench,
 * build/fuzz beside build/lib and build/share) and any install prefix work
 * alike, and nothing points back at the source tree.
 * SNOWRIDE_PREFIX in the environment overrides the prefix. */
#ifndef SNOWRIDE_DATAPATH_H
#define SNOWRIDE_DATAPATH_H

#include <stddef.h>
#include "snowride/status.h"

/* The install prefix of the running program (see above) into buf. */
sr_status sr_prefix_dir(char *buf, size_t size, sr_error *err);

/* P/share/snowride/<rel> into buf; the file need not exist. */
sr_status sr_data_path(const char *rel, char *buf, size_t size, sr_error *err);

/* P/lib/snowride/<name> into buf; the file need not exist. */
sr_status sr_module_path(const char *name, char *buf, size_t size, sr_error *err);

#endif
