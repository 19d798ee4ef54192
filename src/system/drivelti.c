/* drivelti.c: a drive as a time-domain state space, x' = A x + b u, y = C x + d u. */
#include "tfgen/drive.h"
#include "tfgen/status.h"

#include <stdlib.h>
#include <string.h>

/*
 * States.  A force input keeps the force model's (velocity, displacement)
 * pairs.  A motion input has two forms:
 *
 * - relative: the held body's pairs as motions relative to the driven
 *   node, y = z - z_d, which M y'' + B y' + K y = -M 1 a governs when every
 *   link to a fixed frame is driven (K 1 and B 1 are then the driven
 *   links'); an absolute acceleration is y'' + a.  No state grows under a
 *   constant acceleration, so the system stays diagonalisable (the
 *   first-order hold's fast modal path) and well scaled.  It serves every
 *   output whose driven node's part cancels: accelerations, relative
 *   motions, forces;
 * - hybrid: the relative form's pairs and two more, v and z_d (the
 *   absolute form's, below), for absolute displacements and velocities
 *   of a body whose every link to a fixed frame is driven: an absolute
 *   motion is then z_d plus a state, and a relative motion or a force
 *   stays a combination of the relative states alone, where in absolute
 *   coordinates it is the small difference of two large drifting motions
 *   (a three-mass chain's reaction 2.3e-11 of its peak off after 18 s of
 *   a floor record, 4e-15 this way);
 * - absolute: the held body's pairs in absolute coordinates and two more,
 *   v, the driven node's velocity (v' = a, the input), and z_d, its
 *   displacement (z_d' = v); the driven links pull each held mass by
 *   (kd z_d + cd v) / m.  Absolute displacements and velocities, which grow
 *   under a constant acceleration, need it, and so does a body that also
 *   leans on a fixed frame.
 *
 * A node of the model is then a state pair (a mass), the driven pair (the
 * absolute form), or nothing (a fixed frame, or the driven node in the
 * relative form, whose own motion goes to sup).
 */
typedef struct {
    const tf_drive *d;
    int relative;    /* the relative form (motion inputs only) */
    int hybrid;      /* with relative: v and z_d as the last two states */
    size_t n;        /* states */
    const double *a; /* n x n */
    const double *b; /* n */
    double sup[3];   /* relative form: the driven node's motion each row takes, per order */
} layout;

/* The states of node i (a model mass, or TF_GROUND): velocity and
 * displacement indices, or 0 when the node does not move. */
static int node_states(const layout *L, size_t i, size_t *vel, size_t *disp)
{
    const tf_drive *d = L->d;
    const tf_model *m = d->model;

    if (!d->motion) {
        if (i == TF_GROUND)
            return 0;
        *vel = 2 * i;
        *disp = 2 * i + 1;
        return 1;
    }
    if (i == m->force || (i == TF_GROUND && m->force == TF_GROUND)) {
        if (L->relative) /* its motion is z_d's, added by add_motion */
            return 0;
        *vel = L->n - 2;
        *disp = L->n - 1;
        return 1;
    }
    if (i == TF_GROUND)
        return 0;
    *vel = 2 * d->hidx[i];
    *disp = 2 * d->hidx[i] + 1;
    return 1;
}

/* 1 when node i is the driven one (a mass, or the moving frame). */
static int is_driven(const tf_drive *d, size_t i)
{
    return d->motion && (i == d->model->force || (i == TF_GROUND && d->model->force == TF_GROUND));
}

/* Adds w times node i's motion of derivative order q (0 displacement, 1
 * velocity, 2 acceleration) to the output row c and its feedthrough *dd.
 * In the relative form a node moves as z_d plus its states: z_d's part
 * goes to L->sup, and for q = 2 its acceleration, the input, to *dd. */
static void add_motion(layout *L, size_t i, int q, double w, double *c, double *dd)
{
    size_t vel, disp, j;

    if (L->relative && (is_driven(L->d, i) || i != TF_GROUND)) {
        if (q == 2)
            *dd += w;
        else if (L->hybrid)
            c[q == 0 ? L->n - 1 : L->n - 2] += w; /* z_d or v */
        else
            L->sup[q] += w;
    }
    if (!node_states(L, i, &vel, &disp))
        return;
    if (q == 0) {
        c[disp] += w;
    } else if (q == 1) {
        c[vel] += w;
    } else {
        /* The velocity state's own equation: its row of A and b. */
        for (j = 0; j < L->n; j++)
            c[j] += w * L->a[vel + j * L->n];
        *dd += w * L->b[vel];
    }
}

/* A link's force k (z_a - z_b) + c (z_a' - z_b'), times w. */
static void add_link(layout *L, const tf_link *l, double k, double cv, double w, double *c,
                     double *dd)
{
    add_motion(L, l->a, 0, w * k, c, dd);
    add_motion(L, l->b, 0, -w * k, c, dd);
    add_motion(L, l->a, 1, w * cv, c, dd);
    add_motion(L, l->b, 1, -w * cv, c, dd);
}

static void output_row(layout *L, size_t k, tf_quantity q, double *c, double *dd)
{
    const tf_drive *d = L->d;
    const tf_model *m = d->model;
    const tf_out *o = &d->out[k];
    size_t i;

    switch (o->kind) {
    case TF_OUT_MASS:
        add_motion(L, o->a, (int)q, 1.0, c, dd);
        break;
    case TF_OUT_REL:
        add_motion(L, o->a, (int)q, 1.0, c, dd);
        add_motion(L, o->b, (int)q, -1.0, c, dd);
        break;
    case TF_OUT_LINK:
        add_link(L, &m->link[o->a], tf_model_link_k(m, o->a), tf_model_link_c(m, o->a), 1.0, c, dd);
        break;
    case TF_OUT_REACTION:
        if (!d->motion) {
            *dd = 1.0;
            break;
        }
        /* Minus each driven link's force, taken from the body's end. */
        for (i = 0; i < m->n_link; i++) {
            const tf_link *l = &m->link[i];
            int driven =
                m->force == TF_GROUND ? l->b == TF_GROUND : (l->a == m->force || l->b == m->force);
            size_t body = l->a == m->force ? l->b : l->a;

            if (!driven || body == TF_GROUND)
                continue;
            if (l->a == body)
                add_link(L, l, tf_model_link_k(m, i), tf_model_link_c(m, i), -1.0, c, dd);
            else
                add_link(L, l, tf_model_link_k(m, i), tf_model_link_c(m, i), 1.0, c, dd);
        }
        break;
    }
}

/* A and b of the relative form: the held body, and -1 (the input's
 * inertial push -m a per mass m) at each velocity. */
static void relative_system(const tf_drive *d, tf_lti *s)
{
    const tf_ss *h = d->hss;
    size_t nh = h->n, n = s->n, i, j;

    for (j = 0; j < nh; j++)
        for (i = 0; i < nh; i++)
            s->a[i + j * n] = h->a[i + j * nh];
    for (i = 0; i < h->n_dof; i++)
        s->b[2 * i] = -1.0;
}

/* 1 when every link of the held body to a fixed frame is driven: the
 * relative form's equations hold. */
static int all_held_driven(const tf_drive *d)
{
    size_t l;

    for (l = 0; l < d->held->n_link; l++)
        if (d->held->link[l].b == TF_GROUND && !d->hdriven[l])
            return 0;
    return 1;
}

/* A and b of a motion input: the held body, the driven pulls, v and z_d. */
static void motion_system(const tf_drive *d, tf_lti *s)
{
    const tf_ss *h = d->hss;
    size_t nh = h->n, n = s->n, i, j, v = n - 2, zd = n - 1;

    for (j = 0; j < nh; j++)
        for (i = 0; i < nh; i++)
            s->a[i + j * n] = h->a[i + j * nh];
    for (i = 0; i < h->n_dof; i++) {
        s->a[2 * i + v * n] = d->cd[i] / h->mvec[i];
        s->a[2 * i + zd * n] = d->kd[i] / h->mvec[i];
    }
    s->a[zd + v * n] = 1.0;
    s->b[v] = 1.0;
}

/* The system in the form L asks for (relative 2: the hybrid form);
 * TF_EINPUT (no message) when an output of the relative form keeps a part
 * of the driven node's motion. */
static int build(const tf_drive *d, tf_quantity q, int relative, tf_lti **out, char *err)
{
    size_t n = !d->motion ? d->fss->n : d->hss->n + (relative == 1 ? 0 : 2), k, j;
    double *row;
    layout L;
    tf_lti *s;
    int rc;

    *out = NULL;
    if ((rc = tf_lti_alloc(n, d->p, &s, err)) != TF_OK)
        return rc;
    if (!d->motion) {
        memcpy(s->a, d->fss->a, n * n * sizeof *s->a);
        memcpy(s->b, d->fss->b, n * sizeof *s->b);
    } else if (relative) {
        relative_system(d, s);
        if (relative == 2) {
            /* v' = a, z_d' = v beside the relative states, uncoupled. */
            s->a[(n - 1) + (n - 2) * n] = 1.0;
            s->b[n - 2] = 1.0;
        }
    } else {
        motion_system(d, s);
    }
    if ((row = calloc(n ? n : 1, sizeof *row)) == NULL) {
        tf_lti_free(s);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    memset(&L, 0, sizeof L);
    L.d = d;
    L.relative = relative != 0;
    L.hybrid = relative == 2;
    L.n = n;
    L.a = s->a;
    L.b = s->b;
    for (k = 0; k < d->p && rc == TF_OK; k++) {
        double dd = 0.0;

        memset(row, 0, n * sizeof *row);
        L.sup[0] = L.sup[1] = 0.0;
        output_row(&L, k, d->is_force[k] ? TF_DISP : q, row, &dd);
        if (L.sup[0] != 0.0 || L.sup[1] != 0.0)
            rc = TF_EINPUT;
        for (j = 0; j < n; j++)
            s->c[k + j * d->p] = row[j];
        s->d[k] = dd;
    }
    free(row);
    if (rc != TF_OK) {
        tf_lti_free(s);
        return rc;
    }
    *out = s;
    return TF_OK;
}

int tf_drive_lti(const tf_drive *d, tf_quantity q, tf_lti **out, char *err)
{
    char quiet[TF_ERRLEN];

    /* The relative form where every output allows it; the sums of its
     * rows' driven parts are exact (+-1 and +-k, c), so the test is exact. */
    if (d->motion && all_held_driven(d))
        return build(d, q, 1, out, quiet) == TF_OK ? TF_OK : build(d, q, 2, out, err);
    return build(d, q, 0, out, err);
}
