/* modal_io.h — output of the modal analyses: CSV tables and SVG figures in an
 * output folder written atomically (sr_adir: all files or none), and the
 * wording of mode shapes that are not numbers. */
#ifndef SNOWRIDE_MODAL_IO_H
#define SNOWRIDE_MODAL_IO_H

#include <stdbool.h>
#include <stdio.h>
#include "snowride/fsutil.h"
#include "snowride/modal.h"
#include "snowride/plot.h"

/* "infinite" (pure bounce), "zero" (pure pitch), "any" (double eigenvalue)
 * or the number with `digits` significant digits. */
const char *sr_modal_shape_str(sr_shape_kind kind, double shape, int digits, char *buf,
                               size_t size);

/* A text file being built in memory (open_memstream), then written into the
 * output folder under `name`. */
typedef struct sr_modal_text {
    FILE *f;
    char *buf;
    size_t len;
} sr_modal_text;
sr_status sr_modal_text_open(sr_modal_text *t, sr_error *err);
/* Writes <dir>/<name> (dir from sr_adir_path) and frees the buffer. */
sr_status sr_modal_text_commit(sr_modal_text *t, const char *dir, const char *name,
                               sr_error *err);
void sr_modal_text_abort(sr_modal_text *t);

/* Render p into <dir>/<name> and free p. */
sr_status sr_modal_plot_commit(sr_plot *p, const char *dir, const char *name, sr_error *err);

/* The mode-shape figure: the frame line from the rail (x = -b) to the ski
 * pivot (x = a) displaced by each mode, Z + x phi (eq. 4.1 sign), scaled to
 * unit maximum. */
sr_plot *sr_modal_shape_plot(const char *title, double a, double b, const sr_pb2_modes *m);

#endif
