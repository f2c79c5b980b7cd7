/* lazylib.c — dlopen on first use (lazylib.h). */
#include "snowride/lazylib.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <string.h>

static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;

/* Open the first soname that loads and bind every name; false with l->why. */
static bool load(sr_lazylib *l)
{
    void *h = NULL;
    const char *last = "no library name given";
    for (size_t i = 0; l->sonames[i] && !h; i++) {
        /* RTLD_LOCAL: the library's symbols stay out of the global scope, so
         * nothing else in the process binds to them by accident. */
        h = dlopen(l->sonames[i], RTLD_NOW | RTLD_LOCAL);
        if (!h)
            last = dlerror();
    }
    if (!h) {
        snprintf(l->why, sizeof l->why, "cannot load %s (%s): apt-get install %s", l->sonames[0], last,
                 l->debian_pkg);
        return false;
    }
    for (size_t i = 0; i < l->n; i++) {
        void *f = dlsym(h, l->names[i]);
        if (!f) {
            snprintf(l->why, sizeof l->why, "%s has no symbol %s (version mismatch?)", l->sonames[0],
                     l->names[i]);
            return false; /* the handle stays open: the process is about to report and stop */
        }
        /* POSIX: a function's address from dlsym converts to its pointer type,
         * and the table is n such pointers in order. */
        memcpy((char *)l->table + i * sizeof f, &f, sizeof f);
    }
    return true;
}

bool sr_lazylib_get(sr_lazylib *l)
{
    int s = atomic_load_explicit(&l->state, memory_order_acquire);
    if (s == 0) {
        pthread_mutex_lock(&lock);
        s = atomic_load_explicit(&l->state, memory_order_relaxed);
        if (s == 0) {
            s = load(l) ? 1 : 2;
            atomic_store_explicit(&l->state, s, memory_order_release);
        }
        pthread_mutex_unlock(&lock);
    }
    return s == 1;
}

const char *sr_lazylib_why(sr_lazylib *l)
{
    return sr_lazylib_get(l) ? "" : l->why;
}
