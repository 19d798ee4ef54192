/* timereport.h: the --impulse and --sine tables. */
#ifndef TFGEN_TIMEREPORT_H
#define TFGEN_TIMEREPORT_H

#include <stdio.h>

#include "tfgen/model.h"
#include "tfgen/report.h"
#include "tfgen/ss.h"
#include "tfgen/timeresp.h"

/*
 * Writes the ns samples from 0 to tmax of the response w (tf_timeresp_alloc
 * for ss and in, not yet stepped) to fp, which it does not own: columns
 * t_s, then for each output of ss (names from m) and each quantity in
 * qmask, in the order disp, vel, acc: <out>_disp, <out>_vel, <out>_acc.
 * The samples are taken from w one row at a time (tf_timeresp_next), so
 * that 10^7 of them need no table in memory.
 */
int tf_timereport_write(FILE *fp, tf_format fmt, const tf_model *m, const tf_ss *ss,
                        const tf_input *in, tf_timeresp *w, double tmax, size_t ns, unsigned qmask,
                        char *err);

#endif
