/* peaksreport.c: the --peaks table: every output's resonance peaks with the nearest pole. */
#include "tfgen/peaksreport.h"
#include "tfgen/quantity.h"
#include "tfgen/status.h"

#include <complex.h>
#include <math.h>
#include <string.h>

/* How the range was chosen, for the note. */
static const char *range_origin(const tf_grid *g, const tf_peaks_set *s)
{
    if (g->fmin_hz > 0.0 && g->fmax_hz > 0.0)
        return "--fmin/--fmax";
    if (g->fmin_hz > 0.0 || g->fmax_hz > 0.0)
        return "partly automatic";
    return s->sparse ? "automatic: a decade beyond the poles"
                     : "automatic: a decade beyond the poles and zeros";
}

int tf_peaksreport_write(FILE *fp, tf_format fmt, const tf_model *m, const char *const *names,
                         tf_quantity q, const tf_grid *g, const tf_peaks_set *s, char *err)
{
    char what[TF_ERRLEN];

    snprintf(what, sizeof what, "model %s; force at '%s'; peaks of the %s gain in dB re 1 %s",
             m->source, m->mass[m->force].name, tf_quantity_word(q), tf_quantity_per_force(q));
    return tf_peaksreport_table(fp, fmt, what, names, g, s, err);
}

int tf_peaksreport_table(FILE *fp, tf_format fmt, const char *what, const char *const *names,
                         const tf_grid *g, const tf_peaks_set *s, char *err)
{
    static const tf_column cols[] = {{"output", TF_COL_STR},     {"f_hz", TF_COL_NUM},
                                     {"mag_db", TF_COL_NUM},     {"w_rad_s", TF_COL_NUM},
                                     {"pole_re", TF_COL_NUM},    {"pole_im", TF_COL_NUM},
                                     {"pole_fd_hz", TF_COL_NUM}, {"pole_zeta", TF_COL_NUM}};
    const size_t ncol = sizeof cols / sizeof cols[0];
    tf_table *t = NULL;
    tf_cell cells[8];
    size_t k, i;
    int rc;

    memset(cells, 0, sizeof cells);
    if ((rc = tf_table_begin(fp, fmt, "peaks", cols, ncol, &t, err)) != TF_OK)
        return rc;
    tf_table_note(t, "%s", what);
    tf_table_note(t,
                  "searched %.6g to %.6g Hz (%s) on %zu frequencies (%zu log-spaced plus "
                  "detail around the poles%s), refined to a root of d|H|/dw",
                  s->wmin / (2.0 * M_PI), s->wmax / (2.0 * M_PI), range_origin(g, s), s->nw,
                  s->points, s->sparse ? "" : " and zeros");
    if (s->sparse == 2)
        tf_table_note(t, "gain and slope by the held body's sparse second-order solve, in "
                         "absolute and support-relative coordinates: on the grid from one "
                         "factorisation each, unrefined, each peak's gain certified by its error "
                         "bound");
    else if (s->sparse)
        tf_table_note(t, "gain and slope by the sparse second-order solve: on the grid "
                         "from one solve each, each peak's gain certified by its error bound");
    if (s->rough[0] != '\0')
        tf_table_note(t,
                      "no nearest pole is given: the grid's poles and zeros keep the solvers' "
                      "values where %s",
                      s->rough);
    for (k = 0; k < s->p; k++) {
        const tf_peaks_skip *sk = s->skip != NULL ? &s->skip[k] : NULL;

        if (s->npeak[k] == 0 && (sk == NULL || sk->dropped == 0))
            tf_table_note(t, "output '%s': no local maximum of the gain in range", names[k]);
        if (sk == NULL)
            continue;
        if (sk->unevaluated > 0)
            tf_table_note(t,
                          "output '%s': the gain could not be evaluated at %zu of the "
                          "frequencies, from %.6g to %.6g Hz; no peak is searched next to them",
                          names[k], sk->unevaluated, sk->uneval_lo / (2.0 * M_PI),
                          sk->uneval_hi / (2.0 * M_PI));
        if (sk->dropped > 0)
            tf_table_note(t,
                          "output '%s': %zu peak%s left out, the first near %.6g Hz (%.5g dB "
                          "on the grid): %s",
                          names[k], sk->dropped, sk->dropped == 1 ? "" : "s",
                          sk->drop_omega / (2.0 * M_PI), sk->drop_db, sk->why);
    }
    for (k = 0; k < s->p && rc == TF_OK; k++) {
        for (i = 0; i < s->npeak[k] && rc == TF_OK; i++) {
            const tf_peak_pole *pp = &s->pole[k][i];

            cells[0].str = names[k];
            cells[1].num = s->peak[k][i].omega / (2.0 * M_PI);
            cells[2].num = s->peak[k][i].mag_db;
            cells[3].num = s->peak[k][i].omega;
            cells[4].null = cells[5].null = cells[6].null = cells[7].null = !pp->found;
            if (pp->found) {
                cells[4].num = creal(pp->pole);
                cells[5].num = cimag(pp->pole);
                cells[6].num = cimag(pp->pole) / (2.0 * M_PI);
                cells[7].num = pp->zeta;
            }
            rc = tf_table_row(t, cells);
        }
    }
    return tf_table_close(t, rc, err);
}
