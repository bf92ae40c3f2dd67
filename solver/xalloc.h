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

#endif
