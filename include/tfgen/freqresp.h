/* freqresp.h: frequency response of a state space on a grid, and its Bode form. */
#ifndef TFGEN_FREQRESP_H
#define TFGEN_FREQRESP_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/quantity.h"
#include "tfgen/ss.h"

/* How a response is evaluated at one frequency. */
typedef enum {
    TF_FREQ_HESS, /* Hessenberg form once, O(n^2) solves per frequency (Laub 1981),
                     refined in original coordinates to componentwise accuracy */
    TF_FREQ_LU    /* dense complex LU per frequency (LAPACKE_zgesv): the test oracle */
} tf_freq_method;

/* The grid's largest size: --points beyond it is refused, not allocated. */
#define TF_MAX_POINTS 100000000u

/* A workspace for one state space and one method, sized once; it holds no
 * pointer into ss, so ss may be freed first.  Free with tf_freqresp_free. */
typedef struct tf_freqresp tf_freqresp;

/* Allocates a workspace; for TF_FREQ_HESS this balances A (dgebal, scaling
 * only) and reduces it to upper Hessenberg form H = Q' A Q (dgehrd, dorghr). */
int tf_freqresp_alloc(const tf_ss *ss, tf_freq_method method, tf_freqresp **out, char *err);

/* Frees a workspace; NULL is a no-op. */
void tf_freqresp_free(tf_freqresp *w);

/* Evaluates the displacement responses H_k(jw) = c_k (jwI - A)^-1 b of all p
 * outputs at w rad/s (w > 0) into h[0..p).  TF_ENUMERIC when jw is at a pole
 * (the solve's smallest pivot below TF_POLE_TOL of its scale, where the
 * result would carry a relative error above about 1e-3), and when a
 * response lies outside the range of a double (below about -5840 dB or
 * overflowing).  For TF_FREQ_HESS every value returned is componentwise
 * accurate at any frequency: the eigenvalues at 0 of a model's state space
 * (tf_ss_build) are deflated exactly where they dominate, and far above
 * the model's frequencies the Markov series with its own error bound
 * replaces the solve (freqresp.c). */
int tf_freqresp_eval(tf_freqresp *w, double omega, double complex *h, char *err);

/* As tf_freqresp_eval for a TF_FREQ_HESS workspace, and also
 * g[0..p) = c_k (jwI - A)^-2 b, so that dH/dw = -j g (the slope of a gain):
 * from the doubled system ([A I; 0 A], [0; b], [c 0]), made on the first
 * call, with the same deflation and series as H. */
int tf_freqresp_eval_deriv(tf_freqresp *w, double omega, double complex *h, double complex *g,
                           char *err);

/* Evaluates at nf frequencies omega[0..nf) into h (nf x p, h[i * p + k]). */
int tf_freqresp_sweep(tf_freqresp *w, const double *omega, size_t nf, double complex *h, char *err);

/* The order (2, 1 or 0) of the pole at 0 of output k's response: how much
 * of the state space's motion at 0 (rigid-body and damper-only) its row
 * sees.  A row that cancels over every part (a relative motion within a
 * floating body) sees none: exactly 0, not to rounding. */
int tf_freqresp_origin_order(const tf_freqresp *w, size_t k);

/* Number of outputs p and states n of the workspace's state space. */
size_t tf_freqresp_outputs(const tf_freqresp *w);
size_t tf_freqresp_states(const tf_freqresp *w);

/* Fills f[0..npts) with npts frequencies from fmin to fmax, equally spaced
 * in log frequency with both ends exact (MATLAB's logspace); npts = 1 gives
 * fmax alone, as logspace does.  TF_EINPUT for fmin <= 0, fmax < fmin,
 * non-finite ends, or npts = 0 or above TF_MAX_POINTS; the message names
 * the quantities in Hz ("fmax 10 Hz is below fmin 100 Hz"): the grid
 * itself works in any unit, and a caller in another unit checks its range
 * first. */
int tf_freqresp_grid(double fmin, double fmax, size_t npts, double *f, char *err);

/* Points from to from + n - 1 of that grid into f[0..n), the very values
 * tf_freqresp_grid gives there: a long grid can be made a block at a time.
 * The errors of tf_freqresp_grid, and TF_EINPUT for a part beyond npts. */
int tf_freqresp_grid_part(double fmin, double fmax, size_t npts, size_t from, size_t n, double *f,
                          char *err);

/* Multiplies a displacement response at w rad/s by jw (TF_VEL) or -w^2 (TF_ACC). */
double complex tf_freqresp_quantity(double complex h, double omega, tf_quantity q);

/* Gain in dB of a response (20 log10 |h|). */
double tf_freqresp_db(double complex h);

/*
 * Unwraps the phases raw[0..n) (degrees, any branch) in place into a curve
 * without 360-degree jumps.  When ref is not NULL it is a continuous
 * reference phase (degrees) at the same points, accurate to well under
 * 180 degrees, and each phase is put on the branch nearest to it: this is
 * how the low-frequency asymptote anchors the curve and how coarse grids
 * across sharp resonances stay continuous.  Without ref, consecutive points
 * are joined on the nearest branch and the first stays in (-180, 180].
 * A NaN (a table's empty cell) stays NaN and is passed over: the points on
 * either side of it are joined as consecutive ones.
 */
void tf_freqresp_unwrap(double *phase, const double *ref, size_t n);

#endif
