/* test_poly.c: polynomials from roots against hand expansion, Horner's rule, and printed forms. */
#include "testutil.h"

#include "tfgen/poly.h"
#include "tfgen/polyfmt.h"

#include <float.h>

/*
 * 2.5 (s + 1.7) (s^2 + 0.7 s + 8.5325), the pair -0.35 +- 2.9i
 * (0.35^2 + 2.9^2 = 8.5325), expanded by hand:
 *   (s + 1.7)(s^2 + 0.7 s + 8.5325) = s^3 + 2.4 s^2 + 9.7225 s + 14.50525
 *   times 2.5: 2.5, 6, 24.30625, 36.263125.
 */
static const double hand[4] = {2.5, 6.0, 24.30625, 36.263125};

static void test_from_roots(void **state)
{
    /* The pair split around the real root: conjugates may come in any order. */
    const double complex roots[3] = {CMPLX(-0.35, -2.9), -1.7, CMPLX(-0.35, 2.9)};
    double coef[4];
    char err[TF_ERRLEN] = "";
    size_t i;

    (void)state;
    assert_int_equal(tf_poly_from_roots(roots, 3, 2.5, coef, err), TF_OK);
    for (i = 0; i < 4; i++)
        assert_rel(coef[i], hand[i], 4 * DBL_EPSILON);
}

static void test_exact_zero_roots(void **state)
{
    /* s^2 (s - 0.45)(s + 1.3) = s^4 + 0.85 s^3 - 0.585 s^2: the two lowest
     * coefficients exactly +0. */
    const double complex roots[4] = {0.0, 0.45, 0.0, -1.3};
    double coef[5];

    (void)state;
    assert_int_equal(tf_poly_from_roots(roots, 4, 1.0, coef, NULL), TF_OK);
    assert_rel(coef[0], 1.0, 0.0);
    assert_rel(coef[1], 0.85, 4 * DBL_EPSILON);
    assert_rel(coef[2], -0.585, 4 * DBL_EPSILON);
    assert_true(coef[3] == 0.0 && !signbit(coef[3]));
    assert_true(coef[4] == 0.0 && !signbit(coef[4]));
}

static void test_unpaired_root(void **state)
{
    const double complex lone[2] = {CMPLX(-1.0, 2.0), -3.0};
    const double complex far[2] = {CMPLX(-1.0, 2.0), CMPLX(-1.0, -2.001)};
    double coef[3];
    char err[TF_ERRLEN] = "";

    (void)state;
    assert_int_equal(tf_poly_from_roots(lone, 2, 1.0, coef, err), TF_EINPUT);
    assert_true(err[0] != '\0');
    assert_int_equal(tf_poly_from_roots(far, 2, 1.0, coef, err), TF_EINPUT);
}

/* A coefficient beyond a double's range is refused, not written as inf:
 * (s + 1.3e160)(s + 2.7e160) ends in 3.51e320; the same roots 1e-10 as
 * large end in 3.51e300, inside.  A nonzero coefficient below DBL_MIN has
 * lost digits: 3.7e-300 (s + 4.1e-11) ends in 1.517e-310.  Exact zero
 * roots still give exact zeros beside a tiny leading coefficient. */
static void test_range(void **state)
{
    const double complex big[2] = {-1.3e160, -2.7e160}, inside[2] = {-1.3e150, -2.7e150};
    const double complex pair[2] = {CMPLX(-2.1e159, 1.9e160), CMPLX(-2.1e159, -1.9e160)};
    const double complex small[1] = {-4.1e-11}, zeros[2] = {0.0, 0.0};
    double coef[3];
    char err[TF_ERRLEN] = "";

    (void)state;
    assert_int_equal(tf_poly_from_roots(big, 2, 1.0, coef, err), TF_ENUMERIC);
    assert_non_null(strstr(err, "coefficient of s^0 of a degree-2 polynomial is beyond"));
    assert_int_equal(tf_poly_from_roots(pair, 2, 1.0, coef, err), TF_ENUMERIC);
    assert_int_equal(tf_poly_from_roots(inside, 2, 1.0, coef, err), TF_OK);
    assert_rel(coef[1], 4.0e150, 4 * DBL_EPSILON);
    assert_rel(coef[2], 3.51e300, 4 * DBL_EPSILON);
    assert_int_equal(tf_poly_from_roots(small, 1, 3.7e-300, coef, err), TF_ENUMERIC);
    assert_non_null(strstr(err, "coefficient of s^0 of a degree-1 polynomial is below"));
    assert_int_equal(tf_poly_from_roots(small, 1, 1.1e-320, coef, err), TF_ENUMERIC);
    assert_non_null(strstr(err, "coefficient of s^1 of a degree-1"));
    assert_int_equal(tf_poly_from_roots(zeros, 2, 3.7e-300, coef, err), TF_OK);
    assert_true(coef[0] == 3.7e-300 && coef[1] == 0.0 && coef[2] == 0.0);
}

/* Horner's rule against the product form at a complex point. */
static void test_eval(void **state)
{
    const double complex s = CMPLX(0.3, 1.1);
    double complex want = 2.5 * (s + 1.7) * (s - CMPLX(-0.35, 2.9)) * (s - CMPLX(-0.35, -2.9));

    (void)state;
    assert_crel(tf_poly_eval(hand, 3, s), want, 1e-14);
    assert_crel(tf_poly_eval(hand, 0, s), 2.5, 0.0);
}

static void coef_is(double v, int digits, tf_poly_style style, const char *want)
{
    char buf[80];
    int n = tf_poly_format_coef(v, digits, style, buf, sizeof buf);

    assert_string_equal(buf, want);
    assert_int_equal(n, (int)strlen(want));
}

static void test_format_coef(void **state)
{
    (void)state;
    coef_is(7.3e6, 2, TF_POLY_TEXT, "7.3 x 10^6");
    coef_is(7.3e6, 2, TF_POLY_LATEX, "7.3 \\times 10^{6}");
    coef_is(7.3e6, 2, TF_POLY_PLAIN, "7.3e+06");
    coef_is(1.411e43, 4, TF_POLY_LATEX, "1.411 \\times 10^{43}");
    coef_is(17246.0, 4, TF_POLY_TEXT, "17250"); /* four significant digits, as printed */
    coef_is(0.066666, 3, TF_POLY_TEXT, "0.0667");
    coef_is(99999.7, 3, TF_POLY_TEXT, "1 x 10^5"); /* rounded first, then the notation */
}

static void test_format_coef_edges(void **state)
{
    (void)state;
    coef_is(-2.5, 3, TF_POLY_TEXT, "2.5"); /* the sign is the caller's */
    coef_is(0.0, 5, TF_POLY_TEXT, "0");
    coef_is(24.30625, 4, TF_POLY_TEXT, "24.31");
    coef_is(0.00123456, 3, TF_POLY_TEXT, "0.00123");
    coef_is(0.000123456, 3, TF_POLY_TEXT, "1.23 x 10^-4");
}

static void test_format(void **state)
{
    const double shifted[4] = {1.0, -1.7, 0.0, 0.0}, neg[3] = {-1.0, 0.0, 7.3e6};
    const double zero[2] = {0.0, 0.0};
    char buf[200], small[10];

    (void)state;
    assert_int_equal(tf_poly_format(hand, 3, 4, TF_POLY_TEXT, buf, sizeof buf), TF_OK);
    assert_string_equal(buf, "2.5 s^3 + 6 s^2 + 24.31 s + 36.26");
    assert_int_equal(tf_poly_format(shifted, 3, 3, TF_POLY_TEXT, buf, sizeof buf), TF_OK);
    assert_string_equal(buf, "s^3 - 1.7 s^2");
    assert_int_equal(tf_poly_format(neg, 2, 2, TF_POLY_LATEX, buf, sizeof buf), TF_OK);
    assert_string_equal(buf, "-s^{2} + 7.3 \\times 10^{6}");
    assert_int_equal(tf_poly_format(shifted, 3, 3, TF_POLY_PLAIN, buf, sizeof buf), TF_OK);
    assert_string_equal(buf, "[1 -1.7 0 0]");
    assert_int_equal(tf_poly_format(zero, 1, 3, TF_POLY_TEXT, buf, sizeof buf), TF_OK);
    assert_string_equal(buf, "0");
    /* Too small: refused, and what is there is terminated. */
    assert_int_equal(tf_poly_format(hand, 3, 4, TF_POLY_TEXT, small, sizeof small), TF_EINPUT);
    assert_int_equal(strlen(small), sizeof small - 1);
    assert_true(tf_poly_format_size(3, 4) > strlen("2.5 s^3 + 6 s^2 + 24.31 s + 36.26"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_from_roots),    cmocka_unit_test(test_exact_zero_roots),
        cmocka_unit_test(test_unpaired_root), cmocka_unit_test(test_eval),
        cmocka_unit_test(test_format_coef),   cmocka_unit_test(test_format_coef_edges),
        cmocka_unit_test(test_format),        cmocka_unit_test(test_range),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
