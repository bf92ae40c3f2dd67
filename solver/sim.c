/* sim.c -- set-up of a run and the work that follows every step; see sim.h. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "boundary.h"
#include "integrator.h"
#include "scene.h"
#include "sim.h"
#include "timestep.h"
#include "xalloc.h"

double wall_time(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void rates_reserve(struct rates *k, int n)
{
    if (n <= k->cap)
        return;
    double **f[6] = {&k->dx, &k->dy, &k->du, &k->dv, &k->drho, &k->ddiv};
    for (int c = 0; c < 6; c++) {
        free(*f[c]);
        *f[c] = xmalloc((size_t)n * sizeof(double));
    }
    k->cap = n;
}

/* Parts that depend only on the parameters. */
static void sim_setup_common(struct sim *s, const struct params *par)
{
    s->par = *par;
    s->ker = kernel_make(par->h);
    s->rheo = rheology_make(&par->rheo);
    s->rc = 2.0 * par->h + par->skin_over_h * par->h;
    grid_init(&s->grid, par->dom_x0, par->dom_x1, par->dom_y0, par->dom_y1, s->rc, par->periodic_x);
    s->mls_det_ref = boundary_mls_det_ref(&s->ker, par->dx);
    s->mls_sum_ref = boundary_kernel_sum_ref(&s->ker, par->dx);
    s->w_dx = kernel_w(&s->ker, par->dx);
    struct levels *lv = &s->lv;
    lv->n = par->refine ? 2 : 1;
    lv->band = 2.0 * par->h; /* one coarse kernel support */
    lv->half_inv_h = 0.5 / par->h;
    lv->split_depth = 0.5 * par->h; /* an eighth of the band: h_ij there within 6 % of h */
    const double tol = 1e-9;
    lv->edge[0] = par->rz_x0 <= par->dom_x0 + tol ? -INFINITY : par->rz_x0;
    lv->edge[1] = par->rz_x1 >= par->dom_x1 - tol ? INFINITY : par->rz_x1;
    lv->edge[2] = par->rz_y0 <= par->dom_y0 + tol ? -INFINITY : par->rz_y0;
    lv->edge[3] = par->rz_y1 >= par->dom_y1 - tol ? INFINITY : par->rz_y1;
    const struct kernel kf = kernel_make(0.5 * par->h);
    lv->mls_det_ref[0] = s->mls_det_ref;
    lv->mls_sum_ref[0] = s->mls_sum_ref;
    lv->mls_det_ref[1] = boundary_mls_det_ref(&kf, 0.5 * par->dx);
    lv->mls_sum_ref[1] = boundary_kernel_sum_ref(&kf, 0.5 * par->dx);
    lv->m_split = 0.5 * par->rho0 * par->dx * par->dx;
    s->rho_min = par->rho0 * (1.0 - par->rho_band);
    s->rho_max = par->rho0 * (1.0 + par->rho_band);
}

int sim_init(struct sim *s, const struct params *par, char *msg, size_t n)
{
    memset(s, 0, sizeof *s);
    sim_setup_common(s, par);
    if (scene_build(s, msg, n))
        return -1;
    sim_prepare(s);
    return 0;
}

void sim_prepare(struct sim *s)
{
    if (!s->grid.start)
        sim_setup_common(s, &s->par);
    int cap = s->pt.cap;
    s->xb = xmalloc((size_t)cap * sizeof(double));
    s->yb = xmalloc((size_t)cap * sizeof(double));
    s->gersh = xmalloc((size_t)cap * sizeof(double));
    s->lmat = xmalloc(3 * (size_t)cap * sizeof(double));
    rates_reserve(&s->k, cap);
    s->lists_valid = 0;
    s->state_version = 1;
    s->mls_version = 0;
    const char *partial = getenv("DFSPH_PARTIAL");
    s->moved.partial = !(partial && strcmp(partial, "off") == 0);
    s->moved.from = -1;
    integrator_init(s);
}

void sim_free(struct sim *s)
{
    integrator_free(s);
    particles_free(&s->pt);
    grid_free(&s->grid);
    nlist_free(&s->nl_fluid);
    nlist_free(&s->nl_ghost);
    free(s->xb);
    free(s->yb);
    free(s->gersh);
    free(s->lmat);
    free(s->mls_w);
    free(s->mls_j);
    free(s->mls_b);
    free(s->mls_end);
    free(s->ghost_free_slip);
    free(s->lv.lev);
    free(s->lv.h);
    free(s->vm.start);
    free(s->vm.mid);
    free(s->vm.end);
    free(s->vm.j);
    free(s->vm.c);
    free(s->pc.mid);
    free(s->pc.end);
    free(s->pc.j);
    free(s->pc.f);
    free(s->moved.idx);
    free(s->moved.flag);
    free(s->moved.cand);
    double **f[6] = {&s->k.dx, &s->k.dy, &s->k.du, &s->k.dv, &s->k.drho, &s->k.ddiv};
    for (int c = 0; c < 6; c++)
        free(*f[c]);
    memset(s, 0, sizeof *s);
}

/* Every particle's level from its mass (struct levels). */
static void sim_levels_update(struct sim *s)
{
    struct levels *lv = &s->lv;
    const struct particles *pt = &s->pt;
    if (lv->n == 1)
        return;
    if (pt->cap > lv->cap) {
        lv->cap = pt->cap;
        lv->lev = xrealloc(lv->lev, (size_t)lv->cap);
        lv->h = xrealloc(lv->h, (size_t)lv->cap * sizeof(double));
    }
    for (int i = 0; i < pt->n; i++)
        lv->lev[i] = pt->m[i] < lv->m_split;
    sim_levels_h(s);
}

void sim_levels_h(struct sim *s)
{
    if (s->lv.n == 1)
        return;
    const int n = s->pt.n;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < n; i++)
        s->lv.h[i] = level_h_at(s, i);
}

static void grow(double **a, size_t n)
{
    *a = xrealloc(*a, n * sizeof(double));
}

void sim_reserve(struct sim *s, int cap)
{
    struct particles *pt = &s->pt;
    if (cap <= pt->cap)
        return;
    cap += cap / 4;
    particles_grow(pt, cap);
    grow(&s->xb, (size_t)cap);
    grow(&s->yb, (size_t)cap);
    grow(&s->gersh, (size_t)cap);
    grow(&s->lmat, 3 * (size_t)cap);
    rates_reserve(&s->k, cap);
    sim_levels_update(s);
}

/* Split every coarse fluid particle inside the refinement zone into four on the fine
 * lattice around it (struct levels): in index order, so the same bits on any number of
 * threads; once the deepest is lv.split_depth inside (struct levels: batches). A child
 * that lands inside a solid is put back by the wall clamp after it. */
static void split_entering(struct sim *s)
{
    struct particles *pt = &s->pt;
    const struct params *par = &s->par;
    if (!par->refine)
        return;
    const double m_split = s->lv.m_split;
    int count = 0;
    double deepest = -INFINITY;
    for (int i = pt->n_ghost; i < pt->n; i++)
        if (pt->m[i] >= m_split && sim_in_zone(par, pt->x[i], pt->y[i])) {
            count++;
            deepest = fmax(deepest, level_depth(&s->lv, pt->x[i], pt->y[i]));
        }
    if (!count || deepest < s->lv.split_depth)
        return;
    sim_reserve(s, pt->n + 3 * count);
    const double d = 0.25 * par->dx;
    static const double ox[4] = {-1, 1, -1, 1}, oy[4] = {-1, -1, 1, 1};
    const int n0 = pt->n;
    int k = n0;
    for (int i = pt->n_ghost; i < n0; i++) {
        if (!(pt->m[i] >= m_split && sim_in_zone(par, pt->x[i], pt->y[i])))
            continue;
        const double x = pt->x[i], y = pt->y[i];
        pt->m[i] *= 0.25;
        pt->vol[i] = pt->m[i] / pt->rho[i];
        for (int c = 1; c < 4; c++, k++) {
            particles_copy(pt, k, i);
            pt->x[k] = x + ox[c] * d;
            pt->y[k] = y + oy[c] * d;
            pt->id[k] = s->next_id++;
        }
        pt->x[i] = x + ox[0] * d;
        pt->y[i] = y + oy[0] * d;
    }
    pt->n = k;
    pt->n_fluid = k - pt->n_ghost;
    s->n_split += count;
    s->lists_valid = 0;
    s->state_version++;
    s->moved.from = -1;
}

/* A fine particle of merge_leaving: its cell of the coarse lattice, and its index. */
struct merge_cand {
    int64_t cell;
    int i;
};

static int cmp_merge_cand(const void *a, const void *b)
{
    const struct merge_cand *p = a, *q = b;
    if (p->cell != q->cell)
        return p->cell < q->cell ? -1 : 1;
    return (p->i > q->i) - (p->i < q->i);
}

/* Merge the fine fluid particles that have left the refinement zone (struct levels,
 * resolution.refine_merge). Serial, in (cell, index) order: the same bits on any
 * number of threads. */
static void merge_leaving(struct sim *s)
{
    struct particles *pt = &s->pt;
    const struct params *par = &s->par;
    if (!par->refine || !par->refine_merge)
        return;
    const double m_split = s->lv.m_split, out = s->lv.band;
    const int g = pt->n_ghost, nf = pt->n_fluid;
    int count = 0;
    double farthest = INFINITY;
    for (int i = g; i < pt->n; i++)
        if (pt->m[i] < m_split) {
            const double d = level_depth(&s->lv, pt->x[i], pt->y[i]);
            if (d <= -out) {
                count++;
                farthest = fmin(farthest, d);
            }
        }
    if (count < 2 || farthest > -(out + s->lv.split_depth))
        return;
    struct merge_cand *c = xmalloc((size_t)count * sizeof *c);
    const int64_t ncx = (int64_t)ceil((par->dom_x1 - par->dom_x0) / par->dx) + 2;
    int n = 0;
    for (int i = g; i < pt->n; i++)
        if (pt->m[i] < m_split && level_depth(&s->lv, pt->x[i], pt->y[i]) <= -out) {
            const int64_t cx = (int64_t)floor((pt->x[i] - par->dom_x0) / par->dx) + 1;
            const int64_t cy = (int64_t)floor((pt->y[i] - par->dom_y0) / par->dx) + 1;
            c[n].cell = cy * ncx + cx;
            c[n++].i = i;
        }
    qsort(c, (size_t)n, sizeof *c, cmp_merge_cand);
    unsigned char *keep = xmalloc((size_t)nf);
    memset(keep, 1, (size_t)nf);
    int64_t merged = 0;
    for (int a = 0; a < n;) {
        int b = a + 1;
        while (b < n && c[b].cell == c[a].cell)
            b++;
        if (b - a >= 2) {
            const int i0 = c[a].i;
            const double x0 = pt->x[i0], y0 = pt->y[i0];
            double m = 0, mx = 0, my = 0, mu = 0, mv = 0, vol = 0, mfu = 0, mfv = 0, mfr = 0, meta = 0, mgd = 0;
            for (int k = a; k < b; k++) {
                const int i = c[k].i;
                const double mi = pt->m[i];
                m += mi;
                mx += mi * grid_dx(&s->grid, pt->x[i] - x0);
                my += mi * (pt->y[i] - y0);
                mu += mi * pt->u[i];
                mv += mi * pt->v[i];
                vol += mi / pt->rho[i];
                mfu += mi * pt->fu[i];
                mfv += mi * pt->fv[i];
                mfr += mi * pt->frho[i];
                meta += mi * pt->eta[i];
                mgd += mi * pt->gdot[i];
                if (k > a)
                    keep[i - g] = 0;
            }
            pt->m[i0] = m;
            pt->x[i0] = x0 + mx / m;
            pt->y[i0] = y0 + my / m;
            pt->u[i0] = mu / m;
            pt->v[i0] = mv / m;
            pt->rho[i0] = m / vol;
            pt->vol[i0] = vol;
            pt->fu[i0] = mfu / m;
            pt->fv[i0] = mfv / m;
            pt->frho[i0] = mfr / m;
            /* the viscous sub-step at the start of the next step reads the viscosities
             * of the last evaluation (integrator.c, prepare_frozen) */
            pt->eta[i0] = meta / m;
            pt->gdot[i0] = mgd / m;
            merged += b - a;
            s->n_merge_groups++;
        }
        a = b;
    }
    free(c);
    if (merged) {
        particles_compact(pt, keep);
        s->n_merged += merged;
        s->lists_valid = 0;
        s->state_version++;
        s->moved.from = -1;
    }
    free(keep);
}

void sim_update_lists(struct sim *s, double margin)
{
    struct particles *pt = &s->pt;
    const int g = pt->n_ghost, nf = pt->n_fluid;
    const double half_skin = 0.5 * (s->rc - 2.0 * s->par.h) - margin;
    if (s->lists_valid && half_skin > 0.0) {
        double d2max = 0.0;
#pragma omp parallel for schedule(static) reduction(max : d2max)
        for (int k = 0; k < nf; k++) {
            double dx = grid_dx(&s->grid, pt->x[g + k] - s->xb[k]), dy = pt->y[g + k] - s->yb[k];
            double d2 = dx * dx + dy * dy;
            if (d2 > d2max)
                d2max = d2;
        }
        if (d2max < half_skin * half_skin)
            return;
    }
    sim_levels_update(s);
    grid_bin(&s->grid, pt->x, pt->y, pt->n);
    if (s->lv.n > 1) {
        /* levels: a pair's cut-off 2 h_ij + the skin, and a quarter skin more for the
         * growth of h_ij while its particles move by up to half the skin each (h grows by
         * at most h/2 over the band of 2h: sim.h) */
        const double skin = s->rc - 2.0 * s->par.h;
        const struct nlist_cut cf = {s->lv.h + g, s->lv.h, 1.25 * skin}, cg = {s->lv.h, s->lv.h, 1.25 * skin};
        nlist_build_cut(&s->nl_fluid, &s->grid, nf, pt->x + g, pt->y + g, g, pt->x, pt->y, 0, g, s->rc, &cf);
        nlist_build_cut(&s->nl_ghost, &s->grid, g, pt->ix, pt->iy, -1, pt->x, pt->y, g, g, s->rc, &cg);
    } else {
        nlist_build(&s->nl_fluid, &s->grid, nf, pt->x + g, pt->y + g, g, pt->x, pt->y, 0, g, s->rc);
        nlist_build(&s->nl_ghost, &s->grid, g, pt->ix, pt->iy, -1, pt->x, pt->y, g, g, s->rc);
    }
    memcpy(s->xb, pt->x + g, (size_t)nf * sizeof(double));
    memcpy(s->yb, pt->y + g, (size_t)nf * sizeof(double));
    s->lists_valid = 1;
    s->n_list_builds++;
    s->state_version++; /* new lists: the MLS weights are aligned with the old ones */
}

/* Reorder the fluid particles by cell (stable), for memory locality of the pair loops. */
static void sort_by_cell(struct sim *s)
{
    struct particles *pt = &s->pt;
    const int g = pt->n_ghost, nf = pt->n_fluid, nc = s->grid.ncx * s->grid.ncy;
    int *cell = xmalloc((size_t)nf * sizeof(int));
    int *count = xcalloc((size_t)nc + 1, sizeof(int));
    int *perm = xmalloc((size_t)nf * sizeof(int));
    for (int k = 0; k < nf; k++) {
        cell[k] = grid_cell(&s->grid, pt->x[g + k], pt->y[g + k]);
        count[cell[k] + 1]++;
    }
    for (int c = 0; c < nc; c++)
        count[c + 1] += count[c];
    for (int k = 0; k < nf; k++)
        perm[count[cell[k]]++] = k;
    particles_permute(pt, perm);
    s->state_version++;
    free(cell);
    free(count);
    free(perm);
    s->lists_valid = 0;
}

/* Remove the fluid particles past the outflow plane; count their mass. */
static void remove_outflow(struct sim *s)
{
    struct particles *pt = &s->pt;
    if (!(s->par.outflow_x < INFINITY))
        return;
    const int g = pt->n_ghost, nf = pt->n_fluid;
    /* with a refinement zone in batches, once one particle is h past the plane: each
     * removal invalidates the neighbour lists, and the zone's fine particles leave four
     * times as often (the 5 mm flume rebuilt its lists every 4 steps); a particle past
     * the plane has left the flume either way, and the rule reads positions alone */
    const double reach = s->par.refine ? s->par.outflow_x + s->par.h : s->par.outflow_x;
    int any = 0;
    for (int k = 0; k < nf && !any; k++)
        any = pt->x[g + k] > reach;
    if (!any)
        return;
    unsigned char *keep = xmalloc((size_t)nf);
    for (int k = 0; k < nf; k++) {
        keep[k] = !(pt->x[g + k] > s->par.outflow_x);
        if (!keep[k]) {
            s->mass_out += pt->m[g + k];
            s->n_out++;
        }
    }
    particles_compact(pt, keep);
    free(keep);
    s->lists_valid = 0;
    s->state_version++;
}

static void wrap_periodic(struct sim *s)
{
    if (!s->par.periodic_x)
        return;
    struct particles *pt = &s->pt;
    const double x0 = s->par.dom_x0, lx = s->par.dom_x1 - s->par.dom_x0;
    for (int i = pt->n_ghost; i < pt->n; i++) {
        if (pt->x[i] < x0)
            pt->x[i] += lx;
        else if (pt->x[i] >= x0 + lx)
            pt->x[i] -= lx;
    }
    s->state_version++;
}

static enum sim_status fail(struct sim *s, enum sim_status st, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
#include <stdarg.h>
static enum sim_status fail(struct sim *s, enum sim_status st, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->status_msg, sizeof s->status_msg, fmt, ap);
    va_end(ap);
    s->status = st;
    return st;
}

/* The state check's test of one particle: SIM_OK or why it is bad. */
static enum sim_status particle_state(const struct sim *s, int i)
{
    const struct particles *pt = &s->pt;
    const struct params *p = &s->par;
    if (!isfinite(pt->x[i]) || !isfinite(pt->y[i]) || !isfinite(pt->u[i]) || !isfinite(pt->v[i]) ||
        !isfinite(pt->rho[i]))
        return SIM_BLOWUP_NAN;
    if (pt->rho[i] < s->rho_min || pt->rho[i] > s->rho_max)
        return SIM_BLOWUP_DENSITY;
    if ((!p->periodic_x && (pt->x[i] < p->dom_x0 || pt->x[i] > p->dom_x1)) || pt->y[i] < p->dom_y0 ||
        pt->y[i] > p->dom_y1)
        return SIM_BLOWUP_ESCAPE;
    return SIM_OK;
}

static enum sim_status check_state(struct sim *s)
{
    const struct particles *pt = &s->pt;
    const struct params *p = &s->par;
    /* the first offending particle in index order (a min reduction, exact): the
     * report does not depend on threads. Parallel because it runs every step, where
     * a serial pass over the fluid showed in the 2-thread profile (docs/performance.md,
     * change #24) */
    int first = INT_MAX;
#pragma omp parallel for schedule(static) reduction(min : first)
    for (int i = pt->n_ghost; i < pt->n; i++)
        if (i < first && particle_state(s, i) != SIM_OK)
            first = i;
    const int bad = first < INT_MAX ? first : -1;
    const enum sim_status why = bad >= 0 ? particle_state(s, bad) : SIM_OK;
    if (bad >= 0) {
        const char *what = why == SIM_BLOWUP_NAN       ? "non-finite state"
                           : why == SIM_BLOWUP_DENSITY ? "density out of the sane band"
                                                       : "left the domain";
        return fail(s, why,
                    "%s: particle id %lld at (%.6g, %.6g) m, u = (%.4g, %.4g) m/s, rho/rho0 = %.4g (band %g) "
                    "at t = %.6g s, step %lld",
                    what, (long long)pt->id[bad], pt->x[bad], pt->y[bad], pt->u[bad], pt->v[bad],
                    pt->rho[bad] / p->rho0, p->rho_band, s->t, (long long)s->step);
    }
    if (s->dt < 1e-6 * s->ker.h / p->cs && s->dt_limit != DT_END)
        return fail(s, SIM_BLOWUP_DT, "time step collapsed to %.3g s (%s limit) at t = %.6g s, step %lld", s->dt,
                    dt_limit_name[s->dt_limit], s->t, (long long)s->step);
    return SIM_OK;
}

/* numerics.wall_clamp (sim.h). The moves are serial, in index order (only the scan
 * for candidates is parallel): the same bytes for any number of threads. Two
 * passes: a particle pushed out of one box into an overlapping one (a corner) is
 * pushed out of that one too. */
static void wall_clamp(struct sim *s)
{
    const struct params *p = &s->par;
    struct particles *pt = &s->pt;
    struct moved_set *ms = &s->moved;
    int moved = 0, listed = 1;
    ms->n = 0;
    ms->from = -1;
    /* Only a particle inside some solid at the start is ever moved (one pushed out
     * of a box into another was inside the first), so the serial passes below visit
     * the candidates alone, in index order: the same moves in the same order as
     * passes over every particle. The scan for them is the parallel part (the
     * passes over all particles showed in the 2-thread profile: docs/performance.md,
     * change #24). */
    const int g = pt->n_ghost, nf = pt->n_fluid;
    if (nf > ms->cap_cand) {
        free(ms->cand);
        ms->cand = xmalloc((size_t)nf * sizeof(int));
        ms->cap_cand = nf;
    }
    int *cand = ms->cand;
    int n_cand = 0;
#pragma omp parallel for schedule(static) reduction(+ : n_cand)
    for (int k = 0; k < nf; k++) {
        const double x = pt->x[g + k], y = pt->y[g + k];
        int in = 0;
        for (int b = 0; b < p->n_solids; b++) {
            const struct box *w = &p->solids[b];
            in |= w->enabled && x > w->x0 && x < w->x1 && y > w->y0 && y < w->y1;
        }
        cand[k] = in;
        n_cand += in;
    }
    if (n_cand == 0)
        return;
    /* the flags become the candidates' indices, in place (the write slot never passes
     * the read slot) */
    n_cand = 0;
    for (int k = 0; k < nf; k++)
        if (cand[k])
            cand[n_cand++] = g + k;
    for (int pass = 0; pass < 2; pass++)
        for (int b = 0; b < p->n_solids; b++) {
            const struct box *w = &p->solids[b];
            if (!w->enabled)
                continue;
            for (int c = 0; c < n_cand; c++) {
                const int i = cand[c];
                double x = pt->x[i], y = pt->y[i];
                if (!(x > w->x0 && x < w->x1 && y > w->y0 && y < w->y1))
                    continue;
                /* depth below each face; the nearest face is the one crossed */
                double d[4] = {x - w->x0, w->x1 - x, y - w->y0, w->y1 - y};
                int f = 0;
                for (int k = 1; k < 4; k++)
                    if (d[k] < d[f])
                        f = k;
                switch (f) {
                case 0: pt->x[i] = w->x0 - d[0]; if (pt->u[i] > 0.0) pt->u[i] = 0.0; break;
                case 1: pt->x[i] = w->x1 + d[1]; if (pt->u[i] < 0.0) pt->u[i] = 0.0; break;
                case 2: pt->y[i] = w->y0 - d[2]; if (pt->v[i] > 0.0) pt->v[i] = 0.0; break;
                default: pt->y[i] = w->y1 + d[3]; if (pt->v[i] < 0.0) pt->v[i] = 0.0; break;
                }
                moved++;
                if (ms->n == ms->cap) {
                    if (ms->cap >= pt->n_fluid) {
                        listed = 0; /* too many to list: nothing partial */
                        continue;
                    }
                    ms->cap = ms->cap ? 2 * ms->cap : 64;
                    ms->idx = xrealloc(ms->idx, (size_t)ms->cap * sizeof(int));
                }
                ms->idx[ms->n++] = i;
            }
        }
    if (moved) {
        s->n_wall_clamps += moved;
        ms->from = listed && ms->partial ? s->state_version : -1;
        s->state_version++;
        ms->to = s->state_version;
    }
}

enum sim_status sim_step(struct sim *s, double t_stop)
{
    if (s->step % s->par.sort_every == 0)
        sort_by_cell(s);
    integrator_step(s, t_stop);
    double t0 = wall_time();
    wrap_periodic(s);
    split_entering(s);
    merge_leaving(s);
    if (s->par.wall_clamp)
        wall_clamp(s);
    remove_outflow(s);
    s->timer[TIMER_INTEGRATE] += wall_time() - t0;
    return check_state(s);
}
