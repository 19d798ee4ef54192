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

/* MATLAB's default line colour order, yellow left out. */
static const char *const colours[] = {"#0072BD", "#D95319", "#77AC30", "#7E2F8E",
                                      "#4DBEEE", "#A2142F", "#000000"};

const char *tf_gp_colour(size_t k)
{
    return colours[k % (sizeof colours / sizeof colours[0])];
}

void tf_gp_terminal(FILE *fp, int width, int height, double pdf_w, double pdf_h, int font)
{
    int pdf_font = (font * 3 + 2) / 4;

    fprintf(fp, "set encoding utf8\n");
    fprintf(fp,
            "if (term eq \"pngcairo\") {\n"
            "    set terminal pngcairo enhanced size %d,%d font \"DejaVu Sans,%d\" "
            "linewidth 1.5\n"
            "    ext = \"png\"; fs = %d\n"
            "} else { if (term eq \"pdfcairo\") {\n"
            "    set terminal pdfcairo enhanced size %.2fin,%.2fin font \"DejaVu Sans,%d\" "
            "linewidth 1\n"
            "    ext = \"pdf\"; fs = %d\n"
            "} else { if (term eq \"svg\") {\n"
            "    set terminal svg enhanced size %d,%d font \"DejaVu Sans,%d\" linewidth 1.5 "
            "background \"white\"\n"
            "    ext = \"svg\"; fs = %d\n"
            "} else {\n"
            "    print base.\".gp: term must be pngcairo, pdfcairo or svg, not \".term\n"
            "    exit status 2\n"
            "} } }\n",
            width, height, font, font, pdf_w, pdf_h, pdf_font, pdf_font, width, height, font, font);
    fprintf(fp, "# fs: the font size in points; titles and notes are sized relative to it.\n");
    fprintf(fp, "set output base.\".\".ext\n\n");
}

void tf_gp_grid(FILE *fp, int minor_x)
{
    if (minor_x)
        fprintf(fp, "set mxtics 10\n"
                    "set grid xtics mxtics ytics lt 1 lc rgb \"#c0c0c0\" lw 0.7, "
                    "lt 1 lc rgb \"#e4e4e4\" lw 0.5\n");
    else
        fprintf(fp, "set grid xtics ytics lt 1 lc rgb \"#c0c0c0\" lw 0.7\n");
    fprintf(fp, "set border lw 1\n");
}

/* A step from {1, 2, 5} x 10^k (dB) or multiples of 90 (degrees) that
 * divides [lo, hi] into at most max_tics intervals. */
static double nice_step(double lo, double hi, int degrees, int max_tics)
{
    static const double base[] = {1.0, 2.0, 5.0};
    double span = hi - lo, s;
    int e, i;

    if (degrees) {
        for (s = 90.0; span / s > max_tics; s *= 2.0)
            ;
        return s;
    }
    for (e = -3; e < 10; e++)
        for (i = 0; i < 3; i++) {
            s = base[i] * pow(10.0, e);
            if (span / s <= max_tics)
                return s;
        }
    return pow(10.0, 10);
}

void tf_gp_axis(double lo, double hi, int degrees, double *a, double *b, double *step)
{
    if (!(hi > lo)) {
        lo -= degrees ? 90.0 : 10.0;
        hi += degrees ? 90.0 : 10.0;
    }
    *step = nice_step(lo, hi, degrees, 8);
    *a = floor(lo / *step) * *step;
    *b = ceil(hi / *step) * *step;
    /* Curves that touch the frame are hard to read: a step of air. */
    if (*b - hi < 0.02 * (*b - *a))
        *b += *step;
    if (lo - *a < 0.02 * (*b - *a))
        *a -= *step;
}

int tf_gp_fits(size_t chars, int font, int width, double frac)
{
    return TF_GP_CHAR_W * font * (double)chars <= frac * width;
}

size_t tf_gp_textlen(const char *s)
{
    size_t n = 0;

    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;

        if (c == '\\') {
            if (s[1] != '\0')
                s++;
            n++;
        } else if ((c == '_' || c == '^') && s[1] == '{') {
            s++;
        } else if (c != '}' && (c & 0xC0) != 0x80) {
            n++;
        }
    }
    return n;
}

/* A key column: the sample (samplen 3), the gaps around it and the text. */
#define KEY_COLUMN_EXTRA 7

/* Entries of fewer characters get the width of this many, so that short
 * names ("m1") are not crowded against the next entry's sample. */
#define KEY_MIN_TEXT 8

size_t tf_gp_key_rows(size_t n, size_t maxlen, double left, double right, int width, int font)
{
    double cw = TF_GP_CHAR_W * font / width;

    if (maxlen < KEY_MIN_TEXT)
        maxlen = KEY_MIN_TEXT;
    size_t cols = (size_t)((right - left) / (cw * (double)(maxlen + KEY_COLUMN_EXTRA)));

    if (cols < 1)
        cols = 1;
    return n == 0 ? 0 : (n + cols - 1) / cols;
}

void tf_gp_key_above(FILE *fp, size_t n, size_t maxlen, double left, double right, double top,
                     int width, int font)
{
    size_t rows = tf_gp_key_rows(n, maxlen, left, right, width, font);

    fprintf(fp,
            "set key at screen %.4f,%.4f left top vertical maxrows %zu Left reverse "
            "samplen 3 spacing 1 width %d nobox noopaque\n",
            left, top, rows ? rows : 1, maxlen < KEY_MIN_TEXT ? (int)(KEY_MIN_TEXT - maxlen) : 0);
}

/* The text length of a tag's label. */
static size_t tag_len(const tf_gp_tag *t)
{
    return tf_gp_textlen(t->text);
}

double tf_gp_tags_place(tf_gp_tag *t, size_t n, size_t *order, const char *unit, double dx,
                        double dy, double cw, double lh)
{
    double top = 0.0;
    size_t i, j, k, m = 0;

    /* The highest point first: it keeps the label of the points within a
     * character of it across. */
    for (i = 0; i < n; i++) {
        for (j = i; j > 0 && t[order[j - 1]].y < t[i].y; j--)
            order[j] = order[j - 1];
        order[j] = i;
    }
    for (i = 0; i < n; i++) {
        t[i].lx = t[i].ly = t[i].px; /* the span of px the label names, for now */
        t[i].shown = !t[i].drop;
        t[i].shared = 0;
    }
    for (i = 0; i < n; i++) {
        tf_gp_tag *a = &t[order[i]];

        for (k = 0; k < i && a->shown; k++) {
            tf_gp_tag *b = &t[order[k]];

            if (b->shown && !b->drop && fabs(a->x - b->x) < cw) {
                a->shown = 0;
                b->shared |= a->curve != b->curve;
                b->lx = fmin(b->lx, a->px);
                b->ly = fmax(b->ly, a->px);
            }
        }
    }
    for (i = 0; i < n; i++) {
        char a[24], b[24];

        snprintf(a, sizeof a, "%.4g", t[i].lx);
        snprintf(b, sizeof b, "%.4g", t[i].ly);
        if (strcmp(a, b) == 0)
            snprintf(t[i].text, sizeof t[i].text, "%s %.32s", a, unit);
        else
            snprintf(t[i].text, sizeof t[i].text, "%s–%s %.32s", a, b, unit);
    }
    /* Then the shown ones from the lowest up. */
    for (i = 0; i < n / 2; i++) {
        size_t s = order[i];

        order[i] = order[n - 1 - i];
        order[n - 1 - i] = s;
    }
    for (i = 0; i < n; i++)
        if (t[order[i]].shown)
            order[m++] = order[i];
    for (i = 0; i < m; i++) {
        tf_gp_tag *a = &t[order[i]];
        double w = cw * (double)tag_len(a);
        int clash = 1;

        /* Right of the point, or left of it where the panel ends. */
        a->lx = a->x + dx + w <= 1.0 ? a->x + dx : a->x - dx - w;
        a->ly = a->y + dy;
        a->moved = 0;
        while (clash) {
            clash = 0;
            for (k = 0; k < i && !clash; k++) {
                const tf_gp_tag *b = &t[order[k]];

                clash = a->lx < b->lx + cw * (double)tag_len(b) && b->lx < a->lx + w &&
                        fabs(a->ly - b->ly) < lh;
            }
            if (clash) {
                a->ly += lh;
                a->moved = 1;
            }
        }
        if (a->ly + 0.5 * lh > top)
            top = a->ly + 0.5 * lh;
    }
    return top;
}

int tf_gp_tags_drop(tf_gp_tag *t, size_t n)
{
    size_t i, low = n;

    for (i = 0; i < n; i++)
        if (t[i].shown && !t[i].drop && (low == n || t[i].y < t[low].y))
            low = i;
    if (low == n)
        return 0;
    t[low].drop = 1;
    return 1;
}

void tf_gp_tags_write(FILE *fp, const tf_gp_tag *t, size_t n, double cw, const char *indent)
{
    size_t i, id = 0;

    for (i = 0; i < n; i++) {
        const tf_gp_tag *a = &t[i];
        const char *colour = a->shared ? "#000000" : tf_gp_colour(a->curve);

        if (!a->shown || a->drop)
            continue;
        id++;
        fprintf(fp,
                "%sset label %zu \"%s\" at graph %.4f, graph %.4f left front tc rgb \"%s\" "
                "font sprintf(\",%%d\", fs - 2)\n",
                indent, id, a->text, a->lx, a->ly, colour);
        if (a->moved) {
            fprintf(fp, "%sset arrow %zu from ", indent, id);
            tf_gp_num(fp, a->px);
            fprintf(fp, ", ");
            tf_gp_num(fp, a->py);
            fprintf(fp, " to graph %.4f, graph %.4f nohead front lw 0.8 lc rgb \"%s\"\n",
                    a->lx < a->x ? a->lx + cw * (double)tag_len(a) + 0.3 * cw : a->lx - 0.3 * cw,
                    a->ly, colour);
        }
    }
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
