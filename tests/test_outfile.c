/* test_outfile.c: atomic output files: nothing at the path until commit, nothing left on failure.
 */
#include "testutil.h"

#include "tfgen/outfile.h"

#include <dirent.h>
#include <fcntl.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

/* The number of entries of dir other than . and .., and whether one of
 * them starts with prefix (when prefix is not NULL). */
static size_t entries(const char *dir, const char *prefix, int *found)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    size_t n = 0;

    assert_non_null(d);
    if (found)
        *found = 0;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        n++;
        if (prefix && found && strncmp(e->d_name, prefix, strlen(prefix)) == 0)
            *found = 1;
    }
    closedir(d);
    return n;
}

static void contents_are(const char *path, const char *want)
{
    char buf[256] = "";
    FILE *fp = fopen(path, "r");
    size_t n;

    assert_non_null(fp);
    n = fread(buf, 1, sizeof buf - 1, fp);
    buf[n] = '\0';
    fclose(fp);
    assert_string_equal(buf, want);
}

static void test_commit(void **state)
{
    char dir[] = "/tmp/test_outfileXXXXXX", path[64], err[TF_ERRLEN] = "";
    tf_outfile *f = NULL;
    int found;

    (void)state;
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/out.tsv", dir);
    assert_int_equal(tf_outfile_open(path, &f, err), TF_OK);
    fputs("freq_hz\t1.5\n", tf_outfile_stream(f));
    /* Until the commit only the temporary file exists. */
    assert_int_equal(access(path, F_OK), -1);
    assert_int_equal(entries(dir, "out.tsv.tmp", &found), 1);
    assert_true(found);
    assert_int_equal(tf_outfile_commit(f, err), TF_OK);
    contents_are(path, "freq_hz\t1.5\n");
    assert_int_equal(entries(dir, NULL, NULL), 1);
    remove(path);
    rmdir(dir);
}

/* An aborted run leaves the old file as it was, and no temporary file. */
static void test_abort_keeps_old(void **state)
{
    char dir[] = "/tmp/test_outfileXXXXXX", path[64], err[TF_ERRLEN] = "";
    tf_outfile *f = NULL;
    FILE *fp;

    (void)state;
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/keep.tsv", dir);
    fp = fopen(path, "w");
    assert_non_null(fp);
    fputs("old\n", fp);
    fclose(fp);
    assert_int_equal(tf_outfile_open(path, &f, err), TF_OK);
    fputs("new, half written", tf_outfile_stream(f));
    tf_outfile_abort(f);
    contents_are(path, "old\n");
    assert_int_equal(entries(dir, NULL, NULL), 1);
    tf_outfile_abort(NULL);
    remove(path);
    rmdir(dir);
}

/* A file that cannot be created is an error that names it, and creates nothing. */
static void test_cannot_create(void **state)
{
    char dir[] = "/tmp/test_outfileXXXXXX", path[80], err[TF_ERRLEN] = "";
    tf_outfile *f = (tf_outfile *)1;

    (void)state;
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/missing/out.tsv", dir);
    assert_int_equal(tf_outfile_open(path, &f, err), TF_EIO);
    assert_null(f);
    assert_non_null(strstr(err, "cannot create '"));
    assert_non_null(strstr(err, "missing/out.tsv"));
    assert_int_equal(entries(dir, NULL, NULL), 0);
    rmdir(dir);
}

/* A device is written in place; a write that fails there is TF_EIO at the
 * commit (/dev/full fails every write with ENOSPC). */
static void test_write_error(void **state)
{
    char err[TF_ERRLEN] = "", block[4096];
    tf_outfile *f = NULL;
    int i;

    (void)state;
    if (access("/dev/full", W_OK) != 0)
        skip();
    memset(block, 'x', sizeof block);
    assert_int_equal(tf_outfile_open("/dev/full", &f, err), TF_OK);
    for (i = 0; i < 4; i++)
        fwrite(block, 1, sizeof block, tf_outfile_stream(f));
    assert_int_equal(tf_outfile_commit(f, err), TF_EIO);
    assert_true(err[0] != '\0');
}

/* Standard output on the file at path (append or at its end), the old
 * descriptor returned for put_back_stdout. */
static int stdout_to(const char *path, int append)
{
    int saved, fd;

    fflush(stdout);
    saved = dup(1);
    fd = open(path, O_WRONLY | (append ? O_APPEND : 0));
    assert_true(saved >= 0 && fd >= 0);
    if (!append)
        assert_true(lseek(fd, 0, SEEK_END) > 0);
    assert_int_equal(dup2(fd, 1), 1);
    close(fd);
    return saved;
}

static void put_back_stdout(int saved)
{
    fflush(stdout);
    clearerr(stdout);
    assert_int_equal(dup2(saved, 1), 1);
    close(saved);
}

/* Standard output to a regular file, plain (>) or appended (>>): written in
 * place; an abort cuts it back to what it held, a commit keeps the new
 * text after the old. */
static void test_stdout_file(void **state)
{
    char dir[] = "/tmp/test_outfileXXXXXX", path[64], err[TF_ERRLEN] = "";
    int append, commit;

    (void)state;
    assert_non_null(mkdtemp(dir));
    snprintf(path, sizeof path, "%s/stdout.tsv", dir);
    for (append = 0; append < 2; append++)
        for (commit = 0; commit < 2; commit++) {
            tf_outfile *f = NULL;
            FILE *fp = fopen(path, "w");
            int saved;

            assert_non_null(fp);
            fputs("old\n", fp);
            fclose(fp);
            saved = stdout_to(path, append);
            assert_int_equal(tf_outfile_stdout(&f, err), TF_OK);
            assert_non_null(f);
            assert_true(tf_outfile_retractable(f));
            assert_ptr_equal(tf_outfile_stream(f), stdout);
            /* more than stdio buffers, so that some of it reached the file */
            for (int i = 0; i < 20000; i++)
                fputs("new, half written\n", tf_outfile_stream(f));
            if (commit) {
                assert_int_equal(tf_outfile_commit(f, err), TF_OK);
            } else {
                tf_outfile_abort(f);
                /* what is written next (an error message) follows the old text */
                fputs("next\n", stdout);
            }
            put_back_stdout(saved);
            if (!commit) {
                contents_are(path, "old\nnext\n");
            } else {
                struct stat st;

                assert_int_equal(stat(path, &st), 0);
                assert_int_equal(st.st_size, 4 + 20000 * 18);
            }
        }
    remove(path);
    rmdir(dir);
}

/* Standard output to a pipe cannot be taken back: no outfile for it. */
static void test_stdout_pipe(void **state)
{
    char err[TF_ERRLEN] = "";
    tf_outfile *f = (tf_outfile *)1;
    int fds[2], saved;

    (void)state;
    assert_int_equal(pipe(fds), 0);
    fflush(stdout);
    saved = dup(1);
    assert_int_equal(dup2(fds[1], 1), 1);
    assert_int_equal(tf_outfile_stdout(&f, err), TF_OK);
    assert_null(f);
    assert_false(tf_outfile_retractable(f));
    put_back_stdout(saved);
    close(fds[0]);
    close(fds[1]);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stdout_file),   cmocka_unit_test(test_stdout_pipe),
        cmocka_unit_test(test_commit),        cmocka_unit_test(test_abort_keeps_old),
        cmocka_unit_test(test_cannot_create), cmocka_unit_test(test_write_error),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
