/* figdata.c: --figures: compute every figure's results, then hand them to the writers. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "tfgen/bode.h"
#include "tfgen/driveresp.h"
#include "tfgen/fastresp.h"
#include "tfgen/figures.h"
#include "tfgen/freqresp.h"
#include "tfgen/gpscript.h"
#include "tfgen/modes.h"
#include "tfgen/paper.h"
#include "tfgen/peaks.h"
#include "tfgen/poly.h"
#include "tfgen/printed.h"
#include "tfgen/status.h"
#include "tfgen/timefig.h"
#include "tfgen/timeresp.h"
#include "tfgen/zpk.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* What Figures 20-23 are drawn from, and the storage behind it. */
struct fig20 {
    tf_figures_data d;
    tf_zpk *z;          /* the quantity's zeros and poles */
    tf_printed **pt;    /* p printed forms, NULL where the paper prints none */
    tf_peaks_set *ps;   /* range, grid and peaks */
    double *bode;       /* nw x 2p */
    double *printed;    /* nw x 2p, or NULL */
    int *figure;        /* p */
    double **num, *den; /* p numerators, the denominator */
    size_t *nzero;
    /* A drive's words: the outputs' labels, the input, the gain's unit. */
    char (*labels)[TF_OUTLEN];
    char **label;
    char input[TF_NAMELEN + 64], unit[64];
    /* Why the typeset transfer functions are left out ("" when written). */
    char tf_skip[TF_ERRLEN];
};

static void fig20_free(struct fig20 *f, size_t p)
{
    size_t k;

    for (k = 0; k < p; k++) {
        if (f->pt != NULL)
            tf_printed_free(f->pt[k]);
        if (f->num != NULL)
            free(f->num[k]);
    }
    free(f->pt);
    free(f->labels);
    free(f->label);
    free(f->num);
    free(f->nzero);
    free(f->den);
    free(f->figure);
    free(f->bode);
    free(f->printed);
    tf_peaks_set_free(f->ps);
    tf_zpk_free(f->z);
}

/* The printed forms' gain and phase on the grid for the outputs that have
 * one; the phase unwrapped point to point and put on the branch of the
 * model's phase at the first frequency. */
static int printed_bode(struct fig20 *f, size_t p, tf_quantity q, char *err)
{
    size_t nw = f->ps->nw, i, k;
    const double *w = f->ps->w;
    double *col = malloc(nw * sizeof *col);

    f->printed = malloc(nw * 2 * p * sizeof *f->printed);
    if (col == NULL || f->printed == NULL) {
        free(col);
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    }
    for (i = 0; i < nw * 2 * p; i++)
        f->printed[i] = NAN;
    for (k = 0; k < p; k++) {
        double shift;

        if (f->pt[k] == NULL)
            continue;
        for (i = 0; i < nw; i++) {
            double complex v = tf_freqresp_quantity(tf_printed_eval(f->pt[k], w[i], NULL), w[i], q);

            f->printed[i * 2 * p + 2 * k] =
                v == 0.0 || !isfinite(cabs(v)) ? NAN : tf_freqresp_db(v);
            col[i] = carg(v) * (180.0 / M_PI);
        }
        tf_freqresp_unwrap(col, NULL, nw);
        shift = 360.0 * round((f->bode[2 * k + 1] - col[0]) / 360.0);
        for (i = 0; i < nw; i++)
            f->printed[i * 2 * p + 2 * k + 1] = col[i] + shift;
    }
    free(col);
    return TF_OK;
}

/* Each output's numerator and the common denominator, from the roots.  A
 * coefficient beyond a double's range (TF_ENUMERIC) leaves the typeset
 * transfer functions out, with the reason in f->tf_skip, rather than fail
 * the other figures. */
static int coefficients(struct fig20 *f, size_t p, const char *const *names, char *err)
{
    const tf_zpk *z = f->z;
    size_t n = z->n, k;
    int rc;

    f->num = calloc(p, sizeof *f->num);
    f->nzero = calloc(p, sizeof *f->nzero);
    f->den = malloc((n + 1) * sizeof *f->den);
    if (f->num == NULL || f->nzero == NULL || f->den == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    if ((rc = tf_poly_from_roots(z->pole, n, 1.0, f->den, err)) == TF_ENUMERIC) {
        snprintf(f->tf_skip, sizeof f->tf_skip, "the denominator: %s", err);
        return TF_OK;
    }
    if (rc != TF_OK)
        return rc;
    for (k = 0; k < p; k++) {
        f->nzero[k] = z->n_zero[k];
        if ((f->num[k] = malloc((z->n_zero[k] + 1) * sizeof *f->num[k])) == NULL)
            return tf_status_set(err, TF_ENOMEM, "out of memory");
        rc = tf_poly_from_roots(z->zero + k * n, z->n_zero[k], z->gain[k], f->num[k], err);
        if (rc == TF_ENUMERIC) {
            snprintf(f->tf_skip, sizeof f->tf_skip, "the numerator of '%s': %s", names[k], err);
            return TF_OK;
        }
        if (rc != TF_OK)
            return rc;
    }
    return TF_OK;
}

/* 1 when the model is large enough for the sparse peak search that
 * --peaks uses (run.c, driverun.c): range and detail from the poles
 * alone, no zero computed. */
static int big_model(const struct job *j)
{
    const tf_model *m = j->drive != NULL ? j->drive->held : j->model;

    return m->n_mass >= TF_PEAKS_SPARSE_MIN;
}

/* The cells of a sparse Bode left empty below 1e-308, on stderr as
 * --bode says them: the figure leaves those points out. */
static void tiny_notes(const tf_bode *bd, const struct job *j, tf_quantity q, size_t nw)
{
    size_t k, nt;
    double wt;

    char unit[64];

    for (k = 0; k < j->p; k++) {
        if ((nt = tf_bode_tiny(bd, k, &wt)) == 0)
            continue;
        cli_out_unit(j, k, q, unit, sizeof unit);
        fprintf(stderr,
                "tfgen: note: --figures: '%s' is below 1e-308 %s (-6150 dB), beyond the "
                "digits of a double, at %zu of %zu frequencies from %.6g Hz: the Bode "
                "figure leaves them out\n",
                j->names[k], unit, nt, nw, wt / (2.0 * M_PI));
    }
}

/* The Bode of every output on the peaks' grid, by the Bode engine (bode.h),
 * with the printed forms beside it: a drive's certified sparse solve; for
 * a force model the path --bode takes (run.c): above the states it keeps
 * the factored form at, the certified sparse solve with its phase
 * unwrapped along the grid (anchoring it would take the zeros, minutes at
 * 500 masses); from TF_PEAKS_SPARSE_MIN masses the sparse solve too, whose
 * values do not settle on the Hessenberg refinement's floor, the phase on
 * the roots' branch; below, the Hessenberg path.  A sparse solve (a
 * drive's too) leaves a far output's cells below 1e-308 empty, as --bode
 * does, instead of failing the figures. */
static int fig20_bode(struct fig20 *f, const struct job *j, tf_quantity q, size_t npr, char *err)
{
    const tf_peaks_set *ps = f->ps;
    tf_bode *bd = NULL;
    int rc, sparse = j->drive == NULL && big_model(j);

    if ((f->bode = malloc(ps->nw * 2 * j->p * sizeof *f->bode)) == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", ps->nw);
    if (j->drive != NULL)
        rc = tf_bode_alloc_drive(j->drive, q, j->names, &bd, err);
    else if (j->ss->n > TF_FAST_MAX_STATES)
        rc = tf_bode_alloc_sparse(j->model, j->out, j->p, q, j->names, &bd, err);
    else if (sparse)
        rc = tf_bode_alloc_sparse_anchored(j->model, j->out, j->p, j->ss, q, j->names, &bd, err);
    else
        rc = tf_bode_alloc(j->ss, q, ps->w[0], ps->w[ps->nw - 1], TF_BODE_HESS, j->names, &bd, err);
    if (rc == TF_OK && (sparse || j->drive != NULL))
        rc = tf_bode_allow_tiny(bd, err);
    if (rc == TF_OK)
        rc = tf_bode_eval(bd, ps->w, ps->nw, f->bode, 2 * j->p, err);
    if (rc == TF_OK && (sparse || j->drive != NULL))
        tiny_notes(bd, j, q, ps->nw);
    tf_bode_free(bd);
    if (rc == TF_OK && npr > 0)
        rc = printed_bode(f, j->p, q, err);
    return rc;
}

/* The figure data that both forms share: the grid, the Bode, the peaks,
 * the coefficients. */
static void fig20_data(const struct opts *o, const tf_grid *g, struct fig20 *f)
{
    f->d.quantity = o->quantity;
    f->d.points = g->points;
    f->d.wmin = f->ps->wmin;
    f->d.wmax = f->ps->wmax;
    f->d.w = f->ps->w;
    f->d.nw = f->ps->nw;
    f->d.bode = f->bode;
    f->d.peak = (const tf_peak *const *)f->ps->peak;
    f->d.npeak = f->ps->npeak;
    f->d.printed = f->printed;
    f->d.figure = f->figure;
    f->d.num = (const double *const *)f->num;
    f->d.nzero = f->nzero;
    f->d.den = f->den;
    f->d.n = f->z != NULL ? f->z->n : 0;
    f->d.poles_only = f->ps->sparse != 0;
    f->d.tf_skip = f->tf_skip[0] != '\0' ? f->tf_skip : NULL;
}

/* Whether the typeset transfer functions can be written (the model's
 * states within the coefficient form's limit), the reason into f->tf_skip
 * when not; then no zero need be computed for them. */
static int coeffs_wanted(const struct job *j, struct fig20 *f)
{
    size_t states = j->drive != NULL ? j->drive->hss->n : j->ss->n;

    return tf_zpk_coeffs_allowed(j->model->source, j->model->n_mass, states, f->tf_skip) == TF_OK;
}

/* The unit of a drive's gains: one for all outputs, or a generic one. */
static void drive_unit(const struct opts *o, const struct job *j, struct fig20 *f)
{
    const char *per = j->model->input == TF_INPUT_FORCE ? "N" : "m s^{-2}";
    const char *num = j->drive->is_force[0] ? "N" : tf_quantity_unit(o->quantity);
    size_t k;

    for (k = 1; k < j->p; k++)
        if (j->drive->is_force[k] != j->drive->is_force[0])
            num = NULL;
    if (num == NULL)
        snprintf(f->unit, sizeof f->unit, "output unit per %s", per);
    else if (strcmp(num, "m/s^2") == 0)
        snprintf(f->unit, sizeof f->unit, "m s^{-2} per %s", per);
    else if (strcmp(num, "m/s") == 0)
        snprintf(f->unit, sizeof f->unit, "m s^{-1} per %s", per);
    else
        snprintf(f->unit, sizeof f->unit, "%s per %s", num, per);
}

/* The Bode of the outputs through the weighting w: its gain (dB) and its
 * continuous phase added at every frequency. */
static void weight_bode(struct fig20 *f, size_t p, tf_weighting w)
{
    size_t i, k;

    for (i = 0; i < f->ps->nw; i++) {
        double hz = f->ps->w[i] / (2.0 * M_PI);
        double db = tf_weighting_db(w, hz), ph = tf_weighting_phase_deg(w, hz);

        for (k = 0; k < p; k++) {
            f->bode[i * 2 * p + 2 * k] += db;
            f->bode[i * 2 * p + 2 * k + 1] += ph;
        }
    }
}

/* Figures 20-23's data for a drive: no printed forms, the outputs' own
 * labels, the input's words. */
static int drive_build(const struct opts *o, const struct job *j, struct fig20 *f, char *err)
{
    tf_grid g = cli_auto_grid(o);
    size_t k;
    int rc, coeffs;

    f->label = malloc(j->p * sizeof *f->label);
    f->labels = malloc(j->p * sizeof *f->labels);
    if (f->label == NULL || f->labels == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    for (k = 0; k < j->p; k++) {
        tf_model_out_name(j->model, &j->outs[k], f->labels[k], sizeof f->labels[k]);
        f->label[k] = f->labels[k];
    }
    tf_model_input_name(j->model, f->input, sizeof f->input);
    if (o->weighting != TF_WEIGHT_NONE) {
        size_t used = strlen(f->input);

        if ((rc = cli_weighted_outputs(j, o->weighting, "--weighting: ", err)) != TF_OK)
            return rc;
        snprintf(f->input + used, sizeof f->input - used, ", weighted %s",
                 tf_weighting_name(o->weighting));
    }
    drive_unit(o, j, f);
    coeffs = coeffs_wanted(j, f);
    /* A large drive's peaks as --peaks finds them (driverun.c), from the
     * poles alone; its zeros only for the typeset transfer functions. */
    if (big_model(j)) {
        rc = coeffs ? tf_drive_zpk(j->drive, o->quantity, &f->z, err) : TF_OK;
        if (rc == TF_OK)
            rc = tf_driveresp_peaks(j->drive, o->quantity, o->weighting, &g, j->names, &f->ps, err);
    } else if ((rc = tf_drive_zpk(j->drive, o->quantity, &f->z, err)) == TF_OK) {
        rc = tf_driveresp_search_zpk(j->drive, o->quantity, o->weighting, f->z, &g, j->names,
                                     &f->ps, err);
    }
    if (rc != TF_OK || (rc = fig20_bode(f, j, o->quantity, 0, err)) != TF_OK ||
        (coeffs && (rc = coefficients(f, j->p, j->names, err)) != TF_OK))
        return rc;
    if (o->weighting != TF_WEIGHT_NONE)
        weight_bode(f, j->p, o->weighting);
    fig20_data(o, &g, f);
    f->d.label = (const char *const *)f->label;
    f->d.p = j->p;
    f->d.input = f->input;
    f->d.unit = f->unit;
    return TF_OK;
}

static int fig20_build(const struct opts *o, const struct job *j, const tf_paper *pp,
                       struct fig20 *f, char *err)
{
    tf_grid g = cli_auto_grid(o);
    size_t p = j->p, k, npr = 0;
    int rc, coeffs;

    memset(f, 0, sizeof *f);
    f->pt = calloc(p, sizeof *f->pt);
    f->figure = calloc(p, sizeof *f->figure);
    if (f->pt == NULL || f->figure == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    if (j->drive != NULL)
        return drive_build(o, j, f, err);
    /* The zeros are for the typeset transfer functions and the small
     * model's peak search (its range and detail); a large model's peaks
     * come from the poles alone, as --peaks finds them (run.c). */
    coeffs = coeffs_wanted(j, f);
    if (coeffs && (rc = tf_zpk_build(j->ss, o->quantity, &f->z, err)) != TF_OK)
        return rc;
    for (k = 0; k < p && f->z != NULL; k++) {
        if ((rc = tf_printed_from_paper(pp, j->names[k], &f->pt[k], err)) != TF_OK)
            return rc;
        /* The paper's form is this output's only where its degrees are the
         * model's: a user's model that names a mass "head" is not the paper's. */
        if (f->pt[k] != NULL && (tf_printed_degree(f->pt[k], 0) != f->z->n_zero[k] ||
                                 tf_printed_degree(f->pt[k], 1) != f->z->n)) {
            tf_printed_free(f->pt[k]);
            f->pt[k] = NULL;
        }
        f->figure[k] = f->pt[k] != NULL ? tf_printed_figure(f->pt[k]) : 0;
        npr += f->pt[k] != NULL;
    }
    rc = big_model(j) ? tf_peaks_search_sparse(j->model, j->out, p, j->ss, o->quantity, &g,
                                               j->names, &f->ps, err)
                      : tf_peaks_search(j->ss, f->z, o->quantity, &g, j->names, &f->ps, err);
    if (rc != TF_OK || (rc = fig20_bode(f, j, o->quantity, npr, err)) != TF_OK ||
        (coeffs && (rc = coefficients(f, p, j->names, err)) != TF_OK))
        return rc;
    fig20_data(o, &g, f);
    f->d.paper = pp;
    return TF_OK;
}

/* What Figures 32-43 and the mode shapes are drawn from. */
struct timefig {
    tf_timefig_data d;
    tf_ss *ss;       /* the outputs drawn */
    double *hist[2]; /* sine, impulse */
    tf_ss *mss;      /* the state space the modes come from */
    tf_modes *md;
};

static void timefig_free(struct timefig *t)
{
    tf_ss_free(t->ss);
    free(t->hist[0]);
    free(t->hist[1]);
    tf_ss_free(t->mss);
    tf_modes_free(t->md);
}

/* 1 when the part the force moves has no link to ground. */
static int floating(const tf_model *m, int *out, char *err)
{
    unsigned char *reach = malloc(m->n_mass);
    size_t i;

    if (reach == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    tf_model_reach(m, m->force, reach);
    *out = 1;
    for (i = 0; i < m->n_link; i++)
        if (m->link[i].b == TF_GROUND && reach[m->link[i].a])
            *out = 0;
    free(reach);
    return TF_OK;
}

/* The time responses of the masses named head and lumbar when the model
 * has both (the paper's figures), else of the outputs; and the modes. */
static int timefig_build(const struct opts *o, const struct job *j, struct timefig *t, char *err)
{
    const tf_model *m = j->model;
    size_t sel[2], force = m->force, p = j->p, ns;
    const size_t *out = j->out;
    tf_input in[2];
    int paper, rc, i;

    memset(t, 0, sizeof *t);
    if ((rc = tf_timeresp_samples(o->tmax, o->dt, &ns, err)) != TF_OK)
        return rc;
    paper = tf_model_find_mass(m, "head", &sel[0]) == TF_OK &&
            tf_model_find_mass(m, "lumbar", &sel[1]) == TF_OK;
    if (paper) {
        out = sel;
        p = 2;
    }
    in[0] = o->sine;
    in[0].kind = TF_INPUT_SINE;
    in[1].kind = TF_INPUT_IMPULSE;
    in[1].amp = in[1].freq_hz = 0.0;
    if ((rc = tf_ss_build(m, out, p, &t->ss, err)) != TF_OK)
        return rc;
    for (i = 0; i < 2; i++)
        if ((rc = tf_timeresp_history(m, t->ss, &in[i], o->tmax, ns, &t->hist[i], err)) != TF_OK)
            return rc;
    if ((rc = floating(m, &t->d.floating, err)) != TF_OK ||
        (rc = tf_ss_build(m, &force, 1, &t->mss, err)) != TF_OK ||
        (rc = tf_modes_build(m, t->mss, &t->md, err)) != TF_OK)
        return rc;
    t->d.tmax = o->tmax;
    t->d.ns = ns;
    t->d.sine = in[0];
    t->d.ss = t->ss;
    t->d.paper = paper;
    t->d.hist[0] = t->hist[0];
    t->d.hist[1] = t->hist[1];
    t->d.modes = t->md;
    return TF_OK;
}

/* A drive's mode shapes: the held body's (its time responses are tables,
 * not figures). */
static int drive_modes(const struct job *j, struct timefig *t, char *err)
{
    int rc;

    memset(t, 0, sizeof *t);
    if ((rc = tf_modes_build(j->drive->held, j->drive->hss, &t->md, err)) == TF_OK)
        t->d.modes = t->md;
    return rc;
}

/* Figures 20-23, 32-43 and the mode shapes: everything is computed first,
 * then written and renamed into place together, so a run that fails
 * leaves none of them (and no directory it made). */
int cli_run_figures(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    const char *dir = o->figures_dir ? o->figures_dir : "plots";
    struct fig20 f;
    struct timefig tm;
    tf_gpfiles *fs = NULL;
    tf_paper *pp = NULL;
    size_t n = 0, k;
    int rc;

    memset(&f, 0, sizeof f);
    memset(&tm, 0, sizeof tm);
    if ((rc = tf_paper_builtin(&pp, err)) == TF_OK &&
        (rc = fig20_build(o, j, pp, &f, err)) == TF_OK &&
        (rc = j->drive != NULL ? drive_modes(j, &tm, err) : timefig_build(o, j, &tm, err)) ==
            TF_OK &&
        (rc = tf_gpfiles_alloc(dir, &fs, err)) == TF_OK &&
        (rc = tf_figures_write(fs, j->model, j->ss, &f.d, err)) == TF_OK &&
        (rc = tf_timefig_write(fs, j->drive != NULL ? j->drive->held : j->model, &tm.d, err)) ==
            TF_OK) {
        n = tf_gpfiles_count(fs);
        rc = tf_gpfiles_commit(fs, err);
        fs = NULL;
    }
    tf_gpfiles_abort(fs);
    /* A peak the figures leave unmarked (an undamped mode's, unbounded, or
     * one whose refinement lost accuracy) is said, as --peaks notes it. */
    for (k = 0; rc == TF_OK && f.ps != NULL && k < f.ps->p; k++)
        if (f.ps->skip[k].dropped > 0)
            fprintf(stderr,
                    "tfgen: note: --figures: output '%s': %zu peak%s not marked, the first near "
                    "%.6g Hz: %s\n",
                    j->names[k], f.ps->skip[k].dropped, f.ps->skip[k].dropped == 1 ? "" : "s",
                    f.ps->skip[k].drop_omega / (2.0 * M_PI), f.ps->skip[k].why);
    fig20_free(&f, j->p);
    timefig_free(&tm);
    tf_paper_free(pp);
    if (rc == TF_OK && f.tf_skip[0] != '\0')
        fprintf(stderr, "tfgen: note: --figures: no typeset transfer functions: %s\n", f.tf_skip);
    if (rc == TF_OK)
        fprintf(fp,
                "tfgen: %zu files written to %s/; render with: cd %s && gnuplot "
                "fig20_bode.gp (term=\"pdfcairo\" or \"svg\" via gnuplot -e)\n",
                n, dir, dir);
    return rc;
}
