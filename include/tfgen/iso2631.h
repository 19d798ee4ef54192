/* iso2631.h: ISO 2631-1 evaluation of weighted acceleration histories, and EU 2002/44/EC ratios. */
#ifndef TFGEN_ISO2631_H
#define TFGEN_ISO2631_H

#include <stddef.h>

/*
 * The quantities of ISO 2631-1:1997, clause 6, of a sampled acceleration
 * a(t_k) (m/s^2; frequency-weighted for the _w values), over the record
 * T = t_last - t_first:
 *
 *   rms     (1/T integral a^2 dt)^(1/2)                          (eq. 1)
 *   peak    max |a(t_k)| over the samples
 *   crest   peak_w / rms_w                                       (6.2.1)
 *   mtvv    max over t0 of the running r.m.s. with linear
 *           integration over tau = 1 s, (1/tau integral_(t0-tau)^t0 a^2 dt)^(1/2)
 *                                                                (eqs. 2, 4)
 *   vdv     (integral a^4 dt)^(1/4), m/s^1.75                    (eq. 5)
 *
 * The integrals are the trapezoidal rule on the samples (half weights at
 * the ends, any spacing), which is what the standard's sums are for
 * uniform sampling.  Why not the exact integral of a piecewise-linear
 * interpolant: the samples are exact values of a smooth response, not of a
 * polygon, and for a band-limited signal sampled well above its content
 * the trapezoidal rule is exact for every component of a^2 and a^4 below
 * the sampling rate (a sine over whole periods with at least 5 samples a
 * period gives A/sqrt(2) and A (3T/8)^(1/4) to rounding), while the
 * polygon's integral carries an O((w h)^2) bias.  The running r.m.s. is
 * evaluated at every sample time t0 with a whole window (t0 - t_first >=
 * tau); its start between two samples is placed by interpolating a^2
 * linearly, the trapezoidal rule's own assumption.  A record shorter than
 * tau has no MTVV (NaN).
 *
 * The daily exposure (ISO 2631-1 Annex B, EU directive 2002/44/EC):
 *
 *   a8    k rms_w (T_exp / 8 h)^(1/2)
 *   vdv8  k vdv (T_exp / T)^(1/4)
 *
 * with the axis multiplying factor k (1.4 for x and y, 1.0 for z, on the
 * seat) and the ratios to the directive's whole-body values: action
 * A(8) = 0.5 m/s^2, limit 1.15 m/s^2; action VDV = 9.1 m/s^1.75, limit
 * 21 m/s^1.75 (Article 3(2)).  ISO 2631-1 6.3 asks for the additional
 * methods (running r.m.s., VDV) when the crest factor is above 9, or when
 * MTVV / rms_w > 1.5 or VDV / (rms_w T^(1/4)) > 1.75: the flags.
 */
#define TF_ISO_TAU_S          1.0  /* s: the "slow" integration time of 6.3.1 */
#define TF_ISO_CREST_LIMIT    9.0  /* 6.2.1 */
#define TF_ISO_MTVV_RATIO     1.5  /* 6.3.3, eq. 6 */
#define TF_ISO_VDV_RATIO      1.75 /* 6.3.3, eq. 7 */
#define TF_EU_A8_ACTION       0.5  /* m/s^2 */
#define TF_EU_A8_LIMIT        1.15 /* m/s^2 */
#define TF_EU_VDV_ACTION      9.1  /* m/s^1.75 */
#define TF_EU_VDV_LIMIT       21.0 /* m/s^1.75 */
#define TF_ISO_EXPOSURE_DEF_H 8.0  /* h: the reference day */

/* One row of the evaluation: NaN where a value is not defined (no
 * unweighted signal, a record shorter than tau, or from a PSD only). */
typedef struct {
    double duration_s; /* T */
    double rms;        /* unweighted r.m.s., m/s^2 */
    double rms_w, peak_w, crest, mtvv, vdv;
    double a8, vdv8;
    double a8_action, a8_limit, vdv_action, vdv_limit; /* ratios to the directive */
    int crest_high, mtvv_high, vdv_high;               /* 6.3: additional methods */
} tf_iso2631_row;

/* A streaming accumulator over nsig signals sampled at common times: its
 * memory is the signals' count times the samples within tau, independent
 * of the record's length.  Free with tf_iso2631_free. */
typedef struct tf_iso2631 tf_iso2631;

int tf_iso2631_alloc(size_t nsig, tf_iso2631 **out, char *err);
void tf_iso2631_free(tf_iso2631 *w);

/* Adds n samples: times t[0..n) (s, increasing, continuing the previous
 * call) and values a[i * nsig + j] of signal j (the layout of
 * tf_foh_run's output, so a simulation block can be passed as it is).
 * TF_EINPUT for a time not after the previous or a non-finite value. */
int tf_iso2631_add(tf_iso2631 *w, const double *t, const double *a, size_t n, char *err);

/*
 * The evaluation of signal weighted (rms_w, peak_w, crest, mtvv, vdv) with
 * signal raw as its unweighted form (rms; raw = (size_t)-1 for none), for
 * an exposure of exposure_h hours (> 0) and axis factor axis_k (> 0).
 * TF_EINPUT with fewer than two samples added or a bad argument.
 */
int tf_iso2631_eval(const tf_iso2631 *w, size_t raw, size_t weighted, double exposure_h,
                    double axis_k, tf_iso2631_row *row, char *err);

/* The row from r.m.s. values alone (a stationary random input given by its
 * PSD): rms, rms_w, a8 and its ratios; the rest NaN, flags 0.  rms may be
 * NaN (none). */
int tf_iso2631_from_rms(double rms, double rms_w, double exposure_h, double axis_k,
                        tf_iso2631_row *row, char *err);

#endif
