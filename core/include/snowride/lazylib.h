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
 * each name onto its table slot, so code calls sf_open(...) as usual. cJSON,
 * used everywhere, gets forwarding functions instead (lazy_cjson.c). */
#ifndef SNOWRIDE_LAZYLIB_H
#define SNOWRIDE_LAZYLIB_H

#include <stdbool.h>
#include <stddef.h>

/* One library loaded on demand: what to open and bind, and the outcome.
 * Define one per library with SR_LAZYLIB_DEFINE (lazy_libs.c). */
typedef struct sr_lazylib {
    const char *const *sonames; /* tried in order, NULL-terminated */
    const char *debian_pkg;     /* named in the message when none loads */
    const char *const *names;   /* the symbols, n of them */
    size_t n;
    void *table;                /* n function pointers, filled in order */
    _Atomic int state;          /* 0 not tried, 1 loaded, 2 failed */
    char why[600];              /* the failure, when state is 2 */
} sr_lazylib;

/* Load l once (thread-safe; later calls cost one atomic load): true when
 * its table is filled. */
bool sr_lazylib_get(sr_lazylib *l);
/* "" when loaded, else the sentence naming the library and the package. */
const char *sr_lazylib_why(sr_lazylib *l);

/* Helpers for the per-library tables: SR_LAZY_SLOT(f) declares the slot of
 * f with the library's own prototype; SR_LAZY_NAME(f) is the symbol name
 * after the library header's own macros (PLplot's plcol0 is c_plcol0). */
#define SR_LAZY_SLOT(f) __typeof__(&f) f;
#define SR_LAZY_STR2(f) #f
#define SR_LAZY_STR(f) SR_LAZY_STR2(f)
#define SR_LAZY_NAME(f) SR_LAZY_STR(f),
#define SR_LAZY_COUNT(f) +1

/* Defines sr_<lib>() and sr_<lib>_why() over the table type sr_<lib>_api
 * and the list SR_<LIB>_FUNCS; the sonames follow, NULL-terminated. */
#define SR_LAZYLIB_DEFINE(lib, LIB, pkg, ...)                                          \
    static sr_##lib##_api lib##_table;                                               \
    static const char *const lib##_sonames[] = {__VA_ARGS__, NULL};                  \
    static const char *const lib##_names[] = {SR_##LIB##_FUNCS(SR_LAZY_NAME)};       \
    static sr_lazylib lib##_lib = {.sonames = lib##_sonames, .debian_pkg = pkg,      \
        .names = lib##_names, .n = 0 SR_##LIB##_FUNCS(SR_LAZY_COUNT), .table = &lib##_table}; \
    const sr_##lib##_api *sr_##lib(void)                                             \
    {                                                                                \
        return sr_lazylib_get(&lib##_lib) ? &lib##_table : NULL;                     \
    }                                                                                \
    const char *sr_##lib##_why(void) { return sr_lazylib_why(&lib##_lib); }
#endif
