/*
 * work_share RUN_DIR -- where a run's particles are, snapshot by snapshot: how much
 * of the debris is at rest, and how much is near the bottom outlet. The most that
 * deactivating material at rest, or a finer resolution near the outlet alone, could
 * take out of the work (issue 25, levers 2 and 1), measured before building either
 * (scripts/work_share.sh, `make work-share`).
 *
 * For a speed factor c, with u_c = c gamma_dot_c h (h the smoothing length,
 * gamma_dot_c the rheology's cut-off shear rate):
 *   still_i(c)  |u_i| < u_c and gamma_dot_i < gamma_dot_c: unyielded (the regularised
 *               branch of the Herschel-Bulkley law, rheology.h) and slow;
 *   quiet_i(c)  still_i(c) and still_j(c) for every fluid j within 2h: what a
 *               deactivation could hold rigid without a neighbour tearing at it.
 * Why u_c = c gamma_dot_c h: at c = 1 a particle next to a wall, or next to a held
 * one, makes a velocity difference over one smoothing length that stays below the
 * cut-off shear rate, so holding it at rest moves it by no more than the unyielded
 * creep it already has; c = 2 and 5 show how the share grows if the criterion is
 * loosened (and so how much it would have to be loosened to pay).
 *
 * Near the outlet: within a distance R = 5, 10, 20 cm of the centre of the outlet, the
 * opening under the solid named "barrier" (its x mid-point, half its bottom height
 * y0); none where the scene has no enabled barrier (a free flow).
 *
 * The slow film behind the front: fluid upstream of x_f = x_b - FILM_GAP (x_b the
 * upstream face of the solid named "barrier", enabled or not, so that the free flow
 * is measured at the same place) and slower than FILM_U, counted from the first
 * snapshot on which the band [x_f - FILM_BAND, x_f) holds fluid and the 99th
 * percentile of its speeds is below FILM_U (the front has passed and left a film;
 * counted from then on, as a merge would leave it coarse). Merged four to one
 * (a 2x coarser lattice) it would cost a quarter: 3/4 of this share is the most that
 * coarsening the film behind the front could take out of the particle-steps, with
 * one time step for all. Its mean over the run counts the snapshots missing before
 * the first one present (a run branched from a stem, solver/stem.h) as 0: the film
 * is never slow before the front has passed (the latch).
 *
 * Prints one row per snapshot (t, fluid count, the shares of still and quiet particles
 * for c = 1, 2, 5, the median speed of the unyielded particles, the shares near
 * the outlet and the share of the slow film), then the
 * shares averaged over the snapshots after t = 0 (the release, at rest before gravity
 * has acted, is not material that settled): with snapshots at a fixed interval and a
 * fixed time step, the share of particle-steps a deactivation with that criterion
 * could skip at most (an upper bound: no hold time, no re-activation).
 */
#include <dirent.h>

#include "neighbour.h"
#include "rheology.h"
#include "testutil.h"

#define NF 3
static const double factor[NF] = {1.0, 2.0, 5.0};
#define NR 3
static const double radius[NR] = {0.05, 0.10, 0.20};
/* the slow film behind the front (header): m, m, m/s */
#define FILM_GAP 0.40
#define FILM_BAND 0.20
#define FILM_U 0.05

/* The solid named "barrier", enabled or not; NULL without one. */
static const struct box *barrier(const struct params *par)
{
    for (int b = 0; b < par->n_solids; b++)
        if (strcmp(par->solids[b].name, "barrier") == 0)
            return &par->solids[b];
    return NULL;
}

/* The outlet's centre, or -1 without an enabled barrier. */
static int outlet_centre(const struct params *par, double *xc, double *yc)
{
    const struct box *b = barrier(par);
    if (!b || !b->enabled)
        return -1;
    *xc = 0.5 * (b->x0 + b->x1);
    *yc = 0.5 * b->y0;
    return 0;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }
static int cmp_dbl(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* One snapshot: shares still[c], quiet[c], the unyielded median speed and the shares
 * near the outlet. The neighbours within 2h come from the solver's own cell grid and
 * lists (neighbour.h; periodic in x where the scene is). */
static void measure(const struct pfile *pf, double *still_share, double *quiet_share, double *u_med, double *near,
                    int *n_fluid, int *band_slow, double *film)
{
    const struct params *par = &pf->par;
    const struct rheology rheo = rheology_make(&par->rheo);
    const double h = par->h, gdc = rheo.gdc;
    int nf = 0;
    for (int i = 0; i < pf->n; i++)
        nf += pf->kind[i] == 0;
    const size_t nb = (size_t)nf + 1;
    double *fx = malloc(nb * sizeof(double)), *fy = malloc(nb * sizeof(double));
    double *speed = malloc(nb * sizeof(double)), *gdot = malloc(nb * sizeof(double)), *slow = malloc(nb * sizeof(double));
    unsigned char *still = malloc(nb);
    nf = 0;
    for (int i = 0; i < pf->n; i++)
        if (pf->kind[i] == 0) {
            fx[nf] = pf->x[i];
            fy[nf] = pf->y[i];
            speed[nf] = sqrt(pf->u[i] * pf->u[i] + pf->v[i] * pf->v[i]);
            gdot[nf++] = pf->gdot[i];
        }
    struct grid g = {0};
    struct nlist nl = {0};
    grid_init(&g, par->dom_x0, par->dom_x1, par->dom_y0, par->dom_y1, 2.0 * h, par->periodic_x);
    grid_bin(&g, fx, fy, nf);
    nlist_build(&nl, &g, nf, fx, fy, 0, fx, fy, 0, 0, 2.0 * h);
    int n_slow = 0;
    for (int k = 0; k < nf; k++)
        if (gdot[k] < gdc)
            slow[n_slow++] = speed[k];
    qsort(slow, (size_t)n_slow, sizeof(double), cmp_dbl);
    *u_med = n_slow ? slow[n_slow / 2] : NAN;
    for (int c = 0; c < NF; c++) {
        const double uc = factor[c] * gdc * h;
        int n_still = 0, n_quiet = 0;
        for (int k = 0; k < nf; k++) {
            still[k] = speed[k] < uc && gdot[k] < gdc;
            n_still += still[k];
        }
        for (int k = 0; k < nf; k++) {
            int ok = still[k];
            for (int e = nl.start[k]; e < nl.start[k + 1] && ok; e++)
                ok = still[nl.j[e]];
            n_quiet += ok;
        }
        still_share[c] = nf ? (double)n_still / nf : 0.0;
        quiet_share[c] = nf ? (double)n_quiet / nf : 0.0;
    }
    double xo = 0.0, yo = 0.0;
    const int has_outlet = outlet_centre(par, &xo, &yo) == 0;
    for (int r = 0; r < NR; r++) {
        int n_near = 0;
        for (int k = 0; k < nf && has_outlet; k++) {
            const double rx = fx[k] - xo, ry = fy[k] - yo;
            n_near += rx * rx + ry * ry < radius[r] * radius[r];
        }
        near[r] = has_outlet && nf ? (double)n_near / nf : NAN;
    }
    /* the slow film: whether the band behind x_f is slow (the 99th percentile of its
     * speeds below FILM_U), and the share of slow fluid upstream of x_f */
    const struct box *bar = barrier(par); /* its upstream face, enabled or not */
    *band_slow = 0;
    *film = NAN;
    if (bar) {
        const double xf = bar->x0 - FILM_GAP;
        int n_band = 0, n_film = 0;
        for (int k = 0; k < nf; k++) {
            if (fx[k] >= xf - FILM_BAND && fx[k] < xf)
                slow[n_band++] = speed[k];
            n_film += fx[k] < xf && speed[k] < FILM_U;
        }
        qsort(slow, (size_t)n_band, sizeof(double), cmp_dbl);
        *band_slow = n_band > 0 && slow[(int)(0.99 * (n_band - 1))] < FILM_U;
        *film = nf ? (double)n_film / nf : 0.0;
    }
    *n_fluid = nf;
    nlist_free(&nl);
    grid_free(&g);
    free(fx), free(fy), free(speed), free(gdot), free(slow), free(still);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: work_share RUN_DIR\n");
        return 2;
    }
    DIR *d = opendir(argv[1]);
    if (!d) {
        fprintf(stderr, "work_share: cannot open %s\n", argv[1]);
        return 2;
    }
    char **names = NULL;
    int n = 0;
    for (struct dirent *e; (e = readdir(d));) {
        if (strncmp(e->d_name, "snap_", 5) || !strstr(e->d_name, ".h5"))
            continue;
        names = realloc(names, (size_t)(n + 1) * sizeof(char *));
        names[n++] = strdup(e->d_name);
    }
    closedir(d);
    if (n == 0) {
        fprintf(stderr, "work_share: no snapshot (snap_*.h5) in %s\n", argv[1]);
        return 2;
    }
    qsort(names, (size_t)n, sizeof(char *), cmp_str);
    double sum_still[NF] = {0}, sum_quiet[NF] = {0}, sum_near[NR] = {0}, sum_film = 0.0, t_last = 0.0, dt_out = 0.0;
    double t_film = NAN;
    int n_avg = 0, latched = 0, has_film = 0;
    printf("# t_s n_fluid still_c1 quiet_c1 still_c2 quiet_c2 still_c5 quiet_c5 u_median_unyielded_m_s near_r0.05 "
           "near_r0.10 near_r0.20 film\n");
    for (int k = 0; k < n; k++) {
        char path[4200];
        snprintf(path, sizeof path, "%s/%s", argv[1], names[k]);
        struct pfile pf;
        pfile_read(path, &pf);
        double still[NF], quiet[NF], umed, near[NR], film;
        int nf, band_slow;
        measure(&pf, still, quiet, &umed, near, &nf, &band_slow, &film);
        has_film = !isnan(film);
        if (pf.t > 0.0 && band_slow && !latched) {
            latched = 1;
            t_film = pf.t;
        }
        if (!latched)
            film = has_film ? 0.0 : NAN;
        printf("%.3f %d", pf.t, nf);
        for (int c = 0; c < NF; c++)
            printf(" %.4f %.4f", still[c], quiet[c]);
        printf(" %.3g", umed);
        for (int r = 0; r < NR; r++)
            printf(" %.4f", near[r]);
        printf(" %.4f\n", film);
        if (pf.t > 0.0) { /* the release is not counted in the mean */
            for (int c = 0; c < NF; c++)
                sum_still[c] += still[c], sum_quiet[c] += quiet[c];
            for (int r = 0; r < NR; r++)
                sum_near[r] += near[r];
            n_avg++;
            if (has_film)
                sum_film += film;
        }
        t_last = pf.t;
        dt_out = pf.par.output_interval;
        if (k == n - 1) {
            const struct rheology rheo = rheology_make(&pf.par.rheo);
            printf("# u_c = c gamma_dot_c h = %.3g, %.3g, %.3g m/s (gamma_dot_c %.3g 1/s, h %.4g m)\n",
                   factor[0] * rheo.gdc * pf.par.h, factor[1] * rheo.gdc * pf.par.h, factor[2] * rheo.gdc * pf.par.h,
                   rheo.gdc, pf.par.h);
        }
        pfile_free(&pf);
        free(names[k]);
    }
    free(names);
    printf("mean over %d snapshots after t = 0:", n_avg);
    for (int c = 0; c < NF; c++)
        printf(" still_c%g %.4f quiet_c%g %.4f", factor[c], n_avg ? sum_still[c] / n_avg : 0.0, factor[c],
               n_avg ? sum_quiet[c] / n_avg : 0.0);
    for (int r = 0; r < NR; r++)
        printf(" near_r%.2f %.4f", radius[r], n_avg ? sum_near[r] / n_avg : 0.0);
    printf("\n");
    /* over the run: the snapshot times in (0, t_last], those before the first present
     * (a branched run) counted as 0 (header) */
    const double n_run = dt_out > 0.0 ? floor(t_last / dt_out + 0.5) : 0.0;
    if (has_film)
        printf("slow film behind the front (x < barrier x0 - %.2f m, slower than %.2f m/s): from t = %.3f s, mean over "
               "the run %.4f (%.0f snapshot times), a 4:1 merge saves at most %.4f of the particle-steps\n",
               FILM_GAP, FILM_U, t_film, n_run > 0 ? sum_film / n_run : 0.0, n_run,
               n_run > 0 ? 0.75 * sum_film / n_run : 0.0);
    return 0;
}
