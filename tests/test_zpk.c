/* test_zpk.c: poles, zeros, gain and coefficients against closed forms and second methods. */
#include "testutil.h"

#include "tfgen/paper.h"
#include "tfgen/poly.h"
#include "tfgen/polyfmt.h"
#include "tfgen/ss.h"
#include "tfgen/zpk.h"

#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

static tf_zpk *zpk_of(const tf_ss *ss, tf_quantity q)
{
    tf_zpk *z = NULL;
    char err[TF_ERRLEN] = "";
    int rc = tf_zpk_build(ss, q, &z, err);

    if (rc != TF_OK)
        print_error("tf_zpk_build: %s\n", err);
    assert_int_equal(rc, TF_OK);
    return z;
}

/* One mass on a spring and damper to ground: poles -zeta wn +- j wn
 * sqrt(1 - zeta^2), no zeros, gain 1/m; velocity and acceleration add
 * exact zeros at 0. */
static void test_one_mass(void **state)
{
    const double m = 2.3456, k = 1234.5, c = 5.678;
    const double wn = sqrt(k / m), zeta = c / (2.0 * sqrt(k * m));
    const double complex want = CMPLX(-zeta * wn, wn * sqrt(1.0 - zeta * zeta));
    tf_model *mod = parse_model("mass m 2.3456\nlink s m ground 1234.5 5.678\nforce m\n");
    tf_ss *ss = build(mod);
    tf_zpk *z = zpk_of(ss, TF_DISP);
    double num[3], den[3];
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(z->n, 2);
    assert_crel(z->pole[0], want, 1e-14);
    assert_true(z->pole[1] == conj(z->pole[0]));
    assert_int_equal(z->n_zero[0], 0);
    assert_int_equal(z->reldeg[0], 2);
    assert_rel(z->gain[0], 1.0 / m, 1e-15);
    assert_rel(tf_zpk_zeta(z->pole[0]), zeta, 1e-14);
    assert_int_equal(tf_zpk_coeffs(z, 0, num, den, err), TF_OK);
    assert_rel(num[0], 1.0 / m, 1e-15);
    assert_rel(den[0], 1.0, 0.0);
    assert_rel(den[1], c / m, 1e-14);
    assert_rel(den[2], k / m, 1e-14);
    tf_zpk_free(z);

    z = zpk_of(ss, TF_VEL);
    assert_int_equal(z->n_zero[0], 1);
    assert_int_equal(z->reldeg[0], 1);
    assert_true(z->zero[0] == 0.0);
    tf_zpk_free(z);
    z = zpk_of(ss, TF_ACC);
    assert_int_equal(z->n_zero[0], 2);
    assert_int_equal(z->reldeg[0], 0);
    assert_true(z->zero[0] == 0.0 && z->zero[1] == 0.0);
    assert_int_equal(tf_zpk_coeffs(z, 0, num, den, err), TF_OK);
    assert_true(num[1] == 0.0 && num[2] == 0.0 && !signbit(num[1]) && !signbit(num[2]));
    tf_zpk_free(z);
    tf_ss_free(ss);
    tf_model_free(mod);
}

/* ground -k1,c1- m1 -k2,c2- m2, force at m1: H11 = (m2 s^2 + c2 s + k2) / D,
 * H21 = (c2 s + k2) / D, D = m1 m2 s^4 + (m1 c2 + m2 c1 + m2 c2) s^3 +
 * (m1 k2 + m2 k1 + m2 k2 + c1 c2) s^2 + (c1 k2 + k1 c2) s + k1 k2. */
static void test_two_mass_chain(void **state)
{
    const double m1 = 1.7321, m2 = 0.61803, k1 = 987.65, c1 = 3.1416, k2 = 432.1, c2 = 0.2718;
    tf_model *mod = parse_model("mass m1 1.7321\nmass m2 0.61803\n"
                                "link a m1 ground 987.65 3.1416\nlink b m1 m2 432.1 0.2718\n"
                                "force m1\noutput m1 m2\n");
    tf_ss *ss = build(mod);
    tf_zpk *z = zpk_of(ss, TF_DISP);
    double num[5], den[5], want[5];
    double complex z1 = CMPLX(-c2 / (2 * m2), sqrt(k2 / m2 - c2 * c2 / (4 * m2 * m2)));
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    want[0] = 1.0;
    want[1] = (m1 * c2 + m2 * c1 + m2 * c2) / (m1 * m2);
    want[2] = (m1 * k2 + m2 * k1 + m2 * k2 + c1 * c2) / (m1 * m2);
    want[3] = (c1 * k2 + k1 * c2) / (m1 * m2);
    want[4] = k1 * k2 / (m1 * m2);
    /* Collocated: the zeros are the poles of m2 with m1 held. */
    assert_int_equal(z->n_zero[0], 2);
    assert_int_equal(z->reldeg[0], 2);
    assert_crel(z->zero[0], z1, 1e-13);
    assert_crel(z->zero[1], conj(z1), 1e-13);
    assert_rel(z->gain[0], 1.0 / m1, 1e-15);
    /* Across the link b: one zero at -k2/c2 (exact: a bridge). */
    assert_int_equal(z->n_zero[1], 1);
    assert_int_equal(z->reldeg[1], 3);
    assert_true(z->zero[z->n] == -k2 / c2);
    assert_rel(z->gain[1], c2 / (m1 * m2), 1e-15);
    assert_int_equal(tf_zpk_coeffs(z, 0, num, den, err), TF_OK);
    for (i = 0; i < 5; i++)
        assert_rel(den[i], want[i], 1e-13);
    assert_rel(num[0], 1.0 / m1, 1e-15);
    assert_rel(num[1], c2 / (m1 * m2), 1e-13);
    assert_rel(num[2], k2 / (m1 * m2), 1e-13);
    assert_int_equal(tf_zpk_coeffs(z, 1, num, den, err), TF_OK);
    assert_rel(num[0], c2 / (m1 * m2), 1e-14);
    assert_rel(num[1], k2 / (m1 * m2), 1e-14);
    tf_zpk_free(z);
    tf_ss_free(ss);
    tf_model_free(mod);
}

/* m1 -k,c- m2 and nothing to ground: an exact double pole at 0; D =
 * s^2 (s^2 + (m1 + m2)/(m1 m2) (c s + k)), ending in exactly s^2. */
static void test_floating_pair(void **state)
{
    const double m1 = 3.3333, m2 = 1.2345, k = 765.4, c = 2.468;
    const double g = (m1 + m2) / (m1 * m2);
    tf_model *mod = parse_model("mass m1 3.3333\nmass m2 1.2345\nlink l m1 m2 765.4 2.468\n"
                                "force m1\noutput m1 m2\n");
    tf_ss *ss = build(mod);
    tf_zpk *z = zpk_of(ss, TF_DISP);
    double num[5], den[5];
    double complex p = CMPLX(-g * c / 2, sqrt(g * k - g * g * c * c / 4));
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(z->n_zero_poles, 2);
    assert_int_equal(z->n_floating, 1);
    assert_true(z->pole[0] == 0.0 && z->pole[1] == 0.0);
    assert_crel(z->pole[2], p, 1e-13);
    assert_int_equal(tf_zpk_coeffs(z, 0, num, den, err), TF_OK);
    assert_true(den[3] == 0.0 && den[4] == 0.0 && !signbit(den[3]) && !signbit(den[4]));
    assert_rel(den[1], g * c, 1e-13);
    assert_rel(den[2], g * k, 1e-13);
    /* The free body's displacement: num (s^2 m2 + c s + k) / (m1 m2). */
    assert_rel(num[2], k / (m1 * m2), 1e-13);
    tf_zpk_free(z);
    tf_ss_free(ss);
    tf_model_free(mod);
}

/* A mass held by a damper alone (link d, k = 0): one exact pole at 0 (no
 * spring path to ground) and, across the damper, an exact zero at 0. */
static void test_damper_only(void **state)
{
    tf_model *mod = parse_model("mass a 1.3\nmass b 0.7\nlink g a ground 100 1\n"
                                "link d a b 0 2.5\nforce a\noutput b a\n");
    tf_ss *ss = build(mod);
    tf_zpk *z = zpk_of(ss, TF_DISP);

    (void)state;
    assert_int_equal(z->n_zero_poles, 1);
    assert_int_equal(z->n_floating, 0);
    assert_true(z->pole[0] == 0.0 && z->pole[1] != 0.0);
    assert_int_equal(z->n_zero[0], 1);
    assert_true(z->zero[0] == 0.0);
    assert_rel(z->gain[0], 2.5 / (1.3 * 0.7), 1e-15);
    /* Collocated: the zeros of 0.7 s^2 + 2.5 s, one of them 0 in rounding. */
    assert_int_equal(z->n_zero[1], 2);
    assert_rel(creal(z->zero[z->n + 1]), -2.5 / 0.7, 1e-14);
    tf_zpk_free(z);
    tf_ss_free(ss);
    tf_model_free(mod);
}

/* Relative degrees of seat, head and lumbar (2, 7, 4: the dampers on the
 * shortest path), gains from the figures (1/15 for the seat), and the
 * self-check of the coefficient form below 1e-9. */
static void test_paper_model(void **state)
{
    tf_model *m = paper_model();
    tf_ss *ss = build(m);
    tf_zpk *z = zpk_of(ss, TF_DISP);
    double *num[3], den[25], maxrel[3], f[200], w[200];
    char err[TF_ERRLEN];
    size_t k, i;

    (void)state;
    assert_int_equal(z->reldeg[0], 2);
    assert_int_equal(z->reldeg[1], 7);
    assert_int_equal(z->reldeg[2], 4);
    assert_rel(z->gain[0], 1.0 / 15.0, 1e-15);
    assert_int_equal(z->n_zero_poles, 2);
    for (k = 0; k < 3; k++) {
        num[k] = malloc((z->n_zero[k] + 1) * sizeof **num);
        assert_int_equal(tf_zpk_coeffs(z, k, num[k], den, err), TF_OK);
    }
    assert_true(den[23] == 0.0 && den[24] == 0.0 && den[22] > 0.0);
    /* The head's fourfold zero at -k/c of links G, H (bridges) and the
     * pair of the loop B-D / A-C-E-I-F, equal links. */
    for (i = 0; i < 4; i++)
        assert_rel(creal(z->zero[z->n + i]), -5364.0 / 365.1, 1e-10);
    assert_int_equal(tf_freqresp_grid(0.1, 100.0, 200, f, err), TF_OK);
    for (i = 0; i < 200; i++)
        w[i] = 2 * M_PI * f[i];
    assert_int_equal(
        tf_zpk_coeff_error(ss, z, (const double *const *)num, den, w, 200, maxrel, err), TF_OK);
    for (k = 0; k < 3; k++) {
        print_message("    self-check %zu: %.3g\n", k, maxrel[k]);
        assert_true(maxrel[k] < 1e-9);
        free(num[k]);
    }
    tf_zpk_free(z);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* A 64-bit linear congruential generator: uniform numbers in [0, 1). */
static double rnd(unsigned long long *x)
{
    *x = *x * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(*x >> 11) / 9007199254740992.0;
}

/* A reproducible 30-mass (60-state) model: a random tree with extra loop
 * links, light damping; to ground when grounded, else free-floating. */
static tf_model *big_model(unsigned seed, int grounded, char *text)
{
    char *p = text;
    unsigned long long x = seed * 2654435761ull + 1;
    size_t i, nm = 30, links = 0;

    p += sprintf(p, "units si\n");
    for (i = 0; i < nm; i++)
        p += sprintf(p, "mass m%zu %.6g\n", i, 0.3 + 40 * rnd(&x));
    for (i = 1; i < nm; i++) {
        size_t to = (size_t)(rnd(&x) * (double)i);
        double k = pow(10, 2 + 3.5 * rnd(&x)), c = pow(10, -2 + 2.5 * rnd(&x));

        p += sprintf(p, "link l%zu m%zu m%zu %.6g %.6g\n", links++, i, to, k, c);
    }
    for (i = 0; i < 6; i++) {
        size_t a = (size_t)(rnd(&x) * (double)nm);
        size_t b = (a + 1 + (size_t)(rnd(&x) * (double)(nm - 1))) % nm;
        double k = pow(10, 2 + 3.5 * rnd(&x)), c = pow(10, -2 + 2.5 * rnd(&x));

        p += sprintf(p, "link l%zu m%zu m%zu %.6g %.6g\n", links++, a, b, k, c);
    }
    if (grounded) {
        size_t a = (size_t)(rnd(&x) * (double)nm);
        double k = pow(10, 3 + rnd(&x)), c = 1 + rnd(&x);

        p += sprintf(p, "link g m%zu ground %.6g %.6g\n", a, k, c);
    }
    {
        size_t o1 = (size_t)(1 + rnd(&x) * 14), o2 = (size_t)(15 + rnd(&x) * 14);

        sprintf(p, "force m0\noutput m0 m%zu m%zu m29\n", o1, o2);
    }
    return parse_model(text);
}

/* Poles against a second method: the quadratic eigenproblem
 * (M s^2 + B s + K) z = 0 as the pencil [0 I; -K -B] - s [I 0; 0 M]
 * (LAPACKE_dggev), each pole matched to its nearest, 1e-8 relative. */
static void check_poles_qep(const tf_ss *ss, const tf_zpk *z)
{
    size_t nd = ss->n_dof, n = 2 * nd, i, j;
    double *a = calloc(n * n, sizeof *a), *b = calloc(n * n, sizeof *b);
    double *ar = malloc(n * sizeof *ar), *ai = malloc(n * sizeof *ai), *be = malloc(n * sizeof *be);
    double complex *q = malloc(n * sizeof *q);
    unsigned char *used = calloc(n, 1);
    double worst = 0.0, scale = 0.0;

    for (i = 0; i < nd; i++) {
        a[i + (nd + i) * n] = 1.0;
        b[i + i * n] = 1.0;
        b[nd + i + (nd + i) * n] = ss->mvec[i];
        for (j = 0; j < nd; j++) {
            a[nd + i + j * n] = -ss->kmat[i + j * nd];
            a[nd + i + (nd + j) * n] = -ss->bmat[i + j * nd];
        }
    }
    assert_int_equal(LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, a, (lapack_int)n, b,
                                   (lapack_int)n, ar, ai, be, NULL, 1, NULL, 1),
                     0);
    for (i = 0; i < n; i++) {
        q[i] = CMPLX(ar[i] / be[i], ai[i] / be[i]);
        scale = fmax(scale, cabs(q[i]));
    }
    for (i = 0; i < n; i++) {
        size_t best = n;
        double bd = INFINITY, e;

        for (j = 0; j < n; j++)
            if (!used[j] && cabs(q[j] - z->pole[i]) < bd) {
                bd = cabs(q[j] - z->pole[i]);
                best = j;
            }
        used[best] = 1;
        /* Exact zero poles: the pencil's pair is round-off near 0. */
        e = z->pole[i] == 0.0 ? bd / scale : bd / cabs(z->pole[i]);
        if (z->pole[i] == 0.0)
            assert_true(e < 1e-6);
        else
            worst = fmax(worst, e);
    }
    print_message("    poles vs the quadratic pencil: %.3g\n", worst);
    assert_true(worst < 1e-8);
    free(a);
    free(b);
    free(ar);
    free(ai);
    free(be);
    free(q);
    free(used);
}

/* Zeros against the Rosenbrock matrix: P(z) = [zI - A, -b; c, 0] is
 * singular at a transmission zero, so its smallest singular value
 * (LAPACKE_zgesvd) is tiny next to its largest. */
static void check_zeros_rosenbrock(const tf_ss *ss, const tf_zpk *z, double tol)
{
    size_t n = ss->n, m = n + 1, k, i, r, c;
    double complex *p = malloc(m * m * sizeof *p);
    double *sv = malloc(m * sizeof *sv), *sup = malloc(m * sizeof *sup), worst = 0.0;

    for (k = 0; k < ss->p; k++)
        for (i = 0; i < z->n_zero[k]; i++) {
            double complex zz = z->zero[k * n + i];

            for (c = 0; c < m; c++)
                for (r = 0; r < m; r++) {
                    double complex v = 0.0;

                    if (r < n && c < n)
                        v = (r == c ? zz : 0.0) - ss->a[r + c * n];
                    else if (r < n)
                        v = -ss->b[r];
                    else if (c < n)
                        v = ss->c[k * n + c];
                    p[r + c * m] = v;
                }
            assert_int_equal(LAPACKE_zgesvd(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)m,
                                            (lapack_int)m, p, (lapack_int)m, sv, NULL, 1, NULL, 1,
                                            sup),
                             0);
            worst = fmax(worst, sv[m - 1] / sv[0]);
        }
    print_message("    zeros: worst sigma_min / sigma_max of the Rosenbrock matrix %.3g\n", worst);
    assert_true(worst < tol);
    free(p);
    free(sv);
    free(sup);
}

static void test_big_models(void **state)
{
    static char text[30000];
    unsigned seed;

    (void)state;
    for (seed = 1; seed <= 4; seed++) {
        tf_model *m = big_model(seed, seed % 2, text);
        tf_ss *ss = build(m);
        tf_zpk *z = zpk_of(ss, TF_DISP);

        assert_int_equal(ss->n, 60);
        assert_int_equal(z->n_zero_poles, seed % 2 ? 0 : 2);
        check_poles_qep(ss, z);
        check_zeros_rosenbrock(ss, z, 1e-12);
        tf_zpk_free(z);
        tf_ss_free(ss);
        tf_model_free(m);
    }
}

/* The modal poles (tf_zpk_poles_modal) of the grounded 30-mass models
 * are taken (no check fails), and agree with the quadratic pencil's
 * dggev (check_poles_qep) and, pole by pole in the same order, with the
 * dense path's (dgeevx and the refinement) to 1e-9. */
static void test_modal_poles(void **state)
{
    static char text[30000];
    char why[TF_ERRLEN], err[TF_ERRLEN];
    unsigned seed;

    (void)state;
    for (seed = 1; seed <= 7; seed += 2) {
        tf_model *m = big_model(seed, 1, text);
        tf_ss *ss = build(m);
        double complex *dense = malloc(ss->n * sizeof *dense), *pole = malloc(ss->n * sizeof *pole);
        tf_zpk z;
        size_t i;
        int modal = -1;

        assert_int_equal(tf_zpk_poles_modal(m, ss, pole, &modal, why, err), TF_OK);
        assert_int_equal(modal, 1);
        assert_string_equal(why, "");
        memset(&z, 0, sizeof z);
        z.n = ss->n;
        z.pole = pole;
        check_poles_qep(ss, &z);
        assert_int_equal(tf_zpk_poles_rough(ss, dense, why, err), TF_OK);
        for (i = 0; i < ss->n; i++)
            assert_crel(pole[i], dense[i], 1e-9);
        free(dense);
        free(pole);
        tf_ss_free(ss);
        tf_model_free(m);
    }
}

/* A cluster of modes recomputed together whose projected eigenvalues
 * include a complex pair where the model has two real poles (-35.96 and
 * -47.73 rad/s on the body of a 100-mass chain held at its force mass,
 * tests/modal/clamped100.model): the pair's iteration reaches one real
 * pole, and the other is iterated from the pair's product, so that the
 * modal poles are taken, and are the dense path's to 1e-9. */
static void test_modal_real_pair_in_cluster(void **state)
{
    char why[TF_ERRLEN], err[TF_ERRLEN];
    tf_model *m = NULL;
    tf_ss *ss;
    double complex *dense, *pole;
    tf_zpk z;
    size_t i, real = 0;
    int modal = -1;

    (void)state;
    assert_int_equal(tf_model_read(TFGEN_SRCDIR "/tests/modal/clamped100.model", &m, err), TF_OK);
    ss = build(m);
    dense = malloc(ss->n * sizeof *dense);
    pole = malloc(ss->n * sizeof *pole);
    assert_int_equal(tf_zpk_poles_modal(m, ss, pole, &modal, why, err), TF_OK);
    assert_int_equal(modal, 1);
    memset(&z, 0, sizeof z);
    z.n = ss->n;
    z.pole = pole;
    check_poles_qep(ss, &z);
    assert_int_equal(tf_zpk_poles_rough(ss, dense, why, err), TF_OK);
    for (i = 0; i < ss->n; i++) {
        assert_crel(pole[i], dense[i], 1e-9);
        real += cimag(pole[i]) == 0.0;
    }
    assert_int_equal(real, 2);
    free(dense);
    free(pole);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* Where the modal poles cannot be trusted they are the dense path's,
 * bit for bit: a hub with three identical branches has a double pole
 * pair (the branches' two independent antisymmetric motions), which two
 * modes' iterations both find, a pole found twice; a floating model has
 * poles at 0 and no mode to start them from; an undamped one has its
 * modes for poles. */
static void test_modal_fallback(void **state)
{
    static char text[30000];
    static const char *star = "units si\nmass hub 5\nmass a1 1.25\nmass a2 0.75\n"
                              "mass b1 1.25\nmass b2 0.75\nmass c1 1.25\nmass c2 0.75\n"
                              "link g hub ground 4000 3.5\n"
                              "link la hub a1 2500 1.5\nlink lb hub b1 2500 1.5\n"
                              "link lc hub c1 2500 1.5\nlink ma a1 a2 900 0.25\n"
                              "link mb b1 b2 900 0.25\nlink mc c1 c2 900 0.25\n"
                              "force hub\noutput hub a2\n";
    static const char *bare = "units si\nmass a 2\nmass b 3\nlink g a ground 1000 0\n"
                              "link l a b 500 0\nforce a\noutput b\n";
    char why[TF_ERRLEN], why2[TF_ERRLEN], err[TF_ERRLEN];
    tf_model *models[3];
    size_t k;

    (void)state;
    models[0] = parse_model(star);
    models[1] = big_model(2, 0, text);
    models[2] = parse_model(bare);
    for (k = 0; k < 3; k++) {
        tf_ss *ss = build(models[k]);
        double complex *dense = malloc(ss->n * sizeof *dense), *pole = malloc(ss->n * sizeof *pole);
        int modal = -1;

        assert_int_equal(tf_zpk_poles_modal(models[k], ss, pole, &modal, why, err), TF_OK);
        assert_int_equal(modal, 0);
        assert_int_equal(tf_zpk_poles_rough(ss, dense, why2, err), TF_OK);
        assert_memory_equal(pole, dense, ss->n * sizeof *pole);
        assert_string_equal(why, why2);
        free(dense);
        free(pole);
        tf_ss_free(ss);
        tf_model_free(models[k]);
    }
}

static void test_paper_rosenbrock(void **state)
{
    tf_model *m = paper_model();
    tf_ss *ss = build(m);
    tf_zpk *z = zpk_of(ss, TF_DISP);

    (void)state;
    check_poles_qep(ss, z);
    check_zeros_rosenbrock(ss, z, 1e-13);
    tf_zpk_free(z);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* Expansion from roots: pairs in any order, exact zero roots last. */
/* tf_zpk_for_quantity: a velocity's and an acceleration's form made from
 * the displacement's is tf_zpk_build's for that quantity, bit for bit, on
 * the paper model (every mass an output) and a floating pair; a form that
 * is not a displacement's is refused. */
static void test_for_quantity(void **state)
{
    tf_model *models[2];
    char err[TF_ERRLEN];
    size_t i, k, r;
    tf_quantity q;

    (void)state;
    models[0] = paper_model();
    models[1] = parse_model("mass m1 3.3333\nmass m2 1.2345\nlink l m1 m2 765.4 2.468\n"
                            "force m1\noutput m1 m2\n");
    for (i = 0; i < 2; i++) {
        tf_ss *ss = build_every(models[i]);
        tf_zpk *d = zpk_of(ss, TF_DISP), *c = NULL, *bad = NULL;

        for (q = TF_VEL; q <= TF_ACC; q++) {
            tf_zpk *want = zpk_of(ss, q);

            assert_int_equal(tf_zpk_for_quantity(d, q, &c, err), TF_OK);
            assert_int_equal(c->quantity, q);
            assert_int_equal(c->n_zero_poles, want->n_zero_poles);
            assert_memory_equal(c->pole, want->pole, ss->n * sizeof *c->pole);
            for (k = 0; k < ss->p; k++) {
                assert_int_equal(c->n_zero[k], want->n_zero[k]);
                assert_int_equal(c->reldeg[k], want->reldeg[k]);
                assert_true(c->gain[k] == want->gain[k]);
                for (r = 0; r < c->n_zero[k]; r++)
                    assert_true(c->zero[k * ss->n + r] == want->zero[k * ss->n + r]);
            }
            if (q == TF_VEL) {
                assert_int_equal(tf_zpk_for_quantity(c, TF_ACC, &bad, err), TF_EINPUT);
                assert_null(bad);
            }
            tf_zpk_free(c);
            tf_zpk_free(want);
        }
        tf_zpk_free(d);
        tf_ss_free(ss);
        tf_model_free(models[i]);
    }
}

static void test_poly(void **state)
{
    const double complex r[] = {CMPLX(-1.5, 2.25),  -0.75,           0.0, CMPLX(-0.5, -4.0),
                                CMPLX(-1.5, -2.25), CMPLX(-0.5, 4.0)};
    const double complex odd[] = {CMPLX(-1.0, 1.0), CMPLX(-1.0, 1.5)};
    double c[7], want[7] = {1.0, 4.75, 29.5625, 75.984375, 160.875, 89.12109375, 0.0};
    double complex s = CMPLX(0.3, 1.7), v = 1.0;
    char err[TF_ERRLEN], buf[200];
    size_t i;

    (void)state;
    assert_int_equal(tf_poly_from_roots(r, 6, 1.0, c, err), TF_OK);
    for (i = 0; i < 6; i++)
        assert_rel(c[i], want[i], 1e-15);
    assert_true(c[6] == 0.0 && !signbit(c[6]));
    for (i = 0; i < 6; i++)
        v *= s - r[i];
    assert_crel(tf_poly_eval(c, 6, s), v, 1e-14);
    assert_int_equal(tf_poly_from_roots(odd, 2, 1.0, c, err), TF_EINPUT);
    tf_poly_format_coef(17246.1, 4, TF_POLY_TEXT, buf, sizeof buf);
    assert_string_equal(buf, "17250");
    tf_poly_format_coef(1.0 / 15.0, 2, TF_POLY_TEXT, buf, sizeof buf);
    assert_string_equal(buf, "0.067");
    tf_poly_format_coef(3.00714e45, 4, TF_POLY_TEXT, buf, sizeof buf);
    assert_string_equal(buf, "3.007 x 10^45");
    tf_poly_format_coef(99999.7, 4, TF_POLY_TEXT, buf, sizeof buf);
    assert_string_equal(buf, "1 x 10^5");
    tf_poly_format_coef(7.3e6, 4, TF_POLY_LATEX, buf, sizeof buf);
    assert_string_equal(buf, "7.3 \\times 10^{6}");
    {
        const double p[] = {1.0, -2.5, 3e45, 0.0, 0.0};

        assert_int_equal(tf_poly_format(p, 4, 4, TF_POLY_TEXT, buf, sizeof buf), TF_OK);
        assert_string_equal(buf, "s^4 - 2.5 s^3 + 3 x 10^45 s^2");
        assert_int_equal(tf_poly_format(p, 4, 6, TF_POLY_PLAIN, buf, sizeof buf), TF_OK);
        assert_string_equal(buf, "[1 -2.5 3e+45 0 0]");
        assert_int_equal(tf_poly_format(p, 4, 4, TF_POLY_TEXT, buf, 8), TF_EINPUT);
    }
}

/* The one-unit rule and the round-off classification. */
static void test_paper_rule(void **state)
{
    double v, u;
    tf_paper_coef c;
    tf_paper *p = NULL;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_paper_unit("17250", &v, &u), TF_OK);
    assert_rel(u, 10.0, 1e-15);
    assert_int_equal(tf_paper_unit("0.067", &v, &u), TF_OK);
    assert_rel(u, 0.001, 1e-15);
    assert_int_equal(tf_paper_unit("1e8", &v, &u), TF_OK);
    assert_rel(u, 1e8, 1e-15);
    assert_int_equal(tf_paper_unit("7.3e6", &v, &u), TF_OK);
    assert_rel(u, 1e5, 1e-15);
    assert_int_equal(tf_paper_unit("1.411e43", &v, &u), TF_OK);
    assert_rel(u, 1e40, 1e-15);
    assert_int_equal(tf_paper_unit("1", &v, &u), TF_OK);
    assert_rel(u, 1.0, 0.0);
    assert_int_equal(tf_paper_unit("1.2.3", &v, &u), TF_EPARSE);
    assert_int_equal(tf_paper_unit("e5", &v, &u), TF_EPARSE);
    assert_int_equal(tf_paper_unit("3x", &v, &u), TF_EPARSE);
    memset(&c, 0, sizeof c);
    tf_paper_unit("2.8e34", &c.printed, &c.unit);
    assert_int_equal(tf_paper_classify(&c, 0.0, 1), TF_PAPER_ROUNDOFF);
    assert_int_equal(tf_paper_classify(&c, 0.0, 0), TF_PAPER_DIFFER);
    assert_int_equal(tf_paper_classify(&c, 2.89e34, 0), TF_PAPER_MATCH);
    assert_int_equal(tf_paper_classify(&c, 2.91e34, 0), TF_PAPER_DIFFER);
    assert_int_equal(tf_paper_builtin(&p, err), TF_OK);
    assert_int_equal(p->n, 137);
    tf_paper_free(p);
    assert_int_equal(tf_paper_parse("figure\toutput\n21\tseat\tnum\tx\t1\n", 33, "t.tsv", &p, err),
                     TF_EPARSE);
    assert_string_equal(err, "t.tsv:2: bad power");
    assert_null(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_mass),         cmocka_unit_test(test_two_mass_chain),
        cmocka_unit_test(test_floating_pair),    cmocka_unit_test(test_damper_only),
        cmocka_unit_test(test_paper_model),      cmocka_unit_test(test_big_models),
        cmocka_unit_test(test_paper_rosenbrock), cmocka_unit_test(test_poly),
        cmocka_unit_test(test_paper_rule),       cmocka_unit_test(test_for_quantity),
        cmocka_unit_test(test_modal_poles),      cmocka_unit_test(test_modal_real_pair_in_cluster),
        cmocka_unit_test(test_modal_fallback),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
