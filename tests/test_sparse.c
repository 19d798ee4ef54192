/* test_sparse.c: the sparse second-order solve against closed forms and the Hessenberg path. */
#include "testutil.h"

#include "tfgen/freqresp.h"
#include "tfgen/sparse.h"
#include "tfgen/ss.h"

#include <float.h>
#include <stdlib.h>

static tf_sparse *sparse(const tf_model *m)
{
    tf_sparse *w = NULL;
    char err[TF_ERRLEN] = "";
    size_t idx[64];
    int rc;

    assert_true(m->n_output <= 64);
    rc = tf_sparse_alloc(m, idx, tf_model_out_masses(m, idx), &w, err);

    if (rc != TF_OK)
        print_error("tf_sparse_alloc: %s\n", err);
    assert_int_equal(rc, TF_OK);
    assert_non_null(w);
    return w;
}

static double complex eval(tf_sparse *w, double omega)
{
    double complex h[1];
    char err[TF_ERRLEN] = "";
    int rc = tf_sparse_eval(w, omega, h, err);

    if (rc != TF_OK)
        print_error("tf_sparse_eval at %.17g rad/s: %s\n", omega, err);
    assert_int_equal(rc, TF_OK);
    return h[0];
}

/*
 * A second, dense oracle in long double (64-bit mantissa): (K - w^2 M + jw B)
 * assembled from the links, Gaussian elimination with partial pivoting,
 * then refinement with the residual from the links in long double.  It
 * differs from the sparse solve in precision, factorisation and ordering.
 * z[0..n) receives the displacements; a is n x n scratch, r n.
 */
static void dense_oracle(const tf_model *m, double omega, long double complex *a,
                         long double complex *r, size_t *piv, long double complex *z)
{
    const size_t n = m->n_mass;
    const long double lw = omega;
    size_t i, j, q, it;

    for (i = 0; i < n * n; i++)
        a[i] = 0.0L;
    for (i = 0; i < n; i++)
        a[i * n + i] = -lw * lw * m->mass[i].m;
    for (q = 0; q < m->n_link; q++) {
        const tf_link *l = &m->link[q];
        long double complex kp = tf_model_link_k(m, q) + I * lw * tf_model_link_c(m, q);

        a[l->a * n + l->a] += kp;
        if (l->b == TF_GROUND)
            continue;
        a[l->b * n + l->b] += kp;
        a[l->a * n + l->b] -= kp;
        a[l->b * n + l->a] -= kp;
    }
    /* LU in place (row-major), row interchanges in piv. */
    for (j = 0; j < n; j++) {
        size_t best = j;

        for (i = j + 1; i < n; i++)
            if (cabsl(a[i * n + j]) > cabsl(a[best * n + j]))
                best = i;
        piv[j] = best;
        if (best != j)
            for (q = 0; q < n; q++) {
                long double complex t = a[j * n + q];

                a[j * n + q] = a[best * n + q];
                a[best * n + q] = t;
            }
        for (i = j + 1; i < n; i++) {
            long double complex l = a[i * n + j] / a[j * n + j];

            a[i * n + j] = l;
            for (q = j + 1; q < n; q++)
                a[i * n + q] -= l * a[j * n + q];
        }
    }
    for (i = 0; i < n; i++)
        z[i] = 0.0L;
    for (it = 0; it < 6; it++) {
        /* r = e_force - A z from the links, in difference form. */
        for (i = 0; i < n; i++)
            r[i] = (i == m->force ? 1.0L : 0.0L) + lw * lw * m->mass[i].m * z[i];
        for (q = 0; q < m->n_link; q++) {
            const tf_link *l = &m->link[q];
            long double complex kp = tf_model_link_k(m, q) + I * lw * tf_model_link_c(m, q);
            long double complex fl = kp * (z[l->a] - (l->b == TF_GROUND ? 0.0L : z[l->b]));

            r[l->a] -= fl;
            if (l->b != TF_GROUND)
                r[l->b] += fl;
        }
        for (j = 0; j < n; j++) {
            long double complex t = r[j];

            r[j] = r[piv[j]];
            r[piv[j]] = t;
        }
        for (i = 0; i < n; i++)
            for (j = 0; j < i; j++)
                r[i] -= a[i * n + j] * r[j];
        for (i = n; i-- > 0;) {
            for (j = i + 1; j < n; j++)
                r[i] -= a[i * n + j] * r[j];
            r[i] /= a[i * n + i];
        }
        for (i = 0; i < n; i++)
            z[i] += r[i];
    }
}

/*
 * Compares every output of the sparse solve with the Hessenberg path at nf
 * log-spaced frequencies from fmin to fmax Hz, to rtol relative.  Below
 * DEEP (-300 dB re 1 m/N) the Hessenberg path's refinement, capped at four
 * steps, can stop short of componentwise accuracy (2.2e-9 at -630 dB and
 * 1.5e-6 at -690 dB on two of the random models below, where the sparse
 * solve matches a 60-digit mpmath solve to 1e-15), so there, and at every
 * ORACLE_EVERY-th frequency for all outputs, the oracle is dense_oracle.
 * Returns the largest relative difference from dense_oracle.
 */
#define DEEP         1e-15
#define ORACLE_EVERY 5

static double against_hessenberg(const tf_model *m, double fmin, double fmax, size_t nf,
                                 double rtol)
{
    tf_ss *ss = NULL;
    tf_freqresp *hess = NULL;
    tf_sparse *w = sparse(m);
    size_t p = m->n_output, n = m->n_mass, i, k;
    double *f = malloc(nf * sizeof *f), worst = 0.0;
    double complex *h = malloc(nf * p * sizeof *h), *g = malloc(p * sizeof *g);
    long double complex *a = malloc(n * n * sizeof *a), *r = malloc(2 * n * sizeof *r);
    size_t *piv = malloc(n * sizeof *piv), idx[64];
    char err[TF_ERRLEN];
    int rc;

    assert_true(p <= 64);
    assert_non_null(f);
    assert_non_null(h);
    assert_non_null(g);
    assert_non_null(a);
    assert_non_null(r);
    assert_non_null(piv);
    assert_int_equal(tf_model_out_masses(m, idx), p);
    assert_int_equal(tf_ss_build(m, idx, p, &ss, err), TF_OK);
    assert_int_equal(tf_freqresp_alloc(ss, TF_FREQ_HESS, &hess, err), TF_OK);
    assert_int_equal(tf_freqresp_grid(fmin, fmax, nf, f, err), TF_OK);
    for (i = 0; i < nf; i++)
        f[i] *= 2 * M_PI;
    rc = tf_sparse_sweep(w, f, nf, h, err);
    if (rc != TF_OK)
        print_error("tf_sparse_sweep: %s\n", err);
    assert_int_equal(rc, TF_OK);
    for (i = 0; i < nf; i++) {
        int have_oracle = 0;

        assert_int_equal(tf_freqresp_eval(hess, f[i], g, err), TF_OK);
        for (k = 0; k < p; k++) {
            double complex got = h[i * p + k], want;

            if (g[k] == 0.0) { /* a mass the force does not reach */
                assert_true(got == 0.0);
                continue;
            }
            if (cabs(g[k]) >= DEEP)
                assert_crel(got, g[k], rtol);
            if (cabs(g[k]) >= DEEP && i % ORACLE_EVERY != 0)
                continue;
            if (!have_oracle)
                dense_oracle(m, f[i], a, r, piv, r + n);
            have_oracle = 1;
            want = (double complex)r[n + m->output[k].a];
            assert_crel(got, want, rtol);
            if (cabs(got - want) > worst * cabs(want))
                worst = cabs(got - want) / cabs(want);
        }
    }
    free(f);
    free(h);
    free(g);
    free(a);
    free(r);
    free(piv);
    tf_freqresp_free(hess);
    tf_ss_free(ss);
    tf_sparse_free(w);
    return worst;
}

/* One mass on a spring and damper to ground: H = 1 / (k - m w^2 + j c w). */
static void test_one_mass_closed_form(void **state)
{
    const double mass = 2.3456, k = 1234.5, c = 5.678;
    tf_model *m = parse_model("mass m 2.3456\nlink s m ground 1234.5 5.678\nforce m\n");
    tf_sparse *w = sparse(m);
    double f[57];
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    assert_int_equal(tf_sparse_outputs(w), 1);
    assert_int_equal(tf_sparse_masses(w), 1);
    assert_int_equal(tf_freqresp_grid(0.0137, 731.0, 57, f, err), TF_OK);
    f[28] = sqrt(k / mass) / (2 * M_PI); /* at the undamped resonance */
    for (i = 0; i < 57; i++) {
        double om = 2 * M_PI * f[i];

        assert_crel(eval(w, om), 1.0 / (k - mass * om * om + I * c * om), 1e-14);
    }
    tf_sparse_free(w);
    tf_model_free(m);
}

/* The same mass in kgf units: k and c are scaled by g as on every path. */
static void test_units_scaled(void **state)
{
    const double mass = 1.875, k = 432.1 * 9.81, c = 0.789 * 9.81;
    tf_model *m = parse_model("units kgf 9.81\nmass m 1.875\nlink s m ground 432.1 0.789\n"
                              "force m\n");
    tf_sparse *w = sparse(m);
    double om;

    (void)state;
    for (om = 0.113; om < 5000.0; om *= 1.71)
        assert_crel(eval(w, om), 1.0 / (k - mass * om * om + I * c * om), 1e-14);
    tf_sparse_free(w);
    tf_model_free(m);
}

/* A mass held by a damper alone (k = 0, a spring-free part): 1/(jwc - m w^2). */
static void test_damper_only(void **state)
{
    const double mass = 0.6173, c = 41.3;
    tf_model *m = parse_model("mass m 0.6173\nlink d m ground 0 41.3\nforce m\n");
    tf_sparse *w = sparse(m);
    double om;

    (void)state;
    for (om = 1e-5; om < 1e5; om *= 3.1)
        assert_crel(eval(w, om), 1.0 / (I * c * om - mass * om * om), 1e-14);
    tf_sparse_free(w);
    tf_model_free(m);
}

/*
 * A chain ground - m0 - m1 - ... - m(N-1), force at the top mass, every
 * mass an output, against the dynamic-stiffness recursion in long double:
 * Z_0 = k_0' - w^2 m_0, Z_i = -w^2 m_i + k_i' Z_(i-1) / (k_i' + Z_(i-1)),
 * z_top = 1 / Z_top, z_(i-1) = z_i k_i' / (k_i' + Z_(i-1)) with
 * k' = k + jwc.  At high frequency the far end is hundreds of dB below the
 * force: the check is componentwise, not relative to the largest output.
 */
#define CHAIN_N 40

static void test_chain_recursion(void **state)
{
    char *text = malloc(8192);
    double ms[CHAIN_N], ks[CHAIN_N], cs[CHAIN_N], om, smallest = 1.0;
    size_t pos = 0, i;
    tf_model *m;
    tf_sparse *w;

    (void)state;
    assert_non_null(text);
    for (i = 0; i < CHAIN_N; i++) {
        ms[i] = 0.37 + fmod(0.6180339887 * (double)(i + 1), 1.0) * 2.9;
        ks[i] = 700.0 * (1.0 + 13.0 * fmod(0.7548776662 * (double)(i + 1), 1.0));
        cs[i] = 0.21 + 3.7 * fmod(0.5698402910 * (double)(i + 1), 1.0);
        pos += (size_t)snprintf(text + pos, 8192 - pos, "mass m%zu %.17g\n", i, ms[i]);
    }
    for (i = 0; i < CHAIN_N; i++) {
        char below[32];

        if (i == 0)
            snprintf(below, sizeof below, "ground");
        else
            snprintf(below, sizeof below, "m%zu", i - 1);
        pos += (size_t)snprintf(text + pos, 8192 - pos, "link l%zu m%zu %s %.17g %.17g\n", i, i,
                                below, ks[i], cs[i]);
    }
    pos += (size_t)snprintf(text + pos, 8192 - pos, "force m%d\noutput", CHAIN_N - 1);
    for (i = 0; i < CHAIN_N; i++)
        pos += (size_t)snprintf(text + pos, 8192 - pos, " m%zu", i);
    snprintf(text + pos, 8192 - pos, "\n");
    m = parse_model(text);
    w = sparse(m);
    for (om = 0.0913; om < 4000.0; om *= 1.29) {
        long double complex z[CHAIN_N], zs[CHAIN_N];
        double complex h[CHAIN_N];
        char err[TF_ERRLEN];
        long double lw = om;

        zs[0] = ks[0] + I * lw * cs[0] - lw * lw * ms[0];
        for (i = 1; i < CHAIN_N; i++) {
            long double complex kp = ks[i] + I * lw * cs[i];

            zs[i] = -lw * lw * ms[i] + kp * zs[i - 1] / (kp + zs[i - 1]);
        }
        z[CHAIN_N - 1] = 1.0L / zs[CHAIN_N - 1];
        for (i = CHAIN_N - 1; i > 0; i--) {
            long double complex kp = ks[i] + I * lw * cs[i];

            z[i - 1] = z[i] * kp / (kp + zs[i - 1]);
        }
        assert_int_equal(tf_sparse_eval(w, om, h, err), TF_OK);
        for (i = 0; i < CHAIN_N; i++) {
            assert_crel(h[i], (double complex)z[i], 1e-11);
            if (cabs(h[i]) < smallest)
                smallest = cabs(h[i]);
        }
    }
    assert_true(smallest < 1e-100); /* the far end was reached deep down */
    tf_sparse_free(w);
    tf_model_free(m);
    free(text);
}

/* The paper's model (free-floating, kgf units) against the Hessenberg path. */
static void test_paper_model(void **state)
{
    tf_model *m = NULL;
    char err[TF_ERRLEN];

    (void)state;
    assert_int_equal(tf_model_builtin(&m, err), TF_OK);
    against_hessenberg(m, 0.01, 1000.0, 400, 1e-9);
    tf_model_free(m);
}

static unsigned next_rand(unsigned *seed)
{
    *seed = *seed * 1103515245u + 12345u;
    return *seed >> 8;
}

/* 0 <= u < 1 from the seed. */
static double uniform(unsigned *seed)
{
    return (double)(next_rand(seed) % 1000003u) / 1000003.0;
}

/*
 * A random branched chain of nm masses as netlist text: masses 0.2 to 20 kg
 * (log-uniform), each mass hung from one of the few before it, one ground
 * link, a few cross links (loops), now and then a parallel link, a spring
 * or a damper alone; kgf units every other model; outputs the force mass,
 * the last and a middle mass.
 */
static char *random_model(unsigned *seed, size_t nm, int floating)
{
    size_t cap = 160 * (nm + 16), pos = 0, i, extra;
    char *t = malloc(cap);

    assert_non_null(t);
    if (*seed % 2)
        pos += (size_t)snprintf(t + pos, cap - pos, "units kgf 9.81\n");
    for (i = 0; i < nm; i++)
        pos += (size_t)snprintf(t + pos, cap - pos, "mass m%zu %.9g\n", i,
                                0.2 * pow(100.0, uniform(seed)));
    for (i = 1; i < nm; i++) {
        size_t back = 1 + next_rand(seed) % (i < 4 ? i : 4);
        double k = 200.0 * pow(100.0, uniform(seed)), c = 0.1 + 20.0 * uniform(seed);
        unsigned kind = next_rand(seed) % 16;

        if (kind == 0)
            k = 0.0; /* a damper alone */
        else if (kind == 1)
            c = 0.0; /* a spring alone */
        pos += (size_t)snprintf(t + pos, cap - pos, "link l%zu m%zu m%zu %.9g %.9g\n", i, i - back,
                                i, k, c);
    }
    extra = 1 + nm / 10;
    for (i = 0; i < extra && nm > 2; i++) {
        size_t a = next_rand(seed) % nm, b = next_rand(seed) % nm;

        if (a == b)
            b = (a + 1) % nm;
        pos += (size_t)snprintf(t + pos, cap - pos, "link x%zu m%zu m%zu %.9g %.9g\n", i, a, b,
                                100.0 * pow(10.0, uniform(seed)), 0.5 * uniform(seed));
    }
    if (!floating)
        pos += (size_t)snprintf(t + pos, cap - pos, "link g m%zu ground %.9g %.9g\n",
                                next_rand(seed) % nm, 3000.0 * (0.5 + uniform(seed)),
                                2.0 + 5.0 * uniform(seed));
    /* Outputs m0, the last and a middle mass, each once. */
    if (nm < 3)
        snprintf(t + pos, cap - pos, "force m0\noutput m0 m%zu\n", nm - 1);
    else
        snprintf(t + pos, cap - pos, "force m0\noutput m0 m%zu m%zu\n", nm - 1, nm / 2);
    return t;
}

/* Random branched models of 2 to 60 masses, grounded and floating, against
 * the Hessenberg path to 1e-9 relative on every output, and against the
 * long-double oracle to 1e-12. */
static void test_random_models(void **state)
{
    unsigned seed = 20261216u;
    size_t trial;
    double worst = 0.0;

    (void)state;
    for (trial = 0; trial < 36; trial++) {
        size_t nm = 2 + (trial * 59) / 35;
        char *text = random_model(&seed, nm, trial % 5 == 4);
        tf_model *m = parse_model(text);
        double e = against_hessenberg(m, 0.02, 300.0, 120, 1e-9);

        if (e > worst)
            worst = e;
        tf_model_free(m);
        free(text);
    }
    /* The sparse solve is componentwise accurate to about its settling
     * test, far inside the 1e-9 both paths are held to. */
    if (worst >= 1e-12)
        print_error("largest relative difference from the oracle %.3g\n", worst);
    assert_true(worst < 1e-12);
}

/*
 * Two free masses m1, m2 joined by k' = k + jwc, force on m1:
 * z1 = (k' - w^2 m2) / (w^2 (w^2 m1 m2 - k' (m1 + m2))), z2 = k' / (same).
 * Far below the mode sqrt(k (m1 + m2) / (m1 m2)), K - w^2 M is nearly
 * singular, yet the solution (rigid motion -1 / (w^2 (m1 + m2)) plus the
 * elastic one) is well conditioned componentwise: refinement from the
 * difference-form residual must keep it.  At w/w_n = 1e-6 (condition
 * number 1e12) the answer has to be right, and at any lower frequency it
 * is either right or refused, never wrong.
 */
static void test_floating_low_frequency(void **state)
{
    const double m1 = 1.731, m2 = 0.4219, k = 5123.0, c = 2.17;
    tf_model *m = parse_model("mass a 1.731\nmass b 0.4219\nlink ab a b 5123 2.17\n"
                              "force a\noutput a b\n");
    tf_sparse *w = sparse(m);
    double wn = sqrt(k * (m1 + m2) / (m1 * m2)), ratio;
    int refused = 0;

    (void)state;
    for (ratio = 10.0; ratio > 1e-14; ratio /= 7.3) {
        long double lw = wn * ratio;
        long double complex kp = k + I * lw * c;
        long double complex den = lw * lw * (lw * lw * m1 * m2 - kp * (m1 + m2));
        double complex h[2];
        char err[TF_ERRLEN] = "";
        int rc = tf_sparse_eval(w, (double)lw, h, err);

        if (rc == TF_ENUMERIC) {
            assert_true(ratio < 1e-6);
            assert_non_null(strstr(err, "floating"));
            refused++;
            continue;
        }
        assert_int_equal(rc, TF_OK);
        assert_crel(h[0], (double complex)((kp - lw * lw * m2) / den), 1e-10);
        assert_crel(h[1], (double complex)(kp / den), 1e-10);
    }
    assert_true(refused > 0); /* 1e-14 is far below what double precision resolves */
    tf_sparse_free(w);
    tf_model_free(m);
}

/* A floating random chain, an isolated mass and a separate floating pair
 * (parts that share no link: BTF blocks) against the Hessenberg path; the
 * outputs on parts the force does not reach are exactly 0. */
static void test_disconnected_parts(void **state)
{
    unsigned seed = 777u;
    char *text = random_model(&seed, 17, 1), *more;
    size_t len = strlen(text);
    tf_model *m;

    (void)state;
    more = malloc(len + 256);
    assert_non_null(more);
    /* Insert before the force line. */
    memcpy(more, text, len);
    more[len] = '\0';
    *strstr(more, "force") = '\0';
    strcat(more, "mass lone 0.77\nmass p1 1.3\nmass p2 2.9\nlink pp p1 p2 450 1.1\n"
                 "force m3\noutput m3 lone p2 m16\n");
    m = parse_model(more);
    against_hessenberg(m, 0.1, 100.0, 50, 1e-9);
    tf_model_free(m);
    free(text);
    free(more);
}

/* A sweep factors its frequencies without pivoting: on a damped chain
 * none needs KLU's pivoted factorisation. */
static void test_unpivoted_first(void **state)
{
    unsigned seed = 4242u;
    char *text = random_model(&seed, 50, 0);
    tf_model *m = parse_model(text);
    tf_sparse *w = sparse(m);
    tf_sparse_info info;
    double om[300];
    double complex h[900];
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    assert_int_equal(tf_freqresp_grid(0.05, 200.0, 300, om, err), TF_OK);
    for (i = 0; i < 300; i++)
        om[i] *= 2 * M_PI;
    assert_int_equal(tf_sparse_sweep(w, om, 300, h, err), TF_OK);
    tf_sparse_stats(w, &info);
    assert_int_equal(info.n_mass, 50);
    assert_int_equal(info.evals, 300);
    assert_int_equal(info.unpivoted, 300);
    assert_int_equal(info.factors, info.repivots);
    assert_true(info.factors < 30);
    assert_true(info.refine_steps >= 300); /* at least one correction a frequency */
    assert_true(info.refine_steps <= 300 * 3);
    assert_true(info.nnz >= 50 + 2 * 49);
    assert_true(info.lu_nnz >= info.nnz);
    tf_sparse_free(w);
    tf_model_free(m);
    free(text);
}

/*
 * A network in which every mass links to every other fills L completely:
 * its list of updates (n^3 / 6 of them) is over the cap of 8 an entry of
 * A, so the frequencies after the first are refactored by KLU in its kept
 * pivot order instead, judged as unpivoted factors are, and agree with
 * the Hessenberg path as ever.
 */
static void test_dense_network_refactors(void **state)
{
    enum { N = 60 };
    size_t cap = 64 * N * N, pos = 0, i, j;
    char *text = malloc(cap);
    tf_model *m;
    tf_sparse *w;
    tf_sparse_info info;
    double om[60];
    double complex h[120];
    char err[TF_ERRLEN];

    (void)state;
    assert_non_null(text);
    for (i = 0; i < N; i++)
        pos += (size_t)snprintf(text + pos, cap - pos, "mass m%zu %.2f\n", i,
                                1.0 + 0.1 * (double)(i % 7));
    pos += (size_t)snprintf(text + pos, cap - pos, "link g m0 ground 10000 5\n");
    for (i = 0; i < N; i++)
        for (j = i + 1; j < N; j++)
            pos += (size_t)snprintf(text + pos, cap - pos, "link l%zu_%zu m%zu m%zu %zu %.1f\n", i,
                                    j, i, j, 1000 + 37 * ((i * j) % 11),
                                    0.5 + 0.1 * (double)((i + j) % 5));
    pos += (size_t)snprintf(text + pos, cap - pos, "force m0\noutput m0 m59\n");
    assert_true(pos < cap);
    m = parse_model(text);
    against_hessenberg(m, 0.1, 100.0, 60, 1e-9);
    w = sparse(m);
    assert_int_equal(tf_freqresp_grid(0.1, 100.0, 60, om, err), TF_OK);
    for (i = 0; i < 60; i++)
        om[i] *= 2 * M_PI;
    assert_int_equal(tf_sparse_sweep(w, om, 60, h, err), TF_OK);
    tf_sparse_stats(w, &info);
    assert_true(info.factors >= 1);
    assert_true(info.unpivoted >= 50);
    assert_true(info.lu_nnz >= (size_t)N * N);
    tf_sparse_free(w);
    tf_model_free(m);
    free(text);
}

/*
 * Unpivoted factors that do not serve: two masses, the first grounded,
 * with light damping.  At w^2 = (k1 + k12) / m1 the first diagonal entry
 * is only jw (c1 + c12) against a coupling of k12, so elimination without
 * pivoting grows the factors by about k12 / (w (c1 + c12)); the solve's
 * backward error shows it and the frequency is solved again after KLU's
 * factorisation with pivoting.  Each side's first
 * pivot is made small in turn, and every answer checked against Cramer's
 * rule on the 2 x 2 system in long double.  At the second resonance a's
 * response is k12 - w^2 m2 + jw c12 over the determinant, 2000 less 2000
 * plus 0.11j: a relative change of eps in m2 moves it by 2000 eps / 0.11,
 * so no double solve can promise it beyond about 4e-12 (it comes out
 * 2.3e-12 off, in the kept order or not).
 */
static void test_unpivoted_refused(void **state)
{
    const double m1 = 1.3, m2 = 0.7, k1 = 1000.0, c1 = 1e-3, k12 = 2000.0, c12 = 2e-3;
    tf_model *m = parse_model("mass a 1.3\nmass b 0.7\nlink g a ground 1000 1e-3\n"
                              "link ab a b 2000 2e-3\nforce a\noutput a b\n");
    tf_sparse *w = sparse(m);
    tf_sparse_info info;
    const double om[4] = {1.0, sqrt((k1 + k12) / m1), 2.0, sqrt(k12 / m2)};
    double complex h[2];
    char err[TF_ERRLEN];
    size_t i;

    (void)state;
    for (i = 0; i < 4; i++) {
        /* in long double: near the resonances the diagonal cancels */
        const long double lw = om[i];
        long double complex a11 = k1 + k12 - lw * lw * m1 + I * lw * (c1 + c12);
        long double complex a22 = k12 - lw * lw * m2 + I * lw * c12;
        long double complex a12 = -(k12 + I * lw * c12), det = a11 * a22 - a12 * a12;

        assert_int_equal(tf_sparse_eval(w, om[i], h, err), TF_OK);
        assert_crel(h[0], (double complex)(a22 / det), 1e-11);
        assert_crel(h[1], (double complex)(-a12 / det), 1e-13);
    }
    tf_sparse_stats(w, &info);
    assert_int_equal(info.evals, 4);
    assert_int_equal(info.unpivoted, 4);
    assert_true(info.repivots >= 1);
    assert_true(info.factors == info.repivots);
    tf_sparse_free(w);
    tf_model_free(m);
}

/* Frequencies that are not > 0 and finite, or so high that w^2 m overflows. */
static void test_bad_frequency(void **state)
{
    tf_model *m = parse_model("mass m 2.5\nlink s m ground 1000 3\nforce m\n");
    tf_sparse *w = sparse(m);
    const double bad[] = {0.0, -1.0, NAN, INFINITY, -INFINITY, 1e160};
    double complex h[1];
    size_t i;

    (void)state;
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        char err[TF_ERRLEN] = "";

        assert_int_equal(tf_sparse_eval(w, bad[i], h, err), TF_EINPUT);
        assert_non_null(strstr(err, "rad/s"));
    }
    /* The workspace still works after refusals. */
    assert_crel(eval(w, 10.0), 1.0 / (1000.0 - 250.0 + 30.0 * I), 1e-14);
    tf_sparse_free(w);
    tf_model_free(m);
}

/*
 * Undamped models: at w = 2 exactly, k - m w^2 = 4 - 1 * 4 is 0 in floating
 * point, a zero pivot, refused as a pole.  A two-mass chain at a computed
 * natural frequency (not exact) is refused or, if the refinement settles,
 * right against the 2 x 2 inverse in long double; just beside it the answer
 * is large and right.
 */
static void test_undamped_pole(void **state)
{
    tf_model *one = parse_model("mass m 1\nlink s m ground 4 0\nforce m\n");
    tf_model *two = parse_model("mass a 1.3\nmass b 0.7\nlink g a ground 900 0\n"
                                "link ab a b 400 0\nforce a\noutput a b\n");
    tf_sparse *w1 = sparse(one), *w2 = sparse(two);
    const double m1 = 1.3, m2 = 0.7, k1 = 900.0, k2 = 400.0;
    /* Natural frequencies: roots of m1 m2 s^2 - (m1 k2 + m2 (k1 + k2)) s + k1 k2 = 0, s = w^2. */
    double bq = m1 * k2 + m2 * (k1 + k2), disc = sqrt(bq * bq - 4.0 * m1 * m2 * k1 * k2);
    double s1 = (bq - disc) / (2.0 * m1 * m2), wn = sqrt(s1);
    double complex h[2];
    char err[TF_ERRLEN] = "";
    int rc, j;

    (void)state;
    assert_int_equal(tf_sparse_eval(w1, 2.0, h, err), TF_ENUMERIC);
    assert_non_null(strstr(err, "pole"));
    assert_crel(eval(w1, 2.001), 1.0 / (4.0 - 2.001 * 2.001), 1e-13);
    for (j = -1; j <= 1; j++) {
        double om = j == 0 ? wn : wn * (1.0 + 1e-6 * j);
        long double lw = om, z11 = k1 + k2 - lw * lw * m1, z22 = k2 - lw * lw * m2;
        long double det = z11 * z22 - (long double)k2 * k2;

        rc = tf_sparse_eval(w2, om, h, err);
        if (j == 0 && rc == TF_ENUMERIC) {
            assert_non_null(strstr(err, "pole"));
            continue;
        }
        assert_int_equal(rc, TF_OK);
        assert_crel(h[0], (double)(z22 / det), 1e-9);
        assert_crel(h[1], (double)(k2 / det), 1e-9);
    }
    tf_sparse_free(w1);
    tf_sparse_free(w2);
    tf_model_free(one);
    tf_model_free(two);
}

/*
 * tf_sparse_certify on a damped two-mass chain against its 2 x 2 inverse
 * in long double: one unrefined solve (TF_SPARSE_UNREFINED) close to it,
 * a weighted sum of the refined outputs, its bound small; a sum
 * whose terms cancel to rounding is refused by its bound (bounded as the
 * sum, not term by term); beside an undamped pole the uncertified solve
 * answers but the certificate does not vouch for it; and a certificate
 * asked at another frequency than the latest solve is refused.
 */
static void test_certify(void **state)
{
    tf_model *m = parse_model("mass a 1.3\nmass b 0.7\nlink g a ground 900 3.1\n"
                              "link ab a b 400 0.37\nforce a\noutput a b\n");
    tf_model *u = parse_model("mass a 1.3\nmass b 0.7\nlink g a ground 900 0\n"
                              "link ab a b 400 0\nforce a\noutput a b\n");
    tf_sparse *w = sparse(m), *wu = sparse(u);
    const double m1 = 1.3, m2 = 0.7, k1 = 900.0, k2 = 400.0, c1 = 3.1, c2 = 0.37;
    const double complex wt[2] = {0.37 - 0.21 * I, 1.9};
    double bq = m1 * k2 + m2 * (k1 + k2), disc = sqrt(bq * bq - 4.0 * m1 * m2 * k1 * k2);
    double wn = sqrt((bq - disc) / (2.0 * m1 * m2)), bound = 0.0;
    double complex h[2], val = 0.0, cw[2];
    char err[TF_ERRLEN] = "";
    int i, rc;

    (void)state;
    for (i = 0; i < 7; i++) {
        double om = 3.7 * pow(2.1, i);
        long double complex lw = om, y2 = k2 + I * lw * c2;
        long double complex z11 = k1 + I * lw * c1 + y2 - lw * lw * m1, z22 = y2 - lw * lw * m2;
        long double complex det = z11 * z22 - y2 * y2, want = (wt[0] * z22 + wt[1] * y2) / det;

        /* One unrefined solve: backward stable, close already. */
        assert_int_equal(tf_sparse_eval_uncertified(w, om, TF_SPARSE_UNREFINED, h, NULL, err),
                         TF_OK);
        assert_crel(h[0], (double complex)(z22 / det), 1e-12);
        assert_crel(h[1], (double complex)(y2 / det), 1e-12);
        assert_int_equal(tf_sparse_eval_uncertified(w, om, 0, h, NULL, err), TF_OK);
        assert_int_equal(tf_sparse_certify(w, om, wt, &val, &bound, err), TF_OK);
        assert_crel(val, (double complex)want, 1e-13);
        assert_true(bound < 1e-12);
        /* Weights that cancel: h_a - (h_a / h_b) h_b is rounding alone. */
        cw[0] = 1.0;
        cw[1] = -h[0] / h[1];
        assert_int_equal(tf_sparse_certify(w, om, cw, &val, &bound, err), TF_OK);
        assert_true(bound > TF_SPARSE_ACCEPT);
    }
    assert_int_equal(tf_sparse_certify(w, 1.234, wt, &val, &bound, err), TF_EINPUT);
    rc = tf_sparse_eval_uncertified(wu, wn * (1.0 + 1e-13), 0, h, NULL, err);
    if (rc == TF_OK) {
        assert_int_equal(tf_sparse_certify(wu, wn * (1.0 + 1e-13), wt, &val, &bound, err), TF_OK);
        assert_true(bound > TF_SPARSE_ACCEPT);
        assert_int_equal(tf_sparse_eval(wu, wn * (1.0 + 1e-13), h, err), TF_ENUMERIC);
    } else {
        assert_int_equal(rc, TF_ENUMERIC);
    }
    /* Repivoted, the same answer away from the pole. */
    assert_int_equal(tf_sparse_eval_uncertified(w, 17.3, TF_SPARSE_REPIVOT, h, NULL, err), TF_OK);
    assert_int_equal(tf_sparse_certify(w, 17.3, wt, &val, &bound, err), TF_OK);
    assert_true(bound < 1e-12);
    tf_sparse_free(w);
    tf_sparse_free(wu);
    tf_model_free(m);
    tf_model_free(u);
}

/*
 * tf_sparse_set_rhs and tf_sparse_resolve on the damped two-mass chain
 * against its 2 x 2 inverse in long double: a right-hand side on both
 * masses (each value at its own mass, whatever KLU's order), a second one
 * solved with the same factors, a functional of it certified; NULL brings
 * back the unit force; a resolve at another frequency and a value that is
 * not finite are refused.
 */
static void test_rhs(void **state)
{
    tf_model *m = parse_model("mass a 1.3\nmass b 0.7\nlink g a ground 900 3.1\n"
                              "link ab a b 400 0.37\nforce a\noutput a b\n");
    tf_sparse *w = sparse(m);
    const double m1 = 1.3, m2 = 0.7, k1 = 900.0, k2 = 400.0, c1 = 3.1, c2 = 0.37;
    const double complex f1[2] = {0.61 + 2.3 * I, -1.7}, f2[2] = {-0.29, 4.1 - 0.8 * I};
    const double complex wt[2] = {1.0, -1.0};
    double complex h[2], val, bad[2] = {1.0, NAN};
    double bound, factors;
    char err[TF_ERRLEN] = "";
    tf_sparse_info info;
    int i;

    (void)state;
    for (i = 0; i < 6; i++) {
        double om = 2.9 * pow(2.3, i);
        long double complex lw = om, y2 = k2 + I * lw * c2;
        long double complex z11 = k1 + I * lw * c1 + y2 - lw * lw * m1, z22 = y2 - lw * lw * m2;
        long double complex det = z11 * z22 - y2 * y2;

        assert_int_equal(tf_sparse_set_rhs(w, f1, err), TF_OK);
        assert_int_equal(tf_sparse_eval_uncertified(w, om, 0, h, NULL, err), TF_OK);
        assert_crel(h[0], (double complex)((z22 * f1[0] + y2 * f1[1]) / det), 1e-13);
        assert_crel(h[1], (double complex)((y2 * f1[0] + z11 * f1[1]) / det), 1e-13);
        tf_sparse_stats(w, &info);
        factors = (double)(info.factors + info.unpivoted);
        assert_int_equal(tf_sparse_set_rhs(w, f2, err), TF_OK);
        assert_int_equal(tf_sparse_resolve(w, om, h, err), TF_OK);
        tf_sparse_stats(w, &info);
        assert_true((double)(info.factors + info.unpivoted) == factors); /* no new factors */
        assert_crel(h[0], (double complex)((z22 * f2[0] + y2 * f2[1]) / det), 1e-13);
        assert_crel(h[1], (double complex)((y2 * f2[0] + z11 * f2[1]) / det), 1e-13);
        assert_int_equal(tf_sparse_certify(w, om, wt, &val, &bound, err), TF_OK);
        assert_crel(val, (double complex)(((z22 - y2) * f2[0] + (y2 - z11) * f2[1]) / det), 1e-12);
        assert_true(bound < 1e-12);
        assert_int_equal(tf_sparse_resolve(w, om * 1.01, h, err), TF_EINPUT);
        /* The unit force again: the certified default. */
        assert_int_equal(tf_sparse_set_rhs(w, NULL, err), TF_OK);
        assert_int_equal(tf_sparse_eval(w, om, h, err), TF_OK);
        assert_crel(h[0], (double complex)(z22 / det), 1e-13);
        assert_crel(h[1], (double complex)(y2 / det), 1e-13);
    }
    assert_int_equal(tf_sparse_set_rhs(w, bad, err), TF_EINPUT);
    tf_sparse_free(w);
    tf_model_free(m);
}

/* A model filled in memory that breaks an invariant is refused with a
 * message, and *out stays NULL. */
static void test_bad_models(void **state)
{
    tf_model *m = parse_model("mass a 1.5\nmass b 2.5\nlink l a b 100 1\nlink g a ground 50 "
                              "0.5\nforce a\noutput a b\n");
    tf_sparse *w = NULL;
    size_t bad_out = 2, masses[2];
    char err[TF_ERRLEN];
    int i;

    (void)state;
    for (i = 0; i < 9; i++) {
        tf_model *c = tf_model_copy(m);
        const size_t *out = masses;
        size_t p;

        assert_non_null(c);
        assert_true(c->n_output <= 2);
        p = tf_model_out_masses(c, masses);
        switch (i) {
        case 0:
            p = 0;
            break;
        case 1:
            out = &bad_out;
            p = 1;
            break;
        case 2:
            c->force = 7;
            break;
        case 3:
            c->mass[1].m = 0.0;
            break;
        case 4:
            c->mass[0].m = NAN;
            break;
        case 5:
            c->link[0].b = 0;
            break; /* a to itself */
        case 6:
            c->link[0].b = 9;
            break;
        case 7:
            c->link[1].k = -1.0;
            break;
        case 8:
            c->link[0].k = c->link[0].c = 0.0;
            break;
        }
        err[0] = '\0';
        w = (tf_sparse *)1;
        assert_int_equal(tf_sparse_alloc(c, out, p, &w, err), TF_EINPUT);
        assert_null(w);
        assert_true(strlen(err) > 0);
        tf_model_free(c);
    }
    tf_model_free(m);
    tf_sparse_free(NULL);
}

/* Links that are finite alone but whose sum at a mass overflows. */
static void test_overflowing_sum(void **state)
{
    tf_model *m = parse_model("mass a 1\nmass b 1\nlink l a b 1e308 0\nlink g a ground 1e308 0\n"
                              "force a\n");
    tf_sparse *w = (tf_sparse *)1;
    char err[TF_ERRLEN] = "";

    (void)state;
    size_t idx[1] = {0};

    assert_int_equal(tf_sparse_alloc(m, idx, 1, &w, err), TF_EINPUT);
    assert_null(w);
    assert_non_null(strstr(err, "overflows"));
    tf_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_mass_closed_form),
        cmocka_unit_test(test_units_scaled),
        cmocka_unit_test(test_damper_only),
        cmocka_unit_test(test_chain_recursion),
        cmocka_unit_test(test_paper_model),
        cmocka_unit_test(test_random_models),
        cmocka_unit_test(test_floating_low_frequency),
        cmocka_unit_test(test_disconnected_parts),
        cmocka_unit_test(test_unpivoted_first),
        cmocka_unit_test(test_dense_network_refactors),
        cmocka_unit_test(test_unpivoted_refused),
        cmocka_unit_test(test_bad_frequency),
        cmocka_unit_test(test_undamped_pole),
        cmocka_unit_test(test_certify),
        cmocka_unit_test(test_rhs),
        cmocka_unit_test(test_bad_models),
        cmocka_unit_test(test_overflowing_sum),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
