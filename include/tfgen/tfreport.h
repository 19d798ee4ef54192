/* tfreport.h: the transfer-function reports: poles, zeros, zpk, coefficients, the paper check. */
#ifndef TFGEN_TFREPORT_H
#define TFGEN_TFREPORT_H

#include <stdio.h>

#include "tfgen/model.h"
#include "tfgen/paper.h"
#include "tfgen/report.h"
#include "tfgen/ss.h"
#include "tfgen/zpk.h"

/*
 * Each report writes one table (or, for --tf in text, the printed forms) to
 * fp, which it does not own, and returns a status.  names[k] is the name of
 * output k of the zpk (z->p of them); source names the model in notes.
 */

/* How --tf prints in the text format. */
typedef enum {
    TF_STYLE_PAPER,  /* 0.067 s^22 + 1148 s^21 + ... + 3 x 10^45 s^2 */
    TF_STYLE_MATLAB, /* num = [...]; den = [...]; (MATLAB/Octave) */
    TF_STYLE_LATEX   /* \[ H_{\mathrm{seat}}(s) = \frac{...}{...} \] */
} tf_tf_style;

/* Parses "paper", "matlab" or "latex". */
int tf_tfreport_style_parse(const char *name, tf_tf_style *style);

/*
 * --poles: one row per pole, sorted by frequency, columns re, im, wn_rad_s,
 * f_hz, zeta, tau_s (MATLAB's damp: wn = |p|, zeta = -Re p / |p|,
 * tau = -1 / Re p).  Poles at exactly 0 have zeta and tau missing (and a
 * pole on the imaginary axis has tau missing); a note says why they are 0.
 */
int tf_tfreport_poles(FILE *fp, tf_format fmt, const tf_zpk *z, const char *source, char *err);

/* --zeros: columns output, re, im; notes give each output's relative degree. */
int tf_tfreport_zeros(FILE *fp, tf_format fmt, const tf_zpk *z, const char *const *names,
                      const char *source, char *err);

/* --zpk: columns output, kind (gain, zero or pole), re, im: each output's
 * gain, then its zeros, then the poles. */
int tf_tfreport_zpk(FILE *fp, tf_format fmt, const tf_zpk *z, const char *const *names,
                    const char *source, char *err);

/* The coefficient forms of every output of a zpk z and their self-check
 * (tf_zpk_coeffs, tf_zpk_coeff_error): num[k] (z->n_zero[k] + 1
 * coefficients), den (z->n + 1), descending powers, and maxrel[k], the
 * largest relative error of output k's coefficient form against the
 * state-space response over nf frequencies. */
typedef struct {
    const double *const *num;
    const double *den;
    const double *maxrel;
    size_t nf;
} tf_tf_forms;

/*
 * --tf: the coefficient forms f of z.  Text prints in `style` with
 * `digits` significant digits; tsv, csv and json print columns output,
 * part (num or den), power, coeff at full precision.
 */
int tf_tfreport_tf(FILE *fp, tf_format fmt, tf_tf_style style, int digits, const tf_zpk *z,
                   const tf_tf_forms *f, const char *const *names, const char *source, char *err);

/*
 * --check-paper: the check c (tf_paper_check_model of model m) as a table:
 * columns figure, output, part, power, printed (as printed), computed,
 * status (match, round-off, differ).  summary (len bytes) receives "137
 * coefficients: 131 match, 6 round-off in the paper, 0 differ".
 */
int tf_tfreport_check_paper(FILE *fp, tf_format fmt, const tf_model *m, const tf_paper_check *c,
                            char *summary, size_t len, char *err);

#endif
