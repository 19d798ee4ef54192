/* timereport.c: the --impulse and --sine tables, written sample by sample from a time response. */
#include "tfgen/timereport.h"
#include "tfgen/quantity.h"
#include "tfgen/status.h"

#include <stdio.h>
#include <stdlib.h>

/* The notes: the input and the samples (numbers as written: the shortest
 * decimals of the doubles), the rigid-body drift. */
static void notes(tf_table *tab, const tf_model *m, const tf_ss *ss, const tf_input *in,
                  double tmax, size_t ns)
{
    char end[32], step[32], amp[32], hz[32];

    tf_report_shortest(amp, sizeof amp, in->amp);
    tf_report_shortest(hz, sizeof hz, in->freq_hz);
    if (in->kind == TF_INPUT_SINE)
        tf_table_note(tab,
                      "model %s: response from rest to the force %s sin(2 pi %s t) N "
                      "at '%s'; m, m/s, m/s^2",
                      m->source, amp, hz, m->mass[ss->force].name);
    else
        tf_table_note(tab,
                      "model %s: response to a unit impulse (1 N s) at '%s' at t = 0; "
                      "m, m/s, m/s^2 per N s; t = 0 holds the limits t -> 0+",
                      m->source, m->mass[ss->force].name);
    /* The ends and the step as written: the shortest decimals of the doubles. */
    tf_report_shortest(end, sizeof end, tmax);
    tf_report_shortest(step, sizeof step, tmax / (double)(ns - 1));
    tf_table_note(tab,
                  "%zu samples t = 0 to %s s in steps of %s s, exact at the samples "
                  "(matrix exponential, no integrator)",
                  ns, end, step);
    if (ss->n_floating > 0 && in->kind == TF_INPUT_IMPULSE)
        tf_table_note(tab, "the body floats (no link to ground): its displacement drifts "
                           "linearly, t / M_total, after the impulse");
    else if (ss->n_floating > 0)
        tf_table_note(tab, "the body floats (no link to ground): its displacement carries a "
                           "steady drift from the start of the sine");
}

int tf_timereport_write(FILE *fp, tf_format fmt, const tf_model *m, const tf_ss *ss,
                        const tf_input *in, tf_timeresp *w, double tmax, size_t ns, unsigned qmask,
                        char *err)
{
    size_t p = ss->p, nq = 0, ncol, i, k, c;
    unsigned q;
    tf_column *cols = NULL;
    tf_cell *cells = NULL;
    char(*names)[TF_NAMELEN + 8] = NULL;
    double *y = malloc(3 * p * sizeof *y), t, u;
    tf_table *tab = NULL;
    int rc;

    for (q = 0; q < 3; q++)
        if (qmask & (1u << q))
            nq++;
    ncol = 1 + p * nq;
    cols = malloc(ncol * sizeof *cols);
    cells = calloc(ncol, sizeof *cells);
    names = malloc(ncol * sizeof *names);
    if (y == NULL || cols == NULL || cells == NULL || names == NULL) {
        rc = tf_status_set(err, TF_ENOMEM, "out of memory");
        goto done;
    }
    if (nq == 0) {
        rc = tf_status_set(err, TF_EINPUT, "no quantity selected");
        goto done;
    }
    cols[0].name = "t_s";
    cols[0].type = TF_COL_NUM;
    for (i = 0, c = 1; i < p; i++)
        for (q = 0; q < 3; q++)
            if (qmask & (1u << q)) {
                snprintf(names[c], sizeof names[c], "%s_%s", m->mass[ss->output[i]].name,
                         tf_quantity_name((tf_quantity)q));
                cols[c].name = names[c];
                cols[c].type = TF_COL_NUM;
                c++;
            }
    rc = tf_table_begin(fp, fmt, in->kind == TF_INPUT_SINE ? "sine" : "impulse", cols, ncol, &tab,
                        err);
    if (rc != TF_OK)
        goto done;
    notes(tab, m, ss, in, tmax, ns);
    for (k = 0; k < ns; k++) {
        if ((rc = tf_timeresp_next(w, &t, &u, y, err)) != TF_OK)
            break;
        cells[0].num = t;
        for (i = 0, c = 1; i < p; i++)
            for (q = 0; q < 3; q++)
                if (qmask & (1u << q))
                    cells[c++].num = y[3 * i + q];
        if ((rc = tf_table_row(tab, cells)) != TF_OK) {
            rc = tf_status_set(err, TF_EIO, "write error");
            break;
        }
    }
    if (rc != TF_OK)
        tf_table_end(tab, NULL);
    else
        rc = tf_table_end(tab, err);
done:
    free(y);
    free(cols);
    free(cells);
    free(names);
    return rc;
}
