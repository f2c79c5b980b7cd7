/* modal_output.c — CSV/SVG output of the modal analyses (modal_io.h). */
#include "snowride/modal_io.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

const char *sr_modal_shape_str(sr_shape_kind kind, double shape, int digits, char *buf,
                               size_t size)
{
    switch (kind) {
    case SR_SHAPE_INFINITE:
        snprintf(buf, size, "infinite");
        break;
    case SR_SHAPE_ZERO:
        snprintf(buf, size, "zero");
        break;
    case SR_SHAPE_ANY:
        snprintf(buf, size, "any");
        break;
    case SR_SHAPE_FINITE:
        snprintf(buf, size, "%.*g", digits, shape);
        break;
    }
    return buf;
}

sr_status sr_modal_text_open(sr_modal_text *t, sr_error *err)
{
    t->buf = NULL;
    t->len = 0;
    t->f = open_memstream(&t->buf, &t->len);
    if (!t->f)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "cannot open a memory stream");
    return SR_OK;
}

void sr_modal_text_abort(sr_modal_text *t)
{
    if (t->f)
        fclose(t->f);
    free(t->buf);
    t->f = NULL;
    t->buf = NULL;
}

sr_status sr_modal_text_commit(sr_modal_text *t, const char *dir, const char *name,
                               sr_error *err)
{
    if (fclose(t->f) != 0) {
        t->f = NULL;
        sr_modal_text_abort(t);
        return sr_error_set(err, SR_E_NOMEM, name, -1, -1, "memory stream failed");
    }
    t->f = NULL;
    char path[4096];
    sr_status s;
    if (!sr_path_join(path, sizeof path, dir, name))
        s = sr_error_set(err, SR_E_INVALID, dir, -1, -1, "output path too long");
    else
        s = sr_write_file_atomic(path, t->buf, t->len, false, err);
    free(t->buf);
    t->buf = NULL;
    return s;
}

sr_status sr_modal_plot_commit(sr_plot *p, const char *dir, const char *name, sr_error *err)
{
    char path[4096];
    sr_status s;
    if (!sr_path_join(path, sizeof path, dir, name))
        s = sr_error_set(err, SR_E_INVALID, dir, -1, -1, "output path too long");
    else
        s = sr_plot_write_svg(p, path, false, err);
    sr_plot_free(p);
    return s;
}

sr_plot *sr_modal_shape_plot(const char *title, double a, double b, const sr_pb2_modes *m)
{
    sr_plot *p = sr_plot_new(title, "x ahead of the sprung CM (m); rail at -b, ski pivot at a",
                             "modal vertical displacement (scaled)", 0);
    if (!p)
        return NULL;
    enum { NPTS = 41 };
    double x[NPTS], y[NPTS];
    for (int j = 0; j < 2; j++) {
        const sr_pb2_mode *md = &m->mode[j];
        /* Modal vector (Z, phi) in eq. 4.1 convention. */
        double z, phi;
        switch (md->kind) {
        case SR_SHAPE_INFINITE: z = 1; phi = 0; break;
        case SR_SHAPE_ZERO: z = 0; phi = 1; break;
        case SR_SHAPE_FINITE: z = md->shape; phi = 1; break;
        default: continue;  /* double eigenvalue: no unique shape to draw */
        }
        double ymax = 0;
        for (int k = 0; k < NPTS; k++) {
            x[k] = -b + (a + b) * k / (NPTS - 1);
            y[k] = z + x[k] * phi;
            ymax = fmax(ymax, fabs(y[k]));
        }
        for (int k = 0; k < NPTS; k++)
            y[k] /= ymax;
        char label[96];
        snprintf(label, sizeof label, "mode %d, %.4g Hz (%s)", j + 1, md->freq,
                 md->bounce_dominant ? "bounce" : "pitch");
        sr_plot_line(p, x, y, NPTS, label, j == 0 ? SR_PLOT_SOLID : SR_PLOT_DASHED);
    }
    double zero[2] = {0, 0}, xs[2] = {-b, a};
    sr_plot_line(p, xs, zero, 2, "frame at rest", SR_PLOT_DOTTED);
    return p;
}
