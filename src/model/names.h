/* names.h: an index of names (open addressing), for the parser's mass and link lookups. */
#ifndef TFGEN_MODEL_NAMES_H
#define TFGEN_MODEL_NAMES_H

#include <stddef.h>
#include <stdint.h>

/*
 * The table holds indices, not names: item i's name is the NUL-terminated
 * string at base + i * stride, in an array the caller owns and may move
 * (realloc) between calls, so every call is given the current base.  Slots
 * are linear-probed and keep each name's hash, so that growing (by
 * doubling, before the table is 3/4 full) never touches the names and a
 * probe compares a name only when its hash matches: a lookup costs O(1) on
 * average and building the table for n names O(n), 8 to 16 bytes a name.
 * Indices are below 2^32 - 1 (the model's limits are far below).
 */
typedef struct {
    uint32_t index; /* item + 1; 0 for an empty slot */
    uint32_t hash;
} tf_names_slot;

typedef struct {
    tf_names_slot *slot;
    size_t cap;   /* slots, a power of 2; 0 before the first add */
    size_t count; /* names in the table */
    size_t want;  /* slots the first add allocates */
} tf_names;

/* The 32-bit hash a name is filed under (its slot is the low bits); public
 * to the tests, which look for names that share it. */
uint32_t tf_names_hash(const char *s);

/* An empty table whose first add allocates room for expect names (at least
 * 16 slots).  A zeroed tf_names is an empty table too. */
void tf_names_init(tf_names *t, size_t expect);

/* Frees the slots; the table is empty again. */
void tf_names_free(tf_names *t);

/* Whether name is in the table; when it is, *index is its item. */
int tf_names_find(const tf_names *t, const char *base, size_t stride, const char *name,
                  size_t *index);

/* Adds item index (its name, not yet in the table, already at base + index *
 * stride).  TF_ENOMEM when the table cannot grow (it is then unchanged). */
int tf_names_add(tf_names *t, const char *base, size_t stride, size_t index);

#endif
