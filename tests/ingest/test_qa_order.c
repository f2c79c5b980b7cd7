/* The QA's order statistics in passes (ingest/qa_order.c) against the
 * exact sorted percentile: every wanted rank, fed in windows of 8192 values,
 * must equal the value a full qsort puts there, and the type-7 percentile
 * built from two ranks must equal core's sr_percentile (selection, written
 * independently) bit for bit. Data: the time histories of the real eDAQ
 * files in ../shared/realdata (skipped with a message when absent), and
 * synthetic sets as hard as logger data gets: continuous Gaussian noise,
 * int16-quantised sines (many ties), a heavy tail (one value 1e12 times the
 * spread, which leaves the first level's bins coarse and forces nesting),
 * two values, a constant, tiny sets, and values clustered within a few ulps.
 * Several seeds; the worst pass count is printed and bounded. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "snowride/numerics.h"
#include "snowride/sie.h"
#include "../../ingest/qa_internal.h"
#include "testlib.h"

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int worst_passes;

/* The ranks and percentiles of x[0..n) through qa_var, against the sort. */
static void check_set(const char *what, const double *x, size_t n)
{
    if (n == 0)
        return;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        lo = x[i] < lo ? x[i] : lo;
        hi = x[i] > hi ? x[i] : hi;
    }
    double *s = malloc(n * sizeof *s);
    memcpy(s, x, n * sizeof *s);
    qsort(s, n, sizeof *s, cmp);
    const double ps[] = {0, 1, 37.5, 50, 99, 100};
    qa_order o[12];
    qa_var v[3];
    int64_t ranks[12];
    double fs[6];
    for (int k = 0; k < 3; k++)
        qa_var_init(&v[k], lo, hi);
    for (int p = 0; p < 6; p++) {
        int64_t r;
        qa_percentile_ranks((int64_t)n, ps[p], &r, &fs[p]);
        ranks[2 * p] = r;
        ranks[2 * p + 1] = r + 1 < (int64_t)n ? r + 1 : -1;
        qa_var_want(&v[p / 2], &o[2 * p], ranks[2 * p]);
        qa_var_want(&v[p / 2], &o[2 * p + 1], ranks[2 * p + 1]);
    }
    int passes = 0;
    for (int k = 0; k < 3; k++) {
        int np = 0;
        while (qa_var_pending(&v[k]) && np < 20) {
            if (!qa_var_begin(&v[k]))
                SR_CHECK(false, "%s: out of memory", what);
            for (size_t i = 0; i < n; i += 8192)
                for (size_t j = i; j < n && j < i + 8192; j++)
                    qa_var_add(&v[k], x[j]);
            qa_var_end(&v[k]);
            np++;
        }
        passes = np > passes ? np : passes;
        qa_var_free(&v[k]);
    }
    worst_passes = passes > worst_passes ? passes : worst_passes;
    int bad = 0;
    for (int k = 0; k < 12; k++)
        if (ranks[k] >= 0 && o[k].value != s[ranks[k]])
            bad++;
    SR_CHECK(bad == 0, "%s (n %zu): every rank equals the sorted value (%d differ)", what, n, bad);
    double *w = malloc(n * sizeof *w);
    for (int p = 0; p < 6; p++) {
        double mine = qa_percentile_value(o[2 * p].value, o[2 * p + 1].value, fs[p],
                                          ranks[2 * p + 1] >= 0);
        double ref = sr_percentile(x, n, ps[p], w);
        SR_CHECK(mine == ref || (isnan(mine) && isnan(ref)),
                 "%s: p%g %.17g equals sr_percentile %.17g", what, ps[p], mine, ref);
    }
    SR_CHECK(passes <= 6, "%s: %d passes (bound 6)", what, passes);
    free(w);
    free(s);
}

static void synthetic(unsigned seed)
{
    sr_test_rng rng;
    sr_test_rng_seed(&rng, seed);
    size_t n = 300000 + 7919 * seed;
    double *x = malloc(n * sizeof *x);
    char what[64];
    for (size_t i = 0; i < n; i++)
        x[i] = sr_test_normal(&rng) * 3.7 + 1.25;
    snprintf(what, sizeof what, "gaussian seed %u", seed);
    check_set(what, x, n);
    for (size_t i = 0; i < n; i++)
        x[i] = round(6000 * sin(0.01 * (double)i) + 4 * sr_test_normal(&rng)) * (16.0 / 32767);
    snprintf(what, sizeof what, "int16 sine seed %u", seed);
    check_set(what, x, n);
    x[n / 3] = 1e12; /* one wild sample */
    x[n / 2] = -3e11;
    snprintf(what, sizeof what, "heavy tail seed %u", seed);
    check_set(what, x, n);
    for (size_t i = 0; i < n; i++)
        x[i] = sr_test_uniform(&rng) < 0.3 ? 0.0 : 5.0;
    snprintf(what, sizeof what, "two values seed %u", seed);
    check_set(what, x, n);
    for (size_t i = 0; i < n; i++)
        x[i] = 1.0 + (double)(i % 7) * 2.220446049250313e-16; /* a few ulps apart */
    snprintf(what, sizeof what, "ulps seed %u", seed);
    check_set(what, x, n);
    for (size_t i = 0; i < n; i++)
        x[i] = sr_test_normal(&rng) * 1e-300; /* near the bottom of the doubles */
    snprintf(what, sizeof what, "tiny seed %u", seed);
    check_set(what, x, n);
    free(x);
}

static void realdata(void)
{
    const char *files[] = {"sie_comprehensive2_VBM_20050908.sie", "sie_float_conversions_20050908.sie",
                           "sie_min_timhis_a_19EFAA61.sie", "sie_seek_test.sie"};
    int sets = 0;
    for (size_t f = 0; f < sizeof files / sizeof files[0]; f++) {
        char path[1024];
        snprintf(path, sizeof path, "%s/realdata/sie/%s", sr_test_shared_dir(), files[f]);
        sr_sie_read_options o = sr_sie_read_options_default();
        sr_sie_file *sf;
        sr_error err;
        if (sr_sie_open(path, &o, &sf, &err) != SR_OK)
            continue;
        for (size_t t = 0; t < sr_sie_test_count(sf); t++) {
            sr_run *run;
            if (sr_sie_file_to_run(sf, sr_sie_test_at(sf, t)->id, &run, &err) != SR_OK)
                continue;
            for (size_t c = 0; c < run->nchannels; c++) {
                const sr_channel *ch = &run->channels[c];
                double *fin = malloc((size_t)(ch->n + 1) * sizeof *fin);
                size_t m = 0;
                for (int64_t i = 0; i < ch->n; i++)
                    if (isfinite(ch->data[i]))
                        fin[m++] = ch->data[i];
                char what[300];
                snprintf(what, sizeof what, "%s %s", files[f], ch->name);
                check_set(what, fin, m);
                /* and its |steps|, the spike check's scale */
                for (size_t i = 1; i < m; i++)
                    fin[i - 1] = fabs(fin[i] - fin[i - 1]);
                snprintf(what, sizeof what, "%s %s |step|", files[f], ch->name);
                check_set(what, fin, m ? m - 1 : 0);
                free(fin);
                sets++;
            }
            sr_run_free(run);
        }
        sr_sie_close(sf);
    }
    if (sets == 0)
        printf("test_qa_order: ../shared/realdata absent: real channels skipped\n");
    else
        printf("test_qa_order: %d real channels checked\n", sets);
}

int main(void)
{
    sr_test_begin("ingest_qa_order");
    double one = 4.5, two[2] = {3, -1}, three[3] = {2, 2, 2};
    check_set("one value", &one, 1);
    check_set("two values", two, 2);
    check_set("constant", three, 3);
    for (unsigned seed = 1; seed <= 3; seed++)
        synthetic(seed);
    realdata();
    printf("test_qa_order: worst pass count %d\n", worst_passes);
    return sr_test_end();
}
