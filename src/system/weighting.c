/* weighting.c: ISO 2631-1 / ISO 8041-1 frequency weightings as state spaces and in factored form.
 */
#include <complex.h>

#include "tfgen/status.h"
#include "tfgen/weighting.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define Q_BUTTERWORTH 0.70710678118654752440 /* 1/sqrt(2) */
#define TWO_PI        6.28318530717958647693

/* ISO 8041-1:2017 Table 3 (weighting.h cites the sources). */
static const tf_weighting_params params[TF_WEIGHTING_COUNT] = {
    {"none", 0, INFINITY, INFINITY, INFINITY, 1, INFINITY, 1, INFINITY, 1, 1},
    {"Wb", 0.4, 100, 16, 16, 0.55, 2.5, 0.9, 4, 0.95, 1.024},
    {"Wc", 0.4, 100, 8, 8, 0.63, INFINITY, 1, INFINITY, 1, 1},
    {"Wd", 0.4, 100, 2, 2, 0.63, INFINITY, 1, INFINITY, 1, 1},
    {"We", 0.4, 100, 1, 1, 0.63, INFINITY, 1, INFINITY, 1, 1},
    {"Wf", 0.08, 0.63, INFINITY, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80, 1},
    {"Wj", 0.4, 100, INFINITY, INFINITY, 1, 3.75, 0.91, 5.32, 0.91, 1},
    {"Wk", 0.4, 100, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91, 1},
};

const tf_weighting_params *tf_weighting_get(tf_weighting w)
{
    return (unsigned)w < TF_WEIGHTING_COUNT ? &params[w] : NULL;
}

const char *tf_weighting_name(tf_weighting w)
{
    return (unsigned)w < TF_WEIGHTING_COUNT ? params[w].name : "?";
}

int tf_weighting_parse(const char *name, tf_weighting *w, char *err)
{
    unsigned i;

    for (i = 0; i < TF_WEIGHTING_COUNT; i++)
        if (strcasecmp(name, params[i].name) == 0) {
            *w = (tf_weighting)i;
            return TF_OK;
        }
    return tf_status_set(err, TF_EINPUT,
                         "unknown weighting '%s' (expected Wb, Wc, Wd, We, Wf, Wj, Wk or none)",
                         name);
}

/* d ln P / d ln s of P = 1 + x / q + x^2, x = s / w0 (or w0 / s with inv:
 * then the sign turns), the factor every section is made of. */
static double complex quad_dlog(double complex x, double q, int inv)
{
    double complex v = (x / q + 2.0 * x * x) / (1.0 + x / q + x * x);

    return inv ? -v : v;
}

double complex tf_weighting_dlog(tf_weighting w, double f_hz)
{
    const tf_weighting_params *q = tf_weighting_get(w);
    double complex s = CMPLX(0.0, TWO_PI * f_hz), d;

    if (q == NULL || w == TF_WEIGHT_NONE)
        return 0.0;
    /* The same factors as tf_weighting_eval, each d ln / d ln s. */
    d = -quad_dlog(TWO_PI * q->f1 / s, Q_BUTTERWORTH, 1) -
        quad_dlog(s / (TWO_PI * q->f2), Q_BUTTERWORTH, 0);
    if (isfinite(q->f3)) {
        double complex x = s / (TWO_PI * q->f3);

        d += x / (1.0 + x);
    }
    if (isfinite(q->f4))
        d -= quad_dlog(s / (TWO_PI * q->f4), q->q4, 0);
    if (isfinite(q->f5) && isfinite(q->f6))
        d += quad_dlog(s / (TWO_PI * q->f5), q->q5, 0) - quad_dlog(s / (TWO_PI * q->f6), q->q6, 0);
    return d;
}

double complex tf_weighting_eval(tf_weighting w, double f_hz)
{
    const tf_weighting_params *q = tf_weighting_get(w);
    double complex s = CMPLX(0.0, TWO_PI * f_hz), h = 1.0;
    double w1, w2, w3, w4, w5, w6;

    if (q == NULL || w == TF_WEIGHT_NONE)
        return 1.0;
    w1 = TWO_PI * q->f1;
    w2 = TWO_PI * q->f2;
    /* Formulae (1), (2): the band limiting, written in 1/s and s so that
     * neither factor overflows at extreme frequencies. */
    h = 1.0 / (1.0 + w1 / (Q_BUTTERWORTH * s) + (w1 / s) * (w1 / s));
    h *= 1.0 / (1.0 + s / (Q_BUTTERWORTH * w2) + (s / w2) * (s / w2));
    /* Formula (3): the a-v transition with the gain K. */
    h *= q->k;
    if (isfinite(q->f3)) {
        w3 = TWO_PI * q->f3;
        h *= 1.0 + s / w3;
    }
    if (isfinite(q->f4)) {
        w4 = TWO_PI * q->f4;
        h /= 1.0 + s / (q->q4 * w4) + (s / w4) * (s / w4);
    }
    /* Formula (4): the upward step. */
    if (isfinite(q->f5) && isfinite(q->f6)) {
        w5 = TWO_PI * q->f5;
        w6 = TWO_PI * q->f6;
        h *= (w5 / w6) * (w5 / w6) * (1.0 + s / (q->q5 * w5) + (s / w5) * (s / w5)) /
             (1.0 + s / (q->q6 * w6) + (s / w6) * (s / w6));
    }
    return h;
}

/* 20 log10 |1 - r^2 + j r/q|, the gain of a quadratic factor at r = w/w0
 * (or w0/w), without forming r^2 where it would overflow: above r = 1 it
 * is 40 log10 r plus the gain of 1/r^2 - 1 + j/(r q). */
static double quad_db(double r, double q)
{
    if (r <= 1.0)
        return 20.0 * log10(hypot((1.0 - r) * (1.0 + r), r / q));
    return 40.0 * log10(r) + 20.0 * log10(hypot((1.0 / r - 1.0) * (1.0 / r + 1.0), 1.0 / (r * q)));
}

double tf_weighting_db(tf_weighting w, double f_hz)
{
    const tf_weighting_params *q = tf_weighting_get(w);
    double m = cabs(tf_weighting_eval(w, f_hz)), om = TWO_PI * f_hz, db;

    if (q == NULL || w == TF_WEIGHT_NONE)
        return 0.0;
    if (isnormal(m))
        return 20.0 * log10(m);
    /* The factors of tf_weighting_eval, each in dB. */
    db = -quad_db(TWO_PI * q->f1 / om, Q_BUTTERWORTH) -
         quad_db(om / (TWO_PI * q->f2), Q_BUTTERWORTH);
    db += 20.0 * log10(q->k);
    if (isfinite(q->f3)) {
        double r = om / (TWO_PI * q->f3);

        db += r <= 1.0 ? 10.0 * log10(1.0 + r * r)
                       : 20.0 * log10(r) + 10.0 * log10(1.0 + 1.0 / (r * r));
    }
    if (isfinite(q->f4))
        db -= quad_db(om / (TWO_PI * q->f4), q->q4);
    if (isfinite(q->f5) && isfinite(q->f6))
        db += 40.0 * log10(q->f5 / q->f6) + quad_db(om / (TWO_PI * q->f5), q->q5) -
              quad_db(om / (TWO_PI * q->f6), q->q6);
    return db;
}

/* The phase of the quadratic w0^2 - w^2 + j w w0/Q, in degrees: it rises
 * from 0 to 180 continuously as w goes from 0 to infinity. */
static double quad_phase_deg(double w, double w0, double q)
{
    return atan2(w * w0 / q, w0 * w0 - w * w) * (180.0 / M_PI);
}

double tf_weighting_phase_deg(tf_weighting w, double f_hz)
{
    const tf_weighting_params *q = tf_weighting_get(w);
    double om = TWO_PI * f_hz, ph;

    if (q == NULL || w == TF_WEIGHT_NONE)
        return 0.0;
    /* Each factor's own continuous phase: s^2 / quad is 180 minus the
     * quadratic's, 1 / quad minus it, 1 + s/w3 is atan(w/w3); K > 0 adds
     * nothing.  Their sum never wraps, where carg of the product would at
     * +-180 degrees (the band limit's high pass starts at +180). */
    ph = 180.0 - quad_phase_deg(om, TWO_PI * q->f1, Q_BUTTERWORTH);
    ph -= quad_phase_deg(om, TWO_PI * q->f2, Q_BUTTERWORTH);
    if (isfinite(q->f3))
        ph += atan(om / (TWO_PI * q->f3)) * (180.0 / M_PI);
    if (isfinite(q->f4))
        ph -= quad_phase_deg(om, TWO_PI * q->f4, q->q4);
    if (isfinite(q->f5) && isfinite(q->f6))
        ph += quad_phase_deg(om, TWO_PI * q->f5, q->q5) - quad_phase_deg(om, TWO_PI * q->f6, q->q6);
    return ph;
}

/* One second-order section (b2 s^2 + b1 s + b0) / (s^2 + (w/Q) s + w^2). */
typedef struct {
    double b2, b1, b0, w, q;
} section;

/* The sections of w in cascade order; returns their count (at most 4). The
 * gain K is put into the a-v transition's numerator, or returned in *gain
 * when that factor is absent. */
static size_t sections(tf_weighting w, section *sec, double *gain)
{
    const tf_weighting_params *q = &params[w];
    size_t n = 0;
    double w1, w2, w3, w4, w5, w6;

    *gain = 1.0;
    if (w == TF_WEIGHT_NONE)
        return 0;
    w1 = TWO_PI * q->f1;
    w2 = TWO_PI * q->f2;
    sec[n++] = (section){1.0, 0.0, 0.0, w1, Q_BUTTERWORTH};
    sec[n++] = (section){0.0, 0.0, w2 * w2, w2, Q_BUTTERWORTH};
    if (isfinite(q->f4)) {
        /* K (1 + s/w3) w4^2 / (s^2 + s w4/Q4 + w4^2). */
        w4 = TWO_PI * q->f4;
        w3 = TWO_PI * q->f3; /* infinite for Wf: no zero */
        sec[n++] =
            (section){0.0, isfinite(w3) ? q->k * w4 * w4 / w3 : 0.0, q->k * w4 * w4, w4, q->q4};
    } else {
        *gain = q->k;
    }
    if (isfinite(q->f5) && isfinite(q->f6)) {
        /* (w5/w6)^2 (1 + s/(Q5 w5) + s^2/w5^2) / (...) = (s^2 + s w5/Q5 + w5^2) / (s^2 + ...). */
        w5 = TWO_PI * q->f5;
        w6 = TWO_PI * q->f6;
        sec[n++] = (section){1.0, w5 / q->q5, w5 * w5, w6, q->q6};
    }
    return n;
}

size_t tf_weighting_order(tf_weighting w)
{
    section sec[4];
    double gain;

    if ((unsigned)w >= TF_WEIGHTING_COUNT)
        return 0;
    return 2 * sections(w, sec, &gain);
}

/*
 * Appends the SISO system f in series to outputs of g: for each selected
 * output k (y_k = c_k x + d_k u) new states z' = A_f z + b_f y_k and a new
 * output c_f z + d_f y_k.  With keep the outputs of g come first.
 */
static int append(const tf_lti *g, const tf_lti *f, const unsigned char *which, int keep,
                  tf_lti **out, char *err)
{
    tf_lti *r = NULL;
    size_t nw = 0, k, i, j, col, o, row, n, p, nf = f->n;
    int rc;

    *out = NULL;
    for (k = 0; k < g->p; k++)
        if (which == NULL || which[k])
            nw++;
    n = g->n + nw * nf;
    p = (keep ? g->p : 0) + nw;
    if (p == 0)
        return tf_status_set(err, TF_EINPUT, "no output selected for the weighting");
    rc = tf_lti_alloc(n, p, &r, err);
    if (rc != TF_OK)
        return rc;
    for (j = 0; j < g->n; j++) {
        for (i = 0; i < g->n; i++)
            r->a[i + j * n] = g->a[i + j * g->n];
        r->b[j] = g->b[j];
    }
    row = 0;
    if (keep)
        for (k = 0; k < g->p; k++, row++) {
            for (col = 0; col < g->n; col++)
                r->c[row + col * p] = g->c[k + col * g->p];
            r->d[row] = g->d[k];
        }
    o = g->n;
    for (k = 0; k < g->p; k++) {
        if (!(which == NULL || which[k]))
            continue;
        for (i = 0; i < nf; i++) {
            for (col = 0; col < g->n; col++)
                r->a[(o + i) + col * n] = f->b[i] * g->c[k + col * g->p];
            for (j = 0; j < nf; j++)
                r->a[(o + i) + (o + j) * n] = f->a[i + j * nf];
            r->b[o + i] = f->b[i] * g->d[k];
        }
        for (col = 0; col < g->n; col++)
            r->c[row + col * p] = f->d[0] * g->c[k + col * g->p];
        for (j = 0; j < nf; j++)
            r->c[row + (o + j) * p] = f->c[j];
        r->d[row] = f->d[0] * g->d[k];
        o += nf;
        row++;
    }
    *out = r;
    return TF_OK;
}

int tf_weighting_ss(tf_weighting w, tf_lti **out, char *err)
{
    section sec[4];
    double gain;
    size_t ns, i;
    tf_lti *g = NULL, *s = NULL, *next = NULL;
    int rc;

    *out = NULL;
    if ((unsigned)w >= TF_WEIGHTING_COUNT)
        return tf_status_set(err, TF_EINPUT, "unknown weighting %d", (int)w);
    ns = sections(w, sec, &gain);
    /* Start from the pure gain and append the sections one by one. */
    rc = tf_lti_alloc(0, 1, &g, err);
    if (rc != TF_OK)
        return rc;
    g->d[0] = gain;
    for (i = 0; i < ns; i++) {
        const section *q = &sec[i];
        double om = q->w;

        rc = tf_lti_alloc(2, 1, &s, err);
        if (rc != TF_OK)
            goto done;
        /* z1' = w z2, z2' = -w z1 - (w/Q) z2 + w u: z1 = w^2/den u, z2 = w s/den u. */
        s->a[0 + 1 * 2] = om;
        s->a[1 + 0 * 2] = -om;
        s->a[1 + 1 * 2] = -om / q->q;
        s->b[1] = om;
        s->d[0] = q->b2;
        s->c[0] = (q->b0 - q->b2 * om * om) / (om * om);
        s->c[1] = (q->b1 - q->b2 * om / q->q) / om;
        rc = append(g, s, NULL, 0, &next, err);
        if (rc != TF_OK)
            goto done;
        tf_lti_free(g);
        tf_lti_free(s);
        s = NULL;
        g = next;
        next = NULL;
    }
    *out = g;
    g = NULL;
done:
    tf_lti_free(g);
    tf_lti_free(s);
    return rc;
}

int tf_weighting_series(const tf_lti *sys, tf_weighting w, const unsigned char *which, tf_lti **out,
                        char *err)
{
    tf_lti *f = NULL;
    int rc = tf_weighting_ss(w, &f, err);

    *out = NULL;
    if (rc != TF_OK)
        return rc;
    rc = append(sys, f, which, 1, out, err);
    tf_lti_free(f);
    return rc;
}
