/* drive.c: a model's input and outputs as rows of a force model, a held body and a time-domain
 * system. */
#include "tfgen/drive.h"
#include "tfgen/status.h"

#include <stdlib.h>
#include <string.h>

/* The force model's node of model node i: the mass itself, the mass that
 * stands for the frame when the frame moves, or TF_GROUND (fixed). */
static size_t fnode(const tf_drive *d, size_t i)
{
    if (i != TF_GROUND)
        return i;
    return d->motion && d->model->force == TF_GROUND ? d->driven : TF_GROUND;
}

/* The force model: a copy with the force at the input's mass; when the
 * frame moves, a mass for it (the body's total mass, for scale: the
 * quotients do not depend on it) takes every link to ground. */
static int make_fmodel(tf_drive *d, char *err)
{
    const tf_model *m = d->model;
    tf_model *f = tf_model_copy(m);
    size_t i;
    double total = 0.0;

    if (f == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    d->fmodel = f;
    f->input = TF_INPUT_FORCE;
    d->driven = m->force;
    if (!d->motion || m->force != TF_GROUND)
        return TF_OK;
    f->mass = realloc(f->mass, (m->n_mass + 1) * sizeof *f->mass);
    if (f->mass == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (i = 0; i < m->n_mass; i++)
        total += m->mass[i].m;
    memset(&f->mass[m->n_mass], 0, sizeof *f->mass);
    strcpy(f->mass[m->n_mass].name, "ground");
    f->mass[m->n_mass].m = total;
    d->driven = f->force = m->n_mass;
    f->n_mass = m->n_mass + 1;
    for (i = 0; i < f->n_link; i++)
        if (f->link[i].b == TF_GROUND)
            f->link[i].b = d->driven;
    return TF_OK;
}

int tf_drive_hold(const tf_model *m, size_t dm, int motion, tf_drive_held *hb, char *err)
{
    size_t i, n = 0, nl = 0;
    tf_model *h = tf_model_copy(m);

    memset(hb, 0, sizeof *hb);
    if (h == NULL || (hb->hidx = malloc((m->n_mass ? m->n_mass : 1) * sizeof *hb->hidx)) == NULL) {
        tf_model_free(h);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    hb->held = h;
    for (i = 0; i < m->n_mass; i++) {
        hb->hidx[i] = i == dm ? TF_GROUND : n;
        if (i != dm)
            h->mass[n++] = m->mass[i];
    }
    h->n_mass = n;
    hb->kd = calloc(n ? n : 1, sizeof *hb->kd);
    hb->cd = calloc(n ? n : 1, sizeof *hb->cd);
    hb->hdriven = calloc(m->n_link ? m->n_link : 1, 1);
    if (hb->kd == NULL || hb->cd == NULL || hb->hdriven == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (i = 0; i < m->n_link; i++) {
        tf_link l = m->link[i];
        size_t a = hb->hidx[l.a], b = l.b == TF_GROUND ? TF_GROUND : hb->hidx[l.b];
        int to_d = motion && (dm == TF_GROUND ? l.b == TF_GROUND : (l.a == dm || l.b == dm));

        if (a == TF_GROUND && b == TF_GROUND)
            continue; /* the driven mass's own link to ground */
        l.a = a == TF_GROUND ? b : a;
        l.b = a == TF_GROUND ? TF_GROUND : b;
        if (to_d) {
            hb->kd[l.a] += tf_model_link_k(m, i);
            hb->cd[l.a] += tf_model_link_c(m, i);
        }
        hb->hdriven[nl] = (unsigned char)to_d;
        h->link[nl++] = l;
    }
    h->n_link = nl;
    /* The held body has no input of its own; a force on its first mass
     * lets its state space be built (only A, M, B, K are used). */
    h->input = TF_INPUT_FORCE;
    h->force = 0;
    h->n_output = 0;
    return TF_OK;
}

void tf_drive_held_free(tf_drive_held *hb)
{
    tf_model_free(hb->held);
    free(hb->hidx);
    free(hb->kd);
    free(hb->cd);
    free(hb->hdriven);
    memset(hb, 0, sizeof *hb);
}

/* The held body: a driven mass removed and its links to the body held
 * (made links to ground; its own links to ground drop out); the driven
 * links' k and c at each held mass into kd, cd. */
static int make_held(tf_drive *d, char *err)
{
    const tf_model *m = d->model;
    tf_drive_held hb;
    int rc = tf_drive_hold(m, d->motion ? m->force : TF_GROUND, d->motion, &hb, err);

    /* The drive owns the parts from here, freed by tf_drive_free. */
    d->held = hb.held;
    d->hidx = hb.hidx;
    d->kd = hb.kd;
    d->cd = hb.cd;
    d->hdriven = hb.hdriven;
    return rc;
}

/* Row of n states: +w at node i's displacement (velocity when vel). */
static void put(double *row, size_t node, double w, int vel)
{
    if (node != TF_GROUND)
        row[2 * node + (vel ? 0 : 1)] += w;
}

/* Output k's factor (a link's k and c, else 1 and 0), and whether it is
 * the input itself (a force's reaction). */
static void output_factor(tf_drive *d, size_t k)
{
    const tf_out *o = &d->out[k];

    d->fk[k] = 1.0;
    d->fc[k] = 0.0;
    if (o->kind == TF_OUT_LINK) {
        d->fk[k] = tf_model_link_k(d->model, o->a);
        d->fc[k] = tf_model_link_c(d->model, o->a);
    }
    if (o->kind == TF_OUT_REACTION && !d->motion)
        d->unit[k] = 1;
}

/* Output k's row of the force model. */
static void output_row(tf_drive *d, size_t k, double *row)
{
    const tf_model *m = d->model;
    const tf_out *o = &d->out[k];
    size_t i;

    switch (o->kind) {
    case TF_OUT_MASS:
        put(row, o->a, 1.0, 0);
        break;
    case TF_OUT_REL:
        put(row, o->a, 1.0, 0);
        put(row, fnode(d, o->b), -1.0, 0);
        break;
    case TF_OUT_LINK:
        put(row, m->link[o->a].a, 1.0, 0);
        put(row, fnode(d, m->link[o->a].b), -1.0, 0);
        break;
    case TF_OUT_REACTION:
        if (!d->motion) {
            put(row, m->force, 1.0, 0); /* a placeholder: the value is 1 */
            break;
        }
        /* The support's push on the body: k (z_d - z_i) + c (z_d' - z_i')
         * summed over the driven links. */
        for (i = 0; i < m->n_link; i++) {
            size_t body;
            double kl = tf_model_link_k(m, i), cl = tf_model_link_c(m, i);

            if (!tf_drive_reaction_link(m, i, &body))
                continue;
            put(row, d->driven, kl, 0);
            put(row, body, -kl, 0);
            put(row, d->driven, cl, 1);
            put(row, body, -cl, 1);
        }
        break;
    }
}

/* Refuses an output that is the input itself or that the input cannot move. */
static int check_output(const tf_drive *d, size_t k, const unsigned char *reach, char *err)
{
    const tf_model *m = d->model;
    const tf_out *o = &d->out[k];
    char name[TF_OUTLEN];
    size_t a = o->a, b = o->b;
    int moved;

    tf_model_out_name(m, o, name, sizeof name);
    if (d->motion && m->force != TF_GROUND &&
        ((o->kind == TF_OUT_MASS && a == m->force) ||
         (o->kind == TF_OUT_REL && a == m->force && b == TF_GROUND)))
        return tf_status_set(err, TF_EINPUT,
                             "output '%s' is the input's own motion (its transmissibility is 1), "
                             "not a response",
                             name);
    if (o->kind == TF_OUT_REACTION)
        return TF_OK;
    if (o->kind == TF_OUT_LINK) {
        a = m->link[o->a].a;
        b = m->link[o->a].b;
    }
    b = o->kind == TF_OUT_MASS ? TF_GROUND : fnode(d, b);
    moved = reach[a] || (b != TF_GROUND && reach[b]);
    if (!moved)
        return tf_status_set(err, TF_EINPUT,
                             "output '%s': no link path joins it to the input, so its response "
                             "is identically zero",
                             name);
    return TF_OK;
}

static int build_rows(tf_drive *d, int dense, char *err)
{
    size_t p = d->p, nr = p + (d->motion ? 1 : 0), n, k, *pick;
    unsigned char *reach = malloc(d->fmodel->n_mass);
    double *row;
    int rc = TF_OK;

    pick = calloc(nr, sizeof *pick);
    if (reach == NULL || pick == NULL) {
        free(reach);
        free(pick);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    rc = tf_model_reach(d->fmodel, d->driven, reach);
    for (k = 0; k < p && rc == TF_OK; k++)
        rc = check_output(d, k, reach, err);
    for (k = 0; k < p; k++)
        output_factor(d, k);
    if (rc == TF_OK && dense) {
        for (k = 0; k < nr; k++)
            pick[k] = d->driven;
        rc = tf_ss_build(d->fmodel, pick, nr, &d->fss, err);
    }
    free(reach);
    free(pick);
    if (rc != TF_OK || !dense)
        return rc;
    n = d->fss->n;
    for (k = 0; k < p; k++) {
        row = d->fss->c + k * n;
        memset(row, 0, n * sizeof *row);
        output_row(d, k, row);
        tf_ss_set_row(d->fss, k, row);
    }
    return TF_OK;
}

size_t tf_drive_dense_masses(const tf_model *m)
{
    return m->n_mass + (m->input == TF_INPUT_MOTION && m->force == TF_GROUND ? 1 : 0);
}

/* tf_drive_build, with the dense state spaces or (dense 0) without. */
static int build(const tf_model *m, const tf_out *out, size_t p, int dense, tf_drive **dp,
                 char *err)
{
    tf_drive *d;
    size_t zero = 0, dm = tf_drive_dense_masses(m);
    int rc;

    *dp = NULL;
    /* A moving frame is one more mass of the force model (make_fmodel):
     * refused here by the model's own count, which tf_ss_build's message
     * would give one too high. */
    if (dense && dm > m->n_mass && dm > TF_DENSE_MAX_MASSES)
        return tf_status_set(err, TF_EINPUT,
                             "model '%s' has %zu masses on a moving frame, which its dense state "
                             "space counts as one more; the dense state space (poles, zeros, "
                             "modes, time responses, the Hessenberg response) is limited to %d "
                             "masses",
                             m->source, m->n_mass, TF_DENSE_MAX_MASSES);
    if ((d = calloc(1, sizeof *d)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    d->model = m;
    d->motion = m->input == TF_INPUT_MOTION;
    d->p = p;
    d->out = malloc((p ? p : 1) * sizeof *d->out);
    d->is_force = calloc(p ? p : 1, sizeof *d->is_force);
    d->unit = calloc(p ? p : 1, sizeof *d->unit);
    d->fk = calloc(p ? p : 1, sizeof *d->fk);
    d->fc = calloc(p ? p : 1, sizeof *d->fc);
    if (!d->out || !d->is_force || !d->unit || !d->fk || !d->fc) {
        tf_drive_free(d);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    memcpy(d->out, out, p * sizeof *out);
    for (size_t k = 0; k < p; k++)
        d->is_force[k] = tf_model_out_is_force(&out[k]);
    if ((rc = tf_model_check_input(m, err)) != TF_OK || (rc = make_fmodel(d, err)) != TF_OK ||
        (rc = make_held(d, err)) != TF_OK || (rc = build_rows(d, dense, err)) != TF_OK ||
        (dense && (rc = tf_ss_build(d->held, &zero, 1, &d->hss, err)) != TF_OK)) {
        tf_drive_free(d);
        return rc;
    }
    *dp = d;
    return TF_OK;
}

int tf_drive_build(const tf_model *m, const tf_out *out, size_t p, tf_drive **dp, char *err)
{
    return build(m, out, p, 1, dp, err);
}

int tf_drive_build_sparse(const tf_model *m, const tf_out *out, size_t p, tf_drive **dp, char *err)
{
    return build(m, out, p, 0, dp, err);
}

void tf_drive_free(tf_drive *d)
{
    if (d == NULL)
        return;
    tf_model_free(d->fmodel);
    tf_model_free(d->held);
    tf_ss_free(d->fss);
    tf_ss_free(d->hss);
    free(d->out);
    free(d->is_force);
    free(d->unit);
    free(d->fk);
    free(d->fc);
    free(d->hidx);
    free(d->kd);
    free(d->cd);
    free(d->hdriven);
    free(d);
}

int tf_drive_reaction_link(const tf_model *m, size_t i, size_t *body)
{
    const tf_link *l = &m->link[i];

    if (m->force == TF_GROUND ? l->b != TF_GROUND : (l->a != m->force && l->b != m->force))
        return 0;
    *body = l->a == m->force ? l->b : l->a;
    return *body != TF_GROUND; /* not the driven mass's own link to ground */
}

int tf_drive_power(const tf_drive *d, size_t k, tf_quantity q)
{
    int base = d->is_force[k] ? 0 : (int)q;

    return d->motion ? base - 2 : base;
}
