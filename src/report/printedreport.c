/* printedreport.c: the --paper-peaks table: the model's peaks beside the printed forms'. */
#include "tfgen/printedreport.h"
#include "tfgen/quantity.h"
#include "tfgen/status.h"

#include <math.h>
#include <string.h>

/* The notes: what is compared, on which grid, and each printed denominator's stability. */
static void notes(tf_table *t, const tf_model *m, const char *const *names, tf_quantity q,
                  const tf_printed_cmp *c)
{
    size_t k;

    tf_table_note(t,
                  "model %s against the transfer functions as the paper prints them "
                  "(data/paper-coefficients.tsv, 2.8e34 s + 5e34 included); %s gain",
                  m->source, tf_quantity_word(q));
    tf_table_note(t,
                  "%zu frequencies from %.6g to %.6g Hz; peaks refined to a root of d|H|/dw "
                  "for both forms; max_dev_db = max |printed - model| over the grid",
                  c->nw, c->wmin / (2.0 * M_PI), c->wmax / (2.0 * M_PI));
    for (k = 0; k < c->p; k++) {
        if (c->pt[k] == NULL) {
            tf_table_note(t, "output '%s': the paper prints no transfer function for it", names[k]);
            continue;
        }
        tf_table_note(t,
                      "output '%s' (Figure %d): printed denominator has %ld of %zu roots in "
                      "the closed right half plane (largest real part %.3g): %s",
                      names[k], c->figure[k], c->den_rhp[k], c->den_degree[k], c->den_max_re[k],
                      c->den_rhp[k] ? "UNSTABLE" : "stable");
    }
    tf_table_note(t, "the model's own double pole at s = 0 (the free-floating body) is exact and "
                     "not counted; the printed 2.8e34 s + 5e34 move it to a pair near 0");
}

/* The rows of output k: the model's peaks, then the printed form's (one
 * row with the peak cells missing for a form without a peak). */
static int output_rows(tf_table *t, const char *name, const tf_printed_cmp *c, size_t k)
{
    tf_cell cells[9];
    size_t src, i;
    int rc = TF_OK;

    memset(cells, 0, sizeof cells);
    for (src = 0; src < 2 && rc == TF_OK; src++) {
        size_t n = c->npeak[src][k] ? c->npeak[src][k] : 1;

        for (i = 0; i < n && rc == TF_OK; i++) {
            int none = c->npeak[src][k] == 0;

            cells[0].str = name;
            cells[1].str = src ? "printed" : "model";
            cells[2].null = cells[3].null = cells[4].null = none;
            if (!none) {
                cells[2].num = c->peak[src][k][i].omega / (2.0 * M_PI);
                cells[3].num = c->peak[src][k][i].mag_db;
                cells[4].num = c->peak[src][k][i].omega;
            }
            cells[5].null = cells[6].null = cells[7].null = cells[8].null = !src;
            cells[5].num = c->dev_db[k];
            cells[6].num = c->dev_w[k] / (2.0 * M_PI);
            cells[7].num = (double)c->den_rhp[k];
            cells[8].num = c->den_max_re[k];
            rc = tf_table_row(t, cells);
        }
    }
    return rc;
}

int tf_printedreport_write(FILE *fp, tf_format fmt, const tf_model *m, const char *const *names,
                           tf_quantity q, const tf_printed_cmp *c, char *err)
{
    static const tf_column cols[] = {
        {"output", TF_COL_STR},       {"source", TF_COL_STR},        {"f_hz", TF_COL_NUM},
        {"mag_db", TF_COL_NUM},       {"w_rad_s", TF_COL_NUM},       {"max_dev_db", TF_COL_NUM},
        {"max_dev_f_hz", TF_COL_NUM}, {"den_rhp_roots", TF_COL_NUM}, {"den_max_re", TF_COL_NUM}};
    tf_table *t = NULL;
    size_t k;
    int rc;

    if ((rc = tf_table_begin(fp, fmt, "paper-peaks", cols, sizeof cols / sizeof cols[0], &t,
                             err)) != TF_OK)
        return rc;
    notes(t, m, names, q, c);
    for (k = 0; k < c->p && rc == TF_OK; k++)
        if (c->pt[k] != NULL)
            rc = output_rows(t, names[k], c, k);
    return tf_table_close(t, rc, err);
}
