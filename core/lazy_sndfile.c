/* lazy_sndfile.c — the sndfile table, loaded on first use (lazy_sndfile.h). */
#define SR_LAZY_SNDFILE_IMPL
#include "lazy_sndfile.h"

#include <pthread.h>
#include <string.h>

static sr_sndfile_api api;
static bool loaded;
static char why[600];

static void load(void)
{
    static const char *const sonames[] = {"libsndfile.so.1", "libsndfile.so", NULL};
    static const char *const names[] = {SR_SNDFILE_FUNCS(SR_LAZY_NAME)};
    enum { N = 0 SR_SNDFILE_FUNCS(SR_LAZY_COUNT) };
    void *slots[N];
    _Static_assert(sizeof slots == sizeof api, "one pointer per slot");
    loaded = sr_lazylib_load(sonames, "libsndfile1", names, slots, N, why, sizeof why);
    if (loaded)
        memcpy(&api, slots, sizeof api); /* POSIX: data and function pointers alike (dlsym) */
}

const sr_sndfile_api *sr_sndfile(void)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, load);
    return loaded ? &api : NULL;
}

const char *sr_sndfile_why(void)
{
    return sr_sndfile() ? "" : why;
}

SNDFILE *sr_lazy_sf_open(const char *path, int mode, SF_INFO *info)
{
    const sr_sndfile_api *sf = sr_sndfile();
    return sf ? sf->sf_open(path, mode, info) : NULL;
}

const char *sr_lazy_sf_strerror(SNDFILE *file)
{
    const sr_sndfile_api *sf = sr_sndfile();
    return sf ? sf->sf_strerror(file) : why;
}
