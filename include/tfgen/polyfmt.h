/* polyfmt.h: polynomials and coefficients as text, LaTeX or MATLAB/Octave vectors. */
#ifndef TFGEN_POLYFMT_H
#define TFGEN_POLYFMT_H

#include <stddef.h>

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
