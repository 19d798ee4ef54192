/* freqresp.c: Hessenberg (Laub 1981) and dense-LU frequency responses; grids; Bode helpers. */
#include "tfgen/freqresp.h"
#include "numeric/freqresp_hess.h"
#include "tfgen/status.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/*
 * A solve whose smallest pivot is below TF_POLE_TOL times the scale of
 * (jwI - H) has a condition number above about 1 / (1e3 eps): the response
 * would carry a relative error above about 1e-3, so jw is reported as at a
 * pole instead of printed as noise.
 */
#define TF_POLE_TOL (1e3 * DBL_EPSILON)

struct tf_freqresp {
    tf_freq_method method;
    size_t n, p;
    double norm;     /* 1-norm of the (balanced) A, scale of the pivot test */
    double *negh;    /* HESS: -H, row-major n x n (row i at negh + i n) */
    double *g;       /* HESS: Q' D^-1 b;  LU: b */
    double *cq;      /* C, p rows of n (original coordinates) */
    double *ur, *ui; /* HESS: U of the LU of (jwI - H), row-major */
    double *xr, *xi; /* HESS: right-hand side, then solution */
    double *cr, *ci; /* HESS: the carried row during elimination */
    double *q;       /* HESS: Q, column-major n x n */
    double *scale;   /* HESS: D, the balancing scale factors */
    double *b;       /* HESS: b, for the residual */
    double *sr, *si; /* HESS: full state x in original coordinates */
    double *rr, *ri; /* HESS: residual, then Q' D^-1 residual */
    size_t *arow;    /* HESS: A's nonzeros by row (CSR): row i at aval[arow[i]..arow[i+1]) */
    size_t *acol;
    double *aval;
    double complex *last;           /* HESS: outputs before the latest correction */
    double abal;                    /* HESS: max row sum of |D^-1 A D| (the series' rate) */
    double *dc;                     /* HESS: p: sum_i |c_ki| d_i (the series' tail bound) */
    size_t rowmax;                  /* HESS: most nonzeros in a row of A */
    double *tr, *tn, *ts, *tsn;     /* HESS: the series' terms and their bounds */
    double *mag, *gmag;             /* HESS: p each, the series' error bounds */
    tf_freqresp *dbl;               /* HESS: the doubled system, made on first use */
    double complex *hg;             /* HESS: 2p, the doubled system's outputs */
    tf_freqresp *defl;              /* HESS: the deflated system (no eigenvalue at 0), or NULL */
    double *nul1, *nul2;            /* HESS: p: the part at 0 is nul1 / (jw) + nul2 / (jw)^2 */
    double wdefl;                   /* HESS: below this w the deflated system is tried first */
    double *a;                      /* LU: A, column-major */
    lapack_complex_double *t, *rhs; /* LU: jwI - A and b */
    lapack_int *ipiv;
    unsigned char *szero; /* p: 1 where the output is structurally zero (see mark_zero) */
    lapack_complex_double *gt, *gy, *gz; /* HESS: the graded fallback's LU, solution, adjoint */
    double *gu;                          /* HESS: its residual's rounding bound */
    lapack_int *gpiv;                    /* HESS: its pivots (all made on first use) */
};

static double norm1(const double *a, size_t n)
{
    double best = 0.0;
    size_t i, j;

    for (j = 0; j < n; j++) {
        double s = 0.0;

        for (i = 0; i < n; i++)
            s += fabs(a[i + j * n]);
        if (s > best)
            best = s;
    }
    return best;
}

/* Allocates the Hessenberg workspace's buffers (those tf_freqresp_free
 * frees) for ss's sizes; returns 0 when one is missing. */
static int hess_buffers(tf_freqresp *w, const tf_ss *ss)
{
    size_t n = ss->n, p = ss->p, i, k;

    w->negh = malloc(n * n * sizeof *w->negh);
    w->g = malloc(n * sizeof *w->g);
    w->cq = malloc(p * n * sizeof *w->cq);
    w->ur = malloc(n * n * sizeof *w->ur);
    w->ui = malloc(n * n * sizeof *w->ui);
    w->xr = malloc(n * sizeof *w->xr);
    w->xi = malloc(n * sizeof *w->xi);
    w->cr = malloc(n * sizeof *w->cr);
    w->ci = malloc(n * sizeof *w->ci);
    w->b = malloc(n * sizeof *w->b);
    w->sr = malloc(n * sizeof *w->sr);
    w->si = malloc(n * sizeof *w->si);
    w->rr = malloc(n * sizeof *w->rr);
    w->ri = malloc(n * sizeof *w->ri);
    w->arow = malloc((n + 1) * sizeof *w->arow);
    w->last = malloc(p * sizeof *w->last);
    w->dc = malloc(p * sizeof *w->dc);
    w->tr = malloc(n * sizeof *w->tr);
    w->tn = malloc(n * sizeof *w->tn);
    w->ts = malloc(n * sizeof *w->ts);
    w->tsn = malloc(n * sizeof *w->tsn);
    w->mag = malloc(p * sizeof *w->mag);
    w->gmag = malloc(p * sizeof *w->gmag);
    w->hg = malloc(2 * p * sizeof *w->hg);
    for (i = 0, k = 0; i < n * n; i++)
        k += ss->a[i] != 0.0;
    w->acol = malloc((k ? k : 1) * sizeof *w->acol);
    w->aval = malloc((k ? k : 1) * sizeof *w->aval);
    return w->negh && w->g && w->cq && w->ur && w->ui && w->xr && w->xi && w->cr && w->ci && w->b &&
           w->sr && w->si && w->rr && w->ri && w->arow && w->acol && w->aval && w->last && w->dc &&
           w->tr && w->tn && w->ts && w->tsn && w->mag && w->gmag && w->hg;
}

/* Stores A's nonzeros by row (CSR) and the most nonzeros in a row. */
static void csr_rows(tf_freqresp *w, const tf_ss *ss)
{
    size_t n = ss->n, i, j, k;

    for (i = 0, k = 0; i < n; i++) {
        w->arow[i] = k;
        for (j = 0; j < n; j++)
            if (ss->a[i + j * n] != 0.0) {
                w->acol[k] = j;
                w->aval[k++] = ss->a[i + j * n];
            }
    }
    w->arow[n] = k;
    for (i = 0; i < n; i++)
        if (w->arow[i + 1] - w->arow[i] > w->rowmax)
            w->rowmax = w->arow[i + 1] - w->arow[i];
}

/* The scales of the balanced A (h, column-major, scale its D): its 1-norm,
 * its max row sum and the series' tail bounds sum_i |c_ki| d_i. */
static void bounds(tf_freqresp *w, const tf_ss *ss, const double *h, const double *scale)
{
    size_t n = ss->n, p = ss->p, i, j, k;

    w->norm = norm1(h, n);
    for (i = 0; i < n; i++) {
        double r = 0.0;

        for (j = 0; j < n; j++)
            r += fabs(h[i + j * n]);
        if (r > w->abal)
            w->abal = r;
    }
    for (k = 0; k < p; k++) {
        double acc = 0.0;

        for (i = 0; i < n; i++)
            acc += fabs(ss->c[k * n + i]) * scale[i];
        w->dc[k] = acc;
    }
}

/* Stores -H row-major from dgehrd's h, g = Q' D^-1 b from Q (q) and D
 * (scale), and C. */
static void hess_finish(tf_freqresp *w, const tf_ss *ss, const double *h, const double *q,
                        const double *scale)
{
    size_t n = ss->n, p = ss->p, i, j;

    /* -H row-major, zero below the subdiagonal (dgehrd leaves reflectors there). */
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++)
            w->negh[i * n + j] = (j + 1 >= i) ? -h[i + j * n] : 0.0;
    /* g = Q' D^-1 b; outputs are taken from the state in original coordinates. */
    for (j = 0; j < n; j++) {
        double acc = 0.0;

        for (i = 0; i < n; i++)
            acc += q[i + j * n] * ss->b[i] / scale[i];
        w->g[j] = acc;
    }
    memcpy(w->cq, ss->c, p * n * sizeof *w->cq);
}

static int alloc_hess(tf_freqresp *w, const tf_ss *ss, char *err)
{
    size_t n = ss->n;
    double *h = malloc(n * n * sizeof *h), *q = malloc(n * n * sizeof *q);
    double *tau = malloc((n > 1 ? n - 1 : 1) * sizeof *tau), *scale = malloc(n * sizeof *scale);
    lapack_int ilo, ihi, info, ln = (lapack_int)n;
    int rc = TF_OK, ok;

    ok = hess_buffers(w, ss);
    if (!ok || !h || !q || !tau || !scale) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state workspace", n);
        goto done;
    }
    memcpy(w->b, ss->b, n * sizeof *w->b);
    csr_rows(w, ss);
    memcpy(h, ss->a, n * n * sizeof *h);
    /* Scaling only (job 'S'): a diagonal similarity D^-1 A D that evens the
     * row and column norms without permuting, so ilo = 1 and ihi = n. */
    info = LAPACKE_dgebal(LAPACK_COL_MAJOR, 'S', ln, h, ln, &ilo, &ihi, scale);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dgebal failed (info = %d)", (int)info);
        goto done;
    }
    bounds(w, ss, h, scale);
    info = LAPACKE_dgehrd(LAPACK_COL_MAJOR, ln, 1, ln, h, ln, tau);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dgehrd failed (info = %d)", (int)info);
        goto done;
    }
    memcpy(q, h, n * n * sizeof *q);
    info = LAPACKE_dorghr(LAPACK_COL_MAJOR, ln, 1, ln, q, ln, tau);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dorghr failed (info = %d)", (int)info);
        goto done;
    }
    hess_finish(w, ss, h, q, scale);
    w->q = q;
    w->scale = scale;
    q = scale = NULL;
done:
    free(h);
    free(q);
    free(tau);
    free(scale);
    return rc;
}

/*
 * Exact deflation of the eigenvalues at 0.  With w_i the indicators of the
 * q spring-free parts and u_a those of the f floating parts (tf_ss's
 * spring_part and float_part; every floating part is a union of
 * spring-free ones), K w_i = 0 and K u_a = B u_a = 0, so in the state order
 * of ss.h the columns of V,
 *
 *   r_i = (velocity 0, displacement w_i),  g_a = (velocity u_a, displacement 0),
 *
 * span A's generalized null space exactly: A r_i = 0 and A g_a = sum of the
 * r_i inside a, i.e. A V = V N with N nilpotent (N^2 = 0).  The rows
 * (w_i' M, w_i' B) and (0, u_a' M) span its left counterpart (W' A = N' W'
 * in the same sense), so with G = W' V (a small saddle-point matrix:
 * w_i' B w_j, w_i' M u_a, 0, nonsingular because B is positive definite on
 * the spring-free parts of a grounded piece and the part masses are
 * positive) and W = G^-1 W', P = V W is the spectral projector onto the
 * eigenvalues at 0 and
 *
 *   c (sI - A)^-1 b = c V (W b / s + N W b / s^2) + c (sI - A')^-1 (b - V W b),
 *   A' = A - V (N + sigma I) W.
 *
 * The first term is the rigid-body and damper-only motion in closed form;
 * A' equals A on the complement of V and moves the eigenvalues at 0 to
 * -sigma, so the second term is the response of a system without a pole
 * at 0, whose Hessenberg solve stays as accurate as w -> 0 as it is
 * anywhere (the plain solve's error grows like eps |A| / w^2 at a double
 * pole: 0.08 dB at 1e-6 Hz on the paper's model, 98 dB at 1e-9 Hz).
 * Rounding in W only moves P by eps, which changes the result by eps
 * relative to the first term.  The sum is used where it does not cancel
 * (below TF_DEFL_CANCEL), i.e. where the motion at 0 dominates; elsewhere
 * the plain solve is as accurate.
 */
#define TF_DEFL_CANCEL 16.0

/* Fills G (column-major d x d, zeroed) and W' (column-major d x n, zeroed)
 * of the q spring-free and f floating parts, and W' b as wt's last column. */
static int deflation_system(const tf_ss *ss, size_t q, size_t f, double *g, double *wt, char *err)
{
    size_t nd = ss->n_dof, n = ss->n, d = q + f, i, j, k;

    /* G (column-major d x d) and W' (column-major d x n). */
    for (i = 0; i < nd; i++) {
        size_t si = ss->spring_part[i], fi = ss->float_part[i];

        if (si == TF_NO_PART)
            continue; /* grounded by a spring: not in any part */
        if (si >= q || (fi != TF_NO_PART && fi >= f)) {
            return tf_status_set(err, TF_EINPUT, "inconsistent part labels in the state space");
        }
        for (j = 0; j < nd; j++)
            if (ss->spring_part[j] != TF_NO_PART)
                g[si + ss->spring_part[j] * d] += ss->bmat[i + j * nd];
        /* Row si: (w' M, w' B), w' B reaching past the part through dampers. */
        wt[si + (2 * i) * d] += ss->mvec[i];
        for (j = 0; j < nd; j++)
            wt[si + (2 * j + 1) * d] += ss->bmat[i + j * nd];
        if (fi != TF_NO_PART) {
            g[si + (q + fi) * d] += ss->mvec[i];
            g[(q + fi) + si * d] += ss->mvec[i];
            wt[(q + fi) + (2 * i + 1) * d] += ss->mvec[i];
        }
    }
    for (k = 0; k < d; k++) {
        double acc = 0.0;

        for (i = 0; i < n; i++)
            acc += wt[k + i * d] * ss->b[i];
        wt[k + n * d] = acc;
    }
    return TF_OK;
}

/* Z = (N + sigma I) W (column-major d x n) from W (wt), sigma = |A|. */
static void deflation_z(const tf_freqresp *w, const tf_ss *ss, size_t q, const double *wt,
                        double *z)
{
    size_t nd = ss->n_dof, n = ss->n, d = ss->n_zero_poles, i, j, k;

    /* Z = (N + sigma I) W; N maps floating part a onto its spring-free parts. */
    for (i = 0; i < n; i++)
        for (k = 0; k < d; k++)
            z[k + i * d] = w->norm * wt[k + i * d];
    for (j = 0; j < nd; j++) {
        size_t si = ss->spring_part[j], fi = ss->float_part[j];
        int first = 1;

        /* Each spring-free part once: its lowest mass. */
        for (k = 0; k < j && first; k++)
            first = ss->spring_part[k] != si;
        if (si == TF_NO_PART || fi == TF_NO_PART || !first)
            continue;
        for (i = 0; i < n; i++)
            z[si + i * d] += wt[(q + fi) + i * d];
    }
}

/* The deflated system's A' = A - V Z and b' = b - V W b into t (a and b
 * allocated, n x n and n). */
static void deflated_system(const tf_ss *ss, size_t q, const double *wt, const double *z, tf_ss *t)
{
    size_t nd = ss->n_dof, n = ss->n, d = ss->n_zero_poles, i, j, k;

    /* A' = A - V Z and b' = b - V W b: V has one 1 in the row of each state
     * of a part (displacement: its spring-free part, velocity: its floating
     * part). */
    memcpy(t->a, ss->a, n * n * sizeof *t->a);
    memcpy(t->b, ss->b, n * sizeof *t->b);
    for (i = 0; i < nd; i++) {
        size_t part[2] = {ss->float_part[i] == TF_NO_PART ? TF_NO_PART : q + ss->float_part[i],
                          ss->spring_part[i]};

        for (k = 0; k < 2; k++) {
            size_t row = 2 * i + k;

            if (part[k] == TF_NO_PART)
                continue;
            for (j = 0; j < n; j++)
                t->a[row + j * n] -= z[part[k] + j * d];
            t->b[row] -= wt[part[k] + n * d];
        }
    }
}

/* The outputs' parts at 0: nul1 = c V (W b) and nul2 = c V N (W b).  With
 * V's columns r_i = (0, w_i) and g_a = (u_a, 0), c r_i is the sum of the
 * row's displacement entries over spring-free part i, c g_a that of its
 * velocity entries over floating part a, and N g_a the sum of the r_i in
 * a.  The sums are formed per part first, so a row that takes one mass
 * from another of the same part (a relative motion, a link's force) gives
 * exactly 0: the rigid motion cancels exactly, not to rounding. */
static int null_parts(tf_freqresp *w, const tf_ss *ss, size_t q, const double *wt)
{
    size_t n = ss->n, p = ss->p, d = ss->n_zero_poles, nd = ss->n_dof, k, i;
    double *sum = malloc(2 * (d ? d : 1) * sizeof *sum); /* per part: displacement, velocity */

    if (sum == NULL)
        return TF_ENOMEM;
    for (k = 0; k < p; k++) {
        const double *c = ss->c + k * n;
        double n1 = 0.0, n2 = 0.0;

        memset(sum, 0, 2 * d * sizeof *sum);
        for (i = 0; i < nd; i++) {
            size_t si = ss->spring_part[i], fi = ss->float_part[i];

            if (si != TF_NO_PART)
                sum[si] += c[2 * i + 1];
            if (fi != TF_NO_PART) {
                sum[d + q + fi] += c[2 * i];
                sum[q + fi] += c[2 * i + 1]; /* through N: the displacements of part a */
            }
        }
        /* nul1: sum_i (c r_i) (W b)_i + sum_a (c g_a) (W b)_(q+a);
         * nul2: sum_a (c N g_a) (W b)_(q+a). */
        for (i = 0; i < q; i++)
            n1 += sum[i] * wt[i + n * d];
        for (i = q; i < d; i++) {
            n1 += sum[d + i] * wt[i + n * d];
            n2 += sum[i] * wt[i + n * d];
        }
        w->nul1[k] = n1;
        w->nul2[k] = n2;
    }
    free(sum);
    return TF_OK;
}

/* The order of the pole at 0 that output k's response has: 2, 1 or 0
 * (the rigid-body and damper-only motion it sees, exactly 0 when its row
 * cancels over every part, see null_parts). */
int tf_freqresp_origin_order(const tf_freqresp *w, size_t k)
{
    if (w->nul1 == NULL)
        return 0;
    return w->nul2[k] != 0.0 ? 2 : w->nul1[k] != 0.0 ? 1 : 0;
}

static int alloc_deflation(tf_freqresp *w, const tf_ss *ss, char *err)
{
    size_t nd = ss->n_dof, n = ss->n, p = ss->p, q, f, d;
    double *g = NULL, *wt = NULL, *z = NULL;
    lapack_int *ipiv = NULL, info;
    tf_ss t;
    int rc = TF_OK;

    if (ss->spring_part == NULL || ss->float_part == NULL || ss->mvec == NULL || ss->bmat == NULL ||
        ss->output == NULL || n != 2 * nd || ss->n_zero_poles == 0)
        return TF_OK;
    f = ss->n_floating;
    q = ss->n_zero_poles - f;
    d = q + f;
    memset(&t, 0, sizeof t);
    t.n = n;
    t.p = p;
    g = calloc(d * d, sizeof *g);
    wt = calloc(d * (n + 1), sizeof *wt); /* W' then W, d x (n + 1): the last column W b */
    z = malloc(d * n * sizeof *z);
    ipiv = malloc(d * sizeof *ipiv);
    t.a = malloc(n * n * sizeof *t.a);
    t.b = malloc(n * sizeof *t.b);
    t.c = ss->c;
    w->nul1 = calloc(p, sizeof *w->nul1);
    w->nul2 = calloc(p, sizeof *w->nul2);
    if (!g || !wt || !z || !ipiv || !t.a || !t.b || !w->nul1 || !w->nul2) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state workspace", n);
        goto done;
    }
    if ((rc = deflation_system(ss, q, f, g, wt, err)) != TF_OK)
        goto done;
    info = LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)d, (lapack_int)(n + 1), g, (lapack_int)d,
                         ipiv, wt, (lapack_int)d);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dgesv failed on the deflation (info = %d)", (int)info);
        goto done;
    }
    deflation_z(w, ss, q, wt, z);
    deflated_system(ss, q, wt, z, &t);
    if (null_parts(w, ss, q, wt) != TF_OK) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state workspace", n);
        goto done;
    }
    if ((rc = tf_freqresp_alloc(&t, TF_FREQ_HESS, &w->defl, err)) != TF_OK)
        goto done;
    /* Below |A| the motion at 0 can dominate; above it the plain solve is
     * accurate (its error is eps |A| / w^2 relative, at most). */
    w->wdefl = w->norm;
done:
    free(g);
    free(wt);
    free(z);
    free(ipiv);
    free(t.a);
    free(t.b);
    return rc;
}

static int alloc_lu(tf_freqresp *w, const tf_ss *ss, char *err)
{
    size_t n = ss->n;

    w->a = malloc(n * n * sizeof *w->a);
    w->g = malloc(n * sizeof *w->g);
    w->cq = malloc(ss->p * n * sizeof *w->cq);
    w->t = malloc(n * n * sizeof *w->t);
    w->rhs = malloc(n * sizeof *w->rhs);
    w->ipiv = malloc(n * sizeof *w->ipiv);
    if (!w->a || !w->g || !w->cq || !w->t || !w->rhs || !w->ipiv)
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state workspace", n);
    memcpy(w->a, ss->a, n * n * sizeof *w->a);
    memcpy(w->g, ss->b, n * sizeof *w->g);
    memcpy(w->cq, ss->c, ss->p * n * sizeof *w->cq);
    w->norm = norm1(ss->a, n);
    return TF_OK;
}

/* Marks the outputs that no path in A's graph joins to the input: their
 * response is exactly 0 at every frequency (a mass no link chain joins to
 * the force), an answer, not an underflow for check_range to refuse. */
static int mark_zero(tf_freqresp *w, const tf_ss *ss, char *err)
{
    size_t n = ss->n, i, j, k, top = 0;
    size_t *stack = malloc(n * sizeof *stack);
    unsigned char *reach = calloc(n, 1);
    int rc = TF_OK;

    w->szero = calloc(ss->p ? ss->p : 1, 1);
    if (stack == NULL || reach == NULL || w->szero == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    for (i = 0; i < n; i++)
        if (ss->b[i] != 0.0) {
            reach[i] = 1;
            stack[top++] = i;
        }
    while (top > 0) { /* x_j moves when A[j][i] != 0 for a moving x_i */
        i = stack[--top];
        for (j = 0; j < n; j++)
            if (!reach[j] && ss->a[i * n + j] != 0.0) {
                reach[j] = 1;
                stack[top++] = j;
            }
    }
    for (k = 0; k < ss->p; k++) {
        w->szero[k] = 1;
        for (i = 0; i < n; i++)
            if (reach[i] && ss->c[k * n + i] != 0.0)
                w->szero[k] = 0;
    }
done:
    free(stack);
    free(reach);
    return rc;
}

int tf_freqresp_alloc(const tf_ss *ss, tf_freq_method method, tf_freqresp **out, char *err)
{
    tf_freqresp *w = calloc(1, sizeof *w);
    int rc;

    *out = NULL;
    if (w == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    w->method = method;
    w->n = ss->n;
    w->p = ss->p;
    rc = method == TF_FREQ_HESS ? alloc_hess(w, ss, err) : alloc_lu(w, ss, err);
    if (rc == TF_OK)
        rc = mark_zero(w, ss, err);
    if (rc == TF_OK && method == TF_FREQ_HESS)
        rc = alloc_deflation(w, ss, err);
    if (rc != TF_OK) {
        tf_freqresp_free(w);
        return rc;
    }
    *out = w;
    return TF_OK;
}

void tf_freqresp_free(tf_freqresp *w)
{
    if (w == NULL)
        return;
    free(w->negh);
    free(w->g);
    free(w->cq);
    free(w->ur);
    free(w->ui);
    free(w->xr);
    free(w->xi);
    free(w->cr);
    free(w->ci);
    free(w->q);
    free(w->scale);
    free(w->b);
    free(w->sr);
    free(w->si);
    free(w->rr);
    free(w->ri);
    free(w->arow);
    free(w->acol);
    free(w->aval);
    free(w->last);
    free(w->dc);
    free(w->tr);
    free(w->tn);
    free(w->ts);
    free(w->tsn);
    free(w->mag);
    free(w->gmag);
    free(w->hg);
    tf_freqresp_free(w->dbl);
    tf_freqresp_free(w->defl);
    free(w->nul1);
    free(w->nul2);
    free(w->szero);
    free(w->a);
    free(w->t);
    free(w->rhs);
    free(w->ipiv);
    free(w->gt);
    free(w->gy);
    free(w->gz);
    free(w->gu);
    free(w->gpiv);
    free(w);
}

static int at_pole(double omega, char *err)
{
    return tf_status_set(err, TF_ENUMERIC,
                         "frequency %.17g rad/s (%.17g Hz) is at a pole of the model: the "
                         "response is unbounded there",
                         omega, omega / (2.0 * M_PI));
}

/* Back substitution with tf_freqresp_hess_solve's U into (xr, xi); refuses omega as at
 * a pole when a pivot is below TF_POLE_TOL of the scale of (jwI - H). */
static int back_substitute(const tf_freqresp_hess *w, double omega, char *err)
{
    const size_t n = w->n;
    const double *ur = w->ur, *ui = w->ui;
    double *xr = w->xr, *xi = w->xi, minpiv = HUGE_VAL;
    size_t k, j;

    for (k = n; k-- > 0;) {
        const double *uk_r = ur + k * n, *uk_i = ui + k * n;
        double sr = xr[k], si = xi[k], pr = uk_r[k], pi = uk_i[k], d;

        for (j = k + 1; j < n; j++) {
            sr -= uk_r[j] * xr[j] - uk_i[j] * xi[j];
            si -= uk_r[j] * xi[j] + uk_i[j] * xr[j];
        }
        d = pr * pr + pi * pi;
        if (sqrt(d) < minpiv)
            minpiv = sqrt(d);
        if (d == 0.0)
            return at_pole(omega, err);
        xr[k] = (sr * pr + si * pi) / d;
        xi[k] = (si * pr - sr * pi) / d;
    }
    if (minpiv < TF_POLE_TOL * (w->norm + omega))
        return at_pole(omega, err);
    return TF_OK;
}

/*
 * Solves (jwI - H) y = r for upper Hessenberg H, in place: r comes in and
 * y goes out in (xr, xi).  Gaussian elimination with partial pivoting
 * between adjacent rows, in O(n^2).  Row k+1 of (jwI - H) is untouched
 * until step k, so it is read from -H directly; the row that loses the
 * pivot contest is carried (cr, ci) to the next step.  Step k writes the
 * right-hand side's entry k and reads entry k+1, so in place is safe.
 * Complex arithmetic is spelt out in real and imaginary parts, which keeps
 * the inner loops free of the library's NaN-safe complex multiply.
 */
int tf_freqresp_hess_solve(const tf_freqresp_hess *w, double omega, char *err)
{
    const size_t n = w->n;
    const double *negh = w->negh;
    double *ur = w->ur, *ui = w->ui, *cr = w->cr, *ci = w->ci, *xr = w->xr, *xi = w->xi;
    double cxr, cxi;
    size_t k, j;

    /* The carried row starts as row 0 of jwI - H. */
    for (j = 0; j < n; j++) {
        cr[j] = negh[j];
        ci[j] = 0.0;
    }
    ci[0] = omega;
    cxr = xr[0];
    cxi = xi[0];
    for (k = 0; k + 1 < n; k++) {
        const double *nr = negh + (k + 1) * n; /* row k+1: real, plus jw on its diagonal */
        double *uk_r = ur + k * n, *uk_i = ui + k * n;
        double ar = cr[k], ai = ci[k], br = nr[k];
        double gr = xr[k + 1], gi = xi[k + 1];

        if (fabs(br) > hypot(ar, ai)) {
            /* Row k+1 is the pivot row: U row k = row k+1; carried -= (a/b) row k+1. */
            double lr = ar / br, li = ai / br;

            for (j = k; j < n; j++) {
                double vr = nr[j], vi = (j == k + 1) ? omega : 0.0;

                uk_r[j] = vr;
                uk_i[j] = vi;
                cr[j] -= lr * vr - li * vi;
                ci[j] -= lr * vi + li * vr;
            }
            xr[k] = gr;
            xi[k] = gi;
            cxr -= lr * gr - li * gi;
            cxi -= lr * gi + li * gr;
        } else {
            /* The carried row is the pivot row: U row k = carried; new carried =
             * row k+1 - (b/a) carried. */
            double d = ar * ar + ai * ai, lr, li;

            if (d == 0.0)
                return at_pole(omega, err);
            lr = br * ar / d;
            li = -br * ai / d;
            for (j = k; j < n; j++) {
                double vr = cr[j], vi = ci[j];
                double nrj = nr[j], nij = (j == k + 1) ? omega : 0.0;

                uk_r[j] = vr;
                uk_i[j] = vi;
                cr[j] = nrj - (lr * vr - li * vi);
                ci[j] = nij - (lr * vi + li * vr);
            }
            xr[k] = cxr;
            xi[k] = cxi;
            cxr = gr - (lr * xr[k] - li * xi[k]);
            cxi = gi - (lr * xi[k] + li * xr[k]);
        }
    }
    memcpy(ur + (n - 1) * n, cr, n * sizeof *cr);
    memcpy(ui + (n - 1) * n, ci, n * sizeof *ci);
    xr[n - 1] = cxr;
    xi[n - 1] = cxi;
    return back_substitute(w, omega, err);
}

/* Adds D Q (xr + j xi) to the state (sr, si): back to original
 * coordinates.  Uses (rr, ri) as scratch. */
void tf_freqresp_hess_add_state(const tf_freqresp_hess *w)
{
    const size_t n = w->n;
    size_t i, j;

    for (i = 0; i < n; i++)
        w->rr[i] = w->ri[i] = 0.0;
    for (j = 0; j < n; j++) {
        const double *qj = w->q + j * n;
        double yr = w->xr[j], yi = w->xi[j];

        for (i = 0; i < n; i++) {
            w->rr[i] += qj[i] * yr;
            w->ri[i] += qj[i] * yi;
        }
    }
    for (i = 0; i < n; i++) {
        w->sr[i] += w->scale[i] * w->rr[i];
        w->si[i] += w->scale[i] * w->ri[i];
    }
}

/*
 * H(jw) by the Hessenberg solve, then iterative refinement in the original
 * coordinates: the residual b - (jwI - A) x is formed with A's nonzeros
 * alone and the correction solved with the same Hessenberg form.  The
 * orthogonal Q mixes all states, so the first solve is accurate relative to
 * the largest state; an output many orders smaller (a distant mass at high
 * frequency, -300 dB and below) would keep only a few digits.  Refinement in
 * working precision makes the solution componentwise accurate (Skeel 1980),
 * and it stops as soon as a correction changes no output by more than
 * TF_REFINE_TOL relative.
 */
#define TF_REFINE_TOL (4.0 * DBL_EPSILON)
#define TF_REFINE_MAX 4

/* h[k] = c_k x for the state x in original coordinates. */
static void outputs(const tf_freqresp *w, double complex *h)
{
    size_t k, i;

    for (k = 0; k < w->p; k++) {
        const double *c = w->cq + k * w->n;
        double yr = 0.0, yi = 0.0;

        for (i = 0; i < w->n; i++) {
            yr += c[i] * w->sr[i];
            yi += c[i] * w->si[i];
        }
        h[k] = CMPLX(yr, yi);
    }
}

void tf_freqresp_hess_project(const tf_freqresp_hess *w)
{
    const size_t n = w->n;
    size_t i, j;

    for (j = 0; j < n; j++) {
        const double *qj = w->q + j * n;
        double yr = 0.0, yi = 0.0;

        for (i = 0; i < n; i++) {
            yr += qj[i] * w->rr[i];
            yi += qj[i] * w->ri[i];
        }
        w->xr[j] = yr;
        w->xi[j] = yi;
    }
}

/* Row i of the balanced residual D^-1 (b - (jwI - A) x) of the state x
 * in (sr, si), into (*rr, *ri); unless mag is NULL, the sum of its terms'
 * moduli (unscaled) into *mag, the scale of its rounding. */
static inline void residual_row(const tf_freqresp *w, double omega, size_t i, double *rr,
                                double *ri, double *mag)
{
    double axr = 0.0, axi = 0.0;
    double m = mag != NULL ? fabs(w->b[i]) + omega * (fabs(w->sr[i]) + fabs(w->si[i])) : 0.0;
    size_t j;

    for (j = w->arow[i]; j < w->arow[i + 1]; j++) {
        axr += w->aval[j] * w->sr[w->acol[j]];
        axi += w->aval[j] * w->si[w->acol[j]];
        if (mag != NULL)
            m += fabs(w->aval[j]) * (fabs(w->sr[w->acol[j]]) + fabs(w->si[w->acol[j]]));
    }
    *rr = (w->b[i] - (-omega * w->si[i] - axr)) / w->scale[i];
    *ri = (0.0 - (omega * w->sr[i] - axi)) / w->scale[i];
    if (mag != NULL)
        *mag = m;
}

/*
 * The Hessenberg solve's pivot test (TF_POLE_TOL of |A|) is a normwise
 * condition estimate, and a badly graded A fails it far from any pole: a
 * damper of 1e15 N s/m on a 1.3 kg mass puts -c/m on A's diagonal, which
 * no balancing moves, so |A| is 1e15 while the pivots of the slow states
 * are about 1, and the response still has all its digits componentwise.
 * At a frequency the test flags, graded_solve solves again in the
 * balanced coordinates by a dense LU with partial pivoting (zgetrf,
 * O(n^3), only there), refines as solve_hess does, and bounds every
 * output's error as sparse.c's certificate does: with the adjoint
 * z_k = (jwI - A_bal)^-T (D c_k') and r the balanced residual, |z_k' r|
 * plus |z_k|' times r's rounding bound.  An output whose bound exceeds
 * GRADED_ACCEPT of it is refused as at a pole.  Up to GRADED_MAX_STATES
 * states, the sizes the Hessenberg path serves (larger models take the
 * sparse solve), where one O(n^3) factorisation a flagged frequency stays
 * affordable.
 */
/* As the sparse solve's certificate (TF_SPARSE_ACCEPT). */
#define GRADED_ACCEPT     1e-8
#define GRADED_MAX_STATES 256

static int graded_buffers(tf_freqresp *w)
{
    size_t n = w->n;

    if (w->gt != NULL)
        return 1;
    w->gt = malloc(n * n * sizeof *w->gt);
    w->gy = malloc(n * sizeof *w->gy);
    w->gz = malloc(n * sizeof *w->gz);
    w->gu = malloc(n * sizeof *w->gu);
    w->gpiv = malloc(n * sizeof *w->gpiv);
    if (w->gt && w->gy && w->gz && w->gu && w->gpiv)
        return 1;
    free(w->gt);
    w->gt = NULL;
    return 0;
}

/* The balanced residual D^-1 (b - (jwI - A) x) of x = D gy into gz (x in
 * sr, si) and its rounding bound into gu. */
static void graded_residual(tf_freqresp *w, double omega)
{
    size_t n = w->n, i;

    for (i = 0; i < n; i++) {
        double yr = creal(w->gy[i]), yi = cimag(w->gy[i]);

        w->sr[i] = yr * w->scale[i];
        w->si[i] = yi * w->scale[i];
    }
    for (i = 0; i < n; i++) {
        double rr, ri, mag;

        residual_row(w, omega, i, &rr, &ri, &mag);
        w->gz[i] = CMPLX(rr, ri);
        w->gu[i] = (double)(w->arow[i + 1] - w->arow[i] + 4) * DBL_EPSILON * mag / w->scale[i];
    }
}

static int graded_solve(tf_freqresp *w, double omega, double complex *h, char *err)
{
    const size_t n = w->n, p = w->p;
    const lapack_int ln = (lapack_int)n;
    double complex *last = w->last;
    lapack_int info;
    size_t i, j, k, it;

    if (n > GRADED_MAX_STATES)
        return at_pole(omega, err);
    if (!graded_buffers(w))
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state solve", n);
    /* jwI - D^-1 A D, column-major. */
    memset(w->gt, 0, n * n * sizeof *w->gt);
    for (i = 0; i < n; i++) {
        for (j = w->arow[i]; j < w->arow[i + 1]; j++) {
            size_t c = w->acol[j];

            w->gt[i + c * n] = -w->aval[j] * w->scale[c] / w->scale[i];
        }
        w->gt[i + i * n] += CMPLX(0.0, omega);
        w->gy[i] = w->b[i] / w->scale[i];
    }
    info = LAPACKE_zgetrf(LAPACK_COL_MAJOR, ln, ln, w->gt, ln, w->gpiv);
    if (info > 0)
        return at_pole(omega, err);
    if (info < 0 ||
        LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', ln, 1, w->gt, ln, w->gpiv, w->gy, ln) != 0)
        return tf_status_set(err, TF_ELAPACK, "zgetrf/zgetrs failed (info = %d)", (int)info);
    for (it = 0; it <= TF_REFINE_MAX; it++) {
        int done = 1;

        graded_residual(w, omega);
        for (k = 0; k < p; k++)
            last[k] = h[k];
        outputs(w, h);
        for (k = 0; k < p && it > 0; k++)
            if (cabs(h[k] - last[k]) > TF_REFINE_TOL * cabs(h[k]))
                done = 0;
        if (it > 0 && done)
            break;
        if (LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', ln, 1, w->gt, ln, w->gpiv, w->gz, ln) != 0)
            return tf_status_set(err, TF_ELAPACK, "zgetrs failed");
        for (i = 0; i < n; i++)
            w->gy[i] += w->gz[i];
    }
    /* gz, gu: the residual of the final gy (its x in sr, si, as outputs read). */
    graded_residual(w, omega);
    outputs(w, h);
    for (k = 0; k < p; k++) {
        double complex e = 0.0, *z = w->gy; /* gy is free once x is in sr, si */
        double bound = 0.0;

        if ((w->szero != NULL && w->szero[k]) || !isfinite(cabs(h[k])))
            continue;
        for (i = 0; i < n; i++)
            z[i] = w->cq[k * n + i] * w->scale[i];
        if (LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'T', ln, 1, w->gt, ln, w->gpiv, z, ln) != 0)
            return tf_status_set(err, TF_ELAPACK, "zgetrs failed");
        for (i = 0; i < n; i++) {
            e += z[i] * w->gz[i];
            bound += (fabs(creal(z[i])) + fabs(cimag(z[i]))) * w->gu[i];
        }
        bound = (cabs(e) + bound) / cabs(h[k]);
        if (!(bound <= GRADED_ACCEPT))
            return tf_status_set(err, TF_ENUMERIC,
                                 "frequency %.17g rad/s (%.17g Hz) is at a pole of the model to "
                                 "working precision: the response's error bound is %.2g relative",
                                 omega, omega / (2.0 * M_PI), bound);
    }
    return TF_OK;
}

static int solve_hess(tf_freqresp *w, double omega, double complex *h, char *err)
{
    const size_t n = w->n;
    const tf_freqresp_hess hk = {n,     w->norm, w->negh, w->q,  w->scale, w->ur, w->ui, w->cr,
                                 w->ci, w->xr,   w->xi,   w->rr, w->ri,    w->sr, w->si};
    double complex *last = w->last;
    size_t i, k, it;
    int rc;

    for (i = 0; i < n; i++) {
        w->xr[i] = w->g[i];
        w->xi[i] = 0.0;
        w->sr[i] = w->si[i] = 0.0;
    }
    if ((rc = tf_freqresp_hess_solve(&hk, omega, err)) != TF_OK)
        return rc == TF_ENUMERIC ? graded_solve(w, omega, h, err) : rc;
    tf_freqresp_hess_add_state(&hk);
    outputs(w, h);
    for (it = 0; it < TF_REFINE_MAX; it++) {
        int done = 1;

        for (i = 0; i < n; i++)
            residual_row(w, omega, i, &w->rr[i], &w->ri[i], NULL);
        /* Q' D^-1 r into the solver's right-hand side. */
        tf_freqresp_hess_project(&hk);
        if ((rc = tf_freqresp_hess_solve(&hk, omega, err)) != TF_OK)
            return rc == TF_ENUMERIC ? graded_solve(w, omega, h, err) : rc;
        tf_freqresp_hess_add_state(&hk);
        for (k = 0; k < w->p; k++)
            last[k] = h[k];
        outputs(w, h);
        for (k = 0; k < w->p; k++)
            if (cabs(h[k] - last[k]) > TF_REFINE_TOL * cabs(h[k]))
                done = 0;
        if (done)
            break;
    }
    for (k = 0; k < w->p; k++)
        if (!isfinite(creal(h[k])) || !isfinite(cimag(h[k])))
            return graded_solve(w, omega, h, err);
    return TF_OK;
}

/*
 * Far above the model's frequencies the Hessenberg solve is no longer
 * componentwise accurate: the residual of the largest state (the force
 * mass's velocity) leaves an error of eps^2 times it in every state even
 * after refinement, while a distant displacement falls like w^-r (the
 * paper's head: -1543 dB at 1e12 Hz, 1e-40 of the force mass's, printed as
 * -1186 dB).  There the Markov series
 *
 *   (jwI - A)^-1 b = sum_k A^k b / (jw)^(k+1)
 *
 * converges fast, and it is componentwise accurate with a bound computed
 * alongside: the terms t_k = A t_(k-1) / w are formed with A's nonzeros,
 * and s_k = |A| s_(k-1) / w (s_0 = |b| / w) bounds both |t_k| and, times
 * (k + 1) gamma (gamma = (most nonzeros in a row + n + 4) eps), its
 * rounding error.  The first nonzero term of an output, c A^(r-1) b, is a
 * sum of positive products (zpk.c's markov), so the bound is then about
 * r gamma of the value itself.  With D the balancing scale (|A| =
 * D |A_bal| D^-1, a = max row sum of |A_bal|), the terms not yet summed
 * are at most (sum_i |c_i| d_i) max_i (s_k,i / d_i) (a/w) / (1 - a/w), and
 * underflow adds at most (nonzeros + 1) times the least subnormal per
 * entry and step, carried in the same scaled norm.  An output is accepted
 * when rounding, underflow and tail together are below TF_SERIES_TOL of
 * it.  At w >= TF_SERIES_RATIO a a term is at most 1/16 of the one before
 * in that norm, so a few dozen terms suffice at any frequency, until
 * values leave the range of a double: then no method in double precision
 * can give the response, and the frequency is refused.
 */
#define TF_SERIES_RATIO 16.0
#define TF_SERIES_TOL   1e-12

/* Adds term step of the series, (-j)^(step+1) c t (-j, -1, j, 1 in turn),
 * to h and its rounding and underflow bounds, and with g not NULL the
 * term of g. */
static void series_add(tf_freqresp *w, double omega, size_t step, double gam, double uflow,
                       double complex *h, double complex *g)
{
    const size_t n = w->n, p = w->p;
    const double *t = w->tr, *sb = w->ts;
    double *bound = w->mag, *gb = w->gmag;
    size_t i, k;

    for (k = 0; k < p; k++) {
        const double *c = w->cq + k * n;
        double v = 0.0, m = 0.0;
        size_t ph = (step + 1) & 3;

        for (i = 0; i < n; i++) {
            v += c[i] * t[i];
            m += fabs(c[i]) * sb[i];
        }
        h[k] += CMPLX(ph == 2 ? -v : ph == 0 ? v : 0.0, ph == 1 ? -v : ph == 3 ? v : 0.0);
        bound[k] += (double)(step + 1) * gam * m + w->dc[k] * uflow;
        if (g) {
            double u = v * (double)(step + 1) / omega;

            /* (-j)^(step+2): one quarter turn further. */
            ph = (step + 2) & 3;
            g[k] += CMPLX(ph == 2 ? -u : ph == 0 ? u : 0.0, ph == 1 ? -u : ph == 3 ? u : 0.0);
            gb[k] += (double)(step + 1) / omega * ((double)(step + 2) * gam * m + w->dc[k] * uflow);
        }
    }
}

/* Returns 1 when the terms not yet summed (at most dmax (a/w) / (1 - a/w) in
 * the scaled norm, r = a/w) are below half an ulp of every output. */
static int series_tail_small(const tf_freqresp *w, double omega, size_t step, double r, double dmax,
                             const double complex *h, const double complex *g)
{
    const size_t p = w->p;
    size_t k;
    int ok = 1;

    for (k = 0; k < p && ok; k++) {
        double tail = w->dc[k] * dmax * r / (1.0 - r);
        /* sum over i >= 1 of (step + 1 + i) r^i, over w */
        double gtail = w->dc[k] * dmax / omega *
                       ((double)(step + 1) * r / (1.0 - r) + r / ((1.0 - r) * (1.0 - r)));

        ok = tail <= 0.5 * DBL_EPSILON * cabs(h[k]) &&
             (g == NULL || gtail <= 0.5 * DBL_EPSILON * cabs(g[k]));
    }
    return ok;
}

/* The next term t <- A t / w and its bound sb <- |A| sb / w, by A's rows. */
static void series_advance(tf_freqresp *w, double omega)
{
    const size_t n = w->n;
    double *t = w->tr, *tn = w->tn, *sb = w->ts, *sbn = w->tsn;
    size_t i, j;

    for (i = 0; i < n; i++) {
        double v = 0.0, m = 0.0;

        for (j = w->arow[i]; j < w->arow[i + 1]; j++) {
            v += w->aval[j] * t[w->acol[j]];
            m += fabs(w->aval[j]) * sb[w->acol[j]];
        }
        tn[i] = v / omega;
        sbn[i] = m / omega;
    }
    memcpy(t, tn, n * sizeof *t);
    memcpy(sb, sbn, n * sizeof *sb);
}

/* Sets *done to 1 when the series gave every output to TF_SERIES_TOL, and
 * with g not NULL also g = c (jwI - A)^-2 b = sum (k + 1) A^k b / (jw)^(k+2),
 * whose terms are those of h times (k + 1) / (jw), bounded alike. */
static void series(tf_freqresp *w, double omega, double complex *h, double complex *g, int *done)
{
    const size_t n = w->n, p = w->p, kmax = 4 * n + 64;
    double *t = w->tr, *sb = w->ts, *bound = w->mag, *gb = w->gmag;
    double r = w->abal / omega, gam = (double)(w->rowmax + n + 4) * DBL_EPSILON;
    double dmin = HUGE_VAL, uflow;
    size_t i, k, step;

    *done = 0;
    for (i = 0; i < n; i++) {
        t[i] = w->b[i] / omega;
        sb[i] = fabs(t[i]);
        if (w->scale[i] < dmin)
            dmin = w->scale[i];
    }
    uflow = DBL_TRUE_MIN / dmin;
    for (k = 0; k < p; k++) {
        h[k] = 0.0;
        bound[k] = gb[k] = 0.0;
        if (g)
            g[k] = 0.0;
    }
    for (step = 0; step < kmax; step++) {
        double dmax = 0.0;
        int ok;

        series_add(w, omega, step, gam, uflow, h, g);
        for (i = 0; i < n; i++)
            if (sb[i] / w->scale[i] > dmax)
                dmax = sb[i] / w->scale[i];
        /* Summed until the tail is below half an ulp of every output;
         * accepted when rounding and underflow are below TF_SERIES_TOL. */
        ok = series_tail_small(w, omega, step, r, dmax, h, g);
        if (ok) {
            for (k = 0; k < p && ok; k++)
                ok = bound[k] <= TF_SERIES_TOL * cabs(h[k]) &&
                     (g == NULL || gb[k] <= TF_SERIES_TOL * cabs(g[k]));
            *done = ok;
            return;
        }
        if (dmax < 0x1p-1000)
            return; /* every further term is below the range of a double */
        series_advance(w, omega);
        uflow = r * uflow + (double)(w->rowmax + 1) * DBL_TRUE_MIN / dmin;
    }
}

/* The smallest |H| returned: below it (2^-969, about -5840 dB) a double
 * has lost digits to gradual underflow, or the quantity's w^2 could not
 * be applied without losing them. */
#define TF_H_MIN 0x1p-969

/* A result that a double cannot carry is refused rather than printed. */
static int check_range(const tf_freqresp *w, double omega, double complex *h, char *err)
{
    size_t k;

    for (k = 0; k < w->p; k++) {
        double a = cabs(h[k]);

        if (w->szero != NULL && w->szero[k]) {
            h[k] = 0.0;
            continue;
        }
        if (!isfinite(a))
            return tf_status_set(err, TF_ENUMERIC,
                                 "at %.17g Hz the response exceeds the range of double precision",
                                 omega / (2.0 * M_PI));
        if (a < TF_H_MIN)
            return tf_status_set(err, TF_ENUMERIC,
                                 "at %.17g Hz the response is below the range of double precision "
                                 "(about -5840 dB)",
                                 omega / (2.0 * M_PI));
    }
    return TF_OK;
}

/* H = the motion at 0 in closed form plus the deflated system's response;
 * TF_OK when no output cancels by more than TF_DEFL_CANCEL. */
static int solve_deflated(tf_freqresp *w, double omega, double complex *h, char *err)
{
    size_t k;
    int rc;

    if ((rc = tf_freqresp_eval(w->defl, omega, h, err)) != TF_OK)
        return rc;
    for (k = 0; k < w->p; k++) {
        /* nul1 / (jw) + nul2 / (jw)^2 */
        double complex z = CMPLX(-w->nul2[k] / (omega * omega), -w->nul1[k] / omega);
        double complex v = z + h[k];

        if (!(cabs(z) + cabs(h[k]) <= TF_DEFL_CANCEL * cabs(v)))
            return tf_status_set(err, TF_ENUMERIC, "deflation cancels");
        h[k] = v;
    }
    return TF_OK;
}

/* The Hessenberg workspace's evaluation: the series far above the model's
 * frequencies (where nothing else is accurate, so its failure is a
 * refusal), the deflated system where the motion at 0 dominates, and the
 * refined Hessenberg solve everywhere else. */
static int eval_hess(tf_freqresp *w, double omega, double complex *h, char *err)
{
    int rc, done;

    if (omega >= TF_SERIES_RATIO * w->abal) {
        series(w, omega, h, NULL, &done);
        if (!done)
            return tf_status_set(err, TF_ENUMERIC,
                                 "at %.17g Hz the response is below the range of double precision",
                                 omega / (2.0 * M_PI));
        return check_range(w, omega, h, err);
    }
    if (w->defl != NULL && omega < w->wdefl && solve_deflated(w, omega, h, err) == TF_OK)
        return check_range(w, omega, h, err);
    if ((rc = solve_hess(w, omega, h, err)) != TF_OK)
        return rc;
    return check_range(w, omega, h, err);
}

/*
 * The doubled system ([A I; 0 A], [0; b], [c 0; 0 c]) of a Hessenberg
 * workspace, built from its own copies of A (the nonzeros), b and C: its
 * outputs are c (sI - A)^-2 b, then c (sI - A)^-1 b.
 */
static int make_double(tf_freqresp *w, char *err)
{
    size_t n = w->n, n2 = 2 * n, p = w->p, i, j, k;
    tf_ss d;
    int rc;

    if (w->dbl != NULL)
        return TF_OK;
    memset(&d, 0, sizeof d);
    d.n = n2;
    d.p = 2 * p;
    d.a = calloc(n2 * n2, sizeof *d.a);
    d.b = calloc(n2, sizeof *d.b);
    d.c = calloc(2 * p * n2, sizeof *d.c);
    if (d.a == NULL || d.b == NULL || d.c == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state workspace", n2);
        goto done;
    }
    for (i = 0; i < n; i++) {
        for (j = w->arow[i]; j < w->arow[i + 1]; j++) {
            d.a[i + w->acol[j] * n2] = w->aval[j];
            d.a[(n + i) + (n + w->acol[j]) * n2] = w->aval[j];
        }
        d.a[i + (n + i) * n2] = 1.0;
        d.b[n + i] = w->b[i];
    }
    for (k = 0; k < p; k++)
        for (j = 0; j < n; j++) {
            d.c[k * n2 + j] = w->cq[k * n + j];
            d.c[(p + k) * n2 + n + j] = w->cq[k * n + j];
        }
    rc = tf_freqresp_alloc(&d, TF_FREQ_HESS, &w->dbl, err);
done:
    free(d.a);
    free(d.b);
    free(d.c);
    return rc;
}

/* H and G = c (jwI - A)^-2 b by the doubled system, into h and g. */
static int eval_double(tf_freqresp *w, double omega, double complex *h, double complex *g,
                       char *err)
{
    size_t k, p = w->p;
    int rc;

    if ((rc = make_double(w, err)) != TF_OK)
        return rc;
    if ((rc = tf_freqresp_eval(w->dbl, omega, w->hg, err)) != TF_OK)
        return rc;
    for (k = 0; k < p; k++) {
        g[k] = w->hg[k];
        h[k] = w->hg[p + k];
    }
    return TF_OK;
}

int tf_freqresp_eval_deriv(tf_freqresp *w, double omega, double complex *h, double complex *g,
                           char *err)
{
    size_t k;
    int rc, done;

    if (!(omega > 0.0) || !isfinite(omega))
        return tf_status_set(err, TF_EINPUT, "frequency %g rad/s: frequencies must be > 0", omega);
    if (w->method != TF_FREQ_HESS)
        return tf_status_set(err, TF_EINPUT, "derivatives need a Hessenberg workspace");
    if (omega >= TF_SERIES_RATIO * w->abal) {
        series(w, omega, h, g, &done);
        if (!done)
            return tf_status_set(err, TF_ENUMERIC,
                                 "at %.17g Hz the response is below the range of double precision",
                                 omega / (2.0 * M_PI));
        return check_range(w, omega, h, err);
    }
    if (w->defl != NULL && omega < w->wdefl && eval_double(w->defl, omega, h, g, err) == TF_OK) {
        int fine = 1;

        /* H = nul1 / s + nul2 / s^2 + H', G = -dH/ds = nul1 / s^2 + 2 nul2 / s^3 + G'
         * at s = jw: 1/s = -j/w, 1/s^2 = -1/w^2, 1/s^3 = j/w^3. */
        for (k = 0; k < w->p && fine; k++) {
            double w2 = omega * omega;
            double complex zh = CMPLX(-w->nul2[k] / w2, -w->nul1[k] / omega);
            double complex zg = CMPLX(-w->nul1[k] / w2, 2.0 * w->nul2[k] / (w2 * omega));
            double complex vh = zh + h[k], vg = zg + g[k];

            fine = cabs(zh) + cabs(h[k]) <= TF_DEFL_CANCEL * cabs(vh) &&
                   cabs(zg) + cabs(g[k]) <= TF_DEFL_CANCEL * cabs(vg);
            h[k] = vh;
            g[k] = vg;
        }
        if (fine)
            return check_range(w, omega, h, err);
    }
    if ((rc = eval_double(w, omega, h, g, err)) != TF_OK)
        return rc;
    return check_range(w, omega, h, err);
}

static int solve_lu(tf_freqresp *w, double omega, double complex *h, char *err)
{
    const size_t n = w->n;
    lapack_int info;
    size_t i, j, k;

    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++)
            w->t[i + j * n] = lapack_make_complex_double(-w->a[i + j * n], i == j ? omega : 0.0);
    for (i = 0; i < n; i++)
        w->rhs[i] = lapack_make_complex_double(w->g[i], 0.0);
    info = LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, w->t, (lapack_int)n, w->ipiv, w->rhs,
                         (lapack_int)n);
    if (info > 0)
        return at_pole(omega, err);
    if (info < 0)
        return tf_status_set(err, TF_ELAPACK, "zgesv failed (info = %d)", (int)info);
    for (k = 0; k < w->p; k++) {
        double complex y = 0.0;

        for (j = 0; j < n; j++)
            y += w->cq[k * n + j] * w->rhs[j];
        if (!isfinite(creal(y)) || !isfinite(cimag(y)))
            return at_pole(omega, err);
        h[k] = y;
    }
    return TF_OK;
}

int tf_freqresp_eval(tf_freqresp *w, double omega, double complex *h, char *err)
{
    if (!(omega > 0.0) || !isfinite(omega))
        return tf_status_set(err, TF_EINPUT, "frequency %g rad/s: frequencies must be > 0", omega);
    return w->method == TF_FREQ_HESS ? eval_hess(w, omega, h, err) : solve_lu(w, omega, h, err);
}

int tf_freqresp_sweep(tf_freqresp *w, const double *omega, size_t nf, double complex *h, char *err)
{
    size_t i;
    int rc;

    for (i = 0; i < nf; i++)
        if ((rc = tf_freqresp_eval(w, omega[i], h + i * w->p, err)) != TF_OK)
            return rc;
    return TF_OK;
}

size_t tf_freqresp_outputs(const tf_freqresp *w)
{
    return w->p;
}

size_t tf_freqresp_states(const tf_freqresp *w)
{
    return w->n;
}

int tf_freqresp_grid(double fmin, double fmax, size_t npts, double *f, char *err)
{
    return tf_freqresp_grid_part(fmin, fmax, npts, 0, npts, f, err);
}

int tf_freqresp_grid_part(double fmin, double fmax, size_t npts, size_t from, size_t n, double *f,
                          char *err)
{
    double l0, l1;
    size_t i;

    if (!isfinite(fmin) || !isfinite(fmax) || !(fmin > 0.0))
        return tf_status_set(err, TF_EINPUT,
                             "frequencies must be finite and > 0 Hz (got fmin %g Hz, fmax %g Hz)",
                             fmin, fmax);
    if (fmax < fmin)
        return tf_status_set(err, TF_EINPUT, "fmax %g Hz is below fmin %g Hz", fmax, fmin);
    if (npts == 0 || npts > TF_MAX_POINTS)
        return tf_status_set(err, TF_EINPUT, "the number of frequencies must be 1 to %u, got %zu",
                             (unsigned)TF_MAX_POINTS, npts);
    if (from > npts || n > npts - from)
        return tf_status_set(err, TF_EINPUT, "frequencies %zu to %zu of a grid of %zu", from,
                             from + n, npts);
    if (npts == 1) {
        if (n == 1)
            f[0] = fmax;
        return TF_OK;
    }
    l0 = log10(fmin);
    l1 = log10(fmax);
    for (i = from; i < from + n; i++)
        f[i - from] = i == 0          ? fmin
                      : i + 1 == npts ? fmax
                                      : pow(10.0, l0 + (l1 - l0) * (double)i / (double)(npts - 1));
    return TF_OK;
}

double complex tf_freqresp_quantity(double complex h, double omega, tf_quantity q)
{
    switch (q) {
    case TF_VEL:
        return CMPLX(-omega * cimag(h), omega * creal(h));
    case TF_ACC:
        return -omega * omega * h;
    default:
        return h;
    }
}

double tf_freqresp_db(double complex h)
{
    double re = creal(h), im = cimag(h), s = re * re + im * im;

    /* 10 log10 |h|^2 needs no hypot while |h|^2 is a normal number (about
     * -3070 to +3080 dB); outside that the square loses digits or
     * overflows, and cabs scales. */
    if (s >= DBL_MIN && s <= DBL_MAX)
        return 10.0 * log10(s);
    return 20.0 * log10(cabs(h));
}

void tf_freqresp_unwrap(double *phase, const double *ref, size_t n)
{
    double last = 0.0; /* the latest phase that is not NaN (0: none yet) */
    size_t i;

    for (i = 0; i < n; i++) {
        if (isnan(phase[i]))
            continue;
        phase[i] += 360.0 * round(((ref ? ref[i] : last) - phase[i]) / 360.0);
        last = phase[i];
    }
}
