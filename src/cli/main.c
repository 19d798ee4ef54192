/* main.c: the tfgen command line: parse the options, build the job, run the report, exit status. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "tfgen/outfile.h"
#include "tfgen/status.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* OpenBLAS (cblas.h declares it; the prototype is repeated here so that
 * main.c needs no BLAS header): tfgen's matrices are at most 2000 x 2000
 * and mostly tiny, where BLAS threads only add overhead and, on a shared
 * machine, oversubscribe the cores.  Large sweeps use their own threads
 * (fastresp.c). */
void openblas_set_num_threads(int num_threads);

/*
 * openblas_set_num_threads(1) does not stop the worker threads OpenBLAS's
 * library constructor already started (one per core unless
 * OPENBLAS_NUM_THREADS says otherwise), and an idle worker spins on
 * sched_yield for about its first 0.1 s: on two cores, about 0.14 s of CPU
 * taken from every run, a quarter of a 10^6-point sweep.  OpenBLAS's own
 * fork handler stops them with blas_thread_shutdown_, which tfgen calls
 * too; it is declared weak, so that a BLAS without it (or a future OpenBLAS
 * that renames it) links and runs, only with the idle workers.  A later
 * BLAS call on one thread starts none.
 */
extern int blas_thread_shutdown_(void) __attribute__((weak));

/* Whether path a and path b name one regular file (through any spelling,
 * link or symbolic link). */
static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;

    return a != NULL && b != NULL && strcmp(b, "-") != 0 && stat(a, &sa) == 0 &&
           stat(b, &sb) == 0 && S_ISREG(sa.st_mode) && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}

/* Whether the file path lies in directory dir (compared as directories,
 * through any spelling) with a name the figures use: one of their
 * prefixes, and .gp or .dat (src/plot). */
static int figure_name_in(const char *path, const char *dir)
{
    static const char *const prefix[] = {"evaluate.", "fig",     "modes.", "psd.",
                                         "response_", "signal.", "sweep.", "time_"};
    const char *base = strrchr(path, '/');
    char parent[4096];
    struct stat sd, sp;
    size_t i, n;

    base = base != NULL ? base + 1 : path;
    n = strlen(base);
    if (!(n > 3 && strcmp(base + n - 3, ".gp") == 0) &&
        !(n > 4 && strcmp(base + n - 4, ".dat") == 0))
        return 0;
    for (i = 0; i < sizeof prefix / sizeof *prefix; i++)
        if (strncmp(base, prefix[i], strlen(prefix[i])) == 0)
            break;
    if (i == sizeof prefix / sizeof *prefix || (size_t)(base - path) >= sizeof parent)
        return 0;
    if (base == path)
        snprintf(parent, sizeof parent, ".");
    else
        snprintf(parent, sizeof parent, "%.*s", (int)(base - path), path);
    return stat(dir, &sd) == 0 && stat(parent, &sp) == 0 && S_ISDIR(sd.st_mode) &&
           sd.st_dev == sp.st_dev && sd.st_ino == sp.st_ino;
}

/* -o FILE renames the finished report over FILE, and the figures their
 * files over those of their names in their directory: an input of the run
 * given there would be replaced, and is refused first. */
static int check_out_path(const struct opts *o, char *err)
{
    const struct {
        const char *path, *opt;
    } in[] = {{o->model_path, "--model"}, {o->signal_path, "--signal"}, {o->psd_path, "--psd"}};
    const char *dir =
        o->report == R_FIGURES ? (o->figures_dir ? o->figures_dir : "plots") : o->plot_dir;
    size_t i;

    for (i = 0; i < sizeof in / sizeof *in; i++) {
        if (same_file(o->out_path, in[i].path))
            return tf_status_set(err, TF_EINPUT,
                                 "-o '%s' is the %s file '%s': the report would replace it",
                                 o->out_path, in[i].opt, in[i].path);
        if (in[i].path != NULL && dir != NULL && figure_name_in(in[i].path, dir))
            return tf_status_set(err, TF_EINPUT,
                                 "the %s file '%s' has a figure file's name in the figure "
                                 "directory '%s', where a figure would replace it",
                                 in[i].opt, in[i].path, dir);
    }
    return TF_OK;
}

int main(int argc, char **argv)
{
    struct opts o;
    struct job j;
    char err[TF_ERRLEN] = "";
    tf_outfile *of = NULL;
    FILE *fp = stdout;
    int exit_now = 0, rc, werr;

    openblas_set_num_threads(1);
    if (blas_thread_shutdown_ != NULL)
        blas_thread_shutdown_();
    rc = cli_parse(argc, argv, &o, &exit_now, err);
    if (rc != TF_OK) {
        fprintf(stderr, "tfgen: %s\ntry 'tfgen --help'\n", err);
        free(o.sets);
        return EXIT_INPUT;
    }
    if (exit_now) {
        free(o.sets);
        return fflush(stdout) == 0 ? EXIT_SUCCESS : EXIT_INPUT;
    }
    rc = cli_load_job(&o, &j, err);
    if (rc == TF_OK)
        rc = check_out_path(&o, err);
    if (rc == TF_OK)
        rc = o.out_path != NULL ? tf_outfile_open(o.out_path, &of, err)
                                : tf_outfile_stdout(&of, err);
    if (rc == TF_OK && of != NULL)
        fp = tf_outfile_stream(of);
    o.out_retractable = tf_outfile_retractable(of);
    if (rc == TF_OK)
        rc = cli_run(&o, &j, fp, err);
    werr = errno; /* why the last write failed, if one did */
    if (of != NULL) {
        if (rc == TF_OK || rc == -1) {
            int crc = tf_outfile_commit(of, err);

            if (crc != TF_OK)
                rc = crc;
        } else {
            tf_outfile_abort(of);
        }
    } else if (rc == TF_OK || rc == -1 || (rc == TF_EIO && ferror(stdout))) {
        /* A report stops at its first failed write (TF_EIO, "write error"):
         * say why, from the errno of that write or of the final flush. */
        if (fflush(stdout) != 0)
            werr = errno;
        if (ferror(stdout)) {
            /* A reader that went away (tfgen ... | head) is not an error to shout about. */
            if (werr == EPIPE) {
                rc = TF_EIO;
                err[0] = '\0';
            } else {
                rc = tf_status_set(err, TF_EIO, "cannot write standard output: %s", strerror(werr));
            }
        }
    }
    cli_free_job(&j);
    free(o.sets);
    if (rc == -1)
        return EXIT_CHECK;
    if (rc != TF_OK) {
        if (err[0] != '\0')
            fprintf(stderr, "tfgen: %s\n", err);
        return EXIT_INPUT;
    }
    return EXIT_SUCCESS;
}
