/* test_weighting.c: ISO 2631-1 weightings: state space against the factored form and the tables. */
#include "testutil.h"

#include "tfgen/freqresp.h"
#include "tfgen/lti.h"
#include "tfgen/ss.h"
#include "tfgen/weighting.h"

#include <stdlib.h>

/* The state space and the factored form are two evaluations of one
 * rational function; a dense LU of an 8 x 8 system with entries from 0.5
 * to 630 rad/s loses a few digits at most. */
#define TWO_FORMS_TOL 1e-12

/* ISO 8041-1:2017 Annex B, Tables B.1-B.8 (design goals): the weighting
 * factor |W| at the true one-third-octave centres 10^(n/10) Hz, printed to
 * 4 significant figures.  Transcribed from the ISO 8041-1 tables of the
 * phonometry project (tests/reference_data, ISO8041_1_ANNEX_B_FACTORS),
 * which checks them against the printed dB column row by row.  Printed
 * trailing zeros were dropped there (1.0 is 1.000). */
struct band {
    int n;
    double factor;
};

static const struct band annex_wb[] = {
    {-10, 0.02494}, {-9, 0.03941}, {-8, 0.06198}, {-7, 0.09645}, {-6, 0.1464}, {-5, 0.2113},
    {-4, 0.28},     {-3, 0.3347},  {-2, 0.3666},  {-1, 0.3808},  {0, 0.3853},  {1, 0.3864},
    {2, 0.3916},    {3, 0.4168},   {4, 0.496},    {5, 0.6653},   {6, 0.885},   {7, 1.026},
    {8, 1.054},     {9, 1.026},    {10, 0.9745},  {11, 0.9042},  {12, 0.8144}, {13, 0.7088},
    {14, 0.5973},   {15, 0.4906},  {16, 0.395},   {17, 0.3118},  {18, 0.2389}, {19, 0.1734},
    {20, 0.1154},   {21, 0.06929}, {22, 0.03818}, {23, 0.01999}, {24, 0.0102}, {25, 0.005154},
    {26, 0.002591}};
static const struct band annex_wc[] = {
    {-10, 0.06238}, {-9, 0.09858}, {-8, 0.1551},  {-7, 0.2415},   {-6, 0.3669},   {-5, 0.5302},
    {-4, 0.7042},   {-3, 0.8442},  {-2, 0.9292},  {-1, 0.9716},   {0, 0.991},     {1, 1.0},
    {2, 1.006},     {3, 1.012},    {4, 1.017},    {5, 1.023},     {6, 1.024},     {7, 1.013},
    {8, 0.9739},    {9, 0.8941},   {10, 0.7762},  {11, 0.6425},   {12, 0.5166},   {13, 0.4098},
    {14, 0.3236},   {15, 0.2549},  {16, 0.2002},  {17, 0.1557},   {18, 0.1182},   {19, 0.08538},
    {20, 0.05665},  {21, 0.03394}, {22, 0.01868}, {23, 0.009772}, {24, 0.004987}, {25, 0.002518},
    {26, 0.001266}};
static const struct band annex_wd[] = {
    {-10, 0.06242}, {-9, 0.09867},  {-8, 0.1553},   {-7, 0.242},    {-6, 0.3682},   {-5, 0.533},
    {-4, 0.7097},   {-3, 0.854},    {-2, 0.9443},   {-1, 0.9914},   {0, 1.011},     {1, 1.007},
    {2, 0.9707},    {3, 0.8913},    {4, 0.7733},    {5, 0.6398},    {6, 0.5143},    {7, 0.4081},
    {8, 0.3226},    {9, 0.255},     {10, 0.2017},   {11, 0.1597},   {12, 0.1266},   {13, 0.1004},
    {14, 0.07958},  {15, 0.06299},  {16, 0.04965},  {17, 0.03872},  {18, 0.02946},  {19, 0.0213},
    {20, 0.01414},  {21, 0.008478}, {22, 0.004668}, {23, 0.002442}, {24, 0.001246}, {25, 0.0006293},
    {26, 0.0003164}};
static const struct band annex_we[] = {
    {-10, 0.06252},  {-9, 0.09893},  {-8, 0.156},    {-7, 0.2435},   {-6, 0.3715},
    {-5, 0.5394},    {-4, 0.7198},   {-3, 0.8635},   {-2, 0.9389},   {-1, 0.9423},
    {0, 0.8798},     {1, 0.7683},    {2, 0.6372},    {3, 0.5127},    {4, 0.407},
    {5, 0.3218},     {6, 0.2543},    {7, 0.2012},    {8, 0.1594},    {9, 0.1263},
    {10, 0.1002},    {11, 0.07954},  {12, 0.06314},  {13, 0.05011},  {14, 0.03975},
    {15, 0.03147},   {16, 0.02481},  {17, 0.01935},  {18, 0.01473},  {19, 0.01065},
    {20, 0.007071},  {21, 0.004239}, {22, 0.002334}, {23, 0.001221}, {24, 0.0006232},
    {25, 0.0003147}, {26, 0.0001582}};
static const struct band annex_wf[] = {
    {-17, 0.02407}, {-16, 0.03803}, {-15, 0.06021}, {-14, 0.09619}, {-13, 0.1575}, {-12, 0.2675},
    {-11, 0.4537},  {-10, 0.6951},  {-9, 0.9},      {-8, 1.004},    {-7, 0.9928},  {-6, 0.8501},
    {-5, 0.6149},   {-4, 0.3884},   {-3, 0.2225},   {-2, 0.1157},   {-1, 0.05434}, {0, 0.02352},
    {1, 0.009705},  {2, 0.003916},  {3, 0.001566}};
static const struct band annex_wj[] = {
    {-10, 0.03099}, {-9, 0.04897}, {-8, 0.07703}, {-7, 0.1199}, {-6, 0.1821}, {-5, 0.263},
    {-4, 0.3489},   {-3, 0.4176},  {-2, 0.4585},  {-1, 0.4776}, {0, 0.4844},  {1, 0.4851},
    {2, 0.4832},    {3, 0.4819},   {4, 0.4889},   {5, 0.5246},  {6, 0.6251},  {7, 0.7948},
    {8, 0.947},     {9, 1.016},    {10, 1.03},    {11, 1.026},  {12, 1.019},  {13, 1.012},
    {14, 1.006},    {15, 1.0},     {16, 0.9911},  {17, 0.972},  {18, 0.9304}, {19, 0.8465},
    {20, 0.7075},   {21, 0.5338},  {22, 0.37},    {23, 0.2437}, {24, 0.1565}, {25, 0.09951},
    {26, 0.06297}};
static const struct band annex_wk[] = {
    {-10, 0.03121}, {-9, 0.04931}, {-8, 0.07756}, {-7, 0.1207},  {-6, 0.1832},   {-5, 0.2644},
    {-4, 0.3504},   {-3, 0.4188},  {-2, 0.4588},  {-1, 0.4767},  {0, 0.4825},    {1, 0.4846},
    {2, 0.4935},    {3, 0.5308},   {4, 0.6335},   {5, 0.8071},   {6, 0.9648},    {7, 1.039},
    {8, 1.054},     {9, 1.037},    {10, 0.9884},  {11, 0.8989},  {12, 0.7743},   {13, 0.6373},
    {14, 0.5103},   {15, 0.4031},  {16, 0.316},   {17, 0.2451},  {18, 0.1857},   {19, 0.1339},
    {20, 0.08873},  {21, 0.05311}, {22, 0.02922}, {23, 0.01528}, {24, 0.007795}, {25, 0.003935},
    {26, 0.001978}};

#define BANDS(x) x, sizeof x / sizeof x[0]

/* Half a unit in the 4th significant figure of v: the printed rounding. */
static double half_unit4(double v)
{
    return 0.5 * pow(10.0, floor(log10(v)) - 3.0);
}

static void check_annex(tf_weighting w, const struct band *b, size_t nb)
{
    size_t i;

    for (i = 0; i < nb; i++) {
        double f = pow(10.0, b[i].n / 10.0);
        double got = cabs(tf_weighting_eval(w, f));

        /* 1e-9 of slack for the binary representation of the printed value. */
        if (!(fabs(got - b[i].factor) <= half_unit4(b[i].factor) * (1.0 + 1e-9))) {
            print_error("%s n = %d (%.6g Hz): |W| = %.6f, printed %.4g\n", tf_weighting_name(w),
                        b[i].n, f, got, b[i].factor);
            fail();
        }
    }
}

static void test_annex_b(void **state)
{
    (void)state;
    check_annex(TF_WEIGHT_B, BANDS(annex_wb));
    check_annex(TF_WEIGHT_C, BANDS(annex_wc));
    check_annex(TF_WEIGHT_D, BANDS(annex_wd));
    check_annex(TF_WEIGHT_E, BANDS(annex_we));
    check_annex(TF_WEIGHT_F, BANDS(annex_wf));
    check_annex(TF_WEIGHT_J, BANDS(annex_wj));
    check_annex(TF_WEIGHT_K, BANDS(annex_wk));
}

/* ISO 2631-1:1997 Table 3, Wk, weighting factor x 1000 at the nominal band
 * frequencies (the standard tabulates there, not at 10^(n/10): at 4 Hz the
 * nominal gives 0.9672, printed 967, the true centre 3.98 Hz 0.9648).
 * Taken from a transcription of Table 3 in public code (TABLE_WK of an
 * ISO 2631-1 comfort script).  Eight of the nine agree to the printed
 * rounding (half a unit); at 16 Hz the exact filter gives 768.70 and the
 * 1997 table prints 768, so this older table is held to one unit, while
 * ISO 8041-1's Annex B above, which supersedes it, matches to every printed
 * digit. */
static void test_iso2631_table3(void **state)
{
    static const double f[] = {1.0, 2.0, 4.0, 5.0, 6.3, 8.0, 10.0, 16.0, 31.5};
    static const double v[] = {482, 531, 967, 1039, 1054, 1036, 988, 768, 405};
    size_t i;

    (void)state;
    for (i = 0; i < sizeof f / sizeof f[0]; i++)
        assert_abs(1000.0 * cabs(tf_weighting_eval(TF_WEIGHT_K, f[i])), v[i],
                   f[i] == 16.0 ? 1.0 : 0.5);
    /* The principal band: Wk is within 5 % of 1 from 4.5 to 8.5 Hz. */
    for (i = 0; i <= 40; i++)
        assert_abs(cabs(tf_weighting_eval(TF_WEIGHT_K, 4.5 + 0.1 * (double)i)), 1.0, 0.06);
}

/* The state space of every weighting against its factored form. */
static void test_state_space(void **state)
{
    unsigned wi;

    (void)state;
    for (wi = 0; wi < TF_WEIGHTING_COUNT; wi++) {
        tf_weighting w = (tf_weighting)wi;
        tf_lti *s = NULL;
        tf_lti_freq *fr = NULL;
        char err[TF_ERRLEN] = "";
        int k;

        assert_int_equal(tf_weighting_ss(w, &s, err), TF_OK);
        assert_int_equal(s->n, tf_weighting_order(w));
        assert_int_equal(s->p, 1);
        assert_int_equal(tf_lti_freq_alloc(s, &fr, err), TF_OK);
        /* 0.003 Hz to 3 kHz, 12 points a decade, off the round frequencies. */
        for (k = 0; k <= 72; k++) {
            double f = 0.003 * pow(10.0, k / 12.0) * 1.0137;
            double complex h, want = tf_weighting_eval(w, f);

            assert_int_equal(tf_lti_freq_eval(fr, CMPLX(0.0, 2.0 * M_PI * f), &h, err), TF_OK);
            assert_crel(h, want, TWO_FORMS_TOL);
        }
        tf_lti_freq_free(fr);
        tf_lti_free(s);
    }
    assert_int_equal(tf_weighting_order(TF_WEIGHT_K), 8);
    assert_int_equal(tf_weighting_order(TF_WEIGHT_D), 6);
    assert_int_equal(tf_weighting_order(TF_WEIGHT_J), 6);
    assert_int_equal(tf_weighting_order(TF_WEIGHT_F), 8);
    assert_int_equal(tf_weighting_order(TF_WEIGHT_NONE), 0);
}

/* Wb's gain and Wf's missing zero are where the factors differ most. */
static void test_asymptotes(void **state)
{
    (void)state;
    /* Wk between the upward step and the a-v transition, far from the band
     * edges: |H_s| -> 1 above f6 and H_t -> 1 below f3, so |W| near 1. */
    assert_rel(cabs(tf_weighting_eval(TF_WEIGHT_B, 1e-4)) /
                   cabs(tf_weighting_eval(TF_WEIGHT_K, 1e-4)),
               1.024 * (2.5 / 4.0) * (2.5 / 4.0) / ((2.37 / 3.35) * (2.37 / 3.35)), 1e-6);
    /* Wf falls as f^-4 at high frequency (low pass f2 and the f4 pole pair
     * with no zero, over the step's unit gain): ratio of a decade 1e-4. */
    assert_rel(cabs(tf_weighting_eval(TF_WEIGHT_F, 1000.0)) /
                   cabs(tf_weighting_eval(TF_WEIGHT_F, 100.0)),
               1e-4, 1e-3);
    assert_rel(creal(tf_weighting_eval(TF_WEIGHT_NONE, 3.3)), 1.0, 0.0);
}

static void test_parse(void **state)
{
    tf_weighting w = TF_WEIGHT_NONE;
    char err[TF_ERRLEN] = "";

    (void)state;
    assert_int_equal(tf_weighting_parse("Wk", &w, err), TF_OK);
    assert_int_equal(w, TF_WEIGHT_K);
    assert_int_equal(tf_weighting_parse("wd", &w, err), TF_OK);
    assert_int_equal(w, TF_WEIGHT_D);
    assert_int_equal(tf_weighting_parse("none", &w, err), TF_OK);
    assert_int_equal(w, TF_WEIGHT_NONE);
    assert_int_equal(tf_weighting_parse("Wz", &w, err), TF_EINPUT);
    assert_non_null(strstr(err, "unknown weighting 'Wz'"));
    assert_string_equal(tf_weighting_name(TF_WEIGHT_F), "Wf");
}

/* Two masses on the cushion, force on the seat: the weighted acceleration
 * of each mass from the series connection against W(f) times -w^2 times
 * the Hessenberg displacement response of freqresp.c. */
static void test_series(void **state)
{
    static const char text[] = "mass seat 13.7\n"
                               "mass body 51.3\n"
                               "link cushion seat ground 41300 612\n"
                               "link L seat body 88700 1390\n"
                               "force seat\n"
                               "output seat body\n";
    tf_model *m = parse_model(text);
    size_t outs[2] = {0, 1};
    tf_ss *ss = NULL;
    tf_lti *acc = NULL, *wsys = NULL;
    tf_lti_freq *fr = NULL;
    tf_freqresp *hw = NULL;
    unsigned char which[2] = {1, 1};
    char err[TF_ERRLEN] = "";
    int k;

    (void)state;
    assert_int_equal(tf_ss_build(m, outs, 2, &ss, err), TF_OK);
    assert_int_equal(tf_lti_from_ss(ss, TF_ACC, &acc, err), TF_OK);
    /* The forced mass's acceleration has the feedthrough 1/m. */
    assert_rel(acc->d[0], 1.0 / 13.7, 1e-15);
    assert_true(acc->d[1] == 0.0);
    assert_int_equal(tf_weighting_series(acc, TF_WEIGHT_K, which, &wsys, err), TF_OK);
    assert_int_equal(wsys->p, 4);
    assert_int_equal(wsys->n, 4 + 2 * 8);
    assert_int_equal(tf_lti_freq_alloc(wsys, &fr, err), TF_OK);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hw, err), TF_OK);
    for (k = 0; k <= 40; k++) {
        double f = 0.05 * pow(10.0, k / 10.0) * 1.031, om = 2.0 * M_PI * f;
        double complex h[4], z[2];
        int i;

        assert_int_equal(tf_lti_freq_eval(fr, CMPLX(0.0, om), h, err), TF_OK);
        assert_int_equal(tf_freqresp_eval(hw, om, z, err), TF_OK);
        for (i = 0; i < 2; i++) {
            double complex a = tf_freqresp_quantity(z[i], om, TF_ACC);

            /* The dense LU of the 20-state series system loses digits where
             * the weighted response is 1e-8 of its peak (0.05 Hz): 2e-10. */
            assert_crel(h[i], a, 1e-9);
            assert_crel(h[2 + i], a * tf_weighting_eval(TF_WEIGHT_K, f), 1e-9);
        }
    }
    /* Only the second output weighted: one filter, three outputs. */
    which[0] = 0;
    tf_lti_free(wsys);
    assert_int_equal(tf_weighting_series(acc, TF_WEIGHT_D, which, &wsys, err), TF_OK);
    assert_int_equal(wsys->p, 3);
    assert_int_equal(wsys->n, 4 + 6);
    which[1] = 0;
    tf_lti_free(wsys);
    /* None selected: the system unchanged. */
    assert_int_equal(tf_weighting_series(acc, TF_WEIGHT_D, which, &wsys, err), TF_OK);
    assert_int_equal(wsys->p, 2);
    assert_int_equal(wsys->n, 4);
    tf_freqresp_free(hw);
    tf_lti_freq_free(fr);
    tf_lti_free(wsys);
    tf_lti_free(acc);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* tf_lti_from_ss's velocity against jw times the Hessenberg displacement,
 * its refusal of a row with a feedthrough, a pole hit exactly, and the
 * poles of a known 2 x 2. */
static void test_lti(void **state)
{
    static const char text[] = "mass a 7.3\nlink s a ground 5130 41.7\nforce a\noutput a\n";
    tf_model *m = parse_model(text);
    size_t out = 0;
    tf_ss *ss = NULL, fake;
    tf_lti *vel = NULL, *g = NULL;
    tf_lti_freq *fr = NULL;
    tf_freqresp *hw = NULL;
    char err[TF_ERRLEN] = "";
    double a2[4] = {0.0, -5130.0 / 7.3, 1.0, -41.7 / 7.3}, b2[2] = {0.0, 1.0}, c2[2] = {1.0, 1.0};
    double complex h, z, poles[2];

    (void)state;
    assert_int_equal(tf_ss_build(m, &out, 1, &ss, err), TF_OK);
    assert_int_equal(tf_lti_from_ss(ss, TF_VEL, &vel, err), TF_OK);
    assert_true(vel->d[0] == 0.0);
    assert_int_equal(tf_lti_freq_alloc(vel, &fr, err), TF_OK);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hw, err), TF_OK);
    assert_int_equal(tf_lti_freq_eval(fr, CMPLX(0.0, 2.0 * M_PI * 3.7), &h, err), TF_OK);
    assert_int_equal(tf_freqresp_eval(hw, 2.0 * M_PI * 3.7, &z, err), TF_OK);
    assert_crel(h, tf_freqresp_quantity(z, 2.0 * M_PI * 3.7, TF_VEL), 1e-12);
    /* A row that sees the input directly cannot be differentiated. */
    fake = *ss;
    fake.n = 2;
    fake.p = 1;
    fake.a = a2;
    fake.b = b2;
    fake.c = c2;
    assert_int_equal(tf_lti_from_ss(&fake, TF_ACC, &g, err), TF_EINPUT);
    assert_string_equal(err, "output 1 has a feedthrough term, so its acceleration is not a "
                             "state-space output");
    /* x' = -2 x + u at s = -2. */
    tf_lti_freq_free(fr);
    assert_int_equal(tf_lti_alloc(1, 1, &g, err), TF_OK);
    g->a[0] = -2.0;
    g->b[0] = 1.0;
    g->c[0] = 1.0;
    assert_int_equal(tf_lti_freq_alloc(g, &fr, err), TF_OK);
    assert_int_equal(tf_lti_freq_eval(fr, CMPLX(-2.0, 0.0), &h, err), TF_ENUMERIC);
    assert_int_equal(tf_lti_freq_eval(fr, CMPLX(0.0, 3.0), &h, err), TF_OK);
    assert_crel(h, 1.0 / CMPLX(2.0, 3.0), 1e-15);
    tf_lti_free(g);
    /* The one mass's poles: -c/2m +/- j sqrt(k/m - (c/2m)^2). */
    assert_int_equal(tf_lti_poles(vel, poles, err), TF_OK);
    {
        double sig = 41.7 / (2.0 * 7.3), wd = sqrt(5130.0 / 7.3 - sig * sig);

        assert_rel(creal(poles[0]), -sig, 1e-12);
        assert_rel(fabs(cimag(poles[0])), wd, 1e-12);
        assert_rel(cimag(poles[0]), -cimag(poles[1]), 1e-15);
    }
    tf_freqresp_free(hw);
    tf_lti_freq_free(fr);
    tf_lti_free(vel);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* d ln W / d ln s against a central difference of ln W in ln f (step
 * 1e-5: truncation 1e-10 relative, rounding 1e-11), for every weighting
 * from 0.01 Hz to 1 kHz. */
/* The gain in dB beyond a double's range of |W| (below 1e-308, or the
 * factored product overflowing on the way), against 40-digit values of
 * tests/mp_signal.py ("curve"); 20 log10 cabs gave -inf or NaN there. */
static void test_db_extreme(void **state)
{
    static const struct {
        tf_weighting w;
        double f, db;
    } cases[] = {
        {TF_WEIGHT_K, 1e-200, -7990.09425809418815056},
        {TF_WEIGHT_K, 3.7e-160, -6367.36618913150835069},
        {TF_WEIGHT_K, 2.9e170, -10125.8056796137762370},
        {TF_WEIGHT_K, 1e300, -17898.0617997398388717},
        {TF_WEIGHT_F, 1e100, -8032.10877767497522741},
    };
    size_t i;

    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++)
        assert_rel(tf_weighting_db(cases[i].w, cases[i].f), cases[i].db, 1e-15);
    /* In the normal range it is the logarithm of the magnitude itself. */
    assert_true(tf_weighting_db(TF_WEIGHT_K, 5.3) ==
                20.0 * log10(cabs(tf_weighting_eval(TF_WEIGHT_K, 5.3))));
    assert_true(tf_weighting_db(TF_WEIGHT_NONE, 1e-300) == 0.0);
}

static void test_dlog(void **state)
{
    tf_weighting w;

    (void)state;
    for (w = TF_WEIGHT_B; w <= TF_WEIGHT_K; w++) {
        double f;

        for (f = 0.01; f < 1000.0; f *= 1.37) {
            const double h = 1e-5;
            double complex d = tf_weighting_dlog(w, f);
            double complex lo = clog(tf_weighting_eval(w, f * exp(-h)));
            double complex hi = clog(tf_weighting_eval(w, f * exp(h)));
            double slope = creal(hi - lo) / (2.0 * h);

            assert_abs(creal(d), slope, 1e-7 * (1.0 + fabs(slope)));
        }
    }
    assert_true(tf_weighting_dlog(TF_WEIGHT_NONE, 3.0) == 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_annex_b),     cmocka_unit_test(test_iso2631_table3),
        cmocka_unit_test(test_state_space), cmocka_unit_test(test_asymptotes),
        cmocka_unit_test(test_parse),       cmocka_unit_test(test_series),
        cmocka_unit_test(test_lti),         cmocka_unit_test(test_dlog),
        cmocka_unit_test(test_db_extreme),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
