/* test_paper.c: the printed-digit unit, the one-unit matching rule, and reading the coefficients.
 */
#include "testutil.h"

#include "tfgen/paper.h"

#include <stdlib.h>

static void unit_is(const char *text, double value, double unit)
{
    double v = -1.0, u = -1.0;

    assert_int_equal(tf_paper_unit(text, &v, &u), TF_OK);
    assert_rel(v, value, 0.0);
    assert_rel(u, unit, 1e-15);
}

static void test_unit(void **state)
{
    (void)state;
    unit_is("0.067", 0.067, 0.001);
    unit_is("1148", 1148.0, 1.0);
    unit_is("17250", 17250.0, 10.0); /* trailing zeros of a whole number are not significant */
    unit_is("7.3e6", 7.3e6, 1e5);
    unit_is("1e8", 1e8, 1e8);
    unit_is("1.411e43", 1.411e43, 1e40);
    unit_is("-2.50", -2.5, 0.01); /* a written decimal zero is significant */
    unit_is("0", 0.0, 1.0);
    {
        double v, u;

        assert_int_equal(tf_paper_unit("7,3e6", &v, &u), TF_EPARSE);
        assert_int_equal(tf_paper_unit("1.2.3", &v, &u), TF_EPARSE);
        assert_int_equal(tf_paper_unit("e5", &v, &u), TF_EPARSE);
        assert_int_equal(tf_paper_unit("1e", &v, &u), TF_EPARSE);
        assert_int_equal(tf_paper_unit("1e999", &v, &u), TF_EPARSE);
    }
}

/* Within one unit of the last printed digit, either side, is a match. */
static void test_classify(void **state)
{
    tf_paper_coef c;

    (void)state;
    memset(&c, 0, sizeof c);
    assert_int_equal(tf_paper_unit("1148", &c.printed, &c.unit), TF_OK);
    assert_int_equal(tf_paper_classify(&c, 1148.93, 0), TF_PAPER_MATCH);
    assert_int_equal(tf_paper_classify(&c, 1147.07, 0), TF_PAPER_MATCH);
    assert_int_equal(tf_paper_classify(&c, 1149.07, 0), TF_PAPER_DIFFER);
    assert_int_equal(tf_paper_classify(&c, 1146.9, 0), TF_PAPER_DIFFER);
    /* An exact 0 from the rigid-body poles is round-off only when the
     * caller says the coefficient is one of theirs. */
    assert_int_equal(tf_paper_classify(&c, 0.0, 1), TF_PAPER_ROUNDOFF);
    assert_int_equal(tf_paper_classify(&c, 0.0, 0), TF_PAPER_DIFFER);
    assert_int_equal(tf_paper_classify(&c, 1e-300, 1), TF_PAPER_DIFFER);
    assert_string_equal(tf_paper_status_name(TF_PAPER_MATCH), "match");
    assert_string_equal(tf_paper_status_name(TF_PAPER_ROUNDOFF), "round-off");
    assert_string_equal(tf_paper_status_name(TF_PAPER_DIFFER), "differ");
}

static void test_parse(void **state)
{
    static const char text[] = "figure\toutput\tpart\tpower\tprinted\tnote\n"
                               "21\tseat\tnum\t3\t7.3e6\t\n"
                               "\n"
                               "22\thead\tden\t0\t17250\tas printed\r\n";
    static const char *const bad[] = {
        "fig\toutput\n21\tseat\tnum\t3\t1\n",
        "figure\n21\tseat\tnum\t3\n",
        "figure\n0\tseat\tnum\t3\t1\n",
        "figure\n21\t\tnum\t3\t1\n",
        "figure\n21\tseat\tnumerator\t3\t1\n",
        "figure\n21\tseat\tnum\t-1\t1\n",
        "figure\n21\tseat\tnum\t3\tabc\n",
        "figure\n21\tseat\tnum\t3\t1\tx\ty\n",
        "figure\toutput\tpart\tpower\tprinted\n\n",
    };
    static const char *const why[] = {
        "t.tsv:1: expected the header line",
        "t.tsv:2: expected figure, output",
        "t.tsv:2: bad figure number",
        "t.tsv:2: bad output name",
        "t.tsv:2: part must be num or den",
        "t.tsv:2: bad power",
        "t.tsv:2: bad printed value",
        "t.tsv:2: more than 6 fields",
        "t.tsv: no coefficients",
    };
    tf_paper *p = NULL;
    char err[TF_ERRLEN] = "";
    size_t i;

    (void)state;
    assert_int_equal(tf_paper_parse(text, sizeof text - 1, "t.tsv", &p, err), TF_OK);
    assert_int_equal(p->n, 2);
    assert_int_equal(p->row[0].figure, 21);
    assert_string_equal(p->row[0].output, "seat");
    assert_int_equal(p->row[0].den, 0);
    assert_int_equal(p->row[0].power, 3);
    assert_string_equal(p->row[0].text, "7.3e6");
    assert_rel(p->row[0].unit, 1e5, 1e-15);
    assert_string_equal(p->row[0].note, "");
    assert_int_equal(p->row[0].line, 2);
    assert_int_equal(p->row[1].den, 1);
    assert_string_equal(p->row[1].note, "as printed"); /* CRLF: the CR is not the note's */
    assert_int_equal(p->row[1].line, 4);
    tf_paper_free(p);
    for (i = 0; i < sizeof bad / sizeof *bad; i++) {
        p = (tf_paper *)1;
        assert_int_equal(tf_paper_parse(bad[i], strlen(bad[i]), "t.tsv", &p, err), TF_EPARSE);
        assert_null(p);
        if (strstr(err, why[i]) == NULL) {
            print_error("case %zu: '%s' lacks '%s'\n", i, err, why[i]);
            fail();
        }
    }
    tf_paper_free(NULL);
}

/* The built-in table against the data file read here line by line: the
 * same rows, in order, with the same printed text. */
static void test_builtin(void **state)
{
    FILE *fp = fopen(TFGEN_SRCDIR "/data/paper-coefficients.tsv", "r");
    tf_paper *p = NULL;
    char err[TF_ERRLEN] = "", line[512];
    size_t row = 0, den[3] = {0, 0, 0};

    (void)state;
    assert_non_null(fp);
    assert_int_equal(tf_paper_builtin(&p, err), TF_OK);
    assert_non_null(fgets(line, sizeof line, fp)); /* the header */
    while (fgets(line, sizeof line, fp) != NULL) {
        char part[8], text[32];
        int figure;
        unsigned power;

        if (line[0] == '\n')
            continue;
        assert_int_equal(sscanf(line, "%d\t%*s\t%7s\t%u\t%31s", &figure, part, &power, text), 4);
        assert_true(row < p->n);
        assert_int_equal(p->row[row].figure, figure);
        assert_int_equal(p->row[row].den, strcmp(part, "den") == 0);
        assert_int_equal(p->row[row].power, power);
        assert_string_equal(p->row[row].text, text);
        if (strcmp(part, "den") == 0)
            den[figure - 21]++;
        row++;
    }
    fclose(fp);
    assert_int_equal(row, p->n);
    /* Figures 21, 22 and 23 share the denominator of the 24 states: s^24
     * down to s^0, 25 printed coefficients each. */
    assert_int_equal(den[0], 25);
    assert_int_equal(den[1], 25);
    assert_int_equal(den[2], 25);
    assert_string_equal(p->row[0].output, "seat");
    assert_int_equal(p->row[0].power, 22);
    assert_rel(p->row[0].printed, 0.067, 0.0);
    assert_rel(p->row[0].unit, 0.001, 1e-15);
    tf_paper_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unit),
        cmocka_unit_test(test_classify),
        cmocka_unit_test(test_parse),
        cmocka_unit_test(test_builtin),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
