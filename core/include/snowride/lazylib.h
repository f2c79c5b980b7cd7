/* lazylib.h — shared libraries loaded on first use, not at program start.
 *
 * Issue 12: a program maps only what it uses. Figure drawing (PLplot and its
 * ~20 dependencies), MATLAB export (matio, HDF5) and the run store's sample
 * files (libsndfile and its 7 codec libraries) cost 2-10 ms of dynamic
 * linking at every start, although most invocations (`--version`, `static`,
 * `modes`, one DOE point) never touch them. Each such library is opened with
 * dlopen the first time a function of it is needed, and its functions are
 * called through a table of pointers filled once (pthread_once).
 *
 * The tables are declared from the library's own header with __typeof__, so
 * the prototypes are the library's, not copies. A header per library
 * (lazy_sndfile.h, lazy_matio.h, lazy_plplot.h, private to core) then maps
 * each name onto its table slot, so code calls sf_open(...) as usual. */
#ifndef SNOWRIDE_LAZYLIB_H
#define SNOWRIDE_LAZYLIB_H

#include <stdbool.h>
#include <stddef.h>

/* Open the first of the NULL-terminated sonames that loads and bind each of
 * the n names into slots[i]. On failure returns false and writes into why a
 * sentence naming the library and the Debian package that provides it. */
bool sr_lazylib_load(const char *const *sonames, const char *debian_pkg, const char *const *names,
                     void **slots, size_t n, char *why, size_t why_size);


/* Helpers for the per-library tables: SR_LAZY_SLOT(f) declares the slot of
 * f with the library's own prototype; SR_LAZY_NAME(f) is the symbol name
 * after the library header's own macros (PLplot's plcol0 is c_plcol0). */
#define SR_LAZY_SLOT(f) __typeof__(&f) f;
#define SR_LAZY_STR2(f) #f
#define SR_LAZY_STR(f) SR_LAZY_STR2(f)
#define SR_LAZY_NAME(f) SR_LAZY_STR(f),
#define SR_LAZY_COUNT(f) +1
#endif
