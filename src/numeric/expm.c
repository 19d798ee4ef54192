/* expm.c: scaling and squaring with Pade approximants (Higham 2005, Algorithm 2.3). */
#include "tfgen/expm.h"
#include "tfgen/status.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/*
 * theta_m of Higham (2005), Table 2.3: the largest 1-norm of A for which the
 * [m/m] Pade approximant of e^A has a backward error below 2^-53 (unit
 * roundoff in double precision).  Above theta_13, A is scaled by 2^-s into
 * range and the result squared s times.
 */
static const unsigned pade_degree[5] = {3, 5, 7, 9, 13};
static const double pade_theta[5] = {1.495585217958292e-2, 2.539398330063230e-1,
                                     9.504178996162932e-1, 2.097847961257068e0,
                                     5.371920351148152e0};

/* More squarings than this mean |tA| above 2^1000 theta_13: e^(tA) would
 * overflow or underflow entirely, so the request is refused. */
#define MAX_SQUARINGS 1000u

struct tf_expm {
    size_t n;
    double *a;                 /* tA, scaled by 2^-s */
    double *a2, *a4, *a6, *a8; /* its even powers */
    double *u, *v, *tmp;       /* odd and even parts of the Pade numerator */
    lapack_int *ipiv;
};

int tf_expm_alloc(size_t n, tf_expm **out, char *err)
{
    tf_expm *w;
    size_t nn = n * n;

    *out = NULL;
    if (n == 0)
        return tf_status_set(err, TF_EINPUT, "matrix exponential of an empty matrix");
    w = calloc(1, sizeof *w);
    if (w == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    w->n = n;
    w->a = malloc(nn * sizeof *w->a);
    w->a2 = malloc(nn * sizeof *w->a2);
    w->a4 = malloc(nn * sizeof *w->a4);
    w->a6 = malloc(nn * sizeof *w->a6);
    w->a8 = malloc(nn * sizeof *w->a8);
    w->u = malloc(nn * sizeof *w->u);
    w->v = malloc(nn * sizeof *w->v);
    w->tmp = malloc(nn * sizeof *w->tmp);
    w->ipiv = malloc(n * sizeof *w->ipiv);
    if (!w->a || !w->a2 || !w->a4 || !w->a6 || !w->a8 || !w->u || !w->v || !w->tmp || !w->ipiv) {
        tf_expm_free(w);
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu x %zu exponential", n, n);
    }
    *out = w;
    return TF_OK;
}

void tf_expm_free(tf_expm *w)
{
    if (w == NULL)
        return;
    free(w->a);
    free(w->a2);
    free(w->a4);
    free(w->a6);
    free(w->a8);
    free(w->u);
    free(w->v);
    free(w->tmp);
    free(w->ipiv);
    free(w);
}

/* c = a b for n x n column-major matrices. */
static void mul(size_t n, const double *a, const double *b, double *c)
{
    int ln = (int)n;

    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, ln, ln, ln, 1.0, a, ln, b, ln, 0.0, c,
                ln);
}

/* The coefficients of the [m/m] Pade numerator p(x) = sum_j c_j x^j,
 * c_j = (2m - j)! m! / ((2m)! j! (m - j)!), into c[0..m]; the denominator
 * is p(-x).  (Higham's integer tables are these times a common factor.) */
static void pade_coeffs(unsigned m, double *c)
{
    unsigned j;

    c[0] = 1.0;
    for (j = 0; j < m; j++)
        c[j + 1] = c[j] * (double)(m - j) / ((double)(2 * m - j) * (double)(j + 1));
}

/* x = sum_i coef[i] * term[i] over nt terms, plus d on the diagonal. */
static void lincomb(size_t n, double *x, size_t nt, const double *coef, const double *const *term,
                    double d)
{
    size_t i, k, nn = n * n;

    for (i = 0; i < nn; i++) {
        double s = 0.0;

        for (k = 0; k < nt; k++)
            s += coef[k] * term[k][i];
        x[i] = s;
    }
    for (i = 0; i < n; i++)
        x[i + i * n] += d;
}

/*
 * Fills w->u (odd part, A times the polynomial in A^2) and w->v (even part)
 * of the degree-m Pade numerator of the matrix in w->a.  Degree 13 uses
 * Higham's evaluation with A^2, A^4, A^6 only (six products in all).
 */
static void pade_parts(tf_expm *w, unsigned m)
{
    size_t n = w->n;
    double c[14];
    const double *pw[4];
    double co[4];

    pade_coeffs(m, c);
    mul(n, w->a, w->a, w->a2);
    if (m >= 5)
        mul(n, w->a2, w->a2, w->a4);
    if (m >= 7)
        mul(n, w->a2, w->a4, w->a6);
    if (m == 9)
        mul(n, w->a4, w->a4, w->a8);
    if (m == 13) {
        /* u = A [A6 (c13 A6 + c11 A4 + c9 A2) + c7 A6 + c5 A4 + c3 A2 + c1 I] */
        pw[0] = w->a6, pw[1] = w->a4, pw[2] = w->a2;
        co[0] = c[13], co[1] = c[11], co[2] = c[9];
        lincomb(n, w->tmp, 3, co, pw, 0.0);
        mul(n, w->a6, w->tmp, w->u);
        co[0] = c[7], co[1] = c[5], co[2] = c[3];
        {
            double *t = w->a8; /* free at degree 13 */

            lincomb(n, t, 3, co, pw, c[1]);
            for (size_t i = 0; i < n * n; i++)
                t[i] += w->u[i];
            mul(n, w->a, t, w->u);
        }
        /* v = A6 (c12 A6 + c10 A4 + c8 A2) + c6 A6 + c4 A4 + c2 A2 + c0 I */
        co[0] = c[12], co[1] = c[10], co[2] = c[8];
        lincomb(n, w->tmp, 3, co, pw, 0.0);
        mul(n, w->a6, w->tmp, w->v);
        co[0] = c[6], co[1] = c[4], co[2] = c[2];
        lincomb(n, w->tmp, 3, co, pw, c[0]);
        for (size_t i = 0; i < n * n; i++)
            w->v[i] += w->tmp[i];
        return;
    }
    /* m in {3, 5, 7, 9}: u = A sum_k c_(2k+1) A^(2k), v = sum_k c_(2k) A^(2k). */
    {
        const double *even[4] = {w->a2, w->a4, w->a6, w->a8};
        size_t nt = (m - 1) / 2, k;

        for (k = 0; k < nt; k++)
            co[k] = c[2 * k + 3];
        lincomb(n, w->tmp, nt, co, even, c[1]);
        mul(n, w->a, w->tmp, w->u);
        for (k = 0; k < nt; k++)
            co[k] = c[2 * k + 2];
        lincomb(n, w->v, nt, co, even, c[0]);
    }
}

int tf_expm_eval(tf_expm *w, const double *a, double t, double *e, unsigned *squarings, char *err)
{
    size_t n = w->n, nn = n * n, i, j;
    lapack_int ln = (lapack_int)n, info;
    double norm = 0.0;
    unsigned m = 13, s = 0, k;

    for (j = 0; j < n; j++) {
        double col = 0.0;

        for (i = 0; i < n; i++) {
            double x = t * a[i + j * n];

            if (!isfinite(x))
                return tf_status_set(err, TF_EINPUT,
                                     "matrix exponential: entry (%zu, %zu) of tA is not finite",
                                     i + 1, j + 1);
            w->a[i + j * n] = x;
            col += fabs(x);
        }
        if (col > norm)
            norm = col;
    }
    for (k = 0; k < 4; k++)
        if (norm <= pade_theta[k]) {
            m = pade_degree[k];
            break;
        }
    if (m == 13 && norm > pade_theta[4]) {
        int ex;
        double frac = frexp(norm / pade_theta[4], &ex);

        /* s = ceil(log2(norm / theta_13)), exactly, from the binary exponent. */
        s = (unsigned)(frac == 0.5 ? ex - 1 : ex);
        if (s > MAX_SQUARINGS)
            return tf_status_set(err, TF_ENUMERIC,
                                 "matrix exponential: |tA| = %.3g is too large (e^(tA) is out "
                                 "of range)",
                                 norm);
        for (i = 0; i < nn; i++)
            w->a[i] = ldexp(w->a[i], -(int)s);
    }
    pade_parts(w, m);
    /* (v - u) e = (v + u): r_m(A) = q(A)^-1 p(A) with q(x) = p(-x). */
    for (i = 0; i < nn; i++) {
        double uu = w->u[i], vv = w->v[i];

        e[i] = vv + uu;
        w->tmp[i] = vv - uu;
    }
    info = LAPACKE_dgesv(LAPACK_COL_MAJOR, ln, ln, w->tmp, ln, w->ipiv, e, ln);
    if (info != 0)
        return tf_status_set(err, info > 0 ? TF_ENUMERIC : TF_ELAPACK,
                             "matrix exponential: the Pade denominator is singular (dgesv info "
                             "= %d)",
                             (int)info);
    for (k = 0; k < s; k++) {
        mul(n, e, e, w->tmp);
        memcpy(e, w->tmp, nn * sizeof *e);
    }
    for (i = 0; i < nn; i++)
        if (!isfinite(e[i]))
            return tf_status_set(err, TF_ENUMERIC,
                                 "matrix exponential: the result overflows (|tA| = %.3g)", norm);
    if (squarings != NULL)
        *squarings = s;
    return TF_OK;
}
