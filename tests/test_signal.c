/* test_signal.c: signal files, and first-order-hold responses against closed forms and RK4. */
#include "testutil.h"

#include "tfgen/foh.h"
#include "tfgen/iso2631.h"
#include "tfgen/lti.h"
#include "tfgen/series.h"
#include "tfgen/spectrum.h"
#include "tfgen/ss.h"
#include "tfgen/weighting.h"

#include <stdlib.h>

/* A closed form or an independent exact solution agrees to a few thousand
 * ulp of the curve's peak after thousands of steps. */
#define EXACT_TOL 1e-11

/* Two independent methods agree to this, relative to the peak. */
#define TWO_METHOD_TOL 1e-9

/* ---- the reader --------------------------------------------------------- */

static tf_series *parse_ok(const char *text, tf_series_kind kind)
{
    tf_series *s = NULL;
    char err[TF_ERRLEN] = "";
    int rc = tf_series_parse(text, strlen(text), "sig.tsv", kind, &s, err);

    if (rc != TF_OK)
        print_error("%s\n", err);
    assert_int_equal(rc, TF_OK);
    return s;
}

static void parse_bad(const char *text, tf_series_kind kind, int code, const char *msg)
{
    tf_series *s = NULL;
    char err[TF_ERRLEN] = "";
    int rc = tf_series_parse(text, strlen(text), "sig.tsv", kind, &s, err);

    if (rc != code || strcmp(err, msg) != 0)
        print_error("got %d '%s', want %d '%s'\n", rc, err, code, msg);
    assert_int_equal(rc, code);
    assert_string_equal(err, msg);
    assert_null(s);
}

static void test_reader(void **state)
{
    tf_series *s;

    (void)state;
    s = parse_ok("t_s\tacc\n0\t1.5\n0.001\t-2.25\n0.0035\t3e-2\n", TF_SERIES_SIGNAL);
    assert_int_equal(s->n, 3);
    assert_true(s->x[2] == 0.0035 && s->y[2] == 3e-2 && s->y[1] == -2.25);
    tf_series_free(s);
    s = parse_ok("time,value\r\n0, 1\r\n\r\n0.5 ,2\r\n1,3", TF_SERIES_SIGNAL);
    assert_int_equal(s->n, 3);
    assert_true(s->x[1] == 0.5 && s->y[2] == 3.0);
    tf_series_free(s);
    s = parse_ok("  0   7\n 2  8 \n", TF_SERIES_SIGNAL);
    assert_int_equal(s->n, 2);
    tf_series_free(s);
    /* A byte-order mark before the first sample keeps it a sample. */
    s = parse_ok("\xEF\xBB\xBF"
                 "0.25 4\n0.5 5\n",
                 TF_SERIES_SIGNAL);
    assert_int_equal(s->n, 2);
    assert_true(s->x[0] == 0.25 && s->y[0] == 4.0);
    tf_series_free(s);
    s = parse_ok("freq psd\n1 0.01\n80 1e-4\n", TF_SERIES_PSD);
    assert_int_equal(s->n, 2);
    tf_series_free(s);

    parse_bad("t v\n0 1\nx 2\n", TF_SERIES_SIGNAL, TF_EPARSE,
              "sig.tsv:3: time 'x' is not a number");
    parse_bad("0 1\n1 2q\n", TF_SERIES_SIGNAL, TF_EPARSE, "sig.tsv:2: value '2q' is not a number");
    parse_bad("t v\nh2 x\n0 1\n", TF_SERIES_SIGNAL, TF_EPARSE,
              "sig.tsv:2: time 'h2' is not a number");
    parse_bad("t v\n0 1\n", TF_SERIES_SIGNAL, TF_EINPUT,
              "sig.tsv:2: only one sample; at least two are needed");
    parse_bad("t v\n", TF_SERIES_SIGNAL, TF_EINPUT,
              "sig.tsv:1: no samples; at least two are needed");
    parse_bad("", TF_SERIES_SIGNAL, TF_EINPUT,
              "sig.tsv: empty file, no samples; at least two are needed");
    parse_bad("\n\n", TF_SERIES_PSD, TF_EINPUT, "sig.tsv:2: no points; at least two are needed");
    parse_bad("0 1\n0.5 1\n0.5 2\n", TF_SERIES_SIGNAL, TF_EINPUT,
              "sig.tsv:3: time 0.5 s is not after the previous 0.5");
    parse_bad("0 1\n0.5 1\n0.25 2\n", TF_SERIES_SIGNAL, TF_EINPUT,
              "sig.tsv:3: time 0.25 s is not after the previous 0.5");
    parse_bad("0 1\n1 nan\n", TF_SERIES_SIGNAL, TF_EINPUT, "sig.tsv:2: value 'nan' is not finite");
    parse_bad("0 1\ninf 1\n", TF_SERIES_SIGNAL, TF_EINPUT, "sig.tsv:2: time 'inf' is not finite");
    parse_bad("0 1\n1 1e999\n", TF_SERIES_SIGNAL, TF_EINPUT,
              "sig.tsv:2: value '1e999' is not finite");
    parse_bad("0 1\n1 2 3\n", TF_SERIES_SIGNAL, TF_EPARSE,
              "sig.tsv:2: expected 2 columns (time, value), found more");
    parse_bad("0 1\n1\n", TF_SERIES_SIGNAL, TF_EPARSE,
              "sig.tsv:2: expected 2 columns (time, value), found 1");
    parse_bad("0 1\n1,,2\n", TF_SERIES_SIGNAL, TF_EPARSE,
              "sig.tsv:2: expected 2 columns (time, value), found an empty field");
    parse_bad("0 1\n1, 2,\n", TF_SERIES_SIGNAL, TF_EPARSE,
              "sig.tsv:2: expected 2 columns (time, value), found an empty field");
    parse_bad("1 0.1\n0 0.2\n", TF_SERIES_PSD, TF_EINPUT,
              "sig.tsv:2: frequency 0 Hz is not above 0");
    parse_bad("1 0.1\n2 0\n", TF_SERIES_PSD, TF_EINPUT,
              "sig.tsv:2: PSD 0 is not above 0 (points are joined on log-log axes; leave a band "
              "out instead of giving it 0)");
    parse_bad("1 0.1\n1 0.2\n", TF_SERIES_PSD, TF_EINPUT,
              "sig.tsv:2: frequency 1 Hz is not after the previous 1");
    {
        tf_series *f = NULL;
        char err[TF_ERRLEN] = "";

        assert_int_equal(tf_series_read("/nonexistent/sig.tsv", NULL, TF_SERIES_SIGNAL, &f, err),
                         TF_EIO);
        assert_string_equal(err, "cannot open '/nonexistent/sig.tsv': No such file or directory");
    }
}

/* Streaming in small blocks gives the rows of a whole read. */
static void test_reader_blocks(void **state)
{
    char text[4000];
    size_t len = 0, got, total = 0;
    int k;
    tf_series_reader *r = NULL;
    double x[7], y[7];
    char err[TF_ERRLEN] = "";

    (void)state;
    len += (size_t)snprintf(text + len, sizeof text - len, "time\tvalue\n");
    for (k = 0; k < 100; k++)
        len += (size_t)snprintf(text + len, sizeof text - len, "%.3f\t%d\n", 0.001 * k, k * k);
    assert_int_equal(tf_series_open_mem(text, len, "blocks", TF_SERIES_SIGNAL, &r, err), TF_OK);
    for (;;) {
        size_t i;

        assert_int_equal(tf_series_next(r, x, y, 7, &got, err), TF_OK);
        if (got == 0)
            break;
        for (i = 0; i < got; i++)
            assert_true(y[i] == (double)((total + i) * (total + i)));
        total += got;
    }
    assert_int_equal(total, 100);
    tf_series_close(r);
}

/* ---- the simulation ----------------------------------------------------- */

/* One mass on a spring-damper to ground, force on it: m, c, k non-round. */
#define M1 7.3
#define C1 41.7
#define K1 5130.0

static tf_lti *one_mass(tf_quantity q)
{
    static const char text[] = "mass a 7.3\nlink s a ground 5130 41.7\nforce a\noutput a\n";
    tf_model *m = parse_model(text);
    size_t out = 0;
    tf_ss *ss = NULL;
    tf_lti *s = NULL;
    char err[TF_ERRLEN] = "";

    assert_int_equal(tf_ss_build(m, &out, 1, &ss, err), TF_OK);
    assert_int_equal(tf_lti_from_ss(ss, q, &s, err), TF_OK);
    tf_ss_free(ss);
    tf_model_free(m);
    return s;
}

/* Uneven sample times: steps from 0.4 ms to 7 ms in a fixed pattern. */
static double *uneven_times(size_t ns)
{
    double *t = malloc(ns * sizeof *t);
    size_t k;

    t[0] = 0.0;
    for (k = 1; k < ns; k++)
        t[k] = t[k - 1] + 4e-4 + 6.6e-3 * fmod(0.61803398875 * (double)k, 1.0);
    return t;
}

/* Runs the default simulation (the modal path where verified) into y, and
 * the dense path alongside: the two must agree to PATHS_TOL of each
 * output's peak.  *n_expm (if not NULL) is the default's count of steps. */
#define PATHS_TOL 1e-11

static void simulate(const tf_lti *s, const double *t, const double *u, size_t ns, double *y,
                     size_t *n_expm)
{
    tf_foh *w = NULL, *wd = NULL;
    char err[TF_ERRLEN] = "";
    double *yd = malloc(ns * s->p * sizeof *yd);
    size_t i, k;
    int rc;

    assert_int_equal(tf_foh_alloc(s, &w, err), TF_OK);
    rc = tf_foh_run(w, t, u, ns, y, err);
    if (rc != TF_OK)
        print_error("%s\n", err);
    assert_int_equal(rc, TF_OK);
    if (n_expm != NULL)
        *n_expm = tf_foh_exponentials(w);
    assert_int_equal(tf_foh_alloc_dense(s, &wd, err), TF_OK);
    assert_int_equal(tf_foh_run(wd, t, u, ns, yd, err), TF_OK);
    assert_string_equal(tf_foh_method_name(wd), "dense");
    for (i = 0; i < s->p; i++) {
        double peak = 0.0, e = 0.0;

        for (k = 0; k < ns; k++) {
            peak = fmax(peak, fabs(yd[k * s->p + i]));
            e = fmax(e, fabs(y[k * s->p + i] - yd[k * s->p + i]));
        }
        assert_true(e <= PATHS_TOL * peak);
    }
    tf_foh_free(w);
    tf_foh_free(wd);
    free(yd);
}

/* The paths: a grounded model is diagonalizable and goes modal; a
 * floating one (a double eigenvalue at 0, one eigenvector) stays dense. */
static void test_paths(void **state)
{
    static const char grounded[] = "mass a 7.3\nlink s a ground 5130 41.7\nforce a\n";
    static const char floating[] = "mass a 7.3\nmass b 2.2\nlink s a b 5130 41.7\nforce a\n";
    const char *text[2] = {grounded, floating}, *want[2] = {"modal", "dense"};
    double t[3] = {0.0, 1e-3, 2e-3}, u[3] = {0.0, 1.0, 1.0}, y[3];
    int i;

    (void)state;
    for (i = 0; i < 2; i++) {
        tf_model *m = parse_model(text[i]);
        size_t out = 0;
        tf_ss *ss = NULL;
        tf_lti *s = NULL;
        tf_foh *w = NULL;
        char err[TF_ERRLEN] = "";

        assert_int_equal(tf_ss_build(m, &out, 1, &ss, err), TF_OK);
        assert_int_equal(tf_lti_from_ss(ss, TF_DISP, &s, err), TF_OK);
        assert_int_equal(tf_foh_alloc(s, &w, err), TF_OK);
        assert_int_equal(tf_foh_run(w, t, u, 3, y, err), TF_OK);
        assert_string_equal(tf_foh_method_name(w), want[i]);
        tf_foh_free(w);
        tf_lti_free(s);
        tf_ss_free(ss);
        tf_model_free(m);
    }
}

/* A ramp force F = r t on the one mass: x = r/k (t - c/k) + a decaying
 * oscillation with x(0) = x'(0) = 0.  A ramp is linear between any
 * samples, so the first-order hold is exact at uneven times too. */
static void test_ramp(void **state)
{
    const double r = 2.9, wn = sqrt(K1 / M1), zeta = C1 / (2.0 * sqrt(K1 * M1));
    const double wd = wn * sqrt(1.0 - zeta * zeta), sig = zeta * wn;
    const double a0 = r * C1 / (K1 * K1), b0 = (-r / K1 + sig * a0) / wd;
    size_t ns = 3000, k, n_expm;
    double *t = uneven_times(ns), *u = malloc(ns * sizeof *u), *y = malloc(ns * sizeof *y),
           *ya = malloc(ns * sizeof *ya), peak = 0.0, peak_a = 0.0, e = 0.0, ea = 0.0;
    tf_lti *sd = one_mass(TF_DISP), *sa = one_mass(TF_ACC);

    (void)state;
    for (k = 0; k < ns; k++)
        u[k] = r * t[k];
    simulate(sd, t, u, ns, y, &n_expm);
    /* Every uneven step is its own exponential. */
    assert_true(n_expm > ns / 2);
    simulate(sa, t, u, ns, ya, NULL);
    for (k = 0; k < ns; k++) {
        double tk = t[k], ex = exp(-sig * tk), c = cos(wd * tk), s = sin(wd * tk);
        double x = r / K1 * (tk - C1 / K1) + ex * (a0 * c + b0 * s);
        /* x'' = (F - c x' - k x)/m from the closed form's derivative. */
        double v = r / K1 + ex * ((-sig * a0 + wd * b0) * c + (-sig * b0 - wd * a0) * s);
        double acc = (r * tk - C1 * v - K1 * x) / M1;

        peak = fmax(peak, fabs(x));
        peak_a = fmax(peak_a, fabs(acc));
        e = fmax(e, fabs(y[k] - x));
        ea = fmax(ea, fabs(ya[k] - acc));
    }
    assert_true(e <= EXACT_TOL * peak);
    assert_true(ea <= EXACT_TOL * peak_a);
    free(t);
    free(u);
    free(y);
    free(ya);
    tf_lti_free(sd);
    tf_lti_free(sa);
}

/* A unit step (u = 1 from t = 0) at uniform steps: one exponential, and
 * x = (1 - e^(-sig t)(cos wd t + sig/wd sin wd t)) / k. */
static void test_step(void **state)
{
    const double wn = sqrt(K1 / M1), zeta = C1 / (2.0 * sqrt(K1 * M1));
    const double wd = wn * sqrt(1.0 - zeta * zeta), sig = zeta * wn;
    size_t ns = 2001, k, n_expm;
    double *t = malloc(ns * sizeof *t), *u = malloc(ns * sizeof *u), *y = malloc(ns * sizeof *y),
           *ya = malloc(ns * sizeof *ya), e = 0.0;
    tf_lti *sd = one_mass(TF_DISP), *sa = one_mass(TF_ACC);

    (void)state;
    for (k = 0; k < ns; k++) {
        t[k] = 1e-3 * (double)k; /* not multiples in binary: the step tolerance */
        u[k] = 1.0;
    }
    simulate(sd, t, u, ns, y, &n_expm);
    assert_int_equal(n_expm, 1);
    simulate(sa, t, u, ns, ya, NULL);
    /* The force accelerates the mass at once: 1/m at t = 0. */
    assert_rel(ya[0], 1.0 / M1, 1e-15);
    for (k = 0; k < ns; k++) {
        double x = (1.0 - exp(-sig * t[k]) * (cos(wd * t[k]) + sig / wd * sin(wd * t[k]))) / K1;

        e = fmax(e, fabs(y[k] - x));
    }
    assert_true(e <= EXACT_TOL * (1.0 / K1));
    free(t);
    free(u);
    free(y);
    free(ya);
    tf_lti_free(sd);
    tf_lti_free(sa);
}

/* A 2 kg mass on a support of 3e-18 N/m and 1e-9 N s/m: its modes, at
 * 1.2e-9 rad/s, do not move within a 0.01 s step, so the first-order hold
 * must take the dense path (foh.h, TF_FOH_SLOW_MODE); the modal one was
 * 3e-7 of the peak off.  The oracle is the ODE's Taylor series, x = sum
 * a_n t^n with a_2 = 1/2m and (n+2)(n+1) a_(n+2) = -(c/m)(n+1) a_(n+1) -
 * (k/m) a_n, whose terms fall by 5e-10 each: exact in double. */
static void test_slow_modes(void **state)
{
    static const char text[] = "units si\nmass m 2\nlink L m ground 3e-18 1e-9\nforce m\n";
    const double mm = 2.0, kk = 3e-18, cc = 1e-9;
    tf_model *m = parse_model(text);
    size_t out = 0, ns = 101, k;
    tf_ss *ss = NULL;
    tf_lti *s = NULL;
    tf_foh *w = NULL;
    char err[TF_ERRLEN] = "";
    double t[101], u[101], y[101], e = 0.0;

    (void)state;
    assert_int_equal(tf_ss_build(m, &out, 1, &ss, err), TF_OK);
    assert_int_equal(tf_lti_from_ss(ss, TF_DISP, &s, err), TF_OK);
    for (k = 0; k < ns; k++) {
        t[k] = 0.01 * (double)k;
        u[k] = 1.0;
    }
    assert_int_equal(tf_foh_alloc(s, &w, err), TF_OK);
    assert_int_equal(tf_foh_run(w, t, u, ns, y, err), TF_OK);
    assert_string_equal(tf_foh_method_name(w), "dense");
    for (k = 0; k < ns; k++) {
        double an[24] = {0.0, 0.0, 0.5 / mm}, x = 0.0, tn = 1.0;
        int n;

        for (n = 1; n + 2 < 24; n++)
            an[n + 2] =
                (-(cc / mm) * (n + 1) * an[n + 1] - (kk / mm) * an[n]) / ((n + 2) * (n + 1));
        for (n = 0; n < 24; n++, tn *= t[k])
            x += an[n] * tn;
        e = fmax(e, fabs(y[k] - x));
    }
    /* The peak is x(1 s) = 0.25 m; the dense recursion's rounding over
     * 100 steps leaves 7e-14 of it. */
    assert_true(e <= 1e-12 * 0.25);
    tf_foh_free(w);
    tf_lti_free(s);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* A scalar system x' = a x + b u, y = x, at uneven times with a
 * piecewise-linear input, against the exact solution assembled step by
 * step with expm1: x+ = e^(ah) x + b [u (e^(ah) - 1)/a + s (e^(ah) - 1 - ah)/a^2]. */
static void test_scalar_exact(void **state)
{
    const double a = -37.3, b = 2.71;
    size_t ns = 4000, k, i;
    double *t = uneven_times(ns), *u = malloc(ns * sizeof *u), *y = malloc(ns * sizeof *y), x = 0.0,
           e = 0.0, peak = 0.0;
    tf_lti *s = NULL;
    char err[TF_ERRLEN] = "";

    (void)state;
    assert_int_equal(tf_lti_alloc(1, 1, &s, err), TF_OK);
    s->a[0] = a;
    s->b[0] = b;
    s->c[0] = 1.0;
    for (k = 0; k < ns; k++)
        u[k] = sin(9.1 * t[k]) + 0.37 * cos(61.0 * t[k]) + ((k / 97) % 2 ? 0.8 : -0.3);
    simulate(s, t, u, ns, y, NULL);
    for (i = 1; i < ns; i++) {
        double h = t[i] - t[i - 1], sl = (u[i] - u[i - 1]) / h, em = expm1(a * h);

        x = (1.0 + em) * x + b * (u[i - 1] * em / a + sl * (em - a * h) / (a * a));
        peak = fmax(peak, fabs(x));
        e = fmax(e, fabs(y[i] - x));
    }
    assert_true(y[0] == 0.0);
    assert_true(e <= EXACT_TOL * peak);
    free(t);
    free(u);
    free(y);
    tf_lti_free(s);
}

/* RK4 on x' = A x + b u(t) with u linear between samples, sub substeps a
 * sample step: an independent integration of the same input. */
static void rk4_sub(const tf_lti *s, const double *t, const double *u, size_t ns, double *y,
                    int sub);

static void rk4(const tf_lti *s, const double *t, const double *u, size_t ns, double *y)
{
    rk4_sub(s, t, u, ns, y, 64);
}

static void rk4_sub(const tf_lti *s, const double *t, const double *u, size_t ns, double *y,
                    int sub)
{
    size_t n = s->n, p = s->p, k, j, i, q;
    double *x = calloc(n, sizeof *x), *k1 = malloc(n * sizeof *k1), *k2 = malloc(n * sizeof *k2),
           *k3 = malloc(n * sizeof *k3), *k4 = malloc(n * sizeof *k4),
           *tmp = malloc(n * sizeof *tmp);

#define DERIV(out, xv, uv)                                                                         \
    for (i = 0; i < n; i++) {                                                                      \
        double sum_ = s->b[i] * (uv);                                                              \
        for (j = 0; j < n; j++)                                                                    \
            sum_ += s->a[i + j * n] * (xv)[j];                                                     \
        (out)[i] = sum_;                                                                           \
    }
    for (k = 0; k < ns; k++) {
        if (k > 0) {
            double h = (t[k] - t[k - 1]) / sub, sl = (u[k] - u[k - 1]) / (t[k] - t[k - 1]);

            for (q = 0; q < (size_t)sub; q++) {
                double u0 = u[k - 1] + sl * h * (double)q, um = u0 + 0.5 * sl * h, u1 = u0 + sl * h;

                DERIV(k1, x, u0);
                for (i = 0; i < n; i++)
                    tmp[i] = x[i] + 0.5 * h * k1[i];
                DERIV(k2, tmp, um);
                for (i = 0; i < n; i++)
                    tmp[i] = x[i] + 0.5 * h * k2[i];
                DERIV(k3, tmp, um);
                for (i = 0; i < n; i++)
                    tmp[i] = x[i] + h * k3[i];
                DERIV(k4, tmp, u1);
                for (i = 0; i < n; i++)
                    x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        for (i = 0; i < p; i++) {
            double sum = s->d[i] * u[k];

            for (j = 0; j < n; j++)
                sum += s->c[i + j * p] * x[j];
            y[k * p + i] = sum;
        }
    }
#undef DERIV
    free(x);
    free(k1);
    free(k2);
    free(k3);
    free(k4);
    free(tmp);
}

/* Two masses, accelerations of both (the seat's with its 1/m), a random
 * piecewise-linear force at uneven times, run in uneven blocks: against
 * RK4, and the blocks bit for bit against one call. */
static void test_two_mass_rk4(void **state)
{
    static const char text[] = "mass seat 13.7\nmass body 51.3\n"
                               "link cushion seat ground 41300 612\n"
                               "link L seat body 88700 1390\nforce seat\n";
    tf_model *m = parse_model(text);
    size_t outs[2] = {0, 1}, ns = 1500, k, i, done;
    tf_ss *ss = NULL;
    tf_lti *s = NULL;
    tf_foh *w = NULL;
    double *t = uneven_times(ns), *u = malloc(ns * sizeof *u), *y = malloc(2 * ns * sizeof *y),
           *yb = malloc(2 * ns * sizeof *yb), *yr = malloc(2 * ns * sizeof *yr);
    char err[TF_ERRLEN] = "";
    unsigned long long rnd = 88172645463325252ull;

    (void)state;
    assert_int_equal(tf_ss_build(m, outs, 2, &ss, err), TF_OK);
    assert_int_equal(tf_lti_from_ss(ss, TF_ACC, &s, err), TF_OK);
    for (k = 0; k < ns; k++) {
        rnd ^= rnd << 13;
        rnd ^= rnd >> 7;
        rnd ^= rnd << 17;
        u[k] = 100.0 * ((double)(rnd >> 11) / 9007199254740992.0 - 0.5);
    }
    simulate(s, t, u, ns, y, NULL);
    rk4(s, t, u, ns, yr);
    for (i = 0; i < 2; i++) {
        double peak = 0.0, e = 0.0;

        for (k = 0; k < ns; k++) {
            peak = fmax(peak, fabs(yr[2 * k + i]));
            e = fmax(e, fabs(y[2 * k + i] - yr[2 * k + i]));
        }
        assert_true(e <= TWO_METHOD_TOL * peak);
    }
    assert_int_equal(tf_foh_alloc(s, &w, err), TF_OK);
    for (done = 0, k = 1; done < ns; k = k * 3 + 1) {
        size_t nb = k < ns - done ? k : ns - done;

        assert_int_equal(tf_foh_run(w, t + done, u + done, nb, yb + 2 * done, err), TF_OK);
        done += nb;
    }
    assert_memory_equal(y, yb, 2 * ns * sizeof *y);
    /* Times must keep increasing across blocks. */
    assert_int_equal(tf_foh_run(w, t, u, 1, yb, err), TF_EINPUT);
    assert_non_null(strstr(err, "is not after the previous"));
    tf_foh_reset(w);
    assert_int_equal(tf_foh_run(w, t, u, 1, yb, err), TF_OK);
    tf_foh_free(w);
    free(t);
    free(u);
    free(y);
    free(yb);
    free(yr);
    tf_lti_free(s);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* Two alternating steps cost two exponentials; a uniform grid read from
 * decimal text costs one and stays exact (the ramp's closed form). */
static void test_cache(void **state)
{
    size_t ns = 600, k, n_expm;
    double *t = malloc(ns * sizeof *t), *u = malloc(ns * sizeof *u), *y = malloc(ns * sizeof *y);
    tf_lti *sd = one_mass(TF_DISP);

    (void)state;
    t[0] = 0.0;
    for (k = 1; k < ns; k++)
        t[k] = t[k - 1] + (k % 2 ? 1e-3 : 2.5e-3);
    for (k = 0; k < ns; k++)
        u[k] = 1.0;
    simulate(sd, t, u, ns, y, &n_expm);
    assert_int_equal(n_expm, 2);
    for (k = 0; k < ns; k++) {
        char buf[32];

        snprintf(buf, sizeof buf, "%.3f", 1000.0 + 0.001 * (double)k);
        t[k] = strtod(buf, NULL);
    }
    simulate(sd, t, u, ns, y, &n_expm);
    assert_int_equal(n_expm, 1);
    {
        const double wn = sqrt(K1 / M1), zeta = C1 / (2.0 * sqrt(K1 * M1));
        const double wd = wn * sqrt(1.0 - zeta * zeta), sig = zeta * wn;
        double e = 0.0;

        /* A step at t = 1000 s; the time stamps carry 1e-13 s of rounding,
         * which the correction follows (without it the error is 1e-10). */
        for (k = 0; k < ns; k++) {
            double tk = t[k] - 1000.0;
            double x = (1.0 - exp(-sig * tk) * (cos(wd * tk) + sig / wd * sin(wd * tk))) / K1;

            e = fmax(e, fabs(y[k] - x));
        }
        assert_true(e <= EXACT_TOL * (1.0 / K1));
    }
    free(t);
    free(u);
    free(y);
    tf_lti_free(sd);
}

/* The shipped record data/floor-signal.tsv: (1) its mean square is the
 * sum of its spectrum's lines, sum S(k df) df, as tools/floorsig.c makes
 * it (printed to 10 digits); (2) its Wk-weighted form by the first-order
 * hold and the streaming metrics against RK4 on the same polygon and
 * direct sums over the samples. */
static void test_shipped_signal(void **state)
{
    tf_series *sig = NULL, *spec = NULL;
    tf_psd *psd = NULL;
    tf_lti *id = NULL, *wsys = NULL;
    tf_iso2631 *acc = NULL;
    tf_iso2631_row row;
    char err[TF_ERRLEN] = "";
    double *y, *yr, T, df, want = 0.0, s2 = 0.0, s4 = 0.0, peak = 0.0;
    size_t n, k;

    (void)state;
    assert_int_equal(
        tf_series_read(TFGEN_SRCDIR "/data/floor-signal.tsv", NULL, TF_SERIES_SIGNAL, &sig, err),
        TF_OK);
    assert_int_equal(
        tf_series_read(TFGEN_SRCDIR "/data/floor-test.psd", NULL, TF_SERIES_PSD, &spec, err),
        TF_OK);
    assert_int_equal(tf_psd_alloc(spec->x, spec->y, spec->n, &psd, err), TF_OK);
    n = sig->n;
    assert_int_equal(n, 4001);
    T = sig->x[n - 1] - sig->x[0];
    df = 1.0 / T;
    for (k = 1; df * (double)k < 250.0; k++)
        want += tf_psd_eval(psd, df * (double)k) * df;
    /* One pure-gain output, then its Wk form. */
    assert_int_equal(tf_lti_alloc(0, 1, &id, err), TF_OK);
    id->d[0] = 1.0;
    assert_int_equal(tf_weighting_series(id, TF_WEIGHT_K, NULL, &wsys, err), TF_OK);
    y = malloc(2 * n * sizeof *y);
    yr = malloc(2 * n * sizeof *yr);
    simulate(wsys, sig->x, sig->y, n, y, NULL);
    rk4(wsys, sig->x, sig->y, n, yr);
    assert_int_equal(tf_iso2631_alloc(2, &acc, err), TF_OK);
    assert_int_equal(tf_iso2631_add(acc, sig->x, y, n, err), TF_OK);
    assert_int_equal(tf_iso2631_eval(acc, 0, 1, 8.0, 1.0, &row, err), TF_OK);
    assert_rel(row.rms * row.rms, want, 1e-8);
    for (k = 0; k < n; k++) {
        double a = yr[2 * k + 1];

        peak = fmax(peak, fabs(a));
        if (k > 0) {
            double h = sig->x[k] - sig->x[k - 1], b = yr[2 * k - 1];

            s2 += 0.5 * h * (a * a + b * b);
            s4 += 0.5 * h * (a * a * a * a + b * b * b * b);
        }
    }
    assert_rel(row.rms_w, sqrt(s2 / T), TWO_METHOD_TOL);
    assert_rel(row.vdv, pow(s4, 0.25), TWO_METHOD_TOL);
    assert_rel(row.peak_w, peak, TWO_METHOD_TOL);
    /* A vehicle-floor-like record: Wk takes a fifth or so off. */
    assert_true(row.rms_w < row.rms && row.rms_w > 0.5 * row.rms);
    tf_iso2631_free(acc);
    free(y);
    free(yr);
    tf_lti_free(wsys);
    tf_lti_free(id);
    tf_psd_free(psd);
    tf_series_free(spec);
    tf_series_free(sig);
}

/* The stiff case: the paper's body on a cushion (|A|_1 3e7: a 0.45 kg mass
 * on 1e5 N/m springs) with Wk on three accelerations, 48 states.  The
 * paths agree (simulate) and match RK4 at 256 substeps; before the
 * exponential was balanced the dense path was 8e-10 of the peaks off. */
static void test_stiff(void **state)
{
    static const char extra[] = "\nlink cushion seat ground 3000 60\n";
    char err[TF_ERRLEN] = "", *text = malloc(65536);
    FILE *fp = fopen(TFGEN_SRCDIR "/data/seated12.model", "rb");
    size_t len, outs[3], ns = 400, k, i;
    tf_model *m = NULL;
    tf_ss *ss = NULL;
    tf_lti *acc = NULL, *sys = NULL;
    double *t = malloc(ns * sizeof *t), *u = malloc(ns * sizeof *u), *y, *yr;

    (void)state;
    assert_non_null(fp);
    len = fread(text, 1, 65000, fp);
    fclose(fp);
    memcpy(text + len, extra, sizeof extra);
    assert_int_equal(tf_model_parse(text, strlen(text), "stiff", &m, err), TF_OK);
    assert_int_equal(tf_model_find_mass(m, "seat", &outs[0]), TF_OK);
    assert_int_equal(tf_model_find_mass(m, "head", &outs[1]), TF_OK);
    assert_int_equal(tf_model_find_mass(m, "lumbar", &outs[2]), TF_OK);
    assert_int_equal(tf_ss_build(m, outs, 3, &ss, err), TF_OK);
    assert_int_equal(tf_lti_from_ss(ss, TF_ACC, &acc, err), TF_OK);
    assert_int_equal(tf_weighting_series(acc, TF_WEIGHT_K, NULL, &sys, err), TF_OK);
    assert_true(tf_lti_norm1(sys) > 1e7);
    for (k = 0; k < ns; k++) {
        t[k] = (double)k / 1000.0;
        u[k] = 40.0 * sin(2.0 * M_PI * 4.1 * t[k]) + 25.0 * sin(2.0 * M_PI * 11.3 * t[k] + 0.3) +
               5.0 * sin(2.0 * M_PI * 47.0 * t[k]);
    }
    y = malloc(ns * sys->p * sizeof *y);
    yr = malloc(ns * sys->p * sizeof *yr);
    simulate(sys, t, u, ns, y, NULL);
    rk4_sub(sys, t, u, ns, yr, 256);
    {
        tf_foh *w = NULL;

        /* Diagonalizable, and well conditioned once balanced: modal. */
        assert_int_equal(tf_foh_alloc(sys, &w, err), TF_OK);
        assert_int_equal(tf_foh_run(w, t, u, 3, y, err), TF_OK);
        assert_string_equal(tf_foh_method_name(w), "modal");
        tf_foh_free(w);
        simulate(sys, t, u, ns, y, NULL);
    }
    for (i = 0; i < sys->p; i++) {
        double peak = 0.0, e = 0.0;

        for (k = 0; k < ns; k++) {
            peak = fmax(peak, fabs(yr[k * sys->p + i]));
            e = fmax(e, fabs(y[k * sys->p + i] - yr[k * sys->p + i]));
        }
        assert_true(e <= TWO_METHOD_TOL * peak);
    }
    free(y);
    free(yr);
    free(t);
    free(u);
    free(text);
    tf_lti_free(sys);
    tf_lti_free(acc);
    tf_ss_free(ss);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reader),       cmocka_unit_test(test_reader_blocks),
        cmocka_unit_test(test_ramp),         cmocka_unit_test(test_step),
        cmocka_unit_test(test_scalar_exact), cmocka_unit_test(test_two_mass_rk4),
        cmocka_unit_test(test_cache),        cmocka_unit_test(test_shipped_signal),
        cmocka_unit_test(test_paths),        cmocka_unit_test(test_stiff),
        cmocka_unit_test(test_slow_modes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
