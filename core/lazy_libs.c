/* lazy_libs.c — the libraries core opens on first use (lazylib.h): libsndfile
 * (run store sample files), matio (MATLAB export), PLplot (figures). */
#define SR_LAZY_SNDFILE_IMPL
#define SR_LAZY_MATIO_IMPL
#define SR_LAZY_PLPLOT_IMPL
#include "lazy_matio.h"
#include "lazy_plplot.h"
#include "lazy_sndfile.h"

SR_LAZYLIB_DEFINE(sndfile, SNDFILE, "libsndfile1", "libsndfile.so.1", "libsndfile.so")
SR_LAZYLIB_DEFINE(matio, MATIO, "libmatio11", "libmatio.so.11", "libmatio.so")
SR_LAZYLIB_DEFINE(plplot, PLPLOT, "libplplot17 plplot-driver-cairo", "libplplot.so.17", "libplplot.so")

/* The entry points that load (lazy_sndfile.h, lazy_matio.h). */
SNDFILE *sr_lazy_sf_open(const char *path, int mode, SF_INFO *info)
{
    return sr_sndfile() ? sndfile_table.sf_open(path, mode, info) : NULL;
}

const char *sr_lazy_sf_strerror(SNDFILE *file)
{
    return sr_sndfile() ? sndfile_table.sf_strerror(file) : sr_sndfile_why();
}

mat_t *sr_lazy_Mat_CreateVer(const char *path, const char *header, enum mat_ft ver)
{
    return sr_matio() ? matio_table.Mat_CreateVer(path, header, ver) : NULL;
}
