/* test_peaks.c: resonance peaks against closed forms and a dense zgesv search; grid detail. */
#include "testutil.h"

#include "tfgen/freqresp.h"
#include "tfgen/peaks.h"
#include "tfgen/ss.h"
#include "tfgen/zpk.h"

#include <float.h>
#include <stdlib.h>

/* Peaks of output k of ss for quantity q on npts log points from wmin to
 * wmax plus the pole detail; *np peaks, the caller frees the array. */
static tf_peak *find(const tf_ss *ss, tf_quantity q, size_t k, double wmin, double wmax,
                     size_t npts, size_t *np)
{
    tf_zpk *z = NULL;
    tf_peaks_ss *g = NULL;
    tf_peak *pk = NULL;
    double *w = NULL;
    size_t nw = 0;
    char err[TF_ERRLEN] = "";

    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    assert_int_equal(tf_peaks_grid(z, wmin, wmax, npts, &w, &nw, err), TF_OK);
    assert_int_equal(tf_peaks_ss_alloc(ss, q, &g, err), TF_OK);
    if (tf_peaks_find(tf_peaks_ss_gain, g, k, w, nw, &pk, np, err) != TF_OK)
        print_error("%s\n", err);
    tf_peaks_ss_free(g);
    tf_zpk_free(z);
    free(w);
    return pk;
}

/* One mass on a spring and damper to ground, zeta = c / (2 sqrt(k m)):
 * displacement peaks at wn sqrt(1 - 2 zeta^2) with gain
 * 1 / (2 zeta sqrt(1 - zeta^2) k), velocity exactly at wn with gain 1/c,
 * acceleration at wn / sqrt(1 - 2 zeta^2) with gain 1 / (2 zeta sqrt(1 -
 * zeta^2) m). */
static void test_one_mass_closed_form(void **state)
{
    const double mass = 2.3456, k = 1234.5, c = 5.678;
    const double wn = sqrt(k / mass), zeta = c / (2.0 * sqrt(k * mass));
    const double r = sqrt(1.0 - 2.0 * zeta * zeta), g0 = 2.0 * zeta * sqrt(1.0 - zeta * zeta);
    tf_model *m = parse_model("units si\nmass m 2.3456\nlink s m ground 1234.5 5.678\nforce m\n"
                              "output m\n");
    tf_ss *ss = build(m);
    const struct {
        tf_quantity q;
        double w, gain;
    } want[] = {{TF_DISP, wn * r, 1.0 / (g0 * k)},
                {TF_VEL, wn, 1.0 / c},
                {TF_ACC, wn / r, 1.0 / (g0 * mass)}};
    size_t i, np;

    (void)state;
    for (i = 0; i < 3; i++) {
        /* Coarse grids too: the refinement, not the grid, gives the digits. */
        size_t pts[] = {7, 50, 1001}, j;

        for (j = 0; j < 3; j++) {
            tf_peak *pk = find(ss, want[i].q, 0, 0.731, 1234.5, pts[j], &np);

            assert_int_equal(np, 1);
            assert_rel(pk[0].omega, want[i].w, 1e-12);
            assert_true(fabs(pk[0].mag_db - 20.0 * log10(want[i].gain)) < 1e-10);
            free(pk);
        }
    }
    tf_ss_free(ss);
    tf_model_free(m);
}

/* A peak outside the range is not found, and neither is a curve still
 * rising at the top end (w = 0 and range ends are never peaks). */
static void test_range_ends_are_not_peaks(void **state)
{
    tf_model *m = parse_model("units si\nmass m 2.3456\nlink s m ground 1234.5 5.678\nforce m\n"
                              "output m\n");
    tf_ss *ss = build(m);
    size_t np = 99;
    tf_peak *pk;

    (void)state;
    /* wn = 22.94 rad/s: below it the displacement gain rises. */
    pk = find(ss, TF_DISP, 0, 0.1, 20.0, 300, &np);
    assert_int_equal(np, 0);
    assert_null(pk);
    pk = find(ss, TF_DISP, 0, 30.0, 3000.0, 300, &np);
    assert_int_equal(np, 0);
    assert_null(pk);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* A free mass: displacement -1/(m w^2) falls everywhere, acceleration 1/m
 * is flat (its slope is rounding only): neither has a peak. */
static void test_free_mass_has_no_peak(void **state)
{
    tf_model *m = parse_model("units si\nmass a 3.21\nmass b 1.7\nlink ab a b 0 2.5\n"
                              "force a\noutput a b\n");
    tf_ss *ss = build(m);
    tf_quantity q;
    size_t np, k;

    (void)state;
    for (q = TF_DISP; q <= TF_ACC; q++)
        for (k = 0; k < 2; k++) {
            tf_peak *pk = find(ss, q, k, 0.01, 1000.0, 200, &np);

            assert_int_equal(np, 0);
            free(pk);
        }
    tf_ss_free(ss);
    tf_model_free(m);
}

/* 20 log10 |H_k(jw)| for the quantity by the dense zgesv path. */
static double lu_db(tf_freqresp *lu, size_t p, size_t k, tf_quantity q, double w)
{
    double complex h[8];
    char err[TF_ERRLEN];

    assert_true(p <= 8);
    assert_int_equal(tf_freqresp_eval(lu, w, h, err), TF_OK);
    return tf_freqresp_db(tf_freqresp_quantity(h[k], w, q));
}

/* Golden-section search for the maximum of lu_db on [a, b] in u = ln w. */
static double golden_max(tf_freqresp *lu, size_t p, size_t k, tf_quantity q, double a, double b)
{
    const double gr = (sqrt(5.0) - 1.0) / 2.0;
    double c = b - gr * (b - a), d = a + gr * (b - a);
    double fc = lu_db(lu, p, k, q, exp(c)), fd = lu_db(lu, p, k, q, exp(d));

    while (b - a > 1e-12 * fabs(b)) {
        if (fc > fd) {
            b = d;
            d = c;
            fd = fc;
            c = b - gr * (b - a);
            fc = lu_db(lu, p, k, q, exp(c));
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + gr * (b - a);
            fd = lu_db(lu, p, k, q, exp(d));
        }
    }
    return exp(0.5 * (a + b));
}

/*
 * A lightly damped three-mass chain (zeta about 1e-3; a 500-point grid
 * over four decades is 20 times coarser than its half-power bandwidths):
 * every peak, for every output and quantity, against an independent search:
 * a dense scan with the zgesv path and golden section on it.
 */
static void test_light_chain_against_dense_lu(void **state)
{
    tf_model *m = parse_model("units si\nmass m1 1.234\nmass m2 0.8765\nmass m3 0.4321\n"
                              "link a m1 ground 1500 0.0731\nlink b m1 m2 987.6 0.0412\n"
                              "link c m2 m3 654.3 0.0237\nforce m1\noutput m1 m2 m3\n");
    tf_ss *ss = build(m);
    tf_freqresp *lu = NULL;
    const double wmin = 1.0, wmax = 1e4;
    const size_t ndense = 100000;
    double *du = malloc(ndense * sizeof *du), *dg = malloc(ndense * sizeof *dg);
    char err[TF_ERRLEN];
    tf_quantity q;
    size_t k, i;

    (void)state;
    assert_non_null(du);
    assert_non_null(dg);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_LU, &lu, err), TF_OK);
    for (q = TF_DISP; q <= TF_ACC; q++) {
        for (k = 0; k < 3; k++) {
            size_t np, nd = 0;
            tf_peak *pk = find(ss, q, k, wmin, wmax, 500, &np);

            for (i = 0; i < ndense; i++) {
                du[i] = log(wmin) + (log(wmax) - log(wmin)) * (double)i / (double)(ndense - 1);
                dg[i] = lu_db(lu, 3, k, q, exp(du[i]));
            }
            for (i = 1; i + 1 < ndense; i++) {
                double w;

                if (!(dg[i] > dg[i - 1] && dg[i] >= dg[i + 1]))
                    continue;
                w = golden_max(lu, 3, k, q, du[i - 1], du[i + 1]);
                assert_true(nd < np);
                assert_rel(pk[nd].omega, w, 1e-9);
                assert_true(fabs(pk[nd].mag_db - lu_db(lu, 3, k, q, w)) < 1e-6);
                nd++;
            }
            /* Three modes: output m1 shows all three peaks. */
            assert_int_equal(np, nd);
            if (k == 0)
                assert_int_equal(np, 3);
            free(pk);
        }
    }
    tf_freqresp_free(lu);
    free(du);
    free(dg);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* Extremely light damping (zeta 1e-6): the detail still finds the peak at
 * wn sqrt(1 - 2 zeta^2) with its closed-form height. */
static void test_very_light_one_mass(void **state)
{
    const double mass = 1.7, k = 2345.6, c = 2.0 * 1.3e-6 * sqrt(k * mass);
    const double wn = sqrt(k / mass), zeta = c / (2.0 * sqrt(k * mass));
    char text[200];
    tf_model *m;
    tf_ss *ss;
    tf_peak *pk;
    size_t np;

    (void)state;
    snprintf(text, sizeof text,
             "units si\nmass m 1.7\nlink s m ground 2345.6 %.17g\nforce m\noutput m\n", c);
    m = parse_model(text);
    ss = build(m);
    pk = find(ss, TF_DISP, 0, 0.1, 1e4, 100, &np);
    assert_int_equal(np, 1);
    assert_rel(pk[0].omega, wn * sqrt(1.0 - 2.0 * zeta * zeta), 1e-12);
    assert_true(
        fabs(pk[0].mag_db - 20.0 * log10(1.0 / (2.0 * zeta * sqrt(1.0 - zeta * zeta) * k))) < 1e-6);
    free(pk);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* An undamped mode (c = 0: poles on the axis, up to eig's rounding) has no
 * finite peak: the search says so instead of printing the rounding. */
static void test_undamped_is_reported(void **state)
{
    tf_model *m = parse_model("units si\nmass m 1\nmass n 2\nlink s m ground 100 0\n"
                              "link t m n 50 0\nforce m\noutput m n\n");
    tf_ss *ss = build(m);
    tf_zpk *z = NULL;
    tf_peaks_ss *g = NULL;
    tf_peak *pk = NULL;
    double *w = NULL;
    size_t nw = 0, np = 0;
    char err[TF_ERRLEN] = "";

    (void)state;
    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    assert_int_equal(tf_peaks_grid(z, 0.1, 100.0, 500, &w, &nw, err), TF_OK);
    assert_int_equal(nw, 500);
    assert_int_equal(tf_peaks_ss_alloc(ss, TF_DISP, &g, err), TF_OK);
    assert_int_equal(tf_peaks_find(tf_peaks_ss_gain, g, 0, w, nw, &pk, &np, err), TF_ENUMERIC);
    assert_non_null(strstr(err, "undamped mode"));
    assert_null(pk);
    tf_peaks_ss_free(g);
    tf_zpk_free(z);
    free(w);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* The detailed grid keeps every core point, increases strictly, and puts
 * points within a half-width of a light pole; a heavily damped pole wider
 * than the grid spacing adds nothing. */
static void test_grid_detail(void **state)
{
    const double complex pole[] = {CMPLX(-0.0123, 45.6),
                                   CMPLX(-0.0123, -45.6),
                                   CMPLX(-300.0, 400.0),
                                   CMPLX(-300.0, -400.0),
                                   0.0,
                                   CMPLX(-1e-3, 5e6),
                                   CMPLX(-1e-15, 77.7)};
    double core[200], *w = NULL;
    size_t nw = 0, i, j, near = 0;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_freqresp_grid(1.0, 1e4, 200, core, err), TF_OK);
    assert_int_equal(tf_peaks_grid_detail(pole, 7, core, 200, &w, &nw, err), TF_OK);
    assert_int_equal(nw, 200 + 2 * TF_DETAIL_PER_HW * TF_DETAIL_HALFWIDTHS + 1);
    for (i = 1; i < nw; i++)
        assert_true(w[i] > w[i - 1]);
    for (i = 0, j = 0; i < nw && j < 200; i++)
        if (w[i] == core[j])
            j++;
    assert_int_equal(j, 200);
    for (i = 0; i < nw; i++)
        if (fabs(log(w[i] / 45.6)) < 0.0123 / 45.6)
            near++;
    assert_true(near >= 2 * TF_DETAIL_PER_HW);
    free(w);
}

/* tf_peaks_grid puts detail around every output's light zeros as well as
 * the poles: a maximum between two sharp antiresonances is a peak too. */
static void test_grid_detail_at_zeros(void **state)
{
    tf_model *m = parse_model("units si\nmass m1 1.234\nmass m2 0.8765\nmass m3 0.4321\n"
                              "link a m1 ground 1500 0.0731\nlink b m1 m2 987.6 0.0412\n"
                              "link c m2 m3 654.3 0.0237\nforce m1\noutput m1 m2\n");
    tf_ss *ss = build(m);
    tf_zpk *z = NULL;
    double *w = NULL;
    size_t nw = 0, k, i, j, checked = 0;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    assert_int_equal(tf_peaks_grid(z, 1.0, 1e4, 300, &w, &nw, err), TF_OK);
    for (k = 0; k < z->p; k++)
        for (i = 0; i < z->n_zero[k]; i++) {
            double complex r = z->zero[k * z->n + i];
            double delta = -creal(r) / cimag(r);
            size_t near = 0;

            if (!(cimag(r) > 0.0))
                continue;
            for (j = 0; j < nw; j++)
                if (fabs(log(w[j] / cimag(r))) < delta)
                    near++;
            /* Points t delta / 8 for |t| < 8: 15 of them within delta. */
            assert_true(near >= 2 * TF_DETAIL_PER_HW - 1);
            checked++;
        }
    /* m1 has two antiresonances (zeros of its driving-point response). */
    assert_true(checked >= 2);
    free(w);
    tf_zpk_free(z);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* MATLAB's automatic range: a decade beyond the decades of the extreme roots
 * rounded out to decades; exact zeros are ignored. */
static void test_auto_range(void **state)
{
    const double complex r[] = {0.0, CMPLX(-3.4, 12.0), CMPLX(-3.4, -12.0), -870.0, 0.0};
    double lo, hi;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_peaks_auto_range(r, 5, &lo, &hi, err), TF_OK);
    assert_rel(lo, 1.0, 1e-15);
    assert_rel(hi, 1e4, 1e-15);
    assert_int_equal(tf_peaks_auto_range(r, 1, &lo, &hi, err), TF_EINPUT);
}

/* The nearest pole to a peak is the resonant one, not the rigid-body 0. */
static void test_nearest_pole(void **state)
{
    const double complex pole[] = {0.0,
                                   0.0,
                                   CMPLX(-2.0, 30.0),
                                   CMPLX(-2.0, -30.0),
                                   -5.0,
                                   CMPLX(-20.0, 90.0),
                                   CMPLX(-20.0, -90.0)};

    (void)state;
    assert_int_equal(tf_peaks_nearest_pole(pole, 7, 29.0), 2);
    assert_int_equal(tf_peaks_nearest_pole(pole, 7, 80.0), 5);
    assert_int_equal(tf_peaks_nearest_pole(pole, 2, 80.0), 2);
    assert_int_equal(tf_peaks_nearest_pole(pole, 5, 1.0), 2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_mass_closed_form),
        cmocka_unit_test(test_range_ends_are_not_peaks),
        cmocka_unit_test(test_free_mass_has_no_peak),
        cmocka_unit_test(test_light_chain_against_dense_lu),
        cmocka_unit_test(test_very_light_one_mass),
        cmocka_unit_test(test_undamped_is_reported),
        cmocka_unit_test(test_grid_detail),
        cmocka_unit_test(test_grid_detail_at_zeros),
        cmocka_unit_test(test_auto_range),
        cmocka_unit_test(test_nearest_pole),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
