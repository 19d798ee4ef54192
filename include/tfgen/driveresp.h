/* driveresp.h: the frequency response and the factored form of a drive's outputs (drive.h). */
#ifndef TFGEN_DRIVERESP_H
#define TFGEN_DRIVERESP_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/drive.h"
#include "tfgen/peaks.h"
#include "tfgen/weighting.h"
#include "tfgen/zpk.h"

/* A workspace for one drive and one quantity; it holds a pointer to d,
 * which must outlive it.  Free with tf_driveresp_free. */
typedef struct tf_driveresp tf_driveresp;

int tf_driveresp_alloc(const tf_drive *d, tf_quantity q, tf_driveresp **out, char *err);
void tf_driveresp_free(tf_driveresp *w);

/*
 * y_k / u at w rad/s (w > 0) for the p outputs into h[0..p): per newton of
 * a force input, per m/s^2 of a motion, in the quantity's unit (N for
 * forces).  The held body's sparse solve (sparse.h; the drive needs no
 * dense state space): one factorisation of K_h - w^2 M + jw B_h and two
 * right-hand sides, the driven links' forces per unit support motion
 * (absolute coordinates) and w^2 M 1 less the undriven links to the frame
 * (coordinates relative to the support, r = z - 1, free of the
 * cancellation of a relative motion at low frequency).  Each output is a
 * constant plus a functional of either solve, certified by its error bound
 * (tf_sparse_certify); the smaller bound's value is returned.  A force
 * input holds the body at the force's mass f instead and divides every
 * output by D_f = -w^2 m_f + k_f + jw c_f + the body's reaction to a unit
 * motion of f.  TF_ENUMERIC with a message naming the output where neither
 * bound is within TF_SPARSE_ACCEPT (close to a pole of an undamped body, or
 * a cancellation beyond double precision in both coordinates); errors of
 * tf_sparse_eval otherwise.
 */
int tf_driveresp_eval(tf_driveresp *w, double omega, double complex *h, char *err);

/* With on, an output below DBL_MIN (1e-308, about -6150 dB: the far end of
 * a long chain at high frequency) comes out of tf_driveresp_eval as NaN
 * and the others are answered, instead of TF_ENUMERIC for the whole
 * frequency; the default is off.  As tf_sparse_mark_tiny. */
void tf_driveresp_mark_tiny(tf_driveresp *w, int on);

/* Forgets the held body's factors and the latest answers, as
 * tf_sparse_forget: what follows depends on nothing before. */
void tf_driveresp_forget(tf_driveresp *w);

/*
 * As tf_driveresp_eval, and also dlog[k] = d ln y_k / d ln w (complex; its
 * real part is the slope of the gain in ln|y| per ln w) from the same
 * solves: with A = K_h - w^2 M + jw B_h, A dz/dw = f'(w) - A'(w) z for each
 * right-hand side f (f' = j c_d in absolute coordinates, 2 w M 1 - j c_g in
 * relative ones: tf_sparse_set_drhs), then each output's terms (ck + jw cc)
 * z differentiated, its factor's d ln / d ln w added and, for a force, D_f's
 * subtracted.  The derivatives steer a search, whose gains are the
 * certified values; they are not certified.  Needs no dense state space.
 */
int tf_driveresp_eval_deriv(tf_driveresp *w, double omega, double complex *h, double complex *dlog,
                            char *err);

/* A peaks.h tf_gain_fn for ctx = a tf_driveresp: the certified gain, and
 * the slope of tf_driveresp_eval_deriv. */
int tf_driveresp_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err);

/*
 * The uncertified gain functions of a sloped search (peaks.h
 * tf_peaks_search_sloped) for ctx = a tf_driveresp: the same two
 * right-hand sides and their derivatives, each output's value from the
 * coordinates whose terms cancel less (the sum of the terms' moduli over
 * the value's modulus) instead of the smaller certified bound, which would
 * cost a solve per output.  tf_driveresp_grid_gain solves once, unrefined
 * (TF_SPARSE_UNREFINED), for all outputs at a frequency (the grid's gains
 * and slopes); tf_driveresp_step_gain refines (a refinement step's
 * slope).  TF_ENUMERIC at a zero pivot or a gain that is not finite.
 */
int tf_driveresp_grid_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err);
int tf_driveresp_step_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err);

/* Those uncertified values of every output into h[0..p) and their
 * d ln y_k / d ln w into dlog[0..p): from one unrefined solve
 * (TF_SPARSE_UNREFINED) with rough, else refined, for a search of
 * functions made of several outputs (response.h's motion input). */
int tf_driveresp_estimate(tf_driveresp *w, double omega, int rough, double complex *h,
                          double complex *dlog, char *err);

/*
 * The peaks of every output of drive d for quantity q, through the ISO
 * 2631-1 weighting wt (TF_WEIGHT_NONE: none), by the sloped search of
 * peaks.h (tf_peaks_search_sloped) on the held body's sparse solves: the
 * range, the grid's detail and each peak's nearest pole from the poles
 * alone (eig of the held body's state space for a motion, of the model's
 * for a force; no zero is computed), the grid's gains and slopes from
 * tf_driveresp_grid_gain, every kept value certified (tf_driveresp_gain).
 * g and names as tf_peaks_search.  Needs d's dense state spaces (for the
 * poles).  *out is new (sparse = 2); free with tf_peaks_set_free.
 */
int tf_driveresp_peaks(const tf_drive *d, tf_quantity q, tf_weighting wt, const tf_grid *g,
                       const char *const *names, tf_peaks_set **out, char *err);

/*
 * The peaks of drive d as --peaks and --sweep search them (arguments as
 * tf_driveresp_peaks): below TF_PEAKS_SPARSE_MIN held masses on the grid
 * of the factored form's poles and zeros (tf_drive_zpk,
 * tf_peaks_search_fn), from there by tf_driveresp_peaks, which needs no
 * zeros; so does a small drive whose factored form cannot be had to
 * working precision (TF_ENUMERIC: a stiff damper's slow roots).
 */
int tf_driveresp_search(const tf_drive *d, tf_quantity q, tf_weighting wt, const tf_grid *g,
                        const char *const *names, tf_peaks_set **out, char *err);

/*
 * tf_driveresp_search with the factored form z already built (the figures
 * also typeset it): on z's grid (tf_peaks_search_fn) when z is not NULL,
 * by tf_driveresp_peaks when it is.
 */
int tf_driveresp_search_zpk(const tf_drive *d, tf_quantity q, tf_weighting wt, const tf_zpk *z,
                            const tf_grid *g, const char *const *names, tf_peaks_set **out,
                            char *err);

/*
 * The factored form of every output for quantity q: the poles are the held
 * body's (eig of its state space, its rigid-body poles exactly 0) and, for
 * a motion input, as many more exact poles at 0 as the outputs' largest
 * inverse power of s asks for (a displacement per acceleration has two);
 * each output's zeros are those of its force-model row, its factor's
 * -k/c, and exact zeros at 0 for what its power and its row's motion at 0
 * leave over (a relative motion within a floating body has two).  The
 * gain is the ratio of the force model's.  Free with tf_zpk_free.
 */
int tf_drive_zpk(const tf_drive *d, tf_quantity q, tf_zpk **out, char *err);

#endif
