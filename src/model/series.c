/* series.c: reading two-column signal and spectrum files, streamed line by line. */
#include "tfgen/series.h"
#include "tfgen/model.h"
#include "tfgen/status.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

struct tf_series_reader {
    tf_series_kind kind;
    FILE *fp;         /* NULL when reading from memory */
    const char *text; /* memory: the buffer, position and end */
    size_t pos, len;
    char name[256]; /* the file name in messages */
    char line[TF_MAX_LINE + 2];
    unsigned lineno; /* of the last line read */
    int seen_data;   /* a data row or the header has been read */
    size_t rows;     /* data rows so far */
    double last_x;   /* previous row's first column */
    int failed;
};

static const char *col_name(tf_series_kind kind, int col)
{
    if (kind == TF_SERIES_SIGNAL)
        return col == 0 ? "time" : "value";
    return col == 0 ? "frequency" : "PSD";
}

static int reader_new(const char *name, tf_series_kind kind, tf_series_reader **out, char *err)
{
    tf_series_reader *r = calloc(1, sizeof *r);

    *out = NULL;
    if (r == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    r->kind = kind;
    snprintf(r->name, sizeof r->name, "%s", name);
    *out = r;
    return TF_OK;
}

int tf_series_open(const char *path, const char *name, tf_series_kind kind, tf_series_reader **out,
                   char *err)
{
    FILE *fp = fopen(path, "rb");
    int rc;

    *out = NULL;
    if (fp == NULL)
        return tf_status_set(err, TF_EIO, "cannot open '%s': %s", path, strerror(errno));
    rc = reader_new(name != NULL ? name : path, kind, out, err);
    if (rc != TF_OK) {
        fclose(fp);
        return rc;
    }
    (*out)->fp = fp;
    return TF_OK;
}

int tf_series_open_mem(const char *text, size_t len, const char *name, tf_series_kind kind,
                       tf_series_reader **out, char *err)
{
    int rc = reader_new(name != NULL ? name : "(buffer)", kind, out, err);

    if (rc != TF_OK)
        return rc;
    (*out)->text = text;
    (*out)->len = len;
    return TF_OK;
}

void tf_series_close(tf_series_reader *r)
{
    if (r == NULL)
        return;
    if (r->fp != NULL)
        fclose(r->fp);
    free(r);
}

/* A control character no text file holds (tab, CR, FF and VT are blanks,
 * NUL has its own message): refused, as in a model, rather than quoted
 * raw to the terminal in a message (an escape sequence, say). */
static int is_control(int c)
{
    return (c > 0 && c < 0x20 && c != '\t' && c != '\r' && c != '\f' && c != '\v' && c != '\n') ||
           c == 0x7f;
}

static int control_byte(tf_series_reader *r, int c, size_t n, char *err)
{
    r->lineno++;
    return tf_status_set(err, TF_EPARSE, "%s:%u: not a text file (byte 0x%02x at column %zu)",
                         r->name, r->lineno, (unsigned)c, n + 1);
}

/* Reads the next line into r->line without its newline: 1 for a line, 0 at
 * the end, minus a status code (message in err) for a read error, or a line
 * longer than TF_MAX_LINE, a NUL or a control byte, which mean this is not a text data
 * file. */
static int next_line(tf_series_reader *r, char *err)
{
    size_t n = 0;

    if (r->fp != NULL) {
        int c;

        for (;;) {
            c = getc_unlocked(r->fp); /* one reader a stream: no locking per byte */
            if (c == EOF) {
                if (ferror(r->fp)) {
                    return -tf_status_set(err, TF_EIO, "%s: read error: %s", r->name,
                                          strerror(errno));
                }
                if (n == 0)
                    return 0;
                break;
            }
            if (c == '\n')
                break;
            if (c == '\0' || n >= TF_MAX_LINE) {
                r->lineno++;
                return -tf_status_set(err, TF_EPARSE, "%s:%u: %s", r->name, r->lineno,
                                      c == '\0' ? "NUL byte: not a text file" : "line too long");
            }
            if (is_control(c))
                return -control_byte(r, c, n, err);
            r->line[n++] = (char)c;
        }
    } else {
        if (r->pos >= r->len)
            return 0;
        while (r->pos < r->len && r->text[r->pos] != '\n') {
            char c = r->text[r->pos++];

            if (c == '\0' || n >= TF_MAX_LINE) {
                r->lineno++;
                return -tf_status_set(err, TF_EPARSE, "%s:%u: %s", r->name, r->lineno,
                                      c == '\0' ? "NUL byte: not a text file" : "line too long");
            }
            if (is_control((unsigned char)c))
                return -control_byte(r, (unsigned char)c, n, err);
            r->line[n++] = c;
        }
        if (r->pos < r->len)
            r->pos++; /* the newline */
    }
    if (n > 0 && r->line[n - 1] == '\r')
        n--;
    r->line[n] = '\0';
    r->lineno++;
    return 1;
}

static int is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

/* Splits s in place into fields separated by blanks or by one comma (with
 * blanks around it allowed): returns the count, 3 meaning three or more, or
 * -1 for an empty field ("1,,2", a leading or trailing comma). */
static int split(char *s, char **field)
{
    int n = 0;

    while (is_blank(*s))
        s++;
    if (*s == '\0')
        return 0;
    for (;;) {
        char *end;

        if (*s == ',')
            return -1;
        if (n == 3)
            return 3;
        field[n++] = s;
        while (*s != '\0' && *s != ',' && !is_blank(*s))
            s++;
        end = s;
        while (is_blank(*s))
            s++;
        if (*s == ',') {
            s++;
            while (is_blank(*s))
                s++;
            if (*s == '\0' || *s == ',')
                return -1;
        }
        *end = '\0';
        if (*s == '\0')
            return n;
    }
}

/* The powers of ten a double holds exactly: 10^22 is the largest. */
static const double exact_pow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                     1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                     1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/*
 * The common case of a data file's number, without strtod: a decimal
 * [-+]digits[.digits][e[-+]digits] whose digits, leading zeros left out,
 * form an integer m <= 2^53 and whose decimal exponent e is within +-22.
 * Then m and 10^|e| are exact doubles and one multiplication or division
 * rounds correctly, so the result is strtod's to the bit (Clinger's fast
 * path: W. D. Clinger, "How to read floating point numbers accurately",
 * PLDI 1990).  Returns 0, leaving the number to strtod, for anything else
 * (more digits, a larger exponent, inf, nan, hexadecimal, not a number).
 * A one-hour signal has 7.2 million numbers: strtod's general algorithm
 * was half of the time of --evaluate on it.
 */
static int number_fast(const char *s, double *v)
{
    const char *p = s;
    uint64_t m = 0;
    int neg = 0, ndig = 0, sig = 0, e10 = 0, ex = 0, eneg = 0, edig = 0;

    if (*p == '-' || *p == '+')
        neg = *p++ == '-';
    for (; *p >= '0' && *p <= '9'; p++, ndig++)
        if (m != 0 || *p != '0') {
            if (++sig > 19)
                return 0;
            m = 10 * m + (uint64_t)(*p - '0');
        }
    if (*p == '.')
        for (p++; *p >= '0' && *p <= '9'; p++, ndig++) {
            e10--;
            if (m != 0 || *p != '0') {
                if (++sig > 19)
                    return 0;
                m = 10 * m + (uint64_t)(*p - '0');
            }
        }
    if (ndig == 0)
        return 0;
    if (*p == 'e' || *p == 'E') {
        p++;
        if (*p == '-' || *p == '+')
            eneg = *p++ == '-';
        for (; *p >= '0' && *p <= '9' && edig < 4; p++, edig++)
            ex = 10 * ex + (*p - '0');
        if (edig == 0 || edig == 4)
            return 0;
        e10 += eneg ? -ex : ex;
    }
    if (*p != '\0' || m > (UINT64_C(1) << 53) || e10 < -22 || e10 > 22)
        return 0;
    *v = e10 < 0 ? (double)m / exact_pow10[-e10] : (double)m * exact_pow10[e10];
    if (neg)
        *v = -*v;
    return 1;
}

/* Parses one number; 1 on success. */
static int number(const char *s, double *v)
{
    char *end;

    if (number_fast(s, v))
        return 1;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == '\0';
}

/* Whether s begins as a decimal number does: a digit, or a sign or point
 * before one. */
static int starts_number(const char *s)
{
    if (*s == '+' || *s == '-')
        s++;
    if (*s == '.')
        s++;
    return *s >= '0' && *s <= '9';
}

/* The message for a file that ended with fewer than two rows. */
static int too_few(const tf_series_reader *r, char *err)
{
    const char *what = r->kind == TF_SERIES_SIGNAL ? (r->rows == 0 ? "samples" : "sample")
                                                   : (r->rows == 0 ? "points" : "point");

    if (r->lineno == 0)
        return tf_status_set(err, TF_EINPUT, "%s: empty file, no %s; at least two are needed",
                             r->name, what);
    return tf_status_set(err, TF_EINPUT, "%s:%u: %s %s; at least two are needed", r->name,
                         r->lineno, r->rows == 0 ? "no" : "only one", what);
}

/* Removes a UTF-8 byte-order mark from the first line: it would turn the
 * first row into a header (its first field no number) and drop a sample
 * unseen. */
static void strip_bom(tf_series_reader *r)
{
    if (r->lineno == 1 && (unsigned char)r->line[0] == 0xEF && (unsigned char)r->line[1] == 0xBB &&
        (unsigned char)r->line[2] == 0xBF)
        memmove(r->line, r->line + 3, strlen(r->line + 3) + 1);
}

/* Checks a data row of nf fields and reads its two numbers into v: finite,
 * above 0 for a spectrum, and after the previous row's first column. */
static int check_row(const tf_series_reader *r, char **field, int nf, double *v, char *err)
{
    int i;

    if (nf != 2) {
        return tf_status_set(err, TF_EPARSE, "%s:%u: expected 2 columns (%s, %s), found %s",
                             r->name, r->lineno, col_name(r->kind, 0), col_name(r->kind, 1),
                             nf < 0    ? "an empty field"
                             : nf == 1 ? "1"
                                       : "more");
    }
    for (i = 0; i < 2; i++) {
        if (!number(field[i], &v[i])) {
            return tf_status_set(err, TF_EPARSE, "%s:%u: %s '%.40s' is not a number", r->name,
                                 r->lineno, col_name(r->kind, i), field[i]);
        }
        if (!isfinite(v[i])) {
            return tf_status_set(err, TF_EINPUT, "%s:%u: %s '%.40s' is not finite", r->name,
                                 r->lineno, col_name(r->kind, i), field[i]);
        }
    }
    if (r->kind == TF_SERIES_PSD) {
        if (!(v[0] > 0.0)) {
            return tf_status_set(err, TF_EINPUT, "%s:%u: frequency %.17g Hz is not above 0",
                                 r->name, r->lineno, v[0]);
        }
        if (!(v[1] > 0.0)) {
            return tf_status_set(err, TF_EINPUT,
                                 "%s:%u: PSD %.17g is not above 0 (points are joined on "
                                 "log-log axes; leave a band out instead of giving it 0)",
                                 r->name, r->lineno, v[1]);
        }
    }
    if (r->rows > 0 && !(v[0] > r->last_x)) {
        return tf_status_set(err, TF_EINPUT, "%s:%u: %s %.17g %s is not after the previous %.17g",
                             r->name, r->lineno, col_name(r->kind, 0), v[0],
                             r->kind == TF_SERIES_SIGNAL ? "s" : "Hz", r->last_x);
    }
    return TF_OK;
}

int tf_series_next(tf_series_reader *r, double *x, double *y, size_t cap, size_t *got, char *err)
{
    size_t k = 0;
    int code = TF_OK;

    *got = 0;
    if (r->failed)
        return tf_status_set(err, TF_EINPUT, "%s: reader used after an error", r->name);
    while (k < cap) {
        char *field[3];
        double v[2];
        int nf, rc = next_line(r, err);

        if (rc < 0) {
            code = -rc;
            goto fail;
        }
        if (rc == 0) {
            if (k == 0 && r->rows < 2) {
                code = too_few(r, err);
                goto fail;
            }
            break;
        }
        strip_bom(r);
        nf = split(r->line, field);
        if (nf == 0)
            continue; /* blank */
        if (!r->seen_data) {
            r->seen_data = 1;
            /* The header: a first field that is no number and does not
             * start like one; "1.0x 2" is a first sample mistyped, which
             * check_row refuses, not a header to drop it with.  A line
             * with an empty field (nf < 0: ",,") has no field[0] to look
             * at: check_row refuses it. */
            if (nf > 0 && !number(field[0], &v[0]) && !starts_number(field[0]))
                continue;
        }
        if ((code = check_row(r, field, nf, v, err)) != TF_OK)
            goto fail;
        r->last_x = v[0];
        r->rows++;
        x[k] = v[0];
        y[k] = v[1];
        k++;
    }
    *got = k;
    return TF_OK;
fail:
    r->failed = 1;
    return code;
}

void tf_series_free(tf_series *s)
{
    if (s == NULL)
        return;
    free(s->x);
    free(s->y);
    free(s);
}

static int read_all(tf_series_reader *r, tf_series **out, char *err)
{
    tf_series *s = calloc(1, sizeof *s);
    size_t cap = 0, got;
    int rc = TF_OK;

    *out = NULL;
    if (s == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (;;) {
        if (s->n == cap) {
            size_t nc = cap == 0 ? 4096 : 2 * cap;
            double *nx, *ny;

            if (nc > TF_SERIES_MAX_ROWS)
                nc = TF_SERIES_MAX_ROWS;
            if (nc == cap) {
                rc = tf_status_set(err, TF_EINPUT, "%s: more than %u rows", r->name,
                                   TF_SERIES_MAX_ROWS);
                goto done;
            }
            nx = realloc(s->x, nc * sizeof *nx);
            if (nx != NULL)
                s->x = nx;
            ny = realloc(s->y, nc * sizeof *ny);
            if (ny != NULL)
                s->y = ny;
            if (nx == NULL || ny == NULL) {
                rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu rows", nc);
                goto done;
            }
            cap = nc;
        }
        rc = tf_series_next(r, s->x + s->n, s->y + s->n, cap - s->n, &got, err);
        if (rc != TF_OK)
            goto done;
        if (got == 0)
            break;
        s->n += got;
    }
    *out = s;
    s = NULL;
done:
    tf_series_free(s);
    return rc;
}

int tf_series_read(const char *path, const char *name, tf_series_kind kind, tf_series **out,
                   char *err)
{
    tf_series_reader *r = NULL;
    int rc = tf_series_open(path, name, kind, &r, err);

    *out = NULL;
    if (rc != TF_OK)
        return rc;
    rc = read_all(r, out, err);
    tf_series_close(r);
    return rc;
}

int tf_series_parse(const char *text, size_t len, const char *name, tf_series_kind kind,
                    tf_series **out, char *err)
{
    tf_series_reader *r = NULL;
    int rc = tf_series_open_mem(text, len, name, kind, &r, err);

    *out = NULL;
    if (rc != TF_OK)
        return rc;
    rc = read_all(r, out, err);
    tf_series_close(r);
    return rc;
}
