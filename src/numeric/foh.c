/* foh.c: first-order-hold simulation by the matrix exponential of the augmented system. */
#include <complex.h>

#include "tfgen/expm.h"
#include "tfgen/foh.h"
#include "tfgen/status.h"

#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Samples whose modal states are kept for one output product. */
#define TF_FOH_CHUNK 256

typedef struct {
    double h;        /* step, s (0: empty) */
    double *phi;     /* n x n */
    double *g1, *g2; /* n */
    /* modal path, m each: e^(lambda h), beta h phi1(lambda h), beta h phi2(lambda h) */
    double *er, *ei, *c1r, *c1i, *c2r, *c2i;
} step_entry;

struct tf_foh {
    tf_lti *s;
    size_t n, p;
    double anorm; /* |D^-1 A D|_1 of the balanced A: the step tolerance's scale */
    double *dsc;  /* n: the balancing D (dgebal, powers of 2) */
    step_entry cache[TF_FOH_CACHE];
    size_t next_slot; /* round-robin replacement */
    size_t n_expm;
    double *m, *e;       /* (n + 2)^2: augmented matrix and its exponential */
    double *x, *xc, *ax; /* n: state, predicted state, A xc */
    tf_expm *ex;
    int started; /* a sample has been seen */
    double t_last, u_last;
    /* The modal path (foh.h): nm representative eigenvalues (the real ones,
     * and the one with Im > 0 of each pair, weight 2), their beta = V^-1 b,
     * the output matrix C V with the weights (p x nm, column-major), and the
     * modal state. */
    int modal, verified;
    size_t nm;
    double *lr, *li, *wt, *br, *bi, *cr, *ci, *zr, *zi;
    double complex *vfull, *vinv, *lam, *beta; /* all n modes, until verified */
    double *bzr, *bzi;                         /* nm x TF_FOH_CHUNK: a chunk's modal states */
};

static int modal_setup(tf_foh *w, char *err);

/*
 * The diagonal scaling D of A (LAPACKE_dgebal, scaling only, so D is
 * exact powers of 2) and the 1-norm of D^-1 A D.  A mass of 0.45 kg on
 * springs of 1e5 N/m next to a 0.4 Hz filter makes |A|_1 3e7 while the
 * balanced matrix's entries stay below 1e4: the balanced norm is the one
 * that measures how a step-length error delta acts ((delta |A_b|)^2 is
 * the neglected term), and balanced eigenvectors are far better
 * conditioned (rcond 6e-4 instead of 2e-6 for the seated body with three
 * Wk filters).
 */
static int balance(const tf_lti *s, double *dsc, double *norm, char *err)
{
    size_t n = s->n, i, j;
    double *a;
    lapack_int ilo, ihi, info;

    *norm = 0.0;
    if (n == 0)
        return TF_OK;
    a = malloc(n * n * sizeof *a);
    if (a == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    memcpy(a, s->a, n * n * sizeof *a);
    info = LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', (lapack_int)n, a, (lapack_int)n, &ilo, &ihi, dsc);
    if (info != 0) {
        free(a);
        return tf_status_set(err, TF_ELAPACK, "dgebal failed (info = %d)", (int)info);
    }
    for (j = 0; j < n; j++) {
        double col = 0.0;

        for (i = 0; i < n; i++)
            col += fabs(a[i + j * n]);
        if (col > *norm)
            *norm = col;
    }
    free(a);
    return TF_OK;
}

static int alloc_common(const tf_lti *sys, int try_modal, tf_foh **out, char *err)
{
    tf_foh *w;
    size_t n = sys->n, na = n + 2, i;
    int rc;

    *out = NULL;
    w = calloc(1, sizeof *w);
    if (w == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    w->n = n;
    w->p = sys->p;
    rc = tf_lti_copy(sys, &w->s, err);
    if (rc != TF_OK)
        goto fail;
    w->dsc = malloc((n + 1) * sizeof *w->dsc);
    if (w->dsc == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto fail;
    }
    rc = balance(sys, w->dsc, &w->anorm, err);
    if (rc != TF_OK)
        goto fail;
    w->m = calloc(na * na, sizeof *w->m);
    w->e = calloc(na * na, sizeof *w->e);
    w->x = calloc(n + 1, sizeof *w->x);
    w->xc = calloc(n + 1, sizeof *w->xc);
    w->ax = calloc(n + 1, sizeof *w->ax);
    if (!w->m || !w->e || !w->x || !w->xc || !w->ax) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state simulation", n);
        goto fail;
    }
    for (i = 0; i < TF_FOH_CACHE; i++) {
        w->cache[i].phi = calloc(n * n + 1, sizeof *w->cache[i].phi);
        w->cache[i].g1 = calloc(n + 1, sizeof *w->cache[i].g1);
        w->cache[i].g2 = calloc(n + 1, sizeof *w->cache[i].g2);
        if (!w->cache[i].phi || !w->cache[i].g1 || !w->cache[i].g2) {
            rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state simulation", n);
            goto fail;
        }
    }
    rc = tf_expm_alloc(na, &w->ex, err);
    if (rc != TF_OK)
        goto fail;
    if (try_modal && n > 0) {
        rc = modal_setup(w, err);
        if (rc != TF_OK)
            goto fail;
    }
    *out = w;
    return TF_OK;
fail:
    tf_foh_free(w);
    return rc;
}

int tf_foh_alloc(const tf_lti *sys, tf_foh **out, char *err)
{
    return alloc_common(sys, 1, out, err);
}

int tf_foh_alloc_dense(const tf_lti *sys, tf_foh **out, char *err)
{
    return alloc_common(sys, 0, out, err);
}

const char *tf_foh_method_name(const tf_foh *w)
{
    return w->modal ? "modal" : "dense";
}

static void free_verify(tf_foh *w)
{
    free(w->vfull);
    free(w->vinv);
    free(w->lam);
    free(w->beta);
    w->vfull = w->vinv = w->lam = w->beta = NULL;
}

/*
 * Diagonalizes A for the modal path.  Leaves w->modal = 0 (the dense path)
 * when dgeev fails or V is ill conditioned; only allocation failures are
 * errors.
 */
/* Stores dgeev's eigenvalues (wr, wi) and right eigenvectors (vr) as
 * complex lam and vfull; returns 0 when the pairs are not dgeev's. */
static int modal_vectors(tf_foh *w, const double *wr, const double *wi, const double *vr)
{
    size_t n = w->n, i, j;

    for (j = 0; j < n; j++) {
        w->lam[j] = CMPLX(wr[j], wi[j]);
        if (wi[j] == 0.0) {
            for (i = 0; i < n; i++)
                w->vfull[i + j * n] = vr[i + j * n];
        } else if (wi[j] > 0.0 && j + 1 < n) {
            for (i = 0; i < n; i++) {
                w->vfull[i + j * n] = CMPLX(vr[i + j * n], vr[i + (j + 1) * n]);
                w->vfull[i + (j + 1) * n] = CMPLX(vr[i + j * n], -vr[i + (j + 1) * n]);
            }
            w->lam[j + 1] = CMPLX(wr[j + 1], wi[j + 1]);
            j++;
        } else {
            return 0; /* not dgeev's pairing: stay safe */
        }
    }
    return 1;
}

/* vinv = V^-1 and beta = V^-1 D^-1 b through the LU of V (lu, ipiv: n x n
 * and n); returns 0 when V is too ill-conditioned (TF_FOH_MODAL_RCOND) or
 * LAPACK fails. */
static int modal_inverse(tf_foh *w, lapack_complex_double *lu, lapack_int *ipiv)
{
    size_t n = w->n, i, j;
    lapack_int ln = (lapack_int)n, info;
    double anorm = 0.0, rcond = 0.0;

    memcpy(lu, w->vfull, n * n * sizeof *lu);
    for (j = 0; j < n; j++) {
        double col = 0.0;

        for (i = 0; i < n; i++)
            col += cabs(lu[i + j * n]);
        if (col > anorm)
            anorm = col;
    }
    info = LAPACKE_zgetrf(LAPACK_COL_MAJOR, ln, ln, lu, ln, ipiv);
    if (info != 0)
        return 0;
    info = LAPACKE_zgecon(LAPACK_COL_MAJOR, '1', ln, lu, ln, anorm, &rcond);
    if (info != 0 || !(rcond >= TF_FOH_MODAL_RCOND))
        return 0;
    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++)
            w->vinv[i + j * n] = i == j ? 1.0 : 0.0;
        w->beta[j] = w->s->b[j] / w->dsc[j];
    }
    if (LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', ln, ln, lu, ln, ipiv, w->vinv, ln) != 0 ||
        LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', ln, 1, lu, ln, ipiv, w->beta, ln) != 0)
        return 0;
    return 1;
}

/* Allocates the buffers of m modes and the step cache's; returns 0 when one
 * is missing (tf_foh_free frees those made). */
static int modal_buffers(tf_foh *w, size_t m)
{
    size_t p = w->p, i;

    w->lr = calloc(m, sizeof *w->lr);
    w->li = calloc(m, sizeof *w->li);
    w->wt = calloc(m, sizeof *w->wt);
    w->br = calloc(m, sizeof *w->br);
    w->bi = calloc(m, sizeof *w->bi);
    w->zr = calloc(m, sizeof *w->zr);
    w->zi = calloc(m, sizeof *w->zi);
    w->cr = calloc(p * m, sizeof *w->cr);
    w->ci = calloc(p * m, sizeof *w->ci);
    w->bzr = calloc(m * TF_FOH_CHUNK + 1, sizeof *w->bzr);
    w->bzi = calloc(m * TF_FOH_CHUNK + 1, sizeof *w->bzi);
    if (!w->lr || !w->li || !w->wt || !w->br || !w->bi || !w->zr || !w->zi || !w->cr || !w->ci ||
        !w->bzr || !w->bzi)
        return 0;
    for (i = 0; i < TF_FOH_CACHE; i++) {
        step_entry *c = &w->cache[i];

        c->er = calloc(m, sizeof *c->er);
        c->ei = calloc(m, sizeof *c->ei);
        c->c1r = calloc(m, sizeof *c->c1r);
        c->c1i = calloc(m, sizeof *c->c1i);
        c->c2r = calloc(m, sizeof *c->c2r);
        c->c2i = calloc(m, sizeof *c->c2i);
        if (!c->er || !c->ei || !c->c1r || !c->c1i || !c->c2r || !c->c2i)
            return 0;
    }
    return 1;
}

/* One mode per eigenvalue of Im >= 0, a pair weighted 2: its eigenvalue,
 * input and output coefficients. */
static void modal_coefficients(tf_foh *w)
{
    size_t n = w->n, p = w->p, i, j, k;

    for (j = 0, k = 0; j < n; j++) {
        double complex cv;
        size_t q;

        if (cimag(w->lam[j]) < 0.0)
            continue;
        w->lr[k] = creal(w->lam[j]);
        w->li[k] = cimag(w->lam[j]);
        w->wt[k] = cimag(w->lam[j]) > 0.0 ? 2.0 : 1.0;
        w->br[k] = creal(w->beta[j]);
        w->bi[k] = cimag(w->beta[j]);
        for (i = 0; i < p; i++) {
            cv = 0.0;
            for (q = 0; q < n; q++)
                cv += w->s->c[i + q * p] * w->dsc[q] * w->vfull[q + j * n];
            w->cr[i + k * p] = w->wt[k] * creal(cv);
            w->ci[i + k * p] = w->wt[k] * cimag(cv);
        }
        k++;
    }
}

static int modal_setup(tf_foh *w, char *err)
{
    size_t n = w->n, i, j, m = 0;
    lapack_int ln = (lapack_int)n, info, *ipiv = NULL;
    double *a = malloc(n * n * sizeof *a), *wr = malloc(n * sizeof *wr),
           *wi = malloc(n * sizeof *wi), *vr = malloc(n * n * sizeof *vr);
    lapack_complex_double *lu = malloc(n * n * sizeof *lu);
    int rc = TF_OK;

    ipiv = malloc(n * sizeof *ipiv);
    w->vfull = malloc(n * n * sizeof *w->vfull);
    w->vinv = malloc(n * n * sizeof *w->vinv);
    w->lam = malloc(n * sizeof *w->lam);
    w->beta = malloc(n * sizeof *w->beta);
    if (!a || !wr || !wi || !vr || !lu || !ipiv || !w->vfull || !w->vinv || !w->lam || !w->beta) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    /* The balanced A_b = D^-1 A D: its modal coordinates are z = V_b^-1 D^-1 x. */
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++)
            a[i + j * n] = w->s->a[i + j * n] * w->dsc[j] / w->dsc[i];
    info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'V', ln, a, ln, wr, wi, NULL, 1, vr, ln);
    if (info != 0)
        goto dense;
    if (!modal_vectors(w, wr, wi, vr))
        goto dense;
    if (!modal_inverse(w, lu, ipiv))
        goto dense;
    for (j = 0; j < n; j++)
        if (cimag(w->lam[j]) >= 0.0)
            m++;
    m += m % 2; /* an inert last mode (all coefficients 0) pads to even */
    w->nm = m;
    if (!modal_buffers(w, m)) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    modal_coefficients(w);
    w->modal = 1;
    goto done;
dense:
    w->modal = 0;
    free_verify(w);
done:
    free(a);
    free(wr);
    free(wi);
    free(vr);
    free(lu);
    free(ipiv);
    return rc;
}

/* phi1(x) = (e^x - 1)/x = sum x^k/(k+1)! and phi2(x) = (e^x - 1 - x)/x^2 =
 * sum x^k/(k+2)!: by their series, nested, where the closed forms cancel
 * (|x| < 1: 25 terms leave 1/27!), else in closed form. */
static void phis(double complex x, double complex *p1, double complex *p2)
{
    if (cabs(x) < 1.0) {
        double complex s1 = 1.0, s2 = 1.0;
        int k;

        for (k = 25; k >= 1; k--) {
            s1 = 1.0 + x * s1 / (double)(k + 1);
            s2 = 1.0 + x * s2 / (double)(k + 2);
        }
        *p1 = s1;
        *p2 = 0.5 * s2;
    } else {
        *p1 = (cexp(x) - 1.0) / x;
        *p2 = (*p1 - 1.0) / x;
    }
}

void tf_foh_free(tf_foh *w)
{
    size_t i;

    if (w == NULL)
        return;
    for (i = 0; i < TF_FOH_CACHE; i++) {
        step_entry *c = &w->cache[i];

        free(c->phi);
        free(c->g1);
        free(c->g2);
        free(c->er);
        free(c->ei);
        free(c->c1r);
        free(c->c1i);
        free(c->c2r);
        free(c->c2i);
    }
    free_verify(w);
    free(w->lr);
    free(w->li);
    free(w->wt);
    free(w->br);
    free(w->bi);
    free(w->cr);
    free(w->ci);
    free(w->zr);
    free(w->zi);
    free(w->bzr);
    free(w->bzi);
    tf_lti_free(w->s);
    free(w->dsc);
    free(w->m);
    free(w->e);
    free(w->x);
    free(w->xc);
    free(w->ax);
    tf_expm_free(w->ex);
    free(w);
}

void tf_foh_reset(tf_foh *w)
{
    w->started = 0;
    memset(w->x, 0, w->n * sizeof *w->x);
    if (w->modal) {
        memset(w->zr, 0, w->nm * sizeof *w->zr);
        memset(w->zi, 0, w->nm * sizeof *w->zi);
    }
}

size_t tf_foh_exponentials(const tf_foh *w)
{
    return w->n_expm;
}

size_t tf_foh_outputs(const tf_foh *w)
{
    return w->p;
}

/* The dense step of length h into c: the exponential of the augmented
 * matrix M = [[A, b, 0], [0, 0, 1/h], [0, 0, 0]], whose e^(M h) has the
 * blocks of foh.h. */
static int dense_entry(tf_foh *w, double h, step_entry *c, char *err)
{
    size_t n = w->n, na = n + 2, i, j;
    int rc;

    const double *d = w->dsc;

    /* In balanced coordinates (balance() says why): the exponential of a
     * badly scaled A loses digits in its small entries, 1e-9 of the
     * outputs' peaks for the seated body with Wk filters, and D is exact
     * powers of 2, so scaling back costs nothing. */
    memset(w->m, 0, na * na * sizeof *w->m);
    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++)
            w->m[i + j * na] = w->s->a[i + j * n] * d[j] / d[i];
        w->m[j + n * na] = w->s->b[j] / d[j];
    }
    w->m[n + (n + 1) * na] = 1.0 / h;
    rc = tf_expm_eval(w->ex, w->m, h, w->e, NULL, err);
    if (rc != TF_OK)
        return rc;
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++)
            c->phi[i + j * n] = w->e[i + j * na] * d[i] / d[j];
    for (i = 0; i < n; i++) {
        c->g1[i] = w->e[i + n * na] * d[i];
        c->g2[i] = w->e[i + (n + 1) * na] * d[i];
    }
    return TF_OK;
}

/* The modal step of length h into c. */
static void modal_entry(tf_foh *w, double h, step_entry *c)
{
    size_t k;

    for (k = 0; k < w->nm; k++) {
        double complex x = CMPLX(w->lr[k] * h, w->li[k] * h), p1, p2, e;
        double complex bh = CMPLX(w->br[k] * h, w->bi[k] * h);

        phis(x, &p1, &p2);
        e = 1.0 + x * p1; /* e^x, consistent with phi1 */
        if (cabs(x) >= 1.0)
            e = cexp(x);
        c->er[k] = creal(e);
        c->ei[k] = cimag(e);
        c->c1r[k] = creal(bh * p1);
        c->c1i[k] = cimag(bh * p1);
        c->c2r[k] = creal(bh * p2);
        c->c2i[k] = cimag(bh * p2);
    }
}

/* Whether V e^(Lambda h) V^-1, V beta h phi1 and V beta h phi2 (all n
 * modes) reproduce the dense Phi, g1 and g2 in c to TF_FOH_MODAL_TOL of
 * each one's largest entry. */
static int verify(const tf_foh *w, double h, const step_entry *c)
{
    size_t n = w->n, i, j, k;
    double complex *e = malloc(n * sizeof *e), *q1 = malloc(n * sizeof *q1),
                   *q2 = malloc(n * sizeof *q2);
    double mphi = 0.0, mg1 = 0.0, mg2 = 0.0, dphi = 0.0, dg1 = 0.0, dg2 = 0.0;
    int ok = 0;

    if (!e || !q1 || !q2)
        goto done;
    for (j = 0; j < n; j++) {
        double complex p1, p2, x = w->lam[j] * h;

        phis(x, &p1, &p2);
        e[j] = cexp(x);
        q1[j] = w->beta[j] * h * p1;
        q2[j] = w->beta[j] * h * p2;
    }
    for (i = 0; i < n; i++) {
        double complex s1 = 0.0, s2 = 0.0;

        for (j = 0; j < n; j++) {
            double complex s = 0.0;

            for (k = 0; k < n; k++)
                s += w->vfull[i + k * n] * e[k] * w->vinv[k + j * n];
            /* Compared in balanced coordinates, D^-1 Phi D. */
            mphi = fmax(mphi, fabs(c->phi[i + j * n] * w->dsc[j] / w->dsc[i]));
            dphi = fmax(dphi, cabs(s - c->phi[i + j * n] * w->dsc[j] / w->dsc[i]));
            s1 += w->vfull[i + j * n] * q1[j];
            s2 += w->vfull[i + j * n] * q2[j];
        }
        mg1 = fmax(mg1, fabs(c->g1[i] / w->dsc[i]));
        mg2 = fmax(mg2, fabs(c->g2[i] / w->dsc[i]));
        dg1 = fmax(dg1, cabs(s1 - c->g1[i] / w->dsc[i]));
        dg2 = fmax(dg2, cabs(s2 - c->g2[i] / w->dsc[i]));
    }
    ok = dphi <= TF_FOH_MODAL_TOL * mphi && dg1 <= TF_FOH_MODAL_TOL * mg1 &&
         dg2 <= TF_FOH_MODAL_TOL * mg2;
done:
    free(e);
    free(q1);
    free(q2);
    return ok;
}

/* Whether a mode is slow on the step h: |lambda| h below TF_FOH_SLOW_MODE
 * (foh.h says why the modal path cannot take it). */
static int has_slow_mode(const tf_foh *w, double h)
{
    size_t j;

    for (j = 0; j < w->n; j++)
        if (cabs(w->lam[j]) * h < TF_FOH_SLOW_MODE)
            return 1;
    return 0;
}

/* The cached step for h, computing it when none is close enough.  The
 * modal path is confirmed (or abandoned for the dense one) at its first
 * step. */
static int lookup(tf_foh *w, double h, const step_entry **out, char *err)
{
    double scale = w->anorm;
    step_entry *c;
    size_t i;
    int rc;

    for (i = 0; i < TF_FOH_CACHE; i++) {
        c = &w->cache[i];
        if (c->h > 0.0 &&
            fabs(h - c->h) * (scale > 1.0 / c->h ? scale : 1.0 / c->h) <= TF_FOH_STEP_TOL) {
            *out = c;
            return TF_OK;
        }
    }
    c = &w->cache[w->next_slot];
    w->next_slot = (w->next_slot + 1) % TF_FOH_CACHE;
    if (!w->modal || !w->verified) {
        rc = dense_entry(w, h, c, err);
        if (rc != TF_OK)
            return rc;
    }
    if (w->modal) {
        if (!w->verified) {
            if (!has_slow_mode(w, h) && verify(w, h, c))
                w->verified = 1;
            else
                w->modal = 0;
            free_verify(w);
        }
        if (w->modal)
            modal_entry(w, h, c);
    }
    c->h = h;
    w->n_expm++;
    *out = c;
    return TF_OK;
}

/* y = C x + d u for all p outputs. */
static void outputs(const tf_lti *s, const double *x, double u, double *y)
{
    size_t n = s->n, p = s->p, i, j;

    for (i = 0; i < p; i++)
        y[i] = s->d[i] * u;
    for (j = 0; j < n; j++) {
        const double *cj = s->c + j * p;
        double xj = x[j];

        for (i = 0; i < p; i++)
            y[i] += cj[i] * xj;
    }
}

/* r = M v for an n x n column-major M. */
static void matvec(const double *m, const double *v, size_t n, double *r)
{
    size_t i, j;

    memset(r, 0, n * sizeof *r);
    for (j = 0; j < n; j++) {
        const double *mj = m + j * n;
        double vj = v[j];

        if (vj == 0.0)
            continue;
        for (i = 0; i < n; i++)
            r[i] += mj[i] * vj;
    }
}

/*
 * The modal states after one step, from (pr, pi) into (zr, zi), two modes
 * at a time so that the compiler pairs them into vector operations (nm is
 * padded to an even count with an inert mode).
 */
static void advance(const tf_foh *w, const step_entry *c, const double *restrict pr,
                    const double *restrict pi, double *restrict zr, double *restrict zi, double u0,
                    double u1, double du, double delta)
{
    const double *restrict er = c->er, *restrict ei = c->ei, *restrict c1r = c->c1r,
                           *restrict c1i = c->c1i, *restrict c2r = c->c2r, *restrict c2i = c->c2i;
    const double *restrict lr = w->lr, *restrict li = w->li, *restrict br = w->br,
                           *restrict bi = w->bi;
    size_t j, m = w->nm;

    for (j = 0; j < m; j += 2) {
        double ar0 = er[j] * pr[j] - ei[j] * pi[j] + c1r[j] * u0 + c2r[j] * du;
        double ai0 = er[j] * pi[j] + ei[j] * pr[j] + c1i[j] * u0 + c2i[j] * du;
        double ar1 =
            er[j + 1] * pr[j + 1] - ei[j + 1] * pi[j + 1] + c1r[j + 1] * u0 + c2r[j + 1] * du;
        double ai1 =
            er[j + 1] * pi[j + 1] + ei[j + 1] * pr[j + 1] + c1i[j + 1] * u0 + c2i[j + 1] * du;

        /* delta = 0 makes the correction vanish exactly. */
        zr[j] = ar0 + delta * (lr[j] * ar0 - li[j] * ai0 + br[j] * u1);
        zi[j] = ai0 + delta * (lr[j] * ai0 + li[j] * ar0 + bi[j] * u1);
        zr[j + 1] = ar1 + delta * (lr[j + 1] * ar1 - li[j + 1] * ai1 + br[j + 1] * u1);
        zi[j + 1] = ai1 + delta * (lr[j + 1] * ai1 + li[j + 1] * ar1 + bi[j + 1] * u1);
    }
}

/*
 * The modal path over n samples, in chunks of TF_FOH_CHUNK: the scalar
 * recursions of all modes sample by sample into the chunk's columns of
 * modal states, then the outputs of the whole chunk as one matrix product,
 * y = Re(C V Z) + d u (cblas_dgemm).  With delta = h - h_c != 0 each mode
 * adds the first-order correction delta (lambda z + beta u_(k+1)).
 */
static int modal_run(tf_foh *w, const double *t, const double *u, size_t n, double *y, char *err)
{
    size_t m = w->nm, p = w->p, k0, k, j, i;
    int rc;

    for (k0 = 0; k0 < n; k0 += TF_FOH_CHUNK) {
        size_t nb = n - k0 < TF_FOH_CHUNK ? n - k0 : TF_FOH_CHUNK;

        for (k = 0; k < nb; k++) {
            size_t kk = k0 + k;
            double *restrict zr = w->bzr + k * m, *restrict zi = w->bzi + k * m;
            const double *pr = k > 0 ? zr - m : w->zr, *pi = k > 0 ? zi - m : w->zi;

            if (!isfinite(t[kk]) || !isfinite(u[kk]))
                return tf_status_set(err, TF_EINPUT, "sample %zu is not finite (t = %g, u = %g)",
                                     kk, t[kk], u[kk]);
            if (!w->started) {
                for (j = 0; j < m; j++)
                    zr[j] = zi[j] = 0.0;
                w->started = 1;
            } else {
                double h = t[kk] - w->t_last, du, delta, u0 = w->u_last, u1 = u[kk];
                const step_entry *c;

                if (!(h > 0.0))
                    return tf_status_set(err, TF_EINPUT,
                                         "time %.17g s is not after the previous %.17g s", t[kk],
                                         w->t_last);
                rc = lookup(w, h, &c, err);
                if (rc != TF_OK)
                    return rc;
                du = (u1 - u0) * (c->h / h);
                delta = h - c->h;
                advance(w, c, pr, pi, zr, zi, u0, u1, du, delta);
            }
            w->t_last = t[kk];
            w->u_last = u[kk];
        }
        memcpy(w->zr, w->bzr + (nb - 1) * m, m * sizeof *w->zr);
        memcpy(w->zi, w->bzi + (nb - 1) * m, m * sizeof *w->zi);
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)p, (int)nb, (int)m, 1.0, w->cr,
                    (int)p, w->bzr, (int)m, 0.0, y + k0 * p, (int)p);
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, (int)p, (int)nb, (int)m, -1.0, w->ci,
                    (int)p, w->bzi, (int)m, 1.0, y + k0 * p, (int)p);
        for (k = 0; k < nb; k++)
            for (i = 0; i < p; i++) {
                double *yk = y + (k0 + k) * p;

                yk[i] += w->s->d[i] * u[k0 + k];
                if (!isfinite(yk[i]))
                    return tf_status_set(err, TF_ENUMERIC, "the state overflows at t = %g s",
                                         t[k0 + k]);
            }
    }
    return TF_OK;
}

int tf_foh_run(tf_foh *w, const double *t, const double *u, size_t n, double *y, char *err)
{
    size_t ns = w->n, k, i;
    int rc;

    /* The modal path is confirmed or abandoned at the first step (lookup
     * verifies it there): after the rest sample, look the first step up
     * before choosing the path.  Until then the state is at rest in both. */
    if (w->modal && !w->verified && n > 0) {
        if (!w->started) {
            rc = modal_run(w, t, u, 1, y, err);
            if (rc != TF_OK || n == 1)
                return rc;
            return tf_foh_run(w, t + 1, u + 1, n - 1, y + w->p, err);
        }
        if (isfinite(t[0]) && t[0] > w->t_last) {
            const step_entry *c;

            rc = lookup(w, t[0] - w->t_last, &c, err);
            if (rc != TF_OK)
                return rc;
        }
    }
    if (w->modal)
        return modal_run(w, t, u, n, y, err);
    for (k = 0; k < n; k++) {
        if (!isfinite(t[k]) || !isfinite(u[k]))
            return tf_status_set(err, TF_EINPUT, "sample %zu is not finite (t = %g, u = %g)", k,
                                 t[k], u[k]);
        if (w->started) {
            double h = t[k] - w->t_last, du, delta;
            const step_entry *c;

            if (!(h > 0.0))
                return tf_status_set(err, TF_EINPUT,
                                     "time %.17g s is not after the previous %.17g s", t[k],
                                     w->t_last);
            rc = lookup(w, h, &c, err);
            if (rc != TF_OK)
                return rc;
            /* The input's slope is (u_k+1 - u_k)/h; over the cached step
             * h_c it rises by that slope times h_c. */
            du = (u[k] - w->u_last) * (c->h / h);
            matvec(c->phi, w->x, ns, w->xc);
            for (i = 0; i < ns; i++)
                w->xc[i] += c->g1[i] * w->u_last + c->g2[i] * du;
            delta = h - c->h;
            if (delta != 0.0) {
                /* x(t_k + h) = x(t_k + h_c) + delta x'(t_k + h_c) + O(delta^2). */
                matvec(w->s->a, w->xc, ns, w->ax);
                for (i = 0; i < ns; i++)
                    w->xc[i] += delta * (w->ax[i] + w->s->b[i] * u[k]);
            }
            for (i = 0; i < ns; i++) {
                if (!isfinite(w->xc[i]))
                    return tf_status_set(err, TF_ENUMERIC, "the state overflows at t = %g s", t[k]);
                w->x[i] = w->xc[i];
            }
        }
        w->started = 1;
        w->t_last = t[k];
        w->u_last = u[k];
        outputs(w->s, w->x, u[k], y + k * w->p);
    }
    return TF_OK;
}
