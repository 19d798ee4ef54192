/* bigmem.c: large buffers on transparent huge pages. */
#include "tfgen/bigmem.h"

#include <stdlib.h>
#include <sys/mman.h>

#define HUGE_PAGE ((size_t)2 << 20)

void *tf_bigmem_alloc(size_t size)
{
    void *p = NULL;

    if (size < TF_BIGMEM_MIN)
        return malloc(size ? size : 1);
    if (posix_memalign(&p, HUGE_PAGE, size) != 0)
        return NULL;
#ifdef MADV_HUGEPAGE
    /* Whole huge pages only; a failure (no THP support) changes nothing. */
    (void)madvise(p, size & ~(HUGE_PAGE - 1), MADV_HUGEPAGE);
#endif
    return p;
}

void tf_bigmem_free(void *p)
{
    free(p);
}
