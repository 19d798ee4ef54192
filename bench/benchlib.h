/* benchlib.h: the clocks, load average, fits and process timings the benchmarks share. */
#ifndef TFGEN_BENCHLIB_H
#define TFGEN_BENCHLIB_H

#include <stddef.h>

/* What bench_run returns for a command that failed or that its time limit
 * stopped (both negative, so that a time is never taken for them). */
#define BENCH_FAILED  (-1.0)
#define BENCH_TIMEOUT (-2.0)

/* Seconds of processor time of this process: the machine may be shared,
 * and wall time would count the neighbours' turns. */
double bench_cpu(void);

/* Seconds of wall time (CLOCK_MONOTONIC), for whole processes. */
double bench_wall(void);

/* Prints the load average, "load average (WHEN): ...", on stdout. */
void bench_load(const char *when);

/* Least-squares slope of log y against log x over n points. */
double bench_slope(const double *x, const double *y, size_t n);

/* Elapsed seconds of the command argv (argv[0] a path) with its output to
 * /dev/null; BENCH_FAILED if it could not run or exited other than 0, and
 * BENCH_TIMEOUT if it was still running after limit seconds (0: no
 * limit), when it is killed. */
double bench_run(char *const argv[], unsigned limit);

/* The fastest of runs runs of bench_run, fresh (when not NULL) removed
 * before each so that every run writes a new file; the first failure or
 * timeout is returned as bench_run returns it. */
double bench_best(char *const argv[], const char *fresh, int runs, unsigned limit);

#endif
