/* spectrum.h: stationary random input given by a PSD: response PSDs and r.m.s. values. */
#ifndef TFGEN_SPECTRUM_H
#define TFGEN_SPECTRUM_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/lti.h"

/*
 * An input power spectral density S(f) (unit^2/Hz) given at points
 * (f_i, S_i), f_i > 0 increasing, S_i > 0, joined by straight lines on
 * log-log axes (how test spectra are specified) and zero outside
 * [f_0, f_(n-1)]:  S(f) = S_i (f / f_i)^alpha_i on [f_i, f_(i+1)] with
 * alpha_i = ln(S_(i+1)/S_i) / ln(f_(i+1)/f_i).
 */
typedef struct tf_psd {
    size_t n;
    double *f, *s, *alpha; /* n, n, n - 1 */
} tf_psd;

/* A PSD from n >= 2 points (copied), checked as above (TF_EINPUT).  Free
 * with tf_psd_free. */
int tf_psd_alloc(const double *f, const double *s, size_t n, tf_psd **out, char *err);
void tf_psd_free(tf_psd *p);

/* S(f) in unit^2/Hz: 0 outside the points' range, the power law inside. */
double tf_psd_eval(const tf_psd *p, double f_hz);

/* The integral of S over its range, in closed form (the input's mean
 * square). */
double tf_psd_mean_square(const tf_psd *p);

/* A frequency response: the p complex responses H_k(j 2 pi f) at f_hz into
 * h[0..p); a status and message as every library function. */
typedef int (*tf_resp_fn)(void *ctx, double f_hz, double complex *h, char *err);

/* The tf_resp_fn of a tf_lti_freq workspace (ctx), for the functions below. */
int tf_lti_freq_fn(void *ctx, double f_hz, double complex *h, char *err);

/* Response PSDs |H_k(j 2 pi f_i)|^2 S(f_i) at nf frequencies into
 * out[i * p + k] (0 outside the PSD's range). */
int tf_spectrum_response(const tf_psd *psd, tf_resp_fn fn, void *ctx, size_t p, const double *f,
                         size_t nf, double *out, char *err);

/* The relative accuracy the mean squares are integrated to. */
#define TF_SPECTRUM_RTOL 1e-10

/* Intervals the adaptive integration may use before it gives up. */
#define TF_SPECTRUM_MAX_INTERVALS 20000

/* The largest system tf_spectrum_lti_ms is asked to integrate from the
 * command line (--psd): its response is a dense complex LU a frequency,
 * O(n^3), at every Gauss-Kronrod node; a 200-mass branched chain (400
 * states, 424 with the weighting --evaluate adds) took 67 s, 100
 * masses 5.4 s, and 500 masses would take hours. */
#define TF_SPECTRUM_MAX_STATES 440

/*
 * The mean squares ms[k] = integral of |H_k(j 2 pi f)|^2 S(f) df over the
 * PSD's range for the p outputs (r.m.s. = sqrt).  Globally adaptive
 * 15-point Gauss-Kronrod (the G7-K15 pair of QUADPACK's qk15) in ln f, on
 * which a power-law S is smooth, starting from the PSD's points and, for
 * each of the npoles poles inside the range, the resonance f_n = |p|/2 pi
 * and f_n -/+ 1 and 4 half-power half-widths |Re p|/2 pi, so that no peak
 * can fall between the first nodes.  The interval with the largest error
 * relative to its output's total is bisected until every output's
 * Kronrod-minus-Gauss estimate is below rtol (TF_SPECTRUM_RTOL when 0) of
 * its total; TF_ENUMERIC after TF_SPECTRUM_MAX_INTERVALS.
 */
int tf_spectrum_ms(const tf_psd *psd, tf_resp_fn fn, void *ctx, size_t p,
                   const double complex *poles, size_t npoles, double rtol, double *ms, char *err);

/* The same for the outputs of a system: its poles from tf_lti_poles and its
 * response from a dense LU (tf_lti_freq). */
int tf_spectrum_lti_ms(const tf_psd *psd, const tf_lti *s, double *ms, char *err);

#endif
