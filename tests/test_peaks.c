/* test_peaks.c: resonance peaks against closed forms and a dense zgesv search; grid detail. */
#include "testutil.h"

#include "tfgen/freqresp.h"
#include "tfgen/peaks.h"
#include "tfgen/ss.h"
#include "tfgen/zpk.h"

#include <float.h>
#include <math.h>
#include <string.h>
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
 * finite peak: the search says so instead of printing the rounding, and
 * with a tally (tf_peaks_find_noted) leaves each such peak out, counted
 * with why, instead of failing. */
static void test_undamped_is_reported(void **state)
{
    tf_model *m = parse_model("units si\nmass m 1\nmass n 2\nlink s m ground 100 0\n"
                              "link t m n 50 0\nforce m\noutput m n\n");
    tf_ss *ss = build(m);
    tf_zpk *z = NULL;
    tf_peaks_ss *g = NULL;
    tf_peak *pk = NULL;
    tf_peaks_skip skip;
    double *w = NULL;
    size_t nw = 0, np = 0;
    char err[TF_ERRLEN] = "";

    (void)state;
    memset(&skip, 0, sizeof skip);
    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    assert_int_equal(tf_peaks_grid(z, 0.1, 100.0, 500, &w, &nw, err), TF_OK);
    assert_int_equal(nw, 500);
    assert_int_equal(tf_peaks_ss_alloc(ss, TF_DISP, &g, err), TF_OK);
    assert_int_equal(tf_peaks_find(tf_peaks_ss_gain, g, 0, w, nw, &pk, &np, err), TF_ENUMERIC);
    assert_non_null(strstr(err, "undamped mode"));
    assert_null(pk);
    assert_int_equal(tf_peaks_find_noted(tf_peaks_ss_gain, g, 0, w, nw, &pk, &np, &skip, err),
                     TF_OK);
    /* Both modes, 3.96 and 12.6 rad/s (the roots of 2 w^4 - 350 w^2 + 5000), are undamped. */
    assert_int_equal(np, 0);
    assert_int_equal(skip.dropped, 2);
    assert_non_null(strstr(skip.why, "undamped mode"));
    assert_true(skip.drop_omega > 3.8 && skip.drop_omega < 4.1);
    tf_peaks_ss_free(g);
    tf_zpk_free(z);
    free(w);
    free(pk);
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

/* The sparse detail: a narrow pole's damped frequency and 1 and 3
 * half-widths either side, every core point kept. */
static void test_grid_detail_sloped(void **state)
{
    const double complex pole[] = {CMPLX(-0.0123, 45.6), CMPLX(-0.0123, -45.6),
                                   CMPLX(-300.0, 400.0)};
    const double delta = 0.0123 / 45.6, off[] = {-3.0, -1.0, 0.0, 1.0, 3.0};
    double core[200], *w = NULL;
    size_t nw = 0, i, j, hit;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_freqresp_grid(1.0, 1e4, 200, core, err), TF_OK);
    assert_int_equal(tf_peaks_grid_detail_sloped(pole, 3, core, 200, &w, &nw, err), TF_OK);
    assert_int_equal(nw, 205);
    for (i = 1; i < nw; i++)
        assert_true(w[i] > w[i - 1]);
    for (j = 0; j < 5; j++) {
        double want = 45.6 * exp(off[j] * delta);

        for (i = hit = 0; i < nw; i++)
            hit += fabs(w[i] - want) <= 1e-14 * want;
        assert_int_equal(hit, 1);
    }
    free(w);
}

/* tf_peaks_unresolved on intervals whose answer is known. */
static void test_unresolved(void **state)
{
    const double db_per_np = 20.0 / M_LN10;

    (void)state;
    /* A power law, slope -2 throughout: resolved however wide. */
    assert_false(tf_peaks_unresolved(1.0, 10.0, 0.0, -40.0, -2.0, -2.0));
    /* The slope changes by 3 across an interval of ln 2: unresolved;
     * by 1 across 0.5: resolved. */
    assert_true(tf_peaks_unresolved(1.0, 2.0, 0.0, 0.0, 1.0, -2.0));
    assert_false(tf_peaks_unresolved(1.0, exp(0.5), 0.0, 0.25 * db_per_np, 1.0, 0.0));
    /* Both ends rise with slope 1 over h = 1, but the gain rises by 0.1
     * only: the cubic through them turns down inside (slope -0.35). */
    assert_true(tf_peaks_unresolved(1.0, M_E, 0.0, 0.1 * db_per_np, 1.0, 1.0));
    /* The same with the gain rising by 1: a straight line, resolved. */
    assert_false(tf_peaks_unresolved(1.0, M_E, 0.0, db_per_np, 1.0, 1.0));
    /* Falling with slopes -16 and then -0.3 over h = 0.0275, the cubic
     * monotone inside: the gain flattens towards a turn (the 111-mass
     * chain of cli_respeaks.sh); -16 and -2 is resolved. */
    assert_true(tf_peaks_unresolved(1.0, exp(0.0275), 0.0, -0.1662 * db_per_np, -16.2, -0.3));
    assert_false(tf_peaks_unresolved(1.0, exp(0.0275), 0.0, -0.24 * db_per_np, -16.2, -2.0));
    /* A flat range's rounding (slopes 1e-9 over 1e-3) is no dip. */
    assert_false(tf_peaks_unresolved(1.0, exp(1e-3), 0.0, 1e-16, 1e-9, 1e-9));
    /* No gain at an end; an interval under 1e-9 relative. */
    assert_false(tf_peaks_unresolved(1.0, 2.0, NAN, 0.0, 1.0, -2.0));
    assert_false(tf_peaks_unresolved(1.0, 1.0 + 1e-10, 0.0, 0.0, 1e6, -1e6));
}

/* The closed form of the deepening test: a resonance at 3 rad/s
 * (zeta 0.05) and a notch at 1 rad/s (zeta 1e-4), |H| and d ln|H| / d ln w
 * of H(s) = (s^2 + 2e-4 s + 1) / (s^2 + 0.3 s + 9), in column c of the
 * layout by_column; column 1 is |H|^2 (twice the slopes). */
typedef struct {
    int by_column;
    size_t calls, points;
} closed_fill;

static double complex closed_h(double w)
{
    double complex s = CMPLX(0.0, w);

    return (s * s + 2e-4 * s + 1.0) / (s * s + 0.3 * s + 9.0);
}

static int closed_fill_fn(void *ctx, const double *w, size_t nw, double *db, double *gs, char *err)
{
    closed_fill *f = ctx;
    size_t i, c;

    (void)err;
    f->calls++;
    f->points += nw;
    for (i = 0; i < nw; i++) {
        double complex s = CMPLX(0.0, w[i]), h = closed_h(w[i]);
        double complex dh = ((2.0 * s + 2e-4) * (s * s + 0.3 * s + 9.0) -
                             (s * s + 2e-4 * s + 1.0) * (2.0 * s + 0.3)) /
                            ((s * s + 0.3 * s + 9.0) * (s * s + 0.3 * s + 9.0));
        double slope = creal(s * dh / h);

        for (c = 0; c < 2; c++) {
            size_t at = f->by_column ? c * nw + i : i * 2 + c;

            db[at] = 20.0 * (double)(c + 1) * log10(cabs(h));
            gs[at] = (double)(c + 1) * slope;
        }
    }
    return TF_OK;
}

/* Deepening a 40-point grid from 0.1 to 100 rad/s: the notch at 1 rad/s
 * (its half-width 1e-4, 40 times under the spacing) ends with points
 * within 1e-3 of it either side; every point of the first grid is kept;
 * afterwards no interval is unresolved; and both layouts give one grid. */
static void test_deepen_closed_form(void **state)
{
    double *w[2], *db[2], *gs[2];
    size_t nw[2], i, layout, below, above, j;
    char err[TF_ERRLEN];

    (void)state;
    for (layout = 0; layout < 2; layout++) {
        closed_fill f = {(int)layout, 0, 0};
        double *core = malloc(40 * sizeof *core);

        w[layout] = malloc(40 * sizeof **w);
        db[layout] = malloc(80 * sizeof **db);
        gs[layout] = malloc(80 * sizeof **gs);
        assert_non_null(core);
        assert_int_equal(tf_freqresp_grid(0.1, 100.0, 40, core, err), TF_OK);
        memcpy(w[layout], core, 40 * sizeof *core);
        nw[layout] = 40;
        assert_int_equal(closed_fill_fn(&f, w[layout], 40, db[layout], gs[layout], err), TF_OK);
        assert_int_equal(tf_peaks_deepen(closed_fill_fn, &f, 2, (int)layout, &w[layout],
                                         &nw[layout], &db[layout], &gs[layout], err),
                         TF_OK);
        assert_int_equal(f.points, nw[layout]);
        assert_true(nw[layout] > 40 && nw[layout] < 160);
        for (i = 1; i < nw[layout]; i++)
            assert_true(w[layout][i] > w[layout][i - 1]);
        for (i = j = 0; i < nw[layout] && j < 40; i++)
            if (w[layout][i] == core[j])
                j++;
        assert_int_equal(j, 40);
        for (i = below = above = 0; i < nw[layout]; i++) {
            below += w[layout][i] < 1.0 && w[layout][i] > 1.0 - 1e-3;
            above += w[layout][i] > 1.0 && w[layout][i] < 1.0 + 1e-3;
        }
        assert_true(below >= 1 && above >= 1);
        for (i = 0; i + 1 < nw[layout]; i++) {
            size_t a = layout ? i : 2 * i, b = layout ? i + 1 : 2 * (i + 1);

            assert_false(tf_peaks_unresolved(w[layout][i], w[layout][i + 1], db[layout][a],
                                             db[layout][b], gs[layout][a], gs[layout][b]));
        }
        free(core);
    }
    assert_int_equal(nw[0], nw[1]);
    assert_memory_equal(w[0], w[1], nw[0] * sizeof *w[0]);
    for (layout = 0; layout < 2; layout++) {
        free(w[layout]);
        free(db[layout]);
        free(gs[layout]);
    }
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

/* A branched chain of n masses as model text (a fixed LCG, non-round
 * values): mass i on one of the three before it, one link to ground, a few
 * cross links; force at m0, outputs m0, m(n/2), m(n-1).  Free the text. */
static unsigned long long next53(unsigned long long *s)
{
    *s = *s * 6364136223846793005ull + 1442695040888963407ull;
    return *s >> 11;
}

static double unif53(unsigned long long *s)
{
    return (double)next53(s) / 9007199254740992.0;
}

static char *branched_text(size_t n)
{
    size_t cap = 200 + 80 * (2 * n + 8), len = 0, i;
    char *t = malloc(cap);
    unsigned long long s = 12345;

    assert_non_null(t);
    len += (size_t)snprintf(t + len, cap - len, "units si\n");
    for (i = 0; i < n; i++)
        len += (size_t)snprintf(t + len, cap - len, "mass m%zu %.6g\n", i,
                                0.3 * pow(30.0, unif53(&s)));
    len += (size_t)snprintf(t + len, cap - len, "link g m0 ground 1234.5 3.21\n");
    for (i = 1; i < n; i++) {
        size_t j = i - 1 - (size_t)(next53(&s) % (i < 3 ? i : 3));

        double k = 300.0 * pow(50.0, unif53(&s)), c = 0.2 + 4.0 * unif53(&s);

        len +=
            (size_t)snprintf(t + len, cap - len, "link l%zu m%zu m%zu %.6g %.6g\n", i, j, i, k, c);
    }
    for (i = 0; i < n / 10; i++) {
        size_t a = 3 + (size_t)(next53(&s) % (n - 3)), b = a - 2 - (size_t)(next53(&s) % 2);
        double k = 500.0 * pow(10.0, unif53(&s)), c = 0.1 + unif53(&s);

        len +=
            (size_t)snprintf(t + len, cap - len, "link x%zu m%zu m%zu %.6g %.6g\n", i, b, a, k, c);
    }
    snprintf(t + len, cap - len, "force m0\noutput m0 m%zu m%zu\n", n / 2, n - 1);
    return t;
}

/* Below this the Hessenberg search's gain is rounding (its Bode table on a
 * fine grid has thousands of local maxima near -850 dB here), and its
 * "peaks" there are noise that the sparse solve's certificate refuses. */
#define DEEP_DB -300.0

/* The sparse search (KLU gain and slope, poles-only detail) finds every
 * peak above DEEP_DB of the Hessenberg search (zeros' detail too) on a
 * 40-mass branched chain: frequencies to 1e-9 relative, gains to 1e-9 dB,
 * the same nearest pole, for each quantity, on the same range.  (It also
 * finds one more, near -225 dB, which a fine-grid search confirms.) */
static void test_sparse_search_against_hessenberg(void **state)
{
    char *text = branched_text(40);
    tf_model *m = parse_model(text);
    tf_ss *ss = build(m);
    tf_zpk *z = NULL;
    tf_grid g = {0.02, 300.0, 400, 0};
    char err[TF_ERRLEN] = "";
    tf_quantity q;
    size_t k, i, total = 0;

    (void)state;
    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    for (q = TF_DISP; q <= TF_ACC; q++) {
        tf_peaks_set *hs = NULL, *sp = NULL;

        assert_int_equal(tf_peaks_search(ss, z, q, &g, NULL, &hs, err), TF_OK);
        assert_int_equal(tf_peaks_search_sparse(m, ss->output, ss->p, ss, q, &g, NULL, &sp, err),
                         TF_OK);
        assert_int_equal(sp->sparse, 1);
        for (k = 0; k < ss->p; k++) {
            size_t above = 0, j;

            assert_int_equal(sp->skip[k].dropped + sp->skip[k].unevaluated, 0);
            for (i = 0; i < hs->npeak[k]; i++) {
                if (hs->peak[k][i].mag_db < DEEP_DB)
                    continue;
                for (j = 0; j < sp->npeak[k]; j++)
                    if (fabs(sp->peak[k][j].omega - hs->peak[k][i].omega) <=
                        1e-9 * hs->peak[k][i].omega)
                        break;
                if (j == sp->npeak[k])
                    print_error("q %d output %zu: no sparse peak at %.17g rad/s\n", (int)q, k,
                                hs->peak[k][i].omega);
                assert_true(j < sp->npeak[k]);
                assert_abs(sp->peak[k][j].mag_db, hs->peak[k][i].mag_db, 1e-9);
                assert_true(cabs(sp->pole[k][j].pole - hs->pole[k][i].pole) <=
                            1e-9 * cabs(hs->pole[k][i].pole));
                above++;
            }
            total += above;
        }
        tf_peaks_set_free(hs);
        tf_peaks_set_free(sp);
    }
    assert_true(total >= 30); /* a lightly damped chain: many resonances */
    tf_zpk_free(z);
    tf_ss_free(ss);
    tf_model_free(m);
    free(text);
}

/* The sparse slope from dz/dw agrees with the Hessenberg slope from the
 * doubled system, on the paper model's outputs, to 1e-9 absolute (a slope
 * is of order 1), at frequencies from the floating part's low end up. */
static void test_sparse_slope(void **state)
{
    tf_model *m = paper_model();
    tf_ss *ss = build(m);
    tf_peaks_ss *hg = NULL;
    tf_peaks_sparse *sg = NULL;
    char err[TF_ERRLEN] = "";
    static const double wt[] = {0.731, 6.28, 23.9, 61.7, 140.3, 977.0};
    size_t i, k;
    tf_quantity q;

    (void)state;
    for (q = TF_DISP; q <= TF_ACC; q++) {
        assert_int_equal(tf_peaks_ss_alloc(ss, q, &hg, err), TF_OK);
        assert_int_equal(tf_peaks_sparse_alloc(m, ss->output, ss->p, q, &sg, err), TF_OK);
        for (i = 0; i < sizeof wt / sizeof wt[0]; i++)
            for (k = 0; k < ss->p; k++) {
                double d1, s1, d2, s2;

                assert_int_equal(tf_peaks_ss_gain(hg, k, wt[i], &d1, &s1, err), TF_OK);
                assert_int_equal(tf_peaks_sparse_gain(sg, k, wt[i], &d2, &s2, err), TF_OK);
                assert_abs(d2, d1, 1e-9);
                assert_abs(s2, s1, 1e-9);
            }
        tf_peaks_ss_free(hg);
        tf_peaks_sparse_free(sg);
    }
    tf_ss_free(ss);
    tf_model_free(m);
}

/* A made-up gain: a peak at w = e (u = 1) of -(u-1)^2 dB, and a second
 * at u = 3.01, between grid points, whose value within 0.005 of it is
 * 1 dB below its bracket's ends (as when rounding decides the slope,
 * hundreds of dB down); no gain above e^4. */
static int fake_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    double u = log(omega);

    (void)ctx;
    (void)k;
    if (u > 4.0)
        return tf_status_set(err, TF_ENUMERIC, "below the range of double precision");
    if (u < 2.0) {
        *db = -(u - 1.0) * (u - 1.0);
        if (slope != NULL)
            *slope = -2.0 * (u - 1.0);
    } else {
        *db = -(u - 3.01) * (u - 3.01) - (fabs(u - 3.01) < 0.005 ? 1.0 : 0.0);
        if (slope != NULL)
            *slope = -2.0 * (u - 3.01);
    }
    return TF_OK;
}

/* tf_peaks_find_noted leaves the untrustworthy peak out and counts the
 * frequencies without a gain; tf_peaks_find fails on the first of them. */
static void test_left_out_with_a_note(void **state)
{
    double w[101];
    tf_peak *pk = NULL;
    tf_peaks_skip skip;
    size_t np = 0, i;
    char err[TF_ERRLEN] = "";

    (void)state;
    for (i = 0; i < 101; i++)
        w[i] = exp(0.05 * (double)i); /* u from 0 to 5 */
    assert_int_equal(tf_peaks_find_noted(fake_gain, NULL, 0, w, 101, &pk, &np, &skip, err), TF_OK);
    assert_int_equal(np, 1);
    assert_rel(pk[0].omega, exp(1.0), 1e-12);
    assert_int_equal(skip.dropped, 1);
    assert_rel(skip.drop_omega, exp(3.0), 1e-12);
    assert_non_null(strstr(skip.why, "lost accuracy"));
    assert_int_equal(skip.unevaluated, 20); /* u = 4.05 .. 5 */
    assert_rel(skip.uneval_lo, exp(4.05), 1e-12);
    assert_rel(skip.uneval_hi, exp(5.0), 1e-12);
    free(pk);
    assert_int_equal(tf_peaks_find(fake_gain, NULL, 0, w, 101, &pk, &np, err), TF_ENUMERIC);
    assert_null(pk);
}

/* A column of test_find_columns: -cos(k u) dB (u = ln w), whose maxima
 * lie exactly at u = (2m + 1) pi / k; failing (TF_ELAPACK) above u = fail
 * when fail > 0.  A cos_ws counts the forget calls on a workspace. */
typedef struct {
    double k, fail;
} cos_gain;

typedef struct {
    int forgets;
} cos_ws;

static int cos_fn(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    const cos_gain *g = ctx;
    double u = log(omega);

    (void)k;
    if (g->fail > 0.0 && u > g->fail)
        return tf_status_set(err, TF_ELAPACK, "made-up solver failure at u = %g", u);
    *db = -cos(g->k * u);
    if (slope != NULL)
        *slope = (M_LN10 / 20.0) * g->k * sin(g->k * u); /* d ln|H| / d ln w */
    return TF_OK;
}

static void cos_forget(void *ws)
{
    ((cos_ws *)ws)->forgets++;
}

/* The columns of a search, on one workspace (two NULL) or two. */
static void cos_columns(tf_peaks_column *col, cos_gain *g, cos_gain *g2, const double *db,
                        const double *gs, size_t nw)
{
    size_t c;

    for (c = 0; c < 3; c++) {
        memset(&col[c], 0, sizeof col[c]);
        col[c].fn = col[c].step = cos_fn;
        col[c].ctx[0] = &g[c];
        col[c].ctx[1] = g2 != NULL ? &g2[c] : NULL;
        col[c].db = db + c * nw;
        col[c].gs = gs + c * nw;
        col[c].stride = 1;
    }
}

/* tf_peaks_find_columns cut into jobs on two workspaces finds, bit for
 * bit, what one thread finds searching each column whole, and the exact
 * maxima; a column whose gain fails keeps its failure to itself; both
 * workspaces are forgotten before every job and after the search. */
static void test_find_columns(void **state)
{
    enum { NW = 400 };
    static double w[NW], db[3 * NW], gs[3 * NW];
    cos_gain g[3] = {{7.3, 0.0}, {11.9, 0.0}, {5.1, 5.0}}, g2[3];
    cos_ws ws0 = {0}, ws1 = {0};
    void *one[2] = {&ws0, NULL}, *two[2] = {&ws0, &ws1};
    tf_peaks_column serial[3], shared[3];
    char err[TF_ERRLEN] = "";
    size_t c, i;

    (void)state;
    memcpy(g2, g, sizeof g);
    for (i = 0; i < NW; i++) {
        w[i] = exp(10.0 * (double)i / (NW - 1)); /* u from 0 to 10 */
        for (c = 0; c < 3; c++) {
            double u = log(w[i]);

            db[c * NW + i] = -cos(g[c].k * u);
            gs[c * NW + i] = (M_LN10 / 20.0) * g[c].k * sin(g[c].k * u);
        }
    }
    cos_columns(serial, g, NULL, db, gs, NW);
    assert_int_equal(tf_peaks_find_columns(serial, 3, w, NW, cos_forget, one, err), TF_OK);
    assert_int_equal(ws0.forgets, 0); /* one thread: nothing to forget */
    cos_columns(shared, g, g2, db, gs, NW);
    assert_int_equal(tf_peaks_find_columns(shared, 3, w, NW, cos_forget, two, err), TF_OK);
    /* Once a job, more jobs than columns, and both at the end. */
    assert_true(ws0.forgets + ws1.forgets > 3 + 2);
    assert_true(ws0.forgets >= 1 && ws1.forgets >= 1);
    for (c = 0; c < 2; c++) {
        size_t m0 = (size_t)ceil((g[c].k * log(w[0]) / M_PI - 1.0) / 2.0);

        assert_int_equal(serial[c].rc, TF_OK);
        assert_int_equal(shared[c].rc, TF_OK);
        assert_int_equal(shared[c].npeak, serial[c].npeak);
        assert_true(serial[c].npeak > 5);
        assert_memory_equal(shared[c].peak, serial[c].peak, serial[c].npeak * sizeof(tf_peak));
        for (i = 0; i < serial[c].npeak; i++)
            assert_rel(log(serial[c].peak[i].omega), (2.0 * (double)(m0 + i) + 1.0) * M_PI / g[c].k,
                       1e-12);
        free(serial[c].peak);
        free(shared[c].peak);
    }
    /* The failing column fails alone, in both. */
    assert_int_equal(serial[2].rc, TF_ELAPACK);
    assert_int_equal(shared[2].rc, TF_ELAPACK);
    assert_null(shared[2].peak);
    assert_non_null(strstr(shared[2].err, "made-up solver failure"));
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
        cmocka_unit_test(test_grid_detail_sloped),
        cmocka_unit_test(test_unresolved),
        cmocka_unit_test(test_deepen_closed_form),
        cmocka_unit_test(test_auto_range),
        cmocka_unit_test(test_nearest_pole),
        cmocka_unit_test(test_sparse_search_against_hessenberg),
        cmocka_unit_test(test_sparse_slope),
        cmocka_unit_test(test_find_columns),
        cmocka_unit_test(test_left_out_with_a_note),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
