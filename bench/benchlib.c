/* benchlib.c: the clocks, load average, fits and process timings the benchmarks share. */
#define _POSIX_C_SOURCE 200809L
#include "benchlib.h"

#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

double bench_cpu(void)
{
    struct timespec t;

    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double bench_wall(void)
{
    struct timespec t;

    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void bench_load(const char *when)
{
    FILE *fp = fopen("/proc/loadavg", "r");
    char buf[128] = "?\n";

    if (fp != NULL) {
        if (fgets(buf, sizeof buf, fp) == NULL)
            strcpy(buf, "?\n");
        fclose(fp);
    }
    printf("load average (%s): %s", when, buf);
}

double bench_slope(const double *x, const double *y, size_t n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    size_t i;

    for (i = 0; i < n; i++) {
        double lx = log(x[i]), ly = log(y[i]);

        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
    }
    return ((double)n * sxy - sx * sy) / ((double)n * sxx - sx * sx);
}

double bench_run(char *const argv[], unsigned limit)
{
    double t0 = bench_wall();
    int status;
    pid_t pid;

    fflush(stdout);
    pid = fork();
    if (pid < 0)
        return BENCH_FAILED;
    if (pid == 0) {
        int fd = open("/dev/null", O_WRONLY);

        if (fd >= 0) {
            dup2(fd, STDOUT_FILENO);
            dup2(fd, STDERR_FILENO);
        }
        /* A pending alarm survives execv: the command itself is killed by
         * SIGALRM when the limit passes. */
        if (limit > 0)
            alarm(limit);
        execv(argv[0], argv);
        _exit(127);
    }
    if (waitpid(pid, &status, 0) != pid)
        return BENCH_FAILED;
    if (WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM)
        return BENCH_TIMEOUT;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return BENCH_FAILED;
    return bench_wall() - t0;
}

double bench_best(char *const argv[], const char *fresh, int runs, unsigned limit)
{
    double best = BENCH_FAILED;
    int i;

    for (i = 0; i < runs; i++) {
        double t;

        if (fresh != NULL)
            unlink(fresh);
        if ((t = bench_run(argv, limit)) < 0.0)
            return t;
        if (best < 0.0 || t < best)
            best = t;
    }
    return best;
}
