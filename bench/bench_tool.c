/* bench_tool.c: whole tfgen processes as users run them: peaks against Bode, and Octave (make
 * bench). */
#define _POSIX_C_SOURCE 200809L
#include "tfgen/freqresp.h"
#include "tfgen/model.h"
#include "tfgen/ss.h"
#include "tfgen/status.h"

#include "benchlib.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/*
 * Usage: bench_tool TFGEN SRCDIR [LIMIT].  Every time is the elapsed time
 * of a whole process (start, model, setup, computing, formatting, the file
 * written), the fastest of several runs, each writing a new file.
 *
 * 1. On random branched chains of 50, 100 and 200 masses (bench/branched.py,
 *    seed 1): --peaks, --sweep of two values of one spring (per value) and
 *    --response-peaks transmissibility, over a 500-point --bode; target at
 *    most 2.  The four commands run in turn, ROUNDS rounds of them, so that
 *    a shared machine's slower minutes fall on all four alike, and each
 *    keeps its fastest.  A --response-peaks run is killed after LIMIT
 *    seconds (default DEFAULT_LIMIT; 0: not run), and one slower than
 *    SLOW_RUN is not repeated.
 * 2. The paper model: tfgen --output seat,head,lumbar --points 100000
 *    --format tsv -o FILE against GNU Octave's control package computing
 *    freqresp of the same state space on the same grid (0.1 to 100 Hz,
 *    log-spaced), computing alone (tic/toc around freqresp, the fastest of
 *    three in one Octave session); target at least 100.  Octave's |H| at
 *    the first frequency is checked against tfgen's to show that it is the
 *    same model.  Without octave-cli (or its control package) the ratio is
 *    skipped with a message.
 */

/* Rounds of part 1's four commands: a round takes a tenth of a second at
 * 200 masses, and the machine's neighbours come and go over seconds. */
#define ROUNDS 9
/* The paper model's runs take tens of milliseconds: more of them make the
 * fastest one the cost of the code rather than of the neighbours. */
#define PAPER_RUNS 10

/* Seconds a --response-peaks run may take by default (the third argument
 * sets it; 0 leaves the column out). */
#define DEFAULT_LIMIT 60

/* bench_run's failures and timeouts are -1 and -2; a run not made is -3. */
#define BENCH_SKIPPED (-3.0)

static void die(const char *what, const char *err)
{
    fprintf(stderr, "bench_tool: %s: %s\n", what, err);
    exit(1);
}

/* A --response-peaks run that takes longer than this is not repeated for
 * the fastest of ROUNDS: at tens of seconds the repeats would not change the
 * picture, only the length of the bench. */
#define SLOW_RUN 10.0

/* Prints a time or what stopped it, in a column of width 11. */
static void print_time(double t, unsigned limit)
{
    if (t >= 0.0)
        printf(" %9.3f s", t);
    else if (t == BENCH_TIMEOUT)
        printf("   > %4u s", limit);
    else
        printf(" %11s", t == BENCH_SKIPPED ? "not run" : "failed");
}

/* One more run of argv (writing fresh anew) into *best, the fastest so
 * far (BENCH_SKIPPED before the first); a failure or a timeout stays. */
static void run_into(char *const argv[], const char *fresh, unsigned limit, double *best)
{
    double t;

    if (*best == BENCH_FAILED || *best == BENCH_TIMEOUT)
        return;
    unlink(fresh);
    t = bench_run(argv, limit);
    if (t < 0.0 || *best == BENCH_SKIPPED || t < *best)
        *best = t;
}

/* Part 1: peaks, sweeps and response peaks over Bode on the branched
 * chains; limit is the --response-peaks run's time limit in seconds. */
static int peaks_over_bode(const char *tfgen, const char *src, const char *dir, unsigned limit)
{
    static const int sizes[] = {50, 100, 200};
    char model[256], out[256], cmd[1024];
    int ok = 1;
    size_t i;

    printf("\n# --peaks, --sweep (per value) and --response-peaks transmissibility over a "
           "500-point --bode,\n# random branched chains, the fastest of %d rounds of the four; "
           "--response-peaks:\n# at most %u s a run (make bench RESPONSE_PEAKS_LIMIT=%u), one run "
           "where the first is over %.0f s\n",
           ROUNDS, limit, limit, SLOW_RUN);
    printf("masses   bode 500 pts     peaks   sweep/value   resp peaks  peaks/bode  sweep/bode  "
           "resp/bode\n");
    for (i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        char *bode[] = {(char *)tfgen, "--model", model, "--bode", "--points", "500",
                        "--format",    "tsv",     "-o",  out,      NULL};
        char *peaks[] = {(char *)tfgen, "--model", model, "--peaks", "--format",
                         "tsv",         "-o",      out,   NULL};
        char *sweep[] = {(char *)tfgen, "--model", model,    "--sweep", "link.l5.k=1000:3000:2",
                         "--fmin",      "0.01",    "--fmax", "1000",    "--format",
                         "tsv",         "-o",      out,      NULL};
        char *resp[] = {(char *)tfgen,
                        "--model",
                        model,
                        "--response-peaks",
                        "transmissibility",
                        "--format",
                        "tsv",
                        "-o",
                        out,
                        NULL};
        double tb = BENCH_SKIPPED, tp = BENCH_SKIPPED, ts = BENCH_SKIPPED, tr = BENCH_SKIPPED;
        int runs = 0, round;

        snprintf(model, sizeof model, "%s/b%d.model", dir, sizes[i]);
        snprintf(out, sizeof out, "%s/out.tsv", dir);
        snprintf(cmd, sizeof cmd, "python3 '%s/bench/branched.py' %d 1 >'%s'", src, sizes[i],
                 model);
        if (system(cmd) != 0) {
            printf("python3 cannot run bench/branched.py: part 1 skipped\n");
            return 1;
        }
        for (round = 0; round < ROUNDS; round++) {
            run_into(bode, out, 0, &tb);
            run_into(peaks, out, 0, &tp);
            run_into(sweep, out, 0, &ts);
            /* --response-peaks: within the limit, and once if slow. */
            if (limit > 0 && !(tr > SLOW_RUN || tr == BENCH_TIMEOUT)) {
                run_into(resp, out, limit, &tr);
                runs++;
            }
        }
        if (tb < 0.0 || tp < 0.0 || ts < 0.0 || tr == BENCH_FAILED) {
            printf("%6d   a run failed (bode %.3f, peaks %.3f, sweep %.3f, response peaks %.3f "
                   "s)\n",
                   sizes[i], tb, tp, ts, tr);
            ok = 0;
            continue;
        }
        ts /= 2.0;
        printf("%6d   %10.3f s %9.3f s %11.3f s", sizes[i], tb, tp, ts);
        print_time(tr, limit);
        printf(" %11.2f %11.2f", tp / tb, ts / tb);
        if (tr >= 0.0)
            printf(" %10.2f%s\n", tr / tb, runs == 1 ? " (1 run)" : "");
        else if (tr == BENCH_TIMEOUT)
            printf("  > %6.0f\n", (double)limit / tb);
        else
            printf(" %10s\n", "-");
        ok &= tp / tb <= 2.0 && ts / tb <= 2.0;
        /* A --response-peaks column that was not run is not a miss. */
        if (tr != BENCH_SKIPPED)
            ok &= tr >= 0.0 && tr / tb <= 2.0;
    }
    printf("%s peaks, sweep per value and response peaks at most 2 times a 500-point bode%s\n",
           ok ? "PASS" : "FAIL", limit == 0 ? " (response peaks not run)" : "");
    return ok;
}

/* The paper model's state space for seat, head and lumbar as Octave code. */
static void write_octave(FILE *fp, const tf_ss *ss)
{
    size_t i, j;

    fprintf(fp, "A = [");
    for (i = 0; i < ss->n; i++) {
        for (j = 0; j < ss->n; j++)
            fprintf(fp, " %.17g", ss->a[i + j * ss->n]); /* column-major */
        fprintf(fp, ";\n");
    }
    fprintf(fp, "];\nB = [");
    for (i = 0; i < ss->n; i++)
        fprintf(fp, " %.17g;", ss->b[i]);
    fprintf(fp, "];\nC = [");
    for (i = 0; i < ss->p; i++) {
        for (j = 0; j < ss->n; j++)
            fprintf(fp, " %.17g", ss->c[i * ss->n + j]);
        fprintf(fp, ";\n");
    }
    fprintf(fp,
            "];\n"
            "pkg load control\n"
            "sys = ss(A, B, C, zeros(%zu, 1));\n"
            "w = 2 * pi * logspace(log10(0.1), log10(100), 100000);\n"
            "best = inf;\n"
            "for r = 1:3\n"
            "  tic; H = freqresp(sys, w); t = toc; best = min(best, t);\n"
            "end\n"
            "printf('freqresp %%.6f\\n', best);\n"
            "printf('first %%.17g\\n', abs(H(1, 1, 1)));\n",
            ss->p);
}

/* Octave's best freqresp time from its output, or -1; *h0 its first |H|. */
static double run_octave(const char *script, double *h0)
{
    char cmd[512], line[256];
    double t = -1.0;
    FILE *pp;

    snprintf(cmd, sizeof cmd, "octave-cli -q --no-window-system '%s' 2>/dev/null", script);
    if ((pp = popen(cmd, "r")) == NULL)
        return -1.0;
    while (fgets(line, sizeof line, pp) != NULL) {
        if (strncmp(line, "freqresp ", 9) == 0)
            t = atof(line + 9);
        else if (strncmp(line, "first ", 6) == 0)
            *h0 = atof(line + 6);
    }
    pclose(pp);
    return t;
}

/* Part 2: the paper model end to end against Octave's freqresp. */
static int paper_against_octave(const char *tfgen, const char *dir)
{
    char out[256], script[256], err[TF_ERRLEN];
    char *argv[] = {(char *)tfgen, "--output", "seat,head,lumbar",
                    "--points",    "100000",   "--format",
                    "tsv",         "-o",       out,
                    NULL};
    size_t o[3];
    tf_model *m = NULL;
    tf_ss *ss = NULL;
    double tt, to, h0 = 0.0, mine;
    double complex h[3];
    tf_freqresp *fr = NULL;
    FILE *fp;

    snprintf(out, sizeof out, "%s/paper.tsv", dir);
    snprintf(script, sizeof script, "%s/paper.m", dir);
    printf("\n# the paper model: tfgen --output seat,head,lumbar --points 100000 --format tsv"
           " -o FILE\n");
    tt = bench_best(argv, out, PAPER_RUNS, 0);
    printf("tfgen, whole process, fastest of %d: %.4f s\n", PAPER_RUNS, tt);
    if (system("command -v octave-cli >/dev/null 2>&1") != 0) {
        printf("octave not installed: the Octave ratio is skipped (apt-get install octave "
               "octave-control)\n");
        return 1;
    }
    if (tf_model_builtin(&m, err) != TF_OK || tf_model_find_mass(m, "seat", &o[0]) != TF_OK ||
        tf_model_find_mass(m, "head", &o[1]) != TF_OK ||
        tf_model_find_mass(m, "lumbar", &o[2]) != TF_OK || tf_ss_build(m, o, 3, &ss, err) != TF_OK)
        die("paper model", err);
    if ((fp = fopen(script, "w")) == NULL)
        die("octave", "cannot write the script");
    write_octave(fp, ss);
    fclose(fp);
    to = run_octave(script, &h0);
    if (to <= 0.0) {
        printf("octave did not run freqresp (is octave-control installed?): the ratio is "
               "skipped\n");
        tf_ss_free(ss);
        tf_model_free(m);
        return 1;
    }
    if (tf_freqresp_alloc(ss, TF_FREQ_HESS, &fr, err) != TF_OK ||
        tf_freqresp_eval(fr, 2 * M_PI * 0.1, h, err) != TF_OK)
        die("freqresp", err);
    mine = cabs(h[0]);
    printf("octave freqresp alone, fastest of 3: %.4f s (same model: |H_seat(0.1 Hz)| %.12g, "
           "tfgen %.12g)\n",
           to, h0, mine);
    printf("%s octave / tfgen = %.1f (target >= 100)\n", to / tt >= 100.0 ? "PASS" : "FAIL",
           to / tt);
    tf_freqresp_free(fr);
    tf_ss_free(ss);
    tf_model_free(m);
    return to / tt >= 100.0;
}

int main(int argc, char **argv)
{
    char dir[] = "/tmp/tfgen-bench-tool-XXXXXX", cmd[128];
    unsigned limit;
    int ok;

    if (argc != 3 && argc != 4)
        die("usage", "bench_tool TFGEN SRCDIR [RESPONSE_PEAKS_LIMIT]");
    limit = argc == 4 ? (unsigned)strtoul(argv[3], NULL, 10) : DEFAULT_LIMIT;
    if (mkdtemp(dir) == NULL)
        die("bench", "cannot make a temporary directory");
    printf("# whole tfgen processes, elapsed time, fastest of several runs\n");
    bench_load("start");
    ok = peaks_over_bode(argv[1], argv[2], dir, limit);
    ok &= paper_against_octave(argv[1], dir);
    bench_load("end");
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "bench_tool: could not remove %s\n", dir);
    printf("%s\n", ok ? "all targets met" : "SOME TARGETS MISSED");
    return 0;
}
