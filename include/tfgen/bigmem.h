/* bigmem.h: buffers of many megabytes, backed by huge pages where the kernel offers them. */
#ifndef TFGEN_BIGMEM_H
#define TFGEN_BIGMEM_H

#include <stddef.h>

/* Buffers at least this large are aligned to and advised onto huge pages. */
#define TF_BIGMEM_MIN ((size_t)4 << 20)

/*
 * Allocates size bytes (uninitialised) like malloc, for the long arrays of
 * a sweep (10^6 frequencies x 7 columns are 56 MB).  The first write to a
 * page costs a page fault; on virtual machines a 4 KiB fault can cost
 * 10-20 us, which for 56 MB is more than the whole evaluation.  Buffers of
 * TF_BIGMEM_MIN bytes or more are therefore aligned to 2 MiB and advised
 * (madvise MADV_HUGEPAGE) onto transparent huge pages: one fault per 2 MiB.
 * The advice is only a hint; without it the buffer is ordinary memory.
 * Returns NULL when out of memory; the caller frees with tf_bigmem_free.
 */
void *tf_bigmem_alloc(size_t size);

/* Frees a buffer from tf_bigmem_alloc; NULL is a no-op. */
void tf_bigmem_free(void *p);

#endif
