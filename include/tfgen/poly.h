/* poly.h: real polynomials from their roots, evaluation, and their printed forms. */
#ifndef TFGEN_POLY_H
#define TFGEN_POLY_H

#include <complex.h>
#include <stddef.h>

/*
 * Coefficient order for the whole project: descending powers.  A polynomial
 * of degree d is held in coef[0..d], coef[0] s^d + coef[1] s^(d-1) + ... +
 * coef[d].
 */

/*
 * Expands lead * prod_i (s - roots[i]) into coef[0..n] (descending powers).
 * The roots must be real or come in conjugate pairs (in any order); each
 * pair is multiplied as the real quadratic s^2 - 2 Re(r) s + |r|^2, so the
 * arithmetic stays real and a polynomial with all roots in the left half
 * plane is formed without cancellation.  Roots that are exactly 0 are
 * applied last as a shift, so the low coefficients they produce are
 * exactly +0.0 (the form ends in exactly s^k).  A root with a nonzero
 * imaginary part is paired with the unpaired root nearest its conjugate;
 * TF_EINPUT (with a message in err, which may be NULL) when that partner is
 * missing or farther than TF_POLY_CONJ_TOL relative to |r|; TF_ENUMERIC
 * when a coefficient (or one it is made from) is not a normal double:
 * beyond 1.8e308, or nonzero below 2.2e-308, where its digits are gone
 * (exact zeros are kept).  coef is caller-owned, n + 1 doubles.
 */
int tf_poly_from_roots(const double complex *roots, size_t n, double lead, double *coef, char *err);

/* How far (relative to |r|) the partner of a complex root may be from its
 * conjugate: eigenvalue routines return exact conjugates, and anything
 * beyond rounding means the roots are not those of a real polynomial. */
#define TF_POLY_CONJ_TOL 1e-10

/* Evaluates coef[0..deg] (descending) at complex s by Horner's rule. */
double complex tf_poly_eval(const double *coef, size_t deg, double complex s);

#endif
