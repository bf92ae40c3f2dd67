/*
 * keys.c -- the documented keys of a scene file.
 *
 * This table is the single place where a key is declared: config.c checks files
 * against it, fills in its defaults and writes docs/config.md from it
 * (`dfsph-solve --help-keys`). params.c reads the keys into struct params.
 * Equations and symbols refer to docs/model.md (a copy of the model description).
 */
#include <math.h>

#include "config.h"

#define U NAN
#define RUNCTL KEY_RUNCTL
#define OPT KEY_OPTIONAL
#define POS KEY_OPEN_MIN

const struct key_spec config_keys[] = {
    {"scene", KEY_STRING, NULL, U, U, NULL, "", 0, "name of the scene"},
    {"description", KEY_STRING, "\"\"", U, U, NULL, "", RUNCTL, "one line saying what the scene is"},

    {"resolution", KEY_GROUP, "", U, U, NULL, "", 0, "particle resolution"},
    {"resolution.dx", KEY_REAL, NULL, 0, 1, NULL, "m", POS, "particle spacing dx; a particle's mass is rho0 dx^2 (kg/m)"},
    {"resolution.h_over_dx", KEY_REAL, "2.0", 1.0, 3.0, NULL, "-", 0,
     "smoothing length over spacing h/dx (kernel support radius 2h)"},
    {"resolution.refine_x0", KEY_REAL, NULL, U, U, NULL, "m", OPT,
     "refinement zone, left edge: inside the box refine_x0..x1 x refine_y0..y1 particles have spacing dx/2, "
     "mass rho0 dx^2/4 and smoothing length h/2 (sim.h, levels); the four keys together or none"},
    {"resolution.refine_x1", KEY_REAL, NULL, U, U, NULL, "m", OPT, "refinement zone, right edge"},
    {"resolution.refine_y0", KEY_REAL, NULL, U, U, NULL, "m", OPT, "refinement zone, bottom edge"},
    {"resolution.refine_y1", KEY_REAL, NULL, U, U, NULL, "m", OPT, "refinement zone, top edge"},
    {"resolution.refine_merge", KEY_BOOL, NULL, U, U, NULL, "", OPT,
     "with a refinement zone: fine particles more than one coarse kernel support outside it merge back, those "
     "in one cell of the coarse lattice into one particle with their mass and momentum (sim.h, levels); "
     "absent: false, fine particles stay fine (an optional key, so that the configurations of runs made "
     "before it stay the same text)"},

    {"time", KEY_GROUP, "", U, U, NULL, "", 0, "simulated time"},
    {"time.end", KEY_REAL, NULL, 0, 1e4, NULL, "s", POS | RUNCTL, "end time of the run"},

    {"gravity", KEY_GROUP, "", U, U, NULL, "", 0, "body force g (sin theta, -cos theta)"},
    {"gravity.g", KEY_REAL, "9.81", 0, 1e3, NULL, "m/s^2", 0, "magnitude of the body force per unit mass"},
    {"gravity.theta_deg", KEY_REAL, "0.0", -90, 90, NULL, "deg", 0,
     "slope angle theta: gravity is tilted, the bed stays at y = 0 (90: body force along +x)"},
    {"gravity.ramp_time", KEY_REAL, "0.0", 0, 1e4, NULL, "s", 0,
     "gravity grows from 0 to g as (1 - cos(pi t/T))/2 over this time (0: full gravity from t = 0); "
     "a quasi-static start for scenes meant to be at rest"},

    {"material", KEY_GROUP, "", U, U, NULL, "", 0, "the fluid"},
    {"material.rho0", KEY_REAL, NULL, 0, 1e5, NULL, "kg/m^3", POS, "reference density rho0"},
    {"material.rheology", KEY_STRING, "\"newtonian\"", U, U, "newtonian|herschel_bulkley", "", 0,
     "rheology model (rheology.h)"},
    {"material.mu", KEY_REAL, "1.0e-3", 0, 1e7, NULL, "Pa s", 0, "dynamic viscosity (newtonian)"},
    {"material.tau_y", KEY_REAL, "0.0", 0, 1e7, NULL, "Pa", 0, "yield stress tau_y (herschel_bulkley, yield = constant)"},
    {"material.k", KEY_REAL, "0.0", 0, 1e7, NULL, "Pa s^n", 0, "consistency K (herschel_bulkley)"},
    {"material.n", KEY_REAL, "1.0", 0.05, 3.0, NULL, "-", 0, "flow index N (herschel_bulkley; 1: Bingham)"},
    {"material.gamma_dot_c", KEY_REAL, "0.1", 0, 1e6, NULL, "1/s", POS,
     "cut-off shear rate: below it the apparent viscosity is held at its value at gamma_dot_c"},
    {"material.yield", KEY_STRING, "\"constant\"", U, U, "constant|mohr_coulomb", "", 0,
     "yield stress model: constant tau_y, or tau_y = max(p,0) tan(phi) + c"},
    {"material.phi_deg", KEY_REAL, "0.0", 0, 89, NULL, "deg", 0, "friction angle phi (yield = mohr_coulomb)"},
    {"material.cohesion", KEY_REAL, "0.0", 0, 1e7, NULL, "Pa", 0, "cohesion c (yield = mohr_coulomb)"},

    {"eos", KEY_GROUP, "", U, U, NULL, "", 0, "equation of state P = cs^2 (rho - rho0) + p0"},
    {"eos.cs", KEY_REAL, NULL, 0, 1e5, NULL, "m/s", POS, "numerical sound speed (>= 10x the largest flow speed)"},
    {"eos.p0", KEY_REAL, "0.0", 0, 1e9, NULL, "Pa", 0, "background pressure"},

    {"numerics", KEY_GROUP, "", U, U, NULL, "", 0, "scheme choices and constants (model.md §3)"},
    {"numerics.integrator", KEY_STRING, "\"rk4\"", U, U, "rk4|rk4_rkl2|leapfrog_rkl2", "", 0,
     "time integrator (integrator.h): rk4 = classical RK4 on all terms (the reference); "
     "rk4_rkl2 = Strang splitting, viscous term by RKL2 super-time-stepping; "
     "leapfrog_rkl2 = the same splitting, the rest by kick-drift-kick leapfrog (1 evaluation per step)"},
    {"numerics.boundary", KEY_STRING, "\"ghost_noslip\"", U, U, "ghost_noslip|ghost_freeslip", "", 0,
     "solid boundary treatment (boundary.h): fixed ghost particles with MLS mirror values"},
    {"numerics.visc_dt", KEY_STRING, "\"gershgorin\"", U, U, "gershgorin|fixed", "", 0,
     "viscous time-step limit: Gershgorin bound of the discrete viscous operator, or c_visc h^2 rho0/eta_max"},
    {"numerics.cfl", KEY_REAL, "1.0", 0, 10, NULL, "-", POS, "acoustic limit dt <= cfl h/(cs + |u|max)"},
    {"numerics.c_visc", KEY_REAL, "0.125", 0, 10, NULL, "-", POS, "viscous limit dt <= c_visc h^2 rho0/eta_max (visc_dt = fixed)"},
    {"numerics.c_visc_gershgorin", KEY_REAL, "0.9", 0, 10, NULL, "-", POS,
     "safety factor on the Gershgorin viscous limit (visc_dt = gershgorin), and on the RKL2 stage count"},
    {"numerics.c_force", KEY_REAL, "0.25", 0, 10, NULL, "-", POS, "body-force limit dt <= c_force sqrt(h/|a|max)"},
    {"numerics.delta", KEY_REAL, "0.1", 0, 1, NULL, "-", 0, "delta-SPH density diffusion coefficient (0: off)"},
    {"numerics.viscous_form", KEY_STRING, "\"morris\"", U, U, "morris|monaghan", "", 0,
     "pairwise viscous Laplacian (sph.h): morris = 2 sum eta_ij F V (u_i - u_j), "
     "monaghan = 8 sum eta_ij (u_ij.r_ij)/r^2 grad W V (model.md §3.3)"},
    {"numerics.shifting", KEY_BOOL, "true", U, U, NULL, "", 0, "particle shifting (model.md §3.6)"},
    {"numerics.shifting_surface", KEY_BOOL, "true", U, U, NULL, "", 0, "free-surface treatment of the shifting"},
    {"numerics.surface_shift", KEY_STRING, "\"tangential\"", U, U, "zero|tangential", "", 0,
     "shifting of a free-surface particle (lambda < fs_lambda_surface): its tangential part (the default: the stability map) or zero (model.md §3.6)"},
    {"numerics.shift_r", KEY_REAL, "0.2", 0, 10, NULL, "-", 0, "R of the shifting anti-clumping term"},
    {"numerics.shift_n", KEY_REAL, "4.0", 0, 16, NULL, "-", 0, "n of the shifting anti-clumping term"},
    {"numerics.shift_umax", KEY_REAL, "0.0", 0, 1e3, NULL, "m/s", 0, "U_max of the shifting; 0: the largest particle speed"},
    {"numerics.fs_lambda_surface", KEY_REAL, "0.55", 0, 1, NULL, "-", 0, "lambda below which a particle is on the free surface"},
    {"numerics.fs_lambda_inner", KEY_REAL, "0.9", 0, 1, NULL, "-", 0, "lambda above which a particle is inside the fluid"},
    {"numerics.mls_min_det", KEY_REAL, "1.0e-4", 0, 1, NULL, "-", 0,
     "ghost MLS: below this determinant of the moment matrix (relative to a full lattice) use Shepard"},
    {"numerics.wall_clamp", KEY_BOOL, "true", U, U, NULL, "", 0,
     "a fluid particle found inside a solid after a step is put back, mirrored about the face it "
     "crossed, its velocity into the wall removed (sim.h); counted in timing.txt"},
    {"numerics.viscous_merge", KEY_BOOL, "false", U, U, NULL, "", 0,
     "split integrators: the last viscous half-step of a step and the first of the next as one RKL2 "
     "sub-step (~0.71x the stages; outputs see synchronised velocities; integrator.h). Narrows the "
     "leapfrog's time-step margin (docs/performance.md, change #13)"},
    {"numerics.viscous_every", KEY_INT, NULL, 1, 64, NULL, "steps", OPT,
     "with numerics.viscous_merge: one viscous sub-step every N steps, over the N steps' time (Strang "
     "splitting with a macro-step of N steps; s ~ sqrt(N dt) stages: ~N^-1/2 of the viscous work; integrator.h); "
     "absent: every step (an optional key, so that the configurations of runs made before it stay the same text)"},
    {"numerics.viscous_sts", KEY_STRING, "\"rkl2\"", U, U, "rkl2|rkl1", "", 0,
     "split integrators: the viscous sub-step's super-time-stepping (integrator.h): rkl2 (second order) or "
     "rkl1 (first order, twice rkl2's reach per stage: ~0.7x the stages)"},
    {"numerics.skin_over_h", KEY_REAL, "0.4", 0, 2, NULL, "-", 0, "neighbour-list skin / h (0: rebuild every step)"},
    {"numerics.sort_every", KEY_INT, "50", 1, 1e6, NULL, "steps", 0, "reorder fluid particles by cell every N steps"},
    {"numerics.rkl2_max_stages", KEY_INT, "200", 2, 10000, NULL, "-", 0, "largest number of super-time-stepping stages (RKL2 or RKL1) in one viscous step"},

    {"domain", KEY_GROUP, "", U, U, NULL, "", 0, "the box that holds everything; the neighbour grid covers it"},
    {"domain.x0", KEY_REAL, NULL, U, U, NULL, "m", 0, "left edge"},
    {"domain.x1", KEY_REAL, NULL, U, U, NULL, "m", 0, "right edge"},
    {"domain.y0", KEY_REAL, NULL, U, U, NULL, "m", 0, "bottom edge"},
    {"domain.y1", KEY_REAL, NULL, U, U, NULL, "m", 0, "top edge"},
    {"domain.periodic_x", KEY_BOOL, "false", U, U, NULL, "", 0, "periodic in x (period x1 - x0)"},
    {"domain.outflow_x", KEY_REAL, NULL, U, U, NULL, "m", OPT,
     "fluid particles past this x leave the scene; their mass is counted as outflow"},

    {"fluid", KEY_LIST, NULL, U, U, NULL, "", 0, "blocks of fluid at t = 0, filled with particles on the dx lattice"},
    {"fluid[].name", KEY_STRING, NULL, U, U, NULL, "", 0, "name of the block"},
    {"fluid[].x0", KEY_REAL, NULL, U, U, NULL, "m", 0, "left edge"},
    {"fluid[].x1", KEY_REAL, NULL, U, U, NULL, "m", 0, "right edge"},
    {"fluid[].y0", KEY_REAL, NULL, U, U, NULL, "m", 0, "bottom edge"},
    {"fluid[].y1", KEY_REAL, NULL, U, U, NULL, "m", 0, "top edge (the free surface of the hydrostatic start)"},
    {"fluid[].u0", KEY_REAL, "0.0", U, U, NULL, "m/s", 0, "initial x velocity"},
    {"fluid[].v0", KEY_REAL, "0.0", U, U, NULL, "m/s", 0, "initial y velocity"},
    {"fluid[].init", KEY_STRING, "\"hydrostatic\"", U, U, "hydrostatic|rest", "", 0,
     "initial pressure: hydrostatic rho0 |g_y| (y1 - y) along the bed normal, or p0 everywhere"},

    {"solids", KEY_LIST, "()", U, U, NULL, "", 0, "solid boxes (walls, bed, barrier), filled with fixed ghost particles"},
    {"solids[].name", KEY_STRING, NULL, U, U, NULL, "", 0, "name of the solid"},
    {"solids[].x0", KEY_REAL, NULL, U, U, NULL, "m", 0, "left edge"},
    {"solids[].x1", KEY_REAL, NULL, U, U, NULL, "m", 0, "right edge"},
    {"solids[].y0", KEY_REAL, NULL, U, U, NULL, "m", 0, "bottom edge (for a barrier: the outlet height Hc)"},
    {"solids[].y1", KEY_REAL, NULL, U, U, NULL, "m", 0, "top edge"},
    {"solids[].enabled", KEY_BOOL, "true", U, U, NULL, "", 0, "false: the solid is not built (free flow)"},
    {"solids[].slip", KEY_STRING, NULL, U, U, "no_slip|free_slip", "", OPT,
     "wall condition of this solid's faces in the viscous stress (boundary.h), for this solid alone; unset: "
     "numerics.boundary's"},

    {"monitors", KEY_GROUP, "", U, U, NULL, "", 0, "time series of model.md §4"},
    {"monitors.interval", KEY_REAL, "0.001", 0, 1e3, NULL, "s", POS, "sampling interval"},
    {"monitors.upstream_x", KEY_REAL, NULL, U, U, NULL, "m", OPT, "retained mass is m(x < upstream_x)"},
    {"monitors.sections", KEY_LIST, "()", U, U, NULL, "", 0, "monitor sections"},
    {"monitors.sections[].name", KEY_STRING, NULL, U, U, NULL, "", 0, "name of the section (I, II)"},
    {"monitors.sections[].kind", KEY_STRING, NULL, U, U, "depth|discharge", "", 0,
     "depth: h = 2 mean(y), u = mean(u_x); discharge: Q = sum(u_x V)/width, Ek = sum(m |u|^2)/2"},
    {"monitors.sections[].x0", KEY_REAL, NULL, U, U, NULL, "m", 0, "left edge"},
    {"monitors.sections[].x1", KEY_REAL, NULL, U, U, NULL, "m", 0, "right edge"},
    {"monitors.stop_when_settled", KEY_BOOL, "false", U, U, NULL, "", 0,
     "end the run before time.end once the flow has settled (kinetic energy per mass below settle_ek for "
     "settle_window): only for cases whose metrics need no later times"},
    {"monitors.settle_ek", KEY_REAL, "1.0e-6", 0, 1e3, NULL, "J/kg", 0, "settled when total kinetic energy / mass is below this"},
    {"monitors.settle_after", KEY_REAL, "1.0", 0, 1e4, NULL, "s", 0, "a run never stops as settled before this time"},
    {"monitors.settle_window", KEY_REAL, "0.2", 0, 1e4, NULL, "s", POS,
     "the kinetic energy must stay below settle_ek for this long"},

    {"output", KEY_GROUP, "", U, U, NULL, "", RUNCTL, "snapshots"},
    {"output.interval", KEY_REAL, "0.0", 0, 1e4, NULL, "s", RUNCTL, "interval of particle snapshots (0: none)"},

    {"checkpoint", KEY_GROUP, "", U, U, NULL, "", RUNCTL, "restart files"},
    {"checkpoint.interval", KEY_REAL, "0.25", 0, 1e4, NULL, "s", RUNCTL | POS, "checkpoint every this much simulated time"},
    {"checkpoint.wall_interval", KEY_REAL, "300.0", 0, 1e7, NULL, "s", RUNCTL | POS,
     "and every this much wall-clock time, whichever comes first"},
    {"checkpoint.keep", KEY_INT, "2", 1, 100, NULL, "-", RUNCTL, "number of checkpoints kept"},

    {"diagnostics", KEY_GROUP, "", U, U, NULL, "", 0, "blow-up detection"},
    {"diagnostics.rho_band", KEY_REAL, "0.5", 0, 10, NULL, "-", POS, "the run has blown up when |rho/rho0 - 1| exceeds this"},
};

const int config_n_keys = (int)(sizeof config_keys / sizeof config_keys[0]);
