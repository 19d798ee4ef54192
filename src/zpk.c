/* zpk.c: poles by dgeevx, zeros by the system pencil (dggevx), gain by Markov parameters. */
#include "tfgen/zpk.h"
#include "tfgen/status.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static int cmp_root(const void *pa, const void *pb)
{
    double complex a = *(const double complex *)pa, b = *(const double complex *)pb;
    double ma = cabs(a), mb = cabs(b);

    if (ma != mb)
        return ma < mb ? -1 : 1;
    if (cimag(a) != cimag(b))
        return cimag(a) > cimag(b) ? -1 : 1;
    if (creal(a) != creal(b))
        return creal(a) < creal(b) ? -1 : 1;
    return 0;
}

/* Sorts roots as documented in zpk.h, exact zeros first. */
static void sort_roots(double complex *r, size_t n)
{
    qsort(r, n, sizeof *r, cmp_root);
}

int tf_zpk_poles(const tf_ss *ss, double complex *pole, char *err)
{
    size_t n = ss->n, i, nz = ss->n_zero_poles;
    lapack_int ln = (lapack_int)n, ilo, ihi, info;
    double *a = malloc(n * n * sizeof *a), *wr = malloc(n * sizeof *wr);
    double *wi = malloc(n * sizeof *wi), *scale = malloc(n * sizeof *scale);
    double *rce = malloc(n * sizeof *rce), *rcv = malloc(n * sizeof *rcv);
    double abnrm, tol;
    int rc = TF_OK;

    if (!a || !wr || !wi || !scale || !rce || !rcv) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    memcpy(a, ss->a, n * n * sizeof *a);
    info = LAPACKE_dgeevx(LAPACK_COL_MAJOR, 'B', 'N', 'N', 'N', ln, a, ln, wr, wi, NULL, 1, NULL, 1,
                          &ilo, &ihi, scale, &abnrm, rce, rcv);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dgeevx failed (info = %d)", (int)info);
        goto done;
    }
    for (i = 0; i < n; i++)
        pole[i] = CMPLX(wr[i], wi[i]);
    sort_roots(pole, n);
    /* The nz eigenvalues nearest 0 are exact zeros by topology (ss.c); eig
     * returns a defective double zero as a pair near +-sqrt(eps |A|). */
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
done:
    free(a);
    free(wr);
    free(wi);
    free(scale);
    free(rce);
    free(rcv);
    return rc;
}

/* The first nonzero Markov parameter c A^(r-1) b.  Entries that are zero
 * by the model's structure stay exactly 0.0 in floating point (sums of
 * products with exact zeros), so the test against 0 is exact, not a guess. */
static int markov(const tf_ss *ss, size_t k, size_t *reldeg, double *gain, char *err)
{
    size_t n = ss->n, i, j, r;
    const double *c = ss->c + k * n;
    double *v = malloc(n * sizeof *v), *t = malloc(n * sizeof *t);
    int rc = TF_OK;

    if (!v || !t) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    memcpy(v, ss->b, n * sizeof *v);
    for (r = 1; r <= n; r++) {
        double s = 0.0;

        for (i = 0; i < n; i++)
            s += c[i] * v[i];
        if (s != 0.0) {
            *reldeg = r;
            *gain = s;
            goto done;
        }
        for (i = 0; i < n; i++) {
            double acc = 0.0;

            for (j = 0; j < n; j++)
                acc += ss->a[i + j * n] * v[j];
            t[i] = acc;
        }
        memcpy(v, t, n * sizeof *v);
    }
    rc = tf_status_set(err, TF_EINPUT, "output %zu does not respond to the force (all Markov "
                       "parameters are 0)", k + 1);
done:
    free(v);
    free(t);
    return rc;
}

typedef struct {
    double complex z;
    double finite; /* |beta| / |(alpha, beta)|: 1 for 0, -> 0 for infinite */
} gen_eig;

static int cmp_finite(const void *pa, const void *pb)
{
    const gen_eig *a = pa, *b = pb;

    return a->finite > b->finite ? -1 : a->finite < b->finite ? 1 : 0;
}

/* The nz finite zeros of output k into zero[0..nz). */
static int pencil_zeros(const tf_ss *ss, size_t k, size_t nz, double complex *zero, char *err)
{
    size_t n = ss->n, m = n + 1, i, j;
    lapack_int lm = (lapack_int)m, ilo, ihi, info;
    double *a = calloc(m * m, sizeof *a), *b = calloc(m * m, sizeof *b);
    double *ar = malloc(m * sizeof *ar), *ai = malloc(m * sizeof *ai), *be = malloc(m * sizeof *be);
    double *ls = malloc(m * sizeof *ls), *rs = malloc(m * sizeof *rs);
    double *rce = malloc(m * sizeof *rce), *rcv = malloc(m * sizeof *rcv);
    gen_eig *ev = malloc(m * sizeof *ev);
    double abnrm, bbnrm;
    int rc = TF_OK;

    if (!a || !b || !ar || !ai || !be || !ls || !rs || !rce || !rcv || !ev) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++)
            a[i + j * m] = ss->a[i + j * n];
        a[n + j * m] = ss->c[k * n + j];
        a[j + n * m] = ss->b[j];
        b[j + j * m] = 1.0;
    }
    info = LAPACKE_dggevx(LAPACK_COL_MAJOR, 'B', 'N', 'N', 'N', lm, a, lm, b, lm, ar, ai, be, NULL,
                          1, NULL, 1, &ilo, &ihi, ls, rs, &abnrm, &bbnrm, rce, rcv);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dggevx failed (info = %d)", (int)info);
        goto done;
    }
    for (i = 0; i < m; i++) {
        double h = hypot(hypot(ar[i], ai[i]), be[i]);

        ev[i].finite = h > 0.0 ? fabs(be[i]) / h : 0.0;
        ev[i].z = ev[i].finite > 0.0 ? CMPLX(ar[i] / be[i], ai[i] / be[i]) : 0.0;
    }
    /* A conjugate pair shares beta, so it is kept or dropped whole. */
    qsort(ev, m, sizeof *ev, cmp_finite);
    for (i = 0; i < nz; i++) {
        if (ev[i].finite == 0.0) {
            rc = tf_status_set(err, TF_ENUMERIC, "output %zu: the pencil has fewer than %zu finite "
                               "zeros", k + 1, nz);
            goto done;
        }
        zero[i] = ev[i].z;
    }
    /* Make conjugates exact (dggevx returns them to rounding). */
    for (i = 0; i < nz; i++)
        if (fabs(cimag(zero[i])) <= 16.0 * DBL_EPSILON * cabs(zero[i]))
            zero[i] = creal(zero[i]);
    sort_roots(zero, nz);
done:
    free(a);
    free(b);
    free(ar);
    free(ai);
    free(be);
    free(ls);
    free(rs);
    free(rce);
    free(rcv);
    free(ev);
    return rc;
}

int tf_zpk_build(const tf_ss *ss, tf_quantity q, tf_zpk **out, char *err)
{
    tf_zpk *z = calloc(1, sizeof *z);
    size_t n = ss->n, k, i, extra = q == TF_ACC ? 2 : q == TF_VEL ? 1 : 0;
    int rc;

    *out = NULL;
    if (z == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    z->n = n;
    z->p = ss->p;
    z->quantity = q;
    z->n_zero_poles = ss->n_zero_poles;
    z->n_floating = ss->n_floating;
    z->pole = malloc(n * sizeof *z->pole);
    z->zero = malloc(ss->p * n * sizeof *z->zero);
    z->n_zero = malloc(ss->p * sizeof *z->n_zero);
    z->gain = malloc(ss->p * sizeof *z->gain);
    z->reldeg = malloc(ss->p * sizeof *z->reldeg);
    if (!z->pole || !z->zero || !z->n_zero || !z->gain || !z->reldeg) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto fail;
    }
    if ((rc = tf_zpk_poles(ss, z->pole, err)) != TF_OK)
        goto fail;
    for (k = 0; k < ss->p; k++) {
        double complex *zk = z->zero + k * n;
        size_t r = 0;

        if ((rc = markov(ss, k, &r, &z->gain[k], err)) != TF_OK)
            goto fail;
        /* Velocity and acceleration: s and s^2 times the displacement. */
        for (i = 0; i < extra; i++)
            zk[i] = 0.0;
        if ((rc = pencil_zeros(ss, k, n - r, zk + extra, err)) != TF_OK)
            goto fail;
        z->n_zero[k] = n - r + extra;
        z->reldeg[k] = r - extra;
    }
    *out = z;
    return TF_OK;
fail:
    tf_zpk_free(z);
    return rc;
}

void tf_zpk_free(tf_zpk *z)
{
    if (z == NULL)
        return;
    free(z->pole);
    free(z->zero);
    free(z->n_zero);
    free(z->gain);
    free(z->reldeg);
    free(z);
}

double complex tf_zpk_eval(const tf_zpk *z, size_t k, double omega)
{
    const double complex *zk = z->zero + k * z->n, s = CMPLX(0.0, omega);
    double complex h = z->gain[k];
    size_t i, nz = z->n_zero[k];

    for (i = 0; i < z->n; i++) {
        if (i < nz)
            h *= s - zk[i];
        h /= s - z->pole[i];
    }
    return h;
}

/* Phase (degrees) of jw - r on the branch continuous over w > 0. */
static double factor_phase(double complex r, double omega)
{
    double t = atan2(omega - cimag(r), -creal(r)) * (180.0 / M_PI);

    /* For a root in the right half plane jw - r crosses the negative real
     * axis at w = Im r; the branch (90, 270) keeps it continuous. */
    if (creal(r) > 0.0 && t < 0.0)
        t += 360.0;
    return t;
}

double tf_zpk_phase(const tf_zpk *z, size_t k, double omega)
{
    const double complex *zk = z->zero + k * z->n;
    double ph = z->gain[k] < 0.0 ? -180.0 : 0.0;
    size_t i;

    for (i = 0; i < z->n_zero[k]; i++)
        ph += factor_phase(zk[i], omega);
    for (i = 0; i < z->n; i++)
        ph -= factor_phase(z->pole[i], omega);
    return ph;
}

double tf_zpk_zeta(double complex p)
{
    return -creal(p) / cabs(p);
}
