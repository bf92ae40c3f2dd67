/*
 * xalloc.h -- allocation that cannot fail quietly: on exhaustion the solver says so
 * and exits with status 1 (a runtime failure, run.c), since no step can go on
 * without its arrays. A size of 0 allocates 1 byte, so a NULL result always means
 * exhaustion.
 */
#ifndef DFSPH_XALLOC_H
#define DFSPH_XALLOC_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static inline void *xalloc_check(void *p, size_t n)
{
    if (!p) {
        fprintf(stderr, "dfsph: out of memory (%zu bytes)\n", n);
        exit(1);
    }
    return p;
}

static inline void *xmalloc(size_t n) { return xalloc_check(malloc(n ? n : 1), n); }
static inline void *xrealloc(void *p, size_t n) { return xalloc_check(realloc(p, n ? n : 1), n); }
static inline void *xcalloc(size_t n, size_t size)
{
    return xalloc_check(calloc(n ? n : 1, size ? size : 1), n * size);
}

/*
 * Several arrays of 8-byte elements in one zeroed block, array k starting at its own
 * offset within a 4 KiB page: 64 (5k mod 64) bytes past a page boundary.
 * Why: separate arrays above glibc's mmap threshold (128 KiB, ~16k particles) are
 * page-aligned, so element j of every array falls into one set of the 8-way L1 data
 * cache (4 KiB a way), and a loop reading more than 8 of them at one index (the rates
 * pass reads 9-12 per neighbour) evicts its own lines (the L1 misses, measured with
 * cachegrind before and after: docs/performance.md #23). Up to 64 arrays have
 * distinct offsets. out[k] gets
 * array k of elems[k] elements; free the returned block with free().
 */
#define XALLOC_PAGE 4096
#define XALLOC_LINE 64
static inline size_t xalloc_slot_bytes(size_t elems) /* whole pages, and one for the offset */
{
    return ((elems ? elems : 1) * 8 + XALLOC_PAGE - 1) / XALLOC_PAGE * XALLOC_PAGE + XALLOC_PAGE;
}
static inline void *xalloc_arrays(int count, const size_t *elems, void **out)
{
    size_t total = 0;
    for (int k = 0; k < count; k++)
        total += xalloc_slot_bytes(elems[k]);
    char *block = xalloc_check(aligned_alloc(XALLOC_PAGE, total), total);
    memset(block, 0, total);
    size_t at = 0;
    for (int k = 0; k < count; k++) {
        out[k] = block + at + (size_t)(5 * k % (XALLOC_PAGE / XALLOC_LINE)) * XALLOC_LINE;
        at += xalloc_slot_bytes(elems[k]);
    }
    return block;
}

#endif
