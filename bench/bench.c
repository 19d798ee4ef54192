/* bench.c: speed and accuracy of the three frequency-response paths (make bench). */
#define _POSIX_C_SOURCE 200809L
#include "tfgen/fastresp.h"
#include "tfgen/freqresp.h"
#include "tfgen/model.h"
#include "tfgen/ss.h"
#include "tfgen/status.h"

#include "benchlib.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/*
 * For each model (the paper's, and chains of 12 to 1000 masses) and each
 * method (Hessenberg solve, zgesv oracle, the default factored path of
 * fastresp.c) it prints the setup cost, the cost per frequency (all outputs
 * at once), frequencies per second and the largest relative error against
 * zgesv; then sweeps of 10^3, 10^5 and 10^6 frequencies of the paper model,
 * the exponents of cost growth with n fitted over the chains, and the
 * speed targets (doc/performance.md) as ratios measured in this run.  Given the tfgen
 * binary as its argument, it also times the tool itself: a 10^6-point tsv
 * sweep into a file, and --figures.  BLAS runs on one
 * thread (OPENBLAS_NUM_THREADS=1 and openblas_set_num_threads).
 */

void openblas_set_num_threads(int num_threads); /* OpenBLAS, see main.c */

/* A timing is repeated until a batch lasts BATCH_SECONDS, and the fastest
 * of BATCHES batches is kept: the machine is shared, and short batches, of
 * which the fastest ran without being preempted, measure the cost of the
 * code rather than of the neighbours. */
#define BATCH_SECONDS 0.001
#define BATCHES       200
#define LONG_TRIES    1.0

/* Frequencies (rad/s) of the paper model's accuracy check and chains' range. */
#define PAPER_WMIN (2 * M_PI * 0.01)
#define PAPER_WMAX (2 * M_PI * 1000.0)
#define CHAIN_WMIN (2 * M_PI * 0.05)
#define CHAIN_WMAX (2 * M_PI * 20.0)

enum { M_HESS, M_LU, M_FAST, NMETHOD };
static const char *const method_name[NMETHOD] = {"hessenberg", "zgesv", "fast"};

/* What a timed job works on. */
typedef struct {
    const tf_ss *ss;
    int method;
    double wmin, wmax;
    const double *w; /* frequencies of a sweep */
    size_t nf;
    double complex *h;
    tf_freqresp *fr; /* for M_HESS, M_LU sweeps */
    tf_fastresp *fast;
} job;

static void die(const char *what, const char *err)
{
    fprintf(stderr, "bench: %s: %s\n", what, err);
    exit(1);
}

/* One setup of the job's method, freed again. */
static void run_setup(job *j)
{
    char err[TF_ERRLEN];

    if (j->method == M_FAST) {
        tf_fastresp *f;

        if (tf_fastresp_alloc(j->ss, j->wmin, j->wmax, &f, err) != TF_OK)
            die("fastresp", err);
        tf_fastresp_free(f);
    } else {
        tf_freqresp *fr;

        if (tf_freqresp_alloc(j->ss, j->method == M_HESS ? TF_FREQ_HESS : TF_FREQ_LU, &fr, err) !=
            TF_OK)
            die("freqresp", err);
        tf_freqresp_free(fr);
    }
}

/* One sweep of the job's frequencies. */
static void run_sweep(job *j)
{
    char err[TF_ERRLEN];
    int rc = j->method == M_FAST ? tf_fastresp_sweep(j->fast, j->w, j->nf, j->h, NULL, err)
                                 : tf_freqresp_sweep(j->fr, j->w, j->nf, j->h, err);

    if (rc != TF_OK)
        die("sweep", err);
}

/* Seconds per call of fn, the fastest batch mean (see BATCH_SECONDS). */
static double timeit(void (*fn)(job *), job *j)
{
    double t0 = bench_wall(), t1, best = HUGE_VAL;
    long reps, r;
    int b;

    fn(j);
    t1 = bench_wall() - t0;
    if (t1 >= BATCH_SECONDS) {
        /* A long call: up to two more tries while they cost under LONG_TRIES s. */
        for (b = 0; b < 2 && t1 < LONG_TRIES; b++) {
            double t2;

            t0 = bench_wall();
            fn(j);
            t2 = bench_wall() - t0;
            if (t2 < t1)
                t1 = t2;
        }
        return t1;
    }
    reps = (long)(BATCH_SECONDS / (t1 > 1e-9 ? t1 : 1e-9)) + 1;
    for (b = 0; b < BATCHES; b++) {
        t0 = bench_wall();
        for (r = 0; r < reps; r++)
            fn(j);
        t1 = (bench_wall() - t0) / (double)reps;
        if (t1 < best)
            best = t1;
    }
    return best;
}

/* The chain: ground - m0 - m1 - ... - m(N-1), force at the free end, outputs
 * the free end and its two neighbours; masses, stiffnesses and dampings
 * vary along the chain (fractional parts of multiples of irrationals). */
static char *chain_text(size_t nm)
{
    size_t cap = 128 * (nm + 4), pos = 0, i;
    char *t = malloc(cap);

    if (t == NULL)
        die("chain", "out of memory");
    for (i = 0; i < nm; i++) {
        double u = fmod(0.6180339887 * (double)(i + 1), 1.0);

        pos += (size_t)snprintf(t + pos, cap - pos, "mass m%zu %.6g\n", i, 0.5 + 1.5 * u);
    }
    for (i = 0; i < nm; i++) {
        double u = fmod(0.7548776662 * (double)(i + 1), 1.0);
        double v = fmod(0.5698402910 * (double)(i + 1), 1.0);

        if (i == 0)
            pos += (size_t)snprintf(t + pos, cap - pos, "link g m0 ground %.6g %.6g\n",
                                    1000.0 * (1.0 + 9.0 * u), 1.0 + 9.0 * v);
        else
            pos += (size_t)snprintf(t + pos, cap - pos, "link l%zu m%zu m%zu %.6g %.6g\n", i, i - 1,
                                    i, 1000.0 * (1.0 + 9.0 * u), 1.0 + 9.0 * v);
    }
    snprintf(t + pos, cap - pos, "force m%zu\noutput m%zu m%zu m%zu\n", nm - 1, nm - 1, nm - 2,
             nm - 3);
    return t;
}

static tf_ss *build(tf_model *m)
{
    tf_ss *ss;
    char err[TF_ERRLEN];

    size_t idx[16];

    if (m->n_output > 16 || tf_ss_build(m, idx, tf_model_out_masses(m, idx), &ss, err) != TF_OK)
        die("ss", err);
    return ss;
}

/* log-spaced grid of nf rad/s frequencies over [wmin, wmax] */
static double *grid(double wmin, double wmax, size_t nf)
{
    double *w = malloc(nf * sizeof *w);
    char err[TF_ERRLEN];

    if (w == NULL || tf_freqresp_grid(wmin, wmax, nf, w, err) != TF_OK)
        die("grid", "cannot make a grid");
    return w;
}

/* Per-model results. */
typedef struct {
    double setup[NMETHOD], perfreq[NMETHOD], err[NMETHOD];
    int have[NMETHOD];
} result;

/*
 * Measures every method on ss over [wmin, wmax]: setup, cost per frequency
 * on a grid of about BATCH_SECONDS of work, and the largest relative error
 * against zgesv on nerr log-spaced frequencies.
 */
static void measure(const char *name, const tf_ss *ss, double wmin, double wmax, size_t nerr,
                    result *res)
{
    size_t p = ss->p, i, k, nf;
    double *we = grid(wmin, wmax, nerr);
    double complex *ref = malloc(nerr * p * sizeof *ref);
    char err[TF_ERRLEN];
    int m;
    job j;

    memset(&j, 0, sizeof j);
    j.ss = ss;
    j.wmin = wmin;
    j.wmax = wmax;
    memset(res, 0, sizeof *res);
    for (m = 0; m < NMETHOD; m++) {
        double t1;

        j.method = m;
        if (m == M_FAST && ss->n > 120) {
            printf("%-10s %5zu %-10s  (the Hessenberg path above 120 states: fastresp.h)\n", name,
                   ss->n, method_name[m]);
            continue;
        }
        res->setup[m] = timeit(run_setup, &j);
        if (m == M_FAST) {
            if (tf_fastresp_alloc(ss, wmin, wmax, &j.fast, err) != TF_OK)
                die("fastresp", err);
        } else if (tf_freqresp_alloc(ss, m == M_HESS ? TF_FREQ_HESS : TF_FREQ_LU, &j.fr, err) !=
                   TF_OK) {
            die("freqresp", err);
        }
        /* The size of the timed grid: about BATCH_SECONDS of work (the
         * batch then holds one sweep). */
        j.w = we;
        j.nf = 1;
        j.h = malloc(p * sizeof *j.h);
        t1 = timeit(run_sweep, &j);
        free(j.h);
        nf = (size_t)(BATCH_SECONDS / t1) + 1;
        if (nf >= TF_FAST_THREAD_MIN) /* one thread: the cost, not the wall time */
            nf = TF_FAST_THREAD_MIN - 1;
        j.w = grid(wmin, wmax, nf);
        j.nf = nf;
        j.h = malloc(nf * p * sizeof *j.h);
        res->perfreq[m] = timeit(run_sweep, &j) / (double)nf;
        free((double *)j.w);
        free(j.h);
        res->have[m] = 1;
        if (m == M_FAST)
            printf("%-10s %5zu %-10s  %s\n", name, ss->n, method_name[m], tf_fastresp_note(j.fast));
        tf_fastresp_free(j.fast);
        tf_freqresp_free(j.fr);
        j.fast = NULL;
        j.fr = NULL;
    }
    /* The errors: both the Hessenberg and the fast path against zgesv,
     * recomputed on the error grid (cheap next to the timings). */
    {
        tf_freqresp *lu, *hs;
        tf_fastresp *fs = NULL;
        double complex *a = malloc(nerr * p * sizeof *a), *b = malloc(nerr * p * sizeof *b);

        if (tf_freqresp_alloc(ss, TF_FREQ_LU, &lu, err) != TF_OK ||
            tf_freqresp_alloc(ss, TF_FREQ_HESS, &hs, err) != TF_OK ||
            tf_freqresp_sweep(lu, we, nerr, ref, err) != TF_OK ||
            tf_freqresp_sweep(hs, we, nerr, a, err) != TF_OK)
            die("error grid", err);
        if (res->have[M_FAST] && (tf_fastresp_alloc(ss, wmin, wmax, &fs, err) != TF_OK ||
                                  tf_fastresp_sweep(fs, we, nerr, b, NULL, err) != TF_OK))
            die("error grid", err);
        res->err[M_HESS] = res->err[M_FAST] = res->err[M_LU] = 0.0;
        for (i = 0; i < nerr; i++)
            for (k = 0; k < p; k++) {
                double r = cabs(ref[i * p + k]);
                double e1 = cabs(a[i * p + k] - ref[i * p + k]) / r;

                if (e1 > res->err[M_HESS])
                    res->err[M_HESS] = e1;
                if (fs) {
                    double e2 = cabs(b[i * p + k] - ref[i * p + k]) / r;

                    if (e2 > res->err[M_FAST])
                        res->err[M_FAST] = e2;
                }
            }
        tf_freqresp_free(lu);
        tf_freqresp_free(hs);
        tf_fastresp_free(fs);
        free(a);
        free(b);
    }
    for (m = 0; m < NMETHOD; m++) {
        if (!res->have[m])
            continue;
        printf("%-10s %5zu %-10s  setup %10.3e s  per freq %10.3e s  %12.4g freq/s  max rel err "
               "vs zgesv %.2e (%zu freq)\n",
               name, ss->n, method_name[m], res->setup[m], res->perfreq[m], 1.0 / res->perfreq[m],
               res->err[m], nerr);
    }
    fflush(stdout);
    free(we);
    free(ref);
}

/* A sweep of nf frequencies of the paper model: seconds for the whole. */
static double paper_sweep(const tf_ss *ss, int method, size_t nf, int with_phase)
{
    double *w = grid(2 * M_PI * 0.1, 2 * M_PI * 100.0, nf), t0, t;
    double complex *h = malloc(nf * ss->p * sizeof *h);
    double *ph = with_phase ? malloc(nf * ss->p * sizeof *ph) : NULL;
    char err[TF_ERRLEN];
    tf_freqresp *fr = NULL;
    tf_fastresp *fs = NULL;
    int rc;

    if (h == NULL || (with_phase && ph == NULL))
        die("sweep", "out of memory");
    t0 = bench_wall();
    if (method == M_FAST) {
        rc = tf_fastresp_alloc(ss, w[0], w[nf - 1], &fs, err);
        if (rc == TF_OK)
            rc = tf_fastresp_sweep(fs, w, nf, h, ph, err);
    } else {
        rc = tf_freqresp_alloc(ss, method == M_HESS ? TF_FREQ_HESS : TF_FREQ_LU, &fr, err);
        if (rc == TF_OK)
            rc = tf_freqresp_sweep(fr, w, nf, h, err);
    }
    t = bench_wall() - t0;
    if (rc != TF_OK)
        die("sweep", err);
    tf_fastresp_free(fs);
    tf_freqresp_free(fr);
    free(w);
    free(h);
    free(ph);
    return t;
}

/* Whole tfgen processes are timed as the fastest of TOOL_RUNS runs. */
#define TOOL_RUNS 5

int main(int argc, char **argv)
{
    static const size_t chain[] = {12, 50, 200, 1000};
    enum { NCHAIN = sizeof chain / sizeof chain[0] };
    static const size_t sweeps[] = {1000, 100000, 1000000};
    result paper, rc[NCHAIN];
    double xs[NCHAIN], ys[NCHAIN], yp[NCHAIN], yl[NCHAIN], ylp[NCHAIN];
    char err[TF_ERRLEN], name[32];
    tf_model *m;
    tf_ss *ss;
    size_t i, s;
    int ok = 1;
    double ratio;

    openblas_set_num_threads(1);
    printf("# tfgen benchmark: BLAS on one thread; times are the fastest of %d batches of at "
           "least %.3f s\n",
           BATCHES, BATCH_SECONDS);
    printf("# per freq = one frequency, all outputs (3); error = max |h - h_zgesv| / |h_zgesv|\n");
    if (tf_model_builtin(&m, err) != TF_OK)
        die("model", err);
    ss = build(m);
    measure("paper", ss, PAPER_WMIN, PAPER_WMAX, 2000, &paper);
    for (i = 0; i < NCHAIN; i++) {
        char *text = chain_text(chain[i]);
        tf_model *cm;
        tf_ss *css;

        if (tf_model_parse(text, strlen(text), "chain", &cm, err) != TF_OK)
            die("chain", err);
        css = build(cm);
        snprintf(name, sizeof name, "chain%zu", chain[i]);
        measure(name, css, CHAIN_WMIN, CHAIN_WMAX,
                chain[i] >= 1000  ? 2
                : chain[i] >= 200 ? 10
                                  : 200,
                &rc[i]);
        xs[i] = (double)css->n;
        ys[i] = rc[i].setup[M_HESS];
        yp[i] = rc[i].perfreq[M_HESS];
        yl[i] = rc[i].setup[M_LU];
        ylp[i] = rc[i].perfreq[M_LU];
        tf_ss_free(css);
        tf_model_free(cm);
        free(text);
    }
    printf("\n# sweeps of the paper model, 0.1 to 100 Hz, 3 outputs, setup included\n");
    for (s = 0; s < sizeof sweeps / sizeof sweeps[0]; s++) {
        double tf = paper_sweep(ss, M_FAST, sweeps[s], 0);
        double tfp = paper_sweep(ss, M_FAST, sweeps[s], 1);
        double th = paper_sweep(ss, M_HESS, sweeps[s], 0);

        printf("sweep %8zu  fast %.3e s (with phase %.3e s)  hessenberg %.3e s", sweeps[s], tf, tfp,
               th);
        if (sweeps[s] <= 100000)
            printf("  zgesv %.3e s", paper_sweep(ss, M_LU, sweeps[s], 0));
        printf("\n");
    }
    printf("\n# growth with n over the chains (n = %g to %g states): fitted exponents\n", xs[0],
           xs[NCHAIN - 1]);
    printf("hessenberg  setup n^%.2f  per freq n^%.2f\n", bench_slope(xs, ys, NCHAIN),
           bench_slope(xs, yp, NCHAIN));
    printf("zgesv       setup n^%.2f  per freq n^%.2f\n", bench_slope(xs, yl, NCHAIN),
           bench_slope(xs, ylp, NCHAIN));
    printf("hessenberg  per freq, last two sizes: n^%.2f\n", bench_slope(xs + 2, yp + 2, 2));

    printf("\n# targets (doc/performance.md), measured in this run\n");
    ratio = paper.perfreq[M_LU] / paper.perfreq[M_FAST];
    printf("%s paper: zgesv per freq / fast per freq = %.1f (target >= 20)\n",
           ratio >= 20 ? "PASS" : "FAIL", ratio);
    ok &= ratio >= 20;
    printf("%s paper: fast max rel err vs zgesv = %.2e (target <= 1e-9)\n",
           paper.err[M_FAST] <= 1e-9 ? "PASS" : "FAIL", paper.err[M_FAST]);
    ok &= paper.err[M_FAST] <= 1e-9;
    printf("     paper: zgesv per freq / hessenberg per freq = %.1f\n",
           paper.perfreq[M_LU] / paper.perfreq[M_HESS]);
    {
        double sp = bench_slope(xs, yp, NCHAIN), ss3 = bench_slope(xs, ys, NCHAIN);

        /* 0.1 of slack: the fit is over four sizes of a timing on a shared machine. */
        printf("%s hessenberg per freq grows as n^%.2f (target <= 2)\n",
               sp <= 2.1 ? "PASS" : "FAIL", sp);
        printf("%s hessenberg setup grows as n^%.2f (target <= 3)\n", ss3 <= 3.1 ? "PASS" : "FAIL",
               ss3);
        ok &= sp <= 2.1 && ss3 <= 3.1;
    }
    if (argc > 1) {
        /* The whole tool as a user runs it: process start, the model, the
         * sweep, formatting and the file (a new one each time, in a
         * private directory: replacing a 138 MB file costs the kernel as
         * much again). */
        char dir[] = "/tmp/tfgen-bench-XXXXXX", out[64], figs[64], cmd[512];
        char *tsv_argv[] = {argv[1], "--points", "1000000", "--format", "tsv", "-o", out, NULL};
        char *fig_argv[] = {argv[1], "--figures", figs, NULL};
        double ttsv, tfig;

        if (mkdtemp(dir) == NULL)
            die("bench", "cannot make a temporary directory");
        snprintf(out, sizeof out, "%s/bode.tsv", dir);
        snprintf(figs, sizeof figs, "%s/figures", dir);
        ttsv = bench_best(tsv_argv, out, TOOL_RUNS, 0);
        tfig = bench_best(fig_argv, NULL, TOOL_RUNS, 0);
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
        if (system(cmd) != 0)
            fprintf(stderr, "bench: could not remove %s\n", dir);
        printf("\n# the tool itself (%s), fastest of %d runs, elapsed\n", argv[1], TOOL_RUNS);
        printf("tfgen --points 1000000 --format tsv -o FILE  %.3f s\n", ttsv);
        printf("tfgen --figures DIR                          %.3f s\n", tfig);
        printf("%s 10^6-point tsv sweep: %.3f s (target: well under a second, <= 0.5)\n",
               ttsv >= 0.0 && ttsv <= 0.5 ? "PASS" : "FAIL", ttsv);
        printf("%s --figures: %.3f s (target: a small fraction of a second, <= 0.2)\n",
               tfig >= 0.0 && tfig <= 0.2 ? "PASS" : "FAIL", tfig);
        ok &= ttsv >= 0.0 && ttsv <= 0.5 && tfig >= 0.0 && tfig <= 0.2;
    }
    tf_ss_free(ss);
    tf_model_free(m);
    printf("%s\n", ok ? "all targets met" : "SOME TARGETS MISSED");
    return 0;
}
