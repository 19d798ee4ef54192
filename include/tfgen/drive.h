/* drive.h: any input (force or motion) and any outputs of a model as exact transfer functions. */
#ifndef TFGEN_DRIVE_H
#define TFGEN_DRIVE_H

#include <stddef.h>

#include "tfgen/lti.h"
#include "tfgen/model.h"
#include "tfgen/quantity.h"
#include "tfgen/ss.h"

/*
 * How a motion input becomes exact arithmetic.  With the motion of node d
 * (a mass, or the frame) prescribed, the body's coordinates satisfy
 *
 *   (K + s B + s^2 M) z = (k_d + s c_d) z_d,
 *
 * k_d, c_d the driven links' values, K, B, M the body's with those links
 * held: the body on its held support.  The same rows are those of the
 * "force model": the model with d a free mass (the frame made one, of any
 * mass) and a force on it.  Its responses H_j to that force give z_j / z_d
 * = H_j / H_d exactly, whatever d's own mass and links, since only d's row
 * involves them.  So every output is
 *
 *   y_k / a = s^(power_k) (fk_k + s fc_k) R_k(s) / H_d(s),  a = s^2 z_d,
 *
 * R_k the force model's response of output k's row (a displacement, a
 * difference of two, or the driven links' forces): the factored form's
 * zeros and gains come from those rows; poles are the held body's (the
 * zeros of H_d), modes are the held body's.  A force input is the same
 * with H_d = 1 and no s^-2.  The frequency response itself is the held
 * body's sparse solve (driveresp.h), not the quotient, whose Hessenberg
 * solves settle on their rounding floor far above resonance.
 */
typedef struct tf_drive {
    const tf_model *model;  /* the model (not owned) */
    int motion;             /* the input is a motion (else a force) */
    tf_model *fmodel;       /* the force model (a motion: d a free mass with the force) */
    tf_model *held;         /* the body on its held support (a force: a copy of the model) */
    tf_ss *fss;             /* fmodel's state space: row k is output k's (a constant
                               output has a zero row); a motion adds row p, d's displacement */
    tf_ss *hss;             /* held's state space (its poles, modes and time responses) */
    size_t p;               /* outputs */
    tf_out *out;            /* p outputs, in the model's indices */
    int *is_force;          /* p: the output is a force (N): no quantity */
    int *unit;              /* p: the output is identically the input (a force's reaction) */
    double *fk, *fc;        /* p: the factor fk + s fc (a link's k and c, SI; else 1 and 0) */
    size_t driven;          /* the force model's index of d (motion) */
    size_t *hidx;           /* n_mass: held index of each model mass, TF_GROUND for d */
    double *kd, *cd;        /* held->n_mass: the driven links' k and c at each held mass */
    unsigned char *hdriven; /* held->n_link: 1 for a link the motion drives (now to ground) */
} tf_drive;

/*
 * Builds the drive of model m's input for the p outputs out[0..p).  The
 * state spaces are dense (TF_DENSE_MAX_MASSES; a moving frame counts as
 * one more mass).  TF_EINPUT with a message that begins "output 'NAME'"
 * when an output cannot be a response: a driven mass (or its motion
 * against a fixed frame) is the input's own motion, whose transmissibility
 * is 1; an output the input cannot move is identically 0.  m must outlive
 * the drive.  Free with tf_drive_free.
 */
int tf_drive_build(const tf_model *m, const tf_out *out, size_t p, tf_drive **d, char *err);

/* The masses of the dense force model a drive of m builds: m's own, and
 * one more for a moving frame (motion of the ground), which becomes a
 * mass taking every link to ground.  Against TF_DENSE_MAX_MASSES. */
size_t tf_drive_dense_masses(const tf_model *m);

/* A body held at one node: the model without that mass (or with the frame
 * fixed), the links to it made links to ground. */
typedef struct {
    tf_model *held;         /* the held body */
    size_t *hidx;           /* n_mass: held index of each model mass, TF_GROUND for the node */
    double *kd, *cd;        /* held->n_mass: the held links' k and c at each held mass */
    unsigned char *hdriven; /* held->n_link: 1 for a link to the held node */
} tf_drive_held;

/*
 * The model m held at node dm (a mass, or TF_GROUND for the frame) into
 * *hb: with motion 0 and dm TF_GROUND, a copy with no link marked.  A drive
 * holds its body at the driven node; the sparse evaluation of a force
 * (driveresp.h) holds it at the force's mass.  Free with
 * tf_drive_held_free (also after a failure).
 */
int tf_drive_hold(const tf_model *m, size_t dm, int motion, tf_drive_held *hb, char *err);
void tf_drive_held_free(tf_drive_held *hb);

/* As tf_drive_build, without the dense state spaces (fss and hss NULL):
 * for the frequency response alone (driveresp.h), of any size, in memory
 * linear in the model. */
int tf_drive_build_sparse(const tf_model *m, const tf_out *out, size_t p, tf_drive **d, char *err);

/* Frees a drive; NULL is a no-op. */
void tf_drive_free(tf_drive *d);

/* The power of s of output k for quantity q (forces ignore q): q, 0 for a
 * force, and 2 less for a motion input (per acceleration). */
int tf_drive_power(const tf_drive *d, size_t k, tf_quantity q);

/* 1 when link i of m is one the input drives into the body (from the driven
 * mass, or from the frame for a motion of the frame) and *body, the body
 * mass it pushes, is not the frame: the links the reaction sums over. */
int tf_drive_reaction_link(const tf_model *m, size_t i, size_t *body);

/*
 * The time-domain system of the drive for quantity q: one input (the force,
 * N, or the acceleration of d, m/s^2), the p outputs as y = C x + D u.  A
 * force input has the force model's states; a motion the held body's in
 * absolute coordinates plus d's velocity and displacement (v' = a, z_d' =
 * v), so that absolute motions, which grow under a constant acceleration,
 * are states too.  Free with tf_lti_free.
 */
int tf_drive_lti(const tf_drive *d, tf_quantity q, tf_lti **out, char *err);

#endif
