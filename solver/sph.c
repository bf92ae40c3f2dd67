/* sph.c -- the delta-plus-SPH right-hand side; equations in sph.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "boundary.h"
#include "rheology.h"
#include "sim.h"
#include "sph.h"
#include "xalloc.h"

double sph_fluid_eos(struct sim *s)
{
    struct particles *pt = &s->pt;
    const struct params *par = &s->par;
    double umax2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : umax2)
    for (int i = pt->n_ghost; i < pt->n; i++) {
        pt->p[i] = eos_pressure(par, pt->rho[i]);
        pt->vol[i] = pt->m[i] / pt->rho[i];
        double u2 = pt->u[i] * pt->u[i] + pt->v[i] * pt->v[i];
        if (u2 > umax2)
            umax2 = u2;
    }
    return sqrt(umax2);
}

/* Smallest eigenvalue of the symmetric 2x2 [[a, b], [b, c]]. */
static inline double eig_min(double a, double b, double c)
{
    double m = 0.5 * (a + c), d = 0.5 * (a - c);
    return m - sqrt(d * d + b * b);
}

/* Strain rate of particle i from the sums G = sum (u_j - u_i) (x) grad W V and L. */
static inline double shear_rate(double gux, double guy, double gvx, double gvy, double l00, double l01,
                                double l11)
{
    /* grad u = G L (L symmetric) */
    double a00 = gux * l00 + guy * l01, a01 = gux * l01 + guy * l11;
    double a10 = gvx * l00 + gvy * l01, a11 = gvx * l01 + gvy * l11;
    double sxy = 0.5 * (a01 + a10);
    return sqrt(2.0 * (a00 * a00 + a11 * a11 + 2.0 * sxy * sxy));
}

/* The viscous term of pair (i, j) (sph.h): adds j's share of rho_i (du_i/dt)_visc to
 * (vx, vy), and of the Gershgorin row sums of the viscous operator (per velocity
 * component, times rho_i/2) to (gxs, gys). du, dv = u_i - u_j (u_j: viscous velocity). */
static inline void visc_pair(int monaghan, double ebar, double F, double vj, double dx, double dy, double r2,
                             double du, double dv, double *vx, double *vy, double *gxs, double *gys)
{
    if (monaghan) {
        const double proj = 8.0 * ebar * (du * dx + dv * dy) / r2 * F * vj;
        *vx += proj * dx;
        *vy += proj * dy;
        const double c = -8.0 * ebar * F * vj / r2, axy = fabs(dx * dy);
        *gxs += c * (dx * dx + axy);
        *gys += c * (dy * dy + axy);
    } else {
        const double c = 2.0 * ebar * F * vj;
        *vx += c * du;
        *vy += c * dv;
        *gxs -= c;
        *gys -= c;
    }
}

static inline double harmonic_mean(double a, double b)
{
    const double s = a + b;
    return s > 0.0 ? 2.0 * a * b / s : 0.0;
}

#define PAIR_INLINE static inline __attribute__((always_inline))

enum { CHUNK_MAX = 64 }; /* the gradients pass's chunk of pairs (grad_row) */

/* ------------------------------------------------------------ the pair cache (sim.h) */

static void pairs_reserve(struct sim *s)
{
    struct pair_cache *pc = &s->pc;
    const int nf = s->pt.n_fluid;
    if (nf + 1 > pc->cap_rows) {
        pc->cap_rows = nf + 1;
        pc->mid = xrealloc(pc->mid, (size_t)pc->cap_rows * sizeof(int));
        pc->end = xrealloc(pc->end, (size_t)pc->cap_rows * sizeof(int));
    }
    const size_t need = (size_t)s->nl_fluid.start[nf];
    if (need > pc->cap) {
        pc->cap = need + need / 4;
        pc->j = xrealloc(pc->j, pc->cap * sizeof(int));
        pc->f = xrealloc(pc->f, pc->cap * sizeof(double));
    }
}

/* The entries [e0, e1) of a fluid row's list that lie inside the support (r < 2h)
 * into the pair cache from slot `out`, with r^2 in pc.f for the caller to turn into
 * F; returns the next free slot. Branch-free: with the skin about a third of the entries
 * lie outside, in no order a branch predictor could learn, so every entry is written
 * and only the slot counter depends on the test. The slots written past the last
 * kept entry are below the row's list end, so they belong to this row. */
static inline int pairs_compact(const struct sim *s, const double xi, const double yi, const int e0, const int e1,
                                int out, const int li)
{
    const struct particles *pt = &s->pt;
    const int *restrict lj = s->nl_fluid.j;
    int *restrict cj = s->pc.j;
    double *restrict cf = s->pc.f;
    if (li >= 0) { /* levels (sim.h): the support of the pair's mean smoothing length */
        const double hi = level_h(s, li);
        for (int e = e0; e < e1; e++) {
            const int j = lj[e];
            const double dx = grid_dx(&s->grid, xi - pt->x[j]), dy = yi - pt->y[j];
            const double r2 = dx * dx + dy * dy, hij = 0.5 * (hi + level_h(s, j));
            cj[out] = j;
            cf[out] = r2;
            out += r2 < 4.0 * hij * hij;
        }
        return out;
    }
    const double rc2 = s->ker.rc2;
    for (int e = e0; e < e1; e++) {
        const int j = lj[e];
        const double dx = grid_dx(&s->grid, xi - pt->x[j]), dy = yi - pt->y[j];
        const double r2 = dx * dx + dy * dy;
        cj[out] = j;
        cf[out] = r2;
        out += r2 < rc2;
    }
    return out;
}

/* With levels (sim.h) particle i's index, whose smoothing length the pair loops read;
 * -1 on a uniform run (the loops' constant-kernel paths). */
static inline int level_of(const struct sim *s, int i) { return s->lv.n > 1 ? i : -1; }

/* The pairs of fluid row `row` (particle at xi, yi) inside the support, ghosts then
 * fluid, into the cache's slots of that row, with r^2 in pc.f (pairs_compact). */
static inline void pairs_select_row(struct sim *s, const int row, const double xi, const double yi)
{
    const struct nlist *nl = &s->nl_fluid;
    struct pair_cache *pc = &s->pc;
    const int li = level_of(s, s->pt.n_ghost + row);
    pc->mid[row] = pairs_compact(s, xi, yi, nl->start[row], nl->mid[row], nl->start[row], li);
    pc->end[row] = pairs_compact(s, xi, yi, nl->mid[row], nl->start[row + 1], pc->mid[row], li);
}

/* The cache's slots [e0, e1), which hold r^2 (pairs_compact), to F(r). A loop with
 * no gathers: the square roots and the kernel run four pairs to an AVX2 instruction
 * (-fno-math-errno lets sqrt be the instruction alone), the same operations on the
 * same operands as pair by pair, so the same bits. */
static inline void pairs_kernel(const struct sim *s, const int e0, const int e1, const int li)
{
    double *restrict cf = s->pc.f;
    const struct kernel *ker = &s->ker;
    if (li >= 0) {
        const int *restrict cj = s->pc.j;
        const double hi = level_h(s, li);
        for (int e = e0; e < e1; e++)
            cf[e] = kernel_f_ih(2.0 / (hi + level_h(s, cj[e])), sqrt(cf[e]));
        return;
    }
#pragma omp simd
    for (int e = e0; e < e1; e++)
        cf[e] = kernel_f(ker, sqrt(cf[e]));
}

/* Row `row` of the cache from its neighbour list at the current positions: the
 * same test and arithmetic as sph_gradients, so the same bits. */
static void pairs_fill_row(struct sim *s, int row)
{
    const struct particles *pt = &s->pt;
    const int i = pt->n_ghost + row;
    pairs_select_row(s, row, pt->x[i], pt->y[i]);
    pairs_kernel(s, s->nl_fluid.start[row], s->pc.end[row], level_of(s, i));
}

/* Make the cache hold the pairs of the current positions (lists must be valid). */
static void pairs_ensure(struct sim *s)
{
    struct pair_cache *pc = &s->pc;
    const struct moved_set *ms = &s->moved;
    if (pc->version == s->state_version)
        return;
    if (pc->version == ms->from && s->state_version == ms->to) {
        sim_levels_h(s);
        /* only the clamp moved particles: the rows holding one are its own and its
         * fluid neighbours' (the lists are symmetric) */
        const struct nlist *nl = &s->nl_fluid;
        const int g0 = s->pt.n_ghost;
        for (int k = 0; k < ms->n; k++) {
            const int row = ms->idx[k] - g0;
            pairs_fill_row(s, row);
            for (int e = nl->mid[row]; e < nl->start[row + 1]; e++)
                pairs_fill_row(s, nl->j[e] - g0);
            s->n_pair_rows += 1 + nl->start[row + 1] - nl->mid[row];
        }
    } else {
        pairs_reserve(s);
        sim_levels_h(s);
#pragma omp parallel for schedule(dynamic, 64)
        for (int row = 0; row < s->pt.n_fluid; row++)
            pairs_fill_row(s, row);
        s->n_pair_fills++;
    }
    pc->version = s->state_version;
}

/* Sums of the gradients pass for one particle. */
struct grad_acc {
    double b00, b01, b11, gsx, gsy, grx, gry, gux, guy, gvx, gvy, shx, shy;
};

/* Pass 1, the kernel of the pair cache's slots [e0, e1), which hold r^2
 * (pairs_compact): F(r) into pc.f for this pass and the ones that follow (sim.h), and
 * the shifting's factor 1 + R (W(r)/W(dx))^n into shf[e - e0]; vector loops as
 * pairs_kernel's. */
PAIR_INLINE void grad_kernel(const struct sim *s, const int e0, const int e1, double *restrict shf,
                             const int do_shift, const double inv_wdx, const double R, const double nexp,
                             const int li)
{
    double *restrict cf = s->pc.f;
    const struct kernel *ker = &s->ker;
    if (li >= 0) { /* levels (sim.h): the pair's kernel, and for the shifting its W at the
                    * pair's mean spacing */
        const int *restrict cj = s->pc.j;
        const double hi = level_h(s, li), di = level_dx(s, li);
        double hj[CHUNK_MAX];
        for (int e = e0; e < e1; e++) /* the gathers apart, so that the loop below vectorises */
            hj[e - e0] = level_h(s, cj[e]);
        if (do_shift) {
            double dj[CHUNK_MAX];
            for (int e = e0; e < e1; e++)
                dj[e - e0] = level_dx(s, cj[e]);
            if (nexp == 4.0) {
#pragma omp simd
                for (int e = e0; e < e1; e++) {
                    const double ih = 2.0 / (hi + hj[e - e0]), r = sqrt(cf[e]);
                    const double wr = kernel_w_ih(ih, r) / kernel_w_ih(ih, 0.5 * (di + dj[e - e0])), w2 = wr * wr;
                    shf[e - e0] = 1.0 + R * w2 * w2;
                    cf[e] = kernel_f_ih(ih, r);
                }
            } else {
                for (int e = e0; e < e1; e++) {
                    const double ih = 2.0 / (hi + hj[e - e0]), r = sqrt(cf[e]);
                    shf[e - e0] = 1.0 + R * pow(kernel_w_ih(ih, r) / kernel_w_ih(ih, 0.5 * (di + dj[e - e0])), nexp);
                    cf[e] = kernel_f_ih(ih, r);
                }
            }
        } else {
#pragma omp simd
            for (int e = e0; e < e1; e++)
                cf[e] = kernel_f_ih(2.0 / (hi + hj[e - e0]), sqrt(cf[e]));
        }
        return;
    }
    if (do_shift && nexp == 4.0) {
#pragma omp simd
        for (int e = e0; e < e1; e++) {
            const double r = sqrt(cf[e]);
            const double wr = kernel_w(ker, r) * inv_wdx, w2 = wr * wr;
            shf[e - e0] = 1.0 + R * w2 * w2;
            cf[e] = kernel_f(ker, r);
        }
    } else if (do_shift) { /* scalar: a vector pow (libmvec) need not round as pow does */
        for (int e = e0; e < e1; e++) {
            const double r = sqrt(cf[e]);
            shf[e - e0] = 1.0 + R * pow(kernel_w(ker, r) * inv_wdx, nexp);
            cf[e] = kernel_f(ker, r);
        }
    } else {
        pairs_kernel(s, e0, e1, -1);
    }
}

/* Pass 1, pair (i, j) of the pair cache's slot e, which holds j and F (grad_kernel);
 * sh is the shifting's factor of the pair; `ghost` is a constant in each caller's loop. */
PAIR_INLINE void grad_pair(const struct sim *s, struct grad_acc *a, const int e, const int ghost, const int strain,
                           const double xi, const double yi, const double ui, const double vi, const double rhoi,
                           const int do_shift, const double sh)
{
    const struct particles *pt = &s->pt;
    const int j = s->pc.j[e];
    const double dx = grid_dx(&s->grid, xi - pt->x[j]), dy = yi - pt->y[j];
    const double F = s->pc.f[e], vj = pt->vol[j];
    const double gwx = dx * F * vj, gwy = dy * F * vj; /* grad_i W_ij V_j */
    a->b00 -= dx * gwx;
    a->b01 -= dx * gwy;
    a->b11 -= dy * gwy;
    a->gsx += gwx;
    a->gsy += gwy;
    const double drho = pt->rho[j] - rhoi;
    a->grx += drho * gwx;
    a->gry += drho * gwy;
    if (strain) { /* the strain rate sees the no-slip (viscous) velocity of a ghost */
        const double du = (ghost ? pt->uw[j] : pt->u[j]) - ui, dv = (ghost ? pt->vw[j] : pt->v[j]) - vi;
        a->gux += du * gwx;
        a->guy += du * gwy;
        a->gvx += dv * gwx;
        a->gvy += dv * gwy;
    }
    if (do_shift) {
        a->shx += sh * gwx;
        a->shy += sh * gwy;
    }
}

/* Pass 1 over the cache's slots [e0, e1) of one row, in chunks: the kernel of a chunk
 * (grad_kernel), then its sums, ghosts (slots below mid) then fluid. */
PAIR_INLINE void grad_row(const struct sim *s, struct grad_acc *a, const int e0, const int mid, const int e1,
                          const int strain, const double xi, const double yi, const double ui, const double vi,
                          const double rhoi, const int do_shift, const double inv_wdx, const double R,
                          const double nexp, const int li)
{
    enum { CHUNK = CHUNK_MAX };
    double shf[CHUNK];
    for (int c0 = e0; c0 < e1; c0 += CHUNK) {
        const int c1 = c0 + CHUNK < e1 ? c0 + CHUNK : e1, cm = mid < c0 ? c0 : mid < c1 ? mid : c1;
        grad_kernel(s, c0, c1, shf, do_shift, inv_wdx, R, nexp, li);
        for (int e = c0; e < cm; e++)
            grad_pair(s, a, e, 1, strain, xi, yi, ui, vi, rhoi, do_shift, do_shift ? shf[e - c0] : 0.0);
        for (int e = cm; e < c1; e++)
            grad_pair(s, a, e, 0, strain, xi, yi, ui, vi, rhoi, do_shift, do_shift ? shf[e - c0] : 0.0);
    }
}

void sph_gradients(struct sim *s, double u_max, int strain)
{
    struct particles *pt = &s->pt;
    const struct params *par = &s->par;
    const struct kernel *ker = &s->ker;
    const struct nlist *nl = &s->nl_fluid;
    const int g0 = pt->n_ghost;
    const double shift_scale = -u_max * 2.0 * ker->h, shift_cap = 0.5 * u_max;
    const double inv_wdx = 1.0 / s->w_dx, R = par->shift_r, nexp = par->shift_n;
    const int do_shift = par->shifting && u_max > 0.0;
    struct pair_cache *pc = &s->pc;
    pairs_reserve(s);
    sim_levels_h(s);

#pragma omp parallel for schedule(dynamic, 64)
    for (int i = g0; i < pt->n; i++) {
        const double xi = pt->x[i], yi = pt->y[i], ui = pt->u[i], vi = pt->v[i], rhoi = pt->rho[i];
        struct grad_acc a = {0};
        const int row = i - g0;
        /* the pairs inside the support first, then their sums: the sums' loop has no
         * data-dependent branch (pairs_compact) */
        pairs_select_row(s, row, xi, yi);
        const int mid = pc->mid[row], end = pc->end[row], li = level_of(s, i);
        if (li >= 0)
            grad_row(s, &a, nl->start[row], mid, end, strain, xi, yi, ui, vi, rhoi, do_shift, inv_wdx, R, nexp, li);
        else if (strain)
            grad_row(s, &a, nl->start[row], mid, end, 1, xi, yi, ui, vi, rhoi, do_shift, inv_wdx, R, nexp, -1);
        else
            grad_row(s, &a, nl->start[row], mid, end, 0, xi, yi, ui, vi, rhoi, do_shift, inv_wdx, R, nexp, -1);
        const double lam = eig_min(a.b00, a.b01, a.b11);
        double l00 = 1, l01 = 0, l11 = 1;
        const double det = a.b00 * a.b11 - a.b01 * a.b01;
        if (lam >= 0.05 && det > 0.0) {
            l00 = a.b11 / det;
            l01 = -a.b01 / det;
            l11 = a.b00 / det;
        }
        pt->lambda[i] = lam;
        pt->grx[i] = l00 * a.grx + l01 * a.gry;
        pt->gry[i] = l01 * a.grx + l11 * a.gry;
        if (strain) {
            const double gd = shear_rate(a.gux, a.guy, a.gvx, a.gvy, l00, l01, l11);
            pt->gdot[i] = gd;
            pt->eta[i] = rheology_viscosity(&s->rheo, gd, pt->p[i]);
        }
        s->lmat[3 * row] = l00;
        s->lmat[3 * row + 1] = l01;
        s->lmat[3 * row + 2] = l11;

        double sx = 0, sy = 0;
        if (do_shift) {
            const double scale = li >= 0 ? shift_scale * (level_h(s, i) / ker->h) : shift_scale; /* 2 h_i U */
            sx = scale * a.shx;
            sy = scale * a.shy;
            double mag = sqrt(sx * sx + sy * sy);
            if (mag > shift_cap) {
                sx *= shift_cap / mag;
                sy *= shift_cap / mag;
            }
            if (par->shifting_surface) {
                if (lam < par->fs_lambda_surface && !par->surface_shift_tangential) {
                    sx = sy = 0.0;
                } else if (lam <= par->fs_lambda_inner) {
                    /* outward normal n = -L sum grad W V */
                    double nx = -(l00 * a.gsx + l01 * a.gsy), ny = -(l01 * a.gsx + l11 * a.gsy);
                    double nn = sqrt(nx * nx + ny * ny);
                    if (nn > 0.0) {
                        nx /= nn;
                        ny /= nn;
                        double sn = sx * nx + sy * ny;
                        if (sn >= 0.0) { /* keep only the tangential part */
                            sx -= sn * nx;
                            sy -= sn * ny;
                        }
                    }
                }
            }
        }
        pt->sux[i] = sx;
        pt->suy[i] = sy;
    }
    pc->version = s->state_version;
}

/* Sums of the rates pass for one particle. Terms linear in a quantity of particle i
 * are summed without it and multiplied once after the loop (sph_rates). */
struct rate_acc {
    double ax, ay;     /* -sum (P_i + P_j) grad W V */
    double div;        /* sum (u_j - u_i) . grad W V */
    double dj, di;     /* sum du_j . grad W V, sum du_i . grad W V */
    double rdj;        /* sum rho_j du_j . grad W V */
    double dsum;       /* delta-SPH sum D_i */
    double vx, vy, gxs, gys; /* viscous term and its Gershgorin sums */
    double ujdj, vjdj; /* sum u_j (du_j . grad W V) */
    double zx, zy;     /* levels: sum grad W V, and whether a neighbour has another smoothing length */
    int mixed;
};

/* Quantities of particle i the rates pass reads for every pair. */
struct rate_i {
    double xi, yi, ui, vi, rhoi, pi, sxi, syi, grxi, gryi, etai;
};

/* Pass 2, pair (i, j); `ghost` is a constant in each caller's loop. */
PAIR_INLINE void rate_pair(const struct sim *s, struct rate_acc *a, const struct rate_i *p, const int j,
                           const double F, const int ghost, const int viscous, const int monaghan, const int li)
{
    const struct particles *pt = &s->pt;
    const double dx = grid_dx(&s->grid, p->xi - pt->x[j]), dy = p->yi - pt->y[j];
    const double r2 = dx * dx + dy * dy;
    const double vj = pt->vol[j], FV = F * vj;
    const double gwx = dx * FV, gwy = dy * FV; /* grad_i W_ij V_j */
    const double uj = pt->u[j], vjv = pt->v[j], rhoj = pt->rho[j];
    /* pressure */
    const double pij = p->pi + pt->p[j];
    a->ax -= pij * gwx;
    a->ay -= pij * gwy;
    if (li >= 0) {
        a->zx += gwx;
        a->zy += gwy;
        a->mixed |= level_h(s, j) != level_h(s, li);
    }
    /* continuity: velocity divergence, and the shifting (ALE) terms */
    a->div += (uj - p->ui) * gwx + (vjv - p->vi) * gwy;
    a->di += p->sxi * gwx + p->syi * gwy;
    if (!ghost) { /* a ghost does not shift */
        const double dj = pt->sux[j] * gwx + pt->suy[j] * gwy;
        a->dj += dj;
        a->rdj += rhoj * dj;
        a->ujdj += uj * dj;
        a->vjdj += vjv * dj;
    }
    /* delta-SPH diffusion: psi_ij . grad W V with (r_j - r_i) . grad W V / r^2 = -F V */
    const double grxj = ghost ? p->grxi : pt->grx[j], gryj = ghost ? p->gryi : pt->gry[j];
    const double psi = (2.0 * (rhoj - p->rhoi) + (p->grxi + grxj) * dx + (p->gryi + gryj) * dy) * FV;
    if (li >= 0) /* levels: the pair's delta h_ij cs (sim.h) */
        a->dsum -= psi * ((level_h(s, li) + level_h(s, j)) * s->lv.half_inv_h);
    else
        a->dsum -= psi;
    /* viscous Laplacian, harmonic mean of the viscosities */
    if (viscous) {
        const double ebar = harmonic_mean(p->etai, ghost ? p->etai : pt->eta[j]);
        const double uwj = ghost ? pt->uw[j] : uj, vwj = ghost ? pt->vw[j] : vjv;
        visc_pair(monaghan, ebar, F, vj, dx, dy, r2, p->ui - uwj, p->vi - vwj, &a->vx, &a->vy, &a->gxs, &a->gys);
    }
}

void sph_rates(struct sim *s, int viscous)
{
    struct particles *pt = &s->pt;
    const struct params *par = &s->par;
    const struct kernel *ker = &s->ker;
    const struct nlist *nl = &s->nl_fluid;
    const int g0 = pt->n_ghost;
    const int monaghan = par->viscous_form == VISCOUS_MONAGHAN;
    const double dhc = par->delta * ker->h * par->cs;
    double gx, gy;
    sim_gravity(s, &gx, &gy);
    struct rates *k = &s->k;
    double amax2 = 0.0, vrate = 0.0, etamax = 0.0;
    pairs_ensure(s); /* a no-op after sph_gradients */
    const struct pair_cache *pc = &s->pc;

#pragma omp parallel for schedule(dynamic, 64) reduction(max : amax2, vrate, etamax)
    for (int i = g0; i < pt->n; i++) {
        const struct rate_i p = {pt->x[i], pt->y[i], pt->u[i],   pt->v[i],   pt->rho[i], pt->p[i],
                                 pt->sux[i], pt->suy[i], pt->grx[i], pt->gry[i], pt->eta[i]};
        struct rate_acc a = {0};
        const int row = i - g0;
        const int li = level_of(s, i);
        if (li >= 0) {
            for (int e = nl->start[row]; e < pc->mid[row]; e++)
                rate_pair(s, &a, &p, pc->j[e], pc->f[e], 1, viscous, monaghan, li);
            for (int e = pc->mid[row]; e < pc->end[row]; e++)
                rate_pair(s, &a, &p, pc->j[e], pc->f[e], 0, viscous, monaghan, li);
        } else if (viscous) {
            for (int e = nl->start[row]; e < pc->mid[row]; e++)
                rate_pair(s, &a, &p, pc->j[e], pc->f[e], 1, 1, monaghan, -1);
            for (int e = pc->mid[row]; e < pc->end[row]; e++)
                rate_pair(s, &a, &p, pc->j[e], pc->f[e], 0, 1, monaghan, -1);
        } else {
            for (int e = nl->start[row]; e < pc->mid[row]; e++)
                rate_pair(s, &a, &p, pc->j[e], pc->f[e], 1, 0, 0, -1);
            for (int e = pc->mid[row]; e < pc->end[row]; e++)
                rate_pair(s, &a, &p, pc->j[e], pc->f[e], 0, 0, 0, -1);
        }
        if (li >= 0 && a.mixed && pt->lambda[i] >= par->fs_lambda_inner) {
            /* levels, where h varies within the support (the lattices' junction, the
             * graded band): the pressure term in the difference
             * form -sum (P_j - P_i) grad W V, which a constant pressure leaves at rest.
             * The sum form's error 2 P_i sum grad W V vanishes on one lattice by symmetry
             * but not at the junction of two, where the lattice sums' quadrature errors
             * (1e-3 at h/dx = 2) differ: measured on the refined tank at t = 0, it pulled
             * the two sides together at 2 % of g (sim.h). Interior particles only: at a free
             * surface the difference form lets the surface tear (tensile instability). */
            const double dpx = -a.ax - 2.0 * p.pi * a.zx, dpy = -a.ay - 2.0 * p.pi * a.zy; /* sum (P_j - P_i) grad W V */
            const double *l = s->lmat + 3 * row;
            a.ax = -(l[0] * dpx + l[1] * dpy);
            a.ay = -(l[1] * dpx + l[2] * dpy);
        }
        const double inv_rho = 1.0 / p.rhoi;
        /* ALE terms: sum [u_j d_j + u_i d_i] - u_i sum (d_j - d_i) = sum u_j d_j + u_i (2 di - dj) */
        const double ale = 2.0 * a.di - a.dj;
        const double du = (a.ax + a.vx) * inv_rho + a.ujdj + p.ui * ale + gx;
        const double dv = (a.ay + a.vy) * inv_rho + a.vjdj + p.vi * ale + gy;
        k->du[row] = du;
        k->dv[row] = dv;
        /* -rho_i sum [(u_j + du_j) - (u_i + du_i)] . grad W V + sum (rho_j du_j + rho_i du_i) . grad W V */
        k->drho[row] = -p.rhoi * (a.div + a.dj - a.di) + a.rdj + p.rhoi * a.di + dhc * a.dsum;
        k->ddiv[row] = -p.rhoi * a.div;
        k->dx[row] = p.ui + p.sxi;
        k->dy[row] = p.vi + p.syi;
        double a2 = du * du + dv * dv;
        if (a2 > amax2)
            amax2 = a2;
        double gr = 2.0 * (a.gxs > a.gys ? a.gxs : a.gys) * inv_rho; /* Gershgorin: centre + radius */
        s->gersh[row] = gr;
        if (gr > vrate)
            vrate = gr;
        if (p.etai > etamax)
            etamax = p.etai;
    }
    s->stats.amax = sqrt(amax2);
    s->stats.visc_rate = vrate;
    s->stats.eta_max = etamax;
}

/* The continuity equation's velocity part alone, for the current velocities at
 * frozen positions and volumes; the same pair arithmetic as rate_pair's div sum. */
PAIR_INLINE double div_pair(const struct sim *s, const int j, const double F, const double xi, const double yi,
                            const double ui, const double vi)
{
    const struct particles *pt = &s->pt;
    const double dx = grid_dx(&s->grid, xi - pt->x[j]), dy = yi - pt->y[j];
    const double FV = F * pt->vol[j];
    return (pt->u[j] - ui) * (dx * FV) + (pt->v[j] - vi) * (dy * FV);
}

void sph_velocity_divergence(struct sim *s, double *out)
{
    const struct particles *pt = &s->pt;
    const struct nlist *nl = &s->nl_fluid;
    const int g0 = pt->n_ghost;
    double t0 = wall_time();
    pairs_ensure(s);
    const struct pair_cache *pc = &s->pc;
#pragma omp parallel for schedule(dynamic, 64)
    for (int i = g0; i < pt->n; i++) {
        const double xi = pt->x[i], yi = pt->y[i], ui = pt->u[i], vi = pt->v[i];
        const int row = i - g0;
        double div = 0.0;
        for (int e = nl->start[row]; e < pc->end[row]; e++)
            div += div_pair(s, pc->j[e], pc->f[e], xi, yi, ui, vi);
        out[row] = -pt->rho[i] * div;
    }
    s->timer[TIMER_RATES] += wall_time() - t0;
}

void sph_evaluate(struct sim *s, int flags)
{
    const int viscous = flags & EVAL_VISCOUS;
    double t0 = wall_time();
    sim_update_lists(s, 0.0);
    double t1 = wall_time();
    double umax = sph_fluid_eos(s);
    s->stats.umax = umax;
    boundary_update(s);
    double t2 = wall_time();
    sph_gradients(s, s->par.shift_umax > 0.0 ? s->par.shift_umax : umax, (flags & (EVAL_VISCOUS | EVAL_VISCOSITY)) != 0);
    double t3 = wall_time();
    sph_rates(s, viscous);
    double t4 = wall_time();
    s->timer[TIMER_NEIGHBOUR] += t1 - t0;
    s->timer[TIMER_BOUNDARY] += t2 - t1;
    s->timer[TIMER_GRADIENTS] += t3 - t2;
    s->timer[TIMER_RATES] += t4 - t3;
    s->n_evals++;
}

void sph_viscous_apply(struct sim *s, double *dudt, double *dvdt)
{
    struct particles *pt = &s->pt;
    const struct kernel *ker = &s->ker;
    const struct nlist *nl = &s->nl_fluid;
    const int g0 = pt->n_ghost;
    const int monaghan = s->par.viscous_form == VISCOUS_MONAGHAN;
    sim_levels_h(s);
#pragma omp parallel for schedule(static)
    for (int i = g0; i < pt->n; i++) {
        const double xi = pt->x[i], yi = pt->y[i], ui = pt->u[i], vi = pt->v[i], etai = pt->eta[i];
        double vx = 0, vy = 0, gxs = 0, gys = 0;
        const int row = i - g0, li = level_of(s, i);
        for (int e = nl->start[row]; e < nl->start[row + 1]; e++) {
            const int j = nl->j[e];
            const double dx = grid_dx(&s->grid, xi - pt->x[j]), dy = yi - pt->y[j];
            const double r2 = dx * dx + dy * dy;
            const struct kernel kij = li >= 0 ? kernel_make(0.5 * (level_h(s, li) + level_h(s, j))) : *ker;
            const struct kernel *kk = &kij;
            if (r2 >= kk->rc2)
                continue;
            const int ghost = j < g0;
            const double ebar = harmonic_mean(etai, ghost ? etai : pt->eta[j]);
            const double uj = ghost ? pt->uw[j] : pt->u[j], vj_ = ghost ? pt->vw[j] : pt->v[j];
            visc_pair(monaghan, ebar, kernel_f(kk, sqrt(r2)), pt->vol[j], dx, dy, r2, ui - uj, vi - vj_, &vx, &vy,
                      &gxs, &gys);
        }
        dudt[row] = vx / pt->rho[i];
        dvdt[row] = vy / pt->rho[i];
        s->gersh[row] = 2.0 * (gxs > gys ? gxs : gys) / pt->rho[i];
    }
    s->n_visc_evals++;
}

void sph_viscous_build(struct sim *s)
{
    struct particles *pt = &s->pt;
    const struct nlist *nl = &s->nl_fluid;
    struct visc_matrix *vm = &s->vm;
    const int g0 = pt->n_ghost, nf = pt->n_fluid;
    if (nf + 1 > vm->cap_rows) {
        free(vm->start);
        free(vm->mid);
        free(vm->end);
        vm->cap_rows = nf + 1;
        vm->start = xmalloc((size_t)vm->cap_rows * sizeof(int));
        vm->mid = xmalloc((size_t)vm->cap_rows * sizeof(int));
        vm->end = xmalloc((size_t)vm->cap_rows * sizeof(int));
    }
    pairs_ensure(s);
    const struct pair_cache *pc = &s->pc;
    /* Rows are packed end to end: in the pair cache a row keeps the slots of its
     * neighbour list, and with the skin a fraction 1 - (2h / rc)^2 of them (about 31 %
     * at 0.4 h) lie beyond 2h and are unused. Packed, the matrix the sub-steps stream
     * through at every viscous stage is that much smaller, which matters once it no
     * longer fits the caches (a wider skin: docs/performance.md #16). The entries and
     * their order within a row are the cache's, so the sums are the same bits. */
    size_t n = 0;
    for (int row = 0; row < nf; row++) {
        vm->start[row] = (int)n;
        vm->mid[row] = (int)n + (pc->mid[row] - nl->start[row]);
        n += (size_t)(pc->end[row] - nl->start[row]);
        vm->end[row] = (int)n;
    }
    if (n > vm->cap) {
        free(vm->j);
        free(vm->c);
        vm->cap = n + n / 4;
        vm->j = xmalloc(vm->cap * sizeof(int));
        vm->c = xmalloc(vm->cap * sizeof(double));
    }
#pragma omp parallel for schedule(dynamic, 64)
    for (int i = g0; i < pt->n; i++) {
        const int row = i - g0;
        const double etai = pt->eta[i], inv_rho = 1.0 / pt->rho[i];
        double sum = 0.0;
        const int shift = vm->start[row] - nl->start[row];
        for (int e = nl->start[row]; e < pc->end[row]; e++) {
            const int j = pc->j[e];
            const double ebar = harmonic_mean(etai, j < g0 ? etai : pt->eta[j]);
            const double c = 2.0 * ebar * pc->f[e] * pt->vol[j] * inv_rho;
            vm->j[e + shift] = j;
            vm->c[e + shift] = c;
            sum -= c;
        }
        s->gersh[row] = 2.0 * sum;
    }
    vm->rows = nf;
}

void sph_viscous_apply_built(struct sim *s, double *dudt, double *dvdt)
{
    const struct particles *pt = &s->pt;
    const struct visc_matrix *vm = &s->vm;
    const int g0 = pt->n_ghost;
#pragma omp parallel for schedule(static)
    for (int row = 0; row < vm->rows; row++) {
        const double ui = pt->u[g0 + row], vi = pt->v[g0 + row];
        double ax = 0.0, ay = 0.0;
        for (int e = vm->start[row]; e < vm->mid[row]; e++) { /* ghosts: their no-slip velocity */
            const int j = vm->j[e];
            ax += vm->c[e] * (ui - pt->uw[j]);
            ay += vm->c[e] * (vi - pt->vw[j]);
        }
        for (int e = vm->mid[row]; e < vm->end[row]; e++) {
            const int j = vm->j[e];
            ax += vm->c[e] * (ui - pt->u[j]);
            ay += vm->c[e] * (vi - pt->v[j]);
        }
        dudt[row] = ax;
        dvdt[row] = ay;
    }
    s->n_visc_evals++;
}
