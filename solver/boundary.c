/* boundary.c -- ghost particles with MLS mirror values; see boundary.h. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "boundary.h"
#include "sim.h"
#include "xalloc.h"

double boundary_kernel_sum_ref(const struct kernel *k, double dx)
{
    double sum = 0.0;
    int r = (int)ceil(2.0 * k->h / dx) + 1;
    for (int j = -r; j <= r; j++)
        for (int i = -r; i <= r; i++) {
            double rr = hypot(i * dx, j * dx);
            if (rr * rr < k->rc2)
                sum += kernel_w(k, rr) * dx * dx;
        }
    return sum;
}

double boundary_mls_det_ref(const struct kernel *k, double dx)
{
    /* moments over the lattice points around a lattice point, V = dx^2 */
    double m[6] = {0}; /* m00 m01 m02 m11 m12 m22 */
    int r = (int)ceil(2.0 * k->h / dx) + 1;
    for (int j = -r; j <= r; j++)
        for (int i = -r; i <= r; i++) {
            double x = i * dx, y = j * dx, rr = hypot(x, y);
            if (rr * rr >= k->rc2)
                continue;
            double w = kernel_w(k, rr) * dx * dx, b1 = x * k->inv_h, b2 = y * k->inv_h;
            m[0] += w;
            m[1] += w * b1;
            m[2] += w * b2;
            m[3] += w * b1 * b1;
            m[4] += w * b1 * b2;
            m[5] += w * b2 * b2;
        }
    return m[0] * (m[3] * m[5] - m[4] * m[4]) - m[1] * (m[1] * m[5] - m[4] * m[2]) +
           m[2] * (m[1] * m[4] - m[3] * m[2]);
}

/* Room for the compacted MLS rows (weights, indices, scaled offsets). */
static void mls_reserve(struct sim *s, size_t entries, int ghosts)
{
    if (entries > s->mls_cap) {
        s->mls_cap = entries + entries / 4 + 16;
        free(s->mls_w);
        free(s->mls_j);
        free(s->mls_b);
        s->mls_w = malloc(s->mls_cap * sizeof(double));
        s->mls_j = malloc(s->mls_cap * sizeof(int));
        s->mls_b = malloc(2 * s->mls_cap * sizeof(double));
    }
    if (ghosts + 1 > s->mls_cap_rows) {
        free(s->mls_end);
        s->mls_cap_rows = ghosts + 1;
        s->mls_end = malloc((size_t)s->mls_cap_rows * sizeof(int));
    }
    if (!s->mls_w || !s->mls_j || !s->mls_b || !s->mls_end) {
        fprintf(stderr, "dfsph: out of memory\n");
        exit(1);
    }
}

/* Ghost g's MLS row (compacted to the fluid within 2h of its interpolation point)
 * and its values from the current fluid state. */
static void ghost_row(struct sim *s, int g, double gx, double gy)
{
    struct particles *pt = &s->pt;
    const struct params *par = &s->par;
    const struct nlist *nl = &s->nl_ghost;
    /* levels (sim.h): the pair's kernel; the ghost's own for the scaled offsets and
     * the references */
    const int ml = s->lv.n > 1, lg = ml ? s->lv.lev[g] : 0;
    const struct kernel kg = ml ? kernel_make(level_h(s, g)) : s->ker, *ker = &kg;
    const double det_min = par->mls_min_det * s->lv.mls_det_ref[lg];
    double *wout = s->mls_w, *bout = s->mls_b;
    int *jout = s->mls_j;
    const double xi = pt->ix[g], yi = pt->iy[g];
    double m00 = 0, m01 = 0, m02 = 0, m11 = 0, m12 = 0, m22 = 0;
    /* moments; the row is compacted to the fluid neighbours within 2h of I */
    int out = nl->start[g];
    for (int e = nl->start[g]; e < nl->start[g + 1]; e++) {
        const int j = nl->j[e];
        const double dx = grid_dx(&s->grid, pt->x[j] - xi), dy = pt->y[j] - yi, r2 = dx * dx + dy * dy;
        const double hij = ml ? 0.5 * (kg.h + level_h(s, j)) : kg.h;
        if (r2 >= (ml ? 4.0 * hij * hij : ker->rc2))
            continue;
        const double w = (ml ? kernel_w_ih(1.0 / hij, sqrt(r2)) : kernel_w(ker, sqrt(r2))) * pt->vol[j];
        const double b1 = dx * ker->inv_h, b2 = dy * ker->inv_h;
        jout[out] = j;
        wout[out] = w;
        bout[2 * out] = b1;
        bout[2 * out + 1] = b2;
        out++;
        m00 += w;
        m01 += w * b1;
        m02 += w * b2;
        m11 += w * b1 * b1;
        m12 += w * b1 * b2;
        m22 += w * b2 * b2;
    }
    s->mls_end[g] = out;
    const double c0 = m11 * m22 - m12 * m12, c1 = m01 * m22 - m02 * m12, c2 = m01 * m12 - m02 * m11;
    const double det = m00 * c0 - m01 * c1 + m02 * c2;
    double pi = 0, ui = 0, vi = 0;
    if (m00 > 0.0) {
        if (det > det_min) {
            /* beta = M^-1 e1 = (c0, -c1, c2)/det */
            const double b0 = c0 / det, bb1 = -c1 / det, bb2 = c2 / det;
            for (int e = nl->start[g]; e < out; e++)
                wout[e] *= b0 + bb1 * bout[2 * e] + bb2 * bout[2 * e + 1];
        } else {
            /* zeroth order; where the fluid covers less than a full support the
             * missing part counts as "no fluid" (p0, at rest) */
            const double inv = 1.0 / fmax(m00, s->lv.mls_sum_ref[lg]);
            for (int e = nl->start[g]; e < out; e++)
                wout[e] *= inv;
        }
        for (int e = nl->start[g]; e < out; e++) {
            const int j = jout[e];
            pi += wout[e] * (pt->p[j] - par->p0);
            ui += wout[e] * pt->u[j];
            vi += wout[e] * pt->v[j];
        }
    }
    pi += par->p0;
    double pg = pi + par->rho0 * pt->dist[g] * (gx * pt->nx[g] + gy * pt->ny[g]);
    if (m00 <= 0.0)
        pg = par->p0;
    const double un = ui * pt->nx[g] + vi * pt->ny[g];
    pt->p[g] = pg;
    pt->u[g] = ui - 2.0 * un * pt->nx[g];
    pt->v[g] = vi - 2.0 * un * pt->ny[g];
    pt->uw[g] = s->ghost_free_slip[g] ? pt->u[g] : -ui;
    pt->vw[g] = s->ghost_free_slip[g] ? pt->v[g] : -vi;
    pt->rho[g] = eos_density(par, pg);
}

void boundary_update(struct sim *s)
{
    const int ng = s->pt.n_ghost;
    double gx, gy;
    sim_gravity(s, &gx, &gy);
    mls_reserve(s, (size_t)s->nl_ghost.start[ng], ng);
    sim_levels_h(s);
#pragma omp parallel for schedule(dynamic, 64)
    for (int g = 0; g < ng; g++)
        ghost_row(s, g, gx, gy);
    s->mls_t_eval = s->t_eval;
}

int boundary_update_moved(struct sim *s)
{
    struct particles *pt = &s->pt;
    struct moved_set *ms = &s->moved;
    const struct nlist *nl = &s->nl_ghost;
    const int ng = pt->n_ghost, nf = pt->n_fluid;
    if (s->t_eval != s->mls_t_eval)
        return -1; /* the gravity of the hydrostatic increment may differ */
    if (nf > ms->cap_flag) {
        free(ms->flag);
        ms->flag = xcalloc((size_t)nf, 1);
        ms->cap_flag = nf;
    }
    for (int k = 0; k < ms->n; k++)
        ms->flag[ms->idx[k] - ng] = 1;
    double gx, gy;
    sim_gravity(s, &gx, &gy);
    const unsigned char *flag = ms->flag;
    long rows = 0;
    sim_levels_h(s);
    /* a row holds a moved particle if its candidates (within the list cut-off) do:
     * one may have moved into 2h of the interpolation point */
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : rows)
    for (int g = 0; g < ng; g++) {
        int hit = 0;
        for (int e = nl->start[g]; e < nl->start[g + 1] && !hit; e++)
            hit = flag[nl->j[e] - ng];
        if (hit) {
            ghost_row(s, g, gx, gy);
            rows++;
        }
    }
    for (int k = 0; k < ms->n; k++)
        ms->flag[ms->idx[k] - ng] = 0;
    s->n_ghost_rows += rows;
    s->n_ghost_partial++;
    /* the other rows' weights stand; their velocities from the current fluid ones, as
     * boundary_update gives them */
    boundary_update_velocity(s);
    return 0;
}

void boundary_update_velocity(struct sim *s)
{
    struct particles *pt = &s->pt;
    const struct nlist *nl = &s->nl_ghost;
    const int ng = pt->n_ghost;
#pragma omp parallel for schedule(static)
    for (int g = 0; g < ng; g++) {
        double ui = 0, vi = 0;
        for (int e = nl->start[g]; e < s->mls_end[g]; e++) {
            const int j = s->mls_j[e];
            ui += s->mls_w[e] * pt->u[j];
            vi += s->mls_w[e] * pt->v[j];
        }
        const double un = ui * pt->nx[g] + vi * pt->ny[g];
        pt->u[g] = ui - 2.0 * un * pt->nx[g];
        pt->v[g] = vi - 2.0 * un * pt->ny[g];
        pt->uw[g] = s->ghost_free_slip[g] ? pt->u[g] : -ui;
        pt->vw[g] = s->ghost_free_slip[g] ? pt->v[g] : -vi;
    }
}
