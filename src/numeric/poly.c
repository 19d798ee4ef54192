/* poly.c: real polynomials from roots (conjugate pairs as real quadratics) and Horner evaluation.
 */
#include "tfgen/poly.h"
#include "tfgen/status.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Multiplies coef[0..d] (degree d) by s^2 + p s + q in place; coef holds d + 3. */
static void mul_quad(double *coef, size_t d, double p, double q)
{
    size_t i;

    coef[d + 1] = 0.0;
    coef[d + 2] = 0.0;
    for (i = d + 2; i >= 2; i--)
        coef[i] += p * coef[i - 1] + q * coef[i - 2];
    coef[1] += p * coef[0];
}

/* Multiplies coef[0..d] by s - r in place; coef holds d + 2. */
static void mul_lin(double *coef, size_t d, double r)
{
    size_t i;

    coef[d + 1] = 0.0;
    for (i = d + 1; i >= 1; i--)
        coef[i] -= r * coef[i - 1];
}

/* TF_ENUMERIC when a coefficient of coef[0..d] (a partial product of a
 * degree-n polynomial) is not a normal double: beyond 1.8e308 (or
 * infinite, or NaN) it cannot be written, and a nonzero one below 2.2e-308
 * (DBL_MIN) has lost its last digits, and so would every coefficient made
 * from it.  An exact 0 is kept. */
static int check_range(const double *coef, size_t d, size_t n, char *err)
{
    size_t i;

    for (i = 0; i <= d; i++) {
        double a = fabs(coef[i]);

        if (!(a <= DBL_MAX))
            return tf_status_set(err, TF_ENUMERIC,
                                 "the coefficient of s^%zu of a degree-%zu polynomial is beyond "
                                 "the range of a double (1.8e308)",
                                 n - i, n);
        if (a != 0.0 && a < DBL_MIN)
            return tf_status_set(err, TF_ENUMERIC,
                                 "the coefficient of s^%zu of a degree-%zu polynomial is below "
                                 "the range of a double (2.2e-308), its digits lost",
                                 n - i, n);
    }
    return TF_OK;
}

int tf_poly_from_roots(const double complex *roots, size_t n, double lead, double *coef, char *err)
{
    unsigned char *used = calloc(n ? n : 1, 1);
    size_t i, j, d = 0, nzero = 0;
    int rc = TF_OK;

    if (used == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    coef[0] = lead;
    if ((rc = check_range(coef, 0, n, err)) != TF_OK)
        goto done;
    for (i = 0; i < n; i++) {
        double complex r = roots[i];

        if (used[i])
            continue;
        used[i] = 1;
        if (r == 0.0) {
            nzero++;
        } else if (cimag(r) == 0.0) {
            mul_lin(coef, d, creal(r));
            d += 1;
        } else {
            size_t best = n;
            double bestd = INFINITY;

            for (j = i + 1; j < n; j++) {
                double dist = cabs(roots[j] - conj(r));

                if (!used[j] && dist < bestd) {
                    bestd = dist;
                    best = j;
                }
            }
            if (best == n || bestd > TF_POLY_CONJ_TOL * cabs(r)) {
                rc = tf_status_set(err, TF_EINPUT,
                                   "root %.17g%+.17gi has no conjugate partner: not a real "
                                   "polynomial",
                                   creal(r), cimag(r));
                goto done;
            }
            used[best] = 1;
            /* (s - r)(s - conj r) = s^2 - 2 Re(r) s + |r|^2, from the root
             * with the positive imaginary part (the pair is symmetric). */
            mul_quad(coef, d, -2.0 * creal(r), creal(r) * creal(r) + cimag(r) * cimag(r));
            d += 2;
        }
        /* Every partial product, so that no coefficient is made from one
         * that over- or underflowed. */
        if ((rc = check_range(coef, d, n, err)) != TF_OK)
            goto done;
    }
    /* Exact zero roots shift the polynomial: the low coefficients are +0.0. */
    for (i = 0; i < nzero; i++)
        coef[d + 1 + i] = 0.0;
done:
    free(used);
    return rc;
}

double complex tf_poly_eval(const double *coef, size_t deg, double complex s)
{
    double complex h = coef[0];
    size_t i;

    for (i = 1; i <= deg; i++)
        h = h * s + coef[i];
    return h;
}
