/* fsutil.h — atomic outputs and small file-system helpers.
 *
 * ARCHITECTURE.md: outputs are written to a temporary name and renamed into
 * place (after fsync when SNOWRIDE_FSYNC=1: fsutil.c); an existing output is never overwritten without
 * --force; inputs are never modified. */
#ifndef SNOWRIDE_FSUTIL_H
#define SNOWRIDE_FSUTIL_H

#include <stdbool.h>
#include <stdio.h>
#include "status.h"

/* ---- one output file ---- */
typedef struct sr_afile sr_afile;

/* Open "<dir>/.<name>.tmp.<pid>" for writing; fails with SR_E_EXISTS when
 * path exists and !force. */
sr_status sr_afile_open(const char *path, bool force, sr_afile **out, sr_error *err);
FILE *sr_afile_stream(sr_afile *f);
const char *sr_afile_tmp_path(const sr_afile *f);
/* Flush, (fsync,) rename over path, (fsync the directory); frees f. On failure
 * the temporary is removed and path is untouched. */
sr_status sr_afile_commit(sr_afile *f, sr_error *err);
/* Remove the temporary; frees f. Safe with NULL. */
void sr_afile_abort(sr_afile *f);

/* Write a whole buffer atomically. */
sr_status sr_write_file_atomic(const char *path, const void *data, size_t size,
                               bool force, sr_error *err);

/* ---- one output folder (a run store, a report) ---- */
typedef struct sr_adir sr_adir;

/* Create the hidden sibling "<parent>/.<name>.tmp.<pid>" to fill. */
sr_status sr_adir_begin(const char *path, bool force, sr_adir **out, sr_error *err);
const char *sr_adir_path(const sr_adir *d);
/* (fsync every file inside,) then move into place. With force an existing
 * folder is moved aside first and removed only after the new one is in
 * place, so a failure never leaves a damaged earlier output. Frees d. */
sr_status sr_adir_commit(sr_adir *d, sr_error *err);
/* Remove the temporary folder and everything in it; frees d. NULL-safe. */
void sr_adir_abort(sr_adir *d);

/* ---- helpers ---- */
bool sr_path_exists(const char *path);
bool sr_path_is_dir(const char *path);
/* mkdir -p */
sr_status sr_mkdirs(const char *path, sr_error *err);
/* rm -r (used on our own temporaries only). */
sr_status sr_remove_tree(const char *path);
/* Join with one '/', into buf; returns buf, or NULL when it does not fit. */
char *sr_path_join(char *buf, size_t size, const char *a, const char *b);
/* Read a whole file (NUL-terminated, size excludes the NUL). Directories and
 * unreadable files are errors naming the path. */
sr_status sr_read_file(const char *path, char **data, size_t *size, sr_error *err);

/* Test hook for failure injection: after n more successful write steps
 * (file commits and sample-file writes), the next one fails with SR_E_IO.
 * n < 0 disables (default). Used by tests/core to prove atomicity. */
void sr_fs_fail_after(int n);
/* Internal: returns true (and counts) when the injected failure fires. */
bool sr_fs_injected_failure(void);

#endif
