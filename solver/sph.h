/*
 * sph.h -- the delta-plus-SPH right-hand side (model.md §3.3-3.6).
 *
 * For fluid particle i, with j over its neighbours (fluid and ghost) within 2h,
 * grad_i W_ij = (r_i - r_j) F(r_ij) (kernel.h), V_j = m_j / rho_j:
 *
 * Pass 1, sph_gradients():
 *   B_i      = sum_j (r_j - r_i) (x) grad_i W_ij V_j,    L_i = B_i^-1           [-]
 *              (L_i = I where B_i is near-singular: smallest eigenvalue < 0.05)
 *   <grad rho>^L_i = L_i sum_j (rho_j - rho_i) grad_i W_ij V_j                  [kg/m^4]
 *   S_i      = sym( sum_j (u_j - u_i) (x) (L_i grad_i W_ij) V_j ),
 *   gdot_i   = sqrt(2 S_i : S_i),  eta_i = rheology(gdot_i, P_i)               [1/s, Pa s]
 *   lambda_i = smallest eigenvalue of B_i;  n_i = -L_i sum_j grad_i W_ij V_j / |.|
 *   du*_i    = -U_max 2h sum_j [1 + R (W_ij / W(dx))^n] grad_i W_ij V_j, |du*| <= U_max/2
 *   du_i     = (I - n n) du* (lambda <= fs_lambda_inner and du*.n >= 0), du* otherwise
 *              (shifting with free-surface treatment, Sun et al. 2017, in the band
 *              fs_lambda_surface..fs_lambda_inner; on the surface itself, lambda <
 *              fs_lambda_surface, as along the free surface in Lind et al. 2012, JCP 231,
 *              1499-1523: numerics.surface_shift = tangential, the default).
 *              numerics.surface_shift = zero: du_i = 0 for lambda < fs_lambda_surface, as
 *              model.md §3.6 writes it. Why the default departs from it: a sheet one to
 *              three particles thick is all surface, never shifted under that rule, and
 *              clumps (the water dam break's surge, I35-H0's slope and dam-face films;
 *              the fractions with either rule: docs/validation.md, Stability map, and
 *              test surface_shift); the tangential part spreads the sheet without
 *              moving the surface.
 *
 * Pass 2, sph_rates():
 *   drho_i/dt = -rho_i sum_j [(u_j + du_j) - (u_i + du_i)] . grad_i W_ij V_j
 *               + sum_j (rho_j du_j + rho_i du_i) . grad_i W_ij V_j + delta h cs D_i
 *   D_i       = sum_j psi_ij . grad_i W_ij V_j,
 *   psi_ij    = [2 (rho_j - rho_i) - (<grad rho>_i + <grad rho>_j) . (r_j - r_i)] (r_j - r_i) / r_ij^2
 *   du_i/dt   = -(1/rho_i) sum_j (P_i + P_j) grad_i W_ij V_j  +  (1/rho_i) [viscous]_i
 *               + sum_j [u_j (du_j . grad_i W_ij) + u_i (du_i . grad_i W_ij)] V_j
 *               - u_i sum_j (du_j - du_i) . grad_i W_ij V_j  + g
 *   dr_i/dt   = u_i + du_i
 *   With a refinement zone (sim.h, "Resolution levels") W, F and the support 2h of
 *   pair (i, j) are those of h_ij = (h_i + h_j)/2, the 2h of du* is 2 h_i, W(dx) is
 *   taken at the pair's mean spacing and delta h cs at h_ij; a particle whose support
 *   holds another h and whose lambda >= fs_lambda_inner takes the pressure term as
 *   -(1/rho_i) L_i sum_j (P_j - P_i) grad_i W_ij V_j.
 *   [viscous]_i, eta_ij = 2 eta_i eta_j / (eta_i + eta_j), either (numerics.viscous_form)
 *     morris:    sum_j 2 eta_ij F_ij V_j (u_i - u_j)                     (Morris et al. 1997)
 *     monaghan:  sum_j 8 eta_ij [(u_i - u_j).(r_i - r_j)] / r_ij^2 grad_i W_ij V_j
 *   Both approximate div(eta grad u) (the factor 2, resp. 2(d+2) = 8, gives the
 *   magnitude, model.md §3.3). The default is morris: on a lattice with h/dx = 2 its
 *   sum for u = (a y^2/2, 0) is 0.9992 a, the monaghan sum 0.959 a (a 4 % weaker
 *   viscosity, also on randomly perturbed lattices). The Poiseuille tests check the
 *   magnitude, and monaghan's steady profile runs fast (docs/validation.md,
 *   Closed-form solutions).
 *
 * Pair cache (sim.h, struct pair_cache): pass 1 stores the pairs within 2h of each
 * particle and F(r_ij); pass 2, sph_velocity_divergence and sph_viscous_build read
 * them instead of testing and evaluating every list entry again (the same bits).
 *
 * Ghost neighbours: du_G = 0; the strain rate and the viscous term use the ghost's
 * viscous velocity uw_G (no-slip), all other terms its impermeable velocity u_G
 * (boundary.h); in pair terms that need a ghost's eta or density
 * gradient, the ghost takes the fluid particle's (the wall carries the fluid's
 * viscosity, and the density field is continued linearly into the wall, where the
 * ghost density is hydrostatic by construction).
 *
 * References: Antuono, M., Colagrossi, A., Marrone, S. (2012) Comput. Phys. Commun.
 * 183, 2570 (delta-SPH); Sun, P.N., Colagrossi, A., Marrone, S., Zhang, A.M. (2017)
 * CMAME 315, 25-49 (delta-plus-SPH, shifting, free-surface treatment); Morris,
 * J.P., Fox, P.J., Zhu, Y. (1997) J. Comput. Phys. 136, 214-226 and Monaghan, J.J.
 * (2005) Rep. Prog. Phys. 68, 1703 (viscous terms).
 */
#ifndef DFSPH_SPH_H
#define DFSPH_SPH_H

struct sim;

/* Pressure and volume of the fluid from the density; returns the largest fluid speed. */
double sph_fluid_eos(struct sim *s);

/* Pass 1 (needs ghost values). u_max: the shifting's U_max for this evaluation.
 * strain = 0 leaves the strain rate and viscosity (gdot, eta) as they are. */
void sph_gradients(struct sim *s, double u_max, int strain);

/* Pass 2: rates into s->k, statistics into s->stats. viscous = 0 leaves out the
 * viscous term (it is then integrated separately, integrator.h). */
void sph_rates(struct sim *s, int viscous);

/* The velocity-divergence part of the density rate, out[k] = -rho_i sum_j (u_j - u_i)
 * . grad_i W_ij V_j (the ghosts' impermeable velocities), for the current velocities
 * at the positions and volumes of the last evaluation: what a staggered (leapfrog)
 * integrator needs after its kick (integrator.h). Equal to s->k.ddiv of sph_rates
 * for the same velocities. */
void sph_velocity_divergence(struct sim *s, double *out);

/* Full evaluation at the current particle state: lists, EOS, ghosts, both passes.
 * flags: EVAL_VISCOUS includes the viscous term (and so the viscosities);
 * EVAL_VISCOSITY computes the viscosities without the viscous term (split
 * integrators need them only at some stages). */
#define EVAL_VISCOUS 1
#define EVAL_VISCOSITY 2
void sph_evaluate(struct sim *s, int flags);

/*
 * The viscous operator alone, with the apparent viscosities, volumes and positions
 * frozen: (dudt, dvdt) = [viscous]_i / rho_i for the velocities currently in s->pt
 * (ghost velocities must be current).
 */
void sph_viscous_apply(struct sim *s, double *dudt, double *dvdt);

/* The same operator for viscous_form = morris as a sparse matrix: build it once for
 * frozen positions, volumes and viscosities (rows aligned with the neighbour list;
 * also sets the Gershgorin bounds s->gersh), then apply it per RKL2 stage at the
 * cost of one multiply-add per pair and component. */
void sph_viscous_build(struct sim *s);
void sph_viscous_apply_built(struct sim *s, double *dudt, double *dvdt);

#endif
