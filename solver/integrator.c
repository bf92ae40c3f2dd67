/* integrator.c -- time integrators; see integrator.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "boundary.h"
#include "integrator.h"
#include "sim.h"
#include "sph.h"
#include "timestep.h"

/* Reach of RK4's stability region along the negative real axis. */
#define RK4_Z_REAL 2.785

struct integ {
    int cap;
    double *y0[5]; /* x, y, u, v, rho at the start of the step */
    double *acc[5];
    double *sts[6]; /* RKL2: Y0 (u, v), L(Y0), Y_{j-2} (Y_{j-1} is pt->u, pt->v) */
    int last_stages; /* RKL2 stages of the last viscous sub-step */
    /* rk4_rkl2 state carried from step to step (and by checkpoints): the statistics
     * of the last RK4 stage, which set the next dt, and its viscosities (pt->eta),
     * which the next viscous half-step uses */
    double have_lag, lag_umax, lag_amax;
    /* numerics.viscous_merge: the viscous sub-step (s) owed to the velocities, the
     * second half of the last step, which the next step's first half takes over */
    double visc_pending;
    int synced; /* integrator_sync_begin() applied visc_pending to a copy in use */
};

static double **state_fields(struct sim *s, double *f[5])
{
    int g = s->pt.n_ghost;
    f[0] = s->pt.x + g;
    f[1] = s->pt.y + g;
    f[2] = s->pt.u + g;
    f[3] = s->pt.v + g;
    f[4] = s->pt.rho + g;
    return f;
}

static double **rate_fields(struct sim *s, double *f[5])
{
    f[0] = s->k.dx;
    f[1] = s->k.dy;
    f[2] = s->k.du;
    f[3] = s->k.dv;
    f[4] = s->k.drho;
    return f;
}

static void reserve(struct integ *w, int n)
{
    if (n <= w->cap)
        return;
    for (int c = 0; c < 5; c++) {
        free(w->y0[c]);
        free(w->acc[c]);
        w->y0[c] = malloc((size_t)n * sizeof(double));
        w->acc[c] = malloc((size_t)n * sizeof(double));
        if (!w->y0[c] || !w->acc[c]) {
            fprintf(stderr, "dfsph: out of memory\n");
            exit(1);
        }
    }
    for (int c = 0; c < 6; c++) {
        free(w->sts[c]);
        w->sts[c] = malloc((size_t)n * sizeof(double));
        if (!w->sts[c]) {
            fprintf(stderr, "dfsph: out of memory\n");
            exit(1);
        }
    }
    w->cap = n;
}

void integrator_init(struct sim *s)
{
    struct integ *w = calloc(1, sizeof *w);
    if (!w) {
        fprintf(stderr, "dfsph: out of memory\n");
        exit(1);
    }
    s->integ = w;
}

void integrator_free(struct sim *s)
{
    struct integ *w = s->integ;
    if (!w)
        return;
    for (int c = 0; c < 5; c++) {
        free(w->y0[c]);
        free(w->acc[c]);
    }
    for (int c = 0; c < 6; c++)
        free(w->sts[c]);
    free(w);
    s->integ = NULL;
}

/* Clip dt so that the run lands on t_stop (and never leaves a sliver behind). */
static double clip_dt(struct sim *s, double dt, double t_stop)
{
    double rest = t_stop - s->t;
    if (dt >= rest || rest - dt < 1e-3 * dt) {
        s->dt_limit = DT_END;
        return rest;
    }
    return dt;
}

/* Classical RK4 over [t, t + dt]. viscous = 0: the viscous term is left out (split
 * integrators), and the viscosities are computed at the last stage only (where
 * the split integrator takes them from). With have_k1, s->k already holds f(y). */
static void rk4_advance(struct sim *s, double dt, int viscous, int have_k1)
{
    s->state_version++; /* every stage moves the particles */
    struct integ *w = s->integ;
    const int nf = s->pt.n_fluid;
    double *y[5], *k[5];
    state_fields(s, y);
    rate_fields(s, k);
    for (int c = 0; c < 5; c++)
        memcpy(w->y0[c], y[c], (size_t)nf * sizeof(double));
    if (!have_k1) {
        s->t_eval = s->t;
        sph_evaluate(s, viscous ? EVAL_VISCOUS : 0);
    }

    static const double stage_c[3] = {0.5, 0.5, 1.0};
    static const double weight[4] = {1.0, 2.0, 2.0, 1.0};
    for (int st = 0; st < 4; st++) {
        double t0 = wall_time();
        if (st == 0) {
            for (int c = 0; c < 5; c++)
                memcpy(w->acc[c], k[c], (size_t)nf * sizeof(double));
        } else {
            for (int c = 0; c < 5; c++) {
                double *a = w->acc[c];
                const double *kc = k[c];
#pragma omp parallel for schedule(static)
                for (int i = 0; i < nf; i++)
                    a[i] += weight[st] * kc[i];
            }
        }
        if (st < 3) {
            const double h = stage_c[st] * dt;
            for (int c = 0; c < 5; c++) {
                double *yc = y[c];
                const double *y0 = w->y0[c], *kc = k[c];
#pragma omp parallel for schedule(static)
                for (int i = 0; i < nf; i++)
                    yc[i] = y0[i] + h * kc[i];
            }
            s->state_version++;
            s->timer[TIMER_INTEGRATE] += wall_time() - t0;
            s->t_eval = s->t + h;
            sph_evaluate(s, viscous ? EVAL_VISCOUS : (st == 2 ? EVAL_VISCOSITY : 0));
        } else {
            const double h = dt / 6.0;
            for (int c = 0; c < 5; c++) {
                double *yc = y[c];
                const double *y0 = w->y0[c], *a = w->acc[c];
#pragma omp parallel for schedule(static)
                for (int i = 0; i < nf; i++)
                    yc[i] = y0[i] + h * a[i];
            }
            s->state_version++;
            s->timer[TIMER_INTEGRATE] += wall_time() - t0;
        }
    }
}

static void finish_step(struct sim *s, double dt, double t_stop)
{
    s->dt = dt;
    s->t = (s->dt_limit == DT_END) ? t_stop : s->t + dt;
    s->step++;
}

static void rk4_step(struct sim *s, double t_stop)
{
    reserve(s->integ, s->pt.n_fluid);
    s->t_eval = s->t;
    sph_evaluate(s, EVAL_VISCOUS);
    double dt = clip_dt(s, timestep_compute(s, RK4_Z_REAL), t_stop);
    rk4_advance(s, dt, 1, 1);
    finish_step(s, dt, t_stop);
}

/* ------------------------------------------------------------------------------
 * RKL2 super-time-stepping of the viscous term alone, du/dt = [viscous](u)/rho,
 * over tau, with positions, volumes and apparent viscosities frozen (Meyer, Balsara
 * & Aslam 2014, J. Comput. Phys. 257, 594-626, eqs. 17-21):
 *   w1 = 4/(s^2 + s - 2),  b_j = (j^2 + j - 2)/(2 j (j + 1)) (b_0 = b_1 = 1/3), a_j = 1 - b_j
 *   Y1 = Y0 + mu~_1 tau L(Y0),  mu~_1 = b_1 w1
 *   Yj = mu_j Y_{j-1} + nu_j Y_{j-2} + (1 - mu_j - nu_j) Y0 + mu~_j tau L(Y_{j-1}) + g~_j tau L(Y0)
 *     mu_j = (2j - 1)/j b_j/b_{j-1},  nu_j = -(j - 1)/j b_j/b_{j-2},  mu~_j = mu_j w1,
 *     g~_j = -a_{j-1} mu~_j
 * Second order, stable for tau lambda <= (s^2 + s - 2)/2 with lambda the spectral
 * radius of L, bounded here by the Gershgorin bound of the first application.
 *
 * numerics.viscous_sts = rkl1: RKL1 of the same paper (eqs. 9-12), whose stability
 * polynomial is the Legendre polynomial P_s(1 - w1 tau lambda):
 *   w1 = 2/(s^2 + s),  Y1 = Y0 + w1 tau L(Y0),
 *   Yj = mu_j Y_{j-1} + nu_j Y_{j-2} + mu_j w1 tau L(Y_{j-1}),  mu_j = (2j - 1)/j, nu_j = -(j - 1)/j
 * First order, stable for tau lambda <= s^2 + s: twice RKL2's reach for the same s,
 * so ~1/sqrt(2) of its stages; its error is measured in docs/performance.md (#17).
 */
static double rkl2_b(int j) { return j < 2 ? 1.0 / 3.0 : (double)(j * j + j - 2) / (2.0 * j * (j + 1)); }

/* L(u): the built matrix for the morris form, the pair loop for monaghan */
static void viscous_rate(struct sim *s, double *lu, double *lv)
{
    if (s->par.viscous_form == VISCOUS_MORRIS)
        sph_viscous_apply_built(s, lu, lv);
    else
        sph_viscous_apply(s, lu, lv);
}

static void viscous_substep(struct sim *s, double tau)
{
    struct integ *w = s->integ;
    const int g = s->pt.n_ghost, nf = s->pt.n_fluid;
    double t0 = wall_time();
    double *y0u = w->sts[0], *y0v = w->sts[1], *l0u = w->sts[2], *l0v = w->sts[3];
    double *ym2u = w->sts[4], *ym2v = w->sts[5];
    /* Y_{j-1} lives in the particle velocities themselves, where the next
     * application and the ghost update read it: no copy in and out per stage (two
     * serial memcpy of the fluid velocities, a few % of a 2-thread stage) */
    double *ym1u = s->pt.u + g, *ym1v = s->pt.v + g;
    double *lu = s->k.du, *lv = s->k.dv; /* scratch: the inviscid rates are not needed here */
    memcpy(y0u, s->pt.u + g, (size_t)nf * sizeof(double));
    memcpy(y0v, s->pt.v + g, (size_t)nf * sizeof(double));
    boundary_update_velocity(s);
    /* the second half-step of a step and the first of the next one meet at the same
     * positions, volumes and viscosities: their matrix (and Gershgorin bounds) is the
     * same bits, built once; a sort, the outflow, a clamp or a new evaluation rebuild it */
    struct visc_matrix *vm = &s->vm;
    if (s->par.viscous_form == VISCOUS_MORRIS &&
        !(vm->built && vm->built_version == s->state_version && vm->built_evals == s->n_evals)) {
        sph_viscous_build(s);
        vm->built = 1;
        vm->built_version = s->state_version;
        vm->built_evals = s->n_evals;
    }
    viscous_rate(s, l0u, l0v);
    double lam = 0.0;
    for (int k = 0; k < nf; k++)
        if (s->gersh[k] > lam)
            lam = s->gersh[k];
    const int rkl1 = s->par.sts == STS_RKL1;
    /* stages: the smallest s with tau lambda / safety within the scheme's reach,
     * RKL2 (s^2 + s - 2)/2 (s >= 2), RKL1 s^2 + s (s >= 1) */
    const double need = (rkl1 ? 1.0 : 2.0) * tau * lam / s->par.c_visc;
    int st = rkl1 ? 1 : 2;
    const int off = rkl1 ? 0 : 2;
    while ((double)(st * st + st - off) < need && st < s->par.rkl2_max_stages)
        st++;
    w->last_stages = st;
    const double w1 = (rkl1 ? 2.0 : 4.0) / (double)(st * st + st - off);
    /* Y1 */
    const double mt1 = (rkl1 ? 1.0 : rkl2_b(1)) * w1 * tau;
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nf; k++) {
        ym2u[k] = y0u[k];
        ym2v[k] = y0v[k];
        ym1u[k] = y0u[k] + mt1 * l0u[k];
        ym1v[k] = y0v[k] + mt1 * l0v[k];
    }
    for (int j = 2; j <= st; j++) {
        double mu, nu, c0, mt, gt;
        if (rkl1) { /* the Legendre recursion: c0 = 1 - mu - nu = 0, no L(Y0) term */
            mu = (2.0 * j - 1.0) / j;
            nu = -(j - 1.0) / j;
            c0 = 0.0;
            mt = mu * w1 * tau;
            gt = 0.0;
        } else {
            const double bj = rkl2_b(j), bj1 = rkl2_b(j - 1), bj2 = rkl2_b(j - 2);
            mu = (2.0 * j - 1.0) / j * bj / bj1;
            nu = -(j - 1.0) / j * bj / bj2;
            c0 = 1.0 - mu - nu;
            mt = mu * w1 * tau;
            gt = -(1.0 - bj1) * mu * w1 * tau;
        }
        boundary_update_velocity(s);
        viscous_rate(s, lu, lv);
#pragma omp parallel for schedule(static)
        for (int k = 0; k < nf; k++) {
            double nu_ = mu * ym1u[k] + nu * ym2u[k] + c0 * y0u[k] + mt * lu[k] + gt * l0u[k];
            double nv_ = mu * ym1v[k] + nu * ym2v[k] + c0 * y0v[k] + mt * lv[k] + gt * l0v[k];
            ym2u[k] = ym1u[k];
            ym2v[k] = ym1v[k];
            ym1u[k] = nu_;
            ym1v[k] = nv_;
        }
    }
    boundary_update_velocity(s);
    s->timer[TIMER_VISCOUS] += wall_time() - t0;
}

/* Volumes, ghost values and lists at the current positions, for a viscous
 * sub-step; the viscosities stay as they are (frozen, from the last evaluation). */
static void prepare_frozen(struct sim *s)
{
    /* a viscous sub-step moves nothing: the first one of a step finds the values the
     * last one of the previous step left, unless particles were sorted or removed */
    if (s->mls_version == s->state_version && s->lists_valid)
        return;
    double t0 = wall_time();
    sim_update_lists(s, 0.0);
    /* after a wall clamp alone (no list rebuild: the version would have moved on),
     * densities and so volumes and pressures are those of the last update */
    if (!(s->mls_version == s->moved.from && s->state_version == s->moved.to && boundary_update_moved(s) == 0)) {
        sph_fluid_eos(s);
        boundary_update(s);
    }
    s->mls_version = s->state_version;
    s->timer[TIMER_BOUNDARY] += wall_time() - t0;
}

/*
 * The two viscous halves of a split step. With numerics.viscous_merge the second
 * half is not done at the end of the step but owed (visc_pending) and done by the
 * next step's first half as one sub-step over dt_n/2 + dt_{n+1}/2: both halves
 * would act at the same positions with the same frozen viscosities (change #12
 * shares their matrix already), so the splitting is the same, V(a) V(b) = V(a + b)
 * for the exact viscous flow, and only the RKL2 discretisation differs. The RKL2
 * stage count grows as the square root of the sub-step: one sub-step over dt costs
 * ~0.71x the stages of two over dt/2. Between steps the velocities then lack
 * V(visc_pending); what reads them (monitors, snapshots, final.h5) calls
 * integrator_sync_begin/end, which apply it to the velocities and take it back, so
 * that outputs never change the run; checkpoints save the owed velocities as they
 * are, with visc_pending, and a resumed run goes on in the same bits.
 */
/*
 * numerics.viscous_every = N (with the merge): the sub-step is done at the start of
 * every N-th step only (s->step a multiple of N), over all it owes, the halves of N
 * steps. The sequence V(N dt/2) [I(dt)]^N V(N dt/2) V(N dt/2) [I(dt)]^N ... is Strang
 * splitting with a macro-step of N steps, its inviscid part N leapfrog steps, and
 * the two halves merged as above; the stages of one sub-step over N dt are ~sqrt(N)
 * those over dt, so the viscous work per step falls as N^-1/2. The splitting error
 * grows as (N dt)^2: docs/performance.md measures what it does to the metrics. N = 1
 * gives the bits of the merge alone (0 + dt/2 is exact). The owed time and the step
 * count are in checkpoints, so a resumed run applies the sub-steps at the same steps.
 */
static void first_viscous_half(struct sim *s, double dt)
{
    struct integ *w = s->integ;
    const int every = s->par.viscous_every; /* > 1 only with the merge (params.c) */
    /* the lists and ghost values the step needs, as a sub-step would leave them (on
     * a resumed run's first step they are not there yet) */
    prepare_frozen(s);
    if (every > 1 && s->step % every != 0) {
        w->visc_pending += 0.5 * dt;
        return;
    }
    viscous_substep(s, w->visc_pending + 0.5 * dt);
    w->visc_pending = 0.0;
}

static void last_viscous_half(struct sim *s, double dt)
{
    if (s->par.viscous_merge) {
        struct integ *w = s->integ;
        w->visc_pending += 0.5 * dt;
        return;
    }
    prepare_frozen(s);
    viscous_substep(s, 0.5 * dt);
}

void integrator_sync_begin(struct sim *s)
{
    struct integ *w = s->integ;
    if (!w || w->synced || !(w->visc_pending > 0.0))
        return;
    const int g = s->pt.n_ghost, nf = s->pt.n_fluid;
    /* a resumed run can write a file before its first step: the work arrays may not
     * exist yet. acc[0..1] are scratch of an RK4 step only, free between steps */
    reserve(w, nf);
    memcpy(w->acc[0], s->pt.u + g, (size_t)nf * sizeof(double));
    memcpy(w->acc[1], s->pt.v + g, (size_t)nf * sizeof(double));
    const int stages = w->last_stages;
    prepare_frozen(s);
    viscous_substep(s, w->visc_pending);
    w->last_stages = stages;
    w->synced = 1;
}

void integrator_sync_end(struct sim *s)
{
    struct integ *w = s->integ;
    if (!w || !w->synced)
        return;
    const int g = s->pt.n_ghost, nf = s->pt.n_fluid;
    memcpy(s->pt.u + g, w->acc[0], (size_t)nf * sizeof(double));
    memcpy(s->pt.v + g, w->acc[1], (size_t)nf * sizeof(double));
    boundary_update_velocity(s);
    w->synced = 0;
}

/*
 * Strang splitting: V(dt/2), inviscid RK4 over dt, V(dt/2). dt comes from the
 * acoustic and body-force limits of the last RK4 stage of the previous step, and
 * both viscous halves use the viscosities of the last RK4 evaluation (for the first
 * half, that of the previous step): no evaluation is spent on statistics alone. The
 * lag is one stage (under one step) for dt and eta, which change on flow time scales.
 */
static void rk4_rkl2_step(struct sim *s, double t_stop)
{
    struct integ *w = s->integ;
    reserve(w, s->pt.n_fluid);
    if (!w->have_lag) {
        /* first step of the run: statistics and viscosities at y^0 */
        s->t_eval = s->t;
        sph_evaluate(s, EVAL_VISCOSITY);
        w->lag_umax = s->stats.umax;
        w->lag_amax = s->stats.amax;
        w->have_lag = 1;
    }
    s->stats.umax = w->lag_umax;
    s->stats.amax = w->lag_amax;
    double dt = clip_dt(s, timestep_compute(s, 0.0), t_stop);
    first_viscous_half(s, dt);
    rk4_advance(s, dt, 0, 0);
    w->lag_umax = s->stats.umax;
    w->lag_amax = s->stats.amax;
    s->t_eval = s->t + dt;
    last_viscous_half(s, dt);
    finish_step(s, dt, t_stop);
}

/* The rates of the last evaluation that the next leapfrog step starts from. */
static void leapfrog_keep_rates(struct sim *s)
{
    struct integ *w = s->integ;
    const int g = s->pt.n_ghost, nf = s->pt.n_fluid;
    double *fu = s->pt.fu + g, *fv = s->pt.fv + g, *fr = s->pt.frho + g;
    const double *du = s->k.du, *dv = s->k.dv, *dr = s->k.drho, *dd = s->k.ddiv;
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nf; k++) {
        fu[k] = du[k];
        fv[k] = dv[k];
        fr[k] = dr[k] - dd[k];
    }
    w->lag_umax = s->stats.umax;
    w->lag_amax = s->stats.amax;
    w->have_lag = 1;
}

/* u += c F (fluid), with F the carried acceleration */
static void leapfrog_kick(struct sim *s, double c)
{
    const int g = s->pt.n_ghost, nf = s->pt.n_fluid;
    double *u = s->pt.u + g, *v = s->pt.v + g;
    const double *fu = s->pt.fu + g, *fv = s->pt.fv + g;
#pragma omp parallel for schedule(static)
    for (int k = 0; k < nf; k++) {
        u[k] += c * fu[k];
        v[k] += c * fv[k];
    }
}

/*
 * Strang splitting as rk4_rkl2, the inviscid part by kick-drift-kick leapfrog with
 * one evaluation per step. With q = (r, rho) and the velocity u:
 *   u^{n+1/2} = u^n + dt/2 F^n
 *   rho^{n+1} = rho^n + dt [Dr^n + Du(r^n, u^{n+1/2})],  r^{n+1} = r^n + dt (u^{n+1/2} + du^n)
 *   F^{n+1}, Dr^{n+1}, du^{n+1} from one evaluation at (r^{n+1}, rho^{n+1}, u^{n+1/2} + dt/2 F^n)
 *   u^{n+1} = u^{n+1/2} + dt/2 F^{n+1}
 * F is the acceleration (pressure, shifting terms, gravity), Du the velocity
 * divergence part of the density rate (sph_velocity_divergence: one pair loop with
 * the kicked velocities) and Dr the rest (delta term, shifting terms). Because the
 * density sees the kicked velocity, the acoustic pair (rho, u) is staggered as in the
 * Stormer-Verlet scheme: stable for dt omega <= 2 with one evaluation, where RK4
 * needs four for dt omega <= 2.83. Positions are second order; the density's
 * rate is taken at r^n rather than r^{n+1/2}, a lag of half a step that does not
 * accumulate (the per-step errors telescope to dt/2 times the change of the rate).
 * The velocity-dependent parts of F (the shifting terms) and the viscosities use the
 * predicted velocity u^{n+1/2} + dt/2 F^n. F, Dr and du are carried from step to step
 * in the particle arrays (fu, fv, frho, sux, suy) and saved by checkpoints.
 */
static void leapfrog_rkl2_step(struct sim *s, double t_stop)
{
    struct integ *w = s->integ;
    reserve(w, s->pt.n_fluid);
    if (!w->have_lag) {
        s->t_eval = s->t;
        sph_evaluate(s, EVAL_VISCOSITY);
        s->mls_version = s->state_version;
        leapfrog_keep_rates(s);
    }
    s->stats.umax = w->lag_umax;
    s->stats.amax = w->lag_amax;
    double dt = clip_dt(s, timestep_compute(s, 0.0), t_stop);
    first_viscous_half(s, dt);

    double t0 = wall_time();
    leapfrog_kick(s, 0.5 * dt);
    boundary_update_velocity(s);
    s->timer[TIMER_INTEGRATE] += wall_time() - t0;
    sph_velocity_divergence(s, s->k.ddiv);
    t0 = wall_time();
    {
        const int g = s->pt.n_ghost, nf = s->pt.n_fluid;
        double *x = s->pt.x + g, *y = s->pt.y + g, *u = s->pt.u + g, *v = s->pt.v + g, *rho = s->pt.rho + g;
        double *uh = w->y0[2], *vh = w->y0[3];
        const double *sx = s->pt.sux + g, *sy = s->pt.suy + g, *fr = s->pt.frho + g, *dd = s->k.ddiv;
        const double *fu = s->pt.fu + g, *fv = s->pt.fv + g;
        const double h = 0.5 * dt;
#pragma omp parallel for schedule(static)
        for (int k = 0; k < nf; k++) {
            rho[k] += dt * (fr[k] + dd[k]);
            x[k] += dt * (u[k] + sx[k]);
            y[k] += dt * (v[k] + sy[k]);
            uh[k] = u[k];
            vh[k] = v[k];
            u[k] += h * fu[k]; /* predicted: for the velocity-dependent terms only */
            v[k] += h * fv[k];
        }
        s->state_version++;
        s->timer[TIMER_INTEGRATE] += wall_time() - t0;

        s->t_eval = s->t + dt;
        sph_evaluate(s, EVAL_VISCOSITY);
        s->mls_version = s->state_version; /* the ghosts are current: nothing moves until the next drift */
        leapfrog_keep_rates(s);

        t0 = wall_time();
#pragma omp parallel for schedule(static)
        for (int k = 0; k < nf; k++) {
            u[k] = uh[k] + h * fu[k];
            v[k] = vh[k] + h * fv[k];
        }
        s->timer[TIMER_INTEGRATE] += wall_time() - t0;
    }
    last_viscous_half(s, dt);
    finish_step(s, dt, t_stop);
}

void integrator_state(struct sim *s, struct integrator_state *st)
{
    struct integ *w = s->integ;
    memset(st, 0, sizeof *st);
    if (s->par.integrator == INTEGRATOR_RK4)
        return;
    const int g = s->pt.n_ghost, nf = s->pt.n_fluid;
    st->n_arrays = 1;
    st->array_name[0] = "eta";
    st->array[0] = s->pt.eta + g;
    if (s->par.integrator == INTEGRATOR_LEAPFROG_RKL2) {
        /* the carried rates and the shifting velocity of the last evaluation */
        static const char *const name[] = {"fu", "fv", "frho", "sux", "suy"};
        double *arr[] = {s->pt.fu, s->pt.fv, s->pt.frho, s->pt.sux, s->pt.suy};
        for (int a = 0; a < 5; a++) {
            st->array_name[1 + a] = name[a];
            st->array[1 + a] = arr[a] + g;
        }
        st->n_arrays = 6;
    }
    for (int a = 0; a < st->n_arrays; a++)
        st->array_len[a] = nf;
    st->n_scalars = 3;
    st->scalar_name[0] = "have_lag";
    st->scalar[0] = &w->have_lag;
    st->scalar_name[1] = "lag_umax";
    st->scalar[1] = &w->lag_umax;
    st->scalar_name[2] = "lag_amax";
    st->scalar[2] = &w->lag_amax;
    if (s->par.viscous_merge) {
        st->scalar_name[3] = "visc_pending";
        st->scalar[3] = &w->visc_pending;
        st->n_scalars = 4;
    }
}

void integrator_step(struct sim *s, double t_stop)
{
    switch (s->par.integrator) {
    case INTEGRATOR_RK4_RKL2:
        rk4_rkl2_step(s, t_stop);
        break;
    case INTEGRATOR_LEAPFROG_RKL2:
        leapfrog_rkl2_step(s, t_stop);
        break;
    case INTEGRATOR_RK4:
    default:
        rk4_step(s, t_stop);
        break;
    }
}

int integrator_last_stages(const struct sim *s)
{
    const struct integ *w = s->integ;
    return w ? w->last_stages : 0;
}
