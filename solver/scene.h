/*
 * scene.h -- particles of a scene at t = 0, from the boxes of the config.
 *
 * Fluid: the points ((i + 1/2) dx, (j + 1/2) dx) of the global lattice that lie
 * inside a fluid block, at rest (or at the block's u0, v0), with hydrostatic
 * pressure along the bed normal (model.md §1) or p0. Hydrostatic means the
 * equilibrium of the weakly compressible fluid, dP/dy = -rho(P) |g_y|, i.e.
 * rho = rho0 exp(|g_y| (y1 - y) / cs^2), which differs from rho0 |g_y| (y1 - y) by
 * O(P/(rho0 cs^2)) ~ 1e-3; and the mass is m = rho dx^2, so that every volume is
 * dx^2 at t = 0. With m = rho0 dx^2 and P = rho0 g (H - y) the lattice is not the
 * discrete equilibrium: the hydrostatic tank then starts with a force imbalance that
 * rings for seconds (docs/validation.md, "Design choices measured on the tank").
 * The total mass differs from
 * rho0 x area by the same ~1e-3.
 *
 * Ghosts (model.md §3.8): the lattice points inside a solid whose distance to the
 * exposed surface (the parts of the solids' faces that border the fluid region) is
 * below the kernel support 2h. Each ghost G gets its interpolation point
 * I = 2 P - G, with P the nearest point of the exposed surface: the mirror image
 * across a face, or across the corner point in a concave corner (e.g. bed and back
 * wall), where P is the corner. n = (G - I)/|G - I| points from the fluid into the
 * solid; d = |G - I|. Ghosts sit on the lattice: their volume is dx^2 for good.
 */
#ifndef DFSPH_SCENE_H
#define DFSPH_SCENE_H

#include <stddef.h>

struct sim;

/* Fill s->pt from s->par; needs s->grid (ghosts are stored in cell order). 0 or -1. */
int scene_build(struct sim *s, char *msg, size_t n);

/* Is the point strictly inside an enabled solid, deeper than `depth`? */
int scene_inside_solid(const struct sim *s, double x, double y, double depth);

#endif
