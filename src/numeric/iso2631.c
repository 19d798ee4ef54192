/* iso2631.c: r.m.s., peak, running r.m.s. (MTVV), VDV and daily exposure of sampled signals. */
#include "tfgen/iso2631.h"
#include "tfgen/status.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The squares and fourth powers of the accelerations, their integrals and
 * the window mean squares are kept in long double: its exponent range
 * (1e-4951 to 1e4932 on x86-64) holds a^4 for every double a, where a
 * double's underflowed a VDV of 1e-100 m/s^2 samples to 0 and overflowed
 * one of 1e100 to infinity (a^2 from 1e155). tf_iso2631_eval refuses what
 * still leaves the range of a double when printed. */
typedef long double wide;

/* A compensated (Neumaier) running sum: an hour at 1 kHz is 3.6e6 terms,
 * whose plain sum could lose 4e-10 relative in the worst case. */
typedef struct {
    wide s, c;
} ksum;

static void kadd(ksum *k, wide v)
{
    wide t = k->s + v;

    if (fabsl(k->s) >= fabsl(v))
        k->c += (k->s - t) + v;
    else
        k->c += (v - t) + k->s;
    k->s = t;
}

static wide kval(const ksum *k)
{
    return k->s + k->c;
}

struct tf_iso2631 {
    size_t nsig;
    size_t count; /* samples added */
    double t_first, t_last;
    double *last;  /* nsig: previous values */
    ksum *s2, *s4; /* nsig: integrals of a^2 and a^4 so far */
    double *peak;  /* nsig */
    wide *best;    /* nsig: largest window mean square so far (-1: none) */
    /* The ring of the samples within tau of the newest: times, and per
     * signal a^2 and the integral of a^2 up to that sample. */
    size_t cap, head, len; /* cap a power of 2, so that & (cap - 1) wraps */
    double *rt;            /* cap */
    wide *rq, *rs;         /* cap x nsig */
};

int tf_iso2631_alloc(size_t nsig, tf_iso2631 **out, char *err)
{
    tf_iso2631 *w;
    size_t j;

    *out = NULL;
    if (nsig == 0)
        return tf_status_set(err, TF_EINPUT, "no signal to evaluate");
    w = calloc(1, sizeof *w);
    if (w == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    w->nsig = nsig;
    w->cap = 64;
    w->last = calloc(nsig, sizeof *w->last);
    w->s2 = calloc(nsig, sizeof *w->s2);
    w->s4 = calloc(nsig, sizeof *w->s4);
    w->peak = calloc(nsig, sizeof *w->peak);
    w->best = calloc(nsig, sizeof *w->best);
    w->rt = calloc(w->cap, sizeof *w->rt);
    w->rq = calloc(w->cap * nsig, sizeof *w->rq);
    w->rs = calloc(w->cap * nsig, sizeof *w->rs);
    if (!w->last || !w->s2 || !w->s4 || !w->peak || !w->best || !w->rt || !w->rq || !w->rs) {
        tf_iso2631_free(w);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    for (j = 0; j < nsig; j++)
        w->best[j] = -1.0;
    *out = w;
    return TF_OK;
}

void tf_iso2631_free(tf_iso2631 *w)
{
    if (w == NULL)
        return;
    free(w->last);
    free(w->s2);
    free(w->s4);
    free(w->peak);
    free(w->best);
    free(w->rt);
    free(w->rq);
    free(w->rs);
    free(w);
}

/* Doubles the ring, keeping its order (oldest first at index 0). */
static int grow(tf_iso2631 *w, char *err)
{
    size_t nc = 2 * w->cap, ns = w->nsig, i, j;
    double *rt = malloc(nc * sizeof *rt);
    wide *rq = malloc(nc * ns * sizeof *rq), *rs = malloc(nc * ns * sizeof *rs);

    if (!rt || !rq || !rs) {
        free(rt);
        free(rq);
        free(rs);
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-sample window", nc);
    }
    for (i = 0; i < w->len; i++) {
        size_t src = (w->head + i) & (w->cap - 1);

        rt[i] = w->rt[src];
        for (j = 0; j < ns; j++) {
            rq[i * ns + j] = w->rq[src * ns + j];
            rs[i * ns + j] = w->rs[src * ns + j];
        }
    }
    free(w->rt);
    free(w->rq);
    free(w->rs);
    w->rt = rt;
    w->rq = rq;
    w->rs = rs;
    w->cap = nc;
    w->head = 0;
    return TF_OK;
}

/* Appends the newest sample to the ring and drops the samples no window
 * needs: the oldest kept sample is the last one at or before t - tau. */
static int ring_push(tf_iso2631 *w, double t, const double *a, char *err)
{
    size_t ns = w->nsig, slot, j;
    int rc;

    if (w->len == w->cap) {
        rc = grow(w, err);
        if (rc != TF_OK)
            return rc;
    }
    slot = (w->head + w->len) & (w->cap - 1);
    w->rt[slot] = t;
    for (j = 0; j < ns; j++) {
        w->rq[slot * ns + j] = (wide)a[j] * a[j];
        w->rs[slot * ns + j] = kval(&w->s2[j]);
    }
    w->len++;
    while (w->len >= 2 && w->rt[(w->head + 1) & (w->cap - 1)] <= t - TF_ISO_TAU_S) {
        w->head = (w->head + 1) & (w->cap - 1);
        w->len--;
    }
    return TF_OK;
}

/* The window mean squares ending at the newest sample, when the record
 * already spans tau. */
static void window(tf_iso2631 *w, double t)
{
    size_t ns = w->nsig, i0, i1, in, j;
    double ts = t - TF_ISO_TAU_S, d, h;

    if (!(ts >= w->t_first) || w->len < 2)
        return;
    i0 = w->head;
    i1 = (w->head + 1) & (w->cap - 1);
    in = (w->head + w->len - 1) & (w->cap - 1);
    d = ts - w->rt[i0];
    h = w->rt[i1] - w->rt[i0];
    for (j = 0; j < ns; j++) {
        wide q0 = w->rq[i0 * ns + j], q1 = w->rq[i1 * ns + j];
        /* The integral from t_0 to ts of a^2 interpolated linearly. */
        wide part = d * (q0 + 0.5L * (q1 - q0) * d / h);
        wide ms = (w->rs[in * ns + j] - (w->rs[i0 * ns + j] + part)) / TF_ISO_TAU_S;

        if (ms > w->best[j])
            w->best[j] = ms;
    }
}

/* The integral from ta to x of a^2 taken linear from qa at ta to qb at tb. */
static wide partial(double x, double ta, wide qa, double tb, wide qb)
{
    double d = x - ta;

    return d * (qa + 0.5L * (qb - qa) * d / (tb - ta));
}

/*
 * The window mean squares ending between the newest ring sample (t0, q0)
 * and the next sample (t1, q1), before it is pushed.  With a^2 linear
 * between samples the mean square over [t - tau, t] is piecewise
 * quadratic in t: its derivative (a^2(t) - a^2(t - tau)) / tau is linear
 * while t stays in (t0, t1) and t - tau in one ring interval, so on each
 * such piece the maximum is at an end or where a^2(t) = a^2(t - tau).
 * Both are checked, so that MTVV is the running r.m.s.'s maximum over every
 * t, not only over the samples (2% higher on a record sampled at 0.3 s).
 */
static void window_between(tf_iso2631 *w, double t1, const double *a)
{
    size_t ns = w->nsig, in, k, j;
    double t0, lo0 = w->t_first + TF_ISO_TAU_S;

    if (w->len < 2)
        return;
    in = (w->head + w->len - 1) & (w->cap - 1);
    t0 = w->rt[in];
    if (!(t1 > lo0))
        return;
    for (k = 0; k + 1 < w->len; k++) {
        size_t ia = (w->head + k) & (w->cap - 1), ib = (w->head + k + 1) & (w->cap - 1);
        /* The ends t of this piece: t0 < t < t1 and ra <= t - tau <= rb. */
        double ra = w->rt[ia], rb = w->rt[ib];
        double lo = fmax(fmax(t0, ra + TF_ISO_TAU_S), lo0), hi = fmin(t1, rb + TF_ISO_TAU_S);

        if (!(ra + TF_ISO_TAU_S < t1))
            break; /* this and every later start is past the step: O(1) a sample */
        if (!(lo < hi))
            continue;
        for (j = 0; j < ns; j++) {
            wide qe0 = w->rq[in * ns + j], qe1 = (wide)a[j] * a[j];
            wide qa = w->rq[ia * ns + j], qb = w->rq[ib * ns + j];
            wide se = w->rs[in * ns + j], sa = w->rs[ia * ns + j];
            wide g0, g1;
            double x[3];
            int m = 2, i;

            x[0] = lo;
            x[1] = hi;
            g0 = qe0 + (qe1 - qe0) * (lo - t0) / (t1 - t0) -
                 (qa + (qb - qa) * (lo - TF_ISO_TAU_S - ra) / (rb - ra));
            g1 = qe0 + (qe1 - qe0) * (hi - t0) / (t1 - t0) -
                 (qa + (qb - qa) * (hi - TF_ISO_TAU_S - ra) / (rb - ra));
            if (g0 > 0.0L && g1 < 0.0L)
                x[m++] = lo + (hi - lo) * (double)(g0 / (g0 - g1));
            for (i = 0; i < m; i++) {
                wide ms = (se + partial(x[i], t0, qe0, t1, qe1) -
                           (sa + partial(x[i] - TF_ISO_TAU_S, ra, qa, rb, qb))) /
                          TF_ISO_TAU_S;

                if (ms > w->best[j])
                    w->best[j] = ms;
            }
        }
    }
}

int tf_iso2631_add(tf_iso2631 *w, const double *t, const double *a, size_t n, char *err)
{
    size_t ns = w->nsig, i, j;
    int rc;

    for (i = 0; i < n; i++) {
        const double *ai = a + i * ns;

        if (!isfinite(t[i]))
            return tf_status_set(err, TF_EINPUT, "time %g s is not finite", t[i]);
        for (j = 0; j < ns; j++)
            if (!isfinite(ai[j]))
                return tf_status_set(err, TF_EINPUT, "signal %zu is not finite at t = %g s", j + 1,
                                     t[i]);
        if (w->count == 0) {
            w->t_first = t[i];
        } else {
            double h = t[i] - w->t_last;

            if (!(h > 0.0))
                return tf_status_set(err, TF_EINPUT,
                                     "time %.17g s is not after the previous %.17g s", t[i],
                                     w->t_last);
            for (j = 0; j < ns; j++) {
                wide a0 = w->last[j], a1 = ai[j], q0 = a0 * a0, q1 = a1 * a1;

                kadd(&w->s2[j], 0.5L * h * (q0 + q1));
                kadd(&w->s4[j], 0.5L * h * (q0 * q0 + q1 * q1));
            }
        }
        for (j = 0; j < ns; j++) {
            w->last[j] = ai[j];
            if (fabs(ai[j]) > w->peak[j])
                w->peak[j] = fabs(ai[j]);
        }
        if (w->count > 0)
            window_between(w, t[i], ai);
        w->t_last = t[i];
        w->count++;
        rc = ring_push(w, t[i], ai, err);
        if (rc != TF_OK)
            return rc;
        window(w, t[i]);
    }
    return TF_OK;
}

/* TF_OK when v is 0 (with a zero signal, peak 0), or a normal positive
 * double; NaN (no window) passes too. */
static int in_range(double v, double peak)
{
    return isnan(v) || (v == 0.0 && peak == 0.0) || (isfinite(v) && v >= DBL_MIN);
}

static int check_exposure(double exposure_h, double axis_k, char *err)
{
    if (!(isfinite(exposure_h) && exposure_h > 0.0))
        return tf_status_set(err, TF_EINPUT, "exposure %g h is not a time > 0", exposure_h);
    if (!(isfinite(axis_k) && axis_k > 0.0))
        return tf_status_set(err, TF_EINPUT, "axis factor %g is not > 0", axis_k);
    return TF_OK;
}

static void clear_row(tf_iso2631_row *row)
{
    row->duration_s = row->rms = row->rms_w = row->peak_w = row->crest = row->mtvv = row->vdv =
        row->a8 = row->vdv8 = row->a8_action = row->a8_limit = row->vdv_action = row->vdv_limit =
            NAN;
    row->crest_high = row->mtvv_high = row->vdv_high = 0;
}

int tf_iso2631_eval(const tf_iso2631 *w, size_t raw, size_t weighted, double exposure_h,
                    double axis_k, tf_iso2631_row *row, char *err)
{
    double T, texp;
    int rc;

    clear_row(row);
    rc = check_exposure(exposure_h, axis_k, err);
    if (rc != TF_OK)
        return rc;
    if (weighted >= w->nsig || (raw != (size_t)-1 && raw >= w->nsig))
        return tf_status_set(err, TF_EINPUT, "no signal %zu (of %zu)",
                             weighted >= w->nsig ? weighted + 1 : raw + 1, w->nsig);
    if (w->count < 2)
        return tf_status_set(err, TF_EINPUT, "%zu sample%s: at least two are needed", w->count,
                             w->count == 1 ? "" : "s");
    T = w->t_last - w->t_first;
    texp = 3600.0 * exposure_h;
    row->duration_s = T;
    if (raw != (size_t)-1)
        row->rms = (double)sqrtl(kval(&w->s2[raw]) / T);
    row->rms_w = (double)sqrtl(kval(&w->s2[weighted]) / T);
    row->peak_w = w->peak[weighted];
    row->crest = row->rms_w > 0.0 ? row->peak_w / row->rms_w : NAN;
    row->mtvv = w->best[weighted] >= 0.0L ? (double)sqrtl(w->best[weighted]) : NAN;
    row->vdv = (double)powl(kval(&w->s4[weighted]), 0.25L);
    row->a8 = axis_k * row->rms_w * sqrt(exposure_h / 8.0);
    row->vdv8 = axis_k * row->vdv * pow(texp / T, 0.25);
    row->a8_action = row->a8 / TF_EU_A8_ACTION;
    row->a8_limit = row->a8 / TF_EU_A8_LIMIT;
    row->vdv_action = row->vdv8 / TF_EU_VDV_ACTION;
    row->vdv_limit = row->vdv8 / TF_EU_VDV_LIMIT;
    row->crest_high = row->crest > TF_ISO_CREST_LIMIT;
    row->mtvv_high = row->rms_w > 0.0 && row->mtvv / row->rms_w > TF_ISO_MTVV_RATIO;
    row->vdv_high = row->rms_w > 0.0 && row->vdv / (row->rms_w * pow(T, 0.25)) > TF_ISO_VDV_RATIO;
    {
        const double v[6] = {row->rms_w, row->mtvv, row->vdv, row->a8, row->vdv8, row->crest};
        size_t i;

        for (i = 0; i < 6; i++)
            if (!in_range(v[i], row->peak_w)) {
                double peak = row->peak_w;

                clear_row(row);
                return tf_status_set(err, TF_ENUMERIC,
                                     "the evaluation of a signal of peak %g leaves the range of "
                                     "a double (r.m.s., MTVV, VDV or their daily values beyond "
                                     "1e-308 to 1e308)",
                                     peak);
            }
        if (raw != (size_t)-1 && !in_range(row->rms, w->peak[raw])) {
            clear_row(row);
            return tf_status_set(err, TF_ENUMERIC,
                                 "the r.m.s. %g of the unweighted signal leaves the range of a "
                                 "double",
                                 row->rms);
        }
    }
    return TF_OK;
}

int tf_iso2631_from_rms(double rms, double rms_w, double exposure_h, double axis_k,
                        tf_iso2631_row *row, char *err)
{
    int rc;

    clear_row(row);
    rc = check_exposure(exposure_h, axis_k, err);
    if (rc != TF_OK)
        return rc;
    if (!(isfinite(rms_w) && rms_w >= 0.0))
        return tf_status_set(err, TF_EINPUT, "weighted r.m.s. %g is not a value >= 0", rms_w);
    row->rms = rms;
    row->rms_w = rms_w;
    row->a8 = axis_k * rms_w * sqrt(exposure_h / 8.0);
    row->a8_action = row->a8 / TF_EU_A8_ACTION;
    row->a8_limit = row->a8 / TF_EU_A8_LIMIT;
    return TF_OK;
}
