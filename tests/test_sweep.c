/* test_sweep.c: --set and --sweep change exactly the named parameter; sweep peaks, closed forms. */
#include "testutil.h"

#include "tfgen/ss.h"
#include "tfgen/sweep.h"
#include "tfgen/sweepreport.h"

#include <stdlib.h>

/* 1 where entry (i, j) of an nd x nd matrix may change when link l (or
 * mass `mass`, if l is -1) changes: the link's two masses' rows/columns. */
static int touched(const tf_model *m, long l, size_t mass, size_t i, size_t j)
{
    size_t a, b;

    if (l < 0)
        return i == mass || j == mass;
    a = m->link[l].a;
    b = m->link[l].b;
    return (i == a || i == b) && (j == a || j == b);
}

/*
 * Compares two state spaces entry by entry: entries outside what the
 * change may touch must be bitwise equal, and at least one touched entry
 * must differ.  For a link change (K or B) the touched entries are the 2x2
 * block of its masses in K (or B) and the same rows of A; for a mass
 * change its row of A, b and the mass itself.
 */
static void assert_only(const tf_ss *x, const tf_ss *y, const tf_model *m, long link, size_t mass,
                        char which)
{
    size_t nd = x->n_dof, n = x->n, i, j, changed = 0;

    assert_int_equal(x->n, y->n);
    for (i = 0; i < nd; i++) {
        if (which == 'm' && i == mass)
            changed += x->mvec[i] != y->mvec[i];
        else
            assert_true(x->mvec[i] == y->mvec[i]);
        for (j = 0; j < nd; j++) {
            int t = which != 'm' && touched(m, link, mass, i, j);

            if (which == 'k' && t)
                changed += x->kmat[i + j * nd] != y->kmat[i + j * nd];
            else
                assert_true(x->kmat[i + j * nd] == y->kmat[i + j * nd]);
            if (which == 'c' && t)
                changed += x->bmat[i + j * nd] != y->bmat[i + j * nd];
            else
                assert_true(x->bmat[i + j * nd] == y->bmat[i + j * nd]);
        }
    }
    for (i = 0; i < n; i++) {
        size_t row_mass = i / 2;
        int row_touched = which == 'm'
                              ? row_mass == mass
                              : (row_mass == m->link[link].a || row_mass == m->link[link].b);

        for (j = 0; j < n; j++)
            if (!(row_touched && i % 2 == 0))
                assert_true(x->a[i + j * n] == y->a[i + j * n]);
        if (!(which == 'm' && i == 2 * mass))
            assert_true(x->b[i] == y->b[i]);
    }
    assert_true(changed > 0);
}

static void check_set(const char *assignment, long link, size_t mass, char which,
                      const char *expect_text)
{
    tf_model *base = NULL, *set, *ref;
    tf_ss *s0, *s1, *s2;
    char err[TF_ERRLEN];
    size_t i;

    base = paper_model();
    set = tf_model_copy(base);
    assert_non_null(set);
    assert_int_equal(tf_model_set(set, assignment, err), TF_OK);
    ref = parse_model(expect_text);
    s0 = build_every(base);
    s1 = build_every(set);
    s2 = build_every(ref);
    assert_only(s0, s1, base, link, mass, which);
    /* The --set model is the model file with the value edited, bit for bit. */
    for (i = 0; i < s1->n * s1->n; i++)
        assert_true(s1->a[i] == s2->a[i]);
    for (i = 0; i < s1->n_dof * s1->n_dof; i++)
        assert_true(s1->kmat[i] == s2->kmat[i] && s1->bmat[i] == s2->bmat[i]);
    for (i = 0; i < s1->n; i++)
        assert_true(s1->b[i] == s2->b[i]);
    tf_ss_free(s0);
    tf_ss_free(s1);
    tf_ss_free(s2);
    tf_model_free(base);
    tf_model_free(set);
    tf_model_free(ref);
}

/* The paper model's text with one line replaced, for the reference builds. */
static char *paper_with(const char *from, const char *to)
{
    FILE *fp = fopen("data/seated12.model", "rb");
    static char buf[8192];
    char *out, *at;
    size_t len;

    assert_non_null(fp);
    len = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[len] = '\0';
    at = strstr(buf, from);
    assert_non_null(at);
    out = malloc(len + strlen(to) + 1);
    assert_non_null(out);
    memcpy(out, buf, (size_t)(at - buf));
    strcpy(out + (at - buf), to);
    strcat(out, at + strlen(from));
    return out;
}

static void test_set_exact(void **state)
{
    char *t;

    (void)state;
    t = paper_with("mass  seat       15", "mass  seat       12");
    check_set("mass.seat=12", -1, 0, 'm', t);
    free(t);
    t = paper_with("link  L     seat      pelvis      2550       37.8",
                   "link  L     seat      pelvis      3000       37.8");
    check_set("link.L.k=3000", 0, 0, 'k', t);
    free(t);
    t = paper_with("link  L     seat      pelvis      2550       37.8",
                   "link  L     seat      pelvis      2550       40");
    check_set("link.L.c=40", 0, 0, 'c', t);
    free(t);
    /* A link between body masses (G: cervical - head). */
    t = paper_with("link  G     cervical  head        5364       365.1",
                   "link  G     cervical  head        1234.5     365.1");
    check_set("link.G.k=1234.5", 7, 0, 'k', t);
    free(t);
}

/* --set mass.seat=12 on the built-in model is the Table 1 file, bit for bit. */
static void test_set_table1(void **state)
{
    tf_model *a = NULL, *b = NULL;
    tf_ss *sa, *sb;
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    a = paper_model();
    assert_int_equal(tf_model_set(a, "mass.seat=12", err), TF_OK);
    assert_int_equal(tf_model_read("data/seated12-table1.model", &b, err), TF_OK);
    sa = build_every(a);
    sb = build_every(b);
    assert_memory_equal(sa->a, sb->a, sa->n * sa->n * sizeof *sa->a);
    assert_memory_equal(sa->b, sb->b, sa->n * sizeof *sa->b);
    for (i = 0; i < a->n_mass; i++)
        assert_true(a->mass[i].m == b->mass[i].m);
    tf_ss_free(sa);
    tf_ss_free(sb);
    tf_model_free(a);
    tf_model_free(b);
}

static void test_set_errors(void **state)
{
    tf_model *m = NULL, *c;
    char err[TF_ERRLEN];
    static const char *const bad[] = {
        "mass.seat=",    "mass.seat=12kg",  "mass.seat=-1", "mass.seat=0x10",
        "mass.seat=inf", "mass.seat=1e999", "link.L.k=-5",  "link.L=3",
        "link.L.x=3",    "link..k=3",       "mass.=3",      "=3",
        "link.L.k",      "Mass.seat=12",    "link.L.k= 3",
    };
    size_t i;

    (void)state;
    m = paper_model();
    c = tf_model_copy(m);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        assert_int_equal(tf_model_set(c, bad[i], err), TF_EINPUT);
        /* The message quotes the assignment. */
        assert_non_null(strstr(err, bad[i]));
    }
    assert_int_equal(tf_model_set(c, "link.Q.c=1", err), TF_EINPUT);
    assert_string_equal(err,
                        "link.Q.c=1: unknown link 'Q' (links: L, A, B, C, D, E, F, G, H, I, J, K)");
    /* A link cannot lose both its spring and damper. */
    assert_int_equal(tf_model_set(c, "link.L.k=0", err), TF_OK);
    assert_int_equal(tf_model_set(c, "link.L.c=0", err), TF_EINPUT);
    assert_non_null(strstr(err, "neither spring nor damper"));
    /* Failed assignments changed nothing but the one accepted. */
    for (i = 0; i < m->n_mass; i++)
        assert_true(c->mass[i].m == m->mass[i].m);
    assert_true(c->link[0].k == 0.0 && c->link[0].c == m->link[0].c);
    for (i = 1; i < m->n_link; i++)
        assert_true(c->link[i].k == m->link[i].k && c->link[i].c == m->link[i].c);
    tf_model_free(c);
    tf_model_free(m);
}

static void test_sweep_parse(void **state)
{
    tf_sweep_spec s;
    char err[TF_ERRLEN];
    static const char *const bad[] = {
        "link.L.k",
        "link.L.k=1:2",
        "link.L.k=1:2:0",
        "link.L.k=1:2:-3",
        "link.L.k=1:2:x",
        "link.L.k=a:2:3",
        "link.L.k=1:nan:3",
        "link.L.k=1:2:3:lin",
        "link.L.k=0:2:3:log",
        "link.L.k=1:-2:3:log",
        "link.L.k=1:2:1",
        "=1:2:3",
        "link.L.k=1:2:100001",
        "link.L.k=1:2:3:",
        "link.L.k=1::3",
    };
    size_t i;

    (void)state;
    assert_int_equal(tf_sweep_parse("link.L.k=1000:5000:5", &s, err), TF_OK);
    assert_string_equal(s.name, "link.L.k");
    assert_true(s.from == 1000 && s.to == 5000 && s.n == 5 && !s.log);
    assert_true(tf_sweep_value(&s, 0) == 1000 && tf_sweep_value(&s, 4) == 5000);
    assert_true(tf_sweep_value(&s, 1) == 2000 && tf_sweep_value(&s, 3) == 4000);
    assert_int_equal(tf_sweep_parse("mass.seat=10:1000:3:log", &s, err), TF_OK);
    assert_true(s.log && tf_sweep_value(&s, 2) == 1000);
    assert_rel(tf_sweep_value(&s, 1), 100.0, 1e-15);
    assert_int_equal(tf_sweep_parse("mass.seat=12:12:1", &s, err), TF_OK);
    assert_true(tf_sweep_value(&s, 0) == 12);
    assert_int_equal(tf_sweep_parse("link.L.c=40:0.5:4", &s, err), TF_OK);
    assert_rel(tf_sweep_value(&s, 1), 40 - 39.5 / 3, 1e-15);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err[0] = '\0';
        if (tf_sweep_parse(bad[i], &s, err) != TF_EINPUT)
            print_error("accepted: %s\n", bad[i]);
        assert_non_null(strstr(err, bad[i]));
    }
}

/* Each sweep model is the base model with only the parameter changed. */
static void test_sweep_models(void **state)
{
    tf_model *m = NULL, *v;
    tf_sweep_spec s;
    char err[TF_ERRLEN];
    size_t i, l;

    (void)state;
    m = paper_model();
    assert_int_equal(tf_sweep_parse("link.D.c=100:500:7", &s, err), TF_OK);
    for (i = 0; i < s.n; i++) {
        assert_int_equal(tf_sweep_model(m, &s, i, &v, err), TF_OK);
        for (l = 0; l < m->n_link; l++) {
            assert_true(v->link[l].k == m->link[l].k);
            if (strcmp(m->link[l].name, "D") == 0)
                assert_true(v->link[l].c == tf_sweep_value(&s, i));
            else
                assert_true(v->link[l].c == m->link[l].c);
        }
        for (l = 0; l < m->n_mass; l++)
            assert_true(v->mass[l].m == m->mass[l].m);
        tf_model_free(v);
    }
    assert_int_equal(tf_sweep_parse("link.Z.c=1:2:2", &s, err), TF_OK);
    assert_int_equal(tf_sweep_model(m, &s, 0, &v, err), TF_EINPUT);
    assert_null(v);
    assert_string_equal(err,
                        "link.Z.c=1: unknown link 'Z' (links: L, A, B, C, D, E, F, G, H, I, J, K)");
    assert_int_equal(tf_sweep_parse("mass.head=-1:1:3", &s, err), TF_OK);
    assert_int_equal(tf_sweep_model(m, &s, 0, &v, err), TF_EINPUT);
    tf_model_free(m);
}

/*
 * One mass on a spring and damper to ground: |H|^2 = 1 / ((k - m w^2)^2 +
 * c^2 w^2) peaks at w^2 = k/m - c^2 / (2 m^2).  Swept over k (linear) and m
 * (log), every row must sit there.
 */
static void sweep_closed_form(const char *spec, int sweep_mass)
{
    const double mass = 1.7, k = 2345.6, c = 3.21;
    tf_model *m = parse_model("mass m 1.7\nlink s m ground 2345.6 3.21\nforce m\n");
    tf_sweep_opts o;
    tf_sweep_row *row = NULL;
    const char *names[1] = {"m"};
    char err[TF_ERRLEN], *buf = NULL, line[512];
    size_t len = 0, out = 0, rows = 0, nrow = 0;
    FILE *fp = open_memstream(&buf, &len);

    memset(&o, 0, sizeof o);
    assert_int_equal(tf_sweep_parse(spec, &o.spec, err), TF_OK);
    o.quantity = TF_DISP;
    o.grid.fmin_hz = 0.5;
    o.grid.fmax_hz = 200.0;
    o.grid.points = 300;
    assert_int_equal(tf_sweep_run(m, &out, 1, &o, &row, &nrow, err), TF_OK);
    assert_int_equal(tf_sweepreport_write(fp, TF_FMT_TSV, m, names, 1, &o, row, nrow, NULL, err),
                     TF_OK);
    free(row);
    fclose(fp);
    fp = fmemopen(buf, len, "r");
    assert_non_null(fgets(line, sizeof line, fp));
    assert_string_equal(line, "value\toutput\tpeak\tf_hz\tmag_db\tw_rad_s\n");
    while (fgets(line, sizeof line, fp)) {
        double v, f, db, w, mm, kk, w2;
        long pk;
        char name[64];

        assert_int_equal(sscanf(line, "%lf\t%63s\t%ld\t%lf\t%lf\t%lf", &v, name, &pk, &f, &db, &w),
                         6);
        mm = sweep_mass ? v : mass;
        kk = sweep_mass ? k : v;
        w2 = kk / mm - c * c / (2 * mm * mm);
        assert_string_equal(name, "m");
        assert_int_equal(pk, 1);
        assert_rel(w, sqrt(w2), 1e-10);
        assert_rel(f, sqrt(w2) / (2 * M_PI), 1e-10);
        assert_rel(db, -10 * log10((kk - mm * w2) * (kk - mm * w2) + c * c * w2), 1e-12);
        assert_rel(v, tf_sweep_value(&o.spec, rows), 0.0);
        rows++;
    }
    assert_int_equal(rows, o.spec.n);
    fclose(fp);
    free(buf);
    tf_model_free(m);
}

static void test_sweep_closed_form(void **state)
{
    (void)state;
    sweep_closed_form("link.s.k=1234.5:6789.1:6", 0);
    sweep_closed_form("mass.m=0.5:20:5:log", 1);
}

/* A failing value gives no rows and names the value. */
static void test_sweep_failure(void **state)
{
    tf_model *m = parse_model("mass m 1.7\nlink s m ground 2345.6 3.21\nforce m\n");
    tf_sweep_opts o;
    tf_sweep_row *row = NULL;
    char err[TF_ERRLEN];
    size_t out = 0, nrow = 7;

    (void)state;
    memset(&o, 0, sizeof o);
    assert_int_equal(tf_sweep_parse("mass.m=2:-2:3", &o.spec, err), TF_OK);
    o.grid.fmin_hz = 0.5;
    o.grid.fmax_hz = 200.0;
    o.grid.points = 50;
    assert_int_equal(tf_sweep_run(m, &out, 1, &o, &row, &nrow, err), TF_EINPUT);
    /* The library names the parameter; the command line adds "--sweep". */
    assert_string_equal(err, "mass.m at 0: mass.m=0: a mass must be > 0 kg");
    assert_null(row);
    assert_int_equal(nrow, 0);
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_set_exact),     cmocka_unit_test(test_set_table1),
        cmocka_unit_test(test_set_errors),    cmocka_unit_test(test_sweep_parse),
        cmocka_unit_test(test_sweep_models),  cmocka_unit_test(test_sweep_closed_form),
        cmocka_unit_test(test_sweep_failure),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
