/* report.c: streamed tables in text, tsv, csv and json. */
#include "tfgen/report.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define TEXT_DIGITS 12
#define TEXT_WIDTH 19 /* "-1.23456789012e+300" */
#define MAX_NOTES 64
#define NOTE_LEN 400

struct tf_table {
    FILE *fp;
    tf_format fmt;
    const tf_column *cols;
    size_t ncol;
    size_t nrow;
    int header_done;
    char title[128];
    char notes[MAX_NOTES][NOTE_LEN];
    size_t nnote;
};

int tf_format_parse(const char *name, tf_format *fmt)
{
    static const char *names[] = {"text", "tsv", "csv", "json"};
    size_t i;

    for (i = 0; i < 4; i++)
        if (strcmp(name, names[i]) == 0) {
            *fmt = (tf_format)i;
            return TF_OK;
        }
    return TF_EINPUT;
}

int tf_report_num17(char *buf, double v)
{
    return snprintf(buf, 32, "%.17g", v);
}

static void json_string(FILE *fp, const char *s)
{
    putc('"', fp);
    for (; *s; s++) {
        unsigned char ch = (unsigned char)*s;

        if (ch == '"' || ch == '\\')
            fprintf(fp, "\\%c", ch);
        else if (ch < 0x20)
            fprintf(fp, "\\u%04x", ch);
        else
            putc(ch, fp);
    }
    putc('"', fp);
}

static void csv_string(FILE *fp, const char *s)
{
    if (strpbrk(s, ",\"\n\r") == NULL) {
        fputs(s, fp);
        return;
    }
    putc('"', fp);
    for (; *s; s++) {
        if (*s == '"')
            putc('"', fp);
        putc(*s, fp);
    }
    putc('"', fp);
}

static size_t text_width(const tf_column *c)
{
    size_t w = strlen(c->name);

    return w > TEXT_WIDTH ? w : TEXT_WIDTH;
}

static void write_header(tf_table *t)
{
    size_t i;
    char sep = t->fmt == TF_FMT_CSV ? ',' : '\t';

    t->header_done = 1;
    switch (t->fmt) {
    case TF_FMT_TEXT:
        fprintf(t->fp, "# %s\n", t->title);
        for (i = 0; i < t->nnote; i++)
            fprintf(t->fp, "# %s\n", t->notes[i]);
        for (i = 0; i < t->ncol; i++)
            fprintf(t->fp, "%s%*s", i ? " " : "# ",
                    (int)(text_width(&t->cols[i]) - (i ? 0 : 2)), t->cols[i].name);
        putc('\n', t->fp);
        break;
    case TF_FMT_TSV:
    case TF_FMT_CSV:
        for (i = 0; i < t->ncol; i++) {
            if (i)
                putc(sep, t->fp);
            fputs(t->cols[i].name, t->fp);
        }
        putc('\n', t->fp);
        break;
    case TF_FMT_JSON:
        fputs("{\"report\": ", t->fp);
        json_string(t->fp, t->title);
        fputs(", \"columns\": [", t->fp);
        for (i = 0; i < t->ncol; i++) {
            if (i)
                fputs(", ", t->fp);
            json_string(t->fp, t->cols[i].name);
        }
        fputs("], \"rows\": [", t->fp);
        break;
    }
}

int tf_table_begin(FILE *fp, tf_format fmt, const char *title, const tf_column *cols, size_t ncol,
                   tf_table **out, char *err)
{
    tf_table *t = calloc(1, sizeof *t);

    *out = NULL;
    if (t == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    t->fp = fp;
    t->fmt = fmt;
    t->cols = cols;
    t->ncol = ncol;
    snprintf(t->title, sizeof t->title, "%s", title);
    *out = t;
    return TF_OK;
}

int tf_table_note(tf_table *t, const char *fmt, ...)
{
    va_list ap;

    if (t->nnote == MAX_NOTES)
        return TF_EINPUT;
    va_start(ap, fmt);
    vsnprintf(t->notes[t->nnote], NOTE_LEN, fmt, ap);
    va_end(ap);
    /* A note written after the text header has gone out is a trailing comment. */
    if (t->header_done && t->fmt == TF_FMT_TEXT)
        fprintf(t->fp, "# %s\n", t->notes[t->nnote]);
    else
        t->nnote++;
    return TF_OK;
}

static int missing(const tf_cell *c)
{
    return c->null || isnan(c->num);
}

int tf_table_row(tf_table *t, const tf_cell *cells)
{
    char buf[64];
    size_t i;
    char sep = t->fmt == TF_FMT_CSV ? ',' : '\t';

    if (!t->header_done)
        write_header(t);
    if (t->fmt == TF_FMT_JSON)
        fputs(t->nrow ? ",\n  [" : "\n  [", t->fp);
    for (i = 0; i < t->ncol; i++) {
        const tf_cell *c = &cells[i];
        tf_coltype type = t->cols[i].type;

        switch (t->fmt) {
        case TF_FMT_TEXT:
            if (type == TF_COL_STR)
                snprintf(buf, sizeof buf, "%s", c->str);
            else if (type == TF_COL_INT)
                snprintf(buf, sizeof buf, "%ld", c->i);
            else if (missing(c))
                snprintf(buf, sizeof buf, "-");
            else
                snprintf(buf, sizeof buf, "%.*g", TEXT_DIGITS, c->num);
            fprintf(t->fp, "%s%*s", i ? " " : "", (int)text_width(&t->cols[i]), buf);
            break;
        case TF_FMT_TSV:
        case TF_FMT_CSV:
            if (i)
                putc(sep, t->fp);
            if (type == TF_COL_STR) {
                if (t->fmt == TF_FMT_CSV)
                    csv_string(t->fp, c->str);
                else
                    fputs(c->str, t->fp);
            } else if (type == TF_COL_INT) {
                fprintf(t->fp, "%ld", c->i);
            } else if (!missing(c)) {
                tf_report_num17(buf, c->num);
                fputs(buf, t->fp);
            }
            break;
        case TF_FMT_JSON:
            if (i)
                fputs(", ", t->fp);
            if (type == TF_COL_STR) {
                json_string(t->fp, c->str);
            } else if (type == TF_COL_INT) {
                fprintf(t->fp, "%ld", c->i);
            } else if (missing(c) || isinf(c->num)) {
                fputs("null", t->fp);
            } else {
                tf_report_num17(buf, c->num);
                fputs(buf, t->fp);
            }
            break;
        }
    }
    fputs(t->fmt == TF_FMT_JSON ? "]" : "\n", t->fp);
    t->nrow++;
    return ferror(t->fp) ? TF_EIO : TF_OK;
}

int tf_table_end(tf_table *t, char *err)
{
    size_t i;
    int bad;

    if (t == NULL)
        return TF_OK;
    if (!t->header_done)
        write_header(t);
    if (t->fmt == TF_FMT_JSON) {
        fputs(t->nrow ? "\n], \"notes\": [" : "], \"notes\": [", t->fp);
        for (i = 0; i < t->nnote; i++) {
            if (i)
                fputs(", ", t->fp);
            json_string(t->fp, t->notes[i]);
        }
        fputs("]}\n", t->fp);
    }
    bad = ferror(t->fp);
    free(t);
    if (bad)
        return tf_status_set(err, TF_EIO, "write error");
    return TF_OK;
}
