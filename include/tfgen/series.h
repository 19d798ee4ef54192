/* series.h: two-column data files: signals (time, value) and spectra (frequency, PSD). */
#ifndef TFGEN_SERIES_H
#define TFGEN_SERIES_H

#include <stddef.h>

/*
 * A data file has two numeric columns a line, separated by tabs, spaces or
 * a comma (tsv, csv or whitespace); blank lines are skipped, and the first
 * non-blank line may be a header (it is one when its first field is not a
 * number and does not start with a digit, or a sign or '.' before one).
 * Numbers are read with strtod.  The rules of the kinds:
 *
 *   TF_SERIES_SIGNAL  time in s, value in the input's unit: finite values,
 *                     times strictly increasing (spacing may vary), at
 *                     least two samples;
 *   TF_SERIES_PSD     frequency in Hz, power spectral density in unit^2/Hz:
 *                     frequencies > 0 and strictly increasing, PSD > 0 (the
 *                     points are joined by straight lines on log-log axes,
 *                     which needs positive values), at least two points.
 *
 * Errors name the file and line: "floor.tsv:14: time 'x1' is not a number"
 * (TF_EPARSE for text that is not two numbers, TF_EINPUT for numbers that
 * break the rules), "cannot open 'f': <strerror>" (TF_EIO).
 */
typedef enum { TF_SERIES_SIGNAL, TF_SERIES_PSD } tf_series_kind;

/* A streaming reader: memory does not grow with the file's length. */
typedef struct tf_series_reader tf_series_reader;

/* Opens path for reading; name (may be NULL: path) is the file name used in
 * messages.  Close with tf_series_close. */
int tf_series_open(const char *path, const char *name, tf_series_kind kind, tf_series_reader **out,
                   char *err);

/* The same over a caller's buffer of len bytes, which must outlive the
 * reader (for tests and fuzzing). */
int tf_series_open_mem(const char *text, size_t len, const char *name, tf_series_kind kind,
                       tf_series_reader **out, char *err);

/* Closes a reader; NULL is a no-op. */
void tf_series_close(tf_series_reader *r);

/*
 * Reads up to cap rows into x[0..cap) and y[0..cap) (time and value, or
 * frequency and PSD); *got is the number read, 0 only at the end of the
 * file.  At the end it checks the count (at least two rows).  After an
 * error the reader must only be closed.
 */
int tf_series_next(tf_series_reader *r, double *x, double *y, size_t cap, size_t *got, char *err);

/* A whole file in memory.  Free with tf_series_free. */
typedef struct tf_series {
    size_t n;
    double *x, *y;
} tf_series;

/* The most rows tf_series_read holds (1.6 GB); stream longer files. */
#define TF_SERIES_MAX_ROWS 100000000u

/* Reads a whole file (path; name as in tf_series_open) into *out. */
int tf_series_read(const char *path, const char *name, tf_series_kind kind, tf_series **out,
                   char *err);

/* Parses a whole buffer into *out. */
int tf_series_parse(const char *text, size_t len, const char *name, tf_series_kind kind,
                    tf_series **out, char *err);

/* Frees a series; NULL is a no-op. */
void tf_series_free(tf_series *s);

#endif
