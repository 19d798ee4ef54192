/* peaks.c: peak search on the slope of the gain, Brent refinement, grid detail near roots. */
#include "tfgen/peaks.h"
#include "tfgen/status.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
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

/* Brent's tolerance in u = ln w where its steps are uncertified solves
 * (a step function other than the gain's): their slopes place the root
 * to about 1e-13 of its frequency (1.5e-12 at most against refined steps
 * on the branched chains of the tests), and below about 1e-11 their
 * rounding makes the interpolation fail, so that the bracket only halves.
 * Stopping at 1e-14 (relative in frequency) saved a quarter of the steps
 * at 200 masses and moved no peak of 98 random chains by more than
 * 1.5e-12 (1.7e-14 at 200 masses).  With exact slopes the tolerance is a
 * few ulps of u. */
#define STEP_TOL 1e-14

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
    double last_w, last_wd; /* the frequencies h and dh hold, certified, or 0 */
    double last_grid;       /* the frequency h holds from an unrefined solve, or 0 */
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

    g->last_grid = 0.0;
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

/*
 * The search grid's gain and slope for ctx = a tf_peaks_sparse: one
 * unrefined, uncertified solve a frequency and one for the derivative
 * (tf_sparse_eval_uncertified), under two thirds of a certified gain's
 * cost.  Grid values only pick where to look: every bracket's ends and
 * every peak are then evaluated certified by tf_peaks_sparse_gain, and a
 * bracket whose certified slope fails is left out as an unevaluated
 * frequency, as a failed grid gain was.
 */
static int sparse_grid_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    tf_peaks_sparse *g = ctx;
    int rc;

    if (omega != g->last_grid) {
        g->last_w = g->last_wd = g->last_grid = 0.0;
        if ((rc = tf_sparse_eval_uncertified(g->sp, omega, TF_SPARSE_UNREFINED, g->h, g->dh,
                                             err)) != TF_OK)
            return rc;
        g->last_grid = omega;
    }
    return gain_of(g->h[k], g->dh[k], omega, g->q, db, slope, err);
}

/*
 * A refinement step's gain and slope for ctx = a tf_peaks_sparse: one
 * unrefined, uncertified solve and one for the derivative, as the grid's
 * (sparse_grid_gain), under a third of a certified gain's cost.  Each
 * step only leads Brent's search to the slope's root, where
 * tf_peaks_sparse_gain then certifies the gain; the backward-stable
 * solve's slope moves that root by about 1e-13 of its frequency (on the
 * branched chains of the tests, 1.5e-12 at most against refined steps).
 */
static int sparse_step_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    tf_peaks_sparse *g = ctx;
    int rc;

    g->last_w = g->last_wd = g->last_grid = 0.0;
    if ((rc = tf_sparse_eval_uncertified(g->sp, omega, TF_SPARSE_UNREFINED, g->h, g->dh, err)) !=
        TF_OK)
        return rc;
    return gain_of(g->h[k], g->dh[k], omega, g->q, db, slope, err);
}

/* The sloped search's forget for ctx = a tf_peaks_sparse. */
static void sparse_forget(void *ctx)
{
    tf_peaks_sparse *g = ctx;

    g->last_w = g->last_wd = g->last_grid = 0.0;
    tf_sparse_forget(g->sp);
}

/* The gain of output k: fn for the values a search keeps (a bracket's
 * ends, a peak), step for the slopes inside a refinement, which only lead
 * to the root that fn then evaluates (it may skip a certificate). */
typedef struct {
    tf_gain_fn fn, step;
    void *ctx;
    size_t k;
} gain_call;

static int slope_at(const gain_call *c, double u, double *s, char *err)
{
    double db;

    return c->step(c->ctx, c->k, exp(u), &db, s, err);
}

/*
 * Brent's zeroin on the slope over [a, b] with fa > 0 > fb: bisection,
 * secant and inverse quadratic interpolation, keeping the root bracketed,
 * to a tolerance of a few ulps of u, or STEP_TOL with uncertified steps.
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
        if (c->step != c->fn)
            tol = fmax(tol, STEP_TOL);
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

/* The slope at grid point i, evaluated once (s[i] is NAN until then),
 * and the gain db[i] again from the same evaluation: a grid gain may come
 * from a cheaper solve (sparse_grid_gain), a bracket's ends never do. */
static int slope_at_point(const gain_call *c, const double *w, double *s, double *db, size_t i,
                          char *err)
{
    if (!isnan(s[i]))
        return TF_OK;
    return c->fn(c->ctx, c->k, w[i], &db[i], &s[i], err);
}

/*
 * Picks the bracket of a maximum near grid point i (a local maximum of the
 * sampled gain, or an end interval): [a, b] with slope > tol at a and
 * < -tol at b, trying [i-1, i+1], then its halves.  *a = *b when the
 * neighbourhood is flat to TF_PEAK_SLOPE_TOL (rounding, not a peak).
 */
static int bracket(const gain_call *c, const double *w, double *s, double *db, size_t lo,
                   size_t mid, size_t hi, size_t *a, size_t *b, char *err)
{
    int rc;

    *a = *b = mid;
    if ((rc = slope_at_point(c, w, s, db, lo, err)) != TF_OK ||
        (rc = slope_at_point(c, w, s, db, hi, err)) != TF_OK)
        return rc;
    if (s[lo] > TF_PEAK_SLOPE_TOL && s[hi] < -TF_PEAK_SLOPE_TOL) {
        *a = lo;
        *b = hi;
        return TF_OK;
    }
    if (mid == lo || mid == hi || (rc = slope_at_point(c, w, s, db, mid, err)) != TF_OK)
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

/* The maximum inside the bracket [ua, ub] (ln w; slopes sa > 0 > sb
 * there): the root *u of the slope and the gain *dbu there.  *lost is set
 * (and TF_OK returned, err saying why) when the root's gain is below
 * dbend, the higher of the bracket's ends, or unbounded, if lost is not
 * NULL; otherwise that is an error. */
static int refine(const gain_call *c, double ua, double ub, double sa, double sb, double dbend,
                  double *u, double *dbu, int *lost, char *err)
{
    int rc = brent_root(c, ua, ub, sa, sb, u, err);

    /* The gain alone: the root's slope is 0 to Brent's tolerance, and a
     * certified slope would cost one more solve and its refinement. */
    if (rc == TF_OK)
        rc = c->fn(c->ctx, c->k, exp(*u), dbu, NULL, err);
    if (rc != TF_OK) {
        /* The slope runs to +inf and back from -inf only across a
         * pole on the axis: an undamped mode, whose peak is infinite,
         * left out like a lost refinement where lost is given. */
        if (rc == TF_ENUMERIC) {
            tf_status_set(err, rc,
                          "the gain is unbounded between %.9g and %.9g Hz: a "
                          "pole on the frequency axis (an undamped mode) has no finite "
                          "peak",
                          exp(ua) / (2.0 * M_PI), exp(ub) / (2.0 * M_PI));
            if (lost != NULL) {
                *lost = 1;
                return TF_OK;
            }
        }
        return rc;
    }
    /* The slope's root is the maximum: the gain there is at least that
     * of the bracket's ends, up to rounding.  A grid point higher still
     * would mean an evaluation in trouble. */
    if (*dbu < dbend - 1e-9) {
        rc = tf_status_set(err, TF_ENUMERIC,
                           "peak refinement near %.6g rad/s lost accuracy (%.17g dB below "
                           "the grid's %.17g dB)",
                           exp(*u), *dbu, dbend);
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

/* A search of the candidates at grid points [from, to) reads the grid
 * this far either side (a bracket's ends, an end interval's third point). */
#define RANGE_REACH 3

/* The gain on the grid into db, as far as a search of points [from, to)
 * reads it (RANGE_REACH); slopes only where a maximum may be, since they
 * cost a second solve.  With skip, a frequency whose gain fails
 * numerically is NAN (never a local maximum, never a bracket's end), and
 * counted in skip when it lies in [from, to). */
static int grid_gains(const gain_call *c, const double *w, size_t nw, size_t from, size_t to,
                      double *s, double *db, tf_peaks_skip *skip, char *err)
{
    size_t i, lo = from > RANGE_REACH ? from - RANGE_REACH : 0;
    size_t hi = to + RANGE_REACH < nw ? to + RANGE_REACH : nw;
    int rc;

    for (i = lo; i < hi; i++) {
        s[i] = NAN;
        if ((rc = c->fn(c->ctx, c->k, w[i], &db[i], NULL, err)) == TF_OK)
            continue;
        if (rc != TF_ENUMERIC || skip == NULL)
            return rc;
        db[i] = NAN;
        if (i >= from && i < to)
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

/* Adds the refined maximum (u = ln w, its gain dbu) to pk[*np], or notes
 * in skip a refinement that lost accuracy (near grid frequency wg, gain
 * dbg).  pk stays increasing: a root found twice by neighbouring brackets
 * counts once. */
static int keep_peak(double u, double dbu, int lost, double wg, double dbg, tf_peak *pk, size_t *np,
                     tf_peaks_skip *skip, const char *why)
{
    if (lost) {
        if (skip->dropped++ == 0) {
            skip->drop_omega = wg;
            skip->drop_db = dbg;
            memcpy(skip->why, why, sizeof skip->why);
        }
        return TF_OK;
    }
    if (*np > 0 && fabs(u - log(pk[*np - 1].omega)) <= 8.0 * DBL_EPSILON * fabs(u))
        return TF_OK;
    pk[*np].omega = exp(u);
    pk[*np].mag_db = dbu;
    (*np)++;
    return TF_OK;
}

/* Brackets and refines the maximum near grid point mid ([lo, hi] as
 * candidate() gives), adding it to pk[*np] (keep_peak).  A bracket without
 * a certified slope, or a refinement that lost accuracy, is noted in skip
 * when skip is not NULL. */
static int search_at(const gain_call *c, const double *w, double *s, double *db, size_t lo,
                     size_t mid, size_t hi, tf_peak *pk, size_t *np, tf_peaks_skip *skip, char *err)
{
    size_t a, b;
    double u, dbu;
    int lost = 0, rc = bracket(c, w, s, db, lo, mid, hi, &a, &b, err);

    if (rc == TF_ENUMERIC && skip != NULL) {
        /* No certified slope next to this maximum of the grid's gains: it
         * is not searched, as next to a failed grid gain. */
        skip_point(skip, w[mid]);
        return TF_OK;
    }
    if (rc != TF_OK || a == b)
        return rc;
    if ((rc = refine(c, log(w[a]), log(w[b]), s[a], s[b], fmax(db[a], db[b]), &u, &dbu,
                     skip ? &lost : NULL, err)) != TF_OK)
        return rc;
    return keep_peak(u, dbu, lost, w[mid], db[mid], pk, np, skip, err);
}

/*
 * The grid's slopes say a maximum may hide inside [w[i], w[i+1]]
 * although they have the same sign at both ends: the cubic that matches
 * both ends' gains and slopes (ln|H| against ln w) has a slope that
 * changes sign twice inside, a maximum and a minimum closer together than
 * the grid's spacing (a shoulder's small bump).  The slope where that
 * cubic's slope is extreme, certified, then brackets the maximum with the
 * interval's end on its far side.  f0, f1 are ln|H| and g0, g1 the slopes
 * at the ends.  Nothing is searched when the cubic shows no maximum, or
 * when the certified slope does not confirm it.
 */
static int search_inside(const gain_call *c, const double *w, double *s, double *db, size_t i,
                         double g0, double g1, tf_peak *pk, size_t *np, tf_peaks_skip *skip,
                         char *err)
{
    double u0 = log(w[i]), h = log(w[i + 1]) - u0;
    double f0 = db[i] * (M_LN10 / 20.0), f1 = db[i + 1] * (M_LN10 / 20.0);
    double t, q, um, sm, dbm, u, dbu;
    int lost = 0, rc;

    /* Ends of one sign, the cubic's slope of the other sign inside (an
     * extreme beyond both ends' slopes, so of the right kind). */
    if (!(g0 * g1 > 0.0) || !tf_peaks_cubic_extreme(h, f0, f1, g0, g1, &t, &q) ||
        (g0 < 0.0 ? !(q > 0.0) : !(q < 0.0)))
        return TF_OK;
    um = u0 + t * h;
    rc = c->fn(c->ctx, c->k, exp(um), &dbm, &sm, err);
    if (rc == TF_OK && g0 < 0.0)
        rc = slope_at_point(c, w, s, db, i + 1, err);
    else if (rc == TF_OK)
        rc = slope_at_point(c, w, s, db, i, err);
    if (rc == TF_ENUMERIC && skip != NULL) {
        skip_point(skip, exp(um));
        return TF_OK;
    }
    if (rc != TF_OK)
        return rc;
    if (g0 < 0.0 && sm > TF_PEAK_SLOPE_TOL && s[i + 1] < -TF_PEAK_SLOPE_TOL)
        rc = refine(c, um, u0 + h, sm, s[i + 1], fmax(dbm, db[i + 1]), &u, &dbu,
                    skip ? &lost : NULL, err);
    else if (g0 > 0.0 && s[i] > TF_PEAK_SLOPE_TOL && sm < -TF_PEAK_SLOPE_TOL)
        rc = refine(c, u0, um, s[i], sm, fmax(db[i], dbm), &u, &dbu, skip ? &lost : NULL, err);
    else
        return TF_OK;
    if (rc != TF_OK)
        return rc;
    return keep_peak(u, dbu, lost, exp(um), dbm, pk, np, skip, err);
}

static int cmp_peak(const void *pa, const void *pb)
{
    double a = ((const tf_peak *)pa)->omega, b = ((const tf_peak *)pb)->omega;

    return a < b ? -1 : a > b ? 1 : 0;
}

/* Adds what b left out to a; a's first left-out peak stays the first. */
static void merge_skip(tf_peaks_skip *a, const tf_peaks_skip *b)
{
    if (b->unevaluated > 0) {
        a->uneval_lo = a->unevaluated > 0 ? fmin(a->uneval_lo, b->uneval_lo) : b->uneval_lo;
        a->uneval_hi = a->unevaluated > 0 ? fmax(a->uneval_hi, b->uneval_hi) : b->uneval_hi;
        a->unevaluated += b->unevaluated;
    }
    if (b->dropped > 0) {
        if (a->dropped == 0) {
            a->drop_omega = b->drop_omega;
            a->drop_db = b->drop_db;
            memcpy(a->why, b->why, sizeof a->why);
        }
        a->dropped += b->dropped;
    }
}

/* Sorts pk[0..*np) and keeps one of any two roots within 8 eps, a root
 * found from both sides of an interval. */
static void sort_peaks(tf_peak *pk, size_t *np)
{
    size_t i, kept = 0;

    qsort(pk, *np, sizeof *pk, cmp_peak);
    for (i = 0; i < *np; i++)
        if (kept == 0 || pk[i].omega > pk[kept - 1].omega * (1.0 + 8.0 * DBL_EPSILON))
            pk[kept++] = pk[i];
    *np = kept;
}

/* What a search of grid points [from, to) found: its peaks (increasing, pk
 * NULL when none) and what it left out, the first pass's notes apart from
 * the second's, so that parts merge in the order one search notes them. */
typedef struct {
    tf_peak *pk;
    size_t np;
    tf_peaks_skip skip[2];
} found_part;

/* A range search's arrays over the whole grid (nw points each), of which
 * a search of points [from, to) sets and reads its reach alone: one set
 * serves every range a thread searches. */
typedef struct {
    double *s, *db;
    unsigned char *cover;
} range_scratch;

static void scratch_free(range_scratch *r)
{
    free(r->s);
    free(r->db);
    free(r->cover);
}

static int scratch_alloc(range_scratch *r, size_t nw, char *err)
{
    r->s = malloc((nw ? nw : 1) * sizeof *r->s);
    r->db = malloc((nw ? nw : 1) * sizeof *r->db);
    r->cover = malloc(nw ? nw : 1);
    if (r->s && r->db && r->cover)
        return TF_OK;
    scratch_free(r);
    return tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nw);
}

/*
 * tf_peaks_find_noted, and where gs is not NULL (the grid's slopes,
 * gs[i * stride]: uncertified, from the grid's cheaper solve), a second
 * pass over every interval that no sampled maximum's search covered (one
 * that found, left out or skipped a peak): a candidate where the slope
 * turns from rising to falling, or where its ends' cubic hides a bump
 * (search_inside).  A maximum that the sampled gains do not show (a
 * shoulder on a larger peak's flank) is still caught.
 *
 * The first pass takes the candidates at grid points [from, to), the
 * second the intervals that start there: a search cut at points that are
 * no candidates (column_jobs) has parts that touch only their own
 * intervals, and together find what the whole search finds.  Each
 * interval holds at most one peak, so the part's peaks, in intervals
 * from - 1 to to, are at most to - from + 2.  Notes go to fp->skip only
 * with noted set; sc is the thread's scratch.
 */
static int find_range(const gain_call *c, const double *w, size_t nw, const double *gs,
                      size_t stride, size_t from, size_t to, int noted, range_scratch *sc,
                      found_part *fp, char *err)
{
    double *s = sc->s, *db = sc->db;
    unsigned char *cover = sc->cover;
    tf_peaks_skip *skip = noted ? &fp->skip[0] : NULL;
    tf_peak *pk = NULL;
    size_t i, np = 0, np1;
    int rc = TF_OK;

    memset(fp, 0, sizeof *fp);
    if (nw < 2)
        return tf_status_set(err, TF_EINPUT, "a peak search needs at least 2 frequencies");
    if ((pk = malloc((to - from + 2) * sizeof *pk)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nw);
    if ((rc = grid_gains(c, w, nw, from, to, s, db, skip, err)) != TF_OK)
        goto done;
    for (i = from > 0 ? from - 1 : 0; i <= to && i < nw; i++)
        cover[i] = 0;
    for (i = from; i < to; i++) {
        size_t lo, mid, hi, j, before;

        if (!candidate(db, nw, i, &lo, &mid, &hi))
            continue;
        before = np + (skip ? skip->unevaluated + skip->dropped : 0);
        if ((rc = search_at(c, w, s, db, lo, mid, hi, pk, &np, skip, err)) != TF_OK)
            goto done;
        /* A bracket that found nothing leaves its intervals to the slopes. */
        if (np + (skip ? skip->unevaluated + skip->dropped : 0) == before)
            continue;
        for (j = lo; j < hi; j++)
            cover[j] = 1;
    }
    np1 = np;
    skip = noted ? &fp->skip[1] : NULL;
    for (i = from; gs != NULL && i < to && i + 1 < nw; i++) {
        size_t mid = db[i] >= db[i + 1] ? i : i + 1;
        double g0 = gs[i * stride], g1 = gs[(i + 1) * stride];

        if (cover[i] || isnan(db[i]) || isnan(db[i + 1]) || isnan(g0) || isnan(g1))
            continue;
        if (g0 > 0.0 && g1 < 0.0)
            rc = search_at(c, w, s, db, i, mid, i + 1, pk, &np, skip, err);
        else
            rc = search_inside(c, w, s, db, i, g0, g1, pk, &np, skip, err);
        if (rc != TF_OK)
            goto done;
    }
    /* The second pass's peaks lie in intervals the first left alone. */
    if (np > np1)
        sort_peaks(pk, &np);
    if (np == 0) {
        free(pk);
        pk = NULL;
    }
    fp->pk = pk;
    fp->np = np;
    pk = NULL;
done:
    free(pk);
    return rc;
}

/* The whole grid's search (find_range), its notes in *skip unless NULL. */
static int find_peaks(const gain_call *c, const double *w, size_t nw, const double *gs,
                      size_t stride, tf_peak **out, size_t *npeak, tf_peaks_skip *skip, char *err)
{
    range_scratch sc;
    found_part fp;
    int rc;

    *out = NULL;
    *npeak = 0;
    if (skip != NULL)
        memset(skip, 0, sizeof *skip);
    if ((rc = scratch_alloc(&sc, nw, err)) != TF_OK)
        return rc;
    rc = find_range(c, w, nw, gs, stride, 0, nw, skip != NULL, &sc, &fp, err);
    scratch_free(&sc);
    *out = fp.pk;
    *npeak = fp.np;
    if (skip != NULL) {
        *skip = fp.skip[0];
        merge_skip(skip, &fp.skip[1]);
    }
    return rc;
}

int tf_peaks_find_noted(tf_gain_fn fn, void *ctx, size_t k, const double *w, size_t nw,
                        tf_peak **out, size_t *npeak, tf_peaks_skip *skip, char *err)
{
    gain_call c = {fn, fn, ctx, k};

    return find_peaks(&c, w, nw, NULL, 0, out, npeak, skip, err);
}

int tf_peaks_find_sloped(tf_gain_fn fn, void *ctx, size_t k, const double *w, size_t nw,
                         const double *gs, tf_peak **out, size_t *npeak, char *err)
{
    return tf_peaks_find_sloped_noted(fn, ctx, k, w, nw, gs, out, npeak, NULL, err);
}

int tf_peaks_find_sloped_noted(tf_gain_fn fn, void *ctx, size_t k, const double *w, size_t nw,
                               const double *gs, tf_peak **out, size_t *npeak, tf_peaks_skip *skip,
                               char *err)
{
    gain_call c = {fn, fn, ctx, k};

    return find_peaks(&c, w, nw, gs, 1, out, npeak, skip, err);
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

/* The sparse detail's points around a pole, in half-widths either side of
 * its damped frequency (tf_peaks_grid_detail_sloped), and how narrow a
 * pole gets them: under SPARSE_DETAIL_BELOW of the grid's spacing, the
 * poles the dense detail's quarter-half-width spacing would reach. */
static const double sparse_offsets[] = {0.0, 1.0, 3.0};
#define SPARSE_DETAIL_BELOW 4.0

/* tf_peaks_grid_detail: TF_DETAIL_PER_HW points a half-width over
 * +-TF_DETAIL_HALFWIDTHS around each narrow pole; with sparse, the points
 * sparse_offsets. */
static int grid_detail(const double complex *pole, size_t npole, const double *w, size_t nw,
                       int sparse, double **out, size_t *nout, char *err)
{
    const size_t noff = sizeof sparse_offsets / sizeof sparse_offsets[0];
    const size_t per =
        sparse ? 2 * noff - 1 : 2 * (size_t)TF_DETAIL_PER_HW * (size_t)TF_DETAIL_HALFWIDTHS + 1;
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
        double wd = cimag(pole[i]), delta = -creal(pole[i]) / cimag(pole[i]), u0;

        if (!(wd > 0.0) || !(delta >= DETAIL_MIN_DELTA) || wd < lo || wd > hi)
            continue;
        if (!((sparse ? delta / SPARSE_DETAIL_BELOW : delta / TF_DETAIL_PER_HW) < h))
            continue;
        u0 = log(wd);
        for (j = 0; j < per; j++) {
            double t = sparse ? (j < noff ? sparse_offsets[j] : -sparse_offsets[j - noff + 1])
                              : ((double)j - (double)(per / 2)) / TF_DETAIL_PER_HW;
            double v = exp(u0 + delta * t);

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

int tf_peaks_grid_detail(const double complex *pole, size_t npole, const double *w, size_t nw,
                         double **out, size_t *nout, char *err)
{
    return grid_detail(pole, npole, w, nw, 0, out, nout, err);
}

int tf_peaks_grid_detail_sloped(const double complex *root, size_t nroot, const double *w,
                                size_t nw, double **out, size_t *nout, char *err)
{
    return grid_detail(root, nroot, w, nw, 1, out, nout, err);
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
 * roots root[0..nr) (tf_peaks_grid_detail, or with sparse
 * tf_peaks_grid_detail_sloped): the grid of the dense and the sparse
 * search alike.  *w is new, *nw long. */
static int detail_grid(const double complex *root, size_t nr, double wmin, double wmax, size_t npts,
                       int sparse, double **w, size_t *nw, char *err)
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
        rc = grid_detail(root, nr, core, npts, sparse, w, nw, err);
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
    rc = detail_grid(roots, nr, wmin, wmax, npts, 0, w, nw, err);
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
    tf_gain_fn fn, grid_fn;    /* the gain, and the grid's (may be cheaper, see sparse_grid_gain) */
    tf_gain_fn step;           /* a refinement's slopes (gain_call), fn or cheaper */
    void (*forget)(void *ctx); /* NULL, or tf_peaks_sloped_fns's forget */
    void *ctx;
    void *ctx2; /* NULL, or a second workspace for grid_fn: the fill's jobs shared with a thread */
    const double *w;
    size_t nw, p;
    double *db;
    double *gs; /* with grid_slopes: the grid's slopes, as db (else NULL) */
    int grid_slopes;
    char why[TF_ERRLEN];
} grid_cache;

/* Grids shorter than this are filled on one thread: a thread's start
 * costs about as much as a few dozen sparse solves of a small model. */
#define FILL_SPLIT_MIN 256

/* Rows a job of a grid's fill holds (fill_grid): enough that the job's
 * start (the forgotten workspace, on a model whose fill keeps KLU's
 * refactorisation a fresh factorisation) is a small part of it, few
 * enough that the threads end close together (9 jobs for the 1040-point
 * grid of a 200-mass chain). */
#define FILL_CHUNK 128

/* Rows [from, to) of c's grid by grid_fn with ctx; TF_ENUMERIC at a point
 * leaves NAN there, with the message in why and *nan set. */
static int fill_rows(grid_cache *c, void *ctx, size_t from, size_t to, int *nan, char *why)
{
    size_t i, k;
    int rc;

    for (i = from; i < to; i++)
        for (k = 0; k < c->p; k++) {
            double *v = &c->db[i * c->p + k], *sl = c->gs ? &c->gs[i * c->p + k] : NULL;

            if ((rc = c->grid_fn(ctx, k, c->w[i], v, sl, why)) == TF_OK)
                continue;
            if (rc != TF_ENUMERIC)
                return rc;
            *v = NAN;
            if (sl != NULL)
                *sl = NAN;
            *nan = 1;
        }
    return TF_OK;
}

/* The jobs of a grid's fill, FILL_CHUNK rows each, shared by its threads
 * (two when shared is set). */
typedef struct {
    grid_cache *c;
    size_t njob;
    int shared;
    atomic_size_t next;
    atomic_int stop; /* a job failed: take no more */
} fill_queue;

/* One thread of a fill, on its own workspace: the first job that failed
 * (or njob) with its status and message, and the first that left a NAN
 * (or njob) with that message. */
typedef struct {
    fill_queue *q;
    void *ctx;
    size_t failed, nan_job;
    int rc;
    char err[TF_ERRLEN], why[TF_ERRLEN];
} fill_part;

/*
 * Takes the fill's jobs in turn until none is left; shared between two
 * threads, each job starts on forgotten factors, so that its values are
 * the same whichever thread takes it.
 */
static void *fill_thread(void *arg)
{
    fill_part *f = arg;
    grid_cache *c = f->q->c;
    char why[TF_ERRLEN];
    size_t j;

    f->failed = f->nan_job = f->q->njob;
    f->rc = TF_OK;
    while (!atomic_load(&f->q->stop) && (j = atomic_fetch_add(&f->q->next, 1)) < f->q->njob) {
        size_t from = j * FILL_CHUNK, to = from + FILL_CHUNK < c->nw ? from + FILL_CHUNK : c->nw;
        int nan = 0;

        if (f->q->shared)
            c->forget(f->ctx);
        why[0] = '\0';
        if ((f->rc = fill_rows(c, f->ctx, from, to, &nan, why)) != TF_OK) {
            /* Every job before j was taken before it, and ends. */
            f->failed = j;
            memcpy(f->err, why, TF_ERRLEN);
            atomic_store(&f->q->stop, 1);
            break;
        }
        if (nan && f->nan_job == f->q->njob) {
            f->nan_job = j;
            memcpy(f->why, why, TF_ERRLEN);
        }
    }
    return NULL;
}

/*
 * c's grid_fn on c's grid into c->db and, with grid_slopes, c->gs: in jobs
 * of FILL_CHUNK rows that two threads take as they come free, given a
 * second workspace, a forget function and FILL_SPLIT_MIN rows; a thread
 * that a busy machine slows takes fewer.  Shared so, the fill leaves both
 * workspaces forgotten, so that what follows on either depends on nothing
 * its thread happened to take.  c->why is the message of the first job
 * that left a NAN (cached_gain answers such a point with it).
 */
static int fill_grid(grid_cache *c, char *err)
{
    fill_queue q;
    fill_part part[2];
    pthread_t th;
    int threaded = 0;
    size_t i;

    q.c = c;
    q.njob = (c->nw + FILL_CHUNK - 1) / FILL_CHUNK;
    q.shared = c->ctx2 != NULL && c->forget != NULL && c->nw >= FILL_SPLIT_MIN;
    atomic_init(&q.next, 0);
    atomic_init(&q.stop, 0);
    for (i = 0; i < 2; i++) {
        part[i].q = &q;
        part[i].ctx = i == 0 ? c->ctx : c->ctx2;
        part[i].failed = part[i].nan_job = q.njob;
        part[i].rc = TF_OK;
    }
    if (q.shared)
        threaded = pthread_create(&th, NULL, fill_thread, &part[1]) == 0;
    fill_thread(&part[0]);
    if (threaded)
        pthread_join(th, NULL);
    if (q.shared) {
        c->forget(c->ctx);
        c->forget(c->ctx2);
    }
    i = part[1].failed < part[0].failed ? 1 : 0;
    if (part[i].failed < q.njob) {
        memcpy(err, part[i].err, TF_ERRLEN);
        return part[i].rc;
    }
    i = part[1].nan_job < part[0].nan_job ? 1 : 0;
    c->why[0] = '\0';
    if (part[i].nan_job < q.njob)
        memcpy(c->why, part[i].why, TF_ERRLEN);
    return TF_OK;
}

static int cache_fill(grid_cache *c, char *err)
{
    size_t size = (c->nw ? c->nw : 1) * c->p * sizeof *c->db;

    if ((c->db = malloc(size)) == NULL || (c->grid_slopes && (c->gs = malloc(size)) == NULL))
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", c->nw);
    return fill_grid(c, err);
}

/* A tf_peaks_fill_fn for ctx = a grid_cache: its grid_fn at the
 * frequencies w, a failed point's message kept for cached_gain. */
static int cache_fill_at(void *ctx, const double *w, size_t nw, double *db, double *gs, char *err)
{
    grid_cache *c = ctx, part = *c;
    int rc;

    part.w = w;
    part.nw = nw;
    part.db = db;
    part.gs = gs;
    rc = fill_grid(&part, err);
    if (c->why[0] == '\0')
        memcpy(c->why, part.why, TF_ERRLEN);
    return rc;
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

/* A gain_call's step for ctx = a grid_cache. */
static int cached_step(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    grid_cache *c = ctx;

    return c->step(c->ctx, k, omega, db, slope, err);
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

/* err, for a search of output k that failed with rc, names the output. */
static int output_failed(int rc, const char *const *names, size_t k, char *err)
{
    char inner[TF_ERRLEN];

    memcpy(inner, err, sizeof inner);
    if (names != NULL)
        return tf_status_set(err, rc, "output '%s': %s", names[k], inner);
    return tf_status_set(err, rc, "output %zu: %s", k + 1, inner);
}

/* Grid point i of the gains db[0..nw) starts a first-pass candidate
 * (find_range): a sampled maximum, or an end interval. */
static int is_candidate(const double *db, size_t nw, size_t i)
{
    size_t lo, mid, hi;

    return candidate(db, nw, i, &lo, &mid, &hi);
}

/* A part of a shared search (tf_peaks_find_columns) that either thread
 * may take: column c's candidates at grid points [from, to), and what
 * their search found. */
typedef struct {
    size_t c, from, to;
    found_part found;
    int rc;
    char err[TF_ERRLEN];
} column_job;

/* A job holds about this many refinements: enough that its fresh
 * factorisation (see column_thread) is a small part of it, few enough
 * that the two threads end close together (10 jobs for the 47 peaks of
 * a 200-mass chain's three outputs). */
#define JOB_PEAKS 5

/*
 * Column c's jobs appended to job[*njob]: its grid cut, wherever
 * JOB_PEAKS places where a refinement may start (a first-pass candidate,
 * or a turn of the slope from rising to falling) lie behind, at the next
 * point that is no first-pass candidate, so that no bracket spans a cut
 * and each interval's second pass belongs to one job (find_range).  With
 * job NULL the jobs are only counted.  dbk is a scratch array of nw
 * values.
 */
static void column_jobs(const tf_peaks_column *col, size_t c, size_t nw, double *dbk,
                        column_job *job, size_t *njob)
{
    const size_t st = col->stride;
    size_t i, from = 0, work = 0;

    for (i = 0; i < nw; i++)
        dbk[i] = col->db[i * st];
    for (i = 0; i <= nw; i++) {
        if (i == nw || (work >= JOB_PEAKS && !is_candidate(dbk, nw, i))) {
            if (job != NULL) {
                job[*njob].c = c;
                job[*njob].from = from;
                job[*njob].to = i;
            }
            (*njob)++;
            from = i;
            work = 0;
            if (i == nw)
                break;
        }
        work += is_candidate(dbk, nw, i) || (col->gs != NULL && i + 1 < nw &&
                                             col->gs[i * st] > 0.0 && col->gs[(i + 1) * st] < 0.0);
    }
}

/* The jobs of a shared search and the threads' common state. */
typedef struct {
    tf_peaks_column *col;
    const double *w;
    size_t nw;
    column_job *job;
    size_t njob;
    void (*forget)(void *ws); /* NULL: one thread, in order */
    atomic_size_t next;       /* the next job to take */
} column_queue;

/* One thread of a shared search: its workspace (0 or 1), its scratch. */
typedef struct {
    column_queue *q;
    int t;
    void *ws;
    int rc; /* TF_ENOMEM when it had no scratch (and took no job) */
    char err[TF_ERRLEN];
} column_part;

/*
 * Takes the queue's jobs in turn until none is left.  With a forget
 * function, each job starts on forgotten factors, so that its answers are
 * the same whichever thread takes it: the threads can share the jobs out
 * as they come free, and a thread that a busy machine slows takes fewer.
 * Every job runs, failed or not: a column's answer is its lowest failed
 * job's, whatever the threads' timing.
 */
static void *column_thread(void *arg)
{
    column_part *cp = arg;
    column_queue *q = cp->q;
    range_scratch sc;
    size_t j;

    if ((cp->rc = scratch_alloc(&sc, q->nw, cp->err)) != TF_OK)
        return NULL;
    while ((j = atomic_fetch_add(&q->next, 1)) < q->njob) {
        column_job *jb = &q->job[j];
        const tf_peaks_column *col = &q->col[jb->c];
        gain_call gc = {col->fn, col->step, col->ctx[cp->t], col->k};

        if (q->forget != NULL)
            q->forget(cp->ws);
        jb->rc = find_range(&gc, q->w, q->nw, col->gs, col->stride, jb->from, jb->to, 1, &sc,
                            &jb->found, jb->err);
    }
    scratch_free(&sc);
    return NULL;
}

/* Column c's peaks and notes from its jobs job[0..n), as one search would
 * have them (its first pass's notes over the whole grid, then its
 * second's), or the lowest failed job's status and message. */
static void merge_jobs(tf_peaks_column *col, const column_job *job, size_t n)
{
    size_t total = 0, i, at = 0, pass;

    col->peak = NULL;
    col->npeak = 0;
    memset(&col->skip, 0, sizeof col->skip);
    col->rc = TF_OK;
    col->err[0] = '\0';
    for (i = 0; i < n; i++)
        if (job[i].rc != TF_OK) {
            col->rc = job[i].rc;
            memcpy(col->err, job[i].err, TF_ERRLEN);
            return;
        }
    for (pass = 0; pass < 2; pass++)
        for (i = 0; i < n; i++)
            merge_skip(&col->skip, &job[i].found.skip[pass]);
    for (i = 0; i < n; i++)
        total += job[i].found.np;
    if (total == 0)
        return;
    if ((col->peak = malloc(total * sizeof *col->peak)) == NULL) {
        col->rc = tf_status_set(col->err, TF_ENOMEM, "out of memory for %zu peaks", total);
        return;
    }
    for (i = 0; i < n; i++) {
        if (job[i].found.np > 0)
            memcpy(col->peak + at, job[i].found.pk, job[i].found.np * sizeof *col->peak);
        at += job[i].found.np;
    }
    sort_peaks(col->peak, &total);
    col->npeak = total;
}

int tf_peaks_find_columns(tf_peaks_column *col, size_t ncol, const double *w, size_t nw,
                          void (*forget)(void *ws), void *const ws[2], char *err)
{
    column_queue q;
    column_part part[2];
    double *dbk = NULL;
    size_t c, i, first;
    pthread_t th;
    int shared = forget != NULL && ws[1] != NULL, threaded = 0, rc = TF_OK;

    for (c = 0; c < ncol; c++)
        shared &= col[c].ctx[1] != NULL;
    memset(&q, 0, sizeof q);
    q.col = col;
    q.w = w;
    q.nw = nw;
    q.forget = shared ? forget : NULL;
    atomic_init(&q.next, 0);
    /* The jobs counted, then cut; one a column where one thread searches. */
    if (shared && (dbk = malloc((nw ? nw : 1) * sizeof *dbk)) == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nw);
        goto done;
    }
    for (c = 0; c < ncol; c++)
        if (shared)
            column_jobs(&col[c], c, nw, dbk, NULL, &q.njob);
        else
            q.njob++;
    if ((q.job = calloc(q.njob ? q.njob : 1, sizeof *q.job)) == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nw);
        goto done;
    }
    for (c = 0, i = 0; c < ncol; c++) {
        if (shared) {
            column_jobs(&col[c], c, nw, dbk, q.job, &i);
            continue;
        }
        q.job[i].c = c;
        q.job[i].from = 0;
        q.job[i++].to = nw;
    }
    for (i = 0; i < 2; i++) {
        part[i].q = &q;
        part[i].t = (int)i;
        part[i].ws = ws[i];
        part[i].rc = TF_OK;
    }
    if (shared)
        threaded = pthread_create(&th, NULL, column_thread, &part[1]) == 0;
    column_thread(&part[0]);
    if (threaded)
        pthread_join(th, NULL);
    if (part[0].rc != TF_OK) {
        /* Without main's scratch: every job the other thread took, or none. */
        rc = part[0].rc;
        memcpy(err, part[0].err, TF_ERRLEN);
        goto done;
    }
    for (first = 0; first < q.njob; first = i) {
        for (i = first; i < q.njob && q.job[i].c == q.job[first].c; i++)
            ;
        merge_jobs(&col[q.job[first].c], q.job + first, i - first);
    }
    /* What follows on either workspace depends on no thread's share. */
    if (shared) {
        forget(ws[0]);
        forget(ws[1]);
    }
done:
    for (i = 0; q.job != NULL && i < q.njob; i++)
        free(q.job[i].found.pk);
    free(q.job);
    free(dbk);
    return rc;
}

/* The grid cache's workspace forgotten, for tf_peaks_find_columns. */
static void cache_forget(void *ctx)
{
    grid_cache *c = ctx;

    c->forget(c->ctx);
}

/*
 * Every output's peaks on s's grid by fn, with their nearest poles; the
 * grid's gains by grid_fn, and with grid_slopes its slopes too, which add
 * candidates where the slope changes sign (find_peaks); a refinement's
 * steps by step.  With a second workspace ctx2 (fn, grid_fn and step all
 * take either) and forget, the grid's fill (fill_grid) and then each
 * output's search, cut into jobs of a few peaks (tf_peaks_find_columns),
 * go to whichever of two threads is free; an output's peaks do not depend
 * on which thread searched them.
 */
static int search_outputs(tf_peaks_set *s, tf_gain_fn fn, tf_gain_fn grid_fn, tf_gain_fn step,
                          void (*forget)(void *), int grid_slopes, void *ctx, void *ctx2,
                          const double complex *pole, size_t npole, const char *const *names,
                          char *err)
{
    const size_t p = s->p;
    grid_cache c[2];
    tf_peaks_column *col = NULL;
    void *ws[2];
    size_t k;
    int rc;

    if (forget == NULL)
        ctx2 = NULL; /* the jobs' answers would depend on their thread */
    memset(c, 0, sizeof c);
    c[0].fn = fn;
    c[0].grid_fn = grid_fn;
    c[0].step = step;
    c[0].forget = ctx2 != NULL ? forget : NULL;
    c[0].grid_slopes = grid_slopes;
    c[0].ctx = ctx;
    c[0].ctx2 = ctx2;
    c[0].w = s->w;
    c[0].nw = s->nw;
    c[0].p = p;
    if ((rc = cache_fill(&c[0], err)) != TF_OK)
        goto done;
    /* A sloped grid is deepened where its samples cannot show what lies
     * between them; the set keeps the grid searched. */
    if (grid_slopes) {
        if ((rc = tf_peaks_deepen(cache_fill_at, &c[0], p, 0, &s->w, &s->nw, &c[0].db, &c[0].gs,
                                  err)) != TF_OK)
            goto done;
        c[0].w = s->w;
        c[0].nw = s->nw;
    }
    c[1] = c[0];
    c[1].ctx = ctx2;
    ws[0] = &c[0];
    ws[1] = ctx2 != NULL ? &c[1] : NULL;
    if ((col = calloc(p ? p : 1, sizeof *col)) == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu outputs", p);
        goto done;
    }
    for (k = 0; k < p; k++) {
        col[k].fn = cached_gain;
        col[k].step = cached_step;
        col[k].ctx[0] = ws[0];
        col[k].ctx[1] = ws[1];
        col[k].k = k;
        col[k].db = c[0].db + k;
        col[k].gs = c[0].gs ? c[0].gs + k : NULL;
        col[k].stride = p;
    }
    if ((rc = tf_peaks_find_columns(col, p, s->w, s->nw, ctx2 != NULL ? cache_forget : NULL, ws,
                                    err)) != TF_OK)
        goto done;
    /* The lowest output that failed speaks, as a serial search would. */
    for (k = 0; k < p; k++)
        if (col[k].rc != TF_OK) {
            memcpy(err, col[k].err, TF_ERRLEN);
            rc = output_failed(col[k].rc, names, k, err);
            goto done;
        }
    for (k = 0; k < p && rc == TF_OK; k++) {
        s->peak[k] = col[k].peak;
        s->npeak[k] = col[k].npeak;
        s->skip[k] = col[k].skip;
        col[k].peak = NULL;
        rc = match_poles(s, pole, npole, k, err);
    }
done:
    for (k = 0; col != NULL && k < p; k++)
        free(col[k].peak);
    free(col);
    free(c[0].db);
    free(c[0].gs);
    return rc;
}

void tf_peaks_drop_poles(tf_peaks_set *s, const char *why)
{
    size_t k, i;

    if (why[0] == '\0')
        return;
    memcpy(s->rough, why, TF_ERRLEN);
    for (k = 0; k < s->p; k++)
        for (i = 0; i < s->npeak[k]; i++)
            s->pole[k][i].found = 0;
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
        rc = search_outputs(s, fn, fn, fn, NULL, 0, ctx, NULL, z->pole, z->n, names, err);
    if (rc != TF_OK) {
        tf_peaks_set_free(s);
        return rc;
    }
    tf_peaks_drop_poles(s, z->rough);
    *out = s;
    return TF_OK;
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
    return detail_grid(pole, n, s->wmin, s->wmax, g->points, 1, &s->w, &s->nw, err);
}

int tf_peaks_search_sloped(const tf_peaks_sloped_fns *fn, void *ctx, void *ctx2, size_t p,
                           const double complex *pole, size_t npole, const tf_grid *g,
                           const char *const *names, tf_peaks_set **set, char *err)
{
    tf_peaks_set *s = NULL;
    int rc;

    *set = NULL;
    if ((rc = set_alloc(p, g, &s, err)) != TF_OK)
        return rc;
    s->sparse = 1;
    if ((rc = pole_grid(s, pole, npole, g, err)) == TF_OK)
        rc = search_outputs(s, fn->gain, fn->grid, fn->step, fn->forget, 1, ctx, ctx2, pole, npole,
                            names, err);
    if (rc != TF_OK)
        tf_peaks_set_free(s);
    else
        *set = s;
    return rc;
}

int tf_peaks_search_sparse(const tf_model *m, const size_t *out, size_t p, const tf_ss *ss,
                           tf_quantity q, const tf_grid *g, const char *const *names,
                           tf_peaks_set **set, char *err)
{
    static const tf_peaks_sloped_fns fns = {tf_peaks_sparse_gain, sparse_grid_gain,
                                            sparse_step_gain, sparse_forget};
    tf_peaks_sparse *gain = NULL, *gain2 = NULL;
    double complex *pole = malloc((ss->n ? ss->n : 1) * sizeof *pole);
    char why[TF_ERRLEN];
    int rc, modal;

    *set = NULL;
    if (pole == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu poles", ss->n);
    if ((rc = tf_zpk_poles_modal(m, ss, pole, &modal, why, err)) == TF_OK &&
        (rc = tf_peaks_sparse_alloc(m, out, p, q, &gain, err)) == TF_OK &&
        (rc = tf_peaks_sparse_alloc(m, out, p, q, &gain2, err)) == TF_OK &&
        (rc = tf_peaks_search_sloped(&fns, gain, gain2, p, pole, ss->n, g, names, set, err)) ==
            TF_OK)
        tf_peaks_drop_poles(*set, why);
    free(pole);
    tf_peaks_sparse_free(gain);
    tf_peaks_sparse_free(gain2);
    return rc;
}
