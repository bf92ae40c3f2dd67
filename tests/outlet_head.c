/*
 * outlet_head SNAPSHOT... -- the bottom outlet of a flume run read as a slot: the head
 * across it, and what a resolved slot would pass under that head (docs/validation.md,
 * "The outlet as a slot"; scripts/validate_slot.sh).
 *
 * The outlet is the gap of height Hc = y0 of the solid named "barrier" between the bed
 * (y = 0) and the barrier, over the barrier's thickness L = x1 - x0. Per snapshot:
 *   p_up, p_down  mean pressure of the fluid particles with y < Hc within 3 cm upstream
 *                 of x0 and downstream of x1 (Pa);
 *   G             (p_up - p_down) / L, the mean pressure gradient along the slot (Pa/m);
 *   plug          2 tau_y / (G Hc), the share of the gap a steady slot flow leaves
 *                 unyielded (hb_slot.h; >= 1: a steady slot flow would not move);
 *   u_slot        mean x-velocity of the fluid particles inside the slot (m/s);
 *   q_sim         u_slot Hc, the discharge per unit width the run passes (m^2/s);
 *   q_slot        the closed form's discharge of steady slot flow under G (hb_slot.h),
 *                 with the run's material (m^2/s).
 * The closed form holds for a slot long against its height (L / Hc = 5 for H1, 2.5 for
 * H2) carrying a quasi-steady flow: the late, slowly draining stage of the small outlets,
 * not the impact (inertia) nor the wide outlets (where the gradient falls below the
 * yield threshold while the debris still falls through).
 *
 * Prints one line per snapshot: t p_up p_down G plug u_slot q_sim q_slot hc_over_dx.
 */
#include "hb_slot.h"
#include "testutil.h"

int main(int argc, char **argv)
{
    if (argc < 2) {
        fprintf(stderr, "usage: outlet_head SNAPSHOT.h5...\n");
        return 2;
    }
    printf("# t_s p_up_pa p_down_pa G_pa_m plug u_slot_m_s q_sim_m2_s q_slot_m2_s hc_over_dx\n");
    for (int k = 1; k < argc; k++) {
        struct pfile pf;
        pfile_read(argv[k], &pf);
        const struct params *p = &pf.par;
        const struct box *bar = NULL;
        for (int b = 0; b < p->n_solids; b++)
            if (p->solids[b].enabled && strcmp(p->solids[b].name, "barrier") == 0)
                bar = &p->solids[b];
        if (!bar || bar->y0 <= 0.0) {
            fprintf(stderr, "outlet_head: %s: no enabled solid 'barrier' with an outlet (y0 > 0)\n", argv[k]);
            pfile_free(&pf);
            return 2;
        }
        if (p->rheo.model != RHEO_HERSCHEL_BULKLEY) {
            fprintf(stderr, "outlet_head: %s: the closed form is for a Herschel-Bulkley material\n", argv[k]);
            pfile_free(&pf);
            return 2;
        }
        const double hc = bar->y0, len = bar->x1 - bar->x0, band = 0.03;
        double pu = 0, pd = 0, us = 0;
        int nu = 0, nd = 0, ns = 0;
        for (int i = 0; i < pf.n; i++) {
            if (pf.kind[i] != 0 || pf.y[i] >= hc)
                continue;
            const double x = pf.x[i];
            if (x >= bar->x0 - band && x < bar->x0)
                pu += pf.p[i], nu++;
            else if (x >= bar->x1 && x < bar->x1 + band)
                pd += pf.p[i], nd++;
            else if (x >= bar->x0 && x < bar->x1)
                us += pf.u[i], ns++;
        }
        pu = nu ? pu / nu : 0.0;
        pd = nd ? pd / nd : 0.0;
        us = ns ? us / ns : 0.0;
        const double G = (nu && nd) ? (pu - pd) / len : 0.0;
        const double plug = G > 0 ? 2.0 * p->rheo.tau_y / (G * hc) : INFINITY;
        const double qs = G > 0 ? hb_slot_discharge(G, p->rheo.tau_y, p->rheo.k, p->rheo.n, hc) : 0.0;
        printf("%.3f %.1f %.1f %.1f %.3f %.5g %.5g %.5g %.1f\n", pf.t, pu, pd, G, plug, us, us * hc, qs, hc / p->dx);
        pfile_free(&pf);
    }
    return 0;
}
