/* timefig.c: gnuplot scripts and data for the impulse and sine responses and the mode shapes. */
#define _POSIX_C_SOURCE 200809L
#include "tfgen/timefig.h"
#include "tfgen/freqresp.h"
#include "tfgen/gpscript.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The top of every script: what it is, how to render it, the terminal. */
static void script_head(FILE *fp, const char *base, const char *what, const tf_model *m, int width,
                        int height)
{
    tf_gp_preamble(fp, base, what, "--figures", m->source);
    fprintf(fp, "base = \"%s\"\n\n", base);
    fprintf(fp, "set encoding utf8\n");
    fprintf(fp,
            "if (term eq \"pngcairo\") {\n"
            "    set terminal pngcairo enhanced size %d,%d font \"DejaVu Sans,14\" linewidth 1.5\n"
            "    ext = \"png\"; fs = 14\n"
            "} else { if (term eq \"pdfcairo\") {\n"
            "    set terminal pdfcairo enhanced size %.2fin,%.2fin font \"DejaVu Sans,11\" "
            "linewidth 1\n"
            "    ext = \"pdf\"; fs = 11\n"
            "} else { if (term eq \"svg\") {\n"
            "    set terminal svg enhanced size %d,%d font \"DejaVu Sans,14\" linewidth 1.5 "
            "background \"white\"\n"
            "    ext = \"svg\"; fs = 14\n"
            "} else {\n"
            "    print base.\".gp: term must be pngcairo, pdfcairo or svg, not \".term\n"
            "    exit status 2\n"
            "} } }\n",
            width, height, width / 186.7, height / 186.7, width, height);
    fprintf(fp, "set output base.\".\".ext\n\n");
}

static const char *const qfile[3] = {"pos", "vel", "acc"}; /* TF_DISP, TF_VEL, TF_ACC */
static const char *const qword[3] = {"position", "velocity", "acceleration"};
static const char *const qunit[3] = {"m", "m s^{-1}", "m s^{-2}"};
static const char *const qcolor[3] = {"#77AC30", "#D95319", "#A2142F"};

/* The paper's figures that show input `sine` (1) or impulse (0), output k
 * (0 head, 1 lumbar) and quantity q: the second simulation model's number
 * (32-43), and for velocity and position also the first model's (24-31)
 * and the state-space method's (44-51); 0 where the paper has none. */
static void paper_numbers(int sine, size_t k, tf_quantity q, int *second, int *first, int *ss)
{
    int qi = q == TF_ACC ? 0 : q == TF_VEL ? 1 : 2;

    *second = (sine ? 32 : 38) + 3 * (int)k + qi;
    if (q == TF_ACC) {
        *first = *ss = 0;
        return;
    }
    *first = 24 + (sine ? 0 : 4) + 2 * (int)k + (q == TF_DISP);
    *ss = *first + 20;
}

/* The data of one input: t, force, centre-of-mass drift, then per output
 * disp, vel, acc (the rows of hist). */
static int write_data(tf_gpfiles *fs, const tf_model *m, const tf_timefig_data *d, int sine,
                      char *err)
{
    const char *name = sine ? "time_sine.dat" : "time_impulse.dat";
    const tf_ss *ss = d->ss;
    const double *h = d->hist[sine ? 0 : 1];
    size_t ncol = 3 + 3 * ss->p, i, k;
    FILE *fp;
    int rc;

    if ((rc = tf_gpfiles_open(fs, name, &fp, err)) != TF_OK)
        return rc;
    fprintf(fp, "# %s: tfgen --figures; model %s; ", name, m->source);
    if (sine) {
        fprintf(fp, "response from rest to the force %.17g sin(2 pi %.17g t) N at '%s'\n",
                d->sine.amp, d->sine.freq_hz, m->mass[ss->force].name);
    } else {
        fprintf(fp,
                "response to a unit impulse (1 N s) at t = 0 at '%s' (t = 0 holds the "
                "limits t -> 0+; force_n omits the impulse itself)\n",
                m->mass[ss->force].name);
    }
    fprintf(fp, "# %zu samples from 0 to %.17g s, exact at the samples (matrix exponential)\n",
            d->ns, d->tmax);
    fprintf(fp, "# cm_disp_m: the centre of mass of the floating body (rigid-body drift; 0: "
                "the body is grounded)\n");
    fprintf(fp, "# t_s force_n cm_disp_m");
    for (k = 0; k < ss->p; k++)
        fprintf(fp, " %s_disp %s_vel %s_acc", m->mass[ss->output[k]].name,
                m->mass[ss->output[k]].name, m->mass[ss->output[k]].name);
    fputc('\n', fp);
    for (i = 0; i < d->ns; i++) {
        for (k = 0; k < ncol; k++) {
            if (k)
                fputc(' ', fp);
            tf_gp_num(fp, h[i * ncol + k]);
        }
        fputc('\n', fp);
    }
    return TF_OK;
}

/* The input force panel, above: the sine, or the impulse as an arrow. */
static void input_panel(FILE *fp, const tf_model *m, const tf_timefig_data *d, int sine,
                        const char *data)
{
    const tf_input *in = &d->sine;

    fprintf(fp,
            "# The input force, above.\nset tmargin at screen 0.90\nset bmargin at screen 0.66\n"
            "set format x \"\"\nunset xlabel\nset ylabel \"Input force (N)\"\n");
    if (sine) {
        fprintf(fp, "set yrange [*:*]\nset offsets 0, 0, graph 0.08, graph 0.08\n");
        fprintf(fp, "plot \"%s\" using 1:2 with lines lw 2 lc rgb \"#0072BD\" title \"", data);
        fprintf(fp, "F(t) = %.4g sin(2π·%.4g t) N at the ", in->amp, in->freq_hz);
        tf_gp_text(fp, m->mass[d->ss->force].name);
        fprintf(fp, "\"\n");
    } else {
        /* A delta cannot be sampled: an arrow of unit area at t = 0. */
        fprintf(fp, "set yrange [-0.1:1.3]\nset ytics 0.5\n");
        fprintf(fp, "set arrow 1 from 0,0 to 0,1 head filled size screen 0.012,25 lw 3 lc rgb "
                    "\"#0072BD\"\n");
        fprintf(fp, "set label 1 \"unit impulse, 1 N s, at t = 0 (F(t) = δ(t))\" at graph "
                    "0.06, 0.72 left\n");
        fprintf(fp,
                "plot \"%s\" using 1:2 with lines lw 2 lc rgb \"#0072BD\" title \"F(t) at "
                "the ",
                data);
        tf_gp_text(fp, m->mass[d->ss->force].name);
        fprintf(fp, "\"\nunset arrow 1\nunset label 1\nset ytics autofreq\n");
    }
}

/* One figure: the input above, output k's quantity q below. */
static int write_time_script(tf_gpfiles *fs, const tf_model *m, const tf_timefig_data *d, int sine,
                             size_t k, tf_quantity q, char *err)
{
    const tf_ss *ss = d->ss;
    int paper = d->paper, floating = d->floating, second = 0, first = 0, third = 0, rc;
    const char *oname = m->mass[ss->output[k]].name;
    const char *data = sine ? "time_sine.dat" : "time_impulse.dat";
    char base[TF_NAMELEN + 64], file[TF_NAMELEN + 72], what[300];
    double x0 = sine ? 0.0 : -0.025 * d->tmax;
    size_t col = 4 + 3 * k + (size_t)q;
    FILE *fp;

    if (paper) {
        paper_numbers(sine, k, q, &second, &first, &third);
        snprintf(base, sizeof base, "fig%d_%s_%s_%s", second, sine ? "sine" : "impulse", oname,
                 qfile[q]);
    } else {
        snprintf(base, sizeof base, "time_%s_%s_%s", sine ? "sine" : "impulse", oname, qfile[q]);
    }
    if (first)
        snprintf(what, sizeof what,
                 "the paper's Figure %d, and its Figures %d and %d (the "
                 "three models are one linear system)",
                 second, first, third);
    else if (paper)
        snprintf(what, sizeof what, "the paper's Figure %d", second);
    else
        snprintf(what, sizeof what, "%s input and the %s of %s", sine ? "sine" : "impulse",
                 qword[q], oname);
    snprintf(file, sizeof file, "%s.gp", base);
    if ((rc = tf_gpfiles_open(fs, file, &fp, err)) != TF_OK)
        return rc;
    script_head(fp, base, what, m, 1400, 1000);
    /* The caption as the paper prints it, then what tfgen adds. */
    fprintf(fp, "set multiplot title \"");
    if (paper)
        fprintf(fp, "Figure %d. %s input signal and the corresponding %s's %s", second,
                sine ? "Sinusoidal wave" : "Impulse-function", k == 0 ? "head" : "lumbar spine",
                qword[q]);
    else {
        fprintf(fp, "%s input signal and the corresponding ",
                sine ? "Sinusoidal wave" : "Impulse-function");
        tf_gp_text(fp, oname);
        fprintf(fp, " %s", qword[q]);
    }
    fprintf(fp, "\" font sprintf(\",%%d\", fs + 3)\n");
    fprintf(fp, "set xrange [");
    tf_gp_num(fp, x0);
    fprintf(fp, ":");
    tf_gp_num(fp, d->tmax);
    fprintf(fp, "]\nset grid lt 1 lc rgb \"#d0d0d0\" lw 0.7\nset border lw 1\n"
                "set lmargin at screen 0.13\nset rmargin at screen 0.96\n"
                "set key top right box opaque samplen 3\n\n");
    input_panel(fp, m, d, sine, data);
    fprintf(fp, "\n# The response, below.\nset tmargin at screen 0.60\nset bmargin at screen 0.10\n"
                "set format x \"%%g\"\nset xlabel \"Time (s)\"\nset yrange [*:*]\n"
                "set offsets 0, 0, graph 0.05, graph 0.05\nset ylabel \"");
    if (paper)
        fprintf(fp, "%s %s", k == 0 ? "Head" : "Lumbar spine", qword[q]);
    else {
        tf_gp_text(fp, oname);
        fprintf(fp, " %s", qword[q]);
    }
    fprintf(fp, " (%s%s)\"\n", qunit[q], sine ? "" : " per N s");
    fprintf(fp, "plot \"%s\" using 1:%zu with lines lw 2 lc rgb \"%s\" title \"", data, col,
            qcolor[q]);
    tf_gp_text(fp, oname);
    fprintf(fp, " (z_{%zu})", ss->output[k] + 1);
    if (q != TF_DISP)
        fprintf(fp, q == TF_VEL ? ", dz/dt" : ", d^2z/dt^2");
    fprintf(fp, "\"");
    if (q == TF_DISP && floating)
        fprintf(fp,
                ", \\\n     \"%s\" using 1:3 with lines lw 1.5 dt 2 lc rgb \"black\" "
                "title \"centre of mass: the free body's rigid-body drift\"",
                data);
    fprintf(fp, "\nunset multiplot\n");
    return TF_OK;
}

/* modes.dat and modes.gp: one horizontal bar chart per mode. */
static int write_modes(tf_gpfiles *fs, const tf_model *m, const tf_modes *md, char *err)
{
    size_t n = m->n_mass, nm, i, j, cols, rows;
    FILE *fp;
    int rc;

    if ((rc = tf_gpfiles_open(fs, "modes.dat", &fp, err)) != TF_OK)
        return rc;
    nm = n < TF_TIMEFIG_MAX_MODES ? n : TF_TIMEFIG_MAX_MODES;
    fprintf(fp,
            "# modes.dat: tfgen --figures; model %s; undamped mode shapes (K phi = w^2 M "
            "phi), max |phi| = 1, largest component positive\n",
            m->source);
    fprintf(fp, "# one row per mass: mass number, then mode 1, 2, ... (f_hz:");
    for (j = 0; j < n; j++)
        fprintf(fp, " %.6g", md->wn[j] / (2.0 * M_PI));
    fprintf(fp, ")\n");
    for (i = 0; i < n; i++) {
        fprintf(fp, "%zu", i + 1);
        for (j = 0; j < n; j++) {
            fputc(' ', fp);
            tf_gp_num(fp, md->shape[i + j * n]);
        }
        fprintf(fp, " # %s\n", m->mass[i].name);
    }
    if ((rc = tf_gpfiles_open(fs, "modes.gp", &fp, err)) != TF_OK)
        return rc;
    cols = nm <= 3 ? nm : nm <= 9 ? 3 : 4;
    rows = (nm + cols - 1) / cols;
    script_head(fp, "modes", "the undamped mode shapes (modal analysis, the paper's section 4.3)",
                m, 420 * (int)cols + 200, 90 + (int)rows * (int)(60 + 26 * (n < 30 ? n : 30)));
    fprintf(fp,
            "set multiplot layout %zu,%zu title \"Undamped mode shapes (K φ = ω^2 M φ), "
            "largest component = 1%s\" font sprintf(\",%%d\", fs + 3)\n",
            rows, cols, n > nm ? ", lowest modes" : "");
    fprintf(fp,
            "set xrange [-1.15:1.15]\nset yrange [0.4:%zu.6]\nset xtics 0.5\n"
            "set grid xtics lt 1 lc rgb \"#d0d0d0\"\nset xzeroaxis lt 1 lc rgb \"black\"\n"
            "unset key\nset style fill solid 0.7 noborder\n"
            "set ytics noenhanced\nset ytics font \",\".(fs - 3)\nset ytics (",
            n);
    for (i = 0; i < n; i++) {
        fprintf(fp, "%s\"", i ? ", " : "");
        for (const char *c = m->mass[i].name; *c; c++) {
            if (*c == '"' || *c == '\\')
                fputc('\\', fp);
            fputc(*c, fp);
        }
        fprintf(fp, "\" %zu", i + 1);
    }
    fprintf(fp, ")\n");
    for (j = 0; j < nm; j++) {
        double f = md->wn[j] / (2.0 * M_PI);

        if (j < md->n_rigid)
            fprintf(fp, "set title \"Mode %zu: 0 Hz (rigid body)\"\n", j + 1);
        else
            fprintf(fp, "set title \"Mode %zu: %.4g Hz\"\n", j + 1, f);
        fprintf(fp,
                "plot \"modes.dat\" using ($%zu/2):1:(0):%zu:($1-0.36):($1+0.36) with "
                "boxxyerror lc rgb \"%s\"\n",
                j + 2, j + 2, j < md->n_rigid ? "#7f7f7f" : "#0072BD");
    }
    fprintf(fp, "unset multiplot\n");
    return TF_OK;
}

int tf_timefig_write(tf_gpfiles *fs, const tf_model *m, const tf_timefig_data *d, char *err)
{
    size_t k;
    int rc, sine, q;

    for (sine = 1; sine >= 0; sine--)
        if ((rc = write_data(fs, m, d, sine, err)) != TF_OK)
            return rc;
    for (sine = 1; sine >= 0; sine--)
        for (k = 0; k < d->ss->p; k++)
            for (q = 2; q >= 0; q--) /* acceleration, velocity, position: the paper's order */
                if ((rc = write_time_script(fs, m, d, sine, k, (tf_quantity)q, err)) != TF_OK)
                    return rc;
    return write_modes(fs, m, d->modes, err);
}
