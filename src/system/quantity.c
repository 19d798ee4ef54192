/* quantity.c: one table of the quantities' names and units, for every report and figure. */
#include "tfgen/quantity.h"
#include "tfgen/status.h"

#include <string.h>

/* Indexed by tf_quantity: TF_DISP, TF_VEL, TF_ACC. */
static const struct {
    const char *name, *word, *unit, *per_force;
} quantities[] = {{"disp", "displacement", "m", "m/N"},
                  {"vel", "velocity", "m/s", "m/s/N"},
                  {"acc", "acceleration", "m/s^2", "m/s^2/N"}};

#define NQUANTITIES (sizeof quantities / sizeof quantities[0])

static size_t index_of(tf_quantity q)
{
    return (size_t)q < NQUANTITIES ? (size_t)q : 0;
}

const char *tf_quantity_name(tf_quantity q)
{
    return quantities[index_of(q)].name;
}

const char *tf_quantity_word(tf_quantity q)
{
    return quantities[index_of(q)].word;
}

const char *tf_quantity_unit(tf_quantity q)
{
    return quantities[index_of(q)].unit;
}

const char *tf_quantity_per_force(tf_quantity q)
{
    return quantities[index_of(q)].per_force;
}

int tf_quantity_parse(const char *name, tf_quantity *q)
{
    size_t i;

    for (i = 0; i < NQUANTITIES; i++)
        if (strcmp(name, quantities[i].name) == 0) {
            *q = (tf_quantity)i;
            return TF_OK;
        }
    return TF_EINPUT;
}
