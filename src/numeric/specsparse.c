/* specsparse.c: the channels of a response spectrum through the certified sparse solves. */
#include <complex.h>

#include "tfgen/driveresp.h"
#include "tfgen/freqresp.h"
#include "tfgen/sparse.h"
#include "tfgen/spectrum.h"
#include "tfgen/status.h"
#include "tfgen/zpk.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#define TWO_PI 6.28318530717958647693

struct tf_spectrum_sparse {
    tf_sparse *sparse;    /* a force at masses: the model's solve (displacements) */
    tf_driveresp *drive;  /* otherwise: the drive's, in the quantity */
    tf_quantity q;        /* of the sparse solve's outputs */
    tf_weighting w;       /* TF_WEIGHT_NONE: no weighted channels */
    int input;            /* channel 0 is the input's acceleration (a motion) */
    size_t p, nch, nout;  /* outputs; channels; channels with the weighted ones */
    double complex *h;    /* p: one frequency's outputs */
    double complex *pole; /* npole: the model's, then the weighting's */
    size_t npole;
    size_t *tiny;   /* nch: values below DBL_MIN taken as 0 */
    double *tiny_f; /* nch: the lowest frequency of them, Hz */
};

void tf_spectrum_sparse_free(tf_spectrum_sparse *ws)
{
    if (ws == NULL)
        return;
    tf_sparse_free(ws->sparse);
    tf_driveresp_free(ws->drive);
    free(ws->h);
    free(ws->pole);
    free(ws->tiny);
    free(ws->tiny_f);
    free(ws);
}

/* The shared part of both constructors: the channels' arrays, and the poles
 * of ss (the model's or the held body's) followed by the weighting's. */
static int common(tf_spectrum_sparse *ws, size_t p, int input, const tf_ss *ss, tf_quantity q,
                  tf_weighting w, char *err)
{
    tf_lti *filt = NULL;
    size_t nw = tf_weighting_order(w), k;
    int rc = TF_OK;

    ws->q = q;
    ws->w = w;
    ws->p = p;
    ws->input = input;
    ws->nch = p + (input ? 1 : 0);
    ws->nout = w == TF_WEIGHT_NONE ? ws->nch : 2 * ws->nch;
    ws->npole = ss->n + (w == TF_WEIGHT_NONE ? 0 : nw);
    ws->h = malloc((p + 1) * sizeof *ws->h);
    ws->pole = malloc((ws->npole + 1) * sizeof *ws->pole);
    ws->tiny = calloc(ws->nch, sizeof *ws->tiny);
    ws->tiny_f = malloc(ws->nch * sizeof *ws->tiny_f);
    if (!ws->h || !ws->pole || !ws->tiny || !ws->tiny_f)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu poles", ws->npole);
    for (k = 0; k < ws->nch; k++)
        ws->tiny_f[k] = HUGE_VAL;
    if ((rc = tf_zpk_poles(ss, ws->pole, err)) != TF_OK)
        return rc;
    if (w != TF_WEIGHT_NONE && (rc = tf_weighting_ss(w, &filt, err)) == TF_OK)
        rc = tf_lti_poles(filt, ws->pole + ss->n, err);
    tf_lti_free(filt);
    return rc;
}

int tf_spectrum_sparse_alloc(const tf_model *m, const size_t *out, size_t p, const tf_ss *ss,
                             tf_quantity q, tf_weighting w, tf_spectrum_sparse **ws, char *err)
{
    tf_spectrum_sparse *r;
    int rc;

    *ws = NULL;
    if ((unsigned)w >= TF_WEIGHTING_COUNT)
        return tf_status_set(err, TF_EINPUT, "unknown weighting %d", (int)w);
    if ((r = calloc(1, sizeof *r)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    if ((rc = common(r, p, 0, ss, q, w, err)) == TF_OK &&
        (rc = tf_sparse_alloc(m, out, p, &r->sparse, err)) == TF_OK)
        tf_sparse_mark_tiny(r->sparse, 1);
    if (rc != TF_OK) {
        tf_spectrum_sparse_free(r);
        return rc;
    }
    *ws = r;
    return TF_OK;
}

int tf_spectrum_sparse_alloc_drive(const tf_drive *d, tf_quantity q, tf_weighting w,
                                   tf_spectrum_sparse **ws, char *err)
{
    /* As the drive's peaks: the held body's poles for a motion, the
     * model's for a force (the force model is the model). */
    const tf_ss *ss = d->motion ? d->hss : d->fss;
    tf_spectrum_sparse *r;
    int rc;

    *ws = NULL;
    if ((unsigned)w >= TF_WEIGHTING_COUNT)
        return tf_status_set(err, TF_EINPUT, "unknown weighting %d", (int)w);
    if (ss == NULL)
        return tf_status_set(err, TF_EINPUT,
                             "the response spectra of a drive need its poles, from the dense "
                             "state space that a model of %zu masses does not have",
                             d->model->n_mass);
    if ((r = calloc(1, sizeof *r)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    if ((rc = common(r, d->p, d->motion, ss, q, w, err)) == TF_OK &&
        (rc = tf_driveresp_alloc(d, q, &r->drive, err)) == TF_OK)
        tf_driveresp_mark_tiny(r->drive, 1);
    if (rc != TF_OK) {
        tf_spectrum_sparse_free(r);
        return rc;
    }
    *ws = r;
    return TF_OK;
}

int tf_spectrum_sparse_fn(void *ctx, double f_hz, double complex *h, char *err)
{
    tf_spectrum_sparse *ws = ctx;
    double omega = TWO_PI * f_hz;
    size_t c = 0, k;
    int rc;

    rc = ws->sparse != NULL ? tf_sparse_eval(ws->sparse, omega, ws->h, err)
                            : tf_driveresp_eval(ws->drive, omega, ws->h, err);
    if (rc != TF_OK)
        return rc;
    if (ws->input)
        h[c++] = 1.0;
    for (k = 0; k < ws->p; k++, c++) {
        /* The model's solve gives displacements, the drive's the quantity. */
        double complex v =
            ws->sparse != NULL ? tf_freqresp_quantity(ws->h[k], omega, ws->q) : ws->h[k];

        /* NaN: marked below DBL_MIN by the solve (tf_sparse_mark_tiny). */
        if (isnan(creal(v)) || (v != 0.0 && cabs(v) < DBL_MIN)) {
            v = 0.0;
            ws->tiny[c]++;
            if (f_hz < ws->tiny_f[c])
                ws->tiny_f[c] = f_hz;
        }
        h[c] = v;
    }
    if (ws->w != TF_WEIGHT_NONE) {
        double complex wt = tf_weighting_eval(ws->w, f_hz);

        for (k = 0; k < ws->nch; k++)
            h[ws->nch + k] = h[k] * wt;
    }
    return TF_OK;
}

size_t tf_spectrum_sparse_channels(const tf_spectrum_sparse *ws)
{
    return ws->nout;
}

size_t tf_spectrum_sparse_tiny(const tf_spectrum_sparse *ws, size_t k, double *f_hz)
{
    if (k >= ws->nch)
        return 0;
    if (ws->tiny[k] > 0 && f_hz != NULL)
        *f_hz = ws->tiny_f[k];
    return ws->tiny[k];
}

int tf_spectrum_sparse_ms(const tf_psd *psd, tf_spectrum_sparse *ws, double *ms, char *err)
{
    return tf_spectrum_ms(psd, tf_spectrum_sparse_fn, ws, ws->nout, ws->pole, ws->npole, 0.0, ms,
                          err);
}
