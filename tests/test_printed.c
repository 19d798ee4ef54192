/* test_printed.c: the printed transfer functions against 50-digit values and closed forms. */
#include "testutil.h"

#include "tfgen/paper.h"
#include "tfgen/peaks.h"
#include "tfgen/printed.h"

#include <stdlib.h>

/*
 * Reference values: the printed coefficients of data/paper-coefficients.tsv
 * evaluated in 50-digit arithmetic (mpmath 1.3: polyval of the exact
 * decimal coefficients; peaks as roots of d ln|H| / d ln w by findroot;
 * denominator roots by polyroots with 500 extra bits).
 */
static const struct {
    const char *out;
    double w, re, im;
} ref_eval[] = {
    {"seat", 0.37, -0.060795223004591786, 4.4654118159540465e-5},
    {"seat", 34.75, 7.2938371581275273e-6, -5.654485871332751e-5},
    {"head", 12.69, -9.2558925974752579e-5, -1.211192875641547e-5},
    {"lumbar", 4321.0, 3.3293971225932571e-12, 2.7807796733353832e-12},
};

static tf_paper *paper(void)
{
    tf_paper *pp = NULL;
    char err[TF_ERRLEN];

    assert_int_equal(tf_paper_builtin(&pp, err), TF_OK);
    return pp;
}

static tf_printed *printed(const tf_paper *pp, const char *name)
{
    tf_printed *t = NULL;
    char err[TF_ERRLEN];

    assert_int_equal(tf_printed_from_paper(pp, name, &t, err), TF_OK);
    assert_non_null(t);
    return t;
}

/* Both branches of the evaluation (|s| <= 1 and the reversed one) against
 * the 50-digit values: the long-double Horner keeps 1e-12 here. */
static void test_eval_against_50_digits(void **state)
{
    tf_paper *pp = paper();
    size_t i;

    (void)state;
    for (i = 0; i < sizeof ref_eval / sizeof ref_eval[0]; i++) {
        tf_printed *t = printed(pp, ref_eval[i].out);

        assert_crel(tf_printed_eval(t, ref_eval[i].w, NULL), CMPLX(ref_eval[i].re, ref_eval[i].im),
                    1e-12);
        tf_printed_free(t);
    }
    tf_paper_free(pp);
}

/* The printed forms as the table has them: degrees, figure, coefficients. */
static void test_forms(void **state)
{
    tf_paper *pp = paper();
    tf_printed *s = printed(pp, "seat"), *h = printed(pp, "head"), *l = printed(pp, "lumbar");
    tf_printed *none = (tf_printed *)1;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_printed_figure(s), 21);
    assert_int_equal(tf_printed_figure(h), 22);
    assert_int_equal(tf_printed_figure(l), 23);
    assert_int_equal(tf_printed_degree(s, 0), 22);
    assert_int_equal(tf_printed_degree(h, 0), 17);
    assert_int_equal(tf_printed_degree(l, 0), 20);
    assert_int_equal(tf_printed_degree(s, 1), 24);
    assert_true(tf_printed_coef(s, 0)[0] == 0.067);
    assert_true(tf_printed_coef(s, 1)[23] == 2.8e34);
    assert_true(tf_printed_coef(s, 1)[24] == 5e34);
    assert_int_equal(tf_printed_from_paper(pp, "pelvis", &none, err), TF_OK);
    assert_null(none);
    tf_printed_free(s);
    tf_printed_free(h);
    tf_printed_free(l);
    tf_paper_free(pp);
}

/* The printed denominator: 2.8e34 s + 5e34 turn the model's double pole at
 * 0 into the pair sigma +- j w0 with w0 = sqrt(c0 / c2) and, to first
 * order, sigma = (c3 c0 / c2 - c1) / (2 c2) = +5.5556e-14: unstable by a
 * hair (50 digits: 5.55555555636e-14, 4.08248290464e-6).  The other 22
 * roots lie in the left half plane; they sum to -17250 with the pair. */
static void test_den_roots(void **state)
{
    tf_paper *pp = paper();
    tf_printed *t = printed(pp, "seat");
    double complex r[24];
    double sum = 0.0;
    char err[TF_ERRLEN];
    size_t i, rhp = 0, near0 = 0;

    (void)state;
    assert_int_equal(tf_printed_den_roots(t, r, err), TF_OK);
    for (i = 0; i < 24; i++) {
        sum += creal(r[i]);
        if (creal(r[i]) >= 0.0)
            rhp++;
        if (cabs(r[i]) < 1e-3) {
            near0++;
            assert_rel(creal(r[i]), 5.55555555636e-14, 1e-6);
            assert_rel(fabs(cimag(r[i])), 4.08248290464e-6, 1e-10);
        }
    }
    assert_int_equal(rhp, 2);
    assert_int_equal(near0, 2);
    assert_rel(sum, -17250.0, 1e-9);
    tf_printed_free(t);
    tf_paper_free(pp);
}

/* Peaks of the printed forms against the 50-digit findroot peaks, to 1e-9
 * in frequency and 1e-9 dB (the criterion is 1e-6). */
static void test_peaks_against_50_digits(void **state)
{
    static const struct {
        const char *out;
        tf_quantity q;
        size_t n;
        double f[5], db[5];
    } want[] = {
        {"seat",
         TF_DISP,
         2,
         {5.53068622438515, 21.1756847514741},
         {-84.8804700903825, -105.695448366164}},
        {"lumbar",
         TF_ACC,
         5,
         {0.684502103038581, 2.1358417882558, 3.53303768886826, 8.27212352033519, 23.7449230939256},
         {-41.6670177264931, -38.1743381623798, -39.8999505539347, -32.0550052010766,
          -46.0089625003533}},
    };
    tf_paper *pp = paper();
    double core[500], *w = NULL;
    double complex r[24];
    char err[TF_ERRLEN];
    size_t i, j, nw;

    (void)state;
    for (i = 0; i < 2; i++) {
        tf_printed *t = printed(pp, want[i].out);
        const tf_printed *arr[1] = {t};
        tf_printed_gain_ctx c = {arr, want[i].q};
        tf_peak *pk = NULL;
        size_t np = 0;

        assert_int_equal(tf_freqresp_grid(1.0, 1e5, 500, core, err), TF_OK);
        assert_int_equal(tf_printed_den_roots(t, r, err), TF_OK);
        assert_int_equal(tf_peaks_grid_detail(r, 24, core, 500, &w, &nw, err), TF_OK);
        assert_int_equal(tf_peaks_find(tf_printed_gain, &c, 0, w, nw, &pk, &np, err), TF_OK);
        assert_int_equal(np, want[i].n);
        for (j = 0; j < np; j++) {
            assert_rel(pk[j].omega / (2.0 * M_PI), want[i].f[j], 1e-9);
            assert_true(fabs(pk[j].mag_db - want[i].db[j]) < 1e-9);
        }
        free(pk);
        free(w);
        tf_printed_free(t);
    }
    tf_paper_free(pp);
}

/* A one-mass "printed" form 1 / (m s^2 + c s + k), through the table
 * reader: the peak is the closed form, on either side of |s| = 1. */
static void test_one_mass_printed(void **state)
{
    static const double km[][3] = {{0.4321, 0.0234, 0.2}, {1234.5, 5.678, 2.3456}};
    size_t i;

    (void)state;
    for (i = 0; i < 2; i++) {
        const double k = km[i][0], c = km[i][1], m = km[i][2];
        const double wn = sqrt(k / m), zeta = c / (2.0 * sqrt(k * m));
        char text[400];
        tf_paper *pp = NULL;
        tf_printed *t = NULL;
        const tf_printed *arr[1];
        tf_printed_gain_ctx ctx;
        double core[300];
        tf_peak *pk = NULL;
        size_t np = 0;
        char err[TF_ERRLEN];

        snprintf(text, sizeof text,
                 "figure\toutput\tpart\tpower\tprinted\tnote\n"
                 "99\tm\tnum\t0\t1\t\n99\tm\tden\t2\t%.17g\t\n99\tm\tden\t1\t%.17g\t\n"
                 "99\tm\tden\t0\t%.17g\t\n",
                 m, c, k);
        assert_int_equal(tf_paper_parse(text, strlen(text), "one.tsv", &pp, err), TF_OK);
        assert_int_equal(tf_printed_from_paper(pp, "m", &t, err), TF_OK);
        arr[0] = t;
        ctx.pt = arr;
        ctx.q = TF_DISP;
        assert_int_equal(tf_freqresp_grid(wn / 30.0, wn * 30.0, 300, core, err), TF_OK);
        assert_int_equal(tf_peaks_find(tf_printed_gain, &ctx, 0, core, 300, &pk, &np, err), TF_OK);
        assert_int_equal(np, 1);
        assert_rel(pk[0].omega, wn * sqrt(1.0 - 2.0 * zeta * zeta), 1e-12);
        assert_true(fabs(pk[0].mag_db -
                         20.0 * log10(1.0 / (2.0 * zeta * sqrt(1.0 - zeta * zeta) * k))) < 1e-10);
        free(pk);
        tf_printed_free(t);
        tf_paper_free(pp);
    }
}

/* A table with a numerator but no denominator for an output is refused. */
static void test_missing_part(void **state)
{
    const char *text = "figure\toutput\tpart\tpower\tprinted\tnote\n99\tm\tnum\t0\t1\t\n";
    tf_paper *pp = NULL;
    tf_printed *t = NULL;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_paper_parse(text, strlen(text), "x.tsv", &pp, err), TF_OK);
    assert_int_equal(tf_printed_from_paper(pp, "m", &t, err), TF_EINPUT);
    assert_null(t);
    assert_non_null(strstr(err, "no denominator"));
    tf_paper_free(pp);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eval_against_50_digits),
        cmocka_unit_test(test_forms),
        cmocka_unit_test(test_den_roots),
        cmocka_unit_test(test_peaks_against_50_digits),
        cmocka_unit_test(test_one_mass_printed),
        cmocka_unit_test(test_missing_part),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
