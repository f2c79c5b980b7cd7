/* doe_model.c — polynomial response-surface models in coded variables: the
 * linear, linear + two-factor interaction, quadratic and cubic models the
 * seed fitted with Design-Expert (section 5.3.2: "fitting either a linear,
 * linear with interactions, quadratic or cubic model, whichever fit best"). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "snowride/doe.h"

const char *sr_doe_model_name(sr_doe_model_kind m)
{
    switch (m) {
    case SR_DOE_LINEAR: return "linear";
    case SR_DOE_2FI: return "2fi";
    case SR_DOE_QUADRATIC: return "quadratic";
    case SR_DOE_CUBIC: return "cubic";
    }
    return "?";
}

sr_status sr_doe_model_parse(const char *s, sr_doe_model_kind *m, sr_error *err)
{
    for (int i = SR_DOE_LINEAR; i <= SR_DOE_CUBIC; i++)
        if (!strcmp(s, sr_doe_model_name((sr_doe_model_kind)i))) {
            *m = (sr_doe_model_kind)i;
            return SR_OK;
        }
    return sr_error_set(err, SR_E_INVALID, NULL, -1, -1,
                        "unknown model '%s' (expected linear, 2fi, quadratic or cubic)", s);
}

int sr_doe_term_order(const sr_doe_term *t, size_t k)
{
    int o = 0;
    for (size_t j = 0; j < k; j++)
        o += t->e[j];
    return o;
}

double sr_doe_term_eval(const sr_doe_term *t, size_t k, const double *x)
{
    double v = 1.0;
    for (size_t j = 0; j < k; j++)
        for (int e = 0; e < t->e[j]; e++)
            v *= x[j];
    return v;
}

const char *sr_doe_term_name(const sr_doe_term *t, size_t k, char *buf, size_t size)
{
    size_t o = 0;
    buf[0] = '\0';
    for (size_t j = 0; j < k && o + 4 < size; j++) {
        if (!t->e[j])
            continue;
        buf[o++] = sr_doe_letter(j);
        if (t->e[j] > 1) {
            buf[o++] = '^';
            buf[o++] = (char)('0' + t->e[j]);
        }
        buf[o] = '\0';
    }
    if (o == 0)
        snprintf(buf, size, "1");
    return buf;
}

const char *sr_doe_term_label(const sr_doe_term *t, const sr_doe_factors *fs, char *buf,
                              size_t size)
{
    size_t o = 0;
    buf[0] = '\0';
    for (size_t j = 0; j < fs->k; j++) {
        if (!t->e[j])
            continue;
        int w = t->e[j] > 1 ? snprintf(buf + o, size - o, "%s%s^%d", o ? "*" : "", fs->f[j].name,
                                       t->e[j])
                            : snprintf(buf + o, size - o, "%s%s", o ? "*" : "", fs->f[j].name);
        if (w < 0 || (size_t)w >= size - o)
            break;
        o += (size_t)w;
    }
    if (o == 0)
        snprintf(buf, size, "constant");
    return buf;
}

sr_status sr_doe_model_terms(sr_doe_model_kind m, size_t k, sr_doe_term **terms, size_t *nterms,
                             sr_error *err)
{
    if (k == 0 || k > SR_DOE_MAX_FACTORS)
        return sr_error_set(err, SR_E_INVALID, NULL, -1, -1, "model over %zu factors", k);
    size_t cap = 1 + k + k * k + k * k * k, n = 0;
    sr_doe_term *t = calloc(cap, sizeof *t);
    if (!t)
        return sr_error_set(err, SR_E_NOMEM, NULL, -1, -1, "model terms");
    n++; /* constant */
    for (size_t i = 0; i < k; i++)
        t[n++].e[i] = 1;
    if (m >= SR_DOE_2FI)
        for (size_t i = 0; i < k; i++)
            for (size_t j = i + 1; j < k; j++) {
                t[n].e[i] = 1;
                t[n++].e[j] = 1;
            }
    if (m >= SR_DOE_QUADRATIC)
        for (size_t i = 0; i < k; i++)
            t[n++].e[i] = 2;
    if (m >= SR_DOE_CUBIC) {
        for (size_t i = 0; i < k; i++)
            for (size_t j = i + 1; j < k; j++)
                for (size_t l = j + 1; l < k; l++) {
                    t[n].e[i] = t[n].e[j] = 1;
                    t[n++].e[l] = 1;
                }
        for (size_t i = 0; i < k; i++)
            for (size_t j = 0; j < k; j++)
                if (i != j) {
                    t[n].e[i] = 2;
                    t[n++].e[j] = 1;
                }
        for (size_t i = 0; i < k; i++)
            t[n++].e[i] = 3;
    }
    *terms = t;
    *nterms = n;
    return SR_OK;
}
