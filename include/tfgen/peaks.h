/* peaks.h: resonance peaks (local maxima of a gain curve) refined between grid points. */
#ifndef TFGEN_PEAKS_H
#define TFGEN_PEAKS_H

#include <complex.h>
#include <stddef.h>

#include "tfgen/freqresp.h"
#include "tfgen/model.h"
#include "tfgen/bode.h"
#include "tfgen/sparse.h"
#include "tfgen/ss.h"
#include "tfgen/status.h"
#include "tfgen/zpk.h"

/*
 * A peak is an interior local maximum of an output's gain |H_k(jw)| over
 * w > 0 inside a frequency range.  The search samples the gain on a grid;
 * around every sampled local maximum (and in the two end intervals) it
 * looks for an interval where the slope s(u) = d ln|H| / d ln w, u = ln w,
 * turns from positive to negative, and Brent's root finder (Brent 1973,
 * "zeroin") puts the root to a few ulps of u.  The range's ends are never
 * peaks (a curve still rising at fmax has no maximum in range), and so
 * w = 0 never is.
 */

/* Slopes of magnitude at most this are flat: a curve whose slope stays
 * inside +-TF_PEAK_SLOPE_TOL (a free mass's acceleration, 1/m at every
 * frequency) has no peak; its slope is only rounding.  In ln|H| per ln w,
 * 1e-9 is a change of 1e-9 dB per dB-decade, far below any resonance yet
 * far above the rounding of a well-conditioned evaluation (1e-13). */
#define TF_PEAK_SLOPE_TOL 1e-9

/* Grid detail: a pole's neighbourhood gets TF_DETAIL_PER_HW points per
 * half-power half-width delta = -Re p / Im p (in ln w) over
 * +-TF_DETAIL_HALFWIDTHS half-widths, i.e. two half-power bandwidths either
 * side: a peak of any damping ratio is sampled to 1e-3 dB of its height. */
#define TF_DETAIL_PER_HW     8
#define TF_DETAIL_HALFWIDTHS 8

/* The sparse search's detail (tf_peaks_grid_detail_sloped): a pole's damped
 * frequency and the points 1 and 3 half-widths either side, five where the
 * dense search lays 129.  Its grid carries slopes, and is deepened where
 * its samples cannot show what lies between them (tf_peaks_deepen), so
 * the detail only has to seed each narrow resonance: a maximum is then a
 * candidate wherever the slope turns from rising to falling, and where the
 * cubic through two neighbours' gains and slopes bends up and down inside
 * their interval (a shoulder's bump, a few thousandths of a dB). */

/*
 * A gain function: for output k at w rad/s (w > 0), *db = 20 log10 |H_k(jw)|
 * and, unless slope is NULL (the gain alone is wanted, often cheaper),
 * *slope = d ln|H_k| / d ln w (dimensionless: 1 for a response
 * proportional to w).  Returns a status; err as usual.
 */
typedef int (*tf_gain_fn)(void *ctx, size_t k, double omega, double *db, double *slope, char *err);

typedef struct {
    double omega;  /* rad/s */
    double mag_db; /* gain at omega */
} tf_peak;

/*
 * Finds the peaks of output k of fn on the grid w[0..nw) (rad/s, strictly
 * increasing, nw >= 2) and refines each to a root of the slope.  *out is a
 * new array of *npeak peaks in increasing frequency (NULL when there are
 * none); the caller frees it with free().
 */
int tf_peaks_find(tf_gain_fn fn, void *ctx, size_t k, const double *w, size_t nw, tf_peak **out,
                  size_t *npeak, char *err);

/*
 * What a search left out rather than fail the whole report: a peak whose
 * refinement cannot be trusted (hundreds of dB down, where the gain's own
 * rounding decides the slope's sign), and grid frequencies where the gain
 * could not be evaluated (below the range of a double, or refused near a
 * pole); a peak next to such a frequency is not searched.
 */
typedef struct {
    size_t dropped;              /* peaks left out */
    double drop_omega;           /* the first one's grid frequency, rad/s */
    double drop_db;              /* and its gain there, dB */
    char why[TF_ERRLEN];         /* why the first was left out */
    size_t unevaluated;          /* grid frequencies without a gain */
    double uneval_lo, uneval_hi; /* their lowest and highest, rad/s */
} tf_peaks_skip;

/*
 * As tf_peaks_find, but where the gain fails on the grid (TF_ENUMERIC) or
 * a refined root's gain is below its bracket's (the refinement lost
 * accuracy), the frequency or the peak is left out and counted in *skip
 * (cleared first) instead of failing the call.  A gain that fails inside
 * the refinement (an undamped mode's unbounded peak) still fails it.
 */
int tf_peaks_find_noted(tf_gain_fn fn, void *ctx, size_t k, const double *w, size_t nw,
                        tf_peak **out, size_t *npeak, tf_peaks_skip *skip, char *err);

/*
 * As tf_peaks_find, with the grid's slopes gs[0..nw) (d ln|H| / d ln w,
 * uncertified, from the grid's own solves): an interval where the slope
 * turns from rising to falling, or whose ends' cubic hides a bump, is a
 * candidate too, as in the sparse search, so
 * that a grid with tf_peaks_grid_detail_sloped's coarser detail, deepened
 * by tf_peaks_deepen, finds the peaks of tf_peaks_grid_detail's.
 */
int tf_peaks_find_sloped(tf_gain_fn fn, void *ctx, size_t k, const double *w, size_t nw,
                         const double *gs, tf_peak **out, size_t *npeak, char *err);
/* tf_peaks_find_sloped, tolerant as tf_peaks_find_noted (skip as there): a
 * grid gain that fails numerically is left out, and so is a peak whose
 * bracket's certified gain fails. */
int tf_peaks_find_sloped_noted(tf_gain_fn fn, void *ctx, size_t k, const double *w, size_t nw,
                               const double *gs, tf_peak **out, size_t *npeak, tf_peaks_skip *skip,
                               char *err);

/*
 * A column of a shared search (tf_peaks_find_columns): output k's
 * tf_peaks_find_sloped_noted by fn, its refinement's steps by step (which
 * may be cheaper than fn: a step only leads to the slope's root, whose
 * gain fn then gives), on either of two workspaces (ctx[0], ctx[1]); the
 * grid's gains and slopes db[i * stride] and gs[i * stride] (gs may be
 * NULL); and what the search found: peak[0..npeak) (increasing, NULL when
 * none; the caller frees it) and skip, or a status rc other than TF_OK
 * with its message err, the column's peaks then NULL.
 */
typedef struct {
    tf_gain_fn fn, step;
    void *ctx[2];
    size_t k;
    const double *db, *gs;
    size_t stride;
    tf_peak *peak;
    size_t npeak;
    tf_peaks_skip skip;
    int rc;
    char err[TF_ERRLEN];
} tf_peaks_column;

/*
 * The searches of col[0..ncol) on the grid w[0..nw).  With forget and a
 * second workspace ws[1] (and every column's ctx[1]), each column's grid is
 * cut where about three peaks lie behind, at points no bracket spans, and
 * the parts go to two threads as they come free; forget(ws[t]) before
 * each part makes thread t's answers the same whichever part it takes, so
 * the peaks are those of one search, bit for bit, whatever the threads'
 * timing, and both workspaces are left forgotten.  Otherwise one thread
 * searches each column whole, on ctx[0].  A column's failure is its own
 * (col[c].rc); the call fails only for want of memory.
 */
int tf_peaks_find_columns(tf_peaks_column *col, size_t ncol, const double *w, size_t nw,
                          void (*forget)(void *ws), void *const ws[2], char *err);

/*
 * The exact gain of a state space for a quantity, by the Hessenberg path of
 * freqresp.h: the gain from H(jw) = c (jwI - A)^-1 b, the slope from
 * dH/dw = -j c (jwI - A)^-2 b, which is the response of the 2n-state system
 * ([A I; 0 A], [0; b], [c 0]), so the same O(n^2) solve gives it.  A
 * gain_ss workspace holds no pointer into ss.  Free with tf_peaks_ss_free.
 */
typedef struct tf_peaks_ss tf_peaks_ss;

int tf_peaks_ss_alloc(const tf_ss *ss, tf_quantity q, tf_peaks_ss **out, char *err);
void tf_peaks_ss_free(tf_peaks_ss *g);

/* A tf_gain_fn for ctx = a tf_peaks_ss. */
int tf_peaks_ss_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err);

/*
 * The gain of a model by the sparse second-order solve of sparse.h, for a
 * force input and outputs that are masses (out[0..p), mass indices): the
 * gain from the certified h = z[output], the slope from dz/dw by the same
 * factors (tf_sparse_eval_deriv), one solve more.  It costs O(links) a
 * frequency on chains and trees, against the Hessenberg path's O(n^2), and
 * needs neither the state space nor the zeros.  Free with
 * tf_peaks_sparse_free.
 */
typedef struct tf_peaks_sparse tf_peaks_sparse;

int tf_peaks_sparse_alloc(const tf_model *m, const size_t *out, size_t p, tf_quantity q,
                          tf_peaks_sparse **g, char *err);
void tf_peaks_sparse_free(tf_peaks_sparse *g);

/* A tf_gain_fn for ctx = a tf_peaks_sparse. */
int tf_peaks_sparse_gain(void *ctx, size_t k, double omega, double *db, double *slope, char *err);

/*
 * Adds detail to a grid w[0..nw) (rad/s, increasing) around the damped
 * frequency Im p of every root (pole or zero) with Im p > 0 and Re p < 0 that lies inside
 * [w[0], w[nw-1]] and is narrower than the grid's spacing (see
 * TF_DETAIL_PER_HW); a pole undamped to working precision (delta below
 * 1e-10) gets none, its peak being unbounded.  *out is a new increasing array of *nout frequencies
 * that holds every point of w; the caller frees it with free().
 */
int tf_peaks_grid_detail(const double complex *pole, size_t npole, const double *w, size_t nw,
                         double **out, size_t *nout, char *err);

/* tf_peaks_grid_detail with the sparse search's coarser detail (see
 * TF_DETAIL_PER_HW), for a search that has the grid's slopes
 * (tf_peaks_find_sloped) and deepens its grid (tf_peaks_deepen). */
int tf_peaks_grid_detail_sloped(const double complex *root, size_t nroot, const double *w,
                                size_t nw, double **out, size_t *nout, char *err);

/*
 * The cubic in u = ln w through an interval's ends' ln|H| f0, f1 and
 * slopes g0, g1 (h its width in ln w): returns 1, with the fraction *t of
 * the interval where the cubic's slope is extreme and that slope *q, when
 * the extreme lies inside (0 < *t < 1); otherwise 0, *t and *q unset.
 * Both the sloped search's bump test and tf_peaks_unresolved take it.
 */
int tf_peaks_cubic_extreme(double h, double f0, double f1, double g0, double g1, double *t,
                           double *q);

/*
 * Whether a sloped grid's interval [w0, w1] (rad/s) is unresolved: its
 * ends' gains db0, db1 (dB) and slopes g0, g1 (d ln|H| / d ln w) cannot
 * show what lies between them.  Either the slope changes by more than 1
 * across the interval (in ln w: a pole or a zero nearer the axis than the
 * interval is wide, a notch's walls or a resonance seen from its flanks),
 * or the ends rise (or fall) alike while the cubic through their gains and
 * slopes flattens inside to under half the smaller end slope, or one end's
 * slope is under a tenth of the other's (a flank that may turn between the
 * samples), where the gain changes across it by more than 1e-9 in ln|H|
 * (less is the rounding of a flat range).  NAN
 * anywhere, or an interval under 1e-9 relative, is resolved.
 */
int tf_peaks_unresolved(double w0, double w1, double db0, double db1, double g0, double g1);

/*
 * Gains and slopes of a sloped search at the frequencies w[0..nw) into db
 * and gs, in the layout of tf_peaks_deepen's arrays for nw frequencies;
 * NAN where a frequency has no gain.  Returns a status; err as usual.
 */
typedef int (*tf_peaks_fill_fn)(void *ctx, const double *w, size_t nw, double *db, double *gs,
                                char *err);

/*
 * Deepens a sloped search's grid: *w (*nw frequencies, rad/s, increasing)
 * with the gains *db and slopes *gs of ncol functions, db[i * ncol + c]
 * (by_column 0) or db[c * nw + i] (by_column 1).  Every interval that is
 * unresolved for some function (tf_peaks_unresolved) gets its log midpoint,
 * evaluated by fill, until none is left, at most TF_DEEPEN_ROUNDS times
 * and to at most TF_DEEPEN_GROWTH times the grid's length.  The three
 * arrays are replaced (new, free()); on failure they are left as they were.
 */
#define TF_DEEPEN_ROUNDS 24
#define TF_DEEPEN_GROWTH 4
int tf_peaks_deepen(tf_peaks_fill_fn fill, void *ctx, size_t ncol, int by_column, double **w,
                    size_t *nw, double **db, double **gs, char *err);

/* The index of the pole nearest to jw among those with Im p > 0 (among all
 * nonzero poles when none has), or npole when there is no candidate. */
size_t tf_peaks_nearest_pole(const double complex *pole, size_t npole, double omega);

/*
 * The frequency range MATLAB's bode chooses by itself: from a decade below
 * the smallest to a decade above the largest nonzero |root| of the poles
 * and zeros given, rounded out to whole decades, in rad/s.  TF_EINPUT when
 * no root is nonzero.
 */
int tf_peaks_auto_range(const double complex *root, size_t nroot, double *wmin, double *wmax,
                        char *err);

/*
 * The range of the figures and the peak search, in rad/s: 2 pi fmin_hz and
 * 2 pi fmax_hz where given (> 0), and MATLAB's automatic choice
 * (tf_peaks_auto_range over the poles and every output's zeros) for an end
 * given as 0.
 */
int tf_peaks_range(const tf_zpk *z, double fmin_hz, double fmax_hz, double *wmin, double *wmax,
                   char *err);

/*
 * The grid of the figures and the peak search: npts log-spaced frequencies
 * from wmin to wmax (rad/s, both ends exact) with detail around the poles
 * and every output's zeros of z (tf_peaks_grid_detail).  *w is new, *nw long; the caller frees it.
 */
int tf_peaks_grid(const tf_zpk *z, double wmin, double wmax, size_t npts, double **w, size_t *nw,
                  char *err);

/* The pole nearest to a peak (tf_peaks_nearest_pole): found is 0 when the
 * model has no candidate pole, and then pole and zeta mean nothing. */
typedef struct {
    int found;
    double complex pole; /* rad/s */
    double zeta;         /* -Re p / |p| */
} tf_peak_pole;

/*
 * The peaks of every output of a state space: the range (tf_peaks_range
 * from the grid's ends, 0 for automatic), the grid searched (points
 * log-spaced plus detail, tf_peaks_grid) and, per output k, npeak[k]
 * peaks (peak[k], increasing frequency; NULL when none) with their nearest
 * poles (pole[k]).  Free with tf_peaks_set_free.
 */
typedef struct {
    size_t p;
    double wmin, wmax; /* the range searched, rad/s */
    size_t points;     /* log-spaced frequencies before detail */
    double *w;         /* nw frequencies, rad/s */
    size_t nw;
    tf_peak **peak;
    tf_peak_pole **pole;
    size_t *npeak;
    tf_peaks_skip *skip;   /* per output: what was left out */
    int sparse;            /* 1: the sparse solve, range and detail from the poles alone;
                              2: the same by a drive's held body (driveresp.h) */
    char rough[TF_ERRLEN]; /* "", or why the poles placed the grid with the solvers'
                              values (tf_zpk_build_rough) and no nearest pole is given */
} tf_peaks_set;

/* For a search whose grid came from rough poles (why, as from
 * tf_zpk_poles_rough; "" : none): a peak's nearest pole could be one the
 * refinement did not settle, so none is given (found 0), and s->rough
 * keeps why for the report. */
void tf_peaks_drop_poles(tf_peaks_set *s, const char *why);

/*
 * Finds the peaks of every output of ss for quantity q on the grid of g
 * (fmin_hz, fmax_hz: 0 for automatic; points; rad is not used), whose
 * range, detail and nearest poles come from the zpk z of ss.  names[k]
 * names output k in messages (NULL: "output 1", ...).  *out is new.
 */
int tf_peaks_search(const tf_ss *ss, const tf_zpk *z, tf_quantity q, const tf_grid *g,
                    const char *const *names, tf_peaks_set **out, char *err);

/*
 * Models of at least this many masses search their peaks by the sparse
 * solve (tf_peaks_search_sparse) when the input is a force and the
 * outputs are masses.  Per frequency the sparse solve is faster than the
 * Hessenberg one from the smallest models up (make bench: 1.8 times at 12
 * states, 16 at 100, 62 at 400); below this size the whole search takes
 * milliseconds either way, and the Hessenberg search keeps the zeros'
 * detail and range, which the figures share.
 */
#define TF_PEAKS_SPARSE_MIN 25

/*
 * The peaks of every output as tf_peaks_search, answered by the sparse
 * solve (tf_peaks_sparse): the range (an end given as 0: a decade beyond
 * the poles, rounded out to decades) and the detail come from the poles
 * alone, tf_zpk_poles of ss, and no zero is computed.  m and out[0..p)
 * give the model, a force input and the output masses; ss is its state
 * space (for the poles only).  *out is new (s->sparse = 1).
 */
int tf_peaks_search_sparse(const tf_model *m, const size_t *out, size_t p, const tf_ss *ss,
                           tf_quantity q, const tf_grid *g, const char *const *names,
                           tf_peaks_set **set, char *err);

/* The same for any gain function fn of p outputs (a drive's,
 * driveresp.h), with z its factored form for the range, the detail and the
 * nearest poles. */
int tf_peaks_search_fn(tf_gain_fn fn, void *ctx, size_t p, const tf_zpk *z, const tf_grid *g,
                       const char *const *names, tf_peaks_set **out, char *err);

/*
 * The gain functions of a sloped search, all for one workspace: gain
 * certifies the values a search keeps (a bracket's ends with their slopes,
 * a peak); grid gives a grid point's gain and slope from a cheaper,
 * uncertified solve (one solve answering every output at a frequency:
 * it is called for each output in turn); step gives a refinement step's
 * slope, uncertified, which only leads to the root that gain evaluates;
 * forget makes what follows depend on nothing the workspace did before
 * (its factors and cached answers forgotten, as tf_sparse_forget), so
 * that parts of the search go to whichever of two workspaces is free.
 */
typedef struct {
    tf_gain_fn gain, grid, step;
    void (*forget)(void *ctx);
} tf_peaks_sloped_fns;

/*
 * The peaks of p outputs as tf_peaks_search_sparse finds them, for any
 * sloped search's functions fn on the workspace ctx: the range (an end
 * given as 0: a decade beyond the poles, rounded out to decades) and the
 * detail (tf_peaks_grid_detail_sloped) from the poles pole[0..npole)
 * alone, which also give each peak's nearest pole; candidates from the
 * grid's gains and slopes (tf_peaks_find_sloped); a grid frequency where
 * fn->grid fails (TF_ENUMERIC), or a bracket's end where fn->gain does,
 * is left out and noted in the set's skip counts.  ctx2, unless NULL, is a
 * second workspace for the same functions: the grid's halves then go to
 * a second thread, and the searches' parts to whichever thread is free;
 * the peaks do not depend on which thread searched them.  *set is new
 * (s->sparse = 1).
 */
int tf_peaks_search_sloped(const tf_peaks_sloped_fns *fn, void *ctx, void *ctx2, size_t p,
                           const double complex *pole, size_t npole, const tf_grid *g,
                           const char *const *names, tf_peaks_set **set, char *err);

/* Frees a peak set; NULL is a no-op. */
void tf_peaks_set_free(tf_peaks_set *s);

#endif
