/* responsereport.h: the --response and --response-peaks tables. */
#ifndef TFGEN_RESPONSEREPORT_H
#define TFGEN_RESPONSEREPORT_H

#include <stdio.h>

#include "tfgen/bode.h"
#include "tfgen/model.h"
#include "tfgen/report.h"
#include "tfgen/response.h"

/*
 * The --response table of s (tf_response_tabulate of model m on grid g,
 * with values) on fp, which it does not own: column freq_hz (freq_rad_s
 * with g->rad), then per column <stem>_mag (in the kind's unit),
 * <stem>_phase_deg, <stem>_re, <stem>_im; the definitions and each
 * column's peaks are notes.
 */
int tf_responsereport_write(FILE *fp, tf_format fmt, const tf_model *m, const tf_grid *g,
                            const tf_response_set *s, char *err);

/*
 * The --response-peaks table of s (tf_response_tabulate without values):
 * one row per peak of every column, columns function, target (the
 * transmissibility's mass, else the force mass), f_hz, mag (kind's unit),
 * mag_db (re 1 unit), phase_deg (in (-180, 180]), w_rad_s.
 */
int tf_responsereport_peaks(FILE *fp, tf_format fmt, const tf_model *m, const tf_grid *g,
                            const tf_response_set *s, char *err);

#endif
