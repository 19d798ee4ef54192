/* modesreport.c: the --modes tables: undamped mode shapes and the damped modes. */
#include "tfgen/modesreport.h"
#include "tfgen/status.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int tf_modesreport_write(FILE *fp, tf_format fmt, const tf_model *m, const tf_modes *md, char *err)
{
    size_t n = md->n, ncol = 3 + n, i, j;
    tf_column *cols = malloc(ncol * sizeof *cols);
    tf_cell *cells = calloc(ncol, sizeof *cells);
    tf_table *t = NULL;
    char line[400];
    int rc;

    if (cols == NULL || cells == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    cols[0].name = "mode";
    cols[0].type = TF_COL_INT;
    cols[1].name = "f_hz";
    cols[2].name = "wn_rad_s";
    cols[1].type = cols[2].type = TF_COL_NUM;
    for (i = 0; i < n; i++) {
        cols[3 + i].name = m->mass[i].name;
        cols[3 + i].type = TF_COL_NUM;
    }
    if ((rc = tf_table_begin(fp, fmt, "modes", cols, ncol, &t, err)) != TF_OK)
        goto done;
    tf_table_note(t, "model %s: undamped modes of K phi = w^2 M phi (dsygv), ascending", m->source);
    tf_table_note(t, "shapes scaled to max |phi_i| = 1, largest component positive; divide by "
                     "sqrt(modal mass) for mass-normalised shapes");
    if (md->n_rigid > 0)
        tf_table_note(t,
                      "modes 1-%zu: rigid-body modes (exactly 0 Hz), one per part with no "
                      "spring to ground; shape 1 on the part's masses",
                      md->n_rigid);
    line[0] = '\0';
    for (j = 0; j < n; j++) {
        size_t len = strlen(line);

        if (len + 32 >= sizeof line) {
            tf_table_note(t, "modal masses phi' M phi (kg): %s", line);
            line[0] = '\0';
            len = 0;
        }
        snprintf(line + len, sizeof line - len, "%s%zu: %.6g", len ? ", " : "", j + 1,
                 md->modal_mass[j]);
    }
    if (line[0] != '\0')
        tf_table_note(t, "modal masses phi' M phi (kg): %s", line);
    for (j = 0; j < n && rc == TF_OK; j++) {
        cells[0].i = (long)(j + 1);
        cells[1].num = md->wn[j] / (2.0 * M_PI);
        cells[2].num = md->wn[j];
        for (i = 0; i < n; i++)
            cells[3 + i].num = md->shape[i + j * n];
        rc = tf_table_row(t, cells);
    }
    rc = tf_table_close(t, rc, err);
done:
    free(cols);
    free(cells);
    return rc;
}

int tf_modesreport_damped(FILE *fp, tf_format fmt, const tf_model *m, const tf_ss *ss,
                          const tf_damped_mode *dm, size_t count, char *err)
{
    static const tf_column cols[] = {{"mode", TF_COL_INT},     {"f_hz", TF_COL_NUM},
                                     {"wn_rad_s", TF_COL_NUM}, {"zeta", TF_COL_NUM},
                                     {"fd_hz", TF_COL_NUM},    {"wd_rad_s", TF_COL_NUM}};
    tf_cell cells[6];
    tf_table *t = NULL;
    size_t j;
    int rc;

    memset(cells, 0, sizeof cells);
    if ((rc = tf_table_begin(fp, fmt, "damped modes", cols, 6, &t, err)) != TF_OK)
        return rc;
    tf_table_note(t,
                  "model %s: damped modes from the poles of the state matrix: one row per "
                  "conjugate pair or real pole",
                  m->source);
    tf_table_note(t, "f_hz = |p| / 2 pi, zeta = -Re p / |p|, fd_hz = Im p / 2 pi; a real pole "
                     "(overdamped motion) has zeta 1 and fd 0");
    if (ss->n_zero_poles > ss->n_floating)
        tf_table_note(t,
                      "modes 1-%zu: rigid-body modes (poles exactly 0 by the link graph), "
                      "zeta undefined",
                      ss->n_zero_poles - ss->n_floating);
    for (j = 0; j < count && rc == TF_OK; j++) {
        cells[0].i = (long)(j + 1);
        cells[1].num = dm[j].wn / (2.0 * M_PI);
        cells[2].num = dm[j].wn;
        cells[3].num = dm[j].zeta;
        cells[4].num = dm[j].wd / (2.0 * M_PI);
        cells[5].num = dm[j].wd;
        rc = tf_table_row(t, cells);
    }
    return tf_table_close(t, rc, err);
}
