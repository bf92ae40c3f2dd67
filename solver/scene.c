/* scene.c -- fluid lattice, ghost layers and mirror points; see scene.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene.h"
#include "sim.h"

struct seg {
    double ax, ay, bx, by;
    int free_slip; /* of the solid whose face it is */
};

/* Lattice indices i with lo < (i + 1/2) dx < hi. */
static void lattice_range(double lo, double hi, double dx, long *i0, long *i1)
{
    *i0 = (long)floor(lo / dx - 0.5 + 1e-9) + 1;
    *i1 = (long)ceil(hi / dx - 0.5 - 1e-9) - 1;
}

/* The particles of coarse lattice point (x, y): itself, or inside the refinement zone
 * the four fine points of its cell, (x +- dx/4, y +- dx/4) (sim.h, levels). Writes
 * them to px, py and their spacing to *dxl; returns how many. */
static int cell_points(const struct params *p, double x, double y, double px[4], double py[4], double *dxl)
{
    if (!sim_in_zone(p, x, y)) {
        px[0] = x;
        py[0] = y;
        *dxl = p->dx;
        return 1;
    }
    const double d = 0.25 * p->dx;
    static const double ox[4] = {-1, 1, -1, 1}, oy[4] = {-1, -1, 1, 1};
    for (int c = 0; c < 4; c++) {
        px[c] = x + ox[c] * d;
        py[c] = y + oy[c] * d;
    }
    *dxl = 0.5 * p->dx;
    return 4;
}

static int in_box(const struct box *b, double x, double y)
{
    return x > b->x0 && x < b->x1 && y > b->y0 && y < b->y1;
}

/* Subtract [c0, c1] from a set of disjoint intervals. */
static int subtract(double (*iv)[2], int n, double c0, double c1)
{
    double out[2 * PARAMS_MAX_BOXES + 4][2];
    int m = 0;
    for (int k = 0; k < n; k++) {
        double a = iv[k][0], b = iv[k][1];
        if (c1 <= a || c0 >= b) {
            out[m][0] = a;
            out[m++][1] = b;
            continue;
        }
        if (c0 > a) {
            out[m][0] = a;
            out[m++][1] = c0;
        }
        if (c1 < b) {
            out[m][0] = c1;
            out[m++][1] = b;
        }
    }
    for (int k = 0; k < m; k++) {
        iv[k][0] = out[k][0];
        iv[k][1] = out[k][1];
    }
    return m;
}

/* The exposed surface: faces of enabled solids minus what other solids cover on their
 * outer side, minus faces whose outer side is outside the domain. */
static int exposed_segments(const struct params *p, struct seg *segs, int max)
{
    int ns = 0;
    const double tol = 1e-12;
    for (int a = 0; a < p->n_solids; a++) {
        const struct box *A = &p->solids[a];
        if (!A->enabled)
            continue;
        for (int face = 0; face < 4; face++) {
            /* face 0 left (x = x0, normal -x), 1 right, 2 bottom (y = y0, normal -y), 3 top */
            int vertical = face < 2;
            double pos = face == 0 ? A->x0 : face == 1 ? A->x1 : face == 2 ? A->y0 : A->y1;
            double sign = (face == 0 || face == 2) ? -1.0 : 1.0;
            if (vertical && p->periodic_x && (pos <= p->dom_x0 + tol || pos >= p->dom_x1 - tol))
                continue;
            if (face == 0 && pos <= p->dom_x0 + tol)
                continue;
            if (face == 1 && pos >= p->dom_x1 - tol)
                continue;
            if (face == 2 && pos <= p->dom_y0 + tol)
                continue;
            if (face == 3 && pos >= p->dom_y1 - tol)
                continue;
            double iv[2 * PARAMS_MAX_BOXES + 4][2];
            int n = 1;
            iv[0][0] = vertical ? A->y0 : A->x0;
            iv[0][1] = vertical ? A->y1 : A->x1;
            for (int b = 0; b < p->n_solids && n > 0; b++) {
                const struct box *B = &p->solids[b];
                if (b == a || !B->enabled)
                    continue;
                /* B covers the face where it holds points just outside it */
                double lo = vertical ? B->x0 : B->y0, hi = vertical ? B->x1 : B->y1;
                int covers = sign < 0 ? (lo < pos && hi >= pos) : (lo <= pos && hi > pos);
                if (covers)
                    n = subtract(iv, n, vertical ? B->y0 : B->x0, vertical ? B->y1 : B->x1);
            }
            for (int k = 0; k < n && ns < max; k++) {
                if (iv[k][1] - iv[k][0] <= tol)
                    continue;
                if (vertical)
                    segs[ns++] = (struct seg){pos, iv[k][0], pos, iv[k][1], A->free_slip};
                else
                    segs[ns++] = (struct seg){iv[k][0], pos, iv[k][1], pos, A->free_slip};
            }
        }
    }
    return ns;
}

static double nearest_on_seg(const struct seg *sg, double x, double y, double *px, double *py)
{
    double qx = x < fmin(sg->ax, sg->bx) ? fmin(sg->ax, sg->bx) : x > fmax(sg->ax, sg->bx) ? fmax(sg->ax, sg->bx) : x;
    double qy = y < fmin(sg->ay, sg->by) ? fmin(sg->ay, sg->by) : y > fmax(sg->ay, sg->by) ? fmax(sg->ay, sg->by) : y;
    *px = qx;
    *py = qy;
    return hypot(x - qx, y - qy);
}

int scene_inside_solid(const struct sim *s, double x, double y, double depth)
{
    const struct params *p = &s->par;
    for (int a = 0; a < p->n_solids; a++) {
        const struct box *A = &p->solids[a];
        if (A->enabled && x > A->x0 + depth && x < A->x1 - depth && y > A->y0 + depth && y < A->y1 - depth)
            return 1;
    }
    return 0;
}

struct ghost_tmp {
    double x, y, ix, iy, dxl; /* dxl: its spacing (dx, or dx/2 in the refinement zone) */
    int cell, free_slip;
};

static int cmp_ghost(const void *a, const void *b)
{
    const struct ghost_tmp *ga = a, *gb = b;
    if (ga->cell != gb->cell)
        return ga->cell < gb->cell ? -1 : 1;
    if (ga->y != gb->y)
        return ga->y < gb->y ? -1 : 1;
    return ga->x < gb->x ? -1 : (ga->x > gb->x);
}

int scene_build(struct sim *s, char *msg, size_t msgn)
{
    const struct params *p = &s->par;
    const double dx = p->dx, support = 2.0 * p->h;

    /* ---- fluid */
    long nf = 0;
    for (int b = 0; b < p->n_fluid; b++) {
        long i0, i1, j0, j1;
        lattice_range(p->fluid[b].x0, p->fluid[b].x1, dx, &i0, &i1);
        lattice_range(p->fluid[b].y0, p->fluid[b].y1, dx, &j0, &j1);
        if (i1 >= i0 && j1 >= j0) {
            const long cells = (i1 - i0 + 1) * (j1 - j0 + 1);
            if (!p->refine || cells > 50000000L) { /* too many either way: refused below, uncounted */
                nf += cells;
                continue;
            }
            for (long j = j0; j <= j1; j++)
                for (long i = i0; i <= i1; i++)
                    nf += sim_in_zone(p, (i + 0.5) * dx, (j + 0.5) * dx) ? 4 : 1;
        }
    }
    if (nf == 0) {
        snprintf(msg, msgn, "the fluid blocks hold no particle at dx = %g m", dx);
        return -1;
    }
    if (nf > 50000000L) {
        snprintf(msg, msgn, "%ld fluid particles: too many (dx = %g m)", nf, dx);
        return -1;
    }

    /* ---- ghosts */
    struct seg segs[8 * PARAMS_MAX_BOXES * (PARAMS_MAX_BOXES + 2)];
    int ns = exposed_segments(p, segs, (int)(sizeof segs / sizeof segs[0]));
    double bx0 = INFINITY, bx1 = -INFINITY, by0 = INFINITY, by1 = -INFINITY;
    for (int a = 0; a < p->n_solids; a++)
        if (p->solids[a].enabled) {
            bx0 = fmin(bx0, p->solids[a].x0);
            bx1 = fmax(bx1, p->solids[a].x1);
            by0 = fmin(by0, p->solids[a].y0);
            by1 = fmax(by1, p->solids[a].y1);
        }
    struct ghost_tmp *gt = NULL;
    long ng = 0, gcap = 0;
    if (bx0 < bx1 && ns > 0) {
        long i0, i1, j0, j1;
        lattice_range(bx0, bx1, dx, &i0, &i1);
        lattice_range(by0, by1, dx, &j0, &j1);
        for (long j = j0; j <= j1; j++)
            for (long i = i0; i <= i1; i++) {
              double cpx[4], cpy[4], dxl;
              const int npt = cell_points(p, (i + 0.5) * dx, (j + 0.5) * dx, cpx, cpy, &dxl);
              for (int c = 0; c < npt; c++) {
                double x = cpx[c], y = cpy[c];
                int inside = 0;
                for (int a = 0; a < p->n_solids && !inside; a++)
                    inside = p->solids[a].enabled && in_box(&p->solids[a], x, y);
                if (!inside)
                    continue;
                double best = INFINITY, px = 0, py = 0;
                int free_slip = 0;
                for (int k = 0; k < ns; k++) {
                    double qx, qy, d = nearest_on_seg(&segs[k], x, y, &qx, &qy);
                    if (d < best) {
                        best = d;
                        px = qx;
                        py = qy;
                        free_slip = segs[k].free_slip; /* a corner: the first face's */
                    }
                }
                /* a fine ghost (a refinement zone) serves pairs of the local smoothing
                 * length h_g: with |grad h| <= 1/4 (sim.h) a fluid neighbour within
                 * h_g + h_j lies within 8/3 h_g */
                double depth = support;
                if (npt == 4) {
                    const double dz = level_depth(&s->lv, x, y), t = dz <= 0.0 ? 0.0 : dz >= s->lv.band ? 1.0 : dz / s->lv.band;
                    depth = fmin(support, 8.0 / 3.0 * p->h * (1.0 - 0.5 * t));
                }
                if (!(best < depth))
                    continue;
                if (ng == gcap) {
                    gcap = gcap ? 2 * gcap : 4096;
                    gt = realloc(gt, (size_t)gcap * sizeof *gt);
                    if (!gt) {
                        snprintf(msg, msgn, "out of memory building ghosts");
                        return -1;
                    }
                }
                gt[ng].x = x;
                gt[ng].y = y;
                gt[ng].ix = 2.0 * px - x;
                gt[ng].iy = 2.0 * py - y;
                gt[ng].cell = grid_cell(&s->grid, x, y);
                gt[ng].free_slip = free_slip;
                gt[ng].dxl = dxl;
                ng++;
              }
            }
    }
    if (ng)
        qsort(gt, (size_t)ng, sizeof *gt, cmp_ghost);

    particles_alloc(&s->pt, (int)ng, (int)(ng + nf));
    struct particles *pt = &s->pt;
    free(s->ghost_free_slip);
    s->ghost_free_slip = malloc((size_t)(ng ? ng : 1));
    if (!s->ghost_free_slip) {
        free(gt);
        snprintf(msg, msgn, "out of memory building ghosts");
        return -1;
    }
    for (long g = 0; g < ng; g++) {
        const double m = p->rho0 * gt[g].dxl * gt[g].dxl;
        pt->x[g] = gt[g].x;
        pt->y[g] = gt[g].y;
        pt->ix[g] = gt[g].ix;
        pt->iy[g] = gt[g].iy;
        double ddx = gt[g].x - gt[g].ix, ddy = gt[g].y - gt[g].iy, d = hypot(ddx, ddy);
        pt->dist[g] = d;
        pt->nx[g] = d > 0 ? ddx / d : 0.0;
        pt->ny[g] = d > 0 ? ddy / d : 0.0;
        pt->u[g] = pt->v[g] = 0.0;
        pt->rho[g] = p->rho0;
        pt->p[g] = p->p0;
        pt->m[g] = m;
        pt->vol[g] = gt[g].dxl * gt[g].dxl;
        pt->id[g] = nf + g;
        s->ghost_free_slip[g] = (unsigned char)gt[g].free_slip;
    }
    free(gt);

    long k = ng;
    for (int b = 0; b < p->n_fluid; b++) {
        const struct box *fb = &p->fluid[b];
        long i0, i1, j0, j1;
        lattice_range(fb->x0, fb->x1, dx, &i0, &i1);
        lattice_range(fb->y0, fb->y1, dx, &j0, &j1);
        for (long j = j0; j <= j1; j++)
            for (long i = i0; i <= i1; i++) {
              double cpx[4], cpy[4], dxl;
              const int npt = cell_points(p, (i + 0.5) * dx, (j + 0.5) * dx, cpx, cpy, &dxl);
              for (int c = 0; c < npt; c++) {
                double x = cpx[c], y = cpy[c];
                /* hydrostatic for the compressible fluid: dP/dy = -rho(P) |g_y| with
                 * rho = rho0 + (P - p0)/cs^2 gives rho = rho0 exp(|g_y| (y1 - y)/cs^2) */
                double rho = fb->hydrostatic ? p->rho0 * exp(fabs(p->gy) * (fb->y1 - y) / (p->cs * p->cs)) : p->rho0;
                pt->x[k] = x;
                pt->y[k] = y;
                pt->u[k] = fb->u0;
                pt->v[k] = fb->v0;
                pt->rho[k] = rho;
                pt->p[k] = eos_pressure(p, rho);
                pt->m[k] = rho * dxl * dxl; /* volume dx^2: the lattice is in discrete equilibrium */
                pt->vol[k] = dxl * dxl;
                pt->id[k] = k - ng;
                k++;
              }
            }
    }
    pt->n = (int)(ng + nf);
    pt->n_fluid = (int)nf;
    s->next_id = ng + nf;
    return 0;
}
