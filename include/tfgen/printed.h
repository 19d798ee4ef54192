/* printed.h: the paper's printed transfer functions as evaluable polynomials, and --paper-peaks. */
#ifndef TFGEN_PRINTED_H
#define TFGEN_PRINTED_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/bode.h"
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
 * The model's peaks beside those of the printed forms: per output k of ss
 * that the paper prints (pt[k] not NULL; names[k] matched to the paper's
 * output names), the peaks of the model (peak[0][k], npeak[0][k]) and of
 * the printed form (peak[1][k], npeak[1][k]) for quantity q, refined alike
 * on one grid w[0..nw) (the peaks grid of grid's range, with detail around
 * the model's poles and the printed denominators' roots), the largest
 * |gain difference| dev_db[k] (dB) and where (dev_w[k], rad/s), and the
 * printed denominator's roots in the closed right half plane (den_rhp[k]
 * of den_degree[k]; largest real part den_max_re[k]).  TF_EINPUT when no
 * output has a printed form.  *out is new; free it with tf_printed_cmp_free.
 */
typedef struct {
    size_t p;
    tf_printed **pt;
    int *figure;        /* the paper's figure of each printed form, or 0 */
    size_t *den_degree; /* the printed denominator's degree */
    double *w, wmin, wmax;
    size_t nw;
    tf_peak **peak[2]; /* [0] the model, [1] the printed form */
    size_t *npeak[2];
    double *dev_db, *dev_w, *den_max_re;
    long *den_rhp;
} tf_printed_cmp;

int tf_printed_compare(const tf_ss *ss, const tf_paper *pp, const char *const *names, tf_quantity q,
                       const tf_grid *grid, tf_printed_cmp **out, char *err);

/* Frees a comparison; NULL is a no-op. */
void tf_printed_cmp_free(tf_printed_cmp *c);

#endif
