/* datapath.c — the install prefix from the program's own location
 * (datapath.h). */
#include "snowride/datapath.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Strip the last path component ("/a/b/c" -> "/a/b"); "" when none is left. */
static void strip_last(char *p)
{
    char *slash = strrchr(p, '/');
    if (slash && slash != p)
        *slash = '\0';
    else if (slash)
        slash[1] = '\0';
    else
        p[0] = '\0';
}

sr_status sr_prefix_dir(char *buf, size_t size, sr_error *err)
{
    const char *env = getenv("SNOWRIDE_PREFIX");
    if (env && *env) {
        /* canonical, as /proc/self/exe is: one install, one spelling of its
         * paths (they appear in outputs, e.g. the vehicle file's path) */
        char real[PATH_MAX];
        const char *p = realpath(env, real) ? real : env;
        if (strlen(p) >= size)
            return sr_error_set(err, SR_E_RANGE, env, -1, -1, "SNOWRIDE_PREFIX is too long");
        memcpy(buf, p, strlen(p) + 1);
        return SR_OK;
    }
    ssize_t n = readlink("/proc/self/exe", buf, size - 1);
    if (n < 0)
        return sr_error_set(err, SR_E_IO, "/proc/self/exe", -1, -1,
                            "cannot find the program's own location: %s", strerror(errno));
    if ((size_t)n >= size - 1)
        return sr_error_set(err, SR_E_RANGE, "/proc/self/exe", -1, -1, "program path too long");
    buf[n] = '\0';
    strip_last(buf); /* P/bin/prog -> P/bin */
    strip_last(buf); /* P/bin -> P */
    return SR_OK;
}

static sr_status under_prefix(const char *mid, const char *rel, char *buf, size_t size,
                              sr_error *err)
{
    char prefix[4096];
    sr_status s = sr_prefix_dir(prefix, sizeof prefix, err);
    if (s)
        return s;
    int n = snprintf(buf, size, "%s/%s/%s", prefix, mid, rel);
    if (n < 0 || (size_t)n >= size)
        return sr_error_set(err, SR_E_RANGE, prefix, -1, -1, "path of '%s' too long", rel);
    return SR_OK;
}

sr_status sr_data_path(const char *rel, char *buf, size_t size, sr_error *err)
{
    return under_prefix("share/snowride", rel, buf, size, err);
}

sr_status sr_module_path(const char *name, char *buf, size_t size, sr_error *err)
{
    return under_prefix("lib/snowride", name, buf, size, err);
}
