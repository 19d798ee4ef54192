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
 * missing or farther than TF_POLY_CONJ_TOL relative to |r|.  coef is
 * caller-owned, n + 1 doubles.
 */
int tf_poly_from_roots(const double complex *roots, size_t n, double lead, double *coef, char *err);

/* How far (relative to |r|) the partner of a complex root may be from its
 * conjugate: eigenvalue routines return exact conjugates, and anything
 * beyond rounding means the roots are not those of a real polynomial. */
#define TF_POLY_CONJ_TOL 1e-10

/* Evaluates coef[0..deg] (descending) at complex s by Horner's rule. */
double complex tf_poly_eval(const double *coef, size_t deg, double complex s);

/* Styles of a printed coefficient (tf_poly_format_coef). */
typedef enum {
    TF_POLY_TEXT,  /* "3.14", "7.3 x 10^6" (the paper's Figures 21-23) */
    TF_POLY_LATEX, /* "3.14", "7.3 \times 10^{6}" */
    TF_POLY_PLAIN  /* "7.3e+06": C/MATLAB/Octave number syntax */
} tf_poly_style;

/*
 * Formats |v| (the sign is the caller's: terms are joined by " + " or
 * " - ") with `digits` significant digits (1..17), trailing zeros of the
 * mantissa removed, into buf of len bytes; returns the length written.
 * TEXT and LATEX print plain decimals for 1e-3 <= |v| < 1e5 (0.067, 1148,
 * 17250, as MATLAB's short format and the paper do) and m x 10^e outside.
 */
int tf_poly_format_coef(double v, int digits, tf_poly_style style, char *buf, size_t len);

/*
 * Formats the polynomial coef[0..deg] in the variable "s" into buf (len
 * bytes): "0.067 s^22 + 1148 s^21 + ... + 3 x 10^45 s^2".  Exactly zero
 * coefficients are omitted, a coefficient of exactly 1 before a power of s
 * is not printed, and the last term shows the lowest power that is present.
 * LATEX writes s^{22} and \times; PLAIN writes "[c0 c1 ... cdeg]" (every
 * coefficient, MATLAB/Octave vector syntax).  Returns TF_OK, or TF_EINPUT
 * when buf is too small (then buf holds a truncated, NUL-terminated text).
 */
int tf_poly_format(const double *coef, size_t deg, int digits, tf_poly_style style, char *buf,
                   size_t len);

/* The buffer size tf_poly_format needs at most for degree deg and digits. */
size_t tf_poly_format_size(size_t deg, int digits);

#endif
