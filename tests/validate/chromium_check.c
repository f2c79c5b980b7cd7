/* chromium_check.c — headless Chromium render check (chromium_check.h). */
#include "chromium_check.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "snowride/fsutil.h"
#include "testlib.h"

#define CHROMIUM "/usr/bin/chromium"

static size_t count(const char *hay, const char *needle)
{
    size_t n = 0;
    for (const char *p = strstr(hay, needle); p; p = strstr(p + 1, needle))
        n++;
    return n;
}

int chromium_check_report(const char *html_path, size_t *figures, char *why, size_t size)
{
    if (access(CHROMIUM, X_OK) != 0) {
        snprintf(why, size, "%s not installed", CHROMIUM);
        return 77;
    }
    const char *tmp = sr_test_tmpdir();
    char profile[1024], dom[1024], log[1024], cmd[8192];
    /* a fresh profile folder every time: nothing cached, nothing shared */
    snprintf(profile, sizeof profile, "%s/chromium-profile-%d", tmp, (int)getpid());
    snprintf(dom, sizeof dom, "%s/dom.html", tmp);
    snprintf(log, sizeof log, "%s/chromium.log", tmp);
    snprintf(cmd, sizeof cmd,
             "timeout 120 " CHROMIUM " --headless --no-sandbox --disable-gpu --disable-quic "
             "--no-first-run --disable-background-networking --disable-component-update "
             "--disable-sync --user-data-dir='%s' --enable-logging=stderr --v=0 "
             "--window-size=390,844 --dump-dom 'file://%s' > '%s' 2> '%s'",
             profile, html_path, dom, log);
    int rc = system(cmd);
    char *d = NULL, *l = NULL;
    size_t dn = 0, ln = 0;
    if (rc != 0 || sr_read_file(dom, &d, &dn, NULL) != SR_OK) {
        snprintf(why, size, "chromium failed (status %d), log %s", rc, log);
        free(d);
        return 1;
    }
    sr_read_file(log, &l, &ln, NULL);
    int result = 0;
    const char *meta = strstr(d, "name=\"snowride-figures\" content=\"");
    size_t announced = meta ? strtoul(meta + strlen("name=\"snowride-figures\" content=\""), NULL, 10) : 0;
    size_t figs = count(d, "<figure class=\"sr-fig\"");
    size_t svgs = count(d, "<svg");
    size_t drawn = count(d, "</figure>");
    *figures = figs;
    const char *console = l ? strstr(l, ":CONSOLE") : NULL;
    if (!meta) {
        snprintf(why, size, "rendered DOM has no snowride-figures meta");
        result = 1;
    } else if (figs != announced || svgs < announced || drawn < announced) {
        snprintf(why, size, "page announces %zu figures, DOM holds %zu figures, %zu svg", announced,
                 figs, svgs);
        result = 1;
    } else if (console) {
        const char *eol = strchr(console, '\n');
        snprintf(why, size, "console message: %.*s", (int)(eol ? eol - console : 200), console);
        result = 1;
    } else {
        const char *lm = strstr(d, "data-load-ms=\"");
        double ms = lm ? strtod(lm + strlen("data-load-ms=\""), NULL) : -1;
        snprintf(why, size, "%zu figures rendered, no console message, page load %.0f ms "
                 "(navigation start to the load event)", figs, ms);
    }
    free(d);
    free(l);
    return result;
}
