/* zpk_poles.c: poles by dgeevx (dsyev without dampers), the exact zeros set by topology. */
#include "tfgen/zpk.h"
#include "tfgen/status.h"
#include "numeric/zpk_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* tf_zpk_eig, and *norm the 1-norm of the balanced matrix (abnrm). */
static int eig_norm(double *a, size_t n, double complex *w, double *norm, char *err)
{
    lapack_int ln = (lapack_int)n, ilo, ihi, info;
    double *wr = malloc(n * sizeof *wr), *wi = malloc(n * sizeof *wi);
    double *scale = malloc(n * sizeof *scale), *rce = malloc(n * sizeof *rce);
    double *rcv = malloc(n * sizeof *rcv), abnrm;
    size_t i;
    int rc = TF_OK;

    if (!wr || !wi || !scale || !rce || !rcv) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    info = LAPACKE_dgeevx(LAPACK_COL_MAJOR, 'B', 'N', 'N', 'N', ln, a, ln, wr, wi, NULL, 1, NULL, 1,
                          &ilo, &ihi, scale, &abnrm, rce, rcv);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dgeevx failed (info = %d)", (int)info);
        goto done;
    }
    for (i = 0; i < n; i++)
        w[i] = CMPLX(wr[i], wi[i]);
    *norm = abnrm;
done:
    free(wr);
    free(wi);
    free(scale);
    free(rce);
    free(rcv);
    return rc;
}

int tf_zpk_eig(double *a, size_t n, double complex *w, char *err)
{
    double norm;

    return eig_norm(a, n, w, &norm, err);
}

/* Whether the model has no damper at all (every damping coefficient 0). */
int tf_zpk_undamped(const tf_ss *ss)
{
    size_t i;

    for (i = 0; i < ss->n_dof * ss->n_dof; i++)
        if (ss->bmat[i] != 0.0)
            return 0;
    return 1;
}

/*
 * The poles of an undamped model: +-j sqrt(lambda) for the eigenvalues
 * lambda >= 0 of the symmetric M^-1/2 K M^-1/2 (dsyev), purely imaginary by
 * construction.  The nonsymmetric eig of A gives them real parts of about
 * 1e-15 |A| with signs that are rounding, which would put half of them in
 * the right half plane and turn the phase the wrong way at resonance.
 */
static int undamped_poles(const tf_ss *ss, double complex *pole, char *err)
{
    size_t nd = ss->n_dof, i, j;
    double *s = malloc(nd * nd * sizeof *s), *lambda = malloc(nd * sizeof *lambda);
    lapack_int info;
    int rc = TF_OK;

    if (s == NULL || lambda == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    for (j = 0; j < nd; j++)
        for (i = 0; i < nd; i++)
            s[i + j * nd] = ss->kmat[i + j * nd] / (sqrt(ss->mvec[i]) * sqrt(ss->mvec[j]));
    info = LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', (lapack_int)nd, s, (lapack_int)nd, lambda);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dsyev failed (info = %d)", (int)info);
        goto done;
    }
    for (i = 0; i < nd; i++) {
        double w = sqrt(fmax(lambda[i], 0.0));

        pole[2 * i] = CMPLX(0.0, w);
        pole[2 * i + 1] = CMPLX(0.0, -w);
    }
done:
    free(s);
    free(lambda);
    return rc;
}

/* tf_zpk_poles, or with why (TF_ERRLEN) tf_zpk_poles_rough. */
static int poles(const tf_ss *ss, double complex *pole, char *why, char *err)
{
    size_t n = ss->n, i, nz = ss->n_zero_poles;
    double *a = NULL; /* eig overwrites its matrix: a copy of A */
    double complex *keep = NULL;
    double tol, norm = 0.0;
    int rc;

    if (tf_zpk_undamped(ss)) {
        rc = undamped_poles(ss, pole, err);
    } else if ((a = malloc(n * n * sizeof *a)) == NULL) {
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    } else {
        memcpy(a, ss->a, n * n * sizeof *a);
        rc = eig_norm(a, n, pole, &norm, err);
    }
    if (rc != TF_OK)
        goto done;
    tf_zpk_sort_roots(pole, n);
    /* The nz eigenvalues nearest 0 are exact zeros by topology (ss.c); eig
     * returns a defective double zero as a pair near +-sqrt(eps) |A|. */
    tol = TF_ZERO_POLE_TOL * fmax(1.0, tf_ss_norm1(ss));
    for (i = 0; i < nz; i++) {
        if (cabs(pole[i]) > tol) {
            rc = tf_status_set(err, TF_ENUMERIC,
                               "the link graph gives %zu poles at s = 0, but eig finds only %zu "
                               "near 0 (next: %.3g)",
                               nz, i, cabs(pole[i]));
            goto done;
        }
        pole[i] = 0.0;
    }
    /* An undamped model's poles come from the symmetric problem, accurate
     * to its own norm; norm stays 0 and nothing is refined.  Rough: a
     * refinement that fails leaves the solver's values, kept meanwhile. */
    if (why != NULL && (keep = malloc((n ? n : 1) * sizeof *keep)) == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if (keep != NULL)
        memcpy(keep, pole, n * sizeof *pole);
    rc = tf_zpk_refine_roots(ss, TF_NO_PICK, TF_NO_PICK, pole, n, nz, norm, "pole", err);
    if (keep != NULL && rc == TF_ENUMERIC) {
        memcpy(why, err, TF_ERRLEN);
        memcpy(pole, keep, n * sizeof *pole);
        rc = TF_OK;
    }
done:
    free(a);
    free(keep);
    return rc;
}

int tf_zpk_poles(const tf_ss *ss, double complex *pole, char *err)
{
    return poles(ss, pole, NULL, err);
}

int tf_zpk_poles_rough(const tf_ss *ss, double complex *pole, char *why, char *err)
{
    why[0] = '\0';
    return poles(ss, pole, why, err);
}
