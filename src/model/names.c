/* names.c: the parser's name index: FNV-1a hashes, linear probing, growth by doubling. */
#include "model/names.h"
#include "tfgen/status.h"

#include <stdlib.h>
#include <string.h>

/* FNV-1a, 64 bits folded to 32: cheap, and it spreads names that differ in
 * one digit ("m12" and "m13"), the common case in generated models, over
 * the slots.  The slot is taken from the low bits. */
uint32_t tf_names_hash(const char *s)
{
    uint64_t h = 14695981039346656037u;

    while (*s != '\0') {
        h ^= (unsigned char)*s++;
        h *= 1099511628211u;
    }
    return (uint32_t)(h ^ (h >> 32));
}

void tf_names_init(tf_names *t, size_t expect)
{
    t->slot = NULL;
    t->cap = 0;
    t->count = 0;
    t->want = 16;
    while (3 * t->want < 4 * expect)
        t->want *= 2;
}

void tf_names_free(tf_names *t)
{
    free(t->slot);
    t->slot = NULL;
    t->cap = 0;
    t->count = 0;
}

int tf_names_find(const tf_names *t, const char *base, size_t stride, const char *name,
                  size_t *index)
{
    uint32_t h = tf_names_hash(name);
    size_t mask, i;

    if (t->slot == NULL)
        return 0;
    mask = t->cap - 1;
    for (i = h & mask; t->slot[i].index != 0; i = (i + 1) & mask)
        if (t->slot[i].hash == h &&
            strcmp(base + (size_t)(t->slot[i].index - 1) * stride, name) == 0) {
            *index = (size_t)t->slot[i].index - 1;
            return 1;
        }
    return 0;
}

/* Puts slot v into s (cap slots, a power of 2), where it is known to be absent. */
static void place(tf_names_slot *s, size_t cap, tf_names_slot v)
{
    size_t mask = cap - 1, i = v.hash & mask;

    while (s[i].index != 0)
        i = (i + 1) & mask;
    s[i] = v;
}

int tf_names_add(tf_names *t, const char *base, size_t stride, size_t index)
{
    tf_names_slot v;

    if (t->slot == NULL || 4 * (t->count + 1) > 3 * t->cap) {
        /* First use, or 3/4 full: linear probing's expected probe grows as
         * 1 / (1 - load)^2 and stays short below that. */
        size_t ncap = t->slot != NULL ? 2 * t->cap : t->want >= 16 ? t->want : 16, i;
        tf_names_slot *ns = calloc(ncap, sizeof *ns);

        if (ns == NULL)
            return TF_ENOMEM;
        for (i = 0; i < t->cap; i++)
            if (t->slot[i].index != 0)
                place(ns, ncap, t->slot[i]);
        free(t->slot);
        t->slot = ns;
        t->cap = ncap;
    }
    v.index = (uint32_t)(index + 1);
    v.hash = tf_names_hash(base + index * stride);
    place(t->slot, t->cap, v);
    t->count++;
    return TF_OK;
}
