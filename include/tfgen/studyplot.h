/* studyplot.h: gnuplot figures of the biodynamic response functions and of parameter sweeps. */
#ifndef TFGEN_STUDYPLOT_H
#define TFGEN_STUDYPLOT_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/model.h"
#include "tfgen/peaks.h"
#include "tfgen/response.h"
#include "tfgen/sweep.h"

/*
 * The figures follow the conventions of figures.h: a script BASE.gp and
 * its data BASE.dat in a directory (created with its missing parents); the
 * script starts with the variable `term` (pngcairo by default, pdfcairo or
 * svg: gnuplot -e 'term="svg"' BASE.gp), reads BASE.dat by relative path and
 * writes BASE.png/.pdf/.svg beside itself; numbers have 17 significant
 * digits.  Both files are written atomically (outfile.h) and renamed only
 * when both are complete.  The style is that of figures.h (gpscript.h's
 * terminal, palette, grid, legends above the panels and peak labels).
 * Texts are plain: they are shown as written, markup characters included.
 * With nothing to draw a writer writes no file (not even the directory)
 * and returns TF_ENODATA with a message that says why.
 */

/* One response-function figure: magnitude above phase on a log frequency
 * axis, one curve per value, peaks marked. */
typedef struct {
    const char *base;        /* file name without extension: "response_apparent_mass" */
    const char *title;       /* figure title */
    const char *ylabel;      /* magnitude axis label, with the unit */
    int log_mag;             /* magnitude on a log axis */
    size_t nval;             /* curves */
    const char *const *name; /* nval curve names, the legend (spaces: '_' in the data's header) */
    const double *f;         /* nf frequencies, Hz */
    size_t nf;
    const double *mag;          /* nf x nval magnitudes (mag[i * nval + c]) */
    const double *phase;        /* nf x nval phases, degrees */
    const tf_peak *const *peak; /* nval arrays of npeak[c] peaks (omega rad/s, mag_db) */
    const size_t *npeak;
} tf_studyplot_curves;

/* Writes one response figure into dir; source names the model in the
 * script's header. */
int tf_studyplot_response(const char *dir, const char *source, const tf_studyplot_curves *c,
                          char *err);

/* Writes one figure per function of s (tf_response_tabulate with values;
 * the transmissibility's targets in one figure) into dir:
 * response_<stem>.gp and .dat, magnitude above phase, peaks marked. */
int tf_studyplot_responses(const char *dir, const tf_model *m, const tf_response_set *s, char *err);

/* Writes sweep.gp and sweep.dat into dir: each output's peak frequencies
 * (Hz) above their gains (dB) against the parameter's value, one line per
 * (output, peak number); names[k] names output k. */
int tf_studyplot_sweep(const char *dir, const tf_model *m, const char *const *names, size_t p,
                       const tf_sweep_opts *o, const tf_sweep_row *row, size_t nrow, char *err);

#endif
