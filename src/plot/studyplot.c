/* studyplot.c: gnuplot scripts and data of the response functions and of the sweeps. */
#include "tfgen/studyplot.h"
#include "tfgen/quantity.h"
#include "tfgen/gpscript.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A script and its data in dir, renamed together when both are complete. */
static int open_pair(const char *dir, const char *base, tf_gpfiles **fs, FILE **gp, FILE **dat,
                     char *err)
{
    char name[256];
    int rc;

    if ((size_t)snprintf(name, sizeof name, "%s.dat", base) >= sizeof name)
        return tf_status_set(err, TF_EINPUT, "figure name too long: '%s'", base);
    if ((rc = tf_gpfiles_alloc(dir, fs, err)) != TF_OK)
        return rc;
    if ((rc = tf_gpfiles_open(*fs, name, dat, err)) == TF_OK) {
        snprintf(name, sizeof name, "%s.gp", base);
        rc = tf_gpfiles_open(*fs, name, gp, err);
    }
    if (rc != TF_OK) {
        tf_gpfiles_abort(*fs);
        *fs = NULL;
    }
    return rc;
}

/* Commits both files (rc == TF_OK) or removes both. */
static int close_pair(tf_gpfiles *fs, int rc, char *err)
{
    if (rc != TF_OK) {
        tf_gpfiles_abort(fs);
        return rc;
    }
    return tf_gpfiles_commit(fs, err);
}

/* The canvas, font and panel edges of both figures: those of the Bode
 * figure of --figures (figures.c), so that all the figures look alike. */
#define PLOT_W      1400
#define PLOT_H      1100
#define PLOT_FONT   14
#define PLOT_LEFT   0.11
#define PLOT_RIGHT  0.96
#define PLOT_KEYTOP 0.945 /* the legend's top, under the title */
#define PLOT_SPLIT  0.54  /* the upper panel's bottom */

/* Writes title, or where it would be cut at the canvas's edges (a long
 * mass name) its part before the first ", " or " against ": the rest is
 * in the axis labels and legends. */
static void fit_title(FILE *fp, const char *title)
{
    static const char *const cut[] = {", ", " against "};
    char part[600];
    size_t i;

    for (i = 0; i < 2 && !tf_gp_fits(tf_gp_textlen(title), PLOT_FONT + 2, PLOT_W, 0.94); i++) {
        const char *at = strstr(title, cut[i]);

        if (at != NULL && (size_t)(at - title) < sizeof part) {
            memcpy(part, title, (size_t)(at - title));
            part[at - title] = '\0';
            tf_gp_text(fp, part);
            return;
        }
    }
    tf_gp_text(fp, title);
}

/* The top of a script: how to render it, then the terminal from `term`,
 * the title, the shared style and margins. */
static void script_head(FILE *fp, const char *base, const char *what, const char *source,
                        const char *option, const char *title, int log_x)
{
    tf_gp_preamble(fp, base, what, option, source);
    fprintf(fp, "base = \"%s\"\n\n", base);
    tf_gp_terminal(fp, PLOT_W, PLOT_H, 7.5, 6.0, PLOT_FONT);
    fprintf(fp, "set multiplot title \"");
    fit_title(fp, title);
    fprintf(fp, "\" font sprintf(\",%%d\", fs + 2)\n");
    if (log_x)
        fprintf(fp, "set logscale x 10\n");
    tf_gp_grid(fp, log_x);
    fprintf(fp, "set lmargin at screen %.2f\nset rmargin at screen %.2f\n", PLOT_LEFT, PLOT_RIGHT);
}

/* The upper panel's legend (n entries, the longest maxlen characters) and
 * margins; returns the panel's top (screen). */
static double upper_panel(FILE *fp, size_t n, size_t maxlen)
{
    double line = TF_GP_LINE_H * PLOT_FONT / PLOT_H;
    double top =
        PLOT_KEYTOP -
        ((double)tf_gp_key_rows(n, maxlen, PLOT_LEFT, PLOT_RIGHT, PLOT_W, PLOT_FONT) + 0.6) * line;

    tf_gp_key_above(fp, n, maxlen, PLOT_LEFT, PLOT_RIGHT, PLOT_KEYTOP, PLOT_W, PLOT_FONT);
    fprintf(fp, "set tmargin at screen %.4f\nset bmargin at screen %.2f\n", top, PLOT_SPLIT);
    return top;
}

/* The lower panel's margins, under the upper one; no legend (the upper
 * panel's names its curves). */
static void lower_panel(FILE *fp)
{
    fprintf(fp, "unset key\nset tmargin at screen %.2f\nset bmargin at screen 0.09\n",
            PLOT_SPLIT - 0.04);
}

/* Writes a curve name as a data column name: spaces become '_'. */
static void column_name(FILE *fp, const char *name)
{
    for (; *name; name++)
        fputc(*name == ' ' ? '_' : *name, fp);
}

/* The range of the finite values among v[0..n) into [*lo, *hi]; returns 0
 * when there is none. */
static int finite_range(const double *v, size_t n, double *lo, double *hi)
{
    size_t i;
    int any = 0;

    for (i = 0; i < n; i++) {
        double x = v[i];

        if (!isfinite(x))
            continue;
        if (!any || x < *lo)
            *lo = x;
        if (!any || x > *hi)
            *hi = x;
        any = 1;
    }
    return any;
}

/* Writes the data of the response figure: index 0 the curves (freq_hz,
 * then mag and phase per curve), index 1 the peaks (f_hz, mag, curve
 * number). */
static void response_data(FILE *dat, const tf_studyplot_curves *c)
{
    size_t i, k, q;

    fprintf(dat, "# %s: freq_hz", c->base);
    for (k = 0; k < c->nval; k++) {
        fputc(' ', dat);
        column_name(dat, c->name[k]);
        fprintf(dat, "_mag ");
        column_name(dat, c->name[k]);
        fprintf(dat, "_phase_deg");
    }
    fputc('\n', dat);
    for (i = 0; i < c->nf; i++) {
        tf_gp_num(dat, c->f[i]);
        for (k = 0; k < c->nval; k++) {
            fputc(' ', dat);
            tf_gp_num(dat, c->mag[i * c->nval + k]);
            fputc(' ', dat);
            tf_gp_num(dat, c->phase[i * c->nval + k]);
        }
        fputc('\n', dat);
    }
    fprintf(dat, "\n\n# peaks: f_hz mag curve\n");
    for (k = 0; k < c->nval; k++)
        for (q = 0; q < c->npeak[k]; q++) {
            tf_gp_num(dat, c->peak[k][q].omega / (2.0 * M_PI));
            fputc(' ', dat);
            tf_gp_num(dat, pow(10.0, c->peak[k][q].mag_db / 20.0));
            fprintf(dat, " %zu\n", k + 1);
        }
    fprintf(dat, "NaN NaN 0\n"); /* keeps index 1 non-empty when there is no peak */
}

/* The magnitude axis [*a, *b] with tic step *step from the values' range
 * [mlo, mhi]: whole decades on a log axis, from 0 for a magnitude. */
static void magnitude_axis(const tf_studyplot_curves *c, double mlo, double mhi, double *a,
                           double *b, double *step)
{
    if (c->log_mag) {
        *a = pow(10.0, floor(log10(mlo)));
        *b = pow(10.0, ceil(log10(mhi)));
        if (!(*b > *a))
            *b = 10.0 * *a;
        *step = 10.0;
    } else {
        tf_gp_axis(mlo < 0.0 ? mlo : 0.0, mhi, 0, a, b, step);
        if (mlo >= 0.0 && *a < 0.0)
            *a = 0.0; /* a magnitude: the axis starts at 0 */
    }
}

/* Fills tag[] with the peaks of every curve, in curve order; returns how
 * many. */
static size_t peak_tags(const tf_studyplot_curves *c, tf_gp_tag *tag)
{
    size_t k, q, nl;

    for (k = 0, nl = 0; k < c->nval; k++)
        for (q = 0; q < c->npeak[k]; q++, nl++) {
            tag[nl].px = c->peak[k][q].omega / (2.0 * M_PI);
            tag[nl].py = pow(10.0, c->peak[k][q].mag_db / 20.0);
            tag[nl].curve = k;
            tag[nl].drop = 0;
        }
    return nl;
}

/* Places the peak labels (tf_gp_tags_place), raising the axis top *b by
 * one step while that stays within TF_GP_TAG_ROOM of the span, else
 * dropping labels, until they are inside. */
static void fit_tags(const tf_studyplot_curves *c, tf_gp_tag *tag, size_t nl, size_t *order,
                     double a, double *b, double step, double cw, double lh)
{
    double span = c->log_mag ? log(*b / a) : *b - a;
    size_t i;

    for (;;) {
        double lf0 = log(c->f[0]), lf1 = log(c->f[c->nf - 1]),
               nb = c->log_mag ? *b * 10.0 : *b + step;

        for (i = 0; i < nl; i++) {
            tag[i].x = lf1 > lf0 ? (log(tag[i].px) - lf0) / (lf1 - lf0) : 0.5;
            tag[i].y = c->log_mag ? log(tag[i].py / a) / log(*b / a) : (tag[i].py - a) / (*b - a);
        }
        if (tf_gp_tags_place(tag, nl, order, "Hz", 1.2 * cw, 0.9 * lh, cw, lh) <= 0.99)
            break;
        if ((c->log_mag ? log(nb / a) : nb - a) <= TF_GP_TAG_ROOM * span)
            *b = nb;
        else if (!tf_gp_tags_drop(tag, nl))
            break;
    }
}

/* Writes the plot command of the magnitude panel: one line per curve, then
 * the peaks' points when there are any. */
static void magnitude_plot(FILE *gp, const tf_studyplot_curves *c, size_t npk)
{
    size_t k;

    fprintf(gp, "plot ");
    for (k = 0; k < c->nval; k++) {
        fprintf(gp, "%sbase.\".dat\" index 0 using 1:%zu with lines lw 2 lc rgb \"%s\" title \"",
                k ? ", \\\n     " : "", 2 + 2 * k, tf_gp_colour(k));
        tf_gp_text(gp, c->name[k]);
        fprintf(gp, "\"");
    }
    if (npk)
        fprintf(gp, ", \\\n     base.\".dat\" index 1 using 1:2 with points pt 6 ps 1.6 lw 1.5 "
                    "lc rgb \"black\" title \"resonance peak\"");
    fprintf(gp, "\nunset label\nunset arrow\n%s\n# Phase, below, on the same frequency axis.\n",
            c->log_mag ? "unset logscale y" : "");
}

/* Writes the phase panel, below, over the phases' range [plo, phi]. */
static void phase_panel(FILE *gp, const tf_studyplot_curves *c, double plo, double phi)
{
    double a, b, step;
    size_t k;

    lower_panel(gp);
    tf_gp_axis(plo, phi, 1, &a, &b, &step);
    fprintf(gp,
            "set format x \"10^{%%T}\"\nset xlabel \"Frequency (Hz)\"\nset ylabel \"Phase (deg)\"\n"
            "set yrange [%.17g:%.17g]\nset ytics %.17g\nplot ",
            a + 0.0, b + 0.0, step);
    for (k = 0; k < c->nval; k++)
        fprintf(gp, "%sbase.\".dat\" index 0 using 1:%zu with lines lw 2 lc rgb \"%s\" notitle",
                k ? ", \\\n     " : "", 3 + 2 * k, tf_gp_colour(k));
    fprintf(gp, "\nunset multiplot\n");
}

/* Writes the response figure's script: the magnitude panel with its peak
 * labels above, the phase panel below; npk peaks, tag and order sized for
 * them. */
static void response_script(FILE *gp, const char *source, const tf_studyplot_curves *c, size_t npk,
                            const double range[4], tf_gp_tag *tag, size_t *order)
{
    size_t k, nl, maxlen;
    double a, b, step, top, cw, lh;

    script_head(gp, c->base, c->title, source, "--response --plot", c->title, 1);
    fprintf(gp, "set xrange [");
    tf_gp_num(gp, c->f[0]);
    fputc(':', gp);
    tf_gp_num(gp, c->f[c->nf - 1]);
    fprintf(gp, "]\nset xtics format \"10^{%%T}\"\n\n# Magnitude, above; the legend above it, "
                "outside the data.\nset format x \"\"\nunset xlabel\nset ylabel \"");
    tf_gp_text(gp, c->ylabel);
    fprintf(gp, "\"\n");
    maxlen = npk ? tf_gp_textlen("resonance peak") : 0;
    for (k = 0; k < c->nval; k++)
        if (tf_gp_textlen(c->name[k]) > maxlen)
            maxlen = tf_gp_textlen(c->name[k]);
    top = upper_panel(gp, c->nval + (npk > 0), maxlen);
    /* The peak labels as in the Bode figure (tf_gp_tags_place), font fs - 2;
     * the range grows until they are inside. */
    cw = TF_GP_CHAR_W * (PLOT_FONT - 2) / ((PLOT_RIGHT - PLOT_LEFT) * PLOT_W);
    lh = TF_GP_LINE_H * (PLOT_FONT - 2) / ((top - PLOT_SPLIT) * PLOT_H);
    magnitude_axis(c, range[0], range[1], &a, &b, &step);
    nl = peak_tags(c, tag);
    fit_tags(c, tag, nl, order, a, &b, step, cw, lh);
    fprintf(gp, "%sset yrange [%.17g:%.17g]\n", c->log_mag ? "set logscale y 10\n" : "", a, b);
    if (!c->log_mag)
        fprintf(gp, "set ytics %.17g\n", step);
    tf_gp_tags_write(gp, tag, nl, cw, "");
    magnitude_plot(gp, c, npk);
    phase_panel(gp, c, range[2], range[3]);
}

int tf_studyplot_response(const char *dir, const char *source, const tf_studyplot_curves *c,
                          char *err)
{
    tf_gpfiles *fs = NULL;
    FILE *gp, *dat;
    size_t k, npk = 0, *order = NULL;
    double range[4] = {0.0, 0.0, 0.0, 0.0}; /* magnitudes' low, high; phases' low, high */
    tf_gp_tag *tag = NULL;
    int rc;

    for (k = 0; k < c->nval; k++)
        npk += c->npeak[k];
    if (c->nf == 0 || c->nval == 0 ||
        !finite_range(c->mag, c->nf * c->nval, &range[0], &range[1]) ||
        !finite_range(c->phase, c->nf * c->nval, &range[2], &range[3]) ||
        (c->log_mag && !(range[0] > 0.0)))
        return tf_status_set(err, TF_ENODATA, "%s: no value to draw, no %s.gp written to %s",
                             c->title, c->base, dir);
    tag = malloc((npk ? npk : 1) * sizeof *tag);
    order = malloc((npk ? npk : 1) * sizeof *order);
    if (tag == NULL || order == NULL) {
        free(tag);
        free(order);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    if ((rc = open_pair(dir, c->base, &fs, &gp, &dat, err)) != TF_OK) {
        free(tag);
        free(order);
        return rc;
    }
    response_data(dat, c);
    response_script(gp, source, c, npk, range, tag, order);
    free(tag);
    free(order);
    return close_pair(
        fs, ferror(gp) || ferror(dat) ? tf_status_set(err, TF_EIO, "write error") : TF_OK, err);
}

/* The swept parameter in words into buf, with its unit when unit is 1:
 * "mass of seat (kg)", "stiffness k of link L (kgf/m)", "damping c of link
 * L (N s/m)". */
static void parameter_words(char *buf, size_t len, const tf_model *m, const char *spec, int unit)
{
    const char *dot = strrchr(spec, '.');
    int si = strcmp(m->units, "si") == 0;

    if (strncmp(spec, "mass.", 5) == 0) {
        snprintf(buf, len, "mass of %s%s", spec + 5, unit ? " (kg)" : "");
    } else if (strncmp(spec, "link.", 5) == 0 && dot != NULL && dot > spec + 5) {
        int k = dot[1] == 'k';

        snprintf(buf, len, "%s of link %.*s%s%s%s", k ? "stiffness k" : "damping c",
                 (int)(dot - (spec + 5)), spec + 5, unit ? " (" : "",
                 unit ? (k ? (si ? "N/m" : "kgf/m") : (si ? "N s/m" : "kgf s/m")) : "",
                 unit ? ")" : "");
    } else {
        snprintf(buf, len, "%s", spec);
    }
}

/* The sweep figure's air beyond the values: a fraction of the axis. */
#define SWEEP_AIR 0.03

/* Tics of a log axis from x0 to x1 (> 0) that label more than its decades:
 * 1, 2 and 5 times the powers of ten, or every digit where those give
 * fewer than three tics, or three tics inside one digit's interval;
 * gnuplot's own beyond 12 decades. */
static void log_tics(FILE *fp, double x0, double x1)
{
    static const double steps[2][9] = {{1, 2, 5}, {1, 2, 3, 4, 5, 6, 7, 8, 9}};
    static const size_t nsteps[2] = {3, 9};
    int e0 = (int)floor(log10(x0)), e1 = (int)ceil(log10(x1)), e, pass;
    size_t i, count = 0;

    if (e1 - e0 > 12)
        return;
    for (pass = 0; pass < 2; pass++) {
        count = 0;
        for (e = e0; e <= e1; e++)
            for (i = 0; i < nsteps[pass]; i++) {
                double v = steps[pass][i] * pow(10.0, e);

                count += v >= x0 && v <= x1;
            }
        if (count >= 3 || pass == 1)
            break;
    }
    if (count < 2) {
        /* Inside one digit's interval: the middle (the value of a sweep of
         * one) and points halfway to the ends, to 3 digits. */
        double mid = sqrt(x0 * x1), r = pow(x1 / x0, 0.25);

        fprintf(fp, "set xtics (%.3g, %.3g, %.3g)\nset mxtics 10\n", mid / r, mid, mid * r);
        return;
    }
    fprintf(fp, "set xtics (");
    for (e = e0, count = 0; e <= e1; e++)
        for (i = 0; i < nsteps[pass]; i++) {
            double v = steps[pass][i] * pow(10.0, e);

            if (v >= x0 && v <= x1)
                fprintf(fp, "%s%.6g", count++ ? ", " : "", v);
        }
    fprintf(fp, ")\nset mxtics 10\n");
}

/* Counts the rows of each output into rows[0..p) and the largest peak
 * number into *maxpeak; *ndrawn outputs have a row, the longest of their
 * names *maxlen characters. */
static void sweep_counts(const char *const *names, size_t p, const tf_sweep_row *row, size_t nrow,
                         size_t *rows, size_t *maxpeak, size_t *ndrawn, size_t *maxlen)
{
    size_t i, k;

    for (i = 0; i < nrow; i++) {
        if (row[i].peak > *maxpeak)
            *maxpeak = row[i].peak;
        if (row[i].output < p)
            rows[row[i].output]++;
    }
    for (k = 0; k < p; k++)
        if (rows[k]) {
            (*ndrawn)++;
            if (tf_gp_textlen(names[k]) > *maxlen)
                *maxlen = tf_gp_textlen(names[k]);
        }
}

/* Writes the sweep's data: one index per output; within it one block per
 * peak number (value, f_hz, mag_db), so that gnuplot joins a peak across
 * values. */
static void sweep_data(FILE *dat, const char *const *names, size_t p, const tf_sweep_row *row,
                       size_t nrow, size_t maxpeak, const size_t *rows)
{
    size_t i, j, k;

    for (k = 0; k < p; k++) {
        fprintf(dat, "%s# output %s: value f_hz mag_db, one block per peak number\n",
                k ? "\n\n" : "", names[k]);
        for (j = 1; j <= maxpeak; j++) {
            size_t inblock = 0;

            for (i = 0; i < nrow; i++) {
                if (row[i].output != k || row[i].peak != j)
                    continue;
                tf_gp_num(dat, row[i].value);
                fputc(' ', dat);
                tf_gp_num(dat, row[i].omega / (2.0 * M_PI));
                fputc(' ', dat);
                tf_gp_num(dat, row[i].mag_db);
                fputc('\n', dat);
                inblock++;
            }
            if (inblock)
                fputc('\n', dat);
        }
        if (rows[k] == 0)
            fprintf(dat, "NaN NaN NaN\n"); /* an output without peaks keeps its index */
    }
}

/* The x range [*x0, *x1] of the sweep figure: the values' ends with
 * SWEEP_AIR beyond them, and a range around a single value. */
static void sweep_xrange(const tf_sweep_opts *o, double *x0, double *x1)
{
    /* The values' ends, exactly; one value gets a range around it. */
    if (!(*x1 > *x0)) {
        *x0 = o->spec.log ? *x0 / 1.25 : *x0 - (*x0 != 0.0 ? 0.1 * fabs(*x0) : 1.0);
        *x1 = o->spec.log ? *x1 * 1.25 : *x1 + (*x1 != 0.0 ? 0.1 * fabs(*x1) : 1.0);
    }
    /* A little air beyond the first and last values, so that their points
     * are not cut by the frame. */
    if (o->spec.log) {
        double r = pow(*x1 / *x0, SWEEP_AIR);

        *x0 /= r;
        *x1 *= r;
    } else {
        double d = SWEEP_AIR * (*x1 - *x0);

        *x0 -= d;
        *x1 += d;
    }
}

/* Writes the two panels' plot commands: peak frequencies (pass 0) and, below
 * them, peak gains (pass 1), one line per output that has a row. */
static void sweep_panels(FILE *gp, const tf_model *m, const char *const *names, size_t p,
                         const tf_sweep_opts *o, const size_t *rows)
{
    char words[512];
    size_t k;
    int pass;

    for (pass = 0; pass < 2; pass++) {
        size_t drawn = 0;

        if (pass == 1) {
            fprintf(gp, "\n# Peak gains, below, against the same values.\n");
            lower_panel(gp);
            parameter_words(words, sizeof words, m, o->spec.name, 1);
            if (words[0] >= 'a' && words[0] <= 'z')
                words[0] = (char)(words[0] - 'a' + 'A');
            fprintf(gp, "set format x \"%%g\"\nset xlabel \"");
            tf_gp_text(gp, words);
            fprintf(gp, "\"\nset ylabel \"Peak gain (dB)\"\n");
        }
        fprintf(gp, "plot ");
        for (k = 0; k < p; k++) {
            if (rows[k] == 0)
                continue; /* no peak at any value: the table's note says so */
            fprintf(gp,
                    "%sbase.\".dat\" index %zu using 1:%d with linespoints lw 2 pt 7 ps 0.8 "
                    "lc rgb \"%s\" title \"",
                    drawn++ ? ", \\\n     " : "", k, pass ? 3 : 2, tf_gp_colour(k));
            tf_gp_text(gp, names[k]);
            fprintf(gp, "\"");
        }
        fputc('\n', gp);
    }
}

int tf_studyplot_sweep(const char *dir, const tf_model *m, const char *const *names, size_t p,
                       const tf_sweep_opts *o, const tf_sweep_row *row, size_t nrow, char *err)
{
    tf_gpfiles *fs = NULL;
    FILE *gp, *dat;
    size_t maxpeak = 0, maxlen = 0, ndrawn = 0, *rows = NULL;
    double x0 = o->spec.from, x1 = o->spec.to;
    char what[512], words[512], title[600];
    const char *qw = tf_quantity_word(o->quantity);
    int rc;

    /* Nothing to draw: no file, and the caller says why. */
    if (nrow == 0)
        return tf_status_set(err, TF_ENODATA,
                             "no output has a peak of its %s gain in range at any value: "
                             "nothing to draw, no sweep.gp written to %s",
                             qw, dir);
    if ((rows = calloc(p, sizeof *rows)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    sweep_counts(names, p, row, nrow, rows, &maxpeak, &ndrawn, &maxlen);
    if ((rc = open_pair(dir, "sweep", &fs, &gp, &dat, err)) != TF_OK) {
        free(rows);
        return rc;
    }
    sweep_data(dat, names, p, row, nrow, maxpeak, rows);
    snprintf(what, sizeof what, "resonance peaks against %s (%s spacing)", o->spec.name,
             o->spec.log ? "log" : "linear");
    parameter_words(words, sizeof words, m, o->spec.name, 0);
    snprintf(title, sizeof title, "Resonance peaks of the %s gain against the %s", qw, words);
    script_head(gp, "sweep", what, m->source, "--sweep --plot", title, o->spec.log);
    sweep_xrange(o, &x0, &x1);
    fprintf(gp, "set xrange [");
    tf_gp_num(gp, x0);
    fputc(':', gp);
    tf_gp_num(gp, x1);
    fprintf(gp, "]\nset offsets 0, 0, graph 0.05, graph 0.05\n");
    if (o->spec.log)
        log_tics(gp, x0, x1);
    fprintf(gp, "set xtics format \"%%g\"\n\n# Peak frequencies, above; the legend above them, "
                "outside the data.\nset format x \"\"\nunset xlabel\n"
                "set ylabel \"Peak frequency (Hz)\"\n");
    upper_panel(gp, ndrawn, maxlen);
    sweep_panels(gp, m, names, p, o, rows);
    fprintf(gp, "unset multiplot\n");
    free(rows);
    return close_pair(
        fs, ferror(gp) || ferror(dat) ? tf_status_set(err, TF_EIO, "write error") : TF_OK, err);
}

int tf_studyplot_responses(const char *dir, const tf_model *m, const tf_response_set *s, char *err)
{
    const tf_response_col *vc = s->col;
    const double complex *val = s->val;
    const double *ph = s->phase;
    size_t nval = s->nval, nf = s->nf;
    /* Plain text (the figure shows it as written): no markup to go raw. */
    static const char *const titles[TF_RESP_KINDS] = {
        "Apparent mass F/a", "Apparent mass of the body (force mass excluded)",
        "Driving-point mechanical impedance F/v",
        "Transmissibility (acceleration over that of the force mass)"};
    static const char *const ylabels[TF_RESP_KINDS] = {
        "Apparent mass |M| (kg)", "Apparent mass of the body (kg)", "Impedance |Z| (N s/m)",
        "Transmissibility |T|"};
    static const char *const legends[TF_RESP_KINDS] = {"apparent mass", "body apparent mass",
                                                       "impedance", ""};
    size_t c0 = 0, i, kk;
    int rc = TF_OK;

    while (c0 < nval && rc == TF_OK) {
        size_t cnt = 1, c;
        double *mag, *phase;
        const char **names;
        char base[TF_NAMELEN + 48], title[256], input[TF_NAMELEN + 32];
        tf_studyplot_curves sc;

        while (c0 + cnt < nval && vc[c0 + cnt].kind == vc[c0].kind)
            cnt++;
        mag = malloc(nf * cnt * sizeof *mag);
        phase = malloc(nf * cnt * sizeof *phase);
        names = malloc(cnt * sizeof *names);
        if (!mag || !phase || !names) {
            free(mag);
            free(phase);
            free(names);
            return tf_status_set(err, TF_ENOMEM, "out of memory");
        }
        for (i = 0; i < nf; i++)
            for (kk = 0; kk < cnt; kk++) {
                mag[i * cnt + kk] = cabs(val[i * nval + c0 + kk]);
                phase[i * cnt + kk] = ph[i * nval + c0 + kk];
            }
        for (c = 0; c < cnt; c++)
            names[c] = vc[c0 + c].kind == TF_RESP_TRANSMISSIBILITY ? vc[c0 + c].target
                                                                   : legends[vc[c0 + c].kind];
        /* A function's columns carry its stem; the transmissibilities'
         * name their targets too, and share one figure. */
        snprintf(base, sizeof base, "response_%s",
                 vc[c0].kind == TF_RESP_TRANSMISSIBILITY ? "transmissibility" : vc[c0].stem);
        /* A motion input has no force mass (motion ground: no mass at
         * all, m->force is TF_GROUND): the title names the input. */
        if (m->input == TF_INPUT_MOTION) {
            tf_model_input_name(m, input, sizeof input);
            snprintf(title, sizeof title, "%s, %s",
                     vc[c0].kind == TF_RESP_TRANSMISSIBILITY
                         ? "Transmissibility (acceleration over the input's)"
                         : titles[vc[c0].kind],
                     input);
        } else {
            snprintf(title, sizeof title, "%s, force at mass %s", titles[vc[c0].kind],
                     m->mass[m->force].name);
        }
        sc.base = base;
        sc.title = title;
        sc.ylabel = ylabels[vc[c0].kind];
        sc.log_mag = vc[c0].kind == TF_RESP_IMPEDANCE;
        sc.nval = cnt;
        sc.name = names;
        sc.f = s->f;
        sc.nf = nf;
        sc.mag = mag;
        sc.phase = phase;
        sc.peak = (const tf_peak *const *)(s->peak + c0);
        sc.npeak = s->npeak + c0;
        rc = tf_studyplot_response(dir, m->source, &sc, err);
        free(mag);
        free(phase);
        free(names);
        c0 += cnt;
    }
    return rc;
}
