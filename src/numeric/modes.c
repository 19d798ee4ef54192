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

/*
 * dsygv's eigenvalues have an absolute error of about eps w^2_max (its
 * normwise backward error on the reduced matrix), so a mode far below the
 * highest is known to eps w^2_max / w^2 relative only: a 3-mass model with
 * a 1 g mass on 1e7 N/m beside 10 t on 1 N/m printed its first mode 2.9e-3
 * off.  Where the modes spread over more than TF_MODES_FLIP_SPREAD in w^2
 * (eps times it is 2.2e-10), the lower half of the spectrum, in the
 * geometric sense, is taken from the flipped pencil M phi = mu K phi, mu =
 * 1 / w^2, whose error eps mu_max is small beside the low modes' large mu.
 * That pencil needs K = L D L' to relative accuracy in every entry, which
 * a grounded K has when its factors are made from the links themselves
 * (Demmel's and Ye's accurate LDL' of diagonally dominant matrices): the
 * off-diagonal -k_ij >= 0 and each mass's springs to the frame g_i >= 0
 * are kept apart, every pivot is g_i plus the remaining -k_ij, and the
 * elimination adds only positive numbers, as does L^-1 (L^-1 >= 0 for an
 * M-matrix).  The modes from the middle of the spectrum have error eps
 * sqrt(w^2_max / w^2_min) relative from either pencil.
 */
#define TF_MODES_FLIP_SPREAD 1e6

/* The springs to the frame of each of the n masses of m into g; 0 when K
 * (column-major kmat) is not the links' K to within rounding, or a mass has
 * no spring at all, then the flip is not made. */
static int ground_springs(const tf_model *m, const double *kmat, size_t n, double *g)
{
    size_t i, j;

    if (m->n_mass != n)
        return 0;
    for (i = 0; i < n; i++)
        g[i] = 0.0;
    for (i = 0; i < m->n_link; i++)
        if (m->link[i].b == TF_GROUND)
            g[m->link[i].a] += tf_model_link_k(m, i);
    for (i = 0; i < n; i++) {
        double sum = g[i];

        for (j = 0; j < n; j++)
            if (j != i) {
                if (kmat[i + j * n] > 0.0)
                    return 0; /* not an M-matrix: a negative spring */
                sum -= kmat[i + j * n];
            }
        if (!(sum > 0.0) || fabs(sum - kmat[i + i * n]) > 1e-12 * sum)
            return 0;
    }
    return 1;
}

/*
 * The flipped pencil's modes (see TF_MODES_FLIP_SPREAD) of the n masses
 * mvec with links a (column-major, the -k_ij, destroyed) and springs to
 * the frame g (destroyed): w^2 ascending into w2 and K-scaled vectors into
 * vec (column j for w2[j]), from dsyev of C = D^-1/2 L^-1 M L^-T D^-1/2,
 * whose eigenvectors u give phi = L^-T D^-1/2 u.  Uses x (n x n) as work.
 */
static int flipped_modes(const double *mvec, double *a, double *g, size_t n, double *x, double *w2,
                         double *vec, char *err)
{
    lapack_int info;
    size_t i, j, l, c;

    /* K = L D L': column i of L is -a_ji / d_i below the diagonal (kept in
     * a), d_i in g. */
    for (i = 0; i < n; i++) {
        double d = g[i];

        for (j = i + 1; j < n; j++)
            d += a[j + i * n];
        for (j = i + 1; j < n; j++) {
            double aji = a[j + i * n];

            if (aji == 0.0)
                continue;
            g[j] += aji * g[i] / d;
            for (l = i + 1; l < n; l++)
                if (l != j)
                    a[j + l * n] += aji * a[l + i * n] / d;
        }
        g[i] = d;
    }
    /* x = L^-1 >= 0, column by column. */
    for (c = 0; c < n; c++)
        for (j = 0; j < n; j++) {
            double v = j == c ? 1.0 : 0.0;

            for (i = c; i < j; i++)
                v += a[j + i * n] / g[i] * x[i + c * n];
            x[j + c * n] = j < c ? 0.0 : v;
        }
    /* B = D^-1/2 L^-1 M^1/2 in x, then C = B B' in vec (its upper part). */
    for (c = 0; c < n; c++)
        for (j = 0; j < n; j++)
            x[j + c * n] *= sqrt(mvec[c] / g[j]);
    for (c = 0; c < n; c++)
        for (j = 0; j <= c; j++) {
            double v = 0.0;

            for (l = 0; l < n; l++)
                v += x[j + l * n] * x[c + l * n];
            vec[j + c * n] = v;
        }
    info = LAPACKE_dsyev(LAPACK_COL_MAJOR, 'V', 'U', (lapack_int)n, vec, (lapack_int)n, w2);
    if (info != 0)
        return tf_status_set(err, TF_ELAPACK, "dsyev failed (info = %d)", (int)info);
    /* mu ascending is w^2 descending: reversed, phi = L^-T D^-1/2 u (x is
     * free again and holds u). */
    memcpy(x, vec, n * n * sizeof *x);
    for (c = 0; c < n; c++) {
        const double *u = x + (n - 1 - c) * n;
        double *phi = vec + c * n;

        for (j = n; j-- > 0;) {
            double v = u[j] / sqrt(g[j]);

            for (l = j + 1; l < n; l++)
                v += a[l + j * n] / g[j] * phi[l];
            phi[j] = v;
        }
    }
    for (c = 0; c < n / 2; c++) {
        double t = w2[c];

        w2[c] = w2[n - 1 - c];
        w2[n - 1 - c] = t;
    }
    for (c = 0; c < n; c++)
        w2[c] = 1.0 / w2[c];
    return TF_OK;
}

/* Where the modes spread over more than TF_MODES_FLIP_SPREAD, the modes
 * w^2 below sqrt(w^2_min w^2_max) in w2 and vec are replaced by the
 * flipped pencil's (w^2_min its own: dsygv's lowest can even come out
 * negative, 1e-6 kg on 1e9 N/m beside 1e4 kg on 0.01 N/m); nothing changes
 * for a model with a spring-free part or one whose K is not its links'
 * (ground_springs). */
static int refine_low_modes(const tf_model *m, const tf_ss *ss, double *w2, double *vec, char *err)
{
    size_t n = ss->n_dof, i, j;
    double *a = NULL, *g = NULL, *x = NULL, *fw2 = NULL, *fvec = NULL, split;
    int rc = TF_OK;

    if (n < 2 || !(w2[n - 1] > 0.0) || (w2[0] > 0.0 && w2[n - 1] <= TF_MODES_FLIP_SPREAD * w2[0]))
        return TF_OK;
    a = malloc(n * n * sizeof *a);
    g = malloc(n * sizeof *g);
    x = malloc(n * n * sizeof *x);
    fw2 = malloc(n * sizeof *fw2);
    fvec = malloc(n * n * sizeof *fvec);
    if (!a || !g || !x || !fw2 || !fvec) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu modes", n);
        goto done;
    }
    if (!ground_springs(m, ss->kmat, n, g))
        goto done;
    for (j = 0; j < n; j++)
        for (i = 0; i < n; i++)
            a[i + j * n] = i == j ? 0.0 : -ss->kmat[i + j * n];
    if ((rc = flipped_modes(ss->mvec, a, g, n, x, fw2, fvec, err)) != TF_OK)
        goto done;
    split = sqrt(fw2[0]) * sqrt(w2[n - 1]);
    for (j = 0; j < n && fw2[j] < split; j++) {
        w2[j] = fw2[j];
        memcpy(vec + j * n, fvec + j * n, n * sizeof *vec);
    }
done:
    free(a);
    free(g);
    free(x);
    free(fw2);
    free(fvec);
    return rc;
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
    if (md->n_rigid == 0 && (rc = refine_low_modes(m, ss, w2, k, err)) != TF_OK)
        goto done;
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
