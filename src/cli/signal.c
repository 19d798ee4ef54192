/* signal.c: the signal reports (--step, --signal, --psd, --weighting-curve, --evaluate). */
#define _POSIX_C_SOURCE 200809L
#include "signal.h"
#include "tfgen/channels.h"
#include "tfgen/evalreport.h"
#include "tfgen/fastresp.h"
#include "tfgen/foh.h"
#include "tfgen/freqresp.h"
#include "tfgen/iso2631.h"
#include "tfgen/quantity.h"
#include "tfgen/series.h"
#include "tfgen/sigfig.h"
#include "tfgen/sparse.h"
#include "tfgen/spectrum.h"
#include "tfgen/status.h"

#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Samples simulated at a time: the metrics-only path keeps this many rows
 * of every channel, whatever the signal's length. */
#define BLOCK 4096

/* Steps this close (relative) are called uniform in the notes: 0.002 s
 * time stamps read from a file differ by some 1e-13 s. */
#define UNIFORM_TOL 1e-9

/* The drive's system (any input and outputs, drive.h): a motion's input is
 * an acceleration, channel 0 of the evaluation; a force output is no
 * acceleration, so it is not weighted. */
static int drive_system(const struct job *j, tf_weighting w, struct sigsys *s, tf_lti **base,
                        char *err)
{
    char input[TF_NAMELEN + 32];
    int rc;

    if ((rc = cli_weighted_outputs(j, w, "", err)) != TF_OK)
        return rc;
    tf_model_input_name(j->model, input, sizeof input);
    s->input_acc = j->drive->motion;
    s->input_unit = s->input_acc ? "m/s^2" : "N";
    snprintf(s->input_desc, sizeof s->input_desc, "the %s (%s): %s",
             s->input_acc ? "acceleration" : "force", s->input_unit, input);
    snprintf(s->input_what, sizeof s->input_what, "%s", input);
    return tf_drive_lti(j->drive, s->q, base, err);
}

int cli_signal_system(const struct opts *o, const struct job *j, tf_weighting w, struct sigsys *s,
                      char *err)
{
    tf_lti *base = NULL;
    size_t k, c = 0;
    int rc;

    memset(s, 0, sizeof *s);
    s->q = o->quantity;
    s->w = w;
    s->weighted = w != TF_WEIGHT_NONE;
    if (j->drive != NULL) {
        rc = drive_system(j, w, s, &base, err);
    } else {
        /* A force (N) is not an acceleration: neither weighted nor evaluated. */
        s->input_acc = 0;
        s->input_unit = "N";
        snprintf(s->input_desc, sizeof s->input_desc, "the force (N) at '%s'",
                 j->model->mass[j->ss->force].name);
        snprintf(s->input_what, sizeof s->input_what, "force at mass %s",
                 j->model->mass[j->ss->force].name);
        rc = tf_lti_from_ss(j->ss, s->q, &base, err);
    }
    if (rc != TF_OK)
        return rc;
    rc = tf_channels_build(base, s->input_acc, w, &s->sys, &s->nch, err);
    tf_lti_free(base);
    if (rc != TF_OK)
        return rc;
    s->stem = malloc(s->nch * sizeof *s->stem);
    s->force = calloc(s->nch, 1);
    if (s->stem == NULL || s->force == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    if (s->input_acc)
        snprintf(s->stem[c++], sizeof s->stem[0], "input");
    for (k = 0; k < j->p; k++) {
        s->force[c] = j->drive != NULL && (unsigned char)j->drive->is_force[k];
        snprintf(s->stem[c++], sizeof s->stem[0], "%s", cli_out_name(j, k));
    }
    return TF_OK;
}

/* Puts the single-output generator gen before every channel of s: its
 * output becomes the system's input, its input the new one.  States: the
 * generator's, then the system's. */
static int prepend(const tf_lti *gen, struct sigsys *s, char *err)
{
    const tf_lti *g = s->sys;
    size_t ng = gen->n, n = ng + g->n, p = g->p, i, j, k;
    tf_lti *r = NULL;
    int rc = tf_lti_alloc(n, p, &r, err);

    if (rc != TF_OK)
        return rc;
    for (j = 0; j < ng; j++) {
        for (i = 0; i < ng; i++)
            r->a[i + j * n] = gen->a[i + j * ng];
        for (i = 0; i < g->n; i++)
            r->a[(ng + i) + j * n] = g->b[i] * gen->c[j];
        r->b[j] = gen->b[j];
    }
    for (j = 0; j < g->n; j++) {
        for (i = 0; i < g->n; i++)
            r->a[(ng + i) + (ng + j) * n] = g->a[i + j * g->n];
        r->b[ng + j] = g->b[j] * gen->d[0];
    }
    for (k = 0; k < p; k++) {
        for (j = 0; j < ng; j++)
            r->c[k + j * p] = g->d[k] * gen->c[j];
        for (j = 0; j < g->n; j++)
            r->c[k + (ng + j) * p] = g->c[k + j * p];
        r->d[k] = g->d[k] * gen->d[0];
    }
    tf_lti_free(s->sys);
    s->sys = r;
    return TF_OK;
}

/*
 * --sine and --impulse as the response to a unit step, so that the
 * first-order hold is exact for them (a constant input is linear):
 *
 *   sine: the generator x1' = w x2, x2' = -w x1 + w u, y = AMP x2 has the
 *         transfer function AMP w s / (s^2 + w^2), whose step response is
 *         AMP sin(w t), in series before the system;
 *   impulse: for t > 0 the response of x' = A x + b delta is x = e^(At) b,
 *         which is z + b with z' = A z + A b from rest: the system with
 *         b replaced by A b and d by C b, driven by the step.  The
 *         impulse's own term d delta(t) is not sampled (t = 0 holds the
 *         limits t -> 0+), as in the unweighted report.
 */
static int drive_by_step(const struct opts *o, struct sigsys *s, char *err)
{
    tf_lti *g = s->sys, *gen = NULL;
    double w = 2.0 * M_PI * o->sine.freq_hz, *ab = NULL;
    size_t i, j, k;
    int rc;

    if (o->report == R_SINE) {
        if ((rc = tf_lti_alloc(2, 1, &gen, err)) != TF_OK)
            return rc;
        gen->a[0 + 1 * 2] = w;
        gen->a[1 + 0 * 2] = -w;
        gen->b[1] = w;
        gen->c[1] = o->sine.amp;
        rc = prepend(gen, s, err);
        tf_lti_free(gen);
        return rc;
    }
    if (o->report != R_IMPULSE)
        return TF_OK;
    if ((ab = calloc(g->n ? g->n : 1, sizeof *ab)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (j = 0; j < g->n; j++)
        for (i = 0; i < g->n; i++)
            ab[i] += g->a[i + j * g->n] * g->b[j];
    for (k = 0; k < g->p; k++) {
        g->d[k] = 0.0;
        for (j = 0; j < g->n; j++)
            g->d[k] += g->c[k + j * g->p] * g->b[j];
    }
    memcpy(g->b, ab, g->n * sizeof *ab);
    free(ab);
    return TF_OK;
}

void cli_signal_system_free(struct sigsys *s)
{
    tf_lti_free(s->sys);
    free(s->stem);
    free(s->force);
    memset(s, 0, sizeof *s);
}

/* The input: a signal file read whole (t, u, n), the samples of --step, or
 * a file streamed block by block (r: the metrics-only path). */
struct feed {
    tf_series_reader *r;
    double *t, *u;
    size_t n, pos;
    double t0, t1, hmin, hmax; /* what was fed: the first and last time, the steps */
    size_t fed;
};

/* The samples t = 0, dt, ..., tmax of a unit step (1 from t = 0). */
static int step_feed(const struct opts *o, struct feed *f, char *err)
{
    size_t ns, i;
    int rc;

    if ((rc = tf_timeresp_samples(o->tmax, o->dt, &ns, err)) != TF_OK)
        return rc;
    f->t = malloc(ns * sizeof *f->t);
    f->u = malloc(ns * sizeof *f->u);
    if (f->t == NULL || f->u == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu samples", ns);
    for (i = 0; i < ns; i++) {
        f->t[i] = o->tmax * (double)i / (double)(ns - 1);
        f->u[i] = 1.0;
    }
    f->n = ns;
    return TF_OK;
}

/* The next block of at most cap samples into t and u; *got 0 at the end. */
static int feed_next(struct feed *f, double *t, double *u, size_t cap, size_t *got, char *err)
{
    size_t k;
    int rc = TF_OK;

    if (f->r != NULL) {
        rc = tf_series_next(f->r, t, u, cap, got, err);
    } else {
        *got = f->n - f->pos < cap ? f->n - f->pos : cap;
        memcpy(t, f->t + f->pos, *got * sizeof *t);
        memcpy(u, f->u + f->pos, *got * sizeof *u);
        f->pos += *got;
    }
    for (k = 0; rc == TF_OK && k < *got; k++) {
        if (f->fed > 0) {
            double h = t[k] - f->t1;

            f->hmin = f->fed == 1 ? h : fmin(f->hmin, h);
            f->hmax = f->fed == 1 ? h : fmax(f->hmax, h);
        } else {
            f->t0 = t[k];
        }
        f->t1 = t[k];
        f->fed++;
    }
    return rc;
}

static void feed_free(struct feed *f)
{
    tf_series_close(f->r);
    free(f->t);
    free(f->u);
}

/* Opens the run's input: the step's samples, the whole signal file, or
 * (stream) a reader over it. */
static int feed_open(const struct opts *o, int stream, struct feed *f, char *err)
{
    tf_series *s = NULL;
    int rc;

    memset(f, 0, sizeof *f);
    if (o->report != R_SIGNAL) /* --step, and --sine, --impulse driven by a step */
        return step_feed(o, f, err);
    if (stream)
        return tf_series_open(o->signal_path, NULL, TF_SERIES_SIGNAL, &f->r, err);
    if ((rc = tf_series_read(o->signal_path, NULL, TF_SERIES_SIGNAL, &s, err)) != TF_OK)
        return rc;
    f->t = s->x;
    f->u = s->y;
    f->n = s->n;
    free(s); /* the arrays are the feed's now */
    return TF_OK;
}

/* The history of a whole run, for the time table and the figures. */
struct history {
    double *t, *u, *y; /* n samples, y n x p */
    size_t n, cap, p;
};

static int history_add(struct history *h, const double *t, const double *u, const double *y,
                       size_t k, char *err)
{
    if (h->n + k > h->cap) {
        size_t cap = h->cap ? 2 * h->cap : BLOCK;
        double *nt, *nu, *ny;

        while (cap < h->n + k)
            cap *= 2;
        nt = realloc(h->t, cap * sizeof *nt);
        if (nt != NULL)
            h->t = nt;
        nu = realloc(h->u, cap * sizeof *nu);
        if (nu != NULL)
            h->u = nu;
        ny = realloc(h->y, cap * h->p * sizeof *ny);
        if (ny != NULL)
            h->y = ny;
        if (nt == NULL || nu == NULL || ny == NULL)
            return tf_status_set(err, TF_ENOMEM, "out of memory for %zu samples", cap);
        h->cap = cap;
    }
    memcpy(h->t + h->n, t, k * sizeof *t);
    memcpy(h->u + h->n, u, k * sizeof *u);
    memcpy(h->y + h->n * h->p, y, k * h->p * sizeof *y);
    h->n += k;
    return TF_OK;
}

static void history_free(struct history *h)
{
    free(h->t);
    free(h->u);
    free(h->y);
}

/* Simulates the whole feed through s block by block: each block's outputs
 * go to the evaluation ev (when not NULL) and to the history h (when not
 * NULL). */
static int simulate(const struct sigsys *s, struct feed *f, tf_iso2631 *ev, struct history *h,
                    size_t *nexp, const char **method, char *err)
{
    size_t p = s->sys->p, got = 0;
    double *t = malloc(BLOCK * sizeof *t), *u = malloc(BLOCK * sizeof *u);
    double *y = malloc(BLOCK * p * sizeof *y);
    tf_foh *w = NULL;
    int rc;

    if (t == NULL || u == NULL || y == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if ((rc = tf_foh_alloc(s->sys, &w, err)) != TF_OK)
        goto done;
    while ((rc = feed_next(f, t, u, BLOCK, &got, err)) == TF_OK && got > 0) {
        if ((rc = tf_foh_run(w, t, u, got, y, err)) != TF_OK)
            break;
        if (ev != NULL && (rc = tf_iso2631_add(ev, t, y, got, err)) != TF_OK)
            break;
        if (h != NULL && (rc = history_add(h, t, u, y, got, err)) != TF_OK)
            break;
    }
    *nexp = tf_foh_exponentials(w);
    *method = tf_foh_method_name(w);
done:
    tf_foh_free(w);
    free(t);
    free(u);
    free(y);
    return rc;
}

/* The notes that say what was simulated: the model, the input, the samples. */
static void input_notes(const struct opts *o, const struct job *j, const struct sigsys *s,
                        const struct feed *f, size_t nexp, const char *method, char *lines[3],
                        size_t len)
{
    char a[32], b[32], h0[32], h1[32], amp[32], hz[32];

    tf_report_shortest(a, sizeof a, f->t0);
    tf_report_shortest(b, sizeof b, f->t1);
    tf_report_shortest(h0, sizeof h0, f->hmin);
    tf_report_shortest(h1, sizeof h1, f->hmax);
    tf_report_shortest(amp, sizeof amp, o->sine.amp);
    tf_report_shortest(hz, sizeof hz, o->sine.freq_hz);
    if (o->report == R_SINE)
        snprintf(lines[0], len, "model %s: response from rest to %s sin(2 pi %s t) as %s",
                 j->model->source, amp, hz, s->input_desc);
    else if (o->report == R_IMPULSE)
        snprintf(lines[0], len,
                 "model %s: response to a unit impulse (1 %s s) of %s at t = 0; t = 0 holds the "
                 "limits t -> 0+ (the impulse itself is not sampled)",
                 j->model->source, s->input_unit, s->input_desc);
    else if (o->report == R_STEP)
        snprintf(lines[0], len,
                 "model %s: response from rest to a unit step of %s at t = 0 (1 %s); t = 0 "
                 "holds the limits t -> 0+",
                 j->model->source, s->input_desc, s->input_unit);
    else
        snprintf(lines[0], len, "model %s: response from rest to the signal %s as %s",
                 j->model->source, o->signal_path, s->input_desc);
    /* Steps that differ only in the rounding of decimal time stamps are one
     * step: the mean, to 12 digits. */
    if (f->hmax - f->hmin <= UNIFORM_TOL * f->hmax) {
        snprintf(h0, sizeof h0, "%.12g", (f->t1 - f->t0) / (double)(f->fed - 1));
        snprintf(lines[1], len, "%zu samples t = %s to %s s in steps of %s s", f->fed, a, b, h0);
    } else
        snprintf(lines[1], len, "%zu samples t = %s to %s s, steps from %s to %s s", f->fed, a, b,
                 h0, h1);
    if (o->report == R_SINE || o->report == R_IMPULSE)
        snprintf(lines[2], len,
                 "exact at the samples: the %s as the unit step response of its generator "
                 "system, through the matrix exponential (%zu, %s path)",
                 o->report == R_SINE ? "sine" : "impulse response", nexp, method);
    else
        snprintf(lines[2], len,
                 "the input linear between samples (first-order hold), the response exact at the "
                 "samples: %zu matrix exponential%s, %s path",
                 nexp, nexp == 1 ? "" : "s", method);
}

/* The table's title: the option's name without its dashes. */
static const char *report_title(enum report r)
{
    return r == R_STEP ? "step" : r == R_SINE ? "sine" : r == R_IMPULSE ? "impulse" : "signal";
}

/*
 * The columns and rows of a channel table (the time and PSD tables): the
 * abscissa, then per channel its value and, when weighted, its weighted
 * value.  An output row y holds the channels' values, then (weighted) their
 * weighted values, as the series system's outputs come.
 */
struct chantable {
    size_t per, ncol; /* columns per channel; in all */
    tf_column *cols;
    char (*names)[TF_OUTLEN + 16];
    double *rows; /* nrows rows of ncol */
};

/* Allocates t for s's channels and nrows rows and names its columns:
 * first, then per channel <stem>_<suffix> (suffix NULL: "force" for a
 * force, "acc" for a motion input, else the quantity) and, weighted,
 * <stem>_<wsuffix>.  chantable_free frees it, also after a failure. */
static int chantable_alloc(struct chantable *t, const struct sigsys *s, size_t nrows,
                           const char *first, const char *suffix, const char *wsuffix, char *err)
{
    size_t c;

    t->per = s->weighted ? 2 : 1;
    t->ncol = 1 + t->per * s->nch;
    t->cols = malloc(t->ncol * sizeof *t->cols);
    t->names = malloc(t->ncol * sizeof *t->names);
    t->rows = malloc(nrows * t->ncol * sizeof *t->rows);
    if (t->cols == NULL || t->names == NULL || t->rows == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    t->cols[0].name = first;
    t->cols[0].type = TF_COL_NUM;
    for (c = 0; c < s->nch; c++) {
        snprintf(t->names[1 + t->per * c], sizeof t->names[0], "%s_%s", s->stem[c],
                 suffix != NULL           ? suffix
                 : s->force[c]            ? "force"
                 : c == 0 && s->input_acc ? "acc"
                                          : tf_quantity_name(s->q));
        if (s->weighted)
            snprintf(t->names[2 + t->per * c], sizeof t->names[0], "%s_%s", s->stem[c], wsuffix);
    }
    for (c = 1; c < t->ncol; c++) {
        t->cols[c].name = t->names[c];
        t->cols[c].type = TF_COL_NUM;
    }
    return TF_OK;
}

/* Row r of t: the abscissa x, then the channels' values from y. */
static void chantable_row(struct chantable *t, const struct sigsys *s, size_t r, double x,
                          const double *y)
{
    double *row = t->rows + r * t->ncol;
    size_t c;

    row[0] = x;
    for (c = 0; c < s->nch; c++) {
        row[1 + t->per * c] = y[c];
        if (s->weighted)
            row[2 + t->per * c] = y[s->nch + c];
    }
}

static void chantable_free(struct chantable *t)
{
    free(t->cols);
    free(t->names);
    free(t->rows);
}

/* The time table: t_s, then per channel <stem>_<q> and <stem>_acc_w. */
static int write_time(const struct opts *o, const struct sigsys *s, const struct history *h,
                      char **lines, FILE *fp, char *err)
{
    struct chantable ct = {0};
    tf_table *t = NULL;
    size_t i, r;
    int rc;

    if ((rc = chantable_alloc(&ct, s, BLOCK, "t_s", NULL, "acc_w", err)) != TF_OK)
        goto done;
    if ((rc = tf_table_begin(fp, o->format, report_title(o->report), ct.cols, ct.ncol, &t, err)) !=
        TF_OK)
        goto done;
    for (i = 0; i < 3; i++)
        tf_table_note(t, "%s", lines[i]);
    tf_table_note(t, "outputs: %s in %s per %s", tf_quantity_word(s->q), tf_quantity_unit(s->q),
                  s->input_unit);
    if (s->weighted)
        tf_table_note(t,
                      "_acc_w: the acceleration through the ISO 2631-1 weighting %s (the exact "
                      "ISO 8041-1 filter in series)",
                      tf_weighting_name(s->w));
    for (i = 0; i < h->n && rc == TF_OK; i += BLOCK) {
        size_t k = h->n - i < BLOCK ? h->n - i : BLOCK;

        for (r = 0; r < k; r++)
            chantable_row(&ct, s, r, h->t[i + r], h->y + (i + r) * h->p);
        rc = tf_table_numeric_rows(t, ct.rows, k, err);
    }
    rc = tf_table_close(t, rc, err);
done:
    chantable_free(&ct);
    return rc;
}

/* The weighting an evaluation uses: --weighting, else Wk (ISO 2631-1's
 * vertical weighting for a seated person's health and comfort). */
static tf_weighting eval_weighting(const struct opts *o)
{
    return o->weighting_set ? o->weighting : TF_WEIGHT_K;
}

/* The figures of a run, when --plot asks; a note on stderr says where. */
static int plot(const struct opts *o, const struct sigsys *s, tf_sigfig *fig, char *err)
{
    const char **stems;
    size_t nfiles = 0, c;
    int rc;

    if (o->plot_dir == NULL)
        return TF_OK;
    if ((stems = malloc(s->nch * sizeof *stems)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (c = 0; c < s->nch; c++)
        stems[c] = s->stem[c];
    fig->input_what = s->input_what;
    fig->input_unit = s->input_unit;
    fig->out_unit = s->q == TF_ACC ? "m s^{-2}" : s->q == TF_VEL ? "m s^{-1}" : "m";
    fig->out_word = tf_quantity_word(s->q);
    fig->weighting = s->weighted ? tf_weighting_name(s->w) : NULL;
    fig->nch = s->nch;
    fig->stem = stems;
    rc = tf_sigfig_write(o->plot_dir, fig, &nfiles, err);
    free(stems);
    if (rc == TF_OK)
        fprintf(stderr, "tfgen: %zu files written to %s/; render with: cd %s && gnuplot *.gp\n",
                nfiles, o->plot_dir, o->plot_dir);
    return rc;
}

/* The evaluation rows of every channel from the accumulated metrics. */
static int eval_rows(const struct opts *o, const struct sigsys *s, const tf_iso2631 *ev,
                     tf_iso2631_row *rows, char *err)
{
    size_t c;
    int rc = TF_OK;

    for (c = 0; c < s->nch && rc == TF_OK; c++)
        rc = tf_iso2631_eval(ev, c, s->weighted ? s->nch + c : c, o->exposure_h, o->axis_k,
                             &rows[c], err);
    return rc;
}

/* Writes the evaluate table of rows with the run's notes. */
static int write_eval(const struct opts *o, const struct sigsys *s, const tf_iso2631_row *rows,
                      int from_psd, char **lines, size_t nlines, FILE *fp, char *err)
{
    tf_evalreport e;
    const char **stems = malloc(s->nch * sizeof *stems);
    size_t c;
    int rc;

    if (stems == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (c = 0; c < s->nch; c++)
        stems[c] = s->stem[c];
    memset(&e, 0, sizeof e);
    e.n = s->nch;
    e.channel = stems;
    e.row = rows;
    e.weighting = tf_weighting_name(s->w);
    e.exposure_h = o->exposure_h;
    e.axis_k = o->axis_k;
    e.from_psd = from_psd;
    e.notes = (const char *const *)lines;
    e.nnotes = nlines;
    rc = tf_evalreport_write(fp, o->format, &e, err);
    free(stems);
    return rc;
}

/* The a8 and vdv8 of the rows, for the figure. */
static int eval_figure(const struct opts *o, const struct sigsys *s, const tf_iso2631_row *rows,
                       tf_sigfig *fig, double **buf, char *err)
{
    size_t c;

    if ((*buf = malloc(2 * s->nch * sizeof **buf)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (c = 0; c < s->nch; c++) {
        (*buf)[c] = rows[c].a8;
        (*buf)[s->nch + c] = rows[c].vdv8;
    }
    fig->neval = s->nch;
    fig->a8 = *buf;
    fig->vdv8 = *buf + s->nch;
    fig->exposure_h = o->exposure_h;
    return TF_OK;
}

int cli_run_signal(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    struct sigsys s;
    struct feed f;
    struct history h;
    tf_iso2631 *ev = NULL;
    tf_iso2631_row *rows = NULL;
    tf_sigfig fig;
    char line[3][TF_ERRLEN + 200], *lines[3] = {line[0], line[1], line[2]};
    double *evbuf = NULL;
    size_t nexp = 0;
    const char *method = "";
    /* Metrics alone need no history: the file is streamed, memory flat. */
    int keep = !o->evaluate || o->plot_dir != NULL, rc;

    memset(&h, 0, sizeof h);
    memset(&f, 0, sizeof f);
    memset(&fig, 0, sizeof fig);
    rc = cli_signal_system(o, j, o->evaluate ? eval_weighting(o) : o->weighting, &s, err);
    if (rc == TF_OK)
        rc = drive_by_step(o, &s, err);
    if (rc == TF_OK)
        rc = feed_open(o, !keep, &f, err);
    h.p = s.sys != NULL ? s.sys->p : 0;
    if (rc == TF_OK && o->evaluate) {
        rows = calloc(s.nch, sizeof *rows);
        rc = rows == NULL ? tf_status_set(err, TF_ENOMEM, "out of memory")
                          : tf_iso2631_alloc(s.sys->p, &ev, err);
    }
    if (rc == TF_OK)
        rc = simulate(&s, &f, ev, keep ? &h : NULL, &nexp, &method, err);
    if (rc != TF_OK)
        goto done;
    input_notes(o, j, &s, &f, nexp, method, lines, sizeof line[0]);
    if (o->evaluate && (rc = eval_rows(o, &s, ev, rows, err)) != TF_OK)
        goto done;
    fig.source = j->model->source;
    fig.option = o->report == R_STEP ? "--step" : "--signal";
    fig.n = h.n;
    fig.ystride = h.p;
    fig.t = h.t;
    fig.u = h.u;
    fig.y = h.y;
    if (o->evaluate && o->plot_dir != NULL &&
        (rc = eval_figure(o, &s, rows, &fig, &evbuf, err)) != TF_OK)
        goto done;
    if ((rc = plot(o, &s, &fig, err)) != TF_OK)
        goto done;
    rc = o->evaluate ? write_eval(o, &s, rows, 0, lines, 3, fp, err)
                     : write_time(o, &s, &h, lines, fp, err);
done:
    free(evbuf);
    free(rows);
    tf_iso2631_free(ev);
    history_free(&h);
    feed_free(&f);
    cli_signal_system_free(&s);
    return rc;
}

/* The input PSD of --psd, checked as the library's spectra need it. */
static int read_psd(const char *path, tf_psd **psd, char *err)
{
    tf_series *s = NULL;
    int rc = tf_series_read(path, NULL, TF_SERIES_PSD, &s, err);

    if (rc == TF_OK) {
        char inner[TF_ERRLEN];

        if ((rc = tf_psd_alloc(s->x, s->y, s->n, psd, inner)) != TF_OK)
            tf_status_set(err, rc, "%s: %s", path, inner);
    }
    tf_series_free(s);
    return rc;
}

/* The PSD table: freq_hz, then per channel <stem>_psd and <stem>_psd_w. */
static int write_psd(const struct opts *o, const struct sigsys *s, const double *f,
                     const double *out, size_t nf, char **lines, size_t nlines, FILE *fp, char *err)
{
    struct chantable ct = {0};
    size_t P = s->sys->p, i;
    tf_table *t = NULL;
    int rc;

    if ((rc = chantable_alloc(&ct, s, nf, "freq_hz", "psd", "psd_w", err)) != TF_OK)
        goto done;
    for (i = 0; i < nf; i++)
        chantable_row(&ct, s, i, f[i], out + i * P);
    if ((rc = tf_table_begin(fp, o->format, "psd", ct.cols, ct.ncol, &t, err)) != TF_OK)
        goto done;
    for (i = 0; i < nlines; i++)
        tf_table_note(t, "%s", lines[i]);
    rc = tf_table_numeric_rows(t, ct.rows, nf, err);
    rc = tf_table_close(t, rc, err);
done:
    chantable_free(&ct);
    return rc;
}

/* The notes of a spectrum run: the model and input, then each channel's
 * r.m.s. values (into lines[0..), *nlines of them). */
static void psd_notes(const struct opts *o, const struct job *j, const struct sigsys *s,
                      const tf_psd *psd, const double *ms, const tf_spectrum_sparse *ws,
                      char **lines, size_t len, size_t *nlines)
{
    char a[32], b[32];
    size_t c, k = 0;

    tf_report_shortest(a, sizeof a, psd->f[0]);
    tf_report_shortest(b, sizeof b, psd->f[psd->n - 1]);
    snprintf(lines[k++], len,
             "model %s: response to the stationary random input %s (%zu points, %s to %s Hz, "
             "log-log lines, zero outside) as %s; r.m.s. %.10g %s",
             j->model->source, o->psd_path, psd->n, a, b, s->input_desc,
             sqrt(tf_psd_mean_square(psd)), s->input_unit);
    snprintf(lines[k++], len,
             "response PSD |H(j 2 pi f)|^2 S(f) of the %s, (%s)^2/Hz; r.m.s. values integrated "
             "over the whole spectrum to %g relative (adaptive Gauss-Kronrod, detail at every "
             "resonance)",
             tf_quantity_word(s->q), tf_quantity_unit(s->q), TF_SPECTRUM_RTOL);
    if (ws != NULL)
        snprintf(lines[k++], len,
                 "responses from the sparse second-order solve (a model above %d states), each "
                 "certified to %g relative; the integration's first nodes at the poles of the "
                 "dense eig",
                 TF_FAST_MAX_STATES, TF_SPARSE_ACCEPT);
    for (c = 0; c < s->nch && ws != NULL; c++) {
        double f0 = 0.0;

        if (tf_spectrum_sparse_tiny(ws, c, &f0) > 0)
            snprintf(lines[k++], len,
                     "%s: response below 1e-308 in the solve (beyond a double's digits) from %.6g "
                     "Hz, taken as 0 there: its square, the PSD's factor, is below a double's "
                     "range, nothing an r.m.s. could show",
                     s->stem[c], f0);
    }
    for (c = 0; c < s->nch; c++) {
        if (s->weighted)
            snprintf(lines[k++], len, "%s: r.m.s. %.10g %s, weighted (%s) %.10g %s", s->stem[c],
                     sqrt(ms[c]), tf_quantity_unit(s->q), tf_weighting_name(s->w),
                     sqrt(ms[s->nch + c]), tf_quantity_unit(s->q));
        else
            snprintf(lines[k++], len, "%s: r.m.s. %.10g %s", s->stem[c], sqrt(ms[c]),
                     tf_quantity_unit(s->q));
    }
    *nlines = k;
}

/* The spectra of a model above TF_FAST_MAX_STATES states (60 masses),
 * where the Bode goes to the sparse solve too, come from the sparse
 * solves: the dense path's complex LU of the cascaded state space at every
 * integration node costs O(n^3) (5.4 s at 100 masses, 67 s at 200, hours
 * at 500). */
static int sparse_spectra(const struct job *j)
{
    return 2 * j->model->n_mass > TF_FAST_MAX_STATES;
}

/* The response PSDs on the grid f[0..nf) into out and the mean squares into
 * ms through the sparse solves (*ws, which the caller frees), for the
 * channels of s. */
static int sparse_psd(const struct job *j, const struct sigsys *s, const tf_psd *psd,
                      const double *f, size_t nf, double *out, double *ms, tf_spectrum_sparse **ws,
                      char *err)
{
    int rc = j->drive != NULL
                 ? tf_spectrum_sparse_alloc_drive(j->drive, s->q, s->w, ws, err)
                 : tf_spectrum_sparse_alloc(j->model, j->out, j->p, j->ss, s->q, s->w, ws, err);

    if (rc != TF_OK)
        return rc;
    if (tf_spectrum_sparse_channels(*ws) != s->sys->p)
        return tf_status_set(err, TF_EINPUT, "the sparse spectra have %zu channels, not %zu",
                             tf_spectrum_sparse_channels(*ws), s->sys->p);
    if ((rc = tf_spectrum_response(psd, tf_spectrum_sparse_fn, *ws, s->sys->p, f, nf, out, err)) !=
        TF_OK)
        return rc;
    return tf_spectrum_sparse_ms(psd, *ws, ms, err);
}

int cli_run_psd(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    struct sigsys s;
    tf_psd *psd = NULL;
    tf_lti_freq *fw = NULL;
    tf_spectrum_sparse *ws = NULL;
    tf_iso2631_row *rows = NULL;
    tf_sigfig fig;
    size_t nf = o->grid.points, P = 0, c, i, nlines = 0;
    double *f = malloc(nf * sizeof *f), *out = NULL, *ms = NULL, *sin_ = NULL, *evbuf = NULL;
    char(*line)[TF_ERRLEN + 200] = NULL, **lines = NULL;
    int rc;

    memset(&fig, 0, sizeof fig);
    rc = cli_signal_system(o, j, o->evaluate ? eval_weighting(o) : o->weighting, &s, err);
    if (rc == TF_OK)
        rc = read_psd(o->psd_path, &psd, err);
    if (rc != TF_OK)
        goto done;
    P = s.sys->p;
    out = malloc(nf * P * sizeof *out);
    ms = malloc(P * sizeof *ms);
    sin_ = malloc(nf * sizeof *sin_);
    line = malloc((3 + 2 * s.nch) * sizeof *line);
    lines = malloc((3 + 2 * s.nch) * sizeof *lines);
    rows = calloc(s.nch, sizeof *rows);
    if (f == NULL || out == NULL || ms == NULL || sin_ == NULL || line == NULL || lines == NULL ||
        rows == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nf);
        goto done;
    }
    for (i = 0; i < 3 + 2 * s.nch; i++)
        lines[i] = line[i];
    if ((rc = tf_freqresp_grid(o->grid.fmin_hz, o->grid.fmax_hz, nf, f, err)) != TF_OK)
        goto done;
    if (sparse_spectra(j))
        rc = sparse_psd(j, &s, psd, f, nf, out, ms, &ws, err);
    else if ((rc = tf_lti_freq_alloc(s.sys, &fw, err)) == TF_OK &&
             (rc = tf_spectrum_response(psd, tf_lti_freq_fn, fw, P, f, nf, out, err)) == TF_OK)
        rc = tf_spectrum_lti_ms(psd, s.sys, ms, err);
    if (rc != TF_OK)
        goto done;
    /* A spectrum near a double's range integrates past it: an r.m.s. of
     * inf (nan in the responses after it) is refused, not printed. */
    if (!isfinite(tf_psd_mean_square(psd))) {
        rc = tf_status_set(err, TF_EINPUT,
                           "%s: the input's mean square (the PSD integrated over %.6g to %.6g Hz) "
                           "overflows a double; rescale the spectrum",
                           o->psd_path, psd->f[0], psd->f[psd->n - 1]);
        goto done;
    }
    for (c = 0; c < P; c++)
        if (!(ms[c] >= 0.0 && ms[c] <= DBL_MAX)) {
            rc =
                tf_status_set(err, TF_ENUMERIC,
                              "%s: the mean square of %s's %sresponse is %g, beyond a double; "
                              "rescale the spectrum",
                              o->psd_path, s.stem[c % s.nch], c >= s.nch ? "weighted " : "", ms[c]);
            goto done;
        }
    psd_notes(o, j, &s, psd, ms, ws, lines, sizeof line[0], &nlines);
    for (c = 0; c < s.nch && o->evaluate && rc == TF_OK; c++)
        rc = tf_iso2631_from_rms(sqrt(ms[c]), sqrt(ms[s.weighted ? s.nch + c : c]), o->exposure_h,
                                 o->axis_k, &rows[c], err);
    if (rc != TF_OK)
        goto done;
    for (i = 0; i < nf; i++)
        sin_[i] = tf_psd_eval(psd, f[i]);
    fig.source = j->model->source;
    fig.option = "--psd";
    fig.nf = nf;
    fig.f = f;
    fig.s_in = sin_;
    fig.psd = out;
    fig.ystride = P;
    if (o->evaluate && o->plot_dir != NULL &&
        (rc = eval_figure(o, &s, rows, &fig, &evbuf, err)) != TF_OK)
        goto done;
    if ((rc = plot(o, &s, &fig, err)) != TF_OK)
        goto done;
    rc = o->evaluate ? write_eval(o, &s, rows, 1, lines, nlines, fp, err)
                     : write_psd(o, &s, f, out, nf, lines, nlines, fp, err);
done:
    tf_lti_freq_free(fw);
    tf_spectrum_sparse_free(ws);
    tf_psd_free(psd);
    cli_signal_system_free(&s);
    free(f);
    free(out);
    free(ms);
    free(sin_);
    free(evbuf);
    free(line);
    free(lines);
    free(rows);
    return rc;
}

/* The largest relative difference between the state-space filter and the
 * factored form on the grid: the note's self-check, at the *checked
 * frequencies where |W| is a normal double (elsewhere neither form holds
 * its digits). */
static int curve_check(tf_weighting w, const double *f, size_t nf, double *worst, size_t *checked,
                       char *err)
{
    tf_lti *ss = NULL;
    tf_lti_freq *fw = NULL;
    double complex h;
    size_t i;
    int rc;

    *worst = 0.0;
    *checked = 0;
    if ((rc = tf_weighting_ss(w, &ss, err)) == TF_OK && ss->n > 0 &&
        (rc = tf_lti_freq_alloc(ss, &fw, err)) == TF_OK)
        for (i = 0; i < nf && rc == TF_OK; i++) {
            double complex want = tf_weighting_eval(w, f[i]);

            if (!isnormal(cabs(want)))
                continue;
            if ((rc = tf_lti_freq_eval(fw, CMPLX(0.0, 2.0 * M_PI * f[i]), &h, err)) == TF_OK) {
                *worst = fmax(*worst, cabs(h - want) / cabs(want));
                ++*checked;
            }
        }
    tf_lti_freq_free(fw);
    tf_lti_free(ss);
    return rc;
}

int cli_run_weighting_curve(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    static const tf_column cols[] = {{"freq_hz", TF_COL_NUM},
                                     {"mag", TF_COL_NUM},
                                     {"mag_db", TF_COL_NUM},
                                     {"phase_deg", TF_COL_NUM}};
    const tf_weighting_params *q = tf_weighting_get(o->curve);
    size_t nf = o->grid.points, i, n_tiny = 0, checked = 0;
    double *f = malloc(nf * sizeof *f), *rows = malloc(4 * nf * sizeof *rows), worst = 0.0;
    double tiny_hz = 0.0;
    tf_table *t = NULL;
    int rc;

    (void)j;
    if (f == NULL || rows == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nf);
        goto done;
    }
    if ((rc = tf_freqresp_grid(o->grid.fmin_hz, o->grid.fmax_hz, nf, f, err)) != TF_OK ||
        (rc = curve_check(o->curve, f, nf, &worst, &checked, err)) != TF_OK)
        goto done;
    for (i = 0; i < nf; i++) {
        double db = tf_weighting_db(o->curve, f[i]), m = pow(10.0, db / 20.0);

        /* Far outside the band |W| leaves a double's normal range (below
         * 1e-308 from about 1e-154 Hz and 1e154 Hz): its dB, the sum of
         * the factors' gains, stays exact, but a subnormal or 0 magnitude
         * would not carry its digits, so that cell is left empty. */
        if (isnormal(cabs(tf_weighting_eval(o->curve, f[i]))))
            m = cabs(tf_weighting_eval(o->curve, f[i]));
        else if (!(m >= DBL_MIN)) {
            m = NAN;
            if (n_tiny++ == 0)
                tiny_hz = f[i];
        }
        rows[4 * i] = f[i];
        rows[4 * i + 1] = m;
        rows[4 * i + 2] = db;
        rows[4 * i + 3] = tf_weighting_phase_deg(o->curve, f[i]);
    }
    if ((rc = tf_table_begin(fp, o->format, "weighting-curve", cols, 4, &t, err)) != TF_OK)
        goto done;
    tf_table_note(t,
                  "ISO 2631-1 frequency weighting %s: the exact analog filter of ISO 8041-1 "
                  "(f1 %g, f2 %g, f3 %g, f4 %g, Q4 %g, f5 %g, Q5 %g, f6 %g, Q6 %g Hz/-, K %g)",
                  q->name, q->f1, q->f2, q->f3, q->f4, q->q4, q->f5, q->q5, q->f6, q->q6, q->k);
    tf_table_note(t,
                  "%zu frequencies from %g Hz to %g Hz, log-spaced; magnitude, dB, phase in "
                  "degrees (continuous: the sum of the factors' phases)",
                  nf, o->grid.fmin_hz, o->grid.fmax_hz);
    if (checked > 0 || o->curve == TF_WEIGHT_NONE)
        tf_table_note(t,
                      "values from the factored form; the %zu-state state space used in series "
                      "agrees to %.2g relative on this grid",
                      tf_weighting_order(o->curve), worst);
    else
        tf_table_note(t,
                      "values from the factored form; not compared with the %zu-state state "
                      "space used in series, |W| being below 1e-308 on the whole grid",
                      tf_weighting_order(o->curve));
    if (n_tiny > 0)
        tf_table_note(t,
                      "%zu frequencies (the first %.17g Hz) with |W| below 1e-308, beyond a "
                      "double's normal range: mag empty, mag_db the sum of the factors' gains",
                      n_tiny, tiny_hz);
    rc = tf_table_numeric_rows(t, rows, nf, err);
    rc = tf_table_close(t, rc, err);
done:
    free(f);
    free(rows);
    return rc;
}

void cli_weight_bode(tf_weighting w, const double *f, double *table, size_t nf, size_t ncol,
                     size_t p)
{
    size_t i, k;

    if (w == TF_WEIGHT_NONE)
        return;
    for (i = 0; i < nf; i++) {
        double db = tf_weighting_db(w, f[i]);
        double ph = tf_weighting_phase_deg(w, f[i]);

        for (k = 0; k < p; k++) {
            table[i * ncol + 1 + 2 * k] += db;
            table[i * ncol + 2 + 2 * k] += ph;
        }
    }
}
