/* drivepeaks.c: a drive's peaks: a large one's by the sloped search on its held body's solves. */
#include "tfgen/driveresp.h"
#include "tfgen/status.h"
#include "tfgen/wgain.h"
#include "tfgen/zpk.h"

#include <stdlib.h>

/* The search's workspace: a drive's evaluation and the weighting in series
 * with it (TF_WEIGHT_NONE: none). */
typedef struct {
    tf_driveresp *r;
    tf_weighting w;
} weighted;

/* fn of c->r, through the weighting if there is one (wgain.h adds its gain
 * and its slope d ln|W| / d ln w, both exact). */
static int through(tf_gain_fn fn, void *ctx, size_t k, double omega, double *db, double *slope,
                   char *err)
{
    weighted *c = ctx;
    tf_wgain g;

    if (c->w == TF_WEIGHT_NONE)
        return fn(c->r, k, omega, db, slope, err);
    g.fn = fn;
    g.ctx = c->r;
    g.w = c->w;
    return tf_wgain_fn(&g, k, omega, db, slope, err);
}

static int gain_fn(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    return through(tf_driveresp_gain, ctx, k, omega, db, slope, err);
}

static int grid_fn(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    return through(tf_driveresp_grid_gain, ctx, k, omega, db, slope, err);
}

static int step_fn(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    return through(tf_driveresp_step_gain, ctx, k, omega, db, slope, err);
}

static void forget_fn(void *ctx)
{
    tf_driveresp_forget(((weighted *)ctx)->r);
}

int tf_driveresp_peaks(const tf_drive *d, tf_quantity q, tf_weighting wt, const tf_grid *g,
                       const char *const *names, tf_peaks_set **out, char *err)
{
    static const tf_peaks_sloped_fns fns = {gain_fn, grid_fn, step_fn, forget_fn};
    /* The poles are the held body's for a motion, the model's for a force
     * (the force model is the model): the zeros' eigenvalue problems, one
     * per output, are what the sloped search saves. */
    const tf_ss *ss = d->motion ? d->hss : d->fss;
    weighted c[2] = {{NULL, wt}, {NULL, wt}};
    double complex *pole = NULL;
    char why[TF_ERRLEN];
    int rc;

    *out = NULL;
    if (ss == NULL)
        return tf_status_set(err, TF_EINPUT,
                             "the peaks of a drive need its poles, from the dense state space "
                             "that a model of %zu masses does not have",
                             d->model->n_mass);
    if ((pole = malloc((ss->n ? ss->n : 1) * sizeof *pole)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu poles", ss->n);
    if ((rc = tf_zpk_poles_rough(ss, pole, why, err)) == TF_OK &&
        (rc = tf_driveresp_alloc(d, q, &c[0].r, err)) == TF_OK &&
        (rc = tf_driveresp_alloc(d, q, &c[1].r, err)) == TF_OK &&
        (rc = tf_peaks_search_sloped(&fns, &c[0], &c[1], d->p, pole, ss->n, g, names, out, err)) ==
            TF_OK) {
        (*out)->sparse = 2;
        tf_peaks_drop_poles(*out, why);
    }
    tf_driveresp_free(c[0].r);
    tf_driveresp_free(c[1].r);
    free(pole);
    return rc;
}

int tf_driveresp_search_zpk(const tf_drive *d, tf_quantity q, tf_weighting wt, const tf_zpk *z,
                            const tf_grid *g, const char *const *names, tf_peaks_set **out,
                            char *err)
{
    tf_driveresp *r = NULL;
    tf_wgain wg;
    int rc;

    *out = NULL;
    if (z == NULL)
        return tf_driveresp_peaks(d, q, wt, g, names, out, err);
    if ((rc = tf_driveresp_alloc(d, q, &r, err)) == TF_OK) {
        /* Weighted: the drive's gain and the filter's, in series. */
        wg.fn = tf_driveresp_gain;
        wg.ctx = r;
        wg.w = wt;
        rc = wt != TF_WEIGHT_NONE
                 ? tf_peaks_search_fn(tf_wgain_fn, &wg, d->p, z, g, names, out, err)
                 : tf_peaks_search_fn(tf_driveresp_gain, r, d->p, z, g, names, out, err);
    }
    tf_driveresp_free(r);
    return rc;
}

int tf_driveresp_search(const tf_drive *d, tf_quantity q, tf_weighting wt, const tf_grid *g,
                        const char *const *names, tf_peaks_set **out, char *err)
{
    tf_zpk *z = NULL;
    int rc;

    *out = NULL;
    if (d->held->n_mass < TF_PEAKS_SPARSE_MIN && (rc = tf_drive_zpk(d, q, &z, err)) != TF_OK &&
        rc != TF_ENUMERIC)
        return rc;
    rc = tf_driveresp_search_zpk(d, q, wt, z, g, names, out, err);
    tf_zpk_free(z);
    return rc;
}
