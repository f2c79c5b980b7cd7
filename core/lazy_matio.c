/* lazy_matio.c — the matio table, loaded on first use (lazy_matio.h). */
#define SR_LAZY_MATIO_IMPL
#include "lazy_matio.h"

#include <pthread.h>
#include <string.h>

static sr_matio_api api;
static bool loaded;
static char why[600];

static void load(void)
{
    static const char *const sonames[] = {"libmatio.so.11", "libmatio.so", NULL};
    static const char *const names[] = {SR_MATIO_FUNCS(SR_LAZY_NAME)};
    enum { N = 0 SR_MATIO_FUNCS(SR_LAZY_COUNT) };
    void *slots[N];
    _Static_assert(sizeof slots == sizeof api, "one pointer per slot");
    loaded = sr_lazylib_load(sonames, "libmatio11", names, slots, N, why, sizeof why);
    if (loaded)
        memcpy(&api, slots, sizeof api); /* POSIX: data and function pointers alike (dlsym) */
}

const sr_matio_api *sr_matio(void)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, load);
    return loaded ? &api : NULL;
}

const char *sr_matio_why(void)
{
    return sr_matio() ? "" : why;
}

mat_t *sr_lazy_Mat_CreateVer(const char *path, const char *header, enum mat_ft ver)
{
    const sr_matio_api *m = sr_matio();
    return m ? m->Mat_CreateVer(path, header, ver) : NULL;
}
