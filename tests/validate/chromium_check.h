/* chromium_check.h — open a report in headless Chromium (Debian `chromium`)
 * and check that it renders: the DOM after loading holds every figure the
 * page announces in <meta name="snowride-figures">, each with its <svg>
 * drawing, and the browser logged no console message (errors, failed
 * loads); why then gives the page's own load time (its data-load-ms, set by
 * the page at its load event). Returns 0 when it passes, 77 when Chromium is absent (the caller
 * skips), 1 with why filled otherwise. */
#ifndef SNOWRIDE_TEST_CHROMIUM_CHECK_H
#define SNOWRIDE_TEST_CHROMIUM_CHECK_H

#include <stddef.h>

int chromium_check_report(const char *html_path, size_t *figures, char *why, size_t size);

#endif
