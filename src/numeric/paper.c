/* paper.c: reading the printed Figure 21-23 coefficients and the one-unit matching rule. */
#include "tfgen/paper.h"
#include "tfgen/ss.h"
#include "tfgen/zpk.h"
#include "tfgen/status.h"

#include "model/embedded.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

int tf_paper_unit(const char *text, double *value, double *unit)
{
    const char *p = text, *dot = NULL, *last = NULL, *first_int = NULL;
    char *end;
    long ex = 0;
    int frac = 0, trailing = 0, digits = 0;

    if (*p == '+' || *p == '-')
        p++;
    for (; isdigit((unsigned char)*p) || *p == '.'; p++) {
        if (*p == '.') {
            if (dot)
                return TF_EPARSE;
            dot = p;
            continue;
        }
        digits++;
        if (dot)
            frac++;
        if (!first_int)
            first_int = p;
        last = p;
    }
    if (digits == 0)
        return TF_EPARSE;
    if (*p == 'e' || *p == 'E') {
        errno = 0;
        ex = strtol(p + 1, &end, 10);
        if (end == p + 1 || *end != '\0' || errno == ERANGE || ex > 400 || ex < -400)
            return TF_EPARSE;
    } else if (*p != '\0') {
        return TF_EPARSE;
    }
    errno = 0;
    *value = strtod(text, &end);
    if (errno == ERANGE || !isfinite(*value))
        return TF_EPARSE;
    if (!dot) {
        /* A whole number: its trailing zeros are not significant (MATLAB's
         * short format prints 1.725e4 as 17250), but a lone 0 is. */
        const char *q = last;

        while (q > first_int && *q == '0') {
            trailing++;
            q--;
        }
    }
    *unit = pow(10.0, (double)(ex + trailing - frac));
    return TF_OK;
}

const char *tf_paper_status_name(tf_paper_status s)
{
    switch (s) {
    case TF_PAPER_MATCH:
        return "match";
    case TF_PAPER_ROUNDOFF:
        return "round-off";
    case TF_PAPER_DIFFER:
        break;
    }
    return "differ";
}

tf_paper_status tf_paper_classify(const tf_paper_coef *c, double computed, int rigid_zero)
{
    if (rigid_zero && computed == 0.0 && c->printed != 0.0)
        return TF_PAPER_ROUNDOFF;
    /* Within one unit of the last printed digit, whether the paper rounded
     * or truncated.  The unit carries the rounding of 10^e itself (about
     * 1 ulp), far below the digit it measures. */
    return fabs(computed - c->printed) <= c->unit ? TF_PAPER_MATCH : TF_PAPER_DIFFER;
}

/* Copies field [s, e) into dst (size len); returns -1 when it does not fit. */
static int field(char *dst, size_t len, const char *s, const char *e)
{
    size_t l = (size_t)(e - s);

    if (l >= len)
        return -1;
    memcpy(dst, s, l);
    dst[l] = '\0';
    return 0;
}

/* Parses one data line [s, e) with line number ln into c. */
static int parse_row(const char *s, const char *e, unsigned ln, const char *source,
                     tf_paper_coef *c, char *err)
{
    const char *f[6], *fe[6];
    char buf[64], *end;
    size_t nf = 0;
    long v;

    memset(c, 0, sizeof *c);
    c->line = ln;
    f[0] = s;
    for (const char *p = s;; p++) {
        if (p == e || *p == '\t') {
            fe[nf++] = p;
            if (p == e)
                break;
            /* A tab after the sixth field starts a seventh: refused before
             * it is stored. */
            if (nf >= 6)
                return tf_status_set(err, TF_EPARSE, "%s:%u: more than 6 fields", source, ln);
            f[nf] = p + 1;
        }
    }
    if (nf < 5)
        return tf_status_set(err, TF_EPARSE,
                             "%s:%u: expected figure, output, part, power, printed [, note]",
                             source, ln);
    if (field(buf, sizeof buf, f[0], fe[0]) || (v = strtol(buf, &end, 10), *end != '\0') ||
        end == buf || v < 1 || v > 1000)
        return tf_status_set(err, TF_EPARSE, "%s:%u: bad figure number", source, ln);
    c->figure = (int)v;
    if (field(c->output, sizeof c->output, f[1], fe[1]) || c->output[0] == '\0')
        return tf_status_set(err, TF_EPARSE, "%s:%u: bad output name", source, ln);
    if (field(buf, sizeof buf, f[2], fe[2]) || (strcmp(buf, "num") && strcmp(buf, "den")))
        return tf_status_set(err, TF_EPARSE, "%s:%u: part must be num or den", source, ln);
    c->den = strcmp(buf, "den") == 0;
    if (field(buf, sizeof buf, f[3], fe[3]) || (v = strtol(buf, &end, 10), *end != '\0') ||
        end == buf || v < 0 || v > 100000)
        return tf_status_set(err, TF_EPARSE, "%s:%u: bad power", source, ln);
    c->power = (unsigned)v;
    if (field(c->text, sizeof c->text, f[4], fe[4]) ||
        tf_paper_unit(c->text, &c->printed, &c->unit) != TF_OK)
        return tf_status_set(err, TF_EPARSE, "%s:%u: bad printed value", source, ln);
    if (nf == 6 && field(c->note, sizeof c->note, f[5], fe[5]))
        return tf_status_set(err, TF_EPARSE, "%s:%u: note too long", source, ln);
    return TF_OK;
}

int tf_paper_parse(const char *text, size_t len, const char *source, tf_paper **out, char *err)
{
    tf_paper *p = calloc(1, sizeof *p);
    const char *s = text, *end = text + len;
    size_t cap = 0;
    unsigned ln = 0;
    int rc = TF_OK;

    *out = NULL;
    if (p == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    while (s < end) {
        const char *e = memchr(s, '\n', (size_t)(end - s));

        if (e == NULL)
            e = end;
        ln++;
        if (ln == 1) {
            if ((size_t)(e - s) < 6 || strncmp(s, "figure", 6) != 0) {
                rc = tf_status_set(err, TF_EPARSE, "%s:1: expected the header line", source);
                goto fail;
            }
        } else if (e > s) {
            if (p->n == cap) {
                size_t ncap = cap ? 2 * cap : 160;
                tf_paper_coef *r = realloc(p->row, ncap * sizeof *r);

                if (r == NULL) {
                    rc = tf_status_set(err, TF_ENOMEM, "out of memory");
                    goto fail;
                }
                p->row = r;
                cap = ncap;
            }
            if ((rc = parse_row(s, e > s && e[-1] == '\r' ? e - 1 : e, ln, source, &p->row[p->n],
                                err)) != TF_OK)
                goto fail;
            p->n++;
        }
        s = e + 1;
    }
    if (p->n == 0) {
        rc = tf_status_set(err, TF_EPARSE, "%s: no coefficients", source);
        goto fail;
    }
    *out = p;
    return TF_OK;
fail:
    tf_paper_free(p);
    return rc;
}

int tf_paper_builtin(tf_paper **out, char *err)
{
    return tf_paper_parse(tf_embedded_paper_coefficients, tf_embedded_paper_coefficients_len,
                          "paper-coefficients.tsv", out, err);
}

void tf_paper_free(tf_paper *p)
{
    if (p == NULL)
        return;
    free(p->row);
    free(p);
}

void tf_paper_check_free(tf_paper_check *c)
{
    if (c == NULL)
        return;
    tf_paper_free(c->paper);
    free(c->computed);
    free(c->status);
    free(c);
}

/* The figures' outputs matched to m's masses by name: outs[0..*p) the
 * distinct masses, which[i] the index into outs of row i. */
static int match_outputs(const tf_model *m, const tf_paper *pc, size_t *outs, size_t *which,
                         size_t *p, char *err)
{
    size_t i, k;

    *p = 0;
    for (i = 0; i < pc->n; i++) {
        size_t idx;

        if (tf_model_find_mass(m, pc->row[i].output, &idx) != TF_OK) {
            char names[300];

            tf_model_mass_list(m, names, sizeof names);
            return tf_status_set(err, TF_EINPUT,
                                 "Figure %d shows mass '%s', which model %s does not have "
                                 "(masses: %s)",
                                 pc->row[i].figure, pc->row[i].output, m->source, names);
        }
        for (k = 0; k < *p && outs[k] != idx; k++)
            ;
        if (k == *p)
            outs[(*p)++] = idx;
        which[i] = k;
    }
    return TF_OK;
}

/* Every printed coefficient against the model's, from the zpk z of the
 * figures' outputs (which[i]: row i's output). */
static int classify_rows(tf_paper_check *c, const tf_zpk *z, const size_t *which, char *err)
{
    const tf_paper *pc = c->paper;
    double **num = calloc(z->p, sizeof *num), *den = malloc((z->n + 1) * sizeof *den);
    size_t i, k;
    int rc = TF_OK;

    if (!num || !den) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    for (k = 0; k < z->p && rc == TF_OK; k++) {
        if ((num[k] = malloc((z->n_zero[k] + 1) * sizeof **num)) == NULL)
            rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        else
            rc = tf_zpk_coeffs(z, k, num[k], den, err);
    }
    for (i = 0; i < pc->n && rc == TF_OK; i++) {
        const tf_paper_coef *r = &pc->row[i];
        size_t deg = r->den ? z->n : z->n_zero[which[i]];
        const double *coef = r->den ? den : num[which[i]];
        /* The coefficient is exactly 0 because of the exact poles at s = 0. */
        int rigid = r->den && r->power < z->n_zero_poles;

        c->computed[i] = r->power <= deg ? coef[deg - r->power] : 0.0;
        c->status[i] = tf_paper_classify(r, c->computed[i], rigid);
        c->counts[c->status[i]]++;
    }
done:
    for (k = 0; num != NULL && k < z->p; k++)
        free(num[k]);
    free(num);
    free(den);
    return rc;
}

int tf_paper_check_model(const tf_model *m, tf_paper_check **out, char *err)
{
    tf_paper_check *c = calloc(1, sizeof *c);
    size_t *outs = NULL, *which = NULL, p = 0;
    tf_ss *ss = NULL;
    tf_zpk *z = NULL;
    int rc;

    *out = NULL;
    if (c == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    if ((rc = tf_paper_builtin(&c->paper, err)) != TF_OK)
        goto done;
    outs = malloc(c->paper->n * sizeof *outs);
    which = malloc(c->paper->n * sizeof *which);
    c->computed = malloc(c->paper->n * sizeof *c->computed);
    c->status = malloc(c->paper->n * sizeof *c->status);
    if (!outs || !which || !c->computed || !c->status) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if ((rc = match_outputs(m, c->paper, outs, which, &p, err)) != TF_OK ||
        (rc = tf_ss_build(m, outs, p, &ss, err)) != TF_OK ||
        (rc = tf_zpk_build(ss, TF_DISP, &z, err)) != TF_OK ||
        (rc = classify_rows(c, z, which, err)) != TF_OK)
        goto done;
    c->n_zero_poles = z->n_zero_poles;
done:
    free(outs);
    free(which);
    tf_zpk_free(z);
    tf_ss_free(ss);
    if (rc != TF_OK)
        tf_paper_check_free(c);
    else
        *out = c;
    return rc;
}
