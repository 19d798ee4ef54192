/* test_ldl.c: unpivoted L D L' factors against a dense solve and a dense elimination's fill. */
#include "testutil.h"

#include "numeric/ldl.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A symmetric pattern and its values, dense for the oracles and in
 * compressed columns (both triangles, sorted) for the factors. */
typedef struct {
    size_t n;
    unsigned char *nz;   /* n x n: entry (i, j) present */
    double complex *a;   /* n x n, column major */
    tf_ldl_idx *ap, *ai; /* compressed columns */
    double *ax;          /* (re, im) pairs */
} matrix;

static double uniform(unsigned *seed)
{
    *seed = *seed * 1103515245u + 12345u;
    return (double)((*seed >> 8) & 0xffffu) / 65536.0;
}

/* A random tree of n nodes (node i hangs from one of 0..i-1) with extra
 * cross links, complex symmetric values, and a diagonal that dominates
 * its row by a margin (no pivot comes near 0). */
static matrix random_matrix(unsigned *seed, size_t n, size_t extra)
{
    matrix m;
    size_t i, j, e, q = 0;

    m.n = n;
    m.nz = calloc(n * n, 1);
    m.a = calloc(n * n, sizeof *m.a);
    assert_non_null(m.nz);
    assert_non_null(m.a);
    for (i = 1; i < n + extra; i++) {
        size_t a = i < n ? i : (size_t)(uniform(seed) * (double)n) % n;
        size_t b = (size_t)(uniform(seed) * (double)(i < n ? i : n)) % (i < n ? i : n);
        double complex v = CMPLX(uniform(seed) - 0.5, uniform(seed) - 0.5);

        if (a == b)
            continue;
        m.nz[a + b * n] = m.nz[b + a * n] = 1;
        m.a[a + b * n] = m.a[b + a * n] = v;
    }
    for (i = 0; i < n; i++) {
        double row = 0.0;

        for (j = 0; j < n; j++)
            row += cabs(m.a[i + j * n]);
        m.nz[i + i * n] = 1;
        m.a[i + i * n] = CMPLX(row + 0.5 + uniform(seed), uniform(seed) - 0.5);
    }
    m.ap = malloc((n + 1) * sizeof *m.ap);
    for (e = 0, i = 0; i < n * n; i++)
        e += m.nz[i];
    m.ai = malloc(e * sizeof *m.ai);
    m.ax = malloc(2 * e * sizeof *m.ax);
    assert_non_null(m.ap);
    assert_non_null(m.ai);
    assert_non_null(m.ax);
    for (j = 0; j < n; j++) {
        m.ap[j] = (tf_ldl_idx)q;
        for (i = 0; i < n; i++)
            if (m.nz[i + j * n]) {
                m.ai[q] = (tf_ldl_idx)i;
                m.ax[2 * q] = creal(m.a[i + j * n]);
                m.ax[2 * q + 1] = cimag(m.a[i + j * n]);
                q++;
            }
    }
    m.ap[n] = (tf_ldl_idx)q;
    return m;
}

static void matrix_free(matrix *m)
{
    free(m->nz);
    free(m->a);
    free(m->ap);
    free(m->ai);
    free(m->ax);
}

/* The entries below the diagonal of L by a dense symbolic elimination:
 * eliminating k joins every pair of its remaining neighbours. */
static size_t dense_fill(const matrix *m)
{
    const size_t n = m->n;
    unsigned char *s = malloc(n * n);
    size_t i, j, k, count = 0;

    assert_non_null(s);
    memcpy(s, m->nz, n * n);
    for (k = 0; k < n; k++)
        for (i = k + 1; i < n; i++) {
            if (!s[i + k * n])
                continue;
            count++;
            for (j = k + 1; j < n; j++)
                if (s[j + k * n])
                    s[i + j * n] = s[j + i * n] = 1;
        }
    free(s);
    return count;
}

/* Trees, chains and looped patterns of 1 to 60 unknowns: the factors'
 * fill is the dense elimination's, and two right-hand sides solve as
 * zgesv solves them, to 1e-12 of the solution's largest entry. */
static void test_against_dense(void **state)
{
    unsigned seed = 2718u;
    size_t trial;

    (void)state;
    for (trial = 0; trial < 60; trial++) {
        const size_t n = 1 + trial, extra = trial % 3 == 0 ? 0 : trial / 4;
        matrix m = random_matrix(&seed, n, extra);
        double complex *dense = malloc(n * n * sizeof *dense), *b = malloc(2 * n * sizeof *b);
        double *x = malloc(4 * n * sizeof *x);
        lapack_int *ipiv = malloc(n * sizeof *ipiv);
        tf_ldl *f = NULL;
        size_t i;

        assert_non_null(dense);
        assert_non_null(b);
        assert_non_null(x);
        assert_non_null(ipiv);
        assert_int_equal(tf_ldl_analyze(n, m.ap, m.ai, (size_t)-1, &f), 0);
        assert_int_equal(tf_ldl_nnz(f), dense_fill(&m));
        assert_int_equal(tf_ldl_factor(f, m.ax), 0);
        for (i = 0; i < 2 * n; i++) {
            b[i] = CMPLX(uniform(&seed) - 0.5, uniform(&seed) - 0.5);
            x[2 * i] = creal(b[i]);
            x[2 * i + 1] = cimag(b[i]);
        }
        tf_ldl_solve(f, x, 2);
        memcpy(dense, m.a, n * n * sizeof *dense);
        assert_int_equal(LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, 2, dense, (lapack_int)n,
                                       ipiv, b, (lapack_int)n),
                         0);
        for (i = 0; i < 2 * n; i++) {
            double big = 0.0;
            size_t c = i / n, r;

            for (r = 0; r < n; r++)
                big = fmax(big, cabs(b[c * n + r]));
            assert_true(cabs(CMPLX(x[2 * i], x[2 * i + 1]) - b[i]) <= 1e-12 * big);
        }
        tf_ldl_free(f);
        matrix_free(&m);
        free(dense);
        free(b);
        free(x);
        free(ipiv);
    }
}

/* A pivot that is exactly 0 is refused, first or later; the factors
 * then factor the next matrix on the same pattern as ever. */
static void test_zero_pivot(void **state)
{
    const tf_ldl_idx ap[] = {0, 2, 4}, ai[] = {0, 1, 0, 1};
    const double first[] = {0, 0, 1, 0, 1, 0, 2, 0};  /* [0 1; 1 2] */
    const double second[] = {1, 0, 1, 0, 1, 0, 1, 0}; /* [1 1; 1 1]: D_2 = 0 */
    const double good[] = {2, 1, 1, 0, 1, 0, 3, -1};  /* [2+j 1; 1 3-j] */
    double x[4] = {1, 0, 0, 0};
    tf_ldl *f = NULL;
    double complex det = CMPLX(2, 1) * CMPLX(3, -1) - 1.0;

    (void)state;
    assert_int_equal(tf_ldl_analyze(2, ap, ai, 100, &f), 0);
    assert_int_equal(tf_ldl_nnz(f), 1);
    assert_int_equal(tf_ldl_factor(f, first), -1);
    assert_int_equal(tf_ldl_factor(f, second), -1);
    assert_int_equal(tf_ldl_factor(f, good), 0);
    tf_ldl_solve(f, x, 1);
    assert_true(cabs(CMPLX(x[0], x[1]) - CMPLX(3, -1) / det) < 1e-15);
    assert_true(cabs(CMPLX(x[2], x[3]) + 1.0 / det) < 1e-15);
    tf_ldl_free(f);
}

/* A star eliminated centre first fills completely: n - 1 entries in the
 * centre's column make (n - 1) n / 2 updates, over a small cap (1 back),
 * within a larger one. */
static void test_update_cap(void **state)
{
    enum { N = 6 };
    tf_ldl_idx ap[N + 1], ai[3 * N];
    tf_ldl *f = NULL;
    size_t j, q = 0;

    (void)state;
    for (j = 0; j < N; j++) {
        ap[j] = (tf_ldl_idx)q;
        if (j == 0) {
            for (size_t i = 0; i < N; i++)
                ai[q++] = (tf_ldl_idx)i;
        } else {
            ai[q++] = 0;
            ai[q++] = (tf_ldl_idx)j;
        }
    }
    ap[N] = (tf_ldl_idx)q;
    assert_int_equal(tf_ldl_analyze(N, ap, ai, 10, &f), 1);
    assert_null(f);
    assert_int_equal(tf_ldl_analyze(N, ap, ai, 1000, &f), 0);
    assert_int_equal(tf_ldl_nnz(f), (N - 1) * N / 2);
    tf_ldl_free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_against_dense),
        cmocka_unit_test(test_zero_pivot),
        cmocka_unit_test(test_update_cap),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
