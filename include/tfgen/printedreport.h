/* printedreport.h: the --paper-peaks table. */
#ifndef TFGEN_PRINTEDREPORT_H
#define TFGEN_PRINTEDREPORT_H

#include <stdio.h>

#include "tfgen/model.h"
#include "tfgen/printed.h"
#include "tfgen/report.h"

/*
 * Writes the --paper-peaks table of the comparison c (tf_printed_compare
 * of model m's outputs, named names[k], for quantity q) to fp, which it
 * does not own: per output the paper prints, the rows of the model (source
 * "model") and of the printed form ("printed"); columns output, source,
 * f_hz, mag_db, w_rad_s, max_dev_db, max_dev_f_hz (on printed rows),
 * den_rhp_roots and den_max_re.  A source without a peak gets a row with
 * f_hz and mag_db missing.
 */
int tf_printedreport_write(FILE *fp, tf_format fmt, const tf_model *m, const char *const *names,
                           tf_quantity q, const tf_printed_cmp *c, char *err);

#endif
