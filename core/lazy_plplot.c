/* lazy_plplot.c — the plplot table, loaded on first use (lazy_plplot.h). */
#define SR_LAZY_PLPLOT_IMPL
#include "lazy_plplot.h"

#include <pthread.h>
#include <string.h>

static sr_plplot_api api;
static bool loaded;
static char why[600];

static void load(void)
{
    static const char *const sonames[] = {"libplplot.so.17", "libplplot.so", NULL};
    static const char *const names[] = {SR_PLPLOT_FUNCS(SR_LAZY_NAME)};
    enum { N = 0 SR_PLPLOT_FUNCS(SR_LAZY_COUNT) };
    void *slots[N];
    _Static_assert(sizeof slots == sizeof api, "one pointer per slot");
    loaded = sr_lazylib_load(sonames, "libplplot17 plplot-driver-cairo", names, slots, N, why, sizeof why);
    if (loaded)
        memcpy(&api, slots, sizeof api); /* POSIX: data and function pointers alike (dlsym) */
}

const sr_plplot_api *sr_plplot(void)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, load);
    return loaded ? &api : NULL;
}

const char *sr_plplot_why(void)
{
    return sr_plplot() ? "" : why;
}
