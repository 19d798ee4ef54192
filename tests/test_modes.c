/* test_modes.c: undamped and damped modes against closed forms and an independent QZ solution. */
#include "testutil.h"

#include "tfgen/modes.h"
#include "tfgen/ss.h"

#include <lapacke.h>
#include <stdlib.h>

/* Closed forms of one to three masses: dsygv is accurate to a few ulp of
 * the largest eigenvalue. */
#define CLOSED_TOL 1e-12

/* The accuracy promised for --modes: frequencies and shapes agree with an
 * independent generalized eigen-solution to 1e-9 relative. */
#define ORACLE_TOL 1e-9

static tf_modes *modes_of(const tf_model *m, const tf_ss *ss)
{
    tf_modes *md = NULL;
    char err[TF_ERRLEN] = "";
    int rc = tf_modes_build(m, ss, &md, err);

    if (rc != TF_OK)
        print_error("modes: %s\n", err);
    assert_int_equal(rc, TF_OK);
    return md;
}

/* The normalisation of modes.h, written again for the test: max |x| = 1,
 * the first of the largest components positive. */
static void normalise(double *x, size_t n)
{
    double big = 0.0, s;
    size_t i, lead = 0;

    for (i = 0; i < n; i++)
        big = fmax(big, fabs(x[i]));
    for (i = 0; i < n; i++)
        if (fabs(x[i]) >= (1.0 - 1e-9) * big) {
            lead = i;
            break;
        }
    s = (x[lead] < 0.0 ? -1.0 : 1.0) / big;
    for (i = 0; i < n; i++)
        x[i] *= s;
}

/* max_i |got_i - want_i| <= tol max_i |want_i| */
static void assert_vec(const double *got, const double *want, size_t n, double tol)
{
    double num = 0.0, den = 0.0;
    size_t i;

    for (i = 0; i < n; i++) {
        num = fmax(num, fabs(got[i] - want[i]));
        den = fmax(den, fabs(want[i]));
    }
    if (!(num <= tol * den)) {
        for (i = 0; i < n; i++)
            print_error("  [%zu] got %.17g want %.17g\n", i, got[i], want[i]);
    }
    assert_true(num <= tol * den);
}

static void test_one_mass(void **state)
{
    tf_model *m = parse_model("units si\nmass m 3.17\nlink s m ground 1234.5 7.7\nforce m\n"
                              "output m\n");
    tf_ss *ss = build_first(m);
    tf_modes *md = modes_of(m, ss);

    (void)state;
    assert_int_equal(md->n, 1);
    assert_int_equal(md->n_rigid, 0);
    assert_rel(md->wn[0], sqrt(1234.5 / 3.17), CLOSED_TOL);
    assert_true(md->shape[0] == 1.0);
    assert_rel(md->modal_mass[0], 3.17, 1e-15);
    tf_modes_free(md);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* ground -k1- m1 -k2- m2: m1 m2 l^2 - ((k1 + k2) m2 + k2 m1) l + k1 k2 = 0,
 * shape (1, (k1 + k2 - l m1) / k2). */
static void test_two_masses(void **state)
{
    tf_model *m = parse_model("units si\nmass a 2.3\nmass b 0.71\nlink p a ground 1530 4\n"
                              "link q a b 870 2.5\nforce a\noutput b\n");
    double m1 = 2.3, m2 = 0.71, k1 = 1530.0, k2 = 870.0;
    double qa = m1 * m2, qb = -((k1 + k2) * m2 + k2 * m1), qc = k1 * k2;
    double disc = sqrt(qb * qb - 4.0 * qa * qc);
    /* The smaller root without cancellation: l1 = 2c / (-b + disc). */
    double lam[2] = {2.0 * qc / (-qb + disc), (-qb + disc) / (2.0 * qa)};
    tf_ss *ss = build_first(m);
    tf_modes *md = modes_of(m, ss);
    size_t j;

    (void)state;
    assert_int_equal(md->n_rigid, 0);
    for (j = 0; j < 2; j++) {
        double want[2] = {1.0, (k1 + k2 - lam[j] * m1) / k2};

        normalise(want, 2);
        assert_rel(md->wn[j], sqrt(lam[j]), CLOSED_TOL);
        assert_vec(md->shape + 2 * j, want, 2, CLOSED_TOL);
        assert_rel(md->modal_mass[j], m1 * want[0] * want[0] + m2 * want[1] * want[1], 1e-12);
    }
    /* The first mode moves both masses in phase, the second against. */
    assert_true(md->shape[0] > 0.0 && md->shape[1] > 0.0);
    assert_true(md->shape[2] * md->shape[3] < 0.0);
    tf_modes_free(md);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* A floating pair: the rigid mode is exactly 0 with shape (1, 1); the
 * elastic one has w^2 = k (1/m1 + 1/m2) and shape (1, -m1/m2). */
static void test_floating_pair(void **state)
{
    tf_model *m = parse_model("units si\nmass a 3.71\nmass b 1.29\nlink j a b 517.3 2.9\n"
                              "force a\noutput b\n");
    double want[2] = {1.0, -3.71 / 1.29};
    tf_ss *ss = build_first(m);
    tf_modes *md = modes_of(m, ss);

    (void)state;
    assert_int_equal(md->n_rigid, 1);
    assert_true(md->wn[0] == 0.0);
    assert_true(md->shape[0] == 1.0 && md->shape[1] == 1.0);
    assert_rel(md->modal_mass[0], 5.0, 1e-15);
    normalise(want, 2);
    assert_true(want[1] == 1.0); /* the lighter mass moves most */
    assert_rel(md->wn[1], sqrt(517.3 * (1.0 / 3.71 + 1.0 / 1.29)), CLOSED_TOL);
    assert_vec(md->shape + 2, want, 2, CLOSED_TOL);
    tf_modes_free(md);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* A part held to ground by a damper alone is spring-free: K has a null
 * vector over it although nothing floats.  Masses a -spring- b, a -damper-
 * ground, c -spring- ground and c -damper- a: the rigid mode is (1, 1, 0);
 * the others are kab (1/ma + 1/mb) and kc / mc. */
static void test_damper_grounded(void **state)
{
    tf_model *m = parse_model("units si\nmass a 1.7\nmass b 0.93\nmass c 2.2\n"
                              "link ab a b 410 0\nlink ag a ground 0 3.3\n"
                              "link cg c ground 2900 1.1\nlink ca c a 0 0.8\nforce a\n"
                              "output b\n");
    double w_ab = sqrt(410.0 * (1.0 / 1.7 + 1.0 / 0.93)), w_c = sqrt(2900.0 / 2.2);
    tf_ss *ss = build_first(m);
    tf_modes *md = modes_of(m, ss);

    (void)state;
    assert_int_equal(ss->n_floating, 0);
    assert_int_equal(md->n_rigid, 1);
    assert_true(md->wn[0] == 0.0);
    assert_true(md->shape[0] == 1.0 && md->shape[1] == 1.0 && md->shape[2] == 0.0);
    assert_rel(md->wn[1], w_ab, CLOSED_TOL); /* 26.0 < 36.3 rad/s */
    assert_rel(md->wn[2], w_c, CLOSED_TOL);
    assert_true(fabs(md->shape[3 + 2]) < 1e-12); /* the a-b mode leaves c still */
    assert_true(md->shape[6 + 2] == 1.0);
    tf_modes_free(md);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* The paper model against the QZ algorithm on the pencil (K, M)
 * (LAPACKE_dggev: no symmetry, no Cholesky factor of M), shapes
 * normalised the same way. */
static void test_paper_vs_qz(void **state)
{
    tf_model *m = NULL;
    tf_ss *ss;
    tf_modes *md;
    size_t n, i, j, *order;
    lapack_int ln;
    double *k, *mm, *ar, *ai, *be, *vr, *lam, worst_f = 0.0, worst_s = 0.0;

    (void)state;
    m = paper_model();
    ss = build_first(m);
    md = modes_of(m, ss);
    n = md->n;
    ln = (lapack_int)n;
    k = malloc(n * n * sizeof *k);
    mm = calloc(n * n, sizeof *mm);
    ar = malloc(n * sizeof *ar);
    ai = malloc(n * sizeof *ai);
    be = malloc(n * sizeof *be);
    vr = malloc(n * n * sizeof *vr);
    lam = malloc(n * sizeof *lam);
    order = malloc(n * sizeof *order);
    memcpy(k, ss->kmat, n * n * sizeof *k);
    for (i = 0; i < n; i++)
        mm[i + i * n] = ss->mvec[i];
    assert_int_equal(
        LAPACKE_dggev(LAPACK_COL_MAJOR, 'N', 'V', ln, k, ln, mm, ln, ar, ai, be, NULL, ln, vr, ln),
        0);
    for (i = 0; i < n; i++) {
        assert_true(ai[i] == 0.0);
        lam[i] = ar[i] / be[i];
        order[i] = i;
    }
    for (i = 0; i < n; i++) /* selection sort by lambda */
        for (j = i + 1; j < n; j++)
            if (lam[order[j]] < lam[order[i]]) {
                size_t t = order[i];

                order[i] = order[j];
                order[j] = t;
            }
    assert_int_equal(md->n_rigid, 1);
    assert_true(md->wn[0] == 0.0);
    assert_true(fabs(lam[order[0]]) < 1e-9 * lam[order[n - 1]]);
    for (i = 0; i < n; i++)
        assert_true(md->shape[i] == 1.0);
    for (j = 1; j < n; j++) {
        double *v = vr + order[j] * n, ef, es = 0.0, den = 0.0;

        normalise(v, n);
        ef = fabs(md->wn[j] - sqrt(lam[order[j]])) / sqrt(lam[order[j]]);
        for (i = 0; i < n; i++) {
            es = fmax(es, fabs(md->shape[i + j * n] - v[i]));
            den = fmax(den, fabs(v[i]));
        }
        worst_f = fmax(worst_f, ef);
        worst_s = fmax(worst_s, es / den);
        assert_true(ef < ORACLE_TOL);
        assert_true(es < ORACLE_TOL * den);
    }
    print_message("    paper model vs dggev: frequencies %.2e, shapes %.2e (relative)\n", worst_f,
                  worst_s);
    /* The first elastic mode: 3.967 Hz (section 4.3 prints no table). */
    assert_true(md->wn[1] / (2.0 * M_PI) > 3.9 && md->wn[1] / (2.0 * M_PI) < 4.0);
    free(k);
    free(mm);
    free(ar);
    free(ai);
    free(be);
    free(vr);
    free(lam);
    free(order);
    tf_modes_free(md);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* One mass: one damped mode, p = -zeta wn + j wn sqrt(1 - zeta^2). */
static void test_damped_one_mass(void **state)
{
    tf_model *m = parse_model("units si\nmass m 3.17\nlink s m ground 1234.5 7.7\nforce m\n"
                              "output m\n");
    tf_ss *ss = build_first(m);
    tf_damped_mode *dm = NULL;
    size_t count = 0;
    char err[TF_ERRLEN] = "";
    double wn = sqrt(1234.5 / 3.17), zeta = 7.7 / (2.0 * sqrt(1234.5 * 3.17));

    (void)state;
    assert_int_equal(tf_modes_damped(ss, &dm, &count, err), TF_OK);
    assert_int_equal(count, 1);
    assert_rel(dm[0].wn, wn, 1e-13);
    assert_rel(dm[0].zeta, zeta, 1e-12);
    assert_rel(dm[0].wd, wn * sqrt(1.0 - zeta * zeta), 1e-13);
    free(dm);
    tf_ss_free(ss);
    tf_model_free(m);
}

/* A floating pair: the rigid row (wn 0, zeta undefined), then the relative
 * vibration mu r'' + c r' + k r = 0; the paper model: 1 rigid row, 16 real
 * poles and 3 pairs (22 nonzero poles). */
static void test_damped_floating(void **state)
{
    tf_model *m = parse_model("units si\nmass a 3.71\nmass b 1.29\nlink j a b 517.3 2.9\n"
                              "force a\noutput b\n");
    tf_ss *ss = build_first(m);
    tf_damped_mode *dm = NULL;
    size_t count = 0, j, pairs = 0;
    char err[TF_ERRLEN] = "";
    double mu = 3.71 * 1.29 / 5.0, wn = sqrt(517.3 / mu), zeta = 2.9 / (2.0 * sqrt(517.3 * mu));

    (void)state;
    assert_int_equal(tf_modes_damped(ss, &dm, &count, err), TF_OK);
    assert_int_equal(count, 2);
    assert_true(dm[0].wn == 0.0 && isnan(dm[0].zeta));
    assert_rel(dm[1].wn, wn, 1e-12);
    assert_rel(dm[1].zeta, zeta, 1e-11);
    free(dm);
    tf_ss_free(ss);
    tf_model_free(m);
    m = NULL;
    m = paper_model();
    ss = build_first(m);
    assert_int_equal(tf_modes_damped(ss, &dm, &count, err), TF_OK);
    assert_int_equal(count, 20);
    for (j = 1; j < count; j++) {
        assert_true(dm[j].wn >= dm[j - 1].wn);
        if (dm[j].wd > 0.0)
            pairs++;
    }
    assert_int_equal(pairs, 3);
    free(dm);
    tf_ss_free(ss);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_mass),        cmocka_unit_test(test_two_masses),
        cmocka_unit_test(test_floating_pair),   cmocka_unit_test(test_damper_grounded),
        cmocka_unit_test(test_paper_vs_qz),     cmocka_unit_test(test_damped_one_mass),
        cmocka_unit_test(test_damped_floating),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
