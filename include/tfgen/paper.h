/* paper.h: the coefficients printed in the paper's Figures 21-23, and the check against them. */
#ifndef TFGEN_PAPER_H
#define TFGEN_PAPER_H

#include <stddef.h>

#include "tfgen/model.h"

/*
 * The printed coefficients come from data/paper-coefficients.tsv (compiled
 * into the binary): a header line "figure output part power printed note",
 * then one tab-separated row per printed coefficient, exactly as printed.
 */
typedef struct {
    int figure;              /* 21, 22 or 23 */
    char output[TF_NAMELEN]; /* the mass the figure shows: seat, head, lumbar */
    int den;                 /* 0 numerator, 1 denominator */
    unsigned power;          /* of s */
    char text[32];           /* the printed value as written ("7.3e6", "17250") */
    double printed;          /* its value */
    double unit;             /* one unit of its last significant digit */
    char note[256];          /* the transcription note, or "" */
    unsigned line;           /* in the TSV */
} tf_paper_coef;

typedef struct {
    tf_paper_coef *row;
    size_t n;
} tf_paper;

/* Parses the TSV held in text[0..len); source names it in messages
 * ("paper-coefficients.tsv:12: ...", TF_EPARSE).  *out is new; free it with
 * tf_paper_free. */
int tf_paper_parse(const char *text, size_t len, const char *source, tf_paper **out, char *err);

/* Parses the copy compiled into the binary (data/paper-coefficients.tsv). */
int tf_paper_builtin(tf_paper **out, char *err);

/* Frees a table; NULL is a no-op. */
void tf_paper_free(tf_paper *p);

/*
 * One unit of the last significant digit of a printed number: 0.067 -> 0.001,
 * 1148 -> 1, 17250 -> 10 (trailing zeros of a whole number are not
 * significant), 7.3e6 -> 1e5, 1e8 -> 1e8, 1.411e43 -> 1e40.  Returns TF_OK,
 * or TF_EPARSE when text is not a plain decimal number with an optional
 * exponent.
 */
int tf_paper_unit(const char *text, double *value, double *unit);

/* The result of comparing one printed coefficient. */
typedef enum {
    TF_PAPER_MATCH,    /* |computed - printed| <= unit */
    TF_PAPER_ROUNDOFF, /* computed exactly 0 by the rigid-body poles, printed nonzero */
    TF_PAPER_DIFFER
} tf_paper_status;

/* The status name printed in the check's table: "match", "round-off", "differ". */
const char *tf_paper_status_name(tf_paper_status s);

/*
 * Classifies one printed coefficient against the computed one.  rigid_zero
 * says that the computed coefficient is exactly 0 because the denominator
 * has an exact multiple pole at s = 0 (the caller knows: it is a
 * denominator coefficient of a power below the count of exact zero poles);
 * only then is a nonzero printed value round-off, otherwise it differs.
 */
tf_paper_status tf_paper_classify(const tf_paper_coef *c, double computed, int rigid_zero);

/*
 * Every coefficient printed in Figures 21-23 (tf_paper_builtin) against
 * the displacement transfer functions of model m, the figures' outputs
 * matched to m's masses by name: computed[i] and status[i] for row i of
 * paper, counts[] of each status, and n_zero_poles (the exact poles at
 * s = 0 that make the lowest denominator coefficients 0).  TF_EINPUT when
 * m has no mass of a figure's output name.  *out is new; free it with
 * tf_paper_check_free.
 */
typedef struct {
    tf_paper *paper;
    double *computed;
    tf_paper_status *status;
    size_t counts[3];
    size_t n_zero_poles;
} tf_paper_check;

int tf_paper_check_model(const tf_model *m, tf_paper_check **out, char *err);

/* Frees a check; NULL is a no-op. */
void tf_paper_check_free(tf_paper_check *c);

#endif
