/*
 * sim.h -- the one struct that owns the state of a run, and the step driver.
 *
 * Everything a run needs is reachable from struct sim and passed explicitly; the
 * solver has no mutable file-level globals. A checkpoint (checkpoint.h) saves the
 * parts listed as "state" below; everything else is derived from them.
 */
#ifndef DFSPH_SIM_H
#define DFSPH_SIM_H

#include <math.h>
#include <stdint.h>

#include "kernel.h"
#include "neighbour.h"
#include "params.h"
#include "particles.h"
#include "rheology.h"

/* Rates of change of the fluid state (index k = fluid particle k, from 0). */
struct rates {
    double *dx, *dy, *du, *dv, *drho;
    double *ddiv; /* the velocity-divergence part of drho, -rho_i sum (u_j - u_i) . grad W V */
    int cap;
};

/* The viscous operator for frozen positions and viscosities (sph_viscous_build):
 * row i (fluid particle i), entries aligned with the neighbour list, c in 1/s. */
struct visc_matrix {
    int rows, cap_rows;
    int *start, *mid, *end; /* row i: ghost entries [start, mid), fluid entries [mid, end) */
    int *j;
    double *c;
    size_t cap;
    /* what it was built from: valid while neither the particles (state_version) nor
     * the viscosities (which only an evaluation changes: n_evals) have changed since */
    int built;
    int64_t built_version, built_evals;
};

/* The pairs within 2h and their kernel factor F(r_ij) (kernel.h), as the last
 * gradients pass found them, for the pair loops that follow at the same positions
 * (rates pass, velocity divergence, viscous matrix build; sph.c). Row i (fluid
 * particle i) lives in its neighbour-list slots: ghosts [nl_fluid.start[i], mid[i]),
 * fluid [mid[i], end[i]). Why: those loops recomputed the distance, the square root
 * and the kernel of every list entry, of which a fraction 1 - (2h / rc)^2 lies beyond
 * 2h (about 31 % with the skin of 0.4 h); the values are the same bits, so results
 * are unchanged. Valid while version equals
 * state_version; after a wall clamp only the rows holding a moved particle are
 * recomputed (struct moved_set). */
struct pair_cache {
    int *mid, *end;
    int cap_rows;
    int *j;
    double *f;
    size_t cap;
    int64_t version; /* state_version it holds (0: none) */
};

/* What the last wall clamp moved: state_version went from `from` to `to` by moving
 * exactly the fluid particles idx[0..n) (duplicates allowed) and nothing else. What
 * was computed at version `from` and depends on positions (the pair cache, the ghost
 * MLS rows) is then brought to `to` by recomputing only what involves them.
 * Why: nearly every step of a flume run clamps a few film particles on the back
 * wall by a tiny depth (sim_step), which otherwise invalidates everything. */
struct moved_set {
    int *idx;
    int n, cap;
    int64_t from, to; /* from = -1: none usable */
    unsigned char *flag; /* per fluid particle, scratch of the ghost update: 0 outside it */
    int cap_flag;
    int *cand;          /* scratch of the clamp: the fluid particles inside a solid */
    int cap_cand;
    int partial;      /* 0: recompute everything instead (environment DFSPH_PARTIAL=off, for
                         tests: the partial updates must give the same bits) */
};

/* What the last rate evaluation measured, for the time step. */
struct eval_stats {
    double umax;      /* largest fluid speed, m/s */
    double amax;      /* largest |du/dt|, m/s^2 */
    double visc_rate; /* Gershgorin bound of the viscous operator's spectral radius, 1/s */
    double eta_max;   /* largest apparent viscosity, Pa s */
};

enum timer_id { TIMER_NEIGHBOUR, TIMER_BOUNDARY, TIMER_GRADIENTS, TIMER_RATES, TIMER_VISCOUS, TIMER_INTEGRATE,
                TIMER_IO, TIMER_COUNT };

enum sim_status {
    SIM_OK = 0,
    SIM_BLOWUP_NAN,
    SIM_BLOWUP_DENSITY,
    SIM_BLOWUP_ESCAPE,
    SIM_BLOWUP_DT,
};

/*
 * Resolution levels (resolution.refine_*; Vacondio et al. 2013, Comput. Methods Appl.
 * Mech. Engrg. 256, 132, for the splitting). Level 0 has the scene's spacing dx,
 * smoothing length h and mass rho dx^2; level 1, the particles inside the refinement
 * zone, dx/2 and a quarter of the mass, and a smoothing length that grades from h at
 * the zone's edge to h/2 one coarse support (lv.band) inside it (level_h_at), so that
 * a particle split at the edge keeps its parent's kernel. Pair (i, j) uses the mean
 * smoothing length h_ij = (h_i + h_j)/2, so grad_i W_ij = -grad_j W_ji.
 *
 * Where the smoothing length varies within a particle's support (the junction of the
 * lattices and the graded band), its pressure term takes the difference form
 * -L_i sum (P_j - P_i) grad W V (sph.c, sph_rates): the sum form's error
 * 2 P_i sum grad W V, zero on one lattice by symmetry, is not zero there (the two
 * lattices' quadrature errors differ), and on the refined tank at rest it pulled
 * the sides together at 2 % of g and left 3.8 % pressure errors after 1 s (0.98 %
 * with the difference form; docs/validation.md). There the pair forces are not
 * antisymmetric: momentum is conserved to the truncation error, not to round-off.
 *
 * A particle's level is derived from its mass (below half the level-0 mass rho0 dx^2:
 * level 1), so checkpoints carry it without a field of their own. A coarse fluid
 * particle found inside the zone after a step is split into four children on the fine
 * lattice around it (at +-dx/4), each with a quarter of its mass and its velocity and
 * density: mass and momentum are exactly those of the parent. Splits come in batches:
 * when the deepest coarse particle inside the zone is lv.split_depth inside it, all of
 * them are split, so that a batch, not each step, invalidates the neighbour lists and
 * everything cached at their positions (split one by one, the 5 mm flume rebuilt its
 * lists every 4 steps). The rule reads the positions alone: a resumed run splits
 * where the uninterrupted one did. Fine particles that leave the zone stay fine,
 * unless resolution.refine_merge: then those more than lv.band outside it (where their
 * h is the coarse one already: level_h_at) merge back, in batches as the splits (once
 * the farthest is lv.split_depth beyond that), all of one cell of the coarse lattice
 * (dx squares from the domain's corner) into one particle at their centre of mass,
 * with their mass, momentum (the mass-weighted velocity), volume (density sum m /
 * sum m/rho), the mass-weighted carried rates of the leapfrog (fu, fv, frho) and
 * the mass-weighted viscosity and shear rate (the next viscous sub-step's); a
 * cell with one of them keeps it fine. Mass is that of the parts to round-off,
 * momentum likewise; a cell of two or three makes a coarse particle lighter than
 * rho0 dx^2 (its level is still derived from its mass). In index order within each
 * cell, the merged particle at the first one's index and id: the same bits on any
 * number of threads, and read from the positions alone, so resumed runs merge where
 * uninterrupted ones did. One time step for all: the fine level's.
 */
struct levels {
    int n;                  /* 1: uniform (all level 0); 2: a refinement zone */
    double band;            /* width of the zone's edge band over which h grades, m */
    double split_depth;     /* a batch of splits when a coarse particle is this deep inside, m */
    double half_inv_h;      /* 1/(2h): (h_i + h_j)/(2h), the delta term's h_ij/h */
    double edge[4];         /* the zone's x0, x1, y0, y1; -+inf where it lies on the domain's
                             * boundary (nothing coarse beyond it) */
    double mls_det_ref[2], mls_sum_ref[2]; /* boundary.c's references, by the ghost's level */
    double m_split;         /* a particle lighter than this is level 1: rho0 dx^2 / 2, kg/m */
    unsigned char *lev;     /* per particle: its level (sim_levels_update) */
    double *h;              /* per particle: its smoothing length at the current positions
                             * (sim_levels_h, called by every pair loop that reads it) */
    int cap;
};

struct sim {
    struct params par;
    struct kernel ker;
    struct levels lv;
    struct rheology rheo;

    /* state (checkpointed) */
    struct particles pt;
    double t;          /* simulated time, s */
    double t_eval;     /* time of the state being evaluated (RK stages), s */
    int64_t step;      /* steps taken */
    int64_t next_id;   /* id of the next particle created (unused after set-up) */
    double mass_out;   /* mass removed through the outflow, kg/m */
    int64_t n_out;     /* particles removed through the outflow */

    /* derived */
    struct grid grid;
    struct nlist nl_fluid; /* neighbours (fluid and ghost) of each fluid particle */
    struct nlist nl_ghost; /* fluid neighbours of each ghost's interpolation point */
    double *xb, *yb;       /* fluid positions when the lists were built */
    int lists_valid;
    /* incremented whenever particle positions, volumes or order change; the ghost
     * values computed at version mls_version stay valid while it is unchanged */
    int64_t state_version, mls_version;
    double mls_t_eval;     /* t_eval of the last boundary_update (its gravity) */
    double rc;             /* list cut-off 2h + skin, m */
    double mls_det_ref;    /* determinant of the MLS moment matrix on a full lattice */
    double mls_sum_ref;    /* sum W V on a full lattice */
    double w_dx;           /* W(dx), for the shifting */
    double rho_min, rho_max; /* sane density band */
    struct rates k;        /* rates of the last evaluation */
    struct eval_stats stats;
    double *mls_w;         /* MLS rows (boundary.c): nl_ghost's rows compacted to the */
    int *mls_j, *mls_end;  /* fluid within 2h of I: weight, index, scaled offsets b1 b2, */
    double *mls_b;         /* and the end of ghost g's row (it starts at nl_ghost.start[g]) */
    unsigned char *ghost_free_slip; /* per ghost: its face free-slip in the viscous stress
                                     * (solids[].slip; scene.c, boundary.c) */
    size_t mls_cap;
    int mls_cap_rows;
    double *lmat;          /* per fluid particle: L = B^-1 as (l00, l01, l11) */
    struct visc_matrix vm; /* viscous operator of the current viscous sub-step */
    struct pair_cache pc;  /* pairs within 2h at the positions of the last gradients pass */
    struct moved_set moved; /* particles the last wall clamp moved */
    double *gersh;         /* per-fluid-particle Gershgorin row sum of the viscous operator, 1/s */
    void *integ;           /* integrator work (integrator.c) */

    /* blow-up diagnosis */
    enum sim_status status;
    char status_msg[256];

    /* accounting */
    int64_t n_list_builds;
    int64_t n_evals;       /* full rate evaluations */
    int64_t n_visc_evals;  /* viscous operator applications (split integrators) */
    int64_t n_wall_clamps; /* fluid particles put back out of a solid (numerics.wall_clamp) */
    int64_t n_pair_fills;  /* pair-cache fills outside a gradients pass (all rows) */
    int64_t n_pair_rows;   /* pair-cache rows recomputed after a wall clamp */
    int64_t n_ghost_rows;  /* ghost MLS rows recomputed after a wall clamp */
    int64_t n_ghost_partial; /* ghost updates done as such partial updates */
    int64_t n_split;       /* coarse fluid particles split on entering the refinement zone */
    int64_t n_merged;      /* fine fluid particles merged back outside it (resolution.refine_merge) */
    int64_t n_merge_groups; /* the particles they merged into */
    double timer[TIMER_COUNT];
    double dt;             /* last time step, s */
    int dt_limit;          /* which limit set it (timestep.h) */
};

/* Build the particles of the scene (scene.c) and everything derived. 0 or -1 with msg. */
int sim_init(struct sim *s, const struct params *par, char *msg, size_t n);
/* Set up the derived parts after the state was loaded (from a scene or a checkpoint). */
void sim_prepare(struct sim *s);
void sim_free(struct sim *s);

/* Advance one time step, not past t_stop. Returns the status (SIM_OK or a blow-up).
 *
 * Wall clamp (numerics.wall_clamp): the ghost walls keep fluid out by pressure alone,
 * and at coarse resolution a strong suction at a sharp corner can pull a particle
 * through: found in the quick test program (dx = 1 cm), where particles pulled through
 * the bed under the outlet by the jet past the barrier's corner stayed trapped among
 * the ghosts and later left the domain (a blow-up). After each step, a fluid particle
 * found inside a solid box is mirrored about the face nearest to it (the one it just
 * crossed: a particle moves a small fraction of dx per step) and the part of its
 * velocity into the wall is removed (an inelastic contact). The count of particles it
 * moved is in timing.txt. Most of that count is not flow through a wall but a few
 * particles of the film left on the back wall, sitting on its face and moved back by
 * as much every step (the ghosts' hydrostatic increment is negative there, as gravity
 * points away from that wall). The cases, the counts and where the clamps act:
 * docs/validation.md, "Walls that leak, and the wall clamp". */
enum sim_status sim_step(struct sim *s, double t_stop);

/* Equation of state, model.md §3.1. */
static inline double eos_pressure(const struct params *p, double rho) { return p->cs * p->cs * (rho - p->rho0) + p->p0; }
static inline double eos_density(const struct params *p, double pr) { return p->rho0 + (pr - p->p0) / (p->cs * p->cs); }

/* Body force at the evaluation time s->t_eval (gravity.ramp_time), m/s^2. */
static inline void sim_gravity(const struct sim *s, double *gx, double *gy)
{
    double f = 1.0;
    if (s->par.g_ramp > 0.0 && s->t_eval < s->par.g_ramp)
        f = 0.5 * (1.0 - cos(M_PI * s->t_eval / s->par.g_ramp));
    *gx = f * s->par.gx;
    *gy = f * s->par.gy;
}

/* Make sure the neighbour lists are valid for positions within `margin` of the current ones. */
void sim_update_lists(struct sim *s, double margin);

/* Room for cap particles in the particle arrays and the per-particle work arrays. */
void sim_reserve(struct sim *s, int cap);

/* Inside the refinement zone (strictly). */
static inline int sim_in_zone(const struct params *p, double x, double y)
{
    return p->refine && x > p->rz_x0 && x < p->rz_x1 && y > p->rz_y0 && y < p->rz_y1;
}

/* How deep (x, y) lies inside the zone: the distance to its nearest edge that has
 * coarse particles beyond it, m (negative outside). */
static inline double level_depth(const struct levels *lv, double x, double y)
{
    return fmin(fmin(x - lv->edge[0], lv->edge[1] - x), fmin(y - lv->edge[2], lv->edge[3] - y));
}

/* Particle i's smoothing length with levels (struct levels): h on level 0; on level 1
 * h/2 deeper than lv.band inside the zone, growing linearly to h at its edge. Why the
 * grading: a particle split at the edge keeps its parent's kernel, and its children
 * shrink theirs as they move in. (On the refined tank a band of 0, h and 2h gave 4.3,
 * 5.0 and 3.8 % pressure errors before the difference form of the pressure term:
 * not the grading but the form decides the error at rest.) */
static inline double level_h_at(const struct sim *s, int i)
{
    const double h = s->ker.h;
    if (!s->lv.lev[i])
        return h;
    const struct levels *lv = &s->lv;
    double d = level_depth(lv, s->pt.x[i], s->pt.y[i]);
    d = d <= 0.0 ? 0.0 : d >= lv->band ? 1.0 : d / lv->band;
    return h * (1.0 - 0.5 * d);
}

/* lv.h of every particle from the current positions (a no-op on a uniform run). */
void sim_levels_h(struct sim *s);

/* Particle i's smoothing length as lv.h holds it. */
static inline double level_h(const struct sim *s, int i) { return s->lv.h[i]; }

/* Particle i's spacing with levels: dx, or dx/2 on level 1. */
static inline double level_dx(const struct sim *s, int i) { return s->lv.lev[i] ? 0.5 * s->par.dx : s->par.dx; }

/* The smallest smoothing length of the run, m (the time step's). */
static inline double sim_h_min(const struct sim *s) { return s->lv.n > 1 ? 0.5 * s->ker.h : s->ker.h; }

double wall_time(void);

#endif
