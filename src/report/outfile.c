/* outfile.c: atomic output files (temporary name, then rename). */
#define _POSIX_C_SOURCE 200809L
#include "tfgen/outfile.h"
#include "tfgen/status.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Bytes of stdio buffer for an output file. */
#define TF_OUTFILE_BUFSIZE (1u << 18)

struct tf_outfile {
    FILE *fp;
    char *buf; /* fp's buffer: freed only after fp is closed */
    char *path, *tmp;
    int is_stdout; /* standard output, a regular file: cut back to start on abort */
    off_t start;
};

int tf_outfile_open(const char *path, tf_outfile **out, char *err)
{
    tf_outfile *f = calloc(1, sizeof *f);
    size_t len = strlen(path);
    struct stat st;
    int fd;

    *out = NULL;
    if (f == NULL || (f->path = malloc(len + 1)) == NULL || (f->tmp = malloc(len + 12)) == NULL) {
        tf_outfile_abort(f);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    memcpy(f->path, path, len + 1);
    /* A device or FIFO (-o /dev/null, -o /dev/stdout, a pipe) is written in
     * place: renaming a temporary file over it would replace the device. */
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        free(f->tmp);
        f->tmp = NULL;
        if ((f->fp = fopen(path, "w")) == NULL) {
            int e = errno;

            tf_outfile_abort(f);
            return tf_status_set(err, TF_EIO, "cannot open '%s': %s", path, strerror(e));
        }
        *out = f;
        return TF_OK;
    }
    snprintf(f->tmp, len + 12, "%s.tmpXXXXXX", path);
    fd = mkstemp(f->tmp);
    if (fd < 0) {
        int e = errno;

        free(f->tmp);
        f->tmp = NULL;
        tf_outfile_abort(f);
        return tf_status_set(err, TF_EIO, "cannot create '%s': %s", path, strerror(e));
    }
    /* mkstemp creates the file 0600; give it the mode a plain fopen would. */
    {
        mode_t mask = umask(0);

        umask(mask);
        (void)fchmod(fd, 0666 & ~mask);
    }
    f->fp = fdopen(fd, "w");
    if (f->fp == NULL) {
        int e = errno;

        close(fd);
        tf_outfile_abort(f);
        return tf_status_set(err, TF_EIO, "cannot create '%s': %s", path, strerror(e));
    }
    /* A 10^6-row table is 140 MB: stdio's default 4 KiB buffer would make
     * 34,000 write calls of it.  glibc ignores the size unless it is given
     * the buffer; without one, the default stays. */
    f->buf = malloc(TF_OUTFILE_BUFSIZE);
    if (f->buf != NULL)
        (void)setvbuf(f->fp, f->buf, _IOFBF, TF_OUTFILE_BUFSIZE);
    *out = f;
    return TF_OK;
}

int tf_outfile_stdout(tf_outfile **out, char *err)
{
    struct stat st;
    int fd = fileno(stdout), flags;
    off_t start;

    *out = NULL;
    if (fd < 0 || fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || (flags = fcntl(fd, F_GETFL)) < 0)
        return TF_OK;
    /* Appended output (>>) goes to the end whatever the offset says. */
    start = (flags & O_APPEND) ? st.st_size : lseek(fd, 0, SEEK_CUR);
    if (start < 0)
        return TF_OK;
    if ((*out = calloc(1, sizeof **out)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    (*out)->fp = stdout;
    (*out)->is_stdout = 1;
    (*out)->start = start;
    return TF_OK;
}

int tf_outfile_retractable(const tf_outfile *f)
{
    return f != NULL && (f->tmp != NULL || f->is_stdout);
}

FILE *tf_outfile_stream(tf_outfile *f)
{
    return f->fp;
}

int tf_outfile_commit(tf_outfile *f, char *err)
{
    int bad = ferror(f->fp), e = 0;

    if (fflush(f->fp) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    /* standard output stays open */
    if (!f->is_stdout && fclose(f->fp) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    f->fp = NULL;
    /* The old file goes first: renaming over it would make ext4 (its
     * auto_da_alloc heuristic) write the new file's data out before the
     * rename, several milliseconds for a table of a few megabytes.  Between
     * the two calls the path holds no file, which an interrupted run may
     * also leave; the old file is gone only once the new one is complete. */
    if (!bad && f->tmp != NULL)
        (void)unlink(f->path);
    if (!bad && f->tmp != NULL && rename(f->tmp, f->path) != 0) {
        bad = 1;
        e = errno;
    }
    if (bad) {
        int rc = f->is_stdout ? tf_status_set(err, TF_EIO, "cannot write standard output: %s",
                                              e ? strerror(e) : "write error")
                              : tf_status_set(err, TF_EIO, "cannot write '%s': %s", f->path,
                                              e ? strerror(e) : "write error");

        tf_outfile_abort(f);
        return rc;
    }
    free(f->tmp);
    f->tmp = NULL;
    tf_outfile_abort(f);
    return TF_OK;
}

void tf_outfile_abort(tf_outfile *f)
{
    if (f == NULL)
        return;
    if (f->is_stdout && f->fp != NULL) {
        /* What this run wrote goes: the file ends where it ended before, and
         * the offset (shared with a stderr sent to the same file) is put
         * back there, so that the error message does not follow a hole. */
        int fd = fileno(f->fp);

        (void)fflush(f->fp);
        if (ftruncate(fd, f->start) == 0)
            (void)lseek(fd, f->start, SEEK_SET);
        f->fp = NULL;
    }
    if (f->fp != NULL)
        fclose(f->fp);
    if (f->tmp != NULL)
        remove(f->tmp);
    free(f->buf);
    free(f->tmp);
    free(f->path);
    free(f);
}
