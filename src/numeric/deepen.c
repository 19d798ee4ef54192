/* deepen.c: a sloped peak search's grid, halved where its samples cannot resolve it. */
#include "tfgen/peaks.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdlib.h>

/*
 * The sparse searches know the poles but not the zeros: a pole's detail
 * seeds its resonance, and a notch, or a shoulder between a notch and a
 * resonance, shows only in how the grid's gains and slopes change from
 * one sample to the next.  tf_peaks_unresolved judges an interval from its
 * ends; tf_peaks_deepen halves (in ln w) every interval so judged until
 * none is left.
 */

/* An interval is resolved when the slope changes by at most this across
 * it (in ln w): a pole's own detail, one half-width apart, changes it by
 * 0.5 at most; a notch or a resonance narrower than the interval by 2 or
 * more. */
#define DEEPEN_SLOPE_CHANGE 1.0

/* An interval whose ends rise (or fall) alike is unresolved where the
 * cubic of its ends flattens inside to under this share of the smaller end
 * slope. */
#define DEEPEN_DIP 0.5

/* ... or where one end's slope is under this share of the other's: the
 * gain flattens across it towards a turn that may lie just inside (a
 * 0.002 dB bump at -102 dB, the transmissibility to the far end of
 * bench/branched.py 111 47 from 0.01 to 1000 Hz, lay where the slope went
 * from -16 to -0.3 across one interval, whose cubic turned just beyond
 * its end). */
#define DEEPEN_FLATTEN 0.1

/* ... in both cases only where the gain changes across it by at least
 * this (in ln|H|, about 1e-8 dB): below, the cubic's bend is the rounding
 * of flat gains (a range far below the first resonance), which halving
 * never resolves, and no bump that small is a peak anyone can use. */
#define DEEPEN_FLAT 1e-9

/* Intervals under this (relative) are not halved again. */
#define DEEPEN_MIN_REL 1e-9

int tf_peaks_cubic_extreme(double h, double f0, double f1, double g0, double g1, double *t,
                           double *q)
{
    double d = (f1 - f0) / h, a1 = 2.0 * (3.0 * d - 2.0 * g0 - g1), a2 = 3.0 * (g0 + g1 - 2.0 * d);

    /* The cubic's slope is g0 + a1 t + a2 t^2 on t in [0, 1]. */
    if (a2 == 0.0)
        return 0;
    *t = -a1 / (2.0 * a2);
    if (!(*t > 0.0 && *t < 1.0))
        return 0;
    *q = g0 + *t * (a1 + a2 * *t);
    return 1;
}

int tf_peaks_unresolved(double w0, double w1, double db0, double db1, double g0, double g1)
{
    double h = log(w1 / w0), f0 = db0 * (M_LN10 / 20.0), f1 = db1 * (M_LN10 / 20.0);
    double t, q, gmin;

    if (isnan(f0) || isnan(f1) || isnan(g0) || isnan(g1) || !(w1 - w0 > DEEPEN_MIN_REL * w1))
        return 0;
    if (fabs(g1 - g0) * h > DEEPEN_SLOPE_CHANGE)
        return 1;
    gmin = fmin(fabs(g0), fabs(g1));
    if (!(g0 * g1 > 0.0) || !(gmin > TF_PEAK_SLOPE_TOL) || !(gmin * h > DEEPEN_FLAT))
        return 0;
    if (gmin < DEEPEN_FLATTEN * fmax(fabs(g0), fabs(g1)))
        return 1;
    if (!tf_peaks_cubic_extreme(h, f0, f1, g0, g1, &t, &q))
        return 0;
    return g0 > 0.0 ? q < DEEPEN_DIP * gmin : q > -DEEPEN_DIP * gmin;
}

/* Element (i, c) of a deepened array of nw frequencies and ncol columns. */
static size_t cell(int by_column, size_t nw, size_t ncol, size_t i, size_t c)
{
    return by_column ? c * nw + i : i * ncol + c;
}

/* One round of tf_peaks_deepen: the midpoints of the nmid intervals marked
 * in mark, evaluated by fill and merged in. */
static int deepen_round(tf_peaks_fill_fn fill, void *ctx, size_t ncol, int by_column, double **w,
                        size_t *nw, double **db, double **gs, const unsigned char *mark,
                        size_t nmid, char *err)
{
    const size_t n = *nw, n2 = n + nmid;
    double *mw = malloc(nmid * sizeof *mw), *w2 = malloc(n2 * sizeof *w2);
    double *mdb = malloc(nmid * ncol * sizeof *mdb), *mgs = malloc(nmid * ncol * sizeof *mgs);
    double *db2 = malloc(n2 * ncol * sizeof *db2), *gs2 = malloc(n2 * ncol * sizeof *gs2);
    size_t i, j, c;
    int rc = TF_OK;

    if (!mw || !w2 || !mdb || !mgs || !db2 || !gs2) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", n2);
        goto done;
    }
    for (i = j = 0; i + 1 < n; i++)
        if (mark[i])
            mw[j++] = sqrt((*w)[i] * (*w)[i + 1]);
    if ((rc = fill(ctx, mw, nmid, mdb, mgs, err)) != TF_OK)
        goto done;
    for (i = j = 0; i < n; i++) {
        w2[i + j] = (*w)[i];
        for (c = 0; c < ncol; c++) {
            db2[cell(by_column, n2, ncol, i + j, c)] = (*db)[cell(by_column, n, ncol, i, c)];
            gs2[cell(by_column, n2, ncol, i + j, c)] = (*gs)[cell(by_column, n, ncol, i, c)];
        }
        if (i + 1 < n && mark[i]) {
            w2[i + j + 1] = mw[j];
            for (c = 0; c < ncol; c++) {
                db2[cell(by_column, n2, ncol, i + j + 1, c)] =
                    mdb[cell(by_column, nmid, ncol, j, c)];
                gs2[cell(by_column, n2, ncol, i + j + 1, c)] =
                    mgs[cell(by_column, nmid, ncol, j, c)];
            }
            j++;
        }
    }
    free(*w);
    free(*db);
    free(*gs);
    *w = w2;
    *db = db2;
    *gs = gs2;
    *nw = n2;
    w2 = db2 = gs2 = NULL;
done:
    free(mw);
    free(w2);
    free(mdb);
    free(mgs);
    free(db2);
    free(gs2);
    return rc;
}

int tf_peaks_deepen(tf_peaks_fill_fn fill, void *ctx, size_t ncol, int by_column, double **w,
                    size_t *nw, double **db, double **gs, char *err)
{
    const size_t limit = TF_DEEPEN_GROWTH * *nw;
    unsigned char *mark = NULL, *fresh = NULL;
    size_t round, i, j, c, nmid;
    int rc = TF_OK;

    for (round = 0; round < TF_DEEPEN_ROUNDS && *nw < limit; round++) {
        const size_t n = *nw;

        /* After the first round only the halves of the intervals just
         * halved are judged: the others were resolved, from the same ends. */
        if (round > 0) {
            unsigned char *f = calloc(n ? n : 1, 1);

            /* Old interval i starts at new point j; halved, it is new
             * intervals j and j + 1. */
            for (i = j = 0; f != NULL && i + 1 < n - nmid; i++, j++)
                if (mark[i]) {
                    f[j] = f[j + 1] = 1;
                    j++;
                }
            free(fresh);
            fresh = f;
        }
        free(mark);
        if ((mark = calloc(n ? n : 1, 1)) == NULL || (round > 0 && fresh == NULL)) {
            rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", n);
            break;
        }
        for (i = nmid = 0; i + 1 < n && n + nmid < limit; i++)
            for (c = 0; c < ncol && !mark[i] && (round == 0 || fresh[i]); c++) {
                size_t a = cell(by_column, n, ncol, i, c), b = cell(by_column, n, ncol, i + 1, c);

                if (tf_peaks_unresolved((*w)[i], (*w)[i + 1], (*db)[a], (*db)[b], (*gs)[a],
                                        (*gs)[b])) {
                    mark[i] = 1;
                    nmid++;
                }
            }
        if (nmid == 0)
            break;
        if ((rc = deepen_round(fill, ctx, ncol, by_column, w, nw, db, gs, mark, nmid, err)) !=
            TF_OK)
            break;
    }
    free(mark);
    free(fresh);
    return rc;
}
