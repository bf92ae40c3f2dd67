/* neighbour.c -- cell grid and Verlet lists; see neighbour.h. */
#include <math.h>
#ifdef _OPENMP
#include <omp.h>
#else /* the fuzz build compiles the solver without OpenMP */
static int omp_get_max_threads(void) { return 1; }
static int omp_get_thread_num(void) { return 0; }
static int omp_get_num_threads(void) { return 1; }
#endif
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "neighbour.h"
#include "xalloc.h"

void grid_init(struct grid *g, double x0, double x1, double y0, double y1, double min_cell, int periodic_x)
{
    memset(g, 0, sizeof *g);
    double w = x1 - x0, hgt = y1 - y0;
    g->x0 = x0;
    g->y0 = y0;
    g->ncx = (int)floor(w / min_cell);
    g->ncy = (int)floor(hgt / min_cell);
    if (g->ncx < 1)
        g->ncx = 1;
    if (g->ncy < 1)
        g->ncy = 1;
    g->cw = w / g->ncx;
    g->ch = hgt / g->ncy;
    g->periodic_x = periodic_x;
    g->lx = w;
    g->start = xrealloc(NULL, ((size_t)g->ncx * (size_t)g->ncy + 1) * sizeof(int));
}

void grid_free(struct grid *g)
{
    free(g->start);
    free(g->items);
    free(g->cell_of);
    memset(g, 0, sizeof *g);
}

int grid_cell(const struct grid *g, double x, double y)
{
    int cx = (int)floor((x - g->x0) / g->cw);
    int cy = (int)floor((y - g->y0) / g->ch);
    if (g->periodic_x) {
        cx %= g->ncx;
        if (cx < 0)
            cx += g->ncx;
    }
    if (cx < 0)
        cx = 0;
    if (cx >= g->ncx)
        cx = g->ncx - 1;
    if (cy < 0)
        cy = 0;
    if (cy >= g->ncy)
        cy = g->ncy - 1;
    return cy * g->ncx + cx;
}

void grid_bin(struct grid *g, const double *x, const double *y, int n)
{
    int nc = g->ncx * g->ncy;
    if (n > g->cap_items) {
        g->items = xrealloc(g->items, (size_t)n * sizeof(int));
        g->cell_of = xrealloc(g->cell_of, (size_t)n * sizeof(int));
        g->cap_items = n;
    }
    memset(g->start, 0, ((size_t)nc + 1) * sizeof(int));
    for (int i = 0; i < n; i++) {
        g->cell_of[i] = grid_cell(g, x[i], y[i]);
        g->start[g->cell_of[i] + 1]++;
    }
    for (int c = 0; c < nc; c++)
        g->start[c + 1] += g->start[c];
    /* stable: within a cell, ascending index */
    int *fill = xrealloc(NULL, (size_t)nc * sizeof(int));
    memcpy(fill, g->start, (size_t)nc * sizeof(int));
    for (int i = 0; i < n; i++)
        g->items[fill[g->cell_of[i]]++] = i;
    free(fill);
}

/* Columns to scan around cx: 3 distinct ones, or all when the period holds fewer than 3. */
static int columns(const struct grid *g, int cx, int *cols)
{
    if (g->periodic_x) {
        if (g->ncx < 3) {
            for (int c = 0; c < g->ncx; c++)
                cols[c] = c;
            return g->ncx;
        }
        cols[0] = (cx - 1 + g->ncx) % g->ncx;
        cols[1] = cx;
        cols[2] = (cx + 1) % g->ncx;
        return 3;
    }
    int k = 0;
    for (int c = cx - 1; c <= cx + 1; c++)
        if (c >= 0 && c < g->ncx)
            cols[k++] = c;
    return k;
}

/* The cells of the block around a query point, row by row (at most 9); returns the count. */
static int block_cells(const struct grid *g, double qx, double qy, int *cells)
{
    int c = grid_cell(g, qx, qy);
    int cx = c % g->ncx, cy = c / g->ncx;
    int cols[3], nc = columns(g, cx, cols);
    int n = 0;
    for (int yy = cy - 1; yy <= cy + 1; yy++) {
        if (yy < 0 || yy >= g->ncy)
            continue;
        for (int a = 0; a < nc; a++)
            cells[n++] = yy * g->ncx + cols[a];
    }
    return n;
}

/* An upper bound of scan()'s count: the particles binned in the block it scans. */
static int scan_bound(const struct grid *g, double qx, double qy)
{
    int cells[9], n = block_cells(g, qx, qy, cells), k = 0;
    for (int a = 0; a < n; a++)
        k += g->start[cells[a] + 1] - g->start[cells[a]];
    return k;
}

/* Scan the candidates of one query into out, which has room for scan_bound()
 * entries; return the count. Branch-free: about a third of a block's candidates lie
 * within rc, in no order a branch predictor could learn, so every candidate is
 * written and only the count depends on the test (the slots past it are scratch). */
static int scan(const struct grid *g, double qx, double qy, int self, const double *x, const double *y, int jmin,
                double rc2, const struct nlist_cut *cut, double hq, int *out)
{
    int cells[9], n = block_cells(g, qx, qy, cells), k = 0;
    for (int a = 0; a < n; a++) {
        if (cut) { /* per pair: hq + h_j + extra */
            for (int t = g->start[cells[a]]; t < g->start[cells[a] + 1]; t++) {
                const int j = g->items[t];
                const double dx = grid_dx(g, qx - x[j]), dy = qy - y[j], r = hq + cut->h[j] + cut->extra;
                out[k] = j;
                k += (dx * dx + dy * dy < r * r) & (j >= jmin) & (j != self);
            }
            continue;
        }
        for (int t = g->start[cells[a]]; t < g->start[cells[a] + 1]; t++) {
            const int j = g->items[t];
            const double dx = grid_dx(g, qx - x[j]), dy = qy - y[j];
            out[k] = j;
            k += (dx * dx + dy * dy < rc2) & (j >= jmin) & (j != self);
        }
    }
    /* insertion sort: rows are short and nearly sorted (particles are kept in cell order) */
    for (int a = 1; a < k; a++) {
        int v = out[a], b = a - 1;
        while (b >= 0 && out[b] > v) {
            out[b + 1] = out[b];
            b--;
        }
        out[b + 1] = v;
    }
    return k;
}

static void nlist_reserve_rows(struct nlist *nl, int nq)
{
    if (nq + 1 > nl->cap_rows) {
        nl->start = xrealloc(nl->start, (size_t)(nq + 1) * sizeof(int));
        nl->mid = xrealloc(nl->mid, (size_t)(nq + 1) * sizeof(int));
        nl->cap_rows = nq + 1;
    }
    nl->rows = nq;
}

static void set_mid(struct nlist *nl, int k, int jsplit)
{
    int e = nl->start[k];
    while (e < nl->start[k + 1] && nl->j[e] < jsplit)
        e++;
    nl->mid[k] = e;
}

static void nlist_reserve(struct nlist *nl, size_t total)
{
    if (total > nl->cap) {
        size_t cap = total + total / 4 + 16;
        nl->j = xrealloc(nl->j, cap * sizeof(int));
        nl->cap = cap;
    }
}

void nlist_build(struct nlist *nl, const struct grid *g, int nq, const double *qx, const double *qy,
                 int self_offset, const double *x, const double *y, int jmin, int jsplit, double rc)
{
    nlist_build_cut(nl, g, nq, qx, qy, self_offset, x, y, jmin, jsplit, rc, NULL);
}

void nlist_build_cut(struct nlist *nl, const struct grid *g, int nq, const double *qx, const double *qy,
                     int self_offset, const double *x, const double *y, int jmin, int jsplit, double rc,
                     const struct nlist_cut *cut)
{
    double rc2 = rc * rc;
    nlist_reserve_rows(nl, nq);
    nl->start[0] = 0;
    const int nt = omp_get_max_threads();
    if (nt > nl->nt) {
        nl->tj = xrealloc(nl->tj, (size_t)nt * sizeof *nl->tj);
        nl->tcap = xrealloc(nl->tcap, (size_t)nt * sizeof *nl->tcap);
        for (int t = nl->nt; t < nt; t++) {
            nl->tj[t] = NULL;
            nl->tcap[t] = 0;
        }
        nl->nt = nt;
    }
    /* One scan per query (a counting pass and a filling pass cost two): thread t
     * scans the block [k0, k1) into its buffer, the offsets follow from the counts,
     * and each block is copied into place. The rows do not depend on the blocks. */
#pragma omp parallel
    {
        const int t = omp_get_thread_num(), n_t = omp_get_num_threads();
        const int k0 = (int)((long long)nq * t / n_t), k1 = (int)((long long)nq * (t + 1) / n_t);
        size_t used = 0;
        for (int k = k0; k < k1; k++) {
            const size_t bound = (size_t)scan_bound(g, qx[k], qy[k]);
            if (used + bound > nl->tcap[t]) {
                size_t cap = 2 * nl->tcap[t];
                if (cap < used + bound)
                    cap = used + bound + 1024;
                nl->tj[t] = xrealloc(nl->tj[t], cap * sizeof(int));
                nl->tcap[t] = cap;
            }
            const int c = scan(g, qx[k], qy[k], self_offset >= 0 ? self_offset + k : -1, x, y, jmin, rc2, cut,
                               cut ? cut->hq[k] : 0.0, nl->tj[t] + used);
            nl->start[k + 1] = c;
            used += (size_t)c;
        }
#pragma omp barrier
#pragma omp single
        {
            for (int k = 0; k < nq; k++)
                nl->start[k + 1] += nl->start[k];
            nlist_reserve(nl, (size_t)nl->start[nq]);
        }
        if (used > 0)
            memcpy(nl->j + nl->start[k0], nl->tj[t], used * sizeof(int));
        for (int k = k0; k < k1; k++)
            set_mid(nl, k, jsplit);
    }
}

void nlist_build_brute(struct nlist *nl, const struct grid *g, int nq, const double *qx, const double *qy,
                       int self_offset, const double *x, const double *y, int n, int jmin, double rc)
{
    double rc2 = rc * rc;
    nlist_reserve_rows(nl, nq);
    nl->start[0] = 0;
    size_t total = 0;
    for (int pass = 0; pass < 2; pass++) {
        total = 0;
        for (int k = 0; k < nq; k++) {
            int self = self_offset >= 0 ? self_offset + k : -1;
            for (int j = jmin; j < n; j++) {
                if (j == self)
                    continue;
                double dx = grid_dx(g, qx[k] - x[j]), dy = qy[k] - y[j];
                if (dx * dx + dy * dy < rc2) {
                    if (pass == 1)
                        nl->j[total] = j;
                    total++;
                }
            }
            nl->start[k + 1] = (int)total;
        }
        if (pass == 0)
            nlist_reserve(nl, total);
    }
    for (int k = 0; k < nq; k++)
        nl->mid[k] = nl->start[k]; /* the brute-force list is for comparisons only */
}

void nlist_free(struct nlist *nl)
{
    free(nl->start);
    free(nl->mid);
    free(nl->j);
    for (int t = 0; t < nl->nt; t++)
        free(nl->tj[t]);
    free(nl->tj);
    free(nl->tcap);
    memset(nl, 0, sizeof *nl);
}
