/* driverun.c: the reports of a drive: a motion input, or relative motions and forces as outputs. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "tfgen/driveresp.h"
#include "tfgen/freqresp.h"
#include "tfgen/ltitime.h"
#include "tfgen/modes.h"
#include "tfgen/modesreport.h"
#include "tfgen/peaks.h"
#include "tfgen/peaksreport.h"
#include "tfgen/poly.h"
#include "tfgen/quantity.h"
#include "tfgen/status.h"
#include "tfgen/timeresp.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void cli_out_unit(const struct job *j, size_t k, tf_quantity q, char *buf, size_t len)
{
    const char *num;

    if (j->drive == NULL) { /* a mass under the force */
        snprintf(buf, len, "%s", tf_quantity_per_force(q));
        return;
    }
    num = j->drive->is_force[k] ? "N" : tf_quantity_unit(q);
    if (j->drive->unit[k])
        snprintf(buf, len, "N/N (the force itself)");
    else if (j->model->input == TF_INPUT_FORCE)
        snprintf(buf, len, "%s/N", num);
    else
        snprintf(buf, len, "%s per m/s^2", num);
}

void cli_drive_note(const struct job *j, tf_quantity q, char *buf, size_t len)
{
    char input[TF_NAMELEN + 32], unit[64];
    size_t k, used;

    tf_model_input_name(j->model, input, sizeof input);
    used = (size_t)snprintf(buf, len, "model %s; input: %s (%s); per unit input:", j->model->source,
                            input, j->model->input == TF_INPUT_FORCE ? "N" : "m/s^2");
    for (k = 0; k < j->p && used < len; k++) {
        cli_out_unit(j, k, q, unit, sizeof unit);
        used += (size_t)snprintf(buf + used, len - used, "%s %s in %s", k ? "," : "", j->names[k],
                                 unit);
    }
}

/* The coefficient forms' self-check against the drive's own evaluation. */
static int coeff_error(const struct job *j, tf_quantity q, const tf_zpk *z,
                       const double *const *num, const double *den, const double *w, size_t nf,
                       double *maxrel, char *err)
{
    tf_driveresp *r = NULL;
    double complex *h = malloc((j->p ? j->p : 1) * sizeof *h);
    size_t i, k;
    int rc;

    if (h == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    if ((rc = tf_driveresp_alloc(j->drive, q, &r, err)) != TF_OK) {
        free(h);
        return rc;
    }
    memset(maxrel, 0, j->p * sizeof *maxrel);
    for (i = 0; i < nf && rc == TF_OK; i++) {
        double complex s = CMPLX(0.0, w[i]), d = tf_poly_eval(den, z->n, s);

        if ((rc = tf_driveresp_eval(r, w[i], h, err)) != TF_OK)
            break;
        for (k = 0; k < j->p; k++) {
            double complex v = tf_poly_eval(num[k], z->n_zero[k], s) / d;
            double e = cabs(v - h[k]) / cabs(h[k]);

            maxrel[k] = isfinite(e) ? fmax(maxrel[k], e) : INFINITY;
        }
    }
    tf_driveresp_free(r);
    free(h);
    return rc;
}

int cli_drive_coeffs(const struct opts *o, const struct job *j, const tf_zpk *z, const double *w,
                     size_t nf, double *const *num, double *den, double *maxrel, char *err)
{
    size_t k;
    int rc;

    if ((rc = tf_poly_from_roots(z->pole, z->n, 1.0, den, err)) != TF_OK)
        return rc;
    for (k = 0; k < z->p; k++)
        if ((rc = tf_zpk_coeffs(z, k, num[k], den, err)) != TF_OK)
            return rc;
    return coeff_error(j, o->quantity, z, (const double *const *)num, den, w, nf, maxrel, err);
}

/* The words of the factored forms: what each output is per what input. */
static int zpk_words(const struct opts *o, const struct job *j, tf_zpk *z, char *err)
{
    int motion = j->model->input == TF_INPUT_MOTION;
    char input[TF_NAMELEN + 32];
    size_t k, extra = z->n_zero_poles - j->drive->hss->n_zero_poles;

    z->what = calloc(z->p ? z->p : 1, sizeof *z->what);
    z->unit = calloc(z->p ? z->p : 1, sizeof *z->unit);
    if (z->what == NULL || z->unit == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory");
    tf_model_input_name(j->model, input, sizeof input);
    snprintf(z->in_symbol, sizeof z->in_symbol, "%s", motion ? "A" : "F");
    for (k = 0; k < z->p; k++) {
        const char *word = j->drive->is_force[k] ? "force" : tf_quantity_word(o->quantity);

        snprintf(z->what[k], sizeof z->what[k], "%s / %s (%s)", word,
                 motion ? "input acceleration" : "input force", input);
        cli_out_unit(j, k, o->quantity, z->unit[k], sizeof z->unit[k]);
    }
    if (motion && extra > 0)
        snprintf(z->origin_note, sizeof z->origin_note,
                 "%zu of them from integrating the input acceleration to the %s it measures "
                 "(1/s per integration), exact%s",
                 extra, extra == 2 ? "displacement" : "velocity",
                 j->drive->hss->n_zero_poles ? "; the others from the link graph" : "");
    return TF_OK;
}

int cli_drive_zpk(const struct opts *o, const struct job *j, tf_zpk **z, char *err)
{
    int rc;

    /* The poles alone are the held body's (a motion input's extra poles at
     * 0 belong to the outputs that need them). */
    if (o->report == R_POLES)
        return tf_zpk_build(j->drive->hss, TF_DISP, z, err);
    if ((rc = tf_drive_zpk(j->drive, o->quantity, z, err)) != TF_OK)
        return rc;
    if ((rc = zpk_words(o, j, *z, err)) != TF_OK) {
        tf_zpk_free(*z);
        *z = NULL;
    }
    return rc;
}

/* --modes of the held body. */
int cli_drive_modes(const struct opts *o, const struct job *j, FILE *fp, char *err)
{
    const tf_drive *d = j->drive;
    tf_damped_mode *dm = NULL;
    tf_modes *md = NULL;
    size_t count = 0;
    int rc;

    if (o->damped) {
        if ((rc = tf_modes_damped(d->hss, &dm, &count, err)) == TF_OK)
            rc = tf_modesreport_damped(fp, o->format, d->held, d->hss, dm, count, err);
        free(dm);
        return rc;
    }
    if ((rc = tf_modes_build(d->held, d->hss, &md, err)) == TF_OK)
        rc = tf_modesreport_write(fp, o->format, d->held, md, err);
    tf_modes_free(md);
    return rc;
}

/* The input's words for the time table's notes. */
static void time_notes(tf_table *t, const struct opts *o, const struct job *j, size_t ns)
{
    int motion = j->model->input == TF_INPUT_MOTION;
    char input[TF_NAMELEN + 32], note[TF_ERRLEN];

    tf_model_input_name(j->model, input, sizeof input);
    if (o->report == R_SINE)
        tf_table_note(t, "response from rest to the input %g sin(2 pi %g t) %s (%s)", o->sine.amp,
                      o->sine.freq_hz, motion ? "m/s^2" : "N", input);
    else if (o->report == R_STEP)
        tf_table_note(t, "response from rest to a unit step of the input at t = 0: 1 %s (%s)",
                      motion ? "m/s^2" : "N", input);
    else
        tf_table_note(t,
                      "response to a unit impulse of the input at t = 0: %s (%s); t = 0 holds "
                      "the limits t -> 0+",
                      motion ? "a step of 1 m/s in the velocity" : "1 N s", input);
    cli_drive_note(j, o->quantity_all ? TF_DISP : o->quantity, note, sizeof note);
    tf_table_note(t, "%s", note);
    tf_table_note(t,
                  "%zu samples t = 0 to %g s in steps of %g s, exact at the samples (matrix "
                  "exponential, no integrator)",
                  ns, o->tmax, o->tmax / (double)(ns - 1));
}

/* The columns of the time table: t_s, then per output its quantities. */
static size_t time_columns(const struct opts *o, const struct job *j, tf_column *cols,
                           char (*names)[TF_OUTLEN + 8], tf_quantity *qs, size_t *outk)
{
    size_t c = 1, k;
    unsigned q;

    cols[0].name = "t_s";
    cols[0].type = TF_COL_NUM;
    for (k = 0; k < j->p; k++)
        for (q = 0; q < 3; q++) {
            int want = o->quantity_all ? 1 : q == (unsigned)o->quantity;

            if (j->drive->is_force[k])
                want = q == 0;
            if (!want)
                continue;
            snprintf(names[c], sizeof names[c], "%s_%s", j->names[k],
                     j->drive->is_force[k] ? "force" : tf_quantity_name((tf_quantity)q));
            cols[c].name = names[c];
            cols[c].type = TF_COL_NUM;
            qs[c] = (tf_quantity)q;
            outk[c] = k;
            c++;
        }
    return c;
}

/* The samples of every column: one time response per quantity used. */
static int time_values(const struct opts *o, const struct job *j, const tf_quantity *qs,
                       const size_t *outk, size_t ncol, size_t ns, double *table, char *err)
{
    tf_lti_test test = o->report == R_SINE   ? TF_LTI_SINE
                       : o->report == R_STEP ? TF_LTI_STEP
                                             : TF_LTI_IMPULSE;
    double *y = malloc(ns * j->p * sizeof *y);
    size_t i, c;
    unsigned q;
    int rc = TF_OK;

    if (y == NULL)
        return tf_status_set(err, TF_ENOMEM, "out of memory for %zu samples", ns);
    for (i = 0; i < ns; i++)
        table[i * ncol] = o->tmax * (double)i / (double)(ns - 1);
    for (q = 0; q < 3 && rc == TF_OK; q++) {
        tf_lti *s = NULL;
        int used = 0;

        for (c = 1; c < ncol; c++)
            used |= qs[c] == (tf_quantity)q;
        if (!used)
            continue;
        if ((rc = tf_drive_lti(j->drive, (tf_quantity)q, &s, err)) == TF_OK)
            rc = tf_lti_time(s, test, o->sine.amp, o->sine.freq_hz, o->tmax / (double)(ns - 1), ns,
                             y, NULL, err);
        for (c = 1; c < ncol && rc == TF_OK; c++)
            if (qs[c] == (tf_quantity)q)
                for (i = 0; i < ns; i++)
                    table[i * ncol + c] = y[i * j->p + outk[c]];
        tf_lti_free(s);
    }
    free(y);
    return rc;
}

/* --impulse, --step, --sine of a drive. */
int cli_drive_time(const struct opts *o, const struct job *j, FILE *fp, char *err)
{
    size_t ncol = 1 + 3 * j->p, ns;
    tf_column *cols = malloc(ncol * sizeof *cols);
    char(*names)[TF_OUTLEN + 8] = malloc(ncol * sizeof *names);
    tf_quantity *qs = malloc(ncol * sizeof *qs);
    size_t *outk = malloc(ncol * sizeof *outk);
    double *table = NULL;
    tf_table *t = NULL;
    int rc;

    if (!cols || !names || !qs || !outk) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if ((rc = tf_timeresp_samples(o->tmax, o->dt, &ns, err)) != TF_OK)
        goto done;
    ncol = time_columns(o, j, cols, names, qs, outk);
    if ((table = malloc(ns * ncol * sizeof *table)) == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu samples", ns);
        goto done;
    }
    /* Every sample is computed before the first row is written. */
    if ((rc = time_values(o, j, qs, outk, ncol, ns, table, err)) != TF_OK)
        goto done;
    if ((rc = tf_table_begin(fp, o->format, cli_report_name(o->report) + 2, cols, ncol, &t, err)) !=
        TF_OK)
        goto done;
    time_notes(t, o, j, ns);
    rc = tf_table_numeric_rows(t, table, ns, err);
    rc = tf_table_close(t, rc, err);
done:
    free(cols);
    free(names);
    free(qs);
    free(outk);
    free(table);
    return rc;
}

/* --peaks of a drive (tf_driveresp_search). */
int cli_drive_peaks(const struct opts *o, const struct job *j, FILE *fp, char *err)
{
    tf_grid g = cli_auto_grid(o);
    tf_peaks_set *s = NULL;
    char what[TF_ERRLEN];
    size_t used;
    int rc;

    if ((rc = cli_weighted_outputs(j, o->weighting, "--weighting: ", err)) != TF_OK)
        return rc;
    cli_drive_note(j, o->quantity, what, sizeof what);
    used = strlen(what);
    if (o->weighting != TF_WEIGHT_NONE)
        snprintf(what + used, sizeof what - used, "; through the ISO 2631-1 weighting %s",
                 tf_weighting_name(o->weighting));
    rc = tf_driveresp_search(j->drive, o->quantity, o->weighting, &g, j->names, &s, err);
    if (rc == TF_OK)
        rc = tf_peaksreport_table(fp, o->format, what, j->names, &g, s, err);
    tf_peaks_set_free(s);
    return rc;
}
