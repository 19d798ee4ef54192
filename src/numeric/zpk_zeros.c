/* zpk_zeros.c: a block's zeros by two pencils, judged by the Rosenbrock matrix where they differ.
 */
#include "tfgen/status.h"
#include "numeric/zpk_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Two zero sets that differ by more than this (relative) are judged by the
 * Rosenbrock matrix: both methods are backward stable, so on a
 * well-conditioned zero they agree to a few hundred eps; a disagreement
 * means one of them lost the zero. */
#define TF_ZERO_AGREE 1e-9

/* The reciprocal condition number (1-norm, LAPACKE_zgetrf and zgecon) of
 * the Rosenbrock matrix [zI - A, -b; c, 0], scaled as diag(ls) P diag(rs)
 * (the whole pencil's balancing, so that a badly scaled state does not
 * hide the residual): near 0 at a transmission zero, 0 when the LU finds
 * it exactly singular, +infinity when LAPACK fails.  p holds (n + 1)^2,
 * ipiv n + 1. */
static double rosenbrock(size_t n, const double *a, const double *b, const double *c,
                         const double *ls, const double *rs, double complex z, double complex *p,
                         lapack_int *ipiv)
{
    size_t m = n + 1, i, j;
    lapack_int lm = (lapack_int)m, info;
    double anorm = 0.0, rcond = 0.0;

    for (j = 0; j < m; j++) {
        double col = 0.0;

        for (i = 0; i < m; i++) {
            double complex v = 0.0;

            if (i < n && j < n)
                v = (i == j ? z : 0.0) - a[i + j * n];
            else if (i < n)
                v = -b[i];
            else if (j < n)
                v = c[j];
            p[i + j * m] = v * ls[i] * rs[j];
            col += cabs(p[i + j * m]);
        }
        anorm = fmax(anorm, col);
    }
    info = LAPACKE_zgetrf(LAPACK_COL_MAJOR, lm, lm, p, lm, ipiv);
    if (info > 0)
        return 0.0;
    if (info < 0 || LAPACKE_zgecon(LAPACK_COL_MAJOR, '1', lm, p, lm, anorm, &rcond) != 0)
        return INFINITY;
    return rcond;
}

/* At most this many of the zeros on which the two methods differ most are
 * judged: each costs an O(n^3) factorisation, and the zeros a method
 * loses are lost together (one badly scaled direction). */
#define TF_ZERO_JUDGES 4

/* The row and column scales ls, rs (n + 1 each) that balance the system
 * pencil ([A b; c 0], [I 0; 0 0]) (LAPACKE_dggbal, scaling only). */
static int pencil_scales(size_t n, const double *a0, const double *b0, const double *c0, double *ls,
                         double *rs)
{
    size_t m = n + 1, i;
    double *a = calloc(m * m, sizeof *a), *b = calloc(m * m, sizeof *b);
    lapack_int ilo, ihi;
    int rc = TF_OK;

    if (!a || !b) {
        rc = TF_ENOMEM;
        goto done;
    }
    tf_zpk_system_pencil(n, a0, b0, c0, a, b);
    if (LAPACKE_dggbal(LAPACK_COL_MAJOR, 'S', (lapack_int)m, a, (lapack_int)m, b, (lapack_int)m,
                       &ilo, &ihi, ls, rs) != 0) {
        for (i = 0; i < m; i++)
            ls[i] = rs[i] = 1.0;
    }
done:
    free(a);
    free(b);
    return rc;
}

/*
 * Whether the whole pencil's zeros zw[0..nz) are to be preferred to the
 * deflated ones zd[0..nz) (tf_zpk_best_zeros): each deflated zero is paired
 * with the nearest unused whole-pencil zero, and the TF_ZERO_JUDGES pairs
 * that differ most beyond TF_ZERO_AGREE are judged by the balanced
 * Rosenbrock matrix.  *better is set when they differ and the whole
 * pencil's worst zero leaves it nearer to singular.
 */
static int whole_is_better(size_t n, const double *a, const double *b, const double *c, size_t nz,
                           const double complex *zd, const double complex *zw, int *better,
                           char *err)
{
    size_t m = n + 1, i, j, judged;
    double complex *p = malloc(m * m * sizeof *p);
    lapack_int *ipiv = malloc(m * sizeof *ipiv);
    double *ls = malloc(m * sizeof *ls), *rs = malloc(m * sizeof *rs);
    double *diff = malloc((nz ? nz : 1) * sizeof *diff), resd = 0.0, resw = 0.0;
    size_t *partner = malloc((nz ? nz : 1) * sizeof *partner);
    unsigned char *used = calloc(nz ? nz : 1, 1);
    int rc = TF_OK, differ = 0;

    *better = 0;
    if (!p || !ipiv || !ls || !rs || !diff || !partner || !used ||
        pencil_scales(n, a, b, c, ls, rs) != TF_OK) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    for (i = 0; i < nz; i++) {
        size_t best = nz;
        double bd = INFINITY;

        for (j = 0; j < nz; j++)
            if (!used[j] && cabs(zw[j] - zd[i]) < bd) {
                bd = cabs(zw[j] - zd[i]);
                best = j;
            }
        used[best] = 1;
        partner[i] = best;
        diff[i] = bd / cabs(zd[i]);
    }
    /* Judge the most differing zeros, largest difference first. */
    for (judged = 0; judged < TF_ZERO_JUDGES; judged++) {
        size_t worst = nz;

        for (i = 0; i < nz; i++)
            if (diff[i] > TF_ZERO_AGREE && (worst == nz || diff[i] > diff[worst]))
                worst = i;
        if (worst == nz)
            break;
        differ = 1;
        diff[worst] = 0.0;
        resd = fmax(resd, rosenbrock(n, a, b, c, ls, rs, zd[worst], p, ipiv));
        resw = fmax(resw, rosenbrock(n, a, b, c, ls, rs, zw[partner[worst]], p, ipiv));
    }
    *better = differ && resw < resd;
done:
    free(p);
    free(ipiv);
    free(ls);
    free(rs);
    free(diff);
    free(partner);
    free(used);
    return rc;
}

/*
 * The n - r zeros of (a, b, c) by two methods: the deflated pencil
 * (tf_zpk_pencil_zeros: no infinite eigenvalue left to mix with large finite
 * zeros) and the whole balanced pencil (tf_zpk_whole_pencil_zeros: dggevx's
 * two-sided scaling keeps zeros far beyond |A| that orthogonal deflation of
 * a badly scaled A loses).  Where they agree the deflated set is used;
 * where a zero differs by more than TF_ZERO_AGREE, the set whose worst
 * differing zero leaves the balanced Rosenbrock matrix nearer to singular
 * is used (on a random lightly damped model with zeros near 3.6e6 and |A|
 * near 1e5 the deflation was off by 6e-7, the whole pencil by 1e-15, and
 * the balanced residuals were 2e-24 and 3e-26; unbalanced, they ranked
 * the two the other way).
 */
int tf_zpk_best_zeros(size_t n, const double *a, const double *b, const double *c, size_t r,
                      double complex *zero, char *err)
{
    size_t nz = n - r;
    double complex *zw = malloc((nz ? nz : 1) * sizeof *zw);
    char msg[TF_ERRLEN];
    int rd, rw, rc = TF_OK, better = 0;

    if (zw == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    rd = tf_zpk_pencil_zeros(n, a, b, c, r, zero, err);
    rw = rd == TF_ENOMEM ? rd : tf_zpk_whole_pencil_zeros(n, a, b, c, nz, zw, msg);
    if (rd == TF_ENOMEM || rw == TF_ENOMEM) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if (rd != TF_OK || rw != TF_OK) {
        /* One method failed: the other's zeros, or the first failure. */
        if (rd != TF_OK && rw == TF_OK)
            memcpy(zero, zw, nz * sizeof *zero);
        rc = rd != TF_OK && rw != TF_OK ? rd : TF_OK;
        goto done;
    }
    rc = whole_is_better(n, a, b, c, nz, zero, zw, &better, err);
    if (rc == TF_OK && better)
        memcpy(zero, zw, nz * sizeof *zero);
done:
    free(zw);
    return rc;
}
