/*
 * params.h -- the resolved parameters of one run (every key of a scene file).
 *
 * A scene file (configs/NAME.cfg, libconfig syntax) is read by config.c, checked
 * against the key table in keys.c (which documents every key with its unit),
 * completed with defaults and turned into this struct by params_from_config().
 * Nothing in the solver reads the config tree directly: it reads struct params.
 *
 * Units are SI. The problem is 2D: masses are kg/m, discharges m^2/s, energies J/m.
 * Coordinates: x down the flume along the bed, y normal to the bed (model.md §1).
 */
#ifndef DFSPH_PARAMS_H
#define DFSPH_PARAMS_H

#include <stddef.h>

#define PARAMS_NAME_LEN 48
#define PARAMS_MAX_BOXES 16
#define PARAMS_MAX_SECTIONS 8
#define PARAMS_MAX_WARNINGS 4

/* An axis-aligned box of the scene: a block of fluid or a solid. */
struct box {
    char name[PARAMS_NAME_LEN];
    double x0, x1, y0, y1; /* m */
    int enabled;           /* solids only: a disabled solid is not built */
    int free_slip;         /* solids only: its faces free-slip in the viscous stress (solids[].slip
                            * resolved against numerics.boundary) */
    double u0, v0;         /* fluid only: initial velocity, m/s */
    int hydrostatic;       /* fluid only: initial pressure rho0 |g_y| (y1 - y) */
    int line;              /* line of the box in its config file (for messages) */
};

enum rheology_model { RHEO_NEWTONIAN, RHEO_HERSCHEL_BULKLEY };
enum yield_model { YIELD_CONSTANT, YIELD_MOHR_COULOMB };

struct rheology_params {
    enum rheology_model model;
    double mu;          /* Newtonian dynamic viscosity, Pa s */
    double tau_y;       /* yield stress, Pa (YIELD_CONSTANT) */
    double k;           /* consistency, Pa s^n */
    double n;           /* flow index, - */
    double gamma_dot_c; /* cut-off shear rate, 1/s */
    enum yield_model yield;
    double phi_deg;     /* friction angle, degrees (YIELD_MOHR_COULOMB) */
    double cohesion;    /* c, Pa (YIELD_MOHR_COULOMB) */
};

/* Names of the swappable pieces: chosen at run time from the config. */
enum integrator_kind { INTEGRATOR_RK4, INTEGRATOR_RK4_RKL2, INTEGRATOR_LEAPFROG_RKL2 };
/* numerics.integrator's values, indexed by enum integrator_kind */
extern const char *const integrator_name[];
enum boundary_kind { BOUNDARY_GHOST_NOSLIP, BOUNDARY_GHOST_FREESLIP };
enum visc_dt_kind { VISC_DT_FIXED, VISC_DT_GERSHGORIN };
enum viscous_form { VISCOUS_MORRIS, VISCOUS_MONAGHAN };
enum viscous_sts { STS_RKL2, STS_RKL1 };

enum section_kind { SECTION_DEPTH, SECTION_DISCHARGE };

struct section {
    char name[PARAMS_NAME_LEN];
    enum section_kind kind;
    double x0, x1; /* m */
};

struct params {
    char scene[PARAMS_NAME_LEN];
    char description[256];

    /* resolution */
    double dx;        /* particle spacing, m */
    double h_over_dx; /* smoothing length over spacing */
    double h;         /* derived: smoothing length, m (kernel support 2h) */
    /* the refinement zone (resolution.refine_*): inside it the particles have half the
     * spacing, a quarter of the mass and half the smoothing length (sim.h, levels) */
    int refine;                          /* 1: a zone is given */
    int refine_merge;                    /* 1: fine particles that leave the zone merge back (sim.h) */
    double rz_x0, rz_x1, rz_y0, rz_y1;   /* m */

    /* time */
    double t_end; /* s */

    /* gravity: g (sin theta, -cos theta) */
    double g, theta_deg;
    double gx, gy; /* derived, m/s^2 */
    double g_ramp; /* ramp time of gravity, s (0: none) */

    /* material and equation of state P = cs^2 (rho - rho0) + p0 */
    double rho0; /* kg/m^3 */
    struct rheology_params rheo;
    double cs, p0; /* m/s, Pa */

    /* numerics */
    enum integrator_kind integrator;
    enum boundary_kind boundary;
    enum visc_dt_kind visc_dt;
    double cfl, c_force;         /* acoustic and body-force time-step constants */
    double c_visc_fixed;         /* viscous limit constant of visc_dt = fixed */
    double c_visc;               /* safety on the Gershgorin viscous limit and the RKL2 stages */
    double delta;                /* delta-SPH diffusion coefficient */
    enum viscous_form viscous_form; /* pairwise Laplacian of the viscous term (sph.h) */
    int shifting;                /* particle shifting on/off */
    int shifting_surface;        /* free-surface treatment of the shifting on/off */
    int surface_shift_tangential; /* a free-surface particle keeps the tangential part of its shift (sph.c) */
    double shift_r, shift_n;     /* R, n of the anti-clumping term */
    double shift_umax;           /* U_max of the shifting, m/s; 0: largest particle speed */
    double fs_lambda_surface;    /* lambda below which a particle is on the free surface */
    double fs_lambda_inner;      /* lambda above which a particle is inside */
    double mls_min_det;          /* MLS moment matrix determinant below which Shepard is used */
    int wall_clamp;              /* put fluid particles found inside a solid back (sim.h) */
    int viscous_merge;           /* split integrators: one viscous sub-step per step boundary (integrator.h) */
    int viscous_every;           /* with viscous_merge: one viscous sub-step every N steps (integrator.h) */
    enum viscous_sts sts;        /* split integrators: super-time-stepping scheme of the viscous sub-step (integrator.h) */
    double skin_over_h;          /* neighbour-list skin / h */
    int sort_every;              /* reorder particles by cell every N steps */
    int rkl2_max_stages;         /* cap on super-time-stepping stages */

    /* domain and outflow */
    double dom_x0, dom_x1, dom_y0, dom_y1; /* m */
    int periodic_x;
    double outflow_x; /* particles with x > outflow_x are removed; +inf: none */

    /* geometry */
    int n_fluid;
    struct box fluid[PARAMS_MAX_BOXES];
    int n_solids;
    struct box solids[PARAMS_MAX_BOXES];

    /* monitors (model.md §4) */
    double monitor_interval; /* s */
    double upstream_x;       /* m(x < upstream_x) is the retained mass, m */
    int n_sections;
    struct section sections[PARAMS_MAX_SECTIONS];
    int stop_when_settled;   /* end the run early when the flow has settled */
    double settle_ek;        /* kinetic energy per mass below which the flow is settled, J/kg */
    double settle_after;     /* earliest time at which a run may stop as settled, s */
    double settle_window;    /* how long the energy must stay below settle_ek, s */

    /* output */
    double output_interval; /* s; 0: no snapshots */

    /* checkpoints */
    double ckpt_interval;      /* simulated s */
    double ckpt_wall_interval; /* wall-clock s */
    int ckpt_keep;

    /* diagnostics */
    double rho_band; /* blow-up when |rho/rho0 - 1| > rho_band */

    /* what params_from_cfg found questionable but not wrong (printed at start) */
    int n_warnings;
    char warnings[PARAMS_MAX_WARNINGS][1024];
};

struct cfg;
struct cfg_error;

/* Fill p from a resolved config and check what involves several keys. 0 or -1. */
int params_from_cfg(const struct cfg *c, struct params *p, struct cfg_error *err);

/* Load a scene file, apply the --set overrides, resolve, fill p. On success *out_cfg
 * owns the resolved config (cfg_free it). 0 or -1 with err set. */
int params_load(const char *path, const char *const *sets, int n_sets, struct cfg **out_cfg, struct params *p,
                struct cfg_error *err);

#endif
