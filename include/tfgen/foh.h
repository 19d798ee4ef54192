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
 * from a kept one h_c by |h - h_c| max(|A|_1, 1/h_c) <= TF_FOH_STEP_TOL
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
 * A floating model (no link to ground) carries undamped rigid-body modes
 * that rounding excites as it does in any propagation by Phi; timeresp.h
 * separates them for the impulse and sine reports, this module does not.
 */
#define TF_FOH_CACHE    4
#define TF_FOH_STEP_TOL 1e-8

typedef struct tf_foh tf_foh;

/* A simulation of sys (copied: sys may be freed after), at rest.  Free with
 * tf_foh_free. */
int tf_foh_alloc(const tf_lti *sys, tf_foh **out, char *err);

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

/* The number of matrix exponentials computed so far. */
size_t tf_foh_exponentials(const tf_foh *w);

/* The number of outputs p of the simulated system. */
size_t tf_foh_outputs(const tf_foh *w);

#endif
