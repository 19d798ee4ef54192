/* test_outfile.c: atomic output files: nothing at the path until commit, nothing left on failure.
 */
#include "testutil.h"

#include "tfgen/outfile.h"

#include <dirent.h>
#include <stdlib.h>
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_commit),
        cmocka_unit_test(test_abort_keeps_old),
        cmocka_unit_test(test_cannot_create),
        cmocka_unit_test(test_write_error),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
