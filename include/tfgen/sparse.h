/* sparse.h: frequency response of large models by a sparse second-order solve. */
#ifndef TFGEN_SPARSE_H
#define TFGEN_SPARSE_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/model.h"

/*
 * For each frequency w > 0 this solves the second-order system
 *
 *   (K - w^2 M + jw B) z = e_force        (a unit force, 1 N, on the force mass)
 *
 * and reads the displacement responses h_k = z[output k] (m/N), the same
 * quantities as tf_freqresp_eval's c_k (jwI - A)^-1 b.  M is diagonal, K
 * and B are assembled straight from the links into a compressed-column
 * matrix (SI values, tf_model_link_k/_c), never as dense matrices: memory
 * and work per frequency grow with the number of links, not with n^2.
 *
 * Why KLU (SuiteSparse) and not UMFPACK.  A netlist's matrix is
 * circuit-like: a few nonzeros a column, and on chains and trees almost no
 * fill under a minimum-degree order.  KLU was written for the matrices of
 * circuit simulation (SPICE-like simulators use it): a permutation to block
 * triangular form (BTF), which splits parts of the model that share no
 * link, then AMD on each block, once for all frequencies (the pattern of
 * K - w^2 M + jw B does not depend on w); a left-looking sparse LU without
 * supernodes, so there is no dense-kernel overhead on factors this sparse.
 * UMFPACK reuses a symbolic analysis too, but each numeric factorisation
 * searches pivots again inside dense frontal matrices, whose BLAS kernels
 * pay off on matrices with large fronts (3-D meshes), not on these.
 *
 * Most frequencies need no pivot search at all: the matrix is complex
 * symmetric, and in KLU's fill-reducing order an L D L' factorisation
 * without pivoting (numeric/ldl.h, on a pattern analysed once) costs two
 * thirds of klu_zl_refactor's work, its solve 60% of klu_zl_solve's, and
 * depends on its frequency alone.  Each solve on those factors is judged
 * by its backward error, and a frequency where it is above 64 eps, or
 * where a pivot is 0, is factored again by KLU with pivoting (sparse.c).
 *
 * Why 64-bit indices (klu_zl_*).  The target of 10^6 masses and 10^7
 * links gives up to 2.1e7 nonzeros, within a 32-bit int, but the factors of
 * a looped network can fill beyond 2^31 entries, where klu_z_* would stop
 * with KLU_TOO_LARGE; the wider index costs 4 bytes more per entry against
 * the 16 bytes of each complex value.
 *
 * Accuracy is componentwise, as on the Hessenberg path: after the solve, the
 * residual e_force - (K - w^2 M + jw B) z is formed from the links in
 * difference form, sum of (k + jwc)(z_i - z_j), so that a rigid motion
 * common to two masses cancels exactly, and the correction is solved with
 * the same factors, until no output changes (in its last bits, or at the
 * noise floor the condition number sets).  Then every output is certified
 * by a first-order bound on its error (one more solve, for all outputs at
 * once); where a bound is above 1e-8 relative, even after a fresh
 * factorisation with pivoting, the frequency is refused (TF_ENUMERIC)
 * rather than answered with noise: within about 1e-7 relative of a pole of
 * an undamped model, or, on a floating model, more than about 10^7 times
 * below its lowest elastic mode, where K - w^2 M is singular to working
 * precision (sparse.c gives the reasons).
 */

/* The largest relative error bound of an answer (sparse.c gives the
 * reasons for the value): a bound above it refuses the answer. */
#define TF_SPARSE_ACCEPT 1e-8

/* A workspace for one model, its outputs and its force, sized once; it
 * holds no pointer into the model, which may be freed first.  One thread
 * uses a workspace at a time; separate workspaces (each with its own
 * factors) may sweep parts of a grid in parallel.  Free with
 * tf_sparse_free. */
typedef struct tf_sparse tf_sparse;

/*
 * Validates the model (masses > 0, links between existing masses with
 * finite k, c >= 0, not both 0; the force and the p outputs existing
 * masses), assembles K, B and M in compressed columns, and runs KLU's
 * symbolic analysis (BTF, AMD).  output[0..p) are mass indices.  On
 * success *out is a new workspace the caller frees with tf_sparse_free;
 * otherwise *out is NULL and err says why (TF_EINPUT, TF_ENOMEM, or
 * TF_ELAPACK for a KLU failure).
 */
int tf_sparse_alloc(const tf_model *m, const size_t *output, size_t p, tf_sparse **out, char *err);

/* Frees a workspace; NULL is a no-op. */
void tf_sparse_free(tf_sparse *w);

/*
 * The displacement responses of the p outputs at w rad/s into the caller's
 * h[0..p).  TF_EINPUT for w not finite and > 0 or so high that w^2 m
 * overflows; TF_ENUMERIC at a pole (a zero pivot) or where an output's
 * error bound is too large (see above).  No allocation, except when the
 * unpivoted factors do not serve and KLU factors with pivoting.
 */
int tf_sparse_eval(tf_sparse *w, double omega, double complex *h, char *err);

/* Evaluates at nf frequencies omega[0..nf) into h (nf x p, h[i * p + k]);
 * stops at the first frequency that fails, with its message. */
int tf_sparse_sweep(tf_sparse *w, const double *omega, size_t nf, double complex *h, char *err);

/*
 * As tf_sparse_eval, and also the derivatives dh[0..p) = dh_k/dw (m/N per
 * rad/s) from the same factors: A(w) z = f gives A dz/dw = f'(w) + (2 w M
 * - j B) z, one more solve and one correction from its residual; f' is 0
 * (the unit force, or a right-hand side set by tf_sparse_set_rhs alone)
 * unless tf_sparse_set_drhs gave it.  The derivative is
 * not certified as h is: it is for slopes (peaks.h), whose root the gain
 * itself then checks.  The first call allocates two vectors of n complex
 * values, kept for later calls.
 */
int tf_sparse_eval_deriv(tf_sparse *w, double omega, double complex *h, double complex *dh,
                         char *err);

/*
 * With on nonzero, the certified evaluations that follow (tf_sparse_eval,
 * tf_sparse_sweep, tf_sparse_eval_deriv) give an output below DBL_MIN
 * (1e-308 m/N, a far mass at high frequency, where a double keeps fewer
 * significant bits the smaller it is) as NaN instead of refusing the
 * frequency, and answer the other outputs, certified as ever: for a table
 * that leaves such a cell empty and says so (bode.h).  An output exactly
 * 0 with a zero bound (a part the force cannot reach) stays 0.
 */
void tf_sparse_mark_tiny(tf_sparse *w, int on);

/*
 * Forgets the factors and the latest solution.  Every frequency is
 * factored afresh (unpivoted, or with pivoting where that fails), except
 * on a model whose fill keeps KLU's refactorisation (sparse.c), where a
 * pivot order carries over from one frequency to the next; forgetting
 * drops it, so that what follows depends on nothing the workspace did
 * before.  Work shared out between two workspaces in whatever order their
 * threads take it (peaks.c) then has the same answers, bit for bit,
 * whichever workspace took it.
 */
void tf_sparse_forget(tf_sparse *w);
/* Flags of tf_sparse_eval_uncertified. */
#define TF_SPARSE_REPIVOT   1 /* factor with pivoting, not unpivoted first */
#define TF_SPARSE_UNREFINED 2 /* one solve, without the refinement */

/*
 * As tf_sparse_eval (dh NULL) or tf_sparse_eval_deriv, refined alike but
 * not certified: TF_ENUMERIC only at a zero pivot.  The certificate costs
 * one more solve for every output; a search that only compares gains on a
 * grid (peaks.h) uses this and certifies, by tf_sparse_certify, the few
 * answers it keeps.  flags is 0 or a sum of: TF_SPARSE_REPIVOT, the
 * matrix factored with pivoting instead of without it first
 * (a second chance for an answer whose certificate failed, which
 * tf_sparse_eval takes by itself); TF_SPARSE_UNREFINED, the solve alone,
 * backward stable but without the refinement's componentwise accuracy
 * (for the gains of a search grid, which only pick where to refine).
 */
int tf_sparse_eval_uncertified(tf_sparse *w, double omega, int flags, double complex *h,
                               double complex *dh, char *err);

/*
 * Certifies a linear combination of the outputs of the latest evaluation
 * (which must be at omega; TF_EINPUT otherwise): *val = sum over k of
 * wt[k] h_k (wt[0..p), one weight an output) and *bound its first-order
 * error bound relative to |val| (as tf_sparse_eval bounds each output:
 * see TF_SPARSE_ACCEPT), by one solve.  A sum whose terms cancel is bounded
 * as the sum, not term by term.  TF_ELAPACK when KLU fails.
 */
int tf_sparse_certify(tf_sparse *w, double omega, const double complex *wt, double complex *val,
                      double *bound, char *err);

/*
 * Replaces the unit force of the right-hand side by f[0..n) (one value a
 * mass, in the model's order, N) for the evaluations that follow, until
 * the next call; f NULL restores the unit force.  A drive (driveresp.h)
 * solves its held body for the driven links' forces this way, the
 * residual's rounding bound counting |f_i| as one more term of row i.
 * The new right-hand side has no derivative (tf_sparse_set_drhs clears
 * with it).  TF_EINPUT for a value that is not finite, TF_ENOMEM.
 */
int tf_sparse_set_rhs(tf_sparse *w, const double complex *f, char *err);

/*
 * The derivative df/dw (df[0..n), one value a mass, N per rad/s) of the
 * right-hand side set by the last tf_sparse_set_rhs, for the derivatives
 * that follow (tf_sparse_eval_deriv, tf_sparse_eval_uncertified and
 * tf_sparse_resolve_uncertified with dh), until the next tf_sparse_set_rhs;
 * df NULL: 0.  A drive's right-hand sides, the driven links' forces
 * (k_d + jw c_d) 1, depend on w.  TF_EINPUT for a value that is not finite
 * (the derivative is then 0), TF_ENOMEM.
 */
int tf_sparse_set_drhs(tf_sparse *w, const double complex *df, char *err);

/*
 * Solves again, with the factors of the latest evaluation (which must be
 * at omega; TF_EINPUT otherwise), for the right-hand side set since, refined
 * as tf_sparse_eval_uncertified refines: outputs into h[0..p), not
 * certified (tf_sparse_certify certifies any combination of them after):
 * two right-hand sides at one frequency share one factorisation.
 */
int tf_sparse_resolve(tf_sparse *w, double omega, double complex *h, char *err);

/* As tf_sparse_resolve, with flags 0 or TF_SPARSE_UNREFINED (the solve
 * alone) and, unless dh is NULL, the derivatives dh[0..p) as
 * tf_sparse_eval_deriv computes them, for the right-hand side and the
 * derivative set since (refined unless TF_SPARSE_UNREFINED). */
int tf_sparse_resolve_uncertified(tf_sparse *w, double omega, int flags, double complex *h,
                                  double complex *dh, char *err);

/* What a workspace has done, for benchmarks and tests. */
typedef struct {
    size_t n_mass;       /* unknowns */
    size_t nnz;          /* nonzeros of K - w^2 M + jw B */
    size_t lu_nnz;       /* nonzeros of the last L and U, diagonals included */
    size_t evals;        /* frequencies evaluated (successfully or not) */
    size_t factors;      /* factorisations with pivoting (klu_zl_factor) */
    size_t unpivoted;    /* factorisations without pivoting tried (L D L') */
    size_t repivots;     /* solves on them too inaccurate, solved again with pivoting */
    size_t refine_steps; /* corrections solved, over all frequencies */
    size_t klu_mempeak;  /* KLU's own peak memory, bytes */
    double max_bound;    /* largest relative error bound of an answered output */
} tf_sparse_info;

/* Fills *info with the workspace's counters. */
void tf_sparse_stats(const tf_sparse *w, tf_sparse_info *info);

/* 1 when some path of links joins output k to the force, 0 when none does
 * (its response is then exactly 0, the only 0 an answer can be). */
int tf_sparse_reaches(const tf_sparse *w, size_t k);
/* Number of outputs p and of masses of the workspace's model. */
size_t tf_sparse_outputs(const tf_sparse *w);
size_t tf_sparse_masses(const tf_sparse *w);

/*
 * The quadratic pencil Q(s) = s^2 M + s B + K at a complex s, for poles
 * found by iteration on it (tf_zpk_poles_modal).  Its vectors have one
 * (re, im) pair per unknown in the workspace's own order, mass i at
 * unknown tf_sparse_unknown(w, i).  tf_sparse_pencil_solve factors Q(s),
 * with pivoting when repivot is set or an unpivoted pivot is 0, otherwise
 * without (an inverse iteration's steps near one pole need no accuracy in
 * the direction they amplify), and overwrites x with Q(s)^-1 x:
 * TF_ENUMERIC when Q(s) is singular to a zero pivot (s is a pole to
 * working precision), TF_ELAPACK when KLU fails otherwise.  It uses the
 * factors the frequency response uses: the next tf_sparse_eval factors
 * afresh.
 */
int tf_sparse_pencil_solve(tf_sparse *w, double complex s, int repivot, double *x, char *err);

/*
 * For the pencil's vector x: the plain (not conjugated) forms x' M x,
 * x' B x and x' K x into f[0..3), Q being complex symmetric; unless mod
 * is NULL, into mod[0..3) the same forms of the entries' moduli, |x|' M
 * |x|, |x|' |B| |x| and |x|' |K| |x|, with each entry's modulus the sum of
 * its links' and |z| taken as |re z| + |im z|: at a pole s, what the
 * assembly's rounding of Q(s) is relative to (within a factor 2) is
 * |s|^2 mod[0] + |s| mod[1] + mod[2]; and, unless bx is NULL, the vectors
 * bx = B x and mx = M x, as x (Q'(s) x = 2 s M x + B x).  One pass over
 * the links.
 */
void tf_sparse_pencil_forms(const tf_sparse *w, const double *x, double complex *f, double *mod,
                            double *bx, double *mx);

/* The unknown of mass i in the workspace's order (see tf_sparse_pencil_solve). */
size_t tf_sparse_unknown(const tf_sparse *w, size_t i);

#endif
