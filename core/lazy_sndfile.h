/* lazy_sndfile.h — libsndfile (the run store's sample files), loaded on first use (core/lazylib.h).
 * Private to core. Include after <sndfile.h>; the names below then call through
 * the table. Defined in lazy_libs.c. */
#ifndef SNOWRIDE_LAZY_SNDFILE_H
#define SNOWRIDE_LAZY_SNDFILE_H

#include <sndfile.h>
#include "snowride/lazylib.h"

#define SR_SNDFILE_FUNCS(X) X(sf_open) X(sf_close) X(sf_command) X(sf_readf_double) X(sf_writef_double) X(sf_seek) X(sf_strerror)

typedef struct sr_sndfile_api {
    SR_SNDFILE_FUNCS(SR_LAZY_SLOT)
} sr_sndfile_api;

/* The table, loaded once (thread-safe); NULL when the library cannot be
 * loaded, and then sr_sndfile_why() says why and which package provides it. */
const sr_sndfile_api *sr_sndfile(void);
const char *sr_sndfile_why(void);

/* sf_open and sf_strerror load the library: sf_open returns NULL and
 * sf_strerror(NULL) the reason when it cannot be loaded. The other functions
 * take the SNDFILE * that a successful sf_open returned. */
SNDFILE *sr_lazy_sf_open(const char *path, int mode, SF_INFO *info);
const char *sr_lazy_sf_strerror(SNDFILE *file);

#ifndef SR_LAZY_SNDFILE_IMPL
#define sf_open sr_lazy_sf_open
#define sf_close (sr_sndfile()->sf_close)
#define sf_command (sr_sndfile()->sf_command)
#define sf_readf_double (sr_sndfile()->sf_readf_double)
#define sf_writef_double (sr_sndfile()->sf_writef_double)
#define sf_seek (sr_sndfile()->sf_seek)
#define sf_strerror sr_lazy_sf_strerror
#endif

#endif
