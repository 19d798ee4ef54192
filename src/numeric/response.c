/* response.c: apparent mass, impedance and transmissibility from the Hessenberg response. */
#include "tfgen/response.h"
#include "tfgen/drive.h"
#include "tfgen/driveresp.h"
#include "tfgen/freqresp.h"
#include "tfgen/peaks.h"
#include "tfgen/sparse.h"
#include "tfgen/ss.h"
#include "tfgen/status.h"
#include "tfgen/zpk.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct tf_response {
    tf_freqresp *fr;           /* outputs: the force mass first, then every other reached mass */
    tf_sparse *sp;             /* instead of fr (see tf_response_alloc): the same outputs */
    int large;                 /* TF_PEAKS_SPARSE_MIN masses or more (sloped()) */
    double complex *dh;        /* with sp: dH/dw of every output */
    size_t p;                  /* outputs of fr: the masses the force reaches */
    size_t *mass;              /* p mass indices, mass[0] = the force mass */
    double *m;                 /* p masses (kg) */
    double *gk, *gc;           /* p sums of the stiffness (N/m) and damping (N s/m) to ground */
    size_t nt;                 /* transmissibility targets */
    size_t *slot;              /* nt output slots of the targets */
    char (*tname)[TF_NAMELEN]; /* nt target names, for messages */
    double complex *h;         /* p displacement responses at the last frequency */
    double complex *h2;        /* slopes: G = c (jwI - A)^-2 b of every output, then H
                                  (tf_freqresp_eval_deriv on fr) */
    double h_omega;            /* the frequency h holds (0: none), so that every function at one
                                  frequency costs one solve */
    double h2_omega;           /* the same for h2 */
    double complex *dz;        /* zeros of the driving-point response H_f (NULL: unknown) */
    size_t n_dz;
    double complex *gv, *gdv; /* slopes: values and derivatives for tf_response_gain */
    double complex *wt;       /* with sp: p weights of a certified functional */
    int sp_src;               /* with sp: the cache whose solve sp holds (1 h, 2 h2, 0 none) */
    int h_rough, h2_rough;    /* with sp: h (h2) is of one unrefined solve (TF_SPARSE_UNREFINED) */
    double total;             /* sum of m[0..p) */
    char force_name[TF_NAMELEN];
    /* A motion input: the functions come straight from a drive of the
     * reaction and the targets' accelerations (drive.h): apparent mass =
     * reaction / a, impedance = reaction / v = jw reaction / a,
     * transmissibility = a_target / a.  fr and the arrays above are unused. */
    tf_drive *drv;
    tf_driveresp *dr;
    double complex *mv, *mdl; /* 1 + nt values and d ln / d ln w */
};

/* Whether the peak search takes uncertified gains and slopes on a grid
 * with detail from the poles (tf_peaks_find_columns) and certifies
 * the peaks it keeps: a large model's sparse solve (sp, or dr from
 * TF_PEAKS_SPARSE_MIN held masses), where a certificate at every search
 * frequency would cost more than the search. */
static int sloped(const tf_response *r)
{
    return (r->sp != NULL && r->large) ||
           (r->drv != NULL && r->drv->held->n_mass >= TF_PEAKS_SPARSE_MIN);
}

static const char *const kind_names[TF_RESP_KINDS] = {"apparent-mass", "body-apparent-mass",
                                                      "impedance", "transmissibility"};
static const char *const kind_stems[TF_RESP_KINDS] = {"apparent_mass", "body_apparent_mass",
                                                      "impedance", "transmissibility"};
static const char *const kind_units[TF_RESP_KINDS] = {"kg", "kg", "N s/m", "1"};

/* The body on a clamped force mass: the force mass removed, its links to
 * the rest made links to ground (its own links to ground drop out).  A
 * new model (tf_model_free), NULL without memory or other masses. */
static tf_model *clamped_body(const tf_model *m)
{
    tf_model *h = tf_model_copy(m);
    size_t i, n = 0, nl = 0, f = m->force;

    if (h == NULL || m->n_mass < 2) {
        tf_model_free(h);
        return NULL;
    }
    for (i = 0; i < m->n_mass; i++)
        if (i != f)
            h->mass[n++] = m->mass[i];
    h->n_mass = n;
    for (i = 0; i < m->n_link; i++) {
        tf_link l = m->link[i];

        if (l.a == f && l.b == TF_GROUND)
            continue;
        if (l.a == f || l.b == f) {
            l.a = l.a == f ? l.b : l.a;
            l.b = TF_GROUND;
        }
        l.a -= l.a > f ? 1 : 0;
        if (l.b != TF_GROUND)
            l.b -= l.b > f ? 1 : 0;
        h->link[nl++] = l;
    }
    h->n_link = nl;
    /* No input of its own: a force on its first mass lets its state
     * space be built (only A is used). */
    h->force = 0;
    h->n_output = 0;
    return h;
}

/* For a large model, the zeros of H_f as the poles of the clamped body
 * (the same numbers: H_f = 0 where the rest of the model, on a held force
 * mass, resonates), by one eigenvalue problem of 2n - 2 states instead of
 * the poles and then the zeros' generalized eigenvalue problem, the most
 * of tf_zpk_build's cost; TF_OK or any failure (the caller falls back). */
static int clamped_poles(const tf_model *m, tf_response *r)
{
    tf_model *h = clamped_body(m);
    tf_ss *ss = NULL;
    size_t zero = 0;
    char err[TF_ERRLEN], why[TF_ERRLEN];
    int rc = TF_ENOMEM, modal;

    if (h != NULL && (rc = tf_ss_build(h, &zero, 1, &ss, err)) == TF_OK) {
        /* The modal poles, or the dense path's as tf_zpk_poles gives them:
         * refined, none left rough. */
        if ((r->dz = malloc(ss->n * sizeof *r->dz)) == NULL)
            rc = TF_ENOMEM;
        else if ((rc = tf_zpk_poles_modal(h, ss, r->dz, &modal, why, err)) == TF_OK &&
                 why[0] != '\0')
            rc = TF_ENUMERIC;
        if (rc == TF_OK)
            r->n_dz = ss->n;
        if (rc != TF_OK) {
            free(r->dz);
            r->dz = NULL;
        }
    }
    tf_ss_free(ss);
    tf_model_free(h);
    return rc;
}

/* The zeros of H_f, where the response functions have their poles (the
 * resonances of the body on a clamped force mass); NULL when they cannot be
 * computed, which only costs the peak search its grid detail. */
static void driving_point_zeros(const tf_model *m, tf_response *r)
{
    tf_ss *ss = NULL;
    tf_zpk *z = NULL;
    char err[TF_ERRLEN];

    if (m->n_mass >= TF_PEAKS_SPARSE_MIN && clamped_poles(m, r) == TF_OK)
        return;
    if (tf_ss_build(m, &m->force, 1, &ss, err) == TF_OK &&
        tf_zpk_build(ss, TF_DISP, &z, err) == TF_OK && z->n_zero[0] > 0 &&
        (r->dz = malloc(z->n_zero[0] * sizeof *r->dz)) != NULL) {
        memcpy(r->dz, z->zero, z->n_zero[0] * sizeof *r->dz);
        r->n_dz = z->n_zero[0];
    }
    tf_zpk_free(z);
    tf_ss_free(ss);
}

/* The masses the force reaches into r->mass, the force mass first, and each
 * one's output slot into slot_of (-1 where not reached). */
static void reached_masses(const tf_model *m, const unsigned char *reach, tf_response *r,
                           size_t *slot_of)
{
    size_t i, k;

    r->mass[r->p++] = m->force;
    for (i = 0; i < m->n_mass; i++)
        if (reach[i] && i != m->force)
            r->mass[r->p++] = i;
    for (i = 0; i < m->n_mass; i++)
        slot_of[i] = (size_t)-1;
    for (k = 0; k < r->p; k++)
        slot_of[r->mass[k]] = k;
}

/* The output slot of each transmissibility target into r->slot; refuses a
 * target the force does not reach. */
static int target_slots(const tf_model *m, const size_t *target, size_t nt, const size_t *slot_of,
                        tf_response *r, char *err)
{
    size_t k;

    for (k = 0; k < nt; k++) {
        if (target[k] >= m->n_mass) {
            return tf_status_set(err, TF_EINPUT, "transmissibility target %zu out of range",
                                 target[k]);
        }
        if (slot_of[target[k]] == (size_t)-1) {
            return tf_status_set(err, TF_EINPUT,
                                 "transmissibility to '%s': not joined to the force mass '%s' by "
                                 "any link",
                                 m->mass[target[k]].name, r->force_name);
        }
        r->slot[k] = slot_of[target[k]];
        snprintf(r->tname[k], sizeof r->tname[k], "%s", m->mass[target[k]].name);
    }
    return TF_OK;
}

/* The reached masses, their total and the stiffness and damping of their
 * links to ground into r. */
static void masses_to_ground(const tf_model *m, const size_t *slot_of, tf_response *r)
{
    size_t i, k;

    for (k = 0; k < r->p; k++) {
        r->m[k] = m->mass[r->mass[k]].m;
        r->total += r->m[k];
    }
    for (i = 0; i < m->n_link; i++) {
        size_t s = slot_of[m->link[i].a];

        if (m->link[i].b != TF_GROUND || s == (size_t)-1)
            continue;
        r->gk[s] += tf_model_link_k(m, i);
        r->gc[s] += tf_model_link_c(m, i);
    }
}

/* The functions of a motion input from a drive of the reaction and the
 * targets; the held body's poles, where they peak, as the grid's detail. */
static int motion_alloc(const tf_model *m, const size_t *target, size_t nt, tf_response *r,
                        char *err)
{
    tf_out *out = calloc(nt + 1, sizeof *out);
    size_t k;
    int rc;

    if (out == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    tf_model_input_name(m, r->force_name, sizeof r->force_name);
    out[0].kind = TF_OUT_REACTION;
    for (k = 0; k < nt; k++) {
        out[k + 1].kind = TF_OUT_MASS;
        out[k + 1].a = target[k];
    }
    r->nt = nt;
    r->mv = malloc((nt + 1) * sizeof *r->mv);
    r->mdl = malloc((nt + 1) * sizeof *r->mdl);
    r->gv = malloc((nt > 1 ? nt : 1) * sizeof *r->gv);
    r->gdv = malloc((nt > 1 ? nt : 1) * sizeof *r->gdv);
    r->tname = calloc(nt ? nt : 1, sizeof *r->tname);
    for (k = 0; r->tname != NULL && k < nt; k++)
        snprintf(r->tname[k], sizeof r->tname[k], "%s", m->mass[target[k]].name);
    if (r->mv == NULL || r->mdl == NULL || r->gv == NULL || r->gdv == NULL || r->tname == NULL)
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
    else if ((rc = tf_drive_build(m, out, nt + 1, &r->drv, err)) == TF_OK &&
             (rc = tf_driveresp_alloc(r->drv, TF_ACC, &r->dr, err)) == TF_OK &&
             (r->dz = malloc(r->drv->hss->n * sizeof *r->dz)) != NULL) {
        /* The poles alone: tf_zpk_build would also find the zeros, the
         * most of its cost on a large body, for nothing read here. */
        char perr[TF_ERRLEN];

        if (tf_zpk_poles(r->drv->hss, r->dz, perr) == TF_OK) {
            r->n_dz = r->drv->hss->n;
        } else {
            free(r->dz);
            r->dz = NULL;
        }
    }
    /* Values below 1e-308 come back NaN, for a table's empty cells and
     * for the outputs a kind does not read (motion_compute). */
    if (r->dr != NULL)
        tf_driveresp_mark_tiny(r->dr, 1);
    for (k = 0; r->drv != NULL && k < r->drv->held->n_mass; k++)
        r->total += r->drv->held->mass[k].m;
    free(out);
    return rc;
}

int tf_response_alloc(const tf_model *m, const size_t *target, size_t nt, int slopes,
                      tf_response **out, char *err)
{
    tf_response *r = calloc(1, sizeof *r);
    unsigned char *reach = malloc(m->n_mass);
    size_t *slot_of = malloc(m->n_mass * sizeof *slot_of);
    tf_ss *ss = NULL;
    int rc = TF_OK;

    *out = NULL;
    if (r == NULL || reach == NULL || slot_of == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if (m->input == TF_INPUT_MOTION) {
        rc = motion_alloc(m, target, nt, r, err);
        goto done;
    }
    snprintf(r->force_name, sizeof r->force_name, "%s", m->mass[m->force].name);
    tf_model_reach(m, m->force, reach);
    r->mass = malloc(m->n_mass * sizeof *r->mass);
    r->slot = malloc((nt ? nt : 1) * sizeof *r->slot);
    r->tname = calloc(nt ? nt : 1, sizeof *r->tname);
    if (r->mass == NULL || r->slot == NULL || r->tname == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    reached_masses(m, reach, r, slot_of);
    if ((rc = target_slots(m, target, nt, slot_of, r, err)) != TF_OK)
        goto done;
    r->nt = nt;
    r->m = malloc(r->p * sizeof *r->m);
    r->gk = calloc(r->p, sizeof *r->gk);
    r->gc = calloc(r->p, sizeof *r->gc);
    r->h = malloc(r->p * sizeof *r->h);
    if (r->m == NULL || r->gk == NULL || r->gc == NULL || r->h == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    masses_to_ground(m, slot_of, r);
    /* The sparse solve, whose values are certified, but for a small
     * floating model: the Hessenberg solve's refinement forms its residual
     * from A's assembled entries, where a stiff link rounds away a soft
     * one beside it (a 4-mass model's transmissibility came out 9.5e-4
     * relative off at 1e-6 Hz), while on a floating body it deflates the
     * rigid-body modes exactly, where the sparse solve refuses frequencies
     * far below the lowest elastic mode (the paper's model at 1e-9 Hz).  A
     * large model's solve is also O(links) against O(n^2) and an O(n^3)
     * setup. */
    r->large = m->n_mass >= TF_PEAKS_SPARSE_MIN;
    if (r->large || tf_model_floating_parts(m) == 0) {
        if ((rc = tf_sparse_alloc(m, r->mass, r->p, &r->sp, err)) != TF_OK)
            goto done;
        r->dh = malloc(r->p * sizeof *r->dh);
        r->wt = malloc(r->p * sizeof *r->wt);
        if (r->dh == NULL || r->wt == NULL) {
            rc = tf_status_set(err, TF_ENOMEM, "out of memory");
            goto done;
        }
    } else if ((rc = tf_ss_build(m, r->mass, r->p, &ss, err)) != TF_OK ||
               (rc = tf_freqresp_alloc(ss, TF_FREQ_HESS, &r->fr, err)) != TF_OK) {
        goto done;
    }
    if (slopes) {
        r->h2 = malloc(2 * r->p * sizeof *r->h2);
        r->gv = malloc((nt > 1 ? nt : 1) * sizeof *r->gv);
        r->gdv = malloc((nt > 1 ? nt : 1) * sizeof *r->gdv);
        if (r->h2 == NULL || r->gv == NULL || r->gdv == NULL) {
            rc = tf_status_set(err, TF_ENOMEM, "out of memory");
            goto done;
        }
        driving_point_zeros(m, r);
    }
done:
    tf_ss_free(ss);
    free(reach);
    free(slot_of);
    if (rc != TF_OK) {
        tf_response_free(r);
        return rc;
    }
    *out = r;
    return TF_OK;
}

void tf_response_free(tf_response *r)
{
    if (r == NULL)
        return;
    tf_driveresp_free(r->dr);
    tf_drive_free(r->drv);
    free(r->mv);
    free(r->mdl);
    tf_freqresp_free(r->fr);
    tf_sparse_free(r->sp);
    free(r->dh);
    free(r->wt);
    free(r->h2);
    free(r->gv);
    free(r->gdv);
    free(r->dz);
    free(r->mass);
    free(r->m);
    free(r->gk);
    free(r->gc);
    free(r->slot);
    free(r->tname);
    free(r->h);
    free(r);
}

size_t tf_response_count(const tf_response *r, tf_response_kind kind)
{
    return kind == TF_RESP_TRANSMISSIBILITY ? r->nt : 1;
}

double tf_response_total_mass(const tf_response *r)
{
    return r->total;
}

/* Points *h at the displacement responses of every reached mass at omega
 * (with deriv, those of tf_freqresp_eval_deriv and *dhf = H_f'), solving only
 * when the cache holds another frequency or, with fresh, when the sparse
 * workspace holds another solve (a certificate is of its latest solve).
 * The sparse solve is not certified here (see certify()); repivot solves
 * afresh, with new pivots, and rough asks for one unrefined solve (and
 * with deriv one for the derivative, tf_sparse_eval_uncertified), which no
 * other request takes from the cache. */
static int displacements(tf_response *r, double omega, int deriv, int fresh, int repivot, int rough,
                         const double complex **h, double complex *dhf, char *err)
{
    size_t p = r->p;
    int rc;

    if (repivot && r->sp != NULL) {
        r->h_omega = r->h2_omega = 0.0;
        r->sp_src = 0;
    }
    if (deriv) {
        if (r->h2 == NULL)
            return tf_status_set(err, TF_EINPUT, "response workspace allocated without slopes");
        if (omega != r->h2_omega || (r->h2_rough && !rough) ||
            (fresh && r->sp != NULL && r->sp_src != 2)) {
            r->h2_omega = 0.0;
            if (r->sp != NULL) {
                int flags = (repivot ? TF_SPARSE_REPIVOT : 0) | (rough ? TF_SPARSE_UNREFINED : 0);
                size_t k;

                r->sp_src = 0;
                if ((rc = tf_sparse_eval_uncertified(r->sp, omega, flags, r->h2 + p, r->dh, err)) !=
                    TF_OK)
                    return rc;
                r->sp_src = 2;
                r->h2_rough = rough;
                for (k = 0; k < p; k++) /* G = c (jwI - A)^-2 b = j dH/dw */
                    r->h2[k] = CMPLX(-cimag(r->dh[k]), creal(r->dh[k]));
            } else if ((rc = tf_freqresp_eval_deriv(r->fr, omega, r->h2 + p, r->h2, err)) !=
                       TF_OK) {
                return rc;
            }
            r->h2_omega = omega;
        }
        *h = r->h2 + p;
        *dhf = CMPLX(cimag(r->h2[0]), -creal(r->h2[0])); /* -j G_f */
    } else {
        if (omega != r->h_omega || (r->h_rough && !rough) ||
            (fresh && r->sp != NULL && r->sp_src != 1)) {
            r->h_omega = 0.0;
            if (r->sp != NULL) {
                int flags = (repivot ? TF_SPARSE_REPIVOT : 0) | (rough ? TF_SPARSE_UNREFINED : 0);

                r->sp_src = 0;
                if ((rc = tf_sparse_eval_uncertified(r->sp, omega, flags, r->h, NULL, err)) !=
                    TF_OK)
                    return rc;
                r->sp_src = 1;
                r->h_rough = rough;
            } else if ((rc = tf_freqresp_eval(r->fr, omega, r->h, err)) != TF_OK) {
                return rc;
            }
            r->h_omega = omega;
        }
        *h = r->h;
    }
    return TF_OK;
}

/* The transmissibilities H_t / H_f into v and, when dv is not NULL, their
 * derivatives into dv. */
static void transmissibility(const tf_response *r, const double complex *h, double complex hf,
                             double complex dhf, double complex *v, double complex *dv)
{
    size_t k;

    for (k = 0; k < r->nt; k++) {
        size_t q = r->slot[k];

        v[k] = h[q] / hf;
        if (dv)
            dv[k] = (CMPLX(cimag(r->h2[q]), -creal(r->h2[q])) - v[k] * dhf) / hf;
    }
}

/* The apparent mass, the body's apparent mass or the impedance (kind) into
 * v[0] and, when dv is not NULL, its derivative into dv[0]. */
static void apparent(const tf_response *r, double omega, tf_response_kind kind,
                     const double complex *h, double complex hf, double complex dhf,
                     double complex *v, double complex *dv)
{
    const double w2 = omega * omega;
    double complex s, ds, mb, dmb, am, dam;
    size_t k, p = r->p;

    /* Mb = S / H_f with S = sum over the body of c_i H_i, c_i = m_i -
     * g_i / w^2; then M = m_f - g_f / w^2 + Mb (Newton for the force
     * mass) and Z = jw M.  Not M = -1 / (w^2 H_f): see response.h. */
    s = ds = 0.0;
    for (k = 1; k < p; k++) {
        double complex c = CMPLX(r->m[k] - r->gk[k] / w2, -r->gc[k] / omega);

        s += c * h[k];
        if (dv) {
            double complex dc = CMPLX(2.0 * r->gk[k] / (w2 * omega), r->gc[k] / w2);
            double complex dh = CMPLX(cimag(r->h2[k]), -creal(r->h2[k]));

            ds += dc * h[k] + c * dh;
        }
    }
    mb = s / hf;
    dmb = dv ? (ds - mb * dhf) / hf : 0.0;
    am = CMPLX(r->m[0] - r->gk[0] / w2, -r->gc[0] / omega) + mb;
    dam = CMPLX(2.0 * r->gk[0] / (w2 * omega), r->gc[0] / w2) + dmb;
    switch (kind) {
    case TF_RESP_BODY_APPARENT_MASS:
        v[0] = mb;
        if (dv)
            dv[0] = dmb;
        break;
    case TF_RESP_IMPEDANCE:
        v[0] = CMPLX(0.0, omega) * am;
        if (dv)
            dv[0] = CMPLX(0.0, 1.0) * am + CMPLX(0.0, omega) * dam;
        break;
    default:
        v[0] = am;
        if (dv)
            dv[0] = dam;
        break;
    }
}

/* "transmissibility to 'NAME'" for target k of kind, or the kind's name,
 * into buf: what a message says the value is. */
static const char *value_name(const tf_response *r, tf_response_kind kind, size_t k, char *buf,
                              size_t len)
{
    if (kind != TF_RESP_TRANSMISSIBILITY)
        return kind_names[kind];
    snprintf(buf, len, "%s to '%s'", kind_names[kind], r->tname[k]);
    return buf;
}

/* Which of compute()'s values the sparse solve certifies: none (a root
 * finder's, which only needs the slope's sign; CERT_GRID: a search grid's,
 * which only picks where to refine, from one unrefined solve), value ck
 * alone, or all. */
typedef enum { CERT_GRID, CERT_NONE, CERT_ONE, CERT_ALL, CERT_TABLE } cert_mode;

/* compute() for a motion input: the drive's values, dR/dw = R (d ln R /
 * d ln w) / w.  A value below 1e-308 (the drive marks it NaN, see
 * tf_driveresp_mark_tiny) is refused where it would be certified
 * (CERT_ONE, CERT_ALL), as certify() does for a force, and otherwise left
 * NaN: a table's empty cell.  A sloped search's values (CERT_GRID,
 * CERT_NONE) are the drive's uncertified estimates with their slopes, as a
 * force's sparse search takes them; the search grid leaves out what is
 * below 1e-308 (grid_table). */
static int motion_compute(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                          double complex *dv, cert_mode mode, char *err)
{
    size_t k, n = tf_response_count(r, kind), at = kind == TF_RESP_TRANSMISSIBILITY ? 1 : 0;
    int certified = mode == CERT_ONE || mode == CERT_ALL;
    char what[TF_NAMELEN + 40];
    int rc;

    if (kind == TF_RESP_BODY_APPARENT_MASS)
        return tf_status_set(err, TF_EINPUT,
                             "with a motion input (%s) the driven node is no degree of freedom: "
                             "the apparent mass is the body's",
                             r->force_name);
    if (sloped(r) && (mode == CERT_GRID || mode == CERT_NONE))
        rc = tf_driveresp_estimate(r->dr, omega, mode == CERT_GRID, r->mv, r->mdl, err);
    else if (dv != NULL)
        rc = tf_driveresp_eval_deriv(r->dr, omega, r->mv, r->mdl, err);
    else
        rc = tf_driveresp_eval(r->dr, omega, r->mv, err);
    if (rc != TF_OK)
        return rc;
    for (k = 0; k < n; k++) {
        double complex f = kind == TF_RESP_IMPEDANCE ? CMPLX(0.0, omega) : 1.0;

        if (isnan(creal(r->mv[at + k])) && certified)
            return tf_status_set(err, TF_ENUMERIC,
                                 "the %s at %.17g Hz is below 1e-308 (-6150 dB), beyond the "
                                 "digits of a double: no value is printed",
                                 value_name(r, kind, k, what, sizeof what), omega / (2.0 * M_PI));
        v[k] = f * r->mv[at + k];
        if (dv)
            dv[k] = v[k] * (r->mdl[at + k] + (kind == TF_RESP_IMPEDANCE ? 1.0 : 0.0)) / omega;
    }
    return TF_OK;
}

/* A certified functional of the latest sparse solve: the output slot q
 * alone (q < p), or with q = p the body's sum S of apparent(). */
static int functional(tf_response *r, double omega, size_t q, double complex *val, double *bound,
                      char *err)
{
    const double w2 = omega * omega;
    size_t k;

    memset(r->wt, 0, r->p * sizeof *r->wt);
    if (q < r->p)
        r->wt[q] = 1.0;
    else
        for (k = 1; k < r->p; k++)
            r->wt[k] = CMPLX(r->m[k] - r->gk[k] / w2, -r->gc[k] / omega);
    return tf_sparse_certify(r->sp, omega, r->wt, val, bound, err);
}

/*
 * Certifies values v of kind at omega (CERT_ALL: all, CERT_ONE: value ck)
 * from the sparse solve they came from.  Only the responses a value is
 * made of are bounded (tf_sparse_certify: one solve each), H_f and H_t or
 * the body's sum S, not every reached mass; to first order a ratio's
 * relative error is the sum of its parts', and M = m_f - g_f / w^2 + S / H_f
 * has that of S / H_f scaled by |S / H_f| / |M|.  TF_ENUMERIC when a bound
 * is above TF_SPARSE_ACCEPT, as for a response the solve cannot guarantee.
 */
static int certify(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                   cert_mode mode, size_t ck, int *uncertain, char *err)
{
    size_t k, lo = mode == CERT_ONE ? ck : 0;
    size_t hi = mode == CERT_ONE ? ck + 1 : tf_response_count(r, kind);
    double complex hf, val;
    double bf, b = 0.0, bound;
    char what[TF_NAMELEN + 40];
    int rc;

    if ((rc = functional(r, omega, 0, &hf, &bf, err)) != TF_OK)
        return rc;
    for (k = lo; k < hi; k++) {
        if (kind == TF_RESP_TRANSMISSIBILITY) {
            if (r->slot[k] == 0) /* to the force mass: H_f / H_f = 1 */
                continue;
            rc = functional(r, omega, r->slot[k], &val, &b, err);
            bound = b + bf;
        } else {
            rc = functional(r, omega, r->p, &val, &b, err);
            bound = b + bf;
            if (kind != TF_RESP_BODY_APPARENT_MASS)
                bound *= cabs(val / hf) / (cabs(v[0]) / (kind == TF_RESP_IMPEDANCE ? omega : 1.0));
        }
        if (rc != TF_OK)
            return rc;
        /* A response below a double's normal range has lost significant
         * bits (sparse.c): the ratio made of it is refused, or in a
         * table (CERT_TABLE) left as an empty cell, NaN. */
        if (kind == TF_RESP_TRANSMISSIBILITY &&
            !(val == 0.0 && !tf_sparse_reaches(r->sp, r->slot[k])) &&
            (cabs(val) < DBL_MIN || cabs(v[k]) < DBL_MIN)) {
            if (mode == CERT_TABLE) {
                v[k] = NAN;
                continue;
            }
            *uncertain = 1;
            return tf_status_set(err, TF_ENUMERIC,
                                 "the transmissibility to '%s' at %.17g Hz: it or its response is "
                                 "below 1e-308 (-6150 dB), beyond the digits of a double: no value "
                                 "is printed",
                                 r->tname[k], omega / (2.0 * M_PI));
        }
        if (!(bound <= TF_SPARSE_ACCEPT)) {
            *uncertain = 1;
            return tf_status_set(err, TF_ENUMERIC,
                                 "the sparse solve cannot guarantee the %s at %.17g Hz (error "
                                 "bound %.2g relative): too close to a pole of the model",
                                 value_name(r, kind, k, what, sizeof what), omega / (2.0 * M_PI),
                                 bound);
        }
    }
    return TF_OK;
}

/* One pass of compute(), the sparse solve repivoted or not; *uncertain
 * is set when the certificate (not the evaluation) failed. */
static int compute_pass(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                        double complex *dv, cert_mode mode, size_t ck, int repivot, int *uncertain,
                        char *err)
{
    const double complex *h = NULL;
    double complex hf, dhf = 0.0;
    size_t k, p = r->p;
    int rc;

    /* Before the cache test: 0 also marks an empty cache. */
    if (!(omega > 0.0) || !isfinite(omega))
        return tf_status_set(err, TF_EINPUT, "frequency %g rad/s: frequencies must be > 0", omega);
    if (r->drv != NULL)
        return motion_compute(r, omega, kind, v, dv, mode, err);
    if (kind == TF_RESP_BODY_APPARENT_MASS && p == 1)
        return tf_status_set(err, TF_EINPUT,
                             "the force mass '%s' has no link to another mass: the body's "
                             "apparent mass is identically 0",
                             r->force_name);
    /* One unrefined solve for a grid value of the sloped search alone: the
     * other search takes refined gains on its grid, as it did from the
     * Hessenberg solve. */
    if ((rc = displacements(r, omega, dv != NULL, mode > CERT_NONE, repivot,
                            mode == CERT_GRID && sloped(r), &h, &dhf, err)) != TF_OK)
        return rc;
    hf = h[0];
    if (hf == 0.0)
        return tf_status_set(err, TF_ENUMERIC,
                             "%.17g Hz is a zero of the driving-point response of '%s': the "
                             "response functions are unbounded there",
                             omega / (2.0 * M_PI), r->force_name);
    if (kind == TF_RESP_TRANSMISSIBILITY)
        transmissibility(r, h, hf, dhf, v, dv);
    else
        apparent(r, omega, kind, h, hf, dhf, v, dv);
    for (k = 0; k < tf_response_count(r, kind); k++)
        if (!isfinite(creal(v[k])) || !isfinite(cimag(v[k])) ||
            (dv && (!isfinite(creal(dv[k])) || !isfinite(cimag(dv[k])))))
            return tf_status_set(err, TF_ENUMERIC,
                                 "the %s is not finite at %.17g Hz (a zero of the "
                                 "driving-point response of '%s')",
                                 kind_names[kind], omega / (2.0 * M_PI), r->force_name);
    if (r->sp != NULL && mode > CERT_NONE)
        return certify(r, omega, kind, v, mode, ck, uncertain, err);
    return TF_OK;
}

/* Evaluates kind at w into v and, when dv is not NULL, dR/dw into dv: the
 * responses H_i (and H_i' = -j G_i) of every reached mass come from one
 * Hessenberg or sparse solve, the functions from the formulas of
 * response.h; mode says which values a sparse solve certifies.  A
 * certificate that fails on unpivoted factors gets a second solve with
 * pivoting, as tf_sparse_eval gives its own. */
static int compute(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                   double complex *dv, cert_mode mode, size_t ck, char *err)
{
    int uncertain = 0;
    int rc = compute_pass(r, omega, kind, v, dv, mode, ck, 0, &uncertain, err);

    if (rc == TF_ENUMERIC && uncertain)
        rc = compute_pass(r, omega, kind, v, dv, mode, ck, 1, &uncertain, err);
    return rc;
}

int tf_response_eval(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                     char *err)
{
    return compute(r, omega, kind, v, NULL, CERT_ALL, 0, err);
}

int tf_response_eval_deriv(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                           double complex *dv, char *err)
{
    return compute(r, omega, kind, v, dv, CERT_ALL, 0, err);
}

/* tf_response_gain, its value certified by mode (CERT_ONE or CERT_NONE). */
static int gain(void *ctx, size_t k, double omega, double *db, double *slope, cert_mode mode,
                char *err)
{
    tf_response_gain_ctx *g = ctx;
    tf_response *r = g->r;
    double complex *v = r->gv, *dv = r->gdv;
    int rc;

    if (k >= tf_response_count(r, g->kind))
        return tf_status_set(err, TF_EINPUT, "response function %zu out of range", k);
    /* slope NULL: the gain alone, by the plain solve (half the work). */
    if ((rc = compute(r, omega, g->kind, v, slope ? dv : NULL, mode, k, err)) != TF_OK)
        return rc;
    if (v[k] == 0.0)
        return tf_status_set(err, TF_ENUMERIC, "the %s is exactly 0 at %.17g Hz",
                             kind_names[g->kind], omega / (2.0 * M_PI));
    *db = 20.0 * log10(cabs(v[k]));
    if (slope)
        *slope = omega * creal(dv[k] / v[k]);
    return TF_OK;
}

int tf_response_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    return gain(ctx, k, omega, db, slope, CERT_ONE, err);
}

const char *tf_response_name(tf_response_kind kind)
{
    return kind_names[kind];
}

const char *tf_response_stem(tf_response_kind kind)
{
    return kind_stems[kind];
}

const char *tf_response_unit(tf_response_kind kind)
{
    return kind_units[kind];
}

int tf_response_parse(const char *name, tf_response_kind *kind)
{
    size_t i;

    for (i = 0; i < TF_RESP_KINDS; i++)
        if (strcmp(name, kind_names[i]) == 0) {
            *kind = (tf_response_kind)i;
            return TF_OK;
        }
    return TF_EINPUT;
}

int tf_response_parse_list(const char *list, tf_response_kind *kind, size_t *n, char *err)
{
    const char *s = list;
    size_t i;

    *n = 0;
    for (;;) {
        const char *e = strchr(s, ',');
        size_t len = e ? (size_t)(e - s) : strlen(s);
        char name[32];
        tf_response_kind k;

        if (len == 0 || len >= sizeof name)
            goto bad;
        memcpy(name, s, len);
        name[len] = '\0';
        if (tf_response_parse(name, &k) != TF_OK)
            goto bad;
        for (i = 0; i < *n; i++)
            if (kind[i] == k)
                return tf_status_set(err, TF_EINPUT, "'%s' listed twice", name);
        kind[(*n)++] = k;
        if (e == NULL)
            return TF_OK;
        s = e + 1;
    }
bad:
    return tf_status_set(err, TF_EINPUT,
                         "expected a comma-separated list of apparent-mass, "
                         "body-apparent-mass, impedance, transmissibility; got '%s'",
                         list);
}

/* A zero of H_f with damping -Re z / Im z below this is undamped to
 * working precision (eig's rounding for |A| / |z| up to 1e6, as peaks.c's
 * DETAIL_MIN_DELTA): every response function has a pole on the axis
 * there, so its peak is unbounded, not the huge finite number the search
 * would converge to. */
#define UNDAMPED_ZERO_TOL 1e-10

/* The frequency (rad/s) of undamped zero i of H_f (UNDAMPED_ZERO_TOL),
 * or 0 when zero i is damped or of negative frequency. */
static double undamped_at(const tf_response *r, size_t i)
{
    double complex z = r->dz[i];

    return cimag(z) > 0.0 && -creal(z) <= UNDAMPED_ZERO_TOL * cimag(z) ? cimag(z) : 0.0;
}

/* TF_ENUMERIC when an undamped zero of H_f lies in [w0, w1]: kind is
 * unbounded there. */
static int undamped_zero(const tf_response *r, tf_response_kind kind, double w0, double w1,
                         char *err)
{
    size_t i;

    for (i = 0; i < r->n_dz; i++) {
        double wz = undamped_at(r, i);

        if (wz >= w0 && wz <= w1)
            return tf_status_set(err, TF_ENUMERIC,
                                 "the %s is unbounded at %.9g Hz: the driving-point response of "
                                 "'%s' has an undamped zero there (a mode of the rest of the "
                                 "model, with '%s' held fixed, without damping)",
                                 kind_names[kind], wz / (2.0 * M_PI), r->force_name, r->force_name);
    }
    return TF_OK;
}

/* The search grid: w with detail around the zeros of H_f (a new array). */
static int search_grid(const tf_response *r, const double *w, size_t nw, double **wd, size_t *nwd,
                       char *err)
{
    /* The sparse search has the grid's slopes (all_peaks): its detail
     * may be the coarser one they make safe. */
    if (r->n_dz > 0 && sloped(r))
        return tf_peaks_grid_detail_sloped(r->dz, r->n_dz, w, nw, wd, nwd, err);
    if (r->n_dz > 0)
        return tf_peaks_grid_detail(r->dz, r->n_dz, w, nw, wd, nwd, err);
    if ((*wd = malloc((nw ? nw : 1) * sizeof **wd)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    memcpy(*wd, w, nw * sizeof *w);
    *nwd = nw;
    return TF_OK;
}

int tf_response_peaks(tf_response *r, tf_response_kind kind, size_t k, const double *w, size_t nw,
                      tf_peak **out, size_t *npeak, char *err)
{
    tf_response_gain_ctx g;
    double *wd = NULL;
    size_t nwd = 0;
    int rc;

    *out = NULL;
    *npeak = 0;
    g.r = r;
    g.kind = kind;
    if (nw > 0 && (rc = undamped_zero(r, kind, w[0], w[nw - 1], err)) != TF_OK)
        return rc;
    if ((rc = search_grid(r, w, nw, &wd, &nwd, err)) != TF_OK)
        return rc;
    rc = tf_peaks_find(tf_response_gain, &g, k, wd, nwd, out, npeak, err);
    free(wd);
    return rc;
}

/* The columns of the kinds kind[0..nkind): every (kind, index) pair, with
 * its stem ("apparent_mass", "transmissibility_head"); a new array. */
static tf_response_col *value_cols(const tf_model *m, const size_t *target, size_t nt,
                                   const tf_response_kind *kind, size_t nkind, size_t *nval)
{
    size_t i, k, n = 0, total = 0;
    tf_response_col *v;

    for (i = 0; i < nkind; i++)
        total += kind[i] == TF_RESP_TRANSMISSIBILITY ? nt : 1;
    v = calloc(total ? total : 1, sizeof *v);
    if (v == NULL)
        return NULL;
    for (i = 0; i < nkind; i++) {
        size_t count = kind[i] == TF_RESP_TRANSMISSIBILITY ? nt : 1;

        for (k = 0; k < count; k++, n++) {
            v[n].kind = kind[i];
            v[n].k = k;
            if (kind[i] == TF_RESP_TRANSMISSIBILITY) {
                snprintf(v[n].target, sizeof v[n].target, "%s", m->mass[target[k]].name);
                snprintf(v[n].stem, sizeof v[n].stem, "transmissibility_%s", v[n].target);
            } else {
                snprintf(v[n].target, sizeof v[n].target, "%s",
                         m->force == TF_GROUND ? "ground" : m->mass[m->force].name);
                snprintf(v[n].stem, sizeof v[n].stem, "%s", kind_stems[kind[i]]);
            }
        }
    }
    *nval = n;
    return v;
}

/* A tf_gain_fn that serves the gain at the search grid's own points from a
 * table filled by one solve per point for every column at once (the peak
 * search of each column samples the same grid), and computes anything
 * else (slopes, points between) as tf_response_gain does, but without a
 * certificate: the search only compares gains and slopes' signs, and
 * all_peaks certifies each peak it keeps. */
typedef struct {
    tf_response_gain_ctx g;
    const double *w; /* nw grid points, increasing */
    size_t nw;
    const double *db; /* nw gains of this column */
    size_t next;      /* the point after the last one served: the search asks in order */
} cached_gain;

/* A grid gain of the cache, or TF_ENUMERIC where grid_table left none. */
static int cached_db(const cached_gain *c, size_t i, double *db, char *err)
{
    if (isnan(c->db[i]))
        return tf_status_set(err, TF_ENUMERIC,
                             "the %s is below 1e-308 at %.17g Hz, beyond the digits of a double",
                             kind_names[c->g.kind], c->w[i] / (2.0 * M_PI));
    *db = c->db[i];
    return TF_OK;
}

static int cached_gain_fn(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    cached_gain *c = ctx;
    size_t lo = 0, hi = c->nw;

    if (slope == NULL) {
        if (c->next < c->nw && c->w[c->next] == omega)
            return cached_db(c, c->next++, db, err);
        while (lo < hi) {
            size_t mid = lo + (hi - lo) / 2;

            if (c->w[mid] < omega)
                lo = mid + 1;
            else
                hi = mid;
        }
        if (lo < c->nw && c->w[lo] == omega) {
            c->next = lo + 1;
            return cached_db(c, lo, db, err);
        }
    }
    return gain((void *)&c->g, k, omega, db, slope, CERT_NONE, err);
}

/* A sloped search's refinement step for ctx = a cached_gain: the gain and
 * slope from one unrefined solve each, as the grid's (CERT_GRID); the
 * root they lead to is evaluated refined by cached_gain_fn. */
static int cached_step_fn(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    cached_gain *c = ctx;

    return gain((void *)&c->g, k, omega, db, slope, CERT_GRID, err);
}

/* Appends a sentence to a column's note why (TF_ERRLEN long), after "; "
 * when it holds one already. */
static void __attribute__((format(printf, 2, 3))) note_add(char *why, const char *fmt, ...)
{
    size_t len = strlen(why);
    va_list ap;

    if (len > 0 && len + 2 < TF_ERRLEN) {
        memcpy(why + len, "; ", 3);
        len += 2;
    }
    va_start(ap, fmt);
    vsnprintf(why + len, TF_ERRLEN - len, fmt, ap);
    va_end(ap);
}

/* Adds to a column's note what the search left out: grid frequencies
 * without a value, peaks whose bracket could not be evaluated. */
static void note_skipped(const tf_peaks_skip *skip, char *why)
{
    if (skip->unevaluated > 0)
        note_add(why,
                 "%zu search frequenc%s from %.6g to %.6g Hz without a value (below 1e-308, "
                 "beyond the digits of a double, or at a pole): no peak is searched there",
                 skip->unevaluated, skip->unevaluated > 1 ? "ies" : "y",
                 skip->uneval_lo / (2.0 * M_PI), skip->uneval_hi / (2.0 * M_PI));
    if (skip->dropped > 0)
        note_add(why, "%zu peak%s left out near %.6g Hz: %s", skip->dropped,
                 skip->dropped > 1 ? "s" : "", skip->drop_omega / (2.0 * M_PI), skip->why);
}

/* A peak within this relative distance of an undamped zero of H_f is the
 * zero's own, unbounded one, to which the search's refinement converges
 * (eig gives such a zero far better than this): it is no finite peak. */
#define UNDAMPED_PEAK_BAND 1e-6

/*
 * Whether value vc, at an undamped zero wz (rad/s) of H_f, is unbounded
 * there.  Every function but a transmissibility is H_f's reciprocal times
 * powers of jw; a transmissibility H_t / H_f stays finite where the
 * target's response shares the zero (a branch that the force mass's motion
 * alone drives).  Its gain is sampled 1e-4 and 1e-6 beyond wz: a pole on
 * the axis rises 40 dB between them, a shared zero not at all.
 */
static int unbounded_at(tf_response *r, const tf_response_col *vc, double wz)
{
    tf_response_gain_ctx g = {r, vc->kind};
    double far, near;
    char err[TF_ERRLEN];

    if (vc->kind != TF_RESP_TRANSMISSIBILITY)
        return 1;
    if (r->slot[vc->k] == 0) /* to the force mass: H_f / H_f = 1 */
        return 0;
    if (gain(&g, vc->k, wz * (1.0 + 1e-4), &far, NULL, CERT_NONE, err) != TF_OK ||
        gain(&g, vc->k, wz * (1.0 + 1e-6), &near, NULL, CERT_NONE, err) != TF_OK)
        return 1; /* at the pole's own rounding: unbounded */
    return near - far > 20.0;
}

/*
 * Where H_f has undamped zeros in [w0, w1] at which value vc is unbounded,
 * the peaks pk[0..*np) at those zeros (the search's refinement converges
 * to them) are left out and why says where; the finite peaks stay.
 */
static void drop_unbounded(tf_response *r, const tf_response_col *vc, double w0, double w1,
                           tf_peak *pk, size_t *np, char *why)
{
    size_t i, q, kept, zeros = 0;
    double lo = 0.0, hi = 0.0;

    for (i = 0; i < r->n_dz; i++) {
        double wz = undamped_at(r, i);

        if (!(wz >= w0 && wz <= w1) || !unbounded_at(r, vc, wz))
            continue;
        lo = zeros == 0 ? wz : fmin(lo, wz);
        hi = zeros == 0 ? wz : fmax(hi, wz);
        zeros++;
        for (q = 0, kept = 0; q < *np; q++)
            if (!(fabs(pk[q].omega - wz) <= UNDAMPED_PEAK_BAND * wz))
                pk[kept++] = pk[q];
        *np = kept;
    }
    if (zeros == 1)
        note_add(why,
                 "unbounded at %.9g Hz, an undamped zero of the driving-point response of '%s' "
                 "(a mode of the rest of the model, with '%s' held fixed, without damping): no "
                 "finite peak there",
                 lo / (2.0 * M_PI), r->force_name, r->force_name);
    else if (zeros > 1)
        note_add(why,
                 "unbounded at %zu frequencies from %.9g to %.9g Hz, undamped zeros of the "
                 "driving-point response of '%s' (modes of the rest of the model, with '%s' held "
                 "fixed, without damping): no finite peak there",
                 zeros, lo / (2.0 * M_PI), hi / (2.0 * M_PI), r->force_name, r->force_name);
}

/*
 * Certifies each peak pk[0..*np) of column vc (its value's sparse
 * solve, certify()) and keeps its certified value in val[q] and gain in
 * pk[q].mag_db; a peak the solve cannot guarantee is left out, with a note
 * in why (the count and the first one's reason).
 */
static int keep_certified(tf_response *r, const tf_response_col *vc, tf_peak *pk, size_t *np,
                          double complex *val, double complex *tmp, char *why, char *err)
{
    size_t q, kept = 0, dropped = 0;
    double drop_hz = 0.0;
    char first[TF_ERRLEN] = "";
    int rc;

    for (q = 0; q < *np; q++) {
        rc = compute(r, pk[q].omega, vc->kind, tmp, NULL, CERT_ONE, vc->k, err);
        if (rc == TF_OK && tmp[vc->k] == 0.0)
            rc = tf_status_set(err, TF_ENUMERIC, "the %s is exactly 0 at %.17g Hz",
                               kind_names[vc->kind], pk[q].omega / (2.0 * M_PI));
        if (rc == TF_ENUMERIC) {
            if (dropped++ == 0) {
                drop_hz = pk[q].omega / (2.0 * M_PI);
                memcpy(first, err, sizeof first);
            }
            continue;
        }
        if (rc != TF_OK)
            return rc;
        pk[kept].omega = pk[q].omega;
        pk[kept].mag_db = 20.0 * log10(cabs(tmp[vc->k]));
        val[kept++] = tmp[vc->k];
    }
    *np = kept;
    if (dropped > 0)
        note_add(why, "%zu peak%s left out, the first near %.6g Hz: %s", dropped,
                 dropped > 1 ? "s" : "", drop_hz, first);
    return TF_OK;
}

/* The gain of every value column at every search frequency into db
 * (column c at db + c * nwd), one solve per frequency and kind for all of
 * its columns; mode CERT_GRID or CERT_NONE.  With gs (laid out as db, and
 * dtmp as tmp), the slopes d ln|R| / d ln w from the same solves too. */
static int grid_rows(tf_response *r, const tf_response_set *s, const double *wd, size_t nwd,
                     size_t from, size_t to, cert_mode mode, double *db, double *gs,
                     double complex *tmp, double complex *dtmp, char *err)
{
    const tf_response_col *vc = s->col;
    size_t i, c, kk;
    int rc;

    for (i = from; i < to; i++)
        for (c = 0; c < s->nval; c += tf_response_count(r, vc[c].kind)) {
            if ((rc = compute(r, wd[i], vc[c].kind, tmp, gs ? dtmp : NULL, mode, 0, err)) != TF_OK)
                return rc;
            for (kk = 0; kk < tf_response_count(r, vc[c].kind); kk++) {
                /* The sparse solve's grid: a value below a double's normal
                 * range (a far mass at high frequency) is no gain, and the
                 * search leaves that frequency out (cached_gain_fn). */
                if ((r->sp != NULL || r->dr != NULL) && !(cabs(tmp[kk]) >= DBL_MIN)) {
                    db[(c + kk) * nwd + i] = NAN;
                    if (gs != NULL)
                        gs[(c + kk) * nwd + i] = NAN;
                    continue;
                }
                if (tmp[kk] == 0.0)
                    return tf_status_set(err, TF_ENUMERIC, "the %s is exactly 0 at %.17g Hz",
                                         kind_names[vc[c].kind], wd[i] / (2.0 * M_PI));
                db[(c + kk) * nwd + i] = 20.0 * log10(cabs(tmp[kk]));
                if (gs != NULL)
                    gs[(c + kk) * nwd + i] = wd[i] * creal(dtmp[kk] / tmp[kk]);
            }
        }
    return TF_OK;
}

static int grid_table(tf_response *r, const tf_response_set *s, const double *wd, size_t nwd,
                      cert_mode mode, double *db, double *gs, double complex *tmp,
                      double complex *dtmp, char *err)
{
    return grid_rows(r, s, wd, nwd, 0, nwd, mode, db, gs, tmp, dtmp, err);
}

/* Frees a twin_alloc workspace (not the arrays it shares); NULL is a no-op. */
static void twin_free(tf_response *t)
{
    if (t == NULL)
        return;
    tf_sparse_free(t->sp);
    tf_driveresp_free(t->dr);
    free(t->h);
    free(t->h2);
    free(t->dh);
    free(t->wt);
    free(t->gv);
    free(t->gdv);
    free(t->mv);
    free(t->mdl);
    free(t);
}

/*
 * A second workspace for a sloped search's grid (twin_alloc): r's arrays
 * shared (its masses, targets, zeros and drive, read only), its own solver
 * (a sparse workspace, or a drive's) and caches, for the grid's and the
 * searches' jobs that a second thread takes (split_table, sloped_search).
 */
static tf_response *twin_alloc(const tf_response *r, const tf_model *m, char *err)
{
    tf_response *t = malloc(sizeof *t);
    size_t nv = r->nt > 1 ? r->nt : 1;

    if (t == NULL)
        return NULL;
    *t = *r;
    t->sp = NULL;
    t->dr = NULL;
    t->fr = NULL;
    t->h_omega = t->h2_omega = 0.0;
    t->sp_src = t->h_rough = t->h2_rough = 0;
    t->h = malloc((r->p ? r->p : 1) * sizeof *t->h);
    t->h2 = malloc((r->p ? 2 * r->p : 1) * sizeof *t->h2);
    t->dh = malloc((r->p ? r->p : 1) * sizeof *t->dh);
    t->wt = malloc((r->p ? r->p : 1) * sizeof *t->wt);
    t->gv = malloc(nv * sizeof *t->gv);
    t->gdv = malloc(nv * sizeof *t->gdv);
    t->mv = malloc((r->nt + 1) * sizeof *t->mv);
    t->mdl = malloc((r->nt + 1) * sizeof *t->mdl);
    if (!t->h || !t->h2 || !t->dh || !t->wt || !t->gv || !t->gdv || !t->mv || !t->mdl ||
        (r->sp != NULL && tf_sparse_alloc(m, r->mass, r->p, &t->sp, err) != TF_OK) ||
        (r->dr != NULL && tf_driveresp_alloc(r->drv, TF_ACC, &t->dr, err) != TF_OK)) {
        twin_free(t);
        return NULL;
    }
    if (t->dr != NULL)
        tf_driveresp_mark_tiny(t->dr, 1);
    return t;
}

/* A shared job's forget for ws = a tf_response (r or its twin): its
 * solver's factors and its cached answers (split_table,
 * tf_peaks_find_columns). */
static void response_forget(void *ws)
{
    tf_response *t = ws;

    t->h_omega = t->h2_omega = 0.0;
    t->sp_src = t->h_rough = t->h2_rough = 0;
    if (t->sp != NULL)
        tf_sparse_forget(t->sp);
    if (t->dr != NULL)
        tf_driveresp_forget(t->dr);
}

/* Grids shorter than this are not shared: a thread and a second workspace
 * cost about as much as a few dozen solves of a small model. */
#define TWIN_SPLIT_MIN 256

/* Rows a job of a shared grid_table holds (split_table), as the peak
 * searches' (peaks.c's FILL_CHUNK): enough that its fresh factorisation
 * is a small part of it, few enough that the threads end close together. */
#define TABLE_CHUNK 128

/* A shared grid_table's jobs, TABLE_CHUNK rows each. */
typedef struct {
    const tf_response_set *s;
    const double *wd;
    size_t nwd, njob;
    cert_mode mode;
    double *db, *gs;
    atomic_size_t next;
} table_queue;

/* One thread of a shared grid_table: its workspace and vectors, and its
 * first failed job (or njob) with the status and message. */
typedef struct {
    table_queue *q;
    tf_response *r;
    double complex *tmp, *dtmp;
    size_t failed;
    int rc;
    char err[TF_ERRLEN];
} table_part;

/* Takes the queue's jobs in turn until none is left, each on forgotten
 * factors (response_forget), so that its rows are the same whichever
 * thread takes it.  Every job runs: the lowest that fails speaks. */
static void *table_thread(void *arg)
{
    table_part *tp = arg;
    table_queue *q = tp->q;
    char err[TF_ERRLEN];
    size_t j;
    int rc;

    tp->failed = q->njob;
    tp->rc = TF_OK;
    while ((j = atomic_fetch_add(&q->next, 1)) < q->njob) {
        size_t from = j * TABLE_CHUNK,
               to = from + TABLE_CHUNK < q->nwd ? from + TABLE_CHUNK : q->nwd;

        response_forget(tp->r);
        rc = grid_rows(tp->r, q->s, q->wd, q->nwd, from, to, q->mode, q->db, q->gs, tp->tmp,
                       tp->dtmp, err);
        if (rc != TF_OK && j < tp->failed) {
            tp->failed = j;
            tp->rc = rc;
            memcpy(tp->err, err, TF_ERRLEN);
        }
    }
    return NULL;
}

/*
 * grid_table, shared with the twin t (NULL: all on r) for a long grid: in
 * jobs of TABLE_CHUNK rows that the two threads take as they come free (a
 * thread that a busy machine slows takes fewer), both workspaces left
 * forgotten after, so that what follows on either depends on no thread's
 * share; the lowest failed job's failure speaks.
 */
static int split_table(tf_response *r, tf_response *t, const tf_response_set *s, const double *wd,
                       size_t nwd, cert_mode mode, double *db, double *gs, double complex *tmp,
                       double complex *dtmp, char *err)
{
    const size_t nv = r->nt > 1 ? r->nt : 1;
    table_queue q;
    table_part part[2];
    pthread_t th;
    int threaded, i;

    if (t == NULL || nwd < TWIN_SPLIT_MIN)
        return grid_table(r, s, wd, nwd, mode, db, gs, tmp, dtmp, err);
    memset(part, 0, sizeof part);
    part[1].tmp = malloc(nv * sizeof *part[1].tmp);
    part[1].dtmp = malloc(nv * sizeof *part[1].dtmp);
    if (part[1].tmp == NULL || part[1].dtmp == NULL) {
        free(part[1].tmp);
        free(part[1].dtmp);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    q.s = s;
    q.wd = wd;
    q.nwd = nwd;
    q.njob = (nwd + TABLE_CHUNK - 1) / TABLE_CHUNK;
    q.mode = mode;
    q.db = db;
    q.gs = gs;
    atomic_init(&q.next, 0);
    for (i = 0; i < 2; i++) {
        part[i].q = &q;
        part[i].r = i == 0 ? r : t;
        part[i].failed = q.njob;
    }
    part[0].tmp = tmp;
    part[0].dtmp = dtmp;
    threaded = pthread_create(&th, NULL, table_thread, &part[1]) == 0;
    table_thread(&part[0]);
    if (threaded)
        pthread_join(th, NULL);
    response_forget(r);
    response_forget(t);
    free(part[1].tmp);
    free(part[1].dtmp);
    i = part[1].failed < part[0].failed ? 1 : 0;
    if (part[i].failed < q.njob) {
        memcpy(err, part[i].err, TF_ERRLEN);
        return part[i].rc;
    }
    return TF_OK;
}

/* A tf_peaks_fill_fn for ctx = a grid_fill: grid_table at new frequencies
 * (a sloped search's deepening, tf_peaks_deepen). */
typedef struct {
    tf_response *r;
    const tf_response_set *s;
    cert_mode mode;
    double complex *tmp, *dtmp;
} grid_fill;

static int grid_fill_at(void *ctx, const double *w, size_t nw, double *db, double *gs, char *err)
{
    grid_fill *f = ctx;

    return grid_table(f->r, f->s, w, nw, f->mode, db, gs, f->tmp, f->dtmp, err);
}

/* The sloped search's grid gains and slopes (mode CERT_GRID, unless
 * *refined: CERT_NONE), shared with the twin unless that is NULL,
 * deepened (tf_peaks_deepen); evaluated again refined, once, where the
 * unrefined solves fail. */
static int sloped_grid(tf_response *r, tf_response *twin, const tf_response_set *s, double **wd,
                       size_t *nwd, double **db, double **gs, double complex *tmp,
                       double complex *dtmp, int *refined, char *err)
{
    grid_fill f = {r, s, *refined ? CERT_NONE : CERT_GRID, tmp, dtmp};
    int rc = split_table(r, twin, s, *wd, *nwd, f.mode, *db, *gs, tmp, dtmp, err);

    if (rc == TF_OK)
        rc = tf_peaks_deepen(grid_fill_at, &f, s->nval, 1, wd, nwd, db, gs, err);
    if (rc == TF_ENUMERIC && !*refined) {
        *refined = 1;
        f.mode = CERT_NONE;
        if ((rc = split_table(r, twin, s, *wd, *nwd, CERT_NONE, *db, *gs, tmp, dtmp, err)) == TF_OK)
            rc = tf_peaks_deepen(grid_fill_at, &f, s->nval, 1, wd, nwd, db, gs, err);
    }
    return rc;
}

/*
 * The sloped searches of every value column of s on the grid wd[0..nwd)
 * (gains db, slopes gs, column after column) into col[0..nval), shared
 * with the twin's thread unless twin is NULL (tf_peaks_find_columns);
 * cg holds 2 nval gain contexts, r's then the twin's.
 */
static int sloped_search(tf_response *r, tf_response *twin, const tf_response_set *s,
                         const double *wd, size_t nwd, const double *db, const double *gs,
                         cached_gain *cg, tf_peaks_column *col, char *err)
{
    void *ws[2] = {r, twin};
    size_t c, t;

    for (c = 0; c < s->nval; c++) {
        for (t = 0; t < 2; t++) {
            cached_gain *g = &cg[t * s->nval + c];

            g->g.r = t == 0 ? r : twin;
            g->g.kind = s->col[c].kind;
            g->w = wd;
            g->nw = nwd;
            g->db = db + c * nwd;
            g->next = 0;
            col[c].ctx[t] = t == 0 || twin != NULL ? g : NULL;
        }
        col[c].fn = cached_gain_fn;
        col[c].step = cached_step_fn;
        col[c].k = s->col[c].k;
        col[c].db = db + c * nwd;
        col[c].gs = gs + c * nwd;
        col[c].stride = 1;
    }
    return tf_peaks_find_columns(col, s->nval, wd, nwd, twin != NULL ? response_forget : NULL, ws,
                                 err);
}

/*
 * The peaks of every value column of s (see tf_response_peaks), found
 * before a table is begun so that a failure writes nothing: s->peak[c]
 * (new, free()), s->npeak[c] long, with their certified values
 * s->peak_val[c].  The search itself compares uncertified gains, on the
 * grid from one unrefined solve; every peak it finds is then certified
 * (keep_certified), so a sparse solve costs one certificate a peak, not
 * one for every reached mass at every search frequency.  Should a search
 * fail on those grid gains (a refined peak below its grid neighbours:
 * near an ill-conditioned frequency, the unrefined gain can be off by more
 * than the search allows), the grid is evaluated again, refined, and the
 * search repeated.  A peak that cannot be had is left out, not a reason
 * to fail the report: the unbounded ones at an undamped zero of the
 * driving point (drop_unbounded), and a column whose search still fails
 * numerically gets its message in s->why[c] instead of its peaks.
 */
static int all_peaks(tf_response *r, const tf_model *m, tf_response_set *s, char *err)
{
    const tf_response_col *vc = s->col;
    const double *w = s->w;
    size_t nval = s->nval, nw = s->nf, nwd = 0, c;
    double *wd = NULL, *db = NULL, *gs = NULL;
    double complex *tmp = NULL, *dtmp = NULL;
    tf_response *twin = NULL;
    tf_peaks_column *col = NULL;
    cached_gain *cgs = NULL;
    size_t size;
    int rc, refined = !sloped(r);

    if ((rc = search_grid(r, w, nw, &wd, &nwd, err)) != TF_OK)
        return rc;
    size = (nwd ? nwd : 1) * (nval ? nval : 1) * sizeof *db;
    db = malloc(size);
    tmp = malloc((r->nt > 1 ? r->nt : 1) * sizeof *tmp);
    /* The sloped search takes the grid's slopes too (search_grid). */
    if (sloped(r)) {
        gs = malloc(size);
        dtmp = malloc((r->nt > 1 ? r->nt : 1) * sizeof *dtmp);
    }
    if (db == NULL || tmp == NULL || (sloped(r) && (gs == NULL || dtmp == NULL))) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nwd);
        goto done;
    }
    if (gs != NULL) {
        /* Without memory for the twin, the grid is all on r. */
        char terr[TF_ERRLEN];

        twin = nwd >= TWIN_SPLIT_MIN ? twin_alloc(r, m, terr) : NULL;
        rc = sloped_grid(r, twin, s, &wd, &nwd, &db, &gs, tmp, dtmp, &refined, err);
    } else {
        rc = grid_table(r, s, wd, nwd, CERT_GRID, db, gs, tmp, dtmp, err);
        if (rc == TF_ENUMERIC && !refined) {
            refined = 1;
            rc = grid_table(r, s, wd, nwd, CERT_NONE, db, gs, tmp, dtmp, err);
        }
    }
    if (rc != TF_OK)
        goto done;
    /* The sloped search: every column at once, on both workspaces; where a
     * column fails numerically, once more on the refined grid. */
    if (gs != NULL) {
        int failed = 0;

        col = calloc(nval ? nval : 1, sizeof *col);
        cgs = malloc(2 * (nval ? nval : 1) * sizeof *cgs);
        if (col == NULL || cgs == NULL) {
            rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu columns", nval);
            goto done;
        }
        if ((rc = sloped_search(r, twin, s, wd, nwd, db, gs, cgs, col, err)) != TF_OK)
            goto done;
        for (c = 0; c < nval && !refined; c++)
            failed |= col[c].rc == TF_ENUMERIC;
        if (failed) {
            refined = 1;
            for (c = 0; c < nval; c++) {
                free(col[c].peak);
                col[c].peak = NULL;
            }
            if ((rc = split_table(r, twin, s, wd, nwd, CERT_NONE, db, gs, tmp, dtmp, err)) !=
                    TF_OK ||
                (rc = sloped_search(r, twin, s, wd, nwd, db, gs, cgs, col, err)) != TF_OK)
                goto done;
        }
    }
    for (c = 0; c < nval; c++) {
        tf_peaks_skip skip;

        memset(&skip, 0, sizeof skip);
        if (gs != NULL) {
            rc = col[c].rc;
            memcpy(err, col[c].err, TF_ERRLEN);
            s->peak[c] = col[c].peak;
            s->npeak[c] = col[c].npeak;
            skip = col[c].skip;
            col[c].peak = NULL;
        } else {
            cached_gain cg;

            cg.g.r = r;
            cg.g.kind = vc[c].kind;
            cg.w = wd;
            cg.nw = nwd;
            cg.db = db + c * nwd;
            cg.next = 0;
            rc = tf_peaks_find_noted(cached_gain_fn, &cg, vc[c].k, wd, nwd, &s->peak[c],
                                     &s->npeak[c], &skip, err);
        }
        if (rc == TF_ENUMERIC && !refined) {
            /* Once: the refined grid for every column, then column c
             * again (c - 1 wraps at 0; the loop's c++ undoes it). */
            refined = 1;
            if ((rc = split_table(r, twin, s, wd, nwd, CERT_NONE, db, gs, tmp, dtmp, err)) != TF_OK)
                goto done;
            c--;
            continue;
        }
        if (rc == TF_ENUMERIC) {
            memcpy(s->why[c], err, TF_ERRLEN);
            rc = TF_OK;
            continue;
        }
        if (rc != TF_OK)
            goto done;
        if (nw > 0)
            drop_unbounded(r, &vc[c], w[0], w[nw - 1], s->peak[c], &s->npeak[c], s->why[c]);
        if (s->npeak[c] > 0) {
            if ((s->peak_val[c] = malloc(s->npeak[c] * sizeof *s->peak_val[c])) == NULL) {
                rc = tf_status_set(err, TF_ENOMEM, "out of memory");
                goto done;
            }
            if ((rc = keep_certified(r, &vc[c], s->peak[c], &s->npeak[c], s->peak_val[c], tmp,
                                     s->why[c], err)) != TF_OK)
                goto done;
        }
        note_skipped(&skip, s->why[c]);
    }
done:
    for (c = 0; col != NULL && c < nval; c++)
        free(col[c].peak);
    free(col);
    free(cgs);
    twin_free(twin);
    free(wd);
    free(db);
    free(gs);
    free(tmp);
    free(dtmp);
    return rc;
}

void tf_response_set_free(tf_response_set *s)
{
    size_t c;

    if (s == NULL)
        return;
    for (c = 0; c < s->nval; c++) {
        if (s->peak != NULL)
            free(s->peak[c]);
        if (s->peak_val != NULL)
            free(s->peak_val[c]);
    }
    free(s->peak);
    free(s->peak_val);
    free(s->npeak);
    free(s->why);
    free(s->col);
    free(s->f);
    free(s->w);
    free(s->val);
    free(s->phase);
    free(s);
}

/* The grid (Hz and rad/s) and the per-column arrays of a new set. */
static int set_alloc(const tf_model *m, const size_t *target, size_t nt,
                     const tf_response_kind *kind, size_t nkind, const tf_grid *g,
                     tf_response_set *s, char *err)
{
    size_t i, nv;
    int rc;

    s->nf = g->points;
    s->col = value_cols(m, target, nt, kind, nkind, &s->nval);
    nv = s->nval ? s->nval : 1;
    s->f = malloc(s->nf * sizeof *s->f);
    s->w = malloc(s->nf * sizeof *s->w);
    s->peak = calloc(nv, sizeof *s->peak);
    s->peak_val = calloc(nv, sizeof *s->peak_val);
    s->npeak = calloc(nv, sizeof *s->npeak);
    s->why = calloc(nv, sizeof *s->why);
    if (!s->col || !s->f || !s->w || !s->peak || !s->peak_val || !s->npeak || !s->why)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", s->nf);
    if ((rc = tf_freqresp_grid(g->fmin_hz, g->fmax_hz, s->nf, s->f, err)) != TF_OK)
        return rc;
    for (i = 0; i < s->nf; i++)
        s->w[i] = 2.0 * M_PI * s->f[i];
    return TF_OK;
}

/* Every value at every frequency, and the phases unwrapped per column. */
static int set_values(tf_response *r, tf_response_set *s, char *err)
{
    size_t nf = s->nf, nval = s->nval, nv = nval ? nval : 1, i, c, kk;
    double complex *tmp = malloc((r->nt > 1 ? r->nt : 1) * sizeof *tmp);
    double *col = malloc(nf * sizeof *col);
    int rc = TF_OK;

    s->val = malloc(nf * nv * sizeof *s->val);
    s->phase = malloc(nf * nv * sizeof *s->phase);
    if (!tmp || !col || !s->val || !s->phase) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nf);
        goto done;
    }
    for (i = 0; i < nf; i++)
        for (c = 0; c < nval; c += tf_response_count(r, s->col[c].kind)) {
            if ((rc = compute(r, s->w[i], s->col[c].kind, tmp, NULL, CERT_TABLE, 0, err)) != TF_OK)
                goto done;
            for (kk = 0; kk < tf_response_count(r, s->col[c].kind); kk++)
                s->val[i * nval + c + kk] = tmp[kk];
        }
    for (c = 0; c < nval; c++) {
        size_t empty = 0;
        double from = 0.0;

        for (i = 0; i < nf; i++) {
            col[i] = carg(s->val[i * nval + c]) * (180.0 / M_PI);
            if (isnan(creal(s->val[i * nval + c])) && empty++ == 0)
                from = s->f[i];
        }
        tf_freqresp_unwrap(col, NULL, nf);
        for (i = 0; i < nf; i++)
            s->phase[i * nval + c] = col[i];
        if (empty > 0)
            snprintf(s->why[c], TF_ERRLEN,
                     "below 1e-308 (-6150 dB), or the response it is made of is, beyond the "
                     "digits of a double, at %zu of %zu frequencies from %.6g Hz: those cells "
                     "are empty",
                     empty, nf, from);
    }
done:
    free(tmp);
    free(col);
    return rc;
}

int tf_response_tabulate(const tf_model *m, const size_t *target, size_t nt,
                         const tf_response_kind *kind, size_t nkind, const tf_grid *g, int values,
                         tf_response_set **out, char *err)
{
    tf_response_set *s = calloc(1, sizeof *s);
    tf_response *r = NULL;
    int rc;

    *out = NULL;
    if (s == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    if ((rc = set_alloc(m, target, nt, kind, nkind, g, s, err)) != TF_OK ||
        (rc = tf_response_alloc(m, target, nt, 1, &r, err)) != TF_OK)
        goto done;
    if (values) {
        /* A single frequency is a table, but no peak search. */
        if ((rc = set_values(r, s, err)) == TF_OK && s->nf >= 2)
            rc = all_peaks(r, m, s, err);
    } else {
        rc = all_peaks(r, m, s, err);
    }
done:
    tf_response_free(r);
    if (rc != TF_OK)
        tf_response_set_free(s);
    else
        *out = s;
    return rc;
}
