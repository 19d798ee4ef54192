/* studyplot.c: gnuplot scripts and data of the response functions and of the sweeps. */
#include "tfgen/studyplot.h"
#include "tfgen/quantity.h"
#include "tfgen/gpscript.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdlib.h>
#include <stdio.h>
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

/* The top of a script: how to render it, then the terminal from `term`. */
static void script_head(FILE *fp, const char *base, const char *what, const char *source,
                        const char *option)
{
    tf_gp_preamble(fp, base, what, option, source);
    fprintf(fp, "base = \"%s\"\n\n", base);
    fprintf(fp, "set encoding utf8\n"
                "if (term eq \"pngcairo\") {\n"
                "    set terminal pngcairo enhanced size 900,800 font \"DejaVu Sans,11\" "
                "linewidth 1.5\n"
                "    ext = \"png\"\n"
                "} else { if (term eq \"pdfcairo\") {\n"
                "    set terminal pdfcairo enhanced size 7in,6.2in font \"DejaVu Sans,9\"\n"
                "    ext = \"pdf\"\n"
                "} else { if (term eq \"svg\") {\n"
                "    set terminal svg enhanced size 900,800 font \"DejaVu Sans,11\" "
                "background \"white\"\n"
                "    ext = \"svg\"\n"
                "} else {\n"
                "    print base.\".gp: term must be pngcairo, pdfcairo or svg, not \".term\n"
                "    exit status 2\n"
                "} } }\n"
                "set output base.\".\".ext\n"
                "set grid\nset key outside right top\n\n");
}

int tf_studyplot_response(const char *dir, const char *source, const tf_studyplot_curves *c,
                          char *err)
{
    tf_gpfiles *fs = NULL;
    FILE *gp, *dat;
    size_t i, k, q;
    int rc;

    if ((rc = open_pair(dir, c->base, &fs, &gp, &dat, err)) != TF_OK)
        return rc;
    /* Data: index 0 the curves (freq_hz, then mag and phase per curve),
     * index 1 the peaks (f_hz, mag, curve number). */
    fprintf(dat, "# %s: freq_hz", c->base);
    for (k = 0; k < c->nval; k++)
        fprintf(dat, " %s_mag %s_phase_deg", c->name[k], c->name[k]);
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

    script_head(gp, c->base, c->title, source, "--response --plot");
    fprintf(gp, "names = \"");
    for (k = 0; k < c->nval; k++)
        fprintf(gp, "%s%s", k ? " " : "", c->name[k]);
    fprintf(gp, "\"\nn = %zu\n\n", c->nval);
    fprintf(gp, "set multiplot layout 2,1 title \"");
    tf_gp_text(gp, c->title);
    fprintf(gp, "\"\nset logscale x\nset format x \"10^{%%T}\"\nset xlabel \"frequency (Hz)\"\n");
    fprintf(gp, "set ylabel \"");
    tf_gp_text(gp, c->ylabel);
    fprintf(gp, "\"\n%s", c->log_mag ? "set logscale y\n" : "");
    fprintf(gp, "plot for [k=1:n] base.\".dat\" index 0 using 1:(column(2*k)) with lines "
                "title word(names, k) noenhanced, \\\n"
                "     base.\".dat\" index 1 using 1:2 with points pt 7 ps 1 lc \"black\" "
                "title \"peaks\"\n");
    fprintf(gp, "unset logscale y\nset ylabel \"phase (degrees)\"\n");
    fprintf(gp, "plot for [k=1:n] base.\".dat\" index 0 using 1:(column(2*k+1)) with lines "
                "title word(names, k) noenhanced\n");
    fprintf(gp, "unset multiplot\n");
    return close_pair(
        fs, ferror(gp) || ferror(dat) ? tf_status_set(err, TF_EIO, "write error") : TF_OK, err);
}

int tf_studyplot_sweep(const char *dir, const tf_model *m, const char *const *names, size_t p,
                       const tf_sweep_opts *o, const tf_sweep_row *row, size_t nrow, char *err)
{
    tf_gpfiles *fs = NULL;
    FILE *gp, *dat;
    size_t k, j, i, maxpeak = 0;
    char what[512], unit[64];
    int rc;

    if ((rc = open_pair(dir, "sweep", &fs, &gp, &dat, err)) != TF_OK)
        return rc;
    for (i = 0; i < nrow; i++)
        if (row[i].peak > maxpeak)
            maxpeak = row[i].peak;
    if (strncmp(o->spec.name, "mass.", 5) == 0)
        snprintf(unit, sizeof unit, "kg");
    else if (strcmp(m->units, "si") == 0)
        snprintf(unit, sizeof unit, "%s",
                 o->spec.name[strlen(o->spec.name) - 1] == 'k' ? "N/m" : "N s/m");
    else
        snprintf(unit, sizeof unit, "%s",
                 o->spec.name[strlen(o->spec.name) - 1] == 'k' ? "kgf/m" : "kgf s/m");
    /* Data: one index per output; within it one block per peak number
     * (value, f_hz, mag_db), so that gnuplot joins a peak across values. */
    for (k = 0; k < p; k++) {
        size_t rows = 0;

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
            rows += inblock;
        }
        if (rows == 0)
            fprintf(dat, "NaN NaN NaN\n"); /* an output without peaks keeps its index */
    }
    snprintf(what, sizeof what, "resonance peaks against %s (%s spacing)", o->spec.name,
             o->spec.log ? "log" : "linear");
    script_head(gp, "sweep", what, m->source, "--sweep --plot");
    fprintf(gp, "names = \"");
    for (k = 0; k < p; k++)
        fprintf(gp, "%s%s", k ? " " : "", names[k]);
    fprintf(gp, "\"\nn = %zu\n\n", p);
    fprintf(gp, "set multiplot layout 2,1 title \"Resonance peaks of the %s gain against ",
            tf_quantity_word(o->quantity));
    tf_gp_text(gp, o->spec.name);
    fprintf(gp, "\"\n%sset xlabel \"", o->spec.log ? "set logscale x\n" : "");
    tf_gp_text(gp, o->spec.name);
    fprintf(gp, " (%s)\"\n", unit);
    fprintf(gp, "set ylabel \"peak frequency (Hz)\"\n"
                "plot for [k=1:n] base.\".dat\" index (k-1) using 1:2 with linespoints pt 7 "
                "ps 0.6 lc k title word(names, k) noenhanced\n"
                "set ylabel \"peak gain (dB)\"\n"
                "plot for [k=1:n] base.\".dat\" index (k-1) using 1:3 with linespoints pt 7 "
                "ps 0.6 lc k title word(names, k) noenhanced\n"
                "unset multiplot\n");
    return close_pair(
        fs, ferror(gp) || ferror(dat) ? tf_status_set(err, TF_EIO, "write error") : TF_OK, err);
}

int tf_studyplot_responses(const char *dir, const tf_model *m, const tf_response_set *s, char *err)
{
    const tf_response_col *vc = s->col;
    const double complex *val = s->val;
    const double *ph = s->phase;
    size_t nval = s->nval, nf = s->nf;
    static const char *const titles[TF_RESP_KINDS] = {
        "Apparent mass F/a", "Apparent mass of the body (force mass excluded)",
        "Driving-point mechanical impedance F/v", "Transmissibility a_j/a"};
    static const char *const ylabels[TF_RESP_KINDS] = {"|M| (kg)", "|M_{body}| (kg)", "|Z| (N s/m)",
                                                       "|T|"};
    size_t c0 = 0, i, kk;
    int rc = TF_OK;

    while (c0 < nval && rc == TF_OK) {
        size_t cnt = 1, c;
        double *mag, *phase;
        const char **names;
        char base[64], title[256];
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
            names[c] =
                vc[c0 + c].kind == TF_RESP_TRANSMISSIBILITY ? vc[c0 + c].target : vc[c0 + c].stem;
        snprintf(base, sizeof base, "response_%s", tf_response_stem(vc[c0].kind));
        snprintf(title, sizeof title, "%s, force at %s", titles[vc[c0].kind],
                 m->mass[m->force].name);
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
