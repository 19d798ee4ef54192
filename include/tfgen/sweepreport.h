/* sweepreport.h: the --sweep table. */
#ifndef TFGEN_SWEEPREPORT_H
#define TFGEN_SWEEPREPORT_H

#include <stdio.h>

#include "tfgen/model.h"
#include "tfgen/report.h"
#include "tfgen/sweep.h"

/* Writes the rows of a sweep (tf_sweep_run of model m with o, outputs
 * named names[0..p)) to fp, which it does not own: columns value, output,
 * peak, f_hz, mag_db, w_rad_s; an output with no peak at any value gets a
 * note, and so does figure_note when not NULL (why no figure was drawn). */
int tf_sweepreport_write(FILE *fp, tf_format fmt, const tf_model *m, const char *const *names,
                         size_t p, const tf_sweep_opts *o, const tf_sweep_row *row, size_t nrow,
                         const char *figure_note, char *err);

#endif
