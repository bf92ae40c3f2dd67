/*
 * check_poiseuille FINAL.h5 [TOL] -- steady plane Poiseuille flow (configs/poiseuille_*.cfg)
 * against its closed form, with the plug for a yield stress:
 *
 *   plates at y = y0, y0 + d (the fluid block), body force g along +x, s = distance
 *   to the nearer plate. Newtonian: u = (g/nu) s (d - s) / 2.
 *   Herschel-Bulkley (Bingham: N = 1): tau = rho g (d/2 - s), plug where tau < tau_y,
 *   i.e. s > L = d/2 - tau_y/(rho g); with a = rho g / K:
 *     u(s) = a^(1/N) N/(N+1) [L^((N+1)/N) - (L - min(s, L))^((N+1)/N)]
 *
 * With --transient (Newtonian only): the start-up from rest at the file's time t,
 * u_t = g + nu u_ss with u = 0 at s = 0, d and u(s, 0) = 0, solved by separation of
 * variables (the steady profile's sine series; each mode relaxes on its own):
 *     u(s, t) = sum_{k odd} 4 g d^2 / (nu pi^3 k^3) sin(k pi s / d) [1 - exp(-k^2 pi^2 nu t / d^2)]
 * which tests the time integration of the viscous term (the RKL2 sub-steps of the
 * split integrators) where the steady state cannot.
 *
 * A plate with solids[].slip = free_slip is a symmetry plane: the flow between a
 * no-slip plate and a free-slip one, d apart, is one half of the flow between two
 * no-slip plates 2 d apart, so s is the distance to the no-slip plate and the closed
 * forms above hold with 2 d for d (the per-solid wall condition's test).
 *
 * Reports the L2 error sqrt(sum (u - u_exact)^2 / sum u_exact^2) over the fluid
 * particles and fails above TOL (default 0.02), and prints the discharge per unit width
 * against the closed form's (what an outlet of that height would pass: configs/studies/
 * conv_slot.cfg).
 */
#include "hb_slot.h"
#include "testutil.h"

static double exact(const struct params *p, double s, double d)
{
    const double g = p->gx, rho = p->rho0;
    if (p->rheo.model == RHEO_NEWTONIAN)
        return g * rho / p->rheo.mu * s * (d - s) / 2.0;
    return hb_slot_velocity(rho * g, p->rheo.tau_y, p->rheo.k, p->rheo.n, s, d);
}

static double exact_transient(const struct params *p, double s, double d, double t)
{
    const double nu = p->rheo.mu / p->rho0, g = p->gx;
    double u = 0.0;
    for (int k = 1; k < 2000; k += 2) {
        const double a = 4.0 * g * d * d / (nu * M_PI * M_PI * M_PI * k * k * k);
        u += a * sin(k * M_PI * s / d) * (1.0 - exp(-(double)k * k * M_PI * M_PI * nu * t / (d * d)));
    }
    return u;
}

int main(int argc, char **argv)
{
    int transient = argc > 1 && strcmp(argv[argc - 1], "--transient") == 0;
    if (transient)
        argc--;
    if (argc < 2) {
        fprintf(stderr, "usage: check_poiseuille FINAL.h5 [TOL] [--transient]\n");
        return 2;
    }
    double tol = argc > 2 ? atof(argv[2]) : 0.02;
    struct pfile pf;
    pfile_read(argv[1], &pf);
    const struct params *p = &pf.par;
    if (transient && p->rheo.model != RHEO_NEWTONIAN) {
        fprintf(stderr, "check_poiseuille: --transient needs a Newtonian fluid\n");
        return 2;
    }
    const double y0 = p->fluid[0].y0, y1 = p->fluid[0].y1;
    /* a free-slip plate (the solid whose face is at y0 or y1): a half channel */
    int free_lo = 0, free_hi = 0;
    for (int k = 0; k < p->n_solids; k++) {
        const struct box *b = &p->solids[k];
        if (!b->enabled || !b->free_slip)
            continue;
        free_lo |= fabs(b->y1 - y0) < 1e-12;
        free_hi |= fabs(b->y0 - y1) < 1e-12;
    }
    if (free_lo && free_hi) {
        fprintf(stderr, "check_poiseuille: both plates free-slip: no steady flow to compare with\n");
        return 2;
    }
    const int half = free_lo || free_hi;
    const double d = half ? 2 * (y1 - y0) : y1 - y0;
    double num = 0, den = 0, vmax = 0, umax = 0, uemax = 0;
    int nf = 0;
    for (int i = 0; i < pf.n; i++) {
        if (pf.kind[i] != 0)
            continue;
        double s = free_lo ? y1 - pf.y[i] : pf.y[i] - y0; /* from the no-slip plate */
        if (s > d - s)
            s = d - s;
        double ue = transient ? exact_transient(p, s, d, pf.t) : exact(p, s, d);
        num += (pf.u[i] - ue) * (pf.u[i] - ue);
        den += ue * ue;
        vmax = fmax(vmax, fabs(pf.v[i]));
        umax = fmax(umax, pf.u[i]);
        uemax = fmax(uemax, ue);
        nf++;
    }
    printf("check_poiseuille: %s%s%s, t = %g s, %d particles, %.0f across, u_max = %.5g m/s (exact %.5g)\n",
           p->scene, transient ? " (start-up)" : "", half ? " (half channel: one plate free-slip)" : "", pf.t, nf,
           (y1 - y0) / p->dx, umax, uemax);
    /* the discharge per unit width, q = the mean of u over the channel times its width
     * (the particles stay on their lattice, so each stands for the same area, or its
     * volume with a refinement zone), against
     * the closed form's integral (Simpson, 2000 intervals): what an outlet passes */
    double q = 0.0, qe = 0.0, vsum = 0.0;
    for (int i = 0; i < pf.n; i++)
        if (pf.kind[i] == 0) {
            /* with a refinement zone the particles stand for two areas: weight by volume */
            const double w = p->refine ? pf.m[i] / pf.rho[i] : 1.0;
            q += pf.u[i] * w;
            vsum += w;
        }
    q *= (y1 - y0) / (vsum > 0 ? vsum : 1);
    const int m = 2000;
    for (int k = 0; k <= m; k++) {
        double y = (y1 - y0) * k / m, s = free_lo ? (y1 - y0) - y : y;
        if (s > d - s)
            s = d - s;
        double w = (k == 0 || k == m) ? 1.0 : (k % 2 ? 4.0 : 2.0);
        qe += w * (transient ? exact_transient(p, s, d, pf.t) : exact(p, s, d));
    }
    qe *= (y1 - y0) / m / 3.0;
    printf("  discharge q = %.5g m^2/s (closed form %.5g): error %+.2f %%\n", q, qe, 100.0 * (q - qe) / qe);
    int fail = check_le("L2 error of u_x against the closed form", sqrt(num / den), tol);
    fail += check_le("max |u_y| / u_max (exact 0)", vmax / uemax, 0.01);
    pfile_free(&pf);
    printf("check_poiseuille: %s\n", fail ? "FAILED" : "passed");
    return fail ? 1 : 0;
}
