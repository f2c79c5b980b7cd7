/* status.c — the message table and the error record (CONVENTIONS.md item 4). */
#include "snowride/status.h"

#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <string.h>

#include "snowride/log.h"

static const char *const messages[SR_STATUS_COUNT] = {
    [SR_OK] = "success",
    [SR_E_NOMEM] = "out of memory",
    [SR_E_IO] = "input/output error",
    [SR_E_EXISTS] = "output exists (use --force to overwrite)",
    [SR_E_NOTFOUND] = "not found",
    [SR_E_FORMAT] = "malformed input",
    [SR_E_RANGE] = "value out of range",
    [SR_E_MISMATCH] = "inconsistent inputs",
    [SR_E_INVALID] = "invalid argument",
    [SR_E_NUMERIC] = "numerical failure",
    [SR_E_UNSUPPORTED] = "not supported",
    [SR_E_CHECKSUM] = "checksum mismatch",
    [SR_E_TRUNCATED] = "input truncated",
    [SR_E_INTERNAL] = "internal error",
};

const char *sr_strerror(sr_status s)
{
    if ((int)s < 0 || s >= SR_STATUS_COUNT || !messages[s])
        return "unknown status";
    return messages[s];
}

int sr_status_exit_code(sr_status s)
{
    switch (s) {
    case SR_OK:
        return SR_EXIT_OK;
    case SR_E_INTERNAL:
    case SR_E_NOMEM:
        return SR_EXIT_INTERNAL;
    default:
        return SR_EXIT_INPUT;
    }
}

void sr_error_clear(sr_error *err)
{
    if (!err)
        return;
    err->status = SR_OK;
    err->file[0] = '\0';
    err->offset = -1;
    err->line = -1;
    err->what[0] = '\0';
}

sr_status sr_error_set(sr_error *err, sr_status status, const char *file, int64_t offset,
                       int64_t line, const char *fmt, ...)
{
    if (!err)
        return status;
    err->status = status;
    snprintf(err->file, sizeof err->file, "%s", file ? file : "");
    err->offset = offset;
    err->line = line;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->what, sizeof err->what, fmt, ap);
    va_end(ap);
    return status;
}

const char *sr_error_format(const sr_error *err, char *buf, size_t size)
{
    if (!err || size == 0)
        return "";
    char place[64] = "";
    if (err->line >= 0 && err->offset >= 0)
        snprintf(place, sizeof place, ":%lld (byte %lld)", (long long)err->line, (long long)err->offset);
    else if (err->line >= 0)
        snprintf(place, sizeof place, ":%lld", (long long)err->line);
    else if (err->offset >= 0)
        snprintf(place, sizeof place, ":%lld", (long long)err->offset);
    /* The status message in parentheses says why, unless the description
     * already is (or holds) it: never "output exists (...) (output exists
     * (...))". */
    const char *why = sr_strerror(err->status);
    const char *what = err->what[0] ? err->what : why;
    if (strstr(why, what)) /* "output exists" within "output exists (use --force ...)" */
        what = why;
    bool say_why = strstr(what, why) == NULL;
    if (err->file[0])
        snprintf(buf, size, "%s%s: %s%s%s%s", err->file, place, what, say_why ? " (" : "",
                 say_why ? why : "", say_why ? ")" : "");
    else
        snprintf(buf, size, "%s%s%s%s", what, say_why ? " (" : "", say_why ? why : "",
                 say_why ? ")" : "");
    return buf;
}

void sr_error_print(const sr_error *err)
{
    char buf[2048];
    fprintf(stderr, "%s: error: %s\n", sr_log_progname(), sr_error_format(err, buf, sizeof buf));
}
