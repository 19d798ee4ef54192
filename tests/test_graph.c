/* test_graph.c: the link graph: incidence order, parts, reach, bridges and the separating split. */
#include "testutil.h"

#include "tfgen/graph.h"
#include "tfgen/zpk.h"

#include <float.h>
#include <stdlib.h>

/*
 * Eight masses: a cycle 1-2-3 (with a damper and a spring in parallel
 * between 1 and 2) hung from 0 and leading by a damper to 4, which has a
 * spring to ground; a pair 5-6 joined by a spring, with a damper to
 * ground; mass 7 alone.  Worked by hand:
 *   floating parts (every link, none to ground): {7}
 *   spring-free parts (springs, none to ground): {0,1,2,3}, {5,6}, {7}
 *   bridges of the simple graph: 0-1, 3-4, 5-6
 */
static const char *const text = "mass a0 1\nmass a1 1\nmass a2 1\nmass a3 1\nmass a4 1\n"
                                "mass a5 1\nmass a6 1\nmass a7 1\n"
                                "link l0 a0 a1 1 1\n"
                                "link l1 a1 a2 0 1\n"
                                "link l2 a2 a1 2 0\n"
                                "link l3 a2 a3 1 1\n"
                                "link l4 a3 a1 1 0\n"
                                "link l5 a3 a4 0 2\n"
                                "link l6 ground a4 1 0\n"
                                "link l7 a5 a6 1 0\n"
                                "link l8 a6 ground 0 1\n"
                                "force a0\n";

static tf_graph *graph_of(const tf_model *m)
{
    tf_graph *g = NULL;
    char err[TF_ERRLEN] = "";

    assert_int_equal(tf_graph_from_model(m, &g, err), TF_OK);
    assert_non_null(g);
    return g;
}

static void test_links_and_neighbours(void **state)
{
    tf_model *m = parse_model(text);
    tf_graph *g = graph_of(m);
    size_t count;
    const tf_graph_link *l;
    const size_t *nb;

    (void)state;
    assert_int_equal(tf_graph_size(g), 8);
    l = tf_graph_links(g, 1, &count);
    assert_int_equal(count, 4);
    assert_int_equal(l[0].other, 0);
    assert_int_equal(l[0].edge, 0);
    assert_int_equal(l[1].other, 2);
    assert_int_equal(l[1].edge, 1);
    assert_int_equal(l[2].other, 2);
    assert_int_equal(l[2].edge, 2);
    assert_int_equal(l[3].other, 3);
    assert_int_equal(l[3].edge, 4);
    l = tf_graph_links(g, 4, &count);
    assert_int_equal(count, 2);
    assert_int_equal(l[0].other, 3);
    assert_true(l[1].other == TF_GROUND);
    assert_int_equal(l[1].edge, 6);
    nb = tf_graph_neighbours(g, 1, &count);
    assert_int_equal(count, 3);
    assert_int_equal(nb[0], 0);
    assert_int_equal(nb[1], 2);
    assert_int_equal(nb[2], 3);
    tf_graph_neighbours(g, 7, &count);
    assert_int_equal(count, 0);
    tf_graph_free(g);
    tf_model_free(m);
}

static void test_parts_and_reach(void **state)
{
    tf_model *m = parse_model(text);
    tf_graph *g = graph_of(m);
    const size_t none = TF_GRAPH_NONE, want_spring[8] = {0, 0, 0, 0, none, 1, 1, 2};
    size_t part[8], i;
    unsigned char reach[8];

    (void)state;
    assert_int_equal(tf_graph_floating_parts(g, part), 1);
    for (i = 0; i < 7; i++)
        assert_true(part[i] == TF_GRAPH_NONE);
    assert_int_equal(part[7], 0);
    assert_int_equal(tf_graph_spring_free_parts(g, part), 3);
    for (i = 0; i < 8; i++)
        assert_true(part[i] == want_spring[i]);
    assert_int_equal(tf_graph_reach(g, 2, reach), 5);
    for (i = 0; i < 8; i++)
        assert_int_equal(reach[i], i < 5);
    assert_int_equal(tf_graph_reach(g, 6, reach), 2);
    assert_int_equal(reach[5] + reach[6], 2);
    /* The model-level wrappers give the same answers. */
    assert_int_equal(tf_model_floating_parts(m), 1);
    assert_int_equal(tf_model_spring_free_parts(m), 3);
    assert_int_equal(tf_model_reach(m, 7, reach), TF_OK);
    for (i = 0; i < 8; i++)
        assert_int_equal(reach[i], i == 7);
    tf_graph_free(g);
    tf_model_free(m);
}

static void test_bridges(void **state)
{
    tf_model *m = parse_model(text);
    tf_graph *g = graph_of(m);
    size_t near_to[7], near_from[7], block[8], i;
    const size_t none = TF_GRAPH_NONE, want[8] = {2, 1, 1, 1, 0, none, none, none};

    (void)state;
    assert_true(tf_graph_is_bridge(g, 0, 1));
    assert_true(tf_graph_is_bridge(g, 1, 0));
    assert_true(tf_graph_is_bridge(g, 4, 3));
    assert_true(tf_graph_is_bridge(g, 5, 6));
    assert_false(tf_graph_is_bridge(g, 1, 2)); /* parallel links inside a cycle */
    assert_false(tf_graph_is_bridge(g, 2, 3));
    assert_false(tf_graph_is_bridge(g, 1, 3));
    assert_false(tf_graph_is_bridge(g, 0, 4)); /* not joined */
    assert_int_equal(tf_graph_separating(g, 0, 4, near_to, near_from, block), 2);
    assert_int_equal(near_to[0], 4);
    assert_int_equal(near_from[0], 3);
    assert_int_equal(near_to[1], 1);
    assert_int_equal(near_from[1], 0);
    for (i = 0; i < 8; i++)
        assert_true(block[i] == want[i]);
    /* Inside the cycle nothing separates; again, to see the scratch reset. */
    assert_int_equal(tf_graph_separating(g, 2, 3, near_to, near_from, block), 0);
    for (i = 0; i < 5; i++)
        assert_int_equal(block[i], 0);
    assert_true(tf_graph_separating(g, 0, 5, near_to, near_from, block) == TF_GRAPH_NONE);
    tf_graph_free(g);
    tf_model_free(m);
}

/*
 * Parallel links are one connection: in the chain a =(L1, L2)= b -(M)- c
 * both connections are bridges, and the zeros of c's displacement per
 * force at a are exactly those of the two connections' impedances,
 * -(k1 + k2) / (c1 + c2) and -kM / cM: each block is one mass, which adds
 * none.
 */
static void test_parallel_bridge(void **state)
{
    tf_model *m = parse_model("mass a 1.3\nmass b 2.7\nmass c 0.9\n"
                              "link L1 a b 1200 3.1\nlink M b c 800 2.2\nlink L2 b a 10 0.5\n"
                              "link G c ground 900 1.7\nforce a\noutput c\n");
    tf_graph *g = graph_of(m);
    tf_ss *ss = build(m);
    tf_zpk *z = NULL;
    char err[TF_ERRLEN] = "";

    (void)state;
    assert_true(tf_graph_is_bridge(g, 0, 1));
    assert_true(tf_graph_is_bridge(g, 1, 2));
    assert_int_equal(tf_zpk_build(ss, TF_DISP, &z, err), TF_OK);
    assert_int_equal(z->n_zero[0], 2);
    /* Sorted by modulus: 1210 / 3.6 = 336.1 before 800 / 2.2 = 363.6. */
    assert_crel(z->zero[0], -(1200.0 + 10.0) / (3.1 + 0.5), 2 * DBL_EPSILON);
    assert_crel(z->zero[1], -800.0 / 2.2, 2 * DBL_EPSILON);
    tf_zpk_free(z);
    tf_ss_free(ss);
    tf_graph_free(g);
    tf_model_free(m);
}

static void test_bad_edges(void **state)
{
    const tf_graph_edge self = {1, 1, 1}, beyond = {0, 3, 0}, ground = {0, TF_GROUND, 1};
    tf_graph *g = NULL;
    char err[TF_ERRLEN] = "";
    size_t part[2];

    (void)state;
    assert_int_equal(tf_graph_alloc(2, &self, 1, &g, err), TF_EINPUT);
    assert_null(g);
    assert_non_null(strstr(err, "edge 0"));
    assert_int_equal(tf_graph_alloc(2, &beyond, 1, &g, err), TF_EINPUT);
    assert_int_equal(tf_graph_alloc(2, &ground, 1, &g, err), TF_OK);
    assert_int_equal(tf_graph_floating_parts(g, part), 1);
    assert_true(part[0] == TF_GRAPH_NONE);
    assert_int_equal(part[1], 0);
    assert_int_equal(tf_graph_spring_free_parts(g, NULL), 1);
    tf_graph_free(g);
    tf_graph_free(NULL);
}

/* A small linear congruential generator, so that the cases are the same on every run. */
static unsigned long lcg(unsigned long *x)
{
    *x = *x * 6364136223846793005u + 1442695040888963407u;
    return (*x >> 33) & 0x7fffffff;
}

/* The components of the links (springs only, or all) by a closure of the
 * adjacency matrix, the slow way: comp[i] is the smallest mass joined to i. */
static void closure(const tf_model *m, int springs_only, size_t *comp)
{
    size_t n = m->n_mass, i, l;
    int changed = 1;

    for (i = 0; i < n; i++)
        comp[i] = i;
    while (changed) {
        changed = 0;
        for (l = 0; l < m->n_link; l++) {
            size_t a = m->link[l].a, b = m->link[l].b, lo;

            if (b == TF_GROUND || (springs_only && m->link[l].k == 0.0))
                continue;
            lo = comp[a] < comp[b] ? comp[a] : comp[b];
            if (comp[a] != lo || comp[b] != lo) {
                comp[a] = comp[b] = lo;
                changed = 1;
            }
        }
    }
}

static size_t ungrounded(const tf_model *m, int springs_only, const size_t *comp)
{
    size_t i, l, count = 0;

    for (i = 0; i < m->n_mass; i++) {
        int ground = 0;

        if (comp[i] != i)
            continue;
        for (l = 0; l < m->n_link; l++)
            ground |= m->link[l].b == TF_GROUND && comp[m->link[l].a] == i &&
                      (!springs_only || m->link[l].k != 0.0);
        count += !ground;
    }
    return count;
}

/* The model-level union-find (parts, reach) against the closure, on random
 * models with parallel links, dampers alone and links to ground. */
static void test_model_sets_random(void **state)
{
    unsigned long x = 12345;
    char buf[8192];
    size_t trial, i, comp[40], scomp[40];
    unsigned char reach[40];

    (void)state;
    for (trial = 0; trial < 200; trial++) {
        size_t n = 1 + lcg(&x) % 40, nl = lcg(&x) % 45, len = 0;
        tf_model *m;

        for (i = 0; i < n; i++)
            len += (size_t)snprintf(buf + len, sizeof buf - len, "mass m%zu 1\n", i);
        for (i = 0; i < nl; i++) {
            size_t a = lcg(&x) % n, b = lcg(&x) % (n + 3); /* n and up: ground */
            int damper_only = lcg(&x) % 3 == 0;

            if (a == b)
                continue;
            if (b >= n)
                len += (size_t)snprintf(buf + len, sizeof buf - len, "link l%zu m%zu ground %d 1\n",
                                        i, a, damper_only ? 0 : 2);
            else
                len += (size_t)snprintf(buf + len, sizeof buf - len, "link l%zu m%zu m%zu %d 1\n",
                                        i, a, b, damper_only ? 0 : 2);
        }
        snprintf(buf + len, sizeof buf - len, "force m0\n");
        m = parse_model(buf);
        closure(m, 0, comp);
        closure(m, 1, scomp);
        assert_int_equal(tf_model_floating_parts(m), ungrounded(m, 0, comp));
        assert_int_equal(tf_model_spring_free_parts(m), ungrounded(m, 1, scomp));
        for (i = 0; i < n; i += 1 + n / 5) {
            size_t k;

            assert_int_equal(tf_model_reach(m, i, reach), TF_OK);
            for (k = 0; k < n; k++)
                assert_int_equal(reach[k], comp[k] == comp[i]);
        }
        tf_model_free(m);
    }
}

/* A star of 200,000 leaves with one cycle (1-2): every spoke but 0-1 and
 * 0-2 is a bridge.  Marking the bridges by rescanning the centre's list
 * per spoke took 4 10^10 steps here; now it is linear. */
static void test_star_bridges(void **state)
{
    size_t n = 200001, i, ne = n, count;
    tf_graph_edge *e = malloc(ne * sizeof *e);
    tf_graph *g;
    char err[TF_ERRLEN];

    (void)state;
    assert_non_null(e);
    for (i = 1; i < n; i++) {
        e[i - 1].a = i;
        e[i - 1].b = 0;
        e[i - 1].spring = 1;
    }
    e[n - 1].a = 1;
    e[n - 1].b = 2;
    e[n - 1].spring = 0;
    assert_int_equal(tf_graph_alloc(n, e, ne, &g, err), TF_OK);
    for (i = 1, count = 0; i < n; i++)
        count += (size_t)tf_graph_is_bridge(g, i, 0);
    assert_int_equal(count, n - 3);
    assert_false(tf_graph_is_bridge(g, 1, 0) || tf_graph_is_bridge(g, 2, 0) ||
                 tf_graph_is_bridge(g, 1, 2));
    assert_int_equal(tf_graph_floating_parts(g, NULL), 1);
    tf_graph_free(g);
    free(e);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_links_and_neighbours),
        cmocka_unit_test(test_parts_and_reach),
        cmocka_unit_test(test_bridges),
        cmocka_unit_test(test_parallel_bridge),
        cmocka_unit_test(test_bad_edges),
        cmocka_unit_test(test_model_sets_random),
        cmocka_unit_test(test_star_bridges),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
