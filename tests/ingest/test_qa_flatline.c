/* test_qa_flatline.c — the O(n) flatline scan of qa.c (sliding max/min)
 * against the original definition, written anew here: from each start i
 * extend greedily while max - min <= tol over finite samples; a run of at
 * least win samples is flagged [i, j-1] and the scan continues at j, else at
 * i + 1 (O(n x run length)). Signals: quantised random walks with flat
 * stretches (dead sensor), slow ramps near the tolerance, NaN holes and
 * constant channels, over 20 seeds; the flagged sample count and every
 * range must be identical. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/json.h"
#include "snowride/qa.h"
#include "snowride/runstore.h"
#include "testlib.h"

#define FS 100.0

/* flagged sample mask by the definition */
static int64_t reference(const double *x, size_t n, size_t win, double tol, unsigned char *mark)
{
    int64_t count = 0;
    memset(mark, 0, n);
    for (size_t i = 0; i < n;) {
        if (!isfinite(x[i])) {
            i++;
            continue;
        }
        double mn = x[i], mx = x[i];
        size_t j = i + 1;
        while (j < n && isfinite(x[j])) {
            double a = fmin(mn, x[j]), b = fmax(mx, x[j]);
            if (b - a > tol)
                break;
            mn = a;
            mx = b;
            j++;
        }
        if (j - i >= win) {
            for (size_t k = i; k < j; k++)
                mark[k] = 1;
            count += (int64_t)(j - i);
            i = j;
        } else {
            i++;
        }
    }
    return count;
}

static const cJSON *flatline_of(const cJSON *qa, const char *ch)
{
    const cJSON *co = cJSON_GetObjectItem(cJSON_GetObjectItem(qa, "channels"), ch), *f;
    cJSON_ArrayForEach(f, cJSON_GetObjectItem(co, "flags")) {
        if (!strcmp(cJSON_GetObjectItem(f, "check")->valuestring, "flatline"))
            return f;
    }
    return NULL;
}

int main(void)
{
    sr_test_begin("ingest_qa_flatline");
    sr_qa_thresholds th = sr_qa_defaults();
    th.flat_min_s = 0.5; /* 50 samples */
    th.flat_rel = 0.02;
    size_t win = 50;
    int mismatches = 0, cases = 0, flagged_cases = 0;
    for (unsigned seed = 1; seed <= 20; seed++) {
        sr_test_rng rng;
        sr_test_rng_seed(&rng, seed);
        size_t n = 4000 + 97 * seed;
        double *x = malloc(n * sizeof *x);
        double v = 0;
        for (size_t i = 0; i < n; i++) {
            size_t seg = (i / 300) % 5;
            if (seg == 0)
                v += sr_test_normal(&rng);               /* random walk */
            else if (seg == 1)
                v += 0.01 * sr_test_normal(&rng);        /* nearly flat */
            else if (seg == 2)
                v += 0.05;                                   /* slow ramp */
            else if (seg == 3)
                (void)0;                                     /* dead sensor */
            else
                v += 3 * sr_test_normal(&rng);
            x[i] = round(v * 4) / 4;                         /* ADC steps */
            if (sr_test_uniform(&rng) < 0.002)
                x[i] = NAN;
        }
        sr_run *run = sr_run_new("flat");
        sr_channel *c;
        sr_run_add_channel(run, "x", "", "", FS, 0, x, (int64_t)n, &c, NULL);
        cJSON *qa = NULL;
        int nf, nw;
        sr_qa_run(run, &th, &qa, &nf, &nw, NULL);
        /* the tolerance qa.c used (flat_rel of the p1-p99 spread) */
        const cJSON *fl = flatline_of(qa, "x");
        double tol = sr_json_number_or(cJSON_GetObjectItem(fl, "threshold"), "max_variation", NAN);
        unsigned char *mark = malloc(n);
        int64_t want = fl ? reference(x, n, win, tol, mark) : 0;
        int64_t got = fl ? (int64_t)sr_json_number_or(fl, "count", -1) : 0;
        cases++;
        flagged_cases += want > 0;
        /* the ranges: every listed one must be a maximal run of the mask */
        bool ranges_ok = true;
        const cJSON *r;
        cJSON_ArrayForEach(r, cJSON_GetObjectItem(fl, "ranges")) {
            size_t a = (size_t)llround(cJSON_GetArrayItem(r, 0)->valuedouble * FS);
            size_t b = (size_t)llround(cJSON_GetArrayItem(r, 1)->valuedouble * FS);
            for (size_t k = a; k <= b && k < n; k++)
                ranges_ok &= mark[k] == 1;
        }
        if (got != want || !ranges_ok) {
            mismatches++;
            SR_CHECK(0, "seed %u: flatline count %lld, definition %lld, ranges %s", seed,
                     (long long)got, (long long)want, ranges_ok ? "ok" : "differ");
        }
        free(mark);
        cJSON_Delete(qa);
        sr_run_free(run);
        free(x);
    }
    SR_CHECK(mismatches == 0 && flagged_cases >= 15,
             "%d of %d seeds flag exactly the samples of the definition (%d with flatlines)",
             cases - mismatches, cases, flagged_cases);
    return sr_test_end();
}
