/* test_gpscript.c: the gnuplot core: text escaping (read back by gnuplot), exact numbers, file
 * sets. */
#include "testutil.h"

#include "tfgen/gpscript.h"

#include <dirent.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

/* What f wrote to a temporary stream, NUL-terminated, into buf. */
static void captured(FILE *fp, char *buf, size_t len)
{
    size_t n;

    rewind(fp);
    n = fread(buf, 1, len - 1, fp);
    buf[n] = '\0';
    fclose(fp);
}

/* Every markup character of enhanced text gets a backslash that reaches
 * the text processor (written doubled inside the double-quoted string);
 * '"' and '\' are escaped for the string itself. */
static const char raw[] = "m_{body} ^2 @a&b~c \"q\" back\\slash";
static const char escaped[] =
    "m\\\\_\\\\{body\\\\} \\\\^2 \\\\@a\\\\&b\\\\~c \\\"q\\\" back\\\\slash";

static void test_text(void **state)
{
    FILE *fp = tmpfile();
    char buf[256];

    (void)state;
    assert_non_null(fp);
    tf_gp_text(fp, raw);
    captured(fp, buf, sizeof buf);
    assert_string_equal(buf, escaped);
}

/* gnuplot itself reads the escaped string back: print shows the string
 * after gnuplot's own unescaping, which is what the enhanced-text
 * processor sees, each markup character behind one backslash. */
static void test_text_read_by_gnuplot(void **state)
{
    char dir[] = "/tmp/test_gpscriptXXXXXX", script[80], out[80], cmd[256], buf[256];
    FILE *fp;

    (void)state;
    if (system("command -v gnuplot >/dev/null 2>&1") != 0)
        skip();
    assert_non_null(mkdtemp(dir));
    snprintf(script, sizeof script, "%s/t.gp", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    fp = fopen(script, "w");
    assert_non_null(fp);
    fputs("print \"", fp);
    tf_gp_text(fp, raw);
    fputs("\"\n", fp);
    fclose(fp);
    snprintf(cmd, sizeof cmd, "gnuplot '%s' 2>'%s'", script, out);
    assert_int_equal(system(cmd), 0);
    fp = fopen(out, "r");
    assert_non_null(fp);
    captured(fp, buf, sizeof buf);
    assert_string_equal(buf, "m\\_\\{body\\} \\^2 \\@a\\&b\\~c \"q\" back\\slash\n");
    remove(script);
    remove(out);
    rmdir(dir);
}

static void test_num(void **state)
{
    const double v[] = {0.1, 1.0 / 3.0, -2.5e-300, 1.7976931348623157e308, 5e-324};
    char buf[64];
    size_t i;
    FILE *fp;

    (void)state;
    fp = tmpfile();
    assert_non_null(fp);
    tf_gp_num(fp, 0.1);
    captured(fp, buf, sizeof buf);
    assert_string_equal(buf, "0.10000000000000001");
    /* Every double reads back to itself. */
    for (i = 0; i < sizeof v / sizeof *v; i++) {
        fp = tmpfile();
        assert_non_null(fp);
        tf_gp_num(fp, v[i]);
        captured(fp, buf, sizeof buf);
        assert_true(strtod(buf, NULL) == v[i]);
    }
    /* Not finite: gnuplot's missing point. */
    fp = tmpfile();
    assert_non_null(fp);
    tf_gp_num(fp, INFINITY);
    fputc(' ', fp);
    tf_gp_num(fp, NAN);
    captured(fp, buf, sizeof buf);
    assert_string_equal(buf, "NaN NaN");
}

static size_t entries(const char *dir)
{
    DIR *d = opendir(dir);
    struct dirent *e;
    size_t n = 0;

    if (d == NULL)
        return (size_t)-1;
    while ((e = readdir(d)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

/* Two files appear together at the commit, not before. */
static void test_files_commit(void **state)
{
    char top[] = "/tmp/test_gpscriptXXXXXX", dir[80], path[120], err[TF_ERRLEN] = "";
    tf_gpfiles *fs = NULL;
    FILE *a, *b;

    (void)state;
    assert_non_null(mkdtemp(top));
    snprintf(dir, sizeof dir, "%s/fig", top);
    assert_int_equal(tf_gpfiles_alloc(dir, &fs, err), TF_OK);
    assert_int_equal(tf_gpfiles_open(fs, "fig.gp", &a, err), TF_OK);
    assert_int_equal(tf_gpfiles_open(fs, "fig.dat", &b, err), TF_OK);
    assert_int_equal(tf_gpfiles_count(fs), 2);
    fputs("plot 'fig.dat'\n", a);
    fputs("1 2\n", b);
    snprintf(path, sizeof path, "%s/fig.gp", dir);
    assert_int_equal(access(path, F_OK), -1);
    assert_int_equal(tf_gpfiles_commit(fs, err), TF_OK);
    assert_int_equal(access(path, F_OK), 0);
    assert_int_equal(entries(dir), 2);
    remove(path);
    snprintf(path, sizeof path, "%s/fig.dat", dir);
    remove(path);
    rmdir(dir);
    rmdir(top);
}

/* An aborted set leaves nothing: no file, and no directory it created;
 * a directory that was there stays. */
static void test_files_abort(void **state)
{
    char top[] = "/tmp/test_gpscriptXXXXXX", dir[80], err[TF_ERRLEN] = "";
    tf_gpfiles *fs = NULL;
    FILE *a;

    (void)state;
    assert_non_null(mkdtemp(top));
    snprintf(dir, sizeof dir, "%s/fig", top);
    assert_int_equal(tf_gpfiles_alloc(dir, &fs, err), TF_OK);
    assert_int_equal(tf_gpfiles_open(fs, "fig.gp", &a, err), TF_OK);
    fputs("half a script", a);
    tf_gpfiles_abort(fs);
    assert_int_equal(entries(top), 0);
    assert_int_equal(tf_gpfiles_alloc(top, &fs, err), TF_OK);
    assert_int_equal(tf_gpfiles_open(fs, "fig.gp", &a, err), TF_OK);
    tf_gpfiles_abort(fs);
    assert_int_equal(entries(top), 0);
    tf_gpfiles_abort(NULL);
    /* A directory that cannot be made (its parent is a file) is an error
     * naming it, and leaves nothing. */
    snprintf(dir, sizeof dir, "%s/file", top);
    a = fopen(dir, "w");
    assert_non_null(a);
    fclose(a);
    snprintf(dir, sizeof dir, "%s/file/fig", top);
    fs = (tf_gpfiles *)1;
    assert_int_equal(tf_gpfiles_alloc(dir, &fs, err), TF_EIO);
    assert_null(fs);
    assert_non_null(strstr(err, "cannot create directory '"));
    assert_int_equal(entries(top), 1);
    snprintf(dir, sizeof dir, "%s/file", top);
    remove(dir);
    rmdir(top);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_text),        cmocka_unit_test(test_text_read_by_gnuplot),
        cmocka_unit_test(test_num),         cmocka_unit_test(test_files_commit),
        cmocka_unit_test(test_files_abort),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
