/* driveresp.c: a drive's outputs per unit input: the held body's certified sparse solve in
 * absolute and support-relative coordinates, the factored form. */
#include "tfgen/driveresp.h"
#include "tfgen/sparse.h"
#include "tfgen/status.h"
#include "numeric/zpk_internal.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/*
 * The certified evaluation (see driveresp.h): every output is a sum of
 * terms c_t z(node_t) over the nodes it reads, c_t = ck + jw cc, a node
 * being a held mass, the driven node (z = 1: the responses are per unit
 * motion of the support) or the fixed frame (z = 0).  In absolute
 * coordinates the driven node's terms are a constant and the held masses'
 * a functional of the solve; in relative coordinates, r = z - 1, the held
 * masses' and the driven node's terms sum into the constant (0 for a
 * relative motion, a link or the reaction) and the functional reads r.
 */
enum { NODE_HELD, NODE_DRIVEN, NODE_FIXED };

typedef struct {
    int kind;      /* NODE_* */
    size_t s;      /* NODE_HELD: the sparse workspace's output index */
    double ck, cc; /* the term's coefficient ck + jw cc */
} term;

struct tf_driveresp {
    const tf_drive *d;
    tf_quantity q;
    double r_omega;          /* the frequency h holds certified (0: none): a gain function
                                asked for each output in turn at one frequency solves once */
    double d_omega;          /* the frequency dl holds with the certified h (0: none) */
    double g_omega;          /* the frequency h and dl hold from an uncertified estimate
                                (tf_driveresp_grid_gain), or 0 */
    tf_sparse *sp;           /* the held body's sparse solve */
    size_t ns;               /* its outputs: the held masses the outputs read */
    term *t;                 /* the outputs' terms, t[start[k] .. start[k + 1]) */
    size_t *start;           /* p + 1 */
    double complex *fa, *fr; /* held->n_mass: the right-hand sides (absolute, relative) */
    double complex *dfa;     /* held->n_mass: their derivatives d/dw (dfr in dfa + nh) */
    double *gk, *gc;         /* held->n_mass: the undriven links to the frame */
    double complex *hs;      /* ns: the sparse outputs */
    double complex *dhs;     /* ns: their derivatives d/dw */
    double complex *wt;      /* ns: one functional's weights */
    double complex *h;       /* np: the latest certified values */
    double complex *dl;      /* np: their logarithmic derivatives d ln / dw, then (p of
                                them) d ln h_k / d ln w of the outputs */
    double *bound;           /* p: their error bounds, relative */
    int mark_tiny;           /* an output below DBL_MIN comes out NaN (tf_driveresp_mark_tiny) */
    /* The held body: the drive's for a motion; for a force, the body held
     * at the force's mass, whose motion z_f = 1 / D_f then scales every
     * output (D_f the driving point's dynamic stiffness: see driveresp.h). */
    const tf_model *hm;
    const size_t *hidx;
    const double *kd, *cd;
    const unsigned char *hdriven;
    int via_force;
    tf_drive_held own;     /* a force's held body */
    size_t np;             /* the outputs and, for a force, D_f's reaction term (output p) */
    double gkf, gcf;       /* a force: the force mass's links to the frame */
    double complex dpoint; /* a force: D_f at the latest solve, which apply_factors divides
                              by (see by_driving_point); a motion: 1 */
    size_t worst;          /* the output of a refusal */
};

/* The node of model node i (TF_GROUND: the frame). */
static int node_of(const tf_driveresp *w, size_t i, size_t *held)
{
    if (i == w->d->model->force)
        return NODE_DRIVEN; /* the driven (or forced) mass, or the moving frame */
    if (i == TF_GROUND)
        return NODE_FIXED;
    *held = w->hidx[i];
    return NODE_HELD;
}

/* Appends the term c (z at model node i) to the list; held masses are
 * numbered as sparse outputs through smap (held index to output, SIZE_MAX
 * for none yet) into sout. */
static void add_term(tf_driveresp *w, size_t *nt, size_t i, double ck, double cc, size_t *smap,
                     size_t *sout)
{
    term *t = &w->t[(*nt)++];
    size_t hi = 0;

    t->kind = node_of(w, i, &hi);
    t->ck = ck;
    t->cc = cc;
    t->s = 0;
    if (t->kind != NODE_HELD)
        return;
    if (smap[hi] == SIZE_MAX) {
        smap[hi] = w->ns;
        sout[w->ns++] = hi;
    }
    t->s = smap[hi];
}

/* The terms of the held node's links to the body, k (z_d - z_i) + c (z_d'
 * - z_i') summed: the support's push on the body. */
static void reaction_terms(tf_driveresp *w, size_t *nt, size_t *smap, size_t *sout)
{
    const tf_model *m = w->d->model;
    size_t i;

    for (i = 0; i < m->n_link; i++) {
        size_t body;
        double kl = tf_model_link_k(m, i), cl = tf_model_link_c(m, i);

        if (!tf_drive_reaction_link(m, i, &body))
            continue;
        add_term(w, nt, m->force, kl, cl, smap, sout);
        add_term(w, nt, body, -kl, -cl, smap, sout);
    }
}

/* The terms of output k (drive.c's output_row, node by node); k = p: the
 * reaction of a force's held body. */
static void output_terms(tf_driveresp *w, size_t k, size_t *nt, size_t *smap, size_t *sout)
{
    const tf_drive *d = w->d;
    const tf_model *m = d->model;
    const tf_out *o = &d->out[k < d->p ? k : 0];

    if (k == d->p) {
        reaction_terms(w, nt, smap, sout);
        return;
    }
    switch (o->kind) {
    case TF_OUT_MASS:
        add_term(w, nt, o->a, 1.0, 0.0, smap, sout);
        break;
    case TF_OUT_REL:
        add_term(w, nt, o->a, 1.0, 0.0, smap, sout);
        add_term(w, nt, o->b, -1.0, 0.0, smap, sout);
        break;
    case TF_OUT_LINK:
        add_term(w, nt, m->link[o->a].a, 1.0, 0.0, smap, sout);
        add_term(w, nt, m->link[o->a].b, -1.0, 0.0, smap, sout);
        break;
    case TF_OUT_REACTION:
        if (!d->unit[k]) /* else the force itself */
            reaction_terms(w, nt, smap, sout);
        break;
    }
}

/* The number of terms output k can have, at most. */
static size_t max_terms(const tf_drive *d, size_t k)
{
    return k == d->p || d->out[k].kind == TF_OUT_REACTION ? 2 * d->model->n_link : 2;
}

/* The held body's sparse workspace over the masses the outputs read. */
static int sparse_setup(tf_driveresp *w, char *err)
{
    const tf_drive *d = w->d;
    const tf_model *h = w->hm;
    size_t nh = h->n_mass, k, nt = 0, tmax = 0, q, np = w->np;
    size_t *smap = malloc((nh ? nh : 1) * sizeof *smap),
           *sout = malloc((nh ? nh : 1) * sizeof *sout);
    int rc = TF_OK;

    for (k = 0; k < np; k++)
        tmax += max_terms(d, k);
    w->t = malloc((tmax ? tmax : 1) * sizeof *w->t);
    w->start = malloc((np + 1) * sizeof *w->start);
    w->fa = malloc((nh ? nh : 1) * sizeof *w->fa);
    w->fr = malloc((nh ? nh : 1) * sizeof *w->fr);
    w->dfa = malloc(2 * (nh ? nh : 1) * sizeof *w->dfa);
    w->gk = calloc(nh ? nh : 1, sizeof *w->gk);
    w->gc = calloc(nh ? nh : 1, sizeof *w->gc);
    w->h = malloc((np ? np : 1) * sizeof *w->h);
    w->dl = malloc((np ? np : 1) * sizeof *w->dl);
    w->bound = malloc((np ? np : 1) * sizeof *w->bound);
    if (!smap || !sout || !w->t || !w->start || !w->fa || !w->fr || !w->dfa || !w->gk || !w->gc ||
        !w->h || !w->dl || !w->bound) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass drive", nh);
        goto done;
    }
    for (k = 0; k < nh; k++)
        smap[k] = SIZE_MAX;
    for (k = 0; k < np; k++) {
        w->start[k] = nt;
        output_terms(w, k, &nt, smap, sout);
    }
    w->start[np] = nt;
    for (q = 0; q < h->n_link; q++)
        if (h->link[q].b == TF_GROUND && !w->hdriven[q]) {
            w->gk[h->link[q].a] += tf_model_link_k(h, q);
            w->gc[h->link[q].a] += tf_model_link_c(h, q);
        }
    if (w->ns == 0)
        sout[w->ns++] = 0; /* every output a constant: one output for the workspace */
    w->hs = malloc(w->ns * sizeof *w->hs);
    w->dhs = malloc(w->ns * sizeof *w->dhs);
    w->wt = malloc(w->ns * sizeof *w->wt);
    if (w->hs == NULL || w->dhs == NULL || w->wt == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-mass drive", nh);
        goto done;
    }
    /* A force on a model's only mass holds no body: every output is a
     * constant or the driving point's own term, and there is nothing to
     * solve (tf_sparse_alloc refuses a model without masses). */
    rc = nh > 0 ? tf_sparse_alloc(h, sout, w->ns, &w->sp, err) : TF_OK;
done:
    free(smap);
    free(sout);
    return rc;
}

int tf_driveresp_alloc(const tf_drive *d, tf_quantity q, tf_driveresp **out, char *err)
{
    tf_driveresp *w = calloc(1, sizeof *w);
    int rc;

    *out = NULL;
    if (w == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    w->d = d;
    w->q = q;
    w->dpoint = 1.0;
    /* A force on a floating model: its rigid-body motion, which the
     * Hessenberg path deflates exactly, swamps a relative motion or a link
     * force at low frequency in any formulation that keeps it, and the
     * relative coordinates of a motion input have no counterpart for a
     * force (the driving point's own motion is the unknown). */
    w->via_force = !d->motion;
    w->np = d->p + (size_t)w->via_force;
    if (d->motion) {
        w->hm = d->held;
        w->hidx = d->hidx;
        w->kd = d->kd;
        w->cd = d->cd;
        w->hdriven = d->hdriven;
        rc = TF_OK;
    } else if ((rc = tf_drive_hold(d->model, d->model->force, 1, &w->own, err)) == TF_OK) {
        size_t i;

        w->hm = w->own.held;
        w->hidx = w->own.hidx;
        w->kd = w->own.kd;
        w->cd = w->own.cd;
        w->hdriven = w->own.hdriven;
        for (i = 0; i < d->model->n_link; i++)
            if (d->model->link[i].a == d->model->force && d->model->link[i].b == TF_GROUND) {
                w->gkf += tf_model_link_k(d->model, i);
                w->gcf += tf_model_link_c(d->model, i);
            }
    }
    if (rc == TF_OK)
        rc = sparse_setup(w, err);
    if (rc != TF_OK) {
        tf_driveresp_free(w);
        return rc;
    }
    *out = w;
    return TF_OK;
}

void tf_driveresp_free(tf_driveresp *w)
{
    if (w == NULL)
        return;
    tf_sparse_free(w->sp);
    tf_drive_held_free(&w->own);
    free(w->t);
    free(w->start);
    free(w->fa);
    free(w->fr);
    free(w->dfa);
    free(w->gk);
    free(w->gc);
    free(w->hs);
    free(w->dhs);
    free(w->wt);
    free(w->h);
    free(w->dl);
    free(w->bound);
    free(w);
}

/* (jw)^e for any integer e, exact in its phase. */
static double complex jw_power(double omega, int e)
{
    double m = pow(omega, (double)e);
    static const double complex turn[4] = {1.0, I, -1.0, -I};

    return m * turn[((e % 4) + 4) % 4];
}

/* The factor of output k: s^e (fk + s fc). */
static double complex factor_of(const tf_driveresp *w, size_t k, double omega)
{
    const tf_drive *d = w->d;

    return jw_power(omega, tf_drive_power(d, k, w->q)) * CMPLX(d->fk[k], omega * d->fc[k]);
}

/* d ln (factor of output k) / d ln w: e + jw fc / (fk + jw fc). */
static double complex factor_dlog(const tf_driveresp *w, size_t k, double omega)
{
    const tf_drive *d = w->d;

    return tf_drive_power(d, k, w->q) +
           CMPLX(0.0, omega * d->fc[k]) / CMPLX(d->fk[k], omega * d->fc[k]);
}

/*
 * Output k in the coordinates of the latest solve (rel: relative ones):
 * the constant plus the certified functional into *v, its absolute error
 * bound into *e.
 */
static int coordinate_value(tf_driveresp *w, size_t k, double omega, int rel, double complex *v,
                            double *e, char *err)
{
    double complex c = 0.0, fv = 0.0;
    size_t i, held = 0;
    double b = 0.0;
    int rc;

    memset(w->wt, 0, w->ns * sizeof *w->wt);
    for (i = w->start[k]; i < w->start[k + 1]; i++) {
        const term *t = &w->t[i];
        double complex ct = CMPLX(t->ck, omega * t->cc);

        if (t->kind == NODE_HELD) {
            w->wt[t->s] += ct;
            held = 1;
        }
        /* z = 1 at the driven node; in relative coordinates z = r + 1 at
         * every held mass, r = 0 at the driven node. */
        if (t->kind == NODE_DRIVEN || (rel && t->kind == NODE_HELD))
            c += ct;
    }
    if (held && (rc = tf_sparse_certify(w->sp, omega, w->wt, &fv, &b, err)) != TF_OK)
        return rc;
    *v = c + fv;
    *e = b * fmax(cabs(fv), DBL_MIN) + DBL_EPSILON * cabs(c);
    return TF_OK;
}

/*
 * Output k from the sparse outputs hs of the latest solve and their
 * derivatives dhs (rel: relative coordinates), uncertified: its value *v,
 * its derivative *dv = d/dw of the sum of the terms (ck + jw cc) z, z' = 0
 * at the driven node and z = r + 1 at a held mass in relative coordinates,
 * and *mag, the sum of the terms' moduli (|v| much below it is a
 * cancellation).
 */
static void coordinate_plain(const tf_driveresp *w, size_t k, double omega, int rel,
                             double complex *v, double complex *dv, double *mag)
{
    double complex s = 0.0, ds = 0.0;
    double a = 0.0;
    size_t i;

    for (i = w->start[k]; i < w->start[k + 1]; i++) {
        const term *t = &w->t[i];
        double complex ct = CMPLX(t->ck, omega * t->cc), dct = CMPLX(0.0, t->cc);

        if (t->kind == NODE_DRIVEN || (rel && t->kind == NODE_HELD)) {
            s += ct;
            ds += dct;
            a += cabs(ct);
        }
        if (t->kind == NODE_HELD) {
            double complex z = w->hs[t->s];

            s += ct * z;
            ds += dct * z + ct * w->dhs[t->s];
            a += cabs(ct * z);
        }
    }
    *v = s;
    *dv = ds;
    *mag = a;
}

/* Relative error of value v with absolute bound e (DBL_MIN as floor, as
 * the sparse certificate measures). */
static double relative(double complex v, double e)
{
    double a = cabs(v);

    return e / (a > DBL_MIN ? a : DBL_MIN);
}

/* The right-hand sides at omega: the driven links' forces on the held
 * body per unit support motion, (k_d + jw c_d) 1 (a force input: its unit
 * force), and those of the relative coordinates, w^2 M 1 less the undriven
 * links to the frame, which no support motion moves; with their
 * derivatives d/dw, j c_d and 2 w M 1 - j c_g, into dfa and dfa + n. */
static void rhs(tf_driveresp *w, double omega)
{
    const tf_model *h = w->hm;
    size_t i, n = h->n_mass;

    for (i = 0; i < n; i++) {
        w->fa[i] = CMPLX(w->kd[i], omega * w->cd[i]);
        w->fr[i] = CMPLX(omega * omega * h->mass[i].m - w->gk[i], -omega * w->gc[i]);
        w->dfa[i] = CMPLX(0.0, w->cd[i]);
        w->dfa[n + i] = CMPLX(2.0 * omega * h->mass[i].m, -w->gc[i]);
    }
}

/* Whether term-output k is a constant 1 (a force's reaction). */
static int is_unit(const tf_driveresp *w, size_t k)
{
    return k < w->d->p && w->d->unit[k];
}

/* The right-hand side of the coordinates rel (and its derivative with
 * deriv), then its solve at omega: a fresh factorisation (flags as
 * tf_sparse_eval_uncertified) for the absolute coordinates, the same
 * factors for the relative ones. */
static int coordinate_solve(tf_driveresp *w, double omega, int rel, int flags, int deriv, char *err)
{
    size_t nh = w->hm->n_mass;
    double complex *dh = deriv ? w->dhs : NULL;
    int rc;

    if (w->sp == NULL)
        return TF_OK; /* no held body (sparse_setup): no held term reads hs */
    if ((rc = tf_sparse_set_rhs(w->sp, rel ? w->fr : w->fa, err)) != TF_OK ||
        (deriv && (rc = tf_sparse_set_drhs(w->sp, w->dfa + (rel ? nh : 0), err)) != TF_OK))
        return rc;
    if (!rel)
        return tf_sparse_eval_uncertified(w->sp, omega, flags, w->hs, dh, err);
    return tf_sparse_resolve_uncertified(w->sp, omega, flags & TF_SPARSE_UNREFINED, w->hs, dh, err);
}

/* For a force: D_f = -w^2 m_f + (k_f + jw c_f) + the body's reaction h[p]
 * into w->dpoint (a force F moves its mass by F / D_f and the body with
 * it: apply_factors divides every output by it), the outputs' d ln / dw
 * less D_f's; D_f's relative error bound (from h[p]'s, bp) into *ed.  The
 * division waits for the factor: at high frequency an output per unit
 * force can be far below DBL_MIN where its acceleration or link force is
 * not (|D_f| ~ w^2 m_f), and a quotient rounded to a subnormal double
 * keeps too few bits for the factor to bring back. */
static void by_driving_point(tf_driveresp *w, double omega, double bp, double *ed)
{
    size_t p = w->d->p, k;
    double mf = w->d->model->mass[w->d->model->force].m;
    double complex c = CMPLX(w->gkf - omega * omega * mf, omega * w->gcf), dv = c + w->h[p];
    double complex ddv = CMPLX(-2.0 * omega * mf, w->gcf) + w->dl[p] * w->h[p];

    *ed = relative(dv, bp * cabs(w->h[p]) + DBL_EPSILON * (cabs(c) + cabs(dv)));
    w->dpoint = dv;
    for (k = 0; k < p; k++)
        if (!is_unit(w, k))
            w->dl[k] -= ddv / dv;
}

/*
 * One attempt at omega (flags: TF_SPARSE_REPIVOT or 0): each output per
 * unit motion of the held node, in absolute and in relative coordinates,
 * the one of smaller error bound kept (with deriv, its d ln / dw too);
 * for a force, each divided by D_f.  TF_OK when every output's bound is
 * within TF_SPARSE_ACCEPT, TF_ENUMERIC (no message; w->worst the output)
 * when one is not.
 */
static int attempt(tf_driveresp *w, double omega, int flags, int deriv, char *err)
{
    double *b = w->bound;
    size_t k;
    int rc;

    if ((rc = coordinate_solve(w, omega, 0, flags, deriv, err)) != TF_OK)
        return rc;
    for (k = 0; k < w->np; k++) {
        double complex pv, dv;
        double e, mag;

        w->h[k] = 1.0;
        w->dl[k] = 0.0;
        b[k] = 0.0;
        if (is_unit(w, k))
            continue;
        if ((rc = coordinate_value(w, k, omega, 0, &w->h[k], &e, err)) != TF_OK)
            return rc;
        b[k] = relative(w->h[k], e);
        if (deriv) {
            coordinate_plain(w, k, omega, 0, &pv, &dv, &mag);
            w->dl[k] = dv / w->h[k];
        }
    }
    if ((rc = coordinate_solve(w, omega, 1, 0, deriv, err)) != TF_OK)
        return rc;
    for (k = 0; k < w->np; k++) {
        double complex v, pv, dv;
        double e, br, mag;

        if (is_unit(w, k))
            continue;
        if ((rc = coordinate_value(w, k, omega, 1, &v, &e, err)) != TF_OK)
            return rc;
        br = relative(v, e);
        if (br < b[k] || !(b[k] <= b[k])) { /* NaN: the other one */
            w->h[k] = v;
            b[k] = br;
            if (deriv) {
                coordinate_plain(w, k, omega, 1, &pv, &dv, &mag);
                w->dl[k] = dv / v;
            }
        }
    }
    if (w->via_force) {
        double ed;

        by_driving_point(w, omega, b[w->d->p], &ed);
        for (k = 0; k < w->d->p; k++)
            if (!is_unit(w, k))
                b[k] += ed + DBL_EPSILON;
    }
    w->worst = 0;
    for (k = 0; k < w->d->p; k++)
        if (!(b[k] <= b[w->worst]))
            w->worst = k;
    return w->d->p > 0 && !(b[w->worst] <= TF_SPARSE_ACCEPT) ? TF_ENUMERIC : TF_OK;
}

/* The outputs' factors s^e (fk + s fc) over the driving point's D_f (1
 * for a motion) into h, as one quotient, and, with deriv, dl made d ln h_k
 * / d ln w. */
static void apply_factors(tf_driveresp *w, double omega, int deriv)
{
    size_t k;

    for (k = 0; k < w->d->p; k++) {
        if (w->d->unit[k])
            continue;
        w->h[k] *= factor_of(w, k, omega) / w->dpoint;
        if (deriv)
            w->dl[k] = omega * w->dl[k] + factor_dlog(w, k, omega);
    }
}

/*
 * The solve's values w->h that have no digit left, made NaN before any
 * factor multiplies them.  Below a double's normal range a value has
 * fewer significant bits the smaller it is (sparse.c), and a certificate
 * measured against DBL_MIN says nothing of them, while a factor above 1
 * would print its few bits as a normal number's seventeen (jw c of a 2
 * N s/m damper at 1e15 Hz is 1.3e16 N/m).  With ratio (an uncertified
 * estimate's sum of its terms' moduli over its value, per output), also
 * a value whose terms sum to 1 / eps of it or more: the rounding of the
 * terms is then all there is of it (a far mass at high frequency, whose
 * true value is below DBL_MIN).
 */
static void drop_digitless(tf_driveresp *w, const double *ratio)
{
    size_t k;

    for (k = 0; k < w->d->p; k++)
        if (!w->d->unit[k] &&
            (cabs(w->h[k]) < DBL_MIN || (ratio != NULL && !(ratio[k] * DBL_EPSILON < 1.0))))
            w->h[k] = NAN;
}

/* The certified values at omega into w->h (see driveresp.h), with deriv
 * their d ln h_k / d ln w into w->dl. */
static int certified(tf_driveresp *w, double omega, int deriv, char *err)
{
    char name[TF_OUTLEN];
    size_t k;
    int rc;

    w->r_omega = w->d_omega = w->g_omega = 0.0;
    rhs(w, omega);
    rc = attempt(w, omega, 0, deriv, err);
    if (rc == TF_ENUMERIC) /* the unpivoted factors may be what failed */
        rc = attempt(w, omega, TF_SPARSE_REPIVOT, deriv, err);
    if (rc == TF_ENUMERIC) {
        char bound[64];

        tf_model_out_name(w->d->model, &w->d->out[w->worst], name, sizeof name);
        /* A bound beyond the value itself: not one digit is known. */
        if (w->bound[w->worst] <= 1.0)
            snprintf(bound, sizeof bound, "error bound %.2g relative", w->bound[w->worst]);
        else
            snprintf(bound, sizeof bound, "error bound above the value itself");
        return tf_status_set(err, TF_ENUMERIC,
                             "frequency %.17g rad/s (%.17g Hz): the sparse solve cannot "
                             "guarantee output '%s' (%s, in absolute and in support-relative "
                             "coordinates): too close to a pole, or a cancellation beyond double "
                             "precision",
                             omega, omega / (2.0 * M_PI), name, bound);
    }
    if (rc != TF_OK)
        return rc;
    drop_digitless(w, NULL);
    apply_factors(w, omega, deriv);
    for (k = 0; k < w->d->p; k++) {
        /* Below a double's normal range: refused, never printed, or NaN
         * when marked. */
        if (!w->d->unit[k] && !(cabs(w->h[k]) >= DBL_MIN)) {
            if (w->mark_tiny) {
                w->h[k] = NAN;
                continue;
            }
            tf_model_out_name(w->d->model, &w->d->out[k], name, sizeof name);
            return tf_status_set(err, TF_ENUMERIC,
                                 "frequency %.17g rad/s (%.17g Hz): output '%s', or the solve's "
                                 "value it is made from, is below 1e-308 (-6150 dB), beyond the "
                                 "digits of a double (or a transmission zero on the frequency "
                                 "axis): no gain is printed",
                                 omega, omega / (2.0 * M_PI), name);
        }
    }
    w->r_omega = omega;
    w->d_omega = deriv ? omega : 0.0;
    return TF_OK;
}

void tf_driveresp_mark_tiny(tf_driveresp *w, int on)
{
    w->mark_tiny = on != 0;
}

void tf_driveresp_forget(tf_driveresp *w)
{
    w->r_omega = w->d_omega = w->g_omega = 0.0;
    tf_sparse_forget(w->sp);
}

int tf_driveresp_eval(tf_driveresp *w, double omega, double complex *h, char *err)
{
    int rc;

    if ((rc = certified(w, omega, 0, err)) != TF_OK)
        return rc;
    memcpy(h, w->h, w->d->p * sizeof *h);
    return TF_OK;
}

int tf_driveresp_eval_deriv(tf_driveresp *w, double omega, double complex *h, double complex *dlog,
                            char *err)
{
    int rc;

    /* The values are the certified ones; the slopes, which only steer a
     * search whose roots the values then check, are those of the same
     * solves' derivatives (not certified). */
    if (omega != w->d_omega && (rc = certified(w, omega, 1, err)) != TF_OK)
        return rc;
    memcpy(h, w->h, w->d->p * sizeof *h);
    memcpy(dlog, w->dl, w->d->p * sizeof *dlog);
    return TF_OK;
}

/*
 * The uncertified values and d ln h_k / d ln w at omega into w->h and
 * w->dl (flags: TF_SPARSE_UNREFINED or 0), for a search's grid and steps:
 * each output in the coordinates where its terms cancel less (the sum of
 * their moduli over the value's: a bound needs a solve per output, and
 * these values only steer a search whose kept values are certified).
 */
static int estimate(tf_driveresp *w, double omega, int flags, char *err)
{
    double *ratio = w->bound;
    size_t k;
    int rc, rel;

    w->r_omega = w->d_omega = w->g_omega = 0.0;
    rhs(w, omega);
    for (rel = 0; rel < 2; rel++) {
        if ((rc = coordinate_solve(w, omega, rel, flags, 1, err)) != TF_OK)
            return rc;
        for (k = 0; k < w->np; k++) {
            double complex v, dv;
            double mag, r;

            if (is_unit(w, k)) {
                w->h[k] = 1.0;
                w->dl[k] = 0.0;
                continue;
            }
            coordinate_plain(w, k, omega, rel, &v, &dv, &mag);
            r = mag / cabs(v);
            if (rel == 0 || r < ratio[k] || !(ratio[k] <= ratio[k])) {
                w->h[k] = v;
                w->dl[k] = dv / v;
                ratio[k] = r;
            }
        }
    }
    if (w->via_force) {
        double ed;

        by_driving_point(w, omega, 0.0, &ed);
    }
    drop_digitless(w, ratio);
    apply_factors(w, omega, 1);
    return TF_OK;
}

/* The gain of h (and its slope, the real part of dlog) as a tf_gain_fn
 * answers it; TF_ENUMERIC for a gain that is not a finite number of dB. */
static int gain_of(double complex h, double complex dlog, double omega, double *db, double *slope,
                   char *err)
{
    double a = cabs(h);

    if (!(a > 0.0) || !isfinite(a))
        return tf_status_set(err, TF_ENUMERIC,
                             "the response is %s at %.17g rad/s: its gain in dB is not finite",
                             a == 0.0 ? "exactly 0" : "not finite", omega);
    *db = 20.0 * log10(a);
    if (slope != NULL)
        *slope = creal(dlog);
    return TF_OK;
}

int tf_driveresp_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    tf_driveresp *w = ctx;
    int rc;

    /* One output is asked for, but the solve gives them all: the cost is
     * the same. */
    if (slope == NULL && omega != w->r_omega && (rc = certified(w, omega, 0, err)) != TF_OK)
        return rc;
    if (slope != NULL && omega != w->d_omega && (rc = certified(w, omega, 1, err)) != TF_OK)
        return rc;
    *db = 20.0 * log10(cabs(w->h[k]));
    if (slope != NULL)
        *slope = creal(w->dl[k]);
    return TF_OK;
}

int tf_driveresp_grid_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    tf_driveresp *w = ctx;
    int rc;

    if (omega != w->g_omega) {
        if ((rc = estimate(w, omega, TF_SPARSE_UNREFINED, err)) != TF_OK)
            return rc;
        w->g_omega = omega;
    }
    return gain_of(w->h[k], w->dl[k], omega, db, slope, err);
}

int tf_driveresp_step_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    tf_driveresp *w = ctx;
    int rc;

    if ((rc = estimate(w, omega, 0, err)) != TF_OK)
        return rc;
    return gain_of(w->h[k], w->dl[k], omega, db, slope, err);
}

int tf_driveresp_estimate(tf_driveresp *w, double omega, int rough, double complex *h,
                          double complex *dlog, char *err)
{
    int rc;

    if ((rc = estimate(w, omega, rough ? TF_SPARSE_UNREFINED : 0, err)) != TF_OK)
        return rc;
    memcpy(h, w->h, w->d->p * sizeof *h);
    memcpy(dlog, w->dl, w->d->p * sizeof *dlog);
    return TF_OK;
}

/* The exact zeros at 0 among z[0..n) (set exactly by tf_zpk_build). */
static size_t count_origin(const double complex *z, size_t n)
{
    size_t i, c = 0;

    for (i = 0; i < n; i++)
        c += z[i] == 0.0;
    return c;
}

/* The zeros of output k that are not at 0 into out; returns their count. */
static size_t nonzero_zeros(const tf_zpk *f, size_t k, double complex *out)
{
    const double complex *z = f->zero + k * f->n;
    size_t i, c = 0;

    for (i = 0; i < f->n_zero[k]; i++)
        if (z[i] != 0.0)
            out[c++] = z[i];
    return c;
}

/* The power of s output k has beyond its nonzero zeros over the held poles. */
static int origin_power(const tf_drive *d, const tf_zpk *f, size_t k, tf_quantity q)
{
    int e = tf_drive_power(d, k, q) + (int)count_origin(f->zero + k * f->n, f->n_zero[k]);

    if (d->motion)
        e -= (int)count_origin(f->zero + d->p * f->n, f->n_zero[d->p]);
    if (d->fc[k] > 0.0 && d->fk[k] == 0.0)
        e++; /* a damper alone: the factor c s */
    return e;
}

/* Output k's zeros and gain over the poles of z (n of them, extra at 0). */
static int drive_output(const tf_drive *d, const tf_zpk *f, size_t k, tf_quantity q, size_t extra,
                        tf_zpk *z, char *err)
{
    double complex *zk = z->zero + k * z->n;
    size_t nz = 0, i;
    int e;

    if (d->unit[k]) {
        /* y = u: the zeros are the poles. */
        memcpy(zk, z->pole, z->n * sizeof *zk);
        z->n_zero[k] = z->n;
        z->gain[k] = 1.0;
        z->reldeg[k] = 0;
        return TF_OK;
    }
    e = origin_power(d, f, k, q) + (int)extra;
    if (e < 0)
        return tf_status_set(err, TF_ENUMERIC, "output %zu: %d poles at 0 beyond the %zu shared",
                             k + 1, -e, extra);
    for (i = 0; i < (size_t)e; i++)
        zk[nz++] = 0.0;
    nz += nonzero_zeros(f, k, zk + nz);
    if (d->fc[k] > 0.0 && d->fk[k] > 0.0)
        zk[nz++] = -d->fk[k] / d->fc[k];
    if (nz > z->n)
        return tf_status_set(err, TF_ENUMERIC, "output %zu: more zeros (%zu) than poles (%zu)",
                             k + 1, nz, z->n);
    tf_zpk_sort_roots(zk, nz);
    z->n_zero[k] = nz;
    z->reldeg[k] = z->n - nz;
    z->gain[k] = f->gain[k] * (d->fc[k] > 0.0 ? d->fc[k] : d->fk[k]);
    if (d->motion)
        z->gain[k] /= f->gain[d->p];
    return TF_OK;
}

/* The held body's poles behind `extra` exact poles at 0, into z. */
static int drive_poles(const tf_drive *d, size_t extra, tf_zpk *z, char *err)
{
    size_t nh = d->hss->n;
    int rc;

    if ((rc = tf_zpk_poles(d->hss, z->pole + extra, err)) != TF_OK)
        return rc;
    memset(z->pole, 0, extra * sizeof *z->pole);
    z->n_zero_poles = d->hss->n_zero_poles + extra;
    z->n_floating = d->hss->n_floating + (extra == 2);
    z->undamped = tf_zpk_undamped(d->hss);
    (void)nh;
    return TF_OK;
}

int tf_drive_zpk(const tf_drive *d, tf_quantity q, tf_zpk **out, char *err)
{
    tf_zpk *f = NULL, *z = calloc(1, sizeof *z);
    size_t k, extra = 0, n;
    int rc;

    *out = NULL;
    if (z == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    /* A motion's poles are the held body's (drive_poles): the force
     * model's own, those of a free frame, are not needed. */
    rc = d->motion ? tf_zpk_build_zeros(d->fss, TF_DISP, &f, err)
                   : tf_zpk_build(d->fss, TF_DISP, &f, err);
    if (rc != TF_OK)
        goto fail;
    /* Enough shared poles at 0 for the output that needs most. */
    for (k = 0; k < d->p; k++) {
        int e = d->unit[k] ? 0 : origin_power(d, f, k, q);

        if (e < 0 && (size_t)-e > extra)
            extra = (size_t)-e;
    }
    n = d->hss->n + extra;
    z->n = n;
    z->p = d->p;
    z->quantity = q;
    z->pole = malloc(n * sizeof *z->pole);
    z->zero = malloc((d->p ? d->p : 1) * n * sizeof *z->zero);
    z->n_zero = malloc((d->p ? d->p : 1) * sizeof *z->n_zero);
    z->gain = malloc((d->p ? d->p : 1) * sizeof *z->gain);
    z->reldeg = malloc((d->p ? d->p : 1) * sizeof *z->reldeg);
    if (!z->pole || !z->zero || !z->n_zero || !z->gain || !z->reldeg) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto fail;
    }
    if (!d->motion) {
        /* A force: the force model is the held body. */
        memcpy(z->pole, f->pole, f->n * sizeof *z->pole);
        z->n_zero_poles = f->n_zero_poles;
        z->n_floating = f->n_floating;
        z->undamped = f->undamped;
    } else if ((rc = drive_poles(d, extra, z, err)) != TF_OK) {
        goto fail;
    }
    for (k = 0; k < d->p; k++)
        if ((rc = drive_output(d, f, k, q, extra, z, err)) != TF_OK)
            goto fail;
    tf_zpk_free(f);
    *out = z;
    return TF_OK;
fail:
    tf_zpk_free(f);
    tf_zpk_free(z);
    return rc;
}
