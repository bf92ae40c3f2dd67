/*
 * particles.h -- the particle arrays (struct of arrays).
 *
 * Struct of arrays, because the pair loops stream one or two fields of many
 * neighbours at a time and the compiler can vectorise the per-particle loops. The
 * arrays share one allocation, each at its own offset within a page, so that the
 * fields of one neighbour do not compete for one L1 set (xalloc_arrays, xalloc.h).
 *
 * Index space: ghosts first, [0, n_ghost); fluid after, [n_ghost, n). Ghosts never
 * move and are never removed, so removing fluid particles at the outflow does not
 * shift any ghost index.
 *
 * Fields the pair loops read (all particles):
 *   x, y      position, m (double: creeping flow at mm/s would be lost in float at 1 m)
 *   u, v      velocity, m/s
 *   rho       density, kg/m^3
 *   m         mass, kg/m (rho0 dx^2)
 *   p         pressure, Pa            (derived: equation of state, or MLS for ghosts)
 *   vol       m/rho, m^2              (derived)
 *   eta       apparent viscosity, Pa s (derived: rheology of the shear rate)
 *   gdot      shear rate sqrt(2 S:S), 1/s (derived)
 *   grx, gry  renormalised density gradient <grad rho>^L, kg/m^4 (derived)
 *   sux, suy  shifting velocity delta-u, m/s (derived; 0 for ghosts)
 *   lambda    smallest eigenvalue of B = L^-1 (free-surface indicator; derived)
 * Ghost geometry (index g < n_ghost):
 *   ix, iy    interpolation point I (mirror of the ghost inside the fluid), m
 *   nx, ny    unit vector from I to the ghost; dist = |G - I|, m
 *   uw, vw    the ghost's velocity in the viscous stress (no-slip mirror); the
 *             ghost's u, v (impermeable, free-slip mirror) serve all other terms
 *   fu, fv    the leapfrog integrator's acceleration from the last evaluation, m/s^2,
 *   frho      and its density rate less the velocity divergence, kg/m^3/s: carried
 *             from one step to the next (integrator.h), so they live here, where
 *             sorting and the outflow's compaction move them with their particle
 * Bookkeeping:
 *   id        stable particle id (output, ParaView)
 * Other integrator state (x, y, u, v, rho of the fluid at the start of a step, stage
 * sums) lives in the integrator's work arrays, not here: nothing sorts it between steps.
 */
#ifndef DFSPH_PARTICLES_H
#define DFSPH_PARTICLES_H

#include <stdint.h>

enum particle_kind { KIND_FLUID = 0, KIND_GHOST = 1 };

struct particles {
    int n_ghost, n_fluid, n, cap;
    double *x, *y, *u, *v, *rho, *m;
    double *p, *vol, *eta, *gdot, *grx, *gry, *sux, *suy, *lambda;
    double *fu, *fv, *frho; /* leapfrog_rkl2's carried rates (integrator.h); unused otherwise */
    double *ix, *iy, *nx, *ny, *dist, *uw, *vw; /* size n_ghost */
    int64_t *id;
    void *block; /* the one allocation all the arrays live in (xalloc_arrays: why) */
};

void particles_alloc(struct particles *pt, int n_ghost, int cap);
void particles_free(struct particles *pt);

/* Room for cap particles, the contents kept (a no-op if there is room already). */
void particles_grow(struct particles *pt, int cap);

/* Every field of particle src into particle dst (fluid particles: ghost geometry is not copied). */
void particles_copy(struct particles *pt, int dst, int src);

/* Keep only fluid particles with keep[i - n_ghost] != 0, in their order. */
void particles_compact(struct particles *pt, const unsigned char *keep);

/* Reorder the fluid particles by the permutation perm (perm[k] = old fluid index
 * of the new fluid index k, both counted from 0). */
void particles_permute(struct particles *pt, const int *perm);

#endif
