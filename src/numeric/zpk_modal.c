/* zpk_modal.c: a large model's poles from its undamped modes, iterated on the sparse pencil. */
#include "tfgen/sparse.h"
#include "tfgen/status.h"
#include "tfgen/zpk.h"
#include "numeric/zpk_internal.h"

#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

/*
 * The damped poles come from the undamped modes: M phi'' + K phi = 0 has
 * real modes phi_j (M-orthonormal) at w_j^2 = lambda_j, the eigenvalues of
 * the symmetric M^-1/2 K M^-1/2, which dsyevd gives for a fraction of the
 * nonsymmetric eig of the 2n-state A.  Each pole is then the root of the
 * quadratic pencil Q(s) = s^2 M + s B + K nearest the mode's estimate,
 * the root of phi' Q(s) phi = s^2 + s phi' B phi + lambda (exact under
 * proportional damping), found by the Rayleigh-quotient iteration for
 * nonlinear eigenproblems (Ruhe 1973; Lancaster 1966 for the Rayleigh
 * functional): x <- Q(s)^-1 Q'(s) x, then s <- the root of x' Q(s) x = 0
 * nearest s, plain transposes since Q is complex symmetric, which makes the
 * convergence cubic near a simple pole.  Each step is one sparse
 * factorisation of Q(s), O(masses) on a tree of links.
 */

/* Steps of one pole's iteration before it is given up (and the dense
 * path taken): from the modal estimate it settles in 3 to 6. */
#define ITER_MAX 40

/* Steps (sparse factorisations) of the iterations, per mode, that each job
 * of modes (all_mode_poles) may take, and the clusters what the jobs
 * leave: the modal poles take 3 to 5 a mode where they succeed; a model that
 * needs more (heavy dampers coupling many modes: 16 a mode on an 80-mass
 * chain with three 1000-fold dampers, which then failed) is left to the
 * dense path before the attempt costs more than the dense eig itself. */
#define STEP_BUDGET 8

/* A pole has converged when its step is below 4 eps of its modulus, or
 * when the steps stop shrinking (to at most half the one before) while
 * below SETTLED_REL of it: Q(s) is resolved no finer there. */
#define SETTLED_REL 1e-10

/* To first order the assembly's rounding of Q moves a simple pole by at
 * most eps |x|' |Q| |x| / |x' Q'(s) x| (x its null vector, |Q| the moduli
 * of the links' terms): a pole with a bound above TRUST_REL of its
 * modulus is left to the dense path, which refines or refuses it
 * (zpk_refine.c, whose TRUST_REL this is). */
#define TRUST_REL 1e-6

/* Two poles closer than this (relative) are taken for one pole found
 * twice, a mode's iteration having gone to a neighbour's pole: the dense
 * path decides.  Converged poles agree to about 1e-13, so two distinct
 * poles this close are rare, and then only cost the dense path. */
#define DISTINCT_REL 1e-8

/* Modes whose poles are untrusted (an iteration failed, or found a pole
 * another mode found) are computed again with CLUSTER_PAD neighbours
 * either side, together (cluster_poles), in runs of at most CLUSTER_MAX
 * modes; those still untrusted then with 4 times the pad, up to
 * CLUSTER_PAD_MAX.  A longer run, or what is left untrusted, goes to the
 * dense path. */
#define CLUSTER_PAD     2
#define CLUSTER_PAD_MAX 32
#define CLUSTER_MAX     64

/* A pole iterated from an underdamped estimate with an imaginary part
 * below REAL_REL of its modulus is real, its imaginary part rounding of
 * the complex iteration (3e-14 relative seen on a 200-mass chain). */
#define REAL_REL 1e-8

/* The sum of the 2n poles is -trace(M^-1 B) exactly; the computed poles
 * must give it to SUM_REL of the sum of their moduli (each pole's error
 * is a few eps of its modulus).  A lost or doubled pole changes the sum
 * by the difference of two poles. */
#define SUM_REL 1e-9

/* The product of the poles is det K / det M = prod lambda_j: in logs,
 * sum 2 ln |s_j| = sum ln lambda_j, to PRODUCT_ABS plus the rounding of
 * the eigenvalues, each accurate to about eps lambda_max absolute (so
 * ln lambda_j to eps lambda_max / lambda_j), taken 64 times over. */
#define PRODUCT_ABS 1e-9

/* The root of a z^2 + b z + c nearest s (a != 0), by the form that does
 * not cancel. */
static double complex nearest_root(double complex a, double complex b, double complex c,
                                   double complex s)
{
    double complex d = csqrt(b * b - 4.0 * a * c), q, r1, r2;

    q = -0.5 * (creal(conj(b) * d) >= 0.0 ? b + d : b - d);
    if (q == 0.0)
        return 0.0;
    r1 = q / a;
    r2 = c / q;
    return cabs(r1 - s) <= cabs(r2 - s) ? r1 : r2;
}

/* Scales x (n (re, im) pairs) to a largest component of about 1, so that
 * repeated solves near a pole never overflow. */
static void normalise(double *x, size_t n)
{
    double big = 0.0;
    size_t i;

    for (i = 0; i < 2 * n; i++)
        big = fmax(big, fabs(x[i]));
    if (big > 0.0 && isfinite(big))
        for (i = 0; i < 2 * n; i++)
            x[i] /= big;
}

/* The plain bilinear form x' y of two pencil vectors (n (re, im) pairs). */
static double complex dot(const double *x, const double *y, size_t n)
{
    double complex d = 0.0;
    size_t i;

    for (i = 0; i < n; i++)
        d += CMPLX(x[2 * i], x[2 * i + 1]) * CMPLX(y[2 * i], y[2 * i + 1]);
    return d;
}

/* y = Q'(s) x = 2 s M x + B x from mx = M x and bx = B x (n (re, im)
 * pairs each), into bx. */
static void pencil_deriv(double complex s, const double *mx, double *bx, size_t n)
{
    size_t i;

    for (i = 0; i < n; i++) {
        double complex y = 2.0 * s * CMPLX(mx[2 * i], mx[2 * i + 1]);

        bx[2 * i] += creal(y);
        bx[2 * i + 1] += cimag(y);
    }
}

/* Whether the pole s, just moved by step after a step prev, is already
 * converged: the iteration converges at least quadratically near a simple
 * pole (cubically where Q is complex symmetric), so with r = step / |s|
 * and the observed rate c = r / r_prev^2, the next step would be about
 * c r^2 of |s|; when that is under eps / 4 the step it would cost is
 * skipped.  From a modal estimate 1e-3 off, a step of 1e-9 then ends the
 * iteration, where waiting for a step below 4 eps took one more
 * factorisation.  Only below EARLY_REL, and with a previous step. */
#define EARLY_REL 1e-6

static int settled(double step, double prev, double complex s)
{
    double r = step / cabs(s), rp = prev / cabs(s);

    return isfinite(rp) && rp > 0.0 && r <= EARLY_REL &&
           (r / (rp * rp)) * r * r <= 0.25 * DBL_EPSILON;
}

/*
 * Iterates the pole *s from its estimate and the mode's vector x (n
 * (re, im) pairs; bx, mx scratch as long, or with have_bm already B x and
 * M x); *ok says whether it converged to a pole the assembly resolves
 * (TRUST_REL).  A status other than TF_OK is a failure of the solver
 * itself; a singular Q(s) is no convergence here (the dense path then
 * decides).
 */
static int iterate(tf_sparse *sp, size_t n, double *x, double *bx, double *mx, int have_bm,
                   size_t *left, double complex *s, int *ok, char *err)
{
    double complex f[3], d, newton;
    double mod[3], as, prev = HUGE_VAL, step;
    size_t it;
    int rc;

    *ok = 0;
    if (!have_bm)
        tf_sparse_pencil_forms(sp, x, f, mod, bx, mx);
    for (it = 0; it < ITER_MAX; it++) {
        double complex next;

        if (*left == 0)
            return TF_OK;
        (*left)--;
        pencil_deriv(*s, mx, bx, n);
        memcpy(mx, x, 2 * n * sizeof *x); /* x before the step, for newton */
        memcpy(x, bx, 2 * n * sizeof *x);
        rc = tf_sparse_pencil_solve(sp, *s, 0, x, err);
        if (rc == TF_ENUMERIC)
            return TF_OK;
        if (rc != TF_OK)
            return rc;
        newton = *s - dot(mx, mx, n) / dot(mx, x, n);
        normalise(x, n);
        tf_sparse_pencil_forms(sp, x, f, mod, bx, mx);
        if (f[0] == 0.0 || !isfinite(cabs(f[0]) + cabs(f[1]) + cabs(f[2])))
            return TF_OK;
        next = nearest_root(f[0], f[1], f[2], *s);
        /* A real pole's vector far from converged can give the Rayleigh
         * functional two complex roots: the plain Newton step (nonlinear
         * inverse iteration, normalised on the vector before the step)
         * stays on the axis. */
        if (cimag(*s) == 0.0 && cimag(next) != 0.0)
            next = creal(newton);
        step = cabs(next - *s);
        *s = next;
        if (!isfinite(step))
            return TF_OK;
        if (step <= 4.0 * DBL_EPSILON * cabs(*s) ||
            (step <= SETTLED_REL * cabs(*s) && step > 0.5 * prev) || settled(step, prev, *s))
            break;
        prev = step;
    }
    if (it == ITER_MAX)
        return TF_OK;
    /* The bound on what the assembly's rounding leaves of the pole, from
     * the forms of the last vector (bx and mx are still its B x, M x). */
    as = fabs(creal(*s)) + fabs(cimag(*s));
    pencil_deriv(*s, mx, bx, n);
    d = dot(x, bx, n);
    *ok = cabs(d) > 0.0 &&
          DBL_EPSILON * ((as * mod[0] + mod[1]) * as + mod[2]) / cabs(d) <= TRUST_REL * cabs(*s);
    return TF_OK;
}

/* Whether the 2 nd poles pass the checks against the model: their sum
 * and their product (lambda: the nd undamped eigenvalues). */
static int checks_pass(const tf_ss *ss, const double complex *pole, const double *lambda, size_t nd)
{
    double trace = 0.0, sum = 0.0, mods = 0.0, logs = 0.0, logl = 0.0, slack = 0.0, lmax = 0.0;
    size_t i, j, n = 2 * nd;

    for (j = 0; j < nd; j++)
        lmax = fmax(lmax, lambda[j]);
    for (j = 0; j < nd; j++) {
        trace += ss->bmat[j + j * nd] / ss->mvec[j];
        logl += log(lambda[j]);
        slack += 64.0 * DBL_EPSILON * lmax / lambda[j];
    }
    for (i = 0; i < n; i++) {
        sum += creal(pole[i]);
        mods += cabs(pole[i]);
        logs += log(cabs(pole[i]));
    }
    return fabs(sum + trace) <= SUM_REL * mods && fabs(logs - logl) <= PRODUCT_ABS + slack;
}

/* A pole's modulus and index, for sorting. */
typedef struct {
    double mod;
    size_t i;
} ranked;

/* The workspace of one model's modal poles. */
typedef struct {
    const tf_ss *ss;
    tf_sparse *sp;
    size_t nd;
    double *phi;            /* nd x nd: the M-orthonormal modes phi_j, mass order */
    double *lambda;         /* their w_j^2, increasing */
    double *x, *y, *mx, *t; /* pencil vectors, 2 nd values each */
    double complex *pole;   /* mode j's two poles at 2j and 2j + 1 */
    unsigned char *pair;    /* mode j's poles are a conjugate pair (else two real poles) */
    unsigned char *bad;     /* mode j's poles are not (yet) trusted */
    ranked *rank;           /* 2 nd: the poles by modulus (twins) */
    size_t left;            /* iteration steps left (STEP_BUDGET) */
} modal_ws;

/* x = the mass-order complex vector z (re, im at z[2i], z[2i + 1], or
 * real z[i] when im is 0), in the pencil's order. */
static void start_vector(const modal_ws *ws, const double *re, const double *im, size_t stride)
{
    size_t i;

    for (i = 0; i < ws->nd; i++) {
        size_t u = tf_sparse_unknown(ws->sp, i);

        ws->x[2 * u] = re[i * stride];
        ws->x[2 * u + 1] = im != NULL ? im[i * stride] : 0.0;
    }
}

/*
 * Mode j's two poles from its own estimate, into pole[2j], pole[2j + 1]
 * with pair[j]; bad[j] is set when an iteration does not converge.
 */
static int mode_poles(modal_ws *ws, size_t j, char *err)
{
    const size_t nd = ws->nd;
    double complex f[3], s[2];
    double disc, b, c, r;
    int ok = 1, real, t, rc;

    start_vector(ws, ws->phi + j * nd, NULL, 1);
    memcpy(ws->t, ws->x, 2 * nd * sizeof *ws->t);
    /* The estimate's forms, and B x and M x for the first step. */
    tf_sparse_pencil_forms(ws->sp, ws->x, f, NULL, ws->y, ws->mx);
    b = creal(f[1]) / creal(f[0]);
    c = creal(f[2]) / creal(f[0]);
    disc = b * b - 4.0 * c;
    /* A mode the estimate finds overdamped starts two real poles, the
     * estimate's roots; an underdamped one the pole above the axis, whose
     * conjugate is the other. */
    real = disc >= 0.0;
    r = sqrt(fabs(disc));
    s[0] = real ? -0.5 * (b + copysign(r, b)) : CMPLX(-0.5 * b, 0.5 * r);
    s[1] = real && s[0] != 0.0 ? c / s[0] : 0.0;
    for (t = 0; t < (real ? 2 : 1) && ok; t++) {
        memcpy(ws->x, ws->t, 2 * nd * sizeof *ws->x);
        if ((rc = iterate(ws->sp, nd, ws->x, ws->y, ws->mx, t == 0, &ws->left, &s[t], &ok, err)) !=
            TF_OK)
            return rc;
        if (!real && ok && fabs(cimag(s[t])) <= REAL_REL * cabs(s[t])) {
            /* An underdamped estimate whose pole is real (B's coupling
             * overdamps the mode): the other real pole starts where the
             * estimate's product puts it. */
            real = 1;
            s[0] = creal(s[0]);
            s[1] = s[0] != 0.0 ? c / s[0] : 0.0;
            continue;
        }
        /* The iteration stays real from a real start. */
        ok = ok && (real ? cimag(s[t]) == 0.0 : cimag(s[t]) > 0.0);
    }
    ws->pole[2 * j] = s[0];
    ws->pole[2 * j + 1] = real ? s[1] : conj(s[0]);
    ws->pair[j] = !real;
    ws->bad[j] = !ok;
    return TF_OK;
}

/* From this many modes on, the modes' own iterations are shared between
 * two threads, each with its own sparse workspace: below, a thread and a
 * second symbolic analysis cost more than the half they would save. */
#define SPLIT_MODES 48

/* Modes a job of the shared iterations holds (all_mode_poles): enough
 * that its fresh factorisation is a small part of its 3 to 5 steps a
 * mode, few enough that the threads end close together (8 jobs at 200
 * masses). */
#define MODE_CHUNK 25

/* The jobs of the modes' own iterations, MODE_CHUNK modes each, shared by
 * two threads when shared is set. */
typedef struct {
    size_t njob;
    int shared;
    atomic_size_t next;
    atomic_int stop; /* a job failed: take no more */
} mode_queue;

/* One thread's share of the modes' own iterations: ws (the shared modes
 * and results, its own pencil and vectors), the steps its jobs left, and
 * its first failure. */
typedef struct {
    modal_ws ws;
    mode_queue *q;
    size_t left, failed; /* failed: the job that failed, or njob */
    int rc;
    char err[TF_ERRLEN];
} mode_part;

/*
 * Takes the queue's jobs in turn until none is left, each with its own
 * step budget (STEP_BUDGET a mode); shared between two threads, each
 * starts on forgotten factors (tf_sparse_forget), so that its poles are
 * the same whichever thread iterates them.  What its modes leave of the
 * budget is added to left.
 */
static void *modes_thread(void *arg)
{
    mode_part *mp = arg;
    const size_t nd = mp->ws.nd;
    size_t j, m;

    mp->failed = mp->q->njob;
    mp->rc = TF_OK;
    while (!atomic_load(&mp->q->stop) && (j = atomic_fetch_add(&mp->q->next, 1)) < mp->q->njob) {
        size_t to = (j + 1) * MODE_CHUNK < nd ? (j + 1) * MODE_CHUNK : nd;

        if (mp->q->shared)
            tf_sparse_forget(mp->ws.sp);
        mp->ws.left = STEP_BUDGET * (to - j * MODE_CHUNK);
        for (m = j * MODE_CHUNK; m < to && mp->rc == TF_OK; m++)
            mp->rc = mode_poles(&mp->ws, m, mp->err);
        if (mp->rc != TF_OK) {
            /* Every job before j was taken before it, and ends. */
            mp->failed = j;
            atomic_store(&mp->q->stop, 1);
            break;
        }
        mp->left += mp->ws.left;
    }
    return NULL;
}

/*
 * Every mode's poles from its own estimate (mode_poles), in jobs of
 * MODE_CHUNK modes that two threads take as they come free when there are
 * SPLIT_MODES modes or more (the second with a second workspace on m, if
 * its thread starts); a thread that a busy machine slows takes fewer.
 * Shared so, the iterations leave ws's pencil forgotten, so that the
 * clusters' iterations after them depend on nothing its thread happened
 * to take.  ws->left is then what all the jobs left of their budgets.
 */
static int all_mode_poles(modal_ws *ws, const tf_model *m, char *err)
{
    const size_t nd = ws->nd, n2 = 2 * nd;
    mode_queue q;
    mode_part part[2];
    pthread_t th;
    size_t i;
    int rc = TF_OK, threaded = 0;

    q.njob = (nd + MODE_CHUNK - 1) / MODE_CHUNK;
    q.shared = 0;
    atomic_init(&q.next, 0);
    atomic_init(&q.stop, 0);
    memset(part, 0, sizeof part);
    for (i = 0; i < 2; i++) {
        part[i].ws = *ws;
        part[i].q = &q;
        part[i].failed = q.njob;
    }
    if (nd >= SPLIT_MODES) {
        modal_ws *up = &part[1].ws;

        up->x = malloc(n2 * sizeof *up->x);
        up->y = malloc(n2 * sizeof *up->y);
        up->mx = malloc(n2 * sizeof *up->mx);
        up->t = malloc(n2 * sizeof *up->t);
        up->sp = NULL;
        if (!up->x || !up->y || !up->mx || !up->t)
            rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu modes", nd);
        else
            rc = tf_sparse_alloc(m, &m->force, 1, &up->sp, err);
        /* Set before the thread starts, which reads it; alone, main's
         * thread takes every job, each forgetting nonetheless. */
        q.shared = rc == TF_OK;
        if (rc == TF_OK)
            threaded = pthread_create(&th, NULL, modes_thread, &part[1]) == 0;
    }
    if (rc == TF_OK) {
        modes_thread(&part[0]);
        if (threaded)
            pthread_join(th, NULL);
        /* The lowest job that failed speaks. */
        i = part[1].failed < part[0].failed ? 1 : 0;
        if (part[i].failed < q.njob) {
            rc = part[i].rc;
            memcpy(err, part[i].err, TF_ERRLEN);
        }
        ws->left = part[0].left + part[1].left;
        if (q.shared)
            tf_sparse_forget(ws->sp);
    }
    if (nd >= SPLIT_MODES) {
        tf_sparse_free(part[1].ws.sp);
        free(part[1].ws.x);
        free(part[1].ws.y);
        free(part[1].ws.mx);
        free(part[1].ws.t);
    }
    return rc;
}

static int cmp_ranked(const void *pa, const void *pb)
{
    double a = ((const ranked *)pa)->mod, b = ((const ranked *)pb)->mod;

    return a < b ? -1 : a > b ? 1 : 0;
}

/* The number of poles closer than DISTINCT_REL to another (a pole found
 * twice: another is then missing), the modes of both marked bad when mark
 * is set.  The poles on or above the axis, in order of modulus: two that
 * close have moduli that close, so each is compared with the few next to
 * it, O(n log n). */
static size_t twins(modal_ws *ws, int mark)
{
    size_t i, j, n = 0, count = 0;

    for (i = 0; i < 2 * ws->nd; i++)
        if (!(i % 2 == 1 && ws->pair[i / 2])) {
            ws->rank[n].mod = cabs(ws->pole[i]);
            ws->rank[n++].i = i;
        }
    qsort(ws->rank, n, sizeof *ws->rank, cmp_ranked);
    for (i = 0; i < n; i++)
        for (j = i + 1;
             j < n && ws->rank[j].mod - ws->rank[i].mod <= DISTINCT_REL * ws->rank[j].mod; j++) {
            size_t a = ws->rank[i].i, b = ws->rank[j].i;

            if (!(cabs(ws->pole[a] - ws->pole[b]) <= DISTINCT_REL * ws->rank[j].mod))
                continue;
            count++;
            if (mark)
                ws->bad[a / 2] = ws->bad[b / 2] = 1;
        }
    return count;
}

/*
 * The poles of modes [a, b) again, together: where B couples neighbouring
 * modes strongly (heavy dampers), a mode's own estimate can lead to a
 * neighbour's pole.  The pencil projected on their span, s^2 I + s
 * Phi' B Phi + Lambda (k = b - a modes), has 2k eigenvalues (zgeev of its
 * 2k x 2k companion form) that account for that coupling; each, with its
 * Ritz vector Phi z, starts an iteration.  *ok is 0 when the projection
 * or an iteration fails, or its poles do not come in k pairs (conjugate,
 * or two real poles each).
 */
static int cluster_poles(modal_ws *ws, size_t a, size_t b, int *ok, char *err)
{
    const size_t nd = ws->nd, k = b - a, k2 = 2 * k;
    const double *pc = ws->phi + a * nd;
    double *bp = malloc(nd * k * sizeof *bp);
    double complex *l = malloc(k2 * k2 * sizeof *l), *mu = malloc(k2 * sizeof *mu);
    double complex *vr = malloc(k2 * k2 * sizeof *vr), *z = malloc(nd * sizeof *z);
    double complex *cpx = malloc(k * sizeof *cpx);
    double *rl = malloc(k2 * sizeof *rl);
    size_t i, j, q, e, nc = 0, nr = 0;
    int rc = TF_OK, conv;

    *ok = 0;
    if (!bp || !l || !mu || !vr || !z || !cpx || !rl) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu modes", k);
        goto done;
    }
    /* B Phi_c by B's nonzeros (a few a row of the dense nd x nd), then
     * the companion form [-Phi' B Phi, -Lambda; I, 0]. */
    memset(bp, 0, nd * k * sizeof *bp);
    for (q = 0; q < nd; q++)
        for (i = 0; i < nd; i++) {
            double bq = ws->ss->bmat[i + q * nd];

            if (bq != 0.0)
                for (j = 0; j < k; j++)
                    bp[i + j * nd] += bq * pc[q + j * nd];
        }
    memset(l, 0, k2 * k2 * sizeof *l);
    for (j = 0; j < k; j++) {
        for (i = 0; i < k; i++) {
            double sum = 0.0;

            for (q = 0; q < nd; q++)
                sum += pc[q + i * nd] * bp[q + j * nd];
            l[i + j * k2] = -sum;
        }
        l[j + (k + j) * k2] = -ws->lambda[a + j];
        l[k + j + j * k2] = 1.0;
    }
    if (LAPACKE_zgeev(LAPACK_COL_MAJOR, 'N', 'V', (lapack_int)k2, l, (lapack_int)k2, mu, NULL, 1,
                      vr, (lapack_int)k2) != 0)
        goto done;
    for (e = 0; e < k2; e++) {
        double complex s = mu[e], big = 0.0;
        int real = fabs(cimag(s)) <= REAL_REL * cabs(s);

        if (!real && !(cimag(s) > 0.0))
            continue; /* the conjugate of another */
        /* The Ritz vector Phi_c z (z: the lower half of the companion's
         * vector), turned so that its largest component is real; a real
         * pole's vector is then real. */
        for (i = 0; i < nd; i++) {
            z[i] = 0.0;
            for (j = 0; j < k; j++)
                z[i] += pc[i + j * nd] * vr[k + j + e * k2];
            if (cabs(z[i]) > cabs(big))
                big = z[i];
        }
        for (i = 0; i < nd; i++) {
            z[i] = big != 0.0 ? z[i] * conj(big) / cabs(big) : z[i];
            ws->t[2 * i] = creal(z[i]);
            ws->t[2 * i + 1] = real ? 0.0 : cimag(z[i]);
        }
        start_vector(ws, ws->t, ws->t + 1, 2);
        if (real)
            s = creal(s);
        if ((rc = iterate(ws->sp, nd, ws->x, ws->y, ws->mx, 0, &ws->left, &s, &conv, err)) != TF_OK)
            goto done;
        if (!real && conv && fabs(cimag(s)) <= REAL_REL * cabs(s) && nr + 2 <= k2 && s != 0.0) {
            /* A complex estimate whose pole is real, as in mode_poles (B's
             * coupling overdamps the pair): the pair's other real pole
             * starts where the estimates' product |mu|^2 puts it, from the
             * Ritz vector's real part.  Taken for a complex pole, the real
             * one would count twice and its partner be missing. */
            double complex s2 = creal(mu[e] * conj(mu[e])) / creal(s);

            rl[nr++] = creal(s);
            start_vector(ws, ws->t, NULL, 2);
            if ((rc = iterate(ws->sp, nd, ws->x, ws->y, ws->mx, 0, &ws->left, &s2, &conv, err)) !=
                TF_OK)
                goto done;
            if (!conv || cimag(s2) != 0.0)
                goto done;
            rl[nr++] = creal(s2);
            continue;
        }
        if (!conv || (real ? cimag(s) != 0.0 : !(cimag(s) > 0.0)))
            goto done;
        if (real && nr < k2)
            rl[nr++] = creal(s);
        else if (!real && nc < k)
            cpx[nc++] = s;
        else
            goto done;
    }
    if (2 * nc + nr != k2)
        goto done;
    for (j = 0; j < k; j++) {
        size_t m = a + j;

        ws->pair[m] = j < nc;
        ws->pole[2 * m] = j < nc ? cpx[j] : rl[2 * (j - nc)];
        ws->pole[2 * m + 1] = j < nc ? conj(cpx[j]) : rl[2 * (j - nc) + 1];
        ws->bad[m] = 0;
    }
    *ok = 1;
done:
    free(bp);
    free(l);
    free(mu);
    free(vr);
    free(z);
    free(cpx);
    free(rl);
    return rc;
}

/*
 * The modal poles into pole[0..2 nd), or *found 0 when some step or check
 * says the dense path must decide; a status other than TF_OK only for
 * memory or a solver's own failure.
 */
static int modal_poles(const tf_model *m, const tf_ss *ss, double complex *pole, int *found,
                       char *err)
{
    const size_t nd = ss->n_dof;
    modal_ws ws = {ss,   NULL, nd,   NULL, NULL, NULL, NULL,
                   NULL, NULL, pole, NULL, NULL, NULL, STEP_BUDGET * nd};
    size_t i, j, a, pad;
    lapack_int info;
    int rc = TF_OK, ok;

    *found = 0;
    ws.phi = malloc(nd * nd * sizeof *ws.phi);
    ws.lambda = malloc(nd * sizeof *ws.lambda);
    ws.x = malloc(2 * nd * sizeof *ws.x);
    ws.y = malloc(2 * nd * sizeof *ws.y);
    ws.mx = malloc(2 * nd * sizeof *ws.mx);
    ws.t = malloc(2 * nd * sizeof *ws.t);
    ws.pair = malloc(nd);
    ws.bad = calloc(nd, 1);
    ws.rank = malloc(2 * nd * sizeof *ws.rank);
    if (!ws.phi || !ws.lambda || !ws.x || !ws.y || !ws.mx || !ws.t || !ws.pair || !ws.bad ||
        !ws.rank) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu modes", nd);
        goto done;
    }
    if ((rc = tf_sparse_alloc(m, &m->force, 1, &ws.sp, err)) != TF_OK)
        goto done;
    for (j = 0; j < nd; j++)
        for (i = 0; i < nd; i++)
            ws.phi[i + j * nd] = ss->kmat[i + j * nd] / (sqrt(ss->mvec[i]) * sqrt(ss->mvec[j]));
    info = LAPACKE_dsyevd(LAPACK_COL_MAJOR, 'V', 'U', (lapack_int)nd, ws.phi, (lapack_int)nd,
                          ws.lambda);
    if (info != 0)
        goto done;
    for (j = 0; j < nd; j++) {
        if (!(ws.lambda[j] > 0.0))
            goto done;
        for (i = 0; i < nd; i++)
            ws.phi[i + j * nd] /= sqrt(ss->mvec[i]);
    }
    if ((rc = all_mode_poles(&ws, m, err)) != TF_OK)
        goto done;
    /* Each run of untrusted modes, pad more either side, again together;
     * what is still untrusted after, again with a wider pad. */
    for (pad = CLUSTER_PAD;; pad *= 4) {
        size_t nbad = twins(&ws, 1);

        for (j = 0; j < nd; j++)
            nbad += ws.bad[j] & 1;
        if (nbad == 0)
            break;
        if (pad > CLUSTER_PAD_MAX)
            goto done;
        for (j = 0; j < nd; j++)
            if (ws.bad[j] & 1)
                for (i = j > pad ? j - pad : 0; i < nd && i <= j + pad; i++)
                    ws.bad[i] |= 2;
        for (a = 0; a < nd; a = j) {
            for (; a < nd && !ws.bad[a]; a++)
                ;
            for (j = a; j < nd && ws.bad[j]; j++)
                ;
            if (a == nd)
                break;
            if (j - a > CLUSTER_MAX)
                goto done;
            if ((rc = cluster_poles(&ws, a, j, &ok, err)) != TF_OK || ws.left == 0)
                goto done;
            memset(ws.bad + a, ok ? 0 : 1, j - a);
        }
    }
    *found = twins(&ws, 0) == 0 && checks_pass(ss, pole, ws.lambda, nd);
done:
    free(ws.phi);
    free(ws.lambda);
    free(ws.x);
    free(ws.y);
    free(ws.mx);
    free(ws.t);
    free(ws.pair);
    free(ws.bad);
    free(ws.rank);
    tf_sparse_free(ws.sp);
    return rc;
}

int tf_zpk_poles_modal(const tf_model *m, const tf_ss *ss, double complex *pole, int *modal,
                       char *why, char *err)
{
    int rc, found = 0;

    *modal = 0;
    why[0] = '\0';
    /* A pole at 0 (a floating or spring-free part) has no mode to start
     * from, and an undamped model's poles are the modes themselves. */
    if (ss->n_dof == m->n_mass && ss->n_dof > 0 && ss->n_zero_poles == 0 && !tf_zpk_undamped(ss)) {
        if ((rc = modal_poles(m, ss, pole, &found, err)) == TF_ENOMEM)
            return rc;
    }
    if (!found)
        return tf_zpk_poles_rough(ss, pole, why, err);
    tf_zpk_sort_roots(pole, ss->n);
    *modal = 1;
    return TF_OK;
}
