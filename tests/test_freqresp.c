/* test_freqresp.c: state-space assembly and frequency responses against closed forms and zgesv. */
#include "testutil.h"

#include "tfgen/freqresp.h"
#include "tfgen/ss.h"
#include "tfgen/zpk.h"

#include <stdlib.h>
#include <string.h>

/* One mass on a spring and damper to ground: H = 1 / (k - m w^2 + j c w). */
static void test_one_mass_closed_form(void **state)
{
    const double mass = 2.3456, k = 1234.5, c = 5.678;
    tf_model *m = parse_model("mass m 2.3456\nlink s m ground 1234.5 5.678\nforce m\n");
    tf_ss *ss = build(m);
    tf_freqresp *hess = NULL, *lu = NULL;
    double f[57];
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_LU, &lu, err), TF_OK);
    assert_int_equal(tf_freqresp_grid(0.0137, 731.0, 57, f, err), TF_OK);
    for (i = 0; i < 57; i++) {
        double w = 2 * M_PI * f[i];
        double complex want = 1.0 / (k - mass * w * w + I * c * w), h1, h2;

        assert_int_equal(tf_freqresp_eval(hess, w, &h1, err), TF_OK);
        assert_int_equal(tf_freqresp_eval(lu, w, &h2, err), TF_OK);
        assert_crel(h1, want, 1e-13);
        assert_crel(h2, want, 1e-13);
        assert_crel(tf_freqresp_quantity(h1, w, TF_VEL), I * w * want, 1e-13);
        assert_crel(tf_freqresp_quantity(h1, w, TF_ACC), -w * w * want, 1e-13);
    }
    tf_freqresp_free(hess);
    tf_freqresp_free(lu);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* ground -k1,c1- m1 -k2,c2- m2, force at m1, outputs m1 and m2: the 2 x 2
 * dynamic stiffness Z inverted by hand. */
static void test_two_mass_closed_form(void **state)
{
    const double m1 = 3.217, m2 = 0.8123, k1 = 4567.0, c1 = 12.34, k2 = 987.6, c2 = 3.21;
    tf_model *m = parse_model("units si\nmass a 3.217\nmass b 0.8123\n"
                              "link g a ground 4567 12.34\nlink ab a b 987.6 3.21\n"
                              "force a\noutput a b\n");
    tf_ss *ss = build(m);
    tf_freqresp *hess = NULL;
    char err[TF_ERRLEN];
    double w;

    (void)state;
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    for (w = 0.731; w < 3000.0; w *= 1.37) {
        double complex z2 = k2 + I * c2 * w;
        double complex z11 = k1 + k2 - m1 * w * w + I * (c1 + c2) * w;
        double complex z22 = k2 - m2 * w * w + I * c2 * w;
        double complex det = z11 * z22 - z2 * z2, h[2];

        assert_int_equal(tf_freqresp_eval(hess, w, h, err), TF_OK);
        assert_crel(h[0], z22 / det, 1e-12);
        assert_crel(h[1], z2 / det, 1e-12);
    }
    tf_freqresp_free(hess);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* The paper model: M, B, K symmetric; trace A = -17250 to 4 printed digits;
 * the velocity/displacement state order of section 4.4. */
static void test_paper_state_space(void **state)
{
    tf_model *m = paper_model();
    tf_ss *ss = build(m);
    size_t i, j, nd = ss->n_dof, n = ss->n;
    double tr = 0.0;

    (void)state;
    assert_int_equal(nd, 12);
    assert_int_equal(n, 24);
    for (i = 0; i < nd; i++)
        for (j = 0; j < nd; j++) {
            assert_true(ss->bmat[i + j * nd] == ss->bmat[j + i * nd]);
            assert_true(ss->kmat[i + j * nd] == ss->kmat[j + i * nd]);
        }
    for (i = 0; i < n; i++)
        tr += ss->a[i + i * n];
    /* 17250 printed with 4 significant digits: within half a unit of 10. */
    assert_true(fabs(-tr - 17250.0) <= 5.0);
    /* x1 = z1', x2 = z1: row 2 of A is (1, 0, ...), b = e1 / m_seat. */
    assert_true(ss->a[1 + 0 * n] == 1.0);
    assert_rel(ss->b[0], 1.0 / 15.0, 1e-15);
    /* Link L: k = 2550 kgf/m = 25015.5 N/m couples seat and pelvis. */
    assert_rel(ss->kmat[0 + 1 * nd], -2550.0 * 9.81, 1e-15);
    assert_int_equal(ss->n_floating, 1);
    assert_int_equal(ss->n_zero_poles, 2);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* Hessenberg against the zgesv oracle, 1e-10 relative, default grid. */
static void test_paper_hessenberg_vs_lu(void **state)
{
    tf_model *m = paper_model();
    tf_ss *ss = build(m);
    tf_freqresp *hess = NULL, *lu = NULL;
    double f[500];
    char err[TF_ERRLEN];
    size_t i, k;

    (void)state;
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_LU, &lu, err), TF_OK);
    assert_int_equal(tf_freqresp_grid(0.1, 100.0, 500, f, err), TF_OK);
    for (i = 0; i < 500; i++) {
        double complex h1[3], h2[3];
        double w = 2 * M_PI * f[i];

        assert_int_equal(tf_freqresp_eval(hess, w, h1, err), TF_OK);
        assert_int_equal(tf_freqresp_eval(lu, w, h2, err), TF_OK);
        for (k = 0; k < 3; k++)
            assert_crel(h1[k], h2[k], 1e-10);
    }
    tf_freqresp_free(hess);
    tf_freqresp_free(lu);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* The unwrapped phase has no jump above 90 degrees between neighbours on
 * the default grid and starts at the floating body's -180 degrees. */
static void test_paper_phase_continuity(void **state)
{
    tf_model *m = paper_model();
    tf_ss *ss = build(m);
    tf_freqresp *hess = NULL;
    tf_zpk *z = NULL;
    double f[500], ph[500], ref[500];
    char err[TF_ERRLEN];
    size_t i, k;

    (void)state;
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    assert_int_equal(tf_freqresp_grid(0.1, 100.0, 500, f, err), TF_OK);
    for (k = 0; k < 3; k++) {
        for (i = 0; i < 500; i++) {
            double complex h[3];
            double w = 2 * M_PI * f[i];

            assert_int_equal(tf_freqresp_eval(hess, w, h, err), TF_OK);
            ph[i] = carg(h[k]) * 180.0 / M_PI;
            ref[i] = tf_zpk_phase(z, k, w);
        }
        tf_freqresp_unwrap(ph, ref, 500);
        assert_true(fabs(ph[0] + 180.0) < 1.0);
        for (i = 1; i < 500; i++)
            assert_true(fabs(ph[i] - ph[i - 1]) < 90.0);
        /* The reference and the unwrapped phase agree, not just modulo 360. */
        for (i = 0; i < 500; i++)
            assert_true(fabs(ph[i] - ref[i]) < 1e-6);
    }
    tf_zpk_free(z);
    tf_freqresp_free(hess);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* A 20-mass chain driven at one end: the far end's response falls to
 * -800 dB at 110 Hz.  The oracle is the chain's dynamic-stiffness
 * recursion, a product of ratios that keeps full relative accuracy however
 * small the response; the Hessenberg path must match it to 1e-10 relative
 * thanks to its iterative refinement (without it, about 1e-3). */
static void test_chain_deep_attenuation(void **state)
{
    enum { N = 20 };
    double mass[N], k[N], c[N]; /* link i joins mass i to i+1; k[N-1], c[N-1]: mass 0 to ground */
    char text[4096];
    size_t len = 0, i;
    tf_model *m;
    tf_ss *ss;
    tf_freqresp *hess = NULL;
    char err[TF_ERRLEN];
    double w;

    (void)state;
    for (i = 0; i < N; i++) {
        mass[i] = 0.7 + 0.37 * (double)((i * 7) % 11);
        k[i] = 1500.0 + 230.0 * (double)((i * 5) % 9);
        c[i] = 0.8 + 0.11 * (double)((i * 3) % 7);
    }
    /* Declared in a scrambled order, so that A is far from banded and its
     * Hessenberg reduction mixes all states. */
    for (i = 0; i < N; i++)
        len += (size_t)snprintf(text + len, sizeof text - len, "mass m%zu %.17g\n", i * 7 % N,
                                mass[i * 7 % N]);
    for (i = 0; i + 1 < N; i++)
        len += (size_t)snprintf(text + len, sizeof text - len, "link l%zu m%zu m%zu %.17g %.17g\n",
                                i, i, i + 1, k[i], c[i]);
    snprintf(text + len, sizeof text - len,
             "link g m0 ground %.17g %.17g\nforce m0\noutput m0 m%d\n", k[N - 1], c[N - 1], N - 1);
    m = parse_model(text);
    ss = build(m);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    for (w = 3.1; w < 700.0; w *= 1.9) {
        double complex s[N], z = 0.0, h[2];

        /* s[i]: dynamic stiffness of masses i..N-1 seen at mass i. */
        s[N - 1] = -w * w * mass[N - 1];
        for (i = N - 1; i-- > 0;) {
            double complex l = k[i] + I * w * c[i];

            s[i] = -w * w * mass[i] + l * s[i + 1] / (l + s[i + 1]);
        }
        z = 1.0 / (k[N - 1] + I * w * c[N - 1] + s[0]);
        assert_int_equal(tf_freqresp_eval(hess, w, h, err), TF_OK);
        assert_crel(h[0], z, 1e-12);
        for (i = 0; i + 1 < N; i++) {
            double complex l = k[i] + I * w * c[i];

            z *= l / (l + s[i + 1]);
        }
        /* Below 200 rad/s the far end is above -500 dB; beyond, at -800 dB
         * (1e-41 m/N), refinement still recovers eight digits. */
        assert_crel(h[1], z, w < 200.0 ? 1e-10 : 1e-8);
    }
    tf_freqresp_free(hess);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* Without a reference, unwrapping joins neighbours on the nearest branch. */
static void test_unwrap_plain(void **state)
{
    double ph[6] = {170.0, -175.0, -160.0, 179.0, 10.0, -165.0};
    const double want[6] = {170.0, 185.0, 200.0, 179.0, 10.0, -165.0};
    size_t i;

    (void)state;
    tf_freqresp_unwrap(ph, NULL, 6);
    for (i = 0; i < 6; i++)
        assert_rel(ph[i], want[i], 1e-15);
}

static void test_grid(void **state)
{
    double f[301];
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    assert_int_equal(tf_freqresp_grid(0.1, 100.0, 301, f, err), TF_OK);
    assert_true(f[0] == 0.1 && f[300] == 100.0);
    assert_rel(f[100], 1.0, 1e-14);
    for (i = 1; i < 301; i++)
        assert_rel(f[i] / f[i - 1], pow(10.0, 0.01), 1e-13);
    assert_int_equal(tf_freqresp_grid(5.0, 5.0, 1, f, err), TF_OK);
    assert_true(f[0] == 5.0);
    assert_int_equal(tf_freqresp_grid(0.0, 100.0, 10, f, err), TF_EINPUT);
    assert_non_null(strstr(err, "> 0"));
    assert_int_equal(tf_freqresp_grid(-1.0, 100.0, 10, f, err), TF_EINPUT);
    assert_int_equal(tf_freqresp_grid(10.0, 1.0, 10, f, err), TF_EINPUT);
    assert_string_equal(err, "fmax 1 Hz is below fmin 10 Hz");
    assert_int_equal(tf_freqresp_grid(1.0, 10.0, 0, f, err), TF_EINPUT);
    assert_string_equal(err, "the number of frequencies must be 1 to 100000000, got 0");
    assert_int_equal(tf_freqresp_grid(1.0, INFINITY, 10, f, err), TF_EINPUT);
}

/* An undamped mass evaluated at its natural frequency is reported, not printed. */
static void test_frequency_at_pole(void **state)
{
    tf_model *m = parse_model("mass m 2\nlink s m ground 800 0\nforce m\n");
    tf_ss *ss = build(m);
    tf_freqresp *hess = NULL, *lu = NULL;
    double complex h;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_LU, &lu, err), TF_OK);
    assert_int_equal(tf_freqresp_eval(hess, 20.0, &h, err), TF_ENUMERIC);
    assert_non_null(strstr(err, "at a pole"));
    assert_int_equal(tf_freqresp_eval(lu, 20.0, &h, err), TF_ENUMERIC);
    assert_int_equal(tf_freqresp_eval(hess, 19.0, &h, err), TF_OK);
    assert_crel(h, 1.0 / (800.0 - 2.0 * 361.0), 1e-13);
    assert_int_equal(tf_freqresp_eval(hess, 0.0, &h, err), TF_EINPUT);
    assert_int_equal(tf_freqresp_eval(hess, -3.0, &h, err), TF_EINPUT);
    tf_freqresp_free(hess);
    tf_freqresp_free(lu);
    tf_ss_free(ss);
    tf_model_free(m);
}

/*
 * A damper of 3.7e15 N s/m from mass a to ground beside 1 N/m springs: -c/m
 * on A's diagonal makes |A| 3e15 while the slow states' pivots are about
 * 1, so the Hessenberg pivot test flags every frequency below a few Hz
 * although the response is well conditioned; the graded fallback gives
 * it to working precision.  Closed form from the 2 x 2 dynamic stiffness
 * D = K - w^2 M + j w B (force on b): H_a = -D_ab / det, H_b = D_aa / det,
 * where det = D_aa D_bb - D_ab^2 has no cancellation (D_aa ~ 2e16 j w).
 */
static void test_graded_damper(void **state)
{
    const double ma = 1.3, mb = 0.7, k1 = 1.7, c1 = 3.7e15, k2 = 2.3, c2 = 0.11;
    const double fhz[] = {1e-9, 3.3e-4, 0.1, 0.34, 2.9, 41.0};
    tf_model *m = parse_model("mass a 1.3\nmass b 0.7\nlink l1 a ground 1.7 3.7e15\n"
                              "link l2 a b 2.3 0.11\nforce b\noutput a b\n");
    tf_ss *ss = build(m);
    tf_freqresp *hess = NULL;
    double complex h[2];
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    for (i = 0; i < sizeof fhz / sizeof fhz[0]; i++) {
        double w = 2.0 * M_PI * fhz[i];
        double complex daa = k1 + k2 - w * w * ma + I * w * (c1 + c2);
        double complex dab = -(k2 + I * w * c2), dbb = k2 - w * w * mb + I * w * c2;
        double complex det = daa * dbb - dab * dab;

        if (tf_freqresp_eval(hess, w, h, err) != TF_OK)
            print_error("at %g Hz: %s\n", fhz[i], err);
        assert_int_equal(tf_freqresp_eval(hess, w, h, err), TF_OK);
        assert_crel(h[0], -dab / det, 1e-13);
        assert_crel(h[1], daa / det, 1e-13);
    }
    tf_freqresp_free(hess);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* The closed form of a free pair m1 -k,c- m2 with the force on m1:
 * H1 = (m2 s^2 + z) / (s^2 q), H2 = z / (s^2 q), z = c s + k,
 * q = m1 m2 s^2 + (m1 + m2) z, and their derivatives G = -dH/ds.  At
 * either end of the band each sum is dominated by one term, so the formula
 * itself is accurate to a few ulps there. */
static void free_pair(double m1, double m2, double k, double c, double complex s, double complex *h,
                      double complex *g)
{
    double complex z = c * s + k, q = m1 * m2 * s * s + (m1 + m2) * z;
    double complex d = s * s * q, dd = 2.0 * s * q + s * s * (2.0 * m1 * m2 * s + (m1 + m2) * c);
    double complex n1 = m2 * s * s + z, dn1 = 2.0 * m2 * s + c;

    h[0] = n1 / d;
    h[1] = z / d;
    g[0] = -(dn1 * d - n1 * dd) / (d * d);
    g[1] = -(c * d - z * dd) / (d * d);
}

/* A floating model from 1e-9 Hz to 1e15 Hz: the double pole at 0 deflated
 * exactly (the plain solve was 98 dB off at 1e-9 Hz on the paper's model),
 * the Markov series far above the resonance, and the derivative
 * c (jwI - A)^-2 b by tf_freqresp_eval_deriv through the same paths. */
static void test_free_pair_extremes(void **state)
{
    const double m1 = 3.217, m2 = 0.8123, k = 987.6, c = 3.21;
    tf_model *m = parse_model("units si\nmass a 3.217\nmass b 0.8123\n"
                              "link ab a b 987.6 3.21\nforce a\noutput a b\n");
    tf_ss *ss = build(m);
    tf_freqresp *hess = NULL;
    char err[TF_ERRLEN];
    double complex big[2];
    double f;

    (void)state;
    assert_int_equal(ss->n_zero_poles, 2);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    for (f = 1.234e-9; f < 1e15; f *= 7.89) {
        double w = 2.0 * M_PI * f;
        double complex h[2], g[2], hw[2], gw[2], hd[2];

        free_pair(m1, m2, k, c, I * w, hw, gw);
        assert_int_equal(tf_freqresp_eval(hess, w, h, err), TF_OK);
        assert_int_equal(tf_freqresp_eval_deriv(hess, w, hd, g, err), TF_OK);
        assert_crel(h[0], hw[0], 1e-12);
        assert_crel(h[1], hw[1], 1e-12);
        assert_crel(hd[0], hw[0], 1e-12);
        assert_crel(hd[1], hw[1], 1e-12);
        assert_crel(g[0], gw[0], 1e-11);
        assert_crel(g[1], gw[1], 1e-11);
    }
    /* A response below the range of a double is refused, not returned as 0. */
    assert_int_equal(tf_freqresp_eval(hess, 1e200, big, err), TF_ENUMERIC);
    assert_non_null(strstr(err, "below the range of double precision"));
    tf_freqresp_free(hess);
    tf_ss_free(ss);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_mass_closed_form),
        cmocka_unit_test(test_two_mass_closed_form),
        cmocka_unit_test(test_free_pair_extremes),
        cmocka_unit_test(test_paper_state_space),
        cmocka_unit_test(test_paper_hessenberg_vs_lu),
        cmocka_unit_test(test_paper_phase_continuity),
        cmocka_unit_test(test_chain_deep_attenuation),
        cmocka_unit_test(test_unwrap_plain),
        cmocka_unit_test(test_grid),
        cmocka_unit_test(test_frequency_at_pole),
        cmocka_unit_test(test_graded_damper),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
