/* peaks.c: peak search on the slope of the gain, Brent refinement, grid detail near roots. */
#include "tfgen/peaks.h"
#include "tfgen/status.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Detail points closer than this (relative) to a kept point are dropped:
 * well below any detail spacing a damping ratio of 1e-9 needs. */
#define DEDUP_REL 1e-13

/* Poles with a half-width delta below this get no detail: a damping ratio
 * of 1e-10 is at the level of eig's rounding for |A| / |p| up to 1e6, so
 * such a pole is undamped to working precision (its peak is unbounded),
 * and detail points would crowd onto the pole itself. */
#define DETAIL_MIN_DELTA 1e-10

/* At most this many Brent steps; zeroin needs about 10 to 40 here. */
#define BRENT_MAXIT 200

struct tf_peaks_ss {
    tf_freqresp *plain; /* (A, b, C): the gain, exactly as the Bode table, and
                           c (jwI - A)^-2 b by tf_freqresp_eval_deriv */
    size_t p;
    tf_quantity q;
    double last_w, last_wd; /* the frequencies h and d hold, or 0 */
    double complex *h, *d;  /* p responses and p second-resolvent products (then p
                               scratch: the gain itself always comes from h) */
};

int tf_peaks_ss_alloc(const tf_ss *ss, tf_quantity q, tf_peaks_ss **out, char *err)
{
    size_t p = ss->p;
    tf_peaks_ss *g = calloc(1, sizeof *g);
    int rc;

    *out = NULL;
    if (g == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    g->p = p;
    g->q = q;
    g->h = malloc(p * sizeof *g->h);
    g->d = malloc(2 * p * sizeof *g->d);
    if (!g->h || !g->d) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state model", ss->n);
        goto done;
    }
    rc = tf_freqresp_alloc(ss, TF_FREQ_HESS, &g->plain, err);
done:
    if (rc != TF_OK) {
        tf_peaks_ss_free(g);
        return rc;
    }
    *out = g;
    return TF_OK;
}

void tf_peaks_ss_free(tf_peaks_ss *g)
{
    if (g == NULL)
        return;
    tf_freqresp_free(g->plain);
    free(g->h);
    free(g->d);
    free(g);
}

/*
 * The gain of a displacement response h (m/N) for quantity q at omega
 * into *db and, unless slope is NULL, the slope from its derivative
 * dhdw = dh/dw: d ln|H| / d ln w = w Re(conj(h) dh/dw) / |h|^2, plus
 * 0, 1 or 2 for the quantity's factor jw.  The dense and the sparse gain
 * share it.
 */
static int gain_of(double complex h, double complex dhdw, double omega, tf_quantity q, double *db,
                   double *slope, char *err)
{
    double complex hq = tf_freqresp_quantity(h, omega, q);
    double m = q == TF_ACC ? 2.0 : q == TF_VEL ? 1.0 : 0.0;
    double a2 = creal(h) * creal(h) + cimag(h) * cimag(h);

    if (hq == 0.0 || !(a2 > 0.0) || !isfinite(a2))
        return tf_status_set(err, TF_ENUMERIC,
                             "the response is exactly 0 at %.17g rad/s (a transmission zero on "
                             "the frequency axis): its gain in dB is -infinity",
                             omega);
    *db = tf_freqresp_db(hq);
    if (slope != NULL)
        *slope = m + omega * creal(conj(h) * dhdw) / a2;
    return TF_OK;
}

int tf_peaks_ss_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    tf_peaks_ss *g = ctx;
    int rc;

    if (omega != g->last_w) {
        g->last_w = 0.0;
        g->last_wd = 0.0;
        if ((rc = tf_freqresp_eval(g->plain, omega, g->h, err)) != TF_OK)
            return rc;
        g->last_w = omega;
    }
    if (slope != NULL && omega != g->last_wd) {
        g->last_wd = 0.0;
        if ((rc = tf_freqresp_eval_deriv(g->plain, omega, g->d + g->p, g->d, err)) != TF_OK)
            return rc;
        g->last_wd = omega;
    }
    /* dH/dw = -j D with D = c (jwI - A)^-2 b. */
    return gain_of(g->h[k], slope != NULL ? CMPLX(cimag(g->d[k]), -creal(g->d[k])) : 0.0, omega,
                   g->q, db, slope, err);
}

struct tf_peaks_sparse {
    tf_sparse *sp;
    size_t p;
    tf_quantity q;
    double last_w, last_wd; /* the frequencies h and dh hold, or 0 */
    double complex *h, *dh; /* p responses and their derivatives d/dw */
};

int tf_peaks_sparse_alloc(const tf_model *m, const size_t *out, size_t p, tf_quantity q,
                          tf_peaks_sparse **g, char *err)
{
    tf_peaks_sparse *s = calloc(1, sizeof *s);
    int rc;

    *g = NULL;
    if (s == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    s->p = p;
    s->q = q;
    s->h = malloc((p ? p : 1) * sizeof *s->h);
    s->dh = malloc((p ? p : 1) * sizeof *s->dh);
    if (!s->h || !s->dh)
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
    else
        rc = tf_sparse_alloc(m, out, p, &s->sp, err);
    if (rc != TF_OK) {
        tf_peaks_sparse_free(s);
        return rc;
    }
    *g = s;
    return TF_OK;
}

void tf_peaks_sparse_free(tf_peaks_sparse *g)
{
    if (g == NULL)
        return;
    tf_sparse_free(g->sp);
    free(g->h);
    free(g->dh);
    free(g);
}

int tf_peaks_sparse_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    tf_peaks_sparse *g = ctx;
    int rc;

    if (slope != NULL && omega != g->last_wd) {
        g->last_w = g->last_wd = 0.0;
        if ((rc = tf_sparse_eval_deriv(g->sp, omega, g->h, g->dh, err)) != TF_OK)
            return rc;
        g->last_w = g->last_wd = omega;
    } else if (omega != g->last_w) {
        g->last_w = g->last_wd = 0.0;
        if ((rc = tf_sparse_eval(g->sp, omega, g->h, err)) != TF_OK)
            return rc;
        g->last_w = omega;
    }
    return gain_of(g->h[k], slope != NULL ? g->dh[k] : 0.0, omega, g->q, db, slope, err);
}

typedef struct {
    tf_gain_fn fn;
    void *ctx;
    size_t k;
} gain_call;

static int slope_at(const gain_call *c, double u, double *s, char *err)
{
    double db;

    return c->fn(c->ctx, c->k, exp(u), &db, s, err);
}

/*
 * Brent's zeroin on the slope over [a, b] with fa > 0 > fb: bisection,
 * secant and inverse quadratic interpolation, keeping the root bracketed,
 * to a tolerance of a few ulps of u.
 */
static int brent_root(const gain_call *c, double a, double b, double fa, double fb, double *root,
                      char *err)
{
    double cc = a, fc = fa, d = b - a, e = d;
    int it, rc;

    for (it = 0; it < BRENT_MAXIT; it++) {
        double tol, m, p, q, r, s;

        if ((fb > 0.0) == (fc > 0.0)) {
            cc = a;
            fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b;
            b = cc;
            cc = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        tol = 2.0 * DBL_EPSILON * fabs(b) + 0.5 * DBL_MIN;
        m = 0.5 * (cc - b);
        if (fabs(m) <= tol || fb == 0.0)
            break;
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            s = fb / fa;
            if (a == cc) {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                q = fa / fc;
                r = fb / fc;
                p = s * (2.0 * m * q * (q - r) - (b - a) * (r - 1.0));
                q = (q - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0.0)
                q = -q;
            else
                p = -p;
            if (2.0 * p < 3.0 * m * q - fabs(tol * q) && p < fabs(0.5 * e * q)) {
                e = d;
                d = p / q;
            } else {
                d = e = m;
            }
        } else {
            d = e = m;
        }
        a = b;
        fa = fb;
        b += fabs(d) > tol ? d : (m > 0.0 ? tol : -tol);
        if ((rc = slope_at(c, b, &fb, err)) != TF_OK)
            return rc;
    }
    *root = b;
    return TF_OK;
}

/* The slope at grid point i, evaluated once (s[i] is NAN until then). */
static int slope_at_point(const gain_call *c, const double *w, double *s, size_t i, char *err)
{
    double db;

    if (!isnan(s[i]))
        return TF_OK;
    return c->fn(c->ctx, c->k, w[i], &db, &s[i], err);
}

/*
 * Picks the bracket of a maximum near grid point i (a local maximum of the
 * sampled gain, or an end interval): [a, b] with slope > tol at a and
 * < -tol at b, trying [i-1, i+1], then its halves.  *a = *b when the
 * neighbourhood is flat to TF_PEAK_SLOPE_TOL (rounding, not a peak).
 */
static int bracket(const gain_call *c, const double *w, double *s, size_t lo, size_t mid, size_t hi,
                   size_t *a, size_t *b, char *err)
{
    int rc;

    *a = *b = mid;
    if ((rc = slope_at_point(c, w, s, lo, err)) != TF_OK ||
        (rc = slope_at_point(c, w, s, hi, err)) != TF_OK)
        return rc;
    if (s[lo] > TF_PEAK_SLOPE_TOL && s[hi] < -TF_PEAK_SLOPE_TOL) {
        *a = lo;
        *b = hi;
        return TF_OK;
    }
    if (mid == lo || mid == hi || (rc = slope_at_point(c, w, s, mid, err)) != TF_OK)
        return rc;
    if (s[lo] > TF_PEAK_SLOPE_TOL && s[mid] < -TF_PEAK_SLOPE_TOL) {
        *a = lo;
        *b = mid;
    } else if (s[mid] > TF_PEAK_SLOPE_TOL && s[hi] < -TF_PEAK_SLOPE_TOL) {
        *a = mid;
        *b = hi;
    }
    return TF_OK;
}

/* The maximum inside the bracket [w[a], w[b]] (slopes s of opposite
 * signs): the root *u (ln w) of the slope and the gain *dbu there.
 * *lost is set (and TF_OK returned) when the root's gain is below the
 * bracket's, if lost is not NULL; otherwise that is an error. */
static int refine(const gain_call *c, const double *w, const double *s, const double *db, size_t a,
                  size_t b, double *u, double *dbu, int *lost, char *err)
{
    double su;
    int rc = brent_root(c, log(w[a]), log(w[b]), s[a], s[b], u, err);

    if (rc == TF_OK)
        rc = c->fn(c->ctx, c->k, exp(*u), dbu, &su, err);
    if (rc != TF_OK) {
        /* The slope runs to +inf and back from -inf only across a
         * pole on the axis: an undamped mode, whose peak is infinite. */
        if (rc == TF_ENUMERIC)
            tf_status_set(err, rc,
                          "the gain is unbounded between %.9g and %.9g Hz: a "
                          "pole on the frequency axis (an undamped mode) has no finite "
                          "peak",
                          w[a] / (2.0 * M_PI), w[b] / (2.0 * M_PI));
        return rc;
    }
    /* The slope's root is the maximum: the gain there is at least that
     * of the bracket's ends, up to rounding.  A grid point higher still
     * would mean an evaluation in trouble. */
    if (*dbu < fmax(db[a], db[b]) - 1e-9) {
        rc = tf_status_set(err, TF_ENUMERIC,
                           "peak refinement near %.6g rad/s lost accuracy (%.17g dB below "
                           "the grid's %.17g dB)",
                           exp(*u), *dbu, fmax(db[a], db[b]));
        if (lost != NULL) {
            *lost = 1;
            rc = TF_OK;
        }
    }
    return rc;
}

/* Records a grid frequency without a gain. */
static void skip_point(tf_peaks_skip *skip, double omega)
{
    if (skip->unevaluated++ == 0)
        skip->uneval_lo = skip->uneval_hi = omega;
    skip->uneval_lo = fmin(skip->uneval_lo, omega);
    skip->uneval_hi = fmax(skip->uneval_hi, omega);
}

/* The gain on the grid into db; slopes only where a maximum may be, since
 * they cost a second solve.  With skip, a frequency whose gain fails
 * numerically is NAN (never a local maximum, never a bracket's end). */
static int grid_gains(const gain_call *c, const double *w, size_t nw, double *s, double *db,
                      tf_peaks_skip *skip, char *err)
{
    size_t i;
    int rc;

    for (i = 0; i < nw; i++) {
        s[i] = NAN;
        if ((rc = c->fn(c->ctx, c->k, w[i], &db[i], NULL, err)) == TF_OK)
            continue;
        if (rc != TF_ENUMERIC || skip == NULL)
            return rc;
        db[i] = NAN;
        skip_point(skip, w[i]);
    }
    return TF_OK;
}

/* Which grid interval to bracket around point i, or 0 when i is no
 * candidate: the first interval (a maximum between w[0] and w[1] need not
 * show in the samples), every sampled local maximum, the last interval. */
static int candidate(const double *db, size_t nw, size_t i, size_t *lo, size_t *mid, size_t *hi)
{
    int local = i > 0 && i + 1 < nw && db[i] > db[i - 1] && db[i] >= db[i + 1];

    if (i == 0 && !(nw > 2 && db[1] > db[0] && db[1] >= db[2])) {
        *lo = *mid = 0;
        *hi = 1;
    } else if (local) {
        *lo = i - 1;
        *mid = i;
        *hi = i + 1;
    } else if (i == nw - 1 && !(nw > 2 && db[nw - 2] > db[nw - 3] && db[nw - 2] >= db[nw - 1])) {
        *lo = nw - 2;
        *mid = *hi = nw - 1;
    } else {
        return 0;
    }
    /* A neighbour without a gain (NAN) leaves the maximum unknown; the
     * skipped frequencies are reported as such. */
    return !isnan(db[*lo]) && !isnan(db[*mid]) && !isnan(db[*hi]);
}

int tf_peaks_find_noted(tf_gain_fn fn, void *ctx, size_t k, const double *w, size_t nw,
                        tf_peak **out, size_t *npeak, tf_peaks_skip *skip, char *err)
{
    gain_call c = {fn, ctx, k};
    double *s = malloc(nw * sizeof *s), *db = malloc(nw * sizeof *db);
    tf_peak *pk = NULL;
    size_t i, np = 0;
    int rc = TF_OK;

    *out = NULL;
    *npeak = 0;
    if (skip != NULL)
        memset(skip, 0, sizeof *skip);
    if (nw < 2) {
        rc = tf_status_set(err, TF_EINPUT, "a peak search needs at least 2 frequencies");
        goto done;
    }
    if (!s || !db || (pk = malloc(nw / 2 * sizeof *pk + 2 * sizeof *pk)) == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nw);
        goto done;
    }
    if ((rc = grid_gains(&c, w, nw, s, db, skip, err)) != TF_OK)
        goto done;
    for (i = 0; i < nw; i++) {
        size_t a, b, lo, mid, hi;
        double u, dbu;
        int lost = 0;

        if (!candidate(db, nw, i, &lo, &mid, &hi))
            continue;
        if ((rc = bracket(&c, w, s, lo, mid, hi, &a, &b, err)) != TF_OK)
            goto done;
        if (a == b)
            continue;
        if ((rc = refine(&c, w, s, db, a, b, &u, &dbu, skip ? &lost : NULL, err)) != TF_OK)
            goto done;
        if (lost) {
            if (skip->dropped++ == 0) {
                skip->drop_omega = w[mid];
                skip->drop_db = db[mid];
                memcpy(skip->why, err, sizeof skip->why);
            }
            continue;
        }
        /* Neighbouring brackets share an end; a root found twice counts once. */
        if (np > 0 && fabs(u - log(pk[np - 1].omega)) <= 8.0 * DBL_EPSILON * fabs(u))
            continue;
        pk[np].omega = exp(u);
        pk[np].mag_db = dbu;
        np++;
    }
    if (np == 0) {
        free(pk);
        pk = NULL;
    }
    *out = pk;
    *npeak = np;
    pk = NULL;
done:
    free(pk);
    free(s);
    free(db);
    return rc;
}

int tf_peaks_find(tf_gain_fn fn, void *ctx, size_t k, const double *w, size_t nw, tf_peak **out,
                  size_t *npeak, char *err)
{
    return tf_peaks_find_noted(fn, ctx, k, w, nw, out, npeak, NULL, err);
}

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;

    return a < b ? -1 : a > b ? 1 : 0;
}

int tf_peaks_grid_detail(const double complex *pole, size_t npole, const double *w, size_t nw,
                         double **out, size_t *nout, char *err)
{
    const size_t per = 2 * TF_DETAIL_PER_HW * TF_DETAIL_HALFWIDTHS + 1;
    double lo, hi, h, *all = NULL;
    size_t i, j, n = 0, kept = 0, cap;

    *out = NULL;
    *nout = 0;
    if (nw == 0)
        return tf_status_set(err, TF_EINPUT, "empty grid");
    lo = w[0];
    hi = w[nw - 1];
    /* The grid's coarsest log spacing decides whether detail is needed. */
    h = 0.0;
    for (i = 1; i < nw; i++)
        h = fmax(h, log(w[i] / w[i - 1]));
    cap = nw + npole * per;
    if ((all = malloc(cap * sizeof *all)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-point grid", cap);
    memcpy(all, w, nw * sizeof *all);
    n = nw;
    for (i = 0; i < npole; i++) {
        double wd = cimag(pole[i]), delta = -creal(pole[i]) / cimag(pole[i]), step, u0;

        if (!(wd > 0.0) || !(delta >= DETAIL_MIN_DELTA) || wd < lo || wd > hi)
            continue;
        step = delta / TF_DETAIL_PER_HW;
        if (!(step < h))
            continue;
        u0 = log(wd);
        for (j = 0; j < per; j++) {
            double t = (double)j - (double)(per / 2), v = exp(u0 + step * t);

            if (v > lo && v < hi)
                all[n++] = v;
        }
    }
    qsort(all, n, sizeof *all, cmp_double);
    /* Drop near-duplicates; the core grid's own points are never dropped
     * (the ends are exact, and a core point beats a detail point). */
    for (i = 0; i < n; i++) {
        if (kept > 0 && all[i] - all[kept - 1] <= DEDUP_REL * all[i]) {
            if (bsearch(&all[i], w, nw, sizeof *w, cmp_double) != NULL)
                all[kept - 1] = all[i];
            continue;
        }
        all[kept++] = all[i];
    }
    *out = all;
    *nout = kept;
    return TF_OK;
}

size_t tf_peaks_nearest_pole(const double complex *pole, size_t npole, double omega)
{
    size_t i, best = npole, pass;
    double bd = HUGE_VAL;

    /* First among the poles with Im p > 0; failing those, any nonzero pole. */
    for (pass = 0; pass < 2 && best == npole; pass++)
        for (i = 0; i < npole; i++) {
            double dist = cabs(CMPLX(0.0, omega) - pole[i]);

            if (pole[i] == 0.0 || (pass == 0 && !(cimag(pole[i]) > 0.0)))
                continue;
            if (dist < bd) {
                bd = dist;
                best = i;
            }
        }
    return best;
}

int tf_peaks_auto_range(const double complex *root, size_t nroot, double *wmin, double *wmax,
                        char *err)
{
    double lo = HUGE_VAL, hi = 0.0;
    size_t i;

    for (i = 0; i < nroot; i++) {
        double r = cabs(root[i]);

        if (r > 0.0 && isfinite(r)) {
            lo = fmin(lo, r);
            hi = fmax(hi, r);
        }
    }
    if (!(hi > 0.0))
        return tf_status_set(err, TF_EINPUT,
                             "no nonzero pole or zero to choose a frequency range "
                             "from: give both ends (fmin and fmax)");
    *wmin = pow(10.0, floor(log10(lo)) - 1.0);
    *wmax = pow(10.0, ceil(log10(hi)) + 1.0);
    return TF_OK;
}

int tf_peaks_range(const tf_zpk *z, double fmin_hz, double fmax_hz, double *wmin, double *wmax,
                   char *err)
{
    double complex *roots = NULL;
    double alo = 0.0, ahi = 0.0;
    size_t n = 0, k, i;
    int rc = TF_OK;

    if (!(fmin_hz > 0.0) || !(fmax_hz > 0.0)) {
        size_t cap = z->n;

        for (k = 0; k < z->p; k++)
            cap += z->n_zero[k];
        if ((roots = malloc((cap ? cap : 1) * sizeof *roots)) == NULL)
            return tf_status_set(err, TF_ENOMEM, "out of memory");
        for (i = 0; i < z->n; i++)
            roots[n++] = z->pole[i];
        for (k = 0; k < z->p; k++)
            for (i = 0; i < z->n_zero[k]; i++)
                roots[n++] = z->zero[k * z->n + i];
        rc = tf_peaks_auto_range(roots, n, &alo, &ahi, err);
        free(roots);
        if (rc != TF_OK)
            return rc;
    }
    *wmin = fmin_hz > 0.0 ? 2.0 * M_PI * fmin_hz : alo;
    *wmax = fmax_hz > 0.0 ? 2.0 * M_PI * fmax_hz : ahi;
    if (!(*wmax > *wmin))
        return tf_status_set(err, TF_EINPUT, "the frequency range %.6g to %.6g Hz is empty",
                             *wmin / (2.0 * M_PI), *wmax / (2.0 * M_PI));
    return TF_OK;
}

/* npts log-spaced frequencies from wmin to wmax with detail around the
 * roots root[0..nr) (tf_peaks_grid_detail): the grid of the dense and the
 * sparse search alike.  *w is new, *nw long. */
static int detail_grid(const double complex *root, size_t nr, double wmin, double wmax, size_t npts,
                       double **w, size_t *nw, char *err)
{
    double *core;
    int rc;

    *w = NULL;
    *nw = 0;
    if (npts < 2)
        return tf_status_set(err, TF_EINPUT,
                             "a peak search or a figure needs at least 2 frequencies, got %zu",
                             npts);
    if (npts > TF_MAX_POINTS)
        return tf_status_set(err, TF_EINPUT, "a peak search grid has at most %u frequencies",
                             (unsigned)TF_MAX_POINTS);
    if ((core = malloc(npts * sizeof *core)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", npts);
    if ((rc = tf_freqresp_grid(wmin, wmax, npts, core, err)) == TF_OK)
        rc = tf_peaks_grid_detail(root, nr, core, npts, w, nw, err);
    free(core);
    return rc;
}

int tf_peaks_grid(const tf_zpk *z, double wmin, double wmax, size_t npts, double **w, size_t *nw,
                  char *err)
{
    double complex *roots = NULL;
    size_t nr = z->n, k, i;
    int rc;

    *w = NULL;
    *nw = 0;
    for (k = 0; k < z->p; k++)
        nr += z->n_zero[k];
    if ((roots = malloc((nr ? nr : 1) * sizeof *roots)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", npts);
    /* Lightly damped zeros matter as much as poles: a maximum between two
     * sharp antiresonances is a peak too, and the notches' depth is drawn. */
    memcpy(roots, z->pole, z->n * sizeof *roots);
    nr = z->n;
    for (k = 0; k < z->p; k++)
        for (i = 0; i < z->n_zero[k]; i++)
            roots[nr++] = z->zero[k * z->n + i];
    rc = detail_grid(roots, nr, wmin, wmax, npts, w, nw, err);
    free(roots);
    return rc;
}

void tf_peaks_set_free(tf_peaks_set *s)
{
    size_t k;

    if (s == NULL)
        return;
    for (k = 0; s->peak != NULL && k < s->p; k++)
        free(s->peak[k]);
    for (k = 0; s->pole != NULL && k < s->p; k++)
        free(s->pole[k]);
    free(s->peak);
    free(s->pole);
    free(s->npeak);
    free(s->skip);
    free(s->w);
    free(s);
}

/* The nearest pole of every peak of output k (tf_peaks_nearest_pole). */
static int match_poles(tf_peaks_set *s, const double complex *pole, size_t npole, size_t k,
                       char *err)
{
    size_t i;

    if (s->npeak[k] == 0)
        return TF_OK;
    if ((s->pole[k] = malloc(s->npeak[k] * sizeof *s->pole[k])) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (i = 0; i < s->npeak[k]; i++) {
        size_t j = tf_peaks_nearest_pole(pole, npole, s->peak[k][i].omega);
        tf_peak_pole *pp = &s->pole[k][i];

        pp->found = j < npole;
        pp->pole = pp->found ? pole[j] : 0.0;
        pp->zeta = pp->found ? tf_zpk_zeta(pole[j]) : NAN;
    }
    return TF_OK;
}

/*
 * Every output's gain on the whole grid, evaluated in one pass: a solve
 * answers all outputs at once (the gain functions keep the last
 * frequency's responses), so output k > 0 costs nothing more on the grid.
 * db[i * p + k]; NAN where the gain failed numerically, with the first
 * failure's status and message kept for the search to record.
 */
typedef struct {
    tf_gain_fn fn;
    void *ctx;
    const double *w;
    size_t nw, p;
    double *db;
    int rc;
    char why[TF_ERRLEN];
} grid_cache;

static int cache_fill(grid_cache *c, char *err)
{
    size_t i, k;
    int rc;

    if ((c->db = malloc((c->nw ? c->nw : 1) * c->p * sizeof *c->db)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", c->nw);
    for (i = 0; i < c->nw; i++)
        for (k = 0; k < c->p; k++) {
            double *v = &c->db[i * c->p + k];

            if ((rc = c->fn(c->ctx, k, c->w[i], v, NULL, c->why)) == TF_OK)
                continue;
            if (rc != TF_ENUMERIC) {
                memcpy(err, c->why, TF_ERRLEN);
                return rc;
            }
            *v = NAN;
        }
    return TF_OK;
}

/* A tf_gain_fn for ctx = a grid_cache: the cached gain at a grid point, the
 * underlying function anywhere else and for every slope. */
static int cached_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    grid_cache *c = ctx;
    size_t lo = 0, hi = c->nw;

    if (slope == NULL) {
        while (lo < hi) {
            size_t mid = lo + (hi - lo) / 2;

            if (c->w[mid] < omega)
                lo = mid + 1;
            else
                hi = mid;
        }
        if (lo < c->nw && c->w[lo] == omega) {
            *db = c->db[lo * c->p + k];
            if (!isnan(*db))
                return TF_OK;
            memcpy(err, c->why, TF_ERRLEN);
            return TF_ENUMERIC;
        }
    }
    return c->fn(c->ctx, k, omega, db, slope, err);
}

/* A new set for p outputs, its arrays zeroed. */
static int set_alloc(size_t p, const tf_grid *g, tf_peaks_set **out, char *err)
{
    tf_peaks_set *s = calloc(1, sizeof *s);

    *out = NULL;
    if (s == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    s->p = p;
    s->points = g->points;
    s->peak = calloc(p, sizeof *s->peak);
    s->pole = calloc(p, sizeof *s->pole);
    s->npeak = calloc(p, sizeof *s->npeak);
    s->skip = calloc(p, sizeof *s->skip);
    if (s->peak == NULL || s->pole == NULL || s->npeak == NULL || s->skip == NULL) {
        tf_peaks_set_free(s);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    *out = s;
    return TF_OK;
}

/* Every output's peaks on s's grid by fn, with their nearest poles. */
static int search_outputs(tf_peaks_set *s, tf_gain_fn fn, void *ctx, const double complex *pole,
                          size_t npole, const char *const *names, char *err)
{
    grid_cache c;
    size_t k;
    int rc;

    memset(&c, 0, sizeof c);
    c.fn = fn;
    c.ctx = ctx;
    c.w = s->w;
    c.nw = s->nw;
    c.p = s->p;
    if ((rc = cache_fill(&c, err)) != TF_OK)
        goto done;
    for (k = 0; k < s->p; k++) {
        if ((rc = tf_peaks_find_noted(cached_gain, &c, k, s->w, s->nw, &s->peak[k], &s->npeak[k],
                                      &s->skip[k], err)) != TF_OK) {
            char inner[TF_ERRLEN];

            memcpy(inner, err, sizeof inner);
            if (names != NULL)
                tf_status_set(err, rc, "output '%s': %s", names[k], inner);
            else
                tf_status_set(err, rc, "output %zu: %s", k + 1, inner);
            goto done;
        }
        if ((rc = match_poles(s, pole, npole, k, err)) != TF_OK)
            goto done;
    }
done:
    free(c.db);
    return rc;
}

int tf_peaks_search_fn(tf_gain_fn fn, void *ctx, size_t p, const tf_zpk *z, const tf_grid *g,
                       const char *const *names, tf_peaks_set **out, char *err)
{
    tf_peaks_set *s = NULL;
    int rc;

    *out = NULL;
    if ((rc = set_alloc(p, g, &s, err)) != TF_OK)
        return rc;
    if ((rc = tf_peaks_range(z, g->fmin_hz, g->fmax_hz, &s->wmin, &s->wmax, err)) == TF_OK &&
        (rc = tf_peaks_grid(z, s->wmin, s->wmax, g->points, &s->w, &s->nw, err)) == TF_OK)
        rc = search_outputs(s, fn, ctx, z->pole, z->n, names, err);
    if (rc != TF_OK)
        tf_peaks_set_free(s);
    else
        *out = s;
    return rc;
}

int tf_peaks_search(const tf_ss *ss, const tf_zpk *z, tf_quantity q, const tf_grid *g,
                    const char *const *names, tf_peaks_set **out, char *err)
{
    tf_peaks_ss *gain = NULL;
    int rc;

    *out = NULL;
    if ((rc = tf_peaks_ss_alloc(ss, q, &gain, err)) != TF_OK)
        return rc;
    rc = tf_peaks_search_fn(tf_peaks_ss_gain, gain, ss->p, z, g, names, out, err);
    tf_peaks_ss_free(gain);
    return rc;
}

/* The range and grid of a sparse search, from the poles alone. */
static int pole_grid(tf_peaks_set *s, const double complex *pole, size_t n, const tf_grid *g,
                     char *err)
{
    double alo = 0.0, ahi = 0.0;
    int rc = TF_OK;

    if (!(g->fmin_hz > 0.0) || !(g->fmax_hz > 0.0))
        if ((rc = tf_peaks_auto_range(pole, n, &alo, &ahi, err)) != TF_OK)
            return rc;
    s->wmin = g->fmin_hz > 0.0 ? 2.0 * M_PI * g->fmin_hz : alo;
    s->wmax = g->fmax_hz > 0.0 ? 2.0 * M_PI * g->fmax_hz : ahi;
    if (!(s->wmax > s->wmin))
        return tf_status_set(err, TF_EINPUT, "the frequency range %.6g to %.6g Hz is empty",
                             s->wmin / (2.0 * M_PI), s->wmax / (2.0 * M_PI));
    return detail_grid(pole, n, s->wmin, s->wmax, g->points, &s->w, &s->nw, err);
}

int tf_peaks_search_sparse(const tf_model *m, const size_t *out, size_t p, const tf_ss *ss,
                           tf_quantity q, const tf_grid *g, const char *const *names,
                           tf_peaks_set **set, char *err)
{
    tf_peaks_set *s = NULL;
    tf_peaks_sparse *gain = NULL;
    double complex *pole = malloc((ss->n ? ss->n : 1) * sizeof *pole);
    int rc;

    *set = NULL;
    if (pole == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu poles", ss->n);
    if ((rc = set_alloc(p, g, &s, err)) != TF_OK)
        goto done;
    s->sparse = 1;
    if ((rc = tf_zpk_poles(ss, pole, err)) != TF_OK ||
        (rc = pole_grid(s, pole, ss->n, g, err)) != TF_OK ||
        (rc = tf_peaks_sparse_alloc(m, out, p, q, &gain, err)) != TF_OK)
        goto done;
    rc = search_outputs(s, tf_peaks_sparse_gain, gain, pole, ss->n, names, err);
done:
    free(pole);
    tf_peaks_sparse_free(gain);
    if (rc != TF_OK)
        tf_peaks_set_free(s);
    else
        *set = s;
    return rc;
}
