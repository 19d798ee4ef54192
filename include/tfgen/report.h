/* report.h: tables in the text, tsv, csv and json formats, streamed row by row. */
#ifndef TFGEN_REPORT_H
#define TFGEN_REPORT_H

#include <stdio.h>

typedef enum { TF_FMT_TEXT, TF_FMT_TSV, TF_FMT_CSV, TF_FMT_JSON } tf_format;

/* The type of a column; a numeric cell may also be missing (null). */
typedef enum { TF_COL_NUM, TF_COL_STR, TF_COL_INT } tf_coltype;

typedef struct {
    const char *name;
    tf_coltype type;
} tf_column;

/* One cell of a row: num for TF_COL_NUM (isnan(num) or null set: printed as
 * missing), str for TF_COL_STR, i for TF_COL_INT. */
typedef struct {
    double num;
    const char *str;
    long i;
    int null;
} tf_cell;

/*
 * The formats:
 *   text  '#' comment lines (title, notes, column names), then aligned columns
 *         with 12 significant digits: gnuplot reads it as it is;
 *   tsv   the column names on the first line, tab-separated, then the rows,
 *         numbers with 17 significant digits, missing cells empty;
 *   csv   the same with commas (RFC 4180 quoting of strings);
 *   json  {"report": title, "columns": [...], "rows": [[...], ...],
 *          "notes": [...]}, missing cells null.
 * Notes go to the text header and to json's "notes"; tsv and csv carry data only.
 */
typedef struct tf_table tf_table;

/* Starts a table on fp (not owned); *out is freed by tf_table_end. */
int tf_table_begin(FILE *fp, tf_format fmt, const char *title, const tf_column *cols, size_t ncol,
                   tf_table **out, char *err);

/* Adds a note (one line of text), before the first row for text output. */
int tf_table_note(tf_table *t, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Writes one row of ncol cells. */
int tf_table_row(tf_table *t, const tf_cell *cells);

/* Tables this long or longer are formatted on two threads by
 * tf_table_numeric_rows (tsv and csv): below it a thread costs more than
 * it saves. */
#define TF_TABLE_PARALLEL_ROWS 20000

/* Writes nrow rows of a table whose columns are all TF_COL_NUM, from v
 * (row-major: row i at v + i * ncol; NaN is a missing cell).  The output is
 * exactly what tf_table_row would write; in tsv and csv, long tables are
 * formatted on two threads, half a block each, and written in order.
 * TF_EIO ("write error") or TF_ENOMEM with a message in err. */
int tf_table_numeric_rows(tf_table *t, const double *v, size_t nrow, char *err);

/* The most rows a tf_table_fill_fn is asked for at once. */
#define TF_TABLE_FILL_ROWS 1024

/* Writes rows [from, from + n) (n <= TF_TABLE_FILL_ROWS) of a numeric table,
 * ncol numbers each, row-major, into rows; TF_OK, or an error with its
 * message in err.  Called from two threads at once, on different rows. */
typedef int (*tf_table_fill_fn)(void *ctx, size_t from, size_t n, double *rows, char *err);

/*
 * Writes nrow rows that fill computes, as tf_table_numeric_rows would write
 * them.  Every row is computed before the first is written, so that a
 * failed fill (its status and message: the failure at the lowest row)
 * leaves the table without rows; except with stream set, where a long tsv
 * or csv table is written while it is computed, holding a few blocks at a
 * time instead of the whole table: the caller sets stream only when output
 * written before a failure is withdrawn (outfile.h).  Either way fill runs
 * on two threads.
 */
int tf_table_numeric_fill(tf_table *t, size_t nrow, tf_table_fill_fn fill, void *ctx, int stream,
                          char *err);

/* Finishes the table, frees t, and reports a write error (TF_EIO) if any
 * write to fp failed.  t may be NULL. */
int tf_table_end(tf_table *t, char *err);

/* Ends t after its rows were written with status rc: TF_OK finishes it as
 * tf_table_end does; a failed row (TF_EIO, which tf_table_row returns
 * without a message) becomes "write error"; any other error keeps its code
 * and message.  A table that failed before its header went out writes
 * nothing more: no header, no notes.  Frees t either way. */
int tf_table_close(tf_table *t, int rc, char *err);

/* Parses "text", "tsv", "csv" or "json". */
int tf_format_parse(const char *name, tf_format *fmt);

/* Formats v with 17 significant digits ("%.17g" exactly) into buf (>= 32
 * bytes); returns the length.  Missing values are the caller's business. */
int tf_report_num17(char *buf, double v);

/* Formats v with the fewest significant digits (1 to 17) that read back
 * to the same double into buf (len bytes, 32 are enough): 0.005 and 0.1
 * as written, not 0.0050000000000000001; plain decimals from 1e-4 to 1e16
 * (100, not 1e+02), "%g"'s exponent form outside.  Returns the length
 * written. */
int tf_report_shortest(char *buf, size_t len, double v);

/* Formats v with the fewest significant digits (1 to 17) that read back
 * to the same double into buf (len bytes, 32 are enough): 0.005 and 0.1
 * as written, not 0.0050000000000000001; plain decimals from 1e-4 to 1e16
 * (100, not 1e+02), "%g"'s exponent form outside.  Returns the length
 * written. */
int tf_report_shortest(char *buf, size_t len, double v);

#endif
