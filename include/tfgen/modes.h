/* modes.h: undamped modal analysis (K phi = w^2 M phi) and the damped modes from the poles. */
#ifndef TFGEN_MODES_H
#define TFGEN_MODES_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/model.h"
#include "tfgen/ss.h"

/*
 * The undamped modes of M z'' + K z = 0: the n_dof solutions of the
 * symmetric-definite generalized eigenproblem K phi = w^2 M phi
 * (LAPACKE_dsygv), in ascending w.
 *
 * Rigid-body modes.  K phi = 0 has one solution per spring-free part of the
 * model (a connected component of the graph of springs with no spring to
 * ground: a floating body, or a part held only by dampers); its shape is the
 * uniform vector over that part (1 on its masses, 0 elsewhere) and its
 * frequency is exactly 0.  The count comes from the link graph
 * (tf_model_spring_free_parts), not from a threshold on the eigenvalues.
 *
 * Shapes are scaled so that max_i |phi_i| = 1 with the largest component
 * positive (of components equal in size to within TF_MODES_TIE_TOL, the
 * first mass wins).  modal_mass[j] = phi_j' M phi_j (kg) of that scaled
 * shape: divide phi_j by its square root for the mass-normalised shape.
 * Shapes of equal frequencies span their eigenspace; within it any basis is
 * as valid, so only the span is meaningful there.
 */
typedef struct tf_modes {
    size_t n;           /* modes = masses */
    size_t n_rigid;     /* leading modes at exactly 0 Hz */
    double *wn;         /* n natural frequencies, rad/s, ascending */
    double *shape;      /* n x n column-major: column j is mode j, row i mass i */
    double *modal_mass; /* n, kg */
} tf_modes;

/* Components within this relative size of the largest count as equally
 * large when the sign is fixed (shapes are accurate to about 1e-12). */
#define TF_MODES_TIE_TOL 1e-9

/* Largest |w^2| relative to the largest eigenvalue that the topology may
 * declare an exact rigid-body 0: dsygv's absolute error is about
 * eps * max w^2, so a true zero comes back within a few hundred eps. */
#define TF_MODES_ZERO_TOL 1e-10

/* Computes the undamped modes of the model m whose state space is ss.  *out
 * is new; free it with tf_modes_free.  TF_ENUMERIC when the eigenvalues
 * the topology declares 0 are not near 0 (or an elastic one is). */
int tf_modes_build(const tf_model *m, const tf_ss *ss, tf_modes **out, char *err);

/* Frees modes; NULL is a no-op. */
void tf_modes_free(tf_modes *md);

/*
 * A damped mode: one conjugate pair of poles p, conj p (Im p > 0), or one
 * real pole (an overdamped or first-order motion, zeta = 1 for p < 0), or a
 * rigid-body mode (the exact poles at 0 of one spring-free part: wn = 0,
 * zeta undefined, reported as NaN).
 */
typedef struct {
    double complex pole; /* the pole with Im >= 0 */
    double wn;           /* |p|, rad/s */
    double zeta;         /* -Re p / |p| */
    double wd;           /* Im p, rad/s: the damped natural frequency */
} tf_damped_mode;

/*
 * The damped modes of ss from its poles (tf_zpk_poles), in ascending wn:
 * first one rigid-body row per spring-free part (ss->n_zero_poles -
 * ss->n_floating of them), then the pairs and real poles.  *out (count
 * entries) is new; the caller frees it with free().
 */
int tf_modes_damped(const tf_ss *ss, tf_damped_mode **out, size_t *count, char *err);

#endif
