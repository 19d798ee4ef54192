/* test_drive.c: the drive (drive.h, driveresp.h): held body, force model rows, values, zpk, lti. */
#include "testutil.h"

#include "tfgen/drive.h"
#include "tfgen/driveresp.h"
#include "tfgen/freqresp.h"
#include "tfgen/ltitime.h"

/* A mass on a spring and damper to a moving base, with non-round numbers. */
#define BASE_M 12.345
#define BASE_K 3171.9
#define BASE_C 41.37
static const char base_model[] = "units si\nmass m 12.345\nlink L m ground 3171.9 41.37\n"
                                 "motion ground\noutput m rel:m:ground link:L reaction\n";

static tf_drive *drive_of(const tf_model *m)
{
    tf_drive *d = NULL;
    char err[TF_ERRLEN] = "";
    int rc = tf_drive_build(m, m->output, m->n_output, &d, err);

    if (rc != TF_OK)
        print_error("tf_drive_build: %s\n", err);
    assert_int_equal(rc, TF_OK);
    return d;
}

/* The paper's seat driven: the held body loses the seat, link L becomes a
 * driven link to ground at the pelvis, and the rows are what the outputs
 * say in the force model's states. */
static void test_rigid_seat_rows(void **state)
{
    tf_model *m = paper_model();
    tf_out out[3];
    tf_drive *d;
    char err[TF_ERRLEN];
    const double *row;
    size_t n, i, l, pelvis = 1, lumbar = 3;
    double sum = 0.0;

    (void)state;
    assert_int_equal(tf_model_set_input(m, "motion:seat", err), TF_OK);
    assert_int_equal(tf_model_parse_output(m, "rel:pelvis:lumbar", &out[0], err), TF_OK);
    assert_int_equal(tf_model_parse_output(m, "link:B", &out[1], err), TF_OK);
    assert_int_equal(tf_model_parse_output(m, "reaction", &out[2], err), TF_OK);
    assert_int_equal(tf_drive_build(m, out, 3, &d, err), TF_OK);
    assert_int_equal(d->held->n_mass, 11);
    assert_string_equal(d->held->mass[0].name, "pelvis");
    assert_int_equal(d->hss->n, 22);
    assert_int_equal(d->fss->p, 4); /* the outputs, then the seat's displacement */
    for (l = 0; l < d->held->n_link; l++)
        if (strcmp(d->held->link[l].name, "L") == 0) {
            assert_int_equal(d->held->link[l].b, TF_GROUND);
            assert_int_equal(d->hdriven[l], 1);
        } else {
            assert_int_equal(d->hdriven[l], 0);
        }
    assert_rel(d->kd[0], 2550.0 * 9.81, 1e-15);
    assert_rel(d->cd[0], 37.8 * 9.81, 1e-15);
    n = d->fss->n;
    row = d->fss->c; /* rel: +1 at the pelvis, -1 at the lumbar spine */
    for (i = 0; i < n; i++)
        sum += fabs(row[i]);
    assert_true(row[2 * pelvis + 1] == 1.0 && row[2 * lumbar + 1] == -1.0 && sum == 2.0);
    assert_int_equal(d->fss->output[0], TF_NO_PICK);
    assert_rel(d->fk[1], 5364.0 * 9.81, 1e-15);
    assert_rel(d->fc[1], 365.1 * 9.81, 1e-15);
    row = d->fss->c + 2 * n; /* reaction: L's k and c, seat minus pelvis */
    assert_rel(row[1], 2550.0 * 9.81, 1e-15);
    assert_rel(row[2 * pelvis + 1], -2550.0 * 9.81, 1e-15);
    assert_rel(row[0], 37.8 * 9.81, 1e-15);
    assert_rel(row[2 * pelvis], -37.8 * 9.81, 1e-15);
    assert_int_equal(d->fss->output[3], 0); /* the seat's displacement, a pick */
    tf_drive_free(d);
    tf_model_free(m);
}

/* The closed forms of the mass on a moving base at a few frequencies. */
static void test_base_closed_forms(void **state)
{
    tf_model *m = parse_model(base_model);
    tf_drive *d = drive_of(m);
    tf_driveresp *acc = NULL, *disp = NULL;
    double complex ha[4], hd[4];
    static const double f[] = {0.013, 0.7, 2.53, 9.1, 777.0};
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    assert_int_equal(tf_driveresp_alloc(d, TF_ACC, &acc, err), TF_OK);
    assert_int_equal(tf_driveresp_alloc(d, TF_DISP, &disp, err), TF_OK);
    for (i = 0; i < sizeof f / sizeof f[0]; i++) {
        double w = 2.0 * M_PI * f[i];
        double complex s = CMPLX(0.0, w), den = BASE_M * s * s + BASE_C * s + BASE_K;
        double complex t = (BASE_K + BASE_C * s) / den, rel = -BASE_M / den;

        assert_int_equal(tf_driveresp_eval(acc, w, ha, err), TF_OK);
        assert_int_equal(tf_driveresp_eval(disp, w, hd, err), TF_OK);
        assert_crel(ha[0], t, 1e-13);                            /* transmissibility */
        assert_crel(hd[1], rel, 1e-13);                          /* relative displacement */
        assert_crel(ha[2], (BASE_K + BASE_C * s) * rel, 1e-13);  /* the link's force */
        assert_crel(ha[3], -(BASE_K + BASE_C * s) * rel, 1e-13); /* the reaction */
        assert_crel(ha[1], s * s * rel, 1e-13);                  /* relative acceleration */
    }
    tf_driveresp_free(acc);
    tf_driveresp_free(disp);
    tf_drive_free(d);
    tf_model_free(m);
}

/* The factored form: T = (c/m) (s + k/c) / (s^2 + (c/m) s + k/m); the
 * displacement per acceleration has two more poles at exactly 0, and the
 * relative displacement -1 / (s^2 + ...) has two compensating zeros at 0. */
static void test_base_zpk(void **state)
{
    tf_model *m = parse_model(base_model);
    tf_drive *d = drive_of(m);
    tf_zpk *z = NULL;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_drive_zpk(d, TF_ACC, &z, err), TF_OK);
    assert_int_equal(z->n, 2);
    assert_int_equal(z->n_zero[0], 1);
    assert_rel(z->gain[0], BASE_C / BASE_M, 1e-13);
    assert_rel(creal(z->zero[0]), -BASE_K / BASE_C, 1e-13);
    assert_rel(creal(z->pole[0]) * 2.0, -BASE_C / BASE_M, 1e-13);
    tf_zpk_free(z);
    assert_int_equal(tf_drive_zpk(d, TF_DISP, &z, err), TF_OK);
    assert_int_equal(z->n, 4);
    assert_int_equal(z->n_zero_poles, 2);
    assert_true(z->pole[0] == 0.0 && z->pole[1] == 0.0);
    assert_int_equal(z->n_zero[1], 2); /* rel: s^2 over the shared s^2 */
    assert_true(z->zero[z->n] == 0.0 && z->zero[z->n + 1] == 0.0);
    assert_rel(z->gain[1], -1.0, 1e-15);
    tf_zpk_free(z);
    tf_drive_free(d);
    tf_model_free(m);
}

/* The step response of the relative displacement: the base's unit
 * acceleration is a constant force -m on the mass relative to it, so
 * y(t) = -(m/k) (1 - e^(-zeta wn t) (cos wd t + zeta / sqrt(1 - zeta^2) sin wd t)). */
static void test_base_step(void **state)
{
    tf_model *m = parse_model(base_model);
    tf_drive *d = drive_of(m);
    tf_lti *s = NULL;
    double y[201 * 4], dt = 0.005, wn = sqrt(BASE_K / BASE_M);
    double zeta = BASE_C / (2.0 * sqrt(BASE_K * BASE_M)), wd = wn * sqrt(1.0 - zeta * zeta);
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    assert_int_equal(tf_drive_lti(d, TF_DISP, &s, err), TF_OK);
    assert_int_equal(s->n, 4); /* the mass, the base's velocity and displacement */
    assert_int_equal(tf_lti_time(s, TF_LTI_STEP, 1.0, 0.0, dt, 201, y, NULL, err), TF_OK);
    for (i = 0; i < 201; i++) {
        double t = dt * (double)i;
        double want = -(BASE_M / BASE_K) *
                      (1.0 - exp(-zeta * wn * t) *
                                 (cos(wd * t) + zeta / sqrt(1.0 - zeta * zeta) * sin(wd * t)));

        assert_abs(y[i * 4 + 1], want, 1e-12 * BASE_M / BASE_K);
        /* the absolute displacement: the base's t^2 / 2 plus it */
        assert_abs(y[i * 4 + 0], 0.5 * t * t + want, 1e-12);
    }
    tf_lti_free(s);
    tf_drive_free(d);
    tf_model_free(m);
}

/* Outputs that cannot be responses are refused with their names. */
static void test_refusals(void **state)
{
    tf_model *m = parse_model("mass a 1.5\nmass b 2.5\nmass c 1\nlink l a b 100 1\n"
                              "link g c ground 1 1\nmotion a\noutput b\n");
    tf_drive *d = (tf_drive *)1;
    tf_out o;
    char err[TF_ERRLEN];

    (void)state;
    o.kind = TF_OUT_MASS;
    o.a = 0;
    o.b = 0;
    assert_int_equal(tf_drive_build(m, &o, 1, &d, err), TF_EINPUT);
    assert_null(d);
    assert_non_null(strstr(err, "output 'a' is the input's own motion"));
    o.a = 2;
    assert_int_equal(tf_drive_build(m, &o, 1, &d, err), TF_EINPUT);
    assert_non_null(strstr(err, "output 'c': no link path joins it to the input"));
    tf_model_free(m);
}

/* A branched chain of nine masses with a loop (x1), non-round values,
 * lightly damped (zeta about 0.01 to 0.1), for the slopes below. */
static const char chain_model[] =
    "units si\n"
    "mass m0 3.17\nmass m1 1.29\nmass m2 7.43\nmass m3 0.861\nmass m4 5.02\n"
    "mass m5 2.37\nmass m6 0.493\nmass m7 4.41\nmass m8 1.83\n"
    "link g m0 ground 4210 3.7\nlink l1 m0 m1 1730 1.9\nlink l2 m1 m2 9120 6.3\n"
    "link l3 m1 m3 612 0.43\nlink l4 m2 m4 2840 11.2\nlink l5 m3 m5 15300 2.2\n"
    "link l6 m4 m6 388 0.71\nlink l7 m5 m7 5170 4.9\nlink l8 m6 m8 1290 1.35\n"
    "link x1 m2 m7 733 0.58\nforce m0\noutput m3\n";

/* The Hessenberg slope the drive's peak search once used: d ln y_k / d ln
 * w from the force model's rows, w R' / R with R' = -j g (freqresp.h),
 * plus the factor's and less the driven node's row for a motion. */
static double complex hess_dlog(const tf_drive *d, tf_freqresp *f, size_t k, tf_quantity q,
                                double w)
{
    double complex r[8], g[8];
    char err[TF_ERRLEN];
    double complex l, fac = CMPLX(d->fk[k], w * d->fc[k]);

    assert_true(d->fss->p <= 8);
    assert_int_equal(tf_freqresp_eval_deriv(f, w, r, g, err), TF_OK);
    l = tf_drive_power(d, k, q) + CMPLX(0.0, w * d->fc[k]) / fac + w * (-I * g[k]) / r[k];
    if (d->motion)
        l -= w * (-I * g[d->p]) / r[d->p];
    return l;
}

/* ln |y_k| at w, certified. */
static double log_gain(tf_driveresp *r, size_t k, double w)
{
    double db, slope;
    char err[TF_ERRLEN] = "";
    int rc = tf_driveresp_gain(r, k, w, &db, NULL, err);

    if (rc != TF_OK)
        print_error("tf_driveresp_gain: %s\n", err);
    assert_int_equal(rc, TF_OK);
    (void)slope;
    return db * (M_LN10 / 20.0);
}

/* d ln |y_k| / d ln w by central differences in ln w, extrapolated
 * (Richardson: error of order delta^4). */
static double fd_slope(tf_driveresp *r, size_t k, double w)
{
    const double delta = 1e-5;
    double d1 = (log_gain(r, k, w * exp(delta)) - log_gain(r, k, w * exp(-delta))) / (2.0 * delta);
    double d2 =
        (log_gain(r, k, w * exp(0.5 * delta)) - log_gain(r, k, w * exp(-0.5 * delta))) / delta;

    return (4.0 * d2 - d1) / 3.0;
}

/* The slopes of one drive (input in, outputs outs) at frequencies around
 * and between its resonances: the sparse d ln y / d ln w against the
 * certified gain's finite differences and the Hessenberg derivative; the
 * search's uncertified gains (grid, step) against the certified ones. */
static void check_slopes(const char *in, const char *const *outs, size_t p)
{
    static const double fhz[] = {0.137, 0.93, 2.71, 4.4, 6.83, 9.6, 13.1, 27.0, 61.0, 210.0};
    static const tf_quantity qs[] = {TF_DISP, TF_ACC};
    tf_model *m = parse_model(chain_model);
    tf_out out[8];
    tf_drive *d = NULL;
    tf_freqresp *f = NULL;
    char err[TF_ERRLEN] = "";
    size_t i, k, iq;

    assert_true(p <= 8);
    assert_int_equal(tf_model_set_input(m, in, err), TF_OK);
    for (k = 0; k < p; k++)
        assert_int_equal(tf_model_parse_output(m, outs[k], &out[k], err), TF_OK);
    assert_int_equal(tf_drive_build(m, out, p, &d, err), TF_OK);
    assert_int_equal(tf_freqresp_alloc(d->fss, TF_FREQ_HESS, &f, err), TF_OK);
    for (iq = 0; iq < 2; iq++) {
        tf_driveresp *r = NULL;

        assert_int_equal(tf_driveresp_alloc(d, qs[iq], &r, err), TF_OK);
        for (i = 0; i < sizeof fhz / sizeof fhz[0]; i++) {
            double w = 2.0 * M_PI * fhz[i];
            double complex h[8], dl[8];

            assert_int_equal(tf_driveresp_eval_deriv(r, w, h, dl, err), TF_OK);
            for (k = 0; k < p; k++) {
                double s = creal(dl[k]), fd, db, dbg, sg, dbs, ss;

                if (d->unit[k]) {
                    assert_true(dl[k] == 0.0);
                    continue;
                }
                assert_crel(dl[k], hess_dlog(d, f, k, qs[iq], w), 1e-9);
                fd = fd_slope(r, k, w);
                if (fabs(s - fd) > 1e-7 * (1.0 + fabs(fd)))
                    print_error("%s, %s at %g Hz: slope %.17g, finite differences %.17g\n", in,
                                outs[k], fhz[i], s, fd);
                assert_true(fabs(s - fd) <= 1e-7 * (1.0 + fabs(fd)));
                assert_int_equal(tf_driveresp_gain(r, k, w, &db, NULL, err), TF_OK);
                assert_int_equal(tf_driveresp_grid_gain(r, k, w, &dbg, &sg, err), TF_OK);
                assert_abs(dbg, db, 1e-8);
                assert_true(fabs(sg - s) <= 1e-7 * (1.0 + fabs(s)));
                assert_int_equal(tf_driveresp_step_gain(r, k, w, &dbs, &ss, err), TF_OK);
                assert_abs(dbs, db, 1e-10);
                assert_true(fabs(ss - s) <= 1e-9 * (1.0 + fabs(s)));
            }
        }
        tf_driveresp_free(r);
    }
    tf_freqresp_free(f);
    tf_drive_free(d);
    tf_model_free(m);
}

/* The sparse slopes of a moving frame, of a driven mass and of a force
 * with relative and link outputs: every kind of output. */
static void test_slopes_ground(void **state)
{
    static const char *const outs[] = {"m3", "rel:m2:m6", "link:l4", "reaction", "m8"};

    (void)state;
    check_slopes("motion:ground", outs, 5);
}

static void test_slopes_mass(void **state)
{
    static const char *const outs[] = {"m1", "rel:m0:m7", "link:l2", "reaction", "link:x1"};

    (void)state;
    check_slopes("motion:m4", outs, 5);
}

static void test_slopes_force(void **state)
{
    static const char *const outs[] = {"rel:m2:m5", "link:l3", "m7", "reaction", "rel:m8:ground"};

    (void)state;
    check_slopes("force:m0", outs, 5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rigid_seat_rows), cmocka_unit_test(test_base_closed_forms),
        cmocka_unit_test(test_base_zpk),        cmocka_unit_test(test_base_step),
        cmocka_unit_test(test_refusals),        cmocka_unit_test(test_slopes_ground),
        cmocka_unit_test(test_slopes_mass),     cmocka_unit_test(test_slopes_force),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
