/* ldl.c: complex symmetric L D L' without pivoting, as a list of updates found once. */
#include "numeric/ldl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/*
 * The numbers live in v: the n diagonal entries, then L's entries below
 * the diagonal by columns ((re, im) pairs).  Each starts as the entry of A
 * at ax[src] (-1: a fill entry, 0); column k's elimination then runs a
 * fixed list of updates, each v[upd[u]] -= l_a t_b over the pairs a <= b
 * of the column's entries, t_b = L(b, k) D_k before scaling.  The list is
 * the factorisation's whole control flow, found once.
 */
struct tf_ldl {
    size_t n, nnz;
    tf_ldl_idx *lp, *li; /* L's pattern by columns, rows increasing, diagonal not stored */
    tf_ldl_idx *src;     /* n + nnz: each entry of v's place in A, or -1 */
    tf_ldl_idx *upd;     /* the updates, column by column: places in v */
    double *v;           /* 2 (n + nnz): D, then L, (re, im) pairs */
    double *dinv;        /* 1 / D, (re, im) pairs */
    double *t;           /* scratch: a column's entries before scaling */
};

void tf_ldl_free(tf_ldl *f)
{
    if (f == NULL)
        return;
    free(f->lp);
    free(f->li);
    free(f->src);
    free(f->upd);
    free(f->v);
    free(f->dinv);
    free(f->t);
    free(f);
}

size_t tf_ldl_nnz(const tf_ldl *f)
{
    return f->nnz;
}

/*
 * Row k of L has its nonzeros at the columns i < k that the elimination
 * tree reaches from the nonzeros A(i, k), i < k, walking up to k: each
 * walk stops at a node the row has already visited (flag).  The tree is
 * built as the rows are walked: a node without a parent yet gets k.  For
 * each column i the row reaches, row k goes to li[lp[i] + count[i]]
 * (unless li is NULL: the counting pass) and count[i] grows by 1.
 */
static void walk_row(const tf_ldl_idx *ap, const tf_ldl_idx *ai, size_t k, tf_ldl_idx *parent,
                     tf_ldl_idx *flag, tf_ldl_idx *count, tf_ldl_idx *li, const tf_ldl_idx *lp)
{
    tf_ldl_idx q, i;

    flag[k] = (tf_ldl_idx)k;
    for (q = ap[k]; q < ap[k + 1] && ai[q] < (tf_ldl_idx)k; q++)
        for (i = ai[q]; flag[i] != (tf_ldl_idx)k; i = parent[i]) {
            if (parent[i] == -1)
                parent[i] = (tf_ldl_idx)k;
            if (li != NULL)
                li[lp[i] + count[i]] = (tf_ldl_idx)k;
            count[i]++;
            flag[i] = (tf_ldl_idx)k;
        }
}

/* The place in f->v of L(i, k), i > k, or of D_k for i = k: column k's
 * rows are sorted. */
static tf_ldl_idx place(const tf_ldl *f, tf_ldl_idx i, size_t k)
{
    tf_ldl_idx lo = f->lp[k], hi = f->lp[k + 1];

    if (i == (tf_ldl_idx)k)
        return (tf_ldl_idx)k;
    while (lo < hi) {
        tf_ldl_idx mid = lo + (hi - lo) / 2;

        if (f->li[mid] < i)
            lo = mid + 1;
        else
            hi = mid;
    }
    return (tf_ldl_idx)f->n + lo;
}

int tf_ldl_analyze(size_t n, const tf_ldl_idx *ap, const tf_ldl_idx *ai, size_t max_updates,
                   tf_ldl **out)
{
    tf_ldl *f = calloc(1, sizeof *f);
    tf_ldl_idx *parent = malloc((n ? n : 1) * sizeof *parent);
    tf_ldl_idx *flag = malloc((n ? n : 1) * sizeof *flag);
    tf_ldl_idx *fill = calloc(n ? n : 1, sizeof *fill);
    size_t k, nnz, nupd = 0, maxcol = 1, u;
    tf_ldl_idx q, a, b;
    int rc = -1;

    *out = NULL;
    if (f == NULL || !parent || !flag || !fill)
        goto fail;
    f->n = n;
    f->lp = calloc(n + 1, sizeof *f->lp);
    if (!f->lp)
        goto fail;
    for (k = 0; k < n; k++) {
        parent[k] = -1;
        flag[k] = -1;
    }
    for (k = 0; k < n; k++)
        walk_row(ap, ai, k, parent, flag, f->lp + 1, NULL, NULL);
    for (k = 0; k < n; k++) {
        size_t c = (size_t)f->lp[k + 1];

        maxcol = c > maxcol ? c : maxcol;
        nupd += c * (c + 1) / 2;
        if (nupd > max_updates) {
            rc = 1; /* too much fill for a fixed list */
            goto fail;
        }
        f->lp[k + 1] += f->lp[k];
    }
    nnz = (size_t)f->lp[n];
    f->nnz = nnz;
    f->li = malloc((nnz ? nnz : 1) * sizeof *f->li);
    f->src = malloc((n + nnz ? n + nnz : 1) * sizeof *f->src);
    f->upd = malloc((nupd ? nupd : 1) * sizeof *f->upd);
    f->v = malloc(2 * (n + nnz ? n + nnz : 1) * sizeof *f->v);
    f->dinv = malloc(2 * (n ? n : 1) * sizeof *f->dinv);
    f->t = malloc(2 * maxcol * sizeof *f->t);
    if (!f->li || !f->src || !f->upd || !f->v || !f->dinv || !f->t)
        goto fail;
    /* The pattern: row k's walks again, each column getting row k in
     * turn, so that every column's rows come out increasing. */
    for (k = 0; k < n; k++)
        flag[k] = -1;
    for (k = 0; k < n; k++)
        walk_row(ap, ai, k, parent, flag, fill, f->li, f->lp);
    /* A's entries on and below the diagonal, and the updates: the pair
     * (a, b), a <= b, of column k's rows updates L(b, a), or D_a. */
    for (k = 0; k < n + nnz; k++)
        f->src[k] = -1;
    for (k = 0; k < n; k++)
        for (q = ap[k]; q < ap[k + 1]; q++)
            if (ai[q] >= (tf_ldl_idx)k)
                f->src[place(f, ai[q], k)] = q;
    for (k = 0, u = 0; k < n; k++)
        for (a = f->lp[k]; a < f->lp[k + 1]; a++)
            for (b = a; b < f->lp[k + 1]; b++)
                f->upd[u++] = place(f, f->li[b], (size_t)f->li[a]);
    rc = 0;
    *out = f;
    f = NULL;
fail:
    free(parent);
    free(flag);
    free(fill);
    tf_ldl_free(f);
    return rc;
}

/*
 * Right-looking: column k's pivot D_k, its entries t = L(:, k) D_k scaled
 * to L(:, k), and the updates of the later columns by -l_a t_b, in the
 * order of the list.
 */
int tf_ldl_factor(tf_ldl *f, const double *ax)
{
    const size_t n = f->n;
    const tf_ldl_idx *upd = f->upd;
    double *v = f->v, *t = f->t, *dinv = f->dinv;
    size_t k, q;

    for (q = 0; q < n + f->nnz; q++) {
        tf_ldl_idx from = f->src[q];

        v[2 * q] = from >= 0 ? ax[2 * from] : 0.0;
        v[2 * q + 1] = from >= 0 ? ax[2 * from + 1] : 0.0;
    }
    for (k = 0; k < n; k++) {
        double dr = v[2 * k], di = v[2 * k + 1], d2 = dr * dr + di * di, inv, ir, ii;
        tf_ldl_idx p0 = f->lp[k], c = f->lp[k + 1] - p0, a, b;
        double *l = v + 2 * (n + (size_t)p0);

        if (!(d2 > 0.0) || !isfinite(d2)) {
            /* 0, or a modulus below about 1e-154 that squares to 0 (or a
             * huge one to infinity): refused, the caller pivots. */
            return -1;
        }
        inv = 1.0 / d2;
        ir = dr * inv;
        ii = -di * inv;
        dinv[2 * k] = ir;
        dinv[2 * k + 1] = ii;
        for (a = 0; a < c; a++) {
            double tr = l[2 * a], ti = l[2 * a + 1];

            t[2 * a] = tr;
            t[2 * a + 1] = ti;
            l[2 * a] = tr * ir - ti * ii;
            l[2 * a + 1] = tr * ii + ti * ir;
        }
        for (a = 0; a < c; a++)
            for (b = a; b < c; b++, upd++) {
                double lr = l[2 * a], li = l[2 * a + 1], tr = t[2 * b], ti = t[2 * b + 1];

                v[2 * *upd] -= lr * tr - li * ti;
                v[2 * *upd + 1] -= lr * ti + li * tr;
            }
    }
    return 0;
}

void tf_ldl_solve(const tf_ldl *f, double *x, size_t nrhs)
{
    const size_t n = f->n;
    const double *lx = f->v + 2 * n, *dinv = f->dinv;
    size_t c, j;
    tf_ldl_idx p;

    for (c = 0; c < nrhs; c++, x += 2 * n) {
        for (j = 0; j < n; j++) { /* L D y = b, by columns */
            double zr = x[2 * j], zi = x[2 * j + 1];

            if (zr == 0.0 && zi == 0.0)
                continue; /* a unit force's or output's: most of the pass */
            for (p = f->lp[j]; p < f->lp[j + 1]; p++) {
                tf_ldl_idx r = f->li[p];

                x[2 * r] -= lx[2 * p] * zr - lx[2 * p + 1] * zi;
                x[2 * r + 1] -= lx[2 * p] * zi + lx[2 * p + 1] * zr;
            }
            x[2 * j] = zr * dinv[2 * j] - zi * dinv[2 * j + 1];
            x[2 * j + 1] = zr * dinv[2 * j + 1] + zi * dinv[2 * j];
        }
        for (j = n; j-- > 0;) { /* L' x = z, by rows of L' (columns of L) */
            double sr = x[2 * j], si = x[2 * j + 1];

            for (p = f->lp[j]; p < f->lp[j + 1]; p++) {
                tf_ldl_idx r = f->li[p];

                sr -= lx[2 * p] * x[2 * r] - lx[2 * p + 1] * x[2 * r + 1];
                si -= lx[2 * p] * x[2 * r + 1] + lx[2 * p + 1] * x[2 * r];
            }
            x[2 * j] = sr;
            x[2 * j + 1] = si;
        }
    }
}
