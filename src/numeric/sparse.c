/* sparse.c: the second-order solve (K - w^2 M + jw B) z = f, unpivoted or by KLU, refined. */
#include "tfgen/sparse.h"
#include "tfgen/status.h"
#include "numeric/ldl.h"

#include <float.h>
#include <klu.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef SuiteSparse_long sidx; /* KLU's 64-bit index (klu_zl_*): see sparse.h */

/*
 * Refinement (Skeel 1980: one working-precision step after a stable solve
 * gives a small componentwise backward error) runs until no output
 * changes: until the latest correction moved every output by at most
 * TF_SPARSE_SETTLED relative, a few units in its last place, or until a
 * correction is not at most TF_SPARSE_CONTRACT times the one before (the
 * noise floor, close to a pole, where the residual's own rounding comes
 * back amplified by the condition number), or after TF_SPARSE_REFINE_MAX
 * steps.
 *
 * A small correction is no proof of accuracy: near a pole the residual can
 * round to nearly 0 while the answer is wrong in its first digits.  So the
 * answer is certified by a first-order bound on its error.  With
 * y_k = A^-1 e_(output k) (A is complex symmetric, so y_k is the response
 * to a unit force at output k; one solve for all p outputs), the error of
 * output k is y_k' r for the exact residual r = f - A x.  The computed
 * residual's part of it, |y_k' r|, keeps its signs (on a floating part at
 * low frequency the link forces cancel in the sum, and absolute values
 * would refuse an exact rigid-body motion); the rounding of the residual
 * cannot be known and is bounded by |y_k|' u, u_i = (t_i + 2) eps S_i,
 * where S_i sums the moduli of the t_i terms of row i (the link forces
 * |k' (x_i - x_j)|, |(g_i - w^2 m_i) x_i| and the force).  A bound above
 * TF_SPARSE_ACCEPT relative refuses the frequency.  The rounding part is a
 * worst case (rounding errors add like sqrt(n), not n, and moduli are
 * taken as |re| + |im|): on a 10^6-mass chain at low frequency it grows to
 * about 1e-9 where the error is nearer 1e-14, hence 1e-8, which still
 * guarantees eight digits.  A functional below DBL_MIN (tf_sparse_certify)
 * is measured against DBL_MIN, an absolute test, which is what a caller
 * adding it to a constant needs.  An output below DBL_MIN (about -6150 dB
 * re 1 m/N, the far end of a long chain at high frequency) is refused
 * whatever its bound: a subnormal double has fewer significant bits the
 * smaller it is, down to one at 4.9e-324 (-6466 dB), and the solve's
 * values below it are 0, so its gain in dB would be printed with digits it
 * does not have, or not at all.
 */
#define TF_SPARSE_SETTLED    (32.0 * DBL_EPSILON)
#define TF_SPARSE_CONTRACT   0.5
#define TF_SPARSE_REFINE_MAX 10

/*
 * A frequency is first factored without pivoting, A = L D L' in the
 * fill-reducing order (ldl.h): two thirds of klu_zl_refactor's work, and
 * a solve on the factors 60% of klu_zl_solve's, on a 200-mass branched
 * chain, and the same factors whatever was factored before.
 * Nothing bounds the growth of unpivoted factors, so the solve itself is
 * judged, by its normwise backward error
 *
 *   ||f - A x|| / (||f|| + max_i sum_j |A_ij| |x_j|)     (inf-norms),
 *
 * which a stable factorisation keeps at a small multiple of eps and
 * element growth raises in proportion.  A solve whose backward error
 * exceeds TF_SPARSE_BACKWARD_KEEP (a few digits lost to growth, which the
 * refinement would have to win back in extra steps, and which an
 * unrefined grid solve keeps) is solved again after a factorisation with
 * pivoting (klu_zl_factor), as is one whose pivot is 0.  The residual is
 * the first refinement step's, so a refined solve gets the test for free;
 * it costs a fraction of a pivot-growth scan.  The threshold is absolute,
 * not relative to an earlier factorisation's, so that which factors
 * answer a frequency depends on that frequency alone.
 */
#define TF_SPARSE_BACKWARD_KEEP (64.0 * DBL_EPSILON)

struct tf_sparse {
    size_t n, nnz, p, force, n_floating;
    int mark_tiny;             /* an output below DBL_MIN comes out NaN (tf_sparse_mark_tiny) */
    unsigned char *apart;      /* p: no link path joins the output to the force */
    sidx *ap, *ai;             /* pattern of K - w^2 M + jw B, compressed columns, sorted */
    sidx *dpos;                /* position of each column's diagonal in ai */
    double *kx, *cx;           /* K and B (SI) at the pattern's positions */
    double *mass, *gk, *gc;    /* M's diagonal; each mass's links to ground, k and c */
    double mmax, cmax;         /* largest mass and diagonal of B: overflow test */
    double *ax;                /* the matrix at the current w, (re, im) pairs */
    double *x, *d;             /* solution and correction, (re, im) pairs */
    double *u;                 /* bound on the residual's rounding, per row */
    double *y;                 /* A^-1 e_(output k), n x p (re, im) pairs */
    double complex *last;      /* outputs before the latest correction */
    double *rhs, *dz;          /* dz/dw's right-hand side and solution, (re, im) pairs,
                                  allocated by the first derivative asked for */
    double *f;                 /* a right-hand side of tf_sparse_set_rhs, renumbered (re, im)
                                  pairs; NULL: the unit force */
    double *df;                /* its derivative df/dw (tf_sparse_set_drhs), as f; NULL: none,
                                  a right-hand side that does not depend on w */
    size_t *pinv;              /* the renumbered index of each mass (see renumber) */
    double f_omega;            /* the frequency num is factored at (0: none) */
    size_t *output;            /* p unknowns, renumbered (see renumber) */
    char (*oname)[TF_NAMELEN]; /* their names, for messages */
    klu_l_common common;       /* KLU's settings and statistics */
    klu_l_symbolic *sym;       /* of the renumbered matrix, natural order */
    klu_l_numeric *num;        /* the latest factors with pivoting */
    tf_ldl *ldl;               /* unpivoted factors, in the renumbered order */
    int unpivoted;             /* the latest factors are ldl's (else num's, or none) */
    double x_omega;            /* the frequency x solves at (0: none) */
    int fresh;                 /* num was factored with pivoting at this frequency */
    tf_sparse_info info;
};

static int validate(const tf_model *m, const size_t *output, size_t p, char *err)
{
    size_t i;

    if (m->n_mass == 0)
        return tf_status_set(err, TF_EINPUT, "%s: the model has no mass", m->source);
    if (p == 0)
        return tf_status_set(err, TF_EINPUT, "no output selected");
    if (m->force >= m->n_mass)
        return tf_status_set(err, TF_EINPUT, "%s: the force acts on mass %zu of %zu", m->source,
                             m->force, m->n_mass);
    for (i = 0; i < p; i++)
        if (output[i] >= m->n_mass)
            return tf_status_set(err, TF_EINPUT, "%s: output %zu is mass %zu of %zu", m->source,
                                 i + 1, output[i], m->n_mass);
    for (i = 0; i < m->n_mass; i++)
        if (!(m->mass[i].m > 0.0) || !isfinite(m->mass[i].m))
            return tf_status_set(err, TF_EINPUT, "%s:%u: mass '%s' must be finite and > 0 kg",
                                 m->source, m->mass[i].line, m->mass[i].name);
    for (i = 0; i < m->n_link; i++) {
        const tf_link *l = &m->link[i];
        double k = tf_model_link_k(m, i), c = tf_model_link_c(m, i);

        if (l->a >= m->n_mass || (l->b != TF_GROUND && l->b >= m->n_mass) || l->a == l->b)
            return tf_status_set(err, TF_EINPUT, "%s:%u: link '%s' does not join two masses",
                                 m->source, l->line, l->name);
        if (!(k >= 0.0) || !(c >= 0.0) || !isfinite(k) || !isfinite(c) || (k == 0.0 && c == 0.0))
            return tf_status_set(err, TF_EINPUT,
                                 "%s:%u: link '%s': k and c must be finite, >= 0 and not both 0",
                                 m->source, l->line, l->name);
    }
    return TF_OK;
}

/* The row starts rp[0..n] of K's pattern: each row the diagonal and one
 * entry per link to another mass. */
static void row_counts(const tf_model *m, sidx *rp)
{
    size_t n = m->n_mass, i, q;

    /* Row counts: the diagonal and one entry a link to another mass. */
    for (i = 0; i < n; i++)
        rp[i + 1] = 1;
    for (q = 0; q < m->n_link; q++)
        if (m->link[q].b != TF_GROUND) {
            rp[m->link[q].a + 1]++;
            rp[m->link[q].b + 1]++;
        }
    for (i = 0; i < n; i++)
        rp[i + 1] += rp[i];
}

/* Fills the rows (columns rj, -k in rk, -c in rc) with the diagonal first,
 * the diagonal sums into kd and cd and the links to ground into w. */
static void fill_rows(tf_sparse *w, const tf_model *m, const sidx *rp, sidx *next, sidx *rj,
                      double *rk, double *rc, double *kd, double *cd)
{
    size_t n = m->n_mass, i, q;

    for (i = 0; i < n; i++) {
        next[i] = rp[i];
        rj[next[i]] = (sidx)i;
        rk[next[i]] = rc[next[i]] = 0.0;
        next[i]++;
    }
    for (q = 0; q < m->n_link; q++) {
        const tf_link *l = &m->link[q];
        double k = tf_model_link_k(m, q), c = tf_model_link_c(m, q);

        kd[l->a] += k;
        cd[l->a] += c;
        if (l->b == TF_GROUND) {
            w->gk[l->a] += k;
            w->gc[l->a] += c;
            continue;
        }
        kd[l->b] += k;
        cd[l->b] += c;
        rj[next[l->a]] = (sidx)l->b;
        rk[next[l->a]] = -k;
        rc[next[l->a]++] = -c;
        rj[next[l->b]] = (sidx)l->a;
        rk[next[l->b]] = -k;
        rc[next[l->b]++] = -c;
    }
}

/* The rows, in increasing order, into w's columns (ai, kx, cx): sorted
 * columns. */
static void sorted_columns(tf_sparse *w, size_t n, const sidx *rp, sidx *next, const sidx *rj,
                           const double *rk, const double *rc)
{
    size_t i, q;

    /* Rows in increasing order into the columns: sorted columns. */
    for (i = 0; i < n; i++)
        next[i] = rp[i];
    for (i = 0; i < n; i++)
        for (q = (size_t)rp[i]; q < (size_t)rp[i + 1]; q++) {
            sidx pos = next[rj[q]]++;

            w->ai[pos] = (sidx)i;
            w->kx[pos] = rk[q];
            w->cx[pos] = rc[q];
        }
}

/* Merges parallel links (equal, now adjacent, rows) in place, puts the
 * diagonal sums kd and cd in place and records where each diagonal is. */
static void merge_parallel(tf_sparse *w, size_t n, const sidx *rp, const double *kd,
                           const double *cd)
{
    size_t i, q, nt;

    w->ap[0] = 0;
    for (i = 0, nt = 0; i < n; i++) {
        for (q = (size_t)rp[i]; q < (size_t)rp[i + 1]; q++) {
            if (nt > (size_t)w->ap[i] && w->ai[nt - 1] == w->ai[q]) {
                w->kx[nt - 1] += w->kx[q];
                w->cx[nt - 1] += w->cx[q];
                continue;
            }
            w->ai[nt] = w->ai[q];
            w->kx[nt] = w->kx[q];
            w->cx[nt] = w->cx[q];
            if ((size_t)w->ai[nt] == i) {
                w->dpos[i] = (sidx)nt;
                w->kx[nt] = kd[i];
                w->cx[nt] = cd[i];
            }
            nt++;
        }
        w->ap[i + 1] = (sidx)nt;
    }
    w->nnz = nt;
}

/* The masses and the largest mass and damping sum into w; refuses a sum
 * that overflows. */
static int mass_scales(tf_sparse *w, const tf_model *m, const double *kd, const double *cd,
                       char *err)
{
    size_t n = m->n_mass, i;

    w->mmax = w->cmax = 0.0;
    for (i = 0; i < n; i++) {
        w->mass[i] = m->mass[i].m;
        if (w->mass[i] > w->mmax)
            w->mmax = w->mass[i];
        if (cd[i] > w->cmax)
            w->cmax = cd[i];
        /* Finite links can still sum to more than a double holds. */
        if (!isfinite(kd[i]) || !isfinite(cd[i])) {
            return tf_status_set(err, TF_EINPUT,
                                 "%s:%u: mass '%s': the sum of its links' k or c overflows a "
                                 "double; rescale the model's units",
                                 m->source, m->mass[i].line, m->mass[i].name);
        }
    }
    return TF_OK;
}

/*
 * Assembles the pattern and the values of K and B in compressed columns
 * with sorted row indices and no duplicates, in O(masses + links): each
 * link is written into the rows of its two masses (a row-wise list), the
 * rows are then read in increasing order into the columns (the matrix is
 * symmetric, so a column's count is its row's), which sorts every column,
 * and parallel links, now adjacent, are merged.  Diagonals hold the sums of
 * all the mass's links, ground included; the ground part is also kept
 * apart (gk, gc) for the residual's difference form.
 */
static int assemble(tf_sparse *w, const tf_model *m, char *err)
{
    size_t n = m->n_mass, nt;
    sidx *rp = NULL, *rj = NULL, *next = NULL;
    double *rk = NULL, *rc = NULL, *kd = NULL, *cd = NULL;
    int rc_ = TF_OK;

    rp = calloc(n + 1, sizeof *rp);
    next = malloc((n + 1) * sizeof *next);
    kd = calloc(n, sizeof *kd);
    cd = calloc(n, sizeof *cd);
    w->gk = calloc(n, sizeof *w->gk);
    w->gc = calloc(n, sizeof *w->gc);
    w->mass = malloc(n * sizeof *w->mass);
    w->dpos = malloc(n * sizeof *w->dpos);
    w->ap = malloc((n + 1) * sizeof *w->ap);
    if (!rp || !next || !kd || !cd || !w->gk || !w->gc || !w->mass || !w->dpos || !w->ap) {
        rc_ = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass sparse workspace", n);
        goto done;
    }
    row_counts(m, rp);
    nt = (size_t)rp[n];
    rj = malloc(nt * sizeof *rj);
    rk = malloc(nt * sizeof *rk);
    rc = malloc(nt * sizeof *rc);
    w->ai = malloc(nt * sizeof *w->ai);
    w->kx = malloc(nt * sizeof *w->kx);
    w->cx = malloc(nt * sizeof *w->cx);
    if (!rj || !rk || !rc || !w->ai || !w->kx || !w->cx) {
        rc_ = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass sparse workspace", n);
        goto done;
    }
    fill_rows(w, m, rp, next, rj, rk, rc, kd, cd);
    sorted_columns(w, n, rp, next, rj, rk, rc);
    merge_parallel(w, n, rp, kd, cd);
    rc_ = mass_scales(w, m, kd, cd, err);
done:
    free(rp);
    free(next);
    free(rj);
    free(rk);
    free(rc);
    free(kd);
    free(cd);
    return rc_;
}

static int klu_failed(const tf_sparse *w, const char *what, char *err)
{
    if (w->common.status == KLU_OUT_OF_MEMORY)
        return tf_status_set(err, TF_ENOMEM, "out of memory in %s (%zu masses)", what, w->n);
    return tf_status_set(err, TF_ELAPACK, "%s failed (status %d)", what, (int)w->common.status);
}

/*
 * Renumbers the unknowns in KLU's own order P (the symmetric permutation
 * of BTF and AMD: P = Q here, since the diagonal is structurally nonzero):
 * new unknown k is old unknown P[k].  Solving A(P,P) in its natural order
 * gives the same factors, but the factorisation then walks memory almost
 * in sequence (AMD's order is postordered, so a column's few entries sit
 * near it) instead of jumping through a permutation: on a random tree of
 * 10^5 masses this cuts the cost of a frequency to less than half.  Columns are re-sorted
 * by the same row-to-column pass as in assemble.
 */
static int renumber(tf_sparse *w, const sidx *perm, char *err)
{
    size_t n = w->n, nz = w->nnz, i, k;
    sidx *pinv = malloc(n * sizeof *pinv), *bp = malloc((n + 1) * sizeof *bp);
    sidx *next = malloc(n * sizeof *next), *bi = malloc(nz * sizeof *bi);
    double *bk = malloc(nz * sizeof *bk), *bc = malloc(nz * sizeof *bc);
    double *vec = malloc(3 * n * sizeof *vec);
    int rc = TF_OK;

    if (!pinv || !bp || !next || !bi || !bk || !bc || !vec) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass sparse workspace", n);
        goto done;
    }
    for (k = 0; k < n; k++) {
        pinv[perm[k]] = (sidx)k;
        w->pinv[perm[k]] = k; /* kept, for tf_sparse_set_rhs */
    }
    /* Column k of A(P,P) is column P[k] of A, which holds as many entries
     * as row P[k]; rows are visited in the new order, so each column comes
     * out sorted. */
    bp[0] = 0;
    for (k = 0; k < n; k++)
        bp[k + 1] = bp[k] + (w->ap[perm[k] + 1] - w->ap[perm[k]]);
    for (k = 0; k < n; k++)
        next[k] = bp[k];
    for (k = 0; k < n; k++) {
        sidx q, old = perm[k];

        /* Row k of A(P,P) = column k by symmetry: entries (k, pinv[ai]). */
        for (q = w->ap[old]; q < w->ap[old + 1]; q++) {
            sidx col = pinv[w->ai[q]], pos = next[col]++;

            bi[pos] = (sidx)k;
            bk[pos] = w->kx[q];
            bc[pos] = w->cx[q];
        }
    }
    for (k = 0; k < n; k++)
        for (i = (size_t)bp[k]; i < (size_t)bp[k + 1]; i++)
            if ((size_t)bi[i] == k)
                w->dpos[k] = (sidx)i;
    for (k = 0; k < n; k++) {
        vec[k] = w->mass[perm[k]];
        vec[n + k] = w->gk[perm[k]];
        vec[2 * n + k] = w->gc[perm[k]];
    }
    for (k = 0; k < n; k++) {
        w->mass[k] = vec[k];
        w->gk[k] = vec[n + k];
        w->gc[k] = vec[2 * n + k];
    }
    w->force = (size_t)pinv[w->force];
    for (k = 0; k < w->p; k++)
        w->output[k] = (size_t)pinv[w->output[k]];
    memcpy(w->ap, bp, (n + 1) * sizeof *bp);
    memcpy(w->ai, bi, nz * sizeof *bi);
    memcpy(w->kx, bk, nz * sizeof *bk);
    memcpy(w->cx, bc, nz * sizeof *bc);
done:
    free(pinv);
    free(bp);
    free(next);
    free(bi);
    free(bk);
    free(bc);
    free(vec);
    return rc;
}

/* The unpivoted factors' list of updates (ldl.h) is kept below this many
 * an entry of A: a chain or a tree takes about one an entry, a lightly
 * looped network a few; beyond, the fill is a mesh's, whose factors KLU
 * holds better, refactoring in a kept pivot order instead. */
#define LDL_UPDATES_PER_ENTRY 8

/* The pattern does not depend on w: it is ordered once, by BTF and then
 * AMD on each block (KLU's defaults), renumbered in that order, and the
 * renumbered matrix analysed in its natural order. */
static int analyze(tf_sparse *w, char *err)
{
    klu_l_symbolic *first = klu_l_analyze((sidx)w->n, w->ap, w->ai, &w->common);
    int rc;

    if (first == NULL)
        return klu_failed(w, "klu_l_analyze", err);
    rc = renumber(w, first->P, err);
    klu_l_free_symbolic(&first, &w->common);
    if (rc != TF_OK)
        return rc;
    w->common.btf = 0; /* the order is final: no second BTF */
    w->sym = klu_l_analyze_given((sidx)w->n, w->ap, w->ai, NULL, NULL, &w->common);
    if (w->sym == NULL)
        return klu_failed(w, "klu_l_analyze_given", err);
    if (tf_ldl_analyze(w->n, w->ap, w->ai, LDL_UPDATES_PER_ENTRY * w->nnz + 1024, &w->ldl) < 0)
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass sparse workspace", w->n);
    return TF_OK;
}

/* Which outputs no path of links joins to the force: their response is
 * exactly 0, the one 0 an output below DBL_MIN may be (see solve). */
static int mark_apart(tf_sparse *w, const tf_model *m, const size_t *output, char *err)
{
    unsigned char *reach = malloc(m->n_mass ? m->n_mass : 1);
    size_t k;
    int rc;

    w->apart = malloc(w->p ? w->p : 1);
    if (reach == NULL || w->apart == NULL) {
        free(reach);
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass sparse workspace", w->n);
    }
    if ((rc = tf_model_reach(m, m->force, reach)) == TF_OK)
        for (k = 0; k < w->p; k++)
            w->apart[k] = !reach[output[k]];
    free(reach);
    return rc == TF_OK ? TF_OK : tf_status_set(err, rc, "out of memory");
}

int tf_sparse_alloc(const tf_model *m, const size_t *output, size_t p, tf_sparse **out, char *err)
{
    tf_sparse *w;
    size_t i, n = m->n_mass;
    int rc;

    *out = NULL;
    if ((rc = validate(m, output, p, err)) != TF_OK)
        return rc;
    w = calloc(1, sizeof *w);
    if (w == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    w->n = n;
    w->p = p;
    w->force = m->force;
    klu_l_defaults(&w->common);
    if ((rc = assemble(w, m, err)) != TF_OK)
        goto fail;
    w->ax = malloc(2 * w->nnz * sizeof *w->ax);
    w->x = malloc(2 * n * sizeof *w->x);
    w->d = malloc(2 * n * sizeof *w->d);
    w->u = malloc(n * sizeof *w->u);
    w->y = malloc(2 * n * p * sizeof *w->y);
    w->last = malloc(p * sizeof *w->last);
    w->output = malloc(p * sizeof *w->output);
    w->oname = malloc(p * sizeof *w->oname);
    w->pinv = malloc(n * sizeof *w->pinv);
    if (!w->ax || !w->x || !w->d || !w->u || !w->y || !w->last || !w->output || !w->oname ||
        !w->pinv) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass sparse workspace", n);
        goto fail;
    }
    for (i = 0; i < p; i++) {
        w->output[i] = output[i];
        memcpy(w->oname[i], m->mass[output[i]].name, TF_NAMELEN);
        w->oname[i][TF_NAMELEN - 1] = '\0';
    }
    w->n_floating = tf_model_floating_parts(m);
    if ((rc = mark_apart(w, m, output, err)) != TF_OK || (rc = analyze(w, err)) != TF_OK)
        goto fail;
    w->info.n_mass = n;
    w->info.nnz = w->nnz;
    *out = w;
    return TF_OK;
fail:
    tf_sparse_free(w);
    return rc;
}

void tf_sparse_free(tf_sparse *w)
{
    if (w == NULL)
        return;
    if (w->num != NULL)
        klu_zl_free_numeric(&w->num, &w->common);
    if (w->sym != NULL)
        klu_l_free_symbolic(&w->sym, &w->common);
    tf_ldl_free(w->ldl);
    free(w->apart);
    free(w->ap);
    free(w->ai);
    free(w->dpos);
    free(w->kx);
    free(w->cx);
    free(w->mass);
    free(w->gk);
    free(w->gc);
    free(w->ax);
    free(w->x);
    free(w->d);
    free(w->u);
    free(w->y);
    free(w->last);
    free(w->rhs);
    free(w->dz);
    free(w->output);
    free(w->oname);
    free(w->f);
    free(w->df);
    free(w->pinv);
    free(w);
}

/* The hint for a floating model, where a frequency can be refused for
 * being too low as well as for being at a pole. */
#define FLOATING_HINT                                                                              \
    ", or too far below the lowest mode of a floating model, where its rigid-body motion swamps "  \
    "the elastic one"

/* A zero pivot: the message of the Hessenberg path, unless the model floats. */
static int at_pole(const tf_sparse *w, double omega, char *err)
{
    if (w->n_floating)
        return tf_status_set(err, TF_ENUMERIC,
                             "frequency %.17g rad/s (%.17g Hz): K - w^2 M + jw B is singular "
                             "there: at a pole" FLOATING_HINT,
                             omega, omega / (2.0 * M_PI));
    return tf_status_set(err, TF_ENUMERIC,
                         "frequency %.17g rad/s (%.17g Hz) is at a pole of the model: the "
                         "response is unbounded there",
                         omega, omega / (2.0 * M_PI));
}

/* K - w^2 M + jw B into ax. */
static void fill(tf_sparse *w, double omega)
{
    const double w2 = omega * omega;
    size_t i, q;

    for (q = 0; q < w->nnz; q++) {
        w->ax[2 * q] = w->kx[q];
        w->ax[2 * q + 1] = omega * w->cx[q];
    }
    for (i = 0; i < w->n; i++)
        w->ax[2 * w->dpos[i]] -= w2 * w->mass[i];
}

/*
 * Factors ax: without a pivot search when allowed (tf_ldl_factor, or
 * klu_zl_refactor for a model without the list of updates; solve() then
 * judges the factors, see TF_SPARSE_BACKWARD_KEEP), otherwise, or at a
 * zero pivot, by klu_zl_factor with pivoting on the scaled rows (which
 * allocates new factors).  Returns 1 after a factorisation without a
 * pivot search, 0 after one with pivoting, and -1 when klu_zl_factor
 * failed (w->num is NULL, w->common.status says why).
 */
static int factors(tf_sparse *w, int allow_unpivoted)
{
    klu_l_common *cm = &w->common;

    w->unpivoted = 0;
    if (allow_unpivoted && w->ldl != NULL) {
        w->info.unpivoted++;
        if (tf_ldl_factor(w->ldl, w->ax) == 0) {
            w->unpivoted = 1;
            return 1;
        }
    } else if (allow_unpivoted && w->num != NULL) {
        /* No list of updates (too much fill): KLU's refactorisation in the
         * pivot order of its latest factorisation, unscaled (with the
         * pivots fixed, scaling changes only rounding), judged as the
         * unpivoted factors are. */
        sidx scale = cm->scale, ok;

        w->info.unpivoted++;
        cm->scale = -1;
        ok = klu_zl_refactor(w->ap, w->ai, w->ax, w->sym, w->num, cm);
        cm->scale = scale;
        if (ok)
            return 1;
    }
    if (w->num != NULL)
        klu_zl_free_numeric(&w->num, cm);
    w->info.factors++;
    w->num = klu_zl_factor(w->ap, w->ai, w->ax, w->sym, cm);
    return w->num != NULL ? 0 : -1;
}

/* Solves in place with the latest factors: nrhs right-hand sides of n
 * (re, im) pairs at b. */
static int factors_solve(tf_sparse *w, double *b, size_t nrhs, char *err)
{
    klu_l_common *cm = &w->common;

    if (w->unpivoted) {
        tf_ldl_solve(w->ldl, b, nrhs);
        return TF_OK;
    }
    if (!klu_zl_solve(w->sym, w->num, (sidx)w->n, (sidx)nrhs, b, cm))
        return tf_status_set(err, TF_ELAPACK, "klu_zl_solve failed (status %d)", (int)cm->status);
    return TF_OK;
}

/* Factors ax at the frequency omega (factors()); a singular matrix is
 * omega at a pole. */
static int factor(tf_sparse *w, double omega, int allow_unpivoted, char *err)
{
    int how = factors(w, allow_unpivoted);

    if (how < 0)
        return w->common.status == KLU_SINGULAR ? at_pole(w, omega, err)
                                                : klu_failed(w, "klu_zl_factor", err);
    if (how == 0 || !w->unpivoted)
        w->info.lu_nnz = (size_t)(w->num->lnz + w->num->unz);
    else
        w->info.lu_nnz = 2 * tf_ldl_nnz(w->ldl) + w->n;
    w->fresh = how == 0;
    return TF_OK;
}

/*
 * d = e_force - (K - w^2 M + jw B) x, in difference form: row i (= column
 * i, the matrix being symmetric) is
 *
 *   f_i + sum_j A_ij (x_i - x_j) - (gk_i - w^2 m_i + jw gc_i) x_i,
 *
 * with A_ij = -(k + jw c) of the links between i and j.  A motion common to
 * linked masses (a floating part at low frequency) cancels in x_i - x_j
 * exactly, which the assembled diagonal would turn into rounding error of
 * the size of the whole motion.  When u is not NULL it also receives the
 * bound on each row's rounding (see TF_SPARSE_ACCEPT).  Returns the
 * normwise backward error of x (see TF_SPARSE_BACKWARD_KEEP), moduli taken
 * as |re| + |im| and |A_ii| bounded by |g_i| + sum_j |A_ij|.
 */
static double residual(tf_sparse *w, double omega, double *u)
{
    const double w2 = omega * omega;
    const double *x = w->x;
    double rmax = 0.0, amax = 0.0;
    size_t i;
    sidx q;

    for (i = 0; i < w->n; i++) {
        double xr = x[2 * i], xi = x[2 * i + 1], xabs = fabs(xr) + fabs(xi);
        double gr = w->gk[i] - w2 * w->mass[i], gi = omega * w->gc[i];
        double sr = w->f ? w->f[2 * i] : (i == w->force) ? 1.0 : 0.0;
        double si = w->f ? w->f[2 * i + 1] : 0.0;
        double assembled = fabs(sr) + fabs(si) + (fabs(gr) + fabs(gi)) * xabs, mag = assembled;

        for (q = w->ap[i]; q < w->ap[i + 1]; q++) {
            size_t j = (size_t)w->ai[q];
            double ar = w->kx[q], ai = omega * w->cx[q], aabs, dr, di;

            if (j == i)
                continue;
            dr = xr - x[2 * j];
            di = xi - x[2 * j + 1];
            sr += ar * dr - ai * di;
            si += ar * di + ai * dr;
            aabs = fabs(ar) + fabs(ai);
            assembled += aabs * (xabs + fabs(x[2 * j]) + fabs(x[2 * j + 1]));
            if (u != NULL)
                mag += aabs * (fabs(dr) + fabs(di));
        }
        sr -= gr * xr - gi * xi;
        si -= gr * xi + gi * xr;
        w->d[2 * i] = sr;
        w->d[2 * i + 1] = si;
        if (u != NULL)
            u[i] = (double)(w->ap[i + 1] - w->ap[i] + 2) * DBL_EPSILON * mag;
        if (!(fabs(sr) + fabs(si) <= rmax)) /* NaN counts as the largest, for good */
            rmax = isnan(sr + si) ? HUGE_VAL : fabs(sr) + fabs(si);
        if (assembled > amax)
            amax = assembled;
    }
    return amax > 0.0 ? rmax / amax : rmax > 0.0 ? HUGE_VAL : 0.0;
}

static void outputs(const tf_sparse *w, double complex *h)
{
    size_t k;

    for (k = 0; k < w->p; k++)
        h[k] = CMPLX(w->x[2 * w->output[k]], w->x[2 * w->output[k] + 1]);
}

/*
 * The error bound of the functional y' x of the solution, relative to
 * |val| (val = the functional's value): y = A^-1 e holds the solved weights
 * (n (re, im) pairs), d the residual and u its rounding (residual(w, omega,
 * w->u)); see TF_SPARSE_ACCEPT.
 */
static double functional_bound(const tf_sparse *w, const double *y, double complex val)
{
    const double *r = w->d;
    double er = 0.0, ei = 0.0, e = 0.0, a = cabs(val);
    size_t i;

    for (i = 0; i < w->n; i++) {
        er += y[2 * i] * r[2 * i] - y[2 * i + 1] * r[2 * i + 1];
        ei += y[2 * i] * r[2 * i + 1] + y[2 * i + 1] * r[2 * i];
        e += (fabs(y[2 * i]) + fabs(y[2 * i + 1])) * w->u[i];
    }
    return (hypot(er, ei) + e) / (a > DBL_MIN ? a : DBL_MIN);
}

/* How eval() answers: the public TF_SPARSE_REPIVOT and TF_SPARSE_UNREFINED,
 * and with the certificate. */
#define EVAL_CERTIFY 4

/*
 * Solves with the current factors and refines (not with
 * TF_SPARSE_UNREFINED in how); with EVAL_CERTIFY, certifies every output
 * too (see TF_SPARSE_ACCEPT).  Returns TF_OK when every output's error
 * bound is at most TF_SPARSE_ACCEPT relative (or without the certificate);
 * otherwise TF_ENUMERIC, with the output of the largest bound in *worst
 * and that bound in *bound, or with *bound 0 and no message when
 * unpivoted factors fail TF_SPARSE_BACKWARD_KEEP or their refinement
 * does not settle (the caller pivots afresh).  TF_ELAPACK when
 * klu_zl_solve itself fails.
 */
static int solve(tf_sparse *w, double omega, int how, double complex *h, size_t *worst,
                 double *bound, char *err)
{
    const size_t n = w->n, p = w->p;
    double prev = HUGE_VAL, big = 0.0, backward;
    size_t i, k, it;
    int rc;

    if (w->f != NULL) {
        memcpy(w->x, w->f, 2 * n * sizeof *w->x);
    } else {
        memset(w->x, 0, 2 * n * sizeof *w->x);
        w->x[2 * w->force] = 1.0;
    }
    if ((rc = factors_solve(w, w->x, 1, err)) != TF_OK)
        return rc;
    outputs(w, h);
    *worst = 0;
    *bound = 0.0;
    /* The unpivoted factors' test (TF_SPARSE_BACKWARD_KEEP), on the
     * residual the first correction solves. */
    backward = residual(w, omega, NULL);
    if (!w->fresh && !(backward <= TF_SPARSE_BACKWARD_KEEP)) {
        w->info.repivots++;
        return TF_ENUMERIC; /* eval pivots afresh */
    }
    for (it = 0; it < TF_SPARSE_REFINE_MAX && !(how & TF_SPARSE_UNREFINED); it++) {
        if (it > 0)
            residual(w, omega, NULL);
        if ((rc = factors_solve(w, w->d, 1, err)) != TF_OK)
            return rc;
        for (i = 0; i < 2 * n; i++)
            w->x[i] += w->d[i];
        w->info.refine_steps++;
        for (k = 0; k < p; k++)
            w->last[k] = h[k];
        outputs(w, h);
        big = 0.0;
        for (k = 0; k < p; k++) {
            double dk = cabs(h[k] - w->last[k]), hk = cabs(h[k]);
            double rel = dk == 0.0 ? 0.0 : dk / (hk > DBL_MIN ? hk : DBL_MIN);

            if (!(rel <= big)) /* NaN counts as the largest */
                big = rel;
        }
        if (big <= TF_SPARSE_SETTLED || !(big <= TF_SPARSE_CONTRACT * prev))
            break; /* settled, or at the noise floor (or diverging) */
        prev = big;
    }
    /* A noise floor of unpivoted factors is not the frequency's own: a
     * 50-mass chain refactored in a pivot order chosen a decade below
     * stopped at 1.6e-9 corrections, and its certificate of 8.4e-10 passed
     * TF_SPARSE_ACCEPT, where fresh pivots settle to 2e-14.  Unsettled on
     * unpivoted factors, the solve is repeated with pivoting, as for a
     * large backward error above. */
    if (!(how & TF_SPARSE_UNREFINED) && !w->fresh && !(big <= TF_SPARSE_SETTLED)) {
        w->info.repivots++;
        return TF_ENUMERIC; /* eval pivots afresh */
    }
    if (!(how & EVAL_CERTIFY))
        return TF_OK;
    /* The certificate: |y_k|' u for each output. */
    residual(w, omega, w->u);
    memset(w->y, 0, 2 * n * p * sizeof *w->y);
    for (k = 0; k < p; k++)
        w->y[2 * (k * n + w->output[k])] = 1.0;
    if ((rc = factors_solve(w, w->y, p, err)) != TF_OK)
        return rc;
    for (k = 0; k < p; k++) {
        double rel = functional_bound(w, w->y + 2 * k * n, h[k]);

        /* Below a double's normal range (see above), unless exactly 0 on
         * a part of the model no link joins to the force (with the unit
         * force: another right-hand side may reach it).  Marked, it is NaN
         * and the others are answered. */
        if (cabs(h[k]) < DBL_MIN && !(h[k] == 0.0 && w->f == NULL && w->apart[k])) {
            if (w->mark_tiny) {
                h[k] = NAN;
                continue;
            }
            rel = HUGE_VAL;
        }
        if (!(rel <= *bound)) { /* NaN counts as the largest */
            *bound = rel;
            *worst = k;
        }
    }
    if (!(*bound <= TF_SPARSE_ACCEPT))
        return TF_ENUMERIC;
    if (*bound > w->info.max_bound)
        w->info.max_bound = *bound;
    return TF_OK;
}

/* tf_sparse_eval, certified or not (how: EVAL_* flags). */
static int eval(tf_sparse *w, double omega, int how, double complex *h, char *err)
{
    size_t worst = 0;
    double bound = 0.0;
    int rc;

    if (!(omega > 0.0) || !isfinite(omega))
        return tf_status_set(err, TF_EINPUT, "frequency %g rad/s: frequencies must be > 0", omega);
    if (!isfinite(omega * omega * w->mmax) || !isfinite(omega * w->cmax))
        return tf_status_set(err, TF_EINPUT,
                             "frequency %g rad/s is too high: w^2 m or w c overflows a double",
                             omega);
    w->info.evals++;
    w->x_omega = w->f_omega = 0.0;
    fill(w, omega);
    if ((rc = factor(w, omega, !(how & TF_SPARSE_REPIVOT), err)) != TF_OK)
        return rc;
    w->f_omega = omega;
    rc = solve(w, omega, how, h, &worst, &bound, err);
    if (rc == TF_ENUMERIC && !w->fresh) {
        /* The unpivoted factors may be what failed: pivot afresh, once. */
        if ((rc = factor(w, omega, 0, err)) != TF_OK)
            return rc;
        rc = solve(w, omega, how, h, &worst, &bound, err);
    }
    if (rc == TF_OK)
        w->x_omega = omega;
    if (rc == TF_ENUMERIC && bound == HUGE_VAL && cabs(h[worst]) < DBL_MIN)
        return tf_status_set(err, TF_ENUMERIC,
                             "frequency %.17g rad/s (%.17g Hz): output '%s' is below 1e-308 m/N "
                             "(-6150 dB), beyond the digits of a double (or a transmission zero "
                             "on the frequency axis): no gain is printed",
                             omega, omega / (2.0 * M_PI), w->oname[worst]);
    if (rc == TF_ENUMERIC)
        return tf_status_set(err, TF_ENUMERIC,
                             "frequency %.17g rad/s (%.17g Hz): the sparse solve cannot guarantee "
                             "output '%s' (error bound %.2g relative): too close to a pole%s",
                             omega, omega / (2.0 * M_PI), w->oname[worst], bound,
                             w->n_floating ? FLOATING_HINT : "");
    return rc;
}

int tf_sparse_reaches(const tf_sparse *w, size_t k)
{
    return k < w->p && !w->apart[k];
}

void tf_sparse_mark_tiny(tf_sparse *w, int on)
{
    w->mark_tiny = on != 0;
}

void tf_sparse_forget(tf_sparse *w)
{
    if (w->num != NULL)
        klu_zl_free_numeric(&w->num, &w->common);
    w->unpivoted = 0;
    w->x_omega = w->f_omega = 0.0;
}

int tf_sparse_eval(tf_sparse *w, double omega, double complex *h, char *err)
{
    return eval(w, omega, EVAL_CERTIFY, h, err);
}

int tf_sparse_sweep(tf_sparse *w, const double *omega, size_t nf, double complex *h, char *err)
{
    size_t i;
    int rc;

    for (i = 0; i < nf; i++)
        if ((rc = tf_sparse_eval(w, omega[i], h + i * w->p, err)) != TF_OK)
            return rc;
    return TF_OK;
}

/* dz = A^-1 rhs with the current factors, then, if refined, one
 * correction from the residual rhs - A dz of the assembled matrix (a
 * backward-stable solve plus one step: enough for a slope, see
 * tf_sparse_eval_deriv; without it, the solve alone, as
 * TF_SPARSE_UNREFINED asks). */
static int solve_deriv(tf_sparse *w, int refined, char *err)
{
    const size_t n = w->n;
    size_t i;
    sidx q;
    int rc;

    memcpy(w->dz, w->rhs, 2 * n * sizeof *w->dz);
    if ((rc = factors_solve(w, w->dz, 1, err)) != TF_OK)
        return rc;
    if (!refined)
        return TF_OK;
    for (i = 0; i < n; i++) {
        double sr = w->rhs[2 * i], si = w->rhs[2 * i + 1];

        /* Row i of the symmetric A is its column i. */
        for (q = w->ap[i]; q < w->ap[i + 1]; q++) {
            size_t j = (size_t)w->ai[q];
            double ar = w->ax[2 * q], ai = w->ax[2 * q + 1];

            sr -= ar * w->dz[2 * j] - ai * w->dz[2 * j + 1];
            si -= ar * w->dz[2 * j + 1] + ai * w->dz[2 * j];
        }
        w->d[2 * i] = sr;
        w->d[2 * i + 1] = si;
    }
    if ((rc = factors_solve(w, w->d, 1, err)) != TF_OK)
        return rc;
    for (i = 0; i < 2 * n; i++)
        w->dz[i] += w->d[i];
    return TF_OK;
}

/* The derivative's vectors, allocated by the first derivative asked for. */
static int deriv_alloc(tf_sparse *w, char *err)
{
    if (w->rhs == NULL) {
        w->rhs = malloc(2 * w->n * sizeof *w->rhs);
        w->dz = malloc(2 * w->n * sizeof *w->dz);
    }
    if (w->rhs == NULL || w->dz == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass sparse workspace", w->n);
    return TF_OK;
}

/*
 * dz/dw of the solution x at omega into dh (refined unless how has
 * TF_SPARSE_UNREFINED): A(w) z = f with A = K - w^2 M + jw B gives
 * A dz/dw = f'(w) - A'(w) z = f'(w) + (2 w M - j B) z, one more solve with
 * the factors that gave z; f' is 0 unless tf_sparse_set_drhs gave it.
 */
static int deriv(tf_sparse *w, double omega, int how, double complex *dh, char *err)
{
    const size_t n = w->n;
    size_t i, k;
    sidx q;
    int rc;

    for (i = 0; i < n; i++) {
        double br = 0.0, bi = 0.0;

        for (q = w->ap[i]; q < w->ap[i + 1]; q++) {
            size_t j = (size_t)w->ai[q];

            br += w->cx[q] * w->x[2 * j];
            bi += w->cx[q] * w->x[2 * j + 1];
        }
        w->rhs[2 * i] = 2.0 * omega * w->mass[i] * w->x[2 * i] + bi;
        w->rhs[2 * i + 1] = 2.0 * omega * w->mass[i] * w->x[2 * i + 1] - br;
    }
    if (w->df != NULL)
        for (i = 0; i < 2 * n; i++)
            w->rhs[i] += w->df[i];
    if ((rc = solve_deriv(w, !(how & TF_SPARSE_UNREFINED), err)) != TF_OK)
        return rc;
    for (k = 0; k < w->p; k++)
        dh[k] = CMPLX(w->dz[2 * w->output[k]], w->dz[2 * w->output[k] + 1]);
    return TF_OK;
}

/* tf_sparse_eval_deriv, certified or not (how: EVAL_* flags). */
static int eval_deriv(tf_sparse *w, double omega, int how, double complex *h, double complex *dh,
                      char *err)
{
    int rc;

    if ((rc = deriv_alloc(w, err)) != TF_OK || (rc = eval(w, omega, how, h, err)) != TF_OK)
        return rc;
    return deriv(w, omega, how, dh, err);
}

int tf_sparse_eval_deriv(tf_sparse *w, double omega, double complex *h, double complex *dh,
                         char *err)
{
    return eval_deriv(w, omega, EVAL_CERTIFY, h, dh, err);
}

int tf_sparse_eval_uncertified(tf_sparse *w, double omega, int flags, double complex *h,
                               double complex *dh, char *err)
{
    int how = flags & (TF_SPARSE_REPIVOT | TF_SPARSE_UNREFINED);

    return dh != NULL ? eval_deriv(w, omega, how, h, dh, err) : eval(w, omega, how, h, err);
}

int tf_sparse_certify(tf_sparse *w, double omega, const double complex *wt, double complex *val,
                      double *bound, char *err)
{
    double complex v = 0.0;
    size_t k;
    int rc;

    if (w->x_omega == 0.0 || omega != w->x_omega)
        return tf_status_set(err, TF_EINPUT,
                             "no solution at %.17g rad/s to certify (the latest is at %.17g)",
                             omega, w->x_omega);
    /* y = A^-1 sum_k wt_k e_(output k) gives the functional's error
     * y' r, as the responses' certificate gives theirs. */
    memset(w->y, 0, 2 * w->n * sizeof *w->y);
    for (k = 0; k < w->p; k++) {
        size_t i = w->output[k];

        w->y[2 * i] += creal(wt[k]);
        w->y[2 * i + 1] += cimag(wt[k]);
        v += wt[k] * CMPLX(w->x[2 * i], w->x[2 * i + 1]);
    }
    if ((rc = factors_solve(w, w->y, 1, err)) != TF_OK)
        return rc;
    residual(w, omega, w->u);
    *val = v;
    *bound = functional_bound(w, w->y, v);
    return TF_OK;
}

int tf_sparse_set_rhs(tf_sparse *w, const double complex *f, char *err)
{
    size_t i;

    free(w->df); /* a new right-hand side has no derivative until told */
    w->df = NULL;
    if (f == NULL) {
        free(w->f);
        w->f = NULL;
        return TF_OK;
    }
    if (w->f == NULL && (w->f = malloc(2 * w->n * sizeof *w->f)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass sparse workspace", w->n);
    for (i = 0; i < w->n; i++) {
        if (!isfinite(creal(f[i])) || !isfinite(cimag(f[i])))
            return tf_status_set(err, TF_EINPUT, "right-hand side %zu is not finite", i + 1);
        w->f[2 * w->pinv[i]] = creal(f[i]);
        w->f[2 * w->pinv[i] + 1] = cimag(f[i]);
    }
    w->x_omega = 0.0; /* x solves another right-hand side */
    return TF_OK;
}

int tf_sparse_set_drhs(tf_sparse *w, const double complex *df, char *err)
{
    size_t i;

    if (df == NULL) {
        free(w->df);
        w->df = NULL;
        return TF_OK;
    }
    if (w->df == NULL && (w->df = malloc(2 * w->n * sizeof *w->df)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass sparse workspace", w->n);
    for (i = 0; i < w->n; i++) {
        if (!isfinite(creal(df[i])) || !isfinite(cimag(df[i]))) {
            free(w->df);
            w->df = NULL;
            return tf_status_set(err, TF_EINPUT, "derivative of right-hand side %zu is not finite",
                                 i + 1);
        }
        w->df[2 * w->pinv[i]] = creal(df[i]);
        w->df[2 * w->pinv[i] + 1] = cimag(df[i]);
    }
    return TF_OK;
}

int tf_sparse_resolve_uncertified(tf_sparse *w, double omega, int flags, double complex *h,
                                  double complex *dh, char *err)
{
    int how = flags & TF_SPARSE_UNREFINED;
    size_t worst;
    double bound;
    int rc;

    if (w->f_omega == 0.0 || omega != w->f_omega)
        return tf_status_set(err, TF_EINPUT,
                             "no factors at %.17g rad/s to solve with (the latest are at %.17g)",
                             omega, w->f_omega);
    w->x_omega = 0.0;
    if (dh != NULL && (rc = deriv_alloc(w, err)) != TF_OK)
        return rc;
    rc = solve(w, omega, how, h, &worst, &bound, err);
    if (rc == TF_ENUMERIC && !w->fresh) {
        /* The unpivoted factors do not serve this right-hand side: ax
         * still holds the matrix at omega, so pivot afresh. */
        if ((rc = factor(w, omega, 0, err)) != TF_OK)
            return rc;
        rc = solve(w, omega, how, h, &worst, &bound, err);
    }
    if (rc != TF_OK)
        return rc;
    w->x_omega = omega;
    return dh != NULL ? deriv(w, omega, how, dh, err) : TF_OK;
}

int tf_sparse_resolve(tf_sparse *w, double omega, double complex *h, char *err)
{
    return tf_sparse_resolve_uncertified(w, omega, 0, h, NULL, err);
}

void tf_sparse_stats(const tf_sparse *w, tf_sparse_info *info)
{
    *info = w->info;
    info->klu_mempeak = w->common.mempeak;
}

size_t tf_sparse_outputs(const tf_sparse *w)
{
    return w->p;
}

size_t tf_sparse_masses(const tf_sparse *w)
{
    return w->n;
}

size_t tf_sparse_unknown(const tf_sparse *w, size_t i)
{
    return w->pinv[i];
}

int tf_sparse_pencil_solve(tf_sparse *w, double complex s, int repivot, double *x, char *err)
{
    klu_l_common *cm = &w->common;
    const double complex s2 = s * s;
    size_t i, q;
    int rc;

    w->x_omega = w->f_omega = 0.0;
    for (q = 0; q < w->nnz; q++) {
        double complex a = w->kx[q] + s * w->cx[q];

        w->ax[2 * q] = creal(a);
        w->ax[2 * q + 1] = cimag(a);
    }
    for (i = 0; i < w->n; i++) {
        w->ax[2 * w->dpos[i]] += creal(s2) * w->mass[i];
        w->ax[2 * w->dpos[i] + 1] += cimag(s2) * w->mass[i];
    }
    /* Unpivoted factors (a zero pivot pivots): an inverse iteration's
     * solve near a pole needs no accuracy in the direction it amplifies,
     * only no breakdown. */
    if (factors(w, !repivot) < 0) {
        if (cm->status == KLU_SINGULAR)
            return tf_status_set(err, TF_ENUMERIC,
                                 "s^2 M + s B + K is singular at s = %.17g%+.17gj", creal(s),
                                 cimag(s));
        return klu_failed(w, "klu_zl_factor", err);
    }
    /* The factors now belong to s: an evaluation that follows pivots afresh. */
    w->fresh = 0;
    if ((rc = factors_solve(w, x, 1, err)) != TF_OK)
        return rc;
    return TF_OK;
}

void tf_sparse_pencil_forms(const tf_sparse *w, const double *x, double complex *f, double *mod,
                            double *bx_out, double *mx_out)
{
    double fmr = 0.0, fmi = 0.0, fbr = 0.0, fbi = 0.0, fkr = 0.0, fki = 0.0;
    double gm = 0.0, gb = 0.0, gk = 0.0;
    size_t i;
    sidx q;

    /* Real arithmetic, the moduli's forms taken in the same pass. */
    for (i = 0; i < w->n; i++) {
        const double xr = x[2 * i], xi = x[2 * i + 1], ax = fabs(xr) + fabs(xi);
        double bxr = w->gc[i] * xr, bxi = w->gc[i] * xi;
        double kxr = w->gk[i] * xr, kxi = w->gk[i] * xi;
        double mb = w->gc[i] * ax, mk = w->gk[i] * ax;

        /* Row i in difference form, as residual(): the diagonal's sums of
         * the links' terms are never formed, and the moduli (as |re| +
         * |im|, as there) are the links'. */
        for (q = w->ap[i]; q < w->ap[i + 1]; q++) {
            const size_t j = (size_t)w->ai[q];
            double dr, di, t;

            if (j == i)
                continue;
            dr = xr - x[2 * j];
            di = xi - x[2 * j + 1];
            kxr -= w->kx[q] * dr;
            kxi -= w->kx[q] * di;
            bxr -= w->cx[q] * dr;
            bxi -= w->cx[q] * di;
            t = ax + fabs(x[2 * j]) + fabs(x[2 * j + 1]);
            mk += fabs(w->kx[q]) * t;
            mb += fabs(w->cx[q]) * t;
        }
        fmr += w->mass[i] * (xr * xr - xi * xi);
        fmi += w->mass[i] * (2.0 * xr * xi);
        fbr += xr * bxr - xi * bxi;
        fbi += xr * bxi + xi * bxr;
        fkr += xr * kxr - xi * kxi;
        fki += xr * kxi + xi * kxr;
        gm += w->mass[i] * ax * ax;
        gb += ax * mb;
        gk += ax * mk;
        if (bx_out != NULL) {
            bx_out[2 * i] = bxr;
            bx_out[2 * i + 1] = bxi;
            mx_out[2 * i] = w->mass[i] * xr;
            mx_out[2 * i + 1] = w->mass[i] * xi;
        }
    }
    f[0] = CMPLX(fmr, fmi);
    f[1] = CMPLX(fbr, fbi);
    f[2] = CMPLX(fkr, fki);
    if (mod != NULL) {
        mod[0] = gm;
        mod[1] = gb;
        mod[2] = gk;
    }
}
