/* run.c: each report: compute with the library, then write the table or the figures. */
#define _POSIX_C_SOURCE 200809L
#include "cli.h"
#include "signal.h"
#include "tfgen/bigmem.h"
#include "tfgen/bode.h"
#include "tfgen/fastresp.h"
#include "tfgen/figures.h"
#include "tfgen/freqresp.h"
#include "tfgen/modes.h"
#include "tfgen/modesreport.h"
#include "tfgen/paper.h"
#include "tfgen/peaks.h"
#include "tfgen/peaksreport.h"
#include "tfgen/poly.h"
#include "tfgen/printed.h"
#include "tfgen/printedreport.h"
#include "tfgen/quantity.h"
#include "tfgen/response.h"
#include "tfgen/responsereport.h"
#include "tfgen/status.h"
#include "tfgen/studyplot.h"
#include "tfgen/sweep.h"
#include "tfgen/sweepreport.h"
#include "tfgen/timefig.h"
#include "tfgen/timereport.h"
#include "tfgen/zpk.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Puts the option's spelling before a library message: "--sweep" and
 * "link.L.k=1:2: N must be 1 to 100000" make "--sweep link.L.k=1:2: ...". */
static int prefixed(int rc, const char *opt, const char *sep, char *err)
{
    char inner[TF_ERRLEN];

    if (rc == TF_OK || rc == -1)
        return rc;
    memcpy(inner, err, sizeof inner);
    return tf_status_set(err, rc, "%s%s%s", opt, sep, inner);
}

/* The rows of a Bode table, a block at a time (tf_table_fill_fn). */
typedef struct {
    const struct opts *o;
    tf_bode *bd;
    size_t ncol, p;
} bode_rows;

/* Rows [from, from + n) into rows, with f and w n long for the grid's
 * frequencies in Hz and rad/s. */
static int grid_rows(const bode_rows *c, size_t from, size_t n, double *f, double *w, double *rows,
                     char *err)
{
    const tf_grid *g = &c->o->grid;
    size_t r;
    int rc;

    if ((rc = tf_freqresp_grid_part(g->fmin_hz, g->fmax_hz, g->points, from, n, f, err)) != TF_OK)
        return rc;
    for (r = 0; r < n; r++) {
        w[r] = 2.0 * M_PI * f[r];
        rows[r * c->ncol] = g->rad ? w[r] : f[r];
    }
    if ((rc = tf_bode_eval(c->bd, w, n, rows + 1, c->ncol, err)) != TF_OK)
        return rc;
    cli_weight_bode(c->o->weighting, f, rows, n, c->ncol, c->p);
    return TF_OK;
}

static int bode_fill(void *ctx, size_t from, size_t n, double *rows, char *err)
{
    double f[TF_TABLE_FILL_ROWS], w[TF_TABLE_FILL_ROWS];

    return grid_rows(ctx, from, n, f, w, rows, err);
}

/* The whole grid in one tf_bode_eval call, for a phase that continues from
 * row to row; table is points x ncol. */
static int whole_grid(const bode_rows *c, double *table, char *err)
{
    size_t nf = c->o->grid.points;
    double *f = tf_bigmem_alloc(nf * sizeof *f), *w = tf_bigmem_alloc(nf * sizeof *w);
    int rc = f && w ? grid_rows(c, 0, nf, f, w, table, err)
                    : tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nf);

    tf_bigmem_free(f);
    tf_bigmem_free(w);
    return rc;
}

/* A plain Bode above the states the factored form is tried at goes to the
 * sparse second-order solve, whose every value is certified by its error
 * bound: the Hessenberg solve's refinement settles on its rounding floor for
 * a far mass at high frequency (a 200-mass chain's end at 100 Hz printed
 * -816 dB where 60 digits give -2623 dB; a 50-mass chain's, -814 dB for
 * -841 dB).  Per frequency the sparse solve costs 1/30 (200 states) to
 * 1/500 (2000) of the Hessenberg solve, and it needs no zeros, an eigenvalue
 * problem that took 10 s of a 2-point Bode at 500 masses only to anchor the
 * phase.  Its phase is unwrapped along the grid. */
static int sparse_first(const struct job *j)
{
    return j->drive == NULL && j->ss != NULL && j->plain && j->ss->n > TF_FAST_MAX_STATES;
}

/* The Bode table: frequency, then gain (dB) and unwrapped phase per output
 * (bode.h).  Every frequency is evaluated before the first row is written,
 * so a numerical error leaves no partial table behind; where what is written
 * would be withdrawn anyway (o->out_retractable) and the phase of each
 * frequency stands alone, a long table is written as it is computed. */
static int run_bode(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    size_t nf = o->grid.points, p = j->p, ncol = 1 + 2 * p, k;
    double wends[2];
    tf_column *cols = malloc(ncol * sizeof *cols);
    char(*names)[TF_OUTLEN + 16] = malloc(ncol * sizeof *names);
    const char **outs = malloc(p * sizeof *outs);
    tf_bode *bd = NULL;
    tf_table *t = NULL;
    double *table = NULL;
    bode_rows br;
    const char *anchor;
    int rc;

    if (!cols || !names || !outs) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    /* The grid's ends (rad/s), the range the factored form is checked on. */
    if ((rc = tf_freqresp_grid_part(o->grid.fmin_hz, o->grid.fmax_hz, nf, 0, 1, &wends[0], err)) !=
            TF_OK ||
        (rc = tf_freqresp_grid_part(o->grid.fmin_hz, o->grid.fmax_hz, nf, nf - 1, 1, &wends[1],
                                    err)) != TF_OK)
        goto done;
    wends[0] *= 2.0 * M_PI;
    wends[1] *= 2.0 * M_PI;
    for (k = 0; k < p; k++)
        outs[k] = cli_out_name(j, k);
    /* The factored form, checked against the Hessenberg solve on the grid's
     * range, gives the response and the continuous reference phase; without
     * it the phase is unwrapped point to point. */
    if (j->drive != NULL)
        rc = tf_bode_alloc_drive(j->drive, o->quantity, outs, &bd, err);
    else if (j->ss != NULL && !sparse_first(j))
        rc = tf_bode_alloc(j->ss, o->quantity, wends[0], wends[1], TF_BODE_FAST, outs, &bd, err);
    else
        rc = tf_bode_alloc_sparse(j->model, j->out, p, o->quantity, outs, &bd, err);
    /* Where the factored form failed its check, the values come from the
     * sparse solve too, the phase still on the roots' branch. */
    if (rc == TF_OK && j->plain && j->ss != NULL && !sparse_first(j) && !tf_bode_factored(bd))
        rc = tf_bode_to_sparse(&bd, j->model, j->out, j->ss, err);
    /* A far mass below a double's range leaves its cells empty rather than
     * failing the table (said below, per output). */
    if (rc == TF_OK)
        rc = tf_bode_allow_tiny(bd, err);
    if (rc != TF_OK)
        goto done;
    br.o = o;
    br.bd = bd;
    br.ncol = ncol;
    br.p = p;
    /* A phase that continues from row to row: the whole grid in one call,
     * before the table is begun. */
    if (!tf_bode_blockwise(bd)) {
        table = tf_bigmem_alloc(nf * ncol * sizeof *table);
        rc = table ? whole_grid(&br, table, err)
                   : tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nf);
        if (rc != TF_OK)
            goto done;
    }
    if (!tf_bode_anchored(bd))
        fprintf(stderr, "tfgen: note: %s; phase unwrapped from the lowest frequency\n",
                tf_bode_note(bd));
    cols[0].name = o->grid.rad ? "freq_rad_s" : "freq_hz";
    cols[0].type = TF_COL_NUM;
    for (k = 0; k < p; k++) {
        snprintf(names[1 + 2 * k], sizeof names[0], "%s_mag_db", cli_out_name(j, k));
        snprintf(names[2 + 2 * k], sizeof names[0], "%s_phase_deg", cli_out_name(j, k));
        cols[1 + 2 * k].name = names[1 + 2 * k];
        cols[2 + 2 * k].name = names[2 + 2 * k];
        cols[1 + 2 * k].type = cols[2 + 2 * k].type = TF_COL_NUM;
    }
    if ((rc = tf_table_begin(fp, o->format, "bode", cols, ncol, &t, err)) != TF_OK)
        goto done;
    if (j->drive != NULL) {
        char note[TF_ERRLEN];

        cli_drive_note(j, o->quantity, note, sizeof note);
        tf_table_note(t, "%s", note);
    } else {
        tf_table_note(t, "model %s; force at '%s'; %s response to the force, in %s",
                      j->model->source, j->model->mass[j->model->force].name,
                      tf_quantity_name(o->quantity), tf_quantity_per_force(o->quantity));
    }
    anchor = tf_bode_anchored(bd) ? "anchored at the low-frequency asymptote"
                                  : "from its principal value at the lowest frequency";
    if (nf == 1) /* the grid is fmax alone */
        tf_table_note(t, "1 frequency at %g Hz; gain in dB, phase in degrees (%s)", o->grid.fmax_hz,
                      anchor);
    else
        tf_table_note(t,
                      "%zu frequencies from %g Hz to %g Hz, log-spaced; gain in dB, phase in "
                      "degrees (unwrapped, %s)",
                      nf, o->grid.fmin_hz, o->grid.fmax_hz, anchor);
    tf_table_note(t, "%s", tf_bode_note(bd));
    if (o->weighting != TF_WEIGHT_NONE)
        tf_table_note(t,
                      "weighted: gain and phase include the ISO 2631-1 weighting %s (the exact "
                      "ISO 8041-1 filter's value multiplied in)",
                      tf_weighting_name(o->weighting));
    for (k = 0; k < p; k++) {
        double wt;
        size_t nt = tf_bode_tiny(bd, k, &wt);
        char line[TF_ERRLEN], unit[64];

        if (nt == 0)
            continue;
        cli_out_unit(j, k, o->quantity, unit, sizeof unit);
        snprintf(line, sizeof line,
                 "'%s' is below 1e-308 %s (-6150 dB), or the solve's value it is made of is, "
                 "beyond the digits of a double, at %zu of %zu frequencies from %.6g Hz: those "
                 "cells are empty",
                 cli_out_name(j, k), unit, nt, nf, wt / (2.0 * M_PI));
        tf_table_note(t, "%s", line);
        fprintf(stderr, "tfgen: note: %s\n", line);
    }
    if (table == NULL)
        rc = tf_table_numeric_fill(t, nf, bode_fill, &br, o->out_retractable, err);
    else
        rc = tf_table_numeric_rows(t, table, nf, err);
    rc = tf_table_close(t, rc, err);
done:
    tf_bigmem_free(table);
    tf_bode_free(bd);
    free(cols);
    free(names);
    free(outs);
    return rc;
}

/* Resonance peaks (peaks.h), on the range and detail of the displacement's
 * poles and zeros, with the nearest pole; the table (peaksreport.h). */
static int run_peaks(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_grid g = cli_auto_grid(o);
    tf_zpk *z = NULL;
    tf_peaks_set *s = NULL;
    int rc;

    if (j->drive != NULL)
        return cli_drive_peaks(o, j, fp, err);
    /* A large model's peaks by the sparse solve, which needs no zeros; a
     * small one's grid from roots the refinement may leave rough (the
     * peaks are then given without their nearest poles). */
    if (j->model->n_mass >= TF_PEAKS_SPARSE_MIN)
        rc = tf_peaks_search_sparse(j->model, j->out, j->p, j->ss, o->quantity, &g, j->names, &s,
                                    err);
    else if ((rc = tf_zpk_build_rough(j->ss, TF_DISP, &z, err)) == TF_OK)
        rc = tf_peaks_search(j->ss, z, o->quantity, &g, j->names, &s, err);
    if (rc == TF_OK)
        rc = tf_peaksreport_write(fp, o->format, j->model, j->names, o->quantity, &g, s, err);
    tf_peaks_set_free(s);
    tf_zpk_free(z);
    return rc;
}

/* The coefficient forms of z and their self-check on the Bode grid
 * (--fmin, --fmax, --points), written by tfreport.c; stderr says how
 * well they reproduce the state-space response. */
static int run_coeffs(const struct opts *o, const struct job *j, const tf_zpk *z, FILE *fp,
                      char *err)
{
    size_t p = z->p, n = z->n, nf = o->grid.points, k, i;
    double **num = calloc(p, sizeof *num), *den = malloc((n + 1) * sizeof *den);
    double *maxrel = malloc(p * sizeof *maxrel), *f = malloc(nf * sizeof *f);
    double *w = malloc(nf * sizeof *w), worst = 0.0;
    int digits = o->digits ? o->digits : o->tf_style == TF_STYLE_MATLAB ? 17 : 4, rc = TF_OK;
    tf_tf_forms forms;

    if (!num || !den || !maxrel || !f || !w)
        rc = tf_status_set(err, TF_ENOMEM, "out of memory for %zu frequencies", nf);
    for (k = 0; k < p && rc == TF_OK; k++)
        if ((num[k] = malloc((z->n_zero[k] + 1) * sizeof **num)) == NULL)
            rc = tf_status_set(err, TF_ENOMEM, "out of memory");
    if (rc == TF_OK &&
        (rc = tf_freqresp_grid(o->grid.fmin_hz, o->grid.fmax_hz, nf, f, err)) == TF_OK)
        for (i = 0; i < nf; i++)
            w[i] = 2.0 * M_PI * f[i];
    if (rc == TF_OK && j->drive != NULL) {
        rc = prefixed(cli_drive_coeffs(o, j, z, w, nf, num, den, maxrel, err), "--tf", ": ", err);
    } else if (rc == TF_OK) {
        char what[TF_OUTLEN + 32];

        rc = prefixed(tf_poly_from_roots(z->pole, n, 1.0, den, err), "--tf: the denominator", ": ",
                      err);
        for (k = 0; k < p && rc == TF_OK; k++) {
            snprintf(what, sizeof what, "--tf: the numerator of '%s'", j->names[k]);
            rc = prefixed(tf_zpk_coeffs(z, k, num[k], den, err), what, ": ", err);
        }
        if (rc == TF_OK)
            rc = tf_zpk_coeff_error(j->ss, z, (const double *const *)num, den, w, nf, maxrel, err);
    }
    if (rc == TF_OK) {
        for (k = 0; k < p; k++)
            worst = fmax(worst, maxrel[k]);
        forms.num = (const double *const *)num;
        forms.den = den;
        forms.maxrel = maxrel;
        forms.nf = nf;
        rc = tf_tfreport_tf(fp, o->format, o->tf_style, digits, z, &forms, j->names,
                            j->model->source, err);
    }
    for (k = 0; num != NULL && k < p; k++)
        free(num[k]);
    free(num);
    free(den);
    free(maxrel);
    free(f);
    free(w);
    if (rc == TF_OK && worst > TF_COEFF_WARN)
        fprintf(stderr,
                "tfgen: warning: the coefficient form is ill-conditioned for this "
                "model (self-check error %.2g > %.0g); use --zpk\n",
                worst, TF_COEFF_WARN);
    else if (rc == TF_OK && (o->format == TF_FMT_TSV || o->format == TF_FMT_CSV))
        fprintf(stderr,
                "tfgen: note: self-check: the coefficient form reproduces the "
                "state-space response to %.2g\n",
                worst);
    return rc;
}

/* --poles, --zeros, --zpk and --tf: the factored and the coefficient forms. */
static int run_tf(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    const char *src = j->model->source;
    tf_zpk *z = NULL;
    int rc;

    /* A coefficient form beyond its limit is refused before the zeros,
     * which take seconds to minutes at that size. */
    if (o->report == R_TF &&
        (rc = tf_zpk_coeffs_allowed(src, j->model->n_mass,
                                    j->drive != NULL ? j->drive->hss->n : j->ss->n, err)) != TF_OK)
        return prefixed(rc, "--tf", ": ", err);
    /* A force's poles need no zeros (which can fail alone). */
    if (j->drive != NULL)
        rc = cli_drive_zpk(o, j, &z, err);
    else if (o->report == R_POLES)
        rc = tf_zpk_build_poles(j->ss, &z, err);
    else
        rc = tf_zpk_build(j->ss, o->quantity, &z, err);
    if (rc != TF_OK)
        return rc;
    if (o->report == R_POLES)
        rc = tf_tfreport_poles(fp, o->format, z, src, err);
    else if (o->report == R_ZEROS)
        rc = tf_tfreport_zeros(fp, o->format, z, j->names, src, err);
    else if (o->report == R_ZPK)
        rc = tf_tfreport_zpk(fp, o->format, z, j->names, src, err);
    else
        rc = run_coeffs(o, j, z, fp, err);
    tf_zpk_free(z);
    return rc;
}

/* --check-paper: -1 (exit status 1) when a printed coefficient differs. */
static int run_check_paper(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_paper_check *c = NULL;
    char summary[200];
    size_t differ;
    int rc;

    if (o->quantity != TF_DISP)
        return tf_status_set(err, TF_EINPUT,
                             "--check-paper: the paper prints displacement "
                             "transfer functions; drop --quantity");
    if ((rc = tf_paper_check_model(j->model, &c, err)) != TF_OK)
        return rc == TF_EINPUT ? prefixed(rc, "--check-paper", ": ", err) : rc;
    rc = tf_tfreport_check_paper(fp, o->format, j->model, c, summary, sizeof summary, err);
    differ = c->counts[TF_PAPER_DIFFER];
    tf_paper_check_free(c);
    if (rc != TF_OK)
        return rc;
    if (differ > 0) {
        fprintf(stderr, "tfgen: check-paper failed: %s (rows with status 'differ')\n", summary);
        return -1;
    }
    if (o->format == TF_FMT_TSV || o->format == TF_FMT_CSV)
        fprintf(stderr, "tfgen: %s\n", summary);
    return TF_OK;
}

/* Biodynamic response functions (response.h) of the model on the --fmin/--fmax
 * grid, the transmissibility to each selected output; --plot's figures
 * (studyplot.h) before the table (responsereport.h). */
static int run_response(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_response_kind kind[TF_RESP_KINDS];
    tf_response_set *s = NULL;
    int table = o->report == R_RESPONSE, trans = 0, rc;
    size_t nkind = 0;

    if ((rc = tf_response_parse_list(o->response, kind, &nkind, err)) != TF_OK)
        return prefixed(rc, cli_report_name(o->report), ": ", err);
    /* The outputs are the transmissibilities' targets, and only theirs: the
     * other functions are the input's, whatever the model's output line. */
    for (size_t k = 0; k < nkind; k++)
        trans |= kind[k] == TF_RESP_TRANSMISSIBILITY;
    for (size_t k = 0; trans && k < j->p; k++)
        if (j->outs[k].kind != TF_OUT_MASS)
            return tf_status_set(err, TF_EINPUT,
                                 "%s: output '%s': the transmissibility targets are masses",
                                 cli_report_name(o->report), j->names[k]);
    if ((rc = tf_response_tabulate(j->model, j->out, trans ? j->p : 0, kind, nkind, &o->grid, table,
                                   &s, err)) != TF_OK)
        return rc;
    /* Cells left empty below a double's range: the table's notes say so,
     * and standard error too, which a tsv or csv table has no room for. */
    for (size_t c = 0; table && c < s->nval; c++) {
        size_t i, n = 0;

        for (i = 0; i < s->nf; i++)
            n += isnan(creal(s->val[i * s->nval + c])) != 0;
        if (n > 0)
            fprintf(stderr, "tfgen: note: %s: %s\n", s->col[c].stem, s->why[c]);
    }
    if (table && o->plot_dir != NULL)
        rc = tf_studyplot_responses(o->plot_dir, j->model, s, err);
    if (rc == TF_OK)
        rc = table ? tf_responsereport_write(fp, o->format, j->model, &o->grid, s, err)
                   : tf_responsereport_peaks(fp, o->format, j->model, &o->grid, s, err);
    tf_response_set_free(s);
    return rc;
}

/* Peaks of the model beside those of the printed coefficients (printed.h),
 * the table (printedreport.h). */
static int run_paper_peaks(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_grid g = cli_auto_grid(o);
    tf_printed_cmp *c = NULL;
    tf_paper *pp = NULL;
    int rc;

    if ((rc = tf_paper_builtin(&pp, err)) == TF_OK &&
        (rc = tf_printed_compare(j->ss, pp, j->names, o->quantity, &g, &c, err)) == TF_OK)
        rc = tf_printedreport_write(fp, o->format, j->model, j->names, o->quantity, c, err);
    if (rc == TF_EINPUT)
        rc = prefixed(rc, "--paper-peaks", ": ", err);
    tf_printed_cmp_free(c);
    tf_paper_free(pp);
    return rc;
}

/* --modes: the undamped modes, or with --damped the damped modes (modes.h). */
static int run_modes(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_damped_mode *dm = NULL;
    tf_modes *md = NULL;
    size_t count = 0;
    int rc;

    if (j->drive != NULL)
        return cli_drive_modes(o, j, fp, err);
    if (o->damped) {
        if ((rc = tf_modes_damped(j->ss, &dm, &count, err)) == TF_OK)
            rc = tf_modesreport_damped(fp, o->format, j->model, j->ss, dm, count, err);
        free(dm);
        return rc;
    }
    if ((rc = tf_modes_build(j->model, j->ss, &md, err)) == TF_OK)
        rc = tf_modesreport_write(fp, o->format, j->model, md, err);
    tf_modes_free(md);
    return rc;
}

/* --impulse, --sine: the outputs at t = 0, dt, ..., tmax (timeresp.h),
 * written as they are computed (timereport.h). */
static int run_time(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_input in = o->sine;
    tf_timeresp *w = NULL;
    size_t ns;
    int rc;

    /* The weighted forms, and a step's figures: signal.c's exact path. */
    if (o->weighting != TF_WEIGHT_NONE || (o->report == R_STEP && o->plot_dir != NULL))
        return cli_run_signal(o, j, fp, err);
    if (j->drive != NULL)
        return cli_drive_time(o, j, fp, err);
    in.kind = o->report == R_SINE ? TF_INPUT_SINE : TF_INPUT_IMPULSE;
    if ((rc = tf_timeresp_samples(o->tmax, o->dt, &ns, err)) != TF_OK ||
        (rc = tf_timeresp_alloc(j->model, j->ss, &in, o->tmax, ns, &w, err)) != TF_OK)
        return rc;
    rc = tf_timereport_write(fp, o->format, j->model, j->ss, &in, w, o->tmax, ns,
                             o->quantity_all ? TF_TIME_ALL_QUANTITIES : 1u << o->quantity, err);
    tf_timeresp_free(w);
    return rc;
}

/* --sweep: the peaks of each output at every value of one parameter (sweep.h),
 * searched on the --fmin/--fmax grid; the figure (studyplot.h) before the
 * table (sweepreport.h). */
static int run_sweep(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    tf_sweep_opts so;
    tf_sweep_row *row = NULL;
    tf_sweep_skips sk;
    size_t nrow = 0;
    char noplot[TF_ERRLEN] = "";
    int rc;

    memset(&so, 0, sizeof so);
    if ((rc = tf_sweep_parse(o->sweep, &so.spec, err)) != TF_OK)
        return prefixed(rc, "--sweep", " ", err);
    so.quantity = o->quantity;
    so.grid = o->grid;
    so.weighting = o->weighting;
    if ((rc = cli_weighted_outputs(j, o->weighting, "--weighting: ", err)) != TF_OK)
        return rc;
    if ((rc = tf_sweep_run_noted(j->model, j->outs, j->p, &so, &row, &nrow, &sk, err)) != TF_OK)
        return prefixed(rc, "--sweep", " ", err); /* names the parameter and value */
    if (sk.dropped + sk.unevaluated > 0)
        fprintf(stderr,
                "tfgen: note: --sweep: %zu peaks left out and %zu frequencies without a gain; "
                "the first: %s\n",
                sk.dropped, sk.unevaluated, sk.first);
    if (o->plot_dir != NULL && (rc = tf_studyplot_sweep(o->plot_dir, j->model, j->names, j->p, &so,
                                                        row, nrow, err)) == TF_ENODATA) {
        /* An empty figure is not an error: the table says why there is none. */
        memcpy(noplot, err, sizeof noplot);
        rc = TF_OK;
    }
    if (rc == TF_OK)
        rc = tf_sweepreport_write(fp, o->format, j->model, j->names, j->p, &so, row, nrow,
                                  noplot[0] != '\0' ? noplot : NULL, err);
    free(row);
    return rc;
}

static int run_equations(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    char input[TF_NAMELEN + 32];

    if (j->drive == NULL || !j->drive->motion)
        return tf_equations_write(fp, j->model, o->eq_style, err);
    tf_model_input_name(j->model, input, sizeof input);
    return tf_equations_write_driven(fp, j->drive->held, j->drive->hdriven, input, o->eq_style,
                                     err);
}

typedef int (*runner)(const struct opts *o, struct job *j, FILE *fp, char *err);

/* The runner of each report, in enum report's order. */
static const runner runners[R_COUNT] = {
    [R_BODE] = run_bode,
    [R_POLES] = run_tf,
    [R_ZEROS] = run_tf,
    [R_ZPK] = run_tf,
    [R_TF] = run_tf,
    [R_CHECK_PAPER] = run_check_paper,
    [R_PEAKS] = run_peaks,
    [R_PAPER_PEAKS] = run_paper_peaks,
    [R_FIGURES] = cli_run_figures,
    [R_RESPONSE] = run_response,
    [R_RESPONSE_PEAKS] = run_response,
    [R_EQUATIONS] = run_equations,
    [R_SWEEP] = run_sweep,
    [R_MODES] = run_modes,
    [R_IMPULSE] = run_time,
    [R_SINE] = run_time,
    [R_STEP] = run_time,
    [R_SIGNAL] = cli_run_signal,
    [R_PSD] = cli_run_psd,
    [R_WEIGHTING_CURVE] = cli_run_weighting_curve,
};

int cli_run(const struct opts *o, struct job *j, FILE *fp, char *err)
{
    /* The paper printed the transfer functions of its force on the seat
     * to masses: the two reports that compare with them take only those. */
    if (j->drive != NULL && (o->report == R_CHECK_PAPER || o->report == R_PAPER_PEAKS))
        return tf_status_set(err, TF_EINPUT,
                             "%s: the paper prints the responses of a force to masses, not of "
                             "%s",
                             cli_report_name(o->report),
                             j->drive->motion ? "a motion input"
                                              : "rel:, link: or reaction outputs");
    return runners[o->report](o, j, fp, err);
}
