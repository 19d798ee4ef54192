/* zpk_internal.h: what the zpk files share; one algorithm a file, the public part in tfgen/zpk.h.
 */
#ifndef TFGEN_ZPK_INTERNAL_H
#define TFGEN_ZPK_INTERNAL_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/graph.h"
#include "tfgen/ss.h"
#include "tfgen/zpk.h"

/*
 * zpk.c        tf_zpk_build: poles, then per output gain and zeros
 * zpk_poles.c  poles (dgeevx, or dsyev without dampers), exact zeros at 0
 * zpk_gain.c   relative degree and gain from the Markov parameters
 * zpk_bridge.c zeros by the bridges of the link graph, blocks in between
 * zpk_zeros.c  a block's zeros by two pencils, judged where they differ
 * zpk_pencil.c the two pencils: deflated (dggev) and whole (dggevx)
 * zpk_roots.c  root order, exact conjugates, clusters of multiple roots
 * zpk_coeffs.c coefficients from the roots and their self-check
 *
 * A state space (a, b, c) of order n here is column-major a (n x n), b and
 * c of n entries: one input, one output.
 */

/* Sorts roots by |r|, then imaginary part decreasing, then real part
 * (the order of tfgen/zpk.h), exact zeros first. */
void tf_zpk_sort_roots(double complex *r, size_t n);

/* Replaces each group of roots that double precision does not resolve (a
 * multiple root's ring) by its mean, m times; sorted input. */
void tf_zpk_merge_clusters(double complex *r, size_t n);

/* Makes each root with a positive imaginary part and its partner (the
 * nearest root to its conjugate) exact conjugates. */
void tf_zpk_exact_conjugates(double complex *r, size_t n);

/* Whether the model has no damper at all (B = 0). */
int tf_zpk_undamped(const tf_ss *ss);

/* The relative degree r and the first nonzero Markov parameter
 * c A^(r-1) b = gain 2^gexp of (a, b, c), from the structure of A. */
int tf_zpk_markov(size_t n, const double *a, const double *b, const double *c, size_t *reldeg,
                  double *gain, int *gexp, char *err);

/* Fills the (n+1) x (n+1) system pencil ([A b; c 0], [I 0; 0 0]) into a
 * and b (column-major, zeroed by the caller). */
void tf_zpk_system_pencil(size_t n, const double *a0, const double *b0, const double *c0, double *a,
                          double *b);

/* The nz most finite generalized eigenvalues of the whole balanced system
 * pencil (dggevx) into zero[0..nz), sorted, clusters merged. */
int tf_zpk_whole_pencil_zeros(size_t n, const double *a0, const double *b0, const double *c0,
                              size_t nz, double complex *zero, char *err);

/* The n - r zeros of (a0, b0, c0), relative degree r, by the pencil with
 * its infinite eigenvalues deflated structurally (dggev), sorted. */
int tf_zpk_pencil_zeros(size_t n, const double *a0, const double *b0, const double *c0, size_t r,
                        double complex *zero, char *err);

/* The n - r zeros of (a, b, c) by both pencils, the better set where they
 * differ (zpk_zeros.c says how it is judged). */
int tf_zpk_best_zeros(size_t n, const double *a, const double *b, const double *c, size_t r,
                      double complex *zero, char *err);

/* The graph of the degrees of freedom of ss, read off B and K. */
int tf_zpk_ss_graph(const tf_ss *ss, tf_graph **out);

/* The zeros from mass f to mass j by the bridges of g that separate them
 * (each exact) and the blocks between, appended at zero[*nz..] (at most cap
 * in all); TF_EINPUT when a mass is not joined to f. */
int tf_zpk_split_zeros(const tf_ss *ss, tf_graph *g, size_t f, size_t j, double complex *zero,
                       size_t *nz, size_t cap, char *err);

/* tf_zpk_build without the poles (each NAN): the gains and zeros alone,
 * for a motion input's drive (driveresp.c), whose poles are the held
 * body's and not its force model's (whose free frame's double pole at 0
 * beside a stiff damper's slow poles may not be resolvable). */
int tf_zpk_build_zeros(const tf_ss *ss, tf_quantity q, tf_zpk **out, char *err);

/*
 * Refines the roots root[from..n) that an eigensolver with error eps |A|
 * (norm = |A|) cannot give to 1e-10 relative, on det of s^2 M + s B + K
 * without row dr and column dc (TF_NO_PICK: none; the poles are the roots
 * of the whole, the zeros from the force's mass dc to the output mass dr
 * those of that minor), by Aberth's iteration over all n roots of that
 * determinant (the others held), then sorts root[0..n).  what ("pole",
 * "zero") names them in TF_ENUMERIC when the refinement does not converge
 * or would exceed its work limit (zpk_refine.c).
 */
int tf_zpk_refine_roots(const tf_ss *ss, size_t dr, size_t dc, double complex *root, size_t n,
                        size_t from, double norm, const char *what, char *err);

#endif
