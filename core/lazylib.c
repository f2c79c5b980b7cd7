/* lazylib.c — dlopen on first use (lazylib.h). */
#include "snowride/lazylib.h"

#include <dlfcn.h>
#include <stdio.h>

bool sr_lazylib_load(const char *const *sonames, const char *debian_pkg, const char *const *names,
                     void **slots, size_t n, char *why, size_t why_size)
{
    void *h = NULL;
    const char *last = "no library name given";
    for (size_t i = 0; sonames[i] && !h; i++) {
        /* RTLD_LOCAL: the library's symbols stay out of the global scope, so
         * nothing else in the process binds to them by accident. */
        h = dlopen(sonames[i], RTLD_NOW | RTLD_LOCAL);
        if (!h)
            last = dlerror();
    }
    if (!h) {
        snprintf(why, why_size, "cannot load %s (%s): apt-get install %s", sonames[0], last,
                 debian_pkg);
        return false;
    }
    for (size_t i = 0; i < n; i++) {
        slots[i] = dlsym(h, names[i]);
        if (!slots[i]) {
            snprintf(why, why_size, "%s has no symbol %s (version mismatch?)", sonames[0], names[i]);
            return false; /* the handle stays open: the process is about to report and stop */
        }
    }
    return true;
}
