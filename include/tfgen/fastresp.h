/* fastresp.h: fast frequency response from the factored (zpk) form, validated against Hessenberg.
 */
#ifndef TFGEN_FASTRESP_H
#define TFGEN_FASTRESP_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/ss.h"
#include "tfgen/zpk.h"

/*
 * The displacement responses H_k(jw) = c_k (jwI - A)^-1 b of all p outputs
 * (as tf_freqresp_eval), evaluated from the poles, zeros and gains
 * (tf_zpk_build): the poles once for all outputs, roots grouped into real
 * quadratics (s^2 + q1 s + q0, so that s = jw costs one complex multiply per
 * pair), products kept in range by powers of two.  The continuous phase
 * (the branch of tf_zpk_phase) comes from the same products by counting
 * their turns around the origin, with one atan2 per product instead of one
 * per root.
 *
 * The factored form is used only when it agrees with the Hessenberg solve
 * (TF_FREQ_HESS) within TF_FAST_CHECK_TOL at check frequencies: log-spaced
 * over the range the caller names, plus every pole's and every zero's
 * damped frequency |Im r| inside it (where the factored form is most
 * sensitive to errors in the roots).  Otherwise, and at frequencies within
 * TF_FAST_NEAR_POLE of a pole, the workspace answers with the Hessenberg
 * solve: results and errors (TF_ENUMERIC at a pole) are then exactly
 * tf_freqresp's.
 */
typedef struct tf_fastresp tf_fastresp;

/* Largest relative difference from the Hessenberg solve at a check frequency
 * for the factored form to be used: 100 times the ~1e-12 that rounding in
 * either method reaches on lightly damped models, and the accuracy that
 * tfgen promises for a printed response. */
#define TF_FAST_CHECK_TOL 1e-10

/* Log-spaced check frequencies (besides the roots' damped frequencies). */
#define TF_FAST_CHECK_POINTS 64

/* Models above this many states use the Hessenberg solve without trying
 * the factored form: the check would cost O(n^3) (n check frequencies of
 * O(n^2) each), and the roots of large models are rarely accurate enough. */
#define TF_FAST_MAX_STATES 120

/* A frequency whose distance |jw - p| to a pole is below TF_FAST_NEAR_POLE
 * times (|p| + w) is left to the Hessenberg solve: there an error of
 * eps |p| in the computed pole would already cost 1e-10 relative. */
#define TF_FAST_NEAR_POLE 1e-6

/* Sweeps of at least this many frequencies are split over two threads. */
#define TF_FAST_THREAD_MIN 20000

/*
 * Builds a workspace for ss (which may be freed afterwards): the Hessenberg
 * workspace, and the factored form when tf_zpk_build succeeds, checked on
 * [wmin, wmax] rad/s (0 < wmin <= wmax).  A factored form that cannot be
 * built or fails the check is not an error: the workspace then uses the
 * Hessenberg solve, and tf_fastresp_note says why.  Errors are those of
 * tf_freqresp_alloc (and TF_EINPUT for a bad range).  Free with
 * tf_fastresp_free.
 */
int tf_fastresp_alloc(const tf_ss *ss, double wmin, double wmax, tf_fastresp **out, char *err);

/* Frees a workspace; NULL is a no-op. */
void tf_fastresp_free(tf_fastresp *f);

/* 1 when responses come from the factored form, 0 from the Hessenberg solve. */
int tf_fastresp_is_fast(const tf_fastresp *f);

/* 1 when the continuous phase is available (the factored form was built,
 * whether or not it passed the check: the phase reference needs only to be
 * well within 180 degrees). */
int tf_fastresp_has_phase(const tf_fastresp *f);

/* The displacement's factored form the workspace was built from, whether
 * or not it passed the check (owned by f), or NULL when none was built. */
const tf_zpk *tf_fastresp_zpk(const tf_fastresp *f);

/* The largest relative difference found at the check frequencies (0 when no
 * check ran), and how many check frequencies were compared. */
double tf_fastresp_check_error(const tf_fastresp *f);
size_t tf_fastresp_check_count(const tf_fastresp *f);

/* One line saying which path is used and why (owned by f). */
const char *tf_fastresp_note(const tf_fastresp *f);

/* Evaluates the p displacement responses at w rad/s (w > 0) into h[0..p);
 * errors as tf_freqresp_eval. */
int tf_fastresp_eval(tf_fastresp *f, double omega, double complex *h, char *err);

/*
 * Evaluates at nf frequencies omega[0..nf) into h (nf x p, h[i * p + k]) and,
 * when phase is not NULL (and tf_fastresp_has_phase), the continuous phase
 * of each displacement response in degrees into phase (same layout).  Sweeps
 * of TF_FAST_THREAD_MIN frequencies or more run on two threads.  On an
 * error the message names the lowest failing frequency.
 */
int tf_fastresp_sweep(tf_fastresp *f, const double *omega, size_t nf, double complex *h,
                      double *phase, char *err);

#endif
