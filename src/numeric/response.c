/* response.c: apparent mass, impedance and transmissibility from the Hessenberg response. */
#include "tfgen/response.h"
#include "tfgen/freqresp.h"
#include "tfgen/ss.h"
#include "tfgen/status.h"
#include "tfgen/studyplot.h"
#include "tfgen/zpk.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct tf_response {
    tf_freqresp *fr;    /* outputs: the force mass first, then every other reached mass */
    size_t p;           /* outputs of fr: the masses the force reaches */
    size_t *mass;       /* p mass indices, mass[0] = the force mass */
    double *m;          /* p masses (kg) */
    double *gk, *gc;    /* p sums of the stiffness (N/m) and damping (N s/m) to ground */
    size_t nt;          /* transmissibility targets */
    size_t *slot;       /* nt output slots of the targets */
    tf_freqresp *fr2;   /* slopes: the doubled system, outputs G = c (jwI - A)^-2 b, then H */
    double complex *h;  /* p displacement responses at the last frequency */
    double complex *h2; /* slopes: 2p outputs of fr2 */
    double h_omega;     /* the frequency h holds (0: none), so that every function at one
                           frequency costs one solve */
    double h2_omega;    /* the same for h2 */
    double complex *dz; /* zeros of the driving-point response H_f (NULL: unknown) */
    size_t n_dz;
    double complex *gv, *gdv; /* slopes: values and derivatives for tf_response_gain */
    double total;             /* sum of m[0..p) */
    char force_name[TF_NAMELEN];
};

static const char *const kind_names[TF_RESP_KINDS] = {"apparent-mass", "body-apparent-mass",
                                                      "impedance", "transmissibility"};
static const char *const kind_stems[TF_RESP_KINDS] = {"apparent_mass", "body_apparent_mass",
                                                      "impedance", "transmissibility"};
static const char *const kind_units[TF_RESP_KINDS] = {"kg", "kg", "N s/m", "1"};

/* The doubled system ([A I; 0 A], [0; b], [c 0; 0 c]) of ss: its state
 * (x1, x2) solves x2 = (sI - A)^-1 b and x1 = (sI - A)^-1 x2, so its first p
 * outputs are c (sI - A)^-2 b and the next p are H.  Only the fields that
 * tf_freqresp reads (n, p, a, b, c) are set. */
static int doubled(const tf_ss *ss, tf_freqresp **out, char *err)
{
    size_t n = ss->n, n2 = 2 * n, p = ss->p, i, j;
    tf_ss d;
    int rc;

    memset(&d, 0, sizeof d);
    d.n = n2;
    d.p = 2 * p;
    d.a = calloc(n2 * n2, sizeof *d.a);
    d.b = calloc(n2, sizeof *d.b);
    d.c = calloc(2 * p * n2, sizeof *d.c);
    if (d.a == NULL || d.b == NULL || d.c == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for a %zu-state workspace", n2);
        goto done;
    }
    for (j = 0; j < n; j++) {
        for (i = 0; i < n; i++) {
            d.a[i + j * n2] = ss->a[i + j * n];
            d.a[(n + i) + (n + j) * n2] = ss->a[i + j * n];
        }
        d.a[j + (n + j) * n2] = 1.0;
        d.b[n + j] = ss->b[j];
    }
    for (i = 0; i < p; i++)
        for (j = 0; j < n; j++) {
            d.c[i * n2 + j] = ss->c[i * n + j];
            d.c[(p + i) * n2 + n + j] = ss->c[i * n + j];
        }
    rc = tf_freqresp_alloc(&d, TF_FREQ_HESS, out, err);
done:
    free(d.a);
    free(d.b);
    free(d.c);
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

    if (tf_ss_build(m, &m->force, 1, &ss, err) == TF_OK &&
        tf_zpk_build(ss, TF_DISP, &z, err) == TF_OK && z->n_zero[0] > 0 &&
        (r->dz = malloc(z->n_zero[0] * sizeof *r->dz)) != NULL) {
        memcpy(r->dz, z->zero, z->n_zero[0] * sizeof *r->dz);
        r->n_dz = z->n_zero[0];
    }
    tf_zpk_free(z);
    tf_ss_free(ss);
}

int tf_response_alloc(const tf_model *m, const size_t *target, size_t nt, int slopes,
                      tf_response **out, char *err)
{
    tf_response *r = calloc(1, sizeof *r);
    unsigned char *reach = malloc(m->n_mass);
    size_t *slot_of = malloc(m->n_mass * sizeof *slot_of);
    tf_ss *ss = NULL;
    size_t i, k;
    int rc = TF_OK;

    *out = NULL;
    if (r == NULL || reach == NULL || slot_of == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    snprintf(r->force_name, sizeof r->force_name, "%s", m->mass[m->force].name);
    tf_model_reach(m, m->force, reach);
    r->mass = malloc(m->n_mass * sizeof *r->mass);
    r->slot = malloc((nt ? nt : 1) * sizeof *r->slot);
    if (r->mass == NULL || r->slot == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    r->mass[r->p++] = m->force;
    for (i = 0; i < m->n_mass; i++)
        if (reach[i] && i != m->force)
            r->mass[r->p++] = i;
    for (i = 0; i < m->n_mass; i++)
        slot_of[i] = (size_t)-1;
    for (k = 0; k < r->p; k++)
        slot_of[r->mass[k]] = k;
    for (k = 0; k < nt; k++) {
        if (target[k] >= m->n_mass) {
            rc = tf_status_set(err, TF_EINPUT, "transmissibility target %zu out of range",
                               target[k]);
            goto done;
        }
        if (slot_of[target[k]] == (size_t)-1) {
            rc = tf_status_set(err, TF_EINPUT,
                               "transmissibility to '%s': not joined to the force mass '%s' by "
                               "any link",
                               m->mass[target[k]].name, r->force_name);
            goto done;
        }
        r->slot[k] = slot_of[target[k]];
    }
    r->nt = nt;
    r->m = malloc(r->p * sizeof *r->m);
    r->gk = calloc(r->p, sizeof *r->gk);
    r->gc = calloc(r->p, sizeof *r->gc);
    r->h = malloc(r->p * sizeof *r->h);
    if (r->m == NULL || r->gk == NULL || r->gc == NULL || r->h == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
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
    if ((rc = tf_ss_build(m, r->mass, r->p, &ss, err)) != TF_OK ||
        (rc = tf_freqresp_alloc(ss, TF_FREQ_HESS, &r->fr, err)) != TF_OK)
        goto done;
    if (slopes) {
        r->h2 = malloc(2 * r->p * sizeof *r->h2);
        r->gv = malloc((nt > 1 ? nt : 1) * sizeof *r->gv);
        r->gdv = malloc((nt > 1 ? nt : 1) * sizeof *r->gdv);
        if (r->h2 == NULL || r->gv == NULL || r->gdv == NULL) {
            rc = tf_status_set(err, TF_ENOMEM, "out of memory");
            goto done;
        }
        if ((rc = doubled(ss, &r->fr2, err)) != TF_OK)
            goto done;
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
    tf_freqresp_free(r->fr);
    tf_freqresp_free(r->fr2);
    free(r->h2);
    free(r->gv);
    free(r->gdv);
    free(r->dz);
    free(r->mass);
    free(r->m);
    free(r->gk);
    free(r->gc);
    free(r->slot);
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

/* Evaluates kind at w into v and, when dv is not NULL, dR/dw into dv: the
 * responses H_i (and H_i' = -j G_i) of every reached mass come from one
 * Hessenberg solve, the functions from the formulas of response.h. */
static int compute(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                   double complex *dv, char *err)
{
    const double w2 = omega * omega;
    const double complex *h;
    double complex hf, dhf = 0.0, s, ds, mb, dmb, am, dam;
    size_t k, p = r->p;
    int rc;

    /* Before the cache test: 0 also marks an empty cache. */
    if (!(omega > 0.0) || !isfinite(omega))
        return tf_status_set(err, TF_EINPUT, "frequency %g rad/s: frequencies must be > 0", omega);
    if (kind == TF_RESP_BODY_APPARENT_MASS && p == 1)
        return tf_status_set(err, TF_EINPUT,
                             "the force mass '%s' has no link to another mass: the body's "
                             "apparent mass is identically 0",
                             r->force_name);
    if (dv != NULL) {
        if (r->fr2 == NULL)
            return tf_status_set(err, TF_EINPUT, "response workspace allocated without slopes");
        if (omega != r->h2_omega) {
            r->h2_omega = 0.0;
            if ((rc = tf_freqresp_eval(r->fr2, omega, r->h2, err)) != TF_OK)
                return rc;
            r->h2_omega = omega;
        }
        h = r->h2 + p;
        dhf = CMPLX(cimag(r->h2[0]), -creal(r->h2[0])); /* -j G_f */
    } else {
        if (omega != r->h_omega) {
            r->h_omega = 0.0;
            if ((rc = tf_freqresp_eval(r->fr, omega, r->h, err)) != TF_OK)
                return rc;
            r->h_omega = omega;
        }
        h = r->h;
    }
    hf = h[0];
    if (hf == 0.0)
        return tf_status_set(err, TF_ENUMERIC,
                             "%.17g Hz is a zero of the driving-point response of '%s': the "
                             "response functions are unbounded there",
                             omega / (2.0 * M_PI), r->force_name);
    if (kind == TF_RESP_TRANSMISSIBILITY) {
        for (k = 0; k < r->nt; k++) {
            size_t q = r->slot[k];

            v[k] = h[q] / hf;
            if (dv)
                dv[k] = (CMPLX(cimag(r->h2[q]), -creal(r->h2[q])) - v[k] * dhf) / hf;
        }
    } else {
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
    for (k = 0; k < tf_response_count(r, kind); k++)
        if (!isfinite(creal(v[k])) || !isfinite(cimag(v[k])) ||
            (dv && (!isfinite(creal(dv[k])) || !isfinite(cimag(dv[k])))))
            return tf_status_set(err, TF_ENUMERIC,
                                 "the %s is not finite at %.17g Hz (a zero of the "
                                 "driving-point response of '%s')",
                                 kind_names[kind], omega / (2.0 * M_PI), r->force_name);
    return TF_OK;
}

int tf_response_eval(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                     char *err)
{
    return compute(r, omega, kind, v, NULL, err);
}

int tf_response_eval_deriv(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                           double complex *dv, char *err)
{
    return compute(r, omega, kind, v, dv, err);
}

int tf_response_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    tf_response_gain_ctx *g = ctx;
    tf_response *r = g->r;
    double complex *v = r->gv, *dv = r->gdv;
    int rc;

    if (k >= tf_response_count(r, g->kind))
        return tf_status_set(err, TF_EINPUT, "response function %zu out of range", k);
    /* slope NULL: the gain alone, by the plain solve (half the work). */
    if ((rc = compute(r, omega, g->kind, v, slope ? dv : NULL, err)) != TF_OK)
        return rc;
    if (v[k] == 0.0)
        return tf_status_set(err, TF_ENUMERIC, "the %s is exactly 0 at %.17g Hz",
                             kind_names[g->kind], omega / (2.0 * M_PI));
    *db = 20.0 * log10(cabs(v[k]));
    if (slope)
        *slope = omega * creal(dv[k] / v[k]);
    return TF_OK;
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

/* TF_ENUMERIC when an undamped zero of H_f lies in [w0, w1]: kind is
 * unbounded there. */
static int undamped_zero(const tf_response *r, tf_response_kind kind, double w0, double w1,
                         char *err)
{
    size_t i;

    for (i = 0; i < r->n_dz; i++) {
        double complex z = r->dz[i];

        if (cimag(z) > 0.0 && -creal(z) <= UNDAMPED_ZERO_TOL * cimag(z) && cimag(z) >= w0 &&
            cimag(z) <= w1)
            return tf_status_set(err, TF_ENUMERIC,
                                 "the %s is unbounded at %.9g Hz: the driving-point response of "
                                 "'%s' has an undamped zero there (a mode of the rest of the "
                                 "model, with '%s' held fixed, without damping)",
                                 kind_names[kind], cimag(z) / (2.0 * M_PI), r->force_name,
                                 r->force_name);
    }
    return TF_OK;
}

/* The search grid: w with detail around the zeros of H_f (a new array). */
static int search_grid(const tf_response *r, const double *w, size_t nw, double **wd, size_t *nwd,
                       char *err)
{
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

/* The values a report tabulates: every (kind, index) pair of o, with the
 * stem of its columns ("apparent_mass", "transmissibility_head"). */
typedef struct {
    tf_response_kind kind;
    size_t k;
    char stem[TF_NAMELEN + 32];
    const char *target; /* the transmissibility's mass, else the force mass */
} value_col;

static value_col *value_cols(const tf_model *m, const size_t *target, size_t nt,
                             const tf_response_opts *o, size_t *nval)
{
    size_t i, k, n = 0, total = 0;
    value_col *v;

    for (i = 0; i < o->nkind; i++)
        total += o->kind[i] == TF_RESP_TRANSMISSIBILITY ? nt : 1;
    v = calloc(total ? total : 1, sizeof *v);
    if (v == NULL)
        return NULL;
    for (i = 0; i < o->nkind; i++) {
        size_t count = o->kind[i] == TF_RESP_TRANSMISSIBILITY ? nt : 1;

        for (k = 0; k < count; k++, n++) {
            v[n].kind = o->kind[i];
            v[n].k = k;
            if (o->kind[i] == TF_RESP_TRANSMISSIBILITY) {
                v[n].target = m->mass[target[k]].name;
                snprintf(v[n].stem, sizeof v[n].stem, "transmissibility_%s", v[n].target);
            } else {
                v[n].target = m->mass[m->force].name;
                snprintf(v[n].stem, sizeof v[n].stem, "%s", kind_stems[o->kind[i]]);
            }
        }
    }
    *nval = n;
    return v;
}

/* The log-spaced grid of a report in Hz and rad/s (new arrays). */
static int report_grid(const tf_response_opts *o, double **f, double **w, char *err)
{
    size_t i;
    int rc;

    *f = malloc(o->points * sizeof **f);
    *w = malloc(o->points * sizeof **w);
    if (*f == NULL || *w == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", o->points);
    if ((rc = tf_freqresp_grid(o->fmin_hz, o->fmax_hz, o->points, *f, err)) != TF_OK)
        return rc;
    for (i = 0; i < o->points; i++)
        (*w)[i] = 2.0 * M_PI * (*f)[i];
    return TF_OK;
}

static void note_definitions(tf_table *t, const tf_model *m, const tf_response_opts *o)
{
    size_t i;
    const char *fm = m->mass[m->force].name;

    tf_table_note(t, "model %s; force F at '%s'; a_j, v_j: acceleration and velocity of mass j",
                  m->source, fm);
    for (i = 0; i < o->nkind; i++)
        switch (o->kind[i]) {
        case TF_RESP_APPARENT_MASS:
            tf_table_note(t, "apparent_mass = F / a_%s (kg)", fm);
            break;
        case TF_RESP_BODY_APPARENT_MASS:
            tf_table_note(t,
                          "body_apparent_mass = (force through the links of '%s' into the "
                          "body) / a_%s (kg)",
                          fm, fm);
            break;
        case TF_RESP_IMPEDANCE:
            tf_table_note(t, "impedance = F / v_%s (N s/m)", fm);
            break;
        case TF_RESP_TRANSMISSIBILITY:
            tf_table_note(t, "transmissibility_<mass> = a_<mass> / a_%s (dimensionless)", fm);
            break;
        }
}

/* A tf_gain_fn that serves the gain at the search grid's own points from a
 * table filled by one solve per point for every column at once (the peak
 * search of each column samples the same grid), and computes anything
 * else (slopes, points between) as tf_response_gain does. */
typedef struct {
    tf_response_gain_ctx g;
    const double *w; /* nw grid points, increasing */
    size_t nw;
    const double *db; /* nw gains of this column */
} cached_gain;

static int cached_gain_fn(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    const cached_gain *c = ctx;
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
            *db = c->db[lo];
            return TF_OK;
        }
    }
    return tf_response_gain((void *)&c->g, k, omega, db, slope, err);
}

/* The peaks of every value column (see tf_response_peaks), found before a
 * table is begun so that a failure writes nothing.  pk[c] are new
 * (free()), np[c] long.  With why, a column without finite peaks (an
 * undamped zero of the driving point) gets its message there instead of
 * failing the call. */
static int all_peaks(tf_response *r, const value_col *vc, size_t nval, const double *w, size_t nw,
                     tf_peak **pk, size_t *np, char (*why)[TF_ERRLEN], char *err)
{
    double *wd = NULL, *db = NULL;
    double complex *tmp = NULL;
    size_t nwd = 0, c, i, kk;
    int rc;

    if ((rc = search_grid(r, w, nw, &wd, &nwd, err)) != TF_OK)
        return rc;
    db = malloc((nwd ? nwd : 1) * (nval ? nval : 1) * sizeof *db);
    tmp = malloc((r->nt > 1 ? r->nt : 1) * sizeof *tmp);
    if (db == NULL || tmp == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nwd);
        goto done;
    }
    for (i = 0; i < nwd; i++)
        for (c = 0; c < nval; c += tf_response_count(r, vc[c].kind)) {
            if ((rc = compute(r, wd[i], vc[c].kind, tmp, NULL, err)) != TF_OK)
                goto done;
            for (kk = 0; kk < tf_response_count(r, vc[c].kind); kk++) {
                if (tmp[kk] == 0.0) {
                    rc = tf_status_set(err, TF_ENUMERIC, "the %s is exactly 0 at %.17g Hz",
                                       kind_names[vc[c].kind], wd[i] / (2.0 * M_PI));
                    goto done;
                }
                db[(c + kk) * nwd + i] = 20.0 * log10(cabs(tmp[kk]));
            }
        }
    for (c = 0; c < nval; c++) {
        cached_gain cg;

        cg.g.r = r;
        cg.g.kind = vc[c].kind;
        cg.w = wd;
        cg.nw = nwd;
        cg.db = db + c * nwd;
        rc = nw > 0 ? undamped_zero(r, vc[c].kind, w[0], w[nw - 1], err) : TF_OK;
        if (rc == TF_OK)
            rc = tf_peaks_find(cached_gain_fn, &cg, vc[c].k, wd, nwd, &pk[c], &np[c], err);
        if (rc == TF_ENUMERIC && why != NULL) {
            memcpy(why[c], err, TF_ERRLEN);
            rc = TF_OK;
            continue;
        }
        if (rc != TF_OK)
            goto done;
    }
done:
    free(wd);
    free(db);
    free(tmp);
    return rc;
}

static void free_peaks(tf_peak **pk, size_t nval)
{
    size_t c;

    if (pk == NULL)
        return;
    for (c = 0; c < nval; c++)
        free(pk[c]);
    free(pk);
}

/* One figure per function of o (transmissibility: every target in one
 * figure), from the values val and unwrapped phases ph (nf x nval). */
static int write_figures(const tf_response_opts *o, const tf_model *m, const value_col *vc,
                         size_t nval, const double *f, size_t nf, const double complex *val,
                         const double *ph, tf_peak *const *pk, const size_t *np, char *err)
{
    static const char *const titles[TF_RESP_KINDS] = {
        "Apparent mass F/a", "Apparent mass of the body (force mass excluded)",
        "Driving-point mechanical impedance F/v", "Transmissibility a_j/a"};
    static const char *const ylabels[TF_RESP_KINDS] = {"|M| (kg)", "|M_{body}| (kg)", "|Z| (N s/m)",
                                                       "|T|"};
    size_t c0 = 0, i, kk;
    int rc = TF_OK;

    while (c0 < nval && rc == TF_OK) {
        size_t cnt = 1, c;
        double *mag, *phase;
        const char **names;
        char base[64], title[256];
        tf_studyplot_curves sc;

        while (c0 + cnt < nval && vc[c0 + cnt].kind == vc[c0].kind)
            cnt++;
        mag = malloc(nf * cnt * sizeof *mag);
        phase = malloc(nf * cnt * sizeof *phase);
        names = malloc(cnt * sizeof *names);
        if (!mag || !phase || !names) {
            free(mag);
            free(phase);
            free(names);
            return tf_status_set(err, TF_ENOMEM, "out of memory");
        }
        for (i = 0; i < nf; i++)
            for (kk = 0; kk < cnt; kk++) {
                mag[i * cnt + kk] = cabs(val[i * nval + c0 + kk]);
                phase[i * cnt + kk] = ph[i * nval + c0 + kk];
            }
        for (c = 0; c < cnt; c++)
            names[c] =
                vc[c0 + c].kind == TF_RESP_TRANSMISSIBILITY ? vc[c0 + c].target : vc[c0 + c].stem;
        snprintf(base, sizeof base, "response_%s", kind_stems[vc[c0].kind]);
        snprintf(title, sizeof title, "%s, force at %s", titles[vc[c0].kind],
                 m->mass[m->force].name);
        sc.base = base;
        sc.title = title;
        sc.ylabel = ylabels[vc[c0].kind];
        sc.log_mag = vc[c0].kind == TF_RESP_IMPEDANCE;
        sc.nval = cnt;
        sc.name = names;
        sc.f = f;
        sc.nf = nf;
        sc.mag = mag;
        sc.phase = phase;
        sc.peak = (const tf_peak *const *)(pk + c0);
        sc.npeak = np + c0;
        rc = tf_studyplot_response(o->plot_dir, m->source, &sc, err);
        free(mag);
        free(phase);
        free(names);
        c0 += cnt;
    }
    return rc;
}

int tf_response_report(FILE *fp, const tf_model *m, const size_t *target, size_t nt,
                       const tf_response_opts *o, char *err)
{
    size_t nf = o->points, nval = 0, ncol, i, c, kk;
    double *f = NULL, *w = NULL, *ph = NULL, *col = NULL;
    double complex *val = NULL, *tmp = NULL;
    value_col *vc = NULL;
    tf_peak **pk = NULL;
    size_t *np = NULL;
    tf_column *cols = NULL;
    tf_cell *cells = NULL;
    char(*names)[TF_NAMELEN + 48] = NULL;
    char(*why)[TF_ERRLEN] = NULL;
    tf_response *r = NULL;
    tf_table *t = NULL;
    int rc;

    if ((rc = report_grid(o, &f, &w, err)) != TF_OK)
        goto done;
    if ((rc = tf_response_alloc(m, target, nt, 1, &r, err)) != TF_OK)
        goto done;
    vc = value_cols(m, target, nt, o, &nval);
    why = calloc(nval ? nval : 1, sizeof *why);
    ncol = 1 + 4 * nval;
    val = malloc(nf * (nval ? nval : 1) * sizeof *val);
    ph = malloc(nf * (nval ? nval : 1) * sizeof *ph);
    col = malloc(nf * sizeof *col);
    tmp = malloc((nt > 1 ? nt : 1) * sizeof *tmp);
    pk = calloc(nval ? nval : 1, sizeof *pk);
    np = calloc(nval ? nval : 1, sizeof *np);
    cols = malloc(ncol * sizeof *cols);
    cells = calloc(ncol, sizeof *cells);
    names = malloc(ncol * sizeof *names);
    if (!vc || !why || !val || !ph || !col || !tmp || !pk || !np || !cols || !cells || !names) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nf);
        goto done;
    }
    /* Every value at every frequency and every peak first, so that a
     * failure writes nothing; the phases are unwrapped per column. */
    for (i = 0; i < nf; i++)
        for (c = 0; c < nval; c += tf_response_count(r, vc[c].kind)) {
            if ((rc = tf_response_eval(r, w[i], vc[c].kind, tmp, err)) != TF_OK)
                goto done;
            for (kk = 0; kk < tf_response_count(r, vc[c].kind); kk++)
                val[i * nval + c + kk] = tmp[kk];
        }
    for (c = 0; c < nval; c++) {
        for (i = 0; i < nf; i++)
            col[i] = carg(val[i * nval + c]) * (180.0 / M_PI);
        tf_freqresp_unwrap(col, NULL, nf);
        for (i = 0; i < nf; i++)
            ph[i * nval + c] = col[i];
    }
    /* A single frequency is a table, but no peak search. */
    if (nf >= 2 && (rc = all_peaks(r, vc, nval, w, nf, pk, np, why, err)) != TF_OK)
        goto done;
    if (o->plot_dir != NULL &&
        (rc = write_figures(o, m, vc, nval, f, nf, val, ph, pk, np, err)) != TF_OK)
        goto done;
    cols[0].name = o->rad ? "freq_rad_s" : "freq_hz";
    cols[0].type = TF_COL_NUM;
    for (c = 0; c < nval; c++) {
        static const char *const suffix[4] = {"mag", "phase_deg", "re", "im"};
        size_t s;

        for (s = 0; s < 4; s++) {
            snprintf(names[1 + 4 * c + s], sizeof names[0], "%s_%s", vc[c].stem, suffix[s]);
            cols[1 + 4 * c + s].name = names[1 + 4 * c + s];
            cols[1 + 4 * c + s].type = TF_COL_NUM;
        }
    }
    if ((rc = tf_table_begin(fp, o->format, "response", cols, ncol, &t, err)) != TF_OK)
        goto done;
    note_definitions(t, m, o);
    tf_table_note(t,
                  "%zu frequencies from %g Hz to %g Hz, log-spaced; mag = |value| in the "
                  "unit above, phase in degrees (unwrapped from the lowest frequency)",
                  nf, o->fmin_hz, o->fmax_hz);
    for (c = 0; c < nval; c++) {
        size_t q;

        if (why[c][0] != '\0')
            tf_table_note(t, "%s: %s", vc[c].stem, why[c]);
        else if (np[c] == 0)
            tf_table_note(t, "%s: %s", vc[c].stem,
                          nf >= 2 ? "no peak in range" : "no peak search on one frequency");
        for (q = 0; q < np[c]; q++)
            tf_table_note(t, "%s: peak at %.6g Hz, |value| %.6g%s%s", vc[c].stem,
                          pk[c][q].omega / (2.0 * M_PI), pow(10.0, pk[c][q].mag_db / 20.0),
                          vc[c].kind == TF_RESP_TRANSMISSIBILITY ? "" : " ",
                          vc[c].kind == TF_RESP_TRANSMISSIBILITY ? "" : kind_units[vc[c].kind]);
    }
    for (i = 0; i < nf && rc == TF_OK; i++) {
        cells[0].num = o->rad ? w[i] : f[i];
        for (c = 0; c < nval; c++) {
            double complex v = val[i * nval + c];

            cells[1 + 4 * c].num = cabs(v);
            cells[2 + 4 * c].num = ph[i * nval + c];
            cells[3 + 4 * c].num = creal(v);
            cells[4 + 4 * c].num = cimag(v);
        }
        rc = tf_table_row(t, cells);
    }
    rc = tf_table_close(t, rc, err);
done:
    free_peaks(pk, nval);
    tf_response_free(r);
    free(f);
    free(w);
    free(ph);
    free(col);
    free(val);
    free(tmp);
    free(np);
    free(vc);
    free(cols);
    free(cells);
    free(names);
    free(why);
    return rc;
}

int tf_response_peaks_report(FILE *fp, const tf_model *m, const size_t *target, size_t nt,
                             const tf_response_opts *o, char *err)
{
    static const tf_column cols[] = {{"function", TF_COL_STR}, {"target", TF_COL_STR},
                                     {"f_hz", TF_COL_NUM},     {"mag", TF_COL_NUM},
                                     {"mag_db", TF_COL_NUM},   {"phase_deg", TF_COL_NUM},
                                     {"w_rad_s", TF_COL_NUM}};
    const size_t ncol = sizeof cols / sizeof cols[0];
    size_t nval = 0, c, q;
    double *f = NULL, *w = NULL;
    double complex *tmp = NULL;
    value_col *vc = NULL;
    tf_peak **pk = NULL;
    size_t *np = NULL;
    tf_cell cells[7];
    tf_response *r = NULL;
    tf_table *t = NULL;
    int rc;

    memset(cells, 0, sizeof cells);
    if ((rc = report_grid(o, &f, &w, err)) != TF_OK)
        goto done;
    if ((rc = tf_response_alloc(m, target, nt, 1, &r, err)) != TF_OK)
        goto done;
    vc = value_cols(m, target, nt, o, &nval);
    tmp = malloc((nt > 1 ? nt : 1) * sizeof *tmp);
    pk = calloc(nval ? nval : 1, sizeof *pk);
    np = calloc(nval ? nval : 1, sizeof *np);
    if (!vc || !tmp || !pk || !np) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if ((rc = all_peaks(r, vc, nval, w, o->points, pk, np, NULL, err)) != TF_OK)
        goto done;
    if ((rc = tf_table_begin(fp, o->format, "response-peaks", cols, ncol, &t, err)) != TF_OK)
        goto done;
    note_definitions(t, m, o);
    tf_table_note(t,
                  "searched %g Hz to %g Hz on %zu log-spaced frequencies plus detail around "
                  "the zeros of the driving-point response, refined to a root of d|value|/dw",
                  o->fmin_hz, o->fmax_hz, o->points);
    for (c = 0; c < nval; c++)
        if (np[c] == 0)
            tf_table_note(t, "%s: no peak in range", vc[c].stem);
    for (c = 0; c < nval && rc == TF_OK; c++)
        for (q = 0; q < np[c] && rc == TF_OK; q++) {
            if ((rc = tf_response_eval(r, pk[c][q].omega, vc[c].kind, tmp, err)) != TF_OK)
                break;
            cells[0].str = kind_names[vc[c].kind];
            cells[1].str = vc[c].target;
            cells[2].num = pk[c][q].omega / (2.0 * M_PI);
            cells[3].num = cabs(tmp[vc[c].k]);
            cells[4].num = pk[c][q].mag_db;
            cells[5].num = carg(tmp[vc[c].k]) * (180.0 / M_PI);
            cells[6].num = pk[c][q].omega;
            rc = tf_table_row(t, cells);
            if (rc != TF_OK)
                rc = tf_status_set(err, TF_EIO, "write error");
        }
    rc = tf_table_close(t, rc, err);
done:
    free_peaks(pk, nval);
    tf_response_free(r);
    free(f);
    free(w);
    free(tmp);
    free(np);
    free(vc);
    return rc;
}
