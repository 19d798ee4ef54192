/* test_response.c: response functions against closed forms, identities and a second solver. */
#include "testutil.h"

#include "tfgen/freqresp.h"
#include "tfgen/response.h"
#include "tfgen/ss.h"

#include <lapacke.h>
#include <stdlib.h>

static tf_response *alloc_resp(const tf_model *m, const size_t *target, size_t nt)
{
    tf_response *r = NULL;
    char err[TF_ERRLEN] = "";
    int rc = tf_response_alloc(m, target, nt, 1, &r, err);

    if (rc != TF_OK)
        print_error("tf_response_alloc: %s\n", err);
    assert_int_equal(rc, TF_OK);
    return r;
}

static double complex eval1(tf_response *r, double w, tf_response_kind kind)
{
    double complex v[4];
    char err[TF_ERRLEN] = "";
    int rc = tf_response_eval(r, w, kind, v, err);

    if (rc != TF_OK)
        print_error("tf_response_eval: %s\n", err);
    assert_int_equal(rc, TF_OK);
    return v[0];
}

/* One free mass: a = F / m at every frequency, so M = m, Z = jwm, T = 1,
 * and there is no body beyond the force mass. */
static void test_free_mass(void **state)
{
    const double mass = 3.1416;
    tf_model *m = parse_model("mass m 3.1416\nforce m\n");
    size_t t = 0;
    tf_response *r = alloc_resp(m, &t, 1);
    double complex v[1];
    char err[TF_ERRLEN];
    double f;

    (void)state;
    for (f = 0.013; f < 900.0; f *= 1.7) {
        double w = 2 * M_PI * f;

        assert_crel(eval1(r, w, TF_RESP_APPARENT_MASS), mass, 1e-14);
        assert_crel(eval1(r, w, TF_RESP_IMPEDANCE), I * w * mass, 1e-14);
        assert_crel(eval1(r, w, TF_RESP_TRANSMISSIBILITY), 1.0, 1e-15);
    }
    assert_int_equal(tf_response_eval(r, 1.0, TF_RESP_BODY_APPARENT_MASS, v, err), TF_EINPUT);
    assert_non_null(strstr(err, "force mass 'm' has no link to another mass"));
    assert_rel(tf_response_total_mass(r), mass, 0.0);
    tf_response_free(r);
    tf_model_free(m);
}

/* One mass on a spring and damper to ground: H = 1 / (k - m w^2 + j c w),
 * so M = m - k / w^2 - j c / w and Z = c + j (w m - k / w). */
static void test_grounded_mass(void **state)
{
    const double mass = 2.3456, k = 1234.5, c = 5.678;
    tf_model *m = parse_model("mass m 2.3456\nlink s m ground 1234.5 5.678\nforce m\n");
    tf_response *r = alloc_resp(m, NULL, 0);
    double f;

    (void)state;
    assert_int_equal(tf_response_count(r, TF_RESP_TRANSMISSIBILITY), 0);
    for (f = 0.0137; f < 731.0; f *= 1.31) {
        double w = 2 * M_PI * f;

        assert_crel(eval1(r, w, TF_RESP_APPARENT_MASS), mass - k / (w * w) - I * c / w, 1e-12);
        assert_crel(eval1(r, w, TF_RESP_IMPEDANCE), c + I * (w * mass - k / w), 1e-12);
    }
    tf_response_free(r);
    tf_model_free(m);
}

/*
 * Two masses, force on m1, the general grounded case: m1 -(d0)- ground,
 * m1 -(d)- m2, m2 -(d3)- ground, d = k + jwc.  The dynamic stiffness is
 * D = [d0 + d - m1 w^2, -d; -d, d + d3 - m2 w^2], so H1 = D22 / det,
 * H2 = d / det, T2 = d / D22, and the force the link passes into m2 is
 * d (Z1 - Z2) = d (D22 - d) Z1 / D22, hence Mb = -d (d3 - m2 w^2) / (w^2 D22).
 */
static void two_mass_check(const char *text, double m1, double m2, double k0, double c0, double k,
                           double c, double k3, double c3)
{
    tf_model *m = parse_model(text);
    size_t t[2] = {1, 0};
    tf_response *r = alloc_resp(m, t, 2);
    char err[TF_ERRLEN];
    double f;

    for (f = 0.0217; f < 517.0; f *= 1.23) {
        double w = 2 * M_PI * f, w2 = w * w;
        double complex d0 = k0 + I * w * c0, d = k + I * w * c, d3 = k3 + I * w * c3;
        double complex d11 = d0 + d - m1 * w2, d22 = d + d3 - m2 * w2;
        double complex det = d11 * d22 - d * d, h1 = d22 / det, tv[2];

        assert_crel(eval1(r, w, TF_RESP_APPARENT_MASS), -1.0 / (w2 * h1), 1e-11);
        assert_crel(eval1(r, w, TF_RESP_IMPEDANCE), 1.0 / (I * w * h1), 1e-11);
        assert_crel(eval1(r, w, TF_RESP_BODY_APPARENT_MASS), -d * (d3 - m2 * w2) / (w2 * d22),
                    1e-11);
        assert_int_equal(tf_response_eval(r, w, TF_RESP_TRANSMISSIBILITY, tv, err), TF_OK);
        assert_crel(tv[0], d / d22, 1e-11);
        assert_crel(tv[1], 1.0, 1e-15);
    }
    tf_response_free(r);
    tf_model_free(m);
}

static void test_two_masses_floating(void **state)
{
    (void)state;
    /* Free-floating: Mb = m2 d / (d - m2 w^2), M = m1 + Mb. */
    two_mass_check("mass a 1.7321\nmass b 4.4721\nlink l a b 987.65 4.321\nforce a\n", 1.7321,
                   4.4721, 0, 0, 987.65, 4.321, 0, 0);
}

static void test_two_masses_grounded(void **state)
{
    (void)state;
    two_mass_check("mass a 1.7321\nmass b 4.4721\nlink g0 a ground 345.67 2.345\n"
                   "link l a b 987.65 4.321\nlink g3 b ground 123.45 0.789\nforce a\n",
                   1.7321, 4.4721, 345.67, 2.345, 987.65, 4.321, 123.45, 0.789);
    /* The same in the model's kgf units: every k and c times 9.81. */
    two_mass_check("units kgf 9.81\nmass a 1.7321\nmass b 4.4721\nlink g0 a ground 34.567 "
                   "0.2345\nlink l a b 98.765 0.4321\nlink g3 b ground 12.345 0.0789\nforce a\n",
                   1.7321, 4.4721, 34.567 * 9.81, 0.2345 * 9.81, 98.765 * 9.81, 0.4321 * 9.81,
                   12.345 * 9.81, 0.0789 * 9.81);
}

/* A nearly rigid link carries the force mass's motion unchanged: T -> 1. */
static void test_rigid_link(void **state)
{
    tf_model *m = parse_model("mass a 1.234\nmass b 5.678\nlink l a b 3.3e9 1.1e3\nforce a\n");
    size_t t = 1;
    tf_response *r = alloc_resp(m, &t, 1);
    double f;

    (void)state;
    /* T - 1 = m2 w^2 / (d - m2 w^2): below 1e-5 up to 10 Hz. */
    for (f = 0.1; f < 10.0; f *= 1.5) {
        double w = 2 * M_PI * f;
        double complex d = 3.3e9 + I * w * 1.1e3, tv = eval1(r, w, TF_RESP_TRANSMISSIBILITY);

        assert_true(cabs(tv - 1.0) < 1e-5);
        assert_crel(tv - 1.0, 5.678 * w * w / (d - 5.678 * w * w), 1e-6);
        assert_crel(eval1(r, w, TF_RESP_APPARENT_MASS), 1.234 + 5.678, 1e-5);
    }
    tf_response_free(r);
    tf_model_free(m);
}

/*
 * The paper's free-floating body.  Newton's law for the whole body gives
 * F = sum m_i a_i, so M = sum m_i T_i and Mb = sum_{i != seat} m_i T_i at
 * every frequency, and M -> total mass (118.961 kg) at low frequency.
 */
static void test_paper_identities(void **state)
{
    tf_model *m = paper_model();
    size_t t[12], i;
    tf_response *r;
    double total = 0.0, f;
    char err[TF_ERRLEN];

    (void)state;
    for (i = 0; i < 12; i++) {
        t[i] = i;
        total += m->mass[i].m;
    }
    r = alloc_resp(m, t, 12);
    assert_rel(total, 118.961, 1e-15);
    assert_rel(tf_response_total_mass(r), total, 1e-15);
    for (f = 0.011; f < 120.0; f *= 1.19) {
        double w = 2 * M_PI * f;
        double complex tv[12], sum = 0.0, mb;

        assert_int_equal(tf_response_eval(r, w, TF_RESP_TRANSMISSIBILITY, tv, err), TF_OK);
        for (i = 1; i < 12; i++)
            sum += m->mass[i].m * tv[i];
        mb = eval1(r, w, TF_RESP_BODY_APPARENT_MASS);
        assert_crel(mb, sum, 1e-13);
        assert_crel(eval1(r, w, TF_RESP_APPARENT_MASS), sum + m->mass[0].m, 1e-13);
        assert_crel(eval1(r, w, TF_RESP_IMPEDANCE), I * w * (sum + m->mass[0].m), 1e-13);
    }
    /* Low-frequency limit: M = total - O(w^2 m / k), 1e-11 at 1e-5 Hz. */
    assert_crel(eval1(r, 2 * M_PI * 1e-5, TF_RESP_APPARENT_MASS), total, 1e-9);
    assert_crel(eval1(r, 2 * M_PI * 1e-5, TF_RESP_BODY_APPARENT_MASS), total - 15.0, 1e-9);
    tf_response_free(r);
    tf_model_free(m);
}

/*
 * The paper model against 50-digit arithmetic (mpmath: the 12 x 12 complex
 * system (K - w^2 M + jw B) z = e_seat solved by LU with 50 digits, M =
 * -1 / (w^2 z_seat), Mb = M - 15 kg, T = z_head / z_seat): 1e-4 Hz is where
 * the direct -1 / (w^2 H_seat) in double precision is off by 4e-7, 300 Hz
 * where M - m_seat would cancel three digits.
 */
static void test_paper_reference(void **state)
{
    static const struct {
        double f, m_re, m_im, mb_re, mb_im, t_re, t_im;
    } ref[] = {
        {1e-4, 118.96100028492505929, -7.5059652399563900892e-12, 103.96100028492505929,
         -7.5059652399563900892e-12, 1.0000000028118783879, -7.395135328577657172e-14},
        {0.5, 126.40820648988713587, -1.038451550335554778, 111.40820648988713587,
         -1.038451550335554778, 1.0735132564652940751, -0.010238990423602659962},
        {4.5, -9.1134053711887663735, -27.128914644744578742, -24.113405371188766374,
         -27.128914644744578742, -0.26698343129934045227, -0.26177537354135357848},
        {300, 14.994358488559269323, -0.19674706181245105722, -0.0056415114407306765011,
         -0.19674706181245105722, -6.2996651075232746301e-6, 0.00013548629624308817652},
    };
    tf_model *m = paper_model();
    size_t head = 9, i;
    tf_response *r = alloc_resp(m, &head, 1);

    (void)state;
    assert_string_equal(m->mass[head].name, "head");
    for (i = 0; i < sizeof ref / sizeof ref[0]; i++) {
        double w = 2 * M_PI * ref[i].f;

        /* 1e-13: the measured error is below 5e-15 on 1e-4 to 300 Hz. */
        assert_crel(eval1(r, w, TF_RESP_APPARENT_MASS), CMPLX(ref[i].m_re, ref[i].m_im), 1e-13);
        assert_crel(eval1(r, w, TF_RESP_BODY_APPARENT_MASS), CMPLX(ref[i].mb_re, ref[i].mb_im),
                    1e-13);
        assert_crel(eval1(r, w, TF_RESP_TRANSMISSIBILITY), CMPLX(ref[i].t_re, ref[i].t_im), 1e-13);
        assert_crel(eval1(r, w, TF_RESP_IMPEDANCE), I * w * CMPLX(ref[i].m_re, ref[i].m_im), 1e-13);
    }
    tf_response_free(r);
    tf_model_free(m);
}

/*
 * Mb of the paper model against a second method that is accurate at every
 * frequency: the body with the seat's motion prescribed, in coordinates
 * relative to the seat, u = z_body - z_seat.  The body's rows of
 * (K - w^2 M + jw B) z = 0 with z = u + 1 z_seat become D_bb u = -M_bb 1 a_seat
 * (the body has no ground link), solved by zgesv, and the force into the
 * body is -sum over the seat's links of d_l u_l.
 */
static void test_paper_body_mass_oracle(void **state)
{
    tf_model *m = paper_model();
    tf_ss *ss = NULL;
    tf_response *r = alloc_resp(m, NULL, 0);
    const size_t nd = 12, nb = 11;
    lapack_complex_double d[121], rhs[11];
    lapack_int ipiv[11];
    double f;
    size_t i, j, l;

    (void)state;
    ss = build(m);
    for (f = 0.0123; f < 300.0; f *= 1.37) {
        double w = 2 * M_PI * f;
        double complex want = 0.0, got;

        for (j = 0; j < nb; j++) {
            for (i = 0; i < nb; i++)
                d[i + j * nb] = ss->kmat[(i + 1) + (j + 1) * nd] +
                                I * w * ss->bmat[(i + 1) + (j + 1) * nd] -
                                (i == j ? w * w * ss->mvec[i + 1] : 0.0);
            rhs[j] = -ss->mvec[j + 1];
        }
        assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)nb, 1, d, (lapack_int)nb, ipiv,
                                       rhs, (lapack_int)nb),
                         0);
        for (l = 0; l < m->n_link; l++)
            if (m->link[l].a == 0 || m->link[l].b == 0) {
                size_t o = m->link[l].a == 0 ? m->link[l].b : m->link[l].a;

                want -= (tf_model_link_k(m, l) + I * w * tf_model_link_c(m, l)) * rhs[o - 1];
            }
        got = eval1(r, w, TF_RESP_BODY_APPARENT_MASS);
        assert_crel(got, want, 1e-12);
    }
    tf_ss_free(ss);
    tf_response_free(r);
    tf_model_free(m);
}

/* The Hessenberg path against a dense complex LU (zgesv) of every mass's
 * response, on a branched model with ground links on body masses. */
static void test_against_lu(void **state)
{
    tf_model *m = parse_model("mass s 7.1\nmass a 2.3\nmass b 3.9\nmass c 0.77\nmass x 9\n"
                              "link ls s a 3456 12.3\nlink lb a b 789 4.56\nlink lc a c 2345 1.2\n"
                              "link gs s ground 555 7.7\nlink gc c ground 432 0.9\n"
                              "link gx x ground 10 1\nforce s\n");
    size_t t[3] = {1, 2, 3}, all[4] = {0, 1, 2, 3}, i;
    tf_response *r = alloc_resp(m, t, 3);
    tf_ss *ss = NULL;
    tf_freqresp *lu = NULL;
    char err[TF_ERRLEN];
    double f;

    (void)state;
    ss = build_ss(m, all, 4);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_LU, &lu, err), TF_OK);
    assert_rel(tf_response_total_mass(r), 7.1 + 2.3 + 3.9 + 0.77, 1e-15);
    for (f = 0.05; f < 200.0; f *= 1.29) {
        double w = 2 * M_PI * f, w2 = w * w;
        double complex h[4], tv[3], mb;

        assert_int_equal(tf_freqresp_eval(lu, w, h, err), TF_OK);
        assert_crel(eval1(r, w, TF_RESP_APPARENT_MASS), -1.0 / (w2 * h[0]), 1e-10);
        assert_crel(eval1(r, w, TF_RESP_IMPEDANCE), 1.0 / (I * w * h[0]), 1e-10);
        assert_int_equal(tf_response_eval(r, w, TF_RESP_TRANSMISSIBILITY, tv, err), TF_OK);
        for (i = 0; i < 3; i++)
            assert_crel(tv[i], h[i + 1] / h[0], 1e-10);
        /* Force through link ls into the body: d_ls (Z_s - Z_a). */
        mb = (3456 + I * w * 12.3) * (h[0] - h[1]) / (-w2 * h[0]);
        assert_crel(eval1(r, w, TF_RESP_BODY_APPARENT_MASS), mb, 1e-8);
        /* Newton for the seat: F = m_s a_s + d_gs Z_s + F_body. */
        assert_crel(eval1(r, w, TF_RESP_APPARENT_MASS),
                    7.1 - (555 + I * w * 7.7) / w2 + eval1(r, w, TF_RESP_BODY_APPARENT_MASS),
                    1e-10);
    }
    tf_freqresp_free(lu);
    tf_ss_free(ss);
    tf_response_free(r);
    tf_model_free(m);
}

/* dR/dw and the gain slope against central differences of the values. */
static void test_derivatives(void **state)
{
    tf_model *m = parse_model("mass s 7.1\nmass a 2.3\nmass b 3.9\nmass c 0.77\n"
                              "link ls s a 3456 12.3\nlink lb a b 789 4.56\nlink lc a c 2345 1.2\n"
                              "link gc c ground 432 0.9\nforce s\n");
    size_t t[2] = {2, 3}, kind, k;
    tf_response *r = alloc_resp(m, t, 2);
    char err[TF_ERRLEN];
    double f;

    (void)state;
    for (kind = 0; kind < TF_RESP_KINDS; kind++) {
        for (f = 0.07; f < 150.0; f *= 1.61) {
            double w = 2 * M_PI * f, hstep = w * 1e-5, db, slope;
            double complex v[2], dv[2], vp[2], vm[2];
            tf_response_gain_ctx g = {r, (tf_response_kind)kind};

            assert_int_equal(tf_response_eval_deriv(r, w, (tf_response_kind)kind, v, dv, err),
                             TF_OK);
            assert_int_equal(tf_response_eval(r, w + hstep, (tf_response_kind)kind, vp, err),
                             TF_OK);
            assert_int_equal(tf_response_eval(r, w - hstep, (tf_response_kind)kind, vm, err),
                             TF_OK);
            for (k = 0; k < tf_response_count(r, (tf_response_kind)kind); k++) {
                double complex fd = (vp[k] - vm[k]) / (2 * hstep);

                /* central difference: error h^2 |R'''| / 6, about 1e-9 relative here */
                assert_crel(dv[k], fd, 1e-6);
                assert_int_equal(tf_response_gain(&g, k, w, &db, &slope, err), TF_OK);
                assert_rel(db, 20 * log10(cabs(v[k])), 1e-14);
                assert_true(fabs(slope - w * creal(fd / v[k])) < 1e-6 * (1 + fabs(slope)));
            }
        }
    }
    tf_response_free(r);
    tf_model_free(m);
}

static void test_errors(void **state)
{
    tf_model *m = parse_model("mass a 1\nmass b 2\nmass c 3\nlink l a b 10 1\n"
                              "link g c ground 5 1\nforce a\n");
    tf_response *r = NULL, *r0 = NULL;
    size_t t = 2, bad = 7;
    tf_response_kind kind;
    char err[TF_ERRLEN];
    double complex v[1], dv[1];

    (void)state;
    assert_int_equal(tf_response_alloc(m, &t, 1, 0, &r, err), TF_EINPUT);
    assert_null(r);
    assert_string_equal(err, "transmissibility to 'c': not joined to the force mass 'a' by any "
                             "link");
    assert_int_equal(tf_response_alloc(m, &bad, 1, 0, &r, err), TF_EINPUT);
    assert_int_equal(tf_response_alloc(m, NULL, 0, 0, &r0, err), TF_OK);
    assert_int_equal(tf_response_eval(r0, 0.0, TF_RESP_APPARENT_MASS, v, err), TF_EINPUT);
    assert_int_equal(tf_response_eval(r0, -1.0, TF_RESP_APPARENT_MASS, v, err), TF_EINPUT);
    /* A workspace without slopes refuses derivatives. */
    assert_int_equal(tf_response_eval_deriv(r0, 1.0, TF_RESP_APPARENT_MASS, v, dv, err), TF_EINPUT);
    tf_response_free(r0);
    tf_response_free(NULL);
    tf_model_free(m);
    /* Undamped: H_f has a zero at sqrt(k / m2) on the axis, where every
     * function has an unbounded peak; the search says so. */
    m = parse_model("mass a 1.5\nmass b 2.5\nlink l a b 100 0\nforce a\n");
    t = 1;
    assert_int_equal(tf_response_alloc(m, &t, 1, 1, &r0, err), TF_OK);
    {
        double w[200];
        size_t i, np = 7;
        tf_peak *pk = NULL;

        for (i = 0; i < 200; i++)
            w[i] = 2 * M_PI * 0.1 * pow(100.0, (double)i / 199);
        assert_int_equal(tf_response_peaks(r0, TF_RESP_TRANSMISSIBILITY, 0, w, 200, &pk, &np, err),
                         TF_ENUMERIC);
        assert_null(pk);
        assert_int_equal(np, 0);
        assert_non_null(strstr(err, "the transmissibility is unbounded at 1.0065842"));
        /* Below the zero's frequency the curve rises to the edge: no peak. */
        for (i = 0; i < 200; i++)
            w[i] = 2 * M_PI * 0.1 * pow(9.0, (double)i / 199);
        assert_int_equal(tf_response_peaks(r0, TF_RESP_APPARENT_MASS, 0, w, 200, &pk, &np, err),
                         TF_OK);
        assert_int_equal(np, 0);
    }
    tf_response_free(r0);
    assert_int_equal(tf_response_parse("impedance", &kind), TF_OK);
    assert_int_equal(kind, TF_RESP_IMPEDANCE);
    assert_int_equal(tf_response_parse("body-apparent-mass", &kind), TF_OK);
    assert_int_equal(kind, TF_RESP_BODY_APPARENT_MASS);
    assert_int_equal(tf_response_parse("apparent_mass", &kind), TF_EINPUT);
    assert_string_equal(tf_response_unit(TF_RESP_IMPEDANCE), "N s/m");
    assert_string_equal(tf_response_stem(TF_RESP_TRANSMISSIBILITY), "transmissibility");
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_mass),
        cmocka_unit_test(test_grounded_mass),
        cmocka_unit_test(test_two_masses_floating),
        cmocka_unit_test(test_two_masses_grounded),
        cmocka_unit_test(test_rigid_link),
        cmocka_unit_test(test_paper_identities),
        cmocka_unit_test(test_paper_reference),
        cmocka_unit_test(test_paper_body_mass_oracle),
        cmocka_unit_test(test_against_lu),
        cmocka_unit_test(test_derivatives),
        cmocka_unit_test(test_errors),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
