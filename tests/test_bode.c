/* test_bode.c: the Bode engine against closed forms, on both paths, threaded and not. */
#include "testutil.h"

#include "tfgen/bode.h"
#include "tfgen/ss.h"

#include <stdlib.h>

/* The log grid w[0..n) from w0 to w1 (rad/s). */
static double *grid(double w0, double w1, size_t n)
{
    double *w = malloc(n * sizeof *w);
    size_t i;

    assert_non_null(w);
    for (i = 0; i < n; i++)
        w[i] = w0 * pow(w1 / w0, (double)i / (double)(n - 1));
    return w;
}

/*
 * One mass on a spring and damper to ground, H = 1 / (k - m w^2 + j c w):
 * gain -10 log10((k - m w^2)^2 + c^2 w^2) dB, phase -atan2(c w, k - m w^2)
 * in (-180, 0); velocity adds 90 degrees and 20 log10 w.  Both paths, on a
 * grid long enough for two threads, written with a frequency column in
 * front (ld = 3) that the engine must leave alone.
 */
static void one_mass(tf_bode_path path, tf_quantity q, size_t n)
{
    const double mass = 1.9137, k = 2345.6, c = 3.1415;
    tf_model *m = parse_model("mass m 1.9137\nlink s m ground 2345.6 3.1415\nforce m\n");
    tf_ss *ss = build(m);
    double *w = grid(0.05, 4000.0, n), *out = malloc(n * 3 * sizeof *out);
    const char *names[1] = {"m"};
    tf_bode *b = NULL;
    char err[TF_ERRLEN];
    size_t i;

    assert_non_null(out);
    for (i = 0; i < n; i++)
        out[3 * i] = -1.25; /* the caller's column */
    assert_int_equal(tf_bode_alloc(ss, q, w[0], w[n - 1], path, names, &b, err), TF_OK);
    assert_true(tf_bode_anchored(b));
    assert_non_null(tf_bode_note(b));
    assert_int_equal(tf_bode_eval(b, w, n, out + 1, 3, err), TF_OK);
    for (i = 0; i < n; i++) {
        double re = k - mass * w[i] * w[i], im = c * w[i];
        double db = -10.0 * log10(re * re + im * im), ph = -atan2(im, re) * (180.0 / M_PI);

        if (q == TF_VEL) {
            db += 20.0 * log10(w[i]);
            ph += 90.0;
        }
        assert_abs(out[3 * i], -1.25, 0.0);
        assert_abs(out[3 * i + 1], db, 1e-9 * fabs(db) + 1e-12);
        assert_abs(out[3 * i + 2], ph, 1e-9);
    }
    tf_bode_free(b);
    free(w);
    free(out);
    tf_ss_free(ss);
    tf_model_free(m);
}

static void test_one_mass_fast(void **state)
{
    (void)state;
    one_mass(TF_BODE_FAST, TF_DISP, 301);
    one_mass(TF_BODE_FAST, TF_VEL, 301);
    one_mass(TF_BODE_FAST, TF_DISP, TF_BODE_THREAD_MIN + 17); /* two threads */
}

static void test_one_mass_hess(void **state)
{
    (void)state;
    one_mass(TF_BODE_HESS, TF_DISP, 301);
    one_mass(TF_BODE_HESS, TF_VEL, 301);
}

/*
 * A free mass, H = -1 / (m w^2): the gain falls 40 dB a decade and the
 * phase is -180 degrees at every frequency, the low-frequency asymptote
 * of a floating body, anchored rather than wrapped to +180.
 */
static void test_free_mass_anchor(void **state)
{
    const double mass = 3.7;
    tf_model *m = parse_model("mass m 3.7\nforce m\n");
    tf_ss *ss = build(m);
    double *w = grid(0.1, 100.0, 7), out[14];
    tf_bode *b = NULL;
    char err[TF_ERRLEN];
    size_t i, path;

    (void)state;
    for (path = 0; path < 2; path++) {
        assert_int_equal(tf_bode_alloc(ss, TF_DISP, w[0], w[6], (tf_bode_path)path, NULL, &b, err),
                         TF_OK);
        assert_int_equal(tf_bode_eval(b, w, 7, out, 2, err), TF_OK);
        for (i = 0; i < 7; i++) {
            assert_rel(out[2 * i], -20.0 * log10(mass * w[i] * w[i]), 1e-12);
            assert_abs(out[2 * i + 1], -180.0, 1e-9);
        }
        tf_bode_free(b);
    }
    free(w);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* An output below the range of a double is refused with its frequency,
 * never printed as a gain: a free mass's 1 / (m w^2) underflows at
 * w = 1e200 rad/s. */
static void test_zero_refused(void **state)
{
    tf_model *m = parse_model("mass m 3.7\nforce m\n");
    tf_ss *ss = build(m);
    double w[2] = {1.0, 1e200}, out[4];
    const char *names[1] = {"m"};
    tf_bode *b = NULL;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_bode_alloc(ss, TF_DISP, w[0], w[1], TF_BODE_HESS, names, &b, err), TF_OK);
    assert_int_equal(tf_bode_eval(b, w, 2, out, 2, err), TF_ENUMERIC);
    assert_non_null(strstr(err, "is below the range of double precision"));
    tf_bode_free(b);
    tf_ss_free(ss);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_mass_fast),
        cmocka_unit_test(test_one_mass_hess),
        cmocka_unit_test(test_free_mass_anchor),
        cmocka_unit_test(test_zero_refused),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
