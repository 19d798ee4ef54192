/* gpscript.h: what every gnuplot figure writer shares: escaped text, exact numbers, file sets. */
#ifndef TFGEN_GPSCRIPT_H
#define TFGEN_GPSCRIPT_H

#include <stddef.h>
#include <stdio.h>

/* Writes s as the inside of a double-quoted gnuplot string in enhanced
 * text mode: the markup characters ^ _ @ & ~ { } are escaped (a doubled
 * backslash in the string is one backslash to the text), as are " and \. */
void tf_gp_text(FILE *fp, const char *s);

/* Writes v with 17 significant digits (exactly "%.17g"), or NaN, which
 * gnuplot reads as a missing point, when v is not finite. */
void tf_gp_num(FILE *fp, double v);

/* Writes a script's opening: a comment saying what it is, which tfgen
 * option wrote it from which model, how to render it and where the output
 * goes, then the default of the `term` variable (pngcairo). */
void tf_gp_preamble(FILE *fp, const char *base, const char *what, const char *option,
                    const char *source);

/* The curve colour of curve k, the same in every figure: MATLAB's default
 * line colour order with its yellow left out (too pale on white), cycled. */
const char *tf_gp_colour(size_t k);

/* Writes the terminal block every figure shares: the variable `term`
 * chooses pngcairo (width x height pixels), pdfcairo (pdf_w x pdf_h inches)
 * or svg, all in DejaVu Sans at `font` points (3/4 of it in the PDF, whose
 * page is smaller); `fs` holds that size for the script's relative fonts,
 * and the output is base.<png|pdf|svg> (the script's variable `base`). */
void tf_gp_terminal(FILE *fp, int width, int height, double pdf_w, double pdf_h, int font);

/* The grid and border of every panel: major lines, and minor ones on a log
 * x axis when minor_x is 1. */
void tf_gp_grid(FILE *fp, int minor_x);

/* An axis range [*a, *b] in steps *step that holds [lo, hi] with air at
 * both ends: steps of {1, 2, 5} x 10^k, or multiples of 90 when degrees is
 * 1, at most 8 of them (an empty span is widened by 10, or 90 degrees, on
 * either side). */
void tf_gp_axis(double lo, double hi, int degrees, double *a, double *b, double *step);

/*
 * Text extents for layout, measured on the cairo terminals with DejaVu
 * Sans: a character is about TF_GP_CHAR_W x the font size in points wide
 * and a line TF_GP_LINE_H x it high, in pixels of the PNG (the PDF's page
 * and font are in the same proportion).  A layout that keeps text apart
 * with these keeps it apart when rendered.
 */
#define TF_GP_CHAR_W 0.86
#define TF_GP_LINE_H 1.55

/* Whether a text of chars characters in font points fits in frac of a
 * canvas width pixels wide (TF_GP_CHAR_W): titles that would be cut at the
 * canvas's edges are written shorter. */
int tf_gp_fits(size_t chars, int font, int width, double frac);

/* The characters s shows: UTF-8 sequences count one, enhanced-text
 * markup (_{ ^{ } and backslash escapes) none. */
size_t tf_gp_textlen(const char *s);

/*
 * A legend above a panel, outside the data: n entries, the longest maxlen
 * characters, in columns of equal width across screen x from left to
 * right, as many as fit (gnuplot's own width estimate is below the one used
 * here), filled column by column.  tf_gp_key_rows returns the number of rows;
 * tf_gp_key_above writes the `set key` that puts them with their top at
 * screen y = top (a canvas of width pixels, font points).
 */
size_t tf_gp_key_rows(size_t n, size_t maxlen, double left, double right, int width, int font);
void tf_gp_key_above(FILE *fp, size_t n, size_t maxlen, double left, double right, double top,
                     int width, int font);

/*
 * Labels of marked points (resonance peaks) that never overlap:
 *  - a label is the point's px and unit ("19.38 rad/s", 4 digits); points
 *    less than one character apart across share one label, placed at the
 *    highest of them and naming the span of their px ("42.79-43.13
 *    rad/s"), in black when they belong to different curves;
 *  - each label starts at its point offset by (dx, dy), or by (-dx - its
 *    width, dy) where it would pass the panel's right edge;
 *  - taken from the lowest point up, a label whose box meets one already
 *    placed moves up one line at a time until it meets none (so stacked
 *    labels keep their points' vertical order) and gets a leader line.
 * Coordinates are graph units (0 to 1 across and up the panel); cw and lh
 * are a character's width and a line's height in them.  A caller that
 * cannot make room above for every label (tf_gp_tags_place returns the top)
 * leaves out the labels of the lowest points (tf_gp_tags_drop) until the
 * rest fit: their points stay marked.
 */
/* How far a panel's value axis may grow to make room above for labels: to
 * this many times its span (data keep two thirds of the panel). */
#define TF_GP_TAG_ROOM 1.5

typedef struct {
    double x, y;   /* the marked point, graph units */
    double px, py; /* the same point in the plot's first axes (the leader's end) */
    size_t curve;  /* the curve of the point: tf_gp_colour(curve) */
    int drop;      /* in: 1 leaves the point unlabelled (tf_gp_tags_drop) */
    char text[96]; /* out: the label */
    double lx, ly; /* out: the label's left end, at the middle of its line */
    int moved;     /* out: 1 when stacked away from its natural place */
    int shared;    /* out: 1 when it labels points of several curves */
    int shown;     /* out: 0 when another label stands for this point */
} tf_gp_tag;

/* Labels and places t[0..n) (see above) and returns the top of the highest
 * label, in graph units.  order (n entries) is scratch. */
double tf_gp_tags_place(tf_gp_tag *t, size_t n, size_t *order, const char *unit, double dx,
                        double dy, double cw, double lh);

/* Sets drop on the lowest point that has a label of its own; returns 0 when
 * no label is left to drop. */
int tf_gp_tags_drop(tf_gp_tag *t, size_t n);

/* Writes the placed labels (and leader lines) not dropped as
 * `set label` and `set arrow` commands, each line after indent, in font
 * fs - 2; the caller unsets them after its plot. */
void tf_gp_tags_write(FILE *fp, const tf_gp_tag *t, size_t n, double cw, const char *indent);

/*
 * The files of one figure run, in one directory: each is written to a
 * temporary name and all are renamed together by tf_gpfiles_commit, so a
 * failed run leaves none of them (and removes the directory if it made it).
 */
typedef struct tf_gpfiles tf_gpfiles;

/* Creates dir and its missing parents, as mkdir -p, and an empty file set. */
int tf_gpfiles_alloc(const char *dir, tf_gpfiles **out, char *err);

/* Opens dir/name for writing; *fp stays owned by the set. */
int tf_gpfiles_open(tf_gpfiles *fs, const char *name, FILE **fp, char *err);

/* The number of files opened so far. */
size_t tf_gpfiles_count(const tf_gpfiles *fs);

/* Renames every file to its final name and frees fs; on a write error the
 * files not yet renamed are removed.  Returns TF_OK or TF_EIO. */
int tf_gpfiles_commit(tf_gpfiles *fs, char *err);

/* Removes every file, the directory if tf_gpfiles_alloc made it (and it is
 * empty again, and the parents it made), and frees fs.  NULL is a no-op. */
void tf_gpfiles_abort(tf_gpfiles *fs);

#endif
