/* gpscript.c: gnuplot text escaping, exact numbers, and atomic file sets. */
#define _POSIX_C_SOURCE 200809L
#include "tfgen/gpscript.h"
#include "tfgen/outfile.h"
#include "tfgen/report.h"
#include "tfgen/status.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

struct tf_gpfiles {
    char *dir;
    tf_outfile **f;
    size_t n, cap;
    int made; /* how many levels of dir this set created (the deepest ones) */
};

void tf_gp_text(FILE *fp, const char *s)
{
    for (; *s; s++) {
        if (strchr("^_@&~{}", *s))
            fputs("\\\\", fp);
        if (*s == '"' || *s == '\\')
            fputc('\\', fp);
        fputc(*s, fp);
    }
}

void tf_gp_num(FILE *fp, double v)
{
    char buf[32];

    if (!isfinite(v)) {
        fputs("NaN", fp);
        return;
    }
    tf_report_num17(buf, v);
    fputs(buf, fp);
}

void tf_gp_preamble(FILE *fp, const char *base, const char *what, const char *option,
                    const char *source)
{
    fprintf(fp, "# %s.gp: %s\n", base, what);
    fprintf(fp, "# Written by tfgen %s from the model %s.\n", option, source);
    fprintf(fp, "# Render it in this directory: gnuplot %s.gp          (PNG)\n", base);
    fprintf(fp,
            "#                              gnuplot -e 'term=\"pdfcairo\"' %s.gp   "
            "(or \"svg\")\n",
            base);
    fprintf(fp, "# The output is %s.png, .pdf or .svg beside this script.\n\n", base);
    fprintf(fp, "if (!exists(\"term\")) term = \"pngcairo\"   # pngcairo, pdfcairo or svg\n");
}

/* Creates path (modified in place, restored) and its missing parents, as
 * mkdir -p; *made counts the levels it created, which are the deepest
 * ones.  -1 with errno on failure. */
static int make_dirs(char *path, int *made)
{
    size_t len = strlen(path), i;

    *made = 0;
    for (i = 1; i <= len; i++) {
        char c = path[i];

        if ((c != '/' && c != '\0') || path[i - 1] == '/')
            continue;
        path[i] = '\0';
        if (mkdir(path, 0777) == 0) {
            (*made)++;
        } else if (errno != EEXIST) {
            path[i] = c;
            return -1;
        }
        path[i] = c;
    }
    return 0;
}

int tf_gpfiles_alloc(const char *dir, tf_gpfiles **out, char *err)
{
    tf_gpfiles *fs = calloc(1, sizeof *fs);
    size_t len = strlen(dir);

    *out = NULL;
    if (fs == NULL || (fs->dir = malloc(len + 1)) == NULL) {
        free(fs);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    memcpy(fs->dir, dir, len + 1);
    if (make_dirs(fs->dir, &fs->made) != 0) {
        int rc =
            tf_status_set(err, TF_EIO, "cannot create directory '%s': %s", dir, strerror(errno));

        tf_gpfiles_abort(fs);
        return rc;
    }
    *out = fs;
    return TF_OK;
}

int tf_gpfiles_open(tf_gpfiles *fs, const char *name, FILE **fp, char *err)
{
    char path[4096];
    int rc;

    if ((size_t)snprintf(path, sizeof path, "%s/%s", fs->dir, name) >= sizeof path)
        return tf_status_set(err, TF_EINPUT, "figure path too long: '%s/%s'", fs->dir, name);
    if (fs->n == fs->cap) {
        size_t ncap = fs->cap ? 2 * fs->cap : 16;
        tf_outfile **nf = realloc(fs->f, ncap * sizeof *nf);

        if (nf == NULL)
            return tf_status_set(err, TF_ENOMEM, "out of memory");
        fs->f = nf;
        fs->cap = ncap;
    }
    if ((rc = tf_outfile_open(path, &fs->f[fs->n], err)) != TF_OK)
        return rc;
    *fp = tf_outfile_stream(fs->f[fs->n++]);
    return TF_OK;
}

size_t tf_gpfiles_count(const tf_gpfiles *fs)
{
    return fs->n;
}

int tf_gpfiles_commit(tf_gpfiles *fs, char *err)
{
    size_t i;
    int rc = TF_OK;

    for (i = 0; i < fs->n && rc == TF_OK; i++) {
        tf_outfile *f = fs->f[i];

        fs->f[i] = NULL;
        rc = tf_outfile_commit(f, err);
    }
    if (rc != TF_OK) {
        /* What was renamed stays; the rest is removed. */
        fs->made = 0;
        tf_gpfiles_abort(fs);
        return rc;
    }
    free(fs->f);
    free(fs->dir);
    free(fs);
    return TF_OK;
}

/* Removes the made deepest levels of dir (each only if empty). */
static void remove_dirs(char *dir, int made)
{
    size_t len = strlen(dir);

    while (made-- > 0) {
        while (len > 1 && dir[len - 1] == '/')
            dir[--len] = '\0';
        if (rmdir(dir) != 0)
            return;
        while (len > 0 && dir[len - 1] != '/')
            dir[--len] = '\0';
    }
}

void tf_gpfiles_abort(tf_gpfiles *fs)
{
    size_t i;

    if (fs == NULL)
        return;
    for (i = 0; i < fs->n; i++)
        tf_outfile_abort(fs->f[i]);
    remove_dirs(fs->dir, fs->made);
    free(fs->f);
    free(fs->dir);
    free(fs);
}
