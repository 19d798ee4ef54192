/* figures.h: gnuplot scripts and data that reproduce the paper's Figures 20-23. */
#ifndef TFGEN_FIGURES_H
#define TFGEN_FIGURES_H

#include "tfgen/freqresp.h"
#include "tfgen/peaks.h"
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
 *       model's.  Not written when d->tf_skip says why (fig20_bode.gp then
 *       says it too).
 *
 * Every script starts with `term` (pngcairo, pdfcairo or svg) and writes
 * <script name>.png/.pdf/.svg beside itself; data are read by relative path,
 * so `cd DIR && gnuplot fig20_bode.gp` works anywhere.  Data files hold
 * numbers with 17 significant digits and nothing that changes between
 * runs, so a rerun is byte-identical.
 */
typedef struct {
    tf_quantity quantity;
    const tf_paper *paper; /* printed coefficients (their digits), or NULL */
    size_t points;         /* log-spaced frequencies before detail (for the notes) */
    double wmin, wmax;     /* the frequency axis, rad/s */
    const double *w;       /* nw frequencies, rad/s, increasing */
    size_t nw;
    const double *bode;         /* nw x 2p: row i gain (dB) and phase (deg) of each
                                   output, as tf_bode_eval writes them */
    const tf_peak *const *peak; /* p arrays of npeak[k] peaks */
    const size_t *npeak;
    const double *printed;    /* nw x 2p as bode for the printed forms (NaN: none
                                 there), or NULL when no output has one */
    const int *figure;        /* p: the paper's figure of output k's printed form, 0 none */
    const double *const *num; /* p numerators, descending, of degree nzero[k] */
    const size_t *nzero;
    const double *den; /* the common denominator, monic, of degree n */
    size_t n;
    /* Why the typeset transfer functions are left out (a model beyond the
     * coefficient form's limit, TF_COEFF_MAX_STATES of tfgen/zpk.h, or a
     * coefficient beyond a double), or NULL when they are written; then
     * num, nzero, den and n are not read. */
    const char *tf_skip;
    int poles_only; /* the grid's detail is around the poles alone (sparse search) */
    /* A drive's words (drive.h), all NULL for a force at masses: the
     * outputs' labels ("rel:pelvis:lumbar"), what drives them ("motion of
     * seat") and the gain's unit ("m s^{-2} per m s^{-2}"). */
    const char *const *label; /* p labels; ss may then be NULL */
    size_t p;
    const char *input;
    const char *unit;
} tf_figures_data;

/* Writes the figures of the outputs of ss (state space of model m) from
 * the computed d into the file set fs (see above), whose directory and
 * final renaming are the caller's (gpscript.h): nothing appears unless
 * every figure of a run is complete.  It computes nothing. */
int tf_figures_write(tf_gpfiles *fs, const tf_model *m, const tf_ss *ss, const tf_figures_data *d,
                     char *err);

#endif
