/* freqresp_hess.h: the Hessenberg path's work per frequency (freqresp.c), open to the benchmark. */
#ifndef TFGEN_FREQRESP_HESS_H
#define TFGEN_FREQRESP_HESS_H

#include <stddef.h>

/*
 * The arrays one frequency of the Hessenberg path works on, n states.  Per
 * frequency freqresp.c runs tf_freqresp_hess_solve, _add_state, then per
 * refinement step (at least one) a residual with A's nonzeros,
 * _project, _solve and _add_state.  Their cost depends on n alone, not on
 * the values, so bench/bench_sparse.c times them on a Hessenberg matrix
 * made directly, at sizes whose reduction (dgehrd, O(n^3)) would take an
 * hour.  The caller owns every array.
 */
typedef struct {
    size_t n;
    double norm; /* the scale of (jwI - H) in the pivot test (the 1-norm of the balanced A) */
    const double *negh;  /* -H, row-major n x n: row i at negh + i n; only j >= i - 1 is read */
    const double *q;     /* Q, column-major n x n */
    const double *scale; /* D, the balancing scale factors */
    double *ur, *ui;     /* U of the LU of (jwI - H), row-major n x n: only j >= i is written */
    double *cr, *ci;     /* n: the carried row during elimination */
    double *xr, *xi;     /* n: right-hand side, then solution */
    double *rr, *ri;     /* n: scratch, or the residual D^-1 r for _project */
    double *sr, *si;     /* n: the state x in original coordinates */
} tf_freqresp_hess;

/* Solves (jwI - H) y = (xr + j xi) in place, in O(n^2); TF_ENUMERIC with a
 * message when omega is at a pole (a pivot below the tolerance). */
int tf_freqresp_hess_solve(const tf_freqresp_hess *k, double omega, char *err);

/* Adds D Q (xr + j xi) to (sr, si): back to original coordinates (rr, ri
 * scratch). */
void tf_freqresp_hess_add_state(const tf_freqresp_hess *k);

/* (xr, xi) = Q' (rr, ri): a residual into the solver's coordinates. */
void tf_freqresp_hess_project(const tf_freqresp_hess *k);

#endif
