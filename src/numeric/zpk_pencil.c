/* zpk_pencil.c: zeros as eigenvalues of the system pencil, whole (dggevx) or deflated (dggev). */
#include "tfgen/status.h"
#include "numeric/zpk_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/*
 * A Householder reflector H = I - tau u u' that maps x[0..m) onto
 * beta e_(m-1), the whole vector into its last coordinate: u is written
 * into u[0..m), tau is returned, and tau = 0 when x is 0.
 */
static double house_last(const double *x, size_t m, double *u, double *beta)
{
    double scale = 0.0, s = 0.0, alpha, norm;
    size_t i;

    for (i = 0; i < m; i++)
        scale = fmax(scale, fabs(x[i]));
    if (scale == 0.0) {
        *beta = 0.0;
        return 0.0;
    }
    for (i = 0; i < m; i++)
        s += (x[i] / scale) * (x[i] / scale);
    norm = scale * sqrt(s);
    alpha = x[m - 1];
    *beta = alpha >= 0.0 ? -norm : norm;
    for (i = 0; i < m; i++)
        u[i] = x[i];
    u[m - 1] = alpha - *beta;
    /* H = I - 2 u u' / (u'u), u'u = 2 norm (norm + |alpha|). */
    return 1.0 / (norm * (norm + fabs(alpha)));
}

/* a (m x m, leading dimension lda) := H a H with H = I - tau u u'. */
static void house_sim(double *a, size_t lda, size_t m, const double *u, double tau, double *w)
{
    size_t i, j;

    if (tau == 0.0)
        return;
    /* Left: a -= tau u (u' a). */
    for (j = 0; j < m; j++) {
        double s = 0.0;

        for (i = 0; i < m; i++)
            s += u[i] * a[i + j * lda];
        s *= tau;
        for (i = 0; i < m; i++)
            a[i + j * lda] -= s * u[i];
    }
    /* Right: a -= tau (a u) u'. */
    for (i = 0; i < m; i++)
        w[i] = 0.0;
    for (j = 0; j < m; j++)
        for (i = 0; i < m; i++)
            w[i] += a[i + j * lda] * u[j];
    for (j = 0; j < m; j++) {
        double s = tau * u[j];

        for (i = 0; i < m; i++)
            a[i + j * lda] -= s * w[i];
    }
}

/* Row vector c (m) := c H. */
static void house_row(double *c, size_t m, const double *u, double tau)
{
    double s = 0.0;
    size_t i;

    for (i = 0; i < m; i++)
        s += c[i] * u[i];
    s *= tau;
    for (i = 0; i < m; i++)
        c[i] -= s * u[i];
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

/* Fills the (n+1) x (n+1) system pencil ([A b; c 0], [I 0; 0 0]) into a
 * and b (column-major, zeroed by the caller). */
void tf_zpk_system_pencil(size_t n, const double *a0, const double *b0, const double *c0, double *a,
                          double *b)
{
    size_t m = n + 1, i, j;

    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++)
            a[i + j * m] = a0[i + j * n];
        a[n + j * m] = c0[j];
        a[j + n * m] = b0[j];
        b[j + j * m] = 1.0;
    }
}

/*
 * The fallback: the nz most finite generalized eigenvalues of the whole
 * system pencil ([A b; c 0], [I 0; 0 0]) (LAPACKE_dggevx, balanced), the
 * r + 1 infinite ones told apart by the count nz = n - r.
 */
int tf_zpk_whole_pencil_zeros(size_t n, const double *a0, const double *b0, const double *c0,
                              size_t nz, double complex *zero, char *err)
{
    size_t m = n + 1, i;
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
    tf_zpk_system_pencil(n, a0, b0, c0, a, b);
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
        if (ev[i].finite == 0.0 || !isfinite(creal(ev[i].z)) || !isfinite(cimag(ev[i].z))) {
            rc = tf_status_set(err, TF_ENUMERIC,
                               "the system pencil has fewer than %zu finite "
                               "zeros in floating point (the first nonzero Markov parameter is "
                               "too small next to |A|)",
                               nz);
            goto done;
        }
        zero[i] = ev[i].z;
    }
    tf_zpk_exact_conjugates(zero, nz);
    tf_zpk_sort_roots(zero, nz);
    tf_zpk_merge_clusters(zero, nz);
    tf_zpk_sort_roots(zero, nz);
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

/*
 * Steps 1 and 2 of tf_zpk_pencil_zeros: copies (a0, b0, c0) into (a, b, c),
 * balances, and deflates r - 1 infinite eigenvalues; *m is the order left.
 * u, w and sc are scratch of n entries.
 */
static int deflate(size_t n, const double *a0, const double *b0, const double *c0, size_t r,
                   double *a, double *b, double *c, double *u, double *w, double *sc, size_t *m,
                   char *err)
{
    size_t i, step;
    lapack_int ln = (lapack_int)n, ilo, ihi, info;
    double beta, tau;

    *m = n;
    memcpy(a, a0, n * n * sizeof *a);
    memcpy(b, b0, n * sizeof *b);
    memcpy(c, c0, n * sizeof *c);
    info = LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', ln, a, ln, &ilo, &ihi, sc);
    if (info != 0)
        return tf_status_set(err, TF_ELAPACK, "dgebal failed (info = %d)", (int)info);
    /* A := D^-1 A D, so b := D^-1 b and c := c D. */
    for (i = 0; i < n; i++) {
        b[i] /= sc[i];
        c[i] *= sc[i];
    }
    for (step = 1; step < r; step++) {
        tau = house_last(b, *m, u, &beta);
        house_sim(a, n, *m, u, tau, w);
        /* The new input is the last column of H A H above its last row;
         * the new output drops c's last entry (exactly 0 by c b = 0). */
        for (i = 0; i + 1 < *m; i++)
            b[i] = a[i + (*m - 1) * n];
        house_row(c, *m, u, tau);
        (*m)--;
    }
    return TF_OK;
}

/*
 * Step 3 of tf_zpk_pencil_zeros on the deflated (a, b, c) of order m
 * (leading dimension n): the nz = m - 1 finite zeros into zero[].  *lost
 * is set when gamma = c b / beta was lost to rounding, and zero[] is then
 * not written.
 */
static int relative_degree_one(size_t n, double *a, double *b, double *c, double *u, double *w,
                               size_t m, size_t nz, double complex *zero, int *lost, char *err)
{
    size_t i, j;
    double *f = malloc(m * m * sizeof *f), *g = calloc(m * m, sizeof *g);
    double *ar = malloc(m * sizeof *ar), *ai = malloc(m * sizeof *ai), *be = malloc(m * sizeof *be);
    double beta, tau;
    lapack_int info;
    int rc = TF_OK;

    *lost = 0;
    if (!f || !g || !ar || !ai || !be) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    tau = house_last(b, m, u, &beta);
    house_sim(a, n, m, u, tau, w);
    house_row(c, m, u, tau);
    /* F = [A; c] (m x m, c as the last row, over A's first m - 1 rows) and
     * G = [I 0; 0 0]; then F := F Z, G := G Z with Z c' -> delta e_m. */
    for (j = 0; j < m; j++) {
        for (i = 0; i + 1 < m; i++)
            f[i + j * m] = a[i + j * n];
        f[m - 1 + j * m] = c[j];
    }
    for (i = 0; i + 1 < m; i++)
        g[i + i * m] = 1.0;
    tau = house_last(c, m, u, &beta);
    /* Rows of F and G times Z (Z symmetric): row i := row i - tau (row i . u) u'. */
    for (i = 0; i < m; i++) {
        double sf = 0.0, sg = 0.0;

        for (j = 0; j < m; j++) {
            sf += f[i + j * m] * u[j];
            sg += g[i + j * m] * u[j];
        }
        sf *= tau;
        sg *= tau;
        for (j = 0; j < m; j++) {
            f[i + j * m] -= sf * u[j];
            g[i + j * m] -= sg * u[j];
        }
    }
    /* The leading (m-1) x (m-1) blocks, in place with leading dimension m. */
    info = LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)(m - 1), f, (lapack_int)m, g,
                         (lapack_int)m, ar, ai, be, NULL, 1, NULL, 1);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dggev failed (info = %d)", (int)info);
        goto done;
    }
    for (i = 0; i < nz; i++)
        if (!(fabs(be[i]) > 0.0) || !isfinite(ar[i] / be[i]) || !isfinite(ai[i] / be[i])) {
            *lost = 1;
            goto done;
        }
    for (i = 0; i < nz; i++)
        zero[i] = CMPLX(ar[i] / be[i], ai[i] / be[i]);
    /* dggev returns a pair as (alphar +- i alphai) / beta with alphar to
     * rounding only; make the conjugates exact. */
    for (i = 0; i + 1 < nz; i++)
        if (ai[i] > 0.0 && ai[i + 1] < 0.0) {
            zero[i + 1] = conj(zero[i]);
            i++;
        }
done:
    free(f);
    free(g);
    free(ar);
    free(ai);
    free(be);
    return rc;
}

/*
 * The nz = n - r finite zeros of output k into zero[0..nz), r its relative
 * degree (from the exact Markov parameters).
 *
 * The system pencil [sI - A, -b; c, 0] has the zeros as its finite
 * eigenvalues and an infinite eigenvalue of multiplicity r + 1 (one Jordan
 * block of size r).  Handed to QZ whole, that block is perturbed to about
 * |A| eps^(-1/r) and, for large r, mixes with the large finite zeros.  It
 * is therefore deflated structurally, by orthogonal transformations alone
 * (the SISO case of Emami-Naeini and Van Dooren 1982):
 *
 * 1. Balance A by a diagonal similarity (dgebal, scaling only); b and c
 *    follow, so the zeros are unchanged and the states of a mechanical
 *    model (velocities ~ w times displacements) are of one size.
 * 2. While the relative degree exceeds 1 (known exactly, so no rank
 *    decision is made): a reflector H with H b = beta e_m; in the new
 *    coordinates c b = 0 makes the last entry of c H zero, and expanding
 *    the pencil's determinant along its b column leaves the system pencil
 *    of (A11, a12, c1) of order m - 1, with the same zeros and relative
 *    degree one less.
 * 3. With relative degree 1, the same reflector leaves the m x m pencil
 *    [A11 - sI, a12; c1, gamma] (gamma = c b / beta != 0); a reflector Z on
 *    the columns maps its last row onto (0, ..., 0, delta), and the finite
 *    zeros are the m - 1 = n - r eigenvalues of the pencil formed by the
 *    leading (m-1) x (m-1) blocks of [A; c] Z and of [I 0] Z (LAPACKE_dggev),
 *    all finite.
 */
int tf_zpk_pencil_zeros(size_t n, const double *a0, const double *b0, const double *c0, size_t r,
                        double complex *zero, char *err)
{
    size_t m = n, nz = n - r;
    double *a = malloc(n * n * sizeof *a), *b = malloc(n * sizeof *b), *c = malloc(n * sizeof *c);
    double *u = malloc(n * sizeof *u), *w = malloc(n * sizeof *w), *sc = malloc(n * sizeof *sc);
    int rc, lost = 0;

    if (!a || !b || !c || !u || !w || !sc) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    rc = deflate(n, a0, b0, c0, r, a, b, c, u, w, sc, &m, err);
    if (rc != TF_OK || nz == 0)
        goto done;
    rc = relative_degree_one(n, a, b, c, u, w, m, nz, zero, &lost, err);
    if (rc == TF_OK && lost) {
        /* gamma = c b / beta was lost to rounding (a first Markov
         * parameter far below |c| |A|^(r-1) |b|): the whole pencil,
         * balanced, is the better-scaled problem then. */
        rc = tf_zpk_whole_pencil_zeros(n, a0, b0, c0, nz, zero, err);
    } else if (rc == TF_OK) {
        tf_zpk_sort_roots(zero, nz);
        tf_zpk_merge_clusters(zero, nz);
        tf_zpk_sort_roots(zero, nz);
    }
done:
    free(a);
    free(b);
    free(c);
    free(u);
    free(w);
    free(sc);
    return rc;
}
