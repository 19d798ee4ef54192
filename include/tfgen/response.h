/* response.h: the biodynamic response functions of ISO 5982 (apparent mass, impedance, ...). */
#ifndef TFGEN_RESPONSE_H
#define TFGEN_RESPONSE_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/model.h"
#include "tfgen/peaks.h"
#include "tfgen/bode.h"
#include "tfgen/status.h"

/*
 * With F the force on the force mass f and H_j(jw) = Z_j / F the
 * displacement of mass j per unit force (the frequency response of the
 * state space, tf_freqresp), the acceleration of mass j is a_j = -w^2 H_j F
 * and its velocity v_j = jw H_j F, so (all complex, w in rad/s > 0):
 *
 *   apparent mass            M(jw)  = F / a_f = -1 / (w^2 H_f)          kg
 *   body apparent mass       Mb(jw) = F_body / a_f                       kg
 *   driving-point impedance  Z(jw)  = F / v_f = 1 / (jw H_f)             N s/m
 *   transmissibility         T_j(jw) = a_j / a_f = H_j / H_f             1
 *
 * F_body is the force the force mass passes into the rest of the body
 * through its links to other masses (links from the force mass to ground
 * excluded).  Newton's law for the force mass gives F_body = F - m_f a_f -
 * (force of the force mass's ground links), so Mb = M - m_f when the force
 * mass has no ground link.  That difference cancels badly where the body
 * decouples (at high frequency Mb << m_f), so Mb is computed instead from the
 * other side of the links: summing Newton's law over the body (every mass
 * the force reaches, except f), internal link forces cancel in pairs and
 *
 *   F_body = sum_{i in body} (m_i a_i + g_i(jw) Z_i),  g_i = k_ig + jw c_ig,
 *
 * with k_ig, c_ig the mass's links to ground, hence
 *
 *   Mb(jw) = sum_{i in body} (m_i - g_i(jw) / w^2) T_i(jw),
 *
 * a sum of terms that do not cancel at either end of the band.  For a
 * free-floating model Mb = sum m_i T_i, which tends to the body's total mass
 * at low frequency, as M tends to the whole model's mass.
 *
 * M and Z are then computed as M = m_f - g_f(jw) / w^2 + Mb and Z = jw M,
 * not as -1 / (w^2 H_f): near the rigid-body double pole at s = 0 the
 * solve's error in H_f grows like eps |A| / w^2 (the seated model's M has a
 * relative error of 4e-7 at 1e-4 Hz that way, against 50-digit arithmetic),
 * but that error lies along the rigid-body motion, common to every H_i, and
 * cancels in the ratios T_i (2e-15 at 1e-4 Hz).
 */
typedef enum {
    TF_RESP_APPARENT_MASS,
    TF_RESP_BODY_APPARENT_MASS,
    TF_RESP_IMPEDANCE,
    TF_RESP_TRANSMISSIBILITY
} tf_response_kind;

#define TF_RESP_KINDS 4

/* A workspace for one model (copied in, so the model may be freed first) and
 * a list of transmissibility targets.  Free with tf_response_free. */
typedef struct tf_response tf_response;

/*
 * Builds the state space of m with every mass the force reaches as an
 * output and reduces it to Hessenberg form once (tf_freqresp, TF_FREQ_HESS).
 * target[0..nt) are the masses whose transmissibility is wanted (nt may be
 * 0); TF_EINPUT if one is out of range or not joined to the force mass.
 * With slopes nonzero tf_response_eval_deriv and tf_response_gain use
 * tf_freqresp_eval_deriv, whose doubled system ([A I; 0 A], [0; b],
 * [c 0; 0 c]) has the outputs c (jwI - A)^-2 b and H: dR/dw exactly by
 * the same O(n^2) solve (dH/dw = -j c (jwI - A)^-2 b).
 */
int tf_response_alloc(const tf_model *m, const size_t *target, size_t nt, int slopes,
                      tf_response **out, char *err);

/* Frees a workspace; NULL is a no-op. */
void tf_response_free(tf_response *r);

/* The number of complex values tf_response_eval writes for kind: nt for
 * transmissibility, 1 for the others. */
size_t tf_response_count(const tf_response *r, tf_response_kind kind);

/*
 * Evaluates the response function kind at w rad/s (w > 0) into v[0..count).
 * TF_ENUMERIC when jw is at a pole or at a zero of H_f (the functions are
 * unbounded there); TF_EINPUT for the body's apparent mass of a force mass
 * with no link to another mass (it is identically 0).  From
 * TF_PEAKS_SPARSE_MIN masses the responses come from the sparse solve, and
 * every value is certified by the responses it is made of (H_f and H_t, or
 * H_f and the body's sum; tf_sparse_certify, one solve each): TF_ENUMERIC
 * where its error bound is above TF_SPARSE_ACCEPT relative.
 */
int tf_response_eval(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                     char *err);

/* As tf_response_eval, and also the derivatives dR/dw (unit per rad/s) into
 * dv[0..count); the workspace must have been allocated with slopes. */
int tf_response_eval_deriv(tf_response *r, double omega, tf_response_kind kind, double complex *v,
                           double complex *dv, char *err);

/*
 * A gain function for the peak search of peaks.h (a tf_gain_fn): with ctx a
 * tf_response_gain_ctx, the value k of the context's kind at w rad/s as
 * *db = 20 log10 |R_k(jw)| (dB re 1 of the kind's unit) and *slope =
 * d ln|R_k| / d ln w = w Re(R_k' / R_k) (unless slope is NULL: the gain
 * alone).  Needs a workspace with slopes.  Value k is certified as by
 * tf_response_eval (the others are not); the peak search of
 * tf_response_tabulate uses an uncertified variant and certifies the peaks.
 */
typedef struct {
    tf_response *r;
    tf_response_kind kind;
} tf_response_gain_ctx;

int tf_response_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err);

/* The kind's name as the command line spells it ("apparent-mass",
 * "body-apparent-mass", "impedance", "transmissibility"), its column stem
 * ("apparent_mass", ...) and its unit ("kg", "N s/m", "1"). */
const char *tf_response_name(tf_response_kind kind);
const char *tf_response_stem(tf_response_kind kind);
const char *tf_response_unit(tf_response_kind kind);

/* Sets *kind from a name as tf_response_name spells it; TF_EINPUT otherwise. */
int tf_response_parse(const char *name, tf_response_kind *kind);

/* Parses a comma-separated list of kind names into kind[0..*n) (at most
 * TF_RESP_KINDS, no repeats); TF_EINPUT with a message quoting the list. */
int tf_response_parse_list(const char *list, tf_response_kind *kind, size_t *n, char *err);

/* One column of a tabulation: a kind and, for the transmissibility, the
 * index of its target; stem names its columns ("apparent_mass",
 * "transmissibility_head"), target the mass (the force mass but for the
 * transmissibility). */
typedef struct {
    tf_response_kind kind;
    size_t k;
    char stem[TF_NAMELEN + 32];
    char target[TF_NAMELEN];
} tf_response_col;

/*
 * The response functions kind[0..nkind) of model m (transmissibility: to
 * each of target[0..nt)) on the grid g (points log-spaced frequencies, both
 * ends exact; rad is not used): nval columns col[], the grid f (Hz) and w
 * (rad/s), nf long, and per column c its peaks (tf_response_peaks, with
 * the table's cached gains): peak[c], npeak[c].
 *
 * With values set, every value val[i * nval + c] (complex, the kind's
 * unit) and its phase phase[i * nval + c] (degrees, unwrapped from the
 * lowest frequency) are computed, and the peaks only when nf >= 2.  A
 * peak that is unbounded (at an undamped zero of the driving point) is
 * left out and why[c] says where; a column whose search fails numerically
 * has no peaks and why[c] says why.  peak_val[c][q] holds the value at each
 * peak, from the certified solve that gave its mag_db; a peak the sparse
 * solve cannot certify is left out, and why[c] says how many and why.
 * *out is new; free it with tf_response_set_free.
 */
typedef struct {
    size_t nval;
    tf_response_col *col;
    size_t nf;
    double *f, *w;
    double complex *val; /* values only */
    double *phase;       /* values only */
    tf_peak **peak;
    size_t *npeak;
    double complex **peak_val; /* the value at each peak */
    char (*why)[TF_ERRLEN];
} tf_response_set;

int tf_response_tabulate(const tf_model *m, const size_t *target, size_t nt,
                         const tf_response_kind *kind, size_t nkind, const tf_grid *g, int values,
                         tf_response_set **out, char *err);

/* Frees a set; NULL is a no-op. */
void tf_response_set_free(tf_response_set *s);

/*
 * The peaks of value k of kind on the grid w[0..nw) (rad/s, increasing),
 * with detail added around the driving point's zeros (where the functions
 * have their poles) and refined by the search of peaks.h on the exact
 * slope.  *out is new (free()), *npeak long; NULL when there is none.
 */
int tf_response_peaks(tf_response *r, tf_response_kind kind, size_t k, const double *w, size_t nw,
                      tf_peak **out, size_t *npeak, char *err);

/* The sum of the masses the force reaches (kg): the low-frequency limit of
 * the apparent mass of a free-floating model. */
double tf_response_total_mass(const tf_response *r);

#endif
