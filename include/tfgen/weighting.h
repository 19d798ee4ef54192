/* weighting.h: the ISO 2631-1 frequency weightings as exact analog filters (ISO 8041-1). */
#ifndef TFGEN_WEIGHTING_H
#define TFGEN_WEIGHTING_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/lti.h"

/*
 * Each weighting is the product of four factors of ISO 8041-1:2017
 * (section 5, Formulae (1)-(5); the same as ISO 2631-1:1997 Annex A), with
 * s = j 2 pi f and w_i = 2 pi f_i:
 *
 *   band-limiting high pass  H_h = s^2 / (s^2 + s w1/Q1 + w1^2)
 *   band-limiting low pass   H_l = w2^2 / (s^2 + s w2/Q2 + w2^2)
 *   a-v transition           H_t = K (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)
 *   upward step              H_s = (w5/w6)^2 (1 + s/(Q5 w5) + s^2/w5^2)
 *                                            / (1 + s/(Q6 w6) + s^2/w6^2)
 *
 * Q1 = Q2 = 1/sqrt(2) (second-order Butterworth) throughout.  A corner at
 * infinity removes its term: f3 = inf leaves the numerator of H_t at 1,
 * f3 = f4 = inf removes H_t, f5 = f6 = inf removes H_s.
 *
 *   W    f1    f2    f3    f4    Q4    f5      Q5    f6    Q6    K      use
 *   Wb   0.4   100   16    16    0.55  2.5     0.9   4     0.95  1.024  vertical, rail (ISO 2631-4)
 *   Wc   0.4   100   8     8     0.63  inf     -     inf   -     1      seat back x
 *   Wd   0.4   100   2     2     0.63  inf     -     inf   -     1      horizontal x, y
 *   We   0.4   100   1     1     0.63  inf     -     inf   -     1      rotational
 *   Wf   0.08  0.63  inf   0.25  0.86  0.0625  0.80  0.10  0.80  1      motion sickness
 *   Wj   0.4   100   inf   inf   -     3.75    0.91  5.32  0.91  1      head, recumbent
 *   Wk   0.4   100   12.5  12.5  0.63  2.37    0.91  3.35  0.91  1      vertical z
 *
 * (Hz; Q dimensionless.)  Source: ISO 8041-1:2017 Table 3, cross-checked in
 * two independent reproductions: the Larson Davis HVM200 Reference Manual,
 * Table 3.1 "Parameters and transfer functions of the frequency weightings
 * (source: ISO 8041)", and the ISO 8041-1 transcription of the phonometry
 * project (vibration module, Table 3); the values agree digit for digit.
 * ISO 2631-4 prints Q1 of Wb rounded; ISO 8041-1 states 1/sqrt(2) exactly.
 */
typedef enum {
    TF_WEIGHT_NONE = 0, /* the identity: no filter */
    TF_WEIGHT_B,
    TF_WEIGHT_C,
    TF_WEIGHT_D,
    TF_WEIGHT_E,
    TF_WEIGHT_F,
    TF_WEIGHT_J,
    TF_WEIGHT_K
} tf_weighting;

#define TF_WEIGHTING_COUNT 8 /* including TF_WEIGHT_NONE */

/* The parameters of one weighting, as in the table above (INFINITY for a
 * corner at infinity). */
typedef struct {
    const char *name; /* "Wk", ..., "none" */
    double f1, f2, f3, f4, q4, f5, q5, f6, q6, k;
} tf_weighting_params;

/* The parameters of w (a static table; never NULL for a valid w). */
const tf_weighting_params *tf_weighting_get(tf_weighting w);

/* The name of w: "Wb" ... "Wk", or "none". */
const char *tf_weighting_name(tf_weighting w);

/* Parses a weighting name, case-insensitively: "Wk", "wk", "none".
 * TF_EINPUT, naming the accepted values, for anything else. */
int tf_weighting_parse(const char *name, tf_weighting *w, char *err);

/* The weighting's frequency response at f_hz (> 0), evaluated from the
 * factored s-domain form above (an independent path from the state space).
 * TF_WEIGHT_NONE gives 1. */
double complex tf_weighting_eval(tf_weighting w, double f_hz);

/* The gain 20 log10 |W| in dB at f_hz (> 0), finite at every such f: where
 * |tf_weighting_eval| is a normal double it is its logarithm; beyond (below
 * 1e-308, or the factored product overflowing in between, which happens
 * past about 1e-154 Hz and 1e154 Hz) the sum of the factors' gains, each
 * taken in logarithms.  0 for TF_WEIGHT_NONE. */
double tf_weighting_db(tf_weighting w, double f_hz);

/* d ln W / d ln s at s = j 2 pi f_hz, from the same factored form: its real
 * part is the slope d ln|W| / d ln w of the gain (what a peak search on a
 * weighted response adds), its imaginary part that of the phase in
 * radians.  0 for TF_WEIGHT_NONE. */
double complex tf_weighting_dlog(tf_weighting w, double f_hz);

/* The phase of tf_weighting_eval(w, f_hz) in degrees, continuous in f
 * (the sum of the factors' phases, so it never wraps): +180 at f -> 0 for
 * the band-limited weightings, falling through 0 to -270 (Wb, Wk, ...) as
 * f -> infinity.  0 for TF_WEIGHT_NONE. */
double tf_weighting_phase_deg(tf_weighting w, double f_hz);

/* The number of states of the filter: 2 per second-order factor present
 * (Wk 8, Wb 8, Wf 8, Wc Wd We Wj 6, none 0). */
size_t tf_weighting_order(tf_weighting w);

/*
 * The filter as a single-input single-output state space, n =
 * tf_weighting_order(w) states: a cascade of its second-order sections,
 * each realized with states scaled by its natural frequency (z1' = w z2,
 * z2' = -w z1 - (w/Q) z2 + w u) so that no entry is of the order of w^2
 * (w2^2 is 4e5 rad^2/s^2 for f2 = 100 Hz).  The caller frees *out.
 */
int tf_weighting_ss(tf_weighting w, tf_lti **out, char *err);

/*
 * Connects the filter w in series with outputs of sys: the result has the
 * p outputs of sys unchanged, followed by one weighted output for each k
 * with which[k] != 0 (all of them when which is NULL), in order.  The
 * states are those of sys followed by one filter's states per weighted
 * output, so A is block lower triangular.  A feedthrough d of sys (the
 * forced mass's 1/m in an acceleration) passes through the filter like
 * any other input term.  With TF_WEIGHT_NONE the weighted outputs are
 * copies.  The caller frees *out.
 */
int tf_weighting_series(const tf_lti *sys, tf_weighting w, const unsigned char *which, tf_lti **out,
                        char *err);

#endif
