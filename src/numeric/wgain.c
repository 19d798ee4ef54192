/* wgain.c: the gain and slope of a response in series with an ISO 2631-1 weighting. */
#include "tfgen/wgain.h"

#include <complex.h>
#include <math.h>

int tf_wgain_fn(void *ctx, size_t k, double omega, double *db, double *slope, char *err)
{
    const tf_wgain *g = ctx;
    double f = omega / (2.0 * M_PI);
    int rc;

    if ((rc = g->fn(g->ctx, k, omega, db, slope, err)) != 0)
        return rc;
    /* The product's gain in dB is the sum; its log slope the sum of slopes. */
    *db += tf_weighting_db(g->w, f);
    if (slope != NULL)
        *slope += creal(tf_weighting_dlog(g->w, f));
    return 0;
}
