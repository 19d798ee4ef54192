/* bench_sparse.c: the sparse solve against the Hessenberg path, and its growth with n (make
 * bench-sparse). */
#include "tfgen/fastresp.h"
#include "tfgen/freqresp.h"
#include "tfgen/model.h"
#include "tfgen/sparse.h"
#include "tfgen/ss.h"
#include "numeric/freqresp_hess.h"
#include "tfgen/status.h"

#include "benchlib.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

/* The output masses of a model made here (at most three). */
static size_t out_idx[3];

/*
 * Three parts, every ratio measured in this run:
 *
 * 1. Cost per frequency (all outputs at once) of the sparse solve and of
 *    the Hessenberg path on the paper's model (24 states) and on random
 *    branched chains of 6 to 1000 masses (12 to 2000 states), their ratio,
 *    the crossover size, and the largest difference between the two; for
 *    reference, the factored form of fastresp.h where it is taken.  Then
 *    argv[2] states (default 20000, 10^4 masses; 0: not run): the sparse
 *    solve on a chain, against the Hessenberg path's work per frequency
 *    alone (freqresp_hess.h) on a Hessenberg matrix made directly, since
 *    the reduction to it would take about an hour; that kernel is timed at
 *    200 and 2000 states too, beside the whole path, to show how far it
 *    stands for it, and the setup is extrapolated from the measured ones.
 * 2. Cost per frequency, setup and memory of the sparse solve against n,
 *    100 to argv[1] (default 10^6) masses, on branched chains with local
 *    and a few long cross links, and on random trees; exponents fitted by
 *    least squares over 10^3 masses and up.  Each size runs in a fresh
 *    process (this program again, with --child), so that its peak RSS
 *    (getrusage) is its own.
 * 3. A 200-point sweep of three outputs of a 10^5-mass random tree, timed
 *    with the setup, against an independent O(n) solve: the tree's
 *    dynamic-stiffness recursion in long double.
 *
 * Models above the file parser's limits are built in memory, through the
 * tf_model struct.  BLAS runs on one thread (make sets
 * OPENBLAS_NUM_THREADS=1).  Times are processor time, not wall time; the
 * machine may be shared, so each short timing is the fastest of a few
 * repetitions and the load average is printed.
 */

#define BUDGET          0.3    /* seconds of sweeping per timing, about */
#define REPEATS         3      /* sweeps per timing; the fastest is kept */
#define FIT_FROM        1000   /* masses: smallest size in the fitted time exponents */
#define MEM_FROM        100000 /* and in the memory one: below it RSS barely moves */
#define WMIN            (2 * M_PI * 0.05)
#define WMAX            (2 * M_PI * 200.0)
#define FAST_MAX_STATES 120   /* the factored form's limit in fastresp.c */
#define DEEP            1e-15 /* -300 dB re 1 m/N: below it the paths are not compared */
#define TREE_BODE       100000
#define TREE_NF         200
#define TREE_CHECK      20    /* frequencies of the 10^5 sweep checked against the recursion */
#define KERNEL_STATES   20000 /* default size of the kernel's part */
#define KERNEL_OMEGA    (2 * M_PI * 3.0) /* rad/s: the kernel's cost does not depend on it */
#define KERNEL_SLACK    1.25             /* the memory it needs times this must be available */

static void die(const char *what, const char *err)
{
    fprintf(stderr, "bench_sparse: %s: %s\n", what, err);
    exit(1);
}

/* splitmix64: a seeded stream of 64-bit values. */
static unsigned long long next64(unsigned long long *s)
{
    unsigned long long z = (*s += 0x9e3779b97f4a7c15ull);

    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

static double unif(unsigned long long *s)
{
    return (double)(next64(s) >> 11) * (1.0 / 9007199254740992.0);
}

enum { CHAIN, TREE };
static const char *const shape_name[] = {"chain", "tree"};

/*
 * A random model of n masses in memory: masses 0.2 to 20 kg and springs
 * 200 to 20000 N/m (log-uniform), dampers 0.1 to 20 N s/m; mass i hangs
 * from one of the four masses before it (CHAIN: a branched chain, depth
 * about n/2.5) or from any earlier mass (TREE: a random recursive tree,
 * depth about log n); one link to ground at a random mass; CHAIN adds n/100
 * local cross links (loops of up to 20 masses) and 3 long ones.  The force
 * acts on mass 0; the outputs are masses 0, n-1 and n/2.
 */
static tf_model *make_model(size_t n, int shape, unsigned long long seed)
{
    tf_model *m = calloc(1, sizeof *m);
    size_t n_cross = shape == CHAIN ? n / 100 + 3 : 0, nl = n + n_cross, i, q = 0;

    if (m == NULL)
        die("model", "out of memory");
    snprintf(m->source, sizeof m->source, "random %s of %zu masses", shape_name[shape], n);
    strcpy(m->units, "si");
    m->scale = 1.0;
    m->mass = calloc(n, sizeof *m->mass);
    m->link = calloc(nl, sizeof *m->link);
    m->output = calloc(3, sizeof *m->output);
    if (!m->mass || !m->link || !m->output)
        die("model", "out of memory");
    for (i = 0; i < n; i++) {
        snprintf(m->mass[i].name, TF_NAMELEN, "m%zu", i);
        m->mass[i].m = 0.2 * pow(100.0, unif(&seed));
    }
    for (i = 1; i < n; i++, q++) {
        size_t parent = shape == CHAIN ? i - 1 - (size_t)(next64(&seed) % (i < 4 ? i : 4))
                                       : (size_t)(next64(&seed) % i);

        snprintf(m->link[q].name, TF_NAMELEN, "l%zu", i);
        m->link[q].a = parent;
        m->link[q].b = i;
        m->link[q].k = 200.0 * pow(100.0, unif(&seed));
        m->link[q].c = 0.1 + 19.9 * unif(&seed);
    }
    snprintf(m->link[q].name, TF_NAMELEN, "g");
    m->link[q].a = (size_t)(next64(&seed) % n);
    m->link[q].b = TF_GROUND;
    m->link[q].k = 5000.0 * (0.5 + unif(&seed));
    m->link[q].c = 5.0 * (0.5 + unif(&seed));
    q++;
    for (i = 0; i < n_cross && n > 22; i++, q++) {
        size_t a = (size_t)(next64(&seed) % (n - 21)) + 21, b;

        b = i < 3 ? (size_t)(next64(&seed) % a) : a - 2 - (size_t)(next64(&seed) % 19);
        snprintf(m->link[q].name, TF_NAMELEN, "x%zu", i);
        m->link[q].a = a;
        m->link[q].b = b;
        m->link[q].k = 100.0 * pow(10.0, unif(&seed));
        m->link[q].c = 0.5 * unif(&seed);
    }
    m->n_mass = n;
    m->n_link = q;
    m->force = 0;
    m->output[0].a = 0;
    m->n_output = 1;
    if (n > 1)
        m->output[m->n_output++].a = n - 1;
    if (n > 2)
        m->output[m->n_output++].a = n / 2;
    return m;
}

static double *grid(size_t nf)
{
    double *w = malloc(nf * sizeof *w);
    char err[TF_ERRLEN];

    if (w == NULL || tf_freqresp_grid(WMIN, WMAX, nf, w, err) != TF_OK)
        die("grid", "cannot make a grid");
    return w;
}

/* ---- 1. against the Hessenberg path ------------------------------------ */

enum { HESS, SPARSE, FAST };

typedef struct {
    tf_freqresp *hess;
    tf_sparse *sp;
    tf_fastresp *fast; /* the factored form, where it is taken (fastresp.h) */
} paths;

static int sweep(paths *p, int which, const double *w, size_t nf, double complex *h, char *err)
{
    if (which == FAST)
        return tf_fastresp_sweep(p->fast, w, nf, h, NULL, err);
    return which == SPARSE ? tf_sparse_sweep(p->sp, w, nf, h, err)
                           : tf_freqresp_sweep(p->hess, w, nf, h, err);
}

/* Seconds per frequency: the fastest of REPEATS sweeps of a grid sized to
 * about BUDGET / REPEATS seconds. */
static double per_freq(paths *p, int which, size_t np)
{
    double complex *h1 = malloc(np * sizeof *h1), *h;
    double t0, t1, best = HUGE_VAL, *w;
    char err[TF_ERRLEN];
    size_t nf;
    int r;

    if (h1 == NULL)
        die("bench", "out of memory");
    t0 = bench_cpu();
    if (sweep(p, which, (double[]){1.0}, 1, h1, err) != TF_OK)
        die("sweep", err);
    t1 = bench_cpu() - t0;
    free(h1);
    nf = (size_t)(BUDGET / REPEATS / (t1 > 1e-7 ? t1 : 1e-7)) + 1;
    if (nf >= TF_FAST_THREAD_MIN) /* one thread on every path */
        nf = TF_FAST_THREAD_MIN - 1;
    w = grid(nf);
    h = malloc(nf * np * sizeof *h);
    if (h == NULL)
        die("bench", "out of memory");
    for (r = 0; r < REPEATS; r++) {
        t0 = bench_cpu();
        if (sweep(p, which, w, nf, h, err) != TF_OK)
            die("sweep", err);
        t1 = (bench_cpu() - t0) / (double)nf;
        if (t1 < best)
            best = t1;
    }
    free(w);
    free(h);
    return best;
}

/* Largest relative difference between the paths on 200 log-spaced
 * frequencies, outputs above DEEP only. */
static double difference(paths *p, size_t np)
{
    size_t nf = 200, i;
    double *w = grid(nf), worst = 0.0;
    double complex *a = malloc(nf * np * sizeof *a), *b = malloc(nf * np * sizeof *b);
    char err[TF_ERRLEN];

    if (a == NULL || b == NULL)
        die("bench", "out of memory");
    if (sweep(p, HESS, w, nf, a, err) != TF_OK || sweep(p, SPARSE, w, nf, b, err) != TF_OK)
        die("sweep", err);
    /* A sparse NaN (below 1e-308) where the Hessenberg value is above
     * DEEP would be a difference of everything. */
    for (i = 0; i < nf * np; i++)
        if (cabs(a[i]) >= DEEP && !(cabs(b[i] - a[i]) <= worst * cabs(a[i])))
            worst = isnan(cabs(b[i])) ? HUGE_VAL : cabs(b[i] - a[i]) / cabs(a[i]);
    free(w);
    free(a);
    free(b);
    return worst;
}

/* What part 1 measured on the chains, for the kernel's part. */
typedef struct {
    double states[16], setup[16], perfreq[16], ratio[16];
    size_t n;
} hess_costs;

static void against_hessenberg(hess_costs *hc)
{
    static const size_t sizes[] = {0, 6, 12, 25, 50, 100, 200, 500, 1000};
    const size_t ns = sizeof sizes / sizeof sizes[0];
    double ratio[sizeof sizes / sizeof sizes[0]], states[sizeof sizes / sizeof sizes[0]];
    size_t i;
    int found = 0;

    hc->n = 0;
    printf("\n1. sparse against Hessenberg, per frequency, all outputs at once\n");
    printf("%-22s %6s %11s %11s %11s %11s %8s %9s %11s\n", "model", "states", "hess setup",
           "sparse set", "hess /freq", "sparse/freq", "ratio", "max diff", "fast/freq");
    for (i = 0; i < ns; i++) {
        tf_model *m;
        tf_ss *ss;
        paths p;
        char err[TF_ERRLEN], name[40];
        double t0, setup_h, setup_s, th, ts, diff, tfast = 0.0;

        if (sizes[i] == 0) {
            if (tf_model_builtin(&m, err) != TF_OK)
                die("model", err);
            snprintf(name, sizeof name, "paper (floating)");
        } else {
            m = make_model(sizes[i], CHAIN, 1000 + sizes[i]);
            snprintf(name, sizeof name, "branched chain %zu", sizes[i]);
        }
        t0 = bench_cpu();
        if (tf_ss_build(m, out_idx, tf_model_out_masses(m, out_idx), &ss, err) != TF_OK ||
            tf_freqresp_alloc(ss, TF_FREQ_HESS, &p.hess, err) != TF_OK)
            die("hessenberg", err);
        setup_h = bench_cpu() - t0;
        t0 = bench_cpu();
        if (tf_sparse_alloc(m, out_idx, tf_model_out_masses(m, out_idx), &p.sp, err) != TF_OK)
            die("sparse", err);
        setup_s = bench_cpu() - t0;
        /* As --bode: an output below 1e-308 (the far end of a long chain
         * at high frequency) is NaN, the others answered. */
        tf_sparse_mark_tiny(p.sp, 1);
        /* The factored form is tried up to 120 states (fastresp.c); above,
         * its setup would find the zeros for nothing. */
        p.fast = NULL;
        if (ss->n <= FAST_MAX_STATES && tf_fastresp_alloc(ss, WMIN, WMAX, &p.fast, err) != TF_OK)
            die("fastresp", err);
        th = per_freq(&p, HESS, m->n_output);
        ts = per_freq(&p, SPARSE, m->n_output);
        if (p.fast != NULL && tf_fastresp_is_fast(p.fast))
            tfast = per_freq(&p, FAST, m->n_output);
        diff = difference(&p, m->n_output);
        states[i] = 2.0 * (double)m->n_mass;
        ratio[i] = th / ts;
        if (sizes[i] > 0) {
            hc->states[hc->n] = states[i];
            hc->setup[hc->n] = setup_h;
            hc->ratio[hc->n] = ratio[i];
            hc->perfreq[hc->n++] = th;
        }
        printf("%-22s %6zu %9.3g s %9.3g s %9.3g s %9.3g s %8.3g %9.2g ", name, 2 * m->n_mass,
               setup_h, setup_s, th, ts, ratio[i], diff);
        if (tfast > 0.0)
            printf("%9.3g s\n", tfast);
        else
            printf("%11s\n", "not taken");
        tf_fastresp_free(p.fast);
        tf_freqresp_free(p.hess);
        tf_sparse_free(p.sp);
        tf_ss_free(ss);
        tf_model_free(m);
    }
    /* Crossover: the first chain where the sparse solve is faster,
     * interpolated in log(states) between it and the chain before. */
    for (i = 2; i < ns && !found; i++)
        if (ratio[i] >= 1.0) {
            double x0 = log(states[i - 1]), x1 = log(states[i]);
            double y0 = log(ratio[i - 1]), y1 = log(ratio[i]);
            double x = y1 == y0 ? x1 : x0 + (0.0 - y0) * (x1 - x0) / (y1 - y0);

            if (ratio[i - 1] >= 1.0)
                printf("crossover: the sparse solve is faster already at %.0f states\n",
                       states[i - 1]);
            else
                printf("crossover: about %.0f states (%.0f masses): the sparse solve is faster "
                       "above\n",
                       exp(x), exp(x) / 2.0);
            found = 1;
        }
    if (!found)
        printf("crossover: none up to %.0f states\n", states[ns - 1]);
}

/* ---- 1b. the Hessenberg path's work per frequency, at any size ---------- */

/* A Hessenberg system of n states made directly, and the arrays of one
 * frequency of the Hessenberg path. */
typedef struct {
    double *buf, *ur, *ui, *vec, *g;
    tf_freqresp_hess k;
} kernel_ws;

/* Bytes of memory available (MemAvailable), or 0 if unknown. */
static double mem_available(void)
{
    FILE *fp = fopen("/proc/meminfo", "r");
    char line[256];
    double kb = 0.0;

    if (fp == NULL)
        return 0.0;
    while (fgets(line, sizeof line, fp) != NULL)
        if (sscanf(line, "MemAvailable: %lf kB", &kb) == 1)
            break;
    fclose(fp);
    return kb * 1024.0;
}

/* Bytes the kernel's workspace touches at n states: the matrix, the upper
 * triangles of U's two parts (the lower ones are never written, so never
 * mapped), and the vectors. */
static double kernel_bytes(size_t n)
{
    return 8.0 * ((double)n * (double)n * 2.0 + 12.0 * (double)n);
}

/*
 * The workspace at n states.  One n x n row-major array buf serves as -H
 * (its upper Hessenberg part: diagonal 1 to 2, subdiagonal up to 0.4,
 * above it +-0.5/n, so jwI - H is diagonally dominant, its solve stable
 * and every value a normal number) and as Q (all of it, column-major):
 * the solve reads only the Hessenberg part and the products with Q read
 * the whole array, as in the library, and their cost does not depend on
 * the values, while a second n x n array would double the memory (3.2 GB
 * at 20000 states).  The right-hand side g and D are 1 + small values.
 */
static int kernel_alloc(size_t n, kernel_ws *ws)
{
    unsigned long long seed = 99 + n;
    size_t i, j;

    memset(ws, 0, sizeof *ws);
    ws->buf = malloc(n * n * sizeof *ws->buf);
    ws->ur = malloc(n * n * sizeof *ws->ur);
    ws->ui = malloc(n * n * sizeof *ws->ui);
    ws->vec = malloc(11 * n * sizeof *ws->vec);
    if (!ws->buf || !ws->ur || !ws->ui || !ws->vec) {
        free(ws->buf);
        free(ws->ur);
        free(ws->ui);
        free(ws->vec);
        return 0;
    }
    for (i = 0; i < n; i++)
        for (j = 0; j < n; j++) {
            double u = unif(&seed);

            ws->buf[i * n + j] = j == i ? 1.0 + u : j + 1 == i ? 0.4 * u : (u - 0.5) / (double)n;
        }
    ws->k.n = n;
    ws->k.norm = 3.0; /* about the 1-norm of buf's Hessenberg part: only the pivot test reads it */
    ws->k.negh = ws->buf;
    ws->k.q = ws->buf;
    ws->k.ur = ws->ur;
    ws->k.ui = ws->ui;
    ws->k.cr = ws->vec;
    ws->k.ci = ws->vec + n;
    ws->k.xr = ws->vec + 2 * n;
    ws->k.xi = ws->vec + 3 * n;
    ws->k.rr = ws->vec + 4 * n;
    ws->k.ri = ws->vec + 5 * n;
    ws->k.sr = ws->vec + 6 * n;
    ws->k.si = ws->vec + 7 * n;
    ws->k.scale = ws->vec + 8 * n;
    ws->g = ws->vec + 9 * n;
    for (i = 0; i < n; i++) {
        ws->g[i] = 1.0 + 0.1 * unif(&seed);
        ws->vec[8 * n + i] = 1.0 + 0.1 * unif(&seed);
    }
    return 1;
}

static void kernel_free(kernel_ws *ws)
{
    free(ws->buf);
    free(ws->ur);
    free(ws->ui);
    free(ws->vec);
}

/*
 * One frequency of the Hessenberg path with one refinement step, the
 * fewest it takes (freqresp.c's solve_hess): solve, back to original
 * coordinates, then the residual's projection, a second solve and state.
 * The residual itself (A's nonzeros, O(nnz)) and the outputs (O(p n)) are
 * stood in for by an O(n) copy: at these sizes they cost under 10^-3 of
 * the rest.
 */
static void kernel_frequency(kernel_ws *ws)
{
    const tf_freqresp_hess *k = &ws->k;
    char err[TF_ERRLEN];
    size_t i, n = k->n;

    for (i = 0; i < n; i++) {
        k->xr[i] = ws->g[i];
        k->xi[i] = 0.0;
        k->sr[i] = k->si[i] = 0.0;
    }
    if (tf_freqresp_hess_solve(k, KERNEL_OMEGA, err) != TF_OK)
        die("kernel", err);
    tf_freqresp_hess_add_state(k);
    for (i = 0; i < n; i++) {
        k->rr[i] = 1e-16 * k->sr[i];
        k->ri[i] = 1e-16 * k->si[i];
    }
    tf_freqresp_hess_project(k);
    if (tf_freqresp_hess_solve(k, KERNEL_OMEGA, err) != TF_OK)
        die("kernel", err);
    tf_freqresp_hess_add_state(k);
}

/* The relative residual of one solve, |(jwI - H) y - g| / (|H| |y| + |g|)
 * in the max norm: that the kernel solved the system it was given. */
static double kernel_residual(kernel_ws *ws)
{
    const tf_freqresp_hess *k = &ws->k;
    size_t n = k->n, i, j;
    double rmax = 0.0, ymax = 0.0, gmax = 0.0, hmax = 0.0;
    char err[TF_ERRLEN];

    for (i = 0; i < n; i++) {
        k->xr[i] = ws->g[i];
        k->xi[i] = 0.0;
    }
    if (tf_freqresp_hess_solve(k, KERNEL_OMEGA, err) != TF_OK)
        die("kernel", err);
    for (i = 0; i < n; i++) {
        const double *row = k->negh + i * n;
        double re = -ws->g[i], im = KERNEL_OMEGA * k->xr[i], hs = KERNEL_OMEGA;

        re -= KERNEL_OMEGA * k->xi[i];
        for (j = i ? i - 1 : 0; j < n; j++) {
            re += row[j] * k->xr[j];
            im += row[j] * k->xi[j];
            hs += fabs(row[j]);
        }
        rmax = fmax(rmax, hypot(re, im));
        ymax = fmax(ymax, hypot(k->xr[i], k->xi[i]));
        gmax = fmax(gmax, fabs(ws->g[i]));
        hmax = fmax(hmax, hs);
    }
    return rmax / (hmax * ymax + gmax);
}

/* Seconds of processor time per frequency of the kernel at n states: the
 * fastest of REPEATS batches of about BUDGET / REPEATS seconds (one
 * frequency a batch at the largest sizes); *resid its check. */
static double kernel_per_freq(size_t n, double *resid)
{
    kernel_ws ws;
    double t0, t1, best = HUGE_VAL;
    size_t reps, r;
    int b;

    if (!kernel_alloc(n, &ws))
        die("kernel", "out of memory");
    *resid = kernel_residual(&ws);
    t0 = bench_cpu();
    kernel_frequency(&ws);
    t1 = bench_cpu() - t0;
    reps = (size_t)(BUDGET / REPEATS / t1) + 1;
    for (b = 0; b < REPEATS; b++) {
        t0 = bench_cpu();
        for (r = 0; r < reps; r++)
            kernel_frequency(&ws);
        t1 = (bench_cpu() - t0) / (double)reps;
        if (t1 < best)
            best = t1;
    }
    kernel_free(&ws);
    return best;
}

/* The sparse solve's cost per frequency and setup on a branched chain of
 * nm masses, as in part 1. */
static double sparse_per_freq(size_t nm, double *setup)
{
    tf_model *m = make_model(nm, CHAIN, 1000 + nm);
    char err[TF_ERRLEN];
    paths p = {NULL, NULL, NULL};
    double t0 = bench_cpu(), t;

    if (tf_sparse_alloc(m, out_idx, tf_model_out_masses(m, out_idx), &p.sp, err) != TF_OK)
        die("sparse", err);
    *setup = bench_cpu() - t0;
    tf_sparse_mark_tiny(p.sp, 1); /* as --bode (see against_hessenberg) */
    t = per_freq(&p, SPARSE, m->n_output);
    tf_sparse_free(p.sp);
    tf_model_free(m);
    return t;
}

static void against_kernel(const hess_costs *hc, size_t n)
{
    double need = kernel_bytes(n), have = mem_available(), resid, tk, ts, setup_s, c3, fit;
    double k2000 = 0.0;
    size_t i, last;

    printf("\n1b. the Hessenberg path's work per frequency alone (freqresp_hess.h: two O(n^2)\n"
           "    Hessenberg solves, two products with Q and one with Q', one refinement step, the\n"
           "    fewest a frequency takes) on a Hessenberg matrix made directly, not reduced\n");
    printf("%6s %11s %11s %9s %10s\n", "states", "whole path", "kernel", "path/kern", "residual");
    for (i = 0; i < hc->n; i++) {
        if (hc->states[i] != 200.0 && hc->states[i] != 2000.0)
            continue;
        tk = kernel_per_freq((size_t)hc->states[i], &resid);
        printf("%6.0f %9.3g s %9.3g s %9.2f %10.2g\n", hc->states[i], hc->perfreq[i], tk,
               hc->perfreq[i] / tk, resid);
        if (hc->states[i] == 2000.0)
            k2000 = hc->perfreq[i] / tk;
    }
    if (n == 0) {
        printf("the large kernel is not run (make bench HESS_KERNEL_STATES=0)\n");
        return;
    }
    if (n % 2 != 0 || n < 200) {
        printf("kernel states %zu: must be even and at least 200; not run\n", n);
        return;
    }
    if (have > 0.0 && need * KERNEL_SLACK > have) {
        printf("%zu states: not run: the kernel needs %.1f GB, %.1f GB is available\n", n,
               need / 1e9, have / 1e9);
        return;
    }
    /* Setup: c n^3 through the largest chain's measured setup, and the
     * exponent fitted over the chains of 200 states and up. */
    last = hc->n - 1;
    c3 = hc->setup[last] / pow(hc->states[last], 3.0);
    for (i = 0; i < hc->n && hc->states[i] < 200.0; i++)
        ;
    fit = bench_slope(hc->states + i, hc->setup + i, hc->n - i);
    tk = kernel_per_freq(n, &resid);
    ts = sparse_per_freq(n / 2, &setup_s);
    printf("%zu states (%zu masses, a branched chain for the sparse solve; %.1f GB for the "
           "kernel):\n",
           n, n / 2, need / 1e9);
    printf("  Hessenberg kernel per frequency (measured)   %9.3g s  (relative residual %.2g)\n", tk,
           resid);
    printf("  sparse per frequency (measured)              %9.3g s  (setup %.3g s)\n", ts, setup_s);
    printf("  ratio kernel / sparse                        %9.3g\n", tk / ts);
    printf("  the Hessenberg path per frequency over the sparse solve's, this run: ");
    for (i = 0; i < hc->n; i++)
        if (hc->states[i] == 24.0 || hc->states[i] == 200.0 || hc->states[i] == 2000.0)
            printf("%.0f states %.3g, ", hc->states[i], hc->ratio[i]);
    printf("%zu states at least %.3g (the kernel)\n", n, tk / ts);
    /* The kernel takes one refinement step; the whole path often takes
     * more, hence the ratio of the two measured at 2000 states above. */
    if (k2000 > 0.0)
        printf("  the whole Hessenberg path took %.2f times the kernel at 2000 states: at %zu "
               "states\n  that would be about %.3g s a frequency, %.3g times the sparse solve "
               "(an estimate, not measured)\n",
               k2000, n, k2000 * tk, k2000 * tk / ts);
    printf("  Hessenberg setup: NOT RUN; extrapolated as c n^3 from the %.0f-state setup "
           "(%.3g s):\n  about %.3g s (%.2g h); measured setups grow as n^%.2f from 200 to %.0f "
           "states\n",
           hc->states[last], hc->setup[last], c3 * pow((double)n, 3.0),
           c3 * pow((double)n, 3.0) / 3600.0, fit, hc->states[last]);
}

/* ---- 2. growth with n ---------------------------------------------------- */

typedef struct {
    double setup, perfreq, steps, model_mb, solve_mb, klu_mb, bound;
    size_t nf, nnz, lu_nnz, factors, evals;
    int ok;
    char err[TF_ERRLEN];
} growth;

static long max_rss_kb(void)
{
    struct rusage ru;

    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

/* In a child: one size, results written to fd. */
static void growth_child(size_t n, int shape, int fd)
{
    growth g;
    tf_model *m;
    tf_sparse *w;
    tf_sparse_info info;
    double t0, t1, *om;
    double complex h[3];
    long rss0 = max_rss_kb(), rss1;
    size_t nf;

    memset(&g, 0, sizeof g);
    m = make_model(n, shape, 7 + n);
    rss1 = max_rss_kb();
    g.model_mb = (double)(rss1 - rss0) / 1024.0;
    t0 = bench_cpu();
    if (tf_sparse_alloc(m, out_idx, tf_model_out_masses(m, out_idx), &w, g.err) != TF_OK)
        goto out;
    g.setup = bench_cpu() - t0;
    tf_sparse_mark_tiny(w, 1); /* as --bode (see against_hessenberg) */
    t0 = bench_cpu();
    if (tf_sparse_eval(w, WMIN, h, g.err) != TF_OK)
        goto out;
    t1 = bench_cpu() - t0;
    nf = (size_t)(BUDGET / t1) + 1;
    if (nf < 5)
        nf = 5;
    if (nf > 2000)
        nf = 2000;
    om = grid(nf);
    {
        double complex *hs = malloc(nf * m->n_output * sizeof *hs);

        if (hs == NULL)
            die("bench", "out of memory");
        t0 = bench_cpu();
        if (tf_sparse_sweep(w, om, nf, hs, g.err) != TF_OK) {
            free(hs);
            free(om);
            goto out;
        }
        g.perfreq = (bench_cpu() - t0) / (double)nf;
        free(hs);
    }
    free(om);
    g.nf = nf;
    tf_sparse_stats(w, &info);
    g.nnz = info.nnz;
    g.lu_nnz = info.lu_nnz;
    g.factors = info.factors;
    g.evals = info.evals;
    g.steps = (double)info.refine_steps / (double)info.evals;
    g.klu_mb = (double)info.klu_mempeak / 1048576.0;
    g.bound = info.max_bound;
    g.solve_mb = (double)(max_rss_kb() - rss1) / 1024.0;
    g.ok = 1;
    tf_sparse_free(w);
out:
    tf_model_free(m);
    if (write(fd, &g, sizeof g) != (ssize_t)sizeof g)
        _exit(1);
    _exit(0);
}

static int run_growth(size_t n, int shape, growth *g)
{
    int fd[2], status;
    pid_t pid;
    ssize_t got;

    if (pipe(fd) != 0)
        die("pipe", "cannot create a pipe");
    fflush(stdout);
    pid = fork();
    if (pid < 0)
        die("fork", "cannot fork");
    if (pid == 0) {
        char a[32], b[32], c[32];

        close(fd[0]);
        snprintf(a, sizeof a, "%zu", n);
        snprintf(b, sizeof b, "%d", shape);
        snprintf(c, sizeof c, "%d", fd[1]);
        execl("/proc/self/exe", "bench_sparse", "--child", a, b, c, (char *)NULL);
        _exit(127);
    }
    close(fd[1]);
    got = read(fd[0], g, sizeof *g);
    close(fd[0]);
    waitpid(pid, &status, 0);
    return got == (ssize_t)sizeof *g && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

static void growth_with_n(size_t nmax)
{
    static const size_t sizes[] = {100,   300,    1000,   3000,    10000,
                                   30000, 100000, 300000, 1000000, 3000000};
    const size_t ns = sizeof sizes / sizeof sizes[0];
    int shape;

    printf("\n2. the sparse solve against n (masses), %.3g to %.3g Hz, outputs 0, n-1, n/2\n",
           WMIN / (2 * M_PI), WMAX / (2 * M_PI));
    printf("%-6s %8s %10s %10s %5s %9s %9s %5s %7s %8s %8s %6s %8s %8s\n", "shape", "masses",
           "setup", "per freq", "freqs", "nnz(A)", "nnz(L+U)", "steps", "factors", "model MB",
           "solve MB", "B/mass", "KLU MB", "bound");
    for (shape = CHAIN; shape <= TREE; shape++) {
        double xs[16], ts[16], ss[16], xm[16], ms[16];
        size_t i, k = 0, km = 0;

        for (i = 0; i < ns && sizes[i] <= nmax; i++) {
            growth g;

            if (!run_growth(sizes[i], shape, &g)) {
                printf("%-6s %8zu  child failed\n", shape_name[shape], sizes[i]);
                continue;
            }
            if (!g.ok) {
                printf("%-6s %8zu  %s\n", shape_name[shape], sizes[i], g.err);
                continue;
            }
            printf("%-6s %8zu %8.3g s %8.3g s %5zu %9zu %9zu %5.2f %7zu %8.1f %8.1f %6.0f %8.1f "
                   "%8.2g\n",
                   shape_name[shape], sizes[i], g.setup, g.perfreq, g.nf, g.nnz, g.lu_nnz, g.steps,
                   g.factors, g.model_mb, g.solve_mb, g.solve_mb * 1048576.0 / (double)sizes[i],
                   g.klu_mb, g.bound);
            if (sizes[i] >= FIT_FROM) {
                xs[k] = (double)sizes[i];
                ts[k] = g.perfreq;
                ss[k] = g.setup;
                k++;
            }
            if (sizes[i] >= MEM_FROM) {
                xm[km] = (double)sizes[i];
                ms[km] = g.solve_mb;
                km++;
            }
        }
        if (k >= 2)
            printf("%s: fitted over %.0f to %.0f masses: per frequency ~ n^%.2f (target <= 1.2), "
                   "setup ~ n^%.2f\n",
                   shape_name[shape], xs[0], xs[k - 1], bench_slope(xs, ts, k),
                   bench_slope(xs, ss, k));
        if (km >= 2)
            printf("%s: peak RSS of the setup and solve ~ n^%.2f over %.0f to %.0f masses\n",
                   shape_name[shape], bench_slope(xm, ms, km), xm[0], xm[km - 1]);
    }
}

/* ---- 3. a 10^5-mass tree against its recursion --------------------------- */

typedef struct {
    size_t n, *order, *up; /* masses in breadth-first order from the force; link to the parent */
    size_t *adj_start, *adj;
    long double complex *zs, *z;
} tree_oracle;

/* Breadth-first order of a tree model from its force mass. */
static void tree_prepare(const tf_model *m, tree_oracle *t)
{
    size_t n = m->n_mass, q, i, head = 0, tail = 0;
    size_t *fill = calloc(n + 1, sizeof *fill);
    unsigned char *seen = calloc(n, 1);

    t->n = n;
    t->order = malloc(n * sizeof *t->order);
    t->up = malloc(n * sizeof *t->up);
    t->adj_start = calloc(n + 1, sizeof *t->adj_start);
    t->adj = malloc(2 * m->n_link * sizeof *t->adj);
    t->zs = malloc(n * sizeof *t->zs);
    t->z = malloc(n * sizeof *t->z);
    if (!fill || !seen || !t->order || !t->up || !t->adj_start || !t->adj || !t->zs || !t->z)
        die("oracle", "out of memory");
    for (q = 0; q < m->n_link; q++)
        if (m->link[q].b != TF_GROUND) {
            t->adj_start[m->link[q].a + 1]++;
            t->adj_start[m->link[q].b + 1]++;
        }
    for (i = 0; i < n; i++)
        t->adj_start[i + 1] += t->adj_start[i];
    for (q = 0; q < m->n_link; q++)
        if (m->link[q].b != TF_GROUND) {
            t->adj[t->adj_start[m->link[q].a] + fill[m->link[q].a]++] = q;
            t->adj[t->adj_start[m->link[q].b] + fill[m->link[q].b]++] = q;
        }
    t->order[tail++] = m->force;
    seen[m->force] = 1;
    t->up[m->force] = (size_t)-1;
    while (head < tail) {
        size_t u = t->order[head++];

        for (i = t->adj_start[u]; i < t->adj_start[u + 1]; i++) {
            const tf_link *l = &m->link[t->adj[i]];
            size_t v = l->a == u ? l->b : l->a;

            if (!seen[v]) {
                seen[v] = 1;
                t->up[v] = t->adj[i];
                t->order[tail++] = v;
            }
        }
    }
    if (tail != n)
        die("oracle", "the tree is not connected");
    free(fill);
    free(seen);
}

/*
 * The exact solve of a tree, rooted at the force mass: the dynamic
 * stiffness of each subtree, leaves first, Z_i = -w^2 m_i + (ground links)
 * + sum over children c of k'_c Z_c / (k'_c + Z_c); then z_root = 1 /
 * Z_root and, root first, z_c = z_parent k'_c / (k'_c + Z_c).
 */
static void tree_solve(const tf_model *m, tree_oracle *t, double omega)
{
    const long double lw = omega;
    size_t i, q;

    for (i = 0; i < t->n; i++)
        t->zs[i] = -lw * lw * m->mass[i].m;
    for (q = 0; q < m->n_link; q++)
        if (m->link[q].b == TF_GROUND)
            t->zs[m->link[q].a] += m->link[q].k + I * lw * m->link[q].c;
    for (i = t->n; i-- > 1;) {
        size_t v = t->order[i];
        const tf_link *l = &m->link[t->up[v]];
        size_t u = l->a == v ? l->b : l->a;
        long double complex kp = l->k + I * lw * l->c;

        t->zs[u] += kp * t->zs[v] / (kp + t->zs[v]);
    }
    t->z[t->order[0]] = 1.0L / t->zs[t->order[0]];
    for (i = 1; i < t->n; i++) {
        size_t v = t->order[i];
        const tf_link *l = &m->link[t->up[v]];
        size_t u = l->a == v ? l->b : l->a;
        long double complex kp = l->k + I * lw * l->c;

        t->z[v] = t->z[u] * kp / (kp + t->zs[v]);
    }
}

static void tree_bode(void)
{
    tf_model *m = make_model(TREE_BODE, TREE, 424242);
    tf_sparse *w;
    tree_oracle t;
    double *om = grid(TREE_NF), t0, w0, total, worst = 0.0, smallest = HUGE_VAL;
    double complex *h = malloc(TREE_NF * 3 * sizeof *h);
    char err[TF_ERRLEN];
    size_t i, k;

    printf("\n3. a %d-mass random tree: %d-point sweep of 3 outputs, setup included\n", TREE_BODE,
           TREE_NF);
    if (h == NULL)
        die("bench", "out of memory");
    t0 = bench_cpu();
    w0 = bench_wall();
    if (tf_sparse_alloc(m, out_idx, tf_model_out_masses(m, out_idx), &w, err) != TF_OK ||
        tf_sparse_sweep(w, om, TREE_NF, h, err) != TF_OK)
        die("sparse", err);
    total = bench_cpu() - t0;
    w0 = bench_wall() - w0;
    tree_prepare(m, &t);
    for (i = 0; i < TREE_NF; i += TREE_NF / TREE_CHECK) {
        tree_solve(m, &t, om[i]);
        for (k = 0; k < m->n_output; k++) {
            double complex want = (double complex)t.z[m->output[k].a];
            double e = cabs(h[i * 3 + k] - want) / cabs(want);

            if (cabs(want) < smallest)
                smallest = cabs(want);
            if (e > worst)
                worst = e;
        }
    }
    printf("time %.3g s (wall %.3g s); largest relative difference from the long-double tree "
           "recursion at %d frequencies: %.2g (target 1e-9); smallest output %.3g m/N\n",
           total, w0, TREE_CHECK, worst, smallest);
    free(t.order);
    free(t.up);
    free(t.adj_start);
    free(t.adj);
    free(t.zs);
    free(t.z);
    free(h);
    free(om);
    tf_sparse_free(w);
    tf_model_free(m);
}

int main(int argc, char **argv)
{
    size_t nmax, kstates;
    hess_costs hc;

    if (argc == 5 && strcmp(argv[1], "--child") == 0) {
        growth_child((size_t)strtoull(argv[2], NULL, 10), atoi(argv[3]), atoi(argv[4]));
        return 1;
    }
    nmax = argc > 1 ? (size_t)strtoull(argv[1], NULL, 10) : 1000000;

    printf("bench_sparse: sparse second-order solve (unpivoted L D L' in KLU's order, KLU where it "
           "pivots); BLAS on one thread\n");
    bench_load("start");
    kstates = argc > 2 ? (size_t)strtoull(argv[2], NULL, 10) : KERNEL_STATES;
    against_hessenberg(&hc);
    against_kernel(&hc, kstates);
    growth_with_n(nmax);
    tree_bode();
    bench_load("end");
    return 0;
}
