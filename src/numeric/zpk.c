/* zpk.c: the factored form of each output: poles, gain and zeros put together; value, phase. */
#include "tfgen/zpk.h"
#include "tfgen/graph.h"
#include "tfgen/status.h"
#include "numeric/zpk_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/*
 * Without dampers H(s) is a function of s^2, so its zeros come as z, -z:
 * pairs on the imaginary axis, real pairs +-sigma, or quadruples.  A zero
 * within TF_AXIS_TOL |z| of the axis is put on it: rounding leaves axis
 * zeros 1e-15 |z| off it (1e-8 |z| for a double one) on either side, and
 * the side decides which way the phase turns at the antiresonance; a true
 * quadruple that close to the axis is not resolved from a double axis zero
 * in double precision anyway.
 */
#define TF_AXIS_TOL 1e-9

static void axis_zeros(double complex *zero, size_t nz)
{
    size_t i;

    for (i = 0; i < nz; i++)
        if (fabs(creal(zero[i])) <= TF_AXIS_TOL * cabs(zero[i]))
            zero[i] = CMPLX(0.0, cimag(zero[i]));
}

/*
 * The n - r finite zeros of output k into zero[0..n-r).  The structured
 * split (tf_zpk_split_zeros) is used where it applies and finds exactly n - r
 * zeros; otherwise the whole system pencil.  With on_axis (an undamped
 * model) the zeros next to the imaginary axis are put on it (axis_zeros).
 */
static int output_zeros(const tf_ss *ss, size_t k, size_t r, int on_axis, double complex *zero,
                        char *err)
{
    size_t n = ss->n, nz = 0;
    tf_graph *g = NULL;
    char msg[TF_ERRLEN];
    int rc;

    if (tf_zpk_ss_graph(ss, &g) != TF_OK)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    /* The split needs one force and one displacement: a row that is not a
     * pick (a relative motion, a force) takes the whole pencil. */
    rc = ss->output[k] == TF_NO_PICK
             ? TF_EINPUT
             : tf_zpk_split_zeros(ss, g, ss->force, ss->output[k], zero, &nz, n - r, msg);
    if (rc == TF_ENOMEM) {
        tf_status_set(err, rc, "out of memory");
        goto done;
    }
    if (rc != TF_OK || nz != n - r)
        rc = tf_zpk_best_zeros(n, ss->a, ss->b, ss->c + k * n, r, zero, msg);
    if (rc == TF_OK && on_axis)
        axis_zeros(zero, n - r);
    if (rc == TF_OK)
        tf_zpk_sort_roots(zero, n - r);
    else
        tf_status_set(err, rc, "output %zu: %s", k + 1, msg);
done:
    tf_graph_free(g);
    return rc;
}

/*
 * A row that sees less than all of the motion at 0 (tf_freqresp_origin_order)
 * has exact zeros at 0 that cancel those poles: n_zero_poles - order of
 * them.  The pencil puts them at about sqrt(eps) |A| from 0; the count is
 * structural, so the nearest are set to exactly 0, as the poles are
 * (TF_ZERO_POLE_TOL of anorm = |A|, tf_ss_norm1).
 */
static int origin_zeros(const tf_ss *ss, double anorm, size_t k, int order, double complex *zero,
                        size_t nz, char *err)
{
    size_t want = ss->n_zero_poles - (size_t)order, i, j;
    double lim = TF_ZERO_POLE_TOL * anorm;

    if (want > nz)
        return tf_status_set(err, TF_ENUMERIC, "output %zu: %zu zeros at 0 expected, %zu found",
                             k + 1, want, nz);
    for (i = 0; i < want; i++) {
        size_t best = i;

        for (j = i + 1; j < nz; j++)
            if (cabs(zero[j]) < cabs(zero[best]))
                best = j;
        if (cabs(zero[best]) > lim)
            return tf_status_set(err, TF_ENUMERIC,
                                 "output %zu: a zero at 0 was found at |z| = %.3g, beyond the "
                                 "tolerance %.3g",
                                 k + 1, cabs(zero[best]), lim);
        zero[best] = zero[i];
        zero[i] = 0.0;
    }
    return TF_OK;
}

/* The order of the pole at 0 each row sees (all 0 without rows or zero poles). */
static int row_orders(const tf_ss *ss, int *order, char *err)
{
    tf_freqresp *w = NULL;
    size_t k;
    int rows = 0, rc;

    for (k = 0; k < ss->p; k++) {
        order[k] = (int)(ss->n_zero_poles > 2 ? 2 : ss->n_zero_poles);
        rows |= ss->output[k] == TF_NO_PICK;
    }
    if (!rows || ss->n_zero_poles == 0)
        return TF_OK;
    if ((rc = tf_freqresp_alloc(ss, TF_FREQ_HESS, &w, err)) != TF_OK)
        return rc;
    for (k = 0; k < ss->p; k++)
        order[k] = ss->output[k] == TF_NO_PICK ? tf_freqresp_origin_order(w, k) : -1;
    tf_freqresp_free(w);
    return TF_OK;
}

int tf_zpk_build_poles(const tf_ss *ss, tf_zpk **out, char *err)
{
    tf_zpk *z = calloc(1, sizeof *z);
    int rc;

    *out = NULL;
    if (z == NULL || (z->pole = malloc((ss->n ? ss->n : 1) * sizeof *z->pole)) == NULL) {
        free(z);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    z->n = ss->n;
    z->n_zero_poles = ss->n_zero_poles;
    z->n_floating = ss->n_floating;
    z->undamped = tf_zpk_undamped(ss);
    if ((rc = tf_zpk_poles(ss, z->pole, err)) != TF_OK) {
        tf_zpk_free(z);
        return rc;
    }
    *out = z;
    return TF_OK;
}

/* What build() makes: every root (tf_zpk_build), the zeros alone (the
 * poles NAN, tf_zpk_build_zeros), or every root with the refinement's
 * failures kept rough (tf_zpk_build_rough). */
enum { BUILD_ALL, BUILD_ZEROS, BUILD_ROUGH };

static int build(const tf_ss *ss, tf_quantity q, int what, tf_zpk **out, char *err)
{
    tf_zpk *z = calloc(1, sizeof *z);
    size_t n = ss->n, k, i, extra = q == TF_ACC ? 2 : q == TF_VEL ? 1 : 0;
    double anorm = tf_ss_norm1(ss); /* |A|, the scale of the zeros' rounding */
    double complex *keep = NULL;    /* rough: one output's zeros before their refinement */
    char msg[TF_ERRLEN];
    int rc = TF_OK, *order = NULL;

    *out = NULL;
    if (z == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    z->n = n;
    z->p = ss->p;
    z->quantity = q;
    z->n_zero_poles = ss->n_zero_poles;
    z->n_floating = ss->n_floating;
    z->pole = malloc(n * sizeof *z->pole);
    z->zero = malloc(ss->p * n * sizeof *z->zero);
    z->n_zero = malloc(ss->p * sizeof *z->n_zero);
    z->gain = malloc(ss->p * sizeof *z->gain);
    z->reldeg = malloc(ss->p * sizeof *z->reldeg);
    if (!z->pole || !z->zero || !z->n_zero || !z->gain || !z->reldeg) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto fail;
    }
    z->undamped = tf_zpk_undamped(ss);
    if ((order = malloc((ss->p ? ss->p : 1) * sizeof *order)) == NULL ||
        (what == BUILD_ROUGH && (keep = malloc((n ? n : 1) * sizeof *keep)) == NULL)) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto fail;
    }
    for (i = 0; i < n && what == BUILD_ZEROS; i++)
        z->pole[i] = NAN;
    if (what == BUILD_ALL)
        rc = tf_zpk_poles(ss, z->pole, err);
    else if (what == BUILD_ROUGH)
        rc = tf_zpk_poles_rough(ss, z->pole, z->rough, err);
    if (rc != TF_OK || (rc = row_orders(ss, order, err)) != TF_OK)
        goto fail;
    for (k = 0; k < ss->p; k++) {
        double complex *zk = z->zero + k * n;
        size_t r = 0;

        int gexp = 0;

        if ((rc = tf_zpk_markov(n, ss->a, ss->b, ss->c + k * n, &r, &z->gain[k], &gexp, msg)) !=
            TF_OK) {
            tf_status_set(err, rc, "output %zu: %s", k + 1, msg);
            goto fail;
        }
        z->gain[k] = ldexp(z->gain[k], gexp);
        if (!isfinite(z->gain[k]) || z->gain[k] == 0.0) {
            rc = tf_status_set(err, TF_ENUMERIC,
                               "output %zu: the gain c A^(r-1) b (r = %zu) is beyond the range of "
                               "double precision",
                               k + 1, r);
            goto fail;
        }
        /* Velocity and acceleration: s and s^2 times the displacement. */
        for (i = 0; i < extra; i++)
            zk[i] = 0.0;
        if ((rc = output_zeros(ss, k, r, z->undamped, zk + extra, err)) != TF_OK)
            goto fail;
        /* A picked mass's zeros are the roots of the minor of Q(s) its
         * cofactor is: the slow ones of stiff dampers are refined there
         * (zpk_refine.c); an undamped model's come exact from the
         * symmetric problems. */
        if (ss->output[k] != TF_NO_PICK && !z->undamped) {
            /* Rough: the solver's zeros back where the refinement fails. */
            if (keep != NULL)
                memcpy(keep, zk + extra, (n - r) * sizeof *keep);
            rc = tf_zpk_refine_roots(ss, ss->output[k], ss->force, zk + extra, n - r, 0, anorm,
                                     "zero", msg);
            if (rc == TF_ENUMERIC && keep != NULL) {
                memcpy(zk + extra, keep, (n - r) * sizeof *keep);
                if (z->rough[0] == '\0')
                    tf_status_set(z->rough, rc, "output %zu: %s", k + 1, msg);
                rc = TF_OK;
            }
            if (rc != TF_OK) {
                tf_status_set(err, rc, "output %zu: %s", k + 1, msg);
                goto fail;
            }
        }
        if (ss->output[k] == TF_NO_PICK &&
            (rc = origin_zeros(ss, anorm, k, order[k], zk + extra, n - r, err)) != TF_OK)
            goto fail;
        if (ss->output[k] == TF_NO_PICK)
            tf_zpk_sort_roots(zk + extra, n - r);
        z->n_zero[k] = n - r + extra;
        z->reldeg[k] = r - extra;
    }
    free(order);
    free(keep);
    *out = z;
    return TF_OK;
fail:
    free(order);
    free(keep);
    tf_zpk_free(z);
    return rc;
}

int tf_zpk_build(const tf_ss *ss, tf_quantity q, tf_zpk **out, char *err)
{
    return build(ss, q, BUILD_ALL, out, err);
}

int tf_zpk_build_zeros(const tf_ss *ss, tf_quantity q, tf_zpk **out, char *err)
{
    return build(ss, q, BUILD_ZEROS, out, err);
}

int tf_zpk_build_rough(const tf_ss *ss, tf_quantity q, tf_zpk **out, char *err)
{
    return build(ss, q, BUILD_ROUGH, out, err);
}

int tf_zpk_for_quantity(const tf_zpk *z, tf_quantity q, tf_zpk **out, char *err)
{
    size_t n = z->n, extra = q == TF_ACC ? 2 : q == TF_VEL ? 1 : 0, k, i;
    tf_zpk *c;

    *out = NULL;
    if (z->quantity != TF_DISP || z->what != NULL || z->unit != NULL)
        return tf_status_set(err, TF_EINPUT,
                             "a quantity's form is made from a force's "
                             "displacement form");
    for (k = 0; k < z->p; k++)
        if (z->n_zero[k] + extra > n)
            return tf_status_set(err, TF_EINPUT,
                                 "output %zu: relative degree %zu is below the quantity's %zu",
                                 k + 1, z->reldeg[k], extra);
    if ((c = calloc(1, sizeof *c)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    *c = *z;
    c->quantity = q;
    c->what = c->unit = NULL;
    c->pole = malloc((n ? n : 1) * sizeof *c->pole);
    c->zero = malloc((z->p > 0 && n > 0 ? z->p * n : 1) * sizeof *c->zero);
    c->n_zero = malloc((z->p ? z->p : 1) * sizeof *c->n_zero);
    c->gain = malloc((z->p ? z->p : 1) * sizeof *c->gain);
    c->reldeg = malloc((z->p ? z->p : 1) * sizeof *c->reldeg);
    if (!c->pole || !c->zero || !c->n_zero || !c->gain || !c->reldeg) {
        tf_zpk_free(c);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    memcpy(c->pole, z->pole, n * sizeof *c->pole);
    memcpy(c->gain, z->gain, z->p * sizeof *c->gain);
    /* As tf_zpk_build puts them: the quantity's exact zeros at 0 first. */
    for (k = 0; k < z->p; k++) {
        double complex *ck = c->zero + k * n;

        for (i = 0; i < extra; i++)
            ck[i] = 0.0;
        memcpy(ck + extra, z->zero + k * n, z->n_zero[k] * sizeof *ck);
        c->n_zero[k] = z->n_zero[k] + extra;
        c->reldeg[k] = z->reldeg[k] - extra;
    }
    *out = c;
    return TF_OK;
}

void tf_zpk_free(tf_zpk *z)
{
    if (z == NULL)
        return;
    free(z->pole);
    free(z->zero);
    free(z->n_zero);
    free(z->gain);
    free(z->reldeg);
    free(z->what);
    free(z->unit);
    free(z);
}

double complex tf_zpk_eval(const tf_zpk *z, size_t k, double omega)
{
    const double complex *zk = z->zero + k * z->n, s = CMPLX(0.0, omega);
    double complex h = z->gain[k];
    size_t i, nz = z->n_zero[k];

    for (i = 0; i < z->n; i++) {
        if (i < nz)
            h *= s - zk[i];
        h /= s - z->pole[i];
    }
    return h;
}

/* Phase (degrees) of jw - r on the branch continuous over w > 0. */
static double factor_phase(double complex r, double omega)
{
    double t = atan2(omega - cimag(r), -creal(r)) * (180.0 / M_PI);

    /* For a root in the right half plane jw - r crosses the negative real
     * axis at w = Im r; the branch (90, 270) keeps it continuous. */
    if (creal(r) > 0.0 && t < 0.0)
        t += 360.0;
    return t;
}

/*
 * factor_phase puts each right-half-plane root on (90, 270), so a pair of
 * them adds 360 at w -> 0, where (jw - r)(jw - conj r) tends to |r|^2 > 0
 * and the principal phase is 0.  Each pair is taken back by 360, so that a
 * non-minimum-phase pair starts at 0 like MATLAB's and scipy's curves do
 * (an odd root left over keeps its 180: the sign it gives H(0)).  The
 * factored form (fastresp.c) uses the same branches.
 */
double tf_zpk_phase(const tf_zpk *z, size_t k, double omega)
{
    const double complex *zk = z->zero + k * z->n;
    double ph = z->gain[k] < 0.0 ? -180.0 : 0.0;
    size_t i, rhp_zeros = 0, rhp_poles = 0;

    for (i = 0; i < z->n_zero[k]; i++) {
        ph += factor_phase(zk[i], omega);
        rhp_zeros += creal(zk[i]) > 0.0;
    }
    for (i = 0; i < z->n; i++) {
        ph -= factor_phase(z->pole[i], omega);
        rhp_poles += creal(z->pole[i]) > 0.0;
    }
    return ph - 360.0 * ((double)(rhp_zeros / 2) - (double)(rhp_poles / 2));
}

double tf_zpk_zeta(double complex p)
{
    /* + 0.0: an undamped pole (Re p = +0) has zeta 0, not -0. */
    return -creal(p) / cabs(p) + 0.0;
}
