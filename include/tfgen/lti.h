/* lti.h: a general single-input state space (A, b, C, d), its frequency response and its poles. */
#ifndef TFGEN_LTI_H
#define TFGEN_LTI_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/freqresp.h"
#include "tfgen/ss.h"

/*
 * x' = A x + b u,  y = C x + d u: one input, p outputs, n states (n may be
 * 0 for a pure gain).  All matrices are column-major, as LAPACK expects:
 * A is n x n (a[i + j n]), C is p x n (c[i + j p]); b has n entries and d
 * has p.  This is the form every signal, spectrum and weighting module
 * works on; tf_lti_from_ss makes one from a model's state space, and
 * tf_weighting_series (weighting.h) appends ISO 2631-1 filters to it.
 */
typedef struct tf_lti {
    size_t n; /* states */
    size_t p; /* outputs */
    double *a, *b, *c, *d;
} tf_lti;

/* Allocates a system with n states and p >= 1 outputs, all entries 0.  The
 * caller frees it with tf_lti_free. */
int tf_lti_alloc(size_t n, size_t p, tf_lti **out, char *err);

/* Frees a system; NULL is a no-op. */
void tf_lti_free(tf_lti *s);

/* A deep copy of s, freed by the caller with tf_lti_free. */
int tf_lti_copy(const tf_lti *s, tf_lti **out, char *err);

/*
 * The outputs of a model's state space ss (force input, displacement rows of
 * C) as quantity q: TF_DISP keeps C; TF_VEL is C A (the velocity states);
 * TF_ACC is C A^2 with the feedthrough d = C A b, which for the forced mass
 * is its 1/m (the force accelerates it at once).  Derivatives are exact
 * because the displacement rows have C b = 0 (checked: TF_EINPUT
 * otherwise, since the derivative of u would be needed).
 */
int tf_lti_from_ss(const tf_ss *ss, tf_quantity q, tf_lti **out, char *err);

/* A frequency-response workspace for one system: a dense complex LU
 * (LAPACKE_zgesv) per frequency, sized once.  Free with tf_lti_freq_free. */
typedef struct tf_lti_freq tf_lti_freq;

int tf_lti_freq_alloc(const tf_lti *s, tf_lti_freq **out, char *err);
void tf_lti_freq_free(tf_lti_freq *w);

/* H(s) = C (sI - A)^-1 b + d for all p outputs into h[0..p) at the complex
 * frequency s (rad/s; s = j 2 pi f on the axis).  TF_ENUMERIC when s is at a
 * pole (singular solve).  The workspace keeps a copy of the system, so s may
 * be freed first. */
int tf_lti_freq_eval(tf_lti_freq *w, double complex s, double complex *h, char *err);

/* The n eigenvalues of A (LAPACKE_dgeev) into poles[0..n); the caller sizes
 * poles to s->n entries. */
int tf_lti_poles(const tf_lti *s, double complex *poles, char *err);

/* The 1-norm of A (largest column sum), 0 for n = 0. */
double tf_lti_norm1(const tf_lti *s);

#endif
