/* responsereport.c: the --response and --response-peaks tables of the biodynamic functions. */
#include "tfgen/responsereport.h"
#include "tfgen/status.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The definitions for a motion input: the support's acceleration a and
 * velocity v, the reaction R it passes into the body. */
static void note_motion(tf_table *t, const tf_model *m, const tf_response_set *s)
{
    char input[TF_NAMELEN + 32];
    size_t c;

    tf_model_input_name(m, input, sizeof input);
    tf_table_note(t,
                  "model %s; input: %s, acceleration a (m/s^2), velocity v; R: the force the "
                  "driven links pass into the body; a_j: acceleration of mass j",
                  m->source, input);
    for (c = 0; c < s->nval; c++) {
        if (c > 0 && s->col[c].kind == s->col[c - 1].kind)
            continue;
        if (s->col[c].kind == TF_RESP_APPARENT_MASS)
            tf_table_note(t, "apparent_mass = R / a (kg)");
        else if (s->col[c].kind == TF_RESP_IMPEDANCE)
            tf_table_note(t, "impedance = R / v (N s/m)");
        else if (s->col[c].kind == TF_RESP_TRANSMISSIBILITY)
            tf_table_note(t, "transmissibility_<mass> = a_<mass> / a (dimensionless)");
    }
}

/* What each function of the set is, one note each. */
static void note_definitions(tf_table *t, const tf_model *m, const tf_response_set *s)
{
    const char *fm;
    size_t c;

    if (m->input == TF_INPUT_MOTION) {
        note_motion(t, m, s);
        return;
    }
    fm = m->mass[m->force].name;
    tf_table_note(t, "model %s; force F at '%s'; a_j, v_j: acceleration and velocity of mass j",
                  m->source, fm);
    for (c = 0; c < s->nval; c++) {
        if (c > 0 && s->col[c].kind == s->col[c - 1].kind)
            continue; /* one note for every target of a transmissibility */
        switch (s->col[c].kind) {
        case TF_RESP_APPARENT_MASS:
            tf_table_note(t, "apparent_mass = F / a_%s (kg)", fm);
            break;
        case TF_RESP_BODY_APPARENT_MASS:
            tf_table_note(t,
                          "body_apparent_mass = (force through the links of '%s' into the "
                          "body) / a_%s (kg)",
                          fm, fm);
            break;
        case TF_RESP_IMPEDANCE:
            tf_table_note(t, "impedance = F / v_%s (N s/m)", fm);
            break;
        case TF_RESP_TRANSMISSIBILITY:
            tf_table_note(t, "transmissibility_<mass> = a_<mass> / a_%s (dimensionless)", fm);
            break;
        }
    }
}

/* The peak notes of the --response table, a column at a time. */
static void note_peaks(tf_table *t, const tf_response_set *s)
{
    size_t c, q;

    for (c = 0; c < s->nval; c++) {
        const tf_response_col *vc = &s->col[c];
        int dimensionless = vc->kind == TF_RESP_TRANSMISSIBILITY;

        if (s->why[c][0] != '\0')
            tf_table_note(t, "%s: %s", vc->stem, s->why[c]);
        else if (s->npeak[c] == 0)
            tf_table_note(t, "%s: %s", vc->stem,
                          s->nf >= 2 ? "no peak in range" : "no peak search on one frequency");
        for (q = 0; q < s->npeak[c]; q++)
            tf_table_note(t, "%s: peak at %.6g Hz, |value| %.6g%s%s", vc->stem,
                          s->peak[c][q].omega / (2.0 * M_PI),
                          pow(10.0, s->peak[c][q].mag_db / 20.0), dimensionless ? "" : " ",
                          dimensionless ? "" : tf_response_unit(vc->kind));
    }
}

/* The columns of the --response table: the frequency, then mag, phase,
 * re and im of every value; names (ncol entries) hold the strings. */
static void table_columns(const tf_response_set *s, int rad, tf_column *cols,
                          char (*names)[TF_NAMELEN + 48])
{
    static const char *const suffix[4] = {"mag", "phase_deg", "re", "im"};
    size_t c, k;

    cols[0].name = rad ? "freq_rad_s" : "freq_hz";
    cols[0].type = TF_COL_NUM;
    for (c = 0; c < s->nval; c++)
        for (k = 0; k < 4; k++) {
            snprintf(names[1 + 4 * c + k], sizeof names[0], "%s_%s", s->col[c].stem, suffix[k]);
            cols[1 + 4 * c + k].name = names[1 + 4 * c + k];
            cols[1 + 4 * c + k].type = TF_COL_NUM;
        }
}

int tf_responsereport_write(FILE *fp, tf_format fmt, const tf_model *m, const tf_grid *g,
                            const tf_response_set *s, char *err)
{
    size_t ncol = 1 + 4 * s->nval, i, c;
    tf_column *cols = malloc(ncol * sizeof *cols);
    tf_cell *cells = calloc(ncol, sizeof *cells);
    char(*names)[TF_NAMELEN + 48] = malloc(ncol * sizeof *names);
    tf_table *t = NULL;
    int rc;

    if (!cols || !cells || !names) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    table_columns(s, g->rad, cols, names);
    if ((rc = tf_table_begin(fp, fmt, "response", cols, ncol, &t, err)) != TF_OK)
        goto done;
    note_definitions(t, m, s);
    if (s->nf == 1) /* the grid is fmax alone */
        tf_table_note(t, "1 frequency at %g Hz; mag = |value| in the unit above, phase in degrees",
                      g->fmax_hz);
    else
        tf_table_note(t,
                      "%zu frequencies from %g Hz to %g Hz, log-spaced; mag = |value| in the "
                      "unit above, phase in degrees (unwrapped from the lowest frequency)",
                      s->nf, g->fmin_hz, g->fmax_hz);
    note_peaks(t, s);
    for (i = 0; i < s->nf && rc == TF_OK; i++) {
        cells[0].num = g->rad ? s->w[i] : s->f[i];
        for (c = 0; c < s->nval; c++) {
            double complex v = s->val[i * s->nval + c];

            cells[1 + 4 * c].num = cabs(v);
            cells[2 + 4 * c].num = s->phase[i * s->nval + c];
            cells[3 + 4 * c].num = creal(v);
            cells[4 + 4 * c].num = cimag(v);
        }
        rc = tf_table_row(t, cells);
    }
    rc = tf_table_close(t, rc, err);
done:
    free(cols);
    free(cells);
    free(names);
    return rc;
}

int tf_responsereport_peaks(FILE *fp, tf_format fmt, const tf_model *m, const tf_grid *g,
                            const tf_response_set *s, char *err)
{
    static const tf_column cols[] = {{"function", TF_COL_STR}, {"target", TF_COL_STR},
                                     {"f_hz", TF_COL_NUM},     {"mag", TF_COL_NUM},
                                     {"mag_db", TF_COL_NUM},   {"phase_deg", TF_COL_NUM},
                                     {"w_rad_s", TF_COL_NUM}};
    tf_cell cells[7];
    tf_table *t = NULL;
    size_t c, q;
    int rc;

    memset(cells, 0, sizeof cells);
    if ((rc = tf_table_begin(fp, fmt, "response-peaks", cols, sizeof cols / sizeof cols[0], &t,
                             err)) != TF_OK)
        return rc;
    note_definitions(t, m, s);
    tf_table_note(t,
                  "searched %g Hz to %g Hz on %zu log-spaced frequencies plus detail around "
                  "the zeros of the driving-point response, refined to a root of d|value|/dw",
                  g->fmin_hz, g->fmax_hz, g->points);
    for (c = 0; c < s->nval; c++)
        if (s->why[c][0] != '\0')
            tf_table_note(t, "%s: %s", s->col[c].stem, s->why[c]);
        else if (s->npeak[c] == 0)
            tf_table_note(t, "%s: no peak in range", s->col[c].stem);
    for (c = 0; c < s->nval && rc == TF_OK; c++)
        for (q = 0; q < s->npeak[c] && rc == TF_OK; q++) {
            double complex v = s->peak_val[c][q];

            cells[0].str = tf_response_name(s->col[c].kind);
            cells[1].str = s->col[c].target;
            cells[2].num = s->peak[c][q].omega / (2.0 * M_PI);
            cells[3].num = cabs(v);
            cells[4].num = s->peak[c][q].mag_db;
            cells[5].num = carg(v) * (180.0 / M_PI);
            cells[6].num = s->peak[c][q].omega;
            rc = tf_table_row(t, cells);
        }
    return tf_table_close(t, rc, err);
}
