/* fastresp.c: factored-form frequency response with turn-counted phase, checked against Hessenberg.
 */
#define _POSIX_C_SOURCE 200809L
#include "tfgen/fastresp.h"
#include "tfgen/freqresp.h"
#include "tfgen/status.h"
#include "tfgen/zpk.h"

#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The factored form is used only when at least this many check
 * frequencies were compared (the Hessenberg solve answered and the point was
 * not next to a pole): half of the log-spaced ones. */
#define TF_FAST_CHECK_MIN (TF_FAST_CHECK_POINTS / 2)

/* Conjugate partners must agree to this relative distance (zpk.h promises
 * exact conjugates; this only guards against a root list that breaks it). */
#define PAIR_TOL (64.0 * DBL_EPSILON)

/* Running products are renormalised by a power of two when they leave
 * [2^-400, 2^400].  With roots whose q0 is at most 2^300 and q1 at most
 * 2^150 (checked at setup) and 2^-150 <= w <= 2^150 (checked per
 * frequency), a factor is below 2^302, so one multiply cannot overflow; a
 * numerator factor below 2^-300 (w at an undamped zero) sends the frequency
 * to the Hessenberg solve before a product could underflow.  Outside that
 * band of w a slower multiply scales every factor (for the phase). */
#define Q0_MAX      0x1p300
#define Q1_MAX      0x1p150
#define W_MIN       0x1p-150
#define W_MAX       0x1p150
#define TINY_FACTOR 0x1p-300

/*
 * The roots of one polynomial, grouped for evaluation at s = jw:
 *   up quadratics    s^2 + q1 s + q0 with q1 >= 0 (left half plane or axis):
 *                    at jw, (q0 - w^2) + j q1 w, in the closed upper half plane;
 *   down quadratics  the same with q1 < 0 (right half plane), stored as -q1, so
 *                    that the stored factor is the conjugate of the true one;
 *   linear           a single real root r: -r + j w, in the upper half plane.
 * Products of upper-half-plane factors turn counterclockwise by at most 180
 * degrees a step, so their continuous phase is atan2 of the product plus
 * 360 times the number of steps that crossed the negative real axis.
 */
typedef struct {
    size_t nup, ndown, nlin;
    double *uq0, *uq1, *dq0, *dq1, *lin;
    int undamped; /* some quadratic has q1 = 0 (its factor can be real) */
} flist;

/* A running complex product re + j im, times 2^exp, with its turn count. */
typedef struct {
    double re, im;
    int exp;
    long turns;
} prod;

struct tf_fastresp {
    size_t n, p;
    tf_freqresp *hess;    /* always present: fallback, near poles, the check */
    pthread_mutex_t lock; /* serialises hess between sweep threads */
    int fast, have_phase;
    tf_zpk *zpk;   /* the displacement's factored form when have_phase, else NULL */
    int wide;      /* roots beyond Q0_MAX, Q1_MAX: safe multiplies, no fast path */
    flist den;     /* the poles */
    flist *num;    /* p lists: the zeros of each output */
    double *gain;  /* p gains */
    double *gmant; /* p gains as gmant 2^gexp, gmant in [0.5, 1) */
    int *gexp;
    double check_err;
    size_t check_count;
    char note[TF_ERRLEN];
};

static void flist_free(flist *l)
{
    free(l->uq0);
    free(l->uq1);
    free(l->dq0);
    free(l->dq1);
    free(l->lin);
}

static int cmp_double(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;

    return a < b ? -1 : a > b ? 1 : 0;
}

/*
 * Groups roots r[0..nr) into l.  Complex roots must come in conjugate pairs
 * (TF_EINPUT otherwise); real roots are paired with a neighbour of the same
 * sign (zero counts as negative), so that the pair's q1 = -(a + b) has no
 * cancellation.  The caller frees l with flist_free, also on failure.
 */
static int flist_build(flist *l, const double complex *r, size_t nr)
{
    unsigned char *used = calloc(nr ? nr : 1, 1);
    double *real = malloc((nr ? nr : 1) * sizeof *real);
    size_t i, j, nreal = 0;
    int rc = TF_OK;

    memset(l, 0, sizeof *l);
    l->uq0 = malloc((nr / 2 + 1) * sizeof *l->uq0);
    l->uq1 = malloc((nr / 2 + 1) * sizeof *l->uq1);
    l->dq0 = malloc((nr / 2 + 1) * sizeof *l->dq0);
    l->dq1 = malloc((nr / 2 + 1) * sizeof *l->dq1);
    l->lin = malloc((nr + 1) * sizeof *l->lin);
    if (!used || !real || !l->uq0 || !l->uq1 || !l->dq0 || !l->dq1 || !l->lin) {
        rc = TF_ENOMEM;
        goto done;
    }
    for (i = 0; i < nr; i++) {
        double q0, q1;

        if (used[i])
            continue;
        if (cimag(r[i]) == 0.0) {
            real[nreal++] = creal(r[i]);
            used[i] = 1;
            continue;
        }
        if (cimag(r[i]) < 0.0) {
            rc = TF_EINPUT; /* a lower root before its upper partner */
            goto done;
        }
        for (j = i + 1; j < nr; j++)
            if (!used[j] && cabs(r[j] - conj(r[i])) <= PAIR_TOL * cabs(r[i]))
                break;
        if (j == nr) {
            rc = TF_EINPUT;
            goto done;
        }
        used[i] = used[j] = 1;
        q0 = creal(r[i]) * creal(r[i]) + cimag(r[i]) * cimag(r[i]);
        q1 = -2.0 * creal(r[i]);
        if (q1 >= 0.0) {
            l->uq0[l->nup] = q0;
            l->uq1[l->nup++] = q1;
        } else {
            l->dq0[l->ndown] = q0;
            l->dq1[l->ndown++] = -q1;
        }
    }
    qsort(real, nreal, sizeof *real, cmp_double);
    for (i = 0; i < nreal;) {
        double a = real[i];

        if (i + 1 < nreal && ((a <= 0.0) == (real[i + 1] <= 0.0))) {
            double b = real[i + 1], q1 = -(a + b);

            if (q1 >= 0.0) {
                l->uq0[l->nup] = a * b;
                l->uq1[l->nup++] = q1;
            } else {
                l->dq0[l->ndown] = a * b;
                l->dq1[l->ndown++] = -q1;
            }
            i += 2;
        } else {
            l->lin[l->nlin++] = a;
            i++;
        }
    }
    for (i = 0; i < l->nup; i++)
        l->undamped |= l->uq1[i] == 0.0;
    for (i = 0; i < l->ndown; i++)
        l->undamped |= l->dq1[i] == 0.0;
done:
    free(used);
    free(real);
    return rc;
}

static void prod_init(prod *p)
{
    p->re = 1.0;
    p->im = 0.0;
    p->exp = 0;
    p->turns = 0;
}

/*
 * p *= fr + j fi, where fi >= 0 (a factor in the closed upper half plane).
 * Factors are bounded by TF_FAST_FACTOR_MAX (checked at setup and for w),
 * so one step cannot overflow a product kept in [2^-400, 2^400]; a product
 * that leaves that interval is renormalised by a power of two.  The turn
 * count is kept without a branch: its condition changes from one factor
 * to the next in no predictable way.
 */
static inline void prod_mul(prod *p, double fr, double fi)
{
    double r = p->re * fr - p->im * fi, i = p->re * fi + p->im * fr, s;

    /* The angle passes pi when p was in the upper half plane and the
     * product is in the lower one, or when p and the factor were both on
     * the negative real axis (an undamped factor beyond its frequency):
     * 2 pi, a positive real product whose imaginary part is a signed 0.
     * That case is a branch, taken almost never and so well predicted. */
    p->turns += (p->im >= 0.0) & (i < 0.0);
    if (i == 0.0 && p->im == 0.0 && fi == 0.0 && p->re < 0.0 && fr < 0.0)
        p->turns++;
    p->re = r;
    p->im = i;
    s = fabs(r) + fabs(i);
    if ((s > 0x1p400 || s < 0x1p-400) && s > 0.0) {
        int e;

        (void)frexp(s, &e);
        p->re = ldexp(r, -e);
        p->im = ldexp(i, -e);
        p->exp += e;
    }
}

/* prod_mul for any factor: scales it by a power of two first. */
static void prod_mul_safe(prod *p, double fr, double fi)
{
    double s = fabs(fr) + fi;

    if (!(s >= 0x1p-200 && s <= 0x1p200) && s > 0.0) {
        int e;

        (void)frexp(s, &e);
        fr = ldexp(fr, -e);
        fi = ldexp(fi, -e);
        p->exp += e;
    }
    prod_mul(p, fr, fi);
}

/* 2^e for a normal result (-1022 <= e <= 1023), without ldexp's checks. */
static double pow2(int e)
{
    uint64_t bits = (uint64_t)(e + 1023) << 52;
    double v;

    memcpy(&v, &bits, sizeof v);
    return v;
}

/* Scales p (nonzero, |re| + |im| a normal number, as prod_mul keeps it) to
 * |re| + |im| in [1, 2), moving the scale into exp. */
static void prod_norm(prod *p)
{
    double s = fabs(p->re) + fabs(p->im), k;
    uint64_t bits;
    int e;

    memcpy(&bits, &s, sizeof bits);
    e = (int)((bits >> 52) & 0x7ff) - 1023;
    k = pow2(-e);
    p->re *= k;
    p->im *= k;
    p->exp += e;
}

/* Continuous phase (radians) of a product of upper-half-plane factors. */
static double prod_phase(const prod *p)
{
    /* On the negative real axis the angle is +pi, as the turn count assumes
     * ((-pi, pi]); atan2 would give -pi for an imaginary part of -0.0. */
    double im = p->im == 0.0 ? 0.0 : p->im;

    return atan2(im, p->re) + 2.0 * M_PI * (double)p->turns;
}

/* Independent chains of multiplies a list is split over: each step of a
 * chain waits for the step before (a multiply and an add), and two
 * chains keep the processor's floating-point units busy in the meantime. */
#define NCHAIN 2

/* The factor of a quadratic (q0, q1) at w into *c; the near-root and tiny
 * tests into *far and *tiny. */
static inline void quad_step(double q0, double q1, double w, double w2, double near_tol, prod *c,
                             int *far, int *tiny, int safe)
{
    double a = q0 - w2, b = q1 * w, s = fabs(a) + b;

    *far &= !(s < near_tol * (q0 + w2));
    *tiny |= s < TINY_FACTOR;
    if (safe)
        prod_mul_safe(c, a, b);
    else
        prod_mul(c, a, b);
}

/* flist_eval's body, with safe a constant where it is inlined; the chains
 * are locals so that they live in registers. */
static inline int flist_eval_chains(const flist *l, double w, double w2, double near_tol, prod *up,
                                    prod *down, int safe)
{
    prod c0, c1, d;
    size_t i = 0, n = l->nup;
    int far = 1, tiny = 0;

    prod_init(&c0);
    prod_init(&c1);
    prod_init(&d);
    for (; i + 2 <= n; i += 2) {
        quad_step(l->uq0[i], l->uq1[i], w, w2, near_tol, &c0, &far, &tiny, safe);
        quad_step(l->uq0[i + 1], l->uq1[i + 1], w, w2, near_tol, &c1, &far, &tiny, safe);
    }
    if (i < n)
        quad_step(l->uq0[i], l->uq1[i], w, w2, near_tol, &c0, &far, &tiny, safe);
    /* linear factors (at most one a list, or a few without partners) */
    for (i = 0; i < l->nlin; i++) {
        if (safe)
            prod_mul_safe(&c1, -l->lin[i], w);
        else
            prod_mul(&c1, -l->lin[i], w);
    }
    for (i = 0; i < l->ndown; i++)
        quad_step(l->dq0[i], l->dq1[i], w, w2, near_tol, &d, &far, &tiny, safe);
    up[0] = c0;
    up[1] = c1;
    *down = d;
    return far && !tiny;
}

/*
 * Multiplies out list l at w (w2 = w^2) into up[0..NCHAIN) (the up
 * quadratics alternately, the linear factors on the second chain) and down
 * (the conjugates of the down quadratics).  Returns 0 when, with
 * near_tol > 0, w is within near_tol (|r| + w) of a root (a quadratic
 * factor below near_tol (q0 + w^2)), or when a factor is below TINY_FACTOR;
 * the products are complete either way.  safe selects prod_mul_safe, for w
 * outside [W_MIN, W_MAX].
 */
static int flist_eval(const flist *l, double w, double w2, double near_tol, prod *up, prod *down,
                      int safe)
{
    return safe ? flist_eval_chains(l, w, w2, near_tol, up, down, 1)
                : flist_eval_chains(l, w, w2, near_tol, up, down, 0);
}

/* p times q (both normalised), normalised again. */
static void prod_times(prod *p, const prod *q, int conj_q)
{
    double qi = conj_q ? -q->im : q->im;
    double r = p->re * q->re - p->im * qi, i = p->re * qi + p->im * q->re;

    /* Both factors have |re| + |im| in [1, 2): no renormalisation needed. */
    p->re = r;
    p->im = i;
    p->exp += q->exp;
}

/* a = a b (both normalised, or 0), with the turn count of the sum of their
 * angles.  Each angle lies in (-pi, pi], "upper" meaning the closed upper
 * half plane of that convention (+pi included, -0.0 counted as 0); the sum
 * is the product's angle plus one turn when both were upper and the sum
 * passed pi, minus one when both were lower and it passed -pi.  Both at
 * exactly pi make a positive real product (see prod_mul), at 2 pi. */
static void prod_merge(prod *a, const prod *b)
{
    int upper_a = a->im >= 0.0, upper_b = b->im >= 0.0;
    int both_pi = a->im == 0.0 && b->im == 0.0 && a->re < 0.0 && b->re < 0.0;
    long turns = a->turns + b->turns;

    prod_times(a, b, 0);
    if (upper_a && upper_b && (a->im < 0.0 || both_pi))
        turns++;
    else if (!upper_a && !upper_b && a->im >= 0.0)
        turns--;
    a->turns = turns;
}

/* The value of the chains up[0..NCHAIN) times conj(down) as a complex of
 * modulus about 1 and a binary exponent.  up[0] becomes the product of the
 * chains with its turn count, and down is normalised: list_phase takes the
 * phase from them. */
static double complex flist_value(const flist *l, prod *up, prod *down, int *exp)
{
    size_t i;

    for (i = 0; i < NCHAIN; i++)
        if (up[i].re != 0.0 || up[i].im != 0.0)
            prod_norm(&up[i]);
    prod_merge(&up[0], &up[1]);
    if (l->ndown > 0 && (down->re != 0.0 || down->im != 0.0))
        prod_norm(down);
    *exp = up[0].exp;
    if (l->ndown == 0)
        return CMPLX(up[0].re, up[0].im);
    return CMPLX(up[0].re * down->re + up[0].im * down->im,
                 up[0].im * down->re - up[0].re * down->im);
}

/*
 * arg(x + j y) in (-pi, pi] to within ARG_APPROX_ERR, with atan(a) for
 * 0 <= a <= 1 as pi/4 a + 0.273 a (1 - a) (largest error 0.0038 rad):
 * enough to tell which turn a continuous phase is on, for a fifth of the
 * cost of atan2.  The negative real axis gives +pi, -0.0 included, as
 * prod_phase does.
 */
#define ARG_APPROX_ERR 0.004

static double arg_approx(double x, double y)
{
    double ax = fabs(x), ay = fabs(y), a, t;

    if (ax == 0.0 && ay == 0.0)
        return 0.0;
    a = ay > ax ? ax / ay : ay / ax;
    t = a * (M_PI / 4.0 + 0.273 * (1.0 - a));
    if (ay > ax)
        t = M_PI / 2.0 - t;
    if (x < 0.0)
        t = M_PI - t;
    return y < 0.0 ? -t : t;
}

/* The continuous phase (radians) of a list's value from the products
 * flist_value leaves: exactly, or with exact 0 to within 2 ARG_APPROX_ERR. */
static double list_phase(const flist *l, const prod *up, const prod *down, int exact)
{
    double ph =
        exact ? prod_phase(up) : arg_approx(up->re, up->im) + 2.0 * M_PI * (double)up->turns;

    if (l->ndown > 0)
        ph -= exact ? prod_phase(down)
                    : arg_approx(down->re, down->im) + 2.0 * M_PI * (double)down->turns;
    return ph;
}

/* The denominator at one frequency, as output_value needs it. */
typedef struct {
    prod up, down;    /* the merged products (flist_value) */
    double complex v; /* the value, of modulus about 1, times 2^exp */
    int exp;
    double phase; /* the arg_approx sum of its angles, when phases are wanted */
} den_at;

/* d from the denominator's products up, down (flist_eval's). */
static void den_finish(const tf_fastresp *f, prod *up, prod *down, int want_phase, den_at *d)
{
    d->v = flist_value(&f->den, up, down, &d->exp);
    d->up = up[0];
    d->down = *down;
    d->phase = want_phase ? list_phase(&f->den, &d->up, &d->down, 0) : 0.0;
}

/*
 * Output k at a frequency from its numerator's products up, down
 * (flist_eval's) and the denominator d: phase[k] (degrees) when phase is
 * not NULL, and h[k] when ok.  Returns ok, or 0 when h[k] cannot be given
 * (exactly at a pole, a result out of range).
 *
 * The phase is arg(gain nv / dv) on the branch of the sum of its products'
 * angles.  One atan2, of nv conj(dv), gives the value; the branch comes
 * from the same sum taken with arg_approx, off by at most 4 ARG_APPROX_ERR,
 * far below the half turn that would make the rounding pick the wrong one.
 * Where nv or dv is exactly 0 every product's atan2 is taken instead (the
 * response is refused there in any case).
 */
static int output_value(const tf_fastresp *f, size_t k, den_at *d, prod *up, prod *down, int ok,
                        double complex *h, double *phase)
{
    int nexp, e;
    double complex nv = flist_value(&f->num[k], up, down, &nexp), dv = d->v;
    double cr = creal(nv) * creal(dv) + cimag(nv) * cimag(dv);
    double ci = cimag(nv) * creal(dv) - creal(nv) * cimag(dv), d2, mag;

    if (phase) {
        double sign = f->gain[k] < 0.0 ? -M_PI : 0.0;

        if (nv != 0.0 && dv != 0.0) {
            double approx = sign + list_phase(&f->num[k], up, down, 0) - d->phase;
            double value = sign + atan2(ci, cr);

            phase[k] = value + 2.0 * M_PI * round((approx - value) / (2.0 * M_PI));
        } else {
            phase[k] = sign + list_phase(&f->num[k], up, down, 1) -
                       list_phase(&f->den, &d->up, &d->down, 1);
        }
        phase[k] *= 180.0 / M_PI;
    }
    if (!ok)
        return 0;
    /* nv / dv, both of modulus about 1, then the gain and the scale. */
    d2 = creal(dv) * creal(dv) + cimag(dv) * cimag(dv);
    if (d2 == 0.0)
        return 0; /* exactly at a pole */
    mag = f->gmant[k];
    e = f->gexp[k] + nexp - d->exp;
    /* Results that would be subnormal or overflow go to the Hessenberg
     * solve, which reports them as it reports any other. */
    if (e < DBL_MIN_EXP + 4 || e > DBL_MAX_EXP - 4)
        return 0;
    {
        double sc = pow2(e), hr = cr / d2 * mag * sc, hi = ci / d2 * mag * sc;

        /* A root list with nan or inf in it (degenerate models) must not
         * be reported as a response. */
        h[k] = CMPLX(hr, hi);
        return isfinite(hr) && isfinite(hi);
    }
}

/*
 * The factored form at one frequency: h[0..p) and, when phase is not NULL,
 * the continuous phases in degrees.  Returns 1 on success, 0 when the
 * frequency must go to the Hessenberg solve (near a pole, out of range);
 * phase is filled in either case when the factored form exists.
 */
static int fast_point(const tf_fastresp *f, double w, double complex *h, double *phase)
{
    double w2 = w * w;
    prod up[NCHAIN], down;
    den_at d;
    int ok, safe = f->wide || !(w >= W_MIN && w <= W_MAX);
    size_t k;

    ok = flist_eval(&f->den, w, w2, TF_FAST_NEAR_POLE, up, &down, safe) && !safe;
    den_finish(f, up, &down, phase != NULL, &d);
    for (k = 0; k < f->p; k++) {
        int nok = flist_eval(&f->num[k], w, w2, 0.0, up, &down, safe);

        ok = output_value(f, k, &d, up, &down, ok && nok, h, phase);
    }
    return ok;
}

/*
 * Two frequencies at once: the same operations as fast_point, lane by
 * lane, in the two halves of SSE2 registers, so that the products are bit
 * for bit fast_point's at half the instructions.  SSE2 is part of every
 * x86-64 processor; its intrinsics are written out because GCC's generic
 * vector extension turned the comparisons' masks into a scalar round trip
 * per lane, three times the instructions of the arithmetic.  A product
 * that leaves [2^-400, 2^400] in either lane is renormalised in that lane
 * as prod_mul does it.  Elsewhere fast_pair takes one frequency at a time.
 */
#if defined(__SSE2__)
#include <emmintrin.h>
#define HAVE_PAIR 1

typedef struct {
    __m128d re, im;
    __m128i turns;
    int exp[2];
} prod2;

/* |x| in each lane: the sign bit cleared. */
static inline __m128d v2_abs(__m128d x)
{
    return _mm_andnot_pd(_mm_set1_pd(-0.0), x);
}

static inline void prod2_init(prod2 *p)
{
    p->re = _mm_set1_pd(1.0);
    p->im = _mm_setzero_pd();
    p->turns = _mm_setzero_si128();
    p->exp[0] = p->exp[1] = 0;
}

/* Renormalises the lanes of p whose bit is set in out (a movemask), as
 * prod_mul does; s holds |re| + |im| of each lane.  Rarely called: kept
 * out of line. */
static void __attribute__((noinline)) prod2_renorm(prod2 *p, __m128d s, int out)
{
    double re[2], im[2], sv[2];
    int l;

    _mm_storeu_pd(re, p->re);
    _mm_storeu_pd(im, p->im);
    _mm_storeu_pd(sv, s);
    for (l = 0; l < 2; l++) {
        int e;

        if (!(out >> l & 1))
            continue;
        (void)frexp(sv[l], &e);
        re[l] = ldexp(re[l], -e);
        im[l] = ldexp(im[l], -e);
        p->exp[l] += e;
    }
    p->re = _mm_loadu_pd(re);
    p->im = _mm_loadu_pd(im);
}

/* prod_mul in each lane; a comparison's mask is all ones (-1 as an
 * integer) where it holds, so subtracting it counts a turn.  Only a factor
 * with a zero imaginary part (may_pi: an undamped quadratic) can bring a
 * product to the negative real axis's second turn; may_pi is a constant
 * where this is inlined, and without it that test goes. */
static inline __attribute__((always_inline)) void prod2_mul(prod2 *p, __m128d fr, __m128d fi,
                                                            int may_pi)
{
    const __m128d zero = _mm_setzero_pd();
    __m128d r = _mm_sub_pd(_mm_mul_pd(p->re, fr), _mm_mul_pd(p->im, fi));
    __m128d i = _mm_add_pd(_mm_mul_pd(p->re, fi), _mm_mul_pd(p->im, fr));
    __m128d turn = _mm_and_pd(_mm_cmpge_pd(p->im, zero), _mm_cmplt_pd(i, zero)), s;
    int out;

    if (may_pi) {
        __m128d pi2 = _mm_and_pd(_mm_and_pd(_mm_cmpeq_pd(i, zero), _mm_cmpeq_pd(p->im, zero)),
                                 _mm_cmpeq_pd(fi, zero));

        pi2 = _mm_and_pd(pi2, _mm_and_pd(_mm_cmplt_pd(p->re, zero), _mm_cmplt_pd(fr, zero)));
        p->turns = _mm_sub_epi64(p->turns, _mm_castpd_si128(pi2));
    }
    p->turns = _mm_sub_epi64(p->turns, _mm_castpd_si128(turn));
    p->re = r;
    p->im = i;
    s = _mm_add_pd(v2_abs(r), v2_abs(i));
    out = _mm_movemask_pd(_mm_and_pd(
        _mm_or_pd(_mm_cmpgt_pd(s, _mm_set1_pd(0x1p400)), _mm_cmplt_pd(s, _mm_set1_pd(0x1p-400))),
        _mm_cmpgt_pd(s, zero)));
    if (out)
        prod2_renorm(p, s, out);
}

/* quad_step in each lane; near_on and may_pi are constants where this is
 * inlined (the numerators have no near-root test: near_tol 0). */
static inline __attribute__((always_inline)) void quad_step2(double q0, double q1, __m128d w,
                                                             __m128d w2, __m128d near_tol, prod2 *c,
                                                             __m128d *near, __m128d *tiny,
                                                             int near_on, int may_pi)
{
    __m128d q0v = _mm_set1_pd(q0);
    __m128d a = _mm_sub_pd(q0v, w2), b = _mm_mul_pd(_mm_set1_pd(q1), w);
    __m128d s = _mm_add_pd(v2_abs(a), b);

    if (near_on)
        *near = _mm_or_pd(*near, _mm_cmplt_pd(s, _mm_mul_pd(near_tol, _mm_add_pd(q0v, w2))));
    *tiny = _mm_or_pd(*tiny, _mm_cmplt_pd(s, _mm_set1_pd(TINY_FACTOR)));
    prod2_mul(c, a, b, may_pi);
}

/* Lane l of p as a prod. */
static prod prod2_lane(const prod2 *p, int l)
{
    double re[2], im[2];
    long long turns[2];
    prod q;

    _mm_storeu_pd(re, p->re);
    _mm_storeu_pd(im, p->im);
    _mm_storeu_si128((__m128i *)(void *)turns, p->turns);
    q.re = re[l];
    q.im = im[l];
    q.exp = p->exp[l];
    q.turns = (long)turns[l];
    return q;
}

/* flist_eval_chains (not safe) at w[0] and w[1]: up[l], down[l] and the
 * return value ok[l] of lane l as flist_eval gives them.  near_on says
 * whether near_tol > 0, may_pi whether the list has an undamped quadratic:
 * flist_eval2 calls this with constants, one specialised copy each. */
static inline __attribute__((always_inline)) void flist_eval2_body(const flist *l, __m128d w,
                                                                   __m128d w2, double near_tol,
                                                                   prod (*up)[NCHAIN], prod *down,
                                                                   int *ok, int near_on, int may_pi)
{
    const __m128d tol = _mm_set1_pd(near_tol);
    prod2 c0, c1, d;
    __m128d near = _mm_setzero_pd(), tiny = _mm_setzero_pd();
    size_t i = 0, n = l->nup;
    int k, bad;

    prod2_init(&c0);
    prod2_init(&c1);
    prod2_init(&d);
    for (; i + 2 <= n; i += 2) {
        quad_step2(l->uq0[i], l->uq1[i], w, w2, tol, &c0, &near, &tiny, near_on, may_pi);
        quad_step2(l->uq0[i + 1], l->uq1[i + 1], w, w2, tol, &c1, &near, &tiny, near_on, may_pi);
    }
    if (i < n)
        quad_step2(l->uq0[i], l->uq1[i], w, w2, tol, &c0, &near, &tiny, near_on, may_pi);
    for (i = 0; i < l->nlin; i++) /* -r + j w: never real */
        prod2_mul(&c1, _mm_set1_pd(-l->lin[i]), w, 0);
    for (i = 0; i < l->ndown; i++)
        quad_step2(l->dq0[i], l->dq1[i], w, w2, tol, &d, &near, &tiny, near_on, may_pi);
    bad = _mm_movemask_pd(_mm_or_pd(near, tiny));
    for (k = 0; k < 2; k++) {
        up[k][0] = prod2_lane(&c0, k);
        up[k][1] = prod2_lane(&c1, k);
        down[k] = prod2_lane(&d, k);
        ok[k] = !(bad >> k & 1);
    }
}

/* With glibc's ifunc the kernel is compiled twice and the processor picks
 * one at load time: with AVX's three-operand forms a step needs no register
 * copies (a fifth fewer instructions), the arithmetic being the same. */
#if defined(__GLIBC__) && defined(__x86_64__)
#define EVAL2_CLONES __attribute__((target_clones("avx", "default")))
#else
#define EVAL2_CLONES
#endif

static void EVAL2_CLONES flist_eval2(const flist *l, __m128d w, __m128d w2, double near_tol,
                                     prod (*up)[NCHAIN], prod *down, int *ok)
{
    if (near_tol > 0.0) {
        if (l->undamped)
            flist_eval2_body(l, w, w2, near_tol, up, down, ok, 1, 1);
        else
            flist_eval2_body(l, w, w2, near_tol, up, down, ok, 1, 0);
    } else {
        if (l->undamped)
            flist_eval2_body(l, w, w2, 0.0, up, down, ok, 0, 1);
        else
            flist_eval2_body(l, w, w2, 0.0, up, down, ok, 0, 0);
    }
}
#else
#define HAVE_PAIR 0
#endif

/* fast_point at w[0] and w[1]: into h[l] and phase[l] (each NULL or not
 * together), the return values into ok[l]. */
static void fast_pair(const tf_fastresp *f, const double *w, double complex **h, double **phase,
                      int *ok)
{
#if HAVE_PAIR
    __m128d wv = _mm_set_pd(w[1], w[0]), w2 = _mm_mul_pd(wv, wv);
    prod up[2][NCHAIN], down[2];
    den_at d[2];
    int nok[2];
    size_t k;
#endif
    int l;

    if (!HAVE_PAIR || f->wide ||
        !(w[0] >= W_MIN && w[0] <= W_MAX && w[1] >= W_MIN && w[1] <= W_MAX)) {
        for (l = 0; l < 2; l++)
            ok[l] = fast_point(f, w[l], h[l], phase[l]);
        return;
    }
#if HAVE_PAIR
    flist_eval2(&f->den, wv, w2, TF_FAST_NEAR_POLE, up, down, ok);
    for (l = 0; l < 2; l++)
        den_finish(f, up[l], &down[l], phase[l] != NULL, &d[l]);
    for (k = 0; k < f->p; k++) {
        flist_eval2(&f->num[k], wv, w2, 0.0, up, down, nok);
        for (l = 0; l < 2; l++)
            ok[l] = output_value(f, k, &d[l], up[l], &down[l], ok[l] && nok[l], h[l], phase[l]);
    }
#endif
}

/*
 * Four frequencies at once in the four lanes of AVX2 registers, the same
 * operations lane by lane as fast_pair's two (and so fast_point's one):
 * the values are bit for bit the same, with half the instructions again.
 * The processor is asked at run time (__builtin_cpu_supports, which also
 * checks that the system saves the AVX registers); without AVX2 the
 * pairs do the work.  AVX2 rather than AVX for the turn counts' 64-bit
 * integer lanes.  Contraction into fused multiply-adds, which would change
 * the roundings, cannot happen: the target has no FMA and ISO C mode
 * does not contract.
 */
#if HAVE_PAIR && defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define HAVE_QUAD   1
#define QUAD_TARGET __attribute__((target("avx2")))

typedef struct {
    __m256d re, im;
    __m256i turns;
    int exp[4];
} prod4;

static inline QUAD_TARGET __m256d v4_abs(__m256d x)
{
    return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
}

static inline QUAD_TARGET void prod4_init(prod4 *p)
{
    p->re = _mm256_set1_pd(1.0);
    p->im = _mm256_setzero_pd();
    p->turns = _mm256_setzero_si256();
    p->exp[0] = p->exp[1] = p->exp[2] = p->exp[3] = 0;
}

/* prod2_renorm in four lanes. */
static QUAD_TARGET __attribute__((noinline)) void prod4_renorm(prod4 *p, __m256d s, int out)
{
    double re[4], im[4], sv[4];
    int l;

    _mm256_storeu_pd(re, p->re);
    _mm256_storeu_pd(im, p->im);
    _mm256_storeu_pd(sv, s);
    _mm256_zeroupper(); /* frexp and ldexp may be SSE code: see flist_eval4 */
    for (l = 0; l < 4; l++) {
        int e;

        if (!(out >> l & 1))
            continue;
        (void)frexp(sv[l], &e);
        re[l] = ldexp(re[l], -e);
        im[l] = ldexp(im[l], -e);
        p->exp[l] += e;
    }
    p->re = _mm256_loadu_pd(re);
    p->im = _mm256_loadu_pd(im);
}

/* prod2_mul in four lanes; the comparisons are SSE2's (ordered: false
 * where a lane is nan). */
static inline QUAD_TARGET __attribute__((always_inline)) void prod4_mul(prod4 *p, __m256d fr,
                                                                        __m256d fi, int may_pi)
{
    const __m256d zero = _mm256_setzero_pd();
    __m256d r = _mm256_sub_pd(_mm256_mul_pd(p->re, fr), _mm256_mul_pd(p->im, fi));
    __m256d i = _mm256_add_pd(_mm256_mul_pd(p->re, fi), _mm256_mul_pd(p->im, fr));
    __m256d turn = _mm256_and_pd(_mm256_cmp_pd(p->im, zero, _CMP_GE_OS),
                                 _mm256_cmp_pd(i, zero, _CMP_LT_OS)),
            s;
    int out;

    if (may_pi) {
        __m256d pi2 = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(i, zero, _CMP_EQ_OQ),
                                                  _mm256_cmp_pd(p->im, zero, _CMP_EQ_OQ)),
                                    _mm256_cmp_pd(fi, zero, _CMP_EQ_OQ));

        pi2 = _mm256_and_pd(pi2, _mm256_and_pd(_mm256_cmp_pd(p->re, zero, _CMP_LT_OS),
                                               _mm256_cmp_pd(fr, zero, _CMP_LT_OS)));
        p->turns = _mm256_sub_epi64(p->turns, _mm256_castpd_si256(pi2));
    }
    p->turns = _mm256_sub_epi64(p->turns, _mm256_castpd_si256(turn));
    p->re = r;
    p->im = i;
    s = _mm256_add_pd(v4_abs(r), v4_abs(i));
    out = _mm256_movemask_pd(
        _mm256_and_pd(_mm256_or_pd(_mm256_cmp_pd(s, _mm256_set1_pd(0x1p400), _CMP_GT_OS),
                                   _mm256_cmp_pd(s, _mm256_set1_pd(0x1p-400), _CMP_LT_OS)),
                      _mm256_cmp_pd(s, zero, _CMP_GT_OS)));
    if (out)
        prod4_renorm(p, s, out);
}

/* quad_step2 in four lanes. */
static inline QUAD_TARGET __attribute__((always_inline)) void
quad_step4(double q0, double q1, __m256d w, __m256d w2, __m256d near_tol, prod4 *c, __m256d *near,
           __m256d *tiny, int near_on, int may_pi)
{
    __m256d q0v = _mm256_set1_pd(q0);
    __m256d a = _mm256_sub_pd(q0v, w2), b = _mm256_mul_pd(_mm256_set1_pd(q1), w);
    __m256d s = _mm256_add_pd(v4_abs(a), b);

    if (near_on)
        *near = _mm256_or_pd(
            *near, _mm256_cmp_pd(s, _mm256_mul_pd(near_tol, _mm256_add_pd(q0v, w2)), _CMP_LT_OS));
    *tiny = _mm256_or_pd(*tiny, _mm256_cmp_pd(s, _mm256_set1_pd(TINY_FACTOR), _CMP_LT_OS));
    prod4_mul(c, a, b, may_pi);
}

/* Lane l of p as a prod. */
static QUAD_TARGET prod prod4_lane(const prod4 *p, int l)
{
    double re[4], im[4];
    long long turns[4];
    prod q;

    _mm256_storeu_pd(re, p->re);
    _mm256_storeu_pd(im, p->im);
    _mm256_storeu_si256((__m256i *)(void *)turns, p->turns);
    q.re = re[l];
    q.im = im[l];
    q.exp = p->exp[l];
    q.turns = (long)turns[l];
    return q;
}

/* flist_eval2_body in four lanes. */
static inline QUAD_TARGET __attribute__((always_inline)) void
flist_eval4_body(const flist *l, __m256d w, __m256d w2, double near_tol, prod (*up)[NCHAIN],
                 prod *down, int *ok, int near_on, int may_pi)
{
    const __m256d tol = _mm256_set1_pd(near_tol);
    prod4 c0, c1, d;
    __m256d near = _mm256_setzero_pd(), tiny = _mm256_setzero_pd();
    size_t i = 0, n = l->nup;
    int k, bad;

    prod4_init(&c0);
    prod4_init(&c1);
    prod4_init(&d);
    for (; i + 2 <= n; i += 2) {
        quad_step4(l->uq0[i], l->uq1[i], w, w2, tol, &c0, &near, &tiny, near_on, may_pi);
        quad_step4(l->uq0[i + 1], l->uq1[i + 1], w, w2, tol, &c1, &near, &tiny, near_on, may_pi);
    }
    if (i < n)
        quad_step4(l->uq0[i], l->uq1[i], w, w2, tol, &c0, &near, &tiny, near_on, may_pi);
    for (i = 0; i < l->nlin; i++)
        prod4_mul(&c1, _mm256_set1_pd(-l->lin[i]), w, 0);
    for (i = 0; i < l->ndown; i++)
        quad_step4(l->dq0[i], l->dq1[i], w, w2, tol, &d, &near, &tiny, near_on, may_pi);
    bad = _mm256_movemask_pd(_mm256_or_pd(near, tiny));
    for (k = 0; k < 4; k++) {
        up[k][0] = prod4_lane(&c0, k);
        up[k][1] = prod4_lane(&c1, k);
        down[k] = prod4_lane(&d, k);
        ok[k] = !(bad >> k & 1);
    }
}

static QUAD_TARGET void flist_eval4(const flist *l, const double *wl, double near_tol,
                                    prod (*up)[NCHAIN], prod *down, int *ok)
{
    __m256d w = _mm256_loadu_pd(wl), w2 = _mm256_mul_pd(w, w);

    if (near_tol > 0.0) {
        if (l->undamped)
            flist_eval4_body(l, w, w2, near_tol, up, down, ok, 1, 1);
        else
            flist_eval4_body(l, w, w2, near_tol, up, down, ok, 1, 0);
    } else {
        if (l->undamped)
            flist_eval4_body(l, w, w2, 0.0, up, down, ok, 0, 1);
        else
            flist_eval4_body(l, w, w2, 0.0, up, down, ok, 0, 0);
    }
    /* The upper halves of the registers zeroed: SSE code run with them in
     * use (the callers', libm's) took half as long again as the whole
     * sweep, by a penalty on every legacy SSE instruction, and GCC did not
     * add this itself for a target("avx2") function. */
    _mm256_zeroupper();
}

/* fast_pair at w[0..4) (h[l], phase[l] likewise); the caller has made sure
 * that the processor has AVX2. */
static QUAD_TARGET void fast_quad(const tf_fastresp *f, const double *w, double complex **h,
                                  double **phase, int *ok)
{
    prod up[4][NCHAIN], down[4];
    den_at d[4];
    int nok[4], l;
    size_t k;

    for (l = 0; l < 4; l++)
        if (!(w[l] >= W_MIN && w[l] <= W_MAX))
            break;
    if (f->wide || l < 4) {
        fast_pair(f, w, h, phase, ok);
        fast_pair(f, w + 2, h + 2, phase + 2, ok + 2);
        return;
    }
    flist_eval4(&f->den, w, TF_FAST_NEAR_POLE, up, down, ok);
    for (l = 0; l < 4; l++)
        den_finish(f, up[l], &down[l], phase[l] != NULL, &d[l]);
    for (k = 0; k < f->p; k++) {
        flist_eval4(&f->num[k], w, 0.0, up, down, nok);
        for (l = 0; l < 4; l++)
            ok[l] = output_value(f, k, &d[l], up[l], &down[l], ok[l] && nok[l], h[l], phase[l]);
    }
}

/* 1 when fast_quad may run here. */
static int have_avx2(void)
{
    return __builtin_cpu_supports("avx2") != 0;
}
#else
#define HAVE_QUAD 0
#endif

static int hess_point(tf_fastresp *f, double w, double complex *h, char *err)
{
    int rc;

    pthread_mutex_lock(&f->lock);
    rc = tf_freqresp_eval(f->hess, w, h, err);
    pthread_mutex_unlock(&f->lock);
    return rc;
}

static int eval_point(tf_fastresp *f, double w, double complex *h, double *phase, char *err)
{
    if (!(w > 0.0) || !isfinite(w))
        return tf_status_set(err, TF_EINPUT, "frequency %g rad/s: frequencies must be > 0", w);
    if (f->fast || (phase && f->have_phase)) {
        if (fast_point(f, w, h, phase) && f->fast)
            return TF_OK;
    }
    return hess_point(f, w, h, err);
}

/* eval_point at w[0] and w[1] (h[l], phase[l] as fast_pair takes them),
 * the factored form of both in one pass; the first failure is w[0]'s. */
static int eval_pair(tf_fastresp *f, const double *w, double complex **h, double **phase, char *err)
{
    int ok[2] = {0, 0}, l, rc;

    if (!(w[0] > 0.0) || !isfinite(w[0]) || !(w[1] > 0.0) || !isfinite(w[1])) {
        if ((rc = eval_point(f, w[0], h[0], phase[0], err)) != TF_OK)
            return rc;
        return eval_point(f, w[1], h[1], phase[1], err);
    }
    if (f->fast || (phase[0] && f->have_phase))
        fast_pair(f, w, h, phase, ok);
    for (l = 0; l < 2; l++)
        if (!(ok[l] && f->fast) && (rc = hess_point(f, w[l], h[l], err)) != TF_OK)
            return rc;
    return TF_OK;
}

#if HAVE_QUAD
/* eval_pair at w[0..4): the factored form of all four in one pass (the
 * caller has checked for AVX2); the first failure is the lowest index's. */
static int eval_quad(tf_fastresp *f, const double *w, double complex **h, double **phase, char *err)
{
    int ok[4] = {0, 0, 0, 0}, l, rc;

    for (l = 0; l < 4; l++)
        if (!(w[l] > 0.0) || !isfinite(w[l]))
            break;
    if (l < 4) {
        if ((rc = eval_pair(f, w, h, phase, err)) != TF_OK)
            return rc;
        return eval_pair(f, w + 2, h + 2, phase + 2, err);
    }
    if (f->fast || (phase[0] && f->have_phase))
        fast_quad(f, w, h, phase, ok);
    for (l = 0; l < 4; l++)
        if (!(ok[l] && f->fast) && (rc = hess_point(f, w[l], h[l], err)) != TF_OK)
            return rc;
    return TF_OK;
}
#endif

/* Adds w to the check list when it lies in [wmin, wmax]. */
static void add_check(double *list, size_t *n, double w, double wmin, double wmax)
{
    if (w >= wmin && w <= wmax)
        list[(*n)++] = w;
}

/* One thread's part of the check: the frequencies wc[0..nc) with its own
 * Hessenberg workspace. */
typedef struct {
    const tf_fastresp *f;
    tf_freqresp *hess;
    const double *wc;
    size_t nc;
    double err, worst_w; /* the largest relative difference, and where */
    size_t count;        /* frequencies compared */
    int nomem;
} check_part;

static void *check_run(void *arg)
{
    check_part *c = arg;
    size_t p = c->f->p, i, k;
    double complex *hf = malloc(2 * (p ? p : 1) * sizeof *hf), *hh = hf + p;
    char herr[TF_ERRLEN];

    c->err = c->worst_w = 0.0;
    c->count = 0;
    c->nomem = hf == NULL;
    for (i = 0; i < c->nc && hf != NULL; i++) {
        if (tf_freqresp_eval(c->hess, c->wc[i], hh, herr) != TF_OK)
            continue; /* at a pole: no value to compare */
        if (!fast_point(c->f, c->wc[i], hf, NULL))
            continue; /* near a pole: the Hessenberg solve answers there anyway */
        c->count++;
        for (k = 0; k < p; k++) {
            double e = cabs(hf[k] - hh[k]) / cabs(hh[k]);

            if (!(e <= c->err) && hh[k] != 0.0) {
                c->err = isnan(e) ? HUGE_VAL : e;
                c->worst_w = c->wc[i];
            }
        }
    }
    free(hf);
    return NULL;
}

/* Check lists at least this long are split over two threads, the second
 * with a Hessenberg workspace of its own (a reduction of the n-state
 * matrix, cheap beside the solves it saves). */
#define CHECK_THREAD_MIN 64

/* Compares the factored form with the Hessenberg solve at the check
 * frequencies; sets f->fast and the note.  hess2 is the second thread's
 * Hessenberg workspace, or NULL to build one here; it is freed here. */
static int check(tf_fastresp *f, const tf_ss *ss, const tf_zpk *z, double wmin, double wmax,
                 tf_freqresp *hess2, char *err)
{
    size_t cap = TF_FAST_CHECK_POINTS + 1 + 2 * z->n * (1 + z->p), nc = 0, i, k;
    double *wc = malloc(cap * sizeof *wc), worst_w = 0.0;
    check_part part[2];
    pthread_t tid;
    int rc = TF_OK, threaded = 0;
    char herr[TF_ERRLEN];

    if (wc == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    /* A one-frequency range has no TF_FAST_CHECK_MIN distinct frequencies:
     * it is checked over the decade around it, its own frequency included,
     * a stricter test than its own point alone. */
    if (!(wmax > wmin)) {
        add_check(wc, &nc, wmin, wmin, wmin);
        wmin /= sqrt(10.0);
        wmax *= sqrt(10.0);
    }
    for (i = 0; i < TF_FAST_CHECK_POINTS; i++) {
        double t = (double)i / (double)(TF_FAST_CHECK_POINTS - 1);

        add_check(wc, &nc, i + 1 == TF_FAST_CHECK_POINTS ? wmax : wmin * pow(wmax / wmin, t), wmin,
                  wmax);
    }
    for (i = 0; i < z->n; i++) {
        add_check(wc, &nc, fabs(cimag(z->pole[i])), wmin, wmax);
        add_check(wc, &nc, cabs(z->pole[i]), wmin, wmax);
    }
    for (k = 0; k < z->p; k++)
        for (i = 0; i < z->n_zero[k]; i++) {
            add_check(wc, &nc, fabs(cimag(z->zero[k * z->n + i])), wmin, wmax);
            add_check(wc, &nc, cabs(z->zero[k * z->n + i]), wmin, wmax);
        }
    /* A conjugate pair adds the same two frequencies twice, and a mode
     * can be a pole and a zero's neighbour: each frequency is checked once. */
    qsort(wc, nc, sizeof *wc, cmp_double);
    for (i = k = 0; i < nc; i++)
        if (k == 0 || wc[i] != wc[k - 1])
            wc[k++] = wc[i];
    nc = k;
    f->fast = 1;
    part[0].f = part[1].f = f;
    part[0].hess = f->hess;
    part[0].wc = wc;
    part[0].nc = nc;
    if (nc >= CHECK_THREAD_MIN &&
        (hess2 != NULL || tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess2, herr) == TF_OK)) {
        part[0].nc = nc / 2;
        part[1].hess = hess2;
        part[1].wc = wc + nc / 2;
        part[1].nc = nc - nc / 2;
        threaded = pthread_create(&tid, NULL, check_run, &part[1]) == 0;
        if (!threaded)
            part[0].nc = nc;
    }
    check_run(&part[0]);
    if (threaded) {
        pthread_join(tid, NULL);
        /* the first frequency of the list with the largest difference */
        part[0].nomem |= part[1].nomem;
        part[0].count += part[1].count;
        if (!(part[1].err <= part[0].err)) {
            part[0].err = part[1].err;
            part[0].worst_w = part[1].worst_w;
        }
    }
    if (part[0].nomem) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    f->check_count = part[0].count;
    f->check_err = part[0].err;
    worst_w = part[0].worst_w;
    if (f->check_count < TF_FAST_CHECK_MIN) {
        f->fast = 0;
        snprintf(f->note, sizeof f->note,
                 "response by the Hessenberg solve: only %zu check frequencies could be compared "
                 "with it (%d needed)",
                 f->check_count, TF_FAST_CHECK_MIN);
    } else if (f->check_err > TF_FAST_CHECK_TOL) {
        f->fast = 0;
        snprintf(f->note, sizeof f->note,
                 "response by the Hessenberg solve: the factored form differs from it by %.2g "
                 "at %.6g Hz (limit %.0e)",
                 f->check_err, worst_w / (2.0 * M_PI), TF_FAST_CHECK_TOL);
    } else {
        snprintf(f->note, sizeof f->note,
                 "response by the factored (zpk) form, checked against the Hessenberg solve at "
                 "%zu frequencies (largest relative difference %.2g)",
                 f->check_count, f->check_err);
    }
done:
    tf_freqresp_free(hess2);
    free(wc);
    return rc;
}

/* 1 when every root of l is finite and within Q0_MAX, Q1_MAX. */
static int flist_in_range(const flist *l)
{
    size_t i;

    for (i = 0; i < l->nup; i++)
        if (!(l->uq0[i] <= Q0_MAX && l->uq1[i] <= Q1_MAX))
            return 0;
    for (i = 0; i < l->ndown; i++)
        if (!(l->dq0[i] <= Q0_MAX && l->dq1[i] <= Q1_MAX))
            return 0;
    for (i = 0; i < l->nlin; i++)
        if (!(fabs(l->lin[i]) <= Q0_MAX))
            return 0;
    return 1;
}

/* Builds the factored form from z; returns 0 when a root list cannot be
 * grouped or has roots beyond the range above (then the workspace stays on
 * the Hessenberg solve). */
static int build_lists(tf_fastresp *f, const tf_zpk *z, int *nomem)
{
    size_t k;
    int rc;

    *nomem = 0;
    f->num = calloc(f->p, sizeof *f->num);
    f->gain = malloc(f->p * sizeof *f->gain);
    f->gmant = malloc(f->p * sizeof *f->gmant);
    f->gexp = malloc(f->p * sizeof *f->gexp);
    if (f->num == NULL || f->gain == NULL || f->gmant == NULL || f->gexp == NULL) {
        *nomem = 1;
        return 0;
    }
    if ((rc = flist_build(&f->den, z->pole, z->n)) != TF_OK) {
        *nomem = rc == TF_ENOMEM;
        return 0;
    }
    for (k = 0; k < f->p; k++) {
        f->gain[k] = z->gain[k];
        f->gmant[k] = frexp(z->gain[k], &f->gexp[k]);
        if ((rc = flist_build(&f->num[k], z->zero + k * z->n, z->n_zero[k])) != TF_OK) {
            *nomem = rc == TF_ENOMEM;
            return 0;
        }
        f->wide |= !flist_in_range(&f->num[k]);
    }
    f->wide |= !flist_in_range(&f->den);
    return 1;
}

/* The Hessenberg workspaces of tf_fastresp_alloc: its own and, where the
 * factored form will be checked, the check's second one.  Neither needs the
 * roots, so they are built on a thread of their own while the calling
 * thread finds the roots (for the paper's 24 states about 1.5 ms of the
 * 5 ms before the first row, the roots taking as long). */
typedef struct {
    const tf_ss *ss;
    int want2;
    tf_freqresp *hess, *hess2;
    int rc;
    char err[TF_ERRLEN];
} hess_job;

static void *hess_build(void *arg)
{
    hess_job *j = arg;
    char herr[TF_ERRLEN];

    j->rc = tf_freqresp_alloc(j->ss, TF_FREQ_HESS, &j->hess, j->err);
    /* a second workspace that cannot be built leaves the check to build
     * its own, as it did before */
    if (j->rc == TF_OK && j->want2 &&
        tf_freqresp_alloc(j->ss, TF_FREQ_HESS, &j->hess2, herr) != TF_OK)
        j->hess2 = NULL;
    return NULL;
}

int tf_fastresp_alloc(const tf_ss *ss, double wmin, double wmax, tf_fastresp **out, char *err)
{
    tf_fastresp *f;
    tf_zpk *z = NULL;
    char zerr[TF_ERRLEN];
    int rc, nomem, zrc, threaded;
    hess_job hj;
    pthread_t tid;

    *out = NULL;
    if (!(wmin > 0.0) || !(wmax >= wmin) || !isfinite(wmax))
        return tf_status_set(err, TF_EINPUT, "bad frequency range %g to %g rad/s", wmin, wmax);
    f = calloc(1, sizeof *f);
    if (f == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    f->n = ss->n;
    f->p = ss->p;
    pthread_mutex_init(&f->lock, NULL);
    memset(&hj, 0, sizeof hj);
    hj.ss = ss;
    hj.want2 = ss->n <= TF_FAST_MAX_STATES;
    threaded = pthread_create(&tid, NULL, hess_build, &hj) == 0;
    if (!threaded)
        hess_build(&hj);
    zrc = tf_zpk_build(ss, TF_DISP, &z, zerr);
    if (threaded)
        pthread_join(tid, NULL);
    f->hess = hj.hess;
    if ((rc = hj.rc) != TF_OK) {
        tf_freqresp_free(hj.hess2);
        memcpy(err, hj.err, TF_ERRLEN);
        goto fail;
    }
    if (zrc != TF_OK) {
        tf_freqresp_free(hj.hess2);
        snprintf(f->note, sizeof f->note,
                 "response by the Hessenberg solve (no factored form: %.400s)", zerr);
        *out = f;
        return TF_OK;
    }
    if (!build_lists(f, z, &nomem)) {
        tf_freqresp_free(hj.hess2);
        if (nomem) {
            rc = tf_status_set(err, TF_ENOMEM, "out of memory");
            goto fail;
        }
        snprintf(f->note, sizeof f->note,
                 "response by the Hessenberg solve (the roots are not in conjugate pairs)");
        tf_zpk_free(z);
        *out = f;
        return TF_OK;
    }
    f->have_phase = 1;
    if (f->wide || ss->n > TF_FAST_MAX_STATES) {
        tf_freqresp_free(hj.hess2);
        hj.hess2 = NULL;
    }
    if (f->wide) {
        snprintf(f->note, sizeof f->note,
                 "response by the Hessenberg solve (roots beyond 1e45 rad/s: the factored form "
                 "gives the phase reference only)");
    } else if (ss->n > TF_FAST_MAX_STATES) {
        snprintf(f->note, sizeof f->note,
                 "response by the Hessenberg solve (%zu states: the factored form is tried up to "
                 "%d)",
                 ss->n, TF_FAST_MAX_STATES);
    } else if ((rc = check(f, ss, z, wmin, wmax, hj.hess2, err)) != TF_OK) {
        goto fail;
    }
    /* Kept: a caller whose check failed needs the roots for its phase. */
    f->zpk = z;
    *out = f;
    return TF_OK;
fail:
    tf_zpk_free(z);
    tf_fastresp_free(f);
    return rc;
}

void tf_fastresp_free(tf_fastresp *f)
{
    size_t k;

    if (f == NULL)
        return;
    tf_freqresp_free(f->hess);
    tf_zpk_free(f->zpk);
    pthread_mutex_destroy(&f->lock);
    flist_free(&f->den);
    if (f->num)
        for (k = 0; k < f->p; k++)
            flist_free(&f->num[k]);
    free(f->num);
    free(f->gain);
    free(f->gmant);
    free(f->gexp);
    free(f);
}

int tf_fastresp_is_fast(const tf_fastresp *f)
{
    return f->fast;
}

int tf_fastresp_has_phase(const tf_fastresp *f)
{
    return f->have_phase;
}

const tf_zpk *tf_fastresp_zpk(const tf_fastresp *f)
{
    return f->zpk;
}

double tf_fastresp_check_error(const tf_fastresp *f)
{
    return f->check_err;
}

size_t tf_fastresp_check_count(const tf_fastresp *f)
{
    return f->check_count;
}

const char *tf_fastresp_note(const tf_fastresp *f)
{
    return f->note;
}

int tf_fastresp_eval(tf_fastresp *f, double omega, double complex *h, char *err)
{
    return eval_point(f, omega, h, NULL, err);
}

/* One thread's share of a sweep. */
typedef struct {
    tf_fastresp *f;
    const double *omega;
    size_t nf;
    double complex *h;
    double *phase;
    int rc;
    char err[TF_ERRLEN];
} share;

static void *sweep_share(void *arg)
{
    share *s = arg;
    size_t i, p = s->f->p;

    s->rc = TF_OK;
    i = 0;
#if HAVE_QUAD
    if (have_avx2())
        for (; i + 3 < s->nf && s->rc == TF_OK; i += 4) {
            double complex *h[4];
            double *ph[4];
            int l;

            for (l = 0; l < 4; l++) {
                h[l] = s->h + (i + (size_t)l) * p;
                ph[l] = s->phase ? s->phase + (i + (size_t)l) * p : NULL;
            }
            s->rc = eval_quad(s->f, s->omega + i, h, ph, s->err);
        }
#endif
    for (; i + 1 < s->nf && s->rc == TF_OK; i += 2) {
        double complex *h[2] = {s->h + i * p, s->h + (i + 1) * p};
        double *ph[2] = {s->phase ? s->phase + i * p : NULL,
                         s->phase ? s->phase + (i + 1) * p : NULL};

        s->rc = eval_pair(s->f, s->omega + i, h, ph, s->err);
    }
    if (i < s->nf && s->rc == TF_OK)
        s->rc =
            eval_point(s->f, s->omega[i], s->h + i * p, s->phase ? s->phase + i * p : NULL, s->err);
    return NULL;
}

int tf_fastresp_sweep(tf_fastresp *f, const double *omega, size_t nf, double complex *h,
                      double *phase, char *err)
{
    share s[2];
    pthread_t tid;
    size_t half = nf / 2, p = f->p;

    if (phase && !f->have_phase)
        return tf_status_set(err, TF_EINPUT, "no factored form: no continuous phase");
    s[0].f = s[1].f = f;
    s[0].omega = omega;
    s[0].nf = nf;
    s[0].h = h;
    s[0].phase = phase;
    if (nf < TF_FAST_THREAD_MIN) {
        sweep_share(&s[0]);
        if (s[0].rc != TF_OK)
            tf_status_set(err, s[0].rc, "%s", s[0].err);
        return s[0].rc;
    }
    /* The second half on a new thread, the first on this one; the first
     * half's error, if any, is the one at the lowest frequency index. */
    s[0].nf = half;
    s[1].omega = omega + half;
    s[1].nf = nf - half;
    s[1].h = h + half * p;
    s[1].phase = phase ? phase + half * p : NULL;
    if (pthread_create(&tid, NULL, sweep_share, &s[1]) != 0) {
        s[0].nf = nf;
        sweep_share(&s[0]);
    } else {
        sweep_share(&s[0]);
        pthread_join(tid, NULL);
        if (s[0].rc == TF_OK && s[1].rc != TF_OK)
            s[0] = s[1];
    }
    if (s[0].rc != TF_OK)
        tf_status_set(err, s[0].rc, "%s", s[0].err);
    return s[0].rc;
}
