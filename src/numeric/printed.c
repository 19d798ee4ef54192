/* printed.c: the printed transfer functions: evaluation, roots, peaks beside the model's. */
#include "tfgen/printed.h"
#include "tfgen/status.h"
#include "tfgen/zpk.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct tf_printed {
    int figure;
    size_t deg[2]; /* numerator, denominator */
    double *coef[2];
};

int tf_printed_from_paper(const tf_paper *pp, const char *name, tf_printed **out, char *err)
{
    tf_printed *t;
    size_t i, have[2] = {0, 0};
    int part;

    *out = NULL;
    for (i = 0; i < pp->n; i++)
        if (strcmp(pp->row[i].output, name) == 0)
            have[pp->row[i].den ? 1 : 0]++;
    if (have[0] == 0 && have[1] == 0)
        return TF_OK;
    if (have[0] == 0 || have[1] == 0)
        return tf_status_set(err, TF_EINPUT, "the paper's coefficients for '%s' have no %s", name,
                             have[0] ? "denominator" : "numerator");
    if ((t = calloc(1, sizeof *t)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (i = 0; i < pp->n; i++) {
        const tf_paper_coef *c = &pp->row[i];

        if (strcmp(c->output, name) == 0) {
            part = c->den ? 1 : 0;
            if (c->power > t->deg[part])
                t->deg[part] = c->power;
            t->figure = c->figure;
        }
    }
    for (part = 0; part < 2; part++)
        if ((t->coef[part] = calloc(t->deg[part] + 1, sizeof *t->coef[part])) == NULL) {
            tf_printed_free(t);
            return tf_status_set(err, TF_ENOMEM, "out of memory");
        }
    for (i = 0; i < pp->n; i++) {
        const tf_paper_coef *c = &pp->row[i];

        if (strcmp(c->output, name) == 0) {
            part = c->den ? 1 : 0;
            t->coef[part][t->deg[part] - c->power] = c->printed;
        }
    }
    if (t->coef[0][0] == 0.0 || t->coef[1][0] == 0.0) {
        tf_printed_free(t);
        return tf_status_set(err, TF_EINPUT, "the paper's leading coefficient for '%s' is 0", name);
    }
    *out = t;
    return TF_OK;
}

void tf_printed_free(tf_printed *t)
{
    if (t == NULL)
        return;
    free(t->coef[0]);
    free(t->coef[1]);
    free(t);
}

int tf_printed_figure(const tf_printed *t)
{
    return t->figure;
}

size_t tf_printed_degree(const tf_printed *t, int den)
{
    return t->deg[den ? 1 : 0];
}

const double *tf_printed_coef(const tf_printed *t, int den)
{
    return t->coef[den ? 1 : 0];
}

typedef long double complex lcomplex;

/*
 * p(x) and p'(x) of coef[0..d] (descending) by Horner's rule; with rev,
 * of the reversed polynomial coef[d] x^d + ... + coef[0] instead.  Long
 * double: the printed forms cancel heavily near their resonances (terms
 * of 1e45 summing to much less), and the 64-bit significand (on x86)
 * keeps three more digits of the result than double would.
 */
static lcomplex horner(const double *coef, size_t d, lcomplex x, int rev, lcomplex *dp)
{
    lcomplex p = coef[rev ? d : 0], q = 0.0L;
    size_t i;

    for (i = 1; i <= d; i++) {
        q = q * x + p;
        p = p * x + coef[rev ? d - i : i];
    }
    *dp = q;
    return p;
}

double complex tf_printed_eval(const tf_printed *t, double omega, double complex *dlog)
{
    const lcomplex s = CMPLXL(0.0L, (long double)omega);
    size_t dn = t->deg[0], dd = t->deg[1];
    lcomplex n, dn1, d, dd1, h, dl;

    if (fabs(omega) <= 1.0) {
        n = horner(t->coef[0], dn, s, 0, &dn1);
        d = horner(t->coef[1], dd, s, 0, &dd1);
        h = n / d;
        dl = s * (dn1 / n - dd1 / d);
    } else {
        /* p(s) = s^d q(1/s): no power of s beyond s^|dn - dd| is formed. */
        lcomplex x = 1.0L / s, sp = 1.0L;
        size_t i, e = dn > dd ? dn - dd : dd - dn;

        n = horner(t->coef[0], dn, x, 1, &dn1);
        d = horner(t->coef[1], dd, x, 1, &dd1);
        for (i = 0; i < e; i++)
            sp *= s;
        h = dn >= dd ? sp * (n / d) : (n / d) / sp;
        dl = ((long double)dn - x * dn1 / n) - ((long double)dd - x * dd1 / d);
    }
    if (dlog != NULL)
        *dlog = CMPLX((double)creall(dl), (double)cimagl(dl));
    return CMPLX((double)creall(h), (double)cimagl(h));
}

int tf_printed_den_roots(const tf_printed *t, double complex *root, char *err)
{
    const double *c = t->coef[1];
    size_t d = t->deg[1], nz = 0, m, i;
    double *a;
    int rc;

    /* Trailing zero coefficients are exact roots at 0. */
    while (nz < d && c[d - nz] == 0.0)
        root[nz++] = 0.0;
    m = d - nz;
    if (m == 0)
        return TF_OK;
    if ((a = calloc(m * m, sizeof *a)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    /* Companion matrix (column-major): first row -c[1..m] / c[0], ones below
     * the diagonal.  Balancing evens out coefficients over 45 decades. */
    for (i = 0; i < m; i++) {
        a[0 + i * m] = -c[i + 1] / c[0];
        if (i + 1 < m)
            a[(i + 1) + i * m] = 1.0;
    }
    rc = tf_zpk_eig(a, m, root + nz, err);
    free(a);
    return rc;
}

int tf_printed_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    const tf_printed_gain_ctx *c = ctx;
    double complex dl, h = tf_printed_eval(c->pt[k], omega, &dl);
    double complex hq = tf_freqresp_quantity(h, omega, c->q);
    double m = c->q == TF_ACC ? 2.0 : c->q == TF_VEL ? 1.0 : 0.0, a = cabs(hq);

    if (!(a > 0.0) || !isfinite(a) || !isfinite(creal(dl)))
        return tf_status_set(err, TF_ENUMERIC, "the printed form of Figure %d is %s at %.17g rad/s",
                             tf_printed_figure(c->pt[k]), a > 0.0 ? "unbounded" : "0", omega);
    *db = tf_freqresp_db(hq);
    if (slope != NULL)
        *slope = m + creal(dl);
    return TF_OK;
}

/* The grid of the comparison: the peaks grid of the model, with detail
 * added around the roots of every printed denominator too. */
static int compare_grid(const tf_zpk *z, const tf_grid *o, const tf_printed *const *pt, size_t p,
                        double **w, size_t *nw, double *wmin, double *wmax, char *err)
{
    double *w1 = NULL;
    double complex *roots = NULL;
    size_t n1 = 0, nr = 0, k;
    int rc;

    if ((rc = tf_peaks_range(z, o->fmin_hz, o->fmax_hz, wmin, wmax, err)) != TF_OK ||
        (rc = tf_peaks_grid(z, *wmin, *wmax, o->points, &w1, &n1, err)) != TF_OK)
        return rc;
    for (k = 0; k < p; k++)
        if (pt[k] != NULL)
            nr += tf_printed_degree(pt[k], 1);
    if ((roots = malloc((nr ? nr : 1) * sizeof *roots)) == NULL) {
        free(w1);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    nr = 0;
    for (k = 0; k < p && rc == TF_OK; k++)
        if (pt[k] != NULL) {
            rc = tf_printed_den_roots(pt[k], roots + nr, err);
            nr += tf_printed_degree(pt[k], 1);
        }
    if (rc == TF_OK)
        rc = tf_peaks_grid_detail(roots, nr, w1, n1, w, nw, err);
    free(roots);
    free(w1);
    return rc;
}

void tf_printed_cmp_free(tf_printed_cmp *c)
{
    size_t k, s;

    if (c == NULL)
        return;
    for (k = 0; k < c->p; k++) {
        if (c->pt != NULL)
            tf_printed_free(c->pt[k]);
        for (s = 0; s < 2; s++)
            if (c->peak[s] != NULL)
                free(c->peak[s][k]);
    }
    for (s = 0; s < 2; s++) {
        free(c->peak[s]);
        free(c->npeak[s]);
    }
    free(c->pt);
    free(c->figure);
    free(c->den_degree);
    free(c->dev_db);
    free(c->dev_w);
    free(c->den_max_re);
    free(c->den_rhp);
    free(c->w);
    free(c);
}

/* A new comparison of p outputs with every array allocated and zeroed. */
static tf_printed_cmp *cmp_alloc(size_t p)
{
    tf_printed_cmp *c = calloc(1, sizeof *c);
    size_t s;

    if (c == NULL)
        return NULL;
    c->p = p;
    c->pt = calloc(p, sizeof *c->pt);
    c->figure = calloc(p, sizeof *c->figure);
    c->den_degree = calloc(p, sizeof *c->den_degree);
    c->dev_db = calloc(p, sizeof *c->dev_db);
    c->dev_w = calloc(p, sizeof *c->dev_w);
    c->den_max_re = calloc(p, sizeof *c->den_max_re);
    c->den_rhp = calloc(p, sizeof *c->den_rhp);
    for (s = 0; s < 2; s++) {
        c->peak[s] = calloc(p, sizeof *c->peak[s]);
        c->npeak[s] = calloc(p, sizeof *c->npeak[s]);
    }
    if (!c->pt || !c->figure || !c->den_degree || !c->dev_db || !c->dev_w || !c->den_max_re ||
        !c->den_rhp || !c->peak[0] || !c->peak[1] || !c->npeak[0] || !c->npeak[1]) {
        tf_printed_cmp_free(c);
        return NULL;
    }
    return c;
}

/* The largest gain difference of model and printed form over the grid,
 * and the printed denominator's roots in the closed right half plane. */
static int compare_output(tf_printed_cmp *c, tf_peaks_ss *g, tf_printed_gain_ctx *pc, size_t k,
                          char *err)
{
    size_t dd = c->den_degree[k], i;
    double complex *roots = malloc((dd ? dd : 1) * sizeof *roots);
    int rc = TF_OK;

    if (roots == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (i = 0; i < c->nw && rc == TF_OK; i++) {
        double gm, gp;

        if ((rc = tf_peaks_ss_gain(g, k, c->w[i], &gm, NULL, err)) != TF_OK ||
            (rc = tf_printed_gain(pc, k, c->w[i], &gp, NULL, err)) != TF_OK)
            break;
        if (fabs(gp - gm) > c->dev_db[k] || i == 0) {
            c->dev_db[k] = fabs(gp - gm);
            c->dev_w[k] = c->w[i];
        }
    }
    if (rc == TF_OK && (rc = tf_printed_den_roots(c->pt[k], roots, err)) == TF_OK) {
        c->den_max_re[k] = -HUGE_VAL;
        for (i = 0; i < dd; i++) {
            c->den_max_re[k] = fmax(c->den_max_re[k], creal(roots[i]));
            c->den_rhp[k] += creal(roots[i]) >= 0.0;
        }
    }
    free(roots);
    return rc;
}

int tf_printed_compare(const tf_ss *ss, const tf_paper *pp, const char *const *names, tf_quantity q,
                       const tf_grid *grid, tf_printed_cmp **out, char *err)
{
    tf_printed_cmp *c = cmp_alloc(ss->p);
    tf_printed_gain_ctx pc;
    tf_peaks_ss *g = NULL;
    tf_zpk *z = NULL;
    size_t k, have = 0;
    int rc = TF_OK;

    *out = NULL;
    if (c == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (k = 0; k < c->p; k++) {
        if ((rc = tf_printed_from_paper(pp, names[k], &c->pt[k], err)) != TF_OK)
            goto done;
        if (c->pt[k] != NULL) {
            have++;
            c->figure[k] = tf_printed_figure(c->pt[k]);
            c->den_degree[k] = tf_printed_degree(c->pt[k], 1);
        }
    }
    if (have == 0) {
        rc = tf_status_set(err, TF_EINPUT,
                           "the paper prints no transfer function "
                           "for the outputs chosen (it prints seat, head and lumbar)");
        goto done;
    }
    pc.pt = (const tf_printed *const *)c->pt;
    pc.q = q;
    if ((rc = tf_zpk_build(ss, TF_DISP, &z, err)) != TF_OK ||
        (rc = compare_grid(z, grid, pc.pt, c->p, &c->w, &c->nw, &c->wmin, &c->wmax, err)) !=
            TF_OK ||
        (rc = tf_peaks_ss_alloc(ss, q, &g, err)) != TF_OK)
        goto done;
    for (k = 0; k < c->p && rc == TF_OK; k++) {
        if (c->pt[k] == NULL)
            continue;
        if ((rc = tf_peaks_find(tf_peaks_ss_gain, g, k, c->w, c->nw, &c->peak[0][k],
                                &c->npeak[0][k], err)) != TF_OK ||
            (rc = tf_peaks_find(tf_printed_gain, &pc, k, c->w, c->nw, &c->peak[1][k],
                                &c->npeak[1][k], err)) != TF_OK)
            break;
        rc = compare_output(c, g, &pc, k, err);
    }
done:
    tf_peaks_ss_free(g);
    tf_zpk_free(z);
    if (rc != TF_OK)
        tf_printed_cmp_free(c);
    else
        *out = c;
    return rc;
}
