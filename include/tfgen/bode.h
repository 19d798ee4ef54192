/* bode.h: the Bode engine: gain (dB) and unwrapped phase of every output on a frequency grid. */
#ifndef TFGEN_BODE_H
#define TFGEN_BODE_H

#include <stddef.h>

#include "tfgen/drive.h"
#include "tfgen/freqresp.h"
#include "tfgen/ss.h"

/*
 * The frequency grid every frequency-domain report works on: points
 * log-spaced frequencies from fmin_hz to fmax_hz, both ends exact
 * (tf_freqresp_grid), printed in rad/s when rad is set.  Reports whose
 * range can be chosen automatically (the peak search, the figures) take an
 * end given as 0 to mean "automatic".
 */
typedef struct {
    double fmin_hz, fmax_hz; /* Hz */
    size_t points;
    int rad; /* frequency column in rad/s instead of Hz */
} tf_grid;

/* Where the responses come from. */
typedef enum {
    TF_BODE_FAST,   /* the factored form where it is verified on the range, else
                       the Hessenberg solve (fastresp.h); long grids on two threads */
    TF_BODE_HESS,   /* always the Hessenberg solve (freqresp.h), the phase put on
                      the branch of the factored form's continuous phase */
    TF_BODE_SPARSE, /* the sparse second-order solve (sparse.h), for models too
                      large for a dense state space: no factored form, so the
                      phase is unwrapped along the grid (tf_bode_anchored 0) */
    TF_BODE_DRIVE   /* a drive's outputs (driveresp.h): the held body's certified
                       sparse solve, the phase on the branch of the drive's factored
                       form up to TF_FAST_MAX_STATES held states, beyond (and
                       without a dense state space) unwrapped along the grid */
} tf_bode_path;

/* A workspace for one state space, one quantity and one path.  It holds no
 * pointer into ss.  Free with tf_bode_free. */
typedef struct tf_bode tf_bode;

/* Grids of at least this many frequencies are split over two threads on
 * the TF_BODE_FAST path: below it a thread costs more than it saves. */
#define TF_BODE_THREAD_MIN 20000

/*
 * Prepares the Bode of ss for quantity q on [wmin, wmax] rad/s (0 < wmin
 * <= wmax, the range the factored form is checked on).  names[k] names
 * output k in messages (names may be NULL: "output 1", ...); the strings
 * must outlive the workspace.  Errors are those of tf_fastresp_alloc or
 * tf_freqresp_alloc and tf_zpk_build.
 */
int tf_bode_alloc(const tf_ss *ss, tf_quantity q, double wmin, double wmax, tf_bode_path path,
                  const char *const *names, tf_bode **out, char *err);

/* Frees a workspace; NULL is a no-op. */
/*
 * The same engine on the sparse second-order solve (TF_BODE_SPARSE) of
 * model m's force input and its outputs out[0..p): no state space is built,
 * so it serves models beyond the dense limit.  Each frequency is certified
 * by the solve's error bound or refused (sparse.h).  Free with tf_bode_free.
 */
int tf_bode_alloc_sparse(const tf_model *m, const size_t *out, size_t p, tf_quantity q,
                         const char *const *names, tf_bode **b, char *err);

/* tf_bode_alloc_sparse with the phase on the branch of the continuous phase
 * of ss's factored form (ss: the same model's state space, its outputs
 * out[0..p)), as the Hessenberg path puts it; where the roots cannot be
 * found the phase is unwrapped along the grid, as without ss. */
int tf_bode_alloc_sparse_anchored(const tf_model *m, const size_t *out, size_t p, const tf_ss *ss,
                                  tf_quantity q, const char *const *names, tf_bode **b, char *err);

/* Makes *b, a Bode of ss whose factored form failed its check
 * (tf_bode_factored 0), the sparse solve's of the same model m and outputs
 * out[0..p), for the same quantity and names: the values certified, the
 * phase on the branch of the roots the check was made of, none computed
 * again (ss's when *b kept none).  The old *b is freed on success and
 * left alone otherwise. */
int tf_bode_to_sparse(tf_bode **b, const tf_model *m, const size_t *out, const tf_ss *ss,
                      char *err);

/* The same engine on a drive's outputs (TF_BODE_DRIVE): any input, any
 * outputs (drive.h).  d must outlive the workspace.  Free with tf_bode_free. */
int tf_bode_alloc_drive(const tf_drive *d, tf_quantity q, const char *const *names, tf_bode **b,
                        char *err);
void tf_bode_free(tf_bode *b);

/* 1 when the phase is anchored at the low-frequency asymptote by a
 * continuous reference; 0 when it is unwrapped point to point from the
 * lowest frequency (the factored form could not be built). */
int tf_bode_anchored(const tf_bode *b);

/* 1 when the responses come from the verified factored form (TF_BODE_FAST
 * with the factored form in use), 0 for a solve at every frequency. */
int tf_bode_factored(const tf_bode *b);

/* 1 when parts of a grid may be evaluated by separate tf_bode_eval calls,
 * concurrently from two threads, with the rows a single call would give:
 * each frequency's phase then stands alone (TF_BODE_FAST, anchored).
 * Otherwise the phase is unwrapped along the grid or a path keeps a cache,
 * and the whole grid must go to one call. */
int tf_bode_blockwise(const tf_bode *b);

/*
 * On the sparse paths (TF_BODE_SPARSE, and TF_BODE_DRIVE: the held
 * body's sparse solve; elsewhere a no-op), lets tf_bode_eval leave an
 * output's cell empty (gain and phase NaN) where its response is below
 * 1e-308 (DBL_MIN: the far end of a long chain at high frequency,
 * where a double keeps fewer significant bits the smaller it is) instead
 * of failing the grid; the other outputs' values are certified as ever,
 * and a phase is unwrapped across the empty cells.  TF_ENOMEM.
 */
int tf_bode_allow_tiny(tf_bode *b, char *err);

/* The cells of output k left empty so far (tf_bode_allow_tiny), and the
 * lowest of their frequencies into *omega (rad/s) when there is one. */
size_t tf_bode_tiny(const tf_bode *b, size_t k, double *omega);

/* One line saying which path answers and why (owned by b). */
const char *tf_bode_note(const tf_bode *b);

/*
 * Evaluates the nf frequencies omega[0..nf) (rad/s, increasing, > 0) into
 * out, caller-owned, row i at out + i * ld (ld >= 2 p): out[i * ld + 2 k]
 * is output k's gain in dB (20 log10 |H_k|), out[i * ld + 2 k + 1] its
 * phase in degrees, unwrapped.  Entries of a row beyond 2 p are left alone,
 * so a table with a frequency column can be filled in place.  Every row is
 * evaluated before the call returns; on an error (a pole, an output exactly
 * 0 on the axis) the message names the lowest failing frequency and out is
 * partly written.
 */
int tf_bode_eval(tf_bode *b, const double *omega, size_t nf, double *out, size_t ld, char *err);

#endif
