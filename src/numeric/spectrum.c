/* spectrum.c: power-law PSDs, response PSDs, and mean squares by adaptive Gauss-Kronrod. */
#include <complex.h>

#include "tfgen/spectrum.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.28318530717958647693

int tf_psd_alloc(const double *f, const double *s, size_t n, tf_psd **out, char *err)
{
    tf_psd *p;
    size_t i;

    *out = NULL;
    if (n < 2)
        return tf_status_set(err, TF_EINPUT, "a PSD needs at least two points, got %zu", n);
    for (i = 0; i < n; i++) {
        if (!(isfinite(f[i]) && f[i] > 0.0) || !(isfinite(s[i]) && s[i] > 0.0))
            return tf_status_set(err, TF_EINPUT,
                                 "PSD point %zu (%g Hz, %g) needs a frequency > 0 and a PSD > 0",
                                 i + 1, f[i], s[i]);
        if (i > 0 && !(f[i] > f[i - 1]))
            return tf_status_set(err, TF_EINPUT,
                                 "PSD point %zu: %.17g Hz is not above the previous %.17g Hz",
                                 i + 1, f[i], f[i - 1]);
    }
    p = calloc(1, sizeof *p);
    if (p == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    p->n = n;
    p->f = malloc(n * sizeof *p->f);
    p->s = malloc(n * sizeof *p->s);
    p->alpha = malloc(n * sizeof *p->alpha);
    if (!p->f || !p->s || !p->alpha) {
        tf_psd_free(p);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    memcpy(p->f, f, n * sizeof *f);
    memcpy(p->s, s, n * sizeof *s);
    /* The slopes from differences of logarithms: the ratio of two PSD
     * values, 5e-5 after 1e-320 say, can overflow a double, their logs'
     * difference cannot. */
    for (i = 0; i + 1 < n; i++)
        p->alpha[i] = (log(s[i + 1]) - log(s[i])) / (log(f[i + 1]) - log(f[i]));
    *out = p;
    return TF_OK;
}

void tf_psd_free(tf_psd *p)
{
    if (p == NULL)
        return;
    free(p->f);
    free(p->s);
    free(p->alpha);
    free(p);
}

/* The segment holding f (f inside the range), by bisection. */
static size_t segment(const tf_psd *p, double f)
{
    size_t lo = 0, hi = p->n - 1;

    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;

        if (f >= p->f[mid])
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

double tf_psd_eval(const tf_psd *p, double f_hz)
{
    size_t i;
    double v;

    if (!(f_hz >= p->f[0] && f_hz <= p->f[p->n - 1]))
        return 0.0;
    i = segment(p, f_hz);
    v = p->s[i] * pow(f_hz / p->f[i], p->alpha[i]);
    /* Between values of far apart magnitudes (1e-320 and 5e-5) the power
     * alone overflows or underflows where the product does not. */
    if (!isfinite(v) || v == 0.0)
        v = exp(log(p->s[i]) + p->alpha[i] * log(f_hz / p->f[i]));
    return v;
}

double tf_psd_mean_square(const tf_psd *p)
{
    double sum = 0.0;
    size_t i;

    for (i = 0; i + 1 < p->n; i++) {
        double a1 = p->alpha[i] + 1.0, r = p->f[i + 1] / p->f[i];

        /* integral of S_i (f/f_i)^a df = S_i f_i (r^(a+1) - 1)/(a+1); a = -1 is the log. */
        /* S_i r^(a+1) = S_(i+1) r: past |(a+1) ln r| = 1 the difference of
         * the ends loses nothing, and r^(a+1) alone may overflow. */
        if (fabs(a1) < 1e-12)
            sum += p->s[i] * p->f[i] * log(r);
        else if (fabs(a1 * log(r)) <= 1.0)
            sum += p->s[i] * p->f[i] * expm1(a1 * log(r)) / a1;
        else
            sum += (p->s[i + 1] * p->f[i + 1] - p->s[i] * p->f[i]) / a1;
    }
    return sum;
}

int tf_lti_freq_fn(void *ctx, double f_hz, double complex *h, char *err)
{
    return tf_lti_freq_eval(ctx, CMPLX(0.0, TWO_PI * f_hz), h, err);
}

int tf_spectrum_response(const tf_psd *psd, tf_resp_fn fn, void *ctx, size_t p, const double *f,
                         size_t nf, double *out, char *err)
{
    double complex *h = malloc((p + 1) * sizeof *h);
    size_t i, k;
    int rc = TF_OK;

    if (h == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (i = 0; i < nf; i++) {
        double s = tf_psd_eval(psd, f[i]);

        if (s == 0.0) {
            for (k = 0; k < p; k++)
                out[i * p + k] = 0.0;
            continue;
        }
        rc = fn(ctx, f[i], h, err);
        if (rc != TF_OK)
            break;
        for (k = 0; k < p; k++) {
            double m = cabs(h[k]);

            out[i * p + k] = m * m * s;
        }
    }
    free(h);
    return rc;
}

/* QUADPACK qk15: Kronrod nodes on [-1, 1] (xgk[1], xgk[3], xgk[5], xgk[7]
 * are the 7-point Gauss nodes) and the two weight sets. */
static const double xgk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.0};
static const double wgk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double wg[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

typedef struct {
    double a, b; /* in u = ln f */
    double *val; /* p: Kronrod estimates */
    double *err; /* p: |Kronrod - Gauss| */
} interval;

typedef struct {
    const tf_psd *psd;
    tf_resp_fn fn;
    void *ctx;
    size_t p;
    double complex *h;
    double *g; /* p: integrand at one node */
} integrand;

/* g_k(u) = |H_k(j 2 pi e^u)|^2 S(e^u) e^u for all outputs. */
static int eval_at(integrand *q, double u, char *err)
{
    double f = exp(u), s = tf_psd_eval(q->psd, f) * f;
    size_t k;
    int rc;

    if (s == 0.0) {
        for (k = 0; k < q->p; k++)
            q->g[k] = 0.0;
        return TF_OK;
    }
    rc = q->fn(q->ctx, f, q->h, err);
    if (rc != TF_OK)
        return rc;
    for (k = 0; k < q->p; k++) {
        double m = cabs(q->h[k]);

        q->g[k] = m * m * s;
    }
    return TF_OK;
}

/* The 15-point Kronrod and 7-point Gauss rules on one interval. */
static int gk15(integrand *q, interval *iv, char *err)
{
    double c = 0.5 * (iv->a + iv->b), hl = 0.5 * (iv->b - iv->a);
    size_t p = q->p, k, j;
    int rc;

    for (k = 0; k < p; k++)
        iv->val[k] = iv->err[k] = 0.0; /* err accumulates the Gauss sum first */
    for (j = 0; j < 8; j++) {
        int side;

        for (side = 0; side < (j == 7 ? 1 : 2); side++) {
            double u = side == 0 ? c - hl * xgk[j] : c + hl * xgk[j];

            rc = eval_at(q, u, err);
            if (rc != TF_OK)
                return rc;
            for (k = 0; k < p; k++) {
                iv->val[k] += wgk[j] * q->g[k];
                if (j % 2 == 1)
                    iv->err[k] += wg[j / 2] * q->g[k];
            }
        }
    }
    for (k = 0; k < p; k++) {
        iv->val[k] *= hl;
        iv->err[k] = fabs(iv->val[k] - hl * iv->err[k]);
    }
    return TF_OK;
}

static int cmp_double(const void *x, const void *y)
{
    double a = *(const double *)x, b = *(const double *)y;

    return (a > b) - (a < b);
}

/* The integration's breakpoints into bp, sorted: the PSD's frequencies and,
 * inside its range, each resonance's frequency and the points 1 and 4
 * half-widths either side; returns how many. */
static size_t breakpoints(const tf_psd *psd, const double complex *poles, size_t npoles, double *bp)
{
    double flo = psd->f[0], fhi = psd->f[psd->n - 1];
    size_t nbp = 0, i;

    for (i = 0; i < psd->n; i++)
        bp[nbp++] = psd->f[i];
    for (i = 0; i < npoles; i++) {
        double fn0 = cabs(poles[i]) / TWO_PI, hw = fabs(creal(poles[i])) / TWO_PI;
        double cand[5] = {fn0, fn0 - hw, fn0 + hw, fn0 - 4.0 * hw, fn0 + 4.0 * hw};
        int j;

        if (cimag(poles[i]) < 0.0)
            continue; /* its conjugate gives the same points */
        for (j = 0; j < 5; j++)
            if (cand[j] > flo && cand[j] < fhi)
                bp[nbp++] = cand[j];
    }
    qsort(bp, nbp, sizeof *bp, cmp_double);
    return nbp;
}

/* The first intervals, between distinct breakpoints, each integrated by
 * gk15 with its value and error in pool; their count into *niv. */
static int first_intervals(integrand *q, const double *bp, size_t nbp, interval *iv, double *pool,
                           size_t *niv_out, char *err)
{
    size_t p = q->p, niv = 0, i;
    int rc;

    /* Intervals between distinct breakpoints (closer than 1e-12 relative
     * are one). */
    for (i = 0; i + 1 < nbp; i++) {
        double a = log(bp[i]), b;
        size_t j = i + 1;

        while (j < nbp && bp[j] <= bp[i] * (1.0 + 1e-12))
            j++;
        if (j >= nbp)
            break;
        b = log(bp[j]);
        iv[niv].a = a;
        iv[niv].b = b;
        iv[niv].val = pool + 2 * niv * p;
        iv[niv].err = pool + (2 * niv + 1) * p;
        rc = gk15(q, &iv[niv], err);
        if (rc != TF_OK)
            return rc;
        niv++;
        i = j - 1;
    }
    *niv_out = niv;
    return TF_OK;
}

/* Each output's total and error estimate over the niv intervals into tot
 * and terr; returns 1 when every error is within rtol of its total. */
static int totals(const interval *iv, size_t niv, size_t p, double rtol, double *tot, double *terr)
{
    size_t i, k;
    int converged = 1;

    for (k = 0; k < p; k++)
        tot[k] = terr[k] = 0.0;
    for (i = 0; i < niv; i++)
        for (k = 0; k < p; k++) {
            tot[k] += iv[i].val[k];
            terr[k] += iv[i].err[k];
        }
    for (k = 0; k < p; k++)
        if (terr[k] > rtol * tot[k] && terr[k] > 1e-300)
            converged = 0;
    return converged;
}

/* The interval whose error weighs most against its output's total. */
static size_t worst_interval(const interval *iv, size_t niv, size_t p, const double *tot)
{
    size_t worst = 0, i, k;
    double wscore = -1.0;

    for (i = 0; i < niv; i++)
        for (k = 0; k < p; k++) {
            double sc = iv[i].err[k] / (tot[k] > 1e-300 ? tot[k] : 1e-300);

            if (sc > wscore) {
                wscore = sc;
                worst = i;
            }
        }
    return worst;
}

/* Bisects interval worst into it and the new interval niv, integrating
 * both again. */
static int bisect(integrand *q, interval *iv, double *pool, size_t worst, size_t niv, char *err)
{
    size_t p = q->p;
    double a = iv[worst].a, b = iv[worst].b, mid = 0.5 * (a + b);
    int rc;

    iv[niv].a = mid;
    iv[niv].b = b;
    iv[niv].val = pool + 2 * niv * p;
    iv[niv].err = pool + (2 * niv + 1) * p;
    iv[worst].b = mid;
    rc = gk15(q, &iv[worst], err);
    if (rc == TF_OK)
        rc = gk15(q, &iv[niv], err);
    return rc;
}

/* TF_EINPUT when a pole inside the PSD's range is on the frequency axis
 * (|Re p| <= TF_SPECTRUM_UNDAMPED |p|): near it |H|^2 grows as
 * 1/(w - w_n)^2, whose integral is infinite, and an adaptive rule whose
 * nodes never land on w_n would return a finite number. */
static int undamped(const tf_psd *psd, const double complex *poles, size_t npoles, char *err)
{
    double flo = psd->f[0], fhi = psd->f[psd->n - 1], low = HUGE_VAL;
    size_t i;

    for (i = 0; i < npoles; i++) {
        double fn0 = cabs(poles[i]) / TWO_PI;

        if (fn0 > flo && fn0 < fhi &&
            fabs(creal(poles[i])) <= TF_SPECTRUM_UNDAMPED * cabs(poles[i]))
            low = fmin(low, fn0);
    }
    if (low < HUGE_VAL)
        return tf_status_set(err, TF_EINPUT,
                             "an undamped mode at %.6g Hz, inside the spectrum's %g to %g Hz: its "
                             "response PSD is not integrable, the r.m.s. infinite (a damper in the "
                             "mode's links makes it finite)",
                             low, flo, fhi);
    return TF_OK;
}

int tf_spectrum_ms(const tf_psd *psd, tf_resp_fn fn, void *ctx, size_t p,
                   const double complex *poles, size_t npoles, double rtol, double *ms, char *err)
{
    integrand q = {psd, fn, ctx, p, NULL, NULL};
    interval *iv = NULL;
    double *bp = NULL, *pool = NULL, *tot = NULL, *terr = NULL;
    size_t nbp = 0, niv = 0, cap = TF_SPECTRUM_MAX_INTERVALS, k;
    int rc = TF_OK;

    if (rtol <= 0.0)
        rtol = TF_SPECTRUM_RTOL;
    q.h = malloc((p + 1) * sizeof *q.h);
    q.g = malloc((p + 1) * sizeof *q.g);
    bp = malloc((psd->n + 5 * npoles) * sizeof *bp);
    iv = malloc(cap * sizeof *iv);
    pool = malloc(2 * cap * p * sizeof *pool);
    tot = malloc(p * sizeof *tot);
    terr = malloc(p * sizeof *terr);
    if (!q.h || !q.g || !bp || !iv || !pool || !tot || !terr) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if ((rc = undamped(psd, poles, npoles, err)) != TF_OK)
        goto done;
    nbp = breakpoints(psd, poles, npoles, bp);
    if ((rc = first_intervals(&q, bp, nbp, iv, pool, &niv, err)) != TF_OK)
        goto done;
    for (;;) {
        size_t worst;

        if (totals(iv, niv, p, rtol, tot, terr))
            break;
        if (niv + 1 >= cap) {
            rc = tf_status_set(err, TF_ENUMERIC,
                               "the mean square did not converge to %g in %d intervals", rtol,
                               TF_SPECTRUM_MAX_INTERVALS);
            goto done;
        }
        /* Bisect the interval whose error weighs most against its
         * output's total. */
        worst = worst_interval(iv, niv, p, tot);
        if ((rc = bisect(&q, iv, pool, worst, niv, err)) != TF_OK)
            goto done;
        niv++;
    }
    for (k = 0; k < p; k++)
        ms[k] = tot[k];
done:
    free(q.h);
    free(q.g);
    free(bp);
    free(iv);
    free(pool);
    free(tot);
    free(terr);
    return rc;
}

int tf_spectrum_lti_ms(const tf_psd *psd, const tf_lti *s, double *ms, char *err)
{
    tf_lti_freq *w = NULL;
    double complex *poles = malloc((s->n + 1) * sizeof *poles);
    int rc;

    if (poles == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    rc = tf_lti_poles(s, poles, err);
    if (rc == TF_OK)
        rc = tf_lti_freq_alloc(s, &w, err);
    if (rc == TF_OK)
        rc = tf_spectrum_ms(psd, tf_lti_freq_fn, w, s->p, poles, s->n, 0.0, ms, err);
    tf_lti_freq_free(w);
    free(poles);
    return rc;
}
