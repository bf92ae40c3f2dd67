/*
 * integrator.h -- time integrators: the one place where they live; chosen by
 * `numerics.integrator`.
 *
 * The state of fluid particle i is y_i = (x_i, y_i, u_i, v_i, rho_i); its rate
 * f(y) is sph_evaluate() (sph.h); ghosts are functions of the fluid state and are
 * refreshed inside every evaluation.
 *
 *   rk4   classical fourth-order Runge-Kutta on all terms, the study's scheme and
 *         the project's reference:
 *           k1 = f(y), k2 = f(y + dt/2 k1), k3 = f(y + dt/2 k2), k4 = f(y + dt k3),
 *           y' = y + dt/6 (k1 + 2 k2 + 2 k3 + k4),
 *         with dt the smallest of the acoustic, body-force and viscous limits
 *         (timestep.h; z_visc = 2.785, RK4's reach on the negative real axis).
 *
 *   rk4_rkl2  Strang splitting: the viscous term over dt/2 by RKL2 super-time-
 *         stepping (viscosities frozen over the half step), the rest by RK4 over dt,
 *         the viscous term over dt/2 again. dt from the acoustic and body-force
 *         limits only; the RKL2 stage count s follows from the Gershgorin bound.
 *         dt and the frozen viscosities come from the last RK4 stage before them
 *         (4 evaluations per step; the lag is integrator state, see below).
 *
 *   leapfrog_rkl2  the same splitting, the rest by kick-drift-kick leapfrog with one
 *         evaluation per step, the density staggered with the velocity as in
 *         Stormer-Verlet (integrator.c, leapfrog_rkl2_step): stable for dt omega <= 2
 *         per evaluation where RK4 reaches 2.83 with four. dt from the acoustic and
 *         body-force limits of the last evaluation; its rates are carried to the
 *         next step (particles.h: fu, fv, frho) and saved by checkpoints.
 *
 *   numerics.viscous_merge (split integrators): the last viscous half of a step and
 *         the first of the next done as one RKL2 sub-step over (dt_n + dt_{n+1})/2:
 *         the same splitting, ~0.71x the RKL2 stages (s ~ sqrt(tau lambda)); measured:
 *         a larger RKL2 error of a viscous start-up at the same dt (test
 *         viscous_startup; docs/validation.md, Closed-form solutions) and a narrower
 *         time-step margin with the leapfrog (docs/performance.md, Time-step constants).
 *
 *   numerics.viscous_every = N (with viscous_merge): the merged sub-step at every
 *         N-th step only, over the time the N steps owe: Strang splitting with a
 *         macro-step of N steps, ~N^-1/2 of the viscous work per step
 *         (integrator.c, first_viscous_half; its cost and accuracy: docs/performance.md).
 *
 *   numerics.viscous_sts (split integrators): the viscous sub-step by RKL2 (second
 *         order, the default) or RKL1 (first order, twice the reach per stage, ~0.7x
 *         the stages; Meyer, Balsara & Aslam 2014; integrator.c, viscous_substep).
 *
 * An integrator does one step; sim_step() (sim.h) does what follows every step
 * (outflow, periodic wrap, blow-up checks).
 */
#ifndef DFSPH_INTEGRATOR_H
#define DFSPH_INTEGRATOR_H

struct sim;

void integrator_init(struct sim *s);
void integrator_free(struct sim *s);

/* One step of at most t_stop - s->t; updates the fluid state, s->t, s->step, s->dt. */
void integrator_step(struct sim *s, double t_stop);

/* numerics.viscous_merge: between two steps the velocities lack the owed viscous
 * half-step (integrator.c, first_viscous_half). sync_begin applies it to the live
 * velocities, sync_end restores them: wrap every reader of
 * velocities (monitors, snapshots, final.h5) in the pair; never a checkpoint, which
 * saves the owed state. No-ops without an owed sub-step. */
void integrator_sync_begin(struct sim *s);
void integrator_sync_end(struct sim *s);

/* RKL2 stages of the last viscous sub-step (0 for unsplit integrators). */
int integrator_last_stages(const struct sim *s);

/* What an integrator carries from one step to the next besides the particle
 * state: named arrays (per fluid particle) and scalars, which checkpoints save and
 * restore (checkpoint.c). Pointers into the live state. */
#define INTEGRATOR_MAX_ARRAYS 8
#define INTEGRATOR_MAX_SCALARS 8
struct integrator_state {
    int n_arrays, n_scalars;
    const char *array_name[INTEGRATOR_MAX_ARRAYS];
    double *array[INTEGRATOR_MAX_ARRAYS];
    int array_len[INTEGRATOR_MAX_ARRAYS];
    const char *scalar_name[INTEGRATOR_MAX_SCALARS];
    double *scalar[INTEGRATOR_MAX_SCALARS];
};
void integrator_state(struct sim *s, struct integrator_state *st);

#endif
