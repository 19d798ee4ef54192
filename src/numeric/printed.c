/* printed.c: the printed transfer functions: evaluation, roots, peaks beside the model's. */
#include "tfgen/printed.h"
#include "tfgen/report.h"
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
static int compare_grid(const tf_zpk *z, const tf_peaks_opts *o, const tf_printed *const *pt,
                        size_t p, double **w, size_t *nw, double *wmin, double *wmax, char *err)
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

int tf_printed_report(FILE *fp, const tf_model *m, const tf_ss *ss, const tf_paper *pp,
                      const tf_peaks_opts *o, char *err)
{
    static const tf_column cols[] = {
        {"output", TF_COL_STR},       {"source", TF_COL_STR},        {"f_hz", TF_COL_NUM},
        {"mag_db", TF_COL_NUM},       {"w_rad_s", TF_COL_NUM},       {"max_dev_db", TF_COL_NUM},
        {"max_dev_f_hz", TF_COL_NUM}, {"den_rhp_roots", TF_COL_NUM}, {"den_max_re", TF_COL_NUM}};
    const size_t ncol = sizeof cols / sizeof cols[0], p = ss->p;
    tf_printed **pt = calloc(p, sizeof *pt);
    tf_peak **pk[2] = {calloc(p, sizeof(tf_peak *)), calloc(p, sizeof(tf_peak *))};
    size_t *np[2] = {calloc(p, sizeof(size_t)), calloc(p, sizeof(size_t))};
    double *dev = calloc(p, sizeof *dev), *devw = calloc(p, sizeof *devw);
    double *maxre = calloc(p, sizeof *maxre);
    long *rhp = calloc(p, sizeof *rhp);
    double complex *roots = NULL;
    tf_printed_gain_ctx pc;
    tf_peaks_ss *g = NULL;
    tf_zpk *z = NULL;
    tf_table *t = NULL;
    double *w = NULL, wmin, wmax;
    size_t nw = 0, k, i, src, have = 0;
    tf_cell cells[9];
    int rc = TF_OK;

    memset(cells, 0, sizeof cells);
    if (!pt || !pk[0] || !pk[1] || !np[0] || !np[1] || !dev || !devw || !maxre || !rhp) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    for (k = 0; k < p; k++) {
        if ((rc = tf_printed_from_paper(pp, m->mass[ss->output[k]].name, &pt[k], err)) != TF_OK)
            goto done;
        have += pt[k] != NULL;
    }
    if (have == 0) {
        rc = tf_status_set(err, TF_EINPUT,
                           "the paper prints no transfer function "
                           "for the outputs chosen (it prints seat, head and lumbar)");
        goto done;
    }
    pc.pt = (const tf_printed *const *)pt;
    pc.q = o->quantity;
    if ((rc = tf_zpk_build(ss, TF_DISP, &z, err)) != TF_OK ||
        (rc = compare_grid(z, o, pc.pt, p, &w, &nw, &wmin, &wmax, err)) != TF_OK ||
        (rc = tf_peaks_ss_alloc(ss, o->quantity, &g, err)) != TF_OK)
        goto done;
    for (k = 0; k < p; k++) {
        size_t dd;

        if (pt[k] == NULL)
            continue;
        if ((rc = tf_peaks_find(tf_peaks_ss_gain, g, k, w, nw, &pk[0][k], &np[0][k], err)) !=
                TF_OK ||
            (rc = tf_peaks_find(tf_printed_gain, &pc, k, w, nw, &pk[1][k], &np[1][k], err)) !=
                TF_OK)
            goto done;
        /* The largest gain difference over the grid. */
        for (i = 0; i < nw; i++) {
            double gm, gp;

            if ((rc = tf_peaks_ss_gain(g, k, w[i], &gm, NULL, err)) != TF_OK ||
                (rc = tf_printed_gain(&pc, k, w[i], &gp, NULL, err)) != TF_OK)
                goto done;
            if (fabs(gp - gm) > dev[k] || i == 0) {
                dev[k] = fabs(gp - gm);
                devw[k] = w[i];
            }
        }
        dd = tf_printed_degree(pt[k], 1);
        free(roots);
        if ((roots = malloc(dd * sizeof *roots)) == NULL) {
            rc = tf_status_set(err, TF_ENOMEM, "out of memory");
            goto done;
        }
        if ((rc = tf_printed_den_roots(pt[k], roots, err)) != TF_OK)
            goto done;
        maxre[k] = -HUGE_VAL;
        for (i = 0; i < dd; i++) {
            maxre[k] = fmax(maxre[k], creal(roots[i]));
            rhp[k] += creal(roots[i]) >= 0.0;
        }
    }
    if ((rc = tf_table_begin(fp, o->format, "paper-peaks", cols, ncol, &t, err)) != TF_OK)
        goto done;
    tf_table_note(t,
                  "model %s against the transfer functions as the paper prints them "
                  "(data/paper-coefficients.tsv, 2.8e34 s + 5e34 included); %s gain",
                  m->source,
                  o->quantity == TF_DISP  ? "displacement"
                  : o->quantity == TF_VEL ? "velocity"
                                          : "acceleration");
    tf_table_note(t,
                  "%zu frequencies from %.6g to %.6g Hz; peaks refined to a root of d|H|/dw "
                  "for both forms; max_dev_db = max |printed - model| over the grid",
                  nw, wmin / (2.0 * M_PI), wmax / (2.0 * M_PI));
    for (k = 0; k < p; k++) {
        if (pt[k] == NULL) {
            tf_table_note(t, "output '%s': the paper prints no transfer function for it",
                          m->mass[ss->output[k]].name);
            continue;
        }
        tf_table_note(t,
                      "output '%s' (Figure %d): printed denominator has %ld of %zu roots in "
                      "the closed right half plane (largest real part %.3g): %s",
                      m->mass[ss->output[k]].name, tf_printed_figure(pt[k]), rhp[k],
                      tf_printed_degree(pt[k], 1), maxre[k], rhp[k] ? "UNSTABLE" : "stable");
    }
    tf_table_note(t, "the model's own double pole at s = 0 (the free-floating body) is exact and "
                     "not counted; the printed 2.8e34 s + 5e34 move it to a pair near 0");
    for (k = 0; k < p && rc == TF_OK; k++) {
        if (pt[k] == NULL)
            continue;
        for (src = 0; src < 2 && rc == TF_OK; src++) {
            size_t n = np[src][k] ? np[src][k] : 1;

            for (i = 0; i < n && rc == TF_OK; i++) {
                int none = np[src][k] == 0;

                cells[0].str = m->mass[ss->output[k]].name;
                cells[1].str = src ? "printed" : "model";
                cells[2].null = cells[3].null = cells[4].null = none;
                if (!none) {
                    cells[2].num = pk[src][k][i].omega / (2.0 * M_PI);
                    cells[3].num = pk[src][k][i].mag_db;
                    cells[4].num = pk[src][k][i].omega;
                }
                cells[5].null = cells[6].null = cells[7].null = cells[8].null = !src;
                cells[5].num = dev[k];
                cells[6].num = devw[k] / (2.0 * M_PI);
                cells[7].num = (double)rhp[k];
                cells[8].num = maxre[k];
                rc = tf_table_row(t, cells);
            }
        }
    }
    rc = tf_table_close(t, rc, err);
done:
    for (k = 0; pt != NULL && k < p; k++) {
        tf_printed_free(pt[k]);
        if (pk[0])
            free(pk[0][k]);
        if (pk[1])
            free(pk[1][k]);
    }
    free(pt);
    free(pk[0]);
    free(pk[1]);
    free(np[0]);
    free(np[1]);
    free(dev);
    free(devw);
    free(maxre);
    free(rhp);
    free(roots);
    tf_peaks_ss_free(g);
    tf_zpk_free(z);
    free(w);
    return rc;
}
