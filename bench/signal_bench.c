/* signal_bench.c: one hour at 1 kHz through the seated body on a cushion, Wk on three outputs. */

/*
 * The paper's 12-mass body on its seat and a cushion to a moving floor
 * (data/seat-cushion.model, motion ground: the floor's acceleration is the
 * input), the accelerations of seat, head and lumbar with their Wk forms
 * (24 + 3 x 8 = 48 states: the body's relative to the floor, drive.h, and
 * the filters'; 6 outputs), driven by N samples of a
 * deterministic broadband input at t = k / 1000 s (computed, so that the
 * steps differ in their last bits as read ones do; made before the clock
 * starts, so reading a file is not part of the time).  It times the
 * first-order hold plus the streaming ISO 2631-1 metrics (metrics only:
 * the outputs of a block are consumed and overwritten), and a direct
 * evaluation (one dense exponential of the augmented matrix per step) on
 * a prefix, extrapolated, for the ratio; and how far the modal path is
 * from the dense one on that prefix.  Times are process CPU time.
 *
 * Given the tfgen binary, it then writes the same input as signal files of
 * N/10 and N samples and runs `tfgen --signal FILE --evaluate --weighting
 * Wk` on the same model and outputs, reporting each run's CPU time
 * (reading and parsing the file included) and largest resident set: with
 * --evaluate alone the file is streamed, so the memory is the same at
 * both lengths.  make bench runs it from the source tree:
 *
 *   OPENBLAS_NUM_THREADS=1 build/signal_bench [N [TFGEN]]
 */
#include "tfgen/drive.h"
#include "tfgen/expm.h"
#include "tfgen/foh.h"
#include "tfgen/iso2631.h"
#include "tfgen/lti.h"
#include "tfgen/model.h"
#include "tfgen/ss.h"
#include "tfgen/status.h"
#include "tfgen/weighting.h"

#include "benchlib.h"

#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#define BLOCK 4096

static int die(const char *what, const char *err)
{
    fprintf(stderr, "signal_bench: %s: %s\n", what, err);
    return 1;
}

/* A broadband input: a few incommensurate sines and a chirp-like term. */
static double input(double t)
{
    /* m/s^2: a floor acceleration of about 0.6 m/s^2 r.m.s. */
    return 0.02 * (40.0 * sin(2.0 * M_PI * 4.1 * t) + 25.0 * sin(2.0 * M_PI * 11.3 * t + 0.3) +
                   10.0 * sin(2.0 * M_PI * (1.0 + 30.0 * fmod(t, 17.0) / 17.0) * t) +
                   5.0 * sin(2.0 * M_PI * 47.0 * t));
}

/* Writes the model (the paper's body on the cushion) and n samples of the
 * input to files in dir; 0 on success. */
static int write_files(const char *dir, const char *model, size_t n, char *mpath, char *spath,
                       size_t len)
{
    FILE *fp;
    size_t i;

    snprintf(mpath, len, "%s/cushion.model", dir);
    snprintf(spath, len, "%s/signal-%zu.tsv", dir, n);
    if ((fp = fopen(mpath, "w")) == NULL || fputs(model, fp) < 0 || fclose(fp) != 0)
        return -1;
    if ((fp = fopen(spath, "w")) == NULL)
        return -1;
    fprintf(fp, "t_s\tacc_m_s2\n");
    for (i = 0; i < n; i++)
        fprintf(fp, "%.3f\t%.9g\n", (double)i / 1000.0, input((double)i / 1000.0));
    return fclose(fp);
}

/* Runs tfgen on the signal file with --evaluate (output to /dev/null) and
 * returns 0 with its CPU time (s) and largest resident set (kB). */
static int run_evaluate(const char *tfgen, const char *mpath, const char *spath, double *cpu,
                        long *rss_kb)
{
    char *argv[] = {(char *)tfgen,      "--model",  (char *)mpath, "--output",
                    "seat,head,lumbar", "--signal", (char *)spath, "--evaluate",
                    "--weighting",      "Wk",       NULL};
    struct rusage ru;
    int status;
    pid_t pid = fork();

    if (pid < 0)
        return -1;
    if (pid == 0) {
        int fd = open("/dev/null", O_WRONLY);

        if (fd >= 0)
            dup2(fd, STDOUT_FILENO);
        execv(argv[0], argv);
        _exit(127);
    }
    if (wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    *cpu = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
    *rss_kb = ru.ru_maxrss;
    return 0;
}

/* The command line's runs at n/10 and n samples: CPU time and memory. */
static int cli_runs(const char *tfgen, const char *model, size_t n)
{
    char dir[] = "/tmp/signal_bench.XXXXXX", mpath[300], spath[2][300];
    size_t len[2] = {n / 10, n}, i;
    double cpu[2];
    long rss[2];
    int rc = 0;

    if (mkdtemp(dir) == NULL)
        return die("tmp", "mkdtemp failed");
    for (i = 0; i < 2 && rc == 0; i++)
        if ((rc = write_files(dir, model, len[i], mpath, spath[i], sizeof mpath)) != 0 ||
            (rc = run_evaluate(tfgen, mpath, spath[i], &cpu[i], &rss[i])) != 0)
            fprintf(stderr, "signal_bench: %s on %s failed\n", tfgen, spath[i]);
    for (i = 0; i < 2 && rc == 0; i++)
        printf("tfgen --signal (%zu samples) --evaluate --weighting Wk: %.3f s CPU (file read "
               "and parsed included), max RSS %.1f MB\n",
               len[i], cpu[i], (double)rss[i] / 1024.0);
    if (rc == 0)
        printf("memory at %zu samples over memory at %zu: %.3f (flat: the file is streamed)\n",
               len[1], len[0], (double)rss[1] / (double)rss[0]);
    for (i = 0; i < 2; i++)
        remove(spath[i]);
    remove(mpath);
    rmdir(dir);
    return rc;
}

int main(int argc, char **argv)
{
    char err[TF_ERRLEN] = "", *text;
    FILE *fp = fopen("data/seat-cushion.model", "rb");
    long len;
    tf_model *m = NULL;
    size_t outs[3], n = argc > 1 ? (size_t)strtod(argv[1], NULL) : 3600000, done, i, k, p;
    tf_drive *d = NULL;
    tf_out out[3];
    tf_lti *acc = NULL, *sys = NULL;
    tf_foh *w = NULL;
    tf_iso2631 *ev = NULL;
    tf_iso2631_row row;
    double *tt, *uu, *y, t0, t1, tfoh, w0;
    const char *names[3] = {"seat", "head", "lumbar"};

    if (fp == NULL)
        return die("data/seat-cushion.model", "cannot open (run from the source tree)");
    fseek(fp, 0, SEEK_END);
    len = ftell(fp);
    rewind(fp);
    text = calloc((size_t)len + 1, 1);
    if (fread(text, 1, (size_t)len, fp) != (size_t)len)
        return die("data/seat-cushion.model", "short read");
    fclose(fp);
    if (tf_model_parse(text, strlen(text), "seat-cushion.model", &m, err) != TF_OK)
        return die("model", err);
    for (i = 0; i < 3; i++) {
        if (tf_model_find_mass(m, names[i], &outs[i]) != TF_OK)
            return die("model", names[i]);
        out[i].kind = TF_OUT_MASS;
        out[i].a = outs[i];
        out[i].b = 0;
    }
    /* The floor's acceleration drives the cushion (motion ground). */
    if (tf_drive_build(m, out, 3, &d, err) != TF_OK || tf_drive_lti(d, TF_ACC, &acc, err) ||
        tf_weighting_series(acc, TF_WEIGHT_K, NULL, &sys, err) != TF_OK)
        return die("system", err);
    p = sys->p;
    printf("system: %zu states, %zu outputs; %zu samples at 1 kHz (%.2f h)\n", sys->n, p, n,
           (double)n / 3.6e6);
    y = malloc(BLOCK * p * sizeof *y);
    if (tf_foh_alloc(sys, &w, err) != TF_OK || tf_iso2631_alloc(p, &ev, err) != TF_OK)
        return die("alloc", err);
    /* The input is made before the clock starts: what is timed is the
     * simulation and the metrics, not sin(). */
    tt = malloc(n * sizeof *tt);
    uu = malloc(n * sizeof *uu);
    if (tt == NULL || uu == NULL)
        return die("alloc", "input arrays");
    for (i = 0; i < n; i++) {
        tt[i] = (double)i / 1000.0;
        uu[i] = input(tt[i]);
    }
    t0 = bench_cpu();
    w0 = bench_wall();
    for (done = 0; done < n; done += k) {
        k = n - done < BLOCK ? n - done : BLOCK;
        if (tf_foh_run(w, tt + done, uu + done, k, y, err) != TF_OK ||
            tf_iso2631_add(ev, tt + done, y, k, err) != TF_OK)
            return die("run", err);
    }
    t1 = bench_cpu();
    tfoh = t1 - t0;
    printf("first-order hold + metrics: %.3f s CPU (%.1f ns a sample; %.3f s wall), %zu "
           "exponential(s), %s path\n",
           tfoh, 1e9 * tfoh / (double)n, bench_wall() - w0, tf_foh_exponentials(w),
           tf_foh_method_name(w));
    for (i = 0; i < 3; i++) {
        if (tf_iso2631_eval(ev, i, 3 + i, 8.0, 1.0, &row, err) != TF_OK)
            return die("eval", err);
        printf("  %-7s rms %.6g  rms_w %.6g  mtvv %.6g  vdv %.6g m/s^1.75\n", names[i], row.rms,
               row.rms_w, row.mtvv, row.vdv);
    }
    /* The direct evaluation: a dense exponential of the augmented matrix
     * for every step, on a prefix. */
    {
        size_t nd = n < 20000 ? n : 20000, na = sys->n + 2, j, q;
        tf_expm *ex = NULL;
        double *mat = calloc(na * na, sizeof *mat), *e = malloc(na * na * sizeof *e),
               *x = calloc(sys->n, sizeof *x), *xn = malloc(sys->n * sizeof *xn), tdir;

        double *yref = malloc(nd * p * sizeof *yref), *yfast = malloc(nd * p * sizeof *yfast),
               maxdiff = 0.0;
        tf_foh *w2 = NULL;

        if (tf_expm_alloc(na, &ex, err) != TF_OK)
            return die("expm", err);
        /* The fast path again on the prefix, kept for the comparison. */
        if (tf_foh_alloc(sys, &w2, err) != TF_OK || tf_foh_run(w2, tt, uu, nd, yfast, err) != TF_OK)
            return die("prefix", err);
        tf_foh_free(w2);
        /* And the library's dense path (balanced exponential, propagation
         * by Phi) as the reference for the accuracy. */
        if (tf_foh_alloc_dense(sys, &w2, err) != TF_OK ||
            tf_foh_run(w2, tt, uu, nd, yref, err) != TF_OK)
            return die("prefix", err);
        tf_foh_free(w2);
        t0 = bench_cpu();
        for (k = 1; k < nd; k++) {
            double tk0 = (double)(k - 1) / 1000.0, tk1 = (double)k / 1000.0, h = tk1 - tk0;
            double u0 = input(tk0), u1 = input(tk1);

            for (j = 0; j < sys->n; j++) {
                for (q = 0; q < sys->n; q++)
                    mat[q + j * na] = sys->a[q + j * sys->n];
                mat[j + sys->n * na] = sys->b[j];
            }
            mat[sys->n + (sys->n + 1) * na] = 1.0 / h;
            if (tf_expm_eval(ex, mat, h, e, NULL, err) != TF_OK)
                return die("expm", err);
            for (q = 0; q < sys->n; q++) {
                double s = e[q + sys->n * na] * u0 + e[q + (sys->n + 1) * na] * (u1 - u0);

                for (j = 0; j < sys->n; j++)
                    s += e[q + j * na] * x[j];
                xn[q] = s;
            }
            memcpy(x, xn, sys->n * sizeof *x);
        }
        tdir = (bench_cpu() - t0) * (double)n / (double)nd;
        for (q = 0; q < p; q++) {
            double peak = 0.0, diff = 0.0;

            for (k = 0; k < nd; k++) {
                peak = fmax(peak, fabs(yref[k * p + q]));
                diff = fmax(diff, fabs(yfast[k * p + q] - yref[k * p + q]));
            }
            maxdiff = fmax(maxdiff, diff / peak);
        }
        printf("modal path against the dense one over %zu steps: %.2g of the peaks at most\n", nd,
               maxdiff);
        free(yref);
        free(yfast);
        printf(
            "direct (dense exponential a step): %.1f s extrapolated from %zu steps; ratio %.0f\n",
            tdir, nd, tdir / tfoh);
        tf_expm_free(ex);
        free(mat);
        free(e);
        free(x);
        free(xn);
    }
    tf_iso2631_free(ev);
    tf_foh_free(w);
    free(y);
    tf_lti_free(sys);
    tf_lti_free(acc);
    tf_drive_free(d);
    tf_model_free(m);
    free(tt);
    free(uu);
    if (argc > 2 && cli_runs(argv[2], text, n) != 0) {
        free(text);
        return 1;
    }
    free(text);
    return 0;
}
