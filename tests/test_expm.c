/* test_expm.c: the matrix exponential against closed forms, every Pade degree and scaling. */
#include "testutil.h"

#include "tfgen/expm.h"

#include <float.h>
#include <stdlib.h>

/* Pade [13/13] with scaling has a backward error of unit roundoff; the
 * forward errors of these well-conditioned closed forms stay below this. */
#define EXPM_TOL 1e-13

/* e^(tA) of an n x n matrix (column-major); fails the test on error. */
static void expm(size_t n, const double *a, double t, double *e, unsigned *s)
{
    tf_expm *w = NULL;
    char err[TF_ERRLEN] = "";
    int rc = tf_expm_alloc(n, &w, err);

    assert_int_equal(rc, TF_OK);
    rc = tf_expm_eval(w, a, t, e, s, err);
    if (rc != TF_OK)
        print_error("expm: %s\n", err);
    assert_int_equal(rc, TF_OK);
    tf_expm_free(w);
}

/* Max |got - want| over n x n entries, relative to the largest |want|. */
static double rel_err(size_t n, const double *got, const double *want)
{
    double num = 0.0, den = 0.0;
    size_t i;

    for (i = 0; i < n * n; i++) {
        if (fabs(got[i] - want[i]) > num)
            num = fabs(got[i] - want[i]);
        if (fabs(want[i]) > den)
            den = fabs(want[i]);
    }
    return num / den;
}

/* 1 x 1: e^x for x that select every degree (3, 5, 7, 9) and 13 with and
 * without scaling, and large negative x, where squaring must keep the
 * relative accuracy. */
static void test_scalar(void **state)
{
    static const double x[] = {0.0123, -0.2, 0.77, -1.9, 4.4, 37.25, -52.3, 300.7, -690.1};
    size_t i;

    (void)state;
    for (i = 0; i < sizeof x / sizeof x[0]; i++) {
        double a = 1.0, e;
        unsigned s;

        expm(1, &a, x[i], &e, &s);
        /* exp has condition number |x|: the rounding of x alone costs |x| eps. */
        assert_rel(e, exp(x[i]), 16.0 * DBL_EPSILON * (1.0 + fabs(x[i])));
        if (fabs(x[i]) <= 5.371920351148152)
            assert_int_equal(s, 0);
        else
            assert_true(s > 0);
    }
}

/* A rotation generator [0 w; -w 0]: e^(tA) = [cos wt, sin wt; -sin wt, cos wt],
 * also at wt = 123.4 (17 squarings), where errors of the squarings would show. */
static void test_rotation(void **state)
{
    static const double wt[] = {0.011, 0.2, 0.9, 2.05, 5.3, 7.77, 123.4};
    size_t i;

    (void)state;
    for (i = 0; i < sizeof wt / sizeof wt[0]; i++) {
        double a[4] = {0.0, -1.0, 1.0, 0.0}, e[4], want[4];

        want[0] = cos(wt[i]);
        want[1] = -sin(wt[i]);
        want[2] = sin(wt[i]);
        want[3] = cos(wt[i]);
        expm(2, a, wt[i], e, NULL);
        assert_true(rel_err(2, e, want) < (wt[i] > 10.0 ? 1e-12 : EXPM_TOL));
    }
}

/* A strictly upper triangular (nilpotent) N: e^N = I + N + N^2/2 exactly. */
static void test_nilpotent(void **state)
{
    double a[9] = {0}, e[9], want[9] = {0};
    double p = 1.37, q = -2.91, r = 0.583;

    (void)state;
    a[0 + 1 * 3] = p;
    a[0 + 2 * 3] = q;
    a[1 + 2 * 3] = r;
    want[0] = want[4] = want[8] = 1.0;
    want[0 + 1 * 3] = p;
    want[0 + 2 * 3] = q + p * r / 2.0;
    want[1 + 2 * 3] = r;
    expm(3, a, 1.0, e, NULL);
    assert_true(rel_err(3, e, want) < EXPM_TOL);
}

/* A diagonalisable 2 x 2 with real eigenvalues l1 != l2 (Sylvester):
 * e^(tA) = (e^(l1 t) (A - l2 I) - e^(l2 t) (A - l1 I)) / (l1 - l2),
 * at t that select every degree and scaling. */
static void test_diagonalisable(void **state)
{
    static const double t[] = {0.002, 0.04, 0.15, 0.35, 1.1, 9.7};
    double a[4] = {-1.3, 0.45, 2.7, -3.1}; /* [-1.3 2.7; 0.45 -3.1] */
    double tr = a[0] + a[3], det = a[0] * a[3] - a[1] * a[2];
    double l1 = tr / 2.0 + sqrt(tr * tr / 4.0 - det), l2 = tr / 2.0 - sqrt(tr * tr / 4.0 - det);
    size_t i;

    (void)state;
    for (i = 0; i < sizeof t / sizeof t[0]; i++) {
        double e[4], want[4], e1 = exp(l1 * t[i]), e2 = exp(l2 * t[i]);
        size_t j;

        for (j = 0; j < 4; j++) {
            double d = (j == 0 || j == 3) ? 1.0 : 0.0;

            want[j] = (e1 * (a[j] - l2 * d) - e2 * (a[j] - l1 * d)) / (l1 - l2);
        }
        expm(2, a, t[i], e, NULL);
        assert_true(rel_err(2, e, want) < 1e-13);
    }
}

/* A large-norm, strongly non-normal triangular matrix [a c; 0 d]:
 * e^(tA) = [e^(at), c (e^(at) - e^(dt)) / (a - d); 0, e^(dt)].  The norm
 * (about 3e4) needs 13 squarings. */
static void test_large_nonnormal(void **state)
{
    double av = -100.5, cv = 3.0e4, dv = -40.2, t = 1.7e-2;
    double a[4] = {av, 0.0, cv, dv}, e[4], want[4];
    unsigned s;

    (void)state;
    want[0] = exp(av * t);
    want[1] = 0.0;
    want[2] = cv * (exp(av * t) - exp(dv * t)) / (av - dv);
    want[3] = exp(dv * t);
    expm(2, a, t, e, &s);
    assert_true(s >= 7);
    assert_true(rel_err(2, e, want) < 1e-12);
    assert_true(fabs(e[1]) == 0.0); /* structure kept exactly */
}

/* A damped oscillator block [s w; -w s]: e^(tA) = e^(st) rotation(wt). */
static void test_complex_pair(void **state)
{
    double sg = -3.3, w = 41.7, t = 0.73, a[4] = {sg, -w, w, sg}, e[4], want[4];

    (void)state;
    want[0] = want[3] = exp(sg * t) * cos(w * t);
    want[2] = exp(sg * t) * sin(w * t);
    want[1] = -want[2];
    expm(2, a, t, e, NULL);
    assert_true(rel_err(2, e, want) < 1e-12);
}

static void test_errors(void **state)
{
    tf_expm *w = NULL;
    char err[TF_ERRLEN] = "";
    double a[4] = {1.0, 0.0, 0.0, 1.0}, e[4];

    (void)state;
    assert_int_equal(tf_expm_alloc(0, &w, err), TF_EINPUT);
    assert_null(w);
    assert_int_equal(tf_expm_alloc(2, &w, err), TF_OK);
    a[1] = NAN;
    assert_int_equal(tf_expm_eval(w, a, 1.0, e, NULL, err), TF_EINPUT);
    assert_non_null(strstr(err, "not finite"));
    a[1] = 0.0;
    assert_int_equal(tf_expm_eval(w, a, 1e300, e, NULL, err), TF_ENUMERIC);
    assert_int_equal(tf_expm_eval(w, a, 800.0, e, NULL, err), TF_ENUMERIC); /* e^800 */
    assert_non_null(strstr(err, "overflow"));
    tf_expm_free(w);
    tf_expm_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scalar),          cmocka_unit_test(test_rotation),
        cmocka_unit_test(test_nilpotent),       cmocka_unit_test(test_diagonalisable),
        cmocka_unit_test(test_large_nonnormal), cmocka_unit_test(test_complex_pair),
        cmocka_unit_test(test_errors),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
