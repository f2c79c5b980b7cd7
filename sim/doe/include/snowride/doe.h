/* doe.h — design of experiments and response surfaces (seed chapter 5).
 *
 * The seed's parametric study (section 5.3) used ADAMS/Insight to build the
 * designs and Design-Expert 7 to fit them. This module does both: factors with
 * natural <-> coded variables (eq. 5.1), two-level full and fractional
 * factorials with their alias structure, central composite, Latin hypercube and
 * D-optimal designs, least-squares models from linear to cubic with the
 * statistics Design-Expert reports, the effects ranking of Table 5.2 and the
 * steepest-descent increments of Table 5.4. It knows nothing of the vehicle:
 * the response of a design point comes from a caller-supplied evaluator
 * (doe_runner.c), the vehicle-backed one lives in doe_simrun.c. */
#ifndef SNOWRIDE_DOE_H
#define SNOWRIDE_DOE_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include "snowride/status.h"

/* Factors are lettered A..Z without I (the defining-relation identity), as in
 * the seed's Table 5.3 (A..H, J); 25 letters bound the factor count. */
#define SR_DOE_MAX_FACTORS 25

/* ---- factors (doe_factor.c) ---- */
typedef struct sr_doe_factor {
    char name[32];   /* short symbol used in tables ("Ds") */
    char path[160];  /* vehicle parameter dotted path ("seat.damping.scale") */
    double low;      /* natural value at coded -1 */
    double high;     /* natural value at coded +1 (> low) */
} sr_doe_factor;

typedef struct sr_doe_factors {
    size_t k;
    sr_doe_factor f[SR_DOE_MAX_FACTORS];
} sr_doe_factors;

/* The letter of factor i (0-based): A B C D E F G H J K ... */
char sr_doe_letter(size_t i);
/* Eq. 5.1: x = (xi - (max+min)/2) / ((max-min)/2). */
double sr_doe_coded(const sr_doe_factor *f, double natural);
double sr_doe_natural(const sr_doe_factor *f, double coded);
/* Append a factor; low >= high, non-finite bounds, an empty path, a duplicate
 * path or too many factors are SR_E_INVALID naming the factor. */
sr_status sr_doe_factors_add(sr_doe_factors *fs, const char *name, const char *path, double low,
                             double high, sr_error *err);
/* Parse "NAME=PATH:LOW:HIGH" or "PATH:LOW:HIGH" (NAME defaults to PATH). */
sr_status sr_doe_factor_parse(sr_doe_factors *fs, const char *spec, sr_error *err);

/* ---- designs (doe_design.c, doe_fractional.c, doe_ccd.c, doe_lhs.c, doe_dopt.c) ---- */
typedef enum {
    SR_DOE_PT_FACTORIAL = 0, /* corner of the (fractional) factorial */
    SR_DOE_PT_AXIAL,         /* CCD star point */
    SR_DOE_PT_CENTRE,        /* centre point */
    SR_DOE_PT_OTHER          /* LHS, D-optimal, descent step, ... */
} sr_doe_point_kind;

typedef struct sr_doe_design {
    size_t n;                 /* runs */
    size_t k;                 /* factors */
    double *x;                /* n*k coded values, row-major: x[i*k + j] */
    sr_doe_point_kind *kind;  /* n point kinds */
    char name[64];            /* "2^(9-3) fractional factorial", ... */
    /* Two-level (fractional) factorial only: the first k-p factors are the
     * base factors of a full 2^(k-p); gen[g] (bit mask over the base factors)
     * generates factor k-p+g. p = 0 for a full factorial, -1 otherwise. */
    int p;
    uint32_t gen[SR_DOE_MAX_FACTORS];
    double alpha;             /* CCD axial distance in coded units, 0 otherwise */
} sr_doe_design;

void sr_doe_design_free(sr_doe_design *d);
/* Allocate an n x k design of zeros; kinds default to OTHER. */
sr_status sr_doe_design_alloc(sr_doe_design *d, size_t n, size_t k, sr_error *err);

/* Full factorial with `levels` equally spaced coded levels in [-1, 1]
 * (levels >= 2), first factor varying fastest (standard order). */
sr_status sr_doe_full_factorial(size_t k, size_t levels, sr_doe_design *d, sr_error *err);

/* 2^(k-p) fractional factorial in standard order of its k-p base factors.
 * gens: p generator words over the base-factor letters ("ABCD"), one per
 * added factor in order (the seed's 2^(9-3): "ABCD", "ACEF", "CDEF"). */
sr_status sr_doe_fractional(size_t k, size_t p, const char *const *gens, sr_doe_design *d,
                            sr_error *err);
/* Minimum-aberration generators for a 2^(k-p), found by exhaustive search
 * over generator sets (each generator a base-factor word of length >= 2):
 * maximum resolution, then lexicographically smallest word-length pattern
 * (Fries & Hunter 1980). SR_E_RANGE when the search space exceeds
 * SR_DOE_MA_SEARCH_MAX sets (then give the generators). */
#define SR_DOE_MA_SEARCH_MAX 5000000UL
sr_status sr_doe_min_aberration(size_t k, size_t p, uint32_t *gen, sr_error *err);

/* Alias structure of a two-level design with p generators: the 2^p - 1 words
 * of the defining relation (bit masks over all k factors). */
typedef struct sr_doe_alias {
    size_t k, p;
    size_t nwords;                            /* 2^p - 1 */
    uint32_t words[1u << 12];                 /* p <= 12 */
    size_t wlp[SR_DOE_MAX_FACTORS + 1];       /* wlp[L] = words of length L */
    int resolution;                           /* shortest word; 0 when p = 0 (none) */
} sr_doe_alias;
sr_status sr_doe_alias_compute(size_t k, size_t p, const uint32_t *gen, sr_doe_alias *a,
                               sr_error *err);
/* Effects aliased with `effect` (bit mask over the k factors): effect XOR w
 * for each word w; returns the count written (<= max). */
size_t sr_doe_aliases_of(const sr_doe_alias *a, uint32_t effect, uint32_t *out, size_t max);
/* "ABD" for a mask (with the I-skipping letters); buf of >= 32 bytes. */
const char *sr_doe_effect_name(uint32_t mask, char *buf, size_t size);
/* Parse "ACEF" (letters of the k factors) into a mask; SR_E_INVALID on a
 * letter outside the first `nletters` factors or a repeated letter. */
sr_status sr_doe_effect_parse(const char *word, size_t nletters, uint32_t *mask, sr_error *err);

/* Central composite: 2^(k-p) core (p = 0: full; gens as sr_doe_fractional, NULL
 * for minimum aberration), 2k axial points at +-alpha, nc centre points.
 * alpha <= 0 selects the rotatable (n_F)^(1/4) (Box & Hunter 1957); alpha = 1
 * is the face-centred design. */
sr_status sr_doe_ccd(size_t k, size_t p, const char *const *gens, double alpha, size_t nc,
                     sr_doe_design *d, sr_error *err);
/* Rotatable axial distance of a core with nf runs. */
double sr_doe_ccd_rotatable_alpha(size_t nf);

/* Latin hypercube: each factor's [-1, 1] cut into n equal strata, one point
 * per stratum, uniform within the stratum, strata permuted independently per
 * factor (McKay, Beckman & Conover 1979); GSL mt19937 seeded with seed. */
sr_status sr_doe_lhs(size_t k, size_t n, unsigned long seed, sr_doe_design *d, sr_error *err);

/* ---- models (doe_model.c) ---- */
typedef enum {
    SR_DOE_LINEAR = 1,   /* 1, x_i */
    SR_DOE_2FI,          /* + x_i x_j */
    SR_DOE_QUADRATIC,    /* + x_i^2 */
    SR_DOE_CUBIC         /* + x_i^3, x_i^2 x_j, x_i x_j x_l */
} sr_doe_model_kind;
const char *sr_doe_model_name(sr_doe_model_kind m);
sr_status sr_doe_model_parse(const char *s, sr_doe_model_kind *m, sr_error *err);

/* A monomial: exponent per factor. */
typedef struct sr_doe_term {
    uint8_t e[SR_DOE_MAX_FACTORS];
} sr_doe_term;

/* The terms of a model over k factors (constant first); *terms malloc'ed. */
sr_status sr_doe_model_terms(sr_doe_model_kind m, size_t k, sr_doe_term **terms, size_t *nterms,
                             sr_error *err);
double sr_doe_term_eval(const sr_doe_term *t, size_t k, const double *x);
/* "1", "A", "AB", "A^2", "A^2B" (factor letters). */
const char *sr_doe_term_name(const sr_doe_term *t, size_t k, char *buf, size_t size);
/* Same with factor names: "Ds", "Ds*Dr", "Ds^2". */
const char *sr_doe_term_label(const sr_doe_term *t, const sr_doe_factors *fs, char *buf,
                              size_t size);
int sr_doe_term_order(const sr_doe_term *t, size_t k);

/* ---- D-optimal (doe_dopt.c) ---- */
/* Choose n runs from the candidate points (ncand x k, coded) maximising
 * det(X'X) of the given model, by Fedorov-style point exchange from a seeded
 * random start (GSL mt19937): every pass tries each (design, candidate) swap
 * and keeps the best improving one, until no swap improves det. */
sr_status sr_doe_dopt(const double *cand, size_t ncand, size_t k, sr_doe_model_kind m, size_t n,
                      unsigned long seed, sr_doe_design *d, sr_error *err);
/* log det(X'X) of a design under a model (-inf when singular). */
double sr_doe_logdet(const sr_doe_design *d, sr_doe_model_kind m);

/* ---- fitting and statistics (doe_fit.c) ---- */
typedef struct sr_doe_fit {
    sr_doe_model_kind model;
    size_t k;
    size_t n;             /* observations used (finite responses) */
    size_t p;             /* estimated terms */
    sr_doe_term *terms;   /* p estimated terms (constant first) */
    size_t naliased;      /* model terms dropped as aliased with earlier ones */
    sr_doe_term *aliased;
    double *b;            /* coded-unit coefficients */
    double *se;           /* standard errors (NaN when dof = 0) */
    double *t, *pval;     /* t statistics and two-sided P-values (gsl_cdf_tdist) */
    double *beta;         /* standardised coefficients b_j s(x_j)/s(y) */
    size_t dof;           /* residual degrees of freedom n - p */
    double sse, sst, r2, r2adj, r2pred, press, sigma;
    double ymean;
    double *resid, *hat;  /* n residuals and hat-matrix diagonal */
    double *xtx_inv;      /* p*p (X'X)^-1 for prediction intervals */
    /* natural-unit polynomial: nnat monomials in natural variables */
    size_t nnat;
    sr_doe_term *nat_terms;
    double *nat_b;
} sr_doe_fit;

void sr_doe_fit_free(sr_doe_fit *f);
/* Least squares of y (n values, NaN rows skipped) on the model's terms of the
 * coded design, with gsl_multifit_linear; terms that are linear combinations
 * of earlier terms (aliased in this design) are dropped and listed. Needs at
 * least one residual degree of freedom for P-values; a saturated fit is
 * allowed and reports NaN statistics. Natural-unit coefficients by expanding
 * x_j = (xi_j - c_j)/h_j in every monomial. */
sr_status sr_doe_fit_model(const sr_doe_design *d, const double *y, sr_doe_model_kind m,
                           const sr_doe_factors *fs, sr_doe_fit *f, sr_error *err);
/* Prediction at coded x (k values); se (may be NULL) receives the standard
 * error of the mean prediction. */
double sr_doe_predict(const sr_doe_fit *f, const double *x, double *se);

/* ---- effects (doe_effects.c) ---- */
/* The 2^(k-p) - 1 orthogonal contrasts of a two-level design (d->p >= 0):
 * effect = mean(y at +) - mean(y at -) of each base-factor word's column,
 * named by the shortest member of its alias chain (mains before 2FIs). */
typedef struct sr_doe_effect {
    uint32_t mask;      /* the chosen alias-chain representative */
    double effect;      /* 2 * coded coefficient */
    double halfnormal;  /* half-normal quantile of its rank by |effect| */
    char chain[160];    /* "AD = HJ" */
} sr_doe_effect;
sr_status sr_doe_effects(const sr_doe_design *d, const double *y, sr_doe_effect **effects,
                         size_t *neffects, sr_error *err);
/* Table 5.2: the term indices of a fit ordered by increasing P-value and by
 * decreasing |beta| (p indices each). */
void sr_doe_rank(const sr_doe_fit *f, size_t *by_p, size_t *by_beta);

/* ---- running a design (doe_runner.c) ---- */
/* Evaluate one design point given its natural factor values. Called from
 * worker threads concurrently: must be thread-safe. On failure fill err. */
typedef sr_status (*sr_doe_eval_fn)(void *ctx, size_t index, const double *natural, double *y,
                                    sr_error *err);
/* ---- steepest descent (doe_descent.c) ---- */
/* Table 5.4's rule (Montgomery, method of steepest ascent): the factor whose
 * linear coded coefficient is largest in magnitude moves `step` coded units
 * against its gradient; every other factor moves in proportion to its
 * coefficient: dx_j = -step * b_j / |b_key|. Returned as natural increments
 * (dx_j * h_j) and the key factor's index. b: k coded linear coefficients. */
void sr_doe_descent_increments(const sr_doe_factors *fs, const double *b, double step,
                               double *dnat, size_t *key);

/* Phase 1 (section 5.3.2) on any evaluator (doe_descent.c): per sequence,
 * a two-level design of resolution >= IV (sr_doe_default_fraction) over the
 * factors' half-ranges around the centre, its linear model, then steps
 * centre + m dx (m = 0, 1, ...) evaluated in batches of `threads` until the
 * response stops improving (or fails, or a factor would change sign, or
 * max_steps); the best step is the next centre. */
#define SR_DOE_MAX_SEQUENCES 32
typedef struct sr_doe_descent_step {
    int seq, step;
    double x[SR_DOE_MAX_FACTORS];  /* natural */
    double y;
} sr_doe_descent_step;
typedef struct sr_doe_descent_seq {
    double centre[SR_DOE_MAX_FACTORS];
    double b[SR_DOE_MAX_FACTORS];   /* linear coded coefficients */
    double dnat[SR_DOE_MAX_FACTORS];
    size_t key;
    double r2;
    int best_step;
    double best;
    char halt[200];                 /* why the path ended before improving no more
                                       ("infeasible at step 7: ..."), "" otherwise */
} sr_doe_descent_seq;
typedef struct sr_doe_descent {
    size_t nsteps;
    sr_doe_descent_step *steps;
    int nseq;
    sr_doe_descent_seq seq[SR_DOE_MAX_SEQUENCES];
    double centre[SR_DOE_MAX_FACTORS];   /* the final centre */
} sr_doe_descent;
sr_status sr_doe_descent_run(const sr_doe_factors *fs, sr_doe_eval_fn fn, void *ctx, int threads,
                             int sequences, int max_steps, sr_doe_descent *out, sr_error *err);
/* Feasibility of a natural point (issue 17 item 3): true when it may be
 * evaluated; otherwise false with the reason in why (len bytes). */
typedef bool (*sr_doe_feasible_fn)(void *ctx, const double *natural, char *why, size_t len);
/* sr_doe_descent_run with a constraint: a path step that is not feasible
 * ends the sequence there (it is not evaluated; seq.halt says why).
 * feasible NULL: no constraint. */
sr_status sr_doe_descent_run_feasible(const sr_doe_factors *fs, sr_doe_eval_fn fn, void *ctx,
                                      sr_doe_feasible_fn feasible, void *fctx, int threads,
                                      int sequences, int max_steps, sr_doe_descent *out, sr_error *err);
void sr_doe_descent_free(sr_doe_descent *d);
/* The default p of a 2^(k-p): the smallest design with at least 2k runs,
 * which keeps resolution >= IV (2^(4-1), 2^(5-1), ..., 2^(9-4)). */
size_t sr_doe_default_fraction(size_t k);

/* ---- response from a channel (doe_response.c) ---- */
typedef enum { SR_DOE_RMS, SR_DOE_PEAK99, SR_DOE_MEAN, SR_DOE_STD } sr_doe_metric;
typedef struct sr_doe_response {
    char channel[64];        /* "Azb" */
    sr_doe_metric metric;
    bool smooth_spikes;      /* section 5.2's single-point spike removal */
    double spike_threshold;  /* robust sigmas of the second difference */
} sr_doe_response;
#define SR_DOE_SPIKE_THRESHOLD_DEFAULT 8.0
/* "Azb", "Azb:rms", "Dll:peak99", "phi_pc:mean", "Azs:std". */
sr_status sr_doe_response_parse(const char *spec, sr_doe_response *r, sr_error *err);
const char *sr_doe_metric_name(sr_doe_metric m);
/* The section 5.2 macro: a sample that is a local extremum standing out from
 * the mean of its two neighbours by more than `threshold` robust standard
 * deviations (1.4826 MAD) of that second difference is replaced by that mean.
 * Multi-sample features (bottoming) are left intact. Returns spikes removed. */
size_t sr_doe_smooth_spikes(double *x, size_t n, double threshold);
/* The metric of x (n samples); smoothing applied to a copy when asked. */
sr_status sr_doe_metric_value(const sr_doe_response *r, const double *x, size_t n, double *out,
                              sr_error *err);

typedef struct sr_doe_outcome {
    double y;              /* NaN when failed */
    sr_status status;
    char message[1024];    /* the run's error message when failed */
    double seconds;        /* wall time of the run */
} sr_doe_outcome;
/* Run every point on `threads` pthreads (>= 1), progress through core
 * sr_progress. A failed point is logged with its index and natural values and
 * the study continues. out: n outcomes. Returns SR_OK unless the machinery
 * itself failed; *nfailed counts failed points. */
sr_status sr_doe_run(const sr_doe_design *d, const sr_doe_factors *fs, sr_doe_eval_fn fn,
                     void *ctx, int threads, sr_doe_outcome *out, size_t *nfailed,
                     sr_error *err);

#endif
