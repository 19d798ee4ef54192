/* poly.c: real polynomials from roots (conjugate pairs as real quadratics), Horner, printing. */
#include "tfgen/poly.h"
#include "tfgen/status.h"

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

int tf_poly_from_roots(const double complex *roots, size_t n, double lead, double *coef, char *err)
{
    unsigned char *used = calloc(n ? n : 1, 1);
    size_t i, j, d = 0, nzero = 0;
    int rc = TF_OK;

    if (used == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    coef[0] = lead;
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

/* Strips trailing zeros (and a trailing '.') from the mantissa in m. */
static void strip_zeros(char *m)
{
    char *dot = strchr(m, '.'), *e;

    if (dot == NULL)
        return;
    e = m + strlen(m) - 1;
    while (e > dot && *e == '0')
        *e-- = '\0';
    if (e == dot)
        *e = '\0';
}

int tf_poly_format_coef(double v, int digits, tf_poly_style style, char *buf, size_t len)
{
    char m[64];
    int e;
    double a = fabs(v);

    if (digits < 1)
        digits = 1;
    if (digits > 17)
        digits = 17;
    if (style == TF_POLY_PLAIN)
        return snprintf(buf, len, "%.*g", digits, a);
    if (a == 0.0)
        return snprintf(buf, len, "0");
    /* Round first, then decide on the notation: 99999.7 is 1 x 10^5. */
    snprintf(m, sizeof m, "%.*e", digits - 1, a);
    e = atoi(strchr(m, 'e') + 1);
    if (e >= -3 && e < 5) {
        /* The rounded value with digits - 1 - e decimals: `digits`
         * significant ones, and 17246 at 4 digits prints as 17250. */
        int dec = digits - 1 - e;

        snprintf(m, sizeof m, "%.*f", dec > 0 ? dec : 0, strtod(m, NULL));
        strip_zeros(m);
        return snprintf(buf, len, "%s", m);
    }
    *strchr(m, 'e') = '\0';
    strip_zeros(m);
    if (style == TF_POLY_LATEX)
        return snprintf(buf, len, "%s \\times 10^{%d}", m, e);
    return snprintf(buf, len, "%s x 10^%d", m, e);
}

size_t tf_poly_format_size(size_t deg, int digits)
{
    /* A term: " - " + mantissa (digits + 2) + " \times 10^{-308}" + " s^{NNNNNNNNNN}". */
    return (deg + 1) * ((size_t)(digits > 0 ? digits : 1) + 48) + 16;
}

/* Appends to buf at *pos (len bytes); returns 0, or -1 once it is full. */
static int append(char *buf, size_t len, size_t *pos, const char *s)
{
    size_t l = strlen(s);

    if (*pos + l + 1 > len) {
        if (*pos + 1 < len) {
            memcpy(buf + *pos, s, len - *pos - 1);
            *pos = len - 1;
        }
        buf[*pos] = '\0';
        return -1;
    }
    memcpy(buf + *pos, s, l + 1);
    *pos += l;
    return 0;
}

int tf_poly_format(const double *coef, size_t deg, int digits, tf_poly_style style, char *buf,
                   size_t len)
{
    size_t pos = 0, i;
    int first = 1, bad = 0;
    char num[80], term[128];

    if (len == 0)
        return TF_EINPUT;
    buf[0] = '\0';
    if (style == TF_POLY_PLAIN) {
        bad |= append(buf, len, &pos, "[");
        for (i = 0; i <= deg && !bad; i++) {
            tf_poly_format_coef(coef[i], digits, style, num, sizeof num);
            snprintf(term, sizeof term, "%s%s%s", i ? " " : "", coef[i] < 0.0 ? "-" : "", num);
            bad |= append(buf, len, &pos, term);
        }
        bad |= append(buf, len, &pos, "]");
        return bad ? TF_EINPUT : TF_OK;
    }
    for (i = 0; i <= deg && !bad; i++) {
        size_t power = deg - i;
        double c = coef[i];
        char spow[40];

        if (c == 0.0)
            continue;
        if (power == 0)
            spow[0] = '\0';
        else if (power == 1)
            snprintf(spow, sizeof spow, "s");
        else if (style == TF_POLY_LATEX)
            snprintf(spow, sizeof spow, "s^{%zu}", power);
        else
            snprintf(spow, sizeof spow, "s^%zu", power);
        tf_poly_format_coef(c, digits, style, num, sizeof num);
        if (power > 0 && fabs(c) == 1.0)
            num[0] = '\0';
        snprintf(term, sizeof term, "%s%s%s%s",
                 first ? (c < 0.0 ? "-" : "") : (c < 0.0 ? " - " : " + "), num,
                 num[0] && spow[0] ? " " : "", spow);
        bad |= append(buf, len, &pos, term);
        first = 0;
    }
    if (first && !bad)
        bad |= append(buf, len, &pos, "0");
    return bad ? TF_EINPUT : TF_OK;
}
