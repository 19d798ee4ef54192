/* test_report.c: the table writer: the pipelined numeric path writes what the row path writes. */
#define _POSIX_C_SOURCE 200809L
#include "testutil.h"

#include "tfgen/report.h"

#include <stdint.h>
#include <stdlib.h>

static const tf_column cols[3] = {
    {"freq_hz", TF_COL_NUM}, {"a_mag_db", TF_COL_NUM}, {"a_phase_deg", TF_COL_NUM}};

/* Writes nrow rows of v through tf_table_row (numeric = 0) or
 * tf_table_numeric_rows (numeric = 1) into a new string. */
static char *write_table(tf_format fmt, const double *v, size_t nrow, int numeric, size_t *len)
{
    char *buf = NULL, err[TF_ERRLEN];
    FILE *fp = open_memstream(&buf, len);
    tf_table *t = NULL;
    tf_cell cells[3];
    size_t i, k;
    int rc = TF_OK;

    assert_non_null(fp);
    memset(cells, 0, sizeof cells);
    assert_int_equal(tf_table_begin(fp, fmt, "test", cols, 3, &t, err), TF_OK);
    if (numeric) {
        rc = tf_table_numeric_rows(t, v, nrow, err);
    } else {
        for (i = 0; i < nrow && rc == TF_OK; i++) {
            for (k = 0; k < 3; k++)
                cells[k].num = v[i * 3 + k];
            rc = tf_table_row(t, cells);
        }
    }
    assert_int_equal(tf_table_close(t, rc, err), TF_OK);
    assert_int_equal(fclose(fp), 0);
    return buf;
}

static void test_numeric_rows_match_row_path(void **state)
{
    static const tf_format fmts[] = {TF_FMT_TSV, TF_FMT_CSV, TF_FMT_TEXT, TF_FMT_JSON};
    size_t sizes[] = {7, 3 * 8192 + 5, TF_TABLE_PARALLEL_ROWS + 8191};
    size_t nmax = sizes[2], i, f, s;
    double *v = malloc(nmax * 3 * sizeof *v);

    (void)state;
    assert_non_null(v);
    for (i = 0; i < nmax * 3; i++) {
        /* Signs, magnitudes from 1e-300 to 1e300, integers, and missing cells. */
        double x = sin((double)i * 0.7) * pow(10.0, (double)((long)(i * 37 % 601) - 300));

        v[i] = i % 97 == 0 ? NAN : i % 89 == 0 ? (double)(long)(i - 5000) : x;
    }
    for (f = 0; f < 4; f++)
        for (s = 0; s < 3; s++) {
            size_t la = 0, lb = 0;
            char *a = write_table(fmts[f], v, sizes[s], 0, &la);
            char *b = write_table(fmts[f], v, sizes[s], 1, &lb);

            if (la != lb || memcmp(a, b, la) != 0) {
                size_t d = 0;

                while (d < la && d < lb && a[d] == b[d])
                    d++;
                print_error(
                    "format %zu, %zu rows: first difference at byte %zu:\n[%.80s]\n[%.80s]\n", f,
                    sizes[s], d, a + (d > 20 ? d - 20 : 0), b + (d > 20 ? d - 20 : 0));
            }
            assert_int_equal(la, lb);
            assert_memory_equal(a, b, la);
            free(a);
            free(b);
        }
    free(v);
}

/* A write that fails in the middle of the pipeline stops it: the formatters
 * quit, the call returns TF_EIO with "write error", and nothing hangs. */
static void test_numeric_rows_write_error(void **state)
{
    size_t nrow = 40 * 4096 + 3, i;
    double *v = malloc(nrow * 3 * sizeof *v);
    char err[TF_ERRLEN] = "";
    FILE *fp = fopen("/dev/full", "w");
    tf_table *t = NULL;
    int rc;

    (void)state;
    assert_non_null(v);
    if (fp == NULL) {
        free(v);
        skip();
    }
    for (i = 0; i < nrow * 3; i++)
        v[i] = 0.1 * (double)i - 7.3;
    assert_int_equal(tf_table_begin(fp, TF_FMT_TSV, "test", cols, 3, &t, err), TF_OK);
    rc = tf_table_numeric_rows(t, v, nrow, err);
    assert_int_equal(rc, TF_EIO);
    assert_string_equal(err, "write error");
    assert_int_equal(tf_table_close(t, rc, err), TF_EIO);
    fclose(fp);
    free(v);
}

/* A fill source over a table of rows, failing (with a message naming the
 * block) from row fail_from on when fail_from < nrow; it counts its calls. */
typedef struct {
    const double *v;
    size_t fail_from;
    int calls;
} source;

static int fill_rows(void *ctx, size_t from, size_t n, double *rows, char *err)
{
    source *s = ctx;

    assert_true(n >= 1 && n <= TF_TABLE_FILL_ROWS);
    __atomic_add_fetch(&s->calls, 1, __ATOMIC_RELAXED);
    if (from + n > s->fail_from)
        return tf_status_set(err, TF_ENUMERIC, "bad rows from %zu", from);
    memcpy(rows, s->v + 3 * from, 3 * n * sizeof *rows);
    return TF_OK;
}

/* Writes nrow rows through tf_table_numeric_fill into a new string; its
 * status into *rc. */
static char *fill_table_text(tf_format fmt, source *src, size_t nrow, int stream, int *rc,
                             char *err, size_t *len)
{
    char *buf = NULL;
    FILE *fp = open_memstream(&buf, len);
    tf_table *t = NULL;

    assert_non_null(fp);
    assert_int_equal(tf_table_begin(fp, fmt, "test", cols, 3, &t, err), TF_OK);
    *rc = tf_table_numeric_fill(t, nrow, fill_rows, src, stream, err);
    *rc = tf_table_close(t, *rc, err);
    assert_int_equal(fclose(fp), 0);
    return buf;
}

/* Rows that a fill function computes, streamed or not, are written exactly
 * as the same rows from a table, in every format and at every length. */
static void test_fill_matches_rows(void **state)
{
    static const tf_format fmts[] = {TF_FMT_TSV, TF_FMT_CSV, TF_FMT_TEXT, TF_FMT_JSON};
    size_t sizes[] = {1, TF_TABLE_FILL_ROWS + 1,
                      TF_TABLE_PARALLEL_ROWS + 3 * TF_TABLE_FILL_ROWS - 7};
    size_t nmax = sizes[2], i, f, k, stream;
    double *v = malloc(nmax * 3 * sizeof *v);

    (void)state;
    assert_non_null(v);
    for (i = 0; i < nmax * 3; i++)
        v[i] = i % 101 == 0 ? NAN : cos((double)i * 1.3) * pow(10.0, (double)(i % 41) - 20.0);
    for (f = 0; f < 4; f++)
        for (k = 0; k < 3; k++)
            for (stream = 0; stream < 2; stream++) {
                source src = {v, SIZE_MAX, 0};
                char err[TF_ERRLEN] = "";
                size_t la = 0, lb = 0;
                int rc;
                char *a = write_table(fmts[f], v, sizes[k], 1, &la);
                char *b = fill_table_text(fmts[f], &src, sizes[k], (int)stream, &rc, err, &lb);

                assert_int_equal(rc, TF_OK);
                assert_int_equal(la, lb);
                assert_memory_equal(a, b, la);
                assert_int_equal(src.calls,
                                 (int)((sizes[k] + TF_TABLE_FILL_ROWS - 1) / TF_TABLE_FILL_ROWS));
                free(a);
                free(b);
            }
    free(v);
}

/* A fill that fails: without stream nothing at all is written; streamed,
 * what was written is whole rows before the failure.  Either way the
 * status and message are the lowest failing block's, and nothing hangs. */
static void test_fill_failure(void **state)
{
    size_t nrow = TF_TABLE_PARALLEL_ROWS + 40 * TF_TABLE_FILL_ROWS, i, stream;
    size_t fail_block = 30, fail_from = fail_block * TF_TABLE_FILL_ROWS + 5;
    double *v = malloc(nrow * 3 * sizeof *v);

    (void)state;
    assert_non_null(v);
    for (i = 0; i < nrow * 3; i++)
        v[i] = 0.25 * (double)i;
    for (stream = 0; stream < 2; stream++) {
        source src = {v, fail_from, 0};
        char err[TF_ERRLEN] = "", want[64];
        size_t len = 0, lines = 0;
        int rc;
        char *out = fill_table_text(TF_FMT_TSV, &src, nrow, (int)stream, &rc, err, &len);

        snprintf(want, sizeof want, "bad rows from %zu", fail_block * TF_TABLE_FILL_ROWS);
        assert_int_equal(rc, TF_ENUMERIC);
        assert_string_equal(err, want);
        for (i = 0; i < len; i++)
            lines += out[i] == '\n';
        if (!stream) {
            assert_int_equal(len, 0);
        } else {
            /* the header and whole blocks before the failing one */
            assert_true(len > 0 && out[len - 1] == '\n');
            assert_true(lines >= 1 && (lines - 1) % TF_TABLE_FILL_ROWS == 0);
            assert_true(lines - 1 <= fail_block * TF_TABLE_FILL_ROWS);
        }
        free(out);
    }
    free(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_numeric_rows_match_row_path),
        cmocka_unit_test(test_numeric_rows_write_error),
        cmocka_unit_test(test_fill_matches_rows),
        cmocka_unit_test(test_fill_failure),
    };

    return cmocka_run_group_tests(tests, NULL, NULL);
}
