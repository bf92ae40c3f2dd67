/* particles.c -- allocation, compaction and reordering of the particle arrays. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "particles.h"
#include "xalloc.h"

/* The double fields of every particle, in one list so that copy loops cannot miss one. */
#define PARTICLE_DOUBLE_FIELDS(X)                                                                             \
    X(x) X(y) X(u) X(v) X(rho) X(m) X(p) X(vol) X(eta) X(gdot) X(grx) X(gry) X(sux) X(suy) X(lambda) X(fu) X(fv) X(frho)

/* The arrays in one block, each at its own offset within a page (xalloc_arrays: the
 * pair loops read up to 12 of them at one neighbour's index). */
#define N_DOUBLE_FIELDS 18
#define N_GHOST_FIELDS 7
#define PLUS1(f) +1
_Static_assert(0 PARTICLE_DOUBLE_FIELDS(PLUS1) == N_DOUBLE_FIELDS, "N_DOUBLE_FIELDS: the list has another length");
_Static_assert(N_DOUBLE_FIELDS + 1 + N_GHOST_FIELDS <= 64, "xalloc_arrays staggers 64 arrays");
#undef PLUS1

void particles_alloc(struct particles *pt, int n_ghost, int cap)
{
    memset(pt, 0, sizeof *pt);
    pt->n_ghost = n_ghost;
    pt->cap = cap;
    size_t elems[N_DOUBLE_FIELDS + 1 + N_GHOST_FIELDS];
    void *a[N_DOUBLE_FIELDS + 1 + N_GHOST_FIELDS];
    int k = 0;
    for (; k < N_DOUBLE_FIELDS + 1; k++) /* the fields and id */
        elems[k] = (size_t)cap;
    for (; k < N_DOUBLE_FIELDS + 1 + N_GHOST_FIELDS; k++)
        elems[k] = (size_t)n_ghost;
    pt->block = xalloc_arrays(k, elems, a);
    k = 0;
#define PLACE(f) pt->f = a[k++];
    PARTICLE_DOUBLE_FIELDS(PLACE)
#undef PLACE
    pt->id = a[k++];
    pt->ix = a[k++];
    pt->iy = a[k++];
    pt->nx = a[k++];
    pt->ny = a[k++];
    pt->dist = a[k++];
    pt->uw = a[k++];
    pt->vw = a[k++];
}

void particles_grow(struct particles *pt, int cap)
{
    if (cap <= pt->cap)
        return;
    struct particles np;
    particles_alloc(&np, pt->n_ghost, cap);
    const size_t n = (size_t)pt->n * sizeof(double), ng = (size_t)pt->n_ghost * sizeof(double);
#define COPY(f) memcpy(np.f, pt->f, n);
    PARTICLE_DOUBLE_FIELDS(COPY)
#undef COPY
    memcpy(np.id, pt->id, (size_t)pt->n * sizeof(int64_t));
#define COPYG(f) memcpy(np.f, pt->f, ng);
    COPYG(ix) COPYG(iy) COPYG(nx) COPYG(ny) COPYG(dist) COPYG(uw) COPYG(vw)
#undef COPYG
    np.n = pt->n;
    np.n_fluid = pt->n_fluid;
    particles_free(pt);
    *pt = np;
}

void particles_copy(struct particles *pt, int dst, int src)
{
#define COPY1(f) pt->f[dst] = pt->f[src];
    PARTICLE_DOUBLE_FIELDS(COPY1)
#undef COPY1
    pt->id[dst] = pt->id[src];
}

void particles_free(struct particles *pt)
{
    free(pt->block);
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
