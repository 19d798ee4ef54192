/* foh.c: first-order-hold simulation by the matrix exponential of the augmented system. */
#include "tfgen/foh.h"
#include "tfgen/expm.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    double h;        /* step, s (0: empty) */
    double *phi;     /* n x n */
    double *g1, *g2; /* n */
} step_entry;

struct tf_foh {
    tf_lti *s;
    size_t n, p;
    double anorm; /* |A|_1 */
    step_entry cache[TF_FOH_CACHE];
    size_t next_slot; /* round-robin replacement */
    size_t n_expm;
    double *m, *e;       /* (n + 2)^2: augmented matrix and its exponential */
    double *x, *xc, *ax; /* n: state, predicted state, A xc */
    tf_expm *ex;
    int started; /* a sample has been seen */
    double t_last, u_last;
};

int tf_foh_alloc(const tf_lti *sys, tf_foh **out, char *err)
{
    tf_foh *w;
    size_t n = sys->n, na = n + 2, i;
    int rc;

    *out = NULL;
    w = calloc(1, sizeof *w);
    if (w == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    w->n = n;
    w->p = sys->p;
    rc = tf_lti_copy(sys, &w->s, err);
    if (rc != TF_OK)
        goto fail;
    w->anorm = tf_lti_norm1(sys);
    w->m = calloc(na * na, sizeof *w->m);
    w->e = calloc(na * na, sizeof *w->e);
    w->x = calloc(n + 1, sizeof *w->x);
    w->xc = calloc(n + 1, sizeof *w->xc);
    w->ax = calloc(n + 1, sizeof *w->ax);
    if (!w->m || !w->e || !w->x || !w->xc || !w->ax) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state simulation", n);
        goto fail;
    }
    for (i = 0; i < TF_FOH_CACHE; i++) {
        w->cache[i].phi = calloc(n * n + 1, sizeof *w->cache[i].phi);
        w->cache[i].g1 = calloc(n + 1, sizeof *w->cache[i].g1);
        w->cache[i].g2 = calloc(n + 1, sizeof *w->cache[i].g2);
        if (!w->cache[i].phi || !w->cache[i].g1 || !w->cache[i].g2) {
            rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state simulation", n);
            goto fail;
        }
    }
    rc = tf_expm_alloc(na, &w->ex, err);
    if (rc != TF_OK)
        goto fail;
    *out = w;
    return TF_OK;
fail:
    tf_foh_free(w);
    return rc;
}

void tf_foh_free(tf_foh *w)
{
    size_t i;

    if (w == NULL)
        return;
    for (i = 0; i < TF_FOH_CACHE; i++) {
        free(w->cache[i].phi);
        free(w->cache[i].g1);
        free(w->cache[i].g2);
    }
    tf_lti_free(w->s);
    free(w->m);
    free(w->e);
    free(w->x);
    free(w->xc);
    free(w->ax);
    tf_expm_free(w->ex);
    free(w);
}

void tf_foh_reset(tf_foh *w)
{
    w->started = 0;
    memset(w->x, 0, w->n * sizeof *w->x);
}

size_t tf_foh_exponentials(const tf_foh *w)
{
    return w->n_expm;
}

size_t tf_foh_outputs(const tf_foh *w)
{
    return w->p;
}

/* The cached step for h, computing it when none is close enough. */
static int lookup(tf_foh *w, double h, const step_entry **out, char *err)
{
    size_t n = w->n, na = n + 2, i, j;
    double scale = w->anorm;
    step_entry *c;
    int rc;

    for (i = 0; i < TF_FOH_CACHE; i++) {
        c = &w->cache[i];
        if (c->h > 0.0 &&
            fabs(h - c->h) * (scale > 1.0 / c->h ? scale : 1.0 / c->h) <= TF_FOH_STEP_TOL) {
            *out = c;
            return TF_OK;
        }
    }
    c = &w->cache[w->next_slot];
    w->next_slot = (w->next_slot + 1) % TF_FOH_CACHE;
    /* M = [[A, b, 0], [0, 0, 1/h], [0, 0, 0]], so that e^(M h) has the
     * blocks of foh.h. */
    memset(w->m, 0, na * na * sizeof *w->m);
    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++)
            w->m[i + j * na] = w->s->a[i + j * n];
        w->m[j + n * na] = w->s->b[j];
    }
    w->m[n + (n + 1) * na] = 1.0 / h;
    rc = tf_expm_eval(w->ex, w->m, h, w->e, NULL, err);
    if (rc != TF_OK)
        return rc;
    for (j = 0; j < n; j++)
        memcpy(c->phi + j * n, w->e + j * na, n * sizeof *c->phi);
    memcpy(c->g1, w->e + n * na, n * sizeof *c->g1);
    memcpy(c->g2, w->e + (n + 1) * na, n * sizeof *c->g2);
    c->h = h;
    w->n_expm++;
    *out = c;
    return TF_OK;
}

/* y = C x + d u for all p outputs. */
static void outputs(const tf_lti *s, const double *x, double u, double *y)
{
    size_t n = s->n, p = s->p, i, j;

    for (i = 0; i < p; i++)
        y[i] = s->d[i] * u;
    for (j = 0; j < n; j++) {
        const double *cj = s->c + j * p;
        double xj = x[j];

        for (i = 0; i < p; i++)
            y[i] += cj[i] * xj;
    }
}

/* r = M v for an n x n column-major M. */
static void matvec(const double *m, const double *v, size_t n, double *r)
{
    size_t i, j;

    memset(r, 0, n * sizeof *r);
    for (j = 0; j < n; j++) {
        const double *mj = m + j * n;
        double vj = v[j];

        if (vj == 0.0)
            continue;
        for (i = 0; i < n; i++)
            r[i] += mj[i] * vj;
    }
}

int tf_foh_run(tf_foh *w, const double *t, const double *u, size_t n, double *y, char *err)
{
    size_t ns = w->n, k, i;
    int rc;

    for (k = 0; k < n; k++) {
        if (!isfinite(t[k]) || !isfinite(u[k]))
            return tf_status_set(err, TF_EINPUT, "sample %zu is not finite (t = %g, u = %g)", k,
                                 t[k], u[k]);
        if (w->started) {
            double h = t[k] - w->t_last, du, delta;
            const step_entry *c;

            if (!(h > 0.0))
                return tf_status_set(err, TF_EINPUT,
                                     "time %.17g s is not after the previous %.17g s", t[k],
                                     w->t_last);
            rc = lookup(w, h, &c, err);
            if (rc != TF_OK)
                return rc;
            /* The input's slope is (u_k+1 - u_k)/h; over the cached step
             * h_c it rises by that slope times h_c. */
            du = (u[k] - w->u_last) * (c->h / h);
            matvec(c->phi, w->x, ns, w->xc);
            for (i = 0; i < ns; i++)
                w->xc[i] += c->g1[i] * w->u_last + c->g2[i] * du;
            delta = h - c->h;
            if (delta != 0.0) {
                /* x(t_k + h) = x(t_k + h_c) + delta x'(t_k + h_c) + O(delta^2). */
                matvec(w->s->a, w->xc, ns, w->ax);
                for (i = 0; i < ns; i++)
                    w->xc[i] += delta * (w->ax[i] + w->s->b[i] * u[k]);
            }
            for (i = 0; i < ns; i++) {
                if (!isfinite(w->xc[i]))
                    return tf_status_set(err, TF_ENUMERIC, "the state overflows at t = %g s", t[k]);
                w->x[i] = w->xc[i];
            }
        }
        w->started = 1;
        w->t_last = t[k];
        w->u_last = u[k];
        outputs(w->s, w->x, u[k], y + k * w->p);
    }
    return TF_OK;
}
