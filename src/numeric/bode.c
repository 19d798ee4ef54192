/* bode.c: the Bode engine: chunked, threaded evaluation of gain and unwrapped phase. */
#define _POSIX_C_SOURCE 200809L
#include "tfgen/bode.h"
#include "tfgen/driveresp.h"
#include "tfgen/fastresp.h"
#include "tfgen/sparse.h"
#include "tfgen/status.h"
#include "tfgen/zpk.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Frequencies evaluated at a time by one thread: the per-frequency buffers
 * (w, h, reference phases) stay in cache however long the grid. */
#define BODE_CHUNK 4096

struct tf_bode {
    tf_bode_path path;
    tf_quantity q;
    size_t p;
    const char *const *names;
    tf_fastresp *fast;   /* TF_BODE_FAST */
    tf_freqresp *hess;   /* TF_BODE_HESS */
    tf_zpk *zpk;         /* TF_BODE_HESS: the continuous phase of the quantity */
    tf_sparse *sparse;   /* TF_BODE_SPARSE */
    tf_driveresp *drive; /* TF_BODE_DRIVE (zpk: its factored form) */
    size_t *tiny;        /* p, with tf_bode_allow_tiny: each output's empty cells */
    double *tiny_w;      /* p: the lowest frequency of one (rad/s) */
    char note[TF_ERRLEN];
};

int tf_bode_alloc(const tf_ss *ss, tf_quantity q, double wmin, double wmax, tf_bode_path path,
                  const char *const *names, tf_bode **out, char *err)
{
    tf_bode *b = calloc(1, sizeof *b);
    int rc;

    *out = NULL;
    if (b == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    b->path = path;
    b->q = q;
    b->p = ss->p;
    b->names = names;
    if (path == TF_BODE_FAST) {
        rc = tf_fastresp_alloc(ss, wmin, wmax, &b->fast, err);
    } else {
        rc = tf_freqresp_alloc(ss, TF_FREQ_HESS, &b->hess, err);
        if (rc == TF_OK)
            rc = tf_zpk_build(ss, q, &b->zpk, err);
        snprintf(b->note, sizeof b->note,
                 "Hessenberg solve at every frequency; phase on the branch of the factored "
                 "form's continuous phase");
    }
    if (rc != TF_OK) {
        tf_bode_free(b);
        return rc;
    }
    *out = b;
    return TF_OK;
}

/* Anchors a sparse Bode's phase on the branch of the factored form of its
 * quantity: made from zdisp, the displacement's form, when there is one
 * (no root computed again), else built from ss; without roots the phase
 * stays unwrapped along the grid. */
static void anchor_sparse(tf_bode *e, const tf_zpk *zdisp, const tf_ss *ss)
{
    char zerr[TF_ERRLEN];

    if (zdisp != NULL ? tf_zpk_for_quantity(zdisp, e->q, &e->zpk, zerr) != TF_OK
                      : tf_zpk_build(ss, e->q, &e->zpk, zerr) != TF_OK)
        e->zpk = NULL;
    if (e->zpk != NULL)
        snprintf(e->note, sizeof e->note,
                 "sparse second-order solve at every frequency, each certified by its error "
                 "bound; phase on the branch of the factored form's continuous phase");
}

int tf_bode_alloc_sparse_anchored(const tf_model *m, const size_t *out, size_t p, const tf_ss *ss,
                                  tf_quantity q, const char *const *names, tf_bode **b, char *err)
{
    int rc = tf_bode_alloc_sparse(m, out, p, q, names, b, err);

    if (rc == TF_OK)
        anchor_sparse(*b, NULL, ss);
    return rc;
}

int tf_bode_to_sparse(tf_bode **b, const tf_model *m, const size_t *out, const tf_ss *ss, char *err)
{
    tf_bode *e = NULL;
    int rc = tf_bode_alloc_sparse(m, out, (*b)->p, (*b)->q, (*b)->names, &e, err);

    if (rc != TF_OK)
        return rc;
    /* The roots the factored form's check was made of, when there are:
     * the zeros are the costly part (an eigenvalue problem each output). */
    anchor_sparse(e, (*b)->path == TF_BODE_FAST ? tf_fastresp_zpk((*b)->fast) : NULL, ss);
    tf_bode_free(*b);
    *b = e;
    return TF_OK;
}

int tf_bode_alloc_sparse(const tf_model *m, const size_t *out, size_t p, tf_quantity q,
                         const char *const *names, tf_bode **b, char *err)
{
    tf_bode *e = calloc(1, sizeof *e);
    int rc;

    *b = NULL;
    if (e == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    e->path = TF_BODE_SPARSE;
    e->q = q;
    e->p = p;
    e->names = names;
    snprintf(e->note, sizeof e->note,
             "sparse second-order solve at every frequency, each certified by its error "
             "bound");
    if ((rc = tf_sparse_alloc(m, out, p, &e->sparse, err)) != TF_OK) {
        tf_bode_free(e);
        return rc;
    }
    *b = e;
    return TF_OK;
}

int tf_bode_alloc_drive(const tf_drive *d, tf_quantity q, const char *const *names, tf_bode **b,
                        char *err)
{
    tf_bode *e = calloc(1, sizeof *e);
    int rc;

    *b = NULL;
    if (e == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    e->path = TF_BODE_DRIVE;
    e->q = TF_DISP; /* the drive's values carry their quantity */
    e->p = d->p;
    e->names = names;
    snprintf(e->note, sizeof e->note,
             "sparse second-order solve of the held body at every frequency, each output "
             "certified by its error bound");
    if ((rc = tf_driveresp_alloc(d, q, &e->drive, err)) != TF_OK) {
        tf_bode_free(e);
        return rc;
    }
    /* The factored form's phase reference up to the states the force path
     * keeps it at (run.c): beyond, its roots cost more than the Bode.  The
     * values never come from it, so roots it cannot have to working
     * precision (slow poles of a stiff damper beside a moving frame's
     * double pole at 0) leave the phase unwrapped instead. */
    if (d->hss != NULL && d->hss->n <= TF_FAST_MAX_STATES) {
        size_t used = strlen(e->note);
        char why[TF_ERRLEN];

        rc = tf_drive_zpk(d, q, &e->zpk, why);
        if (rc != TF_OK && rc != TF_ENUMERIC) {
            memcpy(err, why, TF_ERRLEN);
            tf_bode_free(e);
            return rc;
        }
        if (rc == TF_ENUMERIC)
            snprintf(e->note + used, sizeof e->note - used,
                     "; no factored form for the phase's branch (%.300s)", why);
        else
            snprintf(e->note + used, sizeof e->note - used,
                     "; phase on the branch of the factored form's continuous phase");
    }
    *b = e;
    return TF_OK;
}

void tf_bode_free(tf_bode *b)
{
    if (b == NULL)
        return;
    tf_driveresp_free(b->drive);
    tf_fastresp_free(b->fast);
    tf_freqresp_free(b->hess);
    tf_zpk_free(b->zpk);
    tf_sparse_free(b->sparse);
    free(b->tiny);
    free(b->tiny_w);
    free(b);
}

int tf_bode_allow_tiny(tf_bode *b, char *err)
{
    size_t k;

    if ((b->path != TF_BODE_SPARSE && b->path != TF_BODE_DRIVE) || b->tiny != NULL)
        return TF_OK;
    b->tiny = calloc(b->p ? b->p : 1, sizeof *b->tiny);
    b->tiny_w = malloc((b->p ? b->p : 1) * sizeof *b->tiny_w);
    if (b->tiny == NULL || b->tiny_w == NULL) {
        free(b->tiny);
        free(b->tiny_w);
        b->tiny = NULL;
        b->tiny_w = NULL;
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    for (k = 0; k < b->p; k++)
        b->tiny_w[k] = HUGE_VAL;
    if (b->path == TF_BODE_SPARSE)
        tf_sparse_mark_tiny(b->sparse, 1);
    else
        tf_driveresp_mark_tiny(b->drive, 1);
    return TF_OK;
}

size_t tf_bode_tiny(const tf_bode *b, size_t k, double *omega)
{
    if (b->tiny == NULL || b->tiny[k] == 0)
        return 0;
    *omega = b->tiny_w[k];
    return b->tiny[k];
}

int tf_bode_anchored(const tf_bode *b)
{
    return b->path == TF_BODE_HESS ||
           ((b->path == TF_BODE_SPARSE || b->path == TF_BODE_DRIVE) && b->zpk != NULL) ||
           (b->path == TF_BODE_FAST && tf_fastresp_has_phase(b->fast));
}

int tf_bode_factored(const tf_bode *b)
{
    return b->path == TF_BODE_FAST && tf_fastresp_is_fast(b->fast);
}

int tf_bode_blockwise(const tf_bode *b)
{
    /* The factored form's phase needs no neighbour, and its workspace is
     * read-only but for the Hessenberg fallback, which takes a lock. */
    return b->path == TF_BODE_FAST && tf_bode_anchored(b);
}

const char *tf_bode_note(const tf_bode *b)
{
    return b->path == TF_BODE_FAST ? tf_fastresp_note(b->fast) : b->note;
}

/* One thread's buffers, a chunk long, and where its share of the grid is. */
typedef struct {
    tf_bode *b;
    const double *omega;
    double *out;
    size_t ld, from, to;
    double *prev;             /* p: the last phases of the chunk before */
    double complex *h;        /* chunk x p responses */
    double *ref, *col, *rcol; /* chunk x p reference phases; one column, raw and reference */
    int rc;
    char err[TF_ERRLEN];
} share;

/* The responses of a chunk and, when anchored, their continuous reference
 * phases of the quantity (degrees). */
static int chunk_source(tf_bode *b, const double *w, size_t n, double complex *h, double *ref,
                        char *err)
{
    /* jw and -w^2 add 90 and 180 degrees to the displacement's phase. */
    double qphase = b->q == TF_VEL ? 90.0 : b->q == TF_ACC ? 180.0 : 0.0;
    size_t r, k, p = b->p;
    int rc;

    if (b->path == TF_BODE_SPARSE && b->zpk == NULL)
        return tf_sparse_sweep(b->sparse, w, n, h, err);
    if (b->path == TF_BODE_HESS || b->path == TF_BODE_DRIVE || b->path == TF_BODE_SPARSE) {
        if (b->path == TF_BODE_SPARSE && (rc = tf_sparse_sweep(b->sparse, w, n, h, err)) != TF_OK)
            return rc;
        for (r = 0; r < n && b->path == TF_BODE_DRIVE; r++)
            if ((rc = tf_driveresp_eval(b->drive, w[r], h + r * p, err)) != TF_OK)
                return rc;
        if (b->zpk == NULL)
            return TF_OK; /* a drive without its roots: unwrapped along the grid */
        if (b->path == TF_BODE_HESS && (rc = tf_freqresp_sweep(b->hess, w, n, h, err)) != TF_OK)
            return rc;
        for (r = 0; r < n; r++)
            for (k = 0; k < p; k++)
                ref[r * p + k] = tf_zpk_phase(b->zpk, k, w[r]);
        return TF_OK;
    }
    if ((rc = tf_fastresp_sweep(b->fast, w, n, h, tf_fastresp_has_phase(b->fast) ? ref : NULL,
                                err)) != TF_OK)
        return rc;
    if (tf_fastresp_has_phase(b->fast))
        for (r = 0; r < n * p; r++)
            ref[r] += qphase;
    return TF_OK;
}

/* Evaluates w[0..n) into rows (ld apart): the phase unwrapped and, with a
 * reference, on its branch; without one, the chunk continues from
 * s->prev, the last phases of the chunk before (first: the first chunk). */
static int chunk(share *s, const double *w, size_t n, int first, double *rows)
{
    tf_bode *b = s->b;
    int have_ref = tf_bode_anchored(b), rc;
    /* The factored form's continuous phase is the phase of the very value
     * it returns: then it is the unwrapped phase itself. */
    int exact_ref = b->path == TF_BODE_FAST && have_ref && tf_fastresp_is_fast(b->fast);
    size_t p = b->p, r, k, i0, i1;

    if ((rc = chunk_source(b, w, n, s->h, s->ref, s->err)) != TF_OK)
        return rc;
    for (k = 0; k < p; k++) {
        for (r = 0; r < n; r++) {
            double complex v = tf_freqresp_quantity(s->h[r * p + k], w[r], b->q);
            /* |v| >= max(|re|, |im|), and so is cabs(v), rounded as it is
             * within an ulp: where a part is normal and neither is nan, so
             * is |v|, and the two hypot calls below are not needed. */
            double are = fabs(creal(v)), aim = fabs(cimag(v));
            int normal = (are >= DBL_MIN || aim >= DBL_MIN) && !isnan(are + aim);

            /* Below a double's normal range: an empty cell, counted, when
             * allowed (tf_bode_allow_tiny); an exact 0 is refused. */
            if (!normal && b->tiny != NULL &&
                (isnan(creal(v)) || (v != 0.0 && cabs(v) < DBL_MIN))) {
                rows[r * s->ld + 2 * k] = NAN;
                s->col[r] = NAN;
                b->tiny[k]++;
                if (w[r] < b->tiny_w[k])
                    b->tiny_w[k] = w[r];
                continue;
            }
            if (!normal && !(cabs(v) >= DBL_MIN)) {
                char name[32];

                if (b->names == NULL)
                    snprintf(name, sizeof name, "output %zu", k + 1);
                /* The sparse solve holds its values as doubles: a response
                 * below their normal range (about -6150 dB) has lost
                 * significant bits, or comes out 0. */
                if (b->path == TF_BODE_SPARSE || b->path == TF_BODE_DRIVE || v != 0.0)
                    return tf_status_set(
                        s->err, TF_ENUMERIC,
                        "'%s' is below 1e-308 in double precision at %.17g rad/s (%.6g Hz): a "
                        "transmission zero on the frequency axis, or a response too small for "
                        "a double to hold with its digits; no gain in dB is printed",
                        b->names ? b->names[k] : name, w[r], w[r] / (2.0 * M_PI));
                return tf_status_set(s->err, TF_ENUMERIC,
                                     "'%s' is exactly 0 at %.17g rad/s (%.6g Hz: a transmission "
                                     "zero on the frequency axis): its gain in dB is -infinity",
                                     b->names ? b->names[k] : name, w[r], w[r] / (2.0 * M_PI));
            }
            rows[r * s->ld + 2 * k] = tf_freqresp_db(v);
            if (exact_ref) {
                s->col[r] = s->ref[r * p + k];
                continue;
            }
            s->col[r] = carg(v) * (180.0 / M_PI);
            if (have_ref)
                s->rcol[r] = s->ref[r * p + k];
        }
        if (!exact_ref)
            tf_freqresp_unwrap(s->col, have_ref ? s->rcol : NULL, n);
        /* The first and last phases present (all but empty cells). */
        for (i0 = 0; i0 < n && isnan(s->col[i0]); i0++)
            ;
        for (i1 = n; i1 > i0 && isnan(s->col[i1 - 1]); i1--)
            ;
        if (!have_ref && !first && i0 < n && !isnan(s->prev[k])) {
            double shift = 360.0 * round((s->prev[k] - s->col[i0]) / 360.0);

            for (r = 0; r < n; r++)
                s->col[r] += shift;
        }
        for (r = 0; r < n; r++)
            rows[r * s->ld + 2 * k + 1] = s->col[r];
        if (i1 > i0)
            s->prev[k] = s->col[i1 - 1];
        else if (first)
            s->prev[k] = NAN;
    }
    return TF_OK;
}

/* A thread's body: the rows of one share, chunk by chunk. */
static void *share_rows(void *arg)
{
    share *s = arg;
    size_t p = s->b->p, nb = s->to - s->from < BODE_CHUNK ? s->to - s->from : BODE_CHUNK, i;

    /* Buffers of a short grid's own length, not a chunk's: a caller that
     * evaluates a long grid block by block (tf_bode_blockwise) then reuses
     * the same small heap blocks instead of fresh pages each call. */
    nb = nb ? nb : 1;
    s->h = malloc(nb * p * sizeof *s->h);
    s->ref = malloc(nb * p * sizeof *s->ref);
    s->col = malloc(nb * sizeof *s->col);
    s->rcol = malloc(nb * sizeof *s->rcol);
    s->prev = malloc((p ? p : 1) * sizeof *s->prev);
    s->rc = TF_OK;
    if (!s->h || !s->ref || !s->col || !s->rcol || !s->prev)
        s->rc = tf_status_set(s->err, TF_ENOMEM, "out of memory");
    for (i = s->from; i < s->to && s->rc == TF_OK; i += nb) {
        size_t n = s->to - i < nb ? s->to - i : nb;

        s->rc = chunk(s, s->omega + i, n, i == 0, s->out + i * s->ld);
    }
    free(s->h);
    free(s->ref);
    free(s->col);
    free(s->rcol);
    free(s->prev);
    return NULL;
}

/* With a reference phase every chunk stands alone, and a long grid is split
 * between two threads; the error reported is the one at the lowest
 * frequency.  Without one, one share covers every row, since each chunk
 * continues the phase of the one before. */
int tf_bode_eval(tf_bode *b, const double *omega, size_t nf, double *out, size_t ld, char *err)
{
    share s[2] = {{0}, {0}};
    pthread_t tid;
    int threaded = 0;

    s[0].b = s[1].b = b;
    s[0].omega = s[1].omega = omega;
    s[0].out = s[1].out = out;
    s[0].ld = s[1].ld = ld;
    s[0].to = nf;
    if (b->path == TF_BODE_FAST && tf_bode_anchored(b) && nf >= TF_BODE_THREAD_MIN) {
        s[0].to = s[1].from = nf / 2;
        s[1].to = nf;
        threaded = pthread_create(&tid, NULL, share_rows, &s[1]) == 0;
        if (!threaded)
            s[0].to = nf; /* without a second thread, all of it on this one */
    }
    share_rows(&s[0]);
    if (threaded) {
        pthread_join(tid, NULL);
        if (s[0].rc == TF_OK && s[1].rc != TF_OK)
            s[0] = s[1];
    }
    if (s[0].rc != TF_OK)
        return tf_status_set(err, s[0].rc, "%s", s[0].err);
    return TF_OK;
}
