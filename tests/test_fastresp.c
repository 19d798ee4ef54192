/* test_fastresp.c: the factored-form response against closed forms, zgesv and the Hessenberg path.
 */
#include "testutil.h"

#include "tfgen/fastresp.h"
#include "tfgen/freqresp.h"
#include "tfgen/ss.h"
#include "tfgen/zpk.h"

#include <stdlib.h>

static tf_fastresp *fast(const tf_ss *ss, double wmin, double wmax)
{
    tf_fastresp *f = NULL;
    char err[TF_ERRLEN];
    int rc = tf_fastresp_alloc(ss, wmin, wmax, &f, err);

    if (rc != TF_OK)
        print_error("tf_fastresp_alloc: %s\n", err);
    assert_int_equal(rc, TF_OK);
    return f;
}

/* One mass on a spring and damper to ground: H = 1 / (k - m w^2 + j c w),
 * phase -atan2(c w, k - m w^2), continuous in (-180, 0). */
static void test_one_mass_closed_form(void **state)
{
    const double mass = 1.9137, k = 2345.6, c = 3.1415;
    tf_model *m = parse_model("mass m 1.9137\nlink s m ground 2345.6 3.1415\nforce m\n");
    tf_ss *ss = build(m);
    tf_fastresp *f = fast(ss, 0.05, 4000.0);
    double w[61], ph[61];
    double complex h[61];
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    assert_true(tf_fastresp_is_fast(f));
    assert_true(tf_fastresp_has_phase(f));
    assert_true(tf_fastresp_check_count(f) >= TF_FAST_CHECK_POINTS);
    assert_true(tf_fastresp_check_error(f) <= TF_FAST_CHECK_TOL);
    assert_non_null(strstr(tf_fastresp_note(f), "factored"));
    assert_int_equal(tf_freqresp_grid(0.05, 4000.0, 61, w, err), TF_OK);
    w[30] = sqrt(k / mass) * 0.999; /* just below resonance */
    assert_int_equal(tf_fastresp_sweep(f, w, 61, h, ph, err), TF_OK);
    for (i = 0; i < 61; i++) {
        double complex want = 1.0 / (k - mass * w[i] * w[i] + I * c * w[i]);

        assert_crel(h[i], want, 1e-13);
        assert_true(fabs(ph[i] + atan2(c * w[i], k - mass * w[i] * w[i]) * 180.0 / M_PI) < 1e-10);
    }
    tf_fastresp_free(f);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* The paper's model, three outputs: the fast path is taken and agrees with
 * the zgesv oracle to 1e-9 over 0.01 Hz to 1 kHz (the resonances included),
 * and its phase is tf_zpk_phase's continuous branch. */
static void test_paper_vs_zgesv(void **state)
{
    enum { NF = 3001 };
    tf_model *m = NULL;
    tf_ss *ss;
    tf_fastresp *f;
    tf_freqresp *lu = NULL;
    tf_zpk *z = NULL;
    double *w = malloc(NF * sizeof *w), *ph = malloc(3 * NF * sizeof *ph);
    double complex *h = malloc(3 * NF * sizeof *h), ref[3];
    char err[TF_ERRLEN];
    size_t i, k;

    (void)state;
    m = paper_model();
    ss = build(m);
    f = fast(ss, 2 * M_PI * 0.01, 2 * M_PI * 1000.0);
    if (!tf_fastresp_is_fast(f))
        print_error("%s\n", tf_fastresp_note(f));
    assert_true(tf_fastresp_is_fast(f));
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_LU, &lu, err), TF_OK);
    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    assert_int_equal(tf_freqresp_grid(0.01, 1000.0, NF, w, err), TF_OK);
    for (i = 0; i < NF; i++)
        w[i] *= 2 * M_PI;
    assert_int_equal(tf_fastresp_sweep(f, w, NF, h, ph, err), TF_OK);
    for (i = 0; i < NF; i++) {
        assert_int_equal(tf_freqresp_eval(lu, w[i], ref, err), TF_OK);
        for (k = 0; k < 3; k++) {
            assert_crel(h[i * 3 + k], ref[k], 1e-9);
            assert_true(fabs(ph[i * 3 + k] - tf_zpk_phase(z, k, w[i])) < 1e-8);
        }
    }
    tf_zpk_free(z);
    tf_freqresp_free(lu);
    tf_fastresp_free(f);
    tf_ss_free(ss);
    tf_model_free(m);
    free(w);
    free(ph);
    free(h);
}

/* A sweep long enough for two threads gives exactly the single-point values. */
static void test_threaded_sweep(void **state)
{
    const size_t nf = 2 * TF_FAST_THREAD_MIN + 7;
    tf_model *m = NULL;
    tf_ss *ss;
    tf_fastresp *f;
    double *w = malloc(nf * sizeof *w), *ph = malloc(3 * nf * sizeof *ph);
    double complex *h = malloc(3 * nf * sizeof *h), one[3];
    char err[TF_ERRLEN];
    size_t i, k;

    (void)state;
    m = paper_model();
    ss = build(m);
    f = fast(ss, 0.1, 1e3);
    assert_int_equal(tf_freqresp_grid(0.1, 1e3, nf, w, err), TF_OK);
    assert_int_equal(tf_fastresp_sweep(f, w, nf, h, ph, err), TF_OK);
    for (i = 0; i < nf; i += 97) {
        assert_int_equal(tf_fastresp_eval(f, w[i], one, err), TF_OK);
        for (k = 0; k < 3; k++)
            assert_true(one[k] == h[i * 3 + k]);
    }
    /* The error of the lowest failing frequency is reported. */
    w[nf - 3] = -1.0;
    w[nf / 2 + 5] = 0.0;
    assert_int_equal(tf_fastresp_sweep(f, w, nf, h, NULL, err), TF_EINPUT);
    assert_non_null(strstr(err, "frequency 0 rad/s"));
    tf_fastresp_free(f);
    tf_ss_free(ss);
    tf_model_free(m);
    free(w);
    free(ph);
    free(h);
}

/* An undamped two-mass model: near a pole the Hessenberg solve answers (so
 * the values agree with it exactly), and at the pole the error is its. */
static void test_undamped_pole(void **state)
{
    tf_model *m = parse_model("mass a 1.25\nmass b 0.75\nlink s a ground 400 0\n"
                              "link t a b 300 0\nforce a\noutput a b\n");
    tf_ss *ss = build(m);
    tf_fastresp *f = fast(ss, 1.0, 100.0);
    tf_freqresp *hess = NULL;
    tf_zpk *z = NULL;
    double complex h[2], g[2];
    char err[TF_ERRLEN];
    double wp;
    size_t i;
    int rc1, rc2;

    (void)state;
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    for (i = 0; i < z->n; i++) {
        if (cimag(z->pole[i]) <= 0.0)
            continue;
        wp = cimag(z->pole[i]);
        assert_int_equal(tf_fastresp_eval(f, wp * (1.0 + 1e-9), h, err), TF_OK);
        assert_int_equal(tf_freqresp_eval(hess, wp * (1.0 + 1e-9), g, err), TF_OK);
        assert_true(h[0] == g[0] && h[1] == g[1]);
        rc1 = tf_fastresp_eval(f, wp, h, err);
        rc2 = tf_freqresp_eval(hess, wp, g, err);
        assert_int_equal(rc1, rc2);
        if (rc1 == TF_OK)
            assert_true(h[0] == g[0] && h[1] == g[1]);
        else
            assert_int_equal(rc1, TF_ENUMERIC);
    }
    assert_int_equal(tf_fastresp_eval(f, -2.0, h, err), TF_EINPUT);
    tf_zpk_free(z);
    tf_freqresp_free(hess);
    tf_fastresp_free(f);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* An undamped two-mass chain: the poles are exactly +-j sqrt(lambda), with
 * lambda = 160 and 800 from det(K - lambda M) = 0.9375 lambda^2 - 900 lambda
 * + 120000 by hand, and the phase turns as in the limit of light damping:
 * -180 at each resonance, +180 at a's antiresonance w = sqrt(300 / 0.75). */
static void test_undamped_phase(void **state)
{
    tf_model *m = parse_model("mass a 1.25\nmass b 0.75\nlink s a ground 400 0\n"
                              "link t a b 300 0\nforce a\noutput a b\n");
    tf_ss *ss = build(m);
    tf_fastresp *f = fast(ss, 1.0, 100.0);
    tf_zpk *z = NULL;
    static const double w[4] = {5.0, 15.0, 25.0, 40.0};
    static const double want_a[4] = {0.0, -180.0, 0.0, -180.0},
                        want_b[4] = {0.0, -180.0, -180.0, -360.0};
    double complex h[8];
    double phase[8];
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    for (i = 0; i < z->n; i++)
        assert_true(creal(z->pole[i]) == 0.0);
    assert_rel(cabs(z->pole[0]), sqrt(160.0), 1e-14);
    assert_rel(cabs(z->pole[2]), sqrt(800.0), 1e-14);
    assert_true(creal(z->zero[0]) == 0.0);
    assert_rel(cabs(z->zero[0]), 20.0, 1e-14);
    assert_int_equal(tf_fastresp_sweep(f, w, 4, h, phase, err), TF_OK);
    for (i = 0; i < 4; i++) {
        assert_abs(phase[2 * i], want_a[i], 1e-12);
        assert_abs(phase[2 * i + 1], want_b[i], 1e-12);
        assert_abs(tf_zpk_phase(z, 0, w[i]), want_a[i], 1e-12);
        assert_abs(tf_zpk_phase(z, 1, w[i]), want_b[i], 1e-12);
    }
    tf_zpk_free(z);
    tf_fastresp_free(f);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* A non-minimum-phase output (a, off the force's branch in a loop): its
 * zeros include a right-half-plane pair, whose phase starts at 0 for
 * w -> 0 (the factor tends to |z|^2 > 0), not at 360.  The continuous phase
 * is the principal one at the lowest frequency, equals the response's own
 * angle modulo 360 everywhere, and never jumps on a fine grid. */
static void test_rhp_zero_phase(void **state)
{
    tf_model *m = parse_model("mass a 2\nmass b 1\nmass c 1\nmass d 3\n"
                              "link l1 ground a 2000 5\nlink l2 a b 800 2\nlink l3 a c 300 0.5\n"
                              "link l4 b d 900 3\nlink l5 c d 100 0.2\nforce b\noutput a\n");
    tf_ss *ss = build(m);
    tf_fastresp *f = fast(ss, 0.1, 1000.0);
    tf_zpk *z = NULL;
    enum { NF = 4000 };
    double *w = malloc(NF * sizeof *w), *phase = malloc(NF * sizeof *phase);
    double complex *h = malloc(NF * sizeof *h);
    char err[TF_ERRLEN];
    size_t i, rhp = 0;

    (void)state;
    assert_true(w && phase && h);
    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    for (i = 0; i < z->n_zero[0]; i++)
        rhp += creal(z->zero[i]) > 0.0;
    assert_int_equal(rhp, 2);
    for (i = 0; i < NF; i++)
        w[i] = 0.1 * pow(1e4, (double)i / (NF - 1));
    assert_int_equal(tf_fastresp_sweep(f, w, NF, h, phase, err), TF_OK);
    assert_abs(phase[0], carg(h[0]) * (180.0 / M_PI), 1e-9);
    assert_true(fabs(phase[0]) < 1.0);
    for (i = 0; i < NF; i++) {
        double d = phase[i] - carg(h[i]) * (180.0 / M_PI);

        assert_true(fabs(d - 360.0 * round(d / 360.0)) < 1e-9);
        assert_abs(tf_zpk_phase(z, 0, w[i]), phase[i], 1e-9);
        if (i > 0)
            assert_true(fabs(phase[i] - phase[i - 1]) < 10.0);
    }
    free(w);
    free(phase);
    free(h);
    tf_zpk_free(z);
    tf_fastresp_free(f);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* Random branched and floating models: wherever the fast path is taken it
 * matches zgesv to 1e-9 and tf_zpk_phase; otherwise the note says why and
 * the values are the Hessenberg solve's. */
static void test_random_models(void **state)
{
    char text[4096];
    unsigned seed = 12345;
    int trial, nfast = 0;

    (void)state;
    for (trial = 0; trial < 40; trial++) {
        size_t nm = 2 + (size_t)(trial % 9), i, pos = 0, j, k;
        tf_model *m;
        tf_ss *ss;
        tf_fastresp *f;
        tf_freqresp *lu = NULL, *hess = NULL;
        tf_zpk *z = NULL;
        char err[TF_ERRLEN];
        double w[200];

        for (i = 0; i < nm; i++) {
            seed = seed * 1103515245u + 12345u;
            pos += (size_t)snprintf(text + pos, sizeof text - pos, "mass m%zu %.6g\n", i,
                                    0.3 + (double)(seed % 1000) / 97.0);
        }
        for (i = 1; i < nm; i++) {
            size_t parent;

            seed = seed * 1103515245u + 12345u;
            parent = (seed >> 8) % i; /* a random tree */
            pos += (size_t)snprintf(
                text + pos, sizeof text - pos, "link l%zu m%zu m%zu %.6g %.6g\n", i, parent, i,
                50.0 + (double)(seed % 5000), 0.5 + (double)((seed >> 4) % 300) / 7.0);
        }
        if (trial % 3 != 0) /* every third model floats */
            pos += (size_t)snprintf(text + pos, sizeof text - pos, "link g m0 ground 777 1.5\n");
        snprintf(text + pos, sizeof text - pos, "force m0\noutput m0 m%zu\n", nm - 1);
        m = parse_model(text);
        ss = build(m);
        f = fast(ss, 2 * M_PI * 0.05, 2 * M_PI * 200.0);
        assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_LU, &lu, err), TF_OK);
        assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
        assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
        assert_int_equal(tf_freqresp_grid(0.05, 200.0, 200, w, err), TF_OK);
        nfast += tf_fastresp_is_fast(f);
        for (j = 0; j < 200; j++) {
            double complex h[2], ref[2];
            double ph[2];

            w[j] *= 2 * M_PI;
            assert_int_equal(tf_fastresp_sweep(f, &w[j], 1, h, ph, err), TF_OK);
            if (tf_fastresp_is_fast(f))
                assert_int_equal(tf_freqresp_eval(lu, w[j], ref, err), TF_OK);
            else
                assert_int_equal(tf_freqresp_eval(hess, w[j], ref, err), TF_OK);
            for (k = 0; k < 2; k++) {
                if (tf_fastresp_is_fast(f))
                    assert_crel(h[k], ref[k], 1e-9);
                else
                    assert_true(h[k] == ref[k]);
                assert_true(fabs(ph[k] - tf_zpk_phase(z, k, w[j])) < 1e-7);
            }
        }
        tf_zpk_free(z);
        tf_freqresp_free(lu);
        tf_freqresp_free(hess);
        tf_fastresp_free(f);
        tf_ss_free(ss);
        tf_model_free(m);
    }
    /* The point of the module: most models take the fast path. */
    assert_true(nfast >= 30);
}

/*
 * A sweep takes four frequencies at a time where the processor has AVX2,
 * two at a time otherwise, one at its end: every lane must give bit for
 * bit the values and phases of the same frequency alone.  Random trees,
 * damped, undamped and partly undamped (so that real products, the
 * undamped factors' second turn and the near-pole fallback occur in some
 * lanes), at grids of lengths that leave
 * each remainder, with pole frequencies (times 1 + 1e-9) and frequencies
 * outside the fast range (1e-50 rad/s) put in among them.
 */
static void test_lanes_bitwise(void **state)
{
    char text[4096];
    unsigned seed = 4242;
    int trial;

    (void)state;
    for (trial = 0; trial < 24; trial++) {
        size_t nm = 2 + (size_t)(trial % 7), nf = 97 + (size_t)(trial % 4), i, j, pos = 0;
        int undamped = trial % 2;
        tf_model *m;
        tf_ss *ss;
        tf_fastresp *f;
        tf_zpk *z = NULL;
        char err[TF_ERRLEN];
        double w[100], ph[200], one_ph[2];
        double complex h[200], one[2];

        for (i = 0; i < nm; i++) {
            seed = seed * 1103515245u + 12345u;
            pos += (size_t)snprintf(text + pos, sizeof text - pos, "mass m%zu %.6g\n", i,
                                    0.4 + (double)(seed % 1000) / 89.0);
        }
        for (i = 1; i < nm; i++) {
            seed = seed * 1103515245u + 12345u;
            pos +=
                (size_t)snprintf(text + pos, sizeof text - pos, "link l%zu m%zu m%zu %.6g %.6g\n",
                                 i, (size_t)((seed >> 8) % i), i, 60.0 + (double)(seed % 4000),
                                 undamped && (trial % 4 == 3 || i % 2 == 0)
                                     ? 0.0
                                     : 0.3 + (double)((seed >> 4) % 200) / 9.0);
        }
        pos += (size_t)snprintf(text + pos, sizeof text - pos, "link g m0 ground %.6g %s\n", 512.0,
                                undamped ? "0" : "1.25");
        snprintf(text + pos, sizeof text - pos, "force m0\noutput m0 m%zu\n", nm - 1);
        m = parse_model(text);
        ss = build(m);
        f = fast(ss, 2 * M_PI * 0.05, 2 * M_PI * 150.0);
        assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
        assert_int_equal(tf_freqresp_grid(0.05, 150.0, nf, w, err), TF_OK);
        for (j = 0; j < nf; j++)
            w[j] *= 2 * M_PI;
        for (i = 0, j = 5; i < z->n && j < nf; i++)
            if (cimag(z->pole[i]) > 0.0) {
                w[j] = cimag(z->pole[i]) * (1.0 + 1e-9);
                j += 7;
            }
        w[nf - 9] = 1e-50;
        w[2] = 1e-50;
        assert_int_equal(tf_fastresp_sweep(f, w, nf, h, ph, err), TF_OK);
        for (j = 0; j < nf; j++) {
            assert_int_equal(tf_fastresp_sweep(f, &w[j], 1, one, one_ph, err), TF_OK);
            assert_memory_equal(one, h + 2 * j, sizeof one);
            assert_memory_equal(one_ph, ph + 2 * j, sizeof one_ph);
        }
        tf_zpk_free(z);
        tf_fastresp_free(f);
        tf_ss_free(ss);
        tf_model_free(m);
    }
}

/* A model above the size limit stays on the Hessenberg solve and says so. */
static void test_large_model_hessenberg(void **state)
{
    char *text = malloc(20000);
    size_t pos = 0, i, nm = 70;
    tf_model *m;
    tf_ss *ss;
    tf_fastresp *f;
    tf_freqresp *hess = NULL;
    double complex h[1], g[1];
    char err[TF_ERRLEN];

    (void)state;
    for (i = 0; i < nm; i++)
        pos +=
            (size_t)snprintf(text + pos, 20000 - pos, "mass m%zu %g\n", i, 1.0 + 0.01 * (double)i);
    for (i = 1; i < nm; i++)
        pos +=
            (size_t)snprintf(text + pos, 20000 - pos, "link l%zu m%zu m%zu 1000 2\n", i, i - 1, i);
    snprintf(text + pos, 20000 - pos, "link g m0 ground 100 1\nforce m0\noutput m%zu\n", nm - 1);
    m = parse_model(text);
    ss = build(m);
    f = fast(ss, 1.0, 10.0);
    assert_false(tf_fastresp_is_fast(f));
    assert_non_null(strstr(tf_fastresp_note(f), "Hessenberg"));
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    assert_int_equal(tf_fastresp_eval(f, 3.3, h, err), TF_OK);
    assert_int_equal(tf_freqresp_eval(hess, 3.3, g, err), TF_OK);
    assert_true(h[0] == g[0]);
    tf_fastresp_free(f);
    assert_int_equal(tf_fastresp_alloc(ss, 0.0, 1.0, &f, err), TF_EINPUT);
    assert_null(f);
    tf_freqresp_free(hess);
    tf_fastresp_free(NULL);
    tf_ss_free(ss);
    tf_model_free(m);
    free(text);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_mass_closed_form), cmocka_unit_test(test_paper_vs_zgesv),
        cmocka_unit_test(test_threaded_sweep),       cmocka_unit_test(test_undamped_pole),
        cmocka_unit_test(test_random_models),        cmocka_unit_test(test_large_model_hessenberg),
        cmocka_unit_test(test_undamped_phase),       cmocka_unit_test(test_rhp_zero_phase),
        cmocka_unit_test(test_lanes_bitwise),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
