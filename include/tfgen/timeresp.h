/* timeresp.h: impulse and sine responses, exact at the samples, by the matrix exponential. */
#ifndef TFGEN_TIMERESP_H
#define TFGEN_TIMERESP_H

#include <stddef.h>

#include "tfgen/model.h"
#include "tfgen/ss.h"

/*
 * The response of every output of a state space (displacement, velocity,
 * acceleration) to a force at the force mass, from rest, at the n samples
 * t_k = k tmax / (n - 1), k = 0, 1, ..., n - 1 (so that t_k is the double
 * nearest k dt when tmax is a multiple of dt: 0.003, not 3 * 0.001):
 *
 *   impulse  u(t) = delta(t) (1 N s): x(t) = e^(At) b for t > 0; the values
 *            at t = 0 are the right limits t -> 0+ (x = b: the force mass
 *            starts with velocity 1/m), and the impulse itself, which puts
 *            delta(t)/m into the force mass's acceleration, is not sampled;
 *   sine     u(t) = amp sin(2 pi freq t) from x(0) = 0.  The state is
 *            augmented with the oscillator (s, c)' = w (c, -s) that
 *            generates sin(wt) exactly, so one exponential covers both.
 *
 * With the (augmented) state matrix F, Phi = e^(F dt) is computed once
 * (tf_expm) and the samples follow by x(k+1) = Phi x(k).  The rigid-body motion of a floating body
 * (momentum and centre of mass) is added in closed form and only the elastic rest is propagated
 * (timeresp.c says why).  Nothing is integrated: each sample is exact up to rounding.
 *
 * Velocity is the state's velocity entry, acceleration the velocity row of
 * A x + b u (for the force mass it includes u/m).  A floating body drifts:
 * after an impulse its displacement grows as t / M_total (the momentum of
 * the impulse carries the whole body), which is physics, not error.
 */

typedef enum { TF_INPUT_IMPULSE, TF_INPUT_SINE } tf_input_kind;

typedef struct {
    tf_input_kind kind;
    double amp;     /* N (sine only) */
    double freq_hz; /* Hz, > 0 (sine only) */
} tf_input;

/* The defaults of the command line (the paper is silent on the frequency
 * and the time span; README "Time responses" says why these values). */
#define TF_SINE_AMP_DEFAULT  15.0 /* N: the paper's amplitude */
#define TF_SINE_FREQ_DEFAULT 5.0  /* Hz: in the body's 4-8 Hz resonance band */
#define TF_TMAX_DEFAULT      2.0  /* s */
#define TF_DT_DEFAULT        1e-3 /* s */

/* More samples than this are refused, not allocated or printed. */
#define TF_MAX_SAMPLES 10000000u

/* tmax counts as a multiple of dt when tmax/dt is within this (relative)
 * of an integer: decimal steps such as 0.001 are not exact in binary. */
#define TF_TIME_MULTIPLE_TOL 1e-9

/* The number of samples n = round(tmax / dt) + 1 of t = 0, dt, ..., tmax.
 * TF_EINPUT unless dt > 0, tmax > 0, both finite, tmax is a multiple of dt
 * (TF_TIME_MULTIPLE_TOL) and n <= TF_MAX_SAMPLES. */
int tf_timeresp_samples(double tmax, double dt, size_t *n, char *err);

/* A response in progress: the state and the exponentials, sized once. */
typedef struct tf_timeresp tf_timeresp;

/* Prepares the response of ss (the state space of model m, whose link graph
 * tells which part floats) to the input in at ns >= 2 samples from 0 to
 * tmax seconds (the step is tmax / (ns - 1)).  It keeps no pointer into ss
 * or in.  Free it with tf_timeresp_free. */
int tf_timeresp_alloc(const tf_model *m, const tf_ss *ss, const tf_input *in, double tmax,
                      size_t ns, tf_timeresp **out, char *err);

/* Frees a response; NULL is a no-op. */
void tf_timeresp_free(tf_timeresp *w);

/* The mass (kg) of the floating part that the force moves as a whole, or 0
 * when the force's part is linked to ground (no rigid-body motion). */
double tf_timeresp_rigid_mass(const tf_timeresp *w);

/*
 * Computes the next sample (the first call gives t = 0): *t in s, *force
 * the input force u(t) in N (0 for the impulse; its delta at t = 0 is not a
 * number), and y[3 k + q] for output k and quantity q (TF_DISP m, TF_VEL
 * m/s, TF_ACC m/s^2; per 1 N s of impulse for the impulse response).
 * TF_ENUMERIC if the state overflows.
 */
int tf_timeresp_next(tf_timeresp *w, double *t, double *force, double *y, char *err);

/* Bits of a quantity selection: (1u << TF_DISP) | (1u << TF_VEL) | ... */
#define TF_TIME_ALL_QUANTITIES 7u

/*
 * The whole response of ss to in at ns samples from 0 to tmax, one row of
 * 3 + 3 p numbers a sample: t (s), the input force (N), the centre of
 * mass of the floating part the force moves (m; 0 when that part is
 * grounded: the rigid-body drift, in closed form), then per output disp,
 * vel, acc as tf_timeresp_next gives them.  *out is new (free()).
 */
int tf_timeresp_history(const tf_model *m, const tf_ss *ss, const tf_input *in, double tmax,
                        size_t ns, double **out, char *err);

#endif
