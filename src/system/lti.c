/* lti.c: general single-input state spaces: construction, frequency response, poles. */
#include <complex.h>

#include "tfgen/lti.h"
#include "tfgen/status.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct tf_lti_freq {
    tf_lti *s;                /* private copy */
    lapack_complex_double *t; /* n x n: sI - A, factored in place */
    lapack_complex_double *x; /* n: b, then (sI - A)^-1 b */
    lapack_int *ipiv;
};

int tf_lti_alloc(size_t n, size_t p, tf_lti **out, char *err)
{
    tf_lti *s;

    *out = NULL;
    if (p == 0)
        return tf_status_set(err, TF_EINPUT, "a system needs at least one output");
    if (n > 100000 || p > 100000)
        return tf_status_set(err, TF_EINPUT, "system of %zu states and %zu outputs is too large", n,
                             p);
    s = calloc(1, sizeof *s);
    if (s == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    s->n = n;
    s->p = p;
    /* One extra element keeps calloc(0) from returning NULL for n = 0. */
    s->a = calloc(n * n + 1, sizeof *s->a);
    s->b = calloc(n + 1, sizeof *s->b);
    s->c = calloc(p * n + 1, sizeof *s->c);
    s->d = calloc(p, sizeof *s->d);
    if (!s->a || !s->b || !s->c || !s->d) {
        tf_lti_free(s);
        return tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state system", n);
    }
    *out = s;
    return TF_OK;
}

void tf_lti_free(tf_lti *s)
{
    if (s == NULL)
        return;
    free(s->a);
    free(s->b);
    free(s->c);
    free(s->d);
    free(s);
}

int tf_lti_copy(const tf_lti *s, tf_lti **out, char *err)
{
    int rc = tf_lti_alloc(s->n, s->p, out, err);

    if (rc != TF_OK)
        return rc;
    memcpy((*out)->a, s->a, s->n * s->n * sizeof *s->a);
    memcpy((*out)->b, s->b, s->n * sizeof *s->b);
    memcpy((*out)->c, s->c, s->p * s->n * sizeof *s->c);
    memcpy((*out)->d, s->d, s->p * sizeof *s->d);
    return TF_OK;
}

/* row (length n) = r A, for a row r of length n and A n x n column-major. */
static void row_times_a(const double *r, const double *a, size_t n, double *row)
{
    size_t i, j;

    for (j = 0; j < n; j++) {
        double sum = 0.0;

        for (i = 0; i < n; i++)
            sum += r[i] * a[i + j * n];
        row[j] = sum;
    }
}

int tf_lti_from_ss(const tf_ss *ss, tf_quantity q, tf_lti **out, char *err)
{
    tf_lti *s = NULL;
    double *r0 = NULL, *r1 = NULL;
    size_t n = ss->n, p = ss->p, i, j, k;
    int rc = tf_lti_alloc(n, p, &s, err);

    *out = NULL;
    if (rc != TF_OK)
        return rc;
    r0 = malloc((n + 1) * sizeof *r0);
    r1 = malloc((n + 1) * sizeof *r1);
    if (r0 == NULL || r1 == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    memcpy(s->a, ss->a, n * n * sizeof *s->a);
    memcpy(s->b, ss->b, n * sizeof *s->b);
    for (k = 0; k < p; k++) {
        double cb = 0.0;

        memcpy(r0, ss->c + k * n, n * sizeof *r0); /* ss->c is row-major */
        for (i = 0; i < (size_t)q; i++) {
            /* Differentiating y = r x needs r b = 0, or u' would appear. */
            cb = 0.0;
            for (j = 0; j < n; j++)
                cb += r0[j] * ss->b[j];
            if (i + 1 < (size_t)q && cb != 0.0) {
                rc = tf_status_set(err, TF_EINPUT,
                                   "output %zu has a feedthrough term, so its %s is not a "
                                   "state-space output",
                                   k + 1, q == TF_ACC ? "acceleration" : "velocity");
                goto done;
            }
            row_times_a(r0, ss->a, n, r1);
            memcpy(r0, r1, n * sizeof *r0);
        }
        for (j = 0; j < n; j++)
            s->c[k + j * p] = r0[j];
        /* The feedthrough is r_(q-1) b: the last derivative's input term. */
        s->d[k] = q == TF_DISP ? 0.0 : cb;
    }
    *out = s;
    s = NULL;
done:
    free(r0);
    free(r1);
    tf_lti_free(s);
    return rc;
}

int tf_lti_freq_alloc(const tf_lti *s, tf_lti_freq **out, char *err)
{
    tf_lti_freq *w;
    size_t n = s->n;
    int rc;

    *out = NULL;
    w = calloc(1, sizeof *w);
    if (w == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    rc = tf_lti_copy(s, &w->s, err);
    if (rc != TF_OK) {
        free(w);
        return rc;
    }
    w->t = malloc((n * n + 1) * sizeof *w->t);
    w->x = malloc((n + 1) * sizeof *w->x);
    w->ipiv = malloc((n + 1) * sizeof *w->ipiv);
    if (!w->t || !w->x || !w->ipiv) {
        tf_lti_freq_free(w);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    *out = w;
    return TF_OK;
}

void tf_lti_freq_free(tf_lti_freq *w)
{
    if (w == NULL)
        return;
    tf_lti_free(w->s);
    free(w->t);
    free(w->x);
    free(w->ipiv);
    free(w);
}

int tf_lti_freq_eval(tf_lti_freq *w, double complex s, double complex *h, char *err)
{
    const tf_lti *g = w->s;
    size_t n = g->n, p = g->p, i, j;
    lapack_int info;

    for (i = 0; i < p; i++)
        h[i] = g->d[i];
    if (n == 0)
        return TF_OK;
    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++)
            w->t[i + j * n] = -g->a[i + j * n];
        w->t[j + j * n] += s;
        w->x[j] = g->b[j];
    }
    info = LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 1, w->t, (lapack_int)n, w->ipiv, w->x,
                         (lapack_int)n);
    if (info > 0)
        return tf_status_set(err, TF_ENUMERIC, "s = %g%+gi rad/s is a pole of the system", creal(s),
                             cimag(s));
    if (info < 0)
        return tf_status_set(err, TF_ELAPACK, "zgesv failed (info = %d)", (int)info);
    for (j = 0; j < n; j++)
        for (i = 0; i < p; i++)
            h[i] += g->c[i + j * p] * w->x[j];
    return TF_OK;
}

int tf_lti_poles(const tf_lti *s, double complex *poles, char *err)
{
    size_t n = s->n, i;
    double *a, *wr, *wi;
    lapack_int info;
    int rc = TF_OK;

    if (n == 0)
        return TF_OK;
    a = malloc(n * n * sizeof *a);
    wr = malloc(n * sizeof *wr);
    wi = malloc(n * sizeof *wi);
    if (!a || !wr || !wi) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    memcpy(a, s->a, n * n * sizeof *a);
    info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, a, (lapack_int)n, wr, wi, NULL,
                         1, NULL, 1);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dgeev failed (info = %d)", (int)info);
        goto done;
    }
    for (i = 0; i < n; i++)
        poles[i] = CMPLX(wr[i], wi[i]);
done:
    free(a);
    free(wr);
    free(wi);
    return rc;
}

double tf_lti_norm1(const tf_lti *s)
{
    double best = 0.0;
    size_t i, j;

    for (j = 0; j < s->n; j++) {
        double sum = 0.0;

        for (i = 0; i < s->n; i++)
            sum += fabs(s->a[i + j * s->n]);
        if (sum > best)
            best = sum;
    }
    return best;
}
