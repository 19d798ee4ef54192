/* test_iso2631.c: ISO 2631-1 values against closed forms and a direct computation. */
#include "testutil.h"

#include "tfgen/iso2631.h"

#include <stdlib.h>
#include <string.h>

/* Sums of a few thousand terms: rounding only. */
#define SUM_TOL 1e-12

static tf_iso2631 *accumulate(const double *t, const double *a, size_t n, size_t nsig, size_t block)
{
    tf_iso2631 *w = NULL;
    char err[TF_ERRLEN] = "";
    size_t done = 0;

    assert_int_equal(tf_iso2631_alloc(nsig, &w, err), TF_OK);
    while (done < n) {
        size_t nb = block < n - done ? block : n - done;

        assert_int_equal(tf_iso2631_add(w, t + done, a + done * nsig, nb, err), TF_OK);
        done += nb;
    }
    return w;
}

/* A sine of amplitude A over whole periods, 64 samples a period: r.m.s.
 * A/sqrt(2), VDV A (3T/8)^(1/4), every 1 s window 4 whole periods, so the
 * MTVV is the r.m.s.; the samples reach the crest, so peak A. */
static void test_sine(void **state)
{
    const double A = 1.37, f = 4.0, fs = 256.0, T = 7.0;
    size_t n = (size_t)(T * fs) + 1, k;
    double *t = malloc(n * sizeof *t), *a = malloc(2 * n * sizeof *a);
    tf_iso2631 *w;
    tf_iso2631_row r;
    char err[TF_ERRLEN] = "";

    (void)state;
    for (k = 0; k < n; k++) {
        t[k] = (double)k / fs;
        a[2 * k] = A * sin(2.0 * M_PI * f * t[k]);
        a[2 * k + 1] = 0.5 * a[2 * k]; /* a "weighted" companion */
    }
    w = accumulate(t, a, n, 2, n);
    assert_int_equal(tf_iso2631_eval(w, 0, 1, 8.0, 1.0, &r, err), TF_OK);
    assert_rel(r.duration_s, T, 0.0);
    assert_rel(r.rms, A / sqrt(2.0), SUM_TOL);
    assert_rel(r.rms_w, 0.5 * A / sqrt(2.0), SUM_TOL);
    assert_rel(r.peak_w, 0.5 * A, 1e-15);
    assert_rel(r.crest, sqrt(2.0), SUM_TOL);
    assert_rel(r.mtvv, 0.5 * A / sqrt(2.0), SUM_TOL);
    assert_rel(r.vdv, 0.5 * A * pow(3.0 * T / 8.0, 0.25), SUM_TOL);
    /* 8 h of it: A(8) = a_w; VDV scaled by (8 h / 7 s)^(1/4). */
    assert_rel(r.a8, r.rms_w, 1e-15);
    assert_rel(r.vdv8, r.vdv * pow(8.0 * 3600.0 / T, 0.25), 1e-15);
    assert_false(r.crest_high || r.mtvv_high || r.vdv_high);
    tf_iso2631_free(w);
    free(t);
    free(a);
}

/* The sine of test_sine at amplitudes whose squares or fourth powers leave
 * a double's range (1e-100: a^4 1e-400; 1e100 and 1e200: a^4 and a^2
 * overflow), where the VDV printed 0 or nothing and the r.m.s. nothing:
 * the same closed forms.  A subnormal amplitude and daily values beyond
 * 1e308 (a VDV of 1.9e308) are refused. */
static void test_range(void **state)
{
    const double amp[4] = {1e-100, 3.7e-170, 1e100, 1e200}, f = 4.0, fs = 256.0, T = 7.0;
    size_t n = (size_t)(T * fs) + 1, k, i;
    double *t = malloc(n * sizeof *t), *a = malloc(n * sizeof *a);
    tf_iso2631 *w;
    tf_iso2631_row r;
    char err[TF_ERRLEN] = "";

    (void)state;
    for (k = 0; k < n; k++)
        t[k] = (double)k / fs;
    for (i = 0; i < 4; i++) {
        for (k = 0; k < n; k++)
            a[k] = amp[i] * sin(2.0 * M_PI * f * t[k]);
        w = accumulate(t, a, n, 1, 1000);
        assert_int_equal(tf_iso2631_eval(w, 0, 0, 8.0, 1.0, &r, err), TF_OK);
        assert_rel(r.rms, amp[i] / sqrt(2.0), SUM_TOL);
        assert_rel(r.mtvv, amp[i] / sqrt(2.0), SUM_TOL);
        assert_rel(r.vdv, amp[i] * pow(3.0 * T / 8.0, 0.25), SUM_TOL);
        assert_rel(r.vdv8, r.vdv * pow(8.0 * 3600.0 / T, 0.25), 1e-15);
        tf_iso2631_free(w);
    }
    for (i = 0; i < 2; i++) {
        double big = i == 0 ? 1e-310 : 1.5e308;

        for (k = 0; k < n; k++)
            a[k] = big * sin(2.0 * M_PI * f * t[k]);
        w = accumulate(t, a, n, 1, 1000);
        assert_int_equal(tf_iso2631_eval(w, 0, 0, 8.0, 1.0, &r, err), TF_ENUMERIC);
        assert_non_null(strstr(err, "leaves the range of a double"));
        assert_true(isnan(r.rms_w) && isnan(r.vdv));
        tf_iso2631_free(w);
    }
    free(t);
    free(a);
}

/* The integral of a^2 over [t0 - 1, t0], a^2 linear between the samples:
 * each segment's overlap with the window by the trapezoid of a^2's
 * interpolated ends (exact for a linear a^2). */
static double ms_direct(const double *t, const double *a, size_t n, double t0)
{
    double lo = t0 - 1.0, s = 0.0;
    size_t j;

    for (j = 1; j < n; j++) {
        double x0 = fmax(t[j - 1], lo), x1 = fmin(t[j], t0), h = t[j] - t[j - 1];
        double q0 = a[j - 1] * a[j - 1], q1 = a[j] * a[j];

        if (x1 > x0)
            s += 0.5 * (x1 - x0) *
                 (q0 + (q1 - q0) * (x0 - t[j - 1]) / h + q0 + (q1 - q0) * (x1 - t[j - 1]) / h);
    }
    return s;
}

/* MTVV at uneven times against a direct maximization of the same
 * definition over every window end t0, not only the samples: the window
 * integral (ms_direct) on 16 points a sample interval, then a ternary
 * search around the best (the mean square is concave there, piecewise
 * quadratic). */
static void test_mtvv_direct(void **state)
{
    size_t n = 2600, k, j;
    double *t = malloc(n * sizeof *t), *a = malloc(n * sizeof *a), best = -1.0, tb = 0.0;
    tf_iso2631 *w;
    tf_iso2631_row r;
    char err[TF_ERRLEN] = "";

    (void)state;
    t[0] = 0.25;
    for (k = 1; k < n; k++)
        t[k] = t[k - 1] + 5e-4 + 3e-3 * fmod(0.7548776662 * (double)k, 1.0);
    for (k = 0; k < n; k++)
        a[k] = sin(7.3 * t[k]) * (1.0 + 2.0 * exp(-(t[k] - 3.1) * (t[k] - 3.1) * 4.0)) +
               0.2 * cos(41.0 * t[k]);
    for (k = 1; k < n; k++)
        for (j = 0; j <= 16; j++) {
            double t0 = t[k - 1] + (t[k] - t[k - 1]) * (double)j / 16.0, s;

            if (t0 - 1.0 < t[0])
                continue;
            s = ms_direct(t, a, n, t0);
            if (s > best) {
                best = s;
                tb = t0;
            }
        }
    {
        double lo = fmax(tb - 4e-3, t[0] + 1.0), hi = fmin(tb + 4e-3, t[n - 1]);

        for (k = 0; k < 200; k++) {
            double m1 = lo + (hi - lo) / 3.0, m2 = hi - (hi - lo) / 3.0;

            if (ms_direct(t, a, n, m1) < ms_direct(t, a, n, m2))
                lo = m1;
            else
                hi = m2;
        }
        best = fmax(best, ms_direct(t, a, n, 0.5 * (lo + hi)));
    }
    w = accumulate(t, a, n, 1, 37);
    assert_int_equal(tf_iso2631_eval(w, (size_t)-1, 0, 8.0, 1.0, &r, err), TF_OK);
    assert_true(isnan(r.rms));
    assert_rel(r.mtvv, sqrt(best), 1e-11);
    /* The burst at 3.1 s makes the MTVV clearly larger than the r.m.s. */
    assert_true(r.mtvv > 1.3 * r.rms_w);
    tf_iso2631_free(w);
    free(t);
    free(a);
}

/* A small sine with a 50 ms shock: each of the three ratios of ISO 2631-1
 * 6.3 is exceeded.  Values from the trapezoidal sums worked by hand. */
static void test_shock_flags(void **state)
{
    const double fs = 1000.0, T = 20.0;
    size_t n = (size_t)(T * fs) + 1, k;
    double *t = malloc(n * sizeof *t), *a = malloc(n * sizeof *a);
    tf_iso2631 *w;
    tf_iso2631_row r;
    char err[TF_ERRLEN] = "";

    (void)state;
    for (k = 0; k < n; k++) {
        t[k] = (double)k / fs;
        a[k] = 0.1 * sin(2.0 * M_PI * 4.0 * t[k]);
        if (k >= 10000 && k <= 10050)
            a[k] = 5.0;
    }
    w = accumulate(t, a, n, 1, 4096);
    assert_int_equal(tf_iso2631_eval(w, 0, 0, 8.0, 1.0, &r, err), TF_OK);
    assert_rel(r.peak_w, 5.0, 0.0);
    assert_true(r.crest > 9.0 && r.crest_high);
    assert_true(r.mtvv / r.rms_w > 1.5 && r.mtvv_high);
    assert_true(r.vdv / (r.rms_w * pow(T, 0.25)) > 1.75 && r.vdv_high);
    /* The shock's 50 ms plateau dominates the fourth power: 625 * 0.05,
     * two ramps of one step (half of h 625 each), and the sine's
     * 0.1^4 * 3/8 * (T - 0.05); the sine's values at the ramps' feet are
     * left out, hence 1e-3. */
    {
        double ramps = 2.0 * 0.5e-3 * 625.0, sine4 = 1e-4 * 3.0 / 8.0 * (T - 0.05);

        assert_rel(pow(r.vdv, 4.0), 625.0 * 0.05 + ramps + sine4, 1e-3);
    }
    tf_iso2631_free(w);
    free(t);
    free(a);
}

/* Exposure scaling, axis factor and the directive's ratios; r.m.s.-only
 * rows; every argument error. */
static void test_exposure(void **state)
{
    const double t[3] = {0.0, 0.75, 2.0}, a[3] = {0.3, -0.9, 0.6};
    tf_iso2631 *w = accumulate(t, a, 3, 1, 3), *w1 = NULL;
    tf_iso2631_row r;
    char err[TF_ERRLEN] = "";
    double ms = (0.75 * (0.09 + 0.81) + 1.25 * (0.81 + 0.36)) / 2.0 / 2.0;
    double s4 = (0.75 * (0.0081 + 0.6561) + 1.25 * (0.6561 + 0.1296)) / 2.0;

    (void)state;
    assert_int_equal(tf_iso2631_eval(w, 0, 0, 5.5, 1.4, &r, err), TF_OK);
    assert_rel(r.rms_w, sqrt(ms), 1e-15);
    assert_rel(r.vdv, pow(s4, 0.25), 1e-15);
    /* Windows [t0 - 1, t0] for t0 from 1 to 2 s: a^2 is 0.09 + 0.96 s before
     * 0.75 s and 0.81 - 0.36 (s - 0.75) after, so the mean square's slope
     * a^2(t0) - a^2(t0 - 1) = 1.95 - 1.32 t0 vanishes at t0 = 1.95/1.32,
     * its maximum (0.679: above the sample t0 = 2's 0.54). */
    {
        double t0 = 1.95 / 1.32, q1 = 0.09 + 0.96 * (t0 - 1.0), q2 = 0.81 - 0.36 * (t0 - 0.75);

        assert_rel(r.mtvv,
                   sqrt(0.5 * (0.75 - (t0 - 1.0)) * (q1 + 0.81) + 0.5 * (t0 - 0.75) * (0.81 + q2)),
                   1e-15);
    }
    assert_rel(r.a8, 1.4 * sqrt(ms) * sqrt(5.5 / 8.0), 1e-15);
    assert_rel(r.vdv8, 1.4 * pow(s4, 0.25) * pow(5.5 * 3600.0 / 2.0, 0.25), 1e-15);
    assert_rel(r.a8_action, r.a8 / 0.5, 1e-15);
    assert_rel(r.a8_limit, r.a8 / 1.15, 1e-15);
    assert_rel(r.vdv_action, r.vdv8 / 9.1, 1e-15);
    assert_rel(r.vdv_limit, r.vdv8 / 21.0, 1e-15);

    assert_int_equal(tf_iso2631_from_rms(0.91, 0.47, 2.0, 1.0, &r, err), TF_OK);
    assert_rel(r.a8, 0.47 * 0.5, 1e-15);
    assert_rel(r.a8_limit, 0.235 / 1.15, 1e-15);
    assert_true(isnan(r.vdv) && isnan(r.mtvv) && isnan(r.vdv_action) && r.rms == 0.91);

    assert_int_equal(tf_iso2631_eval(w, 0, 0, 0.0, 1.0, &r, err), TF_EINPUT);
    assert_string_equal(err, "exposure 0 h is not a time > 0");
    assert_int_equal(tf_iso2631_eval(w, 0, 0, 8.0, -1.0, &r, err), TF_EINPUT);
    assert_string_equal(err, "axis factor -1 is not > 0");
    assert_int_equal(tf_iso2631_eval(w, 0, 1, 8.0, 1.0, &r, err), TF_EINPUT);
    assert_string_equal(err, "no signal 2 (of 1)");
    assert_int_equal(tf_iso2631_from_rms(1.0, NAN, 8.0, 1.0, &r, err), TF_EINPUT);
    assert_int_equal(tf_iso2631_add(w, t, a, 1, err), TF_EINPUT);
    assert_string_equal(err, "time 0 s is not after the previous 2 s");
    assert_int_equal(tf_iso2631_alloc(1, &w1, err), TF_OK);
    assert_int_equal(tf_iso2631_add(w1, t, a, 1, err), TF_OK);
    assert_int_equal(tf_iso2631_eval(w1, 0, 0, 8.0, 1.0, &r, err), TF_EINPUT);
    assert_string_equal(err, "1 sample: at least two are needed");
    tf_iso2631_free(w1);
    tf_iso2631_free(w);
}

/* A record of exactly tau has one window; blocks of any size give the
 * same numbers bit for bit. */
static void test_blocks(void **state)
{
    size_t n = 1001, k, b;
    double *t = malloc(n * sizeof *t), *a = malloc(n * sizeof *a), ref[3];

    (void)state;
    for (k = 0; k < n; k++) {
        t[k] = (double)k / 1000.0;
        a[k] = cos(3.0 * t[k]) + 0.1 * (double)(k % 7);
    }
    for (b = 1; b < 2000; b = 3 * b + 2) {
        tf_iso2631 *w = accumulate(t, a, n, 1, b);
        tf_iso2631_row r;
        char err[TF_ERRLEN] = "";

        assert_int_equal(tf_iso2631_eval(w, 0, 0, 8.0, 1.0, &r, err), TF_OK);
        assert_false(isnan(r.mtvv));
        /* One window spanning the record: MTVV is the r.m.s. */
        assert_rel(r.mtvv, r.rms_w, 1e-14);
        if (b == 1) {
            ref[0] = r.rms_w;
            ref[1] = r.mtvv;
            ref[2] = r.vdv;
        }
        assert_true(ref[0] == r.rms_w && ref[1] == r.mtvv && ref[2] == r.vdv);
        tf_iso2631_free(w);
    }
    free(t);
    free(a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sine),        cmocka_unit_test(test_mtvv_direct),
        cmocka_unit_test(test_shock_flags), cmocka_unit_test(test_exposure),
        cmocka_unit_test(test_blocks),      cmocka_unit_test(test_range),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
