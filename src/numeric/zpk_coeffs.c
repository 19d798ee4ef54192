/* zpk_coeffs.c: the coefficient form from the roots, and its self-check against the state space. */
#include "tfgen/zpk.h"
#include "tfgen/poly.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdlib.h>

int tf_zpk_coeffs(const tf_zpk *z, size_t k, double *num, double *den, char *err)
{
    int rc = tf_poly_from_roots(z->zero + k * z->n, z->n_zero[k], z->gain[k], num, err);

    if (rc == TF_OK)
        rc = tf_poly_from_roots(z->pole, z->n, 1.0, den, err);
    return rc;
}

int tf_zpk_coeffs_allowed(const char *source, size_t n_mass, size_t states, char *err)
{
    if (states <= TF_COEFF_MAX_STATES)
        return TF_OK;
    return tf_status_set(err, TF_EINPUT,
                         "model '%s' has %zu masses, %zu states: the coefficient form is limited "
                         "to %d states (degree %d), beyond which a double does not hold its "
                         "coefficients meaningfully; the factored form (poles, zeros, gain) has "
                         "no such limit",
                         source, n_mass, states, TF_COEFF_MAX_STATES, TF_COEFF_MAX_STATES);
}

int tf_zpk_coeff_error(const tf_ss *ss, const tf_zpk *z, const double *const *num,
                       const double *den, const double *omega, size_t nf, double *maxrel, char *err)
{
    size_t p = z->p, i, k;
    double complex *h = malloc((p ? p : 1) * sizeof *h);
    tf_freqresp *fr = NULL;
    int rc;

    if (h == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (k = 0; k < p; k++)
        maxrel[k] = 0.0;
    if ((rc = tf_freqresp_alloc(ss, TF_FREQ_HESS, &fr, err)) != TF_OK)
        goto done;
    for (i = 0; i < nf; i++) {
        double complex s = CMPLX(0.0, omega[i]);
        double complex d = tf_poly_eval(den, z->n, s);

        if ((rc = tf_freqresp_eval(fr, omega[i], h, err)) != TF_OK)
            goto done;
        for (k = 0; k < p; k++) {
            double complex want = tf_freqresp_quantity(h[k], omega[i], z->quantity);
            double complex got = tf_poly_eval(num[k], z->n_zero[k], s) / d;
            double e = cabs(got - want) / cabs(want);

            if (!isfinite(e))
                e = INFINITY;
            maxrel[k] = fmax(maxrel[k], e);
        }
    }
done:
    tf_freqresp_free(fr);
    free(h);
    return rc;
}
