/* welch_kernels.h — the two inner loops of the Welch engine (spectral/welch.c)
 * that run once per segment besides the FFT: the window multiply fused with
 * the segment sum (for the constant detrend), and the |X|^2 accumulation.
 * Issue 16 asks the engine to run within 1.3x of FFTW alone; these loops are
 * the whole of the difference (bench/spectral_process.c). Both are written
 * so that no floating-point operation is reordered between CPUs: the
 * AVX2 copies (chosen at run time on x86-64) compute bit-identical results
 * to the portable ones (CONVENTIONS.md item 5, deterministic output). */
#ifndef SNOWRIDE_WELCH_KERNELS_H
#define SNOWRIDE_WELCH_KERNELS_H

#include <stddef.h>

/* Segments transformed between two passes over the accumulator. */
#define SR_WELCH_BATCH 4

/* buf[i] = x[i]*win[i] for i < n; returns sum x[i], added in four fixed
 * partial sums ((s0 + s1) + (s2 + s3), s_r over i = r mod 4). */
double sr_welch_window_sum(const double *x, const double *win, double *buf, size_t n);

/* sq[i] += sum_b spec[b][i]^2 for lo <= i < hi, over nb (1..SR_WELCH_BATCH)
 * spectra viewed as interleaved (re, im) doubles: a batch of four is added
 * as (a^2 + b^2) + (c^2 + d^2), fewer one at a time. */
void sr_welch_square_add(double *sq, const double *const *spec, size_t nb, size_t lo, size_t hi);

#endif
