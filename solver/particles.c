/* particles.c -- allocation, compaction and reordering of the particle arrays. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "particles.h"
#include "xalloc.h"

/* The double fields of every particle, in one list so that copy loops cannot miss one. */
#define PARTICLE_DOUBLE_FIELDS(X)                                                                             \
    X(x) X(y) X(u) X(v) X(rho) X(m) X(p) X(vol) X(eta) X(gdot) X(grx) X(gry) X(sux) X(suy) X(lambda) X(fu) X(fv) X(frho)

void particles_alloc(struct particles *pt, int n_ghost, int cap)
{
    memset(pt, 0, sizeof *pt);
    pt->n_ghost = n_ghost;
    pt->cap = cap;
#define ALLOC(f) pt->f = xcalloc((size_t)cap, sizeof(double));
    PARTICLE_DOUBLE_FIELDS(ALLOC)
#undef ALLOC
    pt->id = xcalloc((size_t)cap, sizeof(int64_t));
    pt->ix = xcalloc((size_t)n_ghost, sizeof(double));
    pt->iy = xcalloc((size_t)n_ghost, sizeof(double));
    pt->nx = xcalloc((size_t)n_ghost, sizeof(double));
    pt->ny = xcalloc((size_t)n_ghost, sizeof(double));
    pt->dist = xcalloc((size_t)n_ghost, sizeof(double));
    pt->uw = xcalloc((size_t)n_ghost, sizeof(double));
    pt->vw = xcalloc((size_t)n_ghost, sizeof(double));
}

void particles_free(struct particles *pt)
{
#define FREE(f) free(pt->f);
    PARTICLE_DOUBLE_FIELDS(FREE)
#undef FREE
    free(pt->id);
    free(pt->ix);
    free(pt->iy);
    free(pt->nx);
    free(pt->ny);
    free(pt->dist);
    free(pt->uw);
    free(pt->vw);
    memset(pt, 0, sizeof *pt);
}

void particles_compact(struct particles *pt, const unsigned char *keep)
{
    int g = pt->n_ghost, k = g;
    for (int i = g; i < pt->n; i++) {
        if (!keep[i - g])
            continue;
        if (k != i) {
#define MOVE(f) pt->f[k] = pt->f[i];
            PARTICLE_DOUBLE_FIELDS(MOVE)
#undef MOVE
            pt->id[k] = pt->id[i];
        }
        k++;
    }
    pt->n = k;
    pt->n_fluid = k - g;
}

void particles_permute(struct particles *pt, const int *perm)
{
    int g = pt->n_ghost, nf = pt->n_fluid;
    double *tmp = xcalloc((size_t)nf, sizeof(double));
#define PERM(f)                                                                                               \
    for (int k = 0; k < nf; k++)                                                                              \
        tmp[k] = pt->f[g + perm[k]];                                                                          \
    memcpy(pt->f + g, tmp, (size_t)nf * sizeof(double));
    PARTICLE_DOUBLE_FIELDS(PERM)
#undef PERM
    free(tmp);
    int64_t *tid = xcalloc((size_t)nf, sizeof(int64_t));
    for (int k = 0; k < nf; k++)
        tid[k] = pt->id[g + perm[k]];
    memcpy(pt->id + g, tid, (size_t)nf * sizeof(int64_t));
    free(tid);
}
