/* figures.c: gnuplot scripts and data: the Bode plot (Figure 20), the typeset TFs (21-23). */
#define _POSIX_C_SOURCE 200809L
#include "tfgen/figures.h"
#include "tfgen/gpscript.h"
#include "tfgen/quantity.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Terms of a polynomial per typeset line: about 100 characters, which
 * fits the width of the figure at its font size. */
#define TERMS_PER_LINE 6

/* Coefficient digits where the paper prints none: MATLAB's short format. */
#define DEFAULT_DIGITS 4

/* Curve colours: MATLAB's default line colour order, yellow left out
 * (too pale on white), cycled beyond seven outputs. */
static const char *const colours[] = {"#0072BD", "#D95319", "#77AC30", "#7E2F8E",
                                      "#4DBEEE", "#A2142F", "#000000"};
#define NCOLOURS (sizeof colours / sizeof colours[0])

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

static void axis_range(double lo, double hi, int degrees, double *a, double *b, double *step)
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

/* The mass number (1-based index) and the name of output k. */
static const char *out_name(const tf_model *m, const tf_ss *ss, size_t k)
{
    return m->mass[ss->output[k]].name;
}

/* The unit of a response per force in gnuplot's enhanced text. */
static const char *quantity_unit(tf_quantity q)
{
    return q == TF_DISP ? "m/N" : q == TF_VEL ? "m s^{-1}/N" : "m s^{-2}/N";
}

/* The top of every script: what it is, how to render it, the terminal. */
static void script_head(FILE *fp, const char *base, const char *what, const tf_model *m, int width,
                        int height, double pdf_w, double pdf_h, int font, const char *vars)
{
    tf_gp_preamble(fp, base, what, "--figures", m->source);
    fprintf(fp, "%sbase = \"%s\"\n", vars, base);
    if (*vars)
        fprintf(fp, "if (printed) base = base.\"_printed\"\n");
    fputc('\n', fp);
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
            width, height, font, font, pdf_w, pdf_h, (font * 3 + 2) / 4, (font * 3 + 2) / 4, width,
            height, font, font);
    fprintf(fp, "# fs: the font size in points; titles and notes are sized relative to it.\n");
    fprintf(fp, "set output base.\".\".ext\n\n");
}

static void bode_plot_cmd(FILE *fp, const tf_model *m, const tf_ss *ss, int phase, int with_printed,
                          const int *figure)
{
    size_t k, p = ss->p;

    fprintf(fp, "    plot ");
    for (k = 0; k < p; k++) {
        fprintf(fp, "%s\"fig20_bode.dat\" using 1:%zu with lines lw 2 lc rgb \"%s\" title \"",
                k ? ", \\\n         " : "", 2 + 2 * k + (size_t)phase, colours[k % NCOLOURS]);
        tf_gp_text(fp, out_name(m, ss, k));
        fprintf(fp, " (z_{%zu})\"", ss->output[k] + 1);
    }
    if (with_printed)
        for (k = 0; k < p; k++) {
            if (figure[k] == 0)
                continue;
            fprintf(fp,
                    ", \\\n         \"fig20_printed.dat\" using 1:%zu with lines lw 1.5 dt 2 "
                    "lc rgb \"%s\" title \"",
                    2 + 2 * k + (size_t)phase, colours[k % NCOLOURS]);
            tf_gp_text(fp, out_name(m, ss, k));
            fprintf(fp, ", printed (Fig. %d)\"", figure[k]);
        }
    if (!phase) {
        fprintf(fp, ", \\\n         \"fig20_peaks.dat\" using 1:2 with points pt 6 ps 1.6 lw 1.5 "
                    "lc rgb \"black\" title \"resonance peak\"");
        fprintf(fp, ", \\\n         \"fig20_peaks.dat\" using 1:2:(sprintf(\"%%.4g rad/s\", $1)) "
                    "with labels left offset 1.2,0.9 font sprintf(\",%%d\", fs - 2) notitle");
    }
    fprintf(fp, "\n");
}

/* fig20_printed.dat: the printed forms on the grid of fig20_bode.dat. */
static int write_printed_data(tf_gpfiles *fs, const tf_model *m, const tf_ss *ss,
                              const tf_figures_data *d, char *err)
{
    size_t p = ss->p, i, k;
    FILE *fp;
    int rc;

    if ((rc = tf_gpfiles_open(fs, "fig20_printed.dat", &fp, err)) != TF_OK)
        return rc;
    fprintf(fp, "# fig20_printed.dat: tfgen --figures; the transfer functions as the paper "
                "prints their coefficients (data/paper-coefficients.tsv), evaluated on the "
                "grid of fig20_bode.dat\n# w_rad_s");
    for (k = 0; k < p; k++)
        fprintf(fp, " %s_mag_db %s_phase_deg", out_name(m, ss, k), out_name(m, ss, k));
    fprintf(fp, "\n# (NaN: no printed form for that output)\n");
    for (i = 0; i < d->nw; i++) {
        tf_gp_num(fp, d->w[i]);
        for (k = 0; k < p; k++) {
            const double *v = d->printed + i * 2 * p + 2 * k;

            fputc(' ', fp);
            if (d->figure[k] == 0 || isnan(v[0])) {
                fputs("NaN NaN", fp);
                continue;
            }
            tf_gp_num(fp, v[0]);
            fputc(' ', fp);
            tf_gp_num(fp, v[1]);
        }
        fputc('\n', fp);
    }
    return TF_OK;
}

/* fig20_bode.dat, fig20_peaks.dat and (with printed forms) fig20_printed.dat. */
static int write_bode_data(tf_gpfiles *fs, const tf_model *m, const tf_ss *ss,
                           const tf_figures_data *d, char *err)
{
    size_t p = ss->p, i, k;
    FILE *fp;
    int rc;

    if ((rc = tf_gpfiles_open(fs, "fig20_bode.dat", &fp, err)) != TF_OK)
        return rc;
    fprintf(fp, "# fig20_bode.dat: tfgen --figures; model %s; %s response to the force at '%s'\n",
            m->source, tf_quantity_word(d->quantity), m->mass[m->force].name);
    fprintf(
        fp,
        "# %zu frequencies (%zu log-spaced plus detail around the poles and zeros); gain in dB re "
        "1 %s, phase in degrees\n# w_rad_s",
        d->nw, d->points, tf_quantity_per_force(d->quantity));
    for (k = 0; k < p; k++)
        fprintf(fp, " %s_mag_db %s_phase_deg", out_name(m, ss, k), out_name(m, ss, k));
    fputc('\n', fp);
    for (i = 0; i < d->nw; i++) {
        tf_gp_num(fp, d->w[i]);
        for (k = 0; k < 2 * p; k++) {
            fputc(' ', fp);
            tf_gp_num(fp, d->bode[i * 2 * p + k]);
        }
        fputc('\n', fp);
    }
    /* The peaks, refined as --peaks does. */
    if ((rc = tf_gpfiles_open(fs, "fig20_peaks.dat", &fp, err)) != TF_OK)
        return rc;
    fprintf(fp, "# fig20_peaks.dat: tfgen --figures; the resonance peaks of fig20_bode.dat "
                "(tfgen --peaks)\n# w_rad_s mag_db output f_hz\n");
    for (k = 0; k < p; k++)
        for (i = 0; i < d->npeak[k]; i++) {
            tf_gp_num(fp, d->peak[k][i].omega);
            fputc(' ', fp);
            tf_gp_num(fp, d->peak[k][i].mag_db);
            fprintf(fp, " %s ", out_name(m, ss, k));
            tf_gp_num(fp, d->peak[k][i].omega / (2.0 * M_PI));
            fputc('\n', fp);
        }
    return d->printed != NULL ? write_printed_data(fs, m, ss, d, err) : TF_OK;
}

/* fig20_bode.gp: gain above phase, the printed forms dashed when asked for. */
static int write_bode_script(tf_gpfiles *fs, const tf_model *m, const tf_ss *ss,
                             const tf_figures_data *d, char *err)
{
    size_t p = ss->p, i, k;
    double mlo = HUGE_VAL, mhi = -HUGE_VAL, plo = HUGE_VAL, phi = -HUGE_VAL, a, b, step;
    FILE *fp;
    int rc;

    for (i = 0; i < d->nw; i++)
        for (k = 0; k < p; k++) {
            mlo = fmin(mlo, d->bode[i * 2 * p + 2 * k]);
            mhi = fmax(mhi, d->bode[i * 2 * p + 2 * k]);
            plo = fmin(plo, d->bode[i * 2 * p + 2 * k + 1]);
            phi = fmax(phi, d->bode[i * 2 * p + 2 * k + 1]);
        }
    if ((rc = tf_gpfiles_open(fs, "fig20_bode.gp", &fp, err)) != TF_OK)
        return rc;
    script_head(fp, "fig20_bode", "Bode plot of the outputs (the paper's Figure 20)", m, 1400, 1100,
                7.5, 6.0, 14,
                d->printed ? "if (!exists(\"printed\")) printed = 0   # 1: overlay the printed "
                             "transfer functions, dashed (output fig20_bode_printed.*)\n"
                           : "if (!exists(\"printed\")) printed = 0   # (no printed forms for "
                             "this model's outputs)\n");
    fprintf(fp, "set multiplot title \"Bode Diagram: %s of ", tf_quantity_word(d->quantity));
    for (k = 0; k < p; k++) {
        fprintf(fp, "%s", k == 0 ? "" : k + 1 == p ? " and " : ", ");
        tf_gp_text(fp, out_name(m, ss, k));
    }
    fprintf(fp, " per unit force at the ");
    tf_gp_text(fp, m->mass[m->force].name);
    fprintf(fp, "\" font sprintf(\",%%d\", fs + 2)\n");
    fprintf(fp, "set logscale x 10\nset xrange [");
    tf_gp_num(fp, d->wmin);
    fputc(':', fp);
    tf_gp_num(fp, d->wmax);
    fprintf(fp, "]\nset mxtics 10\nset xtics format \"10^{%%L}\"\n"
                "set grid xtics mxtics ytics lt 1 lc rgb \"#c0c0c0\" lw 0.7, "
                "lt 1 lc rgb \"#e4e4e4\" lw 0.5\n"
                "set border lw 1\nset lmargin at screen 0.11\nset rmargin at screen 0.96\n\n");
    axis_range(mlo, mhi, 0, &a, &b, &step);
    fprintf(fp,
            "# Magnitude, above.\nset tmargin at screen 0.91\nset bmargin at screen 0.54\n"
            "set format x \"\"\nunset xlabel\nset ylabel \"Magnitude (dB re 1 %s)\"\n"
            "set yrange [%.17g:%.17g]\nset ytics %.17g\n"
            "set key bottom left box opaque samplen 3 spacing 1.2\n",
            quantity_unit(d->quantity), a + 0.0, b + 0.0, step);
    fprintf(fp, "if (printed) {\n");
    bode_plot_cmd(fp, m, ss, 0, 1, d->figure);
    fprintf(fp, "} else {\n");
    bode_plot_cmd(fp, m, ss, 0, 0, d->figure);
    fprintf(fp, "}\n\n");
    axis_range(plo, phi, 1, &a, &b, &step);
    fprintf(fp,
            "# Phase, below, on the same frequency axis.\nset tmargin at screen 0.50\n"
            "set bmargin at screen 0.09\nset format x \"10^{%%L}\"\n"
            "set xlabel \"Frequency (rad/s)\"\nset ylabel \"Phase (deg)\"\n"
            "set yrange [%.17g:%.17g]\nset ytics %.17g\nunset key\n",
            a + 0.0, b + 0.0, step);
    fprintf(fp, "if (printed) {\n");
    bode_plot_cmd(fp, m, ss, 1, 1, d->figure);
    fprintf(fp, "} else {\n");
    bode_plot_cmd(fp, m, ss, 1, 0, d->figure);
    fprintf(fp, "}\nunset multiplot\n");
    return TF_OK;
}

/* The significant digits of a printed number: value / unit has that many. */
static int printed_digits(const tf_paper_coef *c)
{
    double r = fabs(c->printed) / c->unit;

    return r >= 1.0 ? (int)floor(log10(r) + 1e-9) + 1 : 1;
}

/* The paper's digits for output name's coefficient (den, power), or 0. */
static int paper_digits(const tf_paper *pp, const char *name, int den, size_t power)
{
    size_t i;

    if (pp == NULL)
        return 0;
    for (i = 0; i < pp->n; i++) {
        const tf_paper_coef *c = &pp->row[i];

        if (c->den == den && c->power == power && strcmp(c->output, name) == 0)
            return printed_digits(c);
    }
    return 0;
}

/* Formats coefficient |v| for enhanced text with `digits` significant
 * digits, trailing zeros kept (5.96e14 at the paper's two digits is
 * "6.0×10^{14}"): plain decimals for 1e-3 <= |v| < 1e5 as the paper and
 * MATLAB print them (0.067, 1148, 17250), a×10^{n} outside. */
static void gp_coef(double v, int digits, char *buf, size_t len)
{
    char t[64], *e;
    int ex;
    double r;

    snprintf(t, sizeof t, "%.*e", digits - 1, fabs(v));
    r = strtod(t, NULL);
    e = strchr(t, 'e');
    ex = atoi(e + 1);
    if (ex >= -3 && ex < 5) {
        snprintf(buf, len, "%.*f", digits - 1 - ex > 0 ? digits - 1 - ex : 0, r);
        return;
    }
    *e = '\0';
    snprintf(buf, len, "%s×10^{%d}", t, ex);
}

/* Writes the nonzero terms of coef[0..deg] (output name, part den) as
 * labels of TERMS_PER_LINE terms, centred at x, the first at height y0 and
 * each next one dy lower (screen coordinates); returns the line count. */
static size_t typeset_poly(FILE *fp, const double *coef, size_t deg, const tf_paper *pp,
                           const char *name, int den, double x, double y0, double dy)
{
    size_t i, terms = 0, line = 0;

    for (i = 0; i <= deg; i++) {
        size_t power = deg - i, col = terms % TERMS_PER_LINE;
        int digits = paper_digits(pp, name, den, power), neg = coef[i] < 0.0;
        char c[128];

        if (coef[i] == 0.0)
            continue;
        if (col == 0)
            fprintf(fp, "set label \"%s", terms == 0 ? (neg ? "−" : "") : (neg ? "− " : "+ "));
        else
            fprintf(fp, "%s", neg ? " − " : " + ");
        gp_coef(coef[i], digits ? digits : DEFAULT_DIGITS, c, sizeof c);
        /* A coefficient of exactly 1 before a power of s is not written. */
        if (!(strcmp(c, "1") == 0 && power > 0 && fabs(coef[i]) == 1.0))
            fprintf(fp, "%s%s", c, power > 0 ? " " : "");
        if (power == 1)
            fprintf(fp, "s");
        else if (power > 1)
            fprintf(fp, "s^{%zu}", power);
        if (++terms % TERMS_PER_LINE == 0)
            fprintf(fp, "\" at screen %.4f,%.4f center\n", x, y0 - (double)line++ * dy);
    }
    if (terms % TERMS_PER_LINE != 0)
        fprintf(fp, "\" at screen %.4f,%.4f center\n", x, y0 - (double)line++ * dy);
    if (terms == 0)
        fprintf(fp, "set label \"0\" at screen %.4f,%.4f center\n", x, y0 - (double)line++ * dy);
    return line;
}

static size_t count_lines(const double *coef, size_t deg)
{
    size_t i, terms = 0;

    for (i = 0; i <= deg; i++)
        terms += coef[i] != 0.0;
    return terms ? (terms + TERMS_PER_LINE - 1) / TERMS_PER_LINE : 1;
}

static int write_tf(tf_gpfiles *fs, const tf_model *m, const tf_ss *ss, const tf_figures_data *d,
                    size_t k, int fig, char *err)
{
    const char *name = out_name(m, ss, k);
    size_t nz = d->nzero[k], n = d->n, nl_num, nl_den, lowest;
    const double *num = d->num[k], *den = d->den;
    double dy, ybar, xc = 0.56;
    char base[TF_NAMELEN + 16], fname[TF_NAMELEN + 20];
    FILE *fp;
    int rc;

    snprintf(base, sizeof base, "fig%d_%s_tf", fig, name);
    snprintf(fname, sizeof fname, "%s.gp", base);
    if ((rc = tf_gpfiles_open(fs, fname, &fp, err)) != TF_OK)
        return rc;
    nl_num = count_lines(num, nz);
    nl_den = count_lines(den, n);
    for (lowest = 0; lowest < n && den[n - lowest] == 0.0; lowest++)
        ;
    script_head(fp, base,
                "the transfer function of one output, typeset as the paper prints it "
                "(Figures 21-23)",
                m, 1500, (int)(62.0 * ((double)(nl_num + nl_den) + 3.4)), 10.0,
                0.41 * ((double)(nl_num + nl_den) + 3.4), 15, "");
    /* Screen layout: title, numerator lines, bar, denominator lines, notes. */
    dy = 1.0 / ((double)(nl_num + nl_den) + 3.4);
    ybar = 1.0 - dy * (1.6 + (double)nl_num + 0.15);
    fprintf(fp, "unset border\nunset tics\nunset key\nset margins 0,0,0,0\n"
                "set xrange [0:1]\nset yrange [0:1]\n");
    fprintf(fp, "set label \"Transfer function of the ");
    tf_gp_text(fp, name);
    fprintf(fp, " (%s z_{%zu}) per unit force F at the ", tf_quantity_word(d->quantity),
            ss->output[k] + 1);
    tf_gp_text(fp, m->mass[m->force].name);
    fprintf(fp, "\" at screen 0.5,%.4f center font sprintf(\",%%d\", fs + 3)\n", 1.0 - 0.8 * dy);
    fprintf(fp, "set label \"G(s) = \" at screen 0.07,%.4f left font sprintf(\",%%d\", fs + 2)\n",
            ybar);
    typeset_poly(fp, num, nz, d->paper, name, 0, xc, ybar + dy * ((double)nl_num - 0.45), dy);
    fprintf(fp, "set arrow from screen 0.18,%.4f to screen 0.94,%.4f nohead lw 1.2\n", ybar, ybar);
    typeset_poly(fp, den, n, d->paper, name, 1, xc, ybar - dy * 0.6, dy);
    fprintf(fp,
            "set label \"Coefficients computed by tfgen from the model's poles and zeros, "
            "rounded to the digits the paper prints%s.",
            d->paper ? "" : " (4 significant)");
    if (lowest >= 2)
        fprintf(fp,
                " The denominator ends in exactly s^{%zu}: %zu pole%s at s = 0 (the body "
                "floats freely).",
                lowest, lowest, lowest == 1 ? "" : "s");
    fprintf(fp, "\" at screen 0.5,%.4f center font sprintf(\",%%d\", fs - 3)\n", 0.6 * dy);
    fprintf(fp, "plot NaN notitle\n");
    return TF_OK;
}

/* The figure number of output k's transfer function: the paper's (21, 22,
 * 23) for an output it prints (figure[k]), else the next number from 21 up
 * that neither the paper's outputs nor earlier outputs use. */
static int figure_number(const int *figure, size_t p, size_t k)
{
    int fig = 20;
    size_t i, j, rank = 0;

    if (figure[k] != 0)
        return figure[k];
    for (i = 0; i < k; i++)
        rank += figure[i] == 0;
    /* The rank-th unused number from 21 up. */
    for (;;) {
        int used = 0;

        fig++;
        for (j = 0; j < p; j++)
            used |= figure[j] == fig;
        if (!used && rank-- == 0)
            return fig;
    }
}

int tf_figures_write(tf_gpfiles *fs, const tf_model *m, const tf_ss *ss, const tf_figures_data *d,
                     char *err)
{
    size_t k;
    int rc;

    if ((rc = write_bode_data(fs, m, ss, d, err)) != TF_OK ||
        (rc = write_bode_script(fs, m, ss, d, err)) != TF_OK)
        return rc;
    for (k = 0; k < ss->p; k++)
        if ((rc = write_tf(fs, m, ss, d, k, figure_number(d->figure, ss->p, k), err)) != TF_OK)
            return rc;
    return TF_OK;
}
