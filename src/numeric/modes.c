/* modes.c: undamped modes by LAPACKE_dsygv with exact rigid-body modes; damped modes from poles. */
#include "tfgen/modes.h"
#include "tfgen/graph.h"
#include "tfgen/status.h"
#include "tfgen/zpk.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

void tf_modes_free(tf_modes *md)
{
    if (md == NULL)
        return;
    free(md->wn);
    free(md->shape);
    free(md->modal_mass);
    free(md);
}

/* Scales column phi[0..n) to max |phi_i| = 1, the largest component positive
 * (the first of near-equal ones, TF_MODES_TIE_TOL). */
static void normalise(double *phi, size_t n)
{
    double big = 0.0, scale;
    size_t i, lead = 0;

    for (i = 0; i < n; i++)
        if (fabs(phi[i]) > big)
            big = fabs(phi[i]);
    for (i = 0; i < n; i++)
        if (fabs(phi[i]) >= (1.0 - TF_MODES_TIE_TOL) * big) {
            lead = i;
            break;
        }
    scale = (phi[lead] < 0.0 ? -1.0 : 1.0) / big;
    for (i = 0; i < n; i++)
        phi[i] = phi[i] * scale + 0.0; /* + 0.0: no -0 in the output */
}

/*
 * The modes from dsygv's w2[0..n) and M-orthonormal vectors vec (column
 * j for w2[j]) into md: the first md->n_rigid are the exact rigid-body
 * modes, the indicators of the spring-free parts part[] (TF_ENUMERIC when
 * dsygv finds w^2 far from 0 there), the rest elastic, normalised.
 */
static int fill_modes(const tf_ss *ss, const double *w2, const double *vec, const size_t *part,
                      tf_modes *md, char *err)
{
    size_t n = md->n, nr = md->n_rigid, i, j;
    double top, tol;

    top = fabs(w2[n - 1]) > fabs(w2[0]) ? fabs(w2[n - 1]) : fabs(w2[0]);
    tol = TF_MODES_ZERO_TOL * (top > 0.0 ? top : 1.0);
    for (j = 0; j < n; j++) {
        double *phi = md->shape + j * n;

        if (j < nr) {
            /* An exact rigid-body mode: the indicator of spring-free part j. */
            if (fabs(w2[j]) > tol) {
                return tf_status_set(err, TF_ENUMERIC,
                                     "the link graph gives %zu rigid-body modes, but dsygv finds "
                                     "w^2 = %.3g (above %.3g) for mode %zu",
                                     nr, w2[j], tol, j + 1);
            }
            md->wn[j] = 0.0;
            for (i = 0; i < n; i++)
                phi[i] = part[i] == j ? 1.0 : 0.0;
        } else {
            if (!(w2[j] > 0.0)) {
                return tf_status_set(err, TF_ENUMERIC,
                                     "elastic mode %zu has w^2 = %.3g <= 0: the stiffnesses span "
                                     "too many orders of magnitude for double precision",
                                     j + 1, w2[j]);
            }
            md->wn[j] = sqrt(w2[j]);
            memcpy(phi, vec + j * n, n * sizeof *phi);
            normalise(phi, n);
        }
        md->modal_mass[j] = 0.0;
        for (i = 0; i < n; i++)
            md->modal_mass[j] += ss->mvec[i] * phi[i] * phi[i];
    }
    return TF_OK;
}

int tf_modes_build(const tf_model *m, const tf_ss *ss, tf_modes **out, char *err)
{
    size_t n = ss->n_dof, i;
    lapack_int ln = (lapack_int)n, info;
    double *k = malloc(n * n * sizeof *k), *mm = calloc(n * n, sizeof *mm);
    double *w2 = malloc(n * sizeof *w2);
    size_t *part = malloc(n * sizeof *part);
    tf_graph *graph = NULL;
    tf_modes *md = calloc(1, sizeof *md);
    int rc = TF_OK;

    *out = NULL;
    if (md != NULL) {
        md->n = n;
        md->wn = malloc(n * sizeof *md->wn);
        md->shape = malloc(n * n * sizeof *md->shape);
        md->modal_mass = malloc(n * sizeof *md->modal_mass);
    }
    if (!k || !mm || !w2 || !part || !md || !md->wn || !md->shape || !md->modal_mass) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu modes", n);
        goto done;
    }
    memcpy(k, ss->kmat, n * n * sizeof *k);
    for (i = 0; i < n; i++)
        mm[i + i * n] = ss->mvec[i];
    /* itype 1: K phi = lambda M phi; vectors come back M-orthonormal. */
    info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'V', 'U', ln, k, ln, mm, ln, w2);
    if (info != 0) {
        rc = tf_status_set(err, TF_ELAPACK, "dsygv failed (info = %d)", (int)info);
        goto done;
    }
    if ((rc = tf_graph_from_model(m, &graph, err)) != TF_OK)
        goto done;
    /* An exact rigid-body mode is the indicator of a spring-free part. */
    md->n_rigid = tf_graph_spring_free_parts(graph, part);
    if ((rc = fill_modes(ss, w2, k, part, md, err)) != TF_OK)
        goto done;
    *out = md;
    md = NULL;
done:
    tf_modes_free(md);
    free(k);
    free(mm);
    free(w2);
    tf_graph_free(graph);
    free(part);
    return rc;
}

int tf_modes_damped(const tf_ss *ss, tf_damped_mode **out, size_t *count, char *err)
{
    size_t n = ss->n, nz = ss->n_zero_poles, nrigid = ss->n_zero_poles - ss->n_floating, i, c = 0;
    double complex *pole = malloc(n * sizeof *pole);
    tf_damped_mode *dm = malloc(n * sizeof *dm);
    int rc;

    *out = NULL;
    *count = 0;
    if (pole == NULL || dm == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if ((rc = tf_zpk_poles(ss, pole, err)) != TF_OK)
        goto done;
    for (i = 0; i < nrigid; i++) {
        dm[c].pole = 0.0;
        dm[c].wn = 0.0;
        dm[c].zeta = NAN;
        dm[c].wd = 0.0;
        c++;
    }
    /* Poles are sorted by |p|, each pair with Im > 0 first; dgeev returns
     * pairs as exact conjugates, so Im < 0 marks the second of a pair. */
    for (i = nz; i < n; i++) {
        double complex p = pole[i];

        if (cimag(p) < 0.0)
            continue;
        dm[c].pole = p;
        dm[c].wn = cabs(p);
        dm[c].zeta = tf_zpk_zeta(p);
        dm[c].wd = cimag(p);
        c++;
    }
    *out = dm;
    *count = c;
    dm = NULL;
done:
    free(pole);
    free(dm);
    return rc;
}
