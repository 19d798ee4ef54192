/* polyfmt.c: coefficients and polynomials formatted for the --tf report (formatting only). */
#include "tfgen/polyfmt.h"
#include "tfgen/report.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
    /* Full precision in MATLAB syntax: the shortest decimal that reads
     * back to the same double (0.1, not 0.10000000000000001). */
    if (style == TF_POLY_PLAIN && digits == 17)
        return tf_report_shortest(buf, len, a);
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
