/* modesreport.h: the --modes and --modes --damped tables. */
#ifndef TFGEN_MODESREPORT_H
#define TFGEN_MODESREPORT_H

#include <stdio.h>

#include "tfgen/model.h"
#include "tfgen/modes.h"
#include "tfgen/report.h"
#include "tfgen/ss.h"

/*
 * The --modes table on fp (not owned) of the modes md of model m: columns
 * mode (1-based), f_hz, wn_rad_s, then one column per mass (its name)
 * holding the shape; notes give the normalisation, the rigid-body modes
 * and the modal masses.
 */
int tf_modesreport_write(FILE *fp, tf_format fmt, const tf_model *m, const tf_modes *md, char *err);

/* The --modes --damped table of dm[0..count) (tf_modes_damped of ss):
 * columns mode, f_hz (wn / 2 pi), wn_rad_s, zeta (missing for a rigid-body
 * mode), fd_hz (wd / 2 pi), wd_rad_s. */
int tf_modesreport_damped(FILE *fp, tf_format fmt, const tf_model *m, const tf_ss *ss,
                          const tf_damped_mode *dm, size_t count, char *err);

#endif
