/* test_doe_design.c — properties of the designs of the seed's chapter 5,
 * checked on the generated matrices themselves (no stored designs):
 * orthogonality and resolution IV of the 2^(9-3) screening (section 5.3.1),
 * resolution V of the 2^(5-1) (section 5.3.2), minimum aberration,
 * CCD axial distance, run count and rotatability (Box & Hunter 1957), the
 * Latin hypercube's one point per stratum, and D-optimal exchange reaching
 * the Hadamard bound det(X'X) <= n^p. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"
#include "testlib.h"

/* Sums of +-1 products are integers: exact in double. */
#define EXACT 0.0
/* Rounding of a few hundred products of coded values. */
#define ROUND 1e-9

static double colprod(const sr_doe_design *d, uint32_t mask, size_t i)
{
    double v = 1;
    for (size_t j = 0; j < d->k; j++)
        if (mask & (1u << j))
            v *= d->x[i * d->k + j];
    return v;
}

static double dot_masks(const sr_doe_design *d, uint32_t a, uint32_t b)
{
    double s = 0;
    for (size_t i = 0; i < d->n; i++)
        s += colprod(d, a, i) * colprod(d, b, i);
    return s;
}

static void seed_screening(void)
{
    const char *gens[] = {"ABCD", "ACEF", "CDEF"}; /* G, H, J (REFERENCE.md) */
    sr_doe_design d;
    sr_error e;
    SR_CHECK(sr_doe_fractional(9, 3, gens, &d, &e) == SR_OK, "2^(9-3) builds");
    SR_CHECK(d.n == 64 && d.k == 9, "2^(9-3) has 64 runs of 9 factors (got %zu x %zu)", d.n, d.k);
    /* Orthogonal: X'X of the main-effect columns is 64 I, every column balanced. */
    double worst = 0;
    for (size_t a = 0; a < 9; a++) {
        worst = fmax(worst, fabs(dot_masks(&d, 1u << a, 0)));
        for (size_t b = 0; b < 9; b++)
            worst = fmax(worst, fabs(dot_masks(&d, 1u << a, 1u << b) - (a == b ? 64.0 : 0.0)));
    }
    sr_check_close("2^(9-3) X'X - 64 I, max |entry|", worst, 0.0, EXACT, "+-1 sums are exact");
    /* Resolution IV on the data: no main effect column correlates with any
     * other main effect or any two-factor interaction column. */
    int clashes = 0;
    for (size_t a = 0; a < 9; a++)
        for (size_t b = 0; b < 9; b++)
            for (size_t c = b + 1; c < 9; c++)
                if (a != b && a != c && dot_masks(&d, 1u << a, (1u << b) | (1u << c)) != 0)
                    clashes++;
    SR_CHECK(clashes == 0, "no main effect aliased with a 2FI in the data (%d clashes)", clashes);
    /* ... and some 2FIs are aliased: AD = HJ (A=0, D=3, H=7, J=8). */
    SR_CHECK(dot_masks(&d, 0x9u, (1u << 7) | (1u << 8)) == 64, "AD column equals HJ column");
    sr_doe_alias al;
    SR_CHECK(sr_doe_alias_compute(9, 3, d.gen, &al, &e) == SR_OK, "alias structure");
    SR_CHECK(al.resolution == 4, "resolution IV from the generators (got %d)", al.resolution);
    SR_CHECK(al.wlp[3] == 0 && al.wlp[4] == 1 && al.wlp[5] == 4 && al.wlp[6] == 2,
             "word-length pattern A3..A6 = 0,1,4,2 (got %zu,%zu,%zu,%zu)", al.wlp[3], al.wlp[4],
             al.wlp[5], al.wlp[6]);
    uint32_t ali[16];
    size_t na = sr_doe_aliases_of(&al, 0x9u, ali, 16);
    bool hj = false;
    for (size_t i = 0; i < na; i++)
        hj |= ali[i] == ((1u << 7) | (1u << 8));
    SR_CHECK(hj, "alias chain of AD contains HJ");
    /* REFERENCE.md: only AD = HJ, AH = DJ and AJ = DH among the 2FIs. */
    int pairs = 0;
    char names[3][16];
    for (uint32_t u = 1; u < (1u << 9); u++)
        for (uint32_t v = u + 1; v < (1u << 9); v++) {
            if (__builtin_popcount(u) != 2 || __builtin_popcount(v) != 2)
                continue;
            for (size_t w = 0; w < al.nwords; w++)
                if ((u ^ v) == al.words[w]) {
                    char a1[8], a2[8];
                    sr_doe_effect_name(u, a1, sizeof a1);
                    sr_doe_effect_name(v, a2, sizeof a2);
                    bool first = strcmp(a1, a2) < 0; /* alphabetical within the pair */
                    if (pairs < 3)
                        snprintf(names[pairs], sizeof names[pairs], "%s=%s", first ? a1 : a2,
                                 first ? a2 : a1);
                    pairs++;
                }
        }
    SR_CHECK(pairs == 3 && !strcmp(names[0], "AD=HJ") && !strcmp(names[1], "AH=DJ") &&
                 !strcmp(names[2], "AJ=DH"),
             "aliased 2FI pairs: AD=HJ, AH=DJ, AJ=DH only (got %d: %s %s %s)", pairs,
             pairs > 0 ? names[0] : "", pairs > 1 ? names[1] : "", pairs > 2 ? names[2] : "");
    sr_doe_design_free(&d);

    /* The search finds a design of the same (best) word-length pattern. */
    uint32_t g[3];
    SR_CHECK(sr_doe_min_aberration(9, 3, g, &e) == SR_OK, "minimum-aberration search 2^(9-3)");
    sr_doe_alias best;
    sr_doe_alias_compute(9, 3, g, &best, &e);
    SR_CHECK(best.resolution == 4 && best.wlp[4] == 1 && best.wlp[5] == 4 && best.wlp[6] == 2,
             "searched 2^(9-3) has the pattern 0,1,4,2 (got res %d, %zu,%zu,%zu)",
             best.resolution, best.wlp[4], best.wlp[5], best.wlp[6]);
}

static void half_fraction_res5(void)
{
    sr_doe_design d;
    sr_error e;
    SR_CHECK(sr_doe_fractional(5, 1, NULL, &d, &e) == SR_OK, "2^(5-1) by search");
    sr_doe_alias al;
    sr_doe_alias_compute(5, 1, d.gen, &al, &e);
    SR_CHECK(d.n == 16 && al.resolution == 5, "2^(5-1): 16 runs, resolution V (got %zu, %d)",
             d.n, al.resolution);
    /* Resolution V: every 2FI column is orthogonal to every other 2FI and main. */
    int clashes = 0;
    for (uint32_t a = 1; a < 32; a++)
        for (uint32_t b = a + 1; b < 32; b++)
            if (__builtin_popcount(a) <= 2 && __builtin_popcount(b) <= 2 && dot_masks(&d, a, b))
                clashes++;
    SR_CHECK(clashes == 0, "2^(5-1): mains and 2FIs mutually orthogonal (%d clashes)", clashes);
    sr_doe_design_free(&d);
}

static void ccd(void)
{
    sr_doe_design d;
    sr_error e;
    SR_CHECK(sr_doe_ccd(3, 0, NULL, 0.0, 6, &d, &e) == SR_OK, "rotatable CCD k=3");
    SR_CHECK(d.n == 8 + 6 + 6, "CCD k=3: 8 + 6 + 6 runs (got %zu)", d.n);
    sr_check_close("CCD k=3 alpha", d.alpha, pow(8.0, 0.25), ROUND, "(2^3)^(1/4)");
    size_t nax = 0;
    for (size_t i = 0; i < d.n; i++)
        if (d.kind[i] == SR_DOE_PT_AXIAL) {
            double r = 0;
            for (size_t j = 0; j < 3; j++)
                r += d.x[i * 3 + j] * d.x[i * 3 + j];
            nax += fabs(sqrt(r) - d.alpha) < ROUND;
        }
    SR_CHECK(nax == 6, "6 axial points at distance alpha (got %zu)", nax);
    /* Rotatable: the quadratic model's prediction variance is the same at
     * (r,0,0) and r(1,1,1)/sqrt(3). */
    double *y = malloc(d.n * sizeof *y);
    sr_test_rng rng;
    sr_test_rng_seed(&rng, 7);
    for (size_t i = 0; i < d.n; i++)
        y[i] = sr_test_normal(&rng);
    sr_doe_fit f;
    SR_CHECK(sr_doe_fit_model(&d, y, SR_DOE_QUADRATIC, NULL, &f, &e) == SR_OK, "quadratic fit");
    double u[3] = {1.3, 0, 0}, v[3] = {1.3 / sqrt(3), 1.3 / sqrt(3), 1.3 / sqrt(3)}, su, sv;
    sr_doe_predict(&f, u, &su);
    sr_doe_predict(&f, v, &sv);
    sr_check_rel("rotatable: se at radius 1.3 along an axis vs a diagonal", su, sv, 1e-9,
                 "rotatability is exact for alpha = nF^(1/4)");
    sr_doe_fit_free(&f);
    free(y);
    sr_doe_design_free(&d);

    /* The seed's Phase 1 CCD: 2^(5-1) core, 10 axial, 2 centre = 28 runs. */
    SR_CHECK(sr_doe_ccd(5, 1, NULL, 0.0, 2, &d, &e) == SR_OK, "CCD k=5 on a half fraction");
    SR_CHECK(d.n == 28, "CCD k=5 half-fraction core: 28 runs as in section 5.3.2 (got %zu)", d.n);
    sr_check_close("CCD k=5 alpha", d.alpha, 2.0, ROUND, "16^(1/4)");
    sr_doe_design_free(&d);
    SR_CHECK(sr_doe_ccd(2, 0, NULL, 1.0, 1, &d, &e) == SR_OK && d.n == 9 && d.alpha == 1.0,
             "face-centred CCD k=2: 9 runs at alpha 1 (Fig. 5.7's FCC)");
    sr_doe_design_free(&d);
}

static void lhs(void)
{
    sr_doe_design d, d2;
    sr_error e;
    const size_t n = 30, k = 4; /* Fig. 5.8: 30 trials */
    SR_CHECK(sr_doe_lhs(k, n, 42, &d, &e) == SR_OK, "LHS builds");
    int bad = 0;
    for (size_t j = 0; j < k; j++) {
        int seen[30] = {0};
        for (size_t i = 0; i < n; i++) {
            double u = (d.x[i * k + j] + 1.0) / 2.0 * (double)n;
            int s = (int)floor(u);
            if (s < 0 || s >= (int)n || seen[s]++)
                bad++;
        }
    }
    SR_CHECK(bad == 0, "LHS: one point per stratum per factor (%d violations)", bad);
    sr_doe_lhs(k, n, 42, &d2, &e);
    SR_CHECK(!memcmp(d.x, d2.x, n * k * sizeof *d.x), "LHS deterministic for one seed");
    sr_doe_design_free(&d2);
    sr_doe_lhs(k, n, 43, &d2, &e);
    SR_CHECK(memcmp(d.x, d2.x, n * k * sizeof *d.x) != 0, "LHS differs for another seed");
    sr_doe_design_free(&d2);
    sr_doe_design_free(&d);
}

static void dopt(void)
{
    sr_doe_design cand, d;
    sr_error e;
    sr_doe_full_factorial(3, 3, &cand, &e);
    SR_CHECK(cand.n == 27, "3^3 candidate set");
    /* Linear + 2FI (p = 7) in 8 runs: |x| <= 1 bounds det(X'X) by 8^7
     * (Hadamard), reached only by the 2^3 factorial. */
    SR_CHECK(sr_doe_dopt(cand.x, cand.n, 3, SR_DOE_2FI, 8, 1, &d, &e) == SR_OK, "D-optimal");
    sr_check_close("D-optimal log det vs Hadamard bound 7 ln 8", sr_doe_logdet(&d, SR_DOE_2FI),
                   7.0 * log(8.0), 1e-9, "the 2^3 factorial attains the bound");
    sr_doe_design_free(&d);
    SR_CHECK(sr_doe_dopt(cand.x, cand.n, 3, SR_DOE_QUADRATIC, 5, 1, &d, &e) == SR_E_INVALID,
             "D-optimal with fewer runs than terms is refused");
    sr_doe_design_free(&cand);
}

static void bad_inputs(void)
{
    sr_doe_design d;
    sr_error e;
    const char *g1[] = {"ABX"};
    SR_CHECK(sr_doe_fractional(5, 1, g1, &d, &e) == SR_E_INVALID, "generator with unknown letter");
    const char *g2[] = {"AB", "AB"};
    SR_CHECK(sr_doe_fractional(6, 2, g2, &d, &e) == SR_E_INVALID, "two equal generators");
    const char *g3[] = {"A"};
    SR_CHECK(sr_doe_fractional(4, 1, g3, &d, &e) == SR_E_INVALID, "single-letter generator");
    sr_doe_factors fs = {0};
    SR_CHECK(sr_doe_factor_parse(&fs, "Kr=rear.spring.scale:1.2:0.8", &e) == SR_E_INVALID,
             "low >= high refused: %s", e.what);
    SR_CHECK(sr_doe_factor_parse(&fs, "rear.spring.scale:0.8", &e) == SR_E_INVALID,
             "missing bound refused");
    SR_CHECK(sr_doe_factor_parse(&fs, "Kr=rear.spring.scale:0.8:1.2", &e) == SR_OK &&
                 fs.k == 1 && !strcmp(fs.f[0].name, "Kr") && fs.f[0].low == 0.8,
             "NAME=PATH:LOW:HIGH parsed");
    sr_check_close("eq. 5.1 coded value of 1.1 in [0.8, 1.2]", sr_doe_coded(&fs.f[0], 1.1), 0.5,
                   ROUND, "(1.1 - 1.0)/0.2");
    SR_CHECK(sr_doe_factor_parse(&fs, "x=rear.spring.scale:0.5:1.5", &e) == SR_E_INVALID,
             "same parameter twice refused");
}

int main(void)
{
    sr_test_begin("doe_design");
    seed_screening();
    half_fraction_res5();
    ccd();
    lhs();
    dopt();
    bad_inputs();
    return sr_test_end();
}
