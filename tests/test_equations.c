/* test_equations.c: generated equations against hand-written text and the assembled M, B, K. */
#include "testutil.h"

#include "tfgen/equations.h"
#include "tfgen/ss.h"

#include <stdlib.h>

/* The output of tf_equations_write as a new string (free()). */
static char *equations(const tf_model *m, tf_eq_style style)
{
    char *buf = NULL, err[TF_ERRLEN] = "";
    size_t len = 0;
    FILE *fp = open_memstream(&buf, &len);
    int rc;

    assert_non_null(fp);
    rc = tf_equations_write(fp, m, style, err);
    if (rc != TF_OK)
        print_error("tf_equations_write: %s\n", err);
    assert_int_equal(rc, TF_OK);
    assert_int_equal(fclose(fp), 0);
    return buf;
}

static void assert_contains(const char *text, const char *want)
{
    if (strstr(text, want) == NULL) {
        print_error("missing: %s\n", want);
        fail();
    }
}

/*
 * Parallel links between one pair (top, par), a pure spring (par: c = 0)
 * and a pure damper (dmp: k = 0) whose missing terms are left out, ground
 * links on the force mass and on a body mass, a name with '_'.  Written by
 * hand from Newton's law for each mass.
 */
static const char small_model[] = "mass s 2.5\nmass a 1.25\nmass b_2 3\nlink top s a 100 2\n"
                                  "link par a s 50 0\nlink dmp a b_2 0 4.5\n"
                                  "link g b_2 ground 7 0.5\nlink cush s ground 30 1\nforce s\n";

static void test_small_text(void **state)
{
    tf_model *m = parse_model(small_model);
    char *t = equations(m, TF_EQ_TEXT);

    (void)state;
    assert_contains(t, "equations:\n"
                       "  mass 1 (s):\n"
                       "    z1'' = 1/m1 (f - (Btop + Bcush) z1' - (Ktop + Kpar + Kcush) z1 + Btop "
                       "z2' + (Ktop + Kpar) z2)\n"
                       "  mass 2 (a):\n"
                       "    z2'' = 1/m2 (Btop z1' + (Ktop + Kpar) z1 - (Btop + Bdmp) z2' - (Ktop + "
                       "Kpar) z2 + Bdmp z3')\n"
                       "  mass 3 (b_2):\n"
                       "    z3'' = 1/m3 (Bdmp z2' - (Bdmp + Bg) z3' - Kg z3)\n");
    assert_contains(t, "equations with the numbers (SI):\n"
                       "  z1'' = 1/2.5 (f - 3 z1' - 180 z1 + 2 z2' + 150 z2)\n"
                       "  z2'' = 1/1.25 (2 z1' + 150 z1 - 6.5 z2' - 150 z2 + 4.5 z3')\n"
                       "  z3'' = 1/3 (4.5 z2' - 5 z3' - 7 z3)\n");
    assert_contains(t, "  M = diag(2.5, 1.25, 3) kg\n");
    assert_contains(t, "  B(1,1) = Btop + Bcush = 3\n  B(1,2) = -Btop = -2\n"
                       "  B(2,2) = Btop + Bdmp = 6.5\n  B(2,3) = -Bdmp = -4.5\n"
                       "  B(3,3) = Bdmp + Bg = 5\n");
    assert_contains(t, "  K(1,1) = Ktop + Kpar + Kcush = 180\n  K(1,2) = -(Ktop + Kpar) = -150\n"
                       "  K(2,2) = Ktop + Kpar = 150\n  K(3,3) = Kg = 7\n");
    assert_null(strstr(t, "K(2,3)"));
    assert_contains(t, "  top    s (1) - a (2): Ktop = 100 N/m, Btop = 2 N s/m\n");
    assert_contains(t, "  cush   s (1) - ground: Kcush = 30 N/m, Bcush = 1 N s/m\n");
    free(t);
    tf_model_free(m);
}

static void test_small_latex(void **state)
{
    tf_model *m = parse_model(small_model);
    char *t = equations(m, TF_EQ_LATEX);

    (void)state;
    assert_contains(t, "\\documentclass{article}");
    assert_contains(t, "\\ddot{z}_{1} &= \\frac{1}{m_{1}} \\left( f - \\left(B_{\\mathrm{top}} + "
                       "B_{\\mathrm{cush}}\\right) \\dot{z}_{1} - \\left(K_{\\mathrm{top}} + "
                       "K_{\\mathrm{par}} + K_{\\mathrm{cush}}\\right) z_{1} + B_{\\mathrm{top}} "
                       "\\dot{z}_{2} + \\left(K_{\\mathrm{top}} + K_{\\mathrm{par}}\\right) z_{2} "
                       "\\right) \\\\\n");
    assert_contains(t, "\\ddot{z}_{3} &= \\frac{1}{3} \\left( 4.5 \\dot{z}_{2} - 5 \\dot{z}_{3} - "
                       "7 z_{3} \\right)\n");
    assert_contains(t, "B_{g}");
    assert_contains(t, "(\\verb|b_2|)");
    assert_contains(t, "\\end{document}\n");
    free(t);
    tf_model_free(m);
}

/*
 * The paper model: the generated equations carry the corrections of
 * doc/paper.md ("The paper's equations and matrices"): pelvis KA z3
 * (printed KL z3), thorax through link E (printed BC, KC), [B] row 5 -BE,
 * row 8 BH + BG, row 11 -BJ and BJ + BK.
 */
static void test_paper_corrections(void **state)
{
    tf_model *m = NULL;
    char *t;

    (void)state;
    m = paper_model();
    t = equations(m, TF_EQ_TEXT);
    assert_contains(t, "z1'' = 1/m1 (f - BL z1' - KL z1 + BL z2' + KL z2)\n");
    assert_contains(t, "z2'' = 1/m2 (BL z1' + KL z1 - (BL + BA + BB) z2' - (KL + KA + KB) z2 + "
                       "BA z3' + KA z3 + BB z4' + KB z4)\n");
    assert_contains(t, "z7'' = 1/m7 (BE z5' + KE z5 - (BE + BI) z7' - (KE + KI) z7 + BI z9' + "
                       "KI z9)\n");
    assert_contains(t, "z5'' = 1/m5 (BC z3' + KC z3 - (BC + BE) z5' - (KC + KE) z5 + BE z7' + "
                       "KE z7)\n");
    assert_contains(t, "z9'' = 1/m9 (BF z6' + KF z6 + BI z7' + KI z7 - (BF + BI + BJ) z9' - "
                       "(KF + KI + KJ) z9 + BJ z11' + KJ z11)\n");
    assert_contains(t, "z11'' = 1/m11 (BJ z9' + KJ z9 - (BJ + BK) z11' - (KJ + KK) z11 + BK "
                       "z12' + KK z12)\n");
    assert_contains(t, "  B(5,7) = -BE = -292.338\n");
    assert_contains(t, "  B(8,8) = BH + BG = 7163.262\n");
    assert_contains(t, "  B(9,11) = -BJ = -3581.631\n");
    assert_contains(t, "  B(11,11) = BJ + BK = 7163.262\n");
    assert_contains(t, "  K(8,8) = KH + KG = 105241.68\n");
    assert_contains(t, "  K(2,3) = -KA = -877.1121\n");
    assert_null(strstr(t, "KL z3"));
    assert_null(strstr(t, "BC z5' + KC z5 - (BC + BI)"));
    assert_contains(t, "(file: k 2550, c 37.8 in kgf units)");
    free(t);
    tf_model_free(m);
}

/* The numeric matrices printed row by row equal tf_ss_build's M, B, K to
 * the 10 digits printed, on a branched model with non-round numbers. */
static void test_matrices_match_ss(void **state)
{
    tf_model *m = parse_model("units kgf 9.80665\nmass p 1.2345\nmass q 2.3456\nmass r 0.3456\n"
                              "mass s 4.5678\nlink a p q 123.456 7.891\nlink b q r 234.567 0.123\n"
                              "link c q s 345.678 4.567\nlink d s ground 56.789 1.234\n"
                              "link e r p 12.3456 0.0789\nforce q\n");
    tf_ss *ss = NULL;
    size_t out = 0, i, j, n = 4;
    char *t, *pos;
    const char *hdr[2] = {"B (N s/m), row by row:\n", "K (N/m), row by row:\n"};
    int which;

    (void)state;
    ss = build_ss(m, &out, 1);
    t = equations(m, TF_EQ_TEXT);
    for (which = 0; which < 2; which++) {
        const double *x = which ? ss->kmat : ss->bmat;

        pos = strstr(t, hdr[which]);
        assert_non_null(pos);
        pos += strlen(hdr[which]);
        for (i = 0; i < n; i++)
            for (j = 0; j < n; j++) {
                char *end;
                double v = strtod(pos, &end);

                assert_true(end != pos);
                pos = end;
                if (x[i + j * n] == 0.0)
                    assert_true(v == 0.0);
                else
                    assert_rel(v, x[i + j * n], 1e-9);
            }
    }
    free(t);
    tf_ss_free(ss);
    tf_model_free(m);
}

static void test_style_parse(void **state)
{
    tf_eq_style st;

    (void)state;
    assert_int_equal(tf_equations_style_parse("latex", &st), TF_OK);
    assert_int_equal(st, TF_EQ_LATEX);
    assert_int_equal(tf_equations_style_parse("text", &st), TF_OK);
    assert_int_equal(st, TF_EQ_TEXT);
    assert_int_equal(tf_equations_style_parse("tex", &st), TF_EINPUT);
}

/* A mass with no link (not moved by anything) and one with only the force. */
static void test_degenerate(void **state)
{
    tf_model *m = parse_model("mass a 2\nmass b 3\nforce a\n");
    char *t = equations(m, TF_EQ_TEXT);

    (void)state;
    assert_contains(t, "z1'' = 1/m1 (f)\n");
    assert_contains(t, "z2'' = 1/m2 (0)\n");
    free(t);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_small_text),        cmocka_unit_test(test_small_latex),
        cmocka_unit_test(test_paper_corrections), cmocka_unit_test(test_matrices_match_ss),
        cmocka_unit_test(test_style_parse),       cmocka_unit_test(test_degenerate),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
