/* test_specsparse.c: response spectra through the sparse solves against the dense path and closed
 * forms. */
#include "testutil.h"

#include "tfgen/channels.h"
#include "tfgen/drive.h"
#include "tfgen/freqresp.h"
#include "tfgen/lti.h"
#include "tfgen/spectrum.h"
#include "tfgen/ss.h"
#include "tfgen/weighting.h"

#include <float.h>
#include <stdlib.h>

/* The agreement asked of the two paths' mean squares and PSDs. */
#define PATHS_TOL 1e-9

/* The dense path's complex LU of the cascaded state space has a normwise
 * error, a few 1e-13 of a channel's largest PSD on the grid (measured on
 * these chains): far below it (a far mass at high frequency) its values
 * are its rounding, not the response, and only the sparse solve's
 * certified values are the response.  Cells are compared to PATHS_TOL
 * relative plus this much of their column's largest value. */
#define DENSE_FLOOR 1e-11

/* A branched chain of n masses in the manner of bench/branched.py (mass i
 * hangs from one of the four before it, log-uniform masses 0.2 to 20 kg and
 * springs 200 to 20000 N/m, dampers 0.1 to 20 N s/m, one link to ground,
 * n/25 cross links), from a fixed linear congruential sequence, then the
 * lines of tail.  The caller frees the text. */
/* The next number of a linear congruential sequence, uniform in [0, 1). */
static double rnd(unsigned long long *x)
{
    *x = *x * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*x >> 11) / 9007199254740992.0;
}

static double logu(unsigned long long *x, double lo, double hi)
{
    return lo * pow(hi / lo, rnd(x));
}

static char *branched(size_t n, unsigned seed, const char *tail)
{
    size_t cap = 200 * n + 4096, len = 0, i;
    char *t = malloc(cap);
    unsigned long long x = seed * 2862933555777941757ULL + 3037000493ULL;
    double k, c;

    assert_non_null(t);
    len += (size_t)snprintf(t + len, cap - len, "units si\n");
    for (i = 0; i < n; i++)
        len += (size_t)snprintf(t + len, cap - len, "mass m%zu %.6g\n", i, logu(&x, 0.2, 20.0));
    k = logu(&x, 200.0, 20000.0);
    c = 0.1 + 19.9 * rnd(&x);
    len += (size_t)snprintf(t + len, cap - len, "link g m0 ground %.6g %.6g\n", k, c);
    for (i = 1; i < n; i++) {
        size_t back = 1 + (size_t)(4.0 * rnd(&x)), j = i >= back ? i - back : 0;

        k = logu(&x, 200.0, 20000.0);
        c = 0.1 + 19.9 * rnd(&x);
        len +=
            (size_t)snprintf(t + len, cap - len, "link l%zu m%zu m%zu %.6g %.6g\n", i, j, i, k, c);
    }
    for (i = 0; i < n / 25; i++) {
        size_t a = 1 + (size_t)((double)(n - 1) * rnd(&x)), back = 2 + (size_t)(19.0 * rnd(&x));
        size_t b = a >= back ? a - back : 0;

        k = logu(&x, 200.0, 20000.0);
        c = 0.1 + 19.9 * rnd(&x);
        len +=
            (size_t)snprintf(t + len, cap - len, "link x%zu m%zu m%zu %.6g %.6g\n", i, b, a, k, c);
    }
    len += (size_t)snprintf(t + len, cap - len, "%s", tail);
    assert_true(len < cap);
    return t;
}

static tf_psd *floor_psd(void)
{
    /* data/floor-test.psd's shape, on other numbers. */
    static const double f[6] = {0.5, 1.0, 2.0, 5.0, 20.0, 80.0};
    static const double s[6] = {2.1e-4, 2.3e-3, 0.0197, 0.0183, 1.9e-3, 5.3e-5};
    tf_psd *p = NULL;
    char err[TF_ERRLEN] = "";

    assert_int_equal(tf_psd_alloc(f, s, 6, &p, err), TF_OK);
    return p;
}

/* The grid the tables are compared on: inside and around the PSD's range. */
#define NF 160

static void grid(double *f)
{
    char err[TF_ERRLEN] = "";

    assert_int_equal(tf_freqresp_grid(0.3, 100.0, NF, f, err), TF_OK);
}

/* Compares the sparse workspace ws with the dense channel system sys on
 * the mean squares and the PSD table. */
static void compare_paths(const tf_psd *psd, tf_spectrum_sparse *ws, const tf_lti *sys)
{
    size_t P = sys->p, i, k;
    double f[NF], *ds = malloc(NF * P * sizeof *ds), *ss = malloc(NF * P * sizeof *ss);
    double *dms = malloc(P * sizeof *dms), *sms = malloc(P * sizeof *sms);
    tf_lti_freq *fw = NULL;
    char err[TF_ERRLEN] = "";

    assert_true(ds && ss && dms && sms);
    assert_int_equal(tf_spectrum_sparse_channels(ws), P);
    grid(f);
    assert_int_equal(tf_lti_freq_alloc(sys, &fw, err), TF_OK);
    assert_int_equal(tf_spectrum_response(psd, tf_lti_freq_fn, fw, P, f, NF, ds, err), TF_OK);
    assert_int_equal(tf_spectrum_lti_ms(psd, sys, dms, err), TF_OK);
    if (tf_spectrum_response(psd, tf_spectrum_sparse_fn, ws, P, f, NF, ss, err) != TF_OK)
        print_error("sparse: %s\n", err);
    assert_int_equal(tf_spectrum_sparse_ms(psd, ws, sms, err), TF_OK);
    for (k = 0; k < P; k++) {
        double top = 0.0;

        assert_true(dms[k] > 0.0);
        assert_rel(sms[k], dms[k], PATHS_TOL);
        for (i = 0; i < NF; i++)
            top = fmax(top, ds[i * P + k]);
        for (i = 0; i < NF; i++) {
            double d = ds[i * P + k], s = ss[i * P + k];

            if (!(fabs(s - d) <= PATHS_TOL * d + DENSE_FLOOR * top)) {
                print_error("channel %zu at %.6g Hz: sparse %.17g, dense %.17g\n", k, f[i], s, d);
                fail();
            }
        }
    }
    tf_lti_freq_free(fw);
    free(ds);
    free(ss);
    free(dms);
    free(sms);
}

/* A force at masses: the model's sparse solve against the dense state
 * space, in every quantity, unweighted and through Wk. */
static void test_force_paths(void **state)
{
    static const size_t sizes[2] = {30, 45};
    static const tf_quantity qs[3] = {TF_DISP, TF_VEL, TF_ACC};
    tf_psd *psd = floor_psd();
    size_t t, qi, wi;

    (void)state;
    for (t = 0; t < 2; t++) {
        char tail[128];
        char *text;
        tf_model *m;
        size_t out[3] = {0, sizes[t] / 2, sizes[t] - 1};
        tf_ss *ss = NULL;
        char err[TF_ERRLEN] = "";

        snprintf(tail, sizeof tail, "force m0\n");
        text = branched(sizes[t], (unsigned)(7 + t), tail);
        m = parse_model(text);
        assert_int_equal(tf_ss_build(m, out, 3, &ss, err), TF_OK);
        /* Every quantity, weighted or not, on the smaller chain; the
         * acceleration through Wk on the larger. */
        for (qi = t ? 2 : 0; qi < 3; qi++)
            for (wi = t ? 1 : 0; wi < 2; wi++) {
                tf_weighting w = wi ? TF_WEIGHT_K : TF_WEIGHT_NONE;
                tf_lti *base = NULL, *sys = NULL;
                tf_spectrum_sparse *ws = NULL;
                size_t nch = 0;

                /* Weighting a displacement is not what ISO 2631-1 does, but
                 * the product is the same on both paths. */
                assert_int_equal(tf_lti_from_ss(ss, qs[qi], &base, err), TF_OK);
                assert_int_equal(tf_channels_build(base, 0, w, &sys, &nch, err), TF_OK);
                assert_int_equal(nch, 3);
                assert_int_equal(tf_spectrum_sparse_alloc(m, out, 3, ss, qs[qi], w, &ws, err),
                                 TF_OK);
                compare_paths(psd, ws, sys);
                tf_spectrum_sparse_free(ws);
                tf_lti_free(sys);
                tf_lti_free(base);
            }
        tf_ss_free(ss);
        tf_model_free(m);
        free(text);
    }
    tf_psd_free(psd);
}

/* Drives: a motion of the frame and of a mass, and a force measured as
 * relative motions, link forces and the reaction, against the drive's dense
 * state space (tf_drive_lti), with the input's own channel first. */
static void test_drive_paths(void **state)
{
    static const struct {
        size_t n;
        const char *tail;
        tf_quantity q;
        int weighted;
    } cases[] = {
        {30, "motion ground\noutput m0 m15 m29 rel:m15:m0\n", TF_ACC, 1},
        {30, "motion ground\noutput m0 m29 rel:m29:ground\n", TF_DISP, 0},
        {40, "motion m10\noutput m0 m20 m39\n", TF_ACC, 1},
        {30, "force m0\noutput link:l10 reaction rel:m25:m3\n", TF_VEL, 0},
    };
    tf_psd *psd = floor_psd();
    size_t t;

    (void)state;
    for (t = 0; t < sizeof cases / sizeof cases[0]; t++) {
        char *text = branched(cases[t].n, (unsigned)(11 + t), cases[t].tail);
        tf_model *m = parse_model(text);
        tf_drive *d = NULL;
        tf_lti *base = NULL, *sys = NULL;
        tf_spectrum_sparse *ws = NULL;
        tf_weighting w = cases[t].weighted ? TF_WEIGHT_K : TF_WEIGHT_NONE;
        size_t nch = 0;
        char err[TF_ERRLEN] = "";

        if (tf_drive_build(m, m->output, m->n_output, &d, err) != TF_OK)
            print_error("tf_drive_build: %s\n", err);
        assert_non_null(d);
        assert_int_equal(tf_drive_lti(d, cases[t].q, &base, err), TF_OK);
        assert_int_equal(tf_channels_build(base, d->motion, w, &sys, &nch, err), TF_OK);
        assert_int_equal(tf_spectrum_sparse_alloc_drive(d, cases[t].q, w, &ws, err), TF_OK);
        compare_paths(psd, ws, sys);
        tf_spectrum_sparse_free(ws);
        tf_lti_free(sys);
        tf_lti_free(base);
        tf_drive_free(d);
        tf_model_free(m);
        free(text);
    }
    tf_psd_free(psd);
}

/* One mass under a force of constant PSD S0 (N^2/Hz, one-sided, per Hz as
 * tfgen defines S) on [f_a, f_b], through the sparse solve.  With H(jw) =
 * 1/(k - m w^2 + j c w), the integral of |H|^2 dw over (0, inf) is
 * pi/(2 k c), so over f in Hz (dw = 2 pi df) the mean square is S0/(4 k c);
 * the band leaves out f_a/k^2 below f_a (|H| = 1/k there to first order)
 * and 1/(3 (2 pi)^4 m^2 f_b^3) above f_b (|H| = 1/(m w^2)).  The velocity's
 * integral of |jw H|^2 dw is pi/(2 m c), S0/(4 m c) per Hz, less
 * (2 pi)^2 f_a^3/(3 k^2) and 1/((2 pi)^2 m^2 f_b). */
static void test_one_mass_closed_form(void **state)
{
    static const char text[] = "mass a 7.31\nlink s a ground 5137 41.3\nforce a\noutput a\n";
    const double m = 7.31, c = 41.3, k = 5137.0, S0 = 2.93, fa = 1e-6, fb = 1e5;
    const double f[2] = {fa, fb}, s[2] = {S0, S0}, tp = 2.0 * M_PI;
    tf_model *mo = parse_model(text);
    size_t out = 0;
    tf_ss *ss = NULL;
    tf_psd *p = NULL;
    tf_spectrum_sparse *ws = NULL;
    char err[TF_ERRLEN] = "";
    double ms, want;

    (void)state;
    assert_int_equal(tf_psd_alloc(f, s, 2, &p, err), TF_OK);
    assert_int_equal(tf_ss_build(mo, &out, 1, &ss, err), TF_OK);
    assert_int_equal(tf_spectrum_sparse_alloc(mo, &out, 1, ss, TF_DISP, TF_WEIGHT_NONE, &ws, err),
                     TF_OK);
    assert_int_equal(tf_spectrum_sparse_ms(p, ws, &ms, err), TF_OK);
    want = S0 *
           (1.0 / (4.0 * k * c) - fa / (k * k) - 1.0 / (3.0 * pow(tp, 4.0) * m * m * fb * fb * fb));
    assert_rel(ms, want, 1e-9);
    tf_spectrum_sparse_free(ws);
    assert_int_equal(tf_spectrum_sparse_alloc(mo, &out, 1, ss, TF_VEL, TF_WEIGHT_NONE, &ws, err),
                     TF_OK);
    assert_int_equal(tf_spectrum_sparse_ms(p, ws, &ms, err), TF_OK);
    want = S0 * (1.0 / (4.0 * m * c) - tp * tp * fa * fa * fa / (3.0 * k * k) -
                 1.0 / (tp * tp * m * m * fb));
    assert_rel(ms, want, 1e-9);
    assert_int_equal(tf_spectrum_sparse_tiny(ws, 0, NULL), 0);
    tf_spectrum_sparse_free(ws);
    tf_psd_free(p);
    tf_ss_free(ss);
    tf_model_free(mo);
}

/*
 * A soft, lightly damped chain of 56 masses driven at m0 under a PSD up to
 * 1000 Hz: each link passes about |k + jwc|/(m w^2), 8e-7 at 250 Hz and
 * 2e-7 at 1000 Hz, so the far end's response falls below 1e-308 from
 * below 250 Hz (1e-335 there, 1e-370 at the top), and is 1e-80 at 1 Hz.
 * Those values are 0, counted, and its PSD cells at the top exactly 0;
 * the mean squares, made at the resonances below 0.3 Hz, agree with the
 * dense path's, whose values up there are its rounding (of no weight).
 */
static void test_tiny_far_end(void **state)
{
    size_t n = 56, cap = 64 * 64 + 256, len = 0, i, out[2] = {0, 55};
    char *text = malloc(cap);
    const double fp[3] = {0.02, 1.0, 1000.0}, sp[3] = {0.37, 0.37, 0.0041};
    double f[4] = {0.1, 1.0, 250.0, 1000.0}, tab[8], ms[2], dms[2], f0 = 0.0;
    tf_model *m;
    tf_ss *ss = NULL;
    tf_lti *base = NULL;
    tf_psd *p = NULL;
    tf_spectrum_sparse *ws = NULL;
    char err[TF_ERRLEN] = "";

    (void)state;
    assert_non_null(text);
    len += (size_t)snprintf(text + len, cap - len, "units si\n");
    for (i = 0; i < n; i++)
        len += (size_t)snprintf(text + len, cap - len, "mass m%zu 1.13\n", i);
    len += (size_t)snprintf(text + len, cap - len, "link g m0 ground 1.07 0.0013\n");
    for (i = 1; i < n; i++)
        len += (size_t)snprintf(text + len, cap - len, "link l%zu m%zu m%zu 1.07 0.0013\n", i,
                                i - 1, i);
    len += (size_t)snprintf(text + len, cap - len, "force m0\n");
    assert_true(len < cap);
    m = parse_model(text);
    assert_int_equal(tf_psd_alloc(fp, sp, 3, &p, err), TF_OK);
    assert_int_equal(tf_ss_build(m, out, 2, &ss, err), TF_OK);
    assert_int_equal(tf_spectrum_sparse_alloc(m, out, 2, ss, TF_ACC, TF_WEIGHT_NONE, &ws, err),
                     TF_OK);
    assert_int_equal(tf_spectrum_response(p, tf_spectrum_sparse_fn, ws, 2, f, 4, tab, err), TF_OK);
    assert_true(tab[1] > 0.0 && tab[0] > 0.0 && tab[6] > 0.0);
    assert_true(tab[5] == 0.0 && tab[7] == 0.0);
    assert_true(tf_spectrum_sparse_tiny(ws, 1, &f0) >= 2);
    assert_true(f0 > 1.0 && f0 <= 250.0);
    assert_int_equal(tf_spectrum_sparse_tiny(ws, 0, NULL), 0);
    assert_int_equal(tf_spectrum_sparse_ms(p, ws, ms, err), TF_OK);
    assert_int_equal(tf_lti_from_ss(ss, TF_ACC, &base, err), TF_OK);
    assert_int_equal(tf_spectrum_lti_ms(p, base, dms, err), TF_OK);
    assert_rel(ms[0], dms[0], PATHS_TOL);
    assert_rel(ms[1], dms[1], PATHS_TOL);
    tf_lti_free(base);
    tf_spectrum_sparse_free(ws);
    tf_psd_free(p);
    tf_ss_free(ss);
    tf_model_free(m);
    free(text);
}

/* The error paths: an undamped mass at its resonance cannot be certified
 * (a pole on the axis) and its mean square is infinite, a drive without its dense state space has
 * no poles, and an unknown weighting. */
static void test_errors(void **state)
{
    static const char text[] = "mass a 2.71\nlink s a ground 1830 0\nforce a\noutput a\n";
    static const char chain[] = "units si\nmass a 1.3\nmass b 2.9\nlink g a ground 700 3.1\n"
                                "link l a b 530 1.7\nmotion ground\noutput a b\n";
    tf_model *m = parse_model(text), *mc = parse_model(chain);
    size_t out = 0;
    tf_ss *ss = NULL;
    tf_drive *d = NULL;
    tf_spectrum_sparse *ws = NULL;
    double complex h[2];
    char err[TF_ERRLEN] = "";

    (void)state;
    assert_int_equal(tf_ss_build(m, &out, 1, &ss, err), TF_OK);
    assert_int_equal(tf_spectrum_sparse_alloc(m, &out, 1, ss, TF_DISP, (tf_weighting)99, &ws, err),
                     TF_EINPUT);
    assert_null(ws);
    assert_string_equal(err, "unknown weighting 99");
    assert_int_equal(tf_spectrum_sparse_alloc(m, &out, 1, ss, TF_DISP, TF_WEIGHT_NONE, &ws, err),
                     TF_OK);
    assert_int_equal(tf_spectrum_sparse_fn(ws, sqrt(1830.0 / 2.71) / (2.0 * M_PI), h, err),
                     TF_ENUMERIC);
    assert_non_null(strstr(err, "rad/s"));
    assert_int_equal(tf_spectrum_sparse_fn(ws, 1.0, h, err), TF_OK);
    assert_rel(cabs(h[0]), 1.0 / fabs(1830.0 - 2.71 * 4.0 * M_PI * M_PI), 1e-14);
    /* Its mean square over a band holding the resonance (4.136 Hz) is
     * infinite: refused before any evaluation, on both paths; a band
     * beside it is finite. */
    {
        const double fb[2] = {1.3, 7.9}, sb[2] = {0.61, 0.61}, fc[2] = {5.2, 7.9};
        tf_psd *p = NULL;
        tf_lti *sys = NULL;
        double ms = 0.0;

        assert_int_equal(tf_psd_alloc(fb, sb, 2, &p, err), TF_OK);
        assert_int_equal(tf_spectrum_sparse_ms(p, ws, &ms, err), TF_EINPUT);
        assert_string_equal(err, "an undamped mode at 4.13581 Hz, inside the spectrum's 1.3 to 7.9 "
                                 "Hz: its response PSD is not integrable, the r.m.s. infinite (a "
                                 "damper in the mode's links makes it finite)");
        assert_int_equal(tf_lti_from_ss(ss, TF_DISP, &sys, err), TF_OK);
        assert_int_equal(tf_spectrum_lti_ms(p, sys, &ms, err), TF_EINPUT);
        assert_non_null(strstr(err, "an undamped mode at 4.13581 Hz"));
        tf_psd_free(p);
        assert_int_equal(tf_psd_alloc(fc, sb, 2, &p, err), TF_OK);
        assert_int_equal(tf_spectrum_sparse_ms(p, ws, &ms, err), TF_OK);
        assert_true(ms > 0.0);
        tf_psd_free(p);
        tf_lti_free(sys);
    }
    tf_spectrum_sparse_free(ws);
    assert_int_equal(tf_drive_build_sparse(mc, mc->output, mc->n_output, &d, err), TF_OK);
    assert_int_equal(tf_spectrum_sparse_alloc_drive(d, TF_ACC, TF_WEIGHT_K, &ws, err), TF_EINPUT);
    assert_null(ws);
    assert_string_equal(err, "the response spectra of a drive need its poles, from the dense state "
                             "space that a model of 2 masses does not have");
    tf_spectrum_sparse_free(NULL);
    tf_drive_free(d);
    tf_ss_free(ss);
    tf_model_free(m);
    tf_model_free(mc);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_force_paths),
        cmocka_unit_test(test_drive_paths),
        cmocka_unit_test(test_one_mass_closed_form),
        cmocka_unit_test(test_tiny_far_end),
        cmocka_unit_test(test_errors),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
