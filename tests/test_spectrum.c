/* test_spectrum.c: PSDs, response PSDs and mean squares against closed forms and Simpson's rule. */
#include "testutil.h"

#include "tfgen/freqresp.h"
#include "tfgen/lti.h"
#include "tfgen/series.h"
#include "tfgen/spectrum.h"
#include "tfgen/ss.h"
#include "tfgen/weighting.h"

#include <stdlib.h>

/* The criterion against an independent integration. */
#define INDEPENDENT_TOL 1e-8

static tf_psd *psd_of(const double *f, const double *s, size_t n)
{
    tf_psd *p = NULL;
    char err[TF_ERRLEN] = "";

    assert_int_equal(tf_psd_alloc(f, s, n, &p, err), TF_OK);
    return p;
}

static void test_psd(void **state)
{
    const double f[4] = {0.5, 1.0, 20.0, 80.0}, s[4] = {1e-4, 0.0123, 0.0123, 3.7e-5};
    tf_psd *p = psd_of(f, s, 4), *q = NULL;
    char err[TF_ERRLEN] = "";
    double ms;

    (void)state;
    /* Straight lines in log-log: the geometric midpoint has the geometric
     * mean, and the points themselves are exact. */
    assert_rel(tf_psd_eval(p, sqrt(0.5 * 1.0)), sqrt(1e-4 * 0.0123), 1e-14);
    assert_rel(tf_psd_eval(p, 40.0), 0.0123 * pow(3.7e-5 / 0.0123, 0.5), 1e-14);
    assert_rel(tf_psd_eval(p, 20.0), 0.0123, 1e-15);
    assert_rel(tf_psd_eval(p, 80.0), 3.7e-5, 1e-15);
    assert_true(tf_psd_eval(p, 0.4999) == 0.0 && tf_psd_eval(p, 80.01) == 0.0);
    /* The closed-form mean square: the flat part plus two power laws. */
    {
        double a0 = log(0.0123 / 1e-4) / log(2.0), a2 = log(3.7e-5 / 0.0123) / log(4.0);
        double want = 1e-4 * 0.5 * (pow(2.0, a0 + 1.0) - 1.0) / (a0 + 1.0) + 0.0123 * 19.0 +
                      0.0123 * 20.0 * (pow(4.0, a2 + 1.0) - 1.0) / (a2 + 1.0);

        ms = tf_psd_mean_square(p);
        assert_rel(ms, want, 1e-14);
    }
    tf_psd_free(p);
    /* S ~ 1/f: the logarithm branch of the closed form. */
    {
        const double f2[2] = {2.0, 50.0}, s2[2] = {0.25, 0.01};

        p = psd_of(f2, s2, 2);
        assert_rel(tf_psd_mean_square(p), 0.5 * log(25.0), 1e-12);
        tf_psd_free(p);
    }
    assert_int_equal(tf_psd_alloc(f, s, 1, &q, err), TF_EINPUT);
    assert_string_equal(err, "a PSD needs at least two points, got 1");
    {
        const double fb[2] = {1.0, 1.0}, sb[2] = {1.0, -1.0};

        assert_int_equal(tf_psd_alloc(fb, s, 2, &q, err), TF_EINPUT);
        assert_string_equal(err, "PSD point 2: 1 Hz is not above the previous 1 Hz");
        assert_int_equal(tf_psd_alloc(f, sb, 2, &q, err), TF_EINPUT);
        assert_string_equal(err, "PSD point 2 (1 Hz, -1) needs a frequency > 0 and a PSD > 0");
    }
}

/* One mass, m x'' + c x' + k x = F with a constant force PSD S0 over a
 * band so wide that the tails are known to first order: the integral of
 * |H|^2 over 0 < f < inf is 1/(4 k c), minus f_a/k^2 below f_a and
 * 1/(3 (2 pi)^4 m^2 f_b^3) above f_b. */
static void test_one_mass_white(void **state)
{
    static const char text[] = "mass a 7.3\nlink s a ground 5130 41.7\nforce a\noutput a\n";
    const double m = 7.3, c = 41.7, k = 5130.0, S0 = 2.9, fa = 1e-9, fb = 1e4;
    const double f[2] = {fa, fb}, s[2] = {S0, S0};
    tf_model *mo = parse_model(text);
    size_t out = 0;
    tf_ss *ss = NULL;
    tf_lti *sys = NULL;
    tf_psd *p = psd_of(f, s, 2);
    char err[TF_ERRLEN] = "";
    double ms, want;

    (void)state;
    assert_int_equal(tf_ss_build(mo, &out, 1, &ss, err), TF_OK);
    assert_int_equal(tf_lti_from_ss(ss, TF_DISP, &sys, err), TF_OK);
    assert_int_equal(tf_spectrum_lti_ms(p, sys, &ms, err), TF_OK);
    want = S0 * (1.0 / (4.0 * k * c) - fa / (k * k) -
                 1.0 / (3.0 * pow(2.0 * M_PI, 4.0) * m * m * fb * fb * fb));
    assert_rel(ms, want, 1e-9);
    tf_psd_free(p);
    tf_lti_free(sys);
    tf_ss_free(ss);
    tf_model_free(mo);
}

/* The plant's displacement responses by the Hessenberg path, times -w^2
 * and the factored weighting: an evaluation independent of the series
 * system's LU. */
struct indep {
    tf_freqresp *w;
    size_t p;
};

static void indep_eval(struct indep *q, double f, double complex *h)
{
    double om = 2.0 * M_PI * f;
    double complex z[2], wk = tf_weighting_eval(TF_WEIGHT_K, f);
    char err[TF_ERRLEN] = "";
    size_t i;

    assert_int_equal(tf_freqresp_eval(q->w, om, z, err), TF_OK);
    for (i = 0; i < 2; i++) {
        h[i] = tf_freqresp_quantity(z[i], om, TF_ACC);
        h[2 + i] = h[i] * wk;
    }
}

/* Two masses on a cushion, the accelerations and their Wk forms under a
 * shaped test spectrum, against composite Simpson in ln f on 2^17 panels
 * a PSD segment. */
static void test_two_mass_simpson(void **state)
{
    static const char text[] = "mass seat 13.7\nmass body 51.3\n"
                               "link cushion seat ground 41300 612\n"
                               "link L seat body 88700 1390\nforce seat\n";
    const double f[4] = {0.5, 1.0, 20.0, 80.0}, s[4] = {1e-4, 0.0123, 0.0123, 3.7e-5};
    tf_model *mo = parse_model(text);
    size_t outs[2] = {0, 1}, seg, i, k;
    unsigned char which[2] = {1, 1};
    tf_ss *ss = NULL;
    tf_lti *acc = NULL, *wsys = NULL;
    tf_psd *p = psd_of(f, s, 4);
    struct indep q;
    char err[TF_ERRLEN] = "";
    double ms[4], want[4] = {0, 0, 0, 0};

    (void)state;
    assert_int_equal(tf_ss_build(mo, outs, 2, &ss, err), TF_OK);
    assert_int_equal(tf_lti_from_ss(ss, TF_ACC, &acc, err), TF_OK);
    assert_int_equal(tf_weighting_series(acc, TF_WEIGHT_K, which, &wsys, err), TF_OK);
    assert_int_equal(tf_spectrum_lti_ms(p, wsys, ms, err), TF_OK);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &q.w, err), TF_OK);
    q.p = 4;
    for (seg = 0; seg < 3; seg++) {
        const size_t np = (size_t)1 << 17;
        double a = log(f[seg]), b = log(f[seg + 1]), hstep = (b - a) / (double)np;

        for (i = 0; i <= np; i++) {
            double u = a + hstep * (double)i, fi = exp(u), wgt;
            double complex h[4];

            /* Inside the segment S is the segment's own power law (no
             * lookup at its ends). */
            double sv =
                s[seg] * pow(fi / f[seg], log(s[seg + 1] / s[seg]) / log(f[seg + 1] / f[seg]));

            wgt = (i == 0 || i == np) ? 1.0 : (i % 2 ? 4.0 : 2.0);
            indep_eval(&q, fi, h);
            for (k = 0; k < 4; k++)
                want[k] += wgt * hstep / 3.0 * cabs(h[k]) * cabs(h[k]) * sv * fi;
        }
    }
    for (k = 0; k < 4; k++)
        assert_rel(ms[k], want[k], INDEPENDENT_TOL);
    /* Wk weighs the body's response above 8 Hz down. */
    assert_true(ms[3] < ms[1]);
    {
        /* Response PSDs on a grid: |H|^2 S at the points, 0 outside. */
        const double fg[3] = {0.3, 5.3, 40.0};
        double out[12];
        tf_lti_freq *lf = NULL;
        double complex h[4];

        assert_int_equal(tf_lti_freq_alloc(wsys, &lf, err), TF_OK);
        assert_int_equal(tf_spectrum_response(p, tf_lti_freq_fn, lf, 4, fg, 3, out, err), TF_OK);
        for (k = 0; k < 4; k++)
            assert_true(out[k] == 0.0);
        for (i = 1; i < 3; i++) {
            indep_eval(&q, fg[i], h);
            for (k = 0; k < 4; k++)
                assert_rel(out[i * 4 + k], cabs(h[k]) * cabs(h[k]) * tf_psd_eval(p, fg[i]), 1e-9);
        }
        tf_lti_freq_free(lf);
    }
    tf_freqresp_free(q.w);
    tf_psd_free(p);
    tf_lti_free(wsys);
    tf_lti_free(acc);
    tf_ss_free(ss);
    tf_model_free(mo);
}

/* The shipped test spectrum: read from its file, its mean square by the
 * integrator (a pure gain) against the closed form, and its Wk-weighted
 * mean square against Simpson's rule on the factored weighting. */
static void test_shipped_psd(void **state)
{
    tf_series *spec = NULL;
    tf_psd *p = NULL;
    tf_lti *id = NULL, *wsys = NULL;
    char err[TF_ERRLEN] = "";
    double ms[2], want = 0.0;
    size_t seg, i;

    (void)state;
    assert_int_equal(
        tf_series_read(TFGEN_SRCDIR "/data/floor-test.psd", NULL, TF_SERIES_PSD, &spec, err),
        TF_OK);
    assert_int_equal(spec->n, 6);
    assert_int_equal(tf_psd_alloc(spec->x, spec->y, spec->n, &p, err), TF_OK);
    assert_int_equal(tf_lti_alloc(0, 1, &id, err), TF_OK);
    id->d[0] = 1.0;
    assert_int_equal(tf_weighting_series(id, TF_WEIGHT_K, NULL, &wsys, err), TF_OK);
    assert_int_equal(tf_spectrum_lti_ms(p, wsys, ms, err), TF_OK);
    assert_rel(ms[0], tf_psd_mean_square(p), 1e-10);
    for (seg = 0; seg + 1 < p->n; seg++) {
        const size_t np = (size_t)1 << 16;
        double a = log(p->f[seg]), b = log(p->f[seg + 1]), h = (b - a) / (double)np;

        for (i = 0; i <= np; i++) {
            double fi = exp(a + h * (double)i), w = cabs(tf_weighting_eval(TF_WEIGHT_K, fi));
            double sv = p->s[seg] * pow(fi / p->f[seg], p->alpha[seg]);

            want += ((i == 0 || i == np) ? 1.0 : (i % 2 ? 4.0 : 2.0)) * h / 3.0 * w * w * sv * fi;
        }
    }
    assert_rel(ms[1], want, INDEPENDENT_TOL);
    tf_lti_free(wsys);
    tf_lti_free(id);
    tf_psd_free(p);
    tf_series_free(spec);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_psd),
        cmocka_unit_test(test_one_mass_white),
        cmocka_unit_test(test_two_mass_simpson),
        cmocka_unit_test(test_shipped_psd),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
