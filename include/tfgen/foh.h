/* foh.h: response to a sampled input that is linear between samples, exact at the samples. */
#ifndef TFGEN_FOH_H
#define TFGEN_FOH_H

#include <stddef.h>

#include "tfgen/lti.h"

/*
 * The response of x' = A x + b u, y = C x + d u from rest at the first
 * sample's time to an input u that is linear between the samples (t_k,
 * u_k) (first-order hold).  With h = t_(k+1) - t_k the exponential of the
 * augmented matrix (Franklin, Powell & Workman, "Digital Control of Dynamic
 * Systems", section 6.3.2)
 *
 *   expm([[A h, b h, 0], [0, 0, 1], [0, 0, 0]]) = [[Phi, g1, g2], [0, 1, 1], [0, 0, 1]]
 *
 * gives x_(k+1) = Phi x_k + g1 u_k + g2 (u_(k+1) - u_k) exactly (tf_expm,
 * scaling and squaring).  One exponential serves every step of the same
 * length: the last TF_FOH_CACHE distinct steps are kept.  Steps that differ
 * from a kept one h_c by |h - h_c| max(|A_b|_1, 1/h_c) <= TF_FOH_STEP_TOL
 * (A_b the balanced A, below)
 * (the rounding of decimal time stamps: 0.001 s steps read from a file
 * differ in their last bits) reuse it and add the first-order correction
 * (h - h_c) x'(t_k + h_c), whose neglected second-order term is below
 * 1e-16 relative: exact to rounding, and a uniform signal costs one
 * exponential.  The input slope (u_(k+1) - u_k)/h is kept exact.
 *
 * The response is computed in blocks of samples, so that a caller who only
 * wants metrics (iso2631.h) keeps memory independent of the signal's
 * length.  The first sample ever passed sets x = 0 (rest); a unit step is
 * the signal u = 1 from t = 0.
 *
 * The exponential is taken of the balanced matrix (LAPACKE_dgebal, exact
 * powers of 2): a stiff model with filters (|A|_1 3e7 for the seated body
 * on a cushion with three Wk filters) otherwise loses up to 1e-9 of the
 * outputs' peaks in Phi's small entries.
 *
 * Two paths compute the same recursion.  The dense one propagates x by
 * Phi, n^2 operations a sample.  The modal one, used when it is verified,
 * propagates the modal coordinates z = V^-1 D^-1 x of the balanced
 * A_b = D^-1 A D = V diag(lambda) V^-1 (LAPACKE_dgeev), one complex scalar
 * recursion per real eigenvalue or conjugate pair,
 * z+ = e^(lambda h) z + beta h (phi1(lambda h) u_k + phi2(lambda h) du),
 * O(n p) a sample (the outputs of 256 samples as one matrix product).  It
 * is taken only when the eigenvector matrix is well conditioned
 * (reciprocal condition number from zgecon above TF_FOH_MODAL_RCOND) and,
 * at the first step length, the modal Phi, g1 and g2 agree with the dense
 * exponential's to TF_FOH_MODAL_TOL of their largest entry (in balanced
 * coordinates); otherwise (a defective or nearly defective A, such as a
 * floating body's double eigenvalue at 0) the dense path is used.
 *
 * The modal path also needs every mode to move within the first step:
 * |lambda| h >= TF_FOH_SLOW_MODE.  Over times short beside 1/|lambda| the
 * modal states grow as beta t while the output they make up (a quasi-static
 * displacement, t^2/2m) is of order lambda t smaller, so each state's
 * rounding reaches the output amplified by about 1/(|lambda| h): a 2 kg
 * mass on 3e-18 N/m and 1e-9 N s/m (modes at 1.2e-9 rad/s) stepped at
 * 0.01 s came out 3e-7 of its peak off on the modal path, 1e-15 on the
 * dense one.  Below 1e-4 that amplification would exceed 1e-12 of the
 * peaks; such a model, or a first step that short (1e-6 s beside a
 * weighting's 0.4 Hz band limit), takes the dense path.
 *
 * A floating model (no link to ground) carries undamped rigid-body modes
 * that rounding excites as it does in any propagation by Phi; timeresp.h
 * separates them for the impulse and sine reports, this module does not.
 */
#define TF_FOH_CACHE       4
#define TF_FOH_STEP_TOL    1e-8
#define TF_FOH_MODAL_RCOND 1e-6
#define TF_FOH_MODAL_TOL   1e-12
#define TF_FOH_SLOW_MODE   1e-4

typedef struct tf_foh tf_foh;

/* A simulation of sys (copied: sys may be freed after), at rest.  Free with
 * tf_foh_free. */
int tf_foh_alloc(const tf_lti *sys, tf_foh **out, char *err);

/* The same, always on the dense path (the reference for the modal one). */
int tf_foh_alloc_dense(const tf_lti *sys, tf_foh **out, char *err);

/* "modal" or "dense": the path the simulation is on (the modal path is
 * confirmed or abandoned at the first step). */
const char *tf_foh_method_name(const tf_foh *w);

/* Frees a simulation; NULL is a no-op. */
void tf_foh_free(tf_foh *w);

/* Back to rest before any sample (the cache of exponentials is kept). */
void tf_foh_reset(tf_foh *w);

/*
 * Advances through the n samples (t[i] s, u[i]), continuing from the last
 * sample of the previous call, and writes the outputs at those samples to
 * y[i * p + k] (p outputs of the system).  TF_EINPUT when a time is not
 * after the previous one or a value is not finite; TF_ENUMERIC when the
 * state overflows.
 */
int tf_foh_run(tf_foh *w, const double *t, const double *u, size_t n, double *y, char *err);

/* The number of distinct step lengths computed so far (a matrix
 * exponential each on the dense path, and one for the modal path's
 * verification). */
size_t tf_foh_exponentials(const tf_foh *w);

/* The number of outputs p of the simulated system. */
size_t tf_foh_outputs(const tf_foh *w);

#endif
