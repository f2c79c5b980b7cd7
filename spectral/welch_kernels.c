/* welch_kernels.c — the Welch engine's per-segment loops (welch_kernels.h).
 *
 * Why a file of its own: FFTW picks its SIMD codelets at run time, so the
 * loops around it must too, or the engine spends on two plain SSE2 loops
 * (the project builds for baseline x86-64) a third of what FFTW spends on
 * the transform. Each loop body is written once, inline, and compiled
 * twice: portable and, on x86-64 with GCC or clang, for AVX2 (no FMA: AVX2
 * does not imply it, and C11 mode keeps contraction off). Vectorising
 * these loops needs no reassociation (element-wise products, four fixed
 * partial sums), so both copies give the same bits. */
#include "welch_kernels.h"

#if (defined(__GNUC__) || defined(__clang__)) && defined(__x86_64__)
#define SR_WELCH_DISPATCH 1
#define SR_ALWAYS_INLINE static inline __attribute__((always_inline))
#else
#define SR_ALWAYS_INLINE static inline
#endif

SR_ALWAYS_INLINE double window_sum_body(const double *restrict x, const double *restrict win,
                                        double *restrict buf, size_t n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        buf[i] = x[i] * win[i];
        buf[i + 1] = x[i + 1] * win[i + 1];
        buf[i + 2] = x[i + 2] * win[i + 2];
        buf[i + 3] = x[i + 3] * win[i + 3];
        s0 += x[i];
        s1 += x[i + 1];
        s2 += x[i + 2];
        s3 += x[i + 3];
    }
    for (; i < n; i++) {
        buf[i] = x[i] * win[i];
        s0 += x[i];
    }
    return (s0 + s1) + (s2 + s3);
}

SR_ALWAYS_INLINE void square_add_body(double *restrict sq, const double *const *spec, size_t nb,
                                      size_t lo, size_t hi)
{
    if (nb == 4) {
        const double *restrict a = spec[0], *restrict b = spec[1];
        const double *restrict c = spec[2], *restrict d = spec[3];
        for (size_t i = lo; i < hi; i++)
            sq[i] += (a[i] * a[i] + b[i] * b[i]) + (c[i] * c[i] + d[i] * d[i]);
        return;
    }
    for (size_t m = 0; m < nb; m++) {
        const double *restrict a = spec[m];
        for (size_t i = lo; i < hi; i++)
            sq[i] += a[i] * a[i];
    }
}

#ifdef SR_WELCH_DISPATCH
__attribute__((target("avx2"))) static double window_sum_avx2(const double *x, const double *win,
                                                              double *buf, size_t n)
{
    return window_sum_body(x, win, buf, n);
}

__attribute__((target("avx2"))) static void square_add_avx2(double *sq, const double *const *spec,
                                                            size_t nb, size_t lo, size_t hi)
{
    square_add_body(sq, spec, nb, lo, hi);
}

static int have_avx2(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2");
}
#endif

double sr_welch_window_sum(const double *x, const double *win, double *buf, size_t n)
{
#ifdef SR_WELCH_DISPATCH
    if (have_avx2())
        return window_sum_avx2(x, win, buf, n);
#endif
    return window_sum_body(x, win, buf, n);
}

void sr_welch_square_add(double *sq, const double *const *spec, size_t nb, size_t lo, size_t hi)
{
#ifdef SR_WELCH_DISPATCH
    if (have_avx2()) {
        square_add_avx2(sq, spec, nb, lo, hi);
        return;
    }
#endif
    square_add_body(sq, spec, nb, lo, hi);
}
