/*
 * neighbour.h -- cell-linked lists and Verlet neighbour lists (model.md §3.9).
 *
 * The grid covers the domain with cells of sides >= the list cut-off
 * rc = 2h + skin, so the neighbours of a point lie in its 3 x 3 block of cells.
 * Particles are binned by a stable counting sort (cell order, then index order).
 *
 * A neighbour list holds, for each query point, the indices of the candidates
 * closer than rc, in ascending index order. The pair loops skip pairs beyond 2h,
 * so a list stays valid while no particle has moved more than skin/2 since it was
 * built. Ascending order matters: the sums of a particle then run over its
 * neighbours within 2h in index order whenever the list was built, which makes
 * results independent of when lists are rebuilt (bit-exact restarts) and of the
 * number of threads (each particle's sums are computed by one thread).
 *
 * Periodic in x: distances use the minimum image; the period must hold >= 3 cells
 * or all columns are scanned.
 */
#ifndef DFSPH_NEIGHBOUR_H
#define DFSPH_NEIGHBOUR_H

#include <stddef.h>

struct grid {
    double x0, y0;   /* origin, m */
    double cw, ch;   /* cell width and height (>= the cut-off), m */
    int ncx, ncy;
    int periodic_x;
    double lx; /* period, m */
    int *start; /* ncx*ncy + 1 offsets into items */
    int *items; /* particle indices in cell order */
    int *cell_of;
    int cap_items;
};

struct nlist {
    int rows;
    int *start; /* rows + 1 */
    int *mid;   /* rows: entries [start, mid) have j < jsplit, [mid, start+1) j >= jsplit */
    int *j;     /* neighbour indices, ascending within a row */
    size_t cap;
    int cap_rows;
    /* nlist_build's per-thread scratch: each thread scans its block of rows once into
     * its own buffer, and copies it into j once the row offsets are known */
    int nt;
    int **tj;
    size_t *tcap;
};

/* Grid over [x0,x1] x [y0,y1] with cells of side >= min_cell. */
void grid_init(struct grid *g, double x0, double x1, double y0, double y1, double min_cell, int periodic_x);
void grid_free(struct grid *g);
/* Cell of a point, clamped to the grid. */
int grid_cell(const struct grid *g, double x, double y);
/* Bin particles [0, n). */
void grid_bin(struct grid *g, const double *x, const double *y, int n);

/* Minimum-image x separation. */
static inline double grid_dx(const struct grid *g, double dx)
{
    if (g->periodic_x) {
        if (dx > 0.5 * g->lx)
            dx -= g->lx;
        else if (dx < -0.5 * g->lx)
            dx += g->lx;
    }
    return dx;
}

/*
 * Build the list of candidates j in [jmin, n) (binned in g) within rc of the query
 * points (qx[k], qy[k]), k in [0, nq). Query k is the particle self_offset + k and is
 * left out of its own row (self_offset < 0: queries are not particles). mid[k] marks
 * where the row's indices reach jsplit (ghosts come first: the pair loops run over
 * ghost and fluid neighbours in two branch-free loops).
 */
void nlist_build(struct nlist *nl, const struct grid *g, int nq, const double *qx, const double *qy,
                 int self_offset, const double *x, const double *y, int jmin, int jsplit, double rc);
/* The same with a cut-off per pair, hq[k] + h[j] + extra (rc, the grid's, bounds it):
 * the levels of sim.h, where a fine particle needs no neighbour a coarse one does. */
struct nlist_cut {
    const double *hq, *h;
    double extra;
};
void nlist_build_cut(struct nlist *nl, const struct grid *g, int nq, const double *qx, const double *qy,
                     int self_offset, const double *x, const double *y, int jmin, int jsplit, double rc,
                     const struct nlist_cut *cut);
void nlist_free(struct nlist *nl);

/* Brute-force O(N^2) version of nlist_build, for tests. */
void nlist_build_brute(struct nlist *nl, const struct grid *g, int nq, const double *qx, const double *qy,
                       int self_offset, const double *x, const double *y, int n, int jmin, double rc);

#endif
