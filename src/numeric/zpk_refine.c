/* zpk_refine.c: roots far below the state matrix's scale, refined on det(s^2 M + s B + K). */
#include "tfgen/status.h"
#include "numeric/zpk_internal.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/*
 * A root whose error bound from eig or QZ, eps |A| / |s| relative (the
 * absolute error of a backward-stable eigensolver, for a well-conditioned
 * root), is above REFINE_REL is refined on the second-order problem
 * itself: a slow pole of a model whose dampers span many orders (|s| about
 * k / c_max while |A| is about c_max / m) keeps only the digits the two
 * scales leave in A (a 4.1e10 N s/m damper beside 1.7 N/m springs: 1.3e-7
 * relative; 3.1e300: the wrong sign), and Q(s) = s^2 M + s B + K, where
 * s B and K are of one size there, resolves it.  The poles are the roots
 * of det Q, an output's zeros those of the minor that its cofactor is.
 */
#define REFINE_REL 1e-10

/* A small model has every pole refined, flagged or not, while (poles) x
 * m^3 stays below this (about 27 masses): a pole the bound does not flag
 * can still be ill-conditioned in A (two close real poles of a heavily
 * damped mode), and det Q resolves it better.  On 80 random models of 2 to
 * 10 masses with springs from 0.1 to 1e6 N/m and dampers from 1e-3 to 1e5
 * N s/m the largest pole error against 100-digit eigenvalues went from
 * 1.8e-8 (eig) and 8.1e-9 (the flagged roots refined) to 4.0e-10, none
 * worse; the cost is a few thousand flops a pole on the paper's model. */
#define REFINE_ALL_WORK 1e6

/* Sweeps of the refinement before it gives up: from the solver's values
 * it converges in a few; a multiple root converges only linearly and is
 * refused. */
#define SWEEPS_MAX 60

/* A root has converged when its step is below 4 eps of its modulus, or
 * when the steps stop shrinking (to at most half the one before) while
 * below SETTLED_REL of it: then det Q(s) is resolved no finer near that
 * root, Q's assembly having rounded a soft link's stiffness into the sum
 * of stiff ones (a slow pole beside the double pole at 0 of a floating
 * body: 1.2e-12 relative, where eig of A gave 7e-10; on random models with
 * springs from 0.1 to 1e6 N/m and dampers from 1e-3 to 1e5 N s/m, 1e-10,
 * where eig gave 1.8e-8). */
#define SETTLED_REL 1e-8

/* Where the Aberth correction (the sum over the other roots) cancels the
 * slope to less than this relative, the step has no digits: a root that
 * started nearer another, already refined one than its own (two slow
 * roots whose solver values were both rounding) is first moved WALK
 * times as far from that root, sweep by sweep, until its own term shows. */
#define CANCEL 1e-8
#define WALK   1e8

/* The refinement's work, (roots refined) x m^3 for m x m minors, beyond
 * which the roots are refused instead: each step is a dense complex LU of
 * Q(s) and a solve with m right-hand sides, about 11 m^3 flops, so this is
 * some 1e11 flops over a few sweeps (tens of seconds); a 100-mass model
 * may refine 2000 roots, a 1000-mass one 2. */
#define REFINE_WORK 2e9

/*
 * A refined root is only as good as det Q resolves it: Q is assembled, so
 * each entry carries a rounding of eps times its terms, and where a stiff
 * link joins two masses the soft term that sets a slow root is rounded
 * away in the entries it shares with the stiff one (a 14.5 kg body hung
 * from a held mass by a 0.023 N s/m damper, its two masses joined by a
 * 1.4e8 N/m spring: the pole -c/m came out 2.8e-4 relative off, converged
 * to the root of the rounded Q).  To first order an entrywise change dQ
 * moves a simple root by -(u' dQ v) / (u' Q' v), u and v its left and
 * right null vectors, so eps (|u|' |Q| |v|) / |u' Q' v| bounds what the
 * assembly's rounding leaves of it, |Q| the moduli of the entries' terms.
 * A pole whose bound exceeds TRUST_REL of its modulus is refused, not
 * printed: on random models the bound was 4 to 25 times the error seen,
 * so this keeps the poles right to about 1e-7 and better.
 */
#define TRUST_REL 1e-6

/* Where root_bound takes Q's null vectors, relative to the root: near
 * enough that the vectors are the root's to about that many digits, and
 * off the root, where the rounded Q can be singular to the last bit. */
#define NULL_OFFSET 1e-8

/* The scale 2^-e of minor_at stays within 2^+-SCALE_EXP_MAX. */
#define SCALE_EXP_MAX 900

/* The largest magnitude among a[0..n). */
static double max_abs(const double *a, size_t n)
{
    double v = 0.0;
    size_t i;

    for (i = 0; i < n; i++)
        v = fmax(v, fabs(a[i]));
    return v;
}

/* The binary exponent of x > 0, or very negative for 0. */
static int exp2_of(double x)
{
    return x > 0.0 ? ilogb(x) : -4 * DBL_MAX_EXP;
}

/* The power of two 2^-e that minor_at scales Q(s) and Q'(s) by. */
static double minor_scale(const tf_ss *ss, double complex s)
{
    size_t nd = ss->n_dof;
    int es = exp2_of(cabs(s)), em = exp2_of(max_abs(ss->mvec, nd));
    int eb = exp2_of(max_abs(ss->bmat, nd * nd)), ek = exp2_of(max_abs(ss->kmat, nd * nd));
    int e = 2 * es + em;

    e = es + eb > e ? es + eb : e;
    e = ek > e ? ek : e;
    /* s = 0 with K = 0 (a damper-only model's root at 0) has no term at
     * all: any scale in range will do. */
    e = e < -SCALE_EXP_MAX ? -SCALE_EXP_MAX : e > SCALE_EXP_MAX ? SCALE_EXP_MAX : e;
    return ldexp(1.0, -e);
}

/*
 * Q(s) = s^2 M + s B + K without row dr and column dc (TF_NO_PICK: none)
 * into q and Q'(s) = 2 s M + B likewise into x, m x m (m = n_dof, or one
 * less), both times one power of two 2^-e: the largest term is then of
 * order 1, so that s B at a fast root of a 1e300 N s/m damper does not
 * overflow; tr(Q^-1 Q') does not change.
 */
static void minor_at(const tf_ss *ss, size_t dr, size_t dc, double complex s, double complex *q,
                     double complex *x, size_t m)
{
    size_t nd = ss->n_dof, i, j, ii, jj;
    double sc = minor_scale(ss, s);

    for (j = jj = 0; j < nd; j++) {
        if (j == dc)
            continue;
        for (i = ii = 0; i < nd; i++) {
            double complex sm, b;

            if (i == dr)
                continue;
            b = ss->bmat[i + j * nd] * sc;
            sm = i == j ? s * ss->mvec[i] * sc : 0.0;
            q[ii + jj * m] = (sm + b) * s + ss->kmat[i + j * nd] * sc;
            x[ii + jj * m] = 2.0 * sm + b;
            ii++;
        }
        jj++;
    }
}

/* d ln det Q(s) / ds = tr(Q(s)^-1 Q'(s)) of the minor into *t; q and x are
 * m^2 workspaces, piv m.  *exact is set where Q(s) is singular to the last
 * bit or the slope beyond a double (s is a root as far as can be told). */
static int logdet_slope(const tf_ss *ss, size_t dr, size_t dc, size_t m, double complex s,
                        double complex *q, double complex *x, lapack_int *piv, double complex *t,
                        int *exact, char *err)
{
    lapack_int lm = (lapack_int)m, info;
    size_t i;

    minor_at(ss, dr, dc, s, q, x, m);
    *exact = 0;
    *t = 0.0;
    for (i = 0; i < m * m; i++)
        if (!isfinite(creal(q[i])) || !isfinite(cimag(q[i])) || !isfinite(creal(x[i])) ||
            !isfinite(cimag(x[i])))
            return tf_status_set(err, TF_ENUMERIC,
                                 "s^2 M + s B + K is beyond the range of a double at |s| = %.3g",
                                 cabs(s));
    info = LAPACKE_zgetrf(LAPACK_COL_MAJOR, lm, lm, q, lm, piv);
    if (info > 0) {
        *exact = 1;
        return TF_OK;
    }
    if (info < 0 || LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', lm, lm, q, lm, piv, x, lm) != 0)
        return tf_status_set(err, TF_ELAPACK, "zgetrf/zgetrs failed refining a root");
    for (i = 0; i < m; i++)
        *t += x[i + i * m];
    /* At the root itself Q(s)^-1 Q' can leave the range of a double: the
     * Newton step is then below 1e-308. */
    *exact = !isfinite(creal(*t)) || !isfinite(cimag(*t));
    return TF_OK;
}

/* The first-order bound of TRUST_REL on the root s of the minor, relative
 * to |s|, into *bound: q, x (m^2) and piv (m) are workspaces, u and v 2m. */
static int root_bound(const tf_ss *ss, size_t dr, size_t dc, size_t m, double complex s,
                      double complex *q, double complex *x, lapack_int *piv, double complex *u,
                      double *bound, char *err)
{
    lapack_int lm = (lapack_int)m, info;
    size_t nd = ss->n_dof, i, j, ii, jj;
    double complex *v = u + m, uqv = 0.0;
    double sc, as = cabs(s), num = 0.0, umax = 0.0, vmax = 0.0;

    *bound = 0.0;
    /* The null vectors come from Q a little off the root (NULL_OFFSET). */
    minor_at(ss, dr, dc, s * (1.0 + NULL_OFFSET), q, x, m);
    sc = minor_scale(ss, s * (1.0 + NULL_OFFSET));
    if (as == 0.0)
        return TF_OK; /* the structural root at 0 */
    info = LAPACKE_zgetrf(LAPACK_COL_MAJOR, lm, lm, q, lm, piv);
    if (info > 0) {
        /* Singular to the last bit there too: a zero pivot made a rounding
         * of the largest stands for it, so that the solves below still
         * return the null directions (what inverse iteration converges to). */
        double umx = 0.0;

        for (i = 0; i < m; i++)
            umx = fmax(umx, cabs(q[i + i * m]));
        for (i = 0; i < m; i++)
            if (q[i + i * m] == 0.0)
                q[i + i * m] = umx > 0.0 ? DBL_EPSILON * umx : 1.0;
        info = 0;
    }
    for (i = 0; i < m; i++)
        u[i] = v[i] = 1.0;
    /* One step of inverse iteration each way from Q's LU at the root. */
    if (info < 0 || LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'N', lm, 1, q, lm, piv, v, lm) != 0 ||
        LAPACKE_zgetrs(LAPACK_COL_MAJOR, 'T', lm, 1, q, lm, piv, u, lm) != 0)
        return tf_status_set(err, TF_ELAPACK, "zgetrf/zgetrs failed bounding a root");
    for (i = 0; i < m; i++) {
        umax = fmax(umax, cabs(u[i]));
        vmax = fmax(vmax, cabs(v[i]));
    }
    if (!(umax > 0.0 && vmax > 0.0 && isfinite(umax) && isfinite(vmax)))
        return TF_OK;
    for (i = 0; i < m; i++) {
        u[i] /= umax;
        v[i] /= vmax;
    }
    for (j = jj = 0; j < nd; j++) {
        if (j == dc)
            continue;
        for (i = ii = 0; i < nd; i++) {
            double aq;

            if (i == dr)
                continue;
            /* Scaled term by term: s B alone can overflow (a 1e300 damper). */
            aq = sc * fabs(ss->kmat[i + j * nd]) + as * (sc * fabs(ss->bmat[i + j * nd])) +
                 (i == j ? as * (as * (sc * ss->mvec[i])) : 0.0);
            num += cabs(u[ii]) * aq * cabs(v[jj]);
            uqv += u[ii] * x[ii + jj * m] * v[jj];
            ii++;
        }
        jj++;
    }
    *bound = cabs(uqv) > 0.0 ? DBL_EPSILON * num / (cabs(uqv) * as) : HUGE_VAL;
    return TF_OK;
}

/* The index of root[i]'s conjugate partner (the solvers give exact
 * conjugates), or i for a real root. */
static size_t partner(const double complex *root, size_t n, size_t i)
{
    size_t k;

    for (k = 0; cimag(root[i]) != 0.0 && k < n; k++)
        if (k != i && root[k] == conj(root[i]))
            return k;
    return i;
}

/* Whether root s is refined (see REFINE_REL, and all of them with all);
 * a pair counts once, through its member above the axis. */
static int at_risk(double complex s, double norm, int all)
{
    return (all || DBL_EPSILON * norm > REFINE_REL * cabs(s)) && cimag(s) >= 0.0;
}

/* tf_zpk_refine_roots on the m x m minor, every root from `from` on with
 * all, else the flagged ones. */
static int refine(const tf_ss *ss, size_t dr, size_t dc, size_t m, double complex *root, size_t n,
                  size_t from, double norm, int all, const char *what, char *err)
{
    size_t i, j, count = 0, *idx = NULL, *mate = NULL, sweep;
    double complex *q = NULL, *x = NULL, *uv = NULL; /* uv: root_bound's null vectors */
    double *last = NULL;                             /* each refined root's last step, or -1 */
    lapack_int *piv = NULL;
    int rc = TF_OK, done = 0;

    for (i = from; i < n; i++)
        count += at_risk(root[i], norm, all);
    if (count == 0 || m == 0)
        return TF_OK;
    if ((double)count * (double)m * (double)m * (double)m > REFINE_WORK)
        return tf_status_set(err, TF_ENUMERIC,
                             "%zu %ss are below the rounding of the state matrix (|A| = %.3g): "
                             "refining them on s^2 M + s B + K (%zu dense LUs of %zu masses a "
                             "sweep) is beyond the limit of %.0e roots x masses^3; the model's "
                             "time scales span more orders than double precision resolves",
                             count, what, norm, count, m, REFINE_WORK);
    q = malloc(m * m * sizeof *q);
    x = malloc(m * m * sizeof *x);
    piv = malloc(m * sizeof *piv);
    uv = malloc(2 * m * sizeof *uv);
    idx = malloc(count * sizeof *idx);
    mate = malloc(count * sizeof *mate);
    last = malloc(count * sizeof *last);
    if (q == NULL || x == NULL || piv == NULL || uv == NULL || idx == NULL || mate == NULL ||
        last == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    for (i = from, count = 0; i < n; i++)
        if (at_risk(root[i], norm, all)) {
            idx[count] = i;
            last[count] = -1.0;
            mate[count++] = partner(root, n, i);
        }
    for (sweep = 0; sweep < SWEEPS_MAX && !done; sweep++) {
        done = 1;
        for (j = 0; j < count; j++) {
            double complex s = root[idx[j]], t, others = 0.0, step, pull = 0.0, near = 0.0;
            int exact;

            if ((rc = logdet_slope(ss, dr, dc, m, s, q, x, piv, &t, &exact, err)) != TF_OK)
                goto done;
            if (exact)
                continue;
            for (i = 0; i < n; i++)
                if (i != idx[j] && s != root[i]) {
                    double complex d = 1.0 / (s - root[i]);

                    others += d;
                    if (cabs(d) > cabs(pull))
                        pull = d, near = root[i];
                }
            if (!(cabs(t - others) > CANCEL * (cabs(t) + cabs(others)))) {
                /* Nearer another root than its own by more than the digits
                 * of a double: t and others cancel.  Away from that root
                 * (WALK times as far), and again next sweep. */
                s = s == near ? near + (near != 0.0 ? near : DBL_MIN) : near + WALK * (s - near);
                done = 0;
                last[j] = -1.0;
                root[idx[j]] = s;
                if (mate[j] != idx[j])
                    root[mate[j]] = conj(s);
                continue;
            }
            step = -1.0 / (t - others);
            if (cimag(s) == 0.0)
                step = creal(step); /* Q(s) is real on the real axis */
            s += step;
            if (!isfinite(creal(s)) || !isfinite(cimag(s))) {
                done = 0;
                sweep = SWEEPS_MAX;
                break;
            }
            done &= cabs(step) <= 4.0 * DBL_EPSILON * cabs(s) ||
                    (last[j] >= 0.0 && cabs(step) > 0.5 * last[j] &&
                     cabs(step) <= SETTLED_REL * cabs(s));
            last[j] = cabs(step);
            root[idx[j]] = s;
            if (mate[j] != idx[j])
                root[mate[j]] = conj(s);
        }
    }
    /* Two roots on one: the refinement lost one (an exact 0 twice is a
     * structural double root, which it leaves alone). */
    for (j = 0; done && j < count; j++)
        for (i = 0; i < n; i++)
            if (i != idx[j] && root[idx[j]] != 0.0 &&
                cabs(root[i] - root[idx[j]]) <= 8.0 * DBL_EPSILON * cabs(root[i]))
                done = 0;
    /* What the assembly's rounding leaves of each refined pole (TRUST_REL).
     * Not of the zeros: a minor's structural zero at 0 (a damper-only part
     * of the clamped body) comes out as rounding, about 1e-15, whose bound
     * relative to itself is above 1 while the response it shapes is
     * right. */
    for (j = 0; done && dr == TF_NO_PICK && j < count; j++) {
        double bound;

        if ((rc = root_bound(ss, dr, dc, m, root[idx[j]], q, x, piv, uv, &bound, err)) != TF_OK)
            goto done;
        if (!(bound <= TRUST_REL)) {
            char how[48];

            if (isfinite(bound))
                snprintf(how, sizeof how, "resolved only to %.1e relative", bound);
            else
                snprintf(how, sizeof how, "not resolved at all");
            rc = tf_status_set(err, TF_ENUMERIC,
                               "the %s %.6g%+.6gj is %s by s^2 M + s B + K as a double "
                               "holds it (stiff links beside the soft terms that set it): the "
                               "model's time scales span more orders than double precision "
                               "resolves",
                               what, creal(root[idx[j]]), cimag(root[idx[j]]), how);
            goto done;
        }
    }
    if (!done)
        rc = tf_status_set(err, TF_ENUMERIC,
                           "%zu %s%s near 0 below the rounding of the state matrix (|A| = %.3g) "
                           "could not be refined on s^2 M + s B + K: the model's time scales span "
                           "more orders than double precision resolves",
                           count, what, count > 1 ? "s" : "", norm);
    else
        tf_zpk_sort_roots(root, n);
done:
    free(q);
    free(x);
    free(uv);
    free(piv);
    free(idx);
    free(mate);
    free(last);
    return rc;
}

int tf_zpk_refine_roots(const tf_ss *ss, size_t dr, size_t dc, double complex *root, size_t n,
                        size_t from, double norm, const char *what, char *err)
{
    size_t m = ss->n_dof - (dr == TF_NO_PICK ? 0 : 1);
    double complex *keep;
    int rc;

    /* Every pole of a small model (REFINE_ALL_WORK); zeros only where
     * flagged: a cluster of close zeros (the paper's near -14.7) is no
     * better resolved by the minor's determinant than by the pencils. */
    if (dr != TF_NO_PICK ||
        (double)(n - from) * (double)m * (double)m * (double)m > REFINE_ALL_WORK)
        return refine(ss, dr, dc, m, root, n, from, norm, 0, what, err);
    if ((keep = malloc((n ? n : 1) * sizeof *keep)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    memcpy(keep, root, n * sizeof *keep);
    rc = refine(ss, dr, dc, m, root, n, from, norm, 1, what, err);
    if (rc == TF_ENUMERIC) {
        /* An unflagged pole that det Q does not resolve better keeps the
         * solver's value, within its bound; the flagged ones are refined
         * alone. */
        memcpy(root, keep, n * sizeof *keep);
        rc = refine(ss, dr, dc, m, root, n, from, norm, 0, what, err);
    }
    free(keep);
    return rc;
}
