/* spectrum.h: stationary random input given by a PSD: response PSDs and r.m.s. values. */
#ifndef TFGEN_SPECTRUM_H
#define TFGEN_SPECTRUM_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/drive.h"
#include "tfgen/lti.h"
#include "tfgen/model.h"
#include "tfgen/quantity.h"
#include "tfgen/ss.h"
#include "tfgen/weighting.h"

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

/* A pole with |Re p| at most this much of |p| is undamped (on the
 * frequency axis): eig's rounding leaves an undamped pole's real part
 * about 1e-16 |A| off the axis, some 1e-13 of |p| for the lowest mode of a
 * chain of 1 kg and 3000 N/m, and a damping ratio of 1e-9 (a peak 5e8
 * times the static response) is no physical model's. */
#define TF_SPECTRUM_UNDAMPED 1e-9

/* Intervals the adaptive integration may use before it gives up. */
#define TF_SPECTRUM_MAX_INTERVALS 20000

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
 * its total; TF_ENUMERIC after TF_SPECTRUM_MAX_INTERVALS.  TF_EINPUT, before
 * any evaluation, for a pole inside the range on the frequency axis
 * (TF_SPECTRUM_UNDAMPED): the mean square is then infinite, unless the
 * input does not excite that mode, which the poles alone cannot tell.
 */
int tf_spectrum_ms(const tf_psd *psd, tf_resp_fn fn, void *ctx, size_t p,
                   const double complex *poles, size_t npoles, double rtol, double *ms, char *err);

/* The same for the outputs of a system: its poles from tf_lti_poles and its
 * response from a dense LU (tf_lti_freq). */
int tf_spectrum_lti_ms(const tf_psd *psd, const tf_lti *s, double *ms, char *err);

/*
 * The channels of a spectrum (channels.h) through the sparse second-order
 * solves, for models whose dense response, a complex LU of the cascaded
 * state space at every integration node, costs O(n^3) a frequency: the
 * input first when it is a motion (its acceleration, 1 per m/s^2), then
 * the p outputs in quantity q, and, when w is not TF_WEIGHT_NONE, the same
 * channels again times the weighting's exact value (tf_weighting_eval).
 * Every value is certified as the Bode's are (tf_sparse_eval,
 * tf_driveresp_eval: within TF_SPARSE_ACCEPT) or the frequency is refused
 * with TF_ENUMERIC.  A response whose solve is below 1e-308 (DBL_MIN, the
 * displacement of a force model or the drive's output: the far end of a
 * long chain at high frequency, where a double keeps fewer bits the smaller
 * it is) is taken as exactly 0: its square, the PSD's factor, is below a
 * double's range (under 1e-580 even times w^4 up to 10^6 Hz), so it adds
 * nothing a mean square could show; such values are counted
 * (tf_spectrum_sparse_tiny).  The workspace keeps the poles that
 * start the integration (tf_spectrum_ms): the model's (force) or the held
 * body's (motion), from the dense eig of tf_zpk_poles, which stays the one
 * dense step (TF_DENSE_MAX_MASSES), and the weighting's.  Free with
 * tf_spectrum_sparse_free.
 */
typedef struct tf_spectrum_sparse tf_spectrum_sparse;

/* For a force on model m measured at the p masses out[0..p) (no input
 * channel); ss, the same model's state space, gives the poles and is not
 * kept.  Errors of tf_sparse_alloc and tf_zpk_poles. */
int tf_spectrum_sparse_alloc(const tf_model *m, const size_t *out, size_t p, const tf_ss *ss,
                             tf_quantity q, tf_weighting w, tf_spectrum_sparse **ws, char *err);

/* For a drive's outputs (drive.h: any input, any outputs), which d must
 * outlive the workspace; d's dense state spaces give the poles (TF_EINPUT
 * without them). */
int tf_spectrum_sparse_alloc_drive(const tf_drive *d, tf_quantity q, tf_weighting w,
                                   tf_spectrum_sparse **ws, char *err);
void tf_spectrum_sparse_free(tf_spectrum_sparse *ws);

/* The tf_resp_fn of a workspace (ctx): every channel at f_hz into
 * h[0..tf_spectrum_sparse_channels). */
int tf_spectrum_sparse_fn(void *ctx, double f_hz, double complex *h, char *err);

/* The number of channels (outputs of the tf_resp_fn), with the weighted
 * ones. */
size_t tf_spectrum_sparse_channels(const tf_spectrum_sparse *ws);

/* Values of channel k taken as 0 below 1e-308 so far, and the lowest
 * frequency (Hz) of them into *f_hz when there is one. */
size_t tf_spectrum_sparse_tiny(const tf_spectrum_sparse *ws, size_t k, double *f_hz);

/* The mean squares of every channel into ms[0..channels): tf_spectrum_ms
 * with the workspace's poles, to TF_SPECTRUM_RTOL. */
int tf_spectrum_sparse_ms(const tf_psd *psd, tf_spectrum_sparse *ws, double *ms, char *err);

#endif
