/* zpk.c: poles by dgeevx, zeros by the system pencil (dggevx), gain by Markov parameters. */
#include "tfgen/zpk.h"
#include "tfgen/graph.h"
#include "tfgen/poly.h"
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

/*
 * A root of multiplicity m is perturbed by rounding to a ring of radius
 * about |z| (kappa eps)^(1/m) (1.2e-4 |z| for m = 4), while the mean of the
 * ring stays accurate to about kappa eps.  Multiple zeros are common in
 * mechanical models: every link with the same k/c on every path from the
 * force to the output gives a factor (c s + k), so the paper's head has a
 * fourfold zero at -5364/365.1.  A group of m roots whose spread about
 * their mean is below TF_CLUSTER_FACTOR |mean| eps^(1/m) is not resolved by
 * double precision at all; it is reported as its mean, m times, which is
 * exact for a multiple root and within the (smaller) true spread otherwise.
 * The factor 10 allows for a modest condition number kappa; a genuine pair
 * of zeros is merged only when closer than 1.5e-7 of its modulus, where
 * rounding alone would move each of them by more than that distance.
 */
#define TF_CLUSTER_FACTOR 10.0

/* The widest group that is looked for: beyond 8 coincident roots the ring
 * radius eps^(1/8) = 1e-2 no longer separates clusters from neighbours. */
#define TF_CLUSTER_MAX 8

static void merge_clusters(double complex *r, size_t n)
{
    size_t i, j, idx[TF_CLUSTER_MAX];
    unsigned char *done = calloc(n ? n : 1, 1);

    if (done == NULL)
        return; /* the roots stay as computed: correct, only less accurate */
    for (i = 0; i < n; i++) {
        double complex mean;
        double spread = 0.0,
               radius = cabs(r[i]) * TF_CLUSTER_FACTOR * pow(DBL_EPSILON, 1.0 / TF_CLUSTER_MAX);
        size_t m = 0, up = 0, down = 0, g;

        if (done[i] || r[i] == 0.0)
            continue;
        for (j = i; j < n && m < TF_CLUSTER_MAX; j++)
            if (!done[j] && cabs(r[j] - r[i]) <= radius)
                idx[m++] = j;
        /* Shrink the candidate group until its spread fits its size. */
        while (m >= 2) {
            double sre = 0.0, sim = 0.0;

            for (g = 0; g < m; g++) {
                sre += creal(r[idx[g]]);
                sim += cimag(r[idx[g]]);
            }
            mean = CMPLX(sre / (double)m, sim / (double)m);
            spread = 0.0;
            for (g = 0; g < m; g++)
                spread = fmax(spread, cabs(r[idx[g]] - mean));
            if (spread <= TF_CLUSTER_FACTOR * cabs(mean) * pow(DBL_EPSILON, 1.0 / (double)m))
                break;
            /* Drop the member farthest from r[i]. */
            {
                size_t far = 1;

                for (g = 2; g < m; g++)
                    if (cabs(r[idx[g]] - r[i]) > cabs(r[idx[far]] - r[i]))
                        far = g;
                idx[far] = idx[--m];
            }
        }
        if (m < 2) {
            done[i] = 1;
            continue;
        }
        for (g = 0; g < m; g++) {
            up += cimag(r[idx[g]]) > 0.0;
            down += cimag(r[idx[g]]) < 0.0;
        }
        /* A group closed under conjugation has a real mean. */
        if (up == down)
            mean = creal(mean);
        for (g = 0; g < m; g++) {
            r[idx[g]] = mean;
            done[idx[g]] = 1;
        }
    }
    free(done);
}

int tf_zpk_eig(double *a, size_t n, double complex *w, char *err)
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
done:
    free(wr);
    free(wi);
    free(scale);
    free(rce);
    free(rcv);
    return rc;
}

/* Whether the model has no damper at all (every damping coefficient 0). */
static int undamped(const tf_ss *ss)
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
            s[i + j * nd] = ss->kmat[i + j * nd] / sqrt(ss->mvec[i] * ss->mvec[j]);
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

int tf_zpk_poles(const tf_ss *ss, double complex *pole, char *err)
{
    size_t n = ss->n, i, nz = ss->n_zero_poles;
    double *a = NULL; /* eig overwrites its matrix: a copy of A */
    double tol;
    int rc;

    if (undamped(ss)) {
        rc = undamped_poles(ss, pole, err);
    } else if ((a = malloc(n * n * sizeof *a)) == NULL) {
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    } else {
        memcpy(a, ss->a, n * n * sizeof *a);
        rc = tf_zpk_eig(a, n, pole, err);
    }
    if (rc != TF_OK)
        goto done;
    sort_roots(pole, n);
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
done:
    free(a);
    return rc;
}

/* Breadth-first distances in the graph of A's nonzeros (an edge j -> i
 * where a_ij != 0) from the states marked in start[] (forward) or, with
 * back set, to them (backward), into d[0..n) (n: unreachable). */
static void state_bfs(size_t n, const double *a, const double *start, int back, size_t *d,
                      size_t *queue)
{
    size_t head = 0, tail = 0, i, x;

    for (i = 0; i < n; i++) {
        d[i] = start[i] != 0.0 ? 0 : n;
        if (d[i] == 0)
            queue[tail++] = i;
    }
    while (head < tail) {
        x = queue[head++];
        for (i = 0; i < n; i++) {
            double e = back ? a[x + i * n] : a[i + x * n];

            if (e != 0.0 && d[i] == n) {
                d[i] = d[x] + 1;
                queue[tail++] = i;
            }
        }
    }
}

/*
 * The relative degree r and the first nonzero Markov parameter
 * c A^(r-1) b = gain 2^gexp, from the structure rather than by testing
 * powers against 0.  r - 1 is the length of the shortest walk from b's
 * states to c's in the graph of A's nonzeros (exact: 2 plus the shortest
 * path of links from force to output, a damper costing 1 and a spring
 * alone 2).  Every walk of that length is a shortest one, so it visits only
 * states at forward distance d and backward distance r - 1 - d at its
 * step d, and it has no diagonal step: its product is positive (the
 * off-diagonal entries of A are k/m, c/m and 1), the sum does not cancel,
 * and the powers are formed on those states alone, scaled by powers of 2
 * (exactly) so that a long chain neither overflows nor underflows.
 */
static int markov(size_t n, const double *a, const double *b, const double *c, size_t *reldeg,
                  double *gain, int *gexp, char *err)
{
    size_t i, j, r, step, best = n, *fwd = malloc(n * sizeof *fwd);
    size_t *bwd = malloc(n * sizeof *bwd), *queue = malloc(n * sizeof *queue);
    double *v = malloc(n * sizeof *v), *t = malloc(n * sizeof *t), s = 0.0;
    int rc = TF_OK, e, total = 0;

    if (!v || !t || !fwd || !bwd || !queue) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    state_bfs(n, a, b, 0, fwd, queue);
    state_bfs(n, a, c, 1, bwd, queue);
    for (i = 0; i < n; i++)
        if (c[i] != 0.0 && fwd[i] < best)
            best = fwd[i];
    if (best == n) {
        rc = tf_status_set(err, TF_EINPUT,
                           "an output does not respond to the force (all Markov "
                           "parameters are 0)");
        goto done;
    }
    r = best + 1;
    for (i = 0; i < n; i++)
        v[i] = fwd[i] == 0 && bwd[i] == best ? b[i] : 0.0;
    for (step = 1; step <= best; step++) {
        double big = 0.0;

        memset(t, 0, n * sizeof *t);
        for (j = 0; j < n; j++)
            if (v[j] != 0.0)
                for (i = 0; i < n; i++)
                    t[i] += a[i + j * n] * v[j];
        for (i = 0; i < n; i++) {
            if (fwd[i] != step || bwd[i] != best - step)
                t[i] = 0.0;
            big = fmax(big, fabs(t[i]));
        }
        if (big > 0.0) {
            frexp(big, &e);
            for (i = 0; i < n; i++)
                t[i] = ldexp(t[i], -e);
            total += e;
        }
        memcpy(v, t, n * sizeof *v);
    }
    for (i = 0; i < n; i++)
        s += c[i] * v[i];
    if (s == 0.0) {
        rc = tf_status_set(err, TF_ENUMERIC,
                           "the first nonzero Markov parameter (r = %zu) "
                           "underflows",
                           r);
        goto done;
    }
    *reldeg = r;
    *gain = s;
    *gexp = total;
done:
    free(v);
    free(t);
    free(fwd);
    free(bwd);
    free(queue);
    return rc;
}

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

/* Makes each root with a positive imaginary part and its partner (the
 * nearest root to its conjugate) exact conjugates. */
static void exact_conjugates(double complex *r, size_t n)
{
    size_t i, j, best;

    for (i = 0; i < n; i++) {
        double bd = INFINITY;

        if (cimag(r[i]) <= 0.0)
            continue;
        best = n;
        for (j = 0; j < n; j++)
            if (cimag(r[j]) < 0.0 && cabs(r[j] - conj(r[i])) < bd) {
                bd = cabs(r[j] - conj(r[i]));
                best = j;
            }
        if (best < n)
            r[best] = conj(r[i]);
    }
}

static int cmp_finite(const void *pa, const void *pb)
{
    const gen_eig *a = pa, *b = pb;

    return a->finite > b->finite ? -1 : a->finite < b->finite ? 1 : 0;
}

/*
 * The fallback: the nz most finite generalized eigenvalues of the whole
 * system pencil ([A b; c 0], [I 0; 0 0]) (LAPACKE_dggevx, balanced), the
 * r + 1 infinite ones told apart by the count nz = n - r.
 */
/* Fills the (n+1) x (n+1) system pencil ([A b; c 0], [I 0; 0 0]) into a
 * and b (column-major, zeroed by the caller). */
static void system_pencil(size_t n, const double *a0, const double *b0, const double *c0, double *a,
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

static int whole_pencil_zeros(size_t n, const double *a0, const double *b0, const double *c0,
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
    system_pencil(n, a0, b0, c0, a, b);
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
    exact_conjugates(zero, nz);
    sort_roots(zero, nz);
    merge_clusters(zero, nz);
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
static int pencil_zeros(size_t n, const double *a0, const double *b0, const double *c0, size_t r,
                        double complex *zero, char *err)
{
    size_t m = n, nz = n - r, i, j, step;
    lapack_int ln = (lapack_int)n, ilo, ihi, info;
    double *a = malloc(n * n * sizeof *a), *b = malloc(n * sizeof *b), *c = malloc(n * sizeof *c);
    double *u = malloc(n * sizeof *u), *w = malloc(n * sizeof *w), *sc = malloc(n * sizeof *sc);
    double *f = NULL, *g = NULL, *ar = NULL, *ai = NULL, *be = NULL;
    double beta, tau;
    int rc = TF_OK;

    if (!a || !b || !c || !u || !w || !sc) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    memcpy(a, a0, n * n * sizeof *a);
    memcpy(b, b0, n * sizeof *b);
    memcpy(c, c0, n * sizeof *c);
    info = LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', ln, a, ln, &ilo, &ihi, sc);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dgebal failed (info = %d)", (int)info);
        goto done;
    }
    /* A := D^-1 A D, so b := D^-1 b and c := c D. */
    for (i = 0; i < n; i++) {
        b[i] /= sc[i];
        c[i] *= sc[i];
    }
    for (step = 1; step < r; step++) {
        tau = house_last(b, m, u, &beta);
        house_sim(a, n, m, u, tau, w);
        /* The new input is the last column of H A H above its last row;
         * the new output drops c's last entry (exactly 0 by c b = 0). */
        for (i = 0; i + 1 < m; i++)
            b[i] = a[i + (m - 1) * n];
        house_row(c, m, u, tau);
        m--;
    }
    if (nz == 0)
        goto done;
    tau = house_last(b, m, u, &beta);
    house_sim(a, n, m, u, tau, w);
    house_row(c, m, u, tau);
    /* F = [A; c] (m x m, c as the last row, over A's first m - 1 rows) and
     * G = [I 0; 0 0]; then F := F Z, G := G Z with Z c' -> delta e_m. */
    f = malloc(m * m * sizeof *f);
    g = calloc(m * m, sizeof *g);
    ar = malloc(m * sizeof *ar);
    ai = malloc(m * sizeof *ai);
    be = malloc(m * sizeof *be);
    if (!f || !g || !ar || !ai || !be) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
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
    for (i = 0; i < nz; i++) {
        if (!(fabs(be[i]) > 0.0) || !isfinite(ar[i] / be[i]) || !isfinite(ai[i] / be[i])) {
            /* gamma = c b / beta was lost to rounding (a first Markov
             * parameter far below |c| |A|^(r-1) |b|): the whole pencil,
             * balanced, is the better-scaled problem then. */
            rc = whole_pencil_zeros(n, a0, b0, c0, nz, zero, err);
            goto done;
        }
        zero[i] = CMPLX(ar[i] / be[i], ai[i] / be[i]);
    }
    /* dggev returns a pair as (alphar +- i alphai) / beta with alphar to
     * rounding only; make the conjugates exact. */
    for (i = 0; i + 1 < nz; i++)
        if (ai[i] > 0.0 && ai[i + 1] < 0.0) {
            zero[i + 1] = conj(zero[i]);
            i++;
        }
    sort_roots(zero, nz);
    merge_clusters(zero, nz);
    sort_roots(zero, nz);
done:
    free(a);
    free(b);
    free(c);
    free(u);
    free(w);
    free(sc);
    free(f);
    free(g);
    free(ar);
    free(ai);
    free(be);
    return rc;
}

/*
 * Zeros by the structure of the model.  The displacement of mass j per unit
 * force at mass f is [D(s)^-1]_jf with D(s) = M s^2 + B s + K, whose graph
 * is the link graph: its numerator is the (f, j) cofactor of D.  When a
 * link e = (u, v) with impedance z_e = c s + k is a bridge that separates
 * f (on u's side, Gf) from j (on v's side, Gj), the rank-one coupling
 * gives, by the Sherman-Morrison formula, the exact factorisation
 *
 *   N_jf(D) = z_e  N_uf(D[Gf])  N_jv(D[Gj]),
 *
 * where D[G] is the principal submatrix (the masses of G with every link
 * leaving G acting as a link to ground).  So every bridge on the way from
 * force to output contributes its zero -k/c exactly (0 for a damper alone,
 * none for a spring alone), and the rest splits into smaller problems,
 * solved by the pencil (pencil_zeros) once no bridge is left.  A chain or
 * tree of masses is thereby reduced to links and clamped subsystems: the
 * zeros -k/c of lightly damped links, far beyond |A|, and the multiple
 * zeros of equal links, which no normwise-stable method on the whole
 * pencil can deliver, come out exact.
 */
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
    system_pencil(n, a0, b0, c0, a, b);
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
 * The n - r zeros of (a, b, c) by two methods: the deflated pencil
 * (pencil_zeros: no infinite eigenvalue left to mix with large finite
 * zeros) and the whole balanced pencil (whole_pencil_zeros: dggevx's
 * two-sided scaling keeps zeros far beyond |A| that orthogonal deflation of
 * a badly scaled A loses).  Where they agree the deflated set is used;
 * where a zero differs by more than TF_ZERO_AGREE, the set whose worst
 * differing zero leaves the balanced Rosenbrock matrix nearer to singular
 * is used (on a random lightly damped model with zeros near 3.6e6 and |A|
 * near 1e5 the deflation was off by 6e-7, the whole pencil by 1e-15, and
 * the balanced residuals were 2e-24 and 3e-26; unbalanced, they ranked
 * the two the other way).
 */
static int best_zeros(size_t n, const double *a, const double *b, const double *c, size_t r,
                      double complex *zero, char *err)
{
    size_t nz = n - r, m = n + 1, i, j;
    double complex *zw = malloc((nz ? nz : 1) * sizeof *zw), *p = NULL;
    double *diff = malloc((nz ? nz : 1) * sizeof *diff), resd = 0.0, resw = 0.0;
    size_t *partner = malloc((nz ? nz : 1) * sizeof *partner), judged;
    lapack_int *ipiv = NULL;
    double *ls = malloc(m * sizeof *ls), *rs = malloc(m * sizeof *rs);
    unsigned char *used = calloc(nz ? nz : 1, 1);
    char msg[TF_ERRLEN];
    int rd, rw, rc = TF_OK, differ = 0;

    if (zw == NULL || used == NULL || ls == NULL || rs == NULL || diff == NULL || partner == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    rd = pencil_zeros(n, a, b, c, r, zero, err);
    rw = rd == TF_ENOMEM ? rd : whole_pencil_zeros(n, a, b, c, nz, zw, msg);
    if (rd == TF_ENOMEM || rw == TF_ENOMEM) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if (rd != TF_OK || rw != TF_OK) {
        if (rd != TF_OK && rw == TF_OK)
            memcpy(zero, zw, nz * sizeof *zero);
        rc = rd != TF_OK && rw != TF_OK ? rd : TF_OK;
        goto done;
    }
    p = malloc(m * m * sizeof *p);
    ipiv = malloc(m * sizeof *ipiv);
    if (!p || !ipiv || pencil_scales(n, a, b, c, ls, rs) != TF_OK) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    for (i = 0; i < nz; i++) {
        size_t best = nz;
        double bd = INFINITY;

        for (j = 0; j < nz; j++)
            if (!used[j] && cabs(zw[j] - zero[i]) < bd) {
                bd = cabs(zw[j] - zero[i]);
                best = j;
            }
        used[best] = 1;
        partner[i] = best;
        diff[i] = bd / cabs(zero[i]);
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
        resd = fmax(resd, rosenbrock(n, a, b, c, ls, rs, zero[worst], p, ipiv));
        resw = fmax(resw, rosenbrock(n, a, b, c, ls, rs, zw[partner[worst]], p, ipiv));
    }
    if (differ && resw < resd)
        memcpy(zero, zw, nz * sizeof *zero);
done:
    free(zw);
    free(used);
    free(ls);
    free(rs);
    free(p);
    free(ipiv);
    free(diff);
    free(partner);
    return rc;
}

/* Masses i != j are joined by a link (exact: the off-diagonals of B and K
 * are sums of link values, zero only where there is none). */
static int joined(const tf_ss *ss, size_t i, size_t j)
{
    size_t nd = ss->n_dof;

    return ss->bmat[i + j * nd] != 0.0 || ss->kmat[i + j * nd] != 0.0;
}

/* The link graph of the degrees of freedom, read off B and K (parallel
 * links are one entry there, as they are one impedance c s + k). */
static int ss_graph(const tf_ss *ss, tf_graph **out)
{
    size_t nd = ss->n_dof, i, q, ne = 0;
    tf_graph_edge *e;
    int rc;

    for (i = 0; i < nd; i++)
        for (q = i + 1; q < nd; q++)
            ne += joined(ss, i, q);
    if ((e = malloc((ne ? ne : 1) * sizeof *e)) == NULL)
        return TF_ENOMEM;
    ne = 0;
    for (i = 0; i < nd; i++)
        for (q = i + 1; q < nd; q++)
            if (joined(ss, i, q)) {
                e[ne].a = i;
                e[ne].b = q;
                e[ne++].spring = ss->kmat[i + q * nd] != 0.0;
            }
    rc = tf_graph_alloc(nd, e, ne, out, NULL);
    free(e);
    return rc;
}

/* The state space (paper's interleaved order) of the masses member[0..m)
 * with every other link to ground, force at mass f, output at mass j. */
static void sub_ss(const tf_ss *ss, const size_t *member, size_t m, size_t f, size_t j, double *a,
                   double *b, double *c)
{
    size_t nd = ss->n_dof, n = 2 * m, p, q;

    memset(a, 0, n * n * sizeof *a);
    memset(b, 0, n * sizeof *b);
    memset(c, 0, n * sizeof *c);
    for (p = 0; p < m; p++) {
        size_t mp = member[p];

        for (q = 0; q < m; q++) {
            size_t mq = member[q];

            a[2 * p + 2 * q * n] = -ss->bmat[mp + mq * nd] / ss->mvec[mp];
            a[2 * p + (2 * q + 1) * n] = -ss->kmat[mp + mq * nd] / ss->mvec[mp];
        }
        a[2 * p + 1 + 2 * p * n] = 1.0;
        if (mp == f)
            b[2 * p] = 1.0 / ss->mvec[mp];
        if (mp == j)
            c[2 * p + 1] = 1.0;
    }
}

/* The zeros of the block of masses labelled lab in block[], from mass f to
 * mass j, appended at zero[*nz..] (at most cap in all); member is scratch
 * of n_dof entries. */
static int block_zeros(const tf_ss *ss, const size_t *block, size_t lab, size_t f, size_t j,
                       size_t *member, double complex *zero, size_t *nz, size_t cap, char *err)
{
    size_t nd = ss->n_dof, m = 0, n, r = 0, v;
    double *a, *b, *c, gain;
    int gexp;
    int rc;

    for (v = 0; v < nd; v++)
        if (block[v] == lab)
            member[m++] = v;
    n = 2 * m;
    a = malloc(n * n * sizeof *a);
    b = malloc(n * sizeof *b);
    c = malloc(n * sizeof *c);
    if (!a || !b || !c) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    sub_ss(ss, member, m, f, j, a, b, c);
    if ((rc = markov(n, a, b, c, &r, &gain, &gexp, err)) != TF_OK)
        goto done;
    if (*nz + (n - r) > cap) {
        rc = tf_status_set(err, TF_ENUMERIC, "the structured zero count exceeds n - r");
        goto done;
    }
    if ((rc = best_zeros(n, a, b, c, r, zero + *nz, err)) == TF_OK)
        *nz += n - r;
done:
    free(a);
    free(b);
    free(c);
    return rc;
}

/*
 * Zeros by the structure of the model.  The displacement of mass j per unit
 * force at mass f is [D(s)^-1]_jf with D(s) = M s^2 + B s + K, whose graph
 * is the link graph, so its numerator is the (f, j) cofactor of D.  When a
 * link e = (u, v) with impedance z_e = c s + k is a bridge that separates f
 * (on u's side, Gf) from j (on v's side, Gj), the rank-one coupling gives,
 * by the Sherman-Morrison formula, the exact factorisation
 *
 *   N_jf(D) = z_e  N_uf(D[Gf])  N_jv(D[Gj]),
 *
 * D[G] the principal submatrix (the masses of G, every link leaving G
 * acting as a link to ground).  Cutting every bridge that separates f from
 * j (tf_graph_separating) leaves blocks with no such bridge inside, whose
 * zeros come from the system pencil (pencil_zeros).  Every such bridge
 * contributes its zero -k/c exactly (0 for a damper alone, none for a
 * spring alone): the zeros of lightly damped links far beyond |A|, and the
 * multiple zeros of equal links, which no normwise-stable method on the
 * whole pencil delivers, come out exact, and a chain or tree reduces to
 * links and small clamped subsystems.  It needs every mass joined to f
 * (masses out of its reach add their own poles as cancelling zeros, which
 * only the whole pencil counts): TF_EINPUT otherwise.
 */
static int split_zeros(const tf_ss *ss, tf_graph *g, size_t f, size_t j, double complex *zero,
                       size_t *nz, size_t cap, char *err)
{
    size_t nd = ss->n_dof, nb, b, v;
    size_t *s = malloc(4 * nd * sizeof *s), *near_to = s, *near_from = s + nd, *block = s + 2 * nd;
    int rc = TF_OK;

    if (s == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    nb = tf_graph_separating(g, f, j, near_to, near_from, block);
    for (v = 0; v < nd && nb != TF_GRAPH_NONE; v++)
        if (block[v] == TF_GRAPH_NONE)
            nb = TF_GRAPH_NONE;
    if (nb == TF_GRAPH_NONE) {
        rc = tf_status_set(err, TF_EINPUT, "a mass is not joined to the force");
        goto done;
    }
    /* Each bridge gives its exact zero, in order from j toward f. */
    for (b = 0; b < nb; b++) {
        double cc = -ss->bmat[near_from[b] + near_to[b] * nd];
        double kk = -ss->kmat[near_from[b] + near_to[b] * nd];

        if (cc != 0.0) {
            if (*nz >= cap) {
                rc = tf_status_set(err, TF_ENUMERIC, "structured zero count exceeds n - r");
                goto done;
            }
            zero[(*nz)++] = kk == 0.0 ? 0.0 : -kk / cc;
        }
    }
    /* Block b is entered (from f's side) at near_to[b], or at f, and left
     * toward j at near_from[b - 1], or at j. */
    for (b = 0; b <= nb && rc == TF_OK; b++)
        rc = block_zeros(ss, block, b, b < nb ? near_to[b] : f, b == 0 ? j : near_from[b - 1],
                         s + 3 * nd, zero, nz, cap, err);
done:
    free(s);
    return rc;
}

/*
 * Without dampers H(s) is a function of s^2, so its zeros come as z, -z:
 * pairs on the imaginary axis, real pairs +-sigma, or quadruples.  A zero
 * within TF_AXIS_TOL |z| of the axis is put on it: rounding leaves axis
 * zeros 1e-15 |z| off it (1e-8 |z| for a double one) on either side, and
 * the side decides which way the phase turns at the antiresonance; a true
 * quadruple that close to the axis is not resolved from a double axis zero
 * in double precision anyway.
 */
#define TF_AXIS_TOL 1e-9

static void axis_zeros(double complex *zero, size_t nz)
{
    size_t i;

    for (i = 0; i < nz; i++)
        if (fabs(creal(zero[i])) <= TF_AXIS_TOL * cabs(zero[i]))
            zero[i] = CMPLX(0.0, cimag(zero[i]));
}

/*
 * The n - r finite zeros of output k into zero[0..n-r).  The structured
 * split (split_zeros) is used where it applies and finds exactly n - r
 * zeros; otherwise the whole system pencil.  With on_axis (an undamped
 * model) the zeros next to the imaginary axis are put on it (axis_zeros).
 */
static int output_zeros(const tf_ss *ss, size_t k, size_t r, int on_axis, double complex *zero,
                        char *err)
{
    size_t n = ss->n, nz = 0;
    tf_graph *g = NULL;
    char msg[TF_ERRLEN];
    int rc;

    if (ss_graph(ss, &g) != TF_OK)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    rc = split_zeros(ss, g, ss->force, ss->output[k], zero, &nz, n - r, msg);
    if (rc == TF_ENOMEM) {
        tf_status_set(err, rc, "out of memory");
        goto done;
    }
    if (rc != TF_OK || nz != n - r)
        rc = best_zeros(n, ss->a, ss->b, ss->c + k * n, r, zero, msg);
    if (rc == TF_OK && on_axis)
        axis_zeros(zero, n - r);
    if (rc == TF_OK)
        sort_roots(zero, n - r);
    else
        tf_status_set(err, rc, "output %zu: %s", k + 1, msg);
done:
    tf_graph_free(g);
    return rc;
}

int tf_zpk_build(const tf_ss *ss, tf_quantity q, tf_zpk **out, char *err)
{
    tf_zpk *z = calloc(1, sizeof *z);
    size_t n = ss->n, k, i, extra = q == TF_ACC ? 2 : q == TF_VEL ? 1 : 0;
    char msg[TF_ERRLEN];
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
    z->undamped = undamped(ss);
    if ((rc = tf_zpk_poles(ss, z->pole, err)) != TF_OK)
        goto fail;
    for (k = 0; k < ss->p; k++) {
        double complex *zk = z->zero + k * n;
        size_t r = 0;

        int gexp = 0;

        if ((rc = markov(n, ss->a, ss->b, ss->c + k * n, &r, &z->gain[k], &gexp, msg)) != TF_OK) {
            tf_status_set(err, rc, "output %zu: %s", k + 1, msg);
            goto fail;
        }
        z->gain[k] = ldexp(z->gain[k], gexp);
        if (!isfinite(z->gain[k]) || z->gain[k] == 0.0) {
            rc = tf_status_set(err, TF_ENUMERIC,
                               "output %zu: the gain c A^(r-1) b (r = %zu) is beyond the range of "
                               "double precision",
                               k + 1, r);
            goto fail;
        }
        /* Velocity and acceleration: s and s^2 times the displacement. */
        for (i = 0; i < extra; i++)
            zk[i] = 0.0;
        if ((rc = output_zeros(ss, k, r, z->undamped, zk + extra, err)) != TF_OK)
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

/*
 * factor_phase puts each right-half-plane root on (90, 270), so a pair of
 * them adds 360 at w -> 0, where (jw - r)(jw - conj r) tends to |r|^2 > 0
 * and the principal phase is 0.  Each pair is taken back by 360, so that a
 * non-minimum-phase pair starts at 0 like MATLAB's and scipy's curves do
 * (an odd root left over keeps its 180: the sign it gives H(0)).  The
 * factored form (fastresp.c) uses the same branches.
 */
double tf_zpk_phase(const tf_zpk *z, size_t k, double omega)
{
    const double complex *zk = z->zero + k * z->n;
    double ph = z->gain[k] < 0.0 ? -180.0 : 0.0;
    size_t i, rhp_zeros = 0, rhp_poles = 0;

    for (i = 0; i < z->n_zero[k]; i++) {
        ph += factor_phase(zk[i], omega);
        rhp_zeros += creal(zk[i]) > 0.0;
    }
    for (i = 0; i < z->n; i++) {
        ph -= factor_phase(z->pole[i], omega);
        rhp_poles += creal(z->pole[i]) > 0.0;
    }
    return ph - 360.0 * ((double)(rhp_zeros / 2) - (double)(rhp_poles / 2));
}

double tf_zpk_zeta(double complex p)
{
    /* + 0.0: an undamped pole (Re p = +0) has zeta 0, not -0. */
    return -creal(p) / cabs(p) + 0.0;
}

int tf_zpk_coeffs(const tf_zpk *z, size_t k, double *num, double *den, char *err)
{
    int rc = tf_poly_from_roots(z->zero + k * z->n, z->n_zero[k], z->gain[k], num, err);

    if (rc == TF_OK)
        rc = tf_poly_from_roots(z->pole, z->n, 1.0, den, err);
    return rc;
}

int tf_zpk_coeff_error(const tf_ss *ss, const tf_zpk *z, const double *const *num,
                       const double *den, const double *omega, size_t nf, double *maxrel, char *err)
{
    size_t p = z->p, i, k;
    double complex *h = malloc((p ? p : 1) * sizeof *h);
    tf_freqresp *fr = NULL;
    int rc;

    if (h == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (k = 0; k < p; k++)
        maxrel[k] = 0.0;
    if ((rc = tf_freqresp_alloc(ss, TF_FREQ_HESS, &fr, err)) != TF_OK)
        goto done;
    for (i = 0; i < nf; i++) {
        double complex s = CMPLX(0.0, omega[i]);
        double complex d = tf_poly_eval(den, z->n, s);

        if ((rc = tf_freqresp_eval(fr, omega[i], h, err)) != TF_OK)
            goto done;
        for (k = 0; k < p; k++) {
            double complex want = tf_freqresp_quantity(h[k], omega[i], z->quantity);
            double complex got = tf_poly_eval(num[k], z->n_zero[k], s) / d;
            double e = cabs(got - want) / cabs(want);

            if (!isfinite(e))
                e = INFINITY;
            maxrel[k] = fmax(maxrel[k], e);
        }
    }
done:
    tf_freqresp_free(fr);
    free(h);
    return rc;
}
