/* figures.h: gnuplot scripts and data that reproduce the paper's Figures 20-23. */
#ifndef TFGEN_FIGURES_H
#define TFGEN_FIGURES_H

#include "tfgen/freqresp.h"
#include "tfgen/gpscript.h"
#include "tfgen/model.h"
#include "tfgen/paper.h"
#include "tfgen/ss.h"

/*
 * tf_figures_write writes into a file set's directory (gpscript.h):
 *
 *   fig20_bode.gp, fig20_bode.dat, fig20_peaks.dat [, fig20_printed.dat]
 *       the Bode plot of every output: gain (dB) above phase (degrees) on a
 *       shared log axis in rad/s, as MATLAB's bode, peaks marked; the
 *       printed transfer functions as dashed curves when the script's
 *       variable `printed` is 1 (only written when paper coefficients for
 *       an output exist);
 *   figNN_<output>_tf.gp (NN: the paper's figure, 21 seat, 22 head, 23
 *       lumbar, for an output it prints; the next free number from 21 up
 *       for any other output, in output order)
 *       the output's transfer function typeset as a fraction, coefficients
 *       rounded to the digits the paper prints for them where the paper's
 *       printed form has the model's degrees (the paper's model), else to 4
 *       (MATLAB's short format), exact zeros left out, a leading 1 unwritten.
 *       Printed forms (fig20_printed.dat) are likewise only the paper's
 *       model's.
 *
 * Every script starts with `term` (pngcairo, pdfcairo or svg) and writes
 * <script name>.png/.pdf/.svg beside itself; data are read by relative path,
 * so `cd DIR && gnuplot fig20_bode.gp` works anywhere.  Data files hold
 * numbers with 17 significant digits and nothing that changes between
 * runs, so a rerun is byte-identical.
 */
typedef struct {
    tf_quantity quantity;
    double fmin_hz, fmax_hz; /* range ends; 0: automatic (tf_peaks_range) */
    size_t points;           /* core grid size before detail */
    const tf_paper *paper;   /* printed coefficients, or NULL */
} tf_figures_opts;

/* Writes the figures of state space ss of model m into the file set fs
 * (see above), whose directory and final renaming are the caller's
 * (gpscript.h): nothing appears unless every figure of a run is complete. */
int tf_figures_write(tf_gpfiles *fs, const tf_model *m, const tf_ss *ss, const tf_figures_opts *o,
                     char *err);

#endif
