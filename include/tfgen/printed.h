/* printed.h: the paper's printed transfer functions as evaluable polynomials, and --paper-peaks. */
#ifndef TFGEN_PRINTED_H
#define TFGEN_PRINTED_H

#include <complex.h>
#include <stddef.h>
#include <stdio.h>

#include "tfgen/model.h"
#include "tfgen/paper.h"
#include "tfgen/peaks.h"
#include "tfgen/ss.h"

/*
 * A printed transfer function N(s) / D(s) of one output, with exactly the
 * coefficients the paper prints (descending powers, poly.h's order), the
 * denominator's 2.8e34 s + 5e34 included: the point is to see what those
 * printed forms carry.  Powers the paper does not print are 0.
 */
typedef struct tf_printed tf_printed;

/* Builds the printed form of the output named name from the table; *out
 * is NULL (and TF_OK returned) when the paper prints none for it.  Free
 * with tf_printed_free. */
int tf_printed_from_paper(const tf_paper *pp, const char *name, tf_printed **out, char *err);

void tf_printed_free(tf_printed *t);

/* The figure number (21, 22, 23) and the degrees and coefficients. */
int tf_printed_figure(const tf_printed *t);
size_t tf_printed_degree(const tf_printed *t, int den);
const double *tf_printed_coef(const tf_printed *t, int den);

/*
 * N(jw) / D(jw) (displacement per unit force, as printed).  Both are
 * evaluated by Horner's rule in long double complex arithmetic, on the
 * reversed polynomial in 1/s when |s| > 1 so that no power of s overflows.
 * When dlog is not NULL it receives s d ln(N/D) / ds, whose real part is
 * the slope d ln|H| / d ln w.
 */
double complex tf_printed_eval(const tf_printed *t, double omega, double complex *dlog);

/* The roots of the printed denominator into root[0..deg) (companion
 * matrix, LAPACKE_dgeevx with balancing, as MATLAB's roots). */
int tf_printed_den_roots(const tf_printed *t, double complex *root, char *err);

/* A gain function (peaks.h) for ctx = a tf_printed_gain_ctx: output k is
 * pt[k] for the quantity q. */
typedef struct {
    const tf_printed *const *pt;
    tf_quantity q;
} tf_printed_gain_ctx;

int tf_printed_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err);

/*
 * The --paper-peaks table: per output of ss that the paper prints, the
 * peaks of the model (source "model") and of the printed form ("printed"),
 * refined alike, on one grid (the peaks grid with detail around the
 * model's poles and the printed denominator's roots).  Columns: output,
 * source, f_hz, mag_db, w_rad_s, max_dev_db (the largest |gain difference|
 * of printed and model over the grid, on printed rows), max_dev_f_hz (where),
 * den_rhp_roots and den_max_re (the printed denominator's roots in the
 * closed right half plane and the largest real part).  A source without a
 * peak gets a row with f_hz and mag_db missing.  TF_EINPUT when no output
 * has a printed form.
 */
int tf_printed_report(FILE *fp, const tf_model *m, const tf_ss *ss, const tf_paper *pp,
                      const tf_peaks_opts *o, char *err);

#endif
