/* quantity.h: names and units of the measured quantities (displacement, velocity, acceleration). */
#ifndef TFGEN_QUANTITY_H
#define TFGEN_QUANTITY_H

/* Which derivative of the displacement an output reports: jw and -w^2 times it. */
typedef enum { TF_DISP, TF_VEL, TF_ACC } tf_quantity;

/* The short name, as column suffixes and the command line spell it:
 * "disp", "vel", "acc". */
const char *tf_quantity_name(tf_quantity q);

/* The word for sentences: "displacement", "velocity", "acceleration". */
const char *tf_quantity_word(tf_quantity q);

/* The SI unit of the motion: "m", "m/s", "m/s^2". */
const char *tf_quantity_unit(tf_quantity q);

/* The unit of a response per unit force: "m/N", "m/s/N", "m/s^2/N". */
const char *tf_quantity_per_force(tf_quantity q);

/* Sets *q from a short name (tf_quantity_name); TF_EINPUT otherwise. */
int tf_quantity_parse(const char *name, tf_quantity *q);

#endif
