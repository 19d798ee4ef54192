/* zpk.h: poles, transmission zeros and gain of each output's transfer function. */
#ifndef TFGEN_ZPK_H
#define TFGEN_ZPK_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/freqresp.h"
#include "tfgen/ss.h"
#include "tfgen/status.h"

/*
 * H_k(s) = gain_k * prod_i (s - zero_k,i) / prod_j (s - pole_j), for the
 * quantity asked for (velocity and acceleration add exact zeros at 0).
 * All outputs share the n poles.  Complex roots come in conjugate pairs,
 * the one with positive imaginary part first.
 */
#define TF_ZPK_WHATLEN 160

typedef struct tf_zpk {
    size_t n;             /* poles: the number of states */
    double complex *pole; /* n, sorted by |p| then by imaginary part, decreasing */
    size_t n_zero_poles;  /* leading poles set to exactly 0 (rigid-body modes, ...) */
    size_t n_floating;    /* floating parts: n_floating double poles among them */
    size_t p;             /* outputs */
    tf_quantity quantity;
    size_t *n_zero;       /* per output: n - reldeg zeros */
    double complex *zero; /* zeros of output k at zero + k * n, sorted as the poles */
    double *gain;         /* per output: the first nonzero Markov parameter */
    size_t *reldeg;       /* per output: relative degree (n - n_zero) */
    int undamped;         /* no damper: poles from K and M (dsyev), zeros put on the axis */
    /* How the reports name what the outputs are per what input; all empty
     * (a force input's words) unless a caller sets them (cli/driverun.c). */
    char (*what)[TF_ZPK_WHATLEN]; /* p: "acceleration / acceleration of the ground", or NULL */
    char (*unit)[TF_ZPK_WHATLEN]; /* p: "(m/s^2)/(m/s^2)", or NULL */
    char in_symbol[8];            /* the input in formulas: "F", "A" ("" is F) */
    char origin_note[200];        /* why the shared poles at 0 are there ("" : the topology) */
    char rough[TF_ERRLEN];        /* tf_zpk_build_rough: why some roots keep the solvers'
                                     values ("" : every one is as tf_zpk_build gives it) */
} tf_zpk;

/* Largest |eigenvalue|, relative to the 1-norm of A, that the topology may
 * declare an exact zero.  A defective double eigenvalue at 0 is perturbed
 * to about sqrt(eps) |A| = 1.5e-8 |A| in floating point (up to 3.5e-9 |A|
 * measured on 600 random models); 1e-6 leaves a wide margin, and the count
 * itself comes from the link graph, so this only catches nonsense. */
#define TF_ZERO_POLE_TOL 1e-6

/*
 * Computes the poles (LAPACKE_dgeevx with balancing), sets the
 * ss->n_zero_poles eigenvalues nearest 0 to exactly 0 (their count comes
 * from the link graph; TF_ENUMERIC if eig finds them far from 0), and for
 * every output the relative degree r and gain from the Markov parameters
 * c A^(k-1) b (structurally exact zeros before the first nonzero one), and
 * the n - r finite zeros: the finite generalized eigenvalues of the system
 * pencil ([A b; c 0], [I 0; 0 0]) (LAPACKE_dggevx with balancing), told
 * apart from the r + 1 infinite ones by that count.  *out is new; free it
 * with tf_zpk_free.
 */
int tf_zpk_build(const tf_ss *ss, tf_quantity q, tf_zpk **out, char *err);

/*
 * tf_zpk_build for where the roots only place a search's grid: a root the
 * refinement on s^2 M + s B + K cannot settle (zpk_refine.c: slow roots
 * the model's assembled K and B do not resolve) keeps the solver's value,
 * within its error bound eps |A| absolute, instead of failing the build;
 * z->rough then says why.  Such roots are not to be printed.
 */
int tf_zpk_build_rough(const tf_ss *ss, tf_quantity q, tf_zpk **out, char *err);

/* The poles alone, as tf_zpk_build computes them, in a form without
 * outputs (p = 0): what the poles report needs, without the zeros, whose
 * failure (slow zeros past their refinement) says nothing of the poles.
 * *out is new; free it with tf_zpk_free. */
int tf_zpk_build_poles(const tf_ss *ss, tf_zpk **out, char *err);

/* Frees a zpk; NULL is a no-op. */
void tf_zpk_free(tf_zpk *z);

/* The factored form of quantity q made from z, a force's displacement form
 * (tf_zpk_build with TF_DISP): the same poles, gains and zeros, and the
 * quantity's exact zeros at 0 first, as tf_zpk_build(ss, q) gives them,
 * without computing a root again.  *out is new (tf_zpk_free); TF_EINPUT
 * when z is not such a form. */
int tf_zpk_for_quantity(const tf_zpk *z, tf_quantity q, tf_zpk **out, char *err);

/* The eigenvalues of the general real n x n matrix a (column-major,
 * overwritten) into w[0..n), by LAPACKE_dgeevx with balancing (permutation
 * and scaling), unsorted; TF_ELAPACK names the failed routine. */
int tf_zpk_eig(double *a, size_t n, double complex *w, char *err);

/* The poles alone, into pole[0..ss->n), as in tf_zpk_build. */
int tf_zpk_poles(const tf_ss *ss, double complex *pole, char *err);

/* The poles as in tf_zpk_build_rough: why[TF_ERRLEN] is "" or says why
 * some keep eig's values. */
int tf_zpk_poles_rough(const tf_ss *ss, double complex *pole, char *why, char *err);

/*
 * The poles of model m (ss = tf_ss_build of its force input) as
 * tf_zpk_poles_rough gives them, at a fraction of the cost for a large
 * model: from the undamped modes (the symmetric M^-1/2 K M^-1/2, dsyevd)
 * each damped pole by Rayleigh-quotient iteration on the sparse pencil
 * s^2 M + s B + K, started from the mode's own frequency and damping.
 * Modes whose iteration fails or reaches another's pole are computed
 * again together, from the pencil projected on them and their
 * neighbours.  The set is kept only when every iteration converged to a
 * pole the assembly resolves, no two coincide, and their sum and product
 * are -trace(M^-1 B) and det K / det M; otherwise (and for a model with a
 * pole at 0 or without dampers) the poles are tf_zpk_poles_rough's, bit
 * for bit.  *modal is 1 when the modal poles are given, 0 when the dense
 * path's are; why as in tf_zpk_poles_rough ("" for the modal poles).
 */
int tf_zpk_poles_modal(const tf_model *m, const tf_ss *ss, double complex *pole, int *modal,
                       char *why, char *err);

/* H_k(jw) evaluated from the factored form (zeros and poles interleaved, so
 * the partial products stay in range). */
double complex tf_zpk_eval(const tf_zpk *z, size_t k, double omega);

/* The continuous phase of H_k(jw) in degrees: arg(gain) plus the sum of the
 * factors' phases, each on the branch continuous over w > 0.  Its limit as
 * w -> 0 is the low-frequency asymptote (-180 for a floating body's
 * displacement), which anchors the unwrapped Bode phase. */
double tf_zpk_phase(const tf_zpk *z, size_t k, double omega);

/* Damping ratio -Re p / |p| of a pole; the caller treats p = 0 as undefined. */
double tf_zpk_zeta(double complex p);

/*
 * The coefficient form of output k, expanded from the factored form in real
 * arithmetic (tf_poly_from_roots): num[0..n_zero[k]] = gain * prod (s - z_i)
 * and den[0..n] = prod (s - p_j), descending powers, den monic.  The exact
 * zero poles make den's lowest n_zero_poles coefficients exactly 0.  num
 * and den are caller-owned.
 */
int tf_zpk_coeffs(const tf_zpk *z, size_t k, double *num, double *den, char *err);

/*
 * The self-check of a coefficient form: the largest relative difference
 * |num(jw)/den(jw) - H(jw)| / |H(jw)| over the nf frequencies omega[]
 * (rad/s) between the coefficient form of each output (num[k], den as from
 * tf_zpk_coeffs; the quantity is already in num) and the Hessenberg
 * state-space response, into maxrel[0..p).  A coefficient form that
 * overflows or is not finite somewhere gives +infinity.
 */
int tf_zpk_coeff_error(const tf_ss *ss, const tf_zpk *z, const double *const *num,
                       const double *den, const double *omega, size_t nf, double *maxrel,
                       char *err);

/* Above this self-check error a coefficient form is reported as
 * ill-conditioned: its printed digits no longer reproduce the model. */
#define TF_COEFF_WARN 1e-6

/*
 * The coefficient form's limit: transfer functions of more states (the
 * denominator's degree) are not expanded into coefficients.  Beyond it a
 * double cannot hold the form meaningfully: on the lightly damped branched
 * chains of bench/branched.py the self-check error passes 1 (no digit
 * left) from 80 to 100 states, and beyond 120 the Horner evaluation itself
 * overflows (terms beyond 1e308 at the model's own frequencies); even a
 * heavily overdamped uniform chain keeps 2 digits at 140.  The factored
 * form (poles, zeros, gain) has no such limit.
 */
#define TF_COEFF_MAX_STATES 120

/*
 * TF_OK when a model of n_mass masses whose transfer functions have
 * `states` poles may be expanded into coefficients (states at most
 * TF_COEFF_MAX_STATES); else TF_EINPUT with a message naming the model
 * (its source), its size and the limit.
 */
int tf_zpk_coeffs_allowed(const char *source, size_t n_mass, size_t states, char *err);

#endif
