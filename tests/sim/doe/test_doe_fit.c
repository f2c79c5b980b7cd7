/* test_doe_fit.c — regression and analysis: known polynomials recovered
 * exactly by the matching model, natural-unit coefficients (eq. 5.1 inverted),
 * PRESS against brute-force leave-one-out refits, P-values ranking the true
 * effects of a noisy response first (Table 5.2's use), contrasts of a
 * two-level design, aliased terms dropped, and Table 5.4 rebuilt from eq. 5.2. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"
#include "testlib.h"

/* Exact polynomial data: only rounding of the least-squares solve remains. */
#define FIT_EXACT 1e-9

static double poly2(const double *x)
{
    return 5 + 2 * x[0] - 3 * x[1] + 0.5 * x[2] + 1.5 * x[0] * x[1] - 0.7 * x[0] * x[2] +
           0.2 * x[1] * x[2] + 1.1 * x[0] * x[0] - 0.4 * x[1] * x[1] + 0.9 * x[2] * x[2];
}

static double term_coef(const sr_doe_fit *f, const char *name)
{
    char buf[32];
    for (size_t i = 0; i < f->p; i++)
        if (!strcmp(sr_doe_term_name(&f->terms[i], f->k, buf, sizeof buf), name))
            return f->b[i];
    return NAN;
}

static void quadratic_exact(void)
{
    sr_doe_design d;
    sr_error e;
    sr_doe_ccd(3, 0, NULL, 0.0, 3, &d, &e);
    double *y = malloc(d.n * sizeof *y);
    for (size_t i = 0; i < d.n; i++)
        y[i] = poly2(d.x + i * 3);
    sr_doe_fit f;
    SR_CHECK(sr_doe_fit_model(&d, y, SR_DOE_QUADRATIC, NULL, &f, &e) == SR_OK, "quadratic fit");
    const char *names[] = {"1", "A", "B", "C", "AB", "AC", "BC", "A^2", "B^2", "C^2"};
    const double want[] = {5, 2, -3, 0.5, 1.5, -0.7, 0.2, 1.1, -0.4, 0.9};
    for (size_t i = 0; i < 10; i++) {
        char what[64];
        snprintf(what, sizeof what, "quadratic coefficient %s", names[i]);
        sr_check_close(what, term_coef(&f, names[i]), want[i], FIT_EXACT, "exact polynomial");
    }
    sr_check_close("R^2 of an exact fit", f.r2, 1.0, FIT_EXACT, "no residual");
    sr_doe_fit_free(&f);
    free(y);
    sr_doe_design_free(&d);
}

static void cubic_exact_and_natural(void)
{
    sr_doe_design d;
    sr_error e;
    sr_doe_full_factorial(2, 4, &d, &e); /* 4 levels, as the seed's D-optimal */
    sr_doe_factors fs = {0};
    sr_doe_factors_add(&fs, "Kr", "rear.spring.scale", 1.065, 1.202, &e);
    sr_doe_factors_add(&fs, "Dr", "rear.damper.scale", 0.250, 0.282, &e);
    double *y = malloc(d.n * sizeof *y);
    /* y in natural units: 1740 + 3 K - 20 D + 50 K D^2 - 7 K^3 */
    for (size_t i = 0; i < d.n; i++) {
        double K = sr_doe_natural(&fs.f[0], d.x[2 * i]), D = sr_doe_natural(&fs.f[1], d.x[2 * i + 1]);
        y[i] = 1740 + 3 * K - 20 * D + 50 * K * D * D - 7 * K * K * K;
    }
    sr_doe_fit f;
    SR_CHECK(sr_doe_fit_model(&d, y, SR_DOE_CUBIC, &fs, &f, &e) == SR_OK, "cubic fit");
    SR_CHECK(f.p == 10 && f.naliased == 0, "cubic in 2 factors: 10 terms (got %zu)", f.p);
    double worst = 0;
    for (size_t i = 0; i < d.n; i++)
        worst = fmax(worst, fabs(sr_doe_predict(&f, d.x + 2 * i, NULL) - y[i]));
    sr_check_close("cubic fit residual, max", worst, 0.0, 1e-8, "exact cubic data");
    /* The natural-unit polynomial has the generating coefficients. */
    const struct { uint8_t eK, eD; double c; } want[] = {
        {0, 0, 1740}, {1, 0, 3}, {0, 1, -20}, {1, 2, 50}, {3, 0, -7}, {2, 0, 0}, {1, 1, 0}};
    for (size_t w = 0; w < sizeof want / sizeof *want; w++) {
        double got = NAN;
        for (size_t i = 0; i < f.nnat; i++)
            if (f.nat_terms[i].e[0] == want[w].eK && f.nat_terms[i].e[1] == want[w].eD)
                got = f.nat_b[i];
        char what[64];
        snprintf(what, sizeof what, "natural coefficient K^%d D^%d", want[w].eK, want[w].eD);
        /* natural-unit coefficients come from dividing by half-ranges of
         * 0.016: conditioning costs a few digits */
        sr_check_close(what, got, want[w].c, 1e-4 * (1 + fabs(want[w].c)), "generating polynomial");
    }
    sr_doe_fit_free(&f);
    free(y);
    sr_doe_design_free(&d);
}

static void press_loo(void)
{
    sr_doe_design d;
    sr_error e;
    sr_doe_lhs(2, 12, 5, &d, &e);
    sr_test_rng rng;
    sr_test_rng_seed(&rng, 11);
    double y[12];
    for (size_t i = 0; i < 12; i++)
        y[i] = 3 + d.x[2 * i] - 2 * d.x[2 * i + 1] + 0.3 * sr_test_normal(&rng);
    sr_doe_fit f;
    sr_doe_fit_model(&d, y, SR_DOE_LINEAR, NULL, &f, &e);
    double press = 0;
    for (size_t out = 0; out < 12; out++) {
        double yy[12];
        memcpy(yy, y, sizeof yy);
        yy[out] = NAN; /* NaN rows are skipped: a leave-one-out refit */
        sr_doe_fit g;
        sr_doe_fit_model(&d, yy, SR_DOE_LINEAR, NULL, &g, &e);
        double r = y[out] - sr_doe_predict(&g, d.x + 2 * out, NULL);
        press += r * r;
        sr_doe_fit_free(&g);
    }
    sr_check_rel("PRESS via the hat matrix vs 12 leave-one-out refits", f.press, press, 1e-9,
                 "identity e_i/(1-h_ii)");
    sr_check_close("predicted R^2 from PRESS", f.r2pred, 1 - press / f.sst, 1e-9, "definition");
    sr_check_close("adjusted R^2", f.r2adj, 1 - (f.sse / 9) / (f.sst / 11), 1e-12,
                   "definition with n - p = 9");
    sr_doe_fit_free(&f);
    sr_doe_design_free(&d);
}

static void noisy_ranking(void)
{
    const char *gens[] = {"ABCD", "ACEF", "CDEF"};
    sr_doe_design d;
    sr_error e;
    sr_doe_fractional(9, 3, gens, &d, &e);
    sr_test_rng rng;
    sr_test_rng_seed(&rng, 2026);
    double y[64];
    /* True effects on C, J, H (the seed's D_s, D_r, K_r), noise sigma 1. */
    for (size_t i = 0; i < 64; i++) {
        const double *x = d.x + 9 * i;
        y[i] = 100 + 4 * x[2] + 2.5 * x[8] - 1.5 * x[7] + sr_test_normal(&rng);
    }
    sr_doe_fit f;
    SR_CHECK(sr_doe_fit_model(&d, y, SR_DOE_LINEAR, NULL, &f, &e) == SR_OK, "linear fit");
    size_t byp[10], byb[10];
    sr_doe_rank(&f, byp, byb);
    char n1[8], n2[8], n3[8], n4[8];
    sr_doe_term_name(&f.terms[byp[0]], 9, n1, sizeof n1);
    sr_doe_term_name(&f.terms[byp[1]], 9, n2, sizeof n2);
    sr_doe_term_name(&f.terms[byp[2]], 9, n3, sizeof n3);
    sr_doe_term_name(&f.terms[byp[3]], 9, n4, sizeof n4);
    SR_CHECK(!strcmp(n1, "1") && !strcmp(n2, "C") && !strcmp(n3, "J") && !strcmp(n4, "H"),
             "P-value order starts 1, C, J, H (got %s %s %s %s)", n1, n2, n3, n4);
    SR_CHECK(f.pval[byp[3]] < 1e-6 && f.pval[byp[4]] > 1e-3,
             "true effects P < 1e-6, the best null effect P > 1e-3 (%g, %g)", f.pval[byp[3]],
             f.pval[byp[4]]);
    char b1[8];
    sr_doe_term_name(&f.terms[byb[0]], 9, b1, sizeof b1);
    SR_CHECK(!strcmp(b1, "C"), "largest |beta| is C (got %s)", b1);
    /* Contrasts: effect of C = 2 b_C, the largest on the half-normal plot. */
    sr_doe_effect *ef;
    size_t ne;
    SR_CHECK(sr_doe_effects(&d, y, &ef, &ne, &e) == SR_OK && ne == 63, "63 contrasts");
    char nm[32];
    sr_doe_effect_name(ef[ne - 1].mask, nm, sizeof nm);
    SR_CHECK(!strcmp(nm, "C"), "largest effect named C (got %s, chain %s)", nm, ef[ne - 1].chain);
    sr_check_close("effect of C = 2 b_C", ef[ne - 1].effect, 2 * term_coef(&f, "C"), 1e-9,
                   "orthogonal design: contrast = 2 x coded coefficient");
    bool hj = false;
    for (size_t i = 0; i < ne; i++)
        hj |= strstr(ef[i].chain, "AD = HJ") != NULL;
    SR_CHECK(hj, "a chain reads AD = HJ");
    free(ef);
    sr_doe_fit_free(&f);
    SR_CHECK(sr_doe_fit_model(&d, y, SR_DOE_2FI, NULL, &f, &e) == SR_OK, "2FI fit");
    bool dropped_hj = false;
    for (size_t i = 0; i < f.naliased; i++) {
        char t[16];
        dropped_hj |= !strcmp(sr_doe_term_name(&f.aliased[i], 9, t, sizeof t), "HJ");
    }
    /* 1 + 9 + 36 terms; AD = HJ, AH = DJ, AJ = DH lose their second member. */
    SR_CHECK(dropped_hj && f.p == 43 && f.naliased == 3,
             "HJ dropped as aliased with AD; 43 kept, 3 aliased (got %zu, %zu)", f.p, f.naliased);
    sr_doe_fit_free(&f);
    sr_doe_design_free(&d);
}

/* A 5-point straight line checked against scipy.stats.linregress (scipy
 * 1.10, run once by hand): slope 2, intercept 2.8, stderr 0.3265986323710909,
 * P 0.008754412359024428, R^2 0.9259259259259257. */
static void against_scipy(void)
{
    sr_doe_design d;
    sr_error e;
    sr_doe_full_factorial(1, 5, &d, &e); /* x = -1, -0.5, 0, 0.5, 1 */
    const double y[5] = {1, 2, 2, 4, 5};
    sr_doe_fit f;
    SR_CHECK(sr_doe_fit_model(&d, y, SR_DOE_LINEAR, NULL, &f, &e) == SR_OK, "line fit");
    sr_check_close("slope", f.b[1], 2.0, 1e-12, "scipy linregress");
    sr_check_close("intercept", f.b[0], 2.8, 1e-12, "scipy linregress");
    sr_check_rel("slope std error", f.se[1], 0.3265986323710909, 1e-12, "scipy linregress");
    sr_check_rel("slope P-value", f.pval[1], 0.008754412359024428, 1e-9,
                 "scipy linregress (t distribution, 3 dof)");
    sr_check_rel("R^2", f.r2, 0.9259259259259257, 1e-12, "scipy linregress");
    sr_doe_fit_free(&f);
    sr_doe_design_free(&d);
}

static void table_5_4(void)
{
    /* Eq. 5.2, natural units: 4910.8 - 1891.91 Ds + 1139.84 Dr - 472.41 Kr
     * + 369.48 Kf + 149.03 Ks, factors over Table 5.1's [0.8, 1.2]. */
    sr_doe_factors fs = {0};
    sr_error e;
    const char *nm[] = {"Ds", "Dr", "Kr", "Kf", "Ks"};
    const double bnat[] = {-1891.91, 1139.84, -472.41, 369.48, 149.03};
    const double table[] = {0.2, -0.1205, 0.04994, -0.03906, -0.01575};
    double bcod[5], dn[5];
    for (size_t j = 0; j < 5; j++) {
        char path[32];
        snprintf(path, sizeof path, "p.%s", nm[j]);
        sr_doe_factors_add(&fs, nm[j], path, 0.8, 1.2, &e);
        bcod[j] = bnat[j] * 0.2; /* d/dx = d/dxi * half-range */
    }
    size_t key;
    sr_doe_descent_increments(&fs, bcod, 1.0, dn, &key);
    SR_CHECK(key == 0, "the key factor is Ds");
    for (size_t j = 0; j < 5; j++) {
        char what[48];
        snprintf(what, sizeof what, "Table 5.4 increment of %s", nm[j]);
        sr_check_rel(what, dn[j], table[j], 5e-4, "table printed to 4 significant digits");
    }
}

int main(void)
{
    sr_test_begin("doe_fit");
    quadratic_exact();
    cubic_exact_and_natural();
    press_loo();
    noisy_ranking();
    against_scipy();
    table_5_4();
    return sr_test_end();
}
