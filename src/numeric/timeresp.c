/* timeresp.c: impulse and sine responses by x(k+1) = e^(F dt) x(k), rigid-body motion in closed
 * form. */
#include "tfgen/timeresp.h"
#include "tfgen/expm.h"
#include "tfgen/freqresp.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct tf_timeresp {
    tf_input in;
    size_t n, na, p, force; /* states, augmented states, outputs, force mass */
    double tmax, dt, mforce;
    double *mvec; /* n_dof masses */
    double *b;    /* n: the input vector (the impulse's initial state) */
    size_t last;  /* ns - 1 */
    double *f;    /* na x na augmented state matrix */
    double *phi;  /* e^(F dt) */
    double *z0;   /* initial augmented state */
    double *z, *znew;
    double *arow;         /* p rows of n: the velocity rows of A of the outputs */
    size_t *out;          /* p output masses */
    unsigned char *rigid; /* n_dof: mass in the floating part that the force moves */
    double mrigid;        /* that part's mass, kg (0: the force's part is grounded) */
    size_t k;             /* index of the next sample */
    tf_expm *ex;
};

int tf_timeresp_samples(double tmax, double dt, size_t *n, char *err)
{
    double r, k;

    *n = 0;
    if (!(isfinite(dt) && dt > 0.0))
        return tf_status_set(err, TF_EINPUT, "time step dt must be > 0 s, got %g", dt);
    if (!(isfinite(tmax) && tmax > 0.0))
        return tf_status_set(err, TF_EINPUT, "end time tmax must be > 0 s, got %g", tmax);
    r = tmax / dt;
    if (!(r < (double)TF_MAX_SAMPLES))
        return tf_status_set(err, TF_EINPUT, "tmax %g s / dt %g s gives more than %u samples", tmax,
                             dt, TF_MAX_SAMPLES);
    k = floor(r + 0.5);
    if (k < 1.0 || fabs(r - k) > TF_TIME_MULTIPLE_TOL * r)
        return tf_status_set(err, TF_EINPUT,
                             "tmax %.15g s is not a whole multiple of dt %.15g s (ratio %.15g)",
                             tmax, dt, r);
    *n = (size_t)k + 1;
    return TF_OK;
}

void tf_timeresp_free(tf_timeresp *w)
{
    if (w == NULL)
        return;
    free(w->f);
    free(w->phi);
    free(w->z0);
    free(w->z);
    free(w->znew);
    free(w->arow);
    free(w->out);
    free(w->rigid);
    free(w->mvec);
    free(w->b);
    tf_expm_free(w->ex);
    free(w);
}

/*
 * Why the rigid-body motion is split off.  A floating part P (no link to
 * ground) moves as a whole: its momentum and centre of mass obey
 * p' = u (when the force is on P) and M_P c' = p exactly, while the rest of
 * the state (M-weighted mean velocity and displacement 0 over P) is an
 * invariant subspace of A (B 1_P = K 1_P = 0) in which every mode decays.
 * Propagating the whole state by Phi lets rounding leak into the undamped
 * rigid direction, where it accumulates: 1e-9 relative after 60000 steps
 * (measured against a 40-digit e^(At) b).  So the rigid part is the closed
 * form, the elastic part e is propagated and projected back onto its
 * subspace after each step, and the oscillator states are reset to the
 * exact sin and cos, whose phase would otherwise drift the same way.  Then
 * every error that a step makes decays with the elastic modes: 8e-13
 * relative after 60000 steps.  (Restarting from e^(F t_k) x(0) every so
 * often, the other cure, is worse: at t = 60 s the exponential of a matrix
 * of norm 2e7 is itself in error by 1e-9.)
 */
static void project_elastic(const tf_timeresp *w, const double *mvec, double *e)
{
    size_t nd = w->n / 2, i;
    double pv = 0.0, pd = 0.0;

    if (w->mrigid == 0.0)
        return;
    for (i = 0; i < nd; i++)
        if (w->rigid[i]) {
            pv += mvec[i] * e[2 * i];
            pd += mvec[i] * e[2 * i + 1];
        }
    pv /= w->mrigid;
    pd /= w->mrigid;
    for (i = 0; i < nd; i++)
        if (w->rigid[i]) {
            e[2 * i] -= pv;
            e[2 * i + 1] -= pd;
        }
}

/* The force's part of the link graph into w->rigid when it floats (all 0
 * when a link grounds it), the masses, b, and the part's total mass. */
static void rigid_part(tf_timeresp *w, const tf_model *m, const tf_ss *ss)
{
    size_t n = ss->n, i;

    /* The force's part of the link graph, and whether it floats. */
    tf_model_reach(m, ss->force, w->rigid);
    for (i = 0; i < m->n_link; i++)
        if (m->link[i].b == TF_GROUND && w->rigid[m->link[i].a])
            break;
    if (i < m->n_link)
        memset(w->rigid, 0, ss->n_dof);
    memcpy(w->mvec, ss->mvec, ss->n_dof * sizeof *w->mvec);
    memcpy(w->b, ss->b, n * sizeof *w->b);
    w->mrigid = 0.0;
    for (i = 0; i < ss->n_dof; i++)
        if (w->rigid[i])
            w->mrigid += ss->mvec[i];
}

/* The outputs' masses and their velocity rows of A (the accelerations). */
static void output_rows(tf_timeresp *w, const tf_ss *ss)
{
    size_t n = ss->n, p = ss->p, i, j;

    for (i = 0; i < p; i++) {
        w->out[i] = ss->output[i];
        for (j = 0; j < n; j++)
            w->arow[i * n + j] = ss->a[2 * ss->output[i] + j * n];
    }
}

/* The input's columns: the sine's generator states in F, or the impulse's
 * initial state z0; then its elastic part, less the rigid share. */
static void input_columns(tf_timeresp *w, const tf_ss *ss, const tf_input *in)
{
    size_t n = ss->n, na = w->na, i;

    if (in->kind == TF_INPUT_SINE) {
        double om = 2.0 * M_PI * in->freq_hz;

        /* x' = A x + b amp s,  s' = w c,  c' = -w s;  s(0) = 0, c(0) = 1. */
        for (i = 0; i < n; i++)
            w->f[i + n * na] = ss->b[i] * in->amp;
        w->f[n + (n + 1) * na] = om;
        w->f[(n + 1) + n * na] = -om;
        w->z0[n + 1] = 1.0;
    } else {
        memcpy(w->z0, ss->b, n * sizeof *w->z0);
    }
    /* The elastic part of the input: b less its rigid share 1/M_P on P. */
    if (w->mrigid > 0.0) {
        double share = 1.0 / w->mrigid, g = in->kind == TF_INPUT_SINE ? in->amp : 1.0;
        double *col = in->kind == TF_INPUT_SINE ? w->f + n * na : w->z0;

        for (i = 0; i < ss->n_dof; i++)
            if (w->rigid[i])
                col[2 * i] -= share * g;
    }
}

int tf_timeresp_alloc(const tf_model *m, const tf_ss *ss, const tf_input *in, double tmax,
                      size_t ns, tf_timeresp **out, char *err)
{
    size_t n = ss->n, na, p = ss->p, i, j;
    double dt = tmax / (double)(ns - 1);
    tf_timeresp *w;
    int rc;

    *out = NULL;
    if (ns < 2 || !(isfinite(tmax) && tmax > 0.0) || !(dt > 0.0))
        return tf_status_set(err, TF_EINPUT,
                             "time response: expected tmax > 0 and 2 or more samples, got %g "
                             "and %zu",
                             tmax, ns);
    if (in->kind == TF_INPUT_SINE &&
        (!isfinite(in->amp) || !(isfinite(in->freq_hz) && in->freq_hz > 0.0)))
        return tf_status_set(err, TF_EINPUT,
                             "sine input: expected a finite amplitude and a frequency > 0 Hz, got "
                             "%g, %g",
                             in->amp, in->freq_hz);
    na = in->kind == TF_INPUT_SINE ? n + 2 : n;
    w = calloc(1, sizeof *w);
    if (w == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    w->in = *in;
    w->n = n;
    w->na = na;
    w->p = p;
    w->force = ss->force;
    w->mforce = ss->mvec[ss->force];
    w->tmax = tmax;
    w->dt = dt;
    w->last = ns - 1;
    w->f = calloc(na * na, sizeof *w->f);
    w->phi = malloc(na * na * sizeof *w->phi);
    w->z0 = calloc(na, sizeof *w->z0);
    w->z = malloc(na * sizeof *w->z);
    w->znew = malloc(na * sizeof *w->znew);
    w->arow = malloc(p * n * sizeof *w->arow);
    w->out = malloc(p * sizeof *w->out);
    w->rigid = malloc(ss->n_dof);
    w->mvec = malloc(ss->n_dof * sizeof *w->mvec);
    w->b = malloc(n * sizeof *w->b);
    if (!w->f || !w->phi || !w->z0 || !w->z || !w->znew || !w->arow || !w->out || !w->rigid ||
        !w->mvec || !w->b) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state response", na);
        goto fail;
    }
    if ((rc = tf_expm_alloc(na, &w->ex, err)) != TF_OK)
        goto fail;
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++)
            w->f[i + j * na] = ss->a[i + j * n];
    rigid_part(w, m, ss);
    output_rows(w, ss);
    input_columns(w, ss, in);
    if ((rc = tf_expm_eval(w->ex, w->f, dt, w->phi, NULL, err)) != TF_OK)
        goto fail;
    *out = w;
    return TF_OK;
fail:
    tf_timeresp_free(w);
    return rc;
}

double tf_timeresp_rigid_mass(const tf_timeresp *w)
{
    return w->mrigid;
}

/* y = m x for an na x na matrix m. */
static void matvec(size_t na, const double *m, const double *x, double *y)
{
    size_t i, j;

    for (i = 0; i < na; i++)
        y[i] = 0.0;
    for (j = 0; j < na; j++) {
        double xj = x[j];

        if (xj == 0.0)
            continue;
        for (i = 0; i < na; i++)
            y[i] += m[i + j * na] * xj;
    }
}

int tf_timeresp_next(tf_timeresp *w, double *t, double *force, double *y, char *err)
{
    size_t n = w->n, na = w->na, k = w->k, i, j;
    double tk = (double)k * w->tmax / (double)w->last, u = 0.0, vr = 0.0, dr = 0.0;

    if (k == 0) {
        memcpy(w->z, w->z0, na * sizeof *w->z);
    } else {
        matvec(na, w->phi, w->z, w->znew);
        memcpy(w->z, w->znew, na * sizeof *w->z);
    }
    project_elastic(w, w->mvec, w->z);
    if (w->in.kind == TF_INPUT_SINE) {
        double om = 2.0 * M_PI * w->in.freq_hz;

        w->z[n] = sin(om * tk);
        w->z[n + 1] = cos(om * tk);
        u = w->in.amp * w->z[n];
        /* p' = u from rest: p = amp (1 - cos wt) / w, M c = amp (t - sin(wt) / w) / w. */
        if (w->mrigid > 0.0) {
            vr = w->in.amp * (1.0 - w->z[n + 1]) / (om * w->mrigid);
            dr = w->in.amp * (tk - w->z[n] / om) / (om * w->mrigid);
        }
    } else if (w->mrigid > 0.0) {
        vr = 1.0 / w->mrigid;
        dr = tk / w->mrigid;
    }
    for (i = 0; i < na; i++)
        if (!isfinite(w->z[i]))
            return tf_status_set(err, TF_ENUMERIC, "the response overflows at t = %g s", tk);
    for (i = 0; i < w->p; i++) {
        size_t o = w->out[i];
        double acc = 0.0;

        if (k == 0) {
            /* From rest (or, after the impulse, x = b exactly): no rounding
             * from the split into rigid and elastic parts. */
            const double *x0 = w->in.kind == TF_INPUT_SINE ? NULL : w->b;

            for (j = 0; x0 != NULL && j < n; j++)
                acc += w->arow[i * n + j] * x0[j];
            y[3 * i + TF_DISP] = 0.0;
            y[3 * i + TF_VEL] = x0 != NULL ? x0[2 * o] : 0.0;
            y[3 * i + TF_ACC] = acc;
            continue;
        }
        for (j = 0; j < n; j++)
            acc += w->arow[i * n + j] * w->z[j];
        if (o == w->force)
            acc += u / w->mforce;
        /* + 0.0: a -0 is printed as 0. */
        y[3 * i + TF_DISP] = w->z[2 * o + 1] + (w->rigid[o] ? dr : 0.0) + 0.0;
        y[3 * i + TF_VEL] = w->z[2 * o] + (w->rigid[o] ? vr : 0.0) + 0.0;
        y[3 * i + TF_ACC] = acc + 0.0;
    }
    *t = tk;
    *force = u;
    w->k = k + 1;
    return TF_OK;
}

int tf_timeresp_history(const tf_model *m, const tf_ss *ss, const tf_input *in, double tmax,
                        size_t ns, double **out, char *err)
{
    size_t ncol = 3 + 3 * ss->p, i;
    double *h = malloc(ns * ncol * sizeof *h), mr, om = 2.0 * M_PI * in->freq_hz;
    tf_timeresp *w = NULL;
    int rc;

    *out = NULL;
    if (h == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu samples", ns);
    if ((rc = tf_timeresp_alloc(m, ss, in, tmax, ns, &w, err)) != TF_OK)
        goto done;
    mr = tf_timeresp_rigid_mass(w);
    for (i = 0; i < ns; i++) {
        double *row = h + i * ncol, t;

        if ((rc = tf_timeresp_next(w, &row[0], &row[1], row + 3, err)) != TF_OK)
            goto done;
        t = row[0];
        /* The centre of mass of the floating part: the momentum of the
         * input over the part's mass, integrated in closed form. */
        row[2] = 0.0;
        if (mr > 0.0)
            row[2] =
                in->kind == TF_INPUT_SINE ? in->amp * (t - sin(om * t) / om) / (om * mr) : t / mr;
    }
done:
    tf_timeresp_free(w);
    if (rc != TF_OK)
        free(h);
    else
        *out = h;
    return rc;
}
