/* test_timeresp.c: impulse and sine responses against closed forms and partial fractions. */
#include "testutil.h"

#include "tfgen/expm.h"
#include "tfgen/freqresp.h"
#include "tfgen/modes.h"
#include "tfgen/ss.h"
#include "tfgen/timeresp.h"

#include <lapacke.h>
#include <stdlib.h>

/* The accuracy promised for time responses: two methods agree to this,
 * norm-wise over a run (max |difference| / max |value| per output and quantity). */
#define TWO_METHOD_TOL 1e-8

/* Closed forms of one or two masses are evaluated to a few ulp: the only
 * error left is the exponential's, about 1e-13 relative. */
#define CLOSED_TOL 1e-11

struct run {
    size_t ns, p;
    double *t, *u, *y; /* y[(k * p + i) * 3 + q] */
};

/* Runs tf_timeresp over ns samples into r (fails the test on error). */
static void run_response(const tf_model *m, const tf_ss *ss, const tf_input *in, double dt,
                         size_t ns, struct run *r)
{
    tf_timeresp *w = NULL;
    char err[TF_ERRLEN] = "";
    size_t k;
    int rc = tf_timeresp_alloc(m, ss, in, dt * (double)(ns - 1), ns, &w, err);

    if (rc != TF_OK)
        print_error("%s\n", err);
    assert_int_equal(rc, TF_OK);
    r->ns = ns;
    r->p = ss->p;
    r->t = malloc(ns * sizeof *r->t);
    r->u = malloc(ns * sizeof *r->u);
    r->y = malloc(ns * ss->p * 3 * sizeof *r->y);
    assert_non_null(r->t);
    assert_non_null(r->u);
    assert_non_null(r->y);
    for (k = 0; k < ns; k++) {
        rc = tf_timeresp_next(w, &r->t[k], &r->u[k], r->y + k * ss->p * 3, err);
        assert_int_equal(rc, TF_OK);
    }
    tf_timeresp_free(w);
}

static void free_run(struct run *r)
{
    free(r->t);
    free(r->u);
    free(r->y);
}

/* Norm-wise relative difference of output i, quantity q, of a run and
 * reference values want[k] (k < ns). */
static double normwise(const struct run *r, size_t i, int q, const double *want)
{
    double num = 0.0, den = 0.0;
    size_t k;

    for (k = 0; k < r->ns; k++) {
        double g = r->y[(k * r->p + i) * 3 + (size_t)q];

        if (fabs(g - want[k]) > num)
            num = fabs(g - want[k]);
        if (fabs(want[k]) > den)
            den = fabs(want[k]);
    }
    return num / den;
}

/* ---- one mass on a spring and damper: closed forms -------------------- */

static const char one_mass[] = "units si\n"
                               "mass m 2.37\n"
                               "link s m ground 873.1 5.13\n"
                               "force m\n"
                               "output m\n";

/* Impulse: x = e^(-sigma t) sin(wd t) / (m wd), and its derivatives. */
static void test_one_mass_impulse(void **state)
{
    tf_model *m = parse_model(one_mass);
    size_t out = 0, ns = 1501, k;
    tf_ss *ss = build_ss(m, &out, 1);
    tf_input in = {TF_INPUT_IMPULSE, 0.0, 0.0};
    double mm = 2.37, kk = 873.1, cc = 5.13, sg = cc / (2.0 * mm);
    double wd = sqrt(kk / mm - sg * sg), dt = 2e-3;
    double *x = malloc(ns * sizeof *x), *v = malloc(ns * sizeof *v), *a = malloc(ns * sizeof *a);
    struct run r;

    (void)state;
    run_response(m, ss, &in, dt, ns, &r);
    for (k = 0; k < ns; k++) {
        double t = r.t[k], e = exp(-sg * t), sn = sin(wd * t), cs = cos(wd * t);

        /* t_k = k tmax / (ns - 1), the double nearest k dt here. */
        assert_rel(t, (double)k * dt, 1e-15);
        assert_true(r.u[k] == 0.0);
        x[k] = e * sn / (mm * wd);
        v[k] = e * (wd * cs - sg * sn) / (mm * wd);
        a[k] = e * ((sg * sg - wd * wd) * sn - 2.0 * sg * wd * cs) / (mm * wd);
    }
    assert_true(normwise(&r, 0, TF_DISP, x) < CLOSED_TOL);
    assert_true(normwise(&r, 0, TF_VEL, v) < CLOSED_TOL);
    assert_true(normwise(&r, 0, TF_ACC, a) < CLOSED_TOL);
    /* t = 0+: the impulse leaves velocity 1/m and no displacement. */
    assert_true(r.y[TF_DISP] == 0.0);
    assert_rel(r.y[TF_VEL], 1.0 / mm, 1e-15);
    free(x);
    free(v);
    free(a);
    free_run(&r);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* Sine from rest: particular Im(G e^(jwt)), G = F / (k - m w^2 + j c w),
 * plus the free vibration Re(Z e^(lambda t)) that starts it from rest. */
static void test_one_mass_sine(void **state)
{
    tf_model *m = parse_model(one_mass);
    size_t out = 0, ns = 2001, k;
    tf_ss *ss = build_ss(m, &out, 1);
    double amp = 15.3, fhz = 3.17, w = 2.0 * M_PI * fhz;
    tf_input in = {TF_INPUT_SINE, amp, fhz};
    double mm = 2.37, kk = 873.1, cc = 5.13, sg = cc / (2.0 * mm);
    double wd = sqrt(kk / mm - sg * sg), dt = 1.5e-3;
    double complex g = amp / (kk - mm * w * w + I * cc * w), lam = -sg + I * wd, z;
    double *x = malloc(ns * sizeof *x), *v = malloc(ns * sizeof *v), *a = malloc(ns * sizeof *a);
    double c1, c2;
    struct run r;

    (void)state;
    /* h(0) = -x_p(0), h'(0) = -v_p(0) with h = e^(-sg t)(c1 cos + c2 sin). */
    c1 = -cimag(g);
    c2 = (-w * creal(g) + sg * c1) / wd;
    z = c1 - I * c2;
    run_response(m, ss, &in, dt, ns, &r);
    for (k = 0; k < ns; k++) {
        double t = r.t[k];
        double complex ej = cexp(I * w * t), el = cexp(lam * t);

        x[k] = cimag(g * ej) + creal(z * el);
        v[k] = cimag(I * w * g * ej) + creal(lam * z * el);
        a[k] = cimag(-w * w * g * ej) + creal(lam * lam * z * el);
        assert_rel(r.u[k] + 1.0, amp * sin(w * t) + 1.0, 1e-15);
    }
    assert_true(normwise(&r, 0, TF_DISP, x) < CLOSED_TOL);
    assert_true(normwise(&r, 0, TF_VEL, v) < CLOSED_TOL);
    assert_true(normwise(&r, 0, TF_ACC, a) < CLOSED_TOL);
    free(x);
    free(v);
    free(a);
    free_run(&r);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* ---- a floating pair: rigid drift plus the relative vibration --------- */

/* Impulse on mass 1 of m1 -(k, c)- m2, nothing to ground: the centre of
 * mass moves as t / M, the stretch r = x1 - x2 obeys mu r'' + c r' + k r =
 * (m2 / M) delta, and x1 = t/M + (m2/M) r, x2 = t/M - (m1/M) r. */
static void test_floating_impulse(void **state)
{
    tf_model *m = parse_model("units si\nmass a 3.71\nmass b 1.29\nlink j a b 517.3 2.9\n"
                              "force a\noutput a b\n");
    size_t out[2] = {0, 1}, ns = 3001, k, i;
    tf_ss *ss = build_ss(m, out, 2);
    tf_input in = {TF_INPUT_IMPULSE, 0.0, 0.0};
    double m1 = 3.71, m2 = 1.29, mt = m1 + m2, mu = m1 * m2 / mt, kk = 517.3, cc = 2.9;
    double sg = cc / (2.0 * mu), wd = sqrt(kk / mu - sg * sg), dt = 1e-3;
    double *want[2][3];
    struct run r;

    (void)state;
    for (i = 0; i < 2; i++)
        for (k = 0; k < 3; k++)
            want[i][k] = malloc(ns * sizeof(double));
    run_response(m, ss, &in, dt, ns, &r);
    for (k = 0; k < ns; k++) {
        double t = r.t[k], e = exp(-sg * t), sn = sin(wd * t), cs = cos(wd * t);
        double rr = (m2 / mt) * e * sn / (mu * wd);
        double rv = (m2 / mt) * e * (wd * cs - sg * sn) / (mu * wd);
        double ra = (m2 / mt) * e * ((sg * sg - wd * wd) * sn - 2.0 * sg * wd * cs) / (mu * wd);

        want[0][TF_DISP][k] = t / mt + (m2 / mt) * rr;
        want[0][TF_VEL][k] = 1.0 / mt + (m2 / mt) * rv;
        want[0][TF_ACC][k] = (m2 / mt) * ra;
        want[1][TF_DISP][k] = t / mt - (m1 / mt) * rr;
        want[1][TF_VEL][k] = 1.0 / mt - (m1 / mt) * rv;
        want[1][TF_ACC][k] = -(m1 / mt) * ra;
    }
    for (i = 0; i < 2; i++)
        for (k = 0; k < 3; k++) {
            assert_true(normwise(&r, i, (int)k, want[i][k]) < CLOSED_TOL);
            free(want[i][k]);
        }
    free_run(&r);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* ---- the paper model: partial fractions from poles and residues -------- */

/*
 * The second method.  H(s) = c (sI - A)^-1 b of a displacement output is
 * r2/s^2 + r1/s + sum_j r_j / (s - p_j) over the simple nonzero poles, with
 * r_j = (c v_j)(u_j^H b) / (u_j^H v_j) from the right and left eigenvectors
 * of LAPACKE_dgeev.  The defective double pole at 0 of the floating body is
 * handled analytically: r2 = 1 / M_total (the whole body is one part) and
 * r1 = -sum_j r_j, since h(0+) = c b = 0 for a displacement.
 */
struct pfrac {
    size_t np;
    double complex *pole, *res; /* np nonzero poles, residues per output */
    double r2, *r1;
};

static void partial_fractions(const tf_ss *ss, double mtotal, struct pfrac *pf)
{
    size_t n = ss->n, p = ss->p, i, j, k, nz = ss->n_zero_poles, *idx;
    lapack_int ln = (lapack_int)n;
    double *a = malloc(n * n * sizeof *a), *wr = malloc(n * sizeof *wr),
           *wi = malloc(n * sizeof *wi);
    double *vl = malloc(n * n * sizeof *vl), *vr = malloc(n * n * sizeof *vr);
    double complex *v = malloc(n * sizeof *v), *u = malloc(n * sizeof *u);

    assert_true(a && wr && wi && vl && vr && v && u);
    /* Either grounded (no pole at 0) or one floating body (a double pole). */
    assert_true(nz == 0 || (nz == 2 && ss->n_floating == 1));
    memcpy(a, ss->a, n * n * sizeof *a);
    assert_int_equal(LAPACKE_dgeev(LAPACK_COL_MAJOR, 'V', 'V', ln, a, ln, wr, wi, vl, ln, vr, ln),
                     0);
    /* Drop the nz eigenvalues nearest 0 (the defective pair near +-3e-6). */
    idx = malloc(n * sizeof *idx);
    for (i = 0; i < n; i++)
        idx[i] = i;
    for (i = 0; i < nz; i++)
        for (j = i + 1; j < n; j++)
            if (hypot(wr[idx[j]], wi[idx[j]]) < hypot(wr[idx[i]], wi[idx[i]])) {
                size_t tmp = idx[i];

                idx[i] = idx[j];
                idx[j] = tmp;
            }
    pf->np = n - nz;
    pf->pole = malloc(pf->np * sizeof *pf->pole);
    pf->res = malloc(pf->np * p * sizeof *pf->res);
    pf->r1 = malloc(p * sizeof *pf->r1);
    pf->r2 = nz ? 1.0 / mtotal : 0.0;
    for (i = 0; i < p; i++)
        pf->r1[i] = 0.0;
    for (k = nz; k < n; k++) {
        size_t e = idx[k], col = e, q;
        double sgn = 1.0;
        double complex ub = 0.0, uv = 0.0;

        /* A pair is stored as (re, im) in columns e, e+1 for the first
         * (wi > 0) of the two; the second is its conjugate. */
        if (wi[e] < 0.0) {
            col = e - 1;
            sgn = -1.0;
        }
        for (i = 0; i < n; i++) {
            double im = wi[e] != 0.0 ? sgn * vr[i + (col + 1) * n] : 0.0;
            double iml = wi[e] != 0.0 ? sgn * vl[i + (col + 1) * n] : 0.0;

            v[i] = CMPLX(vr[i + col * n], im);
            u[i] = CMPLX(vl[i + col * n], iml);
        }
        for (i = 0; i < n; i++) {
            ub += conj(u[i]) * ss->b[i];
            uv += conj(u[i]) * v[i];
        }
        pf->pole[k - nz] = CMPLX(wr[e], wi[e]);
        for (q = 0; q < p; q++) {
            double complex cv = v[2 * ss->output[q] + 1];
            double complex r = cv * ub / uv;

            pf->res[(k - nz) * p + q] = r;
            if (nz)
                pf->r1[q] -= creal(r);
        }
    }
    free(idx);
    free(a);
    free(wr);
    free(wi);
    free(vl);
    free(vr);
    free(v);
    free(u);
}

static void free_pfrac(struct pfrac *pf)
{
    free(pf->pole);
    free(pf->res);
    free(pf->r1);
}

/* Output q, quantity d (0 disp, 1 vel, 2 acc) at time t by partial
 * fractions: the impulse response, or the sine response from rest
 * (amp, w) when w > 0. */
static double pf_eval(const struct pfrac *pf, size_t p, size_t q, int d, double t, double amp,
                      double w)
{
    double complex sum = 0.0, hjw = 0.0;
    double rigid;
    size_t j;

    if (w == 0.0) {
        for (j = 0; j < pf->np; j++)
            sum += pf->res[j * p + q] * cpow(pf->pole[j], d) * cexp(pf->pole[j] * t);
        rigid = d == 0 ? pf->r2 * t + pf->r1[q] : d == 1 ? pf->r2 : 0.0;
        return rigid + creal(sum);
    }
    /* Y(s) = H(s) amp w / (s^2 + w^2). */
    for (j = 0; j < pf->np; j++) {
        double complex pj = pf->pole[j], r = pf->res[j * p + q];

        sum += r * amp * w / (pj * pj + w * w) * cpow(pj, d) * cexp(pj * t);
        hjw += r / (I * w - pj);
    }
    hjw += pf->r2 / (I * w * I * w) + pf->r1[q] / (I * w);
    rigid = d == 0 ? amp / w * (pf->r2 * t + pf->r1[q]) : d == 1 ? amp / w * pf->r2 : 0.0;
    return rigid + creal(sum) + amp * cimag(cpow(I * w, d) * hjw * cexp(I * w * t));
}

/* Runs input in on model m (freed here) with outputs names[0..3) and checks
 * every output and quantity against partial fractions and against e^(At)
 * evaluated directly at each sample (no propagation). */
static void two_methods(tf_model *m, const char *const names[3], const tf_input *in, double dt,
                        size_t ns, int direct_check)
{
    char err[TF_ERRLEN] = "";
    size_t out[3], i, k, n;
    tf_ss *ss;
    struct pfrac pf;
    struct run r;
    double mtotal = 0.0, worst = 0.0, worst_direct = 0.0, w = 0.0;
    double *want = malloc(ns * sizeof *want), *direct = malloc(ns * 3 * 3 * sizeof *direct);
    double *e, *f, *z0;
    size_t na;
    tf_expm *ex = NULL;

    for (i = 0; i < 3; i++)
        assert_int_equal(tf_model_find_mass(m, names[i], &out[i]), TF_OK);
    ss = build_ss(m, out, 3);
    n = ss->n;
    for (i = 0; i < m->n_mass; i++)
        mtotal += m->mass[i].m;
    partial_fractions(ss, mtotal, &pf);
    run_response(m, ss, in, dt, ns, &r);
    if (in->kind == TF_INPUT_SINE)
        w = 2.0 * M_PI * in->freq_hz;
    for (i = 0; i < 3; i++)
        for (int d = 0; d < 3; d++) {
            double e1;

            for (k = 0; k < ns; k++)
                want[k] = pf_eval(&pf, 3, i, d, r.t[k], in->amp, w);
            e1 = normwise(&r, i, d, want);
            if (e1 > worst)
                worst = e1;
            if (!(e1 < TWO_METHOD_TOL))
                print_error("output %zu quantity %d: relative difference %.3g\n", i, d, e1);
            assert_true(e1 < TWO_METHOD_TOL);
        }
    if (!direct_check) {
        print_message("    %s: worst difference from partial fractions %.2e (%zu samples)\n",
                      in->kind == TF_INPUT_SINE ? "sine" : "impulse", worst, ns);
        free(want);
        free(direct);
        free_pfrac(&pf);
        free_run(&r);
        tf_ss_free(ss);
        tf_model_free(m);
        return;
    }
    /* The direct path: z(t_k) = e^(F t_k) z(0) for every k, built here from A, b. */
    na = in->kind == TF_INPUT_SINE ? n + 2 : n;
    e = malloc(na * na * sizeof *e);
    f = calloc(na * na, sizeof *f);
    z0 = calloc(na, sizeof *z0);
    assert_int_equal(tf_expm_alloc(na, &ex, err), TF_OK);
    for (k = 0; k < n; k++)
        for (i = 0; i < n; i++)
            f[i + k * na] = ss->a[i + k * n];
    if (in->kind == TF_INPUT_SINE) {
        for (i = 0; i < n; i++)
            f[i + n * na] = ss->b[i] * in->amp;
        f[n + (n + 1) * na] = w;
        f[(n + 1) + n * na] = -w;
        z0[n + 1] = 1.0;
    } else {
        memcpy(z0, ss->b, n * sizeof *z0);
    }
    for (k = 0; k < ns; k++) {
        assert_int_equal(tf_expm_eval(ex, f, r.t[k], e, NULL, err), TF_OK);
        for (i = 0; i < 3; i++) {
            size_t o = out[i], j;
            double zv = 0.0, zd = 0.0;

            for (j = 0; j < na; j++) {
                zv += e[2 * o + j * na] * z0[j];
                zd += e[2 * o + 1 + j * na] * z0[j];
            }
            direct[(k * 3 + i) * 3 + TF_DISP] = zd;
            direct[(k * 3 + i) * 3 + TF_VEL] = zv;
        }
    }
    for (i = 0; i < 3; i++)
        for (int d = 0; d < 2; d++) {
            double e2;

            for (k = 0; k < ns; k++)
                want[k] = direct[(k * 3 + i) * 3 + (size_t)d];
            e2 = normwise(&r, i, d, want);
            if (e2 > worst_direct)
                worst_direct = e2;
        }
    print_message("    %s: worst difference from partial fractions %.2e, from direct "
                  "e^(At) at each sample %.2e (%zu samples)\n",
                  in->kind == TF_INPUT_SINE ? "sine" : "impulse", worst, worst_direct, ns);
    /* Both paths carry about 1e-11 (measured against a 40-digit e^(At) b). */
    assert_true(worst_direct < 1e-9);
    tf_expm_free(ex);
    free(e);
    free(f);
    free(z0);
    free(want);
    free(direct);
    free_pfrac(&pf);
    free_run(&r);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* The paper model, outputs head, lumbar and seat. */
static void paper_two_methods(const tf_input *in, double dt, size_t ns, int direct_check)
{
    static const char *const names[3] = {"head", "lumbar", "seat"};
    tf_model *m = NULL;

    m = paper_model();
    two_methods(m, names, in, dt, ns, direct_check);
}

/* A fixed pseudo-random sequence in [0, 1) (an LCG: the test must not
 * depend on the C library's rand). */
static double lcg(unsigned long *x)
{
    *x = (*x * 1103515245ul + 12345ul) % 2147483648ul;
    return (double)*x / 2147483648.0;
}

/* A grounded, lightly damped branched model of 20 masses (40 states):
 * masses, stiffnesses and dampers from a fixed pseudo-random sequence. */
static void test_branched_light(void **state)
{
    static const char *const names[3] = {"m19", "m11", "m0"};
    char text[4096];
    size_t len = 0, i;
    unsigned long x = 12345;
    tf_input imp = {TF_INPUT_IMPULSE, 0.0, 0.0}, sine = {TF_INPUT_SINE, 2.3, 7.1};

    (void)state;
    len += (size_t)snprintf(text + len, sizeof text - len, "units si\n");
    for (i = 0; i < 20; i++)
        len += (size_t)snprintf(text + len, sizeof text - len, "mass m%zu %.6g\n", i,
                                0.3 + 12.0 * lcg(&x));
    len += (size_t)snprintf(text + len, sizeof text - len, "link g m0 ground 4321 0.7\n");
    for (i = 1; i < 20; i++) {
        size_t parent = (size_t)(lcg(&x) * (double)i);
        double k = 500.0 + 3e4 * lcg(&x), c = 0.02 + 0.4 * lcg(&x);

        len += (size_t)snprintf(text + len, sizeof text - len, "link l%zu m%zu m%zu %.6g %.6g\n", i,
                                i, parent, k, c);
    }
    snprintf(text + len, sizeof text - len, "force m0\noutput m19\n");
    two_methods(parse_model(text), names, &imp, 1e-3, 3001, 1);
    two_methods(parse_model(text), names, &sine, 1e-3, 3001, 1);
}

/* An undamped free chain: nothing decays, so the rounding of every step
 * stays; against the modal closed form x = t/M + sum phi phi_f
 * sin(w t) / (w mu) (modes.h shapes, modal masses mu) over 60 s. */
static void test_undamped_long(void **state)
{
    tf_model *m = parse_model("units si\nmass a 2.7\nmass b 1.3\nmass c 4.1\nmass d 0.9\n"
                              "link p a b 3300 0\nlink q b c 870 0\nlink r c d 5100 0\n"
                              "force a\noutput d b\n");
    size_t out[2] = {3, 1}, ns = 60001, k, i, j;
    tf_ss *ss = build_ss(m, out, 2);
    tf_modes *md = NULL;
    char err[TF_ERRLEN] = "";
    tf_input in = {TF_INPUT_IMPULSE, 0.0, 0.0};
    double *want = malloc(ns * sizeof *want), mt = 2.7 + 1.3 + 4.1 + 0.9, worst = 0.0;
    struct run r;

    (void)state;
    assert_int_equal(tf_modes_build(m, ss, &md, err), TF_OK);
    run_response(m, ss, &in, 1e-3, ns, &r);
    for (i = 0; i < 2; i++)
        for (int d = 0; d < 2; d++) {
            double e;

            for (k = 0; k < ns; k++) {
                double t = r.t[k], v = d == 0 ? t / mt : 1.0 / mt;

                for (j = 1; j < 4; j++) {
                    double wj = md->wn[j],
                           c = md->shape[out[i] + j * 4] * md->shape[0 + j * 4] / md->modal_mass[j];

                    v += d == 0 ? c * sin(wj * t) / wj : c * cos(wj * t);
                }
                want[k] = v;
            }
            e = normwise(&r, i, d, want);
            worst = fmax(worst, e);
        }
    print_message("    undamped chain, 60 s: worst difference from the modal form %.2e\n", worst);
    assert_true(worst < 1e-9);
    free(want);
    free_run(&r);
    tf_modes_free(md);
    tf_ss_free(ss);
    tf_model_free(m);
}

static void test_paper_impulse(void **state)
{
    tf_input in = {TF_INPUT_IMPULSE, 0.0, 0.0};

    (void)state;
    paper_two_methods(&in, TF_DT_DEFAULT, 2001, 1);
}

static void test_paper_sine(void **state)
{
    tf_input in = {TF_INPUT_SINE, TF_SINE_AMP_DEFAULT, TF_SINE_FREQ_DEFAULT};
    tf_input in2 = {TF_INPUT_SINE, 7.3, 11.9};

    (void)state;
    paper_two_methods(&in, TF_DT_DEFAULT, 2001, 1);
    paper_two_methods(&in2, 7e-4, 4001, 1);
}

/* 60 s of sine at 1 ms, 60000 products by Phi.  Propagating the whole
 * state, rounding grew linearly in the rigid-body and oscillator directions
 * (measured: 1e-9 here); with those in closed form it stays near 1e-12. */
static void test_paper_long_run(void **state)
{
    tf_input in = {TF_INPUT_SINE, TF_SINE_AMP_DEFAULT, TF_SINE_FREQ_DEFAULT};

    (void)state;
    paper_two_methods(&in, TF_DT_DEFAULT, 60001, 0);
    in.kind = TF_INPUT_IMPULSE;
    paper_two_methods(&in, TF_DT_DEFAULT, 60001, 0);
}

/* ---- samples and errors -------------------------------------------------- */

static void test_samples(void **state)
{
    size_t n;
    char err[TF_ERRLEN] = "";

    (void)state;
    assert_int_equal(tf_timeresp_samples(2.0, 1e-3, &n, err), TF_OK);
    assert_int_equal(n, 2001);
    assert_int_equal(tf_timeresp_samples(0.3, 0.1, &n, err), TF_OK);
    assert_int_equal(n, 4);
    assert_int_equal(tf_timeresp_samples(0.7, 0.7, &n, err), TF_OK);
    assert_int_equal(n, 2);
    assert_int_equal(tf_timeresp_samples(1.0005, 1e-3, &n, err), TF_EINPUT);
    assert_non_null(strstr(err, "multiple"));
    assert_int_equal(tf_timeresp_samples(0.0004, 1e-3, &n, err), TF_EINPUT);
    assert_int_equal(tf_timeresp_samples(1.0, 0.0, &n, err), TF_EINPUT);
    assert_int_equal(tf_timeresp_samples(1.0, -1e-3, &n, err), TF_EINPUT);
    assert_int_equal(tf_timeresp_samples(-1.0, 1e-3, &n, err), TF_EINPUT);
    assert_int_equal(tf_timeresp_samples(NAN, 1e-3, &n, err), TF_EINPUT);
    assert_int_equal(tf_timeresp_samples(1.0, INFINITY, &n, err), TF_EINPUT);
    assert_int_equal(tf_timeresp_samples(1e3, 1e-5, &n, err), TF_EINPUT);
    assert_non_null(strstr(err, "samples"));
}

static void test_errors(void **state)
{
    tf_model *m = parse_model(one_mass);
    size_t out = 0;
    tf_ss *ss = build_ss(m, &out, 1);
    tf_timeresp *w = NULL;
    char err[TF_ERRLEN] = "";
    tf_input bad = {TF_INPUT_SINE, 1.0, 0.0};

    (void)state;
    assert_int_equal(tf_timeresp_alloc(m, ss, &bad, 1.0, 11, &w, err), TF_EINPUT);
    assert_null(w);
    bad.freq_hz = -2.0;
    assert_int_equal(tf_timeresp_alloc(m, ss, &bad, 1.0, 11, &w, err), TF_EINPUT);
    bad.freq_hz = 2.0;
    bad.amp = INFINITY;
    assert_int_equal(tf_timeresp_alloc(m, ss, &bad, 1.0, 11, &w, err), TF_EINPUT);
    bad.amp = 1.0;
    assert_int_equal(tf_timeresp_alloc(m, ss, &bad, 0.0, 11, &w, err), TF_EINPUT);
    assert_int_equal(tf_timeresp_alloc(m, ss, &bad, 1.0, 1, &w, err), TF_EINPUT);
    assert_int_equal(tf_timeresp_alloc(m, ss, &bad, 1.0, 11, &w, err), TF_OK);
    tf_timeresp_free(w);
    tf_timeresp_free(NULL);
    tf_ss_free(ss);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_mass_impulse), cmocka_unit_test(test_one_mass_sine),
        cmocka_unit_test(test_floating_impulse), cmocka_unit_test(test_paper_impulse),
        cmocka_unit_test(test_paper_sine),       cmocka_unit_test(test_paper_long_run),
        cmocka_unit_test(test_branched_light),   cmocka_unit_test(test_undamped_long),
        cmocka_unit_test(test_samples),          cmocka_unit_test(test_errors),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
