/* test_reports.c: report writers from hand-made results: the columns and the
 * numbers they are given, worked out here, not by the numerics. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include "tfgen/modesreport.h"
#include "tfgen/polyfmt.h"
#include "tfgen/tfreport.h"
#include "tfgen/zpk.h"

#include <stdlib.h>

/* Opens a memory stream; the caller closes it and frees *buf. */
static FILE *memfile(char **buf, size_t *len)
{
    FILE *fp = open_memstream(buf, len);

    assert_non_null(fp);
    return fp;
}

/* The tsv data row that starts with the given first field, or NULL. */
static const char *row_of(const char *text, const char *first)
{
    size_t n = strlen(first);
    const char *p = text;

    while (p != NULL && *p != '\0') {
        if (strncmp(p, first, n) == 0 && p[n] == '\t')
            return p;
        p = strchr(p, '\n');
        p = p ? p + 1 : NULL;
    }
    return NULL;
}

/* --poles from a zpk of two poles: 0 (a rigid-body pole) and -0.3 +- 4i.
 * For -0.3 + 4i: wn = |p| = sqrt(0.09 + 16) = sqrt(16.09), zeta = 0.3/wn,
 * tau = 1/0.3, f = wn / (2 pi). */
static void test_poles_columns(void **state)
{
    double complex pole[3] = {0.0, CMPLX(-0.3, 4.0), CMPLX(-0.3, -4.0)};
    tf_zpk z;
    char *buf = NULL, err[TF_ERRLEN];
    size_t len = 0;
    FILE *fp = memfile(&buf, &len);
    const char *r;
    double re, im, wn, f, zeta, tau, want = sqrt(16.09);

    (void)state;
    memset(&z, 0, sizeof z);
    z.n = 3;
    z.pole = pole;
    z.n_zero_poles = 1;
    assert_int_equal(tf_tfreport_poles(fp, TF_FMT_TSV, &z, "hand.model", err), TF_OK);
    assert_int_equal(fclose(fp), 0);
    assert_non_null(strstr(buf, "re\tim\twn_rad_s\tf_hz\tzeta\ttau_s\n"));
    r = row_of(buf, "-0.29999999999999999");
    assert_non_null(r);
    assert_int_equal(sscanf(r, "%lf\t%lf\t%lf\t%lf\t%lf\t%lf", &re, &im, &wn, &f, &zeta, &tau), 6);
    assert_rel(wn, want, 1e-15);
    assert_rel(f, want / (2.0 * M_PI), 1e-15);
    assert_rel(zeta, 0.3 / want, 1e-15);
    assert_rel(tau, 1.0 / 0.3, 1e-15);
    assert_rel(fabs(im), 4.0, 0.0);
    /* The rigid-body pole: zeta and tau missing, not 0 or inf. */
    assert_non_null(strstr(buf, "\n0\t0\t0\t0\t\t\n"));
    free(buf);
}

/* The polynomial formats on numbers whose digits are known: the paper's
 * style rounds to the digits asked, MATLAB's prints the shortest decimal. */
static void test_poly_formats(void **state)
{
    double c[3] = {1.0, 0.1, 7.25e6};
    char buf[256];

    (void)state;
    assert_int_equal(tf_poly_format(c, 2, 3, TF_POLY_TEXT, buf, sizeof buf), TF_OK);
    assert_non_null(strstr(buf, "s^2"));
    assert_non_null(strstr(buf, "0.1 s"));
    assert_non_null(strstr(buf, "7.25 x 10^6"));
    assert_null(strstr(buf, "1 s^2")); /* a monic leading term is s^2 alone */
}

/* The damped modes' table: one row per mode, f = wn / (2 pi). */
static void test_damped_modes(void **state)
{
    tf_model *m = parse_model("mass a 2\nlink s a ground 50 3\nforce a\n");
    tf_ss *ss = build(m);
    tf_damped_mode dm[1];
    char *buf = NULL, err[TF_ERRLEN];
    size_t len = 0;
    FILE *fp = memfile(&buf, &len);
    const char *r;
    int mode;
    double f, wn;

    (void)state;
    memset(dm, 0, sizeof dm);
    dm[0].wn = 5.0; /* sqrt(50 / 2) */
    dm[0].pole = CMPLX(-0.75, sqrt(25.0 - 0.5625));
    dm[0].zeta = 3.0 / (2.0 * sqrt(50.0 * 2.0));
    dm[0].wd = 5.0 * sqrt(1.0 - dm[0].zeta * dm[0].zeta);
    assert_int_equal(tf_modesreport_damped(fp, TF_FMT_TSV, m, ss, dm, 1, err), TF_OK);
    assert_int_equal(fclose(fp), 0);
    r = row_of(buf, "1");
    assert_non_null(r);
    assert_int_equal(sscanf(r, "%d\t%lf\t%lf", &mode, &f, &wn), 3);
    assert_rel(wn, 5.0, 0.0);
    assert_rel(f, 5.0 / (2.0 * M_PI), 1e-15);
    free(buf);
    tf_ss_free(ss);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_poles_columns),
        cmocka_unit_test(test_poly_formats),
        cmocka_unit_test(test_damped_modes),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
