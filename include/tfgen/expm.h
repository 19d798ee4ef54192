/* expm.h: the matrix exponential by scaling and squaring with Pade approximants. */
#ifndef TFGEN_EXPM_H
#define TFGEN_EXPM_H

#include <stddef.h>

/*
 * e^(tA) for a real n x n matrix A (column-major), by the scaling and
 * squaring algorithm of Higham (2005), "The scaling and squaring method for
 * the matrix exponential revisited", SIAM J. Matrix Anal. Appl. 26(4),
 * Algorithm 2.3: the [m/m] Pade approximant with m in {3, 5, 7, 9, 13}
 * chosen from the 1-norm of tA, scaled by 2^-s for m = 13 and squared s
 * times.  The Pade denominator is solved with LAPACKE_dgesv.
 *
 * A workspace holds everything one evaluation needs, sized once for n, so
 * repeated evaluations allocate nothing.  Free it with tf_expm_free.
 */
typedef struct tf_expm tf_expm;

/* Allocates a workspace for n x n matrices (n >= 1). */
int tf_expm_alloc(size_t n, tf_expm **out, char *err);

/* Frees a workspace; NULL is a no-op. */
void tf_expm_free(tf_expm *w);

/*
 * Writes e^(tA) into e (n x n, column-major; e must not alias a).
 * TF_EINPUT when tA has a non-finite entry; TF_ENUMERIC when the Pade
 * denominator is singular or the result overflows (e then holds garbage).
 * When squarings is not NULL it receives s, the number of squarings used.
 */
int tf_expm_eval(tf_expm *w, const double *a, double t, double *e, unsigned *squarings, char *err);

#endif
