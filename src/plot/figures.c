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

/* The typeset transfer function's canvas width (pixels) and font (points). */
#define TF_FIG_W    1500
#define TF_FIG_FONT 15

/* Coefficient digits where the paper prints none: MATLAB's short format. */
#define DEFAULT_DIGITS 4

/* The Bode figure's canvas (pixels) and font (points), and its panels'
 * screen edges: the same for every model, so that the two panels and
 * figures of different models line up. */
#define BODE_W      1400
#define BODE_H      1100
#define BODE_FONT   14
#define BODE_LEFT   0.11
#define BODE_RIGHT  0.96
#define BODE_KEYTOP 0.945 /* the legend's top, under the title */
#define BODE_SPLIT  0.54  /* the magnitude panel's bottom */

/* The number of outputs: the state space's, or a drive's. */
static size_t nout(const tf_figures_data *d, const tf_ss *ss)
{
    return d->label != NULL ? d->p : ss->p;
}

/* The name of output k: its mass's, or a drive's label. */
static const char *out_name(const tf_figures_data *d, const tf_model *m, const tf_ss *ss, size_t k)
{
    return d->label != NULL ? d->label[k] : m->mass[ss->output[k]].name;
}

/* " (z_{3})" after a mass's name (its number), nothing after a drive's label. */
static void out_suffix(const tf_figures_data *d, const tf_ss *ss, size_t k, char *buf, size_t len)
{
    if (d->label != NULL)
        buf[0] = '\0';
    else
        snprintf(buf, len, " (z_{%zu})", ss->output[k] + 1);
}

/* What drives the outputs, for titles: "unit force at mass seat", or a
 * drive's input ("unit input: motion of seat"). */
static void drive_words(const tf_figures_data *d, const tf_model *m, char *buf, size_t len)
{
    if (d->input != NULL)
        snprintf(buf, len, "unit input (%s)", d->input);
    else
        snprintf(buf, len, "unit force at mass %s", m->mass[m->force].name);
}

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
    tf_gp_terminal(fp, width, height, pdf_w, pdf_h, font);
}

static void bode_plot_cmd(FILE *fp, const tf_figures_data *d, const tf_model *m, const tf_ss *ss,
                          int phase, int with_printed, const int *figure, int peaks)
{
    size_t k, p = nout(d, ss);
    char suffix[64];

    fprintf(fp, "    plot ");
    for (k = 0; k < p; k++) {
        fprintf(fp, "%s\"fig20_bode.dat\" using 1:%zu with lines lw 2 lc rgb \"%s\" title \"",
                k ? ", \\\n         " : "", 2 + 2 * k + (size_t)phase, tf_gp_colour(k));
        tf_gp_text(fp, out_name(d, m, ss, k));
        out_suffix(d, ss, k, suffix, sizeof suffix);
        fprintf(fp, "%s\"", suffix);
    }
    if (with_printed)
        for (k = 0; k < p; k++) {
            if (figure[k] == 0)
                continue;
            fprintf(fp,
                    ", \\\n         \"fig20_printed.dat\" using 1:%zu with lines lw 1.5 dt 2 "
                    "lc rgb \"%s\" title \"",
                    2 + 2 * k + (size_t)phase, tf_gp_colour(k));
            tf_gp_text(fp, out_name(d, m, ss, k));
            fprintf(fp, ", printed (Fig. %d)\"", figure[k]);
        }
    if (!phase && peaks)
        fprintf(fp, ", \\\n         \"fig20_peaks.dat\" using 1:2 with points pt 6 ps 1.6 lw 1.5 "
                    "lc rgb \"black\" title \"resonance peak\"");
    fprintf(fp, "\n");
}

/* The legend entries of one variant of the magnitude panel and the
 * characters of the longest. */
static size_t bode_legend(const tf_figures_data *d, const tf_model *m, const tf_ss *ss,
                          int with_printed, const int *figure, int peaks, size_t *maxlen)
{
    size_t k, n = 0, len;
    char suffix[64];

    *maxlen = 0;
    for (k = 0; k < nout(d, ss); k++) {
        out_suffix(d, ss, k, suffix, sizeof suffix);
        len = tf_gp_textlen(out_name(d, m, ss, k)) + tf_gp_textlen(suffix);
        *maxlen = len > *maxlen ? len : *maxlen;
        n++;
        if (with_printed && figure[k] != 0) {
            snprintf(suffix, sizeof suffix, ", printed (Fig. %d)", figure[k]);
            len = tf_gp_textlen(out_name(d, m, ss, k)) + tf_gp_textlen(suffix);
            *maxlen = len > *maxlen ? len : *maxlen;
            n++;
        }
    }
    if (peaks) {
        len = tf_gp_textlen("resonance peak");
        *maxlen = len > *maxlen ? len : *maxlen;
        n++;
    }
    return n;
}

/* One variant of the magnitude panel (with or without the printed forms):
 * the legend above it, its range, the peak labels (tf_gp_tags_place: they
 * never overlap; a label stacked away from its peak gets a leader line;
 * the range grows by a step, up to TF_GP_TAG_ROOM times its span, until
 * every label is inside), the plot. */
static void bode_mag_panel(FILE *fp, const tf_figures_data *d, const tf_model *m, const tf_ss *ss,
                           int with_printed, const int *figure, tf_gp_tag *tag, size_t nlab,
                           size_t *order, double wmin, double wmax, double mlo, double mhi)
{
    size_t maxlen, n = bode_legend(d, m, ss, with_printed, figure, nlab > 0, &maxlen), rows, i;
    double line = TF_GP_LINE_H * BODE_FONT / BODE_H, top, a, b, step, cw, lh, span;

    rows = tf_gp_key_rows(n, maxlen, BODE_LEFT, BODE_RIGHT, BODE_W, BODE_FONT);
    top = BODE_KEYTOP - (double)rows * line - 0.6 * line;
    fprintf(fp, "    ");
    tf_gp_key_above(fp, n, maxlen, BODE_LEFT, BODE_RIGHT, BODE_KEYTOP, BODE_W, BODE_FONT);
    fprintf(fp, "    set tmargin at screen %.4f\n    set bmargin at screen %.4f\n", top,
            BODE_SPLIT);
    tf_gp_axis(mlo, mhi, 0, &a, &b, &step);
    span = b - a;
    /* The labels' font is fs - 2. */
    cw = TF_GP_CHAR_W * (BODE_FONT - 2) / ((BODE_RIGHT - BODE_LEFT) * BODE_W);
    lh = TF_GP_LINE_H * (BODE_FONT - 2) / ((top - BODE_SPLIT) * BODE_H);
    for (i = 0; i < nlab; i++)
        tag[i].drop = 0;
    for (;;) {
        for (i = 0; i < nlab; i++) {
            tag[i].x = log(tag[i].px / wmin) / log(wmax / wmin);
            tag[i].y = (tag[i].py - a) / (b - a);
        }
        if (tf_gp_tags_place(tag, nlab, order, "rad/s", 1.2 * cw, 0.9 * lh, cw, lh) <= 0.99)
            break;
        if (b + step - a <= TF_GP_TAG_ROOM * span)
            b += step;
        else if (!tf_gp_tags_drop(tag, nlab))
            break;
    }
    fprintf(fp, "    set yrange [%.17g:%.17g]\n    set ytics %.17g\n", a + 0.0, b + 0.0, step);
    tf_gp_tags_write(fp, tag, nlab, cw, "    ");
    bode_plot_cmd(fp, d, m, ss, 0, with_printed, figure, nlab > 0);
    fprintf(fp, "    unset label\n    unset arrow\n");
}

/* fig20_printed.dat: the printed forms on the grid of fig20_bode.dat. */
static int write_printed_data(tf_gpfiles *fs, const tf_model *m, const tf_ss *ss,
                              const tf_figures_data *d, char *err)
{
    size_t p = nout(d, ss), i, k;
    FILE *fp;
    int rc;

    if ((rc = tf_gpfiles_open(fs, "fig20_printed.dat", &fp, err)) != TF_OK)
        return rc;
    fprintf(fp, "# fig20_printed.dat: tfgen --figures; the transfer functions as the paper "
                "prints their coefficients (data/paper-coefficients.tsv), evaluated on the "
                "grid of fig20_bode.dat\n# w_rad_s");
    for (k = 0; k < p; k++)
        fprintf(fp, " %s_mag_db %s_phase_deg", out_name(d, m, ss, k), out_name(d, m, ss, k));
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
    char words[TF_NAMELEN + 64];
    size_t p = nout(d, ss), i, k;
    FILE *fp;
    int rc;

    if ((rc = tf_gpfiles_open(fs, "fig20_bode.dat", &fp, err)) != TF_OK)
        return rc;
    drive_words(d, m, words, sizeof words);
    fprintf(fp, "# fig20_bode.dat: tfgen --figures; model %s; %s response per %s\n", m->source,
            tf_quantity_word(d->quantity), words);
    fprintf(fp,
            "# %zu frequencies (%zu log-spaced plus detail around the poles%s); gain in dB re "
            "1 %s, phase in degrees\n# w_rad_s",
            d->nw, d->points, d->poles_only ? "" : " and zeros",
            d->unit != NULL ? d->unit : tf_quantity_per_force(d->quantity));
    for (k = 0; k < p; k++)
        fprintf(fp, " %s_mag_db %s_phase_deg", out_name(d, m, ss, k), out_name(d, m, ss, k));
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
            fprintf(fp, " %s ", out_name(d, m, ss, k));
            tf_gp_num(fp, d->peak[k][i].omega / (2.0 * M_PI));
            fputc('\n', fp);
        }
    return d->printed != NULL ? write_printed_data(fs, m, ss, d, err) : TF_OK;
}

/* The peaks as labels to place (tf_gp_tags_place), and their order. */
static int bode_tags(const tf_figures_data *d, size_t p, tf_gp_tag **tag, size_t **order,
                     size_t *nlab, char *err)
{
    size_t k, i, n = 0;

    for (k = 0; k < p; k++)
        n += d->npeak[k];
    *tag = malloc((n ? n : 1) * sizeof **tag);
    *order = malloc((n ? n : 1) * sizeof **order);
    if (*tag == NULL || *order == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (k = 0, n = 0; k < p; k++)
        for (i = 0; i < d->npeak[k]; i++, n++) {
            (*tag)[n].px = d->peak[k][i].omega;
            (*tag)[n].py = d->peak[k][i].mag_db;
            (*tag)[n].curve = k;
        }
    *nlab = n;
    return TF_OK;
}

/* Writes the Bode figure's title with the outputs' names, the force's, or
 * neither, as the width allows (the legend names the outputs). */
static void bode_title(FILE *fp, const tf_model *m, const tf_ss *ss, const tf_figures_data *d)
{
    size_t p = nout(d, ss), k;
    size_t len, lout = 0;

    if (d->input != NULL) {
        /* A drive: its outputs' labels (motions and forces), its input. */
        len = 40 + tf_gp_textlen(d->input);
        for (k = 0; k < p; k++)
            lout += tf_gp_textlen(out_name(d, m, ss, k)) + 5;
        fprintf(fp, "set multiplot title \"Bode diagram");
        if (tf_gp_fits(len + lout, BODE_FONT + 2, BODE_W, 0.94))
            for (k = 0; k < p; k++) {
                fprintf(fp, "%s", k == 0 ? " of " : k + 1 == p ? " and " : ", ");
                tf_gp_text(fp, out_name(d, m, ss, k));
            }
        fprintf(fp, " per unit input");
        if (tf_gp_fits(len, BODE_FONT + 2, BODE_W, 0.94)) {
            fprintf(fp, ": ");
            tf_gp_text(fp, d->input);
        }
        fprintf(fp, "\" font sprintf(\",%%d\", fs + 2)\n");
        return;
    }
    len = 60 + tf_gp_textlen(m->mass[m->force].name);
    for (k = 0; k < p; k++)
        lout += tf_gp_textlen(out_name(d, m, ss, k)) + 5;
    fprintf(fp, "set multiplot title \"Bode diagram: %s ", tf_quantity_word(d->quantity));
    if (tf_gp_fits(len + lout, BODE_FONT + 2, BODE_W, 0.94)) {
        fprintf(fp, "of mass%s ", p > 1 ? "es" : "");
        for (k = 0; k < p; k++) {
            fprintf(fp, "%s", k == 0 ? "" : k + 1 == p ? " and " : ", ");
            tf_gp_text(fp, out_name(d, m, ss, k));
        }
        fputc(' ', fp);
    }
    fprintf(fp, "per unit force");
    if (tf_gp_fits(len, BODE_FONT + 2, BODE_W, 0.94)) {
        fprintf(fp, " at mass ");
        tf_gp_text(fp, m->mass[m->force].name);
    }
    fprintf(fp, "\" font sprintf(\",%%d\", fs + 2)\n");
}

/* fig20_bode.gp: gain above phase, the printed forms dashed when asked
 * for, each legend above its panel and the peaks labelled apart. */
static int write_bode_script(tf_gpfiles *fs, const tf_model *m, const tf_ss *ss,
                             const tf_figures_data *d, char *err)
{
    size_t p = nout(d, ss), i, k, nlab = 0, *order = NULL;
    double mlo = HUGE_VAL, mhi = -HUGE_VAL, plo = HUGE_VAL, phi = -HUGE_VAL, a, b, step;
    double wmin = d->wmin, wmax = d->wmax;
    const int *figure = d->figure;
    int npr = d->printed != NULL;
    tf_gp_tag *tag = NULL;
    FILE *fp;
    int rc;

    for (i = 0; i < d->nw; i++)
        for (k = 0; k < p; k++) {
            mlo = fmin(mlo, d->bode[i * 2 * p + 2 * k]);
            mhi = fmax(mhi, d->bode[i * 2 * p + 2 * k]);
            plo = fmin(plo, d->bode[i * 2 * p + 2 * k + 1]);
            phi = fmax(phi, d->bode[i * 2 * p + 2 * k + 1]);
        }
    if ((rc = bode_tags(d, p, &tag, &order, &nlab, err)) != TF_OK)
        goto done;
    if ((rc = tf_gpfiles_open(fs, "fig20_bode.gp", &fp, err)) != TF_OK)
        goto done;
    script_head(fp, "fig20_bode", "Bode plot of the outputs (the paper's Figure 20)", m, BODE_W,
                BODE_H, 7.5, 6.0, BODE_FONT,
                npr ? "if (!exists(\"printed\")) printed = 0   # 1: overlay the printed transfer "
                      "functions, dashed (output fig20_bode_printed.*)\n"
                    : "if (!exists(\"printed\")) printed = 0   # (no printed forms for this "
                      "model's outputs)\n");
    if (d->tf_skip != NULL) {
        /* The directory has no index: the figure that is always written
         * says why the typeset transfer functions are not. */
        fprintf(fp, "# No typeset transfer functions (figNN_*_tf.gp) were written: ");
        for (const char *c = d->tf_skip; *c; c++)
            fputc(*c == '\n' ? ' ' : *c, fp);
        fprintf(fp, "\n\n");
    }
    bode_title(fp, m, ss, d);
    fprintf(fp, "set logscale x 10\nset xrange [");
    tf_gp_num(fp, wmin);
    fputc(':', fp);
    tf_gp_num(fp, wmax);
    fprintf(fp, "]\nset xtics format \"10^{%%L}\"\n");
    tf_gp_grid(fp, 1);
    fprintf(fp, "set lmargin at screen %.2f\nset rmargin at screen %.2f\n\n", BODE_LEFT,
            BODE_RIGHT);
    fprintf(fp,
            "# Magnitude, above; the legend above it, outside the data.\n"
            "set format x \"\"\nunset xlabel\nset ylabel \"Magnitude (dB re 1 %s)\"\n",
            d->unit != NULL ? d->unit : quantity_unit(d->quantity));
    fprintf(fp, "if (printed) {\n");
    bode_mag_panel(fp, d, m, ss, 1, figure, tag, nlab, order, wmin, wmax, mlo, mhi);
    fprintf(fp, "} else {\n");
    bode_mag_panel(fp, d, m, ss, 0, figure, tag, nlab, order, wmin, wmax, mlo, mhi);
    fprintf(fp, "}\n\n");
    tf_gp_axis(plo, phi, 1, &a, &b, &step);
    fprintf(fp,
            "# Phase, below, on the same frequency axis.\nset tmargin at screen %.2f\n"
            "set bmargin at screen 0.09\nset format x \"10^{%%L}\"\n"
            "set xlabel \"Frequency (rad/s)\"\nset ylabel \"Phase (deg)\"\n"
            "set yrange [%.17g:%.17g]\nset ytics %.17g\nunset key\n",
            BODE_SPLIT - 0.04, a + 0.0, b + 0.0, step);
    fprintf(fp, "if (printed) {\n");
    bode_plot_cmd(fp, d, m, ss, 1, 1, figure, 0);
    fprintf(fp, "} else {\n");
    bode_plot_cmd(fp, d, m, ss, 1, 0, figure, 0);
    fprintf(fp, "}\nunset multiplot\n");
done:
    free(tag);
    free(order);
    return rc;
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
        /* A coefficient of exactly 1 before a power of s is not written
         * (the monic denominator's s^n, not 1.000 s^n). */
        if (!(power > 0 && fabs(coef[i]) == 1.0))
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

/* Output k's transfer function typeset as a fraction: the paper's digits
 * where the paper prints this output (figure[k]), else DEFAULT_DIGITS. */
static int write_tf(tf_gpfiles *fs, const tf_model *m, const tf_ss *ss, const tf_figures_data *d,
                    size_t k, int fig, char *err)
{
    const char *name = out_name(d, m, ss, k);
    size_t nz = d->nzero[k], n = d->n, nl_num, nl_den, lowest;
    const tf_paper *pp = d->figure[k] != 0 ? d->paper : NULL;
    const double *num = d->num[k], *den = d->den;
    double dy, ybar, xc = 0.56;
    char base[TF_OUTLEN + 16], fname[TF_OUTLEN + 20];
    FILE *fp;
    int rc;

    snprintf(base, sizeof base, "fig%d_%s_tf", fig, name);
    for (char *c = base; *c; c++)
        if (*c == ':')
            *c = '_'; /* rel:A:B: a file name without colons */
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
                m, TF_FIG_W, (int)(62.0 * ((double)(nl_num + nl_den) + 3.4)), 10.0,
                0.41 * ((double)(nl_num + nl_den) + 3.4), TF_FIG_FONT, "");
    /* Screen layout: title, numerator lines, bar, denominator lines, notes. */
    dy = 1.0 / ((double)(nl_num + nl_den) + 3.4);
    ybar = 1.0 - dy * (1.6 + (double)nl_num + 0.15);
    fprintf(fp, "unset border\nunset tics\nunset key\nset margins 0,0,0,0\n"
                "set xrange [0:1]\nset yrange [0:1]\n");
    /* Both names where the width allows, else the output's, else none. */
    if (d->input != NULL) {
        size_t ln = tf_gp_textlen(name), lf = tf_gp_textlen(d->input);

        fprintf(fp, "set label \"Transfer function of ");
        tf_gp_text(fp, name);
        fprintf(fp, " per unit input");
        if (tf_gp_fits(50 + ln + lf, TF_FIG_FONT + 3, TF_FIG_W, 0.94)) {
            fprintf(fp, ": ");
            tf_gp_text(fp, d->input);
        }
    } else {
        size_t ln = tf_gp_textlen(name), lf = tf_gp_textlen(m->mass[m->force].name);
        int both = tf_gp_fits(60 + ln + lf, TF_FIG_FONT + 3, TF_FIG_W, 0.94);

        fprintf(fp, "set label \"Transfer function ");
        if (both || tf_gp_fits(50 + ln, TF_FIG_FONT + 3, TF_FIG_W, 0.94)) {
            fprintf(fp, "of mass ");
            tf_gp_text(fp, name);
            fputc(' ', fp);
        }
        fprintf(fp, "(%s z_{%zu}) per unit force F", tf_quantity_word(d->quantity),
                ss->output[k] + 1);
        if (both) {
            fprintf(fp, " at mass ");
            tf_gp_text(fp, m->mass[m->force].name);
        }
    }
    fprintf(fp, "\" at screen 0.5,%.4f center font sprintf(\",%%d\", fs + 3)\n", 1.0 - 0.8 * dy);
    fprintf(fp, "set label \"G(s) = \" at screen 0.07,%.4f left font sprintf(\",%%d\", fs + 2)\n",
            ybar);
    typeset_poly(fp, num, nz, pp, name, 0, xc, ybar + dy * ((double)nl_num - 0.45), dy);
    fprintf(fp, "set arrow from screen 0.18,%.4f to screen 0.94,%.4f nohead lw 1.2\n", ybar, ybar);
    typeset_poly(fp, den, n, pp, name, 1, xc, ybar - dy * 0.6, dy);
    if (pp)
        fprintf(fp, "set label \"Coefficients computed by tfgen from the model's poles and zeros, "
                    "rounded to the digits the paper prints.");
    else
        fprintf(fp,
                "set label \"Coefficients computed by tfgen from the model's poles and zeros, "
                "rounded to %d significant digits.",
                DEFAULT_DIGITS);
    if (lowest >= 2 && d->input != NULL)
        fprintf(fp, " The denominator ends in exactly s^{%zu}: %zu poles at s = 0.", lowest,
                lowest);
    else if (lowest >= 2)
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
    for (k = 0; k < nout(d, ss) && d->tf_skip == NULL; k++)
        if ((rc = write_tf(fs, m, ss, d, k, figure_number(d->figure, nout(d, ss), k), err)) !=
            TF_OK)
            return rc;
    return TF_OK;
}
